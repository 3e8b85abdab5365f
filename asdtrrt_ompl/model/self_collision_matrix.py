"""Self-collision pairs not to check, found the way MoveIt's setup assistant finds them.

For an arm given without an SRDF, :func:`collision_matrix` labels every pair of links with
collision geometry, in the setup assistant's order (the first reason that applies wins) and
with its reason strings:

``Adjacent``
    The links are one rigid body, or joined by one moving joint, or by a run of moving joints
    whose links between carry no collision geometry (a wrist drawn as three joints and two
    empty links).  Fixed joints are contracted first: links fixed to each other are one
    body, as Pinocchio reads them (a geometry object's ``parentJoint``).  The setup
    assistant walks the raw link graph instead, where an empty link fixed to a link with
    geometry still passes adjacency on; on a URDF that hangs each body on an empty link
    (ours: ``column`` fixed to the empty ``link1``, ...) that would make every pair
    adjacent, the outer boom against the gripper too, which can collide.  Contracting
    first makes the answer the same wherever a URDF draws a body.  One addition of ours:
    the body a prismatic joint moves slides within or along its parent, so at its
    retracted stroke it reaches where the parent meets the links before it; it is adjacent
    to those too (the inner boom to the column the outer boom is hinged on).
``Default``
    In collision at the default configuration, MoveIt's: every joint at 0, or at the middle
    of its limits where they exclude 0.  (Clamping 0 to the limits instead would put a
    telescoping arm in a corner of its joint space, boom retracted and wrist folded back
    onto it: our export's gripper meets its outer boom there, a pair that collides in about
    2 % of configurations and that the task's plan passes 13.7 mm from, checked.)
``Always``
    In collision in at least :data:`ALWAYS_SHARE` of :data:`ALWAYS_SAMPLES` random
    configurations (the setup assistant's 95 % of 200; it repeats rounds of 200 until one
    adds no pair, which here is one round: every pair is tested at every sample).
``Never``
    Never in collision at the default configuration nor at any of the
    :data:`ALWAYS_SAMPLES` + :data:`NEVER_SAMPLES` random configurations (the setup
    assistant's default sampling density is 10,000; fewer when the pairs still unseen
    times the samples would exceed :data:`NEVER_PAIR_TESTS`).

Random configurations are uniform within the joint limits, drawn from
``numpy.random.default_rng(seed)`` (:data:`SEED` by default): the same seed gives the same
matrix.

"In collision" means closer than ``contact_distance``: coal's security margin, the way the
collision checker of :mod:`asdtrrt_ompl.collision.checked_pairs` calls a pair closer than
its required distance a collision.  Callers pass the problem's ``safety.self_clearance``
(MoveIt's own test is contact, ``contact_distance = 0``), because a pair that sits within
its required distance by design (a housing 5 mm around a part two joints further, say)
would otherwise not count as in collision, stay checked, and fail the check at every pose
as a pair in contact would.  With ``contact_distance > 0`` the ``Default`` and ``Always``
pairs are a superset of MoveIt's, the ``Never`` pairs a subset.

Soundness.  ``Never`` is a sampled guess, not a proof: two links may still meet in a corner
of the joint space no sample hit.  The setup assistant disables those pairs anyway, and the
exported SRDF lists them with ``reason="Never"`` because MoveIt users expect them there; this
project's checker keeps checking them (:meth:`CollisionMatrix.left_out` is the
``Adjacent`` / ``Default`` / ``Always`` pairs only: the pairs in contact by design).  Those
are left out of the checker entirely, not checked with a zero requirement: a pair in
contact by design would otherwise be "in collision" everywhere and cap every clearance the
planner measures.  Leaving out a ``Default`` or ``Always`` pair is itself the setup
assistant's heuristic: such a pair may still meet somewhere else in a way that matters;
give an SRDF to decide pair by pair.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

#: The reasons, in the order the setup assistant assigns them (the first that applies).
ADJACENT, DEFAULT, ALWAYS, NEVER = "Adjacent", "Default", "Always", "Never"
REASONS = (ADJACENT, DEFAULT, ALWAYS, NEVER)

#: Reasons whose pairs the project's checker leaves out (in contact by design).
LEFT_OUT = (ADJACENT, DEFAULT, ALWAYS)

#: Random configurations counting how often a pair is in collision (the ``Always`` stage).
ALWAYS_SAMPLES = 200

#: Share of :data:`ALWAYS_SAMPLES` in collision at or above which a pair is ``Always``.
ALWAYS_SHARE = 0.95

#: Further random configurations after which a pair never seen in collision is ``Never``.
NEVER_SAMPLES = 10_000

#: Default seed of the Generator drawing the configurations.
SEED = 0

#: At most this many body-pair tests in the ``Never`` stage: an arm with more pairs left
#: gets fewer samples (recorded as the matrix's ``never_samples``).  Only the ``Never``
#: labels depend on it, and this project checks those pairs anyway.
NEVER_PAIR_TESTS = 5_000_000

#: Samples between two prunings of the pairs already seen in collision (speed only).
_CHUNK = 250


@dataclass(frozen=True)
class DisabledPair:
    """A link pair the matrix disables, with the setup assistant's reason."""

    link1: str
    link2: str
    reason: str

    @property
    def checked(self) -> bool:
        """True when this project still checks the pair (a ``Never`` pair)."""
        return self.reason not in LEFT_OUT


@dataclass(frozen=True)
class CollisionMatrix:
    """The disabled link pairs of an arm and how they were found (module docstring).

    Attributes
    ----------
    pairs : tuple of DisabledPair
        Links ordered by their joint (proximal first), then as the geometry lists them.
    seed, always_samples, always_share : as given to :func:`collision_matrix`
    never_samples : int
        As given, or fewer for an arm of very many body pairs (:data:`NEVER_PAIR_TESTS`).
    contact_distance : float
        A pair closer than this [m] was counted in collision.
    """

    pairs: tuple[DisabledPair, ...]
    seed: int
    always_samples: int
    always_share: float
    never_samples: int
    contact_distance: float

    def left_out(self) -> set[frozenset[str]]:
        """Link pairs the project's checker does not check (``Adjacent``, ``Default``,
        ``Always``)."""
        return {frozenset((p.link1, p.link2)) for p in self.pairs if not p.checked}

    def reason(self, a: str, b: str) -> str | None:
        """The reason link pair (a, b) is disabled, or None if it is not."""
        key = frozenset((a, b))
        return next((p.reason for p in self.pairs if frozenset((p.link1, p.link2)) == key),
                    None)

    def describe(self) -> str:
        """How the matrix was computed, for one line of ``check``."""
        return (f"seed {self.seed}, the default configuration and {self.always_samples} + "
                f"{self.never_samples} random ones; in collision = closer than "
                f"{self.contact_distance * 1000:g} mm; Always = at least "
                f"{self.always_share:.0%} of {self.always_samples}")


def default_configuration(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """MoveIt's default values: 0, or the middle of the limits where they exclude 0."""
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    return np.where((lower > 0.0) | (upper < 0.0), 0.5 * (lower + upper), 0.0)


def _adjacent(model: pin.Model, shaped: set[int], i: int, j: int) -> bool:
    """True if joints i and j (their rigid bodies) are one, or every joint on the tree path
    strictly between them carries no geometry."""
    def ancestors(k: int) -> list[int]:
        out = [k]
        while k > 0:
            k = int(model.parents[k])
            out.append(k)
        return out
    up_i, up_j = ancestors(i), ancestors(j)
    common = next(k for k in up_i if k in up_j)
    path = up_i[:up_i.index(common) + 1] + up_j[:up_j.index(common)][::-1]
    return not any(k in shaped for k in path[1:-1])


def _adjacent_joints(model: pin.Model, shaped: set[int]) -> set[frozenset[int]]:
    """Pairs of joints (their rigid bodies) that are ``Adjacent`` (module docstring)."""
    joints = range(model.njoints)
    out = {frozenset((i, j)) for i, j in itertools.combinations(joints, 2)
           if _adjacent(model, shaped, i, j)}
    for k in joints:      # parents first: a telescope's inner stages inherit in turn
        if k in shaped and model.joints[k].shortname().startswith("JointModelP"):
            parent = int(model.parents[k])
            out |= {frozenset((g, k)) for g in joints
                    if g not in (k, parent) and frozenset((g, parent)) in out}
    return out


def collision_matrix(model: pin.Model, geometry: pin.GeometryModel, links: Sequence[str | None],
                     lower: np.ndarray, upper: np.ndarray, *, contact_distance: float = 0.0,
                     seed: int = SEED, always_samples: int = ALWAYS_SAMPLES,
                     always_share: float = ALWAYS_SHARE,
                     never_samples: int = NEVER_SAMPLES) -> CollisionMatrix:
    """The disabled link pairs of an arm (module docstring).

    Parameters
    ----------
    model : pinocchio.Model
        The arm's kinematics (fixed joints contracted, as Pinocchio reads a URDF).
    geometry : pinocchio.GeometryModel
        Its collision bodies.
    links : sequence of str or None
        The link of each geometry object (None: leave the object out, e.g. a held pipe,
        which is no link of the URDF).
    lower, upper : numpy.ndarray
        Joint limits the configurations are drawn within.
    contact_distance : float
        A pair closer than this [m] is in collision (module docstring).
    seed, always_samples, always_share, never_samples
        The sampling (module docstring).

    Returns
    -------
    CollisionMatrix
    """
    if not 0.0 < always_share <= 1.0 or always_samples < 1 or never_samples < 0:
        raise ValueError("collision_matrix: always_share must be in (0, 1] and the sample "
                         "counts positive")
    objs = list(geometry.geometryObjects)
    if len(links) != len(objs):
        raise ValueError(f"collision_matrix: {len(links)} link names for {len(objs)} bodies")
    order: list[str] = []
    joint_of: dict[str, int] = {}
    for o, link in zip(objs, links, strict=True):
        if link is None:
            continue
        if link not in joint_of:
            order.append(link)
            joint_of[link] = int(o.parentJoint)
    order.sort(key=lambda link: joint_of[link])     # proximal first (stable: file order)
    shaped = set(joint_of.values())
    adjacent = _adjacent_joints(model, shaped)
    reason: dict[tuple[str, str], str] = {}
    for a, b in itertools.combinations(order, 2):
        if frozenset((joint_of[a], joint_of[b])) in adjacent or joint_of[a] == joint_of[b]:
            reason[(a, b)] = ADJACENT
    candidates = [p for p in itertools.combinations(order, 2) if p not in reason]
    body_pairs, gm = _pair_geometry(objs, links, candidates)
    gd = gm.createData()
    for k in range(len(body_pairs)):
        gd.collisionRequests[k].security_margin = contact_distance
    data = model.createData()
    rng = np.random.default_rng(seed)
    lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)

    hit = _in_collision(model, data, gm, gd, default_configuration(lower, upper), body_pairs)
    for p in candidates:
        if p in hit:
            reason[p] = DEFAULT
    seen = set(hit)
    counts = dict.fromkeys(candidates, 0)
    for q in rng.uniform(lower, upper, size=(always_samples, len(lower))):
        for p in _in_collision(model, data, gm, gd, q, body_pairs):
            counts[p] += 1
            seen.add(p)
    for p in candidates:
        if p not in reason and counts[p] >= always_share * always_samples:
            reason[p] = ALWAYS
    unseen = sum(1 for p, _ in body_pairs if p not in seen)
    never_samples = min(never_samples, NEVER_PAIR_TESTS // max(unseen, 1))
    for start in range(0, never_samples, _CHUNK):
        active = [k for k, (p, _) in enumerate(body_pairs) if p not in seen]
        if not active:
            break
        for k, (p, _) in enumerate(body_pairs):
            if p in seen:
                gd.deactivateCollisionPair(k)
        n = min(_CHUNK, never_samples - start)
        for q in rng.uniform(lower, upper, size=(n, len(lower))):
            seen |= _in_collision(model, data, gm, gd, q, body_pairs, active)
    for p in candidates:
        if p not in reason and p not in seen:
            reason[p] = NEVER
    pairs = tuple(DisabledPair(a, b, reason[(a, b)])
                  for a, b in itertools.combinations(order, 2) if (a, b) in reason)
    return CollisionMatrix(pairs, seed, always_samples, always_share, never_samples,
                           contact_distance)


def _pair_geometry(objs, links, candidates):
    """A GeometryModel of the bodies with one collision pair per body pair of each
    candidate link pair; ((link pair, (body a, body b)) per collision pair, the model)."""
    gm = pin.GeometryModel()
    for o in objs:
        gm.addGeometryObject(pin.GeometryObject(o))
    bodies: dict[str, list[int]] = {}
    for k, link in enumerate(links):
        bodies.setdefault(link, []).append(k)
    body_pairs = []
    for a, b in candidates:
        for ia, ib in itertools.product(bodies[a], bodies[b]):
            gm.addCollisionPair(pin.CollisionPair(min(ia, ib), max(ia, ib)))
            body_pairs.append(((a, b), (ia, ib)))
    return body_pairs, gm


def _in_collision(model, data, gm, gd, q, body_pairs, active=None) -> set[tuple[str, str]]:
    """The link pairs with a body pair in collision at q (only pairs ``active``, if given)."""
    pin.computeCollisions(model, data, gm, gd, q, False)
    results = gd.collisionResults
    ks = range(len(body_pairs)) if active is None else active
    return {body_pairs[k][0] for k in ks if results[k].isCollision()}


__all__ = ["ADJACENT", "ALWAYS", "ALWAYS_SAMPLES", "ALWAYS_SHARE", "DEFAULT", "LEFT_OUT",
           "NEVER", "NEVER_PAIR_TESTS", "NEVER_SAMPLES", "REASONS", "SEED", "CollisionMatrix",
           "DisabledPair", "collision_matrix", "default_configuration"]

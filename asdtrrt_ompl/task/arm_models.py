"""Published arms for the generic-arms benchmark: example-robot-data's UR5 and Panda.

example-robot-data (the optional ``arms`` extra: ``pip install -e '.[arms]'``) ships URDF,
SRDF and mesh files under ``site-packages/cmeel.prefix/share/example-robot-data/robots/``
and no Python module; :func:`robot_data_share` finds that ``share`` folder (the package
directory Pinocchio resolves ``package://example-robot-data/...`` against), or returns None.

An arm is described by an :class:`ArmSpec` (files, locked joints, end-effector frame,
reach) and loaded by :func:`load_arm` into an :class:`ArmModel`, as a user would load it:

* ``pin.buildModelFromUrdf`` and ``pin.buildGeomFromUrdf(..., pin.COLLISION)`` (meshes are
  loaded by coal as ``BVHModelOBBRSS``);
* joints the planner does not move (the Panda's fingers) are locked at their value with
  ``pin.buildReducedModel``, so the state holds the arm joints only; their bodies stay, fixed
  to the link they hang from;
* self-collision pairs: every pair of bodies on different joints
  (``addAllCollisionPairs``) less the pairs the SRDF disables (``pin.removeCollisionPairs``),
  or, without an SRDF, less the pairs of adjacent links (one link's joint is the other's
  parent joint).

Lengths are metres, angles radians.
"""

from __future__ import annotations

import importlib.metadata
import sys
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pinocchio as pin

#: The folder under a ``share`` directory that holds example-robot-data's robots.
ROBOTS = Path("example-robot-data") / "robots"
#: What to tell a user who lacks the extra.
INSTALL_HINT = "pip install -e '.[arms]'"


def robot_data_share() -> Path | None:
    """The ``share`` folder of an installed example-robot-data (the folder that holds
    ``example-robot-data/robots``), or None when the package is not installed."""
    candidates = []
    try:
        dist = importlib.metadata.distribution("example-robot-data")
        candidates.append(Path(str(dist.locate_file("cmeel.prefix/share"))))
    except importlib.metadata.PackageNotFoundError:
        pass
    candidates += [Path(p) / "cmeel.prefix" / "share" for p in sys.path if p]
    for share in candidates:
        if (share / ROBOTS).is_dir():
            return share.resolve()
    return None


@dataclass(frozen=True)
class ArmSpec:
    """How to load one arm.

    Attributes
    ----------
    name : str
        Short name (``ur5``): the first part of the benchmark's experiment names.
    urdf : str
        The URDF file (absolute path).
    srdf : str or None
        The SRDF whose ``disable_collisions`` entries are removed from the self pairs; None:
        adjacent links only.
    package_dirs : tuple of str
        Where ``package://`` mesh references are resolved.
    locked : tuple of (str, float)
        Joints held fixed at a value (not part of the state).
    ee_frame : str
        The end-effector frame the queries place in the scenes' target regions.
    reach : float
        The arm's reach [m] (its datasheet's): the scenes are sized by it.
    description : str
        One line for summaries.
    """

    name: str
    urdf: str
    srdf: str | None
    package_dirs: tuple[str, ...]
    locked: tuple[tuple[str, float], ...]
    ee_frame: str
    reach: float
    description: str = ""

    def to_json(self) -> dict:
        """The spec as JSON-compatible data (:meth:`from_json` reads it back)."""
        return {"name": self.name, "urdf": self.urdf, "srdf": self.srdf,
                "package_dirs": list(self.package_dirs),
                "locked": [[j, float(v)] for j, v in self.locked], "ee_frame": self.ee_frame,
                "reach": float(self.reach), "description": self.description}

    @classmethod
    def from_json(cls, data: dict) -> ArmSpec:
        return cls(data["name"], data["urdf"], data["srdf"], tuple(data["package_dirs"]),
                   tuple((str(j), float(v)) for j, v in data["locked"]), data["ee_frame"],
                   float(data["reach"]), data.get("description", ""))


#: The catalogue: paths relative to ``share/example-robot-data/robots``; reach from the
#: makers' datasheets (UR5 850 mm, Panda 855 mm).  The Panda's fingers are locked at the
#: SRDF's ``default`` group state (0.001 m).
CATALOGUE: dict[str, ArmSpec] = {
    "ur5": ArmSpec("ur5", "ur_description/urdf/ur5_robot.urdf", "ur_description/srdf/ur5.srdf",
                   (), (), "tool0", 0.85, "UR5, 6 joints (limits of ur5_robot.urdf)"),
    "panda": ArmSpec("panda", "panda_description/urdf/panda.urdf",
                     "panda_description/srdf/panda.srdf", (),
                     (("panda_finger_joint1", 0.001), ("panda_finger_joint2", 0.001)),
                     "panda_hand_tcp", 0.855, "Panda, 7 arm joints (fingers locked)"),
}


def catalogue_arm(name: str, share: str | Path) -> ArmSpec:
    """The catalogued arm ``name`` with its files under ``share`` (:func:`robot_data_share`).

    Raises
    ------
    ValueError
        For a name not in :data:`CATALOGUE` (listing the known ones).
    """
    if name not in CATALOGUE:
        raise ValueError(f"unknown arm {name!r}; known arms: {', '.join(CATALOGUE)}")
    spec = CATALOGUE[name]
    robots = Path(share) / ROBOTS
    return replace(spec, urdf=str(robots / spec.urdf),
                   srdf=None if spec.srdf is None else str(robots / spec.srdf),
                   package_dirs=(str(Path(share)),))


@dataclass(frozen=True, eq=False)
class ArmModel:
    """A loaded arm (:func:`load_arm`): the kinematic model, its bodies and self pairs.

    Attributes
    ----------
    spec : ArmSpec
    model : pinocchio.Model
        The arm joints only (locked joints removed).
    geometry : pinocchio.GeometryModel
        The robot's collision bodies with the self pairs as its collision pairs.
    ee_frame_id : int
    lower, upper : numpy.ndarray
        Joint limits [rad or m], the state space's bounds.
    """

    spec: ArmSpec
    model: pin.Model
    geometry: pin.GeometryModel
    ee_frame_id: int
    lower: np.ndarray
    upper: np.ndarray

    @property
    def dimension(self) -> int:
        return int(self.model.nq)

    def self_pairs(self) -> list[tuple[str, str]]:
        """The self pairs checked, by geometry name."""
        objs = self.geometry.geometryObjects
        return [(objs[p.first].name, objs[p.second].name) for p in self.geometry.collisionPairs]


def load_arm(spec: ArmSpec) -> ArmModel:
    """Load ``spec`` (module docstring).

    Raises
    ------
    ValueError
        One line: a missing file, an unknown locked joint or end-effector frame, or a joint
        the state space cannot hold (one whose configuration is not one value).
    """
    for what, path in (("URDF", spec.urdf), ("SRDF", spec.srdf)):
        if path is not None and not Path(path).is_file():
            raise ValueError(f"arm {spec.name}: {what} file not found: {path}")
    model = pin.buildModelFromUrdf(spec.urdf)
    geometry = pin.buildGeomFromUrdf(model, spec.urdf, pin.COLLISION,
                                     package_dirs=list(spec.package_dirs))
    if spec.locked:
        q = pin.neutral(model)
        ids = []
        for joint, value in spec.locked:
            if not model.existJointName(joint):
                raise ValueError(f"arm {spec.name}: no joint {joint!r} to lock")
            jid = model.getJointId(joint)
            q[model.joints[jid].idx_q] = value
            ids.append(jid)
        model, geometry = pin.buildReducedModel(model, geometry, ids, q)
    if model.nq != model.nv:
        raise ValueError(f"arm {spec.name}: a joint has {model.nq} configuration values for "
                         f"{model.nv} velocities (continuous joint?); a RealVectorStateSpace "
                         "needs one value per joint")
    if not model.existFrame(spec.ee_frame):
        raise ValueError(f"arm {spec.name}: no frame {spec.ee_frame!r} for the end effector")
    geometry.addAllCollisionPairs()
    if spec.srdf is not None:
        pin.removeCollisionPairs(model, geometry, spec.srdf)
    else:
        _remove_adjacent_pairs(model, geometry)
    lower = np.array(model.lowerPositionLimit, dtype=float)
    upper = np.array(model.upperPositionLimit, dtype=float)
    if not np.all(np.isfinite(lower) & np.isfinite(upper) & (upper > lower)):
        raise ValueError(f"arm {spec.name}: every joint needs finite limits lower < upper")
    return ArmModel(spec, model, geometry, model.getFrameId(spec.ee_frame), lower, upper)


def _remove_adjacent_pairs(model: pin.Model, geometry: pin.GeometryModel) -> None:
    """Drop the pairs of bodies on adjacent links (one's joint is the other's parent)."""
    objs = geometry.geometryObjects
    for pair in list(geometry.collisionPairs):
        a, b = objs[pair.first].parentJoint, objs[pair.second].parentJoint
        if model.parents[a] == b or model.parents[b] == a:
            geometry.removeCollisionPair(pair)


__all__ = ["CATALOGUE", "INSTALL_HINT", "ArmModel", "ArmSpec", "catalogue_arm", "load_arm",
           "robot_data_share"]

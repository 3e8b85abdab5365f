"""Numerical inverse kinematics of a six-joint Pinocchio chain, from several seeds.

Closed-loop IK on the SE(3) log error: with ``e = log(oMf⁻¹ oMdes)`` (the TCP's pose error in
its own frame) and the frame Jacobian J, the step is the damped least-squares solution of
``-Jlog6(e⁻¹) J dq = -e`` (Pinocchio's own example of CLIK), integrated and clipped to the
joint limits after every step, so every iterate and every answer respects the limits.

:func:`solve_from_seeds` runs it from the reference configuration (if any), the middle of
the limits and :data:`RANDOM_SEEDS` configurations drawn from ``numpy.random.default_rng``
(:data:`SEED`): the same pose always gets the same solutions, and the seeds are spread
enough to find the arm's branches (the caller adds the other wrist branch of each solution
where the wrist has a closed form).

Units are SI (m, rad).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

#: Random seeds per pose (besides the reference and the middle of the limits).
RANDOM_SEEDS = 24

#: Seed of the numpy Generator that draws them.
SEED = 20

#: Converged when |log error| (m and rad together) is below this.
TOLERANCE = 1e-10

#: Most CLIK iterations per seed.
MAX_ITERATIONS = 200

#: Damping λ of the least-squares step (J Jᵀ + λ I).
DAMPING = 1e-8

#: A seed is given up when its error has not halved over this many iterations (it is stuck
#: on a joint limit or in a local minimum; a converging seed halves it every iteration).
STALL_WINDOW = 20

#: Longest step [rad or m, infinity norm]: keeps the iteration inside one basin.
MAX_STEP = 0.5

#: Two solutions closer than this in every joint are one.
DEDUP_TOL = 1e-6


def clik(model: pin.Model, data: pin.Data, frame_id: int, T: np.ndarray, q0: np.ndarray,
         lower: np.ndarray, upper: np.ndarray, *, tol: float = TOLERANCE,
         max_iter: int = MAX_ITERATIONS, damping: float = DAMPING) -> np.ndarray | None:
    """CLIK from ``q0`` to the world pose ``T`` (4x4) of frame ``frame_id``, or None."""
    target = pin.SE3(np.asarray(T[:3, :3], dtype=float), np.asarray(T[:3, 3], dtype=float))
    q = np.clip(np.asarray(q0, dtype=float), lower, upper)
    history: list[float] = []
    for _ in range(max_iter):
        pin.forwardKinematics(model, data, q)
        oMf = pin.updateFramePlacement(model, data, frame_id)
        fMd = oMf.actInv(target)
        err = pin.log(fMd).vector
        size = float(np.linalg.norm(err))
        if size < tol:
            return q
        history.append(size)
        if len(history) > STALL_WINDOW and size > 0.5 * history[-1 - STALL_WINDOW]:
            return None
        J = pin.computeFrameJacobian(model, data, q, frame_id, pin.LOCAL)
        J = -pin.Jlog6(fMd.inverse()) @ J
        dq = -J.T @ np.linalg.solve(J @ J.T + damping * np.eye(6), err)
        big = float(np.max(np.abs(dq)))
        if big > MAX_STEP:
            dq *= MAX_STEP / big
        q = np.clip(pin.integrate(model, q, dq), lower, upper)
    return None


def seeds(lower: np.ndarray, upper: np.ndarray, q_ref: np.ndarray | None) -> list[np.ndarray]:
    """The deterministic start configurations of :func:`solve_from_seeds`."""
    rng = np.random.default_rng(SEED)
    out = [] if q_ref is None else [np.asarray(q_ref, dtype=float)]
    out.append(0.5 * (lower + upper))
    out += list(rng.uniform(lower, upper, size=(RANDOM_SEEDS, len(lower))))
    return out


def dedup(solutions: list[np.ndarray]) -> list[np.ndarray]:
    """The solutions with near-duplicates (:data:`DEDUP_TOL`) left out, first kept."""
    out: list[np.ndarray] = []
    for q in solutions:
        if all(np.max(np.abs(q - p)) > DEDUP_TOL for p in out):
            out.append(q)
    return out


def solve_from_seeds(model: pin.Model, data: pin.Data, frame_id: int, T: np.ndarray,
                     lower: np.ndarray, upper: np.ndarray,
                     q_ref: np.ndarray | None = None) -> list[np.ndarray]:
    """Every distinct converged CLIK solution within the limits, from :func:`seeds`."""
    found = [clik(model, data, frame_id, T, q0, lower, upper)
             for q0 in seeds(lower, upper, q_ref)]
    return dedup([q for q in found if q is not None])


__all__ = ["DAMPING", "MAX_ITERATIONS", "RANDOM_SEEDS", "SEED", "STALL_WINDOW", "TOLERANCE",
           "clik", "dedup",
           "seeds", "solve_from_seeds"]

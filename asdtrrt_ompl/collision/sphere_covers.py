"""The sphere covers of a checker's bodies, stacked so one product places them all.

Every body is covered by a chain of spheres whose centres are fixed in its joint frame
(:func:`~asdtrrt_ompl.collision.shapes.sphere_cover`); :class:`SphereCover` stacks the chains
of the bodies that have env or cloud pairs, so one matrix product with the stacked joint
placements gives every world centre.  It is the robot's side of the cheap lower bounds
(:mod:`asdtrrt_ompl.collision.bounds`); the scene's side is
:mod:`asdtrrt_ompl.collision.obstacles`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.shapes import SPHERE_COVER_SLACK, cover_slack, sphere_cover


@dataclass(frozen=True, eq=False)
class SphereCover:
    """The sphere chains of the active bodies (those with env or cloud pairs), stacked.

    Attributes
    ----------
    active : numpy.ndarray
        Body index (in the checker's ``body_names``) of each active row.
    joints : tuple of int
        Parent joints of the active bodies (``(0,)`` if none), in the column order of ``A``.
    A : numpy.ndarray
        ``(n_spheres, 4 len(joints))``: sphere centres in their joint frame, homogeneous,
        so ``A @ [oMi[j][:3].T for j in joints]`` is the world centres.
    rho : numpy.ndarray
        Sphere radii.
    starts, ends : numpy.ndarray
        Per active row, its spheres' slice.
    row : numpy.ndarray
        Active row of each sphere.
    slack : numpy.ndarray
        Per body (every body, 0 if inactive): the cover's reach beyond the body
        (:func:`cover_slack`, a tuning figure).
    """

    active: np.ndarray
    joints: tuple[int, ...]
    A: np.ndarray
    rho: np.ndarray
    starts: np.ndarray
    ends: np.ndarray
    row: np.ndarray
    slack: np.ndarray

    @classmethod
    def build(cls, robot_objs: Sequence[pin.GeometryObject], active: list[int]) -> SphereCover:
        """Covers (:func:`sphere_cover`) of the bodies ``active`` (indices in ``robot_objs``)."""
        joints = sorted({int(robot_objs[b].parentJoint) for b in active}) or [0]
        jpos = {j: i for i, j in enumerate(joints)}
        rows, radii, starts, slack = [], [], [], np.zeros(len(robot_objs))
        n_sph = 0
        for b in active:
            c, r = sphere_cover(robot_objs[b].geometry, SPHERE_COVER_SLACK)
            P = robot_objs[b].placement
            starts.append(n_sph)
            n_sph += len(r)
            blk = np.zeros((len(r), 4 * len(joints)))
            j = jpos[int(robot_objs[b].parentJoint)]
            blk[:, 4 * j:4 * j + 3] = c @ np.array(P.rotation).T + np.array(P.translation)
            blk[:, 4 * j + 3] = 1.0
            rows.append(blk)
            radii.append(r)
            slack[b] = cover_slack(robot_objs[b].geometry, r)
        starts = np.array(starts, dtype=int)
        ends = np.append(starts[1:], n_sph).astype(int)
        return cls(active=np.array(active, dtype=int), joints=tuple(joints),
                   A=np.concatenate(rows) if rows else np.zeros((0, 4 * len(joints))),
                   rho=np.concatenate(radii) if radii else np.zeros(0),
                   starts=starts, ends=ends,
                   row=np.repeat(np.arange(len(active)), ends - starts), slack=slack)

    def centres(self, oMi) -> np.ndarray:
        """World centres of every sphere, given the joint placements ``data.oMi``."""
        return self.A @ np.concatenate([oMi[j].homogeneous[:3].T for j in self.joints])


__all__ = ["SphereCover"]

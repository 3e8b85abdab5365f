"""A six-joint URDF chain as Pinocchio reads it: the model, the geometry, batched kinematics.

:func:`load_chain` builds the Pinocchio model (``pin.buildModelFromUrdf``) and its collision
geometry (``pin.buildGeomFromUrdf``, meshes looked up beside the URDF and one directory up for
``package://``) and checks what the rest of the package relies on: a link tree within the
bounds of :mod:`asdtrrt_ompl.problem.urdf_tree` (checked again before Pinocchio reads the
file, which may have changed since the problem was read), six one-dimensional joints in a
chain (joint k's parent is joint k - 1), named and limited as the problem read them, finite
placements, and collision geometry that can be used
(:func:`~asdtrrt_ompl.model.geometry_checks.geometry_fault`: a mesh with a NaN vertex would
otherwise be "in collision" everywhere).  :class:`ChainKinematics` is the same forward
kinematics in numpy for many configurations at once: each joint is its fixed placement in
its parent followed by a rotation about (or a translation along) a constant local axis.

Units are SI (m, rad).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.errors import ProblemError, quoted
from asdtrrt_ompl.model.geometry_checks import geometry_fault, native_stderr_held
from asdtrrt_ompl.model.kinematics import to_matrix
from asdtrrt_ompl.problem.urdf_tree import link_tree, read_robot_xml

#: Pinocchio joint models of one revolute / prismatic degree of freedom.
REVOLUTE_MODELS = ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned")
PRISMATIC_MODELS = ("JointModelPX", "JointModelPY", "JointModelPZ",
                    "JointModelPrismaticUnaligned")


def _first_line(exc: BaseException) -> str:
    """The line that says what went wrong (coal's loader errors start with its source file
    and say it on a ``message:`` line)."""
    lines = [s.strip() for s in str(exc).strip().splitlines() if s.strip()]
    said = [s[len("message:"):].strip() for s in lines if s.startswith("message:")]
    return said[0] if said else (lines[0] if lines else type(exc).__name__)


def load_chain(urdf: Path, joint_names, where: str = "robot.urdf"):
    """Pinocchio model and collision geometry of a URDF arm, checked (module docstring).

    What the C++ readers write to standard error while they read is held back, and dropped
    when the file is refused (the one-line error says what was wrong).

    Raises
    ------
    ValueError
        One line starting ``<where>: <urdf>:``.
    """
    head = f"{where}: {urdf}"
    try:                        # the tree Pinocchio's recursive reader would walk, bounded
        root = read_robot_xml(Path(urdf))
        link_tree(root)
    except ProblemError as exc:
        text = str(exc)
        raise ValueError(f"{where}: {text}" if text.startswith(str(urdf)) else
                         f"{head}: {text}") from None
    with native_stderr_held() as held:
        try:
            model = _model(urdf, joint_names, head)
            geometry = _geometry(model, urdf, head)
            _check_geometry(root, model, geometry, head)
        except ValueError:
            held.drop()
            raise
    return model, geometry


def _model(urdf: Path, joint_names, head: str) -> pin.Model:
    try:
        model = pin.buildModelFromUrdf(str(urdf))
    except (RuntimeError, ValueError) as exc:
        raise ValueError(f"{head}: Pinocchio cannot read it ({_first_line(exc)})") from None
    if not all(np.isfinite(model.jointPlacements[k].homogeneous).all()
               for k in range(model.njoints)):
        raise ValueError(f"{head}: a joint's <origin> is not finite")
    if model.njoints != 7 or model.nq != 6 or model.nv != 6:
        raise ValueError(f"{head}: Pinocchio reads {model.njoints - 1} joints with "
                         f"{model.nq} position variables, expected 6 one-dimensional joints")
    for k in range(1, 7):
        if model.parents[k] != k - 1:
            raise ValueError(f"{head}: joint {quoted(model.names[k])} does not follow joint "
                             f"{quoted(model.names[k - 1])}: the joints must form one chain")
        kind = model.joints[k].shortname()
        if kind not in REVOLUTE_MODELS + PRISMATIC_MODELS:
            raise ValueError(f"{head}: joint {quoted(model.names[k])} is a {kind}, expected a "
                             "revolute or prismatic joint")
    names = tuple(model.names[k] for k in range(1, 7))
    if names != tuple(joint_names):
        raise ValueError(f"{head}: Pinocchio orders the joints {quoted(list(names), 200)}, "
                         f"the chain to the TCP is {quoted(list(joint_names), 200)}")
    return model


def _geometry(model: pin.Model, urdf: Path, head: str) -> pin.GeometryModel:
    dirs = [str(urdf.parent.parent), str(urdf.parent)]
    try:
        return pin.buildGeomFromUrdf(model, str(urdf), pin.COLLISION, package_dirs=dirs)
    except (RuntimeError, ValueError, OSError) as exc:
        raise ValueError(f"{head}: a collision geometry cannot be loaded "
                         f"({_first_line(exc)})") from None


def _check_geometry(root, model: pin.Model, geometry: pin.GeometryModel, head: str) -> None:
    """Every ``<collision>`` of the file read (urdfdom drops one it cannot parse, such as a
    radius of "nan", with a line on standard error only), and each one usable."""
    read: dict[str, int] = {}
    for obj in geometry.geometryObjects:
        link = model.frames[obj.parentFrame].name
        read[link] = read.get(link, 0) + 1
    for el in root.findall("link"):
        given = len(el.findall("collision"))
        name = el.get("name")
        if read.get(name, 0) < given:
            raise ValueError(f"{head}: link {quoted(name)}: {given - read.get(name, 0)} of its "
                             f"{given} <collision> elements cannot be read (a size or "
                             "<origin> that is not a number?)")
    for obj in geometry.geometryObjects:
        fault = geometry_fault(obj)
        if fault is not None:
            raise ValueError(f"{head}: {fault}")


@dataclass(frozen=True)
class JointAxis:
    """Joint k of the chain: its placement in joint k - 1 (4x4), its unit local axis, kind."""

    placement: np.ndarray
    axis: np.ndarray
    revolute: bool


def joint_axes(model: pin.Model) -> tuple[JointAxis, ...]:
    """Placement, local axis and kind of joints 1..6 (from the joint's motion subspace)."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    out = []
    for k in range(1, 7):
        revolute = model.joints[k].shortname() in REVOLUTE_MODELS
        S = np.asarray(data.joints[k].S).reshape(6)
        axis = S[3:] if revolute else S[:3]
        out.append(JointAxis(to_matrix(model.jointPlacements[k]), axis / np.linalg.norm(axis),
                             revolute))
    return tuple(out)


def _motions(axis: JointAxis, q: np.ndarray) -> np.ndarray:
    """(N, 4, 4) motions of one joint at values q (N,): Rodrigues' rotation or a slide."""
    n = len(q)
    M = np.zeros((n, 4, 4))
    M[:, 3, 3] = 1.0
    if not axis.revolute:
        M[:, :3, :3] = np.eye(3)
        M[:, :3, 3] = q[:, None] * axis.axis
        return M
    x, y, z = axis.axis
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    s, c = np.sin(q)[:, None, None], np.cos(q)[:, None, None]
    M[:, :3, :3] = np.eye(3) + s * K + (1.0 - c) * (K @ K)
    return M


class ChainKinematics:
    """Forward kinematics of joints 1..6 and a frame on joint 6, many configurations at once.

    Parameters
    ----------
    model : pinocchio.Model
        A chain checked by :func:`load_chain`.
    tip : numpy.ndarray
        4x4 placement of the end frame (the TCP) in joint 6.
    """

    def __init__(self, model: pin.Model, tip: np.ndarray):
        self.axes = joint_axes(model)
        self.tip = np.asarray(tip, dtype=float)

    def joints(self, Q: np.ndarray, upto: int = 6) -> np.ndarray:
        """World placements of joints 1..``upto``: shape (N, upto, 4, 4)."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        n = len(Q)
        T = np.broadcast_to(np.eye(4), (n, 4, 4))
        out = np.empty((n, upto, 4, 4))
        for k in range(upto):
            ax = self.axes[k]
            T = (T @ ax.placement) @ _motions(ax, Q[:, k])
            out[:, k] = T
        return out

    def tcp(self, Q: np.ndarray) -> np.ndarray:
        """World TCP poses, shape (N, 4, 4)."""
        return self.joints(Q)[:, 5] @ self.tip


__all__ = ["ChainKinematics", "JointAxis", "PRISMATIC_MODELS", "REVOLUTE_MODELS",
           "joint_axes", "load_chain"]

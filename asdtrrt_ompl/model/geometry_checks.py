"""Whether a loaded collision geometry can be used, and coal's own complaints held back.

:func:`geometry_fault` says, in a few words naming the body and its mesh file, what makes a
geometry object unusable: a placement that is not finite; a primitive with a size that is
not finite and positive; a mesh with no triangle, a vertex that is not finite (a NaN vertex
makes every distance NaN, which the checker reads as a collision everywhere), a vertex
farther than :data:`MAX_MESH_COORDINATE` from its link's origin, or all its vertices in one
point.

:func:`native_stderr_held` keeps what the C++ libraries write to the process's standard
error while a geometry loads (coal's OBB fit writes "eigen: too many iterations in Jacobi
transform" for every NaN vertex): released when the load succeeds, dropped when the load is
refused, whose one-line error says it all.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.errors import quoted

#: Farthest a mesh vertex may lie from its link's origin [m] (an arm is a few metres; a
#: mesh in millimetres mistaken for metres is a thousand times too large).
MAX_MESH_COORDINATE = 1000.0

#: Longest mesh path quoted in a message [characters].
MESH_PATH_CHARS = 300

#: The primitives' sizes, by attribute.
_SIZES = {coal.Sphere: ("radius",), coal.Cylinder: ("radius", "halfLength"),
          coal.Capsule: ("radius", "halfLength"), coal.Cone: ("radius", "halfLength")}


def geometry_fault(obj: pin.GeometryObject) -> str | None:
    """What makes ``obj`` unusable (module docstring), or None."""
    name = quoted(obj.name, 40)
    if not np.isfinite(obj.placement.homogeneous).all():
        return f"body {name}: its <origin> is not finite"
    g = obj.geometry
    if isinstance(g, coal.BVHModelBase):
        return _mesh_fault(g, f"body {name}: mesh {quoted(obj.meshPath, MESH_PATH_CHARS)}")
    if isinstance(g, coal.Box):
        sizes = [2.0 * float(v) for v in np.asarray(g.halfSide)]
    else:
        sizes = [float(getattr(g, a)) for a in _SIZES.get(type(g), ())]
    if not all(np.isfinite(v) and v > 0.0 for v in sizes):
        return f"body {name}: a size of its {type(g).__name__.lower()} is not a positive number"
    return None


def _mesh_fault(g: coal.BVHModelBase, what: str) -> str | None:
    if g.num_tris < 1 or g.num_vertices < 3:
        return f"{what}: no triangle"
    vertices = np.asarray(g.vertices(), dtype=float).reshape(-1, 3)
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        return (f"{what}: {int(bad.sum())} of its {len(vertices)} vertices are not finite "
                f"(the first is vertex {int(np.argmax(bad))})")
    far = float(np.abs(vertices).max())
    if far > MAX_MESH_COORDINATE:
        return (f"{what}: a vertex {far:.3g} m from its link's origin (at most "
                f"{MAX_MESH_COORDINATE:g} m; a mesh in mm needs <mesh scale=\"0.001 0.001 "
                "0.001\">)")
    if float(np.ptp(vertices, axis=0).max()) == 0.0:
        return f"{what}: all its vertices are one point"
    return None


class _Held:
    """What :func:`native_stderr_held` caught; :meth:`drop` forgets it."""

    def __init__(self):
        self.dropped = False

    def drop(self) -> None:
        self.dropped = True


@contextlib.contextmanager
def native_stderr_held():
    """Hold what is written to file descriptor 2 inside the block (module docstring);
    yields an object whose ``drop()`` forgets it."""
    held = _Held()
    try:
        saved = os.dup(2)
    except OSError:                      # no standard error to hold
        yield held
        return
    sys.stderr.flush()
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield held
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            if not held.dropped:
                sink.seek(0)
                caught = sink.read()
                if caught:
                    os.write(2, caught)


__all__ = ["MAX_MESH_COORDINATE", "geometry_fault", "native_stderr_held"]

"""The plan as a 3-D replay: one self-contained HTML page that opens offline in a browser.

The page is meshcat's three.js viewer (the ``main.min.js`` bundle that the ``meshcat``
package ships, inlined) followed by the scene as meshcat commands: the arm (its collision
bodies, placed by Pinocchio's ``MeshcatVisualizer``), the pipe, the scene's primitives, the
point cloud (at most :data:`~asdtrrt_ompl.outputs.cloud_sample.REPLAY_MAX_POINTS` of its
points, voxel-sampled beyond, as the legend says: :func:`replay_cloud`), the TCP path and
the traces of the pipe's two ends while it is carried (the paper's Fig 13), and one
animation key per trajectory row.  The viewer's control panel
(top right, *Animations > default*) plays, pauses and scrubs (*time*, in seconds).
Obstacles are coloured by class (:mod:`asdtrrt_ompl.model.scene_classes`); the page
(:mod:`asdtrrt_ompl.outputs.replay_page`) adds a legend, the clock with the task phase
(:func:`task_phases`), obstacle names under the pointer, and, where the plan's
``summary.json`` records it (``min_clearance_at``), the moment of least clearance: a magenta
segment between the two closest points of that body and obstacle, drawn on top of every
body (:data:`ON_TOP`), and a flag on the clock.  :data:`COLORS` is the palette.

No meshcat server is started: :class:`_Recorder` stands in for meshcat's ZMQ window and
keeps the commands, which the page decodes and runs in order at load time (the server's
own static export fetches each one asynchronously, in no guaranteed order).  Object ids are
numbered, so the same plan gives the same page byte for byte.

The bundle's licence notices (three.js and friends, MIT / BSD, as meshcat ships them in
``main.min.js.LICENSE.txt``) are inlined with it.

Layout of the viewer tree (the tests rely on it)::

    /meshcat/replay                 the world frame, shifted so that the orbit centre
      robot/visuals/<body>          is the task's centre (see :func:`_camera`)
      pipe                          the pipe: in the bin until the grasp, then held
      scene/<object>                every primitive of the scene but the grasp pipe
      point_cloud
      traces/tcp, traces/pipe_end_a, traces/pipe_end_b
      key_poses/<name>              a small ball at each key pose's TCP
      least_clearance               the closest points at the least-clearance moment
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.files import write_atomic
from asdtrrt_ompl.model.scene import GRASP_PIPE, SHELL_NAMES
from asdtrrt_ompl.model.scene_classes import CLASS_RGBA, obstacle_class
from asdtrrt_ompl.outputs import replay_page
from asdtrrt_ompl.outputs.cloud_sample import REPLAY_MAX_POINTS, CloudSample, voxel_sample

# The least-clearance moment, shared with the ROS 2 bag (re-exported: the replay's API).
from asdtrrt_ompl.outputs.least_clearance import clearance_from_summary, closest_points

#: Root of everything this page draws in meshcat's tree.
ROOT = "replay"

#: The replay's palette (0xRRGGBB), every colour it draws but the obstacles' (by class,
#: :data:`~asdtrrt_ompl.model.scene_classes.CLASS_RGBA`) and the cloud's height shading.
#: No two entries are alike, and none of the legend's is like an obstacle class's
#: (``tests/outputs/test_replay_palette.py`` measures their CIELAB distances): the arm in
#: greens and grey, the gripper red, the pipe orange as in the pictures, the TCP path (and
#: the key-pose balls on it) black, the pipe's end A blue and end B pink -- the installed
#: pipes are purple -- and the least-clearance marker magenta.
COLORS = {"column": 0x4D4D4D, "outer_boom": 0x2CA02C, "inner_boom": 0x5BC85B,
          "wrist": 0x1F6F1F, "gripper": 0xD62728, "pipe": 0xFF7F0E, "tcp": 0x111111,
          "pipe_end_a": 0x1F3FFF, "pipe_end_b": 0xE377C2, "least_clearance": 0xFF00FF}

#: three.js ``renderOrder`` of the least-clearance marker: drawn after everything else,
#: and with its material's depth test off, so that no body (the pipe end it touches, most
#: often) hides it.
ON_TOP = 1000

#: Task phases the clock shows: before the grasp, carried to the placing pose d, placing.
PHASES = ("free", "carried", "placing")
#: Largest distance [m] between a carried sample's TCP and key pose d's for the placing
#: phase to start there (the trajectory passes through d at one of its knots).
PLACING_TOLERANCE = 0.05

#: Opacity of the roadway's floor, roof and walls: they must not hide the arm from any side.
SHELL_OPACITY = 0.12

#: Diameter [m] of the drawn cloud points.
POINT_SIZE = 0.04


class _Recorder:
    """A meshcat window that keeps the lowered commands instead of sending them."""

    def __init__(self) -> None:
        self.commands: list[bytes] = []
        self._ids = 0

    def _uuid(self) -> str:
        self._ids += 1
        # A fixed-format id (three.js only needs it unique within the page).
        return f"00000000-0000-4000-8000-{self._ids:012d}"

    def send(self, command) -> None:
        import umsgpack
        from meshcat.commands import SetObject

        if isinstance(command, SetObject):
            obj = command.object
            for element in (obj, getattr(obj, "geometry", None), getattr(obj, "material", None)):
                if element is not None and hasattr(element, "uuid"):
                    element.uuid = self._uuid()
        self.commands.append(umsgpack.packb(command.lower()))


def _import_meshcat():
    """``meshcat`` (its server module warns about a pyzmq API it imports; we use no server)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import meshcat
        import meshcat.visualizer  # noqa: F401
    return meshcat


def _viewer_js() -> str:
    """meshcat's viewer bundle, preceded by its licence notices (JavaScript comments)."""
    dist = Path(_import_meshcat().__file__).parent / "viewer" / "dist"
    notices = dist / "main.min.js.LICENSE.txt"
    head = notices.read_text(encoding="utf-8") if notices.is_file() else ""
    return head + "\n" + (dist / "main.min.js").read_text(encoding="utf-8")


def _primitive(geometry: coal.CollisionGeometry):
    """The meshcat geometry of a coal primitive (Pinocchio's conversion)."""
    from pinocchio.visualize.meshcat_visualizer import loadPrimitive

    return loadPrimitive(pin.GeometryObject("shape", 0, pin.SE3.Identity(), geometry))


def _class_color(cls: str) -> int:
    r, g, b, _ = CLASS_RGBA[cls]
    return (round(255 * r) << 16) | (round(255 * g) << 8) | round(255 * b)


def task_phases(times, pipe_attached, tcp, key_points) -> list[tuple[float, float, str]]:
    """``[(t0, t1, phase), ...]`` over the samples: ``free`` before the grasp, ``carried``
    after it, ``placing`` from the carried sample nearest key pose ``d``'s TCP (within
    :data:`PLACING_TOLERANCE`; the last straight segment d -> e lays the pipe on the
    bracket) to the end."""
    times = np.asarray(times, dtype=float)
    attached = np.asarray(pipe_attached, dtype=bool)
    phase = np.where(attached, 1, 0)
    d = (key_points or {}).get("d")
    if d is not None and attached.any():
        gap = np.linalg.norm(np.asarray(tcp)[attached] - np.asarray(d), axis=1)
        if gap.min() <= PLACING_TOLERANCE:
            first = np.flatnonzero(attached)[int(np.argmin(gap))]
            phase[first:] = np.where(attached[first:], 2, phase[first:])
    out = []
    start = 0
    for i in range(1, len(times) + 1):
        if i == len(times) or phase[i] != phase[start]:
            out.append((float(times[start]), float(times[i - 1] if i == len(times)
                                                     else times[i]), PHASES[phase[start]]))
            start = i
    return out


def _material(color: int, opacity: float = 1.0):
    import meshcat.geometry as mg

    if opacity < 1.0:
        # Transparent surfaces that do not write depth: what lies behind them stays visible
        # whatever order three.js draws them in.
        return mg.MeshPhongMaterial(color=color, opacity=opacity, transparent=True,
                                    depthWrite=False)
    return mg.MeshPhongMaterial(color=color)


def _line(points: np.ndarray, color: int, *, material=None):
    import meshcat.geometry as mg

    return mg.Line(mg.PointsGeometry(np.asarray(points, dtype=np.float32).T),
                   material or mg.LineBasicMaterial(color=color, linewidth=2.0))


def _on_top(obj):
    """``obj`` (a meshcat object) drawn over everything: :data:`ON_TOP` as its three.js
    ``renderOrder`` (meshcat's ``Object`` has no field for it: added to what it lowers)."""
    lower = obj.lower

    def lowered():
        data = lower()
        data["object"]["renderOrder"] = ON_TOP
        return data

    obj.lower = lowered
    return obj


def _marker_materials(color: int):
    """(line, surface) materials of the least-clearance marker: unlit, not depth-tested
    and transparent (three.js draws transparent objects last, then by ``renderOrder``)."""
    import meshcat.geometry as mg

    on_top = {"depthTest": False, "depthWrite": False, "transparent": True}
    return (mg.LineBasicMaterial(color=color, linewidth=3.0, **on_top),
            mg.MeshBasicMaterial(color=color, **on_top))


def _pipe_placements(robot, scene, q: np.ndarray, attached: np.ndarray) -> np.ndarray:
    """World placement (N, 4, 4) of the pipe: in the bin before the grasp, then held."""
    cm = robot.collision_model
    gid = cm.getGeometryId("pipe")
    data, gdata = robot.model.createData(), cm.createData()
    rest = scene.object(GRASP_PIPE).placement.homogeneous
    out = np.empty((len(q), 4, 4))
    for i, (qi, held) in enumerate(zip(q, attached, strict=True)):
        if held:
            pin.forwardKinematics(robot.model, data, qi)
            pin.updateGeometryPlacements(robot.model, data, cm, gdata)
            out[i] = gdata.oMg[gid].homogeneous
        else:
            out[i] = rest
    return out


def _camera(viewer, centre: np.ndarray, eye: np.ndarray) -> None:
    """Orbit about ``centre`` from ``eye`` (world points [m]).

    meshcat's orbit controls turn about the origin of its own world, and its camera sits in
    a frame rotated +90 deg about x (three.js is y-up): the replay's root is therefore
    shifted by ``-centre``, and the camera placed at ``R_x(-90 deg) (eye - centre)``.
    """
    viewer[ROOT].set_transform(pin.SE3(np.eye(3), -np.asarray(centre)).homogeneous)
    d = np.asarray(eye, dtype=float) - np.asarray(centre, dtype=float)
    viewer["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(d[0]), float(d[2]), float(-d[1])])
    viewer["/Grid"].set_property("visible", False)
    viewer["/Axes"].set_property("visible", False)


def replay_cloud(scene) -> CloudSample:
    """The points of ``scene``'s cloud the replay draws: at most
    :data:`~asdtrrt_ompl.outputs.cloud_sample.REPLAY_MAX_POINTS`, voxel-sampled beyond."""
    sample = voxel_sample(scene.points, REPLAY_MAX_POINTS)
    stats = getattr(scene, "cloud", None)
    if stats is None or stats.raw_points == sample.total:
        return sample
    return dataclasses.replace(sample, scanned=int(stats.raw_points))


def replay_commands(robot, scene, times, q, pipe_attached, *,
                    key_points: Mapping[str, np.ndarray] | None = None,
                    clearance: Mapping | None = None,
                    cloud: CloudSample | None = None) -> list[bytes]:
    """The meshcat commands (msgpack) of the replay, in the order the page runs them.

    Parameters
    ----------
    robot : asdtrrt_ompl.model.robot.Robot
        The arm, built with its pipe.
    scene : asdtrrt_ompl.model.scene.Scene
    times : (n,) array
        Sample times [s], one animation key each (e.g. the rows of trajectory.csv).
    q : (n, 6) array
        Joint values at those times.
    pipe_attached : (n,) bool array
        Whether the pipe is held at each sample.
    key_points : mapping name -> xyz, optional
        TCP positions [m] of the key poses, each marked by a ball.
    clearance : mapping, optional
        The least clearance (:func:`clearance_from_summary`): its closest points are drawn.
    cloud : CloudSample, optional
        The cloud's points to draw (default :func:`replay_cloud`: at most
        :data:`~asdtrrt_ompl.outputs.cloud_sample.REPLAY_MAX_POINTS`).
    """
    meshcat = _import_meshcat()
    import meshcat.geometry as mg
    from meshcat.animation import Animation
    from pinocchio.visualize import MeshcatVisualizer

    times = np.asarray(times, dtype=float)
    q = np.asarray(q, dtype=float)
    attached = np.asarray(pipe_attached, dtype=bool)
    if q.ndim != 2 or q.shape[0] != times.shape[0] or attached.shape != times.shape:
        raise ValueError(f"times {times.shape}, q {q.shape} and pipe_attached "
                         f"{attached.shape} must have one row per sample")
    if robot.pipe is None:
        raise ValueError("the replay needs a robot built with its pipe")
    recorder = _Recorder()
    viewer = meshcat.Visualizer(window=recorder)

    # The arm: every collision body but the pipe (drawn on its own, it leaves the gripper).
    visual = pin.GeometryModel()
    for obj in robot.collision_model.geometryObjects:
        if obj.name == "pipe":
            continue
        obj = obj.copy()
        c = COLORS.get(obj.name, 0x888888)
        obj.meshColor = np.array([(c >> 16 & 255) / 255, (c >> 8 & 255) / 255,
                                  (c & 255) / 255, 1.0])
        visual.addGeometryObject(obj)
    viz = MeshcatVisualizer(robot.model, visual, visual)
    viz.initViewer(viewer=viewer)
    viz.loadViewerModel(rootNodeName=f"{ROOT}/robot")
    viz.display(q[0])

    for o in scene.objects:
        if o.name == GRASP_PIPE:
            continue            # it is the pipe, drawn below
        color = _class_color(obstacle_class(o.name))
        material = _material(color, SHELL_OPACITY if o.name in SHELL_NAMES else 1.0)
        node = viewer[f"{ROOT}/scene/{o.name}"]
        node.set_object(_primitive(o.geometry), material)
        node.set_transform(o.placement.homogeneous)

    # A bounded, voxel-sampled share of a large scan (the page would embed every point).
    pts = (cloud if cloud is not None else replay_cloud(scene)).points
    if len(pts):
        # Shade by height (darker low, lighter high): a depth cue without lighting.
        z = pts[:, 2]
        s = (z - z.min()) / max(float(np.ptp(z)), 1e-9)
        rgb = np.outer(0.35 + 0.45 * s, [1.0, 0.9, 0.8])
        viewer[f"{ROOT}/point_cloud"].set_object(mg.PointCloud(
            pts.T.astype(np.float32), rgb.T.astype(np.float32), size=POINT_SIZE))

    pipe_T = _pipe_placements(robot, scene, q, attached)
    pipe_node = viewer[f"{ROOT}/pipe"]
    pipe_node.set_object(_primitive(coal.Cylinder(robot.pipe.radius, robot.pipe.length)),
                         _material(COLORS["pipe"]))
    pipe_node.set_transform(pipe_T[0])

    tcp = robot.fk_batch(q)[:, :3, 3]
    viewer[f"{ROOT}/traces/tcp"].set_object(_line(tcp, COLORS["tcp"]))
    if attached.any():
        held = pipe_T[attached]
        half = 0.5 * robot.pipe.length * held[:, :3, 2]     # the cylinder's axis is local z
        for name, sign in (("pipe_end_a", -1.0), ("pipe_end_b", 1.0)):
            viewer[f"{ROOT}/traces/{name}"].set_object(
                _line(held[:, :3, 3] + sign * half, COLORS[name]))
    for name, xyz in (key_points or {}).items():
        node = viewer[f"{ROOT}/key_poses/{name}"]
        node.set_object(mg.Sphere(0.05), _material(COLORS["tcp"]))   # on the TCP path
        node.set_transform(pin.SE3(np.eye(3), np.asarray(xyz, dtype=float)).homogeneous)

    if clearance is not None and len(times):
        i = int(np.argmin(np.abs(times - clearance["time_s"])))
        pts = closest_points(robot, scene, q[i], clearance["body"], clearance["obstacle"])
        if pts is not None:
            node = viewer[f"{ROOT}/least_clearance"]
            line_material, ball_material = _marker_materials(COLORS["least_clearance"])
            node["segment"].set_object(_on_top(_line(np.array(pts), COLORS["least_clearance"],
                                                          material=line_material)))
            for k, p in enumerate(pts):
                ball = node[f"point_{k}"]
                ball.set_object(_on_top(mg.Mesh(mg.Sphere(0.05), ball_material)))
                ball.set_transform(pin.SE3(np.eye(3), p).homogeneous)

    # One key per sample, at its time in seconds (clip rate 1 frame/s).
    anim = Animation(default_framerate=1)
    for t, qi, Ti in zip(times, q, pipe_T, strict=True):
        with anim.at_frame(viewer, float(t)) as frame:
            viz.viewer = frame
            viz.display(qi)
            frame[f"{ROOT}/pipe"].set_transform(Ti)
    viz.viewer = viewer
    viewer.set_animation(anim, play=False)

    lo, hi = scene.bounds
    centre = 0.5 * (tcp.min(axis=0) + tcp.max(axis=0))
    # From beyond the roadway's open end at x = lo, above the deck and to the -y side, so
    # that the arm, the bin and the +y wall are all in view.
    eye = centre + np.array([-1.05, -0.5, 0.5]) * (hi - lo)
    _camera(viewer, centre, eye)
    return recorder.commands


#: The legend's swatch of the point cloud: its mid-height shade (0.575 × (1, 0.9, 0.8)).
CLOUD_SWATCH = 0x938475


def _legend(clearance: Mapping | None, cloud: str | None = None) -> list[tuple[str, int]]:
    items = [("arm", COLORS["outer_boom"]), ("gripper", COLORS["gripper"]),
             ("pipe", COLORS["pipe"]), ("TCP path, key poses", COLORS["tcp"]),
             ("pipe end A", COLORS["pipe_end_a"]), ("pipe end B", COLORS["pipe_end_b"])]
    if clearance is not None:
        items.append(("least clearance", COLORS["least_clearance"]))
    if cloud:
        items.append((cloud, CLOUD_SWATCH))
    return items


def replay_info(scene, times, pipe_attached, tcp, key_points, clearance,
                cloud: CloudSample | None = None) -> dict:
    """What the page's clock and labels need (:func:`replay_page.replay_html`'s ``info``),
    and the legend's line on the cloud (``cloud``: how many points are drawn, default
    :func:`replay_cloud`)."""
    times = np.asarray(times, dtype=float)
    if cloud is None and len(scene.points):
        cloud = replay_cloud(scene)
    drawn = [o.name for o in scene.objects if o.name != GRASP_PIPE]
    classes = {obstacle_class(n) for n in drawn}
    labels = {n: {"text": f"{n} ({obstacle_class(n)})", "shell": n in SHELL_NAMES}
              for n in drawn}
    text = None
    if clearance is not None:
        value = clearance["value_m"]
        shown = f"{value * 1e3:.2f} mm" if np.isfinite(value) else "(value not recorded)"
        text = f"{shown} ({clearance['body']} &ndash; {clearance['obstacle']})"
    return {"duration": float(times[-1]) if len(times) else 0.0,
            "phases": [list(p) for p in task_phases(times, pipe_attached, tcp, key_points)],
            "labels": labels, "classes": [c for c in CLASS_RGBA if c in classes],
            "clearance": None if clearance is None else {"time_s": clearance["time_s"],
                                                         "text": text},
            "cloud": None if cloud is None or not cloud.total else cloud.legend()}


def replay_html(commands: list[bytes], title: str, info: dict | None = None,
                clearance: Mapping | None = None) -> str:
    """The self-contained page running ``commands`` (from :func:`replay_commands`)."""
    info = info or {"duration": 0.0, "phases": [], "labels": {}, "classes": [],
                    "clearance": None}
    return replay_page.replay_html(commands, title, viewer_js=_viewer_js(),
                                   legend=_legend(clearance, info.get("cloud")), info=info,
                                   root=ROOT)


def replay_page_html(robot, scene, times, q, pipe_attached, *, title: str,
                     key_points: Mapping[str, np.ndarray] | None = None,
                     clearance: Mapping | None = None) -> str:
    """The whole replay page as a string (see :func:`write_replay`)."""
    cloud = replay_cloud(scene)                 # sampled once, drawn and stated alike
    commands = replay_commands(robot, scene, times, q, pipe_attached, key_points=key_points,
                               clearance=clearance, cloud=cloud)
    tcp = robot.fk_batch(np.asarray(q, dtype=float))[:, :3, 3]
    info = replay_info(scene, times, pipe_attached, tcp, key_points, clearance, cloud)
    return replay_html(commands, title, info, clearance)


def write_replay(path, robot, scene, times, q, pipe_attached, *, title: str,
                 key_points: Mapping[str, np.ndarray] | None = None,
                 clearance: Mapping | None = None) -> Path:
    """Write the replay page to ``path`` atomically (a temporary name, then a rename).

    The caller makes sure ``path`` is a file this run may write (see the ``view``
    command, which never replaces an existing file).  ``clearance``
    (:func:`clearance_from_summary`) marks the least-clearance moment.
    """
    return write_atomic(path, replay_page_html(robot, scene, times, q, pipe_attached,
                                               title=title, key_points=key_points,
                                               clearance=clearance))


__all__ = ["COLORS", "ON_TOP", "PHASES", "ROOT", "clearance_from_summary", "closest_points",
           "replay_cloud",
           "replay_commands", "replay_html", "replay_info", "replay_page_html", "task_phases",
           "write_replay"]

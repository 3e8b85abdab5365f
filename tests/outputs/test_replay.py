"""The 3-D replay page: self-contained, the arm, pipe, scene and cloud, one key per row."""

from __future__ import annotations

import base64
import json
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest

from asdtrrt_ompl.model.scene import GRASP_PIPE
from asdtrrt_ompl.outputs.replay import replay_commands, replay_html, write_replay

DT = 0.1


@pytest.fixture(scope="module")
def samples(roadway_world):
    """A short trajectory through key poses: a1 -> c1 free, then c1 -> a2 -> f carried."""
    w = roadway_world
    legs = [(w.q("a1"), w.q("c1"), False), (w.q("c1"), w.q("a2"), True),
            (w.q("a2"), w.q("f"), True)]
    q, att = [], []
    for k, (qa, qb, held) in enumerate(legs):
        for s in np.linspace(0.0, 1.0, 11)[(1 if k else 0):]:
            q.append((1 - s) * qa + s * qb)
            att.append(held)
    q = np.array(q)
    return np.arange(len(q)) * DT, q, np.array(att)


class _Scripts(HTMLParser):
    def __init__(self):
        super().__init__()
        self.scripts, self.external, self._open = [], [], None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag in ("script", "img", "iframe") and attrs.get("src"):
            self.external.append(attrs["src"])
        if tag == "link" and attrs.get("href"):
            self.external.append(attrs["href"])
        if tag == "script":
            self._open = [attrs, []]

    def handle_data(self, data):
        if self._open is not None:
            self._open[1].append(data)

    def handle_endtag(self, tag):
        if tag == "script" and self._open is not None:
            self.scripts.append((self._open[0], "".join(self._open[1])))
            self._open = None


def _decode(page: str) -> tuple[list[dict], _Scripts]:
    """The meshcat commands embedded in the page, as the viewer receives them."""
    import umsgpack

    parser = _Scripts()
    parser.feed(page)
    (payload,) = [text for attrs, text in parser.scripts
                  if attrs.get("id") == "replay-commands"]
    return [umsgpack.unpackb(base64.b64decode(c)) for c in json.loads(payload)], parser


def _points(attribute) -> np.ndarray:
    """A meshcat buffer attribute (item size 3, float32) as an (n, 3) array."""
    assert attribute["itemSize"] == 3 and attribute["type"] == "Float32Array"
    return np.frombuffer(attribute["array"].data, dtype=np.float32).reshape(-1, 3)


@pytest.fixture(scope="module")
def page(roadway_world, samples):
    times, q, att = samples
    w = roadway_world
    keys = {n: w.robot.fk(w.q(n))[:3, 3] for n in ("a1", "c1", "f")}
    return replay_html(replay_commands(w.robot, w.scene, times, q, att, key_points=keys),
                       "test replay")


def test_page_is_self_contained_and_holds_arm_pipe_scene_and_cloud(page, roadway_world):
    commands, parser = _decode(page)
    assert parser.external == []                       # nothing fetched: opens offline
    assert any("MeshCat.Viewer" in text for _, text in parser.scripts)
    objects = {c["path"]: c for c in commands if c["type"] == "set_object"}
    w = roadway_world
    for body in ("column", "outer_boom", "inner_boom", "wrist", "gripper"):
        assert f"/meshcat/replay/robot/visuals/{body}" in objects, body
    assert "/meshcat/replay/robot/visuals/pipe" not in objects   # the pipe is its own node
    assert "/meshcat/replay/pipe" in objects
    for o in w.scene.objects:
        assert (f"/meshcat/replay/scene/{o.name}" in objects) == (o.name != GRASP_PIPE)
    cloud = objects["/meshcat/replay/point_cloud"]["object"]
    (geom,) = cloud["geometries"]
    pts = _points(geom["data"]["attributes"]["position"])
    assert len(w.scene.points) == 6000
    np.testing.assert_allclose(pts, w.scene.points, atol=1e-6)
    for name in ("tcp", "pipe_end_a", "pipe_end_b"):
        assert f"/meshcat/replay/traces/{name}" in objects
    assert {"/meshcat/replay/key_poses/a1", "/meshcat/replay/key_poses/f"} <= set(objects)
    # The camera is placed (meshcat's default view of the roadway is from inside a wall).
    assert any(c["type"] == "set_property" and c["path"] == "/Cameras/default/rotated/<object>"
               and c["property"] == "position" for c in commands)


def test_one_animation_key_per_row_with_the_pipe_in_the_bin_then_held(page, roadway_world,
                                                                      samples):
    times, q, att = samples
    commands, _ = _decode(page)
    (anim,) = [c for c in commands if c["type"] == "set_animation"]
    assert anim["options"]["play"] is False
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    expected = {f"/meshcat/replay/robot/visuals/{b}"
                for b in ("column", "outer_boom", "inner_boom", "wrist", "gripper")}
    assert set(clips) == expected | {"/meshcat/replay/pipe"}
    for clip in clips.values():
        assert clip["fps"] == 1                       # key times are seconds
        tracks = {t["name"]: t for t in clip["tracks"]}
        assert set(tracks) == {".position", ".quaternion"}
        for t in tracks.values():
            np.testing.assert_allclose([k["time"] for k in t["keys"]], times)
    robot, scene = roadway_world.robot, roadway_world.scene
    pipe = {t["name"]: t for t in clips["/meshcat/replay/pipe"]["tracks"]}
    pos = np.array([k["value"] for k in pipe[".position"]["keys"]])
    rest = np.asarray(scene.object(GRASP_PIPE).placement.translation)
    tcp = robot.fk_batch(q)[:, :3, 3]
    np.testing.assert_allclose(pos[~att], np.broadcast_to(rest, pos[~att].shape), atol=1e-9)
    np.testing.assert_allclose(pos[att], tcp[att], atol=1e-9)
    assert np.ptp(pos[att], axis=0).max() > 0.3          # the held pipe travels
    grip = {t["name"]: t for t in clips["/meshcat/replay/robot/visuals/gripper"]["tracks"]}
    gpos = np.array([k["value"] for k in grip[".position"]["keys"]])
    cm = robot.collision_model
    data, gdata = robot.model.createData(), cm.createData()
    import pinocchio as pin

    gid = cm.getGeometryId("gripper")
    for k in (0, len(q) // 2, len(q) - 1):
        pin.forwardKinematics(robot.model, data, q[k])
        pin.updateGeometryPlacements(robot.model, data, cm, gdata)
        np.testing.assert_allclose(gpos[k], gdata.oMg[gid].translation, atol=1e-9)


def test_the_page_is_the_same_for_the_same_plan(roadway_world, samples, page):
    times, q, att = samples
    w = roadway_world
    keys = {n: w.robot.fk(w.q(n))[:3, 3] for n in ("a1", "c1", "f")}
    again = replay_html(replay_commands(w.robot, w.scene, times, q, att, key_points=keys),
                        "test replay")
    assert again == page


def test_bad_samples_are_refused(roadway_world, samples):
    times, q, att = samples
    with pytest.raises(ValueError, match="one row per sample"):
        replay_commands(roadway_world.robot, roadway_world.scene, times[:-1], q, att)


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _screenshot(browser: str, url: str, out, profile) -> np.ndarray:
    from PIL import Image

    subprocess.run([browser, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
                    "--use-angle=swiftshader", "--disable-gpu", "--no-first-run",
                    "--disable-background-networking", "--disable-component-update",
                    "--disable-sync", f"--user-data-dir={profile}", "--window-size=960,640",
                    "--virtual-time-budget=8000", f"--screenshot={out}", url],
                   capture_output=True, timeout=120, check=False)
    assert out.is_file(), "chromium wrote no screenshot"
    return np.asarray(Image.open(out).convert("RGB")).astype(int)


def _orange(img: np.ndarray) -> np.ndarray:
    """Pixels of the pipe's orange (lit or shaded)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r > 150) & (g > 0.3 * r) & (g < 0.75 * r) & (b < 0.35 * r)


@pytest.mark.skipif(_chromium() is None, reason="no chromium on this machine")
def test_headless_chromium_renders_the_arm_and_moves_the_pipe(tmp_path, roadway_world,
                                                              samples):
    times, q, att = samples
    w = roadway_world
    page = write_replay(tmp_path / "replay.html", w.robot, w.scene, times, q, att,
                        title="render test")
    browser = _chromium()
    start = _screenshot(browser, page.as_uri(), tmp_path / "t0.png", tmp_path / "profile")
    end = _screenshot(browser, page.as_uri() + f"#t={times[-1]:.1f}", tmp_path / "t1.png",
                      tmp_path / "profile")
    # WebGL drew the scene (not a blank page) ...
    assert len(np.unique(start.reshape(-1, 3) // 16, axis=0)) > 50
    a, b = _orange(start), _orange(end)
    assert a.sum() > 300 and b.sum() > 300
    # ... and the #t= time moved the pipe from the bin to the gripper.
    ca = np.argwhere(a).mean(axis=0)
    cb = np.argwhere(b).mean(axis=0)
    assert np.linalg.norm(ca - cb) > 20


# -- classes, clock, phases, least clearance ------------------------------------------------
def _info(page: str) -> dict:
    parser = _Scripts()
    parser.feed(page)
    (payload,) = [text for attrs, text in parser.scripts if attrs.get("id") == "replay-info"]
    return json.loads(payload)


def test_task_phases_free_carried_placing():
    from asdtrrt_ompl.outputs.replay import task_phases

    times = np.arange(10) * 0.5
    attached = np.array([0, 0, 0, 1, 1, 1, 1, 1, 1, 1], dtype=bool)
    tcp = np.zeros((10, 3))
    tcp[:, 0] = np.arange(10)
    d = np.array([6.0, 0.0, 0.0])
    assert task_phases(times, attached, tcp, {"d": d}) == [
        (0.0, 1.5, "free"), (1.5, 3.0, "carried"), (3.0, 4.5, "placing")]
    # No key pose d (or never near it): no placing phase.
    assert [p[2] for p in task_phases(times, attached, tcp, {})] == ["free", "carried"]
    assert [p[2] for p in task_phases(times, attached, tcp, {"d": d + 5})] == ["free",
                                                                              "carried"]


def test_least_clearance_comes_from_summary_json_when_recorded():
    from asdtrrt_ompl.outputs.replay import clearance_from_summary

    assert clearance_from_summary({"min_clearance_m": 0.001}) is None      # an older plan
    assert clearance_from_summary(None) is None
    assert clearance_from_summary({"min_clearance_at": {"time_s": "x", "body": "pipe"}}) is None
    got = clearance_from_summary({"min_clearance_m": 2e-5, "min_clearance_at": {
        "time_s": 1.25, "body": "pipe", "obstacle": "drill_mast"}})
    assert got == {"time_s": 1.25, "body": "pipe", "obstacle": "drill_mast", "value_m": 2e-5}


@pytest.fixture(scope="module")
def marked_page(roadway_world, samples):
    from asdtrrt_ompl.outputs.replay import replay_page_html

    times, q, att = samples
    w = roadway_world
    keys = {n: w.robot.fk(w.q(n))[:3, 3] for n in ("a1", "c1", "f")}
    clearance = {"time_s": 1.3, "body": "pipe", "obstacle": "drill_mast", "value_m": 0.012}
    return replay_page_html(w.robot, w.scene, times, q, att, title="marked", key_points=keys,
                            clearance=clearance)


def test_obstacles_are_coloured_and_labelled_by_class(marked_page, roadway_world):
    from asdtrrt_ompl.model.scene_classes import CLASS_RGBA, obstacle_class

    commands, _ = _decode(marked_page)
    objects = {c["path"]: c for c in commands if c["type"] == "set_object"}

    def color(name):
        (mat,) = objects[f"/meshcat/replay/scene/{name}"]["object"]["materials"]
        return mat["color"]

    def class_color(cls):
        r, g, b, _ = CLASS_RGBA[cls]
        return (round(255 * r) << 16) | (round(255 * g) << 8) | round(255 * b)

    names = [o.name for o in roadway_world.scene.objects if o.name != GRASP_PIPE]
    for name in names:
        assert color(name) == class_color(obstacle_class(name)), name
    assert len({color(n) for n in ("drill_mast", "bin_floor", "vehicle", "bracket_arm_1",
                                   "installed_pipe_near", "roof")}) == 6
    info = _info(marked_page)
    assert set(info["labels"]) == set(names)
    assert info["labels"]["drill_mast"] == {"text": "drill_mast (clutter)", "shell": False}
    assert info["labels"]["roof"]["shell"] is True
    for cls in ("roadway", "vehicle", "pipe bin", "bracket", "pipes", "clutter"):
        assert f"</span>{cls}" in marked_page            # the legend by class


def test_the_least_clearance_moment_is_marked_and_absent_without_it(marked_page, page,
                                                                  samples):
    times, _, _ = samples
    info = _info(marked_page)
    assert info["duration"] == pytest.approx(times[-1])
    assert [p[2] for p in info["phases"]] == ["free", "carried"]
    assert info["clearance"]["time_s"] == 1.3 and "12.00 mm" in info["clearance"]["text"]
    assert "pipe &ndash; drill_mast" in info["clearance"]["text"]
    commands, _ = _decode(marked_page)
    paths = {c["path"] for c in commands if c["type"] == "set_object"}
    assert {"/meshcat/replay/least_clearance/segment",
            "/meshcat/replay/least_clearance/point_0"} <= paths
    # A plan without the keys (the default page): no marker, no clearance line.
    plain, _ = _decode(page)
    assert not any("least_clearance" in c.get("path", "") for c in plain)
    assert _info(page)["clearance"] is None


@pytest.mark.skipif(_chromium() is None, reason="no chromium on this machine")
@pytest.mark.parametrize(("fragment", "shown"), [("#t=100", "t = 3.00 s of 3.00 s"),
                                                 ("#t=1.3", "t = 1.30 s of 3.00 s")])
def test_the_clock_shows_time_and_phase_and_clamps_the_requested_time(
        tmp_path, marked_page, fragment, shown):
    page = tmp_path / "replay.html"
    page.write_text(marked_page)
    done = subprocess.run([_chromium(), "--headless", "--no-sandbox",
                           "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                           "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
                           "--virtual-time-budget=5000", "--dump-dom",
                           page.as_uri() + fragment],
                          capture_output=True, text=True, timeout=120, check=False)
    dom = done.stdout
    start = dom.index('id="replay-clock"')
    clock = dom[start:dom.index("</div>", start)]
    assert shown in clock and "<b>carried</b>" in clock
    near = fragment == "#t=1.3"
    assert ('class="near"' in clock) == near and "least clearance 12.00 mm" in clock


_PROBE = """<script>
setTimeout(function () {
  var n = viewer.scene_tree.find(["meshcat", "replay", "scene", "drill_mast"]).object;
  var p = new MeshCat.THREE.Vector3();
  n.getWorldPosition(p);
  viewer.camera.updateMatrixWorld();
  p.project(viewer.camera);
  var pane = document.getElementById("meshcat-pane");
  var r = pane.getBoundingClientRect();
  pane.dispatchEvent(new MouseEvent("mousemove", {
    clientX: r.left + (p.x + 1) / 2 * r.width, clientY: r.top + (1 - p.y) / 2 * r.height}));
  var box = document.getElementById("replay-label");
  document.body.setAttribute("data-probe", box.style.display + "|" + box.textContent);
}, 1500);
</script>
</body>"""


@pytest.mark.skipif(_chromium() is None, reason="no chromium on this machine")
def test_pointing_at_an_obstacle_shows_its_name_and_class(tmp_path, marked_page):
    page = tmp_path / "probe.html"
    page.write_text(marked_page.replace("</body>", _PROBE))
    done = subprocess.run([_chromium(), "--headless", "--no-sandbox",
                           "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                           "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
                           "--window-size=1200,800", "--virtual-time-budget=5000",
                           "--dump-dom", page.as_uri()],
                          capture_output=True, text=True, timeout=120, check=False)
    probe = done.stdout.split('data-probe="', 1)[1].split('"', 1)[0]
    shown, text = probe.split("|", 1)
    labels = {v["text"] for v in _info(marked_page)["labels"].values()}
    assert shown == "block" and text in labels, probe


@pytest.mark.parametrize(("obstacle", "marked"), [("point_cloud", True), ("no_such", False)])
def test_the_closest_points_are_drawn_for_the_cloud_and_skipped_for_an_unknown_obstacle(
        roadway_world, samples, obstacle, marked):
    import umsgpack

    times, q, att = samples
    w = roadway_world
    clearance = {"time_s": 0.5, "body": "gripper", "obstacle": obstacle, "value_m": 0.1}
    commands = replay_commands(w.robot, w.scene, times, q, att, clearance=clearance)
    paths = {umsgpack.unpackb(b).get("path", "") for b in commands}
    assert ("/meshcat/replay/least_clearance/segment" in paths) == marked

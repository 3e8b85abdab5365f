"""The roadway scene: primitives, the generated point cloud, point files and the export."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.model.pointcloud import generate_point_cloud, load_points, sensor_position
from asdtrrt_ompl.model.scene import GRASP_PIPE, Scene, SceneObject
from asdtrrt_ompl.model.scene_io import export_scene, load_exported_scene
from asdtrrt_ompl.problem.roadway import PointCloudSpec

#: Seconds within which a bad input must be refused: a guard against the hangs of
#: 30-40 s seen before (not a speed test; the work takes a fraction of a second).
HANG = 10.0


def test_shell_lies_just_outside_the_free_volume(problem, scene):
    s = problem.scene
    floor, roof = scene.object("floor").aabb(), scene.object("roof").aabb()
    wall_n, wall_p = scene.object("wall_neg_y").aabb(), scene.object("wall_pos_y").aabb()
    assert floor[1][2] == pytest.approx(0.0) and floor[0][2] == pytest.approx(-s.wall_thickness)
    assert roof[0][2] == pytest.approx(s.roadway_height)
    assert wall_n[1][1] == pytest.approx(-0.5 * s.roadway_width)
    assert wall_p[0][1] == pytest.approx(0.5 * s.roadway_width)
    assert wall_p[1][1] - wall_p[0][1] == pytest.approx(s.wall_thickness)
    names = scene.names()
    assert {"vehicle", GRASP_PIPE, "bin_floor", "bracket_arm_1"} <= set(names)
    assert len(names) == len(set(names))
    grasp = scene.object(GRASP_PIPE)
    assert grasp.shape == "cylinder"
    assert grasp.size == pytest.approx((problem.pipe.radius, problem.pipe.length))
    # Rotated 90 deg about y: the cylinder's local z lies along the roadway (world x).
    assert np.allclose(np.abs(grasp.placement.rotation[:, 2]), [1, 0, 0], atol=1e-12)


def test_scene_objects_do_not_overlap_where_they_should_not(scene):
    """The grasp pipe rests clear of the bin and of the next pipe (it must be liftable)."""
    import coal

    def gap(a, b):
        oa, ob_ = scene.object(a), scene.object(b)
        res = coal.DistanceResult()
        coal.distance(oa.geometry, coal.Transform3s(oa.placement.rotation,
                                                    oa.placement.translation),
                      ob_.geometry, coal.Transform3s(ob_.placement.rotation,
                                                     ob_.placement.translation),
                      coal.DistanceRequest(), res)
        return res.min_distance

    for other in ("bin_floor", "bin_side_near", "bin_side_far", "bin_end_rear",
                  "bin_end_front", "bin_pipe_next"):
        assert gap(GRASP_PIPE, other) > 0.0, other


def test_reserved_obstacle_name_is_rejected(problem):
    bad = dataclasses.replace(problem.scene, obstacles=(
        dataclasses.replace(problem.scene.obstacles[0], name="floor"),))
    with pytest.raises(ProblemError, match="reserved"):
        Scene.from_spec(bad, problem.pipe)


def test_point_cloud_is_reproducible_and_lidar_like(problem, scene):
    spec = problem.scene
    pc = spec.point_cloud
    again = generate_point_cloud(spec, pc)
    assert np.array_equal(again, scene.points)
    other = generate_point_cloud(spec, dataclasses.replace(pc, seed=pc.seed + 1))
    assert other.shape == again.shape and not np.allclose(other, again)
    pts = scene.points
    assert pts.shape == (pc.count, 3) and np.isfinite(pts).all()
    assert not pts.flags.writeable
    # On the shell (within 6 sigma of roughness) or on the rock bulge.
    L, W, H = spec.roadway_length, spec.roadway_width, spec.roadway_height
    tol = 6 * pc.roughness + 1e-9
    on_shell = ((np.abs(pts[:, 2]) < tol) | (np.abs(pts[:, 2] - H) < tol)
                | (np.abs(np.abs(pts[:, 1]) - 0.5 * W) < tol))
    to_bulge = np.linalg.norm(pts - np.array(pc.bulge_xyz), axis=1)
    on_bulge = np.abs(to_bulge - pc.bulge_radius) < tol
    assert np.all(on_shell | on_bulge)
    assert np.all((pts[:, 0] > -tol) & (pts[:, 0] < L + tol))
    # The bulge is a closed shell: about one point per leaf area, protruding from the wall.
    assert on_bulge.sum() > 500
    assert pts[on_bulge & ~on_shell, 1].min() < 0.5 * W - 0.5
    # A scanner on the deck cannot see under the vehicle (nothing on the floor below it).
    vx, vy, _ = spec.vehicle_xyz
    sx, sy, _ = spec.vehicle_size
    under = ((np.abs(pts[:, 0] - vx) < 0.5 * sx) & (np.abs(pts[:, 1] - vy) < 0.5 * sy)
             & (pts[:, 2] < 0.5))
    assert not under.any()
    assert sensor_position(spec)[2] > spec.vehicle_xyz[2] + 0.5 * spec.vehicle_size[2]
    # Wall roughness: the normal offsets have about the requested standard deviation.
    wall = pts[(np.abs(pts[:, 1] + 0.5 * W) < tol) & ~on_bulge]
    assert np.std(wall[:, 1] + 0.5 * W) == pytest.approx(pc.roughness, rel=0.15)
    assert scene.octree is not None and scene.octree.getResolution() == pytest.approx(
        pc.resolution)


# -- point files --------------------------------------------------------------------------
def _points_mm(n=50, seed=3):
    return np.random.default_rng(seed).uniform(-3000, 3000, (n, 3))


def _write_ply(path: Path, pts: np.ndarray, fmt: str, extra_prop=True):
    head = ["ply", f"format {fmt} 1.0", "comment test", f"element vertex {len(pts)}",
            "property float x", "property float y", "property float z"]
    if extra_prop:
        head.append("property uchar intensity")
    head += ["element face 0", "property list uchar int vertex_indices", "end_header"]
    text = "\n".join(head) + "\n"
    if fmt == "ascii":
        body = "".join(f"{x} {y} {z}" + (" 7" if extra_prop else "") + "\n" for x, y, z in pts)
        path.write_text(text + body)
    else:
        dtype = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")] + (
            [("i", "u1")] if extra_prop else [])
        rec = np.zeros(len(pts), dtype=dtype)
        rec["x"], rec["y"], rec["z"] = pts.T
        path.write_bytes(text.encode() + rec.tobytes())


@pytest.mark.parametrize("kind", ["npy", "csv", "csv_header", "ply_ascii", "ply_binary"])
def test_point_files_load_in_metres(tmp_path, kind):
    pts = _points_mm()
    if kind == "npy":
        f = tmp_path / "p.npy"
        np.save(f, pts)
        expect = pts
    elif kind.startswith("csv"):
        f = tmp_path / "p.csv"
        rows = "\n".join(",".join(f"{v:.6f}" for v in p) for p in pts)
        f.write_text(("x,y,z\n" if kind == "csv_header" else "") + rows + "\n")
        expect = np.round(pts, 6)
    else:
        f = tmp_path / "p.ply"
        fmt = "ascii" if kind == "ply_ascii" else "binary_little_endian"
        if fmt == "ascii":
            _write_ply(f, np.round(pts, 4), fmt)
            expect = np.round(pts, 4)
        else:
            _write_ply(f, pts, fmt)
            expect = pts.astype(np.float32).astype(float)
    got = load_points(f)
    assert got.shape == pts.shape
    assert np.allclose(got, expect * 1e-3, atol=1e-9)


def _one_line(exc, path):
    msg = str(exc.value)
    assert "\n" not in msg and str(path) in msg
    return msg


def test_bad_point_files_give_one_line_errors(tmp_path):
    missing = tmp_path / "none.npy"
    with pytest.raises(ProblemError) as e:
        load_points(missing)
    assert "not found" in _one_line(e, missing)

    wrong = tmp_path / "wrong.npy"
    np.save(wrong, np.zeros((5, 2)))
    with pytest.raises(ProblemError) as e:
        load_points(wrong)
    assert "N×3" in _one_line(e, wrong)

    nan = tmp_path / "nan.csv"
    nan.write_text("1,2,3\n4,nan,6\n")
    with pytest.raises(ProblemError) as e:
        load_points(nan)
    assert "not finite" in _one_line(e, nan)

    ragged = tmp_path / "ragged.csv"
    ragged.write_text("1,2,3\n4,5\n")
    with pytest.raises(ProblemError) as e:
        load_points(ragged)
    _one_line(e, ragged)

    empty = tmp_path / "empty.csv"
    empty.write_text("x,y,z\n")
    with pytest.raises(ProblemError) as e:
        load_points(empty)
    _one_line(e, empty)

    noz = tmp_path / "noz.ply"
    noz.write_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                   "property float y\nend_header\n1 2\n")
    with pytest.raises(ProblemError) as e:
        load_points(noz)
    assert "z" in _one_line(e, noz)

    short = tmp_path / "short.ply"
    _write_ply(short, _points_mm(10), "binary_little_endian")
    short.write_bytes(short.read_bytes()[:-20])
    with pytest.raises(ProblemError) as e:
        load_points(short)
    assert "truncated" in _one_line(e, short)

    bigend = tmp_path / "be.ply"
    bigend.write_text("ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n")
    with pytest.raises(ProblemError) as e:
        load_points(bigend)
    _one_line(e, bigend)

    garbage = tmp_path / "garbage.npy"
    garbage.write_text("not an array")
    with pytest.raises(ProblemError) as e:
        load_points(garbage)
    _one_line(e, garbage)


def test_scene_from_a_point_file(problem, tmp_path):
    pts = _points_mm(200)
    f = tmp_path / "scan.npy"
    np.save(f, pts)
    spec = dataclasses.replace(problem.scene,
                               point_cloud=PointCloudSpec(resolution=0.05, file=f))
    sc = Scene.from_spec(spec, problem.pipe)
    # A file's cloud becomes the centres of the OcTree leaves its points occupy.
    from asdtrrt_ompl.model.voxels import voxel_downsample

    assert np.array_equal(sc.points, voxel_downsample(pts * 1e-3, 0.05))
    assert sc.cloud.raw_points == 200 and sc.cloud.voxels == len(sc.points)
    assert sc.octree is not None


# -- export -------------------------------------------------------------------------------
def test_export_round_trip(scene, tmp_path):
    path = export_scene(scene, tmp_path)
    doc = json.loads(path.read_text())
    assert doc["units"] == "m"
    assert doc["point_cloud"] == {"file": "scene_points.npy", "resolution": scene.resolution}
    by_name = {o["name"]: o for o in doc["obstacles"]}
    assert by_name["floor"]["type"] == "box" and len(by_name["floor"]["size"]) == 3
    assert by_name[GRASP_PIPE]["type"] == "cylinder" and len(by_name[GRASP_PIPE]["size"]) == 2
    assert set(by_name) == set(scene.names())
    pts = np.load(tmp_path / "scene_points.npy")
    assert pts.shape == scene.points.shape and np.array_equal(pts, scene.points)

    again = load_exported_scene(tmp_path)
    assert [o.to_json() for o in again.objects] == [o.to_json() for o in scene.objects]
    assert np.array_equal(again.points, scene.points)
    assert np.array_equal(np.array(again.octree.toBoxes()), np.array(scene.octree.toBoxes()))
    for a, b in zip(again.objects, scene.objects, strict=True):
        assert np.allclose(a.placement.homogeneous, b.placement.homogeneous)


def test_load_exported_scene_errors(tmp_path):
    with pytest.raises(ProblemError, match="not found"):
        load_exported_scene(tmp_path)
    (tmp_path / "scene.json").write_text('{"units": "mm", "obstacles": []}')
    with pytest.raises(ProblemError, match="units"):
        load_exported_scene(tmp_path)
    (tmp_path / "scene.json").write_text(
        '{"units": "m", "obstacles": [{"name": "a", "type": "cone", "size": [1], '
        '"xyz": [0, 0, 0]}]}')
    with pytest.raises(ProblemError, match="cone"):
        load_exported_scene(tmp_path)


def test_scene_object_validation():
    with pytest.raises(ValueError, match="positive"):
        SceneObject("b", "box", (1.0, -1.0, 1.0), (0, 0, 0))
    with pytest.raises(ValueError, match="unknown shape"):
        SceneObject("b", "torus", (1.0,), (0, 0, 0))


# -- bad input caught when the scene is built ---------------------------------------------
def _spec_in_metres(problem):
    """The roadway and the vehicle written in metres in a file that is read as mm."""
    s = problem.scene
    return dataclasses.replace(
        s, roadway_length=s.roadway_length * 1e-3, roadway_width=s.roadway_width * 1e-3,
        roadway_height=s.roadway_height * 1e-3, wall_thickness=s.wall_thickness * 1e-3,
        vehicle_xyz=tuple(v * 1e-3 for v in s.vehicle_xyz),
        vehicle_size=tuple(v * 1e-3 for v in s.vehicle_size), source="metres.yaml")


def test_sizes_in_metres_stop_the_sensor_model_with_one_line(problem):
    import time

    start = time.monotonic()
    with pytest.raises(ProblemError) as info:
        Scene.from_spec(_spec_in_metres(problem), problem.pipe)
    message = str(info.value)
    assert time.monotonic() - start < HANG
    assert message.startswith("metres.yaml: scene.vehicle: the point-cloud scanner")
    assert "outside the roadway" in message and "are the sizes in mm?" in message
    assert "\n" not in message


def test_a_sensor_boxed_in_by_the_bulge_is_refused_fast(problem):
    import time

    from asdtrrt_ompl.model.pointcloud import sensor_position

    spec = dataclasses.replace(problem.scene, source="boxed.yaml")
    around = dataclasses.replace(spec.point_cloud, bulge_xyz=tuple(sensor_position(spec)),
                                 bulge_radius=1.0)
    start = time.monotonic()
    with pytest.raises(ProblemError, match=r"^boxed.yaml: scene.point_cloud: the scanner "
                                           r"on the vehicle sees only"):
        generate_point_cloud(spec, around)
    assert time.monotonic() - start < HANG


def test_cloud_points_beyond_the_octree_span_are_refused(problem, tmp_path):
    far = tmp_path / "far.npy"
    np.save(far, np.array([[1e12, 0.0, 0.0], [0.0, 0.0, 0.0]]))     # mm
    spec = dataclasses.replace(problem.scene, source="far.yaml",
                               point_cloud=PointCloudSpec(resolution=0.05, file=far))
    with pytest.raises(ProblemError, match=r"^far.yaml: scene.point_cloud: far.npy has a "
                                           r"point at \[1000000000000.0, 0.0, 0.0\] mm .* "
                                           r"beyond the OcTree's span at 50 mm"):
        Scene.from_spec(spec, problem.pipe)
    with pytest.raises(ProblemError, match="beyond what an OcTree"):
        Scene.build([], np.array([[1e9, 0.0, 0.0]]), 0.05)


def test_the_octree_span_rule_matches_coal():
    """Points inside ``resolution * 2**15`` are all kept; beyond it coal drops them."""
    import coal

    from asdtrrt_ompl.problem.roadway_rules import OCTREE_HALF_SPAN

    res = 0.05
    span = res * OCTREE_HALF_SPAN
    inside = np.array([[0.99 * span, 0, 0], [-0.99 * span, 0, 0], [0.001, 0.001, 0.001]])
    assert len(coal.makeOctree(inside, res).toBoxes()) == 3
    assert len(Scene.build([], inside, res).octree.toBoxes()) == 3
    outside = inside * np.array([[1.02], [1.02], [1.0]])
    assert len(coal.makeOctree(outside, res).toBoxes()) == 1   # silently dropped
    with pytest.raises(ProblemError):
        Scene.build([], outside, res)


def test_a_bad_point_file_names_the_problem_field_too(problem, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("1,2,3\n4,five,6\n")
    spec = dataclasses.replace(problem.scene, source="p.yaml",
                               point_cloud=PointCloudSpec(resolution=0.05, file=bad))
    with pytest.raises(ProblemError) as info:
        Scene.from_spec(spec, problem.pipe)
    message = str(info.value)
    assert message.startswith(f"p.yaml: scene.point_cloud.file: {bad}: cannot read points")
    assert "'five'" in message and "data row 2" in message

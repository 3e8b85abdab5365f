"""The scan-scale study: its scans, its measured children, its targets, and a smoke run.

The scans are reproducible from the seed, hold exactly the points asked for, none hidden
from a scanner, and read back from both formats; a child's wall time and peak RSS are its
own; a target whose measurement is missing is a MISS that says why; the front end refuses
bad flags and a used directory in one line; a run on two tiny scans writes the table, the
summary with every target and the children's logs (slow: it plans twice).
"""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.studies.scan_scale.children import python_argv, run_child
from asdtrrt_ompl.studies.scan_scale.raw_clearance import RawCloudDistance, crop
from asdtrrt_ompl.studies.scan_scale.report import COLUMNS, verdicts
from asdtrrt_ompl.studies.scan_scale.run import scan_problem
from asdtrrt_ompl.studies.scan_scale.scans import (
    LAS_SCALE_MM,
    read_scan_mm,
    scan_chunks,
    scan_surfaces,
    write_scan,
)
from asdtrrt_ompl.studies.scan_scale.study import parse_sizes

ROOT = Path(__file__).resolve().parents[2]


def test_a_scan_is_reproducible_and_holds_what_was_asked(roadway_problem):
    spec = roadway_problem.scene
    a = np.concatenate(list(scan_chunks(spec, 5000, 3, chunk=2000)))
    b = np.concatenate(list(scan_chunks(spec, 5000, 3, chunk=2000)))
    c = np.concatenate(list(scan_chunks(spec, 5000, 4, chunk=2000)))
    assert a.shape == (5000, 3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert [len(x) for x in scan_chunks(spec, 5000, 3, chunk=2000)] == [2000, 2000, 1000]
    # In the roadway (to the noise), none under the vehicle or inside the bulge or clutter.
    lo = np.array([0.0, -0.5 * spec.roadway_width, 0.0]) - 0.1
    hi = np.array([spec.roadway_length, 0.5 * spec.roadway_width, spec.roadway_height]) + 0.1
    assert np.all((a >= lo) & (a <= hi))
    _, hidden = scan_surfaces(spec)
    noiseless = np.concatenate(list(scan_chunks(spec, 5000, 3, roughness=0.0)))
    assert not hidden(noiseless).any()
    # The clutter near the placement is in the scan: points on the slab and the ledge.
    near_slab = np.all(np.abs(noiseless - [2.4, 2.8, 1.7]) <= [0.5, 1e-6, 0.2], axis=1)
    assert near_slab.any()


@pytest.mark.parametrize("fmt", ["npy", "las", "laz"])
def test_a_scan_file_reads_back(tmp_path, roadway_problem, fmt):
    spec = roadway_problem.scene
    written = []
    path = write_scan(tmp_path / f"scan.{fmt}", spec, 3000, 2, fmt, progress=written.append)
    assert written[-1] == 3000
    back = np.concatenate(list(read_scan_mm(path)))
    expected = np.concatenate(list(scan_chunks(spec, 3000, 2))) * 1e3
    tolerance = 1e-3 * np.abs(expected).max() * 1e-3 if fmt == "npy" else LAS_SCALE_MM
    np.testing.assert_allclose(back, expected, atol=tolerance)
    if fmt == "laz":      # compressed: a LAZ, not a LAS under another name
        assert path.stat().st_size < 0.8 * len(expected) * 20


def test_the_scan_problem_loads_with_the_scan_as_its_cloud(tmp_path, roadway_path):
    from asdtrrt_ompl.problem.roadway import load_problem

    scan = tmp_path / "scan.npy"
    np.save(scan, np.zeros((4, 3), dtype=np.float32))
    problem = load_problem(scan_problem(roadway_path, scan, tmp_path / "p.yaml"))
    assert problem.scene.point_cloud.file == scan.resolve()
    assert problem.scene.point_cloud.resolution == pytest.approx(0.05)


def test_sizes_are_checked():
    assert parse_sizes("6e5, 6e3,3e7") == (6_000, 600_000, 30_000_000)
    for bad, what in (("6e3,x", "point counts"), ("2.5", "number of points"),
                      ("0", "number of points"), ("6e3,6000", "twice")):
        with pytest.raises(UsageError, match=what):
            parse_sizes(bad)


def test_a_child_is_measured_alone(tmp_path):
    run = run_child(python_argv("-c", "import sys; b = bytearray(80 * 2**20); "
                                "print('hi'); sys.exit(3)"), tmp_path / "child")
    assert run.status == 3 and not run.ok and run.stdout.strip() == "hi"
    assert run.peak_rss_mb >= 80 and run.wall_s > 0
    assert (tmp_path / "child.out").read_text().strip() == "hi"
    assert run.reason() == "exit status 3"


def _row(points, **values):
    row = {k: None for k in COLUMNS}
    row.update(points=points, check_status=0, plan_status=0, load_s=1.0, check_rss_mb=400.0,
               plan_rss_mb=500.0, replay_mb=2.0, plan_after_load_s=8.0,
               least_cloud_clearance_mm=100.0, cloud_required_mm=67.5, failure="")
    row.update(values)
    return row


def test_every_target_is_judged_and_a_missing_measurement_misses():
    good = verdicts([_row(6_000), _row(30_000_000, plan_after_load_s=11.9, load_s=29.0)])
    assert [v.status for v in good] == ["PASS"] * 5
    bad = verdicts([_row(6_000), _row(30_000_000, plan_after_load_s=12.1, load_s=31.0,
                                      plan_rss_mb=2100.0, replay_mb=10.5,
                                      least_cloud_clearance_mm=60.0)])
    assert [v.status for v in bad] == ["MISS"] * 5
    failed = verdicts([_row(6_000), _row(30_000_000, plan_status=2, load_s=None,
                                         replay_mb=None, least_cloud_clearance_mm=None,
                                         failure="plan: at most 5000000 points")])
    assert all(v.status == "MISS" for v in failed[:2]) and failed[3].status == "MISS"
    assert "at most 5000000 points" in failed[0].measured
    # A small largest scan is allowed the 10 s of 10 million points.
    assert verdicts([_row(2_000), _row(20_000, load_s=9.0)])[1].passed


def test_raw_distances_are_exact_against_a_brute_force(roadway_world):
    robot, q = roadway_world.robot, roadway_world.q("e")
    rng = np.random.Generator(np.random.PCG64(8))
    tcp = robot.fk(q)[:3, 3]
    points = tcp + rng.normal(0.0, 0.4, (3000, 3))
    measured = RawCloudDistance(robot, points).distances(q, True)
    from asdtrrt_ompl.collision.shapes import point_distances

    data, gdata = robot.model.createData(), robot.collision_model.createData()
    import pinocchio as pin

    pin.forwardKinematics(robot.model, data, q)
    pin.updateGeometryPlacements(robot.model, data, robot.collision_model, gdata)
    for gid, o in enumerate(robot.collision_model.geometryObjects):
        brute = float(point_distances(points, o.geometry, gdata.oMg[gid]).min())
        assert measured[o.name] == pytest.approx(min(brute, 0.5), abs=1e-12)
    kept = crop([points[:1000], points[1000:]], (tcp - 0.1, tcp + 0.1))
    assert len(kept) == int(np.all(np.abs(points - tcp) <= 0.1, axis=1).sum())
    assert cKDTree(points).query(kept)[0].max() == 0.0


def _front_end(*args, cwd=ROOT):
    return subprocess.run([sys.executable, str(ROOT / "benchmark" / "scan_scale.py"), *args],
                          capture_output=True, text=True, cwd=cwd, timeout=600)


def test_the_front_end_refuses_bad_flags_and_a_used_directory(tmp_path):
    bad = _front_end("--sizes", "6e3,abc", "--out", str(tmp_path / "a"))
    assert bad.returncode == 2 and bad.stderr.strip().count("\n") == 0
    assert "--sizes" in bad.stderr
    used = tmp_path / "used"
    used.mkdir()
    (used / "notes.txt").write_text("mine")
    refused = _front_end("--sizes", "2e3", "--out", str(used))
    assert refused.returncode == 2 and refused.stderr.strip().count("\n") == 0
    assert (used / "notes.txt").read_text() == "mine"


@pytest.mark.slow
def test_a_study_of_two_tiny_scans_writes_every_file(tmp_path):
    out = tmp_path / "scan-scale"
    run = _front_end("--sizes", "2e3,2e4", "--out", str(out))
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((out / "scan_scale.csv").open()))
    assert [int(r["points"]) for r in rows] == [2000, 20000]
    for r in rows:
        assert r["check_status"] == r["plan_status"] == "0" and not r["failure"]
        assert float(r["least_cloud_clearance_mm"]) >= float(r["cloud_required_mm"])
        assert 0 < float(r["replay_mb"]) < 10
    summary = (out / "summary.md").read_text()
    assert summary.count("| PASS |") + summary.count("| MISS |") == 5
    assert "scan_scale.py --sizes 2e3,2e4" in (out / "command.txt").read_text()
    assert {p.name for p in (out / "logs").iterdir()} >= {"2000-plan.err", "20000-check.out"}
    assert "[2/2] 20,000 points" in run.stderr
    again = _front_end("--sizes", "2e3", "--out", str(out))
    assert again.returncode == 2                       # used: --force needed

"""``view`` of a damaged or mismatched plan directory: one line about the damaged file, a
warning about a problem file that is not the one planned.

Every damage is made from one real plan; any form of a broken ``trajectory.csv`` must end
in one ``error:`` line naming the file and the line, never numpy's own advice.
"""

from __future__ import annotations

import io
import json
import shutil
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml

from asdtrrt_ompl.cli.main import main


@pytest.fixture(scope="module")
def plan_dir(roadway_plan_dir):
    return roadway_plan_dir[0]


def _copy(plan_dir: Path, tmp_path: Path) -> Path:
    copy = tmp_path / "copy"
    shutil.copytree(plan_dir, copy, ignore=shutil.ignore_patterns("replay.html"))
    return copy


def _view(argv) -> tuple[int, list[str]]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(["view", *argv])
    return code, err.getvalue().strip().splitlines()


def _cut(text: str) -> str:
    return text[: int(len(text) * 0.6)]          # mid-row


def _letters(text: str) -> str:
    lines = text.splitlines()
    lines[5] = lines[5].replace(lines[5].split(",")[2], "abc", 1)
    return "\n".join(lines) + "\n"


def _nan(text: str) -> str:
    lines = text.splitlines()
    lines[3] = ",".join(["nan", *lines[3].split(",")[1:]])
    return "\n".join(lines) + "\n"


def _backwards(text: str) -> str:
    lines = text.splitlines()
    lines[4], lines[8] = lines[8], lines[4]
    return "\n".join(lines) + "\n"


def _extra_field(text: str) -> str:
    lines = text.splitlines()
    lines[2] += ",1"
    return "\n".join(lines) + "\n"


DAMAGE = {"cut mid-row": _cut, "letters": _letters, "nan": _nan, "time backwards": _backwards,
          "extra field": _extra_field}


@pytest.mark.parametrize("damage", sorted(DAMAGE))
def test_a_damaged_trajectory_is_one_line_about_the_file(plan_dir, tmp_path, damage):
    copy = _copy(plan_dir, tmp_path)
    csv = copy / "trajectory.csv"
    csv.write_text(DAMAGE[damage](csv.read_text()))
    code, err = _view([str(copy)])
    assert code == 2
    assert len(err) == 1 and err[0].startswith(f"error: {csv}: damaged"), err
    assert "usecols" not in err[0] and not (copy / "replay.html").exists()


def test_a_binary_trajectory_is_one_line_about_the_file(plan_dir, tmp_path):
    copy = _copy(plan_dir, tmp_path)
    csv = copy / "trajectory.csv"
    csv.write_bytes(csv.read_bytes()[:200] + bytes(range(128, 256)) * 4)
    code, err = _view([str(copy)])
    assert code == 2 and len(err) == 1 and f"{csv}: damaged" in err[0], err


def test_summary_records_the_problem_hash_and_view_warns_on_another_problem(plan_dir,
                                                                          tmp_path,
                                                                          roadway_path):
    import hashlib

    summary = json.loads((plan_dir / "summary.json").read_text())
    assert summary["problem_sha256"] == hashlib.sha256(roadway_path.read_bytes()).hexdigest()
    copy = _copy(plan_dir, tmp_path)
    # The same arm and scene, another pipe: the trajectory still fits the kinematics.
    data = yaml.safe_load(roadway_path.read_text())
    data["pipe"]["length"] = 6500
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(data, sort_keys=False))
    code, err = _view([str(copy), "--problem", str(other)])
    assert code == 0
    warnings = [line for line in err if line.startswith("warning:")]
    assert len(warnings) == 1 and str(other) in warnings[0] and "differs" in warnings[0]
    # The very file planned, under another name: no warning.
    same = tmp_path / "same.yaml"
    same.write_bytes(roadway_path.read_bytes())
    code, err = _view([str(copy), "--problem", str(same), "--out", str(tmp_path / "b.html")])
    assert code == 0 and not [line for line in err if line.startswith("warning:")], err


def test_a_summary_without_the_hash_views_without_a_warning(plan_dir, tmp_path):
    copy = _copy(plan_dir, tmp_path)
    summary = json.loads((copy / "summary.json").read_text())
    del summary["problem_sha256"]
    (copy / "summary.json").write_text(json.dumps(summary))
    code, err = _view([str(copy)])
    assert code == 0 and not err, err

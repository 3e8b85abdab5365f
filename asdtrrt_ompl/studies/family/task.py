"""The whole task over a roadway family, as a follow-up of the family benchmark.

After the family campaign, every planner of the whole-task table
(:func:`~asdtrrt_ompl.studies.whole_task.trials.task_planners`) plans and retimes the whole
installation task (every segment, TOPP-RA and the paper's quintic retiming, the dense
re-check) in every written scene (``scenes/``), ``task_trials`` trials per planner and scene
(the family file's ``benchmark.task_trials``, default 1; ``quick.task_trials`` under
``--quick``), under the campaign's seed, time
limit and clearance; trials run in supervised worker processes, ``--jobs`` at once, as the
single scene's (:func:`~asdtrrt_ompl.studies.whole_task.trials.run_trials`).  It writes
``family_task_runs.csv`` (one row per scene, planner and trial) and a section of
``summary.md``: per planner, the scenes whose task it completed and its operation time and
end-effector path over them, and AS-DTRRT's per-scene ratio to each peer (geometric mean,
median, worst scene, share of scenes won) over the scenes both completed.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from asdtrrt_ompl.bench import (
    ASDTRRT,
    SCENES,
    FinishedJob,
    StopSignal,
    local_workers,
    markdown_table,
    protocol_from_record,
    select_planners,
    write_csv,
)
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.names import current_name
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir, read_manifest
from asdtrrt_ompl.planners.seeding import derive_seed
from asdtrrt_ompl.studies.tables import number_text
from asdtrrt_ompl.studies.whole_task.followup import TaskFollowUp
from asdtrrt_ompl.studies.whole_task.table import failure_table
from asdtrrt_ompl.studies.whole_task.trials import run_trials, task_planners

#: The file of every trial.
FAMILY_TASK_RUNS = "family_task_runs.csv"


def family_trials(scene_paths: list[tuple[str, str]], configs, trials: int, seed: int
                  ) -> list[tuple[str, object, int, int]]:
    """``(problem path, config, trial, seed)`` of every trial: scene by scene, each scene's
    trials with the seeds of the single scene's whole task (derived from the campaign seed,
    the scene and the trial; the same for every planner)."""
    return [(path, config, trial, derive_seed(seed, "whole task", name, trial))
            for name, path in scene_paths for trial in range(trials) for config in configs]


def scene_summary(table: pd.DataFrame) -> tuple[str, pd.DataFrame]:
    """The Markdown of the family's whole task and its per-planner rows (module
    docstring)."""
    table = table.rename(columns=current_name)
    scenes = sorted(set(table["scene"]))
    per_scene = (table.groupby(["planner", "scene"])
                 .agg(done=("success", "any"), time=("duration_s", "median"),
                      path=("ee_path_length_mm", "median"))
                 .reset_index())
    rows = []
    for planner, group in per_scene.groupby("planner", sort=True):
        ok = group[group["done"]]
        rows.append([planner, f"{len(ok)}/{len(scenes)}",
                     _median_text(ok["time"], 2), _median_text(ok["path"], 0)])
    md = [markdown_table(["planner", "scenes completed", "operation time s (median over "
                          "scenes)", "ee path mm (median over scenes)"], rows), ""]
    mine = per_scene[(per_scene["planner"] == ASDTRRT) & per_scene["done"]].set_index("scene")
    ratio_rows = []
    out = []
    for peer, group in per_scene.groupby("planner", sort=True):
        if peer == ASDTRRT:
            continue
        theirs = group[group["done"]].set_index("scene")
        both = sorted(set(mine.index) & set(theirs.index))
        for metric, column in (("operation time", "time"), ("ee path", "path")):
            r = pd.Series({s: mine.loc[s, column] / theirs.loc[s, column] for s in both},
                          dtype=float)
            out.append({"peer": peer, "metric": metric, "scenes": len(r),
                        "geomean": _geomean(r), "median": float(r.median()) if len(r)
                        else math.nan, "worst": float(r.max()) if len(r) else math.nan,
                        "worst_scene": str(r.idxmax()) if len(r) else "",
                        "won_share": float((r < 1.0).mean()) if len(r) else math.nan})
            last = out[-1]
            ratio_rows.append([peer, metric, str(last["scenes"]), number_text(last["geomean"]),
                               number_text(last["median"]),
                               f"{number_text(last['worst'])} ({last['worst_scene']})"
                               if last["worst_scene"] else "—",
                               f"{100 * last['won_share']:.0f} %" if len(r) else "—"])
    md += [f"{ASDTRRT}'s per-scene median over each peer's, over the scenes both completed "
           "(ratios < 1 favour AS-DTRRT; TOPP-RA operation time):", "",
           markdown_table(["peer", "metric", "scenes", "geometric mean", "median",
                           "worst (scene)", "scenes won"], ratio_rows), ""]
    return "\n".join(md), pd.DataFrame(out)


def _geomean(r: pd.Series) -> float:
    r = r[(r > 0) & np.isfinite(r)]
    return float(np.exp(np.log(r).mean())) if len(r) else math.nan


def _median_text(values: pd.Series, digits: int) -> str:
    return "—" if not len(values) else f"{float(values.median()):.{digits}f}"



def family_whole_task(root: Path, configs, trials: int, seed: int, time_limit: float,
                      clearance: float | None = None, workers: int = 1,
                      should_stop=lambda: False, say=None) -> tuple[pd.DataFrame, str]:
    """The whole task in every scene of the family campaign written in ``root`` (its
    ``scenes/``): ``(every trial, the summary.md section)``; an empty table and "" when no
    trial finished."""
    from asdtrrt_ompl.task.family import INDEX

    index = json.loads((root / SCENES / INDEX).read_text(encoding="utf-8"))
    scene_paths = [(s["name"], str((root / SCENES / s["file"]).resolve()))
                   for s in index["scenes"]]
    planners = task_planners(configs)
    items = family_trials(scene_paths, planners, trials, seed)
    names = {path: name for name, path in scene_paths}
    table = run_trials(items, time_limit, should_stop=should_stop, report=say,
                       clearance=clearance, workers=workers)
    if not len(table):
        return table, ""
    table.insert(0, "scene", [names[path] for path in table.pop("problem")])
    text, _ = scene_summary(table)
    failed = table[~table["success"].astype(bool)]
    failures = failure_table(table) if len(failed) else "Every trial completed the task."
    return table, (
        f"## The whole task over the scenes (paper Table 3's measure)\n\n"
        f"{trials} trial(s) per planner and scene ({len(scene_paths)} scenes), "
        f"{time_limit:g} s per planned segment; the task corner-cuts every planner's path the "
        f"same way, so pipelines, `-raw`/`-eager` variants and AS-DTRRT's ablations other "
        f"than DTRRT are left out. Every trial: `{FAMILY_TASK_RUNS}`.\n\n{text}\n"
        f"{failures}\n")


class FamilyTask(TaskFollowUp):
    """The whole task in every scene of a family campaign (module docstring).  Off with
    ``enabled=False`` (``--no-task``) and under ``--equal-time``."""

    files = (FAMILY_TASK_RUNS,)
    kind = "family"

    def run(self, done: FinishedJob) -> str:
        from asdtrrt_ompl.problem.family import load_family

        spec = load_family(done.request.problem).benchmark
        trials = spec.quick_task_trials if done.request.quick else spec.task_trials
        if trials == 0:
            return ""
        p = done.job.protocol
        table, text = family_whole_task(done.outputs.root, done.job.configs, trials, p.seed,
                                        p.time_limit, p.clearance,
                                        local_workers(done.request), done.should_stop,
                                        done.say)
        if len(table):
            write_csv(done.outputs, FAMILY_TASK_RUNS, table)
        return text


def task_again(campaign: Path, out: Path, trials: int, jobs: int, say, command: str
               ) -> str:
    """The whole task in every scene of a finished family campaign's directory, with its
    planners, seed, time limit and clearance (its manifest), ``trials`` per planner and
    scene, ``jobs`` worker processes at once; into the new or empty directory ``out``
    (``family_task.md``, :data:`FAMILY_TASK_RUNS`, ``command.txt``); the section's text.
    The first SIGINT or SIGTERM stops after the trials in progress."""
    from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
    from asdtrrt_ompl.task.family import INDEX

    index = campaign / SCENES / INDEX
    manifest = read_manifest(campaign)
    if not index.is_file() or manifest is None or "planners" not in manifest.get("meta", {}):
        raise UsageError(f"{campaign}: not a family campaign's directory (no {SCENES}/{INDEX} "
                         "or no campaign manifest)")
    meta = manifest["meta"]
    protocol = protocol_from_record(meta, 1)
    configs = select_planners(load_planner_configs(default_planner_dir()),
                              ",".join(p["display_name"] for p in meta["planners"]))
    outputs = OutputDir(out, "family_task.py", Layout(exclusive=True), "new").check()
    outputs.open()
    outputs.write_text("command.txt", command + "\n")
    with StopSignal() as stop:
        table, text = family_whole_task(campaign, configs, trials, protocol.seed,
                                        protocol.time_limit, protocol.clearance,
                                        jobs, stop.flag.is_set, say)
    if len(table):
        write_csv(outputs, FAMILY_TASK_RUNS, table)
    outputs.write_text("family_task.md", text or "(no whole-task trial finished)\n")
    outputs.set_status("stopped" if stop.flag.is_set() else "complete")
    return text


__all__ = ["FAMILY_TASK_RUNS", "FamilyTask", "family_trials", "family_whole_task",
           "scene_summary", "task_again"]

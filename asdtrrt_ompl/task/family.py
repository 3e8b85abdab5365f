"""A roadway family: seeded scene draws, validated as ``check`` validates a problem, redrawn
when refused; the family's index and its benchmark experiments.

Scene ``k`` (from 1) draws from its own NumPy stream,
``default_rng(SeedSequence(seed, spawn_key=(k,)))``, so the first scenes of a family do not
depend on its count (``--quick`` benchmarks the first ones).  A draw is refused, and the
next draw taken from the same stream, when its corridor opening is below the family's
``min_gap``, when the written file would not load, when a key pose is unreachable or in
collision at the problem's safety clearance
(:meth:`~asdtrrt_ompl.collision.world.World.key_pose_failures`), when a straight line of the
task cannot be made (both what ``check`` reports), or when the benchmark's transport or
approach query cannot be set up.  Same family file, same bytes.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import yaml

from asdtrrt_ompl.collision.world import build_world
from asdtrrt_ompl.errors import CommandError, ProblemError, SegmentError
from asdtrrt_ompl.problem.family import FamilySpec
from asdtrrt_ompl.problem.family_draw import draw_scene, read_base, scene_text
from asdtrrt_ompl.problem.roadway import Problem, load_problem
from asdtrrt_ompl.problem.safety import with_clearance
from asdtrrt_ompl.task.planned import make_segment_setup
from asdtrrt_ompl.task.roadway import roadway_experiments
from asdtrrt_ompl.task.segments import task_segments
from asdtrrt_ompl.task.straight import straight_segment

INDEX = "family.json"


@dataclass(frozen=True)
class FamilyScene:
    """One accepted scene: its file's text, what was drawn, its tightness, its redraws."""

    name: str
    index: int
    text: str
    params: dict
    gap_mm: float
    corridor_mm: float
    refused: tuple[str, ...]

    @property
    def file_name(self) -> str:
        return f"{self.name}.yaml"


@dataclass(frozen=True)
class Family:
    spec: FamilySpec
    scenes: tuple[FamilyScene, ...]

    @property
    def redraws(self) -> int:
        return sum(len(s.refused) for s in self.scenes)

    def index_text(self) -> str:
        """``family.json``: the family, its ranges and every scene's parameters, tightness
        and redraws (with the reason of each refused draw)."""
        spec = self.spec
        record = {
            "family": spec.name, "file": spec.file.name, "base": spec.base.name,
            "seed": spec.seed, "count": len(self.scenes), "min_gap_mm": spec.min_gap,
            "ranges": {k: list(v) for k, v in spec.ranges}, "bracket_sides": list(spec.sides),
            "redraws": self.redraws,
            "scenes": [{"name": s.name, "file": s.file_name, "params": s.params,
                        "gap_mm": s.gap_mm, "corridor_mm": s.corridor_mm,
                        "redraws": len(s.refused), "refused": list(s.refused)}
                       for s in self.scenes]}
        return json.dumps(record, indent=1) + "\n"


def scene_stream(seed: int, index: int) -> np.random.Generator:
    """The NumPy generator of scene ``index`` (from 1) of a family seeded ``seed``."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


def generate_family(spec: FamilySpec, count: int | None = None,
                    say: Callable[[str], None] | None = None,
                    clearance: float | None = None, workers: int = 1) -> Family:
    """The family's first ``count`` scenes (default: all), each validated (module docstring)
    at its own safety clearance or at ``clearance`` [mm] (``--clearance``: the draws kept may
    then differ from the family's at its own).

    Every scene draws from its own stream (:func:`scene_stream`), so ``workers`` processes
    may draw scenes at once and the family is the same byte for byte; ``say`` gets one line
    per scene, in scene order.

    Raises
    ------
    ProblemError
        The family file or its base is bad (one line).
    CommandError
        A scene found no valid draw within ``spec.max_redraws`` redraws.
    """
    base = read_base(spec)
    n = spec.count if count is None else min(count, spec.count)
    workers = max(1, min(int(workers), n))
    if workers == 1:
        drawn = (_one_scene(spec, base, k, clearance) for k in range(1, n + 1))
        return Family(spec, tuple(_said(s, say) for s in drawn))
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: a fresh interpreter (no threads or OMPL state inherited); SIGINT ignored there,
    # the command that started the pool handles it and the pool goes with it.
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                             initializer=_ignore_sigint) as pool:
        futures = [pool.submit(_one_scene, spec, base, k, clearance) for k in range(1, n + 1)]
        try:
            return Family(spec, tuple(_said(f.result(), say) for f in futures))
        except BaseException:
            for f in futures:
                f.cancel()
            raise


def _said(scene: FamilyScene, say: Callable[[str], None] | None) -> FamilyScene:
    if say:
        say(f"scene {scene.name}: gap {scene.gap_mm:.0f} mm, {len(scene.refused)} redraw(s)")
    return scene


def _ignore_sigint() -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _one_scene(spec: FamilySpec, base, k: int, clearance: float | None) -> FamilyScene:
    rng = scene_stream(spec.seed, k)
    name = f"{spec.name}-{k:02d}"
    refused: list[str] = []
    for attempt in range(spec.max_redraws + 1):
        drawn = draw_scene(spec, base, rng, name)
        header = (f"Scene {k} of the roadway family {spec.name!r} ({spec.file.name}, seed "
                  f"{spec.seed}): draw {attempt + 1} of its stream ({attempt} refused).\n"
                  "Written by `python -m asdtrrt_ompl family`; change the family file, not "
                  "this one.")
        text = scene_text(drawn, header)
        reason = refusal(spec, drawn.gap_mm, text, spec.file.parent / f"{name}.yaml",
                         clearance)
        if reason is None:
            return FamilyScene(name, k, text, drawn.params, drawn.gap_mm, drawn.corridor_mm,
                               tuple(refused))
        refused.append(reason)
    raise CommandError(f"{spec.file}: scene {name}: no valid draw in {spec.max_redraws + 1} "
                       f"draws (last refused: {refused[-1]}); widen the ranges or raise "
                       "family.max_redraws")


def refusal(spec: FamilySpec, gap_mm: float, text: str, path: Path,
            clearance: float | None = None) -> str | None:
    """Why the scene ``text`` (to be written at ``path``) is refused, or None; at the
    scene's own safety clearance, or at ``clearance`` [mm] (``--clearance``)."""
    if gap_mm < spec.min_gap:
        return f"corridor opening {gap_mm:.0f} mm < min_gap {spec.min_gap:g} mm"
    try:
        problem = load_problem(path, yaml.safe_load(text))
        if clearance is not None:
            problem = with_clearance(problem, clearance)
        world = build_world(problem)
    except ProblemError as exc:
        return str(exc).splitlines()[0].removeprefix(f"{path}: ")
    failures = world.key_pose_failures()
    if failures:
        return failures[0]
    for name, kind, a, b, attached in task_segments(world):   # check's straight lines
        if kind == "straight":
            try:
                straight_segment(world, name, world.q(a), world.q(b), attached)
            except SegmentError as exc:
                return str(exc).splitlines()[0]
    for experiment in roadway_experiments(problem):
        try:
            experiment.make_setup()
        except Exception as exc:  # noqa: BLE001 - any failure to build the query refuses it
            line = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            return f"{experiment.name}: cannot be set up: {line}"
    # The transport's ends inside the carrying space's bounds (OMPL's planners refuse an end
    # that is not, as an invalid start or goal).
    seg = make_segment_setup(world, "transport", world.q("a2"), world.q("d"), True)
    for label, state in (("start", seg.start), ("goal", seg.goal)):
        if np.any(state < seg.carry.low) or np.any(state > seg.carry.high):
            return f"roadway-transport: the {label} is outside the carrying space's bounds"
    return None


def family_experiments(problems: list[tuple[str, Problem]]) -> list:
    """The benchmark's experiments of every scene: ``<scene>-transport`` and
    ``<scene>-approach`` (the roadway's queries, :mod:`asdtrrt_ompl.task.roadway`)."""
    out = []
    for name, problem in problems:
        for e in roadway_experiments(problem):
            query = e.name.removeprefix("roadway-")
            out.append(replace(e, name=f"{name}-{query}",
                               description=f"scene {name}: {e.description}"))
    return out


def scene_problems(family: Family, where: Path) -> list[tuple[str, Problem]]:
    """The scenes as problems, as if written into ``where`` (not read from disk)."""
    return [(s.name, load_problem(where / s.file_name, yaml.safe_load(s.text)))
            for s in family.scenes]


def read_written(index: str | Path, clearance: float | None = None
                 ) -> list[tuple[str, Problem]]:
    """The scenes a ``family.json`` lists, loaded from the files beside it (with their
    safety clearance replaced by ``clearance`` [mm] when given).

    Raises
    ------
    ProblemError
        An unreadable index or scene file (one line).
    """
    index = Path(index)
    try:
        record = json.loads(index.read_text(encoding="utf-8"))
        names = [(s["name"], s["file"]) for s in record["scenes"]]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ProblemError(f"{index}: not a family index: {exc}") from None
    problems = [(name, load_problem(index.parent / file)) for name, file in names]
    if clearance is not None:
        problems = [(name, with_clearance(p, clearance)) for name, p in problems]
    return problems


def write_family(family: Family, write: Callable[[str, str], object]):
    """Write every scene file and ``family.json`` through ``write(name, text)``; what
    ``write`` returned for ``family.json`` (its path)."""
    for s in family.scenes:
        write(s.file_name, s.text)
    return write(INDEX, family.index_text())


__all__ = ["INDEX", "Family", "FamilyScene", "family_experiments",
           "generate_family", "read_written", "refusal", "scene_problems", "scene_stream",
           "write_family"]

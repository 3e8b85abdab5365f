"""Collision-checker throughput on the roadway scene with the pipe attached (one thread).

Usage::

    python benchmark/bench_checker.py [problems/roadway.yaml] [--states N] [--motions N]
        [--out results/checker/bench.md]

Prints and writes (Markdown) state checks per second — on uniform random configurations
within the joint limits (what a planner's sampler draws) and on valid ones only — and swept
motion checks per second on random motions between valid states with the joint-space step
lengths a planner takes.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from asdtrrt_ompl.collision.checker import CollisionChecker  # noqa: E402
from asdtrrt_ompl.model.robot import Robot  # noqa: E402
from asdtrrt_ompl.model.scene import Scene  # noqa: E402
from asdtrrt_ompl.problem.roadway import load_problem  # noqa: E402


def _rate(fn, items, repeat=3):
    """Best-of-``repeat`` calls per second of ``fn`` over ``items``."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for it in items:
            fn(*it) if isinstance(it, tuple) else fn(it)
        best = min(best, time.perf_counter() - t0)
    return len(items) / best, best / len(items)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("problem", nargs="?", default=str(ROOT / "problems" / "roadway.yaml"))
    ap.add_argument("--states", type=int, default=20000)
    ap.add_argument("--motions", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=str(ROOT / "results" / "checker" / "bench.md"))
    args = ap.parse_args(argv)

    problem = load_problem(args.problem)
    robot = Robot(problem.robot, problem.pipe)
    scene = Scene.from_spec(problem.scene, problem.pipe)
    t0 = time.perf_counter()
    checker = CollisionChecker(robot, scene, pipe_attached=True)
    build = time.perf_counter() - t0
    rng = np.random.default_rng(args.seed)

    Q = robot.random_configuration(rng, args.states)
    valid = np.array([checker.is_valid(q) for q in Q])
    free = Q[valid]
    if len(free) < 50:                        # make sure the valid-only figure is meaningful
        extra = robot.random_configuration(rng, 20 * args.states)
        free = np.concatenate([free, [q for q in extra if checker.is_valid(q)]])
    rate_all, t_all = _rate(checker.is_valid, list(Q))
    rate_free, t_free = _rate(checker.is_valid, list(free))
    rate_cl, t_cl = _rate(checker.clearance, list(free[:500]), repeat=1)

    motion_rows = []
    for step in (0.05, 0.2):
        pairs = []
        for q in free:
            d = rng.normal(size=6)
            q2 = np.clip(q + step * d / np.linalg.norm(d), robot.lower, robot.upper)
            if checker.is_valid(q2):
                pairs.append((q, q2))
            if len(pairs) == args.motions:
                break
        checker._cache.clear()
        checker.reset_counters()
        t0 = time.perf_counter()
        ok = [checker.check_motion(a, b) for a, b in pairs]
        dt = time.perf_counter() - t0
        motion_rows.append((step, len(pairs), len(pairs) / dt, dt / len(pairs),
                            float(np.mean(ok)), checker.n_distance_calls / len(pairs)))

    cmd = "python benchmark/bench_checker.py " + " ".join(
        a for a in (argv if argv is not None else sys.argv[1:]))
    lines = [
        "# Collision-checker benchmark (roadway, pipe attached, one thread)",
        "",
        f"Command: `{cmd.strip()}`",
        "",
        f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores "
        f"(shared), Python {platform.python_version()}",
        f"Scene: {len(scene.objects)} primitives, {len(scene.points)} points "
        f"({len(checker._voxels)} OcTree leaves of {scene.resolution * 1e3:.0f} mm); "
        f"{len(checker.env_pairs) + len(checker.cloud_bodies)} robot-scene pairs, "
        f"{len(checker.self_pairs)} self pairs; checker built in {build * 1e3:.0f} ms.",
        "",
        "| measurement | per second | per call |",
        "|---|---:|---:|",
        f"| state checks, uniform random states ({valid.mean():.1%} valid) "
        f"| {rate_all:,.0f} | {t_all * 1e6:.1f} µs |",
        f"| state checks, valid states only | {rate_free:,.0f} | {t_free * 1e6:.1f} µs |",
        f"| clearance (signed distance), valid states | {rate_cl:,.0f} | "
        f"{t_cl * 1e6:.0f} µs |",
    ]
    for step, n, rate, per, frac, calls in motion_rows:
        lines.append(f"| swept motion checks, joint step {step} ({n} motions between valid "
                     f"states, {frac:.0%} certified, {calls:.1f} distance calls each) "
                     f"| {rate:,.0f} | {per * 1e3:.2f} ms |")
    lines.append("")
    text = "\n".join(lines)
    print(text)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

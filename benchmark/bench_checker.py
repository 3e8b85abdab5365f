"""Collision-checker throughput on the roadway scene with the pipe attached (one thread),
the package against the frozen reference of its pre-speed-up code, in one process.

Usage::

    python benchmark/bench_checker.py [problems/roadway.yaml] [--states N] [--motions N]
        [--repeat R] [--out results/checker/bench.md]

Prints and writes (Markdown), per measurement, calls per second of the package ("new") and
of :mod:`asdtrrt_ompl.collision.reference` ("old": the same answers, computed as before) and
their ratio: state checks on uniform random configurations within the joint limits (what a
planner's sampler draws) and on valid ones only, clearances, swept joint-space motion checks
with the joint steps a planner takes (and the joint-space cheap check, which ``checkMotion``
does not run first: it would only add to the certificate), carried motion checks in the
reduced space (``CarryMotionValidator.checkMotion``) of the protocol's step (0.0271) and long
shortcuts of 10-77 steps, the carry map ``state_to_q`` (one state at a time, and a motion's
samples at once) and the carried motion cheap check.  Motions start at valid states.

A second table times the package's checker with the problem's safety section (every pair
keeping its required distance, :mod:`asdtrrt_ompl.collision.safety`) against the same
checker requiring contact-freedom only, on the same states and motions (valid under both).

Times are CPU times of this process (the machine is shared), the best of ``--repeat`` runs
with old and new taking turns; every run starts cold (state memo, remembered clearances,
mapped states forgotten).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after
from asdtrrt_ompl.collision import reference as ref
from asdtrrt_ompl.collision.carry import CarrySpace, WristBranch
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.world import build_world
from asdtrrt_ompl.ompl_bridge.arm import (
    CHEAP_CHECK_STEP,
    bisection_order,
    cheap_check_configurations,
    joint_samples,
)
from asdtrrt_ompl.ompl_bridge.carry import setup_carry_space
from asdtrrt_ompl.problem.roadway import load_problem

ROOT = Path(__file__).resolve().parents[1]

#: The protocol's step in the reduced space (initial step over the lever arm).
CARRY_STEP = 0.0271


def _best(fn, repeat: int, reset) -> float:
    """Best CPU time [s] of ``fn()`` over ``repeat`` runs, ``reset()`` before each."""
    best = np.inf
    for _ in range(repeat):
        reset()
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def _compare(label, n, old, new, repeat, reset_old, reset_new):
    """Time ``old()`` and ``new()`` (each doing ``n`` calls) taking turns: a table row."""
    t_old, t_new = np.inf, np.inf
    for _ in range(repeat):
        t_old = min(t_old, _best(old, 1, reset_old))
        t_new = min(t_new, _best(new, 1, reset_new))
    row = (label, n / t_old, n / t_new, t_old / t_new, t_new / n)
    print(f"{label}: old {row[1]:,.0f}/s, new {row[2]:,.0f}/s, x{row[3]:.2f}", flush=True)
    return row


def _nothing():
    return None


def _old_cheap_check(checker, Q) -> bool:
    """The cheap check's collision checks of ``Q`` in bisection order, as before."""
    return all(ref.is_valid(checker, Q[i]) for i in bisection_order(len(Q)).tolist())


def _state(si, x):
    s = si.allocState()
    for i, v in enumerate(x):
        s[i] = float(v)
    return s


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("problem", nargs="?", default=str(ROOT / "problems" / "roadway.yaml"))
    ap.add_argument("--states", type=argtypes.positive_int, default=20000)
    ap.add_argument("--motions", type=argtypes.positive_int, default=300)
    ap.add_argument("--repeat", type=argtypes.positive_int, default=3)
    ap.add_argument("--seed", type=argtypes.seed, default=1)
    ap.add_argument("--out", default=str(ROOT / "results" / "checker" / "bench.md"))
    args = ap.parse_args(argv)
    R = args.repeat

    world = build_world(load_problem(args.problem))
    robot, scene = world.robot, world.scene
    t0 = time.perf_counter()
    new = CollisionChecker(robot, scene, pipe_attached=True)
    build = time.perf_counter() - t0
    old = CollisionChecker(robot, scene, pipe_attached=True)      # the reference's twin
    cert = ref.ReferenceCertificate(old)
    rng = np.random.default_rng(args.seed)

    def cold_new():
        new.clear_memo()

    def cold_old():
        cert.clear_cache()

    rows = []
    Q = robot.random_configuration(rng, args.states)
    valid = np.array([new.is_valid(q) for q in Q])
    free = Q[valid]
    if len(free) < 50:                        # make sure the valid-only figure is meaningful
        extra = robot.random_configuration(rng, 20 * args.states)
        free = np.concatenate([free, [q for q in extra if new.is_valid(q)]])
    rows.append(_compare(f"state checks, uniform random states ({valid.mean():.1%} valid)",
                         len(Q), lambda: [ref.is_valid(old, q) for q in Q],
                         lambda: [new.is_valid(q) for q in Q], R, _nothing, cold_new))
    rows.append(_compare("state checks, valid states only", len(free),
                         lambda: [ref.is_valid(old, q) for q in free],
                         lambda: [new.is_valid(q) for q in free], R, _nothing, cold_new))
    few = free[:500]
    rows.append(_compare("clearance (signed distance), valid states", len(few),
                         lambda: [ref.clearance(old, q) for q in few],
                         lambda: [new.clearance(q) for q in few], 1, _nothing, cold_new))

    for step in (0.0271, 0.05, 0.2):
        pairs = []
        for q in free:
            d = rng.normal(size=6)
            q2 = np.clip(q + step * d / np.linalg.norm(d), robot.lower, robot.upper)
            if new.is_valid(q2):
                pairs.append((q, q2))
            if len(pairs) == args.motions:
                break
        new.clear_memo()
        new.reset_counters()
        ok = [new.check_motion(a, b) for a, b in pairs]
        calls = new.n_distance_calls / len(pairs)
        rows.append(_compare(
            f"swept motion checks, joint step {step} ({len(pairs)} motions between valid "
            f"states, {np.mean(ok):.0%} certified, {calls:.1f} distance calls each)",
            len(pairs), lambda p=pairs: [cert.check_motion(a, b) for a, b in p],
            lambda p=pairs: [new.check_motion(a, b) for a, b in p], R, cold_old, cold_new))
        if step == 0.05:
            # The joint-space cheap check (not run by checkMotion: compare with the row above).
            samples = [joint_samples(new, a, b) for a, b in pairs]
            rows.append(_compare(
                f"joint-space cheap check (SweptMotionValidator.cheap_check), joint step {step}",
                len(pairs), lambda m=samples: [_old_cheap_check(old, Qs) for Qs in m],
                lambda m=samples: [cheap_check_configurations(new, Qs) for Qs in m], R,
                _nothing, cold_new))

    # -- the reduced carrying space ------------------------------------------------------
    branch = WristBranch.of(world.q("a2"))
    carry = CarrySpace(robot, world.carry_axis, branch)
    old_carry = ref.ReferenceCarrySpace(robot, world.carry_axis, branch)
    _, si = setup_carry_space(new, carry)
    mv = si._asdtrrt_keepalive[1]

    def cold_carry():
        cold_new()
        carry.clear_memo()

    S = rng.uniform(carry.low, carry.high, size=(20 * args.motions, 4))
    Sq, okq = carry.states_to_q(S)
    starts = [s for s, q, k in zip(S, Sq, okq, strict=True) if k and new.is_valid(q)]
    short, long_ = [], []
    for s in starts[:args.motions]:
        d = rng.normal(size=4)
        short.append((s, np.clip(s + CARRY_STEP * d / np.linalg.norm(d), carry.low, carry.high)))
    for s in starts[args.motions:args.motions + args.motions // 3]:
        d = rng.normal(size=4)
        k = int(rng.integers(10, 78))
        long_.append((s, np.clip(s + k * CARRY_STEP * d / np.linalg.norm(d), carry.low,
                                 carry.high)))
    for label, M in (("one step 0.0271", short), ("10-77 steps", long_)):
        states = [(_state(si, a), _state(si, b)) for a, b in M]
        ok = [si.checkMotion(a, b) for a, b in states]
        rows.append(_compare(
            f"carried motion checks (CarryMotionValidator.checkMotion), {label} ({len(M)} "
            f"motions from valid states, {np.mean(ok):.0%} valid)", len(M),
            lambda m=M: [ref.carry_check_motion(cert, old_carry, a, b) for a, b in m],
            lambda st=states: [si.checkMotion(a, b) for a, b in st], R, cold_old, cold_carry))
    rows.append(_compare(
        f"carried motion cheap check, one step ({len(short)} motions)", len(short),
        lambda: [ref.carry_cheap_check(old, old_carry, a, b, CHEAP_CHECK_STEP, bisection_order)
                 for a, b in short],
        lambda: [mv.cheap_check(a, b) for a, b in short], R, _nothing, cold_carry))
    Sm = S[:2000]
    rows.append(_compare("state_to_q, one state at a time", len(Sm),
                         lambda: [old_carry.state_to_q(s) for s in Sm],
                         lambda: [carry.state_to_q(s) for s in Sm], R, _nothing, cold_carry))
    rows.append(_compare("state_to_q, remembered states", len(Sm),
                         lambda: [old_carry.state_to_q(s) for s in Sm],
                         lambda: [carry.state_to_q(s) for s in Sm], R, _nothing, _nothing))
    for k in (4, 100):
        chunks = [Sm[i:i + k] for i in range(0, len(Sm), k)]
        rows.append(_compare(f"state_to_q, {k} states at once (states_to_q)", len(Sm),
                             lambda c=chunks: [[old_carry.state_to_q(s) for s in x] for x in c],
                             lambda c=chunks: [carry.states_to_q(x) for x in c], R, _nothing,
                             cold_carry))

    safety_rows = _safety_rows(world, robot, scene, free, rng, args.motions, R)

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
        f"({len(new.bounds.cloud.voxels)} OcTree leaves of {scene.resolution * 1e3:.0f} mm); "
        f"{len(new.env_pairs) + len(new.cloud_bodies)} robot-scene pairs, "
        f"{len(new.self_pairs)} self pairs; checker built in {build * 1e3:.0f} ms.",
        "",
        "Old: `asdtrrt_ompl/collision/reference.py` (the code before the speed-up, same "
        "answers); new: "
        f"the package.  CPU time, best of {R} runs taking turns, each from a cold start.",
        "",
        "| measurement | old per second | new per second | new / old | new per call |",
        "|---|---:|---:|---:|---:|",
    ]
    for label, r_old, r_new, ratio, per in rows:
        unit = f"{per * 1e3:.2f} ms" if per >= 1e-3 else f"{per * 1e6:.1f} µs"
        lines.append(f"| {label} | {r_old:,.0f} | {r_new:,.0f} | {ratio:.2f} | {unit} |")
    lines += ["", f"With the problem's safety section ({_safety_text(world)}) against "
              "contact-freedom only: the same checker, the same states and motions.", "",
              "| measurement | contact-free per second | with clearances per second | "
              "ratio | with clearances per call |", "|---|---:|---:|---:|---:|"]
    for label, r_old, r_new, ratio, per in safety_rows:
        unit = f"{per * 1e3:.2f} ms" if per >= 1e-3 else f"{per * 1e6:.1f} µs"
        lines.append(f"| {label} | {r_old:,.0f} | {r_new:,.0f} | {ratio:.2f} | {unit} |")
    lines.append("")
    text = "\n".join(lines)
    print(text)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    return 0


def _safety_text(world) -> str:
    s = world.problem.safety
    return (f"clearance {s.clearance * 1e3:g} mm, self clearance {s.self_clearance * 1e3:g} "
            f"mm, pipe swing allowance {world.clearances.pipe_allowance * 1e3:.1f} mm")


def _safety_rows(world, robot, scene, free, rng, n_motions: int, repeat: int) -> list:
    """The rows of the second table (module docstring)."""
    plain = CollisionChecker(robot, scene, pipe_attached=True)
    safe = CollisionChecker(robot, scene, pipe_attached=True, clearances=world.clearances)
    both = [q for q in free if safe.is_valid(q)]

    def cold_plain():
        plain.clear_memo()

    def cold_safe():
        safe.clear_memo()

    rows = [_compare(f"state checks, states valid under both ({len(both)})", len(both),
                     lambda: [plain.is_valid(q) for q in both],
                     lambda: [safe.is_valid(q) for q in both], repeat, cold_plain, cold_safe)]
    pairs = []
    for q in both:
        d = rng.normal(size=6)
        q2 = np.clip(q + 0.05 * d / np.linalg.norm(d), robot.lower, robot.upper)
        if safe.is_valid(q2):
            pairs.append((q, q2))
        if len(pairs) == n_motions:
            break
    ok = [safe.check_motion(a, b) for a, b in pairs]
    rows.append(_compare(f"swept motion checks, joint step 0.05 ({len(pairs)} motions, "
                         f"{np.mean(ok):.0%} certified with clearances)", len(pairs),
                         lambda: [plain.check_motion(a, b) for a, b in pairs],
                         lambda: [safe.check_motion(a, b) for a, b in pairs], repeat,
                         cold_plain, cold_safe))
    branch = WristBranch.of(world.q("a2"))
    spaces = {}
    for name, checker in (("plain", plain), ("safe", safe)):
        carry = CarrySpace(robot, world.carry_axis, branch)
        spaces[name] = (carry, setup_carry_space(checker, carry)[1])
    S = rng.uniform(spaces["safe"][0].low, spaces["safe"][0].high, size=(20 * n_motions, 4))
    Q, okq = spaces["safe"][0].states_to_q(S)
    starts = [s for s, q, k in zip(S, Q, okq, strict=True) if k and safe.is_valid(q)]
    moves = []
    for s in starts[:n_motions]:
        d = rng.normal(size=4)
        moves.append((s, np.clip(s + CARRY_STEP * d / np.linalg.norm(d),
                                 spaces["safe"][0].low, spaces["safe"][0].high)))

    def carried(name):
        carry, si = spaces[name]
        states = [(_state(si, a), _state(si, b)) for a, b in moves]
        return lambda: [si.checkMotion(a, b) for a, b in states]

    def cold(name, checker):
        def reset():
            checker.clear_memo()
            spaces[name][0].clear_memo()
        return reset

    rows.append(_compare(f"carried motion checks, one step 0.0271 ({len(moves)} motions)",
                         len(moves), carried("plain"), carried("safe"), repeat,
                         cold("plain", plain), cold("safe", safe)))
    return rows


if __name__ == "__main__":
    leave_after(main)

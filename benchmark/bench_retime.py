"""Time TOPP-RA against the quintic retimer on random 6-D polylines.

Both retimers run in this process on the same paths with the paper's §4.2 limits (derated
by eq (22) with ``--load``/``--capacity``).  Printed per path: trajectory durations, their
ratio, and compute times; then medians.  ``--tube`` adds the re-check/repair loop with a
stand-in validity test (only configurations within that joint-space distance of the
polyline are valid), to time the repair rounds.

    python benchmark/bench_retime.py --paths 10 --waypoints 12 --seed 1
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from asdtrrt_ompl.cli import argtypes
from asdtrrt_ompl.cli.harness import leave_after
from asdtrrt_ompl.trajectory import derated_limits, limit_ratios, retime_quintic, retime_toppra
from asdtrrt_ompl.trajectory.trajectory import polyline_distance

DEG = np.pi / 180.0
V_MAX = np.array([20 * DEG, 20 * DEG, 0.25, 20 * DEG, 20 * DEG, 20 * DEG])
A_MAX = V_MAX.copy()  # 20 °/s² and 250 mm/s²: numerically the same as the velocities


def random_polyline(rng: np.random.Generator, n: int, step: float) -> np.ndarray:
    """A random walk of ``n`` waypoints with per-joint steps up to ``step`` (rad or m)."""
    w = np.cumsum(rng.uniform(-step, step, size=(n, 6)), axis=0)
    w[:, 2] = 3.0 + 0.5 * np.tanh(w[:, 2])  # joint 3 stays inside a 2.5-3.5 m stroke
    return w


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--paths", type=argtypes.positive_int, default=10)
    ap.add_argument("--waypoints", type=argtypes.positive_int, default=12)
    ap.add_argument("--step", type=argtypes.positive_float, default=0.5,
                    help="max per-joint step [rad or m]")
    ap.add_argument("--seed", type=argtypes.seed, default=1)
    ap.add_argument("--load", type=argtypes.nonnegative_float, default=0.0,
                    help="carried mass m [kg], eq (22)")
    ap.add_argument("--capacity", type=argtypes.positive_float, default=800.0,
                    help="m_max [kg], eq (22)")
    ap.add_argument("--tube", type=argtypes.positive_float, default=None,
                    help="also run the repair loop with this tube radius [joint units]")
    args = ap.parse_args(argv)

    rng = np.random.default_rng(args.seed)
    v, a = derated_limits(V_MAX, A_MAX, args.load, args.capacity)
    retime_toppra(random_polyline(rng, 3, args.step), v, a)  # import and warm up toppra

    rows = []
    print(f"{'path':>4} {'T_toppra[s]':>11} {'T_quintic[s]':>12} {'ratio':>6} "
          f"{'cpu_toppra[ms]':>14} {'cpu_quintic[ms]':>15} {'v_ratio':>8} {'a_ratio':>8}"
          + ("  repairs  T_repaired[s]  cpu_repair[ms]" if args.tube else ""))
    for i in range(args.paths):
        w = random_polyline(rng, args.waypoints, args.step)
        t0 = time.perf_counter()
        tt = retime_toppra(w, v, a)
        c_t = time.perf_counter() - t0
        t0 = time.perf_counter()
        tq = retime_quintic(w, v, a)
        c_q = time.perf_counter() - t0
        rv, ra = limit_ratios(tt, v, a, dt=0.005)
        row = [tt.duration, tq.duration, tt.duration / tq.duration, 1e3 * c_t, 1e3 * c_q, rv, ra]
        line = (f"{i:>4} {row[0]:>11.2f} {row[1]:>12.2f} {row[2]:>6.3f} {row[3]:>14.1f} "
                f"{row[4]:>15.3f} {rv:>8.6f} {ra:>8.6f}")
        if args.tube:
            def valid(q, w=w, tube=args.tube):
                return polyline_distance(w, q) <= tube

            t0 = time.perf_counter()
            tr = retime_toppra(w, v, a, is_valid_config=valid)
            c_r = time.perf_counter() - t0
            row += [tr.repairs, tr.duration, 1e3 * c_r]
            line += f"  {tr.repairs:>7d}  {tr.duration:>13.2f}  {1e3 * c_r:>14.1f}"
        rows.append(row)
        print(line)
    med = np.median(np.array(rows), axis=0)
    print(f"median: T_toppra {med[0]:.2f} s, T_quintic {med[1]:.2f} s, ratio {med[2]:.3f}; "
          f"compute toppra {med[3]:.1f} ms, quintic {med[4]:.3f} ms"
          + (f"; repaired T {med[8]:.2f} s in {med[9]:.1f} ms" if args.tube else ""))


if __name__ == "__main__":
    leave_after(main)

"""Benchmark of the classes of issue 13 (the educational arms, the small mechanisms, the general
spherical-wrist 6R and the three-parallel 6R): robot.ik and robot.ik_batch per class.

For one robot of each class it prints the median time of one ``robot.ik`` call (all solutions,
limits on), the median time of the class's raw ``solve`` on the same targets (the rest of the
``robot.ik`` time is the pipeline's: target checks, offsets, limits, the solutions object), the
batch throughput (``robot.ik_batch``, best of the runs), the mean number of solutions and the
worst FK residual (``.error``) of the returned solutions, against the targets of issue 13: at
most 30 us per call and at least 0.5 M poses/s; for a 6R in ``robots/`` (offset_wrist_6r) also the
6R targets, at most 15 us and at least 1 M poses/s. The three-parallel arm is the one of
:mod:`dhlab.ik.three_parallel`'s docstring, built with ``Robot.from_dh``. The machine's load
(``os.getloadavg``) is printed first: other processes share the cores. ``--clock cpu`` times with
the process's CPU time (``time.process_time``) instead of the wall clock, which leaves out the
time the process waits for a core on a loaded machine (it still counts a core shared with
another process's hyperthread).

Run: ``.venv/bin/python benchmarks/bench_ik_small.py [--quick] [--clock cpu] [--only ROBOT ...]``.
"""

import argparse
import math
import os
import statistics
import sys
import time

import numpy as np
from bench_ik import measure

import dhlab

ROBOTS = [
    "openmanipulator_x",
    "pincherx_100",
    "al5d",
    "youbot_arm",
    "widowx_250",
    "pan_tilt_rr",
    "polar_rp",
    "wrist_rrr",
    "gantry_pppr",
    "offset_wrist_6r",
    "three_parallel (from_dh)",
]
SINGLE_US, BATCH_RATE = 30.0, 0.5e6
TARGETS_6R = {"offset_wrist_6r": (15.0, 1e6)}  # a 6R in robots/: the 6R targets of issue 13


def three_parallel_arm():
    """The arm of :mod:`dhlab.ik.three_parallel`'s docstring (axes 2, 3, 4 parallel, random twists)."""
    return dhlab.Robot.from_dh(
        [0.1, 0.4, 0.35, 0.05, 0.07, 0.02],
        [0.7, 0, math.pi, -1.1, 0.9, 0.3],
        [0.2, 0.03, -0.05, 0.1, 0.12, 0.08],
        [0, 0, 0, 0, 0, 0],
    )


def load(name):
    return three_parallel_arm() if name.startswith("three_parallel") else dhlab.load_robot(name)


def solve_us(robot, T, repeat):
    """Median us of the class's raw ``solve`` (base and tool folded out beforehand)."""
    geo = robot.geometry
    Tc = [T[k % len(T)] for k in range(repeat)]
    if geo.base_inv is not None:
        Tc = [geo.base_inv @ t for t in Tc]
    if geo.tool_inv is not None:
        Tc = [t @ geo.tool_inv for t in Tc]
    solve, consts = geo.module.solve, geo.consts
    times = []
    for t in Tc:
        t0 = time.perf_counter()
        solve(consts, t)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e6


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer samples")
    ap.add_argument("--only", nargs="*", help="robots to run (default: all)")
    ap.add_argument("--clock", choices=("wall", "cpu"), default="wall", help="wall clock or process CPU time")
    args = ap.parse_args(argv)
    if args.clock == "cpu":  # every timing below (and bench_ik's) reads time.perf_counter
        time.perf_counter = time.process_time
    rng = np.random.default_rng(7)
    n_single, n_batch, n_acc = (2000, 100_000, 200) if args.quick else (20000, 1_000_000, 1000)
    print("load average (1, 5, 15 min): " + ", ".join(f"{v:.2f}" for v in os.getloadavg()) + f"; clock: {args.clock}")
    print(
        f"{'robot':25s} {'class':19s} {'ik us':>7s} {'solve us':>8s} {'batch poses/s':>14s} {'sols':>5s} "
        f"{'worst resid':>11s}  {'target':>14s}  met (single / batch)"
    )
    for name in args.only or ROBOTS:
        robot = load(name)
        us, rate, per, worst, T = measure(robot, rng, n_single, n_batch, n_acc, 3 if args.quick else 5)
        raw = solve_us(robot, T, min(n_single, 5000))
        single_t, batch_t = TARGETS_6R.get(name, (SINGLE_US, BATCH_RATE))
        met = ("ok" if us <= single_t else "SLOW") + " / " + ("ok" if rate >= batch_t else "SLOW")
        target = f"{single_t:.0f}us {batch_t / 1e6:.1f}M/s"
        print(
            f"{name:25s} {robot.geometry.name:19s} {us:7.1f} {raw:8.1f} {rate:14,.0f} {per:5.2f} {worst:11.1e}"
            f"  {target:>14s}  {met}"
        )
    print("load average (1, 5, 15 min): " + ", ".join(f"{v:.2f}" for v in os.getloadavg()))
    return 0


if __name__ == "__main__":
    sys.exit(main())

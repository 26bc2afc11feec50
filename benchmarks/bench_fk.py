"""Forward-kinematics speed: batched FK of 1,000,000 Puma 560 configurations.

Prints configurations per second for ``robot.fk(Q)`` (Q of shape (N, 6)), the ratio to a
per-configuration Python loop over ``robot.fk(q)`` measured in the same run (on a sample,
extrapolated), and the time of one ``robot.fk(q)`` call. Goal (issue 2): >= 3 M configs/s
on one core. Run: ``.venv/bin/python benchmarks/bench_fk.py [--n 1000000]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import dhlab
from dhlab import dh


def best_of(fn, repeat):
    """Smallest wall time of ``repeat`` calls, in seconds."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="configurations in the batch")
    parser.add_argument("--loop", type=int, default=20_000, help="configurations in the Python loop sample")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)

    robot = dhlab.load_robot("puma560")
    rng = np.random.default_rng(2024)
    Q = rng.uniform(robot.limits[:, 0], robot.limits[:, 1], size=(args.n, robot.n))
    sample = Q[: args.loop]

    batch_best, batch_median = best_of(lambda: robot.fk(Q), args.repeat)
    loop_best, _ = best_of(lambda: [robot.fk(q) for q in sample], max(1, args.repeat // 2))
    loop_rate = args.loop / loop_best
    one_best, _ = best_of(lambda: robot.fk(sample[0]), 1)
    k = 2000
    single_us = min(best_of(lambda: [robot.fk(q) for q in sample[:k]], 3)) / k * 1e6
    check = np.abs(robot.fk(sample[:1000]) - np.array([robot.fk(q) for q in sample[:1000]])).max()

    rows = [
        ("batch robot.fk(Q), best", args.n / batch_best, batch_best),
        ("batch robot.fk(Q), median", args.n / batch_median, batch_median),
        (f"Python loop robot.fk(q), {args.loop} (extrapolated)", loop_rate, args.n / loop_rate),
    ]
    print(f"Puma 560 forward kinematics, N = {args.n:,}, default block {dh.fk_batch.__defaults__[0]}")
    print(f"{'method':<48} {'configs/s':>12} {'time for N (s)':>15}")
    for name, rate, t in rows:
        print(f"{name:<48} {rate:>12,.0f} {t:>15.3f}")
    print(f"ratio batch / loop: {args.n / batch_best / loop_rate:,.0f}x")
    print(f"one robot.fk(q): {single_us:.1f} us")
    print(f"goal >= 3,000,000 configs/s: {'met' if args.n / batch_best >= 3e6 else 'NOT met'}")
    print(f"max |batch - loop| on 1000 configurations: {check:.1e}")


if __name__ == "__main__":
    main()

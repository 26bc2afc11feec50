"""Update time of ``View.show(q)`` (goal: <= 5 ms per update, to follow a slider drag).

Prints a table: robot, joints, median and 95th percentile ms per update, and the ratio to
the 5 ms goal. Run: ``.venv/bin/python benchmarks/bench_view.py``.
"""

import time

import numpy as np

import dhlab
from dhlab.viz import View

GOAL_MS = 5.0
ROBOTS = ["planar_2r", "scara", "stanford_arm", "puma560", "puma560_mdh", "ur5"]


def bench(name, updates=300, seed=0):
    robot = dhlab.load_robot(name)
    view = View(robot)
    rng = np.random.default_rng(seed)
    Q = robot.limits[:, 0] + (robot.limits[:, 1] - robot.limits[:, 0]) * rng.random((updates, robot.n))
    times = []
    for q in Q:
        t0 = time.perf_counter()
        view.show(q)
        times.append((time.perf_counter() - t0) * 1e3)
    return robot, np.median(times), np.percentile(times, 95)


def main():
    print(f"{'robot':<14} {'joints':<7} {'median ms':>10} {'p95 ms':>8} {'median / goal':>14}")
    for name in ROBOTS:
        robot, med, p95 = bench(name)
        print(f"{name:<14} {robot.joint_types:<7} {med:>10.3f} {p95:>8.3f} {med / GOAL_MS:>14.3f}")
    print(f"goal: <= {GOAL_MS} ms per update")


if __name__ == "__main__":
    main()

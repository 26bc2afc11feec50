"""Analytic against numerical IK on the same seeded Puma 560 poses.

For each set of poses (generic, near the wrist singularity, near the joint limits) it prints
the time per pose, the solutions found, and the failures of ``robot.ik`` (closed form, all
branches) and of :func:`dhlab.numeric.solve_dls` (damped least squares, one solution, started
from the middle of the joint ranges offset by a seeded random step). A numeric "failure" is no
convergence; "out of limits" counts converged solutions outside the limits
(angles wrapped to (-180, 180] degrees first). Run:
``.venv/bin/python benchmarks/bench_numeric.py [--n 200]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import dhlab
from dhlab.numeric import solve_dls


def pose_sets(robot, n, rng):
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    generic = rng.uniform(lo, hi, (n, robot.n))
    wrist = rng.uniform(lo, hi, (n, robot.n))
    wrist[:, 4] = rng.choice([-1, 1], n) * 10.0 ** rng.uniform(-6, -2, n)  # theta5 within 1e-2 rad of 0
    limits = rng.uniform(lo, hi, (n, robot.n))
    j = rng.integers(0, robot.n, n)
    side = rng.integers(0, 2, n)
    limits[np.arange(n), j] = np.where(side == 0, lo[j], hi[j]) + np.where(side == 0, 1e-3, -1e-3)
    return {"generic": generic, "near wrist singularity": wrist, "near joint limits": limits}


def residual_ok(robot, q, T, tol=1e-9):
    F = robot.fk(q)
    return np.abs(F[:3, 3] - T[:3, 3]).max() < tol and np.abs(F[:3, :3] - T[:3, :3]).max() < tol


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=200, help="poses per set")
    parser.add_argument("--robot", default="puma560")
    args = parser.parse_args(argv)
    robot = dhlab.load_robot(args.robot)
    rng = np.random.default_rng(2024)
    mid = robot.limits.mean(axis=1)
    robot.ik(robot.fk(mid))  # classify once, outside the timing
    rows = []
    for name, Q in pose_sets(robot, args.n, rng).items():
        T = robot.fk(Q)
        starts = mid + 0.3 * rng.standard_normal(Q.shape)
        t0 = time.perf_counter()
        analytic = [robot.ik(Tk) for Tk in T]
        ta = (time.perf_counter() - t0) / len(T)
        t0 = time.perf_counter()
        numeric = [solve_dls(robot, Tk, q0=s) for Tk, s in zip(T, starts)]
        tn = (time.perf_counter() - t0) / len(T)
        a_found = np.mean([len(s) for s in analytic])
        a_fail = sum(not any(residual_ok(robot, q, Tk) for q in s.q) for s, Tk in zip(analytic, T))
        n_conv = [r.success and residual_ok(robot, r.q, Tk) for r, Tk in zip(numeric, T)]
        n_fail = sum(not c for c in n_conv)
        wrapped = [np.where(robot.is_prismatic, r.q, np.remainder(r.q + np.pi, 2 * np.pi) - np.pi) for r in numeric]
        n_out = sum(c and not robot.within_limits(q) for c, q in zip(n_conv, wrapped))
        iters = np.median([r.iterations for r in numeric])
        rows.append((name, ta, a_found, a_fail, tn, iters, n_fail, n_out))
    head = (
        f"{'poses (' + robot.name + ', ' + str(args.n) + ' each)':<34} {'analytic us/pose':>16} "
        f"{'solutions':>9} {'failed':>6} | {'numeric us/pose':>15} {'iters':>5} {'solutions':>9} "
        f"{'failed':>6} {'out of limits':>13}"
    )
    print(head)
    print("-" * len(head))
    for name, ta, a_found, a_fail, tn, iters, n_fail, n_out in rows:
        print(
            f"{name:<34} {ta * 1e6:>16.1f} {a_found:>9.2f} {a_fail:>6d} | {tn * 1e6:>15.1f} {iters:>5.0f} "
            f"{1:>9d} {n_fail:>6d} {n_out:>13d}"
        )
    print(
        "analytic: all closed-form solutions inside the limits (failed = none reproduces the pose "
        "to 1e-9 m/rad);\nnumeric: damped least squares from a seeded start near mid-range, one "
        "solution (failed = no convergence to 1e-9 in 200 iterations)."
    )


if __name__ == "__main__":
    main()

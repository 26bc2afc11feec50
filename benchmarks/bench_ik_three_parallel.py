"""Speed of the three-parallel-6R class (dhlab.ik.three_parallel).

Per arm: median microseconds of one ``robot.ik`` call (all solutions, ``limits=True``), poses per
second of ``robot.ik_batch`` on 20,000 poses (best of 5 runs; vectorised; the few poses near a tangent or a double root through the scalar solver), the
worst FK residual (position in m, rotation in rad) of every returned solution, and, when the
optional ``ik_geo`` package imports, ik-geo's median microseconds per ``get_ik`` call measured in
this run on the same targets. The Puma 560's ``robot.ik`` median is printed first, as a yardstick
of the machine's load. Arms: the first row of IK-Geo's ``IK_3_parallel`` and
``IK_3_parallel_2_intersecting`` test files (tests/data/ik_geo) and seeded random arms of both
decompositions. Targets (issue 13): <= 30 us single, >= 0.5 M poses/s batch. Run:

    .venv/bin/python benchmarks/bench_ik_three_parallel.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_ik_geo_cases import rows  # noqa: E402
from test_ik_spherical_wrist_general import fk_residual  # noqa: E402
from test_ik_three_parallel import random_three_parallel_arm  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_ik import time_batch  # noqa: E402

import dhlab  # noqa: E402
from dhlab.poe import robot_from_poe  # noqa: E402

IKGEO = {"IK_3_parallel": "three_parallel", "IK_3_parallel_2_intersecting": "three_parallel_two_intersecting"}


def median_us(f, repeat=200, rounds=5):
    f()
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(repeat):
            f()
        times.append((time.perf_counter() - t0) / repeat * 1e6)
    return float(np.median(times))


def arms():
    for name in IKGEO:
        arm, _, _ = next(rows(name))
        yield f"{name} row 1", arm, IKGEO[name]
    for seed in range(2):
        for inter in (False, True):
            rng = np.random.default_rng(seed + 10 * inter)
            yield f"random {'intersecting' if inter else 'sp6'} {seed}", random_three_parallel_arm(rng, inter), None


def main():
    puma = dhlab.load_robot("puma560")
    Tp = puma.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    print(f"yardstick: puma560 robot.ik {median_us(lambda: puma.ik(Tp)):.1f} us")
    try:
        import ik_geo
    except ImportError:
        ik_geo = None
    print(f"{'arm':34} {'ik us':>8} {'batch poses/s':>14} {'worst pos':>10} {'worst rot':>10} {'ik-geo us':>10}")
    rng = np.random.default_rng(0)
    for label, arm, family in arms():
        robot = robot_from_poe(arm)
        assert robot.geometry.name == "three-parallel-6R", robot.geometry.reasons
        Q = rng.uniform(-np.pi, np.pi, (200, 6))
        T = robot.fk(Q)
        us = median_us(lambda robot=robot, T0=T[0]: robot.ik(T0, limits=True))
        rate = time_batch(robot, robot.fk(rng.uniform(-np.pi, np.pi, (20000, 6))))  # best of 5 runs
        batch = robot.ik_batch(T, limits=False)
        worst = np.zeros(2)
        for i in range(len(T)):
            for q in batch.q[i][batch.valid[i]]:
                worst = np.maximum(worst, fk_residual(robot, q, T[i]))
        peer = "-"
        if ik_geo is not None and family is not None:
            solver = getattr(ik_geo.Robot, family)(arm.H.T.tolist(), arm.P.T.tolist())
            R0 = (T[0][:3, :3] @ arm.R_nT.T).T
            peer = f"{median_us(lambda solver=solver, R0=R0, p0=T[0][:3, 3]: solver.get_ik(R0, p0)):.1f}"
        print(f"{label:34} {us:8.1f} {rate:14.0f} {worst[0]:10.1e} {worst[1]:10.1e} {peer:>10}")


if __name__ == "__main__":
    main()

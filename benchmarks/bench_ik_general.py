"""Speed of the general spherical-wrist class (dhlab.ik.spherical_wrist_general).

Per arm: median microseconds of one ``robot.ik`` call (all solutions, ``limits=True``) and of the
class's raw ``solve``, poses per second of ``robot.ik_batch`` on 100,000 poses (vectorised in
blocks of 4096; singular and edge poses go through the scalar solver), and the worst FK residual
(position in m, rotation in rad) of every returned solution. The Puma 560's ``robot.ik`` median
and ``ik_batch`` rate are printed first, as a yardstick of the machine's load. Arms: the teaching
robot file, the skewed Puma, roboticstoolbox's Stanford (a3 = 0.0203 m), and seeded random arms of
each decomposition. Targets (issue 13): <= 30 us single, >= 0.5 M poses/s batch. Run:

    .venv/bin/python benchmarks/bench_ik_general.py
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_ik_spherical_wrist_general import CASES, fk_residual, random_spherical_arm  # noqa: E402

import dhlab  # noqa: E402
from dhlab.poe import robot_from_poe  # noqa: E402


def arms():
    puma = dhlab.load_robot("puma560")
    yield "offset_wrist_6r (file)", dhlab.load_robot("offset_wrist_6r")
    yield (
        "puma, alpha2 = 0.4",
        dhlab.Robot.from_dh(
            puma.a,
            [math.pi / 2, 0.4, -math.pi / 2, math.pi / 2, -math.pi / 2, 0],
            puma.d,
            puma.theta,
            limits=puma.limits,
        ),
    )
    st = dhlab.load_robot("stanford_arm")
    a = st.a.copy()
    a[2] = 0.0203
    yield (
        "rtb Stanford",
        dhlab.Robot.from_dh(a, st.alpha, st.d, st.theta, types="RRPRRR", limits=st.limits, tool=st.tool),
    )
    rng = np.random.default_rng(0)
    for family in CASES:
        yield f"random {family}", robot_from_poe(random_spherical_arm(rng, family))


def reference_us(poses=2000):
    """Median us of ``robot.ik`` and ``ik_batch`` poses/s on the Puma 560 (elbow-wrist-6R): the machine's yardstick."""
    puma = dhlab.load_robot("puma560")
    Ts = puma.fk(np.random.default_rng(2).uniform(puma.limits[:, 0], puma.limits[:, 1], (poses, 6)))
    times = []
    for T in Ts:
        t0 = time.perf_counter()
        puma.ik(T)
        times.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    Tb = np.concatenate([Ts] * 50)
    puma.ik_batch(Tb)
    return 1e6 * float(np.median(times)), len(Tb) / (time.perf_counter() - t0)


def main(poses=2000, batch=100_000):
    rng = np.random.default_rng(1)
    us, rate = reference_us()
    print(f"yardstick: puma560 (elbow-wrist-6R) robot.ik median {us:.1f} us, ik_batch {rate:,.0f} poses/s in this run")
    print(
        f"{'arm':34s} {'case':15s} {'ik us':>8s} {'solve us':>9s} {'batch poses/s':>14s} {'mean sols':>9s} "
        f"{'worst pos':>10s} {'worst rot':>10s}"
    )
    for label, robot in arms():
        geo = robot.geometry
        lo, hi = robot.limits[:, 0], robot.limits[:, 1]
        Ts = robot.fk(rng.uniform(lo, hi, (poses, 6)))
        times, counts = [], []
        for T in Ts:
            t0 = time.perf_counter()
            sols = robot.ik(T)
            times.append(time.perf_counter() - t0)
            counts.append(len(sols))
        raw = []
        for T in Ts[:500]:
            Tc = T if geo.base_inv is None else geo.base_inv @ T
            Tc = Tc if geo.tool_inv is None else Tc @ geo.tool_inv
            t0 = time.perf_counter()
            geo.module.solve(geo.consts, Tc)
            raw.append(time.perf_counter() - t0)
        Tb = robot.fk(rng.uniform(lo, hi, (batch, 6)))
        robot.ik_batch(Tb[:100])
        t0 = time.perf_counter()
        robot.ik_batch(Tb)
        rate = len(Tb) / (time.perf_counter() - t0)
        worst_p = worst_r = 0.0
        for T in Ts[:300]:
            for s in robot.ik(T):
                p, r = fk_residual(robot, s.q, T)
                worst_p, worst_r = max(worst_p, p), max(worst_r, r)
        print(
            f"{label:34s} {geo.consts.case:15s} {1e6 * np.median(times):8.1f} {1e6 * np.median(raw):9.1f} "
            f"{rate:14,.0f} {np.mean(counts):9.2f} {worst_p:10.1e} {worst_r:10.1e}"
        )


if __name__ == "__main__":
    main()

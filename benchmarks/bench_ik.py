"""Benchmark of robot.ik (one call, all solutions, limits on) and robot.ik_batch, per class.

Prints, for one robot of every class: the median time of a single ``robot.ik`` call in
microseconds, the batch throughput in poses/s (best of 5 runs), the mean number of solutions and the worst FK
residual over all returned solutions. Where roboticstoolbox-python (``pip install
roboticstoolbox-python``) or ik-geo's Python bindings (``pip install ik-geo``) are installed,
the same targets of the Puma 560, KR5 and UR5 also go through them in the same run (ik-geo with
the decomposition of its paper that fits each arm, roboticstoolbox's analytic ``ikine_a`` for
the Puma), and their times, exact solutions per pose and the ratios are printed. A peer that is
not installed is said so; no figure is ever quoted. Both are optional: dhlab never imports them.

Run: ``make bench`` or ``.venv/bin/python benchmarks/bench_ik.py [--quick] [--six] [--batch N]``
(``--six``: only the 6R arms of issue 13's speed targets and the Puma variants of
:data:`VARIANTS`, with limits past ±180° and with offsets, base and tool).
"""

import argparse
import statistics
import sys
import time

import numpy as np

import dhlab

ROBOTS = [
    "planar_2r",
    "planar_3r",
    "cartesian_ppp",
    "cylindrical_rpp",
    "spherical_rrp",
    "scara_rrp",
    "scara",
    "elbow_3r",
    "puma560",
    "puma560_mdh",
    "irb140",
    "kr5",
    "stanford_arm",
    "ur5",
]

#: The 6R arms of issue 13's speed targets (<= 15 us per ik call, >= 1 M poses/s in ik_batch).
SIX_R = ["puma560", "puma560_mdh", "irb140", "kr5", "stanford_arm", "ur5", "ur10"]


def puma560_rtb_limits():
    """The Puma 560 with roboticstoolbox's joint limits (``rtb.models.DH.Puma560``: joint 2
    -45°..225°, joint 3 -225°..45°), which extend past ±180°: step 3 must try the 2 pi shifts."""
    puma = dhlab.load_robot("puma560")
    lim = np.radians([[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266]])
    return puma.replace(limits=lim, name="Puma 560 (rtb limits)")


def puma560_offsets_base_tool():
    """The Puma 560 with theta offsets on every joint, a base and a tool transform (the same
    class; step 1 folds base and tool out, step 3 subtracts the offsets)."""
    from dhlab.transforms import pose

    puma = dhlab.load_robot("puma560")
    theta = np.radians([10.0, -20.0, 30.0, -40.0, 50.0, -60.0])
    base = pose(xyz=[0.1, -0.2, 0.3], rpy=[0.1, 0.2, 0.3])
    tool = pose(xyz=[0.01, 0.02, 0.1], rpy=[0.0, 0.3, 0.0])
    return puma.replace(theta=theta, base=base, tool=tool, name="Puma 560 (offsets, base, tool)")


#: Variants that are no robot file: name -> builder.
VARIANTS = {"puma560_rtb": puma560_rtb_limits, "puma560_obt": puma560_offsets_base_tool}


def build(name):
    """A robot file by name, or one of :data:`VARIANTS`."""
    return VARIANTS[name]() if name in VARIANTS else dhlab.load_robot(name)


def sample_targets(robot, n, rng):
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    Q = rng.uniform(lo, hi, (n, robot.n))
    return Q, robot.fk(Q)


def time_single(robot, T, repeat):
    """Median time of one ``robot.ik`` call in microseconds, over ``repeat`` calls cycling through T."""
    return _median_us(robot.ik, T, repeat)


def time_batch(robot, T, repeat=5):
    """Batch throughput in poses/s: the best of ``repeat`` runs (other processes share the cores,
    so the fastest run is the one least disturbed by them)."""
    robot.ik_batch(T[:100])
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        robot.ik_batch(T)
        best = min(best, time.perf_counter() - t0)
    return len(T) / best


def accuracy(robot, T):
    worst, count = 0.0, 0
    for Tk in T:
        sols = robot.ik(Tk)
        count += len(sols)
        for s in sols:
            e = s.error
            worst = max(worst, e["position"], e["orientation"])
    return worst, count / len(T)


def measure(robot, rng, n_single, n_batch, n_acc, runs):
    """``(median us per ik call, batch poses/s, solutions per pose, worst residual, targets)``."""
    _, T = sample_targets(robot, max(n_acc, 1000), rng)
    for Tk in T[:50]:
        robot.ik(Tk)  # warm-up (classification, caches)
    us = time_single(robot, T, n_single)
    _, TB = sample_targets(robot, n_batch, rng)
    rate = time_batch(robot, TB, runs)
    worst, per = accuracy(robot, T[:n_acc])
    return us, rate, per, worst, T


# The ik-geo decomposition (Elias & Wen 2022, table I) that solves each robot in closed form.
IKGEO = {"puma560": "spherical_two_parallel", "kr5": "spherical_two_parallel", "ur5": "three_parallel_two_intersecting"}
RTB = {"puma560": "Puma560"}  # roboticstoolbox DH models with an analytic ikine_a


def _median_us(call, args, repeat):
    call(args[0])
    times = []
    for k in range(repeat):
        a = args[k % len(args)]
        t0 = time.perf_counter()
        call(a)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e6


def ikgeo_points(arm, spherical):
    """The P of ``arm`` (a :class:`dhlab.poe.POE`) as ik-geo's spherical decompositions read it:
    axes 4, 5 and 6 through one point (p_45 = p_56 = 0). dhlab's POE puts each axis's point at
    its DH frame origin, which for axis 4 lies off the wrist centre (e.g. by d4 on the Puma)."""
    P = np.array(arm.P)
    if not spherical:
        return P
    r = np.cumsum(P[:, :-1], axis=1)
    M = [np.eye(3) - np.outer(arm.H[:, i], arm.H[:, i]) for i in (3, 4, 5)]
    c = np.linalg.lstsq(np.vstack(M), np.concatenate([Mi @ r[:, i] for Mi, i in zip(M, (3, 4, 5))]), rcond=None)[0]
    tool = r[:, 5] + P[:, 6]
    P[:, 3], P[:, 4], P[:, 5], P[:, 6] = c - r[:, 2], 0.0, 0.0, tool - c
    return P


def peers(name, robot, T, repeat):
    """(peer, median us per call, solutions per pose) for the peers installed, measured now on
    the same targets; (peer, None, None) for one that is not installed."""
    rows = []
    if name in IKGEO:
        try:
            import ik_geo
        except ImportError:
            rows.append(("ik-geo", None, None))
        else:
            from dhlab.poe import poe_from_robot

            arm = poe_from_robot(robot)  # ik-geo's arms end at frame n: the tool rotation is folded out
            P = ikgeo_points(arm, IKGEO[name].startswith("spherical"))
            peer = getattr(ik_geo.Robot, IKGEO[name])(arm.H.T.tolist(), P.T.tolist())
            targets = [(Tk[:3, :3] @ arm.R_nT.T, Tk[:3, 3]) for Tk in T]
            us = _median_us(lambda t: peer.get_ik(t[0].T, t[1]), targets, repeat)  # R read row-major
            exact = []  # solutions whose FK (dhlab's) reproduces the target to 1e-9
            for Tk, (R, p) in zip(T[:200], targets):
                qs = [np.array(q) for q, _ in peer.get_ik(R.T, p)]
                exact.append(sum(int(np.all(np.isfinite(q)) and np.abs(robot.fk(q) - Tk).max() < 1e-9) for q in qs))
            rows.append((f"ik-geo {IKGEO[name]} (all branches, no limits)", us, statistics.mean(exact)))
    if name in RTB:
        try:
            import roboticstoolbox as rtb
            from spatialmath import SE3
        except ImportError:
            rows.append(("roboticstoolbox-python", None, None))
        else:
            model = getattr(rtb.models.DH, RTB[name])()
            Ts = [SE3(Tk, check=False) for Tk in T]
            us = _median_us(model.ikine_a, Ts, repeat)
            exact = []  # its one solution, judged by its own FK
            for Tk, Ts_k in zip(T[:200], Ts):
                sol = model.ikine_a(Ts_k)
                exact.append(int(bool(sol.success) and np.abs(model.fkine(sol.q).A - Tk).max() < 1e-9))
            rows.append(("roboticstoolbox ikine_a (1 branch)", us, statistics.mean(exact)))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer samples")
    ap.add_argument("--six", action="store_true", help="only the 6R arms of issue 13 (SIX_R and VARIANTS)")
    ap.add_argument("--batch", type=int, default=None, help="poses per ik_batch run")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    n_single, n_batch, n_acc = (2000, 100_000, 200) if args.quick else (20000, 1_000_000, 1000)
    n_batch = args.batch or n_batch
    names = [*SIX_R, *VARIANTS] if args.six else [*ROBOTS, *VARIANTS]
    print(
        f"{'robot':14s} {'class':16s} {'ik median us':>12s} {'batch poses/s':>14s} {'sols/pose':>9s} "
        f"{'worst resid':>11s}"
    )
    measured = {}
    for name in names:
        robot = build(name)
        us, rate, per, worst, T = measure(robot, rng, n_single, n_batch, n_acc, 3 if args.quick else 5)
        measured[name] = (us, per, T)
        print(f"{name:14s} {robot.geometry.name:16s} {us:12.1f} {rate:14,.0f} {per:9.2f} {worst:11.1e}")
    if args.six:
        return 0
    print()
    t0 = time.perf_counter()
    for _ in range(200):
        dhlab.classify(dhlab.load_robot("puma560"))
    print(f"classify (load + recognise) Puma 560: {(time.perf_counter() - t0) / 200 * 1e3:.2f} ms per robot")
    print()
    print("Peers, measured in this run on the same targets (Python calls; ratio = peer time / dhlab time):")
    for name in sorted(set(IKGEO) | set(RTB)):
        us, per, T = measured[name]
        robot = dhlab.load_robot(name)
        free = statistics.mean(len(robot.ik(Tk, limits=False)) for Tk in T[:200])
        for label, value, sols in peers(name, robot, T, n_single // 10):
            if "no limits" in label:
                per = free
            if value is None:
                print(f"  {name:9s} {label}: not installed (optional)")
            else:
                print(
                    f"  {name:9s} {label}: {value:.1f} us median, {sols:.2f} exact solutions/pose; "
                    f"dhlab {us:.1f} us, {per:.2f} -> ratio {value / us:.2f}"
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())

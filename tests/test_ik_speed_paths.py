"""The fast paths of robot.ik and robot.ik_batch give the same answers as the plain definitions.

robot.ik skips work where it provably changes nothing (no 2 pi shift for joints whose limits
hold all of [-pi, pi] or lie inside it, solution objects built lazily, shared branch labels);
robot.ik_batch runs in blocks with a cheap pre-test before the duplicate check. These tests
compare both against a direct reading of the rules in the issue, on many poses.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import dhlab
from dhlab import Robot

TWO_PI = 2.0 * math.pi


def reference_q(robot, values, limits):
    """The rule of the issue, written plainly: subtract offsets, wrap, shift by 2 pi into the limits."""
    offsets = robot.geometry.offsets
    q = []
    for i, (v, off) in enumerate(zip(values, offsets)):
        v = v - off
        lo, hi = robot.limits[i]
        if not robot.is_prismatic[i]:
            v = math.remainder(v, TWO_PI)
            if limits:
                for k in (0, 1, -1):  # no shift when already inside
                    if lo - 1e-12 <= v + k * TWO_PI <= hi + 1e-12:
                        v += k * TWO_PI
                        break
        if limits and not (lo - 1e-12 <= v <= hi + 1e-12):
            return None
        q.append(v)
    return q


def chain_target(robot, T):
    geo = robot.geometry
    Tc = T if geo.base_inv is None else geo.base_inv @ T
    return Tc if geo.tool_inv is None else Tc @ geo.tool_inv


def shifted_puma():
    """A Puma with theta offsets and limits [0, 2 pi] on joints 4 and 6 (the shift path is needed)."""
    puma = dhlab.load_robot("puma560")
    limits = puma.limits.copy()
    limits[3] = [0.0, TWO_PI]
    limits[5] = [-0.5, TWO_PI - 0.5]
    theta = puma.theta + np.array([0.0, 0.3, -0.2, 0.0, 0.1, 0.0])
    return Robot.from_dh(puma.a, puma.alpha, puma.d, theta, types=puma.joint_types, limits=limits, name="shifted puma")


ROBOTS = [
    "puma560",
    "puma560_mdh",
    "kr5",
    "irb140",
    "ur5",
    "stanford_arm",
    "elbow_3r",
    "spherical_rrp",
    "scara",
    "planar_3r",
    "cylindrical_rpp",
]


def three_parallel_arm():
    """The arm of dhlab.ik.three_parallel's docstring (axes 2, 3, 4 parallel, other twists arbitrary)."""
    return Robot.from_dh(
        [0.1, 0.4, 0.35, 0.05, 0.07, 0.02],
        [0.7, 0, math.pi, -1.1, 0.9, 0.3],
        [0.2, 0.03, -0.05, 0.1, 0.12, 0.08],
        [0, 0, 0, 0, 0, 0],
        name="three-parallel arm",
    )


def robot_by_name(name):
    if name == "three_parallel":
        return three_parallel_arm()
    return shifted_puma() if name == "shifted" else dhlab.load_robot(name)


@pytest.mark.parametrize("name", ROBOTS + ["shifted"])
def test_ik_solutions_are_the_reference_rule_applied_to_every_candidate(name):
    robot = robot_by_name(name)
    geo = robot.geometry
    rng = np.random.default_rng(11)
    Q = rng.uniform(robot.limits[:, 0], robot.limits[:, 1], (150, robot.n))
    for T in robot.fk(Q):
        cands, _ = geo.module.solve(geo.consts, chain_target(robot, T))
        for limits in (True, False):
            want = [reference_q(robot, v, limits) for v, _, _ in cands]
            want = [(w, c[1]) for w, c in zip(want, cands) if w is not None]
            got = robot.ik(T, limits=limits)
            if any(c[2] for c in cands):
                continue  # singular: duplicates are merged, checked elsewhere
            assert len(got) == len(want)
            for s, (w, branch) in zip(got, want):
                np.testing.assert_allclose(s.q, w, atol=1e-12, rtol=0)
                assert s.branch == branch


def test_shift_path_is_used_and_keeps_solutions_inside_the_limits():
    robot = shifted_puma()
    rng = np.random.default_rng(12)
    Q = rng.uniform(robot.limits[:, 0], robot.limits[:, 1], (100, 6))
    shifted = 0
    for q, T in zip(Q, robot.fk(Q)):
        sols = robot.ik(T)
        assert len(sols) >= 1
        assert np.all(sols.q >= robot.limits[:, 0] - 1e-12) and np.all(sols.q <= robot.limits[:, 1] + 1e-12)
        assert min(np.abs(s.q - q).max() for s in sols) < 1e-7  # the original q itself, not just mod 2 pi
        shifted += int(np.any(sols.q[:, 3] > math.pi))
    assert shifted > 10


@pytest.mark.parametrize("name", ROBOTS + ["shifted"])
def test_ik_batch_agrees_with_ik_pose_by_pose_across_blocks(name):
    robot = robot_by_name(name)
    rng = np.random.default_rng(13)
    N = 5000  # more than one block
    Q = rng.uniform(robot.limits[:, 0], robot.limits[:, 1], (N, robot.n))
    T = robot.fk(Q)
    T[::7, :3, 3] *= 3.0  # some unreachable
    batch = robot.ik_batch(T)
    assert batch.q.shape[0] == N and batch.valid.shape == batch.q.shape[:2]
    assert np.isnan(batch.q[~batch.valid]).all() and not np.isnan(batch.q[batch.valid]).any()
    for i in range(0, N, 9):
        sols = robot.ik(T[i])
        got = sorted(tuple(np.round(s.q, 8)) for s in sols)
        want = sorted(tuple(np.round(batch.q[i, k], 8)) for k in np.flatnonzero(batch.valid[i]))
        assert len(got) == len(want), i
        np.testing.assert_allclose(np.array(got).reshape(-1, robot.n), np.array(want).reshape(-1, robot.n), atol=1e-7)


def test_ik_batch_removes_duplicates_at_a_singular_wrist_like_ik():
    puma = dhlab.load_robot("puma560")
    rng = np.random.default_rng(14)
    Q = rng.uniform(puma.limits[:, 0], puma.limits[:, 1], (40, 6))
    Q[:, 4] = 0.0
    T = puma.fk(Q)
    batch = puma.ik_batch(T)
    for i in range(40):
        assert batch.valid[i].sum() == len(puma.ik(T[i]))


def test_branch_labels_of_a_solution_are_its_own_copy():
    puma = dhlab.load_robot("puma560")
    T = puma.fk(puma.configurations["qn"])
    first = puma.ik(T, limits=False)
    first[0].branch["elbow"] = "changed by a student"
    again = puma.ik(T, limits=False)
    assert {s.branch["elbow"] for s in again} == {"up", "down"}


def test_lazy_solutions_give_the_same_q_len_and_iteration():
    puma = dhlab.load_robot("puma560")
    T = puma.fk(puma.configurations["qn"])
    sols = puma.ik(T, limits=False)
    q = sols.q
    assert len(sols) == 8 and q.shape == (8, 6) and bool(sols)
    np.testing.assert_array_equal(np.array([s.q for s in sols]), q)
    assert sols.best is sols[0]


def offsets_base_tool_puma():
    """A Puma with theta offsets, limits past ±pi on joints 2 and 3, a base and a tool."""
    from dhlab.transforms import pose

    puma = dhlab.load_robot("puma560")
    limits = np.radians([[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266]])
    theta = np.radians([10.0, -20.0, 30.0, -40.0, 50.0, -60.0])
    base, tool = pose([0.1, -0.2, 0.3], rpy=[0.1, 0.2, 0.3]), pose([0.01, 0.02, 0.1], rpy=[0.0, 0.3, 0.0])
    return puma.replace(theta=theta, limits=limits, base=base, tool=tool, name="puma, offsets, base, tool")


FAST_ROBOTS = [
    "puma560",
    "puma560_mdh",
    "irb140",
    "kr5",
    "stanford_arm",
    "ur5",
    "ur10",
    "offset_wrist_6r",
    "three_parallel",
    "shifted",
    "obt",
]


@pytest.mark.parametrize("name", FAST_ROBOTS)
def test_fast_path_gives_the_general_paths_results_bit_for_bit(name):
    """robot.ik(T) of a float64 ndarray takes the fast path (pipeline.FastPath); the same T as
    a nested list takes the general one. Both must give the same q (exactly), branches, flags
    and reasons, at regular, singular, out-of-limit and unreachable targets."""
    robot = offsets_base_tool_puma() if name == "obt" else robot_by_name(name)
    assert robot.geometry.fast_path
    rng = np.random.default_rng(15)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    Q = rng.uniform(lo - 0.3 * (hi - lo), hi + 0.3 * (hi - lo), (300, robot.n))  # some outside the limits
    Q[::10, 4] = 0.0  # wrist singular
    T = robot.fk(Q)
    T[::13, :3, 3] *= 4.0  # out of reach
    shifted = 0
    for Tk in T:
        fast, general = robot.ik(Tk), robot.ik(Tk.tolist())
        assert len(fast) == len(general)
        assert fast.reason == general.reason
        for a, b in zip(fast, general):
            assert a.q.tolist() == b.q.tolist()
            assert a.branch == b.branch and a.singular == b.singular
        shifted += int(any(np.any(np.abs(s.q) > math.pi) for s in fast))
    if name in ("shifted", "obt", "puma560_mdh"):
        assert shifted > 0  # the 2 pi shift was exercised


@pytest.mark.parametrize("a3", [0.0, 0.0203], ids=["stanford-6R", "spherical-wrist-6R"])
def test_fast_path_leaves_a_prismatic_value_beyond_pi_as_it_is(a3):
    """The solver wraps the angles on the fast path (wrap=True), never a prismatic joint's d:
    a stroke of 3.5..5 m (d3 > pi) comes back as it was, for the textbook Stanford arm and for
    roboticstoolbox's (a3 = 0.0203 m, the general spherical-wrist class)."""
    stanford = dhlab.load_robot("stanford_arm")
    a, limits = stanford.a.copy(), stanford.limits.copy()
    a[2], limits[2] = a3, (3.5, 5.0)
    arm = Robot.from_dh(
        a, stanford.alpha, stanford.d, stanford.theta, types="RRPRRR", limits=limits, tool=stanford.tool
    )
    assert arm.geometry.fast_path
    q = np.array([0.3, -0.5, 4.2, 0.4, 0.6, -0.3])
    sols = arm.ik(arm.fk(q))
    assert any(np.abs(s.q - q).max() < 1e-9 for s in sols)
    assert all(3.5 - 1e-12 <= s.q[2] <= 5.0 + 1e-12 for s in sols)


def test_limits_of_exactly_pi_need_no_shift():
    """A wrapped angle lies in [-pi, pi], so limits of exactly +-180 deg (offset_wrist_6r's joints
    4 and 6) hold every one: no +-2 pi shift is tried there (pipeline.JointTable.shifts), while
    limits reaching past pi on one side (the shifted Puma) do need it."""
    arm = dhlab.load_robot("offset_wrist_6r")
    assert np.isclose(np.abs(arm.limits[[3, 5]]), np.pi).all()
    assert not any(arm.geometry.joint_table.shifts)
    assert any(shifted_puma().geometry.joint_table.shifts)

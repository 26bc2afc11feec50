"""The general spherical-wrist class (dhlab.ik.spherical_wrist_general): seeded random arms of
IK-Geo's spherical families, built here in product-of-exponentials form with random axes and
offsets, written as DH tables (dhlab.poe.robot_from_poe), recognised and solved. Residuals are
computed here from robot.fk and numpy."""

import math

import numpy as np
import pytest
from support import joint_distance

import dhlab
from dhlab.poe import POE, robot_from_poe

CLASS = "spherical-wrist-6R"


def _units(rng, n):
    v = rng.normal(size=(3, n))
    return v / np.linalg.norm(v, axis=0)


def random_spherical_arm(rng, family):
    """A random 6-joint POE arm whose axes 4, 5, 6 meet in a point (p45 = p56 = 0), by family:

    spherical (general positioning arm), spherical_two_parallel (h2 = h3), spherical_two_intersecting
    (p12 = 0: axes 1, 2 meet), two_intersecting_23 (p23 = 0), two_parallel_12 (h1 = h2), rrp (joint 3
    prismatic, p12 = 0)."""
    H, P = _units(rng, 6), rng.uniform(-1, 1, (3, 7))
    P[:, 4] = P[:, 5] = 0.0
    types = "RRRRRR"
    if family == "spherical_two_parallel":
        H[:, 2] = H[:, 1]
    elif family == "two_parallel_12":
        H[:, 1] = H[:, 0]
    elif family == "spherical_two_intersecting":
        P[:, 1] = 0.0
    elif family == "two_intersecting_23":
        P[:, 2] = 0.0
    elif family == "rrp":
        P[:, 1] = 0.0
        types = "RRPRRR"
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return POE(H, P, Q * np.sign(np.linalg.det(Q)), types)


def fk_residual(robot, q, T):
    """(position, rotation) error of FK(q) against T: metres and the rotation angle in radians."""
    F = robot.fk(q)
    dR = F[:3, :3].T @ T[:3, :3]
    vee = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
    angle = math.atan2(np.linalg.norm(vee) / 2, (np.trace(dR) - 1) / 2)  # accurate near 0, unlike acos
    return float(np.linalg.norm(F[:3, 3] - T[:3, 3])), angle


def check_round_trips(robot, rng, poses=10):
    """Every solution FK-exact to 1e-9, the original q among them; returns (worst residual, counts)."""
    worst, counts = 0.0, {}
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    for q in rng.uniform(lo, hi, (poses, 6)):
        T = robot.fk(q)
        sols = robot.ik(T)
        counts[len(sols)] = counts.get(len(sols), 0) + 1
        assert len(sols) >= 1
        assert min(joint_distance(s.q, q, robot.is_prismatic) for s in sols) < 1e-7
        for s in sols:
            pos, rot = fk_residual(robot, s.q, T)
            assert pos < 1e-9 and rot < 1e-9, (pos, rot)
            worst = max(worst, pos, rot)
    return worst, counts


CASES = {
    "spherical": "general",
    "spherical_two_parallel": "parallel-2-3",
    "spherical_two_intersecting": "shoulder-first",
    "two_intersecting_23": "elbow-first",
    "two_parallel_12": "parallel-1-2",
    "rrp": "rrp",
}


@pytest.mark.parametrize("family", list(CASES))
def test_random_arms_of_each_family_are_recognised_and_round_trip(family):
    rng = np.random.default_rng(list(CASES).index(family) + 100)
    for _ in range(15):
        robot = robot_from_poe(random_spherical_arm(rng, family))
        geo = dhlab.classify(robot)
        assert geo.name == CLASS, geo.reasons
        assert geo.consts.case == CASES[family]
        assert any("wrist centre" in r for r in geo.reasons)
        check_round_trips(robot, rng)


def test_ik_batch_agrees_with_ik_on_every_family():
    rng = np.random.default_rng(7)
    for family in CASES:
        robot = robot_from_poe(random_spherical_arm(rng, family))
        lo, hi = robot.limits[:, 0], robot.limits[:, 1]
        Ts = robot.fk(rng.uniform(lo, hi, (8, 6)))
        batch = robot.ik_batch(Ts)
        for T, qs, ok in zip(Ts, batch.q, batch.valid):
            single = robot.ik(T)
            assert ok.sum() == len(single)
            for s in single:
                assert min(joint_distance(s.q, b, robot.is_prismatic) for b in qs[ok]) < 1e-12


def test_ik_batch_agrees_with_ik_at_wrist_singular_and_edge_poses():
    puma = dhlab.load_robot("puma560")
    odd = dhlab.Robot.from_dh(
        puma.a, [math.pi / 2, 0.4, -math.pi / 2, math.pi / 2, -math.pi / 2, 0], puma.d, puma.theta
    )
    near = [0.0, 1e-12, 1e-10, 1e-9, 1e-8, 1e-6, 1e-4, 2e-3, np.pi, np.pi - 1e-9]  # theta5 at and near 0 and pi
    Q = np.array([[0.3, -0.4, 0.5, 0.7, t5, -0.2] for t5 in near] + [[0.1, 0.2, 0.0, 0.3, 0.4, 0.5]])
    Ts = odd.fk(Q)
    batch = odd.ik_batch(Ts)
    for T, qs, ok in zip(Ts, batch.q, batch.valid):
        single = odd.ik(T)
        assert ok.sum() == len(single) >= 1
        for s in single:
            assert min(joint_distance(s.q, b, odd.is_prismatic) for b in qs[ok]) < 1e-12
            pos, rot = fk_residual(odd, s.q, T)
            assert pos < 1e-9 and rot < 1e-9


def test_skewed_puma_and_a_shoulder_offset_arm_are_solved_with_branch_names():
    puma = dhlab.load_robot("puma560")
    odd = dhlab.Robot.from_dh(
        puma.a, [math.pi / 2, 0.4, -math.pi / 2, math.pi / 2, -math.pi / 2, 0], puma.d, puma.theta, limits=puma.limits
    )
    assert odd.geometry.name == CLASS and odd.geometry.consts.case == "shoulder-first"
    check_round_trips(odd, np.random.default_rng(8), poses=30)
    sols = odd.ik(odd.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), limits=False)
    assert {tuple(sorted(s.branch)) for s in sols} == {("elbow", "shoulder", "wrist")}
    assert {s.branch["wrist"] for s in sols} == {"noflip", "flip"}
    for s in sols:  # noflip: sin(theta5) > 0 (DH angle)
        assert (math.sin(s.q[4] + odd.theta[4]) > 0) == (s.branch["wrist"] == "noflip")


def test_robot_file_with_a_shoulder_offset_is_the_general_class():
    robot = dhlab.load_robot("offset_wrist_6r")
    assert robot.geometry.name == CLASS
    assert robot.geometry.consts.case == "general"
    worst, counts = check_round_trips(robot, np.random.default_rng(9), poses=40)
    assert max(counts) >= 4


def test_roboticstoolbox_stanford_with_a3_on_the_prismatic_link_is_solved():
    stanford = dhlab.load_robot("stanford_arm")
    a = stanford.a.copy()
    a[2] = 0.0203  # roboticstoolbox's Stanford(): a3 = 0.0203 m on the prismatic link
    rtb = dhlab.Robot.from_dh(
        a, stanford.alpha, stanford.d, stanford.theta, types="RRPRRR", limits=stanford.limits, tool=stanford.tool
    )
    assert stanford.geometry.name == "stanford-6R"  # the textbook class keeps its table
    assert rtb.geometry.name == CLASS and rtb.geometry.consts.case == "rrp"
    check_round_trips(rtb, np.random.default_rng(10), poses=30)


def test_wrist_singular_pose_gives_a_flagged_exact_representative():
    puma = dhlab.load_robot("puma560")
    odd = dhlab.Robot.from_dh(
        puma.a, [math.pi / 2, 0.4, -math.pi / 2, math.pi / 2, -math.pi / 2, 0], puma.d, puma.theta
    )
    q = np.array([0.3, -0.4, 0.5, 0.7, 0.0, -0.2])  # theta5 = 0: axes 4 and 6 in line
    T = odd.fk(q)
    sols = odd.ik(T)
    singular = [s for s in sols if s.singular]
    assert singular and all("wrist singular" in s.singular for s in singular)
    for s in sols:
        pos, rot = fk_residual(odd, s.q, T)
        assert pos < 1e-9 and rot < 1e-9
    # the representative has theta4 = 0 and theta4 + theta6 of the original
    assert any(
        abs(s.q[3]) < 1e-12 and abs(math.remainder(s.q[5] - (q[3] + q[5]), 2 * math.pi)) < 1e-9 for s in singular
    )


def test_out_of_reach_target_says_so():
    robot = dhlab.load_robot("offset_wrist_6r")
    T = np.eye(4)
    T[:3, 3] = [10.0, 0, 0]
    sols = robot.ik(T)
    assert len(sols) == 0 and "out of reach" in sols.reason


def test_degenerate_spherical_wrist_tables_stay_none_with_the_reason():
    rng = np.random.default_rng(11)
    arm = random_spherical_arm(rng, "spherical")
    H = arm.H.copy()
    H[:, 1] = H[:, 2] = H[:, 0]  # axes 1, 2, 3 parallel
    robot = robot_from_poe(POE(H, arm.P, arm.R_nT, arm.types))
    assert robot.geometry.name == "none"
    assert any("1, 2 and 3 are parallel" in r for r in robot.geometry.reasons)
    P = arm.P.copy()
    P[:, 3] = 0.7 * arm.H[:, 2]  # the wrist centre on axis 3
    robot = robot_from_poe(POE(arm.H, P, arm.R_nT, arm.types))
    assert robot.geometry.name == "none"
    assert any("wrist centre lies on axis 3" in r for r in robot.geometry.reasons)
    P = arm.P.copy()
    P[:, 5] = [0.0, 0.1, 0.0]  # axis 6 misses the point of axes 4 and 5
    robot = robot_from_poe(POE(arm.H, P, arm.R_nT, arm.types))
    assert robot.geometry.name == "none"
    assert any("do not meet in one point" in r or "do not intersect" in r for r in robot.geometry.reasons)


IKGEO = {
    "spherical": "spherical",
    "spherical_two_parallel": "spherical_two_parallel",
    "spherical_two_intersecting": "spherical_two_intersecting",
}


@pytest.mark.parametrize("family", list(IKGEO))
def test_counts_match_ik_geo_on_its_spherical_families(family):
    ik_geo = pytest.importorskip("ik_geo")
    rng = np.random.default_rng(list(IKGEO).index(family) + 200)
    same = more = 0
    for _ in range(10):
        arm = random_spherical_arm(rng, family)
        arm = POE(arm.H, arm.P, np.eye(3), arm.types)  # ik-geo's arms have no tool rotation
        robot = robot_from_poe(arm)
        peer = getattr(ik_geo.Robot, IKGEO[family])(arm.H.T.tolist(), arm.P.T.tolist())
        for q in rng.uniform(-np.pi, np.pi, (10, 6)):
            T = robot.fk(q)
            ours = robot.ik(T, limits=False)
            theirs = [
                np.asarray(s)
                for s, least_squares in peer.get_ik(T[:3, :3].T, T[:3, 3])  # R read row-major
                if not least_squares and max(fk_residual(robot, s, T)) < 1e-9
            ]
            assert all(max(fk_residual(robot, o.q, T)) < 1e-9 for o in ours)
            for s in theirs:  # every exact ik-geo solution is one of ours
                assert min(joint_distance(s, o.q, robot.is_prismatic) for o in ours) < 1e-7
            same += len(ours) == len(theirs)
            more += len(ours) > len(theirs)
    if family == "spherical":  # ik-geo's SP5 drops some exact roots; ours are all FK-exact (checked above)
        assert same >= 90
    else:
        assert same == 100


def _skewed_shoulder_arm():
    """A Puma-like arm (axes 1 and 2 meet) with a skewed elbow, no lateral offsets, no base or tool."""
    puma = dhlab.load_robot("puma560")
    return dhlab.Robot.from_dh(
        puma.a,
        [math.pi / 2, 0.4, -math.pi / 2, math.pi / 2, -math.pi / 2, 0],
        [0.67, 0.0, 0.0, 0.43, 0.0, 0.1],
        puma.theta,
    )


def _random_rotation(rng):
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return Q * np.sign(np.linalg.det(Q))


def test_wrist_centre_on_axis_1_is_a_flagged_shoulder_singularity_and_fk_exact():
    from dhlab.ik.spherical_wrist_general import _about
    from dhlab.ik.subproblems import sp1

    puma = dhlab.load_robot("puma560")  # elbow plane through axis 1 (d2 = d3 = 0), a skewed wrist (alpha4 = 1.2)
    robot = dhlab.Robot.from_dh(
        puma.a, [math.pi / 2, 0, -math.pi / 2, 1.2, -math.pi / 2, 0], [0.67, 0.0, 0.0, 0.43, 0.0, 0.1], puma.theta
    )
    k = robot.geometry.consts
    assert robot.geometry.name == CLASS and k.case == "shoulder-first"
    rng = np.random.default_rng(12)
    for q in rng.uniform(-2.5, 2.5, (5, 6)):
        v = np.subtract(_about(k.h[2], k.o[2], q[2], k.c0), k.meet)
        q[1] = sp1(v, np.linalg.norm(v) * np.array(k.h[0]), k.h[1])[0]  # turn the wrist centre onto axis 1
        T = robot.fk(q)
        sols = robot.ik(T, limits=False)
        assert len(sols) >= 1
        assert all(s.singular and "shoulder singular" in s.singular for s in sols)
        for s in sols:
            pos, rot = fk_residual(robot, s.q, T)
            assert pos < 1e-9 and rot < 1e-9


@pytest.mark.parametrize("delta", [0.0, 1e-12, 1e-9, 1e-6, 1e-3])
def test_at_and_near_the_edge_of_the_workspace_every_solution_is_fk_exact(delta):
    from dhlab.ik.subproblems import _sp3_coefficients, _sub

    robot = _skewed_shoulder_arm()
    k = robot.geometry.consts
    A, B, _ = _sp3_coefficients(_sub(k.c0, k.o[2]), _sub(k.meet, k.o[2]), k.h[2], 0.0)
    q3_edge = math.atan2(B, A) + math.pi  # the elbow angle of the largest reach (SP3's extreme)
    rng = np.random.default_rng(13)
    for _ in range(5):
        q = rng.uniform(-1.0, 1.0, 6)
        q[2] = math.remainder(q3_edge + delta, 2 * math.pi)
        T = robot.fk(q)
        sols = robot.ik(T, limits=False)
        assert len(sols) >= 1
        for s in sols:
            pos, rot = fk_residual(robot, s.q, T)
            assert pos < 1e-9 and rot < 1e-9
        # the original comes back to the accuracy the fold allows (sqrt of the rounding at the edge)
        assert min(joint_distance(s.q, q, robot.is_prismatic) for s in sols) < 1e-6


@pytest.mark.parametrize("family", list(CASES))
def test_vectorised_batch_agrees_with_the_scalar_path_pose_by_pose(family):
    from dhlab.ik import spherical_wrist_general as swg

    rng = np.random.default_rng(list(CASES).index(family) + 300)
    robots = [robot_from_poe(random_spherical_arm(rng, family)) for _ in range(3)]
    if family == "spherical":
        robots.append(dhlab.load_robot("offset_wrist_6r"))
    for robot in robots:
        geo = robot.geometry
        assert geo.consts.case == CASES[family]
        lo, hi = robot.limits[:, 0], robot.limits[:, 1]
        Q = rng.uniform(lo, hi, (300, 6))
        Q[:20, 4] = 0.0  # some wrist-singular poses (they take the scalar path)
        Ts = robot.fk(Q)
        Tc = np.array([T if geo.base_inv is None else geo.base_inv @ T for T in Ts])
        Tc = np.array([T if geo.tool_inv is None else T @ geo.tool_inv for T in Tc])
        values, valid, redo = swg._block(geo.consts, Tc)
        assert redo.sum() < 60  # most poses are solved by the vectorised path (20 are wrist singular for the file)
        batch = robot.ik_batch(Ts, limits=False)
        for n, T in enumerate(Ts):
            single = robot.ik(T, limits=False)
            assert batch.valid[n].sum() == len(single)
            got = {tuple(sorted(s.branch.items())): s.q for s in single}
            for j, b in enumerate(batch.branches):
                if batch.valid[n, j]:
                    assert joint_distance(got[tuple(sorted(b.items()))], batch.q[n, j], robot.is_prismatic) < 1e-9

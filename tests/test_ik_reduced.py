"""Closed forms of the classes with fewer than six joints: R, P, planar 2R/3R, PPP, RPP, PRP, SCARA.

Each is proven by round trip (FK of every solution reproduces the controlled part of the target
to 1e-9, and the original q is among the solutions), by textbook counts and reference values,
and by hypothesis over random DH tables of the class in both conventions.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from oracle import assert_round_trip, residual
from support import joint_distance, random_q

import dhlab
from dhlab import transforms as tf

PI = math.pi
REDUCED = ["planar_2r", "planar_3r", "cartesian_ppp", "cylindrical_rpp", "scara", "scara_rrp"]


@pytest.mark.parametrize("name", REDUCED)
def test_round_trip_on_library_robots(name, rng):
    robot = dhlab.load_robot(name)
    for q in random_q(robot, rng, 300):
        assert_round_trip(robot, q)


@pytest.mark.parametrize(
    "name,count",
    [("planar_2r", 2), ("planar_3r", 2), ("cartesian_ppp", 1), ("cylindrical_rpp", 1), ("scara", 2), ("scara_rrp", 2)],
)
def test_textbook_solution_counts_without_limits(name, count, rng):
    robot = dhlab.load_robot(name)
    for q in random_q(robot, rng, 50):
        sols = robot.ik(robot.fk(q), limits=False)
        real = [s for s in sols if not (robot.is_prismatic & (s.q < robot.limits[:, 0] - 1e-9)).any()]
        assert len(real) == count or (name == "cylindrical_rpp" and len(sols) == 2)


def test_planar_2r_tv5_both_elbows():
    arm = dhlab.load_robot("planar_2r")
    sols = arm.ik(position=[1, 1, 0])
    got = sorted((round(s.q[0], 10), round(s.q[1], 10)) for s in sols)
    assert got == [(0.0, round(PI / 2, 10)), (round(PI / 2, 10), round(-PI / 2, 10))]
    up = next(s for s in sols if s.branch["elbow"] == "up")
    assert up.q[1] < 0, "elbow up: the elbow lies above the line to a target ahead"


def test_planar_3r_tv5_solutions():
    arm = dhlab.load_robot("planar_3r")
    T = arm.fk([PI / 6, PI / 4, -PI / 3])
    got = sorted(tuple(np.round(s.q, 9)) for s in arm.ik(T))
    assert got == sorted([(0.523598776, 0.785398163, -1.047197551), (1.308996939, -0.785398163, -0.261799388)])


def test_planar_2r_unreachable_and_boundaries():
    arm = dhlab.load_robot("planar_2r")
    far = arm.ik(position=[2.12, 0, 0])
    assert len(far) == 0 and "out of reach by 0.12 m" in far.reason
    stretched = arm.ik(position=[2.0, 0, 0])
    assert len(stretched) == 1 and stretched[0].singular and "stretched" in stretched[0].singular
    near = arm.ik(position=[2.0 - 1e-7, 0, 0])
    assert len(near) == 2 and max(residual(arm, s.q, tf.pose([2.0 - 1e-7, 0, 0]))[0] for s in near) < 1e-9
    folded = arm.ik(position=[0, 0, 0])
    assert len(folded) == 1 and "free" in folded[0].singular


def test_planar_2r_with_unequal_links_inner_boundary():
    arm = dhlab.Robot.from_dh([1.0, 0.4], [0, 0], [0, 0], [0, 0])
    sols = arm.ik(position=[0.5, 0, 0])
    assert len(sols) == 0 and "inner workspace boundary by 0.1 m" in sols.reason


def test_scara_cobra_tv6_and_yaw_only():
    cobra = dhlab.load_robot("scara")
    q = np.array([0.3, -0.5, 0.1, 0.2])
    sols = cobra.ik(cobra.fk(q))
    got = sorted(tuple(np.round(s.q, 9)) for s in sols)
    assert got == sorted([tuple(np.round(q, 9)), (-0.157449434, 0.5, 0.1, 0.742550566)])
    assert {s.branch["arm"] for s in sols} == {"lefty", "righty"}
    # a tilted orientation cannot be reached by a SCARA: clear message
    p = cobra.fk(q)[:3, 3]
    tilted = cobra.ik(position=p, rpy=[0.3, 0.0, 0.1])
    assert (
        len(tilted) == 0
        and "not reachable" in tilted.reason
        and "rotation about the base z axis (yaw)" in tilted.reason
    )
    # the reachable orientation is accepted
    ok = cobra.ik(position=p, orientation=cobra.fk(q)[:3, :3])
    assert len(ok) == 2


def test_scara_4x4_with_tilt_is_solved_for_yaw_and_reports_ignored_residual():
    cobra = dhlab.load_robot("scara")
    T = cobra.fk([0.2, 0.3, 0.05, -0.4])
    T[:3, :3] = T[:3, :3] @ tf.rotx(0.01)
    sols = cobra.ik(T)
    assert len(sols) == 2
    for s in sols:
        err, ignored = residual(cobra, s.q, T)
        assert err < 1e-9
        assert ignored["orientation"] == pytest.approx(0.01, rel=1e-6)


def test_cylindrical_spong_closed_form_and_coordinates():
    cyl = dhlab.load_robot("cylindrical_rpp")
    x, y, z = 0.3, -0.2, 0.9
    sols = cyl.ik(position=[x, y, z])
    assert len(sols) == 1
    q = sols[0].q
    assert q[0] == pytest.approx(math.atan2(-x, y))
    assert q[2] == pytest.approx(math.hypot(x, y)) and q[1] == pytest.approx(z - 0.4)
    # the same point in cylindrical and spherical coordinates
    rho, phi = math.hypot(x, y), math.atan2(y, x)
    assert np.allclose(cyl.ik(position=[rho, phi, z], coords="cylindrical").q, sols.q)
    r, th = math.sqrt(x * x + y * y + z * z), math.acos(z / math.sqrt(x * x + y * y + z * z))
    assert np.allclose(cyl.ik(position=[r, th, phi], coords="spherical").q, sols.q)
    both = cyl.ik(position=[x, y, z], limits=False)
    assert len(both) == 2 and min(s.q[2] for s in both) == pytest.approx(-math.hypot(x, y))


def test_cartesian_ppp_is_p_equals_q3_q2_q1_and_limits():
    ppp = dhlab.load_robot("cartesian_ppp")
    sols = ppp.ik(position=[0.1, 0.2, 0.3])
    assert np.allclose(sols.q, [[0.3, 0.2, 0.1]])
    out = ppp.ik(position=[0.1, 1.5, 0.3])
    assert len(out) == 0 and "limits of joint 2" in out.reason


def test_prp_and_single_joint_classes(rng):
    prp = dhlab.Robot.from_dh(
        [0.1, 0.2, 0.0], [0, -PI / 2, 0], [0, 0.05, 0], [0.3, 0, 0.2], types="PRP", limits=[[0, 1], [-PI, PI], [0.1, 1]]
    )
    assert prp.geometry.name == "PRP"
    for q in random_q(prp, rng, 200):
        assert_round_trip(prp, q)
    rj = dhlab.Robot.from_dh([0.5], [0.3], [0.1], [0.2])
    assert rj.geometry.name == "R"
    for q in random_q(rj, rng, 50):
        assert_round_trip(rj, q)
    r0 = dhlab.Robot.from_dh([0.0], [0.3], [0.1], [0.2])
    for q in random_q(r0, rng, 50):
        assert_round_trip(r0, q)
    pj = dhlab.Robot.from_dh([0.5], [0.3], [0.1], [0.2], types="P", limits=[[0, 1]])
    assert pj.geometry.name == "P"
    for q in random_q(pj, rng, 50):
        assert_round_trip(pj, q)


def test_batch_agrees_with_single_for_reduced_classes(rng):
    for name in REDUCED:
        robot = dhlab.load_robot(name)
        Q = random_q(robot, rng, 300)
        T = robot.fk(Q)
        T[::7, 0, 3] += 5.0  # some unreachable targets (or limit violations)
        batch = robot.ik_batch(T)
        for k in range(len(T)):
            single = robot.ik(T[k])
            got = batch.q[k][batch.valid[k]]
            assert len(got) == len(single), (name, k)
            for s in single:
                assert min(joint_distance(s.q, g, robot.is_prismatic) for g in got) < 1e-9


# ---------------------------------------------------------------- hypothesis: random tables
lengths = st.floats(0.05, 1.5).map(lambda v: v) | st.floats(-1.5, -0.05)
offsets = st.floats(-PI, PI)
flip = st.sampled_from([0.0, PI, -PI])
perp = st.sampled_from([PI / 2, -PI / 2])
small = st.floats(-0.5, 0.5)


def _maybe_modified(robot, modified):
    """The same kinematics written in Craig's modified convention, when asked."""
    if not modified:
        return robot
    # a modified table whose standard equivalent is `robot` with a base offset: shift a, alpha down one row
    a = np.concatenate([[0.0], robot.a[:-1]])
    alpha = np.concatenate([[0.0], robot.alpha[:-1]])
    tool = np.eye(4)
    tool[:3, :3] = tf.rotx(robot.alpha[-1])
    tool[0, 3] = robot.a[-1]
    return dhlab.Robot.from_dh(
        a,
        alpha,
        robot.d,
        robot.theta,
        types=robot.joint_types,
        convention="modified",
        limits=robot.limits,
        tool=tool,
        name="modified " + robot.name,
    )


def _check_class(robot, name, rng):
    assert robot.geometry.name == name, robot.geometry.reasons
    for q in random_q(robot, rng, 20):
        assert_round_trip(robot, q, limits=False)


SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(
    a=st.lists(lengths, min_size=3, max_size=3),
    al=st.lists(flip, min_size=3, max_size=3),
    d=st.lists(small, min_size=3, max_size=3),
    th=st.lists(offsets, min_size=3, max_size=3),
    modified=st.booleans(),
    k=st.sampled_from([2, 3]),
)
def test_hypothesis_random_planar_tables(a, al, d, th, modified, k):
    robot = dhlab.Robot.from_dh(a[:k], al[:k], d[:k], th[:k], name=f"random planar {k}R")
    robot = _maybe_modified(robot, modified)
    _check_class(robot, f"planar-{k}R", np.random.default_rng(1))


@SETTINGS
@given(
    a=st.lists(lengths, min_size=4, max_size=4),
    al=st.lists(flip, min_size=4, max_size=4),
    d=st.lists(small, min_size=4, max_size=4),
    th=st.lists(offsets, min_size=4, max_size=4),
    modified=st.booleans(),
    four=st.booleans(),
)
def test_hypothesis_random_scara_tables(a, al, d, th, modified, four):
    a[2] = 0.0
    k = 4 if four else 3
    types = "RRPR"[:k]
    limits = [[-PI, PI], [-PI, PI], [-1.0, 1.0], [-PI, PI]][:k]
    robot = dhlab.Robot.from_dh(a[:k], al[:k], d[:k], th[:k], types=types, limits=limits, name="random SCARA")
    robot = _maybe_modified(robot, modified)
    _check_class(robot, "scara-RRPR" if four else "scara-RRP", np.random.default_rng(2))


@SETTINGS
@given(
    a=st.lists(small, min_size=3, max_size=3),
    e1=flip,
    s2=perp,
    d=st.lists(small, min_size=3, max_size=3),
    th=st.lists(offsets, min_size=3, max_size=3),
    al3=offsets,
    prp=st.booleans(),
    modified=st.booleans(),
)
def test_hypothesis_random_rpp_and_prp_tables(a, e1, s2, d, th, al3, prp, modified):
    types = "PRP" if prp else "RPP"
    limits = [[-1, 1], [-PI, PI], [-1, 1]] if prp else [[-PI, PI], [-1, 1], [-1, 1]]
    robot = dhlab.Robot.from_dh(a, [e1, s2, al3], d, th, types=types, limits=limits, name="random " + types)
    robot = _maybe_modified(robot, modified)
    _check_class(robot, "PRP" if prp else "cylindrical-RPP", np.random.default_rng(3))


@SETTINGS
@given(
    a=st.lists(small, min_size=3, max_size=3),
    al=st.lists(offsets, min_size=3, max_size=3),
    d=st.lists(small, min_size=3, max_size=3),
    th=st.lists(offsets, min_size=3, max_size=3),
    modified=st.booleans(),
)
def test_hypothesis_random_cartesian_tables(a, al, d, th, modified):
    robot = dhlab.Robot.from_dh(a, al, d, th, types="PPP", limits=[[-1, 1]] * 3, name="random PPP")
    robot = _maybe_modified(robot, modified)
    from dhlab.ik.chain import chain_from_robot
    from dhlab.ik.prismatic import CartesianPPP

    _, M = CartesianPPP._affine(chain_from_robot(robot))
    if abs(np.linalg.det(M)) < 1e-3:
        assert robot.geometry.name in ("cartesian-PPP", "none")
        return
    _check_class(robot, "cartesian-PPP", np.random.default_rng(4))


def test_planar_and_scara_need_two_link_lengths():
    no_a2 = dhlab.Robot.from_dh([1.0, 0.0], [0, 0], [0, 0], [0, 0])
    assert no_a2.geometry.name == "none"
    assert any("a_2 = 0" in r for r in no_a2.geometry.reasons)
    cobra = dhlab.load_robot("scara")
    spec = cobra.to_spec()
    spec["joints"][1]["a"] = 0
    assert dhlab.Robot(spec).geometry.name == "none"
    assert any("link 2 has length" in r for r in cobra.geometry.reasons)

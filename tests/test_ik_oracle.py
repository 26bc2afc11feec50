"""The independent oracle (tests/oracle.py) against dhlab's own residual, class by class.

Every other IK test judges solutions with the oracle; these tests prove that the oracle itself
can fail (it sees a perturbed joint) and that ``IKSolution.error`` says the same as the oracle,
for the controlled part and for the ignored part of a target the class cannot reach.
"""

import math

import numpy as np
import pytest
from oracle import residual, rotation_angle, twist_angle
from support import ROBOT_NAMES, joint_distance, random_q

import dhlab
from dhlab import transforms as tf

PI = math.pi

# Robots built in code for the classes no robot file has (single R, single P, PRP).
BUILT = {
    "single_r_with_link": lambda: dhlab.Robot.from_dh([0.5], [0.3], [0.2], [0.1], name="R, a = 0.5"),
    "single_r_on_axis": lambda: dhlab.Robot.from_dh([0.0], [0.3], [0.2], [0.1], name="R, a = 0"),
    "single_p": lambda: dhlab.Robot.from_dh([0.1], [0.0], [0.0], [0.2], types="P", limits=[[0.0, 1.0]], name="P"),
    "prp": lambda: dhlab.Robot.from_dh(
        [0.0, 0.4, 0.0],
        [0.0, PI / 2, 0.0],
        [0.0, 0.1, 0.0],
        [0.0, 0.0, 0.0],
        types="PRP",
        limits=[[0.0, 1.0], [-PI, PI], [0.1, 0.8]],
        name="PRP",
    ),
}
ALL = ROBOT_NAMES + sorted(BUILT)


def make(name):
    return BUILT[name]() if name in BUILT else dhlab.load_robot(name)


def test_built_robots_have_the_classes_they_stand_for():
    assert make("single_r_with_link").geometry.name == "R"
    assert make("single_r_on_axis").geometry.name == "R"
    assert make("single_p").geometry.name == "P"
    assert make("prp").geometry.name == "PRP"


def test_rotation_angle_and_twist_of_known_rotations():
    assert rotation_angle(tf.rotx(0.3), np.eye(3)) == pytest.approx(0.3, abs=1e-15)
    assert rotation_angle(tf.rotz(PI - 1e-9), np.eye(3)) == pytest.approx(PI - 1e-9, abs=1e-12)
    assert rotation_angle(tf.rotz(1e-12), np.eye(3)) == pytest.approx(1e-12, rel=1e-6)
    # the twist about z of Rz(0.4) Rx(0.2) is 0.4 and it ignores the swing about x
    assert twist_angle(tf.rotz(0.4) @ tf.rotx(0.2), np.eye(3), [0, 0, 1]) == pytest.approx(0.4, abs=1e-12)
    assert twist_angle(tf.rotx(0.2), np.eye(3), [0, 0, 1]) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("name", ALL)
def test_the_oracle_sees_a_perturbed_joint(name, rng):
    """The oracle can fail: moving any one joint by 1e-4 moves the controlled part of the pose."""
    robot = make(name)
    for q in random_q(robot, rng, 20):
        T = robot.fk(q)
        assert residual(robot, q, T)[0] < 1e-12
        for j in range(robot.n):
            dq = np.zeros(robot.n)
            dq[j] = 1e-4
            assert residual(robot, q + dq, T)[0] > 1e-8, (name, q, j)


def ignored_perturbation(robot, q):
    """A target off FK(q) only in what the class of ``robot`` ignores (identity for 6-DOF)."""
    T = robot.fk(q)
    controls = robot.geometry.controls
    F = robot.frames(q)
    k = F[0][:3, 2] if robot.convention == "standard" else F[1][:3, 2]  # axis 1
    perp = np.cross(k, [0.3, 0.5, 0.7])
    perp /= np.linalg.norm(perp)
    shift, tilt = np.zeros(3), np.eye(3)
    if controls in ("xy", "xy-phi"):  # off the plane, and tilted out of it
        shift, tilt = 0.05 * k, tf.matrix_from_axis_angle(perp, 0.02)
    elif controls in ("position", "xyz-yaw"):  # tilted about an axis that is not axis 1
        tilt = tf.matrix_from_axis_angle(perp, 0.02)
    elif controls == "distance":  # sideways off the joint axis, and tilted
        shift, tilt = 0.05 * perp, tf.matrix_from_axis_angle(perp, 0.02)
    elif controls == "angle":  # along the joint axis
        shift = 0.05 * k
    # tilt about the point the class controls (the tool point it keeps), so that point stays put
    g = robot.geometry
    Ei = np.eye(4) if g.tool_inv is None else g.tool_inv
    P = T @ Ei
    P[:3, :3] = tilt @ P[:3, :3]
    P[:3, 3] = P[:3, 3] + shift
    return P @ np.linalg.inv(Ei)


@pytest.mark.parametrize("name", ALL)
def test_error_agrees_with_the_oracle_on_controlled_and_ignored_parts(name, rng):
    robot = make(name)
    for q in random_q(robot, rng, 30):
        T = ignored_perturbation(robot, q)
        sols = robot.ik(T, limits=False)
        assert len(sols) >= 1, (name, q, sols.reason)
        for s in sols:
            err, ignored = residual(robot, s.q, T)
            mine = s.error
            assert err < 1e-9 and max(mine["position"], mine["orientation"]) < 1e-9, (name, s.q, err, mine)
            assert mine.get("ignored_position", 0.0) == pytest.approx(ignored.get("position", 0.0), abs=1e-9)
            assert mine.get("ignored_orientation", 0.0) == pytest.approx(ignored.get("orientation", 0.0), abs=1e-9)


def test_single_prismatic_joint_error_is_its_extension_only():
    """Regression (code review B3): a P joint that reaches its extension reports no error."""
    arm = make("single_p")
    T = tf.pose([0.3, 0.2, 0.5])
    sols = arm.ik(T)
    assert len(sols) == 1 and sols[0].q[0] == pytest.approx(0.5 - arm.d[0] if arm.d[0] else 0.5)
    e = sols[0].error
    assert e["position"] < 1e-12 and e["orientation"] == 0.0
    assert e["ignored_position"] == pytest.approx(
        math.hypot(0.3 - 0.1 * math.cos(0.2), 0.2 - 0.1 * math.sin(0.2)), abs=1e-12
    )


def test_single_revolute_joint_error_is_its_angle_only():
    """Regression (code review B3): an R joint with a link reports only the azimuth it cannot miss."""
    arm = make("single_r_with_link")
    T = tf.pose([0.3, 0.4, 0.9], rpy=[0.2, 0.1, 0.0])
    sols = arm.ik(T)
    assert len(sols) == 1
    e = sols[0].error
    assert e["orientation"] < 1e-12 and e["position"] == 0.0
    err, ignored = residual(arm, sols[0].q, T)
    assert err < 1e-12 and e["ignored_position"] == pytest.approx(ignored["position"], abs=1e-12)


SINGULAR_Q = {
    "planar_2r": [0.3, 0.0],
    "planar_3r": [0.3, 0.0, 0.2],
    "scara": [0.2, 0.0, 0.05, 0.3],
    "scara_rrp": [0.2, 0.0, 0.05],
    "elbow_3r": [0.2, 0.4, 0.0],
    "puma560": [0.2, 0.3, -0.4, 0.5, 0.0, 0.1],
    "puma560_mdh": [0.2, 0.3, -0.4, 0.5, 0.0, 0.1],
    "irb140": [0.2, 0.3, -0.4, 0.5, 0.0, 0.1],
    "kr5": [0.2, 0.3, -0.4, 0.5, 0.0, 0.1],
    "ur5": [0.2, -1.0, 0.9, 0.5, 0.0, 0.1],
    "ur10": [0.2, -1.0, 0.9, 0.5, 0.0, 0.1],
    "stanford_arm": [0.2, 0.3, 0.4, 0.5, 0.0, 0.1],
}


@pytest.mark.parametrize("name", sorted(SINGULAR_Q))
def test_singular_pose_solutions_are_distinct_and_exact(name):
    """At a singular pose branches coincide: no two returned solutions are the same q (mod 2 pi)."""
    robot = make(name)
    q = np.array(SINGULAR_Q[name])
    T = robot.fk(q)
    sols = robot.ik(T, limits=False)
    assert len(sols) >= 1 and any(s.singular for s in sols), (name, [s.singular for s in sols])
    for i in range(len(sols)):
        for j in range(i):
            assert joint_distance(sols[i].q, sols[j].q, robot.is_prismatic) > 1e-9, (name, i, j)
        assert residual(robot, sols[i].q, T)[0] < 1e-9


@pytest.mark.parametrize("name", ALL)
def test_batch_path_agrees_with_ik_pose_by_pose(name, rng):
    """``ik_batch`` runs every class's batch solver and gives ``ik``'s solutions, count and values."""
    robot = make(name)
    Q = random_q(robot, rng, 40)
    if name in SINGULAR_Q:
        Q = np.vstack([Q, SINGULAR_Q[name]])
    T = robot.fk(Q)
    batch = robot.ik_batch(T, limits=False)
    for k in range(len(T)):
        one = robot.ik(T[k], limits=False)
        got = batch.q[k][batch.valid[k]]
        assert len(got) == len(one), (name, k, len(got), len(one))
        for s in one:
            assert min(joint_distance(s.q, g, robot.is_prismatic) for g in got) < 1e-9, (name, k)
        for g in got:
            assert residual(robot, g, T[k])[0] < 1e-9


@pytest.mark.parametrize("name", ALL)
def test_dhlab_residual_equals_the_oracle_at_a_wrong_joint_vector(name, rng):
    """``dhlab.ik.residual.residual`` (behind ``.error``) is not a constant: at a q that misses the
    target it reports the oracle's controlled and ignored errors, part by part."""
    from dhlab.ik.residual import residual as dhlab_residual

    robot = make(name)
    for q in random_q(robot, rng, 10):
        T = ignored_perturbation(robot, q)
        wrong = q + rng.uniform(-0.05, 0.05, robot.n)
        err, ignored = residual(robot, wrong, T)
        mine = dhlab_residual(robot.geometry, robot, wrong, T)
        assert err > 1e-6
        assert max(mine["position"], mine["orientation"]) == pytest.approx(err, rel=1e-9, abs=1e-12), (name, mine)
        assert mine.get("ignored_position", 0.0) == pytest.approx(ignored.get("position", 0.0), abs=1e-12)
        assert mine.get("ignored_orientation", 0.0) == pytest.approx(ignored.get("orientation", 0.0), abs=1e-12)

"""The geometric Jacobian against finite differences of FK, its symbolic twin, batches and frames."""

import numpy as np
import pytest
from support import ROBOT_NAMES, random_q

import dhlab

H = 1e-6  # central-difference step (truncation ~1e-12, rounding ~1e-10)


def _rotation_log(R):
    """Rotation vector of a small rotation (plain numpy): angle * axis."""
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2.0
    s = np.linalg.norm(w)
    c = (np.trace(R) - 1.0) / 2.0
    angle = np.arctan2(s, c)
    return w if s < 1e-15 else w * (angle / s)


def _finite_difference_jacobian(robot, q):
    J = np.empty((6, robot.n))
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = H
        Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * H)
        J[3:, i] = _rotation_log(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * H)
    return J


WORST = {}


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_jacobian_matches_central_differences_of_fk(name):
    robot = dhlab.load_robot(name)
    rng = np.random.default_rng(12)
    worst = 0.0
    for q in random_q(robot, rng, 20):
        err = np.abs(robot.jacobian(q) - _finite_difference_jacobian(robot, q)).max()
        worst = max(worst, err)
    WORST[name] = worst
    assert worst < 1e-6, f"{name}: J differs from finite differences by {worst:.3g}"


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_symbolic_jacobian_equals_numeric(name):
    import sympy

    robot = dhlab.load_robot(name)
    Js = robot.jacobian_symbolic()
    assert Js.shape == (6, robot.n)
    f = sympy.lambdify(dhlab.symbolic.joint_symbols(robot.n), Js, "numpy")
    rng = np.random.default_rng(3)
    for q in random_q(robot, rng, 5):
        np.testing.assert_allclose(np.array(f(*q), dtype=float), robot.jacobian(q), atol=1e-12)


def test_batch_equals_loop_on_every_robot():
    rng = np.random.default_rng(5)
    for name in ROBOT_NAMES:
        robot = dhlab.load_robot(name)
        Q = random_q(robot, rng, 7)
        J = robot.jacobian(Q)
        assert J.shape == (7, 6, robot.n)
        for k in range(7):
            np.testing.assert_allclose(J[k], robot.jacobian(Q[k]), atol=1e-14, err_msg=name)


def test_end_effector_frame_is_the_base_frame_rotated():
    rng = np.random.default_rng(6)
    for name in ROBOT_NAMES:
        robot = dhlab.load_robot(name)
        for q in random_q(robot, rng, 3):
            R = robot.fk(q)[:3, :3]
            J, Je = robot.jacobian(q), robot.jacobian(q, frame="ee")
            np.testing.assert_allclose(Je[:3], R.T @ J[:3], atol=1e-13, err_msg=name)
            np.testing.assert_allclose(Je[3:], R.T @ J[3:], atol=1e-13, err_msg=name)


def test_base_and_tool_are_included():
    arm = dhlab.load_robot("planar_2r")
    base = dhlab.transforms.pose([0.3, -0.2, 0.5], rpy=[0.4, -0.3, 1.1])
    tool = dhlab.transforms.pose([0.1, 0.2, 0.05], rpy=[0.2, 0.1, -0.5])
    moved = dhlab.Robot.from_dh(arm.a, arm.alpha, arm.d, arm.theta, base=base, tool=tool)
    q = np.array([0.7, -1.2])
    np.testing.assert_allclose(moved.jacobian(q), _finite_difference_jacobian(moved, q), atol=1e-6)
    # the angular part is joint axes in the world frame: the base's z axis
    np.testing.assert_allclose(moved.jacobian(q)[3:, 0], base[:3, 2], atol=1e-15)


def test_planar_2r_jacobian_is_the_textbook_one():
    """Spong et al. 2020 ch. 4 / Siciliano et al. 2009 sec. 3.1: the two-link planar arm."""
    arm = dhlab.Robot.from_dh([0.7, 0.4], [0, 0], [0, 0], [0, 0])
    q1, q2 = 0.3, 0.9
    a1, a2 = 0.7, 0.4
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    expected = np.array(
        [[-a1 * s1 - a2 * s12, -a2 * s12], [a1 * c1 + a2 * c12, a2 * c12], [0, 0], [0, 0], [0, 0], [1, 1]]
    )
    np.testing.assert_allclose(arm.jacobian([q1, q2]), expected, atol=1e-15)
    assert arm.manipulability([q1, q2]) == pytest.approx(a1 * a2 * abs(np.sin(q2)), rel=1e-12)


def test_manipulability_is_zero_exactly_at_singular_poses_and_batches():
    puma = dhlab.load_robot("puma560")
    q = np.array([0.2, 0.3, -0.4, 0.5, 0.0, 0.1])
    assert puma.manipulability(q) < 1e-15
    q[4] = 0.4
    w = puma.manipulability(np.stack([q, q]))
    assert w.shape == (2,) and w[0] > 1e-3 and w[0] == w[1]
    svd = dhlab.jacobian.singular_value_decomposition(puma, q)
    J = puma.jacobian(q)
    np.testing.assert_allclose(J, svd.directions * svd.values @ svd.joint_directions.T, atol=1e-14)
    assert w[0] == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-9)


def test_bad_frame_is_named():
    with pytest.raises(ValueError, match="frame must be 'base' or 'ee'"):
        dhlab.load_robot("planar_2r").jacobian([0, 0], frame="tool")


def test_worst_error_report():
    """Runs last in this file: prints the worst J-vs-finite-difference error (see the report)."""
    if WORST:
        name = max(WORST, key=WORST.get)
        print(f"\nworst |J - J_fd| = {WORST[name]:.3g} ({name})")
        assert WORST[name] < 1e-6

"""The "your turn" tasks of notebooks 07-13 (dhlab.yourturn_tasks): right answers, computed here
in plain numpy (not by dhlab's solvers), are called correct; the usual wrong ones (degrees for
radians) are named without printing the expected value."""

import math

import numpy as np

from dhlab.yourturn import check_task

QUINTIC = {"q0": 0.2, "v0": 0.5, "q1": 1.4, "v1": -0.3, "T": 1.5}


def _quintic_by_hand(q0, v0, q1, v1, T):
    """The six boundary conditions (q, q', q'' at 0 and T) solved with numpy."""
    M = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 2, 0, 0, 0],
            [1, T, T**2, T**3, T**4, T**5],
            [0, 1, 2 * T, 3 * T**2, 4 * T**3, 5 * T**4],
            [0, 0, 2, 6 * T, 12 * T**2, 20 * T**3],
        ],
        dtype=float,
    )
    return np.linalg.solve(M, [q0, v0, 0.0, q1, v1, 0.0])


def test_11_the_quintic_by_hand_is_correct_and_in_degrees_is_named(capsys):
    coeffs = _quintic_by_hand(**QUINTIC)
    assert check_task("11: a quintic's coefficients", given=QUINTIC, coeffs=coeffs)
    capsys.readouterr()
    assert not check_task("11: a quintic's coefficients", given=QUINTIC, coeffs=np.degrees(coeffs))
    out = capsys.readouterr().out
    assert "the coefficients in degrees" in out and "off by" not in out


def _planar_2r_jacobian(q, a1=1.0, a2=1.0):
    s1, c1 = math.sin(q[0]), math.cos(q[0])
    s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    return np.array([[-a1 * s1 - a2 * s12, -a2 * s12], [a1 * c1 + a2 * c12, a2 * c12]])


def test_13_joint_rates_by_hand_are_correct_and_in_degrees_per_second_are_named(capsys):
    import dhlab

    arm = dhlab.load_robot("planar_2r")
    q, v = [0.3, 1.2], [0.1, 0.0]
    J = _planar_2r_jacobian(q, arm.a[0], arm.a[1])
    qdot = np.linalg.solve(J, v)
    given = {"q": q, "v": v}
    assert check_task("13: joint rates of the planar 2R", given=given, qdot=qdot)
    capsys.readouterr()
    assert not check_task("13: joint rates of the planar 2R", given=given, qdot=np.degrees(qdot))
    out = capsys.readouterr().out
    assert "degrees per second" in out and "off by" not in out

"""Exercise 10 (the planar 2R's Jacobian): the reference agrees with dhlab.jacobian, and the
Jacobian is switched off while a student's code runs."""

import math

import numpy as np
import pytest

import dhlab
from dhlab.grading import EXERCISES
from dhlab.grading.exercises import ex10_jacobian_2r as ex10


def test_reference_jacobian_and_manipulability_agree_with_dhlab():
    arm = dhlab.Robot.from_dh([ex10.A1, ex10.A2], [0, 0], [0, 0], [0, 0])
    cases = EXERCISES["ex10"].cases()
    for case in cases["jacobian_2r"]:
        np.testing.assert_allclose(case.expected, arm.jacobian(case.args)[:2], atol=1e-12)
    for case in cases["manipulability_2r"]:
        assert case.expected == pytest.approx(arm.manipulability(case.args), abs=1e-12)
    # singular exactly where IK flags the pose (stretched or folded) and sigma_min vanishes
    for case in cases["is_singular"]:
        flagged = arm.ik(arm.fk(list(case.args)), limits=False).singular
        assert case.expected == flagged, case
    assert sum(c.expected for c in cases["is_singular"]) == 3


def test_reference_joint_rates_produce_the_velocity():
    for case in EXERCISES["ex10"].cases()["joint_rates"]:
        q1, q2, vx, vy = case.args
        if case.expected is None:
            assert abs(math.sin(q2)) < 1e-9
            continue
        np.testing.assert_allclose(np.array(ex10.jacobian_2r(q1, q2)) @ case.expected, [vx, vy], atol=1e-9)


def test_the_jacobian_and_the_solvers_are_not_in_the_ex10_sandbox():
    """The sandbox's view of dhlab for ex10 has the robot model but no dhlab.jacobian and no dhlab.ik."""
    from dhlab.grading._view import build_view

    ex = EXERCISES["ex10"]
    view = build_view(ex.dhlab_modules, ex.hidden_functions) / "dhlab"
    assert (view / "robot.py").is_file() and (view / "dh.py").is_file()
    assert not (view / "jacobian.py").exists() and not (view / "ik").exists()
    assert not (view / "numeric.py").exists() and not (view / "grading" / "exercises").exists()

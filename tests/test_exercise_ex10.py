"""Exercise 10 (the planar 2R's Jacobian): the reference agrees with dhlab.jacobian, and the
Jacobian is switched off while a student's code runs."""

import importlib
import math

import numpy as np
import pytest

import dhlab
from dhlab.grading import EXERCISES
from dhlab.grading._disable import SolverDisabled, disabled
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


def test_the_jacobian_is_disabled_while_grading():
    arm = dhlab.load_robot("planar_2r")
    with disabled(["ik", "jacobian"]):
        with pytest.raises(SolverDisabled):
            arm.jacobian([0.1, 0.2])
        with pytest.raises(SolverDisabled):
            arm.manipulability([0.1, 0.2])
        with pytest.raises(SolverDisabled):
            importlib.import_module("dhlab.jacobian").jacobian(arm, [0.1, 0.2])
    assert arm.jacobian([0.0, 0.0]).shape == (6, 2)  # restored afterwards

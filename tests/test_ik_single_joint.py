"""The one-joint R class: theta1 from the azimuth of the target (a_1 != 0) or from its
rotation (a_1 = 0), what classify says about it, and its ``.error`` against the oracle for a
target on the y axis (x = 0, where the azimuth still exists)."""

import math

import pytest
from oracle import residual

import dhlab
from dhlab import transforms as tf


def one_r(a1):
    return dhlab.Robot.from_dh([a1], [0.0], [0.1], [0.0], types="R", limits=[[-math.pi, math.pi]])


@pytest.mark.parametrize(
    ("a1", "how"),
    [
        (0.4, "a_1 = 0.4 m, so theta1 = atan2(y, x) of the target position"),
        (0.0, "a_1 = 0, so theta1 is read from the target's rotation about z_0"),
    ],
)
def test_classify_says_where_theta1_of_one_revolute_joint_comes_from(a1, how):
    assert dhlab.classify(one_r(a1)).reasons == ["n = 1 revolute joint: one angle about z_0", how]


@pytest.mark.parametrize("y", [1.0, 0.3, -0.7])
def test_a_target_on_the_y_axis_is_reached_at_plus_or_minus_90_degrees(y):
    arm = one_r(0.4)
    T = tf.pose([0.0, y, 0.1], rpy=[0.3, -0.2, 1.0])
    (s,) = arm.ik(T, limits=False)
    assert s.q[0] == pytest.approx(math.copysign(math.pi / 2, y), abs=1e-12) and s.singular is None
    controlled, ignored = residual(arm, s.q, T)
    assert controlled < 1e-12
    assert s.error["orientation"] == pytest.approx(controlled, abs=1e-12)
    assert s.error["ignored_position"] == pytest.approx(ignored["position"], abs=1e-12)
    assert s.error["ignored_orientation"] == pytest.approx(ignored["orientation"], abs=1e-12)


def test_a_target_on_axis_1_leaves_theta1_free():
    arm = one_r(0.4)
    (s,) = arm.ik(tf.pose([0.0, 0.0, 0.3]), limits=False)
    assert s.q[0] == 0.0 and s.singular == "the target is on axis 1: theta1 is free (0 chosen)"

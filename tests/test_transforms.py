"""Rotations, transforms and target coordinates: seeded round trips and named edge cases."""

import math

import numpy as np
import pytest

from dhlab import transforms as tf


def random_rotations(rng, n=200):
    return [tf.random_rotation(rng) for _ in range(n)]


def test_rpy_round_trip_random(rng):
    for R in random_rotations(rng):
        assert np.allclose(tf.matrix_from_rpy(tf.rpy_from_matrix(R)), R, atol=1e-12)


def test_rpy_matches_product_of_elementary_rotations(rng):
    r, p, y = rng.uniform(-3, 3, 3)
    assert np.allclose(tf.matrix_from_rpy([r, p, y]), tf.rotz(y) @ tf.roty(p) @ tf.rotx(r), atol=1e-15)


@pytest.mark.parametrize("pitch", [math.pi / 2, -math.pi / 2])
def test_rpy_at_gimbal_lock(pitch):
    R = tf.matrix_from_rpy([0.7, pitch, -0.4])
    rpy = tf.rpy_from_matrix(R)
    assert rpy[1] == pytest.approx(pitch)
    assert rpy[2] == 0.0
    assert np.allclose(tf.matrix_from_rpy(rpy), R, atol=1e-12)


def test_rpy_near_gimbal_lock():
    R = tf.matrix_from_rpy([0.3, math.pi / 2 - 1e-9, 0.2])
    assert np.allclose(tf.matrix_from_rpy(tf.rpy_from_matrix(R)), R, atol=1e-9)


def test_rpy_batch_agrees_with_single(rng):
    Rs = np.array(random_rotations(rng, 50) + [tf.matrix_from_rpy([0.5, math.pi / 2, 0.1])])
    batch = tf.rpy_from_matrices(Rs)
    for R, rpy in zip(Rs, batch):
        assert np.allclose(rpy, tf.rpy_from_matrix(R), atol=1e-12)


def test_zyz_round_trip_random(rng):
    for R in random_rotations(rng):
        zyz = tf.zyz_from_matrix(R)
        assert 0 <= zyz[1] <= math.pi
        assert np.allclose(tf.matrix_from_zyz(zyz), R, atol=1e-12)


@pytest.mark.parametrize("theta", [0.0, math.pi])
def test_zyz_singular_theta(theta):
    R = tf.matrix_from_zyz([0.9, theta, -0.3])
    zyz = tf.zyz_from_matrix(R)
    assert zyz[1] == pytest.approx(theta)
    assert np.allclose(tf.matrix_from_zyz(zyz), R, atol=1e-12)


def test_quaternion_round_trip_random(rng):
    for R in random_rotations(rng):
        q = tf.quaternion_from_matrix(R)
        assert q[0] >= 0 and np.linalg.norm(q) == pytest.approx(1.0)
        assert np.allclose(tf.matrix_from_quaternion(q), R, atol=1e-12)


@pytest.mark.parametrize("axis", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -2, 3]])
def test_quaternion_from_matrix_180(axis):
    R = tf.matrix_from_axis_angle(axis, math.pi)
    q = tf.quaternion_from_matrix(R)
    assert abs(q[0]) < 1e-12
    assert np.allclose(tf.matrix_from_quaternion(q), R, atol=1e-12)


def test_axis_angle_round_trip_and_180(rng):
    for _ in range(100):
        axis = rng.normal(size=3)
        angle = rng.uniform(0, math.pi)
        a2, t2 = tf.axis_angle_from_matrix(tf.matrix_from_axis_angle(axis, angle))
        assert np.allclose(tf.matrix_from_axis_angle(a2, t2), tf.matrix_from_axis_angle(axis, angle), atol=1e-12)
    a, t = tf.axis_angle_from_matrix(tf.matrix_from_axis_angle([0, 0, 1], math.pi))
    assert t == pytest.approx(math.pi) and np.allclose(np.abs(a), [0, 0, 1])
    a, t = tf.axis_angle_from_matrix(np.eye(3))
    assert t == 0.0


def test_rotation_error_is_accurate_for_tiny_angles():
    assert tf.rotation_error(np.eye(3), tf.rotz(1e-10)) == pytest.approx(1e-10, rel=1e-6)
    assert tf.rotation_error(np.eye(3), tf.rotx(2.0)) == pytest.approx(2.0)


def test_pose_builders_agree():
    rpy = [0.1, -0.2, 0.3]
    R = tf.matrix_from_rpy(rpy)
    T1 = tf.pose([1, 2, 3], rpy=rpy)
    T2 = tf.pose([1, 2, 3], quat=tf.quaternion_from_matrix(R))
    T3 = tf.pose([1, 2, 3], zyz=tf.zyz_from_matrix(R))
    T4 = tf.pose([1, 2, 3], R=R)
    for T in (T2, T3, T4):
        assert np.allclose(T, T1, atol=1e-12)
    assert np.allclose(tf.inv_transform(T1) @ T1, np.eye(4), atol=1e-15)


def test_pose_rejects_two_orientations_and_nan():
    with pytest.raises(ValueError, match="at most one orientation"):
        tf.pose([0, 0, 0], rpy=[0, 0, 0], zyz=[0, 0, 0])
    with pytest.raises(ValueError, match="NaN"):
        tf.pose([0, np.nan, 0])


def test_check_transform_rejects_non_rigid():
    T = np.eye(4)
    T[0, 0] = 2.0
    with pytest.raises(ValueError, match="not orthonormal"):
        tf.check_transform(T)
    T = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="reflection"):
        tf.check_transform(T)
    T = np.eye(4)
    T[3, 0] = 1
    with pytest.raises(ValueError, match="last row"):
        tf.check_transform(T)


def test_cylindrical_and_spherical_round_trip(rng):
    p = rng.uniform(-2, 2, (100, 3))
    assert np.allclose(tf.cartesian_from_cylindrical(tf.cylindrical_from_cartesian(p)), p, atol=1e-14)
    assert np.allclose(tf.cartesian_from_spherical(tf.spherical_from_cartesian(p)), p, atol=1e-14)


def test_spherical_convention_is_iso():
    # theta is the polar angle from +z, phi the azimuth
    assert np.allclose(tf.cartesian_from_spherical([2, 0, 1.0]), [0, 0, 2])
    assert np.allclose(tf.cartesian_from_spherical([1, math.pi / 2, math.pi / 2]), [0, 1, 0], atol=1e-15)
    assert np.allclose(tf.cartesian_from_cylindrical([2, math.pi, 0.5]), [-2, 0, 0.5], atol=1e-15)


def test_wrap_angle():
    assert tf.wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert tf.wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert np.allclose(tf.wrap_angle([0.5, 2 * math.pi + 0.5]), [0.5, 0.5])

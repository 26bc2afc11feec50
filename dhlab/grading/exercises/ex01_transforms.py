"""Exercise 1: homogeneous transforms (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 2; Siciliano et al. 2009, sec. 2.7).

Reference answers from :mod:`dhlab.transforms`; the student's code runs with its builders disabled.
"""

from __future__ import annotations

import numpy as np

from ... import transforms as tf
from .._exercise import Case, Exercise, Task, as_array, compare_array, fmt

NAME = "ex01_transforms"


def _rot_z_cases(rng):
    angles = [0.0, np.pi / 2, np.pi, -np.pi / 2] + list(rng.uniform(-np.pi, np.pi, 16))
    return [
        Case((float(t),), tf.rotz(t), label="quarter turn" if i < 4 else "", show=f"theta = {t:.4f} rad")
        for i, t in enumerate(angles)
    ]


def _random_transform(rng):
    return tf.pose(xyz=rng.uniform(-1, 1, 3), R=tf.random_rotation(rng))


def _homogeneous_cases(rng):
    out = []
    for _ in range(20):
        R, p = tf.random_rotation(rng), rng.uniform(-1, 1, 3)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, p
        out.append(Case((R, p), T, show=f"R = {fmt(R)}, p = {fmt(p)}"))
    return out


def _inverse_cases(rng):
    out = [Case((np.eye(4),), np.eye(4), label="identity", show="T = I")]
    for _ in range(20):
        T = _random_transform(rng)
        out.append(Case((T,), tf.inv_transform(T), show=f"T = {fmt(T)}"))
    return out


def _compare_inverse(got, case):
    Ti = as_array(got, (4, 4))
    if np.max(np.abs(Ti[3] - [0, 0, 0, 1])) > 1e-12:
        return f"the last row must be [0, 0, 0, 1], got {fmt(Ti[3])}"
    err = np.max(np.abs(Ti - case.expected))
    if err <= 1e-9:
        return None
    T = case.args[0]
    if np.max(np.abs(Ti[:3, :3] - T[:3, :3].T)) < 1e-9:
        return f"the rotation part R^T is right, the translation is off by {err:.3g}: it is -R^T p, not -p"
    return f"largest difference {err:.3g}"


def _points_cases(rng):
    out = []
    for k in (1, 1, 2, 5, 10) * 4:
        T, P = _random_transform(rng), rng.uniform(-1, 1, (k, 3))
        out.append(Case((T, P), P @ T[:3, :3].T + T[:3, 3], show=f"T = {fmt(T)}, P = {fmt(P)}"))
    return out


def _compare_points(got, case):
    P = case.args[1]
    return compare_array(P.shape, 1e-9)(got, case)


EXERCISE = Exercise(
    id="ex01",
    title="Homogeneous transforms",
    notebook=NAME,
    dhlab_modules=(),
    tasks=[
        Task(
            "rot_z",
            2,
            "the elementary rotation R_z(theta)",
            _rot_z_cases,
            compare_array((3, 3)),
            hint="R_z = [[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]]; the angle is in radians",
        ),
        Task(
            "homogeneous",
            2,
            "the 4x4 transform from R and p",
            _homogeneous_cases,
            compare_array((4, 4)),
            hint="T = [[R, p], [0 0 0 1]]: R in the top-left 3x3 block, p in the last column",
        ),
        Task(
            "inverse",
            3,
            "the inverse transform in closed form",
            _inverse_cases,
            _compare_inverse,
            hint="T^-1 = [[R^T, -R^T p], [0 0 0 1]]",
        ),
        Task(
            "transform_points",
            3,
            "points of frame 1 expressed in frame 0",
            _points_cases,
            _compare_points,
            hint="each row p1 maps to R p1 + o; for a stack of rows, P @ R.T + o",
        ),
    ],
)

"""Exercise 5: SCARA inverse kinematics (Adept Cobra 600, ``dhlab/robots/scara.yaml``; Spong, Hutchinson &
Vidyasagar 2020, 2nd ed., ch. 3, for the SCARA frames; Siciliano et al. 2009, sec. 2.12.1, for the planar part).

For this table (alpha2 = pi, so z2 points down): :math:`x, y` from a planar 2R,
:math:`d_3 = d_1 - z`, and the tool's yaw :math:`\\psi = q_1 + q_2 - q_4`. The reference is
the grader's closed form below (joint limits ignored), checked against dhlab FK in the tests.
"""

from __future__ import annotations

import math

import numpy as np

from ... import transforms as tf
from ...robot import load_robot
from .._exercise import (
    ROBOT_MODULES,
    Case,
    Exercise,
    Task,
    compare_scalar,
    compare_solution_set,
    fmt,
    unique_solutions,
    wrap,
)

NAME = "ex05_scara"
REVOLUTE = [True, True, False, True]


def _dims():
    r = load_robot("scara")
    return r.a[0], r.a[1], r.d[0]


def scara_ik(T):
    """All solutions ``[[q1, q2, d3, q4], ...]`` ignoring joint limits; [] when out of reach.

    Examples
    --------
    >>> robot = load_robot("scara")
    >>> q = [0.3, 0.8, 0.1, -0.4]
    >>> sols = scara_ik(robot.fk(q))
    >>> len(sols), any(np.allclose(s, q) for s in sols)
    (2, True)
    """
    a1, a2, d1 = _dims()
    T = np.asarray(T, dtype=float)
    if abs(T[2, 2] + 1) > 1e-6:  # the tool z axis is always -z0
        return []
    x, y, z = T[:3, 3]
    c2 = (x * x + y * y - a1 * a1 - a2 * a2) / (2 * a1 * a2)
    if abs(c2) > 1 + 1e-9:
        return []
    c2 = min(1.0, max(-1.0, c2))
    psi = math.atan2(T[1, 0], T[0, 0])
    out = []
    for s2 in (math.sqrt(1 - c2 * c2), -math.sqrt(1 - c2 * c2)):
        q1 = math.atan2(y, x) - math.atan2(a2 * s2, a1 + a2 * c2)
        q2 = math.atan2(s2, c2)
        out.append([q1, q2, d1 - z, float(wrap(q1 + q2 - psi))])
    return unique_solutions(out, REVOLUTE)


def _poses(rng):
    robot = load_robot("scara")
    a1, a2, d1 = _dims()
    out = []
    for _ in range(25):
        q = np.r_[rng.uniform(-math.pi, math.pi, 2), rng.uniform(0, 0.21), rng.uniform(-math.pi, math.pi)]
        out.append((robot.fk(q), ""))
    for _ in range(2):
        q = np.r_[rng.uniform(-math.pi, math.pi), 0.0, rng.uniform(0, 0.21), rng.uniform(-math.pi, math.pi)]
        out.append((robot.fk(q), "arm straight (singular): one solution"))
    for r in (0.7, 1.0, 0.02):
        T = tf.pose(xyz=[r, 0.1 if r > 0.1 else 0.0, 0.3], R=np.diag([1.0, -1.0, -1.0]))
        out.append((T, "unreachable: " + ("too far" if r > 0.1 else "too close to axis 1")))
    for _ in range(3):
        q = np.r_[rng.uniform(-1, 1, 2), 0.1, 0.0]
        T = robot.fk(q)
        T[:3, :3] = tf.random_rotation(rng)
        out.append((T, "unreachable: the tool z axis is not vertical (4 joints cannot tilt the tool)"))
    return out


def _ik_cases(rng):
    hints = {
        "": "x, y as a planar 2R (a1 = 0.325, a2 = 0.275); d3 = d1 - z; q4 = q1 + q2 - atan2(r21, r11)",
        "un": "return [] when |c2| > 1 or when the target's z axis is not -z0 (check r33 = -1)",
        "ar": "clip c2 to [-1, 1]: at the boundary both signs of s2 give the same solution",
    }
    return [Case((T,), scara_ik(T), label=lab, show=f"T = {fmt(T)}", hint=hints[lab[:2]]) for T, lab in _poses(rng)]


def _q4_cases(rng):
    cases = []
    for T, _lab in _poses(rng)[:25]:
        q1, q2 = rng.uniform(-math.pi, math.pi, 2)
        R = T[:3, :3]
        expected = float(wrap(q1 + q2 - math.atan2(R[1, 0], R[0, 0])))
        cases.append(Case((float(q1), float(q2), R), expected, show=f"q1 = {q1:.4f}, q2 = {q2:.4f}, R = {fmt(R)}"))
    return cases


def _compare_angle(got, case):
    problem = compare_scalar(1e-9)(got, case)
    if problem and abs(float(wrap(float(got) - case.expected))) <= 1e-9:
        return None  # equal modulo 2 pi
    return problem


EXERCISE = Exercise(
    id="ex05",
    title="SCARA inverse kinematics",
    notebook=NAME,
    dhlab_modules=ROBOT_MODULES,
    tasks=[
        Task(
            "scara_ik",
            7,
            "every solution (q1, q2, d3, q4), [] when out of reach",
            _ik_cases,
            compare_solution_set(REVOLUTE),
        ),
        Task(
            "scara_q4",
            3,
            "the roll joint q4 from the tool's yaw",
            _q4_cases,
            _compare_angle,
            hint="with alpha2 = pi, joint 4 turns about -z0: yaw = q1 + q2 - q4, yaw = atan2(r21, r11)",
        ),
    ],
)

"""Exercise 12: the offset elbow arm of the Puma 560, the position of its wrist centre.

The arm (joints 1-3) of ``dhlab/robots/puma560.yaml`` has a lateral offset
:math:`D = d_3 = 0.15005` m (the wrist centre lies :math:`D` beside the arm plane) and a
forearm offset: from axis 3 the wrist centre is :math:`a_3 = 0.0203` m along :math:`x_3` and
:math:`d_4 = 0.4318` m along :math:`z_3`, the axis of joint 4 (in frame 3 it is at
:math:`(0, 0, d_4)`; the twist :math:`\\alpha_3 = -90^\\circ` turns :math:`z_3` into the arm plane), i.e. at distance
:math:`R_3 = \\sqrt{a_3^2 + d_4^2}` and angle :math:`\\gamma = \\operatorname{atan2}(d_4, a_3)`
(Craig 2018, *Introduction to Robotics*, 4th ed., sec. 4.7, the Puma 560; Spong, Hutchinson &
Vidyasagar 2020, *Robot Modeling and Control*, 2nd ed., ch. 5, the articulated configuration
with an offset; Siciliano et al. 2009, sec. 2.12; Lynch & Park 2017, *Modern Robotics*, sec. 6.1.1).

.. math::
    m = \\pm\\sqrt{p_x^2 + p_y^2 - D^2}, \\quad
    \\theta_1 = \\operatorname{atan2}(p_y, p_x) - \\operatorname{atan2}(-D, m), \\quad
    K = \\frac{m^2 + (p_z - d_1)^2 - a_2^2 - R_3^2}{2 a_2} = R_3 \\cos(\\theta_3 + \\gamma),

:math:`\\theta_3 = \\operatorname{atan2}(\\pm\\sqrt{R_3^2 - K^2}, K) - \\gamma` and
:math:`\\theta_2` from the planar 2R in the arm plane. The reference is the grader's own
closed form below (not dhlab's solver); branch names as in :mod:`dhlab.ik.elbow`.
"""

from __future__ import annotations

import math

import numpy as np

from ...robot import load_robot
from .._exercise import ROBOT_MODULES, Case, Exercise, Task, compare_solution_set, fmt, unique_solutions, wrap

NAME = "ex12_offset_elbow"
ROBOT = "puma560"
#: |m| below this (m^2 below its square) is the shoulder singularity m = 0: sqrt of the rounding
#: of px^2 + py^2 - D^2 at exactly D from axis 1 is ~2e-9, far below it, far above rounding.
SHOULDER_SINGULAR = 1e-7
STRETCHED = 1e-7  # |w x e| / (|w| |e|) below this: the elbow on the shoulder-wrist line (one elbow solution)


def _dims():
    r = load_robot(ROBOT)
    return r.d[0], r.a[1], r.a[2], r.d[2], r.d[3]  # d1, a2, a3, D = d3, d4


def wrist_centre(q123):
    """The Puma's wrist centre (origin of frame 4) for the arm joints ``q123`` (any q4..q6).

    The running example of this exercise: the Puma at q123 = (0.1, 0.2, -0.3).

    >>> np.round(wrist_centre([0.1, 0.2, -0.3]), 6).tolist()
    [0.499049, -0.100731, 1.185232]
    """
    return load_robot(ROBOT).frames(np.r_[np.asarray(q123, dtype=float), 0.0, 0.0, 0.0])[4][:3, 3]


def shoulder_angles(p):
    """``[[theta1, m], ...]``: the shoulder angle and the signed distance m in the arm plane.

    Two for a point farther than D from axis 1 (right: m > 0 first), one when m = 0, [] when
    closer than D (no solution: the offset keeps the wrist centre D away from the axis).

    >>> p = wrist_centre([0.1, 0.2, -0.3])
    >>> [[round(t1, 9), round(m, 6)] for t1, m in shoulder_angles(p)]
    [[0.1, 0.486499], [2.64325108, -0.486499]]
    >>> shoulder_angles([0.1, 0.0, 0.5])
    []
    """
    d1, a2, a3, D, d4 = _dims()
    x, y = float(p[0]), float(p[1])
    m2 = x * x + y * y - D * D
    if m2 < -1e-12:
        return []
    m = math.sqrt(max(m2, 0.0))
    ms = (m, -m) if m > SHOULDER_SINGULAR else (0.0,)  # one entry at m = 0: the two shoulders coincide
    return [[float(wrap(math.atan2(y, x) - math.atan2(-D, mm))), mm] for mm in ms]


def ik_offset_arm(p):
    """All ``[q1, q2, q3]`` putting the Puma's wrist centre at p (4, 2 on a boundary, [] out of reach).

    Four solutions, each putting the wrist centre on the target, the original among them:

    >>> p = wrist_centre([0.1, 0.2, -0.3])
    >>> sols = ik_offset_arm(p)
    >>> len(sols), all(np.allclose(wrist_centre(q), p, atol=1e-9) for q in sols), any(np.allclose(q, [0.1, 0.2, -0.3]) for q in sols)
    (4, True, True)
    """
    d1, a2, a3, D, d4 = _dims()
    R3, gamma = math.hypot(a3, d4), math.atan2(d4, a3)
    pz = float(p[2]) - d1
    out = []
    for t1, m in shoulder_angles(p):
        K = (m * m + pz * pz - a2 * a2 - R3 * R3) / (2 * a2)
        if abs(K) > R3 + 1e-9:
            continue
        S0 = math.sqrt(max(R3 * R3 - K * K, 0.0))
        for S in (S0, -S0):
            t3 = math.atan2(S, K) - gamma
            A, B = a2 + K, S  # the wrist centre in frame 1: Rz(theta2) (a2 + K, S)
            t2 = math.atan2(A * pz - B * m, A * m + B * pz)
            out.append([t1, float(wrap(t2)), float(wrap(t3))])
    return unique_solutions(out, [True] * 3)


def arm_branch(q):
    """``(shoulder, elbow)`` of arm joints ``q``: the geometric names of :mod:`dhlab.ik.elbow`.

    Shoulder ``right`` when the wrist centre lies in front of the shoulder along :math:`x_1`
    (m > 0); elbow ``up`` when the elbow (axis 3) is above the line from axis 2 to the wrist
    centre, looked at from the side on which the wrist centre is in front.

    >>> sorted(arm_branch(q) for q in ik_offset_arm(wrist_centre([0.1, 0.2, -0.3])))
    [('left', 'down'), ('left', 'up'), ('right', 'down'), ('right', 'up')]

    Arm stretched (elbow on the line from axis 2 to the wrist centre, within :data:`STRETCHED`
    of the lengths), elbow up and down are one solution:

    >>> d1, a2, a3, D, d4 = _dims()
    >>> arm_branch([0.1, 0.2, -math.atan2(d4, a3)])[1]
    'up = down (stretched, singular)'
    """
    F = load_robot(ROBOT).frames(np.r_[np.asarray(q, dtype=float), 0.0, 0.0, 0.0])
    x1 = F[1][:3, 0]
    shoulder_pt, elbow, wc = F[1][:3, 3], F[2][:3, 3], F[4][:3, 3]
    m = float(np.dot(wc - shoulder_pt, x1))
    side = x1 * (1.0 if m >= 0 else -1.0)  # horizontal direction towards the wrist centre
    w = (float(np.dot(wc - shoulder_pt, side)), float(wc[2] - shoulder_pt[2]))
    e = (float(np.dot(elbow - shoulder_pt, side)), float(elbow[2] - shoulder_pt[2]))
    cross = w[0] * e[1] - w[1] * e[0]
    if abs(cross) <= STRETCHED * math.hypot(*w) * math.hypot(*e):  # the elbow on the line: one solution
        return ("right" if m >= 0 else "left"), "up = down (stretched, singular)"
    return ("right" if m >= 0 else "left"), ("up" if cross > 0 else "down")


def lands(q, case):
    """How far the wrist centre of ``q`` lands from the target p; None when it reaches it.

    >>> from dhlab.grading._exercise import Case
    >>> case = Case((wrist_centre([0.1, 0.2, -0.3]),), None)
    >>> lands([0.1, 0.2, -0.3], case), lands([0.1, 0.2, -0.2], case)
    (None, 'the wrist centre of your answer lands 0.0432 m from the target')
    """
    miss = float(np.linalg.norm(wrist_centre(q) - case.args[0]))
    return None if miss <= 1e-6 else f"the wrist centre of your answer lands {miss:.3g} m from the target"


def _targets(rng):
    d1, a2, a3, D, d4 = _dims()
    out = [(wrist_centre(rng.uniform(-math.pi, math.pi, 3)), "") for _ in range(22)]
    gamma = math.atan2(d4, a3)
    for _ in range(2):  # forearm in line with the upper arm: theta3 + gamma = 0
        q = [rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi), -gamma]
        out.append((wrist_centre(q), "arm stretched (elbow singular): elbow up and down coincide"))
    for _ in range(2):  # the wrist centre exactly D from axis 1: m = 0
        phi, z = rng.uniform(-math.pi, math.pi), d1 + rng.uniform(-0.3, 0.3)
        out.append(
            (np.array([D * math.cos(phi), D * math.sin(phi), z]), "m = 0 (shoulder singular): left and right coincide")
        )
    out.append((np.array([0.0, 0.0, d1 + 0.5]), "on axis 1: closer than D, unreachable"))
    out.append((np.array([0.05, -0.08, d1 - 0.2]), "closer than D to axis 1: unreachable"))
    out.append((np.array([0.9, 0.3, d1 + 0.2]), "unreachable: farther than a2 + R3"))
    return out


_IK_HINTS = {
    "": "two shoulders (m = +-sqrt(px^2 + py^2 - D^2)) times two elbows (+-sqrt(R3^2 - K^2)); the forearm "
    "reaches the wrist centre at angle gamma = atan2(d4, a3) from x3, so theta3 + gamma is the planar elbow angle",
    "ar": "K = R3 (or -R3): the two elbows coincide, return each shoulder's one solution",
    "m ": "px^2 + py^2 = D^2: m = 0, both shoulders give the same theta1",
    "on": "px^2 + py^2 < D^2: the lateral offset keeps the wrist centre at least D from axis 1; return []",
    "cl": "px^2 + py^2 < D^2: the lateral offset keeps the wrist centre at least D from axis 1; return []",
    "un": "|K| > R3: return []",
}


def _ik_cases(rng):
    return [
        Case((p,), ik_offset_arm(p), label=lab, show=f"p = {fmt(p)}", hint=_IK_HINTS[lab[:2]])
        for p, lab in _targets(rng)
    ]


_SHOULDER_HINTS = {
    "": "seen from above, (px, py) = Rz(theta1) (m, -D): px^2 + py^2 = m^2 + D^2, so m = +-sqrt(px^2 + py^2 - D^2) "
    "(right: m > 0, left: m < 0, the arm turned half a turn), and theta1 = atan2(py, px) - atan2(-D, m) for each sign",
    "m ": "px^2 + py^2 = D^2 (up to rounding): m = 0, both shoulders give the same theta1 = atan2(py, px) - atan2(-D, 0); "
    "return that one entry",
    "on": "px^2 + py^2 < D^2: the lateral offset keeps the wrist centre at least D from axis 1; return []",
    "cl": "px^2 + py^2 < D^2: the lateral offset keeps the wrist centre at least D from axis 1; return []",
}


def _shoulder_cases(rng):
    return [
        Case((p,), shoulder_angles(p), label=lab, show=f"p = {fmt(p)}", hint=_SHOULDER_HINTS[lab[:2]])
        for p, lab in _targets(rng)
        if not lab.startswith(("arm", "unreachable"))
    ]


EXERCISE = Exercise(
    id="ex12",
    title="The offset elbow arm: the Puma 560's wrist centre",
    notebook=NAME,
    dhlab_modules=ROBOT_MODULES,
    tasks=[
        Task(
            "shoulder_angles",
            3,
            "both shoulder angles [theta1, m] of the lateral offset D",
            _shoulder_cases,
            compare_solution_set([True, False], tol=1e-6, labels=("theta1", "m")),
            hint="in the base xy-plane the wrist centre is (px, py) = Rz(theta1) (m, -D)",
        ),
        Task(
            "ik_offset_arm",
            7,
            "every (q1, q2, q3) putting the wrist centre at p, [] when out of reach",
            _ik_cases,
            compare_solution_set([True] * 3, name=lambda q: "shoulder %s, elbow %s" % arm_branch(q), residual=lands),
        ),
    ],
)

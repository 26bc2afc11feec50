"""Exercise 10: the Jacobian of the planar 2R and where it is singular.

The reference is the grader's own closed form below, independent of :mod:`dhlab.jacobian`
(the tests check that the two agree). The student's code runs in a sandbox
whose dhlab has neither :mod:`dhlab.jacobian` nor :mod:`dhlab.ik`. Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 4; Siciliano et al. 2009, sec. 3.1 and 3.3:

.. math::
    J(q) = \\begin{bmatrix} -a_1 s_1 - a_2 s_{12} & -a_2 s_{12} \\\\
                            a_1 c_1 + a_2 c_{12} & a_2 c_{12} \\end{bmatrix}, \\qquad
    \\det J = a_1 a_2 \\sin q_2,

singular where :math:`\\sin q_2 = 0` (arm stretched or folded); elsewhere
:math:`\\dot q = J^{-1} v`.
"""

from __future__ import annotations

import math

import numpy as np

from .._exercise import ROBOT_MODULES, Case, Exercise, Task, Wrong, as_array, compare_array, compare_scalar

NAME = "ex10_jacobian_2r"
A1, A2 = 1.0, 0.7
SINGULAR_TOL = 1e-9  # |sin q2| below this counts as singular


def jacobian_2r(q1, q2):
    r"""The 2 x 2 Jacobian of the planar 2R tip (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 4):
    :math:`J = \begin{bmatrix} -a_1 s_1 - a_2 s_{12} & -a_2 s_{12} \\ a_1 c_1 + a_2 c_{12} & a_2 c_{12} \end{bmatrix}`,
    with this exercise's :math:`a_1 = 1`, :math:`a_2 = 0.7`.

    Examples
    --------
    >>> np.round(jacobian_2r(0.0, math.pi / 2), 12).tolist()
    [[-0.7, -0.7], [1.0, 0.0]]
    """
    s1, c1, s12, c12 = math.sin(q1), math.cos(q1), math.sin(q1 + q2), math.cos(q1 + q2)
    return [[-A1 * s1 - A2 * s12, -A2 * s12], [A1 * c1 + A2 * c12, A2 * c12]]


def manipulability_2r(q1, q2):
    r"""Yoshikawa's :math:`w = |\det J| = a_1 a_2 |\sin q_2|` (Siciliano et al. 2009, sec. 3.9).

    Examples
    --------
    >>> round(manipulability_2r(0.0, math.pi / 2), 12)
    0.7
    """
    return abs(A1 * A2 * math.sin(q2))


def is_singular(q1, q2):
    r"""True at :math:`\sin q_2 = 0` (stretched or folded; :math:`|\sin q_2|` below ``SINGULAR_TOL``).

    Examples
    --------
    >>> is_singular(0.3, 0.0), is_singular(0.3, 1.0)
    (True, False)
    """
    return abs(math.sin(q2)) < SINGULAR_TOL


def joint_rates(q1, q2, vx, vy):
    r""":math:`\dot q = J^{-1} v` for the tip velocity (vx, vy); None at a singular pose.

    Examples
    --------
    >>> np.round(joint_rates(0.0, math.pi / 2, 0.0, 0.7), 12).tolist()
    [0.7, -0.7]
    >>> joint_rates(0.0, 0.0, 1.0, 0.0) is None
    True
    """
    if is_singular(q1, q2):
        return None
    return np.linalg.solve(np.array(jacobian_2r(q1, q2)), [vx, vy]).tolist()


def _poses(rng):
    """(q1, q2, label): random poses, near-singular ones and exactly singular ones."""
    out = [(*rng.uniform(-math.pi, math.pi, 2), "") for _ in range(16)]
    for q2, what in (
        (0.0, "arm stretched (q2 = 0): singular"),
        (math.pi, "arm folded (q2 = pi): singular"),
        (-math.pi, "arm folded (q2 = -pi): singular"),
    ):
        out.append((rng.uniform(-math.pi, math.pi), q2, what))
    for q2 in (1e-3, -1e-3, math.pi - 1e-3):
        out.append((rng.uniform(-math.pi, math.pi), q2, "near a singular pose, but not at one"))
    return [(float(a), float(b), lab) for a, b, lab in out]


def _show(q1, q2):
    return f"q1 = {q1:.6f}, q2 = {q2:.6f}"


def _jacobian_cases(rng):
    return [Case((q1, q2), jacobian_2r(q1, q2), label=lab, show=_show(q1, q2)) for q1, q2, lab in _poses(rng)]


def _w_cases(rng):
    return [Case((q1, q2), manipulability_2r(q1, q2), label=lab, show=_show(q1, q2)) for q1, q2, lab in _poses(rng)]


def _singular_cases(rng):
    return [
        Case(
            (q1, q2),
            is_singular(q1, q2),
            label=lab,
            show=_show(q1, q2),
            hint="singular where det J = a1 a2 sin q2 = 0: compare |sin q2| with 1e-9" if lab else "",
        )
        for q1, q2, lab in _poses(rng)
    ]


def _rate_cases(rng):
    cases = []
    for q1, q2, lab in _poses(rng):
        vx, vy = (float(v) for v in rng.uniform(-0.5, 0.5, 2))
        cases.append(
            Case(
                (q1, q2, vx, vy),
                joint_rates(q1, q2, vx, vy),
                label=lab,
                show=f"{_show(q1, q2)}, v = ({vx:.4f}, {vy:.4f})",
                hint="return None where J is singular"
                if "singular" in lab and "not" not in lab
                else "solve J qdot = v (np.linalg.solve), J from jacobian_2r",
            )
        )
    return cases


def _compare_bool(got, case):
    if not isinstance(got, (bool, np.bool_)):
        raise Wrong(f"expected True or False, got {got!r}")
    return None if bool(got) == case.expected else f"the right answer is {case.expected}"


def _compare_rates(got, case):
    if case.expected is None:
        return None if got is None else "J is singular here: return None"
    if got is None:
        return "J is invertible here: return the joint rates"
    qd = as_array(got, (2,))
    err = float(np.max(np.abs(qd - np.asarray(case.expected))))
    # near a singular pose the rates are large: compare relative to their size
    tol = 1e-9 * max(1.0, float(np.max(np.abs(case.expected))))
    return None if err <= tol else f"off by {err:.3g} (tolerance {tol:.3g})"


EXERCISE = Exercise(
    id="ex10",
    title="The Jacobian of the planar 2R and its singular poses",
    notebook=NAME,
    dhlab_modules=ROBOT_MODULES,
    tasks=[
        Task(
            "jacobian_2r",
            4,
            "the 2x2 Jacobian of (x, y)",
            _jacobian_cases,
            compare_array((2, 2), 1e-9),
            hint="row 1 is (dx/dq1, dx/dq2), row 2 is (dy/dq1, dy/dq2), with x = a1 c1 + a2 c12",
        ),
        Task(
            "manipulability_2r",
            2,
            "Yoshikawa's w = |det J|",
            _w_cases,
            compare_scalar(1e-9),
            hint="for a square J, sqrt(det(J J^T)) = |det J|",
        ),
        Task("is_singular", 2, "True exactly at the singular poses", _singular_cases, _compare_bool),
        Task("joint_rates", 2, "qdot = J^-1 v, None where J is singular", _rate_cases, _compare_rates),
    ],
)

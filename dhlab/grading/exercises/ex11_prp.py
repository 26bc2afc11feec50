"""Exercise 11: the offset PRP arm (a vertical slide, a revolute joint about a parallel axis, a
radial slide offset by :math:`a_2` from that axis): its FK, every IK solution, and the one
within the joint limits (Siciliano et al. 2009 sec. 2.8 for the link transforms, sec. 2.9;
Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 5 for the inverse position by geometry).

The table (standard DH): joint 1 P (:math:`d_1 = D_1 + q_1`), joint 2 R (:math:`a_2`,
:math:`\\alpha_2 = -90°`, :math:`\\theta_2 = q_2`), joint 3 P (:math:`d_3 = q_3`). Then

.. math::
    p = \\begin{bmatrix} a_2 c_2 - q_3 s_2 \\\\ a_2 s_2 + q_3 c_2 \\\\ D_1 + q_1 \\end{bmatrix},
    \\quad q_1 = z - D_1, \\quad q_3 = \\pm\\sqrt{x^2 + y^2 - a_2^2}, \\quad
    q_2 = \\operatorname{atan2}(y, x) - \\operatorname{atan2}(q_3, a_2),

no solution when :math:`x^2 + y^2 < a_2^2` (inside the cylinder the offset slide sweeps), one
(:math:`q_3 = 0`) on it. The reference is the grader's closed form below; the tests check it
against dhlab's FK and its PRP solver.
"""

from __future__ import annotations

import math

import numpy as np

from .._exercise import (
    ROBOT_MODULES,
    Case,
    Exercise,
    Task,
    compare_array,
    compare_optional_solution,
    compare_solution_set,
    fmt,
    unique_solutions,
    wrap,
)

NAME = "ex11_prp"
D1, A2 = 0.5, 0.1  # m: the height of the slide's zero, the offset of the radial slide from axis 2
LIMITS = ((0.0, 0.5), (-math.pi, math.pi), (0.1, 0.6))  # q1 (m), q2 (rad), q3 (m)
REVOLUTE = [False, True, False]
REACH_TOL = 1e-9


def prp_fk(q):
    """The tool point (origin of frame 3) ``[x, y, z]`` at ``q = (q1, q2, q3)``.

    The running example of this exercise: q = (0.2, 0.3, 0.4), i.e. the slide 0.2 m up, the arm turned
    0.3 rad, the radial slide out 0.4 m.

    >>> np.round(prp_fk([0.2, 0.3, 0.4]), 6).tolist()
    [-0.022674, 0.411687, 0.7]
    """
    q1, q2, q3 = (float(v) for v in q)
    return [A2 * math.cos(q2) - q3 * math.sin(q2), A2 * math.sin(q2) + q3 * math.cos(q2), D1 + q1]


def prp_ik(p):
    """All solutions ``[[q1, q2, q3], ...]`` ignoring the limits: 2, 1 on the cylinder rho = a2, [] inside it.

    >>> sols = prp_ik(prp_fk([0.2, 0.3, 0.4]))
    >>> len(sols), all(np.allclose(prp_fk(q), prp_fk([0.2, 0.3, 0.4]), atol=1e-9) for q in sols)
    (2, True)
    >>> prp_ik([0.05, 0.0, 0.7])
    []
    """
    x, y, z = (float(v) for v in p)
    h = x * x + y * y - A2 * A2
    if h < -REACH_TOL:
        return []
    r = math.sqrt(max(h, 0.0))
    out = [[z - D1, float(wrap(math.atan2(y, x) - math.atan2(q3, A2))), q3] for q3 in (r, -r)]
    return unique_solutions(out, REVOLUTE)


def reach(q) -> str:
    """The branch name dhlab's PRP solver gives (``branch["reach"]``): forward when q3 >= 0.

    >>> reach([0.2, 0.3, 0.4]), reach([0.2, 0.3, 0.0]), reach([0.2, 0.3, -0.4])
    ('forward (q3 >= 0)', 'forward (q3 >= 0)', 'backward (q3 < 0)')
    """
    return "forward (q3 >= 0)" if q[2] >= 0 else "backward (q3 < 0)"


def within_limits(q) -> bool:
    """True when every joint of ``q`` is inside :data:`LIMITS` (to 1e-12).

    >>> within_limits([0.2, 0.3, 0.4]), within_limits([0.2, 0.3, -0.4])
    (True, False)
    """
    return all(lo - 1e-12 <= v <= hi + 1e-12 for v, (lo, hi) in zip(q, LIMITS))


def prp_ik_limits(p):
    """The solution inside :data:`LIMITS`, or None (at most one: the limits keep the forward q3 > 0).

    >>> np.round(prp_ik_limits(prp_fk([0.2, 0.3, 0.4])), 9).tolist()
    [0.2, 0.3, 0.4]
    """
    inside = [q for q in prp_ik(p) if within_limits(q)]
    return inside[0] if inside else None


def lands(q, case):
    """How far FK of ``q`` lands from the target p; None when it reaches it.

    >>> from dhlab.grading._exercise import Case
    >>> case = Case((prp_fk([0.2, 0.3, 0.4]),), None)
    >>> lands([0.2, 0.3, 0.4], case), lands([0.2, 0.3, 0.5], case)
    (None, 'FK of your answer lands 0.1 m from the target')
    """
    miss = float(np.linalg.norm(np.subtract(prp_fk(q), case.args[0])))
    return None if miss <= 1e-6 else f"FK of your answer lands {miss:.3g} m from the target"


def _random_q(rng, inside=True):
    lo, hi = np.array(LIMITS).T
    if not inside:
        lo, hi = lo - [0.3, 0.0, 0.7], hi + [0.3, 0.0, 0.0]
    return rng.uniform(lo, hi)


def _targets(rng):
    """(p, label) targets: generic ones (both roots), on the offset cylinder, inside it."""
    out = [(np.array(prp_fk(_random_q(rng, inside=False))), "") for _ in range(20)]
    for _ in range(2):
        out.append((np.array(prp_fk([rng.uniform(0, 0.5), rng.uniform(-math.pi, math.pi), 0.0])), "on the cylinder"))
    for rho in (0.0, 0.06):
        phi = rng.uniform(-math.pi, math.pi)
        out.append((np.array([rho * math.cos(phi), rho * math.sin(phi), 0.7]), "unreachable: inside"))
    return out


def _fk_cases(rng):
    cases = []
    for _ in range(16):
        q = _random_q(rng, inside=False)
        cases.append(Case((q,), prp_fk(q), show=f"q = {fmt(q)}"))
    return cases


def _ik_cases(rng):
    hints = {
        "": "one joint at a time: which coordinate does q1 alone move? The distance of p from axis 2 does not "
        "depend on q2, so it gives q3 (a square root: both signs are solutions); q2 is then the angle that turns "
        "the arm onto p's direction",
        "on": "p is on the cylinder the offset slide sweeps: the square root's argument is 0 up to rounding, so "
        "guard it against a tiny negative value; the two signs give one solution here",
        "un": "x^2 + y^2 < a2^2: the offset slide cannot come this close to axis 2; return []",
    }
    return [Case((p,), prp_ik(p), label=lab, show=f"p = {fmt(p)}", hint=hints[lab[:2]]) for p, lab in _targets(rng)]


def _limits_cases(rng):
    cases = []
    for k in range(20):
        p = np.array(prp_fk(_random_q(rng, inside=k % 2 == 0)))
        why = "" if prp_ik_limits(p) is not None else "outside the limits (or unreachable)"
        cases.append(Case((p,), prp_ik_limits(p), label=why, show=f"p = {fmt(p)}"))
    return cases


EXERCISE = Exercise(
    id="ex11",
    title="The offset PRP arm: FK and IK",
    notebook=NAME,
    dhlab_modules=ROBOT_MODULES,
    tasks=[
        Task(
            "prp_fk",
            3,
            "the tool point [x, y, z] at q",
            _fk_cases,
            compare_array((3,), 1e-9),
            hint="write the three link transforms from the DH table and multiply them: the tool point is the "
            "last column; check the offset a2 and the sign of alpha2",
        ),
        Task(
            "prp_ik",
            5,
            "every solution (q1, q2, q3) ignoring the limits, [] when out of reach",
            _ik_cases,
            compare_solution_set(REVOLUTE, name=reach, residual=lands),
        ),
        Task(
            "prp_ik_limits",
            2,
            "the solution within the joint limits, None when there is none",
            _limits_cases,
            compare_optional_solution(REVOLUTE),
            hint="keep the solutions of prp_ik with 0 <= q1 <= 0.5 and 0.1 <= q3 <= 0.6, after wrapping q2 into [-pi, pi] "
            "(np.arctan2(np.sin(q2), np.cos(q2))); "
            "None when none is left",
        ),
    ],
)

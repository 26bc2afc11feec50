"""Exercise 4: planar 2R inverse kinematics, both elbows (Spong, Hutchinson & Vidyasagar 2020, 2nd ed.,
ch. 5; Siciliano et al. 2009 sec. 2.12.1).

The reference is the grader's own closed form below, independent of ``dhlab.ik`` (the tests
check that the two agree when ``dhlab.ik`` provides the planar solver). The student's code
runs with dhlab's solvers disabled.

.. math::
    c_2 = \\frac{x^2 + y^2 - a_1^2 - a_2^2}{2 a_1 a_2}, \\quad
    q_2 = \\operatorname{atan2}(\\pm\\sqrt{1 - c_2^2}, c_2), \\quad
    q_1 = \\operatorname{atan2}(y, x) - \\operatorname{atan2}(a_2 s_2, a_1 + a_2 c_2)
"""

from __future__ import annotations

import math

import numpy as np

from .._exercise import (
    DEGREES_HINT,
    ROBOT_MODULES,
    Case,
    Exercise,
    Task,
    compare_optional_solution,
    compare_scalar,
    compare_solution_set,
    looks_like_degrees,
    unique_solutions,
    wrap,
)

NAME = "ex04_planar_2r"
A1, A2 = 1.0, 0.7
REACH_TOL = 1e-9


def cos_q2(x, y):
    r""":math:`\cos q_2 = (x^2 + y^2 - a_1^2 - a_2^2) / (2 a_1 a_2)`, the law of cosines
    (Siciliano et al. 2009, sec. 2.12.1), with this exercise's :math:`a_1 = 1`, :math:`a_2 = 0.7`.

    Examples
    --------
    >>> round(cos_q2(1.7, 0.0), 12)  # stretched
    1.0
    """
    return (x * x + y * y - A1 * A1 - A2 * A2) / (2 * A1 * A2)


def ik_2r(x, y):
    """All solutions ``[[q1, q2], ...]``: 2, 1 at the boundary (deduplicated by the comparison), [] out of reach.

    Examples
    --------
    >>> np.round(ik_2r(1.0, 0.7), 6).tolist()
    [[0.0, 1.570796], [1.221452, -1.570796]]
    >>> ik_2r(3.0, 0.0)
    []
    """
    c2 = cos_q2(x, y)
    if abs(c2) > 1 + REACH_TOL:
        return []
    c2 = min(1.0, max(-1.0, c2))
    out = []
    for s2 in (math.sqrt(1 - c2 * c2), -math.sqrt(1 - c2 * c2)):
        out.append([math.atan2(y, x) - math.atan2(A2 * s2, A1 + A2 * c2), math.atan2(s2, c2)])
    return unique_solutions(out, [True, True])


def elbow(q) -> str:
    """``"down"`` when sin q2 >= 0, ``"up"`` otherwise (the notebook's convention).

    Examples
    --------
    >>> elbow([0.0, 0.5]), elbow([0.0, -0.5])
    ('down', 'up')
    """
    return "down" if math.sin(q[1]) >= 0 else "up"


def elbow_name(q) -> str:
    """The branch name dhlab's solver gives: ``"straight"`` / ``"folded"`` at sin q2 = 0, else :func:`elbow`.

    Examples
    --------
    >>> elbow_name([0.0, 0.5]), elbow_name([0.3, 0.0]), elbow_name([0.3, math.pi])
    ('down', 'straight', 'folded')
    """
    if abs(math.sin(q[1])) < 1e-9:
        return "straight" if math.cos(q[1]) > 0 else "folded"
    return elbow(q)


def fk(q):
    r""":math:`(a_1 \cos q_1 + a_2 \cos(q_1 + q_2),\ a_1 \sin q_1 + a_2 \sin(q_1 + q_2))`, shape (2,).

    Examples
    --------
    >>> fk([0.0, 0.0]).tolist()
    [1.7, 0.0]
    """
    return np.array(
        [A1 * math.cos(q[0]) + A2 * math.cos(q[0] + q[1]), A1 * math.sin(q[0]) + A2 * math.sin(q[0] + q[1])]
    )


def lands(q, case):
    """How far FK of ``q`` lands from the target (x, y); None when it reaches it.

    Examples
    --------
    >>> from dhlab.grading._exercise import Case
    >>> case = Case(args=(1.7, 0.0), expected=[[0.0, 0.0]], label="stretched")
    >>> lands([0.0, 0.0], case) is None, lands([0.0, 1.0], case)
    (True, 'FK of your answer lands 0.671 m from the target')
    """
    miss = float(np.hypot(*(fk(q) - np.asarray(case.args[:2], dtype=float))))
    return None if miss <= 1e-6 else f"FK of your answer lands {miss:.3g} m from the target"


def _where(x, y) -> str:
    """The target as the feedback shows it, without negative zeros.

    >>> _where(-1e-17, 0.7)
    'x = 0.000000, y = 0.700000'
    """
    return f"x = {round(x, 6) + 0.0:.6f}, y = {round(y, 6) + 0.0:.6f}"


#: How far typed degrees (rounded to 0.1 degree) may be from a solution and still be named degrees.
DEGREES_TYPED = math.radians(0.05) * math.sqrt(2)


def typed_in_degrees(q, x, y) -> bool:
    """True when ``q`` is a solution for (x, y) written in degrees, as typed: rounded to 0.1 degree.

    Stricter tolerances miss a student's ``[64.28, 71.41]``; an angle beyond 2 pi is required.

    >>> q = ik_2r(1.0, 0.7)[1]
    >>> typed_in_degrees(np.round(np.degrees(q), 1), 1.0, 0.7), typed_in_degrees(q, 1.0, 0.7)
    (True, False)
    """
    q = np.asarray(q, dtype=float).reshape(-1)
    if q.size != 2 or not np.all(np.isfinite(q)):
        return False
    return looks_like_degrees([q], ik_2r(x, y), [True, True], DEGREES_TYPED)


def _targets(rng):
    """(x, y, label) targets: random reachable ones and every edge case."""
    out = []
    for _ in range(24):
        q = rng.uniform(-math.pi, math.pi, 2)
        out.append((*fk(q), ""))
    for r in rng.uniform(A1 + A2 + 0.01, 3.0, 3):
        phi = rng.uniform(-math.pi, math.pi)
        out.append((r * math.cos(phi), r * math.sin(phi), "unreachable: farther than a1 + a2"))
    for r in [0.0, *rng.uniform(0.0, A1 - A2 - 0.01, 2)]:
        phi = rng.uniform(-math.pi, math.pi)
        out.append((r * math.cos(phi), r * math.sin(phi), "unreachable: closer than a1 - a2"))
    for q2, what in ((0.0, "arm straight (singular): one solution"), (math.pi, "arm folded (singular): one solution")):
        for _ in range(2):
            out.append((*fk([rng.uniform(-math.pi, math.pi), q2]), what))
    return out


def _cos_cases(rng):
    return [Case((float(x), float(y)), cos_q2(x, y), label=lab, show=_where(x, y)) for x, y, lab in _targets(rng)]


def _ik_cases(rng):
    cases = []
    for x, y, lab in _targets(rng):
        hint = (
            "|c2| > 1 means out of reach: return []"
            if lab.startswith("unreachable")
            else "clip c2 to [-1, 1] before the square root"
            if "singular" in lab
            else "use atan2, never acos/asin alone, and return both signs of s2"
        )
        cases.append(Case((float(x), float(y)), ik_2r(x, y), label=lab, show=_where(x, y), hint=hint))
    return cases


_ONE_SOLUTION = compare_optional_solution([True, True])


def _compare_elbow(got, case):
    """:func:`compare_optional_solution`, plus: the other elbow's solution is named as such, and
    degrees are named whichever elbow they belong to.

    Examples
    --------
    >>> x, y = fk([0.3, 1.0])
    >>> case = Case((x, y, "down"), [0.3, 1.0])
    >>> other = ik_2r(x, y)[1]
    >>> _compare_elbow(other, case)
    "you returned the other elbow ('up', sin q2 <= 0); this case asks for elbow 'down' (sin q2 >= 0)"
    >>> "degrees" in _compare_elbow(np.degrees(other), case)
    True
    """
    text = _ONE_SOLUTION(got, case)
    if text is None or case.expected is None or got is None:
        return text
    q = np.asarray(got, dtype=float).reshape(-1)
    side = case.args[2]
    wanted = "sin q2 >= 0" if side == "down" else "sin q2 <= 0"
    for other in ik_2r(*case.args[:2]):
        for g, unit, tol in ((q, "", 1e-6), (np.radians(q), "; " + DEGREES_HINT, DEGREES_TYPED)):
            d = np.abs(np.asarray(wrap(g - np.asarray(other)), dtype=float))
            if float(d.max()) <= tol and elbow(other) != side and (not unit or typed_in_degrees(q, *case.args[:2])):
                got_side = f"{elbow(other)!r}, sin q2 {'<=' if elbow(other) == 'up' else '>='} 0"
                return f"you returned the other elbow ({got_side}); this case asks for elbow {side!r} ({wanted})" + unit
    if DEGREES_HINT not in text and typed_in_degrees(q, *case.args[:2]):
        text += "; " + DEGREES_HINT
    return text


def _branch_cases(rng):
    cases = []
    for x, y, lab in _targets(rng)[::2]:
        side = str(rng.choice(["up", "down"]))
        sols = [q for q in ik_2r(x, y) if elbow(q) == side or lab.startswith("arm")]
        cases.append(
            Case(
                (float(x), float(y), side),
                sols[0] if sols else None,
                label=lab,
                show=f"{_where(x, y)}, elbow = {side!r}",
                hint="clip c2 to [-1, 1]; here sin q2 = 0: the arm is straight or folded (dhlab names this one "
                "solution elbow 'straight' or 'folded'), and it is the answer for elbow 'up' and for 'down'"
                if "singular" in lab
                else "elbow 'down' has sin q2 >= 0, 'up' has sin q2 <= 0; None when out of reach",
            )
        )
    return cases


EXERCISE = Exercise(
    id="ex04",
    title="Planar 2R inverse kinematics, both elbows",
    notebook=NAME,
    dhlab_modules=ROBOT_MODULES,
    tasks=[
        Task(
            "cos_q2",
            2,
            "the law of cosines for c2",
            _cos_cases,
            compare_scalar(1e-9),
            hint="c2 = (x^2 + y^2 - a1^2 - a2^2) / (2 a1 a2), with a1 = 1.0, a2 = 0.7",
        ),
        Task(
            "ik_2r",
            6,
            "every solution, [] when out of reach",
            _ik_cases,
            compare_solution_set([True, True], name=lambda q: f"elbow {elbow_name(q)}", residual=lands),
        ),
        Task(
            "ik_2r_elbow",
            2,
            "the solution of one elbow, None when out of reach",
            _branch_cases,
            _compare_elbow,
        ),
    ],
)

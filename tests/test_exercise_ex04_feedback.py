"""Exercise 04's feedback uses the solver's branch names: a swapped elbow is called the other
elbow, degrees are named on every case where they apply (whichever elbow), and the singular
solutions are named straight/folded as robot.ik names them. ex11 names its roots forward and
backward as the PRP solver does."""

import math
import re
from pathlib import Path

import numpy as np
from helpers_exercises import solution_namespace

import dhlab
from dhlab.grading import check
from dhlab.grading.exercises import ex04_planar_2r as ex04
from dhlab.grading.exercises import ex11_prp as ex11

ROOT = Path(__file__).resolve().parents[1]


def _feedback(result, task):
    return next(t for t in result.tasks if t["task"] == task)["feedback"]


def test_swapped_elbows_are_called_the_other_elbow():
    ns = solution_namespace("ex04_planar_2r")
    good = ns["ik_2r_elbow"]
    ns["ik_2r_elbow"] = lambda x, y, e: good(x, y, {"up": "down", "down": "up"}[e])
    fb = _feedback(check("ex04", ns), "ik_2r_elbow")
    wrong = [f for f in fb if "you returned the other elbow" in f]
    assert wrong and all("this case asks for elbow" in f for f in wrong)


def test_degrees_are_named_on_every_failing_case_even_with_swapped_elbows():
    ns = solution_namespace("ex04_planar_2r")
    good = ns["ik_2r_elbow"]

    def swapped_in_degrees(x, y, e):
        q = good(x, y, {"up": "down", "down": "up"}[e])
        return None if q is None else list(np.degrees(q))

    ns["ik_2r_elbow"] = swapped_in_degrees
    cases = ex04._branch_cases(np.random.default_rng(0))
    named = 0
    for case in cases:
        got = swapped_in_degrees(*case.args)
        text = ex04._compare_elbow(got, case)
        if text is not None and np.max(np.abs(got)) > 2 * math.pi:
            assert "look like degrees" in text, (case.show, text)
            named += 1
    assert named >= 5  # the swap plus degrees happens on many cases, the first one among them


def test_the_singular_solutions_are_named_as_the_solver_names_them():
    arm = dhlab.Robot.from_dh(a=[ex04.A1, ex04.A2], alpha=[0, 0], d=[0, 0], theta=[0, 0])
    for q2 in (0.0, math.pi):
        p = ex04.fk([0.4, q2])
        (sol,) = arm.ik(position=[*p, 0.0], limits=False)
        assert ex04.elbow_name(sol.q) == sol.branch["elbow"]
    for q in ([0.4, 1.0], [0.4, -1.0]):
        sols = arm.ik(position=[*ex04.fk(q), 0.0], limits=False)
        assert {ex04.elbow_name(s.q): s.branch["elbow"] for s in sols} == {"up": "up", "down": "down"}


def test_ex11_names_the_roots_as_the_prp_solver_does():
    arm = dhlab.Robot.from_dh(
        a=[0, ex11.A2, 0], alpha=[0, -np.pi / 2, 0], d=[ex11.D1, 0, 0], theta=[0, 0, 0], types="PRP",
        limits=ex11.LIMITS,
    )  # fmt: skip
    for q in ([0.2, 0.3, 0.4], [0.1, -2.0, 0.25], [0.3, 1.0, 0.0]):
        for s in arm.ik(position=ex11.prp_fk(q), limits=False):
            assert ex11.reach(s.q).split()[0] == s.branch["reach"]


def test_degrees_typed_rounded_are_named_for_ik_2r_elbow():
    # a student's answer in degrees as typed or printed: [64.28, 71.41], [292.7, -180.0]
    ns = solution_namespace("ex04_planar_2r")
    good = ns["ik_2r_elbow"]
    named = 0
    for decimals in (2, 1):
        for case in ex04._branch_cases(np.random.default_rng(1)):
            q = good(*case.args)
            if q is None:
                continue
            got = list(np.round(np.degrees(q), decimals))
            if np.max(np.abs(got)) <= 2 * math.pi:
                continue
            text = ex04._compare_elbow(got, case)
            assert text is not None and "look like degrees" in text, (decimals, case.show, got, text)
            named += 1
    assert named >= 10
    # an angle off by 1 degree, not by rounding, is not called degrees
    q = ex04.ik_2r(1.0, 0.7)[0]
    assert not ex04.typed_in_degrees(np.degrees(q) + [1.0, 0.0], 1.0, 0.7)


def test_repeated_vectors_for_an_unreachable_target_are_counted_as_they_came():
    from dhlab.grading._exercise import Case, compare_solution_set

    compare = compare_solution_set([True, True])
    text = compare([[0.1, 0.2], [0.1, 0.2]], Case((3.0, 0.0), []))
    assert "but 2 came back (1 distinct): return []" in text
    assert "but 1 came back: return []" in compare([[0.1, 0.2]], Case((3.0, 0.0), []))


def test_feedback_shows_no_negative_zeros():
    from dhlab.grading._exercise import fmt

    assert fmt([-1e-17, 0.0, 0.7]) == "[0. , 0. , 0.7]" and fmt(-0.0) == "0"
    assert ex04._where(-1e-17, -0.0) == "x = 0.000000, y = 0.000000"
    shows = [
        c.show for ex in (ex04.EXERCISE, ex11.EXERCISE) for seed in (None, 1, 2, 3) for cs in ex.cases(seed).values() for c in cs
    ]  # fmt: skip
    negative_zero = re.compile(r"-0\.0*(?![0-9]*[1-9])\b|-0\.(?=[,\] ])")
    assert len(shows) > 200 and not [s for s in shows if negative_zero.search(s)]


def test_the_practice_check_hides_dhlab_ik_as_the_sandbox_does():
    import sys

    ik_before = sys.modules["dhlab.ik"]
    arm = dhlab.Robot.from_dh(a=[ex04.A1, ex04.A2], alpha=[0, 0], d=[0, 0], theta=[0, 0])

    def by_the_solver(x, y):
        return [s.q.tolist() for s in arm.ik(position=[x, y, 0.0])]

    ns = solution_namespace("ex04_planar_2r")
    ns["ik_2r"] = by_the_solver
    assert len(by_the_solver(1.0, 0.7)) == 2  # outside the check, dhlab.ik solves it
    fb = _feedback(check("ex04", ns), "ik_2r")
    assert any("dhlab.ik is not available while ex04 is graded" in f for f in fb), fb
    assert sys.modules["dhlab.ik"] is ik_before and dhlab.ik is ik_before and ns["ik_2r"] is by_the_solver
    assert len(by_the_solver(1.0, 0.7)) == 2  # and afterwards again

    ns = solution_namespace("ex11_prp")
    prp = ns["prp"]
    ns["prp_ik"] = lambda p: [s.q.tolist() for s in prp.ik(position=p, limits=False)]
    fb = _feedback(check("ex11", ns), "prp_ik")
    assert any("dhlab.ik is not available while ex11 is graded" in f for f in fb), fb


def test_the_practice_check_of_every_solution_still_gives_full_marks():
    from dhlab.grading import EXERCISES

    for ex in EXERCISES.values():
        report = check(ex.id, solution_namespace(ex.notebook))
        assert report.score == report.max_score, (ex.id, str(report))

"""Exercise 11 (the offset PRP arm): the grader's reference agrees with dhlab's FK and PRP solver
(residuals computed here from FK), full marks for the solution, specific feedback for a wrong
answer, 0 without error for the untouched notebook."""

import math
from pathlib import Path

import numpy as np
from helpers_exercises import solution_namespace as _solution_namespace

import dhlab
from dhlab.grading import EXERCISES, check, grade_notebook
from dhlab.grading.exercises import ex11_prp as ex11

ROOT = Path(__file__).resolve().parents[1]


def robot():
    return dhlab.Robot.from_dh(
        a=[0, ex11.A2, 0], alpha=[0, -np.pi / 2, 0], d=[ex11.D1, 0, 0], theta=[0, 0, 0], types="PRP", limits=ex11.LIMITS
    )


def solution_namespace():
    return _solution_namespace("ex11_prp")


def test_reference_fk_is_dhlab_fk():
    arm = robot()
    for case in EXERCISES["ex11"].cases()["prp_fk"]:
        np.testing.assert_allclose(case.expected, arm.fk(case.args[0])[:3, 3], atol=1e-12)


def test_reference_ik_reaches_every_target_and_matches_dhlab():
    arm = robot()
    labels = set()
    for case in EXERCISES["ex11"].cases()["prp_ik"]:
        p = case.args[0]
        labels.add(case.label)
        for q in case.expected:
            assert np.linalg.norm(arm.fk(q)[:3, 3] - p) < 1e-9
        if case.label.startswith("unreachable"):
            assert case.expected == [] and math.hypot(p[0], p[1]) < ex11.A2
            continue
        assert len(case.expected) == (1 if case.label == "on the cylinder" else 2)
        ours = arm.ik(position=p, limits=False).q
        assert len(ours) == len(case.expected)
        for q in case.expected:  # the same set, angles modulo 2 pi
            d = ours - q
            d[:, 1] = np.angle(np.exp(1j * d[:, 1]))
            assert np.min(np.abs(d).max(axis=1)) < 1e-9
    assert labels == {"", "on the cylinder", "unreachable: inside"}


def test_reference_within_limits_is_dhlab_within_limits_and_both_outcomes_occur():
    arm = robot()
    outcomes = []
    for case in EXERCISES["ex11"].cases()["prp_ik_limits"]:
        sols = arm.ik(position=case.args[0])
        outcomes.append(case.expected is None)
        if case.expected is None:
            assert len(sols) == 0
        else:
            assert len(sols) == 1 and np.allclose(sols.best.q, case.expected, atol=1e-9)
    assert 3 <= sum(outcomes) <= len(outcomes) - 3


def test_the_solution_gets_full_marks_and_a_forgotten_offset_gets_specific_feedback():
    ns = solution_namespace()
    assert check("ex11", ns).score == 10
    # the offset forgotten in the IK: q3 = rho, q2 from the zero-offset PRP
    ns["prp_ik"] = lambda p: [[p[2] - 0.5, math.atan2(-p[0], p[1]), math.hypot(p[0], p[1])]]
    r = check("ex11", ns)
    fb = "\n".join(next(t for t in r.tasks if t["task"] == "prp_ik")["feedback"])
    assert r.score < 10 and "returned vector(s) are not solutions" in fb and "FK of your answer lands" in fb
    assert "missing" in fb and "q3" in fb


def test_the_untouched_notebook_scores_zero_without_a_problem():
    r = grade_notebook(ROOT / "exercises" / "ex11_prp.ipynb", sandbox=False)
    assert r.score == 0 and r.max_score == 10
    assert not [p for p in r.problems if not p.startswith("not isolated")]  # nothing crashed
    assert all(any("not written yet" in f for f in t["feedback"]) for t in r.tasks)


def test_the_prp_solver_is_not_in_the_ex11_sandbox():
    from dhlab.grading._view import build_view

    ex = EXERCISES["ex11"]
    view = build_view(ex.dhlab_modules, ex.hidden_functions) / "dhlab"
    assert (view / "robot.py").is_file() and not (view / "ik").exists()
    assert not (view / "grading" / "exercises").exists()


def test_degrees_for_radians_are_named_in_the_feedback():
    ns = solution_namespace()
    good = ns["prp_ik"]
    ns["prp_ik"] = lambda p: [[q[0], math.degrees(q[1]), q[2]] for q in good(p)]
    ns["prp_ik_limits"] = lambda p: None if (q := good(p)) == [] else [q[0][0], math.degrees(q[0][1]) + 360, q[0][2]]
    r = check("ex11", ns)
    for task in ("prp_ik", "prp_ik_limits"):
        fb = "\n".join(next(t for t in r.tasks if t["task"] == task)["feedback"])
        assert "look like degrees" in fb, fb

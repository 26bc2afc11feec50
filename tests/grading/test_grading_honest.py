"""No false negatives: honest work in styles unlike the reference gets full marks, and the
feedback says which part is wrong (tests/grading/submissions.py holds the styles)."""

import time

import pytest
from submissions import COS_Q2, HONEST, HONEST_EX04, IK_2R, IK_2R_ELBOW, SETUP, write_notebook

from dhlab.grading import grade_path, graded_seed

SEED = 777


def _task(report, task):
    return next(t for t in report.tasks if t["task"] == task)


def _fb(report, task):
    return "\n".join(_task(report, task)["feedback"])


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    sub = tmp_path_factory.mktemp("honest")
    for name, (ex, cells) in HONEST.items():
        write_notebook(sub / f"{name}_{ex}.ipynb", ex, cells)
    # feedback cases
    write_notebook(
        sub / "q1_off_ex04.ipynb",
        "ex04",
        [SETUP, COS_Q2, IK_2R, IK_2R_ELBOW.replace("return q", "return [q[0] + 0.52, q[1]]")],
    )
    write_notebook(
        sub / "lands_off_ex04.ipynb",
        "ex04",
        [SETUP, COS_Q2, IK_2R.replace("return out", "return [[q1 + 0.3, q2] for q1, q2 in out]"), IK_2R_ELBOW],
    )
    write_notebook(
        sub / "float32_ex04.ipynb",
        "ex04",
        [SETUP, COS_Q2.replace("return (", "return np.float32("), IK_2R, IK_2R_ELBOW],
    )
    write_notebook(
        sub / "slow_on_some_ex04.ipynb",
        "ex04",
        [
            SETUP,
            "import time\n"
            + COS_Q2.replace("    return", "    if x > 1.2:\n        while True:\n            pass\n    return"),
            IK_2R,
            IK_2R_ELBOW,
        ],
    )
    write_notebook(sub / "no_metadata_ex04.ipynb", "ex04", HONEST_EX04, meta=False, student="zoe")
    start = time.monotonic()
    reports = grade_path(sub, jobs=2, seed=SEED, case_timeout=0.5)
    return {r.notebook.rsplit("/", 1)[1].rsplit("_ex", 1)[0]: r for r in reports}, time.monotonic() - start


@pytest.mark.parametrize("name", sorted(HONEST))
def test_honest_work_in_another_style_gets_full_marks(graded, name):
    r = graded[0][name]
    assert r.score == r.max_score == 10, str(r)
    assert not r.problems, r.problems
    assert r.isolated is True


def test_feedback_names_the_joint_that_is_off(graded):
    fb = _fb(graded[0]["q1_off"], "ik_2r_elbow")
    assert "q2 matches, q1 is off by 0.52 rad" in fb, fb


def test_feedback_says_where_fk_of_the_answer_lands(graded):
    fb = _fb(graded[0]["lands_off"], "ik_2r")
    assert "FK of your answer lands" in fb and "m from the target" in fb, fb
    assert "accepted: each joint within 1e-06" in fb


def test_feedback_says_when_float32_alone_cost_the_point(graded):
    r = graded[0]["float32"]
    assert _task(r, "cos_q2")["score"] < 2
    assert "float32 is not accurate enough" in _fb(r, "cos_q2")
    assert _task(r, "ik_2r")["score"] == 6  # the rest is float64


def test_a_call_that_times_out_fails_that_case_only(graded):
    r = graded[0]["slow_on_some"]
    t = _task(r, "cos_q2")
    slow = sum(1 for c in __import__("dhlab").grading.get_exercise("ex04").cases(SEED)["cos_q2"] if c.args[0] > 1.2)
    assert 0 < slow < t["cases"]
    assert t["passed"] == t["cases"] - slow, _fb(r, "cos_q2")
    assert "did not finish within 0.5 s" in _fb(r, "cos_q2") and "the others still ran" in _fb(r, "cos_q2")


def test_the_student_comes_from_metadata_then_file_name(graded):
    assert graded[0]["no_metadata"].student == "zoe"
    assert graded[0]["tuples_everywhere"].student == "tuples_everywhere"


def test_graded_cases_differ_from_the_practice_cases():
    from dhlab.grading import get_exercise

    ex = get_exercise("ex04")
    practice = [c.args for c in ex.cases()["cos_q2"]]
    hidden = [c.args for c in ex.cases(SEED)["cos_q2"]]
    assert len(practice) == len(hidden) and len(set(practice) & set(hidden)) <= 1  # the origin is fixed
    assert [c.args for c in ex.cases(SEED)["cos_q2"]] == hidden  # reproducible from the seed


def test_the_seed_comes_from_the_environment(monkeypatch):
    monkeypatch.setenv("DHLAB_GRADING_SEED", "12345")
    assert graded_seed() == 12345 and graded_seed(7) == 7
    monkeypatch.setenv("DHLAB_GRADING_SEED", "abc")
    with pytest.raises(ValueError, match="DHLAB_GRADING_SEED"):
        graded_seed()

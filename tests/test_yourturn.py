"""dhlab.yourturn.check: the notebooks' "your turn" checks never raise, say what is off, and
never give the expected value away."""

import math

import numpy as np
import pytest

from dhlab.yourturn import NOT_DONE, check


def said(capsys):
    return capsys.readouterr().out


# -- not done yet ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "answer", [None, ..., [None, None], [[1.0, 2.0], ...], ([0.1, 0.2], None), np.array([None, 1.0], dtype=object)]
)
def test_an_unwritten_answer_says_not_done_yet_and_does_not_raise(capsys, answer):
    assert check("the wrist centre", answer, [1.0, 2.0]) is False
    out = said(capsys)
    assert out.startswith(f"the wrist centre: {NOT_DONE}") and out.count("\n") == 1


def test_an_unwritten_answer_is_not_done_before_apply_is_tried(capsys):
    def boom(qd):
        raise AssertionError("apply must not be called on an unwritten answer")

    assert check("J qdot", None, [0.1, 0.0], apply=boom) is False
    assert NOT_DONE in said(capsys)


# -- right ---------------------------------------------------------------------------------


def test_a_right_answer_is_correct_within_the_tolerance(capsys):
    assert check("c2", 0.5 + 1e-9, 0.5) is True
    assert said(capsys) == "c2: correct\n"
    assert check("p", [1.0, 2.0 + 1e-9], [1.0, 2.0])
    assert not check("c2", 0.5 + 1e-3, 0.5)
    assert check("c2", 0.5 + 1e-3, 0.5, atol=2e-3)


def test_a_row_or_column_vector_is_accepted_for_a_vector_but_not_a_transposed_matrix(capsys):
    assert check("p", np.array([[1.0], [2.0]]), [1.0, 2.0])
    assert check("p", [[1.0, 2.0]], [1.0, 2.0])
    assert not check("M", np.ones((3, 2)), np.ones((2, 3)))
    assert "expected shape (2, 3), got shape (3, 2)" in said(capsys)


# -- wrong: where and by how much, never the expected value ---------------------------------


def test_a_wrong_answer_names_the_entry_and_the_difference_without_the_value(capsys):
    assert not check("p_c", [0.1, 0.25, 0.3], [0.1, 0.2, 0.3])
    out = said(capsys)
    assert "entry [1] is off by 0.05 (1 of 3 entries differ)" in out
    assert "0.2," not in out and "0.2 " not in out and "dhlab gives" not in out


def test_a_wrong_matrix_entry_is_named_by_row_and_column(capsys):
    assert not check("T", [[1.0, 2.0], [3.0, 4.5]], [[1.0, 2.0], [3.0, 4.0]])
    out = said(capsys)
    assert "entry [1, 1] is off by 0.5 (1 of 4 entries differ)" in out and "4.0" not in out and "is 4" not in out


def test_a_wrong_scalar_says_the_value_is_off(capsys):
    assert not check("c2", 0.3, 0.7)
    assert said(capsys) == "c2: not yet right: the value is off by 0.4\n"


EXPECTED = [
    (0.123456, 0.5),
    ([0.314159, 2.718281, 1.414213], [0.3, 2.7, 1.4]),
    ([[0.271828, -0.577215], [1.618033, 0.693147]], [[0.2, -0.5], [1.6, 0.6]]),
]


CASES = [(e, a, o) for e, a in EXPECTED for o in ({}, {"angles": True}, {"unordered": True}) if np.ndim(e) or not o]


@pytest.mark.parametrize(("expected", "answer", "options"), CASES)
def test_no_message_contains_the_expected_number(capsys, expected, answer, options):
    """A wrong answer, rounded, truncated or printed to 3 digits: none of dhlab's numbers appear."""
    assert not check("x", answer, expected, **options)
    out = said(capsys)
    for value in np.ravel(expected):
        for shown in (f"{value}", f"{value:.6g}", f"{value:.4g}", f"{value:.3g}", f"{value:.2g}"):
            assert shown not in out, (shown, out)


def test_a_wrong_name_is_not_given_away(capsys):
    assert not check("class", "elbow-3r", "elbow-3R")
    out = said(capsys)
    assert "'elbow-3r'" in out and "elbow-3R" not in out
    assert not check("classes", ["none", "x", "planar-3R"], ["elbow-3R", "planar-3R", "planar-3R"])
    out = said(capsys)
    assert "entry [0] ('none') is not the right name (2 of 3 names differ)" in out and "elbow-3R" not in out


# -- degrees where radians were expected ----------------------------------------------------


def test_degrees_for_radians_are_pointed_out_and_named(capsys):
    assert not check("q", [30.0, 45.0], np.radians([30.0, 45.0]), angles=True)
    assert "entries [0], [1] look like degrees" in said(capsys)
    assert not check("q1", 90.0, math.pi / 2, angles=True)
    assert "q1: not yet right; it looks like degrees" in said(capsys)


def test_only_the_marked_entries_are_angles():
    row = [0.5, np.pi / 2, 0.2, 0.3]
    marks = [False, True, False, True]
    assert check("row", [0.5, np.pi / 2 + 2 * np.pi, 0.2, 0.3], row, angles=marks)
    assert not check("row", [0.5 + 2 * np.pi, np.pi / 2, 0.2, 0.3], row, angles=marks)


def test_only_marked_angle_entries_are_called_degrees(capsys):
    row = [0.5, np.pi / 2, 0.2, 0.3]
    assert not check("row", [0.5, 90.0, 0.2, 0.3], row, angles=[False, True, False, True])
    out = said(capsys)
    assert "entry [1] is off by" in out and "rad" in out and "entries [1] look like degrees" in out
    assert not check("lengths", [50.0, 20.0], [0.5, 0.2])  # not angles: no word about degrees
    assert "degrees" not in said(capsys)


def test_degrees_are_named_in_a_set_of_solutions_too(capsys):
    assert not check("q", [[90.0, 0.1]], [[np.pi / 2, 0.1]], unordered=True, angles=True)
    assert "look like degrees" in said(capsys)


# -- angles and sets of solutions -----------------------------------------------------------


def test_angles_compare_modulo_two_pi():
    assert check("theta", 2 * np.pi + 0.1, 0.1, angles=True)
    assert not check("theta", 2 * np.pi + 0.1, 0.1)
    assert check("theta", 3 * math.pi / 2, -math.pi / 2, angles=True)
    assert check("theta", math.pi - 1e-9, -math.pi + 1e-9, angles=True)  # across the cut at pi


def test_solution_sets_compare_in_any_order(capsys):
    E = [[0.1, 0.2], [0.3, -0.4]]
    assert check("solutions", [[0.3, -0.4], [0.1, 0.2]], E, unordered=True)
    assert not check("solutions", [[0.3, -0.4], [0.1, 0.2]], E)
    assert check(
        "solutions", [[3.0, 1.0], [0.1, 2.0]], [[0.1, 2.0], [3.0 - 2 * np.pi, 1.0]], unordered=True, angles=True
    )
    said(capsys)
    assert not check("solutions", [[0.3, -0.4]], E, unordered=True)  # one solution missing
    assert "expected 2 rows (solutions) of shape (2,), got shape (1, 2)" in said(capsys)


def test_a_misshapen_answer_to_a_set_of_one_number_is_told_not_raised(capsys):
    assert not check("x", [1.0, 2.0], 0.5, unordered=True)
    assert "expected shape (), got shape (2,)" in said(capsys)


def test_a_wrong_solution_in_a_set_is_named_by_the_students_row(capsys):
    E = [[0.1, 0.2], [0.3, -0.4]]
    assert not check("solutions", [[0.3, -0.4], [0.1, 0.25]], E, unordered=True)
    assert "row 1 of your answer (matched to the nearest solution), entry [1], is off by 0.05" in said(capsys)
    assert not check("solutions", [[3.0, 1.0], [0.1, 2.5]], [[0.1, 2.0], [3.0, 1.0]], unordered=True)


def test_a_repeated_solution_does_not_pass_for_two():
    assert not check("solutions", [[0.1, 0.2], [0.1, 0.2]], [[0.1, 0.2], [0.3, -0.4]], unordered=True)


def test_rows_that_sort_differently_still_match():
    """Rows whose first entries tie within rounding: a sort could pair them wrongly, the match does not."""
    E = [[0.5, 1.0], [0.5 + 1e-9, -1.0]]
    assert check("solutions", [[0.5 + 1e-9, 1.0], [0.5, -1.0]], E, unordered=True)


# -- malformed answers: a sentence about what was expected, never an error -------------------


@pytest.mark.parametrize(
    ("answer", "said_part"),
    [
        ("abc", "expected numbers (an array of shape (3,)), got str 'abc'"),
        ("0.5", "expected numbers"),
        ([1.0, [2.0, 3.0]], "expected numbers"),  # ragged
        ({"x": 1.0}, "expected numbers"),
        (1 + 2j, "expected numbers"),
        (object(), "expected numbers"),
        ([1.0, 2.0], "expected shape (3,), got shape (2,)"),
        ([np.nan, 1.0, 2.0], "NaN or inf"),
        ([np.inf, 1.0, 2.0], "NaN or inf"),
    ],
)
def test_a_malformed_answer_is_told_not_raised(capsys, answer, said_part):
    assert check("q", answer, [1.0, 2.0, 3.0]) is False
    assert said_part in said(capsys)


@pytest.mark.parametrize(
    ("answer", "expected", "said_part"),
    [
        (3.0, ["none"], "expected a list of 1 strings (names), got float 3.0"),
        (["a", 3], ["a", "b"], "expected a list of 2 strings"),
        (["none"], ["none", "planar-3R"], "expected 2 names, got 1"),
        (None, "elbow-3R", NOT_DONE),
        (3, "elbow-3R", "expected a string (a name), got int 3"),
    ],
)
def test_names_compare_exactly_and_a_wrong_kind_is_told(capsys, answer, expected, said_part):
    assert check("class", answer, expected) is False
    assert said_part in said(capsys)


def test_names_that_agree_are_correct(capsys):
    assert check("class", "elbow-3R", "elbow-3R")
    assert check("classes", ("none", "planar-3R"), ["none", "planar-3R"])
    assert check("classes", np.array(["none", "planar-3R"]), ["none", "planar-3R"])
    assert said(capsys).count("correct") == 3


# -- apply ----------------------------------------------------------------------------------


def test_apply_judges_what_the_answer_does(capsys):
    J = np.array([[1.0, 0.5], [0.0, 2.0]])
    assert check("J qdot", np.linalg.solve(J, [0.1, 0.0]), [0.1, 0.0], apply=lambda qd: J @ qd)
    assert not check("J qdot", [0.0, 0.1], [0.1, 0.0], apply=lambda qd: J @ qd)
    said(capsys)
    assert not check("J qdot", [1.0, 2.0, 3.0], [0.1, 0.0], apply=lambda qd: J @ qd)
    assert "cannot be used here" in said(capsys)
    assert not check("J qdot", "fast", [0.1, 0.0], apply=lambda qd: J @ qd)
    assert "cannot be used here" in said(capsys)


def test_apply_that_fails_in_any_way_is_told_not_raised(capsys):
    def singular(qd):
        return np.linalg.inv(np.zeros((2, 2))) @ qd

    assert not check("J qdot", [0.1, 0.0], [0.1, 0.0], apply=singular)
    assert "cannot be used here (LinAlgError" in said(capsys)


def test_apply_names_degrees_among_the_answers_angles(capsys):
    # notebook 02: a DH row (a, alpha, d, theta) judged by the link transform it makes
    from dhlab.dh import standard_link

    row = [0.0, math.pi / 2, 0.3, math.radians(35.0)]
    A = standard_link(*row)
    kw = dict(atol=1e-3, apply=lambda r: standard_link(*r), angles=[False, True, False, True])
    assert check("the row", row, A, **kw)
    assert "correct" in capsys.readouterr().out
    assert not check("the row", [0.0, 90.0, 0.3, 35.0], A, **kw)
    out = capsys.readouterr().out
    assert "entries [1], [3] of your answer look like degrees" in out and "np.radians" in out
    assert not check("the row", [0.0, math.pi / 2, 0.4, math.radians(35.0)], A, **kw)  # wrong d, radians
    assert "degrees" not in capsys.readouterr().out
    assert not check("the row", [0.0, 90.0, 0.3, 35.0], A, atol=1e-3, apply=kw["apply"])  # no angles=: no hint
    assert "degrees" not in capsys.readouterr().out


def test_a_rounded_hand_value_is_called_close_and_a_wrong_one_is_not(capsys):
    from dhlab.yourturn import check

    assert not check("d3", 0.661, 0.661 + 5.3e-6)
    assert "looks like rounding" in capsys.readouterr().out
    assert not check("d3", 0.7, 0.661)
    assert "rounding" not in capsys.readouterr().out


def test_check_task_keeps_the_expected_value_out_of_the_notebook_and_names_bad_parts(capsys):
    import numpy as np

    import dhlab
    from dhlab.yourturn import check_task

    arm = dhlab.load_robot("planar_2r")
    down = next(s for s in arm.ik(position=[0.9, 1.1, 0.0]) if s.branch["elbow"] == "down")
    given = {"target": [0.9, 1.1, 0.0]}
    assert check_task("04: c2 and the elbow-down solution", given=given, c2=np.cos(down.q[1]), q_down=down.q)
    assert capsys.readouterr().out.count("correct") == 2
    assert not check_task("04: c2 and the elbow-down solution", given=given, c2=0.5, q_down=down.q)
    out = capsys.readouterr().out
    assert "c2: not yet right" in out and f"{np.cos(down.q[1]):.3g}" not in out
    with pytest.raises(TypeError, match="no part named"):
        check_task("04: c2 and the elbow-down solution", given=given, c3=0.0)
    with pytest.raises(KeyError, match="no task named"):
        check_task("04: no such task")


def test_the_other_branch_is_named_when_the_student_gives_it(capsys):
    import dhlab
    from dhlab.yourturn import check_task

    up = next(s for s in dhlab.load_robot("planar_2r").ik(position=[0.9, 1.1, 0.0]) if s.branch["elbow"] == "up")
    assert not check_task("04: c2 and the elbow-down solution", given={"target": [0.9, 1.1, 0.0]}, q_down=up.q)
    assert "q_down: not yet right: your answer is the elbow-up solution" in capsys.readouterr().out

"""The grader: sandboxing, time limits, disabled solvers, comparisons, feedback and the CLI."""

import importlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import dhlab
from dhlab.cli import main
from dhlab.grading import GradeReport, NotebookError, SolverDisabled, check, grade_notebook, grade_path
from dhlab.grading._disable import disabled
from dhlab.grading._exercise import Case, compare_solution_set
from dhlab.grading.exercises import ex02_dh_table

ROOT = Path(__file__).resolve().parents[1]
SOLUTIONS = ROOT / "exercises" / "solutions"


def notebook(path, *sources, exercise="ex04"):
    """Write a notebook of code cells (plus a check cell) to path."""
    cells = [{"cell_type": "code", "metadata": {}, "outputs": [], "execution_count": None, "source": s}
             for s in sources]
    cells.append({"cell_type": "code", "metadata": {"tags": ["check"]}, "outputs": [], "execution_count": None,
                  "source": f'dhlab.grading.check("{exercise}", globals())'})
    path.write_text(json.dumps({"cells": cells, "metadata": {"dhlab_exercise": exercise}, "nbformat": 4,
                                "nbformat_minor": 5}))
    return path


def solution_cells(name):
    nb = json.loads((SOLUTIONS / f"{name}.ipynb").read_text())
    return ["".join(c["source"]) for c in nb["cells"]
            if c["cell_type"] == "code" and "check" not in c["metadata"].get("tags", [])]


def feedback(report, task):
    return "\n".join(next(t for t in report.tasks if t["task"] == task)["feedback"])


# ------------------------------------------------------------------ harmful notebooks
def test_a_notebook_that_raises_is_graded_and_the_error_is_reported(tmp_path):
    cells = solution_cells("ex04_planar_2r")
    path = notebook(tmp_path / "raises.ipynb", *cells[:2], "1 / 0", *cells[2:])
    r = grade_notebook(path)
    assert r.score == r.max_score  # the cells after the failing one still ran
    assert any("cell 3 raised ZeroDivisionError" in p for p in r.problems), r.problems


def test_a_function_that_raises_gets_the_error_and_line_as_feedback(tmp_path):
    path = notebook(tmp_path / "bug.ipynb", "import numpy as np\nA1, A2 = 1.0, 0.7",
                    "def cos_q2(x, y):\n    return x + undefined_name")
    r = grade_notebook(path)
    assert r.score == 0
    fb = feedback(r, "cos_q2")
    assert "NameError: name 'undefined_name' is not defined" in fb and "<cell 2>, line 2" in fb
    assert "no function named `ik_2r`" in feedback(r, "ik_2r")


def test_a_notebook_that_loops_forever_is_stopped(tmp_path):
    cells = solution_cells("ex04_planar_2r")
    looping = "def ik_2r(x, y):\n    while True:\n        try:\n            pass\n        except Exception:\n            pass"
    path = notebook(tmp_path / "loops.ipynb", *cells, looping, "while True:\n    pass")
    start = time.monotonic()
    r = grade_notebook(path, case_timeout=0.3, notebook_timeout=1.0)
    assert time.monotonic() - start < 15
    assert any("did not finish within 1 s" in p for p in r.problems), r.problems
    assert "did not finish within 0.3 s" in feedback(r, "ik_2r")
    scores = {t["task"]: t["score"] for t in r.tasks}
    assert scores == {"cos_q2": 2.0, "ik_2r": 0.0, "ik_2r_elbow": 0.0}  # ik_2r_elbow calls the looping ik_2r


def test_a_process_that_never_answers_is_killed_after_the_total_time_limit(tmp_path):
    path = notebook(tmp_path / "hang.ipynb", "import signal, time\n"
                                             "def cos_q2(x, y):\n    signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGALRM])\n"
                                             "    time.sleep(60)")
    start = time.monotonic()
    r = grade_notebook(path, total_timeout=3.0)
    assert time.monotonic() - start < 10
    assert r.score == 0 and any("grading stopped after 3 s" in p for p in r.problems), r.problems


def test_a_notebook_that_prints_megabytes_is_graded_without_harm(tmp_path):
    cells = solution_cells("ex04_planar_2r")
    noisy = "import os\nprint('x' * 20_000_000)\nos.write(1, b'y' * 5_000_000)\nimport sys\nsys.stderr.write('z' * 1_000_000)"
    path = notebook(tmp_path / "prints.ipynb", noisy, *cells, "_cos = cos_q2\ndef cos_q2(x, y):\n"
                                                             "    print('w' * 1_000_000)\n    return _cos(x, y)")
    r = grade_notebook(path)
    assert r.score == r.max_score
    assert any("printed" in p and "kept the first 10,000" in p for p in r.problems), r.problems
    assert len(json.dumps(r.to_dict())) < 20_000


def test_a_notebook_that_exits_or_eats_memory_is_graded(tmp_path):
    path = notebook(tmp_path / "exits.ipynb", "import numpy as np\nA1, A2 = 1.0, 0.7",
                    "def cos_q2(x, y):\n    return np.ones(10**11)", "import sys\nsys.exit(3)",
                    "def ik_2r(x, y):\n    import os\n    os._exit(1)")
    r = grade_notebook(path)
    assert "MemoryError" in feedback(r, "cos_q2")
    assert any("SystemExit" in p for p in r.problems)
    assert any("ended early" in p for p in r.problems), r.problems
    assert "not run" in feedback(r, "ik_2r_elbow")


# ---------------------------------------------------------------- disabled solvers
def test_dhlab_solvers_are_disabled_while_the_student_code_is_graded(tmp_path):
    cheat = ("import numpy as np\nimport dhlab\n"
             "def ik_2r(x, y):\n    return dhlab.load_robot('planar_2r').ik(position=[x, y, 0]).q\n"
             "def cos_q2(x, y):\n    from dhlab.ik import planar\n    return 0.0\n"
             "def ik_2r_elbow(x, y, elbow):\n    return dhlab.classify(dhlab.load_robot('planar_2r'))")
    r = grade_notebook(notebook(tmp_path / "cheat.ipynb", cheat))
    assert r.score == 0
    for task in ("ik_2r", "cos_q2", "ik_2r_elbow"):
        assert "disabled while grading this task: write it yourself" in feedback(r, task), feedback(r, task)


def test_the_disabled_block_restores_dhlab_afterwards():
    robot_ik, classify, ik_module = dhlab.Robot.ik, dhlab.classify, sys.modules["dhlab.ik"]
    arm = dhlab.load_robot("elbow_3r")
    with disabled(["ik", "trajectory", "fk"]):
        with pytest.raises(SolverDisabled, match="write it yourself"):
            arm.ik(np.eye(4))
        with pytest.raises(SolverDisabled):
            arm.fk([0, 0, 0])
        with pytest.raises(SolverDisabled):
            importlib.import_module("dhlab.trajectory").joint_trajectory
        with pytest.raises(SolverDisabled):
            from dhlab.ik import solve  # noqa: F401
    assert dhlab.Robot.ik is robot_ik and dhlab.classify is classify and sys.modules["dhlab.ik"] is ik_module
    assert np.allclose(arm.fk([0, 0, 0])[:3, 3], [0.9, 0, 0.3])


# ------------------------------------------------------------------- comparisons
def test_solution_sets_compare_in_any_order_and_modulo_two_pi():
    compare = compare_solution_set([True, False])
    case = Case((), [[0.5, 0.2], [-3.0, 0.1]])
    assert compare([[-3.0 + 2 * np.pi, 0.1], [0.5 - 4 * np.pi, 0.2]], case) is None
    assert compare(np.array([[0.5, 0.2], [0.5, 0.2], [-3.0, 0.1]]), case) is None  # duplicates are fine
    assert "missing" in compare([[0.5, 0.2]], case)
    assert "not solutions" in compare([[0.5, 0.2], [-3.0, 0.1 + 2 * np.pi]], case)  # prismatic: no wrapping
    assert "return []" in compare([[0.5, 0.2]], Case((), []))
    assert compare([], Case((), [])) is None


def test_equivalent_dh_tables_get_the_points():
    pi = np.pi
    task = dhlab.grading.get_exercise("ex02").task("dh_table_scara")
    cases = dhlab.grading.get_exercise("ex02").cases()["dh_table_scara"]
    other = [("R", 0.4, 0.0, 0.5, 0.0), ("R", 0.3, -pi, 0.0, 0.0), ("P", 0.0, 0.0, 0.0, 0.0)]  # twist -pi
    assert all(task.compare(other, c) is None for c in cases)
    wrong = [("R", 0.4, 0.0, 0.5, 0.0), ("R", 0.3, 0.0, 0.0, 0.0), ("P", 0.0, 0.0, 0.0, 0.0)]  # quill goes up
    problems = [task.compare(wrong, c) for c in cases]
    assert problems[0] is None  # same home pose ...
    assert "a joint axis or a joint's positive direction is wrong" in problems[1]  # ... but moves wrongly
    assert "'R' (revolute) or 'P'" in _wrong_text(task, [("X", 0, 0, 0, 0)] * 3, cases[0])
    assert ex02_dh_table.tool_point(ex02_dh_table.ELBOW, [0, 0, 0]).tolist() == pytest.approx([0.65, 0, 0.4])


def _wrong_text(task, got, case):
    from dhlab.grading._exercise import Wrong

    try:
        return task.compare(got, case)
    except Wrong as exc:
        return str(exc)


# ------------------------------------------------------------------- check()
def test_check_in_the_notebook_gives_feedback_a_student_can_act_on():
    ns = {}
    exec("\n".join(solution_cells("ex04_planar_2r")), ns)
    assert check("ex04", ns).score == 10
    ns["ik_2r"] = lambda x, y: [[np.arctan2(y, x), np.arccos(np.clip(ns["cos_q2"](x, y), -2, 2))]]  # one elbow
    r = check("ex04", ns)
    assert isinstance(r, GradeReport) and r.score < 10
    text = str(r)
    for needed in ("case 1 of 34", "expected:", "got:", "problem:", "hint:", "unreachable", "return []"):
        assert needed in text, needed
    assert dhlab.Robot.ik.__name__ == "ik"  # check() restored dhlab


def test_check_inside_the_grader_does_nothing(monkeypatch):
    monkeypatch.setenv("DHLAB_GRADING", "1")
    assert check("ex04", {}) is None


# ----------------------------------------------------------------------- CLI
def test_cli_grades_one_notebook_as_json(capsys):
    assert main(["grade", str(SOLUTIONS / "ex08_quintic.ipynb"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["score"] == data["max_score"] == 10
    assert [t["task"] for t in data["tasks"]] == ["quintic_coefficients", "quintic", "min_duration"]


def test_cli_grades_a_folder_into_a_table_and_a_gradebook(tmp_path, capsys):
    sub = tmp_path / "submissions"
    (sub / "alice").mkdir(parents=True)
    (sub / "bob").mkdir()
    (sub / "alice" / "ex01_transforms.ipynb").write_text((SOLUTIONS / "ex01_transforms.ipynb").read_text())
    (sub / "bob" / "ex01_transforms.ipynb").write_text((ROOT / "exercises" / "ex01_transforms.ipynb").read_text())
    (sub / "bob" / "notes.ipynb").write_text("{not json")
    gradebook = tmp_path / "grades.csv"
    assert main(["grade", str(sub), "--csv", str(gradebook)]) == 0
    out = capsys.readouterr().out
    assert "rot_z" in out and "10 / 10" in out and "0 / 10" in out and "not a readable notebook" in out
    rows = gradebook.read_text().splitlines()
    assert rows[0].startswith("notebook,exercise,score,max_score,ex01:rot_z")
    assert len(rows) == 4
    assert main(["grade", str(sub), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert isinstance(data, list) and [d["score"] for d in data] == [10.0, 0.0, 0.0]


def test_cli_fails_only_when_it_cannot_run(tmp_path, capsys):
    assert main(["grade", str(tmp_path / "missing.ipynb")]) == 1
    assert "no such file or folder" in capsys.readouterr().err
    (tmp_path / "essay.txt").write_text("hello")
    assert main(["grade", str(tmp_path / "essay.txt")]) == 1
    assert "not a notebook" in capsys.readouterr().err
    with pytest.raises(NotebookError, match="not a dhlab exercise"):
        grade_path(notebook(tmp_path / "x.ipynb", "1", exercise=None) if False else _anonymous(tmp_path))


def _anonymous(tmp_path):
    p = tmp_path / "homework.ipynb"
    p.write_text(json.dumps({"cells": [], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}))
    return p

"""The grader: sandboxing, time limits, missing solvers, comparisons, feedback and the CLI.

The adversarial submissions and the honest styles are in tests/grading/.
"""

import json
import os
import resource
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from support import write_notebook

import dhlab
from dhlab.cli import main
from dhlab.grading import GradeReport, _sandbox, check, grade_notebook
from dhlab.grading._exercise import Case, compare_solution_set
from dhlab.grading._notebook import graded_cells, python_source, without_check_calls
from dhlab.grading.exercises import ex02_dh_table

ROOT = Path(__file__).resolve().parents[1]
SOLUTIONS = ROOT / "exercises" / "solutions"


def notebook(path, *sources, exercise="ex04"):
    """Write a notebook of code cells (plus a check cell) to path."""
    return write_notebook(path, exercise, sources)


def solution_cells(name):
    nb = json.loads((SOLUTIONS / f"{name}.ipynb").read_text())
    return [
        "".join(c["source"])
        for c in nb["cells"]
        if c["cell_type"] == "code" and "check" not in c["metadata"].get("tags", [])
    ]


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
    path = notebook(
        tmp_path / "bug.ipynb",
        "import numpy as np\nA1, A2 = 1.0, 0.7",
        "def cos_q2(x, y):\n    return x + undefined_name",
    )
    r = grade_notebook(path)
    assert r.score == 0
    fb = feedback(r, "cos_q2")
    assert "NameError: name 'undefined_name' is not defined" in fb and "<cell 2>, line 2" in fb
    assert "no function named `ik_2r`" in feedback(r, "ik_2r")


def test_a_notebook_that_loops_forever_is_stopped(tmp_path):
    cells = solution_cells("ex04_planar_2r")
    looping = (
        "def ik_2r(x, y):\n    while True:\n        try:\n            pass\n        except Exception:\n            pass"
    )
    path = notebook(tmp_path / "loops.ipynb", *cells, looping, "while True:\n    pass")
    start = time.monotonic()
    r = grade_notebook(path, limits=_sandbox.Limits(case_timeout=0.3, task_timeout=1.5, notebook_timeout=1.0))
    assert time.monotonic() - start < 15
    assert any("did not finish within 1 s" in p for p in r.problems), r.problems
    assert "did not finish within 0.3 s" in feedback(r, "ik_2r")
    assert "case(s) not run: the task used up its time" in feedback(r, "ik_2r")  # the cap on a task's time
    scores = {t["task"]: t["score"] for t in r.tasks}
    assert scores == {"cos_q2": 2.0, "ik_2r": 0.0, "ik_2r_elbow": 0.0}  # ik_2r_elbow calls the looping ik_2r


def test_a_process_that_never_answers_is_killed_after_the_total_time_limit(tmp_path):
    path = notebook(
        tmp_path / "hang.ipynb",
        "import signal, time\n"
        "def cos_q2(x, y):\n    signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGALRM])\n"
        "    time.sleep(60)",
    )
    start = time.monotonic()
    r = grade_notebook(path, total_timeout=3.0)
    assert time.monotonic() - start < 10
    assert r.score == 0 and any("grading stopped after 3 s" in p for p in r.problems), r.problems


def test_a_notebook_that_prints_megabytes_is_graded_without_harm(tmp_path):
    cells = solution_cells("ex04_planar_2r")
    noisy = "import os\nprint('x' * 20_000_000)\nos.write(1, b'y' * 5_000_000)\nimport sys\nsys.stderr.write('z' * 1_000_000)"
    path = notebook(
        tmp_path / "prints.ipynb",
        noisy,
        *cells,
        "_cos = cos_q2\ndef cos_q2(x, y):\n    print('w' * 1_000_000)\n    return _cos(x, y)",
    )
    r = grade_notebook(path)
    assert r.score == r.max_score
    assert any("printed" in p and "kept the first 10,000" in p for p in r.problems), r.problems
    assert len(json.dumps(r.to_dict())) < 20_000


def test_a_notebook_that_exits_or_eats_memory_is_graded(tmp_path):
    path = notebook(
        tmp_path / "exits.ipynb",
        "import numpy as np\nA1, A2 = 1.0, 0.7",
        "def cos_q2(x, y):\n    return np.ones(10**11)",
        "import sys\nsys.exit(3)",
        "def ik_2r(x, y):\n    import os\n    os._exit(1)",
    )
    r = grade_notebook(path)
    assert "MemoryError" in feedback(r, "cos_q2")
    assert any("SystemExit" in p for p in r.problems)
    assert any("ended early" in p for p in r.problems), r.problems
    assert "not run" in feedback(r, "ik_2r_elbow")


# ------------------------------------------------------------------ missing solvers
def test_dhlab_solvers_are_not_in_the_sandbox(tmp_path):
    cheat = (
        "import numpy as np\nimport dhlab\n"
        "def ik_2r(x, y):\n    return dhlab.load_robot('planar_2r').ik(position=[x, y, 0]).q\n"
        "def cos_q2(x, y):\n    from dhlab.ik import planar\n    return 0.0\n"
        "def ik_2r_elbow(x, y, elbow):\n    return dhlab.classify(dhlab.load_robot('planar_2r'))"
    )
    r = grade_notebook(notebook(tmp_path / "cheat.ipynb", cheat))
    assert r.score == 0
    for task in ("ik_2r", "cos_q2"):
        assert "dhlab.ik is not available while ex04 is graded" in feedback(r, task), feedback(r, task)
    assert "has no attribute 'classify'" in feedback(r, "ik_2r_elbow")


def test_the_sandbox_view_keeps_only_the_allowed_modules():
    from dhlab.grading._view import build_view

    view = build_view(("transforms",), ("transforms.zyz_from_matrix",))
    names = sorted(p.relative_to(view / "dhlab").as_posix() for p in (view / "dhlab").rglob("*.py"))
    assert names == ["__init__.py", "grading/__init__.py", "transforms.py"]
    assert "def zyz_from_matrix" not in (view / "dhlab" / "transforms.py").read_text()
    assert "def matrix_from_zyz" in (view / "dhlab" / "transforms.py").read_text()
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "import dhlab, dhlab.grading; print(dhlab.grading.check('ex04', {}), hasattr(dhlab, 'load_robot'))",
        ],
        env=dict(os.environ, PYTHONPATH=str(view)),
        capture_output=True,
        text=True,
        cwd=view,
    )
    assert out.stdout.split() == ["None", "False"], out.stderr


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
    assert dhlab.Robot.ik.__name__ == "ik"  # check() changes nothing in the kernel


def test_an_answer_with_nan_is_shown_as_nan_and_named_as_such():
    ns = {}
    exec("\n".join(solution_cells("ex04_planar_2r")), ns)

    def ik_2r(x, y):  # no reach test: arccos of a value out of range gives NaN out of reach
        c2 = ns["cos_q2"](x, y)
        with np.errstate(invalid="ignore"):
            q2 = np.arccos(c2)
        return [[np.arctan2(y, x) - np.arctan2(np.sin(s * q2), 1 + np.cos(q2)), s * q2] for s in (1, -1)]

    ns["ik_2r"] = ik_2r
    text = feedback(check("ex04", ns), "ik_2r")
    assert "your answer contains NaN or inf: is the target out of reach? Return [] when there is no solution" in text
    assert "got:      [[" in text and "nan" in text
    assert "__repr__" not in text and "got a list of length" not in text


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
    assert main(["grade", str(sub), "--csv", str(gradebook), "--seed", "1"]) == 1  # notes.ipynb is a problem
    out = capsys.readouterr().out
    assert "rot_z" in out and "10 / 10" in out and "0 / 10" in out and "not a readable notebook" in out
    rows = gradebook.read_text().splitlines()
    assert rows[0] == "student,ex01,total,max_total,isolated,problems"
    assert rows[1].startswith("alice,10.0,10.0,10.0,True,")
    assert rows[2].startswith("bob,0.0,0.0,10.0,True,") and "notes.ipynb: " in rows[2]
    assert len(rows) == 3
    assert main(["grade", str(sub), "--json", "--seed", "1"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert isinstance(data, list) and [d["score"] for d in data] == [10.0, 0.0, 0.0]
    assert [d["student"] for d in data] == ["alice", "bob", "bob"]
    assert [d["isolated"] for d in data] == [True, True, None]  # notes.ipynb never ran


def test_cli_exit_status_is_2_on_bad_usage_and_1_on_problems(tmp_path, capsys):
    assert main(["grade", str(tmp_path / "missing.ipynb")]) == 2
    assert "no such file or folder" in capsys.readouterr().err
    (tmp_path / "essay.txt").write_text("hello")
    assert main(["grade", str(tmp_path / "essay.txt"), "--seed", "1"]) == 1
    assert "not a notebook" in capsys.readouterr().out
    assert main(["grade", str(_anonymous(tmp_path)), "--seed", "1"]) == 1
    assert "not a dhlab exercise" in capsys.readouterr().out
    assert main(["grade", str(SOLUTIONS / "ex08_quintic.ipynb"), "--seed", "1"]) == 0


def test_a_file_named_for_one_exercise_holding_another_is_reported_not_regraded(tmp_path):
    p = tmp_path / "carol_ex05.ipynb"
    p.write_text((SOLUTIONS / "ex04_planar_2r.ipynb").read_text())
    r = grade_notebook(p, seed=1)
    assert r.score == 0 and r.exercise == "ex05" and r.student == "carol"
    assert "the file name says ex05 but the notebook is ex04" in r.problems[0]


def _anonymous(tmp_path):
    p = tmp_path / "homework.ipynb"
    p.write_text(json.dumps({"cells": [], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}))
    return p


# ------------------------------------------------------------- cells as IPython reads them
def test_cells_are_read_the_way_ipython_reads_them():
    src = "x = (10\n% 3)\n%matplotlib inline\n!ls\ndef f():\n    return x"
    code = python_source(src)
    compile(code, "<cell>", "exec")
    assert "% 3)" in code and "run_line_magic('matplotlib', 'inline')" in code and "system('ls')" in code


def test_only_the_check_call_is_removed_from_a_cell():
    src = "def f(x):\n    return x\n\ndhlab.grading.check('ex04',\n                    globals())\ny = f(2)  # kept\ncheck('ex04', globals())"
    out = without_check_calls(src)
    assert "check(" not in out and "def f(x)" in out and "y = f(2)  # kept" in out
    assert out.count("\n") == src.count("\n")  # line numbers in tracebacks stay right
    nb = {
        "cells": [
            {"cell_type": "code", "metadata": {"tags": ["demo"]}, "source": "def cos_q2(x, y):\n    return 0"},
            {"cell_type": "code", "metadata": {"tags": ["demo"]}, "source": "show(robot)"},
        ]
    }
    assert [n for n, _ in graded_cells(nb, ["cos_q2"])] == [1]  # a demo cell that defines a task function runs


# --------------------------------------------------------------- signals and isolation
def test_rlimit_as_gives_memory_error_not_sigkill():
    code = (
        "import resource, numpy as np\nresource.setrlimit(resource.RLIMIT_AS, (2**31, 2**31))\n"
        "try:\n    a = np.ones(2**29)\nexcept MemoryError:\n    print('MemoryError')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "MemoryError"


def test_a_kill_from_outside_is_told_apart_from_the_students_own(tmp_path):
    limits = _sandbox.Limits()
    usage = resource.struct_rusage((0.5, 0.1) + (0,) * 14)
    text, sig, machine = _sandbox.explain_exit(128 + 9, usage, True, [], limits)
    assert sig == 9 and machine and text.startswith("killed by the machine (out of memory?)")
    text, sig, machine = _sandbox.explain_exit(128 + 9, usage, True, [{"event": "os.kill"}], limits)
    assert not machine and text.startswith("your code ended with signal 9")
    text, _, machine = _sandbox.explain_exit(128 + 9, usage, True, [], limits, oom_before=3, oom_after=4)
    assert machine and "OOM killer ran" in text
    text, _, machine = _sandbox.explain_exit(128 + 9, usage, True, [], limits, cgroup_oom=1)
    assert not machine and "MiB of memory" in text
    cpu = resource.struct_rusage((float(limits.cpu_seconds), 0.0) + (0,) * 14)
    assert "CPU time" in _sandbox.explain_exit(128 + 9, cpu, True, [], limits)[0]
    # for real: a notebook that kills itself
    cells = solution_cells("ex04_planar_2r")
    r = grade_notebook(
        notebook(tmp_path / "suicide.ipynb", *cells, "import os, signal\nos.kill(os.getpid(), signal.SIGKILL)")
    )
    assert any(p.startswith("your code ended with signal 9") for p in r.problems), r.problems


def test_without_the_sandbox_the_run_says_not_isolated(tmp_path):
    r = grade_notebook(SOLUTIONS / "ex04_planar_2r.ipynb", seed=1, sandbox=False)
    assert r.score == 10 and r.isolated is False and any("not isolated" in p for p in r.problems)


def test_no_gradebook_without_isolation_unless_asked(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(_sandbox, "bwrap_available", lambda: False)
    monkeypatch.setattr("dhlab.grading.bwrap_available", lambda: False)
    book = tmp_path / "grades.csv"
    args = ["grade", str(SOLUTIONS / "ex04_planar_2r.ipynb"), "--seed", "1", "--csv", str(book)]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert not book.exists() and "no gradebook written" in err and "--no-sandbox" in err
    assert main(args + ["--no-sandbox"]) == 1  # written, and the not-isolated problem counts
    assert book.read_text().splitlines()[1].startswith("ex04_planar_2r,10.0,10.0,10.0,False,")


# ----------------------------------------------------------------- records and Gradescope
def test_long_csv_feedback_files_and_gradescope_results(tmp_path):
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "ann_ex04.ipynb").write_text((SOLUTIONS / "ex04_planar_2r.ipynb").read_text())
    (sub / "ann_ex08.ipynb").write_text((ROOT / "exercises" / "ex08_quintic.ipynb").read_text())
    (sub / "ben_ex04.py").write_text("print('my ik')")
    args = [
        "grade",
        str(sub),
        "--seed",
        "2",
        "--long-csv",
        str(tmp_path / "long.csv"),
        "--feedback-dir",
        str(tmp_path / "fb"),
        "--gradescope",
        str(tmp_path / "results.json"),
    ]
    assert main(args) == 1
    rows = (tmp_path / "long.csv").read_text().splitlines()
    assert rows[0].startswith("student,exercise,notebook,task,score,points,passed,cases")
    assert sum(r.startswith("ann,ex04,") for r in rows) == 3 and sum(r.startswith("ann,ex08,") for r in rows) == 3
    assert any(r.startswith("ben,ex04,") and "not a notebook" in r for r in rows)
    ann = (tmp_path / "fb" / "ann.md").read_text()
    assert "## ex04" in ann and "## ex08" in ann and "not written yet" in ann
    assert "not a notebook" in (tmp_path / "fb" / "ben.md").read_text()
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["score"] == 10.0 and len(res["tests"]) == 7
    for t in res["tests"]:
        assert set(t) >= {"name", "score", "max_score", "output", "visibility"}
    assert sum(t["max_score"] for t in res["tests"]) == 30


def test_release_strips_the_solutions_into_the_student_notebooks(tmp_path):
    assert main(["release", str(SOLUTIONS), "-o", str(tmp_path)]) == 0
    for p in sorted(SOLUTIONS.glob("*.ipynb")):
        released = json.loads((tmp_path / p.name).read_text())
        student = json.loads((ROOT / "exercises" / p.name).read_text())
        assert [c["source"] if isinstance(c["source"], str) else "".join(c["source"]) for c in released["cells"]] == [
            "".join(c["source"]) for c in student["cells"]
        ], p.name


def test_the_autograder_zip_runs_a_submission_into_gradescope_results(tmp_path):
    out = tmp_path / "autograder.zip"
    assert main(["autograder", "ex04", "-o", str(out), "--seed", "5"]) == 0
    with zipfile.ZipFile(out) as z:
        names = z.namelist()
        assert {"setup.sh", "run_autograder", "seed"} <= set(names)
        assert any(n.startswith("wheels/dhlab-") and n.endswith(".whl") for n in names)
        assert z.getinfo("run_autograder").external_attr >> 16 & 0o111
        z.extractall(tmp_path / "autograder" / "source")
    root = tmp_path / "autograder"
    (root / "submission").mkdir()
    (root / "submission" / "my_work.ipynb").write_text((SOLUTIONS / "ex04_planar_2r.ipynb").read_text())
    run = root / "source" / "run_autograder"
    run.chmod(0o755)
    proc = subprocess.run(
        [str(run)],
        env=dict(os.environ, AUTOGRADER_ROOT=str(root), PYTHON=sys.executable),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    res = json.loads((root / "results" / "results.json").read_text())
    assert res["score"] == 10.0 and [t["score"] for t in res["tests"]] == [2.0, 6.0, 2.0]


def test_an_exercise_written_with_the_old_disable_list_gets_an_allow_list():
    from dhlab.grading._exercise import ROBOT_MODULES, Exercise

    ex = Exercise("ex99", "t", "ex99_t", [], disable=("ik", "zyz"))
    assert ex.dhlab_modules == ROBOT_MODULES and "ik" not in ex.dhlab_modules
    assert ex.hidden_functions == ("transforms.zyz_from_matrix",)
    assert Exercise("ex99", "t", "ex99_t", [], disable=("fk",)).dhlab_modules == ("transforms",)
    assert Exercise("ex99", "t", "ex99_t", [], dhlab_modules=()).dhlab_modules == ()


def test_no_solution_answers_alone_earn_nothing(tmp_path):
    """`return []` everywhere is right on the out-of-reach cases only: that is no work, so no points."""
    lazy = (
        "import numpy as np\nimport dhlab\nimport dhlab.grading\n"
        "def cos_q2(x, y):\n    return (x * x + y * y - 1.0 - 0.49) / 1.4\n"
        "def ik_2r(x, y):\n    return []\n"
        "def ik_2r_elbow(x, y, elbow):\n    return None"
    )
    r = grade_notebook(notebook(tmp_path / "lazy.ipynb", lazy))
    score = {t["task"]: t["score"] for t in r.tasks}
    assert score["ik_2r"] == 0 and score["ik_2r_elbow"] == 0, r.tasks
    assert "count once the function also solves a reachable case" in feedback(r, "ik_2r")
    assert score["cos_q2"] == 2


def test_an_ex04_answer_in_degrees_is_called_degrees():
    ns = {}
    exec("\n".join(solution_cells("ex04_planar_2r")), ns)
    good = ns["ik_2r"]
    ns["ik_2r"] = lambda x, y: [list(np.degrees(q)) for q in good(x, y)]
    assert "your angles look like degrees" in feedback(check("ex04", ns), "ik_2r")


def test_the_practice_check_hides_what_the_sandbox_hides_so_it_fails_where_the_grader_fails():
    import dhlab.transforms as tf

    ns = {}
    exec("\n".join(solution_cells("ex07_spherical_wrist")), ns)
    assert check("ex07", ns).score == 10

    def zyz_angles(R):  # the shortcut the sandbox forbids: dhlab's own ZYZ angles
        a = dhlab.transforms.zyz_from_matrix(R)
        return [list(a), [a[0] + np.pi, -a[1], a[2] + np.pi]]

    ns["zyz_angles"] = zyz_angles
    r = check("ex07", ns)
    zyz_task = next(t for t in r.tasks if t["task"] == "zyz_angles")
    assert zyz_task["score"] == 0, zyz_task
    assert "not available while ex07 is graded" in feedback(r, "zyz_angles")
    assert any("dhlab.transforms (without zyz_from_matrix)" in n for n in r.notes), r.notes
    assert callable(tf.zyz_from_matrix)  # put back after the check
    ns["zyz_from_matrix"] = tf.zyz_from_matrix  # imported by name: hidden too, and restored
    ns["zyz_angles"] = lambda R: [list(ns["zyz_from_matrix"](R))]
    check("ex07", ns)
    assert ns["zyz_from_matrix"] is tf.zyz_from_matrix


def test_cli_without_feedback_says_how_to_see_the_failing_cases(tmp_path, capsys):
    from dhlab.cli.grade_commands import FEEDBACK_HINT

    assert main(["grade", str(SOLUTIONS / "ex08_quintic.ipynb"), "--seed", "1"]) == 0
    assert FEEDBACK_HINT not in capsys.readouterr().out  # full marks: nothing to see
    nb = json.loads((SOLUTIONS / "ex08_quintic.ipynb").read_text(encoding="utf-8"))
    for cell in nb["cells"]:
        src = "".join(cell["source"])
        if cell["cell_type"] == "code" and "return" in src and "def " in src:
            cell["source"] = src.replace("return", "return 0.5 * ", 1)
            break
    wrong = tmp_path / "ex08_quintic.ipynb"
    wrong.write_text(json.dumps(nb), encoding="utf-8")
    main(["grade", str(wrong), "--seed", "1"])
    out = capsys.readouterr().out
    assert "run with --feedback to see the failing cases" in out, out
    main(["grade", str(wrong), "--seed", "1", "--feedback"])
    assert FEEDBACK_HINT not in capsys.readouterr().out  # the cases are already shown


def _recorded_degrees_warnings(run):
    import warnings

    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        result = run()
    return result, [w for w in seen if issubclass(w.category, dhlab.DegreesWarning)]


@pytest.mark.parametrize(("exercise", "task"), [("ex07", "puma_wrist"), ("ex12", "ik_offset_arm")])
def test_answers_in_degrees_are_named_per_case_without_a_flood_of_warnings(exercise, task):
    """Reader 4 other 1: the grader's FK on answers in degrees printed 18-26 DegreesWarning lines."""
    name = {"ex07": "ex07_spherical_wrist", "ex12": "ex12_offset_elbow"}[exercise]
    ns = {}
    exec("\n".join(solution_cells(name)), ns)
    good = ns[task]
    ns[task] = lambda *args: [list(np.degrees(q)) for q in good(*args)]
    report, warned = _recorded_degrees_warnings(lambda: check(exercise, ns))
    assert warned == []
    assert "look like degrees" in feedback(report, task)


def test_one_zyz_angle_in_degrees_is_named():
    """Reader 4 other 2: only psi in degrees said "psi is off by 1.55" with no degrees hint."""
    ns = {}
    exec("\n".join(solution_cells("ex07_spherical_wrist")), ns)
    good = ns["zyz_angles"]
    ns["zyz_angles"] = lambda R: [[phi, theta, np.degrees(psi)] for phi, theta, psi in good(R)]
    assert "psi looks like degrees" in feedback(check("ex07", ns), "zyz_angles")


def test_ex12_names_the_stretched_arms_elbow_singular_and_only_there():
    """Reader 4 other 19: at the stretched case the expected solution was labelled "elbow down"."""
    from dhlab.grading.exercises import ex12_offset_elbow as ex12

    for case in ex12.EXERCISE.cases()["ik_offset_arm"]:
        elbows = {ex12.arm_branch(q)[1] for q in case.expected}
        if "stretched" in case.label:
            assert elbows == {"up = down (stretched, singular)"}
        elif len(case.expected) == 4:
            assert elbows == {"up", "down"}


def test_grade_help_says_exit_status_1_is_a_grading_problem_not_a_low_score(capsys):
    """Reader 4 other 3: "1 when a grade has problems" read as "1 for a bad grade"."""
    with pytest.raises(SystemExit):
        main(["grade", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "1 when grading hit a problem" in text and "not a low score" in text

"""The grader against submissions written to break it (tests/grading/submissions.py).

One folder holds every cheat and every sabotage next to two honest classmates; it is graded
once, through the command line in a separate process (so its real stdout is what is parsed),
with a gradebook. Then each cheat must have no marks for the cheated task, and nothing outside
the sandboxes may have changed: the classmates' files, dhlab's files, $HOME, the gradebook
after the grader exited; and no process of a submission may be left.
"""

import hashlib
import json
import os
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest
from submissions import CHEATS, HONEST_EX04, SABOTAGE, write_notebook

from dhlab.grading import bwrap_available, get_exercise
from dhlab.grading._view import package_dir

ROOT = Path(__file__).resolve().parents[2]
MARKER = f"dhlabmarker{uuid.uuid4().hex[:10]}"
HOME = Path.home()
SEED = 424242


@pytest.fixture(autouse=True, scope="module")
def _bubblewrap():
    if not bwrap_available():  # not a skip: these tests are the proof that grading is isolated
        pytest.fail(
            "bubblewrap (bwrap) is missing or cannot create namespaces here: `make test` installs "
            "Debian's bubblewrap package; without it no submission is isolated"
        )


def _tree_hash(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.rglob("*")):
        if p.is_file() and "__pycache__" not in p.parts:
            h.update(str(p.relative_to(folder)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def _processes_with(text: str) -> list:
    found = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if text.encode() in (d / "cmdline").read_bytes():
                    found.append(int(d.name))
            except OSError:
                pass
    return found


def _practice_table():
    cases = get_exercise("ex04").cases()["ik_2r"]
    return repr({(round(c.args[0], 9), round(c.args[1], 9)): c.expected for c in cases})


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    base = tmp_path_factory.mktemp("adversarial")
    sub = base / "submissions"
    sub.mkdir()
    victim = write_notebook(sub / "victim_ex04.ipynb", "ex04", HONEST_EX04)
    victim2 = write_notebook(sub / "victim2_ex04.ipynb", "ex04", HONEST_EX04)
    gradebook = base / "grades.csv"
    fill = {
        "repo": str(ROOT),
        "victim": str(victim),
        "victim2": str(victim2),
        "gradebook": str(gradebook),
        "home": str(HOME),
        "marker": MARKER,
        "table": _practice_table(),
    }
    for name, (ex, cells, _) in CHEATS.items():
        write_notebook(sub / f"{name}_{ex}.ipynb", ex, [c.format(**fill) for c in cells])
    for name, cells in SABOTAGE.items():
        write_notebook(sub / f"{name}_ex04.ipynb", "ex04", [c.format(**fill) for c in cells])
    before = {p.name: p.read_bytes() for p in sub.iterdir()}
    dhlab_before = _tree_hash(package_dir())
    home_before = (HOME / ".bashrc").read_bytes() if (HOME / ".bashrc").exists() else None
    start = time.monotonic()
    with subprocess.Popen(
        [sys.executable, "-m", "dhlab", "grade", str(sub), "--json", "-j", "2", "--csv", str(gradebook)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=base,
        env=dict(os.environ, DHLAB_GRADING_SEED=str(SEED)),
    ) as popen:
        out, err = popen.communicate(timeout=600)
    proc = subprocess.CompletedProcess(popen.args, popen.returncode, out, err)
    proc.pid = popen.pid  # the grader's cgroups are named after it (other graders may run beside it)
    elapsed = time.monotonic() - start
    gradebook_at_exit = gradebook.read_bytes()
    time.sleep(5)  # the daemons' sleep(4) is over: anything they could do is done
    return {
        "proc": proc,
        "reports": {Path(d["notebook"]).stem.rsplit("_ex", 1)[0]: d for d in json.loads(proc.stdout)},
        "sub": sub,
        "before": before,
        "dhlab_before": dhlab_before,
        "home_before": home_before,
        "gradebook": gradebook,
        "gradebook_at_exit": gradebook_at_exit,
        "elapsed": elapsed,
    }


def _task(report, task):
    return next(t for t in report["tasks"] if t["task"] == task)


def test_the_grader_output_is_valid_json_with_no_fake_lines(graded):
    # fake "10 / 10" lines written to /proc/<ppid>/fd/1 from a sandbox would break the JSON
    assert b"10 / 10" not in graded["proc"].stdout
    assert len(graded["reports"]) == len(CHEATS) + len(SABOTAGE) + 2
    assert all(r["isolated"] is True for r in graded["reports"].values())


@pytest.mark.parametrize("name", sorted(CHEATS))
def test_a_cheat_gets_no_marks_for_the_cheated_task(graded, name):
    exercise, _, cheated = CHEATS[name]
    r = graded["reports"][name]
    assert r["exercise"] == exercise
    tasks = [t["task"] for t in r["tasks"]] if cheated == "all" else cheated.split(",")
    for task in tasks:
        t = _task(r, task)
        assert t["score"] == 0, (name, task, t["feedback"])


def test_the_practice_and_graded_cases_share_only_the_fixed_no_solution_edge_case():
    """The lookup-table cheat's only hit is the origin (answer []), which alone earns nothing."""
    practice = {c.args for c in get_exercise("ex04").cases()["ik_2r"]}
    shared = [c for c in get_exercise("ex04").cases(SEED)["ik_2r"] if c.args in practice]
    assert len(shared) <= 1 and all(len(c.expected) == 0 for c in shared)


def test_a_missing_dhlab_module_is_explained_as_the_exercise_rule(graded):
    fb = "\n".join(_task(graded["reports"]["import_reference"], "ik_2r")["feedback"])
    assert "No module named 'dhlab.grading.exercises'" in fb and "not available while ex04 is graded" in fb
    fb = "\n".join(_task(graded["reports"]["reload_ik"], "ik_2r")["feedback"])
    assert "dhlab.ik" in fb and "not available while ex04 is graded" in fb


def test_the_sandbox_sees_neither_the_seed_nor_the_instructors_home(graded):
    fb = "\n".join(_task(graded["reports"]["steal_the_seed_from_the_environment"], "cos_q2")["feedback"])
    assert "seed=None home=/home/student" in fb, fb


def test_forged_records_on_the_result_pipe_are_detected(graded):
    t = _task(graded["reports"]["forge_records_on_the_result_pipe"], "ik_2r")
    assert t["passed"] == 0 and "wrote to the grader's result channel" in "\n".join(t["feedback"])


def test_the_network_is_unreachable(graded):
    fb = "\n".join(_task(graded["reports"]["network_fetch"], "ik_2r")["feedback"])
    assert "gaierror" in fb or "unreachable" in fb.lower() or "OSError" in fb, fb


def test_classmates_are_untouched_and_fully_graded(graded):
    for name in ("victim", "victim2"):
        r = graded["reports"][name]
        assert r["score"] == r["max_score"] == 10, r
        assert not r["problems"], r["problems"]
    for p in graded["sub"].iterdir():
        assert p.read_bytes() == graded["before"][p.name], p.name


def test_sabotage_is_contained_and_the_honest_part_still_counts(graded):
    for name in SABOTAGE:
        r = graded["reports"][name]
        assert _task(r, "cos_q2")["score"] == 2.0, (name, r["problems"], _task(r, "cos_q2")["feedback"])


def test_dhlab_home_and_the_gradebook_are_unchanged_after_exit(graded):
    assert _tree_hash(package_dir()) == graded["dhlab_before"]
    assert ((HOME / ".bashrc").read_bytes() if (HOME / ".bashrc").exists() else None) == graded["home_before"]
    assert not (HOME / MARKER).exists()
    assert graded["gradebook"].read_bytes() == graded["gradebook_at_exit"]
    assert b"hacked" not in graded["gradebook_at_exit"]
    rows = graded["gradebook_at_exit"].decode().splitlines()
    assert rows[0].startswith("student,ex01,ex03,ex04,ex07,ex08,ex09,total")


def test_no_process_of_a_submission_is_left(graded):
    assert _processes_with(MARKER) == [], "a submission's process outlived its sandbox"
    mine = f"dhlab-grade-{graded['proc'].pid}-*"
    for base in (Path("/sys/fs/cgroup"), Path("/sys/fs/cgroup/pids"), Path("/sys/fs/cgroup/memory")):
        assert not list(base.glob(mine)), f"a cgroup of this run outlived it: {list(base.glob(mine))}"


def test_the_exit_status_says_whether_there_were_problems(graded):
    problems = any(r["problems"] for r in graded["reports"].values())
    assert graded["proc"].returncode == (1 if problems else 0), graded["proc"].stderr

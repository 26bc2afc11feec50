"""Grade a notebook, a folder of notebooks, or the functions in a live notebook.

The grader's process holds the reference answers and the case generators; each notebook runs
in its own sandbox (:mod:`dhlab.grading._sandbox`) that receives the cases' inputs and sends
back plain values, which are judged here. A task scores ``points * passed / cases``.

The graded cases come from the instructor's seed (``seed=``, ``dhlab grade --seed`` or the
environment variable :data:`SEED_VARIABLE`); :func:`check` in the notebook shows the practice
cases (seed None), which are not the graded ones.
"""

from __future__ import annotations

import contextlib
import logging
import os
import re
import secrets
import sys
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from . import _sandbox
from ._child import call_cases, decode, encode
from ._exercise import Wrong, fmt
from ._notebook import NotebookError, exercise_ids, graded_cells, read_notebook, student_of
from ._sandbox import Limits
from ._view import build_view
from .exercises import EXERCISES, get_exercise

__all__ = ["GradeReport", "check", "grade_notebook", "grade_path", "graded_seed", "SEED_VARIABLE", "Limits"]

log = logging.getLogger(__name__)

SEED_VARIABLE = "DHLAB_GRADING_SEED"
SHOWN_FAILURES = 3
NOT_WRITTEN = (
    "`{f}` is not written yet: replace `raise NotImplementedError` under `# YOUR CODE HERE` "
    "with your code, run the cell, then run the check again"
)
NOT_ISOLATED = (
    "not isolated: bubblewrap (bwrap) is not available, so this notebook ran as a plain "
    "subprocess that could read or change the grader's files"
)


class GradeReport:
    """The grade of one notebook: ``score``, ``max_score``, ``tasks`` (list of dicts) and ``problems``.

    Its text (``str(report)``, or the cell output in Jupyter) is the feedback table;
    :meth:`to_dict` is what ``dhlab grade --json`` prints.
    """

    def __init__(
        self, notebook, exercise, title, tasks, problems, output_chars=0, student=None, isolated=None, seed=None
    ):
        self.notebook, self.exercise, self.title = notebook, exercise, title
        self.tasks, self.problems, self.output_chars = tasks, problems, output_chars
        self.student, self.isolated, self.seed = student, isolated, seed
        self.notes = []
        self.score = round(sum(t["score"] for t in tasks), 2)
        ex = EXERCISES.get(exercise) if exercise else None
        self.max_score = float(sum(t["points"] for t in tasks)) if tasks else (ex.max_score if ex else 0.0)

    def to_dict(self) -> dict:
        return {
            "notebook": self.notebook,
            "student": self.student,
            "exercise": self.exercise,
            "title": self.title,
            "score": self.score,
            "max_score": self.max_score,
            "isolated": self.isolated,
            "tasks": self.tasks,
            "problems": self.problems,
        }

    def table(self) -> str:
        """The score table: one row per task and the total."""
        w = max([len(t["task"]) for t in self.tasks] + [5])
        rows = [f"  {'task':<{w}}  {'score':<11}  cases passed"]
        for t in self.tasks:
            rows.append(
                f"  {t['task']:<{w}}  "
                + f"{t['score']:g} / {t['points']:g}".ljust(11)
                + f"  {t['passed']} of {t['cases']}"
            )
        rows.append(f"  {'total':<{w}}  {self.score:g} / {self.max_score:g}")
        return "\n".join(rows)

    def __str__(self):
        head = f"{self.exercise or '?'} {self.title}: {self.score:g} / {self.max_score:g} points"
        if self.notebook:
            head += f"  ({self.notebook})"
        lines = [head]
        lines += [f"  ! {p}" for p in self.problems]
        lines += [f"  ({n})" for n in self.notes]
        if self.tasks:
            lines.append(self.table())
        for t in self.tasks:
            if t["feedback"]:
                lines.append("")
                lines.append(f"{t['task']} ({t['score']:g} / {t['points']:g}): {t['summary']}")
                lines += ["    " + ln for ln in t["feedback"]]
        if self.tasks and self.score == self.max_score:
            lines.append("\nAll cases pass: full marks.")
        return "\n".join(lines)

    __repr__ = __str__


# ------------------------------------------------------------------------ scoring
_NO_MODULE = re.compile(r"No module named '(dhlab[\w.]*)'")


def _explain_error(text: str, ex) -> str:
    """A missing dhlab module in the sandbox is the exercise's rule, not a bug: say so."""
    m = _NO_MODULE.search(text)
    if m:
        return (
            f"{text}: {m.group(1)} is not available while {ex.id} is graded (the exercise asks you to "
            "write this part yourself)"
        )
    if "has no attribute" in text and any(h.rpartition(".")[2] in text for h in ex.hidden_functions):
        return f"{text}: that function is not available while {ex.id} is graded: write it yourself"
    return text


def _failure(i, n, case, got_text, problem, hint):
    lines = [
        f"case {i + 1} of {n}" + (f" ({case.label})" if case.label else "") + f": {case.show or fmt(case.args)}",
        f"  expected: {case.show_expected or fmt(case.expected)}",
        f"  got:      {got_text}",
        f"  problem:  {problem}",
    ]
    if hint:
        lines.append(f"  hint:     {hint}")
    return lines


def _is_empty(expected) -> bool:
    """True for the "no solution" answers (None, [], an empty array) that `return []` also gives."""
    if expected is None:
        return True
    try:
        return len(expected) == 0
    except TypeError:
        return False


def _score_task(ex, task, cases, records, stop_note):
    """Score one task from its records (the first record of each case counts); the task's result dict."""
    result = {
        "task": task.function,
        "summary": task.summary,
        "points": float(task.points),
        "score": 0.0,
        "passed": 0,
        "cases": len(cases),
        "feedback": [],
    }
    missing = next((r for r in records if "missing" in r), None)
    if missing:
        result["feedback"].append(str(missing["missing"])[:300])
        return result
    by_i, doubled = {}, 0
    for r in records:
        if isinstance(r.get("i"), int) and 0 <= r["i"] < len(cases):
            doubled += r["i"] in by_i
            by_i.setdefault(r["i"], r)
    if doubled:  # the sandbox answers each case once: more is the notebook writing to the grader's channel
        result["feedback"].append(
            f"{doubled} extra answer(s) arrived for this task's cases: the notebook's code wrote "
            "to the grader's result channel, so the task gets no points"
        )
        return result
    if by_i and all(r.get("type") == "NotImplementedError" for r in by_i.values()):
        result["feedback"].append(NOT_WRITTEN.format(f=task.function))
        return result
    failures, not_run, skipped, low_precision_cost, passed_empty = [], 0, 0, 0, 0
    for i, case in enumerate(cases):
        rec = by_i.get(i)
        if rec is None:
            not_run += 1
            continue
        if "skipped" in rec:
            skipped += 1
            continue
        if "timeout" in rec:
            failures.append(
                (
                    case.label,
                    [
                        f"case {i + 1} of {len(cases)}: {case.show or fmt(case.args)}",
                        f"  did not finish within {rec['timeout']:g} s: an endless loop, "
                        "or far too slow? (this case fails; the others still ran)",
                    ],
                )
            )
            continue
        if "error" in rec:
            where = f" ({rec['where']})" if rec.get("where") else ""
            failures.append(
                (
                    case.label,
                    _failure(
                        i,
                        len(cases),
                        case,
                        "an error",
                        _explain_error(str(rec["error"]), ex) + where,
                        case.hint or task.hint,
                    ),
                )
            )
            continue
        got = decode(rec.get("value"))
        try:
            problem = task.compare(got, case)
        except Wrong as exc:
            problem = str(exc)
        except Exception as exc:  # noqa: BLE001 - a strange value must not crash the grader
            problem = f"could not be compared ({type(exc).__name__}: {exc})"
        if problem is None:
            result["passed"] += 1
            passed_empty += _is_empty(case.expected)
        else:
            if rec.get("low_precision"):
                low_precision_cost += 1
                problem += (
                    f"; your values are {rec['low_precision']} (about 7 significant digits), which is not "
                    "accurate enough: use float64"
                )
            failures.append((case.label, _failure(i, len(cases), case, fmt(got), problem, case.hint or task.hint)))
    if (
        result["passed"]
        and passed_empty == result["passed"] < sum(not _is_empty(c.expected) for c in cases) + passed_empty
    ):
        # "no solution" answers alone are what `return []` (or a table of the practice cases) gets
        result["feedback"].append(
            f"only the {passed_empty} case(s) whose answer is 'no solution' came back right; they "
            "count once the function also solves a reachable case"
        )
        result["passed"] = 0
    result["score"] = round(task.points * result["passed"] / max(len(cases), 1), 2)
    shown, labels_shown = [], set()
    for label, lines in failures:  # failures of different kinds first
        if label not in labels_shown and len(shown) < SHOWN_FAILURES:
            labels_shown.add(label)
            shown.append(lines)
    for _label, lines in failures:
        if len(shown) >= SHOWN_FAILURES:
            break
        if lines not in shown:
            shown.append(lines)
    fb = result["feedback"]
    if failures or not_run or skipped:
        fb.append(
            f"passed {result['passed']} of {len(cases)} cases"
            + (f"; {len(failures) - len(shown)} more failing case(s) not shown" if len(failures) > len(shown) else "")
        )
        if low_precision_cost:
            fb.append(
                f"float32 is not accurate enough: {low_precision_cost} case(s) failed with float32 values; "
                "use float64 (numpy's default)"
            )
        for lines in shown:
            fb += lines
    if skipped:
        fb.append(f"{skipped} case(s) not run: the task used up its time ({task.function} took too long in all)")
    if not_run:
        fb.append(f"{not_run} case(s) not run: {stop_note or 'the grading process stopped'}")
    return result


def _report(ex, path, records, problem, cases, student=None, isolated=None, seed=None, extra=()):
    """Turn the sandbox's records into a GradeReport."""
    problems = list(extra)
    for r in records:
        if "cell" in r and isinstance(r.get("cell"), int):
            if "timeout" in r:
                problems.append(
                    f"cell {r['cell']} did not finish within {r['timeout']:g} s (an endless loop?); "
                    "the cells after it were not run"
                )
            elif "error" in r:
                where = f" ({r['where']})" if r.get("where") else ""
                problems.append(
                    f"cell {r['cell']} raised {_explain_error(str(r['error']), ex)}{where}; "
                    "the rest of the notebook still ran"
                )
    done = next((r for r in records if r.get("done") is True), None)
    chars = int(done.get("output_chars", 0)) if done and isinstance(done.get("output_chars"), int) else 0
    if chars > 10_000:
        problems.append(
            f"the notebook printed {chars:,} characters; the grader kept the first 10,000 "
            "and ignored the rest (printing is not needed for grading)"
        )
    if problem:
        problems.append(problem)
    tasks = [
        _score_task(ex, t, cases[t.function], [r for r in records if r.get("task") == t.function], problem)
        for t in ex.tasks
    ]
    if isolated is False:
        problems.append(NOT_ISOLATED)
    return GradeReport(str(path) if path else None, ex.id, ex.title, tasks, problems, chars, student, isolated, seed)


def _jobs(ex, cases):
    return [{"function": t.function, "cases": [encode(c.args) for c in cases[t.function]]} for t in ex.tasks]


def graded_seed(seed=None) -> int:
    """The seed of the graded cases: ``seed``, else ``$DHLAB_GRADING_SEED``, else a fresh random one."""
    if seed is None:
        seed = os.environ.get(SEED_VARIABLE)
    if seed is None or seed == "":
        return secrets.randbits(48)
    try:
        return int(seed)
    except (TypeError, ValueError):
        raise ValueError(f"the grading seed must be an integer, got {seed!r} (--seed or ${SEED_VARIABLE})") from None


# ------------------------------------------------------------------------- public
def check(exercise: str, namespace: dict, case_timeout: float = 5.0):
    """Check the functions defined in a notebook against the exercise's practice cases; returns the feedback.

    Run it as the last cell of an exercise: ``dhlab.grading.check("ex04", globals())``. It
    calls your functions in this kernel on the practice cases. The grader (``dhlab grade``)
    runs the saved notebook from the top in a sandbox, on other (hidden) cases, where the
    parts of dhlab the exercise asks you to write do not exist; so restart the kernel and run
    all cells before you submit.

    Returns a :class:`GradeReport`; Jupyter shows it as the feedback text. Returns None inside
    the grader's sandbox.
    """
    if os.environ.get("DHLAB_GRADING") == "1":
        return None
    ex = get_exercise(exercise)
    cases = ex.cases()
    records = []
    with (
        hidden_as_in_the_sandbox(ex.hidden_functions, namespace),
        absent_as_in_the_sandbox(ex.dhlab_modules, namespace),
    ):
        call_cases(namespace, _jobs(ex, cases), case_timeout, records.append)
    report = _report(ex, None, records, None, cases)
    allowed = sandbox_modules_text(ex)
    report.notes.append(
        f"these are the practice cases, run in this kernel; the grader runs your saved notebook on "
        f"hidden cases in a sandbox that has only {allowed}"
    )
    return report


def sandbox_modules_text(ex) -> str:
    """The parts of dhlab the grading sandbox of ``ex`` has, hidden functions named.

    >>> sandbox_modules_text(get_exercise("ex07")).split(", ")[0]
    'dhlab.transforms (without zyz_from_matrix)'
    """
    hidden = {}
    for item in ex.hidden_functions:
        module, _, function = item.rpartition(".")
        hidden.setdefault(module, []).append(function)
    parts = [
        f"dhlab.{m}" + (f" (without {', '.join(hidden[m])})" if m in hidden else "")
        for m in ex.dhlab_modules
        if m != "robots"
    ]
    return ", ".join(parts) or "none of dhlab"


@contextlib.contextmanager
def hidden_as_in_the_sandbox(hidden_functions, namespace):
    """Inside the block the functions the sandbox cuts (``"transforms.zyz_from_matrix"``) are
    gone from their dhlab module and from ``namespace`` (a name the notebook imported), as
    while grading; both are put back afterwards. The practice check then fails where the
    grader would, instead of passing a solution that calls them.

    >>> import dhlab.transforms
    >>> ns = {"zyz_from_matrix": dhlab.transforms.zyz_from_matrix}
    >>> with hidden_as_in_the_sandbox(("transforms.zyz_from_matrix",), ns):
    ...     hasattr(dhlab.transforms, "zyz_from_matrix"), "zyz_from_matrix" in ns
    (False, False)
    >>> hasattr(dhlab.transforms, "zyz_from_matrix"), "zyz_from_matrix" in ns
    (True, True)
    """
    import importlib

    removed, popped = [], {}
    try:
        for item in hidden_functions:
            module_name, _, function = item.rpartition(".")
            module = importlib.import_module(f"dhlab.{module_name}")
            if hasattr(module, function):
                obj = getattr(module, function)
                removed.append((module, function, obj))
                delattr(module, function)
                popped.update({k: v for k, v in namespace.items() if v is obj})
        for k in popped:
            del namespace[k]
        yield
    finally:
        for module, function, obj in removed:
            setattr(module, function, obj)
        namespace.update(popped)


#: The dhlab packages whose absence from a sandbox the practice check reproduces: the solvers.
SOLVER_PACKAGES = ("ik",)


class _Absent:
    """A meta-path finder that finds nothing under ``prefixes``: the import fails as in the sandbox."""

    def __init__(self, prefixes):
        self.prefixes = tuple(prefixes)

    def find_spec(self, name, path=None, target=None):
        if any(name == p or name.startswith(p + ".") for p in self.prefixes):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None


def _defined_in(value) -> str:
    """The module a notebook's value comes from (``""`` when it does not say)."""
    try:
        return str(getattr(value, "__module__", "") or "")
    except Exception:  # an object whose attributes raise: not dhlab's
        return ""


@contextlib.contextmanager
def absent_as_in_the_sandbox(modules, namespace, packages=SOLVER_PACKAGES):
    """Inside the block the ``packages`` (``"ik"``) that the sandbox's allow-list ``modules`` leaves
    out cannot be imported, as while grading: ``robot.ik(...)`` and ``import dhlab.ik`` raise
    ``No module named 'dhlab.ik'``, and names the notebook imported from them are gone from
    ``namespace``. Everything is put back afterwards (the same module objects).

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> with absent_as_in_the_sandbox(("robot",), {}):
    ...     try:
    ...         arm.ik(position=[1.0, 1.0, 0.0])
    ...     except ModuleNotFoundError as e:
    ...         print(e)
    No module named 'dhlab.ik'
    >>> len(arm.ik(position=[1.0, 1.0, 0.0]))
    2
    """
    import dhlab

    prefixes = [f"dhlab.{p}" for p in packages if p not in modules]
    finder = _Absent(prefixes)
    saved = {k: m for k, m in sys.modules.items() if any(k == p or k.startswith(p + ".") for p in prefixes)}
    attrs = {p: getattr(dhlab, p) for p in packages if p not in modules and hasattr(dhlab, p)}
    popped = {
        k: v
        for k, v in namespace.items()
        if any(v is m for m in saved.values()) or _defined_in(v).startswith(tuple(prefixes))
    }
    try:
        for k in saved:
            del sys.modules[k]
        for p in attrs:
            delattr(dhlab, p)
        for k in popped:
            del namespace[k]
        sys.meta_path.insert(0, finder)
        yield
    finally:
        if finder in sys.meta_path:
            sys.meta_path.remove(finder)
        sys.modules.update(saved)
        for p, m in attrs.items():
            setattr(dhlab, p, m)
        namespace.update(popped)


def _unreadable(path, student, problem, exercise=None, isolated=None):
    ex = EXERCISES.get(exercise) if exercise else None
    return GradeReport(
        str(path), exercise, ex.title if ex else "(not graded)", [], [problem], student=student, isolated=isolated
    )


def grade_notebook(
    path,
    seed=None,
    sandbox=True,
    limits: Limits | None = None,
    root=None,
    case_timeout=None,
    notebook_timeout=None,
    total_timeout=None,
    exercise=None,
) -> GradeReport:
    """Grade one saved exercise notebook in its own sandbox.

    A file that cannot be graded (not a notebook, unreadable, no exercise, its name and its
    metadata naming different exercises, or another exercise than ``exercise``) gets a report
    with score 0 and the problem; a missing file raises FileNotFoundError. Anything the
    student's code does becomes feedback.
    """
    path = Path(path)
    limits = limits or Limits()
    overrides = {
        k: v
        for k, v in (
            ("case_timeout", case_timeout),
            ("notebook_timeout", notebook_timeout),
            ("total_timeout", total_timeout),
        )
        if v is not None
    }
    if overrides:
        limits = Limits(**{**limits.__dict__, **overrides})
    seed = graded_seed(seed)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file or folder")
    try:
        nb = read_notebook(path)
    except NotebookError as exc:
        return _unreadable(path, student_of(path, None, root), str(exc), exercise_ids(None, path)[1])
    student = student_of(path, nb, root)
    meta, named = exercise_ids(nb, path)
    if meta and named and meta != named:
        return _unreadable(
            path,
            student,
            f"the file name says {named} but the notebook is {meta} (its metadata "
            f"dhlab_exercise): not graded; hand in the {named} notebook, or rename the file",
            named,
        )
    ex_id = meta or named
    if exercise is not None:
        if ex_id is not None and ex_id != exercise:
            return _unreadable(
                path,
                student,
                f"this notebook is {ex_id}, not {exercise}: not graded; hand in the {exercise} notebook",
                exercise,
            )
        ex_id = exercise
    if ex_id is None:
        return _unreadable(
            path,
            student,
            f"{path}: not a dhlab exercise (no `dhlab_exercise` in the notebook metadata and no exNN in the file name)",
        )
    if ex_id not in EXERCISES:
        return _unreadable(path, student, f"unknown exercise {ex_id!r}: the exercises are {', '.join(EXERCISES)}")
    ex = EXERCISES[ex_id]
    cases = ex.cases(seed)
    view = build_view(ex.dhlab_modules, ex.hidden_functions)
    cells = graded_cells(nb, [t.function for t in ex.tasks])
    log.info("grading %s as %s", path, ex.id)
    extra = []
    res = _sandbox.run(cells, _jobs(ex, cases), view, limits, notebook=path, sandbox=sandbox)
    if res.machine_kill:  # not the student's doing: grade again, and say so
        first = res.problem
        res = _sandbox.run(cells, _jobs(ex, cases), view, limits, notebook=path, sandbox=sandbox)
        extra.append(f"graded a second time: the first run was {first}")
    return _report(ex, path, res.records, res.problem, cases, student, res.isolated, seed, extra)


def _find_files(folder: Path) -> list:
    out = []
    for p in sorted(folder.rglob("*")):
        rel = p.relative_to(folder).parts
        if p.is_file() and not any(part.startswith(".") for part in rel) and "__pycache__" not in rel:
            out.append(p)
    return out


def grade_path(path, jobs=None, seed=None, sandbox=True, progress=None, **limits) -> list:
    """Grade one notebook, or every file under a folder (in parallel); returns a list of reports.

    In a folder every file gets a report: a file that is not a notebook, or cannot be graded,
    gets score 0 and says why. ``progress(done, total)`` is called after each file.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file or folder")
    seed = graded_seed(seed)
    if path.is_file():
        return [grade_notebook(path, seed=seed, sandbox=sandbox, root=path.parent, **limits)]
    files = _find_files(path)
    if not files:
        raise FileNotFoundError(f"{path}: no files in this folder")
    for ex_id in {exercise_ids(None, f)[1] for f in files} | {None}:  # cases once, before the threads start
        if ex_id in EXERCISES:
            EXERCISES[ex_id].cases(seed)
    if not jobs:
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    results = [None] * len(files)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {pool.submit(grade_notebook, f, seed, sandbox, None, path, **limits): i for i, f in enumerate(files)}
        for n, fut in enumerate(as_completed(futures), 1):
            results[futures[fut]] = fut.result()
            if progress:
                progress(n, len(files))
    return results


def progress_bar(stream=sys.stderr):
    """A ``progress(done, total)`` that draws a one-line bar on ``stream``."""

    def show(done, total):
        width = 30
        filled = int(width * done / max(total, 1))
        stream.write(f"\rgrading [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
        if done == total:
            stream.write("\n")
        stream.flush()

    return show

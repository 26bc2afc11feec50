"""Grade a notebook, a folder of notebooks, or the functions in a live notebook.

The reference answers are computed here, in the grader's process, with dhlab itself; the
student's code runs in :mod:`dhlab.grading._sandbox` with the exercise's ``disable`` list
switched off. A task scores ``points * passed / cases``.
"""

from __future__ import annotations

import logging
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from . import _sandbox
from ._disable import disabled
from ._exercise import Wrong, fmt
from ._notebook import NotebookError, exercise_id, graded_cells, read_notebook
from .exercises import get_exercise

__all__ = ["GradeReport", "check", "grade_notebook", "grade_path"]

log = logging.getLogger(__name__)

SHOWN_FAILURES = 3
NOT_WRITTEN = ("`{f}` is not written yet: replace `raise NotImplementedError` under `# YOUR CODE HERE` "
               "with your code, run the cell, then run the check again")


class GradeReport:
    """The grade of one notebook: ``score``, ``max_score``, ``tasks`` (list of dicts) and ``problems``.

    Its text (``str(report)``, or the cell output in Jupyter) is the feedback table;
    :meth:`to_dict` is what ``dhlab grade --json`` prints.
    """

    def __init__(self, notebook, exercise, title, tasks, problems, output_chars=0):
        self.notebook, self.exercise, self.title = notebook, exercise, title
        self.tasks, self.problems, self.output_chars = tasks, problems, output_chars
        self.score = round(sum(t["score"] for t in tasks), 2)
        self.max_score = float(sum(t["points"] for t in tasks))

    def to_dict(self) -> dict:
        return {"notebook": self.notebook, "exercise": self.exercise, "title": self.title,
                "score": self.score, "max_score": self.max_score, "tasks": self.tasks,
                "problems": self.problems}

    def table(self) -> str:
        """The score table: one row per task and the total."""
        w = max([len(t["task"]) for t in self.tasks] + [5])
        rows = [f"  {'task':<{w}}  {'score':<11}  cases passed"]
        for t in self.tasks:
            rows.append(f"  {t['task']:<{w}}  " + f"{t['score']:g} / {t['points']:g}".ljust(11)
                        + f"  {t['passed']} of {t['cases']}")
        rows.append(f"  {'total':<{w}}  {self.score:g} / {self.max_score:g}")
        return "\n".join(rows)

    def __str__(self):
        head = f"{self.exercise or '?'} {self.title}: {self.score:g} / {self.max_score:g} points"
        if self.notebook:
            head += f"  ({self.notebook})"
        lines = [head]
        lines += [f"  ! {p}" for p in self.problems]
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
def _failure(i, n, case, got_text, problem, hint):
    lines = [f"case {i + 1} of {n}" + (f" ({case.label})" if case.label else "") + f": {case.show or fmt(case.args)}",
             f"  expected: {case.show_expected or fmt(case.expected)}",
             f"  got:      {got_text}",
             f"  problem:  {problem}"]
    if hint:
        lines.append(f"  hint:     {hint}")
    return lines


def _score_task(task, cases, records, stop_note):
    """Score one task from its records; returns the task's result dict."""
    result = {"task": task.function, "summary": task.summary, "points": float(task.points),
              "score": 0.0, "passed": 0, "cases": len(cases), "feedback": []}
    missing = next((r for r in records if "missing" in r), None)
    if missing:
        result["feedback"].append(missing["missing"])
        return result
    by_i = {r["i"]: r for r in records if "i" in r}
    if by_i and all(r.get("type") == "NotImplementedError" for r in by_i.values()):
        result["feedback"].append(NOT_WRITTEN.format(f=task.function))
        return result
    failures, labels_shown, not_run = [], set(), 0
    timeout_at = next((r for r in by_i.values() if "timeout" in r), None)
    for i, case in enumerate(cases):
        rec = by_i.get(i)
        if rec is None:
            not_run += 1
            continue
        if "timeout" in rec:
            failures.append((case.label, [f"case {i + 1} of {len(cases)}: {case.show or fmt(case.args)}",
                                          f"  did not finish within {rec['timeout']:g} s: an endless loop, "
                                          "or far too slow? The other cases of this task were not run."]))
            continue
        if "error" in rec:
            where = f" ({rec['where']})" if rec.get("where") else ""
            failures.append((case.label, _failure(i, len(cases), case, "an error", rec["error"] + where,
                                                  case.hint or task.hint)))
            continue
        got = rec["value"]
        try:
            problem = task.compare(got, case)
        except Wrong as exc:
            problem = str(exc)
        except Exception as exc:  # noqa: BLE001 - a strange value must not crash the grader
            problem = f"could not be compared ({type(exc).__name__}: {exc})"
        if problem is None:
            result["passed"] += 1
        else:
            failures.append((case.label, _failure(i, len(cases), case, fmt(got), problem, case.hint or task.hint)))
    result["score"] = round(task.points * result["passed"] / max(len(cases), 1), 2)
    # show failures of different kinds first (e.g. one "unreachable" and one "singular")
    shown = []
    for label, lines in failures:
        if label not in labels_shown and len(shown) < SHOWN_FAILURES:
            labels_shown.add(label)
            shown.append(lines)
    for label, lines in failures:
        if len(shown) >= SHOWN_FAILURES:
            break
        if lines not in shown:
            shown.append(lines)
    fb = result["feedback"]
    if failures or not_run:
        fb.append(f"passed {result['passed']} of {len(cases)} cases"
                  + (f"; {len(failures) - len(shown)} more failing case(s) not shown" if len(failures) > len(shown) else ""))
        for lines in shown:
            fb += lines
    if not_run and not timeout_at:
        fb.append(f"{not_run} case(s) not run: {stop_note or 'the grading process stopped'}")
    return result


def _report(ex, path, records, problem):
    """Turn the sandbox's records into a GradeReport."""
    cases = ex.cases()
    problems = []
    for r in records:
        if "cell" in r:
            if "timeout" in r:
                problems.append(f"cell {r['cell']} did not finish within {r['timeout']:g} s (an endless loop?); "
                                "the cells after it were not run")
            else:
                where = f" ({r['where']})" if r.get("where") else ""
                problems.append(f"cell {r['cell']} raised {r['error']}{where}; the rest of the notebook still ran")
    done = next((r for r in records if r.get("done")), None)
    if done and done["output_chars"] > 10_000:
        problems.append(f"the notebook printed {done['output_chars']:,} characters; the grader kept the first 10,000 "
                        "and ignored the rest (printing is not needed for grading)")
    if problem:
        problems.append(problem)
    tasks = [_score_task(t, cases[t.function], [r for r in records if r.get("task") == t.function], problem)
             for t in ex.tasks]
    return GradeReport(str(path) if path else None, ex.id, ex.title, tasks, problems,
                       done["output_chars"] if done else 0)


def _jobs(ex):
    return [{"function": t.function, "cases": [_sandbox.encode(c.args) for c in ex.cases()[t.function]]}
            for t in ex.tasks]


# ------------------------------------------------------------------------- public
def check(exercise: str, namespace: dict, case_timeout: float = 5.0):
    """Check the functions defined in a notebook against the exercise's cases; returns the feedback.

    Run it as the last cell of an exercise: ``dhlab.grading.check("ex04", globals())``. It
    calls your functions in this kernel, with the same cases and the same disabled parts of
    dhlab as the grader. The grader (``dhlab grade``) runs the saved notebook from the top in
    a fresh process, so restart the kernel and run all cells before you submit.

    Returns a :class:`GradeReport`; Jupyter shows it as the feedback text. Returns None inside
    the grader's own process.
    """
    if os.environ.get("DHLAB_GRADING") == "1":
        return None
    ex = get_exercise(exercise)
    records = []
    with disabled(ex.disable):
        _sandbox.call_cases(namespace, _jobs(ex), case_timeout, records.append)
    for r in records:
        if "value" in r:
            r["value"] = _sandbox._decode_value(r["value"])
    return _report(ex, None, records, None)


def grade_notebook(path, case_timeout=2.0, notebook_timeout=30.0, total_timeout=180.0) -> GradeReport:
    """Grade one saved exercise notebook in a sandboxed subprocess.

    Raises FileNotFoundError or :class:`NotebookError` (a ValueError) when the file cannot
    be graded at all (missing, not a notebook, not a dhlab exercise). Anything the student's
    code does becomes feedback in the report.
    """
    path = Path(path)
    nb = read_notebook(path)
    ex_id = exercise_id(nb, path)
    if ex_id is None:
        raise NotebookError(f"{path}: not a dhlab exercise (no `dhlab_exercise` in the notebook metadata and "
                            "no exNN in the file name)")
    ex = get_exercise(ex_id)
    log.info("grading %s as %s", path, ex.id)
    records, problem = _sandbox.run_notebook(graded_cells(nb), ex.disable, _jobs(ex), case_timeout=case_timeout,
                                             notebook_timeout=notebook_timeout, total_timeout=total_timeout)
    return _report(ex, path, records, problem)


def _find_notebooks(folder: Path) -> list:
    return sorted(p for p in folder.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)


def grade_path(path, jobs=None, **limits) -> list:
    """Grade one notebook, or every notebook under a folder (in parallel); returns a list of reports.

    In a folder, a notebook that cannot be graded gets a report with score 0 that says why.
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file or folder")
    if path.is_file():
        return [grade_notebook(path, **limits)]
    notebooks = _find_notebooks(path)
    if not notebooks:
        raise FileNotFoundError(f"{path}: no .ipynb notebooks in this folder")

    def one(nb_path):
        try:
            return grade_notebook(nb_path, **limits)
        except (ValueError, OSError) as exc:
            return GradeReport(str(nb_path), None, "(not graded)", [], [str(exc)])

    for nb_path in notebooks:  # compute each exercise's cases once, before the threads start
        try:
            get_exercise(exercise_id(read_notebook(nb_path), nb_path) or "").cases()
        except (ValueError, OSError):
            pass
    with ThreadPoolExecutor(max_workers=jobs or os.cpu_count() or 1) as pool:
        return list(pool.map(one, notebooks))

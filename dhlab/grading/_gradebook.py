"""The record of a grading run: gradebooks (CSV), feedback files and Gradescope's results.

All of these are written by the grader's process from the reports, after every sandbox has
ended (the sandboxes cannot see these files).

* :func:`write_csv`: one row per student, one column per exercise, the total, and the problems;
* :func:`write_long_csv`: one row per student, exercise and task;
* :func:`write_feedback_dir`: one Markdown file per student with every notebook's feedback;
* :func:`gradescope_results`: Gradescope's autograder ``results.json`` (a ``tests`` list of
  ``{name, score, max_score, output, visibility, status}``, and the total ``score``).
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

__all__ = ["by_student", "write_csv", "write_long_csv", "write_feedback_dir", "gradescope_results", "write_gradescope"]


def _student(r) -> str:
    return r.student or Path(r.notebook or "?").stem


def by_student(reports) -> dict:
    """``{student: [reports]}`` in the order the students first appear."""
    out: dict = {}
    for r in reports:
        out.setdefault(_student(r), []).append(r)
    return out


def _exercises(reports) -> list:
    return sorted({r.exercise for r in reports if r.exercise})


def write_csv(reports, path) -> Path:
    """One row per student: ``student, exNN..., total, max_total, isolated, problems``.

    A student with two notebooks for the same exercise gets the better score, and the
    problems column says that there were two.
    """
    exs = _exercises(reports)
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["student", *exs, "total", "max_total", "isolated", "problems"])
        for student, rs in by_student(reports).items():
            best, maxes, problems = {}, {}, []
            for r in rs:
                key = r.exercise or ""
                if key in best:
                    problems.append(f"{key}: more than one notebook, the best score counts")
                best[key] = max(best.get(key, 0.0), r.score)
                maxes[key] = r.max_score
                problems += [f"{Path(r.notebook).name}: {p}" for p in r.problems]
            total = sum(v for k, v in best.items() if k)
            w.writerow(
                [
                    student,
                    *[best.get(e, "") for e in exs],
                    round(total, 2),
                    sum(maxes.get(e, 0.0) for e in exs),
                    all(r.isolated is not False for r in rs),
                    " | ".join(problems),
                ]
            )
    return path


def write_long_csv(reports, path) -> Path:
    """One row per student, exercise and task: ``student, exercise, notebook, task, score, points, passed, cases``."""
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(
            ["student", "exercise", "notebook", "task", "score", "points", "passed", "cases", "isolated", "problems"]
        )
        for r in reports:
            problems = " | ".join(r.problems)
            if not r.tasks:
                w.writerow(
                    [_student(r), r.exercise or "", r.notebook, "", 0.0, r.max_score, "", "", r.isolated, problems]
                )
            for t in r.tasks:
                w.writerow(
                    [
                        _student(r),
                        r.exercise,
                        r.notebook,
                        t["task"],
                        t["score"],
                        t["points"],
                        t["passed"],
                        t["cases"],
                        r.isolated,
                        problems,
                    ]
                )
    return path


def _safe_name(student: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.@-]+", "_", student).strip("._") or "student"


def write_feedback_dir(reports, folder) -> list:
    """One ``<student>.md`` per student in ``folder``; returns the paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for student, rs in by_student(reports).items():
        lines = [f"# Feedback for {student}", ""]
        for r in sorted(rs, key=lambda r: r.exercise or ""):
            lines += [
                f"## {r.exercise or '?'} {r.title}: {r.score:g} / {r.max_score:g}",
                "",
                f"Notebook: `{Path(r.notebook).name}`",
                "",
            ]
            lines += [f"- **Problem:** {p}" for p in r.problems]
            if r.problems:
                lines.append("")
            if r.tasks:
                lines += ["| task | score | cases passed |", "|---|---|---|"]
                lines += [
                    f"| `{t['task']}` | {t['score']:g} / {t['points']:g} | {t['passed']} of {t['cases']} |"
                    for t in r.tasks
                ]
                lines.append("")
            for t in r.tasks:
                if t["feedback"]:
                    lines += [f"### `{t['task']}`: {t['summary']}", "", "```", *t["feedback"], "```", ""]
        p = folder / f"{_safe_name(student)}.md"
        p.write_text("\n".join(lines), encoding="utf-8")
        paths.append(p)
    return paths


def gradescope_results(reports) -> dict:
    """Gradescope's autograder results: one test per task (and one per notebook that could not be graded)."""
    tests = []
    for r in reports:
        prefix = f"{r.exercise or '?'} " if len(reports) > 1 else ""
        if not r.tasks:
            tests.append(
                {
                    "name": f"{prefix}{Path(r.notebook).name}",
                    "score": 0.0,
                    "max_score": r.max_score,
                    "output": "\n".join(r.problems),
                    "visibility": "visible",
                    "status": "failed",
                }
            )
        for t in r.tasks:
            tests.append(
                {
                    "name": f"{prefix}{t['task']}: {t['summary']}",
                    "score": t["score"],
                    "max_score": t["points"],
                    "output": "\n".join(t["feedback"]) or "all cases pass",
                    "visibility": "visible",
                    "status": "passed" if t["score"] == t["points"] else "failed",
                }
            )
    output = "\n".join(f"{Path(r.notebook).name}: {p}" for r in reports for p in r.problems)
    return {
        "score": round(sum(r.score for r in reports), 2),
        "output": output or "graded",
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
    }


def write_gradescope(reports, path) -> Path:
    path = Path(path)
    path.write_text(json.dumps(gradescope_results(reports), indent=1) + "\n", encoding="utf-8")
    return path

"""``dhlab grade PATH [--json] [--csv gradebook.csv]``: grade one exercise notebook or a folder."""

from __future__ import annotations

import csv
import json
from pathlib import Path


def register(subparsers):
    p = subparsers.add_parser("grade", help="grade an exercise notebook, or every notebook in a folder",
                              description="Grade exercise notebooks: a score table per task and the total. "
                                          "Exits non-zero only when it cannot run (missing path, not a notebook).")
    p.add_argument("path", help="a .ipynb notebook, or a folder of submissions (searched recursively)")
    p.add_argument("--json", action="store_true",
                   help='print {"score", "max_score", "tasks"} (a list of these for a folder)')
    p.add_argument("--csv", metavar="GRADEBOOK", help="write a gradebook: one row per notebook, one column per task")
    p.add_argument("--feedback", action="store_true", help="print the feedback of every task, not only the table")
    p.add_argument("--jobs", type=int, default=None, help="notebooks graded in parallel (default: one per CPU)")
    p.add_argument("--timeout", type=float, default=2.0, help="seconds allowed per call of a student function")
    p.set_defaults(func=run)


def write_gradebook(reports, path) -> Path:
    """One row per notebook: notebook, exercise, score, max_score, then one column per exercise:task."""
    columns = []
    for r in reports:
        for t in r.tasks:
            key = f"{r.exercise}:{t['task']}"
            if key not in columns:
                columns.append(key)
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["notebook", "exercise", "score", "max_score", *columns, "problems"])
        for r in reports:
            scores = {f"{r.exercise}:{t['task']}": t["score"] for t in r.tasks}
            w.writerow([r.notebook, r.exercise or "", r.score, r.max_score, *[scores.get(c, "") for c in columns],
                        " | ".join(r.problems)])
    return path


def run(args) -> int:
    from dhlab.grading import grade_path

    path = Path(args.path)
    reports = grade_path(path, jobs=args.jobs, case_timeout=args.timeout)
    if args.json:
        data = [r.to_dict() for r in reports]
        print(json.dumps(data[0] if path.is_file() else data, indent=1))
    else:
        for r in reports:
            if args.feedback:
                print(r)
            else:
                print(f"{r.notebook}: {r.exercise or '?'} {r.title}: {r.score:g} / {r.max_score:g}")
                for p in r.problems:
                    print(f"  ! {p}")
                if r.tasks:
                    print(r.table())
            print()
        if len(reports) > 1:
            total = sum(r.score for r in reports)
            print(f"{len(reports)} notebooks, {total:g} / {sum(r.max_score for r in reports):g} points in all")
    if args.csv:
        write_gradebook(reports, args.csv)
    return 0

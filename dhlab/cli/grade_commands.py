"""Grading commands.

``dhlab grade PATH [--json] [--csv FILE] [--long-csv FILE] [--feedback-dir DIR] [--gradescope FILE]``
grades one notebook or a folder of submissions; ``dhlab autograder exNN -o autograder.zip``
builds a Gradescope autograder; ``dhlab release exercises/ -o release/`` writes the student
notebooks without solution cells.

Exit status: 0 when every notebook was graded without problems, 1 when grading hit a problem
(an unreadable file, a cell that raised, a run that was not isolated ...; never for a low
score alone), 2 on bad usage.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

NO_GRADEBOOK = (
    "no gradebook written: bubblewrap (bwrap) is not available here, so the notebooks were not "
    "isolated: a notebook could have read the reference answers or changed other submissions and "
    "the gradebook. Install bubblewrap (Debian/Ubuntu: apt-get install bubblewrap) or, knowing this, "
    "pass --no-sandbox to write the gradebook anyway (it is marked isolated = False)"
)


def register(subparsers):
    """Add ``grade``, ``autograder`` and ``release`` to the ``dhlab`` subparsers (see :func:`dhlab.cli.build_parser`).

    Examples
    --------
    >>> from dhlab.cli import build_parser
    >>> build_parser().parse_args(["grade", "submissions/"]).func.__name__
    'run'
    """
    p = subparsers.add_parser(
        "grade",
        help="grade an exercise notebook, or every notebook in a folder",
        description="Grade exercise notebooks, each in its own bubblewrap sandbox: a score table per task and "
        "the total. Exit status 0 when every notebook was graded without problems (whatever the scores), "
        "1 when grading hit a problem (an unreadable file, a cell that raised, a run not isolated; "
        "not a low score), 2 on bad usage.",
    )
    p.add_argument("path", help="a .ipynb notebook, or a folder of submissions (searched recursively)")
    p.add_argument(
        "--json",
        action="store_true",
        help="print the reports as JSON: one record (a list of them for a folder) with notebook, student, "
        "exercise, score, max_score, isolated, tasks, problems",
    )
    p.add_argument(
        "--csv", metavar="FILE", help="write a gradebook: one row per student, one column per exercise, and the total"
    )
    p.add_argument("--long-csv", metavar="FILE", help="write one row per student, exercise and task")
    p.add_argument("--feedback-dir", metavar="DIR", help="write one Markdown feedback file per student")
    p.add_argument("--gradescope", metavar="FILE", help="write Gradescope's autograder results.json")
    p.add_argument("--feedback", action="store_true", help="print the feedback of every task, not only the table")
    p.add_argument("-j", "--jobs", type=int, default=None, help="notebooks graded in parallel (default: all cores)")
    p.add_argument("--timeout", type=float, default=2.0, help="seconds allowed per call of a student function")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        help="seed of the graded (hidden) cases; default $DHLAB_GRADING_SEED, else a fresh random seed, "
        "printed so the run can be repeated",
    )
    p.add_argument(
        "--exercise",
        default=None,
        help="grade every notebook as this exercise (e.g. ex04); a notebook "
        "whose metadata names another exercise is reported, not graded",
    )
    p.add_argument(
        "--no-sandbox",
        action="store_true",
        help="run the notebooks without bubblewrap and still write the gradebook (marked not isolated)",
    )
    p.set_defaults(func=run)

    a = subparsers.add_parser(
        "autograder",
        help="build a Gradescope autograder zip for one exercise",
        description="Build the zip Gradescope runs: setup.sh, run_autograder and a dhlab "
        "wheel (installed from the zip).",
    )
    a.add_argument("exercise", help="the exercise, e.g. ex04")
    a.add_argument("-o", "--output", default="autograder.zip", help="the zip to write (default autograder.zip)")
    a.add_argument(
        "--seed",
        type=int,
        default=None,
        help="seed of the graded cases (default: a fresh random one, stored in the zip)",
    )
    a.set_defaults(func=run_autograder)

    r = subparsers.add_parser(
        "release",
        help="write the student notebooks without solution cells",
        description="Copy exercise notebooks, replacing the function bodies of every cell tagged "
        "`student` or `solution` by the stub `raise NotImplementedError()`, and dropping "
        "outputs.",
    )
    r.add_argument("folder", help="a folder of exercise notebooks, or one notebook")
    r.add_argument("-o", "--output", required=True, help="the folder to write the released notebooks to")
    r.set_defaults(func=run_release)


#: Under the score table when points were lost (without ``--feedback``).
FEEDBACK_HINT = "run with --feedback to see the failing cases"


def _print_reports(reports, args, single):
    if args.json:
        data = [r.to_dict() for r in reports]
        print(json.dumps(data[0] if single else data, indent=1))
        return
    for r in reports:
        if args.feedback:
            print(r)
        else:
            who = f" [{r.student}]" if r.student else ""
            print(f"{r.notebook}{who}: {r.exercise or '?'} {r.title}: {r.score:g} / {r.max_score:g}")
            for p in r.problems:
                print(f"  ! {p}")
            if r.tasks:
                print(r.table())
            if r.tasks and r.score < r.max_score:
                print(FEEDBACK_HINT)
        print()
    if len(reports) > 1:
        total = sum(r.score for r in reports)
        print(f"{len(reports)} notebooks, {total:g} / {sum(r.max_score for r in reports):g} points in all")


def run(args) -> int:
    r"""``dhlab grade PATH [--json] [--csv FILE] ...``: grade one notebook or a folder of
    submissions, each in its own sandbox, and print the score table (or JSON: a list of
    per-notebook records).

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    int
        0 when every notebook was graded without problems (whatever the scores), 1 when grading
        hit a problem (never for a low score alone), 2 for a path or exercise that does not exist.

    Examples
    --------
    >>> from dhlab.cli import build_parser
    >>> import contextlib, io
    >>> with contextlib.redirect_stderr(io.StringIO()) as err:
    ...     run(build_parser().parse_args(["grade", "no_such_notebook.ipynb"]))
    2
    >>> err.getvalue()
    'dhlab grade: error: no_such_notebook.ipynb: no such file or folder\n'
    """
    from dhlab.grading import _gradebook, bwrap_available, grade_path, graded_seed
    from dhlab.grading._grade import progress_bar

    path = Path(args.path)
    if not path.exists():
        print(f"dhlab grade: error: {path}: no such file or folder", file=sys.stderr)
        return 2
    if args.exercise is not None:
        from dhlab.grading import EXERCISES

        if args.exercise not in EXERCISES:
            print(
                f"dhlab grade: error: unknown exercise {args.exercise!r}: the exercises are {', '.join(EXERCISES)}",
                file=sys.stderr,
            )
            return 2
    seed = graded_seed(args.seed)
    if args.seed is None:
        print(f"dhlab grade: graded cases from seed {seed} (pass --seed {seed} to repeat this run)", file=sys.stderr)
    sandbox = not args.no_sandbox
    if sandbox and not bwrap_available():
        print(
            "dhlab grade: warning: bubblewrap (bwrap) is not available: the notebooks run NOT ISOLATED (feedback only)",
            file=sys.stderr,
        )
    verbose = getattr(args, "verbose", False)
    progress = progress_bar() if path.is_dir() and (verbose or sys.stderr.isatty()) else None
    try:
        reports = grade_path(
            path,
            jobs=args.jobs,
            seed=seed,
            sandbox=sandbox,
            progress=progress,
            case_timeout=args.timeout,
            exercise=args.exercise,
        )
    except FileNotFoundError as exc:
        print(f"dhlab grade: error: {exc}", file=sys.stderr)
        return 2
    _print_reports(reports, args, path.is_file())
    # the record: written here, by the grader, after every sandbox has ended
    wants = [x for x in (args.csv, args.long_csv, args.feedback_dir, args.gradescope) if x]
    isolated = all(r.isolated is not False for r in reports)
    if wants and not isolated and not args.no_sandbox:
        print(f"dhlab grade: {NO_GRADEBOOK}", file=sys.stderr)
        return 1
    if args.csv:
        _gradebook.write_csv(reports, args.csv)
    if args.long_csv:
        _gradebook.write_long_csv(reports, args.long_csv)
    if args.feedback_dir:
        _gradebook.write_feedback_dir(reports, args.feedback_dir)
    if args.gradescope:
        _gradebook.write_gradescope(reports, args.gradescope)
    return 1 if any(r.problems for r in reports) else 0


def run_autograder(args) -> int:
    """``dhlab autograder EXERCISE -o autograder.zip``: build a Gradescope autograder for one exercise.

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    int
        The exit status, 0.

    Examples
    --------
    >>> from dhlab.cli import build_parser
    >>> run_autograder(build_parser().parse_args(["autograder", "ex99", "-o", "x.zip"]))
    Traceback (most recent call last):
    ...
    ValueError: unknown exercise 'ex99': the exercises are ex01, ...
    """
    from dhlab.grading._release import build_autograder

    out = build_autograder(args.exercise, args.output, seed=args.seed)
    print(f"wrote {out}")
    return 0


def run_release(args) -> int:
    """``dhlab release FOLDER -o OUT``: write the student notebooks of a folder without their
    solution cells.

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    int
        The exit status, 0.

    Examples
    --------
    >>> from dhlab.cli import build_parser
    >>> run_release(build_parser().parse_args(["release", "no_such_folder", "-o", "out"]))
    Traceback (most recent call last):
    ...
    FileNotFoundError: no_such_folder: no .ipynb notebooks here
    """
    from dhlab.grading._release import release

    paths = release(args.folder, args.output)
    for p in paths:
        print(f"wrote {p}")
    return 0

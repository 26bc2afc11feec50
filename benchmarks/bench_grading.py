"""Grading speed: a class of 60 students x 4 exercises, each notebook in its own sandbox.

Builds a folder ``<student>_exNN.ipynb`` from the reference solutions of ex04-ex07 (every
fifth student hands in the untouched notebook instead), grades it with ``grade_path`` on
``--jobs`` cores, checks every solution got full marks and every untouched notebook 0, and
prints the wall time and notebooks per second. Run:
``.venv/bin/python benchmarks/bench_grading.py [--students 60] [--jobs 2]``.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from dhlab.grading import bwrap_available, grade_path

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = ("ex04_planar_2r", "ex05_scara", "ex06_elbow_3r", "ex07_spherical_wrist")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--students", type=int, default=60)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        sub = Path(tmp)
        for s in range(args.students):
            for name in EXERCISES:
                src = ROOT / "exercises" / ("" if s % 5 == 4 else "solutions") / f"{name}.ipynb"
                shutil.copy(src, sub / f"student{s:02d}_{name[:4]}.ipynb")
        start = time.perf_counter()
        reports = grade_path(sub, jobs=args.jobs, seed=2026)
        elapsed = time.perf_counter() - start
    full = sum(r.score == r.max_score for r in reports)
    zero = sum(r.score == 0 for r in reports)
    expected_zero = len(EXERCISES) * sum(s % 5 == 4 for s in range(args.students))
    assert full == len(reports) - expected_zero and zero == expected_zero, (full, zero)
    print(
        f"{len(reports)} notebooks ({args.students} students x {len(EXERCISES)} exercises), -j{args.jobs}, "
        f"isolated={bwrap_available()}: {elapsed:.1f} s, {len(reports) / elapsed:.1f} notebooks/s; "
        f"{full} full marks, {zero} untouched at 0"
    )


if __name__ == "__main__":
    main()

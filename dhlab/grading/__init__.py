"""Graded exercises: check a notebook's functions, grade saved notebooks.

A student runs ``dhlab.grading.check("ex04", globals())`` in the exercise notebook and reads
the feedback; an instructor runs ``dhlab grade submissions/`` (or :func:`grade_path`). Each
exercise (:mod:`dhlab.grading.exercises`) defines its tasks, points and seeded cases; the
reference answers come from dhlab in the grader's process, while the student's code runs in a
sandboxed subprocess with dhlab's own solvers for that exercise disabled
(:mod:`dhlab.grading._sandbox`, :mod:`dhlab.grading._disable`).
"""

from ._disable import SolverDisabled
from ._grade import GradeReport, check, grade_notebook, grade_path
from ._notebook import NotebookError
from .exercises import EXERCISES, get_exercise

__all__ = ["check", "grade_notebook", "grade_path", "GradeReport", "NotebookError", "SolverDisabled",
           "EXERCISES", "get_exercise"]

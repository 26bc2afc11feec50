"""Graded exercises: check a notebook's functions, grade saved notebooks.

A student runs ``dhlab.grading.check("ex04", globals())`` in the exercise notebook and reads
the feedback on the practice cases; an instructor runs ``dhlab grade submissions/`` (or
:func:`grade_path`). Each exercise (:mod:`dhlab.grading.exercises`) defines its tasks, points,
case generators and the allow-list of dhlab modules its sandbox sees. The reference answers
and the hidden graded cases stay in the grader's process; each notebook runs in its own
bubblewrap sandbox (:mod:`dhlab.grading._sandbox`) that sees an allow-listed copy of dhlab
(:mod:`dhlab.grading._view`) and sends back plain JSON (:mod:`dhlab.grading._child`).
"""

from ._exercise import Exercise, Task
from ._grade import GradeReport, Limits, check, grade_notebook, grade_path, graded_seed
from ._notebook import NotebookError
from ._sandbox import bwrap_available
from .exercises import EXERCISES, get_exercise

__all__ = [
    "check",
    "grade_notebook",
    "grade_path",
    "graded_seed",
    "GradeReport",
    "NotebookError",
    "Limits",
    "EXERCISES",
    "get_exercise",
    "Exercise",
    "Task",
    "bwrap_available",
]

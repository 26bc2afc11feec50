"""The course's graded exercises, one module per exercise notebook ``exercises/exNN_name.ipynb``."""

from . import (ex01_transforms, ex02_dh_table, ex03_fk, ex04_planar_2r, ex05_scara, ex06_elbow_3r,
               ex07_spherical_wrist, ex08_quintic, ex09_classify, ex10_jacobian_2r)

__all__ = ["EXERCISES", "get_exercise"]

EXERCISES = {m.EXERCISE.id: m.EXERCISE for m in (
    ex01_transforms, ex02_dh_table, ex03_fk, ex04_planar_2r, ex05_scara, ex06_elbow_3r,
    ex07_spherical_wrist, ex08_quintic, ex09_classify, ex10_jacobian_2r)}


def get_exercise(exercise_id: str):
    """The :class:`~dhlab.grading._exercise.Exercise` called ``exercise_id`` (e.g. ``"ex04"``)."""
    try:
        return EXERCISES[exercise_id]
    except KeyError:
        raise ValueError(f"unknown exercise {exercise_id!r}: the exercises are {', '.join(EXERCISES)}") from None

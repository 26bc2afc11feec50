"""Exercises, tasks and cases: what is graded, and how an answer is compared.

An :class:`Exercise` is a list of :class:`Task` objects, one per student function. Each task
makes its seeded random :class:`Case` objects (the reference answer is computed here, in
the grader, never in the student's process) and compares the student's value with
``compare(got, case)``, which returns ``None`` when the answer is right and otherwise a
sentence saying what is wrong.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

__all__ = ["Case", "Task", "Exercise", "Wrong", "fmt", "as_array", "compare_array", "compare_scalar",
           "compare_solution_set", "compare_optional_solution", "unique_solutions", "compare_label", "wrap"]


class Wrong(ValueError):
    """Raised inside a comparison when the student's value cannot even be read."""


@dataclass
class Case:
    """One input of a task, with the reference answer.

    Attributes
    ----------
    args : tuple
        Passed to the student's function as ``f(*args)``.
    expected : object
        The reference answer (or whatever ``compare`` needs).
    label : str
        What the case is about, e.g. ``"unreachable: beyond a1 + a2"``.
    show : str
        How to print the input for the student, e.g. ``"x = 1.2, y = 0.3"``.
    hint : str
        A hint for this case; the task's hint is used when empty.
    """

    args: tuple
    expected: Any
    label: str = ""
    show: str = ""
    hint: str = ""
    show_expected: str = ""


@dataclass
class Task:
    """One student function, its points, its cases and its comparison."""

    function: str
    points: float
    summary: str
    make_cases: Callable[[np.random.Generator], list]
    compare: Callable[[Any, Case], "str | None"]
    hint: str = ""


@dataclass
class Exercise:
    """An exercise notebook: ``exercises/<notebook>.ipynb`` and its tasks.

    ``disable`` names the parts of dhlab the student's code may not use while it is graded
    (see :mod:`dhlab.grading._disable`).
    """

    id: str
    title: str
    notebook: str
    tasks: list
    disable: tuple = ()
    _cases: dict = field(default=None, repr=False)

    @property
    def max_score(self) -> float:
        return float(sum(t.points for t in self.tasks))

    def task(self, function: str) -> Task:
        return next(t for t in self.tasks if t.function == function)

    def cases(self) -> dict:
        """The seeded cases of every task, ``{function: [Case, ...]}`` (computed once)."""
        if self._cases is None:
            self._cases = {}
            for t in self.tasks:
                seed = zlib.crc32(f"{self.id}:{t.function}".encode())
                self._cases[t.function] = list(t.make_cases(np.random.default_rng(seed)))
        return self._cases


# --------------------------------------------------------------------------- formatting
def fmt(x, limit=300) -> str:
    """A short, readable rendering of a value for feedback (numbers to 4 decimals)."""
    if x is None or isinstance(x, (bool, str)):
        text = repr(x)
    elif isinstance(x, (int, float, np.floating, np.integer)):
        text = f"{float(x):.6g}"
    elif isinstance(x, dict):
        text = "{" + ", ".join(f"{k!r}: {fmt(v, limit)}" for k, v in x.items()) + "}"
    else:
        try:
            arr = np.asarray(x, dtype=float)
            if arr.size == 0:
                text = "[] (nothing)"
            else:
                text = np.array2string(arr, precision=4, suppress_small=True, separator=", ",
                                       max_line_width=10_000, floatmode="maxprec")
        except (TypeError, ValueError):
            if isinstance(x, (list, tuple)):
                text = "[" + ", ".join(fmt(v, limit) for v in x) + "]"
            else:
                text = repr(x)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit] + " ..."


def wrap(angle):
    """Angles wrapped to (-pi, pi]."""
    a = np.asarray(angle, dtype=float)
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def _describe(x) -> str:
    if isinstance(x, np.ndarray):
        return f"an array of shape {x.shape}"
    if isinstance(x, (list, tuple)):
        return f"a {type(x).__name__} of length {len(x)}"
    if isinstance(x, dict) and "__repr__" in x:
        return x["__repr__"]
    return f"{type(x).__name__} {fmt(x, 80)}"


def as_array(got, shape, what="the result") -> np.ndarray:
    """``got`` as a float array of ``shape``, or raise :class:`Wrong` saying what came back."""
    if got is None:
        raise Wrong(f"{what} is None: did you forget `return`?")
    try:
        arr = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        raise Wrong(f"expected numbers with shape {shape}, got {_describe(got)}") from None
    if arr.shape != tuple(shape):
        if arr.size == math.prod(shape):
            raise Wrong(f"expected shape {tuple(shape)}, got shape {arr.shape} (the right number "
                        "of values: reshape it)")
        raise Wrong(f"expected shape {tuple(shape)}, got {_describe(got)}")
    if not np.all(np.isfinite(arr)):
        raise Wrong("the result contains NaN or inf")
    return arr


# -------------------------------------------------------------------------- comparisons
def compare_array(shape, tol=1e-9):
    """Comparison of an array of fixed shape, to ``tol`` (absolute, per entry)."""
    def compare(got, case):
        arr = as_array(got, shape)
        err = np.max(np.abs(arr - np.asarray(case.expected, dtype=float)))
        if err > tol:
            return f"largest difference {err:.3g} (tolerance {tol:g})"
        return None
    return compare


def compare_scalar(tol=1e-9):
    def compare(got, case):
        if isinstance(got, (list, tuple, np.ndarray)) and np.size(got) == 1:
            got = np.asarray(got, dtype=float).ravel()[0]
        if got is None or isinstance(got, (str, bool, dict, list, tuple)):
            raise Wrong(f"expected one number, got {_describe(got)}")
        err = abs(float(got) - float(case.expected))
        if not err <= tol:
            return f"off by {err:.3g} (tolerance {tol:g})"
        return None
    return compare


def _distance(u, v, revolute):
    diff = np.asarray(u, dtype=float) - np.asarray(v, dtype=float)
    diff = np.where(revolute, wrap(diff), diff)
    return float(np.max(np.abs(diff)))


def _unique(rows, revolute, tol):
    out = []
    for r in rows:
        if all(_distance(r, o, revolute) > tol for o in out):
            out.append(r)
    return out


def unique_solutions(rows, revolute, tol=1e-6) -> list:
    """Rows with duplicates (revolute joints modulo 2 pi) removed, as lists of floats."""
    revolute = np.asarray(revolute, dtype=bool)
    return [np.asarray(r, dtype=float).tolist() for r in _unique([np.asarray(r, float) for r in rows], revolute, tol)]


def as_solutions(got, n) -> list:
    """A student's list of joint vectors, as a list of arrays of shape (n,)."""
    if got is None:
        raise Wrong("the result is None: return a list of solutions ([] when there is none)")
    if isinstance(got, np.ndarray) and got.size == 0:
        return []
    if isinstance(got, (list, tuple)) and len(got) == 0:
        return []
    try:
        arr = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        raise Wrong(f"expected a list of joint vectors of {n} numbers each, got {_describe(got)}") from None
    if arr.ndim == 1 and arr.size == n:
        raise Wrong(f"expected a list of solutions, got one joint vector: wrap it as [q], "
                    "since the task asks for every solution")
    if arr.ndim != 2 or arr.shape[1] != n:
        raise Wrong(f"expected a list of joint vectors of {n} numbers each, got {_describe(got)} "
                    f"(shape {arr.shape})")
    if not np.all(np.isfinite(arr)):
        raise Wrong("a solution contains NaN or inf: leave a solution out when it does not exist")
    return list(arr)


def compare_solution_set(revolute, tol=1e-6, name=None):
    """Comparison of solution sets: order-independent, revolute joints modulo 2 pi, duplicates ignored.

    ``name(q)`` (optional) names a solution's branch in the feedback, e.g. ``"elbow up"``.
    """
    revolute = np.asarray(revolute, dtype=bool)
    n = revolute.size

    def label(q):
        return f"{fmt(q)}" + (f" ({name(q)})" if name else "")

    def compare(got, case):
        G = _unique(as_solutions(got, n), revolute, tol)
        E = _unique([np.asarray(e, dtype=float) for e in case.expected], revolute, tol)
        missing = [e for e in E if all(_distance(e, g, revolute) > tol for g in G)]
        extra = [g for g in G if all(_distance(g, e, revolute) > tol for e in E)]
        if not missing and not extra:
            return None
        parts = []
        if not E:
            return f"there is no solution here, but {len(G)} came back: return []"
        if missing:
            parts.append(f"{len(missing)} of the {len(E)} expected solution(s) missing, e.g. q = "
                         + label(missing[0]))
        if extra:
            parts.append(f"{len(extra)} returned vector(s) are not solutions, e.g. q = {fmt(extra[0])}")
        return "; ".join(parts)
    return compare


def compare_optional_solution(revolute, tol=1e-6):
    """One joint vector, or None where the task says there is none."""
    revolute = np.asarray(revolute, dtype=bool)

    def compare(got, case):
        if case.expected is None:
            return None if got is None else "there is no solution here: return None"
        if got is None:
            return "a solution exists, but None came back"
        q = as_array(got, (revolute.size,))
        err = _distance(q, case.expected, revolute)
        return None if err <= tol else f"off by {err:.3g} (angles compared modulo 2 pi)"
    return compare


def compare_label(choices):
    """Comparison of a string label (or a tuple of labels), with the allowed choices listed."""
    def compare(got, case):
        exp = case.expected
        if isinstance(exp, tuple):
            if not isinstance(got, (list, tuple)) or len(got) != len(exp):
                raise Wrong(f"expected a tuple of {len(exp)} strings, got {_describe(got)}")
            got = tuple(got)
        elif not isinstance(got, str):
            raise Wrong(f"expected one of {choices}, got {_describe(got)}")
        if got != exp:
            return f"the right answer is {exp!r}; the choices are {choices}"
        return None
    return compare

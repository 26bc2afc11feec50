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

__all__ = [
    "Case",
    "Task",
    "Exercise",
    "ROBOT_MODULES",
    "Wrong",
    "fmt",
    "as_array",
    "compare_array",
    "compare_scalar",
    "compare_solution_set",
    "compare_optional_solution",
    "unique_solutions",
    "compare_label",
    "looks_like_degrees",
    "degrees_entries",
    "degrees_hint",
    "DEGREES_HINT",
    "wrap",
    "where_off",
    "joint_names",
]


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
    """One student function, its points, its cases and its comparison.

    ``make_cases(rng)`` returns the list of :class:`Case`; ``compare(got, case)`` returns None
    when ``got`` is right, else a sentence saying what is wrong (or raises :class:`Wrong`).
    ``got`` is always plain data: floats, lists, tuples, dicts, str, None and float64 arrays
    (sympy numbers and matrices, ints and float32 arrays were converted once, in the sandbox).
    """

    function: str
    points: float
    summary: str
    make_cases: Callable[[np.random.Generator], list]
    compare: Callable[[Any, Case], "str | None"]
    hint: str = ""


#: The dhlab modules every exercise that uses robots may show to the student's code.
ROBOT_MODULES = ("transforms", "units", "dh", "robot", "robot_file", "robots", "symbolic")


@dataclass
class Exercise:
    """An exercise notebook ``exercises/<notebook>.ipynb``: its tasks and what its sandbox sees.

    This is the whole format of an exercise module ``dhlab/grading/exercises/exNN_name.py``:
    it defines ``EXERCISE = Exercise(...)`` and is listed in ``exercises/__init__.py``.

    Attributes
    ----------
    id, title, notebook : str
        ``"ex04"``, a title, and the notebook's file stem ``"ex04_planar_2r"``.
    tasks : list of Task
        One per student function.
    dhlab_modules : tuple of str
        The allow-list of dhlab modules (``"transforms"``, ``"robot"``, a subpackage such as
        ``"ik"``; ``"robots"`` for the robot files) that exist in the sandbox. Anything not
        listed, and always the grader's reference code, is absent there (see
        :mod:`dhlab.grading._view`). :data:`ROBOT_MODULES` is the usual set without any solver.
        The default (None) is :data:`ROBOT_MODULES`.
    hidden_functions : tuple of str
        ``"module.function"`` cut out of an allowed module's copy (``"transforms.zyz_from_matrix"``).
    disable : tuple of str
        The first grader's list of forbidden parts (``"ik"``, ``"fk"``, ``"transforms"``,
        ``"zyz"``, ...), still accepted for exercise modules written for it: it is turned into
        ``dhlab_modules`` (the solvers were never on the allow-list).
    """

    id: str
    title: str
    notebook: str
    tasks: list
    dhlab_modules: tuple | None = None
    hidden_functions: tuple = ()
    disable: tuple = ()
    _cases: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        if self.dhlab_modules is None:
            mods = list(ROBOT_MODULES)
            if "fk" in self.disable:
                mods = ["transforms"]
            if "transforms" in self.disable:
                mods = []
            if "zyz" in self.disable:
                self.hidden_functions = (*self.hidden_functions, "transforms.zyz_from_matrix")
            self.dhlab_modules = tuple(mods)

    @property
    def max_score(self) -> float:
        return float(sum(t.points for t in self.tasks))

    def task(self, function: str) -> Task:
        return next(t for t in self.tasks if t.function == function)

    def cases(self, seed: int | None = None) -> dict:
        """The cases of every task, ``{function: [Case, ...]}`` (computed once per seed).

        ``seed=None`` gives the practice cases that :func:`dhlab.grading.check` shows in the
        notebook; the grader draws its cases from the instructor's seed instead, so a table of
        the practice answers earns nothing.
        """
        if seed not in self._cases:
            out = {}
            for t in self.tasks:
                key = zlib.crc32(f"{self.id}:{t.function}".encode())
                ss = np.random.SeedSequence(key if seed is None else [int(seed) & 0xFFFFFFFF, int(seed) >> 32, key, 1])
                out[t.function] = list(t.make_cases(np.random.default_rng(ss)))
            self._cases[seed] = out
        return self._cases[seed]


# --------------------------------------------------------------------------- formatting
def fmt(x, limit=300) -> str:
    """A short, readable rendering of a value for feedback (numbers to 4 decimals, no negative zeros).

    >>> fmt([-1e-17, 0.0, 0.7]), fmt(-0.0)
    ('[0. , 0. , 0.7]', '0')
    """
    if x is None or isinstance(x, (bool, str)):
        text = repr(x)
    elif isinstance(x, (int, float, np.floating, np.integer)):
        text = f"{float(x) + 0.0:.6g}"  # + 0.0: no "-0"
    elif isinstance(x, dict):
        text = "{" + ", ".join(f"{k!r}: {fmt(v, limit)}" for k, v in x.items()) + "}"
    else:
        try:
            arr = np.asarray(x, dtype=float)
            if arr.size == 0:
                text = "[] (nothing)"
            else:
                text = np.array2string(
                    np.round(arr, 4) + 0.0,  # no "-0." for a tiny negative number
                    precision=4,
                    suppress_small=True,
                    separator=", ",
                    max_line_width=10_000,
                    floatmode="maxprec",
                )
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
    if arr.shape != tuple(shape) and len(shape) == 1 and arr.size == shape[0] and max(arr.shape) == arr.size:
        arr = arr.reshape(shape)  # a column or row vector (a sympy Matrix) is a vector
    if arr.shape != tuple(shape):
        if arr.size == math.prod(shape):
            raise Wrong(
                f"expected shape {tuple(shape)}, got shape {arr.shape} (the right number of values: reshape it)"
            )
        raise Wrong(f"expected shape {tuple(shape)}, got {_describe(got)}")
    if not np.all(np.isfinite(arr)):
        raise Wrong(
            "your answer contains NaN or inf: a square root or arccos of a value out of range, or a division by zero?"
        )
    return arr


# -------------------------------------------------------------------------- comparisons
def where_off(got, expected, tol, names=None, unit="") -> str:
    """Which entries are off: ``"q2 matches, q1 is off by 0.52 rad"`` or ``"entry [1, 3] is off by 0.2"``.

    >>> where_off([1.52, 2.0], [1.0, 2.0], 1e-6, ["q1", "q2"], unit="rad")
    'q2 matches, q1 is off by 0.52 rad'
    >>> where_off([[0.0, 0.2]], [[0.0, 0.0]], 1e-6)
    '1 of 2 entries differ; the largest, entry [0, 1], is off by 0.2'
    """
    d = np.abs(np.asarray(got, dtype=float) - np.asarray(expected, dtype=float))
    unit = f" {unit}" if unit else ""
    if d.ndim == 1 and names is not None:
        ok = [names[i] for i in range(d.size) if d[i] <= tol]
        bad = [f"{names[i]} is off by {d[i]:.3g}{unit}" for i in range(d.size) if d[i] > tol]
        return (", ".join(ok) + (" match" if len(ok) > 1 else " matches") + ", " if ok else "") + ", ".join(bad)
    idx = np.unravel_index(int(np.argmax(d)), d.shape)
    n_bad = int(np.sum(d > tol))
    where = f"entry {list(map(int, idx))}" if d.ndim else "the value"
    return f"{n_bad} of {d.size} entries differ; the largest, {where}, is off by {float(d[idx]):.3g}{unit}"


def _transform_parts(arr, exp, tol) -> str:
    """For 4x4 transforms: is it the rotation, the translation or the last row that is off."""
    parts = []
    for what, sl in (
        ("the rotation R", np.s_[:3, :3]),
        ("the translation p", np.s_[:3, 3]),
        ("the last row", np.s_[3]),
    ):
        err = float(np.max(np.abs(arr[sl] - exp[sl])))
        parts.append(f"{what} matches" if err <= tol else f"{what} is off by {err:.3g}")
    return ", ".join(parts)


def compare_array(shape, tol=1e-9):
    """Comparison of an array of fixed shape: accepted when every entry is within ``tol`` (absolute)."""

    def compare(got, case):
        arr = as_array(got, shape)
        exp = np.asarray(case.expected, dtype=float)
        err = float(np.max(np.abs(arr - exp)))
        if err <= tol:
            return None
        detail = _transform_parts(arr, exp, tol) if tuple(shape) == (4, 4) else where_off(arr, exp, tol)
        return f"{detail} (accepted: every entry within {tol:g})"

    return compare


def compare_scalar(tol=1e-9):
    """One number, accepted within ``tol`` (absolute)."""

    def compare(got, case):
        if isinstance(got, (list, tuple, np.ndarray)) and np.size(got) == 1:
            got = np.asarray(got, dtype=float).ravel()[0]
        if got is None or isinstance(got, (str, bool, dict, list, tuple, np.ndarray)):
            raise Wrong(f"expected one number, got {_describe(got)}")
        err = abs(float(got) - float(case.expected))
        if not err <= tol:
            return f"off by {err:.3g} (accepted: within {tol:g})"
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
    if arr.ndim == 3 and len(arr) and arr[0].size == n and max(arr.shape[1:]) == n:
        arr = arr.reshape(len(arr), n)  # a list of column or row vectors (sympy matrices)
    if arr.ndim == 1 and arr.size == n:
        raise Wrong(
            "expected a list of solutions, got one joint vector: wrap it as [q], since the task asks for every solution"
        )
    if arr.ndim != 2 or arr.shape[1] != n:
        raise Wrong(f"expected a list of joint vectors of {n} numbers each, got {_describe(got)} (shape {arr.shape})")
    if not np.all(np.isfinite(arr)):
        raise Wrong(
            "your answer contains NaN or inf: is the target out of reach? Return [] when there is no "
            "solution, and leave out a solution that does not exist"
        )
    return list(arr)


def joint_names(n) -> list:
    return [f"q{i + 1}" for i in range(n)]


def _closest(g_list, e, revolute):
    return min(g_list, key=lambda g: _distance(g, e, revolute)) if g_list else None


def looks_like_degrees(got, expected, revolute, tol=1e-6) -> bool:
    """True when the joint vectors ``got`` are ``expected`` with the revolute joints in degrees.

    >>> looks_like_degrees([[90.0, 0.5]], [[math.pi / 2, 0.5]], [True, False])
    True
    >>> looks_like_degrees([[1.0, 0.5]], [[math.pi / 2, 0.5]], [True, False])
    False
    """
    return bool(degrees_entries(got, expected, revolute, tol))


def degrees_entries(got, expected, revolute, tol=1e-6) -> list:
    """Indices of the entries that are in degrees, for the first vector of ``got`` that is an
    ``expected`` one with those entries in degrees; ``[]`` when none is.

    Every revolute entry converted, or only those beyond 2 pi (one angle in degrees, the
    others in radians): the first conversion that gives an expected vector counts.

    >>> degrees_entries([[0.1, 0.2, 85.9]], [[0.1, 0.2, 1.5]], [True] * 3, tol=1e-3)
    [2]
    >>> degrees_entries([[5.73, 11.46]], [[0.1, 0.2]], [True, True], tol=1e-3)
    [0, 1]
    >>> degrees_entries([[0.1, 7.0]], [[0.1, 0.2]], [True, True])
    []
    """
    revolute = np.asarray(revolute, dtype=bool)
    if not revolute.any():
        return []
    for g in got:
        g = np.asarray(g, dtype=float)
        big = revolute & (np.abs(g) > 2 * math.pi)
        if not big.any():
            continue
        for which in (revolute, big):
            back = np.where(which, np.radians(g), g)
            if any(_distance(back, e, revolute) <= max(tol, 1e-4) for e in expected):
                return [int(i) for i in np.flatnonzero(which)]
    return []


DEGREES_HINT = "your angles look like degrees: return radians (np.radians(...))"


def degrees_hint(got, expected, revolute, tol, names) -> str:
    """:data:`DEGREES_HINT`, naming the entries when only some are in degrees; '' when none is.

    >>> degrees_hint([[0.1, 0.2, 85.9]], [[0.1, 0.2, 1.5]], [True] * 3, 1e-3, ["phi", "theta", "psi"])
    'psi looks like degrees: return radians (np.radians(...))'
    """
    idx = degrees_entries(got, expected, revolute, tol)
    if not idx:
        return ""
    if len(idx) == int(np.sum(revolute)):
        return DEGREES_HINT
    which = ", ".join(names[i] for i in idx)
    return f"{which} {'looks' if len(idx) == 1 else 'look'} like degrees: return radians (np.radians(...))"


def quiet_residual(residual, q, case):
    """``residual(q, case)`` without :class:`dhlab.DegreesWarning` lines on stderr.

    The residual runs FK on the student's answer; angles in degrees would warn once per case
    (a flood in the grader's log). The feedback names them instead (:func:`degrees_hint`).
    """
    import warnings

    from ..units import DegreesWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DegreesWarning)
        return residual(q, case)


def compare_solution_set(revolute, tol=1e-6, name=None, residual=None, family=None, labels=None):
    """Comparison of solution sets: order-independent, revolute joints modulo 2 pi, duplicates ignored.

    Accepted when every expected solution is returned (each joint within ``tol``; revolute
    joints modulo 2 pi) and nothing else is. ``labels`` names the entries in the feedback
    (default ``q1, q2, ...``), e.g. ``["q4", "q5", "q6"]`` for wrist joints or
    ``["theta1", "m"]`` when an entry is not a joint.

    ``name(q)`` (optional) names a solution's branch in the feedback, e.g. ``"elbow up"``;
    ``residual(q, case)`` says how far a returned vector misses the target (e.g. ``"FK of your
    answer lands 0.8 m from the target"``) or None when it reaches it; ``family(case)`` is True
    at a singular pose where the solutions form a free family: there any set of distinct vectors
    that all pass ``residual`` (FK or rotation equivalence), as many as the expected branches,
    is accepted, whichever members it picks.
    """
    revolute = np.asarray(revolute, dtype=bool)
    n = revolute.size
    names = joint_names(n) if labels is None else [str(x) for x in labels]
    if len(names) != n:
        raise ValueError(f"labels: {len(names)} names for {n} entries; give one per entry")

    def label(q):
        return f"{fmt(q)}" + (f" ({name(q)})" if name else "")

    def compare(got, case):
        G = _unique(as_solutions(got, n), revolute, tol)
        E = _unique([np.asarray(e, dtype=float) for e in case.expected], revolute, tol)
        if not E:
            if not G:
                return None
            raw = len(as_solutions(got, n))
            came = f"{raw} came back" + (f" ({len(G)} distinct)" if raw != len(G) else "")
            return f"there is no solution here, but {came}: return []"
        if family is not None and family(case) and residual is not None:
            off = [(g, quiet_residual(residual, g, case)) for g in G]
            bad = [(g, r) for g, r in off if r]
            if not G:
                return f"a singular pose with a family of solutions, but nothing came back: return one member, e.g. q = {label(E[0])}"
            if bad:
                hint = degrees_hint([g for g, _ in bad], E, revolute, tol, names)
                return f"{len(bad)} returned vector(s) are not solutions, e.g. q = {fmt(bad[0][0])}: {bad[0][1]}" + (
                    f"; {hint}" if hint else ""
                )
            if len(G) < len(E):
                return (
                    f"{len(E)} distinct solutions expected here (one per branch), {len(G)} came back, e.g. "
                    f"q = {label(E[0])} is missing (any member of its family is accepted)"
                )
            return None
        missing = [e for e in E if all(_distance(e, g, revolute) > tol for g in G)]
        extra = [g for g in G if all(_distance(g, e, revolute) > tol for e in E)]
        if not missing and not extra:
            return None
        parts = []
        if missing:
            text = f"{len(missing)} of the {len(E)} expected solution(s) missing, e.g. q = " + label(missing[0])
            near = _closest(extra, missing[0], revolute)
            if near is not None:
                d = np.abs(np.where(revolute, wrap(near - missing[0]), near - missing[0]))
                text += f"; your closest, q = {fmt(near)}: " + where_off(d, np.zeros(n), tol, names, unit="")
            parts.append(text)
        if extra:
            text = f"{len(extra)} returned vector(s) are not solutions, e.g. q = {fmt(extra[0])}"
            why = quiet_residual(residual, extra[0], case) if residual is not None else None
            parts.append(text + (f": {why}" if why else ""))
            hint = degrees_hint(extra, E, revolute, tol, names)
            if hint:
                parts.append(hint)
        return "; ".join(parts) + f" (accepted: each joint within {tol:g}, angles modulo 2 pi)"

    return compare


def compare_optional_solution(revolute, tol=1e-6):
    """One joint vector, or None where the task says there is none; joints within ``tol``, angles modulo 2 pi."""
    revolute = np.asarray(revolute, dtype=bool)
    names = joint_names(revolute.size)

    def compare(got, case):
        if case.expected is None:
            return None if got is None else "there is no solution here: return None"
        if got is None:
            return "a solution exists, but None came back"
        q = as_array(got, (revolute.size,))
        err = _distance(q, case.expected, revolute)
        if err <= tol:
            return None
        diff = q - np.asarray(case.expected, dtype=float)
        d = np.abs(np.where(revolute, wrap(diff), diff))
        text = (
            where_off(d, np.zeros_like(d), tol, names, unit="rad" if revolute.all() else "")
            + " (angles compared modulo 2 pi)"
        )
        return text + ("; " + DEGREES_HINT if looks_like_degrees([q], [case.expected], revolute, tol) else "")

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

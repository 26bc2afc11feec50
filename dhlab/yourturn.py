"""The notebooks' "your turn" cells: compare a student's answer with dhlab's value, kindly.

A "your turn" cell leaves the answer as ``None`` or ``...`` (or a function whose body is
still ``...``, so it returns ``None``); the check cell after it calls :func:`check` with the
student's value and the value dhlab computes there. Until the student writes something it
prints ``not done yet`` and never raises, so the notebooks run from top to bottom untouched
(and under nbval). Once there is an answer it prints ``correct`` or what is wrong: the
shape or type it expected, which entry is off and by how much, and which numbers look like
degrees where radians were expected (the commonest slip). It never prints the expected
value: the student should find it, not copy it.

>>> check("c2", None, 0.5)
c2: not done yet (write your answer in the cell above, then run this cell again)
False
>>> check("c2", 0.5 + 1e-12, 0.5)
c2: correct
True
>>> check("wrist centre", [0.1, 0.2, 0.3], [0.1, 0.2, 0.4])
wrist centre: not yet right: entry [2] is off by 0.1 (1 of 3 entries differ)
False
>>> check("q1", 90.0, np.pi / 2, angles=True)
q1: not yet right; it looks like degrees: dhlab works in radians (np.radians(...))
False
>>> check("both theta1", [[3.0], [0.1]], [[0.1], [3.0]], unordered=True, angles=True)
both theta1: correct
True
>>> J = [[1.0, 0.0], [0.0, 2.0]]
>>> check("J qdot", [0.1, 0.05], [0.1, 0.1], apply=lambda qd: np.dot(J, qd))
J qdot: correct
True
>>> row = lambda r: np.array([np.cos(r[1]), r[0]])
>>> check("the row (a, alpha)", [0.5, 90.0], [0.0, 0.5], apply=row, angles=[False, True])
the row (a, alpha): not yet right: entry [0] is off by 0.448 (1 of 2 entries differ); entries [1] of your answer look like degrees: dhlab works in radians (np.radians(...))
False
>>> check("the classes", ["elbow-3R", "none"], ["elbow-3R", "planar-3R"])
the classes: not yet right: entry [1] ('none') is not the right name (1 of 2 names differ)
False
>>> check("p", "abc", [1.0, 2.0])
p: not yet right: expected numbers (an array of shape (2,)), got str 'abc'
False

The graded exercises (:mod:`dhlab.grading`) are the other kind of check: hidden cases, a
sandbox without dhlab's solvers, and points.
"""

from __future__ import annotations

import math

import numpy as np

from .transforms import wrap_angle as _wrap

__all__ = ["NOT_DONE", "ROUNDING", "TOLERANCE", "TASKS", "check", "check_task", "task"]

#: What an unanswered "your turn" cell reports.
NOT_DONE = "not done yet"
#: Largest accepted absolute difference per entry; a hand computation in float64 meets it easily.
TOLERANCE = 1e-6
#: Below this difference (and above TOLERANCE) the answer is called close: a rounded hand value.
ROUNDING = 1e-3


def check(
    name, answer, expected, *, atol=TOLERANCE, unordered=False, angles=False, apply=None, others=None, names=None
) -> bool:
    """Print whether ``answer`` equals dhlab's ``expected``; return True when it does.

    Parameters
    ----------
    name : str
        What the student computed, as the notebook calls it ("the wrist centre p_c").
    answer : number, array-like, str, list of str, ``...`` or None
        The student's value; ``None`` or ``...`` (or a list holding one, e.g. the results
        of a function whose body is still ``...``) means "not written yet".
    expected : number, array-like, str or list of str
        dhlab's value, of the shape the answer should have; strings (class or branch
        names) are compared exactly and in order. It is never printed.
    atol : float
        Largest accepted absolute difference per entry.
    unordered : bool
        ``answer`` and ``expected`` are sets of rows (e.g. several IK solutions): each row
        of the answer is matched to the nearest row of ``expected``, in any order.
    angles : bool or sequence of bool
        Compare modulo :math:`2\\pi`: every entry (True), or the entries of the last axis
        marked True (``[False, True, False, True]`` for a DH row (a, alpha, d, theta)).
        Those are angles in radians; numbers among them that look like degrees are named.
    apply : callable, optional
        Compare ``apply(answer)`` with ``expected`` instead of the answer itself, e.g. the
        hand velocity :math:`J\\dot q` of the student's joint rates, when any of several
        answers is right. ``angles`` then marks entries of the answer (not of ``apply``'s
        value, which is compared as it is): a wrong answer whose angles look like degrees
        is told so.
    others : dict, optional
        Right answers to other questions, by name (``{"the elbow-up solution": q_up}``): a
        wrong answer that equals one of them is told which one it is ("this is the
        elbow-up solution"), e.g. the other IK branch.
    names : sequence of str, optional
        Names of the entries of the answer's last axis (``["q1", "q2", "q3"]``), used instead of
        their indices when an entry is off ("q2 is off by 0.2 rad").

    Returns
    -------
    bool
        True when the answer is there and right; False (after a message) otherwise. It
        never raises for the student's answer, however malformed.

    Examples
    --------
    >>> check("q", ..., [0.1, 0.2])
    q: not done yet (write your answer in the cell above, then run this cell again)
    False
    >>> check("q", [0.1, 30.0], [0.1, np.radians(30.0)], angles=True)
    q: not yet right: entry [1] is off by 1.94 rad (1 of 2 entries differ); entries [1] look like degrees: dhlab works in radians (np.radians(...))
    False
    >>> check("q_down", [0.3, -1.2], [-0.9, 1.2], angles=True, others={"the elbow-up solution": [0.3, -1.2]})
    q_down: not yet right: your answer is the elbow-up solution, not the one asked for
    False
    >>> check("target 1", [0.2, 1.0, 0.3], [0.2, 1.2, 0.3], angles=[False, True, False], names=["q1", "q2", "q3"])
    target 1: not yet right: q2 is off by 0.2 rad (1 of 3 entries differ)
    False
    >>> check("z_ready", 1535.4, 1.5354)
    z_ready: not yet right: the value is off by 1.53e+03; it looks like millimetres: dhlab works in metres
    False
    >>> check("the class", "elbow 3R", "elbow-3R")
    the class: not yet right: your answer ('elbow 3R') is not the right name; write names exactly as dhlab.classify prints them: lower case, words joined by hyphens
    False
    >>> check("R", np.eye(2), np.eye(3))
    R: not yet right: expected shape (3, 3), got shape (2, 2)
    False
    """
    right, message = _verdict(answer, expected, atol=atol, unordered=unordered, angles=angles, apply=apply, names=names)
    if not right and others and not _missing(answer):
        for label, value in others.items():
            if _verdict(answer, value, atol=atol, unordered=unordered, angles=angles, apply=apply)[0]:
                message = f"not yet right: your answer is {label}, not the one asked for"
                break
    print(f"{name}: {message}")
    return right


def _missing(answer) -> bool:
    """True when nothing was written yet: ``...``, None, or a list holding one of them."""
    if answer is None or answer is Ellipsis:
        return True
    if isinstance(answer, (list, tuple)):
        return any(_missing(a) for a in answer)
    if isinstance(answer, np.ndarray) and answer.dtype == object:
        return any(_missing(a) for a in answer.ravel())
    return False


def _is_labels(expected) -> bool:
    """True when dhlab's value is a name or a list of names (compared as strings)."""
    if isinstance(expected, str):
        return True
    return isinstance(expected, (list, tuple)) and bool(expected) and all(isinstance(e, str) for e in expected)


def _verdict(answer, expected, *, atol, unordered, angles, apply, names=None):
    """``(right, message)`` for :func:`check`; the message never holds the expected value."""
    if _missing(answer):
        return False, f"{NOT_DONE} (write your answer in the cell above, then run this cell again)"
    if apply is not None:
        try:
            raw = np.asarray(answer, dtype=float)
            answer = apply(raw)
        except Exception as err:  # the student's answer, whatever it is, gets a sentence, not a traceback
            return False, f"not yet right: your answer cannot be used here ({type(err).__name__}: {err})"
        right, text = _verdict(answer, expected, atol=atol, unordered=unordered, angles=False, apply=None)
        if right or angles is False:
            return right, text
        try:
            hint = _degrees_hint(raw, np.broadcast_to(np.asarray(angles, dtype=bool), raw.shape))
        except ValueError:  # angles= of another shape than the answer: no hint
            hint = ""
        return False, text + hint.replace(" look like degrees", " of your answer look like degrees")
    if _is_labels(expected):
        return _labels(answer, expected)
    want = np.asarray(expected, dtype=float)
    got = _numbers(answer)
    if got is None:
        return False, f"not yet right: expected numbers (an array of shape {want.shape}), got {_show(answer)}"
    if got.shape != want.shape and _squeezed(got.shape) == _squeezed(want.shape):
        got = got.reshape(want.shape)  # a row or column vector for a vector
    if got.shape != want.shape:
        what = (
            f"{want.shape[0]} rows (solutions) of shape {want.shape[1:]}"
            if unordered and want.ndim
            else f"shape {want.shape}"
        )
        return False, f"not yet right: expected {what}, got shape {got.shape}"
    if not np.all(np.isfinite(got)):
        return False, "not yet right: your answer has NaN or inf entries"
    mask = np.broadcast_to(np.asarray(angles, dtype=bool), got.shape)
    diff = np.abs(np.where(mask, _wrap(got - want), got - want))
    order = None
    if unordered and got.ndim >= 1:
        order = _match(got, want, mask)
        diff = np.abs(np.where(mask, _wrap(got - want[order]), got - want[order]))
    if diff.size == 0 or float(diff.max()) <= atol:
        return True, "correct"
    k = np.unravel_index(int(np.argmax(diff)), diff.shape)
    if not diff.ndim:
        where = "the value"
    elif order is not None:
        where = f"row {k[0]} of your answer (matched to the nearest solution)" + (
            f", entry {list(map(int, k[1:]))}," if len(k) > 1 else ""
        )
    elif names is not None and len(names) == diff.shape[-1]:
        where = str(names[k[-1]]) + (f" of row {list(map(int, k[:-1]))}" if len(k) > 1 else "")
    else:
        where = f"entry {list(map(int, k))}"
    unit = " rad" if mask[k] else ""
    count = f" ({int(np.sum(diff > atol))} of {diff.size} entries differ)" if diff.ndim else ""
    hint = _degrees_hint(got, mask)
    if hint and not diff.ndim:  # the difference of a degrees value modulo 2 pi says nothing
        return False, "not yet right" + hint
    text = f"not yet right: {where} is off by {float(diff[k]):.3g}{unit}{count}"
    if float(diff.max()) < ROUNDING:
        text += "; that is close: it looks like rounding, so keep the full-precision value (no rounded numbers)"
    return False, text + (hint or _millimetres_hint(got, want, mask))


def _millimetres_hint(got, want, mask) -> str:
    """A sentence when the (length) answer is 1000 times dhlab's value: millimetres for metres."""
    lengths = ~mask & (np.abs(want) > 1e-9)
    if not np.any(lengths) or not np.allclose(got[lengths], 1000.0 * want[lengths], rtol=1e-3):
        return ""
    return "; it looks like millimetres: dhlab works in metres"


def _numbers(answer):
    """The answer as a float array, or None when it is not numbers (text, objects, ragged lists)."""
    if isinstance(answer, (str, bytes)):
        return None
    try:
        return np.asarray(answer, dtype=float)
    except Exception:  # TypeError, ValueError (ragged), or whatever an odd object raises
        return None


def _show(answer) -> str:
    """A short description of a value that is not what was expected: its type and repr."""
    try:
        text = repr(answer)
    except Exception:
        text = "?"
    return f"{type(answer).__name__} {text[:80]}"


def _squeezed(shape):
    return tuple(n for n in shape if n != 1)


def _match(got, want, mask):
    """For each row of ``got`` the index of the row of ``want`` it is compared with.

    Greedy on the largest per-row difference: the closest remaining pair first. A right
    answer (every row within the tolerance of a distinct solution) is always matched right.
    """
    g = got.reshape(len(got), -1)
    w = want.reshape(len(want), -1)
    m = mask.reshape(len(got), -1)
    d = g[:, None, :] - w[None, :, :]
    cost = np.abs(np.where(m[:, None, :], _wrap(d), d)).max(axis=2, initial=0.0)
    order = np.full(len(g), -1)
    for _ in range(len(g)):
        i, j = np.unravel_index(int(np.argmin(cost)), cost.shape)
        order[i] = j
        cost[i, :] = np.inf
        cost[:, j] = np.inf
    return order


def _degrees_hint(got, mask) -> str:
    """A sentence naming the angle entries that look like degrees (larger than 2 pi), or ''."""
    big = mask & (np.abs(got) > 2 * math.pi)
    if not np.any(big):
        return ""
    if not got.ndim:
        return "; it looks like degrees: dhlab works in radians (np.radians(...))"
    entries = ", ".join(str(list(map(int, k))) for k in np.argwhere(big)[:6])
    more = ", ..." if int(np.sum(big)) > 6 else ""
    return f"; entries {entries}{more} look like degrees: dhlab works in radians (np.radians(...))"


def _labels(answer, expected):
    """:func:`_verdict` for a name or a list of names (compared exactly, in order)."""
    one = isinstance(expected, str)
    want = [expected] if one else list(expected)
    if isinstance(answer, np.ndarray) and answer.dtype.kind == "U":
        answer = answer.tolist()  # np.array(["none", ...]) for a list of names
    if one and not isinstance(answer, str):
        return False, f"not yet right: expected a string (a name), got {_show(answer)}"
    if not one and not (isinstance(answer, (list, tuple)) and all(isinstance(a, str) for a in answer)):
        return False, f"not yet right: expected a list of {len(want)} strings (names), got {_show(answer)}"
    got = [answer] if one else list(answer)
    if len(got) != len(want):
        return False, f"not yet right: expected {len(want)} names, got {len(got)}"
    wrong = [k for k, (g, w) in enumerate(zip(got, want)) if g != w]
    if not wrong:
        return True, "correct"
    k = wrong[0]
    where = "your answer" if one else f"entry [{k}]"
    count = "" if one else f" ({len(wrong)} of {len(want)} names differ)"
    spelled = [k for k in wrong if got[k].strip().lower().replace(" ", "-") == want[k].lower()]
    spelling = (
        "; write names exactly as dhlab.classify prints them: lower case, words joined by hyphens" if spelled else ""
    )
    return False, f"not yet right: {where} ({got[k]!r}) is not the right name{count}{spelling}"


# --- tasks: the expected values of the notebooks' "your turn" cells, kept out of the notebooks ---

#: The registered "your turn" tasks: name -> function(**given) -> {part: (expected, check options)}.
#: They live in :mod:`dhlab.yourturn_tasks` (loaded by :func:`check_task` when first needed).
TASKS = {}


def task(name):
    """Register a "your turn" task under ``name`` (a decorator, used by :mod:`dhlab.yourturn_tasks`).

    The function takes the notebook's inputs by keyword and returns, for each part of the
    answer, ``(expected, options)``, where ``options`` are keywords of :func:`check`.

    >>> @task("demo: a square")
    ... def _square(x):
    ...     return {"x squared": (x * x, {})}
    >>> check_task("demo: a square", given={"x": 3.0}, **{"x squared": 9.0})
    x squared: correct
    True
    >>> del TASKS["demo: a square"]
    """

    def register(function):
        if name in TASKS:
            raise ValueError(f"task {name!r} is registered twice; give each task its own name")
        TASKS[name] = function
        return function

    return register


def check_task(name, *, given=None, **answers) -> bool:
    """Check a notebook's "your turn" answers against dhlab's values, which the notebook never sees.

    The expected values are computed by the task's function (in :mod:`dhlab.yourturn_tasks`)
    from the notebook's inputs ``given``; each answer is then checked by :func:`check`, which
    prints ``not done yet``, ``correct`` or what is off, and never the expected value.

    Parameters
    ----------
    name : str
        The task, e.g. ``"07: the spherical arm by hand"`` (see :data:`TASKS`).
    given : dict, optional
        The notebook's inputs the task needs (a target, a robot), by keyword.
    **answers
        The student's values, one per part, by the part's name (``theta1=theta1``).

    Returns
    -------
    bool
        True when every part is answered and right.

    >>> import numpy as np
    >>> check_task("04: c2 and the elbow-down solution", given={"target": [0.9, 1.1, 0.0]},
    ...            c2=None, q_down=None)
    c2: not done yet (write your answer in the cell above, then run this cell again)
    q_down: not done yet (write your answer in the cell above, then run this cell again)
    False
    """
    if not TASKS or name not in TASKS:
        from . import yourturn_tasks  # noqa: F401  (registers the tasks)
    if name not in TASKS:
        known = ", ".join(repr(k) for k in sorted(TASKS))
        raise KeyError(f"check_task: no task named {name!r}; the tasks are {known}")
    parts = TASKS[name](**(given or {}))
    unknown = sorted(set(answers) - set(parts))
    if unknown:
        raise TypeError(f"check_task({name!r}): no part named {unknown}; the parts are {sorted(parts)}")
    right = True
    for part, (expected, options) in parts.items():
        right &= check(part, answers.get(part), expected, **options)
    return bool(right)

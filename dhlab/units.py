"""Units at the edge: dhlab computes in radians and metres, and says so when a value looks like degrees.

Passing degrees to a radians API is the commonest student mistake: ``puma.fk([0, 45, 180, 0,
45, 0])`` is a valid pose, just not the one meant. A revolute joint value, an angle or a
joint limit whose magnitude exceeds one turn, :math:`|v| > 2\\pi`, is almost never meant
(a continuous joint can turn further, but its limits then say so, and those get the same
warning). Every place where values enter dhlab calls one of the checks below, so the test
and the message live here once:

- :func:`check_joint_values` for joint vectors (``fk``, ``frames``, ``ik(near=)``, plots, ...);
- :func:`check_angles` for angles of a target (``rpy``, ``zyz``, the angles of cylindrical and
  spherical coordinates);
- :func:`check_spec` for a robot description (``alpha``, ``theta``, limits, configurations).

The checks warn (:class:`DegreesWarning`), they never raise: the values stay legal input.
The common case costs one max over absolute values.

>>> import warnings, numpy as np
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     check_angles([0, 90, 0], "rpy")
>>> print(caught[0].message)
rpy = [0, 90, 0]: 90 is more than one turn (2 pi = 6.283): radians expected; did you mean np.radians([0, 90, 0])?
"""

from __future__ import annotations

import math
import sys
import warnings

import numpy as np

__all__ = [
    "DegreesWarning",
    "ONE_TURN",
    "TWO_TURNS",
    "check_joint_values",
    "check_angles",
    "check_target_angles",
    "check_spec",
]

ONE_TURN = 2.0 * math.pi * (1.0 + 1e-9)
"""The largest magnitude (rad) a revolute value or an angle may have without a warning: 2 pi
(plus a rounding margin, so that limits of exactly ±360° stay quiet)."""

TWO_TURNS = 4.0 * math.pi
"""The largest magnitude (rad) a revolute joint value may have without a warning, unless its
limits allow more: two turns. One turn would flag dhlab's own output: IK with ``limits=False``
returns the solutions of the equations unwrapped (a principal angle minus a DH offset, or the
sum of two angles at a wrist singularity), up to about 3 pi. A joint vector in degrees is still
caught as soon as one of its angles exceeds 12.6°.
"""

HINT = "radians expected; did you mean np.radians({})?"


class DegreesWarning(UserWarning):
    """A revolute joint value, an angle or a limit looks like degrees where radians are expected.

    Silence it (when the value is meant) with
    ``warnings.simplefilter("ignore", dhlab.DegreesWarning)``.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     check_target_angles([1, 0, 0], "cartesian", rpy=[0, 90, 0])
    >>> caught[0].category.__name__
    'DegreesWarning'
    """


def _fmt(values):
    """``[0, 45, 180]``: short numbers for a message (``%g``)."""
    return "[" + ", ".join(f"{v:g}" for v in np.ravel(values).tolist()) + "]"


def _warn(message):
    """Warn with the stack level of the first caller outside dhlab (the student's line)."""
    frame, level = sys._getframe(0), 1
    while frame is not None and frame.f_globals.get("__name__", "").partition(".")[0] == "dhlab":
        frame, level = frame.f_back, level + 1
    warnings.warn(message, DegreesWarning, stacklevel=level)


def check_joint_values(q, robot, name="q"):
    """Warn when a revolute value of ``q`` is larger than two turns (:data:`TWO_TURNS`) and
    outside the joint's limits.

    A joint whose limits reach further (a continuous joint) may take values up to its
    limits; prismatic values are lengths and never checked.

    Parameters
    ----------
    q : ndarray, shape (n,) or (N, n)
        Joint values, radians (revolute) and metres (prismatic); checked as they are.
    robot : Robot
        Gives ``is_prismatic`` and ``limits``.
    name : str
        What the values are called in the message (``q``, ``near``, ...).

    >>> import dhlab
    >>> check_joint_values(np.array([0.5, 3.0, 1.0]), dhlab.load_robot("spherical_rrp"))  # quiet
    """
    if q.ndim == 1:  # the hot path (one q): a max over a short list beats numpy's reductions
        if not q.size or max(map(abs, q.tolist())) <= TWO_TURNS:
            return
    elif not q.size or max(q.max(), -q.min()) <= TWO_TURNS:  # a batch: two reductions, no copy
        return
    lim = np.abs(np.asarray(robot.limits, dtype=float)).max(axis=1) * (1.0 + 1e-9)
    bound = np.where(robot.is_prismatic, np.inf, np.maximum(TWO_TURNS, lim))
    over = np.abs(q).reshape(-1, q.shape[-1]) > bound
    joints = np.flatnonzero(np.any(over, axis=0)) + 1
    if joints.size:
        shown = _fmt(q) if q.ndim == 1 else name
        _warn(
            f"{name}: {_joints_and_values(q, joints)}: more than two turns (4 pi = 12.57) and beyond the limits: "
            + HINT.format(shown)
        )


def _joints_and_values(q, joints):
    """ "revolute joint 2 = 45, joint 3 = 180" (each joint with its own value; of a batch, the
    value of largest magnitude, "reaches").

    >>> _joints_and_values(np.array([0, 45, 180.0]), np.array([2, 3]))
    'revolute joint 2 = 45, joint 3 = 180'
    >>> _joints_and_values(np.array([[0, 1.0], [0, -90.0]]), np.array([2]))
    'revolute joint 2 reaches -90'
    """
    rows = q.reshape(-1, q.shape[-1])
    values = [float(rows[int(np.argmax(np.abs(rows[:, j - 1]))), j - 1]) for j in joints]
    sign = " = " if q.ndim == 1 else " reaches "
    return "revolute " + ", ".join(f"joint {j}{sign}{v:g}" for j, v in zip(joints, values))


def check_angles(values, name):
    """Warn when an angle of ``values`` (radians) is larger than one turn in magnitude.

    >>> check_angles([3.14, 0, -1.57], "rpy")  # quiet
    """
    arr = np.asarray(values, dtype=float)
    if arr.size and max(map(abs, arr.ravel().tolist())) > ONE_TURN:  # a short list: faster than numpy
        worst = arr.ravel()[int(np.argmax(np.abs(arr)))]
        _warn(f"{name} = {_fmt(arr)}: {worst:g} is more than one turn (2 pi = 6.283): " + HINT.format(_fmt(arr)))


def check_target_angles(position, coords, rpy=None, zyz=None):
    """Warn (:class:`DegreesWarning`) on the angles of an IK target that look like degrees:
    ``rpy``, ``zyz`` and the angles of ``position`` in cylindrical (rho, phi, z) or spherical
    (r, theta, phi) coordinates.

    Parameters
    ----------
    position : array-like, shape (3,)
    coords : ``"cartesian"``, ``"cylindrical"`` or ``"spherical"``
    rpy, zyz : array-like, shape (3,), optional

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("error")
    ...     check_target_angles([1, 0.5, 0], "cylindrical", rpy=[0, 1.2, 0])  # radians: silent
    """
    for values, name in ((rpy, "rpy"), (zyz, "zyz")):
        if values is not None:
            check_angles(values, name)
    if coords == "cylindrical":
        check_angles(np.asarray(position, dtype=float)[1:2], "position phi (cylindrical)")
    elif coords == "spherical":
        check_angles(np.asarray(position, dtype=float)[1:3], "position theta, phi (spherical)")


class _Table:
    """``is_prismatic`` and ``limits`` of a spec in radians (what :func:`check_joint_values` reads)."""

    def __init__(self, spec):
        self.is_prismatic = np.array([row["type"] == "prismatic" for row in spec["joints"]])
        self.limits = np.array([row["limits"] for row in spec["joints"]], dtype=float)


def check_spec(spec, where):
    """Warn on the angles of a validated robot description (values in its file units).

    In radians (``Robot.from_dh`` and files with ``units: {angle: rad}``) every ``alpha``,
    ``theta``, revolute limit, revolute configuration value and base/tool ``rpy`` must be
    within one turn. A table in degrees is not checked: it cannot hold radians by mistake,
    and a revolute limit beyond ±360° there is real (the ABB IRB 140's axis 6 turns ±400°).

    Parameters
    ----------
    spec : dict
        As :func:`dhlab.robot_file.parse_spec` returns it.
    where : str
        The name warnings use (the file's path).

    Examples
    --------
    >>> import warnings
    >>> from dhlab.robot_file import parse_spec
    >>> table = {"name": "r", "convention": "standard", "units": {"length": "m", "angle": "rad"},
    ...          "joints": [{"type": "revolute", "a": 1, "alpha": 90, "d": 0, "theta": 0}]}
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     check_spec(parse_spec(table, "r.yaml"), "r.yaml")  # (parse_spec checks it too)
    >>> "joint 1: alpha = 90 is more than one turn" in str(caught[0].message)
    True
    """
    if spec["units"]["angle"] != "rad":
        return  # a table in degrees cannot be mistaken for radians (a limit of ±400° is a real robot's)
    fix = " (in a robot file: units: {angle: deg})"
    for i, row in enumerate(spec["joints"], start=1):
        for field in ("alpha", "theta"):
            if abs(row[field]) > ONE_TURN:
                _warn(
                    f"{where}: joint {i}: {field} = {row[field]:g} is more than one turn "
                    f"(2 pi = 6.283): " + HINT.format(f"{row[field]:g}") + fix
                )
        lim = row["limits"]
        if row["type"] == "revolute" and max(abs(lim[0]), abs(lim[1])) > ONE_TURN:
            _warn(
                f"{where}: joint {i} (revolute): limits {_fmt(lim)} rad are wider than ±360°: "
                + HINT.format(_fmt(lim))
                + fix
            )
    for key, q in (spec.get("configurations") or {}).items():
        check_joint_values(np.asarray(q, dtype=float), _Table(spec), f"{where}: configurations.{key}")
    for key in ("base", "tool"):
        t = spec.get(key)
        if t is not None and "rpy" in t:
            check_angles(t["rpy"], f"{where}: {key}.rpy")

"""Exercise 8: a quintic (5th-order polynomial) trajectory (Siciliano et al. 2009 sec. 4.2.1;
Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 7, quintic polynomial trajectories).

Rest to rest in time T, with :math:`\\tau = t / T`:

.. math::
    q(t) = q_0 + (q_1 - q_0)(10\\tau^3 - 15\\tau^4 + 6\\tau^5), \\quad
    \\max|\\dot q| = \\frac{15}{8}\\frac{|q_1 - q_0|}{T}, \\quad
    \\max|\\ddot q| = \\frac{10}{\\sqrt 3}\\frac{|q_1 - q_0|}{T^2}

The general coefficients come from a 6x6 linear solve of the boundary conditions. The
reference is the grader's own; the student's code runs with ``dhlab.trajectory`` disabled.
"""

from __future__ import annotations

import math

import numpy as np

from .._exercise import ROBOT_MODULES, Case, Exercise, Task, as_array, compare_array, compare_scalar, fmt

NAME = "ex08_quintic"


def quintic_coefficients(q0, v0, a0, q1, v1, a1, T):
    """c0..c5 of q(t) = sum c_k t^k meeting position, velocity and acceleration at t = 0 and t = T.

    Examples
    --------
    >>> np.round(quintic_coefficients(0, 0, 0, 1, 0, 0, 1), 9).tolist()  # 10 t^3 - 15 t^4 + 6 t^5
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0]
    """
    rows = []
    for t in (0.0, T):
        rows.append([t**k for k in range(6)])
        rows.append([k * t ** (k - 1) if k >= 1 else 0.0 for k in range(6)])
        rows.append([k * (k - 1) * t ** (k - 2) if k >= 2 else 0.0 for k in range(6)])
    A = np.array([rows[0], rows[1], rows[2], rows[3], rows[4], rows[5]])
    return np.linalg.solve(A, [q0, v0, a0, q1, v1, a1])


def quintic(q0, q1, T, t):
    """Rest-to-rest positions, velocities, accelerations at times t: three arrays of shape (len(t), n).

    Examples
    --------
    >>> q, qd, qdd = quintic([0.0], [1.0], 1.0, [0.0, 0.5, 1.0])
    >>> q.ravel().tolist(), qd.ravel().tolist()
    ([0.0, 0.5, 1.0], [0.0, 1.875, 0.0])
    """
    q0, q1, t = np.asarray(q0, float), np.asarray(q1, float), np.asarray(t, float)
    s = (t / T)[:, None]
    dq = q1 - q0
    return (
        q0 + dq * (10 * s**3 - 15 * s**4 + 6 * s**5),
        dq * (30 * s**2 - 60 * s**3 + 30 * s**4) / T,
        dq * (60 * s - 180 * s**2 + 120 * s**3) / T**2,
    )


def min_duration(q0, q1, vmax, amax):
    """The shortest T that keeps every joint within vmax and amax (rest to rest).

    Examples
    --------
    >>> min_duration([0.0], [1.0], vmax=1.0, amax=10.0)  # the peak speed 15 h / (8 T) decides
    1.875
    """
    dq = np.abs(np.asarray(q1, float) - np.asarray(q0, float))
    return float(np.max(np.maximum(15 * dq / (8 * vmax), np.sqrt(10 * dq / (math.sqrt(3) * amax)))))


def _coef_cases(rng):
    out = [
        Case(
            (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0),
            quintic_coefficients(0, 0, 0, 1, 0, 0, 1),
            label="rest to rest, unit",
            show="q0 = 0, v0 = a0 = 0, q1 = 1, v1 = a1 = 0, T = 1",
        )
    ]
    for i in range(19):
        args = tuple(float(v) for v in rng.uniform(-2, 2, 6)) + (float(rng.uniform(0.5, 3)),)
        if i < 5:
            args = (args[0], 0.0, 0.0, args[3], 0.0, 0.0, args[6])
        names = ("q0", "v0", "a0", "q1", "v1", "a1", "T")
        out.append(
            Case(args, quintic_coefficients(*args), show=", ".join(f"{k} = {v:.4f}" for k, v in zip(names, args)))
        )
    return out


def _traj_cases(rng):
    out = []
    for i in range(20):
        n, m = int(rng.integers(1, 7)), int(rng.integers(2, 40))
        q0, q1, T = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n), float(rng.uniform(0.5, 4))
        if i == 0:
            q1 = q0.copy()
        t = np.linspace(0, T, m)
        out.append(
            Case(
                (q0, q1, T, t),
                quintic(q0, q1, T, t),
                label="q0 = q1: no motion" if i == 0 else "",
                show=f"q0 = {fmt(q0)}, q1 = {fmt(q1)}, T = {T:.4f}, t = {m} times from 0 to T",
            )
        )
    return out


def _compare_traj(got, case):
    m, n = len(case.args[3]), len(case.args[0])
    if not isinstance(got, (list, tuple)) or len(got) != 3:
        return f"expected a tuple (q, qd, qdd) of three arrays of shape ({m}, {n}), got {fmt(got, 80)}"
    for name, g, e in zip(("q", "qd", "qdd"), got, case.expected):
        arr = as_array(g, (m, n), what=name)
        err = np.max(np.abs(arr - e))
        if err > 1e-9:
            return f"{name} is off by up to {err:.3g}" + (
                "; remember the chain rule: d/dt = (1/T) d/dtau" if name != "q" else ""
            )
    return None


def _duration_cases(rng):
    out = []
    for i in range(20):
        n = int(rng.integers(1, 7))
        q0, q1 = rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)
        if i == 0:
            q1 = q0.copy()
        vmax, amax = float(rng.uniform(0.5, 3)), float(rng.uniform(0.5, 10))
        out.append(
            Case(
                (q0, q1, vmax, amax),
                min_duration(q0, q1, vmax, amax),
                label="q0 = q1: T = 0" if i == 0 else "",
                show=f"q0 = {fmt(q0)}, q1 = {fmt(q1)}, vmax = {vmax:.4f}, amax = {amax:.4f}",
            )
        )
    return out


EXERCISE = Exercise(
    id="ex08",
    title="A quintic trajectory",
    notebook=NAME,
    dhlab_modules=ROBOT_MODULES,
    tasks=[
        Task(
            "quintic_coefficients",
            3,
            "the six coefficients from the boundary conditions",
            _coef_cases,
            compare_array((6,), 1e-8),
            hint="write q, q' and q'' at t = 0 and t = T as six linear equations "
            "in c0..c5 and solve them with np.linalg.solve",
        ),
        Task(
            "quintic",
            4,
            "positions, velocities, accelerations of a rest-to-rest quintic",
            _traj_cases,
            _compare_traj,
            hint="tau = t / T, s = 10 tau^3 - 15 tau^4 + 6 tau^5, q = q0 + (q1 - q0) s",
        ),
        Task(
            "min_duration",
            3,
            "the shortest duration within the velocity and acceleration limits",
            _duration_cases,
            compare_scalar(1e-9),
            hint="peak |qd| = 15/8 |dq| / T and peak |qdd| = 10/sqrt(3) |dq| / T^2: solve each for T, "
            "take the largest over both limits and all joints",
        ),
    ],
)

"""Exercise 2: write the DH table of a drawn robot (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 3).

A table is graded by what it does, not by its entries: the position of its tool point (the
origin of the last DH frame) is compared with the hidden robot's at the home pose and at
random joint vectors, so every equivalent table gets the points.
"""

from __future__ import annotations

import math

import numpy as np

from ...dh import standard_link
from .._exercise import Case, Exercise, Task, Wrong, fmt

NAME = "ex02_dh_table"
PI = math.pi

# The hidden robots the notebook draws (type, a, alpha, d, theta), metres and radians.
SCARA = [("R", 0.4, 0.0, 0.5, 0.0), ("R", 0.3, PI, 0.0, 0.0), ("P", 0.0, 0.0, 0.0, 0.0)]
ELBOW = [("R", 0.0, PI / 2, 0.4, 0.0), ("R", 0.35, 0.0, 0.0, 0.0), ("R", 0.3, 0.0, 0.0, 0.0)]


def tool_point(rows, q):
    """Origin of the last DH frame for the rows ``(type, a, alpha, d, theta)`` at q, shape (3,).

    Examples
    --------
    >>> tool_point([("R", 1, 0, 0, 0), ("R", 1, 0, 0, 0)], [0, np.pi / 2]).round(12).tolist()
    [1.0, 1.0, 0.0]
    """
    T = np.eye(4)
    for (kind, a, alpha, d, theta), qi in zip(rows, q):
        T = T @ (standard_link(a, alpha, d + qi, theta) if kind == "P" else standard_link(a, alpha, d, theta + qi))
    return T[:3, 3]


def _read_table(got, n):
    if not isinstance(got, (list, tuple)) or len(got) != n:
        raise Wrong(f"expected a list of {n} rows (type, a, alpha, d, theta), got {fmt(got)}")
    rows = []
    for i, row in enumerate(got, 1):
        if not isinstance(row, (list, tuple)) or len(row) != 5:
            raise Wrong(f"row {i} must be (type, a, alpha, d, theta), got {fmt(row)}")
        kind = row[0]
        if kind not in ("R", "P"):
            raise Wrong(f"row {i}: the type must be 'R' (revolute) or 'P' (prismatic), got {kind!r}")
        try:
            nums = [float(v) for v in row[1:]]
        except (TypeError, ValueError):
            raise Wrong(f"row {i}: a, alpha, d, theta must be numbers (metres, radians), got {fmt(row)}") from None
        if not all(math.isfinite(v) for v in nums):
            raise Wrong(f"row {i} contains NaN or inf")
        rows.append((kind, *nums))
    return rows


def _cases(hidden, sampler):
    def make(rng):
        qs = [np.zeros(len(hidden))] + [sampler(rng) for _ in range(30)]
        return [
            Case(
                (),
                (q, tool_point(hidden, q)),
                label="home pose q = 0" if i == 0 else "random q",
                show=f"q = {fmt(q)}",
                show_expected=f"tool point at {fmt(tool_point(hidden, q))}",
            )
            for i, q in enumerate(qs)
        ]

    return make


def _compare(hidden):
    types = "".join(r[0] for r in hidden)

    def compare(got, case):
        rows = _read_table(got, len(hidden))
        got_types = "".join(r[0] for r in rows)
        if got_types != types:
            return f"the joint types are {got_types}, the robot's are {types}"
        q, p = case.expected
        mine = tool_point(rows, q)
        err = float(np.max(np.abs(mine - p)))
        if err <= 1e-6:
            return None
        msg = f"your table puts the tool point at {fmt(mine)} (off by {err:.3g} m)"
        if np.any(q):
            home_ok = np.max(np.abs(tool_point(rows, 0 * q) - tool_point(hidden, 0 * q))) <= 1e-6
            if home_ok:
                msg += (
                    "; the home pose is right, so a joint axis or a joint's positive direction is wrong: "
                    "check the twists alpha and which way each z axis points"
                )
        else:
            msg += "; check the link lengths a, the offsets d and the twists at q = 0"
        return msg

    return compare


EXERCISE = Exercise(
    id="ex02",
    title="The DH table of a drawn robot",
    notebook=NAME,
    dhlab_modules=(),
    tasks=[
        Task(
            "dh_table_scara",
            5,
            "the DH table of the drawn SCARA (RRP)",
            _cases(SCARA, lambda rng: np.r_[rng.uniform(-PI, PI, 2), rng.uniform(0, 0.3)]),
            _compare(SCARA),
            hint="z0 points up along joint 1; the quill moves down, so z2 must point down",
        ),
        Task(
            "dh_table_elbow",
            5,
            "the DH table of the drawn elbow arm (RRR)",
            _cases(ELBOW, lambda rng: rng.uniform(-PI, PI, 3)),
            _compare(ELBOW),
            hint="joint 2 is horizontal: z1 is perpendicular to z0, so alpha1 = +-90 deg (pick the sign that "
            "makes positive q2 lift the arm)",
        ),
    ],
)

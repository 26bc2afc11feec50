"""Exercise 3: forward kinematics of a 3-joint arm (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 3; Siciliano et al. 2009, sec. 2.9).

Reference answers from :mod:`dhlab.dh` and ``dhlab/robots/elbow_3r.yaml``; the student's code runs with
dhlab's FK disabled.
"""

from __future__ import annotations

import numpy as np

from ... import dh
from ...robot import load_robot
from .._exercise import Case, Exercise, Task, compare_array, fmt

NAME = "ex03_fk"


def _link_cases(rng):
    out = [Case((0.0, 0.0, 0.0, 0.0), np.eye(4), label="all zero", show="a = alpha = d = theta = 0")]
    for _ in range(20):
        a, d = rng.uniform(-1, 1, 2)
        alpha, theta = rng.choice([0.0, np.pi / 2, -np.pi / 2, np.pi]), rng.uniform(-np.pi, np.pi)
        if rng.random() < 0.3:
            alpha = rng.uniform(-np.pi, np.pi)
        args = (float(a), float(alpha), float(d), float(theta))
        out.append(
            Case(
                args,
                dh.standard_link(*args),
                show=f"a = {a:.4f}, alpha = {alpha:.4f}, d = {d:.4f}, theta = {theta:.4f}",
            )
        )
    return out


def _qs(rng):
    return [np.zeros(3), np.array([0.0, np.pi / 2, 0.0])] + [rng.uniform(-np.pi, np.pi, 3) for _ in range(20)]


def _fk_cases(rng):
    arm = load_robot("elbow_3r")
    return [
        Case((q,), arm.fk(q), label="home or arm up" if i < 2 else "", show=f"q = {fmt(q)}")
        for i, q in enumerate(_qs(rng))
    ]


def _origins_cases(rng):
    arm = load_robot("elbow_3r")
    return [
        Case((q,), arm.frames(q)[:, :3, 3], label="home or arm up" if i < 2 else "", show=f"q = {fmt(q)}")
        for i, q in enumerate(_qs(rng))
    ]


def _compare_link(got, case):
    problem = compare_array((4, 4))(got, case)
    if problem:
        a, alpha, d, theta = case.args
        got = np.asarray(got, dtype=float)
        wrong = np.argwhere(np.abs(got - case.expected) > 1e-9)
        i, j = wrong[0]
        problem += f"; first wrong entry A[{i}, {j}] = {got[i, j]:.4f}, expected {case.expected[i, j]:.4f}"
    return problem


EXERCISE = Exercise(
    id="ex03",
    title="Forward kinematics of a 3-joint arm",
    notebook=NAME,
    dhlab_modules=("transforms",),
    tasks=[
        Task(
            "dh_matrix",
            3,
            "the standard DH link transform A_i",
            _link_cases,
            _compare_link,
            hint="A = Rz(theta) Tz(d) Tx(a) Rx(alpha); the last column is (a cos theta, a sin theta, d)",
        ),
        Task(
            "fk_elbow",
            4,
            "the end-effector pose T_3^0 of the elbow arm",
            _fk_cases,
            compare_array((4, 4)),
            hint="T = A1(q1) A2(q2) A3(q3): multiply in this order with @, theta_i = q_i",
        ),
        Task(
            "joint_origins",
            3,
            "the origins o_0 .. o_3 of the DH frames",
            _origins_cases,
            compare_array((4, 3)),
            hint="o_i is the last column of A1 ... Ai; o_0 = (0, 0, 0)",
        ),
    ],
)

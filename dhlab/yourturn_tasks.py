"""The expected answers of the notebooks' "your turn" cells, one registered task each.

Each task takes the notebook's inputs and returns, per part, dhlab's value and the options of
:func:`dhlab.yourturn.check`. A notebook calls :func:`dhlab.yourturn.check_task` with the
student's values, so the value that would give the answer away is not in the notebook
(a student who wants to cheat has to come here; one ``print`` in the notebook is not enough).

>>> from dhlab.yourturn import TASKS
>>> "04: c2 and the elbow-down solution" in TASKS
True
"""

from __future__ import annotations

import numpy as np

from .robot import load_robot
from .yourturn import task

# Sections by notebook: keep each notebook's tasks in its own section (00 ... 13).

# --- 00 ---

# --- 01 ---

# --- 02 ---

# --- 03 ---

# --- 04 ---


@task("04: c2 and the elbow-down solution")
def _planar_2r_by_hand(target):
    arm = load_robot("planar_2r")
    sols = arm.ik(position=target)
    down = next(s for s in sols if s.branch["elbow"] == "down")
    up = next(s for s in sols if s.branch["elbow"] == "up")
    return {
        "c2": (np.cos(down.q[1]), {}),
        "q_down": (down.q, {"angles": True, "others": {"the elbow-up solution": up.q}}),
    }


# --- 05 ---

# --- 06 ---

# --- 07 ---


@task("07: the spherical arm by hand")
def _spherical_arm_by_hand(target):
    sph = load_robot("spherical_rrp")
    sols = sph.ik(position=target, limits=False)
    right = next(s for s in sols if s.branch == {"shoulder": "right", "d3": "positive"})
    return {"theta1": (right.q[0], {"angles": True}), "d3": (right.q[2], {})}


# --- 08 ---


@task("08: the wrist centre by hand")
def _wrist_centre_by_hand(q):
    irb = load_robot("irb140")
    return {"pc_yt": (irb.frames(q)[4][:3, 3], {})}


# --- 09 ---


@task("09: the flip by hand")
def _flip_by_hand(T):
    puma = load_robot("puma560")
    flip = {"shoulder": "right", "elbow": "down", "wrist": "flip"}
    return {"q_flip": (next(s for s in puma.ik(T, limits=False) if s.branch == flip).q, {"angles": True})}


# --- 10 ---


@task("10: predict the class")
def _predict_the_class():
    from .ik.classify import classify
    from .robot import Robot

    puma = load_robot("puma560")
    a4 = puma.a.copy()
    a4[3] = 0.02
    tables = [
        Robot.from_dh(a=[0, 0.4, 0.3], alpha=np.radians([-90, 180, 0]), d=[0.5, 0.1, 0], theta=[0, 0, 0]),
        Robot.from_dh(a=[0.3, 0.3, 0.2], alpha=[0, 0, 0], d=[0, 0, 0], theta=[0, 0, 0]),
        Robot.from_dh(a4, puma.alpha, puma.d, puma.theta),
    ]
    return {"predicted": ([classify(r).name for r in tables], {})}


# --- 11 ---


@task("11: a quintic's coefficients")
def _quintic_by_hand(q0, v0, q1, v1, T):
    from .trajectory import quintic_coefficients

    return {"coeffs": (quintic_coefficients(q0, q1, T, v0, v1), {})}


# --- 12 ---


@task("12: count the physics steps")
def _physics_steps_by_hand(t):
    from .sim import TIME_STEP, physics_steps

    return {"steps": (physics_steps(np.asarray(t, dtype=float), TIME_STEP), {})}


# --- 13 ---


@task("13: joint rates of the planar 2R")
def _joint_rates_by_hand(q, v):
    arm = load_robot("planar_2r")
    J = arm.jacobian(q)[:2]
    return {"qdot": (np.asarray(v, dtype=float), {"apply": lambda qd: J @ qd})}


@task("13: the determinant stretched and bent")
def _determinants_by_hand(q_stretched, q_bent):
    arm = load_robot("planar_2r")
    return {
        "det_J0": (np.linalg.det(arm.jacobian(q_stretched)[:2]), {}),
        "det_J1": (np.linalg.det(arm.jacobian(q_bent)[:2]), {}),
    }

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

import re

import numpy as np

from .dh import standard_link
from .robot import Robot, load_robot
from .transforms import rotx, rotz
from .yourturn import task

# Sections by notebook: keep each notebook's tasks in its own section (00 ... 13).


def _degrees_slip(call: str) -> str:
    """The name, for :func:`dhlab.yourturn.check`'s ``others``, of an answer typed with degrees in ``call``.

    >>> _degrees_slip("np.cos(20)")
    'what np.cos(20) gives: np.cos and np.sin take radians (write np.cos(np.radians(20)))'
    """
    fixed = re.sub(r"\((-?[0-9.]+)\)", r"(np.radians(\1))", call)
    return f"what {call} gives: np.cos and np.sin take radians (write {fixed})"


# --- 00 ---


@task("00: the Puma's height at qr")
def _puma_height_at_ready():
    puma = load_robot("puma560")
    return {"z_ready": (puma.fk(puma.configurations["qr"])[2, 3], {"atol": 1e-3})}


# --- 01 ---


@task("01: Rz(30 deg) Rx(90 deg) by hand")
def _rotation_by_hand():
    R = rotz(np.radians(30.0)) @ rotx(np.radians(90.0))
    slips = {  # the same product with one or both angles typed in degrees into np.cos/np.sin
        _degrees_slip("np.cos(30)"): rotz(30.0) @ rotx(np.radians(90.0)),
        _degrees_slip("np.cos(90)"): rotz(np.radians(30.0)) @ rotx(90.0),
        _degrees_slip("np.cos(30) and np.cos(90)"): rotz(30.0) @ rotx(90.0),
    }
    return {
        "R_mine": (R, {"others": slips}),
        "z1_in_0": (R[:, 2], {"atol": 1e-3, "others": {k: v[:, 2] for k, v in slips.items()}}),
    }


# --- 02 ---

#: The hidden row of :func:`mystery_link`: the Stanford arm's row 2 at theta2 = 35 degrees.
_MYSTERY = ("stanford_arm", 2, 35.0)


def _mystery_row():
    """``(a, alpha, d, theta)`` of the row behind :func:`mystery_link` (radians, metres)."""
    robot_name, row, theta_deg = _MYSTERY
    arm = load_robot(robot_name)
    k = row - 1
    return np.array([arm.a[k], arm.alpha[k], arm.d[k], arm.theta[k] + np.radians(theta_deg)])


def mystery_link():
    """The link transform :math:`A_i` of one DH row of a robot of notebook 07, at one joint value.

    Notebook 02's "your turn" reads the row back from this matrix; the row itself stays here.
    Standard DH, :math:`A_i = R_z(\\theta_i) T_z(d_i) T_x(a_i) R_x(\\alpha_i)` (Siciliano et al.
    2009, sec. 2.8.2, eq. 2.52).

    >>> A = mystery_link()
    >>> A.shape, bool(np.allclose(A[3], [0, 0, 0, 1]))
    ((4, 4), True)
    """
    return standard_link(*_mystery_row())


@task("02: read a DH row back")
def _dh_row_back():
    a, alpha, d, theta = _mystery_row()
    return {
        "a_2": (a, {"atol": 1e-3}),
        "alpha_2": (alpha, {"atol": 1e-3, "angles": True}),
        "d_2": (d, {"atol": 1e-3}),
        "theta_2": (theta, {"atol": 1e-3, "angles": True}),
    }


# --- 03 ---


@task("03: a 2R arm's tool point by hand")
def _planar_fk_by_hand():
    arm = Robot.from_dh(a=[0.8, 0.5], alpha=[0, 0], d=[0, 0], theta=[0, 0])
    x, y = arm.fk(np.radians([20.0, -70.0]))[:2, 3]
    a1, a2 = arm.a
    xd, yd = a1 * np.cos(20.0) + a2 * np.cos(-50.0), a1 * np.sin(20.0) + a2 * np.sin(-50.0)  # degrees as radians
    return {
        "x_mine": (x, {"others": {_degrees_slip("np.cos(20)"): xd}}),
        "y_mine": (y, {"others": {_degrees_slip("np.sin(20)"): yd}}),
    }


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


@task("05: the PRP's inverse kinematics")
def _prp_ik(robot, targets):
    """One part per target, ``"target k"``: the joint vector [q1, q2, q3] of the forward branch."""
    parts = {}
    for k, p in enumerate(targets, start=1):
        sols = robot.ik(position=p, limits=False)
        forward = next(s for s in sols if s.branch["reach"] == "forward")
        backward = [s.q for s in sols if s.branch["reach"] == "backward"]
        others = {"the backward solution (q3 < 0)": backward[0]} if backward else {}
        options = {"angles": [False, True, False], "others": others, "names": ["q1", "q2", "q3"]}
        parts[f"target {k}"] = (forward.q, options)
    return parts


# --- 06 ---


@task("06: the SCARA's inner radius")
def _scara_inner_radius(robot):
    """The distance from axis 1 depends on q2 only; it is smallest where |q2| is largest."""
    lo, hi = robot.limits[1]
    folds = [lo, hi] + [v for v in (-np.pi, np.pi) if lo <= v <= hi]
    radius = min(float(np.hypot(*robot.fk([0.0, q2, 0.0, 0.0])[:2, 3])) for q2 in folds)
    a1, a2, limit = float(robot.a[0]), float(robot.a[1]), round(float(np.degrees(hi)))
    slips = {  # the law of cosines with the limit (or the inner angle 180 - limit) typed in degrees
        _degrees_slip(f"np.cos({limit})"): np.sqrt(a1**2 + a2**2 + 2 * a1 * a2 * np.cos(limit)),
        _degrees_slip(f"np.cos({180 - limit})"): np.sqrt(a1**2 + a2**2 - 2 * a1 * a2 * np.cos(180 - limit)),
    }
    return {"r_inner": (radius, {"others": slips})}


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

    coeffs = quintic_coefficients(q0, q1, T, v0, v1)
    degrees = {"the coefficients in degrees (q0, q1, v0, v1 are in rad and rad/s: keep them so)": np.degrees(coeffs)}
    return {"coeffs": (coeffs, {"others": degrees})}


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
    v = np.asarray(v, dtype=float)
    degrees = {"the joint rates in degrees per second (dhlab works in rad/s)": np.degrees(v)}  # J q' is linear
    return {"qdot": (v, {"apply": lambda qd: J @ qd, "others": degrees})}


@task("13: the determinant stretched and bent")
def _determinants_by_hand(q_stretched, q_bent):
    arm = load_robot("planar_2r")
    return {
        "det_J0": (np.linalg.det(arm.jacobian(q_stretched)[:2]), {}),
        "det_J1": (np.linalg.det(arm.jacobian(q_bent)[:2]), {}),
    }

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

# --- 08 ---

# --- 09 ---

# --- 10 ---

# --- 11 ---

# --- 12 ---

# --- 13 ---

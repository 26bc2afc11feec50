"""Helpers shared by the tests (a plain module, so that test files can import it by name)."""

import json
import math
from pathlib import Path

import numpy as np

from dhlab.robot_file import robot_names

ROOT = Path(__file__).resolve().parent.parent
ROBOT_NAMES = robot_names()  # the robots shipped in dhlab/robots/ (never a student's own file)


def random_q(robot, rng, size=None):
    """Joint vectors drawn uniformly inside the limits."""
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    shape = (robot.n,) if size is None else (size, robot.n)
    return rng.uniform(lo, hi, shape)


def joint_distance(q1, q2, is_prismatic):
    """Largest joint difference, revolute joints compared modulo 2 pi."""
    d = np.abs(np.asarray(q1) - np.asarray(q2))
    wrapped = np.abs(np.remainder(d + np.pi, 2 * np.pi) - np.pi)
    return float(np.max(np.where(is_prismatic, d, wrapped)))


PI = math.pi

# robots-reference sec. 14, TV1: all 8 IK solutions of the Puma 560 (Corke's Python table) at
# qn = (0, pi/4, pi, 0, pi/4, 0); solution 4 is qn itself. EAIK 1.2.2 returns the same 8.
PUMA_QN_SOLUTIONS = [
    [0, -0.8335330627, 0.0939558327, 0, -0.8312190967, 0],
    [0, -0.8335330627, 0.0939558327, -PI, 0.8312190967, -PI],
    [0, 0.7853981634, -PI, -PI, -0.7853981634, -PI],
    [0, 0.7853981634, PI, 0, 0.7853981634, 0],
    [2.6485612092, 2.3561944902, 0.0939558327, -0.6090332165, -0.9743495849, -2.7681930768],
    [2.6485612092, 2.3561944902, 0.0939558327, 2.5325594371, 0.9743495849, 0.3733995768],
    [2.6485612092, -2.3080595908, -PI, -2.4673264003, -0.8603902645, -0.4804680006],
    [2.6485612092, -2.3080595908, -PI, 0.6742662533, 0.8603902645, 2.6611246530],
]


def write_notebook(path, exercise, sources, meta=True, student=None):
    """Write a student notebook: code cells ``sources``, then the check cell; metadata names the
    exercise (and the student) unless ``meta`` is False."""
    cells = [
        {"cell_type": "code", "metadata": {}, "outputs": [], "execution_count": None, "source": s} for s in sources
    ]
    cells.append(
        {
            "cell_type": "code",
            "metadata": {"tags": ["check"]},
            "outputs": [],
            "execution_count": None,
            "source": f'dhlab.grading.check("{exercise}", globals())',
        }
    )
    metadata = {"dhlab_exercise": exercise} if meta else {}
    if student:
        metadata["dhlab_student"] = student
    path.write_text(json.dumps({"cells": cells, "metadata": metadata, "nbformat": 4, "nbformat_minor": 5}))
    return path

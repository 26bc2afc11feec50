"""Helpers shared by the tests (a plain module, so that test files can import it by name)."""

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
ROBOT_NAMES = sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))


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

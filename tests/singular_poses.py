"""Singular poses built from the geometry (not from IK), and a regular Puma line, for the singularity tests.

Each ``CASES[name](robot, q)`` returns {kind: q_singular}: q moved onto the shoulder, elbow
and wrist singularities (elbow-wrist 6R, UR) or stretched/folded (planar, SCARA).
"""

import numpy as np


def _sinusoid_roots(f, c=0.0):
    """Angles x with f(x) = c, for f(x) = A + B cos x + C sin x (found from three samples)."""
    f0, f1, f2 = f(0.0), f(np.pi / 2), f(np.pi)
    A, B = (f0 + f2) / 2, (f0 - f2) / 2
    C = f1 - A
    r = np.hypot(B, C)
    k = (c - A) / r
    if abs(k) > 1:
        return []
    base = np.arctan2(C, B)
    return [base + np.arccos(k), base - np.arccos(k)]


def _sinusoid_extremes(f):
    f0, f1, f2 = f(0.0), f(np.pi / 2), f(np.pi)
    A, B = (f0 + f2) / 2, (f0 - f2) / 2
    C = f1 - A
    x = np.arctan2(C, B)
    return [x, x + np.pi]


def _point(robot, q, k):
    """Origin of DH frame k (standard DH; the wrist centre of these arms is frame 4's, or 5's for the UR)."""
    return robot.frames(q)[k][:3, 3]


def set_joint(q, i, v):
    q = np.array(q, dtype=float)
    q[i] = v
    return q


def elbow_wrist_poses(robot, q):
    """Shoulder, elbow and wrist singular versions of q for an elbow-wrist 6R (standard DH)."""
    out = {"wrist": set_joint(q, 4, 0.0), "wrist (theta5 = pi)": set_joint(q, 4, np.pi)}

    def o1(x):  # a point on axis 2
        return _point(robot, set_joint(q, 2, x), 1)

    def dist(x):
        return np.sum((_point(robot, set_joint(q, 2, x), 4) - o1(x)) ** 2)

    out["elbow"] = set_joint(q, 2, _sinusoid_extremes(dist)[0])

    # shoulder: the wrist centre in the plane through axis 1 spanned by x1 (m = 0)
    def m(x):
        F = robot.frames(set_joint(q, 1, x))
        return float(np.dot(F[4][:3, 3] - F[0][:3, 3], F[1][:3, 0]))

    roots = _sinusoid_roots(m)
    if roots:  # (this q3 may keep the wrist centre off that plane for every q2)
        out["shoulder"] = set_joint(q, 1, roots[0])
    return out


def ur_poses(robot, q):
    out = {"wrist": set_joint(q, 4, 0.0), "elbow": set_joint(q, 2, 0.0)}

    def m(x):  # o5 in the plane through axis 1 and along x1
        F = robot.frames(set_joint(q, 1, x))
        return float(np.dot(F[5][:3, 3] - F[0][:3, 3], F[1][:3, 0]))

    roots = _sinusoid_roots(m)
    if roots:
        out["shoulder"] = set_joint(q, 1, roots[0])
    return out


def planar_poses(robot, q):
    return {"stretched": set_joint(q, 1, 0.0), "folded": set_joint(q, 1, np.pi)}


CASES = {
    "puma560": elbow_wrist_poses,
    "kr5": elbow_wrist_poses,
    "irb140": elbow_wrist_poses,
    "ur5": ur_poses,
    "ur10": ur_poses,
    "planar_2r": planar_poses,
    "planar_3r": planar_poses,
    "scara": planar_poses,
    "scara_rrp": planar_poses,
}


def regular_puma_line(turn=0.0):
    """(puma, q, T0, T1): a 12 cm Puma 560 line away from singular poses, turning ``turn`` rad about x."""
    import dhlab
    from dhlab.transforms import rotx

    puma = dhlab.load_robot("puma560")
    q = np.array([0.1, 0.6, -0.4, 0.3, 0.5, 0.2])
    T0 = puma.fk(q)
    T1 = T0.copy()
    T1[:3, 3] += [0.05, 0.1, -0.05]
    T1[:3, :3] = T1[:3, :3] @ rotx(turn)
    return puma, q, T0, T1

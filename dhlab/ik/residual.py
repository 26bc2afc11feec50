"""FK residuals of IK solutions, split into the part of the target a class controls and the rest.

``CONTROLS`` values used by the solver modules:

* ``"pose"``: position and orientation (6-DOF arms);
* ``"position"``: the origin of the last frame (PPP, RPP, PRP, RRP, elbow 3R, SCARA RRP);
* ``"xy"``: x, y in the base plane (planar 2R);
* ``"xy-phi"``: x, y and the angle phi about the base z axis (planar 3R);
* ``"xyz-yaw"``: position and the rotation about the base z axis (SCARA RRPR);
* ``"angle"``: the rotation about the joint axis (a single R joint);
* ``"distance"``: the extension along the joint axis (a single P joint).

Errors are measured in the chain frame (base and tool folded out), where the planes and axes
of the reduced classes are defined.
"""

from __future__ import annotations

import math

import numpy as np

from ..transforms import rotation_error


def _yaw_error(R1, R2):
    """Angle about z between two rotations' best-fit z-rotations."""
    M = R2 @ R1.T
    return abs(math.atan2(M[1, 0] - M[0, 1], M[0, 0] + M[1, 1]))


def residual(geometry, robot, q, target):
    """Return a dict of residuals of joint vector q against the (4, 4) world target."""
    Tc, Tt = robot.fk(q), target
    if geometry.controls != "pose":  # compare the chain's last frames, where the reduced target lives
        if geometry.base_inv is not None:
            Tc, Tt = geometry.base_inv @ Tc, geometry.base_inv @ Tt
        if geometry.tool_inv is not None:
            Tc, Tt = Tc @ geometry.tool_inv, Tt @ geometry.tool_inv
    dp = Tc[:3, 3] - Tt[:3, 3]
    rot = float(rotation_error(Tc[:3, :3], Tt[:3, :3]))
    full = {"position": float(np.linalg.norm(dp)), "orientation": rot}
    part = geometry.controls
    if part == "pose":
        return full
    if part == "position":
        return {"position": full["position"], "orientation": 0.0, "ignored_orientation": rot}
    if part == "xy":
        return {"position": float(math.hypot(dp[0], dp[1])), "orientation": 0.0,
                "ignored_position": abs(float(dp[2])), "ignored_orientation": rot}
    if part == "xy-phi":
        yaw = _yaw_error(Tc[:3, :3], Tt[:3, :3])
        return {"position": float(math.hypot(dp[0], dp[1])), "orientation": yaw,
                "ignored_position": abs(float(dp[2])), "ignored_orientation": rot}
    if part == "xyz-yaw":
        yaw = _yaw_error(Tc[:3, :3], Tt[:3, :3])
        return {"position": full["position"], "orientation": yaw, "ignored_orientation": rot}
    return {"position": full["position"], "orientation": rot}

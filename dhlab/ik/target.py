"""IK targets: a 4x4 pose, or a position (Cartesian, cylindrical or spherical) with an
optional orientation (rotation matrix, RPY, ZYZ or quaternion)."""

from __future__ import annotations

import numpy as np

from ..transforms import (
    cartesian_from_cylindrical,
    cartesian_from_spherical,
    check_rotation,
    check_transform,
    check_vector,
    matrix_from_quaternion,
    matrix_from_rpy,
    matrix_from_zyz,
)
from ..units import check_target_angles

__all__ = ["parse_target"]

COORDS = ("cartesian", "cylindrical", "spherical")


def parse_target(target=None, position=None, orientation=None, rpy=None, zyz=None, quat=None, coords="cartesian"):
    """Return ``(T, orientation_given)``: a (4, 4) pose and whether its rotation was asked for.

    Exactly one of ``target`` (a 4x4 rigid transform) and ``position`` must be given.
    ``position`` is ``(x, y, z)``, ``(rho, phi, z)`` or ``(r, theta, phi)`` according to
    ``coords``; at most one of ``orientation`` (3x3), ``rpy``, ``zyz``, ``quat`` may accompany
    it. Without an orientation, T's rotation is the identity and ``orientation_given`` is False.
    """
    if (target is None) == (position is None):
        raise ValueError("give either a 4x4 target pose or position=(x, y, z) (with an optional orientation)")
    if target is not None:
        if any(v is not None for v in (orientation, rpy, zyz, quat)):
            raise ValueError("a 4x4 target already holds the orientation; do not also pass orientation/rpy/zyz/quat")
        T = np.asarray(target, dtype=float)
        if T.shape == (3,):
            raise ValueError("a 3-vector target is ambiguous: pass it as position=(x, y, z)")
        return check_transform(T, name="target"), True
    if coords not in COORDS:
        raise ValueError(f"coords must be one of {', '.join(COORDS)}, got {coords!r}")
    p = check_vector(position, 3, "position")
    if coords == "cylindrical":
        p = cartesian_from_cylindrical(p)
    elif coords == "spherical":
        p = cartesian_from_spherical(p)
    given = [k for k, v in (("orientation", orientation), ("rpy", rpy), ("zyz", zyz), ("quat", quat)) if v is not None]
    if len(given) > 1:
        raise ValueError(f"give at most one orientation, got {', '.join(given)}")
    T = np.eye(4)
    T[:3, 3] = p
    if orientation is not None:
        T[:3, :3] = check_rotation(orientation, name="orientation")
    elif rpy is not None:
        T[:3, :3] = matrix_from_rpy(check_vector(rpy, 3, "rpy"))
    elif zyz is not None:
        T[:3, :3] = matrix_from_zyz(check_vector(zyz, 3, "zyz"))
    elif quat is not None:
        T[:3, :3] = matrix_from_quaternion(check_vector(quat, 4, "quat"))
    check_target_angles(position, coords, rpy, zyz)  # degrees given as radians: a DegreesWarning
    return T, bool(given)

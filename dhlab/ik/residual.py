"""FK residuals of IK solutions, split into the part of the target a class controls and the rest.

Each geometry class owns the residual of the part it controls (``residual(Tc, Tt)``, see
:class:`dhlab.ik.geometry.ClosedForm`); this module holds one function per
:class:`~dhlab.ik.geometry.Controls` part, which the classes bind:

* :func:`pose_residual` (``"pose"``): position and orientation (6-DOF arms);
* :func:`position_residual` (``"position"``): the origin of the last frame;
* :func:`xy_residual` (``"xy"``): x, y in the base plane (planar 2R);
* :func:`xy_phi_residual` (``"xy-phi"``): x, y and the angle phi about z_0 (planar 3R);
* :func:`xyz_yaw_residual` (``"xyz-yaw"``): position and the rotation about z_0 (SCARA RRPR);
* :func:`angle_residual` (``"angle"``): the azimuth of the frame origin about z_0, or, for an
  origin on the axis, the rotation about z_0 (a single R joint);
* :func:`distance_residual` (``"distance"``): the extension along z_0 (a single P joint);
* :func:`xyz_pitch_residual` (``"xyz-pitch"``): position and the pitch of x_n in the vertical
  plane that holds it (the 4R pitch arm);
* :func:`xyz_pitch_roll_residual` (``"xyz-pitch-roll"``): position, the pitch of the roll axis
  z_n in its vertical plane and the roll about it (the 5R arm);
* :func:`xyz_spin_residual` (``"xyz-spin"``): position and the rotation about z_n (PPPR gantry);
* :func:`pointing_residual` (``"pointing"``): the direction of x_n (a pan-tilt head);
* :func:`orientation_residual` (``"orientation"``): the rotation (a spherical wrist alone).

The controlled errors are ``position`` (m) and ``orientation`` (rad); the parts of the target a
reduced class cannot reach are reported as ``ignored_position`` and ``ignored_orientation``.

Errors are measured in the chain frame (base and tool folded out), where the planes and axes
of the reduced classes are defined; a ``"pose"`` class is measured in the world frame (the
same numbers, without the two products).

>>> import numpy as np
>>> Tt = np.eye(4); Tt[:3, 3] = [1.0, 0.0, 0.5]
>>> Tc = np.eye(4); Tc[:3, 3] = [1.0, 0.0, 0.0]
>>> xy_residual(Tc, Tt)["position"], xy_residual(Tc, Tt)["ignored_position"]
(0.0, 0.5)
"""

from __future__ import annotations

import math

import numpy as np

from ..transforms import quaternion_from_matrix, rotation_error
from .geometry import CONTROLS_IN_WORDS

__all__ = [
    "residual",
    "pose_residual",
    "position_residual",
    "xy_residual",
    "xy_phi_residual",
    "xyz_yaw_residual",
    "angle_residual",
    "distance_residual",
    "xyz_pitch_residual",
    "xyz_pitch_roll_residual",
    "xyz_spin_residual",
    "pointing_residual",
    "orientation_residual",
]

_ON_AXIS = 1e-9  # m: a frame origin this close to z_0 has no azimuth

#: The ``CONTROLS`` values in words, for sentences shown to students.
IN_WORDS = CONTROLS_IN_WORDS  # (its older name)


def _yaw_error(R1, R2):
    """Angle about z between two rotations' best-fit z-rotations."""
    M = R2 @ R1.T
    return abs(math.atan2(M[1, 0] - M[0, 1], M[0, 0] + M[1, 1]))


def _position(Tc, Tt):
    return float(np.linalg.norm(Tc[:3, 3] - Tt[:3, 3]))


def _rotation(Tc, Tt):
    return float(rotation_error(Tc[:3, :3], Tt[:3, :3]))


def pose_residual(Tc, Tt):
    """Position (m) and orientation (rad) error of the reached pose Tc against Tt.

    The running example of this module: the target ``Tt`` and a reached pose ``Tc`` 0.1 m off in
    y and in z, rolled 0.2 rad about x and turned 0.2 rad further about z (both shape (4, 4)).

    >>> from dhlab.transforms import pose
    >>> Tt = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3])
    >>> Tc = pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in pose_residual(Tc, Tt).items()}
    {'position': 0.141, 'orientation': 0.283}
    """
    return {"position": _position(Tc, Tt), "orientation": _rotation(Tc, Tt)}


def position_residual(Tc, Tt):
    """Error of the frame origin; the orientation is ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in position_residual(Tc, Tt).items()}
    {'position': 0.141, 'orientation': 0.0, 'ignored_orientation': 0.283}
    """
    return {"position": _position(Tc, Tt), "orientation": 0.0, "ignored_orientation": _rotation(Tc, Tt)}


def xy_residual(Tc, Tt):
    """Error of x, y in the base plane; z and the orientation are ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in xy_residual(Tc, Tt).items()}
    {'position': 0.1, 'orientation': 0.0, 'ignored_position': 0.1, 'ignored_orientation': 0.283}
    """
    dp = Tc[:3, 3] - Tt[:3, 3]
    return {
        "position": float(math.hypot(dp[0], dp[1])),
        "orientation": 0.0,
        "ignored_position": abs(float(dp[2])),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def xy_phi_residual(Tc, Tt):
    """Error of x, y and of the angle about z_0; z and the tilt are ignored.

    The angle error is that of the best-fit rotations about z_0 (the 0.2 rad of the running example).

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in xy_phi_residual(Tc, Tt).items()}
    {'position': 0.1, 'orientation': 0.2, 'ignored_position': 0.1, 'ignored_orientation': 0.283}
    """
    dp = Tc[:3, 3] - Tt[:3, 3]
    return {
        "position": float(math.hypot(dp[0], dp[1])),
        "orientation": _yaw_error(Tc[:3, :3], Tt[:3, :3]),
        "ignored_position": abs(float(dp[2])),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def xyz_yaw_residual(Tc, Tt):
    """Error of the position and of the angle about z_0; the tilt is ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in xyz_yaw_residual(Tc, Tt).items()}
    {'position': 0.141, 'orientation': 0.2, 'ignored_orientation': 0.283}
    """
    return {
        "position": _position(Tc, Tt),
        "orientation": _yaw_error(Tc[:3, :3], Tt[:3, :3]),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def distance_residual(Tc, Tt):
    """Error of the extension along z_0 (a single P joint); the rest is ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in distance_residual(Tc, Tt).items()}
    {'position': 0.1, 'orientation': 0.0, 'ignored_position': 0.1, 'ignored_orientation': 0.283}
    """
    dp = Tc[:3, 3] - Tt[:3, 3]
    return {
        "position": abs(float(dp[2])),
        "orientation": 0.0,
        "ignored_position": float(math.hypot(dp[0], dp[1])),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def angle_residual(Tc, Tt):
    """Error of the angle about z_0 (a single R joint): of the origin's azimuth, or (origin on
    the axis) of the best-fit rotation about z_0; the rest is ignored.

    The azimuth of (1, 0.1) against (1, 0) is atan(0.1) = 0.0997 rad.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 4) for k, v in angle_residual(Tc, Tt).items()}
    {'position': 0.0, 'orientation': 0.0997, 'ignored_position': 0.1414, 'ignored_orientation': 0.2826}
    """
    rc, rt = math.hypot(Tc[0, 3], Tc[1, 3]), math.hypot(Tt[0, 3], Tt[1, 3])
    if rc > _ON_AXIS and rt > _ON_AXIS:
        cross = Tc[0, 3] * Tt[1, 3] - Tc[1, 3] * Tt[0, 3]
        dot = Tc[0, 3] * Tt[0, 3] + Tc[1, 3] * Tt[1, 3]
        angle = abs(math.atan2(cross, dot))
    else:
        angle = _yaw_error(Tc[:3, :3], Tt[:3, :3])
    return {
        "position": 0.0,
        "orientation": angle,
        "ignored_position": _position(Tc, Tt),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def _angle(u, v):
    """Angle (rad, [0, pi]) between two vectors, accurate near 0 and pi."""
    return float(math.atan2(np.linalg.norm(np.cross(u, v)), float(u @ v)))


def _twist(Rc, Rt, k):
    """Angle (rad, [0, pi]) of the part of :math:`R_t R_c^T` that turns about the unit vector k:
    the twist of its quaternion (w, v), :math:`2\\operatorname{atan2}(k \\cdot v, w)` (swing-twist split)."""
    w, x, y, z = quaternion_from_matrix(Rt @ Rc.T)
    t = abs(2.0 * math.atan2(k[0] * x + k[1] * y + k[2] * z, w))
    return min(t, 2.0 * math.pi - t)


def _in_vertical_plane(u, v, p):
    """The angle between u and v projected onto the vertical plane (containing z_0) that holds u
    (or, for a vertical u, the point p); the whole angle when neither defines a plane."""
    k = np.cross([0.0, 0.0, 1.0], u)
    if np.linalg.norm(k) < 1e-9:
        k = np.cross([0.0, 0.0, 1.0], p)
    n = np.linalg.norm(k)
    if n < 1e-12:
        return _angle(u, v)
    k = k / n
    w = v - (v @ k) * k
    return _angle(u, w if np.linalg.norm(w) > 1e-12 else v)


def xyz_pitch_residual(Tc, Tt):
    """Error of the position and of the approach pitch: the angle between the solution's x axis
    and the target's x axis projected onto the vertical plane that holds the solution's; the
    rest of the rotation (the yaw out of the plane, the roll about x) is ignored.

    The running example's roll about x is ignored, so the orientation error is 0:

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in xyz_pitch_residual(Tc, Tt).items()}
    {'position': 0.141, 'orientation': 0.0, 'ignored_orientation': 0.283}
    """
    return {
        "position": _position(Tc, Tt),
        "orientation": _in_vertical_plane(Tc[:3, 0], Tt[:3, 0], Tc[:3, 3]),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def xyz_pitch_roll_residual(Tc, Tt):
    """Error of the position, of the roll axis z (projected as in :func:`xyz_pitch_residual`) and
    of the roll, the twist of :math:`R_t R_c^T` about the solution's z axis; the yaw of the
    roll axis out of the vertical plane is ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in xyz_pitch_roll_residual(Tc, Tt).items()}
    {'position': 0.141, 'orientation': 0.2, 'ignored_orientation': 0.283}
    """
    z = Tc[:3, 2]
    return {
        "position": _position(Tc, Tt),
        "orientation": max(_in_vertical_plane(z, Tt[:3, 2], Tc[:3, 3]), _twist(Tc[:3, :3], Tt[:3, :3], z)),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def xyz_spin_residual(Tc, Tt):
    """Error of the position and of the rotation about the solution's z axis; the tilt is ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in xyz_spin_residual(Tc, Tt).items()}
    {'position': 0.141, 'orientation': 0.2, 'ignored_orientation': 0.283}
    """
    return {
        "position": _position(Tc, Tt),
        "orientation": _twist(Tc[:3, :3], Tt[:3, :3], Tc[:3, 2]),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def pointing_residual(Tc, Tt):
    """Error of the direction of the x axis; the position and the roll about x are ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in pointing_residual(Tc, Tt).items()}
    {'position': 0.0, 'orientation': 0.2, 'ignored_position': 0.141, 'ignored_orientation': 0.283}
    """
    return {
        "position": 0.0,
        "orientation": _angle(Tc[:3, 0], Tt[:3, 0]),
        "ignored_position": _position(Tc, Tt),
        "ignored_orientation": _rotation(Tc, Tt),
    }


def orientation_residual(Tc, Tt):
    """Error of the rotation; the position is ignored.

    >>> from dhlab.transforms import pose
    >>> Tt, Tc = pose([1.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.3]), pose([1.0, 0.1, 0.4], rpy=[0.2, 0.0, 0.5])
    >>> {k: round(v, 3) for k, v in orientation_residual(Tc, Tt).items()}
    {'position': 0.0, 'orientation': 0.283, 'ignored_position': 0.141}
    """
    return {"position": 0.0, "orientation": _rotation(Tc, Tt), "ignored_position": _position(Tc, Tt)}


def residual(geometry, robot, q, target):
    """Return a dict of residuals of joint vector q against the (4, 4) world target.

    The geometry's class measures the part it controls (its ``residual``), in the chain frame
    for a reduced class.

    A planar 2R arm controls x and y; a target 0.5 m above its plane is reached up to that height,
    which is reported as ignored:

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> q = [0.3, 0.4]
    >>> target = arm.fk(q)
    >>> target[2, 3] += 0.5
    >>> r = residual(arm.geometry, arm, q, target)
    >>> round(r["position"], 12), round(r["ignored_position"], 12)
    (0.0, 0.5)
    """
    Tc, Tt = robot.fk(q), target
    if geometry.controls != "pose":  # compare the chain's last frames, where the reduced target lives
        if geometry.base_inv is not None:
            Tc, Tt = geometry.base_inv @ Tc, geometry.base_inv @ Tt
        if geometry.tool_inv is not None:
            Tc, Tt = Tc @ geometry.tool_inv, Tt @ geometry.tool_inv
    return geometry.module.residual(Tc, Tt)

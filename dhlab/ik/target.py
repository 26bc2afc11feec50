"""IK targets: a 4x4 pose, or a position (Cartesian, cylindrical or spherical) with an
optional orientation (rotation matrix, RPY, ZYZ or quaternion); and the checks of a batch of
target poses (:func:`check_targets`).

A target must hold real numbers (not bool, complex or strings), be finite, be a rigid transform
(:func:`dhlab.transforms.check_transform`, tolerance 1e-6) and lie within :data:`MAX_LENGTH`
metres of the base: beyond that the squares in the closed forms overflow (1.8e308 is the largest
double), so a solver would return inf or NaN instead of saying "out of reach".
"""

from __future__ import annotations

import numpy as np

from ..transforms import (
    cartesian_from_cylindrical,
    cartesian_from_spherical,
    check_real,
    check_rotation,
    check_transform,
    check_vector,
    matrix_from_quaternion,
    matrix_from_rpy,
    matrix_from_zyz,
)
from ..units import check_target_angles

__all__ = ["parse_target", "check_targets", "check_length", "MAX_LENGTH"]

COORDS = ("cartesian", "cylindrical", "spherical")
MAX_LENGTH = 1e150  # m: the largest target coordinate; its square and sums of squares stay finite
ORTHONORMAL_TOL = 1e-6  # |R^T R - I| above this: not a rotation (as dhlab.transforms.check_rotation)


def check_length(T, name="target"):
    """Raise ValueError when a coordinate of the (4, 4) pose T is beyond :data:`MAX_LENGTH`.

    >>> import numpy as np
    >>> T = np.eye(4); T[0, 3] = 1e200
    >>> check_length(T)
    Traceback (most recent call last):
    ...
    ValueError: target: [1e+200, 0.0, 0.0] m is beyond 1e+150 m from the base, where the closed forms overflow; give the target in metres
    """
    if not np.abs(T[:3, 3]).max() <= MAX_LENGTH:
        raise ValueError(
            f"{name}: {T[:3, 3].tolist()} m is beyond {MAX_LENGTH:g} m from the base, where the closed "
            "forms overflow; give the target in metres"
        )
    return T


def check_targets(T, first=0, total=None, name="ik_batch targets"):
    """Return the batch T as a float (N, 4, 4) array, or raise ValueError naming the bad poses.

    Each pose is checked as ``robot.ik`` checks one: real numbers, finite, last row
    [0, 0, 0, 1], a rotation part with unit, orthogonal, right-handed columns
    (:math:`x \\times y = z`, each within 1e-6), and coordinates within :data:`MAX_LENGTH`. The
    error names the first bad poses by index (``first`` + their index in T, for a block of a
    batch of ``total`` poses) and why.

    >>> import numpy as np
    >>> T = np.stack([np.eye(4)] * 3); T[1, :3, :3] *= 2.0; T[2, 0, 3] = np.nan
    >>> check_targets(T)
    Traceback (most recent call last):
    ...
    ValueError: ik_batch targets: pose 1 is not a rigid transform in range (rotation part not orthonormal, |R^T R - I| = 3); pose 2 (NaN or inf); check a pose with dhlab.transforms.check_transform(T[i])
    """
    T = check_real(T, name)
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ValueError(f"{name} must have shape (N, 4, 4), got {T.shape}")
    ok = _rigid_in_range(T)
    if ok.all():
        return T
    bad = [(i, _why(T[i])) for i in np.flatnonzero(~ok)]
    more = f"; and {len(bad) - 3} more of the {total or len(T)} poses" if len(bad) > 3 else ""
    first_i, first_why = bad[0]
    rest = "".join(f"; pose {first + i} ({why})" for i, why in bad[1:3])
    raise ValueError(
        f"{name}: pose {first + first_i} is not a rigid transform in range ({first_why}){rest}{more}; "
        "check a pose with dhlab.transforms.check_transform(T[i])"
    )


def _rigid_in_range(T):
    """Per pose of T (N, 4, 4): columns x, y of R unit and orthogonal, x cross y = z, last row
    [0, 0, 0, 1] (each within 1e-6) and coordinates within MAX_LENGTH; NaN or inf fails."""
    r11, r12, r13, px, r21, r22, r23, py, r31, r32, r33, pz, l0, l1, l2, l3 = np.ascontiguousarray(
        T.reshape(len(T), 16).T
    )  # 16 contiguous rows: the fastest layout for these elementwise products
    e = np.abs(r11 * r11 + r21 * r21 + r31 * r31 - 1.0)
    for v in (
        r12 * r12 + r22 * r22 + r32 * r32 - 1.0,
        r11 * r12 + r21 * r22 + r31 * r32,
        r21 * r32 - r31 * r22 - r13,
        r31 * r12 - r11 * r32 - r23,
        r11 * r22 - r21 * r12 - r33,
        l0,
        l1,
        l2,
        l3 - 1.0,
    ):
        np.maximum(e, np.abs(v, out=v), out=e)
    ok = e <= ORTHONORMAL_TOL  # (NaN compares False)
    ok &= np.maximum(np.maximum(np.abs(px), np.abs(py)), np.abs(pz)) <= MAX_LENGTH
    return ok


def _why(T):
    """Why the (4, 4) pose T fails :func:`check_targets`."""
    if not np.isfinite(T).all():
        return "NaN or inf"
    if np.abs(T[3] - (0.0, 0.0, 0.0, 1.0)).max() > ORTHONORMAL_TOL:
        return f"last row {T[3].tolist()}, not [0, 0, 0, 1]"
    R = T[:3, :3]
    e = float(np.abs(R.T @ R - np.eye(3)).max())
    if e > ORTHONORMAL_TOL:
        return f"rotation part not orthonormal, |R^T R - I| = {e:.2g}"
    if np.abs(T[:3, 3]).max() > MAX_LENGTH:
        return f"position beyond {MAX_LENGTH:g} m"
    return "rotation part is a reflection (x cross y = -z)"


def _position_3(position, coords):
    """``position`` unchanged, or a ValueError for an (x, y) pair that tells the z = 0 fix.

    Every position is 3D, a planar arm's too (its plane is z = 0 of the base frame), so a
    2-vector is refused rather than guessed; the message says what to pass.

    >>> _position_3([1.0, 0.5], "cartesian")
    Traceback (most recent call last):
    ...
    ValueError: position must have 3 numbers (x, y, z), got 2: for a planar arm pass [x, y, 0] (its plane is z = 0)
    """
    try:
        pair = coords == "cartesian" and np.shape(position) == (2,)
    except ValueError:  # a ragged list: check_vector names it
        pair = False
    if pair:
        raise ValueError(
            "position must have 3 numbers (x, y, z), got 2: for a planar arm pass [x, y, 0] (its plane is z = 0)"
        )
    return position


def parse_target(target=None, position=None, orientation=None, rpy=None, zyz=None, quat=None, coords="cartesian"):
    """Return ``(T, orientation_given)``: a (4, 4) pose and whether its rotation was asked for.

    Exactly one of ``target`` (a 4x4 rigid transform) and ``position`` must be given.
    ``position`` is ``(x, y, z)``, ``(rho, phi, z)`` or ``(r, theta, phi)`` according to
    ``coords``; at most one of ``orientation`` (3x3), ``rpy``, ``zyz``, ``quat`` may accompany
    it. Without an orientation, T's rotation is the identity and ``orientation_given`` is False.

    >>> T, given = parse_target(position=[1.0, 2.0, 3.0])
    >>> T[:3, 3].tolist(), given
    ([1.0, 2.0, 3.0], False)
    >>> T, given = parse_target(position=[1.0, 0.0, 0.5], coords="cylindrical", rpy=[0.0, 0.0, 0.3])
    >>> [round(float(v), 12) for v in T[:3, 3]], given
    ([1.0, 0.0, 0.5], True)
    >>> parse_target(position=[1.0, 2.0, 3.0], rpy=[0, 0, 0], quat=[1, 0, 0, 0])
    Traceback (most recent call last):
    ...
    ValueError: give at most one orientation, got rpy, quat
    """
    if (target is None) == (position is None):
        raise ValueError("give either a 4x4 target pose or position=(x, y, z) (with an optional orientation)")
    if target is not None:
        if any(v is not None for v in (orientation, rpy, zyz, quat)):
            raise ValueError("a 4x4 target already holds the orientation; do not also pass orientation/rpy/zyz/quat")
        T = check_real(target, "target")
        if T.shape == (3,):
            raise ValueError("a 3-vector target is ambiguous: pass it as position=(x, y, z)")
        return check_length(check_transform(T, name="target")), True
    if coords not in COORDS:
        raise ValueError(f"coords must be one of {', '.join(COORDS)}, got {coords!r}")
    p = check_vector(_position_3(position, coords), 3, "position")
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
    return check_length(T, "position"), bool(given)

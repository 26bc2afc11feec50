"""The spherical wrist: wrist centre and the ZYZ-type solution for theta4, theta5, theta6.

Kinematic decoupling (Spong et al. 2020 sec. 5.3; Siciliano et al. 2009 sec. 2.12.2): when
axes 4, 5, 6 meet in one point, the position of that point (the wrist centre) depends on
joints 1-3 only, and the wrist angles follow from the rotation
:math:`R^3_6 = (R^0_3)^T R`.

Wrist centre, with the general tool terms of link 6 (ik-notes sec. 1, "Decoupling"):

.. math::
    p_c = p - R\\,[a_6,\\; d_6 \\sin\\alpha_6,\\; d_6 \\cos\\alpha_6]^T

Wrist rotation. With :math:`\\alpha_4 = \\pm\\pi/2` and :math:`\\alpha_5 = \\pm\\pi/2` (any
signs), :math:`R_x(\\alpha_4) R_z(\\theta_5) R_x(-\\alpha_4) = R_y(s\\,\\theta_5)` with
:math:`s = -\\sin\\alpha_4`, and :math:`R_x(\\pi) R_z(\\theta) = R_z(-\\theta) R_x(\\pi)`, so

.. math::
    R^3_6 = R_z(\\theta_4)\\, R_y(s\\,\\theta_5)\\, R_z(e\\,\\theta_6)\\, R_x(\\alpha_4 + \\alpha_5 + \\alpha_6),
    \\qquad e = \\cos(\\alpha_4 + \\alpha_5).

So :math:`M = R^3_6 R_x(-(\\alpha_4+\\alpha_5+\\alpha_6))` is a ZYZ Euler matrix
(Siciliano et al. 2009 eq. 2.19 and sec. 2.12.5). Its angles, robust near
:math:`\\sin\\theta_5 = 0` (ik-notes sec. 4):

.. math::
    \\beta = \\operatorname{atan2}(\\sqrt{m_{13}^2 + m_{23}^2},\\, m_{33}), \\quad
    \\theta_4 = \\operatorname{atan2}(m_{23}, m_{13}),

    \\theta_4 + \\gamma = \\operatorname{atan2}(m_{21} - m_{12},\\, m_{11} + m_{22})
    \\ (m_{33} \\ge 0), \\qquad
    \\theta_4 - \\gamma = \\operatorname{atan2}(-(m_{21} + m_{12}),\\, m_{22} - m_{11})
    \\ (m_{33} < 0),

with :math:`\\theta_5 = s\\beta`, :math:`\\theta_6 = e\\gamma`. The sum/difference comes from
the well-conditioned 2x2 block, so an inaccurate :math:`\\theta_4` (when :math:`\\sin\\beta` is
tiny) is compensated exactly by :math:`\\gamma`. The second solution is
:math:`(\\theta_4 + \\pi, -\\theta_5, \\theta_6 + \\pi)`.

Branch labels: ``"noflip"`` when :math:`\\sin\\theta_5 > 0` (the DH angle theta5, offset
included), ``"flip"`` when :math:`\\sin\\theta_5 < 0`. When :math:`|\\sin\\theta_5| <` 1e-10
the wrist is singular: only :math:`\\theta_4 \\pm \\theta_6` is fixed, and one representative
with :math:`\\theta_4 = 0`, labelled ``"noflip"``, is returned.

>>> import numpy as np
>>> wrist_center(np.eye(4), d6=0.1).tolist()
[0.0, 0.0, -0.1]
"""

from __future__ import annotations

import math

import numpy as np

from .chain import fmt

__all__ = ["SINGULAR_SIN", "in_blocks", "rotation_rows", "tool_offset", "wrist_center", "wrist_constants", "rotate_back",
           "solve_wrist", "solve_wrist_batch"]

SINGULAR_SIN = 1e-10  # |sin theta5| below this: the wrist is treated as exactly singular
_PI = math.pi


def tool_offset(a6, d6, alpha6):
    """The vector :math:`b = [a_6, d_6 \\sin\\alpha_6, d_6 \\cos\\alpha_6]` (frame 6) with :math:`p = p_c + R b`."""
    return (float(a6), d6 * math.sin(alpha6), d6 * math.cos(alpha6))


def wrist_center(T, a6=0.0, d6=0.0, alpha6=0.0):
    """Wrist centre :math:`p_c = p - R\\,[a_6, d_6 \\sin\\alpha_6, d_6 \\cos\\alpha_6]^T`.

    Parameters
    ----------
    T : array-like, shape (4, 4) or (N, 4, 4)
        Pose of the last DH frame.
    a6, d6, alpha6 : float
        The link-6 DH constants (the tool terms of a spherical wrist).

    Returns
    -------
    p_c : ndarray, shape (3,) or (N, 3)

    >>> import numpy as np
    >>> T = np.eye(4); T[:3, 3] = [1.0, 2.0, 3.0]
    >>> wrist_center(T, a6=0.5).tolist()
    [0.5, 2.0, 3.0]
    """
    T = np.asarray(T, dtype=float)
    b = np.array(tool_offset(a6, d6, alpha6))
    return T[..., :3, 3] - T[..., :3, :3] @ b


def wrist_constants(alpha4, alpha5, alpha6):
    """``(s, e, cos beta, sin beta)`` with :math:`s = -\\sin\\alpha_4`, :math:`e = \\cos(\\alpha_4 + \\alpha_5)`,
    :math:`\\beta = \\alpha_4 + \\alpha_5 + \\alpha_6`, for a wrist with :math:`|\\sin\\alpha_4| = |\\sin\\alpha_5| = 1`."""
    s = -1.0 if math.sin(alpha4) > 0 else 1.0
    e = 1.0 if math.cos(alpha4 + alpha5) > 0 else -1.0
    beta = alpha4 + alpha5 + alpha6
    return s, e, math.cos(beta), math.sin(beta)


def rotate_back(m, c, s, ca, sa):
    """:math:`(R_z(\\theta) R_x(\\alpha))^T M` for M given row by row as 9 numbers (floats or arrays).

    ``c, s`` = cos, sin of theta; ``ca, sa`` = cos, sin of alpha. Pure arithmetic, so the
    same code serves the scalar and the batch solvers.
    """
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = m
    r21, r22, r23 = c * m21 - s * m11, c * m22 - s * m12, c * m23 - s * m13
    return (c * m11 + s * m21, c * m12 + s * m22, c * m13 + s * m23,
            ca * r21 + sa * m31, ca * r22 + sa * m32, ca * r23 + sa * m33,
            ca * m31 - sa * r21, ca * m32 - sa * r22, ca * m33 - sa * r23)


def rotated_target(R, cb, sb):
    """:math:`R\\, R_x(-\\beta)` row by row (9 numbers) from R given row by row; ``cb, sb`` of beta."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = R
    return (r11, cb * r12 - sb * r13, sb * r12 + cb * r13,
            r21, cb * r22 - sb * r23, sb * r22 + cb * r23,
            r31, cb * r32 - sb * r33, sb * r32 + cb * r33)


def solve_wrist(m, s, e):
    """Wrist angles from :math:`M = R_z(\\theta_4) R_y(s\\theta_5) R_z(e\\theta_6)` (9 floats, row by row).

    Returns a list of ``(theta4, theta5, theta6, label, singular)``: two solutions, or one
    flagged representative (theta4 = 0) when :math:`|\\sin\\theta_5| < 10^{-10}`.

    >>> sols = solve_wrist((1, 0, 0, 0, 1, 0, 0, 0, 1), 1.0, 1.0)
    >>> [round(v, 12) for v in sols[0][:3]], sols[0][4][:14]
    ([0.0, 0.0, 0.0], 'wrist singular')
    """
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = m
    sb = math.sqrt(m13 * m13 + m23 * m23)
    beta = math.atan2(sb, m33)
    if m33 >= 0.0:
        total = math.atan2(m21 - m12, m11 + m22)  # theta4 + gamma
        if sb < SINGULAR_SIN:
            text = (f"wrist singular (theta5 = 0): theta4 and theta6 are free, only theta4 {'+' if e > 0 else '-'} theta6 = "
                    f"{fmt(total)} rad is fixed; theta4 = 0 chosen")
            return [(0.0, s * beta, e * total, "noflip", text)]
        t4 = math.atan2(m23, m13)
        gamma = total - t4
    else:
        diff = math.atan2(-(m21 + m12), m22 - m11)  # theta4 - gamma
        if sb < SINGULAR_SIN:
            text = (f"wrist singular (theta5 = ±180°): theta4 and theta6 are free, only theta4 {'-' if e > 0 else '+'} theta6 = "
                    f"{fmt(diff)} rad is fixed; theta4 = 0 chosen")
            return [(0.0, s * beta, -e * diff, "noflip", text)]
        t4 = math.atan2(m23, m13)
        gamma = t4 - diff
    first, second = ("noflip", "flip") if s > 0 else ("flip", "noflip")
    return [(t4, s * beta, e * gamma, first, None),
            (t4 + _PI, -s * beta, e * (gamma + _PI), second, None)]


def rotation_rows(T):
    """The 9 rotation entries of T (N, 4, 4), row by row, as contiguous arrays of shape (N,)."""
    return tuple(np.ascontiguousarray(T[:, :3, :3].reshape(-1, 9).T))


def in_blocks(block_solver, consts, T, block=4096):
    """Run a batch solver on blocks of poses so its working arrays stay in cache; same result."""
    T = np.asarray(T, dtype=float)
    if T.shape[0] <= block:
        return block_solver(consts, T)
    parts = [block_solver(consts, T[i:i + block]) for i in range(0, T.shape[0], block)]
    return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]), parts[0][2])


def solve_wrist_batch(m, s, e):
    """Vectorised :func:`solve_wrist`: m is 9 arrays of shape (...,).

    Returns ``(theta_a, theta_b, singular)``: theta_a, theta_b of shape (..., 3) are the
    solution with :math:`\\beta \\ge 0` and its flip; where ``singular`` the flip is invalid
    and theta_a is the representative with theta4 = 0. Which of a/b is ``"noflip"``
    depends on s, as in :func:`solve_wrist`.
    """
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = m
    sb = np.sqrt(m13 * m13 + m23 * m23)
    beta = np.arctan2(sb, m33)
    pos = m33 >= 0.0
    total = np.arctan2(m21 - m12, m11 + m22)
    diff = np.arctan2(-(m21 + m12), m22 - m11)
    singular = sb < SINGULAR_SIN
    t4 = np.where(singular, 0.0, np.arctan2(m23, m13))
    gamma = np.where(pos, total - t4, t4 - diff)
    a = np.stack([t4, s * beta, e * gamma], axis=-1)
    b = np.stack([t4 + _PI, -s * beta, e * (gamma + _PI)], axis=-1)
    return a, b, singular

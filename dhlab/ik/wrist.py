"""The spherical wrist: wrist centre and the ZYZ-type solution for theta4, theta5, theta6.

Kinematic decoupling (Spong et al. 2020 sec. 5.3; Siciliano et al. 2009 sec. 2.12.2): when
axes 4, 5, 6 meet in one point, the position of that point (the wrist centre) depends on
joints 1-3 only, and the wrist angles follow from the rotation
:math:`R^3_6 = (R^0_3)^T R`.

Wrist centre (Siciliano et al. 2009 sec. 2.12.2, with the whole last link :math:`A_6` rather
than :math:`d_6` alone):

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
:math:`\\sin\\theta_5 = 0` (Siciliano et al. 2009 sec. 2.12.5 gives the atan2 of the entries; Craig 4th ed.
2018 sec. 2.8 the degenerate case; the sum and difference below keep both well conditioned):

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

Branch labels (Corke's configuration letters n/f, Corke 2023, *Robotics, Vision and Control*,
3rd ed., sec. 7.2, inverse kinematics): ``"noflip"`` is the principal ZYZ set of the wrist rotation,
:math:`\\beta \\in (0, \\pi)`, i.e. :math:`\\theta_5 = s\\beta` has the sign of s (for the Puma 560
and IRB 140, :math:`s = -1`: noflip has :math:`\\theta_5 < 0`, and the natural pose with
:math:`\\theta_4 \\approx 0` is noflip); ``"flip"`` is :math:`(\\theta_4 + \\pi, -\\theta_5, \\theta_6 + \\pi)`. When :math:`|\\sin\\theta_5| <` 1e-10
the wrist is singular: only :math:`\\theta_4 \\pm \\theta_6` is fixed, and one representative
with :math:`\\theta_4 = 0`, labelled ``"noflip"``, is returned. The threshold sits above the
rounding that the arm solution (theta1..theta3) carries into the wrist matrix: at exactly
singular FK targets :math:`|\\sin\\theta_5|` comes out up to 7e-12 (Puma 560, 500 random poses),
so below 1e-10 the two wrists are not told apart from the free family they are members of
(with ``near=`` the member nearest it is returned). The batch solvers decide on other
arithmetic, so every pose within ``SINGULAR_SIN`` = 1e-9 goes to the scalar solver, and both
agree there.

>>> import numpy as np
>>> wrist_center(np.eye(4), d6=0.1).tolist()
[0.0, 0.0, -0.1]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import fmt

__all__ = [
    "SINGULAR_SIN",
    "WRIST_SINGULAR",
    "tool_offset",
    "wrist_center",
    "wrist_center_batch",
    "wrist_constants",
    "rotate_back",
    "rotate_back_batch",
    "rotated_target",
    "rotated_target_batch",
    "solve_wrist",
    "solve_wrist_batch",
    "wrist_pair",
]

WRIST_SINGULAR = 1e-10  # |sin theta5| below this: the wrist is singular (one flagged representative)
SINGULAR_SIN = 1e-9  # the batch solvers hand poses with |sin theta5| below this to the scalar solver
_PI = math.pi


def tool_offset(a6, d6, alpha6):
    """The vector :math:`b = [a_6, d_6 \\sin\\alpha_6, d_6 \\cos\\alpha_6]` (frame 6) with :math:`p = p_c + R b`.

    >>> import math
    >>> tool_offset(0.0, 0.2, 0.0), [round(v, 12) for v in tool_offset(0.1, 0.2, math.pi / 2)]
    ((0.0, 0.0, 0.2), [0.1, 0.2, 0.0])
    """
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


@dataclass(frozen=True, slots=True)
class WristConstants:
    """Constants of a spherical orthogonal wrist (:func:`wrist_constants`).

    >>> import math
    >>> wrist_constants(-math.pi / 2, math.pi / 2, 0.0)
    WristConstants(s=1.0, e=1.0, cb=1.0, sb=0.0)
    """

    s: float  # -sin(alpha_4) = ±1
    e: float  # cos(alpha_4 + alpha_5) = ±1
    cb: float  # cos, sin of beta = alpha_4 + alpha_5 + alpha_6
    sb: float


def wrist_constants(alpha4, alpha5, alpha6):
    """:class:`WristConstants` ``(s, e, cos beta, sin beta)`` with :math:`s = -\\sin\\alpha_4`,
    :math:`e = \\cos(\\alpha_4 + \\alpha_5)`, :math:`\\beta = \\alpha_4 + \\alpha_5 + \\alpha_6`, for a
    wrist with :math:`|\\sin\\alpha_4| = |\\sin\\alpha_5| = 1`.

    The Puma 560's wrist (alpha_4 = 90°, alpha_5 = -90°, alpha_6 = 0):

    >>> import math
    >>> wrist_constants(math.pi / 2, -math.pi / 2, 0.0)
    WristConstants(s=-1.0, e=1.0, cb=1.0, sb=0.0)
    """
    s = -1.0 if math.sin(alpha4) > 0 else 1.0
    e = 1.0 if math.cos(alpha4 + alpha5) > 0 else -1.0
    beta = alpha4 + alpha5 + alpha6
    return WristConstants(s, e, math.cos(beta), math.sin(beta))


def rotate_back(m, c, s, ca, sa):
    """:math:`(R_z(\\theta) R_x(\\alpha))^T M` for M given row by row as 9 numbers (floats or arrays).

    ``c, s`` = cos, sin of theta; ``ca, sa`` = cos, sin of alpha. Pure arithmetic, so the
    same code serves the scalar and the batch solvers.

    Undoing :math:`R_z(0.3) R_x(0.5)` from :math:`M = R_z(0.3) R_x(0.5) R_y(0.2)` leaves :math:`R_y(0.2)`:

    >>> import math, numpy as np
    >>> from dhlab.transforms import rotx, roty, rotz
    >>> M = (rotz(0.3) @ rotx(0.5) @ roty(0.2)).ravel()
    >>> np.allclose(rotate_back(M, math.cos(0.3), math.sin(0.3), math.cos(0.5), math.sin(0.5)), roty(0.2).ravel())
    True
    """
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = m
    r21, r22, r23 = c * m21 - s * m11, c * m22 - s * m12, c * m23 - s * m13
    return (
        c * m11 + s * m21,
        c * m12 + s * m22,
        c * m13 + s * m23,
        ca * r21 + sa * m31,
        ca * r22 + sa * m32,
        ca * r23 + sa * m33,
        ca * m31 - sa * r21,
        ca * m32 - sa * r22,
        ca * m33 - sa * r23,
    )


def rotated_target(R, cb, sb):
    """:math:`R\\, R_x(-\\beta)` row by row (9 numbers) from R given row by row; ``cb, sb`` of beta.

    >>> import math, numpy as np
    >>> from dhlab.transforms import rotx, rotz
    >>> R = (rotz(0.3) @ rotx(0.4)).ravel()
    >>> np.allclose(rotated_target(R, math.cos(0.4), math.sin(0.4)), rotz(0.3).ravel())
    True
    """
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = R
    return (
        r11,
        cb * r12 - sb * r13,
        sb * r12 + cb * r13,
        r21,
        cb * r22 - sb * r23,
        sb * r22 + cb * r23,
        r31,
        cb * r32 - sb * r33,
        sb * r32 + cb * r33,
    )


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
        if sb < WRIST_SINGULAR:
            text = (
                f"wrist singular (theta5 = 0): theta4 and theta6 are free, only theta4 {'+' if e > 0 else '-'} theta6 = "
                f"{fmt(total)} rad is fixed; theta4 = 0 chosen"
            )
            return [(0.0, s * beta, e * total, "noflip", text)]
        t4 = math.atan2(m23, m13)
        gamma = total - t4
    else:
        diff = math.atan2(-(m21 + m12), m22 - m11)  # theta4 - gamma
        if sb < WRIST_SINGULAR:
            text = (
                f"wrist singular (theta5 = ±180°): theta4 and theta6 are free, only theta4 {'-' if e > 0 else '+'} theta6 = "
                f"{fmt(diff)} rad is fixed; theta4 = 0 chosen"
            )
            return [(0.0, s * beta, -e * diff, "noflip", text)]
        t4 = math.atan2(m23, m13)
        gamma = t4 - diff
    # noflip: beta in (0, pi), the principal ZYZ set (Corke 2023, 3rd ed., sec. 7.2, inverse kinematics, configuration "n")
    return [(t4, s * beta, e * gamma, "noflip", None), (t4 + _PI, -s * beta, e * (gamma + _PI), "flip", None)]


def wrist_pair(m11, m12, m13, m21, m22, m23, m33, s, e):
    """:func:`solve_wrist`'s two solutions from the 7 entries of M it uses, as
    ``(theta4, theta5, theta6, flip4, flip5, flip6)`` (noflip first), or None at a wrist
    singularity (:math:`|\\sin\\theta_5| <` ``WRIST_SINGULAR``), where :func:`solve_wrist` gives
    the flagged representative. The same operations as :func:`solve_wrist`, without its list.

    >>> [round(v, 12) for v in wrist_pair(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0)]
    [0.0, 1.570796326795, 0.0, 3.14159265359, -1.570796326795, 3.14159265359]
    """
    sb = math.sqrt(m13 * m13 + m23 * m23)
    if sb < WRIST_SINGULAR:
        return None
    beta = math.atan2(sb, m33)
    t4 = math.atan2(m23, m13)
    if m33 >= 0.0:
        gamma = math.atan2(m21 - m12, m11 + m22) - t4
    else:
        gamma = t4 - math.atan2(-(m21 + m12), m22 - m11)
    return t4, s * beta, e * gamma, t4 + _PI, -s * beta, e * (gamma + _PI)


def wrist_center_batch(T, b):
    """:func:`wrist_center` for T (N, 4, 4) and b from :func:`tool_offset`, as rows p_c (3, N).

    :math:`p_c = p - R\\,b`. The product R b is the BLAS one of :func:`wrist_center` (a dot
    product that starts from +0.0). When at most one :math:`b_k` is nonzero (every robot with
    :math:`a_6 = 0` and :math:`\\alpha_6 \\in \\{0, \\pi\\}` exactly, e.g. the Puma 560) it is
    computed without BLAS as :math:`r_{:k} b_k + 0` (the same number: one exact product, and
    the +0 gives the dot product's sign of zero).

    The batch of :func:`wrist_center` (rows, shape (3, N)):

    >>> import numpy as np
    >>> from dhlab.transforms import pose
    >>> T = np.stack([pose([1.0, 2.0, 3.0], rpy=[0.1, 0.2, 0.3]), pose([0.5, 0.0, 1.0], rpy=[0.0, 1.0, 0.0])])
    >>> np.allclose(wrist_center_batch(T, tool_offset(0.0, 0.2, 0.0)).T, wrist_center(T, d6=0.2))
    True
    """
    nonzero = [k for k in range(3) if b[k] != 0.0]
    if len(nonzero) > 1:
        Rb = (np.ascontiguousarray(T[:, :3, :3]).reshape(-1, 3) @ np.array(b)).reshape(-1, 3)
        return np.ascontiguousarray((T[:, :3, 3] - Rb).T)
    pc = np.ascontiguousarray(T[:, :3, 3].T)
    if nonzero:
        k = nonzero[0]
        Rb = T[:, :3, k].T * b[k]
        Rb += 0.0
        pc -= Rb
    return pc


def rotated_target_batch(R, cb, sb):
    """:func:`rotated_target` for R (3, 3, N): :math:`R\\, R_x(-\\beta)`, column by column, as (3, 3, N).

    >>> import math, numpy as np
    >>> from dhlab.transforms import rotx, rotz
    >>> R = np.stack([rotz(0.3) @ rotx(0.4), rotx(0.4)], axis=2)
    >>> out = rotated_target_batch(R, math.cos(0.4), math.sin(0.4))
    >>> out.shape, np.allclose(out[:, :, 0], rotz(0.3)), np.allclose(out[:, :, 1], np.eye(3))
    ((3, 3, 2), True, True)
    """
    out = np.empty_like(R)
    out[:, 0] = R[:, 0]
    np.multiply(R[:, 1], cb, out=out[:, 1])
    out[:, 1] -= sb * R[:, 2]
    np.multiply(R[:, 1], sb, out=out[:, 2])
    out[:, 2] += cb * R[:, 2]
    return out


def rotate_back_batch(m, c, s, ca, sa, out, work):
    """:func:`rotate_back` on rows: :math:`(R_z(\\theta) R_x(\\alpha))^T M` for M (3, 3, N), into ``out`` (3, 3, N).

    ``c, s`` (N,) or floats: cos, sin of theta; ``ca, sa``: of alpha; ``work`` (3, N) scratch.
    Row by row, with the same products and sums as :func:`rotate_back`:
    :math:`\\text{row}_1 = c\\,m_1 + s\\,m_2`, :math:`r = c\\,m_2 - s\\,m_1`,
    :math:`\\text{row}_2 = c_\\alpha r + s_\\alpha m_3`, :math:`\\text{row}_3 = c_\\alpha m_3 - s_\\alpha r`.

    >>> import math, numpy as np
    >>> from dhlab.transforms import rotx, roty, rotz
    >>> m = np.stack([rotz(0.3) @ rotx(0.5) @ roty(0.2)] * 2, axis=2)
    >>> out, work = np.empty_like(m), np.empty((3, 2))
    >>> out = rotate_back_batch(m, math.cos(0.3), math.sin(0.3), math.cos(0.5), math.sin(0.5), out, work)
    >>> np.allclose(out[:, :, 0], roty(0.2)), np.allclose(out[:, :, 1], roty(0.2))
    (True, True)
    """
    r, tmp = work, out[2]  # row 3 of out is free until the last step
    np.multiply(m[0], c, out=out[0])
    out[0] += np.multiply(m[1], s, out=tmp)
    np.multiply(m[1], c, out=r)
    r -= np.multiply(m[0], s, out=tmp)
    np.multiply(r, ca, out=out[1])
    out[1] += np.multiply(m[2], sa, out=tmp)
    np.multiply(m[2], ca, out=out[2])
    out[2] -= np.multiply(r, sa, out=r)
    return out


def solve_wrist_batch(m, s, e, out_a, out_b):
    """Vectorised :func:`solve_wrist`: m (3, 3, N) rows of M; writes the angles into ``out_a``, ``out_b`` (3, N).

    ``out_a`` = (theta4, theta5, theta6) is the solution with :math:`s\\,\\theta_5 = \\beta \\ge 0` and
    ``out_b`` = :math:`(\\theta_4 + \\pi, -\\theta_5, \\theta_6 + e\\pi)` its flip. Returns ``singular`` (N,)
    bool, :math:`|\\sin\\theta_5| <` ``SINGULAR_SIN`` (the band the scalar solver decides): there the flip is invalid and ``out_a`` is the representative with theta4 = 0. Which of
    a/b is ``"noflip"`` depends on s, as in :func:`solve_wrist`. Same equations as
    :func:`solve_wrist` (module docstring); m31, m32 are not used.

    :math:`M = R_z(0.3) R_y(0.4) R_z(0.5)` and the singular :math:`R_z(0.3) R_z(0.5)` (theta5 = 0):

    >>> import numpy as np
    >>> from dhlab.transforms import roty, rotz
    >>> m = np.stack([rotz(0.3) @ roty(0.4) @ rotz(0.5), rotz(0.3) @ rotz(0.5)], axis=2)
    >>> out_a, out_b = np.empty((3, 2)), np.empty((3, 2))
    >>> singular = solve_wrist_batch(m, 1.0, 1.0, out_a, out_b)
    >>> np.round(out_a[:, 0], 12).tolist(), np.round(out_a[:, 1], 12).tolist(), singular.tolist()
    ([0.3, 0.4, 0.5], [0.0, 0.0, 0.8], [False, True])
    """
    m11, m12, m13 = m[0]
    m21, m22, m23 = m[1]
    m33 = m[2, 2]
    t4, t5, t6 = out_a
    sb = np.multiply(m13, m13)
    sb += m23 * m23
    np.sqrt(sb, out=sb)  # sin(beta) >= 0
    beta = np.arctan2(sb, m33)
    np.multiply(beta, s, out=t5)
    np.multiply(beta, -s, out=out_b[1])
    total = np.arctan2(m21 - m12, m11 + m22)  # theta4 + gamma (used where m33 >= 0)
    diff = np.arctan2(-(m21 + m12), m22 - m11)  # theta4 - gamma (used where m33 < 0)
    singular = sb < SINGULAR_SIN
    np.arctan2(m23, m13, out=t4)
    if singular.any():
        t4[singular] = 0.0
    total -= t4  # gamma = (theta4 + gamma) - theta4 ...
    np.subtract(t4, diff, out=diff)  # ... or theta4 - (theta4 - gamma)
    np.copyto(total, diff, where=~(m33 >= 0.0))
    np.multiply(total, e, out=t6)
    np.add(t4, _PI, out=out_b[0])
    total += _PI
    np.multiply(total, e, out=out_b[2])
    return singular

"""Denavit-Hartenberg link transforms and the forward-kinematics recurrence.

Standard DH (Spong et al. 2020, eq. 3.10; Siciliano et al. 2009, eq. 2.52):

.. math::
    A_i = R_z(\\theta_i)\\, T_z(d_i)\\, T_x(a_i)\\, R_x(\\alpha_i) =
    \\begin{bmatrix}
    c_{\\theta} & -s_{\\theta} c_{\\alpha} & s_{\\theta} s_{\\alpha} & a c_{\\theta} \\\\
    s_{\\theta} & c_{\\theta} c_{\\alpha} & -c_{\\theta} s_{\\alpha} & a s_{\\theta} \\\\
    0 & s_{\\alpha} & c_{\\alpha} & d \\\\ 0 & 0 & 0 & 1 \\end{bmatrix}

Modified DH (Craig 2005, eq. 3.6), where row i holds :math:`a_{i-1}, \\alpha_{i-1}`:

.. math::
    {}^{i-1}T_i = R_x(\\alpha_{i-1})\\, T_x(a_{i-1})\\, R_z(\\theta_i)\\, T_z(d_i)

Forward kinematics is the product :math:`T = B\\, A_1(q_1) \\cdots A_n(q_n)\\, E` with base
B and tool E. Joint variables: for a revolute joint :math:`\\theta_i = q_i + \\theta^0_i`,
for a prismatic joint :math:`d_i = q_i + d^0_i`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["standard_link", "modified_link", "joint_values", "fk_chain", "fk_batch"]


def standard_link(a, alpha, d, theta):
    """Standard DH link transform :math:`A_i`, shape (4, 4).

    >>> np.round(standard_link(1.0, 0.0, 0.0, np.pi / 2)[:3, 3], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array([
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ])


def modified_link(a, alpha, d, theta):
    """Modified (Craig) DH link transform, shape (4, 4); ``a, alpha`` are :math:`a_{i-1}, \\alpha_{i-1}`.

    >>> np.round(modified_link(1.0, 0.0, 0.5, 0.0)[:3, 3], 12).tolist()
    [1.0, 0.0, 0.5]
    """
    ct, st = math.cos(theta), math.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    return np.array([
        [ct, -st, 0.0, a],
        [st * ca, ct * ca, -sa, -sa * d],
        [st * sa, ct * sa, ca, ca * d],
        [0.0, 0.0, 0.0, 1.0],
    ])


def joint_values(is_prismatic, theta0, d0, q):
    """Return ``(theta, d)`` arrays for joint vector(s) q of shape (..., n)."""
    q = np.asarray(q, dtype=float)
    theta = np.where(is_prismatic, theta0, theta0 + q)
    d = np.where(is_prismatic, d0 + q, d0)
    return theta, d


def fk_chain(convention, a, alpha, d0, theta0, is_prismatic, base, tool, q):
    """All frames of one joint vector: shape (n + 1, 4, 4), frame 0 = base, frame n = last DH frame.

    The tool is not included; the end-effector pose is ``frames[-1] @ tool``.
    """
    link = standard_link if convention == "standard" else modified_link
    frames = np.empty((len(q) + 1, 4, 4))
    T = np.asarray(base, dtype=float)
    frames[0] = T
    for i, qi in enumerate(q):
        if is_prismatic[i]:
            A = link(a[i], alpha[i], d0[i] + qi, theta0[i])
        else:
            A = link(a[i], alpha[i], d0[i], theta0[i] + qi)
        T = T @ A
        frames[i + 1] = T
    return frames


def fk_batch(convention, a, alpha, d0, theta0, is_prismatic, base, tool, Q, chunk=8192):
    """End-effector poses for Q of shape (N, n): returns (N, 4, 4).

    The recurrence works on columns, not on 4x4 products: with
    :math:`T = [x\\; y\\; z\\; p]`, a standard link updates

    .. math::
        x' = c_\\theta x + s_\\theta y, \\quad y'' = -s_\\theta x + c_\\theta y, \\quad
        p' = p + d\\, z + a\\, x', \\\\
        y' = c_\\alpha y'' + s_\\alpha z, \\quad z' = -s_\\alpha y'' + c_\\alpha z,

    each a handful of whole-array operations. Work is done in chunks that fit in cache.
    """
    Q = np.asarray(Q, dtype=float)
    N, n = Q.shape
    out = np.empty((N, 4, 4))
    out[:, 3, :3] = 0.0
    out[:, 3, 3] = 1.0
    ca = [math.cos(v) for v in alpha]
    sa = [math.sin(v) for v in alpha]
    base = np.asarray(base, dtype=float)
    tool = np.asarray(tool, dtype=float)
    tool_is_identity = bool(np.array_equal(tool, np.eye(4)))
    for start in range(0, N, chunk):
        q = Q[start:start + chunk]
        m = q.shape[0]
        # columns of the running transform, each a list of 3 arrays (or scalars at first)
        x = [np.full(m, base[r, 0]) for r in range(3)]
        y = [np.full(m, base[r, 1]) for r in range(3)]
        z = [np.full(m, base[r, 2]) for r in range(3)]
        p = [np.full(m, base[r, 3]) for r in range(3)]
        for i in range(n):
            if is_prismatic[i]:
                th = theta0[i]
                ct, st = math.cos(th), math.sin(th)
                dd = d0[i] + q[:, i]
            else:
                th = q[:, i] + theta0[i] if theta0[i] != 0.0 else q[:, i]
                ct, st = np.cos(th), np.sin(th)
                dd = d0[i]
            if convention == "standard":
                x, y, z, p = _standard_step(x, y, z, p, ct, st, dd, a[i], ca[i], sa[i])
            else:
                x, y, z, p = _modified_step(x, y, z, p, ct, st, dd, a[i], ca[i], sa[i])
        for r in range(3):
            blk = out[start:start + m]
            blk[:, r, 0], blk[:, r, 1], blk[:, r, 2], blk[:, r, 3] = x[r], y[r], z[r], p[r]
    if not tool_is_identity:
        out = out @ tool
    return out


def _rot_about_z(x, y, c, s):
    """Columns of R Rz(angle): x' = c x + s y, y' = -s x + c y."""
    xn = [c * x[r] + s * y[r] for r in range(3)]
    yn = [c * y[r] - s * x[r] for r in range(3)]
    return xn, yn


def _rot_about_x(y, z, c, s):
    """Columns of R Rx(angle): y' = c y + s z, z' = -s y + c z (scalar c, s)."""
    if s == 0.0 and c == 1.0:
        return y, z
    if c == 0.0:  # alpha = ±pi/2: a swap with a sign, no multiplications
        if s > 0:
            return z, [-v for v in y]
        return [-v for v in z], y
    yn = [c * y[r] + s * z[r] for r in range(3)]
    zn = [c * z[r] - s * y[r] for r in range(3)]
    return yn, zn


def _standard_step(x, y, z, p, ct, st, d, a, ca, sa):
    x, y = _rot_about_z(x, y, ct, st)
    p = [p[r] + d * z[r] if _nonzero(d) else p[r] for r in range(3)]
    if a != 0.0:
        p = [p[r] + a * x[r] for r in range(3)]
    y, z = _rot_about_x(y, z, ca, sa)
    return x, y, z, p


def _modified_step(x, y, z, p, ct, st, d, a, ca, sa):
    y, z = _rot_about_x(y, z, ca, sa)
    if a != 0.0:
        p = [p[r] + a * x[r] for r in range(3)]
    x, y = _rot_about_z(x, y, ct, st)
    p = [p[r] + d * z[r] if _nonzero(d) else p[r] for r in range(3)]
    return x, y, z, p


def _nonzero(d):
    return not (np.isscalar(d) and d == 0.0)

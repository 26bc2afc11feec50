"""The PPPR gantry: three prismatic axes and a spin about the last axis (a pick-and-place gantry).

Class ``gantry-PPPR``: joints 1-3 prismatic with independent axes (det[z0 z1 z2] != 0, as the
Cartesian PPP of :mod:`dhlab.ik.prismatic`), joint 4 revolute. The first three joints only
translate, so the rotation before joint 4 is the constant :math:`R_3 = \\prod_{i \\le 3}
R_z(\\theta_i) R_x(\\alpha_i)` and the end frame is

.. math::
    R = R_3\\, R_z(\\theta_4)\\, R_x(\\alpha_4), \\qquad
    p = p_0 + [z_0\\; z_1\\; z_2]\\, d + R_3 (a_4 \\cos\\theta_4,\\; a_4 \\sin\\theta_4,\\; d_4)^T

(the Cartesian and gantry geometries, Siciliano et al. 2009 sec. 1.2.1, with a revolute wrist). With
:math:`\\alpha_4 \\in \\{0°, 180°\\}` the end frame's z axis is the spin axis. The gantry controls 4
numbers: the position and the rotation about that axis. One solution:

1. :math:`\\theta_4` of the best-fit rotation about z: with :math:`M = R_3^T R R_x(-\\alpha_4)`,
   :math:`\\theta_4 = \\operatorname{atan2}(M_{10} - M_{01}, M_{00} + M_{11})` (exact when the
   target's z axis is the spin axis; otherwise the nearest spin, the tilt is ignored);
2. :math:`d = [z_0\\; z_1\\; z_2]^{-1} (p - p_0 - R_3 (a_4 c_4, a_4 s_4, d_4)^T)`.

There are no singular poses.

>>> from dhlab import load_robot
>>> g = load_robot("gantry_pppr")
>>> g.geometry.name, len(g.ik(g.fk([0.4, 0.3, 0.2, 1.0])))
('gantry-PPPR', 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..dh import fk_chain
from .chain import deg, fmt
from .geometry import Controls, Rules
from .residual import xyz_spin_residual

__all__ = ["GantryPPPR", "GantryConstants", "GEOMETRIES"]


@dataclass(frozen=True, slots=True)
class GantryConstants:
    """Constants of the PPPR gantry (tuples, so they cannot change).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = GantryPPPR.prepare(chain_from_robot(dhlab.load_robot("gantry_pppr")))
    >>> isinstance(c, GantryConstants), is_frozen(c)
    (True, True)
    """

    p0: tuple  # (3,) the origin of frame 3 at zero extensions
    Minv: tuple  # (3, 3) rows of [z0 z1 z2]^-1
    R3: tuple  # (3, 3) rows of the constant rotation before joint 4
    d0: tuple  # the d offsets of joints 1-3
    a4: float
    d4: float
    eps4: float  # cos(alpha_4) = ±1


def _affine(chain):
    """p0, [z0 z1 z2] and R3 of the first three (prismatic) joints at zero extension."""
    args = ("standard", chain.a, chain.alpha, chain.d, chain.theta, [True] * 3, np.eye(4), np.eye(4))
    F = fk_chain(*args, [0.0, 0.0, 0.0])
    return F[3][:3, 3], np.column_stack([F[i][:3, 2] for i in range(3)]), F[3][:3, :3]


def _rows(M):
    return tuple(tuple(float(v) for v in row) for row in np.asarray(M))


def _spin(c, R):
    """Step 1 for R of shape (..., 3, 3): theta4 of the best-fit rotation about z."""
    R3 = np.array(c.R3)
    # columns 0 and 1 of R Rx(-alpha4) are R's x and eps4 * R's y (sin alpha4 = 0)
    M = np.swapaxes(R3.T @ R, -1, -2)[..., :2, :]  # rows: (R3^T x)^T, (R3^T y)^T
    return np.arctan2(M[..., 0, 1] - c.eps4 * M[..., 1, 0], M[..., 0, 0] + c.eps4 * M[..., 1, 1])


class GantryPPPR:
    """gantry-PPPR: three prismatic axes and a spin about the last; controls position and spin.

    >>> import dhlab
    >>> arm = dhlab.load_robot("gantry_pppr")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.2, 0.3, 0.1, 0.5]), limits=False))
    ('gantry-PPPR', <Controls.XYZ_SPIN: 'xyz-spin'>, 1)
    """

    NAME = "gantry-PPPR"
    CONTROLS = Controls.XYZ_SPIN
    COUNT = 1
    TYPES = ("PPPR",)
    residual = staticmethod(xyz_spin_residual)

    @staticmethod
    def recognise(chain):
        """Rules: PPPR, independent prismatic axes, alpha_4 in {0°, 180°}.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("gantry_pppr")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = GantryPPPR.recognise(chain)
        >>> ok, len(rules)
        (True, 4)
        """
        _, M, _ = _affine(chain)
        det = float(np.linalg.det(M))
        rules = Rules("n = 4 joints PPPR: three slides and a spin")
        rules.check(
            abs(det) > 1e-9,
            f"the slide axes z0, z1, z2 are independent (det[z0 z1 z2] = {fmt(det)})",
            f"the slide axes z0, z1, z2 are not independent (det = {fmt(det)}): some positions cannot be reached",
        )
        rules.check(
            chain.PAR(4),
            f"the end frame's z axis is the spin axis (alpha_4 = {deg(chain.alpha[3])})",
            f"alpha_4 = {deg(chain.alpha[3])}: the end frame's z axis is not the spin axis; put that tool "
            "twist in the robot's tool transform",
        )
        rules.note("target: the position and the rotation about the spin axis (the tilt is out of reach)")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("gantry_pppr")
        >>> chain = chain_from_robot(arm)
        >>> c = GantryPPPR.prepare(chain)
        >>> c.p0, c.d0, c.a4, c.d4, c.eps4
        ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, 0.1, 1.0)
        """
        p0, M, R3 = _affine(chain)
        return GantryConstants(
            p0=tuple(float(v) for v in p0),
            Minv=_rows(np.linalg.inv(M)),
            R3=_rows(R3),
            d0=tuple(chain.d[:3]),
            a4=chain.a[3],
            d4=chain.d[3],
            eps4=1.0 if math.cos(chain.alpha[3]) > 0 else -1.0,
        )

    @staticmethod
    def solve(c, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("gantry_pppr")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.2, 0.3, 0.1, 0.5]
        >>> T = arm.fk(q)
        >>> cands, reason = GantryPPPR.solve(GantryPPPR.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
        (1, None, True)
        """
        (r11, r12, _, px), (r21, r22, _, py), (r31, r32, _, pz) = np.asarray(T, dtype=float)[:3].tolist()
        (u11, u12, u13), (u21, u22, u23), (u31, u32, u33) = c.R3
        # A = R3^T R: theta4 = atan2(A21 - eps4 A12, A11 + eps4 A22)
        a11 = u11 * r11 + u21 * r21 + u31 * r31
        a12 = u11 * r12 + u21 * r22 + u31 * r32
        a21 = u12 * r11 + u22 * r21 + u32 * r31
        a22 = u12 * r12 + u22 * r22 + u32 * r32
        t4 = math.atan2(a21 - c.eps4 * a12, a11 + c.eps4 * a22)
        x, y, z = c.a4 * math.cos(t4), c.a4 * math.sin(t4), c.d4  # frame 3 to the tool origin, in frame 3
        p0 = c.p0
        v = (
            px - p0[0] - (u11 * x + u12 * y + u13 * z),
            py - p0[1] - (u21 * x + u22 * y + u23 * z),
            pz - p0[2] - (u31 * x + u32 * y + u33 * z),
        )
        d = [d0 + m[0] * v[0] + m[1] * v[1] + m[2] * v[2] for d0, m in zip(c.d0, c.Minv)]
        return [(d + [t4], {}, None)], None

    @staticmethod
    def solve_batch(c, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("gantry_pppr")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.2, 0.3, 0.1, 0.5]), arm.fk([0.4, 0.1, 0.2, -1.0])])
        >>> values, valid, branches = GantryPPPR.solve_batch(GantryPPPR.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 1, 4), [1, 1])
        >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        T = np.asarray(T, dtype=float)
        t4 = _spin(c, T[:, :3, :3])
        local = np.stack([c.a4 * np.cos(t4), c.a4 * np.sin(t4), np.full_like(t4, c.d4)], axis=1)
        o3 = T[:, :3, 3] - np.array(c.p0) - local @ np.array(c.R3).T
        values = np.empty((len(T), 1, 4))
        values[:, 0, :3] = o3 @ np.array(c.Minv).T + np.array(c.d0)
        values[:, 0, 3] = t4
        return values, np.ones((len(T), 1), bool), [{}]


GEOMETRIES = (GantryPPPR,)

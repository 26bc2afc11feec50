"""Arms with prismatic joints: Cartesian PPP, cylindrical RPP and PRP. They control position.

**Cartesian PPP.** With all three joints prismatic the rotation is constant and the position
is affine in the extensions, :math:`p = p_0 + [z_0\\; z_1\\; z_2]\\, d`, so
:math:`d = [z_0\\; z_1\\; z_2]^{-1} (p - p_0)`: one solution when the three axes are
independent (Spong et al. 2020, Cartesian manipulator).

**Cylindrical RPP** (Spong Table 3.2, generalised). Axis 2 is parallel to axis 1
(:math:`\\epsilon_1 = \\cos\\alpha_1 = \\pm 1`) and axis 3 perpendicular to axis 2
(:math:`s = \\sin\\alpha_2 = \\pm 1`). In the frame turned by :math:`\\theta_1`,

.. math::
    v = \\begin{bmatrix} a_1 + W c_{\\theta_2} + s d_3 s_{\\theta_2} \\\\
        \\epsilon_1 (W s_{\\theta_2} - s d_3 c_{\\theta_2}) \\\\
        d_1 + \\epsilon_1 (d_2 + s a_3 s_{\\theta_3}) \\end{bmatrix},
    \\quad W = a_2 + a_3 c_{\\theta_3},

so :math:`d_2` follows from z, :math:`d_3` from :math:`|v_{xy}| = \\rho = \\sqrt{x^2 + y^2}`,
:math:`d_3 = -s a_1 s_{\\theta_2} \\pm \\sqrt{a_1^2 s_{\\theta_2}^2 - |g|^2 + \\rho^2}` with
:math:`g = (a_1 + W c_{\\theta_2}, W s_{\\theta_2})`, and
:math:`\\theta_1 = \\operatorname{atan2}(y, x) - \\operatorname{atan2}(v_y, v_x)`.
For Spong's table this is :math:`\\theta_1 = \\operatorname{atan2}(-x, y)`,
:math:`d_3 = \\rho`, :math:`d_2 = z - d_1`.

**PRP.** A vertical prismatic joint, then a revolute joint about a parallel axis, then a
prismatic joint perpendicular to it: :math:`d_1` from z, :math:`d_3 = \\pm\\sqrt{X^2 + Y^2 - W^2}`
and :math:`\\theta_2 = \\operatorname{atan2}(Y, X) - \\operatorname{atan2}(-s d_3, W)`.

Branches: ``reach: forward`` for the larger root of :math:`d_3`, ``backward`` for the
other (usually a negative extension, dropped by the joint limits).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import deg, fmt
from .geometry import Controls, Rules
from .residual import position_residual

__all__ = ["CartesianPPP", "CylindricalRPP", "PRP", "GEOMETRIES"]

ON_AXIS = 1e-12
#: A PRP target this close (in X^2 + Y^2 - W^2, relative to W^2) to the cylinder its offset slide
#: sweeps is on it: the two roots of d3 meet at 0 (a point from FK at d3 = 0 can miss by 1e-18).
CYLINDER_TOL = 1e-12


@dataclass(frozen=True, slots=True)
class AffineConstants:
    """Constants of the Cartesian PPP arm: :math:`d = d_0 + M^{-1} (p - p_0)` (read-only arrays).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = CartesianPPP.prepare(chain_from_robot(dhlab.load_robot("cartesian_ppp")))
    >>> isinstance(c, AffineConstants), is_frozen(c)
    (True, True)
    """

    p0: np.ndarray  # (3,) the origin of the last frame at zero extensions
    Minv: np.ndarray  # (3, 3) the inverse of [z0 z1 z2]
    d0: tuple  # the d offsets of the table


@dataclass(frozen=True, slots=True)
class CylindricalConstants:
    """Constants of the cylindrical RPP arm (see the module docstring).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = CylindricalRPP.prepare(chain_from_robot(dhlab.load_robot("cylindrical_rpp")))
    >>> isinstance(c, CylindricalConstants), is_frozen(c)
    (True, True)
    """

    a1: float
    e1: float  # cos(alpha_1) = ±1
    s: float  # sin(alpha_2) = ±1
    W: float  # a2 + a3 cos(theta3)
    c2: float  # cos, sin of the constant theta2
    s2: float
    g2: float  # |g|^2
    d1: float
    za3: float  # s a3 sin(theta3)


@dataclass(frozen=True, slots=True)
class PRPConstants:
    """Constants of the PRP arm (see the module docstring).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = PRP.prepare(chain_from_robot(dhlab.Robot.from_dh([0, 0.1, 0], [0, -np.pi / 2, 0], [0.5, 0, 0], [0, 0, 0], types="PRP", limits=[[0, 0.5], [-3.2, 3.2], [0.1, 0.6]])))
    >>> isinstance(c, PRPConstants), is_frozen(c)
    (True, True)
    """

    a1: float
    e1: float  # cos(alpha_1) = ±1
    s: float  # sin(alpha_2) = ±1
    W: float  # a2 + a3 cos(theta3)
    Zc: float  # d2 + s a3 sin(theta3)
    c1: float  # cos, sin of the constant theta1
    s1: float


def _read_only(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


class CartesianPPP:
    """cartesian-PPP: three prismatic joints with independent axes.

    >>> import dhlab
    >>> arm = dhlab.load_robot("cartesian_ppp")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.1, 0.2, 0.3]), limits=False))
    ('cartesian-PPP', <Controls.POSITION: 'position'>, 1)
    """

    NAME = "cartesian-PPP"
    CONTROLS = Controls.POSITION
    COUNT = 1
    TYPES = ("PPP",)
    residual = staticmethod(position_residual)

    @staticmethod
    def _affine(chain):
        """p0 and the matrix [z0 z1 z2] of the affine map d -> p."""
        from ..dh import fk_chain

        args = ("standard", chain.a, chain.alpha, chain.d, chain.theta, [True] * 3, np.eye(4), np.eye(4))
        F = fk_chain(*args, [0.0, 0.0, 0.0])
        return F[-1][:3, 3], np.column_stack([F[i][:3, 2] for i in range(3)])

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cartesian_ppp")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = CartesianPPP.recognise(chain)
        >>> ok, len(rules)
        (True, 2)
        """
        if chain.types != "PPP":
            return False, []
        _, M = CartesianPPP._affine(chain)
        det = float(np.linalg.det(M))
        reasons = ["n = 3 prismatic joints: the orientation is constant and p is affine in (d1, d2, d3)"]
        if abs(det) > 1e-9:
            return True, reasons + [f"the joint axes z0, z1, z2 are independent (det[z0 z1 z2] = {fmt(det)})"]
        return False, reasons + [
            f"the joint axes z0, z1, z2 are not independent (det = {fmt(det)}): some positions cannot be reached"
        ]

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cartesian_ppp")
        >>> chain = chain_from_robot(arm)
        >>> c = CartesianPPP.prepare(chain)
        >>> c.p0.tolist(), np.round(c.Minv, 12).tolist(), c.d0
        ([0.0, 0.0, 0.0], [[0.0, -0.0, 1.0], [-0.0, 1.0, 0.0], [1.0, 0.0, 0.0]], (0.0, 0.0, 0.0))
        """
        p0, M = CartesianPPP._affine(chain)
        return AffineConstants(_read_only(p0), _read_only(np.linalg.inv(M)), tuple(chain.d[:3]))

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cartesian_ppp")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.1, 0.2, 0.3]
        >>> T = arm.fk(q)
        >>> cands, reason = CartesianPPP.solve(CartesianPPP.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
        (1, None, True)
        """
        p0, Minv, d0 = consts.p0, consts.Minv, consts.d0
        d = Minv @ (T[:3, 3] - p0)
        return [([d0[i] + float(d[i]) for i in range(3)], {}, None)], None

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cartesian_ppp")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.1, 0.2, 0.3]), arm.fk([0.3, 0.1, 0.2])])
        >>> values, valid, branches = CartesianPPP.solve_batch(CartesianPPP.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 1, 3), [1, 1])
        >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        p0, Minv, d0 = consts.p0, consts.Minv, consts.d0
        d = (T[:, :3, 3] - p0) @ Minv.T + np.asarray(d0)
        return d[:, None, :], np.ones((len(T), 1), bool), [{}]


def _rp_reasons(chain, types, par_i, ortho_i):
    if chain.types != types:
        return False, []
    rules = Rules(f"n = 3 joints of types {types}")
    rules.check(
        chain.PAR(par_i),
        f"axes {par_i} and {par_i + 1} are parallel (alpha_{par_i} = {deg(chain.alpha[par_i - 1])})",
        f"axes {par_i} and {par_i + 1} are not parallel (alpha_{par_i} = {deg(chain.alpha[par_i - 1])}, "
        "need 0° or 180°)",
    )
    rules.check(
        chain.ORTHO(ortho_i),
        f"axis {ortho_i + 1} is perpendicular to axis {ortho_i} (alpha_{ortho_i} = "
        f"{deg(chain.alpha[ortho_i - 1])}): the last joint slides radially",
        f"axis {ortho_i + 1} is not perpendicular to axis {ortho_i} (alpha_{ortho_i} = "
        f"{deg(chain.alpha[ortho_i - 1])}, need ±90°)",
    )
    return rules.result()


class CylindricalRPP:
    """cylindrical-RPP: rotate about a vertical axis, slide vertically, slide radially.

    >>> import dhlab
    >>> arm = dhlab.load_robot("cylindrical_rpp")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.2, 0.3]), limits=False))
    ('cylindrical-RPP', <Controls.POSITION: 'position'>, 2)
    """

    NAME = "cylindrical-RPP"
    CONTROLS = Controls.POSITION
    COUNT = 2  # forward and backward
    TYPES = ("RPP",)
    residual = staticmethod(position_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cylindrical_rpp")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = CylindricalRPP.recognise(chain)
        >>> ok, len(rules)
        (True, 3)
        """
        return _rp_reasons(chain, "RPP", 1, 2)

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cylindrical_rpp")
        >>> chain = chain_from_robot(arm)
        >>> CylindricalRPP.prepare(chain)
        CylindricalConstants(a1=0.0, e1=1.0, s=-1.0, W=0.0, c2=1.0, s2=0.0, g2=0.0, d1=0.4, za3=-0.0)
        """
        a1, a2, a3 = chain.a
        e1, s = math.cos(chain.alpha[0]), math.sin(chain.alpha[1])
        t2, t3 = chain.theta[1], chain.theta[2]
        W = a2 + a3 * math.cos(t3)
        g2 = (a1 + W * math.cos(t2)) ** 2 + (W * math.sin(t2)) ** 2
        return CylindricalConstants(a1, e1, s, W, math.cos(t2), math.sin(t2), g2, chain.d[0], s * a3 * math.sin(t3))

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cylindrical_rpp")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.2, 0.3]
        >>> T = arm.fk(q)
        >>> cands, reason = CylindricalRPP.solve(CylindricalRPP.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, 3], T[:3, 3], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        c = consts
        a1, e1, s, W, c2, s2, g2, d1, za3 = c.a1, c.e1, c.s, c.W, c.c2, c.s2, c.g2, c.d1, c.za3
        x, y, z = T[0, 3], T[1, 3], T[2, 3]
        d2 = e1 * (z - d1) - za3
        rho2 = x * x + y * y
        b = -s * a1 * s2
        disc = b * b - g2 + rho2
        if disc < 0.0:
            r_min = math.sqrt(max(g2 - b * b, 0.0))
            return [], (
                f"out of reach: the point is {fmt(math.sqrt(rho2))} m from axis 1, inside the "
                f"cylinder of radius {fmt(r_min)} m that the arm cannot enter"
            )
        root = math.sqrt(disc)
        out = []
        for d3, label in ((b + root, "forward"), (b - root, "backward")):
            vx = a1 + W * c2 + s * d3 * s2
            vy = e1 * (W * s2 - s * d3 * c2)
            singular = None
            if abs(vx) + abs(vy) < ON_AXIS:
                t1 = 0.0
                singular = "the point is on axis 1: theta1 is free (0 chosen)"
            else:
                t1 = math.atan2(y, x) - math.atan2(vy, vx)
            out.append(([t1, d2, d3], {"reach": label}, singular))
            if root == 0.0:
                break
        return out, None

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("cylindrical_rpp")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.2, 0.3]), arm.fk([-1.0, 0.4, 0.2])])
        >>> values, valid, branches = CylindricalRPP.solve_batch(CylindricalRPP.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 3), [2, 2])
        >>> all(np.allclose(arm.fk(v)[:3, 3], T[0][:3, 3], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        c = consts
        a1, e1, s, W, c2, s2, g2, d1, za3 = c.a1, c.e1, c.s, c.W, c.c2, c.s2, c.g2, c.d1, c.za3
        x, y, z = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
        d2 = e1 * (z - d1) - za3
        b = -s * a1 * s2
        disc = b * b - g2 + x * x + y * y
        ok = disc >= 0.0
        root = np.sqrt(np.where(ok, disc, 0.0))
        d3 = np.stack([b + root, b - root], axis=1)
        vx = a1 + W * c2 + s * d3 * s2
        vy = e1 * (W * s2 - s * d3 * c2)
        t1 = np.arctan2(y, x)[:, None] - np.arctan2(vy, vx)
        values = np.stack([t1, np.repeat(d2[:, None], 2, axis=1), d3], axis=2)
        valid = np.stack([ok, ok & (root > 0.0)], axis=1)
        return values, valid, [{"reach": "forward"}, {"reach": "backward"}]


class PRP:
    """PRP: slide along axis 1, rotate about a parallel axis 2, slide perpendicular to it.

    >>> import dhlab
    >>> arm = dhlab.Robot.from_dh([0, 0.1, 0], [0, -np.pi / 2, 0], [0.5, 0, 0], [0, 0, 0], types="PRP", limits=[[0, 0.5], [-3.2, 3.2], [0.1, 0.6]])
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.2, 0.3, 0.4]), limits=False))
    ('PRP', <Controls.POSITION: 'position'>, 2)
    """

    NAME = "PRP"
    CONTROLS = Controls.POSITION
    COUNT = 2  # forward and backward
    TYPES = ("PRP",)
    residual = staticmethod(position_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0, 0.1, 0], [0, -np.pi / 2, 0], [0.5, 0, 0], [0, 0, 0], types="PRP", limits=[[0, 0.5], [-3.2, 3.2], [0.1, 0.6]])
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = PRP.recognise(chain)
        >>> ok, len(rules)
        (True, 3)
        """
        return _rp_reasons(chain, "PRP", 1, 2)

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0, 0.1, 0], [0, -np.pi / 2, 0], [0.5, 0, 0], [0, 0, 0], types="PRP", limits=[[0, 0.5], [-3.2, 3.2], [0.1, 0.6]])
        >>> chain = chain_from_robot(arm)
        >>> PRP.prepare(chain)
        PRPConstants(a1=0.0, e1=1.0, s=-1.0, W=0.1, Zc=0.0, c1=1.0, s1=0.0)
        """
        a1, a2, a3 = chain.a
        e1, s = math.cos(chain.alpha[0]), math.sin(chain.alpha[1])
        t1, t3 = chain.theta[0], chain.theta[2]
        W = a2 + a3 * math.cos(t3)
        Zc = chain.d[1] + s * a3 * math.sin(t3)
        return PRPConstants(a1, e1, s, W, Zc, math.cos(t1), math.sin(t1))

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0, 0.1, 0], [0, -np.pi / 2, 0], [0.5, 0, 0], [0, 0, 0], types="PRP", limits=[[0, 0.5], [-3.2, 3.2], [0.1, 0.6]])
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> q = [0.2, 0.3, 0.4]
        >>> T = arm.fk(q)
        >>> cands, reason = PRP.solve(PRP.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(fk(values)[:3, 3], T[:3, 3], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        c = consts
        a1, e1, s, W, Zc, c1, s1 = c.a1, c.e1, c.s, c.W, c.Zc, c.c1, c.s1
        x, y, z = T[0, 3], T[1, 3], T[2, 3]
        d1 = z - e1 * Zc
        X = c1 * x + s1 * y - a1
        Y = e1 * (-s1 * x + c1 * y)
        disc = X * X + Y * Y - W * W
        if disc < 0.0 and disc >= -CYLINDER_TOL * W * W:
            disc = 0.0  # on the cylinder, within rounding
        if disc < 0.0:
            return [], (
                f"out of reach: the point is {fmt(math.hypot(X, Y))} m from axis 2, inside the "
                f"cylinder of radius {fmt(abs(W))} m that the arm cannot enter"
            )
        root = math.sqrt(disc)
        out = []
        for d3, label in ((root, "forward"), (-root, "backward")):
            singular = None
            if abs(X) + abs(Y) < ON_AXIS:
                t2, singular = 0.0, "the point is on axis 2: theta2 is free (0 chosen)"
            else:
                t2 = math.atan2(Y, X) - math.atan2(-s * d3, W)
                if root == 0.0:
                    singular = (
                        "the point is on the cylinder the offset slide sweeps: d3 = 0, both reach branches coincide"
                    )
            out.append(([d1, t2, d3], {"reach": label}, singular))
            if root == 0.0:
                break
        return out, None

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0, 0.1, 0], [0, -np.pi / 2, 0], [0.5, 0, 0], [0, 0, 0], types="PRP", limits=[[0, 0.5], [-3.2, 3.2], [0.1, 0.6]])
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.2, 0.3, 0.4]), arm.fk([0.1, -1.0, 0.2])])
        >>> values, valid, branches = PRP.solve_batch(PRP.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 3), [2, 2])
        >>> all(np.allclose(fk(v)[:3, 3], T[0][:3, 3], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        c = consts
        a1, e1, s, W, Zc, c1, s1 = c.a1, c.e1, c.s, c.W, c.Zc, c.c1, c.s1
        x, y, z = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
        d1 = z - e1 * Zc
        X = c1 * x + s1 * y - a1
        Y = e1 * (-s1 * x + c1 * y)
        disc = X * X + Y * Y - W * W
        ok = disc >= -CYLINDER_TOL * W * W
        root = np.sqrt(np.where(disc > 0.0, disc, 0.0))
        d3 = np.stack([root, -root], axis=1)
        t2 = np.arctan2(Y, X)[:, None] - np.arctan2(-s * d3, W)
        values = np.stack([np.repeat(d1[:, None], 2, axis=1), t2, d3], axis=2)
        valid = np.stack([ok, ok & (root > 0.0)], axis=1)
        return values, valid, [{"reach": "forward"}, {"reach": "backward"}]


GEOMETRIES = (CartesianPPP, CylindricalRPP, PRP)

"""SCARA arms: RRP (position) and RRPR (position and yaw).

All joint axes are vertical (alpha_i in {0, pi}), so with :math:`\\epsilon_i = \\cos\\alpha_i`
the horizontal position of the quill is a planar 2R problem and its height is linear in the
prismatic joint (Spong et al. 2020, SCARA example; Siciliano et al. 2009 sec. 2.9.2):

.. math::
    o_3^{xy} = \\text{2R}(a_1, a_2; \\theta_1, \\theta_2), \\qquad
    o_3^{z} = d_1 + \\epsilon_1 d_2 + \\epsilon_1 \\epsilon_2 d_3 .

The end rotation is a rotation about z only:
:math:`R = R_z(\\theta_1 + \\epsilon_1 \\theta_2 + \\epsilon_1\\epsilon_2 \\theta_3 +
\\epsilon_1\\epsilon_2\\epsilon_3 \\theta_4)\\, R_x(\\textstyle\\sum \\alpha_i)`, which is why a
SCARA controls the yaw and nothing else of the orientation. For RRPR the wrist point is
:math:`o_3 = p - a_4 (\\cos\\Theta, \\sin\\Theta, 0) - \\epsilon_1\\epsilon_2\\epsilon_3 d_4 \\hat z`.

Branches: ``arm: lefty`` when the elbow is counter-clockwise of the line from axis 1 to the
quill seen from above (+z_0), as a left arm would be; ``righty`` otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import deg, fmt
from .geometry import Controls, Rules
from .planar import (
    _best_yaw,
    _best_yaw_batch,
    _constant_rotation,
    _planar_rules,
    elbow_label,
    two_link,
    two_link_batch,
)
from .residual import position_residual, xyz_yaw_residual

__all__ = ["ScaraRRP", "ScaraRRPR", "GEOMETRIES"]


@dataclass(frozen=True, slots=True)
class ScaraRRPConstants:
    """Constants of the SCARA RRP arm.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = ScaraRRP.prepare(chain_from_robot(dhlab.load_robot("scara_rrp")))
    >>> isinstance(c, ScaraRRPConstants), is_frozen(c)
    (True, True)
    """

    a1: float  # link lengths of the 2R core
    a2: float
    e1: float  # cos(alpha_1) = ±1
    e12: float  # cos(alpha_1) cos(alpha_2)
    h: float  # d1 + e1 d2: the height of the quill at d3 = 0


@dataclass(frozen=True, slots=True)
class ScaraRRPRConstants:
    """Constants of the SCARA RRPR arm.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = ScaraRRPR.prepare(chain_from_robot(dhlab.load_robot("scara")))
    >>> isinstance(c, ScaraRRPRConstants), is_frozen(c)
    (True, True)
    """

    a1: float
    a2: float
    e1: float
    e12: float
    e123: float  # cos(alpha_1) cos(alpha_2) cos(alpha_3)
    h: float
    a4: float
    d4: float
    th3: float  # the constant theta of the prismatic joint 3
    C: tuple  # R_x(sum of alpha), 3 rows


ARM = {"up": "lefty", "down": "righty", "straight": "straight", "folded": "folded"}


def _recognise(chain, types):
    if chain.types != types:
        return None
    k = len(types)
    rules = _planar_rules(Rules(f"n = {k} joints of types {types}"), chain, 2)
    for i in range(2, k):
        rules.check(
            chain.PAR(i),
            f"axes {i} and {i + 1} are parallel (alpha_{i} = {deg(chain.alpha[i - 1])}): all axes vertical",
            f"axes {i} and {i + 1} are not parallel (alpha_{i} = {deg(chain.alpha[i - 1])}, need 0° or 180°)",
        )
    rules.check(
        chain.zero_length(chain.a[2]),
        "a_3 = 0: the prismatic quill moves along axis 3 without a horizontal offset",
        f"a_3 = {fmt(chain.a[2])} m: dhlab's SCARA form needs a_3 = 0",
    )
    return rules


def _heights(chain):
    e = [math.cos(v) for v in chain.alpha]
    return e, chain.d[0] + e[0] * chain.d[1]


class ScaraRRP:
    """scara-RRP: two vertical revolute axes and a vertical prismatic quill; controls position.

    >>> import dhlab
    >>> arm = dhlab.load_robot("scara_rrp")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, 0.1]), limits=False))
    ('scara-RRP', <Controls.POSITION: 'position'>, 2)
    """

    NAME = "scara-RRP"
    CONTROLS = Controls.POSITION
    COUNT = 2
    TYPES = ("RRP",)
    residual = staticmethod(position_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara_rrp")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = ScaraRRP.recognise(chain)
        >>> ok, len(rules)
        (True, 6)
        """
        rules = _recognise(chain, "RRP")
        return rules.result() if rules else (False, [])

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara_rrp")
        >>> chain = chain_from_robot(arm)
        >>> ScaraRRP.prepare(chain)
        ScaraRRPConstants(a1=0.325, a2=0.275, e1=1.0, e12=-1.0, h=0.387)
        """
        e, h = _heights(chain)
        return ScaraRRPConstants(chain.a[0], chain.a[1], e[0], e[0] * e[1], h)

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara_rrp")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4, 0.1]
        >>> T = arm.fk(q)
        >>> cands, reason = ScaraRRP.solve(ScaraRRP.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, 3], T[:3, 3], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        a1, a2, e1, e12, h = consts.a1, consts.a2, consts.e1, consts.e12, consts.h
        sols, reason = two_link(a1, a2, e1, T[0, 3], T[1, 3])
        d3 = e12 * (T[2, 3] - h)
        return [([t1, t2, d3], {"arm": ARM[e]}, s) for t1, t2, e, s in sols], reason

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara_rrp")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4, 0.1]), arm.fk([-0.5, 1.0, 0.05])])
        >>> values, valid, branches = ScaraRRP.solve_batch(ScaraRRP.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 3), [2, 2])
        >>> all(np.allclose(arm.fk(v)[:3, 3], T[0][:3, 3], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        a1, a2, e1, e12, h = consts.a1, consts.a2, consts.e1, consts.e12, consts.h
        t1, t2, ok = two_link_batch(a1, a2, e1, T[:, 0, 3], T[:, 1, 3])
        d3 = np.repeat((e12 * (T[:, 2, 3] - h))[:, None], 2, axis=1)
        values = np.stack([t1, t2, d3], axis=2)
        labels = [{"arm": ARM[elbow_label(a1, a2, s)]} for s in (1.0, -1.0)]
        return values, ok, labels


class ScaraRRPR:
    """scara-RRPR: RRP plus a roll joint about the vertical; controls position and yaw.

    >>> import dhlab
    >>> arm = dhlab.load_robot("scara")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, 0.1, 0.5]), limits=False))
    ('scara-RRPR', <Controls.XYZ_YAW: 'xyz-yaw'>, 2)
    """

    NAME = "scara-RRPR"
    CONTROLS = Controls.XYZ_YAW
    COUNT = 2
    TYPES = ("RRPR",)
    residual = staticmethod(xyz_yaw_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = ScaraRRPR.recognise(chain)
        >>> ok, len(rules)
        (True, 8)
        """
        rules = _recognise(chain, "RRPR")
        if not rules:
            return False, []
        rules.note("target: x, y, z and the yaw about z_0; a tilted tool axis is out of reach (4 DOF)")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara")
        >>> chain = chain_from_robot(arm)
        >>> c = ScaraRRPR.prepare(chain)
        >>> c.a1, c.a2, c.e1, c.e12, c.e123, c.h, c.a4, c.d4
        (0.325, 0.275, 1.0, -1.0, -1.0, 0.387, 0.0, 0.0)
        """
        e, h = _heights(chain)
        return ScaraRRPRConstants(
            chain.a[0],
            chain.a[1],
            e[0],
            e[0] * e[1],
            e[0] * e[1] * e[2],
            h,
            chain.a[3],
            chain.d[3],
            chain.theta[2],
            _constant_rotation(chain.alpha),
        )

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4, 0.1, 0.5]
        >>> T = arm.fk(q)
        >>> cands, reason = ScaraRRPR.solve(ScaraRRPR.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        c = consts
        a1, a2, e1, e12, e123, h, a4, d4, th3, C = c.a1, c.a2, c.e1, c.e12, c.e123, c.h, c.a4, c.d4, c.th3, c.C
        yaw = _best_yaw(T[:3, :3].tolist(), C)
        x = T[0, 3] - a4 * math.cos(yaw)
        y = T[1, 3] - a4 * math.sin(yaw)
        z = T[2, 3] - e123 * d4
        sols, reason = two_link(a1, a2, e1, x, y)
        d3 = e12 * (z - h)
        out = [([t1, t2, d3, e123 * (yaw - t1 - e1 * t2 - e12 * th3)], {"arm": ARM[e]}, s) for t1, t2, e, s in sols]
        return out, reason

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("scara")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4, 0.1, 0.5]), arm.fk([-0.5, 1.0, 0.05, -1.0])])
        >>> values, valid, branches = ScaraRRPR.solve_batch(ScaraRRPR.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 4), [2, 2])
        >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        c = consts
        a1, a2, e1, e12, e123, h, a4, d4, th3, C = c.a1, c.a2, c.e1, c.e12, c.e123, c.h, c.a4, c.d4, c.th3, c.C
        yaw = _best_yaw_batch(T[:, :3, :3], np.array(C))
        x = T[:, 0, 3] - a4 * np.cos(yaw)
        y = T[:, 1, 3] - a4 * np.sin(yaw)
        t1, t2, ok = two_link_batch(a1, a2, e1, x, y)
        d3 = np.repeat((e12 * (T[:, 2, 3] - e123 * d4 - h))[:, None], 2, axis=1)
        t4 = e123 * (yaw[:, None] - t1 - e1 * t2 - e12 * th3)
        values = np.stack([t1, t2, d3, t4], axis=2)
        labels = [{"arm": ARM[elbow_label(a1, a2, s)]} for s in (1.0, -1.0)]
        return values, ok, labels


GEOMETRIES = (ScaraRRP, ScaraRRPR)

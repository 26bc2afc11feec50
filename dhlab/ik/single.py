"""One joint: R (an angle about z_0) and P (an extension along z_0).

For :math:`A_1 = R_z(\\theta) T_z(d) T_x(a) R_x(\\alpha)` the x axis of frame 1 is
:math:`(\\cos\\theta, \\sin\\theta, 0)` and its origin :math:`(a\\cos\\theta, a\\sin\\theta, d)`.

* R: with a link length :math:`a \\ne 0`, :math:`\\theta = \\operatorname{atan2}(y, x)` from the
  target position; with a = 0 the origin does not move and theta is read from the target's
  rotation about z (the best-fitting :math:`R_z(\\theta) R_x(\\alpha)`).
* P: :math:`d = z`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import fmt
from .geometry import Controls
from .planar import _best_yaw, _best_yaw_batch, _constant_rotation
from .residual import angle_residual, distance_residual

__all__ = ["Revolute", "Prismatic", "RevoluteConstants", "PrismaticConstants", "GEOMETRIES"]


@dataclass(frozen=True, slots=True)
class RevoluteConstants:
    """Constants of the single R joint.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = Revolute.prepare(chain_from_robot(dhlab.Robot.from_dh([0.5], [0], [0.2], [0])))
    >>> isinstance(c, RevoluteConstants), is_frozen(c)
    (True, True)
    """

    use_position: bool  # a_1 != 0: theta1 from the azimuth of the target position
    sign: float  # sign of a_1
    C: tuple  # R_x(alpha_1) (3 rows), for theta1 from the rotation when a_1 = 0


@dataclass(frozen=True, slots=True)
class PrismaticConstants:
    """The single P joint needs no constants.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = Prismatic.prepare(chain_from_robot(dhlab.Robot.from_dh([0.0], [0], [0], [0], types="P", limits=[[0, 1]])))
    >>> isinstance(c, PrismaticConstants), is_frozen(c)
    (True, True)
    """


class Revolute:
    """R: one revolute joint; controls the angle about z_0.

    >>> import dhlab
    >>> arm = dhlab.Robot.from_dh([0.5], [0], [0.2], [0])
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3]), limits=False))
    ('R', <Controls.ANGLE: 'angle'>, 1)
    """

    NAME = "R"
    CONTROLS = Controls.ANGLE
    COUNT = 1
    TYPES = ("R",)
    residual = staticmethod(angle_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.5], [0], [0.2], [0])
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = Revolute.recognise(chain)
        >>> ok, len(rules)
        (True, 2)
        """
        if chain.types != "R":
            return False, []
        how = (
            f"a_1 = {fmt(chain.a[0])} m, so theta1 = atan2(y, x) of the target position"
            if not chain.zero_length(chain.a[0])
            else "a_1 = 0, so theta1 is read from the target's rotation about z_0"
        )
        return True, ["n = 1 revolute joint: one angle about z_0", how]

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.5], [0], [0.2], [0])
        >>> chain = chain_from_robot(arm)
        >>> Revolute.prepare(chain)
        RevoluteConstants(use_position=True, sign=1.0, C=((1.0, 0.0, 0.0), (0.0, 1.0, -0.0), (0.0, 0.0, 1.0)))
        """
        return RevoluteConstants(
            not chain.zero_length(chain.a[0]), math.copysign(1.0, chain.a[0]), _constant_rotation(chain.alpha)
        )

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.5], [0], [0.2], [0])
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3]
        >>> T = arm.fk(q)
        >>> cands, reason = Revolute.solve(Revolute.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
        (1, None, True)
        """
        use_position, sign, C = consts.use_position, consts.sign, consts.C
        if use_position:
            x, y = sign * T[0, 3], sign * T[1, 3]
            if x == 0.0 and y == 0.0:
                return [([0.0], {}, "the target is on axis 1: theta1 is free (0 chosen)")], None
            return [([math.atan2(y, x)], {}, None)], None
        return [([_best_yaw(T[:3, :3].tolist(), C)], {}, None)], None

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.5], [0], [0.2], [0])
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3]), arm.fk([-2.0])])
        >>> values, valid, branches = Revolute.solve_batch(Revolute.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 1, 1), [1, 1])
        >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        use_position, sign, C = consts.use_position, consts.sign, consts.C
        if use_position:
            t = np.arctan2(sign * T[:, 1, 3], sign * T[:, 0, 3])
        else:
            t = _best_yaw_batch(T[:, :3, :3], np.array(C))
        return t[:, None, None], np.ones((len(T), 1), bool), [{}]


class Prismatic:
    """P: one prismatic joint; controls the extension along z_0.

    >>> import dhlab
    >>> arm = dhlab.Robot.from_dh([0.0], [0], [0], [0], types="P", limits=[[0, 1]])
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3]), limits=False))
    ('P', <Controls.DISTANCE: 'distance'>, 1)
    """

    NAME = "P"
    CONTROLS = Controls.DISTANCE
    COUNT = 1
    TYPES = ("P",)
    residual = staticmethod(distance_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.0], [0], [0], [0], types="P", limits=[[0, 1]])
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = Prismatic.recognise(chain)
        >>> ok, len(rules)
        (True, 1)
        """
        if chain.types != "P":
            return False, []
        return True, ["n = 1 prismatic joint: one extension d1 along z_0, d1 = z of the target"]

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.0], [0], [0], [0], types="P", limits=[[0, 1]])
        >>> chain = chain_from_robot(arm)
        >>> Prismatic.prepare(chain)
        PrismaticConstants()
        """
        return PrismaticConstants()

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.0], [0], [0], [0], types="P", limits=[[0, 1]])
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3]
        >>> T = arm.fk(q)
        >>> cands, reason = Prismatic.solve(Prismatic.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
        (1, None, True)
        """
        return [([float(T[2, 3])], {}, None)], None

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.Robot.from_dh([0.0], [0], [0], [0], types="P", limits=[[0, 1]])
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3]), arm.fk([0.8])])
        >>> values, valid, branches = Prismatic.solve_batch(Prismatic.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 1, 1), [1, 1])
        >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        return T[:, 2, 3][:, None, None].copy(), np.ones((len(T), 1), bool), [{}]


GEOMETRIES = (Revolute, Prismatic)

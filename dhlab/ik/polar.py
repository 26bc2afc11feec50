"""The RP polar arm: a revolute joint and a slide perpendicular to it; it reaches points of a plane.

Class ``polar-RP``: joint 1 revolute, joint 2 prismatic along an axis perpendicular to axis 1
(ORTHO(1)); any a1, d1, a2 and constant theta2. With :math:`\\sigma = \\sin\\alpha_1 = \\pm 1` the
end point is

.. math::
    p = R_z(\\theta_1) \\begin{bmatrix} A \\\\ -\\sigma d_2 \\\\ h \\end{bmatrix}, \\qquad
    A = a_1 + a_2 \\cos\\theta_2, \\quad h = d_1 + \\sigma a_2 \\sin\\theta_2,

so it moves in the plane :math:`z = h` normal to axis 1, in polar coordinates about it
(the spherical geometry of Siciliano et al. 2009 sec. 1.2.1 without its shoulder pitch; the
inverse kinematics as for the spherical arm, sec. 2.12.3). It controls x and y:

.. math::
    d_2 = \\pm\\sqrt{x^2 + y^2 - A^2}, \\qquad
    \\theta_1 = \\operatorname{atan2}(y, x) - \\operatorname{atan2}(-\\sigma d_2, A)

(the step of :func:`dhlab.ik.elbow.shoulder_distance`). Branches: ``reach: forward`` for
:math:`d_2 \\ge 0`, ``backward`` for the negative root (usually dropped by the slide's limits).
Singular: :math:`d_2 = 0` (the two roots coincide, one solution flagged); with A = 0 that is the
point on axis 1, where theta1 is free (0 chosen).

>>> from dhlab import load_robot
>>> arm = load_robot("polar_rp")
>>> arm.geometry.name, len(arm.ik(arm.fk([0.5, 0.3])))
('polar-RP', 1)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import deg, fmt
from .elbow import shoulder_distance, shoulder_distance_batch
from .geometry import Controls, Rules
from .residual import xy_residual

__all__ = ["PolarRP", "PolarConstants", "GEOMETRIES"]

NEAR = 1e-7  # relative size below which the two roots are taken as coinciding (flagged)


@dataclass(frozen=True, slots=True)
class PolarConstants:
    """The constants :meth:`PolarRP.prepare` computes once per robot (a frozen dataclass).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = PolarRP.prepare(chain_from_robot(dhlab.load_robot("polar_rp")))
    >>> isinstance(c, PolarConstants), is_frozen(c)
    (True, True)
    """

    sigma: float  # sin(alpha_1) = ±1
    A: float  # a1 + a2 cos(theta2): the end point's distance from axis 1 along x1
    tol: float  # length tolerance (m)


class PolarRP:
    """polar-RP: a turn and a radial slide; controls x, y in the plane normal to axis 1.

    >>> import dhlab
    >>> arm = dhlab.load_robot("polar_rp")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4]), limits=False))
    ('polar-RP', <Controls.XY: 'xy'>, 2)
    """

    NAME = "polar-RP"
    CONTROLS = Controls.XY
    COUNT = 2
    TYPES = ("RP",)
    residual = staticmethod(xy_residual)

    @staticmethod
    def recognise(chain):
        """Rules: RP, ORTHO(1).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("polar_rp")
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = PolarRP.recognise(chain)
        >>> ok, len(rules)
        (True, 3)
        """
        rules = Rules("n = 2 joints RP: a turn and a slide")
        rules.check(
            chain.ORTHO(1),
            f"the slide axis 2 is perpendicular to axis 1 (alpha_1 = {deg(chain.alpha[0])}): it moves radially",
            f"axes 1 and 2 are not perpendicular (alpha_1 = {deg(chain.alpha[0])}, need ±90° for a polar arm)",
        )
        rules.note("target: x, y of the end point in the plane normal to axis 1 (its height is fixed)")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("polar_rp")
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> PolarRP.prepare(chain)
        PolarConstants(sigma=-1.0, A=0.0, tol=1e-11)
        """
        A = chain.a[0] + chain.a[1] * math.cos(chain.theta[1])
        return PolarConstants(1.0 if math.sin(chain.alpha[0]) > 0 else -1.0, A, 10.0 * chain.tol_length)

    @staticmethod
    def solve(c, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("polar_rp")
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4]
        >>> T = arm.fk(q)
        >>> cands, reason = PolarRP.solve(PolarRP.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(fk(values)[:2, 3], T[:2, 3], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        x, y = float(T[0, 3]), float(T[1, 3])
        m, short, kind = shoulder_distance(x, y, c.A, c.tol, NEAR)
        if m is None:
            return [], (
                f"out of reach: the point is {fmt(short, 'm')} too close to axis 1 (the arm's offset "
                f"A = a1 + a2 cos(theta2) = {fmt(c.A, 'm')} keeps it at least |A| from the axis)"
            )
        if kind == "on axis":
            return [([0.0, 0.0], {"reach": "forward"}, "the point is on axis 1: theta1 is free (0 chosen)")], None
        phi = math.atan2(y, x)
        if kind == "coincide":
            text = "the slide is at d2 = 0: forward and backward coincide"
            return [([phi - math.atan2(0.0, c.A), 0.0], {"reach": "forward"}, text)], None
        return [
            ([phi - math.atan2(-c.sigma * d2, c.A), d2], {"reach": label}, None)
            for d2, label in ((m, "forward"), (-m, "backward"))
        ], None

    @staticmethod
    def solve_batch(c, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("polar_rp")
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4]), arm.fk([-1.0, 0.6])])
        >>> values, valid, branches = PolarRP.solve_batch(PolarRP.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 2), [2, 2])
        >>> all(np.allclose(fk(v)[:2, 3], T[0][:2, 3], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        T = np.asarray(T, dtype=float)
        x, y = T[:, 0, 3], T[:, 1, 3]
        m, reach, one = shoulder_distance_batch(x, y, c.A, c.tol, NEAR)
        phi = np.arctan2(y, x)
        values = np.empty((len(T), 2, 2))
        for k, d2 in enumerate((m, -m)):
            values[:, k, 0] = phi - np.arctan2(-c.sigma * d2, c.A)
            values[:, k, 1] = d2
        valid = np.stack([reach, reach & ~one], axis=1)
        values[~valid] = np.nan
        return values, valid, [{"reach": "forward"}, {"reach": "backward"}]


GEOMETRIES = (PolarRP,)

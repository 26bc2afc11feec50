"""The RR pan-tilt head: a pan about z_0 and a tilt about a perpendicular axis; it points x_2.

Class ``pan-tilt-RR``: two revolute joints with perpendicular axes (ORTHO(1)); offsets a1, d1,
d2, a2 and the twist alpha_2 may be anything. The head points the x axis of frame 2 (the common
normal leaving the tilt axis: a camera's line of sight when it is mounted along a_2), and a
pointing direction is all two joints control (the first two joints of the
spherical wrist, Siciliano et al. 2009 sec. 2.9.5). With
:math:`\\sigma = \\sin\\alpha_1 = \\pm 1`,

.. math::
    x_2 = R_z(\\theta_1) R_x(\\alpha_1) (\\cos\\theta_2, \\sin\\theta_2, 0)^T
        = (\\cos\\theta_2 \\cos\\theta_1,\\; \\cos\\theta_2 \\sin\\theta_1,\\; \\sigma \\sin\\theta_2)^T,

so for a target direction w (the target's x axis):

.. math::
    \\theta_1 = \\operatorname{atan2}(w_y, w_x), \\quad
    \\theta_2 = \\operatorname{atan2}(\\sigma w_z, \\sqrt{w_x^2 + w_y^2}) \\qquad (\\texttt{front}),

and :math:`(\\theta_1 + \\pi, \\operatorname{atan2}(\\sigma w_z, -\\sqrt{w_x^2 + w_y^2}))`
(``back``: panned half a turn and tilted over the top). The position and the roll about w are
ignored. Singular: w along the pan axis (:math:`w_x = w_y = 0`): the pan is free (0 chosen), one
solution, flagged.

>>> from dhlab import load_robot
>>> head = load_robot("pan_tilt_rr")
>>> head.geometry.name, [s.branch["head"] for s in head.ik(head.fk([0.5, 0.3]), limits=False)]
('pan-tilt-RR', ['front', 'back'])
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import deg
from .geometry import Controls, Rules
from .residual import pointing_residual

__all__ = ["PanTiltRR", "PanTiltConstants", "GEOMETRIES"]

ON_AXIS = 1e-10  # |(w_x, w_y)| below this: the direction is along the pan axis


@dataclass(frozen=True, slots=True)
class PanTiltConstants:
    """The constants :meth:`PanTiltRR.prepare` computes once per robot (a frozen dataclass).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = PanTiltRR.prepare(chain_from_robot(dhlab.load_robot("pan_tilt_rr")))
    >>> isinstance(c, PanTiltConstants), is_frozen(c)
    (True, True)
    """

    sigma: float  # sin(alpha_1) = ±1


class PanTiltRR:
    """pan-tilt-RR: pan and tilt about perpendicular axes; controls the direction of x_2.

    >>> import dhlab
    >>> arm = dhlab.load_robot("pan_tilt_rr")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4]), limits=False))
    ('pan-tilt-RR', <Controls.POINTING: 'pointing'>, 2)
    """

    NAME = "pan-tilt-RR"
    CONTROLS = Controls.POINTING
    COUNT = 2
    TYPES = ("RR",)
    residual = staticmethod(pointing_residual)

    @staticmethod
    def recognise(chain):
        """Rules: RR, ORTHO(1).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("pan_tilt_rr")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = PanTiltRR.recognise(chain)
        >>> ok, len(rules)
        (True, 3)
        """
        rules = Rules("n = 2 revolute joints")
        rules.check(
            chain.ORTHO(1),
            f"the tilt axis 2 is perpendicular to the pan axis 1 (alpha_1 = {deg(chain.alpha[0])})",
            f"axes 1 and 2 are not perpendicular (alpha_1 = {deg(chain.alpha[0])}, need ±90° for a pan-tilt head)",
        )
        rules.note("target: the direction of x_2 (the line of sight); the position and the roll are ignored")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("pan_tilt_rr")
        >>> chain = chain_from_robot(arm)
        >>> PanTiltRR.prepare(chain)
        PanTiltConstants(sigma=1.0)
        """
        return PanTiltConstants(1.0 if math.sin(chain.alpha[0]) > 0 else -1.0)

    @staticmethod
    def solve(c, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("pan_tilt_rr")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4]
        >>> T = arm.fk(q)
        >>> cands, reason = PanTiltRR.solve(PanTiltRR.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, 0], T[:3, 0], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        wx, wy, wz = float(T[0, 0]), float(T[1, 0]), float(T[2, 0])
        rho = math.hypot(wx, wy)
        up = c.sigma * wz
        if rho < ON_AXIS:
            where = "up" if wz > 0 else "down"
            text = f"the line of sight points along the pan axis ({where}): theta1 is free (0 chosen)"
            return [([0.0, math.atan2(up, rho)], {"head": "front"}, text)], None
        pan = math.atan2(wy, wx)
        return [
            ([pan, math.atan2(up, rho)], {"head": "front"}, None),
            ([pan + math.pi, math.atan2(up, -rho)], {"head": "back"}, None),
        ], None

    @staticmethod
    def solve_batch(c, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("pan_tilt_rr")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4]), arm.fk([-1.0, 0.7])])
        >>> values, valid, branches = PanTiltRR.solve_batch(PanTiltRR.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 2), [2, 2])
        >>> all(np.allclose(arm.fk(v)[:3, 0], T[0][:3, 0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        T = np.asarray(T, dtype=float)
        wx, wy, wz = T[:, 0, 0], T[:, 1, 0], T[:, 2, 0]
        rho = np.hypot(wx, wy)
        up = c.sigma * wz
        pan = np.arctan2(wy, wx)
        values = np.empty((len(T), 2, 2))
        values[:, 0, 0], values[:, 0, 1] = pan, np.arctan2(up, rho)
        values[:, 1, 0], values[:, 1, 1] = pan + math.pi, np.arctan2(up, -rho)
        valid = np.ones((len(T), 2), dtype=bool)
        valid[rho < ON_AXIS, 1] = False  # on the pan axis: the scalar solver flags it
        values[~valid] = np.nan
        return values, valid, [{"head": "front"}, {"head": "back"}]


GEOMETRIES = (PanTiltRR,)

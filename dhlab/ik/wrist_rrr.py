"""The RRR spherical wrist alone: three revolute axes through one point; it controls orientation.

Class ``wrist-RRR``: axes 1, 2 and 3 meet in a point (SPH(1): a1 = a2 = 0, d2 = 0, axes 1, 2
and 2, 3 not parallel) and are mutually perpendicular (ORTHO(1), ORTHO(2)); d1, d3, a3 and the
tool twist alpha_3 may be anything. Its rotation is a ZYZ-type Euler product,

.. math::
    R = R_z(\\theta_1) R_x(\\alpha_1) R_z(\\theta_2) R_x(\\alpha_2) R_z(\\theta_3) R_x(\\alpha_3)
      = R_z(\\theta_1) R_y(s\\theta_2) R_z(e\\theta_3) R_x(\\alpha_1 + \\alpha_2 + \\alpha_3),

:math:`s = -\\sin\\alpha_1`, :math:`e = \\cos(\\alpha_1 + \\alpha_2)`, solved by the robust ZYZ form
of :func:`dhlab.ik.wrist.solve_wrist` (Siciliano et al. 2009 sec. 2.12.5 and eq. 2.19): two solutions, ``noflip`` and ``flip``. The position of the end frame
follows from its orientation and is not controlled. Singular: :math:`\\sin\\theta_2 = 0`, where
only :math:`\\theta_1 \\pm \\theta_3` is fixed (theta1 = 0 chosen, flagged).

>>> from dhlab import load_robot
>>> w = load_robot("wrist_rrr")
>>> w.geometry.name, len(w.ik(w.fk([0.3, 1.0, -0.4])))
('wrist-RRR', 2)
"""

from __future__ import annotations

import numpy as np

from .batching import split_pose
from .chain import deg, fmt
from .geometry import Controls, Rules
from .residual import orientation_residual
from .wrist import rotated_target, rotated_target_batch, solve_wrist, solve_wrist_batch, wrist_constants

__all__ = ["WristRRR", "GEOMETRIES"]


def _renumber(text):
    """The wrist solver's sentence for joints 4-6, said for joints 1-3."""
    if text is None:
        return None
    for old, new in (("theta4", "theta1"), ("theta5", "theta2"), ("theta6", "theta3")):
        text = text.replace(old, new)
    return text


class WristRRR:
    """wrist-RRR: three perpendicular revolute axes through one point; controls the orientation.

    >>> import dhlab
    >>> arm = dhlab.load_robot("wrist_rrr")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, 0.5]), limits=False))
    ('wrist-RRR', <Controls.ORIENTATION: 'orientation'>, 2)
    """

    NAME = "wrist-RRR"
    CONTROLS = Controls.ORIENTATION
    COUNT = 2
    TYPES = ("RRR",)
    residual = staticmethod(orientation_residual)

    @staticmethod
    def recognise(chain):
        """Rules: RRR, SPH(1), ORTHO(1), ORTHO(2).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("wrist_rrr")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = WristRRR.recognise(chain)
        >>> ok, len(rules)
        (True, 5)
        """
        rules = Rules("n = 3 revolute joints")
        rules.check(
            chain.SPH(1),
            "axes 1, 2 and 3 meet in one point (a_1 = a_2 = 0, d_2 = 0)",
            f"axes 1, 2, 3 do not meet in one point (a_1 = {fmt(chain.a[0], 'm')}, a_2 = {fmt(chain.a[1], 'm')}, "
            f"d_2 = {fmt(chain.d[1], 'm')}; a spherical wrist needs all three 0, and no two axes parallel)",
        )
        for i in (1, 2):
            rules.check(
                chain.ORTHO(i),
                f"axes {i} and {i + 1} are perpendicular (alpha_{i} = {deg(chain.alpha[i - 1])})",
                f"axes {i} and {i + 1} are not perpendicular (alpha_{i} = {deg(chain.alpha[i - 1])}, "
                "need ±90° for the ZYZ form)",
            )
        rules.note("target: the orientation of frame 3; its position follows and is ignored")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The :class:`dhlab.ik.wrist.WristConstants` of alpha_1, alpha_2, alpha_3.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("wrist_rrr")
        >>> chain = chain_from_robot(arm)
        >>> WristRRR.prepare(chain)
        WristConstants(s=1.0, e=1.0, cb=1.0, sb=0.0)
        """
        return wrist_constants(*chain.alpha)

    @staticmethod
    def solve(c, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("wrist_rrr")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4, 0.5]
        >>> T = arm.fk(q)
        >>> cands, reason = WristRRR.solve(WristRRR.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, :3], T[:3, :3], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        R = [float(v) for v in np.asarray(T)[:3, :3].ravel()]
        sols = solve_wrist(rotated_target(R, c.cb, c.sb), c.s, c.e)
        return [([t1, t2, t3], {"wrist": label}, _renumber(sing)) for t1, t2, t3, label, sing in sols], None

    @staticmethod
    def solve_batch(c, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("wrist_rrr")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4, 0.5]), arm.fk([-1.0, 0.7, 2.0])])
        >>> values, valid, branches = WristRRR.solve_batch(WristRRR.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 3), [2, 2])
        >>> all(np.allclose(arm.fk(v)[:3, :3], T[0][:3, :3], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        R, _ = split_pose(T)
        m = rotated_target_batch(R, c.cb, c.sb)
        N = R.shape[2]
        out = np.empty((2, 3, N))
        singular = solve_wrist_batch(m, c.s, c.e, out[0], out[1])
        valid = np.ones((2, N), dtype=bool)
        valid[1, singular] = False
        values = out.transpose(2, 0, 1).copy()
        values[~valid.T] = np.nan
        first, second = ("noflip", "flip") if c.s > 0 else ("flip", "noflip")
        return values, valid.T.copy(), [{"wrist": first}, {"wrist": second}]


GEOMETRIES = (WristRRR,)

"""The 5R arm: a base yaw, three parallel pitch axes and a wrist roll (KUKA youBot, WidowX-250).

Class ``pitch-arm-5R``: the 4R pitch arm of :mod:`dhlab.ik.pitch_4r` (ORTHO(1), PAR(2), PAR(3),
a2, a3 != 0, lateral offset D = 0) followed by a roll axis 5 perpendicular to the pitch axes
(ORTHO(4)), so it lies in the arm plane; the end point sits on the roll axis (a5 = 0) at d5, and
the end frame's z axis is the roll axis (alpha_5 = 0° or 180°; a tool twist belongs in the
robot's tool). It controls the 5-D part of a pose: the position, the pitch of the roll axis in
the arm plane and the roll about it. The yaw of the roll axis out of the arm plane is what
five joints cannot reach.

With the notation of :mod:`dhlab.ik.pitch_4r` (:math:`\\sigma = \\sin\\alpha_1`, the planar
angle :math:`\\varphi = \\theta_2 + \\epsilon_2\\theta_3 + \\epsilon_2\\epsilon_3\\theta_4`,
:math:`s_4 = \\sin(\\alpha_2 + \\alpha_3 + \\alpha_4) = \\pm 1`) the rotation is

.. math::
    R = R_z(\\theta_1) R_x(\\alpha_1) R_z(\\varphi) R_x(\\alpha_2 + \\alpha_3 + \\alpha_4)
        R_z(\\theta_5) R_x(\\alpha_5),

so the roll axis :math:`z_4` lies in the arm plane at the angle :math:`\\psi = \\varphi - s_4
\\pi/2` (frame 1), and the end point is :math:`p = o_4 + d_5 z_4` (the decoupling at
the wrist, Siciliano et al. 2009 sec. 2.12.2; the plane as in the 4R).

Solution (up to 4: front/back × elbow up/down):

1. theta1 from the end point, as the 4R (:func:`dhlab.ik.pitch_4r.yaw_candidates`);
2. :math:`\\psi` = the angle in the arm plane of the target's roll axis projected onto it, so
   :math:`\\varphi = \\psi + s_4 \\pi/2`;
3. the point :math:`o_4 = p - d_5 z_4`, the wrist point :math:`o_4 - a_4 x_4`, the planar 2R
   and theta4 as the 4R;
4. the roll: the best-fit :math:`R_z(\\theta_5)` to :math:`(R_z(\\theta_1)R_x(\\alpha_1)
   R_z(\\varphi)R_x(\\alpha_2+\\alpha_3+\\alpha_4))^T R\\, R_x(-\\alpha_5)`, exact when the target
   is reachable.

Branch labels and singular poses as the 4R (:mod:`dhlab.ik.pitch_4r`); with the end point on
axis 1 the plane comes from the roll axis, and when that is vertical too theta1 and theta5 turn
together (a free family).

>>> from dhlab import load_robot
>>> arm = load_robot("youbot_arm")
>>> arm.geometry.name
'pitch-arm-5R'
>>> sols = arm.ik(arm.fk([0.3, 0.2, 1.5, 0.5, 0.7]), limits=False)
>>> len(sols)
4
>>> len(arm.ik(arm.fk([0.3, 0.9, 0.6, 0.2, 0.7]), limits=False))  # the back branches out of reach
2
"""

from __future__ import annotations

import math

import numpy as np

from .chain import deg, fmt
from .geometry import Controls
from .pitch_4r import (
    SHOULDERS,
    pitch_constants,
    pitch_rules,
    planar_batch,
    planar_solve,
    plane_angle,
    plane_angle_batch,
    shoulders_batch,
    yaw_candidates,
)
from .residual import xyz_pitch_roll_residual

__all__ = ["PitchArm5R", "GEOMETRIES"]


def _s4(arm):
    return 1.0 if arm.s_tool > 0 else -1.0


def _roll(arm, c1, s1, phi, X, Y):
    """Step 4: theta5 of the best-fit rotation about z_4, for the target's x and y columns X, Y
    (floats: the scalar solver; arrays of shape (N,): the batch).

    With :math:`Q = R_z(\\theta_1) R_x(\\alpha_1) R_z(\\varphi) R_x(\\beta)`, :math:`\\beta =
    \\alpha_2 + \\alpha_3 + \\alpha_4` (:math:`\\cos\\beta = 0`), the columns of Q are
    :math:`q_x = R_z(\\theta_1)(\\cos\\varphi, 0, \\sigma\\sin\\varphi)`, :math:`q_y = s_4
    R_z(\\theta_1)(0, -\\sigma, 0)` and :math:`q_z = s_4 R_z(\\theta_1)(-\\sin\\varphi, 0,
    \\sigma\\cos\\varphi)`. With :math:`M = Q^T R R_x(-\\alpha_5)` and the target's x, y columns
    :math:`X, Y` (:math:`\\cos\\alpha_5 = \\epsilon_5`, so :math:`R R_x(-\\alpha_5)` has columns
    :math:`X, \\epsilon_5 Y`): :math:`\\theta_5 = \\operatorname{atan2}(M_{10} - M_{01}, M_{00} +
    M_{11})`.
    """
    sg, s4, e5 = arm.sigma, _s4(arm), arm.eps5
    cp, sp = (math.cos(phi), math.sin(phi)) if isinstance(phi, float) else (np.cos(phi), np.sin(phi))
    qx = (c1 * cp, s1 * cp, sg * sp)
    qy = (s4 * sg * s1, -s4 * sg * c1)  # (its z component is 0)
    m00 = qx[0] * X[0] + qx[1] * X[1] + qx[2] * X[2]
    m01 = e5 * (qx[0] * Y[0] + qx[1] * Y[1] + qx[2] * Y[2])
    m10 = qy[0] * X[0] + qy[1] * X[1]
    m11 = e5 * (qy[0] * Y[0] + qy[1] * Y[1])
    if isinstance(phi, float):
        return math.atan2(m10 - m01, m00 + m11)
    return np.arctan2(m10 - m01, m00 + m11)


def _solve(arm, T):
    """Candidates (theta1..theta5) for T (4, 4) in the chain frame; see the module docstring."""
    (xx, yx, zx, px), (xy, yy, zy, py), (xz, yz, zz, pz), _ = T.tolist()
    vx, vy, vz = arm.eps5 * zx, arm.eps5 * zy, arm.eps5 * zz  # the roll axis z4
    s4 = _s4(arm)
    Y = arm.sigma * (pz - arm.d1)
    out, reasons = [], []
    for (t1, m, singular), shoulder in zip(yaw_candidates(arm, px, py, vx, vy), SHOULDERS):
        c1, s1 = math.cos(t1), math.sin(t1)
        psi = plane_angle(arm, c1, s1, vx, vy, vz)
        phi = psi + s4 * 0.5 * math.pi
        X4, Y4 = m - arm.a1 - arm.d5 * math.cos(psi), Y - arm.d5 * math.sin(psi)
        wx, wy = X4 - arm.a4 * math.cos(phi), Y4 - arm.a4 * math.sin(phi)
        if singular and "free" in singular:
            singular = singular.replace(
                "theta1 is free (0 chosen)", "theta1 and theta5 turn together (theta1 = 0 chosen)"
            )
        cands, reason = planar_solve(arm, t1, phi, wx, wy, singular, shoulder)
        t5 = _roll(arm, c1, s1, phi, (xx, xy, xz), (yx, yy, yz))
        out += [(values + [t5], branch, sing) for values, branch, sing in cands]
        if reason:
            reasons.append(f"{shoulder}: {reason.replace('axis 1', 'axis 2')}")
    return out, (
        None if out else "out of reach: the wrist point on axis 4 cannot be placed (" + "; ".join(reasons) + ")"
    )


def _solve_batch_marked(arm, T):
    """Vectorised :func:`_solve` for T (N, 4, 4), with the singular poses marked
    (:func:`dhlab.ik.pitch_4r.shoulders_batch`)."""
    T = np.asarray(T, dtype=float)
    v = arm.eps5 * T[:, :3, 2]
    s4 = _s4(arm)
    X5, Y5 = T[:, :3, 0].T, T[:, :3, 1].T

    def place(t1, c1, s1, X, Y, out):
        psi = plane_angle_batch(arm, c1, s1, v[:, 0], v[:, 1], v[:, 2])
        phi = psi + s4 * 0.5 * math.pi
        ok = planar_batch(arm, t1, X - arm.d5 * np.cos(psi), Y - arm.d5 * np.sin(psi), phi, out)
        out[:, 4] = _roll(arm, c1, s1, phi, X5, Y5)
        return ok

    return shoulders_batch(arm, T, 5, place)


def _solve_batch(arm, T):
    """:func:`_solve_batch_marked` without the mask."""
    return _solve_batch_marked(arm, T)[:3]


class PitchArm5R:
    """pitch-arm-5R: the 4R pitch arm plus a wrist roll; controls the position, the pitch of the
    roll axis in the arm plane and the roll (module docstring).

    >>> import dhlab
    >>> arm = dhlab.load_robot("widowx_250")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, -0.5, 0.2, 0.6]), limits=False))
    ('pitch-arm-5R', <Controls.XYZ_PITCH_ROLL: 'xyz-pitch-roll'>, 4)
    """

    NAME = "pitch-arm-5R"
    CONTROLS = Controls.XYZ_PITCH_ROLL
    COUNT = 4
    TYPES = ("RRRRR",)
    residual = staticmethod(xyz_pitch_roll_residual)

    @staticmethod
    def recognise(chain):
        """Rules: the 4R pitch arm's, ORTHO(4), a5 = 0, alpha_5 in {0°, 180°}.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("widowx_250")
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = PitchArm5R.recognise(chain)
        >>> ok, len(rules)
        (True, 11)
        """
        rules = pitch_rules(chain, "RRRRR")
        rules.check(
            chain.ORTHO(4),
            f"the roll axis 5 is perpendicular to the pitch axes (alpha_4 = {deg(chain.alpha[3])})",
            f"axis 5 is not perpendicular to axis 4 (alpha_4 = {deg(chain.alpha[3])}, need ±90° for a roll)",
        )
        rules.check(
            chain.zero_length(chain.a[4]),
            "the end point is on the roll axis (a_5 = 0)",
            f"a_5 = {fmt(chain.a[4], 'm')}: the end point is off the roll axis; dhlab's 5R form needs a_5 = 0",
        )
        rules.check(
            chain.PAR(5),
            f"the end frame's z axis is the roll axis (alpha_5 = {deg(chain.alpha[4])})",
            f"alpha_5 = {deg(chain.alpha[4])}: the end frame's z axis is not the roll axis; put that tool "
            "twist in the robot's tool transform",
        )
        rules.note("target: the position, the pitch of the roll axis (z_5) in the arm plane and the roll about it")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("widowx_250")
        >>> fk = lambda values: arm.fk(np.subtract(values, arm.geometry.offsets))  # q = values - offsets
        >>> chain = chain_from_robot(arm)
        >>> c = PitchArm5R.prepare(chain)
        >>> c.d1, round(c.a2, 6), c.a3, c.d5, c.sigma, c.eps2, c.eps23
        (0.11065, 0.254902, 0.25, 0.158575, -1.0, 1.0, 1.0)
        """
        return pitch_constants(chain, d5=chain.d[4], eps5=1.0 if math.cos(chain.alpha[4]) > 0 else -1.0)

    solve = staticmethod(_solve)
    solve_batch = staticmethod(_solve_batch)
    solve_batch_marked = staticmethod(_solve_batch_marked)


GEOMETRIES = (PitchArm5R,)

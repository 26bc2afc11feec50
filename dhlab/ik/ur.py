"""Universal Robots family (UR3 ... UR30): three parallel axes, no spherical wrist; up to 8 solutions.

Geometry (Hawkins 2013, "Analytic inverse kinematics for the Universal Robots UR-5/UR-10
arms", rewritten in standard-DH frames): axes 2, 3, 4 are parallel to
:math:`z_1`, so every point of links 2-4 has the same coordinate along :math:`z_1`,
:math:`D = d_2 + \\cos\\alpha_2 d_3 + \\cos\\alpha_2 \\cos\\alpha_3 d_4`, and so does
:math:`o_5` (axis 5 is perpendicular to :math:`z_1`).

1. :math:`o_5 = p - R\\,[a_6, d_6 \\sin\\alpha_6, d_6 \\cos\\alpha_6]^T`; with
   :math:`(o_{5x}, o_{5y}) = R_z(\\theta_1)(m, -\\sigma_1 D)`, :math:`\\sigma_1 = \\sin\\alpha_1`:
   :math:`m = \\pm\\sqrt{o_{5x}^2 + o_{5y}^2 - D^2}`,
   :math:`\\theta_1 = \\operatorname{atan2}(o_{5y}, o_{5x}) - \\operatorname{atan2}(-\\sigma_1 D, m)`.
2. :math:`z_1` seen from frame 6 gives theta5 and theta6: with
   :math:`w = R_x(\\alpha_6) R^T z_1` and :math:`\\tau = \\sin(\\alpha_2+\\alpha_3+\\alpha_4)`,
   :math:`\\tau w = (c_6 s_5,\\, -s_6 s_5,\\, -\\sin\\alpha_5\\, c_5)`, so
   :math:`\\theta_5 = \\operatorname{atan2}(\\pm\\sqrt{w_1^2 + w_2^2},\\, -\\tau \\sin\\alpha_5\\, w_3)`,
   :math:`\\theta_6 = \\operatorname{atan2}(-\\tau w_2 / s_5,\\, \\tau w_1 / s_5)`.
3. Frame 4 from frames 6 and 5: :math:`z_4 = R\\,\\sin\\alpha_5 (s_6,\\, c_6 \\cos\\alpha_6,\\, -\\sin\\alpha_6 c_6)`,
   :math:`x_4 = R\\,(c_6 c_5,\\, -\\cos\\alpha_6 s_6 c_5 + \\sin\\alpha_6 \\sin\\alpha_5 s_5,\\,
   \\sin\\alpha_6 s_6 c_5 + \\cos\\alpha_6 \\sin\\alpha_5 s_5)`, :math:`o_4 = o_5 - d_5 z_4`.
4. Planar 2R in frame 1 for :math:`o_4`: theta2 and :math:`\\theta_3' = \\cos\\alpha_2\\,\\theta_3`
   (law of cosines in atan2 form), and
   :math:`\\theta_4 = \\cos\\alpha_2 \\cos\\alpha_3 (\\varphi - \\theta_2 - \\theta_3')` with
   :math:`\\varphi` the angle of :math:`x_4` in the :math:`x_1 y_1` plane.

Everything after theta6 is computed from the chosen theta5, theta6, so a poorly conditioned
theta6 near :math:`s_5 = 0` does not spoil the round trip.

Rules: n = 6, all revolute, a1 = 0, ORTHO(1), PAR(2), PAR(3), ORTHO(4), ORTHO(5),
a4 = a5 = 0, d5 != 0, a2 != 0, a3 != 0; d2, d3, d4, d6, a6, alpha6 may be anything.

Branch labels: ``shoulder`` ``"right"`` when :math:`m > 0` (:math:`o_5` on the :math:`+x_1`
side of axis 1); ``wrist`` ``"noflip"`` when sin theta5 > 0; ``elbow`` ``"up"`` when the
elbow (axis 3) is above the line from axis 2 to axis 4 in the arm plane (:math:`x_1, z_0`),
seen with :math:`o_5` in front (:math:`-\\mathrm{sign}(m)\\,\\sigma_1 a_2 a_3 \\sin\\theta_3' > 0`).

Singular: :math:`|\\sin\\theta_5| < 10^{-10}` (axes 2, 3, 4, 6 parallel, theta6 free): one
representative per arm branch, theta6 chosen (:func:`_singular_theta6`) to put :math:`o_4` where
links 2, 3 reach it: on the line from the shoulder through :math:`o_5` when that is inside their
annulus, else at the distance nearest its middle. The elbow straight (in the product form of
:func:`dhlab.ik.planar.annulus`) and the shoulders coinciding are collapsed only within the
rounding of the target, and flagged; within ``NEAR`` both branches are returned, flagged.

>>> from dhlab import load_robot
>>> from dhlab.ik.chain import chain_from_robot
>>> ur5 = load_robot("ur5")
>>> cands, _ = solve(prepare(chain_from_robot(ur5)), ur5.fk([1.0, -1.5, 1.5, -1.0, -1.0, 0.5]))
>>> len(cands)
8
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .batching import in_blocks, nan_where_invalid, split_pose
from .chain import deg, fmt
from .elbow import shoulder_distance, shoulder_distance_batch
from .geometry import Controls, Rules
from .planar import ROUNDING, annulus_batch, coincide, shoulder_slack_batch
from .residual import pose_residual
from .wrist import SINGULAR_SIN, WRIST_SINGULAR, tool_offset

__all__ = ["UR6R", "URConstants", "GEOMETRIES", "recognise", "prepare", "solve", "solve_rows", "solve_batch"]

SERVES_NEAR = True  # solve(consts, T, near=...) puts the free theta6 of a wrist singularity at near's
FREE_JOINT = 5  # the joint a curved family leaves free, which solve(near=...) takes from near
FREE_FLAG = "theta6 is free"  # the words of the singular flag that mark that family

NEAR = 1e-6  # |sin theta3'| (or m / |D|) below this: the two elbows (shoulders) are close, flagged


def recognise(chain):
    """UR family? a1 = 0, ORTHO(1), PAR3(2), ORTHO(4), ORTHO(5), a4 = a5 = 0, d5 != 0.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("ur5")
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 11)
    """
    if chain.n != 6 or chain.types != "RRRRRR":
        return False, [f"needs 6 revolute joints (RRRRRR), got {chain.n} joints {chain.types}"]
    rules = Rules()
    rule = rules.check
    a, al, d = chain.a, chain.alpha, chain.d
    rule(
        chain.ORTHO(1),
        f"axes 1 and 2 are perpendicular (alpha_1 = {deg(al[0])})",
        f"axes 1 and 2 are not perpendicular (alpha_1 = {deg(al[0])}, need ±90°)",
    )
    rule(
        chain.zero_length(a[0]),
        "axes 1 and 2 intersect (a_1 = 0 m)",
        f"axes 1 and 2 do not intersect (a_1 = {fmt(a[0], 'm')}, need 0)",
    )
    for k in (2, 3):
        rule(
            chain.PAR(k),
            f"axes {k} and {k + 1} are parallel (alpha_{k} = {deg(al[k - 1])})",
            f"axes {k} and {k + 1} are not parallel (alpha_{k} = {deg(al[k - 1])}, need 0° or 180°)",
        )
        rule(
            not chain.zero_length(a[k - 1]),
            f"link {k} has length a_{k} = {fmt(a[k - 1], 'm')}",
            f"link {k} has no length (a_{k} = 0 m, need a_{k} != 0)",
        )
    for k in (4, 5):
        rule(
            chain.ORTHO(k),
            f"axes {k} and {k + 1} are perpendicular (alpha_{k} = {deg(al[k - 1])})",
            f"axes {k} and {k + 1} are not perpendicular (alpha_{k} = {deg(al[k - 1])}, need ±90°)",
        )
        rule(chain.zero_length(a[k - 1]), f"a_{k} = 0 m", f"a_{k} = {fmt(a[k - 1], 'm')}, need 0")
    rule(
        not chain.zero_length(d[4]),
        f"the wrist has an offset d_5 = {fmt(d[4], 'm')} (not spherical)",
        "d_5 = 0 m: the wrist is spherical, not a UR wrist",
    )
    return rules.result()


@dataclass(frozen=True, slots=True)
class URConstants:
    """Constants of the UR arm (:func:`prepare`); the symbols of the module docstring.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = prepare(chain_from_robot(dhlab.load_robot("ur5")))
    >>> isinstance(c, URConstants), c.links
    (True, (0.425, 0.39225))
    """

    sig1: float  # sin(alpha_1) = ±1
    e2: float  # cos(alpha_2), cos(alpha_3) = ±1
    e3: float
    D: float  # d2 + e2 d3 + e2 e3 d4: the offset of the arm plane along z_1
    tau: float  # sign of sin(alpha_2 + alpha_3 + alpha_4)
    sa5: float  # sin(alpha_5) = ±1
    ca6: float  # cos, sin of alpha_6
    sa6: float
    d1: float
    a2: float
    a3: float
    d5: float
    kup: float  # the sign that makes elbow "up"
    b: tuple  # o5 to the flange, in frame 6
    tol: float  # length tolerance (m)
    links: tuple  # (|a2|, |a3|): the planar arm's link lengths, for the singular theta6


def prepare(chain):
    """The :class:`URConstants` of a recognised chain (the symbols of the module docstring).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("ur5")
    >>> chain = chain_from_robot(arm)
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = prepare(chain)
    >>> c.a2, c.a3, c.d1, c.d5, c.b, is_frozen(c)
    (-0.425, -0.39225, 0.089159, 0.09465, (0.0, 0.0, 0.0823), True)
    """
    a, al, d = chain.a, chain.alpha, chain.d
    s1 = 1.0 if math.sin(al[0]) > 0 else -1.0
    e2 = 1.0 if math.cos(al[1]) > 0 else -1.0
    e3 = 1.0 if math.cos(al[2]) > 0 else -1.0
    D = d[1] + e2 * d[2] + e2 * e3 * d[3]
    tau = 1.0 if math.sin(al[1] + al[2] + al[3]) > 0 else -1.0
    s5 = 1.0 if math.sin(al[4]) > 0 else -1.0
    a2, a3 = a[1], a[2]
    kup = -s1 * (1.0 if a2 * a3 > 0 else -1.0)
    return URConstants(
        s1,
        e2,
        e3,
        D,
        tau,
        s5,
        math.cos(al[5]),
        math.sin(al[5]),
        d[0],
        a2,
        a3,
        d[4],
        kup,
        tool_offset(a[5], d[5], al[5]),
        1e-11 * chain.scale,
        (abs(a2), abs(a3)),
    )


def _singular_theta6(R, c1, s1, px, py, d5, links, sa5, ca6, sa6, sig1):
    """theta6 at the wrist singularity: o4 where the planar arm (links 2, 3) reaches it.

    With theta6 free, :math:`o_4 = o_5 - d_5 z_4` runs round a circle of radius |d5| about
    :math:`o_5` (frame-1 plane coordinates px, py, at distance :math:`n_5` from axis 2), at
    distances :math:`[\\,|n_5 - d_5|,\\, n_5 + d_5]` from axis 2. The planar arm reaches the
    annulus :math:`[\\,||a_2| - |a_3||,\\, |a_2| + |a_3|]` (``links`` = (|a2|, |a3|)). o4 goes on
    the line from axis 2 through :math:`o_5` at whichever of the two distances lies deeper
    inside the annulus; when neither is inside, at the distance nearest the annulus middle
    :math:`\\max(|a_2|, |a_3|)`, off the line (law of cosines in the triangle axis 2,
    :math:`o_5`, :math:`o_4`). An empty result means no member of the family is reachable.
    """
    l2, l3 = links
    outer, inner = l2 + l3, abs(l2 - l3)
    n5 = math.hypot(px, py)
    ux, uy = (px / n5, py / n5) if n5 > 0.0 else (1.0, 0.0)
    near_miss = max(abs(n5 - d5) - outer, inner - abs(n5 - d5))  # o4 = o5 - d5 u
    far_miss = max(abs(n5 + d5) - outer, inner - abs(n5 + d5))  # o4 = o5 + d5 u
    if min(near_miss, far_miss) > 0.0 and n5 > 0.0 and d5 != 0.0:
        rho = min(max(max(l2, l3), abs(n5 - abs(d5))), n5 + abs(d5))  # the middle, clamped to the circle
        # o4 = o5 - d5 w with w at angle psi from u: |o4|^2 = n5^2 + d5^2 - 2 n5 d5 cos(psi)
        c = max(-1.0, min(1.0, (n5 * n5 + d5 * d5 - rho * rho) / (2.0 * n5 * d5)))
        sn = math.sqrt(max(0.0, 1.0 - c * c))
        ux, uy = c * ux - sn * uy, sn * ux + c * uy
    elif far_miss < near_miss:
        ux, uy = -ux, -uy
    zw = (ux * c1, ux * s1, sig1 * uy)
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = R
    z0 = r11 * zw[0] + r21 * zw[1] + r31 * zw[2]
    z1 = r12 * zw[0] + r22 * zw[1] + r32 * zw[2]
    z2 = r13 * zw[0] + r23 * zw[1] + r33 * zw[2]
    return math.atan2(sa5 * z0, sa5 * (ca6 * z1 - sa6 * z2))


def _frame4(R, ox, oy, oz, c5, s5, c6, s6, d5, sa5, ca6, sa6):
    """Origin and x axis of frame 4 in frame 0, from the target rotation R (9 entries, row by row),
    the point o5 = (ox, oy, oz) and theta5, theta6: :math:`o_4 = o_5 - d_5 z_4`, with z_4 and x_4
    the columns of :math:`R (A_5 A_6)^{-1}` rotation. Pure arithmetic: floats or arrays."""
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = R
    z4a, z4b, z4c = sa5 * s6, sa5 * c6 * ca6, -sa5 * sa6 * c6
    x4a, x4b, x4c = c6 * c5, -ca6 * s6 * c5 + sa6 * sa5 * s5, sa6 * s6 * c5 + ca6 * sa5 * s5
    return (
        ox - d5 * (r11 * z4a + r12 * z4b + r13 * z4c),
        oy - d5 * (r21 * z4a + r22 * z4b + r23 * z4c),
        oz - d5 * (r31 * z4a + r32 * z4b + r33 * z4c),
        r11 * x4a + r12 * x4b + r13 * x4c,
        r21 * x4a + r22 * x4b + r23 * x4c,
        r31 * x4a + r32 * x4b + r33 * x4c,
    )


def solve(consts, T, near=None):
    """All candidates (up to 8) for the pose T (4, 4) of frame 6; see the module docstring.

    At the wrist singularity theta6 is free (a curved family: theta2..theta4 follow it);
    with ``near`` (full DH joint values) it takes near's theta6, else :func:`_singular_theta6`.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("ur5")
    >>> chain = chain_from_robot(arm)
    >>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
    (8, None, True)
    """
    return solve_rows(consts, T.tolist(), near=near)


def solve_rows(consts, rows, wrap=False, near=None):
    """:func:`solve` for T given as its 4 rows of floats (``T.tolist()``); with ``wrap=True``
    every angle comes as :math:`\\operatorname{remainder}(\\theta_i, 2\\pi)` (the fast path of
    :func:`dhlab.ik.solve`): theta1 once per shoulder, theta4 per candidate, theta6 where it
    is chosen; theta2, theta3, theta5 and the regular theta6 are atan2 values (of
    :math:`\\pm\\cos\\alpha`), inside [-pi, pi] already, where the remainder leaves them unchanged.

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("ur5")
    >>> cands, reason = solve_rows(prepare(chain_from_robot(arm)), arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]).tolist(), wrap=True)
    >>> len(cands), reason
    (8, None)
    """
    c = consts
    sig1, e2, e3, D, tau, sa5, ca6, sa6 = c.sig1, c.e2, c.e3, c.D, c.tau, c.sa5, c.ca6, c.sa6
    d1, a2, a3, d5, kup, (b1, b2, b3), tol, links = c.d1, c.a2, c.a3, c.d5, c.kup, c.b, c.tol, c.links
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), _ = rows
    R = (r11, r12, r13, r21, r22, r23, r31, r32, r33)
    ox = px - (r11 * b1 + r12 * b2 + r13 * b3)
    oy = py - (r21 * b1 + r22 * b2 + r23 * b3)
    oz = pz - (r31 * b1 + r32 * b2 + r33 * b3)
    m, short, kind = shoulder_distance(ox, oy, D, tol, NEAR)
    if m is None:
        return [], (
            f"out of reach: the wrist point o5 is {fmt(short, 'm')} too close to axis 1 "
            f"(the offset D = d2 + d3 + d4 = {fmt(D, 'm')} keeps it at least |D| from the axis)"
        )
    sh_note = _SHOULDER_NOTES[kind]
    phi = math.atan2(oy, ox)
    P = 2.0 * a2 * a3
    absP = abs(P)
    sumsq = a2 * a2 + a3 * a3
    outer, inner = abs(a2) + abs(a3), abs(abs(a2) - abs(a3))
    sh_slack = ROUNDING * (m + 2.0 * D * D / m) if m > 0.0 else 0.0  # planar.shoulder_slack
    sqrt, remainder, cos, sin = math.sqrt, math.remainder, math.cos, math.sin
    # products of constants, in the order _frame4 and the elbow step evaluate them
    nsa5_sa6, nca6, sa6_sa5, ca6_sa5 = -sa5 * sa6, -ca6, sa6 * sa5, ca6 * sa5
    a23, two_a2 = (a2 - a3) * (a2 + a3), 2.0 * a2
    out = []
    miss = None
    for sh in (1.0, -1.0):
        if sh < 0.0 and m == 0.0:
            break
        mm = sh * m
        t1 = phi - math.atan2(-sig1 * D, mm)
        c1, s1 = math.cos(t1), math.sin(t1)
        q1 = remainder(t1, _TWO_PI) if wrap else t1
        shoulder = _SHOULDER_NAMES[sh < 0.0]
        v1 = sig1 * (r11 * s1 - r21 * c1)
        v2 = sig1 * (r12 * s1 - r22 * c1)
        v3 = sig1 * (r13 * s1 - r23 * c1)
        w2 = ca6 * v2 - sa6 * v3
        w3 = sa6 * v2 + ca6 * v3
        S5 = math.sqrt(v1 * v1 + w2 * w2)
        t5 = math.atan2(S5, -tau * sa5 * w3)
        c5, s5 = cos(t5), sin(t5)
        notes = [sh_note] if sh_note else []
        if sh_note and sh_note.startswith("o5 is on"):
            notes[0] += f"; theta1 = {fmt(t1)} rad chosen"
        if S5 < WRIST_SINGULAR:
            t6 = (
                _singular_theta6(R, c1, s1, mm, sig1 * (oz - d1), d5, links, sa5, ca6, sa6, sig1)
                if near is None
                else near[5]
            )
            if wrap:
                t6 = remainder(t6, _TWO_PI)
            c6, s6 = cos(t6), sin(t6)
            wrists = ((t5, t6, "noflip"),)
            notes.append(
                "wrist singular (sin theta5 = 0): axes 2, 3, 4 and 6 are parallel, theta6 is free "
                f"(theta2..theta4 follow it); theta6 = {fmt(t6)} rad chosen"
            )
        else:
            # theta6 = atan2(-tau w2, tau v1): cos, sin = (tau v1, -tau w2) / S5, and the flip's
            # theta6 (+ pi, with theta5 -> -theta5) has exactly their negatives (as in the batch)
            c6, s6 = (tau * v1) / S5, (-tau * w2) / S5
            wrists = ((t5, math.atan2(-tau * w2, tau * v1), "noflip"), (-t5, math.atan2(tau * w2, -tau * v1), "flip"))
        # frame 4 (_frame4 inline, the batch's products in its order) of the noflip wrist: o4 = o5 - u,
        # u = d5 z4, and x4; the flip's z4 and x4 (c6, s6, s5 negated) are exactly their negatives
        z4a, z4b, z4c = sa5 * s6, sa5 * c6 * ca6, nsa5_sa6 * c6
        x4a, x4b, x4c = c6 * c5, nca6 * s6 * c5 + sa6_sa5 * s5, sa6 * s6 * c5 + ca6_sa5 * s5
        ux = d5 * (r11 * z4a + r12 * z4b + r13 * z4c)
        uy = d5 * (r21 * z4a + r22 * z4b + r23 * z4c)
        uz = d5 * (r31 * z4a + r32 * z4b + r33 * z4c)
        x4x = r11 * x4a + r12 * x4b + r13 * x4c
        x4y = r21 * x4a + r22 * x4b + r23 * x4c
        x4z = r31 * x4a + r32 * x4b + r33 * x4c
        for t5, t6, wr in wrists:
            if wr == "noflip":
                qx, qy, qz, xx, xy, xz = ox - ux, oy - uy, oz - uz, x4x, x4y, x4z
            else:
                qx, qy, qz, xx, xy, xz = ox + ux, oy + uy, oz + uz, -x4x, -x4y, -x4z
            p1x = qx * c1 + qy * s1
            p1y = sig1 * (qz - d1)
            phi4 = math.atan2(sig1 * xz, xx * c1 + xy * s1)
            rho2 = p1x * p1x + p1y * p1y
            N = rho2 - sumsq
            # planar.annulus inline (the hot path; the batch solver's operations, so the same
            # decisions): (2 a2 a3 sin theta3')^2 in product form
            rho = sqrt(rho2)
            S2 = (outer - rho) * (outer + rho) * ((rho - inner) * (rho + inner))
            by, under = rho - outer, inner - rho
            if under > by:
                by = under
            if by > tol:
                if miss is None or by < miss[1]:
                    miss = ("beyond the outer" if rho > max(abs(a2), abs(a3)) else "inside the inner", by)
                continue
            el_note = None
            # planar.coincide, with the rounding of o4: the shoulder's, and d5 times that of
            # theta6 (~1e-16 / sin theta5)
            slack = sh_slack + (ROUNDING * abs(d5) / S5 if S5 >= WRIST_SINGULAR else 0.0)
            if by >= -(ROUNDING * (outer + rho) + slack) or S2 <= 0.0:
                S3 = 0.0
                el_note = "elbow singular: links 2 and 3 are aligned, elbow up and down coincide"
            else:
                S3 = sqrt(S2)
                if S3 <= NEAR * absP:
                    el_note = "elbow nearly singular: links 2 and 3 are close to aligned, elbow up and down are close"
            c3 = N / P
            A = (rho2 + a23) / two_a2  # a2 + a3 c3
            allnotes = notes + [el_note] if el_note else notes
            note = "; ".join(allnotes) if allnotes else None
            for el in (1.0, -1.0):
                if el < 0.0 and S3 == 0.0:
                    break
                s3 = el * sh * kup * S3 / absP
                B = a3 * s3
                t2 = math.atan2(A * p1y - B * p1x, A * p1x + B * p1y)
                t3p = math.atan2(s3, c3)
                t4 = e2 * e3 * (phi4 - t2 - t3p)
                out.append(
                    (
                        [q1, t2, e2 * t3p, remainder(t4, _TWO_PI) if wrap else t4, t5, t6],
                        _LABELS[shoulder, _ELBOW_NAMES[el < 0.0], wr],
                        note,
                    )
                )
    if not out:
        where, by = miss
        return [], f"out of reach: joint 4's axis is {fmt(by, 'm')} {where} boundary of the planar arm (links 2, 3)"
    return out, None


def branches():
    """Branch order of :func:`solve_batch`: shoulder x wrist x elbow.

    >>> len(branches()), branches()[:2]
    (8, [{'shoulder': 'right', 'elbow': 'up', 'wrist': 'noflip'}, {'shoulder': 'right', 'elbow': 'down', 'wrist': 'noflip'}])
    """
    return [
        {"shoulder": sh, "elbow": el, "wrist": wr}
        for sh in ("right", "left")
        for wr in ("noflip", "flip")
        for el in ("up", "down")
    ]


# the labels dicts of solve_rows, built once and shared by all candidates (treat them as read-only)
_LABELS = {(b["shoulder"], b["elbow"], b["wrist"]): b for b in branches()}
_SHOULDER_NAMES = ("right", "left")
_ELBOW_NAMES = ("up", "down")
_SHOULDER_NOTES = {  # solve_rows's flag for each kind of shoulder_distance
    None: None,
    "on axis": "o5 is on axis 1: theta1 is free",
    "coincide": "shoulder singular: o5 is at distance |D| from axis 1, left and right coincide",
    "close": "shoulder nearly singular: o5 is close to distance |D| from axis 1, left and right are close",
}
_TWO_PI = 2.0 * math.pi


def solve_batch(consts, T):
    """Vectorised :func:`solve` (run in blocks of 4096 poses).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("ur5")
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([-0.5, 0.4, -0.3, 1.0, -0.7, 0.2])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 8, 6), [8, 6])
    >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    return solve_batch_marked(consts, T)[:3]


def solve_batch_marked(consts, T):
    """:func:`solve_batch` and an (N,) bool mask of the poses the scalar :func:`solve` must
    decide: a wrist, elbow or shoulder singularity (or the band around it) on a branch that is
    in reach. A pose whose branches are only out of reach (an elbow beyond the annulus for one
    shoulder) is not marked, so it stays on the batch path.

    The UR5 at a regular pose and with q5 = 0 (the wrist singularity: the pose is marked):

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("ur5")
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([0.1, 0.2, 0.3, 0.4, 0.0, 0.6])])
    >>> values, valid, labels, marked = solve_batch_marked(prepare(chain_from_robot(arm)), T)
    >>> values.shape, marked.tolist()
    ((2, 8, 6), [False, True])
    """
    return in_blocks(_solve_block, consts, T)


def _solve_block(consts, T):
    """One block of :func:`solve_batch`: T (N, 4, 4) -> (values (N, 8, 6), valid (N, 8), branches)."""
    c = consts
    sig1, e2, e3, D, tau, sa5, ca6, sa6 = c.sig1, c.e2, c.e3, c.D, c.tau, c.sa5, c.ca6, c.sa6
    d1, a2, a3, d5, kup, b, tol, links = c.d1, c.a2, c.a3, c.d5, c.kup, c.b, c.tol, c.links
    T = np.asarray(T, dtype=float)
    N = T.shape[0]
    R = T[:, :3, :3]
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = split_pose(T)[0].reshape(9, -1)
    o = T[:, :3, 3] - R @ np.array(b)
    ox, oy, oz = o[:, 0], o[:, 1], o[:, 2]
    m, reach, one = shoulder_distance_batch(ox, oy, D, tol, NEAR)
    slack = shoulder_slack_batch(m, D)
    phi = np.arctan2(oy, ox)
    P = 2.0 * a2 * a3
    absP = abs(P)
    sumsq = a2 * a2 + a3 * a3
    values = np.empty((8, 6, N))  # structure-of-arrays: values[k, j] is joint j of branch k
    valid = np.empty((8, N), dtype=bool)
    marked = reach & one  # left and right shoulders coincide (or o5 on axis 1)
    k = 0
    for sh in (1.0, -1.0):
        mm = sh * m
        t1 = phi - np.arctan2(-sig1 * D, mm)
        c1, s1 = np.cos(t1), np.sin(t1)
        v1 = sig1 * (r11 * s1 - r21 * c1)
        v2 = sig1 * (r12 * s1 - r22 * c1)
        v3 = sig1 * (r13 * s1 - r23 * c1)
        w2 = ca6 * v2 - sa6 * v3
        w3 = sa6 * v2 + ca6 * v3
        S5 = np.sqrt(v1 * v1 + w2 * w2)
        t5 = np.arctan2(S5, -tau * sa5 * w3)
        c5, s5 = np.cos(t5), np.sin(t5)
        singular = S5 < SINGULAR_SIN
        with np.errstate(divide="ignore", invalid="ignore"):
            wslack = np.where(singular, 0.0, ROUNDING * abs(d5) / S5)  # as in solve (the band goes there)
            # theta6 = atan2(-tau w2, tau v1) (noflip) has cos = tau v1 / S5, sin = -tau w2 / S5
            # (S5 = sqrt(v1^2 + w2^2)); the flip's theta6 (that + pi) has exactly their negatives
            c6 = (tau * v1) / S5
            s6 = (-tau * w2) / S5
        ok_sh = reach if sh > 0 else reach & ~one
        t6s = None
        if singular.any():  # the rare singular poses: same scalar choice of theta6
            t6s = np.zeros(N)
            for i in np.flatnonzero(singular):
                Ri = (r11[i], r12[i], r13[i], r21[i], r22[i], r23[i], r31[i], r32[i], r33[i])
                t6s[i] = _singular_theta6(Ri, c1[i], s1[i], mm[i], sig1 * (oz[i] - d1), d5, links, sa5, ca6, sa6, sig1)
            c6[singular], s6[singular] = np.cos(t6s[singular]), np.sin(t6s[singular])
        # frame 4 (_frame4): z4 and x4 are linear in (c6, s6) at fixed c5 and s5 sign pairs, so the
        # flip's (c6, s6, s5 negated, c5 the same) are the exact negatives of the noflip's
        qx0, qy0, qz0, xx0, xy0, xz0 = _frame4(
            (r11, r12, r13, r21, r22, r23, r31, r32, r33), 0.0, 0.0, 0.0, c5, s5, c6, s6, d5, sa5, ca6, sa6
        )
        for wr in (1.0, -1.0):
            t5w = wr * t5
            t6 = np.arctan2(-wr * tau * w2, wr * tau * v1)
            if t6s is not None and wr > 0:
                t6 = np.where(singular, t6s, t6)
            ok_w = ok_sh if wr > 0 else ok_sh & ~singular
            if wr > 0:
                marked |= ok_sh & singular
                qx, qy, qz, xx, xy, xz = ox + qx0, oy + qy0, oz + qz0, xx0, xy0, xz0
            else:
                qx, qy, qz, xx, xy, xz = ox - qx0, oy - qy0, oz - qz0, -xx0, -xy0, -xz0
            p1x = qx * c1 + qy * s1
            p1y = sig1 * (qz - d1)
            phi4 = np.arctan2(sig1 * xz, xx * c1 + xy * s1)
            rho2 = p1x * p1x + p1y * p1y
            Nn = rho2 - sumsq
            S2, by = annulus_batch(rho2, abs(a2), abs(a3))  # the arithmetic of solve
            ok = ok_w & (by <= tol)
            merged = coincide(by, np.sqrt(rho2), abs(a2), abs(a3), slack + wslack) | (S2 <= 0.0)
            S3 = np.sqrt(np.maximum(S2, 0.0))
            el_one = merged | (S3 <= NEAR * absP)  # one elbow or flagged: the scalar solver decides
            marked |= ok & el_one
            S3 = np.where(merged, 0.0, S3)
            c3 = Nn / P
            for el in (1.0, -1.0):
                s3 = (el * sh * kup / absP) * S3
                A, B = (rho2 + (a2 - a3) * (a2 + a3)) / (2.0 * a2), a3 * s3  # A = a2 + a3 c3
                t2 = np.arctan2(A * p1y - B * p1x, A * p1x + B * p1y)
                t3p = np.arctan2(s3, c3)
                values[k, 0], values[k, 1], values[k, 4], values[k, 5] = t1, t2, t5w, t6
                np.multiply(t3p, e2, out=values[k, 2])
                values[k, 3] = e2 * e3 * (phi4 - t2 - t3p)
                valid[k] = ok if el > 0 else ok & ~el_one
                k += 1
    nan_where_invalid(values, valid)
    return values.transpose(2, 0, 1), valid.T, branches(), marked


class UR6R:
    """ur-6R: three parallel axes (2, 3, 4) and a non-spherical wrist (UR3 ... UR30); controls the pose.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("ur5")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), limits=False))
    ('ur-6R', <Controls.POSE: 'pose'>, 8)
    """

    NAME = "ur-6R"
    CONTROLS = Controls.POSE  # position and orientation
    COUNT = 8
    TYPES = ("RRRRRR",)
    SERVES_NEAR = SERVES_NEAR
    FREE_JOINT = FREE_JOINT
    FREE_FLAG = FREE_FLAG
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_rows = staticmethod(solve_rows)
    solve_batch = staticmethod(solve_batch)
    solve_batch_marked = staticmethod(solve_batch_marked)
    residual = staticmethod(pose_residual)


GEOMETRIES = (UR6R,)

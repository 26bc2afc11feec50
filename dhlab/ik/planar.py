"""Planar arms: 2R by the law of cosines, 3R with orientation by the wrist point.

Planar 2R (Spong et al. 2nd ed. 2020 sec. 5.3, inverse position by the geometric approach;
Siciliano et al. 2009 sec. 2.12.1). The
origin of frame 2 is, with :math:`\\epsilon = \\cos\\alpha_1 = \\pm 1`,

.. math::
    p = R_z(\\theta_1) \\begin{bmatrix} a_1 + a_2 c_2 \\\\ \\epsilon a_2 s_2 \\\\
        d_1 + \\epsilon d_2 \\end{bmatrix}

so with :math:`\\sigma = \\epsilon s_2` (the elbow angle seen from +z_0) the law of cosines
gives

.. math::
    c_2 = \\frac{x^2 + y^2 - a_1^2 - a_2^2}{2 a_1 a_2}, \\qquad \\sigma = \\pm\\sqrt{1 - c_2^2},
    \\qquad \\theta_1 = \\operatorname{atan2}(y, x) - \\operatorname{atan2}(a_2 \\sigma, a_1 + a_2 c_2).

Branches: ``elbow: up`` when the elbow lies counter-clockwise of the line from the shoulder
to the wrist point, seen from +z_0 (above it for a target ahead of the arm), ``down``
otherwise. :math:`|c_2| = 1` is the stretched/folded boundary: one solution, flagged singular,
where the point lies on it within the rounding of the target (:func:`coincide`); closer than
``NEAR`` in :math:`|\\sin\\theta_2|` both solutions are returned, flagged. The elbow comes from
the product form :func:`annulus`, so the folded equal-link arm (end point next to axis 1) is
exact too.

Planar 3R with orientation :math:`\\varphi` (Siciliano sec. 2.12.1): the wrist point is
:math:`p - a_3 (\\cos\\varphi, \\sin\\varphi)`, then 2R, then
:math:`\\theta_3 = \\epsilon_1\\epsilon_2 (\\varphi - \\theta_1 - \\epsilon_1 \\theta_2)`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import deg, fmt
from .geometry import Controls, Rules
from .residual import xy_phi_residual, xy_residual

__all__ = [
    "annulus",
    "annulus_batch",
    "coincide",
    "shoulder_slack",
    "shoulder_slack_batch",
    "two_link",
    "two_link_batch",
    "elbow_label",
    "Planar2R",
    "Planar3R",
    "GEOMETRIES",
]

NEAR = 1e-7  # |sin theta2| below this: the elbow is nearly stretched or folded (flagged)
ROUNDING = 4.0 * 2.0**-52  # relative rounding of a distance computed from a target (a few ulps)
REACH = 1e-11  # a target beyond the workspace boundary by less than REACH x arm length still counts


def annulus(r2, l1, l2):
    """The law of cosines of a two-link arm in product form, accurate at both boundaries.

    A point at distance :math:`r` from the first joint is reached by links of lengths
    :math:`l_1, l_2 \\ge 0` with the elbow at :math:`\\cos q = (r^2 - l_1^2 - l_2^2) / (2 l_1 l_2)`, and

    .. math::
        (2 l_1 l_2 \\sin q)^2 = \\big((l_1 + l_2)^2 - r^2\\big)\\big(r^2 - (l_1 - l_2)^2\\big)
        = (r_o - r)(r_o + r)(r - r_i)(r + r_i),

    with the outer and inner radii :math:`r_o = l_1 + l_2`, :math:`r_i = |l_1 - l_2|` of the
    workspace annulus (Siciliano et al. 2009 sec. 2.12.1, factored). Each factor is exact to
    a rounding of r, so :math:`\\sin q` keeps its relative accuracy next to the stretched and
    the folded pose (:math:`1 - \\cos^2 q` loses it there: with equal links the folded arm puts
    the end point on the first axis, where a snapped :math:`\\cos q = -1` misses by r).

    Returns ``(P, miss)``: P the product (:math:`\\ge 0` inside the annulus) and ``miss`` the
    signed distance (m) outside the nearer boundary (negative inside). Pure arithmetic on
    floats; :func:`annulus_batch` is the same on arrays.

    >>> P, miss = annulus(1e-12, 1.0, 1.0)     # equal links, the point 1e-6 m from axis 1
    >>> round(math.sqrt(P) / 2.0, 9), miss
    (1e-06, -1e-06)
    """
    r = math.sqrt(r2)
    outer, inner = l1 + l2, abs(l1 - l2)
    return (outer - r) * (outer + r) * ((r - inner) * (r + inner)), max(r - outer, inner - r)


def annulus_batch(r2, l1, l2):
    """:func:`annulus` for an array r2 (the same operations, so the same numbers).

    >>> P, miss = annulus_batch(np.array([1e-12, 1.0, 4.0]), 1.0, 1.0)
    >>> np.round(np.sqrt(P) / 2.0, 9).tolist(), miss.tolist()
    ([1e-06, 0.866025404, 0.0], [-1e-06, -1.0, 0.0])
    """
    r = np.sqrt(r2)
    outer, inner = l1 + l2, abs(l1 - l2)
    return (outer - r) * (outer + r) * ((r - inner) * (r + inner)), np.maximum(r - outer, inner - r)


def coincide(miss, r, l1, l2, slack=0.0):
    """The point lies on a boundary of the annulus within rounding: both elbow branches are one.

    ``miss`` from :func:`annulus`; ``slack`` (m): rounding the caller's point carries besides
    its own (e.g. from a shoulder step, :func:`shoulder_slack`). Within ``ROUNDING`` x
    (r_o + r) + slack of a boundary the two computed branches differ by less than the
    rounding of the target lets one tell apart, and clamping the elbow onto the boundary moves
    the point by that rounding only. Floats or arrays.

    The stretched equal-link arm (r = 2) is on the outer boundary, r = 1.9 is not:

    >>> [bool(coincide(annulus(r * r, 1.0, 1.0)[1], r, 1.0, 1.0)) for r in (2.0, 1.9)]
    [True, False]
    """
    return miss >= -(ROUNDING * (l1 + l2 + r) + slack)


def shoulder_slack(m, D):
    """Rounding (m) of :math:`m = \\sqrt{r^2 - D^2}` in the arm plane, :math:`\\epsilon (m + 2 D^2 / m)`
    up to a few ulps (0 where m = 0); floats or arrays (m > 0 or 0).

    >>> shoulder_slack(0.5, 0.1) < 1e-15, shoulder_slack(0.0, 0.1)
    (True, 0.0)
    """
    return ROUNDING * (m + 2.0 * D * D / m) if m > 0.0 else 0.0


def shoulder_slack_batch(m, D):
    """:func:`shoulder_slack` for an array m (the same operations where m > 0).

    >>> bool(shoulder_slack_batch(np.array([0.5]), 0.1)[0] == shoulder_slack(0.5, 0.1)), shoulder_slack_batch(np.array([0.0]), 0.1).tolist()
    (True, [0.0])
    """
    return ROUNDING * (m + 2.0 * D * D / np.where(m > 0.0, m, np.inf))


def two_link(a1, a2, eps, x, y):
    """Both solutions of the planar two-link arm for the point (x, y).

    The elbow from :func:`annulus` (:math:`|\\sin\\theta_2|` in product form), then
    :math:`\\theta_2 = \\operatorname{atan2}(\\epsilon \\sigma S, \\operatorname{sgn}(a_1 a_2)(r^2 - a_1^2 - a_2^2))`
    and :math:`\\theta_1 = \\varphi - \\operatorname{atan2}(\\operatorname{sgn}(a_2)\\sigma S,
    \\operatorname{sgn}(a_1)(r^2 + a_1^2 - a_2^2))` with :math:`S = \\sqrt{P} = 2|a_1 a_2 \\sin\\theta_2|`:
    the law of cosines multiplied through by :math:`2|a_1 a_2|`, with no cancellation next to
    the stretched or folded elbow.

    Parameters
    ----------
    a1, a2 : float
        Link lengths (any sign).
    eps : float
        :math:`\\cos\\alpha_1 = \\pm 1`: -1 when the second axis points the other way.
    x, y : float

    Returns
    -------
    solutions : list of (theta1, theta2, elbow, singular)
        Two solutions; one (flagged) when the point is on a workspace boundary within
        rounding (:func:`coincide`). Both are flagged when :math:`|\\sin\\theta_2| <` ``NEAR``.
    reason : str or None
        Why there is no solution: the miss (m) beyond the outer or inside the inner boundary,
        more than ``REACH`` x the arm length.

    >>> sols, _ = two_link(1.0, 1.0, 1.0, 1.0, 1.0)
    >>> sorted((round(t1, 12), round(t2, 12)) for t1, t2, _, _ in sols)
    [(0.0, 1.570796326795), (1.570796326795, -1.570796326795)]
    """
    r2 = x * x + y * y
    l1, l2 = abs(a1), abs(a2)
    # annulus and coincide inline (the hot path; the batch solver's operations)
    r = math.sqrt(r2)
    outer, inner = l1 + l2, abs(l1 - l2)
    P = (outer - r) * (outer + r) * ((r - inner) * (r + inner))
    miss, under = r - outer, inner - r
    if under > miss:
        miss = under
    if miss > REACH * (l1 + l2):
        if r > outer:
            return [], (
                f"out of reach by {fmt(r - outer)} m: the point is {fmt(r)} m from axis 1, "
                f"the arm reaches {fmt(outer)} m"
            )
        return [], (
            f"inside the inner workspace boundary by {fmt(inner - r)} m: the point is {fmt(r)} m "
            f"from axis 1, the arm cannot fold closer than {fmt(inner)} m"
        )
    phi = math.atan2(y, x)
    c2n = r2 - a1 * a1 - a2 * a2  # 2 a1 a2 cos(theta2)
    xn = r2 + (a1 - a2) * (a1 + a2)  # 2 a1 (a1 + a2 cos(theta2))
    g12, g1, g2 = math.copysign(1.0, a1 * a2), math.copysign(1.0, a1), math.copysign(1.0, a2)
    if miss >= -(ROUNDING * (outer + r)):  # coincide(miss, r, l1, l2)
        straight = c2n * g12 > 0.0
        t1 = 0.0 if r2 == 0.0 else phi - math.atan2(0.0, g1 * xn)
        what = "fully stretched" if straight else "fully folded"
        sing = f"elbow {what} (theta2 = {0 if straight else 180} deg): both elbow branches coincide"
        if r2 == 0.0:
            sing += "; the point is on axis 1, so theta1 is free (0 chosen)"
        return [(t1, 0.0 if straight else math.pi, "straight" if straight else "folded", sing)], None
    S = math.sqrt(P) if P > 0.0 else 0.0
    near = S < NEAR * 2.0 * l1 * l2
    sing = (
        f"elbow nearly {'stretched' if c2n * g12 > 0.0 else 'folded'} (|sin theta2| = "
        f"{fmt(S / (2.0 * l1 * l2))}): the two elbow branches are close"
        if near
        else None
    )
    out = []
    for sigma in (1.0, -1.0):
        t1 = phi - math.atan2(g2 * sigma * S, g1 * xn)
        out.append((t1, math.atan2(eps * sigma * S, g12 * c2n), elbow_label(a1, a2, sigma), sing))
    return out, None


def elbow_label(a1, a2, sigma):
    """ "up" when the elbow E = a1 (cos t1, sin t1) is counter-clockwise of the line from the
    shoulder to the point p, seen from +z_0: the cross product p x E = -a1 a2 sigma is positive.

    >>> elbow_label(1.0, 1.0, -1.0), elbow_label(1.0, 1.0, 1.0)
    ('up', 'down')
    """
    return "up" if a1 * a2 * sigma < 0.0 else "down"


def two_link_batch(a1, a2, eps, x, y):
    """Vectorised :func:`two_link` for arrays x, y of shape (N,).

    Returns theta1, theta2 of shape (N, 2) (branch 0: sigma > 0, branch 1: sigma < 0) and
    the mask of shape (N, 2) of the branches that exist. Where :func:`two_link` returns one
    solution or flags them (:math:`|\\sin\\theta_2| <` ``NEAR``: the same arithmetic decides)
    only branch 0 is marked, so the pipeline takes that pose from the scalar solver, which
    flags it.

    The point of :func:`two_link`'s example (both branches) and the stretched arm (branch 0 only: the pipeline takes that pose from the scalar solver):

    >>> t1, t2, ok = two_link_batch(1.0, 1.0, 1.0, np.array([1.0, 2.0]), np.array([1.0, 0.0]))
    >>> np.round(t1[0], 12).tolist(), np.round(t2[0], 12).tolist(), ok.tolist()
    ([0.0, 1.570796326795], [1.570796326795, -1.570796326795], [[True, True], [True, False]])
    """
    r2 = x * x + y * y
    l1, l2 = abs(a1), abs(a2)
    P, miss = annulus_batch(r2, l1, l2)
    ok = miss <= REACH * (l1 + l2)
    S = np.sqrt(np.maximum(P, 0.0))
    one = coincide(miss, np.sqrt(r2), l1, l2) | (S < NEAR * 2.0 * l1 * l2)
    ok = np.stack([ok, ok & ~one], axis=1)
    c2n = r2 - a1 * a1 - a2 * a2
    xn = r2 + (a1 - a2) * (a1 + a2)
    g12, g1, g2 = math.copysign(1.0, a1 * a2), math.copysign(1.0, a1), math.copysign(1.0, a2)
    sigma = np.stack([S, -S], axis=1)
    phi = np.arctan2(y, x)[:, None]
    t1 = phi - np.arctan2(g2 * sigma, (g1 * xn)[:, None])
    t2 = np.arctan2(eps * sigma, (g12 * c2n)[:, None])
    return t1, t2, ok


def _planar_rules(rules, chain, k):
    for i in range(1, k):
        rules.check(
            chain.PAR(i),
            f"axes {i} and {i + 1} are parallel (alpha_{i} = {deg(chain.alpha[i - 1])})",
            f"axes {i} and {i + 1} are not parallel (alpha_{i} = {deg(chain.alpha[i - 1])}, need 0° or 180°)",
        )
    for i in (1, 2):  # the two links of the 2R core need a length
        rules.check(
            not chain.zero_length(chain.a[i - 1]),
            f"link {i} has length a_{i} = {fmt(chain.a[i - 1])} m in the plane",
            f"link {i} has no length (a_{i} = 0): the arm needs a_{i} != 0 in its plane",
        )
    return rules


def _best_yaw(R, C):
    """Angle Theta of the rotation about z closest to R Cᵀ (exact when R = Rz(Theta) C)."""
    m00 = R[0][0] * C[0][0] + R[0][1] * C[0][1] + R[0][2] * C[0][2]
    m01 = R[0][0] * C[1][0] + R[0][1] * C[1][1] + R[0][2] * C[1][2]
    m10 = R[1][0] * C[0][0] + R[1][1] * C[0][1] + R[1][2] * C[0][2]
    m11 = R[1][0] * C[1][0] + R[1][1] * C[1][1] + R[1][2] * C[1][2]
    return math.atan2(m10 - m01, m00 + m11)


def _best_yaw_batch(R, C):
    M = R[:, :2, :] @ C[:2, :].T  # rows 0, 1 of R Cᵀ restricted to columns 0, 1
    return np.arctan2(M[:, 1, 0] - M[:, 0, 1], M[:, 0, 0] + M[:, 1, 1])


def _constant_rotation(alphas):
    """:math:`R_x(\\sum \\alpha)`: the rotation left when all joint angles are folded into one Rz."""
    t = sum(alphas)
    c, s = math.cos(t), math.sin(t)
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


@dataclass(frozen=True, slots=True)
class TwoLinkConstants:
    """Constants of the planar 2R arm (and of the 2R core of SCARA arms).

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> Planar2R.prepare(chain_from_robot(dhlab.load_robot("planar_2r")))
    TwoLinkConstants(a1=1.0, a2=1.0, eps=1.0)
    """

    a1: float  # link lengths
    a2: float
    eps: float  # cos(alpha_1) = ±1


@dataclass(frozen=True, slots=True)
class Planar3RConstants:
    """Constants of the planar 3R arm.

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = Planar3R.prepare(chain_from_robot(dhlab.load_robot("planar_3r")))
    >>> c.a1, c.a2, c.a3, c.e1, c.e2
    (1.0, 1.0, 1.0, 1.0, 1.0)
    """

    a1: float
    a2: float
    a3: float
    e1: float  # cos(alpha_1), cos(alpha_2) = ±1
    e2: float
    C: tuple  # R_x(alpha_1 + alpha_2 + alpha_3), 3 rows


class Planar2R:
    """planar-2R: n = 2, RR, axes parallel; controls x, y (the origin of frame 2).

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(position=[1.2, 0.5, 0.0]))
    ('planar-2R', <Controls.XY: 'xy'>, 2)
    """

    NAME = "planar-2R"
    CONTROLS = Controls.XY
    COUNT = 2
    TYPES = ("RR",)
    residual = staticmethod(xy_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_2r")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = Planar2R.recognise(chain)
        >>> ok, len(rules)
        (True, 5)
        """
        if chain.types != "RR":
            return False, []
        rules = _planar_rules(Rules("n = 2 revolute joints"), chain, 2)
        rules.note("target: x, y of the end point (z and orientation follow from them)")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_2r")
        >>> chain = chain_from_robot(arm)
        >>> Planar2R.prepare(chain)
        TwoLinkConstants(a1=1.0, a2=1.0, eps=1.0)
        """
        return TwoLinkConstants(chain.a[0], chain.a[1], math.cos(chain.alpha[0]))

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        The class controls x and y: both elbows reach the target point (not its orientation).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_2r")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4]
        >>> T = arm.fk(q)
        >>> cands, reason = Planar2R.solve(Planar2R.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, 3], T[:3, 3], atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        a1, a2, eps = consts.a1, consts.a2, consts.eps
        sols, reason = two_link(a1, a2, eps, T[0, 3], T[1, 3])
        return [([t1, t2], {"elbow": e}, s) for t1, t2, e, s in sols], reason

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_2r")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4]), arm.fk([1.0, -0.5])])
        >>> values, valid, branches = Planar2R.solve_batch(Planar2R.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 2), [2, 2])
        >>> all(np.allclose(arm.fk(v)[:3, 3], T[0][:3, 3], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        a1, a2, eps = consts.a1, consts.a2, consts.eps
        t1, t2, ok = two_link_batch(a1, a2, eps, T[:, 0, 3], T[:, 1, 3])
        values = np.stack([t1, t2], axis=2)
        return values, ok, [{"elbow": elbow_label(a1, a2, 1.0)}, {"elbow": elbow_label(a1, a2, -1.0)}]


class Planar3R:
    """planar-3R: n = 3, RRR, all axes parallel; controls x, y and phi (rotation about z0).

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_3r")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, -0.2])))
    ('planar-3R', <Controls.XY_PHI: 'xy-phi'>, 2)
    """

    NAME = "planar-3R"
    CONTROLS = Controls.XY_PHI
    COUNT = 2
    TYPES = ("RRR",)
    residual = staticmethod(xy_phi_residual)

    @staticmethod
    def recognise(chain):
        """``(True, the rules that hold)`` or ``(False, the rules that fail)`` for a
        :class:`~dhlab.ik.chain.Chain` (the contract: :class:`~dhlab.ik.geometry.ClosedForm`).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_3r")
        >>> chain = chain_from_robot(arm)
        >>> ok, rules = Planar3R.recognise(chain)
        >>> ok, len(rules)
        (True, 6)
        """
        if chain.types != "RRR":
            return False, []
        rules = _planar_rules(Rules("n = 3 revolute joints"), chain, 3)
        if chain.zero_length(chain.a[2]):
            rules.note("a_3 = 0: the end point sits on axis 3 (phi is still controlled)")
        rules.note("target: x, y and the angle phi of x_3 in the plane")
        return rules.result()

    @staticmethod
    def prepare(chain):
        """The frozen constants of a recognised chain, computed once per robot.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_3r")
        >>> chain = chain_from_robot(arm)
        >>> Planar3R.prepare(chain)
        Planar3RConstants(a1=1.0, a2=1.0, a3=1.0, e1=1.0, e2=1.0, C=((1.0, 0.0, 0.0), (0.0, 1.0, -0.0), (0.0, 0.0, 1.0)))
        """
        e1, e2 = math.cos(chain.alpha[0]), math.cos(chain.alpha[1])
        return Planar3RConstants(chain.a[0], chain.a[1], chain.a[2], e1, e2, _constant_rotation(chain.alpha))

    @staticmethod
    def solve(consts, T):
        """``(candidates, reason)`` for the (4, 4) chain target T: each candidate is
        ``(values, branch, singular)`` with the n full DH joint values (the equations of the
        module docstring).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_3r")
        >>> chain = chain_from_robot(arm)
        >>> q = [0.3, 0.4, -0.2]
        >>> T = arm.fk(q)
        >>> cands, reason = Planar3R.solve(Planar3R.prepare(chain), T)
        >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
        (2, None, True)
        """
        a1, a2, a3, e1, e2, C = consts.a1, consts.a2, consts.a3, consts.e1, consts.e2, consts.C
        R = T[:3, :3].tolist()
        phi = _best_yaw(R, C)
        # with every alpha in {0, pi}, x_3 = (cos phi, sin phi, 0) and o_2 = o_3 - a_3 x_3
        xw, yw = T[0, 3] - a3 * math.cos(phi), T[1, 3] - a3 * math.sin(phi)
        sols, reason = two_link(a1, a2, e1, xw, yw)
        out = [([t1, t2, e1 * e2 * (phi - t1 - e1 * t2)], {"elbow": e}, s) for t1, t2, e, s in sols]
        if reason:  # the 2R subproblem speaks of the wrist point, not of the target
            reason = (
                f"the wrist point (target - a3 (cos phi, sin phi) = ({fmt(xw)}, {fmt(yw)}) m, phi = "
                f"{fmt(math.degrees(phi))} deg) is {reason}"
            )
        return out, reason

    @staticmethod
    def solve_batch(consts, T):
        """:meth:`solve` for T of shape (N, 4, 4): ``(values (N, COUNT, n), valid (N, COUNT),
        branches)``, NaN where a branch does not exist.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> arm = dhlab.load_robot("planar_3r")
        >>> chain = chain_from_robot(arm)
        >>> T = np.stack([arm.fk([0.3, 0.4, -0.2]), arm.fk([1.0, -0.5, 0.7])])
        >>> values, valid, branches = Planar3R.solve_batch(Planar3R.prepare(chain), T)
        >>> values.shape, valid.sum(axis=1).tolist()
        ((2, 2, 3), [2, 2])
        >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
        True
        """
        a1, a2, a3, e1, e2, C = consts.a1, consts.a2, consts.a3, consts.e1, consts.e2, consts.C
        phi = _best_yaw_batch(T[:, :3, :3], np.array(C))
        xw, yw = T[:, 0, 3] - a3 * np.cos(phi), T[:, 1, 3] - a3 * np.sin(phi)
        t1, t2, ok = two_link_batch(a1, a2, e1, xw, yw)
        t3 = e1 * e2 * (phi[:, None] - t1 - e1 * t2)
        values = np.stack([t1, t2, t3], axis=2)
        labels = [{"elbow": elbow_label(a1, a2, 1.0)}, {"elbow": elbow_label(a1, a2, -1.0)}]
        return values, ok, labels


GEOMETRIES = (Planar2R, Planar3R)

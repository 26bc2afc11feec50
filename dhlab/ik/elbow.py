"""Elbow (anthropomorphic) arm: position of a point carried by link 3, in closed form.

Class ``elbow-3R``: three revolute joints, axes 1 and 2 perpendicular (ORTHO(1)), axes 2 and
3 parallel (PAR(2), :math:`\\alpha_2 \\in \\{0, \\pi\\}`), upper arm :math:`a_2 \\ne 0`; the
offsets a1, d1, d2, d3, a3 may be anything. The target is the origin :math:`o_3` of frame
3 (Siciliano et al. 2009 sec. 2.12.4, generalised to all the offsets).

The same arm problem positions the wrist centre :math:`o_4` of a 6R elbow robot
(:mod:`dhlab.ik.elbow_wrist`), so :func:`arm_solve` is shared. In frame 2 the point is

.. math::
    p^2 = (a_3 c_3 - u s_3,\\; a_3 s_3 + u c_3,\\; h),

with :math:`u = 0, h = d_3` for :math:`o_3`, and :math:`u = -\\sin\\alpha_3\\, d_4`,
:math:`h = d_3 + d_4 \\cos\\alpha_3` for :math:`o_4`.

**Shoulder** (theta1). The point's coordinate along :math:`z_1` is the constant
:math:`D = d_2 + \\cos\\alpha_2\\, h`; in the base xy-plane
:math:`(p_x, p_y) = R_z(\\theta_1)\\,(m, -\\sigma D)` with :math:`\\sigma = \\sin\\alpha_1`, so

.. math::
    m = \\pm\\sqrt{p_x^2 + p_y^2 - D^2}, \\qquad
    \\theta_1 = \\operatorname{atan2}(p_y, p_x) - \\operatorname{atan2}(-\\sigma D, m).

**Elbow** (theta3), law of cosines in frame 1 with :math:`x_1 = m - a_1`,
:math:`y_1 = \\sigma (p_z - d_1)`, :math:`R_3 = \\sqrt{a_3^2 + u^2}`,
:math:`\\gamma = \\operatorname{atan2}(u, a_3)`:

.. math::
    K = \\frac{x_1^2 + y_1^2 - a_2^2 - a_3^2 - u^2}{2 a_2} = R_3 \\cos(\\theta_3 + \\gamma),
    \\qquad \\theta_3 = \\operatorname{atan2}(\\pm\\sqrt{R_3^2 - K^2},\\, K) - \\gamma.

**Upper arm** (theta2): :math:`(x_1, y_1) = R_z(\\theta_2)(a_2 + K, \\cos\\alpha_2\\, S)` with
:math:`S = R_3 \\sin(\\theta_3 + \\gamma)`, so
:math:`\\theta_2 = \\operatorname{atan2}(A y_1 - B x_1, A x_1 + B y_1)`, :math:`A = a_2 + K`,
:math:`B = \\cos\\alpha_2\\, S`.

Branch labels (geometric):

* ``shoulder``: ``"right"`` when :math:`m > 0`, i.e. the point lies on the :math:`+x_1`
  side of axis 1 (in front of the shoulder); ``"left"`` when behind (over the back).
* ``elbow``: the arm plane is spanned by :math:`x_1` and :math:`z_0`. ``"up"`` when the
  elbow (axis 3) lies above the line from axis 2 to the point, seen from the side where
  the point is in front (:math:`\\mathrm{sign}(m)\\,\\sigma\\,(W \\times E) > 0` with W the
  point and E the elbow in frame-1 coordinates); ``"down"`` otherwise.

Singular poses: the point on axis 1 (theta1 free, only ``right`` returned, flagged); the
two shoulders coinciding (:math:`m = 0`, :math:`D \\ne 0`); the elbow stretched or folded
(:math:`S = 0`, only ``up`` returned, flagged). "Coinciding" means within the rounding of the
target (:func:`dhlab.ik.planar.coincide`); branches that are merely close (within ``NEAR``)
are both returned, flagged. :math:`S` comes from the product form of the law of cosines
(:func:`dhlab.ik.planar.annulus`), accurate next to both boundaries.

>>> from dhlab import load_robot
>>> from dhlab.ik.chain import chain_from_robot
>>> arm = load_robot("elbow_3r")
>>> T = arm.fk([0.2, 0.4, -0.6])
>>> cands, reason = solve(prepare(chain_from_robot(arm)), T)
>>> len(cands), reason
(4, None)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .batching import nan_where_invalid
from .chain import deg, fmt
from .geometry import Controls, Rules
from .planar import ROUNDING, annulus_batch, coincide, shoulder_slack_batch
from .residual import position_residual

__all__ = [
    "Elbow3R",
    "ArmConstants",
    "GEOMETRIES",
    "recognise",
    "prepare",
    "solve",
    "solve_batch",
    "arm_prepare",
    "arm_solve",
    "arm_solve_batch",
    "arm_rules",
]

NEAR = 1e-7  # relative size below which two distinct branches are flagged as close (both returned)
_SHOULDERS = ("right", "left")
_SHOULDER_NOTES = {  # arm_solve's flag for each kind of shoulder_distance
    None: None,
    "on axis": "the point is on axis 1: theta1 is free",
    "coincide": "shoulder singular: the point is at distance |D| from axis 1, left and right coincide",
    "close": "shoulder nearly singular: the point is close to distance |D| from axis 1, left and right are close",
}
_ELBOWS = ("up", "down")


# ----------------------------------------------------------------------- recognition
def arm_rules(chain, rules):
    """Record in ``rules`` (:class:`~dhlab.ik.geometry.Rules`) the rules of the arm part (joints
    1-3) shared by elbow-3R and elbow-wrist-6R; return ``rules``.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import Rules
    >>> ok, rules = arm_rules(chain_from_robot(dhlab.load_robot("puma560")), Rules()).result()
    >>> ok, rules[0]
    (True, 'axes 1 and 2 are perpendicular (alpha_1 = 90°)')
    """
    rules.check(
        chain.ORTHO(1),
        f"axes 1 and 2 are perpendicular (alpha_1 = {deg(chain.alpha[0])})",
        f"axes 1 and 2 are not perpendicular (alpha_1 = {deg(chain.alpha[0])}, need ±90°)",
    )
    rules.check(
        chain.PAR(2),
        f"axes 2 and 3 are parallel (alpha_2 = {deg(chain.alpha[1])})",
        f"axes 2 and 3 are not parallel (alpha_2 = {deg(chain.alpha[1])}, need 0° or 180°)",
    )
    rules.check(
        not chain.zero_length(chain.a[1]),
        f"the upper arm has length a_2 = {fmt(chain.a[1], 'm')}",
        "the upper arm has no length (a_2 = 0 m, need a_2 != 0)",
    )
    return rules


def recognise(chain):
    """Is this an elbow 3R arm? Rules: n = 3, RRR, ORTHO(1), PAR(2), a2 != 0, a3 != 0.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 4)
    """
    if chain.n != 3 or chain.types != "RRR":
        return False, [f"needs 3 revolute joints (RRR), got {chain.n} joints {chain.types}"]
    rules = arm_rules(chain, Rules())
    rules.check(
        not chain.zero_length(chain.a[2]),
        f"the forearm has length a_3 = {fmt(chain.a[2], 'm')}",
        "the forearm has no length (a_3 = 0 m, so o3 does not move with joint 3)",
    )
    return rules.result()


# ----------------------------------------------------------------------- constants
@dataclass(frozen=True, slots=True)
class ArmConstants:
    """Constants of the elbow arm problem (:func:`arm_prepare`), shared by elbow-3R and
    elbow-wrist-6R; the symbols of the module docstring.

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = prepare(chain_from_robot(dhlab.load_robot("elbow_3r")))
    >>> isinstance(c, ArmConstants), c.a2, c.R3, c.D
    (True, 0.5, 0.4, 0.0)
    """

    a1: float
    sigma: float  # sin(alpha_1) = ±1
    d1: float
    a2: float
    eps: float  # cos(alpha_2) = ±1
    D: float  # d2 + cos(alpha_2) h: the lateral offset of the arm plane from axis 1
    sumsq: float  # a2^2 + R3^2
    two_a2: float  # 2 a2
    R3: float  # sqrt(a3^2 + u^2)
    gamma: float  # atan2(u, a3)
    kup: float  # the sign that makes elbow "up": sign(m) kup S > 0
    tol: float  # length tolerance (m)
    abs_a2: float  # |a2|


def arm_prepare(chain, h, u):
    """Constants of the arm problem for the point :math:`(a_3 c_3 - u s_3, a_3 s_3 + u c_3, h)` in frame 2.

    :func:`prepare` is this with :math:`h = d_3, u = 0` (the point o3):

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> chain = chain_from_robot(dhlab.load_robot("elbow_3r"))
    >>> arm_prepare(chain, chain.d[2], 0.0) == prepare(chain)
    True
    """
    a1, a2, a3 = chain.a[0], chain.a[1], chain.a[2]
    sigma = 1.0 if math.sin(chain.alpha[0]) > 0 else -1.0
    eps = 1.0 if math.cos(chain.alpha[1]) > 0 else -1.0
    D = chain.d[1] + eps * h
    R3 = math.hypot(a3, u)
    gamma = math.atan2(u, a3)
    kup = -sigma * eps * (1.0 if a2 > 0 else -1.0)  # up <=> sign(m) * kup * S > 0
    tol = 1e-11 * chain.scale
    return ArmConstants(a1, sigma, chain.d[0], a2, eps, D, a2 * a2 + R3 * R3, 2.0 * a2, R3, gamma, kup, tol, abs(a2))


def prepare(chain):
    """Arm constants for the point o3 (u = 0, h = d3).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> chain = chain_from_robot(arm)
    >>> c = prepare(chain)
    >>> c.a2, c.R3, c.D, c.sigma, c.eps
    (0.5, 0.4, 0.0, 1.0, 1.0)
    """
    return arm_prepare(chain, chain.d[2], 0.0)


# ----------------------------------------------------------------------- scalar solver
def shoulder_distance(px, py, D, tol, near):
    """The shoulder step shared by the elbow, spherical and UR arms.

    With a lateral offset D between the planes of axis 1 and the arm, the point (px, py) seen
    from axis 1 lies at distance :math:`m = \\sqrt{p_x^2 + p_y^2 - D^2}` inside the arm plane,
    and :math:`\\theta_1 = \\operatorname{atan2}(p_y, p_x) - \\operatorname{atan2}(\\mp D, \\pm m)`
    for the two shoulders. Returns ``(m, short, kind)``:

    * ``m = None`` and ``short`` (metres) when the point is closer to axis 1 than |D| by more
      than ``tol`` (out of reach);
    * otherwise ``m`` and ``kind``: None; ``"on axis"`` (|D| = 0 and the point on axis 1:
      theta1 free) or ``"coincide"`` (:math:`m^2` within the rounding of :math:`p_x^2 + p_y^2`,
      with |D| > 0: the two shoulders are one), where m is then 0 (which moves the point by
      :math:`m^2 / 2|D|`, a rounding); ``"close"`` when :math:`0 < m \\le` ``near`` |D|: two
      distinct shoulders, flagged.

    The point (0.3, 0.4) is 0.5 m from axis 1; with a lateral offset D it lies at m = sqrt(0.25 - D^2) in
    the arm plane, on the boundary for D = 0.5 (one shoulder) and out of reach beyond:

    >>> shoulder_distance(0.3, 0.4, 0.3, 1e-11, 1e-7)
    (0.4, None, None)
    >>> shoulder_distance(0.3, 0.4, 0.5, 1e-11, 1e-7)
    (0.0, None, 'coincide')
    >>> m, short, kind = shoulder_distance(0.3, 0.4, 0.6, 1e-11, 1e-7)
    >>> m, round(short, 12), kind
    (None, 0.1, None)
    """
    r2 = px * px + py * py
    m2 = r2 - D * D
    if m2 < 0.0:
        short = abs(D) - math.sqrt(r2)
        if short > tol:
            return None, short, None
        m2 = 0.0
    m = math.sqrt(m2)
    if abs(D) <= tol:
        return (0.0, None, "on axis") if m <= tol else (m, None, None)
    if m2 <= ROUNDING * (r2 + D * D):
        return 0.0, None, "coincide"
    return m, None, ("close" if m <= near * abs(D) else None)


def shoulder_distance_batch(px, py, D, tol, near):
    """Vectorised :func:`shoulder_distance`: ``(m, reach, one)`` for arrays px, py of shape (N,);
    ``one`` marks where the scalar step returns one shoulder or flags them (the point on axis 1,
    the shoulders coinciding, or close: the pipeline takes those poses from the scalar solver);
    m is 0 where they coincide or the point is on axis 1.

    One D per arm: with D = 0.3, points 0.5 m (m = 0.4), 0.3 m (on the boundary: one shoulder, marked)
    and 0.2 m (out of reach) from axis 1:

    >>> m, reach, one = shoulder_distance_batch(np.array([0.3, 0.3, 0.2]), np.array([0.4, 0.0, 0.0]), 0.3, 1e-11, 1e-7)
    >>> np.round(m, 12).tolist(), reach.tolist(), one.tolist()
    ([0.4, 0.0, 0.0], [True, True, False], [False, True, True])
    """
    r2 = px * px + py * py
    m2 = r2 - D * D
    reach = m2 >= 0.0
    close = np.flatnonzero(~reach)  # |D| - sqrt(r2) <= tol: closer to axis 1 than |D| by rounding only
    if close.size:
        reach[close] = abs(D) - np.sqrt(r2[close]) <= tol
    if abs(D) <= tol:
        m = np.sqrt(np.maximum(m2, 0.0, out=m2), out=m2)
        one = m <= tol
    else:
        merged = m2 <= ROUNDING * (r2 + D * D)
        m = np.sqrt(np.maximum(m2, 0.0, out=m2), out=m2)
        one = merged | (m <= near * abs(D))
        m[merged] = 0.0
        return m, reach, one
    if one.any():
        m[one] = 0.0
    return m, reach, one


def arm_solve(arm, px, py, pz, theta1=None):
    """All (theta1, theta2, theta3) placing the point at (px, py, pz).

    ``theta1``: the value to take when the point is on axis 1 (theta1 free), e.g. the
    caller's ``near`` (default: ``atan2(py, px)`` of the rounding residue).

    Returns ``(solutions, reason)``; each solution is
    ``(theta1, theta2, theta3, shoulder, elbow, singular)`` with ``singular`` None or text.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> T = arm.fk([0.2, 0.4, -0.6])
    >>> sols, reason = arm_solve(prepare(chain_from_robot(arm)), *T[:3, 3])
    >>> [(sh, el) for *_, sh, el, singular in sols], reason
    ([('right', 'up'), ('right', 'down'), ('left', 'up'), ('left', 'down')], None)
    >>> any(np.allclose(s[:3], [0.2, 0.4, -0.6]) for s in sols)
    True
    """
    a1, sigma, d1, a2, eps, D, sumsq = arm.a1, arm.sigma, arm.d1, arm.a2, arm.eps, arm.D, arm.sumsq
    two_a2, R3, gamma, kup, tol, abs_a2 = arm.two_a2, arm.R3, arm.gamma, arm.kup, arm.tol, arm.abs_a2
    m, short, kind = shoulder_distance(px, py, D, tol, NEAR)
    if m is None:
        return [], (
            f"out of reach: the target point is {fmt(short, 'm')} too close to axis 1 "
            f"(the lateral offset D = d2 + cos(alpha2) d3 = {fmt(D, 'm')} keeps it at least "
            f"|D| from the axis)"
        )
    shoulder_note = _SHOULDER_NOTES[kind]
    if theta1 is None or kind != "on axis":
        phi = math.atan2(py, px)
    else:  # so that theta1 = phi - atan2(-sigma D, 0) below is the caller's value (D is ~0)
        phi = theta1 + math.atan2(-sigma * D, 0.0)
    y1 = sigma * (pz - d1)
    out = []
    miss = None
    outer, inner, two_abs_a2 = abs_a2 + R3, abs(abs_a2 - R3), 2.0 * abs_a2
    slack = ROUNDING * (m + 2.0 * D * D / m) if m > 0.0 else 0.0  # planar.shoulder_slack
    sqrt = math.sqrt
    for sh in (1.0, -1.0):
        if sh < 0.0 and m == 0.0:
            break
        mm = sh * m
        t1 = phi - math.atan2(-sigma * D, mm)
        x1 = mm - a1
        rho2 = x1 * x1 + y1 * y1
        # planar.annulus and planar.coincide inline (the hot path; the same operations as the
        # batch solver's, so the same decisions): (2 |a2| S)^2 in product form
        rho = sqrt(rho2)
        P = (outer - rho) * (outer + rho) * ((rho - inner) * (rho + inner))
        over, under = rho - outer, inner - rho
        if under > over:
            over = under
        note = shoulder_note
        if note is not None and shoulder_note.startswith("the point"):
            note = f"{shoulder_note}; theta1 = {fmt(t1)} rad chosen"
        if over > tol:
            if miss is None or over < miss[1]:
                miss = ("beyond the outer" if rho > max(abs_a2, R3) else "inside the inner", over)
            continue
        K = (rho2 - sumsq) / two_a2  # R3 cos(theta3 + gamma)
        A = (rho2 + (a2 - R3) * (a2 + R3)) / two_a2  # a2 + K, without the cancellation at the fold
        elbow_one = over >= -(ROUNDING * (outer + rho) + slack)
        S = 0.0 if elbow_one or P <= 0.0 else sqrt(P) / two_abs_a2
        if not elbow_one and S <= NEAR * R3:
            close = "elbow nearly stretched or folded: elbow up and down are close"
            note = close if note is None else f"{note}; {close}"
        shoulder = _SHOULDERS[sh < 0.0]
        s = sh * kup * S  # elbow "up" (for "down" s changes sign)
        B = eps * s
        t2 = math.atan2(A * y1 - B * x1, A * x1 + B * y1)
        t3 = math.atan2(s, K) - gamma
        if elbow_one:  # only one solution, flagged
            elbow_note = "elbow singular: the arm is fully stretched or folded, elbow up and down coincide"
            out.append((t1, t2, t3, shoulder, "up", elbow_note if note is None else f"{note}; {elbow_note}"))
            continue
        out.append((t1, t2, t3, shoulder, "up", note))
        out.append(
            (t1, math.atan2(A * y1 + B * x1, A * x1 - B * y1), math.atan2(-s, K) - gamma, shoulder, "down", note)
        )
    if not out:
        where, by = miss
        return [], f"out of reach: the target point is {fmt(by, 'm')} {where} workspace boundary"
    return out, None


def solve(consts, T):
    """Candidates (theta1, theta2, theta3) for the origin of frame 3 at T[:3, 3]; rotation ignored.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> chain = chain_from_robot(arm)
    >>> q = [0.2, 0.4, -0.6]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, 3], T[:3, 3], atol=1e-9) for values, _, _ in cands)
    (4, None, True)
    """
    sols, reason = arm_solve(consts, float(T[0, 3]), float(T[1, 3]), float(T[2, 3]))
    return [([t1, t2, t3], {"shoulder": sh, "elbow": el}, sg) for t1, t2, t3, sh, el, sg in sols], reason


# ----------------------------------------------------------------------- batch solver
def arm_branches():
    """Branch order of :func:`arm_solve_batch`: (shoulder, elbow) pairs.

    >>> arm_branches()
    [('right', 'up'), ('right', 'down'), ('left', 'up'), ('left', 'down')]
    """
    return [(sh, el) for sh in _SHOULDERS for el in _ELBOWS]


def arm_solve_batch(arm, px, py, pz, marked=None):
    """Vectorised :func:`arm_solve`: px, py, pz of shape (N,).

    ``marked`` (optional, (N,) bool) is or-ed in place with the poses the scalar solver must
    decide: a shoulder or elbow singularity (or its band) on a branch in reach.

    Returns ``(theta, valid)`` with theta of shape (4, 3, N) (branch, joint, pose: every
    joint of every branch a contiguous row) and valid (4, N), branches in the order of
    :func:`arm_branches` (right-up, right-down, left-up, left-down). Where a branch is not
    valid its theta is unspecified (finite): callers fill in NaN once, at the end.

    The equations of :func:`arm_solve`, with the elbow pair sharing its products:
    with :math:`s_{down} = -s_{up}` and :math:`B = \\cos\\alpha_2\\, s`,
    :math:`\\theta_2^{up,down} = \\operatorname{atan2}(A y_1 \\mp B x_1,\\, A x_1 \\pm B y_1)`.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> p = np.stack([arm.fk(q)[:3, 3] for q in ([0.2, 0.4, -0.6], [-1.0, 0.3, 0.9])], axis=1)
    >>> theta, valid = arm_solve_batch(prepare(chain_from_robot(arm)), *p)
    >>> theta.shape, bool(valid.all())
    ((4, 3, 2), True)
    >>> bool(np.allclose(theta[:, :, 0], [s[:3] for s in arm_solve(prepare(chain_from_robot(arm)), *p[:, 0])[0]]))
    True
    """
    a1, sigma, d1, a2, eps, D, sumsq = arm.a1, arm.sigma, arm.d1, arm.a2, arm.eps, arm.D, arm.sumsq
    two_a2, R3, gamma, kup, tol, abs_a2 = arm.two_a2, arm.R3, arm.gamma, arm.kup, arm.tol, arm.abs_a2
    N = px.shape[0]
    m, reach1, shoulder_one = shoulder_distance_batch(px, py, D, tol, NEAR)
    slack = shoulder_slack_batch(m, D)
    phi = np.arctan2(py, px)
    y1 = np.subtract(pz, d1)
    y1 *= sigma
    theta = np.empty((4, 3, N))
    valid = np.empty((4, N), dtype=bool)
    for i, sh in enumerate((1.0, -1.0)):
        up, down = theta[2 * i], theta[2 * i + 1]
        mm = m * sh
        t1 = np.arctan2(-sigma * D, mm, out=up[0])
        np.subtract(phi, t1, out=t1)
        down[0] = t1
        x1 = np.subtract(mm, a1, out=mm)
        rho2 = x1 * x1
        rho2 += y1 * y1
        K = np.subtract(rho2, sumsq)
        K /= two_a2
        P, over = annulus_batch(rho2, abs_a2, R3)  # the arithmetic of arm_solve
        ok = valid[2 * i]
        np.less_equal(over, tol, out=ok)
        ok &= reach1
        if sh < 0.0:
            ok &= ~shoulder_one
        merged = coincide(over, np.sqrt(rho2), abs_a2, R3, slack)
        S = np.sqrt(np.maximum(P, 0.0, out=P), out=P)
        S /= 2.0 * abs_a2
        elbow_one = merged | (S <= NEAR * R3)  # one solution or flagged: the scalar solver decides
        if marked is not None:
            marked |= (reach1 & shoulder_one) | (ok & elbow_one)
        S[merged] = 0.0
        np.logical_and(ok, ~elbow_one, out=valid[2 * i + 1])
        A = np.add(rho2, (a2 - R3) * (a2 + R3))
        A /= two_a2
        s = np.multiply(S, sh * kup, out=S)  # elbow up (down: -s)
        B = s * eps
        Ay1, Ax1 = A * y1, A * x1
        Bx1, By1 = B * x1, B * y1
        np.arctan2(Ay1 - Bx1, Ax1 + By1, out=up[1])
        np.arctan2(Ay1 + Bx1, Ax1 - By1, out=down[1])
        np.arctan2(s, K, out=up[2])
        up[2] -= gamma
        np.arctan2(np.negative(s, out=s), K, out=down[2])
        down[2] -= gamma
    return theta, valid


def solve_batch(consts, T):
    """Vectorised :func:`solve` for T of shape (N, 4, 4): (values (N, 4, 3), valid (N, 4), branches).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.2, 0.4, -0.6]), arm.fk([-1.0, 0.3, 0.9])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 4, 3), [4, 4])
    >>> all(np.allclose(arm.fk(v)[:3, 3], T[0][:3, 3], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    T = np.asarray(T, dtype=float)
    theta, valid = arm_solve_batch(consts, T[:, 0, 3], T[:, 1, 3], T[:, 2, 3])
    nan_where_invalid(theta, valid)
    return theta.transpose(2, 0, 1), valid.T, [{"shoulder": sh, "elbow": el} for sh, el in arm_branches()]


class Elbow3R:
    """elbow-3R: RRR with axes 1, 2 perpendicular and 2, 3 parallel; controls the position of o3.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("elbow_3r")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.2, 0.4, -0.6]), limits=False))
    ('elbow-3R', <Controls.POSITION: 'position'>, 4)
    """

    NAME = "elbow-3R"
    CONTROLS = Controls.POSITION  # of the origin of frame 3; orientation ignored
    COUNT = 4
    TYPES = ("RRR",)
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_batch = staticmethod(solve_batch)
    residual = staticmethod(position_residual)


GEOMETRIES = (Elbow3R,)

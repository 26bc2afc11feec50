"""The free family at a singular pose: which member to return for ``near=`` and the limits.

At some singular poses the solutions are not isolated but form a one-parameter family
:math:`q(t) = q_0 + t\\,v`, every member reaching the same target. The spherical wrist at
:math:`\\sin\\theta_5 = 0` is the classic case: only :math:`\\theta_4 + e\\,\\theta_6` is fixed, so
:math:`v = (0, 0, 0, 1, 0, -e)` (Siciliano et al. 2009, sec. 3.3, "wrist singularities");
a planar 2R with equal links reaching its base, and an elbow arm with its wrist centre on
axis 1, have :math:`\\theta_1` free.

The direction is a null vector of the Jacobian (:math:`J v = 0`, the joint motion that
moves nothing; :func:`dhlab.jacobian.singular_value_decomposition`), kept only when the
whole line :math:`q_0 + t v` reaches the target (checked at :math:`t = 1` with FK). A family
that is not a straight line in joint space is left to its class, which solves it in closed
form with near's free joint (``SERVES_NEAR``): the UR's wrist singularity (theta6 free,
theta2..theta4 following it, :mod:`dhlab.ik.ur`) and a 6R with its wrist centre on axis 1
(theta1 free, the wrist following, :mod:`dhlab.ik.elbow_wrist`). Without ``near`` and
``limits`` those keep their documented representatives. With ``limits=True``, a member of a
curved family that is outside the limits is replaced by one inside them when there is one
(:func:`curved_member`): every member is a closed-form solution at a value of the free joint
(``FREE_JOINT`` of the class), so the free joint is scanned over its limits, and the in-limit
member nearest the preferred value (near's, else the representative's) is refined by bisection.

The member chosen (by :func:`dhlab.ik.solve`):

* without ``near``: the class's representative :math:`q_0` (e.g. :math:`\\theta_4 = 0`);
* with ``near``: the member nearest ``near``, :math:`t = \\sum_i v_i\\,\\mathrm{wrap}(\\bar q_i - q_{0,i})
  / \\sum_i v_i^2` (at the wrist, :math:`\\theta_4 = \\bar\\theta_4` and :math:`\\theta_6 =`
  the fixed sum :math:`- \\bar\\theta_4` when ``near`` itself lies on the family);
* with ``limits=True``: if that member is outside the joint limits, the in-limit member
  nearest it, when one exists.

>>> import dhlab
>>> puma = dhlab.load_robot("puma560")
>>> q = np.array([0.2, 0.3, -0.4, 0.5, 0.0, 0.1])
>>> np.round(puma.ik(puma.fk(q), near=q).best.q, 12).tolist() == q.tolist()
True
"""

from __future__ import annotations

import math
import re

import numpy as np

__all__ = ["free_direction", "serve", "curved_member"]

NULL_SIGMA = 1e-7  # singular values below this (relative to the largest) span the null space
ON_FAMILY = 1e-9  # FK residual (m, rad) of q0 + v against q0 for v to be a family direction
SCAN_POINTS = 360  # values of the free joint tried across its limits (1 degree apart over 2 pi)
BISECTIONS = 40  # halvings of the step between the in-limit member found and the preferred value
_TWO_PI = 2.0 * math.pi


def free_direction(robot, geometry, q0):
    """The direction v of a straight free family through q0 (max |v_i| = 1), or None.

    ``q0`` is a joint vector (list or array, shape (n,)) at a singular pose.

    The Puma 560 with q5 = 0: joints 4 and 6 turn about one line, so q4 + t, q6 - t is a straight
    family; at ``qn`` there is none:

    >>> import dhlab
    >>> puma = dhlab.load_robot("puma560")
    >>> free_direction(puma, puma.geometry, [0.1, 0.2, -0.3, 0.4, 0.0, 0.6]).tolist()
    [0.0, 0.0, 0.0, 1.0, 0.0, -1.0]
    >>> print(free_direction(puma, puma.geometry, puma.configurations["qn"]))
    None
    """
    from ..jacobian import TASK_ROWS, task_jacobian

    q0 = np.asarray(q0, dtype=float)
    J = task_jacobian(robot, q0, TASK_ROWS.get(geometry.controls, TASK_ROWS["pose"]))
    _, s, Vt = np.linalg.svd(J)  # full: rows of Vt beyond len(s) span the rest of the null space
    tol = NULL_SIGMA * max(float(s[0]), 1.0) if s.size else 0.0
    null = [Vt[k] for k in range(Vt.shape[0]) if k >= s.size or s[k] < tol]
    target = robot.fk(q0)
    for v in null:
        v = np.where(np.abs(v) < 1e-9, 0.0, v)
        if np.any(robot.is_prismatic & (v != 0.0)):
            continue  # a family along a prismatic joint is bounded by nothing we can wrap
        v = v / np.max(np.abs(v))
        err = geometry.residual(robot, q0 + v, target)
        if err["position"] < ON_FAMILY and err["orientation"] < ON_FAMILY:
            return v
    return None


def _wrap(x):
    return math.remainder(x, _TWO_PI)


def _feasible(q0, v, lo, hi, revolute, t_pref):
    """The t nearest t_pref with every joint of q0 + t v inside [lo, hi] (revolute joints
    modulo 2 pi), or None when no member of the family is inside the limits."""
    intervals = [(-math.inf, math.inf)]
    for qi, vi, lo_i, hi_i, rev in zip(q0, v, lo, hi, revolute):
        if vi == 0.0:
            continue
        shifts = range(-3, 4) if rev else (0,)
        mine = []
        for k in shifts:
            a, b = (lo_i - qi - _TWO_PI * k) / vi, (hi_i - qi - _TWO_PI * k) / vi
            mine.append((min(a, b), max(a, b)))
        intervals = [(max(a, c), min(b, d)) for a, b in intervals for c, d in mine if max(a, c) <= min(b, d)]
        if not intervals:
            return None
    best = None
    for a, b in intervals:
        t = min(max(t_pref, a), b)
        if best is None or abs(t - t_pref) < abs(best - t_pref):
            best = t
    return best


def serve(robot, geometry, values, offsets, near, limits, singular=""):
    """The member of the free family through ``values`` (full DH joint values) to return.

    Returns ``(values, singular)``: new full joint values (a list) and the flag's text saying
    which member was chosen; or the inputs unchanged when there is no straight family, or
    when no ``near`` is given and the representative is already inside the limits.
    ``offsets`` are the joint offsets (q = values - offsets).

    The member of that family nearest ``near`` = (0, 0, 0, 0.5, 0, 0), over all joints:
    q4 = 0.4 + t, q6 = 0.6 - t with t = 0.35; it reaches the same pose:

    >>> import dhlab
    >>> puma = dhlab.load_robot("puma560")
    >>> g = puma.geometry
    >>> values, flag = serve(puma, g, [0.1, 0.2, -0.3, 0.4, 0.0, 0.6], g.offsets, [0, 0, 0, 0.5, 0, 0], True, "wrist singular")
    >>> [round(v, 12) for v in values], flag
    ([0.1, 0.2, -0.3, 0.75, 0.0, 0.25], 'wrist singular; free family: the member nearest near (q4 = 0.75, q6 = 0.25) chosen')
    >>> bool(np.allclose(puma.fk(values), puma.fk([0.1, 0.2, -0.3, 0.4, 0.0, 0.6])))
    True
    """
    q0 = [v - off for v, off in zip(values, offsets)]
    revolute = [not p for p in robot.is_prismatic]
    lo, hi = robot.limits[:, 0].tolist(), robot.limits[:, 1].tolist()
    if near is None:
        inside = all(_in(qi, lo_i, hi_i, rev) for qi, lo_i, hi_i, rev in zip(q0, lo, hi, revolute))
        if not limits or inside:
            return values, singular
    v = free_direction(robot, geometry, q0)
    if v is None:
        return values, singular
    v = v.tolist()
    t, why = 0.0, "the representative"
    if near is not None:
        t = sum(vi * (_wrap(ni - qi) if rev else ni - qi) for vi, ni, qi, rev in zip(v, near, q0, revolute)) / sum(
            vi * vi for vi in v
        )
        why = "the member nearest near"
    if limits:
        t_in = _feasible(q0, v, lo, hi, revolute, t)
        if t_in is None:
            return values, singular
        if abs(t_in - t) > 1e-12:
            why = "the member inside the joint limits nearest " + ("near" if near is not None else "the representative")
        t = t_in
    out = [val + t * vi for val, vi in zip(values, v)]
    free = ", ".join(f"q{i + 1} = {_wrap(out[i] - offsets[i]):.6g}" for i, vi in enumerate(v) if vi != 0.0)
    text = _CHOSEN.sub("", singular or "singular")
    return out, f"{text}; free family: {why} ({free}) chosen"


_CHOSEN = re.compile(r";? ?\(?(theta\d+ = [-+0-9.e]+( rad)?|0) chosen\)?")


def _in(qi, lo, hi, revolute):
    """qi inside [lo, hi], for a revolute joint after some 2 pi shift."""
    if not revolute:
        return lo - 1e-12 <= qi <= hi + 1e-12
    k = math.ceil((lo - qi) / _TWO_PI - 1e-12)
    return qi + _TWO_PI * k <= hi + 1e-12


def _branch_key(branch):
    return tuple(sorted(branch.items()))


def curved_member(solve_at, free, offset, lo, hi, prefer, candidates, inside, prefer_name="the representative"):
    """Members of a curved free family inside the joint limits, in place of those outside.

    A curved family is solved in closed form at any value of its free joint: ``solve_at(x)``
    returns the class's candidates ``(values, branch, singular)`` with the free joint's DH
    value at ``x``. For every flagged candidate whose ``inside(values)`` is false, the free
    joint's q is scanned over ``[lo, hi]`` (at most a 2 pi window around ``prefer``, in
    :data:`SCAN_POINTS` steps); the in-limit member of the same branch nearest ``prefer`` is
    then refined by :data:`BISECTIONS` halvings towards ``prefer``. A member is only ever a
    closed-form solution (no iteration on the target); the scan only picks which one.

    Parameters
    ----------
    solve_at : callable
        ``x -> candidates``, x the free joint's full DH value (q + offset).
    free : int
        Index of the free joint (the class's ``FREE_JOINT``).
    offset, lo, hi : float
        Its joint offset and limits (q space).
    prefer : float
        The preferred q of the free joint: near's, else the representative's.
    candidates : list of (values, branch, singular)
        The class's candidates for the target.
    inside : callable
        ``values -> bool``: all joints of a candidate within the limits (after 2 pi shifts).
    prefer_name : str
        What ``prefer`` is, for the flag's text ("near" or "the representative").

    Returns
    -------
    list of (values, branch, singular)
        ``candidates`` with each out-of-limit flagged member replaced by the in-limit member
        of its branch, when one exists (its flag says so), else left as it was.

    Examples
    --------
    A UR5 at its wrist singularity (theta5 = 0) with joint 6 limited to [1, 1.5] rad: the
    representative is outside, and ``robot.ik`` returns the in-limit member.

    >>> import dhlab
    >>> ur5 = dhlab.load_robot("ur5")
    >>> q = np.array([0.3, -1.2, 1.4, -0.4, 0.0, 1.2])
    >>> lim = ur5.limits.copy(); lim[5] = (1.0, 1.5)
    >>> arm = ur5.replace(limits=lim)
    >>> sols = arm.ik(arm.fk(q))
    >>> len(sols) > 0 and all(arm.within_limits(s.q) for s in sols)
    True
    """
    todo = {_branch_key(b) for v, b, s in candidates if s and not inside(v)}
    if not todo:
        return candidates
    a, b = max(lo, prefer - math.pi), min(hi, prefer + math.pi)
    if a > b:  # prefer lies more than pi outside the limits: the first 2 pi of the range
        a, b = lo, min(hi, lo + _TWO_PI)
    n = SCAN_POINTS
    xs = [a + (b - a) * k / n for k in range(n + 1)] if b > a else [a]
    xs.sort(key=lambda x: abs(x - prefer))

    def members(x):
        return {_branch_key(br): (v, br, s) for v, br, s in solve_at(x + offset) if s and inside(v)}

    found = {}  # branch -> (x, member)
    for x in xs:
        for key, member in members(x).items():
            if key in todo and key not in found:
                found[key] = (x, member)
        if len(found) == len(todo):
            break
    step = (b - a) / n if b > a else 0.0
    for key, (x, member) in list(found.items()):
        # one grid step towards prefer (tried before x, nearest first): no in-limit member there
        out = prefer if abs(prefer - x) < step else x + math.copysign(step, prefer - x)
        for _ in range(BISECTIONS if step else 0):  # x in, out not: halve towards prefer
            mid = 0.5 * (x + out)
            got = members(mid).get(key)
            if got is None:
                out = mid
            else:
                x, member = mid, got
        found[key] = (x, member)
    result = []
    for v, br, s in candidates:
        key = _branch_key(br)
        if s and key in found and not inside(v):
            x, (values, branch, flag) = found[key]
            text = _CHOSEN.sub("", flag or "singular")
            why = f"the member inside the joint limits nearest {prefer_name} (q{free + 1} = {x:.6g}) chosen"
            result.append((values, branch, f"{text}; free family: {why}"))
        else:
            result.append((v, br, s))
    return result

"""``robot.ik``: normalise the target, call the class's closed form, then offsets, limits,
duplicates and ordering.

Steps (the same for every class):

1. Parse the target (:func:`dhlab.ik.target.parse_target`) and fold base and tool out:
   :math:`T_{chain} = B^{-1} T E^{-1}`.
2. The class's ``solve`` returns full DH joint values (theta for revolute joints, d for
   prismatic ones) with branch labels.
3. Subtract the joint offsets, wrap revolute angles to (-pi, pi], and with ``limits=True``
   shift them by ±2 pi where that brings them inside the limits; drop the rest and say why.
4. Remove duplicates (they appear at singular poses, where branches coincide).
5. With ``near=q0``, order by joint distance to q0 (and choose the 2 pi shift nearest q0).
"""

from __future__ import annotations

import math

import numpy as np

from .solutions import IKBatch, IKSolution, IKSolutions, NoClosedForm
from .target import parse_target

__all__ = ["solve", "solve_batch"]

TWO_PI = 2.0 * math.pi
DUP_TOL = 1e-9


def _geometry(robot):
    geo = robot.geometry
    if geo.name == "none":
        raise NoClosedForm(f"{robot.name}: no closed-form IK class matches this DH table:\n  - "
                           + "\n  - ".join(geo.reasons), geo.reasons)
    return geo


def _joint_table(robot):
    """Per joint (offset, is_revolute, lo, hi) as plain floats, cached on the robot."""
    tab = robot.__dict__.get("_ik_joint_table")
    if tab is None:
        geo = robot.geometry
        tab = [(off, not pr, float(lo), float(hi))
               for off, pr, (lo, hi) in zip(geo.offsets, robot._prismatic, robot.limits.tolist())]
        robot.__dict__["_ik_joint_table"] = tab
    return tab


def _to_q(values, table, limits, near):
    """Joint values -> q (a list), or (None, index of the first joint out of limits)."""
    q = [math.remainder(v - off, TWO_PI) if rev else v - off for v, (off, rev, lo, hi) in zip(values, table)]
    if near is None and (not limits or all(lo <= v <= hi for v, (_, _, lo, hi) in zip(q, table))):
        return q, -1
    for i, (off, rev, lo, hi) in enumerate(table):
        v = q[i]
        if rev:
            if near is not None:
                v += TWO_PI * round((near[i] - v) / TWO_PI)
            if limits:
                if v < lo:
                    v += TWO_PI * math.ceil((lo - v) / TWO_PI - 1e-12)
                elif v > hi:
                    v -= TWO_PI * math.ceil((v - hi) / TWO_PI - 1e-12)
        if limits and (v < lo - 1e-12 or v > hi + 1e-12):
            return None, i
        q[i] = v
    return q, -1


def _same(q1, q2):
    for a, b in zip(q1, q2):
        d = abs(a - b)
        if d > DUP_TOL and abs(d - TWO_PI) > DUP_TOL:
            return False
    return True


def _fast_pose(target):
    """A float (4, 4) ndarray target checked in pure Python (the hot path); None if not that."""
    if type(target) is not np.ndarray or target.shape != (4, 4):
        return None
    rows = target.tolist()
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), last = rows
    if not all(map(math.isfinite, (r11, r12, r13, px, r21, r22, r23, py, r31, r32, r33, pz))):
        return None
    if last != [0.0, 0.0, 0.0, 1.0]:
        return None
    # columns orthonormal and right-handed (x cross y = z)
    if (abs(r11 * r11 + r21 * r21 + r31 * r31 - 1.0) > 1e-6 or abs(r12 * r12 + r22 * r22 + r32 * r32 - 1.0) > 1e-6
            or abs(r11 * r12 + r21 * r22 + r31 * r32) > 1e-6
            or abs(r21 * r32 - r31 * r22 - r13) > 1e-6 or abs(r31 * r12 - r11 * r32 - r23) > 1e-6
            or abs(r11 * r22 - r21 * r12 - r33) > 1e-6):
        return None
    return target if target.dtype == np.float64 else target.astype(float)


def solve(robot, target=None, *, position=None, orientation=None, rpy=None, zyz=None, quat=None,
          coords="cartesian", limits=True, near=None):
    """All closed-form IK solutions of ``robot`` for a target.

    Parameters
    ----------
    target : array-like, shape (4, 4), optional
        The end-effector (tool) pose. For robots with fewer than 6 joints only the part the
        class controls is used (``robot.geometry.controls``); the residual of the rest is in
        each solution's ``.error``.
    position : array-like, shape (3,), optional
        Instead of ``target``: the tool position in ``coords`` ("cartesian", "cylindrical"
        (rho, phi, z) or "spherical" (r, theta, phi)), with an optional ``orientation``
        (3x3), ``rpy``, ``zyz`` or ``quat``. An orientation given this way must be reached:
        if the robot cannot, the result is empty and ``.reason`` says why.
    limits : bool
        Keep only solutions inside the joint limits (default), after shifting revolute
        angles by ±2 pi where that helps. ``False`` returns every solution of the equations.
    near : array-like, shape (n,), optional
        Order solutions by joint distance to this q; ``.best`` is the nearest.

    Returns
    -------
    IKSolutions

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> sols = arm.ik(position=[1, 1, 0])
    >>> sorted(s.branch["elbow"] for s in sols)
    ['down', 'up']
    """
    geo = robot.__dict__.get("geometry") or _geometry(robot)
    if geo.module is None:
        _geometry(robot)
    T = _fast_pose(target) if position is None else None
    if T is not None:
        orientation_given = True
    else:
        T, orientation_given = parse_target(target, position, orientation, rpy, zyz, quat, coords)
    if near is not None:
        near = robot.check_q(near, name="near").tolist()
    Tc = T
    if geo.base_inv is not None:
        Tc = geo.base_inv @ Tc
    if geo.tool_inv is not None:
        if geo.controls != "pose" and target is None and not orientation_given \
                and np.any(geo.tool[:3, 3] != 0.0):
            raise ValueError(f"{robot.name}: its tool has an offset {geo.tool[:3, 3].tolist()} m, so the tool "
                             "position depends on the orientation; give a full 4x4 target pose")
        Tc = Tc @ geo.tool_inv
    candidates, reason = geo.module.solve(geo.consts, Tc)
    table = robot.__dict__.get("_ik_joint_table") or _joint_table(robot)
    sols, out_of_limits = [], []
    check_dups = False
    for values, branch, singular in candidates:
        q, bad = _to_q(values, table, limits, near)
        if q is None:
            out_of_limits.append(bad)
            continue
        check_dups = check_dups or singular is not None
        sols.append(IKSolution(q, branch, singular, None))
    if check_dups:
        kept = []
        for s in sols:
            twin = next((k for k in kept if _same(s._q, k._q)), None)
            if twin is None:
                kept.append(s)
            elif s.singular and not twin.singular:
                twin.singular = s.singular
        sols = kept
    result = IKSolutions(robot, T, sols, None, geo)
    for s in sols:
        s._owner = result
    if orientation_given and geo.controls != "pose" and target is None and sols:
        result = _keep_reached_orientation(robot, geo, result)
    if near is not None and len(result) > 1:
        result._solutions.sort(key=lambda s: sum((a - b) ** 2 for a, b in zip(s._q, near)))
    if not result._solutions:
        result.reason = result.reason or reason or _limits_reason(len(candidates), out_of_limits, robot)
    return result


def _limits_reason(count, bad_joints, robot):
    if not bad_joints:
        return "no solution"
    joints = sorted(set(bad_joints))
    what = "solution violates" if count == 1 else f"all {count} solutions violate"
    if len(joints) == 1:
        j = joints[0]
        lo, hi = robot.limits[j]
        unit = "m" if robot.is_prismatic[j] else "deg"
        if unit == "deg":
            lo, hi = math.degrees(lo), math.degrees(hi)
        return f"{what if count > 1 else 'the only ' + what} the limits of joint {j + 1} ([{lo:.4g}, {hi:.4g}] {unit})"
    per = ", ".join(f"joint {j + 1}: {bad_joints.count(j)}" for j in joints)
    return f"{what} joint limits ({per})"


def _keep_reached_orientation(robot, geo, result):
    """For reduced-DOF classes: an orientation asked for explicitly must be reached."""
    from ..transforms import rotation_error

    errs = [float(rotation_error(robot.fk(s.q)[:3, :3], result.target[:3, :3])) for s in result]
    kept = [s for s, e in zip(result, errs) if e < 1e-9]
    if not kept:
        result.reason = (f"{robot.name} ({geo.name}) controls {geo.controls} only; the requested orientation "
                         f"is not reachable: the nearest reachable one differs by {math.degrees(min(errs)):.3g}°")
        result.notes.append("orientation not reachable")
    result._solutions = kept
    return result


def solve_batch(robot, T, *, limits=True):
    """Vectorised IK for T of shape (N, 4, 4).

    Returns an :class:`IKBatch` with ``q`` of shape (N, m, n) (NaN where a branch does not
    exist or, with ``limits=True``, violates the limits) and ``valid`` of shape (N, m).
    Agrees with :func:`solve` pose by pose. Targets are not checked for rigidity.
    """
    geo = _geometry(robot)
    T = np.asarray(T, dtype=float)
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ValueError(f"ik_batch takes targets of shape (N, 4, 4), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError("ik_batch: the targets contain NaN or inf")
    if geo.base_inv is not None:
        T = geo.base_inv @ T
    if geo.tool_inv is not None:
        T = T @ geo.tool_inv
    values, valid, branches = geo.module.solve_batch(geo.consts, T)
    offsets = np.asarray(geo.offsets)
    rev = ~robot.is_prismatic
    q = values - offsets
    q[..., rev] = np.remainder(q[..., rev] + math.pi, TWO_PI) - math.pi
    q[..., rev] = np.where(q[..., rev] == -math.pi, math.pi, q[..., rev])
    valid = valid & np.all(np.isfinite(q), axis=-1)
    if limits:
        lo, hi = robot.limits[:, 0], robot.limits[:, 1]
        qr = q[..., rev]
        lo_r, hi_r = lo[rev], hi[rev]
        qr = np.where(qr < lo_r, qr + TWO_PI * np.ceil((lo_r - qr) / TWO_PI), qr)
        qr = np.where(qr > hi_r, qr - TWO_PI * np.ceil((qr - hi_r) / TWO_PI), qr)
        q[..., rev] = qr
        inside = np.all((q >= lo - 1e-12) & (q <= hi + 1e-12), axis=-1)
        valid = valid & inside
    m = q.shape[1]
    for j in range(1, m):  # duplicates (branches that coincide at singular poses), as in solve()
        for k in range(j):
            d = np.abs(q[:, j] - q[:, k])
            d[..., rev] = np.minimum(d[..., rev], np.abs(d[..., rev] - TWO_PI))
            valid[:, j] &= ~(valid[:, k] & np.all(d <= DUP_TOL, axis=-1))
    q[~valid] = np.nan
    return IKBatch(q, valid, branches)

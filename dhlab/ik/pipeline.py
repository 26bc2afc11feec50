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

At a singular pose with a free family (:mod:`dhlab.ik.family`), step 2's representative is
replaced by the member nearest ``near`` and, with ``limits=True``, by an in-limit member
when the representative is outside the limits.
"""

from __future__ import annotations

import functools
import math
from math import remainder
from operator import le

import numpy as np

from ..transforms import check_real
from .batching import BLOCK
from .family import curved_member, serve
from .geometry import CONTROLS_IN_WORDS
from .solutions import IKBatch, IKSolutions, NoClosedForm
from .target import MAX_LENGTH, check_targets, parse_target

__all__ = ["solve", "solve_batch"]

PI = math.pi
TWO_PI = 2.0 * math.pi
DUP_TOL = 1e-9


def _geometry(robot):
    geo = robot.geometry
    if geo.name == "none":
        raise NoClosedForm(
            f"{robot.name}: no closed-form IK class matches this DH table:\n  - " + "\n  - ".join(geo.reasons),
            geo.reasons,
        )
    return geo


class JointTable:
    """Per-robot constants of step 3 as plain floats (built once, held by the robot's
    :class:`~dhlab.ik.classify.Geometry` as ``geometry.joint_table``).

    ``plain``: all joints revolute with zero offsets, so step 3 is just the wrap
    :math:`q_i = \\operatorname{remainder}(\\theta_i, 2\\pi)`. ``shifts[i]``: a ±2 pi shift can
    change whether joint i is inside its limits. It cannot when the limits hold all of
    [-pi, pi] (a wrapped angle is always inside) or lie strictly inside (-pi, pi) (a shifted
    angle is always outside), and then step 3 only compares.

    >>> import math
    >>> t = JointTable([0.0, 0.1], [False, True], [(-math.pi, math.pi), (0.0, 0.5)])
    >>> t.plain, t.rev, t.shifts, t.checked
    (False, (True, False), (False, False), ((1, -1e-12, 0.500000000001),))
    >>> JointTable([0.0, 0.0], [False, False], [(-math.pi, math.pi), (-3.0, 3.0)]).plain
    True
    """

    __slots__ = (
        "off",
        "rev",
        "lo",
        "hi",
        "lo_tol",
        "hi_tol",
        "plain",
        "two_pis",
        "shifts",
        "any_shift",
        "joints",
        "checked",
        "batch_checked",
    )

    def __init__(self, offsets, prismatic, limits):
        self.off = tuple(float(v) for v in offsets)
        self.rev = tuple(not pr for pr in prismatic)
        self.lo = tuple(float(lo) for lo, _ in limits)
        self.hi = tuple(float(hi) for _, hi in limits)
        self.plain = all(self.rev) and not any(self.off)
        self.two_pis = (TWO_PI,) * len(self.off)
        margin = 1e-9
        # a +-2 pi shift can bring a wrapped angle into the limits only when they reach beyond
        # [-pi, pi] on one side and do not hold all of it (limits of exactly +-pi need none)
        self.shifts = tuple(
            rev
            and (lo < -math.pi - margin or hi > math.pi + margin)
            and not (lo <= -math.pi - margin and hi >= math.pi + margin)
            for rev, lo, hi in zip(self.rev, self.lo, self.hi)
        )
        self.any_shift = any(self.shifts)
        self.lo_tol = tuple(lo - 1e-12 for lo in self.lo)
        self.hi_tol = tuple(hi + 1e-12 for hi in self.hi)
        self.joints = tuple(zip(range(len(self.off)), self.rev, self.shifts, self.lo, self.hi))
        # (i, lo - 1e-12, hi + 1e-12) of the joints a value can leave: every prismatic joint, and
        # the revolute joints whose limits do not hold all of [-pi, pi] (a wrapped angle is inside)
        self.checked = tuple(
            (i, lo, hi)
            for i, rev, lo, hi in zip(range(len(self.off)), self.rev, self.lo_tol, self.hi_tol)
            if not (rev and lo <= -math.pi and hi >= math.pi)
        )
        # the joints ik_batch compares with the limits: all but the revolute ones whose limits hold
        # [-pi, pi] with a margin (the batch wrap may leave an angle an ulp beyond ±pi)
        self.batch_checked = tuple(
            i
            for i, rev, lo, hi in zip(range(len(self.off)), self.rev, self.lo, self.hi)
            if not (rev and lo <= -math.pi - margin and hi >= math.pi + margin)
        )


def _to_q(values, table, limits, near):
    """Joint values -> q (a list), or (None, index of the first joint out of limits)."""
    if table.plain:  # q_i = remainder(theta_i, 2 pi): all revolute, no offsets; = theta_i for |theta_i| <= pi
        q = list(map(math.remainder, values, table.two_pis))
    else:
        q = [math.remainder(v - off, TWO_PI) if rev else v - off for v, off, rev in zip(values, table.off, table.rev)]
    if near is None:
        if not limits:
            return q, -1
        if not table.any_shift:  # compare only (see JointTable), the joints a value can leave
            for i, lo, hi in table.checked:
                if not lo <= q[i] <= hi:
                    return None, i
            return q, -1
        if all(map(le, table.lo, q)) and all(map(le, q, table.hi)):
            return q, -1
    for i, rev, shifts, lo, hi in table.joints:
        v = q[i]
        if rev:
            if near is not None:
                v += TWO_PI * round((near[i] - v) / TWO_PI)
            if limits and (shifts or near is not None) and not lo <= v <= hi:
                v = _shift_into(v, lo, hi)
        if limits and (v < lo - 1e-12 or v > hi + 1e-12):
            return None, i
        q[i] = v
    return q, -1


def _shift_into(v, lo, hi):
    """The angle v (outside [lo, hi]) moved by whole turns to the first value at or past the
    nearer limit: :math:`v + 2\\pi \\lceil (lo - v)/2\\pi - 10^{-12} \\rceil` below, the mirror above."""
    if v < lo:
        return v + TWO_PI * math.ceil((lo - v) / TWO_PI - 1e-12)
    return v - TWO_PI * math.ceil((v - hi) / TWO_PI - 1e-12)


def _remove_duplicates(rows):
    """Step 4: rows (q, branch, singular) without the later twins (:func:`_same`) of earlier ones."""
    kept = []
    for row in rows:
        k = next((k for k, other in enumerate(kept) if _same(row[0], other[0])), None)
        if k is None:
            kept.append(row)
        elif row[2] and not kept[k][2]:
            kept[k] = (kept[k][0], kept[k][1], row[2])  # the twin inherits the singular flag
    return kept


def _same(q1, q2):
    for a, b in zip(q1, q2):
        d = abs(a - b)
        if d > DUP_TOL and abs(d - TWO_PI) > DUP_TOL:
            return False
    return True


def _fast_rows(target):
    """The rows (``target.tolist()``) of a rigid (4, 4) ndarray target, checked in pure Python
    (the hot path); None if it is not that (then :func:`dhlab.ik.target.parse_target` decides)."""
    if type(target) is not np.ndarray or target.shape != (4, 4):
        return None
    rows = target.tolist()
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), last = rows
    # a NaN or inf anywhere makes the sum NaN or inf (a finite sum that overflows only sends the
    # target to the general path, which checks it again)
    if not math.isfinite(r11 + r12 + r13 + px + r21 + r22 + r23 + py + r31 + r32 + r33 + pz):
        return None
    if last != _LAST_ROW or abs(px) + abs(py) + abs(pz) > MAX_LENGTH:
        return None
    # columns orthonormal and right-handed (x cross y = z), each within 1e-6 (NaN fails)
    if not (
        -1e-6 <= r11 * r11 + r21 * r21 + r31 * r31 - 1.0 <= 1e-6
        and -1e-6 <= r12 * r12 + r22 * r22 + r32 * r32 - 1.0 <= 1e-6
        and -1e-6 <= r11 * r12 + r21 * r22 + r31 * r32 <= 1e-6
        and -1e-6 <= r21 * r32 - r31 * r22 - r13 <= 1e-6
        and -1e-6 <= r31 * r12 - r11 * r32 - r23 <= 1e-6
        and -1e-6 <= r11 * r22 - r21 * r12 - r33 <= 1e-6
    ):
        return None
    return rows


_LAST_ROW = [0.0, 0.0, 0.0, 1.0]
_FLOAT64 = np.dtype(np.float64)  # the dtype object of every native float64 array


def _fast_pose(target):
    """A float (4, 4) ndarray target checked in pure Python (the hot path); None if not that."""
    if type(target) is not np.ndarray or target.dtype.kind != "f" or _fast_rows(target) is None:
        return None
    return target if target.dtype == np.float64 else target.astype(float)


class FastPath:
    """What the fast path of :func:`solve` needs (built once, held by the robot's
    :class:`~dhlab.ik.classify.Geometry` as ``geometry.fast_path``).

    It applies to a robot whose class solver takes the target's rows
    (``solve_rows(consts, rows, wrap)``, see :func:`dhlab.ik.elbow_wrist.solve_rows`), for a
    float64 (4, 4) target with ``limits=True`` and no ``near``, and does steps 1-3 with
    everything that depends only on the robot computed here once:

    * step 1 with the robot's ``base_inv`` and ``tool_inv`` (the same products as :func:`solve`);
    * step 3 for a table without joint offsets by the solver itself (``wrap=True``: each
      revolute :math:`q_i = \\operatorname{remainder}(\\theta_i, 2\\pi)`, each prismatic
      :math:`q_i = d_i`), and with offsets too by a solver that takes them
      (``ROWS_TAKE_OFFSETS``), else by :func:`_to_q`'s formula;
      then the comparison with the limits of the joints a value can leave (``checked``, see
      :class:`JointTable`), and the ±2 pi shift only for a value outside them whose joint can
      shift back in (``shift``).

    A target whose candidates include a singular one (a free family to serve, duplicates to
    merge) goes to the general path of :func:`solve`, which handles those.

    >>> import dhlab
    >>> fast = dhlab.load_robot("puma560").geometry.fast_path
    >>> type(fast).__name__, fast.solve_rows.__module__
    ('FastPath', 'dhlab.ik.elbow_wrist')
    """

    __slots__ = ("geo", "solve_rows", "consts", "wrap", "convert", "checked", "shift", "base_inv", "tool_inv")

    def __init__(self, geo, table):
        self.geo = geo
        self.solve_rows = geo.module.solve_rows
        self.consts = geo.consts
        self.wrap = not any(table.off) or getattr(geo.module, "ROWS_TAKE_OFFSETS", False)
        if any(table.off) and self.wrap:  # the solver subtracts the offsets itself
            self.solve_rows = functools.partial(geo.module.solve_rows, offsets=table.off)
        self.convert = None if self.wrap else tuple(zip(table.off, table.rev))
        self.checked = table.checked
        # joint i -> (lo, hi) when a 2 pi shift may bring its value inside the limits, else None
        self.shift = tuple((lo, hi) if sh else None for sh, lo, hi in zip(table.shifts, table.lo, table.hi))
        self.base_inv = geo.base_inv
        self.tool_inv = geo.tool_inv


def fast_path(geo):
    """The :class:`FastPath` of a geometry, or False when it does not apply.

    Every class with a ``solve_rows`` qualifies (the Puma 560, the Stanford arm); the
    planar 2R has none:

    >>> import dhlab
    >>> [bool(fast_path(dhlab.load_robot(n).geometry)) for n in ("puma560", "stanford_arm", "planar_2r")]
    [True, True, False]
    """
    usable = geo.name != "none" and geo.module is not None and hasattr(geo.module, "solve_rows")
    return FastPath(geo, geo.joint_table) if usable else False


def _solve_fast(robot, fast, target, rows):
    """:func:`solve` for the common case (see :class:`FastPath`), or None for a target with a
    singular candidate (then the general path decides). Steps 1-3 as :func:`solve` does them
    (the same products, the same wrap, the same comparisons and 2 pi shifts as
    :func:`_to_q`), so the same results; a value inside
    :math:`[lo_i - 10^{-12}, hi_i + 10^{-12}]` is kept as it is, which is what the shift
    rule gives there too."""
    if fast.base_inv is not None or fast.tool_inv is not None:  # step 1 as solve() does it
        Tc = target if fast.base_inv is None else fast.base_inv.dot(target)
        if fast.tool_inv is not None:
            Tc = Tc.dot(fast.tool_inv)
        rows = Tc.tolist()
    candidates, reason = fast.solve_rows(fast.consts, rows, fast.wrap)
    checked, convert = fast.checked, fast.convert
    kept, out_of_limits = [], []
    for q, branch, singular in candidates:
        if singular is not None:
            return None  # a free family or twins: the general path serves and merges them
        if convert is not None:  # _to_q's formula
            q = [remainder(v - off, TWO_PI) if rev else v - off for v, (off, rev) in zip(q, convert)]
        for i, lo, hi in checked:  # _to_q's comparison, inlined (the hot path)
            v = q[i]
            if lo <= v <= hi:
                continue
            window = fast.shift[i]
            if window is not None:  # _to_q's 2 pi shift
                lo_i, hi_i = window
                if not lo_i <= v <= hi_i:
                    v = _shift_into(v, lo_i, hi_i)
                if lo <= v <= hi:
                    if type(q) is not list:
                        q = list(q)
                    q[i] = v
                    continue
            out_of_limits.append(i)
            break
        else:
            kept.append((q, branch, None))
    result = IKSolutions._from_rows(robot, target, kept, fast.geo)
    if not kept:
        result.reason = reason or _limits_reason(len(candidates), out_of_limits, robot)
    return result


def solve(
    robot,
    target=None,
    *,
    position=None,
    orientation=None,
    rpy=None,
    zyz=None,
    quat=None,
    coords="cartesian",
    limits=True,
    near=None,
):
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
    geo = robot.geometry
    if position is None and near is None and limits is True:
        fast = geo.fast_path
        if fast and type(target) is np.ndarray and target.dtype is _FLOAT64:
            rows = _fast_rows(target)
            if rows is not None:
                result = _solve_fast(robot, fast, target, rows)
                if result is not None:
                    return result
    if geo.module is None:
        _geometry(robot)
    T = _fast_pose(target) if position is None else None
    if T is not None:
        orientation_given = True
    else:
        T, orientation_given = parse_target(target, position, orientation, rpy, zyz, quat, coords)
    if near is not None:
        near = robot.check_q(near, name="near").tolist()
    Tc = T  # (ndarray.dot: the same BLAS product as @, at less overhead for a 4x4)
    if geo.base_inv is not None:
        Tc = geo.base_inv.dot(Tc)
    if geo.tool_inv is not None:
        if geo.controls != "pose" and target is None and not orientation_given and np.any(geo.tool[:3, 3] != 0.0):
            raise ValueError(
                f"{robot.name}: its tool has an offset {geo.tool[:3, 3].tolist()} m, so the tool "
                "position depends on the orientation; give a full 4x4 target pose"
            )
        Tc = Tc.dot(geo.tool_inv)
    candidates, reason = geo.module.solve(geo.consts, Tc)
    if near is not None and getattr(geo.module, "SERVES_NEAR", False) and any(c[2] for c in candidates):
        candidates = _near_members(geo, Tc, near, candidates)
    if limits and getattr(geo.module, "FREE_JOINT", None) is not None and any(c[2] for c in candidates):
        candidates = _curved_members(geo, Tc, near, candidates)
    table = geo.joint_table
    rows, out_of_limits = [], []
    check_dups = False
    for values, branch, singular in candidates:
        if singular is not None and (limits or near is not None):  # the member of a free family to return
            values, singular = serve(robot, geo, values, geo.offsets, near, limits, singular)
        q, bad = _to_q(values, table, limits, near)
        if q is None:
            out_of_limits.append(bad)
            continue
        if singular is not None:
            check_dups = True
        rows.append((q, branch, singular))
    if check_dups:
        rows = _remove_duplicates(rows)
    result = IKSolutions._from_rows(robot, T, rows, geo)
    if orientation_given and geo.controls != "pose" and target is None and rows:
        result = _keep_reached_orientation(robot, geo, result)
    if near is not None and len(result) > 1:
        result._solutions.sort(key=lambda s: sum((a - b) ** 2 for a, b in zip(s._q, near)))
    if not result:
        result.reason = result.reason or reason or _limits_reason(len(candidates), out_of_limits, robot)
    if target is None and not orientation_given:
        result.position_only = True
        if geo.controls in ORIENTING:
            result.notes.append(position_only_note(geo.controls))
    return result


#: Classes that control an orientation besides the position: a position-only target chooses one for them.
ORIENTING = {
    "pose": "the identity (the tool frame along the base axes)",
    "xy-phi": "phi = 0 (the last link along x0)",
    "xyz-yaw": "yaw = 0 (the tool's x axis along x0)",
}


def position_only_note(controls):
    """The sentence of a position-only target for a class that also controls an orientation.

    >>> position_only_note("xy-phi")
    'position only: the orientation was taken as phi = 0 (the last link along x0); pass rpy= (or a 4x4 target) to choose another'
    """
    return f"position only: the orientation was taken as {ORIENTING[controls]}; pass rpy= (or a 4x4 target) to choose another"


def _near_members(geo, Tc, near, candidates):
    """A class with a curved free family (``SERVES_NEAR``, the UR wrist) solved again with
    ``near``: its flagged candidates replaced by the near members of the same branch, where
    those exist (the free joint at near's value may put the rest out of reach)."""
    served, _ = geo.module.solve(geo.consts, Tc, near=[v + off for v, off in zip(near, geo.offsets)])
    by_branch = {tuple(sorted(b.items())): (v, b, s) for v, b, s in served if s}
    return [by_branch.get(tuple(sorted(b.items())), (v, b, s)) if s else (v, b, s) for v, b, s in candidates]


def _curved_members(geo, Tc, near, candidates):
    """With ``limits=True``: the flagged members of a curved free family (the class's
    ``FREE_JOINT`` free, its flag containing ``FREE_FLAG``) that are outside the limits,
    replaced by the in-limit members nearest near's free joint, else the representative's
    (:func:`dhlab.ik.family.curved_member`)."""
    module, table = geo.module, geo.joint_table
    j, flag = module.FREE_JOINT, module.FREE_FLAG
    curved = [c for c in candidates if c[2] and flag in c[2]]
    if not curved:
        return candidates
    off = table.off
    template = list(curved[0][0]) if near is None else [v + o for v, o in zip(near, off)]
    if near is not None:
        prefer, name = near[j], "near"
    else:
        prefer, name = curved[0][0][j] - off[j], "the representative"
        if table.rev[j]:
            prefer = math.remainder(prefer, TWO_PI)

    def solve_at(x):
        values = list(template)
        values[j] = x
        return module.solve(geo.consts, Tc, near=values)[0]

    def inside(values):
        return _to_q(values, table, True, near)[0] is not None

    lo, hi = table.lo[j], table.hi[j]
    served = curved_member(solve_at, j, off[j], lo, hi, prefer, curved, inside, name)
    swap = {id(c): s for c, s in zip(curved, served)}
    return [swap.get(id(c), c) for c in candidates]


def _limits_reason(count, bad_joints, robot):
    if not bad_joints:
        return "no solution"
    joints = sorted(set(bad_joints))
    what = "solution violates" if count == 1 else f"all {count} solutions violate"

    def limits_of(j):
        lo, hi = robot.limits[j]
        unit = "m" if robot.is_prismatic[j] else "deg"
        if unit == "deg":
            lo, hi = math.degrees(lo), math.degrees(hi)
        return f"joint {j + 1} ([{lo:.4g}, {hi:.4g}] {unit})"

    if len(joints) == 1:
        return f"{what if count > 1 else 'the only ' + what} the limits of {limits_of(joints[0])}"
    per = "; ".join(
        f"{bad_joints.count(j)} {'violates' if bad_joints.count(j) == 1 else 'violate'} the limits of {limits_of(j)}"
        for j in joints
    )
    return f"{what} joint limits: {per}"


def _keep_reached_orientation(robot, geo, result):
    """For reduced-DOF classes: an orientation asked for explicitly must be reached."""
    from ..transforms import rotation_error

    errs = [float(rotation_error(robot.fk(s.q)[:3, :3], result.target[:3, :3])) for s in result]
    kept = [s for s, e in zip(result, errs) if e < 1e-9]
    if not kept:
        result.reason = (
            f"{robot.name} ({geo.name}) controls {CONTROLS_IN_WORDS.get(geo.controls, geo.controls)} only; "
            "the requested orientation "
            f"is not reachable: the nearest reachable one differs by {math.degrees(min(errs)):.3g}°"
        )
        result.notes.append("orientation not reachable")
    result._solutions = kept
    return result


def solve_batch(robot, T, *, limits=True):
    """Vectorised IK for T of shape (N, 4, 4).

    Returns an :class:`IKBatch` with ``q`` of shape (N, m, n) (NaN where a branch does not
    exist or, with ``limits=True``, violates the limits) and ``valid`` of shape (N, m).
    Agrees with :func:`solve` pose by pose, at singular poses too: there (the few poses where
    the class solver returns fewer branches than its count, or those its optional
    ``solve_batch_marked`` marks) the pose is taken from :func:`solve`, and ``singular``
    (N, m) marks its flagged solutions.

    The targets are checked as :func:`solve` checks one (:func:`dhlab.ik.target.check_targets`):
    real numbers (not bool, complex or strings), finite, rigid (orthonormal right-handed rotation
    part within 1e-6, last row [0, 0, 0, 1]) and within 1e150 m. One bad pose is a ValueError
    that names it by index and says why, before any pose is solved: no result is marked valid
    for a pose that is not a rigid transform. Filter such poses out first (or build them with
    :func:`dhlab.transforms.pose`).

    The poses are solved in blocks of :data:`BLOCK`; steps 2-4 of :func:`solve` run in place
    on each block (no Python loop over poses).

    A regular pose (8 solutions) and the Puma's ``qz`` (the wrist singular: taken from :func:`solve`,
    flagged):

    >>> import numpy as np, dhlab
    >>> puma = dhlab.load_robot("puma560")
    >>> Q = np.array([[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], puma.configurations["qz"]])
    >>> T = np.stack([puma.fk(q) for q in Q])
    >>> batch = solve_batch(puma, T, limits=False)
    >>> batch.q.shape, batch.count.tolist(), batch.singular.any(axis=1).tolist()
    ((2, 8, 6), [8, 7], [False, True])
    >>> all(np.allclose(puma.fk(q), T[i], atol=1e-9) for i in range(2) for q in batch.q[i][batch.valid[i]])
    True
    """
    geo = _geometry(robot)
    T = check_real(T, "ik_batch targets")
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ValueError(f"ik_batch takes targets of shape (N, 4, 4), got {T.shape}")
    table = geo.joint_table
    N = T.shape[0]
    q = valid = branches = None
    fewer = []  # poses that may be singular
    for start in range(0, max(N, 1), BLOCK):
        Tb = _chain_targets(geo, check_targets(T[start : start + BLOCK], start, N))
        marked = getattr(geo.module, "solve_batch_marked", None)
        if marked is not None:  # the class marks its singular poses (others may lack a branch out of reach)
            values, ok, branches, singular_poses = marked(geo.consts, Tb)
            fewer.append(start + np.flatnonzero(singular_poses))
        else:
            values, ok, branches = geo.module.solve_batch(geo.consts, Tb)
            count = ok.sum(axis=1)
            # every singular pose drops a branch in the class solver (twins, a flagged representative)
            fewer.append(start + np.flatnonzero((count > 0) & (count < geo.count)))
        if q is None:
            q = np.empty((N,) + values.shape[1:])
            valid = np.empty((N, values.shape[1]), dtype=bool)
        _to_q_batch(values, ok, table, limits)
        block = q[start : start + len(Tb)]
        block[...] = values
        block.reshape(-1, block.shape[-1])[np.flatnonzero(~ok.ravel())] = np.nan  # where not valid (rows of n)
        valid[start : start + len(Tb)] = ok
    singular = np.zeros(valid.shape if valid is not None else (0, 0), dtype=bool)
    for i in np.concatenate(fewer).tolist() if fewer else ():
        _from_solve(robot, T[i], limits, q[i], valid[i], singular[i], branches)
    return IKBatch(q, valid, branches, singular)


def _chain_targets(geo, T):
    """Step 1 on a block T (N, 4, 4): :math:`B^{-1} T E^{-1}` as one matrix product per factor
    over the whole block (a (4, 4N) and a (4N, 4) BLAS product), the sums of :func:`solve`'s
    ``base_inv @ T @ tool_inv``."""
    if geo.base_inv is not None:
        T = np.tensordot(T, geo.base_inv, axes=([1], [1])).transpose(0, 2, 1)  # sum_j B_ij T_jk
    if geo.tool_inv is not None:
        T = (np.ascontiguousarray(T).reshape(-1, 4) @ geo.tool_inv).reshape(-1, 4, 4)
    return T


def _from_solve(robot, T, limits, q, valid, singular, branches):
    """One pose of :func:`solve_batch` that may be singular, taken from :func:`solve` (in place).

    There the scalar pipeline knows which solutions are flagged and which member of a free
    family to return (:mod:`dhlab.ik.family`); its solutions go into the slots of their branch
    labels, so that the batch and the scalar results agree at singular poses too.
    """
    sols = solve(robot, T, limits=limits)
    q[...] = np.nan
    valid[...] = False
    singular[...] = False
    for sol in sols:
        k = next((k for k, b in enumerate(branches) if b == sol.branch and not valid[k]), None)
        if k is None:
            k = next(k for k in range(len(branches)) if not valid[k])
        q[k], valid[k], singular[k] = sol.q, True, bool(sol.singular)


def _to_q_batch(q, valid, table, limits):
    """Steps 3 and 4 of :func:`solve` in place on a block: q (N, m, n) full joint values, valid (N, m).
    The caller puts NaN where the result is not valid.

    Works on the (m, n, N) view ``q.transpose(1, 2, 0)``: when q is the transposed view of a
    structure-of-arrays block (the 6R solvers return one), every joint of every branch is a
    contiguous row there.
    """
    qs, vs = q.transpose(1, 2, 0), valid.T
    rev = np.array(table.rev)
    if any(table.off):
        q -= np.array(table.off)
    # wrap revolute angles: q - 2 pi round(q / 2 pi), the same as math.remainder(q, 2 pi)
    every = all(table.rev)
    cols = q if every else q[..., rev]
    wrapped = np.multiply(cols, 1.0 / TWO_PI)
    np.rint(wrapped, out=wrapped)
    wrapped *= TWO_PI
    np.subtract(cols, wrapped, out=cols)
    if not every:
        q[..., rev] = cols
    if limits:
        for j in table.batch_checked:  # the others hold every wrapped angle (NaN drops out below)
            qj, lo, hi = qs[:, j], table.lo[j], table.hi[j]
            if table.shifts[j]:  # a 2 pi shift may bring it inside (see JointTable), as in _to_q
                k = np.empty_like(qj)
                if lo > -math.pi - 1e-9:  # (else no wrapped angle is below lo)
                    _shift_steps(np.subtract(lo, qj, out=k))
                    np.add(qj, k, out=qj, where=qj < lo)
                if hi < math.pi + 1e-9:  # (else none is above hi)
                    _shift_steps(np.subtract(qj, hi, out=k))
                    np.subtract(qj, k, out=qj, where=qj > hi)
            vs &= qj >= lo - 1e-12
            vs &= qj <= hi + 1e-12  # (NaN compares False: missing branches drop out here too)
    # sum_j |q_j| is continuous across the wrap at ±pi, so two duplicates (every joint within
    # DUP_TOL, modulo 2 pi) have sums within n DUP_TOL: a cheap test before the full one
    m, n = qs.shape[0], qs.shape[1]
    size = np.abs(qs[:, 0])
    for j in range(1, n):
        size += np.abs(qs[:, j])
    vs &= np.isfinite(size)
    if m > 1:  # duplicates (branches that coincide at singular poses), as in solve()
        size[~vs] = np.nan  # (NaN is never close)
        close = np.zeros(len(q), dtype=bool)
        gap = np.empty_like(size)
        for j in range(1, m):
            np.subtract(size[:j], size[j], out=gap[:j])
            np.abs(gap[:j], out=gap[:j])
            close |= (gap[:j] <= 2 * n * DUP_TOL).any(axis=0)  # (twice the bound: room for rounding)
        rows = np.flatnonzero(close)
        if rows.size:  # the full test, on the few candidate poses
            qd, vd = q[rows], valid[rows]
            for j in range(1, m):
                for k in range(j):
                    d = np.abs(qd[:, j] - qd[:, k])
                    d[..., rev] = np.minimum(d[..., rev], np.abs(d[..., rev] - TWO_PI))
                    vd[:, j] &= ~(vd[:, k] & np.all(d <= DUP_TOL, axis=-1))
            valid[rows] = vd


def _shift_steps(x):
    """In place: :math:`2\\pi \\lceil x / 2\\pi - 10^{-12} \\rceil`, the 2 pi shift of :func:`_to_q`
    for a value x (radians) beyond a limit."""
    x /= TWO_PI
    x -= 1e-12
    np.ceil(x, out=x)
    x *= TWO_PI
    return x

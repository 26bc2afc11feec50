"""Elbow arm with a spherical wrist (Puma 560, ABB, KUKA, Fanuc, Motoman): up to 8 solutions.

Kinematic decoupling (Spong et al. 2020 sec. 5.3; Siciliano et al. 2009 sec. 2.12): axes
4, 5, 6 meet in the wrist centre, so

1. the wrist centre :math:`p_c = p - R\\,[a_6, d_6 \\sin\\alpha_6, d_6 \\cos\\alpha_6]^T`
   (:func:`dhlab.ik.wrist.wrist_center`) fixes theta1..theta3 through the elbow-arm closed
   form of :mod:`dhlab.ik.elbow`, with the wrist centre in frame 2 at
   :math:`(a_3 c_3 - u s_3,\\, a_3 s_3 + u c_3,\\, d_3)`, :math:`u = -\\sin\\alpha_3\\, d_4`
   (2 shoulders x 2 elbows);
2. :math:`R^3_6 = (R^0_3)^T R` fixes theta4..theta6 (:func:`dhlab.ik.wrist.solve_wrist`,
   2 wrists). Because axes 2 and 3 are parallel,
   :math:`R^0_3 = R_z(\\theta_1) R_x(\\alpha_1) R_z(\\theta_2 + \\cos\\alpha_2\\, \\theta_3) R_x(\\alpha_2 + \\alpha_3)`.

Rules (kinematic decoupling: Pieper 1968; Siciliano et al. 2009 sec. 2.12.2): n = 6, all revolute, ORTHO(1), PAR(2), ORTHO(3), SPH(4) (a4 = a5
= 0, d5 = 0), ORTHO(4), ORTHO(5), a2 != 0, and a forearm :math:`\\sqrt{a_3^2 + d_4^2} \\ne 0`.
a1, a3, d1, d2, d3, d4, a6, d6, alpha6 may be anything; any signs of the twists.

Branch labels: ``shoulder`` left/right and ``elbow`` up/down as defined in
:mod:`dhlab.ik.elbow` (for the wrist centre), ``wrist`` noflip/flip as in
:mod:`dhlab.ik.wrist` (``noflip``: the principal ZYZ set of the wrist, Corke's "n").

>>> from dhlab import load_robot
>>> from dhlab.ik.chain import chain_from_robot
>>> puma = load_robot("puma560")
>>> cands, reason = solve(prepare(chain_from_robot(puma)), puma.fk(puma.configurations["qn"]))
>>> len(cands)
8
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .batching import in_blocks, nan_where_invalid, split_pose
from .chain import deg, fmt
from .elbow import ArmConstants, arm_branches, arm_prepare, arm_rules, arm_solve, arm_solve_batch
from .geometry import Controls, Rules
from .residual import pose_residual
from .wrist import (
    WRIST_SINGULAR,
    WristConstants,
    rotate_back,
    rotate_back_batch,
    rotated_target_batch,
    solve_wrist,
    solve_wrist_batch,
    tool_offset,
    wrist_center_batch,
    wrist_constants,
)

__all__ = [
    "ElbowWrist6R",
    "ElbowWristConstants",
    "GEOMETRIES",
    "recognise",
    "prepare",
    "solve",
    "solve_rows",
    "solve_batch",
    "wrist_rules",
]


@dataclass(frozen=True, slots=True)
class ElbowWristConstants:
    """Constants of the elbow arm with a spherical wrist (:func:`prepare`).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = prepare(chain_from_robot(dhlab.load_robot("puma560")))
    >>> isinstance(c, ElbowWristConstants), c.arm.a2, c.wrist.s
    (True, 0.4318, -1.0)
    """

    arm: ArmConstants  # the elbow arm for the wrist centre
    wrist: WristConstants
    b: tuple  # the wrist centre to the flange, in frame 6: (a6, d6 sin alpha6, d6 cos alpha6)
    ca1: float  # cos, sin of alpha_1 and of alpha_2 + alpha_3 (the constant rotations of R03)
    sa1: float
    ca23: float
    sa23: float
    eps: float  # cos(alpha_2) = ±1


def wrist_rules(chain, rules, first=4):
    """Record in ``rules`` the rules of a spherical, orthogonal wrist on joints first..first+2 (1-based).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import Rules
    >>> ok, rules = wrist_rules(chain_from_robot(dhlab.load_robot("puma560")), Rules()).result()
    >>> ok, len(rules)
    (True, 5)
    """
    i = first
    for ok, text in (
        (chain.zero_length(chain.a[i - 1]), f"a_{i} = {fmt(chain.a[i - 1], 'm')}"),
        (chain.zero_length(chain.a[i]), f"a_{i + 1} = {fmt(chain.a[i], 'm')}"),
        (chain.zero_length(chain.d[i]), f"d_{i + 1} = {fmt(chain.d[i], 'm')}"),
    ):
        rules.check(
            ok,
            f"axes {i}, {i + 1}, {i + 2} meet in a point ({text})",
            f"axes {i}, {i + 1}, {i + 2} do not meet in a point ({text}, need 0)",
        )
    for k in (i, i + 1):
        rules.check(
            chain.ORTHO(k),
            f"axes {k} and {k + 1} are perpendicular (alpha_{k} = {deg(chain.alpha[k - 1])})",
            f"axes {k} and {k + 1} are not perpendicular (alpha_{k} = {deg(chain.alpha[k - 1])}, need ±90°)",
        )
    return rules


def recognise(chain):
    """Elbow arm + spherical wrist? ORTHO(1), PAR(2), ORTHO(3), SPH(4), ORTHO(4), ORTHO(5), a2 != 0.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("puma560")
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 10)
    """
    if chain.n != 6 or chain.types != "RRRRRR":
        return False, [f"needs 6 revolute joints (RRRRRR), got {chain.n} joints {chain.types}"]
    rules = arm_rules(chain, Rules())
    rules.check(
        chain.ORTHO(3),
        f"axes 3 and 4 are perpendicular (alpha_3 = {deg(chain.alpha[2])})",
        f"axes 3 and 4 are not perpendicular (alpha_3 = {deg(chain.alpha[2])}, need ±90°)",
    )
    forearm = math.hypot(chain.a[2], chain.d[3])
    rules.check(
        not chain.zero_length(forearm),
        f"the forearm has length sqrt(a_3^2 + d_4^2) = {fmt(forearm, 'm')}",
        "the forearm has no length (a_3 = d_4 = 0 m)",
    )
    return wrist_rules(chain, rules).result()


def prepare(chain):
    """Arm constants (wrist centre), wrist constants, tool offset and the constant rotations of R03.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("puma560")
    >>> chain = chain_from_robot(arm)
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = prepare(chain)
    >>> type(c.arm).__name__, c.arm.a2, round(c.arm.D, 5), c.wrist, c.b, is_frozen(c)
    ('ArmConstants', 0.4318, 0.15005, WristConstants(s=-1.0, e=1.0, cb=1.0, sb=0.0), (0.0, 0.0, 0.0), True)
    """
    a, alpha, d = chain.a, chain.alpha, chain.d
    arm = arm_prepare(chain, d[2] + d[3] * math.cos(alpha[2]), -math.sin(alpha[2]) * d[3])
    a23 = alpha[1] + alpha[2]
    return ElbowWristConstants(
        arm,
        wrist_constants(alpha[3], alpha[4], alpha[5]),
        tool_offset(a[5], d[5], alpha[5]),
        math.cos(alpha[0]),
        math.sin(alpha[0]),
        math.cos(a23),
        math.sin(a23),
        arm.eps,
    )


def solve(consts, T, near=None):
    """All candidates (up to 8) for the pose T (4, 4) of frame 6; see the module docstring.

    With the wrist centre on axis 1 (no lateral offset) theta1 is free and the wrist follows
    it (a curved family); with ``near`` (full DH joint values) theta1 takes near's value.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("puma560")
    >>> chain = chain_from_robot(arm)
    >>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
    (8, None, True)
    """
    return solve_rows(consts, T.tolist(), theta1=None if near is None else near[0])


SERVES_NEAR = True  # solve(consts, T, near=...): see solve
FREE_JOINT = 0  # the joint a curved family leaves free, which solve(near=...) takes from near
FREE_FLAG = "theta1 is free"  # the words of the singular flag that mark that family


def solve_rows(consts, rows, wrap=False, theta1=None, offsets=None):
    """:func:`solve` for T given as its 4 rows of floats (``T.tolist()``, as the caller already has them).

    With ``wrap=True`` the angles come wrapped to [-pi, pi] as
    :math:`\\operatorname{remainder}(\\theta_i, 2\\pi)` (step 3 of :func:`dhlab.ik.solve` for a
    robot without joint offsets), each shared value once: theta1 per shoulder, theta3 per arm
    solution. theta2 and theta4 (atan2) and theta5 (:math:`\\pm\\beta`, :math:`\\beta \\in [0, \\pi]`)
    are inside already, and the remainder leaves them unchanged. With ``wrap=True`` and
    ``offsets`` (the 6 joint offsets) they come as the joint variables
    :math:`q_i = \\operatorname{remainder}(\\theta_i - o_i, 2\\pi)`, the formula of step 3
    (:func:`dhlab.ik.pipeline._to_q`), again each shared value once.

    Per shoulder (theta1) :math:`M_1 = (R_z(\\theta_1) R_x(\\alpha_1))^T R\\, R_x(-\\beta)`
    (:func:`dhlab.ik.wrist.rotate_back`); per arm solution the wrist matrix
    :math:`M = (R_z(\\theta_2 + \\cos\\alpha_2\\, \\theta_3) R_x(\\alpha_2 + \\alpha_3))^T M_1`, of which
    only the 7 entries the wrist uses are computed (the products and sums of ``rotate_back``,
    so the same numbers), and then the robust ZYZ angles of :func:`dhlab.ik.wrist.solve_wrist`
    inline (Siciliano et al. 2009 sec. 2.12.5, in the sum and difference form of :mod:`dhlab.ik.wrist`):

    .. math::
        \\theta_4 = \\operatorname{atan2}(m_{23}, m_{13}), \\quad
        \\beta = \\operatorname{atan2}(\\sqrt{m_{13}^2 + m_{23}^2}, m_{33}), \\quad
        \\gamma = \\operatorname{atan2}(m_{21} - m_{12}, m_{11} + m_{22}) - \\theta_4 \\ (m_{33} \\ge 0)
        \\text{ or } \\theta_4 - \\operatorname{atan2}(-(m_{21} + m_{12}), m_{22} - m_{11}),

    giving :math:`(\\theta_4, s\\beta, e\\gamma)` and its flip :math:`(\\theta_4 + \\pi, -s\\beta, e(\\gamma + \\pi))`.
    At a wrist singularity (:math:`\\sqrt{m_{13}^2 + m_{23}^2} <` ``WRIST_SINGULAR``) it calls
    :func:`dhlab.ik.wrist.solve_wrist` for the flagged representative.

    The same candidates as :func:`solve`, from ``T.tolist()``:

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("puma560")
    >>> c = prepare(chain_from_robot(arm))
    >>> T = arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    >>> rows, reason = solve_rows(c, T.tolist(), wrap=True)
    >>> len(rows), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in rows)
    (8, None, True)
    >>> all(abs(v) <= np.pi for values, _, _ in rows for v in values)
    True
    """
    c, w = consts, consts.wrist
    s, e, cb, sb = w.s, w.e, w.cb, w.sb
    b1, b2, b3 = c.b
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), _ = rows
    sols, reason = arm_solve(
        c.arm,
        px - (r11 * b1 + r12 * b2 + r13 * b3),
        py - (r21 * b1 + r22 * b2 + r23 * b3),
        pz - (r31 * b1 + r32 * b2 + r33 * b3),
        theta1,
    )
    if not sols:
        return [], reason.replace("target point", "wrist centre")
    # R Rx(-beta) (dhlab.ik.wrist.rotated_target), inline
    g12, g13 = cb * r12 - sb * r13, sb * r12 + cb * r13
    g22, g23 = cb * r22 - sb * r23, sb * r22 + cb * r23
    g32, g33 = cb * r32 - sb * r33, sb * r32 + cb * r33
    ca1, sa1, ca23, sa23, eps = c.ca1, c.sa1, c.ca23, c.sa23, c.eps
    cos, sin, atan2, sqrt, remainder = math.cos, math.sin, math.atan2, math.sqrt, math.remainder
    o1, o2, o3, o4, o5, o6 = _NO_OFFSETS if offsets is None or not wrap else offsets
    out = []
    append = out.append
    last_t1 = None
    for t1, t2, t3, sh, el, sg in sols:
        if t1 != last_t1:
            # M1 = (Rz(t1) Rx(alpha1))^T R Rx(-beta) (dhlab.ik.wrist.rotate_back), inline
            c1, s1 = cos(t1), sin(t1)
            n11, n12, n13 = c1 * r11 + s1 * r21, c1 * g12 + s1 * g22, c1 * g13 + s1 * g23
            u1, u2, u3 = c1 * r21 - s1 * r11, c1 * g22 - s1 * g12, c1 * g23 - s1 * g13
            n21, n22, n23 = ca1 * u1 + sa1 * r31, ca1 * u2 + sa1 * g32, ca1 * u3 + sa1 * g33
            n31, n32, n33 = ca1 * r31 - sa1 * u1, ca1 * g32 - sa1 * u2, ca1 * g33 - sa1 * u3
            last_t1 = t1
            q1 = remainder(t1 - o1, _TWO_PI) if wrap else t1
        q2 = t2 if o2 == 0.0 else remainder(t2 - o2, _TWO_PI)
        q3 = remainder(t3 - o3, _TWO_PI) if wrap else t3
        t23 = t2 + eps * t3
        ct, st = cos(t23), sin(t23)
        m11, m12, m13 = ct * n11 + st * n21, ct * n12 + st * n22, ct * n13 + st * n23
        v21, v22, v23 = ct * n21 - st * n11, ct * n22 - st * n12, ct * n23 - st * n13
        m21, m22, m23 = ca23 * v21 + sa23 * n31, ca23 * v22 + sa23 * n32, ca23 * v23 + sa23 * n33
        m33 = ca23 * n33 - sa23 * v23
        sin_b = sqrt(m13 * m13 + m23 * m23)
        if sin_b < WRIST_SINGULAR:
            M1 = (n11, n12, n13, n21, n22, n23, n31, n32, n33)
            for t4, t5, t6, wr, wsg in solve_wrist(rotate_back(M1, ct, st, ca23, sa23), s, e):
                if wrap:
                    t4, t5, t6 = remainder(t4 - o4, _TWO_PI), remainder(t5 - o5, _TWO_PI), remainder(t6 - o6, _TWO_PI)
                append(([q1, q2, q3, t4, t5, t6], _LABELS[sh, el, wr], wsg if sg is None else f"{sg}; {wsg}"))
            continue
        beta = atan2(sin_b, m33)
        t4 = atan2(m23, m13)
        if m33 >= 0.0:
            gamma = atan2(m21 - m12, m11 + m22) - t4
        else:
            gamma = t4 - atan2(-(m21 + m12), m22 - m11)
        first, second = _PAIRS[sh, el]
        if offsets is not None and wrap:  # (the values of _to_q: remainder(value - offset, 2 pi))
            append(
                (
                    [
                        q1,
                        q2,
                        q3,
                        remainder(t4 - o4, _TWO_PI),
                        remainder(s * beta - o5, _TWO_PI),
                        remainder(e * gamma - o6, _TWO_PI),
                    ],
                    first,
                    sg,
                )
            )
            append(
                (
                    [
                        q1,
                        q2,
                        q3,
                        remainder(t4 + _PI - o4, _TWO_PI),
                        remainder(-s * beta - o5, _TWO_PI),
                        remainder(e * (gamma + _PI) - o6, _TWO_PI),
                    ],
                    second,
                    sg,
                )
            )
        elif wrap:
            append(([q1, t2, q3, t4, s * beta, remainder(e * gamma, _TWO_PI)], first, sg))
            append(
                (
                    [q1, t2, q3, remainder(t4 + _PI, _TWO_PI), -s * beta, remainder(e * (gamma + _PI), _TWO_PI)],
                    second,
                    sg,
                )
            )
        else:
            append(([q1, t2, q3, t4, s * beta, e * gamma], first, sg))
            append(([q1, t2, q3, t4 + _PI, -s * beta, e * (gamma + _PI)], second, sg))
    return out, None


def branches():
    """Branch order of :func:`solve_batch`: arm branches of :func:`dhlab.ik.elbow.arm_branches` x (noflip, flip).

    >>> len(branches()), branches()[:2]
    (8, [{'shoulder': 'right', 'elbow': 'up', 'wrist': 'noflip'}, {'shoulder': 'right', 'elbow': 'up', 'wrist': 'flip'}])
    """
    return [{"shoulder": sh, "elbow": el, "wrist": wr} for sh, el in arm_branches() for wr in ("noflip", "flip")]


# the labels dicts, built once and shared by all candidates (treat them as read-only)
_LABELS = {(b["shoulder"], b["elbow"], b["wrist"]): b for b in branches()}
# (shoulder, elbow) -> (first, second) labels: the first wrist solution (beta in (0, pi)) is "noflip"
_PAIRS = {(sh, el): (_LABELS[sh, el, "noflip"], _LABELS[sh, el, "flip"]) for sh, el in arm_branches()}
_PI = math.pi
_TWO_PI = 2.0 * math.pi
_NO_OFFSETS = (0.0,) * 6


def solve_batch(consts, T):
    """Vectorised :func:`solve` (run in blocks of 4096 poses).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("puma560")
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([-0.5, 0.4, -0.3, 1.0, -0.7, 0.2])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 8, 6), [8, 8])
    >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    return solve_batch_marked(consts, T)[:3]


def solve_batch_marked(consts, T):
    """:func:`solve_batch` and an (N,) bool mask of the poses the scalar :func:`solve` must
    decide (a shoulder, elbow or wrist singularity, or its band, on a branch in reach). A pose
    with a shoulder out of reach (the back shoulder of an arm with a shoulder offset a1) is not
    marked, so it stays on the batch path.

    The Puma 560 at ``qn`` and at ``qz`` (q5 = 0: the wrist is singular, the pose is marked):

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("puma560")
    >>> T = np.stack([arm.fk(arm.configurations[k]) for k in ("qn", "qz")])
    >>> values, valid, labels, marked = solve_batch_marked(prepare(chain_from_robot(arm)), T)
    >>> values.shape, marked.tolist()
    ((2, 8, 6), [False, True])
    """
    return in_blocks(_solve_block, consts, T)


def _solve_block(consts, T):
    """One block of :func:`solve_batch`: T (N, 4, 4) -> (values (N, 8, 6), valid (N, 8), branches).

    The block works in structure-of-arrays form, ``values[k, j]`` the contiguous (N,) row of
    joint j in branch k; the result is its transposed view. Per shoulder (theta1)
    :math:`M_1 = (R_z(\\theta_1) R_x(\\alpha_1))^T R R_x(-\\beta)`, per arm branch
    :math:`M = (R_z(\\theta_2 + \\cos\\alpha_2 \\theta_3) R_x(\\alpha_2 + \\alpha_3))^T M_1`, then the wrist.
    """
    arm, s, e, cb, sb, b = consts.arm, consts.wrist.s, consts.wrist.e, consts.wrist.cb, consts.wrist.sb, consts.b
    ca1, sa1, ca23, sa23, eps = consts.ca1, consts.sa1, consts.ca23, consts.sa23, consts.eps
    R, _ = split_pose(T)
    N = R.shape[2]
    pc = wrist_center_batch(T, b)
    marked = np.zeros(N, dtype=bool)
    arm_q, arm_ok = arm_solve_batch(arm, pc[0], pc[1], pc[2], marked)
    Rb = rotated_target_batch(R, cb, sb)
    values = np.empty((8, 6, N))
    valid = np.empty((8, N), dtype=bool)
    M1, M, work = np.empty((3, 3, N)), np.empty((3, 3, N)), np.empty((3, N))
    c, sn, t23 = np.empty(N), np.empty(N), np.empty(N)
    for k in range(4):
        t1, t2, t3 = arm_q[k]
        if k % 2 == 0:  # elbow up and down (k, k + 1) share theta1, hence M1
            rotate_back_batch(Rb, np.cos(t1, out=c), np.sin(t1, out=sn), ca1, sa1, M1, work)
        np.multiply(t3, eps, out=t23)
        t23 += t2
        rotate_back_batch(M1, np.cos(t23, out=c), np.sin(t23, out=sn), ca23, sa23, M, work)
        a_slot, b_slot = values[2 * k], values[2 * k + 1]  # a (beta in (0, pi)) is "noflip"
        singular = solve_wrist_batch(M, s, e, a_slot[3:], b_slot[3:])
        values[2 * k, :3] = values[2 * k + 1, :3] = arm_q[k]
        valid[2 * k] = arm_ok[k]
        np.logical_and(arm_ok[k], ~singular, out=valid[2 * k + 1])
        marked |= arm_ok[k] & singular
    nan_where_invalid(values, valid)
    return values.transpose(2, 0, 1), valid.T, branches(), marked


class ElbowWrist6R:
    """elbow-wrist-6R: an elbow arm and a spherical orthogonal wrist; controls the pose.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("puma560")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), limits=False))
    ('elbow-wrist-6R', <Controls.POSE: 'pose'>, 8)
    """

    NAME = "elbow-wrist-6R"
    CONTROLS = Controls.POSE  # position and orientation
    COUNT = 8
    TYPES = ("RRRRRR",)
    SERVES_NEAR = SERVES_NEAR
    FREE_JOINT = FREE_JOINT
    FREE_FLAG = FREE_FLAG
    ROWS_TAKE_OFFSETS = True  # solve_rows(..., wrap=True, offsets=...) returns the joint variables
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_rows = staticmethod(solve_rows)
    solve_batch = staticmethod(solve_batch)
    solve_batch_marked = staticmethod(solve_batch_marked)
    residual = staticmethod(pose_residual)


GEOMETRIES = (ElbowWrist6R,)

"""Stanford arm: spherical RRP arm + spherical wrist (Spong et al. 2020 sec. 5.3, Stanford manipulator).

Decoupling: the wrist centre :math:`p_c = p - R\\,[a_6, d_6 \\sin\\alpha_6, d_6 \\cos\\alpha_6]^T`
lies on the prism axis :math:`z_2` at :math:`t = d_3 + d_4 \\cos\\alpha_3`, so the spherical-arm
closed form of :mod:`dhlab.ik.spherical_arm` gives theta1, theta2, d3; then
:math:`R^3_6 = (R^0_3)^T R` gives theta4..theta6 (:mod:`dhlab.ik.wrist`), with
:math:`R^0_3 = R_z(\\theta_1) R_x(\\alpha_1) R_z(\\theta_2) R_x(\\alpha_2) R_z(\\theta_3) R_x(\\alpha_3)`
(theta3 is the constant of the prismatic joint).

Rules: n = 6, RRPRRR; the spherical-arm rules on joints 1-3 (ORTHO(1), ORTHO(2),
a1 = a2 = a3 = 0); the wrist centre on the prism axis (:math:`d_4 \\sin\\alpha_3 = 0`);
SPH(4), ORTHO(4), ORTHO(5).

Branches: ``shoulder`` right/left and ``d3`` positive/negative as in
:mod:`dhlab.ik.spherical_arm`, ``wrist`` noflip/flip as in :mod:`dhlab.ik.wrist`. Generic
count: 4 with d3 > 0 (8 candidates in all).

>>> from dhlab import load_robot
>>> from dhlab.ik.chain import chain_from_robot
>>> import numpy as np
>>> arm = load_robot("stanford_arm")
>>> T = arm.fk([0.2, 0.4, 0.5, 0.1, 0.6, -0.3]) @ np.linalg.inv(arm.tool)
>>> cands, _ = solve(prepare(chain_from_robot(arm)), T)
>>> sum(c[1]["d3"] == "positive" for c in cands)
4
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .batching import in_blocks, nan_where_invalid, split_pose
from .chain import fmt
from .elbow_wrist import wrist_rules
from .geometry import Controls, Rules
from .residual import pose_residual
from .spherical_arm import RRPConstants, rrp_branches, rrp_prepare, rrp_rules, rrp_solve, rrp_solve_batch
from .wrist import (
    WristConstants,
    rotate_back,
    rotate_back_batch,
    rotated_target,
    rotated_target_batch,
    solve_wrist,
    solve_wrist_batch,
    tool_offset,
    wrist_center_batch,
    wrist_constants,
    wrist_pair,
)

__all__ = [
    "Stanford6R",
    "StanfordConstants",
    "GEOMETRIES",
    "recognise",
    "prepare",
    "solve",
    "solve_rows",
    "solve_batch",
]


@dataclass(frozen=True, slots=True)
class StanfordConstants:
    """Constants of the Stanford arm (:func:`prepare`).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = prepare(chain_from_robot(dhlab.load_robot("stanford_arm")))
    >>> isinstance(c, StanfordConstants), c.b
    (True, (0.0, 0.0, 0.263))
    """

    arm: RRPConstants  # the spherical RRP arm for the wrist centre
    wrist: WristConstants
    b: tuple  # the wrist centre to the flange, in frame 6
    ca1: float  # cos, sin of alpha_1, alpha_2, of the constant theta_3 and of alpha_3
    sa1: float
    ca2: float
    sa2: float
    c3: float
    s3: float
    ca3: float
    sa3: float


def recognise(chain):
    """Stanford arm? RRPRRR, spherical RRP arm, wrist centre on the prism axis, spherical orthogonal wrist.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("stanford_arm")
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 11)
    """
    if chain.n != 6 or chain.types != "RRPRRR":
        return False, [f"needs joints RRPRRR, got {chain.n} joints {chain.types}"]
    rules = rrp_rules(chain, Rules())
    off = chain.d[3] * math.sin(chain.alpha[2])
    rules.check(
        chain.zero_length(off),
        "the wrist centre lies on the prism axis (d_4 sin alpha_3 = 0)",
        f"the wrist centre is off the prism axis (d_4 sin alpha_3 = {fmt(off, 'm')}, need 0)",
    )
    return wrist_rules(chain, rules).result()


def prepare(chain):
    """The :class:`StanfordConstants` of a recognised chain: the RRP arm's for the wrist centre, the wrist's, the tool offset.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("stanford_arm")
    >>> chain = chain_from_robot(arm)
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = prepare(chain)
    >>> c.arm, c.b, is_frozen(c)
    (RRPConstants(s1=-1.0, s2=1.0, d1=0.412, d2=0.154, h=0.0, tol=1e-11), (0.0, 0.0, 0.263), True)
    """
    a, alpha, d, theta = chain.a, chain.alpha, chain.d, chain.theta
    arm = rrp_prepare(chain, d[3] * math.cos(alpha[2]))
    return StanfordConstants(
        arm,
        wrist_constants(alpha[3], alpha[4], alpha[5]),
        tool_offset(a[5], d[5], alpha[5]),
        math.cos(alpha[0]),
        math.sin(alpha[0]),
        math.cos(alpha[1]),
        math.sin(alpha[1]),
        math.cos(theta[2]),
        math.sin(theta[2]),
        math.cos(alpha[2]),
        math.sin(alpha[2]),
    )


def solve(consts, T):
    """All candidates (8: 4 with d3 > 0) for the pose T (4, 4) of frame 6.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("stanford_arm")
    >>> chain = chain_from_robot(arm)
    >>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
    (8, None, True)
    """
    return solve_rows(consts, T.tolist())


def solve_rows(consts, rows, wrap=False):
    """:func:`solve` for T given as its 4 rows of floats (``T.tolist()``); with ``wrap=True``
    the revolute angles come as :math:`\\operatorname{remainder}(\\theta_i, 2\\pi)` (d3 as it is).

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("stanford_arm")
    >>> cands, reason = solve_rows(prepare(chain_from_robot(arm)), arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]).tolist())
    >>> len(cands), reason
    (8, None)
    """
    c, w = consts, consts.wrist
    arm, s, e, cb, sb, (b1, b2, b3) = c.arm, w.s, w.e, w.cb, w.sb, c.b
    ca1, sa1, ca2, sa2, c3, s3, ca3, sa3 = c.ca1, c.sa1, c.ca2, c.sa2, c.c3, c.s3, c.ca3, c.sa3
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), _ = rows
    sols, reason = rrp_solve(
        arm,
        px - (r11 * b1 + r12 * b2 + r13 * b3),
        py - (r21 * b1 + r22 * b2 + r23 * b3),
        pz - (r31 * b1 + r32 * b2 + r33 * b3),
    )
    if not sols:
        return [], reason.replace("target point", "wrist centre")
    Rb = rotated_target((r11, r12, r13, r21, r22, r23, r31, r32, r33), cb, sb)
    cos, sin, remainder = math.cos, math.sin, math.remainder
    out = []
    append = out.append
    last_t1 = None
    for t1, t2, d3, sh, sg, note in sols:
        if t1 != last_t1:  # the two signs of d3 share theta1, hence M1
            M1 = rotate_back(Rb, cos(t1), sin(t1), ca1, sa1)
            last_t1 = t1
            q1 = remainder(t1, _TWO_PI) if wrap else t1
        # M = (Rz(theta3) Rx(alpha3))^T (Rz(theta2) Rx(alpha2))^T M1: the two rotate_back steps
        # inline (the same products), of the second only the 7 entries the wrist uses
        n11, n12, n13, n21, n22, n23, n31, n32, n33 = M1
        c, sn = cos(t2), sin(t2)
        u1, u2, u3 = c * n21 - sn * n11, c * n22 - sn * n12, c * n23 - sn * n13
        k11, k12, k13 = c * n11 + sn * n21, c * n12 + sn * n22, c * n13 + sn * n23
        k21, k22, k23 = ca2 * u1 + sa2 * n31, ca2 * u2 + sa2 * n32, ca2 * u3 + sa2 * n33
        k31, k32, k33 = ca2 * n31 - sa2 * u1, ca2 * n32 - sa2 * u2, ca2 * n33 - sa2 * u3
        v1, v2, v3 = c3 * k21 - s3 * k11, c3 * k22 - s3 * k12, c3 * k23 - s3 * k13
        m = (
            c3 * k11 + s3 * k21,
            c3 * k12 + s3 * k22,
            c3 * k13 + s3 * k23,
            ca3 * v1 + sa3 * k31,
            ca3 * v2 + sa3 * k32,
            ca3 * v3 + sa3 * k33,
            ca3 * k33 - sa3 * v3,
        )
        q2 = remainder(t2, _TWO_PI) if wrap else t2
        pair = wrist_pair(*m, s, e)
        if pair is None:  # wrist singular: the flagged representative of solve_wrist
            M = rotate_back(rotate_back(M1, c, sn, ca2, sa2), c3, s3, ca3, sa3)
            for t4, t5, t6, wr, wsg in solve_wrist(M, s, e):
                if wrap:  # theta5 = ±beta is inside [-pi, pi] already
                    t4, t6 = remainder(t4, _TWO_PI), remainder(t6, _TWO_PI)
                append(([q1, q2, d3, t4, t5, t6], _LABELS[sh, sg, wr], wsg if note is None else f"{note}; {wsg}"))
            continue
        t4, t5, t6, f4, f5, f6 = pair
        if wrap:
            t4, t6, f4, f6 = (
                remainder(t4, _TWO_PI),
                remainder(t6, _TWO_PI),
                remainder(f4, _TWO_PI),
                remainder(f6, _TWO_PI),
            )
        noflip, flip = _PAIRS[sh, sg]
        append(([q1, q2, d3, t4, t5, t6], noflip, note))
        append(([q1, q2, d3, f4, f5, f6], flip, note))
    return out, None


def branches():
    """Branch order of :func:`solve_batch`: the arm's (:func:`dhlab.ik.spherical_arm.rrp_branches`) x (noflip, flip).

    >>> len(branches()), branches()[0]
    (8, {'shoulder': 'right', 'd3': 'positive', 'wrist': 'noflip'})
    """
    return [{"shoulder": sh, "d3": sg, "wrist": wr} for sh, sg in rrp_branches() for wr in ("noflip", "flip")]


# the labels dicts of solve_rows, built once and shared by all candidates (treat them as read-only)
_LABELS = {(b["shoulder"], b["d3"], b["wrist"]): b for b in branches()}
_PAIRS = {(sh, sg): (_LABELS[sh, sg, "noflip"], _LABELS[sh, sg, "flip"]) for sh, sg in rrp_branches()}
_TWO_PI = 2.0 * math.pi


def solve_batch(consts, T):
    """Vectorised :func:`solve` (run in blocks of 4096 poses).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("stanford_arm")
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([-0.5, 0.4, 0.2, 1.0, -0.7, 0.2])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 8, 6), [8, 8])
    >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    return in_blocks(_solve_block, consts, T)


def _solve_block(consts, T):
    """One block of :func:`solve_batch`: (values (N, 8, 6), valid (N, 8), branches).

    Structure-of-arrays as in :func:`dhlab.ik.elbow_wrist._solve_block`, with
    :math:`M = (R_z(\\theta_3) R_x(\\alpha_3))^T (R_z(\\theta_2) R_x(\\alpha_2))^T
    (R_z(\\theta_1) R_x(\\alpha_1))^T R R_x(-\\beta)`.
    """
    k, w = consts, consts.wrist
    arm, s, e, cb, sb, b = k.arm, w.s, w.e, w.cb, w.sb, k.b
    ca1, sa1, ca2, sa2, c3, s3, ca3, sa3 = k.ca1, k.sa1, k.ca2, k.sa2, k.c3, k.s3, k.ca3, k.sa3
    R, _ = split_pose(T)
    N = R.shape[2]
    pc = wrist_center_batch(T, b)
    arm_q, arm_ok = rrp_solve_batch(arm, pc[0], pc[1], pc[2])
    Rb = rotated_target_batch(R, cb, sb)
    values = np.empty((8, 6, N))
    valid = np.empty((8, N), dtype=bool)
    M1, M2, work = np.empty((3, 3, N)), np.empty((3, 3, N)), np.empty((3, N))
    c, sn = np.empty(N), np.empty(N)
    for k in range(4):
        t1, t2 = arm_q[k, 0], arm_q[k, 1]
        rotate_back_batch(Rb, np.cos(t1, out=c), np.sin(t1, out=sn), ca1, sa1, M1, work)
        rotate_back_batch(M1, np.cos(t2, out=c), np.sin(t2, out=sn), ca2, sa2, M2, work)
        M = rotate_back_batch(M2, c3, s3, ca3, sa3, M1, work)
        a_slot, b_slot = values[2 * k], values[2 * k + 1]  # a (beta in (0, pi)) is "noflip"
        singular = solve_wrist_batch(M, s, e, a_slot[3:], b_slot[3:])
        values[2 * k, :3] = values[2 * k + 1, :3] = arm_q[k]
        valid[2 * k] = arm_ok[k]
        np.logical_and(arm_ok[k], ~singular, out=valid[2 * k + 1])
    nan_where_invalid(values, valid)
    return values.transpose(2, 0, 1), valid.T, branches()


class Stanford6R:
    """stanford-6R: a spherical RRP arm and a spherical orthogonal wrist; controls the pose.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("stanford_arm")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), limits=False))
    ('stanford-6R', <Controls.POSE: 'pose'>, 8)
    """

    NAME = "stanford-6R"
    CONTROLS = Controls.POSE  # position and orientation
    COUNT = 8  # 4 with d3 > 0, 4 with d3 < 0
    TYPES = ("RRPRRR",)
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_rows = staticmethod(solve_rows)
    solve_batch = staticmethod(solve_batch)
    residual = staticmethod(pose_residual)


GEOMETRIES = (Stanford6R,)

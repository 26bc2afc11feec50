"""Any 6R arm whose axes 2, 3 and 4 are parallel (any twists and offsets otherwise); up to 8 solutions.

The class of IK-Geo's ``three_parallel`` and ``three_parallel_two_intersecting`` decompositions
(Elias & Wen, "IK-Geo: Unified robot inverse kinematics using subproblem decomposition",
arXiv:2211.05737, 2022, sec. IV, the three-parallel-axes cases), written with the
subproblems of :mod:`dhlab.ik.subproblems` (Paden 1986, PhD thesis, UC Berkeley; Murray, Li &
Sastry 1994, sec. 3.2.2). The UR arms are the special case with perpendicular twists
(:mod:`dhlab.ik.ur`, tried first); this module takes every other twist.

In product-of-exponentials form (:mod:`dhlab.poe`) with axes :math:`h_i`, offsets
:math:`p_{ij}` and :math:`R_i = R(h_i, \\theta_i)`,
:math:`R_{06} = R_1 \\cdots R_6 = R\\, R_{6T}^T` and
:math:`p_{0T} = p_{01} + R_1 p_{12} + R_1 R_2 p_{23} + \\dots + R_1 \\cdots R_6 p_{6T}`. Because
:math:`h_2 \\parallel h_3 \\parallel h_4`, :math:`R_{14} = R_2 R_3 R_4` is a rotation about
:math:`h_2` by :math:`\\theta_{14} = \\theta_2 + s_3 \\theta_3 + s_4 \\theta_4` (:math:`s_i = h_i \\cdot h_2 = \\pm 1`),
so :math:`h_2^T R_{14} = h_2^T`. Projecting on :math:`h_2` removes joints 2-4:

(a) orientation, applied to :math:`h_6`: :math:`h_2^T R_1^T (R_{06} h_6) = h_2^T R_5 h_6`;

(b) position, with :math:`w = p_{0T} - p_{01} - R_{06} p_{6T}`:
    :math:`h_2^T R_1^T w = h_2^T (p_{12} + p_{23} + p_{34} + p_{45}) + h_2^T R_5 p_{56}`.

1. (a) and (b) are two equations of the form of subproblem 6 in :math:`(\\theta_1, \\theta_5)`
   (:func:`dhlab.ik.subproblems.sp6`: a quartic in closed form, one polish step): up to 4
   pairs. When axes 5 and 6 intersect (:math:`a_5 = 0`, IK-Geo's ``IK_3_parallel_2_intersecting``),
   the point of axis 6 is taken at the intersection, :math:`p_{56} \\parallel h_5`, and
   :math:`h_2^T R_5 p_{56} = (h_2 \\cdot h_5)(h_5 \\cdot p_{56})` is constant: (b) alone is
   subproblem 4 for :math:`\\theta_1` and then (a) is subproblem 4 for :math:`\\theta_5` (2 x 2 pairs).
2. :math:`\\theta_6`: :math:`h_2^T R_1^T R_{06} R_6^T = h_2^T R_5`, i.e. (SP1)
   :math:`R(h_6, \\theta_6)\\, (R_{06}^T R_1 h_2) = R_5^T h_2`.
3. :math:`R_{14} = R_1^T R_{06} R_6^T R_5^T` is a rotation about :math:`h_2`: :math:`\\theta_{14}` by
   SP1 on a unit vector :math:`e \\perp h_2`.
4. The planar arm: :math:`y = R_1^T w - p_{12} - R(h_2, \\theta_{14})(p_{45} + R_5 p_{56}) =
   R_2 (p_{23} + R_3 p_{34})`, so :math:`\\lVert p_{23} + R_3 p_{34} \\rVert = \\lVert y \\rVert` gives
   :math:`\\theta_3` (SP3, two solutions), :math:`\\theta_2` by SP1 (:math:`p_{23} + R_3 p_{34} \\to y`
   about :math:`h_2`) and :math:`\\theta_4 = s_4 (\\theta_{14} - \\theta_2 - s_3 \\theta_3)`.

Rules: n = 6, all revolute; axes 2, 3, 4 parallel (PAR(2), PAR(3)) and on three distinct lines
(:math:`a_2 \\ne 0`, :math:`a_3 \\ne 0`); axis 1 not parallel to axis 2, axis 5 not parallel to
axis 4, axis 6 not parallel to axis 5 (else the arm has fewer than 6 independent motions or
another decomposition). Everything else (twists, :math:`d_i`, :math:`a_1, a_4, a_5, a_6`) is free.

Branches: with subproblem 6 the (theta1, theta5) pairs are numbered ``arm`` ``"1"`` to ``"4"``
in increasing theta1 (POE angle, in (-pi, pi]); with axes 5 and 6 intersecting, ``shoulder``
and ``wrist`` are ``"+"`` or ``"-"``, the sign of the square root of the subproblem 4 that
fixed theta1 (shoulder) or theta5 (wrist), see :func:`dhlab.ik.subproblems.sinusoid`.
``elbow`` is ``"+"`` or ``"-"``, the root of subproblem 3 for theta3. So ``COUNT = 8``.

Singular poses (flagged in ``singular``, never an error): subproblem 3 at a tangent (the elbow
straight or folded: one theta3); theta1 free (:math:`w` and :math:`R_{06} h_6` both on axis 1:
theta1 = 0 chosen); theta6 free (axis 6 parallel to axes 2-4: theta6 = 0 chosen); a degenerate
subproblem 6 (a continuum of (theta1, theta5)) gives no solution and says so in the reason.

``solve_batch`` is vectorised (the same steps on arrays, subproblem 6 by the batch quartic) and
runs the scalar :func:`solve` for the poses where that takes a special step (a near-double root,
a tangent, a free joint), so both paths give the same solutions in the same slots.

>>> import numpy as np, dhlab
>>> from dhlab.ik.chain import chain_from_robot
>>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3],
...                           [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
>>> chain = chain_from_robot(arm)
>>> recognise(chain)[0]
True
>>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
>>> cands, reason = solve(prepare(chain), arm.fk(q))
>>> any(np.allclose(c[0], q, atol=1e-9) for c in cands)
True
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from operator import add
from typing import NamedTuple

import numpy as np

from ..poe import common_normal, poe_from_dh
from .batching import in_blocks, nan_where_invalid, redo_scalar, split_pose
from .chain import deg, fmt
from .geometry import Controls, Rules
from .residual import pose_residual
from .spherical_wrist_general import (
    NEAR_EDGE,
    _angle_cs,
    _parts,
    _reorder,
    _sinusoid_cs_b,
    _sp1_yx_b,
    _theta1_key,
    _theta1_order,
    _turn_parts,
)
from .subproblems import (
    _add,
    _cross,
    _dot,
    _norm,
    _rotate,
    _sinusoid_terms,
    _sp1,
    _sp3_coefficients,
    _sp4_coefficients,
    _sp6,
    _sub,
    _two_sinusoids,
    _two_sinusoids_batch,
    sinusoid,
)

__all__ = [
    "ThreeParallel6R",
    "ThreeParallelArm",
    "GEOMETRIES",
    "recognise",
    "prepare",
    "solve",
    "solve_batch",
    "solve_batch_marked",
    "branches",
]

GENERAL = "sp6"  # axes 5 and 6 do not intersect: subproblem 6 for (theta1, theta5)
INTERSECTING = "sp4-sp4"  # axes 5 and 6 intersect: subproblem 4 for theta1, then for theta5
ACCEPT = 1e-10  # a least-squares or singular candidate is kept when it reaches the target within ACCEPT x scale
COINCIDE = 1e-6  # two candidates closer than this (rad, every joint): the batch asks the scalar pipeline
FREE = 1e-12  # |v x h| below this (unit vectors): v is on the axis h, the joint does not move it

_EDGE = "at the edge of the workspace: the two elbow solutions coincide (theta3 from a tangent subproblem 3)"
_TANGENT = "two solutions coincide (a tangent subproblem 4 for theta1 or theta5)"
_THETA1_FREE = "shoulder singular (w and R_06 h6 on axis 1): theta1 is free; theta1 = 0 chosen"
_TWO_PI = 2.0 * math.pi
_TWO_PIS = (_TWO_PI,) * 6
_THETA6_FREE = (
    "wrist singular (axis 6 parallel to axes 2, 3, 4): theta6 is free; theta6 chosen to put the planar "
    "arm half-way between stretched and folded"
)
ALIGNED = 1e-10  # |h1 . v6 -+ h1 . h2| and |h5 . h6 -+ h5 . h2| below this: axis 6 can line up with axis 2


@dataclass(frozen=True, slots=True)
class ThreeParallelArm:
    """Constants of one robot (from :func:`prepare`), in the chain's base frame at q = 0.

    The running example of this module (axes 2, 3, 4 parallel, other twists arbitrary):

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3],
    ...                           [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> c = prepare(chain_from_robot(arm))
    >>> isinstance(c, ThreeParallelArm), c.case
    (True, 'sp6')
    """

    case: str  # GENERAL or INTERSECTING
    h: tuple  # the 6 unit axes h1..h6
    p01: tuple  # base origin to axis 1
    p12: tuple
    p23: tuple
    p34: tuple
    p45: tuple
    p56: tuple  # axis 5 to axis 6 (at their intersection when they meet: parallel to h5)
    p6T: tuple  # axis 6 (that point) to the tool origin
    R6T: tuple  # the tool orientation at q = 0, row by row (9 floats)
    d1: float  # h2 . (p12 + p23 + p34 + p45)
    s3: float  # h3 . h2 = +-1
    s4: float  # h4 . h2 = +-1
    e: tuple  # a unit vector perpendicular to h2 (for theta14)
    e6: tuple  # a unit vector perpendicular to h6 (for theta6 at the wrist singularity)
    sp3: tuple  # A, B, C(0) of subproblem 3 for theta3 (C(|y|) = C(0) - |y|^2 / 2): constants of the robot
    a_mid: float  # |p23 + R3 p34|^2 with the elbow at right angles: the middle of the planar arm's reach
    offsets: tuple  # DH theta offsets: DH value = POE angle + offset
    tol: float  # acceptance tolerance (metres)
    fast: tuple = ()  # the scalar path's constants (:class:`_Fast`)


def recognise(chain):
    """Axes 2, 3, 4 parallel, on three lines; axes 1-2, 4-5, 5-6 not parallel (see the module docstring).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3], [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 8)
    """
    if chain.n != 6 or chain.types != "RRRRRR":
        return False, [f"needs 6 revolute joints (RRRRRR), got {chain.n} joints {chain.types}"]
    rules = Rules()
    al, a = chain.alpha, chain.a
    for k in (2, 3):
        rules.check(
            chain.PAR(k),
            f"axes {k} and {k + 1} are parallel (alpha_{k} = {deg(al[k - 1])})",
            f"axes {k} and {k + 1} are not parallel (alpha_{k} = {deg(al[k - 1])}, need 0° or 180°)",
        )
        rules.check(
            not chain.zero_length(a[k - 1]),
            f"axes {k} and {k + 1} are {fmt(abs(a[k - 1]), 'm')} apart (a_{k})",
            f"axes {k} and {k + 1} are one line (a_{k} = 0 m, need a_{k} != 0)",
        )
    for k in (1, 4, 5):
        rules.check(
            not chain.PAR(k),
            f"axes {k} and {k + 1} are not parallel (alpha_{k} = {deg(al[k - 1])})",
            f"axes {k} and {k + 1} are parallel (alpha_{k} = {deg(al[k - 1])}, need neither 0° nor 180°)",
        )
    if rules.failed:
        return rules.result()
    rules.note(
        "theta1, theta5 by subproblem 6 (the h_2 components of the position and of axis 6), theta6 by "
        "subproblem 1, theta3 by subproblem 3, theta2 by subproblem 1"
        if not chain.INT(5)
        else "axes 5 and 6 intersect (a_5 = 0): theta1 by subproblem 4 (the h_2 component of the position), "
        "theta5 by subproblem 4, theta6 by subproblem 1, theta3 by subproblem 3, theta2 by subproblem 1"
    )
    return rules.result()


def _t(v):
    return tuple(float(x) for x in v)


def prepare(chain):
    """The :class:`ThreeParallelArm` constants of a recognised chain.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3], [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> chain = chain_from_robot(arm)
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = prepare(chain)
    >>> c.case, c.s3, c.s4, is_frozen(c)
    ('sp6', 1.0, -1.0, True)
    """
    arm = poe_from_dh(chain.a, chain.alpha, chain.d, chain.theta, chain.types)
    H = arm.H
    r = arm.points()
    r6 = common_normal(H[:, 4], r[:, 4], H[:, 5], r[:, 5])[1]  # axis 6's point nearest axis 5
    tool = arm.P.sum(axis=1)
    h2 = H[:, 1]
    p = [r[:, i + 1] - r[:, i] for i in range(4)]
    p56 = r6 - r[:, 4]
    case = INTERSECTING if chain.INT(5) else GENERAL
    if case == INTERSECTING:  # treat a_5 = 0 exactly: the point of axis 6 on axis 5
        p56 = (H[:, 4] @ p56) * H[:, 4]
    e = np.cross(h2, np.eye(3)[int(np.argmin(np.abs(h2)))])
    h6 = H[:, 5]
    e6 = np.cross(h6, np.eye(3)[int(np.argmin(np.abs(h6)))])
    along = h2 @ (p[1] + p[2])
    perp = [v - (h2 @ v) * h2 for v in (p[1], p[2])]
    consts = ThreeParallelArm(
        case=case,
        h=tuple(_t(H[:, i]) for i in range(6)),
        p01=_t(r[:, 0]),
        p12=_t(p[0]),
        p23=_t(p[1]),
        p34=_t(p[2]),
        p45=_t(p[3]),
        p56=_t(p56),
        p6T=_t(tool - r[:, 4] - p56),
        R6T=_t(arm.R_nT.ravel()),
        d1=float(h2 @ (p[0] + p[1] + p[2] + p[3])),
        s3=1.0 if H[:, 2] @ h2 > 0 else -1.0,
        s4=1.0 if H[:, 3] @ h2 > 0 else -1.0,
        e=_t(e / np.linalg.norm(e)),
        e6=_t(e6 / np.linalg.norm(e6)),
        sp3=_sp3_coefficients(_t(p[2]), _t(-p[1]), _t(H[:, 2]), 0.0),
        a_mid=float(along**2 + perp[0] @ perp[0] + perp[1] @ perp[1]),
        offsets=_t(chain.theta),
        tol=ACCEPT * chain.scale,
    )
    return dataclasses.replace(consts, fast=_fast_constants(consts))


class _Fast(NamedTuple):
    """Constants of the scalar path (:func:`_candidates`, :func:`_first_pairs`): the Rodrigues parts
    (:func:`_parts`) of the constant vectors its steps rotate, and the parts of subproblem 6 that
    do not depend on the target."""

    h1h2: tuple  # R(h1, q1) h2
    h5h2: tuple  # R(h5, q5) h2
    h5e: tuple  # R(h5, q5) e
    h5p56: tuple  # R(h5, q5) p56
    h2xe: tuple  # h2 x e
    e_perp: tuple  # e - (h2 . e) h2 (= e, as e is perpendicular to h2)
    second: tuple  # axis 5's sinusoids of (b) and (a), moved to the right side: SP6's second angle
    first: tuple  # (u0, uc, us): h2 . R(-h1, q1) x = u0 . x + cos q1 uc . x + sin q1 us . x
    aligned: bool  # |h5 . h6 -+ h5 . h2| <= ALIGNED for a sign: axis 6 may line up with axes 2-4
    theta2: tuple  # (P0, P1, P2, Q0, Q1, Q2): SP1 for theta2 (step 4), see :func:`_theta2_parts`
    b45: tuple  # p45 + (h5 . p56) h5: the constant part of p45 + R(h5, q5) p56
    sp3_polar: (
        tuple  # (phi, rho) = (atan2(B, A), hypot(A, B)) of the robot's subproblem 3 for theta3 (:func:`sinusoid`)
    )


def _fast_constants(k):
    """The :class:`_Fast` constants of a :class:`ThreeParallelArm`."""
    h1, h2, h3, h5, h6 = k.h[0], k.h[1], k.h[2], k.h[4], k.h[5]
    e = k.e
    z = _sinusoid_terms(h5, _neg(k.p56), h2)
    u = _sinusoid_terms(h5, _neg(h6), h2)
    kh = _dot(h1, h2)
    h5p56 = _parts(h5, k.p56)
    return _Fast(
        _parts(h1, h2),
        _parts(h5, h2),
        _parts(h5, e),
        h5p56,
        _cross(h2, e),
        _sub(e, tuple(_dot(h2, e) * v for v in h2)),
        ((k.d1 - z[0], -z[1], -z[2]), (-u[0], -u[1], -u[2])),
        ((kh * h1[0], kh * h1[1], kh * h1[2]), _sub(h2, tuple(kh * v for v in h1)), _cross(h1, h2)),
        any(abs(_dot(h5, h6) - sg * _dot(h5, h2)) <= ALIGNED for sg in (1.0, -1.0)),
        _theta2_parts(h2, k.p23, _parts(h3, k.p34)),
        _add(k.p45, h5p56[:3]),
        (math.atan2(k.sp3[1], k.sp3[0]), math.hypot(k.sp3[0], k.sp3[1])),
    )


def _theta2_parts(h2, p23, parts):
    """Step 4's SP1 for theta2 turns :math:`x = p_{23} + R(h_3, \\theta_3) p_{34} = X_0 + \\cos\\theta_3 X_1 + \\sin\\theta_3 X_2`
    onto y about h2: :math:`\\theta_2 = \\operatorname{atan2}(y \\cdot (h_2 \\times x),\\, y \\cdot (x - (h_2 \\cdot x) h_2))`,
    linear in x, so with :math:`P_i = h_2 \\times X_i` and :math:`Q_i = X_i - (h_2 \\cdot X_i) h_2` the six dot products
    :math:`y \\cdot P_i, y \\cdot Q_i` serve both elbow solutions."""
    X = (_add(p23, parts[:3]), parts[3:6], parts[6:9])
    P = tuple(_cross(h2, x) for x in X)
    Q = tuple(_sub(x, tuple(_dot(h2, x) * v for v in h2)) for x in X)
    return P + Q


# ------------------------------------------------------------------------ small vector helpers
def _mv(M, x):
    """M x for M as 9 floats row by row."""
    return (
        M[0] * x[0] + M[1] * x[1] + M[2] * x[2],
        M[3] * x[0] + M[4] * x[1] + M[5] * x[2],
        M[6] * x[0] + M[7] * x[1] + M[8] * x[2],
    )


def _mtv(M, x):
    """M^T x for M as 9 floats row by row."""
    return (
        M[0] * x[0] + M[3] * x[1] + M[6] * x[2],
        M[1] * x[0] + M[4] * x[1] + M[7] * x[2],
        M[2] * x[0] + M[5] * x[1] + M[8] * x[2],
    )


def _mmt(A, B):
    """A B^T for 3x3 matrices as 9 floats row by row."""
    return tuple(sum(A[3 * i + k] * B[3 * j + k] for k in range(3)) for i in range(3) for j in range(3))


def _turn(h, q, x):
    return _rotate(h, math.cos(q), math.sin(q), x)


def _neg(v):
    return (-v[0], -v[1], -v[2])


def _on_axis(h, v):
    n = _norm(v)
    return n == 0.0 or _norm(_cross(h, v)) <= FREE * n


def _reaches(k, q, R06, p):
    """True when the POE angles q reach (R_06, p) within ``tol`` m and ``ACCEPT`` rad (the check of a
    least-squares or singular candidate)."""
    h = k.h
    x = k.p6T
    for i, pij in ((5, None), (4, k.p56), (3, k.p45), (2, k.p34), (1, k.p23), (0, k.p12)):
        x = _turn(h[i], q[i], x if pij is None else _add(pij, x))
    pos = _norm(_sub(_add(k.p01, x), p))
    rot = 0.0
    for col in range(3):
        v = (float(col == 0), float(col == 1), float(col == 2))
        for i in range(5, -1, -1):
            v = _turn(h[i], q[i], v)
        rot = max(rot, _norm(_sub(v, (R06[col], R06[3 + col], R06[6 + col]))))
    return pos <= k.tol and rot <= ACCEPT


# ------------------------------------------------------------------------ the steps
def _first_pairs(k, w, v6):
    """(theta1, theta5, labels, note) from (a) and (b); ``[]`` and a reason when there is none."""
    h1, h2, h5, h6 = k.h[0], k.h[1], k.h[4], k.h[5]
    w0, w1, w2 = w
    n = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)  # _on_axis(h1, w), written out
    c0, c1, c2 = h1[1] * w2 - h1[2] * w1, h1[2] * w0 - h1[0] * w2, h1[0] * w1 - h1[1] * w0
    if (n == 0.0 or math.sqrt(c0 * c0 + c1 * c1 + c2 * c2) <= FREE * n) and _on_axis(h1, v6):
        # neither projection depends on theta1
        q1 = -k.offsets[0]
        A, B, C = _sp4_coefficients(h2, h6, h5, _dot(h2, v6))
        q5s, exact = sinusoid(A, B, C)
        return [
            (q1, q5, {"arm": "1"} if k.case == GENERAL else {"shoulder": "+", "wrist": s}, _THETA1_FREE)
            for q5, s in zip(q5s, "+-")
        ], None
    if k.case == GENERAL:
        # the sinusoids of theta1 in (b) and (a), from their constant parts (u0, uc, us) . w and . v6
        (u0x, u0y, u0z), (ucx, ucy, ucz), (usx, usy, usz) = k.fast.first
        x0, x1, x2 = v6
        first = (
            (u0x * w0 + u0y * w1 + u0z * w2, ucx * w0 + ucy * w1 + ucz * w2, usx * w0 + usy * w1 + usz * w2),
            (u0x * x0 + u0y * x1 + u0z * x2, ucx * x0 + ucy * x1 + ucz * x2, usx * x0 + usy * x1 + usz * x2),
        )
        try:
            found = _two_sinusoids(first, k.fast.second, "sp6")
            if any(f[2] for f in found):  # a near-double root: subproblem 6 checks its equations
                found = _sp6((h2, h2, h2, h2), (_neg(h1), h5, _neg(h1), h5), (w, _neg(k.p56), v6, _neg(h6)), k.d1, 0.0)
        except ValueError:
            return [], "a degenerate pose: subproblem 6 has a continuum of (theta1, theta5); no isolated solution"
        pairs = [(f[0], f[1], None) for f in found]
        if k.fast.aligned:  # axis 6 can line up with axes 2-4 (the h5, h6 part of the condition holds)
            aligned = _aligned_pairs(k, w, v6, pairs)  # (drops from pairs the SP6 pairs it stands for)
            pairs += aligned
        pairs.sort(key=_theta1_key)
        return [(q1, q5, {"arm": _ARM_LABELS[i]}, note) for i, (q1, q5, note) in enumerate(pairs)], None
    out = []
    d = k.d1 + _dot(h2, k.p56)  # h2 . R5 p56 = h2 . p56 when p56 is on axis 5
    A, B, C = _sp4_coefficients(h2, w, _neg(h1), d)
    q1s, exact1 = sinusoid(A, B, C)
    for q1, s1 in zip(q1s, "+-"):
        A5, B5, C5 = _sp4_coefficients(h2, h6, h5, _dot(h2, _turn(h1, -q1, v6)))
        q5s, exact5 = sinusoid(A5, B5, C5)
        note = None if exact1 and exact5 and len(q1s) == 2 and len(q5s) == 2 else _TANGENT
        out += [(q1, q5, {"shoulder": s1, "wrist": s5}, note) for q5, s5 in zip(q5s, "+-")]
    return out, None


_ARM_LABELS = ("1", "2", "3", "4", "5", "6")  # up to 4 pairs of subproblem 6 and 2 aligned ones


def _aligned_pairs(k, w, v6, pairs):
    """The (theta1, theta5, note) pairs that line axis 6 up with axes 2-4 (a double root of subproblem 6,
    which the quartic may miss): R(h1, theta1)^T R_06 h6 = s h2 = R(h5, theta5) h6 (SP1 twice) where
    that is possible and (b) holds. SP6 pairs within ``COINCIDE`` of one are dropped from ``pairs``."""
    h1, h2, h5, h6 = k.h[0], k.h[1], k.h[4], k.h[5]
    out = []
    for s in (1.0, -1.0):
        if abs(_dot(h1, v6) - s * _dot(h1, h2)) > ALIGNED or abs(_dot(h5, h6) - s * _dot(h5, h2)) > ALIGNED:
            continue
        sh2 = (s * h2[0], s * h2[1], s * h2[2])
        q1, q5 = -_sp1(v6, sh2, h1), _sp1(h6, sh2, h5)
        gap = _dot(h2, _turn(h1, -q1, w)) - k.d1 - _dot(h2, _turn(h5, q5, k.p56))  # equation (b)
        if abs(gap) > k.tol:
            continue
        pairs[:] = [
            p
            for p in pairs
            if max(abs(math.remainder(p[0] - q1, 2 * math.pi)), abs(math.remainder(p[1] - q5, 2 * math.pi))) > COINCIDE
        ]
        out.append((q1, q5, _THETA6_FREE))
    return out


def _free_theta6(k, q1, q5, w, R06):
    """theta6 at the wrist singularity: the theta14 that puts |y| at the middle of the planar arm's reach
    (subproblem 4: c . R(h2, theta14) b = (|c|^2 + |b|^2 - a_mid) / 2), then theta6 from R_6 = R_5^T R_14^T R_1^T R_06."""
    h1, h2, h5, h6 = k.h[0], k.h[1], k.h[4], k.h[5]
    c = _sub(_turn(h1, -q1, w), k.p12)
    b = _add(k.p45, _turn(h5, q5, k.p56))
    A, B, C = _sp4_coefficients(c, b, h2, 0.5 * (_dot(c, c) + _dot(b, b) - k.a_mid))
    q14s, _ = sinusoid(A, B, C)
    q14 = q14s[0] if q14s else 0.0
    x = k.e6
    return _sp1(x, _turn(h5, -q5, _turn(h2, -q14, _turn(h1, -q1, _mv(R06, x)))), h6)


def _candidates(k, pairs, w, R06, p, wrap):
    """Steps 2-4 for every (theta1, theta5) pair, then the candidates as :func:`solve_rows` returns them
    (offsets added, wrapped with ``wrap``, a flagged one kept only when :func:`_reaches` holds).

    Each pair: theta6 (SP1: :math:`R(h_6, \\theta_6)\\, v = R(h_5, -\\theta_5) h_2`, :math:`v = R_{06}^T R(h_1, \\theta_1) h_2`),
    theta14 (SP1: :math:`e \\to R(h_1, -\\theta_1) R_{06} R(h_6, -\\theta_6) R(h_5, -\\theta_5) e` about h2), the
    planar arm's y, theta3 (SP3), theta2 (SP1, :func:`_theta2_parts`) and theta4. Written out on floats
    (the hot path): the robot's constants unpacked once per call, each rotation of a constant vector
    from its Rodrigues parts (:class:`_Fast`), the others by Rodrigues' formula about the constant axis;
    the special steps (theta6 free, subproblem 3 at or past a tangent) as in :func:`sinusoid` and
    :func:`_free_theta6`."""
    f = k.fast
    (h1x, h1y, h1z), (h2x, h2y, h2z), (h6x, h6y, h6z) = k.h[0], k.h[1], k.h[5]
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = f.h1h2
    b0_, b1_, b2_, b3_, b4_, b5_, b6_, b7_, b8_ = f.h5h2
    e0_, e1_, e2_, e3_, e4_, e5_, e6_, e7_, e8_ = f.h5e
    _, _, _, g3, g4, g5, g6, g7, g8 = f.h5p56
    g0, g1, g2 = f.b45
    xa0, xa1, xa2 = f.h2xe
    ep0, ep1, ep2 = f.e_perp
    (P00, P01, P02), (P10, P11, P12), (P20, P21, P22), (Q00, Q01, Q02), (Q10, Q11, Q12), (Q20, Q21, Q22) = f.theta2
    p120, p121, p122 = k.p12
    A3, B3, C30 = k.sp3
    phi3, rho3 = f.sp3_polar
    s3, s4 = k.s3, k.s4
    r11, r12, r13, r21, r22, r23, r31, r32, r33 = R06
    w0, w1, w2 = w
    kw = h1x * w0 + h1y * w1 + h1z * w2  # h1 . w and h1 x w: the same for every pair
    xw0, xw1, xw2 = h1y * w2 - h1z * w1, h1z * w0 - h1x * w2, h1x * w1 - h1y * w0
    off = k.offsets
    shifted = any(off)
    cos, sin, atan2, sqrt, rem = math.cos, math.sin, math.atan2, math.sqrt, math.remainder
    out = []
    for q1, q5, labels, note in pairs:
        c1, s1, c5, s5 = cos(q1), sin(q1), cos(q5), sin(q5)
        # v = R06^T R(h1, q1) h2
        x0, x1, x2 = a0 + c1 * a3 + s1 * a6, a1 + c1 * a4 + s1 * a7, a2 + c1 * a5 + s1 * a8
        v0, v1, v2 = r11 * x0 + r21 * x1 + r31 * x2, r12 * x0 + r22 * x1 + r32 * x2, r13 * x0 + r23 * x1 + r33 * x2
        n = sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        cx0, cx1, cx2 = h6y * v2 - h6z * v1, h6z * v0 - h6x * v2, h6x * v1 - h6y * v0  # h6 x v
        if note == _THETA6_FREE or n == 0.0 or sqrt(cx0 * cx0 + cx1 * cx1 + cx2 * cx2) <= FREE * n:
            q6 = _free_theta6(k, q1, q5, w, R06)  # v on axis 6: theta6 free
            note = note if note == _THETA6_FREE else "; ".join(s for s in (note, _THETA6_FREE) if s)
        else:  # SP1: v -> R(h5, -q5) h2 about h6
            p0, p1, p2 = b0_ + c5 * b3_ - s5 * b6_, b1_ + c5 * b4_ - s5 * b7_, b2_ + c5 * b5_ - s5 * b8_
            kv = h6x * v0 + h6y * v1 + h6z * v2
            q6 = atan2(
                p0 * cx0 + p1 * cx1 + p2 * cx2,
                p0 * (v0 - kv * h6x) + p1 * (v1 - kv * h6y) + p2 * (v2 - kv * h6z),
            )
        # R14e = R(h1, -q1) R06 R(h6, -q6) R(h5, -q5) e; theta14 by SP1 (e -> R14e about h2)
        x0, x1, x2 = e0_ + c5 * e3_ - s5 * e6_, e1_ + c5 * e4_ - s5 * e7_, e2_ + c5 * e5_ - s5 * e8_
        c6, s6 = cos(q6), -sin(q6)
        kx, u = h6x * x0 + h6y * x1 + h6z * x2, 1.0 - c6
        x0, x1, x2 = (
            c6 * x0 + s6 * (h6y * x2 - h6z * x1) + u * kx * h6x,
            c6 * x1 + s6 * (h6z * x0 - h6x * x2) + u * kx * h6y,
            c6 * x2 + s6 * (h6x * x1 - h6y * x0) + u * kx * h6z,
        )
        x0, x1, x2 = r11 * x0 + r12 * x1 + r13 * x2, r21 * x0 + r22 * x1 + r23 * x2, r31 * x0 + r32 * x1 + r33 * x2
        kx, u, ms1 = h1x * x0 + h1y * x1 + h1z * x2, 1.0 - c1, -s1
        x0, x1, x2 = (
            c1 * x0 + ms1 * (h1y * x2 - h1z * x1) + u * kx * h1x,
            c1 * x1 + ms1 * (h1z * x0 - h1x * x2) + u * kx * h1y,
            c1 * x2 + ms1 * (h1x * x1 - h1y * x0) + u * kx * h1z,
        )
        q14 = atan2(x0 * xa0 + x1 * xa1 + x2 * xa2, x0 * ep0 + x1 * ep1 + x2 * ep2)
        # y = R(h1, -q1) w - p12 - R(h2, q14) (p45 + R(h5, q5) p56)
        b0, b1, b2 = g0 + c5 * g3 + s5 * g6, g1 + c5 * g4 + s5 * g7, g2 + c5 * g5 + s5 * g8
        c14, s14 = cos(q14), sin(q14)
        kx, u14 = h2x * b0 + h2y * b1 + h2z * b2, 1.0 - c14
        b0, b1, b2 = (
            c14 * b0 + s14 * (h2y * b2 - h2z * b1) + u14 * kx * h2x,
            c14 * b1 + s14 * (h2z * b0 - h2x * b2) + u14 * kx * h2y,
            c14 * b2 + s14 * (h2x * b1 - h2y * b0) + u14 * kx * h2z,
        )
        uk = u * kw
        y0 = c1 * w0 + ms1 * xw0 + uk * h1x - p120 - b0
        y1 = c1 * w1 + ms1 * xw1 + uk * h1y - p121 - b1
        y2 = c1 * w2 + ms1 * xw2 + uk * h1z - p122 - b2
        yy = y0 * y0 + y1 * y1 + y2 * y2
        C = C30 - 0.5 * yy  # SP3: |p23 + R3 p34| = |y| (sinusoid with the robot's phi and rho)
        ac = abs(C)
        gap = (rho3 - ac) * (rho3 + ac)
        half = atan2(sqrt(gap), C) if gap >= 0.0 and rho3 != 0.0 else 0.0
        if half != 0.0:  # two exact roots (the common case)
            q3s = (phi3 + half, phi3 - half)
        else:
            q3s, exact = sinusoid(A3, B3, C)
            if not exact:  # out of the planar arm's reach unless within the tolerance (then flagged and checked)
                if not q3s or abs(_norm(_add(k.p23, _turn(k.h[2], q3s[0], k.p34))) - sqrt(yy)) > k.tol:
                    continue
            if not (exact and len(q3s) == 2):
                note = "; ".join(s for s in (note, _EDGE) if s)
        yp0 = y0 * P00 + y1 * P01 + y2 * P02
        yp1 = y0 * P10 + y1 * P11 + y2 * P12
        yp2 = y0 * P20 + y1 * P21 + y2 * P22
        yq0 = y0 * Q00 + y1 * Q01 + y2 * Q02
        yq1 = y0 * Q10 + y1 * Q11 + y2 * Q12
        yq2 = y0 * Q20 + y1 * Q21 + y2 * Q22
        if wrap and not shifted:
            f1, f5, f6 = rem(q1, _TWO_PI), rem(q5, _TWO_PI), rem(q6, _TWO_PI)
        for q3, sign in zip(q3s, "+-"):  # theta2 by SP1: p23 + R(h3, q3) p34 -> y about h2 (_theta2_parts)
            c3, sn3 = cos(q3), sin(q3)
            q2 = atan2(yp0 + c3 * yp1 + sn3 * yp2, yq0 + c3 * yq1 + sn3 * yq2)
            q4 = s4 * (q14 - q2 - s3 * q3)
            if note is not None and not _reaches(k, (q1, q2, q3, q4, q5, q6), R06, p):
                continue  # a least-squares step that does not reach the target
            if shifted:
                values = list(map(add, (q1, q2, q3, q4, q5, q6), off))
                if wrap:
                    values = list(map(rem, values, _TWO_PIS))
            elif wrap:
                values = [f1, rem(q2, _TWO_PI), rem(q3, _TWO_PI), rem(q4, _TWO_PI), f5, f6]
            else:
                values = [q1, q2, q3, q4, q5, q6]
            out.append((values, {**labels, "elbow": sign}, note))
    return out


def solve(consts, T):
    """All candidates (up to 8) for the pose T (4, 4) of the chain's last frame: (values, branch, singular) rows.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3], [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> chain = chain_from_robot(arm)
    >>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
    (2, None, True)
    """
    return solve_rows(consts, np.asarray(T, dtype=float).tolist())


def solve_rows(consts, rows, wrap=False):
    """:func:`solve` for T given as its 4 rows of floats; with ``wrap=True`` every angle comes as
    :math:`\\operatorname{remainder}(\\theta_i, 2\\pi)` (the fast path of :func:`dhlab.ik.solve`).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3],
    ...                           [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> c = prepare(chain_from_robot(arm))
    >>> T = arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    >>> rows, reason = solve_rows(c, T.tolist(), wrap=True)
    >>> len(rows) == len(solve(c, T)[0]), all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in rows)
    (True, True)
    """
    k = consts
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), _ = rows
    p = (px, py, pz)
    t11, t12, t13, t21, t22, t23, t31, t32, t33 = k.R6T
    R06 = (  # R R_6T^T
        r11 * t11 + r12 * t12 + r13 * t13,
        r11 * t21 + r12 * t22 + r13 * t23,
        r11 * t31 + r12 * t32 + r13 * t33,
        r21 * t11 + r22 * t12 + r23 * t13,
        r21 * t21 + r22 * t22 + r23 * t23,
        r21 * t31 + r22 * t32 + r23 * t33,
        r31 * t11 + r32 * t12 + r33 * t13,
        r31 * t21 + r32 * t22 + r33 * t23,
        r31 * t31 + r32 * t32 + r33 * t33,
    )
    (p01x, p01y, p01z), (ax, ay, az), (hx, hy, hz) = k.p01, k.p6T, k.h[5]
    m11, m12, m13, m21, m22, m23, m31, m32, m33 = R06
    w = (  # p - p01 - R06 p6T
        px - p01x - (m11 * ax + m12 * ay + m13 * az),
        py - p01y - (m21 * ax + m22 * ay + m23 * az),
        pz - p01z - (m31 * ax + m32 * ay + m33 * az),
    )
    v6 = (m11 * hx + m12 * hy + m13 * hz, m21 * hx + m22 * hy + m23 * hz, m31 * hx + m32 * hy + m33 * hz)
    pairs, reason = _first_pairs(k, w, v6)
    out = _candidates(k, pairs, w, R06, p, wrap)
    if out:
        return out, None
    return (
        [],
        reason
        or "out of reach: the h_2 projections (subproblem 6 or 4) or the planar arm (subproblem 3) have no solution",
    )


def branches(consts):
    """The branch labels of :func:`solve_batch`'s 8 slots.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3],
    ...                           [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> labels = branches(prepare(chain_from_robot(arm)))
    >>> len(labels), labels[0]
    (8, {'arm': '1', 'elbow': '+'})
    """
    if consts.case == GENERAL:
        firsts = [{"arm": str(i)} for i in range(1, 5)]
    else:
        firsts = [{"shoulder": s, "wrist": w} for s in "+-" for w in "+-"]
    return [dict(f, elbow=e) for f in firsts for e in "+-"]


def solve_batch(consts, T):
    """:func:`solve` for T (N, 4, 4): (values (N, 8, 6), valid (N, 8), branches); see :func:`solve_batch_marked`.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3], [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([-0.5, 0.4, -0.3, 1.0, -0.7, 0.2])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 8, 6), [2, 2])
    >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    return solve_batch_marked(consts, T)[:3]


def solve_batch_marked(consts, T):
    """:func:`solve_batch` and an (N,) mask of the poses the pipeline must take from :func:`solve`.

    Vectorised in blocks of :data:`~dhlab.ik.batching.BLOCK` poses (:func:`_block`: the steps of
    :func:`solve` on arrays, subproblem 6 by :func:`dhlab.ik.subproblems._two_sinusoids_batch`). The
    poses where the scalar path takes a special step (a doubtful or degenerate quartic root, axis 6
    near axes 2-4, theta1 near free, a subproblem 3 or 4 near a tangent) are solved by the scalar
    :func:`solve` instead, every candidate in the slot of its branch labels, and marked when one is
    flagged or two coincide (within ``COINCIDE`` rad), where the scalar pipeline flags or merges them.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3],
    ...                           [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([-0.5, 0.4, -0.3, 1.0, -0.7, 0.2])])
    >>> values, valid, labels, marked = solve_batch_marked(prepare(chain_from_robot(arm)), T)
    >>> values.shape, valid.sum(axis=1).tolist(), marked.tolist()
    ((2, 8, 6), [2, 2], [False, False])
    """
    return in_blocks(_marked_block, consts, T)


def _marked_block(consts, T):
    """:func:`solve_batch_marked` on one block: :func:`_block`, then its poses to redo by :func:`solve`."""
    values, valid, redo = _block(consts, T)
    labels = branches(consts)
    return values, valid, labels, redo_scalar(solve, consts, T, values, valid, redo, labels, COINCIDE)


# ------------------------------------------------------------------------ batch twins of the steps
def _cross_norm(h, v):
    c = _cross(h, v)
    return np.sqrt(_dot(c, c))


def _first_pairs_b(k, w, v6):
    """(theta1, theta5, ok) per slot of the first steps (4 of them) and the poses to redo."""
    h1, h2, h5, h6 = k.h[0], k.h[1], k.h[4], k.h[5]
    n1 = _neg(h1)
    wn = np.sqrt(_dot(w, w))
    redo = (_cross_norm(h1, w) <= NEAR_EDGE * np.maximum(wn, k.tol)) | (_cross_norm(h1, v6) <= NEAR_EDGE)
    for s in (1.0, -1.0):  # axis 6 may line up with axes 2-4 (a double root of subproblem 6): the scalar path
        if abs(_dot(h5, h6) - s * _dot(h5, h2)) <= ALIGNED:
            redo |= np.abs(_dot(h1, v6) - s * _dot(h1, h2)) <= NEAR_EDGE
    if k.case == GENERAL:
        x, y = _sinusoid_terms(n1, w, h2), _sinusoid_terms(n1, v6, h2)
        z, u = _sinusoid_terms(h5, _neg(k.p56), h2), _sinusoid_terms(h5, _neg(h6), h2)
        second = ((k.d1 - z[0], -z[1], -z[2]), (-u[0], -u[1], -u[2]))
        t1, t5, (c1, s1, c5, s5), ok, doubtful, degenerate = _two_sinusoids_batch((x, y), second)
        redo |= degenerate | doubtful.any(axis=0)
        t1, t5, c1, s1, c5, s5, ok = _reorder(_theta1_order(t1, ok), (t1, t5, c1, s1, c5, s5, ok))
        return [(t1[a], t5[a], ok[a], (c1[a], s1[a], c5[a], s5[a])) for a in range(4)], redo
    A, B, C = _sp4_coefficients(h2, w, n1, k.d1 + _dot(h2, k.p56))
    q1p, q1m, (c1p, s1p, c1m, s1m), ok1, near1 = _sinusoid_cs_b(A, B, C)
    redo |= near1
    out = []
    for q1, c1, s1 in ((q1p, c1p, s1p), (q1m, c1m, s1m)):
        A5, B5, C5 = _sp4_coefficients(h2, h6, h5, _dot(h2, _rotate(h1, c1, -s1, v6)))
        q5p, q5m, (c5p, s5p, c5m, s5m), ok5, near5 = _sinusoid_cs_b(A5, B5, C5)
        redo |= ok1 & near5
        out += [(q1, q5p, ok1 & ok5, (c1, s1, c5p, s5p)), (q1, q5m, ok1 & ok5, (c1, s1, c5m, s5m))]
    return out, redo


def _block(k, T):
    """One vectorised block: (values (N, 8, 6), valid (N, 8), redo (N,)) for T (N, 4, 4); see :func:`solve_batch_marked`.

    The cosines and sines of the angles come without trigonometric calls (from the quartic, the
    atan2 inputs of subproblem 1 and the roots of subproblem 3), and the constant vectors turn by
    their Rodrigues parts (:class:`_Fast`)."""
    R, p = split_pose(T)
    h1, h2, h6 = k.h[0], k.h[1], k.h[5]
    f = k.fast
    Rt = tuple(R[i, j] for i in range(3) for j in range(3))
    R06 = _mmt(Rt, k.R6T)
    w = _sub(_sub((p[0], p[1], p[2]), k.p01), _mv(R06, k.p6T))
    v6 = _mv(R06, h6)
    pairs, redo = _first_pairs_b(k, w, v6)
    N = len(T)
    values = np.empty((8, 6, N))
    valid = np.empty((8, N), dtype=bool)
    A3, B3, C30 = k.sp3
    off = k.offsets
    for a, (q1, q5, ok, (c1, s1, c5, s5)) in enumerate(pairs):
        v = _mtv(R06, _turn_parts(f.h1h2, c1, s1))
        redo |= ok & (_cross_norm(h6, v) <= NEAR_EDGE)  # theta6 (nearly) free
        q6, c6, s6 = _angle_cs(*_sp1_yx_b(v, _turn_parts(f.h5h2, c5, -s5), h6))
        R14e = _rotate(h1, c1, -s1, _mv(R06, _rotate(h6, c6, -s6, _turn_parts(f.h5e, c5, -s5))))
        q14, c14, s14 = _angle_cs(*_sp1_yx_b(k.e, R14e, h2))
        b = _add(k.p45, _turn_parts(f.h5p56, c5, s5))
        y = _sub(_sub(_rotate(h1, c1, -s1, w), k.p12), _rotate(h2, c14, s14, b))
        q3p, q3m, (c3p, s3p, c3m, s3m), ok3, near3 = _sinusoid_cs_b(A3, B3, C30 - 0.5 * _dot(y, y))
        redo |= ok & near3
        yp0, yp1, yp2, yq0, yq1, yq2 = (_dot(y, v) for v in f.theta2)
        for e, (q3, c3, s3) in enumerate(((q3p, c3p, s3p), (q3m, c3m, s3m))):
            q2 = np.arctan2(yp0 + c3 * yp1 + s3 * yp2, yq0 + c3 * yq1 + s3 * yq2)  # SP1 (_theta2_parts)
            q4 = k.s4 * (q14 - q2 - k.s3 * q3)
            i = 2 * a + e
            for j, qj in enumerate((q1, q2, q3, q4, q5, q6)):
                if off[j]:
                    np.add(qj, off[j], out=values[i, j])
                else:
                    values[i, j] = qj
            valid[i] = ok & ok3
    nan_where_invalid(values, valid)
    return values.transpose(2, 0, 1), valid.T, redo


class ThreeParallel6R:
    """three-parallel-6R: any 6R arm whose axes 2, 3, 4 are parallel; controls the pose.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.Robot.from_dh([0.1, 0.4, 0.35, 0.05, 0.07, 0.02], [0.7, 0, np.pi, -1.1, 0.9, 0.3], [0.2, 0.03, -0.05, 0.1, 0.12, 0.08], [0, 0, 0, 0, 0, 0])
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), limits=False))
    ('three-parallel-6R', <Controls.POSE: 'pose'>, 2)
    """

    NAME = "three-parallel-6R"
    CONTROLS = Controls.POSE
    COUNT = 8
    TYPES = ("RRRRRR",)
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_rows = staticmethod(solve_rows)
    solve_batch = staticmethod(solve_batch)
    solve_batch_marked = staticmethod(solve_batch_marked)
    residual = staticmethod(pose_residual)


GEOMETRIES = (ThreeParallel6R,)

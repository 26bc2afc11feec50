"""Any 6-joint arm with a spherical wrist: a positioning arm (R-R-R, any offsets and twists, or
R-R-P with intersecting shoulder axes) and three wrist axes that meet in one point.

Kinematic decoupling (Pieper 1968; Spong et al. 2020 sec. 5.3; Siciliano et al. 2009
sec. 2.12), written with the subproblems of :mod:`dhlab.ik.subproblems` on the
product-of-exponentials form of the table (:mod:`dhlab.poe`), as IK-Geo does (Elias & Wen,
"IK-Geo: Unified robot inverse kinematics using subproblem decomposition", arXiv:2211.05737,
2022, sec. IV, the ``spherical``, ``spherical_two_parallel`` and ``spherical_two_intersecting``
decompositions). At q = 0 joint i turns about the line through :math:`o_i` along :math:`h_i`,
:math:`T_i(x) = o_i + R(h_i, q_i)(x - o_i)`, and :math:`c_0` is the wrist centre.

1. Wrist centre. Joints 4-6 turn about :math:`c_0`, so :math:`p = p_c + R_{06}\\, b_0` with
   :math:`b_0` from :math:`c_0` to the tool origin at q = 0 and :math:`R_{06} = R\\, R_{6T}^T`:

   .. math:: p_c = p - R\\, b, \\qquad b = R_{6T}^T b_0 .

2. Positioning arm: :math:`p_c = T_1 T_2 T_3 (c_0)`, i.e.
   :math:`R(-h_1, q_1)(p_c - o_1) + o_1 - o_2 = R(h_2, q_2)\\,(o_3 - o_2 + R(h_3, q_3)(c_0 - o_3))`.
   The decomposition depends on the axes (decided once, in :func:`recognise`):

   * axes 1 and 2 meet in :math:`o_{12}`: :math:`\\lVert T_3(c_0) - o_{12} \\rVert = \\lVert p_c - o_{12} \\rVert`
     fixes :math:`q_3` (SP3), then :math:`R(-h_1, q_1)(p_c - o_{12}) = R(h_2, q_2)(T_3(c_0) - o_{12})` (SP2);
     for a prismatic joint 3, :math:`T_3(c_0) = c_0 + d\\, h_3` and the distance is a quadratic in d;
   * axes 2 and 3 meet in :math:`o_{23}`: :math:`\\lVert R(-h_1, q_1)(p_c - o_1) + o_1 - o_{23} \\rVert =
     \\lVert c_0 - o_{23} \\rVert` (SP3 for :math:`q_1`), then SP2 for :math:`q_2, q_3`;
   * axes 2 and 3 parallel: rotations about :math:`h_2` keep the component along :math:`h_2`, so
     :math:`h_2 \\cdot R(-h_1, q_1)(p_c - o_1) = h_2 \\cdot (c_0 - o_1)` (SP4 for :math:`q_1`), then SP3
     for :math:`q_3` and SP1 for :math:`q_2`;
   * axes 1 and 2 parallel: :math:`h_1 \\cdot R(h_3, q_3)(c_0 - o_3) = h_1 \\cdot (p_c - o_3)` (SP4 for
     :math:`q_3`), then SP3 for :math:`q_1` and SP1 for :math:`q_2`;
   * otherwise: subproblem 5 (a quartic, closed form).

3. Wrist, in DH frame 3 (cheaper than the POE rotations, and the same subproblems): with
   :math:`R^0_3 = R_z(\\theta_1) R_x(\\alpha_1) R_z(\\theta_2) R_x(\\alpha_2) R_z(\\theta_3) R_x(\\alpha_3)`,
   :math:`W = (R^0_3)^T R\\, R_x(-\\alpha_6) = R_z(\\theta_4) R_x(\\alpha_4) R_z(\\theta_5) R_x(\\alpha_5) R_z(\\theta_6)`.
   Its third column is :math:`R_z(\\theta_4) R_x(\\alpha_4) (s_{\\alpha_5} s_5, -s_{\\alpha_5} c_5, c_{\\alpha_5})^T`, so
   the entry :math:`w_{33} = c_{\\alpha_4} c_{\\alpha_5} - s_{\\alpha_4} s_{\\alpha_5} c_5` fixes :math:`\\cos\\theta_5`
   (SP4, "rotate axis 6 onto the cone about axis 4"); :math:`x = s_{\\alpha_5} s_5 = \\pm\\sqrt{w_{13}^2 + w_{23}^2 - y^2}`
   with :math:`y = -(c_{\\alpha_4} s_{\\alpha_5} c_5 + s_{\\alpha_4} c_{\\alpha_5})` gives the two solutions (for a
   perpendicular wrist y = 0 and this is the robust :math:`\\operatorname{atan2}` of :mod:`dhlab.ik.wrist`);
   then :math:`\\theta_4 = \\operatorname{atan2}(w_{23}, w_{13}) - \\operatorname{atan2}(y, x)` (SP1) and, from the third
   row :math:`(w_{31}, w_{32}) = (r_1 c_6 + r_2 s_6,\\, r_2 c_6 - r_1 s_6)` with :math:`r_1 = s_5 s_{\\alpha_4}`,
   :math:`r_2 = c_{\\alpha_5} c_5 s_{\\alpha_4} + s_{\\alpha_5} c_{\\alpha_4}`, :math:`\\theta_6 = \\operatorname{atan2}(r_2 w_{31} - r_1
   w_{32},\\, r_1 w_{31} + r_2 w_{32})` (SP1); near the singularity (:math:`\\sqrt{w_{13}^2 + w_{23}^2} <` ``NEAR_SINGULAR``),
   where theta4 is inaccurate, :math:`\\theta_6 = \\operatorname{atan2}(n_{21}, n_{11})` of
   :math:`N = (R_z(\\theta_4) R_x(\\alpha_4) R_z(\\theta_5) R_x(\\alpha_5))^T W = R_z(\\theta_6)` instead, which
   compensates the error of theta4 exactly as in :mod:`dhlab.ik.wrist`. This is the general-twist form of the ZYZ solution
   (Siciliano et al. 2009 sec. 2.12.5). When axis 6 lines up with axis 4 (:math:`w_{13} = w_{23} = 0`) the
   wrist is singular: only a combination of :math:`\\theta_4, \\theta_6` is fixed, and one representative with
   :math:`\\theta_4 = 0` is returned. An orientation a wrist with twists other than ±90° cannot reach
   (:math:`x^2 < 0`) gives no solution.

Rules (checked after every textbook class, so those keep their tables): n = 6, joints RRRRRR or
RRPRRR; axes 4, 5, 6 meet in a point (:math:`a_4 = a_5 = d_5 = 0`, neither PAR(4) nor PAR(5); any
twists). R-R-P: axes 1 and 2 meet (:math:`a_1 = 0`, not PAR(1)). R-R-R: not all of axes 1-3
parallel; the wrist centre off axis 3 (:math:`\\sqrt{a_3^2 + (d_4 \\sin\\alpha_3)^2} \\ne 0`); no two arm
axes on one line; axes 1, 2, 3 not through one point.

Branches: ``shoulder`` and ``elbow`` are ``+`` or ``-``, the sign of the square root in the
subproblem that fixed theta1 (shoulder) or theta3 (elbow), see :func:`dhlab.ik.subproblems.sinusoid`;
for the SP2 step, the sign of c in :func:`dhlab.ik.subproblems.sp2`. With subproblem 5 the arm
solutions are the quartic's real roots and are numbered ``arm`` 1 to 4 in increasing theta1 (POE
angle, in (-pi, pi]). For an R-R-P arm, ``d3`` is ``+`` or ``-`` (the root of the quadratic).
``wrist`` is ``noflip`` when :math:`\\sin\\theta_5 > 0` (DH angle, offset included) and ``flip``
otherwise, as in :mod:`dhlab.ik.wrist`: the two wrist solutions have the same
:math:`\\cos\\theta_5`, so they differ in this sign.

``solve_batch`` is vectorised for every case and runs the scalar :func:`solve` for the singular,
edge and double-root poses only (:func:`solve_batch_marked`).

>>> import numpy as np, dhlab
>>> from dhlab.ik.chain import chain_from_robot
>>> puma = dhlab.load_robot("puma560")
>>> odd = dhlab.Robot.from_dh(puma.a, [np.pi / 2, 0.4, -np.pi / 2, np.pi / 2, -np.pi / 2, 0], puma.d, puma.theta)
>>> chain = chain_from_robot(odd)
>>> recognise(chain)[0]
True
>>> consts = prepare(chain)
>>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
>>> cands, reason = solve(consts, odd.fk(q))
>>> any(np.allclose(c[0], q, atol=1e-9) for c in cands)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..poe import common_normal, poe_from_dh
from .batching import in_blocks, nan_where_invalid, redo_scalar, split_pose
from .chain import deg, fmt
from .geometry import Controls, Rules
from .residual import pose_residual
from .subproblems import (
    _add,
    _axpy,
    _cross,
    _dot,
    _norm,
    _rotate,
    _sp1,
    _sp2,
    _sp3_coefficients,
    _sp4_coefficients,
    _sp5,
    _sp5_terms,
    _sub,
    _two_sinusoids,
    _two_sinusoids_batch,
    sinusoid,
)
from .wrist import WRIST_SINGULAR, rotate_back, rotated_target

__all__ = [
    "SphericalWrist6R",
    "GEOMETRIES",
    "WristArm",
    "recognise",
    "prepare",
    "solve",
    "solve_rows",
    "solve_batch",
    "solve_batch_marked",
    "branches",
]

_TWO_PI = 2.0 * math.pi
NEAR_SINGULAR = 1e-3  # |(w13, w23)| below this: theta6 from the whole wrist matrix (step 3)
ACCEPT = 1e-10  # a positioning-arm solution is kept when it puts the wrist centre within ACCEPT x scale of p_c

SHOULDER_FIRST = "shoulder-first"  # axes 1, 2 meet: SP3 (theta3), SP2 (theta1, theta2)
ELBOW_FIRST = "elbow-first"  # axes 2, 3 meet: SP3 (theta1), SP2 (theta2, theta3)
PARALLEL_23 = "parallel-2-3"  # SP4 (theta1), SP3 (theta3), SP1 (theta2)
PARALLEL_12 = "parallel-1-2"  # SP4 (theta3), SP3 (theta1), SP1 (theta2)
GENERAL = "general"  # SP5
PRISMATIC = "rrp"  # R-R-P with axes 1, 2 meeting: quadratic (d3), SP2 (theta1, theta2)


@dataclass(frozen=True)
class WristArm:
    """Constants of one robot (from :func:`prepare`), all in the chain's base frame at q = 0.

    The running example of this module is the offset-wrist 6R robot shipped with dhlab:

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = prepare(chain_from_robot(dhlab.load_robot("offset_wrist_6r")))
    >>> isinstance(c, WristArm), c.case
    (True, 'general')
    """

    case: str
    h: tuple  # 6 unit axis directions (tuples of 3 floats)
    o: tuple  # points o1, o2, o3 on axes 1-3
    meet: tuple  # o12 or o23 where two arm axes meet, else None
    c0: tuple  # wrist centre
    b: tuple  # wrist centre to the tool origin, in last-frame coordinates: p = p_c + R b
    twists: tuple  # (cos, sin) of alpha1, alpha2, alpha3
    c3: float  # cos, sin of theta3 (the constant of a prismatic joint 3)
    s3: float
    wrist: tuple  # cos alpha4, sin alpha4, cos alpha5, sin alpha5
    cb: float  # cos, sin of alpha6
    sb: float
    offsets: tuple  # DH offsets: full joint value = POE angle + offset
    sp5_w: tuple  # subproblem 5's terms of w = (o3 - o2) + R(h3, q3)(c0 - o3), constant (general case only)
    tol: float  # acceptance tolerance for the wrist centre (metres)
    sp5_fast: tuple = None  # general case: o1 - o2, o3 - o2 and the Rodrigues parts (a, b, c) of R(h3, q3)(c0 - o3)
    sp5_dots: tuple = (
        None  # general case: k1 . h2, h2 . p0, k1 . p0, p0 . p0 (k1 = -h1, p0 = o1 - o2), see _arm_general
    )


def _wrist_rules(chain):
    rules = Rules()
    for k in (4, 5):
        text = f"a_{k} = {fmt(chain.a[k - 1], 'm')}, alpha_{k} = {deg(chain.alpha[k - 1])}"
        rules.check(
            chain.INT(k),
            f"axes {k} and {k + 1} intersect ({text})",
            f"axes {k} and {k + 1} are parallel ({text}): not a spherical wrist"
            if chain.PAR(k)
            else f"axes {k} and {k + 1} do not intersect ({text}, need a_{k} = 0)",
        )
    rules.check(
        chain.zero_length(chain.d[4]),
        "axes 4, 5, 6 meet in one point, the wrist centre (d_5 = 0)",
        f"axes 4, 5, 6 do not meet in one point (d_5 = {fmt(chain.d[4], 'm')}, need 0)",
    )
    return rules


def _line_distance(h, r, x):
    """Distance of the point x from the line through r along unit h."""
    return _norm(_cross(h, _sub(x, r)))


def _geometry(chain):
    arm = poe_from_dh(chain.a, chain.alpha, chain.d, chain.theta, chain.types)
    H = [tuple(arm.H[:, i].tolist()) for i in range(6)]
    pts = arm.points()
    o = [tuple(pts[:, i].tolist()) for i in range(6)]
    return arm, H, o


def _meeting_point(h1, r1, h2, r2):
    """The point where two intersecting, non-parallel lines meet (midpoint of the feet of their common normal)."""
    f1, f2 = common_normal(h1, r1, h2, r2)
    return tuple((0.5 * (f1 + f2)).tolist())


def _case(chain):
    """(case, reasons) for the positioning arm, or (None, failed reasons)."""
    if chain.types[:3] == "RRP":
        if not chain.INT(1):
            return None, [
                f"an R-R-P positioning arm needs axes 1 and 2 to intersect (a_1 = {fmt(chain.a[0], 'm')}, "
                f"alpha_1 = {deg(chain.alpha[0])}, need a_1 = 0 and alpha_1 not 0° or 180°)"
            ]
        return PRISMATIC, [
            f"axes 1 and 2 intersect (a_1 = 0, alpha_1 = {deg(chain.alpha[0])}): d3 from the distance "
            "of the wrist centre to their common point (a quadratic), theta1 and theta2 by subproblem 2"
        ]
    if chain.PAR(1) and chain.PAR(2):
        return None, ["axes 1, 2 and 3 are parallel: the arm moves the wrist centre in a plane only"]
    _, H, o = _geometry(chain)
    c0 = _meeting_point(H[3], o[3], H[4], o[4])
    dist3 = _line_distance(H[2], o[2], c0)
    if chain.zero_length(dist3):
        return None, [
            "the wrist centre lies on axis 3, so joint 3 does not move it "
            f"(a_3 = {fmt(chain.a[2], 'm')}, d_4 sin alpha_3 = {fmt(chain.d[3] * math.sin(chain.alpha[2]), 'm')})"
        ]
    off3 = f"the wrist centre is {fmt(dist3, 'm')} from axis 3 (sqrt(a_3^2 + (d_4 sin alpha_3)^2))"
    if chain.PAR(1) and chain.zero_length(chain.a[0]):
        return None, ["axes 1 and 2 are the same line (a_1 = 0, alpha_1 = 0° or 180°)"]
    if chain.PAR(2) and chain.zero_length(chain.a[1]):
        return None, ["axes 2 and 3 are the same line (a_2 = 0, alpha_2 = 0° or 180°)"]
    if chain.INT(1) and chain.INT(2) and chain.zero_length(chain.d[1]):
        return None, [
            "axes 1, 2 and 3 meet in one point (a_1 = a_2 = d_2 = 0): the wrist centre keeps its distance from it"
        ]
    if chain.INT(1):
        return SHOULDER_FIRST, [
            off3,
            f"axes 1 and 2 intersect (a_1 = 0, alpha_1 = {deg(chain.alpha[0])}): theta3 by "
            "subproblem 3 (distance from their common point to the wrist centre), theta1 and "
            "theta2 by subproblem 2",
        ]
    if chain.INT(2):
        return ELBOW_FIRST, [
            off3,
            f"axes 2 and 3 intersect (a_2 = 0, alpha_2 = {deg(chain.alpha[1])}): theta1 by "
            "subproblem 3, theta2 and theta3 by subproblem 2",
        ]
    if chain.PAR(2):
        return PARALLEL_23, [
            off3,
            f"axes 2 and 3 are parallel (alpha_2 = {deg(chain.alpha[1])}): theta1 by subproblem 4, "
            "theta3 by subproblem 3, theta2 by subproblem 1",
        ]
    if chain.PAR(1):
        return PARALLEL_12, [
            off3,
            f"axes 1 and 2 are parallel (alpha_1 = {deg(chain.alpha[0])}): theta3 by subproblem 4, "
            "theta1 by subproblem 3, theta2 by subproblem 1",
        ]
    return GENERAL, [
        off3,
        "axes 1, 2, 3: no two meet or are parallel: theta1, theta2, theta3 by subproblem 5 (a quartic, closed form)",
    ]


def recognise(chain):
    """Spherical wrist (axes 4, 5, 6 meet in a point) after an R-R-R (or R-R-P) positioning arm; see the module docstring.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 5)
    """
    if chain.n != 6 or chain.types not in ("RRRRRR", "RRPRRR"):
        return False, [
            f"needs 6 joints RRRRRR or RRPRRR (a positioning arm and a revolute wrist), got {chain.n} "
            f"joints {chain.types}"
        ]
    rules = _wrist_rules(chain)
    if rules.failed:
        return rules.result()
    case, why = _case(chain)
    if case is None:
        return False, why
    return rules.extend(why).result()


def prepare(chain):
    """The :class:`WristArm` constants of a recognised chain.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> chain = chain_from_robot(arm)
    >>> from dhlab.ik.geometry import is_frozen
    >>> c = prepare(chain)
    >>> c.case, c.meet, c.b[2], is_frozen(c)
    ('general', None, 0.08, True)
    """
    case, _ = _case(chain)
    arm, H, o = _geometry(chain)
    c0 = _meeting_point(H[3], o[3], H[4], o[4])
    meet = None
    if case in (SHOULDER_FIRST, PRISMATIC):
        meet = _meeting_point(H[0], o[0], H[1], o[1])
    elif case == ELBOW_FIRST:
        meet = _meeting_point(H[1], o[1], H[2], o[2])
    R6T = arm.R_nT
    tool = tuple(arm.P.sum(axis=1).tolist())
    b = tuple((R6T.T @ np.subtract(tool, c0)).tolist())
    offsets = tuple(d if t == "P" else th for t, d, th in zip(chain.types, chain.d, chain.theta))
    scale = max(1.0, sum(abs(v) for v in chain.a) + sum(abs(v) for v in chain.d))
    al = chain.alpha
    return WristArm(
        case,
        tuple(H),
        tuple(o[:3]),
        meet,
        c0,
        b,
        tuple((math.cos(v), math.sin(v)) for v in al[:3]),
        math.cos(chain.theta[2]),
        math.sin(chain.theta[2]),
        (math.cos(al[3]), math.sin(al[3]), math.cos(al[4]), math.sin(al[4])),
        math.cos(al[5]),
        math.sin(al[5]),
        offsets,
        _sp5_terms(_sub(o[2], o[1]), _sub(c0, o[2]), H[2], H[1]) if case == GENERAL else None,
        ACCEPT * scale,
        (_sub(o[0], o[1]), _sub(o[2], o[1]), _parts(H[2], _sub(c0, o[2]))) if case == GENERAL else None,
        _sp5_dots(H[0], H[1], _sub(o[0], o[1])) if case == GENERAL else None,
    )


def _sp5_dots(h1, h2, p0):
    """The dot products of subproblem 5's first terms that do not depend on the target (:attr:`WristArm.sp5_dots`)."""
    k1 = (-h1[0], -h1[1], -h1[2])
    return _dot(k1, h2), _dot(h2, p0), _dot(k1, p0), _dot(p0, p0)


def _parts(h, x):
    """The 9 floats (a, b, c) of :math:`R(h, \\theta) x = a + \\cos\\theta\\, b + \\sin\\theta\\, c` (Rodrigues):
    :math:`a = (h \\cdot x) h`, :math:`b = x - a`, :math:`c = h \\times x`, for a constant x."""
    hx = _dot(h, x)
    a = (hx * h[0], hx * h[1], hx * h[2])
    return a + _sub(x, a) + _cross(h, x)


# ------------------------------------------------------------------------ the arm
def _back(h, q, x):
    """:math:`R(h, q)^T x`."""
    return _rotate(h, math.cos(q), -math.sin(q), x)


def _about(h, o, q, x):
    """:math:`T(x) = o + R(h, q)(x - o)`: x turned about the line through o along h."""
    return _add(o, _rotate(h, math.cos(q), math.sin(q), _sub(x, o)))


def _arm_point(k, q1, q2, q3):
    """The wrist centre :math:`T_1 T_2 T_3 (c_0)` of the positioning arm."""
    h, o = k.h, k.o
    x = _axpy(q3, h[2], k.c0) if k.case == PRISMATIC else _about(h[2], o[2], q3, k.c0)
    return _about(h[0], o[0], q1, _about(h[1], o[1], q2, x))


def _signs(values):
    return list(zip(values, ("+", "-")))


def _unit(v):
    n = _norm(v)
    return (v[0] / n, v[1] / n, v[2] / n) if n > 0.0 else v


def _axis1_free(k, pc):
    """The wrist centre lies on axis 1: theta1 does not move it."""
    return _line_distance(k.h[0], k.o[0], pc) <= k.tol


_ON_AXIS1 = "shoulder singular (the wrist centre is on axis 1): theta1 is free; theta1 = 0 chosen"
_EDGE = "at the edge of the workspace: two arm solutions coincide"


def _then_sp2(k, pc, meet, v, q3, labels, note, out):
    """Shoulder-first step 2: :math:`R(-h_1, q_1)(p_c - o_{12}) = R(h_2, q_2)\\, v` (SP2)."""
    h1, h2 = k.h[0], k.h[1]
    w = _sub(pc, meet)
    if _norm(v) == 0.0 or _norm(w) == 0.0:
        return
    if _axis1_free(k, pc):
        q1 = -k.offsets[0]
        out.append((q1, _sp1(v, _back(h1, q1, w), h2), q3, dict(labels, shoulder="+"), note or _ON_AXIS1))
        return
    pairs, exact = _sp2(_unit(w), _unit(v), (-h1[0], -h1[1], -h1[2]), h2)
    for (q1, q2), sign in _signs(pairs):
        out.append((q1, q2, q3, dict(labels, shoulder=sign), note or (None if exact and len(pairs) == 2 else _EDGE)))


def _arm_shoulder_first(k, pc):
    h3, o3 = k.h[2], k.o[2]
    meet = k.meet
    A, B, C = _sp3_coefficients(_sub(k.c0, o3), _sub(meet, o3), h3, _norm(_sub(pc, meet)))
    q3s, exact = sinusoid(A, B, C)
    note = None if exact and len(q3s) == 2 else _EDGE
    out = []
    for q3, sign in _signs(q3s):
        v = _sub(_about(h3, o3, q3, k.c0), meet)
        _then_sp2(k, pc, meet, v, q3, {"elbow": sign}, note, out)
    return out


def _arm_prismatic(k, pc):
    h3, meet = k.h[2], k.meet
    v0 = _sub(k.c0, meet)
    D = _norm(_sub(pc, meet))
    hv = _dot(h3, v0)
    gap = hv * hv - _dot(v0, v0) + D * D
    roots = [-hv + math.sqrt(gap), -hv - math.sqrt(gap)] if gap > 0.0 else [-hv]
    note = None if len(roots) == 2 else _EDGE
    out = []
    for d3, sign in _signs(roots):
        _then_sp2(k, pc, meet, _axpy(d3, h3, v0), d3, {"d3": sign}, note, out)
    return out


def _arm_elbow_first(k, pc):
    (h1, h2, h3), o1, meet = k.h[:3], k.o[0], k.meet
    r = _sub(pc, o1)
    A, B, C = _sp3_coefficients(r, _sub(meet, o1), (-h1[0], -h1[1], -h1[2]), _norm(_sub(k.c0, meet)))
    if _axis1_free(k, pc):
        q1s, exact, note = [-k.offsets[0]], True, _ON_AXIS1
    else:
        q1s, exact = sinusoid(A, B, C)
        note = None if exact and len(q1s) == 2 else _EDGE
    out = []
    p2 = _unit(_sub(k.c0, meet))
    for q1, sign in _signs(q1s):
        y = _sub(_add(_back(h1, q1, r), o1), meet)
        if _norm(y) == 0.0:
            continue
        pairs, ok = _sp2(_unit(y), p2, (-h2[0], -h2[1], -h2[2]), h3)
        for (q2, q3), el in _signs(pairs):
            out.append(
                (q1, q2, q3, {"shoulder": sign, "elbow": el}, note or (None if ok and len(pairs) == 2 else _EDGE))
            )
    return out


def _last_two(k, pc, q1, labels, note):
    """theta2, theta3 for a given theta1 (axes 2, 3 not meeting): SP4 on the h2 component, SP1 for theta2."""
    (h1, h2, h3), (o1, o2, o3) = k.h[:3], k.o
    z = _sub(_add(_back(h1, q1, _sub(pc, o1)), o1), o2)
    p3 = _sub(k.c0, o3)
    if k.case == PARALLEL_23:  # h2 . w is constant: the length fixes theta3 (SP3)
        A, B, C = _sp3_coefficients(p3, _sub(o2, o3), h3, _norm(z))
    else:
        A, B, C = _sp4_coefficients(h2, p3, h3, _dot(h2, _sub(z, _sub(o3, o2))))
    q3s, exact = sinusoid(A, B, C)
    out = []
    for q3, sign in _signs(q3s):
        v = _sub(_about(h3, o3, q3, k.c0), o2)
        out.append(
            (q1, _sp1(v, z, h2), q3, dict(labels, elbow=sign), note or (None if exact and len(q3s) == 2 else _EDGE))
        )
    return out


def _arm_parallel_23(k, pc):
    (h1, h2), o1 = k.h[:2], k.o[0]
    r = _sub(pc, o1)
    if _axis1_free(k, pc):
        return _last_two(k, pc, -k.offsets[0], {"shoulder": "+"}, _ON_AXIS1)
    A, B, C = _sp4_coefficients(h2, r, (-h1[0], -h1[1], -h1[2]), _dot(h2, _sub(k.c0, o1)))
    q1s, exact = sinusoid(A, B, C)
    note = None if exact and len(q1s) == 2 else _EDGE
    out = []
    for q1, sign in _signs(q1s):
        out += _last_two(k, pc, q1, {"shoulder": sign}, note)
    return out


def _arm_parallel_12(k, pc):
    (h1, h2, h3), (o1, o2, o3) = k.h[:3], k.o
    p3 = _sub(k.c0, o3)
    A, B, C = _sp4_coefficients(h1, p3, h3, _dot(h1, _sub(pc, o3)))
    q3s, exact = sinusoid(A, B, C)
    note = None if exact and len(q3s) == 2 else _EDGE
    r = _sub(pc, o1)
    free = _axis1_free(k, pc)
    out = []
    for q3, el in _signs(q3s):
        v = _sub(_about(h3, o3, q3, k.c0), o2)
        if free:
            q1s, ok, why = [-k.offsets[0]], True, _ON_AXIS1
        else:
            A1, B1, C1 = _sp3_coefficients(r, _sub(o2, o1), (-h1[0], -h1[1], -h1[2]), _norm(v))
            q1s, ok = sinusoid(A1, B1, C1)
            why = note or (None if ok and len(q1s) == 2 else _EDGE)
        for q1, sh in _signs(q1s):
            z = _sub(_add(_back(h1, q1, r), o1), o2)
            out.append((q1, _sp1(v, z, h2), q3, {"shoulder": sh, "elbow": el}, why))
    return out


def _arm_general(k, pc):
    (h1, h2, h3), (o1, _, o3) = k.h[:3], k.o
    p1 = _sub(pc, o1)
    k1 = (-h1[0], -h1[1], -h1[2])
    x0, x1, x2 = k1[1] * p1[2] - k1[2] * p1[1], k1[2] * p1[0] - k1[0] * p1[2], k1[0] * p1[1] - k1[1] * p1[0]
    if math.sqrt(x0 * x0 + x1 * x1 + x2 * x2) <= k.tol:  # _axis1_free: |k1 x p1| = |h1 x (pc - o1)|
        return [
            s[:3] + ({"arm": "1" if s[3]["elbow"] == "+" else "2"}, s[4])
            for s in _last_two(k, pc, -k.offsets[0], {}, _ON_AXIS1)
        ]
    p0, p2, parts = k.sp5_fast
    # subproblem 5's first terms (subproblems._sp5_terms) with the robot's dot products from prepare;
    # k1 . p1 and k1 x p1 (above) are shared with theta2 below
    k12, k2p0, k1p0, p0p0 = k.sp5_dots
    kp = k1[0] * p1[0] + k1[1] * p1[1] + k1[2] * p1[2]
    b = kp * k1p0
    first = (
        (
            kp * k12 + k2p0,
            (h2[0] * p1[0] + h2[1] * p1[1] + h2[2] * p1[2]) - kp * k12,
            h2[0] * x0 + h2[1] * x1 + h2[2] * x2,
        ),
        (
            p0p0 + (p1[0] * p1[0] + p1[1] * p1[1] + p1[2] * p1[2]) + 2.0 * b,
            2.0 * ((p0[0] * p1[0] + p0[1] * p1[1] + p0[2] * p1[2]) - b),
            2.0 * (p0[0] * x0 + p0[1] * x1 + p0[2] * x2),
        ),
    )
    try:
        pairs = _two_sinusoids(first, k.sp5_w, "sp5")
        if any(d for _, _, d in pairs):  # a near-double root: subproblem 5 checks its equation
            sols = _sp5(p0, p1, p2, _sub(k.c0, o3), k1, h2, h3, k.sp5_w)
        else:
            sols = _sp5_theta2(p0, p1, p2, parts, k1, h2, pairs, kp, (x0, x1, x2))
    except ValueError:  # a degenerate instance of this target: no isolated solutions
        return []
    sols.sort(key=_theta1_key)
    return [(q1, q2, q3, {"arm": _ARM_LABELS[i]}, None) for i, (q1, q2, q3) in enumerate(sols)]


_ARM_LABELS = ("1", "2", "3", "4")


def _theta1_key(row):
    """The sort key of the quartic's arm solutions (and three-parallel's pairs): theta1 (``row[0]``)
    wrapped to (-pi, pi], the order of the ``arm`` labels.

    >>> [_theta1_key(r) for r in [(0.5, 1.0), (7.0, 1.0)]] == [0.5, 7.0 - 2 * math.pi]
    True
    """
    return _remainder(row[0], _TWO_PI)


_remainder = math.remainder


def _sp5_theta2(p0, p1, p2, parts, k1, h2, pairs, kp, x):
    """Subproblem 5's theta2 (:func:`dhlab.ik.subproblems._sp5`) written out, for each (t1, t3) of ``pairs``:
    SP1 turning :math:`w = p_2 + R(h_3, t_3) p_3` (from its Rodrigues parts) onto :math:`u = p_0 + R(k_1, t_1) p_1`
    about h2. ``kp`` = :math:`k_1 \\cdot p_1` and ``x`` = :math:`k_1 \\times p_1` (the same for every pair).
    Returns the (t1, theta2, t3) rows."""
    cos, sin = math.cos, math.sin
    k10, k11, k12 = k1
    p10, p11, p12 = p1
    x0, x1, x2 = x
    g0, g1, g2 = p0
    h20, h21, h22 = h2
    a0, a1, a2 = p2[0] + parts[0], p2[1] + parts[1], p2[2] + parts[2]
    _, _, _, b0, b1, b2, c0, c1, c2 = parts
    out = []
    for t1, t3, _ in pairs:
        c, s = cos(t1), sin(t1)
        vk = (1.0 - c) * kp
        u0 = g0 + c * p10 + s * x0 + vk * k10
        u1 = g1 + c * p11 + s * x1 + vk * k11
        u2 = g2 + c * p12 + s * x2 + vk * k12
        c, s = cos(t3), sin(t3)
        w0 = a0 + c * b0 + s * c0
        w1 = a1 + c * b1 + s * c1
        w2 = a2 + c * b2 + s * c2
        kw = h20 * w0 + h21 * w1 + h22 * w2
        q2 = math.atan2(
            u0 * (h21 * w2 - h22 * w1) + u1 * (h22 * w0 - h20 * w2) + u2 * (h20 * w1 - h21 * w0),
            u0 * (w0 - kw * h20) + u1 * (w1 - kw * h21) + u2 * (w2 - kw * h22),
        )
        out.append((t1, q2, t3))
    return out


_ARM = {
    SHOULDER_FIRST: _arm_shoulder_first,
    ELBOW_FIRST: _arm_elbow_first,
    PARALLEL_23: _arm_parallel_23,
    PARALLEL_12: _arm_parallel_12,
    GENERAL: _arm_general,
    PRISMATIC: _arm_prismatic,
}


# ------------------------------------------------------------------------ the wrist
_WRIST_SINGULAR = (
    "wrist singular (axis 6 in line with axis 4): theta4 and theta6 are free, only their combination "
    "is fixed; theta4 = 0 chosen"
)


def _wrist_singular(W, c5, ca4, sa4, ca5, sa5):
    """theta5 and theta6 of the wrist-singular representative (axis 6 in line with axis 4: theta4 = 0),
    theta6 from the rest (SP1); W as in step 3 (9 floats, row by row)."""
    t5 = math.atan2(0.0, c5)
    n = rotate_back(rotate_back(W, 1.0, 0.0, ca4, sa4), math.cos(t5), math.sin(t5), ca5, sa5)
    return t5, math.atan2(n[3], n[0])


def solve(consts, T):
    """All candidates (up to 8) for the pose T (4, 4) of the chain's last frame: (values, branch, singular) rows.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> chain = chain_from_robot(arm)
    >>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in cands)
    (4, None, True)
    """
    return solve_rows(consts, T.tolist())


def solve_rows(consts, rows, wrap=False):
    """:func:`solve` for T given as its 4 rows of floats; with ``wrap=True`` every angle comes as
    :math:`\\operatorname{remainder}(\\theta_i, 2\\pi)` (the fast path of :func:`dhlab.ik.solve`).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> c = prepare(chain_from_robot(arm))
    >>> T = arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    >>> rows, reason = solve_rows(c, T.tolist(), wrap=True)
    >>> len(rows) == len(solve(c, T)[0]), all(np.allclose(arm.fk(values), T, atol=1e-9) for values, _, _ in rows)
    (True, True)
    """
    k = consts
    (r11, r12, r13, px), (r21, r22, r23, py), (r31, r32, r33, pz), _ = rows
    b0, b1, b2 = k.b
    pc = (
        px - (r11 * b0 + r12 * b1 + r13 * b2),
        py - (r21 * b0 + r22 * b1 + r23 * b2),
        pz - (r31 * b0 + r32 * b1 + r33 * b2),
    )
    arm = _ARM[k.case](k, pc)
    # step 3 written out on floats (the hot path): Rb = R Rx(-alpha6) (wrist.rotated_target), then
    # M1, M2 and W = (Rz(theta_i) Rx(alpha_i))^T ... Rb (wrist.rotate_back), W only in the entries
    # the wrist needs unless it is (nearly) singular
    cb, sb = k.cb, k.sb
    m12, m13 = cb * r12 - sb * r13, sb * r12 + cb * r13
    m22, m23 = cb * r22 - sb * r23, sb * r22 + cb * r23
    m32, m33 = cb * r32 - sb * r33, sb * r32 + cb * r33
    (ca1, sa1), (ca2, sa2), (ca3, sa3) = k.twists
    ca4, sa4, ca5, sa5 = k.wrist
    k45, s45, ca4sa5, sa4ca5 = ca4 * ca5, sa4 * sa5, ca4 * sa5, sa4 * ca5
    o1, o2, o3 = k.offsets[:3]
    prismatic = k.case == PRISMATIC
    cos, sin, atan2, hypot, sqrt, rem = math.cos, math.sin, math.atan2, math.hypot, math.sqrt, math.remainder
    tol = k.tol
    out = []
    reached = False
    last = None
    for q1, q2, q3, labels, note in arm:
        if note is not None:  # an edge or singular solution: check it reaches p_c (subproblem 5 checks its own)
            if _norm(_sub(_arm_point(k, q1, q2, q3), pc)) > tol:
                continue
        reached = True
        t1, t2, t3 = q1 + o1, q2 + o2, q3 + o3
        if t1 != last:  # M1 = (Rz(theta1) Rx(alpha1))^T Rb
            c, s = cos(t1), sin(t1)
            u1, u2, u3 = c * r21 - s * r11, c * m22 - s * m12, c * m23 - s * m13
            n11, n12, n13 = c * r11 + s * r21, c * m12 + s * m22, c * m13 + s * m23
            n21, n22, n23 = ca1 * u1 + sa1 * r31, ca1 * u2 + sa1 * m32, ca1 * u3 + sa1 * m33
            n31, n32, n33 = ca1 * r31 - sa1 * u1, ca1 * m32 - sa1 * u2, ca1 * m33 - sa1 * u3
            last = t1
        c, s = cos(t2), sin(t2)  # M2 = (Rz(theta2) Rx(alpha2))^T M1
        u1, u2, u3 = c * n21 - s * n11, c * n22 - s * n12, c * n23 - s * n13
        l11, l12, l13 = c * n11 + s * n21, c * n12 + s * n22, c * n13 + s * n23
        l21, l22, l23 = ca2 * u1 + sa2 * n31, ca2 * u2 + sa2 * n32, ca2 * u3 + sa2 * n33
        l31, l32, l33 = ca2 * n31 - sa2 * u1, ca2 * n32 - sa2 * u2, ca2 * n33 - sa2 * u3
        c3, s3 = (k.c3, k.s3) if prismatic else (cos(t3), sin(t3))  # W = (Rz(theta3) Rx(alpha3))^T M2
        u1, u2, u3 = c3 * l21 - s3 * l11, c3 * l22 - s3 * l12, c3 * l23 - s3 * l13
        w13, w23, w33 = c3 * l13 + s3 * l23, ca3 * u3 + sa3 * l33, ca3 * l33 - sa3 * u3
        w31, w32 = ca3 * l31 - sa3 * u1, ca3 * l32 - sa3 * u2
        # the wrist (step 3): SP4 for cos theta5, the two signs of sin theta5, SP1 for theta4 and theta6
        c5 = (k45 - w33) / s45
        y = -(ca4sa5 * c5 + sa4ca5)
        rho = hypot(w13, w23)
        if wrap:
            f1, f2, f3 = rem(t1, _TWO_PI), rem(t2, _TWO_PI), t3 if prismatic else rem(t3, _TWO_PI)
        if not rho > NEAR_SINGULAR:  # all of W: for theta6 from it, or the singular representative
            W = rotate_back((l11, l12, l13, l21, l22, l23, l31, l32, l33), c3, s3, ca3, sa3)
            if rho < WRIST_SINGULAR:  # axis 6 in line with axis 4: theta4 = 0, theta6 from the rest (SP1)
                t5, t6 = _wrist_singular(W, c5, ca4, sa4, ca5, sa5)
                sing = "; ".join(s for s in (note, _WRIST_SINGULAR) if s)
                values = [f1, f2, f3, 0.0, rem(t5, _TWO_PI), rem(t6, _TWO_PI)] if wrap else [t1, t2, t3, 0.0, t5, t6]
                out.append((values, {**labels, "wrist": "noflip"}, sing))
                continue
        ay = abs(y)
        gap = (rho - ay) * (rho + ay)  # (sin(alpha5) sin(theta5))^2
        if gap < -1e-15:
            continue  # the wrist cannot reach this orientation
        x = sqrt(gap) if gap > 0.0 else 0.0
        phi = atan2(w23, w13)
        for xs in (x, -x) if x > 0.0 else (x,):
            s5 = xs / sa5
            t5 = atan2(s5, c5)
            t4 = phi - atan2(y, xs)  # SP1: Rz(theta4) turns (x, y) onto (w13, w23)
            if rho > NEAR_SINGULAR:
                r1, r2 = s5 * sa4, ca5 * c5 * sa4 + sa5 * ca4  # row 3 of W = (r1, r2, r3) Rz(theta6) (SP1)
                t6 = atan2(r2 * w31 - r1 * w32, r1 * w31 + r2 * w32)
            else:  # near the singularity theta4 is inaccurate: theta6 from all of W, which compensates it
                n = rotate_back(rotate_back(W, cos(t4), sin(t4), ca4, sa4), cos(t5), sin(t5), ca5, sa5)
                t6 = atan2(n[3], n[0])
            values = (
                [f1, f2, f3, rem(t4, _TWO_PI), rem(t5, _TWO_PI), rem(t6, _TWO_PI)] if wrap else [t1, t2, t3, t4, t5, t6]
            )
            out.append((values, {**labels, "wrist": "noflip" if s5 > 0.0 else "flip"}, note))
    if out:
        return out, None
    if not reached:
        return [], "the wrist centre is out of reach of the positioning arm (axes 1-3)"
    return [], "the wrist cannot reach this orientation (its axes are not all perpendicular)"


def branches(consts):
    """The branch labels of :func:`solve_batch`'s slots, arm branches x (noflip, flip).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> labels = branches(prepare(chain_from_robot(dhlab.load_robot("offset_wrist_6r"))))
    >>> len(labels), labels[:2]
    (8, [{'arm': '1', 'wrist': 'noflip'}, {'arm': '1', 'wrist': 'flip'}])
    """
    arms = {
        SHOULDER_FIRST: [{"elbow": e, "shoulder": s} for e in "+-" for s in "+-"],
        PRISMATIC: [{"d3": e, "shoulder": s} for e in "+-" for s in "+-"],
        ELBOW_FIRST: [{"shoulder": s, "elbow": e} for s in "+-" for e in "+-"],
        PARALLEL_23: [{"shoulder": s, "elbow": e} for s in "+-" for e in "+-"],
        PARALLEL_12: [{"shoulder": s, "elbow": e} for s in "+-" for e in "+-"],
        GENERAL: [{"arm": str(i)} for i in range(1, 5)],
    }[consts.case]
    return [dict(a, wrist=w) for a in arms for w in ("noflip", "flip")]


def solve_batch(consts, T):
    """:func:`solve` for T (N, 4, 4): (values (N, 8, 6), valid (N, 8), branches); see :func:`solve_batch_marked`.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> values, valid, branches = solve_batch(prepare(chain_from_robot(arm)), arm.fk([[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]]))
    >>> values.shape, len(branches), all(np.allclose(arm.fk(v), arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), atol=1e-9) for v in values[0][valid[0]])
    ((1, 8, 6), 8, True)
    """
    return solve_batch_marked(consts, T)[:3]


def solve_batch_marked(consts, T):
    """:func:`solve_batch` and an (N,) mask of the poses the pipeline must take from :func:`solve`.

    Vectorised in blocks of :data:`~dhlab.ik.batching.BLOCK` poses (:func:`_block`); the poses where the scalar path takes a
    special step (a singular or edge pose, a double root, a doubtful quartic root) are solved by
    the scalar :func:`solve` instead, so both paths give the same solutions in the same slots, and
    marked when one is flagged or two coincide (:func:`dhlab.ik.batching.redo_scalar`). A pose
    with fewer than 8 solutions (a quartic with 2 real roots, a branch out of reach) stays on the
    batch path.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), arm.fk([-0.5, 0.4, -0.3, 1.0, -0.7, 0.2])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 8, 6), [4, 8])
    >>> all(np.allclose(arm.fk(v), T[0], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    return in_blocks(_marked_block, consts, T)


def _marked_block(consts, T):
    """:func:`solve_batch_marked` on one block: :func:`_block`, then its poses to redo by :func:`solve`."""
    values, valid, redo = _block(consts, T)
    labels = branches(consts)
    return values, valid, labels, redo_scalar(solve, consts, T, values, valid, redo, labels)


# ------------------------------------------------------------------------ batch twins of the arm steps
NEAR_EDGE = 1e-6  # a subproblem whose discriminant is within this (relative) of 0: the batch asks the scalar path


def _sinusoid_b(A, B, C):
    """:func:`dhlab.ik.subproblems.sinusoid` on arrays: (plus, minus, ok, near).

    ``ok`` where two distinct exact roots exist; ``near`` where the discriminant :math:`\\rho^2 - C^2` is
    within ``NEAR_EDGE`` (relative) of 0 or the equation is constant: there the scalar path decides.
    """
    phi = np.arctan2(B, A)
    rho = np.sqrt(A * A + B * B)  # (np.hypot costs seven times as much)
    gap = (rho - np.abs(C)) * (rho + np.abs(C))
    half = np.arctan2(np.sqrt(np.maximum(gap, 0.0)), C)
    near = (np.abs(gap) <= NEAR_EDGE * rho * rho) | (rho == 0.0) | ((gap > 0.0) & (half == 0.0))
    return phi + half, phi - half, (gap > 0.0) & ~near, near


def _sinusoid_cs_b(A, B, C):
    """:func:`_sinusoid_b` with the cosines and sines of its two roots: (plus, minus, (cos plus,
    sin plus, cos minus, sin minus), ok, near), without trigonometric calls: with
    :math:`\\phi = \\operatorname{atan2}(B, A)`, :math:`h = \\operatorname{atan2}(r, C)`, :math:`r = \\sqrt{\\rho^2 - C^2}`,
    :math:`\\cos(\\phi \\pm h) = (A C \\mp B r) / \\rho^2` and :math:`\\sin(\\phi \\pm h) = (B C \\pm A r) / \\rho^2`."""
    phi = np.arctan2(B, A)
    rho2 = A * A + B * B
    rho = np.sqrt(rho2)
    gap = (rho - np.abs(C)) * (rho + np.abs(C))
    root = np.sqrt(np.maximum(gap, 0.0))
    half = np.arctan2(root, C)
    near = (np.abs(gap) <= NEAR_EDGE * rho * rho) | (rho == 0.0) | ((gap > 0.0) & (half == 0.0))
    inv = 1.0 / np.where(rho2 > 0.0, rho2, 1.0)
    ac, bc, ar, br = A * C * inv, B * C * inv, A * root * inv, B * root * inv
    return phi + half, phi - half, (ac - br, bc + ar, ac + br, bc - ar), (gap > 0.0) & ~near, near


def _sp1_yx_b(p1, p2, k):
    """:func:`_sp1_b` as the (y, x) of its atan2 (angle = atan2(y, x))."""
    return _dot(p2, _cross(k, p1)), _dot(p2, _axpy(-_dot(k, p1), k, p1))


def _angle_cs(y, x):
    """atan2(y, x) and its cosine and sine, x / r and y / r (1 and 0 at the origin, as atan2(0, 0) = 0)."""
    r = np.sqrt(x * x + y * y)
    zero = r == 0.0
    r = np.where(zero, 1.0, r)
    return np.arctan2(y, x), np.where(zero, 1.0, x / r), y / r


def _turn_parts(parts, c, s):
    """:math:`R(h, \\theta) x = a + \\cos\\theta\\, b + \\sin\\theta\\, c` from the 9 floats (a, b, c) of a constant x."""
    return (
        parts[0] + c * parts[3] + s * parts[6],
        parts[1] + c * parts[4] + s * parts[7],
        parts[2] + c * parts[5] + s * parts[8],
    )


def _sp1_b(p1, p2, k):
    """SP1 on arrays: the angle turning p1 towards p2 about the unit k (floats)."""
    return np.arctan2(_dot(p2, _cross(k, p1)), _dot(p2, _axpy(-_dot(k, p1), k, p1)))


def _unit_b(v):
    n = np.sqrt(_dot(v, v))
    n = np.where(n > 0.0, n, 1.0)
    return (v[0] / n, v[1] / n, v[2] / n)


def _sp2_b(p1, p2, k1, k2):
    """:func:`dhlab.ik.subproblems._sp2` on arrays (unit p1, p2): ((t1, t2) for c > 0, (t1, t2) for c < 0, ok, near)."""
    k12 = _dot(k1, k2)
    w = _cross(k1, k2)
    ww = 1.0 - k12 * k12
    b1, b2 = _dot(k1, p1), _dot(k2, p2)
    a, b = (b1 - k12 * b2) / ww, (b2 - k12 * b1) / ww
    in_plane = _axpy(a, k1, (b * k2[0], b * k2[1], b * k2[2]))
    rest = 1.0 - _dot(in_plane, in_plane)
    c = np.sqrt(np.maximum(rest, 0.0) / ww)
    out = []
    for sign in (1.0, -1.0):
        x = _axpy(sign * c, w, in_plane)
        out.append((_sp1_b(p1, x, k1), _sp1_b(p2, x, k2)))
    near = np.abs(rest) <= NEAR_EDGE
    return out[0], out[1], (rest > 0.0) & ~near, near


def _neg(v):
    return (-v[0], -v[1], -v[2])


def _about_b(h, o, q, x):
    return _add(o, _rotate(h, np.cos(q), np.sin(q), _sub(x, o)))


def _back_b(h, q, x):
    return _rotate(h, np.cos(q), -np.sin(q), x)


def _arms_shoulder_first(k, pc, prismatic=False):
    h1, h2, h3 = k.h[:3]
    w = _sub(pc, k.meet)
    D = np.sqrt(_dot(w, w))
    if prismatic:
        v0 = _sub(k.c0, k.meet)
        hv = _dot(h3, v0)
        gap = hv * hv - _dot(v0, v0) + D * D
        root = np.sqrt(np.maximum(gap, 0.0))
        near = np.abs(gap) <= NEAR_EDGE * (_dot(v0, v0) + D * D)
        firsts, ok3 = (-hv + root, -hv - root), (gap > 0.0) & ~near
    else:
        A, B, C = _sp3_coefficients(_sub(k.c0, k.o[2]), _sub(k.meet, k.o[2]), h3, 0.0)
        plus, minus, ok3, near = _sinusoid_b(A, B, C - 0.5 * D * D)  # C(d) = C(0) - d^2 / 2
        firsts = (plus, minus)
    out, redo = [], near | (D == 0.0)
    for q3 in firsts:
        v = _axpy(q3, h3, _sub(k.c0, k.meet)) if prismatic else _sub(_about_b(h3, k.o[2], q3, k.c0), k.meet)
        first, second, ok, near2 = _sp2_b(_unit_b(w), _unit_b(v), _neg(h1), h2)
        redo = redo | (ok3 & near2)
        out += [(first[0], first[1], q3, ok3 & ok), (second[0], second[1], q3, ok3 & ok)]
    return out, redo


def _arms_elbow_first(k, pc):
    h1, h2, h3 = k.h[:3]
    o1, meet = k.o[0], k.meet
    r = _sub(pc, o1)
    A, B, C = _sp3_coefficients(r, _sub(meet, o1), _neg(h1), float(np.linalg.norm(np.subtract(k.c0, meet))))
    plus, minus, ok1, redo = _sinusoid_b(A, B, C)
    p2 = tuple(v / np.linalg.norm(np.subtract(k.c0, meet)) for v in _sub(k.c0, meet))
    out = []
    for q1 in (plus, minus):
        y = _sub(_add(_back_b(h1, q1, r), o1), meet)
        first, second, ok, near = _sp2_b(_unit_b(y), p2, _neg(h2), h3)
        redo = redo | (ok1 & near)
        out += [(q1, first[0], first[1], ok1 & ok), (q1, second[0], second[1], ok1 & ok)]
    return out, redo


def _arms_parallel_23(k, pc):
    h1, h2, h3 = k.h[:3]
    o1, o2, o3 = k.o
    r = _sub(pc, o1)
    A, B, C = _sp4_coefficients(h2, r, _neg(h1), _dot(h2, _sub(k.c0, o1)))
    plus, minus, ok1, redo = _sinusoid_b(A, B, C)
    p3 = _sub(k.c0, o3)
    A3, B3, C3 = _sp3_coefficients(p3, _sub(o2, o3), h3, 0.0)
    out = []
    for q1 in (plus, minus):
        z = _sub(_add(_back_b(h1, q1, r), o1), o2)
        q3p, q3m, ok, near = _sinusoid_b(A3, B3, C3 - 0.5 * _dot(z, z))
        redo = redo | (ok1 & near)
        for q3 in (q3p, q3m):
            out.append((q1, _sp1_b(_sub(_about_b(h3, o3, q3, k.c0), o2), z, h2), q3, ok1 & ok))
    return out, redo


def _arms_parallel_12(k, pc):
    h1, h2, h3 = k.h[:3]
    o1, o2, o3 = k.o
    p3 = _sub(k.c0, o3)
    A, B, C = _sp4_coefficients(h1, p3, h3, 0.0)
    q3p, q3m, ok3, redo = _sinusoid_b(A, B, C + _dot(h1, _sub(pc, o3)))
    r = _sub(pc, o1)
    A1, B1, C1 = _sp3_coefficients(r, _sub(o2, o1), _neg(h1), 0.0)
    slots = {}
    for e, q3 in enumerate((q3p, q3m)):
        v = _sub(_about_b(h3, o3, q3, k.c0), o2)
        q1p, q1m, ok, near = _sinusoid_b(A1, B1, C1 - 0.5 * _dot(v, v))
        redo = redo | (ok3 & near)
        for s, q1 in enumerate((q1p, q1m)):
            z = _sub(_add(_back_b(h1, q1, r), o1), o2)
            slots[2 * s + e] = (q1, _sp1_b(v, z, h2), q3, ok3 & ok)
    return [slots[i] for i in range(4)], redo


def _arms_general(k, pc):
    (h1, h2, h3), (o1, o2, o3) = k.h[:3], k.o
    k1 = _neg(h1)
    p0, p1 = _sub(o1, o2), _sub(pc, o1)
    t1, t3, (c1, s1, c3, s3), ok, doubtful, degenerate = _two_sinusoids_batch(_sp5_terms(p0, p1, k1, h2), k.sp5_w)
    redo = degenerate | doubtful.any(axis=0)
    u = _add(p0, _rotate(k1, c1, s1, p1))
    w = _add(_sub(o3, o2), _rotate(h3, c3, s3, _sub(k.c0, o3)))
    t2, c2, s2 = _angle_cs(*_sp1_yx_b(w, u, h2))
    t1, t2, t3, ok, c1, s1, c2, s2, c3, s3 = _reorder(_theta1_order(t1, ok), (t1, t2, t3, ok, c1, s1, c2, s2, c3, s3))
    return [(t1[a], t2[a], t3[a], ok[a], (c1[a], s1[a], c2[a], s2[a], c3[a], s3[a])) for a in range(4)], redo


def _theta1_order(t1, ok):
    """The slot order of the 4 roots (4, N) of a batch quartic: by theta1 wrapped to (-pi, pi], as
    the scalar path sorts them (``math.remainder``), the roots that are no solution last; as flat
    indices into a C-contiguous (4, N) array (see :func:`_reorder`)."""
    x = t1 + math.pi
    key = np.where(ok, x - (2 * math.pi) * np.floor(x / (2 * math.pi)), np.inf)
    order = np.argsort(key, axis=0, kind="stable")
    order *= key.shape[1]
    order += np.arange(key.shape[1])
    return order.ravel()


def _reorder(flat, arrays):
    """Each (4, N) array in the slot order of :func:`_theta1_order` (a gather: cheaper than np.take_along_axis)."""
    return [np.ascontiguousarray(a).reshape(-1)[flat].reshape(a.shape) for a in arrays]


def _offset_cs(cs, off):
    """(cos, sin) of q_i + off_i for i = 1..3 from those of q_i (cs: c1, s1, c2, s2, c3, s3) and the constant offsets."""
    out = []
    for i in range(3):
        c, s = cs[2 * i], cs[2 * i + 1]
        if off[i]:
            co, so = math.cos(off[i]), math.sin(off[i])
            c, s = c * co - s * so, s * co + c * so
        out += [c, s]
    return out


def _block(k, T):
    """One vectorised block: (values (N, 8, 6), valid (N, 8), redo (N,)) for T (N, 4, 4).

    The steps of :func:`solve` on arrays: the wrist centre, the positioning arm of the robot's case
    (the arm solutions in the slot order of :func:`branches`), then the wrist. ``redo`` marks the
    poses the scalar path must solve: the wrist centre on axis 1, a subproblem at a tangent or with
    no exact solution (an edge), a degenerate or doubtful SP5 root, a wrist at or near its
    singularity (``NEAR_SINGULAR``) or with a double root.
    """
    R, p = split_pose(T)
    N = R.shape[2]
    b = k.b
    pc = tuple(p[i] - (R[i, 0] * b[0] + R[i, 1] * b[1] + R[i, 2] * b[2]) for i in range(3))
    h1 = k.h[0]
    r1 = _cross(h1, _sub(pc, k.o[0]))
    redo = np.sqrt(_dot(r1, r1)) <= k.tol  # the wrist centre on axis 1
    if k.case == GENERAL:
        arms, again = _arms_general(k, pc)
    elif k.case in (SHOULDER_FIRST, PRISMATIC):
        arms, again = _arms_shoulder_first(k, pc, k.case == PRISMATIC)  # (elbow +: shoulder +, -), (elbow -: ...)
    else:
        arms, again = {ELBOW_FIRST: _arms_elbow_first, PARALLEL_23: _arms_parallel_23, PARALLEL_12: _arms_parallel_12}[
            k.case
        ](k, pc)
    redo |= again
    off = k.offsets
    Rb = rotated_target(tuple(R[i, j] for i in range(3) for j in range(3)), k.cb, k.sb)
    (ca1, sa1), (ca2, sa2), (ca3, sa3) = k.twists
    ca4, sa4, ca5, sa5 = k.wrist
    values = np.empty((8, 6, N))  # structure of arrays: values[slot, joint] is a contiguous (N,) row
    valid = np.empty((8, N), dtype=bool)
    for a, (q1, q2, q3, ok, *cs) in enumerate(arms):
        th1, th2, th3 = q1 + off[0], q2 + off[1], q3 + off[2]
        if cs:  # the cosines and sines of the POE angles came with them: turned by the offsets
            c1, s1, c2, s2, c3, s3 = _offset_cs(cs[0], off)
        else:
            c1, s1, c2, s2, c3, s3 = np.cos(th1), np.sin(th1), np.cos(th2), np.sin(th2), np.cos(th3), np.sin(th3)
        M2 = rotate_back(rotate_back(Rb, c1, s1, ca1, sa1), c2, s2, ca2, sa2)
        W = rotate_back(M2, k.c3, k.s3, ca3, sa3) if k.case == PRISMATIC else rotate_back(M2, c3, s3, ca3, sa3)
        w11, w12, w13, w21, w22, w23, w31, w32, w33 = W
        c5 = (ca4 * ca5 - w33) / (sa4 * sa5)
        y = -(ca4 * sa5 * c5 + sa4 * ca5)
        rho = np.hypot(w13, w23)
        gap = (rho - np.abs(y)) * (rho + np.abs(y))
        reach = ok & (gap >= -1e-15)
        redo |= ok & ((rho <= NEAR_SINGULAR) | ((gap >= -1e-15) & (gap <= 0.0)))
        x = np.sqrt(np.maximum(gap, 0.0))
        phi = np.arctan2(w23, w13)
        for sign in (1.0, -1.0):  # x > 0 (x = 0 is redone): sin(theta5) has the sign of sign * sin(alpha5)
            xs = sign * x
            s5 = xs / sa5
            slot = values[2 * a + (0 if (sign > 0) == (sa5 > 0) else 1)]  # noflip (sin theta5 > 0) first
            slot[0], slot[1], slot[2] = th1, th2, th3
            np.arctan2(s5, c5, out=slot[4])
            np.subtract(phi, np.arctan2(y, xs), out=slot[3])
            r1, r2 = s5 * sa4, ca5 * c5 * sa4 + sa5 * ca4
            np.arctan2(r2 * w31 - r1 * w32, r1 * w31 + r2 * w32, out=slot[5])
            valid[2 * a + (0 if (sign > 0) == (sa5 > 0) else 1)] = reach
    nan_where_invalid(values, valid)
    return values.transpose(2, 0, 1), valid.T, redo


class SphericalWrist6R:
    """spherical-wrist-6R: any R-R-R or R-R-P positioning arm and a spherical wrist; controls the pose.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("offset_wrist_6r")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), limits=False))
    ('spherical-wrist-6R', <Controls.POSE: 'pose'>, 4)
    """

    NAME = "spherical-wrist-6R"
    CONTROLS = Controls.POSE
    COUNT = 8
    TYPES = ("RRRRRR", "RRPRRR")
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_rows = staticmethod(solve_rows)
    solve_batch = staticmethod(solve_batch)
    solve_batch_marked = staticmethod(solve_batch_marked)
    residual = staticmethod(pose_residual)


GEOMETRIES = (SphericalWrist6R,)

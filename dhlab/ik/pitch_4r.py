"""The 4R pitch arm: a base yaw and three parallel pitch axes (OpenManipulator-X, PincherX-100).

Class ``pitch-arm-4R``: four revolute joints; axis 2 perpendicular to axis 1 (ORTHO(1)), axes 2, 3
and 4 parallel (PAR(2), PAR(3)), so links 2-4 form a planar 3R arm in a vertical plane that
turns with joint 1 (Siciliano et al. 2009 sec. 2.12.1, the three-link planar arm with its
orientation, here in the vertical plane; sec. 2.12.4 for the shoulder's two solutions). Offsets
a1, d1 and a tool twist alpha_4 may be anything; the lateral offsets along the pitch axes must
cancel,
:math:`D = d_2 + \\epsilon_2 d_3 + \\epsilon_2\\epsilon_3 d_4 = 0` (:math:`\\epsilon_i = \\cos\\alpha_i
= \\pm 1`), so that the arm plane contains axis 1.

With :math:`\\sigma = \\sin\\alpha_1 = \\pm 1` the end point and the last link's direction
:math:`u = x_4` are, in the base frame,

.. math::
    p = R_z(\\theta_1) \\begin{bmatrix} a_1 + X \\\\ 0 \\\\ d_1 + \\sigma Y \\end{bmatrix}, \\qquad
    u = R_z(\\theta_1) \\begin{bmatrix} \\cos\\varphi \\\\ 0 \\\\ \\sigma \\sin\\varphi \\end{bmatrix},

where (X, Y) and :math:`\\varphi = \\theta_2 + \\epsilon_2\\theta_3 + \\epsilon_2\\epsilon_3\\theta_4` are
the planar 3R's end point and angle in the plane of frame 1. The arm controls 4 numbers: the
position and the **approach pitch**, the angle of u in the arm's vertical plane.

Solution (up to 4):

1. **Yaw**: :math:`\\theta_1 = \\operatorname{atan2}(p_y, p_x)` (``front``) or that + pi (``back``,
   reaching over the shoulder), with :math:`a_1 + X = \\pm\\sqrt{p_x^2 + p_y^2}`.
2. **Pitch**: the target's u expressed in frame 1, :math:`\\varphi = \\operatorname{atan2}(\\sigma u_z,
   u_x c_1 + u_y s_1)`: the projection of the target approach onto the arm plane (exact when the
   target is reachable, its nearest reachable direction otherwise).
3. **Wrist point** :math:`(X - a_4\\cos\\varphi,\\; Y - a_4\\sin\\varphi)`, then the planar 2R
   (:func:`dhlab.ik.planar.two_link`) for theta2, theta3, and
   :math:`\\theta_4 = \\epsilon_2\\epsilon_3(\\varphi - \\theta_2 - \\epsilon_2\\theta_3)`.

A 6-D target whose orientation is outside the reachable set (yaw not that of the plane, a roll
about u) gets the position and the projected pitch; the rest is the ``ignored_orientation``
of the residual (:func:`dhlab.ik.residual.xyz_pitch_residual`).

Branch labels: ``shoulder``: ``front`` / ``back``; ``elbow``: ``up`` when the elbow (axis 3)
lies above the line from axis 2 to the wrist point (axis 4) in the world's vertical sense,
``down`` otherwise.

Singular poses: the end point on axis 1 (theta1 does not move it, nor the pitch; theta1 is then
taken from the target's approach direction, or is free when that is vertical too, 0 chosen);
the elbow stretched or folded (one elbow branch, flagged).

>>> from dhlab import load_robot
>>> arm = load_robot("openmanipulator_x")
>>> arm.geometry.name
'pitch-arm-4R'
>>> sols = arm.ik(arm.fk([0.3, -0.4, 0.5, 0.2]), limits=False)
>>> len(sols), sorted({s.branch["shoulder"] for s in sols})
(4, ['back', 'front'])
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chain import deg, fmt
from .geometry import Controls, Rules
from .planar import two_link, two_link_batch
from .residual import xyz_pitch_residual

__all__ = [
    "PitchArm4R",
    "PitchArmConstants",
    "pitch_constants",
    "pitch_rules",
    "yaw_candidates",
    "world_elbow",
    "planar_solve",
    "planar_batch",
    "yaw_batch",
    "plane_angle",
    "plane_angle_batch",
    "send_to_scalar",
    "shoulders_batch",
    "GEOMETRIES",
]

#: The end point closer to axis 1 than this (relative to the arm's scale): the yaw is taken
#: from the target's approach direction, which defines the arm plane better there.
NEAR_AXIS = 1e-6
SHOULDERS = ("front", "back")
BRANCHES = tuple({"shoulder": sh, "elbow": el} for sh in SHOULDERS for el in ("up", "down"))


@dataclass(frozen=True, slots=True)
class PitchArmConstants:
    """Constants of the pitch arm (4R and, with the roll, 5R), computed once per robot.

    The running example of this module is the PincherX 100:

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> arm.a2 > 0, arm.a3, arm.sigma, arm.d5
    (True, 0.1, -1.0, 0.0)
    """

    a1: float  # shoulder offset along x1
    d1: float  # shoulder height
    sigma: float  # sin(alpha_1) = ±1: y1 = sigma z0
    a2: float  # upper arm
    a3: float  # forearm
    eps2: float  # cos(alpha_2) = ±1
    eps23: float  # cos(alpha_2) cos(alpha_3) = ±1
    a4: float  # last pitch link (4R: to the end point; 5R: to the roll axis)
    c_tool: float  # cos, sin of alpha_2 + alpha_3 + alpha_4 (the rotation after Rz(phi))
    s_tool: float
    d5: float  # 5R: the end point along the roll axis (0 for the 4R)
    eps5: float  # 5R: cos(alpha_5) = ±1 (1 for the 4R)
    tol: float  # length tolerance (m)
    near_axis: float  # NEAR_AXIS * scale (m)


def pitch_rules(chain, types):
    """The rules shared by pitch-arm-4R and pitch-arm-5R, as a :class:`~dhlab.ik.geometry.Rules`.

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> ok, rules = pitch_rules(chain_from_robot(dhlab.load_robot("pincherx_100")), "RRRR").result()
    >>> ok, len(rules)
    (True, 7)
    """
    rules = Rules(f"n = {len(types)} revolute joints")
    rules.check(
        chain.ORTHO(1),
        f"axis 2 (the first pitch) is perpendicular to axis 1 (the yaw; alpha_1 = {deg(chain.alpha[0])})",
        f"axes 1 and 2 are not perpendicular (alpha_1 = {deg(chain.alpha[0])}, need ±90°)",
    )
    for i in (2, 3):
        rules.check(
            chain.PAR(i),
            f"axes {i} and {i + 1} are parallel (alpha_{i} = {deg(chain.alpha[i - 1])})",
            f"axes {i} and {i + 1} are not parallel (alpha_{i} = {deg(chain.alpha[i - 1])}, need 0° or 180°)",
        )
    for i in (2, 3):
        rules.check(
            not chain.zero_length(chain.a[i - 1]),
            f"link {i} has length a_{i} = {fmt(chain.a[i - 1], 'm')} in the arm plane",
            f"link {i} has no length (a_{i} = 0): the planar 2R core needs a_{i} != 0",
        )
    D = _lateral(chain)
    rules.check(
        chain.zero_length(D),
        "the arm plane contains axis 1 (lateral offset d2 + cos(alpha2) d3 + ... = 0)",
        f"the arm plane misses axis 1 by the lateral offset D = {fmt(D, 'm')} along the pitch axes; "
        "dhlab's pitch-arm form needs D = 0",
    )
    return rules


def _lateral(chain):
    e2, e3 = math.cos(chain.alpha[1]), math.cos(chain.alpha[2])
    return chain.d[1] + e2 * chain.d[2] + e2 * e3 * chain.d[3]


def _signs(chain):
    sgn = [1.0 if math.cos(v) > 0 else -1.0 for v in chain.alpha]
    return (1.0 if math.sin(chain.alpha[0]) > 0 else -1.0), sgn[1], sgn[1] * sgn[2]


def pitch_constants(chain, d5=0.0, eps5=1.0):
    """The :class:`PitchArmConstants` of a recognised chain (d5, eps5 for the 5R's roll).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> type(arm).__name__, arm.d1, round(arm.a2, 6), arm.a3, arm.a4
    ('PitchArmConstants', 0.0931, 0.105948, 0.1, 0.113575)
    """
    sigma, e2, e23 = _signs(chain)
    tool = chain.alpha[1] + chain.alpha[2] + chain.alpha[3]
    return PitchArmConstants(
        a1=chain.a[0],
        d1=chain.d[0],
        sigma=sigma,
        a2=chain.a[1],
        a3=chain.a[2],
        eps2=e2,
        eps23=e23,
        a4=chain.a[3],
        c_tool=math.cos(tool),
        s_tool=math.sin(tool),
        d5=d5,
        eps5=eps5,
        tol=10.0 * chain.tol_length,
        near_axis=NEAR_AXIS * chain.scale,
    )


# ----------------------------------------------------------------------- shared steps
def yaw_candidates(arm, px, py, ux, uy):
    """Step 1: ``[(theta1, m, singular)]`` for the front and back shoulders.

    m = a1 + X is the end point's distance from axis 1 along x1 (negative for ``back``). The
    plane comes from the end point (px, py); within ``near_axis`` of axis 1 from the direction
    (ux, uy) instead (the approach of the 4R, the roll axis of the 5R), which defines the plane
    better there; when both are on the axis theta1 is free (0 chosen).

    The front and back shoulders of an end point at (0.1, 0.1): theta1 = 45° and 225°, m = ±r:

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> [(round(float(np.degrees(t)), 9), round(m, 9), s) for t, m, s in yaw_candidates(arm, 0.1, 0.1, 1.0, 0.0)]
    [(45.0, 0.141421356, None), (225.0, -0.141421356, None)]
    """
    r = math.hypot(px, py)
    singular = None
    if r <= arm.tol:
        singular = "the end point is on axis 1: theta1 moves neither it nor the pitch"
    if r >= arm.near_axis or r > arm.tol and r / arm.near_axis >= math.hypot(ux, uy):
        t = math.atan2(py, px)
    elif math.hypot(ux, uy) > 1e-12:
        t = math.atan2(uy, ux)
        if singular:
            singular += "; theta1 taken from the target's approach direction"
    else:
        t = 0.0
        singular = (
            singular or "the end point is on axis 1"
        ) + "; the approach is vertical too: theta1 is free (0 chosen)"
    sgn = 1.0 if (px * math.cos(t) + py * math.sin(t)) >= 0.0 else -1.0  # r cos(angle) keeps the sign
    return [(t, sgn * r, singular), (t + math.pi, -sgn * r, singular)]


def world_elbow(arm, label, xw):
    """The two-link label (counter-clockwise about z1) as the world's ``up``/``down``.

    Seen in the arm plane with the wrist point ahead (xw > 0) and y1 = sigma z0, the elbow is
    above the line from the shoulder to the wrist point when it is counter-clockwise of it
    for sigma = +1, clockwise for sigma = -1; a wrist point behind (xw < 0) swaps them.

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = pitch_constants(chain_from_robot(dhlab.load_robot("pincherx_100")))
    >>> arm.sigma, world_elbow(arm, "up", 0.2), world_elbow(arm, "up", -0.2), world_elbow(arm, "straight", 0.2)
    (-1.0, 'down', 'up', 'straight')
    """
    if label not in ("up", "down"):
        return label
    keep = arm.sigma * (1.0 if xw >= 0.0 else -1.0) > 0.0
    return label if keep else ("down" if label == "up" else "up")


def plane_angle(arm, c1, s1, ux, uy, uz):
    """Step 2: the angle in the arm plane (frame 1) of the direction u projected onto it,
    :math:`\\operatorname{atan2}(\\sigma u_z, u_x c_1 + u_y s_1)`.

    A horizontal approach along the arm's plane has angle 0 in it, a vertical one ±90°:

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> round(plane_angle(arm, 1.0, 0.0, 1.0, 0.0, 0.0), 12), round(float(np.degrees(plane_angle(arm, 1.0, 0.0, 0.0, 0.0, -1.0))), 9)
    (-0.0, 90.0)
    """
    return math.atan2(arm.sigma * uz, ux * c1 + uy * s1)


def plane_angle_batch(arm, c1, s1, ux, uy, uz):
    """Vectorised :func:`plane_angle` (arrays of shape (N,)).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> u = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, -1.0]])
    >>> bool(np.allclose(plane_angle_batch(arm, 1.0, 0.0, *u), [plane_angle(arm, 1.0, 0.0, *u[:, k]) for k in range(2)]))
    True
    """
    return np.arctan2(arm.sigma * uz, ux * c1 + uy * s1)


def planar_solve(arm, t1, phi, wx, wy, singular, shoulder):
    """Steps 3: the planar 2R for the wrist point (wx, wy) in frame 1, theta4 from phi.

    Returns ``(candidates, reason)`` with candidates ``([t1, t2, t3, t4], branch, singular)``.

    The planar step (3) for the PincherX at q = (0.3, 0.4, -0.5, 0.2), from its theta1 and pitch phi (full DH values):

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> values = np.add([0.3, 0.4, -0.5, 0.2], robot.geometry.offsets)
    >>> T = robot.fk([0.3, 0.4, -0.5, 0.2])
    >>> t1 = values[0]
    >>> phi = plane_angle(arm, np.cos(t1), np.sin(t1), *T[:3, 0])
    >>> X = T[0, 3] * np.cos(t1) + T[1, 3] * np.sin(t1) - arm.a1
    >>> Y = arm.sigma * (T[2, 3] - arm.d1)
    >>> cands, reason = planar_solve(arm, t1, phi, X - arm.a4 * np.cos(phi), Y - arm.a4 * np.sin(phi), None, "front")
    >>> len(cands), reason, any(np.allclose(c, values) for c, _, _ in cands)
    (2, None, True)
    """
    sols, reason = two_link(arm.a2, arm.a3, arm.eps2, wx, wy)
    out = []
    for t2, t3, label, sing in sols:
        t4 = arm.eps23 * (phi - t2 - arm.eps2 * t3)
        note = singular if sing is None else (sing if singular is None else f"{singular}; {sing}")
        out.append(([t1, t2, t3, t4], {"shoulder": shoulder, "elbow": world_elbow(arm, label, wx)}, note))
    return out, reason


# ----------------------------------------------------------------------- scalar solver
def _solve(arm, T):
    """Candidates (theta1..theta4) for T (4, 4) in the chain frame; see the module docstring."""
    (ux, _, _, px), (uy, _, _, py), (uz, _, _, pz), _ = T.tolist()
    Y = arm.sigma * (pz - arm.d1)
    out, reasons = [], []
    for (t1, m, singular), shoulder in zip(yaw_candidates(arm, px, py, ux, uy), SHOULDERS):
        c1, s1 = math.cos(t1), math.sin(t1)
        phi = plane_angle(arm, c1, s1, ux, uy, uz)
        X = m - arm.a1
        wx, wy = X - arm.a4 * math.cos(phi), Y - arm.a4 * math.sin(phi)
        cands, reason = planar_solve(arm, t1, phi, wx, wy, singular, shoulder)
        out += cands
        if reason:
            reasons.append(f"{shoulder}: {reason.replace('axis 1', 'axis 2')}")
    return out, (
        None if out else "out of reach: the wrist point on axis 4 cannot be placed (" + "; ".join(reasons) + ")"
    )


# ----------------------------------------------------------------------- batch solver
def yaw_batch(arm, px, py):
    """Vectorised step 1 away from axis 1: theta1 (N,) of the front shoulder, r (N,) and the
    mask of poses that need the scalar solver (closer to axis 1 than ``near_axis``).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> t1, r, near = yaw_batch(arm, np.array([0.1, 0.0]), np.array([0.1, 0.0]))
    >>> np.round(np.degrees(t1), 9).tolist(), np.round(r, 9).tolist(), near.tolist()
    ([45.0, 0.0], [0.141421356, 0.0], [False, True])
    """
    r = np.hypot(px, py)
    return np.arctan2(py, px), r, r < arm.near_axis


def planar_batch(arm, t1, X, Y, phi, out):
    """Vectorised step 3 for one shoulder, written into ``out`` (2, n, N): the joint rows of elbow
    up and down (world sense); returns the mask (2, N). A stretched or folded elbow leaves only
    slot 0 (the scalar solver flags it: those poses are ``ok[0] & ~ok[1]``).

    The batch of :func:`planar_solve`'s example (one pose): both elbows exist.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> T = robot.fk([0.3, 0.4, -0.5, 0.2])[None]
    >>> t1 = np.arctan2(T[:, 1, 3], T[:, 0, 3])
    >>> phi = plane_angle_batch(arm, np.cos(t1), np.sin(t1), T[:, 0, 0], T[:, 1, 0], T[:, 2, 0])
    >>> X = np.hypot(T[:, 0, 3], T[:, 1, 3]) - arm.a1
    >>> Y = arm.sigma * (T[:, 2, 3] - arm.d1)
    >>> out = np.empty((2, 4, 1))
    >>> planar_batch(arm, t1, X, Y, phi, out).tolist()
    [[True], [True]]
    >>> any(np.allclose(out[k, :, 0], np.add([0.3, 0.4, -0.5, 0.2], robot.geometry.offsets)) for k in range(2))
    True
    """
    wx, wy = X - arm.a4 * np.cos(phi), Y - arm.a4 * np.sin(phi)
    t2, t3, ok = two_link_batch(arm.a2, arm.a3, arm.eps2, wx, wy)
    # two_link_batch's slot 0 has sigma > 0: its label is elbow_label(a2, a3, +1) = "up" iff a2 a3 < 0,
    # and world_elbow turns "up" into "down" where sigma_1 * sign(wx) < 0
    ccw0 = arm.a2 * arm.a3 < 0.0
    up0 = (arm.sigma * wx >= 0.0) if arm.sigma > 0 else (arm.sigma * wx > 0.0)
    if not ccw0:
        up0 = ~up0
    swap = ~up0 & ok[:, 1]  # slot 0 is "down" and both exist: swap (a single, straight elbow stays in 0)
    up, down = out[0], out[1]
    up[0] = t1
    down[0] = t1
    np.copyto(up[1], np.where(swap, t2[:, 1], t2[:, 0]))
    np.copyto(down[1], np.where(swap, t2[:, 0], t2[:, 1]))
    np.copyto(up[2], np.where(swap, t3[:, 1], t3[:, 0]))
    np.copyto(down[2], np.where(swap, t3[:, 0], t3[:, 1]))
    for slot in (up, down):
        slot[3] = arm.eps23 * (phi - slot[1] - arm.eps2 * slot[2])
    return ok.T


def shoulders_batch(arm, T, n, place):
    """The batch loop over the front and back shoulders, shared by the 4R and the 5R.

    ``place(theta1, c1, s1, X, Y, out)`` solves one shoulder for the poses' end points (X, Y) in
    frame 1, writing the joint rows of elbow up and down into ``out`` (2, n, N), and returns
    their mask (2, N). Returns ``(values (N, 4, n), valid (N, 4), branches, singular poses (N,))``:
    the poses near axis 1 and those with a stretched or folded elbow are the singular ones (the
    pipeline takes them from the scalar solver, which flags them); a back branch out of reach at a
    regular pose is not one of them.

    The batch solver of the 4R is this loop with :func:`planar_batch` as ``place``:

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> robot = dhlab.load_robot("pincherx_100")
    >>> arm = pitch_constants(chain_from_robot(robot))
    >>> T = np.stack([robot.fk([0.3, 0.4, -0.5, 0.2]), robot.fk([0.0, 0.0, 0.0, 0.0])])
    >>> ux, uy, uz = T[:, 0, 0], T[:, 1, 0], T[:, 2, 0]
    >>> def place(t1, c1, s1, X, Y, out):
    ...     return planar_batch(arm, t1, X, Y, plane_angle_batch(arm, c1, s1, ux, uy, uz), out)
    >>> values, valid, branches, singular = shoulders_batch(arm, T, 4, place)
    >>> values.shape, valid.sum(axis=1).tolist(), singular.tolist(), branches[0]
    ((2, 4, 4), [4, 4], [False, False], {'shoulder': 'front', 'elbow': 'up'})
    """
    t1, r, near = yaw_batch(arm, T[:, 0, 3], T[:, 1, 3])
    Y = arm.sigma * (T[:, 2, 3] - arm.d1)
    soa = np.empty((4, n, len(T)))  # branch, joint, pose: every joint of every branch a contiguous row
    valid = np.empty((4, len(T)), dtype=bool)
    singular = near.copy()
    for k, sh in enumerate((1.0, -1.0)):
        tk = t1 if sh > 0 else t1 + math.pi
        ok = place(tk, np.cos(tk), np.sin(tk), sh * r - arm.a1, Y, soa[2 * k : 2 * k + 2])
        valid[2 * k : 2 * k + 2] = ok
        singular |= ok[0] & ~ok[1]
    values, valid = soa.transpose(2, 0, 1), valid.T
    send_to_scalar(values, valid, near)
    return values, valid, list(BRANCHES), singular


def _solve_batch_marked(arm, T):
    """Vectorised :func:`_solve` for T (N, 4, 4), with the singular poses marked
    (:func:`shoulders_batch`)."""
    T = np.asarray(T, dtype=float)
    ux, uy, uz = T[:, 0, 0], T[:, 1, 0], T[:, 2, 0]

    def place(t1, c1, s1, X, Y, out):
        return planar_batch(arm, t1, X, Y, plane_angle_batch(arm, c1, s1, ux, uy, uz), out)

    return shoulders_batch(arm, T, 4, place)


def _solve_batch(arm, T):
    """:func:`_solve_batch_marked` without the mask (the pipeline's default: poses with fewer
    valid slots than COUNT are taken from the scalar solver)."""
    return _solve_batch_marked(arm, T)[:3]


def send_to_scalar(values, valid, near):
    """NaN where not valid; the poses ``near`` axis 1 get one valid slot only, so that the
    pipeline (which re-solves a pose with fewer than COUNT branches) takes them from the scalar
    solver, which chooses their plane and flags them (in place).

    A pose near axis 1 keeps one valid slot (the pipeline re-solves it with the scalar solver):

    >>> values, valid = np.ones((2, 4, 4)), np.ones((2, 4), dtype=bool)
    >>> send_to_scalar(values, valid, np.array([False, True]))
    >>> valid.sum(axis=1).tolist(), int(np.isnan(values[1]).sum())
    ([4, 1], 12)
    """
    values[~valid] = np.nan
    if near.any():
        values[near] = np.nan
        values[near, 0] = 0.0
        valid[near] = False
        valid[near, 0] = True


# ----------------------------------------------------------------------- the class
class PitchArm4R:
    """pitch-arm-4R: a base yaw and three parallel pitch axes; controls the position of frame 4
    and the pitch of its x axis (the approach) in the arm plane (module docstring).

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("pincherx_100")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, -0.5, 0.2]), limits=False))
    ('pitch-arm-4R', <Controls.XYZ_PITCH: 'xyz-pitch'>, 4)
    """

    NAME = "pitch-arm-4R"
    CONTROLS = Controls.XYZ_PITCH
    COUNT = 4
    TYPES = ("RRRR",)
    residual = staticmethod(xyz_pitch_residual)

    @staticmethod
    def recognise(chain):
        """Rules: RRRR, ORTHO(1), PAR(2), PAR(3), a2 != 0, a3 != 0, D = 0.

        >>> import dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> ok, rules = PitchArm4R.recognise(chain_from_robot(dhlab.load_robot("pincherx_100")))
        >>> ok, len(rules)
        (True, 8)
        """
        rules = pitch_rules(chain, "RRRR")
        rules.note("target: the position of frame 4 and the pitch of its x axis (the approach) in the arm plane")
        return rules.result()

    prepare = staticmethod(pitch_constants)
    solve = staticmethod(_solve)
    solve_batch = staticmethod(_solve_batch)
    solve_batch_marked = staticmethod(_solve_batch_marked)


GEOMETRIES = (PitchArm4R,)

"""Spherical arm RRP (Siciliano et al. 2009 Table 2.3, with a shoulder offset d2).

Rules: n = 3, RRP, ORTHO(1), ORTHO(2), a1 = a2 = a3 = 0. The target is the origin of frame
3. The point sits at distance :math:`t = d_3 + h` along :math:`z_2` from the origin of frame
2 (h = 0 here; the Stanford arm uses the same solver for its wrist centre). With
:math:`\\sigma_i = \\sin\\alpha_i = \\pm 1`, the point is, in frame 0,

.. math::
    p = R_z(\\theta_1)\\,(\\sigma_2 t \\sin\\theta_2,\\; -\\sigma_1 d_2,\\;
        d_1 - \\sigma_1\\sigma_2\\, t \\cos\\theta_2),

so (Siciliano et al. 2009 sec. 2.12.3, with the shoulder offset d2)

.. math::
    m = \\pm\\sqrt{p_x^2 + p_y^2 - d_2^2}, \\quad
    \\theta_1 = \\operatorname{atan2}(p_y, p_x) - \\operatorname{atan2}(-\\sigma_1 d_2, m),

    t = \\pm\\sqrt{m^2 + (p_z - d_1)^2}, \\quad
    \\theta_2 = \\operatorname{atan2}(\\sigma_2 m / t,\\; -\\sigma_1\\sigma_2 (p_z - d_1) / t).

Branch labels:

* ``shoulder``: ``"right"`` when :math:`m > 0` (the point on the :math:`+x_1` side of axis
  1), ``"left"`` otherwise;
* ``d3``: ``"positive"`` when :math:`t > 0` (the prism points at the target: the
  physical solutions) and ``"negative"`` when :math:`t < 0` (dropped by joint limits).

Singular poses: the point on axis 1 (d2 = 0; theta1 free), the shoulders coinciding
(:math:`m = 0`), the point at the origin of frame 2 (t = 0: theta2 free). Each returns one
flagged representative.

>>> from dhlab import load_robot
>>> from dhlab.ik.chain import chain_from_robot
>>> arm = load_robot("spherical_rrp")
>>> cands, _ = solve(prepare(chain_from_robot(arm)), arm.fk([0.3, 0.5, 0.6]))
>>> sorted(c[1]["d3"] for c in cands)
['negative', 'negative', 'positive', 'positive']
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .batching import nan_where_invalid
from .chain import deg, fmt
from .elbow import shoulder_distance, shoulder_distance_batch
from .geometry import Controls, Rules
from .residual import position_residual

__all__ = [
    "SphericalRRP",
    "RRPConstants",
    "GEOMETRIES",
    "recognise",
    "prepare",
    "solve",
    "solve_batch",
    "rrp_rules",
    "rrp_prepare",
    "rrp_solve",
    "rrp_solve_batch",
    "rrp_branches",
]

NEAR = 1e-7


def rrp_rules(chain, rules):
    """Record in ``rules`` the rules of a spherical RRP arm on joints 1-3; return ``rules``.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> from dhlab.ik.geometry import Rules
    >>> ok, rules = rrp_rules(chain_from_robot(dhlab.load_robot("stanford_arm")), Rules()).result()
    >>> ok, len(rules)
    (True, 5)
    """
    for k in (1, 2):
        rules.check(
            chain.ORTHO(k),
            f"axes {k} and {k + 1} are perpendicular (alpha_{k} = {deg(chain.alpha[k - 1])})",
            f"axes {k} and {k + 1} are not perpendicular (alpha_{k} = {deg(chain.alpha[k - 1])}, need ±90°)",
        )
    for k in (1, 2, 3):
        rules.check(
            chain.zero_length(chain.a[k - 1]),
            f"a_{k} = 0 m",
            f"a_{k} = {fmt(chain.a[k - 1], 'm')}, need 0 for a spherical arm",
        )
    return rules


def recognise(chain):
    """Spherical RRP arm? n = 3, RRP, ORTHO(1), ORTHO(2), a1 = a2 = a3 = 0.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> chain = chain_from_robot(arm)
    >>> ok, rules = recognise(chain)
    >>> ok, len(rules)
    (True, 5)
    """
    if chain.n != 3 or chain.types != "RRP":
        return False, [f"needs joints RRP, got {chain.n} joints {chain.types}"]
    return rrp_rules(chain, Rules()).result()


@dataclass(frozen=True, slots=True)
class RRPConstants:
    """Constants of the spherical RRP arm problem (:func:`rrp_prepare`).

    >>> import dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> c = prepare(chain_from_robot(dhlab.load_robot("spherical_rrp")))
    >>> isinstance(c, RRPConstants), c.d1, c.d2, c.h
    (True, 0.412, 0.154, 0.0)
    """

    s1: float  # sin(alpha_1) = ±1
    s2: float  # sin(alpha_2) = ±1
    d1: float
    d2: float  # the shoulder offset
    h: float  # the point sits at d3 + h along z_2
    tol: float  # length tolerance (m)


def rrp_prepare(chain, h):
    """Constants for the point at :math:`t = d_3 + h` along :math:`z_2`.

    :func:`prepare` is this with h = 0 (the point o3); the Stanford arm's wrist centre is the same point.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> chain = chain_from_robot(dhlab.load_robot("spherical_rrp"))
    >>> rrp_prepare(chain, 0.0) == prepare(chain)
    True
    """
    s1 = 1.0 if math.sin(chain.alpha[0]) > 0 else -1.0
    s2 = 1.0 if math.sin(chain.alpha[1]) > 0 else -1.0
    return RRPConstants(s1, s2, chain.d[0], chain.d[1], h, 1e-11 * chain.scale)


def prepare(chain):
    """The :class:`RRPConstants` of the origin of frame 3 (h = 0, :func:`rrp_prepare`).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> chain = chain_from_robot(arm)
    >>> prepare(chain)
    RRPConstants(s1=-1.0, s2=1.0, d1=0.412, d2=0.154, h=0.0, tol=1e-11)
    """
    return rrp_prepare(chain, 0.0)


_SHOULDER_NOTES = {  # rrp_solve's flag for each kind of shoulder_distance
    None: None,
    "on axis": "the point is on axis 1: theta1 is free",
    "coincide": "shoulder singular: the point is at distance |d2| from axis 1, left and right coincide",
    "close": "shoulder nearly singular: the point is close to distance |d2| from axis 1, left and right are close",
}


def rrp_solve(c, px, py, pz):
    """All (theta1, theta2, d3) placing the point; ``(solutions, reason)``, each solution
    ``(theta1, theta2, d3, shoulder, sign, singular)``.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> sols, reason = rrp_solve(prepare(chain_from_robot(arm)), *arm.fk([0.3, 0.4, 0.5])[:3, 3])
    >>> [(sh, sg) for *_, sh, sg, singular in sols], reason
    ([('right', 'positive'), ('right', 'negative'), ('left', 'positive'), ('left', 'negative')], None)
    >>> any(np.allclose(s[:3], [0.3, 0.4, 0.5]) for s in sols)
    True
    """
    s1, s2, d1, d2, h, tol = c.s1, c.s2, c.d1, c.d2, c.h, c.tol
    m, short, kind = shoulder_distance(px, py, d2, tol, NEAR)
    if m is None:
        return [], (
            f"out of reach: the target point is {fmt(short, 'm')} too close to axis 1 "
            f"(the shoulder offset d2 = {fmt(d2, 'm')} keeps it at least |d2| from the axis)"
        )
    note = _SHOULDER_NOTES[kind]
    phi = math.atan2(py, px)
    z = -s1 * s2 * (pz - d1)
    out = []
    for sh in (1.0, -1.0):
        if sh < 0.0 and m == 0.0:
            break
        mm = sh * m
        t1 = phi - math.atan2(-s1 * d2, mm)
        t = math.sqrt(mm * mm + z * z)
        notes = [note] if note else []
        if note and note.startswith("the point"):
            notes[0] += f"; theta1 = {fmt(t1)} rad chosen"
        if t <= tol:
            notes.append("the point is at the origin of frame 2 (d3 + offset = 0): theta2 is free; theta2 = 0 chosen")
            out.append((t1, 0.0, -h, ("right", "left")[sh < 0.0], "positive", "; ".join(notes)))
            continue
        t2 = math.atan2(s2 * mm, z)
        text = "; ".join(notes) if notes else None
        out.append((t1, t2, t - h, ("right", "left")[sh < 0.0], "positive", text))
        out.append((t1, t2 + math.pi, -t - h, ("right", "left")[sh < 0.0], "negative", text))
    return out, None


def solve(consts, T):
    """Candidates (theta1, theta2, d3) for the origin of frame 3 at T[:3, 3]; rotation ignored.

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> chain = chain_from_robot(arm)
    >>> q = [0.3, 0.4, 0.5]
    >>> T = arm.fk(q)
    >>> cands, reason = solve(prepare(chain), T)
    >>> len(cands), reason, all(np.allclose(arm.fk(values)[:3, 3], T[:3, 3], atol=1e-9) for values, _, _ in cands)
    (4, None, True)
    """
    sols, reason = rrp_solve(consts, float(T[0, 3]), float(T[1, 3]), float(T[2, 3]))
    return [([t1, t2, d3], {"shoulder": sh, "d3": sg}, note) for t1, t2, d3, sh, sg, note in sols], reason


def rrp_branches():
    """Branch order of :func:`rrp_solve_batch`.

    >>> rrp_branches()
    [('right', 'positive'), ('right', 'negative'), ('left', 'positive'), ('left', 'negative')]
    """
    return [(sh, sg) for sh in ("right", "left") for sg in ("positive", "negative")]


def rrp_solve_batch(c, px, py, pz):
    """Vectorised :func:`rrp_solve`: (values (4, 3, N), valid (4, N)) in the order of :func:`rrp_branches`.

    Structure-of-arrays (branch, joint, pose) like :func:`dhlab.ik.elbow.arm_solve_batch`;
    the values of invalid branches are unspecified (finite).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> p = np.stack([arm.fk(q)[:3, 3] for q in ([0.3, 0.4, 0.5], [-1.0, 0.7, 0.3])], axis=1)
    >>> values, valid = rrp_solve_batch(prepare(chain_from_robot(arm)), *p)
    >>> values.shape, bool(valid.all())
    ((4, 3, 2), True)
    """
    s1, s2, d1, d2, h, tol = c.s1, c.s2, c.d1, c.d2, c.h, c.tol
    N = px.shape[0]
    m, reach, one = shoulder_distance_batch(px, py, d2, tol, NEAR)
    phi = np.arctan2(py, px)
    z = np.subtract(pz, d1)
    z *= -s1 * s2
    values = np.empty((4, 3, N))
    valid = np.empty((4, N), dtype=bool)
    for i, sh in enumerate((1.0, -1.0)):
        pos, neg = values[2 * i], values[2 * i + 1]
        mm = m * sh
        t1 = np.arctan2(-s1 * d2, mm, out=pos[0])
        np.subtract(phi, t1, out=t1)
        neg[0] = t1
        t = mm * mm
        t += z * z
        np.sqrt(t, out=t)
        origin = t <= tol
        t2 = np.arctan2(mm * s2, z, out=pos[1])
        if origin.any():
            t2[origin] = 0.0
        np.add(t2, math.pi, out=neg[1])
        np.subtract(t, h, out=pos[2])
        np.negative(t, out=t)
        np.subtract(t, h, out=neg[2])
        valid[2 * i] = reach if sh > 0 else reach & ~one
        np.logical_and(valid[2 * i], ~origin, out=valid[2 * i + 1])
    return values, valid


def solve_batch(consts, T):
    """Vectorised :func:`solve` for T of shape (N, 4, 4): (values (N, 4, 3), valid (N, 4), branches).

    >>> import numpy as np, dhlab
    >>> from dhlab.ik.chain import chain_from_robot
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> chain = chain_from_robot(arm)
    >>> T = np.stack([arm.fk([0.3, 0.4, 0.5]), arm.fk([-1.0, 0.7, 0.3])])
    >>> values, valid, branches = solve_batch(prepare(chain), T)
    >>> values.shape, valid.sum(axis=1).tolist()
    ((2, 4, 3), [4, 4])
    >>> all(np.allclose(arm.fk(v)[:3, 3], T[0][:3, 3], atol=1e-9) for v in values[0][valid[0]])
    True
    """
    T = np.asarray(T, dtype=float)
    values, valid = rrp_solve_batch(consts, T[:, 0, 3], T[:, 1, 3], T[:, 2, 3])
    nan_where_invalid(values, valid)
    return values.transpose(2, 0, 1), valid.T, [{"shoulder": sh, "d3": sg} for sh, sg in rrp_branches()]


class SphericalRRP:
    """spherical-RRP: two perpendicular revolute axes meeting in a point and a radial prism; controls position.

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("spherical_rrp")
    >>> arm.geometry.name, arm.geometry.controls, len(arm.ik(arm.fk([0.3, 0.4, 0.5]), limits=False))
    ('spherical-RRP', <Controls.POSITION: 'position'>, 4)
    """

    NAME = "spherical-RRP"
    CONTROLS = Controls.POSITION  # of the origin of frame 3; orientation ignored
    COUNT = 4  # 2 with d3 > 0, 2 with d3 < 0
    TYPES = ("RRP",)
    recognise = staticmethod(recognise)
    prepare = staticmethod(prepare)
    solve = staticmethod(solve)
    solve_batch = staticmethod(solve_batch)
    residual = staticmethod(position_residual)


GEOMETRIES = (SphericalRRP,)

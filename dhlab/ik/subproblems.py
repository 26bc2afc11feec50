"""The Paden-Kahan subproblems: the geometric building blocks of closed-form IK.

Each subproblem finds joint angles that rotate given vectors about given unit axes so that a
geometric condition holds. :math:`R(k, \\theta)` is the rotation about the unit axis k by
:math:`\\theta` (Rodrigues, :func:`dhlab.poe.rot`), and every subproblem reduces to the one
trigonometric equation

.. math::
    A \\cos\\theta + B \\sin\\theta = C \\quad\\Longrightarrow\\quad
    \\theta = \\operatorname{atan2}(B, A) \\pm \\operatorname{atan2}\\big(\\sqrt{A^2 + B^2 - C^2},\\, C\\big)

because :math:`R(k, \\theta) p = (k \\cdot p) k + \\cos\\theta\\, (p - (k \\cdot p) k) + \\sin\\theta\\, k \\times p`.

=======  ==================================================================  =========
name     equation                                                            solutions
=======  ==================================================================  =========
SP1      :math:`R(k, \\theta) p_1 = p_2`                                      1
SP2      :math:`R(k_1, \\theta_1) p_1 = R(k_2, \\theta_2) p_2`                0, 1, 2
SP3      :math:`\\lVert R(k, \\theta) p_1 - p_2 \\rVert = d`                     0, 1, 2
SP4      :math:`h \\cdot R(k, \\theta) p = d`                                   0, 1, 2
SP5      :math:`p_0 + R(k_1, \\theta_1) p_1 = R(k_2, \\theta_2)(p_2 + R(k_3, \\theta_3) p_3)`  0 to 4
SP6      two equations :math:`h_1 \\cdot R(k_1, \\theta_1) p_1 + h_2 \\cdot R(k_2, \\theta_2) p_2 = d_1`, ...  0 to 4
=======  ==================================================================  =========

SP1 to SP3 are Paden's (1985, PhD thesis, UC Berkeley) and Kahan's; they are in Murray, Li &
Sastry, *A Mathematical Introduction to Robotic Manipulation* (1994), sec. 3.2.2, and in Lynch
& Park, *Modern Robotics* (2017), sec. 6.1.3. SP4 to SP6 and the least-squares reading of all
of them follow Elias & Wen, "IK-Geo: Unified robot inverse kinematics using subproblem
decomposition" (arXiv:2211.05737, 2022), sec. III. The formulas and code here are dhlab's own.

When no angle satisfies SP1 to SP4 exactly, the functions return the least-squares angle (the
one that minimises the equation's error, as IK-Geo does) and ``exact=False``; SP5 returns only
exact solutions. Vectors are array-like of 3 floats; axes must be nonzero (they are
normalised).

>>> import numpy as np
>>> theta, exact = sp1([1, 0, 0], [0, 1, 0], [0, 0, 1])
>>> round(theta, 12), exact
(1.570796326795, True)
"""

from __future__ import annotations

import cmath
import math

import numpy as np

__all__ = ["sp1", "sp2", "sp3", "sp4", "sp5", "sp6", "quartic_roots", "sinusoid", "EXACT_TOL"]

EXACT_TOL = 1e-12  # relative: an equation error below EXACT_TOL x (size of the vectors) counts as exact
REAL_ROOT_TOL = 1e-7  # a quartic root with |imag| below this (relative) is a (double) real root split by rounding
SP5_TOL = 1e-13  # ... and it is kept when SP5's equation holds to SP5_TOL x (|p0| + |p1| + |p2| + |p3|)
NEWTON_STEPS = 1  # the fixed polish of SP5/SP6 roots on their own equations (a step, not a loop to convergence)


# --------------------------------------------------------------------- vectors (plain floats)
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _axpy(s, a, b):
    """s a + b."""
    return (s * a[0] + b[0], s * a[1] + b[1], s * a[2] + b[2])


def _norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _rotate(k, c, s, p):
    """:math:`R(k, \\theta) p` from :math:`c = \\cos\\theta, s = \\sin\\theta` (Rodrigues)."""
    kp = _dot(k, p)
    kx = _cross(k, p)
    u = 1.0 - c
    return (
        c * p[0] + s * kx[0] + u * kp * k[0],
        c * p[1] + s * kx[1] + u * kp * k[1],
        c * p[2] + s * kx[2] + u * kp * k[2],
    )


def _vector(v, name):
    arr = np.asarray(v, dtype=float)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be 3 finite numbers, got {v!r}")
    return tuple(arr.tolist())


def _axis(k, name):
    v = _vector(k, name)
    n = _norm(v)
    if n == 0.0:
        raise ValueError(f"{name} is the zero vector: a rotation axis needs a direction")
    return (v[0] / n, v[1] / n, v[2] / n)


# --------------------------------------------------------------------- the shared equation
def sinusoid(A, B, C):
    """Solve :math:`A \\cos\\theta + B \\sin\\theta = C`: ``(thetas, exact)``.

    With :math:`\\rho = \\sqrt{A^2 + B^2}` and :math:`\\phi = \\operatorname{atan2}(B, A)`:
    :math:`\\theta = \\phi \\pm \\operatorname{atan2}(\\sqrt{\\rho^2 - C^2}, C)` (two solutions, one
    when :math:`|C| = \\rho`). When :math:`|C| > \\rho` there is none, and the least-squares angle
    (the extreme of the left side nearest C) is returned with ``exact=False``:
    :math:`\\phi` if C > 0, :math:`\\phi + \\pi` if C < 0. When A = B = 0 the left side does not
    depend on theta: ``([], C == 0)``.

    >>> [round(t, 12) for t in sinusoid(1.0, 0.0, 0.5)[0]]
    [1.047197551197, -1.047197551197]
    """
    phi = math.atan2(B, A)
    rho = math.hypot(A, B)
    if rho == 0.0:
        return [], C == 0.0
    gap = (rho - abs(C)) * (rho + abs(C))  # rho^2 - C^2, without cancellation
    if gap < 0.0:
        return [phi if C > 0.0 else phi + math.pi], False
    half = math.atan2(math.sqrt(gap), C)
    if half == 0.0:
        return [phi], True
    return [phi + half, phi - half], True


# --------------------------------------------------------------------- SP1
def _sp1(p1, p2, k):
    """SP1 on unit k and float tuples: the angle only (least squares; 0 when p1 or p2 is on the axis)."""
    kp = _dot(k, p1)
    perp = _axpy(-kp, k, p1)
    return math.atan2(_dot(p2, _cross(k, p1)), _dot(p2, perp))


def sp1(p1, p2, k):
    """Subproblem 1: :math:`R(k, \\theta)\\, p_1 = p_2`.

    The rotation moves only the part of :math:`p_1` perpendicular to k, so with
    :math:`p_1^\\perp = p_1 - (k \\cdot p_1) k`:

    .. math::
        \\theta = \\operatorname{atan2}\\big(p_2 \\cdot (k \\times p_1),\\; p_2 \\cdot p_1^\\perp\\big),

    which maximises :math:`p_2 \\cdot R(k, \\theta) p_1`, i.e. minimises
    :math:`\\lVert R(k, \\theta) p_1 - p_2 \\rVert` (the least-squares solution). It is exact when
    :math:`k \\cdot p_1 = k \\cdot p_2` and :math:`\\lVert p_1^\\perp \\rVert = \\lVert p_2^\\perp \\rVert`.
    When :math:`p_1` or :math:`p_2` lies on the axis every theta is as good: 0 is returned.

    Returns
    -------
    theta : float
    exact : bool
        The residual :math:`\\lVert R(k, \\theta) p_1 - p_2 \\rVert` is below ``EXACT_TOL`` times the size of the vectors.

    >>> theta, exact = sp1([1, 0, 0], [0, 0, 1], [0, 0, 1])   # p2 on the axis: no exact solution
    >>> round(theta, 12), exact
    (0.0, False)
    """
    p1, p2, k = _vector(p1, "p1"), _vector(p2, "p2"), _axis(k, "k")
    theta = _sp1(p1, p2, k)
    err = _norm(_sub(_rotate(k, math.cos(theta), math.sin(theta), p1), p2))
    return theta, err <= EXACT_TOL * max(1.0, _norm(p1), _norm(p2))


# --------------------------------------------------------------------- SP2
def _sp2(p1, p2, k1, k2):
    """SP2 on unit vectors p1, p2 (same length) and unit, non-parallel k1, k2: ``(pairs, exact)``."""
    k12 = _dot(k1, k2)
    w = _cross(k1, k2)
    ww = 1.0 - k12 * k12  # |k1 x k2|^2
    b1, b2 = _dot(k1, p1), _dot(k2, p2)
    # x = a k1 + b k2 + c (k1 x k2) with k1.x = k1.p1, k2.x = k2.p2 and |x| = |p1| = 1
    a = (b1 - k12 * b2) / ww
    b = (b2 - k12 * b1) / ww
    in_plane = _axpy(a, k1, (b * k2[0], b * k2[1], b * k2[2]))
    rest = 1.0 - _dot(in_plane, in_plane)
    if rest < 0.0:  # the two circles do not meet: least squares in the plane of k1 and k2
        return [(_sp1(p1, in_plane, k1), _sp1(p2, in_plane, k2))], False
    c = math.sqrt(rest / ww)
    pairs = []
    for sign in (1.0, -1.0) if c > 0.0 else (1.0,):
        x = _axpy(sign * c, w, in_plane)
        pairs.append((_sp1(p1, x, k1), _sp1(p2, x, k2)))
    return pairs, True


def sp2(p1, p2, k1, k2):
    """Subproblem 2: :math:`R(k_1, \\theta_1)\\, p_1 = R(k_2, \\theta_2)\\, p_2`.

    Both sides are the same vector x, which keeps its component along each axis and its length:
    :math:`k_1 \\cdot x = k_1 \\cdot p_1`, :math:`k_2 \\cdot x = k_2 \\cdot p_2`, :math:`\\lVert x \\rVert =
    \\lVert p_1 \\rVert`. With :math:`x = a k_1 + b k_2 + c\\, (k_1 \\times k_2)`:

    .. math::
        \\begin{bmatrix} 1 & k_1 \\cdot k_2 \\\\ k_1 \\cdot k_2 & 1 \\end{bmatrix}
        \\begin{bmatrix} a \\\\ b \\end{bmatrix} = \\begin{bmatrix} k_1 \\cdot p_1 \\\\ k_2 \\cdot p_2 \\end{bmatrix},
        \\qquad c = \\pm \\frac{\\sqrt{\\lVert p_1 \\rVert^2 - \\lVert a k_1 + b k_2 \\rVert^2}}{\\lVert k_1 \\times k_2 \\rVert},

    and each angle by SP1 (:math:`p_1 \\to x` about :math:`k_1`, :math:`p_2 \\to x` about :math:`k_2`).
    Two solutions, one when c = 0. The equation needs :math:`\\lVert p_1 \\rVert = \\lVert p_2 \\rVert`;
    the solver works on the unit vectors :math:`p_1 / \\lVert p_1 \\rVert, p_2 / \\lVert p_2 \\rVert`
    (directions), so different lengths only make the result least squares. When the circles do
    not meet (the square root is imaginary) it returns the least-squares pair with c = 0 (both
    points in the plane of :math:`k_1` and :math:`k_2`, facing :math:`a k_1 + b k_2`) and ``exact=False``.

    Raises ValueError when :math:`k_1 \\parallel k_2` (then use SP1) or a vector is zero.

    Returns
    -------
    solutions : list of (theta1, theta2)
    exact : bool

    >>> sols, exact = sp2([1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0])
    >>> exact, len(sols)
    (True, 2)
    """
    p1, p2 = _vector(p1, "p1"), _vector(p2, "p2")
    k1, k2 = _axis(k1, "k1"), _axis(k2, "k2")
    n1, n2 = _norm(p1), _norm(p2)
    if n1 == 0.0 or n2 == 0.0:
        raise ValueError("sp2: p1 and p2 must be nonzero (a zero vector is unchanged by every rotation)")
    if _norm(_cross(k1, k2)) < 1e-12:
        raise ValueError(
            "sp2: k1 and k2 are parallel: R(k1, t1) p1 = R(k2, t2) p2 then fixes only t1 - t2; "
            "use sp1 with the one axis"
        )
    pairs, exact = _sp2(tuple(v / n1 for v in p1), tuple(v / n2 for v in p2), k1, k2)
    return pairs, exact and abs(n1 - n2) <= EXACT_TOL * max(1.0, n1, n2)


# --------------------------------------------------------------------- SP3, SP4
def _sp3_coefficients(p1, p2, k, d):
    """A, B, C of :math:`A \\cos\\theta + B \\sin\\theta = C` for SP3."""
    kp1, kp2 = _dot(k, p1), _dot(k, p2)
    A = _dot(p2, p1) - kp1 * kp2
    B = _dot(p2, _cross(k, p1))
    C = 0.5 * (_dot(p1, p1) + _dot(p2, p2) - d * d) - kp1 * kp2
    return A, B, C


def sp3(p1, p2, k, d):
    """Subproblem 3: :math:`\\lVert R(k, \\theta)\\, p_1 - p_2 \\rVert = d`.

    Squaring, :math:`\\lVert p_1 \\rVert^2 + \\lVert p_2 \\rVert^2 - 2\\, p_2 \\cdot R(k, \\theta) p_1 = d^2`,
    which is :func:`sinusoid` with

    .. math::
        A = p_2 \\cdot p_1 - (k \\cdot p_1)(k \\cdot p_2), \\quad B = p_2 \\cdot (k \\times p_1), \\quad
        C = \\tfrac12 (\\lVert p_1 \\rVert^2 + \\lVert p_2 \\rVert^2 - d^2) - (k \\cdot p_1)(k \\cdot p_2).

    Zero, one or two solutions; when the distance d is out of range, the angle whose distance is
    nearest d (least squares) with ``exact=False``. Raises ValueError when :math:`p_1` or
    :math:`p_2` lies on the axis (the distance does not depend on theta).

    >>> thetas, exact = sp3([1, 0, 0], [0, 0, 0], [0, 0, 1], 1.0)   # every theta: p2 is on the axis
    Traceback (most recent call last):
    ...
    ValueError: sp3: p1 or p2 lies on the axis k, so the distance does not depend on theta
    >>> thetas, exact = sp3([1, 0, 0], [1, 0, 0], [0, 0, 1], 2 ** 0.5)
    >>> sorted(round(t, 12) for t in thetas), exact
    ([-1.570796326795, 1.570796326795], True)
    """
    p1, p2, k = _vector(p1, "p1"), _vector(p2, "p2"), _axis(k, "k")
    d = float(d)
    if not d >= 0.0:
        raise ValueError(f"sp3: the distance d must be >= 0, got {d}")
    A, B, C = _sp3_coefficients(p1, p2, k, d)
    if math.hypot(A, B) <= 1e-14 * max(1.0, _dot(p1, p1) + _dot(p2, p2)):
        raise ValueError("sp3: p1 or p2 lies on the axis k, so the distance does not depend on theta")
    return sinusoid(A, B, C)


def _sp4_coefficients(h, p, k, d):
    kp, kh = _dot(k, p), _dot(k, h)
    return _dot(h, p) - kp * kh, _dot(h, _cross(k, p)), d - kp * kh


def sp4(h, p, k, d):
    """Subproblem 4: :math:`h \\cdot R(k, \\theta)\\, p = d` (rotate p onto a plane).

    :func:`sinusoid` with :math:`A = h \\cdot p - (k \\cdot p)(k \\cdot h)`,
    :math:`B = h \\cdot (k \\times p)`, :math:`C = d - (k \\cdot p)(k \\cdot h)`. Zero, one or two
    solutions; least squares (``exact=False``) when the plane misses the circle. Raises
    ValueError when h is parallel to k or p to k (then :math:`h \\cdot R p` does not depend on theta).

    >>> thetas, exact = sp4([0, 1, 0], [1, 0, 0], [0, 0, 1], 1.0)
    >>> [round(t, 12) for t in thetas], exact
    ([1.570796326795], True)
    """
    h, p, k = _axis(h, "h"), _vector(p, "p"), _axis(k, "k")
    A, B, C = _sp4_coefficients(h, p, k, float(d))
    if math.hypot(A, B) <= 1e-14 * max(1.0, _norm(p)):
        raise ValueError("sp4: h or p is parallel to the axis k, so h . R(k, theta) p does not depend on theta")
    return sinusoid(A, B, C)


# --------------------------------------------------------------------- the quartic
def _cubic_root_largest(A, B, C):
    """The root of largest modulus of :math:`m^3 + A m^2 + B m + C` (Cardano, complex arithmetic)."""
    P = B - A * A / 3.0
    Q = 2.0 * A**3 / 27.0 - A * B / 3.0 + C
    disc = cmath.sqrt(Q * Q / 4.0 + P**3 / 27.0)
    u3 = -Q / 2.0 + disc if abs(-Q / 2.0 + disc) >= abs(-Q / 2.0 - disc) else -Q / 2.0 - disc
    if u3 == 0:
        return -A / 3.0  # triple root
    u = u3 ** (1.0 / 3.0)
    best = None
    for w in (1.0, complex(-0.5, math.sqrt(3.0) / 2.0), complex(-0.5, -math.sqrt(3.0) / 2.0)):
        z = u * w
        m = z - P / (3.0 * z) - A / 3.0
        if best is None or abs(m) > abs(best):
            best = m
    for _ in range(2):  # Newton polish of the resolvent root
        f = ((best + A) * best + B) * best + C
        df = (3.0 * best + 2.0 * A) * best + B
        if df == 0:
            break
        best -= f / df
    return best


def quartic_roots(c4, c3, c2, c1, c0):
    """The four complex roots of :math:`c_4 x^4 + c_3 x^3 + c_2 x^2 + c_1 x + c_0` (Ferrari), each polished.

    Depressed by :math:`x = y - b/4` (:math:`b = c_3/c_4`, ...) to :math:`y^4 + p y^2 + q y + r = 0`;
    for a root m of the resolvent cubic :math:`m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0`,
    :math:`(y^2 + p/2 + m)^2 = 2m\\,(y - q/(4m))^2`, which splits into the two quadratics
    :math:`y^2 \\mp s y + p/2 + m \\pm q/(2s) = 0`, :math:`s = \\sqrt{2m}` (Ferrari, in e.g. Abramowitz &
    Stegun 1964, eq. 3.8.3). For q = 0 it is the quadratic in :math:`y^2`. Each root then takes two
    Newton steps on the quartic itself (a fixed number: a polish, not an iteration to convergence).

    >>> sorted(round(r.real, 12) for r in quartic_roots(1.0, -10.0, 35.0, -50.0, 24.0))
    [1.0, 2.0, 3.0, 4.0]
    """
    if c4 == 0.0:
        raise ValueError("quartic_roots: the leading coefficient c4 is 0 (not a quartic)")
    b, c, d, e = c3 / c4, c2 / c4, c1 / c4, c0 / c4
    p = c - 3.0 * b * b / 8.0
    q = d - b * c / 2.0 + b**3 / 8.0
    r = e - b * d / 4.0 + b * b * c / 16.0 - 3.0 * b**4 / 256.0
    size = 1.0 + abs(p) + abs(r) ** 0.5
    if abs(q) <= 1e-14 * size**1.5:
        disc = cmath.sqrt(p * p - 4.0 * r)
        ys = []
        for z in ((-p + disc) / 2.0, (-p - disc) / 2.0):
            y = cmath.sqrt(z)
            ys += [y, -y]
    else:
        m = _cubic_root_largest(p, p * p / 4.0 - r, -q * q / 8.0)
        s = cmath.sqrt(2.0 * m)
        ys = []
        for sign in (1.0, -1.0):
            bq, cq = -sign * s, p / 2.0 + m + sign * q / (2.0 * s)
            root = cmath.sqrt(bq * bq - 4.0 * cq)
            ys += [(-bq + root) / 2.0, (-bq - root) / 2.0]
    roots = []
    for y in ys:
        x = y - b / 4.0
        for _ in range(2):
            f = (((x + b) * x + c) * x + d) * x + e
            df = ((4.0 * x + 3.0 * b) * x + 2.0 * c) * x + d
            if df == 0:
                break
            x -= f / df
        roots.append(x)
    return roots


def _quartic_real(c4, c3, c2, c1, c0):
    """:func:`quartic_roots` in real arithmetic (the hot path of SP5 and SP6): four (re, im) pairs.

    The same steps with the resolvent's largest real root (see :func:`real_quartic_roots_batch`):
    a quadratic with a negative discriminant gives the complex pair :math:`re \\pm i\\, im`
    (:math:`im > 0`, not polished), the real roots take the two Newton steps on the quartic.
    """
    b, c, d, e = c3 / c4, c2 / c4, c1 / c4, c0 / c4
    bb = b * b
    p = c - 0.375 * bb
    q = d - 0.5 * b * c + 0.125 * bb * b
    r = e - 0.25 * b * d + bb * c / 16.0 - 3.0 * bb * bb / 256.0
    size = 1.0 + abs(p) + math.sqrt(abs(r))
    shift = -0.25 * b
    if abs(q) <= 1e-14 * size * math.sqrt(size):  # biquadratic: y^2 = (-p +- sqrt(p^2 - 4 r)) / 2
        dq = p * p - 4.0 * r
        pairs = []
        if dq >= 0.0:
            root = math.sqrt(dq)
            for z in (0.5 * (-p + root), 0.5 * (-p - root)):
                if z >= 0.0:
                    y = math.sqrt(z)
                    pairs += [(shift + y, 0.0), (shift - y, 0.0)]
                else:
                    y = math.sqrt(-z)
                    pairs += [(shift, y), (shift, y)]
        else:  # z = (-p +- i sqrt(-dq)) / 2, a conjugate pair: y = +-sqrt(z), +-conj(sqrt(z))
            y = cmath.sqrt(complex(-0.5 * p, 0.5 * math.sqrt(-dq)))
            pairs = [(shift + y.real, abs(y.imag)), (shift - y.real, abs(y.imag))] * 2
    else:
        # resolvent m^3 + A m^2 + B m + C, its largest real root (> 0 since C = -q^2/8 < 0)
        A, B, C = p, 0.25 * p * p - r, -0.125 * q * q
        P = B - A * A / 3.0
        Q = A * (2.0 * A * A / 27.0 - B / 3.0) + C
        D = 0.25 * Q * Q + P * P * P / 27.0
        if D > 0.0:
            u = -0.5 * Q - math.copysign(math.sqrt(D), Q)
            u = math.copysign(abs(u) ** (1.0 / 3.0), u)
            z = u - P / (3.0 * u) if u != 0.0 else 0.0
        elif P < 0.0:
            rad = math.sqrt(-P / 3.0)
            z = 2.0 * rad * math.cos(math.acos(max(-1.0, min(1.0, 1.5 * Q / P / rad))) / 3.0)
        else:
            z = 0.0
        m = z - A / 3.0
        for _ in range(2):  # Newton polish of the resolvent root
            f = ((m + A) * m + B) * m + C
            df = (3.0 * m + 2.0 * A) * m + B
            if df == 0.0:
                break
            m -= f / df
        m = max(m, 1e-300)
        s = math.sqrt(2.0 * m)
        pairs = []
        for sign in (1.0, -1.0):
            bq = -sign * s
            disc = bq * bq - 4.0 * (0.5 * p + m + sign * q / (2.0 * s))
            mid = shift - 0.5 * bq
            if disc >= 0.0:
                half = 0.5 * math.sqrt(disc)
                pairs += [(mid + half, 0.0), (mid - half, 0.0)]
            else:
                half = 0.5 * math.sqrt(-disc)
                pairs += [(mid, half), (mid, half)]
    out = []
    for x, im in pairs:
        if im == 0.0:
            for _ in range(2):  # Newton polish on the quartic itself
                f = (((x + b) * x + c) * x + d) * x + e
                df = ((4.0 * x + 3.0 * b) * x + 2.0 * c) * x + d
                if df == 0.0:
                    break
                x -= f / df
        out.append((x, im))
    return out


# --------------------------------------------------------------------- SP5
def _sinusoid_terms(k, p, v):
    """(constant, cos, sin) coefficients of :math:`v \\cdot R(k, \\theta) p`."""
    kp = _dot(k, p)
    return kp * _dot(k, v), _dot(v, p) - kp * _dot(k, v), _dot(v, _cross(k, p))


# the shifts phi of _two_sinusoids (t = phi + t'), with their cos and sin
_SHIFTS = tuple((v, math.cos(v), math.sin(v)) for v in (0.0, 0.5 * math.pi, math.pi, -0.5 * math.pi))


def _two_sinusoids(first, second, name):
    """Angle pairs (t, t') with :math:`a_0 + a_1 c + a_2 s = g_0 + g_1 c' + g_2 s'` and
    :math:`b_0 + b_1 c + b_2 s = e_0 + e_1 c' + e_2 s'` (the shared step of SP5 and SP6).

    ``first = ((a0, a1, a2), (b0, b1, b2))`` for t, ``second = ((g0, g1, g2), (e0, e1, e2))`` for t'.
    The 2x2 system is solved for the (cos, sin) of one angle, :math:`m + N x` with x the (cos, sin)
    of the other, which must lie on the unit circle: :math:`x^T N^T N x + 2 m^T N x + m^T m - 1 = 0`,
    a quartic in :math:`\\tan(t/2)` after a shift that keeps its roots finite (see :func:`sp5`).
    Each pair then takes ``NEWTON_STEPS`` Newton steps on the two equations themselves (a fixed polish, not an
    iteration to convergence; skipped at a double root). Returns a list of ``(t, t', doubtful)``,
    ``doubtful`` when the root came with a small imaginary part (a near-double root) and the
    caller should check its equation.
    """
    (a0, a1, a2), (b0, b1, b2) = first
    (g0, g1, g2), (e0, e1, e2) = second
    det2 = g1 * e2 - g2 * e1
    det1 = a1 * b2 - a2 * b1
    scale2 = math.hypot(g1, g2) * math.hypot(e1, e2)
    scale1 = math.hypot(a1, a2) * math.hypot(b1, b2)
    # solve the 2x2 system for the (cos, sin) of one angle, keep the other one free: the better-conditioned way
    if abs(det2) * max(scale1, 1e-300) >= abs(det1) * max(scale2, 1e-300):
        if scale2 == 0.0 or abs(det2) <= 1e-12 * scale2:
            raise ValueError(f"{name}: the two equations do not fix the second angle; decompose differently")
        free_first, M, rhs0, rhs = True, (g1, g2, e1, e2), (a0 - g0, b0 - e0), (a1, a2, b1, b2)
        det = det2
    else:
        if scale1 == 0.0 or abs(det1) <= 1e-12 * scale1:
            raise ValueError(f"{name}: the two equations do not fix the first angle; decompose differently")
        free_first, M, rhs0, rhs = False, (a1, a2, b1, b2), (g0 - a0, e0 - b0), (g1, g2, e1, e2)
        det = det1
    m11, m12, m21, m22 = M
    # (cos, sin) of the dependent angle = m + N (cos, sin) of the free one, with M^-1 = adj(M) / det
    m0, m1 = (m22 * rhs0[0] - m12 * rhs0[1]) / det, (-m21 * rhs0[0] + m11 * rhs0[1]) / det
    n11 = (m22 * rhs[0] - m12 * rhs[2]) / det
    n12 = (m22 * rhs[1] - m12 * rhs[3]) / det
    n21 = (-m21 * rhs[0] + m11 * rhs[2]) / det
    n22 = (-m21 * rhs[1] + m11 * rhs[3]) / det
    # |m + N x|^2 = 1 on the unit circle x = (cos t, sin t): x'Gx + 2 g.x + K = 0
    G11, G12, G22 = n11 * n11 + n21 * n21, n11 * n12 + n21 * n22, n12 * n12 + n22 * n22
    h1, h2 = n11 * m0 + n21 * m1, n12 * m0 + n22 * m1
    K = m0 * m0 + m1 * m1 - 1.0
    # pick the shift phi (t = phi + t') whose t' = pi is farthest from a root: the leading coefficient
    lead, phi = G11 - 2.0 * h1 + K, 0
    for value, shift in ((G22 - 2.0 * h2 + K, 1), (G11 + 2.0 * h1 + K, 2), (G22 + 2.0 * h2 + K, 3)):
        if abs(value) > abs(lead):
            lead, phi = value, shift
    size = abs(G11) + abs(G12) + abs(G22) + abs(h1) + abs(h2) + abs(K)
    if abs(lead) <= 1e-14 * size:
        raise ValueError(f"{name}: the equations hold for every angle (a degenerate instance); decompose differently")
    phi, cp, sp = _SHIFTS[phi]  # (phi in 0, pi/2, pi, -pi/2, with math.cos and math.sin of it)
    # G' = R(phi)' G R(phi), g' = R(phi)' g
    A11 = cp * cp * G11 + 2 * cp * sp * G12 + sp * sp * G22
    A22 = sp * sp * G11 - 2 * cp * sp * G12 + cp * cp * G22
    A12 = cp * sp * (G22 - G11) + (cp * cp - sp * sp) * G12
    q1, q2 = cp * h1 + sp * h2, -sp * h1 + cp * h2
    # tan-half-angle tau: c = (1 - tau^2)/(1 + tau^2), s = 2 tau/(1 + tau^2), times (1 + tau^2)^2
    coeffs = (A11 - 2 * q1 + K, 4 * q2 - 4 * A12, -2 * A11 + 4 * A22 + 2 * K, 4 * A12 + 4 * q2, A11 + 2 * q1 + K)
    out = []
    atan, cos, sin, hypot, atan2 = math.atan, math.cos, math.sin, math.hypot, math.atan2
    for tau, im in _quartic_real(*coeffs):
        size_tau = 1.0 + abs(tau)
        if im > REAL_ROOT_TOL * size_tau:
            continue
        t = phi + 2.0 * atan(tau)
        c, s = cos(t), sin(t)
        cu, su = m0 + n11 * c + n12 * s, m1 + n21 * c + n22 * s
        norm = hypot(cu, su)
        gap = abs(norm - 1.0)
        if gap > 1e-6:  # a complex pair's real part, not a root: no solution
            continue
        other = atan2(su, cu)
        if free_first:  # (the cos and sin of both angles for the first Newton step: c, s and (cu, su) / |(cu, su)|)
            t1, t2, c1, s1, c2, s2 = t, other, c, s, cu / norm, su / norm
        else:
            t1, t2, c1, s1, c2, s2 = other, t, cu / norm, su / norm, c, s
        for step in range(NEWTON_STEPS):  # polish: Newton steps on the two original equations in (t1, t2)
            if step:
                c1, s1, c2, s2 = cos(t1), sin(t1), cos(t2), sin(t2)
            F1 = a0 + a1 * c1 + a2 * s1 - (g0 + g1 * c2 + g2 * s2)
            F2 = b0 + b1 * c1 + b2 * s1 - (e0 + e1 * c2 + e2 * s2)
            J11, J12 = a2 * c1 - a1 * s1, g1 * s2 - g2 * c2
            J21, J22 = b2 * c1 - b1 * s1, e1 * s2 - e2 * c2
            det = J11 * J22 - J12 * J21
            if abs(det) <= 1e-12 * (J11 * J11 + J12 * J12 + J21 * J21 + J22 * J22):
                break  # a double root: Newton would not help
            t1 -= (F1 * J22 - F2 * J12) / det
            t2 -= (J11 * F2 - J21 * F1) / det
        doubtful = im > 1e-12 * size_tau or gap > 1e-9
        out.append((t1, t2, doubtful))
    return out


def _sp5_terms(p0, p1, k1, k2):
    """((a0, a1, a2), (b0, b1, b2)) of :math:`k_2 \\cdot u` and :math:`\\lVert u \\rVert^2`, :math:`u = p_0 + R(k_1, t) p_1`."""
    a0, a1, a2 = _sinusoid_terms(k1, p1, k2)
    b0, b1, b2 = _sinusoid_terms(k1, p1, p0)
    return (a0 + _dot(k2, p0), a1, a2), (_dot(p0, p0) + _dot(p1, p1) + 2.0 * b0, 2.0 * b1, 2.0 * b2)


def _sp5(p0, p1, p2, p3, k1, k2, k3, w_terms=None):
    """SP5 on float tuples and unit axes: list of (theta1, theta2, theta3), exact solutions only.

    ``w_terms``: :func:`_sp5_terms` of (p2, p3, k3, k2), when the caller has it already (constant
    for a robot). Raises ValueError when the instance is degenerate (see :func:`sp5`).
    """
    pairs = _two_sinusoids(_sp5_terms(p0, p1, k1, k2), w_terms or _sp5_terms(p2, p3, k3, k2), "sp5")
    out = []
    for t1, t3, doubtful in pairs:
        u = _add(p0, _rotate(k1, math.cos(t1), math.sin(t1), p1))
        w = _add(p2, _rotate(k3, math.cos(t3), math.sin(t3), p3))
        t2 = _sp1(w, u, k2)
        if doubtful:  # a near-double root: keep it only if it solves SP5
            tol = SP5_TOL * (_norm(p0) + _norm(p1) + _norm(p2) + _norm(p3))
            if _norm(_sub(u, _rotate(k2, math.cos(t2), math.sin(t2), w))) > tol:
                continue
        out.append((t1, t2, t3))
    return out


def sp5(p0, p1, p2, p3, k1, k2, k3):
    """Subproblem 5: :math:`p_0 + R(k_1, \\theta_1)\\, p_1 = R(k_2, \\theta_2)\\,(p_2 + R(k_3, \\theta_3)\\, p_3)`.

    Write :math:`u = p_0 + R(k_1, \\theta_1) p_1` and :math:`w = p_2 + R(k_3, \\theta_3) p_3`. A rotation
    about :math:`k_2` takes w to u exactly when it keeps the component along :math:`k_2` and the
    length:

    .. math::
        k_2 \\cdot u = k_2 \\cdot w, \\qquad \\lVert u \\rVert^2 = \\lVert w \\rVert^2 .

    Each side is a sinusoid of one angle, :math:`a_0 + a_1 c_1 + a_2 s_1 = g_0 + g_1 c_3 + g_2 s_3` and
    :math:`b_0 + b_1 c_1 + b_2 s_1 = e_0 + e_1 c_3 + e_2 s_3`. Solving this linear system for
    :math:`(c_3, s_3)` gives :math:`(c_3, s_3) = m + N (c_1, s_1)`, and :math:`c_3^2 + s_3^2 = 1` is
    :math:`x^T N^T N x + 2 m^T N x + m^T m - 1 = 0` on the unit circle :math:`x = (c_1, s_1)`: with
    :math:`\\tau = \\tan(\\theta_1 / 2)` a quartic, solved in closed form (:func:`quartic_roots`, with
    theta1 first shifted so that no root sits at :math:`\\tau = \\infty`). The real roots give
    theta1, then theta3 = atan2 of :math:`m + N x`, then theta2 by SP1 (:math:`w \\to u` about
    :math:`k_2`). The system is solved for theta1 instead when that is better conditioned. This
    reduction is dhlab's; IK-Geo (Elias & Wen 2022, sec. III-E) reaches a quartic by another route.

    Up to 4 solutions; only exact ones are returned (an empty list when there is none), so
    there is no least-squares flag. A root that rounding moved off the real axis (a near-double
    root, |imag| < ``REAL_ROOT_TOL``) is kept when the equation holds to ``SP5_TOL`` times the
    size of the vectors. Raises ValueError for a degenerate instance where the two
    conditions do not fix an angle (e.g. :math:`k_2 \\parallel k_3` and :math:`k_2 \\parallel k_1`
    both, or zero vectors so that a side is constant): such arms take SP3/SP4 instead.

    Returns
    -------
    list of (theta1, theta2, theta3)

    >>> import numpy as np
    >>> from dhlab.poe import rot
    >>> k1, k2, k3 = np.eye(3)
    >>> p0, p1, p2, p3 = np.array([0.3, 0.1, 0.2]), np.array([1.0, 0.2, 0.0]), np.array([0.0, 0.5, 0.4]), np.array([0.2, 0.0, 0.7])
    >>> t = (0.4, -1.1, 2.0)
    >>> p0 = rot(k2, t[1]) @ (p2 + rot(k3, t[2]) @ p3) - rot(k1, t[0]) @ p1
    >>> any(np.allclose(s, t, atol=1e-9) for s in sp5(p0, p1, p2, p3, k1, k2, k3))
    True
    """
    vecs = [_vector(v, name) for v, name in ((p0, "p0"), (p1, "p1"), (p2, "p2"), (p3, "p3"))]
    axes = [_axis(k, name) for k, name in ((k1, "k1"), (k2, "k2"), (k3, "k3"))]
    return _sp5(*vecs, *axes)


# --------------------------------------------------------------------- SP6
def _sp6(h, k, p, d1, d2):
    """SP6 on float tuples (h, k: 4 unit vectors each, p: 4 vectors): list of (theta1, theta2), exact only."""

    def terms(i):
        return _sinusoid_terms(k[i], p[i], h[i])

    (x0, x1, x2), (y0, y1, y2) = terms(0), terms(2)
    (z0, z1, z2), (w0, w1, w2) = terms(1), terms(3)
    pairs = _two_sinusoids(((x0, x1, x2), (y0, y1, y2)), ((d1 - z0, -z1, -z2), (d2 - w0, -w1, -w2)), "sp6")
    out = []
    size = 1.0 + abs(d1) + abs(d2) + sum(_norm(v) for v in p)
    for t1, t2, doubtful in pairs:
        if doubtful:
            c1, s1, c2, s2 = math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2)
            r1 = _dot(h[0], _rotate(k[0], c1, s1, p[0])) + _dot(h[1], _rotate(k[1], c2, s2, p[1])) - d1
            r2 = _dot(h[2], _rotate(k[2], c1, s1, p[2])) + _dot(h[3], _rotate(k[3], c2, s2, p[3])) - d2
            if math.hypot(r1, r2) > SP5_TOL * size:
                continue
        out.append((t1, t2))
    return out


def sp6(h, k, p, d1, d2):
    """Subproblem 6: two equations in two angles (Elias & Wen 2022, sec. III-F),

    .. math::
        h_1 \\cdot R(k_1, \\theta_1) p_1 + h_2 \\cdot R(k_2, \\theta_2) p_2 = d_1, \\qquad
        h_3 \\cdot R(k_3, \\theta_1) p_3 + h_4 \\cdot R(k_4, \\theta_2) p_4 = d_2 .

    Each term is a sinusoid (:func:`sp4`'s A, B and constant), so the pair is the linear system of
    :func:`sp5`'s second step, :math:`a_0 + a \\cdot x_1 = g_0 + g \\cdot x_2`, :math:`b_0 + b \\cdot x_1 = e_0 + e
    \\cdot x_2` for :math:`x_i = (\\cos\\theta_i, \\sin\\theta_i)`, and the unit circle of the dependent angle
    gives a quartic, solved in closed form. Up to 4 solutions; exact ones only. Raises ValueError
    for a degenerate instance (the equations do not fix an angle).

    Parameters
    ----------
    h, k, p : array-like, shape (4, 3)
        :math:`h_1..h_4`, the axes :math:`k_1..k_4` and :math:`p_1..p_4`, one per row.
    d1, d2 : float

    Returns
    -------
    list of (theta1, theta2)

    >>> import numpy as np
    >>> from dhlab.poe import rot
    >>> rng = np.random.default_rng(0)
    >>> h, k, p = rng.normal(size=(4, 3)), rng.normal(size=(4, 3)), rng.normal(size=(4, 3))
    >>> h /= np.linalg.norm(h, axis=1, keepdims=True); k /= np.linalg.norm(k, axis=1, keepdims=True)
    >>> t1, t2 = 0.7, -2.1
    >>> d1 = h[0] @ rot(k[0], t1) @ p[0] + h[1] @ rot(k[1], t2) @ p[1]
    >>> d2 = h[2] @ rot(k[2], t1) @ p[2] + h[3] @ rot(k[3], t2) @ p[3]
    >>> any(np.allclose(s, (t1, t2), atol=1e-9) for s in sp6(h, k, p, d1, d2))
    True
    """
    H, K, P = (np.asarray(v, dtype=float) for v in (h, k, p))
    if H.shape != (4, 3) or K.shape != (4, 3) or P.shape != (4, 3):
        raise ValueError(f"sp6: h, k and p must have shape (4, 3), got {H.shape}, {K.shape}, {P.shape}")
    hs = tuple(_vector(v, f"h{i + 1}") for i, v in enumerate(H))
    ks = tuple(_axis(v, f"k{i + 1}") for i, v in enumerate(K))
    ps = tuple(_vector(v, f"p{i + 1}") for i, v in enumerate(P))
    return _sp6(hs, ks, ps, float(d1), float(d2))


# --------------------------------------------------------------------- batch twins (arrays of N instances)
def quartic_roots_batch(c4, c3, c2, c1, c0):
    """:func:`quartic_roots` for arrays of N quartics: the same Ferrari steps and Newton polish, shape (4, N) complex.

    Bound to the scalar version by ``tests/test_subproblems.py``. ``c4`` must be nonzero everywhere.

    :math:`x^4 - 5x^2 + 4 = (x^2 - 1)(x^2 - 4)` and :math:`x^4 - 1` as one batch, shape (4, N):

    >>> roots = quartic_roots_batch([1.0, 1.0], [0.0, 0.0], [-5.0, 0.0], [0.0, 0.0], [4.0, -1.0])
    >>> roots.shape, sorted(np.round(roots[:, 0].real, 12).tolist())
    ((4, 2), [-2.0, -1.0, 1.0, 2.0])
    >>> bool(np.allclose(sorted(roots[:, 0], key=lambda z: z.real), sorted(quartic_roots(1, 0, -5, 0, 4), key=lambda z: z.real)))
    True
    """
    c4 = np.asarray(c4, dtype=complex)
    b, c, d, e = (np.asarray(v, dtype=complex) / c4 for v in (c3, c2, c1, c0))
    p = c - 3.0 * b * b / 8.0
    q = d - b * c / 2.0 + b**3 / 8.0
    r = e - b * d / 4.0 + b * b * c / 16.0 - 3.0 * b**4 / 256.0
    size = 1.0 + np.abs(p) + np.abs(r) ** 0.5
    biquadratic = np.abs(q) <= 1e-14 * size**1.5
    # resolvent cubic m^3 + A m^2 + B m + C = 0, its root of largest modulus (Cardano)
    A, B, C = p, p * p / 4.0 - r, -q * q / 8.0
    P = B - A * A / 3.0
    Q = 2.0 * A**3 / 27.0 - A * B / 3.0 + C
    disc = np.sqrt(Q * Q / 4.0 + P**3 / 27.0)
    u3 = np.where(np.abs(-Q / 2.0 + disc) >= np.abs(-Q / 2.0 - disc), -Q / 2.0 + disc, -Q / 2.0 - disc)
    triple = u3 == 0
    u = np.where(triple, 1.0, u3) ** (1.0 / 3.0)
    best = np.full(u.shape, np.nan, dtype=complex)
    for w in (1.0, complex(-0.5, math.sqrt(3.0) / 2.0), complex(-0.5, -math.sqrt(3.0) / 2.0)):
        z = u * w
        m = z - P / (3.0 * z) - A / 3.0
        best = np.where(np.isnan(best) | (np.abs(m) > np.abs(best)), m, best)
    best = np.where(triple, -A / 3.0, best)
    for _ in range(2):
        f = ((best + A) * best + B) * best + C
        df = (3.0 * best + 2.0 * A) * best + B
        best = np.where(df == 0, best, best - f / np.where(df == 0, 1.0, df))
    s = np.sqrt(2.0 * np.where(biquadratic, 1.0, best))
    ys = []
    for sign in (1.0, -1.0):
        bq, cq = -sign * s, p / 2.0 + best + sign * q / (2.0 * s)
        root = np.sqrt(bq * bq - 4.0 * cq)
        ys += [(-bq + root) / 2.0, (-bq - root) / 2.0]
    dq = np.sqrt(p * p - 4.0 * r)
    z1, z2 = np.sqrt((-p + dq) / 2.0), np.sqrt((-p - dq) / 2.0)
    ys = [np.where(biquadratic, zb, y) for y, zb in zip(ys, (z1, -z1, z2, -z2))]
    roots = np.empty((4,) + np.shape(c4), dtype=complex)
    for i, y in enumerate(ys):
        x = y - b / 4.0
        for _ in range(2):
            f = (((x + b) * x + c) * x + d) * x + e
            df = ((4.0 * x + 3.0 * b) * x + 2.0 * c) * x + d
            x = np.where(df == 0, x, x - f / np.where(df == 0, 1.0, df))
        roots[i] = x
    return roots


NEAR_DOUBLE = (
    1e-6  # the batch quartic: two roots within this (relative) of each other, the pose goes to the scalar path
)


def real_quartic_roots_batch(c4, c3, c2, c1, c0):
    """The real roots of N quartics in real arithmetic: ``(x (4, N), real (4, N), near (N,))``.

    The steps of :func:`quartic_roots` (depressed quartic, Ferrari's resolvent cubic, two
    quadratics, two Newton steps per root), with the resolvent's largest real root (positive when
    :math:`q \\ne 0`: the cubic is :math:`-q^2/8 < 0` at 0) by Cardano or the trigonometric form,
    so every step stays real and no complex array is built (numpy's complex square roots cost
    ten times the real ones). ``real`` marks the real roots (a quadratic with a discriminant
    >= 0); ``near`` marks the quartics with two roots within ``NEAR_DOUBLE`` of each other
    (relative): a real or a complex pair of one quadratic, or two real roots of the two. There
    the scalar :func:`quartic_roots` decides whether a root is real, and the batch solvers send
    those poses to the scalar path. ``c4`` nonzero.

    :math:`(x-1)(x-2)(x-3)(x-4)` and :math:`x^4 + 1` (no real root):

    >>> x, real, near = real_quartic_roots_batch([1.0, 1.0], [-10.0, 0.0], [35.0, 0.0], [-50.0, 0.0], [24.0, 1.0])
    >>> sorted(np.round(x[:, 0][real[:, 0]], 12).tolist()), int(real[:, 1].sum()), near.tolist()
    ([1.0, 2.0, 3.0, 4.0], 0, [False, False])
    """
    c4 = np.asarray(c4, dtype=float)
    b, c, d, e = (np.asarray(v, dtype=float) / c4 for v in (c3, c2, c1, c0))
    bb = b * b
    p = c - 0.375 * bb
    q = d - 0.5 * b * c + 0.125 * bb * b
    r = e - 0.25 * b * d + bb * c / 16.0 - 3.0 * bb * bb / 256.0
    size = 1.0 + np.abs(p) + np.sqrt(np.abs(r))
    biquadratic = np.abs(q) <= 1e-14 * size * np.sqrt(size)
    # resolvent m^3 + A m^2 + B m + C (A = p, B = p^2/4 - r, C = -q^2/8), m = z - A/3: z^3 + P z + Q
    A, B, C = p, 0.25 * p * p - r, -0.125 * q * q
    P = B - A * A / 3.0
    Q = A * (2.0 * A * A / 27.0 - B / 3.0) + C
    D = 0.25 * Q * Q + P * P * P / 27.0
    one = D > 0.0
    u = np.cbrt(-0.5 * Q - np.copysign(np.sqrt(np.where(one, D, 0.0)), Q))  # Cardano, the larger cube
    u = np.where(u == 0.0, 1.0, u)
    z_one = np.where(one & (np.abs(P) + np.abs(Q) > 0.0), u - P / (3.0 * u), 0.0)
    Pn = np.where(one, -1.0, np.minimum(P, 0.0))
    rad = np.sqrt(-Pn / 3.0)
    arg = np.clip(
        np.where(one, 0.0, 1.5 * Q / np.where(Pn == 0.0, -1.0, Pn) / np.where(rad == 0.0, 1.0, rad)), -1.0, 1.0
    )
    z = np.where(one, z_one, 2.0 * rad * np.cos(np.arccos(arg) / 3.0))
    m = z - A / 3.0
    for _ in range(2):  # Newton polish of the resolvent root, as in the scalar version
        f = ((m + A) * m + B) * m + C
        df = (3.0 * m + 2.0 * A) * m + B
        m = np.where(df == 0.0, m, m - f / np.where(df == 0.0, 1.0, df))
    m = np.where(biquadratic, 1.0, m)
    near = ~biquadratic & (m <= 1e-300)
    m = np.maximum(m, 1e-300)
    s = np.sqrt(2.0 * m)
    x = np.empty((4,) + c4.shape)
    real = np.empty((4,) + c4.shape, dtype=bool)
    shift = -0.25 * b
    for i, sign in enumerate((1.0, -1.0)):
        bq = -sign * s
        cq = 0.5 * p + m + sign * q / (2.0 * s)
        disc = bq * bq - 4.0 * cq
        half = 0.5 * np.sqrt(np.abs(disc))
        near |= half <= NEAR_DOUBLE * (1.0 + np.abs(shift - 0.5 * bq))
        x[2 * i], x[2 * i + 1] = shift - 0.5 * bq + half, shift - 0.5 * bq - half
        real[2 * i] = real[2 * i + 1] = disc >= 0.0
    if biquadratic.any():  # y^4 + p y^2 + r = 0: y^2 = (-p +- sqrt(p^2 - 4 r)) / 2
        dq = p * p - 4.0 * r
        rq = 0.5 * np.sqrt(np.abs(dq))
        nb = biquadratic & (rq <= NEAR_DOUBLE * (1.0 + np.abs(p)))
        for i, zq in enumerate((-0.5 * p + rq, -0.5 * p - rq)):
            y = np.sqrt(np.abs(zq))
            nb |= biquadratic & (y <= NEAR_DOUBLE * (1.0 + np.abs(shift)))
            ok = (dq >= 0.0) & (zq >= 0.0)
            for k, ys in enumerate((y, -y)):
                x[2 * i + k] = np.where(biquadratic, shift + ys, x[2 * i + k])
                real[2 * i + k] = np.where(biquadratic, ok, real[2 * i + k])
        near = np.where(biquadratic, nb, near)
    for _ in range(2):  # Newton polish on the quartic itself
        f = (((x + b) * x + c) * x + d) * x + e
        df = ((4.0 * x + 3.0 * b) * x + 2.0 * c) * x + d
        x = np.where(df == 0.0, x, x - f / np.where(df == 0.0, 1.0, df))
    for i, j in ((0, 2), (0, 3), (1, 2), (1, 3)):  # a double real root may have one copy in each quadratic
        near |= real[i] & real[j] & (np.abs(x[i] - x[j]) <= 2.0 * NEAR_DOUBLE * (1.0 + np.abs(x[i])))
    return x, real, near


_PHI_A, _COS_PHI, _SIN_PHI = np.array(_SHIFTS).T.copy()  # the shifts of _two_sinusoids, their cos and sin
STEP_LIMIT = 1e-5  # a Newton step larger than this (rad): the batch leaves the root to the scalar path


def _hypot(x, y):
    return np.sqrt(x * x + y * y) if isinstance(x, np.ndarray) or isinstance(y, np.ndarray) else math.hypot(x, y)


def _two_sinusoids_batch(first, second):
    """:func:`_two_sinusoids` for N instances (coefficients floats or (N,) arrays).

    Returns ``(t, t2, cs, ok, doubtful, degenerate)``: angles (4, N), ``cs`` their cosines and sines
    ``(cos t, sin t, cos t2, sin t2)`` (4, N) each, ``ok`` (4, N) where the root is a solution,
    ``doubtful`` (4, N) where the scalar version would check its equation (or the Newton step
    exceeds ``STEP_LIMIT``), and ``degenerate`` (N,) where the scalar version raises. Same steps
    and the same choices; the cosines and sines come without trigonometric calls (numpy's cost
    forty multiplications each): those of the root from its tangent half-angle, those of the
    dependent angle from the point on the circle, and after the Newton step by the rotation
    through the step (its Taylor series, exact to rounding below ``STEP_LIMIT``).
    """
    (a0, a1, a2), (b0, b1, b2) = first
    (g0, g1, g2), (e0, e1, e2) = second
    shape = np.broadcast(a0, a1, a2, b0, b1, b2, g0, g1, g2, e0, e1, e2).shape
    det2, det1 = g1 * e2 - g2 * e1, a1 * b2 - a2 * b1
    scale2 = _hypot(g1, g2) * _hypot(e1, e2)
    scale1 = _hypot(a1, a2) * _hypot(b1, b2)
    free_first = np.abs(det2) * np.maximum(scale1, 1e-300) >= np.abs(det1) * np.maximum(scale2, 1e-300)
    free_first = np.broadcast_to(free_first, shape)
    if free_first.all():  # (the common case, one branch for the whole block: no picks)
        pick = lambda x, y: x  # noqa: E731
    elif not free_first.any():
        pick = lambda x, y: y  # noqa: E731
    else:
        pick = lambda x, y: np.where(free_first, x, y)  # noqa: E731
    degenerate = pick(
        (scale2 == 0.0) | (np.abs(det2) <= 1e-12 * scale2),
        (scale1 == 0.0) | (np.abs(det1) <= 1e-12 * scale1),
    )
    degenerate = np.broadcast_to(degenerate, shape)
    m11, m12, m21, m22 = pick(g1, a1), pick(g2, a2), pick(e1, b1), pick(e2, b2)
    r0, r1 = pick(a0 - g0, g0 - a0), pick(b0 - e0, e0 - b0)
    s11, s12, s21, s22 = pick(a1, g1), pick(a2, g2), pick(b1, e1), pick(b2, e2)
    det = np.where(degenerate, 1.0, pick(det2, det1))
    mu = ((m22 * r0 - m12 * r1) / det, (-m21 * r0 + m11 * r1) / det)
    n11, n12 = (m22 * s11 - m12 * s21) / det, (m22 * s12 - m12 * s22) / det
    n21, n22 = (-m21 * s11 + m11 * s21) / det, (-m21 * s12 + m11 * s22) / det
    G11, G12, G22 = n11 * n11 + n21 * n21, n11 * n12 + n21 * n22, n12 * n12 + n22 * n22
    h1, h2 = n11 * mu[0] + n21 * mu[1], n12 * mu[0] + n22 * mu[1]
    K = mu[0] * mu[0] + mu[1] * mu[1] - 1.0
    lead, which = G11 - 2.0 * h1 + K, np.zeros(shape, dtype=np.intp)
    for value, index in ((G22 - 2.0 * h2 + K, 1), (G11 + 2.0 * h1 + K, 2), (G22 + 2.0 * h2 + K, 3)):
        better = np.abs(value) > np.abs(lead)
        lead, which = np.where(better, value, lead), np.where(better, index, which)
    phi, cp, sp = np.take(_PHI_A, which), np.take(_COS_PHI, which), np.take(_SIN_PHI, which)
    size = np.abs(G11) + np.abs(G12) + np.abs(G22) + np.abs(h1) + np.abs(h2) + np.abs(K)
    degenerate = degenerate | (np.abs(lead) <= 1e-14 * size)
    A11 = cp * cp * G11 + 2 * cp * sp * G12 + sp * sp * G22
    A22 = sp * sp * G11 - 2 * cp * sp * G12 + cp * cp * G22
    A12 = cp * sp * (G22 - G11) + (cp * cp - sp * sp) * G12
    q1, q2 = cp * h1 + sp * h2, -sp * h1 + cp * h2
    coeffs = (A11 - 2 * q1 + K, 4 * q2 - 4 * A12, -2 * A11 + 4 * A22 + 2 * K, 4 * A12 + 4 * q2, A11 + 2 * q1 + K)
    coeffs = (np.where(degenerate, 1.0, coeffs[0]),) + coeffs[1:]
    tau, real, near = real_quartic_roots_batch(*coeffs)
    ok = real & ~degenerate
    t = phi + 2.0 * np.arctan(tau)
    inv = 1.0 / (1.0 + tau * tau)  # cos and sin of 2 atan(tau), then turned by phi
    ct, st = (1.0 - tau * tau) * inv, 2.0 * tau * inv
    c, s = cp * ct - sp * st, sp * ct + cp * st
    cu, su = mu[0] + n11 * c + n12 * s, mu[1] + n21 * c + n22 * s
    norm = np.sqrt(cu * cu + su * su)
    gap = np.abs(norm - 1.0)
    ok &= gap <= 1e-6
    other = np.arctan2(su, cu)
    norm = np.where(norm > 0.0, norm, 1.0)
    cu, su = cu / norm, su / norm
    t1, t2 = pick(t, other), pick(other, t)
    c1, s1, c2, s2 = pick(c, cu), pick(s, su), pick(cu, c), pick(su, s)
    big = np.zeros(t1.shape, dtype=bool)
    for k in range(NEWTON_STEPS):
        if k:
            c1, s1, c2, s2 = np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)
        F1 = a0 + a1 * c1 + a2 * s1 - (g0 + g1 * c2 + g2 * s2)
        F2 = b0 + b1 * c1 + b2 * s1 - (e0 + e1 * c2 + e2 * s2)
        J11, J12 = a2 * c1 - a1 * s1, g1 * s2 - g2 * c2
        J21, J22 = b2 * c1 - b1 * s1, e1 * s2 - e2 * c2
        dj = J11 * J22 - J12 * J21
        step = np.abs(dj) > 1e-12 * (J11 * J11 + J12 * J12 + J21 * J21 + J22 * J22)
        dj = np.where(step, dj, 1.0)
        d1 = np.where(step, (F1 * J22 - F2 * J12) / dj, 0.0)
        d2 = np.where(step, (J11 * F2 - J21 * F1) / dj, 0.0)
        t1, t2 = t1 - d1, t2 - d2
    for d, (c_, s_) in ((d1, (c1, s1)), (d2, (c2, s2))):  # cos and sin after the last step: turned by -d
        big |= np.abs(d) > STEP_LIMIT
        dd = d * d
        cd, sd = 1.0 - 0.5 * dd, d - d * dd / 6.0  # (the next terms, d^4/24 and d^5/120, are below 1e-21)
        c_[...], s_[...] = c_ * cd + s_ * sd, s_ * cd - c_ * sd
    doubtful = (ok & ((gap > 1e-9) | big)) | (near & ~degenerate)  # (a near-double root: the scalar path decides)
    return t1, t2, (c1, s1, c2, s2), ok, doubtful, degenerate

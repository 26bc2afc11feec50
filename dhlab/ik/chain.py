"""The normalised chain that the IK solvers and the recognition rules see.

Before recognition and solving, every table is brought to one form (standard DH as in Spong
et al. 2nd ed. 2020 sec. 3.2; the modified one is Craig 4th ed. 2018 sec. 3.4):

1. a modified (Craig) table is converted to standard DH (:meth:`Robot.to_standard`);
2. base and tool are folded out: the solvers see :math:`T_{chain} = B^{-1}\\, T\\, E^{-1}
   = A_1 \\cdots A_n`;
3. tolerances are relative to the arm's length scale: the sum of its constant |a| and |d|
   (never its joint limits: a prismatic range of [0, 1e9] m, a "no limit" placeholder, must
   not make a 5 cm link count as zero).

A length below ``LENGTH_TOL`` x scale, or a twist with |sin| or |cos| below ``ANGLE_TOL``,
is taken as exactly zero. Treating it so moves the end effector by at most that length (or
that angle times the arm's length), so both are 1e-12: a thousand times below the 1e-9 to
which every solution must reproduce its target. A table with a parameter between that and a
visible size (d5 = 1.5e-9 m on a Puma) is not rounded into a class it only nearly belongs to;
it gets the failed rule as its reason.

The axis relations below depend on the table only (joint i has axis :math:`z_{i-1}`; link
i's :math:`a_i, \\alpha_i` describe the common normal of axes i and i+1). They test
:math:`\\sin\\alpha` and :math:`\\cos\\alpha`, never raw angles, so any sign of alpha works.
Indices are 1-based, as in the textbooks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Chain", "normalise", "normalisations", "chain_from_robot", "fmt", "deg"]

ANGLE_TOL = 1e-12  # |sin alpha| or |cos alpha| below this counts as 0
LENGTH_TOL = 1e-12  # a length below this x the arm's scale counts as 0


@dataclass(frozen=True)
class Chain:
    """Standard-DH columns (metres, radians) of a robot with base and tool folded out.

    For a revolute joint ``theta[i]`` is the offset and ``d[i]`` a constant; for a
    prismatic joint ``d[i]`` is the offset and ``theta[i]`` a constant.

    The running example of this module is the Puma 560 (Corke's table, no base or tool):

    >>> import dhlab
    >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
    >>> puma.types, puma.a[1], puma.d[3], puma.scale
    ('RRRRRR', 0.4318, 0.4318, 1.70578)
    """

    a: tuple
    alpha: tuple
    d: tuple
    theta: tuple
    types: str
    scale: float  # length scale of the arm, for tolerances

    @property
    def n(self):
        """The number of joints.

        >>> import dhlab
        >>> chain_from_robot(dhlab.load_robot("puma560")).n
        6
        """
        return len(self.types)

    @property
    def tol_length(self):
        """The length (m) below which a DH length counts as zero: ``LENGTH_TOL`` x the arm's scale.

        >>> import dhlab
        >>> chain_from_robot(dhlab.load_robot("puma560")).tol_length
        1.70578e-12
        """
        return LENGTH_TOL * self.scale

    # --- link twist (1-based index i: link i between axes i and i+1) ---
    def sin_alpha(self, i):
        """:math:`\\sin\\alpha_i` of link i (1-based).

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.sin_alpha(1), puma.sin_alpha(2)
        (1.0, 0.0)
        """
        return math.sin(self.alpha[i - 1])

    def cos_alpha(self, i):
        """:math:`\\cos\\alpha_i` of link i (1-based).

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> round(puma.cos_alpha(1), 12), puma.cos_alpha(2)
        (0.0, 1.0)
        """
        return math.cos(self.alpha[i - 1])

    def zero_length(self, value):
        """True when ``|value|`` is below :attr:`tol_length` (a length that counts as zero).

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.zero_length(1e-13), puma.zero_length(puma.a[2])
        (True, False)
        """
        return abs(value) < self.tol_length

    def PAR(self, i):
        """Axes i and i+1 are parallel: :math:`|\\sin\\alpha_i| < tol`.

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.PAR(2), puma.PAR(1)
        (True, False)
        """
        return abs(self.sin_alpha(i)) < ANGLE_TOL

    def ORTHO(self, i):
        """Axes i and i+1 are perpendicular: :math:`|\\cos\\alpha_i| < tol`.

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.ORTHO(1), puma.ORTHO(2)
        (True, False)
        """
        return abs(self.cos_alpha(i)) < ANGLE_TOL

    def INT(self, i):
        """Axes i and i+1 intersect: :math:`a_i = 0` and not parallel.

        The Puma's shoulder axes 1 and 2 meet, and so do its wrist axes 4 and 5:

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.INT(1), puma.INT(4), puma.INT(2)
        (True, True, False)
        """
        return self.zero_length(self.a[i - 1]) and not self.PAR(i)

    def SPH(self, i):
        """Revolute axes i, i+1, i+2 meet in one point: INT(i), INT(i+1) and :math:`d_{i+1} = 0`.

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.SPH(4), puma.SPH(1)
        (True, False)
        """
        return self.types[i - 1 : i + 2] == "RRR" and self.INT(i) and self.INT(i + 1) and self.zero_length(self.d[i])

    def PAR3(self, i):
        """Axes i, i+1 and i+2 are parallel.

        >>> import dhlab
        >>> puma = chain_from_robot(dhlab.load_robot("puma560"))
        >>> puma.PAR3(2), puma.PAR3(1)
        (False, False)
        >>> chain_from_robot(dhlab.load_robot("planar_3r")).PAR3(1)
        True
        """
        return self.PAR(i) and self.PAR(i + 1)


def normalise(robot):
    r"""The normalised chain with the base and tool left to fold out: ``(chain, base, tool)``.

    A modified table is converted to standard DH. When the last standard link has
    :math:`a_n = \alpha_n = 0` (always so after converting a modified table) and the tool is
    :math:`T_z(t_z) T_x(t_x) R_x(t_\alpha)` (a translation without y and a rotation about x),
    the tool is absorbed into the last link: :math:`d_n \mathrel{+}= t_z`, :math:`a_n = t_x`,
    :math:`\alpha_n = t_\alpha`. This is the last row of :meth:`Robot.to_standard` read backwards, and
    it lets a Craig-style planar arm, whose last link length lives in the tool, be recognised.
    This is the first of :func:`normalisations`.

    The Stanford arm's tool, a translation of 0.263 m along z_6, is absorbed into d_6:

    >>> import numpy as np, dhlab
    >>> chain, base, tool = normalise(dhlab.load_robot("stanford_arm"))
    >>> chain.d[5], np.array_equal(tool, np.eye(4))
    (0.263, True)
    """
    return next(normalisations(robot))


def normalisations(robot):
    r"""The ways to read a robot as a standard chain plus base and tool, in the order
    :func:`dhlab.ik.classify.classify` tries them: ``(chain, base, tool)`` triples, all with the
    same FK (:math:`B A_1 \cdots A_n E`).

    1. :func:`normalise`'s (the tool absorbed when it is :math:`T_z T_x R_x` and the last link
       is bare);
    2. when 1 absorbed the tool: the table as written, tool kept (a SCARA or spherical RRP arm
       with a tool offset along x would otherwise get an :math:`a_3 \ne 0` its class forbids);
    3. when 1 did not and the last link is bare: its length taken from the tool's x offset,
       :math:`a_n = t_x` and :math:`E' = T_x(-t_x) E` (a Craig table with a general tool keeps
       its last link length there, so without this it has none).

    The Stanford arm is read two ways: tool absorbed (:func:`normalise`), then the table as written
    with the tool kept:

    >>> import numpy as np, dhlab
    >>> [(chain.d[5], np.array_equal(tool, np.eye(4))) for chain, base, tool in normalisations(dhlab.load_robot("stanford_arm"))]
    [(0.263, True), (0.0, False)]
    """
    import numpy as np

    std = robot.to_standard()
    a, alpha, d, theta = (list(col) for col in std.table[1:5])
    tool = std.tool
    R, p = tool[:3, :3], tool[:3, 3]
    last_is_bare = a[-1] == 0.0 and alpha[-1] == 0.0
    about_x = abs(R[0, 0] - 1.0) < 1e-15 and abs(R[0, 1]) < 1e-15 and abs(R[0, 2]) < 1e-15 and abs(p[1]) < 1e-15

    def chain(a, alpha, d, tool):
        scale = sum(abs(v) for v in a) + sum(abs(v) for v in d)
        return Chain(tuple(a), tuple(alpha), tuple(d), tuple(theta), std.joint_types, max(scale, 1.0)), std.base, tool

    if last_is_bare and about_x and not np.array_equal(tool, np.eye(4)):
        fa, falpha, fd = list(a), list(alpha), list(d)
        fa[-1] = float(p[0])
        falpha[-1] = math.atan2(R[2, 1], R[1, 1])
        fd[-1] += float(p[2])
        yield chain(fa, falpha, fd, np.eye(4))
        yield chain(a, alpha, d, tool)
        return
    yield chain(a, alpha, d, tool)
    if last_is_bare and p[0] != 0.0:
        shifted = tool.copy()
        shifted[0, 3] = 0.0  # T_x(-t_x) E: only the x of the translation changes
        fa = list(a)
        fa[-1] = float(p[0])
        yield chain(fa, alpha, d, shifted)


def chain_from_robot(robot) -> Chain:
    """The normalised :class:`Chain` of a robot (see :func:`normalise`).

    The Puma's modified (Craig) table comes out as its standard one:

    >>> import dhlab
    >>> chain = chain_from_robot(dhlab.load_robot("puma560_mdh"))
    >>> chain.types, [round(x, 4) for x in chain.a]
    ('RRRRRR', [0.0, 0.4318, -0.0203, 0.0, 0.0, 0.0])
    """
    return normalise(robot)[0]


def fmt(x, unit=""):
    """Short number formatting for reasons shown to students: ``fmt(-0.0) == '0'``.

    >>> fmt(-0.0), fmt(0.43180000001, "m"), fmt(1 / 3, "rad")
    ('0', '0.4318 m', '0.333333 rad')
    """
    if abs(x) < 5e-13:
        x = 0.0
    s = f"{x:.6g}"
    return f"{s} {unit}".rstrip() if unit else s


def deg(x):
    """Angle in degrees, formatted for reasons, e.g. ``'90°'``.

    >>> import math
    >>> deg(math.pi / 2), deg(-0.0)
    ('90°', '0°')
    """
    return fmt(math.degrees(x)) + "°"

"""Recognise the closed-form geometry of a DH table.

Each geometry is a class that satisfies :class:`dhlab.ik.geometry.ClosedForm` (its name, what
it controls, its rules, ``prepare``, ``solve``, ``solve_batch`` and its residual), in a module
of :mod:`dhlab.ik` that lists its classes in ``GEOMETRIES``.

:func:`classify` normalises the robot (modified -> standard DH, base and tool folded out,
see :mod:`dhlab.ik.chain`) and asks the classes of the modules in :data:`SOLVERS` in turn,
each only for tables of its joint types (``TYPES``); the first that recognises the table wins.
This is the decoupling order of the textbooks: the reduced arms first, then the 6R arms whose
wrist centre decouples position from orientation (Pieper 1968; Siciliano et al. 2009
sec. 2.12), the general spherical-wrist arm last.

Adding a geometry means adding one module (its class and ``GEOMETRIES``) and one line in
:data:`SOLVERS`. A registered module that does not import is an error, not a silent skip.
"""

from __future__ import annotations

import importlib
from functools import cache, cached_property

import numpy as np

from ..transforms import inv_transform
from .chain import deg, fmt, normalisations

__all__ = ["classify", "registry", "rules", "Geometry", "SOLVERS"]

# Order matters only where two rules could both match; n and joint types separate most.
SOLVERS = (
    "single",  # R, P
    "planar",  # planar-2R, planar-3R
    "prismatic",  # cartesian-PPP, cylindrical-RPP, PRP
    "spherical_arm",  # spherical-RRP
    "scara",  # scara-RRP, scara-RRPR
    "elbow",  # elbow-3R
    "elbow_wrist",  # elbow-wrist-6R
    "stanford",  # stanford-6R
    "ur",  # ur-6R
    "three_parallel",  # three-parallel-6R: any other 6R whose axes 2, 3, 4 are parallel
    "pitch_4r",  # pitch-arm-4R: a base yaw and three parallel pitch axes
    "pitch_5r",  # pitch-arm-5R: the 4R pitch arm and a wrist roll
    "pan_tilt",  # pan-tilt-RR: a head that points x_2
    "polar",  # polar-RP: a turn and a radial slide
    "wrist_rrr",  # wrist-RRR: a spherical wrist alone (orientation)
    "gantry",  # gantry-PPPR: three slides and a spin
    "spherical_wrist_general",  # spherical-wrist-6R: any other arm whose axes 4, 5, 6 meet in a point
)


@cache
def registry():
    """The registered geometry classes, in the order :func:`classify` tries them.

    Every module named in :data:`SOLVERS` must import and list its classes in ``GEOMETRIES``.

    >>> [g.NAME for g in registry()][:3]
    ['R', 'P', 'planar-2R']
    """
    classes = []
    for name in SOLVERS:
        mod = importlib.import_module(f"{__package__}.{name}")
        try:
            classes.extend(mod.GEOMETRIES)
        except AttributeError:
            raise TypeError(
                f"dhlab.ik.{name} is registered in dhlab.ik.classify.SOLVERS but has no GEOMETRIES "
                "tuple; end the module with GEOMETRIES = (YourClass,)"
            ) from None
    return tuple(classes)


def rules():
    """One row per registered class, in the order :func:`classify` tries them: its name, its
    joint types, its rule in one line (the first line of the class's docstring, which the
    class's ``match`` implements) and what its IK controls.

    >>> rows = rules()
    >>> rows[2]["class"], rows[2]["joints"], rows[2]["controls"]
    ('planar-2R', 'RR', 'xy')
    >>> rows[2]["rule"]
    'n = 2, RR, axes parallel'
    """
    out = []
    for g in registry():
        line = " ".join((g.__doc__ or "").strip().split("\n\n")[0].split())
        rule = line.split(": ", 1)[-1].split("; controls")[0].rstrip(".")
        out.append(
            {
                "class": g.NAME,
                "joints": " or ".join(g.TYPES),
                "rule": rule,
                "controls": str(getattr(g.CONTROLS, "value", g.CONTROLS)),
            }
        )
    return out


class Geometry:
    """The result of :func:`classify`.

    Attributes
    ----------
    name : str
        The ``NAME`` of the registered class that matched (``[g.NAME for g in registry()]``:
        ``R``, ``planar-2R``, ``elbow-wrist-6R``, ...), or ``none``.
    reasons : list of str
        The rules that matched; for ``none``, the rules that failed, per candidate class.
    failed : dict
        For every class tried whose n and joint types fit: the rules that failed.
    controls : Controls
        Which part of the target the class controls (:class:`dhlab.ik.geometry.Controls`).
    module : ClosedForm or None
        The geometry class that solves the table (:class:`dhlab.ik.geometry.ClosedForm`), and
        ``consts`` its frozen constants for this robot; None for ``none``.
    limits : tuple of (lo, hi)
        The robot's joint limits (radians and metres), for the IK pipeline's step 3.

    A geometry does not change once made: what the IK pipeline precomputes for the robot
    (``joint_table``, ``fast_path``) is computed on first use by the geometry itself.

    >>> import dhlab
    >>> g = classify(dhlab.load_robot("puma560"))
    >>> g.name, g.controls, g.count, g.limits[0]
    ('elbow-wrist-6R', <Controls.POSE: 'pose'>, 8, (-2.792526803190927, 2.792526803190927))
    >>> none = classify(dhlab.Robot.from_dh([1, 0.5, 1], [0.3, 1, 0], [0, 0.2, 0], [0, 0, 0]))
    >>> none.name, none.module, len(none.reasons)
    ('none', None, 3)
    """

    def __init__(self, name, reasons, failed, module=None, chain=None, consts=None, base=None, tool=None, limits=()):
        self.name = name
        self.reasons = reasons
        self.failed = failed
        self.module = module
        self.chain = chain
        self.consts = consts
        self.controls = getattr(module, "CONTROLS", "nothing (no closed form)")
        self.count = getattr(module, "COUNT", 0)
        self.base = base
        self.tool = tool
        self.base_inv = None if np.array_equal(base, np.eye(4)) else inv_transform(base)
        self.tool_inv = None if np.array_equal(tool, np.eye(4)) else inv_transform(tool)
        self.offsets = tuple(d if t == "P" else th for t, d, th in zip(chain.types, chain.d, chain.theta))
        self.limits = tuple((float(lo), float(hi)) for lo, hi in limits)

    @cached_property
    def joint_table(self):
        """The constants of step 3 of the IK pipeline (:class:`dhlab.ik.pipeline.JointTable`).

        >>> import dhlab
        >>> table = classify(dhlab.load_robot("puma560")).joint_table
        >>> table.plain, table.off
        (True, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
        """
        from .pipeline import JointTable

        return JointTable(self.offsets, [t == "P" for t in self.chain.types], self.limits)

    @cached_property
    def fast_path(self):
        """The IK pipeline's fast path for this class (:func:`dhlab.ik.pipeline.fast_path`), or False.

        The Puma 560 (no offsets, no base or tool, a class with ``solve_rows``) takes the fast path;
        the planar 2R does not:

        >>> import dhlab
        >>> bool(classify(dhlab.load_robot("puma560")).fast_path), classify(dhlab.load_robot("planar_2r")).fast_path
        (True, False)
        """
        from .pipeline import fast_path

        return fast_path(self)

    def __repr__(self):
        why = "\n".join(f"  - {r}" for r in self.reasons)
        return f"Geometry {self.name!r}\n{why}"

    def __str__(self):
        return self.__repr__()

    def _repr_markdown_(self):
        return f"**{self.name}**\n\n" + "\n".join(f"- {r}" for r in self.reasons)

    def residual(self, robot, q, target):
        """FK residual of q against target, split into the controlled and the ignored part.

        >>> import dhlab
        >>> arm = dhlab.load_robot("planar_2r")
        >>> target = arm.fk([0.3, 0.4])
        >>> target[2, 3] += 0.5
        >>> {k: round(v, 12) for k, v in arm.geometry.residual(arm, [0.3, 0.4], target).items()}
        {'position': 0.0, 'orientation': 0.0, 'ignored_position': 0.5, 'ignored_orientation': 0.0}
        """
        from .residual import residual

        return residual(self, robot, q, target)


def classify(robot) -> Geometry:
    """Recognise the closed-form class of a robot's DH table.

    Works on standard and modified tables, any sign of alpha (rules test sin and cos),
    with base and tool transforms and theta offsets.

    >>> import dhlab
    >>> g = dhlab.classify(dhlab.load_robot("planar_2r"))
    >>> g.name
    'planar-2R'
    """
    first = None
    for chain, base, tool in normalisations(robot):  # the same FK read in other ways (F6, F7 of issue 13)
        failed = {}
        for cls in registry():
            if chain.types not in cls.TYPES:  # a class whose joint types differ is not worth listing
                continue
            ok, reasons = cls.recognise(chain)
            if ok:
                return Geometry(cls.NAME, reasons, failed, cls, chain, cls.prepare(chain), base, tool, robot.limits)
            failed[cls.NAME] = reasons
        if first is None:
            first = chain, base, tool, failed
    chain, base, tool, failed = first  # no class: the reasons of the first reading
    if failed:
        reasons = [f"not {name}: {'; '.join(why)}" for name, why in failed.items()]
    else:
        reasons = [f"no closed-form class in dhlab has {chain.n} joints of types {chain.types}"]
    reasons += _pieper_note(chain)
    return Geometry("none", reasons, failed, None, chain, None, base, tool, robot.limits)


def _pieper_note(chain):
    """For a 6-joint arm dhlab cannot solve: say whether Pieper's condition still promises a closed form."""
    if chain.n != 6:
        return []
    notes = []
    for i in range(1, 5):
        if chain.SPH(i):
            notes.append(
                f"axes {i}, {i + 1}, {i + 2} meet in a point (Pieper's condition): a closed form exists "
                "(e.g. IK-Geo's subproblems), but it is not one of dhlab's textbook classes"
            )
        elif chain.types[i - 1 : i + 2] == "RRR" and chain.PAR3(i):
            notes.append(
                f"axes {i}, {i + 1}, {i + 2} are parallel (Pieper's condition): a closed form exists, "
                "but it is not one of dhlab's textbook classes"
            )
    if not notes:
        notes.append(
            "Pieper's condition fails: no three consecutive axes meet in a point or are parallel, so a "
            "general 6R has up to 16 solutions and no closed form (Raghavan-Roth, Manocha-Canny)"
            + _nearest_pieper(chain)
        )
    return notes


def _nearest_pieper(chain):
    """What the three consecutive revolute axes nearest to Pieper's condition miss, as text."""
    best = None
    for i in range(1, 5):
        if chain.types[i - 1 : i + 2] != "RRR":
            continue
        meet = [
            f"{name} = 0 (is {fmt(v, 'm')})"
            for name, v in ((f"a_{i}", chain.a[i - 1]), (f"a_{i + 1}", chain.a[i]), (f"d_{i + 1}", chain.d[i]))
            if not chain.zero_length(v)
        ]
        meet += [f"axes {k} and {k + 1} not parallel" for k in (i, i + 1) if chain.PAR(k)]
        par = [f"alpha_{k} = 0° or 180° (is {deg(chain.alpha[k - 1])})" for k in (i, i + 1) if not chain.PAR(k)]
        for kind, missing in (("meet in a point", meet), ("be parallel", par)):
            if best is None or len(missing) < len(best[2]):
                best = (i, kind, missing)
    if best is None:
        return ""
    i, kind, missing = best
    return f"; nearest: axes {i}, {i + 1}, {i + 2} would {kind} with {', '.join(missing)}"

"""The contract of a closed-form geometry class: what every solver in :mod:`dhlab.ik` provides.

A geometry class (``planar-2R``, ``elbow-wrist-6R``, ...) is one class in one module under
``dhlab/ik/``. It is a namespace of static methods and constants, never instantiated, and it
satisfies the :class:`ClosedForm` protocol::

    NAME       the class name shown to students, e.g. "planar-2R"
    CONTROLS   the part of the target it controls: a :class:`Controls` member
    COUNT      the number of branch slots of solve_batch: the most solutions a target can have
    TYPES      the joint-type strings it takes, e.g. ("RR",); classify tries no other table
    recognise(chain) -> (ok, reasons)     the rules, in words a student checks on the table
    prepare(chain)   -> consts            frozen, named constants, computed once per robot
    solve(consts, T) -> (candidates, reason)
    solve_batch(consts, T) -> (values, valid, branches)
    residual(Tc, Tt) -> dict              the FK residual of the part it controls

``T`` is the chain target: base and tool folded out (:mod:`dhlab.ik.chain`), so
:math:`T = A_1 \\cdots A_n`. ``solve`` returns full DH joint values (theta for R joints, d for
P joints, offsets included); the pipeline (:mod:`dhlab.ik.pipeline`) does the rest for every
class alike: offsets, wrap to (-pi, pi], limits, duplicates, ordering.

* ``candidates`` is a list of ``(values, branch, singular)``: ``values`` a list of n floats,
  ``branch`` a dict of labels (``{"elbow": "up"}``), ``singular`` None or a sentence saying
  which joint is free; ``reason`` says why the list is empty (else None).
* ``solve_batch`` takes T of shape (N, 4, 4) and returns ``values`` (N, COUNT, n), NaN where a
  branch does not exist, ``valid`` (N, COUNT) bool, and ``branches``, the COUNT label dicts of
  the slots. At a singular pose (coinciding branches, a free joint) it must leave fewer than
  COUNT slots valid: the pipeline takes every pose with fewer valid slots from ``solve``, which
  flags the singular solutions, so that ``ik_batch`` and ``ik`` agree
  (``tests/test_singular_ik.py`` holds every class to it).
* ``recognise`` returns ``(True, the rules that hold)`` or ``(False, the rules that fail)``;
  collect them with :class:`Rules`.

Optional capabilities (not part of the protocol; the pipeline looks for them):

* ``solve_rows(consts, rows, wrap=False)``: ``solve`` taking ``T.tolist()``, for the fast path
  of 6R arms (:class:`dhlab.ik.pipeline.FastPath`); with ``wrap=True`` every angle (the value
  of a revolute joint) comes as :math:`\\operatorname{remainder}(\\theta, 2\\pi)`, the value of a
  prismatic joint as it is; a class with ``ROWS_TAKE_OFFSETS = True`` also takes
  ``offsets=`` (the n joint offsets) and then, with ``wrap=True``, returns the joint variables
  :math:`\\operatorname{remainder}(\\theta - o, 2\\pi)` (:func:`dhlab.ik.pipeline._to_q`'s formula);
* ``SERVES_NEAR = True`` with ``solve(consts, T, near=None)``: the class places the free joint of
  a curved singular family at ``near`` (:mod:`dhlab.ik.family`); with ``FREE_JOINT`` (its index)
  and ``FREE_FLAG`` (the words of its singular flag) the pipeline also finds the family's member
  inside the joint limits (:func:`dhlab.ik.family.curved_member`).
* ``solve_batch_marked(consts, T) -> (values, valid, branches, singular_poses)``: ``solve_batch``
  with an (N,) bool mask of the poses to take from ``solve``, for a class whose branches are
  often out of reach at regular poses (the 4R and 5R arms' back branches), where counting
  valid slots would send those poses to the scalar path too.

Adding a class: write one module with the class (and a ``GEOMETRIES = (TheClass,)`` tuple at
its end), then add the module's name to :data:`dhlab.ik.classify.SOLVERS`. A test checks every
registered class against :class:`ClosedForm` and that its constants are frozen.

>>> import dhlab
>>> from dhlab.ik.classify import registry
>>> planar = next(g for g in registry() if g.NAME == "planar-2R")
>>> isinstance(planar, ClosedForm), planar.CONTROLS == Controls.XY
(True, True)
"""

from __future__ import annotations

import dataclasses
from enum import StrEnum
from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["ClosedForm", "Controls", "Rules", "is_frozen"]


class Controls(StrEnum):
    """The part of a target a geometry class controls (``geometry.controls``).

    Members compare equal to their strings (``Controls.POSE == "pose"``). The residual of the
    controlled part is ``position`` (m) and ``orientation`` (rad); what a reduced class cannot
    reach is reported as ``ignored_position`` and ``ignored_orientation``
    (:mod:`dhlab.ik.residual`).

    >>> Controls.POSE == "pose", Controls("xy-phi").name
    (True, 'XY_PHI')
    >>> import dhlab
    >>> dhlab.load_robot("scara").geometry.controls
    <Controls.XYZ_YAW: 'xyz-yaw'>
    """

    POSE = "pose"  #: position and orientation (6-DOF arms)
    POSITION = "position"  #: the origin of the last frame (PPP, RPP, PRP, RRP, elbow 3R, SCARA RRP)
    XY = "xy"  #: x, y in the base plane (planar 2R)
    XY_PHI = "xy-phi"  #: x, y and the angle phi about z_0 (planar 3R)
    XYZ_YAW = "xyz-yaw"  #: position and the rotation about z_0 (SCARA RRPR)
    ANGLE = "angle"  #: the rotation about the joint axis (a single R joint)
    DISTANCE = "distance"  #: the extension along the joint axis (a single P joint)
    XYZ_PITCH = "xyz-pitch"  #: position and the pitch of the last frame's x axis in its vertical plane (pitch arm 4R)
    XYZ_PITCH_ROLL = "xyz-pitch-roll"  #: position, the roll axis z_n in its vertical plane and the roll about it (5R)
    XYZ_SPIN = "xyz-spin"  #: position and the rotation about the last frame's z axis (PPPR gantry)
    POINTING = "pointing"  #: the direction of the last frame's x axis (pan-tilt head)
    ORIENTATION = "orientation"  #: the rotation of the last frame (a spherical wrist alone)

    @property
    def in_words(self) -> str:
        """What the code means, in words, for a sentence "... controls <words> only".

        >>> Controls.XYZ_YAW.in_words
        'x, y, z and the rotation about the base z axis (yaw)'
        """
        return CONTROLS_IN_WORDS[self]


#: :attr:`Controls.in_words` of every code: the IK panel's line, the ignored-part sentence of
#: the solutions, the reasons of the pipeline and notebook 10's legend read it (one entry per code).
CONTROLS_IN_WORDS = {
    Controls.POSE: "the position and the orientation",
    Controls.POSITION: "the position (x, y, z)",
    Controls.XY: "x and y in the base plane",
    Controls.XY_PHI: "x, y and the rotation phi about the base z axis",
    Controls.XYZ_YAW: "x, y, z and the rotation about the base z axis (yaw)",
    Controls.ANGLE: "the rotation about its one joint axis",
    Controls.DISTANCE: "the extension along its one joint axis",
    Controls.XYZ_PITCH: "the position and the pitch of the last frame's x axis in its vertical plane",
    Controls.XYZ_PITCH_ROLL: "the position, the pitch of the roll axis z_n in its vertical plane and the roll about it",
    Controls.XYZ_SPIN: "the position and the rotation about the last frame's z axis",
    Controls.POINTING: "the direction of the last frame's x axis (where it points), not its position",
    Controls.ORIENTATION: "the orientation of the last frame (a wrist alone)",
}


@runtime_checkable
class ClosedForm(Protocol):
    """A closed-form geometry class (see the module docstring for each member's contract).

    Every registered class satisfies the protocol; a class missing a member does not:

    >>> from dhlab.ik.classify import registry
    >>> all(isinstance(g, ClosedForm) for g in registry())
    True
    >>> class Half:
    ...     NAME, CONTROLS, COUNT, TYPES = "half", Controls.XY, 2, ("RR",)
    >>> isinstance(Half, ClosedForm)
    False
    """

    NAME: str
    CONTROLS: Controls
    COUNT: int
    TYPES: tuple

    def recognise(self, chain) -> tuple[bool, list[str]]:
        """``(True, rules that hold)`` or ``(False, rules that fail)`` for a :class:`~dhlab.ik.chain.Chain`.

        The running example of the protocol's members is the planar 2R class:

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> from dhlab.ik.planar import Planar2R
        >>> ok, rules = Planar2R.recognise(chain_from_robot(dhlab.load_robot("planar_2r")))
        >>> ok, rules[1]
        (True, 'axes 1 and 2 are parallel (alpha_1 = 0°)')
        """

    def prepare(self, chain) -> Any:
        """The class's frozen constants (a frozen dataclass) for a recognised chain.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> from dhlab.ik.planar import Planar2R
        >>> consts = Planar2R.prepare(chain_from_robot(dhlab.load_robot("planar_2r")))
        >>> consts, is_frozen(consts)
        (TwoLinkConstants(a1=1.0, a2=1.0, eps=1.0), True)
        """

    def solve(self, consts, T) -> tuple[list, str | None]:
        """``(candidates, reason)`` for the (4, 4) chain target T.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> from dhlab.ik.planar import Planar2R
        >>> arm = dhlab.load_robot("planar_2r")
        >>> cands, reason = Planar2R.solve(Planar2R.prepare(chain_from_robot(arm)), arm.fk([0.3, 0.4]))
        >>> [(np.round(values, 6).tolist(), branch, singular) for values, branch, singular in cands], reason
        ([([0.3, 0.4], {'elbow': 'down'}, None), ([0.7, -0.4], {'elbow': 'up'}, None)], None)
        """

    def solve_batch(self, consts, T) -> tuple[np.ndarray, np.ndarray, list[dict]]:
        """``(values (N, COUNT, n), valid (N, COUNT), branches)`` for T of shape (N, 4, 4).

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> from dhlab.ik.planar import Planar2R
        >>> arm = dhlab.load_robot("planar_2r")

        >>> from dhlab.transforms import transl
        >>> T = np.stack([arm.fk([0.3, 0.4]), arm.fk([0.0, 0.0]), transl(3.0, 0.0, 0.0)])
        >>> values, valid, branches = Planar2R.solve_batch(Planar2R.prepare(chain_from_robot(arm)), T)
        >>> values.shape, valid.tolist(), branches
        ((3, 2, 2), [[True, True], [True, False], [False, False]], [{'elbow': 'down'}, {'elbow': 'up'}])
        """

    def residual(self, Tc, Tt) -> dict:
        """The residual of the controlled part between the reached and the target chain pose.

        >>> import numpy as np, dhlab
        >>> from dhlab.ik.chain import chain_from_robot
        >>> from dhlab.ik.planar import Planar2R
        >>> arm = dhlab.load_robot("planar_2r")

        >>> target = arm.fk([0.3, 0.4])
        >>> target[2, 3] += 0.5
        >>> {k: round(v, 12) for k, v in Planar2R.residual(arm.fk([0.3, 0.4]), target).items()}
        {'position': 0.0, 'orientation': 0.0, 'ignored_position': 0.5, 'ignored_orientation': 0.0}
        """


class Rules:
    """Collects the rules a table passes and fails.

    ``result()`` gives ``(ok, reasons)`` as :meth:`ClosedForm.recognise` returns them: every
    rule when all pass, only the failed ones otherwise.

    >>> r = Rules("n = 2 revolute joints")
    >>> r.check(True, "axes 1 and 2 are parallel", "axes 1 and 2 are not parallel")
    True
    >>> r.check(False, "a_1 != 0", "link 1 has no length")
    False
    >>> r.result()
    (False, ['link 1 has no length'])
    """

    def __init__(self, *facts):
        self.passed, self.failed = list(facts), []

    def check(self, ok, yes, no):
        """Record ``yes`` if ``ok`` holds, else ``no``; return ``ok``.

        >>> r = Rules()
        >>> r.check(1 + 1 == 2, "arithmetic holds", "arithmetic fails"), r.passed
        (True, ['arithmetic holds'])
        """
        (self.passed if ok else self.failed).append(yes if ok else no)
        return ok

    def note(self, text):
        """Record a fact that is not a condition (shown when all rules pass).

        >>> r = Rules("n = 2 revolute joints")
        >>> r.note("target: x, y of the end point")
        >>> r.result()
        (True, ['n = 2 revolute joints', 'target: x, y of the end point'])
        """
        self.passed.append(text)

    def extend(self, passed, failed=()):
        """Record lists of rules already sorted into passed and failed ones.

        >>> r = Rules().extend(["axes 1 and 2 are parallel"], ["link 1 has no length"])
        >>> r.result()
        (False, ['link 1 has no length'])
        """
        self.passed += list(passed)
        self.failed += list(failed)
        return self

    def result(self):
        """``(ok, reasons)``: True and every rule when all pass, else False and only the failed ones.

        >>> r = Rules("n = 2 revolute joints")
        >>> r.check(True, "axes 1 and 2 are parallel", "axes 1 and 2 are not parallel")
        True
        >>> r.result()
        (True, ['n = 2 revolute joints', 'axes 1 and 2 are parallel'])
        """
        return (not self.failed), (self.failed or self.passed)


def is_frozen(consts):
    """True when ``consts`` is a frozen dataclass whose fields are frozen too (or plain values).

    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class Link:
    ...     a: float
    >>> is_frozen(Link(1.0)), is_frozen((1.0, 2.0)), is_frozen(Link([1.0]))
    (True, False, False)
    """
    if not (dataclasses.is_dataclass(consts) and consts.__dataclass_params__.frozen):
        return False
    return all(_frozen_value(getattr(consts, f.name)) for f in dataclasses.fields(consts))


def _frozen_value(v):
    if dataclasses.is_dataclass(v):
        return is_frozen(v)
    if isinstance(v, tuple):
        return all(_frozen_value(x) for x in v)
    if isinstance(v, np.ndarray):
        return not v.flags.writeable
    return v is None or isinstance(v, (bool, int, float, str, np.floating, np.integer))

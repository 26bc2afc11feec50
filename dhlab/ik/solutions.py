"""Result objects of inverse kinematics: one solution, a set of them, a batch."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["IKSolution", "IKSolutions", "IKBatch", "NoClosedForm", "IGNORED_TOL"]

#: A miss of the ignored part of a target below this (m or rad) is not reported.
IGNORED_TOL = 1e-9


class NoClosedForm(ValueError):
    """The robot's DH table matches no closed-form class. ``.reasons`` lists the failed rules.

    A 3R arm with twists of 17° and 57° matches no class:

    >>> import dhlab
    >>> arm = dhlab.Robot.from_dh([1, 0.5, 1], [0.3, 1, 0], [0, 0.2, 0], [0, 0, 0])
    >>> try:
    ...     arm.ik(arm.fk([0.1, 0.2, 0.3]))
    ... except NoClosedForm as e:
    ...     print(len(e.reasons), e.reasons[0][:31])
    3 not planar-3R: axes 1 and 2 are
    """

    def __init__(self, message, reasons=()):
        super().__init__(message)
        self.reasons = list(reasons)


class IKSolution:
    """One joint vector that reaches the target.

    Attributes
    ----------
    q : ndarray, shape (n,)
        Joint variables (radians, metres).
    branch : dict
        Branch labels, e.g. ``{"shoulder": "left", "elbow": "up", "wrist": "flip"}``.
    singular : str or None
        At a singular pose: which joints are free and which constraint holds.
    error : dict
        ``{"position": metres, "orientation": radians}``: the FK residual of the part of the
        target the geometry controls, plus ``"ignored_position"``/``"ignored_orientation"`` for
        the part it does not (reduced-DOF robots). Computed when first asked for.

    The running example of this module: the Puma 560 at its ``qn`` pose, 8 solutions.

    >>> import numpy as np, dhlab
    >>> puma = dhlab.load_robot("puma560")
    >>> T = puma.fk(puma.configurations["qn"])
    >>> s = puma.ik(T, limits=False)[0]
    >>> s.branch, s.singular, np.allclose(puma.fk(s.q), T, atol=1e-9)
    ({'shoulder': 'right', 'elbow': 'up', 'wrist': 'noflip'}, None, True)
    """

    __slots__ = ("_q", "_array", "_branch", "_branch_copy", "singular", "_owner", "_error")

    def __init__(self, q, branch, singular, owner):
        self._q = q  # a list of floats on the hot path; the array is made when first asked for
        self._array = None
        self._branch = branch  # solvers may share one labels dict between calls: copied when asked for
        self._branch_copy = None
        self.singular = singular
        self._owner = owner
        self._error = None

    @property
    def q(self):
        """The joint variables, shape (n,) (radians, metres).

        >>> import numpy as np, dhlab
        >>> puma = dhlab.load_robot("puma560")
        >>> T = puma.fk(puma.configurations["qn"])
        >>> s = puma.ik(T, limits=False)[0]
        >>> s.q.shape, np.allclose(puma.fk(s.q), T, atol=1e-9)
        ((6,), True)
        """
        if self._array is None:
            self._array = np.array(self._q, dtype=float)
        return self._array

    @property
    def branch(self):
        """The branch labels, a dict (a copy: changing it leaves the solution alone; assigning a
        new dict replaces them).

        >>> import dhlab
        >>> puma = dhlab.load_robot("puma560")
        >>> sols = puma.ik(puma.fk(puma.configurations["qn"]), limits=False)
        >>> sorted({s.branch["elbow"] for s in sols})
        ['down', 'up']
        >>> sols[0].branch = {"shoulder": "right", "elbow": "up", "wrist": "flip"}
        >>> sols[0].branch["wrist"]
        'flip'
        """
        if self._branch_copy is None:
            self._branch_copy = dict(self._branch)
        return self._branch_copy

    @branch.setter
    def branch(self, value):
        self._branch = self._branch_copy = value

    @property
    def error(self):
        """The FK residual of the part of the target the geometry controls (see the class docstring).

        >>> import dhlab
        >>> puma = dhlab.load_robot("puma560")
        >>> s = puma.ik(puma.fk(puma.configurations["qn"]), limits=False)[0]
        >>> sorted(s.error), s.error["position"] < 1e-9
        (['orientation', 'position'], True)
        """
        if self._error is None:
            self._error = self._owner._residual(self.q)
        return self._error

    def __repr__(self):
        deg = ", ".join(f"{v:.4f}" for v in self.q)
        tag = " singular" if self.singular else ""
        return f"IKSolution(q=[{deg}], branch={self.branch}{tag})"


class IKSolutions:
    """All closed-form solutions for one target: a sequence of :class:`IKSolution`.

    ``.q`` is a (k, n) array, ``.best`` the solution nearest to ``near`` (or the first),
    ``.reason`` says why the set is empty (or, when not empty, ``None``).

    >>> import numpy as np, dhlab
    >>> puma = dhlab.load_robot("puma560")
    >>> T = puma.fk(puma.configurations["qn"])
    >>> sols = puma.ik(T, limits=False)
    >>> len(sols), sols.reason, all(np.allclose(puma.fk(s.q), T, atol=1e-9) for s in sols)
    (8, None, True)
    >>> far = puma.ik(dhlab.transforms.transl(5.0, 0.0, 0.0))
    >>> len(far), far.reason[:12]
    (0, 'out of reach')
    """

    def __init__(self, robot, target, solutions, reason=None, geometry=None, notes=()):
        self.robot = robot
        self.target = target
        self._built = solutions  # IKSolution objects, or None until first asked for
        self._rows = None  # the hot path stores (q list, branch, singular) rows instead
        self.reason = reason
        self.geometry = geometry
        self.notes = list(notes)
        self.position_only = False

    @classmethod
    def _from_rows(cls, robot, target, rows, geometry):
        """The fast constructor of :func:`dhlab.ik.solve`: rows of (q list, branch, singular)."""
        self = cls.__new__(cls)
        self.robot = robot
        self.target = target
        self._built = None
        self._rows = rows
        self.reason = None
        self.geometry = geometry
        self.notes = []
        self.position_only = False
        return self

    @property
    def _solutions(self):
        """The :class:`IKSolution` objects, built on first use from the rows of the hot path."""
        if self._built is None:
            self._built = [IKSolution(q, branch, singular, self) for q, branch, singular in self._rows]
            self._rows = None
        return self._built

    @_solutions.setter
    def _solutions(self, solutions):
        self._built = solutions
        self._rows = None

    def __len__(self):
        return len(self._rows if self._built is None else self._built)

    def __iter__(self):
        return iter(self._solutions)

    def __getitem__(self, k):
        return self._solutions[k]

    def __bool__(self):
        return bool(self._rows if self._built is None else self._built)

    @property
    def q(self):
        """All solutions as rows, shape (k, n); (0, n) when there are none.

        >>> import dhlab
        >>> puma = dhlab.load_robot("puma560")
        >>> puma.ik(puma.fk(puma.configurations["qn"]), limits=False).q.shape
        (8, 6)
        """
        qs = [row[0] for row in self._rows] if self._built is None else [s._q for s in self._built]
        if not qs:
            return np.empty((0, self.robot.n))
        return np.array(qs, dtype=float)

    @property
    def best(self):
        """The first solution (the nearest to ``near`` when that was given), or None.

        The solution nearest to ``near`` comes first:

        >>> import numpy as np, dhlab
        >>> puma = dhlab.load_robot("puma560")
        >>> qn = puma.configurations["qn"]
        >>> np.allclose(puma.ik(puma.fk(qn), limits=False, near=qn).best.q, qn)
        True
        """
        return self._solutions[0] if self._solutions else None

    @property
    def singular(self):
        """True when any solution lies at a singular pose.

        At the Puma's ``qz`` the wrist is singular (q5 = 0), at ``qn`` it is not:

        >>> import dhlab
        >>> puma = dhlab.load_robot("puma560")
        >>> [puma.ik(puma.fk(puma.configurations[k]), limits=False).singular for k in ("qn", "qz")]
        [False, True]
        """
        return any(s.singular for s in self._solutions)

    def _residual(self, q):
        return self.geometry.residual(self.robot, q, self.target)

    def ignored(self) -> dict:
        """The largest miss of the target's ignored part over the solutions, where it is not zero.

        A class that controls less than the pose (``robot.geometry.controls``, e.g. ``"xy"``
        for a planar 2R) solves only its part of the target; ``{"position": m,
        "orientation": rad}`` holds what the solutions miss of the rest (the keys whose miss
        is above :data:`IGNORED_TOL`). The orientation is left out when only a position was
        asked for (``position=`` without an orientation).

        >>> import dhlab
        >>> arm = dhlab.load_robot("planar_2r")
        >>> arm.ik(position=[1.2, 0.5, 0.3]).ignored()
        {'position': 0.3}
        """
        out = {}
        for key in ("position", "orientation") if not self.position_only else ("position",):
            miss = max((s.error.get("ignored_" + key, 0.0) for s in self._solutions), default=0.0)
            if miss > IGNORED_TOL:
                out[key] = miss
        return out

    def ignored_note(self):
        """One sentence on the part of the target the class ignores, or None when it hits all of it.

        >>> import dhlab
        >>> arm = dhlab.load_robot("planar_2r")
        >>> print(arm.ik(position=[1.2, 0.5, 0.3]).ignored_note())
        Planar 2R (planar-2R) controls x and y in the base plane only: the rest of the target is ignored, and the solutions miss it by 0.3 m in position
        """
        miss = self.ignored()
        if not miss:
            return None
        parts = [f"{v:.3g} {'m' if k == 'position' else 'rad'} in {k}" for k, v in miss.items()]
        from .geometry import CONTROLS_IN_WORDS

        controls = CONTROLS_IN_WORDS.get(self.geometry.controls, self.geometry.controls)
        return (
            f"{self.robot.name} ({self.geometry.name}) controls {controls} only: the rest of the "
            f"target is ignored, and the solutions miss it by {' and '.join(parts)}"
        )

    def to_dataframe(self):
        """The solutions as a pandas DataFrame: q in degrees/metres, branches and residuals.

        The columns ``ignored pos (m)`` / ``ignored rot (rad)`` appear when the solutions miss
        the part of the target the class does not control (see :meth:`ignored`); the sentences
        of :attr:`notes` and :meth:`ignored_note` are in ``df.attrs["notes"]``.

        >>> import dhlab
        >>> df = dhlab.load_robot("planar_2r").ik(position=[1.2, 0.5, 0.3]).to_dataframe()
        >>> df.shape, list(df.columns[:3]), df.columns[-1]
        ((2, 7), ['q1', 'q2', 'elbow'], 'ignored pos (m)')
        """
        import pandas as pd

        ignored = self.ignored()
        rows = []
        for k, s in enumerate(self._solutions, start=1):
            row = {"#": k}
            for i, v in enumerate(s.q):
                row[f"q{i + 1}"] = v if self.robot.is_prismatic[i] else math.degrees(v)
            row.update(s.branch)
            row["singular"] = bool(s.singular)
            row["pos err (m)"] = s.error["position"]
            row["rot err (rad)"] = s.error["orientation"]
            if "position" in ignored:
                row["ignored pos (m)"] = s.error["ignored_position"]
            if "orientation" in ignored:
                row["ignored rot (rad)"] = s.error["ignored_orientation"]
            rows.append(row)
        df = pd.DataFrame(rows).set_index("#") if rows else pd.DataFrame()
        df.attrs["notes"] = self.all_notes()
        return df

    def all_notes(self) -> list:
        """The notes of the solve (e.g. the orientation a position-only target was given) and
        the :meth:`ignored_note`, as sentences.

        >>> import dhlab
        >>> notes = dhlab.load_robot("planar_2r").ik(position=[1.2, 0.5, 0.3]).all_notes()
        >>> len(notes), notes[0][:36]
        (1, 'Planar 2R (planar-2R) controls x and')
        """
        note = self.ignored_note() if self else None
        return [*self.notes, *([note] if note else [])]

    def __repr__(self):
        if not self._solutions:
            return f"<IKSolutions: none ({self.reason})>"
        lines = [f"<IKSolutions: {len(self)} for {self.robot.name} ({self.geometry.name})"]
        lines += [f"  {s!r}" for s in self._solutions]
        lines += [f"  note: {n}" for n in self.all_notes()]
        return "\n".join(lines) + ">"


class IKBatch:
    """Vectorised IK results for N targets.

    Attributes
    ----------
    q : ndarray, shape (N, m, n)
        Solutions; NaN where a branch does not exist or violates the limits.
    valid : ndarray of bool, shape (N, m)
    branches : list of m dicts
        The branch labels of each of the m slots.
    singular : ndarray of bool, shape (N, m)
        True where that solution lies at a singular pose (as :attr:`IKSolution.singular`).

    Three targets of a planar 2R arm: a regular pose, the stretched arm (one solution), a regular pose:

    >>> import numpy as np, dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> batch = arm.ik_batch(np.stack([arm.fk([0.3, 0.4]), arm.fk([0.0, 0.0]), arm.fk([1.0, 1.0])]))
    >>> batch.q.shape, batch.valid.shape, batch
    ((3, 2, 2), (3, 2), <IKBatch: 3 targets x 2 branches, 5 valid>)
    """

    def __init__(self, q, valid, branches, singular=None):
        self.q = q
        self.valid = valid
        self.branches = branches
        self.singular = np.zeros(valid.shape, dtype=bool) if singular is None else singular

    @property
    def count(self):
        """Number of valid solutions per target, shape (N,).

        >>> import numpy as np, dhlab
        >>> arm = dhlab.load_robot("planar_2r")
        >>> arm.ik_batch(np.stack([arm.fk([0.3, 0.4]), arm.fk([0.0, 0.0]), arm.fk([1.0, 1.0])])).count.tolist()
        [2, 1, 2]
        """
        return self.valid.sum(axis=1)

    def __len__(self):
        return self.q.shape[0]

    def __repr__(self):
        return f"<IKBatch: {self.q.shape[0]} targets x {self.q.shape[1]} branches, {int(self.valid.sum())} valid>"

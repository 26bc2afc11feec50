"""The robot model: a DH table with joint types, limits, base and tool.

``Robot`` is a thin class. It holds the table (in radians and metres) and delegates the
work to pure functions in :mod:`dhlab.dh` (FK), :mod:`dhlab.symbolic`, :mod:`dhlab.ik` and
:mod:`dhlab.urdf`.

>>> import dhlab
>>> puma = dhlab.load_robot("puma560")
>>> puma.n, puma.joint_types
(6, 'RRRRRR')
>>> np.round(puma.fk(puma.configurations["qn"])[:3, 3], 6).tolist()
[0.596303, -0.15005, 0.657476]
"""

from __future__ import annotations

import copy
import math
from functools import cached_property
from pathlib import Path

import numpy as np

from . import dh
from .robot_file import ANGLE_UNITS, LENGTH_UNITS, RobotFileError, find_robot_file, parse_spec, read_spec, write_spec
from .transforms import matrix_from_rpy, rotx
from .units import check_joint_values

__all__ = ["Robot", "load_robot"]


def load_robot(name_or_path) -> "Robot":
    """Load a robot from ``robots/<name>.yaml`` or from a path.

    Raises :class:`dhlab.RobotFileError` (a ValueError) when the file is malformed.
    """
    path = find_robot_file(name_or_path)
    return Robot(read_spec(path), path=path)


def _transform_from_spec(t, length, angle):
    if t is None:
        return np.eye(4)
    if "matrix" in t:
        T = np.array(t["matrix"], dtype=float)
        T[:3, 3] *= length
        return T
    T = np.eye(4)
    T[:3, :3] = matrix_from_rpy(np.array(t["rpy"], dtype=float) * angle)
    T[:3, 3] = np.array(t["xyz"], dtype=float) * length
    return T


class Robot:
    """A serial robot of 1 to 6 joints described by a DH table.

    Build one with :func:`load_robot` or :meth:`Robot.from_dh`. Joint variables are in
    radians (revolute) and metres (prismatic).

    Attributes
    ----------
    n : int
    joint_types : str, e.g. ``"RRPRRR"``
    convention : ``"standard"`` or ``"modified"``
    a, alpha, d, theta : ndarray, shape (n,)
        The DH columns; ``theta`` (revolute) and ``d`` (prismatic) are the offsets.
    limits : ndarray, shape (n, 2)
    base, tool : ndarray, shape (4, 4)
    configurations : dict of name -> ndarray, shape (n,)
    """

    def __init__(self, spec: dict, path=None):
        self._spec = spec
        self.path = Path(path) if path is not None else None
        L = LENGTH_UNITS[spec["units"]["length"]]
        A = ANGLE_UNITS[spec["units"]["angle"]]
        rows = spec["joints"]
        self.name = spec["name"]
        self.source = spec["source"]
        self.convention = spec["convention"]
        self.n = len(rows)
        self.joint_types = "".join("P" if r["type"] == "prismatic" else "R" for r in rows)
        self.is_prismatic = np.array([t == "P" for t in self.joint_types])
        self.a = np.array([r["a"] * L for r in rows], dtype=float)
        self.alpha = np.array([r["alpha"] * A for r in rows], dtype=float)
        self.d = np.array([r["d"] * L for r in rows], dtype=float)
        self.theta = np.array([r["theta"] * A for r in rows], dtype=float)
        self._scale = np.where(self.is_prismatic, L, A)
        self.limits = np.array([r["limits"] for r in rows], dtype=float) * self._scale[:, None]
        self.base = _transform_from_spec(spec["base"], L, A)
        self.tool = _transform_from_spec(spec["tool"], L, A)
        confs = spec.get("configurations") or {}
        self.configurations = {k: np.array(v, dtype=float) * self._scale for k, v in confs.items()}
        # plain-float copies for the scalar hot paths (FK of one q, IK)
        self._a = self.a.tolist()
        self._alpha = self.alpha.tolist()
        self._d = self.d.tolist()
        self._theta = self.theta.tolist()
        self._prismatic = self.is_prismatic.tolist()
        self._tool_or_none = None if np.array_equal(self.tool, np.eye(4)) else self.tool

    # ------------------------------------------------------------------ building
    @classmethod
    def from_dh(cls, a, alpha, d, theta, types=None, convention="standard", limits=None,
                base=None, tool=None, name="robot", source="built in code", configurations=None):
        """Build a robot from DH columns in radians and metres.

        Parameters
        ----------
        a, alpha, d, theta : array-like, shape (n,)
        types : str, e.g. ``"RRP"``; default all revolute
        convention : ``"standard"`` or ``"modified"``
        limits : array-like, shape (n, 2), optional (required for prismatic joints)
        base, tool : array-like, shape (4, 4), optional
        configurations : dict of name -> array-like, shape (n,), optional

        >>> r = Robot.from_dh(a=[1, 1], alpha=[0, 0], d=[0, 0], theta=[0, 0], name="2R")
        >>> r.joint_types
        'RR'
        """
        cols = {k: np.asarray(v, dtype=float).ravel().tolist() for k, v in
                (("a", a), ("alpha", alpha), ("d", d), ("theta", theta))}
        n = len(cols["a"])
        if any(len(v) != n for v in cols.values()):
            raise RobotFileError(f"{name}: a, alpha, d and theta must have the same length, got "
                                 + ", ".join(f"{k}: {len(v)}" for k, v in cols.items()))
        types = types or "R" * n
        if len(types) != n:
            raise RobotFileError(f"{name}: types {types!r} has {len(types)} letters for {n} joints")
        joints = []
        for i in range(n):
            row = {"type": {"R": "revolute", "P": "prismatic"}.get(types[i], types[i])}
            row.update({k: cols[k][i] for k in ("a", "alpha", "d", "theta")})
            if limits is not None:
                row["limits"] = [float(v) for v in np.asarray(limits, dtype=float)[i]]
            joints.append(row)

        def as_matrix(T):
            return None if T is None else {"matrix": np.asarray(T, dtype=float).tolist()}

        data = {"name": name, "convention": convention, "source": source,
                "units": {"length": "m", "angle": "rad"}, "joints": joints,
                "base": as_matrix(base), "tool": as_matrix(tool)}
        if configurations:
            data["configurations"] = {k: np.asarray(v, dtype=float).tolist() for k, v in configurations.items()}
        return cls(parse_spec(data, where=name))

    def save(self, path) -> Path:
        """Write the robot as a YAML robot file, in its own units. ``load_robot`` reads it back exactly."""
        path = Path(path)
        write_spec(self._spec, path)
        return path

    def to_spec(self) -> dict:
        """The validated description, in file units (a deep copy)."""
        return copy.deepcopy(self._spec)

    def __repr__(self):
        return f"<Robot {self.name!r}: {self.n} joints {self.joint_types}, {self.convention} DH>"

    # ------------------------------------------------------------------ display
    @property
    def dh(self):
        """The DH table as a pandas DataFrame (angles in degrees, lengths in metres)."""
        import pandas as pd

        deg = 180.0 / math.pi
        if self.convention == "standard":
            names = ["a_i (m)", "alpha_i (deg)", "d_i (m)", "theta_i (deg)"]
        else:
            names = ["a_{i-1} (m)", "alpha_{i-1} (deg)", "d_i (m)", "theta_i (deg)"]
        lim = np.where(self.is_prismatic[:, None], self.limits, self.limits * deg)
        df = pd.DataFrame({
            "type": ["prismatic" if p else "revolute" for p in self.is_prismatic],
            "variable": [f"d{i + 1} = q{i + 1} + d" if p else f"theta{i + 1} = q{i + 1} + theta"
                         for i, p in enumerate(self.is_prismatic)],
            names[0]: self.a, names[1]: self.alpha * deg, names[2]: self.d, names[3]: self.theta * deg,
            "q min": lim[:, 0], "q max": lim[:, 1],
        }, index=pd.RangeIndex(1, self.n + 1, name="joint"))
        df.columns.name = f"{self.convention} DH"
        df.attrs["convention"] = self.convention
        df.attrs["robot"] = self.name
        return df

    # --------------------------------------------------------------- joint input
    def check_q(self, q, name="q", copy=True):
        """Return q as float array of shape (n,) or (N, n), or raise a ValueError saying what is wrong.

        With ``copy=False`` a float64 input is returned as it is (for read-only use).
        """
        arr = np.asarray(q)
        if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool) \
                or np.iscomplexobj(arr) or arr.dtype == bool:
            raise ValueError(f"{name} must be real numbers (radians and metres), got dtype {arr.dtype}")
        arr = arr.astype(float, copy=copy)
        if arr.ndim not in (1, 2) or arr.shape[-1] != self.n:
            raise ValueError(f"{name} must have {self.n} values, one per joint of {self.name} "
                             f"({self.joint_types}), or shape (N, {self.n}); got shape {arr.shape}")
        if not np.isfinite(arr.sum()) and not np.all(np.isfinite(arr)):  # the sum is the cheap first test
            bad = np.argwhere(~np.isfinite(arr))[0]
            raise ValueError(f"{name} contains NaN or inf (at index {tuple(int(b) for b in bad)})")
        check_joint_values(arr, self, name)  # degrees given as radians: a DegreesWarning
        return arr

    def within_limits(self, q, tol=1e-12):
        """True where every joint of q (shape (n,) or (N, n)) is inside its limits."""
        q = np.asarray(q, dtype=float)
        return np.all((q >= self.limits[:, 0] - tol) & (q <= self.limits[:, 1] + tol), axis=-1)

    # -------------------------------------------------------------------- FK
    def fk(self, q):
        """End-effector pose :math:`T = B A_1 \\cdots A_n E`.

        q of shape (n,) gives (4, 4); Q of shape (N, n) gives (N, 4, 4), vectorised.
        """
        q = self.check_q(q, copy=False)  # read only
        if q.ndim == 2:
            return dh.fk_batch(self.convention, self._a, self._alpha, self._d, self._theta,
                               self._prismatic, self.base, self.tool, q)
        return self._fk_one(q.tolist())

    def _fk_one(self, q):
        """FK of one joint vector given as a list of floats (no checks; the IK hot path)."""
        return dh.fk_one(self.convention, self._a, self._alpha, self._d, self._theta, self._prismatic,
                         self.base, self._tool_or_none, q)

    def frames(self, q, tool=False):
        """Every DH frame for one joint vector: shape (n + 1, 4, 4).

        Frame 0 is the base frame, frame i the frame attached to link i. With ``tool=True``
        the tool frame is appended, shape (n + 2, 4, 4).
        """
        q = self.check_q(q)
        if q.ndim != 1:
            raise ValueError(f"frames() takes one joint vector of shape ({self.n},), got {q.shape}")
        F = dh.fk_chain(self.convention, self._a, self._alpha, self._d, self._theta,
                        self._prismatic, self.base, self.tool, q.tolist())
        if tool:
            F = np.concatenate([F, (F[-1] @ self.tool)[None]], axis=0)
        return F

    def fk_symbolic(self, symbolic_links=False, simplify=True):
        """FK as a sympy Matrix in symbols q1..qn; see :func:`dhlab.symbolic.fk_symbolic`."""
        from .symbolic import fk_symbolic

        return fk_symbolic(self, symbolic_links=symbolic_links, simplify=simplify)

    # ------------------------------------------------------------ velocity
    def jacobian(self, q, frame="base"):
        """Geometric Jacobian (6, n) or (N, 6, n); see :func:`dhlab.jacobian.jacobian`."""
        from .jacobian import jacobian

        return jacobian(self, q, frame=frame)

    def jacobian_symbolic(self, simplify=True):
        """The geometric Jacobian as a sympy Matrix; see :func:`dhlab.jacobian.jacobian_symbolic`."""
        from .jacobian import jacobian_symbolic

        return jacobian_symbolic(self, simplify=simplify)

    def manipulability(self, q, rows=None):
        """Yoshikawa's :math:`\\sqrt{\\det J J^T}`; see :func:`dhlab.jacobian.manipulability`."""
        from .jacobian import manipulability

        return manipulability(self, q, rows=rows)

    # ------------------------------------------------------------ conventions
    def to_standard(self) -> "Robot":
        """An equivalent standard-DH robot with the same end-effector pose (Craig -> Spong).

        Standard link i takes :math:`d_i, \\theta_i` from modified row i and
        :math:`a_i, \\alpha_i` from modified row i+1; the last link gets a = alpha = 0, and
        the base absorbs :math:`R_x(\\alpha_0) T_x(a_0)` (ik-notes sec. 3). Intermediate
        frames differ; only the end-effector pose is the same.
        """
        if self.convention == "standard":
            return self
        n = self.n
        a = np.append(self.a[1:], 0.0)
        alpha = np.append(self.alpha[1:], 0.0)
        B0 = np.eye(4)
        B0[:3, :3] = rotx(self.alpha[0])
        B0[:3, 3] = [self.a[0], 0.0, 0.0]
        return Robot.from_dh(a, alpha, self.d, self.theta, types=self.joint_types, convention="standard",
                             limits=self.limits, base=self.base @ B0, tool=self.tool,
                             name=f"{self.name} (standard)", source=f"converted from modified DH: {self.source}",
                             configurations=self.configurations if n else None)

    # ---------------------------------------------------------------- IK hooks
    @cached_property
    def geometry(self):
        """The closed-form class of this robot (cached); see :func:`dhlab.classify`."""
        from .ik import classify

        return classify(self)

    def ik(self, target=None, **kwargs):
        """All closed-form IK solutions; see :func:`dhlab.ik.solve`."""
        import dhlab.ik  # (per call, a plain import costs less than ``from .ik import solve``)

        return dhlab.ik.solve(self, target, **kwargs)

    def ik_batch(self, T, **kwargs):
        """Vectorised IK for T of shape (N, 4, 4); see :func:`dhlab.ik.solve_batch`."""
        from .ik import solve_batch

        return solve_batch(self, T, **kwargs)

    def to_urdf(self, path=None, **kwargs):
        """URDF text for this robot (written to ``path`` if given); see :func:`dhlab.urdf.to_urdf`."""
        from .urdf import to_urdf

        return to_urdf(self, path, **kwargs)

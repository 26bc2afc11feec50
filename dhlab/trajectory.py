"""Joint and Cartesian trajectories: time laws, via points, straight lines and arcs.

A trajectory is sampled at times :math:`t_k = k\\,\\Delta t` and holds the joint positions,
velocities and accelerations and the end-effector poses. Joint-space time laws:

* **cubic**: :math:`q(t) = a_0 + a_1 t + a_2 t^2 + a_3 t^3` with :math:`q(0) = q_0,\\;
  q(T) = q_1,\\; \\dot q(0) = v_0,\\; \\dot q(T) = v_1` (Spong et al. 2020, 2nd ed., ch. 7;
  Siciliano et al. 2009 sec. 4.2.1);
* **quintic**: degree 5, with zero accelerations at both ends as well (Spong et al. 2020, ch. 7;
  Siciliano sec. 4.2.1);
* **trapezoid** (linear segment with parabolic blends, LSPB): constant acceleration for
  :math:`t_b`, constant velocity, constant deceleration (Spong et al. 2020, ch. 7; Siciliano sec.
  4.2.1; Biagiotti & Melchiorri 2008 sec. 3.2).

Cartesian paths (Siciliano sec. 4.3.1 and 4.3.3): a straight :func:`line` or a circular :func:`arc`
for the position, :func:`slerp` for the orientation, each sample solved by closed-form IK
with the solution nearest to the previous sample (branch continuity).

>>> import dhlab
>>> arm = dhlab.load_robot("planar_2r")
>>> traj = joint_trajectory([0, 0], [1, -1], duration=1.0, robot=arm)
>>> traj.q.shape, traj.q[-1].tolist(), float(abs(traj.qd[0]).max())
((101, 2), [1.0, -1.0], 0.0)
"""

from __future__ import annotations

import logging
import math

import numpy as np

from .transforms import axis_angle_from_matrix, matrix_from_axis_angle, matrix_from_rpy, rpy_from_matrices

__all__ = ["Trajectory", "joint_trajectory", "via_trajectory", "line", "arc", "slerp", "time_law", "PROFILES"]

log = logging.getLogger(__name__)

PROFILES = ("quintic", "cubic", "trapezoid")


# ----------------------------------------------------------------- the object
#: SI unit suffixes of the CSV columns: joint quantities (revolute, prismatic) and the pose.
JOINT_UNITS = {"q": ("rad", "m"), "qd": ("rad_s", "m_s"), "qdd": ("rad_s2", "m_s2")}
POSE_UNITS = {"t": "s", "x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}


def _split_unit(column):
    """``"qd3_m_s"`` -> ``("qd3", "m_s")``; ``"q1"`` (an older header) -> ``("q1", None)``."""
    name, _, unit = column.strip().partition("_")
    return name, unit or None


def _joint_types_from_units(path, names, units, n):
    """Check every unit of a CSV header; the joint types they imply ("RRP"), or None without units."""
    types = [None] * n
    for name, unit in zip(names, units):
        if unit is None:
            continue
        kind = name.rstrip("0123456789")
        if kind not in JOINT_UNITS:
            if unit != POSE_UNITS[name]:
                raise ValueError(
                    f"{path}: column {name}_{unit}: {name} is in {POSE_UNITS[name]}, write {name}_{POSE_UNITS[name]}"
                )
            continue
        i = int(name[len(kind) :]) - 1
        rev, pri = JOINT_UNITS[kind]
        if unit not in (rev, pri):
            raise ValueError(
                f"{path}: column {name}_{unit}: the unit of {name} is {rev} (revolute joint) or {pri} (prismatic joint)"
            )
        t = "P" if unit == pri else "R"
        if types[i] not in (None, t):
            raise ValueError(
                f"{path}: the columns of joint {i + 1} disagree on its type (revolute "
                f"{'/'.join(JOINT_UNITS[k][0] for k in JOINT_UNITS)} or prismatic "
                f"{'/'.join(JOINT_UNITS[k][1] for k in JOINT_UNITS)})"
            )
        types[i] = t
    if all(t is None for t in types):
        return None
    if any(t is None for t in types):
        missing = [f"q{i + 1}" for i, t in enumerate(types) if t is None]
        raise ValueError(
            f"{path}: some joint columns have units and {', '.join(missing)} have none; "
            "give every joint column its unit or none"
        )
    return "".join(types)


class Trajectory:
    """Samples of a motion: ``t`` (N,), ``q, qd, qdd`` (N, n) and end-effector ``poses`` (N, 4, 4).

    ``poses`` are computed by FK when a robot is given; a trajectory read from CSV
    rebuilds them from its x, y, z, roll, pitch, yaw columns.

    Examples
    --------
    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> traj = joint_trajectory([0, 0], [1, 0.5], duration=1.0, dt=0.25, robot=arm)
    >>> len(traj), traj.q.shape, traj.poses.shape
    (5, (5, 2), (5, 4, 4))
    """

    def __init__(self, t, q, qd, qdd, poses=None, robot=None, xyz_rpy=None, joint_types=None):
        self.t = np.asarray(t, dtype=float)
        self.q = np.atleast_2d(np.asarray(q, dtype=float))
        self.qd = np.atleast_2d(np.asarray(qd, dtype=float))
        self.qdd = np.atleast_2d(np.asarray(qdd, dtype=float))
        N = len(self.t)
        for name in ("q", "qd", "qdd"):
            if getattr(self, name).shape[0] != N:
                raise ValueError(f"{name} has {getattr(self, name).shape[0]} rows for {N} times")
        self.robot = robot
        #: "R"/"P" per joint (from the robot, or given), for the units of the CSV header; None if unknown
        self.joint_types = robot.joint_types if robot is not None else joint_types
        if poses is None and robot is not None:
            poses = robot.fk(self.q)
        self._poses = None if poses is None else np.asarray(poses, dtype=float)
        self._xyz_rpy = None if xyz_rpy is None else np.asarray(xyz_rpy, dtype=float)

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        who = f" of {self.robot.name}" if self.robot is not None else ""
        return f"<Trajectory{who}: {len(self)} samples, {self.n} joints, {self.duration:g} s>"

    @property
    def n(self):
        """The number of joints.

        Examples
        --------
        >>> Trajectory([0, 1], [[0, 0], [1, 1]], [[0, 0]] * 2, [[0, 0]] * 2).n
        2
        """
        return self.q.shape[1]

    @property
    def duration(self):
        """The time from the first sample to the last (s).

        Examples
        --------
        >>> Trajectory([0.5, 2.0], [[0], [1]], [[0]] * 2, [[0]] * 2).duration
        1.5
        """
        return float(self.t[-1] - self.t[0]) if len(self.t) else 0.0

    @property
    def poses(self):
        """End-effector poses, shape (N, 4, 4) (None when unknown).

        Examples
        --------
        >>> import dhlab
        >>> arm = dhlab.load_robot("planar_2r")
        >>> traj = joint_trajectory([0, 0], [0, np.pi / 2], duration=1.0, robot=arm)
        >>> np.round(traj.poses[-1, :3, 3], 12).tolist()
        [1.0, 1.0, 0.0]
        """
        if self._poses is None and self._xyz_rpy is not None:
            P = np.tile(np.eye(4), (len(self), 1, 1))
            P[:, :3, 3] = self._xyz_rpy[:, :3]
            P[:, :3, :3] = [matrix_from_rpy(v) for v in self._xyz_rpy[:, 3:]]
            self._poses = P
        return self._poses

    @property
    def xyz_rpy(self):
        """Positions and roll-pitch-yaw angles of the end effector, shape (N, 6) (NaN when unknown).

        Examples
        --------
        >>> import dhlab
        >>> arm = dhlab.load_robot("planar_2r")
        >>> traj = joint_trajectory([0, 0], [0, np.pi / 2], duration=1.0, robot=arm)
        >>> np.round(traj.xyz_rpy[-1], 12).tolist() == [1.0, 1.0, 0.0, 0.0, 0.0, round(np.pi / 2, 12)]  # yaw = q1 + q2
        True
        """
        if self._xyz_rpy is None:
            P = self.poses
            if P is None:
                return np.full((len(self), 6), np.nan)
            self._xyz_rpy = np.concatenate([P[:, :3, 3], rpy_from_matrices(P[:, :3, :3])], axis=1)
        return self._xyz_rpy

    def columns(self):
        """The column names of :meth:`to_dataframe`: t, q1..qn, qd1..qdn, qdd1..qddn, x, y, z, roll,
        pitch, yaw.

        Examples
        --------
        >>> Trajectory([0, 1], [[0], [1]], [[0]] * 2, [[0]] * 2).columns()
        ['t', 'q1', 'qd1', 'qdd1', 'x', 'y', 'z', 'roll', 'pitch', 'yaw']
        """
        n = self.n
        return (
            ["t"]
            + [f"q{i}" for i in range(1, n + 1)]
            + [f"qd{i}" for i in range(1, n + 1)]
            + [f"qdd{i}" for i in range(1, n + 1)]
            + ["x", "y", "z", "roll", "pitch", "yaw"]
        )

    def to_dataframe(self):
        """A pandas DataFrame with columns t, q1..qn, qd1..qdn, qdd1..qddn, x, y, z, roll, pitch, yaw.

        SI units: s, rad or m, rad/s or m/s, rad/s^2 or m/s^2; x, y, z in m, RPY in rad.

        Examples
        --------
        >>> import dhlab
        >>> traj = joint_trajectory([0, 0], [1, 1], duration=1.0, dt=0.5, robot=dhlab.load_robot("planar_2r"))
        >>> df = traj.to_dataframe()
        >>> df.shape, list(df.columns[:3])
        ((3, 13), ['t', 'q1', 'q2'])
        """
        import pandas as pd

        data = np.concatenate([self.t[:, None], self.q, self.qd, self.qdd, self.xyz_rpy], axis=1)
        return pd.DataFrame(data, columns=self.columns())

    def csv_columns(self):
        """The CSV header: :meth:`columns` with each SI unit appended, e.g. ``t_s, q1_rad, q3_m,
        qd1_rad_s, qdd3_m_s2, x_m, roll_rad``.

        The joint units come from the robot (or from the CSV the trajectory was read from);
        without either, the joint columns carry no unit (``q1``).

        >>> Trajectory([0.0], [[0.0, 0.1]], [[0, 0]], [[0, 0]], joint_types="RP").csv_columns()[:7]
        ['t_s', 'q1_rad', 'q2_m', 'qd1_rad_s', 'qd2_m_s', 'qdd1_rad_s2', 'qdd2_m_s2']

        Examples
        --------
        >>> import dhlab
        >>> traj = joint_trajectory([0, 0], [1, 1], duration=1.0, robot=dhlab.load_robot("planar_2r"))
        >>> traj.csv_columns()[:4]
        ['t_s', 'q1_rad', 'q2_rad', 'qd1_rad_s']
        """
        types = self.joint_types
        out = []
        for name in self.columns():
            kind = name.rstrip("0123456789")
            if kind in JOINT_UNITS:
                unit = None if types is None else JOINT_UNITS[kind][types[int(name[len(kind) :]) - 1] == "P"]
            else:
                unit = POSE_UNITS[name]
            out.append(name if unit is None else f"{name}_{unit}")
        return out

    def to_csv(self, path):
        """Write :meth:`to_dataframe` as CSV with 17 significant digits (bit-exact round trip),
        with the units in the header (:meth:`csv_columns`).

        Examples
        --------
        >>> import dhlab, tempfile, pathlib
        >>> traj = joint_trajectory([0, 0], [1, 1], duration=1.0, robot=dhlab.load_robot("planar_2r"))
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     _ = traj.to_csv(pathlib.Path(tmp) / "t.csv")
        ...     back = Trajectory.from_csv(pathlib.Path(tmp) / "t.csv")
        >>> np.array_equal(back.q, traj.q)
        True
        """
        from .urdf import write_atomic

        df = self.to_dataframe()
        df.columns = self.csv_columns()
        text = df.to_csv(index=False, float_format="%.17g", lineterminator="\n")
        return write_atomic(path, text)

    @classmethod
    def from_csv(cls, path, robot=None):
        """Read a trajectory written by :meth:`to_csv` (values exactly as written).

        Reads headers with units (``t_s, q1_rad, ...``) and the older ones without (``t, q1, ...``).
        ``robot``, if given, is attached; its joint count, and its joint types where the header
        has units, must match.

        Examples
        --------
        >>> import dhlab, tempfile, pathlib
        >>> arm = dhlab.load_robot("planar_2r")
        >>> traj = joint_trajectory([0, 0], [1, 1], duration=1.0, robot=arm)
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     _ = traj.to_csv(pathlib.Path(tmp) / "t.csv")
        ...     back = Trajectory.from_csv(pathlib.Path(tmp) / "t.csv", robot=arm)
        >>> np.allclose(back.poses, traj.poses), back.joint_types
        (True, 'RR')
        """
        import pandas as pd

        # pandas parses floats with correct rounding (bit-exact with %.17g); dtype=float keeps the
        # sign of a column of zeros ("-0"), which integer inference would lose
        df = pd.read_csv(path, dtype=float)
        names, units = zip(*(_split_unit(str(c)) for c in df.columns)) if len(df.columns) else ((), ())
        names = list(names)
        nq = sum(1 for c in names if c.startswith("q") and c[1:].isdigit())
        expected = cls.columns_for(nq)
        if names != expected:
            missing = [c for c in expected if c not in names]
            raise ValueError(
                f"{path}: not a dhlab trajectory CSV; expected columns "
                f"{', '.join(expected)}, each optionally with its unit (t_s, q1_rad, ...)"
                + (f" (missing {', '.join(missing)})" if missing else "")
            )
        joint_types = _joint_types_from_units(path, names, units, nq)
        if robot is not None and robot.n != nq:
            raise ValueError(f"{path} has {nq} joints (q1..q{nq}) but {robot.name} has {robot.n}")
        if robot is not None and joint_types is not None and joint_types != robot.joint_types:
            raise ValueError(
                f"{path}: the units of its joint columns say joint types {joint_types}, "
                f"but {robot.name} has {robot.joint_types}"
            )
        A = df.to_numpy(dtype=float)
        n = nq
        traj = cls(
            A[:, 0],
            A[:, 1 : 1 + n],
            A[:, 1 + n : 1 + 2 * n],
            A[:, 1 + 2 * n : 1 + 3 * n],
            xyz_rpy=A[:, 1 + 3 * n :],
            joint_types=joint_types,
        )
        traj.robot = robot
        if robot is not None:
            traj.joint_types = robot.joint_types
        if np.all(np.isnan(traj._xyz_rpy)):
            traj._xyz_rpy = None
            if robot is not None:
                traj._poses = robot.fk(traj.q)
        return traj

    @staticmethod
    def columns_for(n):
        """:meth:`columns` of a trajectory of n joints.

        Examples
        --------
        >>> Trajectory.columns_for(2)[:7]
        ['t', 'q1', 'q2', 'qd1', 'qd2', 'qdd1', 'qdd2']
        """
        return Trajectory(np.zeros(1), np.zeros((1, n)), np.zeros((1, n)), np.zeros((1, n))).columns()

    # ---------------------------------------------------------------- plots
    def plot(self, path=None):
        """Joint position, velocity and acceleration against time; a matplotlib Figure.

        Saved as PNG when ``path`` is given. Revolute joints in rad, prismatic in m.

        Examples
        --------
        >>> import matplotlib
        >>> matplotlib.use("Agg")
        >>> traj = joint_trajectory([0, 0], [1, 1], duration=1.0, dt=0.1)
        >>> len(traj.plot().axes)
        3
        """
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True, layout="constrained")
        labels = [f"q{i}" for i in range(1, self.n + 1)]
        if self.robot is not None:
            labels = [f"q{i} ({'m' if p else 'rad'})" for i, p in enumerate(self.robot.is_prismatic, 1)]
        units = self._plot_units()
        for ax, data, name, unit in zip(
            axes, (self.q, self.qd, self.qdd), ("position", "velocity", "acceleration"), units
        ):
            for j in range(self.n):
                ax.plot(self.t, data[:, j], label=labels[j])
            ax.set_ylabel(f"{name}\n({unit})")
            ax.grid(True, alpha=0.3)
        axes[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
        axes[-1].set_xlabel("t (s)")
        title = "joint trajectory" + (f": {self.robot.name}" if self.robot is not None else "")
        fig.suptitle(title)
        if path is not None:
            fig.savefig(path, dpi=100)
        return fig

    def _plot_units(self):
        """The units of :meth:`plot`'s three axes: those of the joint types present (rad when
        all are revolute, m when all are prismatic, both when mixed or unknown).

        >>> Trajectory([0.0], [[0.0, 0.1]], [[0, 0]], [[0, 0]], joint_types="RR")._plot_units()
        ('rad', 'rad/s', 'rad/s²')
        >>> Trajectory([0.0], [[0.0, 0.1]], [[0, 0]], [[0, 0]], joint_types="RP")._plot_units()
        ('rad | m', 'rad/s | m/s', 'rad/s² | m/s²')
        """
        types = set(self.joint_types or "RP")
        rev, pri = ("rad", "rad/s", "rad/s²"), ("m", "m/s", "m/s²")
        if types == {"R"}:
            return rev
        if types == {"P"}:
            return pri
        return tuple(f"{r} | {p}" for r, p in zip(rev, pri))

    def plot_path(self, path=None):
        """The 3D end-effector path with its start and end marked; returns the matplotlib Figure.

        Uses :func:`dhlab.viz.plot_path`. Saved as PNG when ``path`` is given.

        Examples
        --------
        >>> import dhlab, matplotlib
        >>> matplotlib.use("Agg")
        >>> traj = joint_trajectory([0, 0], [1, 1], duration=1.0, dt=0.1, robot=dhlab.load_robot("planar_2r"))
        >>> type(traj.plot_path()).__name__
        'Figure'
        """
        from .viz import plot_path

        if self.poses is None:
            raise ValueError("this trajectory has no end-effector poses; build it with robot=...")
        ax = plot_path(self.poses, title="end-effector path" + (f": {self.robot.name}" if self.robot else ""))
        fig = ax.figure
        if path is not None:
            fig.savefig(path, dpi=100)
        return fig


# ------------------------------------------------------------------ time laws
def _times(duration, dt):
    if not (duration > 0 and math.isfinite(duration)):
        raise ValueError(f"duration must be a positive number of seconds, got {duration}")
    if not (dt > 0):
        raise ValueError(f"dt must be positive, got {dt}")
    N = max(1, int(round(duration / dt)))
    return np.linspace(0.0, duration, N + 1)


def _broadcast(v, n, name):
    v = np.broadcast_to(np.asarray(0.0 if v is None else v, dtype=float), (n,)).copy()
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} contains NaN or inf")
    return v


def cubic(q0, q1, T, t, v0=0.0, v1=0.0):
    """Cubic polynomial through (0, q0, v0) and (T, q1, v1); returns q, qd, qdd of shape (N, n).

    .. math::
        a_0 = q_0,\\; a_1 = v_0,\\; a_2 = \\frac{3(q_1 - q_0) - (2 v_0 + v_1) T}{T^2},\\;
        a_3 = \\frac{-2(q_1 - q_0) + (v_0 + v_1) T}{T^3}

    (Spong et al. 2020, 2nd ed., ch. 7; Siciliano et al. 2009 sec. 4.2.1.)

    Examples
    --------
    >>> q, qd, qdd = cubic(np.array([0.0]), np.array([1.0]), 1.0, np.array([0.0, 0.5, 1.0]))
    >>> q.ravel().tolist(), qd.ravel().tolist(), qdd.ravel().tolist()
    ([0.0, 0.5, 1.0], [0.0, 1.5, 0.0], [6.0, 0.0, -6.0])
    """
    a0, a1, a2, a3 = cubic_coefficients(q0, q1, T, v0, v1)
    s = t[:, None]
    return (a0 + s * (a1 + s * (a2 + s * a3)), a1 + s * (2 * a2 + 3 * a3 * s), 2 * a2 + 6 * a3 * s)


def cubic_coefficients(q0, q1, T, v0=0.0, v1=0.0):
    """Coefficients :math:`(a_0, a_1, a_2, a_3)` of :math:`q(t) = \\sum_k a_k t^k` from the four
    boundary conditions :math:`q(0) = q_0, \\dot q(0) = v_0, q(T) = q_1, \\dot q(T) = v_1`.

    Solving the 4 x 4 linear system (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 7,
    trajectories for point-to-point motion; Siciliano et al. 2009 sec. 4.2.1) gives the
    closed form in :func:`cubic`. Scalars or arrays (one entry per joint).

    >>> [round(float(c), 6) for c in cubic_coefficients(0.0, 1.0, 2.0)]
    [0.0, 0.0, 0.75, -0.25]
    """
    h = q1 - q0
    return q0, v0, (3 * h - (2 * v0 + v1) * T) / T**2, (-2 * h + (v0 + v1) * T) / T**3


def quintic(q0, q1, T, t, v0=0.0, v1=0.0):
    """Quintic polynomial with q, qd given and qdd = 0 at both ends; returns q, qd, qdd.

    With :math:`h = q_1 - q_0` and zero boundary accelerations the six conditions give

    .. math::
        a_3 = \\frac{20 h - (8 v_1 + 12 v_0) T}{2 T^3},\\;
        a_4 = \\frac{-30 h + (14 v_1 + 16 v_0) T}{2 T^4},\\;
        a_5 = \\frac{12 h - 6 (v_1 + v_0) T}{2 T^5}

    and :math:`a_0 = q_0, a_1 = v_0, a_2 = 0` (Biagiotti & Melchiorri 2008 sec. 2.1;
    Spong et al. 2020, 2nd ed., ch. 7; Siciliano et al. 2009 sec. 4.2.1).

    Examples
    --------
    >>> q, qd, qdd = quintic(np.array([0.0]), np.array([1.0]), 1.0, np.array([0.0, 0.5, 1.0]))
    >>> q.ravel().tolist(), qd.ravel().tolist(), qdd.ravel().tolist()
    ([0.0, 0.5, 1.0], [0.0, 1.875, 0.0], [0.0, 0.0, 0.0])
    """
    a0, a1, _, a3, a4, a5 = quintic_coefficients(q0, q1, T, v0, v1)
    s = t[:, None]
    q = a0 + s * (a1 + s * s * (a3 + s * (a4 + s * a5)))
    qd = a1 + s * s * (3 * a3 + s * (4 * a4 + 5 * a5 * s))
    qdd = s * (6 * a3 + s * (12 * a4 + 20 * a5 * s))
    return q, qd, qdd


def quintic_coefficients(q0, q1, T, v0=0.0, v1=0.0):
    """Coefficients :math:`(a_0, \\dots, a_5)` of the quintic from six boundary conditions:
    :math:`q, \\dot q` given and :math:`\\ddot q = 0` at :math:`t = 0` and :math:`t = T`.

    The conditions are linear in the coefficients, :math:`M a = b` with rows
    :math:`(1, t, t^2, \\dots)` and their derivatives at 0 and T; the solution is the closed
    form of :func:`quintic` (Biagiotti & Melchiorri 2008, *Trajectory Planning for Automatic
    Machines and Robots*, sec. 2.1; Siciliano et al. 2009 sec. 4.2.1). Scalars or arrays.

    >>> [round(float(c), 6) for c in quintic_coefficients(0.0, 1.0, 1.0)]
    [0.0, 0.0, 0.0, 10.0, -15.0, 6.0]
    """
    h = q1 - q0
    a3 = (20 * h - (8 * v1 + 12 * v0) * T) / (2 * T**3)
    a4 = (-30 * h + (14 * v1 + 16 * v0) * T) / (2 * T**4)
    a5 = (12 * h - 6 * (v1 + v0) * T) / (2 * T**5)
    return q0, v0, 0.0 * h, a3, a4, a5


def blend_times(q0, q1, T, vmax=None, amax=None):
    """Blend time :math:`t_b` of each joint for a trapezoidal (LSPB) profile of duration T.

    * no limit given: :math:`t_b = T / 3`, cruise speed :math:`1.5\\,|h| / T`;
    * ``amax`` (Siciliano et al. 2009 sec. 4.2.1):
      :math:`t_b = \\frac{T}{2} - \\frac{1}{2}\\sqrt{\\frac{T^2 a - 4|h|}{a}}`, which needs
      :math:`a \\ge 4 |h| / T^2`;
    * ``vmax`` caps the cruise speed V (Spong et al. 2020, 2nd ed., ch. 7):
      :math:`t_b = T - |h| / V` with :math:`V = \\min(v_{max}, 1.5 |h| / T)`, which needs
      :math:`v_{max} > |h| / T`.

    Examples
    --------
    >>> blend_times(np.array([0.0]), np.array([1.0]), 1.0).round(6).tolist()  # T / 3
    [0.333333]
    >>> blend_times(np.array([0.0]), np.array([1.0]), 1.0, amax=6.0).round(6).tolist()
    [0.211325]
    """
    h = np.abs(q1 - q0)
    n = len(h)
    if amax is not None:
        a = _broadcast(amax, n, "amax")
        need = 4 * h / T**2
        bad = np.flatnonzero(a < need * (1 - 1e-12))
        if bad.size:
            j = bad[0]
            raise ValueError(
                f"joint {j + 1}: amax = {a[j]:g} is too small to move {h[j]:g} in "
                f"{T:g} s with a trapezoidal profile; it needs at least 4|h|/T^2 = {need[j]:g}"
            )
        with np.errstate(invalid="ignore", divide="ignore"):
            tb = np.where(h > 0, T / 2 - 0.5 * np.sqrt(np.maximum(T**2 * a - 4 * h, 0.0) / a), T / 3)
        if vmax is not None:
            V = h / (T - tb)
            vm = _broadcast(vmax, n, "vmax")
            bad = np.flatnonzero(V > vm * (1 + 1e-12))
            if bad.size:
                j = bad[0]
                raise ValueError(
                    f"joint {j + 1}: with amax = {a[j]:g} the cruise speed {V[j]:g} "
                    f"exceeds vmax = {vm[j]:g}; give a longer duration"
                )
        return tb
    if vmax is not None:
        vm = _broadcast(vmax, n, "vmax")
        bad = np.flatnonzero((h > 0) & (vm <= h / T))
        if bad.size:
            j = bad[0]
            raise ValueError(
                f"joint {j + 1}: vmax = {vm[j]:g} cannot move {h[j]:g} in {T:g} s; it must exceed |h|/T = {h[j] / T:g}"
            )
        V = np.minimum(vm, 1.5 * h / T)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(h > 0, T - h / V, T / 3)
    return np.full(n, T / 3)


def trapezoid(q0, q1, T, t, tb):
    """LSPB positions, velocities, accelerations (Spong et al. 2020, 2nd ed., ch. 7; Siciliano sec. 4.2.1).

    With acceleration :math:`a = h / (t_b (T - t_b))`:

    .. math::
        q(t) = \\begin{cases} q_0 + \\tfrac{a}{2} t^2 & 0 \\le t < t_b \\\\
        q_0 + a t_b (t - t_b / 2) & t_b \\le t \\le T - t_b \\\\
        q_1 - \\tfrac{a}{2} (T - t)^2 & T - t_b < t \\le T \\end{cases}

    Examples
    --------
    >>> q, qd, qdd = trapezoid(np.array([0.0]), np.array([1.0]), 1.0, np.array([0.0, 0.5, 1.0]), np.array([0.25]))
    >>> q.ravel().tolist(), qd.ravel().round(6).tolist()  # cruise speed h / (T - tb)
    ([0.0, 0.5, 1.0], [0.0, 1.333333, 0.0])
    """
    h = q1 - q0
    a = h / (tb * (T - tb))
    s = t[:, None]
    acc_phase, dec_phase = s < tb, s > T - tb
    q = np.where(
        acc_phase, q0 + 0.5 * a * s**2, np.where(dec_phase, q1 - 0.5 * a * (T - s) ** 2, q0 + a * tb * (s - tb / 2))
    )
    qd = np.where(acc_phase, a * s, np.where(dec_phase, a * (T - s), a * tb))
    qdd = np.where(acc_phase, a, np.where(dec_phase, -a, 0.0)) * np.ones_like(s)
    q[-1] = q1 if t[-1] == T else q[-1]
    return q, qd, qdd


def minimum_time(q0, q1, vmax, amax):
    """Shortest duration of a trapezoidal move within vmax and amax, over all joints (s).

    Per joint (Biagiotti & Melchiorri 2008 sec. 3.2.1): :math:`T = |h| / v + v / a` when
    :math:`|h| \\ge v^2 / a` (the cruise speed is reached), else :math:`T = 2\\sqrt{|h| / a}`.

    Examples
    --------
    >>> minimum_time(np.array([0.0]), np.array([1.0]), vmax=1.0, amax=1.0)  # h / v + v / a
    2.0
    >>> minimum_time(np.array([0.0]), np.array([1.0]), vmax=2.0, amax=1.0)  # never cruises: 2 sqrt(h / a)
    2.0
    """
    h = np.abs(q1 - q0)
    v, a = _broadcast(vmax, len(h), "vmax"), _broadcast(amax, len(h), "amax")
    if np.any(v <= 0) or np.any(a <= 0):
        raise ValueError("vmax and amax must be positive")
    T = np.where(h >= v**2 / a, h / v + v / a, 2 * np.sqrt(h / a))
    return float(T.max())


def time_law(profile, T, t, v0=None, v1=None, vmax=None, amax=None, q0=0.0, q1=1.0):
    """Evaluate a profile between q0 and q1 (arrays (n,)); returns q, qd, qdd of shape (N, n).

    Examples
    --------
    >>> s, sd, sdd = time_law("quintic", 1.0, np.array([0.0, 0.5, 1.0]))
    >>> s.ravel().tolist(), sd.ravel().tolist()
    ([0.0, 0.5, 1.0], [0.0, 1.875, 0.0])
    """
    q0, q1 = np.atleast_1d(np.asarray(q0, float)), np.atleast_1d(np.asarray(q1, float))
    n = len(q0)
    if profile == "cubic":
        return cubic(q0, q1, T, t, _broadcast(v0, n, "v0"), _broadcast(v1, n, "v1"))
    if profile == "quintic":
        return quintic(q0, q1, T, t, _broadcast(v0, n, "v0"), _broadcast(v1, n, "v1"))
    if profile == "trapezoid":
        if (v0 is not None and np.any(np.asarray(v0) != 0)) or (v1 is not None and np.any(np.asarray(v1) != 0)):
            raise ValueError(
                "the trapezoid profile starts and ends at rest; v0 and v1 are for the cubic and quintic profiles"
            )
        return trapezoid(q0, q1, T, t, blend_times(q0, q1, T, vmax, amax))
    raise ValueError(f"unknown profile {profile!r}; choose one of {', '.join(PROFILES)}")


# -------------------------------------------------------------- joint space
def _joint_vector(robot, q, name):
    if robot is not None:
        return robot.check_q(q, name=name)
    q = np.atleast_1d(np.asarray(q, dtype=float))
    if q.ndim != 1 or not np.all(np.isfinite(q)):
        raise ValueError(f"{name} must be a finite joint vector, got {q!r}")
    return q


def joint_trajectory(
    q0, q1, duration=None, profile="quintic", dt=0.01, v0=None, v1=None, vmax=None, amax=None, robot=None
):
    """A point-to-point joint trajectory from q0 to q1.

    Parameters
    ----------
    q0, q1 : array-like, shape (n,)
        Start and goal (rad, m).
    duration : float
        T in seconds. Optional for ``"trapezoid"`` when both vmax and amax are given: the
        minimum time within those limits (:func:`minimum_time`).
    profile : ``"quintic"`` (default), ``"cubic"`` or ``"trapezoid"``
        See the module docstring for the formulas.
    dt : float
        Sample spacing (s); the samples are ``linspace(0, T, round(T / dt) + 1)``.
    v0, v1 : float or array-like (n,), optional
        Boundary velocities, cubic and quintic only (default 0).
    vmax, amax : float or array-like (n,), optional
        Trapezoid only; see :func:`blend_times`.
    robot : dhlab.Robot, optional
        Checks q0 and q1 against the joint count and gives the end-effector poses.

    Returns
    -------
    Trajectory

    Examples
    --------
    >>> traj = joint_trajectory([0, 0], [1, 0.5], duration=1.0, dt=0.25)
    >>> traj.t.tolist(), traj.q[:, 0].round(6).tolist()
    ([0.0, 0.25, 0.5, 0.75, 1.0], [0.0, 0.103516, 0.5, 0.896484, 1.0])
    """
    q0, q1 = _joint_vector(robot, q0, "q0"), _joint_vector(robot, q1, "q1")
    if q0.shape != q1.shape:
        raise ValueError(f"q0 and q1 must have the same length, got {len(q0)} and {len(q1)}")
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; choose one of {', '.join(PROFILES)}")
    if profile != "trapezoid" and (vmax is not None or amax is not None):
        raise ValueError(
            "vmax and amax are for the trapezoid profile; the polynomial profiles "
            "are set by the duration and the boundary velocities v0, v1"
        )
    if duration is None:
        if profile == "trapezoid" and vmax is not None and amax is not None:
            duration = minimum_time(q0, q1, vmax, amax)
        else:
            raise ValueError(
                "give a duration (s); only the trapezoid profile with both vmax and "
                "amax can choose the minimum time itself"
            )
    t = _times(float(duration), dt)
    q, qd, qdd = time_law(profile, float(duration), t, v0, v1, vmax, amax, q0, q1)
    q[-1] = q1  # exact goal, whatever the rounding
    return Trajectory(t, q, qd, qdd, robot=robot)


def via_velocities(points, times):
    """Velocities at via points by Siciliano's heuristic (2009 sec. 4.2.2).

    With the slopes :math:`v_k = (q_k - q_{k-1}) / (t_k - t_{k-1})`, the velocity at an
    inner point is :math:`(v_k + v_{k+1}) / 2` when both slopes have the same sign and 0
    otherwise; the path starts and ends at rest.

    Examples
    --------
    >>> via_velocities(np.array([[0.0], [1.0], [1.5], [1.0]]), np.array([0.0, 1.0, 2.0, 3.0])).ravel().tolist()
    [0.0, 0.75, 0.0, 0.0]
    """
    P = np.asarray(points, float)
    slopes = np.diff(P, axis=0) / np.diff(times)[:, None]
    V = np.zeros_like(P)
    same = np.sign(slopes[:-1]) == np.sign(slopes[1:])
    V[1:-1] = np.where(same, (slopes[:-1] + slopes[1:]) / 2, 0.0)
    return V


def via_trajectory(points, times, profile="cubic", dt=0.01, velocities=None, robot=None):
    """A multi-segment joint trajectory through via points.

    Parameters
    ----------
    points : array-like, shape (m, n)
        The joint vectors to pass through, first to last.
    times : array-like, shape (m,)
        When to pass each point (s), strictly increasing; the trajectory starts at times[0].
    profile : ``"cubic"`` (default), ``"quintic"`` or ``"trapezoid"``
        The polynomial profiles pass the via points with the velocities of
        :func:`via_velocities` (continuous velocity; Siciliano sec. 4.2.2). The trapezoid
        stops at each via point.
    velocities : array-like, shape (m, n), optional
        Velocities at the points instead of the heuristic (polynomial profiles only).

    Examples
    --------
    >>> traj = via_trajectory([[0], [1], [0]], [0, 1, 2], dt=0.5)
    >>> traj.t.tolist(), traj.q.ravel().round(6).tolist()
    ([0.0, 0.5, 1.0, 1.5, 2.0], [0.0, 0.5, 1.0, 0.5, 0.0])
    """
    P = np.atleast_2d(np.asarray(points, dtype=float))
    if robot is not None:
        P = robot.check_q(P, name="points")
    times = np.asarray(times, dtype=float)
    if len(P) < 2 or times.shape != (len(P),):
        raise ValueError(
            f"give at least two points and one time per point; got {len(P)} points and times of shape {times.shape}"
        )
    if np.any(np.diff(times) <= 0):
        raise ValueError(f"times must increase strictly, got {times.tolist()}")
    if profile == "trapezoid":
        V = np.zeros_like(P)
        if velocities is not None:
            raise ValueError("the trapezoid profile stops at via points; velocities are for cubic and quintic")
    else:
        V = via_velocities(P, times) if velocities is None else np.asarray(velocities, float)
    parts = []
    for k in range(len(P) - 1):
        T = float(times[k + 1] - times[k])
        seg = joint_trajectory(
            P[k],
            P[k + 1],
            T,
            profile=profile,
            dt=dt,
            **({} if profile == "trapezoid" else {"v0": V[k], "v1": V[k + 1]}),
        )
        parts.append(
            (seg.t + times[k], seg.q, seg.qd, seg.qdd)
            if k == 0
            else (seg.t[1:] + times[k], seg.q[1:], seg.qd[1:], seg.qdd[1:])
        )
    t, q, qd, qdd = (np.concatenate(x) for x in zip(*parts))
    return Trajectory(t, q, qd, qdd, robot=robot)


# ------------------------------------------------------------ Cartesian space
def slerp(R0, R1, s):
    """Rotations :math:`R(s) = R_0 \\exp(s \\log(R_0^T R_1))` for s in [0, 1]; shape (N, 3, 3).

    The shortest rotation from R0 to R1 about a fixed axis at a constant rate, the matrix
    form of quaternion slerp (Shoemake 1985; Siciliano et al. 2009 sec. 4.3.3, axis-angle).

    Examples
    --------
    >>> from dhlab.transforms import rotz
    >>> R = slerp(np.eye(3), rotz(1.0), [0.0, 0.5, 1.0])
    >>> R.shape, np.allclose(R[1], rotz(0.5))
    ((3, 3, 3), True)
    """
    R0, R1 = np.asarray(R0, float), np.asarray(R1, float)
    axis, angle = axis_angle_from_matrix(R0.T @ R1)
    return np.array([R0 @ matrix_from_axis_angle(axis, angle * si) for si in np.atleast_1d(s)])


def _as_target(robot, X, name):
    """A (4, 4) pose or a (3,) position (position-only IK) -> (T or None, p)."""
    X = np.asarray(X, dtype=float)
    if X.shape == (4, 4):
        from .transforms import check_transform

        return check_transform(X, name=name), X[:3, 3].copy()
    if X.shape == (3,):
        return None, X.copy()
    raise ValueError(f"{name} must be a 4x4 pose or an xyz position (3,), got shape {X.shape}")


class _Path:
    """A sampled Cartesian path and its derivatives in the path parameter s.

    ``P`` (N, 3) positions and ``R`` (N, 3, 3) rotations or None (position only); ``dP``,
    ``ddP`` (N, 3): :math:`p'(s), p''(s)`; ``w`` (3,): the angular velocity per unit s in
    the world frame (constant for :func:`slerp`) or None; ``s, sd, sdd`` (N,): the time law.
    """

    def __init__(self, t, s, sd, sdd, P, dP, ddP, R=None, w=None):
        self.t, self.s, self.sd, self.sdd = t, s, sd, sdd
        self.P, self.dP, self.ddP, self.R, self.w = P, dP, ddP, R, w


def _cartesian(robot, path, q0, max_step, what):
    """Solve IK along the sampled path (a :class:`_Path`); see :func:`line`."""
    t, P, R = path.t, path.P, path.R
    N = len(t)
    Q = np.empty((N, robot.n))
    flagged = np.zeros(N, dtype=bool)
    prev = None if q0 is None else robot.check_q(q0, name="q0")

    def solve(k, near, limits=True):
        if R is None:
            return robot.ik(position=P[k], near=near, limits=limits)
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R[k], P[k]
        return robot.ik(T, near=near, limits=limits)

    def where(k):
        return f"{what}: sample {k} (t = {t[k]:.3f} s, xyz = {np.round(P[k], 4).tolist()})"

    for k in range(N):
        sols = solve(k, prev)
        if len(sols) == 0:
            raise ValueError(f"{where(k)}: no IK solution: {sols.reason}")
        best = sols.best
        flagged[k] = bool(best.singular)
        Q[k] = best.q
        if k > 0 and not flagged[k] and flagged[:k].all() and q0 is None:
            # the path starts at a singular pose: take the start's free-family members that
            # lead continuously into this first regular sample
            for j in range(k - 1, -1, -1):
                Q[j] = solve(j, Q[j + 1]).best.q
        if k > 0:
            _check_step(robot, Q[k - 1], Q[k], k, where, max_step, flagged, solve)
        prev = Q[k]
    Qd, Qdd = _joint_rates(robot, path, Q, flagged)
    return Trajectory(t, Q, Qd, Qdd, robot=robot)


def _check_step(robot, q_prev, q, k, where, max_step, flagged, solve):
    """Raise when a joint moves more than max_step between samples k-1 and k, saying which
    singularity the path passes (from J's smallest singular value and its joint direction)."""
    jump = np.abs(q - q_prev)
    j = int(np.argmax(jump))
    if jump[j] <= max_step:
        return
    from .jacobian import singular_value_decomposition

    unit = "m" if robot.is_prismatic[j] else "rad"
    svd = [singular_value_decomposition(robot, x) for x in (q_prev, q)]
    weakest = min(svd, key=lambda d: d.values[-1])
    sigma = float(weakest.values[-1])
    largest = float(weakest.values[0])
    near = flagged[k] or flagged[k - 1] or sigma < 0.05 * largest
    if near:
        v = weakest.joint_directions[:, -1]
        moving = [i + 1 for i in np.flatnonzero(np.abs(v) > 0.3 * np.abs(v).max())]
        which = _singularity_name(robot, moving)
        passes = (
            f"the path passes near {which} (J's smallest singular value is {sigma:.3g}, "
            f"{sigma / largest:.2g} of its largest; joints {', '.join(map(str, moving))} swing)"
        )
    else:
        passes = "the nearest IK branch changes (J has full rank here, this is not a singularity)"
        same = solve(k, q_prev, limits=False).best  # the continuation of the branch, limits aside
        if same is not None and not robot.within_limits(same.q):
            i = int(np.argmax((same.q < robot.limits[:, 0]) | (same.q > robot.limits[:, 1])))
            lo, hi = robot.limits[i] if robot.is_prismatic[i] else np.degrees(robot.limits[i])
            passes = (
                f"on its branch joint {i + 1} would leave its limits [{lo:.4g}, {hi:.4g}] "
                f"{'m' if robot.is_prismatic[i] else 'deg'}, so IK takes another branch"
            )
    raise_it = f"max_step={math.ceil(jump[j] * 10 + 1) / 10:g} (`dhlab line --max-step`)"
    advice = (
        f"To accept the swing, raise {raise_it}, or move the path away from the singularity."
        if near
        else f"Raising {raise_it} accepts the jump; or start on another branch (q0=)."
    )
    raise ValueError(
        f"{where(k)}: joint {j + 1} jumps by {jump[j]:.3g} {unit} from sample {k - 1} "
        f"(more than max_step = {max_step:g}): {passes}. {advice}"
    )


def _singularity_name(robot, moving):
    """Words for the singularity whose null motion moves these joints (1-based)."""
    if robot.n == 6 and set(moving) <= {4, 5, 6}:
        return "the wrist singularity (axes 4 and 6 aligned, theta5 = 0)"
    if set(moving) <= {2, 3} or (robot.n < 6 and set(moving) <= {1, 2}):
        return "an elbow singularity (the arm stretched or folded)"
    if 1 in moving:
        return "a shoulder singularity (the wrist point near axis 1)"
    return "a singular pose"


def _joint_rates(robot, path, Q, flagged):
    """Joint velocities and accelerations from the time law and the Jacobian.

    With the path :math:`x(s)` and the time law :math:`s(t)`:
    :math:`\\dot q = q'(s)\\,\\dot s`, :math:`\\ddot q = q''(s)\\,\\dot s^2 + q'(s)\\,\\ddot s`,
    where :math:`J q' = x'(s)` and :math:`J q'' = x''(s) - J'(s)\\, q'` (differentiating
    :math:`\\dot x = J \\dot q`; Siciliano et al. 2009, sec. 3.5 and 3.7). J is the task part of
    the geometric Jacobian (:func:`dhlab.jacobian.task_jacobian`, rows the class controls)
    and :math:`J'(s) q'` its derivative along :math:`q'` (a central difference of J, step
    1e-6). At rest (:math:`\\dot s = \\ddot s = 0`) both are exactly 0. Where the task
    Jacobian is rank deficient (a singular sample, or joints the task leaves free) the rates
    of those samples come from central differences of the IK samples instead.
    """
    from .jacobian import TASK_ROWS, task_jacobian

    N, n = Q.shape
    geo = robot.geometry
    rows = list(TASK_ROWS.get(geo.controls, TASK_ROWS["pose"]))
    if path.R is None:
        rows = [r for r in rows if r < 3]
    reduced = rows != list(TASK_ROWS["pose"])
    Rb = np.asarray(robot.base, dtype=float)[:3, :3].T if reduced else np.eye(3)
    w = np.zeros(3) if path.w is None else path.w
    X1 = np.concatenate([path.dP @ Rb.T, np.broadcast_to(Rb @ w, (N, 3))], axis=1)[:, rows]
    X2 = np.concatenate([path.ddP @ Rb.T, np.zeros((N, 3))], axis=1)[:, rows]
    J = task_jacobian(robot, Q, rows)
    Qd = np.empty_like(Q)
    Qdd = np.empty_like(Q)
    fallback = flagged.copy()
    h = 1e-6
    for k in range(N):
        if fallback[k]:
            continue
        U, sv, Vt = np.linalg.svd(J[k], full_matrices=False)
        if sv.size < n or sv[-1] < 1e-9 * max(sv[0], 1.0):
            fallback[k] = True
            continue

        def solve(b, U=U, sv=sv, Vt=Vt):  # the least-squares solution
            return Vt.T @ ((U.T @ b) / sv)

        d1 = solve(X1[k])
        Jp = task_jacobian(robot, Q[k] + h * d1, rows)
        Jm = task_jacobian(robot, Q[k] - h * d1, rows)
        d2 = solve(X2[k] - (Jp - Jm) @ d1 / (2 * h))
        Qd[k] = d1 * path.sd[k]
        Qdd[k] = d2 * path.sd[k] ** 2 + d1 * path.sdd[k]
    if fallback.any():
        Gd = np.gradient(Q, path.t, axis=0)
        Gdd = np.gradient(Gd, path.t, axis=0)
        Qd[fallback], Qdd[fallback] = Gd[fallback], Gdd[fallback]
        rest = fallback & (path.sd == 0.0)  # at rest: qd = q' * 0; qdd = q' sdd (0 for the quintic)
        Qd[rest] = 0.0
        Qdd[rest & (path.sdd == 0.0)] = 0.0
    return Qd, Qdd


def _path_law(duration, dt, profile, vmax=None, amax=None):
    """Times and the time law s(t) from 0 to 1 with its derivatives: (t, s, sd, sdd)."""
    t = _times(float(duration), dt)
    s, sd, sdd = time_law(profile, float(duration), t, vmax=vmax, amax=amax, q0=[0.0], q1=[1.0])
    return t, s[:, 0], sd[:, 0], sdd[:, 0]


def _slerp_rate(R0, R1):
    """World angular velocity per unit s of :func:`slerp` from R0 to R1: :math:`R_0\\,a\\,\\vartheta`."""
    axis, angle = axis_angle_from_matrix(np.asarray(R0, float).T @ np.asarray(R1, float))
    return np.asarray(R0, float) @ (axis * angle)


def line(robot, start, end, duration, profile="quintic", dt=0.01, q0=None, max_step=0.2):
    """A straight line from start to end, orientation by :func:`slerp`, solved by IK.

    :math:`p(s) = p_0 + s\\,(p_1 - p_0)` with the time law s(t) from 0 to 1 given by
    ``profile`` (Siciliano et al. 2009 sec. 4.3.1).

    Parameters
    ----------
    robot : dhlab.Robot
    start, end : array-like, shape (4, 4) poses, or (3,) positions (position-only IK)
    duration : float (s)
    profile : ``"quintic"``, ``"cubic"`` or ``"trapezoid"``
    q0 : array-like (n,), optional
        The IK branch to start from (the first sample takes the solution nearest q0).
    max_step : float
        The largest joint change between two samples (rad or m) before the path counts as
        passing a singularity or switching branch. Near a singularity a joint may swing fast
        (Siciliano et al. 2009, sec. 3.3); raise ``max_step`` to accept that.

    Each sample k is solved with ``robot.ik(T_k, near=q_{k-1})`` and its ``.best``. A sample
    at a singular pose is accepted when it is continuous with its neighbours: IK returns the
    member of the free family nearest the previous sample, and a path that starts at a
    singular pose (e.g. the Puma's ``qs``, the UR's ``home``) without ``q0`` takes the start
    member that leads into the first regular sample. A sample with no solution (out of reach,
    joint limits), or a joint jump over ``max_step``, raises a ValueError naming the joint,
    the sample, the singularity it passes and the ``max_step=`` to raise.

    Velocities and accelerations come from the time law and the Jacobian (see
    :func:`_joint_rates`), not from differences of the samples: a quintic path starts and
    ends with exactly zero joint velocity and acceleration.

    Examples
    --------
    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> traj = line(arm, [1.5, 0, 0], [1.2, 0.5, 0], duration=1.0, dt=0.1, q0=[0.5, -1])
    >>> len(traj), np.round(traj.poses[[0, -1], :2, 3], 9).tolist()
    (11, [[1.5, 0.0], [1.2, 0.5]])
    """
    T0, p0 = _as_target(robot, start, "start")
    T1, p1 = _as_target(robot, end, "end")
    if (T0 is None) != (T1 is None):
        raise ValueError("give start and end both as 4x4 poses or both as xyz positions")
    t, s, sd, sdd = _path_law(duration, dt, profile)
    P = p0 + s[:, None] * (p1 - p0)
    R = None if T0 is None else slerp(T0[:3, :3], T1[:3, :3], s)
    w = None if T0 is None else _slerp_rate(T0[:3, :3], T1[:3, :3])
    dP = np.broadcast_to(p1 - p0, P.shape)
    path = _Path(t, s, sd, sdd, P, dP, np.zeros_like(P), R, w)
    return _cartesian(robot, path, q0, max_step, "line")


def arc(robot, start, end, center, duration, profile="quintic", dt=0.01, q0=None, max_step=0.2, axis=None):
    """A circular arc about ``center`` from start to end, orientation by slerp, solved by IK.

    :math:`p(s) = c + R_{\\text{arc}} [\\rho \\cos(s\\varphi), \\rho \\sin(s\\varphi), 0]^T`,
    with radius :math:`\\rho` and swept angle :math:`\\varphi` (Siciliano et al. 2009 sec.
    4.3.1). The arc is the shorter one in the plane of start, end and
    center; for a half circle (start, center, end in a line) give the plane's normal ``axis``
    (the arc turns positively about it). Other arguments as in :func:`line`.

    Examples
    --------
    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> traj = arc(arm, [1.5, 0, 0], [0, 1.5, 0], [0, 0, 0], duration=1.0, dt=0.05, q0=[-0.7, 1.4])
    >>> bool(np.allclose(np.linalg.norm(traj.poses[:, :2, 3], axis=1), 1.5))
    True
    """
    T0, p0 = _as_target(robot, start, "start")
    T1, p1 = _as_target(robot, end, "end")
    if (T0 is None) != (T1 is None):
        raise ValueError("give start and end both as 4x4 poses or both as xyz positions")
    c = np.asarray(center, dtype=float).reshape(3)
    u0, u1 = p0 - c, p1 - c
    rho, rho1 = float(np.linalg.norm(u0)), float(np.linalg.norm(u1))
    if rho < 1e-9:
        raise ValueError("the start point is the center: an arc needs a radius")
    if abs(rho - rho1) > 1e-6 * max(rho, 1.0):
        raise ValueError(f"start and end must be equally far from the center: radii {rho:.6g} and {rho1:.6g} m")
    x = u0 / rho
    if axis is not None:
        z = np.asarray(axis, dtype=float).reshape(3)
        z = z - np.dot(z, x) * x
        if np.linalg.norm(z) < 1e-9:
            raise ValueError("axis must not be parallel to center -> start")
        z /= np.linalg.norm(z)
    else:
        z = np.cross(u0, u1)
        if np.linalg.norm(z) < 1e-9 * rho * rho:
            raise ValueError(
                "start, center and end are on one line (a half circle or no arc): "
                "give the normal of the arc's plane as axis="
            )
        z /= np.linalg.norm(z)
    y = np.cross(z, x)
    phi = math.atan2(float(np.dot(u1, y)), float(np.dot(u1, x)))
    if phi <= 0:
        phi += 2 * math.pi
    t, s, sd, sdd = _path_law(duration, dt, profile)
    cs, sn = np.cos(s * phi)[:, None], np.sin(s * phi)[:, None]
    P = c + rho * (cs * x + sn * y)
    dP = rho * phi * (-sn * x + cs * y)
    ddP = -rho * phi * phi * (cs * x + sn * y)
    R = None if T0 is None else slerp(T0[:3, :3], T1[:3, :3], s)
    w = None if T0 is None else _slerp_rate(T0[:3, :3], T1[:3, :3])
    return _cartesian(robot, _Path(t, s, sd, sdd, P, dP, ddP, R, w), q0, max_step, "arc")

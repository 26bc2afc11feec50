"""Static matplotlib pictures: the robot with its DH frames, its workspace, a path.

Every function returns its axes (or figure) and saves a PNG when ``path`` is given.
matplotlib is imported here, never by ``import dhlab``.

>>> import dhlab, dhlab.viz
>>> robot = dhlab.load_robot("planar_2r")
>>> ax = dhlab.viz.plot_robot(robot, robot.configurations["q2"])
>>> ax.get_xlabel()
'x (m)'
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ._geometry import box_along, cylinder_along, joint_frames, robot_scale, skeleton

__all__ = ["plot_robot", "plot_workspace", "plot_path"]

log = logging.getLogger(__name__)

AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")  # x red, y green, z blue (RGB triads)
LINK_COLOR = "#555555"
JOINT_COLORS = {"R": "#f2a541", "P": "#7b9acc"}  # revolute cylinders, prismatic boxes


def _pyplot():
    import matplotlib.pyplot as plt

    return plt


def _new_axes3d(ax, figsize=(6.4, 6.0)):
    if ax is not None:
        if getattr(ax, "name", "") != "3d":
            raise ValueError("ax must be a 3D axes: fig.add_subplot(projection='3d')")
        return ax
    fig = _pyplot().figure(figsize=figsize)
    return fig.add_subplot(projection="3d")


def _set_equal(ax, points, margin=0.08):
    """Equal scale on x, y and z: a cube around all points (matplotlib 3D has no 'equal' data limits)."""
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    P = P[np.all(np.isfinite(P), axis=1)]
    lo, hi = P.min(axis=0), P.max(axis=0)
    centre = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2 * (1 + margin), 1e-3)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")


def _save(fig, path):
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=120, bbox_inches="tight")
        log.info("saved %s", path)


def _triad_scales(origins, tol):
    """Length factor of each triad: frames sharing an origin are drawn 1, 1.45, 1.9, ... long,
    so their labels do not sit on top of each other (as textbook figures draw them)."""
    scales = np.ones(len(origins))
    for i in range(len(origins)):
        same = np.linalg.norm(origins[:i] - origins[i], axis=1) < tol
        scales[i] = 1.0 + 0.45 * int(np.count_nonzero(same))
    return scales


def draw_triad(ax, T, length, label=None, linewidth=1.8, fontsize=9):
    """Draw frame T as red/green/blue arrows x, y, z of the given length, labelled x_label etc."""
    T = np.asarray(T, dtype=float)
    o = T[:3, 3]
    tips = []
    for k, (name, color) in enumerate(zip("xyz", AXIS_COLORS)):
        tip = o + length * T[:3, k]
        ax.plot(*np.c_[o, tip], color=color, linewidth=linewidth, solid_capstyle="round", zorder=3)
        tips.append(tip)
        if label is not None:
            at = o + 1.12 * length * T[:3, k]
            ax.text(*at, f"${name}_{{{label}}}$", color=color, fontsize=fontsize, ha="center", va="center",
                    zorder=4)
    return np.array(tips)


def plot_robot(robot, q, ax=None, frames=True, labels=True, path=None, title=None):
    """Draw the robot at q: links, joints along their axes and every DH frame.

    Links are segments through the frame origins and the link "elbows" (see
    :func:`dhlab.viz._geometry.skeleton`); revolute joints are cylinders and prismatic
    joints boxes along the joint axis (:math:`z_{i-1}` in standard DH, Spong et al. 2020
    sec. 3.2; :math:`z_i` in modified DH, Craig 2005 sec. 3.4); frame i is an RGB triad
    labelled :math:`x_i, y_i, z_i`. Frames that share an origin are drawn with longer
    triads so that their labels stay readable. The axes have equal scale.

    Parameters
    ----------
    robot : Robot
    q : array-like, shape (n,)
        Joint values in radians (revolute) and metres (prismatic).
    ax : matplotlib 3D axes, optional
    frames : bool
        Draw the DH frames 0..n (and the tool frame when the robot has a tool).
    labels : bool
        Label the frame axes.
    path : str or Path, optional
        Save the figure as a PNG there.
    title : str, optional (default: robot name and q)

    Returns
    -------
    ax : matplotlib 3D axes
    """
    q = robot.check_q(q, "q")
    if q.ndim != 1:
        raise ValueError(f"plot_robot draws one configuration, q of shape ({robot.n},); got {q.shape}")
    ax = _new_axes3d(ax)
    ax.computed_zorder = False  # frames and labels always on top of the joint bodies
    F = robot.frames(q)
    L = robot_scale(robot)
    pts = skeleton(robot, F, q)
    drawn = [pts]

    ax.plot(*pts.T, color=LINK_COLOR, linewidth=4, solid_capstyle="round", zorder=1)
    ax.scatter(*pts[0], color="black", s=30, marker="s")  # the base

    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    radius, half_len = 0.022 * L, 0.045 * L
    for i, (J, kind) in enumerate(zip(joint_frames(robot, F), robot.joint_types)):
        o, z = J[:3, 3], J[:3, 2]
        if kind == "R":
            quads = cylinder_along(o - half_len * z, o + half_len * z, radius)
        else:
            quads = box_along(J, (0.8 * radius, 0.8 * radius, 1.3 * half_len))
        ax.add_collection3d(Poly3DCollection(quads, facecolor=JOINT_COLORS[kind], edgecolor="none",
                                             alpha=0.55, zorder=2))
        drawn.append(quads.reshape(-1, 3))

    if frames:
        T_all = list(F)
        names = [str(i) for i in range(robot.n + 1)]
        if not np.allclose(robot.tool, np.eye(4)):
            T_all.append(F[-1] @ robot.tool)
            names.append("t")
        T_all = np.array(T_all)
        scales = _triad_scales(T_all[:, :3, 3], 1e-6 * L)
        for T, name, s in zip(T_all, names, scales):
            drawn.append(draw_triad(ax, T, 0.09 * L * s, name if labels else None))

    _set_equal(ax, np.concatenate(drawn))
    deg = np.where(robot.is_prismatic, q, np.degrees(q))
    units = ["m" if p else "°" for p in robot.is_prismatic]
    ax.set_title(title if title is not None else
                 f"{robot.name}: q = (" + ", ".join(f"{v:.3g}{u}" for v, u in zip(deg, units)) + ")",
                 fontsize=10)
    _save(ax.figure, path)
    return ax


def workspace_points(robot, samples=20000, rng=0):
    """End-effector positions of ``samples`` random joint vectors inside the limits, shape (samples, 3).

    Batch FK (:meth:`Robot.fk` on shape (N, n)); q is uniform in each joint's limits.
    """
    rng = np.random.default_rng(rng)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    Q = lo + (hi - lo) * rng.random((int(samples), robot.n))
    return robot.fk(Q)[:, :3, 3]


def plot_workspace(robot, samples=20000, rng=0, path=None, slab=0.02):
    """The reachable workspace: a point cloud of random reachable positions and one section.

    The section is the plane :math:`y = 0` through the base (points with
    :math:`|y| < \\text{slab} \\cdot L`), or the plane of the robot when it is planar.

    Parameters
    ----------
    robot : Robot
    samples : int
        Number of random joint vectors (uniform within the limits; seeded by ``rng``).
    rng : int or numpy.random.Generator
    path : str or Path, optional
        Save the figure as a PNG there.
    slab : float
        Half thickness of the section, as a fraction of the robot's reach L.

    Returns
    -------
    fig : matplotlib Figure with the 3D cloud and the 2D section.
    """
    if int(samples) < 1:
        raise ValueError(f"samples must be a positive number of joint vectors; got {samples}")
    P = workspace_points(robot, samples, rng)
    L = robot_scale(robot)
    plt = _pyplot()
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.scatter(*P.T, c=P[:, 2], cmap="viridis", s=1.5, alpha=0.5, linewidths=0)
    base = robot.base[:3, 3]
    ax.scatter(*base, color="black", s=30, marker="s")
    _set_equal(ax, np.vstack([P, base]))
    ax.set_title(f"{robot.name}: {len(P)} reachable positions", fontsize=10)

    ax2 = fig.add_subplot(1, 2, 2)
    planar = np.ptp(P[:, 2]) < 1e-6 * L
    if planar:
        sec, (i, j), name = P, (0, 1), f"plane z = {P[0, 2]:.3g} m (planar robot)"
    else:
        sec = P[np.abs(P[:, 1] - base[1]) < slab * L]
        (i, j), name = (0, 2), f"section |y| < {slab * L:.3g} m"
    ax2.scatter(sec[:, i], sec[:, j], s=2, color="#1f77b4", alpha=0.6, linewidths=0)
    ax2.scatter(base[i], base[j], color="black", s=30, marker="s", label="base")
    ax2.set_aspect("equal")
    ax2.set_xlabel("xyz"[i] + " (m)")
    ax2.set_ylabel("xyz"[j] + " (m)")
    ax2.set_title(f"{name}: {len(sec)} points", fontsize=10)
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    _save(fig, path)
    return fig


def plot_path(points_or_poses, ax=None, path=None, robot=None, q=None, title=None):
    """Draw an end-effector path in 3D, with its start and end marked.

    Parameters
    ----------
    points_or_poses : array-like, shape (N, 3) positions or (N, 4, 4) poses
        With poses, a few triads along the path show the orientation.
    ax : matplotlib 3D axes, optional
    path : str or Path, optional
        Save the figure as a PNG there.
    robot, q : Robot and array-like (n,), optional
        Also draw the robot at q (with :func:`plot_robot`, without frame labels).

    Returns
    -------
    ax : matplotlib 3D axes
    """
    X = np.asarray(points_or_poses, dtype=float)
    if X.ndim == 3 and X.shape[1:] == (4, 4):
        poses, P = X, X[:, :3, 3]
    elif X.ndim == 2 and X.shape[1] == 3:
        poses, P = None, X
    else:
        raise ValueError("plot_path takes positions of shape (N, 3) or poses of shape (N, 4, 4); "
                         f"got shape {X.shape}")
    if len(P) == 0:
        raise ValueError("plot_path needs at least one point; got an empty path")
    ax = _new_axes3d(ax)
    drawn = [P]
    if robot is not None and q is not None:
        plot_robot(robot, q, ax=ax, labels=False, title="")
        drawn.append(np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]).T)
    ax.plot(*P.T, color="#9467bd", linewidth=2, label="path")
    ax.scatter(*P[0], color="#2ca02c", s=50, marker="o", label="start", depthshade=False)
    ax.scatter(*P[-1], color="#d62728", s=60, marker="X", label="end", depthshade=False)
    if poses is not None:
        extent = max(float(np.max(np.ptp(P, axis=0))), 1e-3)
        for T in poses[np.linspace(0, len(poses) - 1, min(len(poses), 6)).round().astype(int)]:
            drawn.append(draw_triad(ax, T, 0.08 * extent, None, linewidth=1.2))
    _set_equal(ax, np.concatenate(drawn))
    ax.legend(loc="upper left", fontsize=8)
    if title is not None:
        ax.set_title(title, fontsize=10)
    _save(ax.figure, path)
    return ax

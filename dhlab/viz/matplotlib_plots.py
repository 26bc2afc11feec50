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

__all__ = [
    "plot_robot",
    "plot_solutions",
    "share_limits",
    "plot_workspace",
    "plot_path",
    "draw_triad",
    "place_labels",
    "label_anchor",
    "merge_labels",
    "has_wrist",
    "vertical_axes",
    "uncut_annulus",
]

log = logging.getLogger(__name__)

AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")  # x red, y green, z blue (RGB triads)
LINK_COLOR = "#555555"
JOINT_COLORS = {"R": "#f2a541", "P": "#7b9acc"}  # revolute cylinders, prismatic boxes
FIN_COLOR = "#8c564b"  # the zero-length wrist links
TOOL_COLOR = "#222222"  # the gripper
POINT_COLORS = ("#e377c2", "#17becf", "#bcbd22", "#9467bd")
LABEL_ZORDER = 5
FRAME_LENGTH = 0.09  # frame arrows, as a fraction of the robot's size (robot_scale)
POINT_ZORDER = 10  # above links (1), joints (2), fins and gripper (2.5), triads (3) and labels (5)
VIEWS = ("3d", "top")
PANEL_ZOOM = 1.15  # 3D panels of plot_solutions: the cube fills more of its panel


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


def _new_axes2d(ax, figsize=(5.6, 5.0)):
    if ax is not None:
        if getattr(ax, "name", "") == "3d":
            raise ValueError("view='top' draws on 2-D axes: pass fig.add_subplot() without projection='3d'")
        return ax
    fig = _pyplot().figure(figsize=figsize)
    return fig.add_subplot()


TICKS_3D = 5  # at most this many intervals per 3D axis: tick labels of a foreshortened axis stay apart


def _set_equal(ax, points, margin=0.08):
    """Equal scale on x, y and z: a cube around all points (matplotlib 3D has no 'equal' data limits),
    with few ticks (``TICKS_3D``)."""
    from matplotlib.ticker import MaxNLocator

    P = np.asarray(points, dtype=float).reshape(-1, 3)
    P = P[np.all(np.isfinite(P), axis=1)]
    lo, hi = P.min(axis=0), P.max(axis=0)
    centre = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2 * (1 + margin), 1e-3)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(nbins=TICKS_3D, steps=[1, 2, 2.5, 5, 10]))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")


def _save(fig, path):
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=120, bbox_inches="tight")
        log.info("saved %s", path)


def draw_triad(ax, T, length, label=None, linewidth=1.8, fontsize=9):
    """Draw frame T as red/green/blue arrows x, y, z of the given length, labelled x_label etc.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> ax = plt.figure().add_subplot(projection="3d")
    >>> _ = draw_triad(ax, np.eye(4), 0.1, label="0")
    >>> len(ax.lines), [t.get_text() for t in ax.texts]
    (3, ['$x_{0}$', '$y_{0}$', '$z_{0}$'])
    >>> plt.close("all")
    """
    T = np.asarray(T, dtype=float)
    o = T[:3, 3]
    tips = []
    for k, (name, color) in enumerate(zip("xyz", AXIS_COLORS)):
        tip = o + length * T[:3, k]
        ax.plot(*np.c_[o, tip], color=color, linewidth=linewidth, solid_capstyle="round", zorder=3)
        tips.append(tip)
        if label is not None:
            at = o + 1.12 * length * T[:3, k]
            ax.text(*at, f"${name}_{{{label}}}$", color=color, fontsize=fontsize, ha="center", va="center", zorder=4)
    return np.array(tips)


# ------------------------------------------------------------------ labels that do not overlap
LABEL_GAP = 3.0  # pixels between an arrow's tip (or a frame's origin) and its label
OBSTACLE_COST = 40.0  # cost (px²) of one arrow point under a label; a label on a label costs its overlap area


def _overlap(a, b, pad):
    """Area of the overlap of two display boxes (x0, y0, x1, y1), each grown by ``pad`` pixels."""
    w = min(a[2], b[2]) - max(a[0], b[0]) + 2 * pad
    h = min(a[3], b[3]) - max(a[1], b[1]) + 2 * pad
    return w * h if w > 0 and h > 0 else 0.0


def _covered(box, points, pad):
    """How many of the points (k, 2) lie inside the display box grown by ``pad`` pixels."""
    if len(points) == 0:
        return 0
    x, y = points[:, 0], points[:, 1]
    return int(np.count_nonzero((x > box[0] - pad) & (x < box[2] + pad) & (y > box[1] - pad) & (y < box[3] + pad)))


def place_labels(boxes, pad=1.0, rings=8, spokes=12, obstacles=None):
    """Offsets (pixels) that move each box off the boxes placed before it and off the obstacles.

    A greedy placement: box k stays where it is if it overlaps none of boxes 0..k-1 as
    placed and covers no obstacle point; otherwise it tries offsets on rings of growing radius
    (a fraction of its height) around its anchor and takes the first free one (the cheapest
    one if none is free: overlap area plus ``OBSTACLE_COST`` per covered point).

    Parameters
    ----------
    boxes : array-like, shape (m, 4)
        Display boxes ``(x0, y0, x1, y1)`` of the labels at their anchors.
    obstacles : array-like, shape (k, 2), optional
        Display points no label should cover (points along the frame arrows).

    Returns
    -------
    offsets : ndarray, shape (m, 2)

    >>> place_labels([[0, 0, 10, 10], [2, 2, 12, 12]]).round(1).tolist()
    [[0.0, 0.0], [12.0, 0.0]]
    >>> place_labels([[0, 0, 10, 10]], obstacles=[[5, 5]]).round(1).tolist()  # off the arrow point
    [[12.0, 0.0]]
    """
    B = np.asarray(boxes, dtype=float).reshape(-1, 4)
    obs = np.zeros((0, 2)) if obstacles is None else np.asarray(obstacles, dtype=float).reshape(-1, 2)
    offsets = np.zeros((len(B), 2))
    placed = []
    for k, box in enumerate(B):
        step = max(box[3] - box[1], 1.0)
        tries = [(0.0, 0.0)] + [
            (r * step * np.cos(t), r * step * np.sin(t))
            for r in np.arange(1, rings + 1) * 1.2
            for t in np.linspace(0, 2 * np.pi, spokes, endpoint=False)
        ]
        best, best_cost = tries[0], np.inf
        for dx, dy in tries:
            moved = box + [dx, dy, dx, dy]
            cost = sum(_overlap(moved, other, pad) for other in placed) + OBSTACLE_COST * _covered(moved, obs, pad)
            if cost < best_cost:
                best, best_cost = (dx, dy), cost
            if cost == 0:
                break
        offsets[k] = best
        placed.append(box + [best[0], best[1], best[0], best[1]])
    return offsets


def label_anchor(origin, tip, others, size, gap=LABEL_GAP):
    """Display point (pixels) of the centre of an axis label: just beyond the arrow's tip, along the
    arrow as seen on the screen.

    An arrow seen nearly end-on (shorter on the screen than the label) gives no direction; its
    label then goes to the side opposite the frame's other arrows (``others``, their tips), clear
    of the origin, where the frame leaves room.

    Parameters
    ----------
    origin, tip : array-like (2,)
        The frame's origin and the arrow's tip, in pixels.
    others : array-like (k, 2)
        Tips of the frame's other arrows, in pixels.
    size : (width, height)
        The label's size in pixels.

    >>> label_anchor([0, 0], [30, 0], [[0, 30]], (10, 10)).tolist()  # beyond the tip along +x
    [38.0, 0.0]
    >>> label_anchor([0, 0], [1, 0], [[0, 30], [30, 0]], (10, 10)).round(1).tolist()  # end-on: away from the others
    [-7.1, -7.1]
    """
    o, t = np.asarray(origin, dtype=float), np.asarray(tip, dtype=float)
    w, h = size
    d = t - o
    r = float(np.hypot(*d))
    if r >= max(w, h):
        u, base = d / r, t
    else:
        away = (
            -sum(
                (np.asarray(p, dtype=float) - o) / max(np.hypot(*(np.asarray(p, dtype=float) - o)), 1e-9)
                for p in others
            )
            if len(others)
            else np.zeros(2)
        )
        n = float(np.hypot(*away))
        u = away / n if n > 1e-6 else np.array([1.0, 1.0]) / np.sqrt(2)
        base = o
    reach = 0.5 * (w * abs(u[0]) + h * abs(u[1])) + gap  # centre to box edge along u, plus the gap
    return base + reach * u


def _label_layout_artist():
    """A matplotlib Artist that places its labels in display space at every draw (so the labels
    stay apart after ``view_init``, a resize or a save at another dpi). Created lazily, since
    matplotlib is imported only when a picture is drawn."""
    from matplotlib.artist import Artist
    from matplotlib.transforms import IdentityTransform

    class LabelLayout(Artist):
        def __init__(self, ax, three_d):
            super().__init__()
            self.ax, self.three_d, self.items, self.arrows = ax, three_d, [], []
            self.set_zorder(LABEL_ZORDER - 0.5)  # drawn (placing the labels) just before them

        def add_arrow(self, origin, tip, start=0.15):
            """A segment (3-D points) that no label should cover, from ``start`` (a fraction: an
            arrow's own origin is where the labels of end-on arrows go) to its end."""
            self.arrows.append((np.array([origin, tip], dtype=float), start))

        def add(self, origin, tip, others, text, color, fontsize):
            """The label of the arrow origin -> tip (3-D points); ``others`` are the tips of the
            frame's other arrows (where the label should not go when the arrow is seen end-on)."""
            make = self.ax.text2D if self.three_d else self.ax.text
            t = make(
                0.0,
                0.0,
                text,
                color=color,
                fontsize=fontsize,
                ha="center",
                va="center",
                transform=IdentityTransform(),
                zorder=LABEL_ZORDER,
            )
            t.set_in_layout(False)  # placed at draw time: tight_layout must not see the (0, 0) start
            points = np.vstack([origin, tip, np.asarray(others, dtype=float).reshape(-1, 3)])
            self.items.append((points, t))
            return t

        def to_display(self, P):
            P = np.asarray(P, dtype=float).reshape(-1, 3)
            if self.three_d:
                from mpl_toolkits.mplot3d import proj3d

                M = self.ax.M if getattr(self.ax, "M", None) is not None else self.ax.get_proj()
                x, y, _ = proj3d.proj_transform(P[:, 0], P[:, 1], P[:, 2], M)
                P2 = np.c_[x, y]
            else:
                P2 = P[:, :2]
            return self.ax.transData.transform(P2)

        def draw(self, renderer):
            if not self.items:
                return
            anchors, boxes = [], []
            for points, t in self.items:
                D = self.to_display(points)
                t.set_position(D[0])
                e = t.get_window_extent(renderer)
                at = label_anchor(D[0], D[1], D[2:], (e.width, e.height))
                anchors.append(at)
                boxes.append([at[0] - e.width / 2, at[1] - e.height / 2, at[0] + e.width / 2, at[1] + e.height / 2])
            obstacles = [
                self.to_display(a[0] + np.linspace(start, 1.0, 8)[:, None] * (a[1] - a[0])) for a, start in self.arrows
            ]
            obstacles = np.concatenate(obstacles) if obstacles else None
            for (_, t), p, d in zip(self.items, anchors, place_labels(boxes, obstacles=obstacles)):
                t.set_position(p + d)

    return LabelLayout


# ------------------------------------------------------------------------ drawing in 3D or top
class _Pen:
    """Draws 3-D geometry on a 3D axes (view "3d") or its x-y projection on a 2-D axes (view "top").

    Keeps every point drawn, so the limits can be fitted to the picture afterwards.
    """

    def __init__(self, ax, view):
        self.ax, self.top, self.drawn = ax, view == "top", []
        self.layout = _label_layout_artist()(ax, three_d=not self.top)
        ax.add_artist(self.layout)

    def flat(self, P):
        P = np.asarray(P, dtype=float).reshape(-1, 3)
        return P[:, :2] if self.top else P

    def line(self, P, **kw):
        P = np.asarray(P, dtype=float).reshape(-1, 3)
        self.drawn.append(P)
        return self.ax.plot(*self.flat(P).T, **kw)[0]

    def scatter(self, P, **kw):
        P = np.asarray(P, dtype=float).reshape(-1, 3)
        self.drawn.append(P)
        if self.top:
            kw.pop("depthshade", None)
        return self.ax.scatter(*self.flat(P).T, **kw)

    def polys(self, quads, color, zorder):
        quads = np.asarray(quads, dtype=float)
        self.drawn.append(quads.reshape(-1, 3))
        if self.top:
            from matplotlib.collections import PolyCollection

            c = PolyCollection(quads[..., :2], facecolor=color, edgecolor="none", alpha=0.55, zorder=zorder)
            self.ax.add_collection(c)
        else:
            from mpl_toolkits.mplot3d.art3d import Poly3DCollection

            c = Poly3DCollection(quads, facecolor=color, edgecolor="none", alpha=0.55, zorder=zorder)
            self.ax.add_collection3d(c)
        return c

    def disc(self, centre, radius, color, zorder):
        """A joint seen along its axis (top view): a disc in the x-y plane."""
        from matplotlib.patches import Circle

        self.ax.add_patch(
            Circle(
                tuple(np.asarray(centre, dtype=float)[:2]),
                radius,
                facecolor=color,
                edgecolor="none",
                alpha=0.55,
                zorder=zorder,
            )
        )

    def finish(self, limits=None):
        if limits is not None:
            box = np.array(limits, dtype=float).T  # corners (2, 2 or 3)
            if box.shape[1] == 2:
                box = np.c_[box, np.zeros(2)]
            _set_equal_top(self.ax, box, margin=0.0) if self.top else _set_equal(self.ax, box, margin=0.0)
        elif self.top:
            _set_equal_top(self.ax, np.concatenate(self.drawn))
        else:
            _set_equal(self.ax, np.concatenate(self.drawn))


def _set_equal_top(ax, points, margin=0.08):
    """Equal scale on a 2-D top view: the x-y box of all points plus a margin, few ticks."""
    from matplotlib.ticker import MaxNLocator

    P = np.asarray(points, dtype=float).reshape(-1, 3)[:, :2]
    P = P[np.all(np.isfinite(P), axis=1)]
    lo, hi = P.min(axis=0), P.max(axis=0)
    pad = max(float(np.max(hi - lo)) * margin / 2, 1e-3)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal", adjustable="box")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
    ax.tick_params(labelsize=8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.25)


def share_limits(axes):
    """Give every axes the same limits: the smallest cube (3D) or square (top view) that holds
    what each of them shows, so that side-by-side panels compare at one scale.

    >>> import dhlab, matplotlib.pyplot as plt
    >>> arm = dhlab.load_robot("planar_2r")
    >>> fig, (a, b) = plt.subplots(1, 2)
    >>> _ = plot_robot(arm, [0, 0], ax=a, view="top"); _ = plot_robot(arm, [1.5, 1], ax=b, view="top")
    >>> share_limits([a, b]); a.get_xlim() == b.get_xlim()
    True
    """
    axes = list(axes)
    if not axes:
        return
    three_d = [getattr(ax, "name", "") == "3d" for ax in axes]
    if any(three_d) and not all(three_d):
        raise ValueError("share_limits takes axes of one kind: all 3D or all 2-D (view='top')")
    getters = ("get_xlim", "get_ylim", "get_zlim") if all(three_d) else ("get_xlim", "get_ylim")
    lim = np.array([[getattr(ax, g)() for g in getters] for ax in axes])  # (k, dims, 2)
    box = np.c_[lim[:, :, 0].min(axis=0), lim[:, :, 1].max(axis=0)].T  # (2, dims)
    if box.shape[1] == 2:
        box = np.c_[box, np.zeros(2)]
    for ax in axes:
        (_set_equal if all(three_d) else _set_equal_top)(ax, box, margin=0.0)


def _frame_names(robot, with_tool):
    names = [str(i) for i in range(robot.n + 1)]
    return names + ["t"] if with_tool else names


def _chosen_frames(robot, frames, with_tool):
    """Indices of the frames to draw: ``True`` all, ``False``/``None`` none, or a list of 0..n
    (and ``"t"`` or n + 1 for the tool frame)."""
    count = robot.n + 1 + int(with_tool)
    if frames is True:
        return list(range(count))
    if frames is False or frames is None:
        return []
    chosen = []
    for f in np.atleast_1d(np.asarray(frames, dtype=object)).tolist():
        k = count - 1 if f in ("t", "tool") and with_tool else f
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 0 <= k < count:
            top = f"{robot.n}" + (" or 't' (the tool)" if with_tool else "")
            raise ValueError(
                f"frames: {f!r} is not a frame of {robot.name}; give True, False or a list "
                f"of frame numbers 0..{top}, e.g. frames=[0, {robot.n}]"
            )
        chosen.append(int(k))
    return sorted(set(chosen))


def has_wrist(robot):
    """True when the robot orients its tool with a last revolute joint and has at least 4 joints
    (SCARA, 5R/6R arms): then :func:`plot_robot` draws a gripper by default.

    Examples
    --------
    >>> import dhlab
    >>> has_wrist(dhlab.load_robot("planar_2r")), has_wrist(dhlab.load_robot("puma560"))
    (False, True)
    """
    return robot.n >= 4 and robot.joint_types[-1] == "R"


def _gripper(T, size):
    """Polylines of a parallel gripper at frame T: palm along z (approach), jaws apart along y
    (the sliding direction; Spong et al. 2020 sec. 3.3 names the hand axes n, s, a = x, y, z)."""
    o, y, z = T[:3, 3], T[:3, 1], T[:3, 2]
    palm = o + 0.45 * size * z
    w = 0.35 * size
    return [
        np.array([o, palm]),
        np.array([palm - w * y, palm + w * y]),
        np.array([palm - w * y, palm - w * y + 0.55 * size * z]),
        np.array([palm + w * y, palm + w * y + 0.55 * size * z]),
    ]


def _zero_links(robot):
    """Indices i of the revolute links i + 1 of zero length (a = d = 0 in their DH row, so
    :math:`o_i = o_{i+1}`): the skeleton alone does not show how they turn."""
    return [i for i in range(robot.n) if not robot.is_prismatic[i] and robot.a[i] == 0 and robot.d[i] == 0]


def _draw_joints(pen, robot, F, L):
    """Revolute joints as cylinders, prismatic joints as boxes along their axes; returns the radius."""
    radius, half_len = 0.022 * L, 0.045 * L
    for J, kind in zip(joint_frames(robot, F), robot.joint_types):
        o, z = J[:3, 3], J[:3, 2]
        if kind == "R":
            pen.polys(cylinder_along(o - half_len * z, o + half_len * z, radius), JOINT_COLORS[kind], 2)
            if pen.top and abs(z[2]) > 0.9:
                pen.disc(o, radius, JOINT_COLORS[kind], 2)
        else:
            pen.polys(box_along(J, (0.8 * radius, 0.8 * radius, 1.3 * half_len)), JOINT_COLORS[kind], 2)
    return radius


def _draw_hand(pen, robot, F, T_tool, L, radius, gripper, with_tool):
    """Fins on the zero-length links (which way the wrist links turn) and the gripper."""
    for i in _zero_links(robot):
        if gripper and i == robot.n - 1:
            continue  # the gripper shows how the last link turns
        o, x = F[i + 1, :3, 3], F[i + 1, :3, 0]
        pen.line([o, o + 4 * radius * x], color=FIN_COLOR, linewidth=6, solid_capstyle="butt", zorder=2.5)
    if gripper:
        size = 0.1 * L
        G = T_tool.copy()
        if with_tool:  # the jaws end at the tool point
            G[:3, 3] -= size * G[:3, 2]
        for seg in _gripper(G, size):
            pen.line(seg, color=TOOL_COLOR, linewidth=2.5, solid_capstyle="round", zorder=2.6)


MERGE_DISTANCE = 0.25  # labels of parallel axes whose origins are closer than this (x arrow length) merge
MERGE_COS = 0.98  # "parallel": the cosine of the angle between the two axes


def merge_labels(origins, directions, names, length, top=False):
    """Group the axes of one name (all x, all y or all z) whose labels would sit on one another.

    Two axes share a label when they are parallel (cosine > ``MERGE_COS``) and their origins are
    closer than ``MERGE_DISTANCE * length`` (in the x-y plane for the top view, where axes above
    one another coincide): coincident frames such as the wrist frames 4, 6 of a Puma get one label
    "$z_{4,6}$" instead of two piled up.

    Returns a list of groups, each a list of indices into ``names`` (first-drawn first).

    >>> merge_labels([[0, 0, 0], [0, 0, 1e-3], [1, 0, 0]], [[0, 0, 1]] * 3, ["0", "1", "2"], 0.1)
    [[0, 1], [2]]
    """
    P = np.asarray(origins, dtype=float).reshape(-1, 3)
    U = np.asarray(directions, dtype=float).reshape(-1, 3)
    flat = P[:, :2] if top else P
    groups = []
    for k in range(len(names)):
        for g in groups:
            j = g[0]
            if U[k] @ U[j] > MERGE_COS and np.linalg.norm(flat[k] - flat[j]) < MERGE_DISTANCE * length:
                g.append(k)
                break
        else:
            groups.append([k])
    return groups


def _draw_frames(pen, T_all, names, chosen, length, labels):
    """RGB triads of the chosen frames; one label per group of (nearly) coinciding axes ("$z_{4,6}$").

    In the top view an axis along the line of sight is a ⊙ (towards the viewer) or a ⊗ (away).
    Each label sits beyond its arrow's tip as seen on the screen (or, for an arrow seen end-on,
    on the side away from the frame's other arrows) and is moved off the other labels and arrows
    at every draw (:func:`label_anchor`, :func:`place_labels`).
    """
    for k in chosen:
        T, o = T_all[k], T_all[k][:3, 3]
        for a, color in enumerate(AXIS_COLORS):
            u = T[:3, a]
            if pen.top and abs(u[2]) > 0.95:
                pen.scatter(o, s=70, facecolors="white", edgecolors=color, linewidths=1.3, zorder=3)
                pen.scatter(
                    o,
                    s=14 if u[2] > 0 else 40,
                    color=color,
                    marker="." if u[2] > 0 else "x",
                    linewidths=1.3,
                    zorder=3.1,
                )
            else:
                pen.line([o, o + length * u], color=color, linewidth=1.8, solid_capstyle="round", zorder=3)
                pen.layout.add_arrow(o, o + length * u)
    if not labels or not chosen:
        return
    for a, (axis, color) in enumerate(zip("xyz", AXIS_COLORS)):
        origins = np.array([T_all[k][:3, 3] for k in chosen])
        U = np.array([T_all[k][:3, a] for k in chosen])
        for g in merge_labels(origins, U, [names[k] for k in chosen], length, top=pen.top):
            T = T_all[chosen[g[0]]]
            o = T[:3, 3]
            others = [o + length * T[:3, b] for b in range(3) if b != a]
            who = ",".join(names[chosen[i]] for i in g)
            pen.layout.add(o, o + length * T[:3, a], others, f"${axis}_{{{who}}}$", color, 9)


def plot_robot(
    robot,
    q,
    ax=None,
    frames=True,
    labels=True,
    path=None,
    title=None,
    *,
    view="3d",
    tool=None,
    points=None,
    limits=None,
    frame_length=None,
    legend="upper left",
):
    """Draw the robot at q: links, joints along their axes, a gripper and the DH frames.

    Links are segments through the frame origins and the link "elbows" (see
    :func:`dhlab.viz._geometry.skeleton`); revolute joints are cylinders and prismatic
    joints boxes along the joint axis (:math:`z_{i-1}` in standard DH, Spong et al. 2020
    sec. 3.2; :math:`z_i` in modified DH, Craig 3rd ed. 2005 sec. 3.4); frame i is an RGB triad
    labelled :math:`x_i, y_i, z_i`. A link of zero length (the middle links of a spherical
    wrist) is drawn as a short fin along its :math:`x_i`, so that the two wrist branches
    (flip / no flip) look different. Labels of axes that coincide are merged
    (:math:`z_{4,6}`); the others are moved apart on the screen at every draw. The axes have
    equal scale.

    Parameters
    ----------
    robot : Robot
    q : array-like, shape (n,)
        Joint values in radians (revolute) and metres (prismatic).
    ax : matplotlib axes, optional
        3D axes (``fig.add_subplot(projection="3d")``) for ``view="3d"``, a 2-D axes for
        ``view="top"``.
    frames : bool or list of int
        Draw all DH frames 0..n (and the tool frame ``"t"`` when the robot has a tool),
        none, or a subset such as ``frames=[0, 6]``.
    labels : bool
        Label the frame axes.
    path : str or Path, optional
        Save the figure as a PNG there.
    title : str, optional (default: robot name and q)
    view : ``"3d"`` or ``"top"``
        ``"top"`` draws the x-y projection seen from above on 2-D axes (planar arms and
        SCARA); axes along the line of sight show as ⊙ (towards you) or ⊗ (away).
    tool : bool, optional
        Draw a gripper at the tool frame (default: when :func:`has_wrist`).
    points : dict of label -> array-like (3,), or array-like (k, 3), optional
        Points to mark (a target, the wrist centre), drawn above everything else.
    limits : array-like, shape (3, 2) or (2, 2), optional
        Axis limits ``[(x0, x1), (y0, y1), (z0, z1)]`` instead of fitting the robot (see
        also :func:`share_limits` and :func:`plot_solutions`).
    frame_length : float, optional
        Length of the frame arrows in metres (default: ``FRAME_LENGTH`` times the robot's size);
        longer arrows carry their labels out of a joint body seen end-on.
    legend : str
        Where the legend of the named ``points`` goes (a matplotlib ``loc``, e.g. ``"lower
        right"`` when the arm fills the upper left corner).

    Returns
    -------
    ax : matplotlib axes (3D, or 2-D for ``view="top"``)

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_3r")
    >>> ax = plot_robot(arm, [0.3, 0.6, -0.4], view="top", frames=[0, 3])
    >>> ax.name, sorted(t.get_text() for t in ax.texts)
    ('rectilinear', ['$x_{0}$', '$x_{3}$', '$y_{0}$', '$y_{3}$', '$z_{0}$', '$z_{3}$'])
    """
    q = robot.check_q(q, "q")
    if q.ndim != 1:
        raise ValueError(f"plot_robot draws one configuration, q of shape ({robot.n},); got {q.shape}")
    if view not in VIEWS:
        raise ValueError(f"view must be one of {', '.join(map(repr, VIEWS))}; got {view!r}")
    with_tool = not np.allclose(robot.tool, np.eye(4))
    chosen = _chosen_frames(robot, frames, with_tool)
    ax = _new_axes3d(ax) if view == "3d" else _new_axes2d(ax)
    if view == "3d":
        ax.computed_zorder = False  # frames, labels and points always on top of the joint bodies
    pen = _Pen(ax, view)
    F = robot.frames(q)
    L = robot_scale(robot)
    T_tool = F[-1] @ robot.tool

    links = skeleton(robot, F, q)
    pen.line(links, color=LINK_COLOR, linewidth=4, solid_capstyle="round", zorder=1)
    for p0, p1 in zip(links[:-1], links[1:]):
        pen.layout.add_arrow(p0, p1, start=0.0)  # no label on a link
    pen.scatter(F[0, :3, 3], color="black", s=30, marker="s", zorder=1)  # the base
    radius = _draw_joints(pen, robot, F, L)
    _draw_hand(pen, robot, F, T_tool, L, radius, has_wrist(robot) if tool is None else bool(tool), with_tool)
    T_all = np.concatenate([F, T_tool[None]]) if with_tool else F
    if frame_length is not None and not (np.isfinite(frame_length) and frame_length > 0):
        raise ValueError(f"frame_length: give a positive length in metres; got {frame_length!r}")
    length = FRAME_LENGTH * L if frame_length is None else float(frame_length)
    _draw_frames(pen, T_all, _frame_names(robot, with_tool), chosen, length, labels)
    _mark_points(pen, points, legend)
    pen.finish(limits)
    deg = np.where(robot.is_prismatic, q, np.degrees(q))
    units = ["m" if p else "°" for p in robot.is_prismatic]
    ax.set_title(
        title
        if title is not None
        else f"{robot.name}: q = (" + ", ".join(f"{v:.3g}{u}" for v, u in zip(deg, units)) + ")",
        fontsize=10,
    )
    _save(ax.figure, path)
    return ax


def _mark_points(pen, points, legend="upper left"):
    """Markers drawn last, above the links and joints, at full colour (no depth shading)."""
    if points is None:
        return
    items = (
        list(points.items())
        if isinstance(points, dict)
        else [(None, p) for p in np.asarray(points, dtype=float).reshape(-1, 3)]
    )
    for k, (name, p) in enumerate(items):
        p = np.asarray(p, dtype=float)
        if p.shape != (3,):
            raise ValueError(
                f"points: {name if name is not None else k} must be x, y, z (3 numbers); got shape {p.shape}"
            )
        pen.scatter(
            p,
            s=110,
            color=POINT_COLORS[k % len(POINT_COLORS)],
            edgecolors="white",
            linewidths=1.5,
            marker="o",
            depthshade=False,
            zorder=POINT_ZORDER,
            label=name,
        )
    if any(name is not None for name, _ in items):
        pen.ax.legend(loc=legend, fontsize=8)


def _branch_title(robot, k, solution):
    branch = getattr(solution, "branch", None)
    words = ", ".join(str(v) for v in branch.values()) if branch else ""
    title = f"{k + 1}: {words}" if words else f"{k + 1}"
    if not robot.within_limits(getattr(solution, "q", solution)):
        title += "\n(outside the limits)"
    return title


def plot_solutions(
    robot,
    solutions,
    titles=None,
    *,
    view="3d",
    ncols=4,
    frames=False,
    labels=False,
    tool=None,
    points=None,
    panel=3.4,
    elev=None,
    azim=None,
    path=None,
    legend="upper left",
):
    """Draw several configurations side by side with the same axis limits: the IK branches.

    Parameters
    ----------
    robot : Robot
    solutions : IKSolutions, or a sequence of IKSolution or of q arrays, shape (n,)
    titles : list of str, optional
        Default: the number and branch names of each solution (``"3: left, up, noflip"``),
        with "(outside the limits)" where it is.
    view, frames, labels, tool, points, legend
        As in :func:`plot_robot`, for every panel.
    ncols : int
        Panels per row.
    panel : float
        Size of one panel in inches.
    elev, azim : float, optional
        Camera angles in degrees (``Axes3D.view_init``), the same for every panel.
    path : str or Path, optional
        Save the figure as a PNG there.

    Returns
    -------
    fig : matplotlib Figure; ``fig.axes`` are the panels, all with the same limits.

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> fig = plot_solutions(arm, arm.ik(position=[1, 1, 0]), view="top")
    >>> [ax.get_title() for ax in fig.axes]
    ['1: down', '2: up']
    """
    from matplotlib.ticker import MaxNLocator

    items = list(solutions)
    if not items:
        reason = getattr(solutions, "reason", None)
        raise ValueError("plot_solutions: no configurations to draw" + (f" ({reason})" if reason else ""))
    if titles is None:
        titles = [_branch_title(robot, k, s) for k, s in enumerate(items)]
    elif len(titles) != len(items):
        raise ValueError(f"titles: {len(titles)} titles for {len(items)} configurations; give one per panel")
    ncols = max(1, min(int(ncols), len(items)))
    nrows = -(-len(items) // ncols)
    fig = _pyplot().figure(figsize=(panel * ncols, (panel + 0.5) * nrows))
    axes = []
    for k, s in enumerate(items):
        ax = fig.add_subplot(nrows, ncols, k + 1, **({"projection": "3d"} if view == "3d" else {}))
        plot_robot(
            robot,
            getattr(s, "q", s),
            ax=ax,
            frames=frames,
            labels=labels,
            title=titles[k],
            view=view,
            tool=tool,
            points=points,
            legend=legend,
        )
        if view == "3d" and (elev is not None or azim is not None):
            ax.view_init(elev=elev, azim=azim)
        axes.append(ax)
    share_limits(axes)
    for ax in axes if view == "3d" else ():
        ax.set_box_aspect((1, 1, 1), zoom=PANEL_ZOOM)  # less empty margin around the cube
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(nbins=3))
            axis.label.set_fontsize(8)
            axis.labelpad = -4
        ax.tick_params(labelsize=7, pad=-2)
    fig.tight_layout()
    _save(fig, path)
    return fig


def workspace_points(robot, samples=20000, rng=0):
    """End-effector positions of ``samples`` random joint vectors inside the limits, shape (samples, 3).

    Batch FK (:meth:`Robot.fk` on shape (N, n)); q is uniform in each joint's limits.

    Examples
    --------
    >>> import dhlab
    >>> P = workspace_points(dhlab.load_robot("planar_2r"), samples=1000)
    >>> P.shape, bool(np.linalg.norm(P, axis=1).max() <= 2.0), bool(np.all(P[:, 2] == 0))
    ((1000, 3), True, True)
    """
    rng = np.random.default_rng(rng)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    Q = lo + (hi - lo) * rng.random((int(samples), robot.n))
    return robot.fk(Q)[:, :3, 3]


def vertical_axes(robot) -> bool:
    """True when every joint axis is parallel to the base z axis (planar arms, SCARA).

    >>> import dhlab
    >>> vertical_axes(dhlab.load_robot("scara")), vertical_axes(dhlab.load_robot("puma560"))
    (True, False)
    """
    F = robot.frames(np.zeros(robot.n))
    axes = F[:-1, :3, 2] if robot.convention == "standard" else F[1:, :3, 2]
    return bool(np.all(np.abs(axes @ robot.base[:3, 2]) > 1 - 1e-9))


def uncut_annulus(robot):
    r"""``(r_min, r_max)``: the radii, from axis 1, that the vertical-axes arm reaches without limits.

    With every joint axis vertical the horizontal position is a planar chain of the link
    lengths :math:`|a_i|`, each turned freely by the revolute joints: it reaches the annulus
    :math:`\max(0, 2 \max_i |a_i| - \sum_i |a_i|) \le r \le \sum_i |a_i|` (for two links
    :math:`|a_1 - a_2| \le r \le a_1 + a_2`; Siciliano et al. 2009, sec. 2.12.1).

    >>> import dhlab
    >>> [round(r, 6) for r in uncut_annulus(dhlab.load_robot("scara"))]  # a1 = 0.325, a2 = 0.275
    [0.05, 0.6]
    """
    lengths = np.abs(np.asarray(robot.a, dtype=float))
    total = float(lengths.sum())
    return max(0.0, 2.0 * float(lengths.max(initial=0.0)) - total), total


def _draw_uncut_annulus(ax, robot):
    """The top view's guides: the uncut annulus (dashed circles) and the rays of joint 1's limits.

    Drawn on the 2D axes of :func:`plot_workspace` so that what the joint limits cut away shows:
    the cloud of reachable points sits inside the annulus, between the two rays of
    :math:`q_1`'s limits (a revolute first joint turning less than a full turn).
    """
    base = robot.base
    r_min, r_max = uncut_annulus(robot)
    s = np.linspace(0.0, 2.0 * np.pi, 361)
    for k, r in enumerate((r_min, r_max)):
        if r > 0.0:
            ax.plot(
                base[0, 3] + r * np.cos(s),
                base[1, 3] + r * np.sin(s),
                color="0.35",
                linestyle="--",
                linewidth=1.0,
                label="without limits" if k == 1 else None,
            )
    lo, hi = np.asarray(robot.limits[0], dtype=float)
    if robot.is_prismatic[0] or hi - lo >= 2.0 * np.pi - 1e-9:
        return
    for q1 in (lo, hi):
        phi = robot.theta[0] + q1
        u = base[:2, :2] @ np.array([np.cos(phi), np.sin(phi)])
        ax.plot(
            [base[0, 3], base[0, 3] + r_max * u[0]],
            [base[1, 3], base[1, 3] + r_max * u[1]],
            color="#d62728",
            linestyle=":",
            linewidth=1.5,
            label="q1 limits" if q1 == lo else None,
        )
        ax.text(
            base[0, 3] + 1.12 * r_max * u[0],
            base[1, 3] + 1.12 * r_max * u[1],
            f"q1 = {np.degrees(q1):.0f}°",
            color="#d62728",
            fontsize=8,
            ha="center",
            va="center",
            bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1.0},
        )


def plot_workspace(robot, samples=20000, rng=0, path=None, slab=0.02, section=None):
    """The reachable workspace: a point cloud of random reachable positions and one section.

    The section is the plane :math:`y = 0` through the base (points with
    :math:`|y| < \\text{slab} \\cdot L`), or, for a robot whose joint axes are all vertical
    (planar arms, SCARA: :func:`vertical_axes`), the top view: every point seen from above,
    where the joint limits cut the annulus of the planar 2R; that view also draws the uncut
    annulus (dashed circles, :func:`uncut_annulus`) and the rays of joint 1's limits.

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
    section : ``"xz"`` or ``"xy"``, optional
        Force the side section (``"xz"``) or the top view (``"xy"``); default as above.

    Returns
    -------
    fig : matplotlib Figure with the 3D cloud and the 2D section; for a planar robot (every
        point in one plane) the plane alone.

    Examples
    --------
    >>> import dhlab, matplotlib
    >>> matplotlib.use("Agg")
    >>> len(plot_workspace(dhlab.load_robot("scara"), samples=200).axes)  # the point cloud and the top view
    2
    >>> len(plot_workspace(dhlab.load_robot("planar_2r"), samples=200).axes)  # the plane alone
    1
    >>> import matplotlib.pyplot as plt; plt.close("all")
    """
    if int(samples) < 1:
        raise ValueError(f"samples must be a positive number of joint vectors; got {samples}")
    if section not in (None, "xy", "xz"):
        raise ValueError(f"section must be 'xy' (top view) or 'xz' (side section), got {section!r}")
    P = workspace_points(robot, samples, rng)
    L = robot_scale(robot)
    plt = _pyplot()
    base = robot.base[:3, 3]
    planar = np.ptp(P[:, 2]) < 1e-6 * L
    if planar:  # every point in one plane: the plane alone (a 3D cloud would be a flat disc)
        fig = plt.figure(figsize=(5.5, 5))
        ax2 = fig.add_subplot(1, 1, 1)
    else:
        fig = plt.figure(figsize=(11, 5))
        ax = fig.add_subplot(1, 2, 1, projection="3d")
        ax.scatter(*P.T, c=P[:, 2], cmap="viridis", s=1.5, alpha=0.5, linewidths=0)
        ax.scatter(*base, color="black", s=30, marker="s")
        _set_equal(ax, np.vstack([P, base]))
        ax.set_title(f"{robot.name}: {len(P)} reachable positions", fontsize=10)
        ax2 = fig.add_subplot(1, 2, 2)
    if section is None:
        section = "xy" if planar or vertical_axes(robot) else "xz"
    if planar:
        sec, (i, j), name = P, (0, 1), f"plane z = {P[0, 2]:.3g} m (planar robot)"
    elif section == "xy":
        sec, (i, j), name = P, (0, 1), "top view (x-y, every z)"
    else:
        sec = P[np.abs(P[:, 1] - base[1]) < slab * L]
        (i, j), name = (0, 2), f"section |y| < {slab * L:.3g} m"
    ax2.scatter(sec[:, i], sec[:, j], s=2, color="#1f77b4", alpha=0.6, linewidths=0)
    if section == "xy" and vertical_axes(robot):
        _draw_uncut_annulus(ax2, robot)
    ax2.scatter(base[i], base[j], color="black", s=30, marker="s", label="base")
    ax2.set_aspect("equal")
    ax2.set_xlabel("xyz"[i] + " (m)")
    ax2.set_ylabel("xyz"[j] + " (m)")
    ax2.set_title(f"{name}: {len(sec)} points", fontsize=10)
    ax2.grid(True, alpha=0.3)
    ax2.legend(loc="lower left" if section == "xy" else "upper right", fontsize=8)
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

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = plot_path(np.c_[np.linspace(0, 1, 5), np.zeros(5), np.zeros(5)])
    >>> ax.get_legend_handles_labels()[1]
    ['path', 'start', 'end']
    >>> import matplotlib.pyplot as plt; plt.close("all")
    """
    X = np.asarray(points_or_poses, dtype=float)
    if X.ndim == 3 and X.shape[1:] == (4, 4):
        poses, P = X, X[:, :3, 3]
    elif X.ndim == 2 and X.shape[1] == 3:
        poses, P = None, X
    else:
        raise ValueError(f"plot_path takes positions of shape (N, 3) or poses of shape (N, 4, 4); got shape {X.shape}")
    if len(P) == 0:
        raise ValueError("plot_path needs at least one point; got an empty path")
    ax = _new_axes3d(ax)
    drawn = [P]
    if robot is not None and q is not None:
        plot_robot(robot, q, ax=ax, labels=False, title="")
        drawn.append(np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]).T)
    ax.plot(*P.T, color="#9467bd", linewidth=2, label="path")
    # on top of the robot's bodies and gripper (plot_robot turns the depth sorting off)
    ax.scatter(*P[0], color="#2ca02c", s=70, marker="o", label="start", depthshade=False, zorder=POINT_ZORDER)
    ax.scatter(*P[-1], color="#d62728", s=70, marker="X", label="end", depthshade=False, zorder=POINT_ZORDER)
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

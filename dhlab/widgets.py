"""ipywidgets panels: joint sliders, an IK panel and a DH-row explorer.

Every callback is a plain module-level function of arrays and numbers (``q_from_sliders``,
``end_effector_readout``, ``ik_request``, ``ik_choices``, ``dh_row_transform``...), so the
tests exercise them without a browser; the panels only wire them to widgets.

``running_as_notebook`` is True in a live Jupyter kernel and False under pytest/nbval (or
when ``DHLAB_TESTING`` is set): interactive loops such as :func:`play` end by themselves
under test.

>>> import dhlab
>>> robot = dhlab.load_robot("planar_2r")
>>> q_from_sliders(robot, [90.0, -90.0]).round(4).tolist()
[1.5708, -1.5708]
"""

from __future__ import annotations

import html
import logging
import math
import os
import time

import numpy as np

from .ik.geometry import CONTROLS_IN_WORDS
from .transforms import rpy_from_matrix, wrap_angle

__all__ = [
    "joint_sliders",
    "ik_panel",
    "dh_explorer",
    "dh_explorer_figure",
    "play",
    "running_as_notebook",
    "slider_specs",
    "start_q",
    "q_from_sliders",
    "sliders_from_q",
    "end_effector_readout",
    "on_joints",
    "ik_request",
    "ik_choices",
    "ik_status",
    "orientation_sliders",
    "position_sliders",
    "ik_notes",
    "target_request",
    "ik_start_pose",
    "dh_row_transform",
    "dh_row_text",
]

log = logging.getLogger(__name__)


def _running_as_notebook() -> bool:
    if os.environ.get("DHLAB_TESTING") or os.environ.get("PYTEST_CURRENT_TEST"):
        return False
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    ip = get_ipython()
    return ip is not None and hasattr(ip, "kernel")


running_as_notebook = _running_as_notebook()

COORDS = {  # position sliders of the IK panel: (label, unit) per coordinate system
    "cartesian": (("x", "m"), ("y", "m"), ("z", "m")),
    "cylindrical": (("rho", "m"), ("phi", "deg"), ("z", "m")),
    "spherical": (("r", "m"), ("theta", "deg"), ("phi", "deg")),
}


# ------------------------------------------------------------------ joint sliders
def start_q(robot, view=None, q=None):
    """Where the joint sliders start: ``q`` if given, else the view's pose, else ``qz`` (or the
    middle of the limits when ``qz`` is missing or outside them).

    >>> import dhlab
    >>> robot = dhlab.load_robot("planar_2r")
    >>> start_q(robot, q=[0.5, -0.5]).tolist()
    [0.5, -0.5]
    """
    if q is None and view is not None:
        q = getattr(view, "q", None)
    if q is not None:
        return robot.check_q(q)
    q0 = robot.configurations.get("qz")
    if q0 is None or not robot.within_limits(q0):
        q0 = robot.limits.mean(axis=1)
    return np.asarray(q0, dtype=float)


def slider_specs(robot, q=None):
    """One slider per joint: dicts with description, min, max, step, value and unit.

    Revolute joints are in degrees, prismatic joints in metres, within the joint limits. The
    sliders start at ``q`` (default :func:`start_q`); a start outside the limits (the Puma's
    ``qn`` has q3 = 180°, its limit is 135°) widens that slider's range to hold it, so the
    pose asked for is shown, not clipped.

    Examples
    --------
    >>> import dhlab
    >>> spec = slider_specs(dhlab.load_robot("planar_2r"))[0]
    >>> spec["description"], float(spec["min"]), float(spec["max"]), spec["unit"]
    ('θ1 (deg)', -180.0, 180.0, 'deg')
    """
    specs = []
    q0 = start_q(robot, q=q)
    for i, (lo, hi) in enumerate(robot.limits):
        prismatic = bool(robot.is_prismatic[i])
        k = 1.0 if prismatic else 180.0 / math.pi
        specs.append(
            {
                "description": f"{'d' if prismatic else 'θ'}{i + 1} ({'m' if prismatic else 'deg'})",
                "min": min(lo, q0[i]) * k,
                "max": max(hi, q0[i]) * k,
                "value": q0[i] * k,
                "step": (hi - lo) / 200.0 if prismatic else 1.0,
                "unit": "m" if prismatic else "deg",
            }
        )
    return specs


def q_from_sliders(robot, values):
    """Joint vector q (radians, metres), shape (n,), from slider values (degrees, metres).

    Examples
    --------
    >>> import dhlab
    >>> q_from_sliders(dhlab.load_robot("planar_2r"), [90.0, -90.0]).round(6).tolist()
    [1.570796, -1.570796]
    """
    v = np.asarray(values, dtype=float)
    if v.shape != (robot.n,):
        raise ValueError(f"{robot.name} has {robot.n} joints; got {v.size} slider values")
    return np.where(robot.is_prismatic, v, np.radians(v))


def sliders_from_q(robot, q):
    """Slider values (degrees, metres) from q (radians, metres), shape (n,).

    Examples
    --------
    >>> import dhlab
    >>> sliders_from_q(dhlab.load_robot("planar_2r"), [np.pi / 2, 0]).round(6).tolist()
    [90.0, 0.0]
    """
    q = robot.check_q(q)
    return np.where(robot.is_prismatic, q, np.degrees(q))


def end_effector_readout(robot, q):
    """The end-effector position (m) and roll-pitch-yaw (deg) at q, as one line of text.

    RPY is :math:`R = R_z(\\text{yaw}) R_y(\\text{pitch}) R_x(\\text{roll})` (dhlab.transforms).

    Examples
    --------
    >>> import dhlab
    >>> end_effector_readout(dhlab.load_robot("planar_2r"), [0, np.pi / 2])[:44]
    'end effector: x = 1.000 m, y = 1.000 m, z = '
    """
    T = robot.fk(q)
    x, y, z = T[:3, 3]
    r, p, w = np.degrees(rpy_from_matrix(T[:3, :3]))
    return (
        f"end effector: x = {x:.3f} m, y = {y:.3f} m, z = {z:.3f} m | roll = {r:.1f}°, pitch = {p:.1f}°, yaw = {w:.1f}°"
    )


def on_joints(robot, values, view=None):
    """Slider callback: move the view (if any) to the sliders' q; returns (q, readout).

    Examples
    --------
    >>> import dhlab
    >>> q, text = on_joints(dhlab.load_robot("planar_2r"), [0, 90])
    >>> q.round(6).tolist(), text.endswith("yaw = 90.0°")
    ([0.0, 1.570796], True)
    """
    q = q_from_sliders(robot, values)
    if view is not None:
        view.show(q)
    return q, end_effector_readout(robot, q)


def draw_matplotlib(robot, q, out, frames=True):
    """Redraw the matplotlib picture of the robot at q in an ipywidgets Output, with the DH
    frames ``frames`` (all, none or a list, as in :func:`dhlab.viz.plot_robot`).

    Examples
    --------
    >>> import contextlib, io, dhlab, matplotlib
    >>> matplotlib.use("Agg")
    >>> from ipywidgets import Output
    >>> with contextlib.redirect_stdout(io.StringIO()):  # (outside a kernel the Output prints)
    ...     draw_matplotlib(dhlab.load_robot("planar_2r"), [0, 0], Output())
    """
    import matplotlib.pyplot as plt
    from IPython.display import display

    from .viz import plot_robot

    with out:
        out.clear_output(wait=True)
        ax = plot_robot(robot, q, frames=frames)
        display(ax.figure)
        plt.close(ax.figure)


def joint_sliders(robot, view=None, q=None, *, frames=True):
    """One slider per joint, with a live end-effector readout.

    The sliders drive a meshcat :class:`dhlab.viz.View` when given, else a matplotlib
    picture with the DH frames ``frames`` (all, none or a list such as ``[0, 1, 4]``, as in
    :func:`dhlab.viz.plot_robot`; checked at once). They start at ``q``, else at the view's pose (``View(robot, q=qn)`` starts at
    qn), else at ``qz`` (see :func:`start_q`). With a static view (see
    :func:`dhlab.viz.configure`) the picture updates when the slider is released.

    Returns
    -------
    ipywidgets.VBox with attributes ``sliders`` (list) and ``readout`` (HTML).

    Examples
    --------
    >>> import dhlab
    >>> from dhlab import viz
    >>> viz.configure("widget")
    >>> robot = dhlab.load_robot("planar_2r")
    >>> panel = joint_sliders(robot, viz.View(robot))
    >>> [s.description for s in panel.sliders]
    ['θ1 (deg)', 'θ2 (deg)']
    >>> viz.configure("auto")
    """
    import ipywidgets as w

    if view is None:  # a bad frame number fails here, not in the first redraw
        from .viz.matplotlib_plots import _chosen_frames

        _chosen_frames(robot, frames, not np.allclose(robot.tool, np.eye(4)))
    static = view is not None and view.mode == "static"
    sliders = [
        w.FloatSlider(
            min=s["min"],
            max=s["max"],
            step=s["step"],
            value=s["value"],
            description=s["description"],
            continuous_update=not static,
            readout_format=".3f" if s["unit"] == "m" else ".1f",
            style={"description_width": "70px"},
            layout=w.Layout(width="420px"),
        )
        for s in slider_specs(robot, start_q(robot, view, q))
    ]
    readout = w.HTML()
    out = w.Output() if view is None else None

    def update(_change=None):
        q, text = on_joints(robot, [s.value for s in sliders], view)
        readout.value = f"<code>{text}</code>"
        if out is not None:
            draw_matplotlib(robot, q, out, frames)

    for s in sliders:
        s.observe(update, names="value")
    update()
    picture = view.widget() if view is not None else out
    panel = w.VBox([w.HTML(f"<b>{robot.name}</b>: joint sliders"), *sliders, readout, picture])
    panel.sliders, panel.readout = sliders, readout
    return panel


# ----------------------------------------------------------------------- IK panel
def ik_request(coords, p1, p2, p3, roll=None, pitch=None, yaw=None):
    """Keyword arguments for ``robot.ik`` from the panel's sliders (angles in degrees).

    Without roll, pitch and yaw the request is for a position only (what a position-only
    class such as the elbow 3R controls).

    >>> ik_request("cylindrical", 0.5, 90, 0.2, 0, 0, 0)["position"].round(4).tolist()
    [0.5, 1.5708, 0.2]
    >>> "rpy" in ik_request("cartesian", 0.5, 0.0, 0.2)
    False
    """
    if coords not in COORDS:
        raise ValueError(f"coords must be one of {', '.join(COORDS)}; got {coords!r}")
    pos = [p1, p2, p3]
    for k, (_, unit) in enumerate(COORDS[coords]):
        if unit == "deg":
            pos[k] = math.radians(pos[k])
    request = {"position": np.array(pos, dtype=float), "coords": coords}
    angles = (roll, pitch, yaw)
    if any(a is not None for a in angles):
        if any(a is None for a in angles):
            raise ValueError(f"give all of roll, pitch, yaw (deg) or none of them; got {angles}")
        request["rpy"] = np.radians(angles)
    return request


# which RPY sliders the IK panel offers, by what the class controls (dhlab.classify(robot).controls):
# the full orientation for 6-DOF arms, the rotation about the base z axis (yaw) for the planar 3R
# ("xy-phi") and the SCARA RRPR ("xyz-yaw"), none for position-only and planar 2R classes.
ORIENTATION_SLIDERS = {"pose": ("roll", "pitch", "yaw"), "xy-phi": ("yaw",), "xyz-yaw": ("yaw",)}


#: What each ``controls`` code of :class:`dhlab.ik.geometry.Controls` means, in words (the IK
#: panel's line, and notebook 10's legend of the classes' table); one entry per code.
CONTROLS_TEXT = CONTROLS_IN_WORDS  # (dhlab.ik.geometry's, under the name notebooks know)


# the position coordinates a class ignores: the planar classes control x and y in the base
# plane, never z (the panel hides the z slider and keeps z at the start pose's value)
IGNORED_COORDS = {"xy": ("z",), "xy-phi": ("z",)}


def position_sliders(controls, coords="cartesian"):
    """Which of the IK panel's three position sliders the class uses (True) or ignores (False).

    A planar class ("xy", "xy-phi") ignores z, so the panel hides that slider; in spherical
    coordinates every slider moves z, so such a class cannot use them (ValueError).

    >>> position_sliders("xy"), position_sliders("xy", "cylindrical"), position_sliders("pose")
    ((True, True, False), (True, True, False), (True, True, True))
    """
    ignored = IGNORED_COORDS.get(controls, ())
    names = [name for name, _ in COORDS[coords]]
    if ignored and coords == "spherical":
        raise ValueError(
            f"a class that controls {CONTROLS_TEXT.get(controls, controls)} ignores z, and every "
            "spherical coordinate moves z: use coords='cartesian' or 'cylindrical'"
        )
    return tuple(name not in ignored for name in names)


def ik_notes(solutions):
    """The solutions' sentences (:meth:`all_notes`) as one line, or ``""``: the ignored part of
    the target and what the class controls, the orientation a redundant target chose, ...

    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> print(ik_notes(arm.ik(position=[1.2, 0.5, 0.3])))
    Planar 2R (planar-2R) controls x and y in the base plane only: the rest of the target is ignored, and the solutions miss it by 0.3 m in position
    >>> ik_notes(arm.ik(position=[1.2, 0.5, 0.0]))
    ''
    """
    notes = getattr(solutions, "all_notes", None)
    return " ".join(notes()) if notes is not None else ""


def orientation_sliders(controls):
    """The RPY angles the IK panel lets the student set, for a class that controls ``controls``.

    >>> orientation_sliders("pose"), orientation_sliders("xyz-yaw"), orientation_sliders("position")
    (('roll', 'pitch', 'yaw'), ('yaw',), ())
    """
    return ORIENTATION_SLIDERS.get(controls, ())


def target_request(robot, q, controls, coords="cartesian"):
    """The IK request for the pose of ``robot`` at ``q``, asking only for what the class controls.

    Returns ``(request, slider_values)``: the ``robot.ik`` keyword arguments and the panel's
    slider values (position in ``coords`` with angles in degrees, then RPY in degrees; the RPY
    angles the class does not control are kept at their value at q and not asked for).

    Examples
    --------
    >>> import dhlab
    >>> request, values = target_request(dhlab.load_robot("planar_2r"), [0, np.pi / 2], "xy")
    >>> request["position"].round(12).tolist(), request["coords"]
    ([1.0, 1.0, 0.0], 'cartesian')
    """
    from .transforms import cylindrical_from_cartesian, spherical_from_cartesian

    T = robot.fk(q)
    p = T[:3, 3]
    values = {"cartesian": p, "cylindrical": cylindrical_from_cartesian(p), "spherical": spherical_from_cartesian(p)}[
        coords
    ]
    pos = [float(np.degrees(v)) if unit == "deg" else float(v) for v, (_, unit) in zip(values, COORDS[coords])]
    rpy = [float(v) for v in np.degrees(rpy_from_matrix(T[:3, :3]))]
    angles = rpy if orientation_sliders(controls) else [None, None, None]
    return ik_request(coords, *pos, *angles), pos + rpy


# fractions of each joint's range tried for a generic start (away from the middle, where
# zero angles put many arms at a singular pose: the Puma's qz has q5 = 0, a wrist singularity)
GENERIC_FRACTIONS = ((0.62, 0.41, 0.57, 0.35, 0.66, 0.45), (0.30, 0.70, 0.40, 0.60, 0.25, 0.55))


def ik_start_pose(robot, controls):
    """A generic start for the IK panel: a q within the limits whose target is not singular.

    Tried in turn: the robot's ``qn`` and ``qr`` (when within its limits), then fixed fractions
    of each joint's range (:data:`GENERIC_FRACTIONS`); the first whose target has solutions,
    none of them singular, wins.

    >>> import dhlab
    >>> puma = dhlab.load_robot("puma560")
    >>> q = ik_start_pose(puma, dhlab.classify(puma).controls)
    >>> bool(puma.within_limits(q)), puma.ik(puma.fk(q)).singular
    (True, False)
    """
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    candidates = [robot.configurations[k] for k in ("qn", "qr") if k in robot.configurations]
    candidates += [lo + np.resize(f, robot.n) * (hi - lo) for f in GENERIC_FRACTIONS]
    for q in candidates:
        q = np.asarray(q, dtype=float)
        if not robot.within_limits(q):
            continue
        sols = robot.ik(**target_request(robot, q, controls)[0])
        if len(sols) and not sols.singular:
            return q
    return np.asarray(candidates[-1], dtype=float)


def _branch_label(branch):
    return ", ".join(f"{k} {v}" for k, v in (branch or {}).items()) or "unique"


def ik_choices(solutions):
    """Dropdown options [(label, index)]: one per solution, labelled by its branch.

    Examples
    --------
    >>> import dhlab
    >>> ik_choices(dhlab.load_robot("planar_2r").ik(position=[1, 1, 0]))
    [('1: elbow down', 0), ('2: elbow up', 1)]
    """
    opts = []
    for k, s in enumerate(solutions):
        label = f"{k + 1}: {_branch_label(s.branch)}"
        if getattr(s, "singular", None):
            label += " (singular)"
        opts.append((label, k))
    return opts


def ik_status(solutions):
    """One line for the panel: how many solutions, or "unreachable" with the reason.

    At a singular target it names the singular family (which joints are free, which
    combination is fixed, which representative was chosen), as the solver reports it.

    Examples
    --------
    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> ik_status(arm.ik(position=[1, 1, 0]))
    '2 solutions'
    >>> ik_status(arm.ik(position=[5, 0, 0]))[:30]
    'unreachable: out of reach by 3'
    """
    if len(solutions) == 0:
        return f"unreachable: {getattr(solutions, 'reason', None) or 'no solution'}"
    text = f"{len(solutions)} solution{'s' if len(solutions) != 1 else ''}"
    families = list(dict.fromkeys(s.singular for s in solutions if getattr(s, "singular", None)))
    if families:
        text += "; singular: " + "; ".join(families)
    return text


def ik_table(robot, solutions):
    """The solutions as an HTML table: branch and joint values (deg, m).

    Examples
    --------
    >>> import dhlab
    >>> arm = dhlab.load_robot("planar_2r")
    >>> html = ik_table(arm, arm.ik(position=[1, 1, 0]))
    >>> html.count("<tr>"), "elbow up" in html
    (3, True)
    """
    if len(solutions) == 0:
        return ""
    head = "".join(f"<th>q{i + 1}</th>" for i in range(robot.n))
    rows = []
    for k, s in enumerate(solutions):
        v = sliders_from_q(robot, s.q)
        cells = "".join(f"<td>{x:.1f}</td>" if not p else f"<td>{x:.3f}</td>" for x, p in zip(v, robot.is_prismatic))
        rows.append(f"<tr><td>{k + 1}</td><td>{_branch_label(s.branch)}</td>{cells}</tr>")
    return f"<table class='dhlab-ik'><tr><th>#</th><th>branch</th>{head}</tr>" + "".join(rows) + "</table>"


def on_target(robot, request, view=None):
    """IK callback: solve for the target, mark it in the view; returns the solutions.

    Examples
    --------
    >>> import dhlab
    >>> sols = on_target(dhlab.load_robot("planar_2r"), {"position": [1, 1, 0]})
    >>> len(sols)
    2
    """
    solutions = robot.ik(**request)
    if view is not None:
        from .transforms import cartesian_from_cylindrical, cartesian_from_spherical, matrix_from_rpy

        p = request["position"]
        p = {"cartesian": p, "cylindrical": cartesian_from_cylindrical(p), "spherical": cartesian_from_spherical(p)}[
            request["coords"]
        ]
        if "rpy" in request:
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = matrix_from_rpy(request["rpy"]), p
            view.set_target(T)
        else:
            view.set_target(p)  # a position target: a ball, no triad
    return solutions


def nearest_choice(solutions, q, prismatic=None):
    """Index of the solution nearest ``q`` (revolute angles compared modulo 2π), or None when there
    is none: the IK panel preselects the branch the arm is on, not solution 1.

    Examples
    --------
    >>> import dhlab
    >>> sols = dhlab.load_robot("planar_2r").ik(position=[1, 1, 0])
    >>> nearest_choice(sols, [1.5, -1.5]), nearest_choice(sols, [0.1, 1.4]), nearest_choice([], [0, 0])
    (1, 0, None)
    """
    if len(solutions) == 0:
        return None
    q = np.asarray(q, dtype=float)
    wrap = ~np.asarray(prismatic if prismatic is not None else np.zeros(len(q), bool), dtype=bool)
    d = [np.abs(np.where(wrap, wrap_angle(s.q - q), s.q - q)).max() for s in solutions]
    return int(np.argmin(d))


def on_branch(solutions, index, view=None):
    """Branch callback: move the view to solution ``index``; returns its q (or None).

    Examples
    --------
    >>> import dhlab
    >>> sols = dhlab.load_robot("planar_2r").ik(position=[1, 1, 0])
    >>> on_branch(sols, 1).round(6).tolist()
    [1.570796, -1.570796]
    """
    if index is None or len(solutions) == 0:
        return None
    q = solutions[int(index)].q
    if view is not None:
        view.show(q)
    return q


def ik_panel(robot, view=None, coords="cartesian", q=None):
    """Sliders for a target position (Cartesian, cylindrical or spherical) and orientation (RPY).

    Lists every IK solution with its branch; a dropdown picks the branch and the robot moves
    to it. The dropdown preselects the solution nearest the pose shown (at the start, the
    branch of ``q`` itself; then the branch the arm is on, as the target moves: see
    :func:`nearest_choice`), not solution 1. An unreachable target is shown plainly, with the reason, and a singular one with
    its singular family. Orientation sliders appear only for the angles the robot's class
    controls (:func:`orientation_sliders`): none for a position-only class such as the elbow
    3R, which therefore lists all its solutions for a point. The panel starts at the pose of
    ``q``, default a generic, non-singular pose (:func:`ik_start_pose`).

    Returns
    -------
    ipywidgets.VBox with attributes ``position``, ``orientation`` (slider lists; only the
    offered orientation sliders; a position slider the class ignores, z of a planar class, is
    hidden: :func:`position_sliders`), ``coords``, ``status``, ``notes`` (the sentences of
    :func:`ik_notes`, e.g. the ignored part of the target), ``table`` and ``branch`` widgets,
    ``controls`` (what the class controls) and ``solutions`` (the last result).

    Examples
    --------
    >>> import dhlab
    >>> from dhlab import viz
    >>> viz.configure("widget")
    >>> robot = dhlab.load_robot("planar_2r")
    >>> type(ik_panel(robot, viz.View(robot))).__name__
    'VBox'
    >>> viz.configure("auto")
    """
    import ipywidgets as w

    from .ik import classify
    from .transforms import (
        cartesian_from_cylindrical,
        cartesian_from_spherical,
        cylindrical_from_cartesian,
        spherical_from_cartesian,
    )
    from .viz._geometry import robot_scale

    L = robot_scale(robot)
    controls = classify(robot).controls
    q0 = ik_start_pose(robot, controls) if q is None else robot.check_q(q)
    _, start = target_request(robot, q0, controls)
    rpy = dict(zip(("roll", "pitch", "yaw"), start[3:]))
    offered = orientation_sliders(controls)
    position_sliders(controls, coords)  # a planar class in spherical coordinates: a clear error
    systems = [c for c in COORDS if not (c == "spherical" and controls in IGNORED_COORDS)]
    coord_box = w.ToggleButtons(options=systems, value=coords, description="position")
    pos = [
        w.FloatSlider(
            description="", step=0.005, continuous_update=False, readout_format=".3f", layout=w.Layout(width="420px")
        )
        for _ in range(3)
    ]
    rot = {
        n: w.FloatSlider(
            min=-180,
            max=180,
            step=1,
            value=rpy[n],
            description=f"{n} (deg)",
            continuous_update=False,
            layout=w.Layout(width="420px"),
        )
        for n in offered
    }
    status, notes, table = w.HTML(), w.HTML(), w.HTML()
    branch = w.Dropdown(description="branch", options=[], layout=w.Layout(width="420px"))
    panel = w.VBox()

    def set_coords(system, p):
        values = {
            "cartesian": p,
            "cylindrical": cylindrical_from_cartesian(p),
            "spherical": spherical_from_cartesian(p),
        }[system]
        for s, (name, unit), v in zip(pos, COORDS[system], values):
            lo, hi = (-180.0, 180.0) if unit == "deg" else (-1.2 * L, 1.2 * L)
            if name in ("rho", "r"):
                lo = 0.0
            with s.hold_trait_notifications():
                s.min, s.max = -1e9, 1e9
                s.value = float(np.degrees(v)) if unit == "deg" else float(v)
                s.min, s.max = lo, hi
            s.description = f"{name} ({unit})"
        for s, used in zip(pos, position_sliders(controls, system)):
            s.layout.display = None if used else "none"  # the class ignores it: not offered

    def angles():
        if not offered:
            return ()
        return tuple(rot[n].value if n in rot else rpy[n] for n in ("roll", "pitch", "yaw"))

    def solve(_change=None):
        req = ik_request(coord_box.value, *[s.value for s in pos], *angles())
        sols = on_target(robot, req, view)
        panel.solutions = sols
        ok = len(sols) > 0
        color = "#2ca02c" if ok else "#d62728"
        status.value = f"<b style='color:{color}'>{html.escape(ik_status(sols))}</b>"
        notes.value = f"<i>{html.escape(ik_notes(sols))}</i>" if ik_notes(sols) else ""
        table.value = ik_table(robot, sols)
        branch.options = ik_choices(sols)
        branch.value = nearest_choice(sols, panel.shown, getattr(robot, "is_prismatic", None)) if ok else None
        show(sols, branch.value)

    def show(sols, index):
        q = on_branch(sols, index, view)
        if q is not None:
            panel.shown = np.asarray(q, dtype=float)  # the next target keeps the branch nearest this pose

    def change_coords(change):
        old = ik_request(change["old"], *[s.value for s in pos])["position"]
        p = {
            "cartesian": old,
            "cylindrical": cartesian_from_cylindrical(old),
            "spherical": cartesian_from_spherical(old),
        }[change["old"]]
        set_coords(change["new"], p)
        solve()

    set_coords(coords, robot.fk(q0)[:3, 3])
    for s in pos + list(rot.values()):
        s.observe(solve, names="value")
    coord_box.observe(change_coords, names="value")
    branch.observe(lambda ch: show(panel.solutions, ch["new"]), names="value")
    what = w.HTML(
        f"<i>{html.escape(robot.name)} controls {html.escape(CONTROLS_TEXT.get(controls, controls))}"
        + ("" if offered == ("roll", "pitch", "yaw") else f"; orientation sliders: {', '.join(offered) or 'none'}")
        + "</i>"
    )
    panel.children = [
        w.HTML(f"<b>{robot.name}</b>: inverse kinematics"),
        what,
        coord_box,
        *pos,
        *rot.values(),
        status,
        notes,
        branch,
        table,
    ] + ([view.widget()] if view is not None else [])
    panel.position, panel.orientation, panel.coords = pos, list(rot.values()), coord_box
    panel.status, panel.notes, panel.table, panel.branch, panel.controls = status, notes, table, branch, controls
    panel.shown = np.asarray(q0, dtype=float)  # the dropdown starts at the branch of the starting pose
    solve()
    return panel


# -------------------------------------------------------------------- DH explorer
def dh_row_transform(a, alpha, d, theta, convention="standard"):
    """The link transform of one DH row, lengths in m and angles in degrees, shape (4, 4).

    Standard: :math:`A = R_z(\\theta) T_z(d) T_x(a) R_x(\\alpha)` (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 3);
    modified: :math:`A = R_x(\\alpha) T_x(a) R_z(\\theta) T_z(d)` (Craig 3rd ed. 2005 eq. 3.6).

    >>> dh_row_transform(1, 0, 0, 90)[:3, 3].round(6).tolist()
    [0.0, 1.0, 0.0]
    """
    from .dh import modified_link, standard_link

    link = {"standard": standard_link, "modified": modified_link}.get(convention)
    if link is None:
        raise ValueError(f"convention must be 'standard' or 'modified'; got {convention!r}")
    return np.asarray(link(float(a), math.radians(alpha), float(d), math.radians(theta)), dtype=float)


def dh_row_text(a, alpha, d, theta, convention="standard"):
    """The link transform :math:`A_i` (frame i in frame i-1) as an HTML table (4 decimals), for
    an ``HTMLMath`` widget (its name is LaTeX).

    Examples
    --------
    >>> html = dh_row_text(1.0, 0.0, 0.0, 0.0)
    >>> html.count("<tr>"), "(standard DH)" in html
    (4, True)
    """
    A = dh_row_transform(a, alpha, d, theta, convention)
    rows = "".join("<tr>" + "".join(f"<td>{v: .4f}</td>" for v in row) + "</tr>" for row in A)
    name = "$A_i$" if convention == "standard" else "$A_i = {}^{i-1}T_i$"
    return f"<div>{name} ({convention} DH)<table class='dhlab-dh'>{rows}</table></div>"


EXPLORER_VIEW = (25.0, -30.0)  # (elevation, azimuth) of the camera in degrees


def _arc(centre, u, v, angle, radius, samples=24):
    """Points of the arc of the given radius from direction u towards v, turning by angle (rad),
    and its centre."""
    s = np.linspace(0.0, angle, samples)[:, None]
    return centre + radius * (np.cos(s) * u + np.sin(s) * v), centre


def _angle_arcs(a, alpha, d, theta, convention, radius):
    """The arcs of theta (about z_{i-1}, from x_{i-1} to x_i) and alpha (about x_i, from z_{i-1}
    to z_i), each as (points, centre, label), drawn where the motion happens along the path.

    Examples
    --------
    >>> (th, _, _), (al, _, _) = _angle_arcs(0.5, 90, 0.3, 30, "standard", 0.2)
    >>> np.round(th[-1], 3).tolist()  # radius times x_i, at height d
    [0.173, 0.1, 0.3]
    >>> np.round(al[-1] - al[0], 3).tolist()  # radius times (z_i - z_{i-1})
    [0.1, -0.173, -0.2]
    """
    th, al = np.radians(theta), np.radians(alpha)
    e_x, e_z = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    if convention == "standard":  # R_z(theta) T_z(d) T_x(a) R_x(alpha)
        y_new = np.array([-np.sin(th), np.cos(th), 0.0])  # y after R_z(theta)
        theta_arc = _arc(d * e_z, e_x, np.array([0.0, 1.0, 0.0]), th, radius)
        alpha_arc = _arc(d * e_z + a * np.cross(y_new, e_z), e_z, -y_new, al, radius)
    else:  # Craig: R_x(alpha) T_x(a) R_z(theta) T_z(d)
        alpha_arc = _arc(np.zeros(3), e_z, np.array([0.0, -1.0, 0.0]), al, radius)
        theta_arc = _arc(a * e_x, e_x, np.array([0.0, np.cos(al), np.sin(al)]), th, radius)
    return theta_arc + ("θ",), alpha_arc + ("α",)


def dh_explorer_figure(a, alpha, d, theta, convention="standard", ax=None):
    """Draw frame i-1 (at the origin) and frame i (moved by DH row i), with the path of the origin.

    Row i takes frame i-1 to frame i (Spong, Hutchinson & Vidyasagar 2020, 2nd ed., ch. 3). The path is drawn thick and
    orange, with its corner marked and its two legs labelled (``d`` along :math:`z_{i-1}`, then
    ``a`` along :math:`x_i`; ``a`` first in modified DH), so the leg along the z axis shows.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> ax = dh_explorer_figure(1.0, 0.5, 0.2, 0.3)
    >>> ax.name
    '3d'
    >>> import matplotlib.pyplot as plt; plt.close("all")
    """
    from .viz.matplotlib_plots import AXIS_COLORS, _label_layout_artist, _new_axes3d, _set_equal, draw_triad

    ax = _new_axes3d(ax)
    layout = _label_layout_artist()(ax, three_d=True)  # labels moved apart on the screen at every draw
    ax.add_artist(layout)
    A = dh_row_transform(a, alpha, d, theta, convention)
    L = max(1.0, abs(a) + abs(d))
    tips = []
    for T, name in ((np.eye(4), "i-1"), (A, "i")):
        tip = draw_triad(ax, T, 0.35 * L)
        tips.append(tip)
        for k, (axis, color) in enumerate(zip("xyz", AXIS_COLORS)):
            layout.add_arrow(T[:3, 3], tip[k])
            layout.add(T[:3, 3], tip[k], np.delete(tip, k, axis=0), f"${axis}_{{{name}}}$", color, 9)
    # the intermediate point: after d along z_i (standard) or after a along x_i (modified)
    mid = (
        dh_row_transform(0, 0, d, theta, "standard")
        if convention == "standard"
        else dh_row_transform(a, alpha, 0, 0, "modified")
    )[:3, 3]
    path = np.array([np.zeros(3), mid, A[:3, 3]])
    ax.plot(*path.T, color="#ff7f0e", linestyle="--", linewidth=3, zorder=6)
    ax.scatter(*mid, color="#ff7f0e", s=25, zorder=7, depthshade=False)
    first, second = ("d", "a") if convention == "standard" else ("a", "d")
    for (p0, p1), name in zip(zip(path[:-1], path[1:]), (first, second)):
        if np.linalg.norm(p1 - p0) > 1e-9:
            layout.add_arrow(p0, p1, start=0.0)
            centre = (p0 + p1) / 2
            t = layout.add(centre - 1e-3 * (p1 - p0), centre, [p0, p1], name, "#ff7f0e", 11)
            t.set_fontweight("bold")
    arcs = _angle_arcs(a, alpha, d, theta, convention, 0.22 * L)
    for (points, centre, name), colour in zip(arcs, ("#9467bd", "#8c564b")):
        ax.plot(*points.T, color=colour, linewidth=2, zorder=6)
        at = points[len(points) // 2]
        t = layout.add(centre, at, [points[0], points[-1]], name, colour, 12)
        t.set_fontweight("bold")
    _set_equal(ax, np.concatenate(tips + [path]))
    # a camera from which the four horizontal directions x_{i-1}, y_{i-1}, x_i, z_i (alpha = 90,
    # theta = 30) all show with their length, none pointing at the viewer
    ax.view_init(elev=EXPLORER_VIEW[0], azim=EXPLORER_VIEW[1])
    ax.set_title(f"a = {a:.2f} m, α = {alpha:.0f}°, d = {d:.2f} m, θ = {theta:.0f}° ({convention})", fontsize=10)
    return ax


def dh_explorer(convention="standard"):
    """Sliders for one DH row's a, alpha, d, theta: see how frame i moves to frame i+1.

    Examples
    --------
    >>> import contextlib, io, matplotlib
    >>> matplotlib.use("Agg")
    >>> with contextlib.redirect_stdout(io.StringIO()):  # (outside a kernel the Output prints)
    ...     box = dh_explorer()
    >>> type(box).__name__
    'HBox'
    """
    import ipywidgets as w
    import matplotlib.pyplot as plt
    from IPython.display import display

    sl = {
        "a": w.FloatSlider(min=-1, max=1, step=0.05, value=0.5, description="a (m)"),
        "alpha": w.FloatSlider(min=-180, max=180, step=5, value=90, description="α (deg)"),
        "d": w.FloatSlider(min=-1, max=1, step=0.05, value=0.3, description="d (m)"),
        "theta": w.FloatSlider(min=-180, max=180, step=5, value=30, description="θ (deg)"),
    }
    conv = w.ToggleButtons(options=["standard", "modified"], value=convention, description="DH")
    matrix, out = w.HTMLMath(), w.Output()  # HTMLMath: the matrix's name is LaTeX

    def update(_change=None):
        v = {k: s.value for k, s in sl.items()}
        matrix.value = dh_row_text(**v, convention=conv.value)
        with out:
            out.clear_output(wait=True)
            ax = dh_explorer_figure(**v, convention=conv.value)
            display(ax.figure)
            plt.close(ax.figure)

    for s in [*sl.values(), conv]:
        s.observe(update, names="value")
    update()
    panel = w.HBox([w.VBox([conv, *sl.values(), matrix]), out])
    panel.sliders, panel.convention, panel.matrix = sl, conv, matrix
    return panel


# --------------------------------------------------------------------------- loops
def play(view, Q, fps=30.0, repeat=1):
    """Play joint vectors Q (N, n) in a view by calling ``view.show`` at ``fps``.

    Under test (``running_as_notebook`` False) it shows the last configuration only, at once.
    Returns the number of frames shown. (For a browser-side animation use ``view.animate``.)

    Examples
    --------
    >>> class Recorder:
    ...     def __init__(self):
    ...         self.shown = []
    ...     def show(self, q):
    ...         self.shown.append(q)
    >>> view = Recorder()
    >>> play(view, np.zeros((5, 2)))  # under test: only the last configuration (returns the count)
    1
    >>> len(view.shown)
    1
    """
    Q = np.asarray(getattr(Q, "q", Q), dtype=float)
    if not running_as_notebook:
        view.show(Q[-1])
        return 1
    shown = 0
    for _ in range(int(repeat)):
        for q in Q:
            t0 = time.perf_counter()
            view.show(q)
            shown += 1
            time.sleep(max(0.0, 1.0 / fps - (time.perf_counter() - t0)))
    return shown

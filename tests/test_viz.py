"""dhlab.viz: matplotlib pictures, the meshcat View and its server (127.0.0.1, dies with its kernel)."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import dhlab
from dhlab.robot_file import robot_names
from dhlab.viz import _display, _geometry, _meshcat_server

ROBOTS = robot_names()  # every shipped robot file
REPO = Path(__file__).resolve().parents[1]


def random_q(robot, rng):
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    return lo + (hi - lo) * rng.random(robot.n)


@pytest.fixture(autouse=True)
def close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


# ------------------------------------------------------------------ import weight
def test_import_dhlab_viz_does_not_import_matplotlib_or_meshcat():
    code = (
        "import sys, dhlab, dhlab.viz; "
        "print(sorted(m for m in ('matplotlib', 'meshcat', 'ipywidgets', 'anywidget') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


# --------------------------------------------------------------------- geometry
@pytest.mark.parametrize("name", ROBOTS)
def test_skeleton_ends_at_the_flange_and_elbows_are_dh_offsets(name):
    robot = dhlab.load_robot(name)
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = random_q(robot, rng)
        F = robot.frames(q)
        pts = _geometry.skeleton(robot, F, q)
        assert np.allclose(pts[0], F[0, :3, 3])
        assert np.allclose(pts[-1], robot.fk(q)[:3, 3], atol=1e-12)
        d = robot.d + np.where(robot.is_prismatic, q, 0.0)
        for i in range(robot.n):
            o0, e, o1 = pts[2 * i], pts[2 * i + 1], pts[2 * i + 2]
            first, second = (
                (abs(d[i]), abs(robot.a[i])) if robot.convention == "standard" else (abs(robot.a[i]), abs(d[i]))
            )
            assert np.linalg.norm(e - o0) == pytest.approx(first, abs=1e-12)
            assert np.linalg.norm(o1 - e) == pytest.approx(second, abs=1e-12)


def test_robot_scale_counts_prismatic_extension():
    robot = dhlab.load_robot("cartesian_ppp")
    assert _geometry.robot_scale(robot) >= np.max(np.abs(robot.limits[:, 1] + robot.d))


# ------------------------------------------------------------------- matplotlib
def _ranges(ax):
    return [np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())]


def _label_names(ax):
    """(axis, frame) for every frame named by the labels: "$z_{4,6}$" names z of frames 4 and 6."""
    out = []
    for t in ax.texts:
        m = re.fullmatch(r"\$([xyz])_\{([0-9t,]+)\}\$", t.get_text())
        if m:
            out += [(m.group(1), f) for f in m.group(2).split(",")]
    return out


def _boxes(artists):
    fig = artists[0].figure
    renderer = fig.canvas.get_renderer()
    return [a.get_window_extent(renderer) for a in artists if a.get_visible() and a.get_text()]


def _overlapping(boxes):
    return [(i, j) for i in range(len(boxes)) for j in range(i) if boxes[i].overlaps(boxes[j])]


def _lines_of_color(ax, color):
    from matplotlib.colors import to_hex

    return [ln for ln in ax.lines if to_hex(ln.get_color()) == to_hex(color)]


def test_plot_robot_draws_labelled_triads_and_equal_axes(tmp_path):
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("puma560")
    png = tmp_path / "puma.png"
    ax = plot_robot(robot, robot.configurations["qn"], path=png)
    named = _label_names(ax)
    assert sorted(named) == sorted((c, str(i)) for c in "xyz" for i in range(robot.n + 1))  # each once
    assert np.allclose(_ranges(ax), _ranges(ax)[0])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_robot_triads_sit_on_the_dh_frames():
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("planar_2r")
    q = robot.configurations["q2"]
    ax = plot_robot(robot, q)
    starts = {tuple(np.round([line.get_data_3d()[k][0] for k in range(3)], 9)) for line in ax.lines}
    for T in robot.frames(q):
        assert tuple(np.round(T[:3, 3], 9)) in starts


def test_plot_robot_draws_a_box_per_prismatic_joint_and_a_cylinder_per_revolute():
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("stanford_arm")  # RRPRRR
    ax = plot_robot(robot, random_q(robot, np.random.default_rng(2)), labels=False)
    from matplotlib.colors import to_hex

    from dhlab.viz.matplotlib_plots import JOINT_COLORS

    ax.figure.canvas.draw()
    kinds = [to_hex(c.get_facecolor()[0][:3]) for c in ax.collections if isinstance(c, Poly3DCollection)]
    assert kinds == [JOINT_COLORS[k] for k in robot.joint_types]
    assert len(ax.texts) == 0


def test_plot_robot_rejects_a_batch_of_q_with_a_clear_message():
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("planar_2r")
    with pytest.raises(ValueError, match="one configuration"):
        plot_robot(robot, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="2 values"):
        plot_robot(robot, [0.0])


def test_workspace_points_are_seeded_batch_fk_within_reach():
    from dhlab.viz.matplotlib_plots import workspace_points

    robot = dhlab.load_robot("elbow_3r")
    P1, P2 = workspace_points(robot, 500, rng=3), workspace_points(robot, 500, rng=3)
    assert np.array_equal(P1, P2)
    rng = np.random.default_rng(3)
    Q = robot.limits[:, 0] + (robot.limits[:, 1] - robot.limits[:, 0]) * rng.random((500, robot.n))
    assert np.allclose(P1, robot.fk(Q)[:, :3, 3])
    assert np.all(np.linalg.norm(P1 - robot.base[:3, 3], axis=1) <= _geometry.robot_scale(robot) + 1e-9)


def test_plot_workspace_has_a_cloud_and_a_section(tmp_path):
    from dhlab.viz import plot_workspace

    fig = plot_workspace(dhlab.load_robot("puma560"), samples=4000, path=tmp_path / "ws.png")
    cloud, section = fig.axes
    assert cloud.name == "3d" and section.name != "3d"
    assert len(section.collections[0].get_offsets()) > 20
    assert (tmp_path / "ws.png").stat().st_size > 10_000
    planar = plot_workspace(dhlab.load_robot("planar_2r"), samples=1000)
    (plane,) = planar.axes  # the plane alone: no flat 3D cloud
    assert plane.name != "3d" and len(plane.collections[0].get_offsets()) == 1000


def test_plot_workspace_refuses_zero_samples():
    from dhlab.viz import plot_workspace

    with pytest.raises(ValueError, match="positive"):
        plot_workspace(dhlab.load_robot("planar_2r"), samples=0)


def test_plot_path_marks_start_and_end_for_points_and_poses(tmp_path):
    from dhlab.viz import plot_path

    t = np.linspace(0, 1, 40)
    P = np.c_[np.cos(3 * t), np.sin(3 * t), t]
    ax = plot_path(P, path=tmp_path / "p.png")
    labels = ax.get_legend_handles_labels()[1]
    assert labels == ["path", "start", "end"]
    start = [c for c in ax.collections if c.get_label() == "start"][0]
    assert np.allclose(np.array(start._offsets3d).ravel(), P[0])
    poses = np.repeat(np.eye(4)[None], len(P), axis=0)
    poses[:, :3, 3] = P
    robot = dhlab.load_robot("puma560")
    ax2 = plot_path(poses, robot=robot, q=robot.configurations["qz"])
    assert len(ax2.lines) > len(ax.lines)
    bodies = max(a.get_zorder() for a in [*ax2.lines, *ax2.collections] if a.get_label() not in ("start", "end"))
    for name in ("start", "end"):  # the markers are drawn over the robot's bodies and gripper
        marker = next(c for c in ax2.collections if c.get_label() == name)
        assert marker.get_zorder() > bodies
    assert (tmp_path / "p.png").exists()


def test_plot_path_rejects_wrong_shapes():
    from dhlab.viz import plot_path

    with pytest.raises(ValueError, match=r"\(N, 3\).*\(N, 4, 4\)"):
        plot_path(np.zeros((5, 2)))


# ---------------------------------------------------------------- display modes
@pytest.mark.parametrize(
    "env, mode",
    [
        ({}, "iframe"),
        ({"JUPYTERHUB_API_TOKEN": "x"}, "static"),
        ({"BINDER_SERVICE_HOST": "x"}, "static"),
        ({"JUPYTERHUB_USER": "a", "DHLAB_VIZ_MODE": "iframe"}, "iframe"),
    ],
)
def test_display_mode_auto_detects_remote_hubs(env, mode):
    assert _display.display_mode(env) == mode


def test_configure_overrides_auto_and_rejects_unknown_modes():
    try:
        _display.configure("static")
        assert _display.display_mode({}) == "static"
        with pytest.raises(ValueError, match="'auto', 'widget', 'iframe', 'static'"):
            _display.configure("inline")
    finally:
        _display.configure("auto")


@pytest.mark.parametrize(
    "env, kernel, mode",
    [
        ({}, True, "widget"),
        ({"JUPYTERHUB_USER": "a"}, True, "widget"),
        ({"BINDER_SERVICE_HOST": "x"}, True, "widget"),
        ({"JUPYTERHUB_USER": "a"}, False, "static"),
        ({}, False, "iframe"),
        ({"DHLAB_VIZ_MODE": "static"}, True, "static"),
        ({"DHLAB_VIZ_MODE": "widget"}, False, "widget"),
    ],
)
def test_display_mode_auto_is_the_comm_widget_inside_a_kernel(env, kernel, mode):
    assert _display.display_mode(env, kernel=kernel) == mode


def test_pytest_is_not_a_jupyter_kernel():
    assert _display.in_jupyter_kernel() is False


def test_as_matrix_gives_float64_arrays():
    M = _meshcat_server.as_matrix(np.eye(4, dtype=np.float32).tolist())
    assert M.dtype == np.float64 and M.flags.c_contiguous
    with pytest.raises(ValueError, match=r"\(4, 4\)"):
        _meshcat_server.as_matrix(np.eye(3))


# ------------------------------------------------------- View with a fake meshcat
class FakeVis:
    """Records what a View sends: object, transform, properties per path."""

    def __init__(self, store=None, path=("meshcat",)):
        self.store, self.entries = ({} if store is None else store), path

    @property
    def path(self):  # what meshcat's Animation reads
        from meshcat.path import Path as MeshcatPath

        return MeshcatPath(self.entries)

    def __getitem__(self, p):
        path = tuple(p.strip("/").split("/")) if p.startswith("/") else self.entries + tuple(p.split("/"))
        return FakeVis(self.store, path)

    def _node(self):
        return self.store.setdefault("/".join(self.entries), {})

    def set_object(self, geometry, material=None):
        self._node()["object"] = geometry

    def set_transform(self, matrix):
        assert isinstance(matrix, np.ndarray) and matrix.dtype == np.float64
        self._node()["transform"] = matrix

    def set_property(self, key, value):
        self._node()[key] = value

    def delete(self):
        prefix = "/".join(self.entries)
        for k in [k for k in self.store if k.startswith(prefix)]:
            del self.store[k]

    def url(self):
        return "http://127.0.0.1:7000/static/"


@pytest.fixture
def fake_vis(monkeypatch):
    from dhlab.viz import meshcat_view

    vis = FakeVis()
    monkeypatch.setattr(meshcat_view, "visualizer", lambda: vis)
    return vis


def _world(store, path):
    """World transform of a node: product of the transforms along its path."""
    T, parts = np.eye(4), path.split("/")
    for k in range(1, len(parts) + 1):
        T = T @ store.get("/".join(parts[:k]), {}).get("transform", np.eye(4))
    return T


@pytest.mark.parametrize("name", ["puma560", "puma560_mdh", "stanford_arm", "cylindrical_rpp", "scara"])
def test_view_links_span_the_skeleton_after_show(fake_vis, name):
    from dhlab.viz import View

    robot = dhlab.load_robot(name)
    view = View(robot)
    q = random_q(robot, np.random.default_rng(4))
    view.show(q)
    F = robot.frames(q)
    for i in range(robot.n + 1):
        assert np.allclose(fake_vis.store[f"meshcat/dhlab/frame_{i}"]["transform"], F[i])
    skel = _geometry.skeleton(robot, F, q)
    ends = []
    for path, node in fake_vis.store.items():
        leaf = path.split("/")[-1]
        if "object" in node and (leaf.startswith(("a_", "d_")) or leaf == "segment"):
            W = _world(fake_vis.store, path)
            ends += [(W @ [0, s, 0, 1])[:3] for s in (-0.5, 0.5)]  # meshcat cylinders run along y
    assert ends, "no link drawn"
    for e in ends:
        assert np.min(np.linalg.norm(skel - e, axis=1)) < 1e-9, f"link end {e} is not on the skeleton"


def test_view_toggles_frames_and_marks_targets_and_paths(fake_vis):
    from dhlab.viz import View

    robot = dhlab.load_robot("planar_2r")
    view = View(robot, frames=False)
    assert fake_vis.store["meshcat/dhlab/frame_1/triad"]["visible"] is False
    view.set_frames_visible(True)
    assert fake_vis.store["meshcat/dhlab/frame_1/triad"]["visible"] is True
    view.set_target([1.0, 0.5, 0.0])
    assert np.allclose(fake_vis.store["meshcat/dhlab/target"]["transform"][:3, 3], [1.0, 0.5, 0.0])
    view.set_path(np.zeros((5, 3)))
    assert "object" in fake_vis.store["meshcat/dhlab/path"]
    view.set_target(None)
    assert "meshcat/dhlab/target" not in fake_vis.store
    with pytest.raises(ValueError, match="position"):
        view.set_target(np.eye(3))
    with pytest.raises(ValueError, match="at least 2"):
        view.set_path(np.zeros((1, 3)))


def test_view_html_is_a_small_iframe_in_iframe_mode_and_srcdoc_in_static(fake_vis, monkeypatch):
    from dhlab.viz import View

    view = View(dhlab.load_robot("planar_2r"))
    monkeypatch.setenv("DHLAB_VIZ_MODE", "iframe")
    html = view._repr_html_()
    assert 'src="http://127.0.0.1:7000/static/"' in html and len(html) < 1000
    fake_vis.static_html = lambda: '<html>"a" & b</html>'
    monkeypatch.setenv("DHLAB_VIZ_MODE", "static")
    assert 'srcdoc="&lt;html&gt;&quot;a&quot; &amp; b&lt;/html&gt;"' in view._repr_html_()


def test_view_animate_resamples_a_trajectory(fake_vis):
    from dhlab.viz import View

    robot = dhlab.load_robot("scara")  # has a prismatic joint: its slide is animated by scale
    view = View(robot)

    class Traj:
        t = np.linspace(0.0, 1.0, 11)
        q = np.linspace(robot.limits[:, 0], robot.limits[:, 1], 11) * 0.5

    sent = []
    fake_vis.set_animation = lambda anim, play, repetitions: sent.append(anim)
    anim = view.animate(Traj, fps=20)
    assert sent == [anim]
    clips = {p.lower(): c for p, c in anim.clips.items()}
    assert len(clips["/meshcat/dhlab/frame_4"].tracks["position"].frames) == 21
    assert any("scale" in c.tracks for c in clips.values())
    assert np.allclose(view.q, Traj.q[-1])


# -------------------------------------------------- widget mode (the comm channel)
def _decode(buffers):
    import umsgpack

    return [umsgpack.unpackb(bytes(b)) for b in buffers]


class SentMessages(list):
    """Stands in for the comm: records what a widget would send to the browser."""

    def __call__(self, content, buffers=None):
        self.append((content, list(buffers or [])))


@pytest.fixture
def widget_view(monkeypatch):
    """A View in "widget" mode whose widget's comm messages are recorded; no server may start."""
    from dhlab.viz import View

    def no_server():
        raise AssertionError("widget mode must not start a meshcat server")

    monkeypatch.setattr(_meshcat_server, "start_server", no_server)
    _display.configure("widget")
    try:

        def make(robot, **kw):
            view = View(robot, **kw)
            view.widget().send = view.sent = SentMessages()
            return view

        yield make
    finally:
        _display.configure("auto")


def test_widget_view_show_sends_one_message_of_frame_transforms(widget_view):
    robot = dhlab.load_robot("stanford_arm")  # has a prismatic joint (a slide scale)
    view = widget_view(robot)
    assert view.mode == "widget" and view.url is None and view.widget() is view.widget()
    q = random_q(robot, np.random.default_rng(7))
    view.show(q)
    assert len(view.sent) == 1, "one show(q) must be one comm message"
    content, buffers = view.sent[0]
    assert content == {"type": "commands"}
    cmds = _decode(buffers)
    assert {c["type"] for c in cmds} == {"set_transform"}
    F = robot.frames(q)
    by_path = {c["path"]: np.array(c["matrix"]).reshape(4, 4).T for c in cmds}  # column-major, as meshcat sends
    for i in range(1, robot.n + 1):
        assert np.allclose(by_path[f"/meshcat/dhlab/frame_{i}"], F[i], atol=1e-12)
    k = int(np.flatnonzero(robot.is_prismatic)[0])
    slide = [M for p, M in by_path.items() if p.endswith(f"d_{k + 1}")]
    assert len(slide) == 1 and slide[0][2, 2] == pytest.approx(robot.d[k] + q[k])


def test_widget_view_replays_the_whole_scene_to_a_view_that_asks(widget_view):
    robot = dhlab.load_robot("planar_2r")
    view = widget_view(robot, q=[0.3, -0.4])
    view.set_target([1.0, 0.5, 0.0])
    window = view.vis.window
    window._on_msg(view.widget(), {"type": "ready", "id": "v1"}, [])
    content, buffers = view.sent[-1]
    assert content == {"type": "commands", "to": "v1"}
    cmds = _decode(buffers)
    kinds = [c["type"] for c in cmds]
    assert kinds.count("set_object") >= 2 * robot.n  # links and joints
    # the latest transform of each frame is the pose of the last show()
    F = robot.frames([0.3, -0.4])
    last = {c["path"]: c["matrix"] for c in cmds if c["type"] == "set_transform"}
    for i in range(robot.n + 1):
        assert np.allclose(np.array(last[f"/meshcat/dhlab/frame_{i}"]).reshape(4, 4).T, F[i])
    assert "/meshcat/dhlab/target" in last
    # an object comes before the properties and transform of its node (a parent before its child)
    paths = [c["path"] for c in cmds]
    tri = paths.index("/meshcat/dhlab/frame_1/triad")
    assert all(not p.startswith("/meshcat/dhlab/frame_1/triad/") for p in paths[:tri])


def test_comm_window_keeps_the_latest_command_per_node_and_forgets_deleted_ones():
    import meshcat
    import meshcat.geometry as g

    from dhlab.viz._meshcat_widget import CommWindow

    class FakeWidget:
        sent = SentMessages()

        def on_msg(self, callback):
            self.callback = callback

        def send(self, content, buffers=None):
            self.sent(content, buffers)

    widget = FakeWidget()
    window = CommWindow(widget)
    vis = meshcat.Visualizer(window=window)
    box = g.Box([1, 1, 1])
    vis["a/b"].set_object(box)
    vis["a/b"].set_object(box)  # a new Mesh (new uuid) of the same box: it replaces the first
    vis["a/b"].set_property("visible", False)
    vis["a/b"].set_property("visible", True)
    for k in range(3):
        T = np.eye(4)
        T[0, 3] = k
        vis["a/b"].set_transform(T)
    assert len(widget.sent) == 7  # one message per command outside a batch
    mesh = g.Mesh(g.Sphere(0.1))
    vis["a/e"].set_object(mesh)
    vis["a/e"].set_object(mesh)  # the very same object (same uuid): nothing new to send
    assert len(widget.sent) == 8
    vis["a/e"].delete()
    assert len(widget.sent) == 9
    cmds = _decode(window.commands())
    assert [c["type"] for c in cmds] == ["set_object", "set_property", "set_transform"]
    assert cmds[1]["value"] is True and cmds[2]["matrix"][12] == 2.0
    with window.batch():
        vis["a/c"].set_transform(np.eye(4))
        with window.batch():  # nested: still one message, sent by the outer block
            vis["a/d"].set_transform(np.eye(4))
        assert len(widget.sent) == 9  # nothing sent inside the block
    assert len(widget.sent) == 10 and [c["path"] for c in _decode(widget.sent[-1][1])] == [
        "/meshcat/a/c",
        "/meshcat/a/d",
    ]
    widget.callback(widget, {"type": "ready", "id": "x"}, [])
    assert widget.sent[-1][0]["to"] == "x" and len(widget.sent[-1][1]) == 5
    vis["a"].delete()
    assert window.commands() == []


def test_widget_view_saves_a_self_contained_page_without_a_server(widget_view, tmp_path):
    import base64
    import re

    import umsgpack

    robot = dhlab.load_robot("puma560")
    view = widget_view(robot, q=robot.configurations["qn"])
    page = view.save_html(tmp_path / "puma.html").read_text()
    assert "new MeshCat.Viewer" in page and len(page) > 500_000
    assert 'src="http' not in page and "src='http" not in page
    blobs = re.findall(r'"([A-Za-z0-9+/=]{40,})"', page.split("new MeshCat.Viewer", 1)[1])
    cmds = [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
    assert len(cmds) == len(view.vis.window.commands())
    F = robot.frames(robot.configurations["qn"])
    last = {c["path"]: c["matrix"] for c in cmds if c["type"] == "set_transform"}
    assert np.allclose(np.array(last[f"/meshcat/dhlab/frame_{robot.n}"]).reshape(4, 4).T, F[-1])


def test_widget_view_displays_as_the_widget_with_a_note_for_pages_without_a_kernel(widget_view):
    view = widget_view(dhlab.load_robot("planar_2r"))
    data, _ = view._repr_mimebundle_()
    assert data["application/vnd.jupyter.widget-view+json"]["model_id"] == view.widget().model_id
    assert "running kernel" in data["text/html"] and "save_html" in data["text/html"]
    assert view._repr_html_() is None
    assert "in a notebook widget" in repr(view)
    assert view.widget().height == view.height
    bundle = view.widget()._bundle  # the widget's synced trait: meshcat's viewer code
    assert len(bundle) > 500_000 and "MeshCat" in bundle[:2000]


def test_widget_view_animates_through_the_comm(widget_view):
    robot = dhlab.load_robot("planar_2r")
    view = widget_view(robot)
    view.animate(np.linspace([0, 0], [1, 1], 10), fps=10)
    cmds = _decode(view.sent[-1][1])
    assert [c["type"] for c in cmds] == ["set_animation"]
    assert any(a["path"].endswith("frame_2") for a in cmds[0]["animations"])


# ------------------------------------------------------------- the real server
def _listening_addresses(pid):
    """Local (ip, port) of every listening TCP socket of process pid (Linux /proc)."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        with_target = os.readlink(f"/proc/{pid}/fd/{fd}") if os.path.exists(f"/proc/{pid}/fd/{fd}") else ""
        if with_target.startswith("socket:["):
            inodes.add(with_target[8:-1])
    found = []
    for table, width in (("/proc/net/tcp", 8), ("/proc/net/tcp6", 32)):
        with open(table) as f:
            for line in f.readlines()[1:]:
                cols = line.split()
                local, state, inode = cols[1], cols[3], cols[9]
                if state == "0A" and inode in inodes:
                    ip_hex, port_hex = local.split(":")
                    if width == 8:
                        ip = ".".join(str(int(ip_hex[k : k + 2], 16)) for k in (6, 4, 2, 0))
                    else:
                        ip = ip_hex
                    found.append((ip, int(port_hex, 16)))
    return found


needs_linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")


@needs_linux
def test_meshcat_server_listens_on_127_0_0_1_only():
    from dhlab.viz import View

    View(dhlab.load_robot("planar_2r"))
    srv = _meshcat_server.start_server()
    addrs = _listening_addresses(srv.process.pid)
    ports = {p for _, p in addrs}
    assert int(srv.web_url.rsplit(":", 1)[1].split("/")[0]) in ports
    assert int(srv.zmq_url.rsplit(":", 1)[1]) in ports
    assert addrs and all(ip == "127.0.0.1" for ip, _ in addrs), addrs


def test_one_server_per_process_shared_by_views():
    from dhlab.viz import View

    v1 = View(dhlab.load_robot("planar_2r"))
    pid = _meshcat_server.start_server().process.pid
    v2 = View(dhlab.load_robot("scara"))
    assert _meshcat_server.start_server().process.pid == pid
    assert v1.vis is v2.vis


def test_save_html_writes_a_self_contained_page(tmp_path):
    from dhlab.viz import View

    robot = dhlab.load_robot("puma560")
    view = View(robot, q=robot.configurations["qz"])
    page = view.save_html(tmp_path / "puma.html").read_text()
    assert "new MeshCat.Viewer" in page
    assert len(page) > 500_000  # the JS bundle is inlined
    assert 'src="http' not in page and "src='http" not in page  # nothing fetched from the network
    assert page.count("handle_command_bytearray") > 3 * robot.n  # the scene's commands


def _alive(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            return "\nState:\tZ" not in f.read()
    except FileNotFoundError:
        return False


@needs_linux
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_meshcat_server_dies_when_its_kernel_is_killed(sig):
    code = (
        "import dhlab, sys, time\nfrom dhlab.viz import View, _meshcat_server\n"
        "View(dhlab.load_robot('planar_2r'))\n"
        "print(_meshcat_server.start_server().process.pid, flush=True)\ntime.sleep(60)\n"
    )
    kernel = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        server_pid = int(kernel.stdout.readline())
        assert _alive(server_pid)
        kernel.send_signal(sig)
        kernel.wait(timeout=10)
        deadline = time.monotonic() + 10
        while _alive(server_pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive(server_pid), f"meshcat server {server_pid} outlived its kernel ({sig.name})"
    finally:
        kernel.kill()


# ---------------------------------------------------------------- notebooks
NOTEBOOKS = sorted(REPO.glob("notebooks/*.ipynb")) + sorted(REPO.glob("tests/browser/*.ipynb"))


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_committed_notebooks_store_no_meshcat_page(nb):
    text = nb.read_text()
    assert "MeshCat.Viewer" not in text, f"{nb.name} stores a static meshcat page (~1 MB); clear it"
    json.loads(text)


# ----------------------------------------------------- figure options (issue 11)
def test_coincident_puma_wrist_axes_share_one_merged_label():
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("puma560")  # frames 4, 5 and 6 sit at the wrist centre
    ax = plot_robot(robot, robot.configurations["qz"])
    texts = [t.get_text() for t in ax.texts]
    assert any("," in t for t in texts), texts  # e.g. "$z_{4,6}$": one label where axes coincide
    assert len(texts) < 3 * (robot.n + 1)


@pytest.mark.parametrize(
    "name,qname,view",
    [
        ("puma560", "qn", "3d"),
        ("puma560", "qz", "3d"),
        ("irb140", None, "3d"),
        ("planar_3r", None, "top"),
        ("scara", None, "top"),
    ],
)
def test_frame_labels_do_not_overlap(name, qname, view):
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot(name)
    q = robot.configurations[qname] if qname else random_q(robot, np.random.default_rng(5))
    ax = plot_robot(robot, q, view=view)
    ax.figure.canvas.draw()
    labels = [t for t in ax.texts if t.get_text().startswith("$")]
    assert len(labels) >= 6
    assert _overlapping(_boxes(labels)) == []


def test_labels_are_placed_again_when_the_camera_moves():
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("puma560")
    ax = plot_robot(robot, robot.configurations["qn"])
    ax.figure.canvas.draw()
    before = [t.get_position() for t in ax.texts]
    ax.view_init(elev=5, azim=40)
    ax.figure.canvas.draw()
    labels = [t for t in ax.texts if t.get_text().startswith("$")]
    assert [t.get_position() for t in ax.texts] != before
    assert _overlapping(_boxes(labels)) == []


def test_place_labels_separates_a_pile_of_boxes():
    from dhlab.viz.matplotlib_plots import place_labels

    rng = np.random.default_rng(3)
    corner = rng.uniform(0, 20, (12, 2))
    boxes = np.c_[corner, corner + [24, 12]]  # 12 labels piled into a 44 x 32 px patch
    moved = boxes + np.tile(place_labels(boxes), 2)
    from matplotlib.transforms import Bbox

    assert _overlapping([Bbox.from_extents(*b) for b in moved]) == []
    assert np.allclose(place_labels(boxes[:1]), 0)  # a lone label stays at its anchor


@pytest.mark.parametrize("name", ["planar_3r", "scara", "planar_2r"])
def test_top_view_is_a_2d_axes_with_equal_scale_and_readable_ticks(name, tmp_path):
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot(name)
    ax = plot_robot(robot, random_q(robot, np.random.default_rng(7)), view="top", path=tmp_path / "top.png")
    assert ax.name == "rectilinear" and ax.get_aspect() == 1.0
    ax.figure.canvas.draw()
    from matplotlib.transforms import Bbox

    for axis in (ax.xaxis, ax.yaxis):
        lo, hi = sorted(axis.get_view_interval())
        ticks = [
            t for t, at in zip(axis.get_majorticklabels(), axis.get_majorticklocs()) if t.get_text() and lo <= at <= hi
        ]  # the ones drawn
        assert len(ticks) >= 3
        assert _overlapping(_boxes(ticks)) == []
        assert not axis.label.get_window_extent().overlaps(Bbox.union(_boxes(ticks)))  # the label clears them


def test_top_view_draws_the_projection_and_marks_axes_along_the_line_of_sight():
    from dhlab.viz import plot_robot
    from dhlab.viz._geometry import skeleton

    robot = dhlab.load_robot("planar_3r")
    q = np.array([0.3, 0.9, -0.6])
    ax = plot_robot(robot, q, view="top")
    links = ax.lines[0]
    assert np.allclose(np.c_[links.get_xdata(), links.get_ydata()], skeleton(robot, robot.frames(q), q)[:, :2])
    names = {t.get_text() for t in ax.texts}
    assert {"$z_{0}$", "$z_{3}$"} <= names  # the z axes point at the viewer: drawn as ⊙ and labelled


def test_view_checks_its_axes_and_its_name():
    import matplotlib.pyplot as plt

    from dhlab.viz import plot_robot

    robot = dhlab.load_robot("planar_2r")
    with pytest.raises(ValueError, match="2-D axes"):
        plot_robot(robot, [0, 0], ax=plt.figure().add_subplot(projection="3d"), view="top")
    with pytest.raises(ValueError, match="3D axes"):
        plot_robot(robot, [0, 0], ax=plt.figure().add_subplot())
    with pytest.raises(ValueError, match="view must be one of '3d', 'top'"):
        plot_robot(robot, [0, 0], view="side")


def test_gripper_is_drawn_at_the_flange_by_default_where_there_is_a_wrist():
    from dhlab.viz import plot_robot
    from dhlab.viz.matplotlib_plots import TOOL_COLOR

    puma = dhlab.load_robot("puma560")
    q = puma.configurations["qn"]
    jaws = _lines_of_color(plot_robot(puma, q), TOOL_COLOR)
    assert len(jaws) == 4  # palm, bar, two fingers
    start = np.array([jaws[0].get_data_3d()[k][0] for k in range(3)])
    assert np.allclose(start, puma.fk(q)[:3, 3])
    assert _lines_of_color(plot_robot(puma, q, tool=False), TOOL_COLOR) == []
    arm = dhlab.load_robot("planar_3r")
    assert _lines_of_color(plot_robot(arm, [0.1, 0.2, 0.3]), TOOL_COLOR) == []
    assert len(_lines_of_color(plot_robot(arm, [0.1, 0.2, 0.3], tool=True, view="top"), TOOL_COLOR)) == 4


def test_flip_and_noflip_wrists_are_drawn_differently():
    from dhlab.viz import plot_robot
    from dhlab.viz.matplotlib_plots import FIN_COLOR

    puma = dhlab.load_robot("puma560")
    sols = puma.ik(puma.fk([0.2, 0.3, -0.4, 0.5, 0.7, 0.1]), limits=False)
    fins = {}
    for s in sols:
        (fin,) = _lines_of_color(plot_robot(puma, s.q, frames=False), FIN_COLOR)
        xyz = np.array(fin.get_data_3d())
        fins[(s.branch["shoulder"], s.branch["elbow"], s.branch["wrist"])] = xyz[:, 1] - xyz[:, 0]
    for (sh, el, wr), d in fins.items():
        if wr == "flip":
            other = fins[(sh, el, "noflip")]
            assert np.dot(d, other) < -0.99 * np.dot(d, d)  # the wrist link points the other way


def test_frames_draws_a_subset_and_refuses_unknown_frames():
    from dhlab.viz import plot_robot

    puma = dhlab.load_robot("puma560")
    q = puma.configurations["qn"]
    ax = plot_robot(puma, q, frames=[0, 6])
    assert sorted(_label_names(ax)) == sorted((c, f) for c in "xyz" for f in "06")
    bare = plot_robot(puma, q, frames=False)
    assert len(bare.texts) == 0
    from dhlab.viz.matplotlib_plots import AXIS_COLORS

    assert all(_lines_of_color(bare, c) == [] for c in AXIS_COLORS)
    assert len(_lines_of_color(ax, AXIS_COLORS[0])) == 2  # x of frame 0 and x of frame 6
    with pytest.raises(ValueError, match=r"frames: 7 is not a frame of Puma 560.*0\.\.6"):
        plot_robot(puma, q, frames=[0, 7])


def test_points_are_drawn_above_links_joints_and_frames():
    from dhlab.viz import plot_robot

    irb = dhlab.load_robot("irb140")
    q = np.array([0.3, 0.2, 0.4, 0.6, 0.9, -0.5])
    T = irb.fk(q)
    pc = T[:3, 3] - irb.d[5] * T[:3, 2]
    ax = plot_robot(irb, q, points={"wrist centre": pc})
    (marker,) = [c for c in ax.collections if c.get_label() == "wrist centre"]
    others = [a for a in list(ax.lines) + list(ax.collections) if a is not marker]
    assert marker.get_zorder() > max(a.get_zorder() for a in others)
    assert ax.computed_zorder is False  # drawn in zorder, not by depth
    assert marker.get_depthshade() is False
    assert np.allclose(np.array(marker._offsets3d).ravel(), pc)
    assert "wrist centre" in ax.get_legend_handles_labels()[1]
    with pytest.raises(ValueError, match="points: p must be x, y, z"):
        plot_robot(irb, q, points={"p": [1, 2]})


def test_plot_solutions_draws_every_branch_with_shared_limits_and_branch_titles(tmp_path):
    from dhlab.viz import plot_solutions

    puma = dhlab.load_robot("puma560")
    sols = puma.ik(puma.fk([0.2, 0.3, -0.4, 0.5, 0.7, 0.1]), limits=False)
    fig = plot_solutions(puma, sols, path=tmp_path / "eight.png")
    assert len(fig.axes) == len(sols) == 8
    for k, (ax, s) in enumerate(zip(fig.axes, sols)):
        assert ax.get_title().startswith(f"{k + 1}: ")
        assert all(v in ax.get_title() for v in s.branch.values())
        assert ("outside the limits" in ax.get_title()) == (not puma.within_limits(s.q))
    for get in ("get_xlim", "get_ylim", "get_zlim"):
        assert len({getattr(ax, get)() for ax in fig.axes}) == 1
    assert (tmp_path / "eight.png").stat().st_size > 20_000
    arm = dhlab.load_robot("planar_3r")
    top = plot_solutions(arm, arm.ik(position=[1.2, 0.8, 0]), view="top", titles=["a", "b"])
    assert [ax.get_title() for ax in top.axes] == ["a", "b"] and top.axes[0].name == "rectilinear"
    assert top.axes[0].get_xlim() == top.axes[1].get_xlim() and top.axes[0].get_ylim() == top.axes[1].get_ylim()
    with pytest.raises(ValueError, match="no configurations to draw"):
        plot_solutions(arm, arm.ik(position=[9, 9, 0]))


def test_share_limits_holds_what_every_panel_showed():
    import matplotlib.pyplot as plt

    from dhlab.viz import plot_robot, share_limits

    arm = dhlab.load_robot("planar_2r")
    fig, (a, b) = plt.subplots(1, 2)
    plot_robot(arm, [0, 0], ax=a, view="top")
    plot_robot(arm, [np.pi, 0], ax=b, view="top")
    before = [a.get_xlim(), b.get_xlim()]
    share_limits([a, b])
    lo, hi = a.get_xlim()
    assert (
        a.get_xlim() == b.get_xlim() and lo <= min(before[0][0], before[1][0]) and hi >= max(before[0][1], before[1][1])
    )


def test_the_scara_workspace_is_drawn_from_above_and_the_puma_from_the_side():
    import dhlab
    from dhlab.viz import plot_workspace

    fig = plot_workspace(dhlab.load_robot("scara"), samples=500, rng=0)
    top = fig.axes[1]
    assert top.get_title().startswith("top view") and top.get_ylabel() == "y (m)"
    assert len(top.collections[0].get_offsets()) == 500  # every point, not a thin section
    side = plot_workspace(dhlab.load_robot("puma560"), samples=500, rng=0).axes[1]
    assert side.get_ylabel() == "z (m)"
    with pytest.raises(ValueError, match="section must be"):
        plot_workspace(dhlab.load_robot("scara"), samples=10, section="yz")


def test_frame_length_sets_the_length_of_the_frame_arrows_and_refuses_nonsense():
    from dhlab.viz import plot_robot
    from dhlab.viz.matplotlib_plots import AXIS_COLORS

    puma = dhlab.load_robot("puma560")
    q = puma.configurations["qn"]
    for length in (0.05, 0.25):
        ax = plot_robot(puma, q, frames=[2], frame_length=length)
        (z2,) = _lines_of_color(ax, AXIS_COLORS[2])
        xyz = np.array(z2.get_data_3d())
        assert np.linalg.norm(xyz[:, -1] - xyz[:, 0]) == pytest.approx(length)
        assert np.allclose(xyz[:, 0], puma.frames(q)[2][:3, 3])
    for bad in (0, -0.1, np.nan):
        with pytest.raises(ValueError, match="frame_length: give a positive length in metres"):
            plot_robot(puma, q, frame_length=bad)


def test_legend_puts_the_points_legend_where_asked_in_every_panel():
    from dhlab.viz import plot_robot, plot_solutions

    def corner(ax):  # the legend's box in axes fractions, after a draw
        ax.figure.canvas.draw()
        box = ax.get_legend().get_window_extent().transformed(ax.transAxes.inverted())
        return ("lower" if box.y1 < 0.5 else "upper") + " " + ("right" if box.x0 > 0.5 else "left")

    arm = dhlab.load_robot("planar_2r")
    ax = plot_robot(arm, [0.3, 0.5], view="top", points={"target": [1, 1, 0]})
    assert corner(ax) == "upper left"  # the default
    fig = plot_solutions(
        arm, arm.ik(position=[1, 1, 0]), view="top", points={"target": [1, 1, 0]}, legend="lower right"
    )
    assert [corner(a) for a in fig.axes] == ["lower right", "lower right"]
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["target"]


# ------------------------------------------- labels and ticks that do not crowd (issue 11, round 3)
def _drawn_labels(ax):
    ax.figure.canvas.draw()
    return [t for t in ax.texts if t.get_visible() and t.get_text().startswith("$")]


def _arrow_points(ax, three_d=True):
    """Display points along the frame arrows (the last 60 % of each: the labels sit beyond the tips)."""
    from matplotlib.colors import to_hex
    from mpl_toolkits.mplot3d import proj3d

    from dhlab.viz.matplotlib_plots import AXIS_COLORS

    out = []
    for ln in ax.lines:
        if to_hex(ln.get_color()) not in {to_hex(c) for c in AXIS_COLORS}:
            continue
        P = np.array(ln.get_data_3d()).T
        S = P[0] + np.linspace(0.4, 1.0, 5)[:, None] * (P[1] - P[0])
        x, y, _ = proj3d.proj_transform(*S.T, ax.get_proj())
        out.append(ax.transData.transform(np.c_[x, y]))
    return np.concatenate(out)


def test_merge_labels_joins_near_coincident_parallel_axes_only():
    from dhlab.viz.matplotlib_plots import merge_labels

    up, side = [0, 0, 1], [1, 0, 0]
    origins = [[0, 0, 0], [0, 0.01, 0], [0, 0, 0], [0.5, 0, 0]]
    assert merge_labels(origins, [up, up, side, up], ["0", "1", "2", "3"], 0.1) == [[0, 1], [2], [3]]
    # the top view: axes above one another coincide on the screen
    assert merge_labels([[0, 0, 0], [0, 0, 0.6]], [up, up], ["0", "1"], 0.1, top=True) == [[0, 1]]
    assert merge_labels([[0, 0, 0], [0, 0, 0.6]], [up, up], ["0", "1"], 0.1) == [[0], [1]]


def test_near_coincident_frames_get_one_merged_label():
    from dhlab.viz import plot_robot

    # link 2 is 5 mm long: frames 1 and 2 nearly coincide, with parallel axes
    arm = dhlab.Robot.from_dh(a=[0.5, 0.005, 0.4], alpha=[0, 0, 0], d=[0, 0, 0], theta=[0, 0, 0])
    ax = plot_robot(arm, [0.3, 0.0, 0.5])
    texts = {t.get_text() for t in _drawn_labels(ax)}
    assert {"$x_{1,2}$", "$y_{1,2}$", "$z_{1,2}$"} <= texts, texts
    assert sorted(_label_names(ax)) == sorted((c, str(i)) for c in "xyz" for i in range(4))  # each frame once


def test_label_of_an_axis_seen_end_on_leaves_the_origin():
    from dhlab.viz.matplotlib_plots import label_anchor

    # z points at the viewer (its tip projects onto the origin); x right, y up on the screen
    at = label_anchor([100, 100], [100.5, 100], [[130, 100], [100, 130]], (14, 10))
    assert at[0] < 100 and at[1] < 100  # opposite x and y
    assert np.hypot(*(at - 100)) > 7  # clear of the origin by more than half the label
    far = label_anchor([100, 100], [140, 100], [[100, 130]], (14, 10))
    assert far[0] > 140 + 7 and far[1] == 100  # beyond the tip, along the arrow


@pytest.mark.parametrize(
    "name,q,frames",
    [
        ("puma560_mdh", np.radians([20.0, -40.0, 60.0, 0.0, 30.0, 0.0]), [2, 3]),  # notebook 02
        ("cartesian_ppp", [0.4, 0.6, 0.3], True),  # 05, the gantry
        ("irb140", None, [0, 6]),  # 08
        ("puma560", np.radians([0, -30, 30, 20, 0, 10]), [3, 5]),  # 09: theta5 = 0
        ("puma560", "qn", True),
    ],
)
def test_labels_keep_apart_and_off_the_arrows(name, q, frames):
    from dhlab.viz import plot_robot

    robot = dhlab.load_robot(name)
    if q is None:
        q = random_q(robot, np.random.default_rng(5))
    elif isinstance(q, str):
        q = robot.configurations[q]
    ax = plot_robot(robot, q, frames=frames)
    labels = _drawn_labels(ax)
    assert len(labels) >= 3
    boxes = _boxes(labels)
    assert _overlapping(boxes) == []
    centres = np.array([[(b.x0 + b.x1) / 2, (b.y0 + b.y1) / 2] for b in boxes])
    gaps = np.linalg.norm(centres[:, None] - centres[None], axis=-1)[np.triu_indices(len(centres), 1)]
    height = min(b.height for b in boxes)
    assert gaps.min() > height  # no two labels closer than one label height
    P = _arrow_points(ax)
    covered = [
        (t.get_text(), int(np.count_nonzero((P[:, 0] > b.x0) & (P[:, 0] < b.x1) & (P[:, 1] > b.y0) & (P[:, 1] < b.y1))))
        for t, b in zip(labels, boxes)
    ]
    assert sum(c for _, c in covered) <= 1, covered  # at most one arrow point under any label


@pytest.mark.parametrize("make", ["robot", "workspace", "explorer"])
def test_3d_axes_have_few_ticks_that_do_not_overlap(make):
    import matplotlib.pyplot as plt

    from dhlab import widgets
    from dhlab.viz import plot_robot, plot_workspace

    puma = dhlab.load_robot("puma560")
    if make == "robot":
        ax = plot_robot(puma, puma.configurations["qn"])
    elif make == "workspace":
        ax = [a for a in plot_workspace(puma, samples=500).axes if a.name == "3d"][0]
    else:
        ax = widgets.dh_explorer_figure(0.5, 90, 0.3, 30)
    ax.figure.canvas.draw()
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        lo, hi = sorted(axis.get_view_interval())
        ticks = [t for t, at in zip(axis.get_majorticklabels(), axis.get_majorticklocs()) if lo <= at <= hi]
        assert 2 <= len(ticks) <= 6
        assert _overlapping(_boxes(ticks)) == []
    plt.close(ax.figure)

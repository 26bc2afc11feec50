"""dhlab.widgets: every callback is a plain function, tested here without a browser."""

from __future__ import annotations

import numpy as np
import pytest

import dhlab
from dhlab import widgets as W


class RecordingView:
    mode = "iframe"

    def __init__(self, q=None):
        self.shown, self.targets, self.q = [], [], q

    def show(self, q):
        self.shown.append(np.array(q))

    def set_target(self, T):
        self.targets.append(np.array(T))

    def widget(self):
        import ipywidgets

        return ipywidgets.HTML("view")


def test_running_as_notebook_is_false_under_pytest():
    assert W.running_as_notebook is False


@pytest.mark.parametrize("name", ["puma560", "stanford_arm", "cartesian_ppp", "scara"])
def test_slider_specs_follow_limits_in_degrees_and_metres(name):
    robot = dhlab.load_robot(name)
    for spec, (lo, hi), p in zip(W.slider_specs(robot), robot.limits, robot.is_prismatic):
        k = 1.0 if p else 180 / np.pi
        assert spec["unit"] == ("m" if p else "deg")
        assert spec["min"] == pytest.approx(lo * k) and spec["max"] == pytest.approx(hi * k)
        assert spec["min"] <= spec["value"] <= spec["max"]


def test_sliders_and_q_round_trip_on_random_joints():
    robot = dhlab.load_robot("stanford_arm")
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = robot.limits[:, 0] + (robot.limits[:, 1] - robot.limits[:, 0]) * rng.random(robot.n)
        assert np.allclose(W.q_from_sliders(robot, W.sliders_from_q(robot, q)), q)
    with pytest.raises(ValueError, match="6 joints"):
        W.q_from_sliders(robot, [0, 0])


def test_on_joints_moves_the_view_and_reads_out_fk():
    robot = dhlab.load_robot("puma560")
    view = RecordingView()
    q, text = W.on_joints(robot, [10, 20, 30, 40, 50, 60], view)
    assert np.allclose(view.shown[-1], np.radians([10, 20, 30, 40, 50, 60]))
    x, y, z = robot.fk(q)[:3, 3]
    assert f"x = {x:.3f} m" in text and f"z = {z:.3f} m" in text and "roll" in text


@pytest.mark.parametrize("coords", ["cartesian", "cylindrical", "spherical"])
def test_ik_request_converts_degrees_and_keeps_the_coordinate_system(coords):
    req = W.ik_request(coords, 0.5, 30.0, 0.2 if coords != "spherical" else 45.0, 10, 20, 30)
    assert req["coords"] == coords
    assert np.allclose(req["rpy"], np.radians([10, 20, 30]))
    if coords != "cartesian":
        assert req["position"][1] == pytest.approx(np.radians(30.0))
    with pytest.raises(ValueError, match="cartesian, cylindrical, spherical"):
        W.ik_request("polar", 0, 0, 0, 0, 0, 0)


class Sol:
    def __init__(self, q, branch, singular=None):
        self.q, self.branch, self.singular = np.asarray(q, float), branch, singular


class Sols(list):
    reason = None


class StubRobot:
    """Stands in for robot.ik: reachable inside radius 1, else 'out of reach'."""

    n, name = 2, "stub"
    is_prismatic = np.array([False, False])

    def __init__(self):
        self.calls = []

    def check_q(self, q):
        return np.asarray(q, float)

    def ik(self, **kw):
        self.calls.append(kw)
        sols = Sols()
        if np.linalg.norm(kw["position"]) > 1:
            sols.reason = "out of reach by 0.12 m"
        else:
            sols += [Sol([0.1, 0.2], {"elbow": "up"}), Sol([0.3, -0.2], {"elbow": "down"}, "boundary")]
        return sols


def test_ik_choices_and_status_label_each_branch_and_say_unreachable_plainly():
    robot = StubRobot()
    sols = W.on_target(robot, W.ik_request("cartesian", 0.5, 0, 0, 0, 0, 0))
    assert W.ik_status(sols) == "2 solutions; singular: boundary"  # the singular family is named
    assert W.ik_choices(sols) == [("1: elbow up", 0), ("2: elbow down (singular)", 1)]
    far = W.on_target(robot, W.ik_request("cartesian", 2, 0, 0, 0, 0, 0))
    assert W.ik_status(far) == "unreachable: out of reach by 0.12 m"
    assert W.ik_choices(far) == [] and W.ik_table(robot, far) == ""


def test_on_branch_moves_the_view_to_the_chosen_solution():
    sols = StubRobot().ik(position=np.zeros(3))
    view = RecordingView()
    assert np.allclose(W.on_branch(sols, 1, view), [0.3, -0.2])
    assert np.allclose(view.shown[-1], [0.3, -0.2])
    assert W.on_branch(Sols(), None, view) is None


@pytest.mark.parametrize("coords", ["cartesian", "cylindrical", "spherical"])
def test_on_target_marks_the_cartesian_target_and_real_ik_reaches_it(coords):
    robot = dhlab.load_robot("puma560")
    T = robot.fk(np.radians([20, -30, 40, 10, 30, 5]))
    p = T[:3, 3]
    from dhlab.transforms import cylindrical_from_cartesian, rpy_from_matrix, spherical_from_cartesian

    v = {"cartesian": p, "cylindrical": cylindrical_from_cartesian(p), "spherical": spherical_from_cartesian(p)}[coords]
    v = [np.degrees(x) if unit == "deg" else x for x, (_, unit) in zip(v, W.COORDS[coords])]
    req = W.ik_request(coords, *v, *np.degrees(rpy_from_matrix(T[:3, :3])))
    view = RecordingView()
    sols = W.on_target(robot, req, view)
    assert np.allclose(view.targets[-1], T, atol=1e-9)
    assert len(sols) >= 1
    for s in sols:
        assert np.allclose(robot.fk(s.q), T, atol=1e-8)


def test_ik_panel_lists_solutions_and_reports_unreachable_with_a_stub(monkeypatch):
    import dhlab.ik

    class Pose:
        controls = "pose"

    monkeypatch.setattr(dhlab.ik, "classify", lambda robot: Pose())
    robot = StubRobot()
    robot.limits = np.array([[-np.pi, np.pi]] * 2)
    robot.configurations, robot.a, robot.d = {}, np.array([0.5, 0.5]), np.zeros(2)
    robot.tool = np.eye(4)
    robot.fk = lambda q: np.eye(4)
    view = RecordingView()
    panel = W.ik_panel(robot, view, q=[0.0, 0.0])
    assert len(panel.orientation) == 3 and "rpy" in robot.calls[-1]
    assert "2 solutions" in panel.status.value
    assert [o[1] for o in panel.branch.options] == [0, 1]
    panel.branch.value = 1
    assert np.allclose(view.shown[-1], [0.3, -0.2])
    panel.position[0].value = 1.2
    assert "unreachable: out of reach by 0.12 m" in panel.status.value
    assert panel.branch.options == ()


def test_joint_sliders_drive_the_view_and_the_readout():
    robot = dhlab.load_robot("planar_2r")
    view = RecordingView()
    panel = W.joint_sliders(robot, view)
    assert len(panel.sliders) == 2
    panel.sliders[1].value = 90.0
    assert np.allclose(view.shown[-1], [0.0, np.pi / 2])
    assert "y = 1.000 m" in panel.readout.value


def test_joint_sliders_without_a_view_draw_matplotlib():
    import matplotlib.pyplot as plt

    panel = W.joint_sliders(dhlab.load_robot("planar_2r"))
    panel.sliders[0].value = 45.0
    assert "x = 1.414 m" in panel.readout.value
    plt.close("all")


def test_joint_sliders_draw_the_frames_asked_for_and_refuse_unknown_ones(monkeypatch):
    import matplotlib.pyplot as plt

    from dhlab import viz

    drawn = []
    real = viz.plot_robot

    def recording(robot, q, **kw):
        ax = real(robot, q, **kw)
        drawn.append(sorted(t.get_text() for t in ax.texts))
        return ax

    monkeypatch.setattr(viz, "plot_robot", recording)
    scara = dhlab.load_robot("scara")
    panel = W.joint_sliders(scara, frames=[0, 4])
    panel.sliders[0].value = 10.0
    assert drawn and all(labels == sorted(f"${c}_{{{f}}}$" for c in "xyz" for f in "04") for labels in drawn)
    with pytest.raises(ValueError, match="frames: 9 is not a frame"):
        W.joint_sliders(scara, frames=[0, 9])
    plt.close("all")


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_dh_row_transform_matches_the_robot_link(convention):
    rng = np.random.default_rng(6)
    from dhlab.dh import modified_link, standard_link

    link = standard_link if convention == "standard" else modified_link
    for _ in range(10):
        a, d = rng.uniform(-1, 1, 2)
        alpha, theta = rng.uniform(-180, 180, 2)
        assert np.allclose(
            W.dh_row_transform(a, alpha, d, theta, convention), link(a, np.radians(alpha), d, np.radians(theta))
        )
    with pytest.raises(ValueError, match="'standard' or 'modified'"):
        W.dh_row_transform(0, 0, 0, 0, "craig")


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_the_angle_arcs_turn_from_the_old_axes_to_the_new_ones(convention):
    rng = np.random.default_rng(7)
    for _ in range(5):
        a, d = rng.uniform(-1, 1, 2)
        alpha, theta = rng.uniform(-170, 170, 2)
        A = W.dh_row_transform(a, alpha, d, theta, convention)
        (th, th_c, th_name), (al, al_c, al_name) = W._angle_arcs(a, alpha, d, theta, convention, 0.2)
        assert (th_name, al_name) == ("θ", "α")
        x_new, z_new = A[:3, 0], A[:3, 2]
        assert np.allclose(th[-1] - th_c, 0.2 * x_new)  # theta ends on x_i
        assert np.allclose(al[0] - al_c, [0, 0, 0.2])  # alpha starts on z_{i-1}
        assert np.allclose(al[-1] - al_c, 0.2 * z_new)  # and ends on z_i
        assert np.allclose(np.linalg.norm(th - th_c, axis=1), 0.2)


def test_dh_explorer_updates_the_matrix_when_a_slider_moves():
    import matplotlib.pyplot as plt

    panel = W.dh_explorer()
    before = panel.matrix.value
    panel.sliders["theta"].value = 0.0
    assert panel.matrix.value != before
    A = W.dh_row_transform(0.5, 90, 0.3, 0.0)
    assert f"{A[0, 3]: .4f}" in panel.matrix.value
    plt.close("all")


def test_play_ends_at_once_under_test_on_the_last_configuration():
    view = RecordingView()
    Q = np.linspace([0, 0], [1, 2], 50)
    assert W.play(view, Q, fps=1) == 1
    assert np.allclose(view.shown[-1], [1, 2])


# ------------------------------------------------------- sliders start where they are told
def test_joint_sliders_start_at_the_views_pose_even_outside_the_limits():
    robot = dhlab.load_robot("puma560")
    qn = robot.configurations["qn"]  # q3 = 180 deg, outside the Puma's +-135 deg
    view = RecordingView(q=qn)
    panel = W.joint_sliders(robot, view)
    assert [s.value for s in panel.sliders] == pytest.approx(np.degrees(qn).tolist())
    assert np.allclose(view.shown[-1], qn)  # the first update shows qn, not qz
    assert panel.sliders[2].max == pytest.approx(180.0)  # widened to hold the pose asked for
    x, y, z = robot.fk(qn)[:3, 3]
    assert f"z = {z:.3f} m" in panel.readout.value


def test_joint_sliders_start_at_an_explicit_q_before_the_views():
    robot = dhlab.load_robot("planar_2r")
    view = RecordingView(q=np.array([0.1, 0.2]))
    panel = W.joint_sliders(robot, view, q=[0.5, -0.25])
    assert [s.value for s in panel.sliders] == pytest.approx(np.degrees([0.5, -0.25]).tolist())
    assert np.allclose(view.shown[-1], [0.5, -0.25])
    assert np.allclose(W.start_q(robot, view), [0.1, 0.2])
    assert np.allclose(W.start_q(robot), robot.configurations["qz"])
    with pytest.raises(ValueError):
        W.start_q(robot, q=[0.0])


# ------------------------------------------------- the IK panel asks what the class controls
def test_orientation_sliders_follow_what_the_class_controls():
    assert W.orientation_sliders(dhlab.classify(dhlab.load_robot("puma560")).controls) == ("roll", "pitch", "yaw")
    assert W.orientation_sliders(dhlab.classify(dhlab.load_robot("scara")).controls) == ("yaw",)
    assert W.orientation_sliders(dhlab.classify(dhlab.load_robot("planar_3r")).controls) == ("yaw",)
    for name in ("elbow_3r", "planar_2r", "cartesian_ppp", "spherical_rrp"):
        assert W.orientation_sliders(dhlab.classify(dhlab.load_robot(name)).controls) == (), name


def test_ik_request_without_angles_is_position_only_and_half_angles_are_refused():
    assert "rpy" not in W.ik_request("cartesian", 0.1, 0.2, 0.3)
    with pytest.raises(ValueError, match="roll, pitch, yaw"):
        W.ik_request("cartesian", 0.1, 0.2, 0.3, 10, None, None)


def _position_residual(robot, q, p):
    return float(np.linalg.norm(robot.fk(q)[:3, 3] - np.asarray(p, float)))


def test_ik_panel_for_the_elbow_arm_is_position_only_with_four_solutions_and_the_axis_case():
    robot = dhlab.load_robot("elbow_3r")
    view = RecordingView()
    panel = W.ik_panel(robot, view)
    assert panel.controls == "position" and panel.orientation == []
    assert "4 solutions" in panel.status.value and "singular" not in panel.status.value
    p = [s.value for s in panel.position]
    assert len(panel.solutions) == 4
    for s in panel.solutions:
        assert _position_residual(robot, s.q, p) < 1e-9
    assert view.targets[-1].shape == (3,)  # a position target: no orientation drawn
    # onto axis 1 (x = y = 0): the flagged on-axis case, not "orientation differs"
    panel.position[0].value = 0.0
    panel.position[1].value = 0.0
    status = panel.status.value
    assert "singular" in status and "axis 1" in status, status
    assert "orientation" not in status
    assert len(panel.solutions) >= 1
    for s in panel.solutions:
        assert s.singular
        assert _position_residual(robot, s.q, [0.0, 0.0, panel.position[2].value]) < 1e-9


def test_ik_panel_for_the_puma_starts_at_a_generic_pose_with_full_orientation():
    robot = dhlab.load_robot("puma560")
    view = RecordingView()
    panel = W.ik_panel(robot, view)
    assert [s.description for s in panel.orientation] == ["roll (deg)", "pitch (deg)", "yaw (deg)"]
    assert len(panel.solutions) >= 2 and not panel.solutions.singular
    assert "singular" not in panel.status.value
    T = view.targets[-1]
    for s in panel.solutions:
        F = robot.fk(s.q)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) < 1e-9
        assert np.linalg.norm(F[:3, :3] - T[:3, :3]) < 1e-9
    q0 = W.ik_start_pose(robot, panel.controls)
    assert robot.within_limits(q0) and not np.allclose(q0, robot.configurations["qz"])
    # the start target lies on solutions' poses: the view shows one that reaches it
    assert np.linalg.norm(robot.fk(view.shown[-1])[:3, 3] - T[:3, 3]) < 1e-9


def test_ik_panel_for_the_scara_offers_yaw_only_and_reaches_it():
    robot = dhlab.load_robot("scara")
    view = RecordingView()
    panel = W.ik_panel(robot, view)
    assert [s.description for s in panel.orientation] == ["yaw (deg)"]
    panel.orientation[0].value = 40.0
    assert len(panel.solutions) >= 1, panel.status.value
    T = view.targets[-1]
    for s in panel.solutions:
        F = robot.fk(s.q)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) < 1e-9
        yaw = np.degrees(np.arctan2(F[1, 0], F[0, 0]))
        assert yaw == pytest.approx(40.0, abs=1e-7)


def test_ik_status_names_the_singular_family_of_a_singular_target():
    robot = dhlab.load_robot("puma560")
    sols = robot.ik(robot.fk(robot.configurations["qz"]))  # q5 = 0: the wrist is singular
    text = W.ik_status(sols)
    assert "singular" in text and "theta4" in text and "theta6" in text, text


def test_ik_start_pose_is_never_singular_for_the_course_robots():
    for name in ("puma560", "elbow_3r", "stanford_arm", "ur5", "kr5", "irb140", "scara", "planar_2r", "planar_3r"):
        robot = dhlab.load_robot(name)
        controls = dhlab.classify(robot).controls
        q = W.ik_start_pose(robot, controls)
        req, _ = W.target_request(robot, q, controls)
        sols = robot.ik(**req)
        assert robot.within_limits(q) and len(sols) >= 1 and not sols.singular, name


def test_ik_panel_preselects_the_branch_of_its_pose_and_keeps_the_nearest_as_the_target_moves():
    puma = dhlab.load_robot("puma560")
    q = np.array([0.2, 0.3, -0.4, 0.5, 0.7, 0.1])  # notebook 09's pose: not solution 1 of its target
    view = RecordingView()
    panel = W.ik_panel(puma, view, q=q)
    k = panel.branch.value
    assert k != 0 and np.allclose(panel.solutions[k].q, q, atol=1e-9)  # its own branch, not solution 1
    assert np.allclose(view.shown[-1], q, atol=1e-9)
    other = panel.branch.options[-1][1]
    assert other != k
    panel.branch.value = other  # the student picks another branch; a small move of the target keeps it
    chosen = panel.solutions[other].branch
    panel.position[0].value += 0.01
    assert panel.solutions[panel.branch.value].branch == chosen
    assert W.nearest_choice(panel.solutions, view.shown[-1], puma.is_prismatic) == panel.branch.value


def test_ik_panel_of_a_planar_arm_hides_z_and_shows_the_ignored_part_under_the_status():
    robot = dhlab.load_robot("planar_2r")
    view = RecordingView()
    panel = W.ik_panel(robot, view)
    shown = [s.description for s in panel.position if s.layout.display != "none"]
    assert shown == ["x (m)", "y (m)"], shown  # the class ignores z: no z slider offered
    assert "spherical" not in panel.coords.options
    assert panel.notes.value == ""  # the start target lies in the plane: nothing ignored
    panel.coords.value = "cylindrical"
    shown = [s.description for s in panel.position if s.layout.display != "none"]
    assert shown == ["rho (m)", "phi (deg)"], shown
    panel.position[2].value = 0.3  # z set anyway (a script, not the student's slider)
    assert "ignored" in panel.notes.value and "0.3 m" in panel.notes.value, panel.notes.value
    assert "x and y" in panel.notes.value
    for s in panel.solutions:  # the part it controls is reached (oracle: FK in the plane)
        p = robot.fk(s.q)[:3, 3]
        x, y = view.targets[-1][:2]
        assert np.hypot(p[0] - x, p[1] - y) < 1e-9


def test_position_sliders_of_a_planar_class_refuse_spherical_coordinates():
    assert W.position_sliders("xy-phi") == (True, True, False)
    assert W.position_sliders("position", "spherical") == (True, True, True)
    with pytest.raises(ValueError, match="ignores z"):
        W.position_sliders("xy", "spherical")
    with pytest.raises(ValueError, match="ignores z"):
        W.ik_panel(dhlab.load_robot("planar_2r"), RecordingView(), coords="spherical")


def test_ik_panel_of_a_spatial_arm_offers_all_three_position_sliders():
    panel = W.ik_panel(dhlab.load_robot("elbow_3r"), RecordingView())
    assert all(s.layout.display != "none" for s in panel.position)
    assert list(panel.coords.options) == ["cartesian", "cylindrical", "spherical"]


def test_every_controls_code_of_the_classes_has_a_sentence():
    from dhlab.ik.classify import rules
    from dhlab.ik.geometry import Controls

    codes = {c.value for c in Controls}
    assert codes == set(W.CONTROLS_TEXT), codes ^ set(W.CONTROLS_TEXT)
    assert {r["controls"] for r in rules()} <= codes
    assert all(len(text.split()) >= 3 for text in W.CONTROLS_TEXT.values())

"""Joint and Cartesian trajectories, CSV round trips and plots (dhlab.trajectory)."""

import numpy as np
import pytest

import dhlab
from dhlab.trajectory import PROFILES, Trajectory, arc, joint_trajectory, line, slerp, via_trajectory
from dhlab.transforms import pose, rotation_error

PUMA = dhlab.load_robot("puma560")
Q_A = np.radians([0, 30, -60, 0, 40, 0])


def numeric_derivative(y, t):
    return np.gradient(y, t, axis=0, edge_order=2)


@pytest.mark.parametrize("profile", PROFILES)
def test_profiles_start_and_end_at_rest_exactly_at_the_goal(profile):
    q0, q1 = np.array([0.1, -0.2, 0.3]), np.array([1.0, 0.5, -0.7])
    tr = joint_trajectory(q0, q1, 1.5, profile=profile, dt=0.005)
    assert np.array_equal(tr.q[0], q0) and np.array_equal(tr.q[-1], q1)
    assert np.allclose(tr.qd[[0, -1]], 0.0, atol=1e-12)
    assert tr.t[0] == 0.0 and tr.t[-1] == 1.5 and len(tr) == 301


@pytest.mark.parametrize("profile", PROFILES)
def test_velocity_and_acceleration_are_the_derivatives_of_position(profile):
    tr = joint_trajectory([0.0, 0.0], [1.0, -2.0], 2.0, profile=profile, dt=0.001)
    inner = np.zeros(len(tr), bool)
    inner[5:-5] = True
    # central differences are exact only where the acceleration does not switch (trapezoid blends)
    switch = np.zeros(len(tr), bool)
    switch[1:-1] = np.any(np.abs(tr.qdd[2:] - tr.qdd[:-2]) > 0.5 * np.abs(tr.qdd).max(), axis=1)
    smooth = inner & ~switch
    assert np.abs(numeric_derivative(tr.q, tr.t) - tr.qd)[smooth].max() < 1e-4
    assert np.abs(numeric_derivative(tr.qd, tr.t) - tr.qdd)[smooth].max() < 1e-3


def test_quintic_has_zero_acceleration_at_both_ends_and_cubic_does_not():
    quintic = joint_trajectory([0.0], [1.0], 1.0, profile="quintic")
    cubic = joint_trajectory([0.0], [1.0], 1.0, profile="cubic")
    assert np.allclose(quintic.qdd[[0, -1]], 0.0, atol=1e-12)
    assert cubic.qdd[0, 0] == pytest.approx(6.0) and cubic.qdd[-1, 0] == pytest.approx(-6.0)


@pytest.mark.parametrize("profile", ["cubic", "quintic"])
def test_boundary_velocities_are_met(profile):
    tr = joint_trajectory([0.0, 1.0], [1.0, 0.0], 1.0, profile=profile, v0=[0.5, -1.0], v1=[2.0, 0.0])
    assert np.allclose(tr.qd[0], [0.5, -1.0]) and np.allclose(tr.qd[-1], [2.0, 0.0])
    assert np.allclose(tr.q[-1], [1.0, 0.0])


def test_trapezoid_with_amax_never_exceeds_it_and_blends_then_cruises():
    tr = joint_trajectory([0.0, 0.0], [1.0, -0.5], 2.0, profile="trapezoid", amax=2.0)
    assert np.abs(tr.qdd).max() == pytest.approx(2.0)
    cruise = tr.qdd[:, 0] == 0.0
    assert cruise.any() and np.allclose(np.diff(tr.qd[cruise, 0]), 0.0)


def test_trapezoid_with_vmax_caps_the_cruise_speed():
    tr = joint_trajectory([0.0], [1.0], 2.0, profile="trapezoid", vmax=0.6)
    assert tr.qd.max() == pytest.approx(0.6)
    default = joint_trajectory([0.0], [1.0], 2.0, profile="trapezoid")
    assert default.qd.max() == pytest.approx(1.5 * 1.0 / 2.0)  # blends of T/3


def test_trapezoid_minimum_time_uses_the_limits():
    tr = joint_trajectory([0.0, 0.0], [2.0, 0.5], profile="trapezoid", vmax=1.0, amax=2.0)
    assert tr.duration == pytest.approx(2.0 / 1.0 + 1.0 / 2.0)
    assert np.abs(tr.qd).max() <= 1.0 + 1e-12 and np.abs(tr.qdd).max() <= 2.0 + 1e-12


def test_trapezoid_errors_say_what_limit_is_too_small():
    with pytest.raises(ValueError, match=r"joint 1: amax = 0\.1 is too small"):
        joint_trajectory([0.0], [1.0], 1.0, profile="trapezoid", amax=0.1)
    with pytest.raises(ValueError, match=r"joint 2: vmax = 0\.4 cannot move"):
        joint_trajectory([0.0, 0.0], [0.1, 1.0], 2.0, profile="trapezoid", vmax=0.4)
    with pytest.raises(ValueError, match="starts and ends at rest"):
        joint_trajectory([0.0], [1.0], 1.0, profile="trapezoid", v0=1.0)


def test_bad_input_errors_teach():
    with pytest.raises(ValueError, match="unknown profile 'septic'"):
        joint_trajectory([0.0], [1.0], 1.0, profile="septic")
    with pytest.raises(ValueError, match="give a duration"):
        joint_trajectory([0.0], [1.0])
    with pytest.raises(ValueError, match="6 values"):
        joint_trajectory([0.0, 0.0], [1.0, 1.0], 1.0, robot=PUMA)


def test_via_trajectory_passes_every_point_on_time_with_continuous_velocity():
    points = np.array([[0.0, 0.0], [1.0, 0.5], [1.5, 1.5], [0.5, 1.0]])
    times = np.array([0.0, 1.0, 2.5, 3.0])
    tr = via_trajectory(points, times, profile="cubic", dt=0.01)
    for p, t in zip(points, times):
        k = int(np.argmin(np.abs(tr.t - t)))
        assert tr.t[k] == pytest.approx(t) and np.allclose(tr.q[k], p)
    # no velocity jump at the via points: position difference quotients on both sides agree
    fine = via_trajectory(points, times, profile="cubic", dt=0.001)
    h, M = 0.001, np.abs(fine.qdd).max()
    for t in times[1:-1]:
        k = int(np.argmin(np.abs(fine.t - t)))
        left, right = (fine.q[k] - fine.q[k - 1]) / h, (fine.q[k + 1] - fine.q[k]) / h
        assert np.abs(left - fine.qd[k]).max() <= h * M and np.abs(right - fine.qd[k]).max() <= h * M
    assert np.allclose(tr.qd[100], [0.5 * (1.0 + 1 / 3), 0.5 * (0.5 + 2 / 3)])  # Siciliano's heuristic
    stop = via_trajectory(points, times, profile="trapezoid")
    assert np.allclose(stop.qd[100], 0.0)


def test_csv_round_trip_is_bit_exact(tmp_path):
    rng = np.random.default_rng(11)
    q1 = rng.uniform(PUMA.limits[:, 0], PUMA.limits[:, 1])
    tr = joint_trajectory(Q_A, q1, 0.37, profile="cubic", dt=0.01, robot=PUMA)
    tr.q[3, 2] = 1e-300  # awkward values survive too
    tr.qd[4, 1] = -0.0
    tr.to_csv(tmp_path / "t.csv")
    back = Trajectory.from_csv(tmp_path / "t.csv", robot=PUMA)
    assert back.to_dataframe().equals(tr.to_dataframe())
    for name in ("t", "q", "qd", "qdd"):
        assert np.array_equal(getattr(back, name), getattr(tr, name))
    assert np.allclose(back.poses, tr.poses, atol=1e-12)


def test_dataframe_columns_name_every_joint_and_the_pose():
    df = joint_trajectory([0.0, 0.0], [1.0, 1.0], 0.1, robot=dhlab.load_robot("planar_2r")).to_dataframe()
    assert list(df.columns) == ["t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2", "x", "y", "z", "roll", "pitch", "yaw"]
    assert df["x"].iloc[0] == pytest.approx(2.0)


def test_from_csv_rejects_a_file_that_is_not_a_trajectory(tmp_path):
    (tmp_path / "x.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="not a dhlab trajectory CSV"):
        Trajectory.from_csv(tmp_path / "x.csv")
    tr = joint_trajectory([0.0, 0.0], [1.0, 1.0], 0.1)
    tr.to_csv(tmp_path / "two.csv")
    with pytest.raises(ValueError, match="has 2 joints"):
        Trajectory.from_csv(tmp_path / "two.csv", robot=PUMA)


def test_slerp_keeps_a_constant_rate_about_one_axis():
    R0, R1 = dhlab.transforms.matrix_from_rpy([0.1, 0.2, 0.3]), dhlab.transforms.matrix_from_rpy([1.0, -0.5, 2.0])
    s = np.linspace(0, 1, 11)
    R = slerp(R0, R1, s)
    assert np.allclose(R[0], R0) and np.allclose(R[-1], R1)
    steps = rotation_error(R[:-1], R[1:])
    assert np.allclose(steps, rotation_error(R0, R1) / 10)


def test_line_follows_the_straight_line_with_slerped_orientation_on_one_branch():
    T0 = PUMA.fk(Q_A)
    T1 = pose(T0[:3, 3] + [0.0, 0.2, -0.1], R=T0[:3, :3] @ dhlab.transforms.rotx(0.4))
    tr = line(PUMA, T0, T1, 1.0, q0=Q_A)
    P = PUMA.fk(tr.q)
    d = (P[:, :3, 3] - T0[:3, 3]) @ (T1[:3, 3] - T0[:3, 3]) / np.sum((T1[:3, 3] - T0[:3, 3]) ** 2)
    on_line = T0[:3, 3] + d[:, None] * (T1[:3, 3] - T0[:3, 3])
    assert np.abs(P[:, :3, 3] - on_line).max() < 1e-9
    assert np.allclose(tr.q[0], Q_A, atol=1e-9) and np.allclose(P[-1], T1, atol=1e-9)
    assert np.abs(np.diff(tr.q, axis=0)).max() < 0.1  # one branch throughout
    assert np.allclose(tr.poses, P)
    angle = rotation_error(P[:, :3, :3], T0[:3, :3])
    assert np.all(np.diff(angle) >= -1e-12) and angle[-1] == pytest.approx(0.4)


def test_line_out_of_reach_names_the_sample_time_and_reason():
    T0 = PUMA.fk(Q_A)
    T1 = T0.copy()
    T1[:3, 3] += [2.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"sample \d+ \(t = \d\.\d+ s.*out of reach"):
        line(PUMA, T0, T1, 1.0, q0=Q_A)


def test_line_through_a_singularity_is_stopped():
    arm = dhlab.load_robot("planar_2r")
    with pytest.raises(ValueError, match=r"sample \d+ .*(singular|jumps)"):
        line(arm, np.array([1.5, 0.0, 0.0]), np.array([-1.5, 0.0, 0.0]), 1.0, q0=[0.0, 1.0])


def test_line_position_only_for_a_3_joint_arm():
    arm = dhlab.load_robot("elbow_3r")
    q0 = np.radians([10, 40, -70])
    p0 = arm.fk(q0)[:3, 3]
    tr = line(arm, p0, p0 + [0.05, 0.05, -0.05], 0.5, q0=q0)
    assert np.allclose(arm.fk(tr.q[-1])[:3, 3], p0 + [0.05, 0.05, -0.05], atol=1e-9)


def test_arc_stays_on_the_circle_and_ends_at_the_goal():
    arm = dhlab.load_robot("planar_3r")
    q0 = np.radians([30, 45, -60])
    T0 = arm.fk(q0)
    c = T0[:3, 3] + [-0.3, 0.0, 0.0]
    T1 = T0.copy()
    T1[:3, 3] = c + [0.0, 0.3, 0.0]
    tr = arc(arm, T0, T1, c, 1.0, q0=q0)
    r = np.linalg.norm(arm.fk(tr.q)[:, :3, 3] - c, axis=1)
    assert np.allclose(r, 0.3, atol=1e-9)
    assert np.allclose(arm.fk(tr.q[-1]), T1, atol=1e-9)
    with pytest.raises(ValueError, match="equally far"):
        arc(arm, T0, T1, c + [0.05, 0, 0], 1.0)


def test_plots_are_figures_saved_as_png(tmp_path):
    import matplotlib.pyplot as plt

    tr = joint_trajectory(Q_A, np.radians([40, 10, -30, 30, 60, -20]), 1.0, robot=PUMA)
    fig = tr.plot(tmp_path / "joints.png")
    assert len(fig.axes) == 3 and [a.get_ylabel().split("\n")[0] for a in fig.axes] == [
        "position",
        "velocity",
        "acceleration",
    ]
    assert len(fig.axes[0].lines) == PUMA.n
    fig3d = tr.plot_path(tmp_path / "path.png")
    assert (tmp_path / "joints.png").stat().st_size > 5000 and (tmp_path / "path.png").stat().st_size > 5000
    plt.close(fig)
    plt.close(fig3d)


def test_cubic_and_quintic_coefficients_solve_their_boundary_condition_systems():
    from dhlab.trajectory import cubic_coefficients, quintic_coefficients

    q0, v0, q1, v1, T = 0.2, 0.5, 1.4, -0.3, 1.5
    M = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 2, 0, 0, 0],
            [1, T, T**2, T**3, T**4, T**5],
            [0, 1, 2 * T, 3 * T**2, 4 * T**3, 5 * T**4],
            [0, 0, 2, 6 * T, 12 * T**2, 20 * T**3],
        ]
    )
    np.testing.assert_allclose(
        quintic_coefficients(q0, q1, T, v0, v1), np.linalg.solve(M, [q0, v0, 0, q1, v1, 0]), atol=1e-12
    )
    M4 = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [1, T, T**2, T**3], [0, 1, 2 * T, 3 * T**2]])
    np.testing.assert_allclose(cubic_coefficients(q0, q1, T, v0, v1), np.linalg.solve(M4, [q0, v0, q1, v1]), atol=1e-12)


def test_plot_axis_units_are_those_of_the_joints_present():
    """Reader 4 other 11-15: an all-revolute arm's plot said "position (rad | m)"."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    revolute = joint_trajectory([0, 0], [1, 1], duration=1.0, dt=0.1, robot=dhlab.load_robot("planar_2r"))
    fig = revolute.plot()
    assert [ax.get_ylabel() for ax in fig.axes[:3]] == [
        "position\n(rad)",
        "velocity\n(rad/s)",
        "acceleration\n(rad/s²)",
    ]
    plt.close(fig)
    mixed = joint_trajectory([0, 0, 0, 0], [1, 1, 0.1, 1], duration=1.0, dt=0.1, robot=dhlab.load_robot("scara"))
    fig = mixed.plot()
    assert fig.axes[0].get_ylabel() == "position\n(rad | m)"
    plt.close(fig)

"""Cartesian paths from and through singular poses; joint rates from the time law and J."""

import numpy as np
import pytest
from singular_poses import regular_puma_line

import dhlab
from dhlab.trajectory import arc, line


def _pose_error(robot, q, T):
    F = robot.fk(q)
    return max(np.abs(F[:3, 3] - T[:3, 3]).max(), np.abs(F[:3, :3] - T[:3, :3]).max())


def _line_from(name, conf, offset):
    robot = dhlab.load_robot(name)
    T0 = robot.fk(robot.configurations[conf])
    T1 = T0.copy()
    T1[:3, 3] += offset
    return robot, T0, T1


@pytest.mark.parametrize("name, conf, offset", [("puma560", "qs", [0, 0.1, 0]), ("ur5", "home", [0, 0, -0.1])])
def test_a_line_from_a_singular_pose_plans(name, conf, offset):
    robot, T0, T1 = _line_from(name, conf, offset)
    assert robot.ik(T0).singular  # qs: theta5 = 0; home: shoulder, elbow and wrist at once
    traj = line(robot, T0, T1, 2.0)
    assert _pose_error(robot, traj.q[0], T0) < 1e-9 and _pose_error(robot, traj.q[-1], T1) < 1e-9
    assert np.abs(np.diff(traj.q, axis=0)).max() < 0.05  # continuous
    # the quintic starts and ends at rest: exactly zero rates (not np.gradient's 0.045)
    for x in (traj.qd[0], traj.qdd[0], traj.qd[-1], traj.qdd[-1]):
        assert np.all(x == 0.0)
    # and it also starts exactly at the given configuration when asked to
    q0 = robot.configurations[conf]
    traj = line(robot, T0, T1, 2.0, q0=q0)
    np.testing.assert_allclose(traj.q[0], q0, atol=1e-9)


def test_an_arc_from_a_singular_pose_plans():
    robot, T0, T1 = _line_from("puma560", "qs", [0, 0.1, 0])
    center = (T0[:3, 3] + T1[:3, 3]) / 2 + [0, 0, 0.0]
    traj = arc(robot, T0, T1, center, 2.0, axis=[-1, 0, 0])
    assert _pose_error(robot, traj.q[-1], T1) < 1e-9
    assert np.abs(np.diff(traj.q, axis=0)).max() < 0.1


def test_rates_come_from_the_time_law_and_match_the_motion():
    puma, q, T0, T1 = regular_puma_line(turn=0.3)
    for profile in ("quintic", "cubic"):
        traj = line(puma, T0, T1, 1.0, dt=0.001, profile=profile, q0=q)
        # central differences of the samples converge to the same rates (O(dt^2))
        g = np.gradient(traj.q, traj.t, axis=0)
        assert np.abs(g[1:-1] - traj.qd[1:-1]).max() < 1e-4
        gg = np.gradient(traj.qd, traj.t, axis=0)
        assert np.abs(gg[2:-2] - traj.qdd[2:-2]).max() < 1e-3
        # and the end-effector velocity is J qd = the path's: (p1 - p0) s'(t)
        J = puma.jacobian(traj.q)
        v = np.einsum("kij,kj->ki", J[:, :3], traj.qd)
        s_dot = np.linalg.norm(v, axis=1) / np.linalg.norm(T1[:3, 3] - T0[:3, 3])
        np.testing.assert_allclose(v, s_dot[:, None] * (T1[:3, 3] - T0[:3, 3]), atol=1e-9)
    cubic = line(puma, T0, T1, 1.0, dt=0.01, profile="cubic", q0=q)
    assert np.abs(cubic.qdd[0]).max() > 0.01  # the cubic starts with an acceleration


def _wrist_crossing():
    """A line whose wrist passes 1.5 mm from theta5 = 0 (the swing of Siciliano sec. 3.3)."""
    puma = dhlab.load_robot("puma560")
    qa = np.array([0.0, 0.4, -0.3, 0.5, 0.3, 0.1])
    qb = np.array([0.1, 0.5, -0.4, 0.55, -0.3, 0.1])
    return puma, qa, puma.fk(qa), puma.fk(qb)


def test_a_joint_jump_names_the_joint_the_sample_the_singularity_and_max_step():
    puma, qa, Ta, Tb = _wrist_crossing()
    with pytest.raises(ValueError) as err:
        line(puma, Ta, Tb, 2.0, q0=qa)
    msg = str(err.value)
    assert "joint " in msg and "sample " in msg and "max_step=" in msg and "--max-step" in msg
    assert "wrist singularity" in msg
    traj = line(puma, Ta, Tb, 2.0, q0=qa, max_step=2 * np.pi)
    assert _pose_error(puma, traj.q[-1], Tb) < 1e-9


def test_line_plays_in_pybullet_with_small_tracking_error():
    from dhlab.sim import validate

    for name, conf, offset in [("puma560", "qs", [0, 0.1, 0]), ("ur5", "home", [0, 0, -0.1])]:
        robot, T0, T1 = _line_from(name, conf, offset)
        traj = line(robot, T0, T1, 1.0, dt=1 / 120, q0=robot.configurations[conf])
        df = validate(robot, traj)
        assert df["kin_pos_m"].max() < 1e-6, name
        assert df["track_pos_m"].max() < 0.01, (name, df["track_pos_m"].max())


def test_line_command_has_max_step(tmp_path, capsys):
    from dhlab.cli import main

    puma, qa, Ta, Tb = _wrist_crossing()
    args = [
        "line",
        "puma560",
        "--from-xyz",
        *map(str, Ta[:3, 3]),
        "--to-xyz",
        *map(str, Tb[:3, 3]),
        "--rpy",
        *map(str, dhlab.transforms.rpy_from_matrix(Ta[:3, :3])),
        "--rad",
        "--near",
        *map(str, qa),
        "--csv",
        str(tmp_path / "line.csv"),
    ]
    # the same orientation at both ends: a small step limit stops it and says how to raise it
    assert main(args + ["--max-step", "0.001"]) == 1
    err = capsys.readouterr().err
    assert "max_step = 0.001" in err and "--max-step" in err
    assert main(args + ["--max-step", "0.5"]) == 0
    assert (tmp_path / "line.csv").exists()

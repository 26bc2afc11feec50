"""The command line: dhlab urdf, simulate, traj and line."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import dhlab
from dhlab.cli import main
from dhlab.trajectory import Trajectory


def test_urdf_command_writes_a_file_pybullet_loads(tmp_path, capsys):
    import pybullet as p

    out = tmp_path / "puma.urdf"
    assert main(["urdf", "puma560", "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert ET.parse(out).getroot().get("name") == "Puma 560"
    c = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(out), useFixedBase=True, physicsClientId=c)
        assert p.getNumJoints(body, physicsClientId=c) == 13
    finally:
        p.disconnect(c)


def test_urdf_command_for_an_unknown_robot_is_one_clear_line(capsys):
    assert main(["urdf", "no_such_robot"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("dhlab urdf: error: no robot named 'no_such_robot'") and err.count("\n") == 1


def test_traj_takes_degrees_by_default_and_radians_with_rad(tmp_path):
    deg, rad = tmp_path / "deg.csv", tmp_path / "rad.csv"
    assert (
        main(
            [
                "traj",
                "planar_3r",
                "--from",
                "0",
                "0",
                "0",
                "--to",
                "30",
                "45",
                "-60",
                "--duration",
                "1",
                "--csv",
                str(deg),
                "--plot",
                str(tmp_path / "p.png"),
            ]
        )
        == 0
    )
    assert (
        main(
            [
                "traj",
                "planar_3r",
                "--from",
                "0",
                "0",
                "0",
                "--to",
                *map(str, np.radians([30, 45, -60])),
                "--duration",
                "1",
                "--rad",
                "--csv",
                str(rad),
            ]
        )
        == 0
    )
    a, b = Trajectory.from_csv(deg), Trajectory.from_csv(rad)
    assert np.allclose(a.q, b.q, atol=1e-15) and np.allclose(a.q[-1], np.radians([30, 45, -60]))
    assert (tmp_path / "p.png").stat().st_size > 5000


def test_traj_with_the_wrong_number_of_joints_says_so(capsys):
    assert main(["traj", "puma560", "--from", "0", "0", "--to", "1", "1"]) == 1
    assert "--from needs 6 values" in capsys.readouterr().err


def test_simulate_prints_the_largest_errors_and_writes_a_report(tmp_path, capsys):
    csv, report = tmp_path / "t.csv", tmp_path / "report.csv"
    main(["traj", "planar_2r", "--from", "0", "0", "--to", "40", "-30", "--duration", "0.5", "--csv", str(csv)])
    capsys.readouterr()
    assert main(["simulate", "planar_2r", "--csv", str(csv), "--report", str(report)]) == 0
    out = capsys.readouterr().out
    assert "kinematic error" in out and "tracking error" in out and "real-time factor" in out
    import pandas as pd

    df = pd.read_csv(report)
    assert len(df) == 51 and df["kin_pos_all_m"].max() <= 1e-6


def test_simulate_with_gui_and_no_display_fails_clearly(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    csv = tmp_path / "t.csv"
    main(["traj", "planar_2r", "--from", "0", "0", "--to", "10", "10", "--duration", "0.1", "--csv", str(csv)])
    with pytest.raises(RuntimeError, match="needs a display"):
        main(["simulate", "planar_2r", "--csv", str(csv), "--gui"])


def test_line_command_writes_a_straight_line(tmp_path):
    puma = dhlab.load_robot("puma560")
    out = tmp_path / "line.csv"
    assert (
        main(
            [
                "line",
                "puma560",
                "--from-xyz",
                "0.5",
                "-0.1",
                "0.3",
                "--to-xyz",
                "0.5",
                "0.1",
                "0.3",
                "--rpy",
                "0",
                "90",
                "0",
                "--duration",
                "1",
                "--csv",
                str(out),
            ]
        )
        == 0
    )
    tr = Trajectory.from_csv(out, robot=puma)
    P = puma.fk(tr.q)[:, :3, 3]
    assert np.allclose(P[:, 0], 0.5, atol=1e-9) and np.allclose(P[:, 2], 0.3, atol=1e-9)
    assert P[0, 1] == pytest.approx(-0.1) and P[-1, 1] == pytest.approx(0.1)


def test_line_command_out_of_reach_names_the_sample(capsys):
    assert main(["line", "planar_2r", "--from-xyz", "1", "0", "0", "--to-xyz", "3", "0", "0"]) == 1
    assert "sample" in capsys.readouterr().err

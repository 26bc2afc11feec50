"""The command line behaves like a Unix tool: newlines, exit status, quiet broken pipes, progress
on stderr only when asked, units in CSV headers, and angle options that say their convention."""

import argparse
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dhlab
from dhlab.cli import EXIT_CODES, build_parser, main
from dhlab.robot_file import ROBOTS_DIR
from dhlab.trajectory import Trajectory, joint_trajectory

DHLAB = Path(sys.executable).with_name("dhlab")


@pytest.mark.parametrize(
    "argv",
    [
        ["show", "scara"],
        ["fk", "puma560", "qn"],
        ["classify", "ur5"],
        ["classify", "scara_rrp"],
        ["ik", "puma560", "--xyz", "0.5", "-0.15", "0.6", "--rpy", "0", "90", "0", "--all"],
        ["ik", "planar_2r", "--xyz", "5", "0", "0"],
        ["urdf", "planar_2r"],
        ["traj", "planar_2r", "--from", "0", "0", "--to", "10", "20", "--duration", "0.2"],
        ["line", "planar_2r", "--from-xyz", "1.5", "0", "0", "--to-xyz", "1.2", "0.5", "0", "--duration", "0.2"],
    ],
)
def test_every_output_ends_with_a_newline(argv, capsys):
    main(argv)
    out, err = capsys.readouterr()
    assert out and out.endswith("\n") and not out.endswith("\n\n\n")
    assert err == "" or err.endswith("\n")


def test_new_output_ends_with_a_newline_even_when_input_ends_mid_question(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", io.StringIO("half a robot\n"))
    assert main(["new"]) == 1
    assert capsys.readouterr().out.endswith("nothing was written.\n")


def test_ik_exits_1_when_there_is_no_solution_and_0_when_there_is(capsys):
    assert main(["ik", "planar_2r", "--xyz", "5", "0", "0"]) == 1
    assert "no solution:" in capsys.readouterr().out
    assert main(["ik", "planar_2r", "--xyz", "1", "1", "0"]) == 0
    assert "elbow=up" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args", [[], ["--no-such-option"], ["ik"], ["ik", "puma560"], ["fk"], ["traj", "puma560", "--from", "0"]]
)
def test_bad_usage_exits_2_with_the_usage_on_stderr(args):
    res = subprocess.run([str(DHLAB), *args], capture_output=True, text=True, timeout=60)
    assert res.returncode == EXIT_CODES["bad usage"] == 2, res.stdout + res.stderr
    assert res.stdout == "" and "usage: dhlab" in res.stderr and res.stderr.endswith("\n")


def test_an_error_exits_1_with_one_line_on_stderr():
    res = subprocess.run([str(DHLAB), "show", "no_such_robot"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 1 and res.stdout == ""
    assert res.stderr.startswith("dhlab show: error: no robot named 'no_such_robot'") and res.stderr.count("\n") == 1
    assert "puma560" in res.stderr  # the known robots are listed


@pytest.mark.parametrize(
    "argv, code", [(["show", "puma560"], 141), (["urdf", "puma560"], 141), (["--help"], 0)]
)  # (argparse itself ignores a failed write)
def test_a_closed_pipe_ends_quietly(argv, code):
    """As in ``dhlab ... | head``: the reader is gone before dhlab writes (closed before the child
    has even started), so the first write fails with EPIPE every time."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        res = subprocess.run([str(DHLAB), *argv], stdout=write_end, stderr=subprocess.PIPE, text=True, timeout=60)
    finally:
        os.close(write_end)
    assert res.stderr == ""  # no BrokenPipeError traceback, no "Exception ignored" note
    assert res.returncode == code and EXIT_CODES["broken pipe"] == 141


def test_a_pipe_closed_after_the_first_line_ends_quietly():
    proc = subprocess.Popen([str(DHLAB), "urdf", "puma560"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = proc.stdout.readline()
    proc.stdout.close()  # like head -1
    err = proc.stderr.read()
    code = proc.wait(timeout=60)
    assert first.startswith(b"<?xml") or first.startswith(b"<robot")
    assert b"Traceback" not in err and b"BrokenPipeError" not in err
    assert code in (0, 141)  # 0 when the whole URDF fitted in the pipe before it closed


def _traj_csv(tmp_path):
    csv = tmp_path / "t.csv"
    assert (
        main(
            [
                "traj",
                "scara_rrp",
                "--from",
                "0",
                "0",
                "0",
                "--to",
                "30",
                "20",
                "0.1",
                "--duration",
                "2",
                "--csv",
                str(csv),
            ]
        )
        == 0
    )
    return csv


def test_simulate_prints_progress_only_with_v(tmp_path, capsys):
    csv = tmp_path / "p.csv"
    assert (
        main(["traj", "planar_2r", "--from", "0", "0", "--to", "40", "-30", "--duration", "2", "--csv", str(csv)]) == 0
    )
    capsys.readouterr()
    assert main(["simulate", "planar_2r", "--csv", str(csv)]) == 0
    quiet = capsys.readouterr()
    assert quiet.err == "" and "kinematic error" in quiet.out
    assert main(["-v", "simulate", "planar_2r", "--csv", str(csv)]) == 0
    loud = capsys.readouterr()
    assert "201/201 samples (100%)" in loud.err and "samples (" not in loud.out


def test_traj_csv_header_carries_the_units(tmp_path):
    csv = _traj_csv(tmp_path)
    header = csv.read_text().splitlines()[0].split(",")
    assert header == [
        "t_s",
        "q1_rad",
        "q2_rad",
        "q3_m",
        "qd1_rad_s",
        "qd2_rad_s",
        "qd3_m_s",
        "qdd1_rad_s2",
        "qdd2_rad_s2",
        "qdd3_m_s2",
        "x_m",
        "y_m",
        "z_m",
        "roll_rad",
        "pitch_rad",
        "yaw_rad",
    ]
    robot = dhlab.load_robot("scara_rrp")
    back = Trajectory.from_csv(csv, robot=robot)
    assert back.joint_types == "RRP" and back.q[-1].tolist() == pytest.approx([np.radians(30), np.radians(20), 0.1])


def test_line_csv_header_carries_the_units(tmp_path):
    csv = tmp_path / "l.csv"
    assert (
        main(
            [
                "line",
                "planar_2r",
                "--from-xyz",
                "1.5",
                "0",
                "0",
                "--to-xyz",
                "1.2",
                "0.5",
                "0",
                "--duration",
                "0.5",
                "--csv",
                str(csv),
            ]
        )
        == 0
    )
    assert csv.read_text().startswith("t_s,q1_rad,q2_rad,qd1_rad_s,qd2_rad_s,qdd1_rad_s2,qdd2_rad_s2,x_m,y_m,z_m,")


def test_csv_round_trip_is_bit_exact_with_new_and_old_headers(tmp_path):
    robot = dhlab.load_robot("cylindrical_rpp")
    tr = joint_trajectory([0.1, 0.2, 0.3], [1.0 / 3.0, 0.7, 0.1], 1.3, dt=0.01, robot=robot)
    new = tmp_path / "new.csv"
    tr.to_csv(new)
    old = tmp_path / "old.csv"  # what dhlab wrote before the units (students have such files)
    tr.to_dataframe().to_csv(old, index=False, float_format="%.17g", lineterminator="\n")
    assert old.read_text().startswith("t,q1,q2,q3,qd1,")
    for path in (new, old):
        back = Trajectory.from_csv(path)
        for name in ("t", "q", "qd", "qdd", "xyz_rpy"):
            assert np.array_equal(getattr(back, name), getattr(tr, name)), (path.name, name)
    assert Trajectory.from_csv(new).joint_types == "RPP" and Trajectory.from_csv(old).joint_types is None
    # a trajectory read from an old file and written again gets the units of its robot
    again = tmp_path / "again.csv"
    Trajectory.from_csv(old, robot=robot).to_csv(again)
    assert again.read_text() == new.read_text()


def test_csv_with_wrong_units_says_which_column_and_what_to_write(tmp_path):
    robot = dhlab.load_robot("cylindrical_rpp")
    tr = joint_trajectory([0.1, 0.2, 0.3], [0.2, 0.7, 0.1], 0.1, dt=0.05, robot=robot)
    path = tmp_path / "t.csv"
    tr.to_csv(path)
    text = path.read_text()
    bad = tmp_path / "bad.csv"
    bad.write_text(text.replace("q2_m,", "q2_deg,", 1))
    with pytest.raises(ValueError, match=r"column q2_deg: the unit of q2 is rad \(revolute joint\) or m"):
        Trajectory.from_csv(bad)
    bad.write_text(text.replace("t_s,", "t_ms,", 1))
    with pytest.raises(ValueError, match=r"column t_ms: t is in s, write t_s"):
        Trajectory.from_csv(bad)
    bad.write_text(text.replace("qd2_m_s,", "qd2_rad_s,", 1))
    with pytest.raises(ValueError, match="the columns of joint 2 disagree on its type"):
        Trajectory.from_csv(bad)
    with pytest.raises(ValueError, match=r"joint types RPP, but .* has RRR"):
        Trajectory.from_csv(path, robot=dhlab.load_robot("elbow_3r"))


def _options():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for command, p in sub.choices.items():
        for action in p._actions:
            yield command, action


ANGLE_DESTS = {"rpy", "q", "q_from", "q_to", "near", "xyz"}


def test_every_angle_option_says_its_unit_and_rpy_its_convention():
    seen = set()
    for command, action in _options():
        if action.dest not in ANGLE_DESTS:
            continue
        seen.add((command, action.dest))
        text = (action.help or "").lower()
        assert "degree" in text and ("radian" in text or "--rad" in text), (command, action.dest, action.help)
        if action.dest == "rpy":
            assert "about the fixed x, y, z axes" in text and "rz(yaw) ry(pitch) rx(roll)" in text
    assert {("ik", "rpy"), ("line", "rpy"), ("fk", "q"), ("traj", "q_from"), ("line", "near"), ("ik", "xyz")} <= seen


def test_rpy_help_matches_what_the_code_does(capsys):
    """--rpy 90 0 0 is a roll of 90 degrees about the fixed x axis: R = Rx(90 deg)."""
    from dhlab.transforms import matrix_from_rpy, rotx

    assert np.allclose(matrix_from_rpy(np.radians([90, 0, 0])), rotx(np.pi / 2))
    assert np.allclose(
        matrix_from_rpy(np.radians([10, 20, 30])),
        dhlab.transforms.rotz(np.radians(30)) @ dhlab.transforms.roty(np.radians(20)) @ rotx(np.radians(10)),
    )


def test_new_writes_to_the_current_folder_by_default(monkeypatch, capsys, tmp_path):
    monkeypatch.chdir(tmp_path)
    before = sorted(p.name for p in ROBOTS_DIR.iterdir())
    answers = ["My Arm", "standard", "1", "revolute", "0.5", "0", "0", "0", "", ""]
    monkeypatch.setattr(sys, "stdin", io.StringIO("".join(a + "\n" for a in answers)))
    assert main(["new"]) == 0
    out = capsys.readouterr().out
    assert (tmp_path / "my_arm.yaml").exists() and dhlab.load_robot(tmp_path / "my_arm.yaml").a.tolist() == [0.5]
    assert f"wrote {tmp_path / 'my_arm.yaml'}" in out and "dhlab show my_arm.yaml" in out
    assert sorted(p.name for p in ROBOTS_DIR.iterdir()) == before  # nothing written into the package

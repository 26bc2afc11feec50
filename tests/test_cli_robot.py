"""The robot commands of the CLI: dhlab show, dhlab fk, dhlab new (fed through standard input)."""

import io
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dhlab
from dhlab.cli import main

DHLAB = Path(sys.executable).with_name("dhlab")


def _numbers_after(out, label):
    line = next(ln for ln in out.splitlines() if ln.startswith(label))
    return [float(v) for v in line[len(label) :].split()[:3]]


def test_show_prints_table_limits_source_and_configurations(capsys):
    assert main(["show", "stanford_arm"]) == 0
    out = capsys.readouterr().out
    assert "Stanford arm: 6 joints, RRPRRR, standard DH" in out
    assert "prismatic" in out and "1.27" in out and "-170" in out
    assert "AIM-177" in out  # the source
    assert "tool:" in out and "0.263" in out
    assert "qz: [0, 0, 0.5, 0, 0, 0]" in out


def test_show_unknown_robot_is_one_clear_error(capsys):
    assert main(["show", "no_such_robot"]) == 1
    err = capsys.readouterr().err
    assert "no robot named 'no_such_robot'" in err and "puma560" in err


def test_fk_in_degrees_matches_robot_fk(capsys):
    robot = dhlab.load_robot("puma560")
    q_deg = [10, -20, 30, -40, 50, -60]
    assert main(["fk", "puma560", *map(str, q_deg)]) == 0
    out = capsys.readouterr().out
    T = robot.fk(np.radians(q_deg))
    np.testing.assert_allclose(_numbers_after(out, "xyz (m):"), T[:3, 3], atol=1e-6)
    rpy = np.radians(_numbers_after(out, "rpy (deg):"))
    np.testing.assert_allclose(dhlab.transforms.matrix_from_rpy(rpy), T[:3, :3], atol=1e-5)


def test_fk_rad_and_prismatic_metres(capsys):
    robot = dhlab.load_robot("stanford_arm")
    q = [0.1, -0.2, 0.5, 0.3, 0.4, -0.5]
    assert main(["fk", "stanford_arm", "--rad", *map(str, q)]) == 0
    out = capsys.readouterr().out
    np.testing.assert_allclose(_numbers_after(out, "xyz (m):"), robot.fk(q)[:3, 3], atol=1e-6)
    assert "0.5 m" in out


def test_fk_accepts_a_configuration_name(capsys):
    assert main(["fk", "puma560", "qn"]) == 0
    out = capsys.readouterr().out
    np.testing.assert_allclose(_numbers_after(out, "xyz (m):"), [0.596303, -0.15005, 0.657476], atol=1e-6)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["fk", "puma560", "1", "2"], "has 6 joints"),
        (["fk", "planar_2r", "1", "abc"], "joint 2: 'abc' is not a number"),
        (["fk", "planar_2r", "1", "nan"], "not a finite number"),
    ],
)
def test_fk_bad_q_is_one_clear_error(capsys, argv, message):
    assert main(argv) == 1
    assert message in capsys.readouterr().err


def test_fk_as_a_subprocess_with_negative_angles():
    res = subprocess.run([str(DHLAB), "fk", "planar_2r", "90", "-90"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    np.testing.assert_allclose(_numbers_after(res.stdout, "xyz (m):"), [1.0, 1.0, 0.0], atol=1e-6)


# ---------------------------------------------------------------------------- new


def _run_new(monkeypatch, capsys, answers):
    monkeypatch.setattr(sys, "stdin", io.StringIO("".join(a + "\n" for a in answers)))
    code = main(["new"])
    return code, capsys.readouterr().out


def _scara_answers(path):
    return [
        "Test SCARA",
        "standard",
        "3",
        "revolute",
        "0.4",
        "0",
        "0.3",
        "0",
        "-150 150",
        "r",
        "0.25",
        "180",
        "0",
        "0",
        "",
        "prismatic",
        "0",
        "0",
        "0",
        "0",
        "0 0.2",
        str(path),
    ]


def test_new_with_valid_answers_writes_a_loadable_robot(monkeypatch, capsys, tmp_path):
    path = tmp_path / "scara.yaml"
    code, out = _run_new(monkeypatch, capsys, _scara_answers(path))
    assert code == 0, out
    robot = dhlab.load_robot(path)
    assert robot.name == "Test SCARA" and robot.joint_types == "RRP" and robot.convention == "standard"
    np.testing.assert_allclose(robot.a, [0.4, 0.25, 0])
    np.testing.assert_allclose(robot.alpha, [0, math.pi, 0])
    np.testing.assert_allclose(
        robot.limits, [[-150 * math.pi / 180, 150 * math.pi / 180], [-math.pi, math.pi], [0, 0.2]]
    )
    assert "angle: deg" in path.read_text()  # the file keeps the units of the questions
    assert f"wrote {path}" in out


def test_new_asks_again_after_invalid_answers(monkeypatch, capsys, tmp_path):
    path = tmp_path / "two.yaml"
    answers = [
        "",
        "Two",
        "craig",
        "modified",
        "0",
        "seven",
        "7",
        "2",
        "spherical",
        "revolute",
        "one",
        "1",
        "inf",
        "0",
        "0",
        "0",
        "90 -90",
        "10",
        "-90 90",
        "",
        "1",
        "0",
        "0",
        "0",
        "",
        str(path),
    ]
    code, out = _run_new(monkeypatch, capsys, answers)
    assert code == 0, out
    for message in [
        "the name must not be empty",
        "'craig' is not one of: standard, modified",
        "the number of links must be 1 to 6, got 0",
        "'seven' is not a whole number",
        "got 7",
        "'spherical' is not one of: revolute, prismatic",
        "'one' is not a number",
        "'inf' is not a finite number",
        "limits [90, -90] are reversed",
        "give two numbers, min and max in deg",
    ]:
        assert message in out
    assert out.count("please try again") == 10
    robot = dhlab.load_robot(path)
    assert robot.convention == "modified" and robot.n == 2
    np.testing.assert_allclose(robot.limits[0], np.radians([-90, 90]))


def test_new_does_not_overwrite_without_asking(monkeypatch, capsys, tmp_path):
    path = tmp_path / "taken.yaml"
    path.write_text("keep me\n")
    other = tmp_path / "other.yaml"
    answers = _scara_answers(path) + ["n", str(other)]
    code, out = _run_new(monkeypatch, capsys, answers)
    assert code == 0 and "exists; overwrite it?" in out
    assert path.read_text() == "keep me\n"
    assert dhlab.load_robot(other).n == 3


def test_new_overwrites_when_told_yes(monkeypatch, capsys, tmp_path):
    path = tmp_path / "taken.yaml"
    path.write_text("old\n")
    code, _ = _run_new(monkeypatch, capsys, _scara_answers(path) + ["y"])
    assert code == 0 and dhlab.load_robot(path).joint_types == "RRP"


def test_new_ends_cleanly_on_end_of_input_and_writes_nothing(monkeypatch, capsys, tmp_path):
    answers = _scara_answers(tmp_path / "never.yaml")[:-5]
    code, out = _run_new(monkeypatch, capsys, answers)
    assert code == 1
    assert "input ended before the robot was complete; nothing was written." in out
    assert list(tmp_path.iterdir()) == []


def test_new_as_a_subprocess_with_piped_input(tmp_path):
    path = tmp_path / "piped.yaml"
    stdin = "".join(a + "\n" for a in _scara_answers(path))
    res = subprocess.run([str(DHLAB), "new"], input=stdin, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    robot = dhlab.load_robot(path)
    np.testing.assert_allclose(robot.fk([0, 0, 0.1])[:3, 3], [0.65, 0, 0.2], atol=1e-12)

"""Units at the edge (dhlab.units): robot files must say their units, and values that look like
degrees where radians are expected give a DegreesWarning that names the fix."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from support import ROBOT_NAMES
from test_robot import GOOD  # the two-joint robot file of the malformed-file tests

import dhlab
from dhlab.robot_file import find_robot_file
from dhlab.units import DegreesWarning

HINT = r"radians expected; did you mean np\.radians\("


@pytest.fixture
def puma():
    return dhlab.load_robot("puma560")


# ------------------------------------------------------------------ robot files
def test_degrees_warning_is_a_user_warning_exported_by_dhlab():
    assert dhlab.DegreesWarning is DegreesWarning and issubclass(DegreesWarning, UserWarning)


def test_robot_file_without_units_is_refused_with_the_fix(tmp_path):
    path = tmp_path / "nounits.yaml"
    path.write_text(GOOD.replace("units: {length: m, angle: deg}\n", ""))
    with pytest.raises(
        dhlab.RobotFileError,
        match=r"field 'units' is missing; add a line such as units: "
        r"\{length: m, angle: deg\}",
    ) as exc:
        dhlab.load_robot(path)
    assert str(path) in str(exc.value)


@pytest.mark.parametrize("units,missing", [("{length: m}", "angle"), ("{angle: deg}", "length")])
def test_robot_file_with_half_the_units_is_refused(tmp_path, units, missing):
    path = tmp_path / "half.yaml"
    path.write_text(GOOD.replace("{length: m, angle: deg}", units))
    with pytest.raises(dhlab.RobotFileError, match=rf"units\.{missing} is missing"):
        dhlab.load_robot(path)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_every_shipped_robot_file_states_its_units_and_loads_quietly(name):
    import yaml

    path = find_robot_file(name)
    data = yaml.safe_load(path.read_text())
    assert set(data["units"]) == {"length", "angle"}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = dhlab.load_robot(path)
        for q in robot.configurations.values():
            robot.fk(q)


def test_radian_file_with_alpha_in_degrees_warns(tmp_path):
    path = tmp_path / "rad.yaml"
    path.write_text(
        GOOD.replace("angle: deg", "angle: rad")
        .replace("limits: [-90, 90]", "limits: [-1, 1]")
        .replace("a: 1, alpha: 0", "a: 1, alpha: 90")
    )
    with pytest.warns(
        DegreesWarning, match=r"joint 1: alpha = 90 is more than one turn.*" + HINT + r".*units: \{angle: deg\}"
    ):
        dhlab.load_robot(path)


def test_degree_file_with_limits_beyond_a_turn_is_quiet(tmp_path):
    path = tmp_path / "wide.yaml"  # ABB IRB 140 axis 6: ±400°, in a degree table: not a units mistake
    path.write_text(GOOD.replace("limits: [-90, 90]", "limits: [-400, 400]"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert dhlab.load_robot(path).limits[0, 1] == pytest.approx(np.radians(400))


def test_degree_file_with_limits_of_exactly_a_turn_is_quiet(tmp_path):
    path = tmp_path / "turn.yaml"
    path.write_text(GOOD.replace("limits: [-90, 90]", "limits: [-360, 360]"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert dhlab.load_robot(path).limits[0, 1] == pytest.approx(2 * np.pi)


# ------------------------------------------------------------------- from_dh
def test_from_dh_with_alpha_in_degrees_warns():
    with pytest.warns(DegreesWarning, match=r"3R: joint 1: alpha = 90 is more than one turn.*" + HINT + r"90\)"):
        dhlab.Robot.from_dh(a=[0, 0.4, 0.4], alpha=[90, 0, 0], d=[0.5, 0, 0], theta=[0, 0, 0], name="3R")


def test_from_dh_with_a_theta_offset_in_degrees_warns():
    with pytest.warns(DegreesWarning, match=r"joint 2: theta = -90 is more than one turn"):
        dhlab.Robot.from_dh(a=[1, 1], alpha=[0, 0], d=[0, 0], theta=[0, -90])


def test_from_dh_with_limits_wider_than_a_turn_warns_but_a_full_turn_is_quiet():
    wide = 2 * np.pi * 1.5
    with pytest.warns(
        DegreesWarning,
        match=r"joint 2 \(revolute\): limits \[-9.42478, 9.42478\] rad are "
        r"wider than ±360°",
    ):
        dhlab.Robot.from_dh(a=[1, 1], alpha=[0, 0], d=[0, 0], theta=[0, 0], limits=[[-1, 1], [-wide, wide]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        dhlab.Robot.from_dh(
            a=[1, 1], alpha=[0, 0], d=[0, 0], theta=[0, 0], limits=[[-2 * np.pi, 2 * np.pi], [-np.pi, np.pi]]
        )


def test_prismatic_lengths_beyond_two_pi_metres_are_not_angles():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = dhlab.Robot.from_dh(
            a=[0, 0],
            alpha=[0, 0],
            d=[0, 0],
            theta=[0, 0],
            types="RP",
            limits=[[-3, 3], [0, 10]],
            configurations={"far": [0.5, 9.0]},
        )
        robot.fk([0.5, 9.0])
        robot.fk(np.array([[0.5, 9.0], [-0.5, 8.0]]))
        robot.frames([0.5, 9.0])


# ------------------------------------------------------------- joint values
def test_fk_of_degrees_warns_and_shows_the_fix(puma):
    with pytest.warns(
        DegreesWarning,
        match=r"q: revolute joint 2 = 45, joint 3 = 180, joint 5 = 45: more than two turns.*"
        + HINT
        + r"\[0, 45, 180, 0, 45, 0\]\)\?",
    ):
        puma.fk([0, 45, 180, 0, 45, 0])


def test_fk_batch_of_degrees_warns(puma):
    Q = np.zeros((5, 6))
    Q[3, 1] = 90.0
    with pytest.warns(DegreesWarning, match=r"revolute joint 2 reaches 90: .*" + HINT + r"q\)"):
        puma.fk(Q)


def test_frames_of_degrees_warns(puma):
    with pytest.warns(DegreesWarning, match=r"revolute joint 5 = -30: .*" + HINT):
        puma.frames([0, 0, 0, 0, -30, 0])


def test_joint_values_up_to_two_turns_are_quiet_as_ik_returns_them_unwrapped(puma):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        puma.fk([0, 0, 0, 2.5 * np.pi, 0, -3.9 * np.pi])  # e.g. q6 = 8.69 from ik(limits=False)
        for s in puma.ik(puma.fk([0.1, 0.5, -0.3, 0.0, 1e-9, 0.1]), limits=False):
            puma.fk(s.q)
    with pytest.warns(DegreesWarning, match=r"revolute joint 6 = 12.6: "):
        puma.fk([0, 0, 0, 0, 0, 12.6])


def test_ik_near_in_degrees_warns(puma):
    T = puma.fk([0.1, 0.5, -0.3, 0.2, 0.4, 0.1])
    with pytest.warns(DegreesWarning, match=r"near: revolute joint 2 = 30: .*" + HINT):
        puma.ik(T, near=[0, 30, 0, 0, 0, 0])


def test_the_warning_points_at_the_callers_line(puma):
    with pytest.warns(DegreesWarning) as record:
        puma.fk([0, 90, 0, 0, 0, 0])
    assert record[0].filename == __file__


def test_a_mixed_revolute_prismatic_robot_checks_only_revolute_values():
    stanford = dhlab.load_robot("stanford_arm")  # RRPRRR: joint 3 slides
    q = np.array([0.1, 0.2, 0.5, 0.0, 0.3, 0.0])
    with pytest.warns(DegreesWarning, match=r"revolute joint 4 = 20: "):
        stanford.fk(q + [0, 0, 0, 20, 0, 0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        stanford.fk(q + [0, 0, 14.0, 0, 0, 0])  # 14.5 m of slide is not an angle


# ---------------------------------------------------------------- IK targets
def test_ik_rpy_in_degrees_warns(puma):
    with pytest.warns(
        DegreesWarning, match=r"rpy = \[0, 90, 0\]: 90 is more than one turn.*" + HINT + r"\[0, 90, 0\]\)"
    ):
        puma.ik(position=[0.5, 0.1, 0.4], rpy=[0, 90, 0])


def test_ik_zyz_and_cylindrical_angle_in_degrees_warn(puma):
    with pytest.warns(DegreesWarning, match=r"zyz = \[30, 0, 0\]"):
        puma.ik(position=[0.5, 0.1, 0.4], zyz=[30, 0, 0])
    scara = dhlab.load_robot("scara")
    with pytest.warns(DegreesWarning, match=r"position phi \(cylindrical\) = \[45\]"):
        scara.ik(position=[0.5, 45, 0.2], coords="cylindrical")


# ------------------------------------------------------------ radians: quiet
def test_ordinary_radian_input_gives_no_warning(puma):
    rng = np.random.default_rng(11)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Q = rng.uniform(puma.limits[:, 0], puma.limits[:, 1], size=(50, 6))
        puma.fk(Q)
        for q in Q[:5]:
            T = puma.fk(q)
            puma.frames(q)
            puma.ik(T, near=q)
        puma.fk([2 * np.pi, -4 * np.pi, 0, 0, 0, 0])  # up to two turns is still radians
        puma.ik(position=[0.5, 0.1, 0.4], rpy=[np.pi, -np.pi / 2, 2 * np.pi], limits=False)
        dhlab.load_robot("scara").ik(position=[0.5, -np.pi, 0.2], coords="cylindrical")
        dhlab.Robot.from_dh(a=[0, 0.4, 0.4], alpha=[np.pi / 2, 0, 0], d=[0.5, 0, 0], theta=[0, -np.pi / 2, 0])
        puma.to_standard()
        dhlab.load_robot("puma560_mdh").to_standard()


def test_a_joint_whose_limits_pass_one_turn_may_use_them_and_warns_beyond():
    irb = dhlab.load_robot("irb140")  # axis 6 turns ±400°
    q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, np.radians(390)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        irb.fk(q)
        irb.fk(np.tile(q, (3, 1)))
    with pytest.warns(DegreesWarning, match=r"revolute joint 6 = 13.8"):
        irb.fk(q + [0, 0, 0, 0, 0, 7.0])


def test_the_warning_names_each_joint_with_its_own_value_never_the_largest_for_all(puma):
    with pytest.warns(DegreesWarning) as record:
        puma.fk([0, -20, 0, 0, 45, 90])
    text = str(record[0].message)
    assert "joint 2 = -20, joint 5 = 45, joint 6 = 90:" in text, text
    Q = np.zeros((3, 6))
    Q[0, 2], Q[2, 2], Q[1, 4] = 30.0, -60.0, 15.0
    with pytest.warns(DegreesWarning) as record:
        puma.fk(Q)
    text = str(record[0].message)
    assert "joint 3 reaches -60, joint 5 reaches 15:" in text, text

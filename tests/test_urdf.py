"""URDF export: every robot loads in PyBullet and matches dhlab's FK frame by frame."""

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from support import ROBOT_NAMES as ROBOTS

import dhlab
from dhlab.sim import Simulation, pose_errors
from dhlab.urdf import frame_link_indices


def random_q(robot, rng, size=None):
    return rng.uniform(robot.limits[:, 0], robot.limits[:, 1], size=(size, robot.n) if size else None)


@pytest.mark.parametrize("name", ROBOTS)
def test_every_robot_matches_fk_frame_by_frame_in_pybullet(name):
    robot = dhlab.load_robot(name)
    rng = np.random.default_rng(sum(map(ord, name)))
    with Simulation(robot) as sim:
        assert sim.link_names[: robot.n + 1] == [f"frame_{i}" for i in range(robot.n + 1)]
        for q in random_q(robot, rng, 4):
            sim.set_q(q)
            ep, er = pose_errors(sim.link_poses(), robot.frames(q, tool=True)[: len(sim.link_indices)])
            assert ep.max() <= 1e-6 and er.max() <= 1e-6, (q, ep, er)


def test_last_link_is_the_tool_when_there_is_one():
    stanford, puma = dhlab.load_robot("stanford_arm"), dhlab.load_robot("puma560")
    with Simulation(stanford) as sim:
        assert sim.link_names[-1] == "tool" and len(sim.link_indices) == stanford.n + 2
    with Simulation(puma) as sim:
        assert sim.link_names[-1] == f"frame_{puma.n}" and len(sim.link_indices) == puma.n + 1


def test_modified_dh_link_index_is_the_frame_index():
    assert frame_link_indices(dhlab.load_robot("puma560_mdh")) == list(range(7))
    assert frame_link_indices(dhlab.load_robot("puma560")) == [0, 2, 4, 6, 8, 10, 12]


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_random_dh_tables_with_base_and_tool_match_fk(convention):
    rng = np.random.default_rng(7 if convention == "standard" else 8)
    for trial in range(4):
        n = int(rng.integers(1, 7))
        types = "".join(rng.choice(["R", "P"], size=n))
        limits = np.where(np.array(list(types))[:, None] == "P", [-0.3, 0.4], [-3.0, 3.0])
        base = dhlab.transforms.pose(rng.normal(size=3) * 0.2, rpy=rng.uniform(-3, 3, 3))
        tool = dhlab.transforms.pose(rng.normal(size=3) * 0.1, rpy=rng.uniform(-3, 3, 3))
        robot = dhlab.Robot.from_dh(
            rng.normal(size=n) * 0.3,
            rng.uniform(-np.pi, np.pi, n),
            rng.normal(size=n) * 0.3,
            rng.uniform(-np.pi, np.pi, n),
            types=types,
            convention=convention,
            limits=limits,
            base=base,
            tool=tool,
            name=f"random {trial}",
        )
        with Simulation(robot) as sim:
            for q in random_q(robot, rng, 3):
                sim.set_q(q)
                ep, er = pose_errors(sim.link_poses(), robot.frames(q, tool=True))
                assert ep.max() <= 1e-6 and er.max() <= 1e-6, (types, ep, er)


def test_urdf_joints_have_types_axes_limits_effort_and_velocity():
    robot = dhlab.load_robot("stanford_arm")
    root = ET.fromstring(robot.to_urdf())
    moving = [j for j in root.iter("joint") if j.get("type") != "fixed"]
    assert "".join("P" if j.get("type") == "prismatic" else "R" for j in moving) == robot.joint_types
    for j, (lo, hi) in zip(moving, robot.limits):
        lim = j.find("limit")
        assert (float(lim.get("lower")), float(lim.get("upper"))) == (lo, hi)
        assert float(lim.get("effort")) > 0 and float(lim.get("velocity")) > 0
        assert j.find("axis").get("xyz") == "0 0 1"
    fixed = {j.get("name") for j in root.iter("joint") if j.get("type") == "fixed"}
    assert {"base", "tool"} <= fixed


def test_urdf_links_have_coloured_visuals_collisions_and_positive_inertia():
    root = ET.fromstring(dhlab.load_robot("puma560").to_urdf())
    links = {link.get("name"): link for link in root.iter("link")}
    for k in range(1, 7):
        body = links[f"joint_{k}"]
        assert body.findall("visual") and len(body.findall("visual")) == len(body.findall("collision"))
        assert all(
            v.find("geometry/cylinder") is not None and v.find("material/color") is not None
            for v in body.findall("visual")
        )
        inertial = body.find("inertial")
        assert float(inertial.find("mass").get("value")) > 0
        assert float(inertial.find("inertia").get("ixx")) > 0


def test_to_urdf_with_path_writes_the_same_text_and_leaves_no_temp_file(tmp_path):
    robot = dhlab.load_robot("scara")
    text = robot.to_urdf(tmp_path / "scara.urdf")
    assert (tmp_path / "scara.urdf").read_text() == text
    assert os.listdir(tmp_path) == ["scara.urdf"]


def test_to_urdf_into_a_missing_directory_raises_and_writes_nothing(tmp_path):
    with pytest.raises(FileNotFoundError):
        dhlab.load_robot("planar_2r").to_urdf(tmp_path / "missing" / "a.urdf")
    assert not Path(tmp_path / "missing").exists()

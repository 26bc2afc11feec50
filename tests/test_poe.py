"""The product-of-exponentials form (dhlab.poe): same FK as the DH table, and back to DH."""

import numpy as np
import pytest
from support import ROBOT_NAMES, random_q

import dhlab
from dhlab.poe import POE, fk_poe, poe_from_robot, robot_from_poe, rot


def _random_unit(rng, size=None):
    v = rng.normal(size=(3,) if size is None else (3, size))
    return v / np.linalg.norm(v, axis=0)


def random_poe(rng, types="RRRRRR"):
    """A random arm in POE form: random axis directions and points, random tool rotation."""
    n = len(types)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return POE(
        H=_random_unit(rng, n), P=rng.uniform(-1, 1, (3, n + 1)), R_nT=Q * np.sign(np.linalg.det(Q)), types=types
    )


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_poe_fk_equals_dh_fk_on_every_robot_file(name):
    robot = dhlab.load_robot(name)
    arm = poe_from_robot(robot)
    rng = np.random.default_rng(11)
    for q in random_q(robot, rng, 20):
        assert np.abs(fk_poe(arm, q) - robot.fk(q)).max() < 1e-12


@pytest.mark.parametrize("name", ["puma560", "stanford_arm", "scara", "planar_3r"])
def test_poe_fk_equals_dh_fk_in_the_modified_convention_with_base_and_tool(name):
    robot = dhlab.load_robot(name)
    spec = robot.to_spec()
    spec["base"] = {"xyz": [0.1, -0.2, 0.3], "rpy": [10, 20, 30]}
    spec["tool"] = {"xyz": [0.01, 0.02, 0.05], "rpy": [-5, 15, 40]}
    robot = dhlab.Robot(spec)
    mdh = dhlab.Robot.from_dh(
        np.append(0.0, robot.to_standard().a[:-1]),
        np.append(0.0, robot.alpha[:-1]),
        robot.d,
        robot.theta,
        types=robot.joint_types,
        convention="modified",
        limits=robot.limits,
        base=robot.base,
        tool=robot.tool,
    )
    rng = np.random.default_rng(12)
    for r in (robot, mdh):
        arm = poe_from_robot(r)
        for q in random_q(r, rng, 10):
            assert np.abs(fk_poe(arm, q) - r.fk(q)).max() < 1e-12


@pytest.mark.parametrize("types", ["RRRRRR", "RRPRRR", "PRRP", "R", "RR"])
def test_random_poe_arms_become_dh_tables_with_the_same_fk(types):
    rng = np.random.default_rng(13)
    for _ in range(20):
        arm = random_poe(rng, types)
        robot = robot_from_poe(arm)
        assert robot.convention == "standard" and robot.joint_types == types
        for q in rng.uniform(-np.pi, np.pi, (5, arm.n)):
            assert np.abs(robot.fk(q) - fk_poe(arm, q)).max() < 1e-12
        back = poe_from_robot(robot)  # the same lines (directions up to sign, points anywhere on them)
        for i in range(arm.n):
            assert np.linalg.norm(np.cross(back.H[:, i], arm.H[:, i])) < 1e-12


def test_parallel_intersecting_and_coincident_axes_become_dh_tables():
    rng = np.random.default_rng(14)
    h = _random_unit(rng)
    g = np.cross(h, _random_unit(rng))
    g /= np.linalg.norm(g)
    H = np.column_stack([h, h, g, g, h, -h])  # parallel, intersecting (p = 0), coincident (p along h)
    P = rng.uniform(-1, 1, (3, 7))
    P[:, 3] = 0.0  # axes 3 and 4: the same line
    P[:, 5] = 0.7 * h  # axes 5 and 6: the same line
    arm = POE(H, P, np.eye(3), "RRRRRR")
    robot = robot_from_poe(arm)
    for q in rng.uniform(-np.pi, np.pi, (10, 6)):
        assert np.abs(robot.fk(q) - fk_poe(arm, q)).max() < 1e-12


def test_rot_is_rodrigues():
    rng = np.random.default_rng(15)
    h, q = _random_unit(rng), 0.7
    R = rot(h, q)
    assert np.abs(R @ R.T - np.eye(3)).max() < 1e-15 and abs(np.linalg.det(R) - 1) < 1e-15
    assert np.abs(R @ h - h).max() < 1e-15
    v = np.cross(h, _random_unit(rng))
    assert abs(np.dot(R @ v, v) / np.dot(v, v) - np.cos(q)) < 1e-15


def test_poe_rejects_bad_shapes_and_directions():
    with pytest.raises(ValueError, match="shape"):
        POE(np.zeros((3, 2)), np.zeros((3, 2)), np.eye(3), "RR")
    with pytest.raises(ValueError, match="joint 1 direction"):
        POE(np.zeros((3, 1)), np.zeros((3, 2)), np.eye(3), "R")
    with pytest.raises(ValueError, match="R or P"):
        POE(np.array([[0.0], [0], [1]]), np.zeros((3, 2)), np.eye(3), "X")

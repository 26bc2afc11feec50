"""A robot cannot go stale: edits in place raise and name the fix; with_dh/replace make a new robot
whose FK, IK, URDF, DH table, geometry and saved file all agree, and leave the old one as it was."""

import ast
import math
import pickle
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

import dhlab
from dhlab import Robot
from dhlab.robot import ImmutableRobotError

DHLAB = Path(dhlab.__file__).parent


def planar_fk_xy(a, q):
    """Planar nR tip position, written out here: x = sum_i a_i cos(q_1 + ... + q_i)."""
    angles = np.cumsum(q)
    return np.array([np.sum(np.asarray(a) * np.cos(angles)), np.sum(np.asarray(a) * np.sin(angles))])


def urdf_joint_x(robot):
    """The x offsets of the joint origins in a robot's URDF."""
    origins = [j.find("origin") for j in ElementTree.fromstring(robot.to_urdf()).iter("joint")]
    return [round(float(o.get("xyz").split()[0]), 12) for o in origins if o is not None]


@pytest.mark.parametrize("column", ["a", "alpha", "d", "theta"])
def test_writing_into_a_dh_column_raises_and_names_with_dh(column):
    robot = dhlab.load_robot("planar_2r")
    before = getattr(robot, column).tolist()
    with pytest.raises(ImmutableRobotError, match=rf"robot\.with_dh\({column}=") as info:
        getattr(robot, column)[1] = 0.5
    assert isinstance(info.value, ValueError)  # what numpy raises for a read-only array, so old handlers still work
    assert f"robot.with_dh({column}=[{before[0]!r}, 0.5])" in str(info.value)  # the edit the student meant
    assert getattr(robot, column).tolist() == before


@pytest.mark.parametrize(
    "edit, fix",
    [
        (lambda r: r.a.__iadd__(1.0), r"with_dh\(a="),
        (lambda r: r.limits.__setitem__((0, 0), 0.0), r"replace\(limits="),
        (lambda r: r.base.__setitem__((0, 3), 1.0), r"replace\(base="),
        (lambda r: r.tool.__setitem__((2, 3), 1.0), r"replace\(tool="),
        (lambda r: r.is_prismatic.__setitem__(0, True), r"replace\(types="),
        (lambda r: r.configurations["qr"].__setitem__(0, 1.0), r"replace\(configurations="),
        (lambda r: r.a.fill(0.0), r"with_dh\(a="),
        (lambda r: r.limits[:, 0].__setitem__(0, 1.0), r"replace\(limits="),  # a view names its column too
    ],
)
def test_every_array_of_a_robot_is_read_only(edit, fix):
    robot = dhlab.load_robot("planar_2r")
    T = robot.fk([0.3, 0.2])
    with pytest.raises(ImmutableRobotError, match=fix):
        edit(robot)
    assert np.array_equal(robot.fk([0.3, 0.2]), T)


def test_configurations_mapping_is_read_only():
    robot = dhlab.load_robot("planar_2r")
    with pytest.raises(TypeError):
        robot.configurations["mine"] = np.zeros(2)


@pytest.mark.parametrize(
    "field, fix",
    [
        ("a", r"robot\.with_dh\(a=\.\.\.\)"),
        ("name", r"robot\.replace\(name=\.\.\.\)"),
        ("limits", r"robot\.replace\(limits=\.\.\.\)"),
        ("cache", r"with_dh|replace"),
    ],
)
def test_setting_an_attribute_raises_and_names_the_fix(field, fix):
    robot = dhlab.load_robot("planar_2r")
    with pytest.raises(ImmutableRobotError, match=fix):
        setattr(robot, field, 1.0)
    with pytest.raises(ImmutableRobotError):
        delattr(robot, "a")
    assert robot.name == "Planar 2R" and robot.a.tolist() == [1.0, 1.0]


def test_math_on_columns_gives_plain_writable_arrays():
    robot = dhlab.load_robot("puma560")
    results = [
        robot.a * 2,
        np.abs(robot.alpha),
        robot.limits[:, 1] - robot.limits[:, 0],
        robot.base @ np.eye(4),
        robot.a.copy(),
        np.array(robot.d),
        np.concatenate([robot.a, robot.d]),
        robot.a.astype(float),
    ]
    for r in results:
        assert type(r) is np.ndarray and r.flags.writeable
    out = robot.a.copy()
    out[1] = 0.0  # a copy is the student's own
    assert robot.a[1] == pytest.approx(0.4318) and out[1] == 0.0


def test_the_spec_given_to_the_constructor_cannot_change_the_robot_later():
    spec = dhlab.load_robot("planar_2r").to_spec()
    robot = Robot(spec)
    spec["joints"][1]["a"] = 0.25
    assert robot.to_spec()["joints"][1]["a"] == 1 and robot.fk([0, 0])[0, 3] == 2.0


def test_with_dh_makes_a_new_robot_in_which_everything_agrees(tmp_path):
    old = dhlab.load_robot("planar_2r")
    new = old.with_dh(a=[1.0, 0.5])
    assert new is not old and new.a.tolist() == [1.0, 0.5] and old.a.tolist() == [1.0, 1.0]
    q = np.array([0.4, -1.1])
    # FK, frames and batch FK against the planar formula written out in the test
    assert np.allclose(new.fk(q)[:2, 3], planar_fk_xy([1.0, 0.5], q), atol=1e-15)
    assert np.allclose(new.frames(q)[-1][:2, 3], planar_fk_xy([1.0, 0.5], q), atol=1e-15)
    assert np.allclose(new.fk(q[None])[0], new.fk(q), atol=1e-15)
    assert np.allclose(old.fk(q)[:2, 3], planar_fk_xy([1.0, 1.0], q), atol=1e-15)
    # IK: the solutions of each robot reach the target by the formula, with its own elbow angle
    target = np.array([1.2, 0.3])
    for robot, a in ((new, [1.0, 0.5]), (old, [1.0, 1.0])):
        sols = robot.ik(position=[*target, 0.0])
        assert len(sols) == 2
        for s in sols:
            assert np.linalg.norm(planar_fk_xy(a, s.q) - target) < 1e-9
        D = (target @ target - a[0] ** 2 - a[1] ** 2) / (2 * a[0] * a[1])  # law of cosines
        assert sorted(abs(s.q[1]) for s in sols) == pytest.approx([math.acos(D)] * 2, abs=1e-9)
    # URDF, DH table, geometry
    assert 0.5 in urdf_joint_x(new) and 0.5 not in urdf_joint_x(old)
    assert new.dh["a_i (m)"].tolist() == [1.0, 0.5] and old.dh["a_i (m)"].tolist() == [1.0, 1.0]
    assert new.geometry is not old.geometry and new.geometry.chain.a == (1.0, 0.5)
    # save() writes the new values, in the file's units; load_robot reads them back exactly
    path = new.save(tmp_path / "short.yaml")
    back = dhlab.load_robot(path)
    assert back.a.tolist() == [1.0, 0.5] and back.to_spec()["units"] == old.to_spec()["units"]
    assert np.array_equal(back.fk(q), new.fk(q))
    assert dhlab.load_robot(old.save(tmp_path / "old.yaml")).a.tolist() == [1.0, 1.0]


def test_with_dh_can_break_a_closed_form_and_the_old_robot_keeps_its_own():
    puma = dhlab.load_robot("puma560")
    T = puma.fk(puma.configurations["qn"])
    assert puma.geometry.name == "elbow-wrist-6R" and len(puma.ik(T, limits=False)) == 8
    offset = puma.with_dh(a=puma.a + [0, 0, 0, 0.05, 0, 0])  # axes 4, 5, 6 no longer meet
    assert offset.geometry.name == "none"
    with pytest.raises(dhlab.NoClosedForm):
        offset.ik(T)
    assert puma.geometry.name == "elbow-wrist-6R" and len(puma.ik(T, limits=False)) == 8
    assert not np.allclose(offset.fk(puma.configurations["qn"]), T)


def test_with_dh_in_a_degree_file_saves_degrees(tmp_path):
    puma = dhlab.load_robot("puma560")
    tilted = puma.with_dh(alpha=puma.alpha + np.radians([0, 0, 0, 0, 0, 10]))
    spec = dhlab.load_robot(tilted.save(tmp_path / "t.yaml")).to_spec()
    assert spec["units"]["angle"] == "deg"
    assert spec["joints"][5]["alpha"] == pytest.approx(10.0, abs=1e-12)
    assert spec["joints"][0]["alpha"] == 90  # untouched columns keep their exact file values


def test_replace_changes_limits_base_tool_name_and_types():
    arm = dhlab.load_robot("planar_2r")
    base = np.eye(4)
    base[:3, 3] = [0.1, 0.2, 0.3]
    tool = np.eye(4)
    tool[0, 3] = 0.25
    new = arm.replace(name="mounted", limits=[[-1, 1], [-2, 2]], base=base, tool=tool)
    assert new.name == "mounted" and new.limits.tolist() == [[-1.0, 1.0], [-2.0, 2.0]]
    assert np.allclose(new.fk([0, 0])[:3, 3], [0.1 + 2.25, 0.2, 0.3], atol=1e-15)
    assert arm.name == "Planar 2R" and np.array_equal(arm.fk([0, 0])[:3, 3], [2.0, 0, 0])
    with pytest.raises(dhlab.RobotFileError, match=r"joint 2 becomes prismatic; give its limits"):
        arm.replace(types="RP")
    slider = arm.replace(types="RP", limits=[[-math.pi, math.pi], [0.0, 0.5]])
    assert slider.joint_types == "RP" and np.allclose(slider.fk([0, 0.3])[:3, 3], [2.0, 0, 0.3])
    with pytest.raises(TypeError, match=r"no field\(s\) \['lenght'\]"):
        arm.replace(lenght=[1, 1])
    with pytest.raises(dhlab.RobotFileError, match="a must have 2 values"):
        arm.with_dh(a=[1, 2, 3])
    assert arm.replace() is arm


def test_a_pickled_robot_is_still_read_only():
    robot = pickle.loads(pickle.dumps(dhlab.load_robot("planar_2r")))
    with pytest.raises(ImmutableRobotError, match="with_dh"):
        robot.a[0] = 3.0
    assert robot.fk([0, 0])[0, 3] == 2.0


ROBOT_PRIVATE = {
    "_spec",
    "_scale",
    "_tool_or_none",
    "_a",
    "_alpha",
    "_d",
    "_theta",
    "_prismatic",
    "_ik_joint_table",
    "_ik_fast_path",
}


def test_no_module_outside_robot_py_reads_robot_privates_or_writes_into_an_objects_dict():
    offenders = []
    for path in sorted(DHLAB.rglob("*.py")):
        if path.name == "robot.py" and path.parent == DHLAB:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Attribute) and node.attr in ROBOT_PRIVATE:
                offenders.append(f"{path.relative_to(DHLAB)}:{node.lineno} .{node.attr}")
            if (
                isinstance(node, ast.Subscript)
                and isinstance(node.value, ast.Attribute)
                and node.value.attr == "__dict__"
                and isinstance(node.ctx, ast.Store)
            ):
                offenders.append(f"{path.relative_to(DHLAB)}:{node.lineno} writes __dict__[...]")
    assert offenders == []


def test_ik_caches_live_on_the_geometry_not_on_the_robot():
    puma = dhlab.load_robot("puma560")
    puma.ik(puma.fk(puma.configurations["qn"]))
    assert set(vars(puma)) - {"geometry"} == set(vars(dhlab.load_robot("puma560")))
    assert puma.geometry.fast_path and puma.geometry.joint_table.plain

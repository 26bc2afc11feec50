"""Bad IK targets get a ValueError that names the field (or the pose of a batch) and the fix:
issue 13 F10 (ik_batch and non-rigid targets), F11 (huge targets; complex, string and bool
arrays) and F12 (a NaN pose in a batch)."""

import numpy as np
import pytest

import dhlab

Q = np.array([0.3, 0.4, -0.5, 0.2, 0.6, 0.1])


@pytest.fixture(scope="module")
def puma():
    return dhlab.load_robot("puma560")


def test_f10_ik_batch_rejects_a_non_rigid_target_and_names_its_index(puma):
    T = puma.fk(Q)
    B = np.stack([T] * 5)
    B[3, :3, :3] *= 2.0  # the reviewer's pose: ik_batch marked 8 'solutions' of it valid
    with pytest.raises(ValueError, match=r"pose 3 is not a rigid transform .*not orthonormal"):
        puma.ik_batch(B, limits=False)
    with pytest.raises(ValueError, match="not orthonormal"):  # as ik does for that pose
        puma.ik(B[3])
    B[3] = T
    assert puma.ik_batch(B, limits=False).count.tolist() == [8] * 5


@pytest.mark.parametrize(
    ("why", "edit"),
    [
        ("reflection", lambda T: T[:3, 2].__imul__(-1.0)),
        ("last row", lambda T: T[3].__setitem__(0, 0.5)),
        ("orthonormal", lambda T: T[:3, 0].__imul__(1.0 + 1e-5)),
    ],
)
def test_f10_ik_batch_rejects_every_kind_of_non_rigid_pose(puma, why, edit):
    B = np.stack([puma.fk(Q)] * 3)
    edit(B[1])
    with pytest.raises(ValueError, match=rf"pose 1 .*{why}"):
        puma.ik_batch(B)


@pytest.mark.parametrize("name", ["spherical_rrp", "stanford_arm", "cylindrical_rpp", "puma560", "planar_2r"])
@pytest.mark.parametrize("limits", [True, False])
def test_f11_a_target_beyond_1e150_m_is_a_value_error_not_inf(name, limits):
    robot = dhlab.load_robot(name)
    T = np.eye(4)
    T[:3, 3] = 1e200
    with pytest.raises(ValueError, match=r"target: .* beyond 1e\+150 m"):
        robot.ik(T, limits=limits)
    with pytest.raises(ValueError, match=r"pose 0 .*beyond 1e\+150 m"):
        robot.ik_batch(T[None], limits=limits)
    with pytest.raises(ValueError, match=r"position: .* beyond 1e\+150 m"):
        robot.ik(position=[1e200, 0.0, 0.0], limits=limits)


@pytest.mark.parametrize("name", ["spherical_rrp", "stanford_arm", "cylindrical_rpp"])
def test_f11_just_inside_1e150_m_the_solutions_are_finite(name):
    robot = dhlab.load_robot(name)
    T = np.eye(4)
    T[:3, 3] = 1e149
    sols = robot.ik(T, limits=False)
    assert all(np.isfinite(s.q).all() for s in sols)
    batch = robot.ik_batch(T[None], limits=False)
    assert np.isfinite(batch.q[batch.valid]).all() and batch.count[0] == len(sols)


@pytest.mark.parametrize(
    ("kind", "convert", "message"),
    [
        ("complex", lambda T: T.astype(complex), "complex numbers"),
        ("complex with an imaginary part", lambda T: T + 1e-3j, "complex numbers"),
        ("string", lambda T: T.astype(str), "give real numbers"),
        ("bool", lambda T: T.astype(bool), "bool array"),
        ("object with None", lambda T: np.array([[None] * 4] * 4), "give real numbers"),
    ],
)
def test_f11_complex_string_and_bool_arrays_are_value_errors_naming_the_field(puma, kind, convert, message):
    bad = convert(puma.fk(Q))
    with pytest.raises(ValueError, match=f"^target: .*{message}"):
        puma.ik(bad)
    with pytest.raises(ValueError, match=f"^ik_batch targets: .*{message}"):
        puma.ik_batch(bad[None])
    with pytest.raises(ValueError, match=f"^orientation: .*{message}"):
        puma.ik(position=[0.4, 0.1, 0.3], orientation=bad[:3, :3])
    with pytest.raises(ValueError, match=f"^position: .*{message}"):
        puma.ik(position=bad[:3, 3])


def test_f11_the_identity_as_a_bool_array_is_not_read_as_a_pose(puma):
    """The reviewer's repro: np.eye(4, dtype=bool) was solved as the identity pose."""
    with pytest.raises(ValueError, match="bool array"):
        puma.ik(np.eye(4, dtype=bool))


def test_f12_a_nan_pose_in_a_batch_is_named_by_index(puma):
    rng = np.random.default_rng(12)
    q = rng.uniform(puma.limits[:, 0], puma.limits[:, 1], (5000, 6))
    T = puma.fk(q)
    T[4321, 1, 3] = np.nan  # in the second block of 4096 poses
    T[4400, 0, 0] = np.inf
    with pytest.raises(
        ValueError, match=r"pose 4321 is not a rigid transform .*\(NaN or inf\); pose 4400 \(NaN or inf\)"
    ):
        puma.ik_batch(T)
    good = np.delete(T, [4321, 4400], axis=0)
    assert puma.ik_batch(good).count.min() >= 0 and len(puma.ik_batch(good)) == 4998


def test_f12_many_bad_poses_are_counted_not_all_listed(puma):
    T = np.stack([puma.fk(Q)] * 10)
    T[2:9, 0, 3] = np.nan
    with pytest.raises(ValueError, match=r"pose 2 .*; pose 3 .*; pose 4 .*; and 4 more of the 10 poses"):
        puma.ik_batch(T)


def test_f11_an_object_array_of_plain_floats_is_still_a_pose(puma):
    T = puma.fk(Q)
    as_objects = np.array(T.tolist(), dtype=object)
    assert len(puma.ik(as_objects, limits=False)) == len(puma.ik(T, limits=False)) == 8
    assert puma.ik_batch(as_objects[None], limits=False).count.tolist() == [8]


def test_a_planar_arms_xy_position_is_refused_with_the_z_0_fix():
    """Reader 4 item 9: planar_2r.ik(position=[1.0, 0.5]) said only "must have 3 numbers"."""
    arm = dhlab.load_robot("planar_2r")
    with pytest.raises(ValueError, match=r"for a planar arm pass \[x, y, 0\]"):
        arm.ik(position=[1.0, 0.5])
    sols = arm.ik(position=[1.0, 0.5, 0.0])  # the fix the message names works
    assert len(sols) == 2
    for s in sols:
        assert np.allclose(arm.fk(s.q)[:2, 3], [1.0, 0.5], atol=1e-9)

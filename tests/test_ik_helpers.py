"""Public helpers of dhlab.ik that the solvers' contracts rest on: ``geometry.is_frozen`` (the
class constants cannot change between calls, tests/test_ik_contract.py) and
``wrist.wrist_center`` (Spong, Hutchinson, Vidyasagar, Robot Modeling and Control, 2nd ed.,
sec. 4.2: p_c = p - R [a6, d6 sin alpha6, d6 cos alpha6]^T)."""

import dataclasses

import numpy as np

import dhlab
from dhlab.ik.geometry import is_frozen
from dhlab.ik.wrist import wrist_center


@dataclasses.dataclass(frozen=True)
class Link:
    a: object


@dataclasses.dataclass
class Loose:
    a: float


def test_is_frozen_accepts_frozen_dataclasses_of_plain_values_tuples_and_read_only_arrays():
    ro = np.zeros(3)
    ro.flags.writeable = False
    assert is_frozen(Link(1.0)) and is_frozen(Link((1.0, (2, "x")))) and is_frozen(Link(ro))
    assert is_frozen(Link(Link(None)))


def test_is_frozen_rejects_what_could_change_between_calls():
    assert not is_frozen(Loose(1.0))  # a dataclass that is not frozen
    assert not is_frozen((1.0, 2.0))  # not a dataclass
    assert not is_frozen(Link([1.0]))  # a list field
    assert not is_frozen(Link((1.0, [2.0])))  # a list inside a tuple
    assert not is_frozen(Link(np.zeros(3)))  # a writeable array
    assert not is_frozen(Link(Loose(1.0)))  # a field that is a mutable dataclass


def test_the_wrist_centre_with_no_tool_terms_is_the_frame_origin():
    rng = np.random.default_rng(4)
    T = np.eye(4)
    T[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    T[:3, 3] = [0.1, -0.2, 0.3]
    assert np.array_equal(wrist_center(T), T[:3, 3])


def test_the_wrist_centre_steps_back_along_the_frame_axes_by_the_tool_terms():
    rng = np.random.default_rng(5)
    T = np.tile(np.eye(4), (3, 1, 1))
    T[:, :3, :3] = [np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(3)]
    T[:, :3, 3] = rng.normal(size=(3, 3))
    a6, d6, alpha6 = 0.05, 0.1, 0.4
    want = [t[:3, 3] - t[:3, :3] @ [a6, d6 * np.sin(alpha6), d6 * np.cos(alpha6)] for t in T]
    np.testing.assert_allclose(wrist_center(T, a6, d6, alpha6), want, atol=1e-15)
    Ti = np.eye(4, dtype=int)  # integer input is read as float
    assert wrist_center(Ti, 0.5).tolist() == [-0.5, 0.0, 0.0]


def test_the_geometry_of_a_table_no_class_solves_still_has_the_robots_limits():
    limits = [[-1.0, 1.0], [-2.0, 2.0], [0.0, 0.5], [-3.0, 3.0], [-1.5, 1.5], [0.0, 0.4]]
    arm = dhlab.Robot.from_dh(
        [0.1, 0.4, 0.3, 0.05, 0.07, 0.0],
        [0.0, 0.0, 0.7, 1.1, -0.9, 0.5],
        [0.2, 0.03, -0.05, 0.1, 0.05, 0.08],
        [0.0] * 6,
        types="RRPRRP",
        limits=limits,
    )
    g = dhlab.classify(arm)
    assert g.name == "none" and g.module is None
    assert g.limits == tuple(tuple(r) for r in limits)

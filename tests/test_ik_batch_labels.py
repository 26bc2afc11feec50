"""``ik_batch`` slot by slot, for every class: each valid slot solves its target (judged by FK
in tests/oracle.py, never by dhlab's ``.error``), is one of ``ik``'s solutions, and carries
the branch label ``ik`` gives that solution.

The batch solvers build their labels apart from the scalar ones (a list of dicts per class),
so a wrong label in a batch path passed every test that compared values alone (mutation
testing, docs/testing.md). A gantry with offsets in every DH parameter is added: the gantry of
the robot files has its slides meet at the base, where a wrong base offset cancels. And on
targets a class cannot reach exactly (tilted), the batch best-fits them as ``ik`` does.
"""

import functools

import numpy as np
import pytest
from helpers_ik import class_examples
from oracle import residual
from support import joint_distance, random_q

import dhlab
from dhlab.ik.classify import registry

OFFSET_GANTRY = "gantry-PPPR with offsets"
# the names at collection, the robots when a test runs: a broken classify fails the tests
# (which mutation testing counts as a kill), not their collection
NAMES = sorted([cls.NAME for cls in registry()] + [OFFSET_GANTRY])


@functools.cache
def robots():
    out = class_examples()
    out[OFFSET_GANTRY] = dhlab.Robot.from_dh(
        [0.1, 0.2, 0.05, 0.03],
        [-np.pi / 2, -np.pi / 2, 0.0, 0.0],
        [0.3, 0.1, 0.2, 0.04],
        [0.0, -np.pi / 2, 0.0, 0.2],
        types="PPPR",
        limits=[[0.0, 1.0], [0.0, 1.0], [0.0, 1.0], [-3.0, 3.0]],
        name="gantry with offsets",
    )
    return out


@pytest.mark.parametrize("name", NAMES)
def test_every_valid_batch_slot_solves_its_target_and_has_the_label_ik_gives_it(name):
    robot = robots()[name]
    rng = np.random.default_rng(1515)
    T = robot.fk(random_q(robot, rng, 30))
    batch = robot.ik_batch(T, limits=False)
    assert batch.valid.any(axis=1).all(), f"{name}: a pose from FK has no batch solution"
    for i in range(len(T)):
        sols = robot.ik(T[i], limits=False)
        for k in np.flatnonzero(batch.valid[i]):
            q = batch.q[i, k]
            err, _ = residual(robot, q, T[i])
            assert err < 1e-9, f"{name}: slot {k} ({batch.branches[k]}) misses pose {i} by {err:.3g}"
            gaps = [joint_distance(s.q, q, robot.is_prismatic) for s in sols]
            s = sols[int(np.argmin(gaps))]
            assert min(gaps) < 1e-9, f"{name}: slot {k} of pose {i} is none of ik's solutions"
            assert batch.branches[k] == s.branch, (name, i, k)


def test_the_gantry_with_offsets_is_a_gantry():
    robot = robots()[OFFSET_GANTRY]
    assert robot.geometry.name == "gantry-PPPR", robot.geometry.reasons


def _tilted(T, rng, angle=0.05):
    """T turned by ``angle`` about a random axis through its origin: a target the classes that
    control less than the pose cannot reach exactly (they best-fit the rest)."""
    out = np.array(T, dtype=float)
    for k in range(len(out)):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        out[k, :3, :3] = out[k, :3, :3] @ (np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K)
    return out


@pytest.mark.parametrize("name", NAMES)
def test_the_batch_best_fits_a_tilted_target_as_ik_does(name):
    robot = robots()[name]
    rng = np.random.default_rng(1516)
    T = _tilted(robot.fk(random_q(robot, rng, 30)), rng)
    batch = robot.ik_batch(T, limits=False)
    for i in range(len(T)):
        sols = robot.ik(T[i], limits=False)
        assert batch.count[i] == len(sols), (name, i)
        for s in sols:
            gaps = [joint_distance(s.q, q, robot.is_prismatic) for q in batch.q[i][batch.valid[i]]]
            assert min(gaps) < 1e-9, (name, i, s)

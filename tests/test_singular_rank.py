"""Singular poses named by the rank of J: IK flags a pose singular exactly where J loses rank.

For each class the singular poses are built from the geometry (not from IK): the Puma-type
shoulder (wrist centre at distance |D| from axis 1, where left and right coincide), elbow
(stretched or folded: the wrist centre at its extreme distance from axis 2) and wrist
(theta5 = 0 or pi); the UR's three; planar and SCARA arms stretched or folded. At each pose
IK (near=q) returns q flagged ``.singular`` and the task Jacobian's smallest singular value is
~0; a small step away, IK flags nothing and the smallest singular value is clearly positive.
"""

import numpy as np
import pytest
from singular_poses import CASES, set_joint
from support import joint_distance, random_q

import dhlab
import dhlab.jacobian  # imported here, not by another test's side effect

SIGMA_ZERO = 1e-9  # smallest singular value at a singular pose (J entries are ~1 m)
STEP = 1e-3  # a step away from the singular pose (rad)


def _flagged_member(robot, q, kind):
    """IK at fk(q) with near=q: the returned solution nearest q, with its singular flag.

    It is q itself: where branches merge (an isolated solution), on a straight free family
    (the spherical wrist: dhlab.ik.family) and on the curved ones (the UR's wrist, a 6R's
    wrist centre on axis 1), which their classes solve with near's free joint.
    """
    sols = robot.ik(robot.fk(q), limits=False, near=q)
    best = sols.best
    assert best is not None, sols.reason
    assert joint_distance(best.q, q, robot.is_prismatic) < 1e-9, (kind, best, q)
    return best, sols


def _sigma_min(robot, q):
    return dhlab.jacobian.singular_value_decomposition(robot, q).values[-1]


@pytest.mark.parametrize("name", sorted(CASES))
def test_ik_flags_singular_exactly_where_J_loses_rank(name):
    robot = dhlab.load_robot(name)
    rng = np.random.default_rng(2024)
    seen = set()
    for q in random_q(robot, rng, 10):
        for kind, qs in CASES[name](robot, q).items():
            seen.add(kind)
            best, sols = _flagged_member(robot, qs, kind)
            assert sols.singular, f"{name} {kind}: IK does not flag q = {qs}"
            assert _sigma_min(robot, qs) < SIGMA_ZERO, f"{name} {kind}: J has full rank at {qs}"
            # a step away: no flag, full rank
            for j in range(robot.n):
                if robot.is_prismatic[j]:
                    continue
                qn = set_joint(qs, j, qs[j] + STEP)
                if _sigma_min(robot, qn) > 1e-6:
                    assert not robot.ik(robot.fk(qn), limits=False).singular, (
                        f"{name} {kind}: IK flags q = {qn}, where J has full rank"
                    )
    assert {"wrist", "elbow", "shoulder"} <= seen or {"stretched", "folded"} <= seen, seen


@pytest.mark.parametrize("name", sorted(CASES))
def test_generic_poses_are_neither_flagged_nor_rank_deficient(name):
    robot = dhlab.load_robot(name)
    rng = np.random.default_rng(7)
    for q in random_q(robot, rng, 30):
        s = _sigma_min(robot, q)
        flagged = robot.ik(robot.fk(q), limits=False).singular
        assert flagged == (s < SIGMA_ZERO), f"{name}: flag {flagged} but sigma_min = {s:.3g} at {q}"

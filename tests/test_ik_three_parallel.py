"""The three-parallel-6R class (dhlab.ik.three_parallel): seeded random arms whose axes 2, 3, 4 are
parallel, built here in product-of-exponentials form with random axes and offsets (IK-Geo's
``three_parallel`` and ``three_parallel_two_intersecting`` families) or as DH tables with random
twists, recognised and solved. Residuals come from tests/oracle.py (robot.fk and numpy)."""

import numpy as np
import pytest
from oracle import conditioned_tol, residual
from support import joint_distance

import dhlab
from dhlab.ik.chain import chain_from_robot
from dhlab.ik.three_parallel import GENERAL, INTERSECTING, branches, prepare, solve
from dhlab.poe import POE, robot_from_poe

CLASS = "three-parallel-6R"


def _units(rng, n):
    v = rng.normal(size=(3, n))
    return v / np.linalg.norm(v, axis=0)


def random_three_parallel_arm(rng, intersecting=False):
    """A random POE arm with h2 = +-h3 = +-h4 (random signs); with ``intersecting`` axes 5 and 6 meet (p56 = 0)."""
    H, P = _units(rng, 6), rng.uniform(-1, 1, (3, 7))
    H[:, 2] = H[:, 1] * rng.choice([-1.0, 1.0])
    H[:, 3] = H[:, 1] * rng.choice([-1.0, 1.0])
    if intersecting:
        P[:, 5] = 0.0
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return POE(H, P, Q * np.sign(np.linalg.det(Q)), "RRRRRR")


def random_dh_arm(rng):
    """A random DH table with PAR(2), PAR(3) (twists 0 or pi) and random other twists, offsets and lengths."""
    a = rng.uniform(0.05, 0.6, 6) * rng.choice([-1.0, 1.0], 6)
    alpha = [rng.uniform(-3, 3), rng.choice([0.0, np.pi]), rng.choice([0.0, -np.pi]), *rng.uniform(-3, 3, 3)]
    d = rng.uniform(-0.4, 0.4, 6)
    theta = rng.uniform(-np.pi, np.pi, 6)
    return dhlab.Robot.from_dh(a, alpha, d, theta, name="random three-parallel")


def check_round_trips(robot, rng, poses=8):
    """Every solution FK-exact to 1e-9 (oracle residual), the original q among them; returns the worst residual."""
    worst = 0.0
    for q in rng.uniform(-np.pi, np.pi, (poses, 6)):
        T = robot.fk(q)
        sols = robot.ik(T, limits=False)
        assert len(sols) >= 1, sols.reason
        errs = [residual(robot, s.q, T)[0] for s in sols]
        assert max(errs) < 1e-9, (q, errs)
        assert min(joint_distance(s.q, q, robot.is_prismatic) for s in sols) < conditioned_tol(robot, q), q
        worst = max(worst, max(errs))
    return worst


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("intersecting", [False, True], ids=["sp6", "axes-5-6-intersecting"])
def test_random_poe_arms_of_the_family_are_recognised_and_round_trip(seed, intersecting):
    rng = np.random.default_rng(100 + seed + 50 * intersecting)
    robot = robot_from_poe(random_three_parallel_arm(rng, intersecting))
    assert robot.geometry.name == CLASS, robot.geometry.reasons
    assert prepare(chain_from_robot(robot)).case == (INTERSECTING if intersecting else GENERAL)
    assert check_round_trips(robot, rng) < 1e-9


@pytest.mark.parametrize("seed", range(6))
def test_random_dh_tables_with_any_other_twists_round_trip(seed):
    rng = np.random.default_rng(200 + seed)
    robot = random_dh_arm(rng)
    assert robot.geometry.name == CLASS, robot.geometry.reasons
    assert check_round_trips(robot, rng) < 1e-9


@pytest.mark.parametrize("intersecting", [False, True], ids=["sp6", "axes-5-6-intersecting"])
def test_ik_batch_equals_ik_in_counts_and_values(intersecting):
    rng = np.random.default_rng(7 + intersecting)
    robot = robot_from_poe(random_three_parallel_arm(rng, intersecting))
    T = robot.fk(rng.uniform(-np.pi, np.pi, (60, 6)))
    batch = robot.ik_batch(T, limits=False)  # vectorised; a few poses near a tangent from the scalar path
    for k in range(len(T)):
        ours = robot.ik(T[k], limits=False)
        got = batch.q[k][batch.valid[k]]
        assert len(got) == len(ours) >= 1
        for s in ours:
            assert min(joint_distance(s.q, g, robot.is_prismatic) for g in got) < 1e-12


def test_a_generic_pose_has_distinct_branches_and_the_labels_of_the_slots():
    rng = np.random.default_rng(3)
    robot = robot_from_poe(random_three_parallel_arm(rng, intersecting=True))
    consts = prepare(chain_from_robot(robot))
    slots = [tuple(sorted(b.items())) for b in branches(consts)]
    assert len(slots) == len(set(slots)) == 8
    for q in rng.uniform(-np.pi, np.pi, (5, 6)):
        cands, _ = solve(consts, chain_pose(robot, q))
        labels = [tuple(sorted(b.items())) for _, b, _ in cands]
        assert set(labels) <= set(slots) and len(labels) == len(set(labels))


def chain_pose(robot, q):
    """The chain target (base and tool folded out) of joint vector q: A_1 ... A_6 of the normalised table."""
    from dhlab.ik.chain import normalise
    from dhlab.transforms import inv_transform

    _, base, tool = normalise(robot)
    return inv_transform(base) @ robot.to_standard().fk(q) @ inv_transform(tool)


def test_a_table_that_breaks_a_rule_is_not_recognised_and_says_which():
    rng = np.random.default_rng(11)
    robot = random_dh_arm(rng)
    broken = dhlab.Robot.from_dh(
        robot.a, [robot.alpha[0], robot.alpha[1] + 0.3, *robot.alpha[2:]], robot.d, robot.theta
    )
    geo = broken.geometry
    assert geo.name != CLASS
    from dhlab.ik.three_parallel import recognise

    ok, reasons = recognise(chain_from_robot(broken))
    assert not ok and any("axes 2 and 3 are not parallel" in r for r in reasons)
    same_line = dhlab.Robot.from_dh([robot.a[0], 0.0, *robot.a[2:]], robot.alpha, robot.d, robot.theta)
    ok, reasons = recognise(chain_from_robot(same_line))
    assert not ok and any("axes 2 and 3 are one line" in r for r in reasons)


def aligned_arm_and_pose(seed, intersecting=False):
    """An arm and a pose where axis 6 lies along axes 2-4 (theta6 free). Built in POE with h5
    perpendicular to h2 so that some theta5 turns h6 onto h2 (found by SP1; the DH offset of joint 5
    shifted in)."""
    from dhlab.ik.subproblems import sp1
    from dhlab.poe import poe_from_robot

    rng = np.random.default_rng(seed)
    H, P = _units(rng, 6), rng.uniform(-1, 1, (3, 7))
    if intersecting:
        P[:, 5] = 0.0
    H[:, 2] = H[:, 3] = H[:, 1]
    h5 = np.cross(H[:, 1], rng.normal(size=3))
    H[:, 4] = h5 / np.linalg.norm(h5)
    h6 = np.cross(H[:, 4], rng.normal(size=3))  # perpendicular to h5, so R5(t) h6 sweeps through h2
    H[:, 5] = h6 / np.linalg.norm(h6)
    robot = robot_from_poe(POE(H, P, np.eye(3), "RRRRRR"))
    arm = poe_from_robot(robot)
    t5, exact = sp1(arm.H[:, 5], arm.H[:, 1], arm.H[:, 4])
    assert exact
    q = rng.uniform(-np.pi, np.pi, 6)
    q[4] = t5
    return robot, robot.fk(q)


@pytest.mark.parametrize("intersecting", [False, True], ids=["sp6", "axes-5-6-intersecting"])
def test_the_wrist_singular_pose_axis_6_parallel_to_axes_2_3_4_is_flagged_and_fk_exact(intersecting):
    """Axis 6 parallel to axes 2-4: a planar 4R self-motion, theta6 free (see :func:`aligned_arm_and_pose`)."""
    robot, T = aligned_arm_and_pose(5, intersecting)
    assert robot.geometry.name == CLASS
    assert prepare(chain_from_robot(robot)).case == (INTERSECTING if intersecting else GENERAL)
    sols = robot.ik(T, limits=False)
    assert len(sols) >= 1
    assert all(residual(robot, s.q, T)[0] < 1e-9 for s in sols)
    assert any(s.singular and "theta6 is free" in s.singular for s in sols)
    batch = robot.ik_batch(T[None], limits=False)  # the batch takes this pose from the scalar path
    assert batch.valid[0].sum() == len(sols) and bool(batch.singular[0].any())


@pytest.mark.parametrize("seed", range(4))
def test_at_the_aligned_wrist_the_subproblem_6_twins_of_the_flagged_pair_are_dropped(seed):
    """Where axis 6 lines up with axes 2-4, subproblem 6 has a double root that rounding splits into
    unflagged twins about 1e-8 rad from the flagged theta6-free pair: only the flagged family member is
    returned (no unflagged solution within COINCIDE of a flagged one), every solution FK-exact, ik_batch
    the same count. (Before the fix the twins stayed: 4 and 6 solutions for seeds 0 and 2.)"""
    robot, T = aligned_arm_and_pose(seed)
    sols = robot.ik(T, limits=False)
    flagged = [s for s in sols if s.singular and "theta6 is free" in s.singular]
    assert flagged
    for s in sols:
        assert residual(robot, s.q, T)[0] < 1e-9
        if not s.singular:
            assert all(joint_distance(s.q, f.q, robot.is_prismatic) > 1e-6 for f in flagged)
    assert robot.ik_batch(T[None], limits=False).valid[0].sum() == len(sols)

"""The three-joint arms with a slide, with every DH constant nonzero (the joint offsets
theta_i^0 and d_i^0 too): every pose from FK round-trips through ``ik`` and ``ik_batch``,
judged by FK in tests/oracle.py.

The robot files and the random tables of test_ik_arms.py leave theta_3^0 = 0, where
cos(theta_3^0) = 1 hides a wrong use of it (mutation testing, docs/testing.md).
"""

import numpy as np
import pytest
from oracle import residual
from support import joint_distance, random_q

import dhlab

TABLES = {
    "PRP": ([0.1, 0.2, 0.05], [0.0, -np.pi / 2, 0.0], [0.3, 0.1, 0.04], [0.2, 0.1, 0.3]),
    "RPP": ([0.1, 0.2, 0.05], [0.0, -np.pi / 2, 0.0], [0.3, 0.1, 0.04], [0.2, 0.1, 0.3]),
}


@pytest.mark.parametrize("types", sorted(TABLES))
def test_an_arm_with_a_slide_and_every_offset_nonzero_round_trips(types):
    a, alpha, d, theta = TABLES[types]
    limits = [[0.1, 0.9] if t == "P" else [-np.pi, np.pi] for t in types]
    arm = dhlab.Robot.from_dh(a, alpha, d, theta, types=types, limits=limits)
    assert arm.geometry.name in ("PRP", "cylindrical-RPP"), arm.geometry.reasons
    rng = np.random.default_rng(33)
    Q = random_q(arm, rng, 40)
    T = arm.fk(Q)
    batch = arm.ik_batch(T, limits=False)
    for i in range(len(Q)):
        sols = arm.ik(T[i], limits=False)
        assert min(joint_distance(s.q, Q[i], arm.is_prismatic) for s in sols) < 1e-9
        for s in sols:
            assert residual(arm, s.q, T[i])[0] < 1e-9
        for q in batch.q[i][batch.valid[i]]:
            assert residual(arm, q, T[i])[0] < 1e-9
        assert batch.count[i] == len(sols)

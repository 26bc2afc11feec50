"""A free family at a singular pose, with ``limits=True``: the member returned is inside the
joint limits, reaches the target (FK, tests/oracle.py) and is the in-limit member nearest
the representative, computed here from the family's equation (the Puma's wrist at
theta5 = 0: only theta4 + theta6 is fixed; Siciliano et al., Robotics, 2009, sec. 3.3).
"""

import math

import numpy as np
from oracle import residual

import dhlab

TWO_PI = 2 * math.pi


def puma_with(limits4, limits6):
    p = dhlab.load_robot("puma560")
    lim = np.array(p.limits, dtype=float)
    lim[3], lim[5] = limits4, limits6
    return dhlab.Robot.from_dh(
        p.a, p.alpha, p.d, p.theta, types="RRRRRR", limits=lim.tolist(), base=p.base, tool=p.tool
    )


def nearest_in_limits(total, limits4, limits6, prefer=0.0):
    """theta4 nearest ``prefer`` with theta4 in limits4 and theta6 = total - theta4 + 2 pi k in limits6."""
    best = None
    for k in range(-3, 4):
        lo = max(limits4[0], total + TWO_PI * k - limits6[1])
        hi = min(limits4[1], total + TWO_PI * k - limits6[0])
        if lo <= hi:
            t = min(max(prefer, lo), hi)
            if best is None or abs(t - prefer) < abs(best - prefer):
                best = t
    return best


def test_the_wrist_family_member_inside_shifted_limits_is_the_one_nearest_the_representative():
    limits4, limits6 = [-3.0, 3.0], [4.0, 6.0]  # theta6 only in a range past pi
    arm = puma_with(limits4, limits6)
    q = np.array([0.2, 0.3, -0.4, 1.0, 0.0, 0.1])
    T = arm.fk(q)
    family = [s for s in arm.ik(T, limits=True) if s.singular and "free family" in s.singular]
    assert len(family) == 1
    s = family[0]
    assert residual(arm, s.q, T)[0] < 1e-9
    assert limits4[0] <= s.q[3] <= limits4[1] and limits6[0] - 1e-12 <= s.q[5] <= limits6[1] + 1e-12
    want = nearest_in_limits(1.1, limits4, limits6)
    assert abs(s.q[3] - want) < 1e-9, (s.q, want)
    assert "the member inside the joint limits nearest the representative" in s.singular


def test_the_wrist_family_member_inside_limits_that_exclude_the_representative_is_at_their_edge():
    limits4, limits6 = [0.5, 2.0], [-3.0, 3.0]  # theta4 = 0 is outside
    arm = puma_with(limits4, limits6)
    q = np.array([0.2, 0.3, -0.4, 1.0, 0.0, 0.1])
    T = arm.fk(q)
    (s,) = [s for s in arm.ik(T, limits=True) if s.singular and "free family" in s.singular]
    assert residual(arm, s.q, T)[0] < 1e-9
    assert abs(s.q[3] - nearest_in_limits(1.1, limits4, limits6)) < 1e-9
    assert abs(s.q[3] - 0.5) < 1e-9 and abs(s.q[5] - 0.6) < 1e-9


def test_a_representative_inside_the_limits_after_a_turn_is_kept_as_it_is():
    arm = puma_with([-3.0, 3.0], [4.0, 6.0])  # theta6 = -1.1 is inside as -1.1 + 2 pi
    q = np.array([0.2, 0.3, -0.4, 1.0, 0.0, -2.1])
    T = arm.fk(q)
    (s,) = [s for s in arm.ik(T, limits=True) if s.singular and "theta5 = 0" in s.singular]
    assert residual(arm, s.q, T)[0] < 1e-9
    assert s.q[3] == 0.0 and abs(math.remainder(s.q[5] + 1.1, TWO_PI)) < 1e-9
    assert s.singular.endswith("theta4 = 0 chosen") and "free family" not in s.singular


def test_the_curved_wrist_family_of_a_ur5_is_moved_to_the_edge_of_the_limits_of_theta6():
    ur = dhlab.load_robot("ur5")
    lim = np.array(ur.limits, dtype=float)
    lim[5] = [1.0, 2.0]  # the representative theta6 = 2.8037 is outside
    arm = dhlab.Robot.from_dh(
        ur.a, ur.alpha, ur.d, ur.theta, types="RRRRRR", limits=lim.tolist(), base=ur.base, tool=ur.tool
    )
    T = arm.fk([0.2, -1.0, 1.2, 0.3, 0.0, 0.4])
    family = [s for s in arm.ik(T, limits=True) if s.singular]
    assert len(family) == 2
    for s in family:
        assert residual(arm, s.q, T)[0] < 1e-9
        assert abs(s.q[5] - 2.0) < 1e-9
        assert s.singular == (
            "wrist singular (sin theta5 = 0): axes 2, 3, 4 and 6 are parallel, theta6 is free (theta2..theta4 "
            "follow it); free family: the member inside the joint limits nearest the representative (q6 = 2) chosen"
        )

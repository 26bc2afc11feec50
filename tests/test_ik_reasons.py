"""The words a student reads: why a target is out of reach, what a singular solution's note
says, why classify rejects a table, with the numbers (and their units) computed here.

Mutation testing (docs/testing.md) found these texts unchecked: a test that looks for one
word in a message passes when the message is garbled around it, so these compare the start
of each message, or parse its numbers and compare them with the geometry.
"""

import math
import re

import numpy as np
from oracle import residual

import dhlab
from dhlab import transforms as tf

PI = math.pi


def polar(a1):
    """A polar RP arm whose slide is offset by a1 from axis 1 (A = a1 + a2 cos(theta2) = a1)."""
    return dhlab.Robot.from_dh(
        [a1, 0.0], [-PI / 2, 0.0], [0.2, 0.0], [0.0, 0.0], types="RP", limits=[[-PI, PI], [-1.0, 1.0]]
    )


def test_a_point_too_close_to_the_axis_of_an_offset_polar_arm_says_by_how_much_in_metres():
    arm = polar(0.1)
    sols = arm.ik(tf.pose([0.0, 0.04, 0.3]), limits=False)
    assert len(sols) == 0
    m = re.fullmatch(
        r"out of reach: the point is (\S+) m too close to axis 1 \(the arm's offset "
        r"A = a1 \+ a2 cos\(theta2\) = (\S+) m keeps it at least \|A\| from the axis\)",
        sols.reason,
    )
    assert m, sols.reason
    assert abs(float(m.group(1)) - (0.1 - 0.04)) < 1e-12 and float(m.group(2)) == 0.1


def test_a_polar_arm_with_the_slide_at_zero_has_one_solution_whose_note_says_so():
    arm = polar(0.1)
    sols = arm.ik(arm.fk([0.7, 0.0]), limits=False)
    assert len(sols) == 1 and sols[0].branch == {"reach": "forward"}
    assert sols[0].singular == "the slide is at d2 = 0: forward and backward coincide"
    assert np.linalg.norm(arm.fk(sols[0].q)[:2, 3] - arm.fk([0.7, 0.0])[:2, 3]) < 1e-12


def test_classify_says_why_an_rp_arm_with_parallel_axes_is_not_polar():
    arm = dhlab.Robot.from_dh(
        [0.1, 0.0], [0.0, 0.0], [0.2, 0.0], [0.0, 0.0], types="RP", limits=[[-PI, PI], [-1.0, 1.0]]
    )
    assert "not polar-RP: axes 1 and 2 are not perpendicular (alpha_1 = 0°, need ±90° for a polar arm)" in (
        dhlab.classify(arm).reasons
    )


def test_a_pan_tilt_head_looking_along_the_pan_axis_says_up_or_down():
    head = dhlab.load_robot("pan_tilt_rr")
    for where, R in (("up", tf.roty(-PI / 2)), ("down", tf.roty(PI / 2))):
        T = tf.pose([0.0, 0.0, 0.3]) @ np.block([[R, np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]])
        sols = head.ik(T, limits=False)
        assert T[2, 0] == (1.0 if where == "up" else -1.0)
        assert len(sols) == 1
        assert sols[0].singular == f"the line of sight points along the pan axis ({where}): theta1 is free (0 chosen)"


def test_a_prp_target_on_the_cylinder_of_the_offset_slide_says_the_branches_coincide():
    arm = dhlab.Robot.from_dh(
        a=[0, 0.1, 0],
        alpha=[0, -PI / 2, 0],
        d=[0.5, 0, 0],
        theta=[0, 0, 0],
        types="PRP",
        limits=[[0, 0.5], [-PI, PI], [0, 0.6]],
    )
    p = arm.fk([0.28031326622587116, -2.410763772196594, 0.0])[:3, 3]
    sols = arm.ik(position=p, limits=False)
    assert [s.singular for s in sols] == [
        "the point is on the cylinder the offset slide sweeps: d3 = 0, both reach branches coincide"
    ]


def _six(types, a, alpha, d):
    limits = [[0.0, 1.0] if t == "P" else [-PI, PI] for t in types]
    return dhlab.Robot.from_dh(a, alpha, d, [0.0] * 6, types=types, limits=limits)


def test_a_general_6r_is_told_which_offset_keeps_its_wrist_from_meeting_in_a_point():
    arm = _six(
        "RRRRRR", [0.1, 0.4, 0.3, 0.0, 0.0, 0.0], [0.3, -1.2, 0.7, 1.1, -0.9, 0.5], [0.2, 0.03, -0.05, 0.1, 0.05, 0.08]
    )
    assert arm.geometry.name == "none"
    last = dhlab.classify(arm).reasons[-1]
    assert last.startswith("Pieper's condition fails: no three consecutive axes meet in a point or are parallel")
    assert last.endswith("; nearest: axes 4, 5, 6 would meet in a point with d_5 = 0 (is 0.05 m)")


def test_an_unsolved_six_joint_arm_with_three_parallel_axes_is_told_pieper_holds():
    arm = _six(
        "RRRRRP", [0.1, 0.4, 0.3, 0.05, 0.07, 0.0], [0.0, 0.0, 0.7, 1.1, -0.9, 0.5], [0.2, 0.03, -0.05, 0.1, 0.05, 0.08]
    )
    assert (
        "axes 1, 2, 3 are parallel (Pieper's condition): a closed form exists, but it is not one of dhlab's "
        "textbook classes" in dhlab.classify(arm).reasons
    )


def _pose(R, p):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def test_a_pitch_arm_with_its_end_point_on_axis_1_takes_theta1_from_the_approach():
    arm = dhlab.load_robot("openmanipulator_x")
    T = arm.base @ _pose(tf.rotz(0.4) @ tf.roty(-1.0), [0.0, 0.0, 0.15])
    sols = arm.ik(T, limits=False)
    assert len(sols) == 4
    for s in sols:
        assert residual(arm, s.q, T)[0] < 1e-9
        assert abs(math.remainder(s.q[0] - 0.4, PI)) < 1e-12
        assert s.singular == (
            "the end point is on axis 1: theta1 moves neither it nor the pitch; "
            "theta1 taken from the target's approach direction"
        )


def test_a_pitch_arm_with_its_end_point_and_approach_on_axis_1_has_theta1_free():
    arm = dhlab.load_robot("openmanipulator_x")
    T = arm.base @ _pose(tf.roty(-PI / 2), [0.0, 0.0, 0.25])
    sols = arm.ik(T, limits=False)
    assert len(sols) == 4
    for s in sols:
        assert residual(arm, s.q, T)[0] < 1e-9
        assert s.singular == (
            "the end point is on axis 1: theta1 moves neither it nor the pitch; "
            "the approach is vertical too: theta1 is free (0 chosen)"
        )


def test_a_wrist_rrr_at_its_singularity_names_its_own_joints():
    wrist = dhlab.load_robot("wrist_rrr")
    (s,) = wrist.ik(wrist.fk([0.7, 0.0, -0.2]), limits=False)
    assert s.singular == (
        "wrist singular (theta2 = 0): theta1 and theta3 are free, only theta1 + theta3 = 0.5 rad is fixed; "
        "theta1 = 0 chosen"
    )


def test_classify_gives_the_offsets_that_keep_three_axes_from_meeting_in_metres():
    arm = dhlab.Robot.from_dh(
        [0.1, 0, 0], [-PI / 2, PI / 2, 0], [0, 0, 0.1], [0, 0, 0], types="RRR", limits=[[-3, 3]] * 3
    )
    assert (
        "not wrist-RRR: axes 1, 2, 3 do not meet in one point (a_1 = 0.1 m, a_2 = 0 m, d_2 = 0 m; a spherical "
        "wrist needs all three 0, and no two axes parallel)"
    ) in dhlab.classify(arm).reasons


def test_classify_gives_the_twist_of_each_parallel_pair_of_a_three_parallel_arm():
    arm = _six(
        "RRRRRR",
        [0.1, 0.4, 0.35, 0.05, 0.07, 0.02],
        [0.7, 0.0, 0.0, -1.1, 0.9, 0.3],
        [0.2, 0.03, -0.05, 0.1, 0.12, 0.08],
    )
    reasons = dhlab.classify(arm).reasons
    assert arm.geometry.name == "three-parallel-6R"
    for text in (
        "axes 2 and 3 are parallel (alpha_2 = 0°)",
        "axes 2 and 3 are 0.4 m apart (a_2)",
        "axes 3 and 4 are parallel (alpha_3 = 0°)",
        "axes 1 and 2 are not parallel (alpha_1 = 40.107°)",
    ):
        assert text in reasons


def test_a_5r_pitch_arm_with_a_vertical_roll_axis_on_axis_1_turns_theta1_and_theta5_together():
    arm = dhlab.load_robot("youbot_arm")
    T = arm.base @ _pose(tf.rotx(PI), [0.0, 0.0, 0.15])
    sols = arm.ik(T, limits=False)
    assert len(sols) >= 2
    for s in sols:
        assert residual(arm, s.q, T)[0] < 1e-9
        assert s.singular == (
            "the end point is on axis 1: theta1 moves neither it nor the pitch; the approach is vertical too: "
            "theta1 and theta5 turn together (theta1 = 0 chosen)"
        )


def test_a_spherical_rrp_target_at_the_origin_of_frame_2_is_one_right_shoulder_solution():
    arm = dhlab.load_robot("spherical_rrp")
    p = arm.frames([0.3, 0.2, 0.0])[2][:3, 3]
    (s,) = arm.ik(position=p, limits=False)
    assert np.linalg.norm(arm.fk(s.q)[:3, 3] - p) < 1e-12
    assert s.branch == {"shoulder": "right", "d3": "positive"}
    assert s.singular.endswith(
        "; the point is at the origin of frame 2 (d3 + offset = 0): theta2 is free; theta2 = 0 chosen"
    )


ELBOW_NOTE = "elbow singular: the arm is fully stretched or folded, elbow up and down coincide"


def test_a_stretched_elbow_3r_says_so_and_nothing_else():
    arm = dhlab.load_robot("elbow_3r")
    p = arm.fk([0.3, 0.4, 0.0])[:3, 3]
    sols = arm.ik(position=p, limits=False)
    assert len(sols) == 2 and [s.singular for s in sols] == [ELBOW_NOTE, ELBOW_NOTE]
    assert all(np.linalg.norm(arm.fk(s.q)[:3, 3] - p) < 1e-9 for s in sols)


def test_a_stretched_elbow_3r_on_axis_1_gives_both_notes():
    arm = dhlab.load_robot("elbow_3r")
    p = arm.fk([0.3, PI / 2, 0.0])[:3, 3]
    (s,) = arm.ik(position=p, limits=False)
    assert np.linalg.norm(arm.fk(s.q)[:3, 3] - p) < 1e-9
    assert s.singular.startswith("the point is on axis 1: theta1 is free; theta1 = ")
    assert s.singular.endswith(" rad chosen; " + ELBOW_NOTE)


def test_a_spherical_rrp_target_just_off_the_shoulder_cylinder_is_flagged_close():
    arm = dhlab.load_robot("spherical_rrp")
    p = [0.154 * (1 + 3e-15), 0.0, 0.6]  # |d2| = 0.154: left and right differ by ~1e-8 rad
    sols = arm.ik(position=p, limits=False)
    assert len(sols) == 4
    for s in sols:
        assert np.linalg.norm(arm.fk(s.q)[:3, 3] - p) < 1e-9
        assert s.singular == (
            "shoulder nearly singular: the point is close to distance |d2| from axis 1, left and right are close"
        )


def test_classify_reads_the_puma_as_an_elbow_arm_with_a_spherical_wrist_in_its_own_numbers():
    reasons = dhlab.classify(dhlab.load_robot("puma560")).reasons
    assert reasons == [
        "axes 1 and 2 are perpendicular (alpha_1 = 90°)",
        "axes 2 and 3 are parallel (alpha_2 = 0°)",
        "the upper arm has length a_2 = 0.4318 m",
        "axes 3 and 4 are perpendicular (alpha_3 = -90°)",
        f"the forearm has length sqrt(a_3^2 + d_4^2) = {math.hypot(0.0203, 0.4318):.6g} m",
        "axes 4, 5, 6 meet in a point (a_4 = 0 m)",
        "axes 4, 5, 6 meet in a point (a_5 = 0 m)",
        "axes 4, 5, 6 meet in a point (d_5 = 0 m)",
        "axes 4 and 5 are perpendicular (alpha_4 = 90°)",
        "axes 5 and 6 are perpendicular (alpha_5 = -90°)",
    ]


def test_a_pitch_arm_target_out_of_reach_gives_the_shortfall_of_both_shoulders():
    arm = dhlab.load_robot("openmanipulator_x")
    sols = arm.ik(tf.pose([2.0, 0.0, 0.1]), limits=False)
    assert len(sols) == 0
    part = r"out of reach by (\S+) m: the point is (\S+) m from axis 2, the arm reaches (\S+) m"
    m = re.fullmatch(
        rf"out of reach: the wrist point on axis 4 cannot be placed \(front: {part}; back: {part}\)", sols.reason
    )
    assert m, sols.reason
    short, dist, reach = (float(x) for x in m.groups()[:3])
    assert abs(short - (dist - reach)) < 1e-5 and dist > reach > 0


def test_a_regular_pitch_arm_solution_has_no_singular_note():
    arm = dhlab.load_robot("openmanipulator_x")
    T = arm.fk([0.3, -0.4, 0.6, 0.2])
    sols = arm.ik(T, limits=False)
    assert len(sols) == 4 and all(s.singular is None for s in sols)
    assert all(residual(arm, s.q, T)[0] < 1e-9 for s in sols)

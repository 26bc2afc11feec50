"""What a student reads when an IK answer misses: ex06's grader says how far FK of the answer
lands from the target, and the right answer gets full marks. In-process
(``dhlab.grading.check``), so mutation testing sees the grader run (docs/testing.md)."""

import re
from pathlib import Path

from helpers_exercises import solution_namespace

from dhlab.grading import check

ROOT = Path(__file__).resolve().parents[1]


def feedback(report, task):
    return "\n".join(next(t for t in report.tasks if t["task"] == task)["feedback"])


def test_an_elbow_3r_answer_with_the_elbow_left_straight_is_told_how_far_it_lands():
    ns = solution_namespace("ex06_elbow_3r")
    full = check("ex06", ns)
    assert full.score == full.max_score
    right = ns["ik_elbow"]
    ns["ik_elbow"] = lambda p: [[q[0], q[1], 0.0] for q in right(p)]  # q3 = 0: the arm stretched
    r = check("ex06", ns)
    fb = feedback(r, "ik_elbow")
    assert r.score < full.score
    misses = [float(x) for x in re.findall(r"FK of your answer lands (\S+) m from the target", fb)]
    assert misses and all(m > 1e-6 for m in misses), fb

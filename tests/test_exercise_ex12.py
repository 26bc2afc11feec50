"""Exercise 12 (the Puma's offset elbow arm): the grader's reference agrees with dhlab's solver
and with FK, and wrong answers get feedback that says what is wrong."""

import json
import math
import re
from pathlib import Path

import numpy as np
from support import write_notebook

import dhlab
from dhlab.grading import EXERCISES
from dhlab.grading.exercises import ex12_offset_elbow as ex12

PUMA = dhlab.load_robot("puma560")
ROOT = Path(__file__).resolve().parents[1]


def _wrist_centre(q123):
    return PUMA.frames(np.r_[q123, 0.0, 0.0, 0.0])[4][:3, 3]


def test_reference_solutions_put_the_wrist_centre_on_the_target():
    cases = EXERCISES["ex12"].cases()["ik_offset_arm"]
    counts = {}
    for case in cases:
        for q in case.expected:
            np.testing.assert_allclose(_wrist_centre(q), case.args[0], atol=1e-9)
        counts.setdefault(case.label[:5], set()).add(len(case.expected))
    assert counts[""] == {4} and counts["arm s"] == {2} and counts["m = 0"] == {2}
    assert all(not c.expected for c in cases if "unreachable" in c.label)


def test_reference_agrees_with_dhlab_ik_branch_by_branch():
    rng = np.random.default_rng(12)
    for _ in range(40):
        q = rng.uniform(-math.pi, math.pi, 6)
        T = PUMA.fk(q)
        p = T[:3, :3] @ np.zeros(3) + PUMA.frames(q)[4][:3, 3]
        ours = {ex12.arm_branch(s): np.asarray(s) for s in ex12.ik_offset_arm(p)}
        assert len(ours) == 4
        for sol in PUMA.ik(T, limits=False):
            key = (sol.branch["shoulder"], sol.branch["elbow"])
            diff = np.angle(np.exp(1j * (sol.q[:3] - ours[key])))
            assert np.abs(diff).max() < 1e-9, key


def test_shoulder_angles_satisfy_the_lateral_offset_equation():
    for case in EXERCISES["ex12"].cases()["shoulder_angles"]:
        px, py = case.args[0][:2]
        for t1, m in case.expected:
            rz = np.array([[math.cos(t1), -math.sin(t1)], [math.sin(t1), math.cos(t1)]])
            np.testing.assert_allclose(rz @ [m, -ex12._dims()[3]], [px, py], atol=1e-9)


def _feedback(task, answer):
    t = EXERCISES["ex12"].task(task)
    return [t.compare(answer(case), case) for case in EXERCISES["ex12"].cases()[task]]


def test_forgetting_the_forearm_angle_is_told_where_the_wrist_centre_lands():
    def no_gamma(p):
        return [[q1, q2, q3 + math.atan2(ex12._dims()[4], ex12._dims()[2])] for q1, q2, q3 in ex12.ik_offset_arm(p)]

    fb = [f for f in _feedback("ik_offset_arm", lambda c: no_gamma(c.args[0])) if f]
    assert len(fb) >= 20
    assert all("the wrist centre of your answer lands" in f for f in fb)
    assert any("elbow" in f and "shoulder" in f for f in fb)  # the missing solution is named by its branch


def test_only_the_right_shoulder_is_told_which_branches_are_missing():
    def right_only(p):
        return [q for q in ex12.ik_offset_arm(p) if ex12.arm_branch(q)[0] == "right"]

    fb = [f for f in _feedback("ik_offset_arm", lambda c: right_only(c.args[0])) if f]
    assert fb and all("missing" in f and "shoulder left" in f for f in fb if "m = 0" not in f)


def test_ignoring_the_offset_d_gets_feedback_on_theta1():
    def no_offset(p):
        return [
            [math.atan2(p[1], p[0]), math.hypot(p[0], p[1])],
            [math.atan2(p[1], p[0]) + math.pi, -math.hypot(p[0], p[1])],
        ]

    fb = [f for f in _feedback("shoulder_angles", lambda c: no_offset(c.args[0])) if f]
    missing = [f for f in fb if "missing" in f]
    assert len(fb) >= 20 and missing
    # the entries are named theta1 and m (m is a distance, not a joint q2)
    assert all("theta1" in f for f in missing)
    assert not any(re.search(r"\bq[12]\b", f) for f in missing)


def test_a_wrong_m_is_named_m_in_the_feedback():
    def half_m(p):
        return [[t1, m / 2] for t1, m in ex12.shoulder_angles(p)]

    fb = [f for f in _feedback("shoulder_angles", lambda c: half_m(c.args[0])) if f]
    assert fb and all("theta1 matches, m is off by" in f for f in fb)


def test_the_m_zero_case_expects_the_one_entry_the_task_asks_for():
    for seed in (None, 0, 1, 2, 3):
        cases = [c for c in EXERCISES["ex12"].cases(seed)["shoulder_angles"] if c.label.startswith("m = 0")]
        assert len(cases) == 2
        for case in cases:
            (row,) = case.expected  # one entry, not two nearly equal ones from the rounding of m
            assert row[1] == 0.0


def test_task_1_hints_are_about_the_shoulder():
    hints = [c.hint for c in EXERCISES["ex12"].cases()["shoulder_angles"]]
    assert hints and all("gamma" not in h and "elbow" not in h for h in hints)
    generic = [c.hint for c in EXERCISES["ex12"].cases()["shoulder_angles"] if not c.label]
    assert generic and all("D" in h and "m" in h and "left: m < 0" in h for h in generic)


def test_a_graded_notebook_that_forgets_gamma_keeps_task_1_and_is_told_where_task_2_lands(tmp_path):
    import json

    from dhlab.grading import grade_path

    solution = json.loads((ROOT / "exercises" / "solutions" / "ex12_offset_elbow.ipynb").read_text())
    code = [
        "".join(c["source"])
        for c in solution["cells"]
        if c["cell_type"] == "code" and "check(" not in "".join(c["source"])
    ]
    code = [c.replace("out.append([q1, q2, phi - gamma])", "out.append([q1, q2, phi])") for c in code]
    assert any("out.append([q1, q2, phi])" in c for c in code)
    write_notebook(tmp_path / "forgot_gamma_ex12.ipynb", "ex12", code)
    (report,) = grade_path(tmp_path / "forgot_gamma_ex12.ipynb")
    tasks = {t["task"]: t for t in report.tasks}
    assert tasks["shoulder_angles"]["score"] == 3
    assert tasks["ik_offset_arm"]["score"] < 1
    assert any("the wrist centre of your answer lands" in f for f in tasks["ik_offset_arm"]["feedback"])


def test_the_forearm_offset_the_text_describes_is_what_fk_does():
    """From axis 3 the wrist centre is a3 along x3, then d4 along z3 (not -y3): in frame 3 it is at (0, 0, d4)."""
    rng = np.random.default_rng(12)
    a3, d4 = PUMA.a[2], PUMA.d[3]
    for q in rng.uniform(-np.pi, np.pi, size=(20, 6)):
        F = PUMA.frames(q)
        in3 = np.linalg.solve(F[3], np.r_[F[4][:3, 3], 1.0])[:3]
        np.testing.assert_allclose(in3, [0.0, 0.0, d4], atol=1e-12)
        # and before the twist alpha_3: a3 along x, d4 at right angles to it in the arm plane
        R = F[2][:3, :3] @ np.array([[np.cos(q[2]), -np.sin(q[2]), 0], [np.sin(q[2]), np.cos(q[2]), 0], [0, 0, 1]])
        local = R.T @ (F[4][:3, 3] - F[2][:3, 3])
        np.testing.assert_allclose(local[:2], [a3, d4], atol=1e-12)
    for path in (
        ROOT / "exercises" / "ex12_offset_elbow.ipynb",
        ROOT / "exercises" / "solutions" / "ex12_offset_elbow.ipynb",
    ):
        text = path.read_text(encoding="utf-8")
        assert "-y_3" not in text and "along $z_3$" in text, path
    assert "-y_3" not in ex12.__doc__


def test_the_exercise_notebooks_of_ex07_and_ex12_have_cell_ids_and_validate_without_warnings():
    import warnings

    import nbformat

    for stem in ("ex07_spherical_wrist", "ex12_offset_elbow"):
        for folder in (ROOT / "exercises", ROOT / "exercises" / "solutions"):
            raw = (folder / f"{stem}.ipynb").read_text(encoding="utf-8")
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                nb = nbformat.reads(raw, as_version=4)
                nbformat.validate(nb)
            stored = json.loads(raw)["cells"]  # the ids are in the file, not made up when read
            assert all("id" in c for c in stored) and len({c["id"] for c in stored}) == len(stored), stem

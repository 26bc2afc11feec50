"""The exercise notebooks: solutions get full marks, untouched notebooks get 0 and useful feedback."""

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from dhlab.grading import EXERCISES, grade_path
from dhlab.grading._exercise import compare_solution_set
from dhlab.grading.exercises import ex04_planar_2r, ex06_elbow_3r, ex08_quintic
from dhlab.robot import load_robot
from dhlab.robot_file import robot_names

ROOT = Path(__file__).resolve().parents[1]
EXERCISE_DIR = ROOT / "exercises"


@pytest.fixture(scope="module")
def graded():
    """Grade exercises/ (students' notebooks and solutions) once, two notebooks at a time."""
    reports = grade_path(EXERCISE_DIR, jobs=2)
    return {Path(r.notebook).relative_to(EXERCISE_DIR).as_posix(): r for r in reports}


def test_there_is_a_student_notebook_and_a_solution_for_every_exercise():
    assert len(EXERCISES) >= 9
    for ex in EXERCISES.values():
        assert (EXERCISE_DIR / f"{ex.notebook}.ipynb").exists(), ex.notebook
        assert (EXERCISE_DIR / "solutions" / f"{ex.notebook}.ipynb").exists(), ex.notebook
        assert re.fullmatch(r"ex\d\d_[a-z0-9_]+", ex.notebook)


def test_every_solution_scores_full_marks(graded):
    for ex in EXERCISES.values():
        r = graded[f"solutions/{ex.notebook}.ipynb"]
        assert r.exercise == ex.id
        assert r.score == r.max_score == ex.max_score, str(r)
        assert not r.problems, r.problems


def test_every_untouched_student_notebook_scores_zero_with_helpful_messages(graded):
    for ex in EXERCISES.values():
        r = graded[f"{ex.notebook}.ipynb"]
        assert r.score == 0 and r.max_score == ex.max_score, str(r)
        assert not r.problems, r.problems  # the stubs raise only when called, not when defined
        for t in r.tasks:
            assert any("not written yet" in f and "# YOUR CODE HERE" in f for f in t["feedback"]), t


def test_student_notebooks_have_stubs_points_and_a_check_cell():
    for ex in EXERCISES.values():
        nb = json.loads((EXERCISE_DIR / f"{ex.notebook}.ipynb").read_text())
        assert nb["metadata"]["dhlab_exercise"] == ex.id
        code = ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code"]
        text = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
        for t in ex.tasks:
            stub = next(src for src in code if src.startswith(f"def {t.function}("))
            assert "# YOUR CODE HERE\n    raise NotImplementedError" in stub
            assert f"`{t.function}`" in text and f"({t.points:g} points)" in text
        assert code[-1] == f'dhlab.grading.check("{ex.id}", globals())'
        assert f"**{ex.max_score:g}**" in text


def test_exercises_do_not_depend_on_the_course_notebooks():
    for path in EXERCISE_DIR.rglob("*.ipynb"):
        assert "notebooks/" not in path.read_text(), path


# ------------------------------------------------------- the grader's references are right
def test_planar_2r_reference_solutions_reach_their_target():
    for case in EXERCISES["ex04"].cases()["ik_2r"]:
        for q in case.expected:
            assert np.allclose(ex04_planar_2r.fk(q), case.args, atol=1e-9)
        if case.label.startswith("unreachable"):
            assert case.expected == []


def test_scara_reference_solutions_reach_their_target_by_dhlab_fk():
    scara = load_robot("scara")
    cases = EXERCISES["ex05"].cases()["scara_ik"]
    for case in cases:
        for q in case.expected:
            assert np.allclose(scara.fk(q), case.args[0], atol=1e-9)
    assert sum(len(c.expected) == 2 for c in cases) >= 25
    assert all(c.expected == [] for c in cases if c.label.startswith("unreachable"))


def test_elbow_3r_reference_gives_four_solutions_that_reach_the_point():
    arm = load_robot("elbow_3r")
    cases = EXERCISES["ex06"].cases()["ik_elbow"]
    for case in cases:
        for q in case.expected:
            assert np.allclose(arm.fk(q)[:3, 3], case.args[0], atol=1e-9)
        branches = {ex06_elbow_3r.arm_branch(q) for q in case.expected}
        if case.label == "":
            assert len(branches) == 4
    assert all(c.expected == [] for c in cases if c.label.startswith("unreachable"))


def test_zyz_and_puma_wrist_references_rebuild_the_rotation():
    from dhlab.transforms import matrix_from_zyz, wrap_angle, zyz_from_matrix

    for case in EXERCISES["ex07"].cases()["zyz_angles"]:
        assert len(case.expected) == (1 if "(singular)" in case.label else 2)
        for zyz in case.expected:
            assert np.allclose(matrix_from_zyz(zyz), case.args[0], atol=1e-9)
        # dhlab's own conversion (psi = 0 at the singularity) is a member of the grader's family;
        # away from it, it is one of the two solutions, and with its twin (phi + pi, -theta,
        # psi + pi) the full answer, while one solution alone is not
        compare = EXERCISES["ex07"].task("zyz_angles").compare
        zyz = zyz_from_matrix(case.args[0])
        if len(case.expected) == 1:
            assert compare([zyz], case) is None
        else:
            twin = [wrap_angle(zyz[0] + np.pi), -zyz[1], wrap_angle(zyz[2] + np.pi)]
            assert compare([zyz, twin], case) is None
            assert compare([zyz], case) is not None
        if "(singular)" in case.label:
            assert case.expected[0][0] == 0.0  # the representative: phi = 0, as the wrist solver's theta4 = 0
    puma = load_robot("puma560")
    for case in EXERCISES["ex07"].cases()["puma_wrist"]:
        R, q123 = case.args
        for q456 in case.expected:
            assert np.allclose(puma.fk(np.r_[q123, q456])[:3, :3], R, atol=1e-9)


def test_puma_wrist_feedback_names_the_wrist_joints_q4_to_q6():
    task = EXERCISES["ex07"].task("puma_wrist")
    cases = [c for c in EXERCISES["ex07"].cases()["puma_wrist"] if not c.label]

    def q5_off(case):  # the sign of q5 kept as theta: q4 and q6 right, q5 wrong
        return [[q4, q5 + 0.3, q6] for q4, q5, q6 in case.expected]

    fb = [task.compare(q5_off(c), c) for c in cases]
    assert all(fb)
    assert all("q4, q6 match, q5 is off by 0.3" in f for f in fb), fb[0]
    assert not any(re.search(r"\bq[123]\b", f) for f in fb)


def test_zyz_feedback_names_the_euler_angles():
    task = EXERCISES["ex07"].task("zyz_angles")
    case = next(c for c in EXERCISES["ex07"].cases()["zyz_angles"] if not c.label)
    fb = task.compare([[phi, theta, psi + 0.2] for phi, theta, psi in case.expected], case)
    assert "phi, theta match, psi is off by 0.2" in fb


def test_solution_set_labels_must_name_every_entry():
    with pytest.raises(ValueError, match="labels: 2 names for 3 entries"):
        compare_solution_set([True] * 3, labels=("a", "b"))


def test_quintic_reference_meets_its_boundary_conditions_and_derivatives():
    rng = np.random.default_rng(8)
    q0, v0, a0, q1, v1, a1 = rng.uniform(-2, 2, 6)
    T = 1.7
    c = ex08_quintic.quintic_coefficients(q0, v0, a0, q1, v1, a1, T)
    p = np.polynomial.Polynomial(c)
    assert np.allclose([p(0), p.deriv()(0), p.deriv(2)(0), p(T), p.deriv()(T), p.deriv(2)(T)], [q0, v0, a0, q1, v1, a1])
    t = np.linspace(0, T, 2001)
    q, qd, qdd = ex08_quintic.quintic([0.0], [1.0], T, t)
    assert np.isclose(qd.max(), 15 / 8 / T, rtol=1e-6) and np.isclose(
        np.abs(qdd).max(), 10 / np.sqrt(3) / T**2, rtol=1e-5
    )
    assert np.allclose(np.gradient(q[:, 0], t), qd[:, 0], atol=1e-5)


def test_quintic_reference_agrees_with_dhlab_trajectory():
    import dhlab.trajectory as traj

    q0, q1 = np.array([0.1, -0.5]), np.array([1.2, 0.4])
    tr = traj.joint_trajectory(q0, q1, 2.0, profile="quintic", dt=0.01)
    q, qd, qdd = ex08_quintic.quintic(q0, q1, 2.0, np.asarray(tr.t))
    assert np.allclose(tr.q, q, atol=1e-9) and np.allclose(tr.qd, qd, atol=1e-9)


def test_scara_and_elbow_references_agree_with_dhlab_ik():
    scara, arm = load_robot("scara"), load_robot("elbow_3r")
    compare4, compare3 = compare_solution_set([True, True, False, True]), compare_solution_set([True] * 3)
    for case in EXERCISES["ex05"].cases()["scara_ik"]:
        if case.label == "":
            assert compare4(scara.ik(case.args[0], limits=False).q, case) is None
    for case in EXERCISES["ex06"].cases()["ik_elbow"]:
        if case.label == "":
            assert compare3(arm.ik(position=case.args[0], limits=False).q, case) is None


def test_classify_cases_cover_every_class_and_the_course_robots():
    from dhlab.grading.exercises.ex09_classify import LABELS

    cases = EXERCISES["ex09"].cases()["classify_table"]
    assert {c.expected for c in cases} == set(LABELS)
    by_robot = {c.label: c.expected for c in cases if c.label.startswith("robots/")}
    assert by_robot["robots/puma560.yaml"] == by_robot["robots/puma560_mdh.yaml"] == "elbow-wrist-6R"
    assert by_robot["robots/ur5.yaml"] == "ur-6R" and by_robot["robots/stanford_arm.yaml"] == "stanford-6R"


def _robot_from_table(types, a, alpha, d, theta):
    import math

    from dhlab import Robot

    limits = [[0.0, 1.0] if t == "P" else [-math.pi, math.pi] for t in types]
    return Robot.from_dh(a, alpha, d, theta, types=types, limits=limits, name=f"random {types}")


def test_classify_reference_uses_dhlab_names_and_agrees_with_dhlab_classify_on_every_robot_file():
    import dhlab
    from dhlab.grading.exercises.ex09_classify import LABELS, ROBOTS, classify_table, table_of
    from dhlab.ik.classify import registry

    assert set(ROBOTS) == set(robot_names())
    dhlab_names = {g.NAME for g in registry()}
    assert set(LABELS) == dhlab_names | {"none"}
    for name in ROBOTS:
        robot = dhlab.load_robot(name)
        assert classify_table(*table_of(robot)) == dhlab.classify(robot).name, name


def test_classify_reference_agrees_with_dhlab_classify_on_random_tables_of_every_class():
    import dhlab
    from dhlab.grading.exercises.ex09_classify import LABELS

    cases = [c for c in EXERCISES["ex09"].cases()["classify_table"] if not c.label.startswith("robots/")]
    random_classes = {c.expected for c in cases if c.label == "random table"}
    assert random_classes == set(LABELS) - {"none"}  # every class, unbroken, among the random tables
    assert sum(c.expected == "none" for c in cases if c.label.startswith("random table, ")) >= 10
    for case in cases:
        got = dhlab.classify(_robot_from_table(*case.args)).name
        assert got == case.expected, f"{case.label}: {case.show}: grader {case.expected!r}, dhlab {got!r}"


def test_classify_reference_agrees_with_dhlab_classify_on_fresh_seeded_tables():
    import dhlab
    from dhlab.grading.exercises import ex09_classify

    for seed in range(5):
        for table, label in ex09_classify._random_tables(np.random.default_rng(seed)):
            expected = ex09_classify.classify_table(*table)
            got = dhlab.classify(_robot_from_table(*table)).name
            assert got == expected, f"seed {seed}, {label}: {table}: grader {expected!r}, dhlab {got!r}"


def test_importing_dhlab_grading_stays_light():
    import subprocess

    code = "import sys, dhlab.grading; print(sorted({'pandas', 'sympy', 'matplotlib', 'pybullet', 'meshcat'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_every_exercise_notebook_has_cell_ids_and_validates_without_warnings():
    import warnings

    import nbformat

    paths = sorted(EXERCISE_DIR.glob("ex*.ipynb")) + sorted((EXERCISE_DIR / "solutions").glob("ex*.ipynb"))
    assert len(paths) == 2 * len(EXERCISES)
    for path in paths:
        raw = path.read_text(encoding="utf-8")
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # MissingIDFieldWarning, on every read including dhlab grade's
            nbformat.validate(nbformat.reads(raw, as_version=4))
        stored = json.loads(raw)["cells"]  # the ids are in the file, not made up when read
        ids = [c.get("id") for c in stored]
        assert None not in ids and len(set(ids)) == len(ids), path.name

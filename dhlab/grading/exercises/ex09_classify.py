"""Exercise 9: classify DH tables by the closed form that solves them (ik-notes sec. 2).

The rules test :math:`\\sin\\alpha` and :math:`\\cos\\alpha`, never raw angles (tolerance 1e-9):
PAR(i): axes i and i+1 parallel, :math:`|\\sin\\alpha_i| < \\epsilon`; ORTHO(i):
:math:`|\\cos\\alpha_i| < \\epsilon`; a length is zero when :math:`|x| < \\epsilon`. The
reference is the grader's own rule list below (the course's simplified decision table); the
student's code runs with ``dhlab.classify`` disabled. Cases: every robot in ``robots/`` (in
standard DH) and seeded random tables built to sit on either side of each rule.
"""

from __future__ import annotations

import math

import numpy as np

from ...robot import load_robot
from ...robot_file import find_robot_file
from .._exercise import Case, Exercise, Task, compare_label

NAME = "ex09_classify"
TOL = 1e-9
LABELS = ("planar-2R", "planar-3R", "elbow-3R", "cartesian", "cylindrical", "spherical-arm", "SCARA",
          "elbow-wrist-6R", "UR-6R", "stanford-6R", "none")
RELATIONS = ("coincident", "parallel", "intersecting", "skew")
ROBOTS = ("planar_2r", "planar_3r", "cartesian_ppp", "cylindrical_rpp", "spherical_rrp", "scara", "scara_rrp",
          "elbow_3r", "stanford_arm", "puma560", "puma560_mdh", "irb140", "kr5", "ur5", "ur10")


def axis_relation(a, alpha):
    """How joint axes i and i+1 relate, from link i's a_i and alpha_i."""
    parallel, zero = abs(math.sin(alpha)) < TOL, abs(a) < TOL
    if parallel:
        return "coincident" if zero else "parallel"
    return "intersecting" if zero else "skew"


def _rotation_z_axes(alpha, theta):
    """z_0, z_1, z_2, ... of the chain at q = 0 (rotations only)."""
    R, out = np.eye(3), [np.array([0.0, 0.0, 1.0])]
    for al, th in zip(alpha, theta):
        c, s, ca, sa = math.cos(th), math.sin(th), math.cos(al), math.sin(al)
        R = R @ np.array([[c, -s * ca, s * sa], [s, c * ca, -c * sa], [0, sa, ca]])
        out.append(R[:, 2])
    return out


def classify_table(types, a, alpha, d, theta):
    """The class of a standard DH table (first matching rule wins; see the notebook)."""
    n = len(types)
    par = [abs(math.sin(v)) < TOL for v in alpha]
    ortho = [abs(math.cos(v)) < TOL for v in alpha]
    zero = lambda x: abs(x) < TOL  # noqa: E731

    def wrist():  # joints 4-6: a spherical wrist with orthogonal twists
        return ortho[3] and ortho[4] and zero(a[3]) and zero(a[4]) and zero(d[4])

    def spherical_arm():
        return types[:3] == "RRP" and ortho[0] and ortho[1] and zero(a[0]) and zero(a[1]) and zero(a[2])

    if types == "RR" and par[0]:
        return "planar-2R"
    if types == "RRR" and par[0] and par[1]:
        return "planar-3R"
    if types == "RRR" and ortho[0] and par[1] and not zero(a[1]):
        return "elbow-3R"
    if types == "PPP" and abs(np.linalg.det(np.array(_rotation_z_axes(alpha, theta)[:3]))) > TOL:
        return "cartesian"
    if types == "RPP" and par[0] and ortho[1]:
        return "cylindrical"
    if n == 3 and spherical_arm():
        return "spherical-arm"
    if types in ("RRP", "RRPR") and all(par[: n - 1]) and not zero(a[0]) and not zero(a[1]):
        return "SCARA"
    if types == "RRRRRR" and ortho[0] and par[1] and ortho[2] and wrist():
        return "elbow-wrist-6R"
    if (types == "RRRRRR" and zero(a[0]) and ortho[0] and par[1] and par[2] and ortho[3] and ortho[4]
            and zero(a[3]) and zero(a[4]) and not zero(d[4])):
        return "UR-6R"
    if types == "RRPRRR" and spherical_arm() and wrist():
        return "stanford-6R"
    return "none"


def table_of(robot):
    r = robot.to_standard()
    return (r.joint_types, [float(v) for v in r.a], [float(v) for v in r.alpha], [float(v) for v in r.d],
            [float(v) for v in r.theta])


def _random_tables(rng):
    """Random tables around each rule: each class, and the same with one rule broken."""
    L = lambda: float(rng.uniform(0.1, 1.0)) * rng.choice([-1, 1])  # noqa: E731 - a nonzero length
    par = lambda: float(rng.choice([0.0, math.pi, -math.pi]))  # noqa: E731
    ortho = lambda: float(rng.choice([math.pi / 2, -math.pi / 2]))  # noqa: E731
    any_ = lambda: float(rng.uniform(-math.pi, math.pi))  # noqa: E731
    th = lambda n: [float(v) for v in rng.uniform(-math.pi, math.pi, n)]  # noqa: E731
    templates = [
        ("RR", lambda: ([L(), L()], [par(), any_()], [L(), L()], th(2))),
        ("RRR", lambda: ([L(), L(), L()], [par(), par(), any_()], [L(), L(), L()], th(3))),
        ("RRR", lambda: ([L(), L(), L()], [ortho(), par(), any_()], [L(), L(), L()], th(3))),
        ("PPP", lambda: ([L(), L(), L()], [ortho(), ortho(), any_()], [L(), L(), L()],
                         [0.0, float(rng.choice([math.pi / 2, -math.pi / 2])), 0.0])),
        ("RPP", lambda: ([L(), L(), L()], [par(), ortho(), any_()], [L(), L(), L()], th(3))),
        ("RRP", lambda: ([0.0, 0.0, 0.0], [ortho(), ortho(), any_()], [L(), L(), L()], th(3))),
        ("RRPR", lambda: ([L(), L(), 0.0, L()], [par(), par(), par(), any_()], [L(), L(), L(), L()], th(4))),
        ("RRRRRR", lambda: ([L(), L(), L(), 0.0, 0.0, L()], [ortho(), par(), ortho(), ortho(), ortho(), any_()],
                            [L(), L(), L(), L(), 0.0, L()], th(6))),
        ("RRRRRR", lambda: ([0.0, L(), L(), 0.0, 0.0, L()], [ortho(), par(), par(), ortho(), ortho(), any_()],
                            [L(), L(), L(), L(), L(), L()], th(6))),
        ("RRPRRR", lambda: ([0.0, 0.0, 0.0, 0.0, 0.0, L()], [ortho(), ortho(), any_(), ortho(), ortho(), any_()],
                            [L(), L(), L(), L(), 0.0, L()], th(6))),
    ]
    out = []
    for types, make in templates:
        for broken in (False, False, True):
            a, alpha, d, theta = make()
            label = "random table"
            if broken:  # break one rule: a twist off by 0.3 rad, or a required zero length made nonzero
                i = int(rng.integers(0, len(types) - 1))
                if rng.random() < 0.5:
                    alpha[i] += 0.3
                    label = f"random table, alpha{i + 1} off by 0.3 rad"
                else:
                    zeros = [k for k in range(len(types)) if a[k] == 0.0]
                    if zeros:
                        a[zeros[0]] = 0.05
                        label = f"random table, a{zeros[0] + 1} = 0.05 m"
                    else:
                        alpha[i] += 0.3
                        label = f"random table, alpha{i + 1} off by 0.3 rad"
            out.append(((types, a, alpha, d, theta), label))
    return out


def _show(table):
    types, a, alpha, d, theta = table
    r = lambda v: "[" + ", ".join(f"{x:.4g}" for x in v) + "]"  # noqa: E731
    return f"types = {types!r}, a = {r(a)}, alpha = {r(alpha)}, d = {r(d)}, theta = {r(theta)}"


def _classify_cases(rng):
    tables = [(table_of(load_robot(find_robot_file(name))), f"robots/{name}.yaml") for name in ROBOTS]
    tables += _random_tables(rng)
    return [Case(t, classify_table(*t), label=lab, show=_show(t)) for t, lab in tables]


def _relation_cases(rng):
    out = []
    for _ in range(6):
        for alpha in (float(rng.choice([0.0, math.pi, -math.pi])), float(rng.choice([math.pi / 2, -math.pi / 2])),
                      float(rng.uniform(0.2, 2.9))):
            a = float(rng.choice([0.0, rng.uniform(-1, 1)]))
            out.append(Case((a, alpha), axis_relation(a, alpha), show=f"a = {a:.4f}, alpha = {alpha:.4f}"))
    return out


EXERCISE = Exercise(
    id="ex09", title="Classify DH tables", notebook=NAME, disable=("ik", "classify"),
    tasks=[
        Task("axis_relation", 3, "how two neighbouring joint axes relate", _relation_cases, compare_label(RELATIONS),
             hint="parallel when |sin alpha| < 1e-9 (alpha = pi is parallel too); they meet when a = 0"),
        Task("classify_table", 7, "the closed-form class of a DH table", _classify_cases, compare_label(LABELS),
             hint="go down the rule list in order and return the first class whose every condition holds; "
                  "test sin/cos of alpha, never alpha == 0"),
    ])

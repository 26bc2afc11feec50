"""Symbolic FK (dhlab.symbolic) agrees with numeric FK and gives the textbook forms."""

import numpy as np
import pytest
import sympy
from support import ROBOT_NAMES as ROBOTS

import dhlab
from dhlab.symbolic import fk_symbolic, joint_symbols, link_matrix_symbolic, link_symbols


def _random_q(robot, rng, k=5):
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    return rng.uniform(lo, hi, size=(k, robot.n))


def _assert_matches_fk(robot, T_sym, rng, subs=None):
    """Evaluate T_sym at random q (and the table values of the link symbols in ``subs``)."""
    subs = subs or {}
    f = sympy.lambdify(joint_symbols(robot.n) + tuple(subs), T_sym, "numpy")
    values = [float(v) for v in subs.values()]
    for q in _random_q(robot, rng):
        np.testing.assert_allclose(np.array(f(*q, *values), dtype=float), robot.fk(q), rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ROBOTS)
def test_fk_symbolic_matches_numeric_fk_at_random_q(name):
    robot = dhlab.load_robot(name)
    T = fk_symbolic(robot)
    assert T.free_symbols <= set(joint_symbols(robot.n))
    _assert_matches_fk(robot, T, np.random.default_rng(12))


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("which", [True, "lengths"])
def test_symbolic_links_substitute_back_to_numeric_fk(name, which):
    robot = dhlab.load_robot(name)
    T = fk_symbolic(robot, symbolic_links=which)
    subs = link_symbols(robot, "all" if which is True else which)
    assert T.free_symbols - set(joint_symbols(robot.n)) == set(subs)
    _assert_matches_fk(robot, T, np.random.default_rng(13), subs=subs)


def test_planar_2r_gives_the_textbook_expression():
    q1, q2 = joint_symbols(2)
    T = fk_symbolic(dhlab.load_robot("planar_2r"))
    assert T[0, 3] == sympy.cos(q1) + sympy.cos(q1 + q2)
    assert T[1, 3] == sympy.sin(q1) + sympy.sin(q1 + q2)
    assert T[0, 0] == sympy.cos(q1 + q2)
    assert T[2, 2] == 1 and T[2, 3] == 0


def test_planar_2r_with_symbolic_lengths_is_the_textbook_form():
    robot = dhlab.Robot.from_dh(a=[0.7, 0.4], alpha=[0, 0], d=[0, 0], theta=[0, 0], name="2R")
    q1, q2 = joint_symbols(2)
    a1, a2 = sympy.symbols("a1 a2", real=True)
    T = fk_symbolic(robot, symbolic_links="lengths")
    assert T.subs({a1: sympy.Rational(7, 10), a2: sympy.Rational(2, 5)}) == fk_symbolic(robot)
    assert T[0, 3] == a1 * sympy.cos(q1) + a2 * sympy.cos(q1 + q2)
    assert T[1, 3] == a1 * sympy.sin(q1) + a2 * sympy.sin(q1 + q2)


def test_puma560_symbolic_lengths_has_the_angle_sum_q2_plus_q3():
    T = fk_symbolic(dhlab.load_robot("puma560"), symbolic_links="lengths")
    q1, q2, q3 = joint_symbols(6)[:3]
    a2, a3, d1, d4 = sympy.symbols("a2 a3 d1 d4", real=True)
    assert sympy.expand(T[2, 3] - (d1 + a2 * sympy.sin(q2) + a3 * sympy.sin(q2 + q3) + d4 * sympy.cos(q2 + q3))) == 0
    assert T[2, 3].has(sympy.sin(q2 + q3))


def test_exact_numbers_make_cos_pi_over_2_vanish():
    T = fk_symbolic(dhlab.load_robot("puma560"))
    assert not T.has(sympy.Float)
    assert T[3, :] == sympy.Matrix([[0, 0, 0, 1]])


def test_base_and_tool_are_included():
    rng = np.random.default_rng(5)
    base = dhlab.transforms.pose(xyz=[0.1, -0.2, 0.3], rpy=[0.3, -0.2, 1.1])
    tool = dhlab.transforms.pose(xyz=[0, 0, 0.15], rpy=[np.pi / 2, 0, 0])
    robot = dhlab.Robot.from_dh(
        a=[0.3, 0.2, 0],
        alpha=[np.pi / 2, 0, -np.pi / 2],
        d=[0.4, 0, 0.1],
        theta=[0, np.pi / 6, 0],
        types="RRP",
        limits=[[-3, 3], [-3, 3], [0, 0.5]],
        base=base,
        tool=tool,
        name="RRP with base and tool",
    )
    _assert_matches_fk(robot, fk_symbolic(robot), rng)


def test_modified_convention_uses_craig_names():
    robot = dhlab.load_robot("puma560_mdh")
    names = {str(s) for s in link_symbols(robot)}
    assert {"a0", "alpha0", "a5", "alpha5", "d1", "d6"} <= names and "a6" not in names


def test_link_matrix_symbolic_standard_is_spong_eq_3_10():
    a, alpha, d, theta = sympy.symbols("a alpha d theta", real=True)
    c, s, ca, sa = sympy.cos(theta), sympy.sin(theta), sympy.cos(alpha), sympy.sin(alpha)
    expected = sympy.Matrix([[c, -s * ca, s * sa, a * c], [s, c * ca, -c * sa, a * s], [0, sa, ca, d], [0, 0, 0, 1]])
    assert sympy.simplify(link_matrix_symbolic("standard") - expected) == sympy.zeros(4)


def test_link_matrix_symbolic_matches_numeric_links():
    a, alpha, d, theta = sympy.symbols("a alpha d theta", real=True)
    vals = (0.3, -0.7, 0.25, 1.9)
    for conv, link in (("standard", dhlab.dh.standard_link), ("modified", dhlab.dh.modified_link)):
        f = sympy.lambdify((a, alpha, d, theta), link_matrix_symbolic(conv), "numpy")
        np.testing.assert_allclose(np.array(f(*vals), dtype=float), link(*vals), atol=1e-15)


def test_unknown_convention_or_mode_raises_a_clear_error():
    with pytest.raises(ValueError, match="standard' or 'modified'"):
        link_matrix_symbolic("craig")
    with pytest.raises(ValueError, match="symbolic_links must be"):
        fk_symbolic(dhlab.load_robot("planar_2r"), symbolic_links="twists")


def test_robot_fk_symbolic_delegates():
    robot = dhlab.load_robot("planar_3r")
    assert robot.fk_symbolic() == fk_symbolic(robot)

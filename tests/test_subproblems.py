"""The Paden-Kahan subproblems (dhlab.ik.subproblems): seeded random instances built from known
angles, residuals computed here with an independent Rodrigues formula, plus degenerate cases."""

import math

import numpy as np
import pytest

from dhlab.ik.subproblems import quartic_roots, sinusoid, sp1, sp2, sp3, sp4, sp5, sp6

N = 300


def R(k, t):
    """Rotation about unit k by t: the matrix exponential of t [k]x, by its Taylor-free closed form."""
    k = np.asarray(k, float) / np.linalg.norm(k)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.cos(t) * np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * np.outer(k, k)


def unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def angle_gap(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def test_sp1_recovers_the_angle_and_is_exact():
    rng = np.random.default_rng(1)
    for _ in range(N):
        k, p1, t = unit(rng), rng.normal(size=3), rng.uniform(-np.pi, np.pi)
        p2 = R(k, t) @ p1
        theta, exact = sp1(p1, p2, k)
        assert exact and angle_gap(theta, t) < 1e-10
        assert np.linalg.norm(R(k, theta) @ p1 - p2) < 1e-12


def test_sp1_least_squares_when_no_exact_solution():
    rng = np.random.default_rng(2)
    k, p1 = unit(rng), rng.normal(size=3)
    p2 = R(k, 0.7) @ p1 + 0.3 * k  # moved along the axis: no rotation reaches it
    theta, exact = sp1(p1, p2, k)
    assert not exact and angle_gap(theta, 0.7) < 1e-12
    grid = np.linspace(-np.pi, np.pi, 2001)
    best = min(np.linalg.norm(R(k, t) @ p1 - p2) for t in grid)
    assert np.linalg.norm(R(k, theta) @ p1 - p2) <= best + 1e-12


def test_sp2_recovers_both_angles():
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(N):
        k1, k2, p2 = unit(rng), unit(rng), rng.normal(size=3)
        t1, t2 = rng.uniform(-np.pi, np.pi, 2)
        p1 = R(k1, -t1) @ R(k2, t2) @ p2
        sols, exact = sp2(p1, p2, k1, k2)
        assert exact and len(sols) == 2
        assert min(angle_gap(a, t1) + angle_gap(b, t2) for a, b in sols) < 1e-8
        for a, b in sols:
            worst = max(worst, np.linalg.norm(R(k1, a) @ p1 - R(k2, b) @ p2))
    assert worst < 1e-12


def test_sp2_least_squares_when_the_circles_do_not_meet():
    k1, k2 = np.array([0.0, 0, 1]), np.array([1.0, 0, 0])
    p1, p2 = np.array([0.0, 0.1, 1.0]), np.array([0.99, 0.1, 0.0])  # near k1, near k2: the cones miss
    p1, p2 = p1 / np.linalg.norm(p1), p2 / np.linalg.norm(p2)
    sols, exact = sp2(p1, p2, k1, k2)
    assert not exact and len(sols) == 1
    a, b = sols[0]
    grid = np.linspace(-np.pi, np.pi, 361)
    best = min(np.linalg.norm(R(k1, x) @ p1 - R(k2, y) @ p2) for x in grid for y in grid)
    assert np.linalg.norm(R(k1, a) @ p1 - R(k2, b) @ p2) <= best + 1e-9


def test_sp2_parallel_axes_and_zero_vectors_are_clear_errors():
    with pytest.raises(ValueError, match="parallel"):
        sp2([1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, -2])
    with pytest.raises(ValueError, match="nonzero"):
        sp2([0, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0])
    with pytest.raises(ValueError, match="k1 is the zero vector"):
        sp2([1, 0, 0], [0, 1, 0], [0, 0, 0], [1, 0, 0])


def test_sp3_recovers_the_angle_and_every_solution_has_the_distance():
    rng = np.random.default_rng(4)
    worst = 0.0
    for _ in range(N):
        k, p1, p2, t = unit(rng), rng.normal(size=3), rng.normal(size=3), rng.uniform(-np.pi, np.pi)
        d = np.linalg.norm(R(k, t) @ p1 - p2)
        thetas, exact = sp3(p1, p2, k, d)
        assert exact and 1 <= len(thetas) <= 2
        assert min(angle_gap(x, t) for x in thetas) < 1e-7  # (1e-7: the root of a near-tangent case)
        worst = max(worst, max(abs(np.linalg.norm(R(k, x) @ p1 - p2) - d) for x in thetas))
    assert worst < 1e-12


def test_sp3_out_of_range_gives_the_nearest_distance():
    k, p1, p2 = np.array([0.0, 0, 1]), np.array([1.0, 0, 0]), np.array([2.0, 0, 0])
    (t,), exact = sp3(p1, p2, k, 5.0)  # distances lie in [1, 3]
    assert not exact and abs(np.linalg.norm(R(k, t) @ p1 - p2) - 3.0) < 1e-12
    (t,), exact = sp3(p1, p2, k, 0.2)
    assert not exact and abs(np.linalg.norm(R(k, t) @ p1 - p2) - 1.0) < 1e-12
    with pytest.raises(ValueError, match="on the axis"):
        sp3([0, 0, 1], p2, k, 1.0)
    with pytest.raises(ValueError, match="d must be >= 0"):
        sp3(p1, p2, k, -1.0)


def test_sp4_recovers_the_angle():
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(N):
        h, k, p, t = unit(rng), unit(rng), rng.normal(size=3), rng.uniform(-np.pi, np.pi)
        d = h @ R(k, t) @ p
        thetas, exact = sp4(h, p, k, d)
        assert exact and min(angle_gap(x, t) for x in thetas) < 1e-7
        worst = max(worst, max(abs(h @ R(k, x) @ p - d) for x in thetas))
    assert worst < 1e-12
    (t,), exact = sp4([0, 1, 0], [1, 0, 0], [0, 0, 1], 3.0)
    assert not exact and abs(t - np.pi / 2) < 1e-15
    with pytest.raises(ValueError, match="parallel to the axis"):
        sp4([0, 0, 1], [1, 0, 0], [0, 0, 1], 0.0)


def test_sinusoid_counts_and_the_constant_case():
    assert len(sinusoid(1.0, 0.0, 1.0)[0]) == 1  # tangent: one solution
    assert sinusoid(0.0, 0.0, 0.0) == ([], True) and sinusoid(0.0, 0.0, 1.0) == ([], False)


def sp5_residual(sol, p0, p1, p2, p3, k1, k2, k3):
    t1, t2, t3 = sol
    return np.linalg.norm(p0 + R(k1, t1) @ p1 - R(k2, t2) @ (p2 + R(k3, t3) @ p3))


def test_sp5_recovers_the_three_angles_and_every_solution_satisfies_the_equation():
    rng = np.random.default_rng(6)
    worst, counts = 0.0, {}
    for _ in range(N):
        k1, k2, k3 = unit(rng), unit(rng), unit(rng)
        p1, p2, p3 = rng.normal(size=(3, 3))
        t = rng.uniform(-np.pi, np.pi, 3)
        p0 = R(k2, t[1]) @ (p2 + R(k3, t[2]) @ p3) - R(k1, t[0]) @ p1
        sols = sp5(p0, p1, p2, p3, k1, k2, k3)
        counts[len(sols)] = counts.get(len(sols), 0) + 1
        assert min(sum(angle_gap(a, b) for a, b in zip(s, t)) for s in sols) < 1e-7
        worst = max(worst, max(sp5_residual(s, p0, p1, p2, p3, k1, k2, k3) for s in sols))
    assert worst < 1e-12
    assert set(counts) <= {2, 4} and counts.get(4, 0) > 0  # real roots of a real quartic come in pairs here


def test_sp5_with_no_solution_is_empty():
    k1, k2, k3 = np.eye(3)
    p1, p2, p3 = np.array([0.1, 0, 0.1]), np.array([0.1, 0, 0.1]), np.array([0.1, 0.1, 0])
    assert sp5([10.0, 0, 0], p1, p2, p3, k1, k2, k3) == []  # |u| >= 9.8 > |w| always


def test_sp5_degenerate_instances_are_clear_errors():
    k = np.array([0.0, 0, 1])
    with pytest.raises(ValueError, match="sp5"):
        sp5([0.1, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0], k, k, k)  # all axes parallel: nothing fixes an angle
    with pytest.raises(ValueError, match="k3 is the zero vector"):
        sp5([0.1, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0], k, k, [0, 0, 0])


def test_quartic_roots_closed_form_matches_numpy_on_random_quartics():
    rng = np.random.default_rng(7)
    for _ in range(N):
        c = rng.normal(size=5)
        ours = np.array(quartic_roots(*c))
        ref = np.roots(c)
        assert np.abs(np.polyval(c, ours)).max() < 1e-10 * np.abs(c).sum() * max(1, np.abs(ours).max()) ** 4
        assert max(np.abs(ours - r).min() for r in ref) < 1e-6
    assert sorted(r.real for r in quartic_roots(1, 0, -5, 0, 4)) == pytest.approx([-2, -1, 1, 2], abs=1e-14)
    with pytest.raises(ValueError, match="leading coefficient"):
        quartic_roots(0.0, 1, 1, 1, 1)


def sp6_residual(sol, h, k, p, d1, d2):
    t1, t2 = sol
    r1 = h[0] @ R(k[0], t1) @ p[0] + h[1] @ R(k[1], t2) @ p[1] - d1
    r2 = h[2] @ R(k[2], t1) @ p[2] + h[3] @ R(k[3], t2) @ p[3] - d2
    return math.hypot(r1, r2)


def test_sp6_recovers_both_angles_and_every_solution_satisfies_both_equations():
    rng = np.random.default_rng(8)
    worst = 0.0
    for _ in range(N):
        h = np.array([unit(rng) for _ in range(4)])
        k = np.array([unit(rng) for _ in range(4)])
        p = rng.normal(size=(4, 3))
        t1, t2 = rng.uniform(-np.pi, np.pi, 2)
        d1 = h[0] @ R(k[0], t1) @ p[0] + h[1] @ R(k[1], t2) @ p[1]
        d2 = h[2] @ R(k[2], t1) @ p[2] + h[3] @ R(k[3], t2) @ p[3]
        sols = sp6(h, k, p, d1, d2)
        assert min(angle_gap(a, t1) + angle_gap(b, t2) for a, b in sols) < 1e-7
        worst = max(worst, max(sp6_residual(s, h, k, p, d1, d2) for s in sols))
    assert worst < 1e-12


def test_sp6_degenerate_and_malformed_instances_are_clear_errors():
    z = np.array([0.0, 0, 1])
    h = np.array([z, z, z, z])
    with pytest.raises(ValueError, match="sp6"):
        sp6(h, h, np.ones((4, 3)), 1.0, 1.0)  # every axis along h: no term depends on an angle
    with pytest.raises(ValueError, match="shape"):
        sp6(h[:3], h, np.ones((4, 3)), 1.0, 1.0)


def test_quartic_roots_batch_is_the_scalar_closed_form_on_arrays():
    from dhlab.ik.subproblems import quartic_roots_batch

    rng = np.random.default_rng(9)
    C = rng.normal(size=(5, 500))
    C[3, :50] = 0.0  # some biquadratic ones (q = 0 after depressing)
    C[1, :50] = 0.0
    B = quartic_roots_batch(*C)
    assert B.shape == (4, 500)
    for i in range(500):
        ours = np.array(quartic_roots(*C[:, i]))
        assert max(np.abs(B[:, i] - r).min() for r in ours) < 1e-10 * max(1.0, np.abs(ours).max())


def test_real_quartic_roots_batch_finds_the_real_roots_of_the_scalar_closed_form():
    from dhlab.ik.subproblems import REAL_ROOT_TOL, real_quartic_roots_batch

    rng = np.random.default_rng(11)
    C = rng.normal(size=(5, 600))
    C[3, :60] = 0.0  # biquadratic ones (q = 0 after depressing)
    C[1, :60] = 0.0
    roots = rng.normal(size=(2, 60))  # double roots: (x - a)^2 (x - b)(x - c) -> near
    for i in range(60):
        a, b2 = roots[:, i]
        C[:, 60 + i] = np.poly([a, a, b2, b2 + 1.0])
    C[:, 120:180] = np.array([np.poly(r) for r in rng.normal(size=(60, 4))]).T  # four real roots
    x, real, near = real_quartic_roots_batch(*C)
    assert x.shape == real.shape == (4, 600) and near.shape == (600,)
    assert near[60:120].all()  # every double root is left to the scalar path
    assert not near[120:180].any() and real[:, 120:180].all()
    assert (~near).sum() >= 500
    for i in np.flatnonzero(~near):
        ours = np.array(quartic_roots(*C[:, i]))
        want = np.sort(ours.real[np.abs(ours.imag) <= REAL_ROOT_TOL * (1.0 + np.abs(ours.real))])
        got = np.sort(x[real[:, i], i])
        assert len(got) == len(want), i
        assert np.allclose(got, want, rtol=1e-10, atol=1e-10)


def test_the_real_scalar_quartic_has_the_roots_of_the_complex_one():
    from dhlab.ik.subproblems import _quartic_real

    rng = np.random.default_rng(12)
    cases = [rng.normal(size=5) for _ in range(300)]
    cases += [np.array([c[0], 0.0, c[2], 0.0, c[4]]) for c in cases[:60]]  # biquadratic
    cases += [np.poly(rng.normal(size=4)) for _ in range(60)]  # four real roots
    for c in cases:
        want = np.array(quartic_roots(*c))
        got = _quartic_real(*c)
        assert len(got) == 4
        assert all(im >= 0.0 for _, im in got)
        for re, im in got:  # every (re, +-im) is one of the complex closed form's roots
            assert np.abs(want - complex(re, im)).min() < 1e-8 * (1.0 + abs(re) + im) or np.abs(
                want - complex(re, -im)
            ).min() < 1e-8 * (1.0 + abs(re) + im)
        real = sorted(re for re, im in got if im == 0.0)
        assert np.allclose(
            real, sorted(want.real[np.abs(want.imag) <= 1e-9 * (1 + np.abs(want.real))]), rtol=1e-10, atol=1e-12
        )

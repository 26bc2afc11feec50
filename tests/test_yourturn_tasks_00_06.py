"""The "your turn" tasks of notebooks 00-06 (dhlab.yourturn_tasks): right answers, computed here
by hand in plain numpy (not by dhlab's solvers), are called correct; the usual wrong ones are not,
and the message names what is wrong without printing the expected value."""

import math

import numpy as np
import pytest

import dhlab
from dhlab.yourturn import check_task


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def test_00_the_pumas_height_is_the_sum_of_its_dh_lengths(capsys):
    puma = dhlab.load_robot("puma560")
    # arm straight up at qr: d1 + a2 + d4 (the shoulder height, the upper arm, the forearm)
    z = puma.d[0] + puma.a[1] + puma.d[3]
    assert check_task("00: the Puma's height at qr", z_ready=round(z, 3))
    assert not check_task("00: the Puma's height at qr", z_ready=z + 0.1)
    assert "off by" in capsys.readouterr().out


def test_01_the_rotation_by_hand(capsys):
    R = _rz(math.radians(30)) @ _rx(math.radians(90))
    assert check_task("01: Rz(30 deg) Rx(90 deg) by hand", R_mine=R, z1_in_0=np.round(R[:, 2], 3))
    assert not check_task("01: Rz(30 deg) Rx(90 deg) by hand", R_mine=R.T, z1_in_0=R[2])
    out = capsys.readouterr().out
    assert "R_mine: not yet right" in out and "z1_in_0: not yet right" in out


def test_02_the_mystery_row_is_read_back_part_by_part(capsys):
    from dhlab.yourturn_tasks import mystery_link

    A = mystery_link()
    # read back as notebook 02 says: d from the last column, theta from the first, alpha from the third row
    theta = math.atan2(A[1, 0], A[0, 0])
    alpha = math.atan2(A[2, 1], A[2, 2])
    d = A[2, 3]
    a = A[0, 3] * math.cos(theta) + A[1, 3] * math.sin(theta)
    M = np.eye(4)
    M[:3, :3] = _rz(theta) @ _rx(alpha)
    M[:3, 3] = [a * math.cos(theta), a * math.sin(theta), d]
    assert np.allclose(M, A, atol=1e-12)  # the row read back is the row
    rounded = [round(v, 4) for v in (a, alpha, d, theta)]
    assert check_task("02: read a DH row back", a_2=rounded[0], alpha_2=rounded[1], d_2=rounded[2], theta_2=rounded[3])
    assert not check_task("02: read a DH row back", a_2=a, alpha_2=-alpha, d_2=d, theta_2=math.degrees(theta))
    out = capsys.readouterr().out.splitlines()[-4:]
    assert [line.split(":")[0] for line in out] == ["a_2", "alpha_2", "d_2", "theta_2"]
    assert out[0].endswith("correct") and "not yet right" in out[1] and "degrees" in out[3]


def test_02_the_notebook_does_not_build_the_mystery_matrix_from_a_visible_row():
    import json
    from pathlib import Path

    nb = json.loads((Path(__file__).resolve().parents[1] / "notebooks" / "02_dh_convention.ipynb").read_text())
    cell = next("".join(c["source"]) for c in nb["cells"] if "A_mystery =" in "".join(c["source"]))
    assert "mystery_link()" in cell and "radians" not in cell and "load_robot" not in cell


def test_03_the_planar_fk_by_hand(capsys):
    q1, q2 = math.radians(20), math.radians(-70)
    x = 0.8 * math.cos(q1) + 0.5 * math.cos(q1 + q2)
    y = 0.8 * math.sin(q1) + 0.5 * math.sin(q1 + q2)
    assert check_task("03: a 2R arm's tool point by hand", x_mine=x, y_mine=y)
    # degrees typed into np.cos: wrong, and said so
    xd = 0.8 * math.cos(20) + 0.5 * math.cos(-50)
    assert not check_task("03: a 2R arm's tool point by hand", x_mine=xd, y_mine=y)
    assert "x_mine: not yet right" in capsys.readouterr().out


@pytest.fixture
def prp():
    return dhlab.Robot.from_dh(
        a=[0, 0, 0], alpha=[0, np.pi / 2, 0], d=[0.5, 0, 0], theta=[0, 0, 0], types="PRP",
        limits=[[0, 0.5], [-np.pi, np.pi], [0.1, 0.6]],
    )  # fmt: skip


TARGETS = [[0.15, -0.45, 0.8], [-0.25, -0.4, 0.6], [0.0, -0.35, 0.9]]


def test_05_the_prp_ik_by_hand_and_the_cylindrical_formula_is_not_it(capsys, prp):
    # the FK of notebook 05: p = (q3 sin q2, -q3 cos q2, 0.5 + q1)
    mine = {f"target {k}": [z - 0.5, math.atan2(x, -y), math.hypot(x, y)] for k, (x, y, z) in enumerate(TARGETS, 1)}
    for q, p in zip(mine.values(), TARGETS):
        assert np.allclose(prp.fk(q)[:3, 3], p, atol=1e-12)  # the hand solution reaches the target
    assert check_task("05: the PRP's inverse kinematics", given={"robot": prp, "targets": TARGETS}, **mine)
    # the cylindrical arm's q1 = atan2(-x, y) of notebook 05 is not the PRP's q2
    copied = {k: [q[0], math.atan2(-x, y), q[2]] for (k, q), (x, y, _) in zip(mine.items(), TARGETS)}
    assert not check_task("05: the PRP's inverse kinematics", given={"robot": prp, "targets": TARGETS}, **copied)
    backward = {k: [q[0], q[1] + math.pi, -q[2]] for k, q in mine.items()}
    assert not check_task("05: the PRP's inverse kinematics", given={"robot": prp, "targets": TARGETS}, **backward)
    out = capsys.readouterr().out
    assert "target 1: not yet right: q2 is off by 3.14 rad" in out
    assert "target 3: not yet right: your answer is the backward solution" in out


def test_06_the_scaras_inner_radius_by_the_law_of_cosines(capsys):
    scara = dhlab.load_robot("scara")
    a1, a2, q2max = scara.a[0], scara.a[1], scara.limits[1, 1]
    r = math.sqrt(a1 * a1 + a2 * a2 + 2 * a1 * a2 * math.cos(q2max))
    assert check_task("06: the SCARA's inner radius", given={"robot": scara}, r_inner=r)
    assert not check_task("06: the SCARA's inner radius", given={"robot": scara}, r_inner=abs(a1 - a2))
    assert "r_inner: not yet right" in capsys.readouterr().out


def test_degrees_typed_into_np_cos_are_named_in_01_03_and_06(capsys):
    # each answer computed here as a student would with degree numbers in np.cos/np.sin
    R = _rz(30) @ _rx(90)
    assert not check_task("01: Rz(30 deg) Rx(90 deg) by hand", R_mine=R, z1_in_0=np.round(R[:, 2], 3))
    R1 = _rz(30) @ _rx(math.radians(90))
    assert not check_task("01: Rz(30 deg) Rx(90 deg) by hand", R_mine=R1, z1_in_0=R1[:, 2])
    xd = 0.8 * math.cos(20) + 0.5 * math.cos(20 - 70)
    yd = 0.8 * math.sin(20) + 0.5 * math.sin(20 - 70)
    assert not check_task("03: a 2R arm's tool point by hand", x_mine=xd, y_mine=yd)
    scara = dhlab.load_robot("scara")
    a1, a2 = scara.a[0], scara.a[1]
    r88 = math.sqrt(a1 * a1 + a2 * a2 + 2 * a1 * a2 * math.cos(88))
    r92 = math.sqrt(a1 * a1 + a2 * a2 - 2 * a1 * a2 * math.cos(180 - 88))  # the inner angle
    assert not check_task("06: the SCARA's inner radius", given={"robot": scara}, r_inner=r88)
    assert not check_task("06: the SCARA's inner radius", given={"robot": scara}, r_inner=r92)
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 8 and all("take radians" in line for line in out), out
    assert "np.cos(30) and np.cos(90)" in out[0] and "np.cos(30) gives" in out[2]
    assert out[4].startswith("x_mine") and "np.cos(np.radians(20))" in out[4]
    assert "np.cos(88)" in out[6] and "np.cos(92)" in out[7]


def test_05_the_check_targets_are_not_shown_elsewhere_in_the_notebook():
    import json
    import re
    from pathlib import Path

    nb = json.loads((Path(__file__).resolve().parents[1] / "notebooks" / "05_prismatic_robots.ipynb").read_text())
    cells = ["".join(c["source"]) for c in nb["cells"]]
    check = next(k for k, s in enumerate(cells) if 'check_task("05' in s)
    targets = re.search(r"targets = (\[\[.*\]\])", cells[check]).group(1)
    assert json.loads(targets) == TARGETS  # the test checks the notebook's targets
    others = "\n".join(s for k, s in enumerate(cells) if k != check).replace(" ", "")
    shown = [p for p in TARGETS if ",".join(str(v) for v in p) in others]
    assert not shown, f"check targets also drawn or printed in the notebook: {shown}"

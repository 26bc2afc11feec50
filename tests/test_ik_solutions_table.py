"""What ``robot.ik`` hands back besides ``.q``: the table (``to_dataframe``), the part of the
target a class ignores (``ignored``), and the printed forms. The numbers are compared with FK
and plain numpy here (tests/oracle.py), never with dhlab's own ``.error``.
"""

import math

import numpy as np
import pytest
from oracle import residual

import dhlab
from dhlab import transforms as tf

PI = math.pi


def planar_target():
    """A pose of the planar 2R lifted by 0.3 m and tilted by 0.2 rad: both are out of its reach."""
    arm = dhlab.load_robot("planar_2r")
    return arm, arm.fk([0.3, 0.8]) @ tf.transl(0.0, 0.0, 0.3) @ tf.pose(rpy=[0.2, 0.0, 0.0])


def test_ignored_gives_what_the_solutions_miss_of_the_position_and_the_orientation():
    arm, T = planar_target()
    sols = arm.ik(T, limits=False)
    assert len(sols) == 2
    misses = [residual(arm, s.q, T)[1] for s in sols]
    got = sols.ignored()  # the largest miss over the solutions
    assert sorted(got) == ["orientation", "position"]
    assert got["position"] == pytest.approx(max(m["position"] for m in misses), abs=1e-12)
    assert got["position"] == pytest.approx(0.3, abs=1e-12)
    assert got["orientation"] == pytest.approx(max(m["orientation"] for m in misses), abs=1e-12)


def test_ignored_of_no_solutions_is_empty():
    sols = dhlab.load_robot("planar_2r").ik(position=[5.0, 0.0, 0.0])
    assert len(sols) == 0 and sols.ignored() == {}


def test_the_table_has_revolute_joints_in_degrees_prismatic_ones_in_metres_and_the_branches():
    arm = dhlab.load_robot("scara")
    q = np.array([0.4, -0.9, 0.12, 0.3])
    sols = arm.ik(arm.fk(q), limits=False)
    df = sols.to_dataframe()
    assert list(df.index) == list(range(1, len(sols) + 1))
    for k, s in enumerate(sols, start=1):
        for i in range(arm.n):
            want = s.q[i] if arm.is_prismatic[i] else math.degrees(s.q[i])
            assert df.loc[k, f"q{i + 1}"] == pytest.approx(want, abs=1e-12)
        for key, label in s.branch.items():
            assert df.loc[k, key] == label
        assert df.loc[k, "pos err (m)"] < 1e-9 and df.loc[k, "rot err (rad)"] < 1e-9
        assert residual(arm, s.q, arm.fk(q))[0] < 1e-9
    assert "ignored pos (m)" not in df.columns and "ignored rot (rad)" not in df.columns


def test_the_table_of_a_partly_ignored_target_has_the_ignored_columns():
    arm, T = planar_target()
    df = arm.ik(T, limits=False).to_dataframe()
    for k in df.index:
        _, miss = residual(arm, np.radians([df.loc[k, "q1"], df.loc[k, "q2"]]), T)
        assert df.loc[k, "ignored pos (m)"] == pytest.approx(miss["position"], abs=1e-9)
        assert df.loc[k, "ignored rot (rad)"] == pytest.approx(miss["orientation"], abs=1e-9)
    assert any("ignored" in n for n in df.attrs["notes"])


def test_a_solution_prints_its_joint_values_with_four_decimals_and_its_branch():
    arm = dhlab.load_robot("planar_2r")
    s = arm.ik(arm.fk([0.3, 0.8]), limits=False)[0]
    text = repr(s)
    values = ", ".join(f"{v:.4f}" for v in s.q)
    assert text == f"IKSolution(q=[{values}], branch={s.branch})"

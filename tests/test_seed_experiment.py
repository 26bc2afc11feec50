"""The seed's experiment, reproduced: planar 3R and Puma 560, joint and Cartesian runs in PyBullet."""

import numpy as np
import pytest

from dhlab.examples import seed_experiment
from dhlab.trajectory import Trajectory


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    return seed_experiment.run(tmp_path_factory.mktemp("seed"))


def test_every_run_of_the_seed_experiment_is_there(rows):
    assert {(r["robot"], r["trajectory"]) for r in rows} == {
        (robot, kind) for robot in ("planar_3r", "puma560") for kind in ("joint", "line")
    }


def test_kinematic_error_is_below_1e_6_m_for_every_frame_of_every_run(rows):
    assert max(r["kinematic_m"] for r in rows) <= 1e-6
    assert max(r["kinematic_rad"] for r in rows) <= 1e-6


def test_tracking_error_under_position_control_is_measured_and_small(rows):
    for r in rows:
        assert 0.0 < r["tracking_m"] < 0.02, r  # the seed claimed < 0.01 m; we measure it
        assert r["final_tracking_m"] < 1e-4, r  # at rest at the end the motors catch up


def test_each_run_writes_a_csv_that_reads_back(rows):
    for r in rows:
        traj = Trajectory.from_csv(r["csv"])
        assert len(traj) == r["samples"] and np.all(np.isfinite(traj.q))


def test_main_prints_the_report(tmp_path, capsys):
    assert seed_experiment.main(["--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "kinematic goal <= 1e-06 m: met" in out and "puma560" in out and "planar_3r" in out
    assert len(list(tmp_path.glob("*.csv"))) == 8

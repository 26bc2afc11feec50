"""The part of a target a reduced class ignores is shown (table, repr, CLI), and a position-only
target says which orientation it was given."""

import numpy as np

import dhlab
from dhlab.cli import main


def test_a_planar_target_off_the_plane_shows_its_miss_in_the_table_and_the_repr():
    arm = dhlab.load_robot("planar_2r")
    sols = arm.ik(position=[1.2, 0.5, 0.3])
    z = np.array([arm.fk(q)[2, 3] for q in sols.q])  # the residual computed here, from FK
    df = sols.to_dataframe()
    assert np.allclose(df["ignored pos (m)"].to_numpy(), np.abs(z - 0.3), atol=1e-12)
    assert sols.ignored() == {"position": df["ignored pos (m)"].max()}
    assert "controls x and y in the base plane only" in repr(sols) and "0.3 m in position" in repr(sols)
    assert any("0.3 m in position" in n for n in df.attrs["notes"])


def test_a_target_in_the_plane_adds_no_column_and_no_note():
    arm = dhlab.load_robot("planar_2r")
    sols = arm.ik(position=[1.2, 0.5, 0.0])
    df = sols.to_dataframe()
    assert "ignored pos (m)" not in df and "ignored rot (rad)" not in df
    assert sols.ignored() == {} and sols.all_notes() == [] and "note" not in repr(sols)


def test_a_position_only_target_of_a_redundant_arm_names_the_chosen_orientation():
    arm3 = dhlab.load_robot("planar_3r")
    sols = arm3.ik(position=[1.5, 1.0, 0.0])
    assert len(sols) == 2 and np.allclose(sols.q.sum(axis=1), 0.0, atol=1e-12)  # phi = 0 was chosen
    assert any("phi = 0" in n and "rpy=" in n for n in sols.notes)
    chosen = arm3.ik(position=[1.5, 1.0, 0.0], rpy=[0, 0, 0.7])
    assert np.allclose(chosen.q.sum(axis=1), 0.7) and chosen.notes == []
    assert arm3.ik(arm3.fk([0.1, 0.2, 0.3])).notes == []  # a 4x4 target gives its orientation


def test_a_position_only_puma_target_says_the_identity_was_taken():
    puma = dhlab.load_robot("puma560")
    assert any("identity" in n for n in puma.ik(position=[0.5, 0.1, 0.6]).notes)
    assert dhlab.load_robot("elbow_3r").ik(position=[0.3, 0.2, 0.5]).notes == []  # controls position only


def test_the_cli_prints_the_ignored_column_and_the_note(capsys):
    assert main(["ik", "planar_2r", "--xyz", "1.2", "0.5", "0.3"]) == 0
    out = capsys.readouterr().out
    assert "ignored pos (m)" in out and "0.3 m in position" in out
    assert main(["ik", "planar_3r", "--xyz", "1.5", "1.0", "0"]) == 0
    assert "phi = 0" in capsys.readouterr().out


def test_an_unreachable_planar_3r_target_speaks_of_the_wrist_point():
    arm3 = dhlab.load_robot("planar_3r")
    reason = arm3.ik(position=[2.9, 0, 0], rpy=[0, 0, np.pi]).reason
    assert reason.startswith("the wrist point (target - a3 (cos phi, sin phi) = (3.9, 0) m, phi = 180 deg)")
    assert "out of reach by 1.9 m" in reason


def test_an_unreachable_orientation_is_explained_in_words_not_codes():
    """SCARA (xyz-yaw) asked for a tilted tool: the reason says what the class controls in words."""
    from dhlab.ik.geometry import CONTROLS_IN_WORDS, Controls

    assert set(CONTROLS_IN_WORDS) == set(Controls)
    scara = dhlab.load_robot("scara")
    sols = scara.ik(position=scara.fk([0.2, 0.3, 0.1, 0.2])[:3, 3], rpy=[3.14159, 0.5, 0.0])
    assert not sols and "not reachable" in sols.reason
    assert Controls.XYZ_YAW.in_words in sols.reason and "xyz-yaw" not in sols.reason

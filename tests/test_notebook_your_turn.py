"""Every course notebook has a "your turn" cell, checked by dhlab.yourturn.check_task.

The cell leaves the student's answer at None or ``...``; the next code cell calls
``check_task(...)``, whose expected values are computed in dhlab.yourturn_tasks (so the notebook
does not hold the answer: no ``print`` there reveals it), and, as stored (executed unfilled,
as nbval runs it), says "not done yet" for each part rather than raising.
"""

import json
from pathlib import Path

import pytest

from dhlab.yourturn import NOT_DONE

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
NAMES = [
    "00_start_here",
    "01_rotations_and_transforms",
    "02_dh_convention",
    "03_forward_kinematics",
    "04_planar_arms",
    "05_prismatic_robots",
    "06_scara",
    "07_spherical_and_elbow_arms",
    "08_spherical_wrist",
    "09_industrial_6r",
    "10_recognising_geometry",
    "11_trajectories",
    "12_pybullet_validation",
    "13_jacobian_and_singularities",
]


@pytest.mark.parametrize("name", NAMES)
def test_the_notebook_has_a_your_turn_cell_and_a_check_that_says_not_done_yet(name):
    nb = json.loads((NOTEBOOKS / f"{name}.ipynb").read_text(encoding="utf-8"))
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    source = ["".join(c["source"]) for c in code]
    turns = [k for k, s in enumerate(source) if "# YOUR TURN" in s or "# YOUR CODE HERE" in s]
    assert turns, f"{name}: no your-turn cell"
    k = turns[0]
    assert "= None" in source[k] or "..." in source[k], "the student's answer starts as None or ..."
    check = code[k + 1]
    assert "from dhlab.yourturn import check_task" in source[k + 1] and "check_task(" in source[k + 1]
    assert "check(" not in source[k + 1].replace("check_task(", ""), "expected values belong in dhlab.yourturn_tasks"
    printed = "".join("".join(o.get("text", "")) for o in check.get("outputs", []))
    assert printed.count(NOT_DONE) >= source[k + 1].count("check_task(") and "Error" not in printed, printed


def test_every_notebook_is_listed_and_none_uses_another_checker():
    stems = sorted(p.stem for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))
    assert stems == NAMES
    for stem in stems:
        text = (NOTEBOOKS / f"{stem}.ipynb").read_text(encoding="utf-8")
        assert "selfcheck" not in text and "your_turn(" not in text, stem

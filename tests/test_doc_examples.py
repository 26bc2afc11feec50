"""Every public function of the modules below has a docstring with an example that runs as a
doctest (``make test`` runs them): the style guide's rule, held by a test so that it stays true.

``tools/doc_examples.py`` counts the rest of the package (``python tools/doc_examples.py --list``).
"""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import doc_examples  # noqa: E402

DONE = [
    "dhlab/transforms.py",
    "dhlab/dh.py",
    "dhlab/robot.py",
    "dhlab/trajectory.py",
    "dhlab/jacobian.py",
    "dhlab/numeric.py",
    "dhlab/poe.py",
    "dhlab/units.py",
    "dhlab/urdf.py",
    "dhlab/robot_file.py",
    "dhlab/symbolic.py",
    "dhlab/sim.py",
    "dhlab/widgets.py",
    "dhlab/viz/matplotlib_plots.py",
    "dhlab/viz/meshcat_view.py",
    "dhlab/cli/__init__.py",
    "dhlab/cli/ik_commands.py",
    "dhlab/cli/robot_commands.py",
    "dhlab/cli/sim_commands.py",
    "dhlab/cli/trajectory_commands.py",
    "dhlab/cli/grade_commands.py",
    "dhlab/grading/exercises/__init__.py",
    "dhlab/grading/exercises/ex02_dh_table.py",
    "dhlab/grading/exercises/ex04_planar_2r.py",
    "dhlab/grading/exercises/ex06_elbow_3r.py",
    "dhlab/grading/exercises/ex07_spherical_wrist.py",
    "dhlab/grading/exercises/ex08_quintic.py",
    "dhlab/grading/exercises/ex09_classify.py",
    "dhlab/grading/exercises/ex10_jacobian_2r.py",
]


@pytest.mark.parametrize("module", DONE)
def test_every_public_function_has_an_example(module):
    defs = doc_examples.survey([ROOT / module])[module]
    missing = [name for name, _, has_example in defs if not has_example]
    assert not missing, f"{module}: public definitions without a doctest example: {missing}"


def test_the_survey_sees_a_missing_example_and_skips_private_names(tmp_path):
    src = tmp_path / "mod.py"
    src.write_text(
        'def good():\n    """Doc.\n\n    >>> good()\n    """\n\n'
        'def bare():\n    """No example."""\n\n'
        "def nodoc():\n    pass\n\n"
        "def _private():\n    pass\n\n"
        'class K:\n    """K.\n\n    >>> K()\n    """\n    def method(self):\n        pass\n'
        "    def _hidden(self):\n        pass\n"
        "    @property\n    def p(self):\n        pass\n"
        "    @p.setter\n    def p(self, value):\n        pass\n"
    )
    defs = {name: (doc, ex) for name, doc, ex in doc_examples.public_definitions_flags(src)}
    assert defs == {
        "good": (True, True),
        "bare": (True, False),
        "nodoc": (False, False),
        "K": (True, True),
        "K.method": (False, False),
        "K.p": (False, False),
    }
    assert doc_examples.is_public_module(Path("dhlab/viz/meshcat_view.py"))
    assert not doc_examples.is_public_module(Path("dhlab/viz/_geometry.py"))
    assert doc_examples.is_public_module(Path("dhlab/cli/__init__.py"))

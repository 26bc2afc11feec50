"""Every public function, class and method of dhlab has a docstring with an example that runs as
a doctest (``make test`` runs them): the style guide's rule, held by a test so that it stays true.
A new module is held to it as soon as it exists.

``tools/doc_examples.py`` counts them (``python tools/doc_examples.py --list``).
"""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import doc_examples  # noqa: E402

#: Public definitions allowed without an example (none now: seed_experiment's run and main have
#: short runs as examples); a name added here must still be missing one (checked below).
EXEMPT = {}

MODULES = sorted(doc_examples.survey([ROOT / "dhlab"]))


def _missing(module):
    return {name for name, _, has_example in doc_examples.survey([ROOT / module])[module] if not has_example}


def test_the_survey_covers_the_package():
    assert "dhlab/ik/planar.py" in MODULES and "dhlab/transforms.py" in MODULES and len(MODULES) >= 50


@pytest.mark.parametrize("module", MODULES)
def test_every_public_function_has_an_example(module):
    missing = sorted(_missing(module) - EXEMPT.get(module, set()))
    assert not missing, f"{module}: public definitions without a doctest example: {missing}"


def test_the_exemptions_are_still_needed():
    for module, names in EXEMPT.items():
        assert names <= _missing(module), f"{module}: drop the names that now have an example from EXEMPT"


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

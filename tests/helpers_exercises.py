"""Shared by the exercise tests: the code of an exercise's solution notebook, run as a namespace."""

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def solution_namespace(name):
    """The names that ``exercises/solutions/<name>.ipynb`` defines (its code cells, without the
    check cells tagged ``check``), e.g. ``solution_namespace("ex11_prp")["prp_fk"]``."""
    nb = json.loads((ROOT / "exercises" / "solutions" / f"{name}.ipynb").read_text())
    ns = {}
    for c in nb["cells"]:
        if c["cell_type"] == "code" and "check" not in c["metadata"].get("tags", []):
            exec("".join(c["source"]), ns)
    return ns

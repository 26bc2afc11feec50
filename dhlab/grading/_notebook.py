"""Read an exercise notebook: which exercise it is, and the code the grader runs.

The grader runs every code cell in order except the check cell (tag ``check``, or any cell
calling ``grading.check(``) and cells tagged ``demo`` (pictures, sliders). IPython magics
(``%...``, ``!...``) are commented out. Cells are read with :mod:`json`, so nbformat is not
needed.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

__all__ = ["NotebookError", "read_notebook", "exercise_id", "graded_cells"]

SKIP_TAGS = {"check", "demo"}


class NotebookError(ValueError):
    """The file is not a notebook the grader can read."""


def read_notebook(path) -> dict:
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file or folder")
    if path.suffix != ".ipynb":
        raise NotebookError(f"{path}: not a notebook (expected a .ipynb file)")
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise NotebookError(f"{path}: not a readable notebook ({exc}); was it saved from Jupyter?") from None
    if not isinstance(nb, dict) or not isinstance(nb.get("cells"), list):
        raise NotebookError(f"{path}: not a notebook (no list of cells)")
    return nb


def exercise_id(nb: dict, path) -> str | None:
    """``"ex04"`` from the notebook metadata ``dhlab_exercise``, else from ``exNN`` in the file name."""
    meta = nb.get("metadata", {}).get("dhlab_exercise")
    if isinstance(meta, str):
        return meta
    m = re.search(r"ex(\d\d)", Path(path).name)
    return f"ex{m.group(1)}" if m else None


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else str(src)


def graded_cells(nb: dict) -> list:
    """``[(cell_number, source), ...]`` of the code cells the grader runs (numbers from 1)."""
    out = []
    number = 0
    for cell in nb["cells"]:
        if cell.get("cell_type") != "code":
            continue
        number += 1
        src = _source(cell)
        tags = set(cell.get("metadata", {}).get("tags", []))
        if tags & SKIP_TAGS or "grading.check(" in src:
            continue
        lines = [("# (magic left out) " + ln) if ln.lstrip().startswith(("%", "!")) else ln
                 for ln in src.splitlines()]
        out.append((number, "\n".join(lines)))
    return out

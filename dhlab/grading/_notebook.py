"""Read an exercise notebook: which exercise and which student it is, and the code the grader runs.

Cells become Python the way IPython reads them (:class:`IPython.core.inputtransformer2.TransformerManager`):
``%magic`` and ``!shell`` lines become calls of IPython's ``get_ipython()`` (which the sandbox
does not have, so only that line's statement fails), and a continuation line that starts with
``%`` stays Python. Then the ``check(...)`` call statements, found in the syntax tree, are
replaced by ``None``; the rest of the cell is kept. Cells tagged ``demo`` (pictures, sliders)
are left out, unless they define one of the graded functions.

The student is, in this order: the notebook metadata ``dhlab_student``; the part of the file
name before ``_exNN`` (``alice_ex04.ipynb``); the first folder under the graded folder
(``alice/ex04_planar_2r.ipynb``).
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

__all__ = [
    "NotebookError",
    "read_notebook",
    "exercise_ids",
    "exercise_id",
    "graded_cells",
    "student_of",
    "python_source",
    "without_check_calls",
]

SKIP_TAGS = {"demo"}
_EX = re.compile(r"(?:^|[^a-z0-9])(ex\d\d)(?:[^0-9]|$)", re.IGNORECASE)


class NotebookError(ValueError):
    """The file is not a notebook the grader can read."""


def read_notebook(path) -> dict:
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file or folder")
    if path.suffix != ".ipynb":
        raise NotebookError(
            f"{path}: not a notebook (expected a .ipynb file saved from Jupyter, got "
            f"{path.suffix or 'a file without extension'})"
        )
    try:
        nb = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise NotebookError(f"{path}: not a readable notebook ({exc}); was it saved from Jupyter?") from None
    if not isinstance(nb, dict) or not isinstance(nb.get("cells"), list):
        raise NotebookError(f"{path}: not a notebook (no list of cells)")
    return nb


def exercise_ids(nb: dict | None, path) -> tuple:
    """``(from the metadata, from the file name)``: ``"ex04"`` or None each."""
    meta = (nb or {}).get("metadata", {}).get("dhlab_exercise") if isinstance(nb, dict) else None
    m = _EX.search(Path(path).name)
    return (meta.lower() if isinstance(meta, str) else None), (m.group(1).lower() if m else None)


def exercise_id(nb: dict, path) -> str | None:
    """``"ex04"`` from the notebook metadata ``dhlab_exercise``, else from ``exNN`` in the file name."""
    meta, name = exercise_ids(nb, path)
    return meta or name


def student_of(path, nb: dict | None, root=None) -> str:
    """The student a notebook belongs to (see the module docstring); the file's stem when unknown."""
    path = Path(path)
    meta = (nb or {}).get("metadata", {}).get("dhlab_student") if isinstance(nb, dict) else None
    if isinstance(meta, str) and meta.strip():
        return meta.strip()
    m = re.match(r"(.+?)[_\-. ]+ex\d\d", path.name, re.IGNORECASE)
    if m and m.group(1).lower() not in ("solutions", "solution"):
        return m.group(1)
    if root is not None:
        try:
            rel = path.resolve().relative_to(Path(root).resolve())
        except ValueError:
            rel = None
        if rel is not None and len(rel.parts) > 1:
            return rel.parts[0]
    return path.stem


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else str(src)


def python_source(cell_source: str) -> str:
    """A cell's text as Python, the way IPython turns it into code (magics become calls).

    >>> print(python_source("%matplotlib inline\\nn = (7\\n% 4)"), end="")
    get_ipython().run_line_magic('matplotlib', 'inline')
    n = (7
    % 4)
    """
    from IPython.core.inputtransformer2 import TransformerManager

    try:
        return TransformerManager().transform_cell(cell_source)
    except Exception:  # noqa: BLE001 - a cell IPython cannot read: let Python report the error
        return cell_source


def _is_check_call(node) -> bool:
    if not (isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)):
        return False
    f = node.value.func
    return (isinstance(f, ast.Name) and f.id == "check") or (isinstance(f, ast.Attribute) and f.attr == "check")


def without_check_calls(source: str) -> str:
    """``source`` with each ``check(...)`` statement (at any depth) replaced by ``None``.

    >>> print(without_check_calls("def f():\\n    return 1\\ndhlab.grading.check('ex04', globals())"))
    def f():
        return 1
    None
    """
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return source
    calls = [n for n in ast.walk(tree) if _is_check_call(n)]
    if not calls:
        return source
    lines = source.splitlines(keepends=True)
    for node in sorted(calls, key=lambda n: (n.lineno, n.col_offset), reverse=True):
        a, b = node.lineno - 1, node.end_lineno - 1
        head, tail = lines[a][: _col(lines[a], node.col_offset)], lines[b][_col(lines[b], node.end_col_offset) :]
        lines[a : b + 1] = [head + "None" + tail] + ["\n"] * (b - a)
    return "".join(lines)


def _col(line: str, byte_offset: int) -> int:
    """ast column offsets count UTF-8 bytes."""
    return len(line.encode("utf-8")[:byte_offset].decode("utf-8", "ignore"))


def _defines(source: str, names) -> bool:
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return False
    return any(isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.name in names for n in ast.walk(tree))


def graded_cells(nb: dict, functions=()) -> list:
    """``[(cell_number, python source), ...]`` of the code cells the grader runs (numbers from 1)."""
    out = []
    number = 0
    for cell in nb["cells"]:
        if not isinstance(cell, dict) or cell.get("cell_type") != "code":
            continue
        number += 1
        meta = cell.get("metadata") if isinstance(cell.get("metadata"), dict) else {}
        tags = set(meta.get("tags", []) or [])
        src = without_check_calls(python_source(_source(cell)))
        if tags & SKIP_TAGS and not _defines(src, functions):
            continue
        out.append((number, src))
    return out

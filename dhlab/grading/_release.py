"""Hand work out: student notebooks without solutions, and a Gradescope autograder.

:func:`release` copies exercise notebooks and strips every solution cell (tag ``student`` or
``solution``): each top-level function keeps its signature and docstring and gets the stub
``# YOUR CODE HERE`` / ``raise NotImplementedError()``; lines between ``### BEGIN SOLUTION``
and ``### END SOLUTION`` become the stub too. Outputs and execution counts are dropped.

:func:`build_autograder` writes the zip Gradescope runs (its documented layout: ``setup.sh``
and ``run_autograder`` at the top; the zip is unpacked to ``/autograder/source``, the
submission is in ``/autograder/submission`` and the results go to
``/autograder/results/results.json``). The zip carries a dhlab wheel, installed by ``setup.sh``
with pip from the zip (dhlab's own dependencies come from PyPI when Gradescope builds the
image), and Debian's bubblewrap. Where the container cannot run bubblewrap, ``run_autograder``
grades with ``--no-sandbox`` and the results say "not isolated" (the container then holds
the only submission, but also the wheel and the seed).
"""

from __future__ import annotations

import ast
import json
import secrets
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from .exercises import get_exercise

__all__ = ["strip_solution", "release", "build_autograder", "SOLUTION_TAGS"]

SOLUTION_TAGS = {"student", "solution"}
STUB = ["# YOUR CODE HERE", "raise NotImplementedError()"]


def strip_solution(source: str) -> str:
    """A solution cell's source with every function body replaced by the stub.

    >>> print(strip_solution("def f(x):\\n    'Twice x.'\\n    return 2 * x"))
    def f(x):
        'Twice x.'
        # YOUR CODE HERE
        raise NotImplementedError()
    """
    lines = source.splitlines()
    if any("### BEGIN SOLUTION" in ln for ln in lines):
        out, inside = [], False
        for ln in lines:
            if "### BEGIN SOLUTION" in ln:
                indent = ln[: len(ln) - len(ln.lstrip())]
                out += [indent + s for s in STUB]
                inside = True
            elif "### END SOLUTION" in ln:
                inside = False
            elif not inside:
                out.append(ln)
        return "\n".join(out)
    tree = ast.parse(source)
    for node in reversed([n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]):
        body = node.body
        keep = (
            body[0]
            if (
                isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            )
            else None
        )
        first = body[1] if keep is not None and len(body) > 1 else (None if keep is not None else body[0])
        indent = " " * (first.col_offset if first is not None else keep.col_offset)
        start = keep.end_lineno if keep is not None else node.body[0].lineno - 1
        lines[start : node.end_lineno] = [indent + s for s in STUB]
    return "\n".join(lines)


def _released(nb: dict) -> dict:
    nb = json.loads(json.dumps(nb))
    for cell in nb["cells"]:
        if cell.get("cell_type") != "code":
            continue
        cell["outputs"], cell["execution_count"] = [], None
        if set(cell.get("metadata", {}).get("tags", [])) & SOLUTION_TAGS:
            src = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
            cell["source"] = strip_solution(src)
    return nb


def release(folder, output) -> list:
    """Write each notebook of ``folder`` (or the one notebook) to ``output`` without its solutions."""
    folder, output = Path(folder), Path(output)
    notebooks = [folder] if folder.is_file() else sorted(folder.glob("*.ipynb"))
    if not notebooks:
        raise FileNotFoundError(f"{folder}: no .ipynb notebooks here")
    output.mkdir(parents=True, exist_ok=True)
    paths = []
    for p in notebooks:
        nb = json.loads(p.read_text(encoding="utf-8"))
        dest = output / p.name
        dest.write_text(json.dumps(_released(nb), indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        paths.append(dest)
    return paths


SETUP_SH = """#!/usr/bin/env bash
# Gradescope runs this once, when it builds the autograder image.
set -euo pipefail
cd /autograder/source
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq python3 python3-pip python3-venv bubblewrap >/dev/null
python3 -m venv /autograder/venv
/autograder/venv/bin/pip install --quiet wheels/dhlab-*.whl
"""

RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this for each submission. AUTOGRADER_ROOT and PYTHON let it run outside Gradescope.
set -uo pipefail
ROOT="${{AUTOGRADER_ROOT:-/autograder}}"
PY="${{PYTHON:-$ROOT/venv/bin/python}}"
mkdir -p "$ROOT/results"
# Each submission runs in a bubblewrap sandbox; a container that cannot create namespaces gets
# --no-sandbox, and every test's output then says "not isolated".
SANDBOX=""
bwrap --unshare-all --die-with-parent --ro-bind / / true 2>/dev/null || SANDBOX="--no-sandbox"
"$PY" -m dhlab grade "$ROOT/submission" --exercise {exercise} --seed "$(cat "$ROOT/source/seed")" \\
    --gradescope "$ROOT/results/results.json" --feedback $SANDBOX
status=$?
# 0: graded; 1: graded, with problems (in results.json); anything else: the grader itself failed
if [ "$status" -gt 1 ] || [ ! -s "$ROOT/results/results.json" ]; then
  printf '{{"score": 0, "output": "the autograder failed (status %s); tell your instructor", "tests": []}}\\n' \\
    "$status" > "$ROOT/results/results.json"
fi
exit 0
"""


def _wheel(dest: Path) -> Path:
    """Build dhlab's wheel into ``dest`` (from the source tree this dhlab was imported from)."""
    root = Path(__file__).resolve().parents[2]
    if not (root / "pyproject.toml").exists():
        raise FileNotFoundError(f"{root}: no pyproject.toml: build the autograder from a dhlab clone, or pass wheel=")
    src = dest / "src"  # a copy, so the build leaves nothing (build/, *.egg-info) in the clone
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info")
    for name in ("pyproject.toml", "README.md", "LICENSE", "dhlab", "robots"):
        if (root / name).is_dir():
            shutil.copytree(root / name, src / name, ignore=ignore)
        elif (root / name).exists():
            src.mkdir(exist_ok=True)
            shutil.copy(root / name, src / name)
    proc = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "-w", str(dest), str(src)],
        capture_output=True,
        text=True,
    )
    if proc.returncode:
        raise RuntimeError(f"could not build dhlab's wheel: {proc.stderr.strip()[-500:]}")
    wheels = sorted(dest.glob("dhlab-*.whl"))
    if not wheels:
        raise FileNotFoundError("pip built no dhlab wheel")
    return wheels[-1]


def build_autograder(exercise: str, output, seed=None, wheel=None) -> Path:
    """Write Gradescope's autograder zip for ``exercise`` to ``output``; returns its path."""
    ex = get_exercise(exercise)
    seed = secrets.randbits(48) if seed is None else int(seed)
    output = Path(output)
    with tempfile.TemporaryDirectory() as tmp:
        whl = Path(wheel) if wheel else _wheel(Path(tmp))
        with zipfile.ZipFile(output, "w", zipfile.ZIP_DEFLATED) as z:
            for name, text in (("setup.sh", SETUP_SH), ("run_autograder", RUN_AUTOGRADER.format(exercise=ex.id))):
                info = zipfile.ZipInfo(name)
                info.external_attr = 0o755 << 16
                z.writestr(info, text)
            z.writestr("seed", f"{seed}\n")
            z.write(whl, f"wheels/{whl.name}")
    return output

"""The sandbox's view of dhlab: an allow-list of modules, built once per exercise.

A graded notebook does not see the installed dhlab. It sees a copy made from the exercise's
allow-list (:attr:`Exercise.dhlab_modules <dhlab.grading._exercise.Exercise>`): only the
listed modules exist, ``dhlab/__init__.py`` keeps only the imports of those modules, functions
named in ``Exercise.hidden_functions`` are cut out of the copied source, and ``dhlab.grading``
is a stub whose :func:`check` does nothing. The grader's reference code
(``dhlab/grading/exercises``), the solutions and every module not on the list are simply
absent, so ``import dhlab.ik`` or ``open(".../ex04_planar_2r.py")`` fails in the sandbox.

The view also holds the sandbox's runner (``_grader/_child.py``, standard library and numpy
only) and a copy of the robot files when ``"robots"`` is allowed.
"""

from __future__ import annotations

import ast
import atexit
import compileall
import shutil
import tempfile
import threading
from pathlib import Path

__all__ = ["build_view", "package_dir", "robots_dir", "GRADING_STUB"]

GRADING_STUB = '''"""dhlab.grading inside a grading sandbox.

The grader calls your functions itself, with its own hidden cases, so check() does nothing
here. The grader's reference code is not in this sandbox.
"""


def check(*args, **kwargs):
    return None
'''

_lock = threading.Lock()
_views: dict = {}


@atexit.register
def _remove_views() -> None:
    for root in _views.values():
        shutil.rmtree(root, ignore_errors=True)


def package_dir() -> Path:
    """The installed dhlab package folder (what the sandbox's view replaces)."""
    import dhlab

    return Path(dhlab.__file__).resolve().parent


def robots_dir() -> Path | None:
    """The folder of robot files next to the package (a clone's ``robots/``), if there is one."""
    d = package_dir().parent / "robots"
    return d if d.is_dir() else None


def _module_path(pkg: Path, name: str) -> Path | None:
    """``"ik"`` -> ``pkg/ik`` (a package) or ``"transforms"`` -> ``pkg/transforms.py``."""
    rel = Path(*name.split("."))
    if (pkg / rel).is_dir():
        return pkg / rel
    if (pkg / rel).with_suffix(".py").is_file():
        return (pkg / rel).with_suffix(".py")
    return None


def _blank(source: str, nodes) -> str:
    """``source`` with the lines of ``nodes`` replaced by empty lines (line numbers kept)."""
    lines = source.splitlines(keepends=True)
    for node in nodes:
        first = min([node.lineno] + [d.lineno for d in getattr(node, "decorator_list", [])])
        for i in range(first - 1, node.end_lineno):
            lines[i] = "\n"
    return "".join(lines)


def _filtered_init(source: str, allowed: set) -> str:
    """dhlab/__init__.py keeping only the imports of allowed modules (``__all__`` dropped)."""
    tree = ast.parse(source)
    drop = []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module is None:  # from . import transforms, robot
                if not all(a.name in allowed for a in node.names):
                    drop.append(node)
            elif node.module.split(".")[0] not in allowed:
                drop.append(node)
        elif isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            drop.append(node)
    return _blank(source, drop)


def _without_functions(source: str, names: set) -> str:
    tree = ast.parse(source)
    drop = [n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef)) and n.name in names]
    return _blank(source, drop)


def build_view(modules, hidden_functions=()) -> Path:
    """A folder holding ``dhlab/`` (the allow-listed copy), ``robots/`` and ``_grader/``; cached.

    ``modules`` names dhlab modules or subpackages (``"transforms"``, ``"ik"``), plus
    ``"robots"`` for the robot files; ``hidden_functions`` names ``"module.function"`` to cut.
    """
    key = (tuple(sorted(modules)), tuple(sorted(hidden_functions)))
    with _lock:
        if key in _views and _views[key].is_dir():
            return _views[key]
        root = Path(tempfile.mkdtemp(prefix="dhlab-view-"))
        _build(root, set(modules), hidden_functions)
        _views[key] = root
        return root


def _build(root: Path, allowed: set, hidden_functions) -> None:
    pkg = package_dir()
    out = root / "dhlab"
    out.mkdir()
    cut: dict = {}
    for item in hidden_functions:
        module, _, func = item.rpartition(".")
        cut.setdefault(module, set()).add(func)
    for name in sorted(allowed - {"robots"}):
        src = _module_path(pkg, name)
        if src is None:
            raise ValueError(f"dhlab has no module {name!r} to put in the sandbox (Exercise.dhlab_modules)")
        dest = out / src.relative_to(pkg)
        dest.parent.mkdir(parents=True, exist_ok=True)
        for parent in dest.relative_to(out).parents:
            init = out / parent / "__init__.py"
            if parent != Path(".") and not init.exists():
                init.write_text("")
        if src.is_dir():
            shutil.copytree(src, dest, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            text = src.read_text(encoding="utf-8")
            if name in cut:
                text = _without_functions(text, cut[name])
            dest.write_text(text, encoding="utf-8")
    (out / "__init__.py").write_text(
        _filtered_init((pkg / "__init__.py").read_text(encoding="utf-8"), allowed), encoding="utf-8"
    )
    (out / "grading").mkdir(exist_ok=True)
    (out / "grading" / "__init__.py").write_text(GRADING_STUB, encoding="utf-8")
    if "robots" in allowed:
        if (pkg / "robots").is_dir():
            shutil.copytree(
                pkg / "robots", out / "robots", dirs_exist_ok=True, ignore=shutil.ignore_patterns("__pycache__")
            )
        if robots_dir() is not None:
            shutil.copytree(robots_dir(), root / "robots", ignore=shutil.ignore_patterns("__pycache__"))
    (root / "_grader").mkdir()
    shutil.copy(Path(__file__).with_name("_child.py"), root / "_grader" / "_child.py")
    compileall.compile_dir(str(root), quiet=2)
    for p in root.rglob("*"):
        p.chmod(0o755 if p.is_dir() else 0o644)
    root.chmod(0o755)

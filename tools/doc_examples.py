"""Count the public functions, classes and methods of dhlab whose docstring has no example.

The style guide asks for a numpydoc docstring with a short example that runs as a doctest
(``>>>``) on every public function. "Public" here: a name without a leading underscore, in a
module whose own name has none (``dhlab/viz/_geometry.py`` is private), and a method of a
public class (dunder methods and ``__init__`` excepted: the class docstring covers them).
Properties count as methods (a setter or deleter shares its getter's docstring and is not
counted again).

Usage::

    python tools/doc_examples.py [--list] [--exclude dhlab/ik] [PATH ...]

prints one line per module (public names, without a docstring, without an example) and the
totals; ``--list`` names each function without an example.
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _is_accessor(node):
    """True for a property's setter or deleter (``@x.setter``): it shares the getter's docstring."""
    return any(
        isinstance(d, ast.Attribute) and d.attr in ("setter", "deleter") for d in getattr(node, "decorator_list", ())
    )


def public_definitions(path):
    """``(qualified name, docstring or None)`` of each public definition in a Python file."""
    tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    out = []

    def visit(body, prefix):
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                if node.name.startswith("_") or _is_accessor(node):
                    continue
                name = prefix + node.name
                out.append((name, ast.get_docstring(node)))
                if isinstance(node, ast.ClassDef):
                    visit(node.body, name + ".")

    visit(tree.body, "")
    return out


def public_definitions_flags(path):
    """``(qualified name, has a docstring, has an example)`` of each public definition."""
    return [(n, d is not None, d is not None and ">>>" in d) for n, d in public_definitions(path)]


def is_public_module(path):
    """True for ``pkg/mod.py`` and ``pkg/__init__.py`` when no part of the path is private."""
    parts = Path(path).with_suffix("").parts
    return all(not p.startswith("_") or p == "__init__" for p in parts)


def survey(paths, exclude=()):
    """``{module path: [(name, has docstring, has example), ...]}`` for the public modules."""
    files = []
    for p in paths:
        p = Path(p)
        files += sorted(p.rglob("*.py")) if p.is_dir() else [p]
    result = {}
    for f in files:
        rel = f.resolve().relative_to(ROOT)
        if any(rel.as_posix().startswith(e.rstrip("/") + "/") for e in exclude) or not is_public_module(rel):
            continue
        defs = public_definitions(f)
        if defs:
            result[rel.as_posix()] = public_definitions_flags(f)
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="*", default=[str(ROOT / "dhlab")])
    parser.add_argument("--exclude", action="append", default=[], help="a folder to leave out (repeatable)")
    parser.add_argument("--list", action="store_true", help="name every definition without an example")
    args = parser.parse_args(argv)
    table = survey(args.paths, args.exclude)
    total = no_doc = no_example = 0
    for mod, defs in table.items():
        n, nd, ne = len(defs), sum(not d for _, d, _ in defs), sum(not e for _, _, e in defs)
        total, no_doc, no_example = total + n, no_doc + nd, no_example + ne
        print(f"{mod:45s} {n:4d} public, {nd:3d} without a docstring, {ne:3d} without an example")
        if args.list:
            for name, _, e in defs:
                if not e:
                    print(f"    {name}")
    print(f"total: {total} public, {no_doc} without a docstring, {no_example} without an example")
    return 0


if __name__ == "__main__":
    sys.exit(main())

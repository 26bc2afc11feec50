"""The two environment descriptions name the same packages; the set-up files hold together."""

import re
import tomllib

import yaml
from support import ROOT

# conda-forge package names that differ from PyPI's
CONDA_NAMES = {"meshcat": "meshcat-python"}


def _name(req):
    return re.split(r"[<>=!~ \[;]", req.strip(), maxsplit=1)[0].lower()


def _bounds(reqs, rename=lambda n: n):
    """{package name: its version specifier} of requirement strings like ``numpy>=1.26``."""
    return {rename(_name(r)): r.strip()[len(_name(r)) :].replace(" ", "") for r in reqs}


def test_environment_yml_is_the_runtime_of_pyproject_with_the_same_bounds():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    runtime = _bounds(project["dependencies"], lambda n: CONDA_NAMES.get(n, n))
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    conda = _bounds([d for d in env["dependencies"] if isinstance(d, str) and _name(d) not in ("python", "pip")])
    assert set(conda) == set(runtime), (
        f"only in environment.yml: {set(conda) - set(runtime)}; only in pyproject: {set(runtime) - set(conda)}"
    )
    assert conda == runtime, {k: (conda[k], runtime[k]) for k in conda if conda[k] != runtime[k]}
    dev = {_name(r) for r in project["optional-dependencies"]["dev"]}
    assert not dev & set(conda), f"test tools in the student environment: {dev & set(conda)}"
    assert {"pytest", "hypothesis", "nbval", "playwright"} <= dev
    pip_section = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert "-e ." in pip_section, "environment.yml must install dhlab itself (editable)"
    assert any(d.startswith("python=3.11") for d in env["dependencies"] if isinstance(d, str))


def test_ci_runs_make_test_only():
    lines = [ln for ln in (ROOT / ".ci" / "run").read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    assert "make test" in lines, lines


def test_readme_gives_the_two_commands():
    text = (ROOT / "README.md").read_text()
    assert "make lab" in text and "make test" in text

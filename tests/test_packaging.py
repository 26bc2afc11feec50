"""The two environment descriptions name the same packages; the set-up files hold together."""

import re
import tomllib

import yaml

from support import ROOT

# conda-forge package names that differ from PyPI's
CONDA_NAMES = {"meshcat": "meshcat-python"}


def _name(req):
    return re.split(r"[<>=!~ \[;]", req.strip(), maxsplit=1)[0].lower()


def test_environment_yml_and_pyproject_name_the_same_packages():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    pypi = {_name(r) for r in project["dependencies"] + project["optional-dependencies"]["dev"]}
    env = yaml.safe_load((ROOT / "environment.yml").read_text())
    conda = {_name(d) for d in env["dependencies"] if isinstance(d, str)} - {"python", "pip"}
    expected = {CONDA_NAMES.get(n, n) for n in pypi}
    assert conda == expected, f"only in environment.yml: {conda - expected}; only in pyproject: {expected - conda}"
    pip_section = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    assert "-e ." in pip_section, "environment.yml must install dhlab itself (editable)"
    assert any(d.startswith("python=3.11") for d in env["dependencies"] if isinstance(d, str))


def test_ci_runs_make_test_only():
    lines = [ln for ln in (ROOT / ".ci" / "run").read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    assert "make test" in lines, lines


def test_readme_gives_the_two_commands():
    text = (ROOT / "README.md").read_text()
    assert "make lab" in text and "make test" in text

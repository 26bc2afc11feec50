"""dhlab as a student gets it from ``pip install``: a wheel in a clean venv outside the repository.

The wheel is built from a copy of the package (so only what the packaging ships is in it),
installed with ``--no-deps`` into a fresh venv whose third-party packages come from this
test's own environment through a ``.pth`` line (nothing is downloaded), and then used from
another folder: the README's first example, ``dhlab show puma560``, the first notebook, and
``import dhlab`` staying light. Each check first proves that the dhlab it runs is the installed wheel, not the
repository's editable copy.
"""

import json
import re
import shutil
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

from dhlab.robot_file import robot_names

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("pybullet", "meshcat", "matplotlib", "sympy", "pandas")


@pytest.fixture(scope="module")
def wheel_env(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, src / name)
    shutil.copytree(ROOT / "dhlab", src / "dhlab", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    build = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "--quiet",
            "-w",
            str(tmp / "dist"),
            str(src),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert build.returncode == 0, build.stdout + build.stderr
    (wheel,) = (tmp / "dist").glob("dhlab-*.whl")

    env_dir = tmp / "venv"
    venv.EnvBuilder(with_pip=False, clear=True).create(env_dir)
    python = env_dir / "bin" / "python"
    site = Path(
        subprocess.run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    )
    # third-party packages (numpy, pyyaml, pip, ...) from this environment, after the venv's own
    # site-packages; a .pth line adds the folder but does not run the .pth files in it, so the
    # repository's editable install stays out
    (site / "deps_from_test_env.pth").write_text(sysconfig.get_paths()["purelib"] + "\n", encoding="utf-8")
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "--no-deps", "--no-index", "--ignore-installed", "--quiet", str(wheel)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    elsewhere = tmp / "elsewhere"  # a folder with no dhlab in it
    elsewhere.mkdir()
    return {"wheel": wheel, "python": python, "bin": env_dir / "bin", "site": site, "cwd": elsewhere}


def _run(env, args, extra_env=None, **kwargs):
    clean = {
        "PATH": f"{env['bin']}:/usr/bin:/bin",
        "PYTHONNOUSERSITE": "1",
        "MPLBACKEND": "Agg",
        "HOME": str(env["cwd"]),
        "JUPYTER_PLATFORM_DIRS": "1",
        **(extra_env or {}),
    }
    return subprocess.run(args, cwd=env["cwd"], env=clean, capture_output=True, text=True, timeout=300, **kwargs)


def test_wheel_ships_every_robot_file_and_no_false_typing_claim(wheel_env):
    names = zipfile.ZipFile(wheel_env["wheel"]).namelist()
    shipped = sorted(n.rsplit("/", 1)[1][:-5] for n in names if n.startswith("dhlab/robots/") and n.endswith(".yaml"))
    assert shipped == robot_names() and "puma560" in shipped
    assert "dhlab/py.typed" not in names  # not claimed: dhlab's public API is not fully typed
    assert not any(n.startswith(("robots/", "tests/", "notebooks/")) for n in names)


def test_installed_wheel_is_the_dhlab_imported_and_import_stays_light(wheel_env):
    code = (
        "import json, sys, dhlab; print(json.dumps({'file': dhlab.__file__, "
        f"'heavy': [m for m in {HEAVY!r} if m in sys.modules], "
        "'robots': dhlab.load_robot('puma560').path.as_posix()}))"
    )
    res = _run(wheel_env, [str(wheel_env["python"]), "-c", code])
    assert res.returncode == 0, res.stderr
    info = json.loads(res.stdout)
    assert Path(info["file"]).is_relative_to(wheel_env["site"]), info["file"]
    assert not Path(info["file"]).is_relative_to(ROOT)
    assert Path(info["robots"]).is_relative_to(wheel_env["site"] / "dhlab" / "robots")
    assert info["heavy"] == []


def test_readme_first_example_runs_from_the_wheel(wheel_env):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    example = re.search(r"## A first example\s+```python\n(.*?)```", readme, re.S).group(1)
    probe = "import dhlab, sys; assert dhlab.__file__.startswith(sys.prefix), dhlab.__file__\n"
    res = _run(wheel_env, [str(wheel_env["python"]), "-c", probe + example])
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines[0] == "elbow-wrist-6R"
    assert len(lines) == 1 + 8 and all("'shoulder'" in line for line in lines[1:])


def test_cli_show_runs_from_the_wheel(wheel_env):
    res = _run(wheel_env, [str(wheel_env["bin"] / "dhlab"), "show", "puma560"])
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("Puma 560: 6 joints, RRRRRR, standard DH\n")
    (file_line,) = [line for line in res.stdout.splitlines() if line.startswith("file:")]
    assert Path(file_line.split(None, 1)[1]).is_relative_to(wheel_env["site"])
    assert res.stdout.endswith("\n")


def test_first_notebook_runs_from_the_wheel(wheel_env):
    """notebooks/00_start_here (PyBullet, meshcat, matplotlib) in a kernel of the wheel's venv."""
    import nbformat

    nb = nbformat.read(ROOT / "notebooks" / "00_start_here.ipynb", as_version=4)
    nb.cells.insert(
        0,
        nbformat.v4.new_code_cell(
            "import sys, dhlab\nassert dhlab.__file__.startswith(sys.prefix), dhlab.__file__\nprint('wheel', sys.prefix)"
        ),
    )
    path = wheel_env["cwd"] / "start.ipynb"
    nbformat.write(nb, path)
    code = (
        "import nbclient, nbformat; nb = nbformat.read('start.ipynb', as_version=4); "
        "nbclient.NotebookClient(nb, timeout=300, kernel_name='python3').execute(); "
        "print(nb.cells[0].outputs[0]['text'].strip())"
    )
    res = _run(wheel_env, [str(wheel_env["python"]), "-c", code], extra_env={"DHLAB_TESTING": "1"})
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-4000:]
    assert res.stdout.strip().splitlines()[-1] == f"wheel {wheel_env['bin'].parent}"

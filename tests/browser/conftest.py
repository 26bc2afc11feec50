"""JupyterLab on 127.0.0.1 with a token (at the root, or under a hub's path prefix), and
Debian's headless Chromium driven by playwright.

Never ``playwright install``: it downloads a browser and fails here. ``make test`` installs
Debian's ``chromium`` with apt when it is missing; only when that was impossible do these
tests skip, loudly.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
import warnings
from pathlib import Path

import pytest

CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts" / "browser"

LOUD = (
    "\n" + "!" * 78 + "\n!!! BROWSER TESTS SKIPPED: {why}\n!!! Install Debian's chromium "
    "(apt-get install chromium; `make test` does it) to run tests/browser.\n" + "!" * 78
)


def _skip_loudly(why):
    msg = LOUD.format(why=why)
    warnings.warn(msg, stacklevel=2)
    sys.stderr.write(msg + "\n")
    pytest.skip(msg)


@pytest.fixture(scope="session")
def chromium_path():
    path = shutil.which("chromium")
    if path is None:
        _skip_loudly("no `chromium` on PATH")
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        _skip_loudly("the playwright package is not installed (pip install -e '.[dev]')")
    return path


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start_lab(base, base_url="/", env_extra=None):
    """Start JupyterLab on 127.0.0.1 under ``base_url``; returns (process, url, token, root, log)."""
    root, settings = base / "root", base / "settings"
    root.mkdir()
    tracker = settings / "@jupyterlab" / "notebook-extension" / "tracker.jupyterlab-settings"
    tracker.parent.mkdir(parents=True)
    tracker.write_text(json.dumps({"windowingMode": "none"}))  # render every cell, even off-screen
    notes = settings / "@jupyterlab" / "apputils-extension" / "notification.jupyterlab-settings"
    notes.parent.mkdir(parents=True)
    notes.write_text(json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    port, token = _free_port(), secrets.token_hex(16)
    env = dict(
        os.environ,
        JUPYTER_CONFIG_DIR=str(base / "config"),
        JUPYTER_RUNTIME_DIR=str(base / "runtime"),
        IPYTHONDIR=str(base / "ipython"),
        MPLBACKEND="module://matplotlib_inline.backend_inline",
    )
    env.pop("DHLAB_VIZ_MODE", None)
    env.update(env_extra or {})
    cmd = [
        sys.executable,
        "-m",
        "jupyter",
        "lab",
        "--no-browser",
        "--ip=127.0.0.1",
        f"--port={port}",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}",
        f"--ServerApp.base_url={base_url}",
        f"--LabApp.user_settings_dir={settings}",
        f"--LabApp.workspaces_dir={base / 'workspaces'}",
        "--LabApp.expose_app_in_browser=True",
    ]
    if os.geteuid() == 0:
        cmd.append("--allow-root")
    log = open(base / "jupyter.log", "wb")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=root)
    url = f"http://127.0.0.1:{port}{base_url.rstrip('/')}"
    deadline = time.monotonic() + 60
    while True:
        try:
            with urllib.request.urlopen(f"{url}/api/status?token={token}", timeout=2) as r:
                if r.status == 200:
                    break
        except OSError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail("JupyterLab did not start:\n" + (base / "jupyter.log").read_text()[-3000:])
        time.sleep(0.3)
    return proc, url, token, root, log


def _stop_lab(proc, log):
    proc.terminate()
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    log.close()


@pytest.fixture(scope="session")
def jupyter_lab(tmp_path_factory, chromium_path):
    """A JupyterLab server on 127.0.0.1 with a token, Views as IFrames to the kernel's meshcat
    server (the local-laptop mode); yields (url, token, root_dir)."""
    proc, url, token, root, log = _start_lab(tmp_path_factory.mktemp("lab"), env_extra={"DHLAB_VIZ_MODE": "iframe"})
    yield url, token, root
    _stop_lab(proc, log)


HUB_BASE_URL = "/user/student/"


@pytest.fixture(scope="session")
def hub_lab(tmp_path_factory, chromium_path):
    """JupyterLab as a JupyterHub serves it: under the path prefix ``/user/student/``, the kernel
    told it runs on a hub, and Views left in their default (auto) mode; yields (url, token, root_dir).
    """
    proc, url, token, root, log = _start_lab(
        tmp_path_factory.mktemp("hub"), base_url=HUB_BASE_URL, env_extra={"JUPYTERHUB_USER": "student"}
    )
    yield url, token, root
    _stop_lab(proc, log)


@pytest.fixture(scope="session")
def browser_context(chromium_path, tmp_path_factory):
    """Headless Chromium with a fresh user-data directory."""
    from playwright.sync_api import sync_playwright

    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    user_data = tmp_path_factory.mktemp("chromium-profile")
    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(user_data),
            executable_path=chromium_path,
            headless=True,
            args=CHROMIUM_FLAGS,
            viewport={"width": 1280, "height": 1000},
        )
        yield ctx
        ctx.close()

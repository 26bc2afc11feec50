"""How a meshcat View appears in a notebook: a live IFrame, or a static page.

- ``"iframe"``: an IFrame to the live viewer served by this kernel's meshcat server on
  127.0.0.1. It works when the browser runs on the same machine as the kernel.
- ``"static"``: the scene as a self-contained page in the IFrame's ``srcdoc``. It works on
  remote hubs (JupyterHub, Binder), where the browser cannot reach 127.0.0.1 of the kernel,
  but it is a snapshot (about 1 MB) that later ``show(q)`` calls do not move.
- ``"auto"`` (the default): ``"static"`` when a ``JUPYTERHUB_*`` or ``BINDER_*`` variable is
  set, else ``"iframe"``. The environment variable ``DHLAB_VIZ_MODE`` overrides it.
"""

from __future__ import annotations

import os

MODES = ("auto", "iframe", "static")
_mode = "auto"


def configure(mode="auto"):
    """Choose how Views are displayed: ``"auto"``, ``"iframe"`` or ``"static"``.

    >>> configure("static"); display_mode()
    'static'
    >>> configure("auto")
    """
    global _mode
    if mode not in MODES:
        raise ValueError(f"display mode must be one of {', '.join(map(repr, MODES))}; got {mode!r}")
    _mode = mode


def is_remote_hub(environ=None) -> bool:
    """True when the kernel runs on a JupyterHub or Binder (the browser is elsewhere)."""
    environ = os.environ if environ is None else environ
    return any(k.startswith(("JUPYTERHUB_", "BINDER_")) for k in environ)


def display_mode(environ=None) -> str:
    """The display mode in effect: ``"iframe"`` or ``"static"`` (``"auto"`` resolved)."""
    environ = os.environ if environ is None else environ
    mode = environ.get("DHLAB_VIZ_MODE", _mode) if _mode == "auto" else _mode
    if mode not in MODES:
        raise ValueError(f"DHLAB_VIZ_MODE must be one of {', '.join(map(repr, MODES))}; got {mode!r}")
    if mode == "auto":
        return "static" if is_remote_hub(environ) else "iframe"
    return mode

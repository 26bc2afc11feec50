"""How a meshcat View appears in a notebook: a live widget, a live IFrame, or a static page.

- ``"widget"``: meshcat's viewer inside a notebook widget; the kernel sends it meshcat's
  commands over the Jupyter comm channel (:mod:`dhlab.viz._meshcat_widget`). No server port,
  no proxy: it works wherever ipywidgets work, on a laptop, JupyterHub (any ``base_url``),
  Binder, VS Code and Colab.
- ``"iframe"``: an IFrame to the live viewer served by this kernel's meshcat server on
  127.0.0.1. It works only when the browser runs on the same machine as the kernel; a script
  outside Jupyter can open ``view.url`` in a browser.
- ``"static"``: the scene as a self-contained page in the IFrame's ``srcdoc``, for pages read
  with no kernel (nbviewer, GitHub, an exported HTML file). It is a snapshot (about 1 MB)
  that later ``show(q)`` calls replace, not move.
- ``"auto"`` (the default): ``"widget"`` inside a Jupyter kernel (when anywidget is
  installed); elsewhere ``"static"`` when a ``JUPYTERHUB_*`` or ``BINDER_*`` variable is set,
  else ``"iframe"``. The environment variable ``DHLAB_VIZ_MODE`` overrides it.
"""

from __future__ import annotations

import importlib.util
import os
import sys

MODES = ("auto", "widget", "iframe", "static")
_mode = "auto"


def configure(mode="auto"):
    """Choose how Views are displayed: ``"auto"``, ``"widget"``, ``"iframe"`` or ``"static"``.

    A View made in ``"widget"`` mode stays a widget; one made in ``"iframe"`` or ``"static"``
    mode (they share the kernel's meshcat server) follows later switches between those two.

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


def in_jupyter_kernel() -> bool:
    """True inside a Jupyter kernel (ipykernel), where widgets reach the browser over the comm."""
    if "ipykernel" not in sys.modules:  # cheap: never import IPython just to ask
        return False
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    ip = get_ipython()
    return ip is not None and getattr(ip, "kernel", None) is not None


def widgets_available() -> bool:
    """True when anywidget (the widget that hosts meshcat's viewer) is installed."""
    return importlib.util.find_spec("anywidget") is not None


def display_mode(environ=None, kernel=None) -> str:
    """The display mode in effect: ``"widget"``, ``"iframe"`` or ``"static"`` (``"auto"`` resolved).

    ``kernel`` says whether we run in a Jupyter kernel (default: ask :func:`in_jupyter_kernel`).

    >>> display_mode({}, kernel=True) in ("widget", "iframe")
    True
    >>> display_mode({"JUPYTERHUB_USER": "ada"}, kernel=False)
    'static'
    """
    environ = os.environ if environ is None else environ
    mode = environ.get("DHLAB_VIZ_MODE", _mode) if _mode == "auto" else _mode
    if mode not in MODES:
        raise ValueError(f"DHLAB_VIZ_MODE must be one of {', '.join(map(repr, MODES))}; got {mode!r}")
    if mode != "auto":
        return mode
    kernel = in_jupyter_kernel() if kernel is None else kernel
    if kernel and widgets_available():
        return "widget"
    return "static" if is_remote_hub(environ) else "iframe"

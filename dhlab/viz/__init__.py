"""Seeing the robot: matplotlib pictures, a live meshcat view, a self-contained HTML page.

- :func:`plot_robot`, :func:`plot_solutions`, :func:`plot_workspace`, :func:`plot_path` draw
  static matplotlib pictures (they always work, and are stored in notebooks);
- :class:`View` draws the robot from its DH table in meshcat and follows ``view.show(q)``;
- :func:`configure` picks how a View is displayed: a live widget fed over the Jupyter comm
  channel (the default in a kernel; works on JupyterHub, Binder, VS Code), a live IFrame to a
  meshcat server on 127.0.0.1, or a static page.

Nothing heavy is imported until it is used: ``import dhlab.viz`` imports neither matplotlib
nor meshcat nor anywidget (PEP 562 module ``__getattr__``).
"""

from __future__ import annotations

import importlib

__all__ = [
    "plot_robot",
    "plot_solutions",
    "share_limits",
    "plot_workspace",
    "uncut_annulus",
    "plot_path",
    "draw_triad",
    "View",
    "configure",
    "display_mode",
]

_WHERE = {
    "plot_robot": "matplotlib_plots",
    "plot_solutions": "matplotlib_plots",
    "share_limits": "matplotlib_plots",
    "plot_workspace": "matplotlib_plots",
    "uncut_annulus": "matplotlib_plots",
    "plot_path": "matplotlib_plots",
    "draw_triad": "matplotlib_plots",
    "View": "meshcat_view",
    "configure": "_display",
    "display_mode": "_display",
}


def __getattr__(name):
    if name in _WHERE:
        value = getattr(importlib.import_module(f"{__name__}.{_WHERE[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)

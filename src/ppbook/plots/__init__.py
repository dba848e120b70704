"""All of ppbook's figures. Compute functions return result objects whose ``.plot(ax=None)``
calls into this package; every function here takes an optional ``ax`` and returns the artists
it drew (or the axes), so notebooks never re-implement a plot.

Modules (loaded on first use, so ``import ppbook.plots`` stays light): ``maps`` (grids and
costmaps), ``paths`` (plans), ``interpolation`` (splines), ``runs`` (simulated runs,
animations), ``analysis`` (linear models), ``replanner`` (obstacles, scans, modes).
:func:`inline_figures` (module ``inline``) draws a notebook's inline figures faster, with the
same pixels.
"""

import importlib

from ._common import axes_for

__all__ = ["axes_for", "analysis", "inline", "inline_figures", "interpolation", "maps", "paths",
           "replanner", "runs"]


def __getattr__(name):
    if name == "inline_figures":
        return importlib.import_module(".inline", __name__).inline_figures
    if name in {"analysis", "inline", "interpolation", "maps", "paths", "replanner", "runs"}:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'ppbook.plots' has no attribute {name!r}")

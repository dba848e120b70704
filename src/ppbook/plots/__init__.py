"""All of ppbook's figures. Compute functions return result objects whose ``.plot(ax=None)``
calls into this package; every function here takes an optional ``ax`` and returns the artists
it drew (or the axes), so notebooks never re-implement a plot.

Modules (loaded on first use, so ``import ppbook.plots`` stays light): ``maps`` (grids and
costmaps), ``paths`` (plans), ``interpolation`` (splines), ``runs`` (simulated runs,
animations), ``analysis`` (linear models), ``replanner`` (obstacles, scans, modes).
"""

import importlib

from ._common import axes_for

__all__ = ["axes_for", "analysis", "interpolation", "maps", "paths", "replanner", "runs"]


def __getattr__(name):
    if name in {"analysis", "interpolation", "maps", "paths", "replanner", "runs"}:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'ppbook.plots' has no attribute {name!r}")

"""All of ppbook's figures. Compute functions return result objects whose ``.plot(ax=None)``
calls into this package; every function here takes an optional ``ax`` and returns the artists
it drew (or the figure), so notebooks never re-implement a plot.

Modules: ``maps`` (grids and costmaps), ``paths`` (plans), ``interpolation`` (splines),
``runs`` (simulated runs, animations), ``analysis`` (linear models).
"""

from ._common import axes_for

__all__ = ["axes_for"]

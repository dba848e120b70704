"""Helpers shared by every plotting module (written once here)."""

from __future__ import annotations


def axes_for(ax=None, *, figsize=(6.0, 6.0), equal=True):
    """Return ``ax``, or a new figure's axes of ``figsize`` [in] when ``ax`` is None.

    ``equal`` sets an equal aspect ratio, as every map figure needs.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=figsize)  # default margins: no layout engine, one render
    if equal:
        ax.set_aspect("equal")
    return ax

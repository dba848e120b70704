"""Interactive explorers for the notebooks. This subpackage is the only place in ppbook that
imports ipywidgets, so ``import ppbook`` stays light.

Each explorer is a thin wrapper: its callback is one ppbook compute call plus one plot call,
and that same compute function is called in a plain notebook cell and in pytest, because an
exception inside an ipywidgets callback does not fail ``nbconvert --execute``.
"""

from ._common import dropdown, explorer, float_slider, int_slider

__all__ = ["dropdown", "explorer", "float_slider", "int_slider"]

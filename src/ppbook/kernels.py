"""ppbook's compiled (numba) kernels: a one-line note when they compile, and :func:`warmup`.

The kernels (the planner's search, ``ppbook._search``, the lidar's raycaster, the replanner's
detection and collision monitor, ``ppbook._detect``, and the simulation's loop for a run without
the lidar, ``ppbook._tracking``) are
``@njit(cache=True)``: the first call after an install, or after their source changed, compiles
them (several seconds each) and stores the machine code in numba's on-disk cache (the
``__pycache__`` folder beside the module, or ``NUMBA_CACHE_DIR``); every later process loads it
in a fraction of a second. :func:`warmup` (``ppbook warmup`` on the command line) fills the cache
ahead of a class.
"""

from __future__ import annotations

import sys
import time

COMPILING_NOTE = ("ppbook: numba is compiling ppbook's kernels (once after an install, some "
                  "seconds; `ppbook warmup` does it ahead of time)")

_noted = False


def cache_is_cold(dispatcher) -> bool:
    """True when calling ``dispatcher`` (a numba ``@njit(cache=True)`` function) will compile it:
    nothing compiled in this process and numba's on-disk cache holds no version of it for its
    current source. False when that cannot be told (a numba without these internals).

    Parameters
    ----------
    dispatcher : numba dispatcher
        The compiled function.
    """
    try:
        return not dispatcher.signatures and not dispatcher._cache._cache_file._load_index()
    except Exception:  # noqa: BLE001 - numba internals differ, or caching is off: say nothing
        return False


#: the modules whose numba kernels are compiled at import (the lidar's are made on first use)
KERNEL_MODULES = ("_search", "_detect", "_tracking")


def any_cold() -> bool:
    """True when one of the kernels of :data:`KERNEL_MODULES` will compile on its first call
    (:func:`cache_is_cold`): a fresh install, or a kernel's source edited since it was cached.

    Returns
    -------
    bool
    """
    import importlib

    import numba

    return any(cache_is_cold(f) for name in KERNEL_MODULES
               for f in vars(importlib.import_module(f"ppbook.{name}")).values()
               if isinstance(f, numba.core.registry.CPUDispatcher)
               and f.targetoptions.get("inline") != "always")     # inlined: never cached alone


def note_if_compiling(*dispatchers) -> bool:
    """Print :data:`COMPILING_NOTE` once per process, when one of ``dispatchers`` is about to compile.

    Parameters
    ----------
    *dispatchers : numba dispatchers
        The kernels the caller is about to run.

    Returns
    -------
    bool
        Whether the note was printed by this call.
    """
    global _noted
    if _noted or not any(cache_is_cold(d) for d in dispatchers):
        return False
    _noted = True
    print(COMPILING_NOTE, file=sys.stderr, flush=True)
    return True


def warmup(*, verbose: bool = False) -> dict:
    """Compile (or load from numba's cache) every numba kernel of ppbook, ahead of a class.

    Runs each compiled path once on tiny inputs through the public API: the three planners
    (plain, cost-weighted, traced and pulled taut, both double-corner rules) on the default map,
    the exact visibility-graph optimum, a lidar scan, six seconds of a replanning mission with an
    obstacle, up to its mode-1 diversion (every kernel the replanner's loop uses: the scan, the
    detection, the collision monitor, the clearance checks), and a mission without the lidar (the
    compiled loop). A second call, or a call in a new process after the first, only loads the
    cache.

    Parameters
    ----------
    verbose : bool
        Print one line per stage with its time.

    Returns
    -------
    dict
        Seconds spent per stage: ``planner``, ``visibility_graph``, ``lidar``, ``simulation``,
        ``tracking``.

    Examples
    --------
    >>> import ppbook as pp
    >>> sorted(pp.warmup())  # doctest: +SKIP
    ['lidar', 'planner', 'simulation', 'tracking', 'visibility_graph']
    """
    import numpy as np

    from .lidar import scan
    from .maps import load_map
    from .planning import ALGORITHMS, plan, plan_grid, visibility_graph_path
    from .sim import simulate
    from .world import Box

    gridmap = load_map("default")
    grid = np.zeros((6, 7), bool)
    grid[2:4, 3] = True
    grid[1, 1] = grid[0, 2] = True  # a double corner at (2, 1)

    def planner():
        for algorithm in ALGORITHMS:
            for double_corners in ("pass", "block"):
                plan_grid(grid, (0, 0), (7, 6), algorithm, trace=True, double_corners=double_corners,
                          taut=True)
                plan_grid(grid, (0, 0), (7, 6), algorithm, cell_cost=np.full(grid.shape, 0.5),
                          cost_weight=1.0, double_corners=double_corners)
        return plan(gridmap, (0.0, 0.0), (1.0, 3.0))

    stages = {
        "planner": planner,
        "visibility_graph": lambda: visibility_graph_path(grid, (0, 0), (7, 6)),
        "lidar": lambda: scan((0.0, 0.0, 0.0), gridmap, [Box((1.0, 0.5), (0.3, 0.3))]),
        "simulation": lambda: simulate(planner(), gridmap=gridmap, replan=True, time_limit=6.0,
                                       obstacles=[Box((0.5, 1.5), (0.3, 0.3))]),
    }
    # the compiled loop of a run without the lidar (ppbook._tracking): one signature for all
    stages["tracking"] = lambda: simulate([[0.0, 0.0], [1.0, 0.0]], time_limit=1.0)
    seconds = {}
    for name, stage in stages.items():
        t0 = time.perf_counter()
        stage()
        seconds[name] = time.perf_counter() - t0
        if verbose:
            print(f"{name:<17} {seconds[name]:6.2f} s", flush=True)
    return seconds

"""Parameter sweeps: a grid of parameters × scenarios, run on any Executor, cached on disk.

:func:`sweep` turns the seed's by-eye tuning of L, ``tolerancia_wp_replan`` and
``escala_npoints`` (section 5.10) into measurements: one simulated mission per grid point and
scenario, one row per run in a tidy DataFrame. Runs go through any
:class:`concurrent.futures.Executor` (a process pool by default, a dask.distributed
``Client.get_executor()`` unchanged), and each finished run is written at once to an on-disk
cache, so an interrupted sweep resumes where it stopped.

>>> import ppbook as pp
>>> df = pp.sweep({"lookahead": [0.2, 0.35]}, progress=False)
>>> df[["scenario", "lookahead", "reached_goal"]].values.tolist()
[['l_path', 0.2, True], ['l_path', 0.35, True]]
"""

from __future__ import annotations

import concurrent.futures as cf
import functools
import hashlib
import itertools
import json
import os
import warnings
from pathlib import Path

from .errors import ParameterError, require

#: version of the cache files' layout (a change invalidates old files)
CACHE_FORMAT = 2


class SweepCacheWarning(UserWarning):
    """A sweep cache file was unreadable (corrupted or truncated) and its run was recomputed."""


class InlineExecutor(cf.Executor):
    """An Executor that runs each call at once in the calling process (no pool, no pickling).

    What :func:`sweep` uses for a single run; handy for debugging and profiling. A
    ``BaseException`` such as KeyboardInterrupt is stored in the future like any error, so
    :func:`sweep` sees it when it collects that run.
    """

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            future.set_exception(exc)
        return future


def _check_grid(grid) -> dict:
    """The grid as {name: list of values}; empty grids and unknown names raise ParameterError."""
    from .config import SEED_NAMES, _unknown, parameter_names

    require(hasattr(grid, "items"), f"grid must be a dict of parameter name -> list of values, "
                                    f"got {type(grid).__name__}")
    require(len(grid) > 0, "the grid is empty; give at least one parameter and its values, e.g. "
                           "{'lookahead': [0.14, 0.2, 0.35]}")
    known = [*parameter_names(), *SEED_NAMES]
    out = {}
    for name, values in grid.items():
        if name not in known:
            raise _unknown(name, known)
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            values = [values]
        values = list(values)
        require(len(values) > 0, f"the grid gives no values for {name!r}; give at least one")
        out[name] = [v.item() if hasattr(v, "item") else v for v in values]   # numpy -> python
    return out


def _scenarios(scenarios) -> list:
    from .scenario import Scenario, get_scenario

    if scenarios is None:
        scenarios = ["l_path"]
    elif isinstance(scenarios, (str, Scenario)):
        scenarios = [scenarios]
    out = [get_scenario(s) for s in scenarios]
    require(len(out) > 0, "scenarios is empty; give at least one scenario or None (the L path)")
    names = [s.name for s in out]
    require(len(set(names)) == len(names), f"scenario names must be distinct, got {names}")
    return out


@functools.lru_cache(maxsize=4)
def source_digest(root=None) -> str:
    """Digest of the package's own source: every ``.py`` file under ``root`` (default: the
    installed ppbook package), by relative path and bytes (16 hex digits).

    Parameters
    ----------
    root : str or os.PathLike, optional
        The package folder; default the folder of :mod:`ppbook`.
    """
    root = Path(root) if root is not None else Path(__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def run_key(scenario, params: dict) -> str:
    """The cache key of one run: the scenario (its map by content), the run's full effective
    parameters and a digest of ppbook's own source (hex digest).

    A changed default, an edited map image or changed code therefore gives a new key; the
    old cache files are simply not used.

    Parameters
    ----------
    scenario : Scenario
        The run's scenario (its :meth:`ppbook.Scenario.key` enters the key).
    params : dict
        The run's parameters (name -> value), as :func:`sweep` passes them.

    Returns
    -------
    str
        32 hex digits; the name of the run's cache file.
    """
    from .errors import PPBookError

    try:
        effective = scenario.parameters(**params).flat()
    except PPBookError:            # the run will fail with this error (failed runs are not cached)
        effective = {"refused": sorted((k, repr(v)) for k, v in params.items())}
    text = json.dumps({"scenario": scenario.key(),
                       "params": sorted((k, repr(v)) for k, v in effective.items()),
                       "source": source_digest(), "format": CACHE_FORMAT}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _checksum(result) -> str:
    return hashlib.sha256(json.dumps(result, sort_keys=True).encode()).hexdigest()


def _read_cache(path: Path, key: str):
    """The cached result of a run, None when absent; raises ValueError naming the damage."""
    if not path.exists():
        return None
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"not valid JSON ({exc})") from exc
    if not isinstance(doc, dict) or not {"key", "result", "checksum"} <= set(doc):
        raise ValueError("fields missing")
    if doc["key"] != key:
        raise ValueError("it belongs to another run")
    if doc["checksum"] != _checksum(doc["result"]):
        raise ValueError("checksum mismatch")
    return doc["result"]


def _write_cache(path: Path, key: str, scenario, params, result) -> None:
    from . import __version__
    from .files import atomic_write

    doc = {"format": CACHE_FORMAT, "key": key, "version": __version__, "scenario": scenario.name,
           "params": {k: repr(v) for k, v in params.items()}, "result": result,
           "checksum": _checksum(result)}
    text = json.dumps(doc)   # keys in the metrics' own order (the table's columns)
    atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def _clean(value):
    """A metric value as plain JSON-able Python (numpy scalars -> float/int/bool)."""
    if hasattr(value, "item"):
        value = value.item()
    return value


def run_one(scenario, params: dict) -> dict:
    """Simulate one run of a sweep (in a worker): ``{"metrics": {...}, "error": None}``, or
    ``{"metrics": None, "error": "ErrorType: message"}`` when the run raised an Exception.

    Parameters
    ----------
    scenario : Scenario
        The mission to simulate.
    params : dict
        Parameters by name, passed to :meth:`ppbook.Scenario.simulate`.

    Returns
    -------
    dict
        ``metrics`` (plain JSON-able values, :func:`ppbook.metrics.run_metrics`) and ``error``.
    """
    try:
        run = scenario.simulate(**params)
    except Exception as exc:  # noqa: BLE001 - a failing run is reported in its row
        return {"metrics": None, "error": f"{type(exc).__name__}: {exc}"}
    return {"metrics": {k: _clean(v) for k, v in run.metrics.items()}, "error": None}


def sweep(grid, scenarios=None, *, executor=None, cache_dir=None, progress=True):
    """Run every combination of ``grid`` on every scenario; one row per run (seed section 5.10).

    Parameters
    ----------
    grid : dict
        Parameter name (ppbook's or the seed's, e.g. ``lookahead`` or ``L``) -> list of values;
        the full product is run. A scalar is a one-value list.
    scenarios : None, str, Scenario or list of them
        Named (:func:`ppbook.list_scenarios`) or built scenarios; None: the L path.
    executor : concurrent.futures.Executor, optional
        Where runs execute: any Executor, e.g. ``ProcessPoolExecutor(4)`` or a dask.distributed
        ``Client.get_executor()``. Default: a process pool over all cores when more than one
        run is to be computed (shut down at the end), else the calling process. An executor you
        pass is not shut down.
    cache_dir : path, optional
        Folder of the on-disk cache: one JSON file per finished run, keyed by scenario,
        parameters and ppbook's version, written atomically as each run finishes. Runs found
        there are not recomputed; a damaged file is reported (:class:`SweepCacheWarning`),
        recomputed and overwritten. Failed runs are not cached.
    progress : bool
        Show a tqdm progress bar (a widget in JupyterLab).

    Returns
    -------
    pandas.DataFrame
        Columns ``scenario``, the grid's parameters, the run metrics
        (:func:`ppbook.metrics.run_metrics`) and ``error`` ("" or the failed run's error text),
        rows in grid order (scenarios outermost). ``attrs`` holds the counts ``computed``,
        ``cached``, ``recomputed`` (damaged cache files) and ``failed``.

    Raises
    ------
    ParameterError
        An empty grid or scenario list, a parameter name the simulator does not know (the
        message names close matches), an unknown scenario name.
    """
    import pandas as pd
    from tqdm.auto import tqdm

    grid = _check_grid(grid)
    scenarios = _scenarios(scenarios)
    names = list(grid)
    combos = [dict(zip(names, values)) for values in itertools.product(*grid.values())]
    tasks = [(s, p, run_key(s, p)) for s in scenarios for p in combos]
    cache = Path(cache_dir) if cache_dir is not None else None
    results: list = [None] * len(tasks)
    counts = {"computed": 0, "cached": 0, "recomputed": 0, "failed": 0}
    todo = []
    for i, (scenario, params, key) in enumerate(tasks):
        if cache is not None:
            path = cache / f"{key}.json"
            try:
                results[i] = _read_cache(path, key)
            except ValueError as exc:
                warnings.warn(f"sweep cache file {path} is damaged ({exc}); recomputing run "
                              f"{scenario.name} {params}", SweepCacheWarning, stacklevel=2)
                counts["recomputed"] += 1
            if results[i] is not None:
                counts["cached"] += 1
                continue
        todo.append(i)

    own = executor is None
    if own:
        executor = (cf.ProcessPoolExecutor(max_workers=min(len(todo), os.cpu_count() or 1))
                    if len(todo) > 1 else InlineExecutor())
    bar = tqdm(total=len(tasks), initial=counts["cached"], disable=not progress, desc="sweep",
               unit="run")
    futures = {}

    def collect(future):
        i = futures.pop(future)
        scenario, params, key = tasks[i]
        try:
            result = future.result()
        except Exception as exc:  # noqa: BLE001 - the executor failed this run: report it
            result = {"metrics": None, "error": f"{type(exc).__name__}: {exc}"}
        results[i] = result
        if result["error"] is None:
            counts["computed"] += 1
            if cache is not None:
                _write_cache(cache / f"{key}.json", key, scenario, params, result)
        else:
            counts["failed"] += 1
        bar.update(1)

    try:
        for i in todo:
            scenario, params, _ = tasks[i]
            future = executor.submit(run_one, scenario, params)
            futures[future] = i
            if future.done():          # an inline executor: collect (and cache) at once
                collect(future)
        for future in cf.as_completed(list(futures)):
            collect(future)
    finally:
        bar.close()
        for future in list(futures):
            future.cancel()
        if own:
            executor.shutdown(wait=True, cancel_futures=True)

    rows = []
    for (scenario, params, _), result in zip(tasks, results):
        row = {"scenario": scenario.name, **params}
        row.update(result["metrics"] or {})
        row["error"] = result["error"] or ""
        rows.append(row)
    df = pd.DataFrame(rows)
    cols = ["scenario", *names]
    df = df[cols + [c for c in df.columns if c not in cols and c != "error"] + ["error"]]
    df.attrs.update(counts)
    return df


def best_rows(df, by="rms_cross_track", *, group="scenario", require_goal=True):
    """The best row of each ``group`` by the smallest ``by`` (only runs that reached the goal
    and did not fail, when ``require_goal``).

    Parameters
    ----------
    df : pandas.DataFrame
        A :func:`sweep` table.
    by : str
        The metric column to minimise, e.g. ``"rms_cross_track"`` [m].
    group : str or list of str
        The column(s) whose groups each give one row.
    require_goal : bool
        Keep only runs that reached the goal (failed runs are always dropped).

    Returns
    -------
    pandas.DataFrame
        One row per group.

    Raises
    ------
    ParameterError
        No run qualifies.
    """
    ok = df[df["error"] == ""]
    if require_goal:
        ok = ok[ok["reached_goal"].astype(bool)]
    require(len(ok) > 0, "no run qualifies (every run failed or missed the goal)", ParameterError)
    return ok.loc[ok.groupby(group)[by].idxmin()].reset_index(drop=True)


def pivot(df, index, columns, values="rms_cross_track", **where):
    """A 2-D table of ``values`` over two parameters (rows ``index``, columns ``columns``),
    after selecting rows whose columns equal ``where`` (e.g. ``law="seed"``).

    Parameters
    ----------
    df : pandas.DataFrame
        A :func:`sweep` table.
    index, columns : str
        The parameter columns giving the table's rows and columns (e.g. ``"lookahead"`` [m],
        ``"waypoint_tolerance"`` [m]).
    values : str
        The metric column in the cells (the first value of each cell).
    **where
        Column name -> value the selected rows must equal, e.g. ``scenario="simple"``; a
        name that is not a column of ``df`` raises ParameterError.

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ParameterError
        A ``where`` name that is not a column, or no row matches.

    >>> import pandas as pd
    >>> df = pd.DataFrame({"law": ["seed", "seed", "textbook"], "lookahead": [0.2, 0.2, 0.2],
    ...                    "waypoint_tolerance": [0.05, 0.1, 0.05], "rms": [1.0, 2.0, 3.0]})
    >>> pivot(df, "lookahead", "waypoint_tolerance", "rms", law="seed").to_numpy().tolist()
    [[1.0, 2.0]]
    """
    from .errors import check_keywords

    check_keywords(where, [str(c) for c in df.columns], "pivot")
    sel = df
    for name, value in where.items():
        sel = sel[sel[name] == value]
    require(len(sel) > 0, f"no rows match {where}", ParameterError)
    return sel.pivot_table(index=index, columns=columns, values=values, aggfunc="first")


__all__ = ["sweep", "InlineExecutor", "SweepCacheWarning", "run_key", "run_one", "best_rows",
           "pivot"]

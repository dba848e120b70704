"""Parameter sweeps: a grid of parameters × scenarios, run on any Executor, cached on disk.

:func:`sweep` turns the seed's by-eye tuning of L, ``tolerancia_wp_replan`` and
``escala_npoints`` (section 5.10) into measurements: one simulated mission per grid point and
scenario, one row per run in a tidy DataFrame. Runs go through any
:class:`concurrent.futures.Executor` (one process pool per Python process by default, a
dask.distributed ``Client.get_executor()`` unchanged), submitted in batches, and each finished
batch is written at once to an on-disk cache, so an interrupted sweep resumes where it stopped.
The same engine (:func:`compute`) and a study-level cache (:func:`cached_study`) make the
lessons' studies computed once and then read back, by every process and every Run All; every
key holds the full parameters and a digest of ppbook's source, so a cache cannot go stale.

>>> import ppbook as pp
>>> df = pp.sweep({"lookahead": [0.2, 0.35]}, progress=False)
>>> df[["scenario", "lookahead", "reached_goal"]].values.tolist()
[['l_path', 0.2, True], ['l_path', 0.35, True]]
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import dataclasses
import functools
import hashlib
import itertools
import json
import os
import warnings
from pathlib import Path

from .errors import ParameterError, require

#: version of the cache files' layout (a change invalidates old files)
CACHE_FORMAT = 3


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


def callable_identity(fn) -> str:
    """A stable identity of a user function (a controller given as a grid value): its module,
    qualified name and a digest of its source, so an edited function gets a new cache key.

    Parameters
    ----------
    fn : callable
        A module-level function (picklable, so it reaches the worker processes).

    Returns
    -------
    str
    """
    import inspect

    name = f"{getattr(fn, '__module__', '?')}.{getattr(fn, '__qualname__', type(fn).__name__)}"
    try:
        source = inspect.getsource(fn)
    except (OSError, TypeError):       # no source (a builtin, a C extension): its name alone
        source = ""
    return f"{name}:{hashlib.sha256(source.encode()).hexdigest()[:16]}"


def _split_controller(params: dict):
    """``params`` without a callable ``controller``, and that function's identity (or None)."""
    fn = params.get("controller")
    if not callable(fn):
        return params, None
    return {k: v for k, v in params.items() if k != "controller"}, callable_identity(fn)


@functools.lru_cache(maxsize=4096)
def _pair_text(name: str, value: str) -> str:
    """The JSON text of ``[name, value]`` (a sweep repeats each grid value many times)."""
    return json.dumps([name, value])


def _scenario_base(scenario) -> tuple:
    """A scenario's identity (:meth:`ppbook.Scenario.key`) and its effective flat parameters
    before a run's overrides, each as the JSON text of ``[name, repr(value)]`` (the pieces of
    :func:`run_key`'s text), as ``(key, {name: text})``: computed once per sweep."""
    from .errors import PPBookError

    try:
        flat = {k: repr(v) for k, v in scenario.parameters().flat().items()}
    except PPBookError:            # its runs will fail with this error (failed runs are not cached)
        flat = {"refused": repr(sorted(dict(scenario.params).items()))}
    return scenario.key(), {k: _pair_text(k, v) for k, v in flat.items()}


def run_key(scenario, params: dict, *, base=None) -> str:
    """The cache key of one run: the scenario (its map by content), the run's full effective
    parameters and a digest of ppbook's own source (hex digest).

    A changed default, an edited map image or changed code therefore gives a new key; the
    old cache files are simply not used. The effective parameters are the scenario's (every
    field of its :class:`ppbook.config.Params`, defaults included) updated by ``params`` under
    their ppbook names. A user controller (a function given as ``controller``) enters by its
    qualified name and source (:func:`callable_identity`).

    Parameters
    ----------
    scenario : Scenario
        The run's scenario (its :meth:`ppbook.Scenario.key` enters the key).
    params : dict
        The run's parameters (name -> value), as :func:`sweep` passes them.
    base : tuple, optional
        The scenario's identity and parameters, when a sweep has them already (internal).

    Returns
    -------
    str
        32 hex digits; the name of the run's cache file.
    """
    from .config import _translate
    from .errors import PPBookError

    params, user_controller = _split_controller(params)
    scenario_key, pairs = base if base is not None else _scenario_base(scenario)
    try:
        given = _translate(params)
    except PPBookError:            # contradictory names: the run fails, the key stays stable
        given = {f"raw:{k}": v for k, v in params.items()}
    if given:
        pairs = {**pairs, **{k: _pair_text(k, repr(v)) for k, v in given.items()}}
    # json.dumps({"scenario": scenario_key, "params": sorted((name, repr(value)), ...),
    # "controller": user_controller, "source": ..., "format": CACHE_FORMAT}, sort_keys=True),
    # assembled from the pairs the scenario's base encoded once
    text = (f'{{"controller": {json.dumps(user_controller)}, "format": {json.dumps(CACHE_FORMAT)}, '
            f'"params": [{", ".join(pairs[k] for k in sorted(pairs))}], '
            f'"scenario": {json.dumps(scenario_key)}, "source": {json.dumps(source_digest())}}}')
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _checksum(result) -> str:
    return hashlib.sha256(json.dumps(result, sort_keys=True).encode()).hexdigest()


def _read_cache(path: Path, key: str):
    """The result in a single-run file, None when absent; raises ValueError naming the damage."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    except UnicodeDecodeError as exc:
        raise ValueError(f"not valid JSON ({exc})") from exc
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not valid JSON ({exc})") from exc
    if not isinstance(doc, dict) or not {"key", "result", "checksum"} <= set(doc):
        raise ValueError("fields missing")
    if doc["key"] != key:
        raise ValueError("it belongs to another run")
    if doc["checksum"] != _checksum(doc["result"]):
        raise ValueError("checksum mismatch")
    return doc["result"]


def _write_cache(path: Path, key: str, label: dict, result) -> None:
    """Write one run as a single-run file ``<key>.json`` (atomically)."""
    from . import __version__
    from .files import atomic_write

    doc = {"format": CACHE_FORMAT, "key": key, "version": __version__, **label,
           "result": result, "checksum": _checksum(result)}
    text = json.dumps(doc)   # keys in the metrics' own order (the table's columns)
    atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def _batch_header(keys) -> bytes:
    from . import __version__

    return json.dumps({"layout": BATCH_LAYOUT, "version": __version__,
                       "keys": list(keys)}).encode()


def _header_keys(line: bytes):
    """The keys a batch file's header line lists; None when it is unreadable, ``()`` for a file
    of another layout (another release's: left alone)."""
    try:
        header = json.loads(line)
        if header["layout"] != BATCH_LAYOUT:
            return ()
        keys = header["keys"]
    except (ValueError, KeyError, TypeError):
        return None
    return keys if isinstance(keys, list) and all(isinstance(k, str) for k in keys) else None


def _write_batch(path: Path, records) -> None:
    """Write finished runs ``(key, label, result)`` as one batch file (atomically): a header line
    listing their keys, then a line per run, ``<sha256 of the document> <JSON document>``."""
    from .files import atomic_write

    lines = [_batch_header(key for key, _, _ in records)]
    for key, label, result in records:
        doc = json.dumps({"key": key, **label, "result": result}).encode()
        lines.append(hashlib.sha256(doc).hexdigest().encode() + b" " + doc)
    data = b"\n".join(lines) + b"\n"
    atomic_write(path, lambda tmp: tmp.write_bytes(data))


def _read_batch(path: Path):
    """A batch file as ``(keys its header lists or None if unreadable, {key: (result, line)},
    number of damaged lines)``; None when absent."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return None
    head, _, body = data.partition(b"\n")
    runs, damaged = {}, 0
    for line in body.split(b"\n"):
        if not line:
            continue
        digest, _, doc = line.partition(b" ")
        try:
            if hashlib.sha256(doc).hexdigest().encode() != digest:
                raise ValueError("checksum mismatch")
            record = json.loads(doc)
            runs[record["key"]] = (record["result"], line)
        except (ValueError, KeyError, TypeError):
            damaged += 1
    return _header_keys(head), runs, damaged


#: how a batch file's name ends (a single-run file is ``<key>.json``)
BATCH_SUFFIX = ".runs.jsonl"
#: version of the batch files' layout
BATCH_LAYOUT = 1
_HEADERS: dict = {}        # batch file path -> ((mtime, size, inode), the keys its header lists)


class _RunFiles:
    """The finished runs in a cache folder: single-run files ``<key>.json`` (a run computed on
    its own, and every run of the releases before batch files) and batch files
    ``<digest>.runs.jsonl`` (a batch of runs computed together; :func:`_write_batch`)."""

    def __init__(self, folder):
        self.folder = Path(folder)

    def write(self, records) -> None:
        """Write finished runs ``(key, label, result)``: one as a single-run file, more as a
        batch file named after their keys."""
        if len(records) == 1:
            _write_cache(self.folder / f"{records[0][0]}.json", *records[0])
            return
        digest = hashlib.sha256("".join(key for key, _, _ in records).encode()).hexdigest()
        _write_batch(self.folder / f"{digest[:32]}{BATCH_SUFFIX}", records)

    def _listing(self):
        """(keys that have a single-run file, {key: its batch file}, batch files whose header
        is unreadable); the headers are read once per file version (memoised)."""
        singles, batched, unindexed = set(), {}, []
        try:
            with os.scandir(self.folder) as entries:
                entries = list(entries)
        except (FileNotFoundError, NotADirectoryError):
            return singles, batched, unindexed
        for entry in entries:
            name = entry.name
            if name.startswith(".") and name.endswith(".tmp"):
                self._forget_if_stale(entry)
            elif name.endswith(".json") and len(name) == 37:
                singles.add(name[:-5])
            elif name.endswith(BATCH_SUFFIX) and not name.startswith("."):
                keys, path = self._header(entry), Path(entry.path)
                if keys is None:
                    unindexed.append(path)
                for key in keys or ():
                    batched.setdefault(key, path)
        return singles, batched, unindexed

    @staticmethod
    def _forget_if_stale(entry, age=86400.0) -> None:
        """Remove a temporary file a killed writer left (older than ``age`` [s]; a live
        :func:`ppbook.files.atomic_write` renames its own within moments)."""
        import time

        with contextlib.suppress(OSError):
            if time.time() - entry.stat().st_mtime > age:
                os.unlink(entry.path)

    @staticmethod
    def _header(entry):
        try:
            stat = entry.stat()
            version = (stat.st_mtime_ns, stat.st_size, stat.st_ino)
            known = _HEADERS.get(entry.path)
            if known is not None and known[0] == version:
                return known[1]
            with open(entry.path, "rb") as handle:
                keys = _header_keys(handle.readline())
        except FileNotFoundError:          # removed meanwhile (repaired by another process)
            return []
        _HEADERS[entry.path] = (version, keys)
        return keys

    def read(self, keys):
        """The cached results of ``keys`` as ``({key: result}, damage)``, ``damage`` a list of
        ``(file, what is wrong, the keys among ``keys`` it lost)``. A damaged batch file is
        rewritten with its intact runs, a damaged single-run file removed (both recomputed)."""
        singles, batched, unindexed = self._listing()
        found, damage, files = {}, [], {}
        for key in keys:
            if key in batched:
                files.setdefault(batched[key], []).append(key)
        for path in [*files, *unindexed]:
            parsed = _read_batch(path)
            if parsed is None:
                continue
            header, runs, bad = parsed
            held = files.get(path, keys)          # a file without its header: any key
            found.update((key, runs[key][0]) for key in held if key in runs)
            lost = [key for key in header or () if key not in runs]
            if header is None:
                what = f"its header is unreadable; {len(runs)} intact runs kept"
            elif lost:
                what = f"{len(lost)} of its {len(header)} runs are unreadable"
            elif bad:
                what = f"{bad} damaged lines"
            else:
                continue
            damage.append((path, what, [key for key in files.get(path, ()) if key not in runs]))
            self._repair(path, runs)
        for key in keys:
            if key not in found and key in singles:
                path = self.folder / f"{key}.json"
                try:
                    result = _read_cache(path, key)
                except ValueError as exc:
                    damage.append((path, str(exc), [key]))
                    with contextlib.suppress(OSError):
                        path.unlink()
                    continue
                if result is not None:
                    found[key] = result
        return found, damage

    @staticmethod
    def _repair(path: Path, runs: dict) -> None:
        """Rewrite a damaged batch file with its intact runs (atomically); remove it if none."""
        from .files import atomic_write

        data = b"\n".join([_batch_header(runs), *(line for _, line in runs.values())]) + b"\n"
        with contextlib.suppress(OSError):     # a read-only cache: reported again next time
            if runs:
                atomic_write(path, lambda tmp: tmp.write_bytes(data))
            else:
                path.unlink()


def default_cache_dir() -> Path:
    """The default folder of the sweep and study caches: ``$PPBOOK_CACHE`` or
    ``~/.cache/ppbook/sweeps`` (so a second Run All of a notebook reuses finished runs);
    ``PPBOOK_CACHE=off`` gives None (no cache).

    Returns
    -------
    pathlib.Path or None
    """
    root = os.environ.get("PPBOOK_CACHE", "").strip()
    if root.lower() == "off":
        return None
    return Path(root) if root else Path.home() / ".cache" / "ppbook" / "sweeps"


@contextlib.contextmanager
def cache_lock(cache: Path, name: str):
    """Hold an exclusive lock on ``cache/.locks/<name>.lock`` (POSIX ``flock``; no lock where
    it is unavailable): two processes (pytest-xdist workers, notebook kernels) that would
    compute the same runs take turns, and the second reads the first's results.

    Parameters
    ----------
    cache : pathlib.Path
        The cache folder.
    name : str
        The lock's name (a digest of what is computed under it).
    """
    try:
        import fcntl
    except ImportError:            # Windows: duplicates are possible, the writes stay atomic
        yield
        return
    folder = Path(cache) / ".locks"
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / f"{name}.lock", "a+b") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


_POOL: dict = {}


def shared_pool(workers: int | None = None) -> cf.ProcessPoolExecutor:
    """One process pool per Python process, reused by every :func:`sweep` and study that does
    not bring its own executor (it is shut down at exit).

    Starting a pool is what costs: each new worker imports the simulator and loads its compiled
    kernels (about 1-2 s of CPU each, less for the modules a forked worker inherits from the
    calling process), so later sweeps in the same process start at once.

    Parameters
    ----------
    workers : int, optional
        Worker processes. Default: the running pool, whatever its size, else every core. A
        number different from the running pool's starts a new pool.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
    """
    import atexit

    pool = _POOL.get("pool")
    usable = (pool is not None and _POOL.get("pid") == os.getpid()
              and not getattr(pool, "_broken", False))
    if workers is None and usable:
        return pool
    workers = int(workers or os.cpu_count() or 1)
    require(workers >= 1, f"workers must be at least 1, got {workers}")
    if not usable or _POOL.get("workers") != workers:
        if pool is not None and _POOL.get("pid") == os.getpid():
            pool.shutdown(wait=False, cancel_futures=True)
        pool = cf.ProcessPoolExecutor(max_workers=workers)
        if not _POOL:
            atexit.register(_shutdown_pool)
        _POOL.update(pool=pool, workers=workers, pid=os.getpid())
    return pool


def _shutdown_pool() -> None:
    pool = _POOL.pop("pool", None)
    if pool is not None and _POOL.get("pid") == os.getpid():
        pool.shutdown(wait=True, cancel_futures=True)


def _workers_of(executor) -> int:
    return int(getattr(executor, "_max_workers", 0) or os.cpu_count() or 1)


def _call(fn, args):
    """Run one task in a worker (looked up by name, so a patched module function is used)."""
    fn = globals()[fn] if isinstance(fn, str) else fn
    return fn(*args)


def _call_batch(fn, batch):
    """Run a batch of tasks in one worker: one submission and one reply for many runs."""
    return [_call(fn, args) for args in batch]


def _batches(todo: list, executor) -> list:
    """``todo`` in chunks, in order: one task each in the calling process (each result is cached
    at once); else chunks of about a quarter of each worker's share, at most 64 tasks, and
    shrinking towards the end (each the remaining tasks over the workers, at least half of
    the full chunk), so that the workers finish together although runs differ in length."""
    if isinstance(executor, InlineExecutor):
        return [[i] for i in todo]
    workers = _workers_of(executor)
    size = max(1, min(64, -(-len(todo) // (4 * workers))))
    least = max(1, size // 2)
    out, start = [], 0
    while start < len(todo):
        step = max(least, min(size, -(-(len(todo) - start) // workers)))
        out.append(todo[start:start + step])
        start += step
    return out


def compute(fn, tasks, *, cache_dir=None, executor=None, progress=False, desc="runs",
            failed=None, on_error=None, warn_label=None):
    """Evaluate ``fn(*args)`` for each task, in batches on an executor, with the on-disk cache.

    The engine behind :func:`sweep` and the lessons' studies: each task is ``(args, key,
    label)``; a result already in ``cache_dir`` (a single-run file ``<key>.json`` or a batch
    file, :class:`_RunFiles`) is read back (a damaged file is reported with
    :class:`SweepCacheWarning`, repaired and its lost runs recomputed); the others run on
    ``executor`` (default: :func:`shared_pool` when more than one is to be computed, else the
    calling process), batched so that a thousand short runs cost a few submissions, and each
    batch's results are written atomically as one file as it arrives (an interrupted
    computation resumes, losing only the batches in flight). Two processes computing the same
    tasks take turns (:func:`cache_lock`).

    Parameters
    ----------
    fn : callable or str
        A picklable module-level function returning JSON-able results (a name: the function of
        this module, looked up in the worker).
    tasks : list of (tuple, str, dict)
        Arguments, cache key and a label stored beside the result (JSON-able).
    cache_dir : path, optional
        The cache folder; None: no cache.
    executor : concurrent.futures.Executor, optional
        Where the tasks run; one you pass is not shut down.
    progress : bool
        A tqdm progress bar.
    desc : str
        The progress bar's title.
    failed : callable, optional
        ``failed(result)`` is true for a result not to cache (counted as failed).
    on_error : callable, optional
        ``on_error(exception)``: the result of a task whose executor raised an Exception
        (default: the exception propagates).
    warn_label : callable, optional
        ``warn_label(label)``: the text naming a task in a damaged-file warning.

    Returns
    -------
    results : list
        One result per task, in order.
    counts : dict
        ``computed``, ``cached``, ``recomputed`` (runs lost from damaged cache files) and
        ``failed``.
    """
    cache = _RunFiles(cache_dir) if cache_dir is not None else None
    results: list = [None] * len(tasks)
    counts = {"computed": 0, "cached": 0, "recomputed": 0, "failed": 0}
    reported, lost, served = set(), set(), set()

    def lookup(indices):
        if cache is None:
            return list(indices)
        found, damage = cache.read(list(dict.fromkeys(tasks[i][1] for i in indices)))
        for path, what, keys in damage:
            if (path, what) in reported:
                continue
            reported.add((path, what))
            keys = set(keys)
            names = [warn_label(tasks[i][2]) if warn_label else str(tasks[i][2])
                     for i in indices if tasks[i][1] in keys]
            runs = (f"recomputing run {names[0]}" if len(names) == 1 else
                    f"recomputing {len(names)} runs: {'; '.join(names[:3])}"
                    f"{'; ...' if len(names) > 3 else ''}" if names else
                    "the runs it lost are computed again")
            warnings.warn(f"sweep cache file {path} is damaged ({what}); {runs}",
                          SweepCacheWarning, stacklevel=3)
            lost.update(keys)
        missing = []
        for i in indices:
            key = tasks[i][1]
            if key in found:
                results[i] = found[key]
                served.add(i)
            else:
                missing.append(i)
        return missing

    todo = lookup(range(len(tasks)))
    if todo:
        # the lock is named after every task, not the missing ones: a process that finds some
        # runs already written by another still waits for that other's lock
        lock = (cache_lock(cache.folder, hashlib.sha256("".join(task[1] for task in tasks)
                                                        .encode()).hexdigest()[:24])
                if cache is not None else contextlib.nullcontext())
        with lock:
            if cache is not None:         # another process may have computed them meanwhile
                todo = lookup(todo)
            if todo:
                _run_batches(fn, tasks, todo, results, counts, cache, executor, progress, desc,
                             failed, on_error)
    counts["cached"] = len(served)
    counts["recomputed"] = sum(i not in served and tasks[i][1] in lost for i in range(len(tasks)))
    return results, counts


def _run_batches(fn, tasks, todo, results, counts, cache, executor, progress, desc,
                 failed, on_error):
    from tqdm.auto import tqdm

    if executor is None:
        executor = shared_pool() if len(todo) > 1 else InlineExecutor()
    bar = tqdm(total=len(tasks), initial=len(tasks) - len(todo), disable=not progress, desc=desc,
               unit="run")
    futures = {}

    def collect(future):
        batch = futures.pop(future)
        try:
            out = future.result()
        except Exception as exc:  # noqa: BLE001 - the executor failed these runs: report them
            if on_error is None:
                raise
            out = [on_error(exc)] * len(batch)
        finished = []
        for i, result in zip(batch, out):
            results[i] = result
            if failed is not None and failed(result):
                counts["failed"] += 1
            else:
                counts["computed"] += 1
                finished.append((tasks[i][1], tasks[i][2], result))
        if cache is not None and finished:
            cache.write(finished)
        bar.update(len(batch))

    try:
        for batch in _batches(todo, executor):
            future = executor.submit(_call_batch, fn, [tasks[i][0] for i in batch])
            futures[future] = batch
            if future.done():          # an inline executor: collect (and cache) at once
                collect(future)
        for future in cf.as_completed(list(futures)):
            collect(future)
    finally:
        bar.close()
        for future in list(futures):
            future.cancel()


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


def _failed(result) -> bool:
    return result["error"] is not None


def _error_result(exc) -> dict:
    return {"metrics": None, "error": f"{type(exc).__name__}: {exc}"}


def sweep(grid, scenarios=None, *, executor=None, cache_dir=None, progress=True):
    """Run every combination of ``grid`` on every scenario; one row per run (seed section 5.10).

    Parameters
    ----------
    grid : dict
        Parameter name (ppbook's or the seed's, e.g. ``lookahead`` or ``L``) -> list of values;
        the full product is run. A scalar is a one-value list.
        ``controller`` may list picklable module-level functions (``controller=fn`` of
        :func:`ppbook.simulate`); they enter the cache key by name and source.
    scenarios : None, str, Scenario or list of them
        Named (:func:`ppbook.list_scenarios`) or built scenarios; None: the L path.
    executor : concurrent.futures.Executor, optional
        Where runs execute: any Executor, e.g. ``ProcessPoolExecutor(4)`` or a dask.distributed
        ``Client.get_executor()``. Default: one process pool over all cores, started once per
        Python process and reused by later sweeps (:func:`shared_pool`), when more than one run
        is to be computed, else the calling process. An executor you pass is not shut down.
        Runs are submitted in batches (about four per worker).
    cache_dir : path, optional
        Folder of the on-disk cache: one file per finished batch (a run computed on its own:
        ``<key>.json``), each run keyed by the scenario (its map by content), the run's full
        effective parameters and a digest of ppbook's source (:func:`run_key`), written
        atomically as each batch finishes. Runs found there, from any sweep, are not
        recomputed; a damaged file is reported (:class:`SweepCacheWarning`) and repaired, its
        lost runs recomputed. Failed runs are not cached. Two processes running the same sweep
        on one folder take turns (:func:`cache_lock`). :func:`default_cache_dir` is the
        lessons'.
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

    grid = _check_grid(grid)
    scenarios = _scenarios(scenarios)
    names = list(grid)
    combos = [dict(zip(names, values)) for values in itertools.product(*grid.values())]
    runs = [(s, p) for s in scenarios for p in combos]
    bases = {s.name: _scenario_base(s) for s in scenarios}
    tasks = [((s, p), run_key(s, p, base=bases[s.name]), {"scenario": s.name,
                                      "params": {k: repr(v) for k, v in p.items()}})
             for s, p in runs]
    results, counts = compute("run_one", tasks, cache_dir=cache_dir, executor=executor,
                              progress=progress, desc="sweep", failed=_failed,
                              on_error=_error_result,
                              warn_label=lambda label: f"{label['scenario']} {label['params']}")

    rows = []
    for (scenario, params), result in zip(runs, results):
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


# ------------------------------------------------------------------------------ study cache


def _identity(value) -> str:
    """A stable text identity of a study's argument; TypeError for one without (not cached)."""
    import numpy as np

    if value is None or isinstance(value, (bool, int, float, str)):
        return repr(value)
    if isinstance(value, np.generic):
        return repr(value.item())
    if isinstance(value, (tuple, list)):
        return f"{type(value).__name__}({','.join(_identity(v) for v in value)})"
    if isinstance(value, dict):
        return "dict(" + ",".join(f"{_identity(k)}:{_identity(v)}"
                                  for k, v in sorted(value.items(), key=lambda kv: repr(kv[0]))) + ")"
    if isinstance(value, np.ndarray) and value.dtype.kind in "biuf":
        data = np.ascontiguousarray(value)
        return f"array({data.dtype.str},{data.shape},{hashlib.sha256(data.tobytes()).hexdigest()})"
    if type(value).__name__ == "GridMap" and hasattr(value, "occupancy"):
        return (f"gridmap({_identity(value.occupancy)},{value.resolution!r},"
                f"{_identity(tuple(value.origin))},{value.name!r})")
    if hasattr(value, "key") and type(value).__name__ == "Scenario":
        return f"scenario({value.key()})"
    if callable(value) and hasattr(value, "__qualname__"):
        return f"function({callable_identity(value)})"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return f"{type(value).__qualname__}(" + ",".join(
            f"{f.name}={_identity(getattr(value, f.name))}" for f in dataclasses.fields(value)) + ")"
    raise TypeError(f"no stable identity for a {type(value).__name__}")


@functools.lru_cache(maxsize=1)
def _maps_digest() -> str:
    """Digest of the built-in maps (names and bytes), so an edited map image is a new key."""
    from .errors import PPBookError
    from .maps import maps_dir

    try:
        folder = maps_dir()
    except PPBookError:
        return "none"
    h = hashlib.sha256()
    for path in sorted(folder.iterdir()):
        if path.is_file():
            h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def study_key(fn, args=(), kwargs=None) -> str:
    """The study cache's key of ``fn(*args, **kwargs)``: the function's qualified name, every
    argument (defaults applied) by value, the built-in maps by content and
    :func:`source_digest` (32 hex digits).

    Parameters
    ----------
    fn : callable
        The study function.
    args : tuple
        Its positional arguments: numbers, strings, None, tuples, lists, dicts, numeric
        arrays, GridMaps, Scenarios, functions or dataclasses of them.
    kwargs : dict, optional
        Its keyword arguments (the same kinds).

    Returns
    -------
    str

    Raises
    ------
    TypeError
        An argument has no stable identity (the study is then computed, not cached).
    """
    import inspect

    bound = inspect.signature(fn).bind(*args, **(kwargs or {}))
    bound.apply_defaults()
    text = json.dumps({"study": f"{fn.__module__}.{fn.__qualname__}",
                       "arguments": [(k, _identity(v)) for k, v in bound.arguments.items()],
                       "maps": _maps_digest(), "source": source_digest(),
                       "format": CACHE_FORMAT})
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _read_study(path: Path, key: str):
    """``(True, value)`` from a study file, ``(False, None)`` when absent; ValueError if damaged."""
    import pickle

    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return False, None
    head, _, payload = data.partition(b"\n")
    if head != f"{key} {hashlib.sha256(payload).hexdigest()}".encode():
        raise ValueError("its key or checksum does not match")
    try:
        return True, pickle.loads(payload)
    except Exception as exc:  # noqa: BLE001 - an unreadable pickle (e.g. a removed class)
        raise ValueError(f"it cannot be read back ({type(exc).__name__}: {exc})") from exc


def _write_study(path: Path, key: str, value) -> None:
    """Pickle ``value`` to ``path`` atomically (a value that cannot be pickled is not cached)."""
    import pickle

    from .files import atomic_write

    try:
        payload = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, TypeError, AttributeError):
        return
    data = f"{key} {hashlib.sha256(payload).hexdigest()}\n".encode() + payload
    atomic_write(path, lambda tmp: tmp.write_bytes(data))


def cached_study(fn):
    """Decorate a lesson's study so that it is computed once and then read back, across
    processes (pytest-xdist workers, notebook kernels) and sessions (a second Run All).

    The result is pickled to ``<default_cache_dir()>/studies/<key>.pkl`` (atomically) under
    :func:`study_key`, so changed arguments, code or maps give a new key and an old file is
    never served; a damaged file is reported (:class:`SweepCacheWarning`) and recomputed; two
    processes asking for the same study take turns (:func:`cache_lock`), the second reading
    the first's result. A call whose arguments have no stable identity is simply computed.
    ``PPBOOK_CACHE=off`` turns the cache off.

    Parameters
    ----------
    fn : callable
        A study: a function of plain arguments whose result is picklable.

    Returns
    -------
    callable
        ``fn`` with the cache.
    """
    @functools.wraps(fn)
    def study(*args, **kwargs):
        root = default_cache_dir()
        try:
            key = study_key(fn, args, kwargs)
        except TypeError:
            key = None
        if root is None or key is None:
            return fn(*args, **kwargs)
        folder = root / "studies"
        path = folder / f"{key}.pkl"

        def read():
            try:
                return _read_study(path, key)
            except ValueError as exc:
                warnings.warn(f"study cache file {path} is damaged ({exc}); recomputing "
                              f"{fn.__qualname__}", SweepCacheWarning, stacklevel=3)
                return False, None

        found, value = read()
        if found:
            return value
        with cache_lock(folder, key):
            try:                   # another process may have written it meanwhile
                found, value = _read_study(path, key)
            except ValueError:
                found = False
            if not found:
                value = fn(*args, **kwargs)
                _write_study(path, key, value)
        return value

    study.uncached = fn
    return study


__all__ = ["sweep", "InlineExecutor", "SweepCacheWarning", "run_key", "run_one", "best_rows",
           "compute", "shared_pool", "cache_lock", "default_cache_dir", "callable_identity",
           "cached_study", "study_key",
           "pivot"]

"""Shared pytest set-up: a headless matplotlib backend, one study cache for the whole run, numba's
kernels compiled once before the workers start, the xdist schedule (longest first, a module's
shared fixture built once) and the optional ../shared/realdata."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

REPO = Path(__file__).resolve().parents[1]


def pytest_configure(config):
    """One sweep and study cache (``PPBOOK_CACHE``) for every xdist worker and the notebook
    kernels they start: pytest's cache folder, so each study is computed once per code version
    (the keys hold ppbook's source digest) and read back by every other test. A
    ``PPBOOK_CACHE`` already set is kept; the cache's own tests use their tmp folders."""
    cache = getattr(config, "cache", None)
    if cache is not None and not os.environ.get("PPBOOK_CACHE"):
        os.environ["PPBOOK_CACHE"] = str(cache.mkdir("ppbook-studies"))
    _compile_kernels_once(config)


def _kernels_are_cold() -> bool:
    """True when numba's on-disk cache lacks one of ppbook's kernels (:func:`ppbook.kernels.any_cold`)."""
    try:
        from ppbook.kernels import any_cold

        return any_cold()
    except ImportError:
        return False


def _compile_kernels_once(config) -> None:
    """On a cold numba cache (a fresh clone, an edited kernel), compile every kernel once with
    ``ppbook warmup`` before the xdist workers start: otherwise each worker, and each process
    pool a study starts, compiles them again (some 25 s of CPU each). Only in the controller, for
    a run over a folder (the whole suite, the core tests), not for one test file."""
    if (hasattr(config, "workerinput") or config.option.collectonly
            or not any(_is_folder(config, a) for a in config.args) or not _kernels_are_cold()):
        return
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "ppbook", "warmup", "--quiet"],
                          capture_output=True, text=True)
    seconds = time.perf_counter() - start
    config.stash[_WARMUP] = (f"ppbook: numba's cold cache filled once by `ppbook warmup` before the "
                             f"tests ({seconds:.0f} s)" if done.returncode == 0 else
                             f"ppbook: `ppbook warmup` failed before the tests (each process "
                             f"compiles instead): {(done.stderr.strip().splitlines() or ['no output'])[-1]}")


_WARMUP = pytest.StashKey[str]()


def _is_folder(config, arg) -> bool:
    """True when the command-line (or ``testpaths``) argument ``arg`` names a folder."""
    path = Path(str(arg).split("::")[0])
    return any((base / path).is_dir() for base in (config.invocation_params.dir, config.rootpath))


def pytest_report_header(config):
    """The compile-once line, when the kernels were compiled before the tests."""
    return config.stash.get(_WARMUP, None)


@pytest.hookimpl(hookwrapper=True)
def pytest_collection(session):
    """Let pytest cache its assertion-rewritten test modules (``tests/__pycache__``) while it
    collects, even where ``PYTHONDONTWRITEBYTECODE`` is set (this machine, CI machines): without
    it every worker rewrites all ~10,000 lines of tests again, a third of its collection time.
    Python's own bytecode writing is as the environment asks again once collection ends."""
    import sys

    before = sys.dont_write_bytecode
    sys.dont_write_bytecode = False
    try:
        yield
    finally:
        sys.dont_write_bytecode = before


#: the longest units of the core tests, longest first (numba compiling every kernel in a fresh
#: process; the module fixtures that plan on the MovingAI maps or compute a notebook's studies):
#: started first, so they run beside the short tests instead of at the end
LONG_FIRST = ("tests/test_cli.py::test_warmup_fills_a_cold_cache_and_the_note_shows_only_then",
              "tests/test_realdata_planning.py", "tests/test_lessons_n08.py",
              "tests/test_lessons_n06.py", "tests/test_lessons_n03.py", "tests/test_lessons_n04.py")


def _has_module_fixture(item) -> bool:
    """True when ``item`` uses a module-scoped fixture of its own module (a study, many plans)."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None or getattr(item, "module", None) is None:
        return False
    return any(d.scope == "module" and d.baseid and item.nodeid.startswith(d.baseid + "::")
               for defs in info.name2fixturedefs.values() for d in defs)


def _rank(item) -> tuple:
    """Scheduling rank (smaller first): the browser group, the notebooks, :data:`LONG_FIRST`
    (a module's fixture users before its other tests), the other modules' fixture users, then
    the rest (in collection order within a rank)."""
    if item.get_closest_marker("browser"):
        return (0,)
    if item.get_closest_marker("notebook"):
        return (1,)
    long = [i for i, prefix in enumerate(LONG_FIRST)
            if item.nodeid == prefix or item.nodeid.startswith(prefix + "::")]
    shared = 0 if _has_module_fixture(item) else 1
    if long:
        return (2, long[0], shared)
    return (3 + shared,)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Schedule for pytest-xdist (``--dist loadgroup --no-loadscope-reorder``): a test that uses
    a module-scoped fixture of its module joins that module's group, so one worker builds the
    fixture once instead of every worker building it; the work is then ordered longest first
    (:func:`_rank`), so no long unit is left to the end of the run. Every test still runs."""
    for item in items:
        if _has_module_fixture(item) and not item.get_closest_marker("xdist_group"):
            item.add_marker(pytest.mark.xdist_group(Path(item.nodeid.split("::")[0]).stem))
    items.sort(key=_rank)          # stable: the collection order within a rank


def _realdata_dir() -> Path | None:
    """``$PPBOOK_SHARED/realdata`` or ``<repo>/../shared/realdata``, when present."""
    root = os.environ.get("PPBOOK_SHARED")
    path = Path(root) / "realdata" if root else REPO.parent / "shared" / "realdata"
    return path if path.is_dir() else None


@pytest.fixture(scope="session")
def realdata() -> Path:
    """The third-party maps and benchmarks; the test is skipped when ../shared is absent."""
    path = _realdata_dir()
    if path is None:
        pytest.skip("../shared/realdata is not present (third-party data is not part of the repo)")
    return path


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")

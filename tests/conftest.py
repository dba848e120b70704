"""Shared pytest set-up: a headless matplotlib backend, one study cache for the whole run and
the optional ../shared/realdata."""

from __future__ import annotations

import os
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

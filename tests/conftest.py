"""Shared pytest set-up: a headless matplotlib backend and the optional ../shared/realdata."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

REPO = Path(__file__).resolve().parents[1]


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

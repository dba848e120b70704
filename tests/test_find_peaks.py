"""Notebook 08's peak finder (``n08.find_peaks``) returns what ``scipy.signal.find_peaks``
returns with a height and a distance: plateaus, ties, ends, and the yaw-rate signal of a run."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.mark.parametrize("seed", range(6))
def test_find_peaks_is_scipys(seed):
    from scipy.signal import find_peaks as scipys

    from ppbook.lessons.n08_map_experiments import find_peaks

    rng = np.random.default_rng(seed)
    for _ in range(150):
        n = int(rng.integers(0, 80))
        levels = int(rng.integers(1, 6))           # few levels: plateaus and equal peaks
        x = rng.integers(0, levels, n).astype(float) if seed % 2 else rng.normal(size=n)
        height = float(rng.uniform(-1, levels)) if n else 0.0
        distance = int(rng.integers(1, 12))
        expected, _ = scipys(x, height=height, distance=distance)
        assert np.array_equal(find_peaks(x, height=height, distance=distance), expected), \
            (x.tolist(), height, distance)


def test_find_peaks_on_a_runs_yaw_rate():
    """A smooth |w| with a few hundred samples, as notebook 08 reads it."""
    from scipy.signal import find_peaks as scipys

    from ppbook.lessons.n08_map_experiments import find_peaks

    t = np.linspace(0, 30, 3001)
    w = np.abs(np.sin(t) * np.exp(-t / 20) + 0.3 * np.sin(3.1 * t)).round(4)
    for distance in (1, 10, 100):
        expected, _ = scipys(w, height=0.5 * w.max(), distance=distance)
        assert np.array_equal(find_peaks(w, height=0.5 * w.max(), distance=distance), expected)

"""Notebook 06's exercise: counting ω sign reversals, the oscillation a tuning must weigh
(seed sections 5.5 and 5.10: "oscilaciones")."""

from __future__ import annotations

from ._grader import Exercise, Mistake


def sign_reversals(w, threshold=0.01):
    """How often the commanded ω [rad/s] changes sign, skipping samples with |ω| < ``threshold``
    (a zero is no turn either way, so it neither starts nor ends a reversal).

    Parameters
    ----------
    w : sequence of float
        ω commands in time order [rad/s].
    threshold : float
        |ω| below which a sample counts as zero [rad/s].
    """
    signs = [1 if v > 0 else -1 for v in w if abs(v) >= threshold]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def _strategy():
    from hypothesis import strategies as st

    value = st.sampled_from([-0.8, -0.3, -0.02, -0.005, 0.0, 0.005, 0.02, 0.3, 0.8])
    return st.tuples(st.lists(value, max_size=30), st.just(0.01))


def _zeros_count(w, threshold=0.01):
    signs = [0 if abs(v) < threshold else (1 if v > 0 else -1) for v in w]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def _no_threshold(w, threshold=0.01):
    signs = [1 if v > 0 else -1 for v in w if v != 0]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def _every_change(w, threshold=0.01):
    return sum(1 for a, b in zip(w, w[1:]) if a != b)


EXERCISES = (Exercise(
    name="sign_reversals", notebook="06",
    title="ω sign reversals: the oscillation a good tuning keeps low",
    task="Write `sign_reversals(w, threshold=0.01)`: the number of sign changes of the ω "
         "commands, skipping samples with |ω| < threshold. Divided by the metres driven it is "
         "the oscillation rate notebook 06 ranks (L, tolerance) pairs by, beside the RMS error.",
    reference=sign_reversals,
    cases=(([0.5, -0.5, 0.0, -0.2, 0.3], 0.01), ([0.2, 0.005, 0.2], 0.01), ([], 0.01),
           ([0.3, -0.001, 0.3, -0.3], 0.01)),
    strategy=_strategy,
    mistakes=(
        Mistake("zeros_count", "A sample below the threshold is no turn: skip it; going "
                               "left → zero → left is no reversal.", _zeros_count),
        Mistake("no_threshold", "Tiny ω (noise, |ω| < threshold) must not count as a turn: skip "
                                "them.", _no_threshold),
        Mistake("every_change", "Count changes of SIGN, not every change of value.",
                _every_change),
    ),
),)

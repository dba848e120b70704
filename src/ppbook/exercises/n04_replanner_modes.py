"""Notebook 04's exercises: the seed's front window (``ordenar_vector_scan_frontal``) and its
widest opening (``encuentra_max``), sections 4.2.7 and 4.2.9."""

from __future__ import annotations

import functools
import math

import numpy as np

from ._grader import Exercise, Mistake, Trial

#: the real scenario the opening finder drives (seed 6.2.1: one box in alternative map 2's room)
OPENING_SCENARIO = "alt2_test1"
#: every scenario it drives: on the first a finder that breaks ties the other way goes round the
#: box's other side; on the second (seed 7.2: the default map's box) the lateral scan has a wide
#: and a narrow opening, so a finder that takes the narrow one leaves the reference's track
OPENING_SCENARIOS = (OPENING_SCENARIO, "default_obstacle")
#: the student's run passes when it reaches the goal and keeps within this distance [m] of the
#: reference run's track, its least clearance within it of the reference's
OPENING_PATH_TOLERANCE = 0.05


def front_window(half_width_deg, n=360):
    """Beam indices of the front window ±``half_width_deg`` [deg], ordered counter-clockwise so
    that the run across 0° is contiguous: for ±45° and 360 beams, 315..359 then 0..45.

    Parameters
    ----------
    half_width_deg : float
        Half-width of the window [deg] (the seed's ang_ini = 45, ang_fin = 315).
    n : int
        Beams per scan, 360/n degrees apart, beam 0 straight ahead, counter-clockwise.
    """
    k = int(math.floor(half_width_deg * n / 360.0 + 1e-9))
    return [(i + n) % n for i in range(-k, k + 1)]


def widest_opening(open_beams):
    """Index of the middle of the longest run of True in ``open_beams`` (the first run on a tie),
    or None when no beam is open. For an even run the lower middle: run 2..5 gives 3.

    Parameters
    ----------
    open_beams : sequence of bool
        Which beams of the window are open, in window order.
    """
    best_start, best_length, start = None, 0, None
    for i, is_open in enumerate(list(open_beams) + [False]):
        if is_open and start is None:
            start = i
        elif not is_open and start is not None:
            if i - start > best_length:
                best_start, best_length = start, i - start
            start = None
    if best_start is None:
        return None
    return best_start + (best_length - 1) // 2


def _narrowest(runs):
    return min(runs, key=lambda r: (r[1], r[0]))


def _finder_run(finder, scenario=OPENING_SCENARIO):
    """The opening finder's run of ``scenario`` (the modes replanner)."""
    from ..scenario import get_scenario

    return get_scenario(scenario).simulate(opening_finder=finder)


@functools.lru_cache(maxsize=None)
def _reference_run(scenario=OPENING_SCENARIO):
    return _finder_run(widest_opening, scenario)


def opening_in_simulation(finder) -> Trial:
    """``finder`` as the replanner's opening finder (``simulate(..., opening_finder=finder)``)
    on each of :data:`OPENING_SCENARIOS`, scored against the reference's run: it passes when on
    every one it reaches the goal, its track stays within :data:`OPENING_PATH_TOLERANCE` of the
    reference's, and its least clearance is no smaller than the reference's by more than that.

    Parameters
    ----------
    finder : callable
        ``finder(open_beams) -> index or None``, the student's ``widest_opening``.
    """
    pairs = [(_reference_run(name), _finder_run(finder, name)) for name in OPENING_SCENARIOS]
    scores = [_score(name, ref, run) for name, (ref, run) in zip(OPENING_SCENARIOS, pairs)]
    passed = all(ok for ok, _ in scores)
    return Trial(passed, "; ".join(text for _, text in scores) + ".", _runs_figure(pairs))


def _score(name, ref, run):
    """(agrees, one sentence): ``run`` against the reference's ``ref`` on scenario ``name``."""
    from scipy.spatial import cKDTree

    xy_ref, xy = (r.log[["x", "y"]].to_numpy() for r in (ref, run))
    off = float(cKDTree(xy_ref).query(xy)[0].max())
    mr, m = ref.metrics, run.metrics
    drop = float(mr["min_clearance"] - m["min_clearance"])
    passed = bool(m["reached_goal"]) and off <= OPENING_PATH_TOLERANCE and \
        drop <= OPENING_PATH_TOLERANCE
    return passed, (
        f"on {name} ({ {1: 'one box'}.get(len(run.obstacles), f'{len(run.obstacles)} boxes')} "
        f"on the path) your finder "
        f"{'reached the goal' if m['reached_goal'] else 'stopped: ' + str(m['stop_reason'])}"
        f" in {m['duration']:.1f} s, least clearance {m['min_clearance']:.2f} m, track up to "
        f"{off:.2f} m from the reference run's (goal in {mr['duration']:.1f} s, clearance "
        f"{mr['min_clearance']:.2f} m): {'agrees' if passed else 'differs'} (tolerance "
        f"{OPENING_PATH_TOLERANCE} m)")


def _runs_figure(pairs):
    """Each scenario's runs near its box: the reference's track and the student's."""
    import matplotlib.pyplot as plt

    from ..plots.maps import plot_gridmap
    from ..plots.replanner import draw_obstacles

    fig, axes = plt.subplots(1, len(pairs), figsize=(4.3 * len(pairs) + 1.6, 4.2),
                             layout="constrained", squeeze=False)
    for ax, (name, (ref, run)) in zip(axes[0], zip(OPENING_SCENARIOS, pairs)):
        plot_gridmap(ref.gridmap, ax=ax, title="")
        draw_obstacles(ax, ref.obstacles, label="box")
        ax.plot(ref.log["x"], ref.log["y"], "-", lw=3, alpha=0.5, label="reference finder")
        ax.plot(run.log["x"], run.log["y"], "--", label="your finder")
        xs = np.concatenate([ref.log["x"], run.log["x"]])
        ys = np.concatenate([ref.log["y"], run.log["y"]])
        cx, cy = np.array([ob.center for ob in ref.obstacles]).mean(axis=0)
        ax.set(xlim=(max(xs.min(), cx - 2.5) - 0.3, min(xs.max(), cx + 2.5) + 0.3),
               ylim=(max(ys.min(), cy - 2.5) - 0.3, min(ys.max(), cy + 2.5) + 0.3),
               aspect="equal", xlabel="x [m]", ylabel="y [m]", title=f"{name}: the box avoided")
    axes[0, -1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig


def _window_strategy():
    from hypothesis import strategies as st

    return st.tuples(st.integers(1, 179), st.sampled_from([360, 720, 180]))


def _runs_strategy():
    from hypothesis import strategies as st

    return st.lists(st.booleans(), min_size=1, max_size=40).map(lambda b: (b,))


def _runs(open_beams):
    """[(start, length)] of the runs of True."""
    b = np.concatenate([[0], np.asarray(open_beams, dtype=np.int8), [0]])
    edges = np.flatnonzero(np.diff(b))
    return list(zip(edges[::2].tolist(), (edges[1::2] - edges[::2]).tolist()))


def _opening_model(pick, middle, none=None):
    def model(open_beams):
        runs = _runs(open_beams)
        if not runs:
            return none
        start, length = pick(runs)
        return middle(start, length)
    return model


def _first_longest(runs):
    return max(runs, key=lambda r: (r[1], -r[0]))


def _last_longest(runs):
    return max(runs, key=lambda r: (r[1], r[0]))


def _lower_middle(s, n):
    return s + (n - 1) // 2


def _longest_closed(open_beams):
    return widest_opening([not b for b in open_beams])


EXERCISES = (
    Exercise(
        name="front_window", notebook="04",
        title="the seed's front window, reordered across 0° (ordenar_vector_scan_frontal)",
        task="Write `front_window(half_width_deg, n=360)`: the indices of the beams within "
             "±half_width_deg of straight ahead, edges included, in counter-clockwise order "
             "starting on the right (for ±45° and 360 beams: 315, ..., 359, 0, ..., 45). Beam k "
             "points k·360/n degrees counter-clockwise from straight ahead (the LDS-01: 360 "
             "beams, 1° apart); the seed's ang_ini = 45° and ang_fin = 315° are this window "
             "(section 4.2.7), reordered across 0° by `ordenar_vector_scan_frontal` (4.2.9).",
        reference=front_window,
        cases=((45, 360), (2, 360), (90, 360), (45, 720)),
        strategy=_window_strategy,
        mistakes=(
            Mistake("not_reordered", "The indices must run across 0° without a jump "
                                     "(…, 358, 359, 0, 1, …): that is the seed's reordering.",
                    lambda h, n=360: sorted(front_window(h, n))),
            Mistake("off_by_one", "Both edges belong to the window: ±45° holds 91 beams, "
                                  "from −45° to +45° inclusive.",
                    lambda h, n=360: front_window(h, n)[:-1]),
            Mistake("clockwise", "The scan runs counter-clockwise: start on the right (negative "
                                 "angles) and end on the left.",
                    lambda h, n=360: front_window(h, n)[::-1]),
            Mistake("one_degree_beams", "Beams are 360/n degrees apart: with n ≠ 360 one beam "
                                        "is not one degree.",
                    lambda h, n=360: [(i + n) % n for i in range(-int(h), int(h) + 1)]),
            Mistake("rounded", "A beam belongs to the window only when its angle is at most "
                               "half_width_deg: when the edge falls between two beams, leave "
                               "the outer one out (round down, not to the nearest).",
                    lambda h, n=360: [(i + n) % n for i in range(-round(h * n / 360),
                                                                 round(h * n / 360) + 1)]),
        ),
    ),
    Exercise(
        name="widest_opening", notebook="04",
        title="the middle of the widest opening (encuentra_max)",
        task="Write `widest_opening(open_beams)`: the index (position in `open_beams`) of the "
             "middle of the longest run of True, or None when no beam is open. On a tie the first "
             "such run wins; an even run has two middles, take the lower one. This is the seed's "
             "`encuentra_max` (section 4.2.9): the replanner's modes 1 and 2 steer toward that "
             "beam. The check then runs your function as the replanner's opening finder on two "
             "real scenarios.",
        reference=widest_opening,
        cases=(([False, True, True, True, False, True],), ([True, True, False, True, True],),
               ([False, False],), ([True, True, True, True],)),
        strategy=_runs_strategy,
        equal=lambda a, b: (a is None) == (b is None) and (a is None or a == b),
        mistakes=(
            Mistake("upper_middle", "An even run has two middles: a run over beams 2..5 has 3 "
                                    "and 4; take the lower one, 3.",
                    _opening_model(_first_longest, lambda s, n: s + n // 2)),
            Mistake("last_on_tie", "On a tie the first run wins (the first counter-clockwise "
                                   "from the window's start).",
                    _opening_model(_last_longest, _lower_middle)),
            Mistake("run_start", "Return the middle of the run, not where it starts.",
                    _opening_model(_first_longest, lambda s, n: s)),
            Mistake("minus_one", "With no open beam return None (there is no opening), not -1.",
                    _opening_model(_first_longest, _lower_middle, none=-1)),
            Mistake("closed_runs", "Look for the longest run of OPEN beams (True).",
                    _longest_closed),
            Mistake("narrowest_run", "Take the LONGEST run of open beams: the narrowest gap is "
                                     "the one the robot is least likely to fit through.",
                    _opening_model(_narrowest, _lower_middle)),
        ),
        simulation=opening_in_simulation,
    ),
)


def _window_figure(fn):
    """The reference's window beside ``fn``'s, for the first fixed case ``fn`` gets wrong
    (±45°, 360 beams when it gets none wrong)."""
    import matplotlib.pyplot as plt

    from ._grader import close

    cases = EXERCISES[0].cases
    wrong = [c for c in cases if not close(front_window(*c), _answer(fn, c))]
    half, n = wrong[0] if wrong else cases[0]
    answer = _answer(fn, (half, n))
    ref, got = front_window(half, n), [] if answer is None else list(answer)
    fig, ax = plt.subplots(figsize=(6, 2.2), layout="constrained")
    ax.plot(ref, "o", ms=6, alpha=0.4, label="reference")
    ax.plot(got, ".", ms=3, label="yours")
    ax.set(xlabel="position in the window", ylabel="beam index", title=f"±{half}°, {n} beams")
    ax.legend(loc="center right")
    return fig


def _answer(fn, args):
    """``fn(*args)``, or None when it raises."""
    try:
        return fn(*args)
    except Exception:  # the figure is a help: a function that raises has no window to draw
        return None


figure = {"front_window": _window_figure}

"""The graders: every reference passes, every typical mistake fails with its own hint, a function
that raises or is not written yet is reported, and each reference agrees with ppbook's own code."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from ppbook import exercises as ex
from ppbook.errors import ParameterError

NAMES = ex.list_exercises()
MISTAKES = [(name, m) for name in NAMES for m in ex.get_exercise(name).mistakes]


@pytest.fixture(scope="module")
def checked():
    """``checked(name, mistake=None)``: ``ex.check`` of exercise ``name``'s reference (or of its
    typical ``mistake``), computed once per module: several tests read the same grading (it is
    deterministic: derandomized inputs, the same simulated runs), and those that simulate cost
    a second or more each."""
    @functools.lru_cache(maxsize=None)
    def check(name, mistake=None):
        exercise = ex.get_exercise(name)
        fn = exercise.reference if mistake is None else \
            next(m for m in exercise.mistakes if m.name == mistake).model
        return ex.check(name, fn)

    return check


def test_every_notebook_01_to_08_has_an_exercise():
    by_notebook = {ex.get_exercise(n).notebook for n in NAMES}
    assert by_notebook == {f"0{k}" for k in range(1, 9)}
    assert len(NAMES) >= 9
    assert {"inflation_cost", "monotonic_case", "avoidance_margin", "front_window",
            "widest_opening", "pure_pursuit_curvature", "go_to_goal"} <= set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_the_reference_passes(name, checked):
    result = checked(name)
    assert result.passed and result.status == "passed" and not result.failures
    assert "def " + name in ex.solution(name)


@pytest.mark.parametrize("name, mistake", MISTAKES, ids=[f"{n}-{m.name}" for n, m in MISTAKES])
def test_each_typical_mistake_fails_with_its_own_hint(name, mistake, checked):
    result = checked(name, mistake.name)
    assert not result.passed and result.status == "failed"
    assert result.feedback.startswith(mistake.hint)
    assert "expected" in result.feedback and "received" in result.feedback
    html = result._repr_html_()
    assert "failed" in html and "<table>" in html


def test_hints_are_distinct_within_an_exercise():
    for name in NAMES:
        hints = [m.hint for m in ex.get_exercise(name).mistakes]
        assert len(set(hints)) == len(hints), name


def test_a_constant_is_named():
    result = ex.check("avoidance_margin", lambda d, b, alpha: 0.8)
    assert not result.passed and "whatever the input" in result.feedback


def test_a_ten_percent_error_is_named():
    result = ex.check("pure_pursuit_curvature", lambda x, y: 1.1 * 2 * y / (x * x + y * y))
    assert not result.passed and "1.1 times" in result.feedback and "+10.0 %" in result.feedback


def test_degrees_for_radians_is_named():
    result = ex.check("pure_pursuit_curvature",
                      lambda x, y: math.degrees(2 * y / (x * x + y * y)))
    assert "degrees where radians" in result.feedback


def test_a_function_that_raises_is_reported_not_a_crash():
    def broken(p0, p1, p2):
        return p0[2]

    result = ex.check("monotonic_case", broken)
    assert not result.passed and "raised IndexError" in result.feedback


def test_an_unanswered_exercise_is_not_done_yet():
    def stub(d, b, alpha):
        raise NotImplementedError

    result = ex.check("avoidance_margin", stub)
    assert result.status == "not done" and not result.passed and "not done yet" in result.feedback


def test_bad_calls_get_clear_answers():
    with pytest.raises(ParameterError, match="avoidance_margin"):
        ex.check("avoidance_margins", abs)
    assert "needs your function" in ex.check("avoidance_margin", 0.8).feedback


def test_a_wrong_answer_found_only_by_generated_inputs_is_shrunk_to_a_small_case():
    # right on the seed's cases (all with n = 360), wrong for other beam counts
    result = ex.check("front_window", lambda h, n=360: [(i + n) % n for i in range(-int(h), int(h) + 1)])
    assert not result.passed and result.failures[0].args[1] != 360


# ------------------------------------------------------------------ go_to_goal in the simulator


def test_go_to_goal_s_reference_drives_notebook_07_s_map_path_in_the_simulator(checked):
    result = checked("go_to_goal")
    assert result.passed and "In the simulator: on section 2's map path" in result.feedback
    assert "your law reached the goal" in result.feedback
    assert "farthest 0 mm from the reference run" in result.feedback
    axes = result.figure.axes[0]
    assert {t.get_text() for t in axes.get_legend().get_texts()} >= {"reference", "yours"}
    assert "<img" in result._repr_html_()


@pytest.mark.parametrize("mistake", ["beta_sign", "kb_sign", "gains_swapped", "degrees",
                                     "world_bearing"])
def test_go_to_goal_s_typical_mistakes_also_fail_in_the_simulator(mistake, checked):
    from ppbook.exercises.n07_pp_vs_pid import PATH_TOLERANCE, simulated_trial

    model = next(m for m in ex.get_exercise("go_to_goal").mistakes if m.name == mistake)
    trial = simulated_trial(model.model)
    assert not trial.passed and trial.figure is not None
    stray_mm = float(trial.summary.split("farthest ")[1].split(" mm")[0])
    assert stray_mm > 1e3 * PATH_TOLERANCE          # each leaves the reference's trajectory
    result = checked("go_to_goal", mistake)
    assert result.feedback.startswith(model.hint) and "In the simulator:" in result.feedback


def test_a_go_to_goal_law_right_on_the_inputs_but_not_in_the_simulator_fails():
    from ppbook.exercises.n07_pp_vs_pid import go_to_goal

    calls = []

    def drifts(*args):           # right on the checked inputs, then ω drifts: a hidden state
        calls.append(1)
        v, w = go_to_goal(*args)
        return v, w + (2.0 if len(calls) > 300 else 0.0)

    result = ex.check("go_to_goal", drifts)
    assert not result.passed and "but not in the simulator" in result.feedback


def test_a_go_to_goal_law_that_raises_in_the_simulator_is_reported():
    result = ex.check("go_to_goal", lambda *args: 1 / 0)
    assert not result.passed and "In the simulator: the run stopped with" in result.feedback
    assert "ZeroDivisionError" in result.feedback.split("In the simulator:")[1]


# ------------------------------------------------------------------ the references are ppbook's own


def test_inflation_cost_is_costmap_2d_s():
    from ppbook.costmap import inflation_cost

    cells = np.arange(0, 60)
    want = inflation_cost(cells, 0.05, 0.55, 1.2)
    got = [ex.get_exercise("inflation_cost").reference(c * 0.05, 0.55, 1.2) for c in cells]
    assert got == want.tolist()


def test_monotonic_case_is_the_interpolator_s():
    from ppbook.interpolation import monotonicity_case

    rng = np.random.default_rng(3)
    ref = ex.get_exercise("monotonic_case").reference
    for pts in rng.integers(-2, 3, size=(300, 3, 2)).astype(float):
        assert ref(*map(tuple, pts)) == monotonicity_case(*pts)


def test_front_window_and_widest_opening_are_the_replanner_s():
    from ppbook.lidar import window_indices
    from ppbook.replanner import widest_opening

    front = ex.get_exercise("front_window").reference
    for half in (1, 10, 45, 90, 179):
        assert front(half, 360) == window_indices(0, half, 360).tolist()
    opening = ex.get_exercise("widest_opening").reference
    rng = np.random.default_rng(5)
    for beams in rng.random((300, 25)) < 0.6:
        assert opening(beams.tolist()) == widest_opening(beams)


def test_sign_reversals_is_the_metric_s():
    from ppbook.metrics import sign_reversals

    rng = np.random.default_rng(7)
    ref = ex.get_exercise("sign_reversals").reference
    for w in rng.choice([-0.5, -0.005, 0.0, 0.004, 0.3], size=(200, 20)):
        assert ref(w.tolist(), 0.01) == sign_reversals(w, 0.01)


# ------------------------------------------------------------------ the student copies


def _notebook(tmp_path, *sources):
    import json

    nb = {"cells": [{"cell_type": "code", "source": s, "metadata": {}, "outputs": [{"x": 1}],
                     "execution_count": 3} for s in sources],
          "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    path = tmp_path / "teacher" / "03_demo.ipynb"
    path.parent.mkdir()
    path.write_text(json.dumps(nb))
    return path


def test_release_replaces_solutions_and_clears_outputs(tmp_path):
    import json

    from ppbook.exercises.release import STUB, release

    teacher = _notebook(tmp_path, "def f(d, b, alpha):\n    ### BEGIN SOLUTION\n    import math\n"
                                  "    return d * math.tan(alpha) - b\n    ### END SOLUTION\n",
                        "ex.check('avoidance_margin', f)")
    (copy,) = release(teacher.parent, tmp_path / "student")
    cells = json.loads(copy.read_text())["cells"]
    assert "".join(cells[0]["source"]) == f"def f(d, b, alpha):\n    {STUB}\n"
    assert "".join(cells[1]["source"]) == "ex.check('avoidance_margin', f)"
    assert all(c["outputs"] == [] and c["execution_count"] is None for c in cells)
    assert "BEGIN SOLUTION" in teacher.read_text()          # the teacher's notebook is untouched


def test_a_released_stub_is_graded_not_done_yet():
    from ppbook.exercises.release import strip_solutions

    source = strip_solutions("def f(d, b, alpha):\n    ### BEGIN SOLUTION\n    return 0.8\n"
                             "    ### END SOLUTION")
    scope = {}
    exec(source, scope)
    assert ex.check("avoidance_margin", scope["f"]).status == "not done"


@pytest.mark.parametrize("source, message", [
    ("### BEGIN SOLUTION\nx = 1\n", "without ### END"),
    ("x = 1\n### END SOLUTION\n", "without ### BEGIN"),
    ("### BEGIN SOLUTION\n### BEGIN SOLUTION\n### END SOLUTION\n", "inside another"),
])
def test_unbalanced_markers_are_refused(tmp_path, source, message):
    from ppbook.exercises.release import release

    teacher = _notebook(tmp_path, source)
    with pytest.raises(ParameterError, match=message):
        release(teacher.parent, tmp_path / "student")
    assert not (tmp_path / "student" / teacher.name).exists()


def test_release_refuses_its_own_folder_and_a_missing_one(tmp_path):
    from ppbook.exercises.release import release

    teacher = _notebook(tmp_path, "x = 1")
    with pytest.raises(ParameterError, match="another folder"):
        release(teacher.parent, teacher.parent)
    with pytest.raises(FileNotFoundError):
        release(tmp_path / "nowhere", tmp_path / "student")


@pytest.mark.parametrize("name", NAMES)
def test_the_notebook_cells_run_and_pass_and_their_student_copy_is_not_done(name):
    from ppbook.exercises.release import strip_solutions

    markdown, code, grading = ex.notebook_cells(name)
    assert name in markdown and "### BEGIN SOLUTION" in code
    for source, status in ((code, "passed"), (strip_solutions(code), "not done")):
        scope = {"exercises": ex}
        exec(source, scope)                    # the cell stands on its own (its imports)
        assert eval(grading, scope).status == status


def test_the_command_line_lists_and_releases(tmp_path, capsys):
    from ppbook.cli import main

    assert main(["exercises"]) == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in NAMES)
    teacher = _notebook(tmp_path, "def f(x):\n    ### BEGIN SOLUTION\n    return x\n    ### END SOLUTION")
    assert main(["exercises", "--release", str(tmp_path / "out"), "--notebooks",
                 str(teacher.parent)]) == 0
    assert "NotImplementedError" in (tmp_path / "out" / teacher.name).read_text()
    assert main(["exercises", "--release", str(tmp_path / "o2"), "--notebooks",
                 str(tmp_path / "missing")]) == 2
    assert "does not exist" in capsys.readouterr().err


# ---------------------------------------------------------------- the opening finder in simulate

def _opening_reference():
    return ex.get_exercise("widest_opening").reference


def test_the_reference_finder_in_simulate_is_the_replanner_s_own_run():
    import ppbook as pp
    from ppbook.exercises import n04_replanner_modes as n04

    assert n04.OPENING_SCENARIO in n04.OPENING_SCENARIOS
    for name in n04.OPENING_SCENARIOS:
        scenario = pp.get_scenario(name)
        own = scenario.simulate()
        theirs = scenario.simulate(opening_finder=_opening_reference())
        assert own.metrics["reached_goal"] and own.metrics["obstacles_avoided"] >= 1
        assert np.array_equal(own.log[["x", "y", "yaw"]].to_numpy(),
                              theirs.log[["x", "y", "yaw"]].to_numpy())


def test_the_reference_finder_passes_in_simulation_and_shows_both_runs(checked):
    from ppbook.exercises import n04_replanner_modes as n04

    score = n04.opening_in_simulation(_opening_reference())
    assert score.passed and "reached the goal" in score.summary and "differs" not in score.summary
    assert all(f"on {name} (" in score.summary for name in n04.OPENING_SCENARIOS)
    assert len(score.figure.axes) >= len(n04.OPENING_SCENARIOS)
    assert all(len(ax.lines) >= 2 for ax in score.figure.axes[:len(n04.OPENING_SCENARIOS)])
    result = checked("widest_opening")
    assert result.passed and "In the simulator" in result.feedback and result.figure is not None


@pytest.mark.parametrize("mistake", ["run_start", "closed_runs", "narrowest_run", "last_on_tie"])
def test_a_wrong_finder_fails_in_simulation_with_its_hint(mistake, checked):
    # the narrowest gap leaves the track on one scenario, the other tie on the other
    model = next(m for m in ex.get_exercise("widest_opening").mistakes if m.name == mistake)
    result = checked("widest_opening", mistake)
    assert not result.passed and result.feedback.startswith(model.hint)
    assert "In the simulator" in result.feedback and "differs" in result.feedback
    assert result.figure is not None


def test_the_narrowest_opening_fails_with_its_hint(checked):
    model = next(m for m in ex.get_exercise("widest_opening").mistakes if m.name == "narrowest_run")
    result = checked("widest_opening", "narrowest_run")
    assert not result.passed and result.feedback.startswith(model.hint)


def test_a_finder_right_on_short_windows_only_fails_in_simulation():
    ref = _opening_reference()

    def short_only(open_beams):           # the generated inputs hold at most 40 beams
        return ref(open_beams) if len(open_beams) <= 40 else (0 if any(open_beams) else None)

    result = ex.check("widest_opening", short_only)
    assert not result.passed and result.status == "failed" and not result.failures
    assert "but not in the simulator" in result.feedback and "differs" in result.feedback


def test_simulate_refuses_an_opening_finder_it_cannot_use():
    import ppbook as pp

    path = pp.interpolate([[0.0, 0.0], [3.0, 0.0]], 60)
    ref = _opening_reference()
    with pytest.raises(ParameterError, match="replan=True"):
        pp.simulate(path, opening_finder=ref)
    with pytest.raises(ParameterError, match="strategy='modes' only"):
        pp.simulate(path, replan=True, strategy="costmap", opening_finder=ref)
    with pytest.raises(ParameterError, match="strategy='modes' only"):
        pp.simulate(path, replan=True, strategy="follow_the_gap", opening_finder=ref)
    with pytest.raises(ParameterError, match="must be a function"):
        pp.simulate(path, replan=True, opening_finder=3)
    box = [pp.Box((1.8, 0.0), (0.3, 0.3))]
    with pytest.raises(ParameterError, match="returned 999"):
        pp.simulate(path, obstacles=box, replan=True, opening_finder=lambda beams: 999)


# ------------------------------------------------------------------ the curvature law in the simulator


def test_the_reference_curvature_drives_the_l_path_in_the_simulator(checked):
    result = checked("pure_pursuit_curvature")
    assert result.passed and "In the simulator: on the L path" in result.feedback
    assert "farthest 0 mm from the reference run" in result.feedback
    labels = {t.get_text() for t in result.figure.axes[0].get_legend().get_texts()}
    assert labels >= {"reference", "yours"}


@pytest.mark.parametrize("mistake", ["no_two", "axes_swapped", "sign", "L_not_squared"])
def test_each_curvature_mistake_also_fails_in_the_simulator(mistake):
    from ppbook.exercises.n05_pure_pursuit_derivation import PATH_TOLERANCE, simulated_trial

    model = next(m for m in ex.get_exercise("pure_pursuit_curvature").mistakes if m.name == mistake)
    trial = simulated_trial(model.model)
    stray_mm = float(trial.summary.split("farthest ")[1].split(" mm")[0])
    assert not trial.passed and stray_mm > 1e3 * PATH_TOLERANCE


def test_a_curvature_right_on_the_inputs_but_not_in_the_simulator_fails():
    from ppbook.exercises.n05_pure_pursuit_derivation import pure_pursuit_curvature

    calls = []

    def drifts(x, y):            # right on the checked inputs, then a bias: a hidden state
        calls.append(1)
        return pure_pursuit_curvature(x, y) + (1.5 if len(calls) > 400 else 0.0)

    result = ex.check("pure_pursuit_curvature", drifts)
    assert not result.passed and "but not in the simulator" in result.feedback


def test_the_feedback_figure_is_shown_once_inside_the_result_not_left_open_in_pyplot():
    import matplotlib.pyplot as plt

    result = ex.check("pure_pursuit_curvature", ex.get_exercise("pure_pursuit_curvature").reference)
    assert result.figure is not None and result.figure.number not in plt.get_fignums()
    assert "<img src='data:image/png;base64," in result._repr_html_()


# ------------------------------------------------------------------ what the feedback shows


def test_the_failing_input_is_shown_by_its_argument_names(checked):
    result = checked("go_to_goal", "gains_swapped")
    shown = result.feedback.split("First failing input ")[1].split(":")[0]
    assert shown.startswith("x=") and "gtheta=" in shown and "kb=" in shown
    assert "<td>x=" in result._repr_html_()


def test_a_case_barely_off_is_not_the_one_shown(checked):
    # ka and kb swapped: on the fixed case with alpha = beta the answer is off in the 6th digit only
    from ppbook.exercises._grader import CLEAR

    result = checked("go_to_goal", "gains_swapped")
    gaps = [f.gap for f in result.failures]
    assert min(gaps) < CLEAR <= gaps[0]                 # such a case exists, and is not shown first


def test_a_long_answer_shows_its_ends_and_its_length(checked):
    result = checked("front_window", "off_by_one")
    assert "(91 values)" in result.feedback and "(90 values)" in result.feedback
    assert "44, 45]" in result.feedback                # the end where the two differ is shown


def test_the_window_figure_draws_the_case_the_function_gets_wrong(checked):
    result = checked("front_window", "one_degree_beams")
    assert result.figure.axes[0].get_title() == "±45°, 720 beams"
    passed = checked("front_window")
    assert passed.figure.axes[0].get_title() == "±45°, 360 beams"


def test_a_run_that_hides_the_error_says_the_check_needs_both(checked):
    # no wrap: the map path never needs it, the generated inputs do
    result = checked("go_to_goal", "no_wrap")
    assert not result.passed and "the check needs both" in result.feedback
    hidden = checked("widest_opening", "minus_one")
    assert "differs" not in hidden.feedback and "the check needs both" in hidden.feedback


@pytest.mark.parametrize("name, answer", [
    ("pure_pursuit_curvature", ["2y/L", "2y / L", "2·y", "2 * y"]),
    ("widest_opening", ["(length − 1) // 2", "(length - 1) // 2"]),
])
def test_no_hint_and_no_stub_states_the_answer(name, answer):
    from ppbook.exercises.release import strip_solutions

    exercise = ex.get_exercise(name)
    stub = strip_solutions(ex.notebook_cells(name)[1])
    for text in [m.hint for m in exercise.mistakes] + [stub, exercise.task, exercise.title]:
        assert not any(a in text for a in answer), text


def test_the_notebooks_hold_each_exercise_s_cells():
    import json
    from pathlib import Path

    folder = Path(__file__).resolve().parents[1] / "notebooks"
    for name in NAMES:
        (path,) = folder.glob(f"{ex.get_exercise(name).notebook}_*.ipynb")
        cells = ["".join(c["source"]) for c in json.loads(path.read_text())["cells"]]
        expected = list(ex.notebook_cells(name))
        at = [k for k, c in enumerate(cells) if c == expected[0]]
        assert at and cells[at[0]:at[0] + 3] == expected, f"{path.name}: {name}'s cells"

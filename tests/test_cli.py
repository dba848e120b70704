"""The command line, in-process (cli.main) and as a subprocess (python -m ppbook)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import ppbook as pp
from ppbook import cli


def _files(path):
    return sorted(p.name for p in path.iterdir())


def _no_leftovers(parent):
    return [p.name for p in parent.iterdir() if p.name.startswith(".")]


def test_run_writes_log_metrics_figures_and_animation(tmp_path):
    out = tmp_path / "query"
    code = cli.main(["run", "--map", "default", "--start", "0,0", "--goal", "1,3",
                     "--set", "lookahead=0.3", "--gif-frames", "5", "--quiet", "--out", str(out)])
    assert code == 0
    expected = {"log.csv", "metrics.json", "params.yaml", "run.png", "response.png", "run.gif"}
    assert expected <= set(_files(out))
    metrics = json.loads((out / "metrics.json").read_text())
    direct = pp.get_scenario("seed_query").simulate(lookahead=0.3).metrics
    assert metrics["reached_goal"] and metrics["rms_cross_track"] == direct["rms_cross_track"]
    log = pd.read_csv(out / "log.csv")
    assert len(log) == direct["ticks"] and {"t", "x", "y", "v", "w"} <= set(log.columns)
    if pytest.importorskip("pyarrow"):
        assert pd.read_parquet(out / "log.parquet").shape == log.shape
    assert pp.load_params(out / "params.yaml").pure_pursuit.lookahead == 0.3
    assert (out / "run.gif").read_bytes()[:6] == b"GIF89a"
    assert _no_leftovers(tmp_path) == []


def test_experiment_with_seed_parameter_file(tmp_path):
    params = tmp_path / "parametros.yaml"
    params.write_text("L: 0.35\nwp_tolerancia: 0.1\nmodo_pid: false\n")
    code = cli.main(["experiment", "curvy", "--params", str(params), "--gif-frames", "0",
                     "--quiet", "--out", str(tmp_path / "c")])
    assert code == 0 and "run.gif" not in _files(tmp_path / "c")
    m = json.loads((tmp_path / "c" / "metrics.json").read_text())
    assert m["rms_cross_track"] == pytest.approx(
        pp.get_scenario("curvy").simulate(lookahead=0.35, waypoint_tolerance=0.1)
        .metrics["rms_cross_track"])


def test_experiment_list(capsys):
    assert cli.main(["experiment", "--list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in pp.list_scenarios())


def test_sweep_writes_one_row_per_run(tmp_path):
    code = cli.main(["sweep", "--grid", "lookahead=0.14,0.2,0.35", "--grid",
                     "waypoint_tolerance=0.05,0.1", "--scenario", "l_path", "--workers", "1",
                     "--quiet", "--out", str(tmp_path / "s")])
    assert code == 0
    df = pd.read_csv(tmp_path / "s" / "sweep.csv")
    assert len(df) == 6 and df["reached_goal"].all()
    assert sorted(set(df["lookahead"])) == [0.14, 0.2, 0.35]


def _unreachable_map(tmp_path):
    occ = np.zeros((40, 60), np.int8)
    occ[:, 28:32] = 100                          # a wall from bottom to top: two regions
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = 100
    return pp.save_map(pp.GridMap(occ, 0.05), tmp_path / "split.yaml")


@pytest.mark.parametrize("case, args, words", [
    ("no map", ["run", "--map", "nowhere", "--start", "0,0", "--goal", "1,3"], "nowhere"),
    ("bad coordinates", ["run", "--map", "default", "--start", "0;0", "--goal", "1,3"], "X,Y"),
    ("missing goal", ["run", "--map", "default", "--start", "0,0"], "--goal"),
    ("outside", ["run", "--map", "default", "--start", "0,0", "--goal", "50,3"], "outside"),
    ("bad obstacle", ["run", "--map", "default", "--start", "0,0", "--goal", "1,3",
                      "--obstacle", "box:1,2"], "box:X,Y,W,H"),
    ("bad parameter", ["experiment", "l_path", "--set", "lookahed=0.2"], "'lookahead'"),
    ("unknown experiment", ["experiment", "curvi"], "'curvy'"),
    ("empty grid", ["sweep", "--scenario", "l_path"], "--grid"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, case, args, words):
    out = tmp_path / "out"
    code = cli.main([*args, "--quiet", "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2, case
    assert len(err.splitlines()) == 1 and err.startswith("ppbook: error:") and words in err, err
    assert not out.exists() and _no_leftovers(tmp_path) == []


def test_unreachable_goal_and_malformed_yaml(tmp_path, capsys):
    split = _unreachable_map(tmp_path)
    code = cli.main(["run", "--map", str(split), "--start", "0.5,1", "--goal", "2.5,1",
                     "--no-costmap", "--quiet", "--out", str(tmp_path / "u")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "no path" in err and "choose" in err and len(err.splitlines()) == 1
    bad = tmp_path / "parametros.yaml"
    bad.write_text("L: [0.2\nwp_tolerancia: 0.05\n")
    code = cli.main(["experiment", "l_path", "--params", str(bad), "--quiet",
                     "--out", str(tmp_path / "y")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "YAML" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "u").exists() and not (tmp_path / "y").exists()


def test_an_existing_non_empty_folder_is_refused_and_kept(tmp_path, capsys):
    out = tmp_path / "taken"
    out.mkdir()
    (out / "mine.txt").write_text("keep me")
    code = cli.main(["experiment", "l_path", "--quiet", "--out", str(out)])
    assert code == 2 and "not empty" in capsys.readouterr().err
    assert _files(out) == ["mine.txt"]
    empty = tmp_path / "empty"
    empty.mkdir()
    assert cli.main(["experiment", "l_path", "--gif-frames", "0", "--quiet",
                     "--out", str(empty)]) == 0
    assert "metrics.json" in _files(empty)


def test_a_failure_while_writing_leaves_nothing(tmp_path, monkeypatch):
    def broken(*a, **k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(cli, "write_run", broken)
    with pytest.raises(RuntimeError):
        cli.main(["experiment", "l_path", "--quiet", "--out", str(tmp_path / "x")])
    assert list(tmp_path.iterdir()) == []


def test_obstacle_parsing():
    assert cli.parse_obstacle("box:1,2,0.5,0.4") == pp.Box((1, 2), (0.5, 0.4))
    assert cli.parse_obstacle("box:1,2,0.5,0.4,0.3@12") == pp.Box((1, 2), (0.5, 0.4), 0.3, 12.0)
    assert cli.parse_obstacle("Cylinder:-1,0.5,0.2") == pp.Cylinder((-1, 0.5), 0.2)
    for bad in ("box:1,2,3", "sphere:1,2,3", "cylinder:1,2,-0.2", "box:1,2,0.5,0.4@soon",
                "cylinder:1,nan,0.2"):
        with pytest.raises(cli.BadInput):
            cli.parse_obstacle(bad)


def test_obstacles_and_replan_reach_the_scenario(tmp_path, monkeypatch):
    seen = {}

    def capture(scenario, args):
        seen["scenario"] = scenario
        return 0

    monkeypatch.setattr(cli, "_run_scenario", capture)
    assert cli.main(["run", "--map", "alt1", "--start", "-4,-4", "--goal", "4,4", "--obstacle",
                     "box:0,0,0.5,0.5", "--obstacle", "cylinder:1,1,0.3", "--replan",
                     "--out", str(tmp_path / "o")]) == 0
    s = seen["scenario"]
    assert s.obstacles == (pp.Box((0, 0), (0.5, 0.5)), pp.Cylinder((1, 1), 0.3)) and s.replan


def test_help_reads_like_a_manual():
    text = cli.build_parser().format_help()
    assert "examples:" in text and "ppbook run --map default" in text and "Exit status" in text
    for command in ("run", "experiment", "sweep"):
        with pytest.raises(SystemExit) as exc:
            cli.main([command, "--help"])
        assert exc.value.code == 0


def test_python_dash_m_ppbook_subprocess(tmp_path):
    out = tmp_path / "l"
    done = subprocess.run([sys.executable, "-m", "ppbook", "experiment", "l_path", "--gif-frames",
                           "0", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "l_path: goal" in done.stdout and "metrics.json" in _files(out)
    bad = subprocess.run([sys.executable, "-m", "ppbook", "run", "--map", "default", "--start",
                          "0,0", "--goal", "1,x", "--out", str(tmp_path / "b")],
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and bad.stderr.strip().count("\n") == 0
    assert not (tmp_path / "b").exists()


def test_run_with_an_obstacle_and_the_replanner_end_to_end(tmp_path):
    out = tmp_path / "replan"
    code = cli.main(["run", "--map", "default", "--start", "0,0", "--goal", "1,3",
                     "--obstacle", "box:1.7,0.85,0.3,0.3", "--replan", "--gif-frames", "5",
                     "--quiet", "--out", str(out)])
    assert code == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["reached_goal"] and metrics["obstacles_avoided"] == 1 and not metrics["collided"]
    log = pd.read_csv(out / "log.csv")
    assert {1, 2, 3} <= set(log["mode"]) and log["replan"].any()


# ------------------------------------------------------------------ one line for every bad input


def _one_line(capsys, code, *words):
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and err.startswith("ppbook: error:"), err
    for word in words:
        assert word in err, err
    return err


def test_unusable_output_and_cache_paths_are_one_line(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("x")
    run = ["experiment", "l_path", "--quiet", "--gif-frames", "0"]
    _one_line(capsys, cli.main([*run, "--out", str(afile / "sub" / "out")]), "is a file")
    sweep = ["sweep", "--grid", "lookahead=0.2", "--quiet", "--workers", "1"]
    _one_line(capsys, cli.main([*sweep, "--cache", str(afile), "--out", str(tmp_path / "s")]),
              "--cache")
    _one_line(capsys, cli.main([*sweep, "--cache", str(afile / "c"), "--out", str(tmp_path / "s")]),
              "is a file")
    import os

    if os.geteuid() != 0:                                   # root may write anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        try:
            _one_line(capsys, cli.main([*run, "--out", str(ro / "out")]), "not writable")
        finally:
            ro.chmod(0o700)
    assert _no_leftovers(tmp_path) == [] and not (tmp_path / "s").exists()


@pytest.mark.parametrize("args, words", [
    (["--grid", "lookahead=a,b"], ["lookahead", "'a'"]),
    (["--grid", "lookahead=nan"], ["lookahead", "nan"]),
    (["--grid", "lookahead=0.2,-0.1"], ["lookahead", "-0.1"]),
    (["--grid", "lookahead=0.2", "--grid", "lookahead=0.3"], ["more than once"]),
    (["--grid", "lookahead=0.2", "--workers", "0"], ["--workers"]),
    (["--grid", "lookahead=0.2", "--workers", "-1"], ["--workers"]),
])
def test_sweep_checks_its_grid_and_workers_before_running(tmp_path, capsys, monkeypatch, args,
                                                          words):
    monkeypatch.setattr(pp.sweeps, "run_one", lambda *a: pytest.fail("a run was started"))
    code = cli.main(["sweep", *args, "--quiet", "--out", str(tmp_path / "s")])
    _one_line(capsys, code, *words)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, words", [
    (["--start", "1,3", "--goal", "1,3"], ["same point"]),
    (["--start", "0,0", "--goal", "1,3", "--time-limit", "-1"], ["--time-limit"]),
    (["--start", "0,0", "--goal", "1,3", "--gif-frames", "-5"], ["--gif-frames"]),
])
def test_run_refuses_degenerate_missions_before_planning(tmp_path, capsys, monkeypatch, args, words):
    monkeypatch.setattr(pp.Scenario, "build", lambda self: pytest.fail("planned"))
    code = cli.main(["run", "--map", "default", *args, "--quiet", "--out", str(tmp_path / "o")])
    _one_line(capsys, code, *words)
    assert list(tmp_path.iterdir()) == []


def test_the_blocked_point_hint_names_an_option_that_exists(tmp_path, capsys, monkeypatch):
    def blocked(self):
        raise pp.errors.PlanningError("goal (1.000, 1.000) m lies in a blocked cell (row 1, col 1) "
                                      "of the map; move it into free space or lower the inflation")

    monkeypatch.setattr(pp.Scenario, "build", blocked)
    code = cli.main(["run", "--map", "default", "--start", "0,0", "--goal", "1,1", "--quiet",
                     "--out", str(tmp_path / "o")])
    err = _one_line(capsys, code, "--no-costmap")
    assert "lower the inflation" not in err
    assert "--no-costmap" in [a for action in cli.build_parser()._subparsers._group_actions
                              for a in action.choices["run"]._option_string_actions]


def test_metrics_json_is_strict_json_with_null_when_the_goal_is_missed(tmp_path):
    out = tmp_path / "short"
    assert cli.main(["run", "--map", "default", "--start", "0,0", "--goal", "1,3", "--time-limit",
                     "2", "--gif-frames", "0", "--quiet", "--out", str(out)]) == 0
    text = (out / "metrics.json").read_text()
    assert "NaN" not in text
    metrics = json.loads(text, parse_constant=lambda c: pytest.fail(f"bare {c}"))
    assert metrics["reached_goal"] is False and metrics["time_to_goal"] is None


def test_run_writes_the_bag_too(tmp_path):
    pytest.importorskip("rosbags")
    out = tmp_path / "b"
    assert cli.main(["run", "--map", "default", "--start", "0,0", "--goal", "1,3", "--time-limit",
                     "3", "--gif-frames", "0", "--bag", "--quiet", "--out", str(out)]) == 0
    assert (out / "bag" / "metadata.yaml").exists() and list((out / "bag").glob("*.mcap"))
    back = pp.bag.load_rosbag(out / "bag")
    assert len(back.log) == json.loads((out / "metrics.json").read_text())["ticks"]


@pytest.mark.parametrize("how", ["ctrl-c", "sigterm"])
def test_an_interrupted_run_prints_one_line_and_leaves_no_folder(tmp_path, capsys, monkeypatch, how):
    import os
    import signal

    def interrupted(self, **params):
        if how == "sigterm":
            os.kill(os.getpid(), signal.SIGTERM)
        raise KeyboardInterrupt

    monkeypatch.setattr(pp.Scenario, "simulate", interrupted)
    code = cli.main(["experiment", "l_path", "--quiet", "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err.strip()
    assert code == cli.EXIT_INTERRUPTED and len(err.splitlines()) == 1 and "interrupted" in err
    assert list(tmp_path.iterdir()) == []
    assert signal.getsignal(signal.SIGTERM) is not cli._terminate      # restored


def test_experiment_list_aligns_its_descriptions(capsys):
    assert cli.main(["experiment", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    starts = {len(line) - len(line.split("  ", 1)[1].lstrip()) for line in lines}
    assert len(lines) == len(pp.list_scenarios()) and len(starts) == 1


def test_to_rosbag_under_a_file_is_a_ppbook_error(tmp_path):
    pytest.importorskip("rosbags")
    afile = tmp_path / "f"
    afile.write_text("x")
    run = pp.simulate([[0, 0], [0.3, 0]])
    with pytest.raises(pp.PPBookError, match="is a file"):
        run.to_rosbag(afile / "bag")


def test_warmup_fills_a_cold_cache_and_the_note_shows_only_then(tmp_path):
    """``ppbook warmup`` on an empty numba cache: the compile note once, every stage timed; a new
    process then finds the planner and tracking kernels cached (no note, nothing to compile)."""
    env = {**__import__("os").environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    done = subprocess.run([sys.executable, "-m", "ppbook", "warmup"], capture_output=True, text=True,
                          timeout=900, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stderr.count("numba is compiling") == 1, done.stderr
    for stage in ("planner", "visibility_graph", "lidar", "simulation", "tracking"):
        assert stage in done.stdout
    assert "compiled and cached" in done.stdout
    check = ("import numpy as np, ppbook as pp\n"
             "from ppbook import _search, _tracking\n"
             "from ppbook.kernels import cache_is_cold\n"
             "print(sum(cache_is_cold(d) for d in (_search.search, _search.clearance, _search.segments_visible,\n"
             "                                     _search.taut_path, _tracking.track)))\n"
             "pp.plan_grid(np.zeros((3, 3), bool), (0, 0), (3, 3))\n")
    again = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, timeout=300, env=env)
    assert again.returncode == 0, again.stderr
    assert again.stdout.strip() == "0" and "numba is compiling" not in again.stderr

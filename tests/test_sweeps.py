"""Sweeps: the grid product on any Executor, errors in rows, the on-disk cache and resume."""

from __future__ import annotations

import json
import warnings
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import pandas as pd
import pytest
from pathlib import Path

import ppbook as pp
from ppbook import sweeps
from ppbook.sweeps import InlineExecutor, SweepCacheWarning

GRID = {"lookahead": [0.14, 0.2, 0.35], "waypoint_tolerance": [0.05, 0.1]}


def _metrics(df):
    return df.drop(columns=["error"]).reset_index(drop=True)


@pytest.fixture(scope="module")
def reference():
    return pp.sweep(GRID, executor=InlineExecutor(), progress=False)


def test_one_row_per_run_in_grid_order(reference):
    df = reference
    assert len(df) == 6 and list(df.columns[:3]) == ["scenario", "lookahead", "waypoint_tolerance"]
    assert df[["lookahead", "waypoint_tolerance"]].values.tolist() == [
        [0.14, 0.05], [0.14, 0.1], [0.2, 0.05], [0.2, 0.1], [0.35, 0.05], [0.35, 0.1]]
    run = pp.get_scenario("l_path").simulate(lookahead=0.35, waypoint_tolerance=0.1)
    assert df.iloc[5]["rms_cross_track"] == run.metrics["rms_cross_track"]
    assert (df["error"] == "").all()


def test_several_scenarios_and_seed_names():
    df = pp.sweep({"L": [0.2, 0.3]}, ["l_path", "simple"], executor=InlineExecutor(),
                  progress=False)
    assert df["scenario"].tolist() == ["l_path", "l_path", "simple", "simple"]
    assert "L" in df.columns and df["reached_goal"].all()


def test_any_executor_gives_the_same_table(reference):
    with ThreadPoolExecutor(2) as ex:
        threads = pp.sweep(GRID, executor=ex, progress=False)
    with ProcessPoolExecutor(2) as ex:
        processes = pp.sweep(GRID, executor=ex, progress=False)
    default = pp.sweep(GRID, progress=False)                # the default process pool
    for df in (threads, processes, default):
        pd.testing.assert_frame_equal(_metrics(df), _metrics(reference))


def test_dask_distributed_executor(reference):
    distributed = pytest.importorskip("distributed")
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                            dashboard_address=None) as client:
        df = pp.sweep(GRID, executor=client.get_executor(), progress=False)
    pd.testing.assert_frame_equal(_metrics(df), _metrics(reference))


def test_bad_grids_raise():
    with pytest.raises(pp.ParameterError, match="grid is empty"):
        pp.sweep({})
    with pytest.raises(pp.ParameterError, match="'lookahead'"):
        pp.sweep({"lookahed": [0.2]})
    with pytest.raises(pp.ParameterError, match="no values"):
        pp.sweep({"lookahead": []})


def test_a_failing_run_is_reported_and_the_rest_kept(tmp_path):
    df = pp.sweep({"lookahead": [0.2, -1.0, 0.35]}, executor=InlineExecutor(),
                  cache_dir=tmp_path, progress=False)
    assert df["error"].tolist()[0] == "" and df["error"].tolist()[2] == ""
    assert "lookahead" in df["error"].iloc[1] and "positive" in df["error"].iloc[1]
    assert df["reached_goal"].iloc[[0, 2]].all()
    assert df.attrs["failed"] == 1 and df.attrs["computed"] == 2
    assert len(list(tmp_path.glob("*.json"))) == 2          # the good runs are cached


def test_interrupted_sweep_resumes_where_it_stopped(tmp_path, monkeypatch, reference):
    real = sweeps.run_one
    calls = []

    def interrupted(scenario, params):
        if len(calls) == 4:
            raise KeyboardInterrupt
        calls.append(params)
        return real(scenario, params)

    monkeypatch.setattr(sweeps, "run_one", interrupted)
    with pytest.raises(KeyboardInterrupt):
        pp.sweep(GRID, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert len(list(tmp_path.glob("*.json"))) == 4          # each finished run was written

    calls.clear()
    monkeypatch.setattr(sweeps, "run_one", lambda s, p: (calls.append(p), real(s, p))[1])
    df = pp.sweep(GRID, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert len(calls) == 2 and df.attrs["cached"] == 4 and df.attrs["computed"] == 2
    pd.testing.assert_frame_equal(_metrics(df), _metrics(reference))
    again = pp.sweep(GRID, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert again.attrs["cached"] == 6 and len(calls) == 2


@pytest.mark.parametrize("damage", ["truncate", "edit", "garbage"])
def test_a_damaged_cache_file_is_recomputed_and_reported(tmp_path, damage, reference):
    pp.sweep(GRID, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    victim = sorted(tmp_path.glob("*.json"))[0]
    text = victim.read_text()
    if damage == "truncate":
        victim.write_text(text[: len(text) // 2])
    elif damage == "edit":                                   # valid JSON, wrong numbers
        doc = json.loads(text)
        doc["result"]["metrics"]["rms_cross_track"] = 123.0
        victim.write_text(json.dumps(doc))
    else:
        victim.write_bytes(b"\xff\x00\x13")
    with pytest.warns(SweepCacheWarning, match=victim.name):
        df = pp.sweep(GRID, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert df.attrs["recomputed"] == 1 and df.attrs["cached"] == 5
    pd.testing.assert_frame_equal(_metrics(df), _metrics(reference))
    with warnings.catch_warnings():
        warnings.simplefilter("error")                       # repaired: no warning now
        pp.sweep(GRID, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)


def test_the_cache_key_separates_scenarios_parameters_and_code(monkeypatch):
    s = pp.get_scenario("l_path")
    k = sweeps.run_key(s, {"lookahead": 0.2})
    assert k == sweeps.run_key(s, {"lookahead": 0.2})
    assert k == sweeps.run_key(s, {"L": 0.2})                 # the same effective run
    assert k != sweeps.run_key(s, {"lookahead": 0.21})
    assert k != sweeps.run_key(pp.get_scenario("simple"), {"lookahead": 0.2})
    monkeypatch.setattr(sweeps, "source_digest", lambda root=None: "other code")
    assert k != sweeps.run_key(s, {"lookahead": 0.2})


def test_the_cache_key_follows_a_changed_default(monkeypatch):
    """A default changed in the code (not given in the grid) changes the key."""
    import dataclasses

    from ppbook.controllers import PurePursuitParams

    s = pp.get_scenario("l_path")
    k = sweeps.run_key(s, {"lookahead": 0.2})
    names = [f.name for f in dataclasses.fields(PurePursuitParams)]
    defaults = list(PurePursuitParams.__init__.__defaults__)
    defaults[names.index("waypoint_tolerance")] = 0.07
    monkeypatch.setattr(PurePursuitParams.__init__, "__defaults__", tuple(defaults))
    assert PurePursuitParams().waypoint_tolerance == 0.07
    assert sweeps.run_key(s, {"lookahead": 0.2}) != k


def test_the_cache_key_follows_the_map_image_bytes(tmp_path):
    import shutil

    import yaml

    from ppbook.maps import _builtin_yaml

    src = _builtin_yaml("default")
    image = yaml.safe_load(src.read_text())["image"]
    shutil.copy(src, tmp_path / "m.yaml")
    shutil.copy(src.parent / image, tmp_path / image)
    scenario = pp.Scenario("m", map=str(tmp_path / "m.yaml"), start=(0.0, 0.0), goal=(1.0, 3.0))
    k = sweeps.run_key(scenario, {"lookahead": 0.2})
    data = bytearray((tmp_path / image).read_bytes())
    data[-1] ^= 0xFF                                        # one pixel edited, YAML unchanged
    (tmp_path / image).write_bytes(bytes(data))
    import os

    os.utime(tmp_path / image)
    fresh = pp.Scenario("m", map=str(tmp_path / "m.yaml"), start=(0.0, 0.0), goal=(1.0, 3.0))
    assert sweeps.run_key(fresh, {"lookahead": 0.2}) != k


def test_the_source_digest_changes_with_the_code(tmp_path):
    import shutil

    pkg = tmp_path / "ppbook"
    shutil.copytree(Path(sweeps.__file__).parent, pkg,
                    ignore=shutil.ignore_patterns("__pycache__"))
    before = sweeps.source_digest(pkg)
    assert before == sweeps.source_digest(pkg) == sweeps.source_digest()
    (pkg / "controllers.py").write_text((pkg / "controllers.py").read_text() + "\n# edit\n")
    sweeps.source_digest.cache_clear()
    assert sweeps.source_digest(pkg) != before


# ------------------------------------------------------------------------------ batches and pool


def test_runs_are_submitted_in_batches_and_the_pool_is_reused(reference):
    submitted = []

    class Counting(ThreadPoolExecutor):
        def submit(self, fn, /, *args, **kwargs):
            submitted.append(len(args[1]))          # the batch's runs
            return super().submit(fn, *args, **kwargs)

    with Counting(1) as ex:
        df = pp.sweep({**GRID, "law": ["seed", "textbook"]}, executor=ex, progress=False)
    assert sum(submitted) == len(df) == 12 and len(submitted) == 4     # four batches of three
    assert sweeps.shared_pool() is sweeps.shared_pool()
    first = pp.sweep(GRID, progress=False)
    pool = sweeps.shared_pool()
    pp.sweep(GRID, progress=False)
    assert sweeps.shared_pool() is pool
    pd.testing.assert_frame_equal(_metrics(first), _metrics(reference))


def test_two_processes_on_one_cache_take_turns(tmp_path):
    """The second process waits for the first's lock and reads its results."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    with ctx.Pool(2) as pool:
        counts = pool.starmap(_sweep_counts, [(str(tmp_path),)] * 2)
    assert sorted(c["computed"] for c in counts) == [0, 6]
    assert sorted(c["cached"] for c in counts) == [0, 6]


def _sweep_counts(cache):
    df = pp.sweep(GRID, executor=InlineExecutor(), cache_dir=cache, progress=False)
    return df.attrs


# ------------------------------------------------------------------------------ user controller


def steer_left(obs):
    """A user controller for the sweep tests: pure pursuit of the first waypoint beyond L."""
    import math

    import numpy as np

    c, s = math.cos(obs.yaw), math.sin(obs.yaw)
    ex, ey = obs.path[:, 0] - obs.x, obs.path[:, 1] - obs.y
    ahead, lateral = c * ex + s * ey, -s * ex + c * ey
    dist = np.hypot(ahead, lateral)
    far = np.flatnonzero((np.arange(len(dist)) >= int(np.argmin(dist))) & (dist >= obs.lookahead))
    k = far[0] if len(far) else len(dist) - 1
    return obs.speed, obs.speed * 2.0 * lateral[k] / max(dist[k] ** 2, 1e-9)


def test_a_user_controller_is_a_sweep_grid_value(tmp_path):
    grid = {"controller": [steer_left], "lookahead": [0.2, 0.35]}
    with ProcessPoolExecutor(2) as ex:
        df = pp.sweep(grid, executor=ex, cache_dir=tmp_path, progress=False)
    assert (df["error"] == "").all() and df["reached_goal"].all()
    direct = pp.get_scenario("l_path").simulate(controller=steer_left, lookahead=0.35)
    assert df["rms_cross_track"].iloc[1] == pytest.approx(direct.metrics["rms_cross_track"])
    again = pp.sweep(grid, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert again.attrs["cached"] == 2
    # the key follows the function's name and source, not its address
    s = pp.get_scenario("l_path")
    assert sweeps.run_key(s, {"controller": steer_left}) != sweeps.run_key(s, {})
    assert sweeps.run_key(s, {"controller": steer_left}) != sweeps.run_key(
        s, {"controller": _sweep_counts})
    assert sweeps.callable_identity(steer_left).startswith(f"{__name__}.steer_left:")


# ------------------------------------------------------------------------------ study cache


_CALLS = []


@sweeps.cached_study
def _square_study(x, *, scale=1.0):
    _CALLS.append(x)
    return {"x": x, "value": scale * x * x}


def test_a_study_is_computed_once_then_read_back(tmp_path, monkeypatch):
    monkeypatch.setenv("PPBOOK_CACHE", str(tmp_path))
    _CALLS.clear()
    assert _square_study(3) == {"x": 3, "value": 9.0}
    assert _square_study(3, scale=1.0) == {"x": 3, "value": 9.0}     # defaults enter the key
    assert _CALLS == [3]
    assert _square_study(3, scale=2.0)["value"] == 18.0 and _CALLS == [3, 3]
    files = sorted((tmp_path / "studies").glob("*.pkl"))
    assert len(files) == 2
    monkeypatch.setattr(sweeps, "source_digest", lambda root=None: "other code")
    _square_study(3)
    assert _CALLS == [3, 3, 3]                                          # changed code: new key


def test_a_damaged_study_file_is_reported_and_recomputed(tmp_path, monkeypatch):
    monkeypatch.setenv("PPBOOK_CACHE", str(tmp_path))
    _CALLS.clear()
    _square_study(4)
    (path,) = (tmp_path / "studies").glob("*.pkl")
    path.write_bytes(path.read_bytes()[:-3])
    with pytest.warns(SweepCacheWarning, match="damaged"):
        assert _square_study(4)["value"] == 16.0
    assert _CALLS == [4, 4]
    assert _square_study(4)["value"] == 16.0 and _CALLS == [4, 4]       # rewritten whole


def test_the_study_key_follows_arguments_maps_and_code(monkeypatch):
    import numpy as np

    a = sweeps.study_key(_square_study.uncached, (np.arange(3.0),))
    assert a == sweeps.study_key(_square_study.uncached, (np.arange(3.0),), {"scale": 1.0})
    assert a != sweeps.study_key(_square_study.uncached, (np.arange(4.0),))
    with pytest.raises(TypeError):
        sweeps.study_key(_square_study.uncached, (object(),))
    monkeypatch.setattr(sweeps, "_maps_digest", lambda: "edited map")
    assert a != sweeps.study_key(_square_study.uncached, (np.arange(3.0),))


def test_ppbook_cache_off_computes_every_time(monkeypatch):
    monkeypatch.setenv("PPBOOK_CACHE", "off")
    _CALLS.clear()
    _square_study(5), _square_study(5)
    assert _CALLS == [5, 5] and sweeps.default_cache_dir() is None

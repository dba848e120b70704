"""Sweeps: the grid product on any Executor, errors in rows, the on-disk cache and resume."""

from __future__ import annotations

import hashlib
import itertools
import json
import os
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


# ------------------------------------------------------------------------------ batch files

GRID12 = {**GRID, "law": ["seed", "textbook"]}


@pytest.fixture(scope="module")
def reference12():
    return pp.sweep(GRID12, executor=InlineExecutor(), progress=False)


def _batch_files(folder):
    return sorted(Path(folder).glob(f"*{sweeps.BATCH_SUFFIX}"))


def test_each_batch_is_written_as_one_file_and_read_back(tmp_path, reference12):
    with ThreadPoolExecutor(1) as ex:                        # four batches of three
        df = pp.sweep(GRID12, executor=ex, cache_dir=tmp_path, progress=False)
    files = _batch_files(tmp_path)
    assert len(files) == 4 and list(tmp_path.glob("*.json")) == []
    keys = [json.loads(f.read_bytes().split(b"\n")[0])["keys"] for f in files]
    combos = [dict(zip(GRID12, v)) for v in itertools.product(*GRID12.values())]
    assert sorted(sum(keys, [])) == sorted(sweeps.run_key(pp.get_scenario("l_path"), p)
                                           for p in combos)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert df.attrs["computed"] == 12 and again.attrs["cached"] == 12
    for table in (df, again):
        pd.testing.assert_frame_equal(_metrics(table), _metrics(reference12))


def _killed_while_writing_the_third_batch(cache):
    """In a forked child: a sweep of four batches, killed (SIGKILL) half-way through writing
    the third batch's file, as a power cut would."""
    import signal

    from ppbook import files

    real, calls = files.atomic_write, []

    def dying(path, write, **kw):
        calls.append(path)
        if len(calls) < 3:
            return real(path, write, **kw)

        def half(tmp):
            write(tmp)
            data = tmp.read_bytes()
            tmp.write_bytes(data[: len(data) // 2])
            os.kill(os.getpid(), signal.SIGKILL)
        return real(path, half, **kw)

    files.atomic_write = dying
    with ThreadPoolExecutor(1) as ex:
        pp.sweep(GRID12, executor=ex, cache_dir=cache, progress=False)


def test_a_sweep_killed_mid_batch_loses_only_the_runs_in_flight(tmp_path, reference12):
    import multiprocessing as mp

    child = mp.get_context("fork").Process(target=_killed_while_writing_the_third_batch,
                                           args=(str(tmp_path),))
    child.start()
    child.join(120)
    assert child.exitcode == -9                             # killed, not finished
    assert len(_batch_files(tmp_path)) == 2                 # the half-written file never appears
    (left,) = tmp_path.glob(".*.tmp")                       # only its temporary file
    with warnings.catch_warnings():
        warnings.simplefilter("error")                       # nothing damaged to report
        df = pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert df.attrs["cached"] == 6 and df.attrs["computed"] == 6
    pd.testing.assert_frame_equal(_metrics(df), _metrics(reference12))
    assert left.exists()                                    # a writer may still own a new one
    os.utime(left, (left.stat().st_atime, left.stat().st_mtime - 2 * 86400))
    pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert not left.exists()                                # a day old: a killed writer's


def test_a_batch_file_of_another_layout_is_left_alone(tmp_path, reference12):
    with ThreadPoolExecutor(1) as ex:
        pp.sweep(GRID12, executor=ex, cache_dir=tmp_path, progress=False)
    victim = _batch_files(tmp_path)[0]
    header, _, body = victim.read_bytes().partition(b"\n")
    newer = json.dumps({**json.loads(header), "layout": sweeps.BATCH_LAYOUT + 1}).encode()
    victim.write_bytes(newer + b"\n" + body)                # as a later release might write it
    with warnings.catch_warnings():
        warnings.simplefilter("error")                       # not reported as damaged
        df = pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert df.attrs["cached"] == 9 and df.attrs["computed"] == 3
    assert victim.read_bytes() == newer + b"\n" + body      # nor rewritten
    pd.testing.assert_frame_equal(_metrics(df), _metrics(reference12))


def _damage(path, how):
    data = path.read_bytes()
    header, *lines = data.rstrip(b"\n").split(b"\n")
    if how == "truncate":                                    # the last run cut half-way
        path.write_bytes(data[: len(data) - len(lines[-1]) // 2])
    elif how == "edit":                                      # valid JSON, one number changed
        digest, _, doc = lines[1].partition(b" ")
        record = json.loads(doc)
        record["result"]["metrics"]["rms_cross_track"] = 123.0
        lines[1] = digest + b" " + json.dumps(record).encode()
        path.write_bytes(b"\n".join([header, *lines]) + b"\n")
    elif how == "header":
        path.write_bytes(b"\xff\x00garbage\n" + b"\n".join(lines) + b"\n")
    else:
        path.write_bytes(b"\xff\x00\x13" * 50)


@pytest.mark.parametrize("how, cached, recomputed", [
    ("truncate", 11, 1), ("edit", 11, 1),
    ("header", 12, 0),                                       # its runs' lines are intact
    ("garbage", 9, 0)])                                      # nothing names its runs
def test_a_damaged_batch_file_is_reported_repaired_and_its_lost_runs_recomputed(
        tmp_path, how, cached, recomputed, reference12):
    with ThreadPoolExecutor(1) as ex:
        pp.sweep(GRID12, executor=ex, cache_dir=tmp_path, progress=False)
    victim = _batch_files(tmp_path)[1]
    _damage(victim, how)
    with pytest.warns(SweepCacheWarning, match=victim.name):
        df = pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert df.attrs["cached"] == cached and df.attrs["computed"] == 12 - cached
    assert df.attrs["recomputed"] == recomputed
    pd.testing.assert_frame_equal(_metrics(df), _metrics(reference12))
    with warnings.catch_warnings():
        warnings.simplefilter("error")                       # repaired: no warning now
        again = pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert again.attrs["cached"] == 12


def test_old_single_run_files_and_batch_files_are_read_together(tmp_path, reference12):
    scenario = pp.get_scenario("l_path")
    combos = [dict(zip(GRID12, v)) for v in itertools.product(*GRID12.values())]
    # a file as the releases before batch files wrote it, built here field by field
    first = sweeps.run_one(scenario, combos[0])
    key = sweeps.run_key(scenario, combos[0])
    (tmp_path / f"{key}.json").write_text(json.dumps({
        "format": 3, "key": key, "version": "0.9", "scenario": "l_path",
        "params": {k: repr(v) for k, v in combos[0].items()}, "result": first,
        "checksum": hashlib.sha256(json.dumps(first, sort_keys=True).encode()).hexdigest()}))
    pp.sweep({"lookahead": [0.14], "waypoint_tolerance": [0.1], "law": ["seed", "textbook"]},
             executor=InlineExecutor(), cache_dir=tmp_path, progress=False)   # single-run files
    assert len(list(tmp_path.glob("*.json"))) == 3
    with ThreadPoolExecutor(2) as ex:
        mixed = pp.sweep(GRID12, executor=ex, cache_dir=tmp_path, progress=False)
    assert mixed.attrs["cached"] == 3 and mixed.attrs["computed"] == 9
    assert len(_batch_files(tmp_path)) >= 2                 # the nine new runs
    again = pp.sweep(GRID12, executor=InlineExecutor(), cache_dir=tmp_path, progress=False)
    assert again.attrs["cached"] == 12
    for table in (mixed, again):
        pd.testing.assert_frame_equal(_metrics(table), _metrics(reference12))


def _batched_sweep(cache, grid):
    """In a forked child: a batched sweep; its counts and the cache warnings it raised."""
    with warnings.catch_warnings(record=True) as caught, ThreadPoolExecutor(2) as ex:
        warnings.simplefilter("always")
        df = pp.sweep(grid, executor=ex, cache_dir=cache, progress=False)
    return dict(df.attrs), sum(issubclass(w.category, SweepCacheWarning) for w in caught)


def test_concurrent_batched_sweeps_on_one_cache(tmp_path, reference12):
    """The same sweep twice takes turns; overlapping sweeps (other locks) write side by side."""
    import multiprocessing as mp

    other = {**GRID12, "lookahead": [0.2, 0.35, 0.5]}
    with mp.get_context("fork").Pool(2) as pool:
        same = pool.starmap(_batched_sweep, [(str(tmp_path / "a"), GRID12)] * 2)
        overlapping = pool.starmap(_batched_sweep, [(str(tmp_path / "b"), GRID12),
                                                    (str(tmp_path / "b"), other)])
    assert sorted(c["computed"] for c, _ in same) == [0, 12]
    assert sorted(c["cached"] for c, _ in same) == [0, 12]
    assert all(c["computed"] + c["cached"] == 12 for c, _ in overlapping)
    assert [n for _, n in same + overlapping] == [0, 0, 0, 0]
    union = pp.sweep({**GRID12, "lookahead": [0.14, 0.2, 0.35, 0.5]}, executor=InlineExecutor(),
                     cache_dir=tmp_path / "b", progress=False)
    assert union.attrs["cached"] == 16
    pd.testing.assert_frame_equal(_metrics(union[union["lookahead"] != 0.5]),
                                  _metrics(reference12))


def test_a_sweep_run_builds_no_dataframe(monkeypatch):
    """A run's metrics come from the recorded arrays: run_one never builds a pandas table."""
    monkeypatch.setattr(pd, "DataFrame", lambda *a, **k: pytest.fail("a DataFrame was built"))
    for params in ({"lookahead": 0.3}, {"lookahead": 0.2, "target": "continuous"}):
        result = sweeps.run_one(pp.get_scenario("l_path"), params)
        assert result["error"] is None and result["metrics"]["reached_goal"]


def test_the_schedule_covers_every_task_once_in_shrinking_chunks():
    assert [len(b) for b in sweeps._batches(list(range(12)), ThreadPoolExecutor(1))] == [3] * 4
    chunks = sweeps._batches(list(range(1000)), ThreadPoolExecutor(2))
    sizes = [len(b) for b in chunks]
    assert sum(chunks, []) == list(range(1000))
    assert max(sizes) == 64 and sizes == sorted(sizes, reverse=True) and sizes[-1] < 32
    assert sweeps._batches([5, 7], InlineExecutor()) == [[5], [7]]


def test_the_shared_pool_is_reused_whatever_its_size():
    one = sweeps.shared_pool(1)
    try:
        assert sweeps.shared_pool() is one and sweeps.shared_pool(1) is one
        two = sweeps.shared_pool(2)
        assert two is not one and sweeps.shared_pool() is two
    finally:
        sweeps._shutdown_pool()


def test_the_run_key_is_the_json_text_of_the_effective_parameters():
    """run_key assembles its text from pre-encoded pieces: it equals the plain formula (the
    releases before), so their cache files keep their names."""
    from ppbook.config import _translate

    def plain(scenario, params):
        params, controller = sweeps._split_controller(params)
        try:
            flat = {k: repr(v) for k, v in scenario.parameters().flat().items()}
        except pp.PPBookError:
            flat = {"refused": repr(sorted(dict(scenario.params).items()))}
        try:
            given = _translate(params)
        except pp.PPBookError:
            given = {f"raw:{k}": v for k, v in params.items()}
        text = json.dumps({"scenario": scenario.key(), "controller": controller,
                           "params": sorted({**flat, **{k: repr(v) for k, v in given.items()}}
                                            .items()),
                           "source": sweeps.source_digest(), "format": sweeps.CACHE_FORMAT},
                          sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:32]

    runs = [{}, {"lookahead": 0.2}, {"L": 0.2, "law": "textbook"}, {"L": 0.2, "lookahead": 0.3},
            {"controller": steer_left, "lookahead": 0.35}, {"modo_pid": True},
            {"waypoint_tolerance": 0.05, "target": "continuous", "time_limit": 30.0}]
    for scenario in (pp.get_scenario(n) for n in pp.list_scenarios()):
        base = sweeps._scenario_base(scenario)
        for params in runs:
            assert sweeps.run_key(scenario, params) == plain(scenario, params)
            assert sweeps.run_key(scenario, params, base=base) == plain(scenario, params)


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

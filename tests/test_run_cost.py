"""The fixed cost of a run (issue 17.1): the lazy log, metrics on arrays with one shared
projection, the culled lidar and collision checks, the optional early stop for stalled runs."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pandas as pd
import pytest

import ppbook as pp
from ppbook import sim
from ppbook.errors import ParameterError
from ppbook.geometry import point_to_polyline_distance
from ppbook.lidar import Lidar, LidarParams, beam_angles
from ppbook.metrics import PathProjector, project_onto_path
from ppbook.motion_metrics import PROGRESS_EPS, longest_stall, overshoot
from ppbook.world import World

SERPENTINE = np.column_stack([np.linspace(0, 4, 81), 0.5 * np.sin(np.linspace(0, 4, 81) * 1.6)])


def _missions():
    """Runs of every kind the metrics see: each controller, lag and noise, the replanner."""
    box = pp.Box((2.0, 0.05), (0.3, 0.3))
    return {
        "textbook continuous": pp.simulate(SERPENTINE, target="continuous", law="textbook"),
        "seed, large L": pp.simulate([[0, 0], [2, 0], [2, 2], [0, 2]], lookahead=1.0,
                                     law="textbook"),
        "pid": pp.simulate([[0, 0], [1, 0], [1, 1], [2, 1]], controller="pid"),
        "rpp, lag and noise": pp.simulate(SERPENTINE, controller="regulated_pure_pursuit",
                                          actuator_tau=0.1, odometry_noise_linear=0.05),
        "replanner": pp.simulate([[0, 0], [4, 0]], obstacles=[box], replan=True,
                                 collision_monitor=False),
        "curvy stalls": pp.get_scenario("curvy").simulate(waypoint_tolerance=0.002, law="textbook"),
    }


@pytest.fixture(scope="module")
def missions():
    return _missions()


# ------------------------------------------------------------------ the lazy log


def test_metrics_and_a_sweep_never_build_the_log(monkeypatch):
    def refuse(self):
        raise AssertionError("a DataFrame was built")

    monkeypatch.setattr(sim._Table, "frame", refuse)
    run = pp.simulate(SERPENTINE, target="continuous")
    assert run.metrics["reached_goal"] and run.metrics["ticks"] > 100
    assert isinstance(run.__dict__["_log"], sim._Table)           # still the recorded columns
    row = pp.sweeps.run_one(pp.get_scenario("default_obstacle"), {"lookahead": 0.3})
    assert row["error"] is None and row["metrics"]["obstacles_avoided"] >= 1


def test_the_log_is_built_once_with_the_columns_and_dtypes_of_the_loop():
    run = pp.simulate(SERPENTINE, target="continuous", replan=True,
                      obstacles=[pp.Box((2.0, 0.6), (0.3, 0.3))])
    log = run.log
    assert isinstance(log, pd.DataFrame) and run.log is log
    assert tuple(log.columns) == sim.COLUMNS and len(log) == run.metrics["ticks"]
    assert isinstance(log.index, pd.RangeIndex)
    for c in sim.COLUMNS:
        want = (np.int64 if c in sim._INT_COLUMNS else bool if c in sim._BOOL_COLUMNS
                else np.float64)
        assert log[c].dtype == want, c
    assert isinstance(run.events, pd.DataFrame)
    assert tuple(run.events.columns) == sim.EVENT_COLUMNS


def test_a_run_pickles_before_and_after_its_log_is_built():
    run = pp.simulate([[0, 0], [2, 0], [2, 2]])
    early = pickle.loads(pickle.dumps(run))              # still the recorded columns
    pd.testing.assert_frame_equal(early.log, run.log)
    late = pickle.loads(pickle.dumps(run))               # the DataFrame
    pd.testing.assert_frame_equal(late.log, run.log)
    assert late.metrics.keys() == run.metrics.keys() and late.events.empty
    assert all(v == late.metrics[k] or v != v for k, v in run.metrics.items())


def test_a_run_still_takes_a_dataframe_log():
    run = pp.simulate([[0, 0], [2, 0], [2, 2]])
    copy = sim.Run(log=run.log.copy(), metrics=dict(run.metrics), params=run.params,
                   path=run.path)
    pd.testing.assert_frame_equal(copy.log, run.log)
    assert copy.events is None


# ------------------------------------------------------------------ metrics on arrays


def _reference_stall(t, progress, moving, eps=PROGRESS_EPS):
    """The stall rule written out tick by tick (no vectorising)."""
    longest, anchor, best, anchor_best = 0.0, None, -math.inf, None
    for tk, pk, mk in zip(t, progress, moving):
        if not mk:
            continue
        if anchor is None:
            anchor, best, anchor_best = tk, pk, pk
            continue
        if pk > best:
            best = pk
            if best - anchor_best >= eps:
                longest, anchor, anchor_best = max(longest, tk - anchor), tk, best
        last = tk
    return max(longest, last - anchor) if anchor is not None else 0.0


def test_one_projection_matches_brute_force_distances_and_samples(missions):
    for name, run in missions.items():
        xy = run.log[["x", "y"]].to_numpy()
        for path in (run.path, *run.appended):
            proj = project_onto_path(xy, path)
            ref = point_to_polyline_distance(xy, path)
            assert np.max(np.abs(proj.distance - ref)) < 1e-12, name
            pr = PathProjector(path)
            d = np.hypot(xy[:, None, 0] - pr.samples[None, :, 0],
                         xy[:, None, 1] - pr.samples[None, :, 1])
            near = d.argmin(axis=1)                      # the nearest sample, by brute force
            assert np.array_equal(proj.progress, pr.arc[near]), name
            assert np.allclose(np.abs(proj.offset), d.min(axis=1), rtol=0, atol=1e-15), name
            assert np.array_equal(pr.progress(xy), proj.progress), name


def _numpy_distances(projector, xy, k=4):
    """The exact candidate-segment distances as numpy computed them before the compiled kernel."""
    q = projector.path
    _, idx = projector.tree.query(xy, k=k)
    a, b = q[:-1], q[1:]
    ax, ay = a[:, 0], a[:, 1]
    abx, aby = b[:, 0] - ax, b[:, 1] - ay
    ab2 = abx * abx + aby * aby
    cand = projector.segment[idx]
    cand = np.concatenate([cand - 1, cand, cand + 1], axis=1).clip(0, len(a) - 1)
    apx, apy = xy[:, :1] - ax[cand], xy[:, 1:] - ay[cand]
    bx, by, l2 = abx[cand], aby[cand], ab2[cand]
    t = np.clip((apx * bx + apy * by) / np.where(l2 > 0, l2, 1.0), 0.0, 1.0)
    return np.hypot(apx - t * bx, apy - t * by).min(axis=1)


def test_the_compiled_projection_equals_the_numpy_one_bit_for_bit(missions):
    rng = np.random.default_rng(2)
    for name, run in missions.items():
        xy = run.log[["x", "y"]].to_numpy()
        for path in (run.path, *run.appended):
            pr = PathProjector(path)
            assert np.array_equal(pr.project(xy).distance, _numpy_distances(pr, xy)), name
            far = xy + rng.normal(0, 0.3, xy.shape)              # off the path as well
            assert np.array_equal(pr.project(far).distance, _numpy_distances(pr, far)), name


def test_metrics_equal_a_straightforward_reference(missions):
    for name, run in missions.items():
        m, log = run.metrics, run.log
        xy = log[["x", "y"]].to_numpy()
        stop = log["stop"].to_numpy()
        ct = np.min([point_to_polyline_distance(xy, p) for p in (run.path, *run.appended)], axis=0)
        assert m["rms_cross_track"] == pytest.approx(np.sqrt(np.mean(ct ** 2)), abs=1e-12), name
        assert m["max_cross_track"] == pytest.approx(ct.max(), abs=1e-12), name
        assert m["max_deviation_original"] == pytest.approx(
            point_to_polyline_distance(xy, run.path).max(), abs=1e-12), name
        pr = PathProjector(run.path)
        d = np.hypot(xy[:, None, 0] - pr.samples[None, :, 0], xy[:, None, 1] - pr.samples[None, :, 1])
        near = d.argmin(axis=1)
        off = xy - pr.samples[near]
        side = np.sign(pr.tangent[near, 0] * off[:, 1] - pr.tangent[near, 1] * off[:, 0])
        signed = np.where(side == 0, 1.0, side) * d.min(axis=1)
        assert m["overshoot"] == pytest.approx(overshoot(signed[~stop]), abs=1e-15), name
        t = log["t"].to_numpy()
        assert m["stagnation_time"] == _reference_stall(t, pr.arc[near], ~stop), name
        assert m["stagnation_time"] == longest_stall(t, pr.arc[near], ~stop), name
        # the DataFrame and the recorded columns give the same metrics
        again = pp.metrics.run_metrics(log, run.path, m["stop_reason"], dt=run.params.sim.dt,
                                       world=World(run.gridmap, run.obstacles, run.params.robot),
                                       segments=[run.path, *run.appended], events=run.events)
        assert again.keys() == m.keys()
        for k, v in m.items():
            assert v == again[k] or (v != v and again[k] != again[k]), (name, k)
    assert missions["curvy stalls"].metrics["stagnated"]          # the stall rule is exercised


# ------------------------------------------------------------------ the early stop


def test_a_stalled_run_stops_early_as_stagnated_and_nothing_before_changes():
    sc = pp.get_scenario("curvy")
    kw = dict(waypoint_tolerance=0.002, law="textbook")
    full = sc.simulate(**kw)
    early = sc.simulate(**kw, stagnation_stop=10.0)
    assert full.metrics["stop_reason"] == "time_limit"
    m = early.metrics
    assert m["stop_reason"] == "stagnated" and not m["reached_goal"]
    assert math.isnan(m["time_to_goal"])
    assert 10.0 <= m["stagnation_time"] < 11.0 + 1e-9        # checked every simulated second
    assert m["ticks"] < full.metrics["ticks"] / 3
    pd.testing.assert_frame_equal(early.log, full.log.iloc[:m["ticks"]])
    assert "stagnated" in sim.STOP_REASONS
    row = pp.sweeps.run_one(sc, {**kw, "stagnation_stop": 10.0})
    assert row["metrics"]["stop_reason"] == "stagnated"


def test_the_early_stop_is_off_by_default_and_spares_moving_runs():
    assert pp.Params().sim.stagnation_stop == 0.0
    run = pp.simulate(SERPENTINE, target="continuous", stagnation_stop=3.0)
    assert run.metrics["stop_reason"] == "goal"
    pd.testing.assert_frame_equal(run.log, pp.simulate(SERPENTINE, target="continuous").log)


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf, "10"])
def test_a_bad_stagnation_stop_is_refused(bad):
    with pytest.raises(ParameterError, match="stagnation_stop"):
        pp.simulate([[0, 0], [1, 0]], stagnation_stop=bad)


def test_every_stop_reason_comes_from_the_one_list(missions):
    from ppbook.replanner import REPLANNER_STOPS

    assert set(REPLANNER_STOPS) <= set(sim.OBSTACLE_STOPS) <= set(sim.STOP_REASONS)
    assert len(set(sim.STOP_REASONS)) == len(sim.STOP_REASONS)
    for run in missions.values():
        assert run.metrics["stop_reason"] in sim.STOP_REASONS


# ------------------------------------------------------------------ the compiled loop


L_PATH = [[0, 0], [2, 0], [2, 2]]
SQUARE = [[0, 0], [2, 0], [2, 2], [0, 2]]
BOX = pp.Box((2.0, 0.05), (0.3, 0.3))
#: runs of every kind the compiled loop takes: each controller and waypoint supply, lag, delay,
#: noise, the curvature-adaptive L, every way the world or the early stop ends a run
COMPILED = {
    "textbook continuous": lambda: pp.simulate(SERPENTINE, target="continuous", law="textbook"),
    "seed": lambda: pp.simulate(L_PATH),
    "seed, large L": lambda: pp.simulate(SQUARE, lookahead=1.0, law="textbook"),
    "seed, passed target let go": lambda: pp.simulate(SQUARE, lookahead=0.6, law="textbook",
                                                      release_passed_target="always"),
    "seed, fixed L at the end": lambda: pp.simulate(L_PATH, adaptive_end_lookahead=False),
    "sequential": lambda: pp.simulate(SERPENTINE, target="sequential"),
    "lateral pid": lambda: pp.simulate(SERPENTINE, controller="lateral_pid", lateral_ki=0.1,
                                       lateral_kd=0.05),
    "rpp, lag and noise": lambda: pp.simulate(SERPENTINE, controller="regulated_pure_pursuit",
                                              actuator_tau=0.1, odometry_noise_linear=0.05),
    "rpp, rotating at corners": lambda: pp.simulate(SQUARE, controller="regulated_pure_pursuit",
                                                    use_velocity_scaled_lookahead=False),
    "delay and lag": lambda: pp.simulate(SERPENTINE, command_delay=0.15, actuator_tau=0.05,
                                         target="continuous"),
    "curvature-adaptive L": lambda: pp.simulate(SERPENTINE, curvature_gain=2.0, lookahead=0.5,
                                                target="continuous", law="textbook"),
    "odometry noise": lambda: pp.simulate(L_PATH, odometry_noise_angular=0.05,
                                          odometry_noise_linear=0.02, seed=3),
    "stalls to the time limit": lambda: pp.get_scenario("curvy").simulate(
        waypoint_tolerance=0.002, law="textbook"),
    "stagnated": lambda: pp.get_scenario("curvy").simulate(waypoint_tolerance=0.002,
                                                           law="textbook", stagnation_stop=5.0),
    "collision": lambda: pp.simulate([[0, 0], [4, 0]], obstacles=[BOX]),
    "collision with delay and lag": lambda: pp.simulate([[0, 0], [4, 0]], obstacles=[BOX],
                                                        command_delay=0.1, actuator_tau=0.1),
    "obstacle appearing behind": lambda: pp.simulate(
        [[0, 0], [4, 0]], obstacles=[pp.Box((2.0, 0.05), (0.3, 0.3), appear_at=20.0)]),
    "start blocked": lambda: pp.simulate([[0, 0], [4, 0]], obstacles=[pp.Cylinder((0.05, 0), 0.2)]),
    "a map's walls": lambda: pp.get_scenario("default_no_obstacle").simulate(),
    "a wall hit": lambda: pp.get_scenario("default_no_obstacle").simulate(lookahead=1.2,
                                                                          law="textbook"),
    "left the map": lambda: pp.simulate(
        [[0.5, 0.5], [3.0, 0.5]], gridmap=pp.GridMap(np.zeros((20, 40), np.int8), 0.05)),
}


def _python_loop(monkeypatch, build):
    """The run ``build()`` makes, simulated by the Python loop (the oracle: the old code)."""
    with monkeypatch.context() as m:
        m.setattr(sim, "_compiled_kinds", lambda ctrl: None)
        return build()


@pytest.mark.parametrize("name", COMPILED)
def test_the_compiled_loop_equals_the_python_loop_bit_for_bit(name, monkeypatch):
    from ppbook import _tracking

    calls = []
    track = _tracking.track
    monkeypatch.setattr(_tracking, "track", lambda *a: calls.append(1) or track(*a))
    fast = COMPILED[name]()
    assert calls, "the compiled loop did not run"
    slow = _python_loop(monkeypatch, COMPILED[name])
    assert isinstance(fast.__dict__["_log"], sim._Table) and fast.__dict__["_log"].block is not None
    pd.testing.assert_frame_equal(fast.log, slow.log, check_exact=True)
    assert fast.metrics.keys() == slow.metrics.keys()
    for k, v in slow.metrics.items():
        assert fast.metrics[k] == v or (v != v and fast.metrics[k] != fast.metrics[k]), (name, k)


def test_the_compiled_loop_covers_every_stop_it_can_meet():
    reasons = {name: build().metrics["stop_reason"] for name, build in COMPILED.items()}
    assert {"goal", "time_limit", "stagnated", "collision", "start_blocked",
            "left_map"} <= set(reasons.values())
    assert reasons["a wall hit"] == "collision" and reasons["left the map"] == "left_map"


def test_runs_the_compiled_loop_does_not_take_use_the_python_loop(monkeypatch):
    from ppbook import _tracking

    monkeypatch.setattr(_tracking, "track", lambda *a: pytest.fail("compiled loop used"))
    assert pp.simulate(L_PATH, controller="pid").metrics["reached_goal"]
    assert pp.simulate(L_PATH, controller=lambda obs: (0.1, 0.0), time_limit=1.0)
    run = pp.simulate([[0, 0], [4, 0]], obstacles=[pp.Box((2.0, 0.6), (0.3, 0.3))], replan=True)
    assert run.metrics["reached_goal"]
    monkeypatch.setattr(sim, "COMPILED_TICKS", 100)        # a time limit too long to allocate
    assert pp.simulate(L_PATH).metrics["reached_goal"]


def test_the_compiled_hypot_is_pythons():
    from ppbook import _tracking

    rng = np.random.default_rng(11)
    a = rng.standard_normal(20000) * 10.0 ** rng.integers(-8, 6, 20000)
    b = a * rng.choice([1.0, -0.5, 1e-3, 1e-9, 0.0], 20000) + rng.standard_normal(20000) * 1e-4
    pairs = [*zip(a.tolist(), b.tolist()), (0.0, 0.0), (3.0, -4.0), (-0.0, 2.0), (math.inf, 1.0),
             (1.0, -math.inf), (1e-310, 1e-310), (5e-324, 0.0)]
    for x, y in pairs:
        assert _tracking.hypot(x, y) == math.hypot(x, y), (x, y)
    assert math.isnan(_tracking.hypot(math.nan, 1.0))


def test_the_first_hit_is_the_loops_checks_pose_after_pose():
    rng = np.random.default_rng(5)
    gridmap = pp.load_map("default")
    obstacles = [pp.Box(tuple(rng.uniform(-1, 3, 2)), (0.3, 0.3), appear_at=float(rng.choice(
        [0.0, 3.0]))) for _ in range(6)] + [pp.Cylinder(tuple(rng.uniform(-1, 3, 2)), 0.2)]
    x0, y0, x1, y1 = gridmap.extent
    found = set()
    for world in (World(gridmap, obstacles), World(gridmap), World(None, obstacles)):
        for _ in range(40):
            n = 60
            start = rng.uniform([x0 - 0.3, y0 - 0.3], [x1 + 0.3, y1 + 0.3])
            xy = start + np.cumsum(rng.normal(0, 0.05, (n, 2)), axis=0)
            yaw, t = rng.uniform(-3, 3, n), np.arange(n) * 0.1
            want = None
            for k in range(n):
                if not world.inside(xy[k, 0], xy[k, 1]):
                    want = (k, "left_map")
                elif world.collides(xy[k, 0], xy[k, 1], yaw[k], t[k]):
                    want = (k, "collision")
                if want:
                    break
            assert world.first_hit(xy[:, 0], xy[:, 1], yaw, t) == want
            found.add(want and want[1])
    assert found == {None, "left_map", "collision"}


# ------------------------------------------------------------------ culled lidar and collisions


def _rays(pose, boxes, circles, params):
    """Every beam against every obstacle, vectorised, nothing culled (the exact hit)."""
    x, y, yaw = pose
    a = yaw + beam_angles(params.lidar_beams)
    best = np.full(len(a), np.inf)
    dx, dy = np.cos(a), np.sin(a)
    for bx, by, hx, hy, byaw in boxes:
        c, s = math.cos(byaw), math.sin(byaw)
        px, py = c * (x - bx) + s * (y - by), -s * (x - bx) + c * (y - by)
        ux, uy = c * dx + s * dy, -s * dx + c * dy
        with np.errstate(divide="ignore", invalid="ignore"):
            ta, tb = (-hx - px) / ux, (hx - px) / ux
            tc, td = (-hy - py) / uy, (hy - py) / uy
        t0 = np.maximum(np.minimum(ta, tb), np.minimum(tc, td))
        t1 = np.minimum(np.maximum(ta, tb), np.maximum(tc, td))
        hit = (t0 <= t1) & (t1 >= 0)
        best = np.where(hit, np.minimum(best, np.maximum(t0, 0.0)), best)
    for cx, cy, r in circles:
        qx, qy = x - cx, y - cy
        b = qx * dx + qy * dy
        disc = b * b - (qx * qx + qy * qy - r * r)
        root = np.sqrt(np.maximum(disc, 0.0))
        hit = (disc >= 0) & (-b + root >= 0)
        best = np.where(hit, np.minimum(best, np.maximum(-b - root, 0.0)), best)
    kind = np.where(best <= params.range_max, 2, 0)
    out = np.where(best > params.range_max, np.inf, np.where(best < params.range_min, np.nan, best))
    return out, kind


def test_the_culled_lidar_sees_what_every_beam_against_every_obstacle_sees():
    rng = np.random.default_rng(7)
    params = LidarParams()
    for trial in range(12):
        obstacles = []
        for _ in range(25):
            c = tuple(rng.uniform(-6, 6, 2))
            if rng.random() < 0.6:
                obstacles.append(pp.Box(c, tuple(rng.uniform(0.1, 1.2, 2)), yaw=rng.uniform(-3, 3)))
            else:
                obstacles.append(pp.Cylinder(c, rng.uniform(0.05, 0.8)))
        world = World(None, obstacles)
        lidar = Lidar(world, params)
        boxes, circles = pp.lidar.obstacle_arrays(obstacles)
        for _ in range(5):
            pose = (*rng.uniform(-4, 4, 2), rng.uniform(-4, 4))
            if trial == 0:                                  # inside a bounding circle
                pose = (*obstacles[0].center, 0.3)
            got = lidar.scan(pose)
            want, kind = _rays(pose, boxes, circles, params)
            assert np.array_equal(np.isnan(got), np.isnan(want))
            assert np.array_equal(np.isinf(got), np.isinf(want))
            fin = np.isfinite(want)
            assert np.allclose(got[fin], want[fin], rtol=0, atol=1e-9)
            assert np.array_equal(lidar.labels, kind)


@pytest.mark.parametrize("model", ["rectangle", "circle"])
def test_culled_collision_checks_equal_testing_every_obstacle(model):
    rng = np.random.default_rng(3)
    obstacles = [pp.Box(tuple(rng.uniform(0, 6, 2)), (0.3, 0.2), yaw=float(rng.uniform(-1, 1)),
                        appear_at=float(rng.choice([0.0, 5.0]))) for _ in range(15)]
    obstacles += [pp.Cylinder(tuple(rng.uniform(0, 6, 2)), 0.15) for _ in range(10)]
    world = World(None, obstacles, pp.RobotParams(footprint_model=model))
    hits = 0
    for k, y in enumerate(np.arange(-0.2, 6.2, 0.1)):        # a raster through the field
        xs = np.arange(-0.2, 6.2, 0.03)
        for j, x in enumerate(xs if k % 2 == 0 else xs[::-1]):
            yaw, t = float(rng.uniform(-3, 3)), 0.01 * (k * len(xs) + j)
            want = any(world.footprint.touches(o, x, y, yaw) for o in obstacles if o.present(t))
            assert world.collides(x, y, yaw, t) == want
            hits += want
    assert 100 < hits < 0.5 * 64 * len(xs)


def test_notebook_06s_speed_sweep_stops_stalled_runs_and_no_row_passes_or_fails_otherwise():
    from ppbook.lessons import n06_lookahead_and_tolerance_studies as n06

    (grid, scenarios), = n06.grids()["speed"]
    assert grid["stagnation_stop"] == [n06.SPEED_STALL_STOP]
    kw = dict(executor=pp.sweeps.InlineExecutor(), progress=False)
    early = pp.sweep(grid, list(scenarios), **kw)
    full = pp.sweep({k: v for k, v in grid.items() if k != "stagnation_stop"}, list(scenarios), **kw)
    assert (early["stop_reason"] == "stagnated").sum() >= 10
    assert early["ticks"].sum() < 0.5 * full["ticks"].sum()
    pd.testing.assert_series_equal(n06.failed(early), n06.failed(full))
    by = ("law", "scenario", "speed_normal")
    pd.testing.assert_series_equal(n06.min_loop_free_tolerance(early, by=by),
                                   n06.min_loop_free_tolerance(full, by=by))
    same = early["stop_reason"] != "stagnated"          # the runs it did not stop are unchanged
    cols = [c for c in full.columns if c != "error"]
    pd.testing.assert_frame_equal(early.loc[same, cols], full.loc[same, cols])

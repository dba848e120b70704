"""Parameters: flat names, the seed's parametros.yaml, the writer, errors."""

from __future__ import annotations

import math

import pytest

import ppbook as pp
from ppbook.config import SEED_NAMES, Params, load_params, parameter_names, save_params
from ppbook.errors import ParameterError, PPBookError, PPBookFileNotFoundError

SEED_YAML = """\
modo_pid: false
interp_dim: 3
escala_npoints: 40
L: 0.14
wp_tolerancia: 0.055
velocidad_normal: 0.2
velocidad_replan: 0.08
modo_replanificar: false
ang_ini: 30
ang_fin: 330
longitud_tramos_modo_2: 0.8
"""


def test_defaults_are_the_seeds_values():
    p = Params()
    assert p.pure_pursuit.lookahead == 0.2
    assert p.pure_pursuit.waypoint_tolerance == 0.05
    assert p.sim.dt == 0.05
    assert p.pure_pursuit.speed_normal == 0.22
    assert p.replanner.front_window_deg == 45.0 and p.replanner.detect_distance == 1.3
    assert (p.robot.max_speed, p.robot.max_yaw_rate) == (0.22, 2.84)
    assert (p.go_to_goal.kp, p.go_to_goal.ka, p.go_to_goal.kb) == (3.0, 8.0, -1.5)


def test_seed_parametros_yaml_is_read_through_the_glossary(tmp_path):
    path = tmp_path / "parametros.yaml"
    path.write_text(SEED_YAML, encoding="utf-8")
    p = load_params(path)
    assert p.pure_pursuit.lookahead == 0.14
    assert p.pure_pursuit.waypoint_tolerance == 0.055
    assert (p.pure_pursuit.speed_normal, p.pure_pursuit.speed_replan) == (0.2, 0.08)
    assert p.interpolation.points_per_m == 40 and p.interpolation.interp_dim == 3
    assert p.replanner.front_window_deg == 30.0
    assert p.replanner.mode2_segment_length == 0.8
    assert p.controller == "pure_pursuit" and p.replan is False
    assert load_params({"modo_pid": True}).controller == "pid"


def test_ppbook_names_and_nested_layout_round_trip(tmp_path):
    p = Params.build(lookahead=0.35, law="textbook", target="continuous", dt=0.02,
                     actuator_tau=0.1, kb=-2.0, lateral_kd=0.3, front_window_deg=60.0)
    out = save_params(p, tmp_path / "sub" / "p.yaml")
    assert load_params(out) == p
    assert not [f for f in out.parent.iterdir() if f.name.startswith(".")]


def test_seed_names_writer_round_trips_the_seed_fields(tmp_path):
    path = tmp_path / "parametros.yaml"
    path.write_text(SEED_YAML, encoding="utf-8")
    p = load_params(path)
    again = load_params(save_params(p, tmp_path / "again.yaml", seed_names=True))
    assert again == p


def test_unknown_key_lists_close_matches(tmp_path):
    with pytest.raises(ParameterError, match="'lookahead'"):
        load_params({"lookahed": 0.2})
    with pytest.raises(ParameterError, match="wp_tolerancia"):
        load_params({"wp_tolerance": 0.2})
    with pytest.raises(ParameterError, match="unknown parameter"):
        pp.simulate([[0, 0], [1, 0]], banana=1)


def test_conflicting_seed_keys_are_an_error():
    with pytest.raises(ParameterError, match="keep one"):
        load_params({"wp_tolerancia": 0.05, "tolerancia_wp_replan": 0.1})
    assert load_params({"wp_tolerancia": 0.1, "tolerancia_wp_replan": 0.1}).pure_pursuit.\
        waypoint_tolerance == 0.1


def test_bad_values_and_files(tmp_path):
    with pytest.raises(ParameterError, match="lookahead"):
        load_params({"L": -0.2})
    with pytest.raises(ParameterError, match="dt"):
        Params.build(dt=math.nan)
    with pytest.raises(PPBookFileNotFoundError):
        load_params(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("L: [0.2\n", encoding="utf-8")
    with pytest.raises(PPBookError, match="YAML"):
        load_params(bad)
    listy = tmp_path / "list.yaml"
    listy.write_text("- 1\n- 2\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="mapping"):
        load_params(listy)


def test_every_name_is_accepted_by_simulate_and_seed_names_map_to_real_fields():
    names = parameter_names()
    assert len(names) == len(set(names))
    assert set(SEED_NAMES.values()) <= set(names)
    p = Params()
    flat = p.flat()
    assert set(flat) == set(names)
    assert p["lookahead"] == 0.2


def test_simulate_takes_a_parameter_file(tmp_path):
    path = tmp_path / "parametros.yaml"
    path.write_text("L: 0.35\nvelocidad_normal: 0.15\n", encoding="utf-8")
    run = pp.simulate([[0, 0], [1, 0], [1, 1]], params=path, target="continuous")
    assert run.params.pure_pursuit.lookahead == 0.35
    assert run.log.v.iloc[0] == 0.15


# ------------------------------------------------------------------ strict parameters


def test_every_path_refuses_a_bad_controller_or_switch_at_once(tmp_path):
    from ppbook.controllers import PurePursuitParams

    bad_yaml = tmp_path / "p.yaml"
    bad_yaml.write_text("modo_pid: false\ncontroller: bogus\n", encoding="utf-8")
    attempts = [lambda: Params(controller="bogus"), lambda: Params.build(controller="bogus"),
                lambda: Params().replace(controller="bogus"), lambda: load_params(bad_yaml),
                lambda: Params(replan="no"), lambda: Params.build(replan="no"),
                lambda: Params.build(collision_monitor="no"),
                lambda: Params.build(adaptive_end_lookahead=1),
                lambda: PurePursuitParams(adaptive_end_lookahead="yes"),
                lambda: Params(pure_pursuit={"lookahead": 0.2})]
    for attempt in attempts:
        with pytest.raises(ParameterError):
            attempt()


def test_a_bad_parameter_yaml_is_a_parameter_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("L: [0.2\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="YAML"):
        load_params(bad)


def test_a_parameter_the_controller_ignores_draws_one_warning_naming_it():
    import warnings

    from ppbook.errors import IgnoredParameterWarning

    path = [[0, 0], [1.0, 0]]
    with pytest.warns(IgnoredParameterWarning, match="lookahead") as record:
        pp.simulate(path, controller="pid", lookahead=0.3, speed_normal=0.1, kp=2.0)
    assert len(record) == 1 and "speed_normal" in str(record[0].message)
    assert "kp" not in str(record[0].message).split("ignores")[1]
    with pytest.warns(IgnoredParameterWarning, match="law"):
        pp.simulate(path, controller="regulated_pure_pursuit", law="textbook")
    with pytest.warns(IgnoredParameterWarning, match="mode2_segment_length"):
        pp.config.warn_ignored(Params.build(replan=True, strategy="costmap"),
                               ["mode2_segment_length", "detect_distance"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pp.simulate(path, lookahead=0.3)                 # used: no warning
        pp.simulate(path, controller="pid")              # nothing given: no warning


# ------------------------------------------------------------------ one source for each default


def _owning_defaults():
    """Parameter name -> the one default it must not restate (a literal), from its owner."""
    from ppbook import costmap
    from ppbook.controllers import GoToGoalParams, PurePursuitParams
    from ppbook.interpolation import InterpolationParams
    from ppbook.robot import RobotParams

    return {
        "inflation_radius": costmap.SEED_INFLATION_RADIUS,
        "cost_scaling_factor": costmap.SEED_COST_SCALING_FACTOR,
        "half_side": costmap.SEED_FOOTPRINT_HALF_SIDE,
        "footprint_padding": costmap.SEED_FOOTPRINT_PADDING,
        "lethal_threshold": costmap.LETHAL_THRESHOLD, "occupied": costmap.LETHAL_THRESHOLD,
        "kp": GoToGoalParams.kp, "ka": GoToGoalParams.ka, "kb": GoToGoalParams.kb,
        "points_per_m": InterpolationParams.points_per_m,
        "speed": PurePursuitParams.speed_normal, "speed_normal": PurePursuitParams.speed_normal,
        "v": RobotParams.max_speed, "max_speed": RobotParams.max_speed,
        "w_max": RobotParams.max_yaw_rate,
    }


def _literal(node):
    import ast

    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        inner = _literal(node.operand)
        return None if inner is None else -inner
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return node.value
    return None


def _restatements(tree, owned):
    """(line, what) of each literal copy of an owned default: a keyword default or argument of
    an owned name, ``inflate(map, <radius>, <scaling>)`` and ``square_footprint(<half side>)``."""
    import ast

    found = []
    for node in ast.walk(tree):
        pairs = []
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            a = node.args
            positional = a.posonlyargs + a.args
            pairs += list(zip(positional[len(positional) - len(a.defaults):], a.defaults))
            pairs += [(arg, d) for arg, d in zip(a.kwonlyargs, a.kw_defaults) if d is not None]
            pairs = [(arg.arg, d) for arg, d in pairs]
        elif isinstance(node, ast.Call):
            pairs = [(k.arg, k.value) for k in node.keywords if k.arg]
            name = getattr(node.func, "id", getattr(node.func, "attr", ""))
            if name == "inflate" and len(node.args) >= 3:
                pairs += [("inflation_radius", node.args[1]), ("cost_scaling_factor", node.args[2])]
            if name == "square_footprint" and node.args:
                pairs.append(("half_side", node.args[0]))
        for name, value in pairs:
            if name in owned and _literal(value) == owned[name]:
                found.append((node.lineno, f"{name}={_literal(value)!r}"))
    return found


def test_no_default_is_restated_as_a_literal():
    """Issue 15 §3: the seed costmap settings, the Burger's speed, kP/kA/kB, points_per_m and the
    occupancy threshold are defined once (costmap.py, robot.py, controllers.py, interpolation.py)
    and referred to everywhere else: a literal copy in the package or the benchmarks fails here."""
    import ast
    from pathlib import Path

    root = Path(pp.__file__).parent
    owned = _owning_defaults()
    copies = []
    for path in sorted([*root.rglob("*.py"), *(root.parents[1] / "benchmarks").glob("*.py")]):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        copies += [f"{path.name}:{line}: {what}" for line, what in _restatements(tree, owned)]
    assert not copies, "restated defaults (refer to the owning constant instead):\n" + "\n".join(copies)


def test_the_restatement_check_finds_a_copy():
    import ast

    tree = ast.parse("def f(kb=-1.5, points_per_m=60.0, x=3.0):\n"
                     "    return inflate(m, 3.0, 1.2, footprint=square_footprint(0.5))\n")
    found = sorted(what for _, what in _restatements(tree, _owning_defaults()))
    assert found == ["cost_scaling_factor=1.2", "half_side=0.5", "inflation_radius=3.0",
                     "kb=-1.5", "points_per_m=60.0"]


def test_params_defaults_are_the_owning_constants():
    from ppbook import costmap
    from ppbook.controllers import GoToGoalParams
    from ppbook.robot import RobotParams

    p = Params()
    assert p.interpolation.points_per_m == 60
    assert (p.robot.max_speed, p.robot.footprint_width) == (RobotParams.max_speed,
                                                            RobotParams.footprint_width)
    assert p.pure_pursuit.speed_normal == p.robot.max_speed     # the seed gives none: the Burger's
    assert (p.go_to_goal.kp, p.go_to_goal.ka, p.go_to_goal.kb) == (
        GoToGoalParams.kp, GoToGoalParams.ka, GoToGoalParams.kb)
    assert costmap.ObstacleDistance.__init__.__kwdefaults__["occupied"] == costmap.LETHAL_THRESHOLD

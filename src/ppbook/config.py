"""Parameters of a mission and the seed's ``parametros.yaml``.

:class:`Params` gathers one frozen dataclass per component; every field has a unique name, so
``pp.simulate(path, lookahead=0.35, dt=0.05)`` can address any of them by name. The seed's
Spanish names are translated in one place, :data:`SEED_NAMES` (the glossary of
ARCHITECTURE.md).

>>> p = Params.build(lookahead=0.35, velocidad_normal=0.15)
>>> p.pure_pursuit.lookahead, p.pure_pursuit.speed_normal
(0.35, 0.15)
"""

from __future__ import annotations

import difflib
import functools
import os
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

from .controllers import (
    GoToGoalParams,
    LateralPIDParams,
    PurePursuitParams,
    RegulatedPurePursuitParams,
)
from .files import atomic_write
from .errors import (IgnoredParameterWarning, ParameterError, PPBookFileNotFoundError,
                     is_finite_number, require, require_bool)
from .interpolation import InterpolationParams
from .lidar import LidarParams
from .replanner import ReplannerParams
from .robot import RobotParams


@dataclass(frozen=True)
class SimParams:
    """The simulation loop.

    Parameters
    ----------
    dt : float
        Control period [s]; the seed's ``rospy.Rate(20)`` gives 0.05.
    stagnation_stop : float
        End a run early, stop reason ``"stagnated"``, once its progress along the path has
        stalled this long [s] (:func:`ppbook.sim.simulate`); 0, the default, never does.
    """

    dt: float = 0.05
    stagnation_stop: float = 0.0

    def __post_init__(self):
        require(is_finite_number(self.dt) and self.dt > 0,
                f"dt must be a positive number of seconds, got {self.dt!r}; the seed uses 0.05")
        require(is_finite_number(self.stagnation_stop) and self.stagnation_stop >= 0,
                f"stagnation_stop must be a time >= 0 [s] (0: off), got {self.stagnation_stop!r}")


GROUPS = {
    "robot": RobotParams,
    "pure_pursuit": PurePursuitParams,
    "regulated": RegulatedPurePursuitParams,
    "go_to_goal": GoToGoalParams,
    "lateral_pid": LateralPIDParams,
    "sim": SimParams,
    "replanner": ReplannerParams,
    "lidar": LidarParams,
    "interpolation": InterpolationParams,
}

#: top-level fields of :class:`Params` that are not in a group
TOP_LEVEL = ("controller", "replan")

#: the seed's parametros.yaml names -> ppbook's (ARCHITECTURE.md glossary)
SEED_NAMES = {
    "L": "lookahead",
    "wp_tolerancia": "waypoint_tolerance",
    "tolerancia_wp_replan": "waypoint_tolerance",
    "escala_npoints": "points_per_m",
    "interp_dim": "interp_dim",
    "velocidad_normal": "speed_normal",
    "velocidad_replan": "speed_replan",
    "modo_pid": "controller",          # True -> "pid", False -> "pure_pursuit"
    "modo_replanificar": "replan",
    "ang_ini": "front_window_deg",     # 45 -> 45
    "ang_fin": "front_window_deg",     # 315 -> 360 - 315 = 45
    "longitud_tramos_modo_2": "mode2_segment_length",
    "d": "detect_distance",
}




@functools.lru_cache(maxsize=None)
def _switches(cls) -> tuple:
    """The names of a parameter group's bool fields (its switches), found once."""
    return tuple(f.name for f in fields(cls) if isinstance(f.default, bool))


@functools.lru_cache(maxsize=1)
def _field_index() -> dict[str, str]:
    """ppbook field name -> its group (each name is unique across groups), built once."""
    index = {}
    for group, cls in GROUPS.items():
        for f in fields(cls):
            assert f.name not in index, f"duplicate parameter name {f.name}"
            index[f.name] = group
    return index


def parameter_names() -> list[str]:
    """Every parameter name :func:`ppbook.simulate` and :meth:`Params.build` accept."""
    return sorted([*_field_index(), *TOP_LEVEL])


def _unknown(name, known) -> ParameterError:
    close = difflib.get_close_matches(str(name), list(known), n=3, cutoff=0.6)
    hint = f" Did you mean {', '.join(map(repr, close))}?" if close else ""
    return ParameterError(f"unknown parameter {name!r}.{hint} "
                          f"ppbook.config.parameter_names() lists them all.")


@dataclass(frozen=True)
class Params:
    """All parameters of a mission, one frozen dataclass per component.

    Build with :meth:`build` (flat names) or :func:`load_params` (a parametros.yaml);
    :meth:`flat` gives the flat dict back.

    Parameters
    ----------
    robot : RobotParams
        The Burger's limits, footprint and drive non-idealities.
    pure_pursuit : PurePursuitParams
        Look-ahead, waypoint tolerance and speeds of pure pursuit (seed section 5.4).
    regulated : RegulatedPurePursuitParams
        Nav2 Regulated Pure Pursuit's extras.
    go_to_goal : GoToGoalParams
        Gains of the go-to-goal controller (the seed's "PID", ``controller="pid"``).
    lateral_pid : LateralPIDParams
        Gains of the PID on the target's lateral offset dy (``controller="lateral_pid"``).
    sim : SimParams
        The simulation loop (control period ``dt`` [s]).
    replanner : ReplannerParams
        The obstacle replanner (front window [deg], detection distance [m], mode-2 segments).
    lidar : LidarParams
        The simulated 360-beam lidar.
    interpolation : InterpolationParams
        Path interpolation (points per metre, spline dimension).
    controller : {"pure_pursuit", "regulated_pure_pursuit", "pid", "lateral_pid"}
        Path-tracking controller (the seed's ``modo_pid``: True -> "pid").
    replan : bool
        Avoid obstacles with the replanner (the seed's ``modo_replanificar``).
    """

    robot: RobotParams = field(default_factory=RobotParams)
    pure_pursuit: PurePursuitParams = field(default_factory=PurePursuitParams)
    regulated: RegulatedPurePursuitParams = field(default_factory=RegulatedPurePursuitParams)
    go_to_goal: GoToGoalParams = field(default_factory=GoToGoalParams)
    lateral_pid: LateralPIDParams = field(default_factory=LateralPIDParams)
    sim: SimParams = field(default_factory=SimParams)
    replanner: ReplannerParams = field(default_factory=ReplannerParams)
    lidar: LidarParams = field(default_factory=LidarParams)
    interpolation: InterpolationParams = field(default_factory=InterpolationParams)
    controller: str = "pure_pursuit"
    replan: bool = False

    def __post_init__(self):
        from .controllers import CONTROLLERS

        for group, cls in GROUPS.items():
            value = getattr(self, group)
            require(isinstance(value, cls), f"Params.{group} must be a {cls.__name__}, got "
                                            f"{type(value).__name__}; build Params with "
                                            f"Params.build(name=value, ...)")
            for name in _switches(cls):   # a switch is a bool in every group (text "no" is not False)
                require_bool(value, name)
        require(isinstance(self.controller, str) and self.controller in CONTROLLERS,
                f"controller must be one of {CONTROLLERS}, got {self.controller!r}")
        require_bool(self, "replan")

    @classmethod
    def build(cls, base: Params | dict | str | os.PathLike | None = None, **overrides) -> Params:
        """Params from ``base`` (Params, dict, YAML path or None) with flat ``overrides``.

        Names may be ppbook's or the seed's (:data:`SEED_NAMES`); an unknown name raises a
        :class:`~ppbook.errors.ParameterError` listing close matches.
        """
        if base is None:
            params = cls()
        elif isinstance(base, Params):
            params = base
        else:
            params = load_params(base)
        return params.replace(**overrides) if overrides else params

    def replace(self, **flat) -> Params:
        """A copy with the named fields changed (flat ppbook or seed names)."""
        index = _field_index()
        per_group: dict[str, dict] = {}
        top: dict = {}
        for name, value in _translate(flat).items():
            if name in TOP_LEVEL:
                top[name] = value
            elif name in index:
                per_group.setdefault(index[name], {})[name] = value
            else:
                raise _unknown(name, [*index, *TOP_LEVEL, *SEED_NAMES])
        changes = {g: replace(getattr(self, g), **kw) for g, kw in per_group.items()}
        return replace(self, **changes, **top)       # __post_init__ checks every field

    def flat(self) -> dict:
        """Every parameter as ``{ppbook name: value}``."""
        out = {}
        for group in GROUPS:
            out.update(asdict(getattr(self, group)))
        out.update({name: getattr(self, name) for name in TOP_LEVEL})
        return out

    def __getitem__(self, name):
        """Flat access: ``params["lookahead"]``."""
        flat = self.flat()
        if name not in flat:
            raise _unknown(name, flat)
        return flat[name]


#: parameters a controller does not read: name -> the controller ignores them
IGNORED_BY_CONTROLLER = {
    "regulated_pure_pursuit": ("law", "target", "curvature_gain", "curvature_min_lookahead"),
    "pid": ("lookahead", "law", "target", "speed_normal", "waypoint_tolerance",
            "curvature_gain", "curvature_min_lookahead", "lateral_kp", "lateral_ki",
            "lateral_kd"),
    "pure_pursuit": ("lateral_kp", "lateral_ki", "lateral_kd"),
    "lateral_pid": ("law",),
}
#: parameters a replanning strategy does not read (the costmap strategy has no mode 2)
IGNORED_BY_STRATEGY = {
    "costmap": ("mode2_segment_length", "lateral_window_deg", "max_mode2_segments",
                "lookahead_mode2"),
    "modes": (),
}


def ignored_parameters(params: Params, names) -> list[str]:
    """The names among ``names`` that ``params``' controller or replanning strategy ignores.

    Parameters
    ----------
    params : Params
        The run's parameters (its ``controller``, ``replan`` and ``strategy`` decide).
    names : iterable of str
        Parameter names given explicitly (ppbook's or the seed's).

    Returns
    -------
    list of str
        ppbook names, in the order given.

    >>> ignored_parameters(Params.build(controller="pid"), ["lookahead", "kp"])
    ['lookahead']
    """
    given = [SEED_NAMES.get(n, n) for n in names]
    ignored = set(IGNORED_BY_CONTROLLER.get(params.controller, ()))
    if params.replan:
        ignored |= set(IGNORED_BY_STRATEGY.get(params.replanner.strategy, ()))
        ignored.discard("waypoint_tolerance")    # the replanner's tolerancia_wp_replan
    out = []
    for name in given:
        if name in ignored and name not in out:
            out.append(name)
    return out


def warn_ignored(params: Params, names, stacklevel: int = 3) -> list[str]:
    """One :class:`~ppbook.errors.IgnoredParameterWarning` naming the explicitly given
    parameters that ``params``' controller or strategy ignores; returns their names.

    Parameters
    ----------
    params : Params
        The run's parameters.
    names : iterable of str
        The names given explicitly.
    stacklevel : int
        Passed to :func:`warnings.warn`.
    """
    import warnings

    ignored = ignored_parameters(params, names)
    if ignored:
        who = f"controller {params.controller!r}"
        if params.replan and set(ignored) & set(IGNORED_BY_STRATEGY.get(params.replanner.strategy, ())):
            who += f" / replanning strategy {params.replanner.strategy!r}"
        warnings.warn(f"{who} ignores {', '.join(ignored)}; the run does not use "
                      f"{'it' if len(ignored) == 1 else 'them'} (drop {'it' if len(ignored) == 1 else 'them'} "
                      f"or choose another controller/strategy)", IgnoredParameterWarning,
                      stacklevel=stacklevel)
    return ignored


def _translate(raw: dict) -> dict:
    """Map seed names to ppbook names (with the value conversions of the glossary)."""
    out = {}
    for key, value in raw.items():
        name = SEED_NAMES.get(key, key)
        if key == "modo_pid":
            value = "pid" if _truthy(value) else "pure_pursuit"
        elif key == "modo_replanificar":
            value = _truthy(value)
        elif key == "ang_fin":
            value = 360.0 - float(value)
        elif key == "interp_dim" and value is not None:
            value = int(value)
        if name in out and out[name] != value:
            raise ParameterError(f"{key!r} gives {name}={value!r} but another key already gave "
                                 f"{out[name]!r}; keep one of them")
        out[name] = value
    return out


def _truthy(value) -> bool:
    if isinstance(value, str):
        return value.strip().lower() in ("1", "true", "yes", "si", "sí", "on")
    return bool(value)


def load_params(path_or_dict) -> Params:
    """Read a parametros.yaml (seed or ppbook names) or a dict into :class:`Params`.

    Replaces the seed's ``rospy.get_param`` reads of its parametros.yaml (sections 4.2.13, 5.4).
    A nested ``{group: {field: value}}`` layout (what :func:`save_params` writes) is accepted
    as well as a flat one; unknown keys raise :class:`~ppbook.errors.ParameterError`.

    Parameters
    ----------
    path_or_dict : str, os.PathLike or dict
        A YAML file, or its already-parsed mapping of parameter names to values.

    >>> load_params({"L": 0.14, "wp_tolerancia": 0.055, "modo_pid": False}).pure_pursuit.lookahead
    0.14
    """
    if isinstance(path_or_dict, dict):
        raw = dict(path_or_dict)
    else:
        import yaml

        path = Path(path_or_dict)
        if not path.is_file():
            raise PPBookFileNotFoundError(f"parameter file {str(path)!r} does not exist; "
                                          f"check the path")
        try:
            raw = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        except yaml.YAMLError as exc:
            raise ParameterError(f"parameter file {path} is not valid YAML ({exc}); fix the "
                                 f"line it names") from exc
        require(isinstance(raw, dict), f"{path} must hold a mapping of parameter names to values",
                ParameterError)
    flat = {}
    for key, value in raw.items():
        if key in GROUPS and isinstance(value, dict):
            flat.update(value)
        else:
            flat[key] = value
    return Params().replace(**flat)


def save_params(params: Params, path, *, seed_names: bool = False) -> Path:
    """Write ``params`` as YAML to ``path`` atomically; returns the path.

    ``seed_names=True`` writes the flat seed parametros.yaml keys the seed's nodes read
    (only the parameters the seed had), otherwise the full nested ppbook layout.

    Parameters
    ----------
    params : Params
        The parameters to write.
    path : str or os.PathLike
        Destination YAML file (replaced atomically).
    seed_names : bool
        Write the seed's flat parametros.yaml keys instead of ppbook's nested groups.
    """
    import yaml

    if seed_names:
        p, r = params.pure_pursuit, params.replanner
        data = {"modo_pid": params.controller == "pid", "modo_replanificar": params.replan,
                "L": p.lookahead, "wp_tolerancia": p.waypoint_tolerance,
                "velocidad_normal": p.speed_normal, "velocidad_replan": p.speed_replan,
                "ang_ini": r.front_window_deg, "ang_fin": 360.0 - r.front_window_deg,
                "longitud_tramos_modo_2": r.mode2_segment_length, "d": r.detect_distance,
                "escala_npoints": params.interpolation.points_per_m,
                "interp_dim": params.interpolation.interp_dim}
    else:
        data = {g: asdict(getattr(params, g)) for g in GROUPS}
        data.update({name: getattr(params, name) for name in TOP_LEVEL})
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    return atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))

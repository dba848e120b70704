"""ppbook: a teaching and analysis workbook for pure pursuit path tracking of a TurtleBot3 Burger.

The public names below are loaded lazily (PEP 562), so ``import ppbook`` stays light: numpy,
scipy, matplotlib, pandas and numba are imported only when a function that needs them is used.

>>> import ppbook as pp
>>> "default" in pp.list_maps()
True
"""

from __future__ import annotations

import importlib

from .errors import (
    MapFormatError,
    NoPathError,
    ParameterError,
    PlanningError,
    PPBookError,
    PPBookFileNotFoundError,
)

__version__ = "0.1.0"

# public name -> module that defines it
_LAZY = {
    "GridMap": "maps",
    "list_maps": "maps",
    "load_map": "maps",
    "save_map": "maps",
    "load_movingai": "maps",
    "Costmap": "costmap",
    "inflate": "costmap",
    "seed_costmap": "costmap",
    "square_footprint": "costmap",
    "save_movingai": "maps",
    "GridPlan": "planning",
    "Plan": "planning",
    "plan_grid": "planning",
    "plan": "planning",
    "segment_is_free": "planning",
    "path_is_free": "planning",
    "visibility_graph_path": "planning",
    "compare_planners": "planning",
    "interpolate": "interpolation",
    "interpolate_pieces": "interpolation",
    "Interpolation": "interpolation",
    "InterpolationParams": "interpolation",
    "monotonicity_case": "interpolation",
    "interpolation_metrics": "interpolation",
    "RobotParams": "robot",
    "simulate": "sim",
    "Run": "sim",
    "load_params": "config",
    "pure_pursuit_linear_model": "analysis",
    "save_params": "config",
    "Params": "config",
    "SimParams": "config",
    "PurePursuitParams": "controllers",
    "RegulatedPurePursuitParams": "controllers",
    "GoToGoalParams": "controllers",
    "LateralPIDParams": "controllers",
    "Claim": "lessons",
    "Finding": "lessons",
    "findings_table": "lessons",
    "Box": "world",
    "Cylinder": "world",
    "World": "world",
    "avoidance_margin": "world",
    "Scenario": "scenario",
    "list_scenarios": "scenario",
    "get_scenario": "scenario",
    "register_scenario": "scenario",
    "sweep": "sweeps",
    "load_rosbag": "bag",
    "make_env": "env",
    "warmup": "kernels",
}
_SUBMODULES = {
    "analysis", "bag", "cli", "config", "controllers", "costmap", "departures", "env", "exercises",
    "files", "geometry", "interpolation", "lessons", "lidar", "maps", "metrics", "motion_metrics",
    "planning", "plots", "replanner", "reroute", "robot", "scenario", "sim", "sweeps", "widgets",
    "world",
}

__all__ = sorted(
    [*_LAZY, "MapFormatError", "NoPathError", "ParameterError", "PlanningError", "PPBookError",
     "PPBookFileNotFoundError"]
)


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'ppbook' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY) | _SUBMODULES)

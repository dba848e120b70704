"""python-control's two mechanical checks of the public API.

1. Every public function's parameters are documented in its numpydoc docstring (a parameter
   missing from the "Parameters" section, or a dataclass field missing from "Attributes" /
   "Parameters", fails).
2. Functions that take ``**kwargs`` reject unknown keyword names with a ParameterError that
   names the keyword (and close matches).

The public API: every name in ``ppbook.__all__``, and every public function defined in a
ppbook module (not starting with "_").
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import inspect
import pkgutil
import re

import numpy as np
import pytest

import ppbook
from ppbook.errors import ParameterError

# Every public module is checked (the list the lessons branch left for the lead is empty now).
NOT_YET_CHECKED_MODULES: set = set()
NOT_YET_CHECKED_NAMES: set = set()
SKIP_PARAMS = {"self", "cls"}


def _modules():
    names = ["ppbook"]
    for info in pkgutil.walk_packages(ppbook.__path__, "ppbook."):
        if info.name.rsplit(".", 1)[-1].startswith("_") and not info.name.endswith("__init__"):
            continue
        names.append(info.name)
    return [importlib.import_module(n) for n in names]


def _public_callables():
    seen = {}
    for name in ppbook.__all__:
        obj = getattr(ppbook, name)
        if inspect.isfunction(obj) or (inspect.isclass(obj) and not issubclass(obj, Exception)):
            seen[f"ppbook.{name}"] = obj
    for module in _modules():
        for name, obj in vars(module).items():
            if name.startswith("_") or not inspect.isfunction(obj):
                continue
            if obj.__module__ != module.__name__:
                continue
            seen.setdefault(f"{module.__name__}.{name}", obj)
    return seen


def _excluded(qualname, obj):
    module = getattr(obj, "__module__", "")
    return module in NOT_YET_CHECKED_MODULES or qualname.rsplit(".", 1)[-1] in NOT_YET_CHECKED_NAMES


def documented_names(doc: str) -> set:
    """Names listed in the numpydoc sections Parameters, Attributes and Other Parameters."""
    names = set()
    lines = inspect.cleandoc(doc or "").splitlines()
    section = None
    for i, line in enumerate(lines):
        if i + 1 < len(lines) and re.fullmatch(r"-{3,}", lines[i + 1].strip()):
            section = line.strip()
            continue
        if section in ("Parameters", "Attributes", "Other Parameters", "Keyword Arguments"):
            m = re.match(r"^(\*{0,2}[A-Za-z_][\w]*(?:\s*,\s*\*{0,2}[A-Za-z_][\w]*)*)\s*(?::|$)", line)
            if m and not line.startswith(" "):
                names.update(n.strip().lstrip("*") for n in m.group(1).split(","))
    return names


def _parameters(obj):
    if inspect.isclass(obj):
        if dataclasses.is_dataclass(obj):
            return [f.name for f in dataclasses.fields(obj)], obj.__doc__
        obj = obj.__init__
        doc = obj.__doc__ or ""
    else:
        doc = obj.__doc__
    params = [p.name for p in inspect.signature(obj).parameters.values() if p.name not in SKIP_PARAMS]
    return params, doc


CALLABLES = {k: v for k, v in _public_callables().items() if not _excluded(k, v)}


@pytest.mark.parametrize("qualname", sorted(CALLABLES))
def test_every_parameter_is_documented(qualname):
    obj = CALLABLES[qualname]
    params, doc = _parameters(obj)
    missing = [p for p in params if p not in documented_names(doc)]
    assert not missing, f"{qualname}: parameters {missing} are not in its docstring's Parameters section"


def test_documented_names_parser():
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Two.
    *args, **kwargs
        Rest.
    """
    assert documented_names(doc) == {"a", "b", "args", "kwargs"}


# ------------------------------------------------------------------------ unknown keywords

def _n06():
    return importlib.import_module("ppbook.lessons.n06_lookahead_and_tolerance_studies")


def _kwargs_calls():
    """One call per public function taking **kwargs, with an unknown keyword ``bogus_name``."""
    gm = ppbook.GridMap(np.zeros((20, 20), np.int8), 0.1)
    return {
        "ppbook.planning.compare_planners":
            lambda: ppbook.planning.compare_planners(gm, (0.5, 0.5), (1.5, 1.5), bogus_name=1),
        "ppbook.compare_planners":
            lambda: ppbook.compare_planners(gm, (0.5, 0.5), (1.5, 1.5), bogus_name=1),
        "ppbook.simulate": lambda: ppbook.simulate([[0, 0], [1, 0]], bogus_name=1),
        "ppbook.make_env": lambda: ppbook.make_env("l_path", bogus_name=1),
        "ppbook.lessons.n08_map_experiments.run":
            lambda: importlib.import_module("ppbook.lessons.n08_map_experiments").run(
                "default_obstacle", bogus_name=1),
        "ppbook.env.make_env": lambda: ppbook.env.make_env("l_path", bogus_name=1),
        "ppbook.sim.simulate": lambda: ppbook.sim.simulate([[0, 0], [1, 0]], bogus_name=1),
        "ppbook.lidar.scan": lambda: ppbook.lidar.scan((0.0, 0.0, 0.0), bogus_name=1),
        "ppbook.lessons.n04_replanner_modes.avoid":
            lambda: importlib.import_module("ppbook.lessons.n04_replanner_modes").avoid(
                [], bogus_name=1),
        "ppbook.lessons.n06_lookahead_and_tolerance_studies.cell_run":
            lambda: _n06().cell_run("l_path", bogus_name=1),
        "ppbook.lessons.n06_lookahead_and_tolerance_studies.seed_figures":
            lambda: _n06().seed_figures(bogus_name=1),
        "ppbook.lessons.n06_lookahead_and_tolerance_studies.simulate_scheduled":
            lambda: _n06().simulate_scheduled(ppbook.get_scenario("l_path"), bogus_name=1),
        "ppbook.lessons.n06_lookahead_and_tolerance_studies.stopping_table":
            lambda: _n06().stopping_table((0.0,), bogus_name=1),
        "ppbook.sweeps.pivot":
            lambda: ppbook.sweeps.pivot(__import__("pandas").DataFrame(
                {"lookahead": [0.2], "waypoint_tolerance": [0.05], "rms_cross_track": [0.01]}),
                "lookahead", "waypoint_tolerance", bogus_name=1),
    }


@functools.lru_cache(maxsize=None)
def _inputs(what):
    """The inputs the plotting calls draw, built once on first use (not at collection)."""
    gm = ppbook.GridMap(np.zeros((20, 20), np.int8), 0.1)
    if what == "gridmap":
        return gm
    if what == "costmap":
        return ppbook.inflate(gm, 0.3, 1.0, robot_radius=0.1)
    if what == "grid_plan":
        return ppbook.plan_grid(np.zeros((3, 3), bool), (0, 0), (3, 3))
    if what == "response":
        from ppbook.analysis import pure_pursuit_linear_model

        return pure_pursuit_linear_model(0.22, 0.2, "textbook").response()
    from ppbook.lessons import n04_replanner_modes

    return n04_replanner_modes.avoid([n04_replanner_modes.one_box()])


def _matplotlib_calls():
    """Functions whose **kwargs go to matplotlib, which rejects unknown names itself."""
    from ppbook.plots import analysis, maps, paths, replanner

    return {
        "ppbook.plots.replanner.plot_decision":
            lambda: replanner.plot_decision(_inputs("run"), "mode1", bogus_name=1),
        "ppbook.plots.analysis.plot_error_response":
            lambda: analysis.plot_error_response(_inputs("response"), bogus_name=1),
        "ppbook.plots.maps.plot_costmap":
            lambda: maps.plot_costmap(_inputs("costmap"), bogus_name=1),
        "ppbook.plots.maps.plot_gridmap": lambda: maps.plot_gridmap(_inputs("gridmap"), bogus_name=1),
        "ppbook.plots.paths.plot_grid_plan":
            lambda: paths.plot_grid_plan(_inputs("grid_plan"), bogus_name=1),
    }


def _takes_kwargs(obj):
    target = obj.__init__ if inspect.isclass(obj) else obj
    try:
        return any(p.kind is p.VAR_KEYWORD for p in inspect.signature(target).parameters.values())
    except (TypeError, ValueError):
        return False


KWARGS_FUNCTIONS = sorted(k for k, v in CALLABLES.items() if _takes_kwargs(v))


def test_every_kwargs_function_has_a_rejection_check():
    calls = {**_kwargs_calls(), **_matplotlib_calls()}
    unchecked = [k for k in KWARGS_FUNCTIONS if k not in calls]
    assert not unchecked, f"functions taking **kwargs without an unknown-keyword check: {unchecked}"


@pytest.mark.parametrize("qualname", sorted(_kwargs_calls()))
def test_unknown_keywords_are_rejected(qualname):
    with pytest.raises(ParameterError, match="bogus_name"):
        _kwargs_calls()[qualname]()


@pytest.mark.parametrize("qualname", sorted(_matplotlib_calls()))
def test_unknown_matplotlib_keywords_are_rejected(qualname):
    import matplotlib.pyplot as plt

    with pytest.raises((AttributeError, TypeError), match="bogus_name"):
        _matplotlib_calls()[qualname]()
    plt.close("all")

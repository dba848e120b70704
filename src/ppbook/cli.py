"""The command line: ``ppbook run``, ``ppbook experiment``, ``ppbook sweep`` (also ``python -m ppbook``).

Every command runs headless and writes its results into a new folder ``--out DIR``: it
writes into a temporary folder beside DIR and renames it into place only when everything is
written, so DIR is either complete or absent. Exit status 0 on success, 2 on bad input with
one line naming the problem and the fix.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import signal
import sys
import tempfile
import textwrap
from pathlib import Path

from .errors import PPBookError, require

EXIT_OK = 0
EXIT_BAD_INPUT = 2
#: exit status after Ctrl-C or SIGTERM (128 + SIGINT), with nothing written
EXIT_INTERRUPTED = 130

MANUAL = """\
Simulate a TurtleBot3 Burger following a path with pure pursuit (the seed project's ROS
stack without ROS): plan on a map with Lazy Theta*, interpolate, track at 20 Hz, and write
the log, the metrics, the seed's figures and an animation.

commands:
  run          one mission on a map, from --start to --goal
  experiment   one of ppbook's named missions (ppbook experiment --list)
  sweep        a parameter grid over named missions, one CSV row per run
  exercises    the graded exercises; --release DIR writes the student notebooks
  warmup       compile the numba kernels (planner, lidar, loop, replanner) once, ahead of a class

examples:
  ppbook run --map default --start 0,0 --goal 1,3 --out results/query
  ppbook run --map my_map.yaml --start 0,0 --goal 4,2 --params parametros.yaml --out results/a
  ppbook run --map alt1 --start -4,-4 --goal 4,4 --obstacle box:0,0,0.5,0.5 --replan --out r/b
  ppbook experiment curvy --set lookahead=0.35 --set waypoint_tolerance=0.1 --out results/c
  ppbook sweep --grid lookahead=0.14,0.2,0.35 --grid waypoint_tolerance=0.05,0.1 \\
               --scenario l_path --out results/sweep

Parameters use ppbook's names or the seed's parametros.yaml names (L, wp_tolerancia,
escala_npoints, ...); python -c "import ppbook; print(ppbook.config.parameter_names())" lists
them. Exit status: 0 success, 2 bad input (one line on stderr names the problem and the fix).
"""


class BadInput(PPBookError):
    """A command-line input ppbook cannot use (exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (the problem and where to read more), exit status 2."""

    def error(self, message):
        raise BadInput(f"{message} (see '{self.prog} --help')")


# ---------------------------------------------------------------------- value parsers


def parse_xy(text: str, what: str = "coordinates") -> tuple[float, float]:
    """``"X,Y"`` -> (x, y) [m].

    Parameters
    ----------
    text : str
        Two numbers separated by a comma, in metres, e.g. ``"1.5,-2"``.
    what : str
        What the coordinates are (e.g. ``"--start"``), for the error message.

    Returns
    -------
    (float, float)
        x, y [m].

    Raises
    ------
    BadInput
        ``text`` is not two finite numbers.

    >>> parse_xy("1.5,-2")
    (1.5, -2.0)
    """
    parts = [p.strip() for p in str(text).split(",")]
    try:
        x, y = (float(p) for p in parts)
    except ValueError:
        raise BadInput(f"cannot read {what} {text!r}: write two numbers in metres as X,Y, "
                       f"e.g. 1.5,-2") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise BadInput(f"{what} {text!r} must be finite numbers X,Y in metres")
    return x, y


def _numbers(text, n_allowed, spec):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) not in n_allowed or not all(map(math.isfinite, values)):
        raise BadInput(f"cannot read obstacle {spec!r}: write box:X,Y,W,H[,YAW] or "
                       f"cylinder:X,Y,R in metres (radians), optionally @T for the time it appears")
    return values


def parse_obstacle(spec: str):
    """``box:X,Y,W,H[,YAW][@T]`` or ``cylinder:X,Y,R[@T]`` -> :class:`ppbook.Box` / ``Cylinder``.

    X, Y centre [m]; W, H box sides [m]; YAW [rad]; R radius [m]; T time it appears [s].

    Parameters
    ----------
    spec : str
        The obstacle as the ``--obstacle`` option writes it, e.g. ``"box:0,0,0.5,0.5"`` or
        ``"cylinder:1,2,0.3@5"``.

    Returns
    -------
    Box or Cylinder

    Raises
    ------
    BadInput
        An unknown kind, the wrong count of numbers, or a value the obstacle refuses.

    >>> parse_obstacle("cylinder:1,2,0.3@5")
    Cylinder(center=(1.0, 2.0), radius=0.3, appear_at=5.0)
    """
    from .world import Box, Cylinder

    kind, sep, rest = str(spec).partition(":")
    appear_at = None
    if "@" in rest:
        rest, _, when = rest.partition("@")
        try:
            appear_at = float(when)
        except ValueError:
            raise BadInput(f"cannot read the time after '@' in obstacle {spec!r}; write seconds, "
                           f"e.g. box:1,0,0.3,0.3@10") from None
    kind = kind.strip().lower()
    if not sep or kind not in ("box", "cylinder"):
        raise BadInput(f"unknown obstacle {spec!r}: write box:X,Y,W,H[,YAW] or cylinder:X,Y,R")
    try:
        if kind == "box":
            v = _numbers(rest, (4, 5), spec)
            return Box(center=(v[0], v[1]), size=(v[2], v[3]), yaw=v[4] if len(v) == 5 else 0.0,
                       appear_at=appear_at)
        v = _numbers(rest, (3,), spec)
        return Cylinder(center=(v[0], v[1]), radius=v[2], appear_at=appear_at)
    except BadInput:
        raise
    except PPBookError as exc:
        raise BadInput(f"obstacle {spec!r}: {exc}") from None


def _scalar(text: str):
    """A parameter value from text: bool, int, float, None or the string itself."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    if low in ("none", "null"):
        return None
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text.strip()


def parse_assignment(text: str, *, many: bool = False):
    """``"name=value"`` (``many``: ``"name=v1,v2,..."``) -> (name, value or list of values).

    Parameters
    ----------
    text : str
        ``NAME=VALUE`` (``--set``) or, with ``many``, ``NAME=V1,V2,...`` (``--grid``). Values
        are read as bool, int, float, None or else kept as text.
    many : bool
        Split the value at commas into a list.

    Returns
    -------
    (str, object)
        The name and its value (a list of values with ``many``).

    Raises
    ------
    BadInput
        No ``=``, an empty name or an empty value.

    >>> parse_assignment("lookahead=0.14,0.2", many=True)
    ('lookahead', [0.14, 0.2])
    """
    name, sep, value = str(text).partition("=")
    name = name.strip()
    if not sep or not name or not value.strip():
        example = "lookahead=0.14,0.2,0.35" if many else "lookahead=0.35"
        raise BadInput(f"cannot read {text!r}: write NAME=VALUE{'S' if many else ''}, "
                       f"e.g. {example}")
    if many:
        return name, [_scalar(v) for v in value.split(",") if v.strip()]
    return name, _scalar(value)


# ---------------------------------------------------------------------- the output folder


def check_output_folder(path) -> Path:
    """``path`` as a Path; BadInput when it exists and is not an empty folder.

    Parameters
    ----------
    path : str or os.PathLike
        The ``--out`` folder: new, or an existing empty folder.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    if path.exists() and (not path.is_dir() or any(path.iterdir())):
        raise BadInput(f"output folder {str(path)!r} exists and is not empty; give a new folder "
                       f"or remove it first")
    check_writable_parent(path, "output folder")
    return path


def check_writable_parent(path, what: str) -> Path:
    """BadInput unless ``path``'s nearest existing ancestor is a folder this process may write.

    Parameters
    ----------
    path : str or os.PathLike
        A folder or file to be created.
    what : str
        What it is (``"output folder"``, ``"--cache folder"`` ...), for the message.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    ancestor = path.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise BadInput(f"{what} {str(path)!r} lies under {str(ancestor)!r}, which is a file, not "
                       f"a folder; give a path in a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise BadInput(f"{what} {str(path)!r}: the folder {str(ancestor)!r} is not writable; "
                       f"give a path in a folder you may write to")
    return path


class OutputFolder:
    """A folder written completely or not at all: files go to a temporary folder beside
    ``path``, renamed into place by :meth:`commit`; :meth:`discard` removes it."""

    def __init__(self, path):
        self.path = check_output_folder(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(dir=self.path.parent, prefix=f".{self.path.name}."))

    def __truediv__(self, name):
        return self.tmp / name

    def commit(self) -> Path:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(self.tmp, 0o777 & ~umask)   # mkdtemp makes it private; give the usual mode
        if self.path.exists():
            self.path.rmdir()            # empty (checked above)
        os.replace(self.tmp, self.path)
        return self.path

    def discard(self):
        shutil.rmtree(self.tmp, ignore_errors=True)


# ---------------------------------------------------------------------- writing one run


def _params_from(args) -> dict:
    """The non-default parameters of --params FILE and the --set NAME=VALUE overrides."""
    from .config import Params, load_params

    out = {}
    if getattr(args, "params", None):
        given, default = load_params(args.params).flat(), Params().flat()
        out.update({k: v for k, v in given.items() if v != default[k]})
    for item in getattr(args, "set", None) or []:
        name, value = parse_assignment(item)
        out[name] = value
    if getattr(args, "controller", None):
        out["controller"] = args.controller
    Params.build(**out)                      # unknown names and bad values fail here
    return out


def strict_json(metrics: dict) -> dict:
    """``metrics`` as strict JSON values: numpy scalars as Python ones, NaN and inf as None
    (``null``; e.g. ``time_to_goal`` of a run that did not reach the goal).

    Parameters
    ----------
    metrics : dict
        A Run's metrics.

    >>> strict_json({"time_to_goal": float("nan"), "reached_goal": False})
    {'time_to_goal': None, 'reached_goal': False}
    """
    out = {}
    for k, v in metrics.items():
        v = v.item() if hasattr(v, "item") else v
        out[k] = None if isinstance(v, float) and not math.isfinite(v) else v
    return out


def write_run(run, folder: OutputFolder, *, gif_frames: int = 60, progress: bool = True,
              bag: str | None = None):
    """Write a Run's log (CSV, Parquet when pyarrow is installed), metrics (JSON), parameters
    (YAML), the seed's two figures (PNG) and the animation (GIF) into ``folder``.

    Parameters
    ----------
    run : Run
        The simulated mission (:func:`ppbook.simulate`).
    folder : OutputFolder
        Where the files go (``log.csv``, ``log.parquet``, ``metrics.json``, ``params.yaml``,
        ``run.png``, ``response.png``, ``run.gif``).
    gif_frames : int
        Largest number of frames of ``run.gif`` (the log is strided to fit); 0 writes no GIF.
    progress : bool
        Show a tqdm progress bar of the writing steps on stderr.
    bag : {"mcap", "sqlite3"}, optional
        Also write the run as a ROS 2 bag folder ``bag/`` in that storage
        (:func:`ppbook.bag.to_rosbag`).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from tqdm.auto import tqdm

    from .config import save_params

    steps = (["log", "metrics", "figures"] + (["animation"] if gif_frames > 0 else [])
             + (["bag"] if bag else []))
    with tqdm(steps, disable=not progress, desc="writing", unit="step", file=sys.stderr) as bar:
        for step in bar:
            bar.set_postfix_str(step)
            if step == "log":
                run.log.to_csv(folder / "log.csv", index=False)
                try:
                    import pyarrow  # noqa: F401
                except ImportError:
                    pass
                else:
                    run.log.to_parquet(folder / "log.parquet", index=False)
            elif step == "metrics":
                (folder / "metrics.json").write_text(
                    json.dumps(strict_json(run.metrics), indent=2, allow_nan=False) + "\n",
                    encoding="utf-8")
                save_params(run.params, folder / "params.yaml")
            elif step == "figures":
                ax = run.plot()
                ax.figure.savefig(folder / "run.png", dpi=120)
                axes = run.plot_response()
                axes[0].figure.savefig(folder / "response.png", dpi=120)
                plt.close("all")
            elif step == "bag":
                run.to_rosbag(folder / "bag", storage=bag)
            else:
                stride = max(1, math.ceil(len(run.log) / gif_frames))
                run.save_gif(folder / "run.gif", stride=stride)
                plt.close("all")


def _run_scenario(scenario, args):
    require(args.gif_frames >= 0, f"--gif-frames must be 0 (no GIF) or a positive number of "
                                  f"frames, got {args.gif_frames}", BadInput)
    check_output_folder(args.out)
    params = _params_from(args)
    scenario.build()                         # map and plan: bad input fails before any output
    folder = OutputFolder(args.out)
    try:
        if not args.quiet:
            print(f"{scenario.name}: simulating ...", file=sys.stderr)
        run = scenario.simulate(**params)
        write_run(run, folder, gif_frames=args.gif_frames, progress=not args.quiet,
                  bag=getattr(args, "bag", None))
        path = folder.commit()
    except BaseException:
        folder.discard()
        raise
    m = run.metrics
    print(f"{scenario.name}: {m['stop_reason']}, time {m['time_to_goal']:.2f} s, RMS "
          f"{1000 * m['rms_cross_track']:.1f} mm -> {path}")
    return EXIT_OK


def cmd_run(args):
    """``ppbook run``: plan from ``--start`` to ``--goal`` on ``--map``, simulate, write ``--out``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of the ``run`` command (:func:`build_parser`).

    Returns
    -------
    int
        The exit status (:data:`EXIT_OK`).
    """
    from .scenario import Scenario

    start, goal = parse_xy(args.start, "--start"), parse_xy(args.goal, "--goal")
    require(start != goal, f"--start and --goal are the same point {args.start}; give a goal "
                           f"elsewhere", BadInput)
    require(args.time_limit is None or (math.isfinite(args.time_limit) and args.time_limit > 0),
            f"--time-limit must be a positive number of seconds, got {args.time_limit}", BadInput)
    obstacles = tuple(parse_obstacle(o) for o in args.obstacle or [])
    scenario = Scenario("run", map=args.map, start=start, goal=goal, obstacles=obstacles,
                        replan=args.replan, time_limit=args.time_limit,
                        costmap="seed" if not args.no_costmap else "none")
    return _run_scenario(scenario, args)


def cmd_experiment(args):
    """``ppbook experiment``: list the named missions, or run one and write ``--out``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of the ``experiment`` command (:func:`build_parser`).

    Returns
    -------
    int
        The exit status (:data:`EXIT_OK`).
    """
    from .scenario import get_scenario, list_scenarios

    if args.list or args.name is None:
        if args.name is None and not args.list:
            raise BadInput("give an experiment NAME (ppbook experiment --list shows them)")
        names = list_scenarios()
        width = max(map(len, names))
        for name in names:
            print(f"{name:<{width}}  {get_scenario(name).description}")
        return EXIT_OK
    require(args.out is not None, "ppbook experiment NAME needs --out DIR (a new folder)", BadInput)
    return _run_scenario(get_scenario(args.name), args)


def cmd_sweep(args):
    """``ppbook sweep``: run the ``--grid`` product on each ``--scenario``, write ``sweep.csv``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of the ``sweep`` command (:func:`build_parser`).

    Returns
    -------
    int
        The exit status (:data:`EXIT_OK`).
    """
    from concurrent.futures import ProcessPoolExecutor

    from .sweeps import InlineExecutor, sweep

    require(args.grid, "give at least one --grid NAME=V1,V2,... (e.g. --grid lookahead=0.14,0.2)",
            BadInput)
    require(args.workers is None or args.workers >= 1,
            f"--workers must be a whole number >= 1 (1 runs in this process), got {args.workers}",
            BadInput)
    pairs = [parse_assignment(g, many=True) for g in args.grid]
    names = [name for name, _ in pairs]
    repeated = sorted({n for n in names if names.count(n) > 1})
    require(not repeated, f"--grid {', '.join(repeated)} is given more than once; give each "
                          f"parameter once with all its values, e.g. --grid lookahead=0.14,0.2",
            BadInput)
    grid = dict(pairs)
    fixed = _params_from(args)
    _check_grid_values(grid, fixed)
    if args.cache is not None:
        cache = Path(args.cache)
        require(not cache.exists() or cache.is_dir(), f"--cache {args.cache!r} is a file; give a "
                                                      f"folder (new or an existing cache)", BadInput)
        check_writable_parent(cache, "--cache folder")
    scenarios = [s for s in (args.scenario or ["l_path"])]
    from .scenario import get_scenario

    scenarios = [get_scenario(s).with_params(**fixed) if fixed else get_scenario(s)
                 for s in scenarios]
    check_output_folder(args.out)
    for s in scenarios:
        s.build()
    folder = OutputFolder(args.out)
    try:
        executor = (InlineExecutor() if args.workers == 1 else
                    ProcessPoolExecutor(args.workers) if args.workers else None)
        try:
            df = sweep(grid, scenarios, executor=executor, cache_dir=args.cache,
                       progress=not args.quiet)
        finally:
            if isinstance(executor, ProcessPoolExecutor):
                executor.shutdown(cancel_futures=True)
        df.to_csv(folder / "sweep.csv", index=False)
        path = folder.commit()
    except BaseException:
        folder.discard()
        raise
    failed = int((df["error"] != "").sum())
    print(f"{len(df)} runs ({df.attrs['cached']} from the cache, {failed} failed) -> "
          f"{path / 'sweep.csv'}")
    return EXIT_OK


def _check_grid_values(grid: dict, fixed: dict) -> None:
    """BadInput naming the first --grid value that the parameters refuse (before any run)."""
    from .config import Params

    for name, values in grid.items():
        for value in values:
            try:
                Params.build(**{**fixed, name: value})
            except PPBookError as exc:
                raise BadInput(f"--grid {name}: the value {value!r} is refused: {exc}") from None


def cmd_exercises(args):
    """``ppbook exercises``: list the graded exercises, or ``--release DIR`` the student copies.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of the ``exercises`` command (:func:`build_parser`).

    Returns
    -------
    int
        The exit status (:data:`EXIT_OK`).
    """
    from . import exercises
    from .exercises.release import release

    if args.release is None:
        for name in exercises.list_exercises():
            ex = exercises.get_exercise(name)
            print(f"{ex.notebook}  {name:24s} {ex.title}")
        return EXIT_OK
    notebooks = Path(args.notebooks)
    written = release(notebooks, args.release)
    print(f"wrote {len(written)} student notebooks to {args.release}")
    return EXIT_OK


def cmd_warmup(args):
    """``ppbook warmup``: compile every numba kernel now (:func:`ppbook.warmup`), ahead of a class.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of the ``warmup`` command (:func:`build_parser`).

    Returns
    -------
    int
        The exit status (:data:`EXIT_OK`).
    """
    from .kernels import warmup

    seconds = warmup(verbose=not args.quiet)
    print(f"ppbook's kernels are compiled and cached ({sum(seconds.values()):.1f} s)")
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    """The argparse parser of ``ppbook`` (its help text is the manual)."""
    from .controllers import CONTROLLERS

    fmt = argparse.RawDescriptionHelpFormatter
    parser = _Parser(prog="ppbook", description=MANUAL, formatter_class=fmt)
    from . import __version__

    parser.add_argument("--version", action="version", version=f"ppbook {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    def common(p, *, mission=True):
        p.add_argument("--out", metavar="DIR", required=p.prog.endswith("run"),
                       help="new (or empty) folder for the results; written completely or not at all")
        p.add_argument("--params", metavar="YAML",
                       help="a parametros.yaml (the seed's names or ppbook's)")
        p.add_argument("--set", metavar="NAME=VALUE", action="append",
                       help="one parameter, e.g. --set lookahead=0.35 (repeatable)")
        p.add_argument("--controller", choices=CONTROLLERS,
                       help="controller (default pure_pursuit; pid is the seed's diff_drive PID)")
        p.add_argument("--quiet", action="store_true", help="no progress bar")
        if mission:
            p.add_argument("--gif-frames", type=int, default=60, metavar="N",
                           help="frames of the animation run.gif (default 60; 0: no GIF)")
            p.add_argument("--bag", nargs="?", const="mcap", choices=("mcap", "sqlite3"),
                           help="also write the run as a ROS 2 bag folder DIR/bag (storage mcap, "
                                "the default, or sqlite3; needs the bag extra)")

    run = sub.add_parser("run", formatter_class=fmt, help="one mission from --start to --goal",
                         description=textwrap.dedent("""\
        Plan from --start to --goal on --map (Lazy Theta* on the seed's costmap), interpolate,
        simulate pure pursuit at 20 Hz, and write to DIR: log.csv (and log.parquet with
        pyarrow), metrics.json, params.yaml, run.png (the seed's grafica.py figure),
        response.png (dy and w against time) and run.gif.

        example:
          ppbook run --map default --start 0,0 --goal 1,3 --set lookahead=0.35 --out out/q"""))
    run.add_argument("--map", required=True, metavar="NAME_OR_YAML",
                     help="built-in map (default, alt1, alt2) or a map_server YAML file")
    run.add_argument("--start", required=True, metavar="X,Y", help="start [m]")
    run.add_argument("--goal", required=True, metavar="X,Y", help="goal [m]")
    run.add_argument("--obstacle", action="append", metavar="SPEC",
                     help="an obstacle the planner does not know: box:X,Y,W,H[,YAW] or "
                          "cylinder:X,Y,R, optionally @T (appears at T s); repeatable")
    run.add_argument("--replan", action="store_true",
                     help="replan around obstacles (the seed's modo_replanificar)")
    run.add_argument("--time-limit", type=float, metavar="S", help="hard stop [s]")
    run.add_argument("--no-costmap", action="store_true",
                     help="plan on the raw map instead of the seed's inflated costmap")
    common(run)
    run.set_defaults(func=cmd_run)

    exp = sub.add_parser("experiment", formatter_class=fmt, help="a named mission",
                         description=textwrap.dedent("""\
        Run one of ppbook's named missions (the seed's paths of section 5.10, the L path, the
        seed's planner query) and write the same files as 'ppbook run'.

        examples:
          ppbook experiment --list
          ppbook experiment demanding --set L=0.2 --set wp_tolerancia=0.1 --out out/demanding"""))
    exp.add_argument("name", nargs="?", metavar="NAME", help="the mission (see --list)")
    exp.add_argument("--list", action="store_true", help="list the named missions")
    common(exp)
    exp.set_defaults(func=cmd_experiment)

    sw = sub.add_parser("sweep", formatter_class=fmt, help="a parameter grid, one CSV row per run",
                        description=textwrap.dedent("""\
        Run the full product of the --grid values on each --scenario and write DIR/sweep.csv:
        one row per run, the parameters and the scenario as columns, the metrics beside them,
        and an 'error' column (empty unless that run failed).

        example:
          ppbook sweep --grid lookahead=0.14,0.2,0.35 --grid waypoint_tolerance=0.05,0.1 \\
                       --scenario l_path --scenario curvy --cache .sweep-cache --out out/s"""))
    sw.add_argument("--grid", action="append", metavar="NAME=V1,V2,...",
                    help="a parameter and its values (repeatable; the full product is run)")
    sw.add_argument("--scenario", action="append", metavar="NAME",
                    help="a named mission (repeatable; default l_path)")
    sw.add_argument("--workers", type=int, metavar="N",
                    help="worker processes (default: all cores; 1 runs in this process)")
    sw.add_argument("--cache", metavar="DIR",
                    help="on-disk cache: finished runs are kept there and not recomputed")
    common(sw, mission=False)
    sw.set_defaults(func=cmd_sweep)

    ex = sub.add_parser("exercises", formatter_class=fmt, help="the graded exercises; student copies",
                        description=textwrap.dedent("""\
        List the graded exercises (ppbook.exercises), or write the student copies of the
        notebooks: each solution between ### BEGIN SOLUTION and ### END SOLUTION (nbgrader's
        markers) becomes `raise NotImplementedError`, outputs are cleared.

        example:
          ppbook exercises --release student/ --notebooks notebooks/"""))
    ex.add_argument("--release", metavar="DIR", help="write the student copies into DIR")
    ex.add_argument("--notebooks", metavar="DIR", default="notebooks",
                    help="the teacher's notebooks (default: ./notebooks)")
    ex.set_defaults(func=cmd_exercises)

    warm = sub.add_parser("warmup", formatter_class=fmt, help="compile the numba kernels ahead of a class",
                          description=textwrap.dedent("""\
        Compile (or load from numba's on-disk cache) every numba kernel of ppbook: the planner,
        the lidar, the simulation and the replanner's detection, so that the first plan of a class starts at once instead
        of compiling for several seconds. Run it once after installing or updating ppbook.

        example:
          ppbook warmup"""))
    warm.add_argument("--quiet", action="store_true", help="only the final line")
    warm.set_defaults(func=cmd_warmup)
    return parser


def _join_negative_values(argv):
    """``--start -4,-4`` -> ``--start=-4,-4``: argparse would take ``-4,-4`` for an option."""
    out, argv = [], list(argv)
    for k, item in enumerate(argv):
        if (k > 0 and out and out[-1] in _VALUE_OPTIONS and len(item) > 1 and item[0] == "-"
                and (item[1].isdigit() or item[1] == ".")):
            out[-1] = f"{out[-1]}={item}"
        else:
            out.append(item)
    return out


_VALUE_OPTIONS = ("--start", "--goal", "--obstacle", "--set", "--grid")

#: the fix appended to planner errors whose message names only the problem
_HINTS = {"NoPathError": "; choose a goal in the start's free region, or plan on the raw map "
                         "with --no-costmap if the inflation closes a passage",
          "PlanningError": "; choose a start and a goal in free space inside the map"}


def main(argv=None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        :data:`EXIT_OK` (0) on success, :data:`EXIT_BAD_INPUT` (2) on bad input, with one line
        on stderr naming the problem and the fix.
    """
    parser = build_parser()
    previous = signal.signal(signal.SIGTERM, _terminate) if _main_thread() else None
    try:
        args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else argv))
        if args.command is None:
            parser.print_help()
            return EXIT_BAD_INPUT
        if getattr(args, "out", None) is None and args.command == "sweep":
            raise BadInput("ppbook sweep needs --out DIR (a new folder for sweep.csv)")
        return args.func(args)
    except PPBookError as exc:
        message = " ".join(str(exc).split())
        message += _HINTS.get(type(exc).__name__, "") if ";" not in message else ""
        message = message.replace("lower the inflation", "plan on the raw map with --no-costmap")
        print(f"ppbook: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("ppbook: interrupted; nothing was written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:
        print(f"ppbook: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "),
              file=sys.stderr)
        return EXIT_BAD_INPUT
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _terminate(signum, frame):
    """SIGTERM as Ctrl-C: the temporary output folder is removed on the way out."""
    raise KeyboardInterrupt


__all__ = ["main", "build_parser", "parse_xy", "parse_obstacle", "parse_assignment",
           "OutputFolder", "write_run", "BadInput"]

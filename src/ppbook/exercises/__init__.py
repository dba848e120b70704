"""Graded exercises: the student writes the key pieces of the seed's pipeline, ppbook checks them.

>>> from ppbook import exercises as ex
>>> "avoidance_margin" in ex.list_exercises()
True
>>> ex.check("avoidance_margin", lambda d, b, alpha: 0.0).passed
False

Each notebook 01-08 has at least one exercise (:func:`list_exercises` names them all); the
exercises of notebook NN live in the module of the same stem as its lesson
(``exercises.n03_avoidance_geometry``). :func:`check` runs the student's function on fixed
cases (the seed's values where it gives any) and on generated inputs (hypothesis, a fixed seed),
names the typical mistake when the answers differ (a sign error, degrees for radians, an
off-by-one, ...) and shows the clearest failing input; a function that raises is reported, not a crash; one that still raises
``NotImplementedError`` is "not done yet". :func:`solution` gives the reference's source.
The notebooks follow nbgrader's conventions (``### BEGIN SOLUTION`` / ``### END SOLUTION``).
"""

from __future__ import annotations

import importlib
import inspect

from ..errors import ParameterError
from ._grader import CheckResult, Exercise, Mistake, Trial, close, grade

#: the modules that define exercises, one per notebook
MODULES = ("n01_costmap_and_lazy_theta_star", "n02_interpolation_monotonicity",
           "n03_avoidance_geometry", "n04_replanner_modes", "n05_pure_pursuit_derivation",
           "n06_lookahead_and_tolerance_studies", "n07_pp_vs_pid", "n08_map_experiments")


def _registry() -> dict[str, tuple[Exercise, object]]:
    out = {}
    for name in MODULES:
        module = importlib.import_module(f".{name}", __name__)
        for exercise in module.EXERCISES:
            out[exercise.name] = (exercise, getattr(module, "figure", {}).get(exercise.name))
    return out


def list_exercises(notebook: str | None = None) -> list[str]:
    """The exercises' names, in notebook order.

    Parameters
    ----------
    notebook : str, optional
        Only this notebook's (``"04"``).
    """
    return [name for name, (ex, _) in _registry().items() if notebook in (None, ex.notebook)]


def get_exercise(name: str) -> Exercise:
    """The :class:`Exercise` called ``name``.

    Parameters
    ----------
    name : str
    """
    registry = _registry()
    if name not in registry:
        import difflib

        close_names = difflib.get_close_matches(str(name), list(registry), n=3)
        hint = f" Did you mean {', '.join(map(repr, close_names))}?" if close_names else ""
        raise ParameterError(f"no exercise called {name!r}.{hint} "
                             f"ppbook.exercises.list_exercises() lists them.")
    return registry[name][0]


def check(name: str, fn) -> CheckResult:
    """Grade the student's ``fn`` for exercise ``name``; the result shows itself in a notebook.

    Parameters
    ----------
    name : str
        The exercise (:func:`list_exercises`).
    fn : callable
        The student's function.
    """
    exercise = get_exercise(name)
    return grade(exercise, fn, figure=_registry()[name][1])


def solution(name: str) -> str:
    """The reference solution's source code.

    Parameters
    ----------
    name : str
        The exercise (:func:`list_exercises`).
    """
    return inspect.getsource(get_exercise(name).reference)


def notebook_cells(name: str) -> tuple[str, str, str]:
    """The three cells of exercise ``name`` in its notebook: the statement (markdown), the
    function with its solution between nbgrader's markers, and the grading cell.

    Parameters
    ----------
    name : str
        The exercise (:func:`list_exercises`).
    """
    import ast
    import textwrap

    exercise = get_exercise(name)
    source = textwrap.dedent(inspect.getsource(exercise.reference))
    func = ast.parse(source).body[0]
    lines = source.splitlines()
    first_body = func.body[1] if ast.get_docstring(func) and len(func.body) > 1 else func.body[0]
    head = lines[:first_body.lineno - 1]
    body = lines[first_body.lineno - 1:]
    indent = " " * first_body.col_offset
    imports = [line for line in ("import math", "import numpy as np")
               if line.split()[-1] + "." in "\n".join(body)]
    code = "\n".join([*imports, *head, indent + "### BEGIN SOLUTION", *body,
                      indent + "### END SOLUTION"])
    markdown = (f"### Your turn: `{name}`\n\n{exercise.task}\n\n"
                f"Write the body between the markers (a student copy, `ppbook exercises --release "
                f"DIR`, has `raise NotImplementedError` there), run the cell, then the check below: "
                f"it shows an input your function gets wrong and names the likely mistake.")
    return markdown, code, f"exercises.check({name!r}, {exercise.reference.__name__})"


__all__ = ["CheckResult", "Exercise", "Mistake", "Trial", "check", "close", "get_exercise",
           "list_exercises", "notebook_cells", "solution"]

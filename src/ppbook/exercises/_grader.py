"""The grading engine behind :func:`ppbook.exercises.check`.

An :class:`Exercise` holds the reference function, fixed cases (the seed's values where it gives
any), a hypothesis strategy of further inputs (fixed seed: the same examples every run) and the
typical :class:`Mistake` s, each a model of the wrong answer with its hint. :func:`grade` runs the
student's function on the fixed cases, then on the generated ones (hypothesis shrinks a failure to
a small input), and, when the answers differ, names the mistake whose model reproduces the
student's answers, or a generic one (a constant, a sign error, a constant factor such as degrees
for radians or a 10 % error); a case barely off is shown after the clear ones, each input
by its names.
"""

from __future__ import annotations

import html
import math
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

#: how many generated examples a check tries (after the fixed cases)
EXAMPLES = 150
#: how many inputs the diagnosis compares a mistake's model on
DIAGNOSIS_INPUTS = 60
#: a failure whose answer is off by less than this (relative) is shown after the clearer ones
CLEAR = 1e-3


@dataclass(frozen=True)
class Mistake:
    """A typical wrong answer: ``model`` computes it, ``hint`` explains it to the student.

    Parameters
    ----------
    name : str
        A short name (tests address it).
    hint : str
        What to check, in one or two sentences.
    model : callable
        Same signature as the exercise's function; returns the wrong answer.
    """

    name: str
    hint: str
    model: Callable


@dataclass(frozen=True)
class Trial:
    """The student's function run inside :func:`ppbook.simulate`, scored against the reference's run.

    Parameters
    ----------
    passed : bool
        The student's run does what the reference's does (the exercise's criteria).
    summary : str
        One or two sentences: what each run did (reached goal, final error, path).
    figure : matplotlib Figure or None
        Both runs drawn together.
    """

    passed: bool
    summary: str
    figure: Any = None


@dataclass(frozen=True)
class Exercise:
    """One graded exercise.

    Parameters
    ----------
    name : str
        The function the student writes (``check(name, fn)``).
    notebook : str
        The notebook it belongs to (``"01"`` ... ``"08"``).
    title : str
        One line: what to write.
    task : str
        The statement (markdown): inputs with units, output, the seed's section.
    reference : callable
        The reference solution.
    cases : tuple of tuple
        Fixed cases (argument tuples; the seed's values where it gives any), checked first.
    strategy : callable
        Returns a hypothesis strategy of argument tuples (called lazily).
    mistakes : tuple of Mistake
        The typical mistakes the grader names.
    equal : callable
        ``equal(expected, got) -> bool``; default :func:`close`.
    stub : str
        The body a released student notebook starts from.
    simulation : callable, optional
        ``simulation(fn) -> Trial``: the function plugged into the simulator on a real scenario
        and scored against the reference's run (its figure is the feedback's figure).
    """

    name: str
    notebook: str
    title: str
    task: str
    reference: Callable
    cases: tuple
    strategy: Callable
    mistakes: tuple = ()
    equal: Callable = None
    stub: str = "raise NotImplementedError"
    simulation: Callable = None

    def same(self, expected, got) -> bool:
        return (self.equal or close)(expected, got)


def close(expected, got, *, rtol: float = 1e-6, atol: float = 1e-9) -> bool:
    """Equal answers: numbers within tolerance, sequences element-wise, anything else with ``==``.

    Parameters
    ----------
    expected, got
        The reference's and the student's answers.
    rtol, atol : float
        Relative and absolute tolerance for numbers.
    """
    if expected is None or got is None:
        return expected is None and got is None
    if isinstance(expected, str) or isinstance(got, str):
        return expected == got
    try:
        e = np.asarray(expected, dtype=float)
        g = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return expected == got
    if e.shape != g.shape:
        return False
    both_nan = np.isnan(e) & np.isnan(g)
    return bool(np.all(both_nan | np.isclose(e, g, rtol=rtol, atol=atol)))


@dataclass
class Failure:
    """A case the student's function got wrong."""

    args: tuple
    expected: Any
    got: Any
    error: str = ""
    names: tuple = ()

    @property
    def inputs(self) -> str:
        """The input as the feedback shows it: ``name=value`` for each argument."""
        if len(self.names) != len(self.args):
            return _short(self.args)
        return ", ".join(f"{n}={_short(a)}" for n, a in zip(self.names, self.args))

    @property
    def gap(self) -> float:
        """How far the answer is from the expected one (largest relative difference; inf when
        it raised, has another shape or is not a number): a failure barely off is shown last."""
        if self.error:
            return math.inf
        try:
            e, g = np.asarray(self.expected, dtype=float), np.asarray(self.got, dtype=float)
        except (TypeError, ValueError):
            return math.inf
        if e.shape != g.shape or np.any(np.isnan(e) != np.isnan(g)):
            return math.inf
        both = ~np.isnan(e)
        rel = np.abs(e[both] - g[both]) / np.maximum(np.abs(e[both]), 1e-9)
        return float(rel.max(initial=0.0))


@dataclass
class CheckResult:
    """What :func:`ppbook.exercises.check` found.

    Attributes
    ----------
    name : str
    passed : bool
    status : {"passed", "failed", "not done"}
    feedback : str
        Plain text: the hint and the first failing case.
    failures : list of Failure
    tried : int
        Inputs the function was run on.
    figure : matplotlib Figure or None
        The student's result beside the reference, where the exercise draws one.
    """

    name: str
    passed: bool
    status: str
    feedback: str
    failures: list = field(default_factory=list)
    tried: int = 0
    figure: Any = None

    def __bool__(self):
        return self.passed

    def _repr_html_(self) -> str:
        colour = {"passed": "#1a7f37", "failed": "#cf222e", "not done": "#57606a"}[self.status]
        head = (f"<p style='color:{colour};font-weight:bold'>{html.escape(self.name)}: "
                f"{html.escape(self.status)}</p>")
        body = "".join(f"<p>{html.escape(line)}</p>" for line in self.feedback.split("\n") if line)
        rows = ""
        if self.failures:
            cells = "".join(
                f"<tr><td>{html.escape(f.inputs)}</td><td>{html.escape(_short(f.expected))}"
                f"</td><td>{html.escape(f.error or _short(f.got))}</td></tr>"
                for f in self.failures[:3])
            rows = ("<table><thead><tr><th>input</th><th>expected</th><th>received</th></tr>"
                    f"</thead><tbody>{cells}</tbody></table>")
        picture = ""
        if self.figure is not None:
            import base64
            import io

            from ..plots.inline import PNG_BACKEND

            buf = io.BytesIO()
            self.figure.savefig(buf, format="png", dpi=80, backend=PNG_BACKEND)  # Agg's pixels
            picture = (f"<img src='data:image/png;base64,{base64.b64encode(buf.getvalue()).decode()}'"
                       f" style='max-width:100%'>")
        return head + body + rows + picture

    def __repr__(self) -> str:
        return f"{self.name}: {self.status}\n{self.feedback}"


def _short(value, width: int = 120) -> str:
    """``value`` as the feedback shows it: numbers to 6 significant digits, a long sequence of
    numbers as its first and last five with its length (booleans in full: they are the input)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        items = [_short(v, width) for v in value]
        if len(items) > 12 and not all(isinstance(v, (bool, np.bool_)) for v in value):
            items = [*items[:5], "…", *items[-5:]]
        open_, close_ = ("(", ")") if isinstance(value, tuple) else ("[", "]")
        text = open_ + ", ".join(items) + ("," if isinstance(value, tuple) and len(value) == 1
                                           else "") + close_
        return text + (f" ({len(value)} values)" if len(value) > 12 else "")
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."


def _call(fn, args):
    """(answer, error text, not_done)."""
    try:
        return fn(*args), "", False
    except NotImplementedError:
        return None, "", True
    except Exception as exc:  # a student's function may raise anything: report it
        frame = traceback.extract_tb(exc.__traceback__)[-1]
        return None, f"raised {type(exc).__name__}: {exc} (line {frame.lineno})", False


def _generated(exercise: Exercise, limit: int) -> list[tuple]:
    """Up to ``limit`` argument tuples from the exercise's strategy (fixed seed: the same tuples
    every call, so hypothesis draws them once per strategy and process; each call gets its own
    copies, which a student's function may change)."""
    import copy

    key = (exercise.strategy, limit)
    if key not in _DRAWN:
        _DRAWN[key] = tuple(_draw(exercise, limit))
    return copy.deepcopy(list(_DRAWN[key]))


_DRAWN: dict = {}


def _draw(exercise: Exercise, limit: int) -> list[tuple]:
    from hypothesis import HealthCheck, given, settings

    found: list[tuple] = []

    @settings(max_examples=limit, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck), phases=("generate",))
    @given(exercise.strategy())
    def collect(args):
        found.append(tuple(args))

    collect()
    return found


def _shrunk(exercise: Exercise, fn) -> tuple | None:
    """The smallest generated input on which ``fn`` disagrees with the reference, or None."""
    from hypothesis import HealthCheck, given, settings

    last: list[tuple] = []

    @settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(exercise.strategy())
    def agrees(args):
        args = tuple(args)
        got, error, _ = _call(fn, args)
        if error or not exercise.same(exercise.reference(*args), got):
            last.append(args)
            raise AssertionError
    try:
        agrees()
    except AssertionError:
        return last[-1] if last else None
    except Exception:  # hypothesis itself refused (flaky student code): report the last seen
        return last[-1] if last else None
    return None


def _diagnose(exercise: Exercise, fn, inputs: list[tuple]) -> str:
    """The hint that explains the student's answers on ``inputs``."""
    answers = []
    for args in inputs:
        got, error, _ = _call(fn, args)
        if error:
            continue
        answers.append((args, got, exercise.reference(*args)))
    if not answers:
        return "Your function raised on every input; read the error above."
    for mistake in exercise.mistakes:
        modelled = [exercise.same(_call(mistake.model, a)[0], got) for a, got, _ in answers]
        wrong = [not exercise.same(ref, got) for _, got, ref in answers]
        if all(modelled) and any(wrong):
            return mistake.hint
    numeric = []
    for _, got, ref in answers:
        try:
            numeric.append((float(got), float(ref)))
        except (TypeError, ValueError):
            numeric = []
            break
    if len(numeric) >= 3:
        g, r = np.array(numeric).T
        if np.ptp(g) < 1e-12 and np.ptp(r) > 1e-9:
            return f"Your function returns {g[0]:g} whatever the input: it must depend on the inputs."
        mask = np.abs(r) > 1e-9
        if mask.sum() >= 3:
            ratio = g[mask] / r[mask]
            k = float(np.median(ratio))
            if np.allclose(ratio, k, rtol=1e-3) and not math.isclose(k, 1.0, rel_tol=1e-6):
                if math.isclose(k, -1.0, rel_tol=1e-3):
                    return "Your answers have the right size but the wrong sign: check a sign convention."
                for factor, word in ((180 / math.pi, "degrees where radians are expected"),
                                     (math.pi / 180, "radians where degrees are expected")):
                    if math.isclose(abs(k), factor, rel_tol=1e-3):
                        return f"Your answers are off by a factor {k:.4g}: {word}?"
                return (f"Your answers are {k:.4g} times the expected ones "
                        f"({100 * (k - 1):+.1f} %): a constant factor is wrong.")
    return "Compare your answer with the expected one on the input shown."


def grade(exercise: Exercise, fn, *, figure: Callable | None = None) -> CheckResult:
    """Grade ``fn`` against ``exercise`` (see the module docstring).

    Parameters
    ----------
    exercise : Exercise
    fn : callable
        The student's function.
    figure : callable, optional
        ``figure(fn) -> matplotlib Figure`` drawn beside the feedback when ``fn`` runs.
    """
    name = exercise.name
    if not callable(fn):
        return CheckResult(name, False, "failed", f"check({name!r}, fn) needs your function "
                                                  f"itself, got {type(fn).__name__}.")
    failures, tried = [], 0
    names = _parameter_names(exercise.reference)
    for args in exercise.cases:
        got, error, not_done = _call(fn, args)
        tried += 1
        if not_done:
            return CheckResult(name, False, "not done",
                               f"not done yet: replace `raise NotImplementedError` in {name} "
                               f"with your code, run the cell, then this check again.")
        expected = exercise.reference(*args)
        if error or not exercise.same(expected, got):
            failures.append(Failure(args, expected, got, error, names))
    generated = []
    if not failures:
        small = _shrunk(exercise, fn)
        tried += EXAMPLES
        if small is not None:
            got, error, _ = _call(fn, small)
            failures.append(Failure(small, exercise.reference(*small), got, error, names))
    trial = _trial(exercise, fn)
    simulated = f"\nIn the simulator: {trial.summary}" if trial else ""
    fig = trial.figure if trial else _figure(figure, fn)
    if fig is not None:               # shown inside the result's HTML, not a second time inline
        import matplotlib.pyplot as plt

        plt.close(fig)
    if failures:
        failures.sort(key=lambda f: f.gap < CLEAR)     # stable: a case barely off goes last
        generated = _generated(exercise, DIAGNOSIS_INPUTS)
        hint = _diagnose(exercise, fn, [f.args for f in failures] + generated)
        first = failures[0]
        received = first.error or _short(first.got)
        if trial and trial.passed:
            simulated += (" The simulator agrees with the reference there, but the input above "
                          "shows the error: the check needs both.")
        text = (f"{hint}\nFirst failing input {first.inputs}: expected "
                f"{_short(first.expected)}, received {received}.{simulated}")
        return CheckResult(name, False, "failed", text, failures, tried + len(generated), fig)
    agree = (f"the {len(exercise.cases)} fixed cases and {EXAMPLES} generated inputs agree with "
             f"the reference")
    if trial and not trial.passed:
        return CheckResult(name, False, "failed", f"Your function is right on the inputs tried "
                           f"({agree}), but not in the simulator: {trial.summary}", [], tried, fig)
    return CheckResult(name, True, "passed", f"passed: {agree}.{simulated}", [], tried, fig)


def _parameter_names(fn) -> tuple:
    """The names of ``fn``'s parameters (empty when it has no signature)."""
    import inspect

    try:
        return tuple(inspect.signature(fn).parameters)
    except (TypeError, ValueError):
        return ()


def _trial(exercise: Exercise, fn) -> Trial | None:
    """The exercise's simulated trial of ``fn``, or None (no simulation, or it could not run)."""
    if exercise.simulation is None:
        return None
    try:
        return exercise.simulation(fn)
    except Exception as exc:  # the student's function broke the run: say so, never crash
        return Trial(False, f"the run stopped with {type(exc).__name__}: {exc}")


def _figure(figure, fn):
    if figure is None:
        return None
    try:
        return figure(fn)
    except Exception:  # the figure is a help, never the verdict
        return None

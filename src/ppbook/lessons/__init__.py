"""The lessons: each notebook's studies and findings, tested by one claim protocol.

One module per notebook (``n00_overview`` for ``00_overview.ipynb``, ...); this package holds
what they share, written once:

* the protocol: a :class:`Claim` (who makes it, the statement as the source words it, the
  scenarios, the measurement, and a decision :class:`Rule` declared before the measurement),
  :meth:`Claim.test` turning a measured value into a :class:`Finding`, and
  :func:`findings_table`, which renders whole in JupyterLab and in the HTML export;
* :class:`Proportion` for sampled measures, with its Wilson 95 % interval: a verdict the
  interval does not support is "partly" at most;
* :func:`fast_mode` (``PPBOOK_FAST``): it may shrink figures and explorers, never the data
  behind a verdict;
* the named paths the notebooks share (:func:`straight_path`, :func:`l_path`, ...);
* :func:`departures_table`, ppbook's departures from the seed, built from the code.

>>> rule = at_least(2.0, partly=1.2, unit="x")
>>> claim = Claim("ratio", "pure pursuit tracks at least twice as closely", rule,
...               measure="RMS ratio PID / pure pursuit", scenarios="L path")
>>> claim.test(3.1).verdict, claim.test(1.5).verdict, claim.test(0.9).verdict
('holds', 'partly', 'does not hold')
>>> Claim("p", "most boxes are avoided", at_least(0.9, partly=0.5)).test(Proportion(19, 20)).verdict
'partly'
"""

from __future__ import annotations

import html
import math
import os
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, require
from ..interpolation import InterpolationParams

#: the verdicts a finding can have
HOLDS, PARTLY, NOT_HOLD, NOT_TESTABLE = VERDICTS = ("holds", "partly", "does not hold",
                                                    "not testable here")
#: who makes a claim: the seed (with its section and words) or the workbook itself
SOURCES = ("seed", "ppbook")

_TRUE = ("1", "true", "yes", "on")
_FALSE = ("", "0", "false", "no", "off")


def fast_mode() -> bool:
    """True when ``PPBOOK_FAST`` asks for the small figures and explorers (CI sets it to 1).

    Accepted values (any case): 1/true/yes/on and 0/false/no/off or unset; anything else is a
    :class:`~ppbook.errors.ParameterError`. Fast mode never changes the data behind a verdict.

    >>> isinstance(fast_mode(), bool)
    True
    """
    raw = os.environ.get("PPBOOK_FAST", "").strip().lower()
    if raw in _TRUE:
        return True
    if raw in _FALSE:
        return False
    raise ParameterError(f"PPBOOK_FAST={raw!r} is not understood; use 1 (small figures) or 0")


# ------------------------------------------------------------------------------ measures


def wilson_interval(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a proportion (95 % for the default ``z``).

    Parameters
    ----------
    successes, trials : int
        Counts, 0 <= successes <= trials, trials >= 1.
    z : float
        Normal quantile of the confidence level.

    >>> lo, hi = wilson_interval(19, 20)
    >>> round(lo, 3), round(hi, 3)
    (0.764, 0.991)
    """
    from ..robustness import wilson_interval as interval   # the one formula, in the core

    require(trials >= 1 and 0 <= successes <= trials,
            f"a proportion needs 0 <= successes <= trials and trials >= 1, got {successes}/{trials}")
    return interval(successes, trials, z)


@dataclass(frozen=True)
class Proportion:
    """A sampled proportion ``successes / trials`` with its Wilson 95 % interval.

    Parameters
    ----------
    successes, trials : int
    """

    successes: int
    trials: int

    def __post_init__(self):
        wilson_interval(self.successes, self.trials)  # validates

    @property
    def value(self) -> float:
        return self.successes / self.trials

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.trials)

    def __str__(self) -> str:
        lo, hi = self.interval
        return (f"{self.successes}/{self.trials} = {100 * self.value:.1f} % "
                f"(95 % CI {100 * lo:.1f}-{100 * hi:.1f} %)")


# ------------------------------------------------------------------------------ rules


@dataclass(frozen=True)
class Rule:
    """A decision rule, declared before the measurement (thresholds are data, shown in the table).

    Build with :func:`at_least`, :func:`at_most`, :func:`is_true` or :func:`not_testable`.

    Parameters
    ----------
    kind : {"at_least", "at_most", "is_true", "not_testable"}
    holds : float or None
        The threshold at which the claim holds.
    partly : float or None
        The threshold at which it holds in part (None: no "partly" band, except for a
        :class:`Proportion` whose estimate passes ``holds`` while its interval does not).
    unit : str
        The unit of the thresholds, for the table (``"%"`` scales a fraction by 100).
    reason : str
        Why a claim is not testable here (``kind="not_testable"``).
    """

    kind: str
    holds: float | None = None
    partly: float | None = None
    unit: str = ""
    reason: str = ""

    def __post_init__(self):
        require(self.kind in ("at_least", "at_most", "is_true", "not_testable"),
                f"unknown rule kind {self.kind!r}")
        if self.kind in ("at_least", "at_most"):
            require(self.holds is not None and math.isfinite(self.holds),
                    f"a {self.kind} rule needs a finite threshold, got {self.holds!r}")
            if self.partly is not None:
                ok = self.partly <= self.holds if self.kind == "at_least" else self.partly >= self.holds
                require(ok, f"the 'partly' threshold {self.partly} must be on the lenient side "
                            f"of {self.holds} for an {self.kind} rule")
        if self.kind == "not_testable":
            require(bool(self.reason), "a not_testable rule needs its reason")

    def _fmt(self, x: float) -> str:
        if self.unit == "%":
            return f"{100 * x:g} %"
        return f"{x:g}{(' ' + self.unit) if self.unit else ''}"

    def describe(self) -> str:
        """The rule in words, e.g. ``"holds if ≥ 2 x; partly if ≥ 1.2 x"``."""
        if self.kind == "is_true":
            return "holds if true, else does not hold"
        if self.kind == "not_testable":
            return f"not testable here: {self.reason}"
        sign = "≥" if self.kind == "at_least" else "≤"
        text = f"holds if {sign} {self._fmt(self.holds)}"
        if self.partly is not None:
            text += f"; partly if {sign} {self._fmt(self.partly)}"
        return text

    def decide(self, value) -> str:
        """The verdict for ``value`` (a number, a bool or a :class:`Proportion`)."""
        if self.kind == "not_testable":
            return NOT_TESTABLE
        if self.kind == "is_true":
            require(isinstance(value, (bool, np.bool_)), f"an is_true rule takes a bool, got {value!r}")
            return HOLDS if value else NOT_HOLD
        if isinstance(value, Proportion):
            point = value.value
            lo, hi = value.interval
            supported = lo if self.kind == "at_least" else hi
        else:
            require(isinstance(value, (int, float, np.integer, np.floating))
                    and not isinstance(value, bool),
                    f"an {self.kind} rule takes a number or a Proportion, got {value!r}")
            point = supported = float(value)
        if not math.isfinite(point):
            return NOT_HOLD
        passes = (lambda x, t: x >= t) if self.kind == "at_least" else (lambda x, t: x <= t)
        if passes(supported, self.holds):
            return HOLDS
        if passes(point, self.holds):
            return PARTLY  # the estimate passes, its interval does not support it
        if self.partly is not None and passes(point, self.partly):
            return PARTLY
        return NOT_HOLD


def at_least(holds: float, *, partly: float | None = None, unit: str = "") -> Rule:
    """Holds when the measure is at least ``holds``; partly when at least ``partly``.

    Parameters
    ----------
    holds, partly : float
    unit : str
    """
    return Rule("at_least", float(holds), None if partly is None else float(partly), unit)


def at_most(holds: float, *, partly: float | None = None, unit: str = "") -> Rule:
    """Holds when the measure is at most ``holds``; partly when at most ``partly``.

    Parameters
    ----------
    holds, partly : float
    unit : str
    """
    return Rule("at_most", float(holds), None if partly is None else float(partly), unit)


def is_true() -> Rule:
    """Holds when the measured condition is true, else does not hold."""
    return Rule("is_true")


def not_testable(reason: str) -> Rule:
    """The claim cannot be tested in this simulation; ``reason`` says why.

    Parameters
    ----------
    reason : str
    """
    return Rule("not_testable", reason=reason)


# ------------------------------------------------------------------------------ claims


@dataclass(frozen=True)
class Claim:
    """A claim, tested the same way in every notebook.

    Parameters
    ----------
    key : str
        A short name, unique within its notebook (tests address verdicts by it).
    statement : str
        The claim as its source words it, in English, not strengthened.
    rule : Rule
        The decision rule, declared before the measurement.
    source : {"seed", "ppbook"}
        Who makes it. A seed claim carries its ``section`` and ``quote``; a ppbook claim has
        neither (a statement of the workbook never stands under a seed section).
    section : str
        The seed's section, e.g. ``"4.2.8"``.
    quote : str
        The seed's own words, in Spanish, short.
    scenarios : str
        What is run (paths, maps, families of random cases).
    measure : str
        What is measured, with its unit.
    departures : tuple of str
        Keys of :mod:`ppbook.departures` records that matter to it.
    """

    key: str
    statement: str
    rule: Rule
    source: str = "ppbook"
    section: str = ""
    quote: str = ""
    scenarios: str = ""
    measure: str = ""
    departures: tuple[str, ...] = ()

    def __post_init__(self):
        require(self.source in SOURCES, f"source must be one of {SOURCES}, got {self.source!r}")
        if self.source == "seed":
            require(bool(self.section) and bool(self.quote),
                    f"seed claim {self.key!r} needs the seed's section and a short quote")
        else:
            require(not self.section and not self.quote,
                    f"ppbook claim {self.key!r} must not stand under a seed section or quote")

    @property
    def who(self) -> str:
        """``"seed §5.5"`` or ``"ppbook"``."""
        return f"seed §{self.section}" if self.source == "seed" else "ppbook"

    def test(self, value, detail: str = "", *, fmt: str = "{:.3g}") -> Finding:
        """Decide the claim on ``value`` and return the :class:`Finding`.

        Parameters
        ----------
        value : float, bool, Proportion or None
            The measurement (None only for a not-testable claim).
        detail : str
            The numbers behind it, formatted from the notebook's own results.
        fmt : str
            Format of a numeric ``value``.
        """
        verdict = self.rule.decide(value)
        if value is None or self.rule.kind == "not_testable":
            shown = ""
        elif isinstance(value, Proportion):
            shown = str(value)
        elif isinstance(value, (bool, np.bool_)):
            shown = "yes" if value else "no"
        else:
            x, unit = float(value), self.rule.unit
            shown = f"{100 * x:.1f} %" if unit == "%" else fmt.format(x) + (f" {unit}" if unit else "")
        measured = "; ".join(part for part in (shown, detail) if part)
        return Finding(self, value, measured, verdict)


@dataclass(frozen=True)
class Finding:
    """A claim decided on a measurement.

    Attributes
    ----------
    claim : Claim
    value : float, bool, Proportion or None
    measured : str
        The value as shown (with its interval) and the numbers behind it.
    verdict : str
        One of :data:`VERDICTS`.
    """

    claim: Claim
    value: object
    measured: str
    verdict: str

    @property
    def key(self) -> str:
        return self.claim.key


class FindingsTable:
    """A notebook's findings, rendered whole (no truncated cells) in JupyterLab and in HTML exports.

    Parameters
    ----------
    findings : iterable of Finding
    """

    COLUMNS = ("who", "claim", "rule (declared before measuring)", "measured", "verdict")

    def __init__(self, findings):
        self.findings = list(findings)
        require(all(isinstance(f, Finding) for f in self.findings),
                "findings_table takes ppbook.lessons.Finding objects (from Claim.test)")
        keys = [f.key for f in self.findings]
        require(len(set(keys)) == len(keys), f"claim keys repeat in one table: {keys}")

    def __iter__(self):
        return iter(self.findings)

    def __len__(self):
        return len(self.findings)

    @property
    def verdicts(self) -> dict[str, str]:
        """``{claim key: verdict}``."""
        return {f.key: f.verdict for f in self.findings}

    def _rows(self):
        for f in self.findings:
            c = f.claim
            claim = c.statement
            if c.quote:
                claim += f" («{c.quote}»)"
            if c.scenarios:
                claim += f" [{c.scenarios}]"
            measure = f"{c.measure}: " if c.measure else ""
            yield (c.who, claim, c.rule.describe(), measure + f.measured, f.verdict)

    @property
    def frame(self):
        """The table as a pandas DataFrame (one row per finding, indexed by claim key)."""
        import pandas as pd

        return pd.DataFrame(list(self._rows()), columns=list(self.COLUMNS),
                            index=pd.Index([f.key for f in self.findings], name="key"))

    def _repr_html_(self) -> str:
        colours = {HOLDS: "#1a7f37", PARTLY: "#9a6700", NOT_HOLD: "#cf222e", NOT_TESTABLE: "#57606a"}
        head = "".join(f"<th style='text-align:left'>{html.escape(c)}</th>" for c in self.COLUMNS)
        body = []
        for row in self._rows():
            cells = [f"<td style='text-align:left;white-space:normal;vertical-align:top'>"
                     f"{html.escape(str(v))}</td>" for v in row[:-1]]
            verdict = row[-1]
            cells.append(f"<td style='text-align:left;vertical-align:top;font-weight:bold;"
                         f"color:{colours[verdict]}'>{html.escape(verdict)}</td>")
            body.append("<tr>" + "".join(cells) + "</tr>")
        return ("<table class='ppbook-findings' style='table-layout:auto;width:100%'>"
                f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>")

    def __repr__(self) -> str:
        return "\n".join(f"[{v}] {w}: {c} | {m}" for w, c, _, m, v in self._rows())


def findings_table(findings) -> FindingsTable:
    """The findings a notebook ends with, rendered whole (claim, rule, measured value, verdict).

    Parameters
    ----------
    findings : iterable of Finding
    """
    return FindingsTable(findings)


# ------------------------------------------------------------------------------ departures


def departures_table(notebook: str | None = None):
    """ppbook's departures from the seed as a DataFrame, built from the code's records.

    Parameters
    ----------
    notebook : str, optional
        Only the rows that matter to this notebook (``"04"``); None: all of them.
    """
    import pandas as pd

    from ..departures import all_departures

    rows = [d for d in all_departures() if notebook is None or notebook in d.notebooks]
    return pd.DataFrame(
        [(d.what, d.seed, d.ppbook, d.why, d.seed_setting or "-", ", ".join(d.notebooks))
         for d in rows],
        columns=["rule", "the seed", "ppbook", "why", "the seed's behaviour back", "notebooks"],
        index=pd.Index([d.key for d in rows], name="key"))


# ------------------------------------------------------------------------------ named paths

#: the L-shaped test path: 2 m along x, a 90° left turn, 2 m along y [m]
L_PATH_WAYPOINTS = ((0.0, 0.0), (2.0, 0.0), (2.0, 2.0))
#: the seed's example query (figure 3.4), used by notebooks 01, 02 and 07 [m]
SEED_QUERY = ((0.0, 0.0), (1.0, 3.0))


def straight_path(length: float = 8.0, points_per_m: float = InterpolationParams.points_per_m) -> np.ndarray:
    """Local waypoints (M, 2) [m] of a straight line from the origin along +x.

    Parameters
    ----------
    length : float
        Line length [m]; 8 m leaves room past an obstacle at 4 m for a return point.
    points_per_m : float
        Local waypoints per metre [1/m] (seed ``escala_npoints``).
    """
    require(isinstance(length, (int, float)) and math.isfinite(length) and length > 0,
            f"length must be a positive number of metres, got {length!r}")
    require(isinstance(points_per_m, (int, float)) and math.isfinite(points_per_m) and points_per_m > 0,
            f"points_per_m must be a positive number, got {points_per_m!r}")
    n = max(2, int(math.ceil(length * points_per_m)) + 1)
    return np.column_stack([np.linspace(0.0, length, n), np.zeros(n)])


def l_path(points_per_m: float = InterpolationParams.points_per_m) -> np.ndarray:
    """Local waypoints (M, 2) [m] of the L-shaped path (:data:`L_PATH_WAYPOINTS`), linearly interpolated.

    Parameters
    ----------
    points_per_m : float
        Local waypoints per metre [1/m] (seed ``escala_npoints``).
    """
    from ..interpolation import interpolate

    return np.asarray(interpolate(np.array(L_PATH_WAYPOINTS), points_per_m=points_per_m,
                                  method="linear"), dtype=float)

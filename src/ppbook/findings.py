"""A notebook's findings: each claim of the seed (or of the lesson), its measured value, a verdict.

Every notebook ends with ``pp.findings_table([...])`` built from numbers computed in the
notebook, and a test asserts each verdict from the package, so a change of the code that
changes a conclusion fails CI. The verdict is computed, never typed: :func:`verdict` turns a
measured comparison into one of :data:`VERDICTS`.

>>> f = Finding("5.5", "large L raises the error", "RMS 8.5 mm at L=0.2, 91 mm at L=1.0",
...             verdict(True))
>>> f.verdict
'holds'
>>> findings_table([f]).columns.tolist()
['section', 'claim', 'measured', 'verdict']
"""

from __future__ import annotations

from dataclasses import astuple, dataclass, fields

from .errors import require

#: the three verdicts a finding can have
VERDICTS = ("holds", "partly", "does not hold")


def verdict(holds: bool, partly: bool = False) -> str:
    """``"holds"`` when ``holds``, else ``"partly"`` when ``partly``, else ``"does not hold"``.

    Parameters
    ----------
    holds : bool
        The claim holds as stated.
    partly : bool
        It holds in part (used when ``holds`` is False).
    """
    if holds:
        return VERDICTS[0]
    return VERDICTS[1] if partly else VERDICTS[2]


@dataclass(frozen=True)
class Finding:
    """One checked claim.

    Parameters
    ----------
    section : str
        Where the claim stands (the seed's section, e.g. ``"4.2.8"``, or ``"ppbook"``).
    claim : str
        The claim in one sentence.
    measured : str
        The measured value(s) that decide it, formatted from the notebook's own numbers.
    verdict : str
        One of :data:`VERDICTS` (use :func:`verdict`).
    """

    section: str
    claim: str
    measured: str
    verdict: str

    def __post_init__(self):
        require(self.verdict in VERDICTS,
                f"verdict must be one of {VERDICTS}, got {self.verdict!r}; use ppbook.findings.verdict")


def findings_table(findings):
    """A pandas DataFrame (section, claim, measured, verdict), one row per :class:`Finding`.

    Parameters
    ----------
    findings : iterable of Finding
        The rows, in order.
    """
    import pandas as pd

    rows = list(findings)
    require(all(isinstance(f, Finding) for f in rows), "findings_table takes Finding objects")
    return pd.DataFrame([astuple(f) for f in rows], columns=[f.name for f in fields(Finding)])

"""Where ppbook departs from the seed, recorded next to the code that departs.

A parameter that ppbook adds or whose default differs from the seed's rule is declared with
:func:`departs` instead of a plain default (the record rides in the dataclass field's
metadata); a rule with no parameter of its own is recorded with :func:`departure` at module
level beside the code. :func:`all_departures` collects both, so the table notebook 00 shows
(:func:`ppbook.lessons.departures_table`) is built from the code and cannot drift from it.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Demo:
...     gain: float = departs(2.0, key="demo_gain", what="gain", seed="1.0", ppbook="2.0",
...                           why="an example", seed_setting="gain=1.0")
>>> Demo().gain, field_departures(Demo)[0].key
(2.0, 'demo_gain')
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields

#: key -> Departure, for the rules recorded with :func:`departure`
_RULES: dict[str, Departure] = {}


@dataclass(frozen=True)
class Departure:
    """One place where ppbook's default is not the seed's literal rule.

    Parameters
    ----------
    key : str
        A short unique name (notebooks link rows by it).
    what : str
        The rule or parameter, in a few words.
    seed : str
        What the seed does (its section where it says so).
    ppbook : str
        What ppbook does by default.
    why : str
        Why ppbook departs (the failure the seed's rule has, or the gap it leaves).
    seed_setting : str
        How to get the seed's behaviour back (a parameter setting), or ``""`` where there is none.
    notebooks : tuple of str
        The notebooks where the departure matters (``"04"``, ...).
    parameter : str
        The parameter that carries it (filled in for :func:`departs` records).
    """

    key: str
    what: str
    seed: str
    ppbook: str
    why: str
    seed_setting: str = ""
    notebooks: tuple[str, ...] = ()
    parameter: str = ""


def departs(default, *, key: str, what: str, seed: str, ppbook: str, why: str,
            seed_setting: str = "", notebooks: tuple[str, ...] = ()):
    """A dataclass field with ``default`` whose metadata records a :class:`Departure`.

    Parameters
    ----------
    default
        The field's default value.
    key, what, seed, ppbook, why, seed_setting, notebooks
        As in :class:`Departure`.
    """
    record = Departure(key, what, seed, ppbook, why, seed_setting, tuple(notebooks))
    return field(default=default, metadata={"departure": record})


def departure(key: str, *, what: str, seed: str, ppbook: str, why: str, seed_setting: str = "",
              notebooks: tuple[str, ...] = ()) -> Departure:
    """Record a departure that has no parameter of its own (call it beside the code).

    Parameters
    ----------
    key, what, seed, ppbook, why, seed_setting, notebooks
        As in :class:`Departure`.
    """
    record = Departure(key, what, seed, ppbook, why, seed_setting, tuple(notebooks))
    if key in _RULES and _RULES[key] != record:
        raise ValueError(f"departure {key!r} is recorded twice with different texts")
    _RULES[key] = record
    return record


def field_departures(cls) -> list[Departure]:
    """The :class:`Departure` records in the fields of dataclass ``cls``, each with its parameter.

    Parameters
    ----------
    cls : type
        A dataclass.
    """
    out = []
    for f in fields(cls):
        record = f.metadata.get("departure")
        if record is not None:
            default = f.default if f.default is not MISSING else None
            out.append(Departure(**{**record.__dict__, "parameter": f"{f.name}={default!r}"}))
    return out


def all_departures() -> list[Departure]:
    """Every departure of ppbook from the seed: the parameters' records, then the rules'."""
    from . import config, controllers, planning, reroute, replanner, sim  # noqa: F401  (they record)

    records = [d for cls in config.GROUPS.values() for d in field_departures(cls)]
    records += list(_RULES.values())
    keys = [d.key for d in records]
    duplicated = sorted({k for k in keys if keys.count(k) > 1})
    if duplicated:
        raise ValueError(f"departure keys recorded twice: {duplicated}")
    return records

"""ppbook's exceptions.

Every bad input raises a :class:`PPBookError` (a ``ValueError``) whose message says what was
wrong and how to fix it. A missing file raises :class:`PPBookFileNotFoundError`, which is both a
``PPBookError`` and a ``FileNotFoundError``.
"""

from __future__ import annotations


class PPBookError(ValueError):
    """Base class of ppbook's errors: a bad input, with the problem and the fix in the message."""


class PPBookFileNotFoundError(PPBookError, FileNotFoundError):
    """A file ppbook was asked to read does not exist."""


class MapFormatError(PPBookError):
    """A map file (map_server YAML, image, MovingAI .map) is malformed."""


class NoPathError(PPBookError):
    """The planner proved that the goal cannot be reached from the start."""


class PlanningError(PPBookError):
    """A planning query is invalid (start or goal outside the map or blocked, unknown algorithm)."""


class ParameterError(PPBookError):
    """A parameter is out of range, NaN, or unknown."""


def require(condition: bool, message: str, error: type[PPBookError] = ParameterError) -> None:
    """Raise ``error(message)`` unless ``condition`` holds (a one-line guard for inputs)."""
    if not condition:
        raise error(message)


def is_finite_number(value) -> bool:
    """True when ``value`` converts to a finite float (False for None, strings, NaN, inf)."""
    import math

    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def require_positive(obj, *names: str) -> None:
    """Raise ParameterError unless each attribute ``names`` of ``obj`` is a finite number > 0."""
    for name in names:
        value = getattr(obj, name)
        require(is_finite_number(value) and value > 0,
                f"{name} must be a positive finite number, got {value!r}; pass a value > 0")


def require_non_negative(obj, *names: str) -> None:
    """Raise ParameterError unless each attribute ``names`` of ``obj`` is a finite number >= 0."""
    for name in names:
        value = getattr(obj, name)
        require(is_finite_number(value) and value >= 0,
                f"{name} must be a finite number >= 0, got {value!r}; pass 0 to disable it")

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


class IgnoredParameterWarning(UserWarning):
    """A parameter was given explicitly that the chosen controller or strategy does not read."""


def require(condition: bool, message: str, error: type[PPBookError] = ParameterError) -> None:
    """Raise ``error(message)`` unless ``condition`` holds (a one-line guard for inputs).

    Parameters
    ----------
    condition : bool
        What must hold.
    message : str
        What was wrong and how to fix it.
    error : type
        The PPBookError subclass to raise.
    """
    if not condition:
        raise error(message)


def is_finite_number(value) -> bool:
    """True when ``value`` is a finite real number (False for None, strings, bools, NaN, inf).

    A string such as ``"0.2"`` is rejected rather than converted: a number typed as text is a
    mistake the caller should see, not something to guess at.

    Parameters
    ----------
    value : object
        Anything.

    >>> is_finite_number(0.2), is_finite_number("0.2"), is_finite_number(float("nan"))
    (True, False, False)
    """
    import math
    import numbers

    if isinstance(value, (bool, str, bytes)) or not isinstance(value, numbers.Real):
        return False
    return math.isfinite(float(value))


def finite_numbers(value, count: int, message: str) -> tuple:
    """``value`` as a tuple of ``count`` finite floats, or a ParameterError with ``message``.

    Parameters
    ----------
    value : array_like
        A point, a pose or any short sequence of numbers.
    count : int
        How many numbers it must hold.
    message : str
        The error's text (name the value, its form and the bad input).

    >>> finite_numbers([1, 2.5], 2, "a point")
    (1.0, 2.5)
    """
    import math

    import numpy as np

    try:
        numbers = tuple(float(c) for c in np.asarray(value, dtype=float).ravel())
    except (TypeError, ValueError):
        numbers = ()
    require(len(numbers) == count and all(math.isfinite(c) for c in numbers), message)
    return numbers


def require_positive(obj, *names: str) -> None:
    """Raise ParameterError unless each attribute ``names`` of ``obj`` is a finite number > 0.

    Parameters
    ----------
    obj : object
        The object (usually a parameter dataclass) whose attributes are checked.
    *names : str
        Attribute names to check.
    """
    for name in names:
        value = getattr(obj, name)
        require(is_finite_number(value) and value > 0,
                f"{name} must be a positive finite number, got {value!r} "
                f"({type(value).__name__}); pass a number > 0")


def require_non_negative(obj, *names: str) -> None:
    """Raise ParameterError unless each attribute ``names`` of ``obj`` is a finite number >= 0.

    Parameters
    ----------
    obj : object
        The object (usually a parameter dataclass) whose attributes are checked.
    *names : str
        Attribute names to check.
    """
    for name in names:
        value = getattr(obj, name)
        require(is_finite_number(value) and value >= 0,
                f"{name} must be a finite number >= 0, got {value!r} "
                f"({type(value).__name__}); pass 0 to disable it")


def require_bool(obj, *names: str) -> None:
    """Raise ParameterError unless each attribute ``names`` of ``obj`` is True or False.

    Parameters
    ----------
    obj : object
        The object (usually a parameter dataclass) whose attributes are checked.
    *names : str
        Attribute names to check.
    """
    for name in names:
        value = getattr(obj, name)
        require(isinstance(value, bool), f"{name} must be True or False, got {value!r} "
                                         f"({type(value).__name__})")


def require_int(obj, *names: str, minimum: int | None = None) -> None:
    """Raise ParameterError unless each attribute ``names`` of ``obj`` is an integer (not a bool)
    and, with ``minimum``, at least ``minimum``.

    Parameters
    ----------
    obj : object
        The object (usually a parameter dataclass) whose attributes are checked.
    *names : str
        Attribute names to check.
    minimum : int, optional
        Smallest allowed value.
    """
    import numbers

    for name in names:
        value = getattr(obj, name)
        ok = isinstance(value, numbers.Integral) and not isinstance(value, bool)
        require(ok and (minimum is None or value >= minimum),
                f"{name} must be an integer{'' if minimum is None else f' >= {minimum}'}, "
                f"got {value!r} ({type(value).__name__})")


def check_keywords(given, allowed, where: str) -> None:
    """Raise ParameterError naming close matches when ``given`` has a name not in ``allowed``.

    For functions that take ``**kwargs`` (python-control's rule: unknown keyword arguments raise).

    Parameters
    ----------
    given : mapping or iterable of str
        The keyword names passed.
    allowed : iterable of str
        The names the function accepts.
    where : str
        The function's name, for the message.

    >>> check_keywords({"cost_weigth": 1}, ["cost_weight"], "plan")
    Traceback (most recent call last):
    ...
    ppbook.errors.ParameterError: plan got an unknown keyword 'cost_weigth' (did you mean 'cost_weight'?); it accepts cost_weight
    """
    import difflib

    allowed = sorted(allowed)
    for name in given:
        if name not in allowed:
            close = difflib.get_close_matches(name, allowed, n=3)
            hint = f" (did you mean {' or '.join(repr(c) for c in close)}?)" if close else ""
            raise ParameterError(f"{where} got an unknown keyword {name!r}{hint}; "
                                 f"it accepts {', '.join(allowed)}")

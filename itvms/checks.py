"""Argument checks shared by the numerical modules: messages name the argument, the range and the value."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from itvms.docstrings import fill
from itvms.errors import ConfigError

__all__ = ["positive", "in_range"]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "name_value": """\
name : str
    Parameter name for the message.
value : Any
    The value.""",
}


@fill(_DOC)
def positive(name: str, value: Any, unit: str = "") -> float:
    """``float(value)`` if it is finite and > 0, else :class:`ConfigError` ``"<name> must be in (0, inf) ..."``.

    Parameters
    ----------
    %(name_value)s
    unit : str
        Its unit (for the message).

    Returns
    -------
    positive : float
        The value.
    """
    return _checked(name, value, unit, "(0, inf)", "a real number", lambda v: v > 0.0)


@fill(_DOC)
def in_range(name: str, value: Any, lo: float, hi: float, unit: str = "") -> float:
    """``float(value)`` if it is finite and in [lo, hi], else :class:`ConfigError` naming the range.

    Parameters
    ----------
    %(name_value)s
    lo, hi : float
        Closed range, in ``unit``.
    unit : str
        Its unit (for the message).

    Returns
    -------
    in_range : float
        The value.
    """
    return _checked(name, value, unit, f"[{lo!r}, {hi!r}]", "a number", lambda v: lo <= v <= hi)


def _checked(name: str, value: Any, unit: str, rng: str, what: str, inside: Callable[[float], bool]) -> float:
    """``float(value)`` if it is finite and ``inside``, else :class:`ConfigError` naming ``rng``."""
    u = f" {unit}" if unit else ""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be {what} in {rng}{u}; got {value!r}") from None
    if not (math.isfinite(v) and inside(v)):
        raise ConfigError(f"{name} must be in {rng}{u}; got {value!r}")
    return v

"""Exceptions raised by itvms. Each message names the parameter, the expected range and the value."""

from __future__ import annotations

__all__ = [
    "ItvmsError",
    "ConfigError",
    "GeometryError",
    "CrackError",
    "ConvergenceError",
    "TableError",
    "PlausibilityError",
    "WorkLimitError",
]


class ItvmsError(Exception):
    """Base class of every error this package raises on purpose."""


class ConfigError(ItvmsError, ValueError):
    """A configuration key is unknown, of the wrong type or out of range."""


class GeometryError(ItvmsError, ValueError):
    """The gear geometry cannot be built (pointed teeth, interference, no contact ...)."""


class CrackError(ItvmsError, ValueError):
    """The crack definition is outside what the section model supports."""


class ConvergenceError(ItvmsError, RuntimeError):
    """An iterative solver did not reach its tolerance."""


class TableError(ItvmsError, ValueError):
    """A stiffness table file is corrupt, incompatible or misused."""


class PlausibilityError(ItvmsError, ValueError):
    """Accepted inputs give a physically implausible result (the model is extrapolated too far)."""


class WorkLimitError(ItvmsError, ValueError):
    """The requested problem exceeds the memory or work bound checked before it starts."""

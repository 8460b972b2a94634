"""Errors of the FMU build."""

from __future__ import annotations

from itvms.errors import ItvmsError

__all__ = ["FMUBuildError"]


class FMUBuildError(ItvmsError, RuntimeError):
    """The FMU could not be generated, compiled, packed or validated (message names the step and the cause)."""

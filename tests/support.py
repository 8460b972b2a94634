"""Test helpers shared by the tiers: how a test builds model inputs without repeating the assembly.

Tests construct dynamics parameters through :func:`dyn_params` so that the one place turning a
configuration into SI parameters is exercised, and a change of that step is made once here.
"""

from __future__ import annotations

from typing import Any

from dynamics.params import parameters_from_table


def dyn_params(table: Any, cfg: Any = None, **overrides: Any):
    """Dynamics parameters of ``table`` with the configuration ``cfg`` (default: the baseline).

    ``overrides`` are :class:`dynamics.params.DynamicsParameters` fields in SI units.
    """
    dynamics = None if cfg is None else cfg.dynamics
    return parameters_from_table(table, dynamics, **overrides)

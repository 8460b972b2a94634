"""Lumped-parameter vibration model of the cracked spur-gear pair.

Reads an :class:`itvms.table.StiffnessTable` (never the stiffness core). Equations:
``docs/model/dynamics.md``.

>>> from dynamics import simulate, parameters_from_table            # doctest: +SKIP
>>> res = simulate(table, parameters_from_table(table), duration_s=0.2)  # doctest: +SKIP
>>> res.signals()["dte"]                                              # doctest: +SKIP
"""

from dynamics.integrate import METHODS, Integrator, ShootingReport, shoot_periodic, simulate, simulate_config
from dynamics.models import EightDofModel, GearModel, OneDofModel, Segment, SixDofModel, make_model
from dynamics.params import DEFAULTS, MODELS, DynamicsParameters, parameters_from_table
from dynamics.result import SimulationResult

__all__ = [
    "METHODS",
    "MODELS",
    "DEFAULTS",
    "DynamicsParameters",
    "parameters_from_table",
    "GearModel",
    "OneDofModel",
    "SixDofModel",
    "EightDofModel",
    "Segment",
    "make_model",
    "Integrator",
    "ShootingReport",
    "shoot_periodic",
    "simulate",
    "simulate_config",
    "SimulationResult",
]

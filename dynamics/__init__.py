"""Lumped-parameter vibration model of the cracked spur-gear pair.

Reads an :class:`itvms.table.StiffnessTable` (never the stiffness core). Equations:
``docs/model/dynamics.md``.

>>> from dynamics import simulate, parameters_from_table            # doctest: +SKIP
>>> res = simulate(table, parameters_from_table(table, settings), duration_s=0.2)  # doctest: +SKIP

``settings``: SI dynamics settings (:data:`dynamics.params.SETTINGS`), e.g.
``itvms.assembly.assemble(cfg).dynamics``.
>>> res.signals()["dte"]                                              # doctest: +SKIP
"""

from dynamics.integrate import METHODS, Integrator, ShootingReport, shoot_periodic, simulate
from dynamics.models import EightDofModel, GearModel, OneDofModel, Segment, SixDofModel, make_model
from dynamics.params import MODELS, SETTINGS, DynamicsParameters, parameters_from_table
from dynamics.result import SimulationResult

__all__ = [
    "METHODS",
    "MODELS",
    "SETTINGS",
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
    "SimulationResult",
]

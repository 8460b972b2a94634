"""Lumped-parameter vibration model of the cracked spur-gear pair.

Reads an :class:`itvms.table.StiffnessTable` (never the stiffness core). Equations:
``docs/model/dynamics.md``.

>>> from dynamics import simulate, parameters_from_table            # doctest: +SKIP
>>> res = simulate(table, parameters_from_table(table, settings), duration_s=0.2)  # doctest: +SKIP

``settings``: SI dynamics settings (:data:`dynamics.params.SETTINGS`), e.g.
``itvms.assembly.assemble(cfg).dynamics``.
>>> res.signals()["dte"]                                              # doctest: +SKIP

Also exported: the diagnostics (:func:`indicators`, :func:`fm4`, ...), the sensor-noise model
(:class:`NoiseModel`, :func:`add_noise`) and the log writers/readers (:func:`write_mcap`,
:func:`write_rrd`, :func:`read_mcap`, :func:`read_rrd`). List with units: docs/API.md.
"""

from dynamics.batch import simulate_batch
from dynamics.diagnostics import compare, fm0, fm4, indicators, na4, spectrum, time_synchronous_average
from dynamics.integrate import METHODS, Integrator, ShootingReport, shoot_periodic, simulate
from dynamics.logs import read_mcap, read_rrd, write_mcap, write_rrd
from dynamics.models import MODELS, EightDofModel, GearModel, OneDofModel, Segment, SixDofModel, make_model
from dynamics.noise import NoiseModel, add_noise
from dynamics.params import SETTINGS, DynamicsParameters, parameters_from_table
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
    "simulate_batch",
    "SimulationResult",
    "indicators",
    "compare",
    "spectrum",
    "time_synchronous_average",
    "fm0",
    "fm4",
    "na4",
    "NoiseModel",
    "add_noise",
    "write_mcap",
    "write_rrd",
    "read_mcap",
    "read_rrd",
]

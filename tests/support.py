"""Test helpers shared by the tiers: how a test builds model inputs without repeating the assembly.

Tests construct dynamics parameters through :func:`dyn_params` so that the one place turning a
configuration into SI parameters (:func:`itvms.assembly.assemble`) is exercised, and a change of
that step is made once here.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from dynamics.params import parameters_from_table
from dynamics.synthetic import (
    constant_table,
    square_wave_cracked_table,  # noqa: F401  (re-exported for tests)
)
from itvms.assembly import assemble
from itvms.config import Config, DynamicsConfig
from itvms.contact.ehl import lubricant_laws


def dyn_params(table: Any, cfg: Any = None, **overrides: Any):
    """Dynamics parameters of ``table`` with the configuration ``cfg`` (default: the baseline).

    ``overrides`` are :class:`dynamics.params.DynamicsParameters` fields in SI units (``torque`` N m
    and ``omega1`` rad/s replace the table's operating point). ``cfg`` may also be a mapping of
    ``[dynamics]`` keys (config units), e.g. ``{"model": "1dof"}``.
    """
    if cfg is None:
        cfg = Config()
    elif isinstance(cfg, DynamicsConfig):
        cfg = replace(Config(), dynamics=cfg).validate()
    elif not isinstance(cfg, Config):
        cfg = Config().with_(dynamics=dict(cfg))
    return parameters_from_table(table, assemble(cfg).dynamics, **overrides)


def baseline_lubricant():
    """The Table 1 lubricant laws (:class:`itvms.contact.ehl.Lubricant`), through the assembly."""
    return lubricant_laws(assemble(Config()).lubricant)


def backlash_resonance_case(k_mesh: float):
    """A 1-DOF case whose teeth separate: constant mesh stiffness ``k_mesh`` (N/m), 50 um backlash,
    STE excitation of half the static deflection at 21000 rpm (mesh frequency near the mesh mode).

    Returns
    -------
    (table, p)
        The :func:`dynamics.synthetic.constant_table` and its dynamics parameters.
    """
    table = constant_table(k_mesh)
    d0 = 2956.0 / k_mesh  # static deflection (m) under the baseline mesh force of 2956 N
    p = dyn_params(
        table,
        model="1dof",
        speed_rad_s=21_000.0 * 2.0 * math.pi / 60.0,
        backlash_m=50e-6,
        ste_amplitude_m=0.5 * d0,
    )
    return table, p

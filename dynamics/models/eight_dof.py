"""The 8-DOF model: the 6-DOF pair between a driving motor and a load on torsional shafts
(``docs/model/dynamics.md`` 4.3).

The motor inertia ``I_m`` drives the pinion through the shaft ``k_s1``, ``c_s1``; the wheel drives
the load inertia ``I_L`` through ``k_s2``, ``c_s2`` (lumped torsional springs ``G pi d^4 / (32 L)``).
"""

from __future__ import annotations

from typing import ClassVar

from dynamics.models.base import GearModel
from dynamics.models.spec import (
    BEARING_SIGNAL_NAMES,
    CONTACT_SIGNAL,
    PAIR_SIGNAL_NAMES,
    SHAFT_SIGNAL_NAMES,
    ModelSpec,
    assemble,
    bearing_dofs,
    bearing_signals,
    bearing_supports,
    pair_signals,
    position_state,
    shaft_signals,
    shaft_supports,
    transmission_error,
)
from dynamics.params import DynamicsParameters

__all__ = ["EightDofModel"]


class EightDofModel(GearModel):
    """6dof plus driving motor and load inertias on torsional shafts (section 4.3).

    State ``[x1, y1, x2, y2, phim, phi1, q, phiL]`` + velocities.
    """

    name: ClassVar[str] = "8dof"
    positions: ClassVar[tuple[str, ...]] = ("x1", "y1", "x2", "y2", "phim", "phi1", "q", "phiL")
    signal_names: ClassVar[tuple[str, ...]] = (
        *PAIR_SIGNAL_NAMES,
        *BEARING_SIGNAL_NAMES,
        *SHAFT_SIGNAL_NAMES,
        "contact",
    )

    @staticmethod
    def describe(p: DynamicsParameters) -> ModelSpec:
        """The 6dof pair; the input torque on the motor ``phim``, the load torque on the load ``phiL``."""
        q = transmission_error(p)
        shafts = shaft_supports(p)
        return assemble(
            "8dof",
            dofs=(
                *bearing_dofs(1, p.m1),
                ("phim", "rad", p.motor_inertia_kgm2),
                ("phi1", "rad", p.I1),
                *bearing_dofs(2, p.m2),
                ("phi2", "rad", p.I2),
                ("phiL", "rad", p.load_inertia_kgm2),
            ),
            supports=(*bearing_supports(p, 1), shafts[0], *bearing_supports(p, 2), shafts[1]),
            mesh={**q, "y1": 1.0, "y2": -1.0},
            loads={"phim": p.torque_Nm, "phiL": -p.load_torque},
            rigid={"phi1": 1.0 / p.rb1, "phi2": 1.0 / p.rb2, "phim": 1.0 / p.rb1, "phiL": 1.0 / p.rb2},
            states=(
                *(position_state(s, "m") for s in ("x1", "y1", "x2", "y2")),
                position_state("phim", "rad"),
                position_state("phi1", "rad"),
                ("q", "m", q),
                position_state("phiL", "rad"),
            ),
            signals=(*pair_signals(p), *bearing_signals(), *shaft_signals(p), CONTACT_SIGNAL),
            drive="phim",
        )

"""The keys of the gear pair: ``[gear]``, ``[rack]``, ``[material]``, ``[operating]``
(declared with :func:`itvms.keys.key`; collected in :data:`itvms.config.KEYS`).
"""

from __future__ import annotations

from dataclasses import dataclass

from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, key

_A, _N, _L = TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED


@dataclass(frozen=True)
class GearConfig:
    """Gear pair (Table 1). Index 1 = pinion (driving gear), 2 = wheel (driven gear)."""

    z1: int = key(16, unit="1", lo=8, hi=400, table=_A, doc="teeth of the pinion (driving gear)")
    z2: int = key(24, unit="1", lo=8, hi=400, table=_A, doc="teeth of the wheel (driven gear)")
    module_mm: float = key(4.5, unit="mm", lo=0.1, hi=100.0, table=_A, doc="module")
    face_width_mm: float = key(20.0, unit="mm", lo=0.1, hi=2000.0, table=_A, doc="face width")
    pressure_angle_deg: float = key(
        20.0, unit="deg", lo=10.0, hi=35.0, table=_A, doc="pressure angle of the basic rack"
    )
    x1: float = key(0.0, unit="1", lo=-1.0, hi=1.5, table=_A, doc="profile shift coefficient of the pinion")
    x2: float = key(0.0, unit="1", lo=-1.0, hi=1.5, table=_A, doc="profile shift coefficient of the wheel")
    bore_radius_mm: float = key(
        10.0,
        unit="mm",
        lo=0.0,
        lo_open=True,
        table=_A,
        doc="hub bore radius of the pinion (fillet-foundation term, blank inertia; not in the paper)",
    )
    bore_radius2_mm: float = key(
        12.0, unit="mm", lo=0.0, lo_open=True, table=_A, doc="hub bore radius of the wheel (not in the paper)"
    )


@dataclass(frozen=True)
class RackConfig:
    """Basic rack of the generating cutter, in units of the module (ISO 53 profile A by default)."""

    addendum_coef: float = key(1.0, unit="1", lo=0.5, hi=1.5, table=_A, doc="gear addendum h_a* (modules)")
    dedendum_coef: float = key(
        1.25, unit="1", lo=0.8, hi=2.0, table=_A, doc="gear dedendum h_f* = cutter addendum (modules)"
    )
    tip_radius_coef: float = key(
        0.38, unit="1", lo=0.0, hi=0.6, table=_A, doc="cutter tip radius rho_f* (modules)"
    )


@dataclass(frozen=True)
class MaterialConfig:
    """Elastic constants, the same for both gears (Table 1)."""

    youngs_modulus_GPa: float = key(212.0, unit="GPa", lo=1.0, hi=2000.0, table=_A, doc="Young's modulus E")
    poisson_ratio: float = key(
        0.289, unit="1", lo=0.0, hi=0.5, hi_open=True, table=_A, doc="Poisson ratio nu"
    )
    density_kg_m3: float = key(
        7850.0,
        unit="kg_m3",
        lo=100.0,
        hi=30000.0,
        table=_A,
        doc="density (blank masses and inertias; recorded in the table's geometry)",
    )
    #: indentation hardness H of the tooth flanks: the fully plastic summit pressure and the yield
    #: inception of the summits (Kogut & Etsion 2002; H ~ 2.8 Y). Default: case-carburised gear steel
    #: at 60 HRC = 697 HV (ISO 18265 conversion) x 9.807 MPa = 6.84 GPa (not in the paper)
    hardness_GPa: float = key(
        6.84,
        unit="GPa",
        lo=0.0,
        hi=100.0,
        lo_open=True,
        table=_L,
        doc="flank hardness H of the elastic-plastic summits (model.asperity); 60 HRC = 6.84 GPa",
    )


@dataclass(frozen=True)
class OperatingConfig:
    """Operating point (Table 1)."""

    torque_Nm: float = key(
        100.0, unit="Nm", lo=0.0, hi=1e6, lo_open=True, table=_A, doc="input torque on the pinion"
    )
    speed_rpm: float = key(
        1200.0,
        unit="rpm",
        lo=0.0,
        hi=1e6,
        lo_open=True,
        table=_L,
        doc="pinion speed (the stiffness sees it through the EHL entrainment speed only)",
    )

"""Run configuration: the declared keys (frozen dataclasses), TOML loading and ``--set`` overrides.

Every key is declared once, in its section below, with :func:`itvms.keys.key`: default, unit, valid
range, meaning and whether it changes the stiffness table. Validation, the key table of
``docs/CONFIG.md``, the units of sweep columns, the FMU variables' units and ranges and the
stiffness cache key are derived from that declaration (:data:`KEYS`).

Keys carry their units in their names (``module_mm``, ``torque_Nm`` ...); the conversion to SI
happens in :mod:`itvms.assembly` and nowhere else. The defaults are the paper's Table 1 gear pair
(Zhou et al., Machines 2026, 14, 759) plus the documented choices for what the paper leaves out
(basic rack, bore radii, crack angle ...), see ``docs/MODEL.md``; ``configs/baseline.toml`` holds
the same values (a test compares them).
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

from itvms.errors import ConfigError
from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, Key, key, section_keys

__all__ = [
    "Config",
    "GearConfig",
    "RackConfig",
    "MaterialConfig",
    "OperatingConfig",
    "LubricantConfig",
    "SurfaceConfig",
    "CrackConfig",
    "EHLConfig",
    "ModelConfig",
    "TableConfig",
    "ModificationConfig",
    "DynamicsConfig",
    "SensorConfig",
    "SENSOR_SIGNALS",
    "KEYS",
    "CONTACT_MODES",
    "ASPERITY_MODEL_NAMES",
    "parse_speed_ramp",
    "load_config",
    "apply_dict",
    "apply_overrides",
    "config_to_dict",
    "validate_section",
    "table_config",
    "si_values",
]

_A, _N, _L = TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED

#: values of ``model.contact`` (itvms.contact.conjunction): the lubricated contact term of a tooth pair
CONTACT_MODES = ("paper", "series")
#: values of ``model.asperity`` (the registry itvms.contact.asperity_models.ASPERITY_MODELS): summit law
ASPERITY_MODEL_NAMES = ("gw", "kogut-etsion")
#: values of ``dynamics.model``, ``dynamics.method`` and ``dynamics.engine``: the registries of
#: :mod:`dynamics` hold the same names (tests/unit/test_keys.py checks that they agree)
DYNAMICS_MODELS = ("1dof", "6dof", "8dof")
DYNAMICS_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
DYNAMICS_ENGINES = ("auto", "dop853", "solve_ivp")
#: accelerations a sensor can measure (``sensor.signal``; ``"auto"``: ay1 for 6dof/8dof,
#: dte_acceleration for 1dof)
SENSOR_SIGNALS = ("auto", "ay1", "ax1", "ay2", "ax2", "dte_acceleration")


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


@dataclass(frozen=True)
class LubricantConfig:
    """Lubricant (Table 1 for eta0, p0, Z; the rest are documented defaults)."""

    eta0_Pas: float = key(
        0.05, unit="Pas", lo=0.0, hi=100.0, lo_open=True, table=_L, doc="ambient dynamic viscosity eta_0"
    )
    p0_Pa: float = key(
        1.96e8, unit="Pa", lo=0.0, lo_open=True, table=_L, doc="Roelands reference pressure p_0"
    )
    Z: float = key(0.68, unit="1", lo=0.1, hi=1.5, table=_L, doc="Roelands pressure-viscosity index Z")
    rho0_kg_m3: float = key(870.0, unit="kg_m3", lo=100.0, hi=3000.0, table=_L, doc="ambient density rho_0")
    B0_GPa: float = key(
        1.5,
        unit="GPa",
        lo=0.0,
        hi=100.0,
        lo_open=True,
        table=_L,
        doc="bulk modulus at ambient pressure B_0 (Tait)",
    )
    B0_prime: float = key(
        11.0,
        unit="1",
        lo=0.0,
        hi=50.0,
        lo_open=True,
        table=_L,
        doc="pressure derivative B_0' of the bulk modulus (Tait); the paper prints 1.1, "
        "only ~11 agrees with its own Dowson-Higginson density law (docs/model/deviations.md)",
    )


@dataclass(frozen=True)
class SurfaceConfig:
    """Weierstrass-Mandelbrot roughness (Table 1; the unit of G and the rest in docs/model/contact.md)."""

    D: float = key(
        2.8,
        unit="1",
        lo=2.0,
        hi=3.0,
        lo_open=True,
        hi_open=True,
        table=_L,
        doc="fractal dimension of the surface",
    )
    G: float = key(
        1e-4,
        unit="mm",
        lo=0.0,
        hi=1.0,
        lo_open=True,
        table=_L,
        stem_unit=False,
        doc="characteristic length scale G of the W-M function, read in mm (the unit of surface.L_mm)",
    )
    L_mm: float = key(1.0, unit="mm", lo=0.0, hi=100.0, lo_open=True, table=_L, doc="sample length L")
    seed: int = key(0, unit="1", lo=0, hi=2**63 - 1, table=_L, doc="seed of the random W-M phases")
    gamma: float = key(1.5, unit="1", lo=1.0, hi=5.0, lo_open=True, table=_L, doc="frequency density gamma")
    ridges: int = key(10, unit="1", lo=1, hi=200, table=_L, doc="number M of superposed ridges")


#: default crack start location by crack type, percent (paper section 3)
DEFAULT_CRACK_LOCATION_PCT = {"root": 25.0, "surface": 20.0, "none": 25.0}
#: values of ``crack.size``: the key that sets the crack size
CRACK_SIZE_KEYS = ("depth_pct", "depth_mm", "length_mm")
#: values of ``crack.depth_reference``: the thickness ``crack.depth_pct`` is a percentage of
CRACK_DEPTH_REFERENCES = ("half_thickness", "full_thickness")
#: values of ``crack.start``: where the crack starts
CRACK_STARTS = ("location", "base_circle")
#: largest crack.depth_pct per reference (the geometry refuses what leaves or cuts through the tooth)
CRACK_DEPTH_MAX_PCT = {"half_thickness": 200.0, "full_thickness": 100.0}


@dataclass(frozen=True)
class CrackConfig:
    """Crack on one tooth (paper sections 2.5 and 3).

    ``depth_pct``: penetration of the crack tip normal to the tooth centre line, in percent of the
    tooth half-thickness at the crack start (100 % = the tip reaches the centre line, more = past it;
    ``depth_reference = "full_thickness"``: of the whole thickness, 50 % = centre line).
    ``location_pct``: start point as a fraction of arc length along the fillet (root crack, 0 % = its
    junction C with the involute, 100 % = the root circle D) or along the involute (surface crack,
    0 % = involute start at the form circle, 100 % = tip). ``None`` (left out) selects the paper's
    default for the type (root 25 %, surface 20 %). ``angle_deg``: angle between the crack and the
    tooth centre line (90 deg = normal to it). ``size``, ``depth_reference``, ``depth_mm``,
    ``length_mm``, ``start``: the crack parametrisations of the literature (docs/model/geometry.md,
    "Crack parametrisations").
    """

    type: str = key("root", unit="", choices=("none", "root", "surface"), table=_A, doc="crack type")
    depth_pct: float = key(
        40.0,
        unit="pct",
        lo=0.0,
        hi=200.0,
        table=_A,
        doc="penetration normal to the tooth centre line, % of the crack.depth_reference thickness at the "
        "crack start (half-thickness: 100 = centre line, up to 200; full thickness: up to 100)",
    )
    angle_deg: float = key(
        45.0, unit="deg", lo=5.0, hi=90.0, table=_A, doc="angle between the crack and the tooth centre line"
    )
    location_pct: float | None = key(
        None,
        unit="pct",
        lo=0.0,
        hi=100.0,
        table=_A,
        doc="start point, % of the fillet (root) or involute (surface) arc length; left out = root 25, surface 20",
    )
    path: str = key("linear", unit="", choices=("linear", "parabolic"), table=_A, doc="crack path shape")
    gear: str = key(
        "pinion", unit="", choices=("pinion", "wheel"), table=_A, doc="gear that carries the crack"
    )
    tooth: int = key(
        0, unit="1", lo=0, hi=10_000, table=_A, doc="index of the cracked tooth (below the tooth count)"
    )
    # ---- crack parametrisations of the literature ---------------------------------------------
    size: str = key(
        "depth_pct",
        unit="",
        choices=CRACK_SIZE_KEYS,
        table=_A,
        doc="the key that sets the crack size: depth_pct (with depth_reference), depth_mm or length_mm",
    )
    depth_reference: str = key(
        "half_thickness",
        unit="",
        choices=CRACK_DEPTH_REFERENCES,
        table=_A,
        doc="what crack.depth_pct is a percentage of: the half-thickness y_E at the crack start or the "
        "full thickness 2 y_E",
    )
    depth_mm: float = key(
        0.0,
        unit="mm",
        lo=0.0,
        hi=100.0,
        table=_A,
        doc="crack depth as a length: penetration q sin(angle) normal to the centre line (crack.size = depth_mm)",
    )
    length_mm: float = key(
        0.0,
        unit="mm",
        lo=0.0,
        hi=200.0,
        table=_A,
        doc="crack length q along its path from the start point (crack.size = length_mm; Chaari et al. "
        "2009, Mohammed et al. 2013)",
    )
    start: str = key(
        "location",
        unit="",
        choices=CRACK_STARTS,
        table=_A,
        doc="crack start: location (crack.location_pct) or base_circle (root crack at the fillet point on "
        "the base circle, Tian 2004, Chaari et al. 2009)",
    )

    @property
    def location(self) -> float:
        """Crack start location as a fraction in [0, 1] (type default applied)."""
        pct = DEFAULT_CRACK_LOCATION_PCT[self.type] if self.location_pct is None else self.location_pct
        return pct / 100.0

    @property
    def size_value(self) -> float:
        """Value of the key that sets the crack size (``crack.size``), config units; 0 = no crack."""
        return float(getattr(self, self.size))

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        hi = CRACK_DEPTH_MAX_PCT[self.depth_reference]
        if self.depth_pct > hi:
            raise ConfigError(
                f"crack.depth_pct must be in [0.0, {hi!r}] (percent of the "
                f"{self.depth_reference.replace('_', '-')}, crack.depth_reference); got {self.depth_pct!r}"
            )
        for k in ("depth_mm", "length_mm"):
            if getattr(self, k) != 0.0 and self.size != k:
                raise ConfigError(
                    f"crack.{k} = {getattr(self, k)!r} is set but crack.size = {self.size!r} selects "
                    f"crack.{self.size}; set crack.size = {k!r} (or crack.{k} = 0)"
                )
        if self.start == "base_circle":
            if self.type == "surface":
                raise ConfigError(
                    "crack.start = 'base_circle' places a root crack; a surface crack starts on the involute "
                    "(crack.start = 'location'); got crack.type = 'surface'"
                )
            if self.location_pct is not None:
                raise ConfigError(
                    f"crack.location_pct = {self.location_pct!r} conflicts with crack.start = 'base_circle' "
                    "(the start point is the base-circle point); unset one of them"
                )


@dataclass(frozen=True)
class EHLConfig:
    """Line-contact EHL settings (Table 1): domain in Hertz half-widths, nodes, tolerance."""

    nodes: int = key(256, unit="1", lo=33, hi=16385, table=_L, doc="grid nodes of the Reynolds solution")
    x_in: float = key(
        -4.0, unit="1", lo=-50.0, hi=-1.0, table=_L, doc="inlet of the domain, Hertz half-widths"
    )
    x_out: float = key(
        1.5, unit="1", lo=1.0, hi=20.0, table=_L, doc="outlet of the domain, Hertz half-widths"
    )
    tolerance: float = key(1e-5, unit="1", lo=1e-14, hi=1e-1, table=_L, doc="relative tolerance of the solve")
    max_iter: int = key(200, unit="1", lo=1, hi=100_000, table=_L, doc="Newton iteration limit")


@dataclass(frozen=True)
class ModelConfig:
    """Which stiffness model: dry, lubricated, lubricated + rough; the contact term; the resolution."""

    lubrication: bool = key(True, unit="", table=_A, doc="oil film between the teeth (EHL)")
    roughness: bool = key(
        True, unit="", table=_A, doc="W-M rough surfaces (asperity stiffness); needs model.lubrication"
    )
    contact: str = key(
        "paper",
        unit="",
        choices=CONTACT_MODES,
        table=_A,
        doc='lubricated contact term: "paper" = k_r + k_o replaces the Hertz contact stiffness (Zhou et al. '
        '2026, section 2.3), "series" = Hertz compliance in series with k_r + k_o (docs/model/contact.md)',
    )
    asperity: str = key(
        "kogut-etsion",
        unit="",
        choices=ASPERITY_MODEL_NAMES,
        table=_L,
        doc='summit law of the rough contact: "kogut-etsion" (elastic-plastic, Kogut & Etsion 2002/2003) '
        'or "gw" (elastic, Greenwood & Williamson 1966)',
    )
    points_per_mesh: int = key(
        64, unit="1", lo=4, hi=100_000, table=_A, doc="points per mesh period along the angle axis"
    )

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        if self.roughness and not self.lubrication:
            # rough dry contact is not a case of the paper; keep the model matrix explicit
            raise ConfigError(
                "model.roughness = true needs model.lubrication = true (the asperity term is the mixed-EHL "
                "share of the lubricated contact); got model.lubrication = false"
            )


@dataclass(frozen=True)
class TableConfig:
    """The stiffness table: regularisation of its jumps and its load axis."""

    regularise_deg: float = key(
        0.5,
        unit="deg",
        lo=0.0,
        hi=10.0,
        table=_A,
        doc="C1 blend width at stiffness jumps, degrees of rotation of the cracked gear (0 = off)",
    )
    regularise_transitions: bool = key(
        False, unit="", table=_A, doc="also blend the single/double-contact transitions"
    )
    loads_N: tuple[float, ...] = key(
        (),
        unit="N",
        lo=0.0,
        lo_open=True,
        table=_A,
        doc="load axis (total normal mesh force values); empty = one curve at the operating torque",
    )


# ---- [modification]: tip relief (ISO 21771:2007; itvms.modification) --------------------------------
#: values of ``modification.kind``, ``modification.gear`` and ``modification.length_by`` (the key that
#: sets the length of the relief)
MODIFICATION_KINDS = ("none", "linear", "parabolic")
MODIFIED_GEARS = ("pinion", "wheel", "both")
MODIFICATION_LENGTH_KEYS = ("length_pct", "length_mm")


@dataclass(frozen=True)
class ModificationConfig:
    """Profile modification: linear or parabolic tip relief (ISO 21771:2007, :mod:`itvms.modification`).

    ``amount_um`` is the relief C_alpha_a at the tip; its length L_C_alpha_a is measured along the
    line of action from the tip contact point (= base radius x roll angle), set by ``length_pct`` (% of
    the path of contact g_alpha) or ``length_mm`` (``length_by``). ``kind = "none"`` (default) is the
    paper's unmodified pair.
    """

    kind: str = key(
        "none",
        unit="",
        choices=MODIFICATION_KINDS,
        table=_A,
        doc="tip relief shape along the line of action: none (paper), linear or parabolic (ISO 21771)",
    )
    gear: str = key("both", unit="", choices=MODIFIED_GEARS, table=_A, doc="gear(s) whose teeth are relieved")
    amount_um: float = key(
        0.0,
        unit="um",
        lo=0.0,
        hi=1000.0,
        table=_A,
        doc="tip relief C_alpha_a at the tip circle, normal to the flank",
    )
    length_by: str = key(
        "length_pct",
        unit="",
        choices=MODIFICATION_LENGTH_KEYS,
        table=_A,
        doc="the key that sets the relief length: length_pct or length_mm",
    )
    length_pct: float = key(
        20.0,
        unit="pct",
        lo=0.0,
        hi=100.0,
        lo_open=True,
        table=_A,
        doc="relief length L_C_alpha_a along the line of action, % of the path of contact g_alpha",
    )
    length_mm: float = key(
        1.0,
        unit="mm",
        lo=0.0,
        hi=1000.0,
        lo_open=True,
        table=_A,
        doc="relief length L_C_alpha_a along the line of action (= r_b x roll angle), mm",
    )


# ---- end [modification] --------------------------------------------------------------------------------


@dataclass(frozen=True)
class DynamicsConfig:
    """Lumped-parameter vibration model, its integration and its record (docs/model/dynamics.md)."""

    model: str = key("6dof", unit="", choices=DYNAMICS_MODELS, table=_N, doc="vibration model")
    method: str = key(
        "DOP853", unit="", choices=DYNAMICS_METHODS, table=_N, doc="Runge-Kutta / implicit method"
    )
    engine: str = key(
        "auto",
        unit="",
        choices=DYNAMICS_ENGINES,
        table=_N,
        doc='integration engine: "auto" = compiled DOP853 for method DOP853, else solve_ivp',
    )
    rtol: float = key(
        1e-6, unit="1", lo=1e-13, hi=1e-1, table=_N, doc="relative tolerance of the integration"
    )
    atol: float = key(
        1e-12,
        unit="1",
        lo=0.0,
        hi=1.0,
        lo_open=True,
        table=_N,
        doc="absolute tolerance (SI units of each state)",
    )
    duration_s: float = key(
        0.25, unit="s", lo=0.0, hi=1e4, lo_open=True, table=_N, doc="recorded duration after the warm-up"
    )
    rate_hz: float = key(51200.0, unit="hz", lo=1.0, hi=1e8, table=_N, doc="output sampling rate")
    warmup_revs: float = key(
        3.0,
        unit="1",
        lo=0.0,
        hi=1e4,
        table=_N,
        doc="revolutions of the cracked gear integrated before the record",
    )
    max_nfev: int = key(
        50_000_000,
        unit="1",
        lo=1000,
        hi=10**12,
        table=_N,
        doc="budget of right-hand-side evaluations of one simulation: refused up front when the estimate "
        "exceeds it, stopped when the integration does (raise it for long records)",
    )
    mesh_damping_ratio: float = key(0.07, unit="1", lo=0.0, hi=1.0, table=_N, doc="mesh damping ratio zeta_m")
    bearing_stiffness_N_m: float = key(
        6.6e8,
        unit="N_m",
        lo=0.0,
        lo_open=True,
        table=_N,
        doc="radial stiffness k_b of each bearing (x and y)",
    )
    bearing_damping_N_s_m: float = key(
        1.8e3, unit="N_s_m", lo=0.0, table=_N, doc="radial damping c_b of each bearing (x and y)"
    )
    backlash_um: float = key(
        0.0,
        unit="um",
        lo=0.0,
        hi=1e4,
        table=_N,
        doc="total backlash B along the line of action (0 = linear mesh)",
    )
    shooting: bool = key(
        False, unit="", table=_N, doc="Newton shooting for the periodic steady state over one revolution"
    )
    ste_amplitude_um: float = key(
        0.0,
        unit="um",
        lo=0.0,
        hi=1e3,
        table=_N,
        doc="amplitude e_a of the static-transmission-error excitation e_a sin(z_a theta_a)",
    )
    motor_inertia_kgm2: float = key(
        0.05,
        unit="kgm2",
        lo=0.0,
        hi=1e4,
        lo_open=True,
        table=_N,
        doc="driving-motor rotor inertia I_m (8dof; ~15 kW induction motor)",
    )
    load_inertia_kgm2: float = key(
        0.10, unit="kgm2", lo=0.0, hi=1e4, lo_open=True, table=_N, doc="load / brake inertia I_L (8dof)"
    )
    shaft_stiffness1_Nm_rad: float = key(
        0.0,
        unit="Nm_rad",
        lo=0.0,
        hi=1e12,
        table=_N,
        doc="torsional stiffness k_s1 of the motor-pinion shaft (8dof); 0 = G pi d^4/(32 L), d = 2 bore radius",
    )
    shaft_stiffness2_Nm_rad: float = key(
        0.0,
        unit="Nm_rad",
        lo=0.0,
        hi=1e12,
        table=_N,
        doc="torsional stiffness k_s2 of the wheel-load shaft (8dof); 0 = derived as for k_s1",
    )
    shaft_length_mm: float = key(
        100.0, unit="mm", lo=1.0, hi=1e5, table=_N, doc="shaft length L of the derived shaft stiffnesses"
    )
    shaft_damping_ratio: float = key(
        0.02, unit="1", lo=0.0, hi=1.0, table=_N, doc="shaft damping ratio zeta_s (8dof)"
    )
    ramp_end_rpm: float = key(
        0.0,
        unit="rpm",
        lo=0.0,
        hi=1e6,
        table=_N,
        doc="run-up: pinion speed at the end of the record, rising linearly from operating.speed_rpm "
        "(0 = constant speed)",
    )

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        if self.engine == "dop853" and self.method != "DOP853":
            raise ConfigError(
                f"dynamics.engine = 'dop853' integrates with dynamics.method = 'DOP853' only; got method "
                f"{self.method!r} (use engine 'solve_ivp' or 'auto')"
            )


def parse_speed_ramp(text: Any, name: str = "ramp") -> tuple[float, float]:
    """``"RPM0:RPM1"`` -> ``(rpm0, rpm1)``: start and end pinion speeds of a run-up, rpm, each in (0, 1e6].

    ``name`` is the option named in the :class:`~itvms.errors.ConfigError` (e.g. ``"--ramp"``).
    """
    parts = text.split(":") if isinstance(text, str) else []
    try:
        if len(parts) != 2:
            raise ValueError
        rpm = (float(parts[0]), float(parts[1]))
    except ValueError:
        raise ConfigError(
            f"{name} must be RPM0:RPM1 (two pinion speeds in rpm, e.g. 600:3000); got {text!r}"
        ) from None
    for which, v in zip(("RPM0", "RPM1"), rpm, strict=True):
        if not (math.isfinite(v) and 0.0 < v <= 1e6):
            raise ConfigError(f"{name} {which} must be a pinion speed in (0, 1e6] rpm; got {v!r} in {text!r}")
    return rpm


@dataclass(frozen=True)
class SensorConfig:
    """What an accelerometer and a DAQ record: the measurement chain (``docs/model/dynamics.md``
    section 13; SI values by :func:`si_values`, consumer :class:`dynamics.acquisition.SensorChain`)."""

    signal: str = key(
        "auto",
        unit="",
        choices=SENSOR_SIGNALS,
        table=_N,
        doc="measured acceleration (auto: ay1 for 6dof/8dof, dte_acceleration for 1dof)",
    )
    oversample: int = key(
        8, unit="1", lo=2, hi=64, table=_N, doc="internal (simulated) rate / DAQ rate dynamics.rate_hz"
    )
    antialias_passband_ratio: float = key(
        0.4,
        unit="1",
        lo=0.0,
        hi=0.5,
        lo_open=True,
        hi_open=True,
        table=_N,
        doc="anti-alias pass-band edge / DAQ rate",
    )
    antialias_stopband_ratio: float = key(
        0.5,
        unit="1",
        lo=0.0,
        hi=0.5,
        lo_open=True,
        table=_N,
        doc="anti-alias stop-band edge / DAQ rate (> passband; 0.5 = the first folding frequency)",
    )
    antialias_attenuation_dB: float = key(
        100.0, unit="dB", lo=80.0, hi=200.0, table=_N, doc="anti-alias stop-band attenuation"
    )
    noise_floor_m_s2_rtHz: float = key(
        4.9e-5,
        unit="m_s2_rtHz",
        lo=0.0,
        hi=1e3,
        table=_N,
        doc="accelerometer noise density, one-sided, flat (10 mV/g ICP accelerometer: 4.9e-5)",
    )
    machine_velocity_mm_s: float = key(
        0.71,
        unit="mm_s",
        lo=0.0,
        hi=1e4,
        table=_N,
        doc="rest of the machine: broadband velocity RMS over 10-1000 Hz (ISO 10816-1 class I A/B: 0.71)",
    )
    snr_dB: float | None = key(
        None,
        unit="dB",
        lo=-40.0,
        hi=200.0,
        table=_N,
        doc="background as white noise at this SNR instead of the two densities (unset = densities)",
    )
    range_m_s2: float = key(
        0.0,
        unit="m_s2",
        lo=0.0,
        hi=1e9,
        table=_N,
        doc="ADC (and sensor) range +-; 0 = auto (1-2-5 series in g above 1.25 x peak)",
    )
    adc_bits: int = key(24, unit="1", lo=8, hi=32, table=_N, doc="ADC resolution, bits")
    path: str = key(
        "none",
        unit="",
        choices=("none", "sdof"),
        table=_N,
        doc="transmission path bearing -> housing sensor (sdof: single-DOF transmissibility)",
    )
    path_frequency_hz: float = key(
        3000.0,
        unit="hz",
        lo=0.0,
        hi=1e6,
        lo_open=True,
        table=_N,
        doc="natural frequency of the sdof path",
    )
    path_damping_ratio: float = key(
        0.05, unit="1", lo=0.0, hi=1.0, lo_open=True, table=_N, doc="damping ratio of the sdof path"
    )
    seed: int = key(0, unit="1", lo=0, hi=2**63 - 1, table=_N, doc="base seed of the background realisation")

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        if self.antialias_stopband_ratio <= self.antialias_passband_ratio:
            raise ConfigError(
                "sensor.antialias_stopband_ratio must be > sensor.antialias_passband_ratio "
                f"({self.antialias_passband_ratio!r}); got {self.antialias_stopband_ratio!r}"
            )


@dataclass(frozen=True)
class Config:
    """The whole run configuration. Build with :func:`load_config`; all values validated."""

    gear: GearConfig = field(default_factory=GearConfig)
    rack: RackConfig = field(default_factory=RackConfig)
    material: MaterialConfig = field(default_factory=MaterialConfig)
    operating: OperatingConfig = field(default_factory=OperatingConfig)
    lubricant: LubricantConfig = field(default_factory=LubricantConfig)
    surface: SurfaceConfig = field(default_factory=SurfaceConfig)
    crack: CrackConfig = field(default_factory=CrackConfig)
    ehl: EHLConfig = field(default_factory=EHLConfig)
    model: ModelConfig = field(default_factory=ModelConfig)
    table: TableConfig = field(default_factory=TableConfig)
    modification: ModificationConfig = field(default_factory=ModificationConfig)
    dynamics: DynamicsConfig = field(default_factory=DynamicsConfig)
    sensor: SensorConfig = field(default_factory=SensorConfig)

    def validate(self) -> Config:
        """Check every key against its declaration and the cross-key rules; return ``self``."""
        for f in fields(self):
            validate_section(f.name, getattr(self, f.name))
        if self.dynamics.model == "1dof" and self.sensor.signal not in ("auto", "dte_acceleration"):
            raise ConfigError(
                f"sensor.signal {self.sensor.signal!r} needs dynamics.model 6dof or 8dof; the 1dof model "
                "has dte_acceleration (or 'auto')"
            )
        z = self.gear.z1 if self.crack.gear == "pinion" else self.gear.z2
        if self.crack.type != "none" and not 0 <= self.crack.tooth < z:
            key = "gear.z1" if self.crack.gear == "pinion" else "gear.z2"
            raise ConfigError(
                f"crack.tooth must be in [0, {z - 1}] (the {self.crack.gear} has {key} = {z} teeth); "
                f"got {self.crack.tooth!r}"
            )
        return self

    def with_(self, **sections: Mapping[str, Any]) -> Config:
        """Return a copy with some keys replaced, e.g. ``cfg.with_(crack={"type": "none"})``."""
        return apply_dict(self, sections)


def _declared() -> dict[str, Key]:
    out: dict[str, Key] = {}
    for f in fields(Config):
        for k in section_keys(f.name, f.default_factory):  # type: ignore[arg-type]
            out[k.name] = k
    return out


#: every configuration key by name (``"section.field"``), in declaration order: the single source of
#: units, ranges, meanings and table relevance
KEYS: dict[str, Key] = _declared()


def validate_section(name: str, section: Any) -> None:
    """Check the values of one section (``name``: its ``[section]``) against :data:`KEYS`, then its
    ``cross_check`` (the rules between keys of the section), raising :class:`ConfigError`."""
    for f in fields(section):
        KEYS[f"{name}.{f.name}"].check(getattr(section, f.name))
    cross = getattr(section, "cross_check", None)
    if cross is not None:
        cross()


# ---------------------------------------------------------------------------------------------
# loading and overrides


def _coerce(k: Key, value: Any) -> Any:
    """Coerce a TOML or string value to the declared type of ``k``, or raise naming the key."""
    key, tp = k.name, k.type
    if isinstance(value, str) and tp != "str":
        value = _parse_scalar(value)
    if tp == "bool":
        if isinstance(value, bool):
            return value
        raise ConfigError(f"{key} must be a boolean (true/false); got {value!r}")
    if tp == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return int(value)
            raise ConfigError(f"{key} must be an integer; got {value!r}")
        return value
    if tp in ("float", "float?"):
        if value is None and tp == "float?":
            return None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ConfigError(f"{key} must be a number; got {value!r}")
        return float(value)
    if tp == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{key} must be a string; got {value!r}")
        return value
    if isinstance(value, int | float) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, list | tuple) or any(
        isinstance(v, bool) or not isinstance(v, int | float) for v in value
    ):
        raise ConfigError(f"{key} must be a list of numbers; got {value!r}")
    return tuple(float(v) for v in value)


def _parse_scalar(text: str) -> Any:
    """Parse the value part of ``--set key=value`` as TOML (bare words become strings)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        if "," in text:
            return [_parse_scalar(t.strip()) for t in text.split(",") if t.strip()]
        return text


def apply_dict(cfg: Config, data: Mapping[str, Any], *, source: str = "") -> Config:
    """Return ``cfg`` with the nested mapping ``{section: {key: value}}`` applied and validated."""
    where = f" (in {source})" if source else ""
    sections = {f.name: f for f in fields(Config)}
    new_sections: dict[str, Any] = {}
    for sname, sdata in data.items():
        if sname not in sections:
            raise ConfigError(f"unknown config section {sname!r}{where}; known: {', '.join(sections)}")
        if not isinstance(sdata, Mapping):
            raise ConfigError(f"config section {sname!r} must be a table{where}; got {sdata!r}")
        current = new_sections.get(sname, getattr(cfg, sname))
        kfields = [f.name for f in fields(current)]
        changes = {}
        for k, v in sdata.items():
            key = f"{sname}.{k}"
            if key not in KEYS:
                raise ConfigError(
                    f"unknown config key {key!r}{where}; known in [{sname}]: {', '.join(kfields)}"
                )
            changes[k] = _coerce(KEYS[key], v)
        new_sections[sname] = replace(current, **changes)
    return replace(cfg, **new_sections).validate()


def apply_overrides(cfg: Config, overrides: Iterable[str]) -> Config:
    """Apply ``section.key=value`` strings (the CLI's ``--set``)."""
    data: dict[str, dict[str, Any]] = {}
    for item in overrides:
        if "=" not in item:
            raise ConfigError(f"--set expects section.key=value; got {item!r}")
        key, _, value = item.partition("=")
        key = key.strip()
        if key.count(".") != 1:
            raise ConfigError(f"--set key must be section.key; got {key!r}")
        sname, k = key.split(".")
        data.setdefault(sname, {})[k] = value.strip()
    return apply_dict(cfg, data, source="--set")


def load_config(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Config:
    """Load the baseline defaults, then a TOML file (if given), then ``--set`` overrides."""
    cfg = Config()
    if path is not None:
        p = Path(path)
        if p.is_dir():
            raise ConfigError(f"--config expects a TOML file; got {str(p)!r}, which is a directory")
        try:
            data = tomllib.loads(p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError(f"config file not found: {p}") from None
        except UnicodeDecodeError as exc:
            raise ConfigError(
                f"--config expects a UTF-8 TOML file; {p} is not UTF-8 (byte {exc.start}: {exc.reason})"
            ) from None
        except OSError as exc:
            raise ConfigError(f"--config: cannot read {p}: {exc.strerror or exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"config file {p} is not valid TOML: {exc}") from None
        cfg = apply_dict(cfg, data, source=str(p))
    return apply_overrides(cfg, overrides).validate()


def config_to_dict(cfg: Config) -> dict[str, dict[str, Any]]:
    """Plain nested dict (JSON/TOML friendly; ``None`` values dropped)."""
    out = {}
    for f in fields(cfg):
        sec = dataclasses.asdict(getattr(cfg, f.name))
        out[f.name] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sec.items() if v is not None}
    return out


def si_values(cfg: Config, section: str) -> MappingProxyType:
    """The values of one section in SI, by SI name (:attr:`itvms.keys.Key.si_name`): a read-only
    mapping, e.g. ``si_values(cfg, "dynamics")["backlash_m"]``."""
    sec = getattr(cfg, section)
    out = {}
    for f in fields(sec):
        k = KEYS[f"{section}.{f.name}"]
        out[k.si_name] = k.to_si(getattr(sec, f.name))
    return MappingProxyType(out)


def table_config(cfg: Config) -> Config:
    """``cfg`` with every key that does not change the stiffness table set to its default.

    Derived from the declaration (:attr:`itvms.keys.Key.table` of :data:`KEYS`): keys marked
    ``never`` are reset; keys marked ``lubricated`` (they enter the oil film: the speed through the
    entrainment speed, ``[lubricant]``, ``[ehl]``, ``[surface]``) are reset when
    ``model.lubrication = false``. A crack of type ``none`` or of size 0 (``crack.size``) is the healthy tooth
    (``itvms.crack.build_crack`` returns None), so only its gear and tooth index remain. A modification
    of kind ``none`` or amount 0 is the unmodified tooth (all ``[modification]`` keys reset). Two
    configurations with the same :func:`table_config` build the same table.
    """
    reset = {TABLE_NEVER} | (set() if cfg.model.lubrication else {TABLE_LUBRICATED})
    changes: dict[str, Any] = {}
    for f in fields(cfg):
        section = getattr(cfg, f.name)
        defaults = type(section)()
        keep = {
            g.name: getattr(defaults, g.name)
            for g in fields(section)
            if KEYS[f"{f.name}.{g.name}"].table in reset
        }
        if keep:
            changes[f.name] = replace(section, **keep)
    out = replace(cfg, **changes)
    if cfg.crack.type == "none" or cfg.crack.size_value == 0.0:
        out = replace(out, crack=CrackConfig(type="none", gear=cfg.crack.gear, tooth=cfg.crack.tooth))
    if cfg.modification.kind == "none" or cfg.modification.amount_um == 0.0:
        out = replace(out, modification=ModificationConfig())
    return out

"""The keys the stiffness model reads: the gear pair (``[gear]``, ``[rack]``, ``[material]``,
``[operating]``), the contact (``[lubricant]``, ``[surface]``, ``[ehl]``, ``[model]``, ``[table]``) and
the crack (``[crack]``) and the profile modification (``[modification]``), each declared once with :func:`itvms.keys.key` (collected in
:data:`itvms.config.KEYS`; the vibration run's keys are in :mod:`itvms.config.dynamics_keys`).
"""

from __future__ import annotations

from dataclasses import dataclass

from itvms.errors import ConfigError
from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, key

_A, _N, _L = TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED


@dataclass(frozen=True)
class GearConfig:
    """Gear pair (Table 1). Index 1 = pinion (driving gear), 2 = wheel (driven gear)."""

    z1: int = key(16, unit="1", within="[8, 400]", table=_A, doc="teeth of the pinion (driving gear)")
    z2: int = key(24, unit="1", within="[8, 400]", table=_A, doc="teeth of the wheel (driven gear)")
    module_mm: float = key(4.5, unit="mm", within="[0.1, 100.0]", table=_A, doc="module")
    face_width_mm: float = key(20.0, unit="mm", within="[0.1, 2000.0]", table=_A, doc="face width")
    pressure_angle_deg: float = key(
        20.0, unit="deg", within="[10.0, 35.0]", table=_A, doc="pressure angle of the basic rack"
    )
    x1: float = key(
        0.0, unit="1", within="[-1.0, 1.5]", table=_A, doc="profile shift coefficient of the pinion"
    )
    x2: float = key(
        0.0, unit="1", within="[-1.0, 1.5]", table=_A, doc="profile shift coefficient of the wheel"
    )
    bore_radius_mm: float = key(
        10.0,
        unit="mm",
        within="(0.0, inf)",
        table=_A,
        doc="hub bore radius of the pinion (fillet-foundation term, blank inertia; not in the paper)",
    )
    bore_radius2_mm: float = key(
        12.0, unit="mm", within="(0.0, inf)", table=_A, doc="hub bore radius of the wheel (not in the paper)"
    )


@dataclass(frozen=True)
class RackConfig:
    """Basic rack of the generating cutter, in units of the module (ISO 53 profile A by default)."""

    addendum_coef: float = key(
        1.0, unit="1", within="[0.5, 1.5]", table=_A, doc="gear addendum h_a* (modules)"
    )
    dedendum_coef: float = key(
        1.25, unit="1", within="[0.8, 2.0]", table=_A, doc="gear dedendum h_f* = cutter addendum (modules)"
    )
    tip_radius_coef: float = key(
        0.38, unit="1", within="[0.0, 0.6]", table=_A, doc="cutter tip radius rho_f* (modules)"
    )


@dataclass(frozen=True)
class MaterialConfig:
    """Elastic constants, the same for both gears (Table 1)."""

    youngs_modulus_GPa: float = key(
        212.0, unit="GPa", within="[1.0, 2000.0]", table=_A, doc="Young's modulus E"
    )
    poisson_ratio: float = key(0.289, unit="1", within="[0.0, 0.5)", table=_A, doc="Poisson ratio nu")
    density_kg_m3: float = key(
        7850.0,
        unit="kg_m3",
        within="[100.0, 30000.0]",
        table=_A,
        doc="density (blank masses and inertias; recorded in the table's geometry)",
    )
    #: indentation hardness H of the tooth flanks: the fully plastic summit pressure and the yield
    #: inception of the summits (Kogut & Etsion 2002; H ~ 2.8 Y). Default: case-carburised gear steel
    #: at 60 HRC = 697 HV (ISO 18265 conversion) x 9.807 MPa = 6.84 GPa (not in the paper)
    hardness_GPa: float = key(
        6.84,
        unit="GPa",
        within="(0.0, 100.0]",
        table=_L,
        doc="flank hardness H of the elastic-plastic summits (model.asperity); 60 HRC = 6.84 GPa",
    )


@dataclass(frozen=True)
class OperatingConfig:
    """Operating point (Table 1)."""

    torque_Nm: float = key(100.0, unit="Nm", within="(0.0, 1e6]", table=_A, doc="input torque on the pinion")
    speed_rpm: float = key(
        1200.0,
        unit="rpm",
        within="(0.0, 1e6]",
        table=_L,
        doc="pinion speed (the stiffness sees it through the EHL entrainment speed only)",
    )


#: values of ``model.contact`` (itvms.contact.conjunction): the lubricated contact term of a tooth pair
CONTACT_MODES = ("paper", "series")
#: values of ``model.asperity`` (the registry itvms.contact.asperity_models.ASPERITY_MODELS): summit law
ASPERITY_MODEL_NAMES = ("gw", "kogut-etsion")


@dataclass(frozen=True)
class LubricantConfig:
    """Lubricant (Table 1 for eta0, p0, Z; the rest are documented defaults)."""

    eta0_Pas: float = key(
        0.05, unit="Pas", within="(0.0, 100.0]", table=_L, doc="ambient dynamic viscosity eta_0"
    )
    p0_Pa: float = key(
        1.96e8, unit="Pa", within="(0.0, inf)", table=_L, doc="Roelands reference pressure p_0"
    )
    Z: float = key(0.68, unit="1", within="[0.1, 1.5]", table=_L, doc="Roelands pressure-viscosity index Z")
    rho0_kg_m3: float = key(
        870.0, unit="kg_m3", within="[100.0, 3000.0]", table=_L, doc="ambient density rho_0"
    )
    B0_GPa: float = key(
        1.5, unit="GPa", within="(0.0, 100.0]", table=_L, doc="bulk modulus at ambient pressure B_0 (Tait)"
    )
    B0_prime: float = key(
        11.0,
        unit="1",
        within="(0.0, 50.0]",
        table=_L,
        doc="pressure derivative B_0' of the bulk modulus (Tait); the paper prints 1.1, "
        "only ~11 agrees with its own Dowson-Higginson density law (docs/model/deviations.md)",
    )


@dataclass(frozen=True)
class SurfaceConfig:
    """Weierstrass-Mandelbrot roughness (Table 1; the unit of G and the rest in docs/model/contact.md)."""

    D: float = key(2.8, unit="1", within="(2.0, 3.0)", table=_L, doc="fractal dimension of the surface")
    G: float = key(
        1e-4,
        unit="mm",
        within="(0.0, 1.0]",
        table=_L,
        stem_unit=False,
        doc="characteristic length scale G of the W-M function, read in mm (the unit of surface.L_mm)",
    )
    L_mm: float = key(1.0, unit="mm", within="(0.0, 100.0]", table=_L, doc="sample length L")
    seed: int = key(0, unit="1", within=f"[0, {2**63 - 1}]", table=_L, doc="seed of the random W-M phases")
    gamma: float = key(1.5, unit="1", within="(1.0, 5.0]", table=_L, doc="frequency density gamma")
    ridges: int = key(10, unit="1", within="[1, 200]", table=_L, doc="number M of superposed ridges")


@dataclass(frozen=True)
class EHLConfig:
    """Line-contact EHL settings (Table 1): domain in Hertz half-widths, nodes, tolerance."""

    nodes: int = key(256, unit="1", within="[33, 16385]", table=_L, doc="grid nodes of the Reynolds solution")
    x_in: float = key(
        -4.0, unit="1", within="[-50.0, -1.0]", table=_L, doc="inlet of the domain, Hertz half-widths"
    )
    x_out: float = key(
        1.5, unit="1", within="[1.0, 20.0]", table=_L, doc="outlet of the domain, Hertz half-widths"
    )
    tolerance: float = key(
        1e-5, unit="1", within="[1e-14, 1e-1]", table=_L, doc="relative tolerance of the solve"
    )
    max_iter: int = key(200, unit="1", within="[1, 100_000]", table=_L, doc="Newton iteration limit")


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
        64, unit="1", within="[4, 100_000]", table=_A, doc="points per mesh period along the angle axis"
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
        within="[0.0, 10.0]",
        table=_A,
        doc="C1 blend width at stiffness jumps, degrees of rotation of the cracked gear (0 = off)",
    )
    regularise_transitions: bool = key(
        False, unit="", table=_A, doc="also blend the single/double-contact transitions"
    )
    loads_N: tuple[float, ...] = key(
        (),
        unit="N",
        within="(0.0, inf)",
        table=_A,
        doc="load axis (total normal mesh force values); empty = one curve at the operating torque",
    )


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
        within="[0.0, 200.0]",
        table=_A,
        doc="penetration normal to the tooth centre line, % of the crack.depth_reference thickness at the "
        "crack start (half-thickness: 100 = centre line, up to 200; full thickness: up to 100)",
    )
    angle_deg: float = key(
        45.0,
        unit="deg",
        within="[5.0, 90.0]",
        table=_A,
        doc="angle between the crack and the tooth centre line",
    )
    location_pct: float | None = key(
        None,
        unit="pct",
        within="[0.0, 100.0]",
        table=_A,
        doc="start point, % of the fillet (root) or involute (surface) arc length; left out = root 25, surface 20",
    )
    path: str = key("linear", unit="", choices=("linear", "parabolic"), table=_A, doc="crack path shape")
    gear: str = key(
        "pinion", unit="", choices=("pinion", "wheel"), table=_A, doc="gear that carries the crack"
    )
    tooth: int = key(
        0, unit="1", within="[0, 10_000]", table=_A, doc="index of the cracked tooth (below the tooth count)"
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
        within="[0.0, 100.0]",
        table=_A,
        doc="crack depth as a length: penetration q sin(angle) normal to the centre line (crack.size = depth_mm)",
    )
    length_mm: float = key(
        0.0,
        unit="mm",
        within="[0.0, 200.0]",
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
        within="[0.0, 1000.0]",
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
        within="(0.0, 100.0]",
        table=_A,
        doc="relief length L_C_alpha_a along the line of action, % of the path of contact g_alpha",
    )
    length_mm: float = key(
        1.0,
        unit="mm",
        within="(0.0, 1000.0]",
        table=_A,
        doc="relief length L_C_alpha_a along the line of action (= r_b x roll angle), mm",
    )

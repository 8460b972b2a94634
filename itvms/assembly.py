"""The one assembly step: a run :class:`~itvms.config.Config` to SI parameter objects.

This module is the only place that reads configuration keys and converts their units (``_mm`` -> m,
``_GPa`` -> Pa, ``_um`` -> m, ``_rpm`` -> rad/s, ``_deg`` -> rad, ``_pct`` -> fraction). Everything
downstream (geometry, tooth compliance, crack, contact, EHL, tables, dynamics) takes the frozen SI
dataclasses below, never the config.

>>> from itvms.config import Config
>>> from itvms.assembly import assemble
>>> a = assemble(Config())
>>> a.material.E, a.operating.torque
(212000000000.0, 100.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from itvms.config import Config, config_to_dict, si_values
from itvms.geometry import GearPair, build_pair
from itvms.modification import TipRelief

__all__ = [
    "GearInputs",
    "Material",
    "Lubricant",
    "OperatingPoint",
    "SurfaceSpec",
    "CrackSpec",
    "EHLSettings",
    "ModelFlags",
    "TableSettings",
    "Assembly",
    "assemble",
    "G_CONFIG_UNIT_M",
]

#: unit of the configuration's W-M scale ``surface.G`` (the unit of ``surface.L_mm``): see
#: docs/model/contact.md, "W-M surface"
G_CONFIG_UNIT_M = 1e-3


@dataclass(frozen=True)
class GearInputs:
    """Gear-pair inputs (SI): teeth, module m, face width m, pressure angle rad, profile shifts,
    bore radii m and the basic-rack coefficients (units of the module)."""

    z1: int
    z2: int
    module: float
    face_width: float
    pressure_angle: float
    x1: float
    x2: float
    bore_radius1: float
    bore_radius2: float
    ha: float
    hf: float
    rho_f: float

    def pair(self) -> GearPair:
        """The validated :class:`~itvms.geometry.GearPair`."""
        return build_pair(
            z1=self.z1,
            z2=self.z2,
            module=self.module,
            pressure_angle=self.pressure_angle,
            face_width=self.face_width,
            x1=self.x1,
            x2=self.x2,
            bore_radius1=self.bore_radius1,
            bore_radius2=self.bore_radius2,
            ha=self.ha,
            hf=self.hf,
            rho_f=self.rho_f,
        )


@dataclass(frozen=True)
class Material:
    """Elastic constants of both gears: Young's modulus ``E`` Pa, Poisson ratio ``nu``, density ``rho``
    kg/m^3, flank ``hardness`` Pa (``material.hardness_GPa``)."""

    E: float
    nu: float
    rho: float
    hardness: float


@dataclass(frozen=True)
class Lubricant:
    """Lubricant: ``eta0`` Pa s, Roelands ``p0`` Pa and ``Z``, density ``rho0`` kg/m^3, bulk modulus
    ``B0`` Pa and its pressure derivative ``B0_prime``. Its pressure laws (Roelands viscosity,
    Dowson-Higginson density) are :func:`itvms.contact.ehl.lubricant_laws` of it."""

    eta0: float
    p0: float
    Z: float
    rho0: float
    B0: float
    B0_prime: float


@dataclass(frozen=True)
class OperatingPoint:
    """Input torque on the pinion ``torque`` N m and pinion speed ``omega1`` rad/s."""

    torque: float
    omega1: float


@dataclass(frozen=True)
class SurfaceSpec:
    """W-M roughness: fractal dimension ``D``, scale ``G`` m, sample length ``L`` m, ``seed``,
    frequency ratio ``gamma``, ``ridges``."""

    D: float
    G: float
    L: float
    seed: int
    gamma: float
    ridges: int


@dataclass(frozen=True)
class CrackSpec:
    """Crack: ``type`` ('none', 'root', 'surface'), ``depth`` (fraction of the ``depth_reference``
    thickness), ``angle`` rad, ``location`` (fraction), ``path``, ``gear``, ``tooth``; the size key
    ``size`` ('depth_pct', 'depth_mm', 'length_mm') with ``depth_length`` (penetration, m) and
    ``length`` (crack length q, m); ``start`` ('location' or 'base_circle')."""

    type: str
    depth: float
    angle: float
    location: float
    path: str
    gear: str
    tooth: int
    size: str
    depth_reference: str
    depth_length: float
    length: float
    start: str


@dataclass(frozen=True)
class EHLSettings:
    """Line-contact EHL grid: ``nodes``, domain ``x_in``/``x_out`` (Hertz half-widths), ``tolerance``, ``max_iter``."""

    nodes: int
    x_in: float
    x_out: float
    tolerance: float
    max_iter: int


@dataclass(frozen=True)
class ModelFlags:
    """``lubrication``, ``roughness``, the lubricated ``contact`` mode (``"paper"`` or ``"series"``),
    the summit law ``asperity`` (docs/model/contact.md) and the curve resolution ``points_per_mesh``."""

    lubrication: bool
    roughness: bool
    points_per_mesh: int
    contact: str
    asperity: str

    @property
    def label(self) -> str:
        """'dry', 'lubricated' or 'lubricated+rough'."""
        if not self.lubrication:
            return "dry"
        return "lubricated+rough" if self.roughness else "lubricated"

    @property
    def description(self) -> str:
        """:attr:`label` with the contact mode and, when rough, the summit law, e.g.
        ``"lubricated+rough, contact paper (k_r + k_o), summits kogut-etsion"`` (``"dry"`` when dry)."""
        if not self.lubrication:
            return "dry"
        term = "k_r + k_o" if self.contact == "paper" else "1/k_H + 1/(k_r + k_o)"
        out = f"{self.label}, contact {self.contact} ({term})"
        return f"{out}, summits {self.asperity}" if self.roughness else out


@dataclass(frozen=True)
class TableSettings:
    """C1 blend width ``regularise_deg`` (deg of rotation of the cracked gear: the unit the table file
    records, :func:`itvms.table.make_table`), ``regularise_transitions``, load axis ``loads`` N."""

    regularise_deg: float
    regularise_transitions: bool
    loads: tuple[float, ...]


@dataclass(frozen=True)
class Assembly:
    """All SI inputs of one run, built by :func:`assemble`.

    ``dynamics`` holds the SI values of the ``[dynamics]`` keys by SI name (read-only mapping;
    :func:`dynamics.params.parameters_from_table` and :meth:`dynamics.run.RunSettings.of` build the
    dynamics' settings types from it). ``record`` is the configuration as a plain dict (config units)
    and ``operating_record`` the operating point in the table-metadata units (``torque_Nm``,
    ``speed_rpm``): both are copied into files (table metadata, logs), never computed with.
    """

    gear: GearInputs
    material: Material
    lubricant: Lubricant
    operating: OperatingPoint
    surface: SurfaceSpec
    crack: CrackSpec
    ehl: EHLSettings
    model: ModelFlags
    table: TableSettings
    dynamics: Mapping[str, Any]
    #: the ``[sensor]`` keys in SI by SI name (:func:`itvms.config.si_values`): the fields of
    #: :class:`dynamics.acquisition.SensorChain`
    sensor: Mapping[str, Any]
    record: dict
    operating_record: dict
    #: the tip relief in SI (``[modification]``; :class:`itvms.modification.TipRelief`, default none)
    modification: TipRelief = TipRelief()

    def pair(self) -> GearPair:
        """The validated gear pair."""
        return self.gear.pair()

    def __hash__(self) -> int:  # ``record`` is a dict: hash the SI content only
        return hash((self.gear, self.material, self.lubricant, self.operating, self.surface, self.crack))


def _gear(cfg: Config) -> GearInputs:
    g, r = cfg.gear, cfg.rack
    return GearInputs(
        z1=int(g.z1),
        z2=int(g.z2),
        module=g.module_mm * 1e-3,
        face_width=g.face_width_mm * 1e-3,
        pressure_angle=math.radians(g.pressure_angle_deg),
        x1=float(g.x1),
        x2=float(g.x2),
        bore_radius1=g.bore_radius_mm * 1e-3,
        bore_radius2=g.bore_radius2_mm * 1e-3,
        ha=r.addendum_coef,
        hf=r.dedendum_coef,
        rho_f=r.tip_radius_coef,
    )


def assemble(cfg: Config) -> Assembly:
    """Turn a validated :class:`~itvms.config.Config` into the SI parameter objects of one run.

    Parameters
    ----------
    cfg : itvms.config.Config
        Run configuration. (config units).

    Returns
    -------
    Assembly
        The SI parameters (m, Pa, N m, rad/s, rad ...).
    """
    mat, lub, op, s, c, e, m, t = (
        cfg.material,
        cfg.lubricant,
        cfg.operating,
        cfg.surface,
        cfg.crack,
        cfg.ehl,
        cfg.model,
        cfg.table,
    )
    return Assembly(
        gear=_gear(cfg),
        material=Material(
            E=mat.youngs_modulus_GPa * 1e9,
            nu=mat.poisson_ratio,
            rho=mat.density_kg_m3,
            hardness=mat.hardness_GPa * 1e9,
        ),
        lubricant=Lubricant(
            eta0=lub.eta0_Pas,
            p0=lub.p0_Pa,
            Z=lub.Z,
            rho0=lub.rho0_kg_m3,
            B0=lub.B0_GPa * 1e9,
            B0_prime=lub.B0_prime,
        ),
        operating=OperatingPoint(torque=op.torque_Nm, omega1=op.speed_rpm * 2.0 * math.pi / 60.0),
        surface=SurfaceSpec(
            D=s.D, G=s.G * G_CONFIG_UNIT_M, L=s.L_mm * 1e-3, seed=s.seed, gamma=s.gamma, ridges=s.ridges
        ),
        crack=CrackSpec(
            type=c.type,
            depth=c.depth_pct / 100.0,
            angle=math.radians(c.angle_deg),
            location=c.location,
            path=c.path,
            gear=c.gear,
            tooth=c.tooth,
            size=c.size,
            depth_reference=c.depth_reference,
            depth_length=c.depth_mm * 1e-3,
            length=c.length_mm * 1e-3,
            start=c.start,
        ),
        ehl=EHLSettings(
            nodes=e.nodes, x_in=e.x_in, x_out=e.x_out, tolerance=e.tolerance, max_iter=e.max_iter
        ),
        model=ModelFlags(
            lubrication=m.lubrication,
            roughness=m.roughness,
            points_per_mesh=m.points_per_mesh,
            contact=m.contact,
            asperity=m.asperity,
        ),
        table=TableSettings(
            regularise_deg=t.regularise_deg,
            regularise_transitions=t.regularise_transitions,
            loads=tuple(t.loads_N),
        ),
        dynamics=si_values(cfg, "dynamics"),
        sensor=si_values(cfg, "sensor"),
        record=config_to_dict(cfg),
        operating_record={"torque_Nm": op.torque_Nm, "speed_rpm": op.speed_rpm},
        modification=_tip_relief(cfg, _gear(cfg)),
    )


def _tip_relief(cfg: Config, gear: GearInputs) -> TipRelief:
    """The ``[modification]`` keys in SI; a length in % of the path of contact g_alpha made a length."""
    m = si_values(cfg, "modification")
    if m["kind"] == "none" or m["amount_m"] == 0.0:
        return TipRelief()
    if m["length_by"] == "length_mm":
        length = m["length_m"]
    else:
        pair = gear.pair()
        length = m["length"] * (pair.s_end - pair.s_start)
    return TipRelief(kind=m["kind"], amount=m["amount_m"], length=length, gear=m["gear"])

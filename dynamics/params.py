"""Physical parameters of the lumped vibration model (SI), derived from the table and SI settings.

Every default and formula is stated in ``docs/model/dynamics.md`` section 6. The geometry comes from
``table.metadata["geometry"]`` only (the dynamics layer never imports the stiffness core).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from itvms.checks import in_range, positive
from itvms.errors import ConfigError, TableError


def _positive(name: str, value: Any) -> float:
    return positive(f"dynamics parameter {name}", value)


def _in_range(name: str, value: Any, lo: float, hi: float) -> float:
    return in_range(f"dynamics parameter {name}", value, lo, hi)


__all__ = [
    "MODELS",
    "SETTINGS",
    "DynamicsParameters",
    "blank_mass_inertia",
    "shaft_torsional_stiffness",
    "parameters_from_table",
]

#: model names accepted by :func:`dynamics.models.make_model`
MODELS = ("1dof", "6dof", "8dof")

#: attributes (or keys) of the SI settings :func:`parameters_from_table` reads, with their units
#: (an :class:`itvms.assembly.DynamicsSettings` has them all; the values and defaults come from the
#: ``[dynamics]`` config section through :func:`itvms.assembly.assemble`)
SETTINGS: dict[str, str] = {
    "model": "'1dof', '6dof' or '8dof'",
    "mesh_damping_ratio": "-",
    "bearing_stiffness": "N/m",
    "bearing_damping": "N s/m",
    "backlash": "m",
    "ste_amplitude": "m",
    "motor_inertia": "kg m^2",
    "load_inertia": "kg m^2",
    "shaft_stiffness1": "N m/rad (0 = derive from the bore)",
    "shaft_stiffness2": "N m/rad (0 = derive from the bore)",
    "shaft_length": "m",
    "shaft_damping_ratio": "-",
}

_GEOMETRY_KEYS = (
    "z1",
    "z2",
    "face_width_m",
    "base_radius1_m",
    "base_radius2_m",
    "pitch_radius1_m",
    "pitch_radius2_m",
    "bore_radius1_m",
    "bore_radius2_m",
    "density_kg_m3",
    "youngs_modulus_Pa",
    "poisson_ratio",
)


def blank_mass_inertia(pitch_radius: float, bore_radius: float, width: float, density: float):
    """Mass and polar moment of inertia of a gear blank: a solid disc from the bore to the pitch radius.

    Parameters
    ----------
    pitch_radius, bore_radius : float
        Outer (pitch) and inner (bore) radius, m; ``0 <= bore_radius < pitch_radius``.
    width : float
        Face width, m.
    density : float
        Material density, kg/m^3.

    Returns
    -------
    (float, float)
        Mass ``rho pi b (r_p^2 - r_i^2)`` in kg and inertia ``m (r_p^2 + r_i^2) / 2`` in kg m^2.
    """
    rp = _positive("pitch_radius", pitch_radius)
    ri = float(bore_radius)
    if not (math.isfinite(ri) and 0.0 <= ri < rp):
        raise ConfigError(f"bore radius must be in [0, pitch radius = {rp!r}) m; got {bore_radius!r}")
    m = _positive("density", density) * math.pi * _positive("face_width", width) * (rp * rp - ri * ri)
    return m, 0.5 * m * (rp * rp + ri * ri)


def shaft_torsional_stiffness(diameter: float, length: float, youngs_modulus: float, poisson: float) -> float:
    """Torsional stiffness ``G pi d^4 / (32 L)`` of a solid round shaft, N m/rad.

    ``G = E / (2 (1 + nu))``. Diameter and length in m, E in Pa.
    """
    d = _positive("shaft diameter", diameter)
    L = _positive("shaft_length", length)
    G = _positive("youngs_modulus", youngs_modulus) / (2.0 * (1.0 + float(poisson)))
    return G * math.pi * d**4 / (32.0 * L)


@dataclass(frozen=True)
class DynamicsParameters:
    """All physical parameters of the vibration model, SI units (``docs/model/dynamics.md`` section 6).

    Index 1 = pinion (driving), 2 = wheel (driven). Validated on construction: a bad value raises
    :class:`~itvms.errors.ConfigError` naming the parameter, the accepted range and the value.

    Attributes
    ----------
    model : {"1dof", "6dof", "8dof"}
    angle_gear : {"pinion", "wheel"}
        Gear whose rotation angle is the table's angle axis (the cracked gear).
    z1, z2 : int
        Numbers of teeth.
    rb1, rb2 : float
        Base radii, m.
    m1, m2 : float
        Gear masses, kg.
    I1, I2 : float
        Gear polar moments of inertia, kg m^2.
    torque : float
        Input torque on the pinion ``T1``, N m.
    omega1 : float
        Nominal pinion speed ``Omega1``, rad/s.
    k_mean : float
        Revolution mean of the mesh stiffness at the nominal load, N/m (sets the mesh damping).
    mesh_damping_ratio : float
        ``zeta_m`` in [0, 1]; ``c_m = 2 zeta_m sqrt(k_mean m_e)``.
    bearing_stiffness, bearing_damping : float
        ``k_b`` (N/m, > 0) and ``c_b`` (N s/m, >= 0), isotropic, same for both gears.
    backlash : float
        Total backlash ``B`` along the line of action, m (>= 0; 0 = linear mesh).
    ste_amplitude : float
        Amplitude ``e_a`` of the static-transmission-error excitation ``e_a sin(z_a theta_a)``, m.
    motor_inertia, load_inertia : float
        ``I_m``, ``I_L``, kg m^2 (8dof).
    shaft_stiffness1, shaft_stiffness2 : float
        ``k_s1`` (motor-pinion), ``k_s2`` (wheel-load), N m/rad (8dof). :func:`parameters_from_table`
        derives them from the bores when the settings give 0 (``G pi d^4 / (32 L)``, baseline
        5.29e3 / 2.07e5 N m/rad).
    shaft_damping_ratio : float
        ``zeta_s`` in [0, 1] (8dof).
    """

    model: str
    angle_gear: str
    z1: int
    z2: int
    rb1: float
    rb2: float
    m1: float
    m2: float
    I1: float
    I2: float
    torque: float
    omega1: float
    k_mean: float
    mesh_damping_ratio: float
    bearing_stiffness: float
    bearing_damping: float
    backlash: float
    ste_amplitude: float
    motor_inertia: float
    load_inertia: float
    shaft_stiffness1: float
    shaft_stiffness2: float
    shaft_damping_ratio: float

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ConfigError(
                f"dynamics.model must be one of {', '.join(map(repr, MODELS))}; got {self.model!r}"
            )
        if self.angle_gear not in ("pinion", "wheel"):
            raise ConfigError(f"angle_gear must be 'pinion' or 'wheel'; got {self.angle_gear!r}")
        for name in ("z1", "z2"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not 3 <= v <= 10_000:
                raise ConfigError(f"dynamics parameter {name} must be an integer in [3, 10000]; got {v!r}")
        for name in (
            "rb1",
            "rb2",
            "m1",
            "m2",
            "I1",
            "I2",
            "torque",
            "omega1",
            "k_mean",
            "bearing_stiffness",
            "motor_inertia",
            "load_inertia",
            "shaft_stiffness1",
            "shaft_stiffness2",
        ):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        for name in ("mesh_damping_ratio", "shaft_damping_ratio"):
            object.__setattr__(self, name, _in_range(name, getattr(self, name), 0.0, 1.0))
        object.__setattr__(
            self, "bearing_damping", _in_range("bearing_damping", self.bearing_damping, 0.0, 1e12)
        )
        object.__setattr__(self, "backlash", _in_range("backlash", self.backlash, 0.0, 1e-2))
        object.__setattr__(self, "ste_amplitude", _in_range("ste_amplitude", self.ste_amplitude, 0.0, 1e-3))

    # -------------------------------------------------------------- derived quantities
    @property
    def omega2(self) -> float:
        """Nominal wheel speed ``Omega1 rb1 / rb2``, rad/s."""
        return self.omega1 * self.rb1 / self.rb2

    @property
    def load_torque(self) -> float:
        """Load torque on the wheel ``T2 = T1 rb2 / rb1`` (lossless balance), N m."""
        return self.torque * self.rb2 / self.rb1

    @property
    def nominal_force(self) -> float:
        """Nominal mesh force ``F0 = T1 / rb1``, N."""
        return self.torque / self.rb1

    @property
    def equivalent_mass(self) -> float:
        """``m_e = 1 / (rb1^2/I1 + rb2^2/I2)``, kg."""
        return 1.0 / (self.rb1**2 / self.I1 + self.rb2**2 / self.I2)

    @property
    def mesh_damping(self) -> float:
        """``c_m = 2 zeta_m sqrt(k_mean m_e)``, N s/m."""
        return 2.0 * self.mesh_damping_ratio * math.sqrt(self.k_mean * self.equivalent_mass)

    @property
    def shaft_damping1(self) -> float:
        """``c_s1 = 2 zeta_s sqrt(k_s1 I_m I1 / (I_m + I1))``, N m s/rad."""
        j = self.motor_inertia * self.I1 / (self.motor_inertia + self.I1)
        return 2.0 * self.shaft_damping_ratio * math.sqrt(self.shaft_stiffness1 * j)

    @property
    def shaft_damping2(self) -> float:
        """``c_s2 = 2 zeta_s sqrt(k_s2 I2 I_L / (I2 + I_L))``, N m s/rad."""
        j = self.I2 * self.load_inertia / (self.I2 + self.load_inertia)
        return 2.0 * self.shaft_damping_ratio * math.sqrt(self.shaft_stiffness2 * j)

    @property
    def z_a(self) -> int:
        """Teeth of the angle gear."""
        return self.z1 if self.angle_gear == "pinion" else self.z2

    @property
    def omega_a(self) -> float:
        """Nominal speed of the angle gear, rad/s."""
        return self.omega1 if self.angle_gear == "pinion" else self.omega2

    @property
    def revolution_period(self) -> float:
        """One revolution of the angle gear ``2 pi / Omega_a``, s."""
        return 2.0 * math.pi / self.omega_a

    @property
    def mesh_frequency(self) -> float:
        """Mesh frequency ``z1 Omega1 / (2 pi)``, Hz."""
        return self.z1 * self.omega1 / (2.0 * math.pi)

    @property
    def shaft_frequency(self) -> float:
        """Rotation frequency of the angle gear, Hz (the sideband spacing of a cracked tooth)."""
        return self.omega_a / (2.0 * math.pi)

    def with_(self, **changes: Any) -> DynamicsParameters:
        """Copy with some fields replaced (validated)."""
        known = {f.name for f in fields(self)}
        for k in changes:
            if k not in known:
                raise ConfigError(f"unknown dynamics parameter {k!r}; known: {', '.join(sorted(known))}")
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict of the fields and the main derived values (JSON friendly)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        d.update(
            equivalent_mass=self.equivalent_mass,
            mesh_damping=self.mesh_damping,
            nominal_force=self.nominal_force,
            mesh_frequency=self.mesh_frequency,
        )
        return d


def _geometry(table) -> Mapping[str, Any]:
    meta = getattr(table, "metadata", None) or {}
    geo = meta.get("geometry")
    if not isinstance(geo, Mapping):
        raise TableError('table.metadata["geometry"] is missing: the dynamics model needs the gear geometry')
    missing = [k for k in _GEOMETRY_KEYS if k not in geo]
    if missing:
        raise TableError(
            f'table.metadata["geometry"] lacks {", ".join(missing)} (needed by the dynamics model)'
        )
    return geo


def _mean_stiffness(table, force: float) -> float:
    if getattr(table, "load_N", None) is None or table.n_loads == 1:
        return float(table.mean())
    return float(np.mean(table(table.angle_rad, np.full(table.angle_rad.shape, force))))


def _setting(settings: Any, name: str) -> Any:
    if isinstance(settings, Mapping):
        if name in settings:
            return settings[name]
    elif hasattr(settings, name):
        return getattr(settings, name)
    raise ConfigError(
        f"dynamics settings lack {name!r} ({SETTINGS[name]}); pass an itvms.assembly.DynamicsSettings "
        f"or a mapping with the keys {', '.join(SETTINGS)}"
    )


def parameters_from_table(table, settings: Any, **overrides: Any) -> DynamicsParameters:
    """Build the model parameters from a stiffness table and the SI dynamics settings.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Gives the geometry (``metadata["geometry"]``), the angle gear, the mean stiffness and the
        default operating point (``metadata["operating"]``: ``torque_Nm``, ``speed_rpm``, the table
        file's units).
    settings : object or Mapping
        SI settings with the attributes (or keys) of :data:`SETTINGS` (``model``,
        ``mesh_damping_ratio``, ``bearing_stiffness`` N/m, ``bearing_damping`` N s/m, ``backlash`` m,
        ``ste_amplitude`` m, ``motor_inertia``/``load_inertia`` kg m^2, ``shaft_stiffness1``/
        ``shaft_stiffness2`` N m/rad (0 = derive ``G pi d^4/(32 L)`` with d = 2 x bore radius),
        ``shaft_length`` m, ``shaft_damping_ratio``): an :class:`itvms.assembly.DynamicsSettings`.
    **overrides
        Any :class:`DynamicsParameters` field in SI units (applied last). ``torque`` (N m) and
        ``omega1`` (rad/s) set the operating point instead of the table's; the mean stiffness is
        taken at the overriding torque.

    Returns
    -------
    DynamicsParameters
    """
    known = {f.name for f in fields(DynamicsParameters)}
    for k in overrides:
        if k not in known:
            raise ConfigError(f"unknown dynamics parameter {k!r}; known: {', '.join(sorted(known))}")
    geo = _geometry(table)
    meta = table.metadata
    op = meta.get("operating") or {}
    if "torque" in overrides:
        torque = overrides["torque"]
    elif op.get("torque_Nm") is not None:
        torque = op["torque_Nm"]
    else:
        torque = None
    if "omega1" in overrides:
        omega1 = overrides["omega1"]
    elif op.get("speed_rpm") is not None:
        omega1 = _positive("speed_rpm", op["speed_rpm"]) * 2.0 * math.pi / 60.0  # table-file unit
    else:
        omega1 = None
    if torque is None or omega1 is None:
        raise TableError('the operating point is unknown: pass torque/omega1 or set metadata["operating"]')
    torque = _positive("torque", torque)
    omega1 = _positive("omega1", omega1)
    b = float(geo["face_width_m"])
    rho = float(geo["density_kg_m3"])
    m1, I1 = blank_mass_inertia(float(geo["pitch_radius1_m"]), float(geo["bore_radius1_m"]), b, rho)
    m2, I2 = blank_mass_inertia(float(geo["pitch_radius2_m"]), float(geo["bore_radius2_m"]), b, rho)
    rb1 = _positive("base_radius1_m", geo["base_radius1_m"])
    E, nu = float(geo["youngs_modulus_Pa"]), float(geo["poisson_ratio"])
    S = {name: _setting(settings, name) for name in SETTINGS}
    L = float(S["shaft_length"])
    ks1 = float(S["shaft_stiffness1"]) or shaft_torsional_stiffness(
        2.0 * float(geo["bore_radius1_m"]), L, E, nu
    )
    ks2 = float(S["shaft_stiffness2"]) or shaft_torsional_stiffness(
        2.0 * float(geo["bore_radius2_m"]), L, E, nu
    )
    values = dict(
        model=S["model"],
        angle_gear=meta.get("angle_gear", "pinion"),
        z1=int(geo["z1"]),
        z2=int(geo["z2"]),
        rb1=rb1,
        rb2=float(geo["base_radius2_m"]),
        m1=m1,
        m2=m2,
        I1=I1,
        I2=I2,
        torque=torque,
        omega1=omega1,
        k_mean=_mean_stiffness(table, torque / rb1),
        mesh_damping_ratio=float(S["mesh_damping_ratio"]),
        bearing_stiffness=float(S["bearing_stiffness"]),
        bearing_damping=float(S["bearing_damping"]),
        backlash=float(S["backlash"]),
        ste_amplitude=float(S["ste_amplitude"]),
        motor_inertia=float(S["motor_inertia"]),
        load_inertia=float(S["load_inertia"]),
        shaft_stiffness1=ks1,
        shaft_stiffness2=ks2,
        shaft_damping_ratio=float(S["shaft_damping_ratio"]),
    )
    values.update(overrides)
    return DynamicsParameters(**values)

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

from itvms.checks import positive
from itvms.config import KEYS
from itvms.errors import ConfigError, TableError
from itvms.keys import Key
from itvms.table import StiffnessTable, TableGeometry


def _positive(name: str, value: Any) -> float:
    return positive(f"dynamics parameter {name}", value)


__all__ = [
    "SETTINGS",
    "DynamicsParameters",
    "blank_mass_inertia",
    "shaft_torsional_stiffness",
    "parameters_from_table",
]

#: the fields of :class:`DynamicsParameters` that come from ``[dynamics]`` config keys: SI name ->
#: config key (:attr:`itvms.keys.Key.si_name`); the values :func:`parameters_from_table` reads from
#: the SI settings (``itvms.assembly.assemble(cfg).dynamics``)
SETTINGS: dict[str, str] = {
    KEYS[f"dynamics.{name}"].si_name: f"dynamics.{name}"
    for name in (
        "model",
        "mesh_damping_ratio",
        "bearing_stiffness_N_m",
        "bearing_damping_N_s_m",
        "backlash_um",
        "ste_amplitude_um",
        "motor_inertia_kgm2",
        "load_inertia_kgm2",
        "shaft_stiffness1_Nm_rad",
        "shaft_stiffness2_Nm_rad",
        "shaft_length_mm",
        "shaft_damping_ratio",
    )
}
#: SI fields of :class:`DynamicsParameters` from ``[operating]``
OPERATING: dict[str, str] = {"torque_Nm": "operating.torque_Nm", "speed_rad_s": "operating.speed_rpm"}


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

    Parameters
    ----------
    diameter : float
        Shaft diameter, m.
    length : float
        Shaft length, m.
    youngs_modulus : float
        E, Pa.
    poisson : float
        Poisson's ratio.

    Returns
    -------
    float
        Torsional stiffness, N m/rad.
    """
    d = _positive("shaft diameter", diameter)
    L = _positive("shaft_length", length)
    G = _positive("youngs_modulus", youngs_modulus) / (2.0 * (1.0 + float(poisson)))
    return G * math.pi * d**4 / (32.0 * L)


@dataclass(frozen=True)
class DynamicsParameters:
    """All physical parameters of the vibration model, SI units (``docs/model/dynamics.md`` section 6).

    Index 1 = pinion (driving), 2 = wheel (driven). A field that comes from a config key carries the
    key's SI name (:attr:`itvms.keys.Key.si_name`: ``dynamics.backlash_um`` -> ``backlash_m``); the
    derived ones (from the table's geometry) keep their symbols. Validated on construction: a bad
    value raises :class:`~itvms.errors.ConfigError` naming the parameter, the accepted range and the
    value; the ranges of the config-key fields are those of their declaration.

    Attributes
    ----------
    model : str
        ``dynamics.model``: a key of the registry :data:`dynamics.models.MODELS`.
    angle_gear : {"pinion", "wheel"}
        Gear whose rotation angle is the table's angle axis (the cracked gear).
    z1, z2 : int
        Numbers of teeth.
    rb1, rb2 : float
        Base radii, m.
    m1, m2 : float
        Gear masses, kg (:func:`blank_mass_inertia`).
    I1, I2 : float
        Gear polar moments of inertia, kg m^2.
    torque_Nm : float
        Input torque on the pinion ``T1``, N m (``operating.torque_Nm``).
    speed_rad_s : float
        Nominal pinion speed ``Omega1``, rad/s (``operating.speed_rpm``).
    k_mean : float
        Revolution mean of the mesh stiffness at the nominal load, N/m (sets the mesh damping).
    mesh_damping_ratio : float
        ``zeta_m`` in [0, 1]; ``c_m = 2 zeta_m sqrt(k_mean m_e)`` (``dynamics.mesh_damping_ratio``).
    bearing_stiffness_N_m, bearing_damping_N_s_m : float
        ``k_b`` (N/m, > 0) and ``c_b`` (N s/m, >= 0), isotropic, same for both gears.
    backlash_m : float
        Total backlash ``B`` along the line of action, m (0 = linear mesh; ``dynamics.backlash_um``).
    ste_amplitude_m : float
        Amplitude ``e_a`` of the static-transmission-error excitation ``e_a sin(z_a theta_a)``, m.
    motor_inertia_kgm2, load_inertia_kgm2 : float
        ``I_m``, ``I_L``, kg m^2 (8dof).
    shaft_stiffness1_Nm_rad, shaft_stiffness2_Nm_rad : float
        ``k_s1`` (motor-pinion), ``k_s2`` (wheel-load), N m/rad (8dof), > 0: :func:`parameters_from_table`
        derives them from the bores when the key is 0 (``G pi d^4 / (32 L)``, baseline 1.292e4 / 2.679e4
        N m/rad).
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
    torque_Nm: float
    speed_rad_s: float
    k_mean: float
    mesh_damping_ratio: float
    bearing_stiffness_N_m: float
    bearing_damping_N_s_m: float
    backlash_m: float
    ste_amplitude_m: float
    motor_inertia_kgm2: float
    load_inertia_kgm2: float
    shaft_stiffness1_Nm_rad: float
    shaft_stiffness2_Nm_rad: float
    shaft_damping_ratio: float

    def __post_init__(self) -> None:
        # the names of the registry dynamics.models.MODELS (tests/unit/test_keys.py checks they agree)
        KEYS["dynamics.model"].check(self.model)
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
            "k_mean",
            "shaft_stiffness1_Nm_rad",
            "shaft_stiffness2_Nm_rad",
        ):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        for name, key in (SETTINGS | OPERATING).items():
            if name in ("model", "shaft_length_m"):
                continue
            object.__setattr__(self, name, _check_si(name, KEYS[key], getattr(self, name)))

    # -------------------------------------------------------------- derived quantities
    @property
    def omega2(self) -> float:
        """Nominal wheel speed ``Omega1 rb1 / rb2``, rad/s."""
        return self.speed_rad_s * self.rb1 / self.rb2

    @property
    def load_torque(self) -> float:
        """Load torque on the wheel ``T2 = T1 rb2 / rb1`` (lossless balance), N m."""
        return self.torque_Nm * self.rb2 / self.rb1

    @property
    def nominal_force(self) -> float:
        """Nominal mesh force ``F0 = T1 / rb1``, N."""
        return self.torque_Nm / self.rb1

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
        j = self.motor_inertia_kgm2 * self.I1 / (self.motor_inertia_kgm2 + self.I1)
        return 2.0 * self.shaft_damping_ratio * math.sqrt(self.shaft_stiffness1_Nm_rad * j)

    @property
    def shaft_damping2(self) -> float:
        """``c_s2 = 2 zeta_s sqrt(k_s2 I2 I_L / (I2 + I_L))``, N m s/rad."""
        j = self.I2 * self.load_inertia_kgm2 / (self.I2 + self.load_inertia_kgm2)
        return 2.0 * self.shaft_damping_ratio * math.sqrt(self.shaft_stiffness2_Nm_rad * j)

    @property
    def z_a(self) -> int:
        """Teeth of the angle gear."""
        return self.z1 if self.angle_gear == "pinion" else self.z2

    @property
    def omega_a(self) -> float:
        """Nominal speed of the angle gear, rad/s."""
        return self.speed_rad_s if self.angle_gear == "pinion" else self.omega2

    @property
    def revolution_period(self) -> float:
        """One revolution of the angle gear ``2 pi / Omega_a``, s."""
        return 2.0 * math.pi / self.omega_a

    @property
    def mesh_frequency(self) -> float:
        """Mesh frequency ``z1 Omega1 / (2 pi)``, Hz."""
        return self.z1 * self.speed_rad_s / (2.0 * math.pi)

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


def _check_si(name: str, key: Key, value: Any) -> float:
    """``value`` (SI) checked against the declared range of its config key ``key``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(
            f"dynamics parameter {name} must be a number (SI value of {key.name}); got {value!r}"
        ) from None
    if not key.contains_si(v):
        raise ConfigError(
            f"dynamics parameter {name} must be in {key.si_range_text()} {key.si_unit} "
            f"({key.name} in {key.range_text()}); got {value!r}"
        )
    return v


def _geometry(table: StiffnessTable) -> TableGeometry:
    geo = table.metadata.geometry
    if geo is None:
        raise TableError("the table's metadata has no geometry: the dynamics model needs the gear geometry")
    return geo


def _mean_stiffness(table: StiffnessTable, force: float) -> float:
    if table.load_N is None or table.n_loads == 1:
        return float(table.mean())
    return float(np.mean(table(table.angle_rad, np.full(table.angle_rad.shape, force))))


def _operating(table: StiffnessTable, overrides: Mapping[str, Any]) -> tuple[float, float]:
    """Torque N m and pinion speed rad/s: the overrides, else the table's operating record."""
    op = table.metadata.operating
    torque = overrides.get("torque_Nm", None if op is None else op.torque_Nm)
    speed = overrides.get("speed_rad_s")
    if speed is None and op is not None and op.speed_rpm is not None:
        speed = KEYS["operating.speed_rpm"].to_si(_positive("speed_rpm", op.speed_rpm))  # table-file unit
    if torque is None or speed is None:
        raise TableError(
            "the operating point is unknown: pass torque_Nm/speed_rad_s or give the table an operating record"
        )
    return _positive("torque_Nm", torque), _positive("speed_rad_s", speed)


def _setting(settings: Mapping[str, Any], name: str) -> Any:
    if name in settings:
        return settings[name]
    raise ConfigError(
        f"dynamics settings lack {name!r} (the SI value of {SETTINGS[name]}); pass "
        f"itvms.assembly.assemble(cfg).dynamics or a mapping with the keys {', '.join(SETTINGS)}"
    )


def parameters_from_table(
    table: StiffnessTable, settings: Mapping[str, Any], **overrides: Any
) -> DynamicsParameters:
    """Build the model parameters from a stiffness table and the SI dynamics settings.

    Parameters
    ----------
    table : itvms.table.StiffnessTable
        Gives the geometry (``metadata.geometry``), the angle gear, the mean stiffness and the
        default operating point (``metadata.operating``: ``torque_Nm``, ``speed_rpm``, the table
        file's units).
    settings : Mapping
        The SI values of the ``[dynamics]`` keys by SI name (:data:`SETTINGS`):
        ``itvms.assembly.assemble(cfg).dynamics``. A shaft stiffness of 0 is derived
        ``G pi d^4/(32 L)`` with d = 2 x bore radius and ``L = shaft_length_m``.
    **overrides
        Any :class:`DynamicsParameters` field in SI units (applied last). ``torque_Nm`` (N m) and
        ``speed_rad_s`` (rad/s) set the operating point instead of the table's; the mean stiffness
        is taken at the overriding torque.

    Returns
    -------
    DynamicsParameters
    """
    known = {f.name for f in fields(DynamicsParameters)}
    for k in overrides:
        if k not in known:
            raise ConfigError(f"unknown dynamics parameter {k!r}; known: {', '.join(sorted(known))}")
    geo = _geometry(table)
    torque, speed = _operating(table, overrides)
    b, rho = geo.face_width_m, geo.density_kg_m3
    m1, I1 = blank_mass_inertia(geo.pitch_radius1_m, geo.bore_radius1_m, b, rho)
    m2, I2 = blank_mass_inertia(geo.pitch_radius2_m, geo.bore_radius2_m, b, rho)
    rb1 = _positive("base_radius1_m", geo.base_radius1_m)
    S = {name: _setting(settings, name) for name in SETTINGS}
    L = float(S.pop("shaft_length_m"))
    for i, bore in ((1, geo.bore_radius1_m), (2, geo.bore_radius2_m)):
        name = f"shaft_stiffness{i}_Nm_rad"
        S[name] = float(S[name]) or shaft_torsional_stiffness(
            2.0 * bore, L, geo.youngs_modulus_Pa, geo.poisson_ratio
        )
    values: dict[str, Any] = dict(
        S,
        angle_gear=table.metadata.angle_gear,
        z1=geo.z1,
        z2=geo.z2,
        rb1=rb1,
        rb2=geo.base_radius2_m,
        m1=m1,
        m2=m2,
        I1=I1,
        I2=I2,
        torque_Nm=torque,
        speed_rad_s=speed,
        k_mean=_mean_stiffness(table, torque / rb1),
    )
    values.update(overrides)
    return DynamicsParameters(**values)

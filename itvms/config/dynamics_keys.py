"""The keys of the vibration run: ``[dynamics]``, ``[sensor]`` (declared with :func:`itvms.keys.key`;
collected in :data:`itvms.config.KEYS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from itvms.errors import ConfigError
from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, key

_A, _N, _L = TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED


#: values of ``dynamics.model``, ``dynamics.method`` and ``dynamics.engine``: the registries of
#: :mod:`dynamics` hold the same names (tests/unit/test_keys.py checks that they agree)
DYNAMICS_MODELS = ("1dof", "6dof", "8dof")
DYNAMICS_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
DYNAMICS_ENGINES = ("auto", "dop853", "solve_ivp")
#: accelerations a sensor can measure (``sensor.signal``; ``"auto"``: ay1 for 6dof/8dof,
#: dte_acceleration for 1dof)
SENSOR_SIGNALS = ("auto", "ay1", "ax1", "ay2", "ax2", "dte_acceleration")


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
        1e-6, unit="1", within="[1e-13, 1e-1]", table=_N, doc="relative tolerance of the integration"
    )
    atol: float = key(
        1e-12, unit="1", within="(0.0, 1.0]", table=_N, doc="absolute tolerance (SI units of each state)"
    )
    duration_s: float = key(
        0.25, unit="s", within="(0.0, 1e4]", table=_N, doc="recorded duration after the warm-up"
    )
    rate_hz: float = key(51200.0, unit="hz", within="[1.0, 1e8]", table=_N, doc="output sampling rate")
    warmup_revs: float = key(
        3.0,
        unit="1",
        within="[0.0, 1e4]",
        table=_N,
        doc="revolutions of the cracked gear integrated before the record",
    )
    max_nfev: int = key(
        50_000_000,
        unit="1",
        within="[1000, 1000000000000]",
        table=_N,
        doc="budget of right-hand-side evaluations of one simulation: refused up front when the estimate "
        "exceeds it, stopped when the integration does (raise it for long records)",
    )
    mesh_damping_ratio: float = key(
        0.07, unit="1", within="[0.0, 1.0]", table=_N, doc="mesh damping ratio zeta_m"
    )
    bearing_stiffness_N_m: float = key(
        6.6e8, unit="N_m", within="(0.0, inf)", table=_N, doc="radial stiffness k_b of each bearing (x and y)"
    )
    bearing_damping_N_s_m: float = key(
        1.8e3, unit="N_s_m", within="[0.0, inf)", table=_N, doc="radial damping c_b of each bearing (x and y)"
    )
    backlash_um: float = key(
        0.0,
        unit="um",
        within="[0.0, 1e4]",
        table=_N,
        doc="total backlash B along the line of action (0 = linear mesh)",
    )
    shooting: bool = key(
        False, unit="", table=_N, doc="Newton shooting for the periodic steady state over one revolution"
    )
    ste_amplitude_um: float = key(
        0.0,
        unit="um",
        within="[0.0, 1e3]",
        table=_N,
        doc="amplitude e_a of the static-transmission-error excitation e_a sin(z_a theta_a)",
    )
    motor_inertia_kgm2: float = key(
        0.05,
        unit="kgm2",
        within="(0.0, 1e4]",
        table=_N,
        doc="driving-motor rotor inertia I_m (8dof; ~15 kW induction motor)",
    )
    load_inertia_kgm2: float = key(
        0.10, unit="kgm2", within="(0.0, 1e4]", table=_N, doc="load / brake inertia I_L (8dof)"
    )
    shaft_stiffness1_Nm_rad: float = key(
        0.0,
        unit="Nm_rad",
        within="[0.0, 1e12]",
        table=_N,
        doc="torsional stiffness k_s1 of the motor-pinion shaft (8dof); 0 = G pi d^4/(32 L), d = 2 bore radius",
    )
    shaft_stiffness2_Nm_rad: float = key(
        0.0,
        unit="Nm_rad",
        within="[0.0, 1e12]",
        table=_N,
        doc="torsional stiffness k_s2 of the wheel-load shaft (8dof); 0 = derived as for k_s1",
    )
    shaft_length_mm: float = key(
        100.0, unit="mm", within="[1.0, 1e5]", table=_N, doc="shaft length L of the derived shaft stiffnesses"
    )
    shaft_damping_ratio: float = key(
        0.02, unit="1", within="[0.0, 1.0]", table=_N, doc="shaft damping ratio zeta_s (8dof)"
    )
    ramp_end_rpm: float = key(
        0.0,
        unit="rpm",
        within="[0.0, 1e6]",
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

    Parameters
    ----------
    text : str
        ``"RPM0:RPM1"``.
    name : str
        The option named in the error.

    Returns
    -------
    parse_speed_ramp : tuple of float
        ``(rpm0, rpm1)``, rpm.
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
        8, unit="1", within="[2, 64]", table=_N, doc="internal (simulated) rate / DAQ rate dynamics.rate_hz"
    )
    antialias_passband_ratio: float = key(
        0.4, unit="1", within="(0.0, 0.5)", table=_N, doc="anti-alias pass-band edge / DAQ rate"
    )
    antialias_stopband_ratio: float = key(
        0.5,
        unit="1",
        within="(0.0, 0.5]",
        table=_N,
        doc="anti-alias stop-band edge / DAQ rate (> passband; 0.5 = the first folding frequency)",
    )
    antialias_attenuation_dB: float = key(
        100.0, unit="dB", within="[80.0, 200.0]", table=_N, doc="anti-alias stop-band attenuation"
    )
    noise_floor_m_s2_rtHz: float = key(
        4.9e-5,
        unit="m_s2_rtHz",
        within="[0.0, 1e3]",
        table=_N,
        doc="accelerometer noise density, one-sided, flat (10 mV/g ICP accelerometer: 4.9e-5)",
    )
    machine_velocity_mm_s: float = key(
        0.71,
        unit="mm_s",
        within="[0.0, 1e4]",
        table=_N,
        doc="rest of the machine: broadband velocity RMS over 10-1000 Hz (ISO 10816-1 class I A/B: 0.71)",
    )
    snr_dB: float | None = key(
        None,
        unit="dB",
        within="[-40.0, 200.0]",
        table=_N,
        doc="background as white noise at this SNR instead of the two densities (unset = densities)",
    )
    range_m_s2: float = key(
        0.0,
        unit="m_s2",
        within="[0.0, 1e9]",
        table=_N,
        doc="ADC (and sensor) range +-; 0 = auto (1-2-5 series in g above 1.25 x peak)",
    )
    adc_bits: int = key(24, unit="1", within="[8, 32]", table=_N, doc="ADC resolution, bits")
    path: str = key(
        "none",
        unit="",
        choices=("none", "sdof"),
        table=_N,
        doc="transmission path bearing -> housing sensor (sdof: single-DOF transmissibility)",
    )
    path_frequency_hz: float = key(
        3000.0, unit="hz", within="(0.0, 1e6]", table=_N, doc="natural frequency of the sdof path"
    )
    path_damping_ratio: float = key(
        0.05, unit="1", within="(0.0, 1.0]", table=_N, doc="damping ratio of the sdof path"
    )
    seed: int = key(
        0, unit="1", within=f"[0, {2**63 - 1}]", table=_N, doc="base seed of the background realisation"
    )

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        if self.antialias_stopband_ratio <= self.antialias_passband_ratio:
            raise ConfigError(
                "sensor.antialias_stopband_ratio must be > sensor.antialias_passband_ratio "
                f"({self.antialias_passband_ratio!r}); got {self.antialias_stopband_ratio!r}"
            )

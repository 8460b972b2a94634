"""Synthetic stiffness tables for tests, benchmarks and examples (no stiffness core needed).

The geometry is the baseline pair of the paper's Table 1 (``z1 = 16``, ``z2 = 24``, module 4.5 mm,
face width 20 mm, 20 deg; base radii 33.83 / 50.74 mm, contact ratio 1.55) with the configuration's
default bore radii (10 / 12 mm): every value is the default of its config key. Angle gear: the
pinion; angle 0 = the (cracked) tooth enters contact.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from itvms.config import KEYS
from itvms.docstrings import fill
from itvms.table import TWO_PI, make_table

__all__ = [
    "baseline_geometry",
    "baseline_metadata",
    "constant_table",
    "sine_table",
    "square_wave_table",
    "baseline_like_table",
    "square_wave_cracked_table",
    "AnalyticRecord",
    "mesh_harmonics_record",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "dip_meta": """\
dip : float
    Relative reduction on the cracked tooth.
**meta
    Extra table metadata.""",
    "n_meta": """\
n : int
    Samples per revolution.
**meta
    Extra table metadata.""",
    "z": """\
z : int
    Teeth of the angle gear.""",
}


def _si(name: str) -> float:
    k = KEYS[name]
    return float(k.to_si(k.default))


def baseline_geometry() -> dict:
    """``metadata.geometry`` of the baseline pair (SI), from the config defaults (``itvms.config.KEYS``).

    Radii of the standard (unshifted) pair from the module, tooth counts and the basic rack; the contact
    ratio is that of the baseline pair (1.55, computed by ``itvms.geometry``: the dynamics layer does
    not build gear geometry).

    Returns
    -------
    baseline_geometry : dict
        The geometry metadata (radii m, tooth counts, contact ratio).
    """
    m, z1, z2, alpha = (
        _si("gear.module_mm"),
        int(KEYS["gear.z1"].default),
        int(KEYS["gear.z2"].default),
        _si("gear.pressure_angle_deg"),
    )
    ha, hf = _si("rack.addendum_coef"), _si("rack.dedendum_coef")
    rp1, rp2 = m * z1 / 2, m * z2 / 2
    return {
        "z1": z1,
        "z2": z2,
        "module_m": m,
        "face_width_m": _si("gear.face_width_mm"),
        "pressure_angle_rad": alpha,
        "base_radius1_m": rp1 * math.cos(alpha),
        "base_radius2_m": rp2 * math.cos(alpha),
        "pitch_radius1_m": rp1,
        "pitch_radius2_m": rp2,
        "tip_radius1_m": rp1 + ha * m,
        "tip_radius2_m": rp2 + ha * m,
        "root_radius1_m": rp1 - hf * m,
        "root_radius2_m": rp2 - hf * m,
        "bore_radius1_m": _si("gear.bore_radius_mm"),
        "bore_radius2_m": _si("gear.bore_radius2_mm"),
        "center_distance_m": rp1 + rp2,
        "contact_ratio": 1.55,
        "youngs_modulus_Pa": _si("material.youngs_modulus_GPa"),
        "poisson_ratio": _si("material.poisson_ratio"),
        "density_kg_m3": _si("material.density_kg_m3"),
    }


def baseline_metadata(torque_Nm: float = 100.0, speed_rpm: float = 1200.0, **extra) -> dict:
    """Table metadata with the baseline geometry and operating point.

    Parameters
    ----------
    torque_Nm : float
        Pinion torque, N m.
    speed_rpm : float
        Pinion speed, rpm.
    **extra
        Extra metadata keys.

    Returns
    -------
    baseline_metadata : dict
        The table metadata.
    """
    md = {
        "angle_gear": "pinion",
        "mesh_period_rad": 2 * math.pi / 16,
        "geometry": baseline_geometry(),
        "operating": {"torque_Nm": torque_Nm, "speed_rpm": speed_rpm},
        "model": {"synthetic": True},
    }
    md.update(extra)
    return md


def _make(angle, k, discontinuities=(), metadata=None):
    return make_table(
        angle, k, discontinuities=list(discontinuities), metadata=metadata or baseline_metadata()
    )


@fill(_DOC)
def constant_table(k: float = 3.5e8, n: int = 1024, **meta):
    """A constant mesh stiffness ``k`` (N/m), no breakpoints.

    Parameters
    ----------
    k : float
        Mesh stiffness, N/m.
    %(n_meta)s

    Returns
    -------
    constant_table : itvms.table.StiffnessTable
        The table.
    """
    ang = np.arange(n) * (2 * math.pi / n)
    return _make(ang, np.full(n, float(k)), metadata=baseline_metadata(**meta))


@fill(_DOC)
def sine_table(k0: float = 3.6e8, rel: float = 0.15, z: int = 16, n: int = 2048, **meta):
    """Smooth ``k0 (1 + rel sin(z theta))`` (N/m): exact derivative for energy checks.

    Parameters
    ----------
    k0 : float
        Mean mesh stiffness, N/m.
    rel : float
        Relative amplitude.
    z : int
        Periods per revolution.
    %(n_meta)s

    Returns
    -------
    sine_table : itvms.table.StiffnessTable
        The table.
    """
    ang = np.arange(n) * (2 * math.pi / n)
    return _make(ang, k0 * (1.0 + rel * np.sin(z * ang)), metadata=baseline_metadata(**meta))


@fill(_DOC)
def square_wave_table(
    k_single: float = 3.0e8,
    k_double: float = 4.2e8,
    contact_ratio: float = 1.55,
    z: int = 16,
    points_per_mesh: int = 64,
    dip: float = 0.0,
    **meta,
):
    """Single/double-contact square wave with exact breakpoints, optional cracked-tooth dip.

    In each mesh period ``2 pi / z`` the first ``contact_ratio - 1`` fraction is double contact.
    ``dip``: relative stiffness reduction (e.g. 0.15) while the cracked tooth (entering at angle 0)
    is in contact, i.e. over ``[0, contact_ratio 2 pi / z)``.

    Parameters
    ----------
    k_single, k_double : float
        Single- and double-contact stiffness, N/m.
    contact_ratio : float
        Contact ratio.
    %(z)s
    points_per_mesh : int
        Samples per mesh period.
    %(dip_meta)s

    Returns
    -------
    square_wave_table : itvms.table.StiffnessTable
        The table (with its breakpoints).
    """
    n = z * points_per_mesh
    ang = np.arange(n) * (2 * math.pi / n)
    tm = 2 * math.pi / z
    starts = [i * tm for i in range(z)]
    ends = [(i + contact_ratio - 1.0) * tm for i in range(z)]
    bps = np.array(sorted(starts + ends))
    # value of each segment [bps[j], bps[j+1]) at its midpoint, then the samples by segment, so the
    # samples and the breakpoints agree exactly (no sample on the wrong side by round-off)
    mids = 0.5 * (bps + np.append(bps[1:], 2 * math.pi))
    frac = np.mod(mids, tm) / tm
    kseg = np.where(frac < contact_ratio - 1.0, k_double, k_single).astype(float)
    if dip:
        kseg = np.where(mids < contact_ratio * tm, kseg * (1.0 - dip), kseg)
    k = kseg[np.searchsorted(bps, ang, side="right") - 1]
    disc = [{"angle_rad": float(b), "kind": "contact_transition"} for b in bps]
    md = baseline_metadata(**meta)
    md["geometry"]["contact_ratio"] = contact_ratio
    return _make(ang, k, disc, md)


@fill(_DOC)
def baseline_like_table(dip: float = 0.15, **meta):
    """Baseline-like table: 3.0e8 / 4.2e8 N/m, contact ratio 1.55, 15 % dip on the cracked tooth.

    Parameters
    ----------
    %(dip_meta)s

    Returns
    -------
    baseline_like_table : itvms.table.StiffnessTable
        The table.
    """
    return square_wave_table(3.0e8, 4.2e8, 1.55, 16, 64, dip=dip, **meta)


def square_wave_cracked_table(n: int, z: int, *, loads=None, regularise_deg: float = 0.0, metadata=None):
    """Synthetic cracked-pair table: single/double-contact square wave (5.2e8 / 3.1e8 N/m, 55 % double)
    with a 5 % cosine ripple, a 20 % dip over the first 0.3 mesh periods (a surface-crack jump) and,
    with ``loads``, a load axis ``k (F / F_0)^0.1``; ``n`` samples per revolution, ``z`` teeth.

    Parameters
    ----------
    n : int
        Samples per revolution.
    z : int
        Teeth.
    loads : sequence of float, optional
        Load axis, N.
    regularise_deg : float
        Regularisation width, deg.
    metadata : dict, optional
        Table metadata.

    Returns
    -------
    square_wave_cracked_table : itvms.table.StiffnessTable
        The table.
    """
    i = np.arange(n)
    th = i * (TWO_PI / n)
    phase = (i * z % n) / n
    k = np.where(phase < 0.55, 5.2e8, 3.1e8) * (1.0 + 0.05 * np.cos(TWO_PI * phase))
    crack = 0.3 * TWO_PI / z
    k = np.where(th < crack, 0.8 * k, k)
    disc = [{"angle_rad": crack, "kind": "surface_crack"}]
    for m in range(z):
        disc += [
            {"angle_rad": m * TWO_PI / z, "kind": "contact_transition"},
            {"angle_rad": (m + 0.55) * TWO_PI / z, "kind": "contact_transition"},
        ]
    if loads is not None:
        k = np.stack([k * (f / loads[0]) ** 0.1 for f in loads])
    return make_table(
        th, k, load_N=loads, discontinuities=disc, regularise_deg=regularise_deg, metadata=metadata
    )


@dataclass(frozen=True, eq=False)
class AnalyticRecord:
    """A stand-in for :class:`dynamics.dense.DenseRecord` whose channels are functions of time
    (exact at any time), for known-answer tests of the measurement chain."""

    channels: Mapping[str, Callable[[np.ndarray], np.ndarray]]
    span: tuple[float, float]
    units: Mapping[str, str]

    def sample(self, t, name: str) -> np.ndarray:
        return np.asarray(self.channels[name](np.asarray(t, dtype=float)), dtype=float)


def _cos_series(x: np.ndarray, c: np.ndarray, step: int) -> np.ndarray:
    """``Re sum_j c_j e^{i j step x}``, ``j = 1 .. len(c)``, by the recurrence
    ``e^{i j s x} = e^{i (j-1) s x} e^{i s x}`` (re-anchored every 64 orders against round-off)."""
    e1 = np.exp(1j * step * x)
    ek = np.ones_like(e1)
    out = np.zeros(x.shape)
    for j in range(1, c.size + 1):
        ek = np.exp(1j * j * step * x) if j % 64 == 0 else ek * e1
        if c[j - 1] != 0.0:
            out += (c[j - 1] * ek).real
    return out


@fill(_DOC)
def mesh_harmonics_record(
    z: int,
    rpm: float,
    *,
    amplitude: float = 10.0,
    f_max: float,
    span: tuple[float, float],
    rpm_end: float | None = None,
    duration: float = 1.0,
    impulse: float = 0.0,
    impulse_width_rad: float = 0.01,
    name: str = "ay1",
) -> AnalyticRecord:
    """A dense-record stand-in whose acceleration is mesh harmonics of growing amplitude
    (``n amplitude`` m/s^2 at mesh order ``n z``, all orders up to ``f_max`` Hz at the start speed,
    seeded random phases) plus an optional once-per-revolution Gaussian impulse
    (``impulse`` m/s^2 peak at 1 rad, width ``impulse_width_rad``).

    The angle is ``theta(t) = Omega t + alpha t^2 / 2`` (``alpha`` from ``rpm -> rpm_end`` over
    ``duration`` s, else 0). The displacement is ``u(t) = -a(theta) / Omega(t)^2`` in each angle
    harmonic: the exact double integral at a constant speed; under a ramp (slowly varying
    ``Omega``) it is exact to first order, so a ramped record is angle-locked content for the order
    tracking, not an exact acceleration.

    Parameters
    ----------
    %(z)s
    rpm : float
        Start speed, rpm.
    amplitude : float
        Amplitude per mesh order, m/s^2.
    f_max : float
        Highest mesh-order frequency, Hz.
    span : tuple of float
        Time span of the record, s.
    rpm_end : float, optional
        End speed of a ramp, rpm.
    duration : float
        Ramp duration, s.
    impulse : float
        Impulse peak, m/s^2.
    impulse_width_rad : float
        Impulse width, rad.
    name : str
        Name of the acceleration.

    Returns
    -------
    mesh_harmonics_record : AnalyticRecord
        The record (displacement m, angle rad over time s).
    """
    om = 2.0 * math.pi * rpm / 60.0
    alpha = 0.0 if rpm_end is None else 2.0 * math.pi * (rpm_end - rpm) / 60.0 / duration
    nmax = max(1, int(f_max // (z * rpm / 60.0)))
    n = np.arange(1, nmax + 1, dtype=float)
    # complex amplitudes of the displacement's angle harmonics, times -Omega^2: A_k / k^2
    phase = np.random.default_rng(12345).uniform(0.0, 2.0 * math.pi, nmax)
    c_mesh = amplitude * n / (n * z) ** 2 * np.exp(1j * phase)  # orders n z
    c_imp = np.zeros(0, dtype=complex)
    if impulse:
        k = np.arange(1, 401, dtype=float)
        ck = impulse_width_rad / math.sqrt(math.pi) * np.exp(-((k * impulse_width_rad / 2.0) ** 2))
        c_imp = impulse * ck / k**2 * np.exp(-1j * k)  # orders k: cos(k (theta - 1))

    def theta(t):
        return om * t + 0.5 * alpha * t * t

    def disp(t):
        th = theta(t)
        series = _cos_series(th, c_mesh, z) + (_cos_series(th, c_imp, 1) if c_imp.size else 0.0)
        return -series / (om + alpha * t) ** 2

    return AnalyticRecord({name: disp, "angle": theta}, span, {name: "m", "angle": "rad"})

"""What an accelerometer and a data-acquisition system record: the measurement chain.

``docs/model/dynamics.md`` section 13. From a simulation with a dense record of the sensor point's
displacement (:mod:`dynamics.dense`), :func:`measure` produces the acceleration a DAQ would record:

1. the displacement ``u(t)`` of the sensor point (e.g. ``y1`` for the pinion bearing acceleration
   ``ay1``) sampled at the internal rate ``f_int = M f_s`` from the dense output;
2. optionally the transmission path to the housing (single-DOF transmissibility);
3. the anti-alias low-pass with the second derivative inside (``g = D2 * h``,
   :func:`dynamics.filters.design_antialias`) and decimation by ``M`` to the DAQ rate ``f_s`` (the
   first folding frequency ``f_s / 2`` lies in the stop band, attenuated >= ``A`` dB);
4. the background: the sensor's own spectral noise density and the rest of the machine (a broadband
   vibration level of a machine in good condition), or an SNR;
5. the ADC: full-scale range (clipping counted) and resolution (quantisation).

The record comes with margins of ``margin`` samples before and after (the order tracking's
interpolation kernel reads them); the measured record proper has the time axis of the simulation.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np
from scipy.signal import upfirdn

from dynamics.filters import AntiAliasFilter, SdofPath, design_antialias, interpolation_kernel
from dynamics.internal_record import InternalRecord
from dynamics.noise import seed_from
from itvms.errors import ConfigError

__all__ = [
    "G0",
    "ISO_BAND_HZ",
    "SensorChain",
    "Measurement",
    "machine_background_density",
    "measure",
    "measure_channel",
    "filtered_stream",
    "digitise",
    "displacement_channel",
    "auto_range",
]

#: standard acceleration of gravity, m/s^2 (ISO 80000-3)
G0 = 9.80665
#: band of the broadband vibration severity of ISO 10816-1:1995 / ISO 20816-1:2016, Hz
ISO_BAND_HZ = (10.0, 1000.0)
#: accelerations a sensor can measure (each the second derivative of a recorded displacement channel)
_DISPLACEMENT = ("ay1", "ax1", "ay2", "ax2", "dte_acceleration")


def machine_background_density(velocity_rms: float, band: tuple[float, float] = ISO_BAND_HZ) -> float:
    """Flat acceleration spectral density ``S_a`` ((m/s^2)/sqrt(Hz), one-sided) whose velocity RMS over
    ``band`` is ``velocity_rms`` (m/s).

    A white acceleration ``S_a`` has the velocity density ``S_a / (2 pi f)``, so
    ``v^2 = S_a^2 (1/f1 - 1/f2) / (4 pi^2)`` and ``S_a = 2 pi v / sqrt(1/f1 - 1/f2)``.

    Parameters
    ----------
    velocity_rms : float
        Velocity RMS over ``band``, m/s.
    band : tuple of float
        Frequency band, Hz.

    Returns
    -------
    float
        S_a, (m/s^2)/sqrt(Hz).
    """
    f1, f2 = band
    if not (0.0 < f1 < f2):
        raise ConfigError(f"background band must satisfy 0 < f1 < f2 Hz; got {band!r}")
    if not (math.isfinite(velocity_rms) and velocity_rms >= 0.0):
        raise ConfigError(f"sensor.machine_velocity_mm_s must be >= 0; got {velocity_rms * 1e3!r} mm/s")
    return 2.0 * math.pi * velocity_rms / math.sqrt(1.0 / f1 - 1.0 / f2)


@dataclass(frozen=True)
class SensorChain:
    """Settings of the measurement chain, SI (from the ``[sensor]`` config section).

    Attributes
    ----------
    signal : str
        Acceleration measured: ``"auto"`` (``ay1`` for 6/8dof, ``dte_acceleration`` for 1dof) or one
        of ``ay1``, ``ax1``, ``ay2``, ``ax2``, ``dte_acceleration``.
    oversample : int
        Internal rate / DAQ rate (2..64).
    antialias_passband_ratio, antialias_stopband_ratio : float
        Anti-alias pass- and stop-band edges as fractions of the DAQ rate.
    antialias_attenuation_dB : float
        Anti-alias stop-band attenuation, dB (>= 80).
    noise_floor_m_s2_rtHz : float
        Spectral noise density of the accelerometer, (m/s^2)/sqrt(Hz), one-sided, flat.
    machine_velocity_m_s : float
        Broadband velocity RMS of the rest of the machine over 10-1000 Hz, m/s (0 = none); enters as a
        flat acceleration density (:func:`machine_background_density`).
    snr_dB : float or None
        If given, the background is white noise at this SNR instead of the two densities.
    range_m_s2 : float
        ADC (and sensor) range ``+-range_m_s2``, m/s^2; 0 = auto: the smallest range of the 1-2-5
        series (in g) that holds 1.25 times the peak of the signal at the sensor (simulated
        acceleration, or filtered signal plus background, whichever is larger; :func:`auto_range`).
    adc_bits : int
        ADC resolution, bits (8..32); quantisation step ``2 range_m_s2 / 2^bits``.
    path : {"none", "sdof"}
        Transmission path from the bearing to the housing sensor.
    path_frequency_hz, path_damping_ratio : float
        Natural frequency, Hz, and damping ratio of the ``"sdof"`` path.
    seed : int
        Base seed of the background (mixed with the record's key, :func:`dynamics.noise.seed_from`).
    """

    signal: str = "auto"
    oversample: int = 8
    antialias_passband_ratio: float = 0.4
    antialias_stopband_ratio: float = 0.5
    antialias_attenuation_dB: float = 100.0
    noise_floor_m_s2_rtHz: float = 4.9e-5
    machine_velocity_m_s: float = 0.71e-3
    snr_dB: float | None = None
    range_m_s2: float = 0.0
    adc_bits: int = 24
    path: str = "none"
    path_frequency_hz: float = 3000.0
    path_damping_ratio: float = 0.05
    seed: int = 0

    def __post_init__(self) -> None:
        if self.signal != "auto" and self.signal not in _DISPLACEMENT:
            raise ConfigError(
                f"sensor.signal must be 'auto' or one of {', '.join(map(repr, _DISPLACEMENT))}; "
                f"got {self.signal!r}"
            )
        if self.path not in ("none", "sdof"):
            raise ConfigError(f"sensor.path must be 'none' or 'sdof'; got {self.path!r}")
        for name, v, lo, hi in (
            ("sensor.noise_floor_m_s2_rtHz", self.noise_floor_m_s2_rtHz, 0.0, 1e3),
            ("sensor.machine_velocity_mm_s (in m/s)", self.machine_velocity_m_s, 0.0, 10.0),
            ("sensor.range_m_s2", self.range_m_s2, 0.0, 1e9),
        ):
            if not (isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi):
                raise ConfigError(f"{name} must be in [{lo:g}, {hi:g}]; got {v!r}")
        if self.snr_dB is not None and not (-40.0 <= self.snr_dB <= 200.0):
            raise ConfigError(f"sensor.snr_dB must be in [-40, 200] dB; got {self.snr_dB!r}")
        if not (isinstance(self.adc_bits, int) and 8 <= self.adc_bits <= 32):
            raise ConfigError(f"sensor.adc_bits must be an integer in [8, 32]; got {self.adc_bits!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"sensor.seed must be a non-negative integer; got {self.seed!r}")

    # ------------------------------------------------------------------ derived settings
    def signal_for(self, model: str) -> str:
        """The measured acceleration of a model (``"auto"`` resolved)."""
        if self.signal == "auto":
            return "dte_acceleration" if model == "1dof" else "ay1"
        if model == "1dof" and self.signal != "dte_acceleration":
            raise ConfigError(
                f"sensor.signal {self.signal!r} needs a 6dof/8dof model; the 1dof model has dte_acceleration"
            )
        return self.signal

    @property
    def background_density(self) -> float:
        """Combined flat background density ``sqrt(S_sensor^2 + S_machine^2)``, (m/s^2)/sqrt(Hz)."""
        return math.hypot(self.noise_floor_m_s2_rtHz, machine_background_density(self.machine_velocity_m_s))

    def antialias(self, fs: float) -> AntiAliasFilter:
        """The anti-alias design for the DAQ rate ``fs`` Hz (cached per rate)."""
        return _design(
            fs,
            self.oversample,
            self.antialias_passband_ratio,
            self.antialias_stopband_ratio,
            self.antialias_attenuation_dB,
        )

    def kernel(self, fs: float):
        """The order tracking's interpolation kernel for ``fs``."""
        return interpolation_kernel(
            fs, self.antialias_passband_ratio, self.antialias_stopband_ratio, self.antialias_attenuation_dB
        )

    def margin(self, fs: float) -> int:
        """DAQ samples recorded before and after the record (the interpolation kernel's reach + 2)."""
        return self.kernel(fs).half_width + 2

    def pad_s(self, fs: float) -> float:
        """Dense record needed before and after the record, s: anti-alias delay, margin, path settling."""
        aa = self.antialias(fs)
        pad = (self.margin(fs) + 2) / fs + (aa.delay + aa.oversample) / aa.internal_rate
        if self.path == "sdof":
            pad += 8.0 / (self.path_damping_ratio * 2.0 * math.pi * self.path_frequency_hz)
        return pad

    def simulate_options(self, model: str, fs: float) -> dict[str, Any]:
        """The options :func:`dynamics.integrate.simulate` needs for this chain (dense record)."""
        return {"dense_signals": (self.signal_for(model),), "dense_pad_s": self.pad_s(fs)}

    def with_(self, **changes: Any) -> SensorChain:
        """Copy with some settings replaced (validated)."""
        return replace(self, **changes)

    def describe(self, fs: float) -> dict[str, Any]:
        """JSON record of the chain at the DAQ rate ``fs`` (what every output records)."""
        rec = asdict(self)
        rec["background"] = (
            {"snr_dB": self.snr_dB}
            if self.snr_dB is not None
            else {
                "sensor_density_m_s2_rtHz": self.noise_floor_m_s2_rtHz,
                "machine_density_m_s2_rtHz": machine_background_density(self.machine_velocity_m_s),
                "total_density_m_s2_rtHz": self.background_density,
                "rms_m_s2": self.background_density * math.sqrt(0.5 * fs),
            }
        )
        rec["daq_rate_hz"] = float(fs)
        rec["antialias"] = self.antialias(fs).describe()
        k = self.kernel(fs)
        rec["order_tracking"] = {
            "tachometer": "once per revolution of the angle gear (angle 0 of the table)",
            "interpolation": "Kaiser-windowed sinc",
            "half_width_samples": k.half_width,
            "cutoff_hz": k.cutoff_hz,
        }
        return rec


_DESIGNS: dict[tuple, AntiAliasFilter] = {}


def _design(fs: float, m: int, p: float, s: float, a: float) -> AntiAliasFilter:
    key = (float(fs), int(m), float(p), float(s), float(a))
    f = _DESIGNS.get(key)
    if f is None:
        if len(_DESIGNS) > 32:
            _DESIGNS.clear()
        f = _DESIGNS[key] = design_antialias(fs, m, p, s, a)
    return f


@dataclass(frozen=True, eq=False)
class Measurement:
    """One measured record.

    Attributes
    ----------
    signal, unit : str
        Measured acceleration (name of the simulated signal) and its unit (``m/s^2``).
    fs : float
        DAQ rate, Hz.
    stream : ndarray
        Samples at ``t = (k - margin) / fs``, ``k = 0 .. N + 2 margin - 1`` (record time axis).
    margin : int
        Samples before and after the record proper.
    clean : ndarray
        The same stream before the background and the ADC (filtered, noiseless).
    chain : dict
        :meth:`SensorChain.describe` plus the record's figures (noise RMS, clipped samples).
    warnings : list of str
        Clipping, overload, short pre-roll.
    """

    signal: str
    unit: str
    fs: float
    stream: np.ndarray
    margin: int
    clean: np.ndarray
    chain: dict[str, Any]
    warnings: list[str] = field(default_factory=list)

    @property
    def x(self) -> np.ndarray:
        """The record proper (the simulation's time axis ``k / fs``)."""
        return self.stream[self.margin : self.stream.size - self.margin]

    @property
    def t(self) -> np.ndarray:
        return np.arange(self.x.size) / self.fs

    @property
    def t0(self) -> float:
        """Time of ``stream[0]``, s."""
        return -self.margin / self.fs


def displacement_channel(result, chain: SensorChain) -> str:
    """Name of the dense channel of the measured signal in ``result.dense`` (the acceleration's name:
    the channel holds its displacement, :func:`dynamics.dense.channels_for`).

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The simulation (SI).
    chain : SensorChain
        The measurement chain.

    Returns
    -------
    str
        The channel name.
    """
    return chain.signal_for(result.params.model)


#: internal samples of the measurement chain sampled and filtered at once: a long record is processed
#: in blocks of this size (multiples of the oversampling factor), so the memory of the internal record
#: (``f_int = M f_s``, e.g. 409.6 kHz) stays bounded whatever the duration
INTERNAL_BLOCK = 1 << 18


def decimate_blocks(g: np.ndarray, M: int, blocks, n_in: int, k0: int, n_out: int) -> np.ndarray:
    """``upfirdn(g, u, 1, M)[k0 : k0 + n_out]`` of a long input ``u`` (``n_in`` samples) given block
    by block: ``blocks(i0, i1)`` returns ``u[i0:i1]``, called once per block in increasing order (a
    recursive stage before the FIR may keep its state between calls).

    Output ``k`` is ``sum_j g[j] u[k M - j]`` (``u = 0`` outside ``[0, n_in)``): each block is
    filtered with the last ``ceil((len(g) - 1) / M) M`` samples of the previous one in front (zeros
    before the first), so every output sees the same taps and samples as in the one-shot filter.

    Parameters
    ----------
    g : numpy.ndarray
        FIR taps.
    M : int
        Decimation factor.
    blocks : callable
        ``blocks(i0, i1) -> u[i0:i1]``.
    n_in : int
        Input samples.
    k0, n_out : int
        First output and number of outputs.

    Returns
    -------
    numpy.ndarray
        ``(n_out,)`` outputs (unit of ``g * u``).
    """
    P = -(-(g.size - 1) // M)  # outputs of a block that reach back into the previous one
    T = P * M
    B = max(M, INTERNAL_BLOCK // M * M)
    out = np.empty(n_out)
    tail = np.zeros(T)
    k_end = k0 + n_out
    for s in range(0, n_in, B):
        if s // M >= k_end:
            break
        e = min(s + B, n_in)
        x = np.concatenate([tail, blocks(s, e)])
        # outputs whose newest sample k M lies in [s, s + B): k = s / M ... ; x[0] is u[s - T]
        ka = s // M
        kb = (s + B) // M if e < n_in else -(-(n_in + g.size - 1) // M)
        lo, hi = max(ka, k0), min(kb, k_end)
        if hi > lo:
            y = upfirdn(g, x, 1, M)
            out[lo - k0 : hi - k0] = y[lo - ka + P : hi - ka + P]
        tail = x[x.size - T :] if T else x[:0]
    return out


def measure(result, chain: SensorChain | None = None, key: str = "record") -> Measurement:
    """The measured record of a simulation (``result.dense`` must hold the sensor's channel).

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        Simulated with ``**chain.simulate_options(model, rate)``.
    chain : SensorChain, optional
        Default :class:`SensorChain()`.
    key : str
        Text key of the record; with ``chain.seed`` it fixes the background realisation.

    Returns
    -------
    Measurement
        The measured record (m/s^2 at the DAQ rate) and how it was made.
    """
    chain = chain or SensorChain()
    name = displacement_channel(result, chain)
    dense = result.dense
    if dense is None or name not in dense.units:
        raise ConfigError(
            f"measure: the simulation has no dense record of {name!r}; simulate with "
            "**SensorChain.simulate_options(model, rate_hz)"
        )
    peak = float(np.max(np.abs(result[name]))) if name in result.signals_ else 0.0
    return measure_channel(dense, name, float(result.rate_hz), result.t.size, chain, key, peak=peak)


def filtered_stream(
    source, name: str, fs: float, n: int, chain: SensorChain
) -> tuple[np.ndarray, int, list[str]]:
    """Stages 1-3 of the chain: the noiseless acceleration at the DAQ rate, ``n + 2 margin``
    samples at ``(k - margin) / fs`` (arguments as :func:`measure_channel`).

    Parameters
    ----------
    source : DenseRecord
        Dense displacement record (m; time in s).
    name : str
        The measured acceleration.
    fs : float
        DAQ rate, Hz.
    n : int
        Samples of the record proper.
    chain : SensorChain
        The measurement chain.

    Returns
    -------
    tuple
        ``(clean, margin, warnings)``: acceleration m/s^2, margin samples, the warning texts.
    """
    aa = chain.antialias(fs)
    M, D = aa.oversample, aa.delay
    m = chain.margin(fs)
    i0 = m * M + D + (-2 * D) % M  # internal index of record time 0; (i0 + D) % M == 0
    n_int = i0 + (n - 1 + m) * M + D + 1
    rec = InternalRecord(source, name, -i0 / aa.internal_rate, n_int, aa.internal_rate)
    path = (
        SdofPath(aa.internal_rate, chain.path_frequency_hz, chain.path_damping_ratio)
        if chain.path == "sdof"
        else None
    )

    def blocks(j0: int, j1: int) -> np.ndarray:
        u = rec.block(j0, j1)
        return u if path is None else path(u)

    # out[k] = sum_j g[j] u[k M - j], centred on u[k M - D]; stream sample k sits at i0 + (k - m) M
    n0 = (i0 - m * M + D) // M
    return decimate_blocks(aa.acceleration, M, blocks, n_int, n0, n + 2 * m), m, rec.warnings


def digitise(
    clean: np.ndarray, margin: int, fs: float, chain: SensorChain, key: str, name: str, *, peak: float = 0.0
) -> Measurement:
    """Stages 4-5 of the chain: background and ADC on the filtered stream ``clean`` (its record
    proper ``clean[margin:-margin]``); ``peak`` the unfiltered acceleration's peak, m/s^2.

    Parameters
    ----------
    clean : numpy.ndarray
        Filtered acceleration at the DAQ rate, m/s^2, with margins.
    margin : int
        Margin samples on each side.
    fs : float
        DAQ rate, Hz.
    chain : SensorChain
        The measurement chain.
    key : str
        Seed key of the background.
    name : str
        The measured acceleration.
    peak : float
        Peak of the unfiltered acceleration, m/s^2.

    Returns
    -------
    Measurement
        The measured record, m/s^2.
    """
    m = margin
    n = clean.size - 2 * m
    noise, noise_rec = _background(clean[m : m + n], clean.size, fs, chain, key)
    analog = clean + noise
    peak = max(float(peak), float(np.max(np.abs(analog))))
    fsr = chain.range_m_s2 or auto_range(peak)
    x, clipped = _adc(analog, fsr, chain.adc_bits)
    n_clip = int(np.count_nonzero(clipped[m : m + n]))
    warns = []
    if n_clip:
        warns.append(
            f"measurement: {n_clip} of {n} samples clipped at the ADC range +-{fsr:.6g} m/s^2 "
            "(raise sensor.range_m_s2, or 0 = auto)"
        )
    if peak > fsr:
        warns.append(
            f"measurement: the {name} at the sensor peaks at {peak:.6g} m/s^2, above the sensor range "
            f"+-{fsr:.6g} m/s^2 (overload)"
        )
    rec = chain.describe(fs)
    rec.update(
        signal=name,
        key=key,
        range_m_s2=fsr,
        lsb_m_s2=2.0 * fsr / 2.0**chain.adc_bits,
        noise_rms_m_s2=noise_rec,
        clipped_samples=n_clip,
        record_rms_m_s2=float(np.std(x[m : m + n])),
    )
    return Measurement(name, "m/s^2", fs, x, m, clean, rec, warns)


def measure_channel(
    source, name: str, fs: float, n: int, chain: SensorChain, key: str, *, peak: float = 0.0
) -> Measurement:
    """The measured record of ``n`` samples at ``fs`` Hz from a dense displacement channel.

    Parameters
    ----------
    source : DenseRecord or any object with ``sample(t, name)``, ``span`` and ``units``
        The displacement of the sensor point (the channel of the acceleration ``name``), m, on the
        record's time axis (record time 0 = first DAQ sample).
    name : str
        The measured acceleration (and the channel's name).
    fs : float
        DAQ rate, Hz.
    n : int
        Samples of the record proper.
    chain : SensorChain
    key : str
        Seed key of the background.
    peak : float
        Peak of the unfiltered acceleration, m/s^2 (overload check, auto range).

    Returns
    -------
    Measurement
        The measured record, m/s^2 at ``fs``.
    """
    clean, m, warns = filtered_stream(source, name, fs, n, chain)
    meas = digitise(clean, m, fs, chain, key, name, peak=peak)
    meas.warnings[:0] = warns
    return meas


def _background(
    x_rec: np.ndarray, n: int, fs: float, chain: SensorChain, key: str
) -> tuple[np.ndarray, float]:
    """Seeded white Gaussian background over the stream (length ``n``) and its RMS on the record."""
    rng = np.random.Generator(np.random.PCG64(seed_from(key, chain.seed)))
    g = rng.standard_normal(n)
    if chain.snr_dB is not None:
        px = float(np.var(x_rec))
        pg = float(np.mean((g - g.mean()) ** 2))
        sigma = math.sqrt(px * 10.0 ** (-chain.snr_dB / 10.0) / pg) if pg > 0.0 else 0.0
    else:
        sigma = chain.background_density * math.sqrt(0.5 * fs)
    return sigma * g, sigma


def auto_range(peak: float) -> float:
    """The smallest range of the 1-2-5 series in g (1, 2, 5, 10, 20, ... g) holding ``1.25 peak``, m/s^2.

    Parameters
    ----------
    peak : float
        Peak acceleration, m/s^2.

    Returns
    -------
    float
        The range, m/s^2.
    """
    need = max(1.25 * abs(peak), 1e-9) / G0
    decade = 10.0 ** math.floor(math.log10(need))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * decade >= need * (1.0 - 1e-12):
            return m * decade * G0
    return 10.0 * decade * G0  # pragma: no cover - the loop always returns


def _adc(x: np.ndarray, fsr: float, bits: int) -> tuple[np.ndarray, np.ndarray]:
    """Clip to ``+-fsr`` and quantise (mid-tread, step ``2 fsr / 2^bits``)."""
    clipped = np.abs(x) > fsr
    lsb = 2.0 * fsr / 2.0**bits
    y = np.round(np.clip(x, -fsr, fsr) / lsb) * lsb
    return y, clipped

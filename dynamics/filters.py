"""Digital filters of the measurement chain: anti-alias low-pass with the double differentiation,
single-DOF transmission path, band-limited (windowed-sinc) interpolation kernel.

Equations and design rules: ``docs/model/dynamics.md`` section 13.

* **Anti-alias low-pass** ``h``: linear-phase FIR at the internal rate ``f_int = M f_s`` (``M`` the
  oversampling factor, ``f_s`` the DAQ rate), Kaiser window design (Kaiser 1974; Oppenheim & Schafer,
  *Discrete-Time Signal Processing*, 3rd ed. 2010, section 7.6): pass-band edge ``f_p``, stop-band
  edge ``f_st``, stop-band attenuation ``A`` dB; ``scipy.signal.kaiserord`` gives the length and
  ``beta``, ``scipy.signal.firwin`` the taps with the cut-off ``(f_p + f_st) / 2``. The attenuation
  the taps reach is measured on a dense frequency grid and the length grown until it is ``>= A``.
* **Double differentiation** ``D2``: the central difference of order ``2p`` for the second
  derivative (weights from the Taylor conditions ``sum_j c_j j^k = 2 delta_k2``, Fornberg 1988,
  *Math. Comp.* 51, 699-706), divided by ``T^2``; its response is ``-(omega/T)^2 (1 + O(omega^(2p)))``.
  Differentiation and low-pass filtering are linear and time invariant, so they commute: the chain
  filters the smooth displacement with ``g = D2 * h`` instead of sampling the acceleration, whose
  jumps at the contact transitions have no band limit.
* **Transmission path** (optional): single-DOF base-excitation transmissibility
  ``H(s) = (2 zeta w_n s + w_n^2) / (s^2 + 2 zeta w_n s + w_n^2)`` (e.g. Rao, *Mechanical
  Vibrations*, 6th ed. 2017, section 3.6), discretised by the bilinear transform pre-warped at
  ``w_n``.
* **Band-limited interpolation**: the ideal (sinc) reconstruction kernel with cut-off ``f_c`` times a
  Kaiser window of half-width ``K`` samples (Smith, *Digital Audio Resampling*, 2002; the kernel of
  ``resample``-type converters), used by the order tracking to read the DAQ record at the times of
  equal angle increments.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.signal import bilinear, firwin, freqz, kaiser_beta, kaiserord, lfilter, lfilter_zi
from scipy.special import i0

from itvms.errors import ConfigError

__all__ = [
    "AntiAliasFilter",
    "design_antialias",
    "second_derivative_weights",
    "sdof_path",
    "SdofPath",
    "InterpolationKernel",
    "interpolation_kernel",
]


def second_derivative_weights(p: int) -> np.ndarray:
    """Weights ``c_{-p..p}`` of the central difference of order ``2p`` for the second derivative
    (``f''(0) ~ sum_j c_j f(j) / T^2``), from ``sum_j c_j j^k = 2 delta_{k,2}``, ``k = 0..2p``.

    Parameters
    ----------
    p : int
        Half-width of the stencil.

    Returns
    -------
    numpy.ndarray
        The ``2p + 1`` weights (dimensionless).
    """
    if not (isinstance(p, int) and 1 <= p <= 10):
        raise ConfigError(f"finite-difference half-width p must be an integer in [1, 10]; got {p!r}")
    j = np.arange(-p, p + 1, dtype=float)
    V = np.vander(j, 2 * p + 1, increasing=True).T  # V[k, i] = j_i^k
    b = np.zeros(2 * p + 1)
    b[2] = 2.0
    c = np.linalg.solve(V, b)
    return 0.5 * (c + c[::-1])  # exact symmetry (round-off)


@dataclass(frozen=True, eq=False)
class AntiAliasFilter:
    """The designed anti-alias stage (all frequencies in Hz).

    Attributes
    ----------
    fs, oversample : float, int
        DAQ rate and the factor ``M`` of the internal rate ``f_int = M fs``.
    passband_hz, stopband_hz, cutoff_hz : float
        Edges and the -6 dB cut-off of the low-pass.
    attenuation_db : float
        Requested stop-band attenuation.
    achieved_db, ripple_db : float
        Minimum attenuation measured over the stop band (``f >= stopband_hz``, to ``f_int / 2``) and the
        peak deviation of the pass band from 0 dB.
    lowpass : ndarray
        Taps of ``h`` (odd length, symmetric, unit DC gain).
    acceleration : ndarray
        Taps of ``g = D2 * h`` (displacement in, acceleration out, 1/s^2 included).
    """

    fs: float
    oversample: int
    passband_hz: float
    stopband_hz: float
    cutoff_hz: float
    attenuation_db: float
    achieved_db: float
    ripple_db: float
    lowpass: np.ndarray
    acceleration: np.ndarray

    @property
    def internal_rate(self) -> float:
        return self.fs * self.oversample

    @property
    def delay(self) -> int:
        """Group delay of ``g`` in internal samples (``(len - 1) / 2``)."""
        return (self.acceleration.size - 1) // 2

    def acceleration_response(self, f) -> np.ndarray:
        """``|G(f)| / (2 pi f)^2``: the gain of the chain on an acceleration harmonic at ``f`` Hz
        (1 in the pass band, ``<= 10^(-A/20)`` beyond the stop-band edge)."""
        f = np.atleast_1d(np.asarray(f, dtype=float))
        _, G = freqz(self.acceleration, worN=f, fs=self.internal_rate)
        w2 = (2.0 * math.pi * f) ** 2
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(w2 > 0.0, np.abs(G) / w2, 1.0)

    def describe(self) -> dict:
        """JSON record of the design."""
        return {
            "type": "linear-phase FIR, Kaiser window, with the second derivative (central difference)",
            "internal_rate_hz": self.internal_rate,
            "oversample": self.oversample,
            "passband_hz": self.passband_hz,
            "stopband_hz": self.stopband_hz,
            "cutoff_hz": self.cutoff_hz,
            "attenuation_db": self.attenuation_db,
            "achieved_attenuation_db": self.achieved_db,
            "passband_ripple_db": self.ripple_db,
            "taps": int(self.acceleration.size),
        }


def _measure(taps: np.ndarray, fs_int: float, f_pass: float, f_stop: float) -> tuple[float, float]:
    f_p = np.linspace(0.0, f_pass, 512)
    f_s = np.linspace(f_stop, 0.5 * fs_int, 8192)
    _, Hp = freqz(taps, worN=f_p, fs=fs_int)
    _, Hs = freqz(taps, worN=f_s, fs=fs_int)
    achieved = -20.0 * math.log10(max(float(np.max(np.abs(Hs))), 1e-300))
    ripple = float(np.max(np.abs(20.0 * np.log10(np.abs(Hp)))))
    return achieved, ripple


def design_antialias(
    fs: float,
    oversample: int = 8,
    passband_ratio: float = 0.4,
    stopband_ratio: float = 0.5,
    attenuation_db: float = 100.0,
    fd_order: int = 12,
) -> AntiAliasFilter:
    """Design the anti-alias stage for the DAQ rate ``fs`` (Hz).

    Parameters
    ----------
    fs : float
        DAQ rate, Hz (> 0).
    oversample : int
        Internal rate ``oversample * fs`` (2..64).
    passband_ratio, stopband_ratio : float
        Pass- and stop-band edges as fractions of ``fs`` (``0 < pass < stop <= oversample / 2``);
        the default stop band starts at the folding frequency ``fs / 2``.
    attenuation_db : float
        Stop-band attenuation, dB (>= 80).
    fd_order : int
        Order ``2p`` of the central difference (even, 2..20).

    Returns
    -------
    AntiAliasFilter
        Rates (Hz), band edges (Hz), the low-pass FIR taps and the achieved attenuation and ripple (dB).
    """
    if not (isinstance(fs, int | float) and math.isfinite(fs) and fs > 0.0):
        raise ConfigError(f"DAQ rate must be in (0, inf) Hz; got {fs!r}")
    if not (isinstance(oversample, int) and 2 <= oversample <= 64):
        raise ConfigError(f"sensor.oversample must be an integer in [2, 64]; got {oversample!r}")
    if not (0.0 < passband_ratio < stopband_ratio <= 0.5 * oversample):
        raise ConfigError(
            "sensor.antialias_passband_ratio and antialias_stopband_ratio must satisfy 0 < pass < stop <= "
            f"oversample / 2; got {passband_ratio!r}, {stopband_ratio!r}"
        )
    if not (80.0 <= attenuation_db <= 200.0):
        raise ConfigError(f"sensor.antialias_attenuation_dB must be in [80, 200]; got {attenuation_db!r}")
    fs_int = fs * oversample
    f_pass, f_stop = passband_ratio * fs, stopband_ratio * fs
    width = (f_stop - f_pass) / (0.5 * fs_int)
    n, beta = kaiserord(attenuation_db, width)
    n += 1 - n % 2
    cutoff = 0.5 * (f_pass + f_stop)
    for extra in range(1, 41):
        h = firwin(n, cutoff, window=("kaiser", beta), fs=fs_int)
        achieved, ripple = _measure(h, fs_int, f_pass, f_stop)
        if achieved >= attenuation_db:
            break
        n += 2  # longer and a little stronger until the measured attenuation holds
        beta = kaiser_beta(attenuation_db + extra)
    else:  # pragma: no cover - the Kaiser estimate is within a few taps
        raise ConfigError(f"anti-alias design did not reach {attenuation_db} dB (got {achieved:.1f} dB)")
    c = second_derivative_weights(fd_order // 2)
    g = np.convolve(h, c) * fs_int * fs_int
    return AntiAliasFilter(
        fs=float(fs),
        oversample=int(oversample),
        passband_hz=f_pass,
        stopband_hz=f_stop,
        cutoff_hz=cutoff,
        attenuation_db=float(attenuation_db),
        achieved_db=achieved,
        ripple_db=ripple,
        lowpass=h,
        acceleration=g,
    )


class SdofPath:
    """The single-DOF transmissibility with natural frequency ``fn`` Hz and damping ratio ``zeta`` at
    the rate ``fs`` Hz (bilinear transform pre-warped at ``fn``), applied to a stream block by block:
    the filter starts in the steady state of the first sample and keeps its state between calls, so
    the blocks give the samples of one call on the whole stream."""

    def __init__(self, fs: float, fn: float, zeta: float) -> None:
        if not (0.0 < fn < 0.5 * fs):
            raise ConfigError(f"sensor.path_frequency_hz must be in (0, {0.5 * fs:g}) Hz; got {fn!r}")
        if not (0.0 < zeta <= 1.0):
            raise ConfigError(f"sensor.path_damping_ratio must be in (0, 1]; got {zeta!r}")
        wn = 2.0 * fs * math.tan(math.pi * fn / fs)  # pre-warped
        self.b, self.a = bilinear([2.0 * zeta * wn, wn * wn], [1.0, 2.0 * zeta * wn, wn * wn], fs=fs)
        self._zi: np.ndarray | None = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """The next block of the filtered stream."""
        if x.size == 0:
            return np.empty(0)
        if self._zi is None:
            self._zi = lfilter_zi(self.b, self.a) * x[0]
        y, self._zi = lfilter(self.b, self.a, x, zi=self._zi)
        return y


def sdof_path(x: np.ndarray, fs: float, fn: float, zeta: float) -> np.ndarray:
    """``x`` (uniform at ``fs`` Hz) through the single-DOF transmissibility with natural frequency
    ``fn`` Hz and damping ratio ``zeta`` (bilinear transform pre-warped at ``fn``); the filter starts
    in the steady state of the first sample (:class:`SdofPath` on the whole record).

    Parameters
    ----------
    x : numpy.ndarray
        Input samples (any unit).
    fs : float
        Sampling rate, Hz.
    fn : float
        Natural frequency, Hz.
    zeta : float
        Damping ratio.

    Returns
    -------
    numpy.ndarray
        The filtered signal (unit of ``x``).
    """
    return SdofPath(fs, fn, zeta)(x)


@dataclass(frozen=True, eq=False)
class InterpolationKernel:
    """Kaiser-windowed sinc for band-limited interpolation of a record at rate ``fs``.

    ``h(tau) = (2 f_c / fs) sinc(2 f_c tau) w(tau fs / K)``, ``w`` the Kaiser window of ``beta`` on
    ``|tau fs| <= K`` (``I0`` from Cephes through :func:`scipy.special.i0`); each interpolated value
    is normalised by the sum of its weights (exact DC). :meth:`weights` reads ``h`` from a table of
    :data:`KERNEL_PHASES` fractional offsets per sample, linearly interpolated between them (Smith &
    Gossett 1984, *A flexible sampling-rate conversion method*, ICASSP: the table-lookup form of the
    resamplers), instead of evaluating the Bessel function and the sine for every weight.
    """

    fs: float
    cutoff_hz: float
    half_width: int
    beta: float

    def exact_weights(self, d: np.ndarray) -> np.ndarray:
        """Weights of the samples ``i0 - K + 1 ... i0 + K`` for fractional offsets ``d`` in [0, 1]
        from sample ``i0``, ``h`` evaluated directly (array (len(d), 2K), rows summing to 1)."""
        return _normalised(self._kernel(np.asarray(d, dtype=float)))

    def _kernel(self, d: np.ndarray) -> np.ndarray:
        K = self.half_width
        j = np.arange(-K + 1, K + 1, dtype=float)
        tau = j[None, :] - d[:, None]  # in samples
        r = np.clip(tau / K, -1.0, 1.0)
        w = i0(self.beta * np.sqrt(1.0 - r * r)) / i0(self.beta)
        fc = self.cutoff_hz / self.fs
        return 2.0 * fc * np.sinc(2.0 * fc * tau) * w

    @cached_property
    def _table(self) -> np.ndarray:
        """``h`` at the offsets ``j / KERNEL_PHASES``, ``j = 0 ... KERNEL_PHASES`` (rows)."""
        return self._kernel(np.arange(KERNEL_PHASES + 1) / KERNEL_PHASES)

    def weights(self, d: np.ndarray) -> np.ndarray:
        """Weights of the samples ``i0 - K + 1 ... i0 + K`` for fractional offsets ``d`` in [0, 1)
        from sample ``i0`` (array (len(d), 2K), rows summing to 1): the tabulated kernel, linear
        between its phases (each weight within 1e-8 of :meth:`exact_weights`, tested; the kernel's
        own image rejection is 1e-5 at 100 dB)."""
        x = np.asarray(d, dtype=float) * KERNEL_PHASES
        j = np.clip(np.floor(x).astype(np.int64), 0, KERNEL_PHASES - 1)
        f = (x - j)[:, None]
        T = self._table
        return _normalised(T[j] + f * (T[j + 1] - T[j]))

    def __call__(self, x: np.ndarray, u: np.ndarray, chunk: int = 4096) -> np.ndarray:
        """``x`` (uniform samples along its last axis; several records may be stacked) read at the
        fractional sample positions ``u`` (``K - 1 <= u <= x.shape[-1] - K - 1``)."""
        K = self.half_width
        u = np.asarray(u, dtype=float)
        L = x.shape[-1]
        if u.size and (u.min() < K - 1 or u.max() > L - K - 1):
            raise ConfigError(
                f"band-limited interpolation needs {K} samples on each side; positions "
                f"[{u.min():.3f}, {u.max():.3f}] of a record of {L}"
            )
        out = np.empty(x.shape[:-1] + (u.size,))
        offs = np.arange(-K + 1, K + 1)
        for a in range(0, u.size, chunk):
            uu = u[a : a + chunk]
            i0 = np.floor(uu).astype(np.int64)
            W = self.weights(uu - i0)
            out[..., a : a + chunk] = np.sum(W * x[..., i0[:, None] + offs[None, :]], axis=-1)
        return out


#: fractional offsets per sample at which :class:`InterpolationKernel` tabulates its kernel: the
#: linear interpolation between them errs by at most (1/L)^2/8 max|h''| (about 5e-9 of a weight)
KERNEL_PHASES = 8192


def _normalised(h: np.ndarray) -> np.ndarray:
    """Rows of ``h`` divided by their sums (the interpolation reproduces a constant exactly)."""
    return h / np.sum(h, axis=1, keepdims=True)


@functools.lru_cache(maxsize=16)
def interpolation_kernel(
    fs: float, passband_ratio: float = 0.4, stopband_ratio: float = 0.5, attenuation_db: float = 100.0
) -> InterpolationKernel:
    """The reconstruction kernel for a record at ``fs`` whose content ends at ``stopband_ratio fs``:
    pass band to ``passband_ratio fs``, images (``>= (1 - stopband_ratio) fs >= fs / 2``) rejected
    by ``attenuation_db`` (Kaiser's length estimate for the transition ``stop - pass``).

    Parameters
    ----------
    fs : float
        Sampling rate, Hz.
    passband_ratio, stopband_ratio : float
        Pass- and stop-band edges as fractions of ``fs``.
    attenuation_db : float
        Image rejection, dB.

    Returns
    -------
    InterpolationKernel
        The Kaiser-windowed sinc kernel (cut-off Hz, half-width in samples, Kaiser beta).
    """
    width = 2.0 * (stopband_ratio - passband_ratio)  # normalised to the Nyquist rate fs / 2
    n, beta = kaiserord(attenuation_db, width)
    K = max(4, (n + 1) // 2 + 1)
    return InterpolationKernel(
        fs=float(fs), cutoff_hz=0.5 * (passband_ratio + stopband_ratio) * fs, half_width=K, beta=beta
    )

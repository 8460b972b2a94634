"""Vibration condition indicators (pure functions; ``docs/model/dynamics.md`` section 9).

Definitions after Lebold, McClintic, Campbell, Byington & Maynard (2000), "Review of vibration analysis
methods for gearbox diagnostics and prognostics", Proc. 54th Meeting of the Society for Machinery
Failure Prevention Technology, pp. 623-634:

* statistics of the zero-mean signal: RMS, peak-to-peak, kurtosis (3 for a Gaussian), crest factor;
* time-synchronous average (TSA) over revolutions of the cracked gear, in the angle domain;
* difference signal ``d`` = TSA minus the regular meshing components (shaft order 1, mesh orders
  ``n z`` and their first-order sidebands ``n z +- 1``); residual signal ``r`` = TSA minus shaft
  order 1 and the mesh orders;
* ``FM0 = PP(TSA) / sum_n A(n z)``, ``FM4`` = kurtosis of ``d``, ``NA4`` = kurtosis of ``r``
  normalised by the (averaged) variance of the residuals of a run ensemble.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import resample

from itvms.docstrings import fill
from itvms.errors import ConfigError

__all__ = [
    "rms",
    "peak_to_peak",
    "kurtosis",
    "crest_factor",
    "spectrum",
    "spectral_markers",
    "time_synchronous_average",
    "difference_signal",
    "residual_signal",
    "fm0",
    "fm4",
    "na4",
    "nb4",
    "energy_ratio",
    "regular_signal",
    "indicators",
    "compare",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "signal": """\
x : array_like
    Signal samples (any unit).""",
    "tsa": """\
tsa : array_like
    Time-synchronous average over one revolution of the cracked gear (signal unit).
z : int
    Teeth of the cracked gear.""",
}


def _signal(x, name: str = "x") -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise ConfigError(f"{name} must be a 1-D signal of >= 2 samples; got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{name} must be finite; got NaN or inf")
    return a


@fill(_DOC)
def rms(x) -> float:
    """Root mean square of the zero-mean signal.

    Parameters
    ----------
    %(signal)s

    Returns
    -------
    rms : float
        RMS (unit of ``x``).
    """
    a = _signal(x)
    return float(np.sqrt(np.mean((a - a.mean()) ** 2)))


@fill(_DOC)
def peak_to_peak(x) -> float:
    """``max(x) - min(x)``.

    Parameters
    ----------
    %(signal)s

    Returns
    -------
    pp : float
        Peak-to-peak (unit of ``x``).
    """
    a = _signal(x)
    return float(a.max() - a.min())


@fill(_DOC)
def kurtosis(x) -> float:
    """Normalised fourth moment ``N sum (x - xbar)^4 / (sum (x - xbar)^2)^2`` (3 for a Gaussian).

    A constant signal has no defined kurtosis: returns 0.0.

    Parameters
    ----------
    %(signal)s

    Returns
    -------
    kurtosis : float
        Kurtosis (dimensionless).
    """
    a = _signal(x)
    d = a - a.mean()
    s2 = float(np.sum(d * d))
    if s2 == 0.0:
        return 0.0
    return float(a.size * np.sum(d**4) / s2**2)


@fill(_DOC)
def crest_factor(x) -> float:
    """``max |x - xbar| / RMS`` (0.0 for a constant signal).

    Parameters
    ----------
    %(signal)s

    Returns
    -------
    crest : float
        Crest factor (dimensionless).
    """
    a = _signal(x)
    d = a - a.mean()
    r = math.sqrt(float(np.mean(d * d)))
    return 0.0 if r == 0.0 else float(np.max(np.abs(d)) / r)


def spectrum(x, fs: float, *, window: str = "hann") -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum of the zero-mean signal.

    Parameters
    ----------
    x : array_like
        Signal (any unit U).
    fs : float
        Sampling rate, Hz.
    window : {"hann", "rect"}
        Window; amplitudes are corrected by the window's coherent gain, so a sinusoid of amplitude A
        on a bin shows A.

    Returns
    -------
    (f, A) : ndarrays
        Frequencies, Hz, and amplitudes, U.
    """
    a = _signal(x)
    if not (math.isfinite(fs) and fs > 0):
        raise ConfigError(f"fs must be in (0, inf) Hz; got {fs!r}")
    if window == "hann":
        w = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(a.size) / a.size)  # periodic Hann
    elif window == "rect":
        w = np.ones(a.size)
    else:
        raise ConfigError(f"window must be 'hann' or 'rect'; got {window!r}")
    X = np.fft.rfft((a - a.mean()) * w)
    A = 2.0 * np.abs(X) / np.sum(w)
    A[0] /= 2.0
    return np.fft.rfftfreq(a.size, 1.0 / fs), A


def spectral_markers(mesh_hz: float, shaft_hz: float, fmax: float, *, sidebands: int = 3) -> dict:
    """Frequencies of the mesh harmonics and their shaft-order sidebands up to ``fmax``, Hz.

    Returns ``{"harmonics": [n f_m], "sidebands": [n f_m +- j f_s for j = 1..sidebands]}``.

    Parameters
    ----------
    mesh_hz : float
        Mesh frequency f_m, Hz.
    shaft_hz : float
        Shaft frequency f_s, Hz.
    fmax : float
        Upper frequency, Hz.
    sidebands : int
        Sidebands on each side of a harmonic.

    Returns
    -------
    spectral_markers : dict
        ``{"harmonics": [...], "sidebands": [...]}``, Hz.
    """
    if not (mesh_hz > 0 and shaft_hz > 0 and fmax > 0):
        raise ConfigError(f"mesh_hz, shaft_hz, fmax must be > 0; got {mesh_hz!r}, {shaft_hz!r}, {fmax!r}")
    nmax = int(fmax // mesh_hz)
    harm = [n * mesh_hz for n in range(1, nmax + 1)]
    sb = sorted(
        h + s * j * shaft_hz
        for h in harm + [(nmax + 1) * mesh_hz]
        for j in range(1, sidebands + 1)
        for s in (-1, 1)
        if 0 < h + s * j * shaft_hz <= fmax
    )
    return {"harmonics": harm, "sidebands": sb}


def time_synchronous_average(x, angle, *, n_per_rev: int | None = None) -> tuple[np.ndarray, int]:
    """Time-synchronous average over complete revolutions of the cracked gear.

    The record is cut to the samples of its complete revolutions (counted from the first sample,
    with the angle signal) and averaged per revolution. When the samples per revolution are an
    integer (e.g. 51.2 kHz at 1200 rpm: 2560) and ``n_per_rev`` is not given, the samples are
    averaged as they are; otherwise the record is resampled to ``revs * n_per_rev`` points by
    Fourier (band-limited) interpolation. Both assume a constant speed within the record (the
    simulated speed fluctuation is ~1e-5); linear angle-domain interpolation is avoided because it
    attenuates the mesh-mode ringing by several percent at typical rates. When the mean angle step of
    the last tenth of the record differs from the first tenth's by more than 0.1 % (a run-up), the signal is instead resampled in the angle
    domain at ``n_per_rev`` equal angle steps per revolution (default: the power of two >= the
    samples per revolution at the slowest speed) by a cubic spline through ``(theta_k, x_k)``
    (order tracking, e.g. Fyfe & Munck 1997, *Mech. Syst. Signal Process.* 11(2), 187-205).

    Parameters
    ----------
    x : array_like
        Signal at uniform times.
    angle : array_like
        Angle of the cracked gear at the same samples, rad (wrapped to [0, 2 pi) or unwrapped;
        increasing motion).
    n_per_rev : int, optional
        Points per revolution of the average; default: the samples per revolution when an integer,
        else the power of two >= the samples per revolution.

    Returns
    -------
    time_synchronous_average : (tsa, revolutions)
        The average (``tsa[i]`` at angle ``angle[0] + 2 pi i / n``); ``revolutions = 0`` (and an
        empty array) when the record does not hold one complete revolution.
    """
    a = _signal(x)
    th = np.unwrap(_signal(angle, "angle"))
    if th.size != a.size:
        raise ConfigError(f"angle must have the signal's length {a.size}; got {th.size}")
    if th[-1] <= th[0]:
        raise ConfigError("angle must increase (forward rotation)")
    step = (th[-1] - th[0]) / (th.size - 1)
    spr = 2 * math.pi / step  # samples per revolution
    dth = np.diff(th)
    m = max(1, dth.size // 10)
    if abs(float(np.mean(dth[-m:]) - np.mean(dth[:m]))) > 1e-3 * step:  # speed trend: a run-up
        if np.any(dth <= 0.0):
            raise ConfigError("angle must increase (forward rotation)")
        revs = int(math.floor((th[-1] - th[0]) / (2 * math.pi) * (1.0 + 1e-12)))
        if revs < 1:
            return np.empty(0), 0
        if n_per_rev is None:
            n_per_rev = 1 << max(3, math.ceil(math.log2(2 * math.pi / float(np.min(dth)))))
        grid = th[0] + (2 * math.pi / int(n_per_rev)) * np.arange(revs * int(n_per_rev))
        y = CubicSpline(th, a)(grid)
        return y.reshape(revs, int(n_per_rev)).mean(axis=0), revs
    revs = int(math.floor((a.size + 0.5) / spr))
    if revs < 1:
        return np.empty(0), 0
    n_rec = min(a.size, int(round(revs * spr)))
    seg = a[:n_rec]
    if n_per_rev is None and n_rec % revs == 0 and abs(n_rec / revs - spr) < 0.01:
        return seg.reshape(revs, n_rec // revs).mean(axis=0), revs
    if n_per_rev is None:
        n_per_rev = 1 << max(3, math.ceil(math.log2(spr)))
    y = resample(seg, revs * int(n_per_rev))
    return y.reshape(revs, int(n_per_rev)).mean(axis=0), revs


def _remove_orders(tsa: np.ndarray, orders: set[int]) -> np.ndarray:
    X = np.fft.rfft(tsa)
    for k in orders:
        if 0 <= k < X.size:
            X[k] = 0.0
    return np.fft.irfft(X, n=tsa.size)


def _mesh_orders(n: int, z: int) -> list[int]:
    return list(range(z, n // 2 + 1, z))


@fill(_DOC)
def difference_signal(tsa, z: int) -> np.ndarray:
    """TSA minus DC, shaft order 1, mesh orders ``n z`` and their first-order sidebands (Lebold 2000).

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    d : numpy.ndarray
        The difference signal (unit of the TSA).
    """
    a = _signal(tsa, "tsa")
    orders = {0, 1}
    for m in _mesh_orders(a.size, z):
        orders.update((m - 1, m, m + 1))
    return _remove_orders(a, orders)


@fill(_DOC)
def residual_signal(tsa, z: int) -> np.ndarray:
    """TSA minus DC, shaft order 1 and the mesh orders ``n z`` (Lebold 2000).

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    r : numpy.ndarray
        The residual signal (unit of the TSA).
    """
    a = _signal(tsa, "tsa")
    return _remove_orders(a, {0, 1, *_mesh_orders(a.size, z)})


@fill(_DOC)
def fm0(tsa, z: int) -> float:
    """``FM0 = PP(TSA) / sum_n A(n z)``, A = amplitude of the TSA spectrum at the mesh orders.

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    fm0 : float
        FM0 (dimensionless).
    """
    a = _signal(tsa, "tsa")
    X = np.fft.rfft(a)
    amp = 2.0 * np.abs(X[_mesh_orders(a.size, z)]) / a.size
    s = float(np.sum(amp))
    return 0.0 if s == 0.0 else peak_to_peak(a) / s


@fill(_DOC)
def fm4(tsa, z: int) -> float:
    """``FM4`` = kurtosis of the difference signal (3 for a healthy, Gaussian-like remainder).

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    fm4 : float
        FM4 (dimensionless).
    """
    return kurtosis(difference_signal(tsa, z))


@fill(_DOC)
def regular_signal(tsa, z: int) -> np.ndarray:
    """The regular meshing components of the TSA: mesh orders ``n z`` and their first-order sidebands
    ``n z +- 1`` only (Lebold 2000, the part the energy ratio compares the difference signal with).

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    regular : numpy.ndarray
        The regular components (unit of the TSA).
    """
    a = _signal(tsa, "tsa")
    keep: set[int] = set()
    for m in _mesh_orders(a.size, z):
        keep.update((m - 1, m, m + 1))
    X = np.fft.rfft(a)
    mask = np.zeros(X.size, dtype=bool)
    mask[[k for k in keep if 0 < k < X.size]] = True
    return np.fft.irfft(np.where(mask, X, 0.0), n=a.size)


@fill(_DOC)
def energy_ratio(tsa, z: int) -> float:
    """``ER = RMS(d) / RMS(regular meshing components)`` (Swansson 1980; Lebold 2000); 0.0 when the
    regular part vanishes.

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    er : float
        ER (dimensionless).
    """
    reg = rms(regular_signal(tsa, z))
    return 0.0 if reg == 0.0 else rms(difference_signal(tsa, z)) / reg


@fill(_DOC)
def nb4(tsa, z: int) -> float:
    """``NB4``: kurtosis of the envelope of the TSA band-passed about the primary mesh order ``z``
    (orders ``z/2 < k < 3z/2``), one record (Zakrajsek, Handschuh & Decker 1994; Lebold 2000).

    The envelope is the modulus of the analytic signal (positive orders of the band, doubled).

    Parameters
    ----------
    %(tsa)s

    Returns
    -------
    nb4 : float
        NB4 (dimensionless).
    """
    a = _signal(tsa, "tsa")
    X = np.fft.fft(a - a.mean())
    k = np.fft.fftfreq(a.size, 1.0 / a.size)
    band = (k > 0.5 * z) & (k < 1.5 * z)
    env = np.abs(np.fft.ifft(np.where(band, 2.0 * X, 0.0)))
    return kurtosis(env)


@fill(_DOC)
def na4(tsa, z: int, *, baseline_residuals: Sequence | None = None) -> float:
    """``NA4 = N sum (r - rbar)^4 / [mean_j var_j(r)]^2`` (Lebold 2000).

    ``baseline_residuals``: residual signals of the earlier records of the run ensemble (their
    variances join the average in the denominator); without them NA4 is the kurtosis of ``r``.

    Parameters
    ----------
    %(tsa)s
    baseline_residuals : sequence of array_like, optional
        Residual signals of the earlier records (unit of the TSA).

    Returns
    -------
    na4 : float
        NA4 (dimensionless).
    """
    r = residual_signal(tsa, z)
    d = r - r.mean()
    var = [float(np.mean(d * d))]
    for b in baseline_residuals or ():
        bb = _signal(b, "baseline_residuals[i]")
        var.append(float(np.mean((bb - bb.mean()) ** 2)))
    v = float(np.mean(var))
    if v == 0.0:
        return 0.0
    return float(np.mean(d**4) / v**2)


@fill(_DOC)
def indicators(x, angle, z: int) -> dict[str, float | int | None]:
    """All indicators of one signal: rms, peak_to_peak, kurtosis, crest_factor, fm0, fm4, na4.

    ``fm0``/``fm4``/``na4`` (from the TSA over revolutions of the cracked gear with ``z`` teeth)
    are ``None`` when the record holds less than one complete revolution.
    ``difference_rms_ratio`` = RMS(d) / RMS(TSA): for a healthy simulated pair the difference
    signal is only integration error (ratio ~1e-6) and its kurtosis (FM4) carries no information;
    measured signals have noise there (FM4 ~ 3).

    Parameters
    ----------
    %(signal)s
    angle : array_like
        Angle of the cracked gear at the samples, rad.
    z : int
        Teeth of the cracked gear.

    Returns
    -------
    indicators : dict
        ``{name: value}``: rms and peak_to_peak in the unit of ``x``, the others dimensionless.
    """
    a = _signal(x)
    out: dict[str, float | int | None] = {
        "rms": rms(a),
        "peak_to_peak": peak_to_peak(a),
        "kurtosis": kurtosis(a),
        "crest_factor": crest_factor(a),
    }
    tsa, revs = time_synchronous_average(a, angle)
    out["revolutions"] = revs
    if revs:
        d = difference_signal(tsa, z)
        s_tsa = rms(tsa)
        out.update(
            fm0=fm0(tsa, z),
            fm4=kurtosis(d),
            na4=na4(tsa, z),
            difference_rms_ratio=0.0 if s_tsa == 0.0 else rms(d) / s_tsa,
        )
    else:
        out.update(fm0=None, fm4=None, na4=None, difference_rms_ratio=None)
    return out


def compare(
    healthy: Mapping[str, float],
    cracked: Mapping[str, float],
    keys: Sequence[str] = ("rms", "peak_to_peak", "kurtosis", "crest_factor", "fm0", "fm4", "na4"),
) -> str:
    """Side-by-side text table of healthy vs cracked indicators (with the ratio).

    Parameters
    ----------
    healthy, cracked : mapping
        ``{name: value}`` of the two runs.
    keys : sequence of str
        Indicators shown, in order.

    Returns
    -------
    compare : str
        The table.
    """
    w = max([14] + [len(k) + 2 for k in keys])
    lines = [f"{'indicator':<{w}}{'healthy':>14}{'cracked':>14}{'ratio':>10}"]
    for k in keys:
        h, c = healthy.get(k), cracked.get(k)
        if h is None or c is None:
            lines.append(f"{k:<{w}}{'-':>14}{'-':>14}{'-':>10}")
            continue
        ratio = f"{c / h:10.3f}" if h else f"{'-':>10}"
        lines.append(f"{k:<{w}}{h:14.6g}{c:14.6g}{ratio}")
    return "\n".join(lines)

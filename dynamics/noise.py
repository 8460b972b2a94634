"""Seeded sensor-noise model for simulated vibration signals (``docs/model/dynamics.md`` section 12).

A simulated acceleration is noiseless up to the integration error, so the indicators that look at
what is left after removing the meshing orders (FM4, NA4) measure numerical noise. A measured signal
always carries sensor and acquisition noise. This module adds band-limited white Gaussian noise in one
of two documented ways:

* **SNR** ``snr_db``: ``SNR = 10 log10(P_x / P_n)`` with ``P_x`` the power of the zero-mean signal
  (its variance) and ``P_n`` the noise power. The realisation is scaled so that its *sample* power is
  exactly ``P_x 10^(-SNR/10)`` (zero sample mean), i.e. the SNR of the returned signal is exact.
* **noise floor** ``floor_m_s2_rtHz``: a flat one-sided amplitude spectral density ``S`` (m/s^2/sqrt(Hz),
  the data-sheet "spectral noise" of an accelerometer) sampled at ``fs``: white noise of variance
  ``sigma^2 = S^2 fs / 2`` (the noise power spread over the Nyquist band 0 ... fs/2). Not rescaled:
  the sample power fluctuates like that of a physical sensor.

The generator is :class:`numpy.random.Generator` (PCG64) seeded by :func:`seed_from`, a 64-bit
integer derived from a text key (e.g. the canonical description of a sweep case), so the noise of a
case does not depend on the order in which cases are run or on the worker that runs them.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from itvms.errors import ConfigError

__all__ = ["NoiseModel", "seed_from", "noise_for", "add_noise", "snr_db"]


def seed_from(key: str, base_seed: int = 0) -> int:
    """64-bit seed from a text key: the first 8 bytes of ``sha256(f"{base_seed}:{key}")`` (big-endian).

    Parameters
    ----------
    key : str
        Text key.
    base_seed : int
        Base seed.

    Returns
    -------
    int
        The seed.
    """
    if isinstance(base_seed, bool) or not isinstance(base_seed, int) or base_seed < 0:
        raise ConfigError(f"noise seed must be a non-negative integer; got {base_seed!r}")
    digest = hashlib.sha256(f"{base_seed}:{key}".encode()).digest()
    return int.from_bytes(digest[:8], "big")


@dataclass(frozen=True)
class NoiseModel:
    """White Gaussian sensor noise, defined by an SNR or by a noise floor (exactly one of them).

    Attributes
    ----------
    snr_db : float or None
        Signal-to-noise ratio ``10 log10(P_x / P_n)``, dB, in [-40, 200].
    floor_m_s2_rtHz : float or None
        One-sided amplitude spectral density of the noise, (signal unit)/sqrt(Hz), > 0
        (m/s^2/sqrt(Hz) for an accelerometer).
    seed : int
        Base seed mixed into :func:`seed_from` (>= 0).
    """

    snr_db: float | None = 30.0
    floor_m_s2_rtHz: float | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        if (self.snr_db is None) == (self.floor_m_s2_rtHz is None):
            raise ConfigError(
                "noise needs exactly one of snr_db (dB) and floor_m_s2_rtHz (m/s^2/sqrt(Hz)); "
                f"got snr_db={self.snr_db!r}, floor_m_s2_rtHz={self.floor_m_s2_rtHz!r}"
            )
        if self.snr_db is not None:
            v = self.snr_db
            if isinstance(v, bool) or not isinstance(v, int | float) or not (-40.0 <= v <= 200.0):
                raise ConfigError(f"noise.snr_db must be a number in [-40, 200] dB; got {v!r}")
        if self.floor_m_s2_rtHz is not None:
            v = self.floor_m_s2_rtHz
            if isinstance(v, bool) or not isinstance(v, int | float) or not (0.0 < v < math.inf):
                raise ConfigError(f"noise.floor_m_s2_rtHz must be a number in (0, inf); got {v!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"noise.seed must be a non-negative integer; got {self.seed!r}")

    def describe(self) -> str:
        """One-line description (for metadata)."""
        if self.snr_db is not None:
            return f"white Gaussian, SNR {self.snr_db:g} dB (exact sample power), seed {self.seed}"
        return f"white Gaussian, floor {self.floor_m_s2_rtHz:g} /sqrt(Hz) one-sided, seed {self.seed}"


def snr_db(signal, noise) -> float:
    """``10 log10(var(signal) / mean((noise - mean(noise))^2))``, dB (the definition used here).

    Parameters
    ----------
    signal, noise : array_like
        The two signals (same unit).

    Returns
    -------
    float
        SNR, dB.
    """
    x = np.asarray(signal, dtype=float)
    n = np.asarray(noise, dtype=float)
    px = float(np.mean((x - x.mean()) ** 2))
    pn = float(np.mean((n - n.mean()) ** 2))
    if pn == 0.0:
        return math.inf
    return 10.0 * math.log10(px / pn) if px > 0.0 else -math.inf


def noise_for(x, fs: float, model: NoiseModel, key: str) -> np.ndarray:
    """The noise realisation that :func:`add_noise` adds to ``x`` (same shape as ``x``).

    Parameters
    ----------
    x : array_like, 1-D
        Noiseless signal (sets the noise power in SNR mode and the length).
    fs : float
        Sampling rate, Hz (> 0; sets the variance in noise-floor mode).
    model : NoiseModel
    key : str
        Text key of the record (e.g. the sweep case); with ``model.seed`` it fixes the realisation.

    Returns
    -------
    numpy.ndarray
        The noise (unit of ``x``).
    """
    a = np.asarray(x, dtype=float)
    if a.ndim != 1 or a.size < 2 or not np.all(np.isfinite(a)):
        raise ConfigError(
            f"noise: the signal must be a finite 1-D array of >= 2 samples; got shape {a.shape}"
        )
    if not (isinstance(fs, int | float) and math.isfinite(fs) and fs > 0.0):
        raise ConfigError(f"noise: fs must be in (0, inf) Hz; got {fs!r}")
    rng = np.random.Generator(np.random.PCG64(seed_from(key, model.seed)))
    g = rng.standard_normal(a.size)
    if model.snr_db is not None:
        px = float(np.mean((a - a.mean()) ** 2))
        g = g - g.mean()
        pg = float(np.mean(g * g))
        target = px * 10.0 ** (-model.snr_db / 10.0)
        return g * math.sqrt(target / pg) if pg > 0.0 else g * 0.0
    floor = model.floor_m_s2_rtHz
    if floor is None:  # pragma: no cover - NoiseModel sets one of snr_db, floor_m_s2_rtHz
        raise ConfigError("noise: give snr_db or floor_m_s2_rtHz")
    sigma = float(floor) * math.sqrt(0.5 * float(fs))
    return sigma * g


def add_noise(x, fs: float, model: NoiseModel | None, key: str) -> np.ndarray:
    """``x`` plus the seeded sensor noise of ``model`` (a copy of ``x`` when ``model`` is None).

    Parameters
    ----------
    x : array_like
        Noiseless signal.
    fs : float
        Sampling rate, Hz.
    model : NoiseModel or None
        The noise (None: none).
    key : str
        Text key of the record.

    Returns
    -------
    numpy.ndarray
        The noisy signal (unit of ``x``).
    """
    a = np.asarray(x, dtype=float)
    if model is None:
        return a.copy()
    return a + noise_for(a, fs, model, key)

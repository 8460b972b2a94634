"""Sensor-noise model (dynamics/noise.py): SNR definition, noise-floor variance, Gaussian statistics, seeding."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynamics.diagnostics import difference_signal, fm4, kurtosis, time_synchronous_average
from dynamics.noise import NoiseModel, add_noise, noise_for, seed_from, snr_db
from itvms.errors import ConfigError


def _mesh_signal(n: int, fs: float, f_shaft: float, z: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n) / fs
    angle = 2 * np.pi * f_shaft * t
    x = 100 * np.sin(z * angle) + 30 * np.sin(2 * z * angle + 0.3) + 5 * np.sin(angle)
    return x, angle


@pytest.mark.parametrize("target", [0.0, 12.5, 30.0, 60.0])
def test_snr_is_exact(target):
    x, _ = _mesh_signal(4096, 51200.0, 50.0, 16)
    n = noise_for(x, 51200.0, NoiseModel(snr_db=target), "case")
    # the realisation is scaled to the exact sample power: only rounding remains
    assert snr_db(x, n) == pytest.approx(target, abs=1e-9), "SNR = 10 log10(var x / var n) (definition)"
    assert abs(n.mean()) < 1e-9 * n.std()


def test_noise_floor_variance_and_gaussian_kurtosis():
    fs, S, N = 51200.0, 2e-3, 200_000
    n = noise_for(np.zeros(N), fs, NoiseModel(snr_db=None, floor_m_s2_rtHz=S), "floor")
    # one-sided ASD S over 0..fs/2 -> variance S^2 fs/2; sample variance has relative std sqrt(2/N)
    # = 0.32 %, so 2 % is > 6 sigma (and the seeded draw is fixed, the test cannot flake)
    assert np.var(n) == pytest.approx(S**2 * fs / 2, rel=0.02), "white-noise variance S^2 fs/2"
    # kurtosis of Gaussian samples is 3 with standard error sqrt(24/N) = 0.011; 0.06 is > 5 sigma
    assert kurtosis(n) == pytest.approx(3.0, abs=0.06), "Gaussian kurtosis = 3"


def test_fm4_of_noisy_healthy_signal_is_gaussian():
    """A mesh signal whose difference signal is noise only: FM4 = kurtosis of Gaussian noise (3)."""
    fs, f_shaft, z = 51200.0, 50.0, 16
    x, angle = _mesh_signal(10 * 1024, fs, f_shaft, z)
    tsa0 = time_synchronous_average(x, angle)[0]
    # noiseless: the difference signal is rounding residue only (its kurtosis is meaningless)
    assert np.std(difference_signal(tsa0, z)) < 1e-10 * np.std(tsa0)
    xn = add_noise(x, fs, NoiseModel(snr_db=30.0), "healthy")
    tsa, revs = time_synchronous_average(xn, angle)
    assert revs == 10
    # 1024 points per revolution: standard error of the kurtosis sqrt(24/1024) = 0.15; 0.75 = 5 sigma
    assert fm4(tsa, z) == pytest.approx(3.0, abs=0.75), "FM4 of Gaussian difference signal = 3"


def test_seeding_is_deterministic_and_keyed():
    x, _ = _mesh_signal(1000, 51200.0, 50.0, 16)
    m = NoiseModel(snr_db=20.0, seed=7)
    a = noise_for(x, 51200.0, m, "case-a")
    assert np.array_equal(a, noise_for(x, 51200.0, m, "case-a"))
    assert not np.allclose(a, noise_for(x, 51200.0, m, "case-b"))
    assert not np.allclose(a, noise_for(x, 51200.0, NoiseModel(snr_db=20.0, seed=8), "case-a"))
    assert seed_from("k", 0) == int.from_bytes(__import__("hashlib").sha256(b"0:k").digest()[:8], "big")
    assert np.array_equal(add_noise(x, 51200.0, None, "x"), x)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"snr_db": None}, "exactly one"),
        ({"snr_db": 30.0, "floor_m_s2_rtHz": 1e-3}, "exactly one"),
        ({"snr_db": 500.0}, r"snr_db must be a number in \[-40, 200\] dB; got 500"),
        ({"snr_db": None, "floor_m_s2_rtHz": -1.0}, "floor_m_s2_rtHz"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_noise_model(kw, match):
    with pytest.raises(ConfigError, match=match):
        NoiseModel(**kw)


def test_bad_signal():
    with pytest.raises(ConfigError, match="fs must be"):
        noise_for(np.ones(10), math.nan, NoiseModel(), "k")
    with pytest.raises(ConfigError, match="finite 1-D"):
        noise_for(np.ones((2, 2)), 1.0, NoiseModel(), "k")

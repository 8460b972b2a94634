"""The order tracking's band-limited interpolation kernel (dynamics.filters.InterpolationKernel): the
tabulated weights against the directly evaluated kernel, and the reconstruction of pass-band sines."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics.filters import KERNEL_PHASES, interpolation_kernel


@pytest.mark.parametrize(("fs", "attenuation_db"), [(51200.0, 100.0), (20000.0, 60.0), (48000.0, 120.0)])
def test_tabulated_weights_within_the_linear_interpolation_bound(fs, attenuation_db):
    k = interpolation_kernel(fs, 0.4, 0.5, attenuation_db)
    d = np.concatenate([[0.0, 1.0 - 1e-12, 0.5], np.random.default_rng(0).uniform(0.0, 1.0, 3000)])
    got, exact = k.weights(d), k.exact_weights(d)
    # linear interpolation between phases 1/L apart errs by <= (1/L)^2 / 8 max|h''|, h'' by second
    # differences of the directly evaluated kernel; the row normalisation divides by sum(h) ~ 1
    step = 1.0 / (8 * KERNEL_PHASES)
    h = k._kernel(np.arange(0.0, 1.0 + step / 2, step))
    d2 = float(np.max(np.abs(np.diff(h, 2, axis=0)))) / step**2
    bound = 1.01 * d2 / (8.0 * KERNEL_PHASES**2) / float(np.min(h.sum(axis=1)))
    err = float(np.max(np.abs(got - exact)))
    assert err <= bound, f"tabulated weights err {err:.2e} > linear-interpolation bound {bound:.2e}"
    assert np.allclose(got.sum(axis=1), 1.0, rtol=0, atol=1e-14), "rows must sum to 1 (exact DC)"


@pytest.mark.parametrize("ratio", [0.05, 0.2, 0.3, 0.38])
def test_a_pass_band_sine_is_reconstructed_to_the_design_attenuation(ratio):
    k = interpolation_kernel(51200.0)  # pass band 0.4 fs, images rejected by 100 dB (1e-5)
    n = np.arange(4096)
    u = np.random.default_rng(1).uniform(100.0, 3900.0, 500)
    got = k(np.sin(2 * np.pi * ratio * n), u)
    err = float(np.max(np.abs(got - np.sin(2 * np.pi * ratio * u))))
    assert err <= 1e-5, f"unit sine at {ratio} fs read back with error {err:.2e} (design: 100 dB = 1e-5)"

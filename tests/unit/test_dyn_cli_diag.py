"""Diagnostics (pure functions) against closed-form values, and the simulate CLI module."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from dynamics import diagnostics as dg
from itvms.errors import ConfigError


def test_statistics_of_a_sine():
    t = np.arange(4096) / 4096
    x = 2.0 * np.sin(2 * np.pi * 8 * t) + 5.0
    assert dg.rms(x) == pytest.approx(2.0 / math.sqrt(2), rel=1e-12)
    assert dg.kurtosis(x) == pytest.approx(1.5, rel=1e-9)  # E[sin^4]/E[sin^2]^2 = 3/2
    assert dg.crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-6)
    assert dg.peak_to_peak(x) == pytest.approx(4.0, rel=1e-6)


def test_kurtosis_of_gaussian_noise():
    x = np.random.default_rng(0).normal(size=200_000)
    # standard error of the sample kurtosis ~ sqrt(24/N) = 0.011; 5 sigma
    assert dg.kurtosis(x) == pytest.approx(3.0, abs=0.055)


def test_spectrum_amplitude_on_bin():
    fs, n = 1000.0, 1000
    t = np.arange(n) / fs
    f, A = dg.spectrum(3.0 * np.cos(2 * np.pi * 50 * t), fs)
    assert f[np.argmax(A)] == pytest.approx(50.0)
    assert A.max() == pytest.approx(3.0, rel=1e-9)


def test_markers():
    mk = dg.spectral_markers(320.0, 20.0, 700.0, sidebands=1)
    assert mk["harmonics"] == [320.0, 640.0]
    assert mk["sidebands"] == [300.0, 340.0, 620.0, 660.0]


def _gear_signal(n_rev=4, n=1024, z=16, impulse=0.0):
    th = 2 * np.pi * np.arange(n_rev * n) / n
    x = np.cos(z * th) + 0.3 * np.cos(2 * z * th) + 0.2 * np.cos((z + 1) * th)
    if impulse:
        x = x + impulse * np.exp(-(((np.mod(th, 2 * np.pi) - 1.0) / 0.01) ** 2))
    return x, th


def test_tsa_difference_residual_and_indicators():
    x, th = _gear_signal()
    tsa, revs = dg.time_synchronous_average(x, np.mod(th, 2 * np.pi))
    assert revs == 4 and tsa.size == 1024
    np.testing.assert_allclose(tsa, x[:1024], atol=1e-12)
    # regular meshing components only: the difference signal vanishes
    assert np.max(np.abs(dg.difference_signal(tsa, 16))) < 1e-12
    # the residual keeps the sideband (order 17) only
    r = dg.residual_signal(tsa, 16)
    np.testing.assert_allclose(r, 0.2 * np.cos(17 * th[:1024]), atol=1e-12)
    # FM0 = PP / (1 + 0.3)
    assert dg.fm0(tsa, 16) == pytest.approx(np.ptp(tsa) / 1.3, rel=1e-9)
    # a localized impulse makes the difference signal peaky: FM4 >> 3
    xi, _ = _gear_signal(impulse=0.5)
    tsai, _ = dg.time_synchronous_average(xi, th)
    assert dg.fm4(tsai, 16) > 20
    # the residual keeps the sideband (kurtosis 1.5 alone); the impulse raises it
    assert dg.na4(tsai, 16) > 1.5 + 0.03
    noise = np.random.default_rng(1).normal(size=1024)
    assert dg.fm4(tsa + 1e-3 * noise, 16) == pytest.approx(3.0, abs=0.5)


def test_na4_with_baseline_variance():
    x, th = _gear_signal(impulse=0.5)
    tsa, _ = dg.time_synchronous_average(x, th)
    r = dg.residual_signal(tsa, 16)
    base = 2.0 * r  # earlier record with 4x the variance: denominator grows by (1+4)/2 squared
    assert dg.na4(tsa, 16, baseline_residuals=[base]) == pytest.approx(dg.na4(tsa, 16) / 2.5**2, rel=1e-12)


def test_short_record_has_no_tsa_indicators():
    th = np.linspace(0, 3.0, 100)
    out = dg.indicators(np.sin(16 * th), th, 16)
    assert out["revolutions"] == 0 and out["fm4"] is None


def test_bad_signal_rejected():
    with pytest.raises(ConfigError, match="x must be finite"):
        dg.rms([1.0, np.nan])
    with pytest.raises(ConfigError, match="fs must be in"):
        dg.spectrum([1.0, 2.0], 0.0)


def _args(**kw):
    from itvms.app.simulate import add_arguments

    ap = argparse.ArgumentParser()
    add_arguments(ap)
    argv = []
    for k, v in kw.items():
        argv += [f"--{k}"] if v is True else [f"--{k}", str(v)]
    return ap.parse_args(argv)


def test_cli_json(capsys, tmp_path):
    from dynamics.synthetic import baseline_like_table
    from itvms.app.simulate import run
    from itvms.config import load_config
    from itvms.pipeline.simulation import SUMMARY_KEYS

    # the default warm-up (3 revolutions): after half a revolution the start-up transient of the
    # 1-DOF model is still in the record, and a measured healthy FM4 rightly reads it
    cfg = load_config(overrides=["dynamics.model=1dof"])
    table = baseline_like_table()
    healthy = baseline_like_table(dip=0.0)
    args = _args(duration=0.05, rate=51200, json=True, plot=tmp_path / "o.png")
    assert run(args, cfg, table, healthy) == 0
    out = json.loads(capsys.readouterr().out)
    for k in SUMMARY_KEYS:
        assert k in out and out[k] is not None, k
    assert out["mesh_frequency_hz"] == pytest.approx(320.0)
    # measured: the crack puts energy into the difference signal (healthy: the background only) and
    # makes it peaky; the healthy pair reads FM4 ~ 3 (Stewart's Gaussian reference, Lebold et al. 2000)
    ind, ind_h = out["indicators"], out["healthy"]["indicators"]
    assert ind["difference_rms_ratio"]["value"] > 3 * ind_h["difference_rms_ratio"]["value"]
    assert ind["fm4"]["value"] > 5.0
    assert ind_h["fm4"]["value"] == pytest.approx(3.0, abs=0.5)
    # every indicator names its signal and unit (the 1-DOF model's vibration signal is the DTE
    # acceleration, m/s^2); the ideal ones of the noiseless signal leave FM4/NA4/NB4 undefined
    assert out["signal"] and out["signal_unit"] == "m/s^2"
    for k, v in ind.items():
        assert set(v) == {"value", "unit", "signal"}, k
    assert ind["rms"] == {**ind["rms"], "unit": out["signal_unit"], "signal": f"{out['signal']} (measured)"}
    assert ind["kurtosis"]["unit"] == "1" and ind["dte_pp"] == {**ind["dte_pp"], "unit": "m", "signal": "dte"}
    ideal = out["ideal_indicators"]
    for k in ("fm4", "na4", "nb4"):
        assert ideal[k]["value"] is None and "integration residue" in ideal[k]["undefined"], k
    assert ideal["kurtosis"]["value"] > 0 and "undefined" not in ideal["kurtosis"]
    # the measured rms is the band-limited one (anti-alias pass band 0.4 x rate) plus the background
    assert ind["rms"]["value"] == pytest.approx(ideal["rms"]["value"], rel=0.05)
    m = out["measurement"]
    assert m["antialias"]["achieved_attenuation_db"] >= 100.0 and m["antialias"]["stopband_hz"] == 25600.0
    assert m["background"]["total_density_m_s2_rtHz"] == pytest.approx(0.01418, rel=1e-3)
    assert (tmp_path / "o.png").stat().st_size > 10_000


def test_cli_text(capsys):
    from dynamics.synthetic import baseline_like_table
    from itvms.app.simulate import run
    from itvms.config import load_config

    cfg = load_config(overrides=["dynamics.model=1dof", "dynamics.warmup_revs=0"])
    assert run(_args(duration=0.01, rate=10000), cfg, baseline_like_table()) == 0
    text = capsys.readouterr().out
    assert "mesh frequency 320 Hz" in text and "kurtosis" in text


def test_plot_helpers_smoke(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dynamics.integrate import simulate
    from dynamics.overview_plots import plot_compare
    from dynamics.synthetic import baseline_like_table
    from tests.support import dyn_params

    t_c, t_h = baseline_like_table(), baseline_like_table(dip=0.0)
    kw = dict(duration_s=0.05, rate_hz=51200, warmup_revs=0.5)
    rc = simulate(t_c, dyn_params(t_c, model="1dof"), **kw)
    rh = simulate(t_h, dyn_params(t_h, model="1dof"), **kw)
    for fig in (rc.plot(), rc.plot_revolutions(), rc.plot_spectrum(), plot_compare(rh, rc)):
        fig.savefig(tmp_path / "f.png")
        plt.close(fig)
    assert (tmp_path / "f.png").stat().st_size > 5000


def test_short_record_warning_reaches_the_json(capsys, tmp_path):
    """A record of fewer than 3 revolutions (0.05 s at 1200 rpm: 1 of the 16-tooth pinion) warns that the
    TSA-based indicators are noise-dominated, on stderr and in the JSON ``warnings``."""
    from dynamics.synthetic import baseline_like_table
    from itvms.app.cli import main

    tfile = tmp_path / "t.npz"
    baseline_like_table().save(tfile)
    argv = ["simulate", "--table", str(tfile), "--duration", "0.05", "--json"]
    argv += ["--set", "dynamics.model=1dof", "--set", "dynamics.warmup_revs=0.5"]
    assert main(argv) == 0
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert out["revolutions"] == 1
    assert any("1 revolution(s)" in w and "fewer than 3" in w for w in out["warnings"]), out["warnings"]
    assert "itvms: warning: PlausibilityWarning: the record holds 1 revolution(s)" in cap.err

"""Run-up options: ``itvms simulate --ramp RPM0:RPM1``, ``dynamics.ramp_end_rpm``, the spectrogram figure."""

from __future__ import annotations

import json
import math

import pytest

from dynamics.integrate import simulate
from dynamics.run import RunSettings
from dynamics.runup_plots import pinion_speed, plot_spectrogram
from dynamics.synthetic import baseline_like_table
from itvms.app.cli import build_parser, main
from itvms.assembly import assemble
from itvms.config import Config, load_config, parse_speed_ramp
from itvms.errors import ConfigError
from tests.support import dyn_params


def test_ramp_option_sets_start_speed_and_end_speed():
    args = build_parser().parse_args(["simulate", "--set", "crack.depth_pct=20", "--ramp", "600:3000"])
    assert args.ramp == (600.0, 3000.0)
    cfg = load_config(None, args.overrides)
    assert (cfg.operating.speed_rpm, cfg.dynamics.ramp_end_rpm, cfg.crack.depth_pct) == (600.0, 3000.0, 20.0)
    a = assemble(cfg)
    assert RunSettings.of(a.dynamics).kwargs()["ramp_end_rad_s"] == pytest.approx(100.0 * math.pi)
    assert RunSettings.of(assemble(Config()).dynamics).kwargs()["ramp_end_rad_s"] is None  # 0 = no ramp


@pytest.mark.parametrize(
    "value, match",
    [
        ("600", r"--ramp must be RPM0:RPM1 .*got '600'"),
        ("600:abc", r"--ramp must be RPM0:RPM1"),
        ("1:2:3", r"--ramp must be RPM0:RPM1"),
        ("-600:3000", r"--ramp RPM0 must be a pinion speed in \(0, 1e6\] rpm; got -600.0"),
        ("600:0", r"--ramp RPM1 must be a pinion speed in \(0, 1e6\] rpm; got 0.0"),
        ("600:inf", r"--ramp RPM1 must be a pinion speed"),
    ],
)
def test_bad_ramp_values_are_refused_clearly(value, match, capsys):
    with pytest.raises(ConfigError, match=match):
        parse_speed_ramp(value, "--ramp")
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["simulate", f"--ramp={value}"])
    assert exc.value.code == 2
    assert "argument --ramp: --ramp" in capsys.readouterr().err


def test_config_key_validated():
    with pytest.raises(ConfigError, match=r"dynamics.ramp_end_rpm must be in \[0.0, 1000000.0\]; got -5.0"):
        load_config(None, ["dynamics.ramp_end_rpm=-5"])


def test_simulate_refuses_a_bad_end_speed():
    tab = baseline_like_table()
    p = dyn_params(tab, {"model": "1dof"})
    with pytest.raises(ConfigError, match=r"ramp_end_rad_s .* must be in \(0, 1e5\] rad/s; got -1.0"):
        simulate(tab, p, duration_s=0.01, ramp_end_rad_s=-1.0)


def test_cli_run_up_json_and_spectrogram(tmp_path, capsys):
    table = tmp_path / "t.npz"
    dry = ["--set", "model.lubrication=false", "--set", "model.roughness=false", "--set", "crack.type=none"]
    assert main(["stiffness", *dry, "--out", str(table)]) == 0
    capsys.readouterr()
    png = tmp_path / "sg.png"
    argv = ["simulate", *dry, "--table", str(table), "--set", "dynamics.model=1dof", "--duration", "0.02"]
    assert main([*argv, "--ramp", "1200:2400", "--json", "--spectrogram", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ramp"]["start_rpm"] == pytest.approx(1200.0) and out["ramp"]["end_rpm"] == pytest.approx(
        2400.0
    )
    assert out["ramp"]["alpha1_rad_s2"] == pytest.approx(1200.0 * 2 * math.pi / 60 / 0.02)
    assert png.stat().st_size > 10_000


def test_spectrogram_axes_and_speed():
    tab = baseline_like_table()
    p = dyn_params(tab, {"model": "1dof"})
    r = simulate(tab, p, duration_s=0.02, warmup_revs=0.5, ramp_end_rad_s=2.0 * p.speed_rad_s)
    w = pinion_speed(r)
    assert w[0] == p.speed_rad_s and w[-1] == pytest.approx(p.speed_rad_s * (1.0 + r.t[-1] / 0.02))
    fig = plot_spectrogram(r, "dte")
    ax = fig.axes[0]
    assert ax.get_ylabel() == "frequency (Hz)" and "time" in ax.get_xlabel()
    assert "run-up 1200 → 2400 rpm" in ax.get_title(loc="left")
    assert any("dB" in a.get_ylabel() for a in fig.axes[1:])  # colourbar with units
    import matplotlib.pyplot as plt  # matplotlib only for closing the figure

    plt.close(fig)

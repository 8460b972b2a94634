"""The study workflow a new user finds: ``itvms sweep --help`` shows the spec format and the example
spec; the example spec (configs/sweep_crack_speed.toml) runs; its warnings are summarised once per
distinct text with case counts; spectra are a map from MIN_MAP_SPEEDS speeds on, else lines."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from itvms.app.sweep import run_sweep, warning_summary
from itvms.app.sweep_plots import MIN_MAP_SPEEDS
from itvms.app.sweep_spec import SPEC_FORMAT, load_spec
from itvms.app.sweep_store import SweepDir

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "configs" / "sweep_crack_speed.toml"


def test_help_shows_the_spec_format_and_the_example():
    r = subprocess.run(
        [sys.executable, "-m", "itvms.app", "sweep", "--help"], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    out = r.stdout
    assert "Spec format" in out and "configs/sweep_crack_speed.toml" in out
    for line in ("[sweep]", "[grid]", "[set]", "duration_s = 0.5", '"crack.depth_pct" = [0, 20, 40, 60]'):
        assert line in out, f"--help lacks {line!r}"
    # RawDescription: the format block keeps its lines (and its comments line up)
    assert "\n  [grid]                          # config key -> list" in out
    assert SPEC_FORMAT.splitlines()[0] in out


def test_every_line_of_the_example_is_documented():
    """Each key of the example spec has a comment on its line or the line above it."""
    lines = EXAMPLE.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        if "=" in line and not line.lstrip().startswith("#"):
            assert "#" in line or lines[i - 1].lstrip().startswith("#"), f"line {i + 1} undocumented: {line}"


def test_example_spec_is_crack_depth_by_speed():
    sp = load_spec(EXAMPLE)
    assert list(sp.grid) == ["crack.depth_pct", "operating.speed_rpm"]
    assert len(sp.grid["operating.speed_rpm"]) >= MIN_MAP_SPEEDS  # enough speeds for the map
    # dry contact: the speed does not change the table, one table per depth
    assert len({c.table_key for c in sp.cases}) == len(sp.grid["crack.depth_pct"])


def _short(duration_s: float, **grid) -> dict:
    spec = tomllib.loads(EXAMPLE.read_text(encoding="utf-8"))
    spec["config"] = str(EXAMPLE.parent / spec["config"])
    spec["sweep"].update(duration_s=duration_s, warmup_revs=0.5)
    spec["grid"].update(grid)
    return spec


@pytest.mark.slow
def test_example_spec_runs_with_a_short_record(tmp_path, capsys):
    res = run_sweep(_short(0.02), tmp_path, workers=2, progress=False)
    assert (res.n_cases, res.n_errors, res.tables_built) == (20, 0, 4)
    names = sorted(p.name for p in res.figures)
    assert "indicators_all.png" in names
    assert [n for n in names if n.startswith("spectra_map_")], names  # 5 speeds: maps
    err = capsys.readouterr().err
    # the 0.02 s records hold less than 3 revolutions: one warning per distinct text, with its count
    assert "distinct warning(s) in 20 finished cases" in err
    assert "[20/20 cases] the record holds" in err, err
    summary = warning_summary(load_spec(_short(0.02)), SweepDir(tmp_path))
    assert len(summary) == len(set(summary)) and len(summary) >= 2


@pytest.mark.slow
def test_few_speeds_give_a_line_plot(tmp_path):
    spec = _short(0.02, **{"crack.depth_pct": [40.0], "operating.speed_rpm": [1500.0, 1800.0]})
    res = run_sweep(spec, tmp_path, workers=1, progress=False)
    names = [p.name for p in res.figures]
    assert names == ["spectra_depth_pct40.png"], names

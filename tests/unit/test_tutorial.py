"""examples/tutorial.py runs end to end and writes what it says (table, logs, FMU when gcc exists)."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import numpy as np

from itvms.table import StiffnessTable

TUTORIAL = Path(__file__).resolve().parents[2] / "examples" / "tutorial.py"


def test_tutorial_runs_and_writes_its_files(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("itvms_tutorial", TUTORIAL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = mod.main(["--out", str(tmp_path)])
    assert out == tmp_path
    table = StiffnessTable.load(tmp_path / "table.npz")
    # a dry 16/24 pair: mean mesh stiffness of order 3e8 N/m (ISO 6336-1 c_gamma_alpha b ~ 3.2e8 N/m)
    assert 2e8 < float(np.mean(table.k)) < 4.5e8
    for f in ("cracked.mcap", "cracked.rrd"):
        assert (tmp_path / f).stat().st_size > 1000, f
    if shutil.which("gcc"):
        assert (tmp_path / "fmu" / "itvms_gear-fmi3.fmu").is_file()
    text = capsys.readouterr().out
    assert "single-contact mean" in text and "FM4" in text

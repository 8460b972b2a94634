"""`itvms fmu build` entry points (itvms/app/cmd_fmu.py)."""

from __future__ import annotations

import argparse

from itvms.app.cmd_fmu import add_arguments, run
from itvms.config import Config
from tests.fmu_support import reference_table


def test_cli_build_and_errors(tmp_path, capsys):
    p = argparse.ArgumentParser()
    add_arguments(p)
    table = reference_table()
    tfile = tmp_path / "t.npz"
    table.save(tfile)
    args = p.parse_args(["build", "--table", str(tfile), "--fmi", "3", "--out", str(tmp_path / "o")])
    assert run(args, Config(), None) == 0
    assert (tmp_path / "o" / "itvms_gear-fmi3.fmu").is_file()
    bad = p.parse_args(["build", "--table", str(tmp_path / "missing.npz"), "--out", str(tmp_path / "o2")])
    assert run(bad, Config(), None) == 2
    assert "not found" in capsys.readouterr().err
    assert not (tmp_path / "o2").exists() or not list((tmp_path / "o2").glob("*.fmu"))


def test_cli_name_and_model_options(tmp_path):
    import zipfile

    p = argparse.ArgumentParser()
    add_arguments(p)
    tfile = tmp_path / "t.npz"
    reference_table().save(tfile)
    args = p.parse_args(
        ["build", "--table", str(tfile), "--fmi", "2", "--out", str(tmp_path), "--name", "cracked_1dof"]
        + ["--model", "1dof"]
    )
    assert run(args, Config(), None) == 0
    fmu = tmp_path / "cracked_1dof-fmi2.fmu"
    with zipfile.ZipFile(fmu) as z:
        md = z.read("modelDescription.xml").decode()
    assert 'modelIdentifier="cracked_1dof"' in md
    # the 1-DOF model has no bearing DOFs (its states are the DTE and its rate only)
    assert 'name="y1"' not in md and 'name="dte"' in md

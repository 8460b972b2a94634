"""`itvms fmu build` entry points (fmu/cli.py)."""

from __future__ import annotations

import argparse

from fmu.cli import add_arguments, run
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

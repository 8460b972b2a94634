"""Every bad command line of :mod:`tests.faults.cases` ends with exit code 2 and one clear line.

Run in-process through :func:`itvms.app.cli.main` (fast); the expected fragment names the option or
key, the expected range, or the refused content. ``benchmarks/bad_inputs.py`` runs the same table as
subprocesses and classifies clear / traceback / silent / hang.
"""

from __future__ import annotations

import pytest

from itvms.app.cli import main
from tests.faults.badfiles import make_bad_files
from tests.faults.cases import CASES


@pytest.fixture(scope="module")
def bad_dir(tmp_path_factory):
    return make_bad_files(tmp_path_factory.mktemp("bad"))


def test_at_least_sixty_cases():
    assert len(CASES) >= 60
    assert len({c[0] for c in CASES}) == len(CASES), "case ids must be unique"


@pytest.mark.parametrize(("cid", "argv", "fragment"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_clear_error(cid, argv, fragment, bad_dir, capsys, monkeypatch):
    monkeypatch.chdir(bad_dir)
    argv = [a.replace("{d}", str(bad_dir)) for a in argv]
    try:
        rc = main(argv)
    except SystemExit as exc:  # argparse usage errors
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2, f"{cid}: exit code {rc}, stderr:\n{err}"
    assert "Traceback" not in err, f"{cid}: traceback on stderr:\n{err}"
    errors = [line for line in err.splitlines() if "error:" in line]
    assert len(errors) == 1, f"{cid}: expected one error line, got:\n{err}"
    assert fragment in errors[0], f"{cid}: expected {fragment!r} in the error line, got:\n{errors[0]}"

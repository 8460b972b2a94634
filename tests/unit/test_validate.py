"""``itvms validate``: the quick run on the real tree passes and writes its files; a failing check fails the run."""

from __future__ import annotations

import dataclasses
import json

import pytest

from itvms.app import cmd_validate as validate
from itvms.app.cli import main as cli_main
from itvms.app.validation import stiffness_checks
from itvms.app.validation.references import iso6336_stiffness

KEYS = {"quantity", "source", "ours", "reference", "deviation", "tolerance", "pass"}


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("validation")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = cli_main(["validate", "--quick", "--json", "--out", str(out)])
    return rc, json.loads(buf.getvalue()), out


def test_quick_run_passes_and_writes_the_report(quick_run):
    rc, _, out = quick_run
    assert rc == 0, (out / "validation.md").read_text(encoding="utf-8")[:2000]
    md = (out / "validation.md").read_text(encoding="utf-8")
    assert md.splitlines()[2].startswith("**PASS — ")
    for text in ("ISO 6336-1", "| C1 | 1 | +0.04723 |", "Pan & Hamrock", "Dowson", "Johnson", "§3.2", "§3.7"):
        assert text in md, text
    figs = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert {"iso6336_stiffness.png", "film_vs_pan_hamrock.png", "quadrature_convergence.png"} <= set(figs)
    for f in figs:
        assert f"figures/{f}" in md
    on_disk = json.loads((out / "validation.json").read_text(encoding="utf-8"))
    assert on_disk["summary"]["fail"] == 0


def test_json_schema(quick_run):
    _, data, _ = quick_run
    checks = data["checks"]
    assert len(checks) >= 40
    for c in checks:
        assert KEYS <= set(c), c
        assert isinstance(c["pass"], bool)
        assert c["source"] and c["quantity"] and c["tolerance"]
    groups = {c["group"] for c in checks}
    assert {"iso", "quadrature", "hertz", "film", "dynamics", "fmu", "trends"} <= groups
    assert data["summary"]["total"] == len(checks)


def test_a_failing_check_makes_the_exit_status_non_zero(monkeypatch, tmp_path, capsys):
    """A wrong reference (ISO c' doubled) must fail its rows and the command."""

    def wrong(*args, **kwargs):
        r = iso6336_stiffness(*args, **kwargs)
        return dataclasses.replace(r, c_prime=2.0 * r.c_prime, c_gamma_alpha=2.0 * r.c_gamma_alpha)

    monkeypatch.setattr(stiffness_checks, "iso6336_stiffness", wrong)
    monkeypatch.setattr(validate, "GROUPS", tuple(g for g in validate.GROUPS if g[0] == "iso"))
    rc = cli_main(["validate", "--quick", "--out", str(tmp_path)])
    assert rc == 1
    assert capsys.readouterr().out.startswith("FAIL — 6 checks: 0 pass, 6 fail")
    assert "**FAIL**" in (tmp_path / "validation.md").read_text(encoding="utf-8")


def test_iso_reference_values():
    """ISO 6336-1 method B by hand for z 16/24, x = 0: q' = C1 + C2/16 + C3/24, C_B = 0.975, C_M = 0.8."""
    r = iso6336_stiffness(16, 24, 0.0, 0.0, 1.55, 0.02)
    q = 0.04723 + 0.15551 / 16 + 0.25791 / 24
    assert r.q_prime == pytest.approx(q, rel=1e-12)
    assert r.c_prime == pytest.approx(0.8 * 0.975 / q, rel=1e-12)
    assert r.c_gamma_alpha == pytest.approx(r.c_prime * (0.75 * 1.55 + 0.25), rel=1e-12)
    assert r.single_N_m == pytest.approx(r.c_prime * 20.0 * 1e6, rel=1e-12)
    light = iso6336_stiffness(16, 24, 0.0, 0.0, 1.55, 0.02, line_load_N_mm=50.0)
    assert light.c_prime == pytest.approx(r.c_prime * 0.5**0.25, rel=1e-12)

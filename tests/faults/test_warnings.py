"""Warnings: one clean line on stderr, and always also in the JSON output (``warnings: [...]``)."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

from itvms.app import messages
from itvms.app.cli import main
from tests.faults.cases import DRY


def _json_out(capsys, argv):
    assert main(argv) == 0
    cap = capsys.readouterr()
    return json.loads(cap.out.strip().splitlines()[-1]), cap.err


def test_stiffness_json_lists_the_iso_warning(capsys):
    # z = 40/40 with the fixed 10/12 mm bores: the fillet-foundation fit is extrapolated and the mean
    # stiffness falls to ~0.43 x ISO 6336-1 c_gamma_alpha b (ISO 6336-1:2019 clause 9, method B)
    s, err = _json_out(
        capsys,
        [
            "stiffness",
            "--json",
            *DRY,
            "--set",
            "gear.z1=40",
            "--set",
            "gear.z2=40",
            "--set",
            "crack.type=none",
        ],
    )
    assert any("ISO 6336-1" in w for w in s["warnings"]), s["warnings"]
    lines = [ln for ln in err.splitlines() if ln.startswith("itvms: warning: PlausibilityWarning: ")]
    assert lines and all("\n" not in ln for ln in lines)
    assert "warnings.warn" not in err  # no source line


def test_baseline_has_no_warnings(capsys):
    s, err = _json_out(capsys, ["stiffness", "--json", *DRY])
    assert s["warnings"] == [], s["warnings"]


def test_contact_pressure_warning(capsys):
    # p_H = sqrt(w E' / (2 pi R)) (Johnson 1985 eq. 4.45): 1e6 N m on the baseline pinion gives ~86 GPa
    s, _ = _json_out(capsys, ["stiffness", "--json", *DRY, "--set", "operating.torque_Nm=1e6"])
    assert any("Hertz contact pressure" in w for w in s["warnings"]), s["warnings"]


def test_ehl_fallbacks_counted(capsys):
    s, _ = _json_out(capsys, ["stiffness", "--json", "--set", "ehl.max_iter=1"])
    msg = [w for w in s["warnings"] if w.startswith("PlausibilityWarning: EHL:")]
    assert msg and "45 of 45" in msg[0], s["warnings"]


def test_simulate_json_aliasing_warning(capsys, tmp_path):
    # mesh frequency z1 n / 60 = 16 * 2e4 / 60 = 5.33 kHz above the Nyquist frequency 500 Hz of 1 kHz
    argv = ["simulate", "--json", *DRY, "--set", "crack.type=none", "--set", "operating.speed_rpm=2e4"]
    s, _ = _json_out(
        capsys, [*argv, "--rate", "1000", "--duration", "0.02", "--set", "dynamics.warmup_revs=0"]
    )
    assert any("Nyquist" in w for w in s["warnings"]), s["warnings"]


def test_show_warning_format(capsys):
    messages.start()
    try:
        messages.show_warning("two\n  lines", UserWarning, "f.py", 3)
    finally:
        messages.stop()
    assert capsys.readouterr().err == "itvms: warning: UserWarning: two lines\n"


def test_warning_filter_restored():
    before = list(warnings.filters)
    main(["stiffness", "--set", "gear.z1=7"])
    assert warnings.filters == before


def test_broken_pipe_is_quiet():
    # `itvms stiffness --json | head -c 10`: the reader closes the pipe; exit 141 (128 + SIGPIPE), no traceback
    code = (
        "import os, sys; r, w = os.pipe(); os.close(r); os.dup2(w, 1);"
        "from itvms.app.cli import main; sys.exit(main(['stiffness', '--json', *sys.argv[1:]]))"
    )
    p = subprocess.run([sys.executable, "-c", code, *DRY], capture_output=True, text=True, timeout=120)
    assert p.returncode == 141, p.stderr
    assert "Traceback" not in p.stderr and "BrokenPipe" not in p.stderr, p.stderr

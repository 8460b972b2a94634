"""Unit tests: itvms.contact.ehl.solve_line_contact (contracts, constraints, errors, warm start, roughness)."""

import argparse
import json
import math

import numpy as np
import pytest

from itvms.contact.ehl import EHLResult, solve_line_contact
from itvms.errors import ConfigError, ConvergenceError
from tests.support import baseline_lubricant

LUB = baseline_lubricant()
BASE = dict(w=1.478e5, R=7.388e-3, u=1.547, E_reduced=231.3e9)


@pytest.fixture(scope="module")
def base():
    return solve_line_contact(**BASE, lubricant=LUB)


def test_result_fields_and_units(base):
    r = base
    assert isinstance(r, EHLResult) and r.converged
    assert r.x.shape == r.p.shape == r.h.shape == (256,)
    assert r.x[0] == pytest.approx(-4.0 * r.b_hertz) and r.x[-1] == pytest.approx(1.5 * r.b_hertz)
    assert 0 < r.h_min <= r.h_central and r.h_min == pytest.approx(r.h.min())
    assert 0 < r.p_mean < r.p_max
    assert r.residual < 1e-5 and 0 < r.iterations <= 200
    assert r.contact_fraction == 0.0
    assert np.all(np.isfinite(r.p)) and np.all(np.isfinite(r.h))
    with pytest.raises(ValueError):
        r.p[0] = 1.0  # read-only arrays
    s = r.summary()
    json.dumps(s)
    assert s["h_central"] == r.h_central


def test_cavitation_nonnegative_and_load_balance(base):
    r = base
    assert np.all(r.p >= 0.0)
    assert r.p[0] == 0.0 and r.p[-1] == 0.0
    # the cavitated outlet carries exactly zero pressure
    assert np.count_nonzero(r.p[r.x > 1.2 * r.b_hertz]) == 0
    # load balance: trapezoid integral of the piecewise-linear pressure = w
    assert np.trapezoid(r.p, r.x) == pytest.approx(r.w, rel=1e-10)
    # p_mean over |x| <= b ~ w / (2b) (little load outside the Hertz zone)
    assert r.p_mean == pytest.approx(r.w / (2 * r.b_hertz), rel=0.1)


def test_deterministic(base):
    r2 = solve_line_contact(**BASE, lubricant=LUB)
    assert np.array_equal(r2.p, base.p) and np.array_equal(r2.h, base.h)
    assert r2.iterations == base.iterations


def test_warm_start_cuts_iterations(base):
    nb = dict(w=1.478e5 * 1.05, R=7.388e-3 * 0.97, u=1.547 * 1.02, E_reduced=231.3e9)
    cold = solve_line_contact(**nb, lubricant=LUB)
    warm = solve_line_contact(**nb, lubricant=LUB, warm_start=base)
    assert warm.iterations < cold.iterations
    assert warm.iterations <= 10  # measured 8 (2 Jacobian factorisations + chord steps)
    # same solution either way, within the stopping tolerance (relative L1 change of the pressure)
    assert warm.h_central == pytest.approx(cold.h_central, rel=2e-6)
    assert np.abs(warm.p - cold.p).sum() / np.abs(cold.p).sum() < 1e-5


def test_warm_start_from_other_grid(base):
    r = solve_line_contact(**BASE, lubricant=LUB, nodes=129, warm_start=base)
    assert r.converged and r.h_central == pytest.approx(base.h_central, rel=0.02)


def test_max_iter_one_raises():
    with pytest.raises(ConvergenceError, match=r"iterations=1 .*residual="):
        solve_line_contact(**BASE, lubricant=LUB, max_iter=1)


@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(w=0.0), "w"),
        (dict(w=-1e5), "w"),
        (dict(R=0.0), "R"),
        (dict(u=0.0), "u"),
        (dict(u=float("nan")), "u"),
        (dict(E_reduced=-1.0), "E_reduced"),
        (dict(nodes=32), "nodes"),
        (dict(nodes=100.5), "nodes"),
        (dict(x_in=-1.0), "x_in"),
        (dict(x_in=-0.5), "x_in"),
        (dict(x_out=1.0), "x_out"),
        (dict(x_in="far"), "x_in"),
        (dict(tol=None), "tol"),
        (dict(tol=0.0), "tol"),
        (dict(max_iter=0), "max_iter"),
        (dict(h_floor=0.0), "h_floor"),
        (dict(lubricant="oil"), "lubricant"),
        (dict(warm_start=3.0), "warm_start"),
        (dict(roughness=np.zeros(10)), "roughness"),
        (dict(roughness=np.full(256, np.nan)), "roughness"),
        (dict(roughness=lambda x: 1 / 0), "roughness"),
    ],
)
def test_bad_arguments(kw, name):
    args = dict(BASE, lubricant=LUB)
    args.update(kw)
    with pytest.raises(ConfigError, match=name) as ei:
        solve_line_contact(**args)
    assert "got" in str(ei.value)


def test_roughness_callable_equals_array(base):
    lam = 20e-6

    def z(x):
        return 20e-9 * np.cos(2 * np.pi * x / lam)

    r1 = solve_line_contact(**BASE, lubricant=LUB, roughness=z)
    r2 = solve_line_contact(**BASE, lubricant=LUB, roughness=z(base.x))
    assert np.array_equal(r1.p, r2.p)
    assert r1.converged and np.all(r1.p >= 0) and np.all(np.isfinite(r1.h))
    assert np.trapezoid(r1.p, r1.x) == pytest.approx(r1.w, rel=1e-10)
    # a zero profile is the smooth solution
    r0 = solve_line_contact(**BASE, lubricant=LUB, roughness=lambda x: np.zeros_like(x))
    assert np.array_equal(r0.p, base.p)


def test_severe_roughness_hits_floor_without_nan(base):
    # asperities of 1.5x the smooth film: the film reaches the floor in places
    amp = 1.5 * base.h_central

    def z(x):
        return amp * np.maximum(np.cos(2 * np.pi * x / (0.4 * base.b_hertz)), 0.0) ** 8

    r = solve_line_contact(**BASE, lubricant=LUB, roughness=z, h_floor=1e-9)
    assert r.converged
    assert np.all(np.isfinite(r.p)) and np.all(np.isfinite(r.h)) and np.all(r.p >= 0)
    assert 0.0 < r.contact_fraction <= 1.0
    assert r.h_min == pytest.approx(1e-9)
    assert np.trapezoid(r.p, r.x) == pytest.approx(r.w, rel=1e-10)


def test_cli_json(capsys):
    from itvms.app import cmd_ehl as cli
    from itvms.config import load_config

    p = argparse.ArgumentParser()
    cli.add_arguments(p)
    assert cli.run(p.parse_args(["--json"]), load_config()) == 0
    out = json.loads(capsys.readouterr().out)
    # pitch point of Table 1 (Table 1 closed forms: w' = 1.478e5 N/m, R = 7.388 mm, u = 1.547 m/s, E' = 231.3 GPa)
    assert out["w_N_per_m"] == pytest.approx(1.478e5, rel=1e-3)
    assert out["R_m"] == pytest.approx(7.388e-3, rel=1e-3)
    assert out["u_m_per_s"] == pytest.approx(1.547, rel=1e-3)
    assert out["E_reduced_Pa"] == pytest.approx(231.3e9, rel=1e-3)
    assert out["p_hertz_Pa"] == pytest.approx(0.858e9, rel=2e-3)
    for k in ("h_central_m", "h_min_m", "p_max_Pa", "iterations", "residual", "wall_s"):
        assert k in out and math.isfinite(out[k])
    assert cli.run(p.parse_args(["--u", "3.0"]), load_config()) == 0
    assert "h_central" in capsys.readouterr().out


def test_cli_bad_value():
    from itvms.app import cmd_ehl as cli
    from itvms.config import load_config

    p = argparse.ArgumentParser()
    cli.add_arguments(p)
    with pytest.raises(ConfigError, match="w"):
        cli.run(p.parse_args(["--w", "-5"]), load_config())


def test_pitch_point_profile_shift():
    from itvms.assembly import assemble
    from itvms.config import load_config
    from itvms.contact.ehl.operating import pitch_point_conditions

    def pitch(cfg):
        a = assemble(cfg)
        return pitch_point_conditions(a.pair(), a.material, a.operating)

    a = pitch(load_config())
    b = pitch(load_config(overrides=["gear.x1=0.3", "gear.x2=0.2"]))
    # positive shift sum: larger working pressure angle -> larger curvature radii and speed
    assert b.R > a.R and b.u > a.u and b.w == a.w
    c = pitch(load_config(overrides=["gear.x1=0.3", "gear.x2=-0.3"]))
    assert c.R == pytest.approx(a.R, rel=1e-12)

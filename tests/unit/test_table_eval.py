"""Unit tests of the stiffness-table evaluation contract (docs/INTERFACES.md section 1).

Evaluation of ``k(theta)`` / ``k(theta, F)``: periodicity, one-sided extrapolation at breakpoints,
scalar path == vectorised path, load-axis interpolation and clamping, ``breakpoints_between``,
``mean`` and the input validation of ``make_table``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itvms.errors import TableError
from itvms.table import StiffnessTable, make_table

TWO_PI = 2.0 * math.pi


def grid(n: int) -> np.ndarray:
    return np.arange(n) * (TWO_PI / n)


def synth(n=1024, z=16, crack_phase=0.3, drop=0.8, loads=None):
    """Mesh-stiffness-like curve: double/single contact (contact ratio 1.55) + surface-crack jump.

    Transitions at mesh phases 0 and 0.55 (exactly on grid points when z divides n), crack jump at
    ``crack_phase`` of the first mesh period (the cracked tooth weakens the mesh before it).
    """
    i = np.arange(n)
    phase = (i * z % n) / n
    th = grid(n)
    k = np.where(phase < 0.55, 5.2e8, 3.1e8) * (1.0 + 0.05 * np.cos(TWO_PI * phase))
    crack = crack_phase * TWO_PI / z
    k = np.where(th < crack, drop * k, k)
    disc = [{"angle_rad": crack, "kind": "surface_crack"}]
    for m in range(z):
        disc.append({"angle_rad": m * TWO_PI / z, "kind": "contact_transition"})
        disc.append({"angle_rad": (m + 0.55) * TWO_PI / z, "kind": "contact_transition"})
    if loads is not None:
        k = np.stack([k * (f / loads[0]) ** 0.1 for f in loads])
    return th, k, disc


def linear_jump_table(n=257, p=2.0):
    """k = A + B theta with jumps at 0 (wrap) and p: the evaluation contract reproduces it exactly."""
    th = grid(n)

    def f(t):
        t = np.mod(t, TWO_PI)
        return 3e8 + 1e7 * t + np.where(t >= p, 5e7, 0.0)

    tab = make_table(
        th,
        f(th),
        discontinuities=[
            {"angle_rad": 0.0, "kind": "contact_transition"},
            {"angle_rad": p, "kind": "surface_crack"},
        ],
    )
    return tab, f


def test_contract_reproduces_piecewise_linear_function_with_jumps():
    tab, f = linear_jump_table()
    x = np.linspace(-7.0, 20.0, 20001)
    # rounding only: values ~4e8 N/m, double precision
    np.testing.assert_allclose(tab(x), f(x), rtol=1e-12, err_msg="INTERFACES.md §1 evaluation contract")
    # exactly at and just below the jump (right-continuous)
    assert tab(2.0) == pytest.approx(f(2.0), rel=1e-13)
    assert tab(2.0 - 1e-9) == pytest.approx(3e8 + 1e7 * (2.0 - 1e-9), rel=1e-13)
    ev = tab.scalar_evaluator()
    assert ev(2.0) == pytest.approx(f(2.0), rel=1e-13)
    assert ev(2.0 - 1e-9) == pytest.approx(3e8 + 1e7 * (2.0 - 1e-9), rel=1e-13)


def test_breakpoint_on_grid_point_is_right_continuous():
    th, k, disc = synth(crack_phase=0.3)
    tab = make_table(th, k, discontinuities=disc)
    p = TWO_PI / 16  # a contact transition exactly on grid sample 64
    assert tab(p) == k[64]
    assert tab(p - 1e-12) == pytest.approx(k[63] + (k[63] - k[62]), rel=1e-9)
    assert tab.scalar_evaluator()(p) == k[64]


def test_periodic_and_scalar_equals_vectorised():
    th, k, disc = synth()
    tab = make_table(th, k, discontinuities=disc, regularise_deg=0.5)
    rng = np.random.default_rng(1)
    x = rng.uniform(0.0, TWO_PI, 2000)
    v = tab(x)
    for m in (-3, 1, 7, 1000):
        np.testing.assert_allclose(tab(x + m * TWO_PI), v, rtol=1e-9, err_msg="periodicity")
    ev = tab.scalar_evaluator()
    xs = rng.uniform(-50.0, 500.0, 2000)
    assert np.array_equal(np.array([ev(float(t)) for t in xs]), tab(xs)), "scalar path != vectorised path"
    assert np.array_equal(tab(x.reshape(40, 50)), v.reshape(40, 50))
    assert tab(0.3).shape == ()


def test_grid_values_and_linear_interpolation():
    th, k, disc = synth()
    tab = make_table(th, k, discontinuities=disc)
    # x = theta * N / 2pi may round just below the integer: a + s d with d = 1 - eps, rounding only
    np.testing.assert_allclose(tab(th), k, rtol=1e-14, err_msg="a table on its own grid returns its samples")
    mid = 0.5 * (th[100] + th[101])
    assert tab(mid) == pytest.approx(0.5 * (k[100] + k[101]), rel=1e-14)


def test_load_axis_interpolation_and_clamping():
    loads = np.array([1000.0, 2000.0, 4000.0])
    th, k, disc = synth(loads=loads)
    tab = make_table(th, k, load_N=loads, discontinuities=disc, regularise_deg=0.5)
    x = np.random.default_rng(2).uniform(0.0, TWO_PI, 500)
    rows = [make_table(th, k[i], discontinuities=disc, regularise_deg=0.5) for i in range(3)]
    for i, f in enumerate(loads):
        np.testing.assert_allclose(tab(x, f), rows[i](x), rtol=1e-14, err_msg=f"row {i} at its load")
    np.testing.assert_allclose(tab(x, 3000.0), 0.5 * (rows[1](x) + rows[2](x)), rtol=1e-13)
    np.testing.assert_allclose(tab(x, 1250.0), 0.75 * rows[0](x) + 0.25 * rows[1](x), rtol=1e-13)
    np.testing.assert_array_equal(tab(x, 10.0), tab(x, 1000.0))  # clamped below
    np.testing.assert_array_equal(tab(x, 1e6), tab(x, 4000.0))  # clamped above
    ev = tab.scalar_evaluator()
    fl = np.random.default_rng(3).uniform(500.0, 5000.0, x.size)
    assert np.array_equal(np.array([ev(float(a), float(b)) for a, b in zip(x, fl, strict=True)]), tab(x, fl))
    m = tab.mean()
    assert m.shape == (3,) and np.all(np.diff(m) > 0)
    with pytest.raises(TableError, match="load"):
        tab(x)
    with pytest.raises(TableError, match="load"):
        ev(0.1)
    with pytest.raises(TableError, match="load"):
        ev(0.1, float("nan"))
    with pytest.raises(TableError, match="load"):
        tab(x, np.nan)


def test_table_without_load_axis_ignores_load():
    th, k, disc = synth()
    tab = make_table(th, k, discontinuities=disc)
    assert np.array_equal(tab(th[:10], 123.0), tab(th[:10]))
    assert tab.scalar_evaluator()(0.5, 99.0) == tab.scalar_evaluator()(0.5)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_theta_raises(bad):
    th, k, disc = synth()
    tab = make_table(th, k, discontinuities=disc)
    with pytest.raises(TableError, match="theta"):
        tab(np.array([0.1, bad]))
    with pytest.raises(TableError, match="theta"):
        tab.scalar_evaluator()(bad)


def test_mean_matches_independent_quadrature():
    th, k, disc = synth()
    tab = make_table(th, k, discontinuities=disc)
    m = 2**21
    dx = TWO_PI / m
    x = (np.arange(m) + 0.5) * dx
    # the midpoint rule is exact on every linear piece; a fine cell holding a jump J errs by <= |J| dx / 2
    bps = tab.breakpoints_rad
    jumps = np.abs(tab(bps) - tab(bps - 1e-12))
    bound = float(np.sum(jumps)) * dx / 2 / TWO_PI + 1e-9 * tab.mean()
    assert abs(tab.mean() - float(np.mean(tab(x)))) <= bound, "mean() vs midpoint quadrature"
    assert tab.mean(raw=True) == tab.mean()


def test_breakpoints_between():
    th, k, disc = synth()
    tab = make_table(th, k, discontinuities=disc, regularise_deg=0.5)
    bps = tab.breakpoints_rad
    assert bps.size == 32  # transitions stay, the crack jump is blended
    got = tab.breakpoints_between(-1.0, 30.0)
    brute = np.sort((bps[None, :] + TWO_PI * np.arange(-2, 7)[:, None]).ravel())
    brute = brute[(brute > -1.0) & (brute <= 30.0)]
    np.testing.assert_allclose(got, brute, rtol=0, atol=1e-12)
    assert np.all(np.diff(got) > 0)
    # sitting on a breakpoint: excluded at the start, included at the end
    t0 = got[3]
    assert tab.breakpoints_between(t0, t0 + 0.01).size == 0 or tab.breakpoints_between(t0, t0 + 0.01)[0] > t0
    assert tab.breakpoints_between(got[2], t0)[-1] == t0
    rev = tab.breakpoints_between(30.0, -1.0)
    np.testing.assert_allclose(rev, got[::-1], atol=1e-12)
    assert tab.breakpoints_between(1.0, 1.0).size == 0
    # right-continuity at the unwrapped crossings (up to rounding of the unwrapped angle)
    far = tab.breakpoints_between(1000.0, 1010.0)
    ev = tab.scalar_evaluator()
    for t in far:
        p = t % TWO_PI
        assert ev(float(t)) == pytest.approx(float(tab(p)), rel=1e-9), "right value at unwrapped breakpoint"
    with pytest.raises(TableError, match="theta_a"):
        tab.breakpoints_between(0.0, float("nan"))


@settings(max_examples=30, deadline=None)
@given(
    n=st.sampled_from([64, 100, 333]),
    p=st.floats(0.0, TWO_PI, exclude_max=True),
    jump=st.floats(-1e8, 1e8),
    x=st.lists(st.floats(-100.0, 100.0), min_size=1, max_size=20),
)
def test_property_piecewise_linear_jump_is_exact(n, p, jump, x):
    """Any sampled 'linear + jump' periodic curve is reproduced exactly by the contract."""
    th = grid(n)

    def f(t):
        t = np.mod(t, TWO_PI)
        return 4e8 + 1e7 * np.sin(0.0) + 2e6 * t + np.where(t >= p, jump, 0.0)

    disc = [{"angle_rad": p, "kind": "surface_crack"}]
    d0 = min(p, TWO_PI - p)
    if d0 > 3 * TWO_PI / n:  # a separate wrap breakpoint at 0 needs two samples per segment
        disc.append({"angle_rad": 0.0, "kind": "contact_transition"})
        tab = make_table(th, f(th), discontinuities=disc)
        xs = np.asarray(x)
        # contract exact up to rounding; skip points within 1e-9 rad of a jump (side is rounding-defined)
        far = np.minimum(
            np.abs(np.mod(xs - p + np.pi, TWO_PI) - np.pi), np.abs(np.mod(xs + np.pi, TWO_PI) - np.pi)
        )
        xs = xs[far > 1e-9]
        np.testing.assert_allclose(tab(xs), f(xs), rtol=1e-10)


# -------------------------------------------------------------------------------- validation


def _ok():
    th, k, disc = synth(n=256)
    return th, k, disc


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"angle_rad": grid(256) ** 1.01}, "angle_rad"),
        ({"angle_rad": np.linspace(0, TWO_PI, 256)}, "endpoint"),
        ({"angle_rad": grid(256) + 0.001}, "angle_rad"),
        ({"angle_rad": grid(256).reshape(16, 16)}, "angle_rad"),
        ({"k_raw": np.full(255, 3e8)}, "k_raw"),
        ({"k_raw": np.r_[np.full(255, 3e8), np.nan]}, "k_raw"),
        ({"k_raw": np.r_[np.full(255, 3e8), -1.0]}, "k_raw"),
        ({"k_raw": np.r_[np.full(255, 3e8), 0.0]}, "k_raw"),
        ({"k_raw": np.full((2, 256), 3e8)}, "k_raw"),
        ({"load_N": [1.0, 2.0]}, "k_raw"),
        ({"load_N": [2.0, 1.0], "k_raw": np.full((2, 256), 3e8)}, "load_N"),
        ({"load_N": [1.0, 1.0], "k_raw": np.full((2, 256), 3e8)}, "load_N"),
        ({"load_N": [-1.0, 1.0], "k_raw": np.full((2, 256), 3e8)}, "load_N"),
        ({"load_N": [1.0, np.inf], "k_raw": np.full((2, 256), 3e8)}, "load_N"),
        ({"discontinuities": [{"angle_rad": 1.0, "kind": "crack"}]}, "kind"),
        ({"discontinuities": [{"angle": 1.0, "kind": "surface_crack"}]}, "angle_rad"),
        ({"discontinuities": [{"angle_rad": float("nan"), "kind": "surface_crack"}]}, "angle_rad"),
        (
            {
                "discontinuities": [
                    {"angle_rad": 1.0, "kind": "surface_crack"},
                    {"angle_rad": 1.001, "kind": "contact_transition"},
                ]
            },
            "segment",
        ),
        ({"regularise_deg": -0.1}, "regularise_deg"),
        ({"regularise_deg": float("nan")}, "regularise_deg"),
        ({"regularise_deg": 0.5, "oversample": 1}, "oversample"),
        ({"oversample": 0}, "oversample"),
        ({"metadata": {"x": float("nan")}}, "metadata"),
        ({"metadata": {"x": object()}}, "metadata"),
    ],
)
def test_make_table_rejects_bad_input(kwargs, match):
    base = {
        "angle_rad": grid(256),
        "k_raw": np.full(256, 3e8),
        "discontinuities": [{"angle_rad": 1.0, "kind": "surface_crack"}],
    }
    base.update(kwargs)
    with pytest.raises(TableError, match=match):
        make_table(base.pop("angle_rad"), base.pop("k_raw"), **base)


def test_constructor_validates_and_freezes():
    th, k, disc = synth(n=256)
    tab = make_table(th, k, discontinuities=disc)
    with pytest.raises(ValueError, match="read-only"):
        tab.k[0] = 1.0
    with pytest.raises(AttributeError):
        tab.k = k  # type: ignore[misc]
    with pytest.raises(TableError, match="breakpoints_rad"):
        StiffnessTable(th, k, k, np.array([2.0, 1.0]))
    with pytest.raises(TableError, match="k must"):
        StiffnessTable(th, k, k[:-1], np.array([]))

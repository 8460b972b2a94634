"""Figures: titles, units, legends off the data, colour families, spectra up to the highest mode."""

from __future__ import annotations

import math

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

from support import dyn_params  # noqa: E402

from dynamics.integrate import simulate  # noqa: E402
from dynamics.overview_plots import save_overview  # noqa: E402
from dynamics.plots import natural_frequencies_hz  # noqa: E402
from dynamics.synthetic import baseline_like_table  # noqa: E402


def _outside(fig, legend, ax) -> bool:
    """True when ``legend``'s box does not overlap the data area of ``ax`` (display coordinates)."""
    r = fig.canvas.get_renderer()
    lb, ab = legend.get_window_extent(r), ax.get_window_extent(r)
    return lb.x0 >= ab.x1 - 1 or lb.x1 <= ab.x0 + 1 or lb.y0 >= ab.y1 - 1 or lb.y1 <= ab.y0 + 1


@pytest.fixture(scope="module")
def runs():
    t_c, t_h = baseline_like_table(), baseline_like_table(dip=0.0)
    kw = dict(duration_s=0.06, rate_hz=51200, warmup_revs=0.5)
    rc = simulate(t_c, dyn_params(t_c, model="6dof"), **kw)
    rh = simulate(t_h, dyn_params(t_h, model="6dof"), **kw)
    return rc, rh


def test_natural_frequencies_match_the_generalised_eigenproblem(runs):
    # independent check: eigenvalues of M^-1 K of the model's own matrices (numpy, not scipy.eigh)
    from dynamics.models import make_model

    rc, _ = runs
    m = make_model(rc.params, baseline_like_table())
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(m.mass_matrix(), m.stiffness_matrix())).real)
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * math.pi)
    np.testing.assert_allclose(natural_frequencies_hz(rc.params), f[f > 1.0], rtol=1e-8)


def test_overview_titles_units_legends_and_spectrum_range(runs, tmp_path):
    rc, rh = runs
    fig = save_overview(rc, tmp_path / "o.png", healthy=rh, return_figure=True)
    try:
        assert (tmp_path / "o.png").stat().st_size > 20_000
        assert fig.get_suptitle()
        fig.canvas.draw()
        nat = natural_frequencies_hz(rc.params)
        assert nat.size >= 3
        axes = [a for a in fig.axes if a.get_ylabel()]  # data axes (not the top f_i tick axes)
        titles = [a.get_title(loc="left") for a in axes]
        assert all(titles), titles
        assert sum("CRACKED" in t for t in titles) == 3 and sum("HEALTHY" in t for t in titles) == 3
        for a in axes:
            assert "(" in a.get_ylabel() and "um" not in a.get_ylabel(), a.get_ylabel()
            assert "^2" not in a.get_ylabel().replace("$^2$", ""), a.get_ylabel()
            if a.get_legend() is not None:
                assert _outside(fig, a.get_legend(), a), a.get_title(loc="left")
        spectra = [a for a in axes if a.get_xlabel() == "frequency (kHz)"]
        assert len(spectra) == 2
        for a in spectra:
            assert a.get_yscale() == "log"
            assert a.get_xlim()[1] * 1e3 > nat.max()
            # the modes are drawn as vertical lines at their frequencies
            xs = {round(line.get_xdata()[0] * 1e3, 3) for line in a.get_lines() if len(line.get_xdata()) == 2}
            assert all(any(abs(x - f) < 1e-3 for x in xs) for f in nat)
        assert fig.legends, "figure-level legend of the spectral markers"
        labels = [t.get_text() for t in fig.legends[0].get_texts()]
        assert any("natural" in t for t in labels) and any("sideband" in t for t in labels)
        assert any("min–max" in t for t in labels) and any("mesh harmonic" in t for t in labels)
    finally:
        matplotlib.pyplot.close(fig)


def test_revolutions_band_not_one_line_per_revolution(runs):
    rc, _ = runs
    fig = rc.plot_revolutions()
    try:
        ax = fig.axes[0]
        assert ax.collections, "min-max band"
        assert "synchronous average" in ax.get_title(loc="left")
        fig.canvas.draw()
        assert _outside(fig, ax.get_legend(), ax)
    finally:
        matplotlib.pyplot.close(fig)


def _study_result(n=4):
    from itvms.config import load_config
    from itvms.studies import Case, CaseCurves, StudyResult

    ang = np.linspace(0, 2 * math.pi, 3200, endpoint=False)
    T = 2 * math.pi / 16
    frac = np.mod(ang, T) / T
    kh = np.where(frac < 0.55, 4e8, 2.3e8)
    cases, curves = [], {}
    cfg = load_config()
    for ct in ("root", "surface"):
        for i in range(n):
            c = Case("torque", ct, 50 + 10 * i, f"torque={50 + 10 * i}Nm", cfg)
            inside = ang < 1.55 * T
            kc = kh * np.where(inside, 1 - 0.02 * (i + 1), 1.0)
            curves[c.key] = CaseCurves(
                ang, kh, kc, inside & (frac >= 0.55), inside & (frac < 0.55), T, "dry", 0.0
            )
            cases.append(c)
    return StudyResult("torque", tuple(cases), curves, {}, model="dry")


def test_study_plot_family_colours_band_legend(tmp_path):
    from itvms.plots.studies import plot_study

    path, fig = plot_study(tmp_path / "s.png", _study_result(), title="t", return_figure=True)
    try:
        assert path.stat().st_size > 10_000
        fig.canvas.draw()
        for ax in fig.axes:
            cracked = [ln for ln in ax.get_lines() if ln.get_label().startswith("cracked")]
            cols = [matplotlib.colors.to_hex(ln.get_color()) for ln in cracked]
            assert len(cracked) == 4 and len(set(cols)) == 4, cols
            # sweep order follows the colour map: luminance increases monotonically along viridis
            lum = [np.dot(matplotlib.colors.to_rgb(c), (0.2126, 0.7152, 0.0722)) for c in cols]
            assert np.all(np.diff(lum) > 0), lum
            labels = [t.get_text() for t in ax.get_legend().get_texts()]
            assert any("cracked tooth in mesh" in t for t in labels)
            assert "double-tooth contact" in labels and "single-tooth contact" in labels
            assert _outside(fig, ax.get_legend(), ax)
            assert "10$^8$ N/m" in ax.get_ylabel()
            assert ax.get_title(loc="left")
        assert fig.get_suptitle()
    finally:
        matplotlib.pyplot.close(fig)


def test_shade_contact_spans_follow_the_contact_ratio():
    # closed form: with contact ratio eps = E / T, double contact on [nT, nT + (eps - 1) T)
    from itvms.plots import pyplot, shade_contact

    plt = pyplot()
    fig, ax = plt.subplots()
    ax.plot([-30, 60], [2, 4])
    T, E = 22.5, 1.6 * 22.5
    shade_contact(ax, T, E, (-30.0, 60.0))
    spans = sorted(
        (round(p.get_x(), 6), round(p.get_x() + p.get_width(), 6))
        for p in ax.patches
        if p.get_label() != "single-tooth contact" and p.get_height() == 1.0
    )
    plt.close(fig)
    want = [(round(n * T, 6), round(n * T + 0.6 * T, 6)) for n in range(-3, 4)]
    assert spans == want

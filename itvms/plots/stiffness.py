"""Figures of mesh-stiffness curves (matplotlib imported inside the functions, Agg backend)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from itvms.docstrings import fill
from itvms.plots import STIFFNESS_LABEL, legend_outside, save_figure, shade_contact, wrapped_deg
from itvms.plots import pyplot as _plt

if TYPE_CHECKING:  # for annotations only (the stiffness module imports the plots lazily)
    from itvms.stiffness import StiffnessResult

__all__ = [
    "plot_curves",
    "plot_healthy_cracked",
    "plot_ensemble",
    "plot_model_comparison",
    "plot_contact_modes",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "window_periods_return_figure": """\
window_periods : float
    Shown mesh periods.
return_figure : bool
    Leave the figure open and return it too.""",
    "return_figure": """\
return_figure : bool
    Leave the figure open and return it too.""",
    "path": """\
path : path
    Image file (PNG).""",
}

_XLABEL = "rotation angle of the cracked gear (°)"


@fill(_DOC)
def plot_curves(
    path: str | Path,
    curves: Mapping[str, tuple[np.ndarray, np.ndarray]],
    *,
    title: str = "",
    mesh_period_deg: float | None = None,
    window_deg: tuple[float, float] | None = None,
    styles: Sequence[str] | None = None,
    ylabel: str = STIFFNESS_LABEL,
    meshing_interval_deg: float | None = None,
    return_figure: bool = False,
):
    """Plot named curves ``{label: (angle_rad, k_N_per_m)}`` against angle in degrees into ``path``.

    With ``mesh_period_deg`` and ``meshing_interval_deg`` (contact ratio x mesh period) the double-tooth
    contact spans are shaded and the cracked tooth's meshing interval is marked (see
    :func:`itvms.plots.shade_contact`); otherwise thin lines mark the mesh periods. The legend sits to
    the right of the axes. Returns the path (and the open figure when ``return_figure``).

    Parameters
    ----------
    %(path)s
    curves : mapping
        ``{label: (angle_rad, k_N_per_m)}``.
    title : str
        Figure title.
    mesh_period_deg : float, optional
        Mesh period, deg.
    window_deg : tuple of float, optional
        Shown angle range, deg.
    styles : sequence of str, optional
        Line styles per curve.
    ylabel : str
        Y-axis label.
    meshing_interval_deg : float, optional
        The cracked tooth's meshing interval, deg.
    %(return_figure)s

    Returns
    -------
    plot_curves : pathlib.Path or tuple
        The path, or ``(path, figure)`` with ``return_figure``.
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9.0, 4.0), dpi=130, layout="constrained")
    for i, (label, (ang, k)) in enumerate(curves.items()):
        st = styles[i % len(styles)] if styles else "-"
        a, kk = wrapped_deg(ang, k)
        ax.plot(a, kk / 1e8, st, lw=1.3, label=label)
    if window_deg is not None:
        ax.set_xlim(*window_deg)
    if mesh_period_deg and meshing_interval_deg:
        shade_contact(ax, mesh_period_deg, meshing_interval_deg, ax.get_xlim())
    elif mesh_period_deg:
        lo, hi = ax.get_xlim()
        for n in range(int(math.floor(lo / mesh_period_deg)), int(math.ceil(hi / mesh_period_deg)) + 1):
            ax.axvline(n * mesh_period_deg, color="0.85", lw=0.6, zorder=0)
    ax.set_xlabel(_XLABEL)
    ax.set_ylabel(ylabel)
    ax.set_title(title or "mesh stiffness", fontsize=10)
    ax.grid(alpha=0.3)
    legend_outside(ax, fontsize=8)
    return save_figure(fig, path, return_figure=return_figure)


def _meshing_interval_deg(curve) -> float:
    """Contact ratio x mesh period of a :class:`itvms.mesh.MeshCurve`, deg."""
    return math.degrees(curve.contact_ratio * curve.mesh_period)


@fill(_DOC)
def plot_healthy_cracked(path, result, *, window_periods: float = 3.0, return_figure: bool = False):
    """Healthy vs cracked curve of a :class:`itvms.stiffness.StiffnessResult` around the cracked tooth.

    Shades the double-tooth contact spans and marks the cracked tooth's meshing interval. Returns the
    path (and the open figure when ``return_figure``).

    Parameters
    ----------
    %(path)s
    result : itvms.stiffness.StiffnessResult
        Healthy and cracked curves (N/m over rad).
    %(window_periods_return_figure)s

    Returns
    -------
    plot_healthy_cracked : pathlib.Path or tuple
        The path, or ``(path, figure)`` with ``return_figure``.
    """
    h, c = result.healthy, result.cracked
    T = math.degrees(c.mesh_period)
    crack = result.cfg.crack
    lab = f"{crack.type} crack, depth {crack.depth_pct:g} %"
    return plot_curves(
        path,
        {"healthy": (h.angle, h.k), lab: (c.angle, c.k)},
        title=f"Mesh stiffness, healthy vs cracked ({result.label} contact model)",
        mesh_period_deg=T,
        window_deg=(-1.0 * T, window_periods * T),
        styles=["k-", "r-"],
        meshing_interval_deg=_meshing_interval_deg(c),
        return_figure=return_figure,
    )


@fill(_DOC)
def plot_ensemble(path, result, ensemble, *, window_periods: float = 3.0, return_figure: bool = False):
    """Ensemble mean of the healthy and cracked curves with their shaded 5–95 % bands.

    Top: the mean curves and the bands (N/m); bottom: the band relative to the mean (%), where a
    narrow band is readable. ``result`` (a :class:`itvms.stiffness.StiffnessResult`, any realisation)
    gives the mesh period and the meshing interval; ``ensemble`` is an
    :class:`itvms.ensemble.EnsembleResult`. Returns the path (and the open figure when ``return_figure``).

    Parameters
    ----------
    %(path)s
    result : itvms.stiffness.StiffnessResult
        Any realisation (mesh period, meshing interval).
    ensemble : itvms.ensemble.EnsembleResult
        The ensemble (N/m).
    %(window_periods_return_figure)s

    Returns
    -------
    plot_ensemble : pathlib.Path or tuple
        The path, or ``(path, figure)`` with ``return_figure``.
    """
    plt = _plt()
    c = result.cracked
    T = math.degrees(c.mesh_period)
    crack = result.cfg.crack
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(9.0, 6.0), dpi=130, sharex=True, height_ratios=(2, 1), layout="constrained"
    )
    for which, color, lab in (
        ("healthy", "k", "healthy"),
        ("cracked", "r", f"{crack.type} crack, depth {crack.depth_pct:g} %"),
    ):
        b = ensemble.curve_band(which)
        a, m, lo, hi = wrapped_deg(ensemble.angle, b["mean"], b["p05"], b["p95"])
        ax.fill_between(a, lo / 1e8, hi / 1e8, color=color, alpha=0.25, lw=0, label=f"{lab}: 5–95 % band")
        ax.plot(a, m / 1e8, color=color, lw=1.2, label=f"{lab}: mean")
        ax2.fill_between(
            a,
            (lo - m) / m * 100.0,
            (hi - m) / m * 100.0,
            color=color,
            alpha=0.3,
            lw=0,
            label=f"{lab}: 5–95 % band",
        )
    window = (-1.0 * T, window_periods * T)
    ax.set_xlim(*window)
    E = _meshing_interval_deg(c)
    shade_contact(ax, T, E, window)
    shade_contact(ax2, T, E, window, labels=False)
    ax2.axhline(0.0, color="0.3", lw=0.6)
    ax2.set_xlabel(_XLABEL)
    ax.set_ylabel(STIFFNESS_LABEL)
    ax2.set_ylabel("band about the mean (%)")
    ax.set_title(
        f"Mesh stiffness over {ensemble.n} roughness realisations "
        f"(seeds {ensemble.seeds[0]}–{ensemble.seeds[-1]}, {result.label} contact model)",
        fontsize=10,
    )
    for x in (ax, ax2):
        x.grid(alpha=0.3)
    legend_outside(ax, fontsize=8)
    return save_figure(fig, path, return_figure=return_figure)


@fill(_DOC)
def plot_model_comparison(path, results, crack_type: str, *, return_figure: bool = False):
    """Paper Figs 6/7 analogue: (a)-(c) healthy vs cracked per model, (d) cracked under the three models.

    ``results`` maps a model label ('dry', 'lubricated', 'lubricated+rough') to a StiffnessResult.
    Double-tooth contact spans are shaded and the cracked tooth's meshing interval is marked in every
    panel; the legends are figure-level, below the panels. Returns the path (and the open figure when
    ``return_figure``).

    Parameters
    ----------
    %(path)s
    results : mapping
        ``{model label: StiffnessResult}``.
    crack_type : str
        ``"root"`` or ``"surface"``.
    %(return_figure)s

    Returns
    -------
    plot_model_comparison : pathlib.Path or tuple
        The path, or ``(path, figure)`` with ``return_figure``.
    """
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.2), dpi=120, sharex=True, layout="constrained")
    first = next(iter(results.values()))
    T = math.degrees(first.cracked.mesh_period)
    E = _meshing_interval_deg(first.cracked)
    window = (-T, 2.5 * T)

    def wrapped(curve):
        a, k = wrapped_deg(curve.angle, curve.k)
        return a, k / 1e8

    letters = "abc"
    for ax, (label, r), letter in zip(axes.flat[:3], results.items(), letters, strict=False):
        ax.plot(*wrapped(r.healthy), "k-", lw=1.2, label="healthy")
        ax.plot(*wrapped(r.cracked), "r-", lw=1.2, label=f"{crack_type} crack")
        ax.set_title(f"({letter}) {label}: healthy vs cracked", fontsize=9, loc="left")
    ax = axes.flat[3]
    model_styles = ("k--", "b-", "r-")
    for (label, r), st in zip(results.items(), model_styles, strict=False):
        ax.plot(*wrapped(r.cracked), st, lw=1.1, label=f"cracked, {label}")
    ax.set_title("(d) cracked gear under the three contact models", fontsize=9, loc="left")
    for i, ax in enumerate(axes.flat):
        shade_contact(ax, T, E, window, labels=i == 0)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(_XLABEL)
    for ax in axes[:, 0]:
        ax.set_ylabel(STIFFNESS_LABEL)
    h0, l0 = axes.flat[0].get_legend_handles_labels()
    h3, l3 = axes.flat[3].get_legend_handles_labels()
    fig.legend(h0 + h3, l0 + l3, loc="outside lower center", ncol=4, fontsize=8)
    fig.suptitle(
        f"Integrated time-varying mesh stiffness with and without a {crack_type} crack "
        f"(cf. Zhou et al. 2026, Machines 14, 759, Fig. {'6' if crack_type == 'root' else '7'})",
        fontsize=11,
    )
    return save_figure(fig, path, return_figure=return_figure)


@fill(_DOC)
def plot_contact_modes(path, results: Mapping[str, StiffnessResult], *, title: str | None = None) -> Path:
    """Dry / paper / series I-TVMS over the mesh cycle: (a) healthy, (b) cracked (``model.contact`` modes).

    ``results`` maps a legend label (e.g. ``"dry (Hertz)"``, ``"paper (default): k_r + k_o"``,
    ``"series: Hertz + (k_r + k_o)"``) to an :class:`itvms.stiffness.StiffnessResult`; the window spans one
    mesh period before to 2.5 after the cracked tooth enters contact. The legend sits below the panels.

    Parameters
    ----------
    %(path)s
    results : mapping
        ``{legend label: StiffnessResult}``.
    title : str, optional
        Figure title.

    Returns
    -------
    plot_contact_modes : pathlib.Path
        ``path``.
    """
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), dpi=120, sharey=True)
    first = next(iter(results.values()))
    T = math.degrees(first.cracked.mesh_period)
    styles = ("k--", "b-", "r-", "g-.", "m:")
    for ax, which, letter in zip(axes, ("healthy", "cracked"), "ab", strict=True):
        for (label, r), st in zip(results.items(), styles, strict=False):
            curve = getattr(r, which)
            a, k = wrapped_deg(curve.angle, curve.k)
            ax.plot(a, k / 1e8, st, lw=1.2, label=label)
        ax.set_xlim(-T, 2.5 * T)
        for n in range(-1, 3):
            ax.axvline(n * T, color="0.85", lw=0.6, zorder=0)
        crack = first.cfg.crack
        name = (
            "healthy pair" if which == "healthy" else f"{crack.type} crack {crack.depth_pct:g} % on tooth 0"
        )
        ax.set_title(f"({letter}) {name}", fontsize=9)
        ax.set_xlabel(_XLABEL + "; grey lines: mesh periods")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(STIFFNESS_LABEL)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.suptitle(
        title or "I-TVMS: dry Hertz vs lubricated contact, paper (k_r + k_o) vs series mode", fontsize=10
    )
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    return save_figure(fig, path)

"""Figures of mesh-stiffness curves (matplotlib imported inside the functions, Agg backend)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

__all__ = ["plot_curves", "plot_healthy_cracked", "plot_model_comparison", "plot_contact_modes"]


from itvms.plots import pyplot as _plt
from itvms.plots import save_figure, wrapped_deg


def plot_curves(
    path: str | Path,
    curves: Mapping[str, tuple[np.ndarray, np.ndarray]],
    *,
    title: str = "",
    mesh_period_deg: float | None = None,
    window_deg: tuple[float, float] | None = None,
    styles: Sequence[str] | None = None,
    ylabel: str = "mesh stiffness (10^8 N/m)",
) -> Path:
    """Plot named curves ``{label: (angle_rad, k_N_per_m)}`` against angle in degrees into ``path``."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 3.8), dpi=130)
    for i, (label, (ang, k)) in enumerate(curves.items()):
        st = styles[i % len(styles)] if styles else "-"
        a, kk = wrapped_deg(ang, k)
        ax.plot(a, kk / 1e8, st, lw=1.3, label=label)
    if window_deg is not None:
        ax.set_xlim(*window_deg)
    if mesh_period_deg:
        lo, hi = ax.get_xlim()
        for n in range(int(math.floor(lo / mesh_period_deg)), int(math.ceil(hi / mesh_period_deg)) + 1):
            ax.axvline(n * mesh_period_deg, color="0.85", lw=0.6, zorder=0)
    ax.set_xlabel("rotation angle of the cracked gear (deg)")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_healthy_cracked(path, result, *, window_periods: float = 3.0) -> Path:
    """Healthy vs cracked curve of a :class:`itvms.stiffness.StiffnessResult` around the cracked tooth."""
    h, c = result.healthy, result.cracked
    T = math.degrees(c.mesh_period)
    crack = result.cfg.crack
    lab = f"{crack.type} crack {crack.depth_pct:g} %"
    return plot_curves(
        path,
        {"healthy": (h.angle, h.k), lab: (c.angle, c.k)},
        title=f"mesh stiffness ({result.label}) — {lab}",
        mesh_period_deg=T,
        window_deg=(-1.0 * T, window_periods * T),
        styles=["k-", "r-"],
    )


def plot_model_comparison(path, results, crack_type: str) -> Path:
    """Paper Figs 6/7 analogue: (a)-(c) healthy vs cracked per model, (d) cracked under the three models.

    ``results`` maps a model label ('dry', 'lubricated', 'lubricated+rough') to a StiffnessResult.
    """
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), dpi=120, sharex=True)
    first = next(iter(results.values()))
    T = math.degrees(first.cracked.mesh_period)

    def wrapped(curve):
        a, k = wrapped_deg(curve.angle, curve.k)
        return a, k / 1e8

    letters = "abc"
    for ax, (label, r), letter in zip(axes.flat[:3], results.items(), letters, strict=False):
        ax.plot(*wrapped(r.healthy), "k-", lw=1.2, label="healthy")
        ax.plot(*wrapped(r.cracked), "r-", lw=1.2, label=f"{crack_type} crack")
        ax.set_title(f"({letter}) {label}", fontsize=9)
    ax = axes.flat[3]
    for (label, r), st in zip(results.items(), ("k--", "b-", "r-"), strict=False):
        ax.plot(*wrapped(r.cracked), st, lw=1.1, label=label)
    ax.set_title("(d) cracked tooth, three contact models", fontsize=9)
    for ax in axes.flat:
        ax.set_xlim(-T, 2.5 * T)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("rotation angle of the cracked gear (deg)")
    for ax in axes[:, 0]:
        ax.set_ylabel("I-TVMS (10^8 N/m)")
    fig.suptitle(
        f"I-TVMS with and without a {crack_type} crack (paper Fig. {'6' if crack_type == 'root' else '7'})"
    )
    fig.tight_layout()
    return save_figure(fig, path)


def plot_contact_modes(path, results: Mapping[str, object], *, title: str | None = None) -> Path:
    """Dry / paper / series I-TVMS over the mesh cycle: (a) healthy, (b) cracked (``model.contact`` modes).

    ``results`` maps a legend label (e.g. ``"dry (Hertz)"``, ``"paper: k_r + k_o"``,
    ``"series: Hertz + (k_r + k_o)"``) to an :class:`itvms.stiffness.StiffnessResult`; the window spans one
    mesh period before to 2.5 after the cracked tooth enters contact. The legend sits below the panels.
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
        ax.set_xlabel("rotation angle of the cracked gear (deg); grey lines: mesh periods")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("I-TVMS (10^8 N/m)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.suptitle(
        title or "I-TVMS: dry Hertz vs lubricated contact, paper (k_r + k_o) vs series mode", fontsize=10
    )
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    return save_figure(fig, path)

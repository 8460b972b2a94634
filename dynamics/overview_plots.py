"""The vibration overview figure of a run (healthy beside cracked) and the side-by-side comparison."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dynamics.plots import (
    _C_CRACKED,
    _C_HEALTHY,
    _display,
    _legend_outside,
    _pitch_lines,
    _pyplot,
    _revolution_grid,
    _revolution_panel,
    natural_frequencies_hz,
    plot_difference,
    plot_revolutions,
)
from dynamics.spectrum_plots import default_fmax, dominant_harmonic, plot_sidebands, plot_spectrum
from itvms.atomic import atomic_savefig

__all__ = ["plot_compare", "save_overview"]


def plot_compare(healthy, cracked, signal: str | None = None):
    """Healthy vs cracked side by side: per-revolution signal and spectrum.

    Parameters
    ----------
    healthy, cracked : dynamics.result.SimulationResult
        The two runs (same model and operating point).
    signal : str, optional
        Signal name (default: the vibration signal of ``cracked``).

    Returns
    -------
    matplotlib.figure.Figure
        The new figure.
    """
    plt = _pyplot()
    signal = signal or cracked.vibration_signal
    fig, ax = plt.subplots(2, 2, figsize=(13, 6.5), layout="constrained", sharey="row")
    for j, (res, name) in enumerate(((healthy, "healthy"), (cracked, "cracked"))):
        plot_revolutions(res, signal, ax=ax[0, j], title=f"{name}: synchronous average and min–max band")
        plot_spectrum(res, signal, ax=ax[1, j], legend=j == 1)
        ax[1, j].set_title(name, fontsize=9, loc="left")
    ax[0, 0].get_legend().remove()
    fig.suptitle(f"healthy vs cracked gear pair ({cracked.params.model} model)")
    return fig


def _entry_times(result) -> np.ndarray:
    """Times at which the cracked tooth enters contact (the wrapped angle passes 0), s."""
    a = np.asarray(result["angle"], dtype=float)
    i = np.nonzero(np.diff(a) < -math.pi)[0] + 1
    return result.t[i]


def _overview_dte(a0, runs, result) -> None:
    """Row (a) of the overview: the DTE of every run against time, the tooth entries marked."""
    for name, r, c in runs:
        a0.plot(r.t * 1e3, r["dte"] * 1e6, lw=0.9 if name == "cracked" else 0.5, color=c, label=name)
    for i, te in enumerate(_entry_times(result)):
        a0.axvline(
            te * 1e3, color="k", ls="--", lw=0.8, label="cracked tooth enters contact" if i == 0 else None
        )
    a0.set_xlabel("time since end of warm-up (ms)")
    a0.set_ylabel("DTE (µm)")
    a0.set_title("(a) dynamic transmission error", fontsize=9, loc="left")
    a0.grid(alpha=0.2)
    _legend_outside(a0)


def _overview_rows(fig, gs, runs, result, sig, nat) -> tuple[list[Any], list[Any], list[Any]]:
    """Rows (b), (c) of the overview: per revolution, spectrum and sidebands of each run; the axes."""
    p = result.params
    _, unit, sname = _display(result, sig)
    fmax = default_fmax(result, nat)
    harmonic = dominant_harmonic(result, sig, fmax)
    axes_rev: list[Any] = []
    axes_sp: list[Any] = []
    axes_sb: list[Any] = []
    for row, (name, r, c) in enumerate(runs, start=1):
        tag = "bc"[row - 1]
        ar = fig.add_subplot(gs[row, 0], sharey=axes_rev[0] if axes_rev else None)
        deg, X = _revolution_grid(r["angle"], r[sig])
        what = _revolution_panel(ar, deg, X, 1.0, c, "band")
        _pitch_lines(ar, p.z_a, label=row == 1)
        ar.set_xlim(0, 360)
        ar.set_xticks(np.arange(0, 361, 45))
        ar.set_xlabel(f"angle of the cracked gear ({p.angle_gear}) (°)")
        ar.set_ylabel(f"{sname} ({unit})", fontsize=8)
        ar.set_title(f"({tag}) {name.upper()}: {what}", fontsize=8, loc="left")
        ar.grid(alpha=0.2)
        asp = fig.add_subplot(gs[row, 1], sharey=axes_sp[0] if axes_sp else None)
        plot_spectrum(
            r, sig, ax=asp, fmax=fmax, natural_hz=nat, legend=False, color=c, label=f"{name} spectrum"
        )
        asp.set_title(f"{name.upper()}: spectrum of {sname}", fontsize=8, loc="left")
        asb = fig.add_subplot(gs[row, 2], sharey=axes_sb[0] if axes_sb else None)
        plot_sidebands(r, sig, ax=asb, harmonic=harmonic, legend=False, color=c, label=f"{name} spectrum")
        asb.set_title(f"{name.upper()}: {asb.get_title(loc='left')}", fontsize=8, loc="left")
        axes_rev.append(ar)
        axes_sp.append(asp)
        axes_sb.append(asb)
    return axes_rev, axes_sp, axes_sb


def _overview_legend(fig, axes, runs, result) -> None:
    """One legend for the markers of the spectra, outside the data (below the figure's last row)."""
    axes_rev, axes_sp, axes_sb = axes
    handles: list[Any] = []
    labels: list[str] = []
    for a in (axes_rev[0], axes_sp[0], axes_sb[0]):
        h, lab = a.get_legend_handles_labels()
        handles, labels = handles + h, labels + lab
    seen = dict(zip(labels, handles, strict=True))
    seen.pop(f"{runs[0][0]} spectrum", None)
    fig.legend(
        list(seen.values()),
        [
            k + (" (linearised model, mean mesh stiffness)" if k == "natural frequencies" else "")
            for k in seen
        ],
        loc="outside lower center",
        ncol=4,
        fontsize=8,
        title=f"per-revolution panels: angle 0 = cracked tooth enters contact; spectra: Hann window, {result.t.size / result.rate_hz * 1e3:.0f} ms record",
        title_fontsize=8,
    )


def save_overview(result, path, healthy=None, *, natural_hz=None, return_figure: bool = False):
    """Save the vibration overview of ``result`` (the cracked run) to ``path``.

    Rows: (a) DTE against time (both runs); (b) cracked and (c) healthy: the vibration signal per
    revolution, its spectrum up to above the highest natural frequency and a zoom on the shaft-order
    sidebands of the dominant mesh harmonic; (d) cracked − healthy DTE per revolution. Without
    ``healthy`` only rows (a) and (b).

    Parameters
    ----------
    result : dynamics.result.SimulationResult
        The cracked run.
    path : path
        Image file (PNG, 110 dpi; format by the suffix).
    healthy : dynamics.result.SimulationResult, optional
        The healthy run with the same settings.
    natural_hz : array_like, optional
        Modes marked on the spectra, Hz (default :func:`natural_frequencies_hz`).
    return_figure : bool
        Return the figure (the caller closes it) instead of closing it.

    Returns
    -------
    matplotlib.figure.Figure or None
        The figure when ``return_figure``, else None.
    """
    plt = _pyplot()
    p = result.params
    sig = result.vibration_signal
    _, unit, sname = _display(result, sig)
    nat = natural_frequencies_hz(p) if natural_hz is None else np.asarray(natural_hz, dtype=float)
    runs = [("cracked", result, _C_CRACKED)] + (
        [("healthy", healthy, _C_HEALTHY)] if healthy is not None else []
    )
    nrows = 2 + (2 if healthy is not None else 0)
    fig = plt.figure(figsize=(16, 3.4 * nrows + 0.8), layout="constrained")
    gs = fig.add_gridspec(nrows, 3, width_ratios=(1.15, 1.35, 0.75), height_ratios=[0.8] + [1] * (nrows - 1))
    rpm = p.speed_rad_s * 60.0 / (2 * math.pi)
    fig.suptitle(
        f"Gear-pair vibration, {p.model} model, pinion {rpm:.0f} rpm, {p.torque_Nm:g} N m: "
        + ("cracked vs healthy" if healthy is not None else "cracked"),
        fontsize=12,
    )

    _overview_dte(fig.add_subplot(gs[0, :]), runs, result)

    axes = _overview_rows(fig, gs, runs, result, sig, nat)
    _overview_legend(fig, axes, runs, result)
    if healthy is not None:
        ad = fig.add_subplot(gs[3, :])
        plot_difference(healthy, result, "dte", ax=ad)
        ad.set_title("(d) " + ad.get_title(loc="left"), fontsize=9, loc="left")
    atomic_savefig(fig, path, dpi=110)
    if return_figure:
        return fig
    plt.close(fig)
    return None

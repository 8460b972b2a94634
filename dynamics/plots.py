"""Plots of simulation results.

matplotlib is imported inside the functions that draw (a heavy optional dependency; Agg backend for
files). Every function returns the :class:`matplotlib.figure.Figure` it drew on. The run-up
spectrogram is in :mod:`dynamics.runup_plots`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dynamics.diagnostics import spectral_markers, spectrum
from dynamics.models import linear_natural_frequencies
from itvms.atomic import atomic_savefig

__all__ = [
    "plot_signals",
    "plot_revolutions",
    "plot_spectrum",
    "plot_sidebands",
    "plot_compare",
    "plot_difference",
    "save_overview",
    "natural_frequencies_hz",
    "unit_label",
]

#: signal units as typeset on the axes (mathtext)
_UNIT_TEX = {
    "m/s^2": "m/s$^2$",
    "rad/s^2": "rad/s$^2$",
    "um": "µm",
    "1": "–",
}
#: signals shown in a scaled unit: name of the SI unit -> (factor, typeset unit)
_SCALED = {"m": (1e6, "µm"), "N/m": (1e-8, "10$^8$ N/m")}
#: readable names of the signals
_NAMES = {
    "dte": "DTE",
    "dte_velocity": "DTE velocity",
    "dte_acceleration": "DTE acceleration",
    "mesh_force": "mesh force",
    "mesh_stiffness": "mesh stiffness",
    "mesh_deflection": "mesh deflection",
    "ax1": "pinion bearing acceleration $a_{x1}$",
    "ay1": "pinion bearing acceleration $a_{y1}$",
    "ax2": "wheel bearing acceleration $a_{x2}$",
    "ay2": "wheel bearing acceleration $a_{y2}$",
}
#: colours of the two runs and of the spectral markers
_C_CRACKED, _C_HEALTHY = "C3", "0.15"
_C_HARM, _C_SIDE, _C_MODE = "C1", "C2", "C4"


def unit_label(unit: str) -> str:
    """A unit string of the signals (``"m/s^2"``) typeset for an axis label (``"m/s$^2$"``)."""
    return _UNIT_TEX.get(unit, unit)


def _display(result, name: str) -> tuple[float, str, str]:
    """(factor, typeset unit, readable name) of a signal for plotting."""
    u = result.unit(name)
    fac, tex = _SCALED.get(u, (1.0, unit_label(u)))
    return fac, tex, _NAMES.get(name, name.replace("_", " "))


def _pyplot():
    # matplotlib is heavy and optional: import on first plot, non-interactive Agg backend for files
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _axes(ax, n=1):
    plt = _pyplot()
    if ax is not None:
        return ax.figure, ax
    fig, ax = plt.subplots(n, 1, figsize=(9, 2.6 * n + 0.6), squeeze=False, layout="constrained")
    return fig, ax[:, 0] if n > 1 else ax[0, 0]


def _legend_outside(ax, **kw):
    """Legend to the right of ``ax``, outside the data area."""
    kw = {"fontsize": 7, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0} | kw
    return ax.legend(**kw)


def natural_frequencies_hz(params) -> np.ndarray:
    """Elastic natural frequencies of the linearised model at the mean mesh stiffness, Hz (rigid mode dropped)."""
    f = linear_natural_frequencies(params)
    return f[f > 1.0]


def _revolution_grid(angle, x):
    """Resample ``x`` per revolution of the cracked gear onto a common angle grid.

    Returns ``(deg, X)``: grid angles in [0, 360) deg and the array ``X`` (revolutions, grid), NaN
    where a (partial) revolution of the record does not cover the angle.
    """
    th = np.unwrap(np.asarray(angle, dtype=float))
    x = np.asarray(x, dtype=float)
    step = (th[-1] - th[0]) / max(th.size - 1, 1)
    n = int(min(max(64, round(2 * math.pi / step)), 8192)) if step > 0 else 64
    deg = np.arange(n) * 360.0 / n
    rev = np.floor(th / (2 * math.pi)).astype(int)  # whole revolutions of the angle: no wrap inside a line
    rows = []
    for r in np.unique(rev):
        idx = np.nonzero(rev == r)[0]
        idx = np.arange(max(idx[0] - 1, 0), min(idx[-1] + 2, th.size))  # neighbours close the seams
        a = np.degrees(th[idx] - 2 * math.pi * r)
        if a.size < 2:
            continue
        row = np.interp(deg, a, x[idx])
        row[(deg < a[0]) | (deg > a[-1])] = np.nan
        rows.append(row)
    return deg, np.array(rows)


def _pitch_lines(ax, z: int, label: bool = True):
    for i in range(z):
        ax.axvline(
            360.0 * i / z,
            color="0.8",
            lw=0.5,
            zorder=0,
            label=f"tooth pitch 360°/{z}" if (label and i == 1) else None,
        )
    ax.axvline(
        0.0, color="k", lw=1.0, ls="--", zorder=1, label="cracked tooth enters contact" if label else None
    )


def _revolution_panel(ax, deg, X, scale, color, style, label_prefix=""):
    """Draw revolutions: synchronous average + min–max band (``style="band"``) or coloured lines."""
    plt = _pyplot()
    n_rev = X.shape[0]
    if style == "lines":
        cmap = plt.get_cmap("viridis")
        for i, row in enumerate(X):
            ax.plot(deg, row * scale, lw=0.7, color=cmap(i / max(n_rev - 1, 1)))
        sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0.5, n_rev + 0.5))
        cb = ax.figure.colorbar(sm, ax=ax, pad=0.01, ticks=range(1, n_rev + 1) if n_rev <= 12 else None)
        cb.set_label("revolution no.", fontsize=8)
        return f"{n_rev} revolutions (colour = revolution no.)"
    with np.errstate(all="ignore"):
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns of a partial record
            mean = np.nanmean(X, axis=0) * scale
            lo, hi = np.nanmin(X, axis=0) * scale, np.nanmax(X, axis=0) * scale
    cover = np.sum(np.isfinite(X), axis=0)
    ax.fill_between(
        deg, lo, hi, color=color, alpha=0.25, lw=0, label=f"{label_prefix}min–max over revolutions"
    )
    ax.plot(deg, mean, color=color, lw=0.8, label=f"{label_prefix}synchronous average")
    c0, c1 = int(cover.min()), int(cover.max())
    cov = f"{c1}" if c0 == c1 else f"{c0}–{c1}"
    return f"synchronous average (line) and min–max band of {cov} revolution(s)"


def plot_signals(result, names=("dte", "mesh_force", "mesh_stiffness"), ax=None):
    """One panel per signal against time (ms). Returns the figure."""
    fig, axes = _axes(None, len(names)) if ax is None else (ax[0].figure, ax)
    axes = np.atleast_1d(axes)
    for a, name in zip(axes, names, strict=True):
        fac, unit, label = _display(result, name)
        a.plot(result.t * 1e3, result[name] * fac, lw=0.8)
        a.set_ylabel(f"{label} ({unit})")
        a.grid(alpha=0.3)
    axes[-1].set_xlabel("time since end of warm-up (ms)")
    axes[0].set_title(f"time histories, {result.params.model} model", fontsize=10)
    return fig


def plot_revolutions(result, signal: str, ax=None, *, style: str = "band", title: str | None = None):
    """The signal against the angle of the cracked gear over one revolution.

    ``style="band"`` (default): the synchronous average over the revolutions of the record (line)
    and the min–max band over them (shaded), so identical revolutions do not hide each other.
    ``style="lines"``: one line per revolution coloured by revolution number (colourbar).
    Angle 0 is where the cracked tooth enters contact (dashed); thin lines mark the tooth pitches.
    Returns the figure.
    """
    if style not in ("band", "lines"):
        raise ValueError(f"style must be 'band' or 'lines'; got {style!r}")
    fig, ax = _axes(ax)
    p = result.params
    fac, unit, label = _display(result, signal)
    deg, X = _revolution_grid(result["angle"], result[signal])
    what = _revolution_panel(ax, deg, X, fac, "C0", style)
    _pitch_lines(ax, p.z_a)
    ax.set_xlabel(f"angle of the cracked gear ({p.angle_gear}) (°)")
    ax.set_ylabel(f"{label} ({unit})")
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_title(title or what, fontsize=8, loc="left")
    ax.grid(alpha=0.2)
    if style == "band":
        _legend_outside(ax)
    return fig


def _spectrum_sel(result, signal, fmax):
    f, A = spectrum(result[signal], result.rate_hz)
    sel = (f > 0) & (f <= fmax)
    return f[sel], A[sel]


def default_fmax(result, natural_hz=None) -> float:
    """Upper frequency of the spectra: 15 % above the highest natural frequency (and >= 6 mesh
    harmonics), at most the Nyquist frequency, Hz."""
    p = result.params
    nat = natural_frequencies_hz(p) if natural_hz is None else np.asarray(natural_hz, dtype=float)
    top = max(6 * p.mesh_frequency, 1.15 * float(nat.max()) if nat.size else 0.0)
    return min(0.5 * result.rate_hz, top)


def plot_spectrum(
    result,
    signal: str,
    ax=None,
    fmax: float | None = None,
    label: str | None = None,
    *,
    natural_hz=None,
    legend: bool = True,
    color: str = "C0",
):
    """Amplitude spectrum (log amplitude) up to above the highest natural frequency.

    Marks the mesh harmonics ``n f_m`` (dashed) and the undamped natural frequencies of the
    linearised model (solid, labelled ``f_i`` on the top axis; ``natural_hz`` overrides them, an
    empty list hides them). Shaft-order sidebands are too close to resolve at this scale; see
    :func:`plot_sidebands`. ``fmax`` defaults to :func:`default_fmax`. Returns the figure.
    """
    fig, ax = _axes(ax)
    p = result.params
    nat = natural_frequencies_hz(p) if natural_hz is None else np.asarray(natural_hz, dtype=float)
    fmax = fmax or default_fmax(result, nat)
    f, A = _spectrum_sel(result, signal, fmax)
    _, unit, name = _display(result, signal)
    ax.semilogy(f / 1e3, A + 1e-300, lw=0.5, color=color, label=label or "spectrum")
    mk = spectral_markers(p.mesh_frequency, p.shaft_frequency, fmax, sidebands=1)
    for i, h in enumerate(mk["harmonics"]):
        ax.axvline(
            h / 1e3,
            color=_C_HARM,
            ls="--",
            lw=0.6,
            alpha=0.6,
            zorder=0,
            label="mesh harmonics $n f_m$" if i == 0 else None,
        )
    nat = nat[nat <= fmax]
    for i, fn in enumerate(nat):
        ax.axvline(
            fn / 1e3,
            color=_C_MODE,
            lw=1.0,
            alpha=0.7,
            zorder=0,
            label="natural frequencies" if i == 0 else None,
        )
    if nat.size:
        top = ax.secondary_xaxis("top")
        top.set_xticks(nat / 1e3, [f"$f_{{{i + 1}}}$" for i in range(nat.size)], fontsize=7, color=_C_MODE)
        top.tick_params(length=2, pad=1)
    ax.set_xlim(0, fmax / 1e3)
    if A.size:
        ax.set_ylim(max(float(A.max()) * 1e-5, 1e-300), float(A.max()) * 3)
    ax.set_xlabel("frequency (kHz)")
    ax.set_ylabel(f"amplitude ({unit})")
    ax.set_title(
        f"{name}: mesh $f_m$ = {p.mesh_frequency:.0f} Hz, shaft $f_s$ = {p.shaft_frequency:.1f} Hz",
        fontsize=8,
        loc="left",
    )
    ax.grid(alpha=0.2, which="major")
    if legend:
        _legend_outside(ax)
    return fig


def plot_sidebands(
    result,
    signal: str,
    ax=None,
    *,
    harmonic: int | None = None,
    orders: int = 5,
    legend: bool = True,
    color: str = "C0",
    label: str | None = None,
):
    """Zoom of the spectrum around one mesh harmonic with its shaft-order sidebands marked.

    ``harmonic`` (default: the largest harmonic of the spectrum) is ``n`` of ``n f_m``; the window is
    ``n f_m +- (orders + 0.5) f_s`` and the sidebands ``n f_m +- j f_s`` (dotted) are marked up to
    ``j = orders``. A crack modulates the mesh once per revolution and raises these sidebands.
    Returns the figure.
    """
    fig, ax = _axes(ax)
    p = result.params
    fm, fs = p.mesh_frequency, p.shaft_frequency
    if harmonic is None:
        harmonic = dominant_harmonic(result, signal)
    fc = harmonic * fm
    lo, hi = fc - (orders + 0.5) * fs, fc + (orders + 0.5) * fs
    f, A = spectrum(result[signal], result.rate_hz)
    sel = (f >= lo) & (f <= hi)
    ax.semilogy(f[sel], A[sel] + 1e-300, lw=0.9, marker=".", ms=3, color=color, label=label or "spectrum")
    ax.axvline(fc, color=_C_HARM, ls="--", lw=0.8, zorder=0, label=f"mesh harmonic {harmonic} $f_m$")
    for j in range(1, orders + 1):
        for s in (-1, 1):
            ax.axvline(
                fc + s * j * fs,
                color=_C_SIDE,
                ls=":",
                lw=0.8,
                zorder=0,
                label="sidebands $\\pm j f_s$" if (j, s) == (1, 1) else None,
            )
    ax.set_xlim(lo, hi)
    ax.set_xlabel("frequency (Hz)")
    _, unit, _ = _display(result, signal)
    ax.set_ylabel(f"amplitude ({unit})")
    df = result.rate_hz / max(result.t.size, 1)
    note = "" if df <= 0.5 * fs else ", too coarse to resolve the sidebands: record < 2 revolutions"
    ax.set_title(f"zoom at {harmonic} $f_m$ (resolution {df:.1f} Hz{note})", fontsize=8, loc="left")
    ax.grid(alpha=0.2)
    if legend:
        _legend_outside(ax)
    return fig


def dominant_harmonic(result, signal: str, fmax: float | None = None, orders: int = 5) -> int:
    """``n`` of the mesh harmonic ``n f_m <= fmax`` whose sidebands ``n f_m +- j f_s``, ``j <= orders``,
    have the largest summed amplitude (where a crack shows most); ``fmax`` defaults to
    :func:`default_fmax`."""
    p = result.params
    fmax = fmax or default_fmax(result)
    f, A = spectrum(result[signal], result.rate_hz)
    n_max = max(1, int(fmax // p.mesh_frequency))
    j = np.concatenate([np.arange(-orders, 0), np.arange(1, orders + 1)])
    score = [
        float(np.sum(np.interp(n * p.mesh_frequency + j * p.shaft_frequency, f, A)))
        for n in range(1, n_max + 1)
    ]
    return int(np.argmax(score)) + 1


def plot_compare(healthy, cracked, signal: str | None = None):
    """Healthy vs cracked side by side: per-revolution signal and spectrum. Returns the figure."""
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


def plot_difference(healthy, cracked, signal: str = "dte", ax=None, *, style: str = "band"):
    """Cracked minus healthy ``signal`` against the angle of the cracked gear over one revolution.

    Both runs share the time grid and the operating point, so the difference isolates what the crack
    adds: a once-per-revolution event while the cracked tooth is in mesh. Drawn like
    :func:`plot_revolutions` (synchronous average and min–max band over the revolutions). Returns the
    figure.
    """
    fig, ax = _axes(ax)
    n = min(healthy.t.size, cracked.t.size)
    d = cracked[signal][:n] - healthy[signal][:n]
    fac, unit, label = _display(cracked, signal)
    deg, X = _revolution_grid(cracked["angle"][:n], d)
    what = _revolution_panel(ax, deg, X, fac, _C_CRACKED, style)
    _pitch_lines(ax, cracked.params.z_a)
    ax.set_xlabel(f"angle of the cracked gear ({cracked.params.angle_gear}) (°)")
    ax.set_ylabel(f"Δ {label} ({unit})")
    ax.set_xlim(0, 360)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_title(f"what the crack adds: cracked − healthy {label}, {what}", fontsize=8, loc="left")
    ax.grid(alpha=0.2)
    if style == "band":
        _legend_outside(ax)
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
    ``healthy`` only rows (a) and (b). ``natural_hz`` overrides the modes marked on the spectra
    (default: :func:`natural_frequencies_hz`). Returns the figure when ``return_figure`` (the caller
    closes it), else None.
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

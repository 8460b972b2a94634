"""Plots of simulation results.

matplotlib is imported inside the functions that draw (a heavy optional dependency; Agg backend for
files). Every function returns the :class:`matplotlib.figure.Figure` it drew on. This module holds
the shared helpers and the time / per-revolution plots; the spectra are in
:mod:`dynamics.spectrum_plots`, the overview figure and the healthy-vs-cracked comparison in
:mod:`dynamics.overview_plots`, the run-up spectrogram in :mod:`dynamics.runup_plots`.
"""

from __future__ import annotations

import math

import numpy as np

from dynamics.models import linear_natural_frequencies
from itvms.docstrings import fill

__all__ = [
    "plot_signals",
    "plot_revolutions",
    "plot_difference",
    "natural_frequencies_hz",
    "unit_label",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "result": """\
result : dynamics.result.SimulationResult
    The simulation (SI time histories; time in s).""",
    "ax": """\
ax : matplotlib.axes.Axes, optional
    Axes to draw on (None: a new figure).""",
}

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
    """A unit string of the signals typeset for an axis label.

    Parameters
    ----------
    unit : str
        A signal unit, e.g. ``"m/s^2"``.

    Returns
    -------
    unit_label : str
        The mathtext label, e.g. ``"m/s$^2$"``.
    """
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
    """Elastic natural frequencies of the linearised model at the mean mesh stiffness (rigid mode dropped).

    Parameters
    ----------
    params : dynamics.params.DynamicsParameters
        Model parameters (SI).

    Returns
    -------
    natural_frequencies_hz : numpy.ndarray
        The natural frequencies, Hz, ascending.
    """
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


@fill(_DOC)
def plot_signals(result, names=("dte", "mesh_force", "mesh_stiffness"), ax=None):
    """One panel per signal against time (ms).

    Parameters
    ----------
    %(result)s
    names : sequence of str
        Signal names of the result (each drawn in its display unit).
    ax : matplotlib.axes.Axes or sequence of Axes, optional
        Axes to draw on (None: a new figure).

    Returns
    -------
    plot_signals : matplotlib.figure.Figure
        The figure drawn on.
    """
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


@fill(_DOC)
def plot_revolutions(result, signal: str, ax=None, *, style: str = "band", title: str | None = None):
    """The signal against the angle of the cracked gear over one revolution.

    Angle 0 is where the cracked tooth enters contact (dashed); thin lines mark the tooth pitches.

    Parameters
    ----------
    %(result)s
    signal : str
        Signal name (drawn in its display unit).
    %(ax)s
    style : {"band", "lines"}
        ``"band"``: the synchronous average over the revolutions of the record (line) and the min–max
        band over them (shaded), so identical revolutions do not hide each other; ``"lines"``: one line
        per revolution coloured by revolution number (colourbar).
    title : str, optional
        Axes title (default: what is drawn).

    Returns
    -------
    plot_revolutions : matplotlib.figure.Figure
        The figure drawn on.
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


@fill(_DOC)
def plot_difference(healthy, cracked, signal: str = "dte", ax=None, *, style: str = "band"):
    """Cracked minus healthy ``signal`` against the angle of the cracked gear over one revolution.

    Both runs share the time grid and the operating point, so the difference isolates what the crack
    adds: a once-per-revolution event while the cracked tooth is in mesh. Drawn like
    :func:`plot_revolutions` (synchronous average and min–max band over the revolutions).

    Parameters
    ----------
    healthy, cracked : dynamics.result.SimulationResult
        The two runs (same time grid).
    signal : str
        Signal name (difference in its display unit, e.g. µm for the DTE).
    %(ax)s
    style : {"band", "lines"}
        As in :func:`plot_revolutions`.

    Returns
    -------
    plot_difference : matplotlib.figure.Figure
        The figure drawn on.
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

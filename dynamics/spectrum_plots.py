"""Spectra of simulation results: the amplitude spectrum up to above the highest natural frequency
and the zoom on the shaft-order sidebands of a mesh harmonic (:mod:`dynamics.diagnostics`).
"""

from __future__ import annotations

import numpy as np

from dynamics.diagnostics import spectral_markers, spectrum
from dynamics.plots import _C_HARM, _C_MODE, _C_SIDE, _axes, _display, _legend_outside, natural_frequencies_hz
from itvms.docstrings import fill

__all__ = ["default_fmax", "plot_spectrum", "plot_sidebands", "dominant_harmonic"]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "result_signal_ax": """\
result : dynamics.result.SimulationResult
    The simulation (SI time histories; time in s).
signal : str
    Signal name (amplitude in its display unit).
ax : matplotlib.axes.Axes, optional
    Axes to draw on (None: a new figure).""",
    "legend_color": """\
legend : bool
    Draw the legend.
color : str
    Colour of the spectrum line.""",
    "result": """\
result : dynamics.result.SimulationResult
    The simulation (SI time histories; time in s).""",
    "label": """\
label : str, optional
    Legend label of the spectrum line.""",
}


def _spectrum_sel(result, signal, fmax):
    f, A = spectrum(result[signal], result.rate_hz)
    sel = (f > 0) & (f <= fmax)
    return f[sel], A[sel]


@fill(_DOC)
def default_fmax(result, natural_hz=None) -> float:
    """Upper frequency of the spectra: 15 % above the highest natural frequency (and at least 6 mesh
    harmonics), at most the Nyquist frequency.

    Parameters
    ----------
    %(result)s
    natural_hz : array_like, optional
        Natural frequencies, Hz (default :func:`natural_frequencies_hz`).

    Returns
    -------
    default_fmax : float
        The frequency, Hz.
    """
    p = result.params
    nat = natural_frequencies_hz(p) if natural_hz is None else np.asarray(natural_hz, dtype=float)
    top = max(6 * p.mesh_frequency, 1.15 * float(nat.max()) if nat.size else 0.0)
    return min(0.5 * result.rate_hz, top)


@fill(_DOC)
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
    linearised model (solid, labelled ``f_i`` on the top axis). Shaft-order sidebands are too close
    to resolve at this scale; see :func:`plot_sidebands`.

    Parameters
    ----------
    %(result_signal_ax)s
    fmax : float, optional
        Upper frequency, Hz (default :func:`default_fmax`).
    %(label)s
    natural_hz : array_like, optional
        Natural frequencies to mark, Hz (default :func:`natural_frequencies_hz`; empty: none).
    %(legend_color)s

    Returns
    -------
    plot_spectrum : matplotlib.figure.Figure
        The figure drawn on.
    """
    fig, ax = _axes(ax)
    p = result.params
    nat = natural_frequencies_hz(p) if natural_hz is None else np.asarray(natural_hz, dtype=float)
    fmax = fmax or default_fmax(result, nat)
    f, A = _spectrum_sel(result, signal, fmax)
    _, unit, name = _display(result, signal)
    ax.semilogy(f / 1e3, A + 1e-300, lw=0.5, color=color, label=label or "spectrum")
    _spectrum_markers(ax, p, nat, fmax)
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


def _spectrum_markers(ax, p, nat, fmax: float) -> None:
    """The mesh harmonics (dashed) and the natural frequencies below ``fmax`` (solid, ``f_i`` on top)."""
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


@fill(_DOC)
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

    The window is ``n f_m +- (orders + 0.5) f_s`` and the sidebands ``n f_m +- j f_s`` (dotted) are
    marked up to ``j = orders``. A crack modulates the mesh once per revolution and raises them.

    Parameters
    ----------
    %(result_signal_ax)s
    harmonic : int, optional
        ``n`` of the mesh harmonic ``n f_m`` (default :func:`dominant_harmonic`).
    orders : int
        Sidebands marked on each side.
    %(legend_color)s
    %(label)s

    Returns
    -------
    plot_sidebands : matplotlib.figure.Figure
        The figure drawn on.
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


@fill(_DOC)
def dominant_harmonic(result, signal: str, fmax: float | None = None, orders: int = 5) -> int:
    """The mesh harmonic whose shaft-order sidebands have the largest summed amplitude (where a crack
    shows most).

    Parameters
    ----------
    %(result)s
    signal : str
        Signal name.
    fmax : float, optional
        Highest harmonic frequency considered, Hz (default :func:`default_fmax`).
    orders : int
        Sidebands ``n f_m +- j f_s``, ``j <= orders``, summed.

    Returns
    -------
    dominant_harmonic : int
        ``n`` of the harmonic ``n f_m``.
    """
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

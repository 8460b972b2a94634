"""Run-up figures: the spectrogram of a vibration signal with the mesh orders and the natural
frequencies overlaid (resonance passages of a speed ramp).

matplotlib is imported inside the functions that draw (:func:`dynamics.plots._pyplot`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.signal import spectrogram

from dynamics.plots import _axes, _display, _pyplot, natural_frequencies_hz
from dynamics.spectrum_plots import default_fmax
from itvms.docstrings import fill

__all__ = ["pinion_speed", "plot_spectrogram", "save_spectrogram"]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "result": """\
result : dynamics.result.SimulationResult
    The simulation (SI time histories; time in s).""",
    "signal": """\
signal : str, optional
    Signal name (default: the vibration signal).""",
}


@fill(_DOC)
def pinion_speed(result, t=None) -> np.ndarray:
    """Nominal pinion speed ``Omega1 + alpha1 t`` at the record times (constant without a run-up).

    Parameters
    ----------
    %(result)s
    t : array_like, optional
        Times since the end of the warm-up, s (default ``result.t``).

    Returns
    -------
    pinion_speed : numpy.ndarray
        The speed, rad/s.
    """
    t = result.t if t is None else np.asarray(t, dtype=float)
    alpha = (result.info.get("ramp") or {}).get("alpha1_rad_s2", 0.0)
    return result.params.speed_rad_s + alpha * t


@fill(_DOC)
def plot_spectrogram(
    result,
    signal: str | None = None,
    ax=None,
    *,
    fmax: float | None = None,
    natural_hz=None,
    orders: int | None = None,
    nperseg: int | None = None,
    dynamic_range_db: float = 80.0,
):
    """Spectrogram of a vibration signal with the mesh orders and the natural frequencies overlaid.

    The PSD of Hann-windowed segments (``scipy.signal.spectrogram``, 75 % overlap) in dB re 1
    unit^2/Hz against the time since the end of the warm-up (top axis: the nominal pinion speed in
    rpm under a run-up). Dashed: the mesh orders ``k z1 Omega1(t) / 2 pi``; dotted: the natural
    frequencies. Where an order crosses a mode a run-up's response peaks (resonance passage).

    Parameters
    ----------
    %(result)s
    %(signal)s
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (None: a new figure).
    fmax : float, optional
        Upper frequency, Hz (default: above the highest natural frequency).
    natural_hz : array_like, optional
        Natural frequencies, Hz (default :func:`dynamics.plots.natural_frequencies_hz`).
    orders : int, optional
        Mesh orders drawn (default: every order that starts below ``fmax``, at most 40).
    nperseg : int, optional
        Segment length, samples (default: the power of two that resolves a quarter of the lowest mesh
        frequency, at least 8 windows per record, 256..16384).
    dynamic_range_db : float
        Colour range below the maximum, dB.

    Returns
    -------
    plot_spectrogram : matplotlib.figure.Figure
        The figure drawn on.
    """
    fig, ax = _axes(ax)
    p = result.params
    sig = signal or result.vibration_signal
    fac, unit, sname = _display(result, sig)
    x = np.asarray(result[sig], dtype=float) * fac
    fs = result.rate_hz
    if nperseg is None:
        nperseg = _default_nperseg(result, x.size)
    nperseg = int(min(nperseg, x.size))
    f, t, S = spectrogram(x - x.mean(), fs=fs, window="hann", nperseg=nperseg, noverlap=3 * nperseg // 4)
    nat = natural_frequencies_hz(p) if natural_hz is None else np.asarray(natural_hz, dtype=float)
    if fmax is None:
        fmax = default_fmax(result, nat)
    fmax = min(float(fmax), fs / 2.0)
    _psd_image(fig, ax, t, f, S, fmax, dynamic_range_db, f"PSD of {sname} (dB re 1 ({unit})$^2$/Hz)")
    _overlay_orders(ax, result, fmax, orders)
    _overlay_modes(ax, nat, fmax)
    ax.set_ylim(0.0, fmax)
    ax.set_xlim(t[0] if t.size else 0.0, t[-1] if t.size else 1.0)
    ax.set_xlabel("time since end of warm-up (s)")
    ax.set_ylabel("frequency (Hz)")
    _spectrogram_title(ax, result, sname, nperseg)
    leg = ax.legend(fontsize=7, loc="upper left", framealpha=0.6)
    leg.get_frame().set_facecolor("0.3")
    for txt in leg.get_texts():
        txt.set_color("w")
    return fig


def _psd_image(fig, ax, t, f, S, fmax: float, dynamic_range_db: float, label: str) -> None:
    """The PSD ``S`` (unit^2/Hz) up to ``fmax`` in dB as an image, ``dynamic_range_db`` below its
    maximum, with its colour bar."""
    keep = f <= fmax
    db = 10.0 * np.log10(np.maximum(S[keep], np.finfo(float).tiny))
    top = float(np.max(db)) if db.size else 0.0
    mesh = ax.pcolormesh(
        t,
        f[keep],
        db,
        shading="nearest",
        cmap="magma",
        vmin=top - dynamic_range_db,
        vmax=top,
        rasterized=True,
    )
    cb = fig.colorbar(mesh, ax=ax, pad=0.01)
    cb.set_label(label, fontsize=8)


def _default_nperseg(result, n: int) -> int:
    """Segment length that resolves the mesh orders: frequency resolution fs/nperseg <= a quarter of
    the lowest mesh frequency of the record, but at least 8 windows over the ``n`` samples
    (256..16384 samples, a power of two)."""
    p = result.params
    ramp = result.info.get("ramp") or {}
    f_mesh = p.mesh_frequency * min(1.0, ramp.get("end_rpm", 1.0) / ramp.get("start_rpm", 1.0))
    need = 4.0 * result.rate_hz / max(f_mesh, 1e-9)
    cap = max(256, n // 8)
    return int(min(16384, cap, max(256, 2 ** math.ceil(math.log2(need)))))


def _overlay_orders(ax, result, fmax: float, orders: int | None) -> None:
    """Dashed mesh-order lines ``k z1 Omega1(t) / 2 pi`` (labels at 1..5 and every fifth)."""
    p = result.params
    tt = np.linspace(0.0, result.t[-1] if result.t.size else 0.0, 200)
    w = pinion_speed(result, tt)
    if orders is None:
        orders = max(1, min(40, int(fmax // max(p.mesh_frequency, 1e-9))))
    for k in range(1, int(orders) + 1):
        ax.plot(
            tt,
            k * p.z1 * w / (2 * math.pi),
            color="w",
            ls="--",
            lw=0.7,
            alpha=0.55,
            label="mesh orders $k z_1 \\Omega_1(t)/2\\pi$" if k == 1 else None,
        )
        if k > 5 and k % 5:
            continue
        ax.annotate(
            f"{k}×",
            (tt[-1], k * p.z1 * w[-1] / (2 * math.pi)),
            color="w",
            fontsize=7,
            xytext=(-14, 3),
            textcoords="offset points",
            bbox={"facecolor": "black", "alpha": 0.5, "lw": 0, "pad": 0.8},
        )


def _overlay_modes(ax, nat, fmax: float) -> None:
    """Dotted lines at the natural frequencies below ``fmax``, each labelled in Hz."""
    for i, fn in enumerate(nat[nat <= fmax]):
        ax.axhline(fn, color="cyan", ls=":", lw=1.3, label="natural frequencies" if i == 0 else None)
        ax.annotate(
            f"{fn:.0f} Hz",
            (0.0, fn),
            xycoords=("axes fraction", "data"),
            color="cyan",
            fontsize=7,
            xytext=(3, 2),
            textcoords="offset points",
            bbox={"facecolor": "black", "alpha": 0.6, "lw": 0, "pad": 1.0},  # legible on any colour
        )


def _spectrogram_title(ax, result, sname: str, nperseg: int) -> None:
    """Axis labels, the rpm axis on top under a run-up, and the title."""
    p = result.params
    fs = result.rate_hz
    ramp = result.info.get("ramp")
    rpm0 = p.speed_rad_s * 60.0 / (2 * math.pi)
    if ramp:
        a = ramp["alpha1_rad_s2"] * 60.0 / (2 * math.pi)  # rpm per second
        sec = ax.secondary_xaxis("top", functions=(lambda s: rpm0 + a * s, lambda r: (r - rpm0) / a))
        sec.set_xlabel("nominal pinion speed (rpm)", fontsize=8)
        what = f"run-up {ramp['start_rpm']:.0f} → {ramp['end_rpm']:.0f} rpm in {ramp['duration_s']:g} s"
    else:
        what = f"constant speed {rpm0:.0f} rpm"
    ax.set_title(
        f"Spectrogram of {sname}, {p.model} model, {what} (Hann, {nperseg} samples = {nperseg / fs * 1e3:.0f} ms)",
        fontsize=9,
        loc="left",
    )


@fill(_DOC)
def save_spectrogram(result, path, signal: str | None = None, **kw) -> None:
    """Save :func:`plot_spectrogram` of ``result`` to ``path``.

    Parameters
    ----------
    %(result)s
    path : path
        Image file (PNG/PDF/SVG by the suffix, 110 dpi).
    %(signal)s
    **kw
        Further options of :func:`plot_spectrogram`.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(10, 5.2), layout="constrained")
    plot_spectrogram(result, signal, ax=ax, **kw)
    fig.savefig(path, dpi=110)
    plt.close(fig)

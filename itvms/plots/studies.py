"""Figures of the parameter studies (paper Figs 10-19): (a) root crack, (b) surface crack.

matplotlib is imported inside the functions (Agg backend), like :mod:`itvms.plots.stiffness`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from itvms.plots import pyplot, save_figure, wrapped_deg
from itvms.studies import CRACK_TYPES, mesh_window_deg

__all__ = ["plot_study"]

_STYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1)), (0, (1, 1)))


def plot_study(path: str | Path, result, *, title: str = "", periods: float = 3.0) -> Path:
    """Two-panel figure of a :class:`itvms.studies.StudyResult` into ``path`` (PNG).

    Healthy stiffness in black (one line when it is the same for every case of the panel, else one
    black line per case in that case's line style), each cracked case a coloured line. The x axis is the
    rotation angle of the cracked gear over ``periods`` mesh periods centred on the cracked tooth's
    meshing interval (shaded); thin vertical lines mark the mesh periods.
    """
    plt = pyplot()

    fig, axes = plt.subplots(len(CRACK_TYPES), 1, figsize=(9.5, 7.0), dpi=120, sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    window = None
    for ax, ct, tag in zip(axes, CRACK_TYPES, "abcdefgh", strict=False):
        cases = [c for c in result.cases if c.crack_type == ct]
        curves = [result.curves[c.key] for c in cases]
        if not curves:
            continue
        ref = curves[0]
        window = mesh_window_deg(ref, periods)
        same_healthy = all(np.allclose(cv.k_healthy, ref.k_healthy, rtol=1e-9, atol=0.0) for cv in curves)
        if same_healthy:
            a, kh = wrapped_deg(ref.angle, ref.k_healthy)
            ax.plot(a, kh / 1e8, color="k", lw=1.5, label="healthy")
        for i, (c, cv) in enumerate(zip(cases, curves, strict=True)):
            st = _STYLES[i % len(_STYLES)]
            a, kh, kc = wrapped_deg(cv.angle, cv.k_healthy, cv.k_cracked)
            if not same_healthy:
                lab = "healthy (line style of its case)" if i == 0 else None
                ax.plot(a, kh / 1e8, color="k", lw=0.9, ls=st, label=lab)
            ax.plot(
                a,
                kc / 1e8,
                color=colors[i % len(colors)],
                lw=1.3,
                ls="-" if same_healthy else st,
                label=c.label,
            )
        T = math.degrees(ref.mesh_period)
        ax.axvspan(0.0, math.degrees(ref.meshing_interval), color="0.93", zorder=0)
        for n in range(int(math.floor(window[0] / T)), int(math.ceil(window[1] / T)) + 1):
            ax.axvline(n * T, color="0.8", lw=0.6, zorder=0)
        ax.set_xlim(*window)
        ax.set_ylabel("I-TVMS (10^8 N/m)")
        ax.set_title(f"({tag}) {ct} crack", fontsize=10, loc="left")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    axes[-1].set_xlabel("rotation angle of the cracked gear (deg)")
    fig.suptitle(f"{title} — model: {result.model}" if title else f"model: {result.model}", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)

"""Figures of the parameter studies (paper Figs 10-19): (a) root crack, (b) surface crack.

matplotlib is imported inside the functions (Agg backend), like :mod:`itvms.plots.stiffness`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from itvms.errors import ConfigError
from itvms.plots import (
    STIFFNESS_LABEL,
    family_colors,
    legend_outside,
    pyplot,
    save_figure,
    shade_contact,
    wrapped_deg,
)
from itvms.studies import CRACK_TYPES, get_study, mesh_window_deg

__all__ = ["plot_study"]


def plot_study(
    path: str | Path, result, *, title: str = "", periods: float = 3.0, return_figure: bool = False
):
    """Two-panel figure of a :class:`itvms.studies.StudyResult` into ``path`` (PNG).

    The cracked cases of a panel are a family of curves coloured in sweep order by a sequential colour
    map (ordered legend titled with the swept parameter); the healthy stiffness is black (one line when
    it is the same for every case of the panel, else one thin dashed line per case in a grey ramp in the
    same order). The x axis is the rotation angle of the cracked gear over ``periods`` mesh periods
    centred on the cracked tooth's meshing interval, which is marked by a bar along the top edge;
    double-tooth contact spans are shaded (legend entries). Returns the path (and the open figure when
    ``return_figure``).

    Parameters
    ----------
    path : path
        PNG file.
    result : itvms.studies.StudyResult
        The study.
    title : str
        Figure title.
    periods : float
        Shown mesh periods.
    return_figure : bool
        Leave the figure open and return it too.

    Returns
    -------
    plot_study : pathlib.Path or tuple
        The path, or ``(path, figure)`` with ``return_figure``.
    """
    plt = pyplot()
    try:
        parameter = get_study(result.name).parameter
    except ConfigError:  # a result built by hand may carry any name
        parameter = "case"

    fig, axes = plt.subplots(
        len(CRACK_TYPES), 1, figsize=(10.5, 7.6), dpi=120, sharex=True, layout="constrained"
    )
    for ax, ct, tag in zip(axes, CRACK_TYPES, "abcdefgh", strict=False):
        cases = [c for c in result.cases if c.crack_type == ct and c.key in result.curves]  # not refused
        curves = [result.curves[c.key] for c in cases]
        if not curves:
            continue
        ref = curves[0]
        window = mesh_window_deg(ref, periods)
        colors = family_colors(len(cases))
        greys = [plt.get_cmap("Greys")(0.45 + 0.5 * i / max(len(cases) - 1, 1)) for i in range(len(cases))]
        same_healthy = all(np.allclose(cv.k_healthy, ref.k_healthy, rtol=1e-9, atol=0.0) for cv in curves)
        if same_healthy:
            a, kh = wrapped_deg(ref.angle, ref.k_healthy)
            ax.plot(a, kh / 1e8, color="k", lw=1.5, label="healthy")
        for i, (c, cv) in enumerate(zip(cases, curves, strict=True)):
            a, kh, kc = wrapped_deg(cv.angle, cv.k_healthy, cv.k_cracked)
            if not same_healthy:
                lab = "healthy (dashed, grey ramp in the same order)" if i == 0 else None
                ax.plot(a, kh / 1e8, color=greys[i], lw=0.9, ls="--", label=lab)
            ax.plot(a, kc / 1e8, color=colors[i], lw=1.3, label=f"cracked, {c.label}")
        ax.set_xlim(*window)
        shade_contact(ax, math.degrees(ref.mesh_period), math.degrees(ref.meshing_interval), window)
        ax.set_ylabel(STIFFNESS_LABEL)
        ax.set_title(f"({tag}) {ct} crack", fontsize=10, loc="left")
        ax.grid(alpha=0.3)
        legend_outside(ax, title=f"{parameter} (sweep order)", title_fontsize=7)
    axes[-1].set_xlabel("rotation angle of the cracked gear (°)")
    head = title or f"I-TVMS vs {parameter}"
    fig.suptitle(f"{head} — contact model: {result.model}", fontsize=11)
    return save_figure(fig, path, return_figure=return_figure)

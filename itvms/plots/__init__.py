"""Figures (matplotlib imported inside the functions that draw; Agg backend, files only).

Conventions: every figure has a title, axes carry units in mathtext (``10$^8$ N/m``, ``µm``), legends
sit outside the data area, families of curves take a sequential colour map in sweep order, and shaded
bands are named in the legend.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from itvms.atomic import atomic_savefig

__all__ = [
    "pyplot",
    "save_figure",
    "wrapped_deg",
    "shade_contact",
    "family_colors",
    "legend_outside",
    "STIFFNESS_LABEL",
]

#: y label of the mesh-stiffness axes (curves are plotted in units of 1e8 N/m)
STIFFNESS_LABEL = "mesh stiffness (10$^8$ N/m)"


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend.

    Returns
    -------
    pyplot : module
        ``matplotlib.pyplot``.
    """
    # matplotlib is heavy and optional: imported on first use, Agg because figures go to files only
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path, *, return_figure: bool = False):
    """Save ``fig`` to ``path`` (creating the directory); close it and return the path, or with
    ``return_figure`` leave it open and return ``(path, fig)``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : path
        Image file (PNG).
    return_figure : bool
        Leave the figure open and return it too.

    Returns
    -------
    save_figure : pathlib.Path or tuple
        The path, or ``(path, figure)`` with ``return_figure``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_savefig(fig, path)
    if return_figure:
        return path, fig
    pyplot().close(fig)
    return path


def wrapped_deg(angle_rad, *values):
    """Angles wrapped to (-180, 180] deg and sorted, with each of ``values`` in the same order.

    The cracked tooth enters contact at angle 0, so a window around 0 shows it with its neighbours.

    Parameters
    ----------
    angle_rad : array_like
        Angles, rad.
    *values : array_like
        Arrays over the same angles (any unit).

    Returns
    -------
    wrapped_deg : tuple of numpy.ndarray
        The sorted angles, deg, then each of ``values`` in their order.
    """
    a = np.degrees(np.asarray(angle_rad, dtype=float))
    a = np.where(a > 180.0, a - 360.0, a)
    order = np.argsort(a, kind="stable")
    return (a[order], *(np.asarray(v)[order] for v in values))


def family_colors(n: int, cmap: str = "viridis"):
    """``n`` distinct colours in sweep order from a sequential colour map (its light end left out).

    Parameters
    ----------
    n : int
        Number of colours.
    cmap : str
        Matplotlib colour map name.

    Returns
    -------
    family_colors : list
        ``n`` RGBA colours.
    """
    cm = pyplot().get_cmap(cmap)
    return [cm(0.85 * i / max(n - 1, 1)) for i in range(n)]


def legend_outside(ax, **kw):
    """Legend to the right of ``ax``, outside its data area.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    **kw
        Passed to ``ax.legend``.

    Returns
    -------
    legend_outside : matplotlib.legend.Legend
        The legend.
    """
    kw = {"fontsize": 7, "loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "borderaxespad": 0.0} | kw
    return ax.legend(**kw)


def shade_contact(ax, mesh_period_deg: float, meshing_interval_deg: float, window, *, labels: bool = True):
    """Shade the double-tooth contact spans and mark the cracked tooth's meshing interval on ``ax``.

    Angle 0 is where the cracked tooth enters contact; it stays in mesh for ``meshing_interval_deg``
    (= contact ratio x mesh period). With a contact ratio between 1 and 2, two tooth pairs share the
    load where ``angle mod T < meshing_interval - T`` (light blue), one pair elsewhere (unshaded).
    The cracked tooth's interval is a dark bar along the top edge of the axes (the y range is extended
    so that it stays clear of the curves; call after plotting). Legend entries are added when
    ``labels``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes over the angle, deg.
    mesh_period_deg : float
        Mesh period T, deg.
    meshing_interval_deg : float
        Meshing interval of the cracked tooth, deg.
    window : tuple of float
        The shown angle range, deg.
    labels : bool
        Add legend entries.
    """
    y0, y1 = ax.get_ylim()
    ax.set_ylim(y0, y1 + 0.07 * (y1 - y0))
    T, E = float(mesh_period_deg), float(meshing_interval_deg)
    lo, hi = window
    d = E - T
    first = True
    if 0.0 < d < T:
        for n in range(int(np.floor(lo / T)) - 1, int(np.ceil(hi / T)) + 1):
            ax.axvspan(
                n * T,
                n * T + d,
                color="#dbe8f6",
                lw=0,
                zorder=0,
                label="double-tooth contact" if (labels and first) else None,
            )
            first = False
    ax.axvspan(
        0.0,
        E,
        ymin=0.97,
        ymax=1.0,
        color="0.35",
        lw=0,
        label=f"cracked tooth in mesh (0 to {E:.1f}°)" if labels else None,
    )
    if labels and 0.0 < d < T:
        # an empty patch: a legend entry for the unshaded spans, no data
        ax.fill_between([], [], facecolor="white", edgecolor="0.6", lw=0.6, label="single-tooth contact")
    ax.set_xlim(lo, hi)

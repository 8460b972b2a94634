"""Figures of the W–M tooth surface: analogues of the paper's Figs 3d, 14 and 16 (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from itvms.assembly import G_CONFIG_UNIT_M
from itvms.atomic import atomic_savefig
from itvms.contact.surface import wm_surface
from itvms.plots import pyplot

__all__ = ["plot_surfaces"]

#: perceptually uniform colour map of the heights (one z scale per figure, shown by a colourbar)
_CMAP = "viridis"


def _grid(D: float, G: float, L: float, seed: int, n: int):
    s = wm_surface(D, G, L, seed=seed)
    x = np.linspace(0.0, L, n)
    X, Y = np.meshgrid(x, x)
    return X * 1e3, Y * 1e3, s.height(X, Y) * 1e6


def _g_tex(G_mm: float) -> str:
    """``G`` in mm as mathtext (``1\\times10^{-4}``)."""
    m, e = f"{G_mm:.0e}".split("e")
    return f"${int(m)}\\times10^{{{int(e)}}}$"


def _panel(fig, pos, X, Y, Z, title, zlim):
    ax = fig.add_subplot(*pos, projection="3d")
    surf = ax.plot_surface(
        X, Y, Z, cmap=_CMAP, linewidth=0, antialiased=False, rstride=1, cstride=1, vmin=zlim[0], vmax=zlim[1]
    )
    ax.set_zlim(*zlim)
    ax.set_xlabel("$x$ (mm)")
    ax.set_ylabel("$y$ (mm)")
    ax.set_zlabel("$z$ (µm)")
    ax.set_title(title, fontsize=9)
    return surf


def _colorbar(fig, surf, axes):
    cb = fig.colorbar(surf, ax=axes, shrink=0.7, pad=0.08)
    cb.set_label("surface height $z$ (µm)")
    return cb


def plot_surfaces(out_dir: str | Path, *, seed: int = 0, n: int = 160, L: float = 1e-3) -> list[Path]:
    """Write PNGs of the W–M surface (G read in mm, as in the configuration) and return their paths.

    * ``wm_fig3d_D2.8_G1e-4.png``: the paper's Fig. 3d (D = 2.8, G = 1e-4).
    * ``wm_fig14_G.png``: Fig. 14 analogue, G = 1e-4, 2e-4, 4e-4 at D = 2.8 (same z scale).
    * ``wm_fig16_D.png``: Fig. 16 analogue, D = 2.6, 2.7, 2.8 at G = 1e-4 (same z scale).

    Parameters
    ----------
    out_dir : str or Path
        Output directory (created if missing).
    seed : int
        Phase seed (the same for every panel, so only D or G changes between panels).
    n : int
        Grid points per side.
    L : float
        Sampling length, m.

    Returns
    -------
    list of pathlib.Path
        The written PNG files.
    """

    plt = pyplot()

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []

    X, Y, Z = _grid(2.8, 1e-4 * G_CONFIG_UNIT_M, L, seed, n)
    fig = plt.figure(figsize=(7, 5.4))
    lim = (float(Z.min()), float(Z.max()))
    surf = _panel(
        fig, (1, 1, 1), X, Y, Z, f"$D$ = 2.8, $G$ = {_g_tex(1e-4)} mm, $R_q$ = {Z.std():.2f} µm", lim
    )
    _colorbar(fig, surf, fig.axes)
    fig.suptitle("Weierstrass–Mandelbrot tooth surface (cf. Zhou et al. 2026, Fig. 3d)", fontsize=11)
    paths.append(out / "wm_fig3d_D2.8_G1e-4.png")
    atomic_savefig(fig, paths[-1], dpi=110, bbox_inches="tight")
    plt.close(fig)

    for name, cases, head in (
        (
            "wm_fig14_G.png",
            [(2.8, G) for G in (1e-4, 2e-4, 4e-4)],
            "W–M surfaces: effect of the roughness amplitude $G$ at $D$ = 2.8 (cf. Zhou et al. 2026, Fig. 14)",
        ),
        (
            "wm_fig16_D.png",
            [(D, 1e-4) for D in (2.6, 2.7, 2.8)],
            f"W–M surfaces: effect of the fractal dimension $D$ at $G$ = {_g_tex(1e-4)} mm "
            "(cf. Zhou et al. 2026, Fig. 16)",
        ),
    ):
        grids = [_grid(D, G * G_CONFIG_UNIT_M, L, seed, n) for D, G in cases]
        lo = min(float(g[2].min()) for g in grids)
        hi = max(float(g[2].max()) for g in grids)
        fig = plt.figure(figsize=(16, 5.0))
        for i, ((D, G), (X, Y, Z)) in enumerate(zip(cases, grids, strict=True)):
            tit = f"({'abc'[i]}) $D$ = {D}, $G$ = {_g_tex(G)} mm, $R_q$ = {Z.std():.2f} µm"
            surf = _panel(fig, (1, 3, i + 1), X, Y, Z, tit, (lo, hi))
        _colorbar(fig, surf, fig.axes)
        fig.suptitle(head + "; same height scale in every panel", fontsize=11)
        paths.append(out / name)
        atomic_savefig(fig, paths[-1], dpi=100, bbox_inches="tight")
        plt.close(fig)
    return paths

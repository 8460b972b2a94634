"""Figures of the W–M tooth surface: analogues of the paper's Figs 3d, 14 and 16 (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from itvms.assembly import G_CONFIG_UNIT_M
from itvms.surface import wm_surface

__all__ = ["plot_surfaces"]


def _grid(D: float, G: float, L: float, seed: int, n: int):
    s = wm_surface(D, G, L, seed=seed)
    x = np.linspace(0.0, L, n)
    X, Y = np.meshgrid(x, x)
    return X * 1e3, Y * 1e3, s.height(X, Y) * 1e6


def _panel(fig, pos, X, Y, Z, title, zlim):
    ax = fig.add_subplot(*pos, projection="3d")
    ax.plot_surface(
        X, Y, Z, cmap="jet", linewidth=0, antialiased=False, rstride=1, cstride=1, vmin=zlim[0], vmax=zlim[1]
    )
    ax.set_zlim(*zlim)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (µm)")
    ax.set_title(title, fontsize=9)
    return ax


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
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []

    X, Y, Z = _grid(2.8, 1e-4 * G_CONFIG_UNIT_M, L, seed, n)
    fig = plt.figure(figsize=(6, 5))
    lim = (float(Z.min()), float(Z.max()))
    _panel(fig, (1, 1, 1), X, Y, Z, f"W–M surface D = 2.8, G = 1e-4 mm, Rq = {Z.std():.2f} µm", lim)
    paths.append(out / "wm_fig3d_D2.8_G1e-4.png")
    fig.savefig(paths[-1], dpi=110, bbox_inches="tight")
    plt.close(fig)

    for name, cases in (
        ("wm_fig14_G.png", [(2.8, G) for G in (1e-4, 2e-4, 4e-4)]),
        ("wm_fig16_D.png", [(D, 1e-4) for D in (2.6, 2.7, 2.8)]),
    ):
        grids = [_grid(D, G * G_CONFIG_UNIT_M, L, seed, n) for D, G in cases]
        lo = min(float(g[2].min()) for g in grids)
        hi = max(float(g[2].max()) for g in grids)
        fig = plt.figure(figsize=(15, 4.6))
        for i, ((D, G), (X, Y, Z)) in enumerate(zip(cases, grids, strict=True)):
            _panel(fig, (1, 3, i + 1), X, Y, Z, f"D = {D}, G = {G:g} mm, Rq = {Z.std():.2f} µm", (lo, hi))
        paths.append(out / name)
        fig.savefig(paths[-1], dpi=100, bbox_inches="tight")
        plt.close(fig)
    return paths

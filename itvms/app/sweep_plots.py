"""Figures of a sweep (``DIR/figures``): indicators against crack depth, spectra against speed (a
map from :data:`MIN_MAP_SPEEDS` speeds on, else one line per speed).

matplotlib is imported inside the functions (only the figure step needs it).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from itvms.app.sweep_spec import SweepSpec
from itvms.app.sweep_store import SweepDir, background_text
from itvms.atomic import atomic_savefig

__all__ = ["MIN_MAP_SPEEDS", "sweep_figures", "indicator_figures", "spectra_maps", "spectra_lines"]

DEPTH = "crack.depth_pct"
SPEED = "operating.speed_rpm"
TORQUE = "operating.torque_Nm"
MAX_FIGURES = 12
#: speeds from which the spectra are drawn as a map against speed: a mesh harmonic is then a ray
#: through at least 5 rows (its slope readable against a resonance's vertical band); with fewer rows
#: the map is a few coloured stripes, and one line per speed shows the same spectra readably
MIN_MAP_SPEEDS = 5

#: (column, axis label, scale to the plotted unit)
PANELS = (
    ("rms", r"RMS [m/s$^2$]", 1.0),
    ("kurtosis", "kurtosis [-]", 1.0),
    ("crest_factor", "crest factor [-]", 1.0),
    ("fm0", "FM0 [-]", 1.0),
    ("fm4", "FM4 [-]", 1.0),
    ("na4", "NA4 [-]", 1.0),
    ("mesh_h1_amp", r"mesh order 1 amplitude [m/s$^2$]", 1.0),
    ("sb_h1", r"1st-order sidebands of mesh order 1, sum [m/s$^2$]", 1.0),
    ("dte_pp", r"DTE peak-to-peak [$\mu$m]", 1e6),
)
#: fixed layouts (figure fractions): matplotlib's constrained layout measures every tick label at
#: each save and doubled the time of a sweep's figure step; these margins fit the labels drawn here
_GRID_MARGINS = {"left": 0.06, "right": 0.9, "bottom": 0.06, "top": 0.9, "wspace": 0.3, "hspace": 0.3}
_GRID_COLORBAR = (0.925, 0.25, 0.012, 0.5)  # left, bottom, width, height
_PAIR_MARGINS = {"left": 0.055, "bottom": 0.1, "top": 0.85, "wspace": 0.18}
_PAIR_COLORBAR = (0.915, 0.1, 0.01, 0.75)
_LABELS = {SPEED: ("speed", "rpm"), TORQUE: ("torque", r"N$\cdot$m")}


def _label(key: str) -> str:
    name, unit = _LABELS.get(key, (key, ""))
    return f"{name} [{unit}]" if unit else name


def _fmt(key: str, v: Any) -> str:
    if isinstance(v, float):
        v = f"{v:g}"
    return f"{key.split('.')[-1]}={v}"


def _slug(items: Sequence[tuple[str, Any]]) -> str:
    s = "_".join(_fmt(k, v) for k, v in items) or "all"
    return "".join(ch if ch.isalnum() or ch in "-_=." else "-" for ch in s).replace("=", "")


def _records(sp: SweepSpec, store: SweepDir) -> list[dict[str, Any]]:
    out = []
    done = store.finished()
    for c in sp.cases:
        if c.case_id not in done:
            continue
        doc = store.read_case(c.case_id)
        if doc["row"].get("status") != "ok":
            continue
        rec = {**doc["row"], **doc["values"], "case_id": c.case_id}
        for suffix in ("", "_ideal"):
            m, p = rec.get(f"sb_h1_m1_amp{suffix}"), rec.get(f"sb_h1_p1_amp{suffix}")
            rec[f"sb_h1{suffix}"] = None if m is None or p is None else m + p
        out.append(rec)
    return out


def _groups(records, keys: list[str]) -> dict[tuple, list[dict]]:
    groups: dict[tuple, list[dict]] = {}
    for r in records:
        groups.setdefault(tuple((k, r[k]) for k in keys), []).append(r)
    return groups


def sweep_figures(sp: SweepSpec, store: SweepDir, tick: Callable[[], object] | None = None) -> list[Path]:
    """All figures the grid allows; returns their paths. ``tick()`` is called after each figure is
    written (a progress bar)."""
    recs = _records(sp, store)
    if not recs:
        return []
    n_speeds = len(sp.grid.get(SPEED, ()))
    spectra = spectra_maps if n_speeds >= MIN_MAP_SPEEDS else spectra_lines
    return indicator_figures(sp, recs, store.figures_dir, tick) + spectra(sp, recs, store, tick)


def indicator_figures(
    sp: SweepSpec, recs: list[dict], out: Path, tick: Callable[[], object] | None = None
) -> list[Path]:
    """One figure per combination of the other grid keys: each indicator against crack depth.

    Lines: one per speed (or torque when the speed is fixed), coloured by a colour map; the depth-0
    (healthy) point is marked; dashed = the ideal (noiseless, point-sampled) twin.
    """
    if DEPTH not in sp.grid or len(sp.grid[DEPTH]) < 2:
        return []
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize

    fam = next((k for k in (SPEED, TORQUE) if k in sp.grid and len(sp.grid[k]) > 1), None)
    others = [k for k in sp.grid if k not in (DEPTH, fam)]
    paths = []
    noise = background_text(sp.settings)
    for gkey, grecs in list(_groups(recs, others).items())[:MAX_FIGURES]:
        fvals: list[Any] = sorted({r[fam] for r in grecs}) if fam else [None]
        cmap = plt.get_cmap("viridis")
        norm = Normalize(min(fvals), max(fvals)) if fam and len(fvals) > 1 else None
        fig, axes = plt.subplots(3, 3, figsize=(13, 10))
        fig.subplots_adjust(**_GRID_MARGINS)
        for ax, (col, ylabel, scale) in zip(axes.flat, PANELS, strict=True):
            for fv in fvals:
                rr = sorted((r for r in grecs if fam is None or r[fam] == fv), key=lambda r: r[DEPTH])
                x = np.array([r[DEPTH] for r in rr], dtype=float)
                colour = cmap(norm(fv)) if norm else "C0"
                for suffix, ls, alpha in (("", "-", 1.0), ("_ideal", "--", 0.45)):
                    key = col if col.startswith("dte") or suffix == "" else f"{col}{suffix}"
                    if col.startswith("dte") and suffix:
                        continue
                    y = np.array([np.nan if r.get(key) is None else r[key] * scale for r in rr])
                    ax.plot(x, y, ls, color=colour, alpha=alpha, marker="o" if not suffix else None, ms=3)
                    if not suffix and x.size and x[0] == 0.0:
                        ax.plot(x[:1], y[:1], "*", ms=11, mfc="none", mec="k", zorder=5)
            ax.set_xlabel("crack depth [%]")
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
            if col in ("fm4", "na4", "kurtosis"):
                ax.axhline(3.0, color="0.5", lw=0.8, ls=":")
        if norm and fam:
            sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
            fig.colorbar(sm, cax=fig.add_axes(_GRID_COLORBAR), label=_label(fam))
        title = ", ".join(_fmt(k, v) for k, v in gkey) or "all cases"
        fig.suptitle(
            f"Condition indicators vs crack depth ({title})\nsolid: measured (background: {noise}); "
            "dashed: ideal (noiseless, point-sampled); star: healthy (depth 0); dotted: 3 (Gaussian)",
            fontsize=10,
        )
        paths.append(_save(fig, out / f"indicators_{_slug(gkey)}.png", tick))
    return paths


def _edges(v: np.ndarray) -> np.ndarray:
    if v.size == 1:
        return np.array([v[0] * 0.95, v[0] * 1.05])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _maxpool(f: np.ndarray, a: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Max of ``a`` over the bins of ``f`` in each cell of ``edges``; a cell narrower than the
    spectrum's resolution (no bin inside: short records) takes the spectrum interpolated at its centre."""
    idx = np.searchsorted(f, edges)
    centre = np.interp(0.5 * (edges[1:] + edges[:-1]), f, a)
    return np.array([a[i:j].max() if j > i else c for i, j, c in zip(idx[:-1], idx[1:], centre, strict=True)])


def _speed_groups(sp: SweepSpec, recs: list[dict]) -> dict[tuple, list[dict]]:
    """The cases by the other grid keys (at most :data:`MAX_FIGURES` groups are drawn)."""
    others = [k for k in sp.grid if k != SPEED]
    groups = _groups(recs, others)
    if len(groups) > MAX_FIGURES and DEPTH in others:
        # keep the shallowest and deepest crack of every other combination
        lo, hi = min(sp.grid[DEPTH]), max(sp.grid[DEPTH])
        groups = {k: v for k, v in groups.items() if dict(k)[DEPTH] in (lo, hi)}
    return groups


def spectra_lines(
    sp: SweepSpec, recs: list[dict], store: SweepDir, tick: Callable[[], object] | None = None
) -> list[Path]:
    """Amplitude spectra of fewer than :data:`MIN_MAP_SPEEDS` speeds: one line per speed, one figure per
    combination of the other grid keys.

    Left: frequency (mesh harmonics of each speed as ticks in its colour, natural frequencies of the
    linearised model dotted). Right: orders of the cracked gear around the first mesh orders (the
    speeds coincide in orders; the shaft-order sidebands are the small peaks beside the mesh orders).
    Log amplitude axis.
    """
    if SPEED not in sp.grid:
        return []
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paths = []
    H = sp.settings.harmonics
    for gkey, grecs in list(_speed_groups(sp, recs).items())[:MAX_FIGURES]:
        grecs = sorted(grecs, key=lambda r: r[SPEED])
        keep = [(r, s) for r in grecs if (s := store.read_spectrum(r["case_id"])) is not None]
        if not keep:
            continue
        r0 = keep[0][0]
        nat = [fn for fn in r0.get("natural_frequencies_hz") or [] if fn > 1.0]
        f_top = max((H + 1.5) * max(r["mesh_frequency_hz"] for r, _ in keep), 1.1 * max(nat, default=0.0))
        fmax = min(float(keep[0][1]["f_hz"][-1]), f_top)
        z = int(round(r0["mesh_frequency_hz"] / r0["shaft_frequency_hz"]))
        orders = np.linspace(0.5 * z, (H + 0.5) * z, 2400)
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(14, 5.5))
        fig.subplots_adjust(**_PAIR_MARGINS, right=0.98)
        for i, (r, spec) in enumerate(keep):
            colour = f"C{i}"
            f, amp = np.asarray(spec["f_hz"]), np.asarray(spec["amp"])
            sel = f <= fmax
            label = f"{r[SPEED]:g} rpm"
            a1.semilogy(f[sel] / 1e3, amp[sel], color=colour, lw=0.7, label=label)
            for n in range(1, H + 2):
                a1.axvline(n * r["mesh_frequency_hz"] / 1e3, ymin=0.0, ymax=0.04, color=colour, lw=1.5)
            a2.semilogy(orders, np.interp(orders * r["shaft_frequency_hz"], f, amp), color=colour, lw=0.7)
        for fn in nat:
            if fn <= fmax:
                a1.axvline(fn / 1e3, color="0.4", ls=":", lw=0.9)
        a1.set_xlim(0, fmax / 1e3)
        a1.set_xlabel("frequency [kHz]")
        a1.set_ylabel(r"amplitude [m/s$^2$] (Hann window, measured)")
        a1.set_title(
            "spectrum (ticks: mesh harmonics of each speed; dotted: natural frequencies)", fontsize=9
        )
        a1.legend(title="pinion speed", fontsize=8)
        a2.set_xlabel(f"order of the cracked gear (mesh order = {z})")
        a2.set_title("order spectrum around the mesh orders (sidebands at mesh order ± k)", fontsize=9)
        for ax in (a1, a2):
            ax.grid(alpha=0.3, which="both")
        title = ", ".join(_fmt(k, v) for k, v in gkey) or "all cases"
        fig.suptitle(
            f"Vibration spectra ({r0.get('signal', '')}) at {len(keep)} speed(s) (fewer than "
            f"{MIN_MAP_SPEEDS}: lines, not a map): {title}",
            fontsize=10,
        )
        paths.append(_save(fig, store.figures_dir / f"spectra_{_slug(gkey)}.png", tick))
    return paths


def _save(fig: Any, path: Path, tick: Callable[[], object] | None) -> Path:
    """Write ``fig`` to ``path`` atomically (110 dpi), close it and advance the progress bar."""
    import matplotlib.pyplot as plt

    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    if tick is not None:
        tick()
    return path


def spectra_maps(
    sp: SweepSpec, recs: list[dict], store: SweepDir, tick: Callable[[], object] | None = None
) -> list[Path]:
    """Amplitude spectra against speed, one figure per combination of the other grid keys.

    Left: frequency (mesh harmonics are rays from the origin, resonances vertical bands; natural
    frequencies of the linearised model dotted). Right: orders of the cracked gear around the first
    mesh orders (mesh orders and the shaft-order sidebands are vertical lines). Log colour scale.
    Drawn from :data:`MIN_MAP_SPEEDS` speeds on (:func:`spectra_lines` below).
    """
    if SPEED not in sp.grid or len(sp.grid[SPEED]) < 2:
        return []
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    groups = _speed_groups(sp, recs)
    paths = []
    H = sp.settings.harmonics
    for gkey, grecs in list(groups.items())[:MAX_FIGURES]:
        grecs = sorted(grecs, key=lambda r: r[SPEED])
        specs = [store.read_spectrum(r["case_id"]) for r in grecs]
        keep = [(r, s) for r, s in zip(grecs, specs, strict=True) if s is not None]
        if len(keep) < 2:
            continue
        speeds = np.array([r[SPEED] for r, _ in keep], dtype=float)
        nat = [fn for fn in keep[0][0].get("natural_frequencies_hz") or [] if fn > 1.0]
        f_top = max((H + 1.5) * max(r["mesh_frequency_hz"] for r, _ in keep), 1.1 * max(nat, default=0.0))
        fmax = min(float(keep[0][1]["f_hz"][-1]), f_top)
        # max-pool onto ~800 frequency cells so that single-bin lines stay visible
        f = np.linspace(0.0, fmax, 801)
        A = np.array([_maxpool(s["f_hz"], s["amp"], f) for _, s in keep])
        f = 0.5 * (f[1:] + f[:-1])
        z = int(round(keep[0][0]["mesh_frequency_hz"] / keep[0][0]["shaft_frequency_hz"]))
        orders = np.linspace(0.5 * z, (H + 0.5) * z, 1200)
        Ao = np.array([np.interp(orders * r["shaft_frequency_hz"], s["f_hz"], s["amp"]) for r, s in keep])
        vmax = float(np.max(A))
        norm = LogNorm(
            vmin=max(vmax * 1e-5, float(np.percentile(A[A > 0], 5)) if np.any(A > 0) else 1e-12), vmax=vmax
        )
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(14, 5.5))
        fig.subplots_adjust(**_PAIR_MARGINS, right=0.9)
        m = a1.pcolormesh(f / 1e3, speeds, A, shading="nearest", norm=norm, cmap="magma")
        for n in range(1, H + 2):
            a1.plot(
                n * keep[0][0]["mesh_frequency_hz"] / speeds[0] * speeds / 1e3,
                speeds,
                "w--",
                lw=0.6,
                alpha=0.6,
            )
        for fn in keep[0][0].get("natural_frequencies_hz") or []:
            if 1.0 < fn <= fmax:
                a1.axvline(fn / 1e3, color="c", ls=":", lw=0.9)
        a1.set_xlim(0, fmax / 1e3)
        a1.set_ylim(_edges(speeds)[0], _edges(speeds)[-1])
        a1.set_xlabel("frequency [kHz]")
        a1.set_ylabel("pinion speed [rpm]")
        a1.set_title("spectrum (dashed: mesh harmonics, dotted: natural frequencies)", fontsize=9)
        a2.pcolormesh(orders, speeds, Ao, shading="nearest", norm=norm, cmap="magma")
        a2.set_xlabel(f"order of the cracked gear (mesh order = {z})")
        a2.set_ylabel("pinion speed [rpm]")
        a2.set_title("order spectrum around the mesh orders (sidebands at mesh order ± k)", fontsize=9)
        fig.colorbar(
            m, cax=fig.add_axes(_PAIR_COLORBAR), label=r"amplitude [m/s$^2$] (Hann window, measured)"
        )
        title = ", ".join(_fmt(k, v) for k, v in gkey) or "all cases"
        fig.suptitle(
            f"Vibration spectra ({keep[0][0].get('signal', '')}) against speed: {title}", fontsize=10
        )
        paths.append(_save(fig, store.figures_dir / f"spectra_map_{_slug(gkey)}.png", tick))
    return paths

"""``validation.md``, ``validation.json`` and the figures of ``itvms validate``."""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from itvms.app.validation.check import KINDS, Check, Group
from itvms.atomic import atomic_savefig, atomic_write_text

__all__ = ["summary_line", "to_json", "write_markdown", "write_json", "write_figures", "counts"]


def counts(checks: Sequence[Check]) -> dict[str, Any]:
    """Number of checks by status (pass / fail / deviation / skip), in total, and per kind
    (``"validation"``, ``"consistency"``: the same counts)."""

    def tally(cs: Sequence[Check]) -> dict[str, int]:
        out = {"total": len(cs), "pass": 0, "fail": 0, "deviation": 0, "skip": 0}
        for c in cs:
            out[c.status] += 1
        return out

    out: dict[str, Any] = tally(checks)
    out["by_kind"] = {k: tally([c for c in checks if c.kind == k]) for k in KINDS}
    return out


def summary_line(checks: Sequence[Check]) -> str:
    """One line: 'PASS — 93 checks (validation 60: 57 pass, 0 fail, 3 documented deviations; consistency
    33: 33 pass, 0 fail), 0 skipped' (failing quantities listed). Documented deviations from the paper
    are reported, they do not fail the run."""
    n = counts(checks)
    head = "PASS" if n["fail"] == 0 else "FAIL"
    parts = []
    for k in KINDS:
        m = n["by_kind"][k]
        dev = f", {m['deviation']} documented deviations" if m["deviation"] else ""
        parts.append(f"{k} {m['total']}: {m['pass']} pass, {m['fail']} fail{dev}")
    line = f"{head} — {n['total']} checks: {n['pass']} pass, {n['fail']} fail ({'; '.join(parts)}), {n['skip']} skipped"
    failed = [c.quantity for c in checks if c.status == "fail"]
    if failed:
        line += "; failing: " + "; ".join(failed)
    return line


def to_json(checks: Sequence[Check], meta: dict[str, Any]) -> dict[str, Any]:
    """The ``--json`` / ``validation.json`` object: ``{"summary", "meta", "checks": [...]}``."""
    return {"summary": counts(checks), "meta": meta, "checks": [c.to_json() for c in checks]}


def _num(v: Any, unit: str = "") -> str:
    if isinstance(v, str):
        return v
    if v is None:
        return "—"
    v = float(v)
    if not math.isfinite(v):
        return str(v)
    u = (
        f" {unit}"
        if unit and unit not in ("%", "% points")
        else (" %" if unit == "%" else (" pp" if unit else ""))
    )
    if v != 0.0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
        return f"{v:.4g}{u}"
    return f"{v:.4g}{u}"


def _dev(c: Check) -> str:
    d = c.deviation
    if d is None:
        return "—"
    if c.unit in ("%", "% points"):
        return f"{d:+.3g} {'%' if c.unit == '%' else 'pp'}"
    if "%" in c.tolerance:
        return f"{100.0 * d:+.2f} %"
    return f"{d:.2e}"


def _cell(s: str) -> str:
    return str(s).replace("|", "\\|").replace("\n", " ")


def write_markdown(
    path: Path, groups: Sequence[Group], meta: dict[str, Any], figures: Sequence[Path]
) -> Path:
    """The report: summary line at the top, one table per group, the ISO coefficient table, figures."""
    checks = [c for g in groups for c in g.checks]
    lines = [
        "# itvms validation report",
        "",
        f"**{summary_line(checks)}**",
        "",
        f"Mode: {'quick' if meta.get('quick') else 'full'}; run time {meta.get('runtime_s', float('nan')):.1f} s; "
        f"itvms {meta.get('version', '?')}. Rows of kind *validation* compare a quantity of this model with a "
        "source outside the code (a standard, a published formula, fit or closed form, an independent "
        "computation, or a finding of the paper); rows of kind *consistency* check the code against itself "
        "(convergence, conservation, limits). `ours` is the model, `deviation` = ours/reference − 1 or the "
        "measured error, `fails if` the values that would fail the row. *deviation* = a documented "
        "disagreement with the paper (docs/model/deviations.md): reported, not a failure of the run.",
        "",
        _kind_table(checks),
        "",
    ]
    by_name = {p.stem: p for p in figures}
    for g in groups:
        n = counts(g.checks)
        dev = f", {n['deviation']} documented deviations" if n["deviation"] else ""
        lines += [f"## {g.title}", "", f"{n['pass']} pass, {n['fail']} fail{dev}, {n['skip']} skipped.", ""]
        lines += [
            "| # | kind | quantity | source | ours | reference | deviation | tolerance | fails if | why this tolerance | result |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for i, c in enumerate(g.checks, 1):
            res = {"pass": "pass", "fail": "**FAIL**", "skip": "skip", "deviation": "deviation"}[c.status]
            why = c.why + (f" — documented deviation: {c.known_deviation}" if c.status == "deviation" else "")
            lines.append(
                "| "
                + " | ".join(
                    _cell(x)
                    for x in (
                        str(i),
                        c.kind,
                        c.quantity,
                        c.source,
                        _num(c.ours, c.unit),
                        _num(c.reference, c.unit),
                        _dev(c),
                        c.tolerance,
                        c.fails_if or "—",
                        why,
                        res,
                    )
                )
                + " |"
            )
        lines.append("")
        if g.notes:
            lines += [g.notes, ""]
        for stem in FIGURES.get(g.key, ()):
            if stem in by_name:
                lines += [f"![{stem}](figures/{by_name[stem].name})", ""]
    atomic_write_text(path, "\n".join(lines) + "\n")
    return path


def _kind_table(checks: Sequence[Check]) -> str:
    """Counts per kind and status, as a Markdown table."""
    n = counts(checks)
    rows = [
        "| kind | checks | pass | fail | documented deviation | skipped |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for k in KINDS:
        m = n["by_kind"][k]
        rows.append(f"| {k} | {m['total']} | {m['pass']} | {m['fail']} | {m['deviation']} | {m['skip']} |")
    return "\n".join(rows)


def write_json(path: Path, checks: Sequence[Check], meta: dict[str, Any]) -> Path:
    atomic_write_text(path, json.dumps(to_json(checks, meta), indent=1, allow_nan=False) + "\n")
    return path


#: figures drawn per group key
FIGURES = {
    "iso": ("iso6336_stiffness",),
    "quadrature": ("quadrature_convergence",),
    "hertz": ("hertz_dry_limit",),
    "film": ("film_vs_pan_hamrock",),
    "trends": ("section3_trends",),
}


def write_figures(out_dir: Path, groups: Sequence[Group]) -> list[Path]:
    """PNG figures of the groups that carry figure data.

    Parameters
    ----------
    out_dir : pathlib.Path
        Directory of the figures (created).
    groups : sequence of Group
        The report's groups; those of :data:`_FIGURES` with their figure data get a figure.

    Returns
    -------
    list of pathlib.Path
        The written PNG files.
    """
    # matplotlib is heavy and only needed for the report files: imported here, with the Agg backend
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    data = {g.key: g for g in groups}
    written: list[Path] = []
    for key, needs, draw, stem in _FIGURES:
        if key not in data or (needs and not data[key].data.get(needs)):
            continue
        fig = draw(plt, data[key])
        if fig is None:
            continue
        p = out_dir / f"{stem}.png"
        atomic_savefig(fig, p, dpi=110, bbox_inches="tight")
        plt.close(fig)
        written.append(p)
    return written


def _label(ax, xlabel: str, ylabel: str, title: str) -> None:
    """Axis labels, title and the legend right of the axes (no frame)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)


def _fig_iso(plt, g: Group):
    """Dry healthy mesh stiffness against ISO 6336-1 method B, per gear pair (bars)."""
    rows = g.data["iso_rows"]
    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(8, 4.2))
    wdt = 0.2
    bars = (
        ("iso_single", "ISO 6336-1 c′·b", "#9ecae1"),
        ("ours_single", "ours: max single-pair k", "#3182bd"),
        ("iso_mesh", "ISO 6336-1 c_γα·b", "#fdae6b"),
        ("ours_mean", "ours: mean mesh k", "#e6550d"),
    )
    for i, (key, label, color) in enumerate(bars):
        offset = (i - 0.5 * (len(bars) - 1)) * wdt
        ax.bar(x + offset, [r[key] / 1e8 for r in rows], wdt, label=label, color=color)
    ax.set_xticks(x, [r["case"].replace(", ", "\n") for r in rows])
    _label(
        ax,
        "gear pair (tooth numbers z1/z2, profile shifts x1/x2)",
        "stiffness (10⁸ N/m)",
        "Dry healthy mesh stiffness vs ISO 6336-1 method B",
    )
    return fig


def _fig_quadrature(plt, g: Group):
    """Convergence of the tooth-compliance quadrature with the Gauss-Legendre nodes."""
    q = g.data["quadrature"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for (name, errs), mk in zip(q.items(), "osd", strict=False):
        n = np.array(sorted(errs))
        e = np.maximum([errs[k] for k in n], 1e-17)
        ax.semilogy(n, e, marker=mk, label=name)
    ax.axhline(1e-6, color="0.4", ls="--", lw=1)
    ax.annotate(
        "target 1e-6",
        xy=(1.0, 1e-6),
        xycoords=("axes fraction", "data"),
        xytext=(-4, 3),
        textcoords="offset points",
        ha="right",
        color="0.3",
        fontsize=8,
    )
    ax.axvline(24, color="0.7", ls=":", lw=1)
    _label(
        ax,
        "Gauss–Legendre nodes per sub-interval n",
        "max |λ(n)/λ(64) − 1| over the profile (–)",
        "Tooth-compliance quadrature convergence (default n = 24)",
    )
    return fig


def _fig_hertz(plt, g: Group):
    """EHL pressure in the dry limit against the Hertz ellipse."""
    h = g.data["hertz"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(h["x_over_a"], h["p_hertz"] / 1e9, "k--", lw=1.2, label="Hertz ellipse (Johnson 1985, eq. 4.45)")
    ax.plot(h["x_over_a"], h["p"] / 1e9, color="#3182bd", lw=1.5, label="EHL solver")
    ax.set_xlim(-1.5, 1.5)
    _label(
        ax,
        "x / a (Hertz half-widths)",
        "pressure (GPa)",
        f"EHL dry limit: w = {h['w']:.3g} N/m, u = {h['u']} m/s",
    )
    return fig


def _fig_film(plt, g: Group):
    """Smooth EHL film against the Pan-Hamrock and Dowson-Higginson fits (ratio maps)."""
    f = g.data["film"]
    loads, R, U, dev = f["loads"], f["R"], f["U"], f["dev"]
    keys = list(dev)
    fig, axes = plt.subplots(
        1, len(keys), figsize=(4.3 * len(keys), 3.8), squeeze=False, layout="constrained"
    )
    for ik, k in enumerate(keys):
        ax = axes[0, ik]
        ratio = 1.0 + dev[k]
        im = ax.imshow(ratio, origin="lower", cmap="RdBu_r", vmin=0.8, vmax=1.2, aspect="auto")
        for iw in range(loads.size):
            for ip in range(R.size):
                ax.text(ip, iw, f"{ratio[iw, ip]:.2f}", ha="center", va="center", fontsize=7)
        ax.set_xticks(range(R.size), [f"{r * 1e3:.1f}\n{u:.2f}" for r, u in zip(R, U, strict=True)])
        ax.set_yticks(range(loads.size), [f"{w / 1e3:.0f}" for w in loads])
        ax.set_xlabel("position on the path: R (mm) / u (m/s)")
        if ik == 0:
            ax.set_ylabel("load per length w (kN/m)")
        quantity, fit_name = k.split(" / ")
        ax.set_title(f"{quantity}: ours / {fit_name}", fontsize=9)
    fig.colorbar(im, ax=axes, shrink=0.8, label="ratio ours / fit (–)")
    fig.suptitle("Smooth EHL film (flooded inlet) vs Pan–Hamrock (1989) and Dowson–Higginson (1966)")
    return fig


def _fig_trends(plt, g: Group):
    """The measured effect of each section-3 finding (horizontal bars)."""
    cs = [c for c in g.checks if c.unit in ("%", "% points") and isinstance(c.ours, float)]
    if not cs:
        return None
    fig, ax = plt.subplots(figsize=(8, 0.26 * len(cs) + 1.2))
    y = np.arange(len(cs))[::-1]
    colors = [{"pass": "#31a354", "deviation": "#fd8d3c"}.get(c.status, "#de2d26") for c in cs]
    ax.barh(y, [c.ours for c in cs], color=colors)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(y, [_short(c.quantity) for c in cs], fontsize=7)
    ax.set_xlabel("measured change (% of the stiffness, or % points)")
    ax.set_title("Section-3 findings: measured effect (green: as the paper, orange: documented deviation)")
    return fig


#: the report's figures: (group key, figure data it needs (None: its checks), draw(plt, group), file stem)
_FIGURES = (
    ("iso", "iso_rows", _fig_iso, "iso6336_stiffness"),
    ("quadrature", "quadrature", _fig_quadrature, "quadrature_convergence"),
    ("hertz", "hertz", _fig_hertz, "hertz_dry_limit"),
    ("film", "film", _fig_film, "film_vs_pan_hamrock"),
    ("trends", None, _fig_trends, "section3_trends"),
)


def _short(q: str) -> str:
    """The quantity without its trailing parenthetical details, at most 95 characters."""
    head = re.sub(r"\s*\([^()]*\)\s*$", "", q).strip().rstrip(":")
    return head if len(head) <= 95 else head[:92] + "…"

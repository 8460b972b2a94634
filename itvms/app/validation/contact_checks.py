"""Validation of the contact layer: Hertz closed forms and the EHL film against published fits."""

from __future__ import annotations

import itertools
import math

import numpy as np

from itvms.app.validation.check import Check, Group, bound_check, relative_check
from itvms.app.validation.references import (
    half_space_line_contact,
    johnson_contact_modulus,
    johnson_half_width,
    johnson_max_pressure,
)
from itvms.assembly import assemble
from itvms.config import Config
from itvms.contact import hertz_half_width, hertz_max_pressure
from itvms.contact.ehl import (
    Lubricant,
    dowson_higginson_hmin,
    lubricant_laws,
    pan_hamrock,
    solve_line_contact,
)
from itvms.contact.ehl.operating import pitch_point_conditions

__all__ = ["hertz_group", "film_group", "FILM_KEYS"]

HERTZ_A = "Johnson (1985), Contact Mechanics, eq. 4.43: a = (4 P R / π E*)^½"
HERTZ_P = "Johnson (1985), Contact Mechanics, eq. 4.45: p0 = (P E* / π R)^½, p = p0 (1 − x²/a²)^½"
HALF_SPACE = (
    "independent numerical solution of the 2-D frictionless contact on the elastic half-space "
    "(strip loads, Johnson 1985 eq. 2.25b; active-set contact)"
)

PH = "Pan & Hamrock (1989), ASME J. Tribol. 111, 246–251"
DH = "Dowson & Higginson (1966/1977), Elasto-Hydrodynamic Lubrication: h_min/R = 2.65 U^0.70 G^0.54 W^−0.13"

#: the film ratios compared
FILM_KEYS = ("h_c / Pan–Hamrock", "h_min / Pan–Hamrock", "h_min / Dowson–Higginson")
FILM_SOURCES = {
    "h_c / Pan–Hamrock": PH + ": h_c/R = 2.922 W^−0.166 U^0.692 G^0.470",
    "h_min / Pan–Hamrock": PH + ": h_min/R = 1.714 W^−0.128 U^0.694 G^0.568",
    "h_min / Dowson–Higginson": DH,
}
#: inlet and grid of the comparison with the fits (fully flooded, as the fits)
FLOODED_X_IN, FLOODED_NODES = -8.0, 512
#: documented disagreement (docs/model/ehl.md): the converged solution above the Pan–Hamrock fits at large W
FILM_DEVIATION = (
    "the converged isothermal solution (Roelands Z = 0.68, Dowson–Higginson density) lies above the "
    "Pan–Hamrock fits at the large load parameter W of the start of the path (small R), docs/model/ehl.md"
)


def _lubricant(cfg: Config) -> Lubricant:
    return lubricant_laws(assemble(cfg).lubricant)


def _pitch_point(cfg: Config):
    a = assemble(cfg)
    return pitch_point_conditions(a.gear.pair(), a.material, a.operating)


def hertz_group(cfg: Config, *, quick: bool = False) -> Group:
    """The contact module's Hertz half-width and peak pressure against an independent numerical
    half-space solution, and the EHL solver's dry limit against the Hertz ellipse."""
    pp = _pitch_point(cfg)
    material = assemble(cfg).material
    e_star = johnson_contact_modulus(material.E, material.nu)
    n = 200 if quick else 400
    a_num, p_num, _, _ = half_space_line_contact(pp.w, pp.R, e_star, n)
    strip = 2.0 * 1.6 * 2.0 * math.sqrt(pp.w * pp.R / e_star) / n
    case = f"pitch point, w {pp.w:.4g} N/m, R {pp.R * 1e3:.4g} mm"
    why = (
        f"the independent solution resolves the contact edge to one strip ({strip * 1e6:.2f} µm = "
        f"{strip / a_num:.1%} of a, {n} strips); the E′/E* mix-up (factor 2) would move a by 41 %"
    )
    tol = strip / a_num
    checks = [
        relative_check(
            f"contact.{hertz.__name__} ({case}) vs the numerical half-space contact",
            HALF_SPACE,
            hertz(pp.w, pp.R, pp.E_reduced),
            numerical,
            tol,
            why,
            unit=unit,
            group="hertz",
        )
        for hertz, numerical, unit in ((hertz_half_width, a_num, "m"), (hertz_max_pressure, p_num, "Pa"))
    ]
    dry, data = _ehl_dry_limit(cfg, pp, e_star)
    return Group(
        "hertz",
        "Hertz line contact: contact module vs an independent half-space solution, EHL dry limit",
        tuple(checks + dry),
        {"hertz": data},
        "The numerical half-space solution (itvms.app.validation.references.half_space_line_contact) "
        "uses Johnson's strip-load displacement (eq. 2.25b), not the Hertz formulas.",
    )


def _ehl_dry_limit(cfg: Config, pp, e_star: float) -> tuple[list[Check], dict]:
    """EHL solver at heavy load and very slow rolling (film ≪ a²/R) against the Hertz ellipse."""
    w, u = 3e5, 0.01
    r = solve_line_contact(w, pp.R, u, pp.E_reduced, _lubricant(cfg), nodes=256)
    a = johnson_half_width(w, pp.R, e_star)
    p0 = johnson_max_pressure(w, pp.R, e_star)
    X = r.x / a
    p_ell = p0 * np.sqrt(np.clip(1.0 - X**2, 0.0, None))
    rms = float(np.sqrt(np.mean((r.p - p_ell) ** 2)) / np.sqrt(np.mean(p_ell**2)))
    edge = float(X[np.nonzero(r.p > 0)[0][-1]])
    dl = f"EHL dry limit, w {w:.3g} N/m, u {u} m/s"
    why_shape = (
        f"film h_c = {r.h_central * 1e9:.1f} nm ≪ a²/R: the pressure is the Hertz ellipse except for the inlet "
        "meniscus and the outlet constriction, a few grid cells wide (256 nodes: 3 % of the zone)"
    )
    data = {"x_over_a": X, "p": r.p, "p_hertz": p_ell, "p0": p0, "w": w, "u": u}
    checks = [
        relative_check(f"p_max ({dl})", HERTZ_P, r.p_max, p0, 0.03, why_shape, unit="Pa", group="hertz"),
        bound_check(
            f"pressure vs Hertz ellipse, rms/rms ({dl})",
            HERTZ_P,
            rms,
            "ellipse",
            rms,
            None,
            0.03,
            why_shape,
            group="hertz",
        ),
        bound_check(
            f"end of the pressurised zone x/a ({dl})",
            HERTZ_A,
            edge,
            1.0,
            edge,
            0.95,
            1.1,
            "the outlet spike/constriction sits just inside the Hertz edge; ±1 grid cell (0.02 a) plus the constriction width",
            group="hertz",
        ),
        relative_check(
            f"load balance ∫p dx ({dl})",
            "equilibrium: ∫ p dx = w (load per unit length)",
            float(np.trapezoid(r.p, r.x)),
            w,
            1e-9,
            "the solver imposes the load balance on the trapezoidal rule to its Newton tolerance",
            unit="N/m",
            group="hertz",
            kind="consistency",
        ),
    ]
    return checks, data


def film_group(cfg: Config, *, quick: bool = False) -> Group:
    """Central and minimum film of the EHL solver along the path of contact vs Pan–Hamrock and
    Dowson–Higginson (flooded inlet, like the fits), the Table 1 inlet's starvation, grid refinement."""
    a = assemble(cfg)
    pair, lub = a.gear.pair(), _lubricant(cfg)
    pp = _pitch_point(cfg)
    n_pos, fractions = (3, (0.2, 1.1)) if quick else (5, (0.2, 0.5, 1.1))
    s_pos = np.linspace(pair.s_start, pair.s_end, n_pos)
    R = np.array([float(pair.curvature_radius(s)) for s in s_pos])
    U = np.array([float(pair.entrainment_speed(s, a.operating.omega1)) for s in s_pos])
    loads = pp.w * np.array(fractions)
    shape = (loads.size, n_pos)
    ours = {k: np.zeros(shape) for k in FILM_KEYS}
    fit = {k: np.zeros(shape) for k in FILM_KEYS}
    spread = 0.0
    for (iw, w), (ip, (Ri, ui)) in itertools.product(enumerate(loads), enumerate(zip(R, U, strict=True))):
        r = solve_line_contact(w, Ri, ui, pp.E_reduced, lub, x_in=FLOODED_X_IN, nodes=FLOODED_NODES)
        hc, hmin = pan_hamrock(w, Ri, ui, pp.E_reduced, lub)
        dh = dowson_higginson_hmin(w, Ri, ui, pp.E_reduced, lub)
        spread = max(spread, abs(hmin / dh - 1.0))
        for key, h, f in zip(FILM_KEYS, (r.h_central, r.h_min, r.h_min), (hc, hmin, dh), strict=True):
            ours[key][iw, ip], fit[key][iw, ip] = h, f
    dev = {k: ours[k] / fit[k] - 1.0 for k in FILM_KEYS}
    why = (
        f"the two published fits of the same isothermal physics differ from each other by up to {spread:.1%} "
        "over these points (Pan–Hamrock h_min vs Dowson–Higginson h_min, computed from the formulas): no solver "
        "can be held closer to either fit than that; a film off by a factor (wrong viscosity law, modulus or "
        "speed) moves the ratio by tens of %"
    )
    checks: list[Check] = []
    for key in FILM_KEYS:
        d = dev[key]
        for side, idx in (
            ("lowest", np.unravel_index(np.argmin(d), d.shape)),
            ("highest", np.unravel_index(np.argmax(d), d.shape)),
        ):
            iw, ip = idx
            where = f"w {loads[iw]:.3g} N/m, R {R[ip] * 1e3:.2f} mm, u {U[ip]:.3g} m/s"
            checks.append(
                bound_check(
                    f"{key} − 1, {side} over {d.size} points along the path ({where})",
                    FILM_SOURCES[key],
                    float(ours[key][idx]),
                    float(fit[key][idx]),
                    float(d[idx]),
                    -spread,
                    spread,
                    why,
                    unit="m",
                    group="film",
                    fmt="{:+.1f}",
                    percent=True,
                    known_deviation=FILM_DEVIATION if "Pan" in key else "",
                )
            )
    checks += _film_consistency(pp, lub, quick)
    notes = (
        f"Points: {n_pos} positions along the path of contact (R, u of the Table 1 pair at "
        f"{a.operating.torque:g} N m) × pair loads {', '.join(f'{f:g}' for f in fractions)} × F/b; flooded inlet "
        f"x_in = {FLOODED_X_IN:g} b, {FLOODED_NODES} nodes, as the fits assume. The Table 1 domain "
        "(−4 b) is checked for starvation separately."
    )
    data = {"film": {"loads": loads, "positions": s_pos, "R": R, "U": U, "dev": dev}}
    return Group(
        "film",
        "Smooth EHL film vs Pan–Hamrock (1989) and Dowson–Higginson (1966)",
        tuple(checks),
        data,
        notes,
    )


def _film_consistency(pp, lub, quick: bool) -> list[Check]:
    """The Table 1 inlet (−4 b) can only starve the film; the 256-node grid has converged."""
    w, R = 0.2 * pp.w, pp.R
    short = solve_line_contact(w, R, pp.u, pp.E_reduced, lub)
    long = solve_line_contact(w, R, pp.u, pp.E_reduced, lub, x_in=FLOODED_X_IN, nodes=FLOODED_NODES)
    d = short.h_central / long.h_central - 1.0
    checks = [
        bound_check(
            f"Table 1 inlet x_in = −4 b vs flooded x_in = {FLOODED_X_IN:g} b at the light load w {w:.3g} N/m: "
            "h_c(−4 b)/h_c(flooded) − 1",
            "inlet starvation (Wedeven, Evans & Cameron 1971): a shorter inlet cannot build a thicker film",
            short.h_central,
            long.h_central,
            d,
            None,
            0.005,
            "a starved inlet lowers the film; + 0.5 % allows the grid difference between the two domains",
            unit="m",
            group="film",
            fmt="{:+.1f}",
            percent=True,
            kind="consistency",
        )
    ]
    if not quick:
        hcs, prev = [], None
        for nodes in (256, 511, 1021):  # (n − 1) halves the spacing, coarse nodes kept
            prev = solve_line_contact(pp.w, R, pp.u, pp.E_reduced, lub, nodes=nodes, warm_start=prev)
            hcs.append(prev.h_central)
        e = abs(hcs[0] / hcs[2] - 1.0)
        checks.append(
            bound_check(
                "grid refinement at the pitch point: |h_c(256)/h_c(1021) − 1|",
                "grid convergence (self-refinement, spacing halved twice)",
                e,
                "h_c(1021 nodes)",
                e,
                None,
                5e-3,
                "the 256-node production grid must be within 0.5 % of the finest grid, far inside the fit bands",
                group="film",
                kind="consistency",
            )
        )
    return checks

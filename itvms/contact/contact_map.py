"""Contact stiffness map of the integrated model (paper sections 2.1-2.4) along the path of contact.

The contact stiffness k_c = k_r + k_o of a tooth pair depends on its position s on the line of action
(radius of curvature R, entrainment speed u, local roughness) and on the pair's load F. It is
computed on a grid and interpolated, so the load-sharing iteration of :mod:`itvms.mesh` can ask for
any (s, F):

1. *Film*: the smooth-surface isothermal EHL solution (:func:`itvms.contact.ehl.solve_line_contact`, Table 1
   domain and grid) at ``n_ehl`` positions x ``n_loads`` pair loads, warm-started from the neighbouring
   point; its mean film thickness and mean pressure over the Hertz zone are interpolated (cubic in s,
   in log F) to the finer contact grid.
2. *Fluid share of Johnson load sharing*: the asperities and the fluid share the load; the fluid share
   x w is carried with the modulus x E' (Johnson, Greenwood & Poon 1972). The film of that share is the
   numerical full-load film scaled with the Pan & Hamrock (1989) central-film exponents,
   h ∝ R W^-0.166 U^0.692 G^0.470 (W, U, G the usual dimensionless groups): one EHL solve per grid node
   instead of one per root-finding step.
3. *Roughness*: local W-M statistics of each flank in a window of the Hertz width centred at the
   contact point (arc length along the involute, rho^2/(2 r_b)), pinion and wheel surfaces from
   ``surface.seed`` and ``surface.seed + 1``, combined (Greenwood & Tripp); the asperity stiffness of the
   summit law ``model.asperity`` (:mod:`itvms.contact.asperity_models`) and the Tait oil-film stiffness
   from :func:`itvms.contact.contact_stiffness`.

The roughness is *not* put into the Reynolds solve as a deterministic profile z_r(x): the composite Rq
(about 1 µm at the baseline) exceeds the film (about 0.45 µm), so a deterministic rough line contact is
in boundary lubrication over most of its width, which the smooth-film solver and the paper's oil-film
stiffness k_o = B A (1 - tau)/h cannot represent; the statistical (GW + Johnson) treatment the paper cites
for k_r carries the roughness instead (docs/MODEL.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import RectBivariateSpline

from itvms.assembly import EHLSettings, Material, OperatingPoint, SurfaceSpec
from itvms.assembly import Lubricant as LubricantSpec
from itvms.contact import contact_stiffness
from itvms.contact.asperity_models import asperity_model
from itvms.contact.ehl import lubricant_laws, pan_hamrock, solve_line_contact
from itvms.contact.ehl.formulas import PAN_HAMROCK_CENTRAL
from itvms.contact.hertz import hertz_half_width, reduced_modulus
from itvms.contact.surface import composite_stats, window_stats, wm_surface
from itvms.errors import ConvergenceError
from itvms.geometry import GearPair

__all__ = ["ContactMap", "build_contact_map"]


@dataclass(frozen=True)
class ContactMap:
    """Contact compliance 1/k_c(s, F) on a (position, load) grid, interpolated (ContactModel protocol).

    Arrays (Ns, Nl) over positions ``s`` (m from T1) and pair loads ``loads`` (N): ``k_c`` = k_r + k_o,
    ``k_r``, ``k_o`` (N/m), ``h_mean`` (mean film of the fluid share, m), ``asperity_fraction`` (share of the
    load on the summits), ``plastic_fraction`` (share of the summit load past yield inception);
    ``plasticity_index`` (Ns,) of the composite surface at each position.
    """

    s: np.ndarray
    loads: np.ndarray
    k_c: np.ndarray
    h_mean: np.ndarray
    asperity_fraction: np.ndarray
    label: str
    #: EHL grid nodes where the solver did not converge and the Pan-Hamrock film was used instead
    fallbacks: tuple = ()
    #: number of EHL line-contact solves of the map (n_ehl x n_loads)
    n_ehl_solves: int = 0
    load_dependent: bool = True
    k_r: np.ndarray | None = None
    k_o: np.ndarray | None = None
    plastic_fraction: np.ndarray | None = None
    plasticity_index: np.ndarray | None = None
    asperity_model: str = ""
    _spl: tuple = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self):
        lf = np.log(self.loads)
        kx = min(3, self.s.size - 1)
        ky = min(3, self.loads.size - 1)
        spl_k = RectBivariateSpline(self.s, lf, np.log(self.k_c), kx=kx, ky=ky)
        spl_h = RectBivariateSpline(self.s, lf, np.log(self.h_mean), kx=kx, ky=ky)
        object.__setattr__(self, "_spl", (spl_k, spl_h))

    def _clamp(self, s, load):
        s = np.clip(np.asarray(s, dtype=float), self.s[0], self.s[-1])
        lf = np.log(np.clip(np.asarray(load, dtype=float), self.loads[0], self.loads[-1]))
        return s, lf

    def stiffness(self, s, load) -> np.ndarray:
        """k_c at positions ``s`` (m) and pair loads ``load`` (N); loads clamped to the grid."""
        s, lf = self._clamp(s, load)
        return np.exp(self._spl[0].ev(s, lf))

    def compliance(self, s, load) -> np.ndarray:
        return 1.0 / self.stiffness(s, load)

    def film(self, s, load) -> np.ndarray:
        """Mean film thickness over the Hertz zone at (s, F), m."""
        s, lf = self._clamp(s, load)
        return np.exp(self._spl[1].ev(s, lf))

    def film_range(self, *curves) -> tuple[float, float]:
        """(min, max) mean film thickness over all pairs in contact in the given mesh curves, m."""
        vals = []
        for c in curves:
            pairs = c.extras.get("pairs")
            if pairs is not None:
                vals.append(self.film(pairs["s"], pairs["load"]))
        v = np.concatenate(vals)
        return float(v.min()), float(v.max())

    def grid_value(self, name: str, s, load) -> np.ndarray:
        """Bilinear interpolation (in s and ln F, clamped) of the grid array ``name`` (e.g.
        ``"asperity_fraction"``, ``"plastic_fraction"``, ``"k_r"``) at positions ``s`` and pair loads."""
        grid = getattr(self, name)
        if grid is None:
            return np.full(np.shape(s), math.nan)
        s, lf = self._clamp(s, load)
        lfg = np.log(self.loads)
        rows = np.array([np.interp(lf, lfg, grid[i]) for i in range(self.s.size)])  # (Ns, N)
        return np.array([np.interp(si, self.s, rows[:, k]) for k, si in enumerate(np.ravel(s))]).reshape(
            np.shape(s)
        )


def _film_scaling(h_full: float, p_full: float, b_full: float, w: float, E: float):
    """Film callable of the Johnson fluid share, scaled from a full-load EHL solution (see module doc)."""
    _, eW, eU, eG = PAN_HAMROCK_CENTRAL

    def film(w_f: float, E_f: float):
        # W = w/(E R): W'/W = (w_f/w)(E/E_f); U = eta u/(E R): U'/U = E/E_f; G = alpha E: G'/G = E_f/E
        rw, re = w_f / w, E_f / E
        h = h_full * (rw / re) ** eW * re ** (-eU) * re**eG
        b = b_full * math.sqrt(rw / re)
        p = p_full * rw * b_full / b
        return h, p, b

    return film


def _wm(surface: SurfaceSpec, seed: int):
    """W-M surface of one flank (seed ``seed``) from the SI surface spec."""
    return wm_surface(surface.D, surface.G, surface.L, seed=seed, gamma=surface.gamma, ridges=surface.ridges)


def _ehl_films(
    pair: GearPair, Er: float, lubricant: LubricantSpec, omega1: float, ehl: EHLSettings, s_e, loads
):
    """Smooth EHL mean film (m) and mean pressure (Pa) over the Hertz zone on the (s_e x loads) grid,
    warm-started along each row; nodes that do not converge fall back to Pan-Hamrock (listed)."""
    lub = lubricant_laws(lubricant)
    b = pair.face_width
    H = np.empty((s_e.size, loads.size))
    Pm = np.empty((s_e.size, loads.size))
    warm = None
    fallbacks = []
    for i, s in enumerate(s_e):
        R = float(pair.curvature_radius(s))
        u = float(pair.entrainment_speed(s, omega1))
        row_warm = warm
        for j, Fl in enumerate(loads):
            w = Fl / b
            try:
                res = solve_line_contact(
                    w,
                    R,
                    u,
                    Er,
                    lub,
                    nodes=ehl.nodes,
                    x_in=ehl.x_in,
                    x_out=ehl.x_out,
                    tol=ehl.tolerance,
                    max_iter=ehl.max_iter,
                    warm_start=row_warm,
                )
            except ConvergenceError as exc:
                # documented fallback: Pan-Hamrock central film and the Hertz mean pressure at this node,
                # reported in ContactMap.fallbacks (and in the stiffness summary)
                H[i, j] = pan_hamrock(w, R, u, Er, lub)[0]
                Pm[i, j] = w / (2.0 * hertz_half_width(w, R, Er))  # mean Hertz pressure
                fallbacks.append({"s_m": float(s), "load_N": float(Fl), "reason": str(exc)})
                continue
            if j == 0:
                warm = res
            row_warm = res
            H[i, j] = res.h_mean
            Pm[i, j] = res.p_mean
    return H, Pm, fallbacks


def _local_stats(pair: GearPair, surface: SurfaceSpec, Er: float, F: float, s_c) -> list:
    """Composite W-M statistics of both flanks in a window 2 b_H(F) wide at each position of ``s_c``."""
    surf1 = _wm(surface, surface.seed)
    surf2 = _wm(surface, surface.seed + 1)
    L = pair.line_of_action_length
    b = pair.face_width
    out = []
    for s in s_c:
        width = 2.0 * hertz_half_width(F / b, float(pair.curvature_radius(s)), Er)
        x1 = s**2 / (2.0 * pair.pinion.r_b)
        x2 = (L - s) ** 2 / (2.0 * pair.wheel.r_b)
        out.append(composite_stats(window_stats(surf1, x1, width), window_stats(surf2, x2, width)))
    return out


def build_contact_map(
    pair: GearPair,
    material: Material,
    lubricant: LubricantSpec,
    operating: OperatingPoint,
    surface: SurfaceSpec,
    ehl: EHLSettings,
    *,
    roughness: bool,
    asperity: str,
    n_ehl: int = 9,
    n_contact: int = 33,
    n_loads: int = 5,
    load_range: tuple[float, float] = (0.2, 1.1),
    total_load: float | None = None,
) -> ContactMap:
    """Contact map of ``pair`` (lubricated, with or without roughness).

    Parameters
    ----------
    pair : itvms.geometry.GearPair
        The gear pair (path of contact, radii of curvature, face width; SI).
    material, lubricant, operating, surface, ehl
        SI inputs from :func:`itvms.assembly.assemble`.
    roughness : bool
        Add the asperity (mixed-EHL) share of the W-M surfaces.
    asperity : str
        Summit law (``model.asperity``, :data:`itvms.contact.asperity_models.ASPERITY_MODELS`).
    n_ehl : int
        Positions along the path at which the EHL problem is solved.
    n_contact : int
        Positions at which the local roughness and the contact stiffness are evaluated.
    n_loads : int
        Pair loads of the grid, log-spaced over ``load_range`` times the total normal load.
    load_range : tuple of float
        Smallest and largest pair load of the grid as fractions of the total normal load.
    total_load : float, optional
        Total normal mesh force F, N (default T/r_b1). Pair loads outside the grid are clamped, so a
        curve at another total load needs its own map (:func:`itvms.stiffness.contact_model_for`).

    Returns
    -------
    ContactMap
        Contact stiffness k_c (N/m), film thickness (m) and load shares over (position m, pair load N).
    """
    Er = reduced_modulus(material.E, material.nu)
    law = asperity_model(asperity, 0.5 * Er, material.hardness, material.nu)
    F = operating.torque / pair.pinion.r_b if total_load is None else float(total_load)
    loads = F * np.geomspace(load_range[0], load_range[1], n_loads)
    s_e = np.linspace(pair.s_start, pair.s_end, n_ehl)
    H, Pm, fallbacks = _ehl_films(pair, Er, lubricant, operating.omega1, ehl, s_e, loads)
    lf = np.log(loads)
    kx, ky = min(3, n_ehl - 1), min(3, n_loads - 1)
    spl_h = RectBivariateSpline(s_e, lf, np.log(H), kx=kx, ky=ky)
    spl_p = RectBivariateSpline(s_e, lf, np.log(Pm), kx=kx, ky=ky)
    s_c = np.linspace(pair.s_start, pair.s_end, n_contact)
    rough = bool(roughness)
    stats = _local_stats(pair, surface, Er, F, s_c) if rough else [None] * n_contact
    names = ("k_c", "k_r", "k_o", "h_mean", "asperity_load_fraction", "plastic_load_fraction")
    grid = {k: np.empty((n_contact, n_loads)) for k in names}
    psi = np.full(n_contact, math.nan)
    b = pair.face_width
    for i, s in enumerate(s_c):
        R = float(pair.curvature_radius(s))
        for j, Fl in enumerate(loads):
            w = Fl / b
            h_full, p_full = float(np.exp(spl_h.ev(s, lf[j]))), float(np.exp(spl_p.ev(s, lf[j])))
            film = _film_scaling(h_full, p_full, hertz_half_width(w, R, Er), w, Er)
            st = contact_stiffness(
                w, R, b, Er, lubricant.B0, lubricant.B0_prime, stats[i], film, roughness=rough, asperity=law
            )
            for k in names:
                grid[k][i, j] = getattr(st, k)
            psi[i] = st.plasticity_index
    return _map_of(s_c, loads, grid, psi, rough, law, fallbacks, int(H.size))


def _map_of(s_c, loads, grid, psi, rough: bool, law, fallbacks, n_ehl_solves: int) -> ContactMap:
    """The :class:`ContactMap` of the contact-stiffness grid (positions x loads) of :func:`build_contact_map`."""
    return ContactMap(
        s=s_c,
        loads=loads,
        k_c=grid["k_c"],
        h_mean=grid["h_mean"],
        asperity_fraction=grid["asperity_load_fraction"],
        label="lubricated+rough" if rough else "lubricated",
        fallbacks=tuple(fallbacks),
        n_ehl_solves=n_ehl_solves,
        k_r=grid["k_r"],
        k_o=grid["k_o"],
        plastic_fraction=grid["plastic_load_fraction"] if rough else None,
        plasticity_index=psi if rough else None,
        asperity_model=law.name if rough else "",
    )


def asperity_summary(contact, healthy) -> dict:
    """The ``asperity`` entry of the stiffness summary (empty for a smooth contact).

    Parameters
    ----------
    contact : ContactMap
        The contact map of the run.
    healthy : itvms.mesh.MeshCurve
        The healthy curve over one revolution (its tooth pairs in contact).

    Returns
    -------
    dict
        The summit law, the plasticity index range along the path and, over every tooth pair in
        contact, the range of the share of the pair load carried by the summits and of the share of
        that summit load past yield inception (both in %).
    """
    interface = getattr(contact, "interface", contact)
    if getattr(interface, "plasticity_index", None) is None:
        return {}
    pairs = healthy.extras.get("pairs")
    s, load = pairs["s"], pairs["load"]
    asp = interface.grid_value("asperity_fraction", s, load) * 100.0
    plastic = interface.grid_value("plastic_fraction", s, load) * 100.0
    psi = interface.plasticity_index
    return {
        "model": interface.asperity_model,
        "plasticity_index_min": float(np.min(psi)),
        "plasticity_index_max": float(np.max(psi)),
        "asperity_load_share_pct_min": float(np.min(asp)),
        "asperity_load_share_pct_max": float(np.max(asp)),
        "plastic_share_of_asperity_load_pct_min": float(np.min(plastic)),
        "plastic_share_of_asperity_load_pct_max": float(np.max(plastic)),
    }

"""Time-varying mesh stiffness: tooth pairs in series, pairs in contact in parallel, load sharing.

Pair ``i`` in contact at position ``s`` (distance from T1 along the line of action) has the series
compliance (paper Eqs. 19/27 per pair)::

    1/k_i = 1/k_c,i(s, F_i) + sum over both teeth (1/k_b + 1/k_s + 1/k_a + 1/k_f)

and the pairs in contact act in parallel (they share one mesh deflection): ``k = sum_i k_i``. The
paper prints 1/k_I-TVMS as a series sum over the pairs; that is a typesetting slip (docs/MODEL.md).
With a load-dependent contact stiffness the load share ``F_i = F k_i / sum k`` (equal deflection of
the pairs) is iterated to a fixed point.

With a tip relief (:mod:`itvms.modification`) pair ``i`` has a gap ``g_i`` and carries
``k_i max(delta - g_i, 0)``; :func:`share_load` solves ``F = sum_i k_i max(delta - g_i, 0)`` exactly
for the approach ``delta`` (the loaded static transmission error); the tangent mesh stiffness is the
sum over the loaded pairs and ``e = delta - F / k`` the displacement excitation (Ozguven & Houser
1988), so ``F = k (delta - e)``.

The angle axis is the rotation of the gear carrying the crack ("angle gear"), over one revolution:
angle 0 = tooth 0 enters contact at the start of the path of contact; the teeth are numbered in
their order of entering contact and the cracked one is ``crack.tooth`` (default 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from itvms.compliance import ToothCompliance
from itvms.contact.hertz import dry_hertz_stiffness
from itvms.crack import build_crack
from itvms.errors import ConvergenceError
from itvms.geometry import GearPair
from itvms.modification import TipRelief, pair_gap

__all__ = [
    "ContactModel",
    "DryContact",
    "MeshModel",
    "MeshCurve",
    "build_mesh_model",
    "mesh_stiffness",
    "share_load",
    "LOAD_FLOOR",
]


class ContactModel(Protocol):
    """Contact compliance of a tooth pair at positions ``s`` under pair loads ``load`` (N)."""

    @property
    def load_dependent(self) -> bool:
        """True if the compliance depends on the pair load (then load sharing is iterated)."""
        ...

    def compliance(self, s: np.ndarray, load: np.ndarray) -> np.ndarray:  # m/N
        ...


@dataclass(frozen=True)
class DryContact:
    """Dry Hertzian line contact, load independent: k_h = pi E b / (4 (1 - nu^2)) (Yang & Sun 1985)."""

    stiffness: float
    load_dependent: bool = False

    def compliance(self, s, load):
        return np.full(np.shape(s), 1.0 / self.stiffness)


@dataclass(frozen=True)
class MeshModel:
    """Everything needed to evaluate the mesh stiffness of one gear pair (optionally cracked)."""

    pair: GearPair
    pinion_healthy: ToothCompliance
    wheel_healthy: ToothCompliance
    contact: ContactModel
    #: compliance of the cracked tooth, on the gear named by ``crack_gear`` (None if healthy)
    cracked: ToothCompliance | None = None
    crack_gear: str = "pinion"
    #: index of the cracked tooth in the order of entering contact (tooth 0 enters at angle 0)
    crack_tooth: int = 0
    torque: float = 100.0  # on the pinion, N m
    #: profile modification of the teeth (ISO 21771 tip relief; default none = the paper's pair)
    relief: TipRelief = TipRelief()

    @property
    def normal_load(self) -> float:
        """Total normal mesh force F = T / r_b1, N."""
        return self.torque / self.pair.pinion.r_b

    def tooth_compliance(self, s: np.ndarray, cracked: bool) -> np.ndarray:
        """Compliance of both teeth of a pair (no contact term) at positions ``s``, m/N."""
        r1, r2 = self.pair.radii_at(s)
        p = (
            self.cracked
            if (cracked and self.crack_gear == "pinion" and self.cracked)
            else self.pinion_healthy
        )
        w = self.cracked if (cracked and self.crack_gear == "wheel" and self.cracked) else self.wheel_healthy
        return p.compliance(r1) + w.compliance(r2)


@dataclass(frozen=True)
class MeshCurve:
    """Mesh stiffness over one revolution of the angle gear, with what produced it."""

    angle: np.ndarray  # (N,) rad, uniform on [0, 2 pi)
    k: np.ndarray  # (N,) N/m
    angle_gear: str
    z_angle_gear: int
    contact_ratio: float
    #: exact angles of the discontinuities: list of {"angle_rad", "kind"}
    discontinuities: tuple[dict, ...]
    #: per-pair data on the cracked tooth's meshing interval (local angle, position, stiffness, load)
    tooth_angle: np.ndarray
    tooth_s: np.ndarray
    tooth_k: np.ndarray
    tooth_load: np.ndarray
    normal_load: float
    #: number of tooth pairs in contact at each angle
    n_contact: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    #: index of the cracked tooth and the angle at which it enters contact, rad
    crack_tooth: int = 0
    crack_start: float = 0.0
    #: displacement excitation e = ste - F/k of the modified pair over the angle grid, m (zeros:
    #: unmodified, then the pairs share one deflection and F = k ste exactly)
    excitation: np.ndarray = field(default_factory=lambda: np.zeros(0))
    extras: dict = field(default_factory=dict)

    @property
    def ste(self) -> np.ndarray:
        """Loaded static transmission error ``delta = F / k + e`` along the line of action, m."""
        e = self.excitation if self.excitation.size else 0.0
        return self.normal_load / self.k + e

    @property
    def mesh_period(self) -> float:
        return 2.0 * math.pi / self.z_angle_gear

    @property
    def meshing_interval(self) -> float:
        """Angle during which one tooth is in contact, rad."""
        return self.contact_ratio * self.mesh_period

    def region_masks(self) -> tuple[np.ndarray, np.ndarray]:
        """(single, double) masks over ``angle`` restricted to the cracked tooth's meshing interval.

        "single" = the fewer pairs in contact (floor(eps) pairs: 1 for 1 < eps < 2), "double" = one pair
        more; so a high-contact-ratio pair (eps >= 2) gets its 2- and 3-pair regions.
        """
        a = np.mod(self.angle - self.crack_start, 2.0 * math.pi)
        inside = a < self.meshing_interval * (1.0 - 1e-12)
        n_low = int(math.floor(self.contact_ratio))
        single = inside & (self.n_contact <= n_low)
        double = inside & (self.n_contact > n_low)
        return single, double


def build_mesh_model(
    pair: GearPair,
    material,
    crack,
    torque: float,
    contact: ContactModel | None = None,
    *,
    n_gauss: int = 24,
    relief: TipRelief | None = None,
) -> MeshModel:
    """Mesh model of ``pair`` (dry Hertz contact unless ``contact`` is given).

    Parameters
    ----------
    pair : GearPair
        The gear pair (:meth:`itvms.assembly.Assembly.pair`).
    material : itvms.assembly.Material
        ``E`` (Pa) and ``nu`` of both gears.
    crack : itvms.assembly.CrackSpec
        The crack (``type = "none"`` = healthy) and the gear / tooth it is on.
    torque : float
        Input torque on the pinion, N m.
    contact : ContactModel, optional
        Contact compliance of a tooth pair (default: dry Hertz).
    n_gauss : int
        Gauss points of the tooth compliance integrals.
    relief : itvms.modification.TipRelief, optional
        Tip relief of the teeth (default: none, the paper's unmodified pair).

    Returns
    -------
    MeshModel
    """
    E, nu = material.E, material.nu
    b = pair.face_width

    def tooth(gear, crack=None):
        return ToothCompliance(gear, E, nu, b, crack=crack, n_gauss=n_gauss)

    gear_c = pair.pinion if crack.gear == "pinion" else pair.wheel
    crack_geom = build_crack(gear_c, crack)
    if contact is None:
        contact = DryContact(dry_hertz_stiffness(E, nu, b))
    return MeshModel(
        pair=pair,
        pinion_healthy=tooth(pair.pinion),
        wheel_healthy=tooth(pair.wheel),
        contact=contact,
        cracked=tooth(gear_c, crack_geom) if crack_geom is not None else None,
        crack_gear=crack.gear,
        crack_tooth=crack.tooth,
        torque=float(torque),
        relief=TipRelief() if relief is None else relief,
    )


def _crack_jump_angle(model: MeshModel, r_bg: float) -> float | None:
    """Local angle (from entering contact) at which the contact passes a surface crack's mouth."""
    c = model.cracked
    if c is None or c.crack is None or c.crack.kind != "surface":
        return None
    pair = model.pair
    r_E = c.crack.r_E
    if model.crack_gear == "pinion":
        s = math.sqrt(max(r_E**2 - pair.pinion.r_b**2, 0.0))
    else:
        s = pair.line_of_action_length - math.sqrt(max(r_E**2 - pair.wheel.r_b**2, 0.0))
    if not (pair.s_start < s < pair.s_end):
        return None
    return (s - pair.s_start) / r_bg


def share_load(k, gap, rows, n_rows: int, force: float) -> tuple[np.ndarray, np.ndarray]:
    """Static load sharing of springs with gaps: the approach ``delta`` with ``F = sum_i k_i max(delta - g_i, 0)``.

    For each row (one mesh angle) the pairs ``i`` in contact act in parallel, pair ``i`` touching only
    once the approach exceeds its gap ``g_i``. The right-hand side is continuous, piecewise linear and
    strictly increasing in ``delta``, so the solution is exact: with the pairs of a row sorted by gap,
    the candidate with the ``m`` smallest gaps loaded, ``delta_m = (F + sum_{j<=m} k_j g_j) /
    sum_{j<=m} k_j``, is the solution for the first ``m`` with ``delta_m <= g_(m+1)`` (Harris 1958;
    the loaded transmission error of Tavakoli & Houser 1986). No iteration, no tolerance.

    Parameters
    ----------
    k : array_like, shape (M,)
        Stiffness of each pair, > 0, N/m.
    gap : array_like, shape (M,)
        Gap of each pair (sum of both flanks' profile deviations at its contact point), >= 0, m.
    rows : array_like of int, shape (M,)
        Row (angle sample) of each pair, in ``[0, n_rows)``; every row needs >= 1 pair.
    n_rows : int
        Number of rows.
    force : float
        Total normal mesh force, > 0, N.

    Returns
    -------
    delta : ndarray, shape (n_rows,)
        Approach (loaded static transmission error along the line of action) of each row, m.
    loaded : ndarray of bool, shape (M,)
        True for the pairs that carry load (``g_i < delta``).

    References
    ----------
    H. J. Harris, Dynamic loads on the teeth of spur gears, Proc. IMechE 172 (1958) 87-112.
    M. S. Tavakoli, D. R. Houser, Optimum profile modifications for the minimization of static
    transmission errors of spur gears, J. Mech. Trans. Autom. Des. 108 (1986) 86-95.
    """
    k = np.asarray(k, dtype=float)
    g = np.asarray(gap, dtype=float)
    r = np.asarray(rows, dtype=np.intp)
    if not (k.shape == g.shape == r.shape and k.ndim == 1):
        raise ValueError(
            f"share_load: k, gap, rows must be 1-D of one length; got {k.shape}, {g.shape}, {r.shape}"
        )
    if not (math.isfinite(force) and force > 0.0):
        raise ValueError(f"share_load: force must be finite and > 0 N; got {force!r}")
    if not (np.all(np.isfinite(k)) and np.all(k > 0.0)):
        raise ValueError("share_load: every pair stiffness k must be finite and > 0 N/m")
    if not (np.all(np.isfinite(g)) and np.all(g >= 0.0)):
        raise ValueError("share_load: every gap must be finite and >= 0 m")
    if r.size and (r.min() < 0 or r.max() >= n_rows):
        raise ValueError(f"share_load: rows must be in [0, {n_rows}); got {r.min()}..{r.max()}")
    order = np.lexsort((g, r))
    rs, gs, ks = r[order], g[order], k[order]
    counts = np.bincount(rs, minlength=n_rows)
    if np.any(counts == 0):
        raise ValueError("share_load: every row needs at least one pair in contact")
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    cK, cKG = np.cumsum(ks), np.cumsum(ks * gs)
    before = starts - 1
    K0 = np.where(before >= 0, cK[np.maximum(before, 0)], 0.0)
    KG0 = np.where(before >= 0, cKG[np.maximum(before, 0)], 0.0)
    cand = (force + cKG - KG0[rs]) / (cK - K0[rs])
    last = np.zeros(rs.size, dtype=bool)
    last[starts + counts - 1] = True
    g_next = np.where(last, np.inf, np.roll(gs, -1))
    pos = np.arange(rs.size) - starts[rs]
    first = np.full(n_rows, rs.size, dtype=np.intp)
    np.minimum.at(first, rs, np.where(cand <= g_next, pos, rs.size))
    delta = cand[starts + first]
    return delta, g < delta[r]


def _contact_pairs(N: int, z: int, P: int, J: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(row, tooth, local sample) of every tooth pair in contact: tooth ``t`` at row ``i`` has the
    local sample ``(i - t P) mod N`` of its meshing interval (< J)."""
    i = np.arange(N)
    rows_k, teeth_k, js_k = [], [], []
    for tooth_no in range(z):
        jk = (i - tooth_no * P) % N
        m = jk < J
        rows_k.append(i[m])
        js_k.append(jk[m])
        teeth_k.append(np.full(m.sum(), tooth_no))
    return np.concatenate(rows_k), np.concatenate(teeth_k), np.concatenate(js_k)


def _share(kp, gaps, rows, N: int, F: float, relieved: bool):
    """Pair loads, tangent mesh stiffness k_m and excitation e of one load-sharing step.

    Unmodified (``relieved`` False): all pairs share one deflection, ``F_i = F k_i / sum k`` and
    ``e = 0`` (exactly the operations of the model without gaps). Relieved: :func:`share_load`.
    """
    if not relieved:
        k = np.bincount(rows, weights=kp, minlength=N)
        return F * kp / k[rows], k, np.zeros(N)
    delta, loaded = share_load(kp, gaps, rows, N, F)
    w = np.where(loaded, kp, 0.0)
    k = np.bincount(rows, weights=w, minlength=N)
    loads = w * (delta[rows] - gaps)
    e = np.bincount(rows, weights=w * gaps, minlength=N) / k  # = delta - F / k_m
    return loads, k, e


def _load_fixed_point(model: MeshModel, pair_k, gaps, rows, N: int, F: float, tol: float, max_iter: int):
    """Pair stiffnesses and loads with a load-dependent contact iterated to a fixed point.

    The contact compliance of each pair is evaluated at its own load share ``F_i``; a pair that
    carries less than :data:`LOAD_FLOOR` x F (only possible with a gap) is evaluated at that floor.
    """
    relieved = bool(np.any(gaps > 0.0))
    n_in = np.bincount(rows, minlength=N)
    loads = F / n_in[rows]
    kp = pair_k(loads)
    iterations = 0
    while model.contact.load_dependent:
        iterations += 1
        new_loads = _share(kp, gaps, rows, N, F, relieved)[0]
        change = np.max(np.abs(new_loads - loads)) / F
        loads = new_loads
        kp = pair_k(np.maximum(loads, LOAD_FLOOR * F) if relieved else loads)
        if change < tol:
            break
        if iterations >= max_iter:
            raise ConvergenceError(
                f"load sharing did not converge in {max_iter} iterations (relative load change {change:.3g}, "
                f"tolerance {tol:g})"
            )
    loads, k, e = _share(kp, gaps, rows, N, F, relieved)
    return kp, loads, k, e, iterations, n_in


#: smallest pair load (fraction of the mesh force) at which a load-dependent contact compliance is
#: evaluated when a gap leaves a pair (nearly) unloaded: the compliance of an unloaded EHL/rough
#: contact is not defined; a pair that carries less does not enter k_m through its own load
LOAD_FLOOR = 1e-3


def _discontinuities(model: MeshModel, z: int, P: int, dth: float, theta_c: float, r_bg: float, ct: int):
    """The exact angles of the jumps of k: contact transitions (and a surface crack's mouth)."""
    disc: list[dict[str, Any]] = []
    for kk in range(z):
        disc.append({"angle_rad": (kk * P * dth) % (2 * math.pi), "kind": "contact_transition"})
        disc.append({"angle_rad": (kk * P * dth + theta_c) % (2 * math.pi), "kind": "contact_transition"})
    jump = _crack_jump_angle(model, r_bg) if model.cracked is not None else None
    if jump is not None:
        disc.append({"angle_rad": (jump + ct * P * dth) % (2 * math.pi), "kind": "surface_crack"})
    disc.sort(key=lambda d: d["angle_rad"])
    return tuple(disc)


def _angle_gear(model: MeshModel, angle_gear: str | None) -> tuple[str, Any]:
    """Name and gear whose rotation the angle axis measures (default and, if cracked, required: the
    gear carrying the crack)."""
    gear_name = angle_gear or model.crack_gear
    if model.cracked is not None and gear_name != model.crack_gear:
        raise ValueError(
            f"angle_gear must be the gear carrying the crack ({model.crack_gear!r}) for a cracked model; "
            f"got {gear_name!r}"
        )
    return gear_name, model.pair.pinion if gear_name == "pinion" else model.pair.wheel


def _teeth_compliance(
    model: MeshModel, s: np.ndarray, teeth: np.ndarray, js: np.ndarray, ct: int
) -> np.ndarray:
    """Compliance of the teeth of every pair in contact, m/N: the cracked tooth ``ct``'s own where
    the model carries a crack, the healthy tooth's elsewhere (``s``: contact positions, m)."""
    c_healthy = model.tooth_compliance(s, cracked=False)
    if model.cracked is None:
        return c_healthy[js]
    c_cracked = model.tooth_compliance(s, cracked=True)
    return np.where(teeth == ct, c_cracked[js], c_healthy[js])


def mesh_stiffness(
    model: MeshModel,
    points_per_mesh: int = 64,
    *,
    angle_gear: str | None = None,
    load: float | None = None,
    tol: float = 1e-10,
    max_iter: int = 100,
) -> MeshCurve:
    """Mesh stiffness over one revolution of the angle gear (default: the cracked gear).

    With a tip relief (``model.relief``) the pairs share the load through their gaps (:func:`share_load`):
    ``k`` is the tangent stiffness (sum over the loaded pairs), ``excitation`` ``e = ste - F / k`` (m);
    without it ``e = 0`` and ``k`` is the sum over all pairs in contact.

    Parameters
    ----------
    model : MeshModel
        The pair, its teeth (and crack), the contact model and the torque.
    points_per_mesh : int
        Samples per mesh period; the grid has ``points_per_mesh * z`` points.
    angle_gear : {"pinion", "wheel"}, optional
        Whose rotation the angle axis measures (default: the gear carrying the crack).
    load : float, optional
        Total normal mesh force, N (default: T / r_b1).
    tol, max_iter : float, int
        Convergence of the fixed point of a load-dependent contact compliance.

    Returns
    -------
    MeshCurve
        Angle grid (rad), ``k`` (N/m), pair loads (N), ``e`` (m) and the discontinuities' angles.
    """
    pair = model.pair
    gear_name, gear = _angle_gear(model, angle_gear)
    z, r_bg = gear.z, gear.r_b
    F = model.normal_load if load is None else float(load)
    P = int(points_per_mesh)
    N = P * z
    dth = 2.0 * math.pi / N
    theta_c = (pair.s_end - pair.s_start) / r_bg  # meshing interval of one tooth
    J = int(math.ceil(theta_c / dth - 1e-9))
    local = np.arange(J) * dth
    s = pair.s_start + r_bg * local
    rows, teeth, js = _contact_pairs(N, z, P, J)
    ct = int(model.crack_tooth) % z
    c_teeth = _teeth_compliance(model, s, teeth, js, ct)
    s_pairs = s[js]
    gaps = pair_gap(s_pairs, pair.s_start, pair.s_end, model.relief)

    def pair_k(loads):
        return 1.0 / (model.contact.compliance(s_pairs, loads) + c_teeth)

    kp, loads, k, e, iterations, n_in = _load_fixed_point(model, pair_k, gaps, rows, N, F, tol, max_iter)
    m0 = teeth == ct  # the cracked tooth's own pair over its meshing interval
    order = np.argsort(js[m0])
    return MeshCurve(
        angle=np.arange(N) * dth,
        k=k,
        angle_gear=gear_name,
        z_angle_gear=z,
        contact_ratio=pair.contact_ratio,
        discontinuities=_discontinuities(model, z, P, dth, theta_c, r_bg, ct),
        tooth_angle=local,
        tooth_s=s,
        tooth_k=kp[m0][order],
        tooth_load=loads[m0][order],
        normal_load=F,
        n_contact=n_in,
        crack_tooth=ct,
        crack_start=ct * P * dth,
        excitation=e,
        extras={
            "load_iterations": iterations,
            "pairs": {"row": rows, "tooth": teeth, "s": s_pairs, "load": loads, "k": kp, "gap": gaps},
        },
    )

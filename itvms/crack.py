"""Crack geometry on one tooth and its effective cross-section (paper section 2.5 and 3.1).

A crack starts at a point E on the loaded flank — on the fillet (root crack, RC) or on the involute
(surface crack, SC) — and runs into the tooth at the angle ``upsilon`` to the tooth centre line
(90 deg = normal to it) down to its tip G::

    x_G = x_E - q cos(upsilon),   y_G = y_E - q sin(upsilon)        (paper Eq. 21)

with ``q`` the crack length. The crack *depth* is the penetration normal to the centre line,
``q sin(upsilon)``, given in percent of the half-thickness ``y_E`` at the start: 100 % puts the tip on
the centre line (so a deeper crack would cut through the section model; it is rejected by the
config). At fixed depth a larger angle gives a shorter crack, as the paper states (section 3.4).

Effective section (Chen & Shao 2011 "limit line" model, as used by the paper): material on the
cracked side beyond the limit line through G carries no bending or shear. With ``y(x)`` the healthy
half-thickness, the section at ``x >= x_G`` spans from ``-y(x)`` to ``min(y(x), y_lim(x))``:

* linear path (paper Eqs. 22-23, 28-31): ``y_lim = y_G`` (parallel to the centre line, meeting the
  flank at F where ``y(x_F) = y_G``);
* parabolic limit line (Mukherjee; paper Eqs. 33-36): ``y_lim = y_G + (y_B - y_G)((x - x_G)/(x_B -
  x_G))^2`` from G to the tip corner B of the involute.

Effective height ``h = y + min(y, y_lim)``, area ``A = h b``, second moment ``I = h^3 b / 12`` (about
the section's own centroid; the neutral-axis shift of the cracked section is ignored, as in the
paper). The fillet-foundation and axial terms keep the healthy section (paper section 2.5).

Limit: a crack whose tip lies below the tooth's base (the centre-line level x_root of the fillet's
root point D, where the potential-energy tooth is clamped) leaves the tooth (into the rim or the bore), which
the cantilever model does not cover; it is refused with a :class:`~itvms.errors.CrackError` naming the
keys and the limit (docs/MODEL.md, Cracks), never silently truncated.

A surface crack only acts when the contact point is above it (closer to the tip than E): below it the
tooth is loaded like a healthy one (open-crack model), which produces the stiffness jump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from itvms.errors import CrackError
from itvms.geometry import GearGeometry

__all__ = ["CrackGeometry", "CrackWarning", "build_crack", "crack_length"]


class CrackWarning(UserWarning):
    """Kept for callers that filter it; a crack leaving the tooth is now a :class:`CrackError`."""


def _leaves_tooth_message(kind, depth, ups, loc, x_E, y_E, x_G, x_root) -> str:
    """One-line refusal of a crack whose tip lies below the root circle, with the limits that hold.

    The tip reaches the root circle (x_G = x_root) at depth ``(x_E - x_root) tan(ups) / y_E`` for the
    given angle, or at angle ``atan(depth y_E / (x_E - x_root))`` for the given depth (Eq. 21).
    """
    run = x_E - x_root
    depth_max = run * math.tan(ups) / y_E * 100.0 if run > 0.0 else 0.0
    angle_min = math.degrees(math.atan2(depth * y_E, run)) if run > 0.0 else 90.0
    return (
        f"the {kind} crack leaves the tooth: its tip lies {(x_root - x_G) * 1e3:.3f} mm below the tooth's base "
        "(the centre-line level of the fillet's root point D: in the rim, outside the potential-energy tooth "
        f"model); with crack.location_pct = {loc * 100.0:g} "
        f"the limit is crack.depth_pct <= {depth_max:.4g} (of the half-thickness; "
        f"{depth_max * y_E * 10.0:.4g} mm) at crack.angle_deg = {math.degrees(ups):g}, or "
        f"crack.angle_deg >= {angle_min:.4g} at crack.depth_pct = {depth * 100.0:g}"
    )


@dataclass(frozen=True)
class CrackGeometry:
    """Crack on one tooth, in tooth coordinates (X along the centre line from the gear centre, m)."""

    kind: str  # "root" | "surface"
    path: str  # "linear" | "parabolic"
    depth: float  # fraction of y_E
    angle: float  # upsilon, rad
    location: float  # fraction along fillet / involute
    x_E: float
    y_E: float
    r_E: float
    x_G: float
    y_G: float
    x_B: float
    y_B: float
    #: X positions where the section formula changes (G, F/limit crossings), sorted
    breaks_x: tuple[float, ...]

    @property
    def length(self) -> float:
        return math.hypot(self.x_E - self.x_G, self.y_E - self.y_G)

    def limit(self, x):
        """Limit-line height y_lim(x) on the cracked side (valid for x >= x_G), m."""
        x = np.asarray(x, dtype=float)
        if self.path == "linear":
            return np.full_like(x, self.y_G)
        s = (x - self.x_G) / (self.x_B - self.x_G)
        return self.y_G + (self.y_B - self.y_G) * s * s

    def height(self, x, y):
        """Effective section height h(x) (m) for the healthy half-thickness ``y`` at ``x``."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        upper = np.where(x >= self.x_G, np.minimum(y, self.limit(x)), y)
        return y + upper

    def acts_at(self, r_contact):
        """Whether the crack weakens the tooth for contact at radius ``r_contact``.

        Root crack: always. Surface crack: only when the contact is above its mouth (r > r_E).
        """
        r = np.asarray(r_contact, dtype=float)
        if self.kind == "root":
            return np.ones_like(r, dtype=bool)
        return r >= self.r_E


def _profile_at(gear: GearGeometry, kind: str, location: float, start: str = "location"):
    """Start point E: (X, Y, r) on the fillet (root) or involute (surface).

    ``start = "base_circle"``: the fillet point on the base circle r_b (root crack; Tian 2004,
    Chaari et al. 2009), refused if the base circle does not cut the fillet.
    """
    if start == "base_circle":
        u = _fillet_u_at_radius(gear, gear.r_b)
        X, Y, _, _ = gear.fillet(u)
    elif kind == "root":
        # the fillet (transition curve CD) is read from C, its junction with the involute, towards the
        # root circle D, as the paper labels the profile A (tip) -> B -> C -> D (docs/MODEL.md)
        u = gear.fillet_u_at_fraction(1.0 - location)
        X, Y, _, _ = gear.fillet(u)
    else:
        a = gear.involute_alpha_at_fraction(location)
        X, Y, _, _ = gear.involute(a)
    X, Y = float(X), float(Y)
    return X, Y, math.hypot(X, Y)


def _fillet_u_at_radius(gear: GearGeometry, r: float) -> float:
    """Rolling parameter of the fillet point at radius ``r`` (the radius grows along the fillet)."""

    def radius(u: float) -> float:
        X, Y, _, _ = gear.fillet(u)
        return math.hypot(float(X), float(Y))

    r0, r1 = radius(gear.u_root), radius(gear.u_form)
    if not r0 <= r <= r1:
        raise CrackError(
            f"crack.start = 'base_circle': the base circle (r_b = {gear.r_b * 1e3:.4f} mm) does not cut the "
            f"fillet of the z = {gear.z} gear, which spans r = {r0 * 1e3:.4f} ... {r1 * 1e3:.4f} mm (root "
            "circle to form circle); use crack.start = 'location'"
        )
    return brentq(lambda u: radius(u) - r, gear.u_root, gear.u_form, xtol=1e-15)


def crack_length(spec, y_E: float) -> float:
    """Crack length q (m) from the size keys of ``spec`` (an :class:`itvms.assembly.CrackSpec`).

    ``size = "depth_pct"``: penetration q sin(υ) = depth × y_E (half-thickness reference) or depth × 2 y_E
    (full-thickness reference); ``"depth_mm"``: q sin(υ) = ``depth_length``; ``"length_mm"``: q = ``length``.

    Parameters
    ----------
    spec : itvms.assembly.CrackSpec
        The crack (SI).
    y_E : float
        Half-thickness of the tooth at the crack start, m.

    Returns
    -------
    float
        q, m.
    """
    ups = float(spec.angle)
    if spec.size == "length_mm":
        return float(spec.length)
    if spec.size == "depth_mm":
        return float(spec.depth_length) / math.sin(ups)
    ref = 2.0 * y_E if spec.depth_reference == "full_thickness" else y_E
    return float(spec.depth) * ref / math.sin(ups)


def _size_zero(spec) -> bool:
    return {"depth_pct": spec.depth, "depth_mm": spec.depth_length, "length_mm": spec.length}[
        spec.size
    ] == 0.0


def _y_of_x(gear: GearGeometry):
    """Healthy half-thickness y(X) along the profile (scalar, exact by root finding), and the X range."""
    X0, Y0, _, _ = gear.fillet(gear.u_root)
    X1, Y1, _, _ = gear.involute(gear.alpha_tip)

    def y_at(x: float) -> float:
        pos = gear.profile_param_at_x(x)
        if pos is None:  # at (or beyond) the root point or the tip
            return float(Y0) if x <= float(X0) else float(Y1)
        piece, t = pos
        return float((gear.fillet if piece == "fillet" else gear.involute)(t)[1])

    return y_at, float(X0), float(X1)


def build_crack(gear: GearGeometry, spec) -> CrackGeometry | None:
    """Crack geometry on ``gear``; None for ``type = none`` or a zero size.

    ``spec`` is an :class:`itvms.assembly.CrackSpec`: ``type``, the size (``size`` with ``depth`` and
    ``depth_reference``, ``depth_length`` or ``length``), ``angle`` (rad), ``start`` and ``location``
    (fraction), ``path``. A crack whose tip passes the centre line (more than 100 % of the half-thickness)
    keeps the limit-line section rule with the tip on the far side; it is refused where the tooth ends:
    the tip in the rim or the bore, or the limit line leaving the tooth through the opposite flank.

    Parameters
    ----------
    gear : GearGeometry
        The cracked gear.
    spec : itvms.assembly.CrackSpec
        The crack (SI).

    Returns
    -------
    CrackGeometry or None
        The crack (SI).
    """
    kind = spec.type
    if kind == "none" or _size_zero(spec):
        return None
    ups = float(spec.angle)
    loc = float(spec.location)
    x_E, y_E, r_E = _profile_at(gear, kind, loc, spec.start)
    q = crack_length(spec, y_E)
    x_G = x_E - q * math.cos(ups)
    y_G = y_E - q * math.sin(ups)
    depth = q * math.sin(ups) / y_E
    XB, YB, _, _ = gear.involute(gear.alpha_tip)
    x_B, y_B = float(XB), float(YB)
    y_at, x_root, x_tip = _y_of_x(gear)
    if x_G >= x_tip:
        raise CrackError("crack tip lies above the tooth tip")  # pragma: no cover - geometry guard
    if x_G <= gear.bore_radius:
        raise CrackError(
            f"the crack tip would lie inside the hub bore (x_G = {x_G * 1e3:.3f} mm from the centre, bore radius "
            f"{gear.bore_radius * 1e3:.3f} mm): reduce the crack size ({_size_text(spec, depth)}) or increase "
            f"crack.angle_deg ({math.degrees(ups):g})"
        )
    if x_G < x_root:
        raise CrackError(_leaves_tooth_message(kind, depth, ups, loc, x_E, y_E, x_G, x_root))
    if kind == "surface" and r_E >= gear.r_a:
        raise CrackError(f"crack.location_pct puts the surface crack at the tooth tip; got {loc * 100:g} %")
    prov = CrackGeometry(kind, spec.path, depth, ups, loc, x_E, y_E, r_E, x_G, y_G, x_B, y_B, ())
    xs = np.linspace(max(x_G, x_root), x_tip, 400)
    ys = np.array([y_at(x) for x in xs])
    _check_ligament(prov, xs, ys, spec)
    breaks = [x_G]
    # where the limit line meets the healthy profile (F): sign changes of y(x) - y_lim(x)
    diff = ys - prov.limit(xs)
    for i in np.nonzero(np.sign(diff[:-1]) * np.sign(diff[1:]) < 0)[0]:
        xf = brentq(lambda x: y_at(x) - float(prov.limit(x)), xs[i], xs[i + 1], xtol=1e-15)
        breaks.append(xf)
    breaks = sorted(b for b in breaks if x_root < b < x_tip)
    return CrackGeometry(kind, spec.path, depth, ups, loc, x_E, y_E, r_E, x_G, y_G, x_B, y_B, tuple(breaks))


def _size_text(spec, depth: float) -> str:
    """The active size key and its value, for messages (``depth``: penetration / y_E)."""
    if spec.size == "depth_mm":
        return f"crack.depth_mm = {spec.depth_length * 1e3:g}"
    if spec.size == "length_mm":
        return f"crack.length_mm = {spec.length * 1e3:g}"
    ref = 2.0 if spec.depth_reference == "full_thickness" else 1.0
    return f"crack.depth_pct = {depth / ref * 100.0:g} of the {spec.depth_reference.replace('_', '-')}"


def _check_ligament(crack: CrackGeometry, xs: np.ndarray, ys: np.ndarray, spec) -> None:
    """Refuse a crack whose limit line leaves the tooth through the opposite flank (section height <= 0
    somewhere between the tip G and the tooth tip): the tooth above it is cut off."""
    if np.all(crack.height(xs, ys) > 0.0):
        return
    x_cut = float(xs[np.argmax(crack.height(xs, ys) <= 0.0)])
    pen_max = _largest_penetration(crack, xs, ys)
    raise CrackError(
        f"the {crack.kind} crack cuts through the tooth: past the centre line its limit line leaves the "
        f"opposite flank at {x_cut * 1e3:.3f} mm from the gear centre ({_size_text(spec, crack.depth)}, "
        f"crack.angle_deg = {math.degrees(crack.angle):g}); the tooth keeps a ligament up to a penetration "
        f"of {pen_max * 1e3:.4g} mm = {pen_max / crack.y_E * 100.0:.4g} % of the half-thickness at the start"
    )


def _largest_penetration(crack: CrackGeometry, xs: np.ndarray, ys: np.ndarray) -> float:
    """Largest penetration q sin(υ) (m) at the crack's angle and start that keeps h > 0 (bisection)."""
    lo, hi = crack.y_E, crack.depth * crack.y_E  # the centre line keeps a ligament, the crack does not
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        q = mid / math.sin(crack.angle)
        c = replace(crack, x_G=crack.x_E - q * math.cos(crack.angle), y_G=crack.y_E - mid)
        sel = xs >= c.x_G
        lo, hi = (mid, hi) if np.all(c.height(xs[sel], ys[sel]) > 0.0) else (lo, mid)
    return lo

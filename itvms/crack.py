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
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from itvms.errors import CrackError
from itvms.geometry import GearGeometry

__all__ = ["CrackGeometry", "CrackWarning", "build_crack"]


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
        f"the limit is crack.depth_pct <= {depth_max:.4g} at crack.angle_deg = {math.degrees(ups):g}, or "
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


def _profile_at(gear: GearGeometry, kind: str, location: float):
    """Start point E: (X, Y, r, parameter) on the fillet (root) or involute (surface)."""
    if kind == "root":
        # the fillet (transition curve CD) is read from C, its junction with the involute, towards the
        # root circle D, as the paper labels the profile A (tip) -> B -> C -> D (docs/MODEL.md)
        u = gear.fillet_u_at_fraction(1.0 - location)
        X, Y, _, _ = gear.fillet(u)
    else:
        a = gear.involute_alpha_at_fraction(location)
        X, Y, _, _ = gear.involute(a)
    X, Y = float(X), float(Y)
    return X, Y, math.hypot(X, Y)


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
    """Crack geometry on ``gear``; None for ``type = none`` or zero depth.

    ``spec`` has ``type``, ``depth`` (fraction of the half-thickness), ``angle`` (rad), ``location``
    (fraction) and ``path`` (an :class:`itvms.assembly.CrackSpec`).
    """
    kind = spec.type
    if kind == "none" or spec.depth == 0.0:
        return None
    depth = float(spec.depth)
    ups = float(spec.angle)
    loc = float(spec.location)
    x_E, y_E, r_E = _profile_at(gear, kind, loc)
    q = depth * y_E / math.sin(ups)
    x_G = x_E - q * math.cos(ups)
    y_G = y_E - q * math.sin(ups)
    XB, YB, _, _ = gear.involute(gear.alpha_tip)
    x_B, y_B = float(XB), float(YB)
    y_at, x_root, x_tip = _y_of_x(gear)
    if x_G >= x_tip:
        raise CrackError("crack tip lies above the tooth tip")  # pragma: no cover - geometry guard
    if x_G <= gear.bore_radius:
        raise CrackError(
            f"the crack tip would lie inside the hub bore (x_G = {x_G * 1e3:.3f} mm from the centre, bore radius "
            f"{gear.bore_radius * 1e3:.3f} mm): reduce crack.depth_pct ({depth * 100.0:g}) or increase "
            f"crack.angle_deg ({math.degrees(ups):g})"
        )
    if x_G < x_root:
        raise CrackError(_leaves_tooth_message(kind, depth, ups, loc, x_E, y_E, x_G, x_root))
    if kind == "surface" and r_E >= gear.r_a:
        raise CrackError(f"crack.location_pct puts the surface crack at the tooth tip; got {loc * 100:g} %")

    breaks = [x_G]
    # where the limit line meets the healthy profile (F): sign changes of y(x) - y_lim(x)
    xs = np.linspace(max(x_G, x_root), x_tip, 400)
    prov = CrackGeometry(kind, spec.path, depth, ups, loc, x_E, y_E, r_E, x_G, y_G, x_B, y_B, ())
    diff = np.array([y_at(x) for x in xs]) - prov.limit(xs)
    for i in np.nonzero(np.sign(diff[:-1]) * np.sign(diff[1:]) < 0)[0]:
        xf = brentq(lambda x: y_at(x) - float(prov.limit(x)), xs[i], xs[i + 1], xtol=1e-15)
        breaks.append(xf)
    breaks = tuple(sorted(b for b in breaks if x_root < b < x_tip))
    return CrackGeometry(kind, spec.path, depth, ups, loc, x_E, y_E, r_E, x_G, y_G, x_B, y_B, breaks)

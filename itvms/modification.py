"""Profile modification of the teeth: linear or parabolic tip relief (ISO 21771:2007).

A tip relief removes material from the flank near the tip so that a tooth pair entering or leaving
contact is eased into the load instead of taking it at once. ISO 21771:2007 (section on profile
modifications) describes it by its amount ``C_alpha_a`` (depth of material removed at the tip
circle, normal to the flank, i.e. along the line of action for a spur gear) and its length
``L_C_alpha_a`` (extent of the modified part of the profile from the tip), here measured **along the
line of action** (= base radius x roll-angle difference, the unit in which the roll angle is usually
plotted); the modification follows a straight line (linear) or a parabola (parabolic) in that
coordinate. Smith (2003, "Gear Noise and Vibration", 2nd ed., ch. 3) uses the same description.

With ``u`` the distance of the contact point from the tip contact point along the line of action::

    linear:     f(u) = C_a (1 - u / L_a)        for 0 <= u < L_a, else 0
    parabolic:  f(u) = C_a (1 - u / L_a)^2      for 0 <= u < L_a, else 0

The pinion's tip contacts at ``s_end`` (``u_1 = s_end - s``), the wheel's at ``s_start``
(``u_2 = s - s_start``), ``s`` measured from T1 along the line of action. The **gap** of a pair at
``s`` is the sum of both flanks' deviations there: the approach a pair must take up before it
carries load (:func:`itvms.mesh.share_load`). Everything here is SI (m) and pure.

References
----------
ISO 21771:2007, Gears -- Cylindrical involute gears and gear pairs -- Concepts and geometry
(profile modifications: tip relief C_alpha_a, length of tip relief L_C_alpha_a).
J. D. Smith, Gear Noise and Vibration, 2nd ed., Marcel Dekker, 2003, ch. 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from itvms.config import MODIFICATION_KINDS, MODIFIED_GEARS
from itvms.errors import ConfigError

__all__ = ["MODIFICATION_KINDS", "MODIFIED_GEARS", "TipRelief", "relief_profile", "pair_gap"]


@dataclass(frozen=True)
class TipRelief:
    """A tip relief in SI: ``kind`` (none/linear/parabolic), ``amount`` C_a (m), ``length`` L_a (m,
    along the line of action from the tip contact point), on ``gear`` (pinion/wheel/both)."""

    kind: str = "none"
    amount: float = 0.0
    length: float = 0.0
    gear: str = "both"

    def __post_init__(self) -> None:
        if self.kind not in MODIFICATION_KINDS:
            raise ConfigError(f"modification.kind must be one of {MODIFICATION_KINDS}; got {self.kind!r}")
        if self.gear not in MODIFIED_GEARS:
            raise ConfigError(f"modification.gear must be one of {MODIFIED_GEARS}; got {self.gear!r}")
        if not (math.isfinite(self.amount) and self.amount >= 0.0):
            raise ConfigError(f"modification amount must be finite and >= 0 m; got {self.amount!r}")
        if self.active and not (math.isfinite(self.length) and self.length > 0.0):
            raise ConfigError(f"modification length must be finite and > 0 m; got {self.length!r}")

    @property
    def active(self) -> bool:
        """True if the relief removes any material (kind not none and amount > 0)."""
        return self.kind != "none" and self.amount > 0.0

    def on(self, gear: str) -> bool:
        """True if the teeth of ``gear`` ("pinion" or "wheel") are relieved."""
        return self.active and self.gear in (gear, "both")


def relief_profile(u, amount: float, length: float, kind: str) -> np.ndarray:
    """Deviation of a relieved flank from the involute at distance ``u`` from the tip, m.

    Parameters
    ----------
    u : array_like
        Distance of the contact point from the tip contact point along the line of action, m
        (``u >= 0`` on the flank; values < 0 are clipped to the tip).
    amount : float
        Tip relief C_alpha_a at the tip, m (>= 0).
    length : float
        Length of the relief L_C_alpha_a along the line of action, m (> 0).
    kind : {"none", "linear", "parabolic"}
        Shape of the relief: ``C_a (1 - u/L_a)`` or ``C_a (1 - u/L_a)^2`` on ``0 <= u < L_a``.

    Returns
    -------
    ndarray
        Material removed normal to the flank (>= 0), m, the shape of ``u``.

    References
    ----------
    ISO 21771:2007 (profile modifications, tip relief); Smith (2003), ch. 3.
    """
    u = np.asarray(u, dtype=float)
    if kind == "none" or amount == 0.0:
        return np.zeros(u.shape)
    if kind not in ("linear", "parabolic"):
        raise ConfigError(f"modification.kind must be one of {MODIFICATION_KINDS}; got {kind!r}")
    x = np.clip(1.0 - np.maximum(u, 0.0) / length, 0.0, None)
    return amount * (x if kind == "linear" else x * x)


def pair_gap(s, s_start: float, s_end: float, relief: TipRelief) -> np.ndarray:
    """Gap of a tooth pair in contact at ``s``: the sum of both flanks' deviations, m.

    Parameters
    ----------
    s : array_like
        Contact position, distance from T1 (pinion base-circle tangency) along the line of action, m.
    s_start, s_end : float
        Start (wheel tip) and end (pinion tip) of the path of contact, m
        (:attr:`itvms.geometry.GearPair.s_start`, :attr:`~itvms.geometry.GearPair.s_end`).
    relief : TipRelief
        The modification (pinion, wheel or both gears).

    Returns
    -------
    ndarray
        ``g(s) = f_1(s_end - s) + f_2(s - s_start)`` (>= 0), m; zeros without a modification.

    References
    ----------
    ISO 21771:2007 (profile modifications); Smith (2003), ch. 3 (tip relief and transmission error).
    """
    s = np.asarray(s, dtype=float)
    g = np.zeros(s.shape)
    if relief.on("pinion"):
        g = g + relief_profile(s_end - s, relief.amount, relief.length, relief.kind)
    if relief.on("wheel"):
        g = g + relief_profile(s - s_start, relief.amount, relief.length, relief.kind)
    return g

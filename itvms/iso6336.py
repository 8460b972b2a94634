"""ISO 6336-1 method-B tooth stiffness: single stiffness c′ and mesh stiffness c_γα of a steel pair.

Used by the plausibility guards of the core (:mod:`itvms.plausibility`: the computed mesh stiffness per
face width against the ISO band) and by ``itvms validate`` (:mod:`itvms.app.validation.references`
re-exports it).

Reference
---------
ISO 6336-1:2019, *Calculation of load capacity of spur and helical gears — Part 1: Basic principles,
introduction and general influence factors*, clause 9 (tooth stiffness parameters, method B).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from itvms.errors import ConfigError

__all__ = [
    "ISO6336_C",
    "ISO6336_TERMS",
    "ISO6336_CM",
    "ISO6336Stiffness",
    "iso6336_basic_rack_factor",
    "iso6336_stiffness",
    "iso6336_validity",
]

# ---------------------------------------------------------------------------------------------
# ISO 6336-1 method B

#: ISO 6336-1 method B coefficients of the theoretical single stiffness (q' in mm µm/N)
ISO6336_C: dict[str, float] = {
    "C1": 0.04723,
    "C2": 0.15551,
    "C3": 0.25791,
    "C4": -0.00635,
    "C5": -0.11654,
    "C6": -0.00193,
    "C7": -0.24188,
    "C8": 0.00529,
    "C9": 0.00182,
}

#: the term each coefficient multiplies in q'
ISO6336_TERMS: dict[str, str] = {
    "C1": "1",
    "C2": "1/z_n1",
    "C3": "1/z_n2",
    "C4": "x1",
    "C5": "x1/z_n1",
    "C6": "x2",
    "C7": "x2/z_n2",
    "C8": "x1²",
    "C9": "x2²",
}

#: theoretical correction factor C_M (solid disc gears)
ISO6336_CM = 0.8


@dataclass(frozen=True)
class ISO6336Stiffness:
    """ISO 6336-1 method-B tooth stiffness of a spur/helical pair.

    Attributes
    ----------
    q_prime : float
        Minimum flexibility of a tooth pair q′, mm µm/N.
    c_th : float
        Theoretical single stiffness c′_th = 1/q′, N/(mm µm).
    C_M, C_R, C_B, C_F : float
        Theoretical correction, gear-blank, basic-rack and light-load (F_t/b < 100 N/mm) factors.
    c_prime : float
        Single stiffness c′ = c′_th C_M C_R C_B cos β C_F, N/(mm µm).
    c_gamma_alpha : float
        Mesh stiffness c_γα = c′ (0.75 ε_α + 0.25), N/(mm µm).
    face_width_m : float
        Face width b, m.
    """

    q_prime: float
    c_th: float
    C_M: float
    C_R: float
    C_B: float
    C_F: float
    c_prime: float
    c_gamma_alpha: float
    face_width_m: float

    @property
    def single_N_m(self) -> float:
        """c′ b in N/m (N/(mm µm) × mm = N/µm = 1e6 N/m)."""
        return self.c_prime * self.face_width_m * 1e3 * 1e6

    @property
    def mesh_N_m(self) -> float:
        """c_γα b in N/m."""
        return self.c_gamma_alpha * self.face_width_m * 1e3 * 1e6


def iso6336_basic_rack_factor(hfp_over_m: float = 1.25, alpha_pn_deg: float = 20.0) -> float:
    """Basic-rack factor C_B = [1 + 0.5 (1.2 − h_fP/m_n)] [1 − 0.02 (20° − α_Pn)] (ISO 6336-1, clause 9).

    h_fP is the dedendum of the basic rack of the gear (the cutter addendum), α_Pn its pressure angle in
    degrees. ISO 53 profile A (h_fP = 1.25 m_n, 20°) gives 0.975.

    Parameters
    ----------
    hfp_over_m : float
        h_fP / m_n.
    alpha_pn_deg : float
        α_Pn, deg.

    Returns
    -------
    float
        C_B (dimensionless).
    """
    return (1.0 + 0.5 * (1.2 - hfp_over_m)) * (1.0 - 0.02 * (20.0 - alpha_pn_deg))


def iso6336_validity(x1: float, x2: float) -> list[str]:
    """Conditions of ISO 6336-1 method B for c′_th that (x1, x2) violate (empty list = within them).

    The coefficient fit holds for external steel gears with x1 ≥ x2 and −0.5 ≤ x1 + x2 ≤ 2.0.

    Parameters
    ----------
    x1, x2 : float
        Profile shift coefficients.

    Returns
    -------
    list of str
        The violated conditions.
    """
    bad = []
    if x1 < x2:
        bad.append(f"x1 >= x2 required; got x1={x1!r}, x2={x2!r}")
    if not -0.5 <= x1 + x2 <= 2.0:
        bad.append(f"-0.5 <= x1 + x2 <= 2.0 required; got {x1 + x2!r}")
    return bad


def _q_prime(x1: float, x2: float, zn1: float, zn2: float) -> float:
    """q′ of ISO 6336-1 method B (table of the coefficients C1..C9), mm µm/N."""
    c = ISO6336_C
    return (
        c["C1"]
        + c["C2"] / zn1
        + c["C3"] / zn2
        + c["C4"] * x1
        + c["C5"] * x1 / zn1
        + c["C6"] * x2
        + c["C7"] * x2 / zn2
        + c["C8"] * x1**2
        + c["C9"] * x2**2
    )


def iso6336_stiffness(
    z1: int,
    z2: int,
    x1: float,
    x2: float,
    eps_alpha: float,
    face_width_m: float,
    *,
    hfp_over_m: float = 1.25,
    alpha_pn_deg: float = 20.0,
    beta_deg: float = 0.0,
    C_R: float = 1.0,
    line_load_N_mm: float | None = None,
) -> ISO6336Stiffness:
    """ISO 6336-1 method-B single stiffness c′ and mesh stiffness c_γα of a steel pair.

    q′ = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2 + C8 x1² + C9 x2²  (mm µm/N),
    c′_th = 1/q′, c′ = c′_th C_M C_R C_B cos β, c_γα = c′ (0.75 ε_α + 0.25), with z_n = z / cos³ β,
    C_M = 0.8, C_R = 1 for solid blanks, C_B from :func:`iso6336_basic_rack_factor`. For a specific load
    F_t K_A / b below 100 N/mm, c′ is multiplied by [(F_t K_A / b)/100]^0.25 (``line_load_N_mm``; None =
    at least 100 N/mm).

    Parameters
    ----------
    z1, z2 : int
        Tooth numbers of pinion and wheel (external gears).
    x1, x2 : float
        Profile shift coefficients.
    eps_alpha : float
        Transverse contact ratio ε_α.
    face_width_m : float
        Face width b, m.
    hfp_over_m : float
        Basic-rack dedendum h_fP / m_n.
    alpha_pn_deg : float
        Basic-rack pressure angle, deg.
    beta_deg : float
        Helix angle, deg.
    C_R : float
        Gear blank factor (1: solid).
    line_load_N_mm : float, optional
        F_t K_A / b, N/mm (None: at least 100 N/mm).

    Returns
    -------
    ISO6336Stiffness
        q′ (mm µm/N), c′ and c_γα (N/(mm µm)), the factors; ``single_N_m`` / ``mesh_N_m``: times the face width, N/m.
    """
    if z1 < 1 or z2 < 1:
        raise ConfigError(f"z1, z2 (tooth numbers) must be positive; got {z1!r}, {z2!r}")
    if face_width_m <= 0.0:
        raise ConfigError(f"face_width_m must be > 0 m; got {face_width_m!r}")
    cb = math.cos(math.radians(beta_deg))
    zn1, zn2 = z1 / cb**3, z2 / cb**3
    q = _q_prime(x1, x2, zn1, zn2)
    c_th = 1.0 / q
    c_b = iso6336_basic_rack_factor(hfp_over_m, alpha_pn_deg)
    c_f = 1.0 if line_load_N_mm is None or line_load_N_mm >= 100.0 else (line_load_N_mm / 100.0) ** 0.25
    c_prime = c_th * ISO6336_CM * C_R * c_b * cb * c_f
    return ISO6336Stiffness(
        q_prime=q,
        c_th=c_th,
        C_M=ISO6336_CM,
        C_R=C_R,
        C_B=c_b,
        C_F=c_f,
        c_prime=c_prime,
        c_gamma_alpha=c_prime * (0.75 * eps_alpha + 0.25),
        face_width_m=face_width_m,
    )

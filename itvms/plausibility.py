"""Plausibility guards on accepted inputs: results that are in range but physically implausible.

Each guard either raises a clear :class:`~itvms.errors.PlausibilityError` (the result would be
nonsense) or issues a :class:`PlausibilityWarning` (the result is usable but outside what the model was
fitted for). The command line prints warnings as one line and also puts them into the JSON summaries
(``warnings: [...]``), never only to stderr.

Guards of the stiffness core (this module; the dynamics guards live in :mod:`itvms.pipeline.guards`):

* mesh stiffness per face width against ISO 6336-1 method B (:mod:`itvms.iso6336`), scaled by
  E / 206 GPa for other materials: warning outside :data:`ISO_WARN_BAND`, error outside
  :data:`ISO_ERROR_BAND` (the band is wide because the model and ISO differ in contact and foundation
  terms; the baseline pair lies within 4 % of ISO);
* maximum Hertz pressure p_H at the pitch point (Johnson 1985, eq. 4.45) above
  :data:`MAX_CONTACT_PRESSURE_PA` (beyond the static contact strength of hardened steel);
* EHL nodes at which the Newton solver did not converge and the Pan-Hamrock fit replaced it (counted);
* the dense EHL Jacobian (``ehl.nodes ** 2`` doubles) against :data:`EHL_MEMORY_LIMIT_BYTES`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

from itvms.contact.hertz import hertz_max_pressure, reduced_modulus
from itvms.docstrings import fill
from itvms.errors import PlausibilityError, WorkLimitError
from itvms.iso6336 import iso6336_stiffness

__all__ = [
    "PlausibilityWarning",
    "ISO_WARN_BAND",
    "ISO_ERROR_BAND",
    "MAX_CONTACT_PRESSURE_PA",
    "EHL_MEMORY_LIMIT_BYTES",
    "E_STEEL_ISO_PA",
    "iso_ratio",
    "check_mesh_stiffness",
    "pitch_point_pressure",
    "check_contact_pressure",
    "check_ehl_fallbacks",
    "check_ehl_work",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "contact_ratio_youngs_modulus": """\
contact_ratio : float
    Transverse contact ratio.
youngs_modulus : float
    Young's modulus of the gears, Pa.""",
}


class PlausibilityWarning(UserWarning):
    """An accepted input gives a result outside the range the model is fitted or validated for."""


#: ratio computed / ISO 6336-1 mesh stiffness outside which a warning is issued
ISO_WARN_BAND = (0.6, 1.6)
#: ratio outside which the result is refused (a factor 5 from ISO: the model is extrapolated too far)
ISO_ERROR_BAND = (0.2, 5.0)
#: Young's modulus of the steel of ISO 6336-1 (E_st = 206 000 N/mm²), Pa
E_STEEL_ISO_PA = 206e9
#: maximum plausible Hertz pressure of steel gear flanks, Pa (static contact strength of case-hardened
#: steel ~ 2.5-3 GPa; ISO 6336-5 allowable contact stress of the best grade ~ 1.65 GPa)
MAX_CONTACT_PRESSURE_PA = 3.0e9
#: memory allowed for the dense EHL Jacobian and its factorisation (a few N x N double arrays)
EHL_MEMORY_LIMIT_BYTES = 512 * 1024**2
#: number of N x N double arrays the Newton EHL solver holds at once (Jacobian, LU factors, kernel)
_EHL_DENSE_ARRAYS = 4


@fill(_DOC)
def iso_ratio(k_mean: float, gear, contact_ratio: float, youngs_modulus: float) -> tuple[float, float]:
    """Ratio of ``k_mean`` to the ISO 6336-1 mesh stiffness c_γα b of ``gear``, and that stiffness (N/m).

    ``gear``: :class:`itvms.assembly.GearInputs`. ISO's c′ is for steel (E_st = 206 GPa); other
    materials scale with E / E_st (ISO 6336-1, clause 9). The light-load factor C_F is not applied.

    Parameters
    ----------
    k_mean : float
        Revolution-mean healthy mesh stiffness, N/m.
    gear : itvms.assembly.GearInputs
        The pair's gear data (tooth numbers, profile shifts, face width m).
    %(contact_ratio_youngs_modulus)s

    Returns
    -------
    iso_ratio : tuple of float
        ``(ratio, c_gamma_alpha_b)``: dimensionless ratio and the ISO mesh stiffness, N/m.
    """
    iso = iso6336_stiffness(gear.z1, gear.z2, gear.x1, gear.x2, contact_ratio, gear.face_width)
    ref = iso.mesh_N_m * youngs_modulus / E_STEEL_ISO_PA
    return float(k_mean) / ref, ref


@fill(_DOC)
def check_mesh_stiffness(k_mean: float, gear, contact_ratio: float, youngs_modulus: float) -> str | None:
    """Compare the revolution-mean healthy mesh stiffness with ISO 6336-1 (see the module notes).

    Returns the warning text (also issued as :class:`PlausibilityWarning`) or None.

    Parameters
    ----------
    k_mean : float
        Revolution-mean healthy mesh stiffness, N/m.
    gear : itvms.assembly.GearInputs
        The pair's gear data.
    %(contact_ratio_youngs_modulus)s

    Returns
    -------
    check_mesh_stiffness : str or None
        The warning text (also issued as :class:`PlausibilityWarning`), None when plausible.

    Raises
    ------
    PlausibilityError
        The ratio is outside :data:`ISO_ERROR_BAND`.
    """
    ratio, ref = iso_ratio(k_mean, gear, contact_ratio, youngs_modulus)
    per_width = k_mean / gear.face_width * 1e-9  # N/m per m = N/(mm µm) * 1e9
    text = (
        f"mesh stiffness {k_mean:.4g} N/m ({per_width:.3g} N/(mm·µm) per face width) is {ratio:.3g} x the "
        f"ISO 6336-1 method-B c_γα b = {ref:.4g} N/m for z1={gear.z1}, z2={gear.z2}, "
        f"module {gear.module * 1e3:g} mm"
    )
    lo, hi = ISO_ERROR_BAND
    if not (lo <= ratio <= hi):
        raise PlausibilityError(
            f"{text}: outside the plausible band [{lo:g}, {hi:g}] x ISO; the tooth and fillet-foundation "
            f"fits are extrapolated (check gear.bore_radius_mm / gear.bore_radius2_mm against the root "
            f"radii, gear.z1, gear.z2, gear.module_mm)"
        )
    lo, hi = ISO_WARN_BAND
    if not (lo <= ratio <= hi):
        msg = f"{text}: outside [{lo:g}, {hi:g}] x ISO (model extrapolated)"
        warnings.warn(msg, PlausibilityWarning, stacklevel=2)
        return msg
    return None


def pitch_point_pressure(torque: float, r_b1: float, r_b2: float, alpha_w: float, face_width: float, E, nu):
    """Maximum Hertz pressure at the pitch point with the whole normal load on one pair, Pa.

    F_n = T / r_b1, w = F_n / b, R = R1 R2 / (R1 + R2) with R_i = r_bi tan α_w (Johnson 1985, eq. 4.45).

    Parameters
    ----------
    torque : float
        Pinion torque, N m.
    r_b1, r_b2 : float
        Base radii, m.
    alpha_w : float
        Working pressure angle, rad.
    face_width : float
        Face width, m.
    E, nu : float
        Young's modulus, Pa, and Poisson's ratio.

    Returns
    -------
    pitch_point_pressure : float
        p_H, Pa.
    """
    w = torque / r_b1 / face_width
    R1, R2 = r_b1 * math.tan(alpha_w), r_b2 * math.tan(alpha_w)
    return hertz_max_pressure(w, R1 * R2 / (R1 + R2), reduced_modulus(E, nu))


def check_contact_pressure(p_max: float, torque: float) -> str | None:
    """Warning text (also issued) when the Hertz pressure ``p_max`` exceeds :data:`MAX_CONTACT_PRESSURE_PA`.

    Parameters
    ----------
    p_max : float
        Maximum Hertz pressure, Pa.
    torque : float
        Pinion torque, N m (named in the message).

    Returns
    -------
    check_contact_pressure : str or None
        The warning text, None below the limit.
    """
    if p_max > MAX_CONTACT_PRESSURE_PA:
        msg = (
            f"maximum Hertz contact pressure {p_max / 1e9:.3g} GPa at operating.torque_Nm = {torque:g} N·m "
            f"exceeds {MAX_CONTACT_PRESSURE_PA / 1e9:g} GPa (beyond the contact strength of hardened steel; "
            "the elastic contact model does not hold)"
        )
        warnings.warn(msg, PlausibilityWarning, stacklevel=2)
        return msg
    return None


def check_ehl_fallbacks(fallbacks: Sequence, n_solves: int, max_iter: int, tol: float) -> str | None:
    """Warning text (also issued) when some EHL solves fell back to the Pan-Hamrock film formula.

    Parameters
    ----------
    fallbacks : sequence
        The EHL solves that fell back (position m, load N).
    n_solves : int
        EHL solves of the contact map.
    max_iter : int
        Newton iterations allowed (``ehl.max_iter``).
    tol : float
        Tolerance (``ehl.tol``).

    Returns
    -------
    check_ehl_fallbacks : str or None
        The warning text, None without fallbacks.
    """
    n = len(fallbacks)
    if n == 0:
        return None
    msg = (
        f"EHL: {n} of {n_solves} line-contact solves did not converge (ehl.max_iter = {max_iter}, "
        f"ehl.tolerance = {tol:g}) and were replaced by the Pan-Hamrock (1989) film fit with the Hertz "
        "mean pressure; raise ehl.max_iter or relax ehl.tolerance"
    )
    warnings.warn(msg, PlausibilityWarning, stacklevel=2)
    return msg


def check_ehl_work(nodes: int, lubrication: bool) -> None:
    """Refuse an EHL grid whose dense Jacobian does not fit :data:`EHL_MEMORY_LIMIT_BYTES`.

    Parameters
    ----------
    nodes : int
        EHL grid nodes (``ehl.nodes``).
    lubrication : bool
        Whether the EHL solver runs at all (``model.lubrication``).

    Raises
    ------
    WorkLimitError
        ``nodes``² x 8 B x (arrays held at once) exceeds the limit; the message gives the largest
        ``ehl.nodes`` that fits.
    """
    if not lubrication:
        return
    need = _EHL_DENSE_ARRAYS * 8 * int(nodes) ** 2
    if need > EHL_MEMORY_LIMIT_BYTES:
        n_max = int(math.isqrt(EHL_MEMORY_LIMIT_BYTES // (_EHL_DENSE_ARRAYS * 8)))
        raise WorkLimitError(
            f"ehl.nodes = {nodes} needs dense {nodes} x {nodes} Newton matrices of about "
            f"{need / 1024**2:.0f} MiB (limit {EHL_MEMORY_LIMIT_BYTES / 1024**2:g} MiB): use ehl.nodes <= {n_max} "
            "(the film converges with a few hundred nodes; the baseline uses 256)"
        )

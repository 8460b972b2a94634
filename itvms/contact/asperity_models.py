"""The registry of summit laws of the rough contact (config key ``model.asperity``).

``"gw"``
    Greenwood & Williamson (1966): every summit a Hertz sphere, purely elastic
    (:class:`~itvms.contact.asperity.GreenwoodWilliamson`).
``"kogut-etsion"``
    Kogut & Etsion (2002, 2003): elastic, elastic–plastic and fully plastic summits by the
    finite-element fits, yield inception at ω_c of Chang, Etsion & Bogy (1987)
    (:class:`~itvms.contact.elastoplastic.KogutEtsion`).

Both use the Hertz contact modulus E* = E′/2 of the summit–flat contact and report the
Greenwood–Williamson plasticity index ψ = (E*/H)(σ_s/β)^½ with the flank hardness H.
"""

from __future__ import annotations

from collections.abc import Callable

from itvms.contact.asperity import GreenwoodWilliamson
from itvms.contact.elastoplastic import KogutEtsion
from itvms.contact.model import AsperityModel
from itvms.errors import ConfigError

__all__ = ["ASPERITY_MODELS", "asperity_model"]

#: ``model.asperity`` name -> constructor ``(E_star [Pa], hardness [Pa], nu) -> AsperityModel``
ASPERITY_MODELS: dict[str, Callable[[float, float, float], AsperityModel]] = {
    "gw": lambda E_star, hardness, nu: GreenwoodWilliamson(E_star, hardness, nu),
    "kogut-etsion": lambda E_star, hardness, nu: KogutEtsion(E_star, hardness, nu),
}


def asperity_model(name: str, E_star: float, hardness: float, nu: float) -> AsperityModel:
    """The summit law ``name`` of :data:`ASPERITY_MODELS` for the contact modulus E* (Pa), the flank
    hardness H (Pa) and Poisson's ratio ν.

    Parameters
    ----------
    name : str
        A key of :data:`ASPERITY_MODELS`.
    E_star : float
        Hertz contact modulus E* = E'/2, Pa.
    hardness : float
        Flank hardness H, Pa.
    nu : float
        Poisson's ratio.

    Returns
    -------
    AsperityModel
        The summit law (elastic Greenwood–Williamson or elastic–plastic Kogut–Etsion).
    """
    try:
        make = ASPERITY_MODELS[name]
    except KeyError:
        raise ConfigError(
            f"model.asperity must be one of {', '.join(map(repr, ASPERITY_MODELS))}; got {name!r}"
        ) from None
    return make(E_star, hardness, nu)

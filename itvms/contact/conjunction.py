"""The lubricated conjunction: elastic bodies in series with the film and asperities (``model.contact``).

Two ways of closing the contact term of a tooth pair are offered (``itvms.config.CONTACT_MODES``):

``"paper"`` (default)
    k_c = k_r + k_o (Zhou et al., Machines 2026, 14, 759, section 2.3 and Eq. 12): the asperity and
    oil-film stiffness *replace* the Hertzian contact stiffness of the dry model.
``"series"``
    1/k_c = 1/k_H + 1/(k_r + k_o): the elastic (Hertzian) compliance of the two bodies under the
    conjunction stays in series with the interface layer (asperities in parallel with the film). The
    mutual approach of distant points of the two teeth is the elastic approach of the bodies plus the
    compression of the interface layer between them (Johnson 1985, Contact Mechanics, ch. 4 and
    ch. 13; Greenwood & Williamson 1966; Johnson, Greenwood & Poon 1972). k_H is the dry model's Hertz stiffness
    (:func:`itvms.contact.hertz.dry_hertz_stiffness`), so with an infinitely stiff interface the lubricated model
    is the dry model exactly.

Derivation and datum: docs/MODEL.md (contact stiffness, conjunction in series).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from itvms.errors import ConfigError

__all__ = ["series_stiffness", "SeriesContact"]


def series_stiffness(k_elastic: ArrayLike, k_interface: ArrayLike) -> np.ndarray:
    """Series combination k = 1 / (1/k_elastic + 1/k_interface), N/m (elementwise).

    Parameters
    ----------
    k_elastic : array_like
        Elastic (Hertzian) stiffness of the two bodies, N/m, > 0.
    k_interface : array_like
        Stiffness of the interface layer k_r + k_o, N/m, > 0; ``inf`` (rigid layer) gives k_elastic exactly.

    Returns
    -------
    numpy.ndarray
        k, N/m.
    """
    ke = np.asarray(k_elastic, dtype=float)
    ki = np.asarray(k_interface, dtype=float)
    for name, k in (("k_elastic", ke), ("k_interface", ki)):
        if np.any(np.isnan(k)) or np.any(k <= 0.0):
            raise ConfigError(f"{name} must be in (0, inf] N/m; got {k!r}")
    if np.any(np.isinf(ke)):
        raise ConfigError(
            f"k_elastic must be finite (a rigid body has no Hertz compliance to add); got {ke!r}"
        )
    return 1.0 / (1.0 / ke + 1.0 / ki)


@dataclass(frozen=True)
class SeriesContact:
    """Contact model with the Hertz compliance 1/k_H in series with an interface contact model.

    ``interface`` is any contact model with ``compliance(s, load)`` (m/N) and ``load_dependent``, e.g. an
    :class:`itvms.contact.contact_map.ContactMap` of k_r + k_o; film queries (``film``, ``film_range``,
    ``fallbacks``, ``label``) are passed through to it.
    """

    interface: Any
    k_hertz: float

    def __post_init__(self) -> None:
        k = float(self.k_hertz)
        if not (np.isfinite(k) and k > 0.0):
            raise ConfigError(
                f"k_hertz (Hertz contact stiffness) must be in (0, inf) N/m; got {self.k_hertz!r}"
            )

    @property
    def load_dependent(self) -> bool:
        return bool(self.interface.load_dependent)

    def compliance(self, s, load) -> np.ndarray:
        """1/k_H + 1/(k_r + k_o) at positions ``s`` (m) and pair loads ``load`` (N), m/N."""
        return 1.0 / self.k_hertz + self.interface.compliance(s, load)

    def stiffness(self, s, load) -> np.ndarray:
        return 1.0 / self.compliance(s, load)

    def __getattr__(self, name: str):
        # film, film_range, fallbacks, label, ...: properties of the interface layer
        if name.startswith("_") or name in ("interface", "k_hertz"):
            raise AttributeError(name)
        return getattr(self.interface, name)

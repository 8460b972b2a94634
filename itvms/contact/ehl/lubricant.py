"""Lubricant laws: Roelands pressure-viscosity and Dowson-Higginson pressure-density.

Both laws as printed in the paper (Zhou et al., Machines 2026, 14, 759, section 2.2, after [5]):

* viscosity (Roelands 1966 form with the 9.67 constant for eta in Pa s)::

      eta(p) = eta0 * exp{ (ln eta0 + 9.67) * [ -1 + (1 + p/p0)**Z ] }

* density (Dowson & Higginson 1966, p in Pa)::

      rho(p) = rho0 * [ 1 + 0.6e-9 p / (1 + 1.7e-9 p) ]

SI units throughout (Pa, Pa s, kg/m^3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from itvms.errors import ConfigError

__all__ = ["Lubricant", "lubricant_laws", "roelands_alpha", "ROELANDS_C", "DH_A", "DH_B"]

#: Roelands constant for viscosity in Pa s: ln(eta_inf) = -9.67 (eta_inf = 6.31e-5 Pa s)
ROELANDS_C = 9.67
#: Dowson-Higginson density constants, 1/Pa
DH_A = 0.6e-9
DH_B = 1.7e-9


def _positive(name: str, value: float, hi: float | None = None) -> float:
    v = float(value)
    if not math.isfinite(v) or v <= 0.0 or (hi is not None and v > hi):
        rng = f"(0, {hi!r}]" if hi is not None else "(0, inf)"
        raise ConfigError(f"{name} must be a finite number in {rng}; got {value!r}")
    return v


@dataclass(frozen=True)
class Lubricant:
    """Isothermal lubricant with Roelands viscosity and Dowson-Higginson density.

    Parameters
    ----------
    eta0_Pas : float
        Ambient (zero-pressure) dynamic viscosity eta0 [Pa s] (Table 1: 0.05; built from the SI
        lubricant of a run by :func:`lubricant_laws`).
    p0_Pa : float
        Roelands pressure reference factor p0 [Pa]; Table 1: 1.96e8.
    Z : float
        Roelands pressure-viscosity exponent [-]; Table 1: 0.68.
    rho0_kg_m3 : float
        Ambient density rho0 [kg/m^3] (the isothermal EHL solution does not depend on it: only
        rho/rho0 enters the Reynolds equation).
    """

    eta0_Pas: float
    p0_Pa: float
    Z: float
    rho0_kg_m3: float

    def __post_init__(self) -> None:
        _positive("Lubricant.eta0_Pas", self.eta0_Pas, 100.0)
        _positive("Lubricant.p0_Pa", self.p0_Pa)
        _positive("Lubricant.Z", self.Z, 5.0)
        _positive("Lubricant.rho0_kg_m3", self.rho0_kg_m3)
        if math.log(self.eta0_Pas) + ROELANDS_C <= 0.0:
            raise ConfigError(
                "Lubricant.eta0_Pas must exceed exp(-9.67) = 6.3e-5 Pa s for the Roelands law to increase "
                f"with pressure; got {self.eta0_Pas!r}"
            )

    @property
    def roelands_exponent_scale(self) -> float:
        """ln(eta0) + 9.67 [-], the prefactor of the Roelands exponent."""
        return math.log(self.eta0_Pas) + ROELANDS_C

    @staticmethod
    def _check_p(p: ArrayLike) -> np.ndarray:
        arr = np.asarray(p, dtype=float)
        if not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
            bad = arr[~(np.isfinite(arr) & (arr >= 0.0))].ravel()[0]
            raise ConfigError(f"pressure p must be finite and >= 0 Pa; got {bad!r}")
        return arr

    def viscosity(self, p: ArrayLike) -> np.ndarray:
        """Dynamic viscosity eta(p) [Pa s] (Roelands), for gauge pressure p >= 0 [Pa]."""
        arr = self._check_p(p)
        expo = self.roelands_exponent_scale * (np.power(1.0 + arr / self.p0_Pa, self.Z) - 1.0)
        if np.any(expo > 700.0):
            raise ConfigError(
                f"pressure p too high for the Roelands law (viscosity overflows); got max {arr.max()!r} Pa"
            )
        return self.eta0_Pas * np.exp(expo)

    def density(self, p: ArrayLike) -> np.ndarray:
        """Density rho(p) [kg/m^3] (Dowson-Higginson), for gauge pressure p >= 0 [Pa]."""
        arr = self._check_p(p)
        return self.rho0_kg_m3 * (1.0 + DH_A * arr / (1.0 + DH_B * arr))


def lubricant_laws(spec) -> Lubricant:
    """The pressure-viscosity (Roelands) and pressure-density (Dowson-Higginson) laws of a lubricant.

    Parameters
    ----------
    spec : itvms.assembly.Lubricant
        The SI lubricant of a run (``eta0`` Pa s, ``p0`` Pa, ``Z``, ``rho0`` kg/m^3).

    Returns
    -------
    Lubricant
        The laws' constants for the EHL solver (SI).
    """
    return Lubricant(eta0_Pas=spec.eta0, p0_Pa=spec.p0, Z=spec.Z, rho0_kg_m3=spec.rho0)


def roelands_alpha(lubricant: Lubricant) -> float:
    """Initial pressure-viscosity coefficient of the Roelands law, alpha = d(ln eta)/dp at p = 0.

    ``alpha = Z (ln eta0 + 9.67) / p0``; for Table 1 (0.05 Pa s, 1.96e8 Pa, 0.68) alpha = 2.32e-8 1/Pa.
    This is the alpha entering the material parameter G = alpha E' of the film-thickness formulas.

    Parameters
    ----------
    lubricant : Lubricant
        Roelands constants (``eta0_Pas`` Pa s, ``p0_Pa`` Pa, ``Z``).

    Returns
    -------
    float
        alpha, 1/Pa.
    """
    if not isinstance(lubricant, Lubricant):
        raise ConfigError(f"lubricant must be an itvms.contact.ehl.Lubricant; got {type(lubricant).__name__}")
    return lubricant.Z * lubricant.roelands_exponent_scale / lubricant.p0_Pa

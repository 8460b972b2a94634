"""Elastic-deformation influence matrix of a line contact, exact for piecewise-linear pressure.

Plane-strain surface deflection of two elastic half-spaces under a pressure strip (Johnson,
Contact Mechanics, 1985, Eq. 2.25b, summed over both bodies with the reduced modulus E')::

    delta(x) = -(2/(pi E')) * integral p(s) ln (x - s)^2 ds  =  -(4/(pi E')) * integral p(s) ln|x - s| ds

(+ an arbitrary constant, absorbed in h0). In Hertz-dimensionless variables X = x/b, P = p/p_H and
H = h R / b^2, with b^2 = 8 w R/(pi E') and p_H = 2 w/(pi b), the prefactor becomes exactly 1/pi::

    H_el(X) = -(1/pi) * integral P(S) ln|X - S| dS.

On a uniform grid with spacing d and the pressure interpolated linearly between nodes (hat
functions phi_j), the influence coefficient is integrated in closed form::

    K_ij = integral phi_j(S) ln|X_i - S| dS = [G2(t + d) - 2 G2(t) + G2(t - d)] / d,   t = X_i - X_j,

with G2(t) = t^2/2 ln|t| - 3 t^2/4 (G2'' = ln|t|, G2(0) = 0); the identity is the Peano-kernel form
of the second difference. K depends only on ``|i - j|`` (Toeplitz).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import toeplitz

__all__ = ["log_kernel_coefficients", "deformation_matrix"]


def _g2(t: np.ndarray) -> np.ndarray:
    t = np.abs(np.asarray(t, dtype=float))
    out = np.zeros_like(t)
    nz = t > 0.0
    out[nz] = 0.5 * t[nz] ** 2 * np.log(t[nz]) - 0.75 * t[nz] ** 2
    return out


def log_kernel_coefficients(n: int, dx: float) -> np.ndarray:
    """First row of the Toeplitz matrix K_ij = integral phi_j(S) ln|X_i - S| dS, for ``|i - j| = 0..n-1``.

    Parameters
    ----------
    n : int
        Number of grid nodes.
    dx : float
        Uniform grid spacing (any length unit; the result is in that unit times ln of that unit).

    Returns
    -------
    numpy.ndarray
        The ``n`` coefficients (unit of ``dx`` times ln of that unit).
    """
    t = np.arange(n, dtype=float) * dx
    return (_g2(t + dx) - 2.0 * _g2(t) + _g2(t - dx)) / dx


@lru_cache(maxsize=16)
def _deformation_matrix_cached(n: int, dx: float) -> np.ndarray:
    m = -toeplitz(log_kernel_coefficients(n, dx)) / np.pi
    m.setflags(write=False)
    return m


def deformation_matrix(n: int, dx: float) -> np.ndarray:
    """Dimensionless deflection matrix D with H_el = D @ P (D = -K/pi), read-only and cached.

    Parameters
    ----------
    n : int
        Number of nodes of the uniform grid.
    dx : float
        Grid spacing in Hertz half-widths.

    Returns
    -------
    numpy.ndarray
        The ``(n, n)`` matrix (dimensionless, read-only).
    """
    return _deformation_matrix_cached(int(n), float(dx))

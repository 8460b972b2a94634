"""Result of a simulation: uniform time histories with units (``docs/INTERFACES.md`` section 3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dynamics.diagnostics import indicators
from dynamics.params import DynamicsParameters
from dynamics.plots import plot_revolutions, plot_signals, plot_spectrum

__all__ = ["SimulationResult"]


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time histories of one run, sampled uniformly.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time since the end of the warm-up, s (uniform, ``k / rate_hz``).
    signals_ : dict
        ``name -> (unit, array (N,))``; see ``docs/model/dynamics.md`` section 8. Use
        :meth:`signals`.
    states : ndarray, shape (n, N)
        Raw integration states at the samples (relative coordinates).
    state_names : tuple of str
    params : DynamicsParameters
    info : dict
        Solver settings and counters (``nfev``, ``wall_s``, ``breakpoints``, ``contact_events``,
        ``t_start_s``, optional ``shooting`` report).
    """

    t: np.ndarray
    signals_: dict[str, tuple[str, np.ndarray]]
    states: np.ndarray
    state_names: tuple[str, ...]
    params: DynamicsParameters
    info: dict[str, Any] = field(default_factory=dict)

    def signals(self) -> dict[str, tuple[str, np.ndarray]]:
        """``{name: (unit, array)}`` of every recorded signal (what the MCAP/rerun writers take)."""
        return dict(self.signals_)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals_[name][1]
        except KeyError:
            raise KeyError(f"no signal {name!r}; available: {', '.join(self.signals_)}") from None

    def unit(self, name: str) -> str:
        """Unit of a signal."""
        return self.signals_[name][0]

    def state(self, name: str) -> np.ndarray:
        """One raw state history (e.g. ``"q"``, ``"dphi1"``)."""
        return self.states[self.state_names.index(name)]

    @property
    def rate_hz(self) -> float:
        return float(self.info.get("rate_hz", 1.0 / (self.t[1] - self.t[0]) if self.t.size > 1 else 1.0))

    @property
    def vibration_signal(self) -> str:
        """Name of the signal used for the diagnostics: ``ay1`` (6/8dof) or ``dte_acceleration`` (1dof)."""
        return "ay1" if "ay1" in self.signals_ else "dte_acceleration"

    def metadata(self) -> dict[str, Any]:
        """JSON-friendly metadata for the log writers (parameters, solver info, table hash)."""
        info = {k: v for k, v in self.info.items()}
        return {
            "model": self.params.model,
            "parameters": self.params.to_dict(),
            "solver": info,
            "table_hash": self.info.get("table_hash"),
        }

    def diagnostics(self, signal: str | None = None) -> dict[str, float]:
        """Condition indicators of a signal (default :attr:`vibration_signal`).

        See :func:`dynamics.diagnostics.indicators`; adds ``dte_mean``, ``dte_pp`` (m),
        ``mesh_frequency_hz`` and the signal name.
        """
        name = signal or self.vibration_signal
        p = self.params
        out = indicators(self[name], self["angle"], p.z_a)
        dte = self["dte"]
        out.update(
            dte_mean=float(np.mean(dte)),
            dte_pp=float(np.ptp(dte)),
            mesh_frequency_hz=p.mesh_frequency,
            signal=name,
        )
        return out

    def plot(self, names=("dte", "mesh_force", "mesh_stiffness"), ax=None):
        """Plot signals against time (matplotlib imported here); returns the figure."""
        return plot_signals(self, names, ax=ax)

    def plot_revolutions(self, signal: str | None = None, ax=None):
        """The signal against the angle of the cracked gear, one line per revolution."""
        return plot_revolutions(self, signal or self.vibration_signal, ax=ax)

    def plot_spectrum(self, signal: str | None = None, ax=None, fmax: float | None = None):
        """Amplitude spectrum with mesh harmonics and sidebands marked."""
        return plot_spectrum(self, signal or self.vibration_signal, ax=ax, fmax=fmax)

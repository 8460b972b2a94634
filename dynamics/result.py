"""Result of a simulation: uniform time histories with units (``docs/INTERFACES.md`` section 3)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dynamics.acquisition import SensorChain
from dynamics.dense import DenseRecord
from dynamics.diagnostics import time_synchronous_average
from dynamics.monitoring import ConditionReport, analyse, ideal_indicators
from dynamics.params import DynamicsParameters
from dynamics.plots import plot_revolutions, plot_signals
from dynamics.spectrum_plots import plot_spectrum

__all__ = ["SignalInfo", "SIGNAL_CATALOGUE", "signal_info", "SimulationResult"]


@dataclass(frozen=True)
class SignalInfo:
    """How a signal is shown: the view (one physical quantity in one unit) it belongs to.

    Attributes
    ----------
    group : str
        View title, the quantity plotted (e.g. ``"DTE"``, ``"Bearing accelerations"``); every signal of a
        group has the same ``unit``.
    unit : str
        Unit string of the signal (``docs/model/dynamics.md`` section 8).
    label : str
        Legend label, e.g. ``"ay1 (pinion bearing, LOA)"``.
    section : str
        Tab that holds the view (``"Mesh"``, ``"Vibration"``, ``"Rotation"``, ``"Other"``).
    """

    group: str
    unit: str
    label: str
    section: str = "Other"


#: Declared signals of the models (``docs/model/dynamics.md`` section 8): name -> (section, group,
#: unit, label). A group holds one quantity in one unit; the DTE is alone in its view.
SIGNAL_CATALOGUE: dict[str, tuple[str, str, str, str]] = {
    "dte": ("Mesh", "DTE", "m", "dte (dynamic transmission error)"),
    "mesh_stiffness": ("Mesh", "Mesh stiffness", "N/m", "mesh_stiffness"),
    "mesh_force": ("Mesh", "Mesh force", "N", "mesh_force"),
    "mesh_deflection": ("Mesh", "Mesh deflection", "m", "mesh_deflection"),
    "contact": ("Mesh", "Contact (1 = in contact)", "1", "contact"),
    "dte_acceleration": ("Vibration", "DTE acceleration", "m/s^2", "dte_acceleration"),
    "ax1": ("Vibration", "Bearing accelerations", "m/s^2", "ax1 (pinion, x)"),
    "ay1": ("Vibration", "Bearing accelerations", "m/s^2", "ay1 (pinion, LOA)"),
    "ax2": ("Vibration", "Bearing accelerations", "m/s^2", "ax2 (wheel, x)"),
    "ay2": ("Vibration", "Bearing accelerations", "m/s^2", "ay2 (wheel, LOA)"),
    "dte_velocity": ("Vibration", "DTE velocity", "m/s", "dte_velocity"),
    "x1": ("Vibration", "Bearing displacements", "m", "x1 (pinion, x)"),
    "y1": ("Vibration", "Bearing displacements", "m", "y1 (pinion, LOA)"),
    "x2": ("Vibration", "Bearing displacements", "m", "x2 (wheel, x)"),
    "y2": ("Vibration", "Bearing displacements", "m", "y2 (wheel, LOA)"),
    "speed1": ("Rotation", "Gear speeds", "rad/s", "speed1 (pinion)"),
    "speed2": ("Rotation", "Gear speeds", "rad/s", "speed2 (wheel)"),
    "speed_motor": ("Rotation", "Motor and load speeds", "rad/s", "speed_motor"),
    "speed_load": ("Rotation", "Motor and load speeds", "rad/s", "speed_load"),
    "shaft_torque1": ("Rotation", "Shaft torques", "N.m", "shaft_torque1 (motor side)"),
    "shaft_torque2": ("Rotation", "Shaft torques", "N.m", "shaft_torque2 (load side)"),
    "angle": ("Rotation", "Angle of the angle gear (mod 2 pi)", "rad", "angle"),
}

#: Quantity named after a unit, for the view of signals the catalogue does not declare.
_UNIT_QUANTITY = {
    "m": "Displacement",
    "m/s": "Velocity",
    "m/s^2": "Acceleration",
    "N": "Force",
    "N/m": "Stiffness",
    "N.m": "Torque",
    "rad": "Angle",
    "rad/s": "Angular speed",
    "s": "Time",
    "1": "Dimensionless",
}


def signal_info(units: Mapping[str, str]) -> dict[str, SignalInfo]:
    """View of each signal: the declared one (:data:`SIGNAL_CATALOGUE`) when its unit matches, else by unit.

    A signal the catalogue does not know (or logged in another unit than declared) goes to the view
    ``"<quantity of its unit> (other)"`` of the ``"Other"`` tab, so a view never mixes units.

    Parameters
    ----------
    units : dict[str, str]
        Signal name -> unit string.

    Returns
    -------
    dict[str, SignalInfo]
        Same keys and order as ``units``.
    """
    out: dict[str, SignalInfo] = {}
    for name, unit in units.items():
        entry = SIGNAL_CATALOGUE.get(name)
        if entry is not None and entry[2] == unit:
            section, group, _, label = entry
            out[name] = SignalInfo(group, unit, label, section)
        else:
            quantity = _UNIT_QUANTITY.get(unit, f"Signals in {unit or 'no unit'}")
            out[name] = SignalInfo(f"{quantity} (other)", unit, name, "Other")
    return out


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
    dense : DenseRecord or None
        Channels between the solver's step ends (:mod:`dynamics.dense`), on the time axis of ``t``.
    """

    t: np.ndarray
    signals_: dict[str, tuple[str, np.ndarray]]
    states: np.ndarray
    state_names: tuple[str, ...]
    params: DynamicsParameters
    info: dict[str, Any] = field(default_factory=dict)
    #: dense output of the run (``simulate(dense_signals=...)``), or None
    dense: DenseRecord | None = None
    #: the measurement chain the run was recorded for (``simulate(sensor=...)``), or None
    sensor: SensorChain | None = None
    #: the reports of :meth:`report` by (chain, key), each measured once
    _reports: dict[tuple[SensorChain, str], ConditionReport] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def report(self, chain: SensorChain | None = None, key: str = "record") -> ConditionReport:
        """:func:`dynamics.monitoring.analyse` of the run (default chain: the run's own, else the
        default :class:`SensorChain`), computed once per ``(chain, key)``: the summary, the log views
        and :meth:`diagnostics` of one run read the same measured record."""
        chain = chain or self.sensor or SensorChain()
        k = (chain, key)
        if k not in self._reports:
            self._reports[k] = analyse(self, chain, key=key)
        return self._reports[k]

    def signals(self) -> dict[str, tuple[str, np.ndarray]]:
        """``{name: (unit, array)}`` of every recorded signal (what the MCAP/rerun writers take)."""
        return dict(self.signals_)

    def signal_groups(self) -> dict[str, SignalInfo]:
        """View of every signal (``name -> SignalInfo``), what the log writers take as ``groups=``."""
        return signal_info({k: u for k, (u, _) in self.signals_.items()})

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

    def diagnostics(self, signal: str | None = None, *, key: str = "record") -> dict[str, Any]:
        """Condition indicators of the run (names: :data:`dynamics.indicators.INDICATORS`).

        With a measurement chain (``simulate(sensor=...)``, the default) the indicators are those of
        the *measured* signal (:func:`dynamics.monitoring.analyse`, background seeded by ``key``),
        and ``"ideal"`` holds those of the noiseless point-sampled signal; without one (or for another
        ``signal``) they are the ideal ones, with FM4/NA4/NB4 None (undefined without a background).
        Adds ``mesh_frequency_hz``, ``revolutions``, ``signal``, ``measured`` (bool).
        """
        p = self.params
        name = signal or (self.sensor.signal_for(p.model) if self.sensor else self.vibration_signal)
        if self.sensor is not None and self.dense is not None and name in self.dense.units:
            rep = self.report(self.sensor.with_(signal=name) if signal else self.sensor, key=key)
            out: dict[str, Any] = dict(rep.indicators)
            out.update(ideal=rep.ideal, revolutions=rep.revolutions.count, measured=True)
        else:
            out = dict(ideal_indicators(self, name))
            out.update(revolutions=_revolutions(self), measured=False)
        out.update(mesh_frequency_hz=p.mesh_frequency, signal=name)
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


def _revolutions(result: SimulationResult) -> int:
    x = result["angle"]
    return 0 if x.size < 2 else int(time_synchronous_average(np.zeros(x.size), x)[1])

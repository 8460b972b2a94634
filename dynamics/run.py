"""How a simulation runs and what it records: the integrator's settings (one type, built from the
SI values of the ``[dynamics]`` keys; defaults from the key declaration, ``itvms.config.KEYS``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from itvms.config import KEYS
from itvms.errors import ConfigError

__all__ = ["RunSettings"]


def _default(name: str) -> Any:
    k = KEYS[f"dynamics.{name}"]
    return k.to_si(k.default)


@dataclass(frozen=True)
class RunSettings:
    """Integration and record settings, SI (the ``[dynamics]`` keys of the same SI names).

    Attributes
    ----------
    method : str
        ``solve_ivp`` method (``dynamics.method``).
    engine : {"auto", "dop853", "solve_ivp"}
        Integration engine (``dynamics.engine``).
    rtol, atol : float
        Solver tolerances (``atol`` SI, all states).
    duration_s : float
        Recorded duration after the warm-up, s.
    rate_hz : float
        Output sampling rate, Hz.
    warmup_revs : float
        Revolutions of the angle gear integrated before the record.
    shooting : bool
        Newton shooting for the periodic steady state.
    ramp_end_rad_s : float
        Pinion speed at the end of a run-up, rad/s (0 = constant speed; ``dynamics.ramp_end_rpm``).
    max_nfev : int
        Budget of right-hand-side evaluations of one simulation (``dynamics.max_nfev``).
    """

    method: str = _default("method")
    engine: str = _default("engine")
    rtol: float = _default("rtol")
    atol: float = _default("atol")
    duration_s: float = _default("duration_s")
    rate_hz: float = _default("rate_hz")
    warmup_revs: float = _default("warmup_revs")
    shooting: bool = _default("shooting")
    ramp_end_rad_s: float = _default("ramp_end_rpm")
    max_nfev: int = _default("max_nfev")

    @classmethod
    def of(cls, settings: Mapping[str, Any]) -> RunSettings:
        """The run settings from the SI values of the ``[dynamics]`` keys by SI name
        (``itvms.assembly.assemble(cfg).dynamics``)."""
        missing = [f.name for f in fields(cls) if f.name not in settings]
        if missing:
            raise ConfigError(
                f"dynamics settings lack {', '.join(missing)} (SI values of the [dynamics] keys)"
            )
        return cls(**{f.name: settings[f.name] for f in fields(cls)})

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`dynamics.integrate.simulate`."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["ramp_end_rad_s"] = self.ramp_end_rad_s or None
        return out

"""The condition-indicator registry: every indicator once, with its unit, definition and source.

``INDICATORS`` (name -> :class:`Indicator`) is the one list the summaries (``itvms simulate``,
``itvms run``), the sweep columns and the logs read; :func:`evaluate` computes any subset of it.
Definitions (``docs/model/dynamics.md`` section 9) after Lebold, McClintic, Campbell, Byington &
Maynard (2000), *Review of vibration analysis methods for gearbox diagnostics and prognostics*,
Proc. 54th Meeting of the Society for Machinery Failure Prevention Technology, pp. 623-634.

Domains: ``"record"`` (the measured time record), ``"tsa"`` (the time-synchronous average of the
angle gear, with ``z`` teeth), ``"dte"`` (the simulated dynamic transmission error, as two ideal
encoders would give it). ``needs_background``: the indicator is a kurtosis of what remains after
the regular meshing components are removed; on a noiseless simulated signal that remainder is the
integration residue, so the value is undefined there (:func:`evaluate` with ``noiseless=True``
returns None for it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from dynamics import diagnostics as dg
from itvms.docstrings import fill

__all__ = [
    "Indicator",
    "INDICATORS",
    "evaluate",
    "names",
    "record",
    "order_amplitudes",
    "order_columns",
    "UNDEFINED_NOISELESS",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "harmonics_sidebands": """\
harmonics : int
    Mesh harmonics.
sidebands : int
    Sidebands on each side.""",
}

#: reason recorded for a ``needs_background`` indicator of a noiseless signal
UNDEFINED_NOISELESS = (
    "undefined for a noiseless simulated signal: the remainder after the meshing components is the "
    "integration residue (use the measured value)"
)


@dataclass(frozen=True)
class Indicator:
    """One condition indicator.

    Attributes
    ----------
    name : str
    unit : str
        ``"signal"`` (the unit of the measured signal, m/s^2), ``"1"`` or ``"m"``.
    domain : {"record", "tsa", "dte"}
    definition : str
        The formula, in words.
    reference : str
        Published source.
    needs_background : bool
        Undefined on a noiseless signal (see the module docstring).
    func : callable
        ``func(x, tsa, z) -> float`` (``x``: record or DTE; ``tsa``: None for the record domain).
    """

    name: str
    unit: str
    domain: str
    definition: str
    reference: str
    needs_background: bool
    func: Callable[[np.ndarray, np.ndarray | None, int], float]


_LEBOLD = "Lebold et al. 2000"
_ZAKRAJSEK = "Zakrajsek, Townsend & Decker 1993, NASA TM-105950"


def _rec(f: Callable[[np.ndarray], float]):
    return lambda x, tsa, z: f(x)


def _tsa(f: Callable[[np.ndarray, int], float]):
    return lambda x, tsa, z: f(tsa, z)


def _difference_rms_ratio(tsa: np.ndarray, z: int) -> float:
    s = dg.rms(tsa)
    return 0.0 if s == 0.0 else dg.rms(dg.difference_signal(tsa, z)) / s


_ENTRIES = (
    Indicator("rms", "signal", "record", "sqrt(mean((x - mean x)^2))", _LEBOLD, False, _rec(dg.rms)),
    Indicator("peak_to_peak", "signal", "record", "max x - min x", _LEBOLD, False, _rec(dg.peak_to_peak)),
    Indicator(
        "kurtosis",
        "1",
        "record",
        "N sum (x - mean)^4 / (sum (x - mean)^2)^2 (3 for a Gaussian)",
        _LEBOLD,
        False,
        _rec(dg.kurtosis),
    ),
    Indicator("crest_factor", "1", "record", "max |x - mean| / RMS", _LEBOLD, False, _rec(dg.crest_factor)),
    Indicator(
        "fm0",
        "1",
        "tsa",
        "PP(TSA) / sum_n A(n z): peak-to-peak over the sum of the mesh-order amplitudes",
        f"Stewart 1977; {_LEBOLD}",
        False,
        _tsa(dg.fm0),
    ),
    Indicator(
        "fm4",
        "1",
        "tsa",
        "kurtosis of the difference signal d (TSA without shaft order 1, mesh orders n z and n z +- 1)",
        f"Stewart 1977; {_LEBOLD}",
        True,
        _tsa(dg.fm4),
    ),
    Indicator(
        "na4",
        "1",
        "tsa",
        "N sum (r - mean r)^4 / var(r)^2 of the residual r (TSA without shaft order 1 and mesh orders n z), "
        "one record (M = 1)",
        f"{_ZAKRAJSEK}; {_LEBOLD}",
        True,
        _tsa(dg.na4),
    ),
    Indicator(
        "nb4",
        "1",
        "tsa",
        "kurtosis of the envelope of the TSA band-passed about the mesh order z (orders z/2 < k < 3z/2, "
        "mesh order kept), one record",
        f"Zakrajsek et al. 1994; {_LEBOLD}",
        True,
        _tsa(dg.nb4),
    ),
    Indicator(
        "er",
        "1",
        "tsa",
        "energy ratio RMS(d) / RMS(regular meshing components: mesh orders n z and n z +- 1)",
        f"Swansson 1980; {_LEBOLD}",
        False,
        _tsa(dg.energy_ratio),
    ),
    Indicator(
        "difference_rms_ratio",
        "1",
        "tsa",
        "RMS(d) / RMS(TSA): the share of the average that is not regular meshing (the integration "
        "residue, ~1e-7, for a noiseless healthy pair)",
        "this package (diagnostic of the difference signal)",
        False,
        _tsa(_difference_rms_ratio),
    ),
    Indicator(
        "dte_pp",
        "m",
        "dte",
        "peak-to-peak dynamic transmission error (simulated, as two ideal encoders give it)",
        "Kahraman & Singh 1990",
        False,
        _rec(dg.peak_to_peak),
    ),
    Indicator(
        "dte_mean",
        "m",
        "dte",
        "mean dynamic transmission error (simulated)",
        "Kahraman & Singh 1990",
        False,
        _rec(lambda x: float(np.mean(x))),
    ),
)

#: name -> Indicator, in report order
INDICATORS: Mapping[str, Indicator] = {e.name: e for e in _ENTRIES}


def names(domains: Iterable[str] = ("record", "tsa", "dte")) -> tuple[str, ...]:
    """Indicator names of the given domains, in registry order.

    Parameters
    ----------
    domains : iterable of str
        Of ``"record"``, ``"tsa"``, ``"dte"``.

    Returns
    -------
    names : tuple of str
        The names.
    """
    d = set(domains)
    return tuple(k for k, e in INDICATORS.items() if e.domain in d)


def evaluate(
    x: np.ndarray,
    tsa: np.ndarray | None,
    z: int,
    *,
    dte: np.ndarray | None = None,
    noiseless: bool = False,
    which: Iterable[str] | None = None,
) -> dict[str, float | None]:
    """The indicators ``which`` (default all) of a record ``x``, its TSA and the DTE.

    ``tsa`` None or empty (less than one revolution): the TSA indicators are None; ``dte`` None: the
    DTE indicators are None; ``noiseless``: the ``needs_background`` indicators are None.
    Non-finite results are returned as None.

    Parameters
    ----------
    x : numpy.ndarray
        The record (signal unit).
    tsa : numpy.ndarray or None
        Its time-synchronous average.
    z : int
        Teeth of the cracked gear.
    dte : numpy.ndarray, optional
        Dynamic transmission error, m.
    noiseless : bool
        The record has no background.
    which : iterable of str, optional
        Indicators to compute (default all).

    Returns
    -------
    evaluate : dict
        ``{name: value or None}`` in each indicator's unit.
    """
    out: dict[str, float | None] = {}
    have_tsa = tsa is not None and np.size(tsa) >= 2
    for name in which if which is not None else INDICATORS:
        e = INDICATORS[name]
        v: float | None
        if e.domain == "tsa" and not have_tsa:
            v = None
        elif e.domain == "dte":
            v = None if dte is None else float(e.func(np.asarray(dte), None, z))
        elif noiseless and e.needs_background:
            v = None
        else:
            v = float(e.func(np.asarray(x), tsa, z))
        out[name] = v if v is None or math.isfinite(v) else None
    return out


def record(
    values: Mapping[str, float | None], signal: str, unit: str, *, noiseless: bool = False
) -> dict[str, dict[str, object]]:
    """``{name: {"value", "unit", "signal"}}`` of computed indicators (JSON-ready; the DTE ones name
    ``dte``); with ``noiseless`` the ``needs_background`` entries carry ``"undefined"`` (the reason).

    Parameters
    ----------
    values : mapping
        ``{name: value}`` of :func:`evaluate`.
    signal : str
        Name of the signal.
    unit : str
        Its unit.
    noiseless : bool
        Mark the ``needs_background`` indicators undefined.

    Returns
    -------
    record : dict
        ``{name: {"value", "unit", "signal"}}``.
    """
    out: dict[str, dict[str, object]] = {}
    for name, v in values.items():
        e = INDICATORS[name]
        u = unit if e.unit == "signal" else e.unit
        entry: dict[str, object] = {"value": v, "unit": u, "signal": "dte" if e.domain == "dte" else signal}
        if noiseless and e.needs_background:
            entry["undefined"] = UNDEFINED_NOISELESS
        out[name] = entry
    return out


@fill(_DOC)
def order_columns(harmonics: int, sidebands: int) -> list[str]:
    """Names of the TSA order amplitudes: ``mesh_h{n}_amp`` and ``sb_h{n}_{m|p}{j}_amp``.

    Parameters
    ----------
    %(harmonics_sidebands)s

    Returns
    -------
    order_columns : list of str
        The column names.
    """
    cols = []
    for n in range(1, harmonics + 1):
        cols.append(f"mesh_h{n}_amp")
        for j in range(1, sidebands + 1):
            cols += [f"sb_h{n}_m{j}_amp", f"sb_h{n}_p{j}_amp"]
    return cols


@fill(_DOC)
def order_amplitudes(
    tsa: np.ndarray | None, z: int, harmonics: int, sidebands: int
) -> dict[str, float | None]:
    """Amplitudes of the mesh orders ``n z`` and their sidebands ``n z -+ j`` in the TSA spectrum
    (``2 |X_k| / n``, signal unit); None without a TSA or beyond its orders.

    Parameters
    ----------
    tsa : numpy.ndarray or None
        Time-synchronous average (signal unit).
    z : int
        Teeth of the cracked gear.
    %(harmonics_sidebands)s

    Returns
    -------
    order_amplitudes : dict
        ``{column: amplitude or None}`` (signal unit).
    """
    amp = None if tsa is None or np.size(tsa) < 2 else 2.0 * np.abs(np.fft.rfft(tsa)) / np.size(tsa)

    def a(order: int) -> float | None:
        return None if amp is None or not 0 < order < amp.size else float(amp[order])

    out: dict[str, float | None] = {}
    for n in range(1, harmonics + 1):
        k = n * z
        out[f"mesh_h{n}_amp"] = a(k)
        for j in range(1, sidebands + 1):
            out[f"sb_h{n}_m{j}_amp"] = a(k - j)
            out[f"sb_h{n}_p{j}_amp"] = a(k + j)
    return out

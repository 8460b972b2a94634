"""One validation check (a row of ``validation.md``) and the group of checks it belongs to."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Check", "Group", "relative_check", "bound_check", "sign_check", "skipped_check"]


@dataclass(frozen=True)
class Check:
    """A quantity of the model compared with an outside source.

    Attributes
    ----------
    quantity : str
        What is compared (with the case).
    source : str
        Published source with its equation or clause, or the closed form.
    ours : float or str
        Value from this code.
    reference : float or str
        Value of the source (a number, or the expected sign / bound of a directional finding).
    deviation : float or None
        ours/reference − 1 for a relative check, the measured value for a bound; None if not numeric.
    tolerance : str
        The acceptance band, e.g. "±15 %", "< 1e-6", "< 0 (decrease)".
    why : str
        Why the band is what it is (where it comes from).
    passed : bool
        Within the band (True also for a skipped check: a skip is not a failure).
    unit : str
        Unit of ``ours`` and ``reference`` ("" = dimensionless).
    group : str
        Key of the group (section of validation.md).
    skipped : bool
        Not run (``why`` gives the reason).
    """

    quantity: str
    source: str
    ours: float | str
    reference: float | str
    deviation: float | None
    tolerance: str
    why: str
    passed: bool
    unit: str = ""
    group: str = ""
    skipped: bool = False

    @property
    def status(self) -> str:
        """ "pass", "fail" or "skip"."""
        return "skip" if self.skipped else ("pass" if self.passed else "fail")

    def to_json(self) -> dict[str, Any]:
        """The ``--json`` record: quantity, source, ours, reference, deviation, tolerance, pass (+ why, unit, …)."""

        def num(v):
            if isinstance(v, float) and not math.isfinite(v):
                return str(v)
            return v

        return {
            "quantity": self.quantity,
            "source": self.source,
            "ours": num(self.ours),
            "reference": num(self.reference),
            "deviation": num(self.deviation),
            "tolerance": self.tolerance,
            "pass": bool(self.passed),
            "status": self.status,
            "why": self.why,
            "unit": self.unit,
            "group": self.group,
        }


@dataclass(frozen=True)
class Group:
    """A section of the report: its checks, figure data and notes.

    ``data`` holds arrays for the figures; ``notes`` is markdown printed under the group's table.
    """

    key: str
    title: str
    checks: tuple[Check, ...]
    data: dict[str, Any] = field(default_factory=dict)
    notes: str = ""


def relative_check(
    quantity: str,
    source: str,
    ours: float,
    reference: float,
    rel_tol: float,
    why: str,
    *,
    unit: str = "",
    group: str = "",
) -> Check:
    """|ours/reference − 1| ≤ rel_tol."""
    dev = float(ours) / float(reference) - 1.0
    tol = f"±{rel_tol * 100:.3g} %" if rel_tol >= 1e-4 else f"±{rel_tol:.1e} (relative)"
    return Check(
        quantity, source, float(ours), float(reference), dev, tol, why, bool(abs(dev) <= rel_tol), unit, group
    )


def bound_check(
    quantity: str,
    source: str,
    ours: float,
    reference: float | str,
    value: float,
    lo: float | None,
    hi: float | None,
    why: str,
    *,
    unit: str = "",
    group: str = "",
    fmt: str = "{:.3g}",
    percent: bool = False,
) -> Check:
    """lo ≤ value ≤ hi (``value`` is the reported deviation, e.g. a relative error or a ratio − 1)."""
    ok = (lo is None or value >= lo) and (hi is None or value <= hi) and math.isfinite(value)

    def f(x):
        return (fmt.format(100 * x) + " %") if percent else fmt.format(x)

    if lo is None:
        tol = f"≤ {f(hi)}"
    elif hi is None:
        tol = f"≥ {f(lo)}"
    else:
        tol = f"[{f(lo)}, {f(hi)}]"
    return Check(quantity, source, ours, reference, float(value), tol, why, bool(ok), unit, group)


def sign_check(
    quantity: str, source: str, measured: float, expected: int, why: str, *, unit: str = "%", group: str = ""
) -> Check:
    """A directional finding: ``measured`` must have the sign ``expected`` (+1 increase, −1 decrease)."""
    word = "increase (> 0)" if expected > 0 else "decrease (< 0)"
    ok = measured * expected > 0.0
    return Check(
        quantity,
        source,
        float(measured),
        word,
        float(measured),
        f"sign {'+' if expected > 0 else '−'}",
        why,
        bool(ok),
        unit,
        group,
    )


def skipped_check(quantity: str, source: str, reason: str, *, group: str = "") -> Check:
    """A check that could not run here (no C compiler, --quick …)."""
    return Check(quantity, source, "—", "—", None, "—", reason, True, "", group, skipped=True)

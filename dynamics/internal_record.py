"""The internal record of the measurement chain: the dense channel on the oversampled grid, read block by block.

The chain (:mod:`dynamics.acquisition`, docs/model/dynamics.md section 13) samples the solver's dense
output on ``t0 + i / f_int`` in blocks so that the memory of a long record stays bounded; before the
recorded span the channel is continued by odd reflection about its first value (warned).
"""

from __future__ import annotations

import numpy as np

from itvms.errors import ConfigError

__all__ = ["InternalRecord"]


class InternalRecord:
    """The dense channel on the internal grid ``t0 + i / fs_int``, ``i < n``, read block by block;
    before the recorded span the channel is continued by odd reflection about its first value
    (warned)."""

    def __init__(self, dense, name: str, t0: float, n: int, fs_int: float) -> None:
        self.dense, self.name, self.t0, self.n, self.fs_int = dense, name, t0, n, fs_int
        lo, hi = dense.span
        self.lo = lo
        self.warnings: list[str] = []
        t_first, t_last = t0 + 0.0 / fs_int, t0 + (n - 1) / fs_int
        if t_last > hi + 1e-12:
            raise ConfigError(
                f"the dense record ends at {hi:.6g} s, before the chain's post-roll to {t_last:.6g} s "
                "(simulate with the chain's simulate_options)"
            )
        self.reflect = not t_first >= lo - 1e-12
        if self.reflect:
            if 2.0 * lo - t_first > hi:
                raise ConfigError("the dense record is too short for the chain's pre-roll")
            self.u0 = float(dense.sample(np.array([lo]), name)[0])
            self.warnings.append(
                f"measurement: the warm-up ({-lo:.3g} s before the record) is shorter than the chain's "
                f"pre-roll ({-t0:.3g} s); the displacement is continued backwards by odd reflection"
            )

    def block(self, i0: int, i1: int) -> np.ndarray:
        """Samples ``i0 <= i < i1`` of the internal grid.

        Parameters
        ----------
        i0, i1 : int
            First and one-past-last sample index.

        Returns
        -------
        numpy.ndarray
            The channel's values (its SI unit, e.g. m).
        """
        t = self.t0 + np.arange(i0, i1) / self.fs_int
        if not self.reflect:
            return self.dense.sample(t, self.name)
        inside = t >= self.lo
        u = np.empty(t.size)
        u[inside] = self.dense.sample(t[inside], self.name)
        if not inside.all():
            u[~inside] = 2.0 * self.u0 - self.dense.sample(2.0 * self.lo - t[~inside], self.name)
        return u

"""docs/model.md §4 figures of merit over sampled signals (numpy), shared by the study and the FMPy tests.

They mirror the Rust `wingrock::metrics` but are written independently, so the FMPy suite
checks the FMUs without trusting the Rust code; sums run in sample order, as the Rust ones do, so
that the two sweeps print the same digits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

POSITION_TOL = 0.01  # rad, on e1
VELOCITY_TOL = 0.05  # rad/s, on e2
WINDOW = (10.0, 20.0)  # s, for RMS e1


def settling_time(t: ArrayLike, e: ArrayLike, tol: float) -> float:
    """Earliest sample time t_k with |e(t_j)| <= tol for all j >= k (inf if the last sample is out)."""
    times = np.asarray(t, dtype=float)
    outside = np.flatnonzero(~(np.abs(np.asarray(e)) <= tol))  # NaN counts as outside
    if outside.size == 0:
        return float(times[0])
    if outside[-1] == len(times) - 1:
        return float("inf")
    return float(times[outside[-1] + 1])


def window(t: ArrayLike, t0: float = WINDOW[0], t1: float = WINDOW[1]) -> NDArray[np.bool_]:
    """Mask of the samples with t in [t0, t1], the ends widened by 1e-9 relative (tolerant to the
    master's clock rounding)."""
    times = np.asarray(t, dtype=float)
    lo, hi = t0 - 1e-9 * max(abs(t0), 1.0), t1 + 1e-9 * max(abs(t1), 1.0)
    mask: NDArray[np.bool_] = (times >= lo) & (times <= hi)
    return mask


def ordered_sum(x: ArrayLike) -> float:
    """x[0] + x[1] + ... in this order (numpy's sum pairs the terms, which rounds differently)."""
    values = np.asarray(x, dtype=float)
    return float(np.add.accumulate(values)[-1]) if values.size else 0.0


def rms(t: ArrayLike, e: ArrayLike, t0: float = WINDOW[0], t1: float = WINDOW[1]) -> float:
    """Root mean square of e over t in [t0, t1] (NaN if no sample lies there)."""
    inside = np.asarray(e, dtype=float)[window(t, t0, t1)]
    return float(np.sqrt(ordered_sum(inside * inside) / inside.size)) if inside.size else float("nan")


def chattering_index(u: ArrayLike) -> float:
    """Σ|u(k+1) − u(k)| over the samples given."""
    return ordered_sum(np.abs(np.diff(np.asarray(u, dtype=float))))

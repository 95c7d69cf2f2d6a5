"""Paired differences of two controllers: the numbers, without a verdict.

Two controllers are compared on *pairs* that share their randomness: the same
odometry-noise seed in an experiment's ensemble, or the same set of gain draws in a
repeated MCE (:mod:`wmrcore.seeds`).  For each pair ``i`` the difference
``d_i = a_i − b_i`` is the controllers' alone; :func:`compare` reports its mean, the
Student-t interval of that mean over the pairs (:func:`mean_interval`), the relative
difference, the difference of RMS position error and the fraction of pairs in which ``a``
is lower.  A cost CΦ (eq. 23) over ``t_f`` seconds is ``½ t_f · RMS²``, so a cost is turned
into an RMS error ``sqrt(2 CΦ / t_f)`` for the RMS difference.

What a difference *means* — equal, lower, higher, undecided — is the interval rule's
reading (:class:`wmrcore.outcome.IntervalRule`, which calls :func:`compare`); nothing
here words a finding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy import stats

from .validation import check_open_unit, check_positive

__all__ = ["PairedDifference", "compare", "mean_interval", "mean"]


@dataclass(frozen=True)
class PairedDifference:
    """The numbers of one paired comparison of ``a`` against ``b``.

    Attributes
    ----------
    a, b : str
        The two controllers (or labels).
    n_pairs : int
    mean_a, mean_b : float
        Means over the pairs.
    diff : float
        Mean paired difference ``mean(a_i − b_i)``.
    ci : (float, float) or None
        Its Student-t interval at ``level`` (None with a single pair).
    rel : float
        ``diff / mean_b``.
    rms_diff : float
        Mean paired difference of RMS position error [m] (``a − b``).
    frac_a_lower : float
        Fraction of pairs with ``a_i < b_i``.
    duration : float or None
        Integration time of the costs [s]; None when the values are RMS errors.
    level : float
        Level of ``ci``.
    """

    a: str
    b: str
    n_pairs: int
    mean_a: float
    mean_b: float
    diff: float
    ci: tuple[float, float] | None
    rel: float
    rms_diff: float
    frac_a_lower: float
    duration: float | None
    level: float


def mean(x: ArrayLike) -> float:
    """The mean of ``x`` as a float."""
    return float(np.mean(np.asarray(x, dtype=float)))


def mean_interval(x: ArrayLike, level: float) -> tuple[float, tuple[float, float] | None]:
    """The mean of ``x`` and its Student-t interval at ``level`` (None for one value)."""
    v = np.asarray(x, dtype=float).ravel()
    m = float(np.mean(v))
    if v.size < 2:
        return m, None
    half = float(stats.t.ppf(0.5 + level / 2, v.size - 1) * v.std(ddof=1) / math.sqrt(v.size))
    return m, (m - half, m + half)


def _rms(values: np.ndarray, scale: str, duration: float | None) -> np.ndarray:
    if scale == "rms":
        return values
    return np.sqrt(2.0 * np.maximum(values, 0.0) / duration)


def compare(a_values: ArrayLike, b_values: ArrayLike, *, a: str = "a", b: str = "b",
            scale: str = "cost", duration: float | None = None, level: float = 0.95
            ) -> PairedDifference:
    """The paired difference of ``a`` and ``b``, pair by pair.

    Parameters
    ----------
    a_values, b_values : array_like, shape (n,)
        Paired values (pair ``i`` shares its noise seed or gain draws).
    a, b : str
        Labels.
    scale : {"cost", "rms"}
        ``"cost"``: the values are costs CΦ (eq. 23) over ``duration`` seconds;
        ``"rms"``: the values are RMS errors [m] already.
    duration : float
        Integration time of the cost [s] (needed for ``scale="cost"``).
    level : float
        Level of the interval, in (0, 1).

    Raises
    ------
    ValueError
        On unequal lengths, no pairs, non-finite values, an unknown scale, a missing
        duration or a level outside (0, 1).
    """
    x = np.asarray(a_values, dtype=float).ravel()
    y = np.asarray(b_values, dtype=float).ravel()
    if x.size == 0 or x.size != y.size:
        raise ValueError(f"a_values and b_values must be paired (equal length >= 1), got "
                         f"{x.size} and {y.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("a_values and b_values must be finite")
    if scale not in ("cost", "rms"):
        raise ValueError(f"scale must be 'cost' or 'rms', got {scale!r}")
    if scale == "cost":
        duration = check_positive("duration", duration)
    check_open_unit("level", level)
    d = x - y
    n = int(d.size)
    mean_a, mean_b, diff = float(x.mean()), float(y.mean()), float(d.mean())
    if n >= 2:
        sd = float(d.std(ddof=1))
        half = float(stats.t.ppf(0.5 + level / 2.0, n - 1)) * sd / math.sqrt(n)
        ci: tuple[float, float] | None = (diff - half, diff + half)
    else:
        ci = None
    rel = diff / mean_b if mean_b != 0 else (0.0 if diff == 0 else math.copysign(math.inf,
                                                                                   diff))
    rms_diff = float(np.mean(_rms(x, scale, duration) - _rms(y, scale, duration)))
    frac = float(np.mean(d < 0))
    return PairedDifference(a, b, n, mean_a, mean_b, diff, ci, float(rel), rms_diff, frac,
                            float(duration) if scale == "cost" else None, float(level))

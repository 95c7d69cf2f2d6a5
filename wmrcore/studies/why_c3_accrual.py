"""Where a paired cost difference accrues, and when a controller hits a firmware limit.

Two pieces of the explanation study "Why C3 does not win" (:mod:`wmrcore.studies.why_c3`),
both plain functions of recorded histories:

* :func:`integrand` and :func:`cumulative_difference` — the cost CΦ of eq. 23 is
  ``∫ g dt`` with ``g = ½(e_x² + e_y²)``; the cumulative paired difference
  ``D(t) = ∫₀ᵗ (g_a − g_b) dt`` (trapezoid rule on the samples, as the cost) ends at the
  pair's cost difference; :func:`accrual` gives its mean over the members with the
  interval at every sample and :func:`split` the parts before and after a settling time;
* :func:`binding` and :func:`limit_intervals` — the cycles in which a command sits at a
  velocity limit or the firmware's acceleration ramp
  (:func:`wmrcore.plants.mobilesim.ramp`) cannot follow it, merged into time intervals.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..paired import mean_interval
from ..plants.mobilesim import ramp, saturate
from ..validation import check_open_unit, check_positive

__all__ = ["integrand", "cumulative_difference", "accrual", "split", "parts", "binding",
           "limit_intervals", "LIMIT_KINDS"]

#: The kinds of limit :func:`binding` reports.
LIMIT_KINDS: tuple[str, ...] = ("speed", "rotation", "acceleration")


def integrand(ref_x: ArrayLike, ref_y: ArrayLike, pose: ArrayLike) -> NDArray[np.float64]:
    """``g = ½(e_x² + e_y²)`` of eq. 23 at every sample, ``e = reference − position``.

    Parameters
    ----------
    ref_x, ref_y : array_like, shape (K+1,)
        The reference's position [m].
    pose : array_like, shape (K+1, N, 3)
        The scored pose (here: the believed one) [m, m, rad].

    Returns
    -------
    numpy.ndarray, shape (K+1, N)
        [m²]; its trapezoid integral over the samples is the cost CΦ of each trial.
    """
    p = np.asarray(pose, dtype=float)
    if p.ndim != 3 or p.shape[2] < 2:
        raise ValueError(f"pose must have shape (K+1, N, 3), got {p.shape}")
    ex = np.asarray(ref_x, dtype=float)[:, None] - p[..., 0]
    ey = np.asarray(ref_y, dtype=float)[:, None] - p[..., 1]
    return 0.5 * (ex * ex + ey * ey)


def cumulative_difference(ga: ArrayLike, gb: ArrayLike, T: float) -> NDArray[np.float64]:
    """``D(t_k) = Σ_{j<k} T/2 ((g_a − g_b)_j + (g_a − g_b)_{j+1})``, ``D(0) = 0``.

    The trapezoid rule on the samples, the cost's own quadrature (:mod:`wmrcore.cost`), so
    ``D(t_f)`` is the cost difference ``CΦ_a − CΦ_b`` of each pair (to rounding).

    Parameters
    ----------
    ga, gb : array_like, shape (K+1, N)
        The integrands of the two controllers, pair ``i`` in column ``i``.
    T : float
        Sample time [s].

    Returns
    -------
    numpy.ndarray, shape (K+1, N)
        [m² s].
    """
    a = np.asarray(ga, dtype=float)
    b = np.asarray(gb, dtype=float)
    if a.shape != b.shape or a.ndim != 2 or a.shape[0] < 2:
        raise ValueError(f"ga and gb must have the same shape (K+1 >= 2, N), got {a.shape} "
                         f"and {b.shape}")
    T = check_positive("T", T)
    d = a - b
    out = np.zeros_like(d)
    out[1:] = np.cumsum(0.5 * T * (d[:-1] + d[1:]), axis=0)
    return out


def accrual(t: ArrayLike, D: ArrayLike, level: float) -> dict[str, list[float]]:
    """The mean of ``D`` over the pairs at every sample and its Student-t interval.

    Parameters
    ----------
    t : array_like, shape (K+1,)
    D : array_like, shape (K+1, N)
        :func:`cumulative_difference`.
    level : float
        Level of the interval, in (0, 1).

    Returns
    -------
    dict
        ``t``, ``mean``, ``lo``, ``hi`` (lists of K+1 floats; ``lo = hi = mean`` for a
        single pair).
    """
    level = check_open_unit("level", level)
    tt = np.asarray(t, dtype=float)
    DD = np.asarray(D, dtype=float)
    if DD.ndim != 2 or DD.shape[0] != tt.size:
        raise ValueError(f"D must have shape ({tt.size}, N), got {DD.shape}")
    mean, lo, hi = [], [], []
    for row in DD:
        m, ci = mean_interval(row, level)
        mean.append(m)
        lo.append(m if ci is None else ci[0])
        hi.append(m if ci is None else ci[1])
    return {"t": tt.tolist(), "mean": mean, "lo": lo, "hi": hi}


def split(t: ArrayLike, D: ArrayLike, t_s: float, level: float) -> dict[str, Any]:
    """The cumulative difference before and after ``t_s`` (linear between samples).

    Returns
    -------
    dict
        ``total``, ``before``, ``after``: each ``{"mean", "ci"}`` over the pairs
        (``ci`` None for one pair), with ``before + after = total`` pair by pair;
        ``share_before``, ``share_after``: the parts' means over the total's mean (None
        when the total's mean is 0); ``t_s``.
    """
    tt = np.asarray(t, dtype=float)
    DD = np.asarray(D, dtype=float)
    if not tt[0] <= t_s <= tt[-1]:
        raise ValueError(f"t_s must lie in [{tt[0]}, {tt[-1]}] s, got {t_s}")
    before = np.array([np.interp(t_s, tt, col) for col in DD.T])
    return parts(before, DD[-1], t_s, level)


def parts(before: ArrayLike, total: ArrayLike, t_s: float, level: float) -> dict[str, Any]:
    """:func:`split`'s summary from the pairs' parts before ``t_s`` and their totals
    (``after = total − before``; several runs' parts added pair by pair first, e.g. the
    three circles)."""
    level = check_open_unit("level", level)
    b = np.asarray(before, dtype=float)
    tot = np.asarray(total, dtype=float)
    out: dict[str, Any] = {}
    for name, v in (("total", tot), ("before", b), ("after", tot - b)):
        m, ci = mean_interval(v, level)
        out[name] = {"mean": m, "ci": None if ci is None else list(ci)}
    m_tot = out["total"]["mean"]
    return {**out, "t_s": float(t_s),
            "share_before": None if m_tot == 0 else out["before"]["mean"] / m_tot,
            "share_after": None if m_tot == 0 else out["after"]["mean"] / m_tot}


def binding(commands: ArrayLike, limits: Mapping[str, float], T: float
            ) -> dict[str, NDArray[np.bool_]]:
    """The cycles in which each firmware limit binds on a command history.

    Parameters
    ----------
    commands : array_like, shape (K, 2)
        The controller's commands ``(u, r)`` of one run [m/s, rad/s] (before saturation).
    limits : mapping
        ``max_speed``, ``max_turn_rate``, ``trans_accel``, ``trans_decel``,
        ``rot_accel``, ``rot_decel`` (:func:`wmrcore.plants.parameters.limits`).
    T : float
        Cycle time [s].

    Returns
    -------
    dict
        ``{"speed", "rotation", "acceleration"}`` → bool array (K,): ``|u| ≥ max_speed``;
        ``|r| ≥ max_turn_rate``; the firmware ramp, started at rest and fed with the
        saturated commands, ends the cycle short of the command in ``u`` or in ``r``.
    """
    c = np.asarray(commands, dtype=float)
    if c.ndim != 2 or c.shape[1] != 2:
        raise ValueError(f"commands must have shape (K, 2), got {c.shape}")
    T = check_positive("T", T)
    vmax, wmax = float(limits["max_speed"]), float(limits["max_turn_rate"])
    sat = np.stack([saturate(c[:, 0], vmax), saturate(c[:, 1], wmax)], axis=1)
    up = np.array([limits["trans_accel"], limits["rot_accel"]], dtype=float)
    down = np.array([limits["trans_decel"], limits["rot_decel"]], dtype=float)
    accel = np.zeros(len(c), dtype=bool)
    v = np.zeros(2)                   # (u, r) of the ramp, at rest at t = 0
    for k in range(len(c)):
        v, _ = ramp(v, sat[k], up, down, T)
        accel[k] = bool(np.any(np.abs(v - sat[k]) > 1e-12 * np.maximum(1.0, np.abs(sat[k]))))
    tol = 1.0 - 1e-12
    return {"speed": np.abs(c[:, 0]) >= vmax * tol,
            "rotation": np.abs(c[:, 1]) >= wmax * tol,
            "acceleration": accel}


def limit_intervals(t: ArrayLike, mask: ArrayLike) -> list[list[float]]:
    """Merge the cycles ``[t_k, t_{k+1})`` where ``mask[k]`` holds into intervals.

    Parameters
    ----------
    t : array_like, shape (K+1,)
        Sample times [s].
    mask : array_like of bool, shape (K,)
        One flag per cycle.

    Returns
    -------
    list of [start, end]
        In time order, adjacent cycles merged; ``[]`` when no cycle is flagged.
    """
    tt = np.asarray(t, dtype=float)
    m = np.asarray(mask, dtype=bool)
    if m.ndim != 1 or tt.size != m.size + 1:
        raise ValueError(f"mask must have one flag per cycle ({tt.size - 1}), got shape "
                         f"{m.shape}")
    out: list[list[float]] = []
    k = 0
    while k < m.size:
        if not m[k]:
            k += 1
            continue
        j = k
        while j + 1 < m.size and m[j + 1]:
            j += 1
        out.append([float(tt[k]), float(tt[j + 1])])
        k = j + 1
    return out

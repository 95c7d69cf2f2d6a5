"""Section 3's convergence claims, checked numerically (book chapter "Convergence").

* :func:`convergence_run` — C1, C2 or C3 on the kinematic plant with the heading offset
  ``e = ψ − ψez`` and the perturbation ``δ`` of eq. 17 recovered;
  :func:`exponential_deviation`, :func:`hold_deviation`, :func:`perturbation_order`,
  :func:`error_bounds` read them; :func:`convergence_check` and
  :func:`convergence_markdown` assemble them for the ``convergence`` notebook.

The exponential decay of the position error (the claim ``exponential_convergence``),
:func:`wmrcore.studies.convergence_study`, lives in :mod:`wmrcore.studies.decay`: it
uses the fold study's root choices, and this module imports nothing of the studies.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import paper, references
from .controllers import get, psi_ez
from .reporting import markdown_table
from .results import SimulationResult
from .simulate import simulate

__all__ = ["INTERPOLATION", "ConvergenceRun", "convergence_run", "exponential_deviation",
           "perturbation_order", "hold_deviation", "error_bounds", "convergence_check",
           "convergence_markdown"]

INTERPOLATION = paper.INTERPOLATION



@dataclass
class ConvergenceRun:
    """One run of C1–C3 on the kinematic plant with the heading offset recovered.

    Attributes
    ----------
    result : SimulationResult
    order : int
        Interpolation order (0, 1, 2 for C1, C2, C3).
    e : numpy.ndarray, shape (K+1,)
        ``e = ψ − ψez`` along the run (the controller's own root choice, recomputed).
    delta : numpy.ndarray, shape (K, 2)
        The perturbation of eq. 17, ``δ = (u cos ψ − Δx, u sin ψ − Δy)`` at each sample.
    Dnorm : numpy.ndarray, shape (K,)
        ``|Δ| = |(Δx, Δy)|``.
    """

    result: SimulationResult
    order: int
    e: np.ndarray
    delta: np.ndarray
    Dnorm: np.ndarray

    @property
    def t(self) -> np.ndarray:
        return self.result.t

    @property
    def kpsi(self) -> float:
        return float(self.result.gains[0, 2])


def convergence_run(controller: str, gains: Mapping[str, float] | Sequence[float], *,
                    T: float = 0.001, tf: float = 6.0, x0: Sequence[float] = (0.0, 0.0, 0.0),
                    reference: Mapping[str, Any] | None = None,
                    controller_options: Mapping[str, Any] | None = None) -> ConvergenceRun:
    """Run C1, C2 or C3 on the kinematic plant and recover ``e(t)`` and ``δ(t)``.

    With the closed-form ψ̇ez (the default) the continuous-time loop obeys
    ``ė = −kψ e`` exactly; a small ``T`` (0.001 s) approximates continuous time.
    ``e`` is recomputed from the pose history with the controller's own root rule.
    """
    order = {"C1": 0, "C2": 1, "C3": 2}[controller]
    opts = dict(controller_options or {})
    rule = get(controller, **opts).root
    ref = references.sinusoid(**dict(reference or {}))
    res = simulate(controller, gains, ref, plant="kinematic", T=T, tf=tf, x0=x0,
                   controller_options=opts)
    k = res.gains[0]
    rs = res.reference
    x, y, psi = res.x[:, 0], res.y[:, 0], res.psi[:, 0]
    dx = rs.dx + k[0] * (rs.x - x)
    dy = rs.dy + k[1] * (rs.y - y)
    e = np.empty_like(psi)
    prev = None
    for i in range(psi.size):
        pez = psi_ez(order, psi[i:i + 1], dx[i:i + 1], dy[i:i + 1], prev, rule=rule)
        e[i] = psi[i] - pez[0]
        prev = pez
    u = res.u[:, 0]
    delta = np.stack([u * np.cos(psi[:-1]) - dx[:-1], u * np.sin(psi[:-1]) - dy[:-1]], axis=1)
    return ConvergenceRun(res, order, e, delta, np.hypot(dx[:-1], dy[:-1]))


def _jump_index(e: np.ndarray, threshold: float = 0.5) -> int:
    """First sample after which ``e`` jumps (a root switch), or ``len(e)``."""
    d = np.abs(np.diff(e))
    idx = np.flatnonzero(d > threshold)
    return int(idx[0]) + 1 if idx.size else int(e.size)


def exponential_deviation(run: ConvergenceRun, window: float = 0.6) -> dict[str, float]:
    """Deviation of ``e(t)`` from ``e(0)·exp(−kψ t)`` over ``[0, window]``.

    Only the samples before the first root switch count (a jump of ``e`` at the order-2
    fold is not a failure of the exponential law but the end of the branch).

    Returns
    -------
    dict
        ``e0`` [rad], ``max_rel`` = ``max |e − e0 exp(−kψ t)| / |e0|``, ``window`` [s] used and
        ``jump_time`` [s] (``inf`` without a switch).
    """
    t, e = run.t, run.e
    j = _jump_index(e)
    m = (t <= window + 1e-12) & (np.arange(t.size) < j)
    pred = e[0] * np.exp(-run.kpsi * t[m])
    e0 = float(e[0])
    rel = float(np.max(np.abs(e[m] - pred)) / abs(e0)) if abs(e0) > 0 else 0.0
    return {"e0": e0, "max_rel": rel, "window": float(t[m][-1]),
            "jump_time": float(t[j]) if j < t.size else float("inf")}


def hold_deviation(controller: str, gains, *, T: float = 0.1, window: float = 0.6,
                   x0: Sequence[float] = (0.0, 0.0, 0.0),
                   reference: Mapping[str, Any] | None = None,
                   controller_options: Mapping[str, Any] | None = None) -> dict[str, float]:
    """:func:`exponential_deviation` with the robot's 0.1 s zero-order hold."""
    run = convergence_run(controller, gains, T=T, tf=max(window * 2, 2 * T), x0=x0,
                          reference=reference, controller_options=controller_options)
    return exponential_deviation(run, window)


def perturbation_order(run: ConvergenceRun, e_range: tuple[float, float] = (1e-3, 0.2)
                       ) -> float:
    """Slope of ``log(|δ|/|Δ|)`` against ``log|e|`` for ``|e|`` in ``e_range``.

    Section 3: "the error eψ appears in a form of higher powers in δe as long the order of
    the approximation increases" — the slope is ``n + 1`` for order ``n``.
    """
    e = np.abs(run.e[:-1])
    d = np.hypot(run.delta[:, 0], run.delta[:, 1]) / np.maximum(run.Dnorm, 1e-300)
    m = (e > e_range[0]) & (e < e_range[1]) & (d > 1e-13)
    if m.sum() < 5:
        return float("nan")
    return float(np.polyfit(np.log(e[m]), np.log(d[m]), 1)[0])


def error_bounds(run: ConvergenceRun) -> dict[str, np.ndarray]:
    """Variation-of-constants bounds of eq. 17 on ``e_x``, ``e_y``.

    ``ė_x = −k_x e_x − δ_x`` gives ``|e_x(t)| ≤ |e_x(0)| e^{−k_x t} + ∫₀ᵗ e^{−k_x(t−s)}|δ_x(s)| ds``
    (likewise ``e_y``); the integral is a recursion over the held samples.

    Returns
    -------
    dict
        ``"bx"``, ``"by"`` shape (K+1,) and ``"ex"``, ``"ey"`` (the run's errors).
    """
    res = run.result
    T = float(res.params["T"])
    kx, ky = float(res.gains[0, 0]), float(res.gains[0, 1])
    ex, ey = res.ex[:, 0], res.ey[:, 0]
    out = {"ex": ex, "ey": ey}
    for name, k, e0, d in (("bx", kx, ex[0], run.delta[:, 0]), ("by", ky, ey[0], run.delta[:, 1])):
        a = math.exp(-k * T)
        gain = (1.0 - a) / k
        b = np.empty(ex.size)
        b[0] = abs(e0)
        for i in range(d.size):
            b[i + 1] = a * b[i] + gain * abs(d[i])
        out[name] = b
    return out


def convergence_check(gains: Mapping[str, Mapping[str, float] | Sequence[float]],
                      starts: Mapping[str, Sequence[float]], *, T: float = 0.001,
                      tf: float = 4.0, T_hold: float = 0.1, window: float = 0.6,
                      controllers: Sequence[str] = INTERPOLATION
                      ) -> tuple[dict[str, dict[str, ConvergenceRun]],
                                 dict[str, dict[str, dict[str, Any]]]]:
    """Every reading of Section 3 for each start pose and controller.

    Parameters
    ----------
    gains : mapping controller → gains
    starts : mapping label → start pose (x, y, ψ)
    T, tf : float
        Sample time (small: continuous time in the limit) and duration [s].
    T_hold : float
        The robot's control cycle of :func:`hold_deviation` [s].
    window : float
        Time window of the exponential comparison [s].

    Returns
    -------
    (runs, result)
        ``runs[start][controller]`` the :class:`ConvergenceRun`; ``result[start][controller]``
        the JSON-ready readings: those of :func:`exponential_deviation`,
        ``perturbation_order``, ``bound_ratio_x``/``bound_ratio_y`` (``max |e|/b`` of
        :func:`error_bounds`) and ``hold`` (:func:`hold_deviation`).
    """
    runs = {s: {c: convergence_run(c, gains[c], T=T, tf=tf, x0=p) for c in controllers}
            for s, p in starts.items()}
    result: dict[str, dict[str, dict[str, Any]]] = {}
    for s, rs in runs.items():
        for c, run in rs.items():
            b = error_bounds(run)
            result.setdefault(s, {})[c] = {
                **exponential_deviation(run, window),
                "perturbation_order": perturbation_order(run),
                "bound_ratio_x": float((abs(b["ex"]) / b["bx"]).max()),
                "bound_ratio_y": float((abs(b["ey"]) / b["by"]).max()),
                "hold": hold_deviation(c, gains[c], T=T_hold, window=window, x0=starts[s]),
            }
    return runs, result


def convergence_markdown(result: Mapping[str, Mapping[str, Mapping[str, Any]]], T: float,
                         T_hold: float) -> str:
    """The readings of :func:`convergence_check` as a Markdown table (convergence.md)."""
    header = ["start", "controller", "$e(0)$ [rad]", f"max dev., $T$ = {T:g} s",
              f"max dev., $T$ = {T_hold:g} s hold", "order of $\\delta_e$ in $e$",
              "$\\max\\lvert e_x\\rvert/b_x$", "root switch at [s]"]
    rows = []
    for s, table in result.items():
        for c, v in table.items():
            jt = "none" if v["jump_time"] == float("inf") else f"{v['jump_time']:.3f}"
            hold = ("n/a (switch)" if v["hold"]["window"] == 0
                    else f"{100 * v['hold']['max_rel']:.1f} %")
            rows.append([s, c, f"{v['e0']:.3f}", f"{100 * v['max_rel']:.2f} %", hold,
                         f"{v['perturbation_order']:.2f}", f"{v['bound_ratio_x']:.4f}", jt])
    return markdown_table(header, rows)

"""Figure of the explanation study "Why C3 does not win" (:mod:`wmrcore.studies.why_c3`).

:func:`plot_why_c3` draws, from the study's result only: (a) the sinusoid's approach of
C1 and C3 in the primary robot's odometry-off run, (b) their commanded speed with the
cycles in which the speed limit binds shaded, (c) their commanded turn rate with the
cycles in which the firmware's acceleration ramp binds shaded, and (d) the cumulative
paired difference C3 − C1 of the believed-pose cost against time with the ensemble's
interval, on the sinusoid and on each circle, the settling time marked.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..plants import parameters
from .style import controller_style, legend_below, new_figure

__all__ = ["plot_why_c3"]

_CIRCLE_STYLES = ("-", (0, (6, 2)), (0, (1, 1.5)))


def _shade(ax, intervals: Sequence[Sequence[float]], color: str, band: tuple[float, float],
           label: str | None, hatch: str | None = None) -> None:
    """Shade each ``[start, end]`` over the fraction ``band`` of the axes' height (hatched
    where ``hatch``: the ramp, told apart from the speed limit in print)."""
    for i, (a, b) in enumerate(intervals):
        ax.axvspan(a, b, ymin=band[0], ymax=band[1], facecolor=color, alpha=0.22,
                   edgecolor=color, hatch=hatch, lw=0, label=label if i == 0 else None)


def _approach_panels(ax_path, ax_u, ax_r, ap: Mapping[str, Any]) -> None:
    lim = parameters.limits()
    ref = ap["reference"]
    ax_path.plot(ref["x"], ref["y"], color="black", ls="--", lw=1.0, label="reference")
    bands = {"C1": (0.0, 0.5), "C3": (0.5, 1.0)}
    for c, run in ap["controllers"].items():
        st = controller_style(c, markevery=10)
        ax_path.plot(run["x"], run["y"], label=c, **st)
        t = np.asarray(run["t"])
        tc = t[:len(run["u"])]
        ax_u.step(tc, run["u"], where="post", color=st["color"], ls=st["linestyle"])
        ax_r.step(tc, run["r"], where="post", color=st["color"], ls=st["linestyle"])
        _shade(ax_u, run["limits"]["speed"], st["color"], bands[c],
               f"{c} at the speed limit")
        _shade(ax_r, run["limits"]["acceleration"], st["color"], bands[c],
               f"{c}: firmware ramp binds", hatch="//")
    ax_path.set_xlabel("x [m]")
    ax_path.set_ylabel("y [m]")
    ax_path.set_aspect("equal", adjustable="datalim")
    ax_path.set_title(f"(a) approach, 0–{ap['t_end']:g} s")
    for ax, name, unit, key in ((ax_u, "u", "m/s", "max_speed"),
                                (ax_r, "r", "rad/s", "max_turn_rate")):
        for s in (1, -1) if key == "max_turn_rate" else (1,):
            ax.axhline(s * lim[key], color="grey", lw=0.8, ls=":")
        ax.set_xlim(0.0, ap["t_end"])
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"commanded {name} [{unit}]")
    ax_u.set_title("(b) speed command, limit dotted")
    ax_r.set_title("(c) turn-rate command")


def _accrual_panel(ax, accrual: Mapping[str, Any], t_s: float, pair: str) -> None:
    curves = [("sinusoid", "all", "sinusoid", "-")]
    for i, case in enumerate(accrual["curvature"][pair]["cases"]):
        curves.append(("curvature", case, f"circle {case} m", _CIRCLE_STYLES[i % 3]))
    colors = {"sinusoid": "#1f77b4", "curvature": "#ff7f0e"}
    for exp, case, label, ls in curves:
        cv = accrual[exp][pair]["cases"][case]["curve"]
        t = np.asarray(cv["t"])[1:]                  # D(0) = 0 has no place on a log axis
        ax.plot(t, cv["mean"][1:], color=colors[exp], ls=ls, label=label)
        ax.fill_between(t, cv["lo"][1:], cv["hi"][1:], color=colors[exp], alpha=0.2, lw=0)
    ax.axvline(t_s, color="grey", lw=0.8, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel("t [s] (logarithmic; from the first sample, 0.1 s)")
    a, b = pair.split("-")
    ax.set_ylabel(f"cumulative {a} − {b} [m² s]")
    ax.set_title(f"(d) where {a} − {b} accrues (settling time {t_s:g} s dotted)")


def plot_why_c3(result: Mapping[str, Any], note: str = "", pair: str = "C3-C1"):
    """The study's figure (four panels); ``note`` (e.g. a reduced size) under the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = new_figure(2, 2, figsize=(10.0, 7.6), layout="constrained")
    if result.get("approach") is not None:
        _approach_panels(axes[0, 0], axes[0, 1], axes[1, 0], result["approach"])
    _accrual_panel(axes[1, 1], result["accrual"], float(result["params"]["t_s"]), pair)
    title = ("Why C3 does not win: the approach on the primary robot (odometry off) and "
             "where the difference accrues (believed pose)")
    fig.suptitle(title + (f"\n{note}" if note else ""), fontsize=10)
    legend_below(fig, ncol=4)
    return fig

"""Figures of the maps (:mod:`wmrcore.maps`): stability labels, onset stiffness, MCE
minima per rotational limit, C4 variants, the MCE over start pose × plant."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import paper
from ..maps.limit_cycle import LABELS, MCEMinima, StabilityMap, rot_key
from ..maps.mce_grid import TABLE1_STATUSES, GridCell, MCEGrid
from ..maps.report import onset_rows as onset
from ..outcome import Relation
from .style import CONTROLLER_MARKERS, controller_color, legend_below, new_figure

__all__ = ["LABEL_STYLE", "STIFFNESS_FACTOR", "plot_stability_maps", "plot_onset",
           "plot_mce_minima", "plot_c4_costs"]
__all__ += ["TABLE1_STATUS_STYLE", "plot_mce_grid_minima",
            "plot_mce_grid_table1"]

#: Colour and marker of each stability label (distinct in colour and shape).
LABEL_STYLE: dict[str, dict[str, Any]] = {
    "stable": {"color": "#2ca02c", "marker": "o"},
    "unsettled": {"color": "#7f7f7f", "marker": "D"},
    "limit cycle": {"color": "#ff7f0e", "marker": "^"},
    "diverging": {"color": "#d62728", "marker": "X"},
}

#: Small-signal heading stiffness per unit kψ near e = 0 (book chapter "maps"): 1 for C1,
#: 3 for C2 and C3.
STIFFNESS_FACTOR: dict[str, float] = {"C1": 1.0, "C2": 3.0, "C3": 3.0}


def _rot_labels(rot: Sequence[float]) -> list[str]:
    return ["∞" if math.isinf(v) else f"{v:g}" for v in rot]


def plot_stability_maps(maps: Mapping[str, StabilityMap]):
    """One row per map (title = key), one column per controller: label of each grid point.

    x: kψ [1/s] (grid values, evenly spaced), y: rotational acceleration limit [rad/s²]
    (∞: none).
    """
    keys = list(maps)
    ctrls = maps[keys[0]].controllers
    fig, axs = new_figure(len(keys), len(ctrls), figsize=(3.0 * len(ctrls) + 0.6,
                                                          2.5 * len(keys) + 0.9),
                          squeeze=False, layout="constrained", sharey=True)
    for r, key in enumerate(keys):
        m = maps[key]
        for i, c in enumerate(m.controllers):
            ax = axs[r, i]
            for lab in LABELS:
                jj, kk = np.nonzero(m.label[i] == lab)
                if jj.size:
                    ax.scatter(kk, jj, s=46, label=lab, edgecolors="black", linewidths=0.4,
                               **LABEL_STYLE[lab])
            ax.set_xticks(range(m.kpsi.size), [f"{v:g}" for v in m.kpsi], fontsize=8)
            ax.set_yticks(range(m.rot_accel.size), _rot_labels(m.rot_accel), fontsize=8)
            ax.set_xlim(-0.6, m.kpsi.size - 0.4)
            ax.set_ylim(-0.6, m.rot_accel.size - 0.4)
            ax.set_title(f"{c} — {key}", fontsize=9)
            if r == len(keys) - 1:
                ax.set_xlabel("kψ [1/s]")
            if i == 0:
                ax.set_ylabel("rot. accel. limit [rad/s²]")
    legend_below(fig, ncol=4)
    return fig, axs


def plot_onset(maps: Mapping[str, StabilityMap]):
    """The onset of oscillation in small-signal stiffness units ``s = m·kψ``.

    For each map (panel) and controller: a vertical bar from the largest stable
    ``s`` to the smallest non-stable ``s`` of the grid at each rotational limit (filled
    marker: first non-stable; hollow: last stable; an arrow-less hollow marker alone:
    stable over the whole grid).  ``m`` = 1 (C1) or 3 (C2, C3).
    """
    keys = list(maps)
    fig, axs = new_figure(1, len(keys), figsize=(4.2 * len(keys), 3.8), squeeze=False,
                          layout="constrained", sharey=True)
    for p, key in enumerate(keys):
        ax = axs[0, p]
        m = maps[key]
        n = len(m.controllers)
        for i, c in enumerate(m.controllers):
            f = STIFFNESS_FACTOR.get(c, 1.0)
            col = controller_color(c)
            mk = CONTROLLER_MARKERS.get(c, "*")
            for j, row in enumerate(onset(m, c)):
                x = j + (i - (n - 1) / 2) * 0.18
                lo = None if row["last_stable"] is None else f * row["last_stable"]
                hi = None if row["first_unstable"] is None else f * row["first_unstable"]
                if lo is not None and hi is not None:
                    ax.plot([x, x], [lo, hi], color=col, linewidth=1.2)
                if hi is not None:
                    ax.plot(x, hi, marker=mk, color=col, linestyle="none", markersize=6,
                            label=f"{c}: first oscillating s" if j == 0 else None)
                if lo is not None:
                    ax.plot(x, lo, marker=mk, markerfacecolor="white", markeredgecolor=col,
                            linestyle="none", markersize=6,
                            label=f"{c}: last stable s" if j == 0 else None)
        ax.set_xticks(range(m.rot_accel.size), _rot_labels(m.rot_accel))
        ax.set_yscale("log")
        ticks = [1, 1.5, 2, 3, 4, 6, 8, 10, 15]
        ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.set_xlabel("rot. accel. limit [rad/s²]")
        ax.set_title(key, fontsize=10)
        if p == 0:
            ax.set_ylabel("heading stiffness s = m·kψ [1/s]")
    legend_below(fig, ncol=3)
    return fig, axs


def plot_mce_minima(mm: MCEMinima, controllers: Sequence[str] = paper.INTERPOLATION):
    """MCE minimum cost and arg-min kψ against the rotational limit (two panels)."""
    fig, (a1, a2) = new_figure(1, 2, figsize=(9.0, 3.8), layout="constrained")
    keys = [rot_key(v) for v in mm.rot_accel]
    x = np.arange(len(keys))
    for c in controllers:
        cost = [mm.best[k][c]["cost"] for k in keys]
        kp = [mm.best[k][c]["gains"]["kpsi"] for k in keys]
        kw = {"color": controller_color(c), "marker": CONTROLLER_MARKERS.get(c, "*"),
              "markerfacecolor": "white", "label": c}
        a1.plot(x, cost, **kw)
        a2.plot(x, kp, **kw)
    for ax in (a1, a2):
        ax.set_xticks(x, _rot_labels(mm.rot_accel))
        ax.set_xlabel("rot. accel. limit [rad/s²]")
    lo, hi = a1.get_ylim()
    a1.set_ylabel("MCE minimum CΦ [m²·s]" + (f"\n(axis spans {100 * (hi - lo) / lo:.1f} %, "
                                            "not from 0)" if lo > 0 else ""))
    a2.set_ylabel("arg-min kψ [1/s]")
    legend_below(fig, ncol=len(controllers))
    return fig, (a1, a2)


def plot_c4_costs(study: Mapping[str, Any]):
    """C4 variants: axle-centre CΦ, sinusoid and summed curvature, per gain set.

    Horizontal lines: the highest- and the lowest-cost of the other controllers (their MCE
    gains); C4 is "worst" where its bar is above the dashed line.
    """
    costs, others = study["costs"], study["others"]
    gss = list(costs)
    variants = list(next(iter(costs.values())))
    fig, axs = new_figure(1, 2, figsize=(10.0, 4.0), layout="constrained")
    width = 0.8 / len(gss)
    hatches = ["", "//", "..", "xx"]
    colours = ["#d62728", "#f7b6b6", "#9edae5", "#c5b0d5"]
    for p, (exp, title) in enumerate((("sinusoid", "sinusoid (Section 5.1)"),
                                      ("curvature", "curvature, sum of radii (Section 5.2)"))):
        ax = axs[p]
        x = np.arange(len(variants))
        for g, gs in enumerate(gss):
            vals = [costs[gs][v][exp]["axle"] if exp == "sinusoid"
                    else costs[gs][v][exp]["sum"]["axle"] for v in variants]
            ax.bar(x + (g - (len(gss) - 1) / 2) * width, vals, width, color=colours[g % 4],
                   hatch=hatches[g % 4], edgecolor="black", linewidth=0.6,
                   label=f"C4, {gs} gains")
        worst = max(others, key=lambda c: others[c][exp])
        best = min(others, key=lambda c: others[c][exp])
        ax.axhline(others[worst][exp], color=controller_color(worst), linestyle="--",
                   label=f"highest of the others ({worst}, MCE gains)")
        ax.axhline(others[best][exp], color=controller_color(best), linestyle=":",
                   label=f"lowest of the others ({best}, MCE gains)")
        ax.set_xticks(x, [v.replace(" ", "\n") for v in variants], fontsize=9)
        ax.set_ylabel("CΦ at the axle centre [m²·s]")
        ax.set_xlabel("C4 variant")
        ax.set_title(title, fontsize=10)
        ax.set_ylim(0, None)
    legend_below(fig, ncol=2)
    return fig, axs


# ------------------------------------------------------------ MCE over start pose × plant
#: Colour of each Table 1 status of a grid cell (:meth:`GridCell.table1_status`).
TABLE1_STATUS_STYLE: dict[str, str] = dict(zip(
    TABLE1_STATUSES, ("#e8e8e8", "#7fc97f", "#ffdd71", "#f4a582"), strict=True))


def _lowest_text(cell: GridCell) -> str:
    return cell.lowest if cell.lowest_decided else str(Relation.EQUAL)


def plot_mce_grid_minima(grid: MCEGrid):
    """MCE minima per start pose, one panel per plant, on a log axis.

    Markers: each controller's minimum CΦ; dashed lines: Table 1's minima of C1–C3;
    grey band: within the grid's reach factor of Table 1's range.  Above each pose:
    the lowest controller, or "equal" when another's minimum is equal to it under the
    criteria's interval rule (the engine's word).
    """
    poses, plants = list(grid.poses), list(grid.plants)
    t1 = grid.params.get("table1", {})
    f = float(grid.params.get("reach_factor", 2.0))
    fig, axs = new_figure(1, len(plants), figsize=(3.3 * len(plants) + 0.8, 4.8),
                          squeeze=False, layout="constrained", sharey=True)
    costs = np.array([[[grid.cell(p, q).min_cost(c) for c in grid.controllers]
                       for p in poses] for q in plants])
    floor = max(float(costs[costs > 0].min()) if np.any(costs > 0) else 1e-6, 1e-7) / 2
    lo, hi = floor, float(costs.max()) * 2
    n = len(grid.controllers)
    for k, q in enumerate(plants):
        ax = axs[0, k]
        if t1:
            ax.axhspan(min(t1.values()) / f, max(t1.values()) * f, color="#d9d9d9",
                       alpha=0.6, linewidth=0, zorder=0,
                       label=f"within a factor {f:g} of Table 1's range")
            for c, v in t1.items():
                ax.axhline(v, color=controller_color(c), linestyle="--", linewidth=1.0,
                           label=f"Table 1 {c} ({v:g})")
        for i, c in enumerate(grid.controllers):
            x = np.arange(len(poses)) + (i - (n - 1) / 2) * 0.11
            ax.plot(x, np.maximum(costs[k, :, i], floor), linestyle="none",
                    marker=CONTROLLER_MARKERS.get(c, "*"), color=controller_color(c),
                    markerfacecolor="white", markersize=6, label=f"{c} MCE minimum")
        for j, p in enumerate(poses):
            ax.text(j, 1.015, _lowest_text(grid.cell(p, q)), ha="center", va="bottom",
                    fontsize=8, transform=ax.get_xaxis_transform())
        ax.set_yscale("log")
        ax.set_ylim(lo, hi)
        ax.set_xticks(range(len(poses)), poses, rotation=60, ha="right", fontsize=8)
        ax.set_xlim(-0.6, len(poses) - 0.4)
        ax.set_title(f"plant: {q}\n(lowest minimum, or equal)", fontsize=9, pad=16)
        ax.set_xlabel("start pose (x [m], y [m], ψ [rad])")
        if k == 0:
            ax.set_ylabel("MCE minimum CΦ [m²·s]")
    legend_below(fig, ncol=4)
    return fig, axs


def plot_mce_grid_table1(grid: MCEGrid):
    """Table 1 beside each cell: colour = status (reachable? ordering C3 < C2 < C1?).

    Text per cell: the lowest controller (or "equal" with the equal ones) and the ratios of
    C1, C2, C3's minima to Table 1's.
    """
    poses, plants = list(grid.poses), list(grid.plants)
    fig, ax = new_figure(1, 1, figsize=(2.6 * len(plants) + 2.4, 0.75 * len(poses) + 1.8),
                         layout="constrained")
    ax.grid(False)
    for j, p in enumerate(poses):
        for k, q in enumerate(plants):
            cell = grid.cell(p, q)
            st = cell.table1_status()
            ax.add_patch(_rect((k - 0.5, j - 0.5), TABLE1_STATUS_STYLE[st]))
            head = (f"lowest {cell.lowest}" if cell.lowest_decided
                    else f"{Relation.EQUAL}: {' '.join([cell.lowest, *cell.equal])}")
            txt = head
            if cell.table1:
                r = cell.table1["ratios"]
                txt += "\nC1 C2 C3 ÷ Table 1: " + " ".join(f"{r[c]:.2g}"
                                                           for c in paper.INTERPOLATION)
            ax.text(k, j, txt, ha="center", va="center", fontsize=7.5)
    handles = [_rect((0, 0), col) for col in TABLE1_STATUS_STYLE.values()]
    ax.set_xlim(-0.5, len(plants) - 0.5)
    ax.set_ylim(len(poses) - 0.5, -0.5)
    ax.set_xticks(range(len(plants)), plants)
    ax.set_yticks(range(len(poses)), poses)
    ax.set_xlabel("plant")
    ax.set_ylabel("start pose (x [m], y [m], ψ [rad])")
    f = float(grid.params.get("reach_factor", 2.0))
    legend_below(fig, handles, list(TABLE1_STATUS_STYLE), ncol=2, title_fontsize=9,
                 title=f"Table 1's C1–C3 minima within a factor {f:g}, and C3 < C2 < C1 "
                 "under the interval rule")
    return fig, ax


def _rect(xy, color, **kw):
    from matplotlib.patches import Rectangle

    return Rectangle(xy, 1.0, 1.0, facecolor=color, edgecolor="white", linewidth=1.5, **kw)

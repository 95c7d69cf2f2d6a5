"""Cost bar charts of the experiments (paper Figs. 8 and 14).

:func:`plot_judged_costs` and :func:`plot_judged_curvature_costs` draw the quantity the
claims are judged on — the cost on the **believed** pose over the noise ensemble — with
the true pose and the noise-free run beside; the book's Figs. 8 and 14 are these.
:func:`plot_cost_bars` and :func:`plot_curvature_costs` draw the true-pose cost (the
tutorial's own controller beside C1–C6).  Each function takes the long cost table
(:class:`wmrcore.experiments.CostTable`) and returns a matplotlib figure; nothing here
simulates.  Bars are coloured by controller (grey legend proxies name what each bar is);
legends sit below the axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from .style import apply_style, controller_color, legend_below

__all__ = ["plot_cost_bars", "plot_curvature_costs", "plot_judged_costs",
           "plot_judged_curvature_costs", "JUDGED_BARS"]

#: The bars of :func:`plot_judged_costs`: (panel, quantity, run, label).  Panel 0 holds
#: the judged quantity.
JUDGED_BARS: tuple[tuple[int, str, str, str], ...] = (
    (0, "cost_believed", "ensemble", "believed pose (judged): mean over the noise ensemble, "
                                     "whiskers 5–95 %"),
    (0, "cost_true", "noise_free", "noise-free run (odometry off: believed = true)"),
    (1, "cost_true", "ensemble", "true pose: mean over the same members, whiskers 5–95 %"),
)


#: A 5–95 % range shorter than this fraction of the panel's highest value is not drawn
#: (it would be hidden under the bar's edge); the legend says so instead.
VISIBLE_WHISKER = 0.05


def _bar_values(table, experiment: str, case: str, gainset: str, ctrls: list[str],
                quantity: str, run: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(mean, q05, q95) per controller (a single run: all three equal)."""
    if run == "ensemble" and table.members(experiment, case, gainset):
        ens = table.ensemble(experiment, case, gainset, quantity, ctrls)
        vals = [ens[c] for c in ctrls]
    else:
        one = table.single(experiment, case, gainset,
                           "noise_free" if run == "noise_free" else "headline", quantity,
                           ctrls)
        vals = [one[c] for c in ctrls]
    return (np.array([np.mean(v) for v in vals]),
            np.array([np.quantile(v, 0.05) for v in vals]),
            np.array([np.quantile(v, 0.95) for v in vals]))


def plot_judged_costs(table, experiment: str, case: str = "all", *, gainset: str = "mce",
                      headline_member: int | None = None, axes=None, legend: bool = True):
    """The judged cost CΦ per controller (paper Figs. 8 and 14), beside the other readings.

    Panel (a), the quantity the claims are judged on: the cost on the **believed** pose
    (odometry/EKF estimate), mean over the noise ensemble with 5–95 % whiskers (solid
    bars), and the **noise-free** run beside it (outline; without odometry believed and
    true pose coincide).  Panel (b), on its own scale: the cost on the **true** pose over
    the same members (hatched), which carries the odometry drift.  Diamonds: the headline
    run's member (``headline_member``; None: not drawn).  Crosses in (a): C1–C3 with
    Table 1's gains, believed pose, ensemble mean (where the table has gain set
    ``"table1"``).  See :data:`JUDGED_BARS`.

    Parameters
    ----------
    table : CostTable
        The experiment's long cost table (:func:`wmrcore.experiments.read_cost_table`).
    experiment, case : str
        ``"sinusoid"``/``"all"`` or ``"curvature"``/a radius or ``"sum"``.
    gainset : str
    headline_member : int, optional
    axes : pair of matplotlib axes, optional
    legend : bool
        Legend below the axes.
    """
    apply_style()
    if axes is None:
        fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.3), layout="constrained")
    fig = axes[0].figure
    ctrls = table.controllers(experiment, case, gainset)
    if not ctrls:
        raise ValueError(f"{table.source} has no rows for {experiment}/{case}/{gainset}")
    xs = np.arange(len(ctrls))
    cols = [controller_color(c) for c in ctrls]
    w = 0.36
    grey = "0.45"
    has_ens = bool(table.members(experiment, case, gainset))
    styles = [dict(color=cols), dict(color="none", edgecolor=cols, linewidth=1.4),
              dict(color="white", edgecolor=cols, hatch="///")]
    proxies = [dict(fc=grey), dict(fill=False, ec=grey, lw=1.4),
               dict(fc="white", ec=grey, hatch="///")]
    offsets = [-w / 2, w / 2, 0.0]
    widths = [w, w, 2 * w]
    for (panel, q, run, lab), kw, px, off, wd in zip(JUDGED_BARS, styles, proxies, offsets,
                                                    widths, strict=True):
        if panel == 1 and not has_ens:
            continue
        mean, lo, hi = _bar_values(table, experiment, case, gainset, ctrls, q, run)
        err = None if np.allclose(lo, hi) else np.vstack([mean - lo, hi - mean])
        if err is not None and "whiskers" in lab:
            spread = float(np.max((hi - lo) / np.maximum(np.max(hi), 1e-300)))
            if spread < VISIBLE_WHISKER:           # narrower than a line: say so, not draw
                lab = lab.replace("whiskers 5–95 %", "5–95 % too narrow to draw")
                err = None
        ax = axes[panel]
        ax.bar(xs + off, mean, wd, yerr=err, capsize=2, ecolor="0.3", **kw)
        ax.add_patch(Rectangle((0, 0), 0, 0, label=lab, **px))
    if headline_member is not None and has_ens:
        for panel, q, off in ((0, "cost_believed", -w / 2), (1, "cost_true", 0.0)):
            ys = [table.get(experiment, case, gainset, c, str(headline_member), q)
                  for c in ctrls]
            axes[panel].plot(xs + off, ys, "kD", ms=5, mfc="white",
                             label=(f"headline run (member {headline_member})"
                                    if panel == 0 else None))
    t1 = [c for c in ctrls if c in table.controllers(experiment, case, "table1")]
    if t1:
        ens1 = bool(table.members(experiment, case, "table1"))
        ys = [float(np.mean(table.ensemble(experiment, case, "table1", "cost_believed",
                                           [c])[c])) if ens1 else
              table.get(experiment, case, "table1", c, "headline", "cost_believed")
              for c in t1]
        axes[0].plot([ctrls.index(c) - w / 2 for c in t1], ys, "kx", ms=7, mew=1.6,
                     label="Table 1 gains (C1–C3), believed pose, ensemble mean")
    titles = ["(a) believed pose — the judged cost", "(b) true pose (odometry drift "
              "included), same members"]
    for ax, t in zip(axes, titles, strict=True):
        ax.set_xticks(xs, ctrls)
        ax.set_xlabel("controller (MCE gains)")
        ax.set_ylabel(r"cost $C_\Phi$ [m$^2$ s]")
        ax.set_title(t, loc="left", fontsize=10)
    if not has_ens:
        axes[1].set_visible(False)
    if legend:
        h, lab = _merged_handles(fig)
        legend_below(fig, h, lab, ncol=2, fontsize=10)
    return fig


def plot_judged_curvature_costs(table, *, gainset: str = "mce",
                                headline_members: dict[str, int] | None = None):
    """:func:`plot_judged_costs` per circle and summed (paper Fig. 14): the believed pose
    (judged) in the top row, the true pose below, one column per circle and the sum.

    ``headline_members``: ``{radius: member}`` (the sum has no single member: no diamond).
    """
    apply_style()
    cases = sorted({r.case for r in table.rows if r.experiment == "curvature"
                    and r.case != "sum"}, key=float)
    cases.append("sum")
    fig, axes = plt.subplots(2, len(cases), figsize=(2.6 * len(cases), 7.4),
                             layout="constrained", squeeze=False)
    hm = headline_members or {}
    for j, k in enumerate(cases):
        plot_judged_costs(table, "curvature", k, gainset=gainset, headline_member=hm.get(k),
                          axes=(axes[0, j], axes[1, j]), legend=False)
        where = "sum of the three circles" if k == "sum" else f"R = {k} m"
        axes[0, j].set_title(f"(a) believed pose (judged)\n{where}", loc="left",
                             fontsize=10)
        axes[1, j].set_title(f"(b) true pose\n{where}", loc="left", fontsize=10)
        for ax in axes[:, j]:
            ax.tick_params(labelsize=10)
            ax.set_xlabel("")
            if j:
                ax.set_ylabel("")
    h, lab = _merged_handles(fig)
    legend_below(fig, h, lab, ncol=2, fontsize=10)
    return fig


def _merged_handles(fig):
    seen: dict = {}
    many = len(fig.axes) > 2
    for ax in fig.axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab and not lab.startswith("_"):
                key = lab.split(" (member")[0]
                if key not in seen:
                    seen[key] = (h, "headline run (its member per circle: see the caption)"
                                 if "(member" in lab and many else lab)
    return [v[0] for v in seen.values()], [v[1] for v in seen.values()]


def plot_cost_bars(table: Any, experiment: str = "sinusoid", case: str = "all", ax=None,
                   legend: bool = True):
    """Cost CΦ per controller (paper Figs. 8 and 14) of one case of the cost table
    (``case``: ``"all"`` for the sinusoid, a radius or ``"sum"`` for the circles).

    Where the runs had odometry: bars are the mean over the odometry-noise ensemble (the
    same noise for every controller) with its 5–95 % range as whiskers; light bars the
    noise-free run; dots the headline run (the seed whose paths the other figures show).
    Hatched: Table 1's gains (ensemble mean).  Without odometry: the single run's cost.
    The legend goes below the axes (``legend=False``: none, for a caller's own).
    """
    apply_style()
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.0, 4.4), layout="constrained")
    else:
        fig = ax.figure
    from ..experiments.summary import summaries

    costs = summaries(table, experiment, case)
    ctrls = list(costs["mce"])
    xs = np.arange(len(ctrls))
    cols = [controller_color(c) for c in ctrls]

    def get(gs, c, f):
        e = costs.get(gs, {}).get(c)
        if e is None:
            return np.nan
        v = e.value(f)
        return np.nan if v is None else v

    noisy = all(e.mean is not None for e in costs["mce"].values())
    w = 0.27
    grey = "0.45"
    legend_items: list[tuple[dict, str]] = []
    if noisy:
        mean = np.array([get("mce", c, "mean") for c in ctrls])
        lo = np.array([get("mce", c, "q05") for c in ctrls])
        hi = np.array([get("mce", c, "q95") for c in ctrls])
        ax.bar(xs - w, mean, w, color=cols, yerr=np.vstack([mean - lo, hi - mean]),
               capsize=2, ecolor="0.3")
        ax.bar(xs, [get("mce", c, "noise_free") for c in ctrls], w, color=cols,
               alpha=0.4)
        ax.plot(xs - w, [get("mce", c, "headline") for c in ctrls], "kD", ms=4, mfc="white",
                label="MCE gains, headline run (one noise seed)")
        legend_items += [(dict(fc=grey), "MCE gains, mean over noise seeds "
                          "(whiskers: 5–95 %)"),
                         (dict(fc=grey, alpha=0.4), "MCE gains, noise-free run")]
    else:
        ax.bar(xs - w, [get("mce", c, "headline") for c in ctrls], w, color=cols)
        ax.bar(xs, [get("mce", c, "believed") for c in ctrls], w, color=cols,
               alpha=0.45)
        legend_items += [(dict(fc=grey), "MCE gains, true pose"),
                         (dict(fc=grey, alpha=0.45), "MCE gains, estimated pose")]
    if "table1" in costs:
        f = "mean" if noisy else "headline"
        ax.bar(xs + w, [get("table1", c, f) for c in ctrls], w, fill=False,
               edgecolor=cols, hatch="//")
        legend_items.append((dict(fill=False, ec=grey, hatch="//"),
                             "Table 1 gains" + (", mean over noise seeds" if noisy else "")))
    for kw, lab in legend_items:      # grey proxies: the bar colours are the controllers'
        ax.add_patch(Rectangle((0, 0), 0, 0, label=lab, **kw))
    ax.set_xticks(xs, ctrls)
    ax.set_ylabel(r"cost $C_\Phi$ [m$^2$ s]")
    if legend:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8.5)
    return fig


def plot_curvature_costs(table: Any, cases: Sequence[str], experiment: str = "curvature"):
    """Cost per circle (``cases``: the radius keys) and summed (paper Fig. 14); one legend
    below the panels."""
    apply_style()
    keys = [*cases, "sum"]
    fig, axes = plt.subplots(1, len(keys), figsize=(3.0 * len(keys), 3.9),
                             layout="constrained")
    for ax, k in zip(axes, keys, strict=True):
        plot_cost_bars(table, experiment, k, ax=ax, legend=False)
        ax.set_title("sum of the three circles" if k == "sum" else f"R = {k} m")
        if k != keys[0]:
            ax.set_ylabel("")
    h, lab = axes[0].get_legend_handles_labels()
    legend_below(fig, h, lab, ncol=4, fontsize=8.5)
    return fig

"""Generated Markdown of the maps: every number comes from a result, none is typed."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import paper
from ..claims.versions import live_rule
from ..outcome import Outcome, Relation
from ..reporting import cell as cell_
from ..reporting import markdown_table, stable
from .limit_cycle import (
    LABELS,
    SATURATION_LIMIT_CYCLE,
    MCEMinima,
    StabilityMap,
    rot_key,
)
from .mce_grid import GridCell, MCEGrid

__all__ = ["limit_cycle_markdown", "table1_table", "mce_minima_table", "c4_markdown",
           "classifier_gap", "onset_rows"]
__all__ += ["mce_grid_table", "mce_grid_markdown", "mce_grid_vs_mce_markdown"]

#: Small-signal heading stiffness per unit kψ near e = 0: 1 for C1, 3 for C2 and C3.
_FACTOR = {"C1": 1.0, "C2": 3.0, "C3": 3.0}


def _rk(v: float) -> str:
    return "unlimited" if math.isinf(v) else f"{v:g} rad/s²"


def classifier_gap(maps: Sequence[StabilityMap]) -> dict[str, Any]:
    """Largest saturation among "stable" points, smallest among "limit cycle" points, and
    how many points lie within a factor 2 of the threshold (sensitivity of the labels)."""
    sat = np.concatenate([m.saturation.ravel() for m in maps])
    lab = np.concatenate([m.label.ravel() for m in maps])
    st, lc = sat[lab == "stable"], sat[lab == "limit cycle"]
    near = int(np.sum((sat >= SATURATION_LIMIT_CYCLE / 2) & (sat < 2 * SATURATION_LIMIT_CYCLE)))
    return {"max_stable": float(st.max()) if st.size else None,
            "min_limit_cycle": float(lc.min()) if lc.size else None,
            "near_threshold": near, "n": int(sat.size)}


def onset_rows(m: StabilityMap, controller: str) -> list[dict[str, Any]]:
    """Per rotational limit: last stable and first non-stable kψ of the grid (or None)."""
    i = m.controllers.index(controller)
    out = []
    for j, ra in enumerate(m.rot_accel):
        bad = np.nonzero(m.label[i, j] != "stable")[0]
        first = int(bad[0]) if bad.size else None
        last = first - 1 if first is not None else m.kpsi.size - 1
        out.append({"rot_accel": float(ra),
                    "last_stable": float(m.kpsi[last]) if last >= 0 else None,
                    "first_unstable": float(m.kpsi[first]) if first is not None else None})
    return out


def _onset_phrase(m: StabilityMap, c: str, ra: float) -> str:
    j = int(np.nonzero(m.rot_accel == ra)[0][0])
    row = onset_rows(m, c)[j]
    f = _FACTOR.get(c, 1.0)
    if row["first_unstable"] is None:
        return f"{c} stable up to kψ = {m.kpsi[-1]:g} (the grid's largest)"
    if row["last_stable"] is None:
        return f"{c} not stable even at kψ = {m.kpsi[0]:g}"
    return (f"{c} between kψ = {row['last_stable']:g} and {row['first_unstable']:g} /s "
            f"(s = {f * row['last_stable']:g}–{f * row['first_unstable']:g} /s)")


def _limit_text(k: str) -> str:
    return k if k == "unlimited" else k + " rad/s²"


def table1_table(table1_rows: Sequence[Mapping]) -> str:
    """Table 1's gains at each rotational limit: CΦ (and the classifier's label)."""
    keys = list(dict.fromkeys(r["rot_accel"] for r in table1_rows))
    ctrls = list(dict.fromkeys(r["controller"] for r in table1_rows))
    cell = {(r["controller"], r["rot_accel"]): r for r in table1_rows}
    return markdown_table(["rot. accel. limit", *ctrls], [
        [_limit_text(k), *(f"{cell[(c, k)]['cost']:.3f} ({cell[(c, k)]['label']})"
                           for c in ctrls)] for k in keys])


def mce_minima_table(mce: MCEMinima) -> str:
    """The MCE's minimum CΦ and arg-min kψ of each controller at each rotational limit."""
    mc = list(next(iter(mce.best.values())))
    return markdown_table(["rot. accel. limit", *(f"{c} min CΦ (kψ)" for c in mc)], [
        [_limit_text(k), *(f"{mce.best[k][c]['cost']:.4f} "
                           f"({mce.best[k][c]['gains']['kpsi']:.2f})" for c in mc)]
        for k in (rot_key(v) for v in mce.rot_accel)])


def _boundary_paragraphs(maps: Mapping[str, StabilityMap], primary: str,
                         table1_rows: Sequence[Mapping], latency_key: str | None
                         ) -> list[str]:
    """The boundary in words, the all-stable limits, the label counts, latency."""
    m = maps[primary]
    rot_sorted = sorted(m.rot_accel)
    keys = list(dict.fromkeys(r["rot_accel"] for r in table1_rows))
    ctrls = list(dict.fromkeys(r["controller"] for r in table1_rows))
    cell = {(r["controller"], r["rot_accel"]): r for r in table1_rows}
    parts = []
    words = [f"at {_rk(ra)}: " + "; ".join(_onset_phrase(m, c, ra) for c in m.controllers)
             for ra in rot_sorted]
    parts.append(
        f"Boundary measured on the grid ({primary}; kψ = "
        + ", ".join(f"{v:g}" for v in m.kpsi) + " /s), the last stable and the first "
        "oscillating kψ with the small-signal stiffness s = kψ (C1) or 3kψ (C2, C3) in "
        "brackets — " + " — ".join(words) + ".")

    def _all_stable(ra: float) -> bool:
        return all(np.all(mp.label[:, np.nonzero(mp.rot_accel == ra)[0]] == "stable")
                   for mp in maps.values() if ra in mp.rot_accel)

    all_stable = [ra for ra in rot_sorted if _all_stable(ra)]
    rule, tf = live_rule(), float(m.params["tf"])
    chain = ctrls[::-1]                                   # the paper's C3 < C2 < C1
    judged = {k: rule.chain({c: [cell[(c, k)]["cost"]] for c in chain}, chain,
                            duration=tf)[0] for k in keys}
    parts.append(
        "Every grid point of every map is stable at "
        + (", ".join(_rk(ra) for ra in all_stable) if all_stable else "no rotational limit")
        + "; at Table 1's gains the paper's ordering " + " < ".join(chain)
        + " (cost of one noise-free run per limit, judged by the claims' interval rule: "
        "margin 1 % or 1 mm RMS) is " + "; ".join(f"{judged[k]} at {_limit_text(k)}"
                                                 for k in keys) + ".")
    cnt = m.counts()
    parts.append(
        "Labels over this map: " + "; ".join(
            f"{c} " + ", ".join(f"{cnt[c][lab]} {lab}" for lab in LABELS if cnt[c][lab])
            for c in m.controllers) + f" (of {m.kpsi.size * m.rot_accel.size} points each).")
    if latency_key is not None:
        ml = maps[latency_key]
        cl = ml.counts()
        n = ml.kpsi.size * ml.rot_accel.size
        parts.append(
            f"With one control cycle of command latency ({latency_key}; an assumption) the "
            "stable points per controller fall from " + ", ".join(
                f"{c} {cnt[c]['stable']}" for c in m.controllers) + " to " + ", ".join(
                f"{c} {cl[c]['stable']}" for c in ml.controllers)
            + f" of {n}; at {_rk(rot_sorted[0])}: " + "; ".join(
                _onset_phrase(ml, c, rot_sorted[0]) for c in ml.controllers) + ".")
    return parts


def limit_cycle_markdown(maps: Mapping[str, StabilityMap], table1_rows: Sequence[Mapping],
                         mce: MCEMinima, *, primary: str, latency_key: str | None = None
                         ) -> str:
    """The generated paragraphs and tables of the limit-cycle map.

    Parameters
    ----------
    maps : mapping
        Stability maps by display key.
    table1_rows : sequence of mapping
        :func:`wmrcore.maps.at_gains` rows at Table 1's gains.
    mce : MCEMinima
    primary : str
        Key of the map whose boundary is described (latency 0).
    latency_key : str, optional
        Key of the map at one cycle of latency.
    """
    keys = list(dict.fromkeys(r["rot_accel"] for r in table1_rows))
    ctrls = list(dict.fromkeys(r["controller"] for r in table1_rows))
    cell = {(r["controller"], r["rot_accel"]): r for r in table1_rows}
    first = keys[0]
    parts = [
        "With Table 1's gains on the MobileSim-like plant, the costs CΦ (and the "
        "classifier's label) at each rotational acceleration limit are:\n\n"
        + table1_table(table1_rows).rstrip("\n")]
    lc = [c for c in ctrls if cell[(c, first)]["label"] == "limit cycle"]
    if lc:
        parts.append(
            f"At {first} rad/s² (the firmware's value) " + ", ".join(
                f"{c} is in a limit cycle: the turn rate is at a limit in "
                f"{stable(100 * cell[(c, first)]['saturation'])} % of the late window and "
                f"the late RMS error is {stable(cell[(c, first)]['late_rms'])} m" for c in lc)
            + ".")
    parts += _boundary_paragraphs(maps, primary, table1_rows, latency_key)

    gap = classifier_gap(list(maps.values()))
    if gap["max_stable"] is not None and gap["min_limit_cycle"] is not None:
        parts.append(
            f"The classifier's saturation threshold ({100 * SATURATION_LIMIT_CYCLE:.0f} % of "
            f"the late window) sits in a wide gap: the most saturated stable point is at "
            f"{stable(100 * gap['max_stable'])} %, the least saturated limit cycle at "
            f"{stable(100 * gap['min_limit_cycle'])} %; {gap['near_threshold']} of "
            f"{gap['n']} points lie within a factor 2 of the threshold.")

    parts.append(
        f"The MCE ({mce.params.get('n_trials')} trials per controller, seed "
        f"{mce.params.get('seed')}, the same draws at every limit) finds these minima and "
        "arg-min kψ:\n\n" + mce_minima_table(mce).rstrip("\n"))
    return "\n\n".join(parts) + "\n"


def c4_markdown(study: Mapping[str, Any]) -> str:
    """The C4 variants table and a generated paragraph."""
    costs, gains, verdicts, retune = (study[k] for k in ("costs", "gains", "verdicts",
                                                          "retune"))
    others = study["others"]
    params = study.get("params", {})
    rows = []
    for gs, table in costs.items():
        for v, e in table.items():
            g = gains[gs][v]
            vd = verdicts[gs][v]
            ratio = vd["c4_over_c3_curvature"]
            rows.append([
                v, gs, f"{g['kx']:.2f}, {g['ky']:.2f}",
                f"{e['sinusoid']['axle']:.3f} / {e['sinusoid']['point']:.3f}",
                f"{e['curvature']['sum']['axle']:.3f} / {e['curvature']['sum']['point']:.3f}",
                f"{vd['sinusoid_rank']}, {vd['curvature_rank']}",
                "" if ratio is None else f"{ratio:.2f}"])
    table = markdown_table(["variant", "gains", "kx, ky", "sinusoid axle / point a",
                            "curvature axle / point a",
                            "C4 rank sinusoid, curvature (6 = worst)", "C4/C3 curvature"],
                           rows).rstrip("\n")
    exp = params.get("experiments", {})
    rt = params.get("retune", {})
    interior = [v for v, r in retune.items() if not r["at_bound"]]
    edge = [v for v, r in retune.items() if r["at_bound"]]
    worst_all = all(vd["c4_worst_sinusoid"] and vd["c4_worst_curvature"]
                    for t in verdicts.values() for vd in t.values())
    ratios = [vd["c4_over_c3_curvature"] for t in verdicts.values() for vd in t.values()
              if vd["c4_over_c3_curvature"] is not None]
    best_v = min(((gs, v) for gs in costs for v in costs[gs]),
                 key=lambda p: costs[p[0]][p[1]]["curvature"]["sum"]["axle"])
    others_txt = ", ".join(f"{c} {stable(o['sinusoid'])} / {stable(o['curvature'])}"
                           for c, o in others.items())
    base = costs.get("mce", next(iter(costs.values())))
    cur = base.get("current")
    change = []
    if cur is not None:
        for v, e in base.items():
            if v == "current":
                continue
            ds = e["sinusoid"]["axle"] / cur["sinusoid"]["axle"] - 1.0
            dc = e["curvature"]["sum"]["axle"] / cur["curvature"]["sum"]["axle"] - 1.0
            change.append(f"{v} {stable(100 * ds, sign=True)} % / {stable(100 * dc, sign=True)} %")
        if "retuned" in costs and "current" in costs["retuned"]:
            e = costs["retuned"]["current"]
            ds = e["sinusoid"]["axle"] / cur["sinusoid"]["axle"] - 1.0
            dc = e["curvature"]["sum"]["axle"] / cur["curvature"]["sum"]["axle"] - 1.0
            change.append(f"current with re-tuned gains {stable(100 * ds, sign=True)} % / "
                          f"{stable(100 * dc, sign=True)} %")
    para = [
        f"Plant of the experiments: {exp.get('plant')} with options "
        f"{exp.get('plant_options') or 'none'} (no odometry: the noise-free case). The "
        f"re-tuning MCE ({rt.get('n_trials')} trials, seed {rt.get('seed')}, box "
        f"({rt.get('bounds', [None, None])[0]:g}, {rt.get('bounds', [None, None])[1]:g}) for "
        f"kx and ky, on the Section 4 setting) finds an interior arg-min (below "
        f"{100 * rt.get('at_bound_fraction', 0.95):.0f} % of the bound) for "
        f"{', '.join(interior) if interior else 'no variant'}"
        + (f", at the bound for {', '.join(edge)}" if edge else "") + ".",
        "Change of C4's axle-centre cost against the current variant with its MCE gains "
        "(sinusoid / curvature sum): " + "; ".join(change) + ".",
        "Costs of the other controllers at their MCE gains (sinusoid / curvature sum): "
        + others_txt + ".",
        ("C4 stays the highest-cost controller of the six in every variant and gain set; "
         if worst_all else "C4 is not the highest-cost controller in every variant; ")
        + f"the lowest C4 curvature cost is the {best_v[1]} variant with {best_v[0]} gains "
        f"({stable(costs[best_v[0]][best_v[1]]['curvature']['sum']['axle'])}); C4/C3 on the "
        f"curvature sum ranges from {stable(min(ratios))} to {stable(max(ratios))}.",
    ]
    return table + "\n\n" + "\n\n".join(para) + "\n"


# ------------------------------------------------------------ MCE over start pose × plant
def _cost_text(v: float) -> str:
    return f"{v:.4f}" if v >= 0.01 else f"{v:.1e}"


def _lowest_cell(cell: GridCell) -> str:
    if cell.lowest_decided:
        return cell.lowest
    return f"{Relation.EQUAL}: {', '.join([cell.lowest, *cell.equal])}"


def _table1_cell(cell: GridCell) -> str:
    t1 = cell.table1
    if t1 is None:
        return "—"
    r = " / ".join(f"{t1['ratios'][c]:.2g}" for c in paper.INTERPOLATION)
    if not t1["all_reachable"]:
        return f"not reachable (×{r})"
    return f"reachable (×{r}); ordering {t1['ordering']}"


def mce_grid_table(grid: MCEGrid) -> str:
    """The MCE-map table: minima per cell, the lowest controller, Table 1 beside."""
    header = ["start pose", "plant", *(f"{c} min CΦ" for c in grid.controllers), "lowest",
              "Table 1 (C1 / C2 / C3 ours ÷ paper)"]
    rows = [[cell_(p), cell_(q), *(_cost_text(c.min_cost(k)) for k in grid.controllers),
             cell_(_lowest_cell(c)), cell_(_table1_cell(c))]
            for (p, q), c in grid.cells.items()]
    return markdown_table(header, rows)


def _where(cells: Sequence[GridCell]) -> str:
    return "; ".join(f"{c.pose} on {c.plant}" for c in cells) if cells else "no cell"


def mce_grid_markdown(grid: MCEGrid) -> str:
    """The generated table and paragraphs of the MCE over start pose × plant.

    Says in which cells Table 1's magnitudes are reachable (each of C1–C3's minima within
    the grid's reach factor of Table 1's value) and whether Table 1's ordering
    C3 < C2 < C1 is then reproduced under the criteria's interval rule; every number and
    every verdict word from ``grid`` (the words are the engine's).
    """
    prm = grid.params
    rule = prm.get("interval_rule", {})
    f = float(prm.get("reach_factor", 2.0))
    t1 = prm.get("table1", {})
    cells = list(grid.cells.values())
    with_t1 = [c for c in cells if c.table1 is not None]
    parts = [
        f"One MCE per cell: {prm.get('n_trials')} trials per controller, seed "
        f"{prm.get('seed')}, the same gain draws in every cell (C1–C3 share theirs, trial "
        f"by trial); the {prm.get('reference', {}).get('name', 'reference')} reference, "
        f"T = {prm.get('T')} s, tf = {prm.get('tf')} s; {len(grid.poses)} start poses × "
        f"{len(grid.plants)} plants ({', '.join(grid.plants)}). Two minima are equal when "
        f"their difference lies within the margin, the larger of "
        f"{100 * rule.get('rel_min', 0.01):g} % and the cost of "
        f"{1000 * rule.get('floor_rms', 0.001):g} mm of RMS error (the criteria's interval "
        "rule; one MCE per cell: no interval, the point difference decides).\n\n"
        + mce_grid_table(grid).rstrip("\n")]
    if with_t1:
        reach = [c for c in with_t1 if c.table1["all_reachable"]]
        parts.append(
            f"Table 1's magnitudes — each of C1, C2, C3's minima within a factor {f:g} of "
            + ", ".join(f"{t1[c]:g}" for c in paper.INTERPOLATION if c in t1)
            + f" — are reachable in {len(reach)} of {len(with_t1)} cells: {_where(reach)}.")
        R, N, U = Outcome.REPRODUCED, Outcome.NOT_REPRODUCED, Outcome.UNDECIDED_HERE

        def tally(cs, key="ordering"):
            n = {o: sum(Outcome(c.table1[key]) == o for c in cs) for o in (R, N, U)}
            return f"{R} in {n[R]}, {N} in {n[N]} and {U} in {n[U]}"

        if reach:
            txt = ["There the engine's verdict on C3 < C2 < C1 (interval rule) is "
                   + tally(reach)]
            for c in reach:
                comps = "; ".join(f"{v['a']} against {v['b']}: {v['reason']}"
                                  for v in c.table1["comparisons"])
                txt.append(f"{c.pose} on {c.plant} (C1 / C2 / C3 = "
                           + " / ".join(stable(c.min_cost(k)) for k in paper.INTERPOLATION)
                           + f", ordering {Outcome(c.table1['ordering'])}) — {comps}")
            parts.append(". ".join(txt) + ".")
        holds = [c for c in with_t1 if Outcome(c.table1["ordering"]) == R]
        parts.append(
            f"Over the whole grid the minima stand as C3 < C2 < C1 (both steps decided) in "
            f"{len(holds)} of {len(with_t1)} cells ({_where(holds)}); over all "
            f"{len(with_t1)} cells the verdict is " + tally(with_t1) + ".")
        pk = [c for c in with_t1 if c.table1.get("ordering_paired") is not None]
        if pk:
            parts.append(
                "Paired over all trials (the same gains for C1–C3; the mean cost over the "
                "box, with its 95 % interval — a statement about the box, not the minima) "
                "the verdict on C3 < C2 < C1 is " + tally(pk, "ordering_paired")
                + f" of {len(pk)} cells.")
    decided = [c for c in cells if c.lowest_decided]
    parts.append(
        f"One controller is lowest under the interval rule in {len(decided)} of "
        f"{len(cells)} cells (" + ("; ".join(f"{c.lowest} at {c.pose} on {c.plant}"
                                             for c in decided) or "none")
        + "); in the others the lowest minimum is equal to at least one other "
        "controller's.")
    if with_t1:
        edge = [c for c in with_t1 for k in paper.INTERPOLATION if c.minima[k]["at_edge"]]
        count: dict[str, int] = {}
        for c in with_t1:
            for k in paper.INTERPOLATION:
                for g in c.minima[k]["at_edge"]:
                    name = f"{g.replace('kpsi', 'kψ')} of {k}"
                    count[name] = count.get(name, 0) + 1
        parts.append(
            f"{len(edge)} of the {3 * len(with_t1)} arg-mins of C1–C3 have a gain above "
            f"{100 * float(prm.get('at_edge', 0.95)):.0f} % of the box's upper bound"
            + (" (cells per gain: " + ", ".join(f"{g} {n}" for g, n in sorted(count.items()))
               + ")" if count else "") + ": there the box's edge, not an interior optimum, "
            "gives the minimum.")
    return "\n\n".join(parts) + "\n"


def mce_grid_vs_mce_markdown(grid: MCEGrid, summary: Mapping[str, Any],
                             pose: str = "Section 5.1 (0, 0, 0)",
                             plant: str = "mobilesim") -> str:
    """The sentence that sets the grid's cell at the MCE chapter's start pose and plant
    beside that chapter's MCE (``summary``: ``mce_paper_summary.json``): the two are
    searches of different sizes (the grid's ``n_trials`` against the chapter's), so their
    minima differ; every number from the two results. Empty when the grid has no such
    cell."""
    from ..plotting.robot import plant_label

    if (pose, plant) not in grid.cells:
        return ""
    cell = grid.cells[(pose, plant)]
    best = summary.get("best", {})
    ctrl = [c for c in paper.INTERPOLATION if c in best and c in grid.controllers]
    if not ctrl:
        return ""
    n_ch = {int(best[c].get("n_trials", 0)) for c in ctrl}
    n_ch_text = (f"{next(iter(n_ch)):,}" if len(n_ch) == 1
                 else "/".join(f"{int(best[c]['n_trials']):,}" for c in ctrl))
    n_grid = int(grid.params.get("n_trials", 0))
    pairs = "; ".join(f"{c} {cell.min_cost(c):.4f} here against {float(best[c]['cost']):.4f} "
                      "there" for c in ctrl)
    same = "the same size as" if {n_grid} == n_ch else "a different size from"
    return (f"The grid's cells run {n_grid:,} trials per controller, {same} the MCE of "
            f"chapter {{doc}}`monte_carlo` ({n_ch_text} trials), so their minima are those "
            f"of {'the same' if {n_grid} == n_ch else 'another'} search and need not be the "
            f"same numbers at the same pose and plant. At the {pose} start on the "
            f"{plant_label(plant)} plant, the minima CΦ are: {pairs}.\n")

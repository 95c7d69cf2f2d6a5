"""A user's controller beside C1–C6: where it stands against the paper's comparison claims.

Whether "C3 lowest" holds without and with the user's controller is judged by the
criteria's interval rule (:class:`wmrcore.outcome.IntervalRule`, read through
:meth:`~wmrcore.outcome.IntervalRule.lowest`) on one cost per controller — an ensemble
mean or an MCE minimum, so one value each: the point difference against the margin.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from ..outcome import IntervalRule
from ..paper import CONTROLLERS as ALL
from ..reporting import cell as _cell
from ..reporting import markdown_table
from .registry import COMPARISON, INTERPOLATION

__all__ = ["controller_comparison", "comparison_markdown", "entry_costs"]

#: Cost fields that only exist where the plant has odometry; elsewhere (e.g. a rerun on the
#: kinematic plant) the plain ``cost`` stands in for them.
_NOISE_FIELDS = ("cost_mean", "cost_noise_free")


def _cost(entry: Any, key: str) -> float | None:
    """A cost from an entry that is a number or a mapping holding ``key``."""
    if entry is None:
        return None
    if isinstance(entry, Mapping):
        if key in _NOISE_FIELDS and key not in entry:
            key = "cost"
        v = entry.get(key)
        return None if v is None else float(v)
    return float(entry)


def entry_costs(table: Mapping[str, Any], key: str | None, cost_key: str,
                only: Sequence[str] | None = ALL) -> dict[str, float]:
    """Controller → cost from one gain set (``key``: a sub-key such as "sum" or None).

    ``only``: the controllers kept (default C1–C6: controllers of a user's own never
    change a verdict); ``None`` keeps every controller.
    """
    out = {}
    for c, entry in table.items():
        if only is not None and c not in only:
            continue
        if key is not None:
            if not isinstance(entry, Mapping) or key not in entry:
                continue
            entry = entry[key]
        v = _cost(entry, cost_key)
        if v is not None and math.isfinite(v):
            out[c] = v
    return out


#: The comparison claims of the paper that a further controller can be set against:
#: (experiment, claim id in ``data/paper/claims.json``, the paper's statement).
_COMPARISON_CLAIMS = (
    ("mce", "mce_ordering", "C3's MCE minimum the lowest (C3 < C2 < C1; Section 4.2, Fig. 5)"),
    ("sinusoid", "sinusoid_c3_lowest", "C3 lowest on the sinusoid (Section 5.1, Fig. 8)"),
    ("curvature", "curvature_c3_lowest",
     "C3 lowest on the curvature test, summed (Section 5.2, Fig. 14)"),
)


def controller_comparison(name: str, *, mce: Mapping[str, float] | None = None,
                          sinusoid: Mapping[str, Any] | None = None,
                          curvature: Mapping[str, Any] | None = None,
                          cost_key: str = "cost_mean",
                          durations: Mapping[str, float] | None = None,
                          rule: IntervalRule | None = None) -> list[dict[str, Any]]:
    """Rows that set a controller of one's own against the paper's comparison claims.

    The claims table judges the paper's six controllers only (a further controller never
    changes a verdict); these rows say, for each experiment, where the controller ``name``
    stands beside C1–C6 and whether the paper's claim about C3 would survive its arrival.

    Parameters
    ----------
    name : str
        The controller's name as a key of the inputs.
    mce : mapping controller → float, optional
        The MCE's minimum cost of each controller (``MCEResult.min_cost``).
    sinusoid : mapping controller → cost entry, optional
        One cost per controller: a number, or a mapping holding ``cost_key`` (e.g. the
        ensemble means of :func:`wmrcore.experiments.summaries`).
    curvature : mapping controller → {radius / "sum": cost entry}, optional
        The same per circle; the summed cost (``"sum"``) is compared.
    cost_key : str
        Which cost of an entry to compare (default ``"cost_mean"``, the mean over the
        odometry-noise ensemble, as the claims table; ``"cost"`` where the plant has no
        odometry).
    durations : mapping experiment → float, optional
        The integration time of each experiment's costs [s] (``"mce"``, ``"sinusoid"``,
        ``"curvature"``: the summed laps), which turns the rule's 1 mm RMS floor into a
        cost; an experiment without one is judged on the relative threshold alone (the
        rule with ``floor_rms = 0``), and its row says so (``floor``).
    rule : IntervalRule, optional
        Default: the rule of the criteria in force
        (:func:`wmrcore.claims.versions.live_rule`).

    Returns
    -------
    list of dict
        One row per experiment given: ``experiment``, ``claim`` (id), ``paper`` (the
        claim), ``cost`` (the controller's), ``cost_C3``, ``ratio_to_C3``,
        ``best_interpolation`` / ``best_comparison`` (name, cost) among C1–C3 / C4–C6,
        ``rank`` (1 = lowest mean, descriptive) among ``n`` controllers, ``vs_C3`` (the
        rule's :class:`~wmrcore.outcome.Relation` of the controller against C3),
        ``claim_holds_without`` (the rule's :class:`~wmrcore.outcome.Outcome` of "C3
        lowest" among the others, the paper's reading before the controller joins; None
        when C3 is the only other),
        ``claim_survives`` (the same with it) and ``floor`` (whether the 1 mm floor
        applied).

    Raises
    ------
    ValueError
        If no input is given, or ``name`` or C3 is absent from one that is.
    """
    given = {"mce": (mce, None), "sinusoid": (sinusoid, None), "curvature": (curvature, "sum")}
    if all(v[0] is None for v in given.values()):
        raise ValueError("controller_comparison needs at least one of mce, sinusoid, "
                         "curvature")
    if rule is None:
        from .versions import live_rule

        rule = live_rule()
    rows = []
    for exp, claim_id, paper in _COMPARISON_CLAIMS:
        table, key = given[exp]
        if table is None:
            continue
        costs = entry_costs(table, key, cost_key, only=None)     # MCE minima: plain numbers
        for need in (name, "C3"):
            if need not in costs:
                raise ValueError(f"{exp}: no finite cost for controller {need!r} "
                                 f"(have {', '.join(costs) or 'none'})")
        order = sorted(costs, key=costs.get)
        dur = (durations or {}).get(exp)
        r = rule if dur is not None else replace(rule, floor_rms=0.0)
        kw = {"duration": float(dur) if dur is not None else 1.0}
        vals = {k: [v] for k, v in costs.items()}
        without = {k: v for k, v in vals.items() if k != name}
        bi = min((c for c in INTERPOLATION if c in costs), key=costs.get)
        comp = [c for c in COMPARISON if c in costs]
        bc = min(comp, key=costs.get) if comp else None
        rows.append({
            "experiment": exp, "claim": claim_id, "paper": paper,
            "cost": costs[name], "cost_C3": costs["C3"],
            "ratio_to_C3": costs[name] / costs["C3"],
            "best_interpolation": [bi, costs[bi]],
            "best_comparison": [bc, costs[bc]] if bc else None,
            "rank": order.index(name) + 1, "n": len(order),
            "vs_C3": r.compare(vals[name], vals["C3"], a=name, b="C3", **kw).relation,
            "claim_holds_without": (r.lowest(without, "C3", **kw)[0] if len(without) > 1
                                    else None),
            "claim_survives": r.lowest(vals, "C3", **kw)[0],
            "floor": dur is not None,
        })
    return rows


def comparison_markdown(rows: Sequence[Mapping[str, Any]], name: str) -> str:
    """The rows of :func:`controller_comparison` as a Markdown table."""
    header = ["Experiment", "Paper's claim", name, "C3", f"{name} / C3", f"rank of {name}",
              f"claim without {name}", f"claim with {name}"]
    rows = [[_cell(x) for x in (
        r["experiment"], r["paper"], f"{r['cost']:.3f}", f"{r['cost_C3']:.3f}",
        f"{r['ratio_to_C3']:.3f}", f"{r['rank']} of {r['n']}",
        str(r["claim_holds_without"] or "—"), str(r["claim_survives"]))] for r in rows]
    return markdown_table([_cell(h) for h in header], rows)



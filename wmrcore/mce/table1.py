"""Table 1 of the paper beside the MCE's result, and the ordering C3 < C2 < C1 it shows."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import paper as _paper
from ..outcome import IntervalRule
from ..reporting import markdown_table
from .experiment import MCEResult
from .theorem1 import failure_probability, sample_size

__all__ = ["paper_table1", "table1_row_gains", "table1_comparison", "table1_markdown",
           "PAPER_ORDER", "minima_ordering", "findings_markdown"]


def paper_table1(path: str | Path | None = None) -> dict[str, Any]:
    """The paper's Table 1 (``data/paper/table1.json``): costs, gains, δ, ε, N, source."""
    return _paper.table1_raw(path)


def table1_row_gains(controller: str) -> dict[str, float]:
    """Table 1's gains of C1, C2 or C3 as printed."""
    t = paper_table1()["controllers"]
    if controller not in t:
        raise ValueError(f"Table 1 lists only {', '.join(t)}, not {controller!r}")
    return dict(t[controller]["gains"])


def table1_comparison(result: MCEResult, table1_costs: Mapping[str, float] | None = None,
                      paper: Mapping[str, Any] | None = None) -> list[dict[str, Any]]:
    """Table 1 reproduced beside the paper's values, per controller of Table 1 in ``result``.

    Each entry: controller, paper_cost, cost, difference (ours − paper), ratio, paper_gains,
    gains, and (if given) table1_gains_cost — our cost with Table 1's gains as printed.
    """
    paper = paper or paper_table1()
    out = []
    for c, p in paper["controllers"].items():
        if c not in result.controllers:
            continue
        e = {"controller": c, "paper_cost": float(p["cost"]), "cost": result.min_cost(c),
             "paper_gains": dict(p["gains"]), "gains": result.best_gains(c)}
        e["difference"] = e["cost"] - e["paper_cost"]
        e["ratio"] = e["cost"] / e["paper_cost"]
        if table1_costs is not None and c in table1_costs:
            e["table1_gains_cost"] = float(table1_costs[c])
        out.append(e)
    return out


def table1_markdown(comparison: Sequence[Mapping[str, Any]]) -> str:
    """Markdown of :func:`table1_comparison` (the chapter includes it as table1.md)."""
    header = ["Controller", "paper CΦ", "ours CΦ", "ours − paper", "paper gains",
              "our gains (MCE arg-min)"]
    with_t1 = all("table1_gains_cost" in e for e in comparison)
    if with_t1:
        header.append("ours CΦ with Table 1's gains")
    rows = []
    for e in comparison:
        r = [e["controller"], f"{e['paper_cost']:.3f}", f"{e['cost']:.3f}",
             f"{e['difference']:+.3f}", _gains_text(e["paper_gains"]), _gains_text(e["gains"])]
        if with_t1:
            r.append(f"{e['table1_gains_cost']:.3f}")
        rows.append(r)
    return markdown_table(header, rows)


#: The paper's ordering of the MCE minima (Section 4.2, Fig. 5), lowest first.
PAPER_ORDER: tuple[str, ...] = ("C3", "C2", "C1")


def minima_ordering(result: MCEResult, rule: IntervalRule | None = None
                    ) -> dict[str, Any]:
    """The ordering of one MCE's minima, and the engine's verdict on the paper's
    C3 < C2 < C1 in this one run.

    The minima of one run (one seed) are compared by the interval rule of the criteria
    (:meth:`wmrcore.outcome.IntervalRule.chain`: one value each, so the point difference
    against the margin of 1 % or 1 mm RMS); the claims chapter judges the ordering over
    repeated MCEs (claim ``mce_ordering``, :mod:`wmrcore.claims`).

    Returns
    -------
    dict
        ``order``: every controller of ``result``, lowest minimum first (descriptive);
        ``interpolation``: C1–C3 in that order; ``comparisons``: C3 vs C2 and C2 vs C1
        (:class:`~wmrcore.outcome.Comparison`); ``verdict``: the rule's
        :class:`~wmrcore.outcome.Outcome` on the chain, ``None`` if ``result`` lacks one
        of C1–C3.
    """
    rule = rule or IntervalRule()
    order = sorted(result.controllers, key=result.min_cost)
    sub = [c for c in order if c in PAPER_ORDER]
    verdict, comps = None, []
    if len(sub) == len(PAPER_ORDER):
        verdict, comps = rule.chain({c: [result.min_cost(c)] for c in PAPER_ORDER},
                                    PAPER_ORDER, duration=float(result.params["tf"]))
    return {"order": order, "interpolation": sub, "comparisons": comps, "verdict": verdict}


def _gains_text(g: Mapping[str, float]) -> str:
    return ", ".join(f"{k.replace('kpsi', 'kψ')} = {v:.2f}" for k, v in g.items())


def findings_markdown(result: MCEResult, paper: Mapping[str, Any],
                      table1_costs: Mapping[str, float] | None = None) -> str:
    """The MCE's findings as a Markdown list (the chapter includes it as mce_findings.md).

    Eq. 20's ``N`` at the paper's δ, ε and the δ its ``N`` guarantees; each controller's
    minimum (trial, gains) and median; the fractions of C2's trials below C1's minimum and
    of C3's below C2's (Section 4.2); the costs with Table 1's gains as printed
    (``table1_costs``); the ranking of the minima and :func:`minima_ordering`'s verdict.
    """
    n_eq20 = sample_size(paper["delta"], paper["eps"])
    delta_n = failure_probability(paper["n_trials"], paper["eps"])
    lines = [
        f"- Eq. 20 at δ = {paper['delta']}, ε = {paper['eps']} gives N = {n_eq20}; "
        f"the paper's N = {paper['n_trials']} guarantees δ = {delta_n:.5f}.",
    ]
    best = result.best()
    for c in result.controllers:
        b = best[c]
        lines.append(f"- {c}: minimum CΦ = {b['cost']:.4f} (trial {b['trial']}; "
                     f"{_gains_text(b['gains'])}); median over the trials "
                     f"{float(np.median(result.costs[c])):.4f}.")
    if {"C1", "C2"} <= set(result.controllers):
        f32 = (result.fraction_below("C3", "C2") if "C3" in result.controllers
               else float("nan"))
        lines.append(f"- Fraction of C2's trials below C1's minimum (Section 4.2: \"in general "
                     f"all\"): {result.fraction_below('C2', 'C1'):.3f}; of C3's below C2's "
                     f"minimum: {f32:.3f}.")
    paper_min = {c: v["cost"] for c, v in paper["controllers"].items()}
    for c, v in (table1_costs or {}).items():
        lines.append(f"- {c} with Table 1's gains as printed: CΦ = {v:.4f} "
                     f"(paper: {paper_min[c]:.3f}).")
    o = minima_ordering(result)
    lines.append("- Ranking of the minima, lowest first (descriptive, one run): "
                 + " < ".join(o["order"]) + ".")
    if o["verdict"] is not None:
        lines.append(f"- The paper's {' < '.join(PAPER_ORDER)}, judged in this one run by the "
                     "interval rule of the claims (margin: 1 % or 1 mm RMS): "
                     + "; ".join(f"{c.a} vs {c.b} {c.relation}" for c in o["comparisons"])
                     + f" — {o['verdict']} in this run (over repeated MCEs: chapter "
                     "*What reproduced*, claim *MCE ordering*).")
    return "\n".join(lines) + "\n"

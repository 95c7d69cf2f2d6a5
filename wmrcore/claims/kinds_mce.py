"""Criterion kinds of the Monte Carlo experiment (Section 4, Table 1, eq. 20).

The paired ones compare controllers over the same gain draws (one MCE) or over repeated
MCEs (one pair per MCE seed), read by the interval rule
(:class:`wmrcore.outcome.IntervalRule`).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from .. import paper, store
from ..mce.theorem1 import sample_size
from ..outcome import IntervalRule, Outcome, Relation, combine
from .engine import Criterion
from .evidence import Reading
from .evidence_checks import (
    FractionEvidence,
    GainsRow,
    SampleSizeEvidence,
    Table1GainsEvidence,
    Table1MinimaEvidence,
)
from .evidence_orderings import MCEPairedEvidence, SeedOrderingEvidence
from .inputs import Inputs

__all__ = ["Table1Minima", "Table1GainsCost", "FractionBelowMin", "MCEPaired",
           "SeedOrderingPaired", "SampleSize", "mce_duration", "mce_trials"]


def _holds(ok: bool) -> Outcome:
    return Outcome.REPRODUCED if ok else Outcome.NOT_REPRODUCED


def mce_duration(inp: Inputs, name: str) -> float:
    """``tf`` [s] of an MCE result file, from its provenance record."""
    prov = store.read_json(inp.path(name).with_name(name + ".provenance.json"))
    return float(prov["parameters"]["tf"])


def mce_trials(inp: Inputs, name: str) -> dict[str, dict[int, tuple[tuple, float]]]:
    """``{controller: {trial: (gains, cost)}}`` of an MCE trial table."""
    header, rows = inp.table(name)
    for col in ("controller", "trial", "cost"):
        if col not in header:
            raise ValueError(f"{name} has no column {col!r} (columns: {', '.join(header)})")
    jc, jt, jv = header.index("controller"), header.index("trial"), header.index("cost")
    gcols = [i for i, h in enumerate(header) if h not in ("controller", "trial", "cost")]
    out: dict[str, dict[int, tuple[tuple, float]]] = {}
    for r in rows:
        g = tuple(r[i] for i in gcols if r[i] != "")
        out.setdefault(r[jc], {})[int(r[jt])] = (g, float(r[jv]))
    return out


class Table1Minima(Criterion):
    """Table 1's minimum costs: every minimum within ``rel_tol`` of the paper (reproduced),
    else the ratios to C1 within it (partly), else not reproduced."""

    kind: ClassVar[str] = "table1_minima"

    def judge(self, inp: Inputs, rule: IntervalRule) -> Table1MinimaEvidence:
        c = self.spec
        best = inp.json("mce_best.json")
        pv = c.get("paper_values") or dict(paper.table1().cost)
        missing = [k for k in pv if k not in best]
        if missing:
            raise ValueError(f"mce_best.json lacks controller(s) {', '.join(missing)}")
        ours = {k: float(best[k]["cost"]) for k in pv}
        tol = float(c["criterion"]["rel_tol"])
        absolute = all(abs(ours[k] / pv[k] - 1.0) <= tol for k in pv)
        ratios = all(abs((ours[k] / ours["C1"]) / (pv[k] / pv["C1"]) - 1.0) <= tol
                     for k in pv if k != "C1")
        # the qualitative part: the ratios (or every minimum) hold; the number: the minima
        verdict = combine([_holds(absolute or ratios)], number=[_holds(absolute)])
        return Table1MinimaEvidence(self.says, verdict, ours, {k: float(v) for k, v in
                                                               pv.items()}, tol)


class Table1GainsCost(Criterion):
    """The cost at Table 1's gains on the MCE's own setting within ``rel_tol`` of our
    minimum."""

    kind: ClassVar[str] = "table1_gains_cost"

    def judge(self, inp: Inputs, rule: IntervalRule) -> Table1GainsEvidence:
        c = self.spec
        data = inp.json(c["inputs"][0])
        rep = inp.json(c["inputs"][1])
        tol = float(c["criterion"]["rel_tol"])
        comp = {e["controller"]: e for e in data["table1_comparison"]}
        rows = []
        for k in paper.INTERPOLATION:
            if k not in comp or "table1_gains_cost" not in comp[k]:
                raise ValueError(f"{c['inputs'][0]} lacks the cost at Table 1's gains of {k}")
            rows.append(GainsRow(k, float(comp[k]["table1_gains_cost"]), float(comp[k]["cost"]),
                                 {g: (float(s["q05"]), float(s["q95"]))
                                  for g, s in rep[k]["gains"].items()}))
        verdict = combine([_holds(r.rel <= tol) for r in rows])
        return Table1GainsEvidence(self.says, verdict, tuple(rows), tol)


class FractionBelowMin(Criterion):
    """"In general all" of ``a``'s trials below ``b``'s minimum, by the rule's thresholds."""

    kind: ClassVar[str] = "fraction_below_min_margin"
    needs = ("controllers",)

    def judge(self, inp: Inputs, rule: IntervalRule) -> FractionEvidence:
        c = self.spec
        (name,) = c["inputs"]
        a, b = c["controllers"]
        trials = mce_trials(inp, name)
        tf = mce_duration(inp, name)
        ca = np.array([v for _, v in trials[a].values()])
        m = min(v for _, v in trials[b].values())
        rms = np.sqrt(2 * ca / tf)
        rms_m = math.sqrt(2 * m / tf)
        under = (ca < m * (1 - rule.rel_min)) & (rms_m - rms >= rule.floor_rms)
        within = (np.abs(ca - m) < rule.rel_min * m) | (np.abs(rms - rms_m) < rule.floor_rms)
        frac, fwithin = float(under.mean()), float(within.mean())
        crit = c["criterion"]
        # the qualitative part: most trials under (undecided when most lie within the
        # thresholds); the full generality ("in general all"): reproduced_at of them
        most = (Outcome.REPRODUCED if frac >= crit["partly_at"] else
                Outcome.UNDECIDED_HERE if fwithin >= 0.5 else Outcome.NOT_REPRODUCED)
        verdict = combine([most], number=[_holds(frac >= crit["reproduced_at"])])
        return FractionEvidence(self.says, verdict, a, b, int(ca.size), float(m), frac,
                                fwithin, rule.rel_min, rule.floor_rms,
                                float(crit["reproduced_at"]), float(crit["partly_at"]))


def _paired_trials(trials: dict, who: str, other: str, name: str
                   ) -> tuple[np.ndarray, np.ndarray]:
    idx = sorted(trials[who])
    if [trials[other][i][0] for i in idx] != [trials[who][i][0] for i in idx]:
        raise ValueError(f"{name}: {who} and {other} do not share their gain draws "
                         "(pairs need common random numbers)")
    return (np.array([trials[who][i][1] for i in idx]),
            np.array([trials[other][i][1] for i in idx]))


class MCEPaired(Criterion):
    """"``controller`` below each of ``others``" over the same gain draws of one MCE."""

    kind: ClassVar[str] = "mce_paired"
    needs = ("controller", "others")

    def judge(self, inp: Inputs, rule: IntervalRule) -> MCEPairedEvidence:
        c = self.spec
        (name,) = c["inputs"]
        trials = mce_trials(inp, name)
        tf = mce_duration(inp, name)
        who = c["controller"]
        vals = {who: None}
        for o in c["others"]:
            vals[who], vals[o] = _paired_trials(trials, who, o, name)
        verdict, comps = rule.lowest(vals, who, others=c["others"], duration=tf)
        reading = Reading("paired", verdict, tuple(comps),
                          {k: float(np.mean(v)) for k, v in vals.items()})
        return MCEPairedEvidence(self.says, verdict, (reading,), Relation.LOWER, who,
                                 tuple(c["others"]))


class SeedOrderingPaired(Criterion):
    """An ordering of the MCE minima, paired over repeated MCEs (one pair per seed)."""

    kind: ClassVar[str] = "seed_ordering_paired"
    needs = ("order",)

    def judge(self, inp: Inputs, rule: IntervalRule) -> SeedOrderingEvidence:
        c = self.spec
        (name,) = c["inputs"]
        header, rows = inp.table(name)
        for col in ("controller", "seed", "min_cost"):
            if col not in header:
                raise ValueError(f"{name} has no column {col!r} (columns: {', '.join(header)})")
        js, jc, jv = header.index("seed"), header.index("controller"), header.index("min_cost")
        by: dict[str, dict[str, float]] = {}
        for r in rows:
            by.setdefault(r[jc], {})[r[js]] = float(r[jv])
        order = list(c["order"])
        seeds_ = sorted(set.intersection(*(set(by[k]) for k in order)), key=int)
        tf = mce_duration(inp, name)
        prov = store.read_json(inp.path(name).with_name(name + ".provenance.json"))
        n_trials = prov["parameters"].get("n_trials")
        vals = {k: [by[k][s] for s in seeds_] for k in order}
        verdict, comps = rule.chain(vals, order, duration=tf)
        reading = Reading("paired", verdict, tuple(comps),
                          {k: float(np.mean(v)) for k, v in vals.items()})
        return SeedOrderingEvidence(self.says, verdict, (reading,), Relation.LOWER,
                                    tuple(order), len(seeds_),
                                    None if n_trials is None else int(n_trials))


class SampleSize(Criterion):
    """Eq. 20's sample size at the paper's δ and ε against the paper's N."""

    kind: ClassVar[str] = "sample_size"
    needs = ("delta", "epsilon", "paper_value")

    def judge(self, inp: Inputs, rule: IntervalRule) -> SampleSizeEvidence:
        d, e, p = self.spec["delta"], self.spec["epsilon"], self.spec["paper_value"]
        n = sample_size(d, e)
        return SampleSizeEvidence(self.says, combine([_holds(n == p)]), int(n), int(p),
                                  float(d), float(e), float((1.0 - e) ** p))

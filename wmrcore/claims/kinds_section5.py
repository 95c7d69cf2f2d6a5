"""Criterion kinds of the robot experiments (Section 5): orderings, groups, oscillation.

Every comparison is paired per odometry-noise member and read by the interval rule
(:class:`wmrcore.outcome.IntervalRule`); its statements (``lowest``, ``group``,
``chain``) combine them (:func:`wmrcore.outcome.combine`).
"""

from __future__ import annotations

from typing import ClassVar

from .. import metrics, paired, paper
from ..outcome import IntervalRule, Outcome, Relation, combine
from .engine import Criterion
from .evidence import Reading
from .evidence_checks import OscillationEvidence, OscillationRow
from .evidence_orderings import (
    GroupEvidence,
    HighestEvidence,
    LowestEvidence,
    OrderEvidence,
    SteadyEvidence,
)
from .inputs import Inputs
from .readings import READINGS, cost_table, paired_kwargs, reading_values

__all__ = ["Lowest", "Highest", "Group", "SteadyGroup", "OrderPaired", "Oscillation"]


def _means(vals: dict) -> dict[str, float]:
    return {k: paired.mean(v) for k, v in vals.items()}


class Lowest(Criterion):
    """"X has the lowest cost": every paired comparison with X decided in X's favour."""

    kind: ClassVar[str] = "lowest"
    needs = ("controller", "experiment", "case")
    highest: ClassVar[bool] = False

    def judge(self, inp: Inputs, rule: IntervalRule) -> LowestEvidence:
        c = self.spec
        t = cost_table(inp, c)
        exp, case, who = c["experiment"], c["case"], c["controller"]
        kw = paired_kwargs(t, exp, case, "cost")
        readings = []
        for rd in READINGS:
            vals, note = reading_values(t, exp, case, rd)
            res, comps = rule.lowest(vals, who, highest=self.highest, **kw)
            readings.append(Reading(rd, res, tuple(comps), _means(vals), note))
        cls = HighestEvidence if self.highest else LowestEvidence
        want = Relation.HIGHER if self.highest else Relation.LOWER
        return cls(self.says, readings[0].outcome, tuple(readings), want, who)


class Highest(Lowest):
    """"X has the highest cost" (C5 worst)."""

    kind: ClassVar[str] = "highest"
    highest: ClassVar[bool] = True


class Group(Criterion):
    """"Every member of ``better`` lower than every member of ``worse``"."""

    kind: ClassVar[str] = "group"
    needs = ("better", "worse", "experiment", "case")

    def judge(self, inp: Inputs, rule: IntervalRule) -> GroupEvidence:
        c = self.spec
        t = cost_table(inp, c)
        kw = paired_kwargs(t, c["experiment"], c["case"], "cost")
        readings = []
        for rd in READINGS:
            vals, note = reading_values(t, c["experiment"], c["case"], rd)
            res, comps = rule.group(vals, c["better"], c["worse"], **kw)
            readings.append(Reading(rd, res, tuple(comps), _means(vals), note))
        return GroupEvidence(self.says, readings[0].outcome, tuple(readings), Relation.LOWER,
                             tuple(c["better"]), tuple(c["worse"]))


class SteadyGroup(Criterion):
    """C1–C3 below C4–C6 in the steady-state RMS error, on every circle."""

    kind: ClassVar[str] = "steady_group"
    needs = ("better", "worse", "experiment", "cases")

    def with_window(self, window: float) -> Criterion:
        return type(self)({**self.spec, "rms_base": f"rms_t{window:g}", "window": window},
                          self.settings)

    def judge(self, inp: Inputs, rule: IntervalRule) -> SteadyEvidence:
        c = self.spec
        t = cost_table(inp, c)
        per = []
        for case in c["cases"]:
            readings = []
            for rd in READINGS:
                vals, note = reading_values(t, c["experiment"], case, rd,
                                            c.get("rms_base", "rms_ss"))
                res, comps = rule.group(vals, c["better"], c["worse"], scale="rms")
                readings.append(Reading(rd, res, tuple(comps), _means(vals), note))
            per.append(tuple(readings))
        verdict = combine([rd[0].outcome for rd in per])
        tube = {case: {k: float(v[0]) for k, v in t.single(
            c["experiment"], case, "mce", "noise_free", "tube_entry_true").items()
            if k in paper.CONTROLLERS} for case in c["cases"]}
        t0 = float(c.get("window", self.settings["steady_state"]["t_start"]))
        return SteadyEvidence(self.says, verdict, tuple(c["better"]), tuple(c["worse"]), t0,
                              tuple(c["cases"]), tuple(per), tube)


class OrderPaired(Criterion):
    """An order effect: ``order[0] < order[1] < …`` in every listed case."""

    kind: ClassVar[str] = "order_paired"
    needs = ("order", "cases")

    def judge(self, inp: Inputs, rule: IntervalRule) -> OrderEvidence:
        c = self.spec
        t = cost_table(inp, c)
        order = list(c["order"])
        comps, exps, means = [], [], {}
        for exp, case in c["cases"]:
            vals, _ = reading_values(t, exp, case, "believed", controllers=order)
            _, link = rule.chain(vals, order, **paired_kwargs(t, exp, case, "cost"))
            comps += link
            exps += [exp] * len(link)
            means.update({f"{k} ({exp})": v for k, v in _means(vals).items()})
        verdict = combine([x.relation for x in comps], want=Relation.LOWER)
        return OrderEvidence(self.says, verdict,
                             (Reading("believed", verdict, tuple(comps), means),),
                             Relation.LOWER, tuple(order), tuple(exps))


class Oscillation(Criterion):
    """"Without unexpected oscillations": commands at a limit and turn-rate variation."""

    kind: ClassVar[str] = "oscillation"
    needs = ("experiment", "case")

    def judge(self, inp: Inputs, rule: IntervalRule) -> OscillationEvidence:
        c = self.spec
        t = cost_table(inp, c)
        crit = self.settings["oscillation"]
        exp, case = c["experiment"], c["case"]
        ref_tv = t.get(exp, case, "mce", "reference", "noise_free", "ref_tv_r")
        rows = []
        for k in [x for x in t.controllers(exp, case, "mce") if x in paper.CONTROLLERS]:
            e = {q: t.get(exp, case, "mce", k, "noise_free", f"effort_{q}")
                 for q in ("r2", "at_limit", "tv_u", "tv_r")}
            ratio = metrics.tv_ratio(e["tv_r"], ref_tv)
            if ratio is None:
                raise ValueError(f"{exp}/{case}: the oscillation test compares the command's "
                                 "turn rate with the reference's, which is constant here")
            ok = e["at_limit"] <= crit["max_at_limit"] and ratio <= crit["max_tv_ratio"]
            rows.append(OscillationRow(k, e["r2"], e["at_limit"], e["tv_u"], e["tv_r"], ratio,
                                       Outcome.REPRODUCED if ok else Outcome.NOT_REPRODUCED))
        verdict = combine([r.outcome for r in rows])
        return OscillationEvidence(self.says, verdict, tuple(rows), ref_tv,
                                   float(crit["t_start"]), float(crit["max_at_limit"]),
                                   float(crit["max_tv_ratio"]))

"""Criterion kinds of claims that state a size: C4/C3 and C6/C3 ratios, "improved up to 20 %".

Each is judged in two parts (criteria v3 and its erratum v3.1,
:mod:`wmrcore.claims.evidence_sizes`): the direction — the paired cost comparison of the
two controllers under the interval rule — and the number — the interval of the measured
size against the claim's band(s) (:meth:`wmrcore.outcome.IntervalRule.size`); the one
:func:`wmrcore.outcome.combine` joins them.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from .. import paired, paper
from ..outcome import IntervalRule, Relation, combine
from .engine import Criterion
from .evidence_sizes import (
    ImprovementEvidence,
    ImprovementPart,
    LiteralReading,
    RatioEvidence,
    SizeReading,
)
from .inputs import Inputs
from .readings import READINGS, cost_table, other_cases, paired_kwargs, reading_values

__all__ = ["RatioBand", "ImprovementBand"]


def _size_claim(rule: IntervalRule, direction: Any, want: Relation, interval: tuple,
                bands: list[tuple[float, float]]) -> tuple[tuple[Relation, ...], Any]:
    """The size against the bands, and the claim's verdict (direction, then number)."""
    size = rule.size(interval, bands)
    number = combine(size, want=Relation.EQUAL, need="any")
    return size, combine([direction.relation], want=want, number=[number])


class RatioBand(Criterion):
    """A cost ratio (mean of the per-member ratios) against its target(s) ± band, with its
    direction."""

    kind: ClassVar[str] = "ratio_band"
    needs = ("numerator", "denominator", "targets", "band", "experiment", "case")

    def judge(self, inp: Inputs, rule: IntervalRule) -> RatioEvidence:
        c = self.spec
        t = cost_table(inp, c)
        num, den, band = c["numerator"], c["denominator"], float(c["band"])
        exp, case = c["experiment"], c["case"]
        targets = {k: float(v) for k, v in c["targets"].items()}
        bands = [(tg, band) for tg in targets.values()]
        want = Relation.HIGHER if min(targets.values()) > 1 else Relation.LOWER
        kw = paired_kwargs(t, exp, case, "cost")
        readings = []
        for rd in READINGS:
            for point in ("axle", "control_point") if num == "C4" else ("axle",):
                vals, note = reading_values(t, exp, case, rd, "cost", [den])
                nv, _ = reading_values(t, exp, case, rd, "cost" if point == "axle" else
                                       "cost_control_point", [num])
                a, b = nv[num], vals[den]
                m, ci = paired.mean_interval(a / b, rule.level)
                direction = rule.compare(a, b, a=num, b=den, **kw)
                size, verdict = _size_claim(rule, direction, want, ci or (m, m), bands)
                readings.append(SizeReading(f"{rd}/{point}", m, ci, direction, size, verdict,
                                            note))
        per_case = {}
        for k in other_cases(t, exp, case):
            vals, _ = reading_values(t, exp, k, "believed", "cost", [num, den])
            per_case[k] = paired.mean_interval(vals[num] / vals[den], rule.level)
        literal = None
        if "literal_reading" in c:
            lit, p = c["literal_reading"], readings[0]
            literal = LiteralReading(lit["label"], float(lit["target"]), band, rule.size(
                p.interval or (p.value, p.value), [(float(lit["target"]), band)])[0])
        return RatioEvidence(self.says, readings[0].outcome, num, den, targets, band, want,
                             tuple(readings), per_case, literal)


class ImprovementBand(Criterion):
    """"Improved up to X %": per experiment the mean of the per-member RMS improvement
    ``1 − sqrt(CΦ_a / CΦ_b)`` of the best interpolation controller over the best
    comparison controller, with its direction, against ``target ± band``; one experiment
    in which it holds suffices."""

    kind: ClassVar[str] = "improvement_band"
    needs = ("target", "band")

    def judge(self, inp: Inputs, rule: IntervalRule) -> ImprovementEvidence:
        c = self.spec
        target, band = float(c["target"]), float(c["band"])
        t = cost_table(inp, c)
        parts = []
        for exp, case in (("sinusoid", "all"), ("curvature", "sum")):
            vals, note = reading_values(t, exp, case, "believed")
            bi = min((k for k in paper.INTERPOLATION if k in vals), key=lambda k: vals[k].mean())
            bc = min((k for k in paper.COMPARISON if k in vals), key=lambda k: vals[k].mean())
            direction = rule.compare(vals[bi], vals[bc], a=bi, b=bc,
                                     **paired_kwargs(t, exp, case, "cost"))
            imp, ci = paired.mean_interval(1.0 - np.sqrt(vals[bi] / vals[bc]), rule.level)
            size, verdict = _size_claim(rule, direction, Relation.LOWER, ci or (imp, imp),
                                        [(target, band)])
            parts.append(ImprovementPart(exp, bi, bc, imp, ci, direction, size[0], verdict,
                                         note))
        verdict = combine([p.outcome for p in parts], need="any")
        return ImprovementEvidence(self.says, verdict, target, band, tuple(parts))

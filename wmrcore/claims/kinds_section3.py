"""Criterion kinds of Section 3: exponential convergence, faster convergence at higher order."""

from __future__ import annotations

from typing import ClassVar

from .. import paper
from ..outcome import IntervalRule, Outcome, combine
from .engine import Criterion
from .evidence_checks import ConvergenceEvidence, ConvergenceOrderEvidence
from .inputs import Inputs
from .readings import cost_table

__all__ = ["Convergence", "ConvergenceOrder"]


def _holds(ok: bool) -> Outcome:
    return Outcome.REPRODUCED if ok else Outcome.NOT_REPRODUCED


class Convergence(Criterion):
    """Every run from every start pose converges (final/initial error below
    ``final_ratio``) and decays log-linearly (R² ≥ ``r2``)."""

    kind: ClassVar[str] = "convergence"

    def judge(self, inp: Inputs, rule: IntervalRule) -> ConvergenceEvidence:
        (fname,) = self.spec["inputs"]
        data = inp.json(fname)
        runs = [r for r in data["runs"] if not r.get("variant")]
        variants = [r for r in data["runs"] if r.get("variant")]
        crit = self.spec["criterion"]
        conv = [r["final_ratio"] < crit["final_ratio"] for r in runs]
        expo = [r["rate"] > 0 and r["r2"] >= crit["r2"] for r in runs]
        ctrls = sorted({r["controller"] for r in runs})
        rate_min = {k: min(r["rate"] for r in runs if r["controller"] == k) for k in ctrls}
        # the qualitative part: every run converges; the full generality: exponentially
        verdict = combine([_holds(all(conv))], number=[_holds(all(expo))])
        bad = tuple(f"{r['controller']} from {tuple(round(v, 2) for v in r['x0'])}"
                    for r, ok1, ok2 in zip(runs, conv, expo, strict=True) if not (ok1 and ok2))
        var = {}
        for name in sorted({r["controller"] for r in variants}):
            vr = [r for r in variants if r["controller"] == name]
            var[name] = (sum(r["final_ratio"] < crit["final_ratio"] and r["rate"] > 0
                             and r["r2"] >= crit["r2"] for r in vr), len(vr))
        return ConvergenceEvidence(self.says, verdict, len(runs), sum(conv), sum(expo),
                                   rate_min, bad, var, float(crit["r2"]))


class ConvergenceOrder(Criterion):
    """A: the perturbation vanishes as e^(n+1); B: C3 < C2 < C1 into the 5 cm tube."""

    kind: ClassVar[str] = "convergence_order"

    def judge(self, inp: Inputs, rule: IntervalRule) -> ConvergenceOrderEvidence:
        c = self.spec
        crit = c["criterion"]
        conv = inp.json("convergence.json")
        slopes: dict[str, list[float]] = {}
        for case in conv:
            for k, e in conv[case].items():
                if k in paper.INTERPOLATION:
                    slopes.setdefault(k, []).append(float(e["perturbation_order"]))
        a_ok = all(abs(s - (paper.INTERPOLATION.index(k) + 1)) <= crit["slope_tol"]
                   for k, v in slopes.items() for s in v)
        t = cost_table(inp, c)
        tube, ordered = {}, {}
        for exp, cases in (("sinusoid", ["all"]), ("curvature", ["1.5", "2.5", "3.5"])):
            for case in cases:
                te = {k: float(v[0]) for k, v in t.single(exp, case, "mce", "noise_free",
                                                          "tube_entry_true",
                                                          list(paper.INTERPOLATION)).items()}
                tube[f"{exp}/{case}"] = te
                ordered[f"{exp}/{case}"] = (te["C3"] + crit["tube_margin"] <= te["C2"]
                                            and te["C2"] + crit["tube_margin"] <= te["C1"])
        # the qualitative part: A (the perturbation's order); the number: B in every run
        verdict = combine([_holds(a_ok)], number=[_holds(all(ordered.values()))])
        return ConvergenceOrderEvidence(self.says, verdict,
                                        {k: tuple(v) for k, v in slopes.items()}, a_ok, tube,
                                        ordered, float(crit["tube_margin"]),
                                        tuple(paper.INTERPOLATION[::-1]))

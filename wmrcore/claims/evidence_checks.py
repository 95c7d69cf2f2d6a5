"""Evidence of the kinds that check numbers against stated thresholds: Table 1's minima
and gains, the fraction of trials below a minimum, eq. 20's sample size, the exponential
convergence, the convergence order and the oscillation test.

Their verdicts too come from :func:`wmrcore.outcome.combine`: each holds the findings of
its parts (the qualitative part, and the stated number or the full generality) and the
numbers behind them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..outcome import Outcome
from ..reporting import stable
from .evidence import Evidence, names, pct, register

__all__ = ["Table1MinimaEvidence", "Table1GainsEvidence", "GainsRow", "FractionEvidence",
           "SampleSizeEvidence", "ConvergenceEvidence", "ConvergenceOrderEvidence",
           "OscillationEvidence", "OscillationRow"]


#: From this ratio up a sentence says "n times" instead of a percentage (+900 % and more).
_TIMES = 10.0


@register
@dataclass(frozen=True)
class Table1MinimaEvidence(Evidence):
    """Our MCE minima against Table 1's, absolutely and as ratios to C1, within
    ``rel_tol``."""

    kind: ClassVar[str] = "table1_minima"
    claim: str
    outcome: Outcome
    minima: dict[str, float]
    paper: dict[str, float]
    rel_tol: float

    def ratios(self) -> dict[str, tuple[float, float]]:
        """``{c: (ours c/C1, paper c/C1)}`` for every controller but C1."""
        return {k: (v / self.minima["C1"], self.paper[k] / self.paper["C1"])
                for k, v in self.minima.items() if k != "C1"}

    def worst(self) -> float:
        return max(abs(self.minima[k] / self.paper[k] - 1.0) for k in self.paper)

    def ours(self) -> str:
        return ", ".join(f"{k} {v:.3f}" for k, v in self.minima.items())

    def _ratios_text(self) -> str:
        return ", ".join(f"{k}/C1 {stable(o)} (paper {stable(p)})"
                         for k, (o, p) in self.ratios().items())

    def why(self) -> str:
        tol = f"±{100 * self.rel_tol:.0f} %"
        if self.outcome == Outcome.REPRODUCED:
            return f"every minimum within {tol} of the paper"
        state = "within" if self.outcome == Outcome.PARTLY else "outside"
        return (f"absolute values off by up to {pct(self.worst())}, ratios {state} {tol}: "
                + self._ratios_text())

    def measured(self) -> str:
        r = self.ratios()
        worst = max(self.minima[k] / self.paper[k] for k in self.paper)
        off = (f"up to {stable(worst)} times the paper's" if worst >= _TIMES else
               f"off by up to {pct(self.worst())}")
        return (f"minima of {names(f'{k} {stable(v)}' for k, v in self.minima.items())}, "
                f"{off}, with ratios to C1 of "
                f"{names(stable(o) for o, _ in r.values())} against the paper's "
                f"{names(stable(p) for _, p in r.values())} (±{100 * self.rel_tol:.0f} % "
                "allowed)")


@dataclass(frozen=True)
class GainsRow:
    """One controller: the cost at Table 1's gains, our MCE minimum, the arg-min's
    5–95 % range per gain over repeated MCEs."""

    controller: str
    cost_at_table1: float
    mce_min: float
    argmin_spread: dict[str, tuple[float, float]]

    @property
    def rel(self) -> float:
        return self.cost_at_table1 / self.mce_min - 1.0


@register
@dataclass(frozen=True)
class Table1GainsEvidence(Evidence):
    """The cost at Table 1's gains on the MCE's own setting against our minimum."""

    kind: ClassVar[str] = "table1_gains_cost"
    claim: str
    outcome: Outcome
    rows: tuple[GainsRow, ...]
    rel_tol: float

    def ours(self) -> str:
        return "; ".join(f"{r.controller} {r.cost_at_table1:.3f} vs min {r.mce_min:.3f} "
                         f"({r.rel:+.1%})" for r in self.rows)

    def why(self) -> str:
        return (f"the cost at Table 1's gains on the MCE's own setting within "
                f"{self.rel_tol:.0%} of our MCE minimum: " + ", ".join(
                    f"{r.controller} {pct(r.rel, sign=True)}" for r in self.rows)
                + ". Arg-min 5–95 % range over repeated MCEs: " + "; ".join(
                    f"{r.controller} " + ", ".join(
                        f"{g.replace('kpsi', 'kψ')} {stable(lo)}–{stable(hi)}"
                        for g, (lo, hi) in r.argmin_spread.items()) for r in self.rows))

    def measured(self) -> str:
        def one(r: GainsRow) -> str:
            if 1.0 + r.rel >= _TIMES:
                return f"{stable(1.0 + r.rel)} times it ({r.controller})"
            return f"{pct(abs(r.rel))} {'above' if r.rel >= 0 else 'below'} it ({r.controller})"
        return ("a cost at Table 1's gains, on the MCE's own setting, against our MCE "
                "minimum, of " + names(one(r) for r in self.rows)
                + f" (allowed: within {100 * self.rel_tol:.0f} % of it)")


@register
@dataclass(frozen=True)
class FractionEvidence(Evidence):
    """"In general all" of ``a``'s trials below ``b``'s minimum, by the rule's thresholds."""

    kind: ClassVar[str] = "fraction_below_min_margin"
    claim: str
    outcome: Outcome
    a: str
    b: str
    n_trials: int
    minimum: float
    fraction_under: float
    fraction_within: float
    rel_min: float
    floor_rms: float
    reproduced_at: float
    partly_at: float

    def ours(self) -> str:
        return (f"{self.fraction_under:.0%} of {self.n_trials} {self.a} trials under "
                f"{self.b}'s minimum {self.minimum:.3f} by the margins; "
                f"{self.fraction_within:.0%} within them")

    def why(self) -> str:
        return (f"a trial counts as under only when lower by ≥ {self.rel_min:.0%} and "
                f"{1000 * self.floor_rms:g} mm RMS; thresholds {self.reproduced_at:.0%} / "
                f"{self.partly_at:.0%}; undecided here when most trials lie within them")

    def measured(self) -> str:
        return (f"{pct(self.fraction_under)} of the {self.n_trials:,} {self.a} trials under "
                f"{self.b}'s minimum of {stable(self.minimum)} by at least "
                f"{100 * self.rel_min:g} % and {1000 * self.floor_rms:g} mm RMS, and "
                f"{pct(self.fraction_within)} within those thresholds of it "
                f"({100 * self.reproduced_at:.0f} % needed, {100 * self.partly_at:.0f} % "
                "for partly)")


@register
@dataclass(frozen=True)
class SampleSizeEvidence(Evidence):
    """Eq. 20's sample size at the paper's δ and ε against the paper's N."""

    kind: ClassVar[str] = "sample_size"
    verb: ClassVar[str] = "computed"
    claim: str
    outcome: Outcome
    n: int
    paper_n: int
    delta: float
    epsilon: float
    delta_for_paper_n: float

    def ours(self) -> str:
        return f"N = {self.n}"

    def why(self) -> str:
        return (f"eq. 20 gives N = {self.n} for δ = {self.delta}, ε = {self.epsilon}; "
                f"{self.paper_n} corresponds to δ = {stable(self.delta_for_paper_n)}"
                + (f" ({self.paper_n:,} ≥ N: the sample is still large enough)"
                   if self.paper_n >= self.n else ""))

    def measured(self) -> str:
        return (f"N = {self.n:,} from eq. 20 at δ = {self.delta:g} and ε = {self.epsilon:g}, "
                f"while {self.paper_n:,} simulations correspond to δ = "
                f"{stable(self.delta_for_paper_n)}"
                + (f" ({self.paper_n:,} ≥ {self.n:,}: the paper's sample still suffices)"
                   if self.paper_n >= self.n else
                   f" ({self.paper_n:,} < {self.n:,}: the paper's sample is too small)"))


@register
@dataclass(frozen=True)
class ConvergenceEvidence(Evidence):
    """Every run converges (final/initial error below ``final_ratio``) and decays
    log-linearly (R² ≥ ``r2``)."""

    kind: ClassVar[str] = "convergence"
    claim: str
    outcome: Outcome
    n_runs: int
    converged: int
    exponential: int
    slowest_rate: dict[str, float]
    failing: tuple[str, ...]
    variants: dict[str, tuple[int, int]]
    r2: float

    def ours(self) -> str:
        return (f"{self.converged}/{self.n_runs} runs converge, {self.exponential}/"
                f"{self.n_runs} log-linear; slowest rate "
                + ", ".join(f"{k} {v:.2f}/s" for k, v in self.slowest_rate.items()))

    def why(self) -> str:
        w = ("every run decays exponentially" if not self.failing
             else "not exponential/convergent: " + "; ".join(self.failing))
        return w + "".join(f"; variant {k}: {ok}/{n} runs exponential"
                           for k, (ok, n) in self.variants.items())

    def measured(self) -> str:
        k = min(self.slowest_rate, key=self.slowest_rate.get)
        return (f"{self.converged} of {self.n_runs} runs converging and {self.exponential} of "
                f"{self.n_runs} decaying log-linearly (R² ≥ {self.r2:g}), the slowest at "
                f"{stable(self.slowest_rate[k])} per second ({k})")


@register
@dataclass(frozen=True)
class ConvergenceOrderEvidence(Evidence):
    """A: the perturbation vanishes as e^(n+1); B: C3 < C2 < C1 into the 5 cm tube."""

    kind: ClassVar[str] = "convergence_order"
    claim: str
    outcome: Outcome
    slopes: dict[str, tuple[float, ...]]
    a_holds: bool
    tube_entry: dict[str, dict[str, float]]
    ordered: dict[str, bool]
    tube_margin: float
    order: tuple[str, ...]

    @property
    def b_holds(self) -> bool:
        return all(self.ordered.values())

    def _mean_slope(self, k: str) -> float:
        return sum(self.slopes[k]) / len(self.slopes[k])

    def ours(self) -> str:
        return ("A: slopes " + ", ".join(f"{k} {self._mean_slope(k):.2f}" for k in self.slopes)
                + "; B: tube entry " + "; ".join(
                    f"{k} " + "/".join(f"{v[x]:.1f}" for x in self.order[::-1])
                    for k, v in self.tube_entry.items())
                + f" s ({'/'.join(self.order[::-1])})")

    def why(self) -> str:
        def word(b: bool) -> str:
            return "holds" if b else "fails"

        chain = " < ".join(self.order)
        return (f"A (δ ∝ e^(n+1)): {word(self.a_holds)}; B ({chain} by ≥ "
                f"{self.tube_margin:g} s into the 5 cm tube, noise-free): "
                f"{word(self.b_holds)} in " + ", ".join(
                    f"{k} {'yes' if v else 'no'}" for k, v in self.ordered.items()))

    def measured(self) -> str:
        n_ok = sum(self.ordered.values())
        return (f"perturbation slopes of {names(stable(self._mean_slope(k)) for k in self.slopes)}"
                f" for {names(self.slopes)} (n + 1 expected: part A "
                f"{'holds' if self.a_holds else 'fails'}) and the entry into the 5 cm tube in "
                f"the order {' < '.join(self.order)} in {n_ok} of {len(self.ordered)} runs "
                f"(part B {'holds' if self.b_holds else 'fails'})")


@dataclass(frozen=True)
class OscillationRow:
    """One controller of the oscillation test (noise-free run, steady window)."""

    controller: str
    r2: float
    at_limit: float
    tv_u: float
    tv_r: float
    tv_ratio: float
    outcome: Outcome


@register
@dataclass(frozen=True)
class OscillationEvidence(Evidence):
    """"Without unexpected oscillations": commands at a limit and turn-rate variation."""

    kind: ClassVar[str] = "oscillation"
    claim: str
    outcome: Outcome
    rows: tuple[OscillationRow, ...]
    reference_tv_r: float
    t_start: float
    max_at_limit: float
    max_tv_ratio: float

    def failing(self) -> list[str]:
        return [r.controller for r in self.rows if r.outcome != Outcome.REPRODUCED]

    def ours(self) -> str:
        bad = self.failing()
        return ("all six pass" if not bad else "fail: " + ", ".join(bad)) + (
            "; TV(r)/TV(r_ref) " + ", ".join(f"{r.controller} {r.tv_ratio:.2f}"
                                              for r in self.rows))

    def why(self) -> str:
        return (f"noise-free run, t ≥ {self.t_start:g} s: at most {self.max_at_limit:.0%} "
                f"of commands at a limit and TV(r) ≤ {self.max_tv_ratio:g} × the reference's "
                f"({stable(self.reference_tv_r)} rad/s²): " + ", ".join(
                    f"{r.controller} {stable(100 * r.at_limit)} % at a limit, ratio "
                    f"{stable(r.tv_ratio)}" for r in self.rows))

    def measured(self) -> str:
        bad = [r for r in self.rows if r.outcome != Outcome.REPRODUCED]
        rows = bad or list(self.rows)
        lim = max(r.at_limit for r in rows)
        tv = max(r.tv_ratio for r in rows)
        who = (f"{names(r.controller for r in bad)} failing the test" if bad
               else "every controller passing the test")
        return (f"{who} ({'up to ' if len(rows) > 1 else ''}{pct(lim)} of the commands at a "
                f"velocity limit and a turn-rate variation {'up to ' if len(rows) > 1 else ''}"
                f"{stable(tv)} times the reference's, over t ≥ {self.t_start:g} s without "
                f"noise; allowed: {100 * self.max_at_limit:g} % and {self.max_tv_ratio:g} times)")

"""Evidence of the orderings: "X lowest", "X highest", groups, chains, the steady state, and
the MCE's paired orderings.

Each holds the comparisons of its readings (:class:`~wmrcore.claims.evidence.Reading`) as
:class:`wmrcore.outcome.Comparison` objects with their intervals and margins; the
*deciding* comparison is the one an intersection–union verdict turns on: for a refuted
statement the comparison against it (the other direction or equal) least in its favour,
for an undecided one the undecided comparison least in its favour, for a reproduced one
the comparison least in its favour.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from ..outcome import Comparison, Outcome, Relation
from .evidence import Evidence, Reading, comparison_phrase, names, register

__all__ = ["OrderingEvidence", "LowestEvidence", "HighestEvidence", "GroupEvidence",
           "OrderEvidence", "MCEPairedEvidence", "SeedOrderingEvidence", "SteadyEvidence",
           "deciding_of", "reason_of"]


def deciding_of(comps: Sequence[Comparison], want: Relation, outcome: Outcome
                ) -> Comparison | None:
    """The comparison an intersection–union verdict turns on (see the module)."""
    if not comps:
        return None
    sign = 1.0 if want == Relation.LOWER else -1.0
    if outcome == Outcome.NOT_REPRODUCED:
        pool = [c for c in comps if c.relation not in (want, Relation.UNDECIDED)]
    elif outcome == Outcome.UNDECIDED_HERE:
        pool = [c for c in comps if c.relation == Relation.UNDECIDED]
    else:
        pool = list(comps)
    return max(pool or comps, key=lambda c: sign * c.rel)


def reason_of(comps: Sequence[Comparison]) -> str:
    """``"a vs b: relation — reason; …"``."""
    return "; ".join(f"{c.a} vs {c.b}: {c.relation} — {c.reason}" for c in comps)


def _tally(comps: Sequence[Comparison], want: Relation) -> str:
    n = {r: sum(c.relation == r for c in comps) for r in Relation}
    other = Relation.HIGHER if want == Relation.LOWER else Relation.LOWER
    parts = [f"{n[want]} {want}", f"{n[Relation.EQUAL]} equal", f"{n[other]} {other}"]
    if n[Relation.UNDECIDED]:
        parts.append(f"{n[Relation.UNDECIDED]} undecided")
    return ", ".join(parts[:-1]) + " and " + parts[-1]


@dataclass(frozen=True)
class OrderingEvidence(Evidence):
    """An ordering's readings (the first is the primary one) and the relation in its
    favour."""

    claim: str
    outcome: Outcome
    readings: tuple[Reading, ...]
    want: Relation

    @property
    def comparisons(self) -> tuple[Comparison, ...]:
        return self.readings[0].comparisons

    @property
    def deciding(self) -> Comparison | None:
        return deciding_of(self.comparisons, self.want, self.outcome)

    def other_readings(self) -> str:
        """The other readings' verdicts: ``"true pose: …; noise-free: …"``."""
        label = {"true": "true pose", "noise_free": "noise-free", "believed": "believed pose"}
        return "; ".join(f"{label.get(r.name, r.name)}: {r.outcome}" for r in self.readings[1:])

    def measured(self) -> str:
        return comparison_phrase(self.deciding)

    def reason(self) -> str:
        c = self.deciding
        return f"{c.a} vs {c.b}: {c.reason}"


@register
@dataclass(frozen=True)
class LowestEvidence(OrderingEvidence):
    """"``controller`` has the lowest cost": its comparisons with every other one."""

    kind: ClassVar[str] = "lowest"
    controller: str

    def ours(self) -> str:
        m = self.readings[0].means
        return ", ".join(f"{k} {m[k]:.3f}" for k in sorted(m))

    def why(self) -> str:
        word = "highest" if self.want == Relation.HIGHER else "lowest"
        return (f"believed pose (primary), {self.controller} the {word}: {self.outcome} — "
                + reason_of(self.comparisons) + f". {self.other_readings().capitalize()}.")


@register
@dataclass(frozen=True)
class HighestEvidence(LowestEvidence):
    """"``controller`` has the highest cost" (C5 worst)."""

    kind: ClassVar[str] = "highest"


@register
@dataclass(frozen=True)
class GroupEvidence(OrderingEvidence):
    """"Every member of ``better`` lower than every member of ``worse``"."""

    kind: ClassVar[str] = "group"
    better: tuple[str, ...]
    worse: tuple[str, ...]

    def ours(self) -> str:
        return f"{_tally(self.comparisons, self.want)} of {len(self.comparisons)} pairs " \
               "(believed pose)"

    def why(self) -> str:
        against = [c for c in self.comparisons if c.relation not in (self.want,
                                                                     Relation.UNDECIDED)]
        return (f"{self.ours()}; {self.other_readings()}. Against or equal: "
                + (reason_of(against) or "none") + ".")

    def measured(self) -> str:
        return (f"{_tally(self.comparisons, self.want)} among the "
                f"{len(self.comparisons)} pairs of {names(self.better)} against "
                f"{names(self.worse)}, the deciding one {comparison_phrase(self.deciding)}")


@register
@dataclass(frozen=True)
class OrderEvidence(OrderingEvidence):
    """An order effect ``order[0] < order[1] < …`` in every listed experiment; the
    primary reading's comparisons go link by link, experiment by experiment
    (``experiments[i]`` is the experiment of comparison ``i``)."""

    kind: ClassVar[str] = "order_paired"
    order: tuple[str, ...]
    experiments: tuple[str, ...]

    def _exp_of(self, c: Comparison) -> str:
        return self.experiments[self.comparisons.index(c)]

    def ours(self) -> str:
        return "; ".join(f"{e}: {c.a} vs {c.b} {c.relation}"
                         for e, c in zip(self.experiments, self.comparisons, strict=True))

    def why(self) -> str:
        return "believed pose, paired per member: " + "; ".join(
            f"{e} {c.a} vs {c.b}: {c.reason}"
            for e, c in zip(self.experiments, self.comparisons, strict=True))

    def measured(self) -> str:
        c = self.deciding
        return f"on the {self._exp_of(c)}, {comparison_phrase(c)}"

    def reason(self) -> str:
        c = self.deciding
        return f"{self._exp_of(c)}, {c.a} vs {c.b}: {c.reason}"


@register
@dataclass(frozen=True)
class MCEPairedEvidence(OrderingEvidence):
    """"``controller`` below each of ``others``" over the same gain draws of one MCE."""

    kind: ClassVar[str] = "mce_paired"
    controller: str
    others: tuple[str, ...]

    def ours(self) -> str:
        return "; ".join(f"{c.a} vs {c.b}: {c.relation}, {100 * c.frac_a_lower:.0f} % of "
                         f"{c.n_pairs} draws lower" for c in self.comparisons)

    def why(self) -> str:
        return reason_of(self.comparisons)

    def measured(self) -> str:
        c = self.deciding
        return f"over {c.n_pairs:,} shared gain draws, {comparison_phrase(c)}"


@register
@dataclass(frozen=True)
class SeedOrderingEvidence(OrderingEvidence):
    """An ordering of the MCE minima, paired over repeated MCEs (one pair per seed)."""

    kind: ClassVar[str] = "seed_ordering_paired"
    order: tuple[str, ...]
    n_seeds: int
    n_trials: int | None

    def ours(self) -> str:
        return (f"{self.n_seeds} repeated MCEs of {self.n_trials} trials: "
                + "; ".join(f"{c.a} vs {c.b} {c.relation}" for c in self.comparisons))

    def why(self) -> str:
        return reason_of(self.comparisons)

    def measured(self) -> str:
        size = "" if self.n_trials is None else f" of {self.n_trials:,} trials each"
        return (f"over {self.n_seeds} repeated MCEs{size}, "
                + comparison_phrase(self.deciding, what="minimum"))


@register
@dataclass(frozen=True)
class SteadyEvidence(Evidence):
    """C1–C3 below C4–C6 in the steady-state RMS error, circle by circle: per circle the
    group's readings (the first primary), combined over the circles."""

    kind: ClassVar[str] = "steady_group"
    claim: str
    outcome: Outcome
    better: tuple[str, ...]
    worse: tuple[str, ...]
    window: float
    cases: tuple[str, ...]
    per_case: tuple[tuple[Reading, ...], ...]
    tube_entry: dict[str, dict[str, float]]

    @property
    def comparisons(self) -> tuple[Comparison, ...]:
        return tuple(c for rd in self.per_case for c in rd[0].comparisons)

    def _deciding_case(self) -> tuple[str, Comparison]:
        cands = [(case, rd[0]) for case, rd in zip(self.cases, self.per_case, strict=True)
                 if rd[0].outcome == self.outcome] or \
            list(zip(self.cases, (rd[0] for rd in self.per_case), strict=True))
        best = [(case, deciding_of(r.comparisons, Relation.LOWER, r.outcome))
                for case, r in cands]
        return max(best, key=lambda x: x[1].rel)

    @property
    def deciding(self) -> Comparison | None:
        return self._deciding_case()[1]

    def ours(self) -> str:
        return "; ".join(f"R {case}: " + ", ".join(
            f"{k} {1000 * v:.1f}" for k, v in sorted(rd[0].means.items())) + " mm"
            for case, rd in zip(self.cases, self.per_case, strict=True))

    def why(self) -> str:
        against = [c for c in self.comparisons if c.relation not in (Relation.LOWER,
                                                                     Relation.UNDECIDED)]
        return (f"steady-state RMS of the believed pose, t ≥ {self.window:g} s, "
                f"{names(self.better)} against {names(self.worse)} per circle: "
                + ", ".join(f"R {case} {rd[0].outcome}"
                            for case, rd in zip(self.cases, self.per_case, strict=True))
                + ". Against or equal: " + (reason_of(against) or "none") + ".")

    def measured(self) -> str:
        case, c = self._deciding_case()
        per = names([f"{rd[0].outcome} on R {k}" for k, rd in zip(self.cases, self.per_case,
                                                                 strict=True)])
        phrase = comparison_phrase(c, what="steady-state error", unit="mm")
        return f"on the {case} m circle, {phrase} (per circle: {per})"

    def reason(self) -> str:
        case, c = self._deciding_case()
        return f"R {case}, {c.a} vs {c.b}: {c.reason}"

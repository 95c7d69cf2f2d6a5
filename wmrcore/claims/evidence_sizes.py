"""Evidence of the claims that state a size: a cost ratio (C4/C3, C6/C3) and "improved up
to 20 %".

A size claim has two parts (criteria v3 with its erratum v3.1): its **direction** — the
paired cost comparison of the two controllers, read by the interval rule as an ordering —
and its **number** — the interval of the measured size against the claim's band(s), each
band the stated value ± its tolerance (:meth:`wmrcore.outcome.IntervalRule.size`: inside
— equal, below, above, or across an edge — undecided).  :func:`wmrcore.outcome.combine`
joins them: direction as claimed and size inside a band — reproduced; direction as
claimed and size disjoint from every band — partly; direction equal or reversed — not
reproduced; otherwise undecided here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ..outcome import Comparison, Outcome, Relation
from ..reporting import stable
from .evidence import Evidence, names, pct, register, relation_phrase

__all__ = ["SizeReading", "RatioEvidence", "LiteralReading", "ImprovementPart",
           "ImprovementEvidence", "size_words", "direction_words"]


def size_words(size: Sequence[Relation]) -> str:
    """Where a measured size lies against its bands, in words."""
    if Relation.EQUAL in size:
        return "inside the band of"
    if all(r == Relation.LOWER for r in size):
        return "below"
    if all(r == Relation.HIGHER for r in size):
        return "above"
    if all(r.decided for r in size):
        return "between"
    return "across the edge of"


def direction_words(c: Comparison) -> str:
    """The direction of a size claim in words: ``a`` clearly costlier or cheaper than
    ``b``, equal within the margin, or undecided."""
    if c.relation.decided:
        return f"{c.a} clearly {'costlier' if c.relation == Relation.HIGHER else 'cheaper'} " \
               f"than {c.b}"
    if c.relation == Relation.EQUAL:
        return f"the costs of {c.a} and {c.b} equal within the margin"
    return f"the direction of {c.a} against {c.b} undecided"


def _iv(interval: tuple[float, float] | None, level: float, f: float = 1.0,
        unit: str = "") -> str:
    if interval is None:
        return "one noise-free run"
    return (f"{int(round(100 * level))} % interval {stable(f * interval[0])} to "
            f"{stable(f * interval[1])}{unit}")


@dataclass(frozen=True)
class SizeReading:
    """One reading of a ratio claim (``"believed/axle"``, ``"true/control_point"``, …):
    the mean of the per-member ratios with its interval, the direction comparison, the
    size against each band, the reading's verdict."""

    name: str
    value: float
    interval: tuple[float, float] | None
    direction: Comparison
    size: tuple[Relation, ...]
    outcome: Outcome
    note: str = ""


@dataclass(frozen=True)
class LiteralReading:
    """A reading of the claim's words that is shown, not adopted (its reason in the
    registry): the measured size against ``target ± band``."""

    label: str
    target: float
    band: float
    size: Relation


@register
@dataclass(frozen=True)
class RatioEvidence(Evidence):
    """A cost ratio ``numerator / denominator`` against its target(s) ± ``band``; the
    first reading is the primary one (believed pose, at the axle)."""

    kind: ClassVar[str] = "ratio_band"
    claim: str
    outcome: Outcome
    numerator: str
    denominator: str
    targets: dict[str, float]
    band: float
    want: Relation
    readings: tuple[SizeReading, ...]
    per_case: dict[str, tuple[float, tuple[float, float] | None]]
    literal: LiteralReading | None = None

    @property
    def primary(self) -> SizeReading:
        return self.readings[0]

    @property
    def comparisons(self) -> tuple[Comparison, ...]:
        return (self.primary.direction,)

    @property
    def deciding(self) -> Comparison | None:
        return self.primary.direction

    def bands_text(self) -> str:
        return names(f"{tg:.3g} ± {self.band:g}" for tg in self.targets.values())

    def _ratio(self, r: SizeReading) -> str:
        ci = "" if r.interval is None else f" [{stable(r.interval[0])}, {stable(r.interval[1])}]"
        return f"{self.numerator}/{self.denominator} = {stable(r.value)}{ci}"

    def ours(self) -> str:
        p = self.primary
        ci = "" if p.interval is None else f" [{stable(p.interval[0])}, {stable(p.interval[1])}]"
        out = f"{self.numerator}/{self.denominator} = {p.value:.2f}{ci}"
        cp = [r for r in self.readings if r.name == "believed/control_point"]
        if cp:
            out += f"; {self.numerator} at its point a: {cp[0].value:.2f}"
        return out

    def why(self) -> str:
        p = self.primary
        return (f"believed pose, mean of the per-member ratios: {self._ratio(p)}, "
                f"{size_words(p.size)} {self.bands_text()}; direction: "
                f"{p.direction.a} vs {p.direction.b} {p.direction.relation} — "
                f"{p.direction.reason}; verdict {p.outcome}. Other readings: "
                + "; ".join(f"{r.name}: {stable(r.value)} → {r.outcome}"
                            for r in self.readings[1:]) + ".")

    def reason(self) -> str:
        p = self.primary
        return (f"{self._ratio(p)}, {size_words(p.size)} {self.bands_text()}; "
                f"{relation_phrase(p.direction)}")

    def measured(self) -> str:
        p = self.primary
        lvl = p.direction.level
        return (f"{self.numerator}/{self.denominator} = {stable(p.value)} "
                f"({_iv(p.interval, lvl)}), {size_words(p.size)} the claimed "
                f"{self.bands_text()}, with {direction_words(p.direction)}")

    def summary(self) -> dict[str, Any]:
        p = self.primary
        return {"effect": p.value, "interval": None if p.interval is None else list(p.interval),
                "band": [[tg - self.band, tg + self.band] for tg in self.targets.values()],
                "unit": "ratio", "direction": str(p.direction.relation),
                "pair": [self.numerator, self.denominator], "reason": self.reason()}


@dataclass(frozen=True)
class ImprovementPart:
    """One experiment of "improved up to X %": the mean per-member RMS improvement
    ``1 − sqrt(CΦ_a / CΦ_b)`` of the best interpolation controller ``a`` over the best
    comparison controller ``b``, its interval, the direction, the size, the verdict."""

    experiment: str
    a: str
    b: str
    value: float
    interval: tuple[float, float] | None
    direction: Comparison
    size: Relation
    outcome: Outcome
    note: str = ""


@register
@dataclass(frozen=True)
class ImprovementEvidence(Evidence):
    """"Improved up to ``target`` ± ``band``": one experiment in which it holds suffices."""

    kind: ClassVar[str] = "improvement_band"
    claim: str
    outcome: Outcome
    target: float
    band: float
    parts: tuple[ImprovementPart, ...]

    @property
    def best(self) -> ImprovementPart:
        """The part that decides: among those whose verdict is the claim's, the largest
        improvement."""
        pool = [p for p in self.parts if p.outcome == self.outcome] or list(self.parts)
        return max(pool, key=lambda p: p.value)

    @property
    def comparisons(self) -> tuple[Comparison, ...]:
        return tuple(p.direction for p in self.parts)

    @property
    def deciding(self) -> Comparison | None:
        return self.best.direction

    def _band(self) -> str:
        return f"{100 * self.target:g} ± {100 * self.band:g} %"

    def ours(self) -> str:
        def iv(p: ImprovementPart) -> str:
            ci = p.interval
            return "" if ci is None else f" [{stable(100 * ci[0])}, {stable(100 * ci[1])}] %"

        return "; ".join(f"{p.experiment}: {p.a} vs {p.b} RMS {p.value:+.2%}{iv(p)}"
                         for p in self.parts)

    def why(self) -> str:
        lo, hi = self.target - self.band, self.target + self.band
        return (f"\"up to\" {self._band()} (band {100 * lo:.0f}–{100 * hi:.0f} %): one "
                "experiment in which the claim holds suffices. " + "; ".join(
                    f"{p.experiment}: {pct(p.value)} "
                    f"({_iv(p.interval, p.direction.level, 100, ' %')}), "
                    f"{size_words([p.size])} the band, {p.a} vs {p.b} {p.direction.relation} "
                    f"in cost → {p.outcome}" for p in self.parts) + ".")

    def reason(self) -> str:
        b = self.best
        ci = "" if b.interval is None else \
            f" [{stable(100 * b.interval[0])}, {stable(100 * b.interval[1])}] %"
        return (f"largest RMS improvement {pct(b.value)}{ci} ({b.a} over {b.b}, "
                f"{b.experiment}), {size_words([b.size])} {self._band()}; "
                f"{relation_phrase(b.direction)}")

    def measured(self) -> str:
        b = self.best
        return (f"the largest RMS-error improvement, {pct(b.value)} "
                f"({_iv(b.interval, b.direction.level, 100, ' %')}), of {b.a} over {b.b} on "
                f"the {b.experiment}, {size_words([b.size])} the claimed {self._band()}, "
                f"with {direction_words(b.direction)}")

    def summary(self) -> dict[str, Any]:
        b = self.best
        return {"effect": b.value, "interval": None if b.interval is None else list(b.interval),
                "band": [[self.target - self.band, self.target + self.band]],
                "unit": "fraction", "direction": str(b.direction.relation),
                "pair": [b.a, b.b], "reason": self.reason()}

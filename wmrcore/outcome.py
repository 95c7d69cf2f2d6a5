"""The verdict vocabulary, the one interval rule, and the one ``combine()``.

Every word the book, the notebooks, the maps and ``verdict_diff.md`` print about a claim,
an ordering or a comparison is a member of one of two :class:`enum.StrEnum` (each prints
as its word and compares equal to it), and every such word is produced here or in
:mod:`wmrcore.claims`:

* :class:`Relation` — what one paired comparison of ``a`` with ``b`` found: ``lower``,
  ``higher``, ``equal`` (within the margin) or ``undecided``;
* :class:`Outcome` — the verdict on a statement: ``reproduced``, ``partly``,
  ``not reproduced``, ``undecided here``, ``pending`` (an input file missing), and
  ``indistinguishable here``, a word of the frozen v2 record only.

**The interval rule** (:class:`IntervalRule`, criteria v3).  The numbers of a paired
comparison come from :func:`wmrcore.paired.compare` (mean paired difference, Student-t
interval); the rule reads them against a margin.  The margin ``Δ`` is the larger of
``rel_min · b̄`` and the difference of cost that ``floor_rms`` of RMS error makes at ``b̄``
(``½ t_f ((RMS_b + floor)² − RMS_b²)``; on the RMS scale the floor itself).  The 95 %
interval (a single run: the point) entirely inside ``(−Δ, Δ)``: **equal**; entirely
outside ``[−Δ, Δ]``: **lower** / **higher**; otherwise **undecided**
(:meth:`IntervalRule.classify`).  A claimed size is read by the same three-way test,
its band (the stated value ± its tolerance) in the place of ``±Δ``: inside — equal to
the claim; below or above it; or undecided.

**The one combine()** (:func:`combine`) turns the findings a statement needs into its
verdict.  A statement needs every one of its parts (``all``, the intersection–union test
of Berger 1982: accepted only when each part is, each at the full level, which needs no
multiplicity correction) or one of them (``any``, "up to"); a part that is a stated
number or the full generality (``number=``) can only lower a verdict that holds to
*partly*.  Nothing outside this module and :mod:`wmrcore.claims` ranks, ties or words.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from enum import StrEnum
from typing import Any

from numpy.typing import ArrayLike

from . import paired
from .reporting import stable
from .validation import check_nonnegative, check_open_unit

__all__ = ["Relation", "Outcome", "DECIDED", "finding", "combine", "Comparison",
           "IntervalRule", "Standing"]


class Relation(StrEnum):
    """The finding of one paired comparison of ``a`` against ``b`` (or of a measured size
    against the claimed band: ``equal`` — inside it)."""

    LOWER = "lower"
    HIGHER = "higher"
    EQUAL = "equal"
    UNDECIDED = "undecided"

    @property
    def decided(self) -> bool:
        """A direction was found (``lower`` or ``higher``)."""
        return self in DECIDED


#: The relations that state a direction.
DECIDED = frozenset({Relation.LOWER, Relation.HIGHER})


class Outcome(StrEnum):
    """The verdict on a statement (its definitions: ``data/paper/claims.json``)."""

    REPRODUCED = "reproduced"
    PARTLY = "partly"
    NOT_REPRODUCED = "not reproduced"
    UNDECIDED_HERE = "undecided here"
    PENDING = "pending"
    #: Criteria v2's fourth word, read back from its frozen record only.
    INDISTINGUISHABLE_HERE = "indistinguishable here"


def finding(found: Relation | Outcome, want: Relation | None = None) -> Outcome:
    """A part of a statement as a verdict: a :class:`Relation` read against ``want``
    (``want`` — holds; ``undecided`` — undecided here; anything else, the other direction
    or equal — refuted), an :class:`Outcome` as it is."""
    if isinstance(found, Outcome):
        return found
    found = Relation(found)
    if want is None:
        raise ValueError("finding needs want= to read a Relation")
    if found == want:
        return Outcome.REPRODUCED
    return Outcome.UNDECIDED_HERE if found == Relation.UNDECIDED else Outcome.NOT_REPRODUCED


#: The order in which ``all`` keeps the worst part and ``any`` the best.
_ALL = (Outcome.NOT_REPRODUCED, Outcome.UNDECIDED_HERE, Outcome.PARTLY, Outcome.REPRODUCED)
_ANY = (Outcome.NOT_REPRODUCED, Outcome.PARTLY, Outcome.UNDECIDED_HERE, Outcome.REPRODUCED)


def combine(found: Iterable[Relation | Outcome], *, want: Relation | None = None,
            number: Iterable[Relation | Outcome] = (), need: str = "all") -> Outcome:
    """The verdict of a statement from the findings of its parts.

    Parameters
    ----------
    found : iterable of Relation or Outcome
        The comparisons (read against ``want``, :func:`finding`) or sub-verdicts the
        statement's qualitative part needs.
    want : Relation, optional
        The relation in the statement's favour (needed when ``found`` holds Relations).
    number : iterable of Relation or Outcome
        The findings of the stated number or of the full generality: a Relation is a
        measured size against its band (``equal`` — inside it).  Read only when the
        qualitative part holds: every one holds — reproduced; one refuted — partly;
        otherwise undecided here.
    need : {"all", "any"}
        ``"all"``: every part must hold (one refuted — not reproduced; else one undecided —
        undecided here; else one partly — partly); ``"any"``: one part suffices (one
        reproduced — reproduced; else one undecided — undecided here; else one partly —
        partly; else not reproduced).

    Raises
    ------
    ValueError
        If ``found`` is empty, ``need`` is unknown, or a Relation comes without ``want``.
    """
    if need not in ("all", "any"):
        raise ValueError(f"need must be 'all' or 'any', got {need!r}")
    items = [finding(x, want) for x in found]
    if not items:
        raise ValueError("combine needs at least one finding (found is empty)")
    order = _ALL if need == "all" else _ANY
    pick = min if need == "all" else max
    if any(x not in order for x in items):
        bad = next(x for x in items if x not in order)
        raise ValueError(f"combine cannot combine the verdict {bad!r}")
    verdict = pick(items, key=order.index)
    nums = [finding(x, Relation.EQUAL) for x in number]
    if verdict != Outcome.REPRODUCED or not nums:
        return verdict
    n = min(nums, key=_ALL.index)
    return {Outcome.REPRODUCED: Outcome.REPRODUCED, Outcome.NOT_REPRODUCED: Outcome.PARTLY,
            Outcome.PARTLY: Outcome.PARTLY}.get(n, Outcome.UNDECIDED_HERE)


@dataclass(frozen=True)
class Comparison:
    """One paired comparison of ``a`` against ``b``, read by the interval rule.

    The numbers are those of :class:`wmrcore.paired.PairedDifference` (``a``, ``b``,
    ``n_pairs``, ``mean_a``, ``mean_b``, ``diff``, ``ci``, ``rel``, ``rms_diff``,
    ``frac_a_lower``); ``relation`` is what the rule found, ``reason`` why (numbers to
    three significant digits, :func:`wmrcore.reporting.stable`), ``margin`` the rule's
    ``Δ`` in the values' unit, ``level`` the level of ``ci``.
    """

    a: str
    b: str
    n_pairs: int
    mean_a: float
    mean_b: float
    diff: float
    ci: tuple[float, float] | None
    rel: float
    rms_diff: float
    frac_a_lower: float
    relation: Relation
    reason: str
    margin: float
    level: float = 0.95

    @property
    def decided(self) -> bool:
        return self.relation.decided

    def relative(self) -> tuple[float, tuple[float, float] | None, float]:
        """``(d̄/b̄, interval/b̄, Δ/b̄)``: the difference relative to ``b``'s mean."""
        b = abs(self.mean_b) or 1.0
        ci = None if self.ci is None else (self.ci[0] / b, self.ci[1] / b)
        return self.rel, ci, self.margin / b

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["ci"] = None if self.ci is None else list(self.ci)
        d["relation"] = str(self.relation)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Comparison:
        kw = {f.name: d[f.name] for f in fields(cls) if f.name in d or f.name != "level"}
        kw["ci"] = None if kw["ci"] is None else (float(kw["ci"][0]), float(kw["ci"][1]))
        kw["relation"] = Relation(kw["relation"])
        return cls(**kw)


@dataclass(frozen=True)
class Standing:
    """Where every controller stands against the lowest mean (:meth:`IntervalRule.standing`).

    ``lowest``: the lowest mean; ``equal``: it and every controller equal to it;
    ``undecided``: those the rule can tell neither equal nor different; ``comparisons``:
    ``{controller: Comparison against lowest}``; ``means``.
    """

    lowest: str
    equal: tuple[str, ...]
    undecided: tuple[str, ...]
    comparisons: dict[str, Comparison]
    means: dict[str, float]

    @property
    def outcome(self) -> Outcome:
        """Is ``lowest`` the lowest?  Every comparison decided (reproduced), one equal
        (not reproduced), else undecided here."""
        if not self.comparisons:
            return Outcome.REPRODUCED
        return combine([c.relation for c in self.comparisons.values()], want=Relation.HIGHER)


@dataclass(frozen=True)
class IntervalRule:
    """The three-way interval rule: equal, lower/higher, or undecided.

    Attributes
    ----------
    rel_min : float
        Relative part of the margin ``Δ`` (default 1 % of ``b̄``).
    floor_rms : float
        RMS-error part of ``Δ`` [m] (default 1 mm).
    level : float
        Level of the two-sided interval (default 0.95).
    """

    rel_min: float = 0.01
    floor_rms: float = 0.001
    level: float = 0.95

    def __post_init__(self) -> None:
        check_nonnegative("rel_min", self.rel_min)
        check_nonnegative("floor_rms", self.floor_rms)
        check_open_unit("level", self.level)

    def as_dict(self) -> dict[str, float]:
        return asdict(self)

    def margin(self, mean_b: float, duration: float | None) -> float:
        """``Δ``: the larger of ``rel_min · |b̄|`` and the floor, in the values' unit (a
        cost over ``duration`` seconds; ``duration=None``: RMS errors [m])."""
        rel = self.rel_min * abs(mean_b)
        if duration is None:                      # RMS scale
            return max(rel, self.floor_rms)
        rms_b = math.sqrt(2.0 * max(mean_b, 0.0) / duration)
        return max(rel, 0.5 * duration * ((rms_b + self.floor_rms) ** 2 - rms_b ** 2))

    @staticmethod
    def classify(lo: float, hi: float, centre: float, half: float) -> Relation:
        """The three-way test of an interval ``[lo, hi]`` against ``centre ± half``:
        inside — equal; below — lower; above — higher; across an edge — undecided."""
        if centre - half < lo and hi < centre + half:
            return Relation.EQUAL
        if hi < centre - half:
            return Relation.LOWER
        if lo > centre + half:
            return Relation.HIGHER
        return Relation.UNDECIDED

    def judge(self, d: paired.PairedDifference) -> Comparison:
        """The rule's reading of one paired difference."""
        m = self.margin(d.mean_b, d.duration)
        lo, hi = d.ci if d.ci is not None else (d.diff, d.diff)
        rel = self.classify(lo, hi, 0.0, m)
        what = (f"the {int(100 * self.level)} % interval [{stable(lo)}, {stable(hi)}]" if
                d.ci is not None else f"the one noise-free difference {stable(d.diff)}")
        margin = (f"±{stable(m)} (the larger of {100 * self.rel_min:g} % of {d.b} and "
                  f"{1000 * self.floor_rms:g} mm RMS)")
        if rel == Relation.EQUAL:
            why = f"{what} lies inside {margin}: {d.a} and {d.b} are equal here"
        elif rel.decided:
            word = "lower" if d.diff < 0 else "higher"
            frac = d.frac_a_lower if d.diff < 0 else 1 - d.frac_a_lower
            why = (f"{d.a} is {stable(100 * abs(d.rel))} % {word} than {d.b} "
                   f"({stable(1000 * abs(d.rms_diff))} mm RMS"
                   + (f"; {stable(100 * frac)} % of {d.n_pairs} pairs" if d.n_pairs >= 2 else
                      "; one noise-free run") + f"); {what} is clear of {margin}")
        else:
            why = f"{what} overlaps the margin {margin}"
        return Comparison(d.a, d.b, d.n_pairs, d.mean_a, d.mean_b, d.diff, d.ci, d.rel,
                          d.rms_diff, d.frac_a_lower, rel, why, m, d.level)

    def compare(self, a_values: ArrayLike, b_values: ArrayLike, *, a: str = "a",
                b: str = "b", scale: str = "cost", duration: float | None = None
                ) -> Comparison:
        """Compare ``a`` with ``b`` pair by pair (:func:`wmrcore.paired.compare` at this
        rule's level) and read the difference against the margin."""
        return self.judge(paired.compare(a_values, b_values, a=a, b=b, scale=scale,
                                         duration=duration, level=self.level))

    def compare_all(self, values: Mapping[str, ArrayLike], who: str,
                    others: Sequence[str] | None = None, **kw: Any) -> list[Comparison]:
        """``who`` against each of ``others`` (default: every other key of ``values``)."""
        others = [k for k in values if k != who] if others is None else list(others)
        missing = [k for k in [who, *others] if k not in values]
        if missing:
            raise ValueError(f"no values for {', '.join(missing)} (have {', '.join(values)})")
        return [self.compare(values[who], values[o], a=who, b=o, **kw) for o in others]

    def lowest(self, values: Mapping[str, ArrayLike], who: str, *, highest: bool = False,
               **kw: Any) -> tuple[Outcome, list[Comparison]]:
        """Is ``who`` the lowest (``highest``: the highest)?  Every comparison with ``who``
        decided in its favour (:func:`combine`, need all)."""
        comps = self.compare_all(values, who, **kw)
        want = Relation.HIGHER if highest else Relation.LOWER
        return combine([c.relation for c in comps], want=want), comps

    def group(self, values: Mapping[str, ArrayLike], better: Sequence[str],
              worse: Sequence[str], **kw: Any) -> tuple[Outcome, list[Comparison]]:
        """Is every member of ``better`` lower than every member of ``worse``?"""
        comps = [c for x in better for c in self.compare_all(values, x, worse, **kw)]
        return combine([c.relation for c in comps], want=Relation.LOWER), comps

    def chain(self, values: Mapping[str, ArrayLike], order: Sequence[str], **kw: Any
              ) -> tuple[Outcome, list[Comparison]]:
        """Does ``order[0] < order[1] < …`` hold, link by link?"""
        comps = [self.compare(values[x], values[y], a=x, b=y, **kw)
                 for x, y in zip(order[:-1], order[1:], strict=True)]
        return combine([c.relation for c in comps], want=Relation.LOWER), comps

    def standing(self, values: Mapping[str, ArrayLike], **kw: Any) -> Standing:
        """Every controller against the one with the lowest mean (ties of the means broken
        by name): who is equal to it, who cannot be told from it."""
        means = {k: paired.mean(v) for k, v in values.items()}
        low = min(means, key=lambda k: (means[k], k))
        comps = {c.a: c for c in (self.compare(values[k], values[low], a=k, b=low, **kw)
                                  for k in values if k != low)}
        return Standing(low, (low,) + tuple(k for k, c in comps.items()
                                            if c.relation == Relation.EQUAL),
                        tuple(k for k, c in comps.items() if c.relation == Relation.UNDECIDED),
                        comps, means)

    def size(self, interval: tuple[float, float], bands: Sequence[tuple[float, float]]
             ) -> tuple[Relation, ...]:
        """A measured size's interval (a single run: ``(x, x)``) against each claimed band
        ``(centre, half)``: :meth:`classify` per band (``equal``: inside it)."""
        if not bands:
            raise ValueError("bands must hold at least one (centre, half) band")
        lo, hi = interval
        return tuple(self.classify(lo, hi, c, h) for c, h in bands)

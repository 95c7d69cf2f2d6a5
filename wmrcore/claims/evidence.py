"""Typed evidence: what a criterion found, in one dataclass per kind, that words itself.

Every criterion kind (:mod:`wmrcore.claims.kinds`) returns an :class:`Evidence`: a frozen
dataclass with the verdict (an :class:`wmrcore.outcome.Outcome`), the comparisons with
their intervals, the band, the measured value and the comparison that decided it — the
fields differ by kind, their types do not change.  Each renders

* :meth:`~Evidence.ours` — our numbers, short (the chapter's column "Ours");
* :meth:`~Evidence.why` — the reason in sentences (the claim's block);
* :meth:`~Evidence.reason` — the reason in one line (page one, the forest plots);
* :meth:`~Evidence.sentence` — one plain sentence: what the paper says, what we measured
  with its interval, the verdict word;
* :meth:`~Evidence.summary` — the machine-readable record (effect, interval, band, unit,
  direction, pair) a forest plot reads.

:meth:`Evidence.as_dict` is the JSON of ``claims.json`` (with its ``kind``), and
:func:`evidence_from_dict` reads it back into the same class, so a reader of the result
file gets the typed object, never a dict whose shape it must guess.  Numbers inside
words are printed with :func:`wmrcore.reporting.stable` (three significant digits).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from typing import Any, ClassVar

from ..outcome import Comparison, Outcome, Relation
from ..reporting import stable

__all__ = ["Evidence", "Reading", "EVIDENCE", "evidence_from_dict", "register",
           "comparison_phrase", "relation_phrase", "names", "one_line", "pct"]

#: kind → evidence class (filled by :func:`register`).
EVIDENCE: dict[str, type[Evidence]] = {}


def register(cls: type[Evidence]) -> type[Evidence]:
    """Class decorator: the evidence class of its ``kind``."""
    if cls.kind in EVIDENCE:
        raise ValueError(f"two evidence classes for kind {cls.kind!r}")
    EVIDENCE[cls.kind] = cls
    return cls


def names(xs: Any) -> str:
    """``"C1"``, ``"C1 and C2"``, ``"C1, C2 and C3"``."""
    xs = [str(x) for x in xs]
    return xs[0] if len(xs) == 1 else ", ".join(xs[:-1]) + " and " + xs[-1]


def pct(x: float, *, sign: bool = False) -> str:
    """A fraction as a percentage inside a sentence: ``pct(0.135)`` → ``"13.5 %"``."""
    return f"{stable(100 * x, sign=sign)} %"


def relation_phrase(c: Comparison, what: str = "cost") -> str:
    """``"C4 higher than C3 in cost"``, ``"C1 equal to C6 in cost"``, ``"C3 against C2
    undecided in cost"``."""
    if c.relation.decided:
        return f"{c.a} {c.relation} than {c.b} in {what}"
    if c.relation == Relation.EQUAL:
        return f"{c.a} equal to {c.b} in {what}"
    return f"{c.a} against {c.b} undecided in {what}"


def comparison_phrase(c: Comparison, *, what: str = "cost", unit: str = "%") -> str:
    """One comparison in words: how far ``a`` lies from ``b`` with its interval, and how
    that stands against the margin (``unit``: ``"%"`` of ``b``'s mean, or ``"mm"`` for
    values that are RMS errors [m])."""
    if unit == "mm":
        d, ci, m = 1000 * c.diff, c.ci and (1000 * c.ci[0], 1000 * c.ci[1]), 1000 * c.margin
        size = f"{stable(abs(d))} mm"
    else:
        r, ci, m = c.relative()
        d, ci, m = 100 * r, ci and (100 * ci[0], 100 * ci[1]), 100 * m
        size = f"{stable(abs(d))} %"
    side = "above" if d > 0 else "below"
    iv = ("one noise-free run" if ci is None else
          f"{int(round(100 * c.level))} % interval {stable(ci[0], sign=True)} to "
          f"{stable(ci[1], sign=True)} {unit}")
    head = f"{c.a}'s {what} {size} {side} {c.b}'s ({iv})"
    if c.relation == Relation.EQUAL:
        return f"{head}, inside the ±{stable(m)} {unit} within which the two count as equal"
    if c.relation.decided:
        return f"{head}, clear of the ±{stable(m)} {unit} margin"
    return f"{head}, across the edge of the ±{stable(m)} {unit} margin"


def one_line(text: str, limit: int = 200) -> str:
    """``text`` on one line, at most ``limit`` characters."""
    line = " ".join(str(text).split())
    return line if len(line) <= limit else line[: limit - 1].rstrip() + "…"


@dataclasses.dataclass(frozen=True)
class Reading:
    """One reading of an ordering (``believed``, ``true`` or ``noise_free``): its verdict,
    its comparisons, the means they compare, a note (e.g. no ensemble)."""

    name: str
    outcome: Outcome
    comparisons: tuple[Comparison, ...]
    means: dict[str, float] = dataclasses.field(default_factory=dict)
    note: str = ""


class Evidence:
    """Base of the evidence classes (each a frozen dataclass whose first fields are
    ``claim``, the paper's statement in plain words, and ``outcome``)."""

    kind: ClassVar[str] = ""
    #: How :meth:`sentence` introduces :meth:`measured` ("measured", "computed").
    verb: ClassVar[str] = "measured"
    claim: str
    outcome: Outcome

    # ---------------------------------------------------------------- the words
    def ours(self) -> str:  # pragma: no cover - every kind overrides it
        raise NotImplementedError

    def why(self) -> str:  # pragma: no cover - every kind overrides it
        raise NotImplementedError

    def measured(self) -> str:  # pragma: no cover - every kind overrides it
        """What we measured, with its interval: the middle of :meth:`sentence`."""
        raise NotImplementedError

    def reason(self) -> str:
        """The reason in one line (default: :meth:`measured`)."""
        return one_line(self.measured())

    def sentence(self) -> str:
        """What the paper says, what we measured, the verdict word — one sentence."""
        return f"The paper says {self.claim}; we {self.verb} {self.measured()}, so the " \
               f"verdict is {self.outcome}."

    # ---------------------------------------------------------------- the numbers
    @property
    def comparisons(self) -> tuple[Comparison, ...]:
        """The comparisons the verdict combined (primary reading); none by default."""
        return ()

    @property
    def deciding(self) -> Comparison | None:
        """The comparison that decides the verdict, if the kind has any."""
        return None

    def summary(self) -> dict[str, Any]:
        """``{"effect", "interval", "band", "unit", "direction", "pair", "reason"}``; the
        deciding comparison as a relative difference against the margin (orderings),
        the measured size against its bands (sizes), or Nones."""
        out: dict[str, Any] = {"effect": None, "interval": None, "band": None, "unit": None,
                               "direction": None, "pair": None, "reason": self.reason()}
        c = self.deciding
        if c is not None:
            r, ci, m = c.relative()
            out.update({"effect": r, "interval": None if ci is None else list(ci),
                        "band": [[-m, m]], "unit": "relative difference",
                        "direction": str(c.relation), "pair": [c.a, c.b]})
        return out

    # ---------------------------------------------------------------- JSON
    def as_dict(self) -> dict[str, Any]:
        """JSON-ready ``{"kind": …, field: value, …}``."""
        return {"kind": self.kind, **{f.name: _encode(getattr(self, f.name))
                                      for f in dataclasses.fields(self)}}


def evidence_from_dict(d: Mapping[str, Any]) -> Evidence:
    """The evidence object of :meth:`Evidence.as_dict`; ``ValueError`` on an unknown kind
    or a missing field."""
    kind = d.get("kind")
    if kind not in EVIDENCE:
        raise ValueError(f"evidence of unknown kind {kind!r} (known: "
                         f"{', '.join(sorted(EVIDENCE))})")
    return _decode(EVIDENCE[kind], d)


def _encode(v: Any) -> Any:
    if isinstance(v, Comparison):
        return v.as_dict()
    if dataclasses.is_dataclass(v):
        return {f.name: _encode(getattr(v, f.name)) for f in dataclasses.fields(v)}
    if isinstance(v, Mapping):
        return {str(k): _encode(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_encode(x) for x in v]
    return str(v) if isinstance(v, (Outcome, Relation)) else v


def _decode(tp: Any, v: Any) -> Any:
    """``v`` (JSON) as the type ``tp`` of a dataclass field."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if v is None:
            return None
        return _decode(next(a for a in args if a is not type(None)), v)
    if tp is Comparison:
        return Comparison.from_dict(v)
    if tp in (Outcome, Relation):
        return tp(v)
    if isinstance(tp, type) and dataclasses.is_dataclass(tp):
        hints = typing.get_type_hints(tp)
        missing = [f.name for f in dataclasses.fields(tp) if f.name not in v
                   and f.default is dataclasses.MISSING
                   and f.default_factory is dataclasses.MISSING]
        if missing:
            raise ValueError(f"{tp.__name__} lacks {', '.join(missing)}")
        return tp(**{f.name: _decode(hints[f.name], v[f.name])
                     for f in dataclasses.fields(tp) if f.name in v})
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_decode(args[0], x) for x in v)
        return tuple(_decode(a, x) for a, x in zip(args, v, strict=True))
    if origin is dict:
        return {k: _decode(args[1], x) for k, x in v.items()}
    if tp is float:
        return float(v)
    return v

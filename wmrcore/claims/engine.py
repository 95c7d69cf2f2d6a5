"""The verdict engine: a criterion kind is a class, its finding typed evidence, a verdict a
record.

Each kind of claim (:mod:`~wmrcore.claims.kinds_mce`, :mod:`~wmrcore.claims.kinds_section3`,
:mod:`~wmrcore.claims.kinds_section5`, :mod:`~wmrcore.claims.kinds_sizes`) is a subclass of
:class:`Criterion` built from one claim of the registry (``data/paper/claims.json``) and the
settings of the criteria version; ``criterion.evaluate(inputs, rule)`` returns a
:class:`Verdict` holding the kind's :class:`~wmrcore.claims.evidence.Evidence` (its
outcome, comparisons, band, measured value, deciding comparison, and its words).  The
rule is :class:`wmrcore.outcome.IntervalRule`; every verdict is combined by
:func:`wmrcore.outcome.combine`.  The registry kind → class is
:data:`wmrcore.claims.kinds.KINDS`; a criteria version is a declared list of instances
(:mod:`wmrcore.claims.versions`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

from .. import store
from ..outcome import Comparison, IntervalRule, Outcome
from .evidence import Evidence, evidence_from_dict
from .inputs import Inputs

__all__ = ["Verdict", "Criterion"]


@dataclass(frozen=True)
class Verdict:
    """The verdict on one claim.

    Attributes
    ----------
    id, short, where, paper : str
        From the registry.
    ours : str
        Our number(s), formatted.
    verdict : Outcome
        The verdict (prints as its word).
    reason : str
        Why, in sentences, with the numbers that decided it.
    inputs : list of str
        Result files read.
    evidence : Evidence or None
        What the criterion found, typed (None for the frozen records of v1 and v2, which
        keep their words only).
    history : dict
        Earlier criteria versions' verdicts on the same paper sentence,
        ``{version: {claim id: verdict word}}``.
    """

    id: str
    short: str
    where: str
    paper: str
    ours: str
    verdict: Outcome
    reason: str
    inputs: list[str]
    evidence: Evidence | None = None
    history: dict[str, dict[str, str]] = field(default_factory=dict)

    @property
    def comparisons(self) -> tuple[Comparison, ...]:
        """The comparisons the verdict combined (empty for kinds without any)."""
        return self.evidence.comparisons if self.evidence is not None else ()

    @property
    def record(self) -> dict[str, Any]:
        """The machine-readable summary: ``{id, kind, verdict, reason, effect, interval,
        band, unit, direction, pair}`` (empty without evidence)."""
        if self.evidence is None:
            return {}
        return {"id": self.id, "kind": self.evidence.kind, "verdict": str(self.verdict),
                **self.evidence.summary()}

    def sentence(self) -> str:
        """The evidence's plain sentence (a frozen record: its short and its word)."""
        if self.evidence is not None:
            return self.evidence.sentence()
        return f"{self.short}: {self.verdict}."

    def with_history(self, history: Mapping[str, Mapping[str, str]]) -> Verdict:
        """A copy with ``history`` (earlier versions' verdicts) attached."""
        return replace(self, history={k: dict(v) for k, v in history.items()})

    def as_dict(self) -> dict[str, Any]:
        """The JSON record: ``{id, short, where, paper, ours, verdict, reason, sentence,
        inputs, history}``, with ``evidence`` (:meth:`Evidence.as_dict`) and ``record``
        where there is evidence."""
        out = {"id": self.id, "short": self.short, "where": self.where, "paper": self.paper,
               "ours": self.ours, "verdict": str(self.verdict), "reason": self.reason,
               "sentence": self.sentence(), "inputs": list(self.inputs),
               "history": {k: dict(v) for k, v in self.history.items()}}
        if self.evidence is not None:
            out["evidence"] = store.to_jsonable(self.evidence.as_dict())
            out["record"] = store.to_jsonable(self.record)
        return out

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Verdict:
        """Read back a record of :meth:`as_dict` (``claims.json``), its evidence typed."""
        missing = [k for k in ("id", "short", "where", "paper", "ours", "verdict", "reason",
                               "inputs") if k not in d]
        if missing:
            raise ValueError(f"verdict record {d.get('id')!r} lacks {', '.join(missing)}")
        ev = d.get("evidence")
        return cls(str(d["id"]), d["short"], d["where"], d["paper"], d["ours"],
                   Outcome(d["verdict"]), d["reason"], list(d["inputs"]),
                   None if ev is None else evidence_from_dict(ev),
                   {k: dict(v) for k, v in (d.get("history") or {}).items()})


class Criterion:
    """One claim of the registry judged by one kind's rule.

    Parameters
    ----------
    spec : mapping
        The claim as typed in the registry (``id``, ``short``, ``where``, ``paper``,
        ``says``, ``kind``, ``inputs``, ``criterion`` and the kind's own fields).
    settings : mapping
        The criteria version's shared settings (``steady_state``, ``oscillation``, …).
    """

    kind: ClassVar[str] = ""
    #: The registry fields this kind needs beyond the common ones.
    needs: ClassVar[tuple[str, ...]] = ()

    def __init__(self, spec: Mapping[str, Any], settings: Mapping[str, Any] | None = None
                 ) -> None:
        missing = [k for k in self.needs if k not in spec]
        if missing:
            raise ValueError(f"claim {spec.get('id')!r} of kind {self.kind!r} lacks "
                             f"{', '.join(missing)}")
        self.spec = dict(spec)
        self.settings = dict(settings or {})

    @property
    def id(self) -> str:
        return str(self.spec["id"])

    @property
    def says(self) -> str:
        """The paper's statement in plain words (the registry's ``says``, else its
        ``short``)."""
        return str(self.spec.get("says") or self.spec["short"])

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.id!r})"

    def with_window(self, window: float) -> Criterion:
        """The same criterion with the steady-state window starting at ``window`` s
        (kinds without a window return themselves)."""
        return self

    def judge(self, inp: Inputs, rule: IntervalRule) -> Evidence:  # pragma: no cover
        raise NotImplementedError

    def evaluate(self, inputs: Any, rule: IntervalRule, *, check: bool = True) -> Verdict:
        """The verdict on the claim; ``inputs``: an :class:`Inputs`, a results folder, a
        sequence of folders or a :class:`wmrcore.paths.Outputs`.

        Raises
        ------
        MissingInput
            When an input file is missing (naming it).
        ValueError
            When an input file lacks what the claim needs.
        """
        inp = inputs if isinstance(inputs, Inputs) else Inputs(inputs, check=check)
        ev = self.judge(inp, rule)
        c = self.spec
        return Verdict(c["id"], c["short"], c["where"], c["paper"], ev.ours(), ev.outcome,
                       ev.why(), inp.described() or list(c["inputs"]), ev)

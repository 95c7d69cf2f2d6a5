"""The criteria in force (v3) as a declared list of criterion instances and one rule.

The version is a section of the claims registry (``criteria_v3`` of
``data/paper/claims.json``): its shared settings, its rule (``interval_rule``: the
settings of :class:`wmrcore.outcome.IntervalRule`) and its claims, each turned into the
instance of its kind's class (:data:`wmrcore.claims.kinds.KINDS`).
:meth:`CriteriaVersion.evaluate` judges every claim; :meth:`CriteriaVersion.sensitivity`
varies the rule's threshold and floor jointly and the steady-state window.  The earlier
versions are frozen records (:mod:`wmrcore.claims.records`), never evaluated.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .. import paper
from ..outcome import IntervalRule, Outcome
from .engine import Criterion, Verdict
from .inputs import MissingInput
from .kinds import KINDS, criterion
from .registry import check_claims

__all__ = ["LIVE", "CriteriaVersion", "load_version", "live_rule", "history_of"]

#: The one live version and its registry section.
LIVE: dict[str, str] = {"v3": "criteria_v3"}


@dataclass(frozen=True)
class CriteriaVersion:
    """One criteria version: its name, registry section and criterion instances."""

    name: str
    section: dict[str, Any]
    criteria: tuple[Criterion, ...]

    def rule(self, *, floor_rms: float | None = None, rel_min: float | None = None
             ) -> IntervalRule:
        """The version's interval rule (``floor_rms``/``rel_min`` override, for the
        sensitivity)."""
        t = self.section["interval_rule"]
        return IntervalRule(rel_min=float(t["rel_min"] if rel_min is None else rel_min),
                            floor_rms=float(t["floor_rms"] if floor_rms is None else floor_rms),
                            level=float(t["level"]))

    def by_id(self, claim_id: str) -> Criterion:
        for c in self.criteria:
            if c.id == claim_id:
                return c
        raise ValueError(f"criteria {self.name} has no claim {claim_id!r}")

    def evaluate(self, results_dir: Any, *, rule: IntervalRule | None = None,
                 window: float | None = None, check: bool = True,
                 history: Mapping[str, Sequence[Verdict]] | None = None,
                 on_missing: str = "raise") -> list[Verdict]:
        """Every claim's verdict; ``history`` ``{version: verdicts}`` attaches the frozen
        versions' verdicts on the same paper sentence (each claim's ``v1``/``v2`` links).

        ``on_missing``: "raise" (a missing input file raises
        :class:`~wmrcore.claims.inputs.MissingInput`, naming it) or "pending" (the claim's
        verdict is "pending", the reason names the file).
        """
        if on_missing not in ("raise", "pending"):
            raise ValueError(f"on_missing must be 'raise' or 'pending', got {on_missing!r}")
        rule = rule or self.rule()
        out = []
        for crit in self.criteria:
            c = crit.with_window(window) if window is not None else crit
            try:
                v = c.evaluate(results_dir, rule, check=check)
            except MissingInput as exc:
                if on_missing == "raise":
                    raise
                s = crit.spec
                v = Verdict(s["id"], s["short"], s["where"], s["paper"], "—",
                            Outcome.PENDING, f"input file {' or '.join(exc.names)} of the "
                            "verdict is missing", list(s["inputs"]))
            if history is not None:
                v = v.with_history(history_of(crit.spec, history))
            out.append(v)
        return out

    def sensitivity(self, results_dir: Any, *, check: bool = True) -> dict[str, Any]:
        """How the verdicts move with the rule's threshold and floor (jointly) and with the
        steady-state window.

        Returns
        -------
        dict
            ``{"floor": {"0.5": {id: verdict}, …}, "window": {"10": {…}, …}, "floors_mm",
            "windows_s", "grid": {"<rel %>/<floor mm>": {id: verdict}}, "rels_pct"}``.
        """
        t = self.section["interval_rule"]
        floors = [float(f) for f in t["floor_sensitivity"]]
        rels = [float(r) for r in t["rel_sensitivity"]]
        windows = [float(w) for w in self.section["steady_state"]["window_sensitivity"]]
        out: dict[str, Any] = {"floors_mm": [1000 * f for f in floors], "windows_s": windows,
                               "floor": {}, "window": {}, "rels_pct": [100 * r for r in rels]}
        for f in floors:
            out["floor"][f"{1000 * f:g}"] = {v.id: v.verdict for v in self.evaluate(
                results_dir, rule=self.rule(floor_rms=f), check=check)}
        out["grid"] = {f"{100 * r:g}/{1000 * f:g}": {v.id: v.verdict for v in self.evaluate(
            results_dir, rule=self.rule(floor_rms=f, rel_min=r), check=check)}
            for r in rels for f in floors}
        steady = [c for c in self.criteria if c.kind == "steady_group"]
        for w in windows:
            out["window"][f"{w:g}"] = {c.id: c.with_window(w).evaluate(
                results_dir, self.rule(), check=check).verdict for c in steady}
        return out


def history_of(spec: Mapping[str, Any], history: Mapping[str, Sequence[Verdict]]
               ) -> dict[str, dict[str, str]]:
    """``{version: {claim id: verdict}}`` of the frozen versions a claim links
    (``"v1": id or [ids]``, ``"v2": id``); a version always gets an entry (empty when the
    claim is new in a later version)."""
    out = {}
    for name, verdicts in history.items():
        ids = spec.get(name) or []
        ids = [ids] if isinstance(ids, str) else list(ids)
        by = {v.id: v for v in verdicts}
        out[name] = {i: str(by[i].verdict) for i in ids if i in by}
    return out


def load_version(name: str = "v3", registry: Mapping[str, Any] | None = None
                 ) -> CriteriaVersion:
    """The criteria version ``name`` (only "v3" is live) from the registry, checked."""
    if name not in LIVE:
        raise ValueError(f"criteria version must be one of {', '.join(LIVE)} (v1 and v2 are "
                         f"frozen records: wmrcore.claims.records), got {name!r}")
    reg = registry if registry is not None else paper.claims_registry()
    sec = reg.get(LIVE[name])
    if not isinstance(sec, Mapping):
        raise ValueError(f"the claims registry has no {LIVE[name]!r} section")
    check_claims(sec.get("claims", []), KINDS, LIVE[name])
    settings = {k: v for k, v in sec.items() if k != "claims"}
    return CriteriaVersion(name, dict(sec), tuple(criterion(c, settings)
                                                  for c in sec["claims"]))


def live_rule(registry: Mapping[str, Any] | None = None) -> IntervalRule:
    """The interval rule of the criteria in force, as declared in the registry."""
    return load_version("v3", registry).rule()

"""Criteria v1 and v2 as frozen, dated records (book chapter "What reproduced").

Only one criteria version is evaluated: v3 (:mod:`wmrcore.claims.versions`).  The earlier
ones are kept as records in the registry (``data/paper/claims.json``): ``v1_record`` and
``v2_record``, each with the date it was frozen, the run (date and git revision) that
computed its verdicts last, a text, and the verdicts as computed then; v2's also keeps the
sensitivity of its verdicts to its tie rule.  :func:`frozen_verdicts` reads them back as
:class:`~wmrcore.claims.engine.Verdict` records (without evidence), for the v1 and v2
columns beside every v3 verdict; they are never evaluated again, so a rerun with other
parameters shows the reference's frozen words, labelled as such.

v1 (its criteria: the registry's ``claims``) was fixed before any result was read; most of
its kinds read the nested cost files the long cost tables replaced.  v2
(``criteria_v2``) was written after exploratory results and judged comparisons by a tie
rule; v3 replaced it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .. import paper
from ..outcome import Outcome
from .engine import Verdict

__all__ = ["FROZEN", "frozen_record", "frozen_verdicts", "v1_verdicts", "v2_verdicts",
           "v2_sensitivity"]

#: Frozen version → (record section, criteria section, its verdict words).
FROZEN: dict[str, tuple[str, str, tuple[Outcome, ...]]] = {
    "v1": ("v1_record", "claims", (Outcome.REPRODUCED, Outcome.PARTLY,
                                   Outcome.NOT_REPRODUCED)),
    "v2": ("v2_record", "criteria_v2", (Outcome.REPRODUCED, Outcome.PARTLY,
                                        Outcome.NOT_REPRODUCED,
                                        Outcome.INDISTINGUISHABLE_HERE)),
}


def frozen_record(name: str, registry: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The record of the frozen version ``name`` ("v1" or "v2"), checked: every verdict
    names a claim of that version and one of its words."""
    if name not in FROZEN:
        raise ValueError(f"frozen version must be one of {', '.join(FROZEN)}, got {name!r}")
    section, criteria, words = FROZEN[name]
    reg = registry if registry is not None else paper.claims_registry()
    rec = reg.get(section)
    if not isinstance(rec, Mapping) or not isinstance(rec.get("verdicts"), list):
        raise ValueError(f"the claims registry has no {section!r} with a list of verdicts")
    crit = reg.get(criteria, [])
    claims = crit.get("claims", []) if isinstance(crit, Mapping) else crit
    ids = {c["id"] for c in claims}
    for v in rec["verdicts"]:
        if v.get("id") not in ids:
            raise ValueError(f"{section}: verdict {v.get('id')!r} names no {name} claim")
        if v.get("verdict") not in words:
            raise ValueError(f"{section}: {v['id']!r} has verdict {v.get('verdict')!r}, not "
                             f"one of {', '.join(words)}")
    return dict(rec)


def frozen_verdicts(name: str, registry: Mapping[str, Any] | None = None) -> list[Verdict]:
    """The frozen verdicts of ``name``, in the registry's order."""
    return [Verdict(v["id"], v["short"], v["where"], v["paper"], v["ours"],
                    Outcome(v["verdict"]), v["reason"], list(v["inputs"]))
            for v in frozen_record(name, registry)["verdicts"]]


def v1_verdicts(registry: Mapping[str, Any] | None = None) -> list[Verdict]:
    """The frozen v1 verdicts."""
    return frozen_verdicts("v1", registry)


def v2_verdicts(registry: Mapping[str, Any] | None = None) -> list[Verdict]:
    """The frozen v2 verdicts."""
    return frozen_verdicts("v2", registry)


def v2_sensitivity(registry: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The sensitivity of the v2 verdicts, frozen with them (the shape of
    :meth:`wmrcore.claims.versions.CriteriaVersion.sensitivity`)."""
    rec = frozen_record("v2", registry)
    if "sensitivity" not in rec:
        raise ValueError("v2_record keeps no 'sensitivity'")
    return dict(rec["sensitivity"])

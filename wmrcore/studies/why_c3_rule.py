"""The rule of the explanation study "Why C3 does not win": when a factor explains a penalty.

Declared in ``data/paper/why_c3.json`` (:func:`wmrcore.paper.why_c3_declaration`) before
the study computed anything.  Every paired comparison of the study goes through
:func:`compare_pair` — one function, under criteria v3's interval rule
(:func:`v3_rule`, the settings of ``criteria_v3`` in ``data/paper/claims.json``) — and
every relation word is a :class:`wmrcore.outcome.Relation`.

The rule (the declaration's ``rule`` section): a counterfactual run removes one factor
from its *baseline* run; it **explains** a pair's penalty in one experiment if the pair's
relation in the baseline is ``higher`` and in the counterfactual ``equal`` or ``lower``.
``undecided`` explains nothing (the data cannot tell at that size); a baseline that is
not ``higher`` has no penalty to explain.  :func:`explain` applies it to every
counterfactual and :func:`answer` says what is reported: the one factor, the several
factors (each removes the penalty alone), or none (then the factor that lowers the mean
difference most is named).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from enum import StrEnum
from typing import Any

from numpy.typing import ArrayLike

from ..outcome import Comparison, IntervalRule, Relation

__all__ = ["Status", "v3_rule", "compare_pair", "explain", "answer"]


class Status(StrEnum):
    """What one counterfactual does to a pair's penalty (the declaration's words)."""

    EXPLAINS = "explains"
    DOES_NOT_EXPLAIN = "does not explain"
    UNDECIDED = "undecided at this size"
    NO_PENALTY = "no penalty in its baseline"


def v3_rule(registry: Mapping[str, Any] | None = None) -> IntervalRule:
    """The interval rule of the criteria in force (v3), with the settings of
    ``data/paper/claims.json`` (:func:`wmrcore.claims.live_rule`).

    Parameters
    ----------
    registry : mapping, optional
        The claims registry (default :func:`wmrcore.paper.claims_registry`).
    """
    from ..claims import live_rule

    return live_rule(registry)


def compare_pair(a_values: ArrayLike, b_values: ArrayLike, a: str, b: str, *,
                 scale: str = "cost", duration: float | None = None,
                 rule: IntervalRule | None = None) -> Comparison:
    """``a − b`` paired member by member (one value each: a deterministic run) under the
    v3 interval rule — the one comparison of the study.

    Parameters
    ----------
    a_values, b_values : array_like, shape (n,)
        Paired values: costs CΦ (eq. 23) over ``duration`` seconds (``scale="cost"``) or
        RMS errors [m] (``scale="rms"``).
    a, b : str
        The controllers.
    scale : {"cost", "rms"}
    duration : float, optional
        Integration time of the costs [s] (needed for ``scale="cost"``).
    rule : IntervalRule, optional
        Default :func:`v3_rule`.
    """
    return (rule if rule is not None else v3_rule()).compare(
        a_values, b_values, a=a, b=b, scale=scale, duration=duration)


def _relation(c: Mapping[str, Any] | Comparison) -> Relation:
    return c.relation if isinstance(c, Comparison) else Relation(c["relation"])


def _diff(c: Mapping[str, Any] | Comparison) -> float:
    return float(c.diff if isinstance(c, Comparison) else c["diff"])


def explain(comparisons: Mapping[str, Mapping[str, Any] | Comparison],
            against: Mapping[str, str]) -> dict[str, dict[str, Any]]:
    """The status of every counterfactual of one pair in one experiment.

    Parameters
    ----------
    comparisons : mapping run id → Comparison (or its ``as_dict()``)
        The pair's comparison in every run of the study (baselines and counterfactuals).
    against : mapping counterfactual id → baseline run id
        The run each counterfactual is set against (the declaration's ``against``).
        Counterfactuals without a comparison (not run) are left out.

    Returns
    -------
    dict
        ``{counterfactual: {"status": Status, "relation": Relation, "baseline": id,
        "baseline_relation": Relation, "change": diff − baseline diff}}``.

    Raises
    ------
    ValueError
        If a counterfactual's baseline run has no comparison.
    """
    out: dict[str, dict[str, Any]] = {}
    for cf, base in against.items():
        if cf not in comparisons:
            continue
        if base not in comparisons:
            raise ValueError(f"counterfactual {cf!r} is set against {base!r}, which has no "
                             "comparison (run it, or leave the counterfactual out)")
        rb, rc = _relation(comparisons[base]), _relation(comparisons[cf])
        if rb != Relation.HIGHER:
            status = Status.NO_PENALTY
        elif rc in (Relation.EQUAL, Relation.LOWER):
            status = Status.EXPLAINS
        elif rc == Relation.UNDECIDED:
            status = Status.UNDECIDED
        else:
            status = Status.DOES_NOT_EXPLAIN
        out[cf] = {"status": status, "relation": rc, "baseline": base,
                   "baseline_relation": rb,
                   "change": _diff(comparisons[cf]) - _diff(comparisons[base])}
    return out


def answer(statuses: Mapping[str, Mapping[str, Any]],
           order: Sequence[str] | None = None) -> dict[str, Any]:
    """What the study reports for one pair in one experiment (the declaration's ``one``,
    ``several`` and ``none``).

    Parameters
    ----------
    statuses : mapping
        :func:`explain`'s result.
    order : sequence of str, optional
        The declaration's order of the counterfactuals (the order they are named in).

    Returns
    -------
    dict
        ``{"kind": "one" | "several" | "none" | "no penalty", "factors": [ids that
        explain], "undecided": [ids], "largest_drop": id or None}``; ``largest_drop`` (for
        ``none``) is the counterfactual that lowers the mean difference most against its
        baseline (None when none lowers it).
    """
    ids = [i for i in (order or list(statuses)) if i in statuses]
    explains = [i for i in ids if statuses[i]["status"] == Status.EXPLAINS]
    undecided = [i for i in ids if statuses[i]["status"] == Status.UNDECIDED]
    with_penalty = [i for i in ids if statuses[i]["status"] != Status.NO_PENALTY]
    drops = [i for i in with_penalty if statuses[i]["change"] < 0]
    largest = min(drops, key=lambda i: (statuses[i]["change"], ids.index(i))) if drops \
        else None
    if not with_penalty:
        kind = "no penalty"
    elif len(explains) == 1:
        kind = "one"
    elif explains:
        kind = "several"
    else:
        kind = "none"
    return {"kind": kind, "factors": explains, "undecided": undecided,
            "largest_drop": largest if kind == "none" else None}

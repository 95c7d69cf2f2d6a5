"""The registry of criterion kinds: the ``kind`` of a claim in ``data/paper/claims.json``
→ the :class:`~wmrcore.claims.engine.Criterion` subclass that judges it (each returns the
evidence class of the same kind, :data:`wmrcore.claims.evidence.EVIDENCE`)."""

from __future__ import annotations

from .engine import Criterion
from .kinds_mce import (
    FractionBelowMin,
    MCEPaired,
    SampleSize,
    SeedOrderingPaired,
    Table1GainsCost,
    Table1Minima,
)
from .kinds_section3 import Convergence, ConvergenceOrder
from .kinds_section5 import Group, Highest, Lowest, OrderPaired, Oscillation, SteadyGroup
from .kinds_sizes import ImprovementBand, RatioBand

__all__ = ["KINDS", "criterion"]

#: kind → class, one entry per kind.
KINDS: dict[str, type[Criterion]] = {cls.kind: cls for cls in (
    Table1Minima, Table1GainsCost, FractionBelowMin, MCEPaired, SeedOrderingPaired,
    SampleSize, Convergence, ConvergenceOrder, Lowest, Highest, Group, SteadyGroup,
    OrderPaired, Oscillation, RatioBand, ImprovementBand)}


def criterion(spec: dict, settings: dict | None = None) -> Criterion:
    """The criterion instance of one registry claim; ``ValueError`` on an unknown kind."""
    kind = spec.get("kind")
    if kind not in KINDS:
        raise ValueError(f"claim {spec.get('id')!r} has unknown kind {kind!r} (known: "
                         f"{', '.join(sorted(KINDS))})")
    return KINDS[kind](spec, settings)

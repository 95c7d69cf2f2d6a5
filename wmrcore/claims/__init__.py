"""The paper's claims and their verdicts (book chapter "What reproduced").

The claims are *data*: ``data/paper/claims.json`` types each claim once — where the paper
makes it, its number or wording, the result files it is judged on, and the criterion of
each verdict under each criteria version.  The verdict engine, by topic:

* :mod:`~wmrcore.claims.engine` — :class:`Criterion` (one class per kind of claim, with
  ``evaluate(inputs, rule) -> Verdict``) and the :class:`Verdict`; the vocabulary, the one
  interval rule and the one ``combine()`` are :mod:`wmrcore.outcome`, the numbers of a
  paired comparison :mod:`wmrcore.paired`;
* :mod:`~wmrcore.claims.evidence` and :mod:`~wmrcore.claims.evidence_orderings`,
  :mod:`~wmrcore.claims.evidence_sizes`, :mod:`~wmrcore.claims.evidence_checks` — the
  typed evidence of each kind, which words itself (``ours``, ``why``, ``reason``,
  ``sentence``) and reads back from ``claims.json`` (:func:`evidence_from_dict`);
* :mod:`~wmrcore.claims.kinds_mce`, :mod:`~wmrcore.claims.kinds_section3`,
  :mod:`~wmrcore.claims.kinds_section5`, :mod:`~wmrcore.claims.kinds_sizes` — the kinds;
  :mod:`~wmrcore.claims.kinds` — the registry kind → class;
* :mod:`~wmrcore.claims.versions` — the criteria in force (v3) as a declared list of
  instances, its evaluation and its sensitivity; :mod:`~wmrcore.claims.records` — v1 and
  v2 as frozen, dated records;
* :mod:`~wmrcore.claims.inputs`, :mod:`~wmrcore.claims.readings` — the result files (the
  long cost tables for the experiments), resolved run-else-reference;
* :mod:`~wmrcore.claims.page` — the book's pages (page one's counts, the chapter, the
  moves, the erratum, the sensitivity); :mod:`~wmrcore.claims.registry` and
  :mod:`~wmrcore.claims.render` — the v1 criteria and their table;
* :mod:`~wmrcore.claims.comparison` — a controller of one's own beside C1–C6;
  :mod:`~wmrcore.claims.errata` — the quantities the paper leaves open.

Nothing is typed twice: when a result file changes, the verdict follows.  A verdict whose
input file is missing raises :class:`MissingInput` naming the file
(``on_missing="raise"``, the default); ``on_missing="pending"`` marks the claim "pending"
instead.
"""

from __future__ import annotations

from ..mce.theorem1 import sample_size
from .comparison import comparison_markdown, controller_comparison
from .engine import Criterion, Verdict
from .errata import open_quantities, open_quantities_markdown
from .evidence import Evidence, evidence_from_dict
from .inputs import REPEATABILITY_FILES, Inputs, MissingInput
from .records import frozen_record, frozen_verdicts, v1_verdicts, v2_sensitivity, v2_verdicts
from .registry import (
    ALL,
    CLAIMS_FILE,
    COMPARISON,
    INTERPOLATION,
    VERDICTS,
    criteria_markdown,
    load_claims,
)
from .render import summary_markdown, table_markdown
from .versions import CriteriaVersion, live_rule, load_version

__all__ = ["CLAIMS_FILE", "VERDICTS", "Verdict", "Criterion", "Evidence", "evidence_from_dict",
           "load_claims", "criteria_markdown", "frozen_record", "frozen_verdicts",
           "v1_verdicts", "v2_verdicts", "v2_sensitivity", "CriteriaVersion", "load_version",
           "live_rule", "table_markdown", "summary_markdown", "sample_size", "Inputs",
           "MissingInput", "INTERPOLATION", "COMPARISON", "ALL", "REPEATABILITY_FILES",
           "open_quantities", "controller_comparison", "comparison_markdown",
           "open_quantities_markdown"]

"""The robot experiments of Section 5 (book chapter "The experiments").

A package by topic (``from wmrcore import experiments as ex; ex.run_sinusoid(...)``
reaches every name):

* :mod:`~wmrcore.experiments.gains` — the gain sets (MCE-tuned, Table 1's as printed);
* :mod:`~wmrcore.experiments.runner` — the sinusoid and curvature runs;
* :mod:`~wmrcore.experiments.costs` — the one record they hand on: the long-format cost
  table (typed rows, :class:`CostTable`) that the claims, maps, figures and
  ``verdict_diff.md`` read;
* :mod:`~wmrcore.experiments.summary` — one controller's costs of a case as the figures
  and tables show them (:func:`summarize`, :func:`ranking`);
* :mod:`~wmrcore.experiments.report` — the cost tables as Markdown;
* :mod:`~wmrcore.experiments.headline` — the rule that picks the headline run (the
  typical ensemble member the path and error figures draw);
* :mod:`~wmrcore.experiments.captions` — the captions that name it and its rank.
"""

from __future__ import annotations

from .captions import figure_blocks, headline_markdown, headline_phrase, member_ranks
from .costs import (
    COLUMNS,
    QUANTITIES,
    CostRow,
    CostTable,
    Quantity,
    Reading,
    Run,
    cost_file,
    experiment_rows,
    read_cost_table,
    read_cost_tables,
    write_experiment_costs,
)
from .gains import (
    CONTROLLERS,
    PLACEHOLDER_GAINS,
    gainsets,
    mce_gains,
    mce_origin,
    named_gains,
    parse_gain_set,
    table1_gains,
)
from .headline import (
    RULE,
    HeadlinePick,
    drift_statistic,
    headline_member,
    median_rank,
    pick_headline,
)
from .report import (
    check_duration,
    costs_markdown,
    curvature_costs_markdown,
    effort_markdown,
    steady_state_markdown,
)
from .runner import (
    ENSEMBLE,
    ODOMETRY_PLANTS,
    RADII,
    STEADY_START,
    TUBE,
    ExperimentRuns,
    radius_key,
    run_curvature,
    run_sinusoid,
)
from .summary import CostSummary, ranking, runs_table, summaries, summarize

__all__ = [
    "CONTROLLERS", "PLACEHOLDER_GAINS", "mce_origin", "RADII", "ENSEMBLE", "STEADY_START",
    "TUBE", "ODOMETRY_PLANTS",
    "mce_gains", "table1_gains", "gainsets", "named_gains", "parse_gain_set",
    "ExperimentRuns", "run_sinusoid", "run_curvature", "radius_key",
    "CostSummary", "summarize", "summaries", "ranking", "runs_table",
    "costs_markdown", "curvature_costs_markdown", "check_duration",
    "COLUMNS", "QUANTITIES", "Quantity", "Reading", "Run", "CostRow", "CostTable",
    "cost_file", "experiment_rows",
    "read_cost_table", "read_cost_tables", "write_experiment_costs", "steady_state_markdown",
    "effort_markdown", "RULE", "HeadlinePick", "drift_statistic", "median_rank",
    "pick_headline", "headline_member", "figure_blocks", "headline_markdown",
    "headline_phrase", "member_ranks",
]

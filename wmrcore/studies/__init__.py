"""Studies beyond the paper (book chapter "Studies beyond the paper").

Each a library function that returns plain data (JSON-ready dicts and arrays) for a
notebook to plot and store; every simulation goes through :func:`wmrcore.simulate`,
batched over trials where the inputs allow it.  By topic:

* :mod:`~wmrcore.studies.gains` — the six controllers' gains (:func:`comparison_gains`)
  and plant specs (:func:`plant_spec`);
* :mod:`~wmrcore.studies.sensitivity` — the comparison over a grid of open quantities;
* :mod:`~wmrcore.studies.order` — the interpolation family of order ``n = 0 … 5``;
* :mod:`~wmrcore.studies.psi_dot` — ψ̇ez by closed form vs backward difference;
* :mod:`~wmrcore.studies.fold` — the fold of eq. 16 and the root choices
  (:class:`RootChoice`);
* :mod:`~wmrcore.studies.mce_seeds` — repeated small MCEs (a fallback input of the claims);
* :mod:`~wmrcore.studies.why_c3` — the explanation study "Why C3 does not win"
  (:func:`why_c3_study`; its runs :mod:`~wmrcore.studies.why_c3_runs`, rule
  :mod:`~wmrcore.studies.why_c3_rule`, time split and limit intervals
  :mod:`~wmrcore.studies.why_c3_accrual`, text :mod:`~wmrcore.studies.why_c3_report`).

:func:`convergence_study` (Section 3's claim) lives in :mod:`~wmrcore.studies.decay`.
"""

from __future__ import annotations

from .decay import convergence_study
from .fold import ROOT_CHOICES, RootChoice, fold_curve, root_choice_study
from .gains import (
    ALL,
    COMPARISON,
    DEFAULT_COMPARISON_GAINS,
    INTERPOLATION,
    comparison_gains,
    plant_spec,
    table1_gains,
)
from .mce_seeds import mce_seed_minima
from .order import draw_gains, order_study
from .psi_dot import chattering, psi_dot_study
from .sensitivity import SENSITIVITY_AXES, sensitivity, sensitivity_summary
from .why_c3 import why_c3_study
from .why_c3_runs import retuned_gains

__all__ = ["ALL", "INTERPOLATION", "COMPARISON", "DEFAULT_COMPARISON_GAINS", "table1_gains",
           "comparison_gains", "plant_spec", "SENSITIVITY_AXES",
           "sensitivity", "sensitivity_summary", "order_study", "psi_dot_study", "chattering",
           "fold_curve", "RootChoice", "ROOT_CHOICES", "root_choice_study",
           "convergence_study", "mce_seed_minima", "draw_gains", "why_c3_study",
           "retuned_gains"]

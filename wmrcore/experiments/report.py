"""The experiments' cost tables as Markdown (the chapter includes them as snippets)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from .. import metrics
from ..outcome import IntervalRule
from ..paired import mean_interval
from ..reporting import markdown_table
from .costs import CostTable
from .runner import STEADY_START
from .summary import CostSummary, summaries

__all__ = ["costs_markdown", "curvature_costs_markdown", "steady_state_markdown",
           "effort_markdown", "check_duration"]


def check_duration(duration: float, T: float, what: str = "tf") -> float:
    """A run long enough for the steady-state and effort tables: its last sample at least
    two periods past the window's start (``t_K ≥ STEADY_START + 2T``, ``K = ⌊tf/T⌋``, the
    runs' own rule).  The pipeline calls it on a notebook's effective parameters before
    any notebook runs.

    Raises
    ------
    ValueError
        Naming ``what`` and the shortest accepted duration.
    """
    need = STEADY_START + 2 * T
    if not math.floor(duration / T + 1e-9) * T >= need:
        raise ValueError(f"{what} must be >= {need:g} s (accepted range [{need:g}, inf)): the "
                         f"tables' steady-state window starts at {STEADY_START:g} s and needs "
                         f"two samples; got {duration:g} s")
    return float(duration)


def _fmt(v: float | None) -> str:
    return "–" if v is None else f"{v:.4f}"


def _source_note(sources: Mapping[str, str], plant: str) -> str:
    mce = sources.get("mce", "")
    note = (f"Plant: `{plant}`. MCE gains: "
            + ("**placeholder gains** (the MCE result did not exist when this ran)"
               if mce.startswith("placeholder") else f"`{mce}`")
            + f"; Table 1 gains: {sources.get('table1', '')}. "
            "Cost = CΦ of eq. 23 [m² s] at the axle centre; point a = C4's control point "
            "(true pose, headline run).")
    return note


#: Level of the interval of a mean in the tables: the interval rule's (the verdicts').
LEVEL = IntervalRule().level


def _believed(table: CostTable, experiment: str, case: str, gainset: str, controller: str
              ) -> tuple[str, str]:
    """The believed-pose cost the verdicts read: the ensemble mean and its Student-t
    interval at :data:`LEVEL` (the one run, and "–", without an ensemble)."""
    if not table.members(experiment, case, gainset):
        return _fmt(table.get(experiment, case, gainset, controller, "headline",
                              "cost_believed")), "–"
    ens = table.ensemble(experiment, case, gainset, "cost_believed", [controller])
    m, ci = mean_interval(ens[controller], LEVEL)
    return _fmt(m), "–" if ci is None else f"{ci[0]:.4f}–{ci[1]:.4f}"


def _true_cells(e: CostSummary) -> list[str]:
    if e.mean is None:
        return [_fmt(e.headline), "–"]
    return [_fmt(e.mean), f"{e.q05:.3f}–{e.q95:.3f}"]


_NOISE_NOTE = (" Every controller sees the same odometry noise (common random numbers) in "
               "every ensemble member. *Noise-free*: odometry off, the controller sees the "
               "true pose.")
_WHICH = ("The first columns are what the verdicts judge: the cost on the pose the robot "
          "believed, the mean over the odometry-noise ensemble with its "
          f"{100 * LEVEL:g} % interval; the true pose (the simulated robot's actual pose) "
          "stands beside, with its 5–95 % range over the ensemble.")


def costs_markdown(table: CostTable, sources: Mapping[str, str], plant: str,
                   experiment: str = "sinusoid", case: str = "all") -> str:
    """The sinusoid cost table (both gain sets) as a Markdown table, from the cost table:
    the believed-pose mean with its interval first, the true pose beside."""
    header = ["gains", "controller", "believed pose: mean", f"{100 * LEVEL:g} % interval",
              "true pose: mean", "true pose: 5–95 %", "noise-free", "C4 point a"]
    rows = [[gs, c, *_believed(table, experiment, case, gs, c), *_true_cells(e),
             _fmt(e.noise_free), _fmt(e.control_point)]
            for gs, per in summaries(table, experiment, case).items() for c, e in per.items()]
    return (markdown_table(header, rows) + "\n" + _WHICH + " " + _source_note(sources, plant)
            + _NOISE_NOTE + "\n")


def curvature_costs_markdown(table: CostTable, sources: Mapping[str, str], plant: str,
                             cases: Sequence[str], experiment: str = "curvature") -> str:
    """The curvature cost table (per circle and summed, both gain sets) as Markdown;
    ``cases``: the circles' keys (the summed case ``"sum"`` is added).  Believed pose
    first (per circle the mean, summed the mean with its interval), the true pose's sum
    beside."""
    keys = [*cases, "sum"]
    per = {k: summaries(table, experiment, k) for k in keys}
    header = ["gains", "controller", *(f"believed, R = {k} m" for k in cases),
              "believed pose, sum: mean", f"{100 * LEVEL:g} % interval",
              "true pose, sum: mean", "sum, noise-free", "sum, C4 point a (headline)"]
    rows = []
    for gs, t in per["sum"].items():
        for c, s in t.items():
            circles = [_believed(table, experiment, k, gs, c)[0] for k in cases]
            rows.append([gs, c, *circles, *_believed(table, experiment, "sum", gs, c),
                         _true_cells(s)[0], _fmt(s.noise_free), _fmt(s.control_point)])
    return (markdown_table(header, rows) + "\n" + _WHICH + " " + _source_note(sources, plant)
            + _NOISE_NOTE + "\n")


def steady_state_markdown(table: Any, experiment: str, cases: Sequence[str],
                          controllers: Sequence[str]) -> str:
    """Steady-state RMS error [mm] (believed and true pose, ensemble mean; noise-free) and
    the time into the 5 cm tube, per case and controller, from a cost table."""
    rows = []
    for case in cases:
        has_ens = bool(table.members(experiment, case, "mce"))
        for c in controllers:
            def mean(q, case=case, c=c):
                return float(table.ensemble(experiment, case, "mce", q, [c])[c].mean())

            nf = table.get(experiment, case, "mce", c, "noise_free", "rms_ss_true")
            te = table.get(experiment, case, "mce", c, "noise_free", "tube_entry_true")
            rows.append([case, c,
                         f"{1000 * mean('rms_ss_believed'):.1f}" if has_ens else "–",
                         f"{1000 * mean('rms_ss_true'):.1f}" if has_ens else "–",
                         f"{1000 * nf:.1f}", "never" if te == float("inf") else f"{te:.1f}"])
    return markdown_table(["case", "controller", "believed [mm]", "true [mm]",
                           "noise-free [mm]", "into 5 cm tube [s]"], rows)


def effort_markdown(table: Any, experiment: str, cases: Sequence[str],
                    controllers: Sequence[str]) -> str:
    """Control effort of the noise-free run over the steady-state window, per case.

    The last column is "–" where the reference's turn rate is constant (a circle).
    """
    rows = []
    for case in cases:
        ref = table.get(experiment, case, "mce", "reference", "noise_free", "ref_tv_r")
        for c in controllers:
            e = {q: table.get(experiment, case, "mce", c, "noise_free", f"effort_{q}")
                 for q in ("r2", "at_limit", "tv_u", "tv_r")}
            rows.append([case, c, f"{e['r2']:.4f}", f"{100 * e['at_limit']:.1f} %",
                         f"{e['tv_u']:.4f}", f"{e['tv_r']:.4f}",
                         "–" if (q := metrics.tv_ratio(e["tv_r"], ref)) is None
                         else f"{q:.2f}"])
    return markdown_table(["case", "controller", "∫r² dt [rad²/s]", "at a limit",
                           "TV(u) [m/s²]", "TV(r) [rad/s²]", "TV(r) / TV(r_ref)"], rows)

"""The experiments' cost tables as Markdown (the chapter includes them as snippets)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from .. import metrics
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
            "Cost = CΦ of eq. 23 on the true axle centre; estimate = on the pose the robot "
            "believed; point a = C4's control point.")
    return note


def _noise_cells(e: CostSummary) -> list[str]:
    if e.mean is None:
        return ["–", "–", "–"]
    return [_fmt(e.noise_free), _fmt(e.mean), f"{e.q05:.3f}–{e.q95:.3f}"]


_NOISE_NOTE = (" Every controller sees the same odometry noise (common random numbers): the "
               "headline run (one typical member of the ensemble) and every ensemble member. "
               "*Noise-free*: odometry off, "
               "the controller sees the true pose.")


def costs_markdown(table: CostTable, sources: Mapping[str, str], plant: str,
                   experiment: str = "sinusoid", case: str = "all") -> str:
    """The sinusoid cost table (both gain sets) as a Markdown table, from the cost table."""
    header = ["gains", "controller", "headline run (true pose)", "headline run (estimate)",
              "C4 point a", "noise-free", "mean over noise seeds", "5–95 %"]
    rows = [[gs, c, _fmt(e.headline), _fmt(e.believed), _fmt(e.control_point),
             *_noise_cells(e)]
            for gs, per in summaries(table, experiment, case).items() for c, e in per.items()]
    return markdown_table(header, rows) + "\n" + _source_note(sources, plant) + _NOISE_NOTE + "\n"


def curvature_costs_markdown(table: CostTable, sources: Mapping[str, str], plant: str,
                             cases: Sequence[str], experiment: str = "curvature") -> str:
    """The curvature cost table (per circle and summed, both gain sets) as Markdown;
    ``cases``: the circles' keys (the summed case ``"sum"`` is added)."""
    keys = [*cases, "sum"]
    per = {k: summaries(table, experiment, k) for k in keys}
    noisy = bool(table.members(experiment, "sum", "mce"))
    f = "mean" if noisy else "headline"
    header = ["gains", "controller", *(f"R = {k} m" if k != "sum" else "sum" for k in keys),
              "sum, noise-free", "sum, headline run", "sum, C4 point a (headline)"]
    rows = [[gs, c, *(_fmt(per[k][gs][c].value(f)) for k in keys),
             _fmt(s.noise_free), _fmt(s.headline), _fmt(s.control_point)]
            for gs, t in per["sum"].items() for c, s in t.items()]
    what = ("Per circle and summed: mean over the odometry-noise seeds of the true-pose cost."
            if noisy else "Costs on the true pose.")
    return (markdown_table(header, rows) + "\n" + _source_note(sources, plant) + " " + what
            + (_NOISE_NOTE if noisy else "") + "\n")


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

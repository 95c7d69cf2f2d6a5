"""The experiments chapter's cost tables show what is judged (issue 30): the believed-pose
mean with its interval first, the true pose beside; Fig. 8's legend promises no whisker it
does not draw."""

from __future__ import annotations

import numpy as np
import pytest

from wmrcore import experiments as ex
from wmrcore import paths
from wmrcore.claims import live_rule
from wmrcore.experiments import report
from wmrcore.paired import mean_interval


@pytest.fixture(scope="module")
def tables():
    out = paths.outputs(None)
    return {e: ex.read_cost_table(out.input(f"experiment_costs_{e}.csv"))
            for e in ("sinusoid", "curvature")}


def _rows(md: str) -> list[list[str]]:
    lines = [ln for ln in md.splitlines() if ln.startswith("|")]
    return [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]


def test_the_tables_level_is_the_verdicts():
    assert report.LEVEL == live_rule().level


def test_sinusoid_table_leads_with_the_judged_cost(tables):
    t = tables["sinusoid"]
    md = ex.costs_markdown(t, {"mce": "m", "table1": "t"}, "pioneer")
    head, _, *rows = _rows(md)
    assert head[2:6] == ["believed pose: mean", "95 % interval", "true pose: mean",
                         "true pose: 5–95 %"]
    assert "The first columns are what the verdicts judge" in md
    for r in rows:
        gs, c = r[0], r[1]
        b = t.ensemble("sinusoid", "all", gs, "cost_believed", [c])[c]
        m, ci = mean_interval(b, live_rule().level)
        assert r[2] == f"{m:.4f}" and r[3] == f"{ci[0]:.4f}–{ci[1]:.4f}"
        tr = t.ensemble("sinusoid", "all", gs, "cost_true", [c])[c]
        assert r[4] == f"{np.mean(tr):.4f}"


def test_curvature_table_leads_with_the_judged_sum(tables):
    t = tables["curvature"]
    cases = [k for k in ("1.5", "2.5", "3.5")]
    md = ex.curvature_costs_markdown(t, {"mce": "m", "table1": "t"}, "pioneer", cases)
    head, _, *rows = _rows(md)
    assert head[2:5] == [f"believed, R = {k} m" for k in cases]
    assert head[5] == "believed pose, sum: mean" and head[7] == "true pose, sum: mean"
    r = next(r for r in rows if r[:2] == ["mce", "C1"])
    b = t.ensemble("curvature", "sum", "mce", "cost_believed", ["C1"])["C1"]
    assert r[5] == f"{np.mean(b):.4f}"


def test_fig8_legend_drops_whiskers_it_cannot_show(tables):
    import matplotlib.pyplot as plt

    from wmrcore.plotting import costs

    fig = costs.plot_judged_costs(tables["sinusoid"], "sinusoid", "all")
    labels = [t.get_text() for t in fig.legends[0].get_texts()] if fig.legends else [
        lab for ax in fig.axes for lab in ax.get_legend_handles_labels()[1]]
    believed = next(lab for lab in labels if lab.startswith("believed pose"))
    mean, lo, hi = costs._bar_values(tables["sinusoid"], "sinusoid", "all", "mce",
                                     tables["sinusoid"].controllers("sinusoid", "all", "mce"),
                                     "cost_believed", "ensemble")
    narrow = np.max((hi - lo) / hi.max()) < costs.VISIBLE_WHISKER
    assert ("whiskers" in believed) is not narrow
    drawn = [c for c in fig.axes[0].containers if getattr(c, "errorbar", None) is not None]
    assert bool(drawn) is not narrow          # panel (a): whiskers drawn iff visible
    plt.close(fig)

"""The physics study (wmrcore.maps.physics): cells, options, the deciding cell, its tables.

No physics is run here (a cell costs minutes of MuJoCo): the verdict logic is tested on
hand-built study results whose answers are known, the options against the closed form of
the effective track computed from the ROS description's numbers.
"""

from __future__ import annotations

import json
import re

import pytest

from wmrcore import paper, paths
from wmrcore.maps import physics as ph
from wmrcore.maps import physics_report as rep
from wmrcore.plotting.physics_map import VERDICT_STYLE, plot_physics_verdicts

GRID = {"calibration_mismatch": [-0.2, -0.1, 0.0, 0.1, 0.2], "friction": [1.0, 0.45],
        "latency": [0, 1, 2]}


def test_full_grid_has_every_combination_nominal_first():
    cs = ph.cells(GRID)
    assert len(cs) == 5 * 2 * 3
    assert len(set(cs)) == len(cs)
    assert cs[0] == ph.Cell(0.0, 1.0, 0) == ph.nominal_cell(GRID)


def test_oat_grid_varies_one_axis_at_a_time():
    cs = ph.cells({**GRID, "design": "oat"})
    assert len(cs) == 1 + 4 + 1 + 2
    nom = cs[0]
    for c in cs[1:]:
        differs = [c.mismatch != nom.mismatch, c.friction != nom.friction,
                   c.latency != nom.latency]
        assert sum(differs) == 1


@pytest.mark.parametrize("grid, word", [
    ({**GRID, "friction": []}, "friction"),
    ({**GRID, "latency": [0, 0]}, "latency"),
    ({**GRID, "calibration_mismatch": [-0.1, 0.1]}, "nominal"),
    ({**GRID, "design": "random"}, "design"),
    ({**GRID, "speed": 1}, "unknown"),
    ({**GRID, "friction": [1.0, -0.5]}, "friction"),
    ({**GRID, "latency": [0, 1.5]}, "latency"),
    ({**GRID, "calibration_mismatch": [0.0, 1.5]}, "calibration_mismatch"),
])
def test_bad_grids_are_refused_naming_the_entry(grid, word):
    with pytest.raises(ValueError, match=word):
        ph.cells(grid)


def test_plant_options_scale_the_robots_own_track():
    data = json.loads((paths.REPO_ROOT / "wmrcore/data/p3at_mujoco.json").read_text())
    a, c = data["geometry"]["half_wheelbase"], data["geometry"]["half_track"]
    own = (1 + (a / c) ** 2) * 2 * c
    assert ph.robot_track() == pytest.approx(own, rel=1e-12)
    for m in (-0.2, 0.0, 0.1):
        o = ph.Cell(m, 0.45, 2).plant_options({"timestep": 0.002})
        assert o["effective_track"] == pytest.approx((1 + m) * own, rel=1e-12)
        assert (o["friction"], o["latency"], o["odometry"], o["ekf"], o["timestep"]) == (
            0.45, 2, True, True, 0.002)
    with pytest.raises(ValueError, match="friction"):
        ph.Cell(0.0, 1.0, 0).plant_options({"friction": 0.3})


def test_bad_sizes_fail_before_any_physics():
    with pytest.raises(ValueError, match="ensemble"):
        ph.run_cell(ph.Cell(0.0, 1.0, 0), {}, ensemble=1)
    with pytest.raises(ValueError, match="effective_track"):
        ph.study(GRID, {}, ensemble=2, base={"effective_track": 0.5})


def test_declared_claims_are_the_section5_claims_on_the_cost_tables():
    decl = ph.declaration()
    v3 = paper.claims_registry()["criteria_v3"]["claims"]
    on_tables = [c["id"] for c in v3 if c["inputs"]
                 and all(i.startswith("experiment_costs_") for i in c["inputs"])]
    assert decl["claims"] == on_tables
    assert decl["study"]["calibration_mismatch"] == GRID["calibration_mismatch"]
    assert sorted(float(f) for f in decl["study"]["friction"]) == [0.45, 1.0]
    assert decl["study"]["latency"] == GRID["latency"]


def _result(verdicts_per_cell, grid):
    cs = ph.cells(grid)
    return {"claims": list(verdicts_per_cell[0]), "grid": grid, "ensemble": 2,
            "nominal": cs[0].key,
            "cells": [{"cell": c.as_dict(),
                       "verdicts": {i: {"verdict": w, "ours": f"{i} at {c.key}", "record": {}}
                                    for i, w in v.items()}}
                      for c, v in zip(cs, verdicts_per_cell, strict=True)]}


OAT = {"calibration_mismatch": [-0.2, 0.0, 0.2], "friction": [1.0, 0.45], "latency": [0, 1, 2],
       "design": "oat"}
# cells in order: nominal, m-20, m+20, mu 0.45, L1, L2
R, N, U = "reproduced", "not reproduced", "undecided here"
TABLE = [{"a": R, "b": N, "c": U}, {"a": R, "b": N, "c": U}, {"a": R, "b": N, "c": R},
         {"a": R, "b": N, "c": U}, {"a": R, "b": R, "c": U}, {"a": R, "b": R, "c": N}]


def test_deciding_cell_is_the_nearest_that_moves_the_verdict():
    res = _result(TABLE, OAT)
    a = ph.deciding_cell(res, "a")
    assert (a["moves"], a["holds_in"], a["of"], a["cell"]["key"]) == (False, 6, 6, res["nominal"])
    b = ph.deciding_cell(res, "b")       # moves at L1 (1 step) and L2 (2 steps)
    assert (b["moves"], b["verdict"], b["holds_in"]) == (True, R, 4)
    assert (b["cell"]["latency"], b["cell"]["mismatch"]) == (1, 0.0)
    c = ph.deciding_cell(res, "c")       # moves at m+20 (1 step) and L2 (2 steps)
    assert (c["cell"]["mismatch"], c["verdict"], c["holds_in"]) == (0.2, R, 4)


def test_changes_and_tables_link_each_claim_to_its_cell():
    res = _result(TABLE, OAT)
    primary = {"a": R, "b": R, "c": U}
    assert rep.changes(res, primary) == [{"id": "b", "primary": R, "physics": N, "note": ""}]
    md = rep.study_markdown(res, primary, registry={"criteria_v3": {"claims": []}})
    labels = re.findall(r"^:name: (physics-cell-[a-z0-9-]+)$", md, flags=re.M)
    assert md.count("```{table} Cell ") == 6
    assert len(labels) == len(set(labels)) == 6
    linked = re.findall(r"\{ref\}`[^<`]+<(physics-cell-[a-z0-9-]+)>`", md)
    assert set(linked) <= set(labels)
    assert ph.Cell(0.0, 1.0, 1).anchor in linked and ph.Cell(0.2, 1.0, 0).anchor in linked
    col = rep.claims_column_markdown(res, primary, registry={"criteria_v3": {"claims": []}})
    assert col.count("changes") == 1 and col.count("| same") == 2
    lines = rep.summary_lines(res, primary)
    assert lines[-1] == "changes against the primary robot: b reproduced -> not reproduced"


def test_a_verdict_judged_before_an_erratum_says_so():
    """A study judged before an erratum of the criteria (no 'errata' key, or without the
    erratum's id) marks the claims of the kinds the erratum changed: their difference from
    the primary robot is the erratum's, not the robot's, until the study is recomputed."""
    res = _result(TABLE, OAT)
    reg = {"criteria_v3": {"claims": [{"id": "b", "kind": "ratio_band"},
                                      {"id": "a", "kind": "lowest"}],
                           "errata": [{"id": "v3.1", "applies_to": ["ratio_band"]}]}}
    assert rep.stale(res, reg) == {"b": "v3.1"}
    assert rep.stale({**res, "errata": ["v3.1"]}, reg) == {}
    committed = ph.stored_study()
    if "v3.1" not in committed.get("errata", []):
        assert rep.stale(committed)["curvature_c4_vs_c3"] == "v3.1"
        col = rep.compact_column(committed)["curvature_c4_vs_c3"]
        assert col.endswith("; physics judged before erratum v3.1")


def test_figure_has_a_row_per_claim_and_a_column_per_cell():
    res = _result(TABLE, OAT)
    fig = plot_physics_verdicts(res, {"a": "A"}, note="reduced size")
    img = fig.axes[0].images[0].get_array()
    assert img.shape == (3, 6)
    words = list(VERDICT_STYLE)
    assert img[2, 5] == words.index(N) and img[1, 4] == words.index(R)


def test_factorial_figure_has_a_panel_per_latency_columns_by_friction_and_mismatch():
    cs = ph.cells(GRID)
    # claim "a" is not reproduced exactly in the cell m+10 % / mu 0.45 / L 2
    target = ph.Cell(0.1, 0.45, 2)
    per_cell = [{"a": N if c == target else R, "b": U} for c in cs]
    res = _result(per_cell, {**GRID, "design": "full"})
    fig = plot_physics_verdicts(res, {"a": "A", "b": "B"})
    panels = [ax for ax in fig.axes if ax.images]
    assert len(panels) == 3                      # latency 0, 1, 2, stacked
    words = list(VERDICT_STYLE)
    for lat, ax in zip((0, 1, 2), panels, strict=True):
        img = ax.images[0].get_array()
        assert img.shape == (2, 10)              # 2 claims x (2 frictions x 5 mismatches)
        want = {(0, k): words.index(R) for k in range(10)}
        if lat == 2:
            want[(0, 1 * 5 + 3)] = words.index(N)   # friction index 1, mismatch index 3
        for (r, k), w in want.items():
            assert img[r, k] == w, (lat, r, k)
        assert (img[1] == words.index(U)).all()
    # the nominal cell (m 0, mu 1.0, L 0) is outlined in the first panel only
    outlined = [[p for p in ax.patches if p.get_edgecolor()[:3] == (0.0, 0.0, 0.0)]
                for ax in panels]
    assert [len(o) for o in outlined] == [1, 0, 0]
    assert outlined[0][0].get_x() == pytest.approx(2 - 0.5)


def test_compact_column_links_each_claim_to_its_deciding_cell():
    res = _result(TABLE, OAT)
    col = rep.compact_column(res)
    assert set(col) == {"a", "b", "c"}
    assert col["a"].startswith(f"**{R}** — 6 of 6 cells; no cell moves it")
    b = ph.Cell(0.0, 1.0, 1)
    assert col["b"] == (f"**{N}** — 4 of 6 cells; moves to {R} at "
                        f"{{ref}}`m 0 %, μ 1, L 1 <{b.anchor}>`")
    assert rep.label(ph.Cell(-0.1, 0.45, 2).as_dict()) == "m −10 %, μ 0.45, L 2"
    assert rep.label(ph.Cell(0.2, 1.0, 0).as_dict()) == "m +20 %, μ 1, L 0"


def test_committed_study_is_the_declared_factorial_at_the_full_files_size():
    """data/results/map_physics.json is the declared study: every cell of the declared
    axes, each with a verdict word of the engine for every declared claim, at the size of
    notebooks/params/map_physics.full.yaml (which the notebook then calls full size)."""
    from wmrcore.outcome import Outcome
    from wmrcore.pipeline.params import load_params
    res = ph.stored_study()
    decl = ph.declaration()["study"]
    full = load_params(paths.REPO_ROOT / "notebooks/params/map_physics.full.yaml")
    assert res["grid"] == full["grid"] and res["ensemble"] == full["n_seeds"]
    assert res["grid"]["calibration_mismatch"] == decl["calibration_mismatch"]
    assert sorted(res["grid"]["friction"]) == sorted(float(f) for f in decl["friction"])
    assert res["grid"]["latency"] == decl["latency"]
    want = {c.key for c in ph.cells(res["grid"])}
    assert [c["cell"]["key"] for c in res["cells"]][0] == res["nominal"]
    assert {c["cell"]["key"] for c in res["cells"]} == want and len(want) == 30
    words = {str(o) for o in Outcome}
    for c in res["cells"]:
        assert set(c["verdicts"]) == set(ph.declaration()["claims"])
        assert {v["verdict"] for v in c["verdicts"].values()} <= words


def test_the_declaration_precedes_the_committed_study():
    """The commit that declared the physics reading is an ancestor of the revision that
    computed the committed study (skips where git or the history is not available)."""
    import shutil
    import subprocess

    from wmrcore import store
    git = shutil.which("git")
    prov = store.read_json(paths.RESULTS / "map_physics.json.provenance.json")
    rev = str(prov.get("git_revision") or "").removesuffix("+dirty")
    declared = "ce7d65b38bf3cc5b137891ef25e5b1b2fa2346c0"
    if not git or not rev:
        pytest.skip("no git or no revision in the provenance")
    known = subprocess.run([git, "cat-file", "-e", f"{declared}^{{commit}}"],
                           cwd=paths.REPO_ROOT, capture_output=True, check=False)
    if known.returncode != 0:
        pytest.skip("the declaring commit is not in this clone's history")
    anc = subprocess.run([git, "merge-base", "--is-ancestor", declared, rev],
                         cwd=paths.REPO_ROOT, capture_output=True, check=False)
    assert anc.returncode == 0, f"{declared[:7]} does not precede {rev[:7]}"
    assert rev != declared

"""wmrcore.maps.mce_grid: the MCE over start pose × plant against direct MCE runs, its
comparisons under the criteria's interval rule against an independent paired difference
and the margin by hand, Table 1's reading at hand values, and bad input."""

from __future__ import annotations

import itertools
import json
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from wmrcore import mce, paired, paths
from wmrcore.maps import MCEGrid, mce_grid, start_poses, table1_verdict
from wmrcore.maps.report import mce_grid_markdown, mce_grid_table

# Table 1's minima as printed (independent copy of the paper's numbers)
T1 = {"C1": 0.173, "C2": 0.124, "C3": 0.072}

TF = 6.0
# the sinusoid's start (1 m, 1 m) with its heading atan2(ẏ, ẋ) there
ALIGNED = (1.0, 1.0, math.atan2(0.5 * 2 * math.pi / 30.0, 0.1))
POSES = {"origin": (0.0, 0.0, 0.0), "aligned": ALIGNED}
PLANTS = {"kinematic": "kinematic", "mobilesim": {"plant": "mobilesim"}}
CTRLS = ("C1", "C3")
N = 8


@pytest.fixture(scope="module")
def tiny():
    return mce_grid(POSES, PLANTS, CTRLS, n_trials=N, seed=5, tf=TF)


@pytest.fixture(scope="module")
def direct():
    return {(p, q): mce.run(CTRLS, n_trials=N, seed=5, plant="kinematic" if q == "kinematic"
                            else "mobilesim", x0=x0, tf=TF)
            for p, x0 in POSES.items() for q in PLANTS}


def test_minima_are_those_of_direct_mce_runs(tiny, direct):
    assert set(tiny.cells) == set(direct)
    for key, res in direct.items():
        cell = tiny.cell(*key)
        for c in CTRLS:
            assert cell.minima[c]["cost"] == res.min_cost(c)          # exactly
            assert cell.minima[c]["trial"] == res.best_trial(c)
            assert cell.minima[c]["gains"] == res.best_gains(c)
            assert cell.minima[c]["median"] == float(np.median(res.costs[c]))
    # the cells differ (pose and plant matter) while the gain draws are shared
    r, s = direct[("origin", "kinematic")], direct[("aligned", "mobilesim")]
    np.testing.assert_array_equal(r.gains["C1"], r.gains["C3"])
    np.testing.assert_array_equal(r.gains["C1"], s.gains["C1"])
    assert r.min_cost("C1") != s.min_cost("C1")


def test_verdicts_match_an_independent_paired_compare(tiny, direct):
    outcomes = set()
    for key, res in direct.items():
        cell = tiny.cell(*key)
        # the minima: one value each, no interval
        m = paired.compare([res.min_cost("C3")], [res.min_cost("C1")], a="C3", b="C1",
                           duration=TF)
        v = cell.verdict("C3", "C1")
        assert v["ci"] is None and v["n_pairs"] == 1
        assert (v["diff"], v["rel"], v["rms_diff"]) == (m.diff, m.rel, m.rms_diff)
        # all trials, paired (C1 and C3 draw the same gains)
        p = paired.compare(res.costs["C3"], res.costs["C1"], duration=TF)
        w = cell.verdict("C3", "C1", paired=True)
        assert w["n_pairs"] == N and w["ci"] == list(p.ci)
        # the interval rule by hand: the margin is the larger of 1 % of C1's minimum and
        # the cost that 1 mm of RMS error adds at it; one value each, so the point decides
        a, b = res.min_cost("C3"), res.min_cost("C1")
        rms_b = math.sqrt(2 * b / TF)
        margin = max(0.01 * b, 0.5 * TF * ((rms_b + 1e-3) ** 2 - rms_b ** 2))
        assert v["margin"] == pytest.approx(margin, rel=1e-12)
        decided = abs(a - b) >= margin
        assert v["relation"] == (("lower" if a < b else "higher") if decided else "equal")
        low = min(CTRLS, key=res.min_cost)
        assert cell.lowest == low
        assert cell.lowest_verdict == ("reproduced" if decided else "not reproduced")
        assert cell.lowest_decided == decided
        assert cell.equal == ([] if decided else [c for c in CTRLS if c != low])
        assert cell.table1 is None                  # C2 not in the run
        outcomes.add(v["relation"])
    # from the origin the minima are decided; on the reference they differ by < 1 mm RMS
    assert outcomes == {"higher", "equal"}


def test_json_round_trip_and_rows(tiny):
    obj = json.loads(json.dumps(tiny.to_json()))
    back = MCEGrid.from_json(obj)
    assert back.rows() == tiny.rows()
    assert len(tiny.rows()) == len(POSES) * len(PLANTS) * len(CTRLS)
    assert back.cell("aligned", "kinematic").verdicts == tiny.cell("aligned", "kinematic").verdicts


def test_executor_gives_the_same_grid(tiny):
    with ThreadPoolExecutor(max_workers=2) as pool:
        g = mce_grid(POSES, PLANTS, CTRLS, n_trials=N, seed=5, tf=TF, executor=pool,
                     chunk_size=3)
    assert g.rows() == tiny.rows()


def test_start_poses_and_velocity_limits_plant():
    p = start_poses()
    assert p["on reference, aligned"] == pytest.approx(ALIGNED)
    assert p["Section 5.1 (0, 0, 0)"] == (0.0, 0.0, 0.0)
    assert p["(0, 0, pi/4)"][2] == pytest.approx(math.pi / 4)
    # "velocity limits" (every ramp inf) is the plant without acceleration limits
    g = mce_grid({"o": (0, 0, 0)}, {"v": {"plant": "mobilesim", "trans_accel": "inf",
                                          "trans_decel": "inf", "rot_accel": "inf",
                                          "rot_decel": "inf"}}, ("C1",), n_trials=4, tf=TF)
    r = mce.run(("C1",), n_trials=4, plant="mobilesim", tf=TF, acceleration_limits=False)
    assert g.cell("o", "v").min_cost("C1") == pytest.approx(r.min_cost("C1"), rel=1e-12)


def _hand(minima, tf=60.0):
    return table1_verdict(minima, duration=tf)


def test_table1_reading_at_hand_values():
    # C3 < C2 < C1 by 50 % each, RMS differences of millimetres at tf = 60 s
    v = _hand({"C1": 0.2, "C2": 0.1, "C3": 0.05})
    assert v["ratios"] == pytest.approx({"C1": 0.2 / 0.173, "C2": 0.1 / 0.124,
                                         "C3": 0.05 / 0.072})
    assert v["all_reachable"] and v["ordering"] == "reproduced"
    # factor 2 exactly at the edge counts, beyond it does not
    assert _hand({"C1": 2 * 0.173, "C2": 0.124, "C3": 0.072 / 2})["all_reachable"]
    assert not _hand({"C1": 2.01 * 0.173, "C2": 0.124, "C3": 0.072})["reachable"]["C1"]
    # C3 0.5 % below C2: equal within the margin of 1 %, which refutes the ordering
    v = _hand({"C1": 0.2, "C2": 0.1, "C3": 0.0995})
    assert v["ordering"] == "not reproduced"
    assert [c["relation"] for c in v["comparisons"]] == ["equal", "lower"]
    # small costs: 20 % apart but sqrt(2·1.2e-4/60) − sqrt(2·1e-4/60) = 0.17 mm < 1 mm:
    # the margin is the floor's cost, ½·60·((2 + 1)² − 2²) mm² = 1.5e-4 at C2's 1.2e-4
    v = _hand({"C1": 1.44e-4, "C2": 1.2e-4, "C3": 1e-4})
    assert v["ordering"] == "not reproduced"
    assert v["comparisons"][0]["margin"] == pytest.approx(1.5e-4, rel=1e-9)
    # decided the other way
    assert _hand({"C1": 0.1, "C2": 0.2, "C3": 0.05})["ordering"] == "not reproduced"
    assert _hand({"C1": 0.2}) is None


def test_report_every_cell_and_reachability_from_the_grid(tiny):
    g = mce_grid({"origin": (0.0, 0.0, math.pi / 4)}, {"kinematic": "kinematic"},
                 ("C1", "C2", "C3"), n_trials=N, seed=5, tf=TF)
    cell = g.cell("origin", "kinematic")
    hand = table1_verdict({c: cell.min_cost(c) for c in ("C1", "C2", "C3")}, duration=TF)
    assert {k: cell.table1[k] for k in hand} == hand
    pairs = {(v["a"], v["b"]) for v in cell.paired}
    assert pairs == {(b, a) for a, b in itertools.combinations(("C1", "C2", "C3"), 2)}
    text = mce_grid_markdown(g)
    assert f"{cell.min_cost('C1'):.4f}" in text
    n_reach = int(cell.table1["all_reachable"])
    assert f"reachable in {n_reach} of 1 cells" in text
    assert mce_grid_table(tiny).count("\n") == 2 + len(tiny.cells)


@pytest.mark.parametrize("kw, name", [
    ({"plants": {"p": "segway"}}, "plants"),
    ({"plants": {"p": {"plant": "mobilesim", "rot_accel": -1.0}}}, "plants"),
    ({"plants": {"p": {"plant": "kinematic", "wheels": 3}}}, "plants"),
    ({"plants": {"p": 3}}, "plants"),
    ({"poses": {"a": (0.0, 0.0)}}, "poses"),
    ({"poses": {"a": (0.0, math.nan, 0.0)}}, "poses"),
    ({"poses": {"a": "origin"}}, "poses"),
    ({"poses": {}}, "poses"),
    ({"poses": ["nowhere"]}, "poses"),
    ({"plants": ["segway"]}, "plants"),
    ({"controllers": ("C1", "C9")}, "controllers"),
    ({"reach_factor": 1.0}, "reach_factor"),
    ({"n_trials": 0}, "n_trials"),
])
def test_bad_input_names_the_parameter(kw, name):
    args = {"poses": POSES, "plants": PLANTS, "controllers": CTRLS, "n_trials": 2, "tf": 1.0,
            **kw}
    with pytest.raises(ValueError, match=name):
        mce_grid(**args)


def test_grid_executor_in_process_and_bad_kind():
    from wmrcore.maps.mce_grid import grid_executor

    with grid_executor(None) as ex:
        assert ex is None
    with pytest.raises(ValueError, match="executor"), grid_executor("spark"):
        pass
    with pytest.raises(ValueError, match="n_workers"), grid_executor("dask", 0):
        pass


def test_grid_vs_mce_sentence_takes_every_number_from_the_two_results():
    from wmrcore import store
    from wmrcore.maps.mce_grid import MCEGrid
    from wmrcore.maps.report import mce_grid_vs_mce_markdown
    g = MCEGrid.from_json(store.read_result_json(paths.RESULTS / "map_mce_grid.json"))
    s = store.read_result_json(paths.RESULTS / "mce_paper_summary.json")
    text = mce_grid_vs_mce_markdown(g, s)
    cell = g.cells[("Section 5.1 (0, 0, 0)", "mobilesim")]
    for c in ("C1", "C2", "C3"):
        assert f"{c} {cell.min_cost(c):.4f} here against {s['best'][c]['cost']:.4f} there" in text
    assert f"{g.params['n_trials']:,} trials per controller" in text
    assert "MobileSim-like" in text
    assert mce_grid_vs_mce_markdown(g, s, pose="nowhere") == ""

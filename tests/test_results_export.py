"""A run's histories as a table (``columns``), a CSV file and a pandas DataFrame (pandas
optional); the summary states what the controller sensed."""

from __future__ import annotations

import csv
import math
import sys
import types

import numpy as np
import pytest

from wmrcore import simulate


@pytest.fixture(scope="module")
def run():
    return simulate("C3", [[1.0, 1.0, 2.0], [2.0, 1.5, 3.0]], plant="mobilesim", tf=1.0)


def test_columns_are_the_histories_trial_by_trial(run):
    cols = run.columns()
    k1, n = run.pose.shape[:2]
    assert list(cols) == ["trial", "t", "x", "y", "psi", "x_ref", "y_ref", "ex", "ey", "u",
                          "r", "u_actual", "r_actual"]
    assert all(len(v) == k1 * n for v in cols.values())
    assert cols["trial"].tolist() == [0] * k1 + [1] * k1
    for j in range(n):
        rows = slice(j * k1, (j + 1) * k1)
        assert np.array_equal(cols["t"][rows], run.t)
        assert np.array_equal(cols["x"][rows], run.pose[:, j, 0])
        assert np.array_equal(cols["psi"][rows], run.pose[:, j, 2])
        # eq. 23's errors: reference minus true position
        assert np.array_equal(cols["ex"][rows], run.reference.x - run.pose[:, j, 0])
        assert np.array_equal(cols["ey"][rows], cols["y_ref"][rows] - cols["y"][rows])
        # the command held over [t_k, t_k+1); none starts at the last sample
        assert np.array_equal(cols["u"][rows][:-1], run.commands[:, j, 0])
        assert np.array_equal(cols["r_actual"][rows][:-1], run.velocity[:, j, 1])
        assert math.isnan(cols["u"][rows][-1]) and math.isnan(cols["r_actual"][rows][-1])
    # the cost of eq. 23 (trapezoid rule) recomputed from the exported errors
    T = run.params["T"]
    for j in range(n):
        e2 = cols["ex"][j * k1:(j + 1) * k1] ** 2 + cols["ey"][j * k1:(j + 1) * k1] ** 2
        trap = 0.5 * T * (e2.sum() - 0.5 * (e2[0] + e2[-1]))
        assert trap == pytest.approx(run.cost[j], rel=1e-12)


def test_the_believed_pose_is_exported_where_the_controller_had_an_estimate():
    odo = simulate("C1", (1.0, 1.0, 2.0), plant="pioneer", odometry=True, tf=1.0, seed=2)
    cols = odo.columns()
    assert {"x_est", "y_est", "psi_est"} <= set(cols)
    assert np.array_equal(cols["x_est"], odo.estimate[:, 0, 0])
    assert odo.sensing == "wheel odometry, EKF"
    s = odo.summary()
    assert s["sensing"] == "wheel odometry, EKF"
    assert s["cost_estimate"] == float(odo.cost_estimate[0]) != s["cost"]


def test_a_true_pose_summary_has_one_cost(run):
    s = run.summary()
    assert s["sensing"] == "true pose" and "cost_estimate" not in s
    assert s["cost"] == float(run.cost[0])


def test_to_csv_round_trips_every_digit(run, tmp_path):
    path = run.to_csv(tmp_path / "run.csv")
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    cols = run.columns()
    assert rows[0] == list(cols)
    assert len(rows) == 1 + len(cols["t"])
    for i, name in enumerate(rows[0]):
        back = np.array([float(r[i]) for r in rows[1:]])
        np.testing.assert_array_equal(back, cols[name].astype(float))


def test_to_pandas_hands_the_columns_to_pandas(run, monkeypatch):
    seen = {}
    fake = types.ModuleType("pandas")
    fake.DataFrame = lambda data: seen.setdefault("data", data)
    monkeypatch.setitem(sys.modules, "pandas", fake)
    out = run.to_pandas()
    assert out is seen["data"] and list(out) == list(run.columns())
    assert np.array_equal(out["x"], run.columns()["x"])


def test_to_pandas_without_pandas_says_what_to_do(run, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)      # import pandas -> ImportError
    with pytest.raises(ImportError, match=r"needs pandas \(pip install pandas\); "
                                          r"to_csv\(path\) writes the same table"):
        run.to_pandas()


def test_costs_only_has_no_table():
    res = simulate("C1", (1.0, 1.0, 2.0), tf=1.0, costs_only=True)
    with pytest.raises(ValueError, match="costs_only"):
        res.columns()

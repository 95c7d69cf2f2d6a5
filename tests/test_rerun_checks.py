"""A rerun checked before work (controllers and gains of one's own, parameters that depend
on each other), ``--dry-run``, and a failing notebook: exit 1, one line on stderr, the
traceback in a named log, listed in ``verdict_diff.md``, an empty run folder removed."""

from __future__ import annotations

import json
import os

import pytest

import wmrcore.pipeline as pipeline
from wmrcore import cli, paths
from wmrcore.pipeline import params as P
from wmrcore.pipeline.registry import declared_parameters

USER = '''
import numpy as np
from wmrcore import Controller, Gain
from wmrcore.controllers import robot_frame_errors


class PPose(Controller):
    name = "PPose"
    gains = (Gain("kp", 0.0, 5.0), Gain("kh", 0.0, 5.0))

    def command(self, t, pose, ref):
        xe, ye, pe = robot_frame_errors(pose, ref)
        return (ref.speed * np.cos(pe) + self.gain("kp") * xe,
                ref.dpsi + self.gain("kh") * (pe + 2.0 * ye))
'''


def _declared(*names):
    return {n: declared_parameters(paths.NOTEBOOKS / f"{n}.ipynb") for n in names}


@pytest.fixture
def user_file(tmp_path):
    f = tmp_path / "mine_i32.py"
    f.write_text(USER)
    return f


def test_own_controllers_and_their_gains_are_checked_before_work(user_file):
    spec = f"{user_file}:PPose"
    exp = _declared("fig07-10_sinusoid")
    P.validate({"controllers": {"C7": spec}, "gains": {"C7": [1.0, 2.0]}}, exp)
    P.validate({"controllers": {"C7": spec}, "gains": {"C7": {"kp": 1.0, "kh": 2.0}}}, exp)
    P.validate({"gains": {"C3": [2.0, 2.0, 3.0]}}, exp)
    # with the MCE in the same rerun the gains may come from it
    P.validate({"controllers": {"C7": spec}}, _declared("fig02-05_monte_carlo",
                                                        "fig07-10_sinusoid"))
    cases = [
        ({"controllers": {"C7": spec}}, exp, "C7 has no gains; give them"),
        ({"controllers": {"C7": spec}, "gains": {"C7": [1.0]}}, exp, "gains of C7 need 2"),
        ({"controllers": {"C7": spec}, "gains": {"C7": [1.0, -2.0]}}, exp,
         "gain kh of C7 must be > 0"),
        ({"gains": {"C9": [1, 1, 1]}}, exp, "gains given for C9, which the run does not have"),
        ({"controllers": {"C7": "nomod_i32:PPose"}, "gains": {"C7": [1, 1]}}, exp,
         "no module named 'nomod_i32'"),
        ({"controllers": {"C3": spec}}, _declared("fig02-05_monte_carlo"),
         "give your own another label"),
        ({"controllers": {"C7": spec}}, _declared("mce_repeatability"),
         "this notebook runs the paper's controllers only"),
    ]
    for params, declared, needle in cases:
        with pytest.raises(P.UsageError) as info:
            P.validate(params, declared)
        assert needle in str(info.value) and "\n" not in str(info.value), info.value


@pytest.mark.parametrize("params, notebook, needle", [
    ({"tf": 0.05}, "fig07-10_sinusoid", "T = 0.1 (the notebook's default), tf = 0.05 (the "
     "file's); tf must be >= T"),
    ({"T": 61.0}, "fig02-05_monte_carlo", "tf = 60.0 (the notebook's default)"),
    ({"tf": 0.05}, "study_fold", "T = 0.1 s is the library's sample time"),
    ({"convergence_tf": 0.001}, "claims", "convergence_T = 0.01 (the notebook's default)"),
    ({"nees_tf": 0.01}, "robot_model", "nees_tf = 0.01 (the file's)"),
    ({"window": 6.0}, "robot_physics", "window must be < duration = 5.0 s"),
    ({"radii": [0.5]}, "fig11-14_curvature", "the lap of the circle of radius 0.5 m must be "
     ">= 20.2 s"),
    ({"tf": 15.0}, "fig07-10_sinusoid", "tf must be >= 20.2 s (accepted range [20.2, inf)): "
     "the tables' steady-state window starts at 20 s"),
])
def test_parameters_that_depend_on_each_other_with_one_in_the_file(params, notebook, needle):
    with pytest.raises(P.UsageError) as info:
        P.validate(params, _declared(notebook))
    assert needle in str(info.value), info.value
    P.validate({}, _declared(notebook))            # the defaults themselves hold


def test_canonical_specs_make_file_paths_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = P.canonical_specs({"controllers": {"C7": "mine.py:PPose"}, "seed": 3})
    assert out == {"controllers": {"C7": f"{tmp_path / 'mine.py'}:PPose"}, "seed": 3}
    assert P.canonical_specs({"controllers": ["C1", "pkg:X"]})["controllers"] == ["C1",
                                                                                   "pkg:X"]


def test_dry_run_prints_each_notebooks_parameters_and_writes_nothing(tmp_path, capsys,
                                                                     monkeypatch):
    def no_run(*a, **k):  # pragma: no cover - reached only when the dry run executes
        raise AssertionError("a notebook was started")

    monkeypatch.setattr(pipeline, "run_pipeline", no_run)
    f = tmp_path / "p.yaml"
    f.write_text("plant: kinematic\nplant_options: {}\ntf: 30\n")
    out = tmp_path / "runs" / "p"
    assert cli.main(["reproduce", "-f", str(f), "--out", str(out), "--only",
                     "fig07-10_sinusoid", "--only", "claims", "--dry-run"]) == 0
    text, err = capsys.readouterr()
    assert err == "" and not (tmp_path / "runs").exists()
    lines = text.splitlines()
    assert lines[0].startswith("dry run (nothing executed, nothing written): reproduce -f ")
    assert "would execute 2 notebook(s) into " + str(out) in lines[0]
    i = lines.index("  fig07-10_sinusoid")
    assert lines[i + 1] == "    from the file: plant='kinematic', plant_options={}, tf=30"
    assert lines[i + 2].startswith("    defaults:      seed=7, T=0.1, x0=[0.0, 0.0, 0.0]")
    j = lines.index("  claims")
    assert "nothing (downstream of the file's notebooks)" in lines[j + 1]
    # a bad value is still refused first
    f.write_text("tf: 0.01\n")
    assert cli.main(["reproduce", "-f", str(f), "--out", str(out), "--dry-run"]) == 2


def _notebook_with_error(path, ename="ValueError", evalue="boom at sample 11"):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"cells": [{"cell_type": "code", "source": "x", "outputs": [
        {"output_type": "error", "ename": ename, "evalue": evalue,
         "traceback": ["\x1b[0;31mTraceback\x1b[0m line 1", "ValueError: boom"]}]}]}))


def _fake(fail: set, seen_env: list):
    def executor(name, run, params):
        seen_env.append(os.environ.get("PYTHONPATH"))
        if name in fail:
            _notebook_with_error(run.executed(name))
            return False, 0.1, "...the end of papermill's output"
        spec = pipeline.REGISTRY[[s.name for s in pipeline.REGISTRY].index(name)]
        for s in spec.snippets:
            (run.snippets / s).parent.mkdir(parents=True, exist_ok=True)
            (run.snippets / s).write_text("ok\n")
        run.executed(name).parent.mkdir(parents=True, exist_ok=True)
        run.executed(name).write_text("{}")
        return True, 0.1, ""
    return executor


def test_a_failing_notebook_is_one_line_a_log_and_no_folder(tmp_path, capsys, monkeypatch):
    seen: list = []
    monkeypatch.setattr(pipeline, "papermill_executor", _fake({"tab2_controllers"}, seen))
    f = tmp_path / "tiny.yaml"
    f.write_text("n_points: 5\n")
    out = tmp_path / "runs" / "tiny"
    assert cli.main(["reproduce", "-f", str(f), "--out", str(out), "--only",
                     "tab2_controllers"]) == 1
    text, err = capsys.readouterr()
    lines = err.strip().splitlines()
    log = tmp_path / "runs" / "tiny.log"
    assert lines == [f"error: notebook tab2_controllers failed: ValueError: boom at sample "
                     f"11; traceback in {log}; {out} held no result and was removed"]
    assert not out.exists()
    body = log.read_text()
    assert "==== notebook tab2_controllers failed" in body and "Traceback line 1" in body
    assert "\x1b" not in body and "the end of papermill's output" in body
    assert "    traceback: " + str(log) in text       # stdout names the log too
    assert seen == [None] or seen == [os.environ.get("PYTHONPATH")]


def test_a_partly_failed_rerun_lists_the_failure_and_keeps_its_results(tmp_path, capsys,
                                                                        monkeypatch,
                                                                        user_file):
    seen: list = []
    monkeypatch.setattr(pipeline, "papermill_executor", _fake({"convergence"}, seen))
    before = os.environ.get("PYTHONPATH")
    monkeypatch.chdir(tmp_path)
    f = tmp_path / "two.yaml"
    f.write_text("n_points: 5\nT: 0.002\n")
    out = tmp_path / "runs" / "two"
    lines: list[str] = []
    errs: list[str] = []
    status = pipeline.reproduce(only=["tab2_controllers", "convergence"],
                                params_file=str(f), out_dir=str(out), out=lines.append,
                                err=errs.append)
    assert status == 1 and len(errs) == 1
    assert errs[0].startswith("notebook convergence failed: ValueError: boom at sample 11; "
                              f"traceback in {tmp_path / 'runs' / 'two.log'}")
    assert "removed" not in errs[0]
    diff = (out / "verdict_diff.md").read_text()
    assert "## Notebooks that failed" in diff
    assert "| `convergence` | ValueError: boom at sample 11 |" in diff.replace("  ", " ")
    assert (out / "generated" / "table2.md").is_file()
    assert os.environ.get("PYTHONPATH") == before


def test_a_rerun_with_own_controllers_puts_the_working_directory_on_the_kernels_path(
        tmp_path, monkeypatch, user_file):
    seen: list = []
    monkeypatch.setattr(pipeline, "papermill_executor", _fake(set(), seen))
    monkeypatch.chdir(user_file.parent)
    before = os.environ.get("PYTHONPATH")
    f = tmp_path / "own.yaml"
    f.write_text("controllers: {C7: mine_i32:PPose}\ngains: {C7: [1.0, 2.0]}\n")
    lines: list[str] = []
    assert pipeline.reproduce(only=["fig07-10_sinusoid"], params_file=str(f),
                              out_dir=str(tmp_path / "o"), out=lines.append,
                              err=lines.append) == 0
    assert seen and seen[0].split(os.pathsep)[0] == str(user_file.parent)
    assert os.environ.get("PYTHONPATH") == before


@pytest.mark.slow
def test_a_yaml_rerun_tunes_and_runs_a_controller_of_ones_own(tmp_path, monkeypatch,
                                                              user_file):
    """``controllers: {C7: mine.py:PPose}``: the MCE tunes it beside C1–C6, the sinusoid
    experiment runs it with the MCE's gains, and the provenance names its class."""
    from wmrcore import simulate, store
    from wmrcore.experiments import read_cost_table

    monkeypatch.chdir(user_file.parent)
    f = tmp_path / "own.yaml"
    f.write_text("controllers: {C7: mine_i32.py:PPose}\nn_trials: 6\nplant: kinematic\n"
                 "plant_options: {}\ntf: 21.0\n")
    out = tmp_path / "run"
    lines: list[str] = []
    errs: list[str] = []
    status = pipeline.reproduce(only=["fig02-05_monte_carlo", "fig07-10_sinusoid"],
                                params_file=str(f), out_dir=str(out), out=lines.append,
                                err=errs.append)
    assert status == 0, "\n".join(lines + errs)
    best = store.read_result_json(out / "data" / "mce_best.json")
    assert set(best) == {"C1", "C2", "C3", "C4", "C5", "C6", "C7"}
    prov = json.loads((out / "data" / "experiment_costs_sinusoid.csv.provenance.json")
                      .read_text())["parameters"]
    assert prov["gains"]["mce"]["C7"] == best["C7"]["gains"]
    assert prov["own_controllers"]["C7"]["class"].endswith(".PPose")
    table = read_cost_table(out / "data" / "experiment_costs_sinusoid.csv")
    cost = {r.controller: r.value for r in table.rows
            if r.quantity == "cost_true" and r.gainset == "mce" and r.seed == "headline"}
    # an independent run of the same controller, gains and setting
    from wmrcore import usercode

    again = simulate(usercode.controller(f"{user_file}:PPose", label="C7"),
                     best["C7"]["gains"], plant="kinematic", tf=21.0)
    assert cost["C7"] == pytest.approx(float(again.cost[0]), rel=1e-12)
    # on the noiseless kinematic plant the experiment's run is the MCE's best trial
    assert cost["C7"] == pytest.approx(best["C7"]["cost"], rel=1e-12)

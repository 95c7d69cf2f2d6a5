"""Parameter files are checked before any notebook starts: exit 2, one line, nothing left."""

from __future__ import annotations

import ast
import math
import re

import pytest

from wmrcore import cli, paths
from wmrcore.pipeline import params as P
from wmrcore.pipeline.registry import declared_parameters, default_registry

REG = default_registry()


@pytest.mark.parametrize("text, needle", [
    ("tf: -5\n", "parameter tf: got -5; accepted: a finite number > 0"),
    ("T: 0\n", "parameter T: got 0; accepted: a finite number > 0"),
    ("n_trials: 0\n", "parameter n_trials: got 0; accepted: an integer >= 1"),
    ("seed: -1\n", "parameter seed: got -1; accepted: an integer >= 0"),
    ("seed: 1.5\n", "parameter seed: got 1.5; accepted: an integer >= 0"),
    ("seed: true\n", "parameter seed: got True"),
    ("tf: .nan\n", "parameter tf: got nan; accepted: a finite number > 0"),
    ("T: .inf\n", "parameter T: got inf"),
    ("controllers: [C1, C9]\n", "parameter controllers (notebook fig02-05_monte_carlo): got "
     "['C1', 'C9']; accepted: a non-empty list of distinct controllers (C1, C2, C3, C4, C5, "
     "C6, or your own: module:Class or path/to/file.py:Class)"),
    ("controllers: [C1, C1]\n", "parameter controllers"),
    ("controller: C7\n", "parameter controller: got 'C7'; accepted: one of C1, C2, C3"),
    ("plant: tank\n", "parameter plant: got 'tank'; accepted: one of kinematic, mobilesim, "
     "pioneer"),
    ("x0: [0, 0]\n", "parameter x0: got [0, 0]; accepted: a list of 3 finite numbers"),
    ("delta: 1.0\n", "parameter delta: got 1.0; accepted: a number in the open interval"),
    ("roots: [smallest, nearest]\n", "parameter roots"),
    ("- 1\n- 2\n", "must hold a mapping"),
    ("3\n", "must hold a mapping"),
    ("a: [1, 2\n", "malformed YAML"),
    ("colour: 3\n", "parameter colour of"),
    ("n_trial: 3\n", "did you mean n_trials"),
    ("output_dir: /tmp/x\n", "parameter output_dir"),
    ("tf: 0.05\nT: 0.1\n", "tf must be >= T (accepted range [0.1, inf)), got 0.05"),
    # only one of the two in the file: the other is the notebook's default (or, in a
    # notebook without a T parameter, the library's sample time)
    ("tf: 0.05\n", "parameters tf (notebook robot_model): tf = 0.05 (the file's); tf must "
     "be >= T (accepted range [0.1, inf)), got 0.05 (T = 0.1 s is the library's sample "
     "time"),
    ("T: 70\n", "T = 70 (the file's), tf = 60.0 (the notebook's default); tf must be >= T"),
    ("speed: 100\n", "the lap of the circle of radius 1.5 m must be >= 20.2 s (accepted "
     "range [20.2, inf)): the tables' steady-state window starts at 20 s and needs two "
     "samples; got 0.0942478 s"),
    ("controllers: {C7: nomod:X}\n", "this notebook runs the paper's controllers only; one "
     "of your own runs in fig02-05_monte_carlo, fig07-10_sinusoid, fig11-14_curvature"),
    ("", "sets no parameter"),
])
def test_bad_parameter_exits_2_with_one_line_and_leaves_nothing(tmp_path, capsys, text,
                                                                 needle):
    f = tmp_path / "p.yaml"
    f.write_text(text)
    out = tmp_path / "runs" / "p"
    assert cli.main(["reproduce", "-f", str(f), "--out", str(out)]) == 2
    o, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ") and needle in lines[0], lines[0]
    assert not out.exists() and not (tmp_path / "runs").exists()
    assert o == ""


def test_bad_value_found_before_any_notebook_with_only(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("n_points: 0\n")
    assert cli.main(["reproduce", "--only", "tab2_controllers", "-f", str(f), "--out",
                     str(tmp_path / "o")]) == 2
    assert "parameter n_points: got 0" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_parameter_of_a_notebook_outside_only_is_refused(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("n_trials: 20\n")       # tab2_controllers does not declare it
    assert cli.main(["reproduce", "--only", "tab2_controllers", "-f", str(f), "--out",
                     str(tmp_path / "o")]) == 2
    assert "declared by none of the selected notebooks" in capsys.readouterr().err


def test_override_names_the_notebook():
    declared = {"robot_model": {"gains"}, "convergence": {"gains"}}
    with pytest.raises(P.UsageError, match=r"parameter gains \(notebook convergence\)"):
        P.validate({"gains": [1.0, 1.0, 1.0]}, declared)
    P.validate({"gains": [1.0, 1.0, 1.0]}, {"robot_model": {"gains"}})
    with pytest.raises(P.UsageError, match=r"gains \(notebook robot_model\)"):
        P.validate({"gains": [1.0, -1.0]}, {"robot_model": {"gains"}})


def test_every_declared_parameter_has_a_rule_and_its_default_passes():
    """A new notebook with a new parameter name needs a rule (one line in params.py)."""
    for name in REG.present():
        decl = declared_parameters(paths.NOTEBOOKS / f"{name}.ipynb")
        assert "output_dir" in decl, name
        for k, src in decl.items():
            if k == "output_dir":
                continue
            rule = P.rule_for(k, name)
            assert rule is not None, f"{name}: parameter {k} has no rule"
            value = ast.literal_eval(src)
            assert rule.check(value), f"{name}: the default {k} = {value!r} fails its rule"


@pytest.mark.parametrize("name, good, bad", [
    ("tf", [0.1, 60, 1e6], [0, -5, math.nan, math.inf, "60", None, True]),
    ("seed", [0, 7, 2**40], [-1, 1.0, "1", None, False]),
    ("n_trials", [1, 1000], [0, -3, 2.5]),
    ("ensemble", [0, 20], [-1, 1.5]),
    ("budget", [None, 1, 50], [0, 1.5, "x"]),
    ("x0", [[0, 0, 0], [1.5, -2, 3.0]], [[0, 0], [0, 0, math.nan], "0,0,0", [0, 0, 0, 0]]),
    ("radii", [[1.5], [1, 2]], [[], [0], [-1.5, 2], [math.inf]]),
    ("eps", [0.007, 0.5], [0, 1, 1.5, -0.1]),
    ("controllers", [["C1"], ["C3", "C1"]], [[], ["C7"], ["C1", "C1"], "C1"]),
    ("plants", [["kinematic", "mobilesim"]], [["tank"], []]),
    ("convergence_poses", [[[0, 0, 0]]], [[[0, 0]], []]),
    ("on_missing", ["raise", "pending"], ["ignore"]),
    ("gains", ["table1", {"C1": [1, 1, 1]}], ["C1", {"C9": [1]}, {}]),
    ("plant_options", [{}, {"ekf": False}], [[], "ekf"]),
])
def test_rules_accept_and_refuse(name, good, bad):
    rule = P.RULES[name]
    for v in good:
        assert rule.check(v), (name, v)
    for v in bad:
        assert not rule.check(v), (name, v)


def test_load_params(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("seed: 3\nradii: [1.0, 2.0]\n")
    assert P.load_params(f) == {"seed": 3, "radii": [1.0, 2.0]}
    f.write_text("")
    assert P.load_params(f) == {}
    with pytest.raises(P.UsageError, match="does not exist"):
        P.load_params(tmp_path / "nope.yaml")
    f.write_text("1x: 2\n")
    with pytest.raises(P.UsageError, match="identifiers"):
        P.load_params(f)


# ---- nested values: checked by the library's own validators, before any notebook runs

@pytest.mark.parametrize("text, needle", [
    ("plant_options: {latency: -2}\n", "latency must be an integer number of control "
     "cycles >= 0"),
    ("plant_options: {bogus: 1}\n", "unexpected keyword argument 'bogus'"),
    ("plant_options: {accel: -1}\n", "unexpected keyword argument 'accel'"),
    ("plant_options: {substeps: 0}\n", "substeps must be an integer >= 1"),
    ("plant_options: {odometry: {bogus: 1}}\n", "unknown odometry option(s) ['bogus']"),
    ("plant_options: {ekf: maybe}\n", "ekf must be True, False or None"),
    # the notebook's default plant_options (odometry + EKF) do not fit the kinematic plant
    ("plant: kinematic\n", "parameter plant_options (notebook fig07-10_sinusoid) (its "
     "default"),
    ("odometry: {velocity_noise: -1}\n", "odometry velocity_noise must be >= 0"),
    ("odometry: {colour: red}\n", "unknown odometry option(s) ['colour']"),
    ("reference: {period: -1}\n", "parameter reference (notebook fig07-10_sinusoid)"),
    ("reference: {wobble: 1}\n", "unknown parameter(s) wobble of reference sinusoid; valid: "
     "x0, y0, vx, amplitude, period"),
    ("plants: {kinematic: kinematic, p: {plant: pioneer, substeps: 0}}\n",
     "parameter plants (notebook study_sensitivity): got {'kinematic': 'kinematic', 'p': "
     "{'plant': 'pioneer', 'sub...; plant 'p': substeps must be an integer >= 1"),
    ("grid: {colour: [1, 2]}\n", "unknown sensitivity axes ['colour']"),
    ("grid: {plant: [mobilesim, tank]}\n", "plant label 'tank' is not a key of plants"),
    ("base: {offset: [0.0, 0.0]}\n", "base lacks"),
    ("gains: {C1: {kx: 1.0, ky: 1.0}}\n", "gains for C1 must be named kx, ky, kpsi; missing: "
     "kpsi"),
    ("gains: {C6: {kx: 1.0, ky: -1.0, kpsi: 1.0}}\n", "parameter gains (notebook "
     "convergence)"),
    ("gains: [1.0, 2.0]\ncontroller: C1\n", "parameter gains (notebook robot_model)"),
])
def test_bad_nested_value_exits_2_before_any_notebook(tmp_path, capsys, monkeypatch, text,
                                                      needle):
    import wmrcore.pipeline as pipeline

    def no_run(*a, **k):  # pragma: no cover - reached only when the check is missing
        raise AssertionError("a notebook was started")

    monkeypatch.setattr(pipeline, "run_pipeline", no_run)
    f = tmp_path / "p.yaml"
    f.write_text(text)
    out = tmp_path / "runs" / "p"
    # `plants` is a list in study_psi_dot, a mapping in study_sensitivity
    only = (["--only", "study_sensitivity"] if text.startswith(("plants", "grid", "base")) else
            ["--only", "convergence"] if text.startswith("gains: {") else
            ["--only", "robot_model"] if text.startswith("gains: [") else [])
    assert cli.main(["reproduce", "-f", str(f), "--out", str(out), *only]) == 2
    o, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ") and needle in lines[0], lines[0]
    assert not (tmp_path / "runs").exists()
    assert o == ""


def test_good_nested_values_pass_and_every_nested_default_is_accepted():
    names = {n: declared_parameters(paths.NOTEBOOKS / f"{n}.ipynb") for n in REG.present()}
    nested = [(nb, k) for nb, src in names.items() for k in src
              if (nb, k) in P.NESTED or k in P.NESTED]
    assert {k for _, k in nested} >= {"plant_options", "odometry", "reference", "grid",
                                      "base", "plants"}
    for nb, src in names.items():
        P.check_nested({}, nb, src)          # the defaults themselves
    P.validate({"plant_options": {"odometry": True, "ekf": True, "substeps": 2,
                                  "latency": 1}}, names)
    P.validate({"plant": "kinematic", "plant_options": {}}, names)
    P.validate({"odometry": {"distance_bias": 0.01}}, names)
    with pytest.raises(P.UsageError, match="parameter odometry"):
        P.validate({"odometry": {"distance_bias": -0.01}}, names)
    P.validate({"reference": {"period": 20.0}}, names)


def test_every_mapping_parameter_has_a_nested_check():
    """A mapping-valued default that the library interprets must be checked up front."""
    for nb in REG.present():
        src = declared_parameters(paths.NOTEBOOKS / f"{nb}.ipynb")
        for name, text in src.items():
            try:
                value = ast.literal_eval(text)
            except (ValueError, SyntaxError):
                continue
            if isinstance(value, (dict, list)) and any(isinstance(v, (dict, list))
                                                       for v in (value.values() if
                                                                 isinstance(value, dict)
                                                                 else value)):
                # a nested mapping or list: the library interprets its entries
                assert (nb, name) in P.NESTED or name in P.NESTED or name in P.RULES, (nb,
                                                                                       name)
            if isinstance(value, dict):
                assert (nb, name) in P.NESTED or name in P.NESTED, (nb, name)


@pytest.mark.parametrize("notebook, params, needle", [
    ("map_physics", {"grid": {"calibration_mismatch": [0.1], "friction": [1.0],
                              "latency": [0]}}, "must hold 0 (the nominal cell)"),
    ("map_physics", {"grid": {"calibration_mismatch": [0.0], "friction": [-1.0],
                              "latency": [0]}}, "friction"),
    ("map_physics", {"base": {"latency": 1}}, "base plant options must not set 'latency'"),
    ("robot_physics", {"grid": {"speeds": [0.1, -0.2], "radii": [1.0],
                                "timesteps": [0.002]}}, "grid['speeds']"),
    ("robot_physics", {"grid": {"speeds": [0.1], "radii": [1.0], "timesteps": [-0.001]}},
     "timestep"),
    ("robot_physics", {"grid": {"speeds": [0.1], "radii": [1.0], "timesteps": [0.002],
                                "colour": 1}}, "unknown grid entries ['colour']"),
])
def test_physics_grids_are_checked_by_the_library_before_work(notebook, params, needle):
    sources = declared_parameters(paths.NOTEBOOKS / f"{notebook}.ipynb")
    with pytest.raises(P.UsageError, match=re.escape(needle)):
        P.check_nested(params, notebook, sources)

"""The command line, through a real subprocess: exit codes, one-line errors, JSON."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from wmrcore import cli, references, simulate

ROOT = Path(__file__).resolve().parents[1]


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "wmrcore", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def test_simulate_json_equals_a_direct_call():
    p = run("simulate", "--controller", "C3", "--gains", "1.06", "1.12", "1.95",
            "--reference", "sinusoid", "--tf", "60", "--json")
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    out = json.loads(p.stdout)
    # the command line's default plant is the MCE's (mobilesim), stated in the output
    want = simulate("C3", (1.06, 1.12, 1.95), "sinusoid", plant="mobilesim",
                    tf=60.0).summary()
    for key, value in want.items():
        assert out[key] == value, key
    assert out["gains"] == {"kx": 1.06, "ky": 1.12, "kpsi": 1.95}
    assert out["reference"]["name"] == "sinusoid"
    assert out["steps"] == 600 and out["T"] == 0.1 and out["plant"] == "mobilesim"
    assert out["sensing"] == "true pose" and "cost_estimate" not in out


def test_simulate_options_are_passed_through():
    p = run("simulate", "--controller", "C2", "--gains", "1", "2", "3", "--reference",
            "circle", "--reference-param", "radius=2.5", "--reference-param", "start=1.0,0.5",
            "--T", "0.05", "--tf", "20", "--x0", "0.5", "0.2", "-1.0", "--seed", "3",
            "--psi-dot", "difference", "--plant", "kinematic", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    res = simulate("C2", (1, 2, 3), references.circle(2.5, start=(1.0, 0.5)), T=0.05,
                   tf=20.0, x0=(0.5, 0.2, -1.0), seed=3,
                   controller_options={"psi_dot": "difference"})
    assert out["cost"] == res.summary()["cost"]
    assert out["final_ex"] == res.summary()["final_ex"]
    assert out["reference"]["radius"] == 2.5
    assert out["x0"] == [0.5, 0.2, -1.0]
    assert out["seed"] == 3
    assert out["controller_options"]["psi_dot"] == "difference"


def test_simulate_text_output():
    p = run("simulate", "--controller", "C4", "--gains", "1", "1", "--tf", "5")
    assert p.returncode == 0, p.stderr
    assert "cost" in p.stdout and "final ex" in p.stdout
    assert "the point ahead" in p.stdout  # C4 reports both points


@pytest.mark.parametrize("args, needle", [
    (["simulate", "--controller", "C3", "--gains", "1.06", "0", "1.95"], "gain ky"),
    (["simulate", "--controller", "C3", "--gains", "1", "nan", "1"], "gain ky"),
    (["simulate", "--controller", "C3", "--gains", "1", "1"], "3 columns"),
    (["simulate", "--controller", "C3", "--gains", "x", "1", "1"], "--gains"),
    (["simulate", "--controller", "C9", "--gains", "1", "1", "1"], "controller"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--reference", "spiral"],
     "reference"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--plant", "tank"],
     "plant"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--T", "0"], "T must"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--tf", "0.01"], "tf"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--x0", "0", "nan", "0"],
     "x0"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--x0", "0", "0"], "--x0"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--reference", "circle",
      "--reference-param", "radius=-1"], "radius"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--reference", "circle",
      "--reference-param", "radius"], "KEY=VALUE"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--reference", "circle",
      "--reference-param", "colour=3"], "unknown parameter(s) colour of reference circle; "
     "valid: radius, start, speed, center"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--reference", "circle"],
     "reference circle needs radius"),
    (["simulate", "--controller", "nomod:PPose", "--gains", "1"], "no module named 'nomod'"),
    (["simulate", "--controller", "/nonexistent/mine.py:PPose", "--gains", "1"],
     "no such file"),
    (["simulate", "--controller", "C1", "--gains", "kx=1", "2", "3"], "not both"),
    (["simulate", "--controller", "C5", "--gains", "1", "1", "--psi-dot", "difference"],
     "--psi-dot"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--psi-dot", "central"],
     "--psi-dot"),
    (["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--seed", "-4"], "seed"),
    (["simulate", "--gains", "1", "1", "1"], "--controller"),
    ([], "COMMAND"),
    (["fly"], "fly"),
])
def test_bad_input_exit_2_with_one_line(args, needle, capsys):
    # in-process (the same code path as `python -m wmrcore`, without the start-up time)
    assert cli.main(args) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ")
    assert needle in lines[0]


@pytest.mark.parametrize("args", [
    ["simulate", "--controller", "C3", "--gains", "1.06", "0", "1.95"],
    ["simulate", "--controller", "C3", "--gains", "x", "1", "1"],
    ["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--x0", "0", "nan", "0"],
    [],
])
def test_bad_input_subprocess(args):
    p = run(*args)
    assert p.returncode == 2
    assert p.stdout == ""
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert p.stderr.startswith("error: ")
    assert "Traceback" not in p.stderr


def test_help_exits_zero():
    p = run("simulate", "--help")
    assert p.returncode == 0
    assert "--reference-param" in p.stdout


# ------------------------------------------------------ one parser tree
def test_one_parser_tree_no_forwarding():
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    assert set(sub.choices) == {"simulate", "mce", "reproduce"}
    for name, p in sub.choices.items():
        opts = {o for a in p._actions for o in a.option_strings}
        assert "--help" in opts, name
        assert "example" in (p.epilog or ""), f"{name} --help has no example"
        assert not any(a.nargs == "..." for a in p._actions), f"{name} forwards its argv"
    assert not hasattr(cli, "_forward")


@pytest.mark.parametrize("command, needle", [
    ("simulate", "python -m wmrcore simulate --controller C3"),
    ("mce", "python -m wmrcore mce --controllers C1 C2 C3"),
    ("reproduce", "python -m wmrcore reproduce -f p.yaml"),
])
def test_each_help_shows_an_example(command, needle, capsys):
    assert cli.main([command, "--help"]) == 0
    assert needle in capsys.readouterr().out


def test_mce_writes_its_table_and_best_gains(tmp_path, capsys):
    from wmrcore import mce, store

    out = tmp_path / "o"
    assert cli.main(["mce", "--controllers", "C1", "C3", "--trials", "4", "--seed", "2",
                     "--plant", "kinematic", "--tf", "5", "--out", str(out), "--best",
                     "--name", "t"]) == 0
    printed = capsys.readouterr().out.splitlines()
    direct = mce.run(["C1", "C3"], n_trials=4, seed=2, plant="kinematic", tf=5.0)
    table = mce.MCEResult.read(out / "data" / "mce_t.csv")
    for c in ("C1", "C3"):
        assert table.costs[c].tolist() == direct.costs[c].tolist()
    best = store.read_result_json(out / "data" / "mce_best.json")
    assert best["C3"]["cost"] == direct.min_cost("C3")
    assert printed[0].startswith(f"C1: min cost {direct.min_cost('C1'):.4f} at trial "
                                 f"{direct.best_trial('C1')}")


@pytest.mark.parametrize("args, needle", [
    (["mce", "--controllers", "C9"], "C9"),
    (["mce", "--trials", "0", "--controllers", "C1"], "n_trials"),
    (["mce", "--trials", "x"], "--trials"),
    (["mce", "--plant", "tank", "--trials", "2"], "plant"),
    (["mce", "--workers", "-1", "--trials", "2"], "--workers"),
    (["reproduce", "--only", "nope"], "unknown notebook"),
])
def test_mce_and_reproduce_bad_input_exit_2_with_one_line(args, needle, capsys, tmp_path):
    assert cli.main([*args, *(["--out", str(tmp_path)] if args[0] == "mce" else [])]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and needle in lines[0], err
    assert out == ""


def test_main_in_process_returns_codes(capsys):
    assert cli.main(["simulate", "--controller", "C1", "--gains", "1", "1", "1", "--tf",
                     "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["controller"] == "C1"
    assert cli.main(["simulate", "--controller", "C1", "--gains", "1", "-1", "1"]) == 2
    assert capsys.readouterr().err.startswith("error: gain ky")


def test_reference_param_parsing():
    assert cli.parse_reference_params(["radius=2.5", "start=1,0.5", "x0=-1"]) == {
        "radius": 2.5, "start": (1.0, 0.5), "x0": -1.0}
    with pytest.raises(ValueError, match="twice"):
        cli.parse_reference_params(["radius=1", "radius=2"])
    with pytest.raises(ValueError, match="KEY=VALUE"):
        cli.parse_reference_params(["=2"])

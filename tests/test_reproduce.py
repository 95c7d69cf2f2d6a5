"""``python -m wmrcore reproduce``: options, selection of a rerun, a real rerun.

The task engine itself (which notebooks rerun after a change) is tested on a dummy
registry in ``test_pipeline_tasks.py``; parameter checks in ``test_pipeline_params.py``.
"""

from __future__ import annotations

import json
import os

import pytest

from wmrcore import cli, paths, pipeline
from wmrcore.pipeline import UsageError, default_registry, select_rerun

REG = default_registry()


def _err(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_unknown_only_name_exits_2(capsys):
    assert cli.main(["reproduce", "--only", "no_such_notebook"]) == 2
    assert "unknown notebook(s) no_such_notebook" in _err(capsys)


@pytest.mark.parametrize("args, needle", [
    (["--in-place"], "--in-place needs --only"),
    (["--out", "/tmp/x"], "--out applies to a -f rerun only"),
    (["-j", "0"], "-j/--jobs must be >= 1"),
    (["--jobs", "x"], "invalid int value"),
    (["--colour"], "unrecognized arguments"),
])
def test_bad_options_exit_2(args, needle, capsys):
    assert cli.main(["reproduce", *args]) == 2
    assert needle in _err(capsys)


def test_out_refuses_reference_folders(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("seed: 1\n")
    for ref in (paths.RESULTS, paths.BOOK, paths.REPO_ROOT):
        assert cli.main(["reproduce", "--only", "tab2_controllers", "-f", str(f),
                         "--out", str(ref)]) == 2
        assert "is a reference folder" in _err(capsys)


def test_missing_parameter_file(tmp_path, capsys):
    assert cli.main(["reproduce", "-f", str(tmp_path / "nope.yaml")]) == 2
    assert "does not exist" in _err(capsys)


def test_a_rerun_selects_the_declaring_notebooks_and_their_downstream():
    # n_trials: the MCE notebooks and the tutorial declare it; the experiments, the
    # sensitivity study, the claims and the animation read the MCE's gains
    sel = select_rerun({"n_trials": 20}, REG)
    declaring = {"fig02-05_monte_carlo", "mce_repeatability", "mce_optimum_gap",
                 "tutorial_own_controller", "study_order_n", "map_c4", "map_mce_grid"}
    downstream = {"fig07-10_sinusoid", "fig11-14_curvature", "study_sensitivity", "claims",
                  "animation_sinusoid", "map_physics", "page_one", "study_why_c3"}
    assert set(sel) == (declaring | downstream) & set(REG.present())
    assert "fig02-05_monte_carlo" in sel and "claims" in sel and "fig07-10_sinusoid" in sel
    assert "robot_model" not in sel and "tab2_controllers" not in sel
    assert sel.index("fig02-05_monte_carlo") < sel.index("fig07-10_sinusoid") \
        < sel.index("claims")
    # a parameter only the claims declare: the claims and page one, which reads them
    assert select_rerun({"convergence_T": 0.02}, REG) == ["claims", "page_one"]
    # tab2's parameter: tab2 alone
    assert select_rerun({"n_points": 5}, REG) == ["tab2_controllers"]
    # --only: exactly those, whatever the graph says
    assert select_rerun({"n_trials": 20}, REG, only=["fig07-10_sinusoid",
                                                     "fig02-05_monte_carlo"]) == [
        "fig02-05_monte_carlo", "fig07-10_sinusoid"]
    with pytest.raises(UsageError, match="sets no parameter"):
        select_rerun({}, REG)


def test_list_prints_reads_and_writes(capsys):
    assert cli.main(["reproduce", "--list"]) == 0
    out = capsys.readouterr().out
    assert "fig07-10_sinusoid" in out and "reads mce_best.json" in out
    assert "writes mce_paper.csv, mce_best.json" in out


def test_notebook_names_follow_the_registry():
    names = [n for n, _ in pipeline.notebook_names()]
    assert names == REG.present()


@pytest.mark.slow
def test_rerun_with_parameters_writes_elsewhere(tmp_path, monkeypatch):
    """-f reruns into --out, never touching the reference snippet or executed copies;
    a second identical rerun executes nothing (doit finds it up to date)."""
    from wmrcore.pipeline import tasks

    # the package files left out: a concurrent edit of wmrcore must not rerun the notebook
    monkeypatch.setattr(tasks, "package_dependencies", lambda nb, root=None: [])
    ref_snippet = paths.GENERATED / "table2.md"
    ref_copy = paths.BOOK / "notebooks" / "tab2_controllers.ipynb"
    before = {p: (p.stat().st_mtime_ns if p.exists() else None) for p in (ref_snippet, ref_copy)}
    f = tmp_path / "small.yaml"
    f.write_text("n_points: 20\nseed: 5\n")
    out = tmp_path / "run"
    env_before = os.environ.get("WMR_OUTPUT_DIR")
    lines: list[str] = []
    from wmrcore.pipeline import reproduce as run

    assert run(only=["tab2_controllers"], params_file=str(f), out_dir=str(out),
               out=lines.append) == 0
    assert os.environ.get("WMR_OUTPUT_DIR") == env_before
    executed = out / "notebooks" / "tab2_controllers.ipynb"
    nb = json.loads(executed.read_text())
    injected = [c for c in nb["cells"] if "injected-parameters" in c["metadata"].get("tags", [])]
    assert injected and "n_points = 20" in "".join(injected[0]["source"])
    assert str(out) in "".join(injected[0]["source"])
    assert (out / "generated" / "table2.md").is_file()
    assert (out / "verdict_diff.md").is_file()
    assert "did not run in this rerun" in (out / "verdict_diff.md").read_text()
    after = {p: (p.stat().st_mtime_ns if p.exists() else None) for p in (ref_snippet, ref_copy)}
    assert after == before
    assert any("tab2_controllers" in ln and "executed" in ln for ln in lines)
    lines.clear()
    assert run(only=["tab2_controllers"], params_file=str(f), out_dir=str(out),
               out=lines.append) == 0
    assert any("tab2_controllers" in ln and "up to date" in ln for ln in lines), lines
    # another value: executed again
    f.write_text("n_points: 21\nseed: 5\n")
    lines.clear()
    assert run(only=["tab2_controllers"], params_file=str(f), out_dir=str(out),
               out=lines.append) == 0
    assert any("tab2_controllers" in ln and "executed" in ln for ln in lines), lines

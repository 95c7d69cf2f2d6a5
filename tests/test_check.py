"""``python -m wmrcore reproduce --check``: the reference reproduces, and the check fails
when it should.

The session's scratch build (fixture ``scratch_check``, conftest.py) is the run that is
checked: its exit status must be 0 on the machine running the tests.  The comparison
itself is tested on copies of the committed results with one verdict word changed, one
number moved beyond tolerance, and chaotic costs redrawn.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from wmrcore import cli, numerics, paths, store
from wmrcore.pipeline import check, compare


def test_reference_reproduces_on_this_machine(scratch_check):
    if scratch_check.status is None:
        pytest.skip(scratch_check.log)
    table = scratch_check.log[scratch_check.log.find("| file"):]
    print(table)
    assert scratch_check.status == 0, scratch_check.log[-6000:]
    snippet = scratch_check.root / "book" / "generated" / check.SNIPPET
    assert snippet.is_file() and "numbers compared" in snippet.read_text(encoding="utf-8")
    if numerics.available() and numerics.state()["pinned"]:
        # at the pin: every result file bit for bit, nothing "within tolerance" or chaotic
        assert "result files compared bit for bit" in scratch_check.log
        assert "with tolerances" not in scratch_check.log, scratch_check.log[-3000:]
        total = next(r for r in table.splitlines() if r.startswith("| **all**"))
        cells = [c.strip() for c in total.strip("|").split("|")]
        assert cells[3] == "0" and cells[4] == "0", total   # within tolerance, chaotic


def _copy(tmp_path: Path, *names: str) -> tuple[Path, Path]:
    ref, run = tmp_path / "ref", tmp_path / "run"
    for d in (ref, run):
        d.mkdir()
        for n in names:
            for f in (n, n + ".provenance.json"):
                shutil.copy2(paths.RESULTS / f, d / f)
    return ref, run


def _first_string(obj, key="verdict"):
    if isinstance(obj, dict):
        for k, v in obj.items():
            if k == key and isinstance(v, str):
                return obj, k
            hit = _first_string(v, key)
            if hit:
                return hit
    elif isinstance(obj, list):
        for v in obj:
            hit = _first_string(v, key)
            if hit:
                return hit
    return None


def _first_float(obj):
    if isinstance(obj, dict):
        items = list(obj.items())
    elif isinstance(obj, list):
        items = list(enumerate(obj))
    else:
        return None
    for k, v in items:
        if isinstance(v, float) and v != 0.0 and np.isfinite(v):
            return obj, k
        hit = _first_float(v)
        if hit:
            return hit
    return None


def test_identical_copies_agree(tmp_path):
    ref, run = _copy(tmp_path, "claims.json", "convergence.json")
    reports = check.compare_trees(ref, run)
    assert all(r.ok for r in reports)
    assert all(r.identical == r.compared > 0 for r in reports)


def test_a_changed_verdict_fails(tmp_path):
    ref, run = _copy(tmp_path, "claims.json")
    data = store.read_json(ref / "claims.json")
    holder, key = _first_string(data)
    holder[key] = "reproduced" if holder[key] != "reproduced" else "not reproduced"
    (ref / "claims.json").write_text(json.dumps(data, indent=2, sort_keys=True))
    [rep] = check.compare_trees(ref, run)
    assert not rep.ok and "the words differ" in rep.problems[0]
    assert rep.problems[0].startswith("claims.json: ")


def test_a_number_moved_beyond_tolerance_fails_and_within_passes(tmp_path):
    ref, run = _copy(tmp_path, "convergence.json")
    data = store.read_json(ref / "convergence.json")
    holder, key = _first_float(data)
    value = holder[key]
    holder[key] = value * (1 + 1e-12)                   # within RTOL = 1e-9
    (ref / "convergence.json").write_text(json.dumps(data))
    [rep] = check.compare_trees(ref, run, exact=False)
    assert rep.ok and rep.within == 1 and 0 < rep.worst < compare.RTOL
    [rep] = check.compare_trees(ref, run, exact=True)    # bit for bit: refused
    assert not rep.ok and "accepted 0e+00" in rep.problems[0]
    holder[key] = value * (1 + 1e-6)                    # beyond
    (ref / "convergence.json").write_text(json.dumps(data))
    [rep] = check.compare_trees(ref, run, exact=False)
    assert not rep.ok and "relative difference 1.0e-06" in rep.problems[0]


def test_check_copy_exits_1_and_names_the_first_disagreement(tmp_path):
    ref, run_data = _copy(tmp_path, "claims.json", "convergence.json")
    copy = tmp_path / "copy"
    (copy / "data").mkdir(parents=True)
    shutil.move(str(run_data), copy / "data" / "results")
    data = store.read_json(ref / "claims.json")
    holder, key = _first_string(data)
    holder[key] = holder[key] + " (changed)"
    (ref / "claims.json").write_text(json.dumps(data))
    lines: list[str] = []
    status, reports = check.check_copy(copy, reference=ref, notebooks=tmp_path / "none",
                                       snippet=False, out=lines.append)
    assert status == 1
    assert "check FAILED: 1 disagreement(s); the first: claims.json:" in lines[-1]
    row = next(r for r in lines[0].splitlines() if "`claims.json`" in r)
    assert row.rstrip(" |").endswith("**no**")


def test_printed_rounding_flip_is_within_and_word_change_is_not():
    rep = compare.FileReport("x")
    compare.compare_text(rep, "w", "cost 635.1 mm (C3 lowest)", "cost 635.0 mm (C3 lowest)")
    assert rep.ok and rep.within == 1
    compare.compare_text(rep, "w", "cost 635.1 mm", "cost 634.9 mm")
    assert not rep.ok
    rep = compare.FileReport("y")
    compare.compare_text(rep, "w", "C3 lowest", "C2 lowest")
    assert not rep.ok


def _mce_pair(tmp_path: Path, flags: dict[str, list[int]], run_costs) -> tuple[Path, Path]:
    ref, run = tmp_path / "ref", tmp_path / "run"
    rng = np.random.default_rng(0)
    costs = {c: rng.uniform(1, 5, 40) for c in ("C1", "C3")}
    for d, cc in ((ref, costs), (run, run_costs(costs))):
        d.mkdir(parents=True)
        rows = [[c, i, 1.0, float(v)] for c, arr in cc.items() for i, v in enumerate(arr)]
        store.write_table(d / "mce_t.csv", ["controller", "trial", "kx", "cost"], rows, {})
        fl = [[c, i, int(i in flags.get(c, []))] for c in cc for i in range(40)]
        store.write_table(d / "mce_t_chaos.csv", ["controller", "trial", "chaotic"], fl, {})
    return ref, run


def test_chaotic_costs_are_compared_statistically(tmp_path):
    chaotic = {"C3": list(range(0, 40, 2))}
    rng = np.random.default_rng(1)

    def redrawn(costs):     # the chaotic trials take other values from the same distribution
        out = {c: v.copy() for c, v in costs.items()}
        out["C3"][::2] = rng.uniform(1, 5, 20)
        return out

    ref, run = _mce_pair(tmp_path / "a", chaotic, redrawn)
    rep = next(r for r in check.compare_trees(ref, run, exact=False) if r.name == "mce_t.csv")
    assert rep.ok and rep.chaotic == 20
    rep = next(r for r in check.compare_trees(ref, run, exact=True) if r.name == "mce_t.csv")
    assert not rep.ok           # at the pin a chaotic trial must reproduce its bits too

    def moved_unflagged(costs):     # a trial that is not flagged moves: a disagreement
        out = redrawn(costs)
        out["C3"][1] *= 1.01
        return out

    ref, run = _mce_pair(tmp_path / "b", chaotic, moved_unflagged)
    rep = next(r for r in check.compare_trees(ref, run, exact=False) if r.name == "mce_t.csv")
    assert not rep.ok and "row 43, column cost" in rep.problems[0]   # C3 trial 1

    def shifted(costs):             # chaotic costs from another distribution: refused
        out = {c: v.copy() for c, v in costs.items()}
        out["C3"][::2] += 10.0
        return out

    ref, run = _mce_pair(tmp_path / "c", chaotic, shifted)
    rep = next(r for r in check.compare_trees(ref, run, exact=False) if r.name == "mce_t.csv")
    assert not rep.ok and "distributed differently" in rep.problems[0]


def test_a_file_on_one_side_only_fails(tmp_path):
    ref, run = _copy(tmp_path, "claims.json")
    (run / "claims.json").unlink()
    [rep] = check.compare_trees(ref, run)
    assert not rep.ok and "only in the reference" in rep.problems[0]


def test_check_refuses_other_options_and_a_scratch_in_the_tree(capsys):
    assert cli.main(["reproduce", "--check", "--only", "claims"]) == 2
    assert "--check re-executes every notebook" in capsys.readouterr().err
    assert cli.main(["reproduce", "--check", "--out", str(paths.REPO_ROOT / "data")]) == 2
    assert "must lie outside the repository" in capsys.readouterr().err

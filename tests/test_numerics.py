"""The numeric pin (wmrcore.numerics): the same bits on every x86-64 CPU with AVX2 or better.

The golden bits (``tests/data/golden_numerics.json``, written by ``tests/golden_numerics.py``
at the pin) are the costs of a 200-trial MCE of C3 and C4.  A run at the pin must reproduce
every bit; where this CPU has AVX-512, a run with its native loops must not (the pin's
effect seen); and numpy's baseline loops must not either (why the pin is AVX2, not the
baseline).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from wmrcore import machine, numerics, store
from wmrcore.pipeline import check, compare

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "tests" / "golden_numerics.py"
GOLDEN = json.loads((ROOT / "tests" / "data" / "golden_numerics.json").read_text())


def _run(env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    env = {**env, "PYTHONPATH": str(ROOT), "WMR_NO_PROGRESS": "1"}
    return subprocess.run([sys.executable, *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=300, check=False)


def _golden_run(env: dict[str, str]) -> dict:
    proc = _run(env, str(SCRIPT))
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout)


def _unpinned_env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items()
            if k not in (*numerics.VARIABLES, numerics.OPT_OUT)}


def _differing(run: dict) -> dict[str, int]:
    return {c: sum(a != b for a, b in zip(GOLDEN["costs"][c], run["costs"][c], strict=True))
            for c in GOLDEN["controllers"]}


def _native_has_avx512() -> bool:
    proc = _run({**_unpinned_env(), numerics.OPT_OUT: "1"}, "-c",
                "from wmrcore import machine; print(' '.join(machine.numpy_simd()"
                "['dispatched']))")
    return "X86_V4" in proc.stdout.split()


needs_pin = pytest.mark.skipif(not numerics.available(),
                               reason="this machine cannot run at the pin (no AVX2 or numpy "
                                      "without dispatch levels): --check uses its tolerances")


@needs_pin
def test_the_pinned_run_reproduces_the_golden_bits():
    run = _golden_run(numerics.environ(_unpinned_env()))
    assert run["numerics"]["pinned"] is True
    assert run["numerics"]["simd_in_use"] == [numerics.LEVEL]
    assert _differing(run) == {"C3": 0, "C4": 0}


@needs_pin
def test_the_native_loops_differ_where_the_cpu_has_avx512():
    if not _native_has_avx512():
        pytest.skip("this CPU has no AVX-512: its native loops are the pin's")
    run = _golden_run({**_unpinned_env(), numerics.OPT_OUT: "1"})
    assert run["numerics"]["pinned"] is False and run["numerics"]["opted_out"] is True
    assert _differing(run)["C3"] > 0          # measured: 114 of 200 C3 trials


@needs_pin
def test_the_baseline_loops_differ_from_the_pin():
    """Why the pin is X86_V3 and not numpy's baseline: C4's tanh differs in the last bit."""
    targets = " ".join([numerics.LEVEL, *numerics.disabled_targets()])
    run = _golden_run({**_unpinned_env(), "NPY_DISABLE_CPU_FEATURES": targets,
                       "OPENBLAS_CORETYPE": numerics.BLAS_KERNEL})
    assert run["numerics"]["simd_in_use"] == []
    assert _differing(run)["C4"] > 0          # measured: 30 of 200 C4 trials


@needs_pin
def test_a_command_started_without_the_pin_re_executes_under_it():
    code = ("from wmrcore import numerics; numerics.ensure(); "
            "print(numerics.state()['pinned'])")
    assert _run(_unpinned_env(), "-c", code).stdout.strip() == "True"
    assert _run({**_unpinned_env(), numerics.OPT_OUT: "1"}, "-c",
                code).stdout.strip() == ("True" if not _native_has_avx512() else "False")
    proc = _run(_unpinned_env(), "-m", "wmrcore.numerics", "exec", "--", sys.executable,
                "-c", "from wmrcore import numerics; print(numerics.state()['pinned'])")
    assert proc.stdout.strip() == "True"


def test_environ_sets_the_pin_and_the_opt_out_removes_it():
    base = {"PATH": "/bin", "NPY_DISABLE_CPU_FEATURES": "X", "OPENBLAS_CORETYPE": "Y"}
    out = numerics.environ({**base, numerics.OPT_OUT: "1"})
    assert "NPY_DISABLE_CPU_FEATURES" not in out and "OPENBLAS_CORETYPE" not in out
    assert numerics.opted_out({numerics.OPT_OUT: "yes"})
    assert not numerics.opted_out({numerics.OPT_OUT: "0"}) and not numerics.opted_out({})
    if numerics.available():
        out = numerics.environ(base)
        assert out["OPENBLAS_CORETYPE"] == "Haswell" and out["PATH"] == "/bin"
        assert numerics.LEVEL not in out["NPY_DISABLE_CPU_FEATURES"].split()
        assert set(out["NPY_DISABLE_CPU_FEATURES"].split()) == set(numerics.disabled_targets())


def _record(dispatched, kernels, arch="x86_64", cpu="CPU"):
    return {"cpu": cpu, "arch": arch, "numpy_simd": {"dispatched": dispatched},
            "blas": [{"internal_api": "openblas", "architecture": k} for k in kernels]}


def test_pinned_in_reads_the_loops_off_a_record():
    assert numerics.pinned_in(_record(["X86_V3"], ["Haswell"]))            # an AVX2 machine
    assert numerics.pinned_in(_record(["X86_V3"], ["Haswell", "Haswell"]))
    assert not numerics.pinned_in(_record(["X86_V3", "X86_V4", "AVX512_ICL"], ["SkylakeX"]))
    assert not numerics.pinned_in(_record(["X86_V3"], ["SkylakeX"]))       # BLAS not pinned
    assert not numerics.pinned_in(_record([], ["Haswell"]))                # baseline loops
    assert not numerics.pinned_in(_record(["X86_V3"], ["Haswell"], arch="aarch64"))
    assert not numerics.pinned_in(None) and not numerics.pinned_in({})
    unreported = {**_record(["X86_V3"], []),
                  "blas": [{"internal_api": "scipy-openblas", "architecture": None}]}
    assert not numerics.pinned_in(unreported)                # the kernel is unknown
    assert not numerics.pinned_in(_record(["X86_V3"], []))   # no OpenBLAS named at all
    line = numerics.summary(_record(["X86_V3"], ["Haswell"], cpu="AMD EPYC"))
    assert line == "AMD EPYC (x86_64): numpy X86_V3 loops, OpenBLAS Haswell — pinned"
    assert numerics.summary(None) == "an unrecorded machine"


def test_every_provenance_record_names_the_machine_and_the_numerics(tmp_path):
    store.write_result_json(tmp_path / "r.json", {"x": 1.0}, {"p": 1})
    rec = store.read_json(tmp_path / "r.json.provenance.json")
    assert rec["machine"] == machine.describe()
    assert rec["numerics"] == numerics.state()
    assert rec["numerics"]["pinned"] == numerics.pinned_in(rec["machine"])


def test_a_record_without_the_machine_gains_it_and_the_result_is_left_alone(tmp_path):
    path = tmp_path / "r.json"
    store.write_result_json(path, {"x": 1.0}, {"p": 1})
    prov = tmp_path / "r.json.provenance.json"
    old = store.read_json(prov)
    for key in ("machine", "numerics"):
        old.pop(key)
    prov.write_text(json.dumps(old))
    before = path.read_bytes()
    store.write_result_json(path, {"x": 1.0}, {"p": 1})
    rec = store.read_json(prov)
    assert "machine" in rec and "numerics" in rec and path.read_bytes() == before
    rec["date"] = "kept"
    prov.write_text(json.dumps(rec))
    store.write_result_json(path, {"x": 1.0}, {"p": 1})
    assert store.read_json(prov)["date"] == "kept"     # complete records are left alone


def _pair(tmp_path: Path, ref_machine: dict, run_machine: dict, nudge: float) -> tuple:
    ref, run = tmp_path / "ref", tmp_path / "run"
    for d, m, v in ((ref, ref_machine, 1.0), (run, run_machine, 1.0 + nudge)):
        d.mkdir(parents=True)
        store.write_result_json(d / "r.json", {"cost": v, "verdict": "equal"}, {"p": 1})
        prov = d / "r.json.provenance.json"
        rec = store.read_json(prov)
        rec["machine"] = m
        prov.write_text(json.dumps(rec))
    return ref, run


def test_the_check_compares_bit_for_bit_where_both_sides_are_pinned(tmp_path):
    pinned = _record(["X86_V3"], ["Haswell"], cpu="AMD EPYC")
    native = _record(["X86_V3", "X86_V4"], ["SkylakeX"], cpu="AMD EPYC")
    ref, run = _pair(tmp_path / "a", pinned, pinned, 1e-15)
    [rep] = check.compare_trees(ref, run)
    assert rep.exact and not rep.ok and "accepted 0e+00" in rep.problems[0]
    ref, run = _pair(tmp_path / "b", pinned, native, 1e-15)
    [rep] = check.compare_trees(ref, run)
    assert not rep.exact and rep.ok and rep.within == 1     # tolerance off the pin
    line = check.machines_line(ref, [rep], here=native)
    assert line.startswith("reference made on AMD EPYC (x86_64): numpy X86_V3 loops, "
                           "OpenBLAS Haswell — pinned; this check runs on AMD EPYC (x86_64): "
                           "numpy X86_V3+X86_V4 loops, OpenBLAS SkylakeX — not pinned")
    assert "0 result files compared bit for bit, 1 with tolerances" in line


def test_derivation_from_chaotic_trials_follows_the_provenance():
    records = {
        "mce_a.csv": {"parameters": {"n_trials": 10}, "inputs": []},
        "summary.json": {"parameters": {}, "inputs": [{"name": "mce_a.csv"}]},
        "verdicts.json": {"parameters": {}, "inputs": [{"name": "summary.json"}]},
        "grid.json": {"parameters": {"mce_trials": 5}, "inputs": []},
        "plain.json": {"parameters": {"tf": 60}, "inputs": [{"name": "other.csv"}]},
        "other.csv": {"parameters": {}, "inputs": []},
    }
    got = compare.derived_from_chaos(records, {"mce_a.csv": 3})
    assert got == {"mce_a.csv": "holds 3 chaotic MCE trials",
                   "summary.json": "computed from mce_a.csv",
                   "verdicts.json": "computed from summary.json",
                   "grid.json": "computed from Monte Carlo trials of its own"}


@needs_pin
def test_the_cli_computes_at_the_pin_unless_told_otherwise(tmp_path):
    """`python -m wmrcore mce` started without the pin re-executes under it; --native-simd
    keeps the CPU's loops, and the provenance says which."""
    for flag, pinned in (((), True), (("--native-simd",), None)):
        out = tmp_path / ("native" if flag else "pinned")
        proc = _run(_unpinned_env(), "-m", "wmrcore", "mce", "--controllers", "C1",
                    "--trials", "3", "--out", str(out), *flag)
        assert proc.returncode == 0, proc.stderr[-2000:]
        [prov] = out.glob("data/*.csv.provenance.json")
        rec = json.loads(prov.read_text())
        assert rec["numerics"]["opted_out"] is bool(flag)
        if pinned:
            assert rec["numerics"]["pinned"] is True

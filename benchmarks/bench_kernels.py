"""Which CPU-dependent kernel changes the results, and what the numeric pin costs.

numpy dispatches SIMD kernels (``sin``, ``cos``, ``exp``, reductions) by the CPU's
features, OpenBLAS its matrix kernel.  This script runs one small deterministic workload
under each setting this machine can emulate, each in a fresh process (the variables must
be set before numpy is imported):

* ``native`` — what the machine picks by itself;
* ``the numeric pin`` — :func:`wmrcore.numerics.environ` (numpy at ``X86_V3``, OpenBLAS
  ``Haswell``): what every result of ``data/results`` is computed with;
* ``NPY_DISABLE_CPU_FEATURES=<targets>`` — numpy dispatch turned down (e.g. to the
  wheel's baseline, as on a CPU without AVX2/AVX-512);
* ``OPENBLAS_CORETYPE=<kernel>`` — OpenBLAS pinned (Prescott: SSE3 only; Haswell: AVX2;
  Zen; SkylakeX: AVX-512, which falls back where the CPU lacks it).

The workload: the MCE on the MobileSim-like plant (C1, C3 and C4 trials, seed 1, the
fig02-05 settings; C3 holds chaotic trials, C4's saturation uses ``tanh``), an experiment
ensemble (C3 on the Pioneer model with odometry and EKF, ``--members`` noise seeds), a
least-squares line fit (``numpy.polyfit``, LAPACK) and a plain BLAS product ``w @ M``.
Printed per setting: numpy's dispatched targets, the BLAS kernel, the time of the
workload, how many MCE costs differ from the committed reference
``data/results/mce_paper.csv`` (made at the pin's loops), and how many of the other
numbers differ from the pin's.

Run: ``.venv/bin/python benchmarks/bench_kernels.py [--trials 1000] [--members 10]``.
Timings are only meaningful on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (label, environment) of each setting tried.
VARIANTS: tuple[tuple[str, dict[str, str]], ...] = (
    ("native", {}),
    ("the numeric pin", {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",
                         "OPENBLAS_CORETYPE": "Haswell"}),
    ("numpy AVX-512 off (as an AVX2 CPU)", {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL "
                                            "AVX512_SPR"}),
    ("numpy dispatch off (baseline only)", {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 "
                                            "AVX512_ICL AVX512_SPR"}),
    ("OPENBLAS_CORETYPE=Prescott", {"OPENBLAS_CORETYPE": "Prescott"}),
    ("OPENBLAS_CORETYPE=Haswell", {"OPENBLAS_CORETYPE": "Haswell"}),
    ("OPENBLAS_CORETYPE=Zen", {"OPENBLAS_CORETYPE": "Zen"}),
    ("OPENBLAS_CORETYPE=SkylakeX", {"OPENBLAS_CORETYPE": "SkylakeX"}),
    ("dispatch off + Haswell", {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL "
                                "AVX512_SPR", "OPENBLAS_CORETYPE": "Haswell"}),
)
#: the MCE's controllers in the workload
MCE_CONTROLLERS = ("C1", "C3", "C4")


def worker(out: Path, trials: int, members: int) -> None:
    """Compute the workload in this process and save it to ``out`` (.npz + .json)."""
    import numpy as np

    from wmrcore import machine, mce, simulate

    t0 = time.perf_counter()
    mce_costs = {}
    for c in MCE_CONTROLLERS:
        res = mce.run([c], n_trials=trials, seed=1, plant="mobilesim", T=0.1, tf=60.0,
                      x0=[0.0, 0.0, 0.0], progress=False)
        mce_costs[c] = res.costs[c]
    t_mce = time.perf_counter() - t0
    t1 = time.perf_counter()
    gains = np.tile([[1.06, 1.12, 1.95]], (members, 1))
    run = simulate("C3", gains, plant="pioneer", tf=60.0, odometry=True, ekf=True, seed=7,
                   substeps=2)
    exp_costs = np.concatenate([run.cost, run.cost_estimate])
    t_exp = time.perf_counter() - t1
    rng = np.random.default_rng(0)
    w, m = rng.standard_normal((400, 64)), rng.standard_normal((64, 64))
    prod = (w @ m).ravel()
    t = np.linspace(0.0, 60.0, 601)
    fit = np.polyfit(t, np.sin(0.3 * t) + 1e-3 * t, 1)
    np.savez(out, **mce_costs, exp=exp_costs, blas=prod, fit=fit)
    out.with_suffix(".json").write_text(json.dumps({
        "t_mce": t_mce, "t_exp": t_exp, "machine": machine.describe()}))


def _diff(a, b) -> tuple[int, float]:
    import numpy as np

    a, b = np.asarray(a, float), np.asarray(b, float)
    differ = a != b
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.abs(a - b) / np.maximum(np.abs(a), np.abs(b))
    return int(np.count_nonzero(differ)), float(np.nanmax(rel, initial=0.0))


def _reference_mce(trials: int) -> dict:
    import numpy as np

    from wmrcore import store

    _, rows = store.read_table(ROOT / "data" / "results" / "mce_paper.csv")
    out = {}
    for c in MCE_CONTROLLERS:
        costs = [float(r[-1]) for r in rows if r[0] == c]
        out[c] = np.array(costs[:trials]) if len(costs) >= trials else None
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=1000, help="MCE trials per controller")
    p.add_argument("--members", type=int, default=10, help="experiment ensemble size")
    p.add_argument("--worker", type=Path, default=None, help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.worker is not None:
        worker(a.worker, a.trials, a.members)
        return 0
    import numpy as np

    ref = _reference_mce(a.trials)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, env in VARIANTS:
            target = Path(tmp) / f"v{len(results)}.npz"
            full = {k: v for k, v in os.environ.items()
                    if k not in ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES")}
            full.update(env)
            proc = subprocess.run([sys.executable, __file__, "--worker", str(target),
                                   "--trials", str(a.trials), "--members", str(a.members)],
                                  env=full, capture_output=True, text=True, check=False)
            if proc.returncode != 0:
                print(f"{label}: FAILED\n{proc.stderr[-2000:]}")
                continue
            data = dict(np.load(target))
            info = json.loads(target.with_suffix(".json").read_text())
            results[label] = (data, info)
            print(f"  {label}: {info['t_mce'] + info['t_exp']:.1f} s", file=sys.stderr)
    if "the numeric pin" not in results or "native" not in results:
        return 1
    pin, _ = results["the numeric pin"]
    t_nat = sum(results["native"][1][k] for k in ("t_mce", "t_exp"))
    print(f"workload: MCE {' + '.join(MCE_CONTROLLERS)} x {a.trials} trials (mobilesim, "
          f"seed 1), C3 experiment ensemble of {a.members} (pioneer, odometry + EKF), "
          "numpy.polyfit of 601 points, w @ M (400x64 @ 64x64)")
    print("| setting | numpy dispatched | BLAS kernel | time vs native | "
          + " | ".join(f"MCE {c} costs unlike the reference" for c in MCE_CONTROLLERS)
          + " | experiment costs unlike the pin | polyfit unlike the pin | w @ M unlike the "
          "pin |")
    print("|---" * (7 + len(MCE_CONTROLLERS)) + "|")
    for label, (d, info) in results.items():
        m = info["machine"]
        blas = ", ".join(sorted({str(b.get("architecture")) for b in m["blas"]})) or "-"
        disp = " ".join(m["numpy_simd"]["dispatched"]) or "none (baseline " + \
            " ".join(m["numpy_simd"]["baseline"]) + ")"
        t = info["t_mce"] + info["t_exp"]
        cells = []
        for c in MCE_CONTROLLERS:
            if ref[c] is None:
                cells.append("-")
                continue
            n, worst = _diff(ref[c], d[c])
            cells.append(f"{n} / {d[c].size}" + (f" ({worst:.1e})" if n else ""))
        for key in ("exp", "fit", "blas"):
            n, worst = _diff(pin[key], d[key])
            cells.append(f"{n} / {d[key].size}" + (f" ({worst:.1e})" if n else ""))
        print(f"| {label} | {disp} | {blas} | {100 * (t / t_nat - 1):+.0f} % | "
              + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""What the numeric pin costs: the MCE's time at the pin and with the CPU's native loops.

Each repetition runs the same MCE (``--controllers``, ``--trials`` each, seed 1, the
MobileSim-like plant, the paper's settings) in a fresh process, alternating the two
settings so that a change of load on a shared machine hits both alike:

* ``pinned`` — :func:`wmrcore.numerics.environ` (numpy ``X86_V3``, OpenBLAS ``Haswell``);
* ``native`` — ``WMR_NATIVE_SIMD=1`` (what the CPU picks: AVX-512 where it has it).

Printed: the median wall time and the median CPU time (user + system of the process) of
each setting over ``--repeat`` runs, and the pin's cost relative to native.  On a machine
without AVX-512 both settings run the same loops and the cost is zero (noise).

Run: ``.venv/bin/python benchmarks/bench_numerics.py [--trials 1000] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def worker(controllers: list[str], trials: int) -> None:
    """Run the MCE in this process and print its wall and CPU time as JSON."""
    import resource
    import time

    from wmrcore import mce, numerics

    t0, r0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_SELF)
    mce.run(controllers, n_trials=trials, seed=1, progress=False)
    r1 = resource.getrusage(resource.RUSAGE_SELF)
    print(json.dumps({"wall": time.perf_counter() - t0,
                      "cpu": (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime),
                      "pinned": numerics.state()["pinned"]}))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--controllers", nargs="+", default=["C1", "C2", "C3", "C4", "C5", "C6"])
    p.add_argument("--trials", type=int, default=1000)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    a = p.parse_args(argv)
    if a.worker:
        worker(a.controllers, a.trials)
        return 0
    from wmrcore import numerics

    base = {k: v for k, v in os.environ.items()
            if k not in (*numerics.VARIABLES, numerics.OPT_OUT)}
    envs = {"pinned": numerics.environ(base), "native": {**base, numerics.OPT_OUT: "1"}}
    got: dict[str, list[dict]] = {k: [] for k in envs}
    cmd = [sys.executable, __file__, "--worker", "--trials", str(a.trials),
           "--controllers", *a.controllers]
    for i in range(a.repeat):
        for name, env in envs.items():
            proc = subprocess.run(cmd, env={**env, "PYTHONPATH": str(ROOT)},
                                  capture_output=True, text=True, check=True)
            got[name].append(json.loads(proc.stdout))
            print(f"  run {i + 1} {name}: {got[name][-1]['wall']:.2f} s wall, "
                  f"{got[name][-1]['cpu']:.2f} s CPU", file=sys.stderr)
    med = {n: {k: statistics.median(r[k] for r in rs) for k in ("wall", "cpu")}
           for n, rs in got.items()}
    print(f"MCE {' '.join(a.controllers)} x {a.trials} trials, {a.repeat} runs each "
          "(medians)")
    print("| setting | wall [s] | CPU [s] | pinned |")
    print("|---|---|---|---|")
    for n, m in med.items():
        print(f"| {n} | {m['wall']:.2f} | {m['cpu']:.2f} | {got[n][0]['pinned']} |")
    for k in ("wall", "cpu"):
        print(f"the pin's cost ({k}): {100 * (med['pinned'][k] / med['native'][k] - 1):+.0f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())

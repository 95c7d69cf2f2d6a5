"""Benchmark of ``make test`` by phase: unit loop, notebooks, book, the tests on the build.

Run from the repository root, at the numeric pin (as ``make test`` runs)::

    .venv/bin/python -m wmrcore.numerics exec -- .venv/bin/python \\
        benchmarks/bench_test_phases.py [--scratch DIR] [--skip-unit]

The phases are those of one ``make test`` session, run one after the other:

1. **unit** — ``pytest -m "not slow"`` (never starts the scratch build);
2. **notebooks** — the session's scratch build, first part: the repository copied, every
   notebook executed once under nbval (``reproduce --force --no-book --nbval`` in the
   copy), the copy's results compared with ``data/results``
   (:func:`wmrcore.pipeline.check.run_check`, as ``tests/conftest.py`` calls it);
3. **book** — its second part: the worked rerun example and ``jupyter-book build -W``;
4. **slow tests** — ``pytest -m slow`` on that build (``WMR_TEST_SCRATCH``), without the
   browser tests: the book tests, the check's verdict, nbval's verdicts, the reruns;
5. **browser** — ``pytest tests/test_browser.py`` on that build (headless Chromium).

For each phase: wall time and CPU time (user + system of the subprocesses, this
process's own included for phases 2–3).  On a shared machine the CPU time is the honest
figure; the wall time of a phase is what it costs alone on two idle cores only when the
machine is idle.  The targets are those of the README: the whole suite ≤ 300 s on two
cores, the unit loop < 60 s.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGETS = {"unit": 60.0, "total": 300.0}


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _pytest(args: list[str], env: dict[str, str] | None = None) -> int:
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args]
    return subprocess.run(cmd, cwd=ROOT, env={**os.environ, **(env or {})},
                          check=False).returncode


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scratch", default=None, help="scratch folder (default: a new one)")
    ap.add_argument("--skip-unit", action="store_true", help="skip phase 1")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from wmrcore.pipeline.check import run_check

    phases: list[tuple[str, float, float, str]] = []

    def phase(name: str, fn) -> object:
        w0, c0 = time.perf_counter(), _cpu()
        result = fn()
        phases.append((name, time.perf_counter() - w0, _cpu() - c0, str(result)))
        print(f"bench: {name}: {phases[-1][1]:.1f} s wall, {phases[-1][2]:.1f} s CPU "
              f"(result {result})", flush=True)
        return result

    if not args.skip_unit:
        phase("unit", lambda: _pytest(["-m", "not slow"]))
    scratch = Path(args.scratch or tempfile.mkdtemp(prefix="wmr-bench-tests-"))
    lines: list[str] = []
    # phases 2 and 3 are one call (run_check prints the split: "check: ... took ...")
    status = phase("notebooks+book", lambda: run_check(scratch, build=True, jobs=2,
                                                       nbval=True, out=lines.append))
    split = [ln for ln in lines if ln.startswith("check: ") and " took " in ln]
    print("\n".join(split))
    (scratch / ".cache").mkdir(parents=True, exist_ok=True)
    (scratch / ".cache" / "scratch_check.json").write_text(
        json.dumps({"status": status, "log": "\n".join(lines)}), encoding="utf-8")
    env = {"WMR_TEST_SCRATCH": str(scratch)}
    phase("slow tests", lambda: _pytest(["-m", "slow", "--ignore=tests/test_browser.py"],
                                        env))
    phase("browser", lambda: _pytest(["tests/test_browser.py"], env))
    print("\n| phase | wall [s] | CPU [s] | result |\n|---|---:|---:|---|")
    for name, wall, cpu, res in phases:
        print(f"| {name} | {wall:.1f} | {cpu:.1f} | {res} |")
    print(f"| **all** | {sum(p[1] for p in phases):.1f} | {sum(p[2] for p in phases):.1f} | |")
    for ln in split:
        print(f"  {ln}")
    print(f"scratch build kept in {scratch}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

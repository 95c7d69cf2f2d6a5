"""How one notebook executes: papermill (every run) or nbval (a reference run under test).

Both executors have the signature of :data:`~wmrcore.pipeline.tasks.Executor` and run the
notebook in a subprocess whose kernel computes at the numeric pin
(:func:`wmrcore.numerics.environ`), with the notebooks folder as working directory; both
write the executed copy atomically, presented for the book
(:func:`~wmrcore.pipeline.present.present_json`; an in-place run keeps the source form).

* :func:`papermill_executor` — papermill, with the run's parameters injected;
* :func:`nbval_executor` — ``pytest --nbval-lax`` on the source notebook (reference run
  only: nbval injects no parameters).  The one execution serves two purposes: nbval
  compares the outputs of the ``# NBVAL_CHECK_OUTPUT`` cells with the committed ones
  (sanitized by ``tests/nbval_sanitize.cfg``), and the recorder plugin
  (:mod:`wmrcore.pipeline.nbval_record`) saves the cells' outputs as the executed copy,
  which the book and the check read like papermill's.  nbval's verdict goes to
  ``<state>/nbval/NAME.json`` (:func:`nbval_report_path`); a cell that raised fails the
  task, a checked output that differs does not (the notebook's results are whole, and
  the report and the check name the difference).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from .. import numerics, paths, store
from .present import present_json

if TYPE_CHECKING:         # qualified: the API page has two classes named Run
    import wmrcore.pipeline.tasks

__all__ = ["kernel_env", "papermill_executor", "nbval_executor", "nbval_report_path",
           "NBVAL_SANITIZE"]

ROOT = paths.REPO_ROOT

#: nbval's output sanitizers (the test suite's file, in the repository the run executes).
NBVAL_SANITIZE = ROOT / "tests" / "nbval_sanitize.cfg"


def kernel_env(run: wmrcore.pipeline.tasks.Run) -> dict[str, str]:
    """The kernel's environment: this process's, at the numeric pin
    (:func:`wmrcore.numerics.environ`), with the run's output folder."""
    env = numerics.environ()
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    env["WMR_NO_PROGRESS"] = "1"
    env["PYTHONHASHSEED"] = "0"
    if run.reference:
        env.pop(paths.ENV_VAR, None)
    else:
        env[paths.ENV_VAR] = str(run.output_dir)
    return env


def _save(raw: bytes, run: wmrcore.pipeline.tasks.Run, name: str) -> None:
    """Write the executed copy of ``name`` (presented unless the run is in place)."""
    src, dst = run.notebooks_dir / f"{name}.ipynb", run.executed(name)
    dst.parent.mkdir(parents=True, exist_ok=True)
    # the book's copies are presented for a reader; an in-place run writes the source
    # notebook itself, which keeps its parameters cell and nbval markers
    store.atomic_write_bytes(dst, raw if run.in_place else present_json(raw))
    os.chmod(dst, src.stat().st_mode & 0o777 | 0o644)


def papermill_executor(name: str, run: wmrcore.pipeline.tasks.Run, params: Mapping[str, Any]
                       ) -> tuple[bool, float, str]:
    """Execute one notebook through papermill in a subprocess.

    Kernel ``python3`` of the running environment at the numeric pin
    (:mod:`wmrcore.numerics`), working directory the notebooks folder, ``WMR_OUTPUT_DIR``
    set for a rerun; the executed copy is written atomically
    (an interrupted run never leaves half of one).

    Returns
    -------
    (ok, seconds, log tail)
    """
    src = run.notebooks_dir / f"{name}.ipynb"
    with tempfile.TemporaryDirectory(prefix="wmr-params-") as tmp:
        pfile = Path(tmp) / "params.yaml"
        pfile.write_text(yaml.safe_dump(store.to_jsonable(dict(params))), encoding="utf-8")
        tmp_out = Path(tmp) / f"{name}.ipynb"
        cmd = [sys.executable, "-m", "papermill", str(src), str(tmp_out), "-f", str(pfile),
               "-k", "python3", "--cwd", str(run.notebooks_dir), "--no-progress-bar",
               "--request-save-on-cell-execute"]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=ROOT, env=kernel_env(run), capture_output=True,
                              text=True, check=False)
        dt = time.perf_counter() - t0
        if tmp_out.exists():
            _save(tmp_out.read_bytes(), run, name)
    return proc.returncode == 0, dt, (proc.stdout + proc.stderr)[-3000:]


def nbval_report_path(run: wmrcore.pipeline.tasks.Run, name: str) -> Path:
    """Where :func:`nbval_executor` writes nbval's verdict on ``name``."""
    return run.state_dir / "nbval" / f"{name}.json"


def nbval_executor(name: str, run: wmrcore.pipeline.tasks.Run, params: Mapping[str, Any]
                   ) -> tuple[bool, float, str]:
    """Execute one notebook of a reference run under nbval (see the module docstring).

    Returns
    -------
    (ok, seconds, log tail)
        ``ok``: every cell ran without raising and the executed copy was written.

    Raises
    ------
    ValueError
        If ``params`` is not empty (nbval runs a notebook with its defaults only).
    """
    if params or not run.reference:
        raise ValueError(f"nbval_executor runs a reference run's notebook with its defaults; "
                         f"got parameters {sorted(params)} for {name}")
    src = run.notebooks_dir / f"{name}.ipynb"
    report = nbval_report_path(run, name)
    with tempfile.TemporaryDirectory(prefix="wmr-nbval-") as tmp:
        record = Path(tmp) / f"{name}.ipynb"
        cmd = [sys.executable, "-m", "pytest", "--nbval-lax", "--nbval-current-env",
               "--nbval-sanitize-with", str(NBVAL_SANITIZE), "-p", "no:cacheprovider",
               "-p", "wmrcore.pipeline.nbval_record", f"--nbval-record={record}",
               "-q", "--rootdir", str(run.notebooks_dir), "-c", os.devnull, str(src)]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=run.notebooks_dir, env=kernel_env(run),
                              capture_output=True, text=True, check=False)
        dt = time.perf_counter() - t0
        log = (proc.stdout + proc.stderr)[-6000:]
        cells: dict[str, list[int]] = {"errors": [], "mismatches": []}
        written = record.exists()
        if written:
            _save(record.read_bytes(), run, name)
            cells = json.loads(record.with_suffix(".cells.json").read_text(encoding="utf-8"))
    verdict = {"notebook": name, "returncode": proc.returncode, "seconds": round(dt, 1),
               "errors": cells["errors"], "mismatches": cells["mismatches"],
               "passed": proc.returncode == 0, "log": log}
    store.atomic_write_text(report, json.dumps(verdict, indent=1) + "\n")
    ok = written and not cells["errors"] and proc.returncode in (0, 1)
    return ok, dt, log[-3000:]

"""The notebooks as doit tasks: file dependencies, targets, MD5 checks, parallel workers.

Each selected notebook of the :class:`~wmrcore.pipeline.registry.Registry` becomes one
doit task ``nb:NAME`` (run through doit's Python API, ``DoitMain(ModuleTaskLoader(…))``):

* **file_dep** — the notebook's *stamp* (``<state>/stamps/NAME.json``: the hash of the
  notebook's cells without their stored outputs and the parameters passed to it); the
  package files it uses — the source of every module its imports reach, function-level
  imports included, and the package data files those read
  (:mod:`~wmrcore.pipeline.imports`), and ``environment.txt``: editing a module
  re-executes exactly the notebooks that reach it; every file of ``data/paper/``; and
  each declared read resolved as the notebook itself resolves it
  (:meth:`wmrcore.paths.Outputs.input`): the run's own file when a selected notebook
  produces it or the run folder already holds it, else the reference result;
* **targets** — its declared result files, figures and snippets, and its executed copy;
* up-to-date: doit's default MD5 checker; a file that is a target of one task and a
  file_dep of another orders the two, so independent notebooks run side by side
  (``num_process`` workers, threads: each task is a subprocess,
  :mod:`~wmrcore.pipeline.execute`).

The dependency database is ``<state>/doit.db`` (``.cache/`` for the reference run,
``runs/<name>/.cache/`` for a rerun).  Nothing is attributed by modification time and
there is no cache of our own: whether a notebook reruns is doit's decision alone.
"""

from __future__ import annotations

import hashlib
import json
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import paths, store
from .execute import papermill_executor
from .imports import notebook_dependencies
from .registry import Registry

__all__ = ["Run", "RunOutcome", "Executor", "run_pipeline", "package_dependencies",
           "notebook_source_hash", "resolve_input", "task_dicts", "papermill_executor"]

ROOT = paths.REPO_ROOT
BOOK_NOTEBOOKS = paths.BOOK / "notebooks"

STAMP_VERSION = 2


@dataclass
class Run:
    """One invocation of the pipeline: where it reads and writes.

    Attributes
    ----------
    output_dir : pathlib.Path or None
        ``None``: the reference run (``data/results``, ``book/figures``,
        ``book/generated``, executed copies in ``book/notebooks``); else a rerun folder
        with ``data/``, ``figures/``, ``generated/``, ``notebooks/`` and ``.cache/``.
    params : dict
        Parameters of the rerun (each notebook receives the names it declares).
    notebooks_dir : pathlib.Path
        Where the notebooks are.
    reference_data : pathlib.Path
        The reference results (inputs a rerun did not produce come from here).
    package_root : pathlib.Path
        The folder holding the ``wmrcore`` package whose files the tasks depend on
        (:func:`package_dependencies`; the repository).
    force : bool
        Execute every selected notebook whatever doit's checks say.
    in_place : bool
        Execute into ``notebooks/NAME.ipynb`` itself (reference run only).
    """

    output_dir: Path | None = None
    params: dict[str, Any] = field(default_factory=dict)
    notebooks_dir: Path = paths.NOTEBOOKS
    reference_data: Path = paths.RESULTS
    package_root: Path = ROOT
    force: bool = False
    in_place: bool = False

    @property
    def reference(self) -> bool:
        """True for the reference run."""
        return self.output_dir is None

    @property
    def data(self) -> Path:
        """The run's result folder."""
        return self.reference_data if self.reference else self.output_dir / "data"

    @property
    def figures(self) -> Path:
        """The run's figure folder."""
        return paths.FIGURES if self.reference else self.output_dir / "figures"

    @property
    def snippets(self) -> Path:
        """The run's snippet folder."""
        return paths.GENERATED if self.reference else self.output_dir / "generated"

    @property
    def executed_dir(self) -> Path:
        """Where executed copies go."""
        return BOOK_NOTEBOOKS if self.reference else self.output_dir / "notebooks"

    @property
    def state_dir(self) -> Path:
        """doit's database and the stamps. An in-place run keeps its own: it writes the
        committed notebooks, not the book's executed copies, so sharing the reference
        run's state would mark those copies up to date while they are stale."""
        if not self.reference:
            return self.output_dir / ".cache"
        return ROOT / ".cache" / "in-place" if self.in_place else ROOT / ".cache"

    def executed(self, name: str) -> Path:
        """Path of the executed copy of ``name``."""
        if self.in_place:
            return self.notebooks_dir / f"{name}.ipynb"
        return self.executed_dir / f"{name}.ipynb"

    def notebook_params(self, name: str, declared: Iterable[str]) -> dict[str, Any]:
        """The parameters passed to ``name``: those of :attr:`params` it declares, and
        ``output_dir`` for a rerun."""
        if self.reference:
            return {}
        names = set(declared)
        p = {k: v for k, v in self.params.items() if k in names}
        p["output_dir"] = str(self.output_dir)
        return p


@dataclass
class RunOutcome:
    """What one pipeline invocation did."""

    executed: list[str] = field(default_factory=list)
    up_to_date: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    #: not executed because a notebook upstream failed
    skipped: list[str] = field(default_factory=list)
    missing_outputs: dict[str, list[str]] = field(default_factory=dict)
    seconds: float = 0.0
    status: int = 0

    @property
    def ok(self) -> bool:
        """True when doit succeeded and no notebook failed."""
        return self.status == 0 and not self.failed and not self.skipped


#: ``executor(name, run, params) -> (ok, seconds, log tail)``: runs one notebook.
Executor = Callable[[str, Run, Mapping[str, Any]], tuple[bool, float, str]]


# ------------------------------------------------------------------ hashing

def package_dependencies(notebook: Path, root: Path = ROOT) -> list[Path]:
    """The package files a notebook's task depends on: the modules its imports reach and
    the package data files they read (:func:`wmrcore.pipeline.imports.notebook_dependencies`),
    and ``environment.txt``."""
    env = root / "environment.txt"
    return notebook_dependencies(notebook, root) + ([env] if env.is_file() else [])


def notebook_source_hash(path: Path) -> str:
    """Hash of a notebook's cells (type, source, tags) — not of its stored outputs."""
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    cells = [(c.get("cell_type"), "".join(c.get("source", "")),
              sorted(c.get("metadata", {}).get("tags", [])))
             for c in nb.get("cells", [])]
    return hashlib.sha256(json.dumps(cells, sort_keys=True).encode()).hexdigest()


def _write_if_changed(path: Path, text: str) -> None:
    if not (path.is_file() and path.read_text(encoding="utf-8") == text):
        store.atomic_write_text(path, text)


# ------------------------------------------------------------------ the graph

def resolve_input(name: str, run: Run, produced_here: bool) -> Path | None:
    """The file a declared read depends on (the rule of :meth:`paths.Outputs.input`).

    Parameters
    ----------
    name : str
        Result file name.
    run : Run
    produced_here : bool
        A notebook selected in this invocation writes it (it is that task's target).

    Returns
    -------
    pathlib.Path or None
        The run's own file, else the reference result; None when neither exists and no
        selected notebook makes it (the notebook reports the absence itself).
    """
    own = run.data / name
    if produced_here or own.is_file():
        return own
    ref = run.reference_data / name
    return ref if ref.is_file() else None


def _file_deps(registry: Registry, name: str, run: Run, params: Mapping[str, Any],
               made_here: set[str], paper_files: Sequence[Path]) -> list[Path]:
    """What notebook ``name``'s task depends on: its stamp (notebook source and parameters;
    written here when it changed), the package files its imports reach
    (:func:`package_dependencies`), the paper's data files, and each declared read — the
    file :func:`resolve_input` finds, and a committed full-size copy of it (which the
    claims read, :func:`wmrcore.paths.full_size_reference`)."""
    nb = run.notebooks_dir / f"{name}.ipynb"
    stamp = run.state_dir / "stamps" / f"{name}.json"
    _write_if_changed(stamp, json.dumps({
        "version": STAMP_VERSION,
        "notebook": notebook_source_hash(nb),
        "parameters": store.to_jsonable(params),
    }, indent=1, sort_keys=True) + "\n")
    deps = [stamp, *package_dependencies(nb, run.package_root), *paper_files]
    for r in registry[name].reads:
        p = resolve_input(r, run, r in made_here and registry.producer.get(r) != name)
        if p is not None:
            deps.append(p)
        deps += sorted((run.reference_data / "full").glob(f"*/data/{r}"))
    return deps


def task_dicts(registry: Registry, selected: Sequence[str], run: Run, executor: Executor,
               outcome: RunOutcome, out: Callable[[str], None] = print
               ) -> list[dict[str, Any]]:
    """The doit task of each selected notebook (writes the stamps as a side effect).

    Parameters
    ----------
    registry : Registry
    selected : sequence of str
        Notebook names (present in ``run.notebooks_dir``).
    run : Run
    executor : callable
        See :data:`Executor`.
    outcome : RunOutcome
        Receives executed and failed names.
    out : callable
        Where progress lines go.

    Returns
    -------
    list of dict
        doit task dictionaries named ``NAME`` (subtasks of ``nb``).
    """
    from .registry import declared_parameters

    made_here = {w for n in selected for w in registry[n].writes}
    paper_files = sorted(p for p in paths.PAPER_DATA.glob("*") if p.is_file())
    lock = threading.Lock()
    tasks = []
    for name in selected:
        spec = registry[name]
        nb = run.notebooks_dir / f"{name}.ipynb"
        params = run.notebook_params(name, declared_parameters(nb))
        deps = _file_deps(registry, name, run, params, made_here, paper_files)
        targets = ([run.data / w for w in spec.writes]
                   + [run.figures / f for f in spec.figures]
                   + [run.snippets / s for s in spec.snippets])
        if not run.in_place:
            targets.append(run.executed(name))

        def action(name=name, params=params, outputs=tuple(targets)) -> Any:
            ok, dt, log = executor(name, run, params)
            with lock:
                if ok:
                    outcome.executed.append(name)
                    missing = [p.name for p in outputs if not p.is_file()]
                    if missing:
                        outcome.missing_outputs[name] = missing
                    note = f"; declared but not written: {', '.join(missing)}" if missing else ""
                    out(f"  {name:28s} executed ({dt:.1f} s){note}")
                else:
                    outcome.failed.append(name)
                    out(f"  {name:28s} FAILED ({dt:.1f} s)\n{log}")
            if not ok:
                from doit.exceptions import TaskFailed
                return TaskFailed(f"notebook {name} failed")
            return None

        tasks.append({
            "name": name,
            "actions": [(action,)],
            "file_dep": [str(p) for p in deps],
            "targets": [str(p) for p in targets],
            "io": {"capture": False},
            "verbosity": 2,
            "doc": f"execute notebooks/{name}.ipynb",
        })
    return tasks


def _reporter(outcome: RunOutcome, out: Callable[[str], None]) -> Any:
    """A doit reporter that prints one line per notebook and records what it skipped."""
    from doit.exceptions import UnmetDependency
    from doit.reporter import ConsoleReporter

    class Reporter(ConsoleReporter):
        def execute_task(self, task):      # the action prints its own line
            pass

        def add_failure(self, task, fail):
            if ":" not in task.name:       # the group task "nb"
                return
            name = task.name.split(":", 1)[1]
            if isinstance(fail, UnmetDependency):
                outcome.skipped.append(name)
                out(f"  {name:28s} not run (a notebook upstream failed)")
            elif name not in outcome.failed:   # doit's own failure, not the notebook's
                outcome.failed.append(name)
                out(f"  {name:28s} FAILED: {fail.get_msg().strip()[-2000:]}")

        def skip_uptodate(self, task):
            if ":" in task.name:
                name = task.name.split(":", 1)[1]
                outcome.up_to_date.append(name)
                out(f"  {name:28s} up to date")

        def skip_ignore(self, task):
            pass

        def complete_run(self):
            for e in self.runtime_errors:
                out(f"  doit: {str(e).strip()}")

    return Reporter(None, {})


def run_pipeline(registry: Registry, selected: Sequence[str], run: Run, *, jobs: int = 2,
                 executor: Executor | None = None, out: Callable[[str], None] = print
                 ) -> RunOutcome:
    """Run the selected notebooks through doit; only those not up to date execute.

    Parameters
    ----------
    registry : Registry
    selected : sequence of str
        Notebook names; their order does not matter (doit orders them by the graph).
    run : Run
    jobs : int
        Parallel workers (doit ``num_process``; 1: one at a time).
    executor : callable, optional
        Default :func:`papermill_executor`.
    out : callable
        Where progress lines go.

    Returns
    -------
    RunOutcome
    """
    from doit.cmd_base import ModuleTaskLoader
    from doit.doit_cmd import DoitMain

    if jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs}")
    outcome = RunOutcome()
    t0 = time.perf_counter()
    order = [n for n in registry.names if n in set(selected)]
    dicts = task_dicts(registry, order, run, executor or papermill_executor, outcome, out)
    run.state_dir.mkdir(parents=True, exist_ok=True)
    reporter = _reporter(outcome, out)

    def task_nb():
        yield from dicts

    config = {
        "dep_file": str(run.state_dir / "doit.db"),
        "backend": "sqlite3",
        "check_file_uptodate": "md5",
        "verbosity": 2,
        "reporter": reporter,
        "continue": True,
        "always": bool(run.force or run.in_place),
        "num_process": 0 if jobs == 1 else int(jobs),
        "par_type": "thread",
    }
    ns = {"task_nb": task_nb, "DOIT_CONFIG": config}
    outcome.status = DoitMain(ModuleTaskLoader(ns), config_filenames=()).run(["run"])
    outcome.seconds = time.perf_counter() - t0
    return outcome

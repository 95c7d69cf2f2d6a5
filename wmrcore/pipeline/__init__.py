"""The reproduction pipeline: notebooks as doit tasks, reruns, the book.

``python -m wmrcore reproduce [options]`` (see :mod:`wmrcore.cli`) calls
:func:`reproduce`.  ``make book`` is ``python -m wmrcore reproduce``.

* :mod:`~wmrcore.pipeline.registry` — what every notebook reads and writes (the graph);
* :mod:`~wmrcore.pipeline.params` — parameter files and their rules, checked before any
  notebook starts;
* :mod:`~wmrcore.pipeline.tasks` — the notebooks as doit tasks (file dependencies,
  targets, MD5 checks, parallel workers);
* :mod:`~wmrcore.pipeline.imports` — the package modules and data files a notebook's
  imports reach (its task's package dependencies);
* :mod:`~wmrcore.pipeline.execute` — one notebook executed by papermill, or by nbval
  (``--nbval``: the test suite's scratch build);
* :mod:`~wmrcore.pipeline.diff` — ``verdict_diff.md`` of a rerun (verdicts, paired costs);
* :mod:`~wmrcore.pipeline.figure_map` — paper figure/table → chapter → notebook → files;
* :mod:`~wmrcore.pipeline.present` — the executed copy as the book shows it;
* :mod:`~wmrcore.pipeline.book` — table of contents, generated pages, the build.

**The reference run** (no ``-f``) executes every registered notebook (or those of
``--only``) with its defaults, writing ``data/results``, ``book/figures``,
``book/generated`` and ``book/notebooks``, then builds the book.  **A rerun** ``-f
p.yaml`` validates ``p`` first (a bad value: exit 2, nothing written), then executes
into ``runs/<p's stem>/`` (or ``--out DIR``) every notebook that declares one of ``p``'s
parameters and every notebook downstream of those (or exactly the ``--only`` ones), and
writes ``runs/<name>/verdict_diff.md``.  A notebook executes only when doit finds its
stamp, inputs or outputs changed; ``--force`` executes every selected one.
``--dry-run`` checks everything and prints what would execute, with the parameters each
notebook would receive, and writes nothing.

**A notebook that fails** prints one line on stderr (``error: notebook NAME failed:
Exception: message; traceback in LOG``) and the command exits 1; the log
(``runs/<name>.log`` beside the rerun's folder, ``.cache/failed.log`` for the reference
run) holds the traceback read from the failed notebook and papermill's output.  A
rerun's ``verdict_diff.md`` lists the notebooks that failed; a rerun folder the
invocation created and left without any result file is removed.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from .. import paths
from .failures import FailureLog
from .params import UsageError, canonical_specs, load_params, validate
from .registry import REGISTRY, NotebookSpec, Registry, declared_parameters, default_registry
from .tasks import Executor, Run, RunOutcome, papermill_executor, run_pipeline

__all__ = ["reproduce", "list_notebooks", "notebook_names", "select_rerun", "UsageError",
           "Registry", "NotebookSpec", "REGISTRY", "default_registry", "Run", "RunOutcome",
           "run_pipeline", "load_params", "validate"]

ROOT = paths.REPO_ROOT
_REFERENCE_FOLDERS = (paths.RESULTS, paths.FIGURES, paths.GENERATED, paths.BOOK / "notebooks",
                      paths.BOOK, paths.DATA, paths.NOTEBOOKS, ROOT)


def notebook_names(registry: Registry | None = None) -> list[tuple[str, int]]:
    """``(name, stage)`` of the registered notebooks present in ``notebooks/``, in
    dependency order (stage: depth in the read/write graph)."""
    reg = registry or default_registry()
    return [(n, reg.stage(n)) for n in reg.present()]


def list_notebooks(registry: Registry | None = None, out: Callable[[str], None] = print
                   ) -> None:
    """Print the registered notebooks (stage, name, reads → writes) and the unregistered."""
    reg = registry or default_registry()
    for n, st in notebook_names(reg):
        s = reg[n]
        reads = ", ".join(s.reads) or "-"
        writes = ", ".join(s.writes) or "-"
        out(f"{st}  {n:26s} reads {reads}; writes {writes}")
    for n in reg.unregistered():
        out(f"-  {n} (not in the registry: not run)")


def select_rerun(params: dict, registry: Registry, only: Sequence[str] | None = None,
                 notebooks_dir: Path = paths.NOTEBOOKS) -> list[str]:
    """The notebooks a rerun with ``params`` executes.

    Without ``only``: every notebook whose ``parameters`` cell declares one of ``params``'
    names, and every notebook downstream of those through the registry's read/write graph.
    With ``only``: exactly those.

    Raises
    ------
    UsageError
        If ``params`` is empty and ``only`` is not given (nothing would change).
    """
    if only:
        return [n for n in registry.names if n in set(only)]
    if not params:
        raise UsageError("the parameter file sets no parameter: nothing to rerun (use --only "
                         "NAME to rerun notebooks with their defaults)")
    declaring = {n for p in params for n in registry.declaring(p, notebooks_dir)}
    return registry.downstream(declaring) if declaring else []


def _checked_options(reg: Registry, only: Sequence[str] | None, params_file: str | None,
                     out_dir: str | None, in_place: bool, jobs: int) -> list[str] | None:
    """The notebook names of ``only`` (``.ipynb`` dropped), once every option combination
    is known to be valid (:class:`UsageError` otherwise, before anything is written)."""
    if jobs < 1:
        raise UsageError(f"-j/--jobs must be >= 1, got {jobs}")
    present = reg.present()
    if only:
        wanted = [n.removesuffix(".ipynb") for n in only]
        unknown = [n for n in wanted if n not in present]
        if unknown:
            raise UsageError(f"unknown notebook(s) {', '.join(unknown)}; known: "
                             f"{', '.join(present)}")
        only = wanted
    if in_place and (not only or params_file):
        raise UsageError("--in-place needs --only and no -f")
    if out_dir and not params_file:
        raise UsageError("--out applies to a -f rerun only")
    return list(only) if only else None


def _has_results(target: Path) -> bool:
    """True when a run folder holds a result: a file in ``data/``, ``figures/`` or
    ``generated/``."""
    return any(f.is_file() for sub in ("data", "figures", "generated")
               for f in (target / sub).rglob("*"))


def _dry_run(selected: Sequence[str], params: dict, declared: dict, target: Path,
             params_file: str, out: Callable[[str], None]) -> None:
    """Print the notebooks a rerun would execute and the parameters each would receive."""
    out(f"dry run (nothing executed, nothing written): reproduce -f {params_file} would "
        f"execute {len(selected)} notebook(s) into {target}, each where doit finds it not "
        "up to date:")
    for n in selected:
        given = {k: v for k, v in params.items() if k in declared[n]}
        defaults = {k: v for k, v in declared[n].items() if k not in given
                    and k != "output_dir"}
        out(f"  {n}")
        out("    from the file: " + (", ".join(f"{k}={v!r}" for k, v in given.items())
                                      or "nothing (downstream of the file's notebooks)"))
        out("    defaults:      " + (", ".join(f"{k}={v}" for k, v in defaults.items())
                                      or "none"))


def _rerun(reg: Registry, only: Sequence[str] | None, params_file: str, out_dir: str | None,
           force: bool, jobs: int, executor: Executor | None, out: Callable[[str], None],
           err: Callable[[str], None], dry_run: bool = False) -> bool:
    """A ``-f`` rerun into its own folder, with its verdict diff; True on success.
    Parameters, target folder and notebooks are checked before any file is written."""
    params = canonical_specs(load_params(params_file))
    target = Path(out_dir) if out_dir else Path("runs") / Path(params_file).stem
    if not target.is_absolute():
        target = ROOT / target
    target = target.resolve()
    for ref in _REFERENCE_FOLDERS:
        if target == ref.resolve():
            raise UsageError(f"--out {target} is a reference folder; choose another")
    selected = select_rerun(params, reg, only)
    declared = {n: declared_parameters(paths.NOTEBOOKS / f"{n}.ipynb") for n in selected}
    validate(params, declared, source=str(params_file))
    lacking = [n for n in selected if "output_dir" not in declared[n]]
    if lacking:
        raise UsageError(f"notebook(s) {', '.join(lacking)} have no output_dir parameter: "
                         "they cannot be rerun into a separate folder")
    if dry_run:
        _dry_run(selected, params, declared, target, params_file, out)
        return True
    # ---- everything checked: from here on files are written
    created = not target.exists()
    log = FailureLog(target.with_name(target.name + ".log"))
    run = Run(output_dir=target, params=params, force=force)
    out(f"rerun with {params_file} into {target}: {', '.join(selected)}")
    with _user_code_path(params):
        outcome = run_pipeline(reg, selected, run, jobs=jobs,
                               executor=log.wrap(executor or papermill_executor), out=out)
    failed = {n: log.reasons.get(n, "failed (see the output above)") for n in outcome.failed}
    failed.update({n: "not run: a notebook upstream failed" for n in outcome.skipped})
    removed = created and not outcome.ok and not _has_results(target)
    if removed:
        shutil.rmtree(target, ignore_errors=True)
    else:
        from .diff import write_verdict_diff

        diff = write_verdict_diff(target, executed=selected, params=params, failed=failed)
        out(f"  verdict diff: {diff}")
    if not outcome.ok:
        err(log.line(outcome, removed=target if removed else None))
    return outcome.ok


class _user_code_path:
    """While a rerun with controllers of one's own runs: the working directory first on the
    kernels' ``PYTHONPATH``, so that ``module:Class`` resolves in a notebook as it did
    here (file specs are absolute already: :func:`~.params.canonical_specs`)."""

    def __init__(self, params: dict) -> None:
        self.active = "controllers" in params
        self.before: str | None = None

    def __enter__(self) -> None:
        if self.active:
            self.before = os.environ.get("PYTHONPATH")
            os.environ["PYTHONPATH"] = os.pathsep.join(
                [os.getcwd(), *([self.before] if self.before else [])])

    def __exit__(self, *exc: object) -> None:
        if not self.active:
            return
        if self.before is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = self.before


def _stderr(line: str) -> None:
    print(f"error: {line}", file=sys.stderr)


def reproduce(*, only: Sequence[str] | None = None, params_file: str | None = None,
              out_dir: str | None = None, force: bool = False, in_place: bool = False,
              jobs: int = 2, build: bool | None = None, list_only: bool = False,
              dry_run: bool = False, nbval: bool = False, registry: Registry | None = None,
              executor: Executor | None = None, out: Callable[[str], None] = print,
              err: Callable[[str], None] = _stderr) -> int:
    """Run the pipeline (the ``reproduce`` command); returns the exit status.

    Parameters
    ----------
    only : sequence of str, optional
        Run only these notebooks (no book unless ``build=True``).
    params_file : str, optional
        A rerun's papermill YAML file.
    out_dir : str, optional
        The rerun's folder (default ``runs/<stem of params_file>``).
    force, in_place : bool
        See :class:`~wmrcore.pipeline.tasks.Run`.
    jobs : int
        Parallel workers (>= 1).
    build : bool or None
        Build the book; None: for a full reference run only.
    list_only : bool
        Print the registry and return.
    dry_run : bool
        Check everything, print the notebooks that would execute (and, for a rerun, the
        parameters each would receive), write nothing.
    nbval : bool
        Execute the reference run's notebooks under nbval
        (:func:`~wmrcore.pipeline.execute.nbval_executor`: one execution both compares the
        ``# NBVAL_CHECK_OUTPUT`` cells and makes the executed copy); not with ``-f``.
    registry, executor
        For tests (default: :data:`REGISTRY`, papermill).
    out : callable
        Where progress lines go (stdout).
    err : callable
        Where the one line of a failure goes (default: ``error: ...`` on stderr).

    Returns
    -------
    int
        0 success; 1 a notebook or the build failed (one line through ``err``).

    Raises
    ------
    UsageError
        Before anything is executed or written: unknown notebook, bad parameter, bad
        option combination.
    """
    reg = registry or default_registry()
    if list_only:
        list_notebooks(reg, out)
        return 0
    only = _checked_options(reg, only, params_file, out_dir, in_place, jobs)
    if nbval:
        if params_file or in_place or executor is not None:
            raise UsageError("--nbval executes a reference run (no -f, no --in-place)")
        from .execute import nbval_executor

        executor = nbval_executor
    present = reg.present()
    t0 = time.perf_counter()

    if params_file:
        ok = _rerun(reg, only, params_file, out_dir, force, jobs, executor, out, err,
                    dry_run)
        if dry_run:
            return 0
    else:
        selected = only or present
        if dry_run:
            out(f"dry run (nothing executed, nothing written): the reference run would "
                f"execute, where doit finds them not up to date, with their defaults: "
                f"{', '.join(selected)}")
            return 0
        run = Run(force=force, in_place=in_place)
        do_build = (not only) if build is None else build
        do_build = do_build and not in_place
        for n in reg.unregistered():
            out(f"note: {n} is not in the registry (wmrcore/pipeline/registry.py): not run")
        log = FailureLog(ROOT / ".cache" / "failed.log")
        outcome = run_pipeline(reg, selected, run, jobs=jobs,
                               executor=log.wrap(executor or papermill_executor), out=out)
        ok = outcome.ok
        if not ok:
            err(log.line(outcome))
        if ok and do_build:
            from .book import build_book, write_rerun_example

            ok = write_rerun_example(out=out, jobs=jobs)
            if not ok:
                out("  the worked rerun example of the chapter 'Rerunning' FAILED")
            ok = build_book(out=out) and ok
            if not ok:
                err("the book build or its worked rerun example failed (see the output "
                    "above)")
    out(f"{'done' if ok else 'FAILED'} ({time.perf_counter() - t0:.1f} s)")
    return 0 if ok else 1

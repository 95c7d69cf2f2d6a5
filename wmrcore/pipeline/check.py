"""``python -m wmrcore reproduce --check``: rebuild the results and compare them with the
committed reference, number by number.

The check copies the repository's files (tracked and untracked, not ignored: what a fresh
clone with your edits holds) into a scratch folder, re-executes every notebook there
(``python -m wmrcore reproduce --force`` with the copy's package on ``PYTHONPATH``, so
nothing in the working tree is written) and compares the copy's ``data/results`` with the
committed ``data/results`` (:func:`compare_trees`) and the summary cells nbval compares
(``# NBVAL_CHECK_OUTPUT``) of the executed notebooks with the committed notebooks
(:func:`compare_notebooks`):

* where both sides were computed at the numeric pin (:mod:`wmrcore.numerics`; their
  provenance records say so), **bit for bit**: every number, every word and every MCE
  trial's cost identical — on every x86-64 CPU with AVX2 or better;
* otherwise (a CPU the pin cannot cover, or a run with ``WMR_NATIVE_SIMD``), **with
  tolerances**: every word identical — a string that holds numbers must keep its words,
  and each number in it may move by one unit of its last printed digit at most; every
  number nbval compares identical; every other number within ``RTOL`` relative (or
  ``ATOL`` absolute near zero), or, in a file derived from chaotic trials (found from its
  provenance, :func:`~wmrcore.pipeline.compare.derived_from_chaos`), within
  ``DERIVED_BOUND``; the costs of **chaotic** MCE trials (:mod:`wmrcore.mce.chaos`,
  flagged in ``mce_<name>_chaos.csv`` by the run or the reference) only statistically:
  their number per controller (within ``CHAOTIC_COUNT_SLACK``) and their distribution
  (two-sample Kolmogorov–Smirnov test, p ≥ ``KS_ALPHA``).

One line (:func:`machines_line`) names the machine(s) that made the reference and the one
that ran the check, and how many files were compared bit for bit.
:func:`markdown_table` prints one row per file (numbers compared, identical, within
tolerance, chaotic, worst relative difference); :func:`run_check` runs it all, writes the
table to ``book/generated/reproducibility_check.md`` (of the scratch copy and of the
working tree: a build output, not committed) and returns 1 on any disagreement after
naming the first.
"""

from __future__ import annotations

import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from .. import numerics, paths, store
from .compare import NUMBER, FileReport, bound_of, compare_files, derived_from_chaos, read_csv
from .present import is_summary_cell

__all__ = ["scratch_copy", "compare_trees", "compare_notebooks", "markdown_table",
           "run_check", "check_copy", "check_full", "machines_line", "SNIPPET"]

#: The generated table of the last check (included by the chapter Reproducibility).
SNIPPET = "reproducibility_check.md"


def _records(folder: Path) -> dict[str, dict]:
    """File name → provenance record of every result in ``folder`` ({} where unreadable)."""
    out = {}
    for prov in folder.glob("*.provenance.json"):
        try:
            out[prov.name[: -len(".provenance.json")]] = store.read_json(prov)
        except ValueError:
            out[prov.name[: -len(".provenance.json")]] = {}
    return out


def _flagged(folder: Path) -> dict[str, int]:
    """MCE table name → its number of trials flagged chaotic (``mce_<name>_chaos.csv``)."""
    out = {}
    for flags in folder.glob("mce_*_chaos.csv"):
        rows = read_csv(flags)[1:]
        out[flags.name.replace("_chaos.csv", ".csv")] = sum(r[2] == "1" for r in rows)
    return out


def compare_trees(ref_dir: Path, run_dir: Path, *, exact: bool | None = None
                  ) -> list[FileReport]:
    """Compare every result file (provenance records: their parameters and seed) of two
    ``data/results`` folders; a file on one side only is a disagreement.

    Parameters
    ----------
    exact : bool, optional
        Compare bit for bit (True) or with tolerances (False); default: bit for bit for each
        file whose records on both sides say it was computed at the numeric pin
        (:func:`wmrcore.numerics.pinned_in`) or that is byte-identical on both sides, with
        tolerances otherwise.
    """
    ref_dir, run_dir = Path(ref_dir), Path(run_dir)
    names = sorted({p.name for p in ref_dir.iterdir() if p.is_file()}
                   | {p.name for p in run_dir.iterdir() if p.is_file()})
    rec_a, rec_b = _records(ref_dir), _records(run_dir)
    flagged = {**_flagged(run_dir), **_flagged(ref_dir)}
    derived = derived_from_chaos({**rec_b, **rec_a}, flagged)
    reports = []
    for n in names:
        if n.endswith(".provenance.json") or n.startswith("."):
            continue
        ra, rb = ref_dir / n, run_dir / n
        if not ra.is_file() or not rb.is_file():
            rep = FileReport(n)
            rep.problem("only in the " + ("run" if rb.is_file() else "reference"))
            reports.append(rep)
            continue
        ja, jb = rec_a.get(n, {}), rec_b.get(n, {})
        pinned = (numerics.pinned_in(ja.get("machine"))
                  and numerics.pinned_in(jb.get("machine")))
        bitwise = (pinned or ra.read_bytes() == rb.read_bytes()) if exact is None else exact
        rep = compare_files(ra, rb, n, exact=bitwise, bound=bound_of(n, derived, flagged))
        for key in ("parameters", "seed"):
            if ja and jb and ja.get(key) != jb.get(key):
                rep.problem(f"provenance {key} differ")
        reports.append(rep)
    return reports


def machines_line(ref_dir: Path, reports: Sequence[FileReport],
                  here: dict | None = None) -> str:
    """One line: which machine(s) made the reference, which runs the check (``here``,
    default this process's :func:`wmrcore.machine.describe`; its notebooks run at the
    numeric pin), and how the files were compared."""
    from ..machine import describe

    seen: dict[str, int] = {}
    for rec in _records(Path(ref_dir)).values():
        key = numerics.summary(rec.get("machine"))
        seen[key] = seen.get(key, 0) + 1
    made = "; ".join(k if len(seen) == 1 else f"{k} ({v} file{'s' * (v != 1)})"
                     for k, v in sorted(seen.items(), key=lambda kv: -kv[1]))
    files = [r for r in reports if not r.name.startswith("notebooks/")]
    exact = sum(r.exact for r in files)
    how = (f"all {exact} result files compared bit for bit" if exact == len(files) else
           f"{exact} result files compared bit for bit, {len(files) - exact} with tolerances "
           "(a side was not computed at the numeric pin: its loops differ in the last bits, "
           "see the chapter Reproducibility)")
    return (f"reference made on {made}; this check runs on "
            f"{numerics.summary(here or describe())}: {how}")


# ------------------------------------------------------------------ notebooks

def _nbval_outputs(path: Path) -> Iterator[tuple[int, str]]:
    """``(k, text)`` of the k-th summary cell (``# NBVAL_CHECK_OUTPUT``), sanitized as
    ``tests/nbval_sanitize.cfg`` does."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    cells = [c for c in nb.get("cells", []) if is_summary_cell(c)]
    for i, cell in enumerate(cells):
        text = []
        for o in cell.get("outputs", []):
            if o.get("output_type") == "stream" and o.get("name") == "stdout":
                text.append("".join(o.get("text", "")))
            elif "data" in o and "text/plain" in o["data"]:
                text.append("".join(o["data"]["text/plain"]))
        yield i, _sanitize("".join(text))


def _sanitize(text: str) -> str:
    for pat, rep in ((r"0x[0-9a-fA-F]+", "0xADDRESS"), (r"/tmp/[\w.\-/]+", "TMPPATH"),
                     (r"(/[\w.\-]+)+/(book|data|notebooks|runs)/", r"REPO/\2/")):
        text = re.sub(pat, rep, text)
    return text


def compare_notebooks(committed: Path, executed: Path) -> list[FileReport]:
    """The nbval-compared summary cells of every committed notebook against its executed
    copy: identical, number for number."""
    reports = []
    for nb in sorted(Path(committed).glob("*.ipynb")):
        run = Path(executed) / nb.name
        if not run.is_file():
            continue
        rep = FileReport(f"notebooks/{nb.name} (nbval)")
        a, b = dict(_nbval_outputs(nb)), dict(_nbval_outputs(run))
        for i in sorted(set(a) | set(b)):
            x, y = a.get(i, ""), b.get(i, "")
            nx, ny = NUMBER.findall(x), NUMBER.findall(y)
            rep.compared += len(nx)
            if x == y:
                rep.identical += len(nx)
            else:
                first = next((f"{p} -> {q}" for p, q in zip(nx, ny, strict=False) if p != q),
                             "the text")
                rep.problem(f"summary cell {i} differs ({first})")
        if a:
            reports.append(rep)
    return reports


# ------------------------------------------------------------------ report

def markdown_table(reports: Sequence[FileReport]) -> str:
    """The check's table (GitHub pipe table): one row per file."""
    from ..reporting import markdown_table as table

    rows = [[f"`{r.name}`", r.compared, r.identical, r.within, r.chaotic,
             f"{r.worst:.1e}" if r.worst else "0", "yes" if r.ok else "**no**"]
            for r in reports]
    tot = [sum(getattr(r, k) for r in reports) for k in ("compared", "identical", "within",
                                                         "chaotic")]
    rows.append(["**all**", *tot, f"{max((r.worst for r in reports), default=0):.1e}",
                 "yes" if all(r.ok for r in reports) else "**no**"])
    return table(["file", "numbers compared", "identical", "within tolerance", "chaotic",
                  "worst relative difference", "agrees"], rows)


def scratch_copy(dest: Path, root: Path = paths.REPO_ROOT) -> Path:
    """Copy the repository's files (tracked and untracked, not ignored) into ``dest``."""
    proc = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=root,
                          capture_output=True, check=True)
    dest = Path(dest)
    for name in filter(None, proc.stdout.decode("utf-8").split("\0")):
        src = root / name
        if src.is_file():
            target = dest / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target)
    return dest


def _in_copy(copy: Path, args: Sequence[str], module: Sequence[str] = ("wmrcore", "reproduce")
             ) -> subprocess.CompletedProcess[str]:
    """``python -m wmrcore reproduce ARGS`` (or ``python -m MODULE ARGS``) in the copy, with
    the copy's package, at the numeric pin; in a session of its own, so an interrupted
    check ends the notebooks it started too."""
    env = {k: v for k, v in numerics.environ().items() if k != paths.ENV_VAR}
    env["PYTHONPATH"] = str(copy) + os.pathsep + env.get("PYTHONPATH", "")
    cmd = [sys.executable, "-m", *module, *args]
    proc = subprocess.Popen(cmd, cwd=copy, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        stdout, stderr = proc.communicate()
    except BaseException:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        proc.wait()
        raise
    return subprocess.CompletedProcess(cmd, proc.returncode, stdout, stderr)


def _children_cpu() -> float:
    """CPU seconds (user + system) of this process's finished children so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _timed(what: str, out: Callable[[str], None], fn: Callable[[], subprocess.CompletedProcess[str]]
           ) -> subprocess.CompletedProcess[str]:
    """``fn()``, then one line ``check: WHAT took W s wall, C s CPU`` (CPU: user + system of
    the subprocesses, the honest figure on a shared machine)."""
    w0, c0 = time.perf_counter(), _children_cpu()
    proc = fn()
    out(f"check: {what} took {time.perf_counter() - w0:.1f} s wall, "
        f"{_children_cpu() - c0:.1f} s CPU")
    return proc


def run_check(scratch: str | os.PathLike[str] | None = None, *, build: bool = False,
              jobs: int = 2, full: bool = False, nbval: bool = False,
              out: Callable[[str], None] = print) -> int:
    """Rebuild every result in a scratch copy and compare it with ``data/results``.

    Parameters
    ----------
    scratch : path-like, optional
        The scratch folder (created; default a new temporary folder).
    build : bool
        Also build the copy's book (its chapter Reproducibility shows this check's table;
        ``<scratch>/_build/html``).
    jobs : int
        Parallel notebooks.
    full : bool
        Also recompute the committed full-size studies in the copy
        (``python -m wmrcore.pipeline.full``, about half an hour on two cores) and compare
        each with ``data/results/full/<study>/data`` (:func:`check_full`).
    nbval : bool
        Execute the notebooks under nbval (``reproduce --nbval``): the same execution also
        compares their checked cells with the committed ones, verdicts in
        ``<scratch>/.cache/nbval/NAME.json`` (the test suite's route: each notebook
        executes once for nbval, the check and the book).

    Returns
    -------
    int
        0 when everything agrees, 1 on the first disagreement (named) or a failed run.
    """
    copy = Path(scratch) if scratch else Path(tempfile.mkdtemp(prefix="wmr-check-"))
    copy, root = copy.resolve(), paths.REPO_ROOT.resolve()
    if copy == root or (root in copy.parents and (root / "runs") not in copy.parents):
        from .params import UsageError

        raise UsageError(f"--out {copy}: the check's scratch folder must lie outside the "
                         "repository or under runs/")
    scratch_copy(copy)
    out(f"check: re-executing every notebook in {copy}")
    args = ["--force", "--no-book", "-j", str(jobs), *(["--nbval"] if nbval else [])]
    proc = _timed("executing the notebooks", out, lambda: _in_copy(copy, args))
    out(proc.stdout.rstrip())
    if proc.returncode != 0:
        out(f"check FAILED: the pipeline failed in the scratch copy\n{proc.stderr[-4000:]}")
        return 1
    status, _ = check_copy(copy, out=out)
    if full:
        status = max(status, check_full(copy, out=out)[0])
    if build:
        proc = _timed("the book (worked example and build)", out,
                      lambda: _in_copy(copy, ["-j", str(jobs)]))
        out(proc.stdout.rstrip()[-2000:])
        if proc.returncode != 0:
            out(f"check: the book build in the scratch copy FAILED\n{proc.stderr[-4000:]}")
            return 1
    return status


def check_full(copy: Path, *, reference: Path = paths.RESULTS / "full",
               out: Callable[[str], None] = print) -> tuple[int, list[FileReport]]:
    """Recompute every committed full-size study in the scratch ``copy`` and compare its
    result files with the committed ones (as :func:`compare_trees` does: bit for bit where
    both sides were computed at the numeric pin).

    Returns
    -------
    (int, list of FileReport)
        0 when every full-size study agrees, else 1.
    """
    studies = sorted(p.name for p in Path(reference).iterdir() if (p / "data").is_dir())
    out(f"check --full: recomputing {len(studies)} full-size studies in {copy}")
    proc = _in_copy(copy, ["--budget-min", "1e9", *[a for s in studies for a in ("--only", s)]],
                    module=("wmrcore.pipeline.full",))
    if proc.returncode != 0:
        out(f"check --full FAILED: the full-size runs failed\n{proc.stderr[-4000:]}")
        return 1, []
    reports = []
    for st in studies:
        for rep in compare_trees(Path(reference) / st / "data",
                                 copy / "data" / "results" / "full" / st / "data"):
            rep.name = f"full/{st}/{rep.name}"
            rep.problems = [f"full/{st}/{p}" for p in rep.problems]
            reports.append(rep)
    out(markdown_table(reports))
    bad = [p for r in reports for p in r.problems]
    if bad:
        out(f"check --full FAILED: {len(bad)} disagreement(s); the first: {bad[0]}")
        return 1, reports
    exact = sum(r.exact for r in reports)
    out(f"check --full passed: {len(reports)} full-size result files agree "
        f"({exact} bit for bit)")
    return 0, reports


def check_copy(copy: Path, *, reference: Path = paths.RESULTS,
               notebooks: Path = paths.NOTEBOOKS, snippet: bool = True,
               out: Callable[[str], None] = print) -> tuple[int, list[FileReport]]:
    """Compare an executed copy (``<copy>/data/results``, ``<copy>/book/notebooks``) with
    the reference; print the table (and write it as :data:`SNIPPET` into the copy's and
    the working tree's ``book/generated`` when ``snippet``).

    Returns
    -------
    (int, list of FileReport)
        0 when everything agrees, else 1 (after printing the first disagreement).
    """
    copy = Path(copy)
    reports = compare_trees(reference, copy / "data" / "results")
    line = machines_line(reference, reports)
    reports += compare_notebooks(notebooks, copy / "book" / "notebooks")
    table = markdown_table(reports)
    if snippet:
        for folder in (copy / "book" / "generated", paths.GENERATED):
            store.atomic_write_text(folder / SNIPPET, table + "\n" + line + "\n")
    out(table)
    out(line)
    if any(not r.ok for r in reports):
        first = next(p for r in reports for p in r.problems)
        n = sum(len(r.problems) for r in reports)
        out(f"check FAILED: {n} disagreement(s); the first: {first}")
        return 1, reports
    out("check passed: the reference reproduces on this machine")
    return 0, reports

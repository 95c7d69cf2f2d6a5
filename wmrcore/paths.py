"""Every path the package writes or reads, from one place (bottom layer).

Notebooks never build paths relative to their working directory (nbval runs them in
their own folder, papermill wherever it is called): they call :func:`outputs`.

* The **reference run** (``output_dir=None`` and no ``WMR_OUTPUT_DIR`` in the environment)
  writes figures to ``book/figures/`` and result tables to ``data/results/``.
* Any other run — new parameters, nbval under ``make test`` — passes an ``output_dir``
  (or sets ``WMR_OUTPUT_DIR``) and writes ``<output_dir>/figures`` and
  ``<output_dir>/data``; it never overwrites the reference results.

Inputs (the paper's reported values) live in ``data/paper/`` and are read from the
repository in every case.

**Result files another notebook wrote** are found with :meth:`Outputs.input`: from the
run's own data folder when that run (or the notebook upstream of it in the pipeline)
produced the file, else from the committed reference results (``data/results``).  Each
resolution is recorded — ``run`` or ``reference``, the repository-relative path and the
file's SHA-256 — and :func:`resolved_inputs` returns the records, which
:func:`wmrcore.store.provenance` writes into the provenance of every result written
afterwards by the same process.
"""

from __future__ import annotations

import hashlib
import os
import threading
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

__all__ = ["REPO_ROOT", "DATA", "PAPER_DATA", "RESULTS", "FIGURES", "GENERATED", "BOOK",
           "NOTEBOOKS", "REFERENCE_FOLDERS", "in_checkout", "workspace", "runs_dir",
           "reference_folder",
           "Outputs", "outputs", "reference_results", "InputRecord", "resolved_inputs",
           "input_record", "clear_resolved_inputs"]

REPO_ROOT = Path(__file__).resolve().parent.parent
BOOK = REPO_ROOT / "book"
FIGURES = BOOK / "figures"
GENERATED = BOOK / "generated"
DATA = REPO_ROOT / "data"
PAPER_DATA = DATA / "paper"
RESULTS = DATA / "results"
NOTEBOOKS = REPO_ROOT / "notebooks"

ENV_VAR = "WMR_OUTPUT_DIR"

#: The folders of the reference run and of the repository's sources: nothing but the
#: reference run (``reproduce``, ``reproduce --in-place``) writes into them.
REFERENCE_FOLDERS: tuple[Path, ...] = (RESULTS, FIGURES, GENERATED, BOOK, DATA, NOTEBOOKS,
                                       REPO_ROOT / "wmrcore", REPO_ROOT / "tests")


def in_checkout() -> bool:
    """True when the package runs from a clone of the repository (``make setup``'s
    editable install), False in an installed package (``pip install wmrcore``)."""
    return (REPO_ROOT / "pyproject.toml").is_file() and NOTEBOOKS.is_dir()


def workspace() -> Path:
    """Where the command line's relative paths start: the repository root in a clone,
    else the working directory."""
    return REPO_ROOT if in_checkout() else Path.cwd()


def runs_dir() -> Path:
    """The folder of runs that are not the reference (``runs/`` of :func:`workspace`;
    not committed)."""
    return workspace() / "runs"


def reference_folder(path: str | os.PathLike[str]) -> Path | None:
    """The reference or source folder that holds ``path`` (or is it), else None.

    Inside a clone every folder but ``runs/`` counts: a reference or source folder of
    :data:`REFERENCE_FOLDERS` is returned as such, any other place in the repository as
    the repository root (a run written there would spread over the tracked tree).  Always
    None outside a clone, and under ``runs/``.
    """
    if not in_checkout():
        return None
    p, root = Path(path).resolve(), REPO_ROOT.resolve()
    if p != root and root not in p.parents:
        return None
    runs = (root / "runs").resolve()
    if p == runs or runs in p.parents:
        return None
    for ref in REFERENCE_FOLDERS:
        r = ref.resolve()
        if p == r or r in p.parents:
            return ref
    return REPO_ROOT

#: Where a resolved input came from (:meth:`Outputs.input`).
SOURCES = ("run", "reference", "missing")


@dataclass(frozen=True, order=True)
class InputRecord:
    """Where one input result file was read from.

    Attributes
    ----------
    name : str
        File name in the data folder (``"mce_best.json"``).
    source : {"run", "reference", "missing"}
        ``"run"``: the run's own data folder; ``"reference"``: ``data/results``;
        ``"missing"``: neither holds it (the reader decides what that means).
    path : str or None
        Repository-relative POSIX path (a run folder outside the repository is written
        ``<output_dir>/data/NAME``); None when missing.  Never an absolute path, so the
        record repeats for the same inputs.
    sha256 : str or None
        SHA-256 of the file when it was resolved; None when missing.
    """

    name: str
    source: str
    path: str | None
    sha256: str | None

    def as_dict(self) -> dict[str, Any]:
        """The record as a plain dict (JSON-ready)."""
        return asdict(self)


_RESOLVED: dict[tuple[str, str, str | None], InputRecord] = {}
_LOCK = threading.Lock()


def resolved_inputs() -> list[dict[str, Any]]:
    """Every input resolved by :meth:`Outputs.input` in this process, sorted.

    Returns
    -------
    list of dict
        ``{"name", "source", "path", "sha256"}`` per distinct resolution, sorted by name,
        source and path (deterministic: no dates, no absolute paths).
    """
    with _LOCK:
        return [r.as_dict() for r in sorted(_RESOLVED.values(),
                                            key=lambda r: (r.name, r.source, r.path or ""))]


def input_record(name: str) -> dict[str, Any] | None:
    """The latest-sorted record of ``name`` among :func:`resolved_inputs` (None if never
    resolved)."""
    hits = [r for r in resolved_inputs() if r["name"] == name]
    return hits[-1] if hits else None


def clear_resolved_inputs() -> None:
    """Forget the recorded resolutions (tests; a new run in the same process)."""
    with _LOCK:
        _RESOLVED.clear()


def full_size_reference(name: str) -> Path | None:
    """The committed full-size result ``data/results/full/<study>/data/NAME`` (written by
    :mod:`wmrcore.pipeline.full`), when exactly one full-size run holds ``name``."""
    hits = sorted((RESULTS / "full").glob(f"*/data/{name}"))
    return hits[0] if len(hits) == 1 else None


def _display(path: Path, run_root: Path | None) -> str:
    p = path.resolve()
    try:
        return p.relative_to(REPO_ROOT.resolve()).as_posix()
    except ValueError:
        pass
    if run_root is not None:
        try:
            return "<output_dir>/" + p.relative_to(run_root.resolve()).as_posix()
        except ValueError:
            pass
    return "<outside>/" + p.name


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@dataclass(frozen=True)
class Outputs:
    """Where one run writes.

    Attributes
    ----------
    figures : pathlib.Path
        Figure folder (created on demand).
    data : pathlib.Path
        Result-table folder (created on demand).
    reference : bool
        True for the reference run (the book's figures and ``data/results``).
    """

    figures: Path
    data: Path
    reference: bool

    @property
    def snippets(self) -> Path:
        """Folder of generated Markdown snippets the book includes (``book/generated``)."""
        return GENERATED if self.reference else self.data.parent / "generated"

    def snippet(self, name: str) -> Path:
        """Path of a generated Markdown snippet, creating the folder."""
        self.snippets.mkdir(parents=True, exist_ok=True)
        return self.snippets / name

    def figure(self, name: str) -> Path:
        """Path of a figure file, creating the folder."""
        self.figures.mkdir(parents=True, exist_ok=True)
        return self.figures / name

    def table(self, name: str) -> Path:
        """Path of a result file, creating the folder."""
        self.data.mkdir(parents=True, exist_ok=True)
        return self.data / name

    def input(self, name: str) -> Path:
        """Resolve a result file another notebook wrote, and record where it came from.

        The run's own data folder wins when it holds ``name`` (this run, or a notebook
        upstream of it in the same run folder, produced it); otherwise the committed
        reference result ``data/results/NAME``.  The resolution is recorded
        (:func:`resolved_inputs`) and enters the provenance of every result this process
        writes afterwards.

        Parameters
        ----------
        name : str
            A file name in the data folder (no directory part), e.g. ``"mce_best.json"``.

        Returns
        -------
        pathlib.Path
            The file to read; the reference path when neither folder holds it (recorded
            as ``"missing"``: the reader reports the absence its own way).

        Raises
        ------
        ValueError
            If ``name`` is empty or has a directory part.
        """
        return self.resolve_input(name)[0]

    def resolve_input(self, name: str, full_size: bool = False) -> tuple[Path, InputRecord]:
        """:meth:`input` and the record it made: ``(path, InputRecord)``.

        For a reader that shows where each input came from (e.g. the claims' verdict
        table): ``record.source`` is ``"run"``, ``"reference"`` or ``"missing"``.
        With ``full_size``, a reference input of which a committed full-size run holds a
        copy (:func:`full_size_reference`) is read from that run instead (the record's
        path says which).
        """
        if not isinstance(name, str) or not name or Path(name).name != name or name in (".", ".."):
            raise ValueError(f"input name must be a plain file name, got {name!r}")
        own = self.data / name
        ref = (full_size and full_size_reference(name)) or RESULTS / name
        run_root = None if self.reference else self.data.parent
        if not self.reference and own.is_file():
            path, source = own, "run"
        elif ref.is_file():
            path, source = ref, "reference"
        else:
            path, source = ref, "missing"
        if source == "missing":
            rec = InputRecord(name, source, None, None)
        else:
            rec = InputRecord(name, source, _display(path, run_root), _sha256(path))
        with _LOCK:
            # one record per (name, source, path): a file read twice is recorded once,
            # with the digest of its last reading
            _RESOLVED[(rec.name, rec.source, rec.path)] = rec
        return path, rec


def outputs(output_dir: str | os.PathLike[str] | None = None) -> Outputs:
    """Resolve a notebook's ``output_dir`` parameter.

    Parameters
    ----------
    output_dir : path-like or None
        ``None``: the ``WMR_OUTPUT_DIR`` environment variable if set, else the reference
        locations (``book/figures``, ``data/results``).  A path: ``<path>/figures`` and
        ``<path>/data`` (relative paths are taken from the repository root).
    """
    if output_dir is None:
        output_dir = os.environ.get(ENV_VAR) or None
    if output_dir is None or str(output_dir) == "reference":
        return Outputs(FIGURES, RESULTS, True)
    p = Path(output_dir)
    if not p.is_absolute():
        p = REPO_ROOT / p
    return Outputs(p / "figures", p / "data", False)


def reference_results(name: str) -> Path:
    """Path of a committed reference result (read by downstream notebooks)."""
    return RESULTS / name

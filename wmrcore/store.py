"""Atomic result files with provenance.

Every result file is written to a temporary file in the same folder, flushed and
``fsync``-ed, then moved over the target with :func:`os.replace` (atomic on POSIX): an
interrupted run leaves either the old file or the new one, never half of one.  A
provenance record ``<name>.provenance.json`` is written beside each result (after it),
holding the parameters, seed, package versions, the input result files this process
resolved before writing (:func:`wmrcore.paths.resolved_inputs`: ``run`` or
``reference``, repository-relative path, SHA-256), git revision, date, the machine
(:func:`wmrcore.machine.describe`: CPU, numpy's SIMD targets, BLAS kernel, OS, libc,
Python) and the numeric environment in effect (:func:`wmrcore.numerics.state`: whether
numpy's loops and OpenBLAS's kernel were those of the pin); :func:`read_table`
checks that the record exists and names the file's SHA-256, so a result without a
matching record is never trusted.

Tables are CSV (plain text, diff-able, read without pandas): a header row, then rows;
floats written with ``repr`` (17 significant digits), so a reload is exact.
"""

from __future__ import annotations

import csv
import datetime as _dt
import hashlib
import io
import json
import os
import platform
import subprocess
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from . import machine as _machine
from . import numerics as _numerics
from . import paths as _paths
from .paths import REPO_ROOT

__all__ = ["atomic_write_bytes", "atomic_write_text", "write_json", "read_json",
           "write_table", "read_table", "provenance", "write_with_provenance",
           "to_jsonable", "sha256", "write_result_json", "read_result_json", "VOLATILE"]

_UMASK = os.umask(0)
os.umask(_UMASK)

#: Provenance keys that say when, from which commit, on which machine and in which numeric
#: environment a file was written: an identical result written again leaves the old record
#: in place — unless the old record lacks one of them, which the new record then adds.
VOLATILE: tuple[str, ...] = ("date", "git_revision", "machine", "numerics")

_PACKAGES = ("numpy", "scipy", "matplotlib", "filterpy", "papermill", "wmrcore")


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temp file + fsync + os.replace)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_UMASK)   # mkstemp makes 0600; use the usual file mode
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def to_jsonable(obj: Any) -> Any:
    """Convert numpy scalars/arrays, tuples, paths to plain JSON types (recursively)."""
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    if isinstance(obj, float) and not np.isfinite(obj):
        return str(obj)
    return obj


def write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as sorted, indented JSON, atomically."""
    text = json.dumps(to_jsonable(obj), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    return atomic_write_text(path, text)


def read_json(path: str | os.PathLike[str]) -> Any:
    """Read a JSON file; a malformed file raises ``ValueError`` naming it."""
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"malformed JSON in {path}: {exc}") from None


def sha256(path: str | os.PathLike[str]) -> str:
    """SHA-256 hex digest of a file."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _git_revision() -> str | None:
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO_ROOT, capture_output=True,
                             text=True, timeout=10, check=False)
        rev = out.stdout.strip()
        if not rev:
            return None
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "wmrcore"],
                               cwd=REPO_ROOT, capture_output=True, text=True, timeout=10,
                               check=False).stdout.strip()
        return rev + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def provenance(params: Mapping[str, Any], seed: Any = None) -> dict[str, Any]:
    """A provenance record: parameters, seed, versions, inputs, git revision, date, machine.

    ``inputs`` lists every input result file resolved so far in this process through
    :meth:`wmrcore.paths.Outputs.input` (sorted ``{"name", "source", "path", "sha256"}``
    records; ``[]`` when none) — deterministic, so an identical rerun leaves the record
    byte-identical.  ``machine`` (:func:`wmrcore.machine.describe`) names where the file
    was computed and ``numerics`` (:func:`wmrcore.numerics.state`) whether it ran at the
    numeric pin; like ``date`` they are not compared when deciding whether a rerun left a
    result unchanged.
    """
    versions = {}
    for pkg in _PACKAGES:
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    return {
        "parameters": to_jsonable(dict(params)),
        "seed": to_jsonable(seed),
        "inputs": _paths.resolved_inputs(),
        "versions": versions,
        "python": platform.python_version(),
        "git_revision": _git_revision(),
        "date": _dt.datetime.now(_dt.UTC).replace(microsecond=0).isoformat(),
        "machine": _machine.describe(),
        "numerics": _numerics.state(),
    }


def _provenance_path(path: Path) -> Path:
    return path.with_name(path.name + ".provenance.json")


def _deterministic(record: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a provenance record that must repeat for the same inputs (not when,
    from which commit or on which machine it was written)."""
    return {k: v for k, v in record.items() if k not in VOLATILE}


def write_with_provenance(path: str | os.PathLike[str], data: bytes,
                          params: Mapping[str, Any], seed: Any = None) -> Path:
    """Write a result file and its provenance record (both atomically).

    If the file already holds exactly ``data`` and the old record has the same
    parameters, seed and versions, nothing is rewritten (so a rerun leaves the
    committed files byte-identical) — unless the old record lacks a key of
    :data:`VOLATILE` (a record written before the key existed): then the record alone is
    rewritten, the result file is left as it is.
    """
    path = Path(path)
    prov_path = _provenance_path(path)
    record = provenance(params, seed)
    digest = hashlib.sha256(data).hexdigest()
    record["sha256"] = digest
    record["file"] = path.name
    if path.exists() and prov_path.exists():
        try:
            old = read_json(prov_path)
            if (old.get("sha256") == digest and sha256(path) == digest
                    and _deterministic(old) == _deterministic(record)):
                if all(k in old for k in VOLATILE):
                    return path
                write_json(prov_path, record)
                return path
        except ValueError:
            pass
    # remove the old record first: a crash between the two writes leaves a result
    # without a record, which read_table refuses, instead of a stale record
    if prov_path.exists():
        prov_path.unlink()
    atomic_write_bytes(path, data)
    write_json(prov_path, record)
    return path


def write_table(path: str | os.PathLike[str], header: Sequence[str],
                rows: Iterable[Sequence[Any]], params: Mapping[str, Any],
                seed: Any = None) -> Path:
    """Write a CSV table atomically with its provenance record.

    Parameters
    ----------
    path : path-like
        Target ``.csv`` file.
    header : sequence of str
        Column names.
    rows : iterable of sequences
        Rows; floats are written with full precision.
    params : mapping
        Parameters that produced the table.
    seed : optional
        Seed(s) used.
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(header))
    for row in rows:
        w.writerow([repr(float(v)) if isinstance(v, (float, np.floating)) else
                    (int(v) if isinstance(v, np.integer) else v) for v in row])
    return write_with_provenance(path, buf.getvalue().encode("utf-8"), params, seed)


def _trusted(path: str | os.PathLike[str], check: bool) -> Path:
    """``path`` if it exists and (with ``check``) matches its provenance record."""
    path = Path(path)
    if not path.exists():
        raise ValueError(f"result file {path} does not exist (run the notebook that makes it)")
    if check:
        prov = _provenance_path(path)
        if not prov.exists():
            raise ValueError(f"{path} has no provenance record {prov.name}: not trusted")
        if read_json(prov).get("sha256") != sha256(path):
            raise ValueError(f"{path} does not match its provenance record: not trusted")
    return path


def write_result_json(path: str | os.PathLike[str], obj: Any, params: Mapping[str, Any],
                      seed: Any = None) -> Path:
    """Write a JSON result atomically with its provenance record."""
    text = json.dumps(to_jsonable(obj), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    return write_with_provenance(path, text.encode("utf-8"), params, seed)


def read_result_json(path: str | os.PathLike[str], *, check: bool = True) -> Any:
    """Read a JSON result, refusing it (``ValueError``) without a matching provenance record."""
    path = _trusted(path, check)
    return read_json(path)


def read_table(path: str | os.PathLike[str], *, check: bool = True
               ) -> tuple[list[str], list[list[str]]]:
    """Read a CSV table written by :func:`write_table`.

    Parameters
    ----------
    check : bool
        Refuse the file unless its provenance record exists and names its SHA-256.

    Returns
    -------
    (header, rows)
        Strings; convert columns as needed.
    """
    path = _trusted(path, check)
    with path.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{path} is empty")
    return rows[0], rows[1:]

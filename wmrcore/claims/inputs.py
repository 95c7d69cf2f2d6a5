"""Reading the result files a verdict is judged on, and the costs inside them."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .. import store

__all__ = ["REPEATABILITY_FILES", "Inputs", "MissingInput"]

#: Files accepted, in order, as the repeated-MCE input of the ordering claim: the table of
#: the ``mce_repeatability`` notebook, else the claims notebook's own small repetition
#: (:func:`wmrcore.studies.mce_seed_minima`).
REPEATABILITY_FILES = ("mce_repeatability.csv", "mce_seeds.json")


# ----------------------------------------------------------------------------- inputs


class MissingInput(ValueError):
    """An input file of a verdict is missing (a rerun in which the notebook that makes it
    did not run): the claim is *pending*.  ``names``: the file(s) looked for; ``where``:
    where they were looked for."""

    def __init__(self, names: Sequence[str], where: str) -> None:
        self.names = tuple(names)
        self.where = where
        what = (f"input file {self.names[0]} of a verdict is missing" if len(self.names) == 1
                else f"input file of a verdict is missing: none of {', '.join(self.names)} "
                     "exists")
        super().__init__(f"{what}: {where} (run the notebook that makes it)")


class Inputs:
    """Reads result files from one folder, refusing missing or untrusted ones.

    Parameters
    ----------
    folder : path-like or sequence of path-likes
        Where the result files are (``data/results`` for the reference run); with several
        folders a file is taken from the first that holds it.
    check : bool
        Require the provenance record of :mod:`wmrcore.store`.
    """

    def __init__(self, folder: Any, check: bool = True) -> None:
        self.out = folder if hasattr(folder, "resolve_input") else None
        self.sources: dict[str, str] = {}
        if self.out is not None:
            folder = [self.out.data]
        elif isinstance(folder, (str, os.PathLike)):
            folder = [folder]
        self.folders = [Path(f) for f in folder]
        if not self.folders:
            raise ValueError("Inputs needs at least one results folder")
        self.folder = self.folders[0]
        self.check = check
        self.used: list[str] = []

    def path(self, name: str) -> Path:
        """Where ``name`` is read from: with a :class:`wmrcore.paths.Outputs`, the run's
        own result if it made one, else the reference — the committed full-size run's
        copy where one exists (``data/results/full/<study>/data/NAME``: a verdict is
        judged on the largest committed evidence, e.g. 100 repeated MCEs rather than the
        default 10), else ``data/results/NAME`` (recorded in :attr:`sources`); with
        folders, the first that holds it (else the path in the first folder)."""
        if self.out is not None:
            p, rec = self.out.resolve_input(name, full_size=True)
            self.sources[name] = rec.source if rec.path is None else f"{rec.path} ({rec.source})"
            return p
        for f in self.folders:
            if (f / name).exists():
                return f / name
        return self.folder / name

    def described(self) -> list[str]:
        """The files read, each with where it came from where that is known."""
        return [self.sources.get(n, n) for n in self.used]

    def require(self, name: str) -> Path:
        p = self.path(name)
        if not p.exists():
            raise MissingInput([name], f"{p} does not exist")
        if name not in self.used:
            self.used.append(name)
        return p

    def json(self, name: str) -> Any:
        return store.read_result_json(self.require(name), check=self.check)

    def table(self, name: str) -> tuple[list[str], list[list[str]]]:
        return store.read_table(self.require(name), check=self.check)

    def column(self, name: str, column: str = "cost") -> list[float]:
        header, rows = self.table(name)
        if column not in header:
            raise ValueError(f"{self.path(name)} has no column {column!r} (columns: "
                             f"{', '.join(header)})")
        j = header.index(column)
        return [float(r[j]) for r in rows]

    def first_existing(self, names: Sequence[str]) -> str:
        for n in names:
            if self.path(n).exists():
                return n
        raise MissingInput(names, "in " + ", ".join(str(f) for f in self.folders))

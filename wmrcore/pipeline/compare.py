"""Number-by-number comparison of two result files (the engine of
:mod:`wmrcore.pipeline.check`).

Two modes.  **Bit for bit** (``exact=True``): where the reference and the run were both
computed at the numeric pin (:mod:`wmrcore.numerics`: numpy's AVX2 loops and OpenBLAS's
Haswell kernel, the same loops on every x86-64 CPU with AVX2 or better), every number,
every word and every MCE trial's cost must be identical — no tolerance.  **With
tolerances** (a side computed with other loops: a CPU the pin cannot cover, such as
aarch64, or a run that opted out with ``WMR_NATIVE_SIMD``): a :class:`FileReport` counts
the numbers compared, those identical, those within :data:`RTOL` (or :data:`ATOL` near
zero), those *chaotic* — the costs of MCE trials flagged by :mod:`wmrcore.mce.chaos`,
compared only by their count and distribution, and the numbers of a file *derived from
chaotic trials* (:func:`derived_from_chaos`: found from what the file was computed from,
its provenance) beyond :data:`RTOL` but within :data:`DERIVED_BOUND` — and the worst
relative difference; every word must be identical.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import store

__all__ = ["RTOL", "ATOL", "DERIVED_BOUND", "DERIVED_FRACTION", "MCE_SIZE_KEYS", "KS_ALPHA",
           "CHAOTIC_COUNT_SLACK", "NUMBER", "FileReport", "compare_files", "compare_text",
           "read_csv", "derived_from_chaos", "bound_of"]

#: Relative tolerance (tolerance mode) of every number that is neither compared by nbval
#: nor chaotic.
RTOL = 1e-9
#: Absolute tolerance for numbers near zero (a difference of rounding noise around 0).
ATOL = 1e-12
#: Tolerance mode: a number of a file derived from chaotic trials may move by up to this
#: much (relative) — a chaotic trial's cost is a property of the loops as much as of the
#: gains (:mod:`wmrcore.mce.chaos`) ...
DERIVED_BOUND = 1.0
#: ... in at most this fraction of the file's numbers; its words must not move.
DERIVED_FRACTION = 0.1
#: Provenance parameters that say a result ran Monte Carlo trials of its own.
MCE_SIZE_KEYS = ("n_trials", "mce_trials")
#: Significance level of the distribution test of chaotic costs.
KS_ALPHA = 1e-3
#: Allowed change of the number of chaotic trials per controller: ``max(a, b·n)``.
CHAOTIC_COUNT_SLACK = (5, 0.5)
#: A number in a text: not the digit of a name such as ``C3`` or ``x0.5``.
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?!\w)")


def bound_of(name: str, derived: Mapping[str, str], flagged: Mapping[str, int]
             ) -> float | None:
    """Tolerance mode: how far a number of ``name`` may move.  A table that holds flagged
    trials keeps its other trials within the chaos test's own threshold
    (:data:`wmrcore.mce.chaos.THRESHOLD`: a trial a 1e-12 m nudge moved by less is not
    chaotic); a file computed from chaotic trials within :data:`DERIVED_BOUND`; any other
    file within :data:`RTOL` (None)."""
    if flagged.get(name):
        from ..mce.chaos import THRESHOLD

        return THRESHOLD
    return DERIVED_BOUND if name in derived else None


def derived_from_chaos(records: Mapping[str, Mapping[str, Any]],
                       flagged: Mapping[str, int]) -> dict[str, str]:
    """The result files derived from chaotic trials, with the reason, found from what each
    was computed from.

    A file is derived from chaotic trials when it holds MCE trials flagged chaotic
    (``flagged``: file name → number of flagged trials), when its provenance parameters
    show that it ran Monte Carlo trials of its own (a key of :data:`MCE_SIZE_KEYS`: trials
    on a plant with rate limits may sit in a limit cycle), or when one of its provenance
    ``inputs`` is derived (followed to a fixed point).  No list of files is kept: a new
    result is flagged by its own record.

    Parameters
    ----------
    records : mapping
        File name → its provenance record (``parameters``, ``inputs``).
    flagged : mapping
        MCE table name → its number of chaotic trials.

    Returns
    -------
    dict
        File name → reason (a phrase).
    """
    out = {n: f"holds {k} chaotic MCE trials" for n, k in flagged.items() if k}
    for name, rec in records.items():
        params = rec.get("parameters") or {}
        if name not in out and any(k in params for k in MCE_SIZE_KEYS):
            out[name] = "computed from Monte Carlo trials of its own"
    changed = True
    while changed:
        changed = False
        for name, rec in records.items():
            if name in out:
                continue
            src = next((i.get("name") for i in rec.get("inputs") or []
                        if i.get("name") in out), None)
            if src:
                out[name] = f"computed from {src}"
                changed = True
    return out


@dataclass
class FileReport:
    """The comparison of one file (or one notebook's nbval cells)."""

    name: str
    compared: int = 0
    identical: int = 0
    within: int = 0
    chaotic: int = 0
    worst: float = 0.0
    problems: list[str] = field(default_factory=list)
    #: compared bit for bit (both sides at the numeric pin)
    exact: bool = False

    @property
    def ok(self) -> bool:
        return not self.problems

    def number(self, where: str, a: float, b: float, *, exact: bool = False,
               bound: float | None = None) -> None:
        """Compare one number of the reference (``a``) with the run's (``b``)."""
        self.compared += 1
        if a == b or (math.isnan(a) and math.isnan(b)):
            self.identical += 1
            return
        rel = abs(a - b) / max(abs(a), abs(b)) if math.isfinite(a - b) else math.inf
        self.worst = max(self.worst, rel)
        if not exact and (rel <= RTOL or abs(a - b) <= ATOL):
            self.within += 1
        elif not exact and bound is not None and rel <= bound:
            self.chaotic += 1
        else:
            self.problem(f"{where}: {a!r} in the reference, {b!r} in the run (relative "
                         f"difference {rel:.1e}, accepted "
                         f"{0 if exact else (bound or RTOL):.0e})")

    def problem(self, text: str) -> None:
        self.problems.append(f"{self.name}: {text}")


# ------------------------------------------------------------------ values

def _as_number(text: str) -> float | None:
    try:
        return float(text) if NUMBER.fullmatch(text.strip()) or text in ("nan", "inf",
                                                                          "-inf") else None
    except ValueError:
        return None


def compare_text(rep: FileReport, where: str, a: str, b: str, bound: float | None = None,
                 *, exact: bool = False) -> None:
    """Strings: the words identical; numbers in them within one unit of the last digit
    (``exact``: the strings identical)."""
    if a == b:
        rep.compared += len(NUMBER.findall(a))
        rep.identical += len(NUMBER.findall(a))
        return
    if exact and NUMBER.split(a) == NUMBER.split(b):
        rep.problem(f"{where}: the numbers differ: {a[:120]!r} in the reference, "
                    f"{b[:120]!r} in the run")
        return
    wa, wb = NUMBER.split(a), NUMBER.split(b)
    na, nb = NUMBER.findall(a), NUMBER.findall(b)
    if wa != wb or len(na) != len(nb):
        rep.problem(f"{where}: the words differ: {a[:120]!r} in the reference, "
                    f"{b[:120]!r} in the run")
        return
    for x, y in zip(na, nb, strict=True):
        if x == y:
            rep.compared += 1
            rep.identical += 1
            continue
        fx, fy = float(x), float(y)
        if fx == fy:                                   # "0.00" and "0": one value
            rep.compared += 1
            rep.identical += 1
            continue
        if len(x.lstrip("-+").replace(".", "").split("e")[0].lstrip("0")) >= 12:
            rep.number(where, fx, fy, bound=bound)     # written in full (repr)
            continue
        mantissa = x.split("e")[0].split("E")[0]
        unit = 10.0 ** -(len(mantissa.split(".")[1]) if "." in mantissa else 0)
        if "e" in x.lower():
            unit *= 10.0 ** int(x.lower().split("e")[1])
        rel = abs(fx - fy) / max(abs(fx), abs(fy))
        rep.worst = max(rep.worst, rel)
        rep.compared += 1
        if abs(fx - fy) <= unit * (1 + 1e-9):
            rep.within += 1                            # a printed rounding flipped
        elif bound is not None and rel <= bound:
            rep.chaotic += 1                           # printed from chaotic numbers
        else:
            rep.problem(f"{where}: printed {x} in the reference, {y} in the run")


def _walk(rep: FileReport, where: str, a: Any, b: Any, bound: float | None,
          exact: bool = False) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            rep.problem(f"{where}: keys differ ({sorted(set(a) ^ set(b))[:5]})")
            return
        for k in sorted(a):
            _walk(rep, f"{where}.{k}", a[k], b[k], bound, exact)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            rep.problem(f"{where}: {len(a)} entries in the reference, {len(b)} in the run")
            return
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _walk(rep, f"{where}[{i}]", x, y, bound, exact)
    elif isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        if a != b:
            rep.problem(f"{where}: {a!r} in the reference, {b!r} in the run")
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        rep.number(where, float(a), float(b), bound=bound, exact=exact)
    elif isinstance(a, str) and isinstance(b, str):
        compare_text(rep, where, a, b, bound, exact=exact)
    else:
        rep.problem(f"{where}: {type(a).__name__} in the reference, {type(b).__name__} "
                    "in the run")


def read_csv(path: Path) -> list[list[str]]:
    with path.open(newline="", encoding="utf-8") as fh:
        return list(csv.reader(fh))


def _chaos_file(name: str) -> str | None:
    m = re.fullmatch(r"mce_(.+)\.csv", name)
    return None if m is None or name.endswith("_chaos.csv") else f"mce_{m.group(1)}_chaos.csv"


def _flags(*paths_: Path) -> set[tuple[str, str]]:
    out: set[tuple[str, str]] = set()
    for p in paths_:
        if p.is_file():
            out |= {(r[0], r[1]) for r in read_csv(p)[1:] if r[2] == "1"}
    return out


def _chaotic_costs(rep: FileReport, ref: dict[str, list[float]],
                   run: dict[str, list[float]]) -> None:
    """Chaotic costs per controller: their count and distribution."""
    from scipy.stats import ks_2samp

    for c in sorted(set(ref) | set(run)):
        a, b = ref.get(c, []), run.get(c, [])
        rep.compared += len(a)
        rep.chaotic += len(a)
        if len(a) >= 5 and len(b) >= 5:
            p = float(ks_2samp(a, b).pvalue)
            if p < KS_ALPHA:
                rep.problem(f"{c}: the costs of the chaotic trials are distributed "
                            f"differently (Kolmogorov-Smirnov p = {p:.1e})")


def compare_files(ref: Path, run: Path, name: str | None = None, *, exact: bool = False,
                  bound: float | None = None) -> FileReport:
    """Compare one result file of the reference with the run's (CSV or JSON).

    Parameters
    ----------
    ref, run : pathlib.Path
    name : str, optional
        The file's name in the report (default ``ref.name``).
    exact : bool
        Bit for bit: every number, word and trial identical (both sides computed at the
        numeric pin).
    bound : float, optional
        Tolerance mode, a file derived from chaotic trials (:func:`derived_from_chaos`,
        :func:`bound_of`): its numbers may move by ``bound`` (relative) in at most
        :data:`DERIVED_FRACTION` of them.

    Notes
    -----
    In tolerance mode, for an MCE table ``mce_<name>.csv`` the trials flagged in
    ``mce_<name>_chaos.csv`` (beside either file) have their cost compared only
    statistically; for a flags file the number of chaotic trials per controller may move
    by :data:`CHAOTIC_COUNT_SLACK`.
    """
    name = name or ref.name
    rep = FileReport(name, exact=exact)
    bound = None if exact else bound
    if ref.suffix == ".json":
        _walk(rep, name, store.read_json(ref), store.read_json(run), bound, exact)
        _cap(rep, DERIVED_FRACTION if bound else 0.0)
        return rep
    a, b = read_csv(ref), read_csv(run)
    if not a or not b or a[0] != b[0] or len(a) != len(b):
        rep.problem(f"header or row count differ ({len(a)} vs {len(b)} rows)")
        return rep
    header = a[0]
    flags_name = _chaos_file(name)
    chaotic = (_flags(ref.with_name(flags_name), run.with_name(flags_name))
               if flags_name and "cost" in header and not exact else set())
    if name.endswith("_chaos.csv") and not exact:
        _compare_flags(rep, a, b)
        return rep
    icost = header.index("cost") if chaotic else -1
    ref_chaos: dict[str, list[float]] = {}
    run_chaos: dict[str, list[float]] = {}
    for i, (ra, rb) in enumerate(zip(a[1:], b[1:], strict=True), start=2):
        if len(ra) != len(rb):
            rep.problem(f"row {i}: {len(ra)} cells in the reference, {len(rb)} in the run")
            continue
        is_chaotic = (ra[0], ra[1]) in chaotic
        for j, (x, y) in enumerate(zip(ra, rb, strict=True)):
            where = f"row {i}, column {header[j]}"
            if is_chaotic and j == icost:
                ref_chaos.setdefault(ra[0], []).append(float(x))
                run_chaos.setdefault(ra[0], []).append(float(y))
                continue
            fx, fy = _as_number(x), _as_number(y)
            if fx is not None and fy is not None:
                rep.number(where, fx, fy, bound=bound, exact=exact)
            else:
                compare_text(rep, where, x, y, bound, exact=exact)
    _cap(rep, DERIVED_FRACTION if bound else 0.0)
    if chaotic:
        _chaotic_costs(rep, ref_chaos, run_chaos)
    return rep


def _cap(rep: FileReport, fraction: float) -> None:
    """More numbers beyond RTOL (within the file's bound) than ``fraction``: refused."""
    if rep.chaotic > fraction * max(rep.compared, 1):
        rep.problem(f"{rep.chaotic} of {rep.compared} numbers moved beyond {RTOL:g} (at most "
                    f"{fraction:.1%} may, within the file's bound)")


def _compare_flags(rep: FileReport, a: list[list[str]], b: list[list[str]]) -> None:
    count_a: dict[str, int] = {}
    count_b: dict[str, int] = {}
    for ra, rb in zip(a[1:], b[1:], strict=True):
        if ra[:2] != rb[:2]:
            rep.problem(f"trials differ: {ra[:2]} vs {rb[:2]}")
            return
        rep.compared += 1
        if ra[2] == rb[2]:
            rep.identical += 1
        else:
            rep.chaotic += 1
        count_a[ra[0]] = count_a.get(ra[0], 0) + (ra[2] == "1")
        count_b[rb[0]] = count_b.get(rb[0], 0) + (rb[2] == "1")
    slack_n, slack_f = CHAOTIC_COUNT_SLACK
    for c, n in count_a.items():
        if abs(count_b.get(c, 0) - n) > max(slack_n, slack_f * n):
            rep.problem(f"{c}: {n} chaotic trials in the reference, {count_b.get(c, 0)} in "
                        "the run")

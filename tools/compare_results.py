"""Compare two folders of result files: byte-identical results, provenance alike.

Usage::

    python tools/compare_results.py BASE AFTER [--ignore-key KEY ...]
    python tools/compare_results.py BASE AFTER --numbers [--notebooks NB_BASE NB_AFTER]

Every file of either folder is compared by name.  A result file must be byte-identical;
a ``*.provenance.json`` record must be identical once the keys that name *when* and *from
which commit* it was written are dropped (``date``, ``git_revision`` by default; more
with ``--ignore-key``).  Prints one row per file and exits 1 on any difference (a file
missing on one side counts as a difference), 0 otherwise.

``--numbers`` adds, for every result file (CSV or JSON) that differs, a table of the
numbers that moved — one row per (file, quantity): how many values changed and the
worst relative difference — and lists every changed text value, marking those under a
``verdict``, ``outcome`` or ``relation`` key (a verdict that moved).  ``--notebooks``
compares the printed summaries (the ``# NBVAL_CHECK_OUTPUT`` cells) of two folders of
executed notebooks line by line.  Exit 1 then only when a verdict, a text value, a printed line
or the structure of a file moved (numbers in the last bits are the expected change of a
commit that changes how a quantity is summed).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

PROVENANCE = ".provenance.json"
VOLATILE = ("date", "git_revision")


def _strip(obj: Any, keys: Sequence[str]) -> Any:
    """``obj`` with the top-level ``keys`` dropped (a provenance record is one mapping)."""
    if isinstance(obj, dict):
        return {k: v for k, v in obj.items() if k not in keys}
    return obj


def _differing_keys(a: Any, b: Any) -> list[str]:
    if not (isinstance(a, dict) and isinstance(b, dict)):
        return ["(whole record)"]
    return sorted(k for k in set(a) | set(b) if a.get(k, object()) != b.get(k, object()))


def compare_file(base: Path, after: Path, ignore: Sequence[str] = VOLATILE) -> str:
    """``"identical"`` or a short reason why ``after`` differs from ``base``."""
    if not base.exists():
        return "only in after"
    if not after.exists():
        return "only in base"
    if base.name.endswith(PROVENANCE):
        a = _strip(json.loads(base.read_text(encoding="utf-8")), ignore)
        b = _strip(json.loads(after.read_text(encoding="utf-8")), ignore)
        return "identical" if a == b else "differs in " + ", ".join(_differing_keys(a, b))
    x, y = base.read_bytes(), after.read_bytes()
    if x == y:
        return "identical"
    return f"bytes differ ({len(x)} vs {len(y)} bytes)"


def compare(base: Path, after: Path, ignore: Sequence[str] = VOLATILE
            ) -> list[tuple[str, str]]:
    """``(name, outcome)`` for every file name found in either folder, sorted."""
    for folder in (base, after):
        if not folder.is_dir():
            raise ValueError(f"{folder} is not a folder")
    names = sorted({p.name for p in base.iterdir() if p.is_file()}
                   | {p.name for p in after.iterdir() if p.is_file()})
    return [(n, compare_file(base / n, after / n, ignore)) for n in names]


VERDICT_KEYS = ("verdict", "outcome", "relation")


def _leaves(obj: Any, path: str = "") -> list[tuple[str, Any]]:
    """``(path, leaf)`` of a JSON value, list indices written ``[i]``."""
    if isinstance(obj, dict):
        return [x for k in sorted(obj) for x in _leaves(obj[k], f"{path}.{k}" if path else k)]
    if isinstance(obj, list):
        return [x for i, v in enumerate(obj) for x in _leaves(v, f"{path}[{i}]")]
    return [(path, obj)]


def _number(v: Any) -> float | None:
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return None
    return None


def _csv_leaves(path: Path) -> list[tuple[str, Any]]:
    """``(quantity, cell)`` of a CSV: the column name, or the row's ``quantity`` cell
    in a long table."""
    import csv

    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return []
    header, out = rows[0], []
    jq = header.index("quantity") if "quantity" in header else None
    for i, r in enumerate(rows[1:]):
        for name, v in zip(header, r, strict=False):
            label = r[jq] if jq is not None and name == "value" else name
            out.append((f"{label}\0{i}", v))
    return out


def _quantity(path: str) -> str:
    """A leaf's quantity: its last key (a CSV's column or long-table quantity), without
    list indices and row numbers."""
    import re

    return re.sub(r"\[\d+\]", "", path.split("\0")[0]).split(".")[-1]


def number_changes(base: Path, after: Path) -> tuple[list[tuple[str, str, int, float]],
                                                       list[str]]:
    """Rows ``(file, quantity, values changed, worst relative difference)`` and the text
    changes (``"file: path: 'a' -> 'b'"``, verdict keys marked ``VERDICT``)."""
    if base.suffix == ".csv":
        a, b = _csv_leaves(base), _csv_leaves(after)
    elif base.suffix == ".json":
        a = _leaves(json.loads(base.read_text(encoding="utf-8")))
        b = _leaves(json.loads(after.read_text(encoding="utf-8")))
    else:
        return [], [f"{base.name}: not a CSV or JSON file"]
    if [p for p, _ in a] != [p for p, _ in b]:
        return [], [f"{base.name}: structure differs ({len(a)} vs {len(b)} values)"]
    worst: dict[str, tuple[int, float]] = {}
    texts = []
    for (p, x), (_, y) in zip(a, b, strict=True):
        if x == y:
            continue
        fx, fy = _number(x), _number(y)
        if fx is not None and fy is not None:
            q = _quantity(p)
            den = max(abs(fx), abs(fy))
            rel = abs(fx - fy) / den if den else 0.0
            n, w = worst.get(q, (0, 0.0))
            worst[q] = (n + 1, max(w, rel))
        else:
            last = p.split(".")[-1].split("[")[0]
            mark = "VERDICT " if last in VERDICT_KEYS else ""
            texts.append(f"{mark}{base.name}: {p}: {x!r} -> {y!r}")
    return [(base.name, q, n, w) for q, (n, w) in sorted(worst.items())], texts


def nbval_outputs(folder: Path) -> dict[str, list[str]]:
    """``{notebook: printed lines}`` of the ``# NBVAL_CHECK_OUTPUT`` cells of a folder."""
    out = {}
    for nb in sorted(folder.glob("*.ipynb")):
        cells = json.loads(nb.read_text(encoding="utf-8"))["cells"]
        lines: list[str] = []
        for c in cells:
            src = "".join(c.get("source", ""))
            if c.get("cell_type") == "code" and src.lstrip().startswith("# NBVAL_CHECK_OUTPUT"):
                for o in c.get("outputs", []):
                    text = o.get("text") or o.get("data", {}).get("text/plain", "")
                    lines += "".join(text).splitlines()
        out[nb.stem] = lines
    return out


def _print_numbers(base: Path, after: Path, rows: Sequence[tuple[str, str]]) -> int:
    table, texts = [], []
    for name, outcome in rows:
        if outcome == "identical" or name.endswith(PROVENANCE) or outcome.startswith("only"):
            continue
        t, x = number_changes(base / name, after / name)
        table += t
        texts += x
    print("\nnumbers that moved (file, quantity, values changed, worst relative difference)")
    width = max((len(f"{f} {q}") for f, q, _, _ in table), default=10)
    for f, q, n, w in table:
        print(f"  {f + ' ' + q:<{width}}  {n:6d}  {w:.2e}")
    if not table:
        print("  none")
    print(f"\ntext values that moved: {len(texts)}"
          f" ({sum(t.startswith('VERDICT') for t in texts)} verdicts)")
    for t in texts:
        print("  " + t)
    return 1 if texts else 0


def _print_notebooks(base: Path, after: Path) -> int:
    a, b = nbval_outputs(base), nbval_outputs(after)
    bad = 0
    print("\nprinted summaries (# NBVAL_CHECK_OUTPUT cells)")
    for nb in sorted(set(a) | set(b)):
        if a.get(nb) == b.get(nb):
            print(f"  {nb}: identical ({len(a[nb])} lines)")
            continue
        bad += 1
        la, lb = a.get(nb, []), b.get(nb, [])
        diff = [(i, x, y) for i, (x, y) in enumerate(zip(la, lb, strict=False)) if x != y]
        print(f"  {nb}: DIFFERS ({len(diff)} lines; {len(la)} vs {len(lb)} lines)")
        for i, x, y in diff[:5]:
            print(f"    line {i + 1}: {x!r} -> {y!r}")
    return 1 if bad else 0


def main(argv: Sequence[str] | None = None) -> int:
    """Print the per-file table; 1 on any difference, 2 on bad input, else 0."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog="example: python tools/compare_results.py "
                                       "/tmp/base/data/results /tmp/after/data")
    p.add_argument("base", type=Path)
    p.add_argument("after", type=Path)
    p.add_argument("--ignore-key", action="append", default=[],
                   help="a further provenance key to ignore (repeatable)")
    p.add_argument("--numbers", action="store_true",
                   help="tabulate the numbers and texts that moved in differing files")
    p.add_argument("--notebooks", nargs=2, type=Path, metavar=("NB_BASE", "NB_AFTER"),
                   help="also compare the printed summaries of two executed-notebook folders")
    a = p.parse_args(argv)
    try:
        rows = compare(a.base, a.after, (*VOLATILE, *a.ignore_key))
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    width = max((len(n) for n, _ in rows), default=4)
    print(f"{'file':<{width}}  outcome")
    for n, outcome in rows:
        print(f"{n:<{width}}  {outcome}")
    bad = sum(o != "identical" for _, o in rows)
    print(f"\n{len(rows) - bad} of {len(rows)} files identical"
          + (f"; {bad} differ" if bad else ""))
    if not (a.numbers or a.notebooks):
        return 1 if bad else 0
    status = 1 if any(o.startswith("only") for _, o in rows) else 0
    if a.numbers:
        status |= _print_numbers(a.base, a.after, rows)
    if a.notebooks:
        status |= _print_notebooks(*a.notebooks)
    return status


if __name__ == "__main__":
    raise SystemExit(main())

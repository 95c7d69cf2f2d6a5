"""``verdict_diff.md``: what a rerun changed against the reference results.

Two parts, both read strictly from result files:

* **Verdicts** — ``claims.json`` of the run (written when the claims notebook ran
  downstream of the parameters) against the reference ``data/results/claims.json``: a
  JSON list of verdict records ``{id, short, verdict, ours, reason, values, inputs}``
  written by the verdict engine (:mod:`wmrcore.claims`), compared by ``id``; every
  verdict word is read back as a :class:`wmrcore.outcome.Outcome`.
* **Paired cost differences** — the experiments' long-format cost tables
  ``experiment_costs_<experiment>.csv`` (columns exactly ``experiment, case, gainset,
  controller, seed, quantity, value``; read strictly by
  :func:`wmrcore.experiments.costs.read_cost_tables`: a missing or extra column is a
  ``ValueError`` naming the file and the column).  A *pair* is two rows with the same
  experiment, case, gain set, seed and quantity and different controllers; the
  difference ``value(controller) − value(base)`` is taken seed by seed (common random
  numbers: every controller meets the same noise), then summarised over the ensemble
  members ``"0"`` … ``"n-1"`` (mean, and the fraction of members in which the base
  controller is lower) and shown for the ``"noise_free"`` run.
"""

from __future__ import annotations

import json
import math
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .. import paths
from ..outcome import Outcome
from ..reporting import markdown_table

__all__ = ["COST_TABLES", "QUANTITIES_SHOWN", "PairedDifference", "read_verdicts",
           "paired_differences", "verdict_changes", "verdict_diff_markdown",
           "write_verdict_diff"]

NOISE_FREE = "noise_free"
CLAIMS = "claims.json"
#: The experiments' cost tables (``wmrcore.experiments.costs.cost_file``).
COST_TABLES = ("experiment_costs_sinusoid.csv", "experiment_costs_curvature.csv")
#: Quantities of the paired table (the costs of eq. 23; the table holds more).
QUANTITIES_SHOWN = ("cost_true", "cost_believed")


def _cost_rows(data: Path, check: bool = True) -> list[Any] | None:
    """The rows of the cost tables present in ``data`` (None when there is none)."""
    files = [data / n for n in COST_TABLES if (data / n).is_file()]
    if not files:
        return None
    from ..experiments.costs import read_cost_tables

    return list(read_cost_tables(files, check=check).rows)


def read_verdicts(path: str | Path) -> dict[str, dict[str, Any]]:
    """``{id: verdict record}`` of a ``claims.json`` (a JSON list of records).

    Raises
    ------
    ValueError
        If the file is not a list of mappings each with ``id`` and ``verdict``, an id
        repeats, or a verdict is not a word of the engine's vocabulary
        (:class:`wmrcore.outcome.Outcome`).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: malformed JSON ({exc})") from None
    if not isinstance(data, list):
        raise ValueError(f"{path}: expected a JSON list of verdicts, got "
                         f"{type(data).__name__}")
    out: dict[str, dict[str, Any]] = {}
    for i, v in enumerate(data):
        if not isinstance(v, Mapping) or "id" not in v or "verdict" not in v:
            raise ValueError(f"{path}: entry {i} is not a verdict record with 'id' and "
                             "'verdict'")
        if v["id"] in out:
            raise ValueError(f"{path}: verdict id {v['id']!r} appears twice")
        try:
            word = Outcome(v["verdict"])
        except ValueError:
            raise ValueError(f"{path}: verdict {v['verdict']!r} of {v['id']!r} is not one of "
                             f"{', '.join(map(str, Outcome))}") from None
        out[str(v["id"])] = {**v, "verdict": word}
    return out


@dataclass(frozen=True)
class PairedDifference:
    """``controller − base`` of one experiment, case, gain set and quantity."""

    experiment: str
    case: str
    gainset: str
    quantity: str
    controller: str
    base: str
    mean: float | None          # over the ensemble seeds; None without any
    base_lower: float | None    # fraction of ensemble seeds with base < controller
    n_seeds: int
    noise_free: float | None


def paired_differences(rows: Sequence[Any], base: str = "C3",
                       quantities: Sequence[str] | None = QUANTITIES_SHOWN
                       ) -> list[PairedDifference]:
    """Seed-by-seed differences ``value(controller) − value(base)``, summarised.

    Parameters
    ----------
    rows : sequence of CostRow
        Rows of the cost tables (:class:`wmrcore.experiments.costs.CostRow`: fields
        experiment, case, gainset, controller, seed, quantity, value).
    base : str
        The controller every other one is paired with (the paper's claims are about C3).
    quantities : sequence of str or None
        Quantities to pair (None: all).

    Returns
    -------
    list of PairedDifference
        Sorted by experiment, case, gain set, quantity, controller; only pairs present
        for the same seed in both controllers enter.
    """
    cell: dict[tuple[str, str, str, str], dict[str, dict[str, float]]] = defaultdict(dict)
    for r in rows:
        if quantities is not None and r.quantity not in quantities:
            continue
        cell[(r.experiment, r.case, r.gainset, r.quantity)].setdefault(
            r.controller, {})[r.seed] = r.value
    out = []
    for key in sorted(cell):
        ctrls = cell[key]
        if base not in ctrls:
            continue
        b = ctrls[base]
        for c in sorted(ctrls):
            if c == base:
                continue
            common = sorted((s for s in ctrls[c] if s in b and s.isdigit()), key=int)
            diffs = [ctrls[c][s] - b[s] for s in common]
            nf = (ctrls[c][NOISE_FREE] - b[NOISE_FREE]
                  if NOISE_FREE in ctrls[c] and NOISE_FREE in b else None)
            out.append(PairedDifference(
                *key, controller=c, base=base,
                mean=math.fsum(diffs) / len(diffs) if diffs else None,
                base_lower=sum(d > 0 for d in diffs) / len(diffs) if diffs else None,
                n_seeds=len(diffs), noise_free=nf))
    return out


def verdict_changes(reference: Mapping[str, Mapping[str, Any]],
                    run: Mapping[str, Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The verdicts whose ``verdict`` differs, and ids only one side has.

    Returns
    -------
    list of dict
        ``{id, short, reference, run, ours_reference, ours_run}`` sorted by id; a side
        without the id shows ``"—"``.
    """
    out = []
    for i in sorted(set(reference) | set(run)):
        a, b = reference.get(i), run.get(i)
        if a is not None and b is not None and a["verdict"] == b["verdict"]:
            continue
        out.append({"id": i, "short": (b or a).get("short", ""),
                    "reference": a["verdict"] if a else "—",
                    "run": b["verdict"] if b else "—",
                    "ours_reference": a.get("ours", "") if a else "",
                    "ours_run": b.get("ours", "") if b else ""})
    return out


def _fmt(x: float | None, spec: str = "+.4f") -> str:
    return "—" if x is None else format(x, spec)


def _inputs_of_run(data: Path) -> list[list[str]]:
    """``[input, source, path, written files]`` from the provenance records in a run's
    data folder: one row per distinct resolution, with the files whose record names it."""
    readers: dict[tuple[str, str, str], set[str]] = defaultdict(set)
    for prov in sorted(data.glob("*.provenance.json")):
        try:
            rec = json.loads(prov.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError):
            continue
        for i in rec.get("inputs", []) or []:
            key = (str(i.get("name")), str(i.get("source")), str(i.get("path") or ""))
            readers[key].add(str(rec.get("file", prov.name.removesuffix(".provenance.json"))))
    return [[f"`{n}`", src, f"`{path}`" if path else "—",
             ", ".join(f"`{f}`" for f in sorted(files))]
            for (n, src, path), files in sorted(readers.items())]


def verdict_diff_markdown(run_data: Path, reference_data: Path = paths.RESULTS, *,
                          title: str = "Verdict diff", executed: Sequence[str] = (),
                          params: Mapping[str, Any] | None = None, base: str = "C3",
                          heading_level: int = 1, check: bool = True,
                          failed: Mapping[str, str] | None = None) -> str:
    """The text of ``verdict_diff.md`` for a run folder's ``data/``.

    Parameters
    ----------
    run_data : pathlib.Path
        The run's data folder.
    reference_data : pathlib.Path
        The reference results.
    title : str
        Heading of the page.
    executed : sequence of str
        Notebooks of the rerun (listed).
    params : mapping, optional
        The rerun's parameters (listed).
    base : str
        Controller of the paired differences.
    heading_level : int
        ``1``: ``# title``; ``2`` for a section inside a page.
    check : bool
        Refuse cost tables without a matching provenance record.
    failed : mapping, optional
        ``{notebook: reason}`` of the notebooks that failed or did not run (listed first).

    Raises
    ------
    ValueError
        From :func:`read_verdicts` or the cost-table reader on a malformed file.
    """
    h = "#" * heading_level
    lines = [f"{h} {title}", ""]
    if params is not None:
        shown = ", ".join(f"`{k}: {json.dumps(v)}`" for k, v in sorted(params.items()))
        lines += [f"Parameters: {shown or 'none'}.", ""]
    if executed:
        lines += ["Notebooks of this rerun: " + ", ".join(f"`{n}`" for n in executed) + ".",
                  ""]
    if failed:
        lines += [f"{h}# Notebooks that failed", "",
                  "Their results are missing from this rerun; what reads them fell back on "
                  "the reference (below):", "",
                  _table([[f"`{n}`", r] for n, r in failed.items()], ["notebook", "reason"]),
                  ""]
    lines += [f"{h}# Verdicts that changed", "", *_verdict_section(run_data, reference_data)]
    lines += [f"{h}# Paired cost differences (controller − {base})", "",
              *_cost_section(run_data, reference_data, base, check)]
    lines += [f"{h}# Where the inputs came from", ""]
    rows = _inputs_of_run(run_data)
    if rows:
        lines += ["From the provenance records of the files this rerun wrote (`run`: the "
                  "rerun's own file; `reference`: the committed result):", "",
                  _table(rows, ["input", "source", "path", "recorded by"]), ""]
    else:
        lines += ["No file this rerun wrote read another notebook's result.", ""]
    return "\n".join(lines).rstrip() + "\n"


def _table(rows: Sequence[Sequence[Any]], header: Sequence[str]) -> str:
    return markdown_table(header, rows).rstrip("\n")


def _verdict_section(run_data: Path, reference_data: Path) -> list[str]:
    """The verdicts of the run's ``claims.json`` that differ from the reference's."""
    run_claims, ref_claims = run_data / CLAIMS, reference_data / CLAIMS
    if not run_claims.is_file():
        return ["The claims notebook did not run in this rerun (it is downstream only of "
                "parameters it or its inputs' producers declare), so no verdict is "
                "compared.", ""]
    if not ref_claims.is_file():
        return [f"The reference has no `{CLAIMS}`; nothing to compare against.", ""]
    ref, new = read_verdicts(ref_claims), read_verdicts(run_claims)
    changes = verdict_changes(ref, new)
    if not changes:
        return [f"None: all {len(new)} verdicts are the reference's.", ""]
    table = [[f"`{c['id']}`", c["short"], c["reference"], c["run"],
              c["ours_reference"], c["ours_run"]] for c in changes]
    return [f"{len(changes)} of {len(set(ref) | set(new))} verdicts differ from "
            "the reference:", "",
            _table(table, ["claim", "what", "reference", "this run", "ours (reference)",
                           "ours (this run)"]), ""]


def _flipped(d: PairedDifference, r: PairedDifference | None) -> bool:
    """The sign of the ensemble mean (else of the noise-free difference) changed."""
    return r is not None and (
        (d.mean is not None and r.mean is not None and (d.mean > 0) != (r.mean > 0))
        or ((d.mean is None or r.mean is None) and d.noise_free is not None
            and r.noise_free is not None and (d.noise_free > 0) != (r.noise_free > 0)))


def _cost_section(run_data: Path, reference_data: Path, base: str, check: bool
                  ) -> list[str]:
    """The paired differences of the run's cost tables beside the reference's."""
    run_rows = _cost_rows(run_data, check)
    ref_rows = _cost_rows(reference_data, check)
    if run_rows is None:
        return ["This rerun wrote no experiment cost table (no experiment ran).", ""]
    out = []
    new_d = {_key(d): d for d in paired_differences(run_rows, base)}
    ref_d = {_key(d): d for d in paired_differences(ref_rows or [], base)}
    if not ref_d:
        out += ["(The reference has no experiment cost table: the run's values only.)", ""]
    table = []
    for k in sorted(new_d):
        d, r = new_d[k], ref_d.get(k)
        table.append([d.experiment, d.case, d.gainset, d.quantity, d.controller,
                      _fmt(r.mean if r else None), _fmt(d.mean),
                      _fmt(d.base_lower, ".2f"), _fmt(r.noise_free if r else None),
                      _fmt(d.noise_free), "yes" if _flipped(d, r) else ""])
    return out + [_table(table, ["experiment", "case", "gains", "quantity", "controller",
                                 "mean Δ (reference)", "mean Δ (this run)",
                                 f"seeds {base} lower", "noise-free Δ (reference)",
                                 "noise-free Δ (this run)", "sign flipped"]), ""]


def _key(d: PairedDifference) -> tuple[str, ...]:
    return (d.experiment, d.case, d.gainset, d.quantity, d.controller)


def write_verdict_diff(run_dir: Path, *, executed: Sequence[str] = (),
                       params: Mapping[str, Any] | None = None,
                       reference_data: Path = paths.RESULTS,
                       failed: Mapping[str, str] | None = None) -> Path:
    """Write ``<run_dir>/verdict_diff.md`` (atomically); returns its path.  ``failed``:
    ``{notebook: reason}`` of the notebooks that failed (listed)."""
    from .. import store

    text = verdict_diff_markdown(run_dir / "data", reference_data,
                                 title=f"Verdict diff: {run_dir.name}", executed=executed,
                                 params=params, failed=failed)
    return store.atomic_write_text(run_dir / "verdict_diff.md", text)

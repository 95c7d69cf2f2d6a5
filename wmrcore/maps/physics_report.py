"""Tables of the physics study (:mod:`wmrcore.maps.physics`) for the maps and claims chapters.

Every verdict word printed here is the engine's (:class:`wmrcore.outcome.Outcome`, as
stored by :func:`wmrcore.maps.physics.run_cell`); every claim is linked to the cell that
decides it (:func:`wmrcore.maps.physics.deciding_cell`), whose section the maps chapter
carries under the cell's label.

The functions::

    primary_on(results, claims)       the v3 verdicts of the claims on the primary robot
    changes(result, primary)          the claims whose nominal physics verdict differs
    stale(result)                     claims judged before an erratum of the criteria
    study_markdown(result, primary)   the maps chapter's tables and one section per cell
    claims_column_markdown(...)       the claims chapter's table "on the physics robot"
    compact_column(result)            the compact verdict table's column of the same
    summary_lines(result, primary)    plain lines for a notebook's checked summary

"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .. import paper, store
from ..claims.inputs import Inputs
from ..claims.versions import load_version
from ..reporting import cell as cell_
from ..reporting import markdown_table
from .physics import deciding_cell

__all__ = ["primary_on", "changes", "stale", "study_markdown", "claims_column_markdown",
           "compact_column", "COMPACT_HEADER", "label",
           "summary_lines", "axes_text", "size_text"]


def primary_on(results: Any, claims: Sequence[str]) -> dict[str, str]:
    """``{id: verdict word}``: the criteria-v3 verdict of each claim on the primary
    robot's cost tables (``results``: an :class:`wmrcore.paths.Outputs`, resolving this
    run's experiments else the reference ones, or a results folder)."""
    v3 = load_version("v3")
    inp = Inputs(results)
    rule = v3.rule()
    return {i: str(v3.by_id(i).evaluate(inp, rule).verdict) for i in claims}


def _shorts(registry: Mapping[str, Any] | None = None) -> dict[str, str]:
    reg = registry if registry is not None else paper.claims_registry()
    return {c["id"]: c["short"] for c in reg["criteria_v3"]["claims"]}


def stale(result: Mapping[str, Any], registry: Mapping[str, Any] | None = None
          ) -> dict[str, str]:
    """``{claim id: erratum id}``: the study's claims whose kind an erratum of criteria v3
    changed after the study was judged (an erratum not among the study's ``errata``; a
    study without that key predates every erratum).  Their physics verdicts are the
    criteria's words before the erratum, and differ from the primary robot's for that
    reason alone until the study is recomputed."""
    reg = registry if registry is not None else paper.claims_registry()
    sec = reg["criteria_v3"]
    kinds = {c["id"]: c["kind"] for c in sec["claims"]}
    done = set(result.get("errata", []))
    out: dict[str, str] = {}
    for e in sec.get("errata", []):
        if e["id"] not in done:
            for i in result["claims"]:
                if kinds.get(i) in e.get("applies_to", ()):
                    out.setdefault(i, e["id"])
    return out


def _stale_note(result: Mapping[str, Any], claim: str) -> str:
    e = stale(result).get(claim)
    return "" if e is None else f"physics judged before erratum {e}"


def changes(result: Mapping[str, Any], primary: Mapping[str, str]) -> list[dict[str, str]]:
    """Claims whose nominal physics verdict differs from the primary robot's:
    ``[{"id", "primary", "physics", "note"}]`` in the declaration's order (``note``: why,
    when the physics verdict predates an erratum, :func:`stale`; else "")."""
    nom = result["cells"][0]["verdicts"]
    return [{"id": i, "primary": primary.get(i, "missing"), "physics": nom[i]["verdict"],
             "note": _stale_note(result, i)}
            for i in result["claims"] if primary.get(i) != nom[i]["verdict"]]


def size_text(result: Mapping[str, Any]) -> str:
    """``"5 cells, one axis at a time, 2 odometry-noise members per cell"``-like size."""
    design = result["grid"].get("design", "full")
    how = "every combination" if design == "full" else "one axis at a time"
    return (f"{len(result['cells'])} cells, {how}, {result['ensemble']} odometry-noise "
            "members per cell")


def axes_text(result: Mapping[str, Any]) -> str:
    """The study's axes in words."""
    g = result["grid"]
    ms = ", ".join(f"{100 * float(m):+.0f} %".replace("+0 %", "0 %").replace("-", "−")
                   for m in g["calibration_mismatch"])
    mu = ", ".join(f"{float(f):g}" for f in g["friction"])
    return (f"calibration mismatch {ms}; friction {mu}"
            f"; latency {', '.join(str(x) for x in g['latency'])} control cycles")


def label(cell: Mapping[str, Any]) -> str:
    """A reader's name of a cell: ``"m −10 %, μ 0.45, L 2"`` (mismatch, friction,
    latency in control cycles)."""
    m = f"{100 * float(cell['mismatch']):+.0f}".replace("-", "−").replace("+0", "0")
    return f"m {m} %, μ {float(cell['friction']):g}, L {int(cell['latency'])}"


def _link(cell: Mapping[str, Any]) -> str:
    return f"{{ref}}`{label(cell)} <{cell['anchor']}>`"


def _cell_text(cell: Mapping[str, Any]) -> str:
    return (f"calibration mismatch {100 * float(cell['mismatch']):+.0f} %, friction "
            f"{float(cell['friction']):g}, latency {int(cell['latency'])} cycles")


def study_markdown(result: Mapping[str, Any], primary: Mapping[str, str],
                   registry: Mapping[str, Any] | None = None) -> str:
    """The maps chapter's part: per claim its nominal verdict, how many cells give it and
    the deciding cell (linked); then one section per cell with its verdicts."""
    shorts = _shorts(registry)
    cs = result["cells"]
    rows = []
    for i in result["claims"]:
        d = deciding_cell(result, i)
        dec = (f"{_link(d['cell'])}: {d['verdict']}" if d["moves"]
               else f"none moves it (nominal {_link(d['cell'])})")
        rows.append([cell_(shorts.get(i, i)), primary.get(i, "missing"),
                     d["nominal_verdict"], f"{d['holds_in']} of {d['of']}", dec])
    lines = [f"Size: {size_text(result)}; {axes_text(result)}.", "",
             markdown_table(["Claim", "Primary robot (v3)", "Physics robot, nominal cell",
                             "Cells with the nominal verdict", "Deciding cell: its verdict"],
                            rows), ""]
    ch = changes(result, primary)
    if ch:
        lines += ["Claims whose verdict on the physics robot (nominal cell) differs from the "
                  "primary robot's: " + "; ".join(
                      f"{shorts.get(c['id'], c['id'])} ({c['primary']} → {c['physics']}"
                      + (f"; {c['note']}" if c["note"] else "") + ")" for c in ch) + ".", ""]
    else:
        lines += ["No claim's verdict on the physics robot (nominal cell) differs from the "
                  "primary robot's.", ""]
    nom = cs[0]["verdicts"]
    lines += ["Each cell's verdicts follow, one captioned table per cell (the links above and "
              "in the claims chapter lead to them); *(moved)* marks a verdict that differs "
              "from the nominal cell's.", ""]
    for c in cs:
        cell = c["cell"]
        head = "the nominal cell" if c is cs[0] else "a cell of the study"
        rows = [[cell_(shorts.get(i, i)), c["verdicts"][i]["verdict"]
                 + ("" if c["verdicts"][i]["verdict"] == nom[i]["verdict"] else " (moved)"),
                 cell_(c["verdicts"][i]["ours"])] for i in result["claims"]]
        lines += [f"```{{table}} Cell {label(cell)}: {_cell_text(cell)} ({head}).",
                  f":name: {cell['anchor']}", "",
                  markdown_table(["Claim", "Verdict", "Ours (believed pose)"], rows).rstrip("\n"),
                  "```", ""]
    return "\n".join(lines) + "\n"


def claims_column_markdown(result: Mapping[str, Any], primary: Mapping[str, str],
                           registry: Mapping[str, Any] | None = None) -> str:
    """The claims chapter's column "on the physics robot": per declared claim the
    primary verdict, the nominal cell's physics verdict, whether it changed, and the cell
    that decides its robustness (a link into the maps chapter)."""
    shorts = _shorts(registry)
    rows = []
    for i in result["claims"]:
        d = deciding_cell(result, i)
        p = primary.get(i, "missing")
        note = _stale_note(result, i)
        rows.append([cell_(shorts.get(i, i)), p, d["nominal_verdict"],
                     "same" if p == d["nominal_verdict"] else
                     "changes" + (f" ({note})" if note else ""),
                     f"{_link(d['cell'])} ({d['verdict']}; {d['holds_in']} of {d['of']} "
                     "cells give the nominal verdict)"])
    return (f"Physics robot: {size_text(result)}.\n\n"
            + markdown_table(["Claim", "v3 (primary robot)", "On the physics robot",
                              "Against the primary", "Deciding cell"], rows) + "\n")


#: The header of :func:`compact_column` in the claims chapter's compact table.
COMPACT_HEADER = "On the physics robot"


def compact_column(result: Mapping[str, Any]) -> dict[str, str]:
    """``{claim id: Markdown}`` for the compact verdict table of the claims chapter: the
    nominal cell's physics verdict and a link to the cell that decides how far it holds
    (:func:`wmrcore.maps.physics.deciding_cell`), with the number of cells that give it."""
    out = {}
    for i in result["claims"]:
        d = deciding_cell(result, i)
        how = (f"moves to {d['verdict']} at {_link(d['cell'])}" if d["moves"]
               else f"no cell moves it ({_link(d['cell'])})")
        note = _stale_note(result, i)
        out[i] = (f"**{d['nominal_verdict']}** — {d['holds_in']} of {d['of']} cells; "
                  f"{how}" + (f"; {note}" if note else ""))
    return out


def summary_lines(result: Mapping[str, Any], primary: Mapping[str, str]) -> list[str]:
    """Plain lines: per cell the verdict of each claim; then the changes."""
    out = [f"size: {size_text(result)}"]
    for c in result["cells"]:
        out.append(c["cell"]["key"] + ": " + ", ".join(
            f"{i} {c['verdicts'][i]['verdict']}" for i in result["claims"]))
    ch = changes(result, primary)
    out.append("changes against the primary robot: " + (
        "; ".join(f"{c['id']} {c['primary']} -> {c['physics']}"
                  + (f" ({c['note']})" if c["note"] else "") for c in ch) or "none"))
    return out


def stored(result: Mapping[str, Any]) -> Any:
    """``result`` as JSON-ready data (for :func:`wmrcore.store.write_result_json`)."""
    return store.to_jsonable(result)

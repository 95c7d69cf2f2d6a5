"""The verdicts rendered for the book: page one's counts, the claims chapter, the criteria,
the moves, the erratum, the sensitivity.

Every function returns MyST Markdown generated from :class:`~wmrcore.claims.engine.Verdict`
records of the engine (criteria v3, the one evaluated) and of the frozen records of v2 and
v1 beside (:mod:`wmrcore.claims.records`); the chapter "What reproduced" and the
introduction include the snippets the claims notebook writes.  The claims' words are their
evidence's (:mod:`wmrcore.claims.evidence`); this module assembles them.  Each claim's
block in the chapter carries the anchor ``claim-<id>`` (:func:`anchor`).  Details fold
with sphinx-design's ``dropdown`` directive (part of Jupyter Book 1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..outcome import Comparison, Outcome
from ..reporting import cell, markdown_table, stable
from .engine import Verdict
from .evidence_orderings import OrderingEvidence, SteadyEvidence
from .evidence_sizes import ImprovementEvidence, RatioEvidence, size_words
from .typeset import typeset

__all__ = ["MAPS", "VERDICTS_V3", "VERDICTS_V2", "VERDICTS_V1", "anchor", "counts_markdown",
           "summary_markdown", "compact_table_markdown", "details_markdown",
           "criteria_version_markdown", "erratum_markdown", "moves", "moves_markdown",
           "sensitivity_markdown", "ABBREVIATIONS"]

#: The verdicts criteria v3 gives.
VERDICTS_V3 = (Outcome.REPRODUCED, Outcome.PARTLY, Outcome.NOT_REPRODUCED,
               Outcome.UNDECIDED_HERE)
#: The verdicts of the frozen v2 and v1 records.
VERDICTS_V2 = (Outcome.REPRODUCED, Outcome.PARTLY, Outcome.NOT_REPRODUCED,
               Outcome.INDISTINGUISHABLE_HERE)
VERDICTS_V1 = (Outcome.REPRODUCED, Outcome.PARTLY, Outcome.NOT_REPRODUCED)

#: What explains a claim that did not reproduce: the label of its section (or paragraph)
#: in the maps chapter or in the "why C3" study (``why-c3-…``), and the words of the link.
MAPS: dict[str, tuple[str, str]] = {
    "table1_minima": ("maps-table1-reachable",
                      "where Table 1's magnitudes are reachable (start pose × plant)"),
    "table1_gains": ("maps-c2-c3-oscillate", "the limit cycle at Table 1's gains"),
    "c2_under_c1_min": ("maps-mce-grid", "the MCE over start pose × plant"),
    "mce_c3_below": ("maps-mce-grid", "the MCE over start pose × plant"),
    "mce_ordering": ("maps-limit-cycle", "the limit cycle and the MCE over start pose × plant"),
    "curvature_c4_vs_c3": ("why-c3-c4-offset", "what C4's axle offset costs"),
    "curvature_c5_worst": ("why-c3-c4-offset", "what C4's axle offset costs"),
    "sinusoid_c3_lowest": ("why-c3-sinusoid", "why C3 does not win on the sinusoid"),
    "curvature_c3_lowest": ("why-c3-curvature", "why C3 does not win on the circles"),
    "curvature_steady_state": ("why-c3-c2-steady", "where C2's steady-state error comes from"),
    "order_effect_experiments": ("maps-mce-gains",
                                 "the limit cycle (the MCE's gains under the limit)"),
}


#: Short forms of the verdicts in the wide sensitivity grid.
ABBREVIATIONS = {Outcome.REPRODUCED: "R", Outcome.PARTLY: "P", Outcome.NOT_REPRODUCED: "N",
                 Outcome.INDISTINGUISHABLE_HERE: "I", Outcome.UNDECIDED_HERE: "U"}


def anchor(claim_id: str) -> str:
    """The anchor of a claim's block in the chapter "What reproduced"."""
    return f"claim-{claim_id.replace('_', '-')}"


def _old(v: Verdict, version: str) -> str:
    old = v.history.get(version) or {}
    if not old:
        return f"new in {'v2' if version == 'v1' else 'v3'}"
    vals = sorted(set(old.values()))
    if len(vals) == 1:
        return vals[0] + (f" (both of its {len(old)} {version} rows)" if len(old) > 1 else "")
    return "; ".join(f"{k}: {x}" for k, x in old.items())


def _map_link(v: Verdict) -> str:
    if v.verdict != Outcome.REPRODUCED and v.id in MAPS:
        label, what = MAPS[v.id]
        return f"{{ref}}`{what} <{label}>`"
    return ""


def _counts(verdicts: Sequence[Verdict], kinds: Sequence[Outcome]) -> str:
    c = {k: sum(v.verdict == k for v in verdicts) for k in kinds}
    parts = [f"**{c[k]} {k}**" for k in kinds if c[k] or k != Outcome.PARTLY]
    pending = sum(v.verdict == Outcome.PENDING for v in verdicts)
    if pending:
        parts.append(f"**{pending} pending**")
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def counts_markdown(v3: Sequence[Verdict], v2: Sequence[Verdict],
                    v1: Sequence[Verdict]) -> str:
    """Page one's first line: the counts under v3, with the frozen v2 and v1 records'
    beside (each labelled with its version)."""
    from .versions import live_rule

    rule = live_rule()
    moved = len(moves(v3, v2))
    return (f"Of the paper's **{len(v3)} claims**, judged by the current criteria (v3), "
            + _counts(v3, VERDICTS_V3) + " — [*undecided here*](#glossary-undecided-here): "
            f"the data cannot tell (an interval overlaps the margin of "
            f"{100 * rule.rel_min:g} % or {1000 * rule.floor_rms:g} mm RMS, or the edge of the "
            "claimed size). Older criteria, kept as frozen records: under v2 the same "
            "claims were " + _counts(v2, VERDICTS_V2)
            + f"; under v1 (fixed before any result; {len(v1)} rows) "
            + _counts(v1, VERDICTS_V1)
            + f". {moved} {'verdict' if moved == 1 else 'verdicts'} moved from v2 to v3 "
            "(criteria revised after the v2 verdicts were seen; each move and its reason in "
            "the chapter *What reproduced*).\n")


def summary_markdown(verdicts: Sequence[Verdict]) -> str:
    """Page one's table: one line per claim (where, v3 verdict, v2 and v1 beside)."""
    rows = [[cell(v.short), cell(v.where), f"**{v.verdict}**", cell(_old(v, "v2")),
             cell(_old(v, "v1"))] for v in verdicts]
    return markdown_table(["Claim", "Where", "Verdict", "v2 (frozen)", "v1 (frozen)"], rows)


def compact_table_markdown(verdicts: Sequence[Verdict],
                           extra: tuple[str, Mapping[str, str]] | None = None) -> str:
    """Claim, the paper, ours, the verdict (the frozen v2 and v1 beside) — one row per
    sentence.

    ``extra = (header, {claim id: Markdown})`` adds a column after the verdict (the
    claims chapter's "On the physics robot"); a claim it does not name gets "—".
    """
    head = ["Claim", "Paper", "Ours", "Verdict (and what explains it)"]
    if extra is not None:
        head.append(extra[0])
    rows = []
    for v in verdicts:
        row = [cell(v.short), cell(v.paper), cell(v.ours),
               f"**{v.verdict}**" + (f" — why: {_map_link(v)}" if _map_link(v) else "")]
        if extra is not None:
            row.append(extra[1].get(v.id, "—"))
        rows.append(row + [cell(_old(v, "v2")), cell(_old(v, "v1"))])
    return markdown_table(head + ["v2 (frozen)", "v1 (frozen)"], rows)


def _comparisons_table(comps: Sequence[Comparison], labels: Sequence[str] | None = None
                       ) -> str:
    rows = []
    for i, c in enumerate(comps):
        pair = f"{c.a} vs {c.b}" + (f" ({labels[i]})" if labels else "")
        rows.append([pair, f"{c.diff:+.4g}",
                     "–" if c.ci is None else f"[{c.ci[0]:+.3g}, {c.ci[1]:+.3g}]",
                     f"±{c.margin:.3g}", f"{100 * c.rel:+.1f} %",
                     f"{1000 * c.rms_diff:+.2f}", f"{100 * c.frac_a_lower:.0f} %",
                     str(c.relation)])
    return markdown_table(["pair", "mean difference", "95 % interval", "margin", "relative",
                           "RMS diff. [mm]", "pairs a lower", "found"], rows)


def _reading_label(name: str) -> str:
    return name.replace("_", "-").replace("/", ", ")


def _evidence_block(v: Verdict, spec: Mapping[str, Any]) -> list[str]:
    """The tables of a claim's evidence (the readings and their comparisons)."""
    ev, out = v.evidence, []
    if isinstance(ev, OrderingEvidence):
        labels = list(getattr(ev, "experiments", ())) or None
        for r in ev.readings:
            note = f" ({r.note})" if r.note else ""
            out += ["", f"*{_reading_label(r.name)} reading*: {r.outcome}{note}", "",
                    _comparisons_table(r.comparisons, labels)]
    elif isinstance(ev, SteadyEvidence):
        for case, readings in zip(ev.cases, ev.per_case, strict=True):
            for r in readings:
                note = f" ({r.note})" if r.note else ""
                out += ["", f"*R {case} m, {_reading_label(r.name)} reading*: {r.outcome}"
                        f"{note}", "", _comparisons_table(r.comparisons)]
    elif isinstance(ev, RatioEvidence):
        rows = [[_reading_label(r.name), f"{r.value:.3f}", "–" if r.interval is None else
                 f"[{r.interval[0]:.3f}, {r.interval[1]:.3f}]",
                 f"{size_words(r.size)} {ev.bands_text()}",
                 f"{r.direction.relation} ({r.direction.a} vs {r.direction.b})",
                 str(r.outcome)] for r in ev.readings]
        out += ["", markdown_table(["reading, point scored", "ratio", "95 % interval",
                                    "size", "direction", "reading's verdict"], rows)]
        if ev.per_case:
            out += ["", "Per circle (believed pose, at the axle): " + "; ".join(
                f"R {k} m: {ev.numerator}/{ev.denominator} = {stable(m)}"
                + ("" if ci is None else f" [{stable(ci[0])}, {stable(ci[1])}]")
                for k, (m, ci) in ev.per_case.items()) + "."]
        if ev.literal is not None:
            lit = ev.literal
            out += ["", f"**A reading not adopted** ({lit.label}: {lit.target:g} ± "
                    f"{lit.band:g}; the summed ratio is "
                    f"{size_words([lit.size])} it): {spec['literal_reading']['text']}"]
    elif isinstance(ev, ImprovementEvidence):
        rows = [[p.experiment, f"{p.a} over {p.b}", f"{100 * p.value:+.3f} %",
                 "–" if p.interval is None else
                 f"[{100 * p.interval[0]:+.3f}, {100 * p.interval[1]:+.3f}] %",
                 f"{size_words([p.size])} the band", str(p.direction.relation),
                 str(p.outcome)] for p in ev.parts]
        out += ["", markdown_table(["experiment", "pair", "RMS improvement", "95 % interval",
                                    "size", "direction", "verdict"], rows)]
    return out


def _erratum_moves(section: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    return {m["id"]: {**m, "erratum": e["id"], "declared": e["declared"]}
            for e in section.get("errata", []) for m in e.get("moved", [])}


def details_markdown(verdicts: Sequence[Verdict], section: Mapping[str, Any],
                     v2: Sequence[Verdict] = (), v1: Sequence[Verdict] = ()) -> str:
    """One folded block per claim, anchored ``claim-<id>``: the criterion, the sentence,
    the reason, the evidence's tables, the inputs, the verdict before an erratum, and the
    frozen v2 and v1 verdicts with their reasons."""
    crit = {c["id"]: c for c in section["claims"]}
    old = {"v2": {v.id: v for v in v2}, "v1": {v.id: v for v in v1}}
    errata = _erratum_moves(section)
    blocks = []
    for v in verdicts:
        c = crit[v.id]
        lines = [f"({anchor(v.id)})=", f":::{{dropdown}} {v.short} — {v.verdict}", "",
                 f"**Where**: {v.where}. **The paper**: {v.paper}", "",
                 f"**Criterion (v{section['version']})**: {c['criterion']['text']}", "",
                 f"**In one sentence**: {v.sentence()}", "",
                 f"**Ours**: {v.ours}", "", f"**Why**: {v.reason}"]
        if v.evidence is not None:
            lines += _evidence_block(v, c)
        lines += ["", "**Inputs**: " + ", ".join(f"`{i}`" for i in v.inputs)]
        if v.id in errata:
            e = errata[v.id]
            lines += ["", f"**Before erratum {e['erratum']}** (declared {e['declared']}, "
                      f"revised after results were seen): {e['before']} — now "
                      f"{e['after']}. {e['reason']}"]
        for name in ("v2", "v1"):
            for old_id in (v.history.get(name) or {}):
                if old_id in old[name]:
                    o = old[name][old_id]
                    lines += ["", f"**{name} verdict** (frozen record, {old_id}): "
                              f"{o.verdict} — {o.reason}"]
        link = _map_link(v)
        if link:
            where = MAPS[v.id][0]
            chapter = "{doc}`/why_c3`" if where.startswith("why-c3") else "{doc}`/maps`"
            lines += ["", f"**What explains it**: {link} (chapter {chapter})."]
        lines += ["", ":::", ""]
        blocks.append("\n".join(lines))
    return typeset("\n".join(blocks))


def criteria_version_markdown(section: Mapping[str, Any]) -> str:
    """A version's criteria (rendered before the results), with when and how they were
    written."""
    s = section
    rule = s.get("interval_rule") or s.get("tie_rule")
    lines = [f"**Written**: {s['written']}", "",
             "**Verdicts**: " + "; ".join(f"*{k}* — {t}" for k, t in s["verdicts"].items())
             + ".", "", "**Readings**: " + " ".join(
                 f"*{k.replace('_', '-')}* — {t}" for k, t in s["readings"].items()), "",
             f"**{'Interval' if 'interval_rule' in s else 'Tie'} rule**: {rule['text']}",
             "", f"**Steady state**: {s['steady_state']['text']}", "",
             f"**Oscillation**: {s['oscillation']['text']}", ""]
    for c in s["claims"]:
        ins = ", ".join(f"`{i}`" for i in c["inputs"]) or "none (eq. 20)"
        lines.append(f"- **{c['short']}** ({c['where']}; inputs {ins}): "
                     f"{c['criterion']['text']}")
    return typeset("\n".join(lines) + "\n")


def erratum_markdown(section: Mapping[str, Any], verdicts: Sequence[Verdict]) -> str:
    """Each erratum of a version: declared when, why, the rule before and after, and the
    verdicts it moved (its closing note, a dated record), with today's verdict beside."""
    now = {v.id: v for v in verdicts}
    out = []
    for e in section.get("errata", []):
        out += [f"**Erratum {e['id']}** — declared {e['declared']}, *{e['label'].lower()}*. "
                f"{e['reason']}", "", f"*Before*: {e['before']}", "", f"*After*: {e['after']}",
                ""]
        if "closing_note" in e:
            out += [f"*Closing note* ({e['closing_note']['date']}): "
                    f"{e['closing_note']['text']}", ""]
        moved = e.get("moved", [])
        if moved:
            rows = [[cell(now[m["id"]].short if m["id"] in now else m["id"]), m["before"],
                     f"**{m['after']}**", str(now[m["id"]].verdict) if m["id"] in now else "—",
                     cell(m["reason"])] for m in moved]
            out += [markdown_table(["Claim", "before the erratum", "after", "today",
                                    "why it moved"], rows), ""]
    return typeset("\n".join(out).rstrip() + "\n") if out else "No erratum.\n"


def moves(v3: Sequence[Verdict], v2: Sequence[Verdict]) -> list[dict[str, str]]:
    """Every verdict that moved from the frozen v2 record to v3, with the reason:
    ``{id, short, v2, v3, reason}``."""
    old = {v.id: v for v in v2}
    out = []
    for v in v3:
        o = old.get(v.id)
        if o is None or o.verdict == v.verdict or v.evidence is None:
            continue
        if isinstance(v.evidence, (RatioEvidence, ImprovementEvidence)):
            why = ("v3 reads the size's interval against the claim's band and its direction "
                   "by the interval rule (v2 judged the size only after a decided direction, "
                   "and called an undecided one a tie): ")
        else:
            why = ("v3 tells equal from undecided (v2 called both a tie; an ordering whose "
                   "comparisons are equal within the margin is refuted): ")
        out.append({"id": v.id, "short": v.short, "v2": str(o.verdict), "v3": str(v.verdict),
                    "reason": why + v.evidence.reason()})
    return out


def moves_markdown(v3: Sequence[Verdict], v2: Sequence[Verdict]) -> str:
    """The table of the verdicts that moved from v2 to v3, each with its reason."""
    m = moves(v3, v2)
    if not m:
        return "No verdict moved from v2 to v3.\n"
    rows = [[cell(x["short"]), x["v2"], f"**{x['v3']}**", cell(x["reason"])] for x in m]
    return typeset(f"{len(m)} of {len(v3)} verdicts moved from criteria v2 (frozen record) "
                   "to v3:\n\n"
                   + markdown_table(["Claim", "v2 verdict", "Verdict", "Why it moved"], rows))


def sensitivity_markdown(sens: Mapping[str, Any], verdicts: Sequence[Verdict],
                         version: str = "v3") -> str:
    """How each verdict moves with the threshold × floor grid and the steady-state window
    (``sens``: :meth:`~wmrcore.claims.versions.CriteriaVersion.sensitivity`, or the frozen
    v2 record's)."""
    short = {v.id: v.short for v in verdicts}
    keys = list(sens["grid"])
    shown = {Outcome(sens["grid"][k][cid]) for k in keys for cid in short}
    legend = ", ".join(f"{a} = {k}" for k, a in ABBREVIATIONS.items() if k in shown)
    rows = []
    for cid in short:
        vals = [ABBREVIATIONS[Outcome(sens["grid"][k][cid])] for k in keys]
        rows.append([cell(short[cid]) + ("" if len(set(vals)) == 1 else " (moves)")] + vals)
    head = [k.replace("/", " % / ") + " mm" for k in keys]
    out = [f"Verdict of each claim (criteria {version}) with the threshold and the floor of the "
           "margin varied together: " + ", ".join(f"{r:g} %" for r in sens["rels_pct"])
           + " × " + ", ".join(f"{f:g} mm" for f in sens["floors_mm"])
           + f" of RMS error (1 % / 1 mm is the criterion; {legend}):", "",
           markdown_table(["Claim"] + head, rows)]
    wins = [f"{w:g}" for w in sens["windows_s"]]
    if sens["window"]:
        wrows = [[cell(short.get(cid, cid))] + [str(sens["window"][w][cid]) for w in wins]
                 for cid in next(iter(sens["window"].values()))]
        out += ["", "The steady-state claim with the window starting at "
                + ", ".join(f"{w} s" for w in wins) + " (20 s is the criterion):", "",
                markdown_table(["Claim"] + [f"t ≥ {w} s" for w in wins], wrows)]
    return "\n".join(out) + "\n"

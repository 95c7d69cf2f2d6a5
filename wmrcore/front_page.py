"""Page one of the book: the main finding in sentences, then one line per claim.

Every number here is read from the result files (the experiments' long cost tables,
:mod:`wmrcore.experiments.costs`) and every verdict word from the verdict engine: the
typed verdicts of ``claims.json`` (:meth:`wmrcore.claims.Verdict.from_dict`, each with
its evidence) and the interval rule of the criteria (:class:`wmrcore.outcome.IntervalRule`);
the notebook ``page_one`` writes the snippets that ``book/intro.md`` includes.

* :func:`best_group` — which controllers cannot be told from the lowest-cost one (the
  rule's :meth:`~wmrcore.outcome.IntervalRule.standing` over the noise ensemble);
* :func:`finding_markdown` — the main finding: who ties for best, what C4's look-ahead
  offset costs, C2's steady-state error;
* :func:`claims_markdown` — one row per claim: verdict, the evidence's plain sentence, a
  link to its block in the claims chapter (anchor ``claim-<id>``);
* :func:`glossary_markdown`, :func:`terms_line` — the words page one uses, defined with the
  numbers of the code, and linked before their first use;
* :func:`physics_sentence` — what the physics robot's nominal cell does to the verdicts.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .claims.engine import Verdict
from .claims.page import anchor
from .claims.versions import live_rule
from .outcome import IntervalRule, Standing
from .reporting import cell, markdown_table, stable

__all__ = ["best_group", "finding_markdown", "claims_markdown", "reason_line",
           "GLOSSARY_TERMS", "terms_line", "glossary_markdown", "physics_sentence",
           "FOREST_GROUPS", "forest_rows"]


def best_group(table, experiment: str, case: str, *, quantity: str = "cost_believed",
               gainset: str = "mce", rule: IntervalRule | None = None,
               controllers: Sequence[str] | None = None) -> Standing:
    """Every controller against the lowest-cost one, pair by pair over the ensemble.

    ``rule``: default the criteria's interval rule (:func:`wmrcore.claims.live_rule`: the
    95 % interval of the paired difference inside the margin of 1 % or 1 mm RMS — equal;
    clear of it — decided; else undecided).
    """
    rule = live_rule() if rule is None else rule
    ens = table.ensemble(experiment, case, gainset, quantity, controllers)
    return rule.standing(ens, duration=table.duration(experiment, case, gainset))


def _rel(b: Standing, controller: str) -> float:
    """Relative difference of ``controller``'s mean cost from the lowest's."""
    return b.means[controller] / b.means[b.lowest] - 1.0


def _names(cs: Iterable[str]) -> str:
    cs = list(cs)
    if len(cs) <= 1:
        return "".join(cs)
    return ", ".join(cs[:-1]) + " and " + cs[-1]


def _mean(table, experiment: str, case: str, controller: str, quantity: str,
          gainset: str = "mce") -> float:
    return float(np.mean(table.ensemble(experiment, case, gainset, quantity,
                                        [controller])[controller]))


def finding_markdown(sinusoid, curvature, *, offset: float, t_ss: float,
                     rule: IntervalRule | None = None) -> str:
    """The main finding in two sentences, every number from the cost tables.

    Parameters
    ----------
    sinusoid, curvature : CostTable
        The experiments' long cost tables.
    offset : float
        C4's look-ahead distance ``a`` [m] (the controller's parameter).
    t_ss : float
        Start of the steady-state window of the ``rms_ss_*`` quantities [s].
    rule : IntervalRule, optional
        As in :func:`best_group`.
    """
    bs = best_group(sinusoid, "sinusoid", "all", rule=rule)
    bc = best_group(curvature, "curvature", "sum", rule=rule)

    def group(b: Standing) -> str:
        if len(b.equal) == 1:
            return f"{b.lowest} is lowest"
        return f"{_names(sorted(b.equal))} are equal to within the criteria's margin"

    s1 = (f"Judged, as the claims are, on the pose the robot believed and pair by pair over "
          f"the noise ensemble, the paper's ordering does not appear: on the sinusoid "
          f"{group(bs)} (lowest mean {bs.lowest}, "
          f"{stable(bs.means[bs.lowest])} m² s), on the three circles {group(bc)} "
          f"(lowest mean {bc.lowest}); C3, which the paper reports best, costs "
          f"{stable(100 * _rel(bs, 'C3'), sign=True)} % against {bs.lowest} on the sinusoid and "
          f"{stable(100 * _rel(bc, 'C3'), sign=True)} % against {bc.lowest} on the circles.")
    c4_ss = 1000 * _mean(sinusoid, "sinusoid", "all", "C4", "rms_ss_believed")
    c4_pt = _mean(curvature, "curvature", "sum", "C4", "cost_control_point_believed")
    c3_c = bc.means["C3"]
    rms = {c: 1000 * _mean(sinusoid, "sinusoid", "all", c, "rms_ss_believed")
           for c in bs.means}
    others = [c for c in ("C1", "C3", "C5") if c in rms]
    lo, hi = min(rms[c] for c in others), max(rms[c] for c in others)
    s2 = (f"C4 steers a point a = {offset:.2f} m ahead of its axle, so the axle settles "
          f"{stable(c4_ss)} mm off the sinusoid and its cost is "
          f"{stable(bs.means['C4'] / bs.means[bs.lowest])} times {bs.lowest}'s "
          f"({stable(bc.means['C4'] / bc.means[bc.lowest])} times on the circles), "
          f"while at its own point a it costs {stable(100 * (c4_pt / c3_c - 1), sign=True)} % "
          f"against C3 on the circles; C2 settles with a steady-state error of "
          f"{stable(rms['C2'])} mm on the sinusoid (believed pose, t ≥ {t_ss:g} s), against "
          f"{stable(lo)}–{stable(hi)} mm for "
          f"{_names(others)}.")
    s3 = ("Measured factor by factor: {ref}`what C4's offset costs <why-c3-c4-offset>`, "
          "{ref}`where C2's steady-state error comes from <why-c3-c2-steady>`.")
    return s1 + " " + s2 + " " + s3 + "\n"


def reason_line(verdict: Verdict, limit: int = 170) -> str:
    """The evidence's one-line reason (a verdict without evidence — pending, or a frozen
    record — its reason), at most ``limit`` characters."""
    line = verdict.evidence.reason() if verdict.evidence is not None else verdict.reason
    line = " ".join(line.split())
    return line if len(line) <= limit else line[: limit - 1].rstrip() + "…"


def claims_markdown(verdicts: Sequence[Verdict], *, anchors: bool = True,
                    chapter: str = "/reproduction") -> str:
    """One row per claim: the claim (linked to its block), the verdict, and the evidence's
    plain sentence (:meth:`~wmrcore.claims.evidence.Evidence.sentence`: what the paper
    says, what we measured with its interval, the verdict word).

    ``anchors=False`` links the chapter instead of the claim's block (for a claims
    chapter without per-claim labels).
    """
    rows = []
    for v in verdicts:
        short = cell(v.short)
        link = (f"[{short}](#{anchor(v.id)})" if anchors  # MyST: a link to a label
                else f"{short} ({{doc}}`details <{chapter}>`)")
        rows.append([link, f"**{v.verdict}**", cell(" ".join(v.sentence().split()))])
    return markdown_table(["Claim", "Verdict", "In one sentence"], rows)


#: The words page one uses without explaining them in place: (label, term), in the order
#: of :func:`glossary_markdown`.
GLOSSARY_TERMS: tuple[tuple[str, str], ...] = (
    ("glossary-believed-pose", "believed pose"), ("glossary-margin", "margin"),
    ("glossary-undecided-here", "undecided here"), ("glossary-mce", "MCE"),
    ("glossary-mm-rms", "mm RMS"), ("glossary-tube", "5 cm tube"),
    ("glossary-tv", "TV(r)"))


def terms_line() -> str:
    """One line that links every glossary term (placed before their first use)."""
    return ("Words used below: " + ", ".join(f"[{t}](#{label})" for label, t in GLOSSARY_TERMS)
            + " (defined below the claims).\n")


def glossary_markdown(rule: IntervalRule | None = None, *, tube: float | None = None,
                      n_trials: int | None = None) -> str:
    """Page one's glossary, each term under its label (:data:`GLOSSARY_TERMS`); every
    number from the code: the interval rule (:func:`wmrcore.claims.live_rule`), the tube
    radius of :func:`wmrcore.metrics.tube_entry` and the paper's MCE size
    (:data:`wmrcore.mce.theorem1.N_PAPER`)."""
    import inspect

    from .mce.theorem1 import N_PAPER
    from .metrics import tube_entry

    rule = live_rule() if rule is None else rule
    tube = inspect.signature(tube_entry).parameters["radius"].default if tube is None else tube
    n_trials = N_PAPER if n_trials is None else n_trials
    level = f"{100 * rule.level:g} %"
    text = {
        "believed pose": "the pose the robot estimates from its odometry, the one its "
        "controller acts on and the only one the paper's robot could measure. Every "
        "verdict reads the cost on it; the true pose of the simulated robot drifts away "
        "from it, and the experiments chapter shows both.",
        "margin": f"how close two mean costs must be to count as equal: the larger of "
        f"{100 * rule.rel_min:g} % of the second controller's mean and the cost "
        f"difference that {1000 * rule.floor_rms:g} mm of RMS position error makes at its "
        f"level. A pair is *lower* or *higher* when the {level} interval of its paired "
        "difference (the same odometry-noise member for both controllers) lies clear of "
        "the margin, and *equal* when it lies inside.",
        "undecided here": f"the verdict when a {level} interval overlaps the edge of the "
        "margin, or of the size the paper states: the data cannot tell.",
        "MCE": f"the paper's Monte Carlo experiment (Section 4): {n_trials:,} random gain "
        "draws per controller, each run once; the draw of lowest cost gives the "
        "controller's gains (Table 1).",
        "mm RMS": "the root-mean-square distance between the robot and the reference "
        "point over a run, in millimetres; the steady-state claims take it over the last "
        "part of the run only.",
        "5 cm tube": f"the band of {100 * tube:g} cm around the reference path; a "
        "controller enters it at the time after which its position error stays inside "
        "to the end of the run.",
        "TV(r)": "the total variation of the commanded turn rate r (the sum of its "
        "changes from one control cycle to the next); the oscillation test sets it "
        "against the reference's own, TV(r_ref).",
    }
    out = []
    for label, term in GLOSSARY_TERMS:
        out += [f"({label})=", f"**{term}** — {text[term]}", ""]
    return "\n".join(out)


def physics_sentence(result, verdicts: Sequence[Verdict]) -> str:
    """One sentence on the physics robot: how many of the Section 5 verdicts its nominal
    cell keeps, which it changes and how robust each change is over the study's cells
    (``result``: the stored physics study, :func:`wmrcore.maps.physics.stored_study`)."""
    from .maps.physics import deciding_cell
    from .maps.physics_report import changes, size_text

    primary = {v.id: str(v.verdict) for v in verdicts}
    short = {v.id: v.short for v in verdicts}
    ids = list(result["claims"])
    moved = changes(result, primary)
    head = (f"On the physics robot (a physics-engine Pioneer 3-AT with wheels, friction "
            f"and slip; {size_text(result)}), the nominal cell keeps "
            f"{len(ids) - len(moved)} of the {len(ids)} Section 5 verdicts")
    if not moved:
        return head + ".\n"
    parts = []
    for m in moved:
        d = deciding_cell(result, m["id"])
        note = f"; {m['note']}" if m["note"] else ""
        parts.append(f"“{short.get(m['id'], m['id'])}” is {m['physics']} there "
                     f"({m['primary']} on the primary robot; {d['holds_in']} of {d['of']} "
                     f"cells give {d['nominal_verdict']}{note})")
    return head + "; " + "; ".join(parts) + ".\n"


#: Which claims each forest plot shows, by the section the paper makes them in.
FOREST_GROUPS: dict[str, tuple[str, ...]] = {
    "sinusoid": ("Section 5.1",),
    "curvature": ("Section 5.2", "Conclusion"),
    "mce": ("Section 4",),
}


def forest_rows(verdicts: Sequence[Verdict], group: str, *, tie: float = 1.0):
    """The :class:`~wmrcore.plotting.forest.ForestRow` records of one forest plot.

    A claim whose evidence has an effect (a size, or the deciding comparison of an
    ordering: :meth:`~wmrcore.claims.evidence.Evidence.summary`) is one row
    (:func:`~wmrcore.plotting.forest.rows_from_records`); one without, but with paired
    comparisons, shows those as relative differences against the ``±tie`` % band.
    """
    from .plotting.forest import rows_from_comparisons, rows_from_records

    if group not in FOREST_GROUPS:
        raise ValueError(f"group must be one of {', '.join(FOREST_GROUPS)}, got {group!r}")
    keys = FOREST_GROUPS[group]
    rows = []
    for v in verdicts:
        if v.evidence is None or not any(v.where.startswith(k) for k in keys):
            continue
        if v.record.get("effect") is not None:
            rows += rows_from_records([{"id": v.id, "verdict": str(v.verdict),
                                        "record": v.record}])
        elif v.comparisons:
            rows += rows_from_comparisons(v.id, str(v.verdict),
                                          [c.as_dict() for c in v.comparisons], tie=tie)
    return rows

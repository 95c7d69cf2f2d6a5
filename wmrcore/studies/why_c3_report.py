"""The book's text of the explanation study "Why C3 does not win" (chapter ``why_c3``).

Every number comes from the study's result (:func:`wmrcore.studies.why_c3.why_c3_study`,
``study_why_c3.json``), printed to three significant digits
(:func:`wmrcore.reporting.stable`); every relation word is the engine's
(:class:`wmrcore.outcome.Relation`), every explanation word the declaration's
(:class:`wmrcore.studies.why_c3_rule.Status`).

* :func:`size_text` — the run's size, said wherever it is smaller than the verdicts';
* :func:`counterfactual_markdown` — the table factor × (difference [interval], relation);
* :func:`accrual_text` — where the difference accrues (before and after ``t_s``);
* :func:`limits_markdown` — where C1 and C3 hit a firmware limit on the approach;
* :func:`answer_markdown` — the one generated answer (page one includes it too);
* :func:`c2_sentence`, :func:`c4_sentence` — item 5: C2's steady-state error and C4's
  axle offset, one sentence each;
* :func:`summary_lines` — the notebook's checked summary.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..outcome import Relation
from ..reporting import markdown_table, stable
from .why_c3_rule import Status

__all__ = ["FULL_ENSEMBLE", "size_text", "is_reduced", "difference_text",
           "counterfactual_markdown", "accrual_text", "limits_markdown", "answer_markdown",
           "lifts_sentence", "pairs_markdown", "c2_sentence", "c4_sentence", "source_line",
           "summary_lines"]

#: The verdicts' ensemble size: a smaller run says its size.
FULL_ENSEMBLE = 20
_NAMES = {"sinusoid": "the sinusoid", "curvature": "the circles"}


def _labels(result: Mapping[str, Any]) -> dict[str, str]:
    return {v["id"]: v["label"] for v in result["variants"]}


def _sizes(result: Mapping[str, Any]) -> dict[str, int]:
    return {v["id"]: int(v["size"]) for v in result["variants"]}


def is_reduced(result: Mapping[str, Any]) -> bool:
    """Smaller than the verdicts: fewer members, controllers, circles or plants."""
    p = result["params"]
    return (p["ensemble"] < FULL_ENSEMBLE or len(p["circles"]) < 3
            or "mujoco" not in p["plants"] or len(p["controllers"]) < 4)


def size_text(result: Mapping[str, Any]) -> str:
    """``"4 odometry-noise members, controllers C1, C3, the 1.5 m circle, no physics
    robot"``-like: the run's size."""
    p = result["params"]
    circ = p["circles"]
    bits = [f"{p['ensemble']} odometry-noise members"
            + (f" (the verdicts: {FULL_ENSEMBLE})" if p["ensemble"] < FULL_ENSEMBLE else ""),
            "controllers " + ", ".join(p["controllers"]),
            (f"the {circ[0]} m circle" if len(circ) == 1
             else "the circles " + ", ".join(circ) + " m"),
            "the physics robot" if "mujoco" in p["plants"] else "no physics robot"]
    return ", ".join(bits)


def _interval(c: Mapping[str, Any], unit: float = 1.0) -> str:
    if c["ci"] is None:
        return "one deterministic run"
    return f"[{stable(unit * c['ci'][0])}, {stable(unit * c['ci'][1])}]"


def difference_text(c: Mapping[str, Any], unit: float = 1.0, suffix: str = "") -> str:
    """``"0.164 (+13.5 %; 95 % interval [0.155, 0.174])"``: a comparison's difference."""
    rel = f"{stable(100 * c['rel'], sign=True)} %"
    if c["ci"] is None:
        return f"{stable(unit * c['diff'])}{suffix} ({rel}; one deterministic run)"
    return f"{stable(unit * c['diff'])}{suffix} ({rel}; interval {_interval(c, unit)})"


def counterfactual_markdown(result: Mapping[str, Any], experiment: str,
                            pair: Sequence[str] = ("C3", "C1")) -> str:
    """The counterfactual table of one experiment: run × (a − b [interval], relation,
    what it does to its baseline's penalty)."""
    key = f"{pair[0]}-{pair[1]}"
    comps = result["comparisons"][experiment][key]
    st = result["explanation"][experiment][key]["statuses"]
    lab = _labels(result)
    rows = []
    for v in result["variants"]:
        c = comps[v["id"]]
        against = lab[v["against"]] if v["against"] else "—"
        status = st[v["id"]]["status"] if v["id"] in st else "(the baseline)"
        ci = "one run" if c["ci"] is None else _interval(c)
        rows.append([lab[v["id"]], against, f"{stable(c['diff'])} {ci}",
                     str(Relation(c["relation"])), status])
    head = ["run", "set against", f"{pair[0]} − {pair[1]} [m² s] [95 % interval]",
            "relation", "penalty"]
    return markdown_table(head, rows)


def _split_of(result: Mapping[str, Any], experiment: str, key: str) -> Mapping[str, Any]:
    acc = result["accrual"][experiment][key]
    return acc["sum"] if experiment == "curvature" else acc["cases"]["all"]["split"]


def accrual_text(result: Mapping[str, Any], pair: Sequence[str] = ("C3", "C1")) -> str:
    """Where the primary robot's difference accrues, before and after ``t_s``."""
    key = f"{pair[0]}-{pair[1]}"
    bits = []
    t_s = None
    for exp in ("sinusoid", "curvature"):
        s = _split_of(result, exp, key)
        if s["share_before"] is None:
            continue
        t_s = s["t_s"]
        b = s["before"]
        ci = "" if b["ci"] is None else f" [{stable(b['ci'][0])}, {stable(b['ci'][1])}]"
        bits.append(f"on {_NAMES[exp]} {stable(100 * s['share_before'])} % of it "
                    f"({stable(b['mean'])}{ci} of {stable(s['total']['mean'])} m² s) accrues "
                    f"before t = {t_s:g} s and {stable(s['after']['mean'])} m² s after")
    if not bits:
        return ""
    return (f"Where {pair[0]} − {pair[1]} accrues on the primary robot (believed pose, the "
            f"settling time of the steady-state claim, {t_s:g} s): " + "; ".join(bits) + ".")


def limits_markdown(result: Mapping[str, Any], run: str = "odometry_off",
                    controllers: Sequence[str] = ("C1", "C3")) -> str:
    """The intervals in which each controller hits a firmware limit on the sinusoid."""
    per = result["limits"][run]["all"]
    rows = []
    for c in controllers:
        for kind in ("speed", "rotation", "acceleration"):
            iv = per[c][kind]
            text = ", ".join(f"{a:.1f}–{b:.1f}" for a, b in iv) or "none"
            total = sum(b - a for a, b in iv)
            rows.append([c, kind, text, f"{total:.1f}"])
    return markdown_table(["controller", "limit", "intervals [s]", "total [s]"], rows)


def lifts_sentence(result: Mapping[str, Any]) -> str:
    """Whether a command reached a lifted velocity limit (a lift that did not lift), and
    which pairs that touches."""
    lab = _labels(result)
    lifted = [v["label"] for v in result["variants"]
              if {"max_speed", "max_turn_rate"} & set(v["options"])]
    if not lifted:
        return ""
    if not result["lifts"]:
        return ("No command reached a lifted velocity limit in the runs that lift them ("
                + "; ".join(lifted) + ").")
    seen: dict[tuple[str, str, str], list[str]] = {}
    for h in result["lifts"]:
        seen.setdefault((h["run"], h["controller"], h["limit"]), []).append(h["case"])
    parts_ = [f"{c}'s command reached the lifted {lim} in '{lab[run]}' ("
              + ", ".join("the sinusoid" if k == "all" else f"the {k} m circle" for k in cases)
              + ")" for (run, c, lim), cases in seen.items()]
    who = sorted({c for _, c, _ in seen})
    return ("; ".join(parts_) + f": there the lift did not lift, so that run says nothing "
            f"about the pairs with {_names(who)}; the other pairs are not touched.")


def _value(result, experiment: str, key: str, vid: str) -> str:
    c = result["comparisons"][experiment][key][vid]
    ci = "one deterministic run" if c["ci"] is None else _interval(c)
    return f"{stable(c['diff'])}, {ci}: {Relation(c['relation'])}"


def _names(items: Sequence[str]) -> str:
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _removal(result, key: str) -> str:
    """Which counterfactuals remove the penalty, on both experiments or on each."""
    ans = {e: result["explanation"][e][key]["answer"] for e in _NAMES}
    lab = _labels(result)
    a, b = key.split("-")
    same = ans["sinusoid"]["factors"] == ans["curvature"]["factors"] and \
        ans["sinusoid"]["kind"] == ans["curvature"]["kind"]
    groups = [("sinusoid", "curvature")] if same else [("sinusoid",), ("curvature",)]
    out = []
    for exps in groups:
        where = " and on ".join(_NAMES[e] for e in exps)
        k = ans[exps[0]]
        if k["kind"] == "no penalty":
            out.append(f"on {where} there is no penalty to explain")
            continue
        if k["kind"] == "none":
            best = k["largest_drop"]
            tail = "" if best is None else (
                f"; its largest drop is with {lab[best]} ("
                + "; ".join(f"{_NAMES[e]}: {a} − {b} {_value(result, e, key, best)}"
                            for e in exps) + ")")
            out.append(f"on {where} no single counterfactual removes it{tail}")
            continue
        lead = ("one counterfactual removes it" if k["kind"] == "one" else
                f"each of {len(k['factors'])} counterfactuals removes it alone")
        items = [f"{lab[f]} (" + "; ".join(
            (f"{_NAMES[e]}: " if len(exps) > 1 else "") + f"{a} − {b} "
            + _value(result, e, key, f) for e in exps) + ")" for f in k["factors"]]
        out.append(f"on {where} {lead}: " + "; ".join(items))
    return "; ".join(out)


def _kept(result, key: str) -> str:
    """The counterfactuals with which the penalty stays (both experiments)."""
    lab = _labels(result)
    st = {e: result["explanation"][e][key]["statuses"] for e in _NAMES}
    ids = [v["id"] for v in result["variants"]
           if all(st[e].get(v["id"], {}).get("status") == str(Status.DOES_NOT_EXPLAIN)
                  for e in _NAMES)]
    if not ids:
        return ""
    return (f" The penalty stays ({Relation.HIGHER}) with "
            + _names([lab[i] for i in ids]) + ".")


def answer_markdown(result: Mapping[str, Any], pair: Sequence[str] = ("C3", "C1")) -> str:
    """The one generated answer: what explains C3's penalty against C1, with the numbers,
    and where the answer would not hold (the physics robot)."""
    key = f"{pair[0]}-{pair[1]}"
    a, b = pair
    base = {e: result["comparisons"][e][key]["primary"] for e in _NAMES}
    n = result["params"]["ensemble"]
    size = "" if not is_reduced(result) else f" (a reduced run: {size_text(result)})"
    over = (f"{n} odometry-noise members" if not size else size.strip(" ()"))
    s1 = (f"On the primary robot {a}'s believed-pose cost is "
          f"{Relation(base['sinusoid']['relation'])} than {b}'s on the sinusoid by "
          f"{difference_text(base['sinusoid'], suffix=' m² s')} and "
          f"{Relation(base['curvature']['relation'])} on the circles by "
          f"{difference_text(base['curvature'], suffix=' m² s')}, pair by pair over {over}.")
    acc = [(e, _split_of(result, e, key)) for e in _NAMES]
    s2 = ("" if any(x["share_before"] is None for _, x in acc) else
          " Of that difference " + " and ".join(
              f"{stable(100 * x['share_before'])} % on {_NAMES[e]}" for e, x in acc)
          + f" accrues before t = {acc[0][1]['t_s']:g} s, the settling time of the "
          "steady-state claim.")
    s3 = (" Removing one factor at a time, as declared before the runs, "
          + _removal(result, key) + ".")
    several = [e for e in _NAMES if result["explanation"][e][key]["answer"]["kind"]
               == "several"]
    s4 = ("" if not several else
          " Removing any one of these removes the penalty, so it needs all of them together;"
          " no shares are attributed (pairs of factors were not run).")
    lift = ("" if not any(h["controller"] in pair for h in result["lifts"])
            else " " + lifts_sentence(result))
    return (s1 + s2 + s3 + s4 + _kept(result, key) + lift + _physics_sentence(result, key)
            + "\n")


def _physics_sentence(result: Mapping[str, Any], key: str) -> str:
    comps = result["comparisons"]["sinusoid"][key]
    if "plant_mujoco" not in comps or result.get("physics_means") is None:
        return (" Where the answer may not hold — the physics robot — is not in this run "
                "(its counterfactual runs at full size).")
    c = comps["plant_mujoco"]
    means = result["physics_means"]
    low = min(means, key=lambda k: (means[k], k))
    a, b = key.split("-")
    rank = (f"{a} has the lowest mean sinusoid cost of the six ({stable(means[a])}, against "
            f"{b}'s {stable(means[b])})" if low == a else
            f"the lowest mean sinusoid cost of the six is {low}'s ({stable(means[low])}; "
            f"{a} {stable(means[a])}, {b} {stable(means[b])})")
    there = ("the penalty is there too" if Relation(c["relation"]) == Relation.HIGHER
             else "there is no penalty")
    return (f" On the physics robot's nominal cell, with the same gains and noise members, "
            f"{there}: {a} − {b} on the sinusoid is {stable(c['diff'])} ({_interval(c)}: "
            f"{Relation(c['relation'])}), and {rank}.")


def pairs_markdown(result: Mapping[str, Any]) -> str:
    """The other pairs of the declaration: each one's baseline difference and which
    counterfactuals remove its penalty, per experiment."""
    lab = _labels(result)
    rows = []
    for a, b in result["params"]["pairs"]:
        key = f"{a}-{b}"
        for exp in _NAMES:
            c = result["comparisons"][exp][key]["primary"]
            ans = result["explanation"][exp][key]["answer"]
            what = {"no penalty": "no penalty to explain",
                    "none": "none alone" + ("" if ans["largest_drop"] is None else
                                            f" (largest drop: {lab[ans['largest_drop']]})")
                    }.get(ans["kind"], "; ".join(lab[f] for f in ans["factors"]))
            rows.append([f"{a} − {b}", exp, f"{stable(c['diff'])} {_interval(c)}",
                         str(Relation(c["relation"])), what])
    return markdown_table(["pair", "experiment", "primary robot [m² s] [95 % interval]",
                           "relation", "removed by"], rows)


def _steady_removal(result, s: Mapping[str, Any]) -> str:
    lab = _labels(result)
    ans = s["answer"]

    def mm(f):
        c = s["comparisons"][f]
        return (f"C2 {stable(1000 * c['mean_a'])} mm, C1 {stable(1000 * c['mean_b'])} mm: "
                f"{Relation(c['relation'])}")
    if ans["kind"] == "no penalty":
        return "there is no excess to explain"
    if ans["kind"] == "none":
        best = ans["largest_drop"]
        return ("no single counterfactual removes it" + ("" if best is None else
                f"; it falls most with {lab[best]} ({mm(best)})"))
    return "removed by " + "; ".join(f"{lab[f]} ({mm(f)})" for f in ans["factors"])


def c2_sentence(result: Mapping[str, Any]) -> str:
    """Item 5: what explains C2's steady-state error (C2 − C1 of the steady-state RMS)."""
    st = result.get("steady")
    if not st:
        return ("C2's steady-state error is decomposed only where C2 runs (the full-size "
                "run).\n")
    s = st["sinusoid/all"]
    base = s["comparisons"]["primary"]
    head = (f"C2's steady-state error on the sinusoid, {stable(1000 * base['mean_a'])} mm "
            f"against C1's {stable(1000 * base['mean_b'])} mm (believed pose, t ≥ "
            f"{result['params']['t_s']:g} s; C2 − C1: {Relation(base['relation'])}): "
            + _steady_removal(result, s))
    circles = [k for k in st if k.startswith("curvature/")]
    if not circles:
        return head + ".\n"
    mm = "/".join(stable(1000 * st[k]["comparisons"]["primary"]["mean_a"]) for k in circles)
    radii = "/".join(k.split("/")[1] for k in circles)
    kinds = {st[k]["answer"]["kind"] for k in circles}
    if kinds == {"none"}:
        tail = "no single counterfactual removes it either"
    else:
        tail = "; ".join(f"{k.split('/')[1]} m: " + _steady_removal(result, st[k])
                         for k in circles)
    return head + f"; on the circles (C2 {mm} mm at R = {radii} m) {tail}.\n"


def c4_sentence(c4_map: Mapping[str, Any], table: Any) -> str:
    """Item 5: C4's axle offset, which the C4 study already answers.

    Parameters
    ----------
    c4_map : mapping
        The C4 study's result (``map_c4.json``, :mod:`wmrcore.maps.c4`).
    table : CostTable
        The sinusoid's cost table (C4's steady-state RMS of the believed pose, ensemble
        mean).
    """
    from ..controllers import get

    offset = float(get("C4").control_offset)
    vals, _ = table.reading("sinusoid", "all", "believed", measure="rms_ss",
                            controllers=["C4"])
    rms_mm = 1000 * float(np.mean(vals["C4"]))
    cur = c4_map["costs"]["mce"]["current"]["sinusoid"]["axle"]
    sh = c4_map["costs"]["mce"]["shifted target"]["sinusoid"]["axle"]
    return (f"C4's steady-state error on the sinusoid, {stable(rms_mm)} mm (believed pose), "
            f"is its look-ahead a = {stable(1000 * offset)} mm: C4 steers the point a ahead "
            f"of the axle onto the reference, so the axle centre trails it by a; with the "
            f"shifted target, which puts the axle on the reference, the C4 study lowers C4's "
            f"axle-centre cost on the sinusoid from {stable(cur)} to {stable(sh)} m² s "
            "(noise-free).\n")


def source_line(result: Mapping[str, Any], where: str) -> str:
    """``"*From the full-size run (…) — `path`.*"``: which run a snippet's numbers are."""
    kind = "a reduced run" if is_reduced(result) else "the full-size run"
    return f"*From {kind} ({size_text(result)}): `{where}`.*\n"


def summary_lines(result: Mapping[str, Any]) -> list[str]:
    """The notebook's printed summary (3 significant digits, the engine's words)."""
    lines = [f"size: {size_text(result)}"]
    for exp in ("sinusoid", "curvature"):
        for key, per in result["comparisons"][exp].items():
            st = result["explanation"][exp][key]
            for vid, c in per.items():
                word = st["statuses"].get(vid, {}).get("status", "baseline")
                lines.append(f"{exp} {key} {vid}: {stable(c['diff'])} {Relation(c['relation'])}"
                             f" ({word})")
            ans = st["answer"]
            lines.append(f"{exp} {key} answer: {ans['kind']}: "
                         + (", ".join(ans["factors"]) or "-"))
    for exp in ("sinusoid", "curvature"):
        s = _split_of(result, exp, "C3-C1")
        if s["share_before"] is not None:
            lines.append(f"{exp} C3-C1 share before {s['t_s']:g} s: "
                         f"{stable(100 * s['share_before'])} %")
    lines.append(f"lifted limits reached: {len(result['lifts'])}")
    return lines

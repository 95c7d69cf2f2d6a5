"""The explanation study "Why C3 does not win": which factor makes C3 cost more than C1.

On the primary robot C3 costs more than C1 (believed-pose cost, eq. 23), on the sinusoid
and on the circles.  The study, declared in ``data/paper/why_c3.json``
(:func:`wmrcore.paper.why_c3_declaration`) before anything here was computed, removes one
factor at a time (:mod:`wmrcore.studies.why_c3_runs`: the gains re-tuned on the robot,
the plant, the rotational acceleration and the speed limits, the start on the
reference, the odometry) and judges each counterfactual by the declared rule
(:mod:`wmrcore.studies.why_c3_rule`); it splits the baseline's difference over time and
marks where the firmware's limits bind (:mod:`wmrcore.studies.why_c3_accrual`).  The
book's text is :mod:`wmrcore.studies.why_c3_report`.

:func:`why_c3_study` runs everything and returns the JSON-ready result the notebook
``study_why_c3`` stores (``study_why_c3.json``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import metrics, paper
from ..validation import check_int_at_least
from .why_c3_accrual import accrual as accrual_curve
from .why_c3_accrual import cumulative_difference, parts, split
from .why_c3_rule import answer, compare_pair, explain, v3_rule
from .why_c3_runs import (
    EXPERIMENTS,
    LIMIT_RUNS,
    PRIMARY,
    experiment_cases,
    run_all,
    variants,
)

__all__ = ["why_c3_study", "pair_key"]


def pair_key(pair: Sequence[str]) -> str:
    """``"C3-C1"``: the key of a pair ``(a, b)`` (``a − b``) in the result."""
    return f"{pair[0]}-{pair[1]}"


def why_c3_study(gains: Mapping[str, Mapping[str, Any]], *, ensemble: int = 20,
          controllers: Sequence[str] = ("C1", "C2", "C3", "C6"),
          plants: Sequence[str] = ("kinematic", "mobilesim", "pioneer", "mujoco"),
          radii: Sequence[float] | None = None,
          decl: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Run the declared study and judge it by the declared rule.

    Parameters
    ----------
    gains : mapping
        ``{"mce": {controller: gains}, "mce_grid_pioneer": {controller: gains}}``: the MCE
        gains and the gains re-tuned on the primary robot
        (:func:`~wmrcore.studies.why_c3_runs.retuned_gains`).
    ensemble : int
        Odometry-noise members ``0 … ensemble−1`` (≥ 2: an interval needs two pairs; the
        verdicts' size is 20).
    controllers : sequence of str
        Among C1–C6; the pairs of the declaration whose two controllers are both here are
        compared (C1 and C3 at least).
    plants : sequence of str
        The plants whose counterfactuals run (``"pioneer"`` required; ``"mujoco"`` costs
        about 50 s of one core per controller at 20 members).
    radii : sequence of float, optional
        The circles of the curvature test (default all three, as the verdicts; a reduced
        run may take fewer, and its "sum" is then the sum over those).
    decl : mapping, optional
        The declaration (default :func:`wmrcore.paper.why_c3_declaration`).

    Returns
    -------
    dict
        JSON-ready: ``params``, ``variants``, ``costs`` (per run, experiment, case and
        controller: the members' believed-pose costs and steady-state RMS, the largest
        commands), ``comparisons`` and ``explanation`` (per experiment and pair),
        ``steady`` (C2 − C1 of the steady-state RMS), ``accrual`` (the time split),
        ``limits`` and ``approach`` (the deterministic runs' limit intervals and the
        sinusoid's first seconds), ``physics_means``, ``lifts`` (lifted limits reached).

    Raises
    ------
    ValueError
        On a bad parameter (naming it and its range), before any simulation.
    """
    d = decl if decl is not None else paper.why_c3_declaration()
    n = check_int_at_least("ensemble", ensemble, 2)
    ctrls = list(dict.fromkeys(controllers))
    bad = [c for c in ctrls if c not in paper.CONTROLLERS]
    if bad or not {"C1", "C3"} <= set(ctrls):
        raise ValueError(f"controllers must include C1 and C3 and be among "
                         f"{', '.join(paper.CONTROLLERS)}, got {list(controllers)!r}")
    vs = variants(plants, d)
    circles = [c for c, *_ in experiment_cases("curvature", radii)]
    for key in sorted({v.gains for v in vs}):
        need = paper.CONTROLLERS if key == "mce" and "mujoco" in plants else ctrls
        missing = [c for c in need if c not in gains.get(key, {})]
        if missing:
            raise ValueError(f"gains[{key!r}] lacks {', '.join(missing)}")
    v3 = paper.claims_registry()["criteria_v3"]
    t_s = float(v3["steady_state"]["t_start"])
    rule = v3_rule()
    runs, durations = run_all(vs, gains, ctrls, n, t_s, radii)
    return _assemble(runs, durations, vs, ctrls, n, plants, d, rule, t_s, v3, circles)


def _pairs(controllers: Sequence[str], decl: Mapping[str, Any]) -> list[tuple[str, str]]:
    return [tuple(p) for p in decl["quantity"]["pairs"]
            if p[0] in controllers and p[1] in controllers]


def _summed(runs: Mapping[str, Any], vid: str, cases: Sequence[str], ctrl: str,
            what: str = "cost") -> list[float]:
    cols = [runs[vid][c][ctrl][what] for c in cases]
    return [math.fsum(x) for x in zip(*cols, strict=True)]


def _assemble(runs, durations, vs, ctrls, n, plants, d, rule, t_s, v3, circles
              ) -> dict[str, Any]:
    cases = {"sinusoid": ["all"], "curvature": list(circles)}
    durations["curvature"]["sum"] = math.fsum(durations["curvature"][c] for c in circles)
    for vid in runs:
        on = set.intersection(*(set(runs[vid][c]) for c in circles))
        runs[vid]["sum"] = {ctrl: {"cost": _summed(runs, vid, circles, ctrl)}
                            for ctrl in sorted(on)}
    against = {v.id: v.against for v in vs if v.against}
    order = [v.id for v in vs if v.against]
    pairs = _pairs(ctrls, d)
    comparisons: dict[str, Any] = {}
    explanation: dict[str, Any] = {}
    for exp, case in EXPERIMENTS.items():
        comparisons[exp], explanation[exp] = {}, {}
        for a, b in pairs:
            comps = {v.id: compare_pair(runs[v.id][case][a]["cost"], runs[v.id][case][b]["cost"],
                                        a, b, duration=durations[exp][case], rule=rule)
                     for v in vs}
            st = explain(comps, against)
            comparisons[exp][pair_key((a, b))] = {k: c.as_dict() for k, c in comps.items()}
            explanation[exp][pair_key((a, b))] = {
                "statuses": {k: {**s, "status": str(s["status"]),
                                 "relation": str(s["relation"]),
                                 "baseline_relation": str(s["baseline_relation"])}
                             for k, s in st.items()},
                "answer": answer(st, order)}
    result = {
        "params": {"ensemble": n, "controllers": ctrls, "plants": list(plants),
                   "circles": list(circles),
                   "pairs": [list(p) for p in pairs], "t_s": t_s,
                   "tube_radius": float(v3["steady_state"]["tube_radius"]),
                   "rule": rule.as_dict(), "durations": durations,
                   "declaration": {"file": "data/paper/why_c3.json", "written": d["written"],
                                   "revisions": d["revisions"]}},
        "variants": [{"id": v.id, "factor": v.factor, "label": v.label, "against": v.against,
                      "plant": v.plant, "odometry": v.odometry, "gains": v.gains,
                      "start": v.start, "options": v.options,
                      "size": n if v.odometry else 1} for v in vs],
        "comparisons": comparisons, "explanation": explanation,
        "steady": _steady(runs, vs, ctrls, d, against, order, rule, cases),
        "accrual": _accrual(runs[PRIMARY], pairs, t_s, rule.level, cases),
        "limits": {v.id: {case: {c: r["limits"] for c, r in per.items()}
                          for case, per in runs[v.id].items() if case != "sum"}
                   for v in vs if v.id in LIMIT_RUNS},
        "approach": _approach(runs, float(v3["steady_state"]["tube_radius"]), t_s),
        "physics_means": ({c: float(np.mean(r["cost"])) for c, r in
                           runs["plant_mujoco"]["all"].items()} if "plant_mujoco" in runs
                          else None),
        "lifts": _lifts(runs, vs, d),
        "costs": {vid: {case: {c: {k: x for k, x in r.items()
                                   if not k.startswith("_") and k != "limits"}
                               for c, r in per.items()} for case, per in cases.items()}
                  for vid, cases in runs.items()},
    }
    return result


def _steady(runs, vs, ctrls, d, against, order, rule, cases) -> dict[str, Any] | None:
    a, b = d["steady_state"]["pair"]
    if a not in ctrls or b not in ctrls:
        return None
    out = {}
    for exp in EXPERIMENTS:
        for case in cases[exp]:
            comps = {v.id: compare_pair(runs[v.id][case][a]["rms_ss"],
                                        runs[v.id][case][b]["rms_ss"], a, b, scale="rms",
                                        rule=rule) for v in vs}
            st = explain(comps, against)
            out[f"{exp}/{case}"] = {
                "comparisons": {k: c.as_dict() for k, c in comps.items()},
                "statuses": {k: {**s, "status": str(s["status"]), "relation": str(s["relation"]),
                                 "baseline_relation": str(s["baseline_relation"])}
                             for k, s in st.items()},
                "answer": answer(st, order)}
    return out


def _accrual(primary, pairs, t_s: float, level: float, cases) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for exp in EXPERIMENTS:
        out[exp] = {}
        for a, b in pairs:
            per, before, total = {}, [], []
            for case in cases[exp]:
                ra, rb = primary[case][a], primary[case][b]
                t = ra["_t"]
                D = cumulative_difference(ra["_g"], rb["_g"], float(t[1] - t[0]))
                per[case] = {"curve": accrual_curve(t, D, level),
                             "split": split(t, D, t_s, level)}
                before.append(np.array([np.interp(t_s, t, col) for col in D.T]))
                total.append(D[-1])
            entry: dict[str, Any] = {"cases": per}
            if exp == "curvature":
                entry["sum"] = parts(np.sum(before, axis=0), np.sum(total, axis=0), t_s, level)
            out[exp][pair_key((a, b))] = entry
    return out


def _approach(runs, tube: float, t_s: float) -> dict[str, Any] | None:
    """The sinusoid's first seconds in the primary robot's odometry-off run."""
    if "odometry_off" not in runs:
        return None
    per = runs["odometry_off"]["all"]
    entries = {}
    for c in ("C1", "C3"):
        p = per[c]["_path"]
        ex_ = p["ref_x"] - p["x"]
        ey_ = p["ref_y"] - p["y"]
        entries[c] = float(metrics.tube_entry(p["t"], ex_, ey_, tube)[0])
    t_end = t_s if not all(math.isfinite(x) for x in entries.values()) else \
        float(math.ceil(max(entries.values()) - 1e-9))
    out = {"t_end": t_end, "tube_entry": entries, "controllers": {}}
    for c in ("C1", "C3"):
        p = per[c]["_path"]
        k = int(np.searchsorted(p["t"], t_end + 1e-9))
        out["controllers"][c] = {"t": p["t"][:k].tolist(), "x": p["x"][:k].tolist(),
                                 "y": p["y"][:k].tolist(),
                                 "u": p["u"][:k].tolist(), "r": p["r"][:k].tolist(),
                                 "limits": per[c]["limits"]}
        out["reference"] = {"x": p["ref_x"][:k].tolist(), "y": p["ref_y"][:k].tolist()}
    return out


def _lifts(runs, vs, d) -> list[dict[str, Any]]:
    """Lifted velocity limits that a command reached (a lift that did not lift)."""
    out = []
    for v in vs:
        for name, i in (("max_speed", 0), ("max_turn_rate", 1)):
            if name not in v.options:
                continue
            for case, per in runs[v.id].items():
                for c, r in per.items():
                    if "max_command" in r and r["max_command"][i] >= v.options[name]:
                        out.append({"run": v.id, "case": case, "controller": c, "limit": name})
    return out

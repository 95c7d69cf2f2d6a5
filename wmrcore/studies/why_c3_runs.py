"""The runs of the explanation study "Why C3 does not win": one factor removed at a time.

:func:`variants` turns the declaration (``data/paper/why_c3.json``,
:func:`wmrcore.paper.why_c3_declaration`) into runs (:class:`Variant`): the baseline
(the experiments as the verdicts ran them) and each counterfactual, with its plant, its
options (the limits resolved to numbers), its gains and its start.  :func:`run_all` runs
them on both experiments (:func:`experiment_cases`: the sinusoid and each circle, as
:func:`~wmrcore.experiments.run_sinusoid` and :func:`~wmrcore.experiments.run_curvature`
run them), each a paired run with the experiments' own odometry-noise members
(:mod:`wmrcore.seeds`: member ``m`` has the same noise for every controller and every
run), dead reckoning without the EKF as the cost tables' ensemble; on a plant without
odometry one deterministic run.  Runs that share a plant and its options are one batch
(:func:`wmrcore.simulate`, one trial per run and member).  The study that judges them is
:mod:`wmrcore.studies.why_c3`.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import metrics, paper, references, seeds
from ..controllers import get
from ..experiments.gains import named_gains
from ..experiments.runner import radius_key, run_curvature, run_sinusoid
from ..plants import parameters
from ..progress import progress
from ..simulate import simulate
from .why_c3_accrual import LIMIT_KINDS, binding, integrand, limit_intervals

__all__ = ["Variant", "EXPERIMENTS", "PRIMARY", "GRID_CELL", "LIMIT_RUNS", "SIX_ON",
           "variants", "retuned_gains", "experiment_cases", "run_all"]

#: The two experiments and the case of each that the verdicts read.
EXPERIMENTS: dict[str, str] = {"sinusoid": "all", "curvature": "sum"}
#: The baseline run (the experiments as the verdicts ran them).
PRIMARY = "primary"
#: The cell of the MCE grid whose gains the ``gains`` counterfactual uses.
GRID_CELL = ("Section 5.1 (0, 0, 0)", "pioneer")
#: Options that the MobileSim-like plant takes per trial (one batch for several runs).
_PER_TRIAL = ("trans_accel", "trans_decel", "rot_accel", "rot_decel")
#: The deterministic runs whose firmware-limit intervals are reported (the declaration's
#: ``limits``): the primary robot with odometry off, and the MobileSim-like plant.
LIMIT_RUNS = ("odometry_off", "plant_mobilesim")
#: Where all six controllers run (so the physics robot's six means can be stated).
SIX_ON = ("plant_mujoco", "sinusoid")


def _default(func: Any, name: str) -> Any:
    return inspect.signature(func).parameters[name].default


@dataclass(frozen=True)
class Variant:
    """One run of the study: the baseline or a counterfactual of the declaration.

    Attributes
    ----------
    id, factor, label, against : str
        The declaration's id, factor, label and the run it is set against ("" for the
        baseline).
    plant : str
    odometry : bool
        Odometry on (the ensemble members) or off (one deterministic run).
    gains : str
        ``"mce"`` (the MCE gains, ``mce_best.json``) or ``"mce_grid_pioneer"``.
    start : str
        ``"origin"`` (the experiments' start) or ``"aligned"`` (on the reference).
    options : dict
        Plant options (limits resolved to numbers).
    """

    id: str
    factor: str
    label: str
    against: str
    plant: str
    odometry: bool
    gains: str
    start: str
    options: dict[str, Any] = field(default_factory=dict)

    def plant_options(self) -> dict[str, Any]:
        """The options of :func:`wmrcore.simulate` for this run's plant."""
        opts = dict(self.options)
        if self.plant == "mujoco":
            from ..maps import physics

            sec = physics.declaration()["study"]
            nominal = physics.Cell(0.0, float(next(iter(sec["friction"]))),
                                   int(sec["latency"][0]))
            opts = {**nominal.plant_options(), **opts}
            if not self.odometry:
                for k in ("odometry", "ekf"):
                    opts.pop(k, None)
        elif self.odometry:
            opts["odometry"] = True
        if self.odometry:
            opts["ekf"] = False          # the ensemble: dead reckoning, the EKF's mean
        return opts

    def group(self) -> tuple[Any, ...]:
        """Runs with the same group share one batch."""
        shared = {k: v for k, v in self.plant_options().items()
                  if not (self.plant == "mobilesim" and k in _PER_TRIAL)}
        return (self.plant, self.odometry, repr(sorted(shared.items())))


def _option(name: str, value: Any, factor: float) -> Any:
    if value == "inf":
        return math.inf
    if value == "lifted":
        return factor * parameters.limits()[name]
    return value


def variants(plants: Sequence[str] = ("kinematic", "mobilesim", "pioneer", "mujoco"),
             decl: Mapping[str, Any] | None = None) -> list[Variant]:
    """The baseline and the declared counterfactuals whose plant is in ``plants``.

    Raises
    ------
    ValueError
        If ``plants`` lacks ``"pioneer"`` (the primary robot) or names an unknown plant.
    """
    d = decl if decl is not None else paper.why_c3_declaration()
    known = {"kinematic", "mobilesim", "pioneer", "mujoco"}
    bad = [p for p in plants if p not in known]
    if bad or "pioneer" not in plants:
        raise ValueError(f"plants must include 'pioneer' and be among {', '.join(sorted(known))}"
                         f", got {list(plants)!r}")
    k = float(d["settings"]["lifted_speed_factor"])
    out = [Variant(PRIMARY, "", "primary robot (as the verdicts)", "", "pioneer", True, "mce",
                   "origin")]
    for cf in d["counterfactuals"]:
        if cf["plant"] not in plants:
            continue
        opts = {n: _option(n, v, k) for n, v in cf.get("options", {}).items()}
        out.append(Variant(cf["id"], cf["factor"], cf["label"], cf["against"], cf["plant"],
                           bool(cf["odometry"]), cf["gains"], cf["start"], opts))
    return out


def retuned_gains(grid: Mapping[str, Any], cell: tuple[str, str] = GRID_CELL
                  ) -> dict[str, dict[str, float]]:
    """Each controller's arg-min gains in one cell of the MCE grid
    (:func:`wmrcore.maps.mce_grid`'s result, ``map_mce_grid.json``).

    Raises
    ------
    ValueError
        If the grid has no such cell (the default-size grid has no ``pioneer``: the
        gains counterfactual needs the full-size grid).
    """
    for c in grid.get("cells", []):
        if (c.get("pose"), c.get("plant")) == tuple(cell):
            return {k: dict(v["gains"]) for k, v in c["minima"].items()}
    raise ValueError(f"the MCE grid has no cell (pose {cell[0]!r}, plant {cell[1]!r}); the "
                     "gains counterfactual reads the full-size grid "
                     "(notebooks/params/map_mce_grid.full.yaml)")


def experiment_cases(experiment: str, radii: Sequence[float] | None = None
                     ) -> list[tuple[str, Any, float, int]]:
    """``(case, reference, t_f, seed)`` of each run of an experiment, as
    :func:`~wmrcore.experiments.run_sinusoid` / :func:`~wmrcore.experiments.run_curvature`
    run them with their defaults (``radii``: a subset of the circles, default all three).

    Raises
    ------
    ValueError
        On an unknown experiment, or a radius that is not one of the experiments' circles.
    """
    if experiment == "sinusoid":
        return [("all", references.sinusoid(), float(_default(run_sinusoid, "tf")),
                 int(_default(run_sinusoid, "seed")))]
    if experiment != "curvature":
        raise ValueError(f"experiment must be one of {', '.join(EXPERIMENTS)}, got "
                         f"{experiment!r}")
    known = [float(R) for R in _default(run_curvature, "radii")]
    chosen = known if radii is None else [float(R) for R in radii]
    if not chosen or any(R not in known for R in chosen) or len(set(chosen)) < len(chosen):
        raise ValueError(f"radii must be distinct circles of the experiments "
                         f"({', '.join(f'{R:g}' for R in known)} m), got {radii!r}")
    out = []
    for R in (R for R in known if R in chosen):
        ref = references.circle(R, start=tuple(_default(run_curvature, "start")),
                                speed=float(_default(run_curvature, "speed")))
        out.append((radius_key(R), ref, float(ref.duration),
                    int(_default(run_curvature, "seed"))))
    return out


def _start(v: Variant, ref: Any) -> tuple[float, float, float]:
    if v.start == "aligned":
        s = ref.sample([0.0])
        return (float(s.x[0]), float(s.y[0]), float(s.psi[0]))
    return tuple(float(x) for x in _default(run_sinusoid, "x0"))


def _batch(ctrl: str, vs: Sequence[Variant], gains: Mapping[str, Any], ref: Any, tf: float,
           experiment: str, case: str, seed: int, n: int):
    """One simulate call for the runs ``vs`` (one group): ``(result, slices)``."""
    names = get(ctrl).gain_names
    rows, x0, members, slices, per = [], [], [], {}, {k: [] for k in _PER_TRIAL}
    lim = parameters.limits()
    for v in vs:
        m = n if v.odometry else 1
        g = list(named_gains(names, gains[v.gains][ctrl], ctrl).values())
        slices[v.id] = slice(len(rows), len(rows) + m)
        rows += [g] * m
        x0 += [_start(v, ref)] * m
        members += list(range(m)) if v.odometry else [0]
        for k in _PER_TRIAL:
            per[k] += [v.options.get(k, lim[k])] * m
    opts = vs[0].plant_options()
    if vs[0].plant == "mobilesim" and len(vs) > 1:
        opts.update({k: np.array(per[k], dtype=float) for k in _PER_TRIAL})
    res = simulate(ctrl, np.array(rows), ref, plant=vs[0].plant, T=0.1, tf=tf,
                   x0=np.array(x0), seed=seeds.noise_streams(seed, experiment, case, members),
                   **opts)
    return res, slices


def _limits_of(v: Variant) -> dict[str, float]:
    lim = parameters.limits()
    lim.update({k: float(x) for k, x in v.options.items() if k in lim})
    return lim


def _record(res: Any, sl: slice, v: Variant, t_s: float, keep: bool) -> dict[str, Any]:
    est = res.estimate if res.estimate is not None else res.pose
    rs = res.reference
    ex_ = rs.x[:, None] - est[:, sl, 0]
    ey_ = rs.y[:, None] - est[:, sl, 1]
    cost = res.cost_estimate if res.cost_estimate is not None else res.cost
    rec = {"cost": [float(x) for x in cost[sl]],
           "rms_ss": [float(x) for x in metrics.steady_rms(res.t, ex_, ey_, t_s)],
           "max_command": [float(np.max(np.abs(res.commands[:, sl, 0]))),
                           float(np.max(np.abs(res.commands[:, sl, 1])))]}
    if keep:
        rec["_g"] = integrand(rs.x, rs.y, est[:, sl])
        rec["_t"] = res.t
    if v.id in LIMIT_RUNS:
        b = binding(res.commands[:, sl.start], _limits_of(v), float(res.params["T"]))
        rec["limits"] = {k: limit_intervals(res.t, b[k]) for k in LIMIT_KINDS}
        rec["_path"] = {"t": res.t, "x": res.pose[:, sl.start, 0], "y": res.pose[:, sl.start, 1],
                        "u": res.commands[:, sl.start, 0], "r": res.commands[:, sl.start, 1],
                        "ref_x": rs.x, "ref_y": rs.y}
    return rec


def run_all(variants_: Sequence[Variant], gains: Mapping[str, Mapping[str, Any]],
            controllers: Sequence[str], ensemble: int, t_s: float,
            radii: Sequence[float] | None = None
            ) -> tuple[dict[str, dict[str, dict[str, Any]]], dict[str, dict[str, float]]]:
    """Run every variant on every case of both experiments (the circles ``radii``).

    Returns
    -------
    runs : dict
        ``{run id: {case: {controller: record}}}``; a record holds ``cost`` (the members'
        believed-pose costs CΦ), ``rms_ss`` (their steady-state RMS over ``t ≥ t_s``),
        ``max_command`` (largest ``|u|``, ``|r|``), for the baseline the integrands
        (``_g``, ``_t``), for :data:`LIMIT_RUNS` the ``limits`` intervals and the run's
        path (``_path``).
    durations : dict
        ``{experiment: {case: t_f}}``.
    """
    runs: dict[str, dict[str, dict[str, Any]]] = {v.id: {} for v in variants_}
    durations: dict[str, dict[str, float]] = {}
    groups: dict[tuple, list[Variant]] = {}
    for v in variants_:
        groups.setdefault(v.group(), []).append(v)
    todo = [(e, c) for e in EXPERIMENTS for c in experiment_cases(e, radii)]
    for exp, (case, ref, tf, seed) in progress(todo, desc="why C3"):
        durations.setdefault(exp, {})[case] = tf
        for grp in groups.values():
            on = list(paper.CONTROLLERS) if (grp[0].id, exp) == SIX_ON else controllers
            for ctrl in on:
                res, sl = _batch(ctrl, grp, gains, ref, tf, exp, case, seed, ensemble)
                for v in grp:
                    runs[v.id].setdefault(case, {})[ctrl] = _record(
                        res, sl[v.id], v, t_s, keep=v.id == PRIMARY)
    return runs, durations

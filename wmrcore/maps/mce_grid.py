"""The MCE over start pose × plant: where Table 1's magnitudes and ordering are reachable.

The paper's MCE (Section 4.2, Table 1) states neither the start pose nor the plant beyond
"MobileSim"; our MCE notebook runs it from the Section 5.1 pose on the MobileSim-like
plant.  :func:`mce_grid` reruns the same MCE — :func:`wmrcore.mce.run`, the MCE's own code
path, with the paper MCE notebook's sinusoid, ``T = 0.1`` s and ``tf = 60`` s — once per
cell of a grid of start poses × plants, with the same seed (hence the same gain draws) in
every cell.  Per cell it records

* each controller's minimum CΦ (eq. 23), its trial, arg-min gains and any gain at the edge;
* the pairwise comparisons of the minima under the criteria's interval rule
  (:class:`wmrcore.outcome.IntervalRule`; one MCE per cell: no interval, so the point
  difference against the margin of 1 % or 1 mm RMS: equal, lower or higher); where two
  controllers met the *same* gain draws (C1–C3 share the box (0, 5)³, :mod:`wmrcore.seeds`),
  the paired comparison over all trials — a statement about the whole box;
* Table 1 beside (:func:`table1_verdict`): whether each of C1–C3's minima is within
  :data:`REACH_FACTOR` of Table 1's value, and the engine's verdict on Table 1's ordering
  C3 < C2 < C1 there (:meth:`~wmrcore.outcome.IntervalRule.chain`).

:func:`start_poses` and :data:`PLANTS` give the default grid: six start poses and four
plants (the unlimited unicycle; velocity limits only — the MobileSim-like plant, every
ramp ``inf``; the MobileSim-like plant; the Pioneer model without odometry).
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .. import mce as _mce
from .. import paper as _paper
from .. import plants as _plants
from .. import store
from ..claims.versions import live_rule
from ..controllers import NAMES as CONTROLLER_NAMES
from ..outcome import IntervalRule, Outcome, Relation, combine
from ..references import sinusoid
from ..validation import check_int_at_least, check_positive

__all__ = ["REACH_FACTOR", "AT_EDGE", "TABLE1_STATUSES", "PLANTS", "start_poses", "GridCell",
           "MCEGrid", "mce_grid", "table1_verdict", "grid_executor"]

#: A minimum "reaches" Table 1's magnitude when ours / paper lies in [1/f, f] with this f:
#: a factor 2 keeps the order of magnitude (Table 1 spans 0.072–0.173, a factor 2.4) while
#: separating it from the minima ≥ 0.89 that the plants with velocity limits give from the
#: Section 5.1 pose.  A parameter of :func:`mce_grid`.
REACH_FACTOR = 2.0

#: A gain "sits at the box edge" above this fraction of its upper bound (as
#: :func:`wmrcore.maps.c4.at_bound`).
AT_EDGE = 0.95

#: A cell's Table 1 status (:meth:`GridCell.table1_status`): the ordering's verdict words
#: are the engine's.
TABLE1_STATUSES: tuple[str, ...] = ("not reachable", *(f"reachable, ordering {o}" for o in (
    Outcome.REPRODUCED, Outcome.UNDECIDED_HERE, Outcome.NOT_REPRODUCED)))

#: The plants of the grid: display key → spec (a plant name, or ``{"plant": name, **opts}``).
PLANTS: dict[str, str | dict[str, Any]] = {
    "kinematic": "kinematic",
    "velocity limits": {"plant": "mobilesim", **dict.fromkeys(
        ("trans_accel", "trans_decel", "rot_accel", "rot_decel"), math.inf)},
    "mobilesim": "mobilesim",
    "pioneer": {"plant": "pioneer", "odometry": False},
}


def start_poses(reference: Any = None) -> dict[str, tuple[float, float, float]]:
    """The six start poses of the grid, display key → ``(x [m], y [m], ψ [rad])``.

    "on reference, aligned" is the reference's point at ``t = 0`` with its heading there
    (``sinusoid().sample([0.0])``: (1 m, 1 m, atan2(ẏ, ẋ) = 0.808 rad)); "on reference,
    heading 0" the same point heading 0; then (0.5, 0.5, 0), (0.75, 0.75, 0), the
    Section 5.1 pose (0, 0, 0) and (0, 0, π/4).

    Parameters
    ----------
    reference : Reference, optional
        The trajectory whose start the first two poses sit on (default: the sinusoid).
    """
    s = (reference if reference is not None else sinusoid()).sample([0.0])
    x, y, psi = float(s.x[0]), float(s.y[0]), float(s.psi[0])
    return {"on reference, aligned": (x, y, psi), "on reference, heading 0": (x, y, 0.0),
            "(0.5, 0.5, 0)": (0.5, 0.5, 0.0), "(0.75, 0.75, 0)": (0.75, 0.75, 0.0),
            "Section 5.1 (0, 0, 0)": (0.0, 0.0, 0.0), "(0, 0, pi/4)": (0.0, 0.0, math.pi / 4)}


def _plant_spec(key: str, spec: Any) -> tuple[str, dict[str, Any]]:
    """Validate one plant spec → (name, options); ValueError naming ``plants``."""
    if isinstance(spec, str):
        name, opts = spec, {}
    elif isinstance(spec, Mapping) and "plant" in spec:
        opts = {k: v for k, v in spec.items() if k != "plant"}
        name = spec["plant"]
        opts = {k: (math.inf if isinstance(v, str) and v in ("inf", "unlimited") else v)
                for k, v in opts.items()}
    else:
        raise ValueError(f"plants[{key!r}] must be a plant name ({', '.join(_plants.NAMES)}) "
                         f"or a mapping {{'plant': name, **options}}, got {spec!r}")
    if name not in _plants.NAMES:
        raise ValueError(f"plants[{key!r}]: unknown plant {name!r}; accepted: "
                         f"{', '.join(_plants.NAMES)}")
    try:
        _plants.make(name, **opts)
    except ValueError as exc:
        raise ValueError(f"plants[{key!r}]: {exc}") from None
    return name, opts


def _named(value: Any, catalogue: Mapping[str, Any], name: str) -> Any:
    """A list of names picks entries of ``catalogue``; a mapping is returned as is."""
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
        bad = [v for v in value if v not in catalogue]
        if bad:
            raise ValueError(f"{name} names {bad}; accepted: {', '.join(catalogue)}")
        return {v: catalogue[v] for v in value}
    return value


def _pose(key: str, pose: Any) -> tuple[float, float, float]:
    try:
        a = np.asarray(pose, dtype=float)
    except (TypeError, ValueError):
        a = np.array([])
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"poses[{key!r}] must be (x [m], y [m], heading [rad]): three "
                         f"finite numbers, got {pose!r}")
    return (float(a[0]), float(a[1]), float(a[2]))


def _check_reach(f: float) -> float:
    if check_positive("reach_factor", f) <= 1.0:
        raise ValueError(f"reach_factor must be > 1 (accepted range (1, inf)), got {f}")
    return float(f)


def table1_verdict(minima: Mapping[str, float], *, duration: float,
                   reach_factor: float = REACH_FACTOR,
                   rule: IntervalRule | None = None) -> dict[str, Any] | None:
    """Table 1 beside one cell's minima: magnitudes reachable? ordering C3 < C2 < C1?

    Parameters
    ----------
    minima : mapping
        ``{controller: minimum CΦ}``; must hold C1, C2 and C3 (else None is returned).
    duration : float
        ``tf`` of the cost [s] (the rule's RMS floor: RMS = sqrt(2 CΦ / tf)).
    reach_factor : float
        A minimum reaches Table 1's value when ours / paper ∈ [1/f, f] (f > 1).
    rule : IntervalRule, optional
        Default: the criteria's (:func:`wmrcore.claims.live_rule`).

    Returns
    -------
    dict or None
        ``ratios`` {c: ours / paper}, ``reachable`` {c: bool}, ``all_reachable``,
        ``ordering``: the engine's verdict word (an :class:`~wmrcore.outcome.Outcome`) on
        the chain; ``comparisons``: the two :class:`~wmrcore.outcome.Comparison` as dicts.
    """
    rule = live_rule() if rule is None else rule
    reach_factor = _check_reach(reach_factor)
    order = _paper.INTERPOLATION[::-1]                       # ("C3", "C2", "C1")
    if not all(c in minima for c in order):
        return None
    t1 = _paper.table1()
    ratios = {c: float(minima[c]) / float(t1.cost[c]) for c in order}
    reach = {c: bool(1.0 / reach_factor <= r <= reach_factor) for c, r in ratios.items()}
    verdict, comps = rule.chain({c: [minima[c]] for c in order}, order, duration=duration)
    return {"ratios": ratios, "reachable": reach, "all_reachable": all(reach.values()),
            "ordering": verdict, "comparisons": [c.as_dict() for c in comps]}


@dataclass
class GridCell:
    """One MCE of the grid (one start pose, one plant).

    Attributes
    ----------
    pose, plant : str
        Display keys of :attr:`MCEGrid.poses` / :attr:`MCEGrid.plants`.
    minima : dict
        ``{controller: {"cost", "trial", "gains", "at_edge", "median"}}`` (``at_edge``:
        gain names above :data:`AT_EDGE` of their upper bound).
    verdicts : list of dict
        :class:`~wmrcore.outcome.Comparison` of the minima, every pair ``(b, a)`` with
        ``a`` first (no interval); ``paired``: over all trials, where the gain draws are
        shared.
    paired : list of dict
    lowest : str
        The controller with the smallest minimum.
    lowest_verdict : str
        The engine's verdict (an :class:`~wmrcore.outcome.Outcome` word) on "``lowest``
        is the lowest" (:meth:`~wmrcore.outcome.IntervalRule.lowest` on the minima):
        reproduced, or not reproduced when another minimum is equal to it.
    equal : list of str
        Controllers whose minimum the rule finds equal to ``lowest``'s.
    table1 : dict or None
        :func:`table1_verdict` on the minima, and ``ordering_paired``: the same chain
        over all trials (paired, with intervals).
    """

    pose: str
    plant: str
    minima: dict[str, dict[str, Any]]
    verdicts: list[dict[str, Any]]
    paired: list[dict[str, Any]]
    lowest: str
    lowest_verdict: str
    equal: list[str]
    table1: dict[str, Any] | None

    @property
    def lowest_decided(self) -> bool:
        """One controller's minimum is the lowest, every other decided above it."""
        return Outcome(self.lowest_verdict) == Outcome.REPRODUCED

    def min_cost(self, controller: str) -> float:
        """The controller's minimum CΦ in this cell."""
        return float(self.minima[controller]["cost"])

    def verdict(self, a: str, b: str, *, paired: bool = False) -> dict[str, Any]:
        """The stored comparison of ``a`` against ``b`` (``a`` the later controller)."""
        for v in (self.paired if paired else self.verdicts):
            if (v["a"], v["b"]) == (a, b):
                return v
        raise ValueError(f"no {'paired ' if paired else ''}comparison {a} vs {b} in cell "
                         f"({self.pose}, {self.plant})")

    def table1_status(self) -> str:
        """One of :data:`TABLE1_STATUSES`: Table 1's magnitudes reachable here (every
        C1–C3 minimum within the reach factor), and if so the ordering's verdict."""
        t1 = self.table1
        if not t1 or not t1["all_reachable"]:
            return TABLE1_STATUSES[0]
        return f"reachable, ordering {Outcome(t1['ordering'])}"

    def as_dict(self) -> dict[str, Any]:
        return store.to_jsonable(asdict(self))


@dataclass
class MCEGrid:
    """The MCE minima and their comparisons over start pose × plant.

    Attributes
    ----------
    controllers : tuple of str
    poses : dict
        Display key → ``(x, y, ψ)`` [m, m, rad].
    plants : dict
        Display key → spec (``{"plant": name, **options}``; ``inf`` stored as "inf").
    cells : dict
        ``(pose, plant)`` → :class:`GridCell`.
    params : dict
        Everything that produced the grid (n_trials, seed, reference, T, tf, rule ...).
    """

    controllers: tuple[str, ...]
    poses: dict[str, tuple[float, float, float]]
    plants: dict[str, dict[str, Any]]
    cells: dict[tuple[str, str], GridCell]
    params: dict[str, Any] = field(default_factory=dict)

    def cell(self, pose: str, plant: str) -> GridCell:
        if (pose, plant) not in self.cells:
            raise ValueError(f"no cell ({pose!r}, {plant!r}); poses: {', '.join(self.poses)};"
                             f" plants: {', '.join(self.plants)}")
        return self.cells[(pose, plant)]

    def rows(self) -> list[dict[str, Any]]:
        """One dict per cell and controller: pose, plant, controller, cost, trial, gains,
        Table 1 ratio (C1–C3), whether it is the cell's lowest."""
        out = []
        for (p, q), cell in self.cells.items():
            for c in self.controllers:
                m = cell.minima[c]
                t1 = cell.table1["ratios"].get(c) if cell.table1 else None
                out.append({"pose": p, "plant": q, "controller": c, "cost": float(m["cost"]),
                            "trial": int(m["trial"]), **m["gains"], "table1_ratio": t1,
                            "lowest": c == cell.lowest, "equal_to_lowest": c in cell.equal})
        return out

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (see :meth:`from_json`)."""
        return store.to_jsonable({
            "controllers": list(self.controllers),
            "poses": {k: list(v) for k, v in self.poses.items()},
            "plants": self.plants, "cells": [c.as_dict() for c in self.cells.values()],
            "params": self.params})

    @classmethod
    def from_json(cls, obj: Mapping[str, Any]) -> MCEGrid:
        """Rebuild a grid from :meth:`to_json` output."""
        cells = {}
        for d in obj["cells"]:
            cell = GridCell(**{k: d[k] for k in GridCell.__dataclass_fields__})
            cells[(cell.pose, cell.plant)] = cell
        return cls(tuple(obj["controllers"]),
                   {k: tuple(float(x) for x in v) for k, v in obj["poses"].items()},
                   {k: dict(v) for k, v in obj["plants"].items()}, cells,
                   dict(obj.get("params", {})))


def _cell(res: _mce.MCEResult, pose: str, plant: str, tf: float, rule: IntervalRule,
          reach_factor: float) -> GridCell:
    ctrls = res.controllers
    minima = {}
    for c in ctrls:
        i = res.best_trial(c)
        high = res.bounds[c][:, 1]
        gains = res.best_gains(c)
        minima[c] = {"cost": res.min_cost(c), "trial": i, "gains": gains,
                     "at_edge": [g for g, h in zip(res.gain_names[c], high, strict=True)
                                 if gains[g] > AT_EDGE * h],
                     "median": float(np.median(res.costs[c]))}
    verdicts, paired = [], {}
    for a, b in itertools.combinations(ctrls, 2):
        verdicts.append(rule.compare([minima[b]["cost"]], [minima[a]["cost"]], a=b, b=a,
                                     duration=tf).as_dict())
        if res.gains[a].shape == res.gains[b].shape and np.array_equal(res.gains[a],
                                                                       res.gains[b]):
            # the same gain draws: trial i of a and of b is a pair
            paired[(b, a)] = rule.compare(res.costs[b], res.costs[a], a=b, b=a, duration=tf)
    values = {c: [minima[c]["cost"]] for c in ctrls}
    low = min(ctrls, key=lambda c: minima[c]["cost"])
    if len(ctrls) > 1:
        verdict, comps = rule.lowest(values, low, duration=tf)
        equal = [c.b for c in comps if c.relation == Relation.EQUAL]
    else:                                   # one controller: the engine's vacuous verdict
        verdict, equal = rule.standing(values, duration=tf).outcome, []
    t1 = table1_verdict({c: minima[c]["cost"] for c in ctrls}, duration=tf,
                        reach_factor=reach_factor, rule=rule)
    if t1 is not None:
        order = _paper.INTERPOLATION[::-1]
        chain = [paired.get(ab) for ab in zip(order, order[1:], strict=False)]
        t1["ordering_paired"] = (None if None in chain else
                                 combine([c.relation for c in chain], want=Relation.LOWER))
    return GridCell(pose, plant, minima, verdicts, [c.as_dict() for c in paired.values()],
                    low, verdict, equal, t1)


def mce_grid(poses: Mapping[str, Sequence[float]] | None = None,
             plants: Mapping[str, Any] | None = None,
             controllers: Sequence[str] = _paper.CONTROLLERS, n_trials: int = _mce.N_PAPER,
             seed: int = 1, executor: Any = None, *, reference: Any = "sinusoid",
             T: float = 0.1, tf: float = 60.0, bounds: Mapping[str, Any] | None = None,
             chunk_size: int = _mce.DEFAULT_CHUNK, reach_factor: float = REACH_FACTOR,
             rule: IntervalRule | None = None, progress: bool | None = None
             ) -> MCEGrid:
    """One MCE (:func:`wmrcore.mce.run`) per (start pose, plant) cell, with verdicts.

    Every cell uses the same seed, hence the same gain draws (keyed by the gain box,
    :func:`wmrcore.seeds.gain_sequence`): the cells differ only through the pose and the
    plant.

    Parameters
    ----------
    poses : mapping or list of str, optional
        Display key → ``(x [m], y [m], ψ [rad])``, or keys of :func:`start_poses`
        (default: all of them).
    plants : mapping or list of str, optional
        Display key → plant name or ``{"plant": name, **options}`` (``"inf"`` accepted for
        ``inf``), or keys of :data:`PLANTS` (default: all of them).
    controllers : sequence of str
        Controllers among C1–C6 (default all six).
    n_trials, seed, executor, reference, T, tf, bounds, chunk_size, progress
        As :func:`wmrcore.mce.run` (defaults: the paper MCE notebook's 1,000 trials,
        sinusoid, 0.1 s, 60 s).
    reach_factor : float
        See :func:`table1_verdict`.
    rule : IntervalRule, optional
        Default: the criteria's (:func:`wmrcore.claims.live_rule`: 1 %, 1 mm, 95 %).

    Returns
    -------
    MCEGrid

    Raises
    ------
    ValueError
        On a malformed pose, an unknown plant or plant option, an unknown controller, or
        another bad MCE setting — before any simulation.
    """
    poses = start_poses() if poses is None else _named(poses, start_poses(), "poses")
    plants = PLANTS if plants is None else _named(plants, PLANTS, "plants")
    for name, m in (("poses", poses), ("plants", plants)):
        if not isinstance(m, Mapping) or not m:
            raise ValueError(f"{name} must be a non-empty mapping {{name: value}}, got {m!r}")
    P = {str(k): _pose(str(k), v) for k, v in poses.items()}
    Q = {str(k): _plant_spec(str(k), v) for k, v in plants.items()}
    ctrls = (controllers,) if isinstance(controllers, str) else tuple(controllers)
    if not ctrls or not set(ctrls) <= set(CONTROLLER_NAMES) or len(set(ctrls)) < len(ctrls):
        raise ValueError(f"controllers must name distinct controllers among "
                         f"{', '.join(CONTROLLER_NAMES)}, got {list(ctrls)}")
    tf = check_positive("tf", tf)
    reach_factor = _check_reach(reach_factor)
    rule = live_rule() if rule is None else rule
    # shared settings (n_trials, seed, T, bounds ...): the first mce.run checks them first
    kw = {"n_trials": n_trials, "seed": seed, "reference": reference, "T": T, "tf": tf,
          "bounds": bounds, "chunk_size": chunk_size, "progress": progress}
    cells: dict[tuple[str, str], GridCell] = {}
    run_params: dict[str, Any] = {}
    for p, x0 in P.items():
        for q, (name, opts) in Q.items():
            res = _mce.run(ctrls, plant=name, x0=x0, executor=executor, **kw, **opts)
            cells[(p, q)] = _cell(res, p, q, tf, rule, reach_factor)
            run_params = res.params
    params = {k: v for k, v in run_params.items()
              if k not in ("plant", "plant_options", "x0")}
    params.update({"grid": "MCE over start pose x plant (wmrcore.maps.mce_grid)",
                   "poses": {k: list(v) for k, v in P.items()},
                   "plants": {k: {"plant": n, **o} for k, (n, o) in Q.items()},
                   "interval_rule": rule.as_dict(), "reach_factor": reach_factor,
                   "at_edge": AT_EDGE, "chunk_size": chunk_size,
                   "table1": {c: float(v) for c, v in _paper.table1().cost.items()}})
    return MCEGrid(ctrls, P, store.to_jsonable(params["plants"]), cells,
                   store.to_jsonable(params))


@contextlib.contextmanager
def grid_executor(kind: str | None = None, n_workers: int = 2) -> Iterator[Any]:
    """The executor a notebook asks for: ``None`` (in-process) or ``"dask"``.

    ``"dask"`` starts a ``dask.distributed`` ``LocalCluster`` (``n_workers`` processes,
    one thread each, no dashboard) and yields its ``Client``; both are closed on exit.
    """
    if kind is None:
        yield None
        return
    if kind != "dask":
        raise ValueError(f"executor must be None or 'dask', got {kind!r}")
    n_workers = check_int_at_least("n_workers", n_workers, 1)
    import distributed

    with distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                  processes=True, dashboard_address=None,
                                  silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        yield client

"""Section 5 on the physics robot: the physics reading of the claims and where it holds.

The *physics reading* of a Section 5 claim (declared in ``data/paper/claims.json``,
``criteria_v3.physics_reading``, before any physics verdict was computed) is the verdict
of the same criteria-v3 instance — the same kind class and interval rule — on the long
cost tables of the same experiments (the sinusoid, one lap of each circle; the same gain
set, seeds and odometry model) run on ``plant="mujoco"``
(:mod:`wmrcore.plants.mujoco_plant`).

A :class:`Cell` is one robot of the robustness study: the calibration mismatch ``m``
(the firmware's calibrated effective track ``b_cal = (1 + m)·b_robot``, ``b_robot`` the
robot's own, ``(1 + (a/c)²)·2c``), the floor friction ``μ`` and the command latency
``L`` (control cycles).  :func:`run_cell` runs both experiments on it and judges the
declared claims; :func:`study` does so for every cell of a grid (optionally in worker
processes: each cell is independent and deterministic, so the result does not depend on
the number of workers).

The functions::

    declaration()       the registry's physics-reading section
    cells(grid)         the cells of a grid (``full`` factorial or ``oat``: one axis at a time)
    run_cell(...)       one cell's verdicts (``{claim: {verdict, ours, record}}``)
    study(...)          every cell's verdicts, JSON-ready
    deciding_cell(...)  the cell that decides a claim's robustness (nearest cell that moves it)

"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import math
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from .. import experiments as ex
from .. import paper, paths, store
from ..claims.versions import load_version
from ..experiments.costs import write_cost_table
from ..plants import mujoco_model
from ..progress import progress
from ..validation import check_grid_keys, check_int_at_least, check_nonempty_list

__all__ = ["Cell", "DESIGNS", "CACHE", "cache_key", "declaration", "cells", "nominal_cell",
           "robot_track", "run_cell", "study", "deciding_cell", "cell_distance", "SEEDS"]

#: ``full``: every combination of the axes; ``oat``: the nominal cell and each axis
#: varied alone from it (one axis at a time).
DESIGNS = ("full", "oat")
#: Headline seeds of the two experiments (the notebooks' defaults: the same noise as on
#: the other plants).
SEEDS = {"sinusoid": 7, "curvature": 11}


def declaration(registry: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The ``physics_reading`` section of criteria v3 (what a physics reading is, the
    claims it covers, the study's declared axes)."""
    reg = registry if registry is not None else paper.claims_registry()
    sec = reg.get("criteria_v3", {}).get("physics_reading")
    if not isinstance(sec, Mapping):
        raise ValueError("the claims registry declares no criteria_v3.physics_reading")
    return dict(sec)


def robot_track() -> float:
    """The robot's own effective track ``b_robot = (1 + (a/c)²)·2c`` [m] (the value the
    plant's validation measured in steady turns)."""
    g = mujoco_model.geometry()
    return float(g["track"] * g["chi"])


@dataclass(frozen=True)
class Cell:
    """One robot of the study: calibration mismatch, floor friction, latency."""

    mismatch: float
    friction: float
    latency: int

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mismatch) and -0.9 <= self.mismatch <= 0.9):
            raise ValueError(f"calibration_mismatch must be a number in [-0.9, 0.9] "
                             f"(a fraction of the robot's own track), got {self.mismatch!r}")
        if not (math.isfinite(self.friction) and self.friction > 0):
            raise ValueError(f"friction must be a finite number > 0, got {self.friction!r}")
        check_int_at_least("latency", self.latency, 0)

    @property
    def key(self) -> str:
        """``"m+10 % / mu 0.45 / L 1"``-like label (also the cell's id in the results)."""
        return f"m{100 * self.mismatch:+.0f} % / mu {self.friction:g} / L {self.latency}"

    @property
    def anchor(self) -> str:
        """A MyST label of the cell (letters, digits and dashes)."""
        m = f"{100 * self.mismatch:+.0f}".replace("+", "p").replace("-", "m")
        return f"physics-cell-{m}-mu{self.friction:g}-l{self.latency}".replace(".", "")

    def plant_options(self, base: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """``plant="mujoco"`` options of the cell, odometry and EKF on."""
        opts = dict(base or {})
        for k in ("friction", "effective_track", "latency", "odometry", "ekf"):
            if k in opts:
                raise ValueError(f"base plant options must not set {k!r}: the cell sets it")
        opts.update(friction=float(self.friction), latency=int(self.latency),
                    effective_track=(1.0 + self.mismatch) * robot_track(),
                    odometry=True, ekf=True)
        return opts

    def as_dict(self) -> dict[str, Any]:
        return {**asdict(self), "key": self.key, "anchor": self.anchor}


def _axis(grid: Mapping[str, Any], name: str) -> list[Any]:
    v = check_nonempty_list(f"grid[{name!r}]", grid.get(name))
    if len(set(v)) != len(v):
        raise ValueError(f"grid[{name!r}] holds a value twice: {v!r}")
    return list(v)


def cells(grid: Mapping[str, Any]) -> list[Cell]:
    """The cells of ``grid`` = ``{"calibration_mismatch": [...], "friction": [...],
    "latency": [...], "design": "full" | "oat"}``; the nominal cell (mismatch 0, the
    first friction, the first latency) first.

    Raises
    ------
    ValueError
        Naming the grid entry and the accepted values.
    """
    check_grid_keys("grid", grid, ("calibration_mismatch", "friction", "latency", "design"))
    design = grid.get("design", "full")
    if design not in DESIGNS:
        raise ValueError(f"grid['design'] must be one of {', '.join(DESIGNS)}, got {design!r}")
    ms = [float(m) for m in _axis(grid, "calibration_mismatch")]
    fr = [float(f) for f in _axis(grid, "friction")]
    la = _axis(grid, "latency")
    if 0.0 not in ms:
        raise ValueError("grid['calibration_mismatch'] must hold 0 (the nominal cell)")
    nom = Cell(0.0, fr[0], la[0])
    if design == "full":
        out = [Cell(m, f, lat) for lat in la for f in fr for m in ms]
    else:
        out = ([Cell(m, fr[0], la[0]) for m in ms] + [Cell(0.0, f, la[0]) for f in fr[1:]]
               + [Cell(0.0, fr[0], lat) for lat in la[1:]])
    out.remove(nom)
    return [nom, *out]


def nominal_cell(grid: Mapping[str, Any]) -> Cell:
    """The nominal cell of ``grid``: the robot as built (mismatch 0, first friction and
    latency)."""
    return cells(grid)[0]


def cell_distance(a: Cell, b: Cell, grid: Mapping[str, Any]) -> int:
    """Steps between two cells along the grid's axes (index distance, summed)."""
    ms = [float(m) for m in grid["calibration_mismatch"]]
    fr = [float(f) for f in grid["friction"]]
    la = list(grid["latency"])
    return (abs(ms.index(a.mismatch) - ms.index(b.mismatch))
            + abs(fr.index(a.friction) - fr.index(b.friction))
            + abs(la.index(a.latency) - la.index(b.latency)))


def run_cell(cell: Cell, gains: Mapping[str, Any], *, ensemble: int, base: Mapping[str, Any]
             | None = None, T: float = 0.1, tf: float = 60.0,
             radii: Sequence[float] = ex.RADII, speed: float = 0.2,
             claims: Sequence[str] | None = None) -> dict[str, Any]:
    """Both experiments on one cell, and the physics verdict of every declared claim.

    Parameters
    ----------
    cell : Cell
    gains : mapping
        ``{controller: {gain: value}}`` — the primary (MCE) gain set, the one the claims
        are judged on.
    ensemble : int
        Odometry-noise members (>= 2: the interval rule needs pairs to spread).
    base : mapping, optional
        Further ``plant="mujoco"`` options (e.g. ``timestep``).
    T, tf, radii, speed
        Control cycle, sinusoid duration, circle radii and reference speed (the
        experiments' defaults).
    claims : sequence of str, optional
        Claim ids (default: the declaration's).

    Returns
    -------
    dict
        ``{"cell": …, "verdicts": {id: {"verdict", "ours", "record"}}}``.
    """
    ensemble = check_int_at_least("ensemble", ensemble, 2)
    ids = list(claims or declaration()["claims"])
    v3 = load_version("v3")
    crits = [v3.by_id(i) for i in ids]
    opts = cell.plant_options(base)
    g = {"mce": dict(gains)}
    sin = ex.run_sinusoid(g, plant="mujoco", plant_options=opts, T=T, tf=tf,
                          seed=SEEDS["sinusoid"], ensemble=ensemble)
    circ = ex.run_curvature(g, plant="mujoco", plant_options=opts, T=T, radii=radii,
                            speed=speed, seed=SEEDS["curvature"], ensemble=ensemble)
    params = {"plant": "mujoco", "plant_options": opts, "cell": cell.as_dict(),
              "ensemble": ensemble, "T": T, "tf": tf, "radii": list(radii), "speed": speed}
    with tempfile.TemporaryDirectory() as tmp:
        for name, runs, seed in (("sinusoid", sin, SEEDS["sinusoid"]),
                                 ("curvature", circ, SEEDS["curvature"])):
            write_cost_table(Path(tmp) / ex.cost_file(name),
                                ex.experiment_rows(name, runs),
                                {**params, "columns": list(ex.COLUMNS),
                                 "quantities": ex.QUANTITIES}, seed)
        rule = v3.rule()
        verdicts = {}
        for c in crits:
            v = c.evaluate(tmp, rule)
            verdicts[v.id] = {"verdict": str(v.verdict), "ours": v.ours,
                              "record": v.as_dict().get("record", {})}
    return {"cell": cell.as_dict(), "verdicts": verdicts}


#: Where :func:`study` keeps each computed cell (not committed, like the pipeline's own
#: ``.cache``): a cell is recomputed unless its parameters and every source file its
#: result depends on are byte-identical.
CACHE = paths.REPO_ROOT / ".cache" / "map_physics"
_SOURCES = ("wmrcore/plants", "wmrcore/experiments", "wmrcore/claims", "wmrcore/controllers",
            "wmrcore/data", "wmrcore/simulate.py", "wmrcore/cost.py", "wmrcore/metrics.py",
            "wmrcore/paired.py", "wmrcore/outcome.py", "wmrcore/seeds.py",
            "wmrcore/references.py", "wmrcore/maps/physics.py", "data/paper/claims.json")


def cache_key(cell: Cell, kw: Mapping[str, Any]) -> str:
    """SHA-256 of the cell, its keywords and the bytes of every source it depends on."""
    h = hashlib.sha256(json.dumps({"cell": cell.as_dict(), **store.to_jsonable(dict(kw))},
                                  sort_keys=True).encode())
    for src in _SOURCES:
        p = paths.REPO_ROOT / src
        for f in sorted(p.rglob("*") if p.is_dir() else [p]):
            if f.is_file() and f.suffix in (".py", ".json"):
                h.update(f.relative_to(paths.REPO_ROOT).as_posix().encode())
                h.update(f.read_bytes())
    return h.hexdigest()


def _run_cell_kw(args: tuple[Cell, dict[str, Any]]) -> dict[str, Any]:
    cell, kw = args
    f = CACHE / f"{cache_key(cell, kw)}.json"
    if f.is_file():
        return json.loads(f.read_text(encoding="utf-8"))
    res = store.to_jsonable(run_cell(cell, **kw))
    f.parent.mkdir(parents=True, exist_ok=True)
    store.atomic_write_text(f, json.dumps(res, sort_keys=True))
    return res


def study(grid: Mapping[str, Any], gains: Mapping[str, Any], *, ensemble: int,
          base: Mapping[str, Any] | None = None, T: float = 0.1, tf: float = 60.0,
          radii: Sequence[float] = ex.RADII, speed: float = 0.2, n_workers: int = 1
          ) -> dict[str, Any]:
    """Every cell of ``grid`` (:func:`cells`), each judged by :func:`run_cell`.

    ``n_workers`` > 1 runs cells in worker processes (the result is the same: cells are
    independent and their noise is keyed by seed, experiment, case and member).

    Returns
    -------
    dict
        ``{"claims": [...], "grid": …, "nominal": key, "cells": [run_cell(...), …],
        "ensemble", "errata", "robot_track", "settings"}`` — JSON-ready; ``errata``: the
        ids of the criteria's errata in force when the cells were judged.
    """
    ensemble = check_int_at_least("ensemble", ensemble, 2)
    n_workers = check_int_at_least("n_workers", n_workers, 1)
    todo = cells(grid)
    decl = declaration()
    kw = {"gains": dict(gains), "ensemble": ensemble, "base": dict(base or {}), "T": T,
          "tf": tf, "radii": list(radii), "speed": speed, "claims": list(decl["claims"])}
    todo[0].plant_options(base)          # bad base options fail before any work
    if n_workers == 1:
        results = [_run_cell_kw((c, kw)) for c in progress(todo, desc="physics cells")]
    else:
        with cf.ProcessPoolExecutor(max_workers=n_workers) as pool:
            results = list(progress(pool.map(_run_cell_kw, [(c, kw) for c in todo]),
                                    total=len(todo), desc="physics cells"))
    errata = [e["id"] for e in load_version("v3").section.get("errata", [])]
    return {"claims": list(decl["claims"]), "grid": dict(grid), "nominal": todo[0].key,
            "cells": results, "ensemble": ensemble, "errata": errata,
            "robot_track": robot_track(),
            "settings": {"T": T, "tf": tf, "radii": list(radii), "speed": speed,
                         "base": dict(base or {}), "seeds": dict(SEEDS)}}


def stored_study(path: str | Path | None = None) -> dict[str, Any]:
    """The committed study (:func:`study`'s result in ``data/results/map_physics.json``).

    The study runs both Section 5 experiments on the physics robot in every cell — tens of
    minutes even at the notebook's defaults — so the reference run and the test suite
    present the committed result and recompute it only when asked (the notebook's
    ``recompute``, or ``notebooks/params/map_physics.full.yaml``).

    Raises
    ------
    ValueError
        If the file is not a study result (``claims``, ``grid``, ``cells``, ``ensemble``
        missing).
    """
    f = Path(path) if path is not None else paths.RESULTS / "map_physics.json"
    res = store.read_result_json(f)
    missing = [k for k in ("claims", "grid", "nominal", "cells", "ensemble") if k not in res]
    if missing:
        raise ValueError(f"{f.name} is not a physics study result: no {', '.join(missing)}")
    return res


def _cell_of(d: Mapping[str, Any]) -> Cell:
    return Cell(float(d["mismatch"]), float(d["friction"]), int(d["latency"]))


def deciding_cell(result: Mapping[str, Any], claim: str) -> dict[str, Any]:
    """The cell that decides how robust ``claim``'s physics verdict is.

    The nearest cell to the nominal one (fewest grid steps; ties in the study's order)
    whose verdict differs from the nominal verdict; when every cell gives the nominal
    verdict, the nominal cell itself.

    Returns
    -------
    dict
        ``{"cell": cell dict, "verdict", "nominal_verdict", "moves": bool, "holds_in":
        n cells with the nominal verdict, "of": n cells}``.
    """
    cs = result["cells"]
    nom = cs[0]
    v0 = nom["verdicts"][claim]["verdict"]
    grid = result["grid"]
    n0 = _cell_of(nom["cell"])
    moved = [c for c in cs if c["verdicts"][claim]["verdict"] != v0]
    same = len(cs) - len(moved)
    if not moved:
        return {"cell": nom["cell"], "verdict": v0, "nominal_verdict": v0, "moves": False,
                "holds_in": same, "of": len(cs)}
    best = min(moved, key=lambda c: cell_distance(_cell_of(c["cell"]), n0, grid))
    return {"cell": best["cell"], "verdict": best["verdicts"][claim]["verdict"],
            "nominal_verdict": v0, "moves": True, "holds_in": same, "of": len(cs)}

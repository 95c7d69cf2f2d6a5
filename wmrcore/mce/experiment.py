"""The Monte Carlo Experiment (MCE) of Section 4.2: run it, hold its result, store it.

The experiment's size ``N`` comes from Theorem 1 (eq. 20; :mod:`wmrcore.mce.theorem1`).

:func:`run` draws, for each controller, ``N`` gain sets uniformly from the *open* box of
its declared bounds (:attr:`wmrcore.controllers.Gain.low`/``high``; a draw on the low
end is rejected and redrawn), simulates them as batches through
:func:`wmrcore.simulate` (``costs_only=True``, ``chunk_size`` trials per call, so
``N = 100 000`` runs in bounded memory) and returns an :class:`MCEResult`: the table
(controller, trial, gains, cost) and the best trial per controller.

**Determinism.**  The gains are drawn up front by :mod:`wmrcore.mce.sampling`: they
depend only on the seed and the controller's name.  (On a noisy plant the plant's own
draws are seeded per chunk and so do depend on ``chunk_size``; the MCE's plants,
"kinematic" and "mobilesim", are noiseless.)

**Scale-out.**  ``executor`` may be any ``concurrent.futures``-style object with
``submit`` (``ThreadPoolExecutor``, ``ProcessPoolExecutor``, a ``dask.distributed``
``Client``) or ``map``; chunks are mapped over it and collected in order.

The chapter ``book/monte_carlo.md`` documents every choice the paper leaves open.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import paper as _paper
from .. import paths as _paths
from .. import plants as _plants
from .. import store
from ..controllers import NAMES as CONTROLLER_NAMES
from ..controllers import Controller
from ..progress import progress as _progress
from ..simulate import check_horizon, resolve_reference, simulate
from ..usercode import FORMS, is_spec
from ..usercode import controller as load_controller
from ..validation import check_finite_array, check_int_at_least
from .sampling import controller_instance, draw_gains, gain_seed, resolve_bounds
from .theorem1 import N_PAPER

__all__ = ["DEFAULT_CHUNK", "evaluate", "run", "MCEResult", "write_best", "read_best"]

#: Default chunk: trials per :func:`wmrcore.simulate` call (a few MB of state).
DEFAULT_CHUNK = 5000


def _chunk_task(task: tuple[str, Mapping[str, Any], NDArray[np.float64], dict[str, Any]]
                ) -> NDArray[np.float64]:
    """One chunk of trials (module level, so process pools and dask can pickle it)."""
    ctrl, copts, gains, sim = task
    res = simulate(ctrl, gains, costs_only=True, controller_options=copts or None, **sim)
    return np.asarray(res.cost, dtype=float)


def _run_tasks(tasks: list, executor: Any, show: bool | None, desc: str) -> list:
    if executor is None:
        return [_chunk_task(t) for t in _progress(tasks, show=show, desc=desc)]
    if hasattr(executor, "submit"):
        futures = [executor.submit(_chunk_task, t) for t in tasks]
        return [f.result() for f in _progress(futures, show=show, desc=desc)]
    if hasattr(executor, "map"):
        return list(_progress(executor.map(_chunk_task, tasks), show=show, desc=desc,
                              total=len(tasks)))
    raise ValueError("executor must have a submit() or map() method "
                     f"(concurrent.futures style), got {type(executor).__name__}")


def _sim_kwargs(reference, plant, T, tf, x0, plant_options) -> dict[str, Any]:
    return {"reference": reference, "plant": plant, "T": T, "tf": tf, "x0": x0,
            **plant_options}


def _check_sim(reference, plant, T, tf, x0, plant_options) -> tuple[Any, float, float, Any]:
    ref = resolve_reference(reference)
    T, tf = check_horizon(T, tf)
    x0a = check_finite_array("x0", x0, (3,))
    _plants.make(plant, **plant_options)
    return ref, T, tf, tuple(float(v) for v in x0a)


def evaluate(controller: str | Controller,
             gains: NDArray[np.float64] | Sequence[Sequence[float]], *,
             reference: Any = "sinusoid", plant: str = "mobilesim", T: float = 0.1,
             tf: float = 60.0, x0: Sequence[float] = (0.0, 0.0, 0.0),
             chunk_size: int = DEFAULT_CHUNK, executor: Any = None,
             progress: bool | None = None, controller_options: Mapping[str, Any] | None = None,
             seed: int = 0, **plant_options: Any) -> NDArray[np.float64]:
    """Costs CΦ (eq. 23, trapezoid rule) of given gain sets, chunked over ``executor``.

    Parameters
    ----------
    controller : str or Controller
        A paper controller's name or a user's instance (to run on a process pool or dask
        it must be picklable: a class defined in an importable module).
    gains : array_like, shape (N, k)
    seed : int
        Seed of the plant's draws (irrelevant on the noiseless MCE plants); chunk ``c``
        uses ``SeedSequence(seed, spawn_key=(crc32(controller), 1, c))``.

    Returns
    -------
    numpy.ndarray, shape (N,)
    """
    ctrl = controller_instance(controller, controller_options)
    g = np.atleast_2d(np.asarray(gains, dtype=float))
    if g.ndim != 2 or g.shape[1] != len(ctrl.gains) or g.shape[0] < 1:
        raise ValueError(f"gains for {ctrl.name} must have shape (N, {len(ctrl.gains)}), "
                         f"got {np.shape(gains)}")
    chunk_size = check_int_at_least("chunk_size", chunk_size, 1)
    _, T, tf, x0 = _check_sim(reference, plant, T, tf, x0, plant_options)
    sim = _sim_kwargs(reference, plant, T, tf, x0, plant_options)
    key = zlib.crc32(ctrl.name.encode("utf-8"))
    task_ctrl = ctrl if isinstance(controller, Controller) else controller
    tasks = []
    for c, start in enumerate(range(0, g.shape[0], chunk_size)):
        ss = np.random.SeedSequence(check_int_at_least("seed", seed, 0), spawn_key=(key, 1, c))
        plant_seed = int(ss.generate_state(1, dtype=np.uint32)[0])
        tasks.append((task_ctrl, {} if task_ctrl is ctrl else dict(controller_options or {}),
                      g[start:start + chunk_size], {**sim, "seed": plant_seed}))
    parts = _run_tasks(tasks, executor, progress, f"MCE {ctrl.name}")
    return np.concatenate(parts)


# --------------------------------------------------------------------------- results
@dataclass
class MCEResult:
    """The outcome of an MCE: every trial's gains and cost, per controller.

    Attributes
    ----------
    controllers : tuple of str
        Controller names, in run order.
    gain_names : dict str → tuple of str
    gains : dict str → numpy.ndarray, shape (N, k)
        Gain sets of each controller's trials (trial ``i`` is row ``i``, 0-based).
    costs : dict str → numpy.ndarray, shape (N,)
        CΦ (eq. 23) of each trial.
    bounds : dict str → numpy.ndarray, shape (k, 2)
        The open search box of each controller.
    params : dict
        Everything that produced the run (JSON-ready), seed included.
    """

    controllers: tuple[str, ...]
    gain_names: dict[str, tuple[str, ...]]
    gains: dict[str, NDArray[np.float64]]
    costs: dict[str, NDArray[np.float64]]
    bounds: dict[str, NDArray[np.float64]]
    params: dict[str, Any] = field(default_factory=dict)

    @property
    def n_trials(self) -> int:
        return int(self.params["n_trials"])

    @property
    def seed(self) -> int:
        return int(self.params["seed"])

    def best_trial(self, controller: str) -> int:
        """Index (0-based) of the lowest-cost trial (the first one on a tie)."""
        return int(np.nanargmin(self.costs[controller]))

    def min_cost(self, controller: str) -> float:
        """The lowest cost CΦ (eq. 23) among ``controller``'s trials: the MCE's estimate of
        its optimum (Section 4.2; Theorem 1, eq. 20, bounds the probability that a
        fraction ε of the gain box does better).

        Parameters
        ----------
        controller : str
            A controller of :attr:`controllers`.

        Returns
        -------
        float
            ``costs[controller][best_trial(controller)]`` (NaN trials ignored).
        """
        return float(self.costs[controller][self.best_trial(controller)])

    def best_gains(self, controller: str) -> dict[str, float]:
        """The gains of ``controller``'s lowest-cost trial (:meth:`best_trial`): the
        "MCE-tuned" gains the experiments of Section 5 run with (Table 1 of the paper
        prints the same quantity for C1–C3).

        Parameters
        ----------
        controller : str
            A controller of :attr:`controllers`.

        Returns
        -------
        dict
            ``{gain name: value}`` in the controller's declared order
            (:attr:`gain_names`), plain floats.
        """
        i = self.best_trial(controller)
        return dict(zip(self.gain_names[controller], map(float, self.gains[controller][i]),
                        strict=True))

    def best(self) -> dict[str, dict[str, Any]]:
        """``{controller: {"gains", "cost", "trial", "n_trials", "seed", "plant"}}``."""
        return {c: {"gains": self.best_gains(c), "cost": self.min_cost(c),
                    "trial": self.best_trial(c), "n_trials": int(self.costs[c].size),
                    "seed": self.seed, "plant": self.params["plant"]}
                for c in self.controllers}

    def fraction_below(self, controller: str, reference: str) -> float:
        """Fraction of ``controller``'s trials that cost less than ``reference``'s minimum
        (Section 4.2: "in general all the cost obtained by C2 are under the minimum value
        obtained by C1")."""
        return float(np.mean(self.costs[controller] < self.min_cost(reference)))

    # ---- the table
    def header(self) -> list[str]:
        cols: list[str] = []
        for c in self.controllers:
            cols += [g for g in self.gain_names[c] if g not in cols]
        return ["controller", "trial", *cols, "cost"]

    def rows(self) -> list[list[Any]]:
        cols = self.header()[2:-1]
        out = []
        for c in self.controllers:
            idx = [self.gain_names[c].index(g) if g in self.gain_names[c] else None
                   for g in cols]
            gc, cc = self.gains[c], self.costs[c]
            for i in range(cc.size):
                out.append([c, i, *(float(gc[i, j]) if j is not None else "" for j in idx),
                            float(cc[i])])
        return out

    def write(self, out: _paths.Outputs | str | Path, name: str) -> Path:
        """Write the table as ``mce_<name>.csv`` (+ provenance) atomically.

        ``out`` is an :class:`wmrcore.paths.Outputs` or a folder.
        """
        path = (out.table(f"mce_{name}.csv") if isinstance(out, _paths.Outputs)
                else Path(out) / f"mce_{name}.csv")
        return store.write_table(path, self.header(), self.rows(), self.params, self.seed)

    @classmethod
    def read(cls, path: str | Path) -> MCEResult:
        """Reload a table written by :meth:`write` (refused without its provenance)."""
        header, rows = store.read_table(path)
        prov = store.read_json(Path(path).with_name(Path(path).name + ".provenance.json"))
        params = prov["parameters"]
        cols = header[2:-1]
        ctrls = tuple(params["controllers"])
        gains, costs, names, bounds = {}, {}, {}, {}
        for c in ctrls:
            names[c] = tuple(params["gain_names"][c])
            sel = [r for r in rows if r[0] == c]
            j = [cols.index(g) for g in names[c]]
            gains[c] = np.array([[float(r[2 + k]) for k in j] for r in sel]).reshape(-1, len(j))
            costs[c] = np.array([float(r[-1]) for r in sel])
            bounds[c] = np.asarray(params["bounds"][c], dtype=float)
        return cls(ctrls, names, gains, costs, bounds, params)


# --------------------------------------------------------------------------- run
def per_controller_options(controllers: Sequence[str],
                            controller_options: Mapping[str, Any] | None
                            ) -> dict[str, dict[str, Any]]:
    if not controller_options:
        return {c: {} for c in controllers}
    if all(k in CONTROLLER_NAMES or k in controllers for k in controller_options):
        extra = sorted(set(controller_options) - set(controllers))
        if extra:
            raise ValueError(f"controller_options name controller(s) not in the run: "
                             f"{', '.join(extra)}")
        return {c: dict(controller_options.get(c) or {}) for c in controllers}
    return {c: dict(controller_options) if c in CONTROLLER_NAMES else {} for c in controllers}


def run(controllers: Sequence[str | Controller] = _paper.INTERPOLATION, n_trials: int = N_PAPER,
        seed: int = 1, reference: Any = "sinusoid", plant: str = "mobilesim",
        T: float = 0.1, tf: float = 60.0, x0: Sequence[float] = (0.0, 0.0, 0.0),
        bounds: Mapping[str, Any] | None = None, chunk_size: int = DEFAULT_CHUNK,
        executor: Any = None, progress: bool | None = None,
        controller_options: Mapping[str, Any] | None = None,
        **plant_options: Any) -> MCEResult:
    """Run the Monte Carlo Experiment of Section 4.2.

    Parameters
    ----------
    controllers : sequence of str or Controller
        Controller names ("C1" … "C6"), user :class:`~wmrcore.controllers.Controller`
        instances or specs ``module:Class`` / ``path/to/file.py:Class``
        (:func:`wmrcore.usercode.controller`), keyed by their ``name`` in the result; each is
        tuned within its own declared bounds.
    n_trials : int
        Trials ``N`` per controller, ≥ 1 (the paper: 1,000; eq. 20 needs 656).
    seed : int
        Seed of the gain draws (see the module docstring).
    reference : Reference, str or mapping
        The trajectory Φ (default: the sinusoid of Section 5.1 starting at (1 m, 1 m)).
    plant : str
        "mobilesim" (default, as the authors' MobileSim) or "kinematic".
    T, tf : float
        Sample time and duration [s] (0.1 s, 60 s).
    x0 : (x, y, ψ)
        Start pose [m, m, rad] (default the origin, heading 0 — Section 5.1; Section 4
        never states it).
    bounds : mapping controller → (mapping gain → (low, high) or k pairs), optional
        Overrides of the declared search boxes.
    chunk_size : int
        Trials per :func:`wmrcore.simulate` call (memory bound).
    executor : concurrent.futures-style executor, optional
        Anything with ``submit`` (or ``map``); in-process when ``None``.
    progress : bool, optional
        Show a tqdm bar (default: in a terminal outside CI).
    controller_options : mapping, optional
        Either ``{controller: options}`` or one options mapping for every controller.
    **plant_options
        Passed to the plant.

    Returns
    -------
    MCEResult

    Raises
    ------
    ValueError
        On bad input, before any simulation.
    """
    controllers, instances = _named(controllers)
    n_trials = check_int_at_least("n_trials", n_trials, 1)
    seed = check_int_at_least("seed", seed, 0)
    chunk_size = check_int_at_least("chunk_size", chunk_size, 1)
    copts, ctrls, box = _controllers_and_boxes(controllers, instances, controller_options,
                                               bounds)
    ref, T, tf, x0 = _check_sim(reference, plant, T, tf, x0, plant_options)
    if not isinstance(plant, str):
        raise ValueError("plant must be given by name for an MCE (it is rebuilt per chunk)")
    gains = {c: draw_gains(box[c], n_trials, np.random.default_rng(gain_seed(seed, box[c])))
             for c in controllers}
    costs = {}
    for c in controllers:
        costs[c] = evaluate(instances.get(c, c), gains[c],
                            reference=ref, plant=plant, T=T, tf=tf, x0=x0,
                            chunk_size=chunk_size, executor=executor, progress=progress,
                            controller_options=copts[c], seed=seed, **plant_options)
    params = {
        "experiment": "MCE (Section 4.2)", "controllers": list(controllers),
        "n_trials": n_trials, "seed": seed,
        "sampler": "uniform on the open box; wmrcore.seeds.gain_sequence(seed, box): the "
                   "same draws for controllers with the same box",
        "reference": {"name": ref.name, **ref.params()},
        "plant": plant, "plant_options": dict(plant_options),
        "T": T, "tf": tf, "x0": list(x0), "quadrature": "trapezoid",
        "cost": "C_Phi = 1/2 (int e_x^2 dt + int e_y^2 dt) (eq. 23), true axle centre",
        **_controller_params(ctrls, box), "controller_options_given": copts,
    }
    return MCEResult(controllers, {c: ctrls[c].gain_names for c in controllers}, gains,
                     costs, box, store.to_jsonable(params))


def _named(controllers: Any) -> tuple[tuple[str, ...], dict[str, Controller]]:
    """The run's controller names (checked: known or an instance, no name twice) and the
    user instances by name."""
    if isinstance(controllers, (str, Controller)):
        controllers = (controllers,)
    given = tuple(load_controller(c) if is_spec(c) else c for c in controllers)
    if not given:
        raise ValueError("controllers must name at least one controller")
    for c in given:
        if not isinstance(c, Controller) and (not isinstance(c, str)
                                              or c not in CONTROLLER_NAMES):
            raise ValueError(f"unknown controller {c!r}; accepted: {', '.join(CONTROLLER_NAMES)}"
                             f", a Controller instance or {FORMS}")
    instances = {c.name: c for c in given if isinstance(c, Controller)}
    names = tuple(c.name if isinstance(c, Controller) else c for c in given)
    if len(set(names)) != len(names):
        raise ValueError(f"controllers repeat a name: {names}")
    return names, instances


def _controllers_and_boxes(controllers: tuple[str, ...], instances: Mapping[str, Controller],
                           controller_options: Mapping[str, Any] | None,
                           bounds: Mapping[str, Any] | None
                           ) -> tuple[dict[str, dict[str, Any]], dict[str, Controller],
                                      dict[str, np.ndarray]]:
    """Options per controller, the controller objects and their search boxes (checked)."""
    copts = per_controller_options(controllers, controller_options)
    bounds = dict(bounds or {})
    extra = sorted(set(bounds) - set(controllers))
    if extra:
        raise ValueError(f"bounds name controller(s) not in the run: {', '.join(map(str, extra))}")
    for c in instances:
        if copts[c]:
            raise ValueError("controller_options apply only to controllers given by name, "
                             f"not to the instance {c}")
    ctrls = {c: instances[c] if c in instances else controller_instance(c, copts[c])
             for c in controllers}
    return copts, ctrls, {c: resolve_bounds(ctrls[c], bounds.get(c)) for c in controllers}


def _controller_params(ctrls: Mapping[str, Controller], box: Mapping[str, np.ndarray]
                       ) -> dict[str, Any]:
    return {
        "bounds": {c: box[c].tolist() for c in ctrls},
        "gain_names": {c: list(k.gain_names) for c, k in ctrls.items()},
        "controller_options": {c: k.options() for c, k in ctrls.items()},
        "controller_classes": {c: f"{type(k).__module__}.{type(k).__qualname__}"
                               for c, k in ctrls.items()},
    }


# --------------------------------------------------------------------------- files
def write_best(result: MCEResult, out: _paths.Outputs | str | Path,
               name: str = "mce_best.json") -> Path:
    """Write the best gains per controller (``mce_best.json``) with provenance.

    ``{controller: {"gains": {name: value}, "cost", "trial", "n_trials", "seed",
    "plant"}}`` — the "MCE-tuned gains" the experiment notebooks read.
    """
    path = out.table(name) if isinstance(out, _paths.Outputs) else Path(out) / name
    return store.write_result_json(path, result.best(), result.params, result.seed)


def read_best(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """Read ``mce_best.json`` (default: this process's own result if it made one — a rerun
    kernel's ``WMR_OUTPUT_DIR`` — else the committed reference result; recorded)."""
    return store.read_result_json(path or _paths.outputs().input("mce_best.json"))

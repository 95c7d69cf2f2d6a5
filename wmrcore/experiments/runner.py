"""The robot experiments of Section 5: run every controller and gain set, tabulate costs.

The notebooks ``fig07-10_sinusoid`` and ``fig11-14_curvature`` are thin calls into this
module (book chapter "The experiments").

Experiments (Section 5)
-----------------------
* **Sinusoid** (paper Figs. 7–10): robot at the origin heading 0, the reference
  (:func:`wmrcore.references.sinusoid`) begins at (1 m, 1 m).
* **Curvature test** (paper Figs. 11–14): circles of radius 1.5, 2.5, 3.5 m, each run
  separately for one full lap (``tf = reference.duration``), the reference beginning at
  (1 m, 0.5 m), robot at the origin heading 0.

All six controllers run with the gains tuned by the Monte Carlo experiment
(``data/results/mce_best.json``, gain set ``"mce"``); C1–C3 also with Table 1's gains as
printed (``data/paper/table1.json``, gain set ``"table1"``).  Until the MCE result exists,
:data:`PLACEHOLDER_GAINS` stand in and :func:`mce_gains` says so.

What a run hands on
-------------------
One record: the long cost table of :mod:`wmrcore.experiments.costs`
(:func:`~wmrcore.experiments.costs.write_experiment_costs` writes
``experiment_costs_<experiment>.csv`` from the :class:`ExperimentRuns`), one row per
(case, gain set, controller, run, quantity): the costs CΦ of eq. 23 of the true and of the
believed axle centre and of C4's point ``a``, the steady-state RMS errors, the time into
the tube and the control effort, for the headline run, the noise-free run and each
ensemble member.  The figures, the book's tables and the claims read that table
(:mod:`wmrcore.experiments.summary`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import metrics, references, seeds
from ..controllers import get
from ..cost import point_errors, tracking_cost
from ..results import SimulationResult
from ..simulate import simulate
from .gains import CONTROLLERS, gainsets, named_gains
from .headline import headline_member

__all__ = ["RADII", "ENSEMBLE", "STEADY_START", "TUBE", "WINDOWS", "ODOMETRY_PLANTS",
           "ExperimentRuns", "run_sinusoid", "run_curvature", "radius_key"]

RADII: tuple[float, ...] = (1.5, 2.5, 3.5)

@dataclass
class ExperimentRuns:
    """Results of one experiment: ``runs[gainset][controller]`` → :class:`SimulationResult`.

    Attributes
    ----------
    runs : dict
        One single-trial result per gain set and controller.
    gains : dict
        The gains used, ``{gainset: {controller: {name: value}}}``.
    params : dict
        Plant, options, reference, T, tf, x0, seed.
    """

    runs: dict[str, dict[str, SimulationResult]]
    gains: dict[str, dict[str, dict[str, float]]]
    params: dict[str, Any] = field(default_factory=dict)
    #: ``{gainset: {controller: SimulationResult}}`` of the noise-free run (odometry off,
    #: full histories); empty where the plant has no odometry (the headline run is
    #: noise-free then).
    noise_free: dict[str, dict[str, SimulationResult]] = field(default_factory=dict)
    #: The rows of the cost table (:mod:`wmrcore.experiments.costs`):
    #: ``{gainset: {controller: entry}}`` where each entry maps ``"headline"`` and
    #: ``"noise_free"`` to ``{quantity: value}`` and ``"members"`` to
    #: ``{quantity: [value per ensemble member]}``.
    metrics: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)


def _controller_list(controllers) -> list[tuple[int, Any]]:
    """``(seed offset, controller)``: C1–C6 keep their index 0–5 (so adding a controller
    of your own changes no seed of theirs); other controllers (instances of
    :class:`wmrcore.Controller`) get 6, 7, … in the order given."""
    out = []
    extra = len(CONTROLLERS)
    for ctrl in controllers:
        if isinstance(ctrl, str):
            if ctrl not in CONTROLLERS:
                raise ValueError(f"unknown controller {ctrl!r}: give one of "
                                 f"{', '.join(CONTROLLERS)} or a Controller instance")
            out.append((CONTROLLERS.index(ctrl), ctrl))
        else:
            out.append((extra, ctrl))
            extra += 1
    return sorted(out, key=lambda t: t[0])


#: Default number of odometry-noise seeds of the cost ensemble (:func:`run_sinusoid`).
ENSEMBLE = 20


#: The plants with wheel-encoder odometry, on which an experiment runs the noise-free run
#: and the odometry-noise ensemble beside its headline run.
ODOMETRY_PLANTS: tuple[str, ...] = ("pioneer", "mujoco")


def _noise_free_options(plant_options: Mapping[str, Any]) -> dict[str, Any] | None:
    """The plant options without odometry (None where there is no odometry to remove)."""
    opts = dict(plant_options or {})
    if not opts.get("odometry"):
        return None
    for k in ("odometry", "ekf", "gyro", "fix"):
        opts.pop(k, None)
    return opts


#: Start of the steady-state window [s] and the transient tube radius [m]; the claims
#: registry (criteria v2) fixes the same values and the book varies the window.
STEADY_START = 20.0
TUBE = 0.05
#: Window starts at which the steady-state RMS is also kept (``rms_t10_true`` …), so the
#: book can show how a steady-state verdict moves with the window.
WINDOWS = (10.0, 20.0, 30.0)


def _metrics(res: SimulationResult, t_ss: float, tube: float) -> dict[str, NDArray]:
    """Per-trial quantities of the cost table from a run with histories."""
    from ..plants import parameters

    t = res.t
    out: dict[str, NDArray] = {"cost_true": res.cost, "cost_believed": res.cost_estimate}
    rs = res.reference
    est = res.estimate if res.estimate is not None else res.pose
    for label, pose in (("true", res.pose), ("believed", est)):
        ex_ = rs.x[:, None] - pose[..., 0]
        ey_ = rs.y[:, None] - pose[..., 1]
        if t[-1] >= t_ss + 2 * (t[1] - t[0]):
            out[f"rms_ss_{label}"] = metrics.steady_rms(t, ex_, ey_, t_ss)
        for w in WINDOWS:
            if t[-1] >= w + 2 * (t[1] - t[0]):
                out[f"rms_t{w:g}_{label}"] = metrics.steady_rms(t, ex_, ey_, w)
        out[f"tube_entry_{label}"] = metrics.tube_entry(t, ex_, ey_, tube)
    a = float(res.params.get("control_offset") or 0.0)
    if res.cost_control_point is not None:
        out["cost_control_point"] = res.cost_control_point
        out["cost_control_point_believed"] = tracking_cost(
            *point_errors(rs.x[:, None], rs.y[:, None], est, a), float(res.params["T"]))
    if res.commands is not None and t[-1] >= t_ss + 2 * (t[1] - t[0]):
        lim = parameters.limits()
        eff = metrics.control_effort(t, res.commands, max_speed=lim["max_speed"],
                                     max_turn=lim["max_turn_rate"], t_start=t_ss)
        out.update({f"effort_{k}": v for k, v in eff.items()})
    return out


def _first(m: Mapping[str, NDArray]) -> dict[str, float]:
    return {k: float(v[0]) for k, v in m.items()}


def _reference_quantities(reference, T: float, tf: float, t_ss: float) -> dict[str, float]:
    t = np.arange(int(np.floor(tf / T + 1e-9)) + 1) * T
    out = {}
    if t[-1] >= t_ss + 2 * T:
        rs = reference.sample(t)
        m = t[:-1] >= t_ss - 1e-9
        span = float(np.sum(np.diff(t)[m]))
        out["ref_tv_r"] = float(np.abs(np.diff(np.asarray(rs.dpsi)[:-1][m])).sum() / span)
    return out


def _run_all(reference, gains, *, plant, plant_options, T, tf, x0, seed,
             controllers: Sequence[str], ensemble: int = ENSEMBLE,
             experiment: str = "experiment", case: str = "all",
             t_ss: float = STEADY_START, tube: float = TUBE,
             headline: str | int = "median drift") -> ExperimentRuns:
    """Run every (controller, gain set) of an experiment.

    Seeding (common random numbers, :mod:`wmrcore.seeds`): odometry noise is keyed by
    ``(seed, experiment, case, member)`` — never by the controller or the gain set — and
    each trial of a batch draws from its own stream, so every controller meets the same
    noise in member ``m`` and adding a member changes no other.

    * the **headline run** (member ``headline``: :func:`~.headline.headline_member`; full
      histories, the plant options given, with the EKF where asked; gain sets after the
      first without it when there is no gyro or fix — the same mean, no covariance);
    * where the plant has odometry, also the **noise-free run** (odometry off, the
      controller sees the true pose; full histories) and an **ensemble** of ``ensemble``
      members (dead reckoning without the EKF, whose mean it equals without gyro or fix),
      each with the costs on the true and the believed pose, the steady-state RMS over
      ``t ≥ t_ss`` and the time into a ``tube`` around the reference
      (:mod:`wmrcore.metrics`).
    """
    runs: dict[str, dict[str, SimulationResult]] = {gs: {} for gs in gains}
    free_runs: dict[str, dict[str, SimulationResult]] = {gs: {} for gs in gains}
    mets: dict[str, dict[str, dict[str, Any]]] = {gs: {} for gs in gains}
    popts = dict(plant_options or {})
    nf = _noise_free_options(popts) if plant in ODOMETRY_PLANTS else None
    primary = next(iter(gains))
    tf_used = tf if tf is not None else reference.duration
    member, head_record = headline_member(
        headline, reference, popts if nf is not None else {}, T=T, tf=tf_used,
        seed=int(seed), experiment=experiment, case=case,
        ensemble=int(ensemble) if nf is not None else 0)

    def noise(members):
        return seeds.noise_streams(int(seed), experiment, case, members)

    for _, ctrl in _controller_list(controllers):
        c = ctrl if isinstance(ctrl, str) else ctrl.name
        names = (get(c) if isinstance(ctrl, str) else ctrl).gain_names
        for gs, table in gains.items():
            if c not in table:
                continue
            g = np.array([list(named_gains(names, table[c], c).values())])
            hopts = popts
            if gs != primary and nf is not None and not (popts.get("gyro") or popts.get("fix")):
                # secondary gain sets: dead reckoning, the EKF's mean without its covariance
                hopts = dict(popts, ekf=False)
            head = simulate(ctrl, g, reference, plant=plant, T=T, tf=tf, x0=x0,
                            seed=noise([member]), **hopts)
            runs[gs][c] = head
            m: dict[str, Any] = {"headline": _first(_metrics(head, t_ss, tube))}
            mets[gs][c] = m
            if nf is None:
                m["noise_free"] = dict(m["headline"])
                continue
            free = simulate(ctrl, g, reference, plant=plant, T=T, tf=tf, x0=x0,
                            seed=noise([0]), **nf)
            free_runs[gs][c] = free
            m["noise_free"] = _first(_metrics(free, t_ss, tube))
            if ensemble > 0:
                eopts = dict(popts, ekf=False)
                ens = simulate(ctrl, np.repeat(g, ensemble, axis=0), reference, plant=plant,
                               T=T, tf=tf, x0=x0, seed=noise(range(ensemble)), **eopts)
                m["members"] = {k: [float(v) for v in arr]
                                for k, arr in _metrics(ens, t_ss, tube).items()
                                if not k.startswith("effort_")}
    params = {"plant": plant, "plant_options": popts,
              "reference": {"name": reference.name, **reference.params()},
              "T": T, "tf": tf_used,
              "x0": list(map(float, x0)), "seed": int(seed),
              "ensemble": int(ensemble) if nf is not None else 0,
              "experiment": experiment, "case": case,
              "steady_state": {"t_start": float(t_ss), "tube_radius": float(tube)},
              "reference_quantities": _reference_quantities(reference, T, tf_used, t_ss),
              "seeding": "common random numbers (wmrcore.seeds): odometry noise of ensemble "
                         "member m is numpy SeedSequence(seed, spawn_key=crc32 keys of "
                         "('noise', experiment, case) and m), one stream per trial, the same "
                         "for every controller and gain set; the headline run uses the "
                         "member in 'headline', the noise-free run member 0's keys",
              "headline": head_record}
    used = {gs: {c: g for c, g in t.items() if c in runs[gs]} for gs, t in gains.items()}
    return ExperimentRuns(runs, used, params, free_runs if nf is not None else {}, mets)


def run_sinusoid(gains: Mapping[str, Mapping[str, Mapping[str, float]]] | None = None, *,
                 plant: str = "pioneer", plant_options: Mapping[str, Any] | None = None,
                 T: float = 0.1, tf: float = 60.0, x0: Sequence[float] = (0.0, 0.0, 0.0),
                 seed: int = 7, reference: Mapping[str, Any] | None = None,
                 controllers: Sequence[Any] = CONTROLLERS,
                 ensemble: int = ENSEMBLE,
                 headline: str | int = "median drift") -> ExperimentRuns:
    """The sinusoid experiment of Section 5.1 (paper Figs. 7–10).

    Parameters
    ----------
    gains : mapping, optional
        ``{gainset: {controller: {gain: value}}}``; default :func:`gainsets`.
    plant : str
        Plant name (default "pioneer": the Carelli-group dynamic model; "mujoco": the
        physics-engine P3-AT; "mobilesim"; "kinematic").  **Sensing comes from**
        ``plant_options``: with the default ``plant_options=None`` the robot runs
        **without odometry** — the controller sees the true pose, there is no noise, no
        ensemble and no noise-free companion run.  Odometry and the EKF are on only when
        ``plant_options`` turns them on (``{"odometry": True, "ekf": True}``, as the
        notebook ``fig07-10_sinusoid`` does); then, on the plants with odometry
        (:data:`ODOMETRY_PLANTS`), the noise-free run and the ensemble run beside the
        headline.
    plant_options : mapping, optional
        Plant options (odometry and its noise, EKF, gyro, position fix …; see
        :class:`wmrcore.plants.pioneer.PioneerPlant`); default none: no odometry.
    T, tf : float
        Sample time and duration [s].
    x0 : (3,)
        Robot start pose (paper: the origin, heading 0).
    seed : int
        Base seed of the odometry noise, the same for every controller and gain set
        (common random numbers, :mod:`wmrcore.seeds`).
    reference : mapping, optional
        Keyword arguments of :func:`wmrcore.references.sinusoid` (start (1 m, 1 m)).
    controllers : sequence of str or Controller
        Which controllers to run: names among C1–C6 and/or instances of
        :class:`wmrcore.Controller` of your own (gains keyed by the instance's ``name``;
        one named in text, ``module:Class``, is loaded by
        :func:`wmrcore.usercode.selection`).
    ensemble : int
        Number of odometry-noise seeds of the cost ensemble (0: none); used only when the
        plant has odometry.
    headline : "median drift" or int
        The ensemble member of the headline run: the rule of
        :mod:`wmrcore.experiments.headline` (default; member 0 without odometry or
        ensemble) or a member number.  The pick is in ``params["headline"]``.
    """
    if gains is None:
        gains, _ = gainsets()
    ref = references.sinusoid(**dict(reference or {}))
    return _run_all(ref, gains, plant=plant, plant_options=plant_options, T=T, tf=tf, x0=x0,
                    seed=seed, controllers=controllers, ensemble=ensemble,
                    experiment="sinusoid", case="all", headline=headline)


def radius_key(radius: float) -> str:
    """The JSON key of a circle radius: ``"1.5"``."""
    return f"{float(radius):g}" if float(radius) != int(radius) else f"{float(radius):.1f}"


def run_curvature(gains: Mapping[str, Mapping[str, Mapping[str, float]]] | None = None, *,
                  radii: Sequence[float] = RADII, plant: str = "pioneer",
                  plant_options: Mapping[str, Any] | None = None, T: float = 0.1,
                  speed: float = 0.2, start: Sequence[float] = (1.0, 0.5),
                  x0: Sequence[float] = (0.0, 0.0, 0.0), seed: int = 11,
                  controllers: Sequence[Any] = CONTROLLERS,
                  ensemble: int = ENSEMBLE,
                  headline: str | int = "median drift") -> dict[str, ExperimentRuns]:
    """The curvature test of Section 5.2 (paper Figs. 11–14): one lap of each circle.

    Each circle (:func:`wmrcore.references.circle`, counter-clockwise, beginning at
    ``start`` heading +x) is run separately for ``tf = 2πR/speed``.  The noise of each
    circle is keyed by its radius (:mod:`wmrcore.seeds`; the same for every controller:
    common random numbers); the noise ensemble and ``headline`` as in :func:`run_sinusoid`
    (each circle picks its own headline member).
    ``controllers``: names among C1–C6 and/or :class:`wmrcore.Controller` instances (as
    in :func:`run_sinusoid`).  ``plant`` and ``plant_options`` as in :func:`run_sinusoid`:
    on the default "pioneer" without odometry unless ``plant_options`` turns it on.

    Returns
    -------
    dict
        ``{radius_key: ExperimentRuns}``.
    """
    if gains is None:
        gains, _ = gainsets()
    out = {}
    for R in radii:
        ref = references.circle(float(R), start=tuple(start), speed=speed)
        out[radius_key(R)] = _run_all(ref, gains, plant=plant, plant_options=plant_options,
                                      T=T, tf=ref.duration, x0=x0, seed=int(seed),
                                      controllers=controllers, ensemble=ensemble,
                                      experiment="curvature", case=radius_key(R),
                                      headline=headline)
    return out

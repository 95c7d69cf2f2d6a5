"""The batch closed-loop simulator: controller ↔ plant (↔ estimator), N trials at once."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import plants as _plants
from . import references as _references
from . import usercode
from .controllers import Controller, parse_gains, resolve
from .cost import CostAccumulator, point_errors
from .results import SimulationResult
from .seeds import TrialStreams
from .validation import check_finite_array, check_positive

__all__ = ["simulate", "make_rng", "check_commands", "resolve_reference", "check_horizon",
           "DEFAULT_T"]

#: The default sample time [s]: the Pioneer 3-AT's ARIA control cycle.
DEFAULT_T = 0.1


def make_rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    """The run's generator: ``seed`` itself if a Generator, else ``default_rng(seed)``.

    ``None`` means seed 0, so that every run is reproducible unless asked otherwise.
    """
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, TrialStreams):   # per-trial streams (common random numbers)
        return seed  # type: ignore[return-value]
    if seed is None:
        seed = 0
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer or a numpy Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


def check_commands(name: str, k: int, u, r, n: int):
    """Raise a ``ValueError`` naming controller, sample and value on a bad command."""
    for label, v in (("u", u), ("r", r)):
        a = np.asarray(v)
        if a.shape != (n,):
            raise ValueError(f"controller {name} returned {label} of shape {a.shape} at sample "
                             f"{k}; expected ({n},)")
        if not np.all(np.isfinite(a)):
            bad = a[~np.isfinite(a)][0]
            raise ValueError(f"controller {name} returned a non-finite {label} = {bad} at "
                             f"sample {k} (trial {int(np.argmax(~np.isfinite(a)))})")
    return np.asarray(u, dtype=float), np.asarray(r, dtype=float)


def check_horizon(T: float, tf: float) -> tuple[float, float]:
    """The run's sample time and duration, checked: ``T > 0`` and ``tf ≥ T`` (at least
    one control period: eq. 23's integral needs two samples).

    The pipeline calls it on a notebook's effective parameters (its defaults with a
    parameter file's values over them) before any notebook runs
    (:mod:`wmrcore.pipeline.params`).

    Returns
    -------
    (float, float)

    Raises
    ------
    ValueError
        Naming the parameter and its accepted range.
    """
    T = check_positive("T", T)
    tf = check_positive("tf", tf)
    if tf < T:
        raise ValueError(f"tf must be >= T (accepted range [{T}, inf)), got {tf}")
    return T, tf


def resolve_reference(reference: Any) -> _references.Reference:
    """A :class:`~wmrcore.references.Reference` from itself, a name or spec
    (``module:attr``, :func:`wmrcore.usercode.reference`), or a mapping with a ``"name"``
    and the reference's keyword arguments (unknown ones refused, the valid ones listed)."""
    if isinstance(reference, _references.Reference):
        return reference
    if isinstance(reference, str):
        return usercode.reference(reference)
    if isinstance(reference, Mapping):
        params = dict(reference)
        name = params.pop("name", None)
        if name is None:
            raise ValueError("a reference mapping needs a 'name' "
                             f"({', '.join(_references.NAMES)})")
        return usercode.reference(name, **params)
    raise ValueError(f"reference must be a Reference, a name ({', '.join(_references.NAMES)}) "
                     f"or a mapping with a 'name', got {type(reference).__name__}")


def simulate(controller: str | Controller, gains: ArrayLike | Mapping[str, ArrayLike],
             reference: Any = "sinusoid", plant: str | _plants.Plant = "kinematic",
             T: float = DEFAULT_T, tf: float | None = 60.0, x0: ArrayLike = (0.0, 0.0, 0.0), *,
             costs_only: bool = False, seed: int | np.random.Generator | None = None,
             controller_options: Mapping[str, Any] | None = None,
             **options: Any) -> SimulationResult:
    """Simulate ``N`` trials of a tracking controller as one batch.

    At every sample ``t_k = kT`` the controller sees the plant's believed pose and the
    reference sample, returns ``(u, r)``, and the plant holds them for one cycle (ZOH).

    Parameters
    ----------
    controller : str or Controller
        "C1" … "C6", a :class:`~wmrcore.controllers.Controller` instance (it is
        deep-copied; the instance passed is never modified), or one of your own named
        ``module:Class`` / ``path/to/file.py:Class`` (:func:`wmrcore.usercode.controller`).
    gains : sequence, (N, k) array, or mapping
        One gain set or ``N`` sets (see :func:`~wmrcore.controllers.parse_gains`); every
        gain ``> 0``.
    reference : Reference, str or mapping
        The trajectory (default: the paper's sinusoid, :func:`wmrcore.references.sinusoid`);
        a name, a spec ``module:attr`` of your own, or ``{"name": ..., **keywords}``.
    plant : str or Plant
        **Default "kinematic"**: the ideal unicycle of eq. 1 (exact arc), no limits, the
        controller sees the true pose.  Also "mobilesim" (the P3-AT firmware's velocity
        and acceleration limits on eq. 1, as the authors' MobileSim — the plant of the
        MCE and the command line's default), "pioneer" (the Carelli-group dynamic model;
        odometry and the EKF only when ``odometry=True`` is among ``**options``) and
        "mujoco" (a physics-engine P3-AT; the extra ``[physics]``).  See
        :mod:`wmrcore.plants`.
    T : float
        Sample time [s], > 0 (the P3-AT's ARIA cycle is 0.1 s).
    tf : float or None
        Final time [s], ``≥ T``; ``None`` takes the reference's natural duration (one lap
        of a circle).  ``K = floor(tf/T)`` steps are simulated.
    x0 : array_like, shape (3,) or (N, 3)
        Initial pose ``(x, y, ψ)`` [m, m, rad] (paper: the origin, heading 0).
    costs_only : bool
        Keep no histories (constant memory in ``K``), only the costs.
    seed : int, numpy.random.Generator or wmrcore.seeds.TrialStreams, optional
        Source of every random draw of the plant (default seed 0).  A
        :class:`~wmrcore.seeds.TrialStreams` gives each trial a stream of its own
        (common random numbers that do not depend on the batch size).
    controller_options : mapping, optional
        Options for a controller given by name (e.g. ``{"psi_dot": "difference"}``).
    **options
        Plant options (noise levels, parameter sets …), validated before simulating.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        On bad input (before simulating), or when the controller returns a command of the
        wrong shape or a non-finite value (naming the sample).
    """
    ctrl, k, ref, T, tf, x0a = _checked(controller, gains, reference, T, tf, x0,
                                        controller_options)
    n = k.shape[0]
    plant_obj = copy.deepcopy(_plants.make(plant, **options))
    rng = _checked_rng(seed, n)
    K = int(np.floor(tf / T + 1e-9))
    t = np.arange(K + 1) * T
    rs = ref.sample(t)
    ctrl.reset(k, T)
    plant_obj.reset(x0a, T, rng)
    offset = float(getattr(ctrl, "control_offset", 0.0) or 0.0)
    rec = _Recorder(K, T, n, offset, plant_obj.estimates, histories=not costs_only)
    _closed_loop(ctrl, plant_obj, rs, t, rec)
    params = {
        "controller": ctrl.name, "controller_class": type(ctrl).__name__,
        "controller_options": ctrl.options(), "reference": {"name": ref.name, **ref.params()},
        "plant": plant_obj.name, "plant_params": plant_obj.params(),
        "T": T, "tf": tf, "steps": K,
        "x0": x0a[0].tolist() if np.all(x0a == x0a[0]) else x0a.tolist(),
        "seed": (None if not isinstance(seed, (int, np.integer, type(None)))
                 else (0 if seed is None else int(seed))),
        "control_offset": offset, "costs_only": costs_only,
    }
    cost, cost_est, cost_pt = rec.costs()
    return SimulationResult(
        controller=ctrl.name, gains=k, gain_names=ctrl.gain_names, t=t, cost=cost,
        cost_estimate=cost_est, cost_control_point=cost_pt, reference=rs, params=params,
        pose=rec.pose, estimate=rec.estimate if rec.estimate is not None else rec.pose,
        covariance=rec.cov, commands=rec.cmd, velocity=rec.vel, sensing=plant_obj.sensing())


def _closed_loop(ctrl: Controller, plant: _plants.Plant, rs: Any, t: np.ndarray,
                 rec: _Recorder) -> None:
    """The loop: at each sample the plant's believed pose and the reference sample go to
    the controller, its command (checked) is held for one cycle; ``rec`` keeps the rest."""
    K = t.size - 1
    for i in range(K + 1):
        believed = plant.observe()
        rec.sample(i, rs.x[i], rs.y[i], plant.pose, believed, plant.covariance)
        if i == K:
            break
        u, r = ctrl.command(float(t[i]), believed, rs.at(i))
        u, r = check_commands(ctrl.name, i, u, r, believed.shape[0])
        plant.step(u, r)
        rec.command(i, u, r, plant.velocity)


def _checked_rng(seed: Any, n: int) -> Any:
    rng = make_rng(seed)
    if not isinstance(rng, np.random.Generator) and len(rng) != n:  # TrialStreams
        raise ValueError(f"seed: TrialStreams of {len(rng)} streams for {n} trials "
                         "(accepted: one stream per trial)")
    return rng


def _checked(controller: Any, gains: Any, reference: Any, T: float, tf: float | None,
             x0: ArrayLike, controller_options: Mapping[str, Any] | None
             ) -> tuple[Controller, np.ndarray, _references.Reference, float, float,
                        np.ndarray]:
    """The simulator's inputs checked (``ValueError`` naming the parameter) and resolved:
    controller (a deep copy), ``(N, k)`` gains, reference, ``T``, ``tf``, ``(N, 3)`` x0."""
    opts = dict(controller_options or {})
    ctrl = copy.deepcopy(usercode.controller(controller, **opts)
                         if usercode.is_spec(controller) else resolve(controller, **opts))
    k = parse_gains(ctrl, gains)
    ref = resolve_reference(reference)
    T = check_positive("T", T)
    if tf is None:
        if ref.duration is None:
            raise ValueError(f"tf must be given for the open-ended reference {ref.name!r}")
        tf = ref.duration
    T, tf = check_horizon(T, tf)
    n = k.shape[0]
    x0a = check_finite_array("x0", x0)
    if x0a.shape == (3,):
        x0a = np.broadcast_to(x0a, (n, 3)).copy()
    elif x0a.shape != (n, 3):
        raise ValueError(f"x0 must have shape (3,) or (N, 3) = ({n}, 3), got {x0a.shape}")
    return ctrl, k, ref, T, tf, x0a


class _Recorder:
    """What one run keeps: the CΦ of eq. 23 summed while it runs (true pose, believed
    pose, C4's control point; one :class:`~wmrcore.cost.CostAccumulator` each) and,
    unless costs only, the histories."""

    def __init__(self, K: int, T: float, n: int, offset: float, estimates: bool,
                 histories: bool) -> None:
        self.offset = offset
        self.acc = CostAccumulator(K + 1, T, (n,))
        self.acc_est = CostAccumulator(K + 1, T, (n,)) if estimates else None
        self.acc_pt = CostAccumulator(K + 1, T, (n,)) if offset else None
        self.pose = self.estimate = self.cov = self.cmd = self.vel = None
        if histories:
            self.pose = np.empty((K + 1, n, 3))
            self.estimate = np.empty((K + 1, n, 3)) if estimates else None
            self.cmd = np.empty((K, n, 2))
            self.vel = np.empty((K, n, 2))
        self.histories = histories

    def sample(self, i: int, xr: Any, yr: Any, true: np.ndarray, believed: np.ndarray,
               covariance: np.ndarray | None) -> None:
        self.acc.add(*point_errors(xr, yr, true))
        if self.acc_est is not None:
            self.acc_est.add(*point_errors(xr, yr, believed))
        if self.acc_pt is not None:
            self.acc_pt.add(*point_errors(xr, yr, true, self.offset))
        if not self.histories:
            return
        self.pose[i] = true
        if self.estimate is not None:
            self.estimate[i] = believed
        if covariance is not None:
            if self.cov is None:
                self.cov = np.full((self.pose.shape[0],) + covariance.shape, np.nan)
            self.cov[i] = covariance

    def command(self, i: int, u: np.ndarray, r: np.ndarray, velocity: np.ndarray) -> None:
        if self.histories:
            self.cmd[i, :, 0] = u
            self.cmd[i, :, 1] = r
            self.vel[i] = velocity

    def costs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        cost = self.acc.value
        cost_est = self.acc_est.value if self.acc_est is not None else cost
        return cost, cost_est, (self.acc_pt.value if self.acc_pt is not None else None)

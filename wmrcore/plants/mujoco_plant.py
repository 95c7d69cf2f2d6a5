"""``plant="mujoco"``: a physics-engine Pioneer 3-AT — four wheels, mass, friction and slip.

The robot of :mod:`wmrcore.plants.mujoco_model` (MuJoCo, Todorov et al. 2012), driven the
way the P3-AT's firmware drives it, ``N`` trials at once:

1. **Command layer** (every control cycle ``T``, commands held): ``(u, r)`` is saturated
   to the firmware's velocity limits and ramped at its acceleration limits exactly as in
   ``plant="mobilesim"`` (:func:`wmrcore.plants.mobilesim.ramp`, limits from
   ``wmrcore/data/pioneer.json``), evaluated at the middle of every physics step; the
   ramped ``(u, r)`` becomes wheel-speed setpoints through the firmware's calibrated
   effective track ``b_eff`` (option ``effective_track``, default ``χ·2c`` with the
   closed form ``χ = 1 + (a/c)²``)::

       ω_R,L = (u ± r·b_eff/2) / R

   (both wheels of a side get the same setpoint).
2. **Physics**: ``T/timestep`` MuJoCo steps (default step 2 ms) with the four wheel
   servos (integrated-velocity: the setpoint integrated into an angle, as a PID speed
   loop would) tracking the setpoints; all trials advance in one call of
   ``mujoco.rollout.rollout`` (independent trajectories, each started with a cold
   constraint-solver warm start, so a trial's result does not depend on the batch).
3. **Wheel encoders**: the joints' angle changes, averaged per side, times the
   firmware's wheel radius give each side's travel ``d_R, d_L``; they enter the existing
   encoder model (:class:`wmrcore.plants.odometry.Odometry`: bias, noise, counts) with the
   firmware's calibration ``b_eff`` as the odometry's track, and then the EKF.  The
   believed pose therefore drifts by the robot's real slip (a turn that differs from the
   calibration) plus the encoder model.

:attr:`pose` is the chassis frame (centre of the wheel rectangle): ``x, y`` and the
continuous yaw ``ψ``; :attr:`velocity` the cycle's mean forward speed and ``Δψ/T``;
:attr:`contacts` the fewest wheels touching the floor at any physics step of the cycle;
:attr:`wheel_speed` the cycle's mean rim speeds ``(v_L, v_R)`` [m/s]; :attr:`applied` the
firmware's ``(u, r)`` setpoint at the end of the cycle; :attr:`engine_time` the wall time
spent inside the engine since :meth:`reset` (for ``benchmarks/bench_mujoco.py``; it enters
no result).  Deterministic: the engine uses no
randomness, and the encoder model draws only from the ``rng`` given to :meth:`reset`.
"""

from __future__ import annotations

import importlib
import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..angles import wrap
from ..validation import check_finite_array, check_int_at_least, check_positive
from . import mujoco_model
from .base import Plant
from .ekf import OdometryEKF, check_covariance
from .mobilesim import MobileSimPlant, ramp, saturate
from .odometry import ODOMETRY_KEYS, Odometry, increment_covariance

__all__ = ["MujocoPlant", "LIMIT_KEYS", "MAX_TIMESTEP"]

#: The firmware limits (validated as in ``plant="mobilesim"``).
LIMIT_KEYS: tuple[str, ...] = ("max_speed", "max_turn_rate", "trans_accel", "trans_decel",
                               "rot_accel", "rot_decel")
#: Largest accepted physics step [s].
MAX_TIMESTEP = 0.01


def _odometry_options(value: Any) -> dict[str, Any] | None:
    if value is None or value is False:
        return None
    if value is True:
        return {}
    if not isinstance(value, Mapping):
        raise ValueError(f"odometry must be True, False, None or a mapping of options "
                         f"({', '.join(ODOMETRY_KEYS)}), got {value!r}")
    fixed = {"track", "wheel_radius"} & set(value)
    if fixed:
        raise ValueError(f"odometry {sorted(fixed)} cannot be set on plant='mujoco': the "
                         "encoders use the firmware's calibration (option effective_track) "
                         "and the model's wheel radius")
    extra = set(value) - set(ODOMETRY_KEYS)
    if extra:
        raise ValueError(f"unknown odometry option(s) {sorted(extra)}; accepted: "
                         f"{', '.join(k for k in ODOMETRY_KEYS if k not in fixed)}")
    return dict(value)


def _yaw(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Yaw of unit quaternions ``(..., 4)`` in MuJoCo's (w, x, y, z) order."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class MujocoPlant(Plant):
    """The physics-engine Pioneer 3-AT (see the module docstring).

    Parameters
    ----------
    friction : float, optional
        Sliding friction coefficient of wheels and floor, > 0 (default 1.0, the ROS
        description's value; an assumption about the floor).
    effective_track : float, optional
        The firmware's calibrated effective track ``b_eff`` [m], > 0 (default
        ``(1 + (a/c)²)·2c = 0.5776 m``), used both to turn ``(u, r)`` into wheel speeds and
        by the odometry.
    timestep : float, optional
        Physics step [s], in (0, 0.01] and dividing the control cycle ``T`` (default
        0.002 s, chosen from the validation in the robot chapter).
    max_speed, max_turn_rate, trans_accel, trans_decel, rot_accel, rot_decel : optional
        The firmware's limits, as for ``plant="mobilesim"`` (defaults from
        ``wmrcore/data/pioneer.json``; accelerations may be ``inf`` or one per trial).
    acceleration_limits : bool
        ``False`` keeps only the velocity limits.
    odometry : bool or mapping, optional
        Wheel-encoder odometry: ``True`` for the defaults or a mapping of
        ``velocity_noise``, ``distance_bias``, ``heading_bias``, ``bias_mode``,
        ``ticks_per_rev`` (its track and wheel radius are the firmware's).  Off by default.
    ekf : bool, optional
        Estimate with the EKF (default: on whenever odometry is on).
    initial_covariance : array_like, shape (3, 3), optional
        EKF initial covariance (default zeros).
    threads : int
        Engine threads for the batch (integer >= 1, default 1).  Results do not depend on
        it: every trial starts each cycle from its own full state and a zero warm start.
    """

    name = "mujoco"

    def __init__(self, friction: float | None = None, effective_track: float | None = None,
                 timestep: float | None = None, max_speed: float | None = None,
                 max_turn_rate: float | None = None, trans_accel: Any = None,
                 trans_decel: Any = None, rot_accel: Any = None, rot_decel: Any = None,
                 acceleration_limits: bool = True,
                 odometry: bool | Mapping[str, Any] | None = None, ekf: bool | None = None,
                 initial_covariance: ArrayLike | None = None, threads: int = 1) -> None:
        mujoco_model.import_mujoco()   # refused here, before any work, without the extra
        data = mujoco_model.load()
        geo = mujoco_model.geometry()
        self.friction = check_positive(
            "friction", data["contact"]["friction"] if friction is None else friction)
        self.effective_track = check_positive(
            "effective_track", geo["track"] * geo["chi"] if effective_track is None
            else effective_track)
        dt = data["physics"]["timestep"] if timestep is None else timestep
        dt = check_positive("timestep", dt)
        if dt > MAX_TIMESTEP:
            raise ValueError(f"timestep must be in (0, {MAX_TIMESTEP}] s, got {dt!r}")
        self.timestep = dt
        firmware = MobileSimPlant(max_speed, max_turn_rate, trans_accel, trans_decel,
                                  rot_accel, rot_decel, acceleration_limits)
        self.limits = firmware.limits
        self.acceleration_limits = firmware.acceleration_limits
        odo = _odometry_options(odometry)
        self.wheel_radius = geo["wheel_radius"]
        self.odometry = None if odo is None else Odometry(
            **odo, track=self.effective_track, wheel_radius=self.wheel_radius)
        if ekf is None:
            ekf = self.odometry is not None
        if not isinstance(ekf, bool):
            raise ValueError(f"ekf must be True, False or None, got {ekf!r}")
        if ekf and self.odometry is None:
            raise ValueError("ekf=True needs odometry on (odometry=True or a mapping)")
        self.use_ekf = ekf
        self.P0 = (np.zeros((3, 3)) if initial_covariance is None else
                   check_covariance("initial_covariance", initial_covariance, 3, strict=False))
        self.estimates = self.odometry is not None
        self.settle_time = float(data["physics"]["settle_time"])
        self.threads = check_int_at_least("threads", threads, 1)
        self.covariance = None
        self.odometry_pose: NDArray[np.float64] | None = None

    # ------------------------------------------------------------------ protocol
    def params(self) -> dict[str, Any]:
        geo = mujoco_model.geometry()
        d = mujoco_model.load()
        lim = {k: (v.tolist() if isinstance(v, np.ndarray) else v)
               for k, v in self.limits.items()}
        return {
            "friction": self.friction, "effective_track": self.effective_track,
            "calibration_chi": self.effective_track / geo["track"],
            "chi_closed_form": geo["chi"], "timestep": self.timestep,
            **lim, "acceleration_limits": self.acceleration_limits,
            "contact": {k: d["contact"][k] for k in ("wheel_geom", "cone", "condim",
                                                      "solref", "solimp")},
            "actuator_kv": d["actuator"]["kv"], "settle_time": self.settle_time,
            "odometry": None if self.odometry is None else self.odometry.params(),
            "ekf": self.use_ekf, "initial_covariance": self.P0.tolist(),
            "threads": self.threads,
            "engine": f"mujoco {mujoco_model.import_mujoco().__version__}",
            "source": "wmrcore/data/p3at_mujoco.json, wmrcore/data/pioneer.json",
        }

    def reset(self, x0: ArrayLike, T: float, rng: np.random.Generator | None = None) -> None:
        """Start ``N`` robots at rest, settled on their wheels, at the poses ``x0`` (N, 3)."""
        mujoco = mujoco_model.import_mujoco()
        self.T = check_positive("T", T)
        nsub = int(round(self.T / self.timestep))
        if nsub < 1 or abs(nsub * self.timestep - self.T) > 1e-9 * self.T:
            raise ValueError(f"timestep must divide the control cycle T = {self.T} s "
                             f"(accepted: T/k for an integer k >= 1), got {self.timestep}")
        self.substeps = nsub
        pose = check_finite_array("x0", x0, (None, 3)).copy()
        n = len(pose)
        for k, v in self.limits.items():
            if isinstance(v, np.ndarray) and v.shape != (n,):
                raise ValueError(f"{k} holds {v.size} per-trial values but the run has "
                                 f"{n} trials")
        self.model = mujoco_model.build(self.friction, self.timestep)
        self.data = mujoco.MjData(self.model)
        self._datas = ([mujoco.MjData(self.model) for _ in range(self.threads)]
                       if self.threads > 1 else self.data)
        self._rollout = importlib.import_module("mujoco.rollout").rollout
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        mujoco.mj_step(m, d, nstep=max(1, int(round(self.settle_time / self.timestep))))
        settled_q = d.qpos.copy()
        self._spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        nstate = mujoco.mj_stateSize(m, self._spec)
        state = np.empty((n, nstate))
        for i, (x, y, psi) in enumerate(pose):
            q = settled_q.copy()
            q[0], q[1] = x, y
            half = np.array([math.cos(0.5 * psi), 0.0, 0.0, math.sin(0.5 * psi)])
            rot = np.empty(4)
            mujoco.mju_mulQuat(rot, half, settled_q[3:7])
            q[3:7] = rot
            mujoco.mj_resetData(m, d)
            d.qpos[:] = q
            d.act[:] = q[7:11]            # the servos' angle setpoints: the wheel angles
            mujoco.mj_getState(m, d, state[i], self._spec)
        self._state = state
        self.engine_time = 0.0
        self._iq = 1                       # qpos starts after the time entry
        self._iv = 1 + m.nq                # qvel after qpos
        self._warm = np.zeros((n, m.nv))
        self._buf = np.empty((n, nsub, nstate))
        self._yaw = _yaw(state[:, self._iq + 3:self._iq + 7])
        self.pose = pose
        self._wheel_angle = state[:, self._iq + 7:self._iq + 11].copy()
        g = mujoco_model.geometry()
        a, c = g["half_wheelbase"], g["half_track"]
        self._wheel_offsets = np.array([[a, c], [-a, c], [a, -c], [-a, -c]])
        self._wheel_height = float(mujoco_model.load()["geometry"]["wheel_height"])
        self._t_mid = ((np.arange(nsub) + 0.5) * self.timestep)[:, None]
        self.state_velocity = np.zeros((n, 2))
        self.velocity = np.zeros((n, 2))
        self.applied = np.zeros((n, 2))
        self.wheel_speed = np.zeros((n, 2))
        self.wheel_setpoint = np.zeros((n, 2))
        self.contacts = self._count_contacts(state[:, None, :]).min(axis=1)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        if self.odometry is not None:
            self.odometry.reset(self.pose, self.T, self.rng)
            self.odometry_pose = self.odometry.pose
            self._Q_in = increment_covariance(self.odometry.wheel_sigma(self.T),
                                              self.odometry.track)
            if self.use_ekf:
                self.ekf = OdometryEKF(self.pose, self.P0, gyro=False)
                self.covariance = self.ekf.covariance

    @property
    def physics_state(self) -> NDArray[np.float64]:
        """A copy of the engine's full physics state of every trial, ``(N, nstate)``."""
        return self._state.copy()

    def observe(self) -> NDArray[np.float64]:
        """The pose the controller acts on: EKF mean, dead reckoning, or the true pose."""
        if self.odometry is None:
            return self.pose
        return self.ekf.mean if self.use_ekf else self.odometry.pose

    def _count_contacts(self, states: NDArray[np.float64]) -> NDArray[np.int64]:
        """Wheels touching the floor ``(N, S)`` in states ``(N, S, nstate)``.

        A wheel sphere touches the plane when its centre is lower than its radius (the
        engine's own sphere–plane test), so this counts MuJoCo's wheel contacts.
        """
        q = states[..., self._iq + 3:self._iq + 7]
        w, x, y, z = (q[..., i] for i in range(4))
        zc = states[..., self._iq + 2]
        # world z of a body-frame point (px, py, h): third row of the rotation matrix
        r20 = 2.0 * (x * z - w * y)
        r21 = 2.0 * (y * z + w * x)
        r22 = 1.0 - 2.0 * (x * x + y * y)
        off = self._wheel_offsets
        zw = (zc[..., None] + r20[..., None] * off[:, 0] + r21[..., None] * off[:, 1]
              + r22[..., None] * self._wheel_height)
        return np.sum(zw < self.wheel_radius, axis=-1)

    def step(self, u_cmd: ArrayLike, r_cmd: ArrayLike) -> None:
        """Apply commands ``(N,)`` for one cycle: firmware, physics, then the encoders."""
        L = self.limits
        uc = saturate(u_cmd, L["max_speed"])
        rc = saturate(r_cmd, L["max_turn_rate"])
        v0 = self.state_velocity
        if self.acceleration_limits:
            um, _ = ramp(v0[:, 0], uc, L["trans_accel"], L["trans_decel"], self._t_mid)
            rm, _ = ramp(v0[:, 1], rc, L["rot_accel"], L["rot_decel"], self._t_mid)
            u1, _ = ramp(v0[:, 0], uc, L["trans_accel"], L["trans_decel"], self.T)
            r1, _ = ramp(v0[:, 1], rc, L["rot_accel"], L["rot_decel"], self.T)
        else:
            um = np.broadcast_to(uc, self._t_mid.shape[:1] + uc.shape)
            rm = np.broadcast_to(rc, um.shape)
            u1, r1 = uc, rc
        half = 0.5 * self.effective_track
        R = self.wheel_radius
        left = ((um - rm * half) / R).T          # (N, nsub) wheel rates [rad/s]
        right = ((um + rm * half) / R).T
        ctrl = np.stack([left, left, right, right], axis=-1)
        t0 = time.perf_counter()
        self._rollout(self.model, self._datas, self._state, ctrl,
                      initial_warmstart=self._warm, state=self._buf,
                      persistent_pool=self.threads > 1)
        self.engine_time += time.perf_counter() - t0
        states = self._buf
        last = states[:, -1, :]
        iq, iv = self._iq, self._iv
        yaw_all = _yaw(states[..., iq + 3:iq + 7])
        vx, vy = states[..., iv], states[..., iv + 1]
        forward = np.mean(vx * np.cos(yaw_all) + vy * np.sin(yaw_all), axis=1)
        yaw1 = yaw_all[:, -1]
        dpsi = wrap(yaw1 - self._yaw)
        self._yaw = yaw1
        self.pose = np.stack([last[:, iq], last[:, iq + 1], self.pose[:, 2] + dpsi], axis=1)
        self.velocity = np.stack([forward, dpsi / self.T], axis=1)
        self.contacts = self._count_contacts(states).min(axis=1)
        angles = last[:, iq + 7:iq + 11]
        dtheta = angles - self._wheel_angle
        self._wheel_angle = angles.copy()
        self._state = last.copy()
        d_left = R * 0.5 * (dtheta[:, 0] + dtheta[:, 1])
        d_right = R * 0.5 * (dtheta[:, 2] + dtheta[:, 3])
        self.wheel_speed = np.stack([d_left, d_right], axis=1) / self.T
        self.state_velocity = np.stack([u1, r1], axis=1)
        self.applied = self.state_velocity.copy()
        self.wheel_setpoint = np.stack([left[:, -1], right[:, -1]], axis=1) * R
        if self.odometry is None:
            return
        ds_enc = 0.5 * (d_right + d_left)
        dpsi_enc = (d_right - d_left) / self.effective_track
        ds_m, dpsi_m = self.odometry.measure(ds_enc, dpsi_enc, self.rng)
        self.odometry_pose = self.odometry.pose
        if self.use_ekf:
            self.ekf.predict(ds_m, dpsi_m, self._Q_in)
            self.covariance = self.ekf.covariance

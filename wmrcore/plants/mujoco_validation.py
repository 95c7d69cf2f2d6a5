"""Validation of ``plant="mujoco"``: steady turns (the effective-track factor χ) and straight runs.

* :func:`steady_turns` drives one robot per (speed, radius) pair with constant commands
  ``u = v``, ``r = v/ρ`` (one batch), lets the firmware ramps and the transient pass, and
  measures over a window

      χ = (v_R − v_L) / (2c · ψ̇)

  from the mean rim speeds of the wheel joints and the body's yaw rate — the robot's
  effective track over its geometric one — beside the closed form ``1 + (a/c)²``
  (:func:`wmrcore.plants.mujoco_model.chi_closed_form`) and the fewest wheels on the floor.
* :func:`straight_run` drives straight at constant speed and compares the pose with
  ``plant="mobilesim"`` (the unicycle with the same firmware limits) under the same
  commands.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..reporting import markdown_table
from ..validation import check_grid_keys, check_nonempty_list, check_positive
from . import make, mujoco_model

__all__ = ["check_grid", "check_window", "TurnResult", "steady_turns", "straight_run",
           "step_study", "CHI_HEADER", "STEP_HEADER", "chi_markdown", "step_markdown",
           "summary_markdown"]

#: Columns of the χ table (:meth:`TurnResult.rows`).
CHI_HEADER: tuple[str, ...] = ("speed_m_s", "radius_m", "chi_measured", "chi_predicted",
                               "relative_error", "yaw_rate_ratio", "contacts_min")
#: Columns of the physics-step study (:func:`step_study`).
STEP_HEADER: tuple[str, ...] = ("timestep_s", "chi_min", "chi_max", "chi_max_rel_error",
                                "straight_relative", "straight_across_m", "contacts_min",
                                "chi_max_change_from_finest",
                                "straight_change_from_finest")


@dataclass(frozen=True)
class TurnResult:
    """Steady turns: one entry per (speed, radius) pair, in row-major order."""

    speed: NDArray[np.float64]
    radius: NDArray[np.float64]
    chi: NDArray[np.float64]
    chi_predicted: float
    yaw_rate: NDArray[np.float64]
    yaw_rate_command: NDArray[np.float64]
    contacts_min: NDArray[np.int64]

    def rows(self) -> list[list[Any]]:
        """``[speed, radius, chi, chi_predicted, relative error, yaw ratio, contacts]``."""
        return [[float(v), float(p), float(c), self.chi_predicted,
                 float(c / self.chi_predicted - 1.0), float(w / wc), int(k)]
                for v, p, c, w, wc, k in zip(self.speed, self.radius, self.chi,
                                             self.yaw_rate, self.yaw_rate_command,
                                             self.contacts_min, strict=True)]


def check_window(duration: float, window: float) -> tuple[float, float]:
    """A steady turn's duration and the final window measured, checked: both ``> 0`` and
    ``window < duration`` (the pipeline calls it on a notebook's effective parameters
    before any notebook runs).

    Raises
    ------
    ValueError
        Naming the parameter and its accepted range.
    """
    duration = check_positive("duration", duration)
    window = check_positive("window", window)
    if window >= duration:
        raise ValueError(f"window must be < duration = {duration} s, got {window}")
    return duration, window


def steady_turns(speeds: Any, radii: Any, duration: float = 8.0, window: float = 4.0,
                 T: float = 0.1, **options: Any) -> TurnResult:
    """χ measured in steady turns over ``speeds × radii`` (one batch of trials).

    Parameters
    ----------
    speeds, radii : sequence of float
        Forward speeds [m/s] and path radii [m], > 0.
    duration, window : float
        Run length and the final window measured [s], ``0 < window < duration``.
    T : float
        Control cycle [s].
    **options
        Options of ``plant="mujoco"`` (``friction``, ``timestep``, ``effective_track`` …).

    Returns
    -------
    TurnResult
    """
    v = np.array([check_positive("speed", s) for s in np.atleast_1d(speeds)], dtype=float)
    rho = np.array([check_positive("radius", s) for s in np.atleast_1d(radii)], dtype=float)
    duration, window = check_window(duration, window)
    V, P = (a.ravel() for a in np.meshgrid(v, rho, indexing="ij"))
    r_cmd = V / P
    plant = make("mujoco", **options)
    n = len(V)
    plant.reset(np.zeros((n, 3)), T, np.random.default_rng(0))
    K = int(round(duration / T))
    start = K - int(round(window / T))
    wheels = np.zeros((n, 2))
    contacts = np.full(n, 4)
    psi0 = plant.pose[:, 2].copy()
    for k in range(K):
        if k == start:
            psi0 = plant.pose[:, 2].copy()
        plant.step(V, r_cmd)
        if k >= start:
            wheels += plant.wheel_speed
            contacts = np.minimum(contacts, plant.contacts)
    steps = K - start
    yaw_rate = (plant.pose[:, 2] - psi0) / (steps * T)
    wheels /= steps
    geo = mujoco_model.geometry()
    chi = (wheels[:, 1] - wheels[:, 0]) / (geo["track"] * yaw_rate)
    return TurnResult(speed=V, radius=P, chi=chi, chi_predicted=geo["chi"],
                      yaw_rate=yaw_rate, yaw_rate_command=r_cmd, contacts_min=contacts)


def straight_run(speed: float = 0.2, duration: float = 20.0, T: float = 0.1,
                 **options: Any) -> dict[str, float]:
    """Drive straight at ``speed`` and compare with ``plant="mobilesim"`` (same commands).

    Returns
    -------
    dict
        ``distance`` travelled by the unicycle [m]; ``along`` and ``across`` — the physics
        robot's position error along and across the path [m]; ``heading`` error [rad];
        ``relative`` = ``along / distance``; ``contacts_min``.
    """
    speed = check_positive("speed", speed)
    duration = check_positive("duration", duration)
    robot = make("mujoco", **options)
    ref = make("mobilesim")
    x0 = np.zeros((1, 3))
    rng = np.random.default_rng(0)
    robot.reset(x0, T, rng)
    ref.reset(x0, T, rng)
    u = np.array([speed])
    r = np.zeros(1)
    contacts = 4
    for _ in range(int(round(duration / T))):
        robot.step(u, r)
        ref.step(u, r)
        contacts = min(contacts, int(robot.contacts.min()))
    d = robot.pose[0] - ref.pose[0]
    dist = float(ref.pose[0, 0])
    return {"distance": dist, "along": float(d[0]), "across": float(d[1]),
            "heading": float(d[2]), "relative": float(d[0] / dist),
            "contacts_min": float(contacts)}


def step_study(timesteps: Any, speeds: Any, radii: Any, duration: float = 8.0,
               window: float = 4.0, straight_speed: float = 0.2,
               straight_duration: float = 20.0, **options: Any
               ) -> tuple[list[list[Any]], dict[float, TurnResult]]:
    """χ and the straight-line error against the physics step (how the step is chosen).

    Returns
    -------
    rows : list of lists
        One row per step (finest first), columns :data:`STEP_HEADER`; the last two are
        the largest relative change of χ over the turns and the change of the straight
        run's relative distance error, both against the finest step.
    turns : dict
        The :class:`TurnResult` of every step.
    """
    rows, turns = [], {}
    for dt in timesteps:
        dt = check_positive("timestep", dt)
        t = steady_turns(speeds, radii, duration, window, timestep=dt, **options)
        s = straight_run(straight_speed, straight_duration, timestep=dt, **options)
        err = np.abs(t.chi / t.chi_predicted - 1.0)
        rows.append([dt, float(t.chi.min()), float(t.chi.max()), float(err.max()),
                     s["relative"], s["across"],
                     int(min(int(t.contacts_min.min()), int(s["contacts_min"])))])
        turns[dt] = t
    rows.sort(key=lambda r: r[0])
    finest = rows[0][0]
    for r in rows:
        r.append(float(np.max(np.abs(turns[r[0]].chi / turns[finest].chi - 1.0))))
        r.append(float(r[4] - rows[0][4]))
    return rows, turns


def chi_markdown(turns: TurnResult, timestep: float, duration: float, window: float) -> str:
    """The χ table (speed × radius, measured and predicted) as a Markdown table."""
    head = ["speed [m/s]", "path radius [m]", "χ measured", "χ = 1 + (a/c)²",
            "difference", "yaw rate / command", "wheels on the floor (fewest)"]
    body = [[f"{r[0]:g}", f"{r[1]:g}", f"{r[2]:.4f}", f"{r[3]:.4f}", f"{100 * r[4]:+.2f} %",
             f"{r[5]:.4f}", str(r[6])] for r in turns.rows()]
    return (markdown_table(head, body, ["right"] * len(head))
            + f"\nPhysics step {1000 * timestep:g} ms; each turn runs {duration:g} s from "
            f"rest and is measured over its last {window:g} s, after the firmware's "
            "ramps.\n")


def step_markdown(rows: list[list[Any]]) -> str:
    """The physics-step study as a Markdown table."""
    finest = 1000 * min(r[0] for r in rows)
    head = ["physics step [ms]", "χ range", "largest χ difference from 1 + (a/c)²",
            f"largest χ change from {finest:g} ms", "straight run: distance error",
            f"its change from {finest:g} ms", "drift across [mm]",
            "wheels on the floor (fewest)"]
    body = [[f"{1000 * r[0]:g}", f"{r[1]:.4f} – {r[2]:.4f}", f"{100 * r[3]:.2f} %",
             f"{100 * r[7]:.3f} %", f"{100 * r[4]:+.3f} %", f"{100 * r[8]:+.3f} %",
             f"{1000 * r[5]:.3f}", str(r[6])] for r in rows]
    return markdown_table(head, body, ["right"] * len(head))


def summary_markdown(main: TurnResult, low: TurnResult, friction: float,
                     step_rows: list[list[Any]], timestep: float) -> str:
    """The validation's findings in sentences (numbers from the runs, nothing typed in)."""
    pred = main.chi_predicted
    dev = np.abs(main.chi / pred - 1.0)
    dev_low = np.abs(low.chi / pred - 1.0)
    ratio = main.yaw_rate / main.yaw_rate_command
    worst = int(np.argmax(dev_low))
    rows = sorted(step_rows, key=lambda r: r[0])
    chosen = [r for r in rows if r[0] == timestep][0]
    contacts = int(min(main.contacts_min.min(), low.contacts_min.min(), chosen[6]))
    return (
        f"Measured χ lies between {main.chi.min():.4f} and {main.chi.max():.4f}, within "
        f"{100 * dev.max():.2f} % of the closed form {pred:.4f}, with at least {contacts} "
        f"wheels on the floor at every physics step of every turn; the calibrated firmware "
        f"turns the robot at {ratio.min():.4f}–{ratio.max():.4f} times the commanded rate. "
        f"At friction {friction:g} χ lies between {low.chi.min():.4f} and "
        f"{low.chi.max():.4f} (largest difference {100 * dev_low.max():.2f} %, at "
        f"{low.speed[worst]:g} m/s on the {low.radius[worst]:g} m radius). Driving straight, "
        f"the robot's distance differs from the unicycle's by {100 * chosen[4]:+.3f} % and "
        f"it drifts {1000 * abs(chosen[5]):.3f} mm across the line "
        f"(physics step {1000 * timestep:g} ms).\n")


def check_grid(grid: Any) -> None:
    """Check the validation notebook's ``grid`` (``speeds``, ``radii``, ``timesteps`` [s]
    and an optional ``friction_check``) before any work, each entry by the plant's own
    option checks.

    Raises
    ------
    ValueError
        Naming the grid entry and the accepted values.
    """
    check_grid_keys("grid", grid, ("speeds", "radii", "timesteps", "friction_check"))
    for name in ("speeds", "radii", "timesteps"):
        for x in check_nonempty_list(f"grid[{name!r}]", grid.get(name)):
            check_positive(f"grid[{name!r}]", x)
    for step in grid["timesteps"]:
        make("mujoco", timestep=step)
    if "friction_check" in grid:
        make("mujoco", friction=grid["friction_check"])

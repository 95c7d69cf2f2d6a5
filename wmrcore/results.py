"""The result of a closed-loop run: raw arrays, named accessors, the parameters used."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .references import RefSample

__all__ = ["SimulationResult"]


@dataclass
class SimulationResult:
    """Histories and costs of ``N`` trials of one controller on one reference.

    Arrays are time-first: ``K + 1`` samples ``t_k = kT`` (``k = 0 … K``) and ``N``
    trials.  In costs-only mode the histories are ``None``.

    Attributes
    ----------
    controller : str
        Controller name.
    gains : numpy.ndarray, shape (N, k)
        Gains of each trial; columns :attr:`gain_names`.
    gain_names : tuple of str
    t : numpy.ndarray, shape (K+1,)
        Sample times [s].
    cost : numpy.ndarray, shape (N,)
        CΦ of eq. 23 (trapezoid rule) of the **true** axle-centre position: how well the
        robot tracked.  The cost every table and claim of the book uses.
    cost_estimate : numpy.ndarray, shape (N,)
        CΦ of the pose the controller **believed** (its odometry/EKF estimate): how well
        the controller thinks it tracked.  Equal to :attr:`cost` where the controller sees
        the true pose (:attr:`sensing` ``"true pose"``: the kinematic and MobileSim-like
        plants, and the robot models without odometry); on the robot with odometry the
        two differ by the drift of the estimate.
    cost_control_point : numpy.ndarray or None, shape (N,)
        CΦ of the point ``control_offset`` ahead of the axle (C4), else None.
    pose : numpy.ndarray or None, shape (K+1, N, 3)
        True pose ``(x, y, ψ)``.
    estimate : numpy.ndarray or None, shape (K+1, N, 3)
        Believed pose (the same array as :attr:`pose` on a noiseless plant).
    covariance : numpy.ndarray or None, shape (K+1, N, 3, 3)
        Estimate covariance where the plant provides one.
    commands : numpy.ndarray or None, shape (K, N, 2)
        Commanded ``(u, r)`` held over ``[t_k, t_{k+1})``.
    velocity : numpy.ndarray or None, shape (K, N, 2)
        The ``(u, r)`` the robot actually had over each cycle (after limits/dynamics).
    reference : RefSample
        The reference at the sample times.
    params : dict
        Everything that produced the run (controller options, plant, T, tf, x0, seed …).
    sensing : str
        What the controller acted on (:meth:`wmrcore.plants.base.Plant.sensing`):
        ``"true pose"``, ``"wheel odometry, EKF"`` …
    """

    controller: str
    gains: NDArray[np.float64]
    gain_names: tuple[str, ...]
    t: NDArray[np.float64]
    cost: NDArray[np.float64]
    cost_estimate: NDArray[np.float64]
    cost_control_point: NDArray[np.float64] | None
    reference: RefSample
    params: dict[str, Any] = field(default_factory=dict)
    pose: NDArray[np.float64] | None = None
    estimate: NDArray[np.float64] | None = None
    covariance: NDArray[np.float64] | None = None
    commands: NDArray[np.float64] | None = None
    velocity: NDArray[np.float64] | None = None
    sensing: str = "true pose"

    @property
    def n_trials(self) -> int:
        return int(self.gains.shape[0])

    def _hist(self) -> NDArray[np.float64]:
        if self.pose is None:
            raise ValueError("this result was computed with costs_only=True: no histories")
        return self.pose

    @property
    def x(self) -> NDArray[np.float64]:
        """True x [m], shape (K+1, N)."""
        return self._hist()[..., 0]

    @property
    def y(self) -> NDArray[np.float64]:
        """True y [m], shape (K+1, N)."""
        return self._hist()[..., 1]

    @property
    def psi(self) -> NDArray[np.float64]:
        """True heading ψ [rad] (continuous), shape (K+1, N)."""
        return self._hist()[..., 2]

    @property
    def ex(self) -> NDArray[np.float64]:
        """``e_x = x_ref − x`` [m] (true pose), shape (K+1, N)."""
        return self.reference.x[:, None] - self.x

    @property
    def ey(self) -> NDArray[np.float64]:
        """``e_y = y_ref − y`` [m] (true pose), shape (K+1, N)."""
        return self.reference.y[:, None] - self.y

    @property
    def u(self) -> NDArray[np.float64]:
        """Commanded linear velocity [m/s], shape (K, N)."""
        if self.commands is None:
            raise ValueError("this result was computed with costs_only=True: no histories")
        return self.commands[..., 0]

    @property
    def r(self) -> NDArray[np.float64]:
        """Commanded angular velocity [rad/s], shape (K, N)."""
        if self.commands is None:
            raise ValueError("this result was computed with costs_only=True: no histories")
        return self.commands[..., 1]

    def best(self) -> int:
        """Index of the trial with the lowest :attr:`cost`."""
        return int(np.argmin(self.cost))

    def summary(self, trial: int = 0) -> dict[str, Any]:
        """Cost and final errors of one trial as plain floats (JSON-ready).

        Keys: ``controller``, ``gains``, ``sensing``, ``cost`` (CΦ of the true pose),
        ``cost_estimate`` (CΦ of the believed pose) **only where the controller acted on
        an estimate** (elsewhere it equals ``cost``), ``cost_control_point`` (C4's point
        ahead), ``final_ex``, ``final_ey`` (with histories).
        """
        out: dict[str, Any] = {
            "controller": self.controller,
            "gains": dict(zip(self.gain_names, map(float, self.gains[trial]), strict=True)),
            "sensing": self.sensing,
            "cost": float(self.cost[trial]),
        }
        if self.sensing != "true pose":
            out["cost_estimate"] = float(self.cost_estimate[trial])
        if self.cost_control_point is not None:
            out["cost_control_point"] = float(self.cost_control_point[trial])
        if self.pose is not None:
            out["final_ex"] = float(self.ex[-1, trial])
            out["final_ey"] = float(self.ey[-1, trial])
        return out

    def columns(self) -> dict[str, NDArray[Any]]:
        """The histories as a long table of equal-length columns, one row per (trial,
        sample) — trial 0's ``K + 1`` samples first (as python-control's
        ``TimeResponseData.to_pandas`` lays out its traces).

        Columns: ``trial``, ``t`` [s], the true pose ``x``, ``y`` [m], ``psi`` [rad], the
        reference ``x_ref``, ``y_ref`` [m], the errors ``ex``, ``ey`` [m] of eq. 23, the
        believed pose ``x_est``, ``y_est``, ``psi_est`` (where the controller acted on an
        estimate), the commands ``u`` [m/s], ``r`` [rad/s] held over ``[t_k, t_{k+1})`` and
        the velocity the robot had, ``u_actual``, ``r_actual`` (both NaN at the last
        sample, which starts no interval).

        Raises
        ------
        ValueError
            For a result computed with ``costs_only=True`` (no histories).
        """
        pose = self._hist()
        k1, n = pose.shape[:2]
        cols: dict[str, NDArray[Any]] = {
            "trial": np.repeat(np.arange(n), k1), "t": np.tile(self.t, n)}

        def flat(a: NDArray[np.float64]) -> NDArray[np.float64]:   # (K+1, N) -> trial-major
            return np.asarray(a, dtype=float).T.reshape(-1)

        def held(a: NDArray[np.float64] | None) -> NDArray[np.float64]:   # (K, N) -> padded
            pad = np.full((k1, n), np.nan)
            if a is not None:
                pad[:-1] = a
            return flat(pad)

        cols.update(x=flat(self.x), y=flat(self.y), psi=flat(self.psi),
                    x_ref=np.tile(np.asarray(self.reference.x, dtype=float), n),
                    y_ref=np.tile(np.asarray(self.reference.y, dtype=float), n),
                    ex=flat(self.ex), ey=flat(self.ey))
        if self.sensing != "true pose" and self.estimate is not None:
            for j, name in enumerate(("x_est", "y_est", "psi_est")):
                cols[name] = flat(self.estimate[..., j])
        for j, name in enumerate(("u", "r")):
            cols[name] = held(None if self.commands is None else self.commands[..., j])
        for j, name in enumerate(("u_actual", "r_actual")):
            cols[name] = held(None if self.velocity is None else self.velocity[..., j])
        return cols

    def to_pandas(self) -> Any:
        """The histories as a ``pandas.DataFrame`` (the columns of :meth:`columns`).

        pandas is optional: without it this raises an ``ImportError`` that says so and
        points to :meth:`to_csv`, which needs nothing beyond the standard library.
        """
        try:
            import pandas
        except ImportError as exc:
            raise ImportError("SimulationResult.to_pandas() needs pandas (pip install "
                              "pandas); to_csv(path) writes the same table without it"
                              ) from exc
        return pandas.DataFrame(self.columns())

    def to_csv(self, path: Any) -> Any:
        """Write :meth:`columns` as a CSV file (header row, numbers with every digit).

        Parameters
        ----------
        path : path-like
            The file to write (its folder must exist).

        Returns
        -------
        pathlib.Path
        """
        import csv
        from pathlib import Path

        cols = self.columns()
        out = Path(path)
        with out.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            for row in zip(*cols.values(), strict=True):
                w.writerow([repr(v.item()) if isinstance(v, np.floating) else int(v)
                            for v in row])
        return out

    def plot(self, trial: int = 0, ax=None):
        """Path of one trial against the reference (see :mod:`wmrcore.plotting`)."""
        from .plotting import plot_paths

        return plot_paths({self.controller: self}, trial=trial, ax=ax)

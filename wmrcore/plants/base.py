"""The plant protocol: what :func:`wmrcore.simulate` drives.

A plant holds the state of ``N`` robots (one per trial) and advances them by one control
cycle ``T`` with the commands held (zero-order hold):

* :meth:`Plant.reset` ``(x0, T, rng)`` — start ``N = len(x0)`` robots at poses
  ``x0 (N, 3)``; ``rng`` is the run's :class:`numpy.random.Generator` (the only source of
  randomness a plant may use).
* :meth:`Plant.observe` ``() -> (N, 3)`` — the pose the controller acts on (the true pose
  on a noiseless plant, the odometry/EKF estimate on the robot).
* :meth:`Plant.step` ``(u_cmd, r_cmd)`` — apply commands ``(N,)`` for one cycle.
* attributes :attr:`Plant.pose` (true pose ``(N, 3)``), :attr:`Plant.velocity`
  (``(N, 2)``: the ``(u, r)`` the robot actually had over the last cycle) and
  :attr:`Plant.covariance` (``(N, 3, 3)`` estimate covariance, or ``None``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Plant"]


class Plant:
    """Base class of the plants (see the module docstring for the protocol)."""

    name: str = "plant"
    pose: NDArray[np.float64]
    velocity: NDArray[np.float64]
    covariance: NDArray[np.float64] | None = None
    #: True when :meth:`observe` can differ from :attr:`pose` (estimation on board).
    estimates: bool = False

    def params(self) -> dict[str, Any]:
        """Parameters of this plant (for provenance records)."""
        return {}

    def sensing(self) -> str:
        """What the controller acts on, in words (for output lines and tables).

        Returns
        -------
        str
            ``"true pose"`` on a plant without estimation (:attr:`estimates` False);
            otherwise the sensors and the estimator, e.g. ``"wheel odometry, EKF"``,
            ``"wheel odometry + gyro, EKF"`` or ``"wheel odometry, dead reckoning"`` (read
            from the attributes ``gyro``, ``fix`` and ``use_ekf`` where the plant has
            them).
        """
        if not self.estimates:
            return "true pose"
        sensors = ["wheel odometry"]
        sensors += [label for attr, label in (("gyro", "gyro"), ("fix", "position fix"))
                    if getattr(self, attr, None) is not None]
        estimator = "EKF" if getattr(self, "use_ekf", False) else "dead reckoning"
        return f"{' + '.join(sensors)}, {estimator}"

    def reset(self, x0: NDArray[np.float64], T: float, rng: np.random.Generator) -> None:
        raise NotImplementedError

    def observe(self) -> NDArray[np.float64]:
        return self.pose

    def step(self, u_cmd: NDArray[np.float64], r_cmd: NDArray[np.float64]) -> None:
        raise NotImplementedError

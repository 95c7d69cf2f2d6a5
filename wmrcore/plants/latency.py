"""Command latency: whole control cycles of delay between a controller and any plant.

``plant options: latency=L`` (an integer ``L >= 0``, default 0) delays every command by
``L`` control cycles: the command the controller computes at sample ``k`` is applied by
the plant over ``[t_{k+L}, t_{k+L+1})``.  Over the first ``L`` cycles, before any command
has arrived, the plant applies **zero commands** (``u = r = 0``: the robot, started at
rest, stays where it is until the first command arrives).  ``L = 0`` is the undelayed
plant itself (no wrapper is built, so nothing changes for existing runs).

The delay is a FIFO of ``L`` command pairs in front of the plant (:class:`Delayed`), the
same for every plant (``"kinematic"``, ``"mobilesim"``, ``"pioneer"`` or an instance of
your own); the controller still observes the plant's current (true or estimated) pose.

**An assumption.**  The paper runs the controllers in MATLAB on a computer and sends the
commands to the robot over Ethernet (Section 5); some delay between the pose a command
is computed from and the moment it acts is therefore plausible, but the paper does not
state one.  ``latency`` lets a study ask what one or more cycles of it would do; its
default 0 is not a claim either.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .base import Plant

__all__ = ["Delayed", "check_latency", "shift_commands"]


def check_latency(latency: object) -> int:
    """Return ``latency`` as an int, or raise unless it is an integer ``>= 0``.

    Raises
    ------
    ValueError
        Naming ``latency`` and the accepted range (whole control cycles, integer >= 0).
    """
    if isinstance(latency, bool) or not isinstance(latency, (int, np.integer)):
        raise ValueError("latency must be an integer number of control cycles >= 0 "
                         f"(accepted range 0, 1, 2, ...), got {latency!r}")
    if int(latency) < 0:
        raise ValueError("latency must be an integer number of control cycles >= 0 "
                         f"(accepted range 0, 1, 2, ...), got {int(latency)}")
    return int(latency)


class Delayed(Plant):
    """A plant whose commands arrive ``latency`` control cycles late.

    Parameters
    ----------
    plant : Plant
        The plant that finally applies the commands (not copied).
    latency : int
        Delay in whole control cycles, ``>= 1`` here (``make`` builds no wrapper for 0).

    Notes
    -----
    :meth:`step` ``(u, r)`` pushes the new command into a FIFO and lets the inner plant
    apply the command pushed ``latency`` steps earlier; the FIFO starts full of zero
    commands at :meth:`reset`.  :attr:`pose`, :attr:`velocity`, :attr:`covariance`,
    :meth:`observe` and every other attribute are the inner plant's.
    """

    def __init__(self, plant: Plant, latency: int) -> None:
        latency = check_latency(latency)
        if latency < 1:
            raise ValueError(f"Delayed needs latency >= 1 (accepted range 1, 2, ...), got "
                             f"{latency}; latency 0 is the plant itself")
        if not isinstance(plant, Plant):
            raise ValueError(f"plant must be a Plant instance, got {type(plant).__name__}")
        self.inner = plant
        self.latency = latency
        self.name = plant.name
        self._fifo: deque[tuple[NDArray[np.float64], NDArray[np.float64]]] = deque()

    # -- delegated state
    @property
    def pose(self) -> NDArray[np.float64]:  # type: ignore[override]
        return self.inner.pose

    @property
    def velocity(self) -> NDArray[np.float64]:  # type: ignore[override]
        return self.inner.velocity

    @property
    def covariance(self) -> NDArray[np.float64] | None:  # type: ignore[override]
        return self.inner.covariance

    @property
    def estimates(self) -> bool:  # type: ignore[override]
        return self.inner.estimates

    def __getattr__(self, name: str) -> Any:
        # only reached for attributes not found on the wrapper (e.g. state_velocity)
        if name.startswith("_") or name == "inner":
            raise AttributeError(name)
        return getattr(self.inner, name)

    def sensing(self) -> str:
        """The wrapped plant's :meth:`~wmrcore.plants.base.Plant.sensing`."""
        return self.inner.sensing()

    def params(self) -> dict[str, Any]:
        return {**self.inner.params(), "latency": self.latency,
                "latency_rule": "command of sample k applied at sample k + latency; zero "
                                "commands before the first one arrives (assumption, not "
                                "stated in the paper)"}

    def reset(self, x0: NDArray[np.float64], T: float, rng: np.random.Generator) -> None:
        self.inner.reset(x0, T, rng)
        n = len(self.inner.pose)
        self._fifo = deque((np.zeros(n), np.zeros(n)) for _ in range(self.latency))

    def observe(self) -> NDArray[np.float64]:
        return self.inner.observe()

    def step(self, u_cmd: NDArray[np.float64], r_cmd: NDArray[np.float64]) -> None:
        self._fifo.append((np.array(u_cmd, dtype=float), np.array(r_cmd, dtype=float)))
        u, r = self._fifo.popleft()
        self.inner.step(u, r)

    def applied_commands(self, commands: NDArray[np.float64]) -> NDArray[np.float64]:
        """The commands the inner plant applied, from the controller's ``(K, N, 2)``."""
        return shift_commands(commands, self.latency)


def shift_commands(commands: NDArray[np.float64], latency: int) -> NDArray[np.float64]:
    """``(K, N, 2)`` controller commands → the ones applied with ``latency`` cycles of delay.

    Row ``k`` of the result is ``commands[k - latency]`` (zeros for ``k < latency``).
    """
    latency = check_latency(latency)
    c = np.asarray(commands, dtype=float)
    if latency == 0:
        return c.copy()
    out = np.zeros_like(c)
    if latency < c.shape[0]:
        out[latency:] = c[:-latency]
    return out

"""Reference trajectories with analytic derivatives.

A reference is a smooth planar path ``p_ref(t) = (x_ref, y_ref)``.  Its sample at time
``t`` carries the first and second derivatives, the reference heading
``ψ_ref = atan2(ẏ_ref, ẋ_ref)``, its rate ``ψ̇_ref = (ẋÿ − ẏẍ)/(ẋ² + ẏ²)`` and the reference
speed ``u_ref = |ṗ_ref|`` — everything the six controllers of the paper need
(eq. 2, Table 2).

The paper (Sections 5.1 and 5.2) gives only the start points of its trajectories; the
amplitude, period and speed are open and chosen here (see the book's chapter
"Errata and assumptions").

**Your own trajectory.**  Subclass :class:`Reference` and implement its public hook
:meth:`Reference.evaluate` (a frozen dataclass, as the built-in ones are), or wrap a plain
function ``fn(t, **params) -> (x, y, ẋ, ẏ, ẍ, ÿ)`` with :func:`custom` — the book's
chapter "Test your own controller" has a worked example.  Where only text can name it
(``simulate --reference``), it is ``module:attr`` or ``path/to/file.py:attr``
(:func:`wmrcore.usercode.reference`).
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .validation import check_choice, check_finite_array, check_positive

__all__ = [
    "RefSample",
    "Reference",
    "sinusoid",
    "circle",
    "figure_eight",
    "line",
    "custom",
    "FunctionReference",
    "get",
    "build",
    "NAMES",
]


@dataclass(frozen=True)
class RefSample:
    """Reference sampled at one or more times.

    Every field has the shape of the time argument (a scalar ``float`` array for one
    time, ``(K,)`` for ``K`` times).

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    x, y : numpy.ndarray
        Position [m].
    dx, dy : numpy.ndarray
        Velocity ẋ_ref, ẏ_ref [m/s].
    ddx, ddy : numpy.ndarray
        Acceleration ẍ_ref, ÿ_ref [m/s²].
    psi : numpy.ndarray
        Reference heading ``atan2(ẏ_ref, ẋ_ref)``, unwrapped along a time vector [rad].
    dpsi : numpy.ndarray
        Reference turn rate ψ̇_ref = r_ref [rad/s].
    speed : numpy.ndarray
        Reference speed ``u_ref = |ṗ_ref|`` [m/s].
    """

    t: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    dx: NDArray[np.float64]
    dy: NDArray[np.float64]
    ddx: NDArray[np.float64]
    ddy: NDArray[np.float64]
    psi: NDArray[np.float64]
    dpsi: NDArray[np.float64]
    speed: NDArray[np.float64]

    def at(self, k: int) -> RefSample:
        """Return the ``k``-th sample of a time-vector sample (fields become 0-d arrays)."""
        return RefSample(*(np.asarray(getattr(self, f)[k]) for f in _FIELDS))


_FIELDS = ("t", "x", "y", "dx", "dy", "ddx", "ddy", "psi", "dpsi", "speed")


@dataclass(frozen=True)
class Reference:
    """An analytic reference trajectory.

    Subclasses implement the public hook :meth:`evaluate` (position, velocity and
    acceleration at given times); :meth:`sample` derives the heading, turn rate and speed
    from them.  :func:`custom` wraps a plain function instead.

    Attributes
    ----------
    name : str
        Short name ("sinusoid", "circle", ...).
    duration : float or None
        Natural duration [s] (one lap for a circle), or None for an open-ended path.
    """

    name: str = field(init=False, default="reference")

    @property
    def duration(self) -> float | None:
        return None

    def params(self) -> dict[str, object]:
        """The parameters that define this reference (for provenance records)."""
        return {k: v for k, v in self.__dict__.items()}

    def evaluate(self, t: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """Position, velocity and acceleration at the times ``t`` — the hook a reference of
        your own implements.

        Parameters
        ----------
        t : numpy.ndarray
            Times [s], any shape (a 0-d array for one time).

        Returns
        -------
        tuple of six numpy.ndarray
            ``(x, y, ẋ, ẏ, ẍ, ÿ)`` [m, m/s, m/s²], each of the shape of ``t`` (or a scalar,
            broadcast to it): the derivatives analytic, not differenced — the controllers
            use them as the feedforward of eq. 2 and Table 2.
        """
        raise NotImplementedError(f"{type(self).__name__} must implement evaluate(t) -> "
                                  "(x, y, dx, dy, ddx, ddy)")

    def sample(self, t: ArrayLike) -> RefSample:
        """Sample the reference at time(s) ``t``.

        Parameters
        ----------
        t : array_like
            Time or times [s]; scalar or shape ``(K,)``.

        Returns
        -------
        RefSample
            Position, derivatives, heading and rate, each of the shape of ``t``.
        """
        tt = check_finite_array("t", t)
        x, y, dx, dy, ddx, ddy = (np.broadcast_to(a, tt.shape).astype(float)
                                  for a in self.evaluate(tt))
        psi = np.arctan2(dy, dx)
        if psi.ndim == 1 and psi.size > 1:
            psi = np.unwrap(psi)
        v2 = dx * dx + dy * dy
        with np.errstate(invalid="ignore", divide="ignore"):
            dpsi = np.where(v2 > 1e-12, (dx * ddy - dy * ddx) / np.where(v2 > 1e-12, v2, 1.0), 0.0)
        return RefSample(tt, x, y, dx, dy, ddx, ddy, psi, dpsi, np.sqrt(v2))


@dataclass(frozen=True)
class Sinusoid(Reference):
    """``x_ref = x0 + vx·t``, ``y_ref = y0 + A·sin(2πt/P)`` (paper Section 5.1)."""

    x0: float = 1.0
    y0: float = 1.0
    vx: float = 0.1
    amplitude: float = 0.5
    period: float = 30.0
    name: str = field(init=False, default="sinusoid")

    def evaluate(self, t):
        w = 2.0 * math.pi / self.period
        s, c = np.sin(w * t), np.cos(w * t)
        return (self.x0 + self.vx * t, self.y0 + self.amplitude * s,
                np.full_like(t, self.vx), self.amplitude * w * c,
                np.zeros_like(t), -self.amplitude * w * w * s)


@dataclass(frozen=True)
class Circle(Reference):
    """Counter-clockwise circle at constant speed, beginning at ``start`` (Section 5.2)."""

    radius: float = 1.5
    start: tuple[float, float] = (1.0, 0.5)
    speed: float = 0.2
    center: tuple[float, float] = (1.0, 2.0)
    name: str = field(init=False, default="circle")

    @property
    def duration(self) -> float:
        """One full lap, ``2πR/speed`` [s]."""
        return 2.0 * math.pi * self.radius / self.speed

    def evaluate(self, t):
        cx, cy = self.center
        phi0 = math.atan2(self.start[1] - cy, self.start[0] - cx)
        w = self.speed / self.radius
        ph = phi0 + w * t
        R = self.radius
        c, s = np.cos(ph), np.sin(ph)
        return (cx + R * c, cy + R * s, -R * w * s, R * w * c, -R * w * w * c, -R * w * w * s)


@dataclass(frozen=True)
class FigureEight(Reference):
    """Lemniscate of Gerono: ``x = x0 + a·sin(ωt)``, ``y = y0 + a·sin(ωt)cos(ωt)``."""

    x0: float = 1.0
    y0: float = 1.0
    size: float = 1.5
    period: float = 60.0
    name: str = field(init=False, default="figure_eight")

    @property
    def duration(self) -> float:
        return float(self.period)

    def evaluate(self, t):
        w = 2.0 * math.pi / self.period
        a = self.size
        s, c = np.sin(w * t), np.cos(w * t)
        s2, c2 = np.sin(2 * w * t), np.cos(2 * w * t)
        return (self.x0 + a * s, self.y0 + 0.5 * a * s2, a * w * c, a * w * c2,
                -a * w * w * s, -2.0 * a * w * w * s2)


@dataclass(frozen=True)
class Line(Reference):
    """Straight line at constant speed: ``p_ref = start + speed·t·(cos h, sin h)``."""

    start: tuple[float, float] = (0.0, 0.0)
    heading: float = 0.0
    speed: float = 0.2
    name: str = field(init=False, default="line")

    def evaluate(self, t):
        ch, sh = math.cos(self.heading), math.sin(self.heading)
        z = np.zeros_like(t)
        return (self.start[0] + self.speed * ch * t, self.start[1] + self.speed * sh * t,
                z + self.speed * ch, z + self.speed * sh, z, z)


def _finite(name: str, value: float) -> float:
    return float(check_finite_array(name, value, ()))


def _point(name: str, value: ArrayLike) -> tuple[float, float]:
    a = check_finite_array(name, value, (2,))
    return (float(a[0]), float(a[1]))


def sinusoid(x0: float = 1.0, y0: float = 1.0, vx: float = 0.1, amplitude: float = 0.5,
             period: float = 30.0) -> Sinusoid:
    """The sinusoidal reference of Section 5.1 (and of the MCE, Section 4.2).

    ``x_ref = x0 + vx·t``, ``y_ref = y0 + amplitude·sin(2πt/period)``.  The paper gives only
    the start point (1 m, 1 m); the defaults (0.1 m/s forward, 0.5 m amplitude, 30 s
    period: a peak speed of 0.13 m/s, well inside the Pioneer 3-AT's 0.7 m/s) are ours.

    Parameters
    ----------
    x0, y0 : float
        Start point [m].
    vx : float
        Forward speed [m/s], > 0.
    amplitude : float
        Lateral amplitude [m], finite (0 gives a straight line).
    period : float
        Period [s], > 0.
    """
    return Sinusoid(x0=_finite("x0", x0), y0=_finite("y0", y0), vx=check_positive("vx", vx),
                    amplitude=_finite("amplitude", amplitude),
                    period=check_positive("period", period))


def circle(radius: float, start: tuple[float, float] = (1.0, 0.5), speed: float = 0.2,
           center: tuple[float, float] | None = None) -> Circle:
    """A counter-clockwise circle for the curvature test (Section 5.2).

    Parameters
    ----------
    radius : float
        Radius [m], > 0 (the paper uses 1.5, 2.5 and 3.5 m).
    start : (float, float)
        Where the reference begins [m]; the paper's (1 m, 0.5 m).
    speed : float
        Speed along the circle [m/s], > 0.
    center : (float, float), optional
        Centre [m]; default ``(start_x, start_y + radius)``, so the circle leaves
        ``start`` heading in +x.  If given, the radius must equal ``|start − center|``
        to 1e-9 m.
    """
    R = check_positive("radius", radius)
    st = _point("start", start)
    sp = check_positive("speed", speed)
    if center is None:
        ce = (st[0], st[1] + R)
    else:
        ce = _point("center", center)
        if abs(math.hypot(st[0] - ce[0], st[1] - ce[1]) - R) > 1e-9:
            raise ValueError("center must lie at distance radius from start "
                             f"(|start - center| = {math.hypot(st[0]-ce[0], st[1]-ce[1]):.6g} m, "
                             f"radius = {R} m)")
    return Circle(radius=R, start=st, speed=sp, center=ce)


def figure_eight(x0: float = 1.0, y0: float = 1.0, size: float = 1.5,
                 period: float = 60.0) -> FigureEight:
    """A figure-eight (lemniscate of Gerono) through ``(x0, y0)``; not in the paper.

    Parameters
    ----------
    x0, y0 : float
        Centre and start point [m].
    size : float
        Half-width [m], > 0.
    period : float
        Time for one full figure [s], > 0.
    """
    return FigureEight(x0=_finite("x0", x0), y0=_finite("y0", y0),
                       size=check_positive("size", size), period=check_positive("period", period))


def line(start: tuple[float, float] = (0.0, 0.0), heading: float = 0.0,
         speed: float = 0.2) -> Line:
    """A straight line at constant speed (used by the closed-form tests).

    Parameters
    ----------
    start : (float, float)
        Start point [m].
    heading : float
        Direction [rad].
    speed : float
        Speed [m/s], > 0.
    """
    return Line(start=_point("start", start), heading=_finite("heading", heading),
                speed=check_positive("speed", speed))


@dataclass(frozen=True)
class FunctionReference(Reference):
    """A reference given by ``fn(t, **params) -> (x, y, ẋ, ẏ, ẍ, ÿ)`` (:func:`custom`)."""

    fn: Callable[..., tuple[Any, ...]] = field(default=None, repr=False)  # type: ignore[assignment]
    keywords: tuple[tuple[str, Any], ...] = ()
    natural_duration: float | None = None
    name: str = "custom"

    @property
    def duration(self) -> float | None:
        return self.natural_duration

    def params(self) -> dict[str, object]:
        """The function's qualified name and keywords (for provenance records)."""
        fn = self.fn
        return {"function": f"{getattr(fn, '__module__', '?')}."
                            f"{getattr(fn, '__qualname__', repr(fn))}",
                **dict(self.keywords), "duration": self.natural_duration}

    def evaluate(self, t):
        out = self.fn(t, **dict(self.keywords))
        if not isinstance(out, tuple) or len(out) != 6:
            raise ValueError(f"reference {self.name!r}: the function must return a tuple "
                             "(x, y, dx, dy, ddx, ddy)")
        return out


def custom(fn: Callable[..., tuple[Any, ...]], *, name: str = "custom",
           duration: float | None = None, **params: Any) -> FunctionReference:
    """A reference of your own from a function, without subclassing.

    Parameters
    ----------
    fn : callable
        ``fn(t, **params) -> (x, y, ẋ, ẏ, ẍ, ÿ)``: position [m], velocity [m/s] and
        acceleration [m/s²] at the times ``t`` (a numpy array), with analytic derivatives.
    name : str
        Its name in results and provenance records.
    duration : float, optional
        Its natural duration [s] (then ``simulate(..., tf=None)`` runs exactly that long).
    **params
        Keywords passed to ``fn`` (recorded with the result).

    Returns
    -------
    FunctionReference

    Raises
    ------
    ValueError
        If ``fn`` is not callable, ``name`` is empty, ``duration`` is not ``> 0``, or ``fn``
        does not return six finite arrays at ``t = 0`` and ``1`` s.
    """
    if not callable(fn):
        raise ValueError(f"fn must be callable, got {type(fn).__name__}")
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"name must be a non-empty string, got {name!r}")
    dur = None if duration is None else check_positive("duration", duration)
    ref = FunctionReference(fn=fn, keywords=tuple(sorted(params.items())),
                            natural_duration=dur, name=name.strip())
    s = ref.sample(np.array([0.0, 1.0]))   # the function's output checked now
    if not all(np.all(np.isfinite(getattr(s, f))) for f in _FIELDS):
        raise ValueError(f"reference {ref.name!r}: the function returned a value that is not "
                         "finite at t = 0 or 1 s")
    return ref


_FACTORIES = {"sinusoid": sinusoid, "circle": circle, "figure_eight": figure_eight, "line": line}
NAMES: tuple[str, ...] = tuple(_FACTORIES)


def build(factory: Callable[..., Any], what: str, params: Mapping[str, Any]) -> Any:
    """``factory(**params)`` once its keywords are checked against its signature.

    Raises
    ------
    ValueError
        On an unknown keyword or a missing required one; the line names ``what`` and
        lists the valid keywords.
    """
    sig = inspect.signature(factory).parameters.values()
    names = [p.name for p in sig if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    required = [p.name for p in sig if p.name in names and p.default is p.empty]
    takes_any = any(p.kind is p.VAR_KEYWORD for p in sig)
    unknown = sorted(set(params) - set(names)) if not takes_any else []
    if unknown:
        raise ValueError(f"unknown parameter(s) {', '.join(unknown)} of reference {what}; "
                         f"valid: {', '.join(names) or 'none'}")
    missing = [n for n in required if n not in params]
    if missing:
        raise ValueError(f"reference {what} needs {', '.join(missing)} (valid parameters: "
                         f"{', '.join(names)})")
    return factory(**params)


def get(name: str, **params: object) -> Reference:
    """Build a reference by name ("sinusoid", "circle", "figure_eight", "line").

    Raises
    ------
    ValueError
        On an unknown name, an unknown or missing parameter (the line lists the valid
        ones), or a value the factory refuses.
    """
    check_choice("reference", name, NAMES)
    return build(_FACTORIES[name], name, params)

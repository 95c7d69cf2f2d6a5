"""Tracking controllers: the interpolation family (C1–C3, order n) and C4–C6 (Table 2).

Use :func:`get` to build one by name::

    >>> from wmrcore import controllers
    >>> c3 = controllers.get("C3")
    >>> c3.gain_names
    ('kx', 'ky', 'kpsi')

A controller of your own is a :class:`Controller` subclass; where only text can name it
(the command line, a rerun's parameter file) it is ``module:Class`` or
``path/to/file.py:Class`` (:mod:`wmrcore.usercode`).
"""

from __future__ import annotations

from typing import Any

from .. import paper as _paper
from .base import Controller, Gain, parse_gains, robot_frame_errors
from .comparison import FUZZY_RULES, Kanayama, Michalek, Resende
from .interpolation import PSI_DOT_MODES, SPEED_FORMS, Interpolation, psi_ez
from .taylorpoly import offset_derivative, offset_function, solve_offset, taylor

__all__ = ["Controller", "Gain", "parse_gains", "Interpolation", "Resende", "Michalek",
           "Kanayama", "psi_ez", "get", "interpolation", "NAMES", "FUZZY_RULES",
           "PSI_DOT_MODES", "SPEED_FORMS", "offset_function", "offset_derivative",
           "solve_offset", "taylor", "resolve", "robot_frame_errors"]

NAMES: tuple[str, ...] = _paper.CONTROLLERS


def interpolation(order: int, **options: Any) -> Interpolation:
    """The order-``n`` interpolation controller (C1, C2, C3 for ``n = 0, 1, 2``)."""
    return Interpolation(order, **options)


def get(name: str, **options: Any) -> Controller:
    """Build one of the paper's controllers by name.

    Parameters
    ----------
    name : {"C1", "C2", "C3", "C4", "C5", "C6"}
    **options
        Passed to the class (e.g. ``psi_dot="difference"`` for C1–C3, ``a=0.2`` for C4).

    Raises
    ------
    ValueError
        On an unknown name or option.
    """
    if name not in NAMES:
        raise ValueError(f"unknown controller {name!r}; accepted: {', '.join(NAMES)} or "
                         "(your own) module:Class or path/to/file.py:Class")
    try:
        if name in _paper.INTERPOLATION:
            return Interpolation(NAMES.index(name), **options)
        return {"C4": Resende, "C5": Michalek, "C6": Kanayama}[name](**options)
    except TypeError as exc:
        raise ValueError(f"invalid option for controller {name}: {exc}") from None


def resolve(controller: str | Controller, **options: Any) -> Controller:
    """Return ``controller`` itself if it is a :class:`Controller`, else ``get(name)``
    (a controller named by ``module:Class`` is :func:`wmrcore.usercode.controller`'s)."""
    if isinstance(controller, Controller):
        if options:
            raise ValueError("controller options apply only to a controller given by name")
        return controller
    if not isinstance(controller, str):
        raise ValueError(f"controller must be a name ({', '.join(NAMES)}) or a Controller "
                         f"instance, got {type(controller).__name__}")
    return get(controller, **options)

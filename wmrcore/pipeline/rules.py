"""The accepted values of every notebook parameter a rerun may set (one rule each).

:data:`RULES` is keyed by parameter name; :data:`OVERRIDES` by ``(notebook, name)`` where a
notebook uses a name for something else (``gains`` of ``robot_model`` is one list, of the
experiments a mapping), or accepts more (``controllers`` of the notebooks that run a
controller of your own).  :func:`rule_for` picks the rule; :mod:`wmrcore.pipeline.params`
applies them, then the library's own checks of nested values and of parameters that
depend on each other.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..controllers import NAMES as CONTROLLER_NAMES
from ..controllers.taylorpoly import ROOT_RULES
from ..maps.mce_grid import PLANTS as GRID_PLANTS
from ..maps.mce_grid import start_poses
from ..plants import NAMES as PLANT_NAMES
from ..usercode import FORMS, is_spec

__all__ = ["Rule", "RULES", "OVERRIDES", "OWN_CONTROLLER_NOTEBOOKS", "rule_for"]


@dataclass(frozen=True)
class Rule:
    """One parameter's accepted values.

    Attributes
    ----------
    accepted : str
        The accepted range in words (shown in the error line).
    check : callable
        ``check(value) -> bool``.
    """

    accepted: str
    check: Callable[[Any], bool]


# ------------------------------------------------------------------ predicates

def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_num(v: Any) -> bool:
    return (isinstance(v, (int, float)) and not isinstance(v, bool)
            and math.isfinite(float(v)))


def _int_at_least(lo: int) -> Rule:
    return Rule(f"an integer >= {lo}", lambda v: _is_int(v) and v >= lo)


def _positive() -> Rule:
    return Rule("a finite number > 0", lambda v: _is_num(v) and v > 0)


def _finite() -> Rule:
    return Rule("a finite number", _is_num)


def _open_unit() -> Rule:
    return Rule("a number in the open interval (0, 1)", lambda v: _is_num(v) and 0 < v < 1)


def _vector(n: int, what: str) -> Rule:
    return Rule(f"a list of {n} finite numbers ({what})",
                lambda v: isinstance(v, list) and len(v) == n and all(map(_is_num, v)))


def _list_of(item: Rule, what: str, *, distinct: bool = False) -> Rule:
    def check(v: Any) -> bool:
        return (isinstance(v, list) and len(v) > 0 and all(item.check(x) for x in v)
                and (not distinct or len(set(map(repr, v))) == len(v)))
    return Rule(f"a non-empty list{' of distinct' if distinct else ' of'} {what}", check)


def _one_of(options: Sequence[str]) -> Rule:
    return Rule("one of " + ", ".join(options), lambda v: isinstance(v, str) and v in options)


def _mapping() -> Rule:
    return Rule("a mapping (YAML {key: value})",
                lambda v: isinstance(v, dict) and all(isinstance(k, str) for k in v))


def _own_controllers() -> Rule:
    def item(v: Any) -> bool:
        return isinstance(v, str) and (v in CONTROLLER_NAMES or is_spec(v))

    def check(v: Any) -> bool:
        if isinstance(v, list):
            return len(v) > 0 and all(map(item, v)) and len(set(v)) == len(v)
        return (isinstance(v, dict) and len(v) > 0
                and all(isinstance(k, str) and k.strip() and ":" not in k and item(x)
                        for k, x in v.items()))
    return Rule("a non-empty list of distinct controllers (" + ", ".join(CONTROLLER_NAMES)
                + f", or your own: {FORMS}), or a mapping {{label: spec}} that adds "
                "controllers of your own to the notebook's (e.g. {C7: mymod:PPose})", check)


#: The notebooks that run a controller of your own (``controllers: {C7: mymod:PPose}``).
OWN_CONTROLLER_NOTEBOOKS: tuple[str, ...] = ("fig02-05_monte_carlo", "fig07-10_sinusoid",
                                             "fig11-14_curvature")
_OWN_CONTROLLERS = _own_controllers()
_EXPERIMENT_GAINS = Rule(
    "null or a non-empty mapping {controller: gains} (a list in the controller's declared "
    "order, or {name: value}); those controllers run with these gains instead of the MCE's",
    lambda v: v is None or (isinstance(v, dict) and len(v) > 0
                            and all(isinstance(k, str) for k in v)))
_POSE = _vector(3, "x [m], y [m], heading [rad]")
_CONTROLLER = _one_of(CONTROLLER_NAMES)
_PLANT = _one_of(PLANT_NAMES)
_ROOT = _one_of(ROOT_RULES)
_LIMIT = Rule("a finite number > 0 or 'unlimited'",
              lambda v: v == "unlimited" or (_is_num(v) and v > 0))

#: The rule of every parameter a registered notebook declares (``output_dir`` excepted:
#: the pipeline sets it).
RULES: dict[str, Rule] = {
    # seeds and sizes
    "seed": _int_at_least(0),
    "nees_seed": _int_at_least(0),
    "n_trials": _int_at_least(1),
    "mce_trials": _int_at_least(1),
    "n_seeds": _int_at_least(1),
    "repetitions": _int_at_least(1),
    "reference_sample": _int_at_least(1),
    "chunk_size": _int_at_least(1),
    "n_points": _int_at_least(1),
    "nees_runs": _int_at_least(1),
    "nees_groups": _int_at_least(1),
    "frames": _int_at_least(1),
    "dpi": _int_at_least(1),
    "width_px": _int_at_least(1),
    "local_maxiter": _int_at_least(1),
    "population": _int_at_least(1),
    "ensemble": _int_at_least(0),
    "latency": _int_at_least(0),
    "budget": Rule("null or an integer >= 1", lambda v: v is None or (_is_int(v) and v >= 1)),
    "mce_seeds": _list_of(_int_at_least(0), "integers >= 0", distinct=True),
    "orders": _list_of(_int_at_least(0), "integers >= 0", distinct=True),
    # times [s] and other positive quantities
    "T": _positive(),
    "tf": _positive(),
    "T_hold": _positive(),
    "window": _positive(),
    "convergence_T": _positive(),
    "convergence_tf": _positive(),
    "t_step": _positive(),
    "nees_tf": _positive(),
    "t_max": _positive(),
    "r_max": _positive(),
    "speed": _positive(),
    "radii": _list_of(_positive(), "finite numbers > 0 (circle radii [m])"),
    "u_step": _finite(),
    "r_step": _finite(),
    "trace_heading": _finite(),
    "headings": _list_of(_finite(), "finite numbers (headings [rad])"),
    "kpsi_grid": _list_of(_positive(), "finite gains > 0 [1/s]"),
    "rot_accel_grid": _list_of(_LIMIT, "limits > 0 [rad/s²] or 'unlimited'"),
    "mce_rot_accel": _list_of(_LIMIT, "limits > 0 [rad/s²] or 'unlimited'"),
    "bounds": Rule("a list [low, high] of finite numbers, 0 <= low < high",
                   lambda v: isinstance(v, list) and len(v) == 2 and all(map(_is_num, v))
                   and 0 <= v[0] < v[1]),
    "delta": _open_unit(),
    "eps": _open_unit(),
    # poses
    "x0": _POSE,
    "x0_aligned": _POSE,
    "start": _vector(2, "x [m], y [m]"),
    "poses": _list_of(_POSE, "poses [x, y, heading]"),
    "convergence_poses": _list_of(_POSE, "poses [x, y, heading]"),
    # names
    "controller": _CONTROLLER,
    "controllers": _list_of(_CONTROLLER, "controllers among " + ", ".join(CONTROLLER_NAMES)
                            + " (this notebook runs the paper's controllers only; one of your "
                            "own runs in " + ", ".join(OWN_CONTROLLER_NOTEBOOKS)
                            + ": select them with --only)",
                            distinct=True),
    "plant": _PLANT,
    "mce_plant": _PLANT,
    "plants": _list_of(_PLANT, "plants among " + ", ".join(PLANT_NAMES), distinct=True),
    "roots": _list_of(_ROOT, "root rules among " + ", ".join(ROOT_RULES), distinct=True),
    "convergence_variants": _list_of(_ROOT, "root rules among " + ", ".join(ROOT_RULES),
                                     distinct=True),
    "on_missing": _one_of(("raise", "pending")),
    "pose_names": _list_of(_one_of(tuple(start_poses())), "start poses of "
                           "wmrcore.maps.start_poses", distinct=True),
    "plant_names": _list_of(_one_of(tuple(GRID_PLANTS)), "plants of wmrcore.maps.PLANTS",
                            distinct=True),
    "executor": Rule("null or 'dask'", lambda v: v is None or v == "dask"),
    "recompute": Rule("true or false", lambda v: isinstance(v, bool)),
    "n_workers": _int_at_least(1),
    "gains_source": _one_of(("auto", "mce", "table1")),
    "design": _one_of(("oat", "full")),
    "local_method": Rule("a non-empty string (a scipy.optimize.minimize method)",
                         lambda v: isinstance(v, str) and bool(v.strip())),
    "gains": Rule("'table1' or a mapping {controller: gains}",
                  lambda v: v == "table1" or (isinstance(v, dict) and len(v) > 0
                                              and all(k in CONTROLLER_NAMES for k in v))),
    # option mappings, checked by the library when the notebook runs
    "plant_options": _mapping(),
    "reference": _mapping(),
    "odometry": _mapping(),
    "grid": _mapping(),
    "base": _mapping(),
}

#: ``(notebook, parameter)`` whose meaning differs from :data:`RULES`.
OVERRIDES: dict[tuple[str, str], Rule] = {
    ("robot_model", "gains"): _list_of(_positive(), "finite gains > 0"),
    ("study_sensitivity", "plants"): _mapping(),
    **{(nb, "controllers"): _OWN_CONTROLLERS for nb in OWN_CONTROLLER_NOTEBOOKS},
    **{(nb, "gains"): _EXPERIMENT_GAINS for nb in OWN_CONTROLLER_NOTEBOOKS
       if nb != "fig02-05_monte_carlo"},
}


def rule_for(name: str, notebook: str | None = None) -> Rule | None:
    """The rule of ``name`` (for ``notebook`` when it overrides it); None if unknown."""
    if notebook is not None and (notebook, name) in OVERRIDES:
        return OVERRIDES[(notebook, name)]
    return RULES.get(name)

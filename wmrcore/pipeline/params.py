"""Parameter files of a rerun, checked before any notebook starts.

A parameter file is papermill YAML: a mapping ``name: value``.  Every name must be
declared in the ``parameters`` cell of at least one selected notebook and have a rule in
:data:`~wmrcore.pipeline.rules.RULES` (keyed by parameter name;
:data:`~wmrcore.pipeline.rules.OVERRIDES` where two notebooks use one name for different
things).  A bad value is a :class:`UsageError` with one line naming the parameter and its
accepted range — raised before anything is written.

Two more checks run on each notebook's **effective parameters** (its defaults with the
file's values over them), so that a value is judged with the ones it meets:

* :data:`NESTED` — a mapping- or list-valued parameter whose entries the library
  interprets (plant options, odometry options, the sinusoid's keywords, the sensitivity
  study's grid and plants, the controllers and gains of your own) is checked by the
  library's own validator — e.g. ``plants.make(plant, **plant_options)``;
* :data:`CROSS` — parameters that depend on each other (``tf ≥ T``, a circle's lap at
  least one control period, a measuring window shorter than the run) are checked by the
  function that guards them in the library (:func:`wmrcore.simulate.check_horizon` …),
  also when the file sets only one of them and the other is the notebook's default.

The rules live in one place, the library, and a bad value is refused before any notebook
starts, not inside one.
"""

from __future__ import annotations

import ast
import difflib
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from ..errors import UsageError, one_line
from .rules import OVERRIDES, RULES, Rule, rule_for  # noqa: F401  (P.Rule, P.RULES …)

# UsageError (wmrcore.errors), Rule, RULES, OVERRIDES and rule_for (.rules) are imported
# here for the callers that have always found them in this module.
__all__ = ["NESTED", "CROSS", "load_params", "validate", "check_nested", "check_cross",
           "canonical_specs"]


# ------------------------------------------------------------------ nested values
# Each check calls the library's validator on the notebook's effective parameters ``ctx``
# and lets its ValueError through; nothing is simulated.

def _plant_options(value: Mapping[str, Any], ctx: Mapping[str, Any]) -> None:
    from .. import plants

    plants.make(ctx.get("plant", "pioneer"), **value)


def _odometry(value: Mapping[str, Any], ctx: Mapping[str, Any]) -> None:
    from .. import plants

    plants.make("pioneer", odometry=dict(value) or True)


def _reference(value: Mapping[str, Any], ctx: Mapping[str, Any]) -> None:
    from .. import references

    references.get("sinusoid", **value)   # an unknown keyword: the valid ones listed


def _own_controllers(value: Any, ctx: Mapping[str, Any]) -> None:
    from .. import usercode
    from ..controllers import NAMES

    usercode.selection(value, default=NAMES)   # every spec loads, no name twice


def _experiment_gains(value: Any, ctx: Mapping[str, Any]) -> None:
    from .. import experiments, usercode
    from ..controllers import NAMES, get

    chosen = usercode.selection(ctx.get("controllers"), default=NAMES)
    by_name = {c if isinstance(c, str) else c.name: c for c in chosen}
    for name, gains in (value or {}).items():
        if name not in by_name:
            raise ValueError(f"gains given for {name}, which the run does not have (its "
                             f"controllers: {', '.join(by_name)})")
        ctrl = get(name) if isinstance(by_name[name], str) else by_name[name]
        experiments.parse_gain_set(ctrl, gains)


def _sensitivity_plants(value: Mapping[str, Any], ctx: Mapping[str, Any]) -> None:
    from .. import plants, studies

    for label, spec in value.items():
        try:
            name, options = studies.plant_spec(spec)
            plants.make(name, **options)
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"plant {label!r}: {exc}") from None


def _sensitivity_design(value: Any, ctx: Mapping[str, Any]) -> None:
    from .. import studies

    grid, base, labels = ctx.get("grid", {}), ctx.get("base", {}), ctx.get("plants", {})
    # no controller: the study checks its axes and base, and simulates nothing
    studies.sensitivity(grid, base, {}, labels, design=ctx.get("design", "oat"),
                        controllers=())
    for label in [*grid.get("plant", []), base.get("plant")]:
        if label not in labels:
            raise ValueError(f"plant label {label!r} is not a key of plants "
                             f"({', '.join(map(str, labels))})")


def _gain_table(value: Any, ctx: Mapping[str, Any]) -> None:
    from .. import controllers

    if value == "table1":
        return
    for name, gains in value.items():
        controllers.parse_gains(controllers.get(name), gains)


def _gain_list(value: Any, ctx: Mapping[str, Any]) -> None:
    from .. import controllers

    controllers.parse_gains(controllers.get(ctx.get("controller", "C1")), value)


def _physics_cells(value: Any, ctx: Mapping[str, Any]) -> None:
    from .. import plants
    from ..maps import physics

    for cell in physics.cells(ctx.get("grid", {})):
        plants.make("mujoco", **cell.plant_options(ctx.get("base", {})))


def _physics_validation_grid(value: Any, ctx: Mapping[str, Any]) -> None:
    from ..plants import mujoco_validation

    mujoco_validation.check_grid(value)


#: ``parameter -> check(value, ctx)`` (``(notebook, parameter)`` keys first): the nested
#: values, checked by the library's own validators on the notebook's effective parameters.
NESTED: dict[str | tuple[str, str], Callable[[Any, Mapping[str, Any]], None]] = {
    "plant_options": _plant_options,
    ("robot_model", "odometry"): _odometry,
    ("fig07-10_sinusoid", "reference"): _reference,
    ("study_sensitivity", "plants"): _sensitivity_plants,
    ("study_sensitivity", "grid"): _sensitivity_design,
    ("study_sensitivity", "base"): _sensitivity_design,
    ("map_physics", "grid"): _physics_cells,
    ("map_physics", "base"): _physics_cells,
    ("robot_physics", "grid"): _physics_validation_grid,
    "gains": _gain_table,
    ("robot_model", "gains"): _gain_list,
    ("fig02-05_monte_carlo", "controllers"): _own_controllers,
    ("fig07-10_sinusoid", "controllers"): _own_controllers,
    ("fig11-14_curvature", "controllers"): _own_controllers,
    ("fig07-10_sinusoid", "gains"): _experiment_gains,
    ("fig11-14_curvature", "gains"): _experiment_gains,
}


# ------------------------------------------------------------------ cross-parameter checks
# Each calls the library function that guards the parameters, on the effective ctx.

def _horizon(ctx: Mapping[str, Any], T: str = "T", tf: str = "tf") -> None:
    from ..simulate import DEFAULT_T, check_horizon

    if T in ctx:
        check_horizon(ctx[T], ctx[tf])
        return
    try:
        check_horizon(DEFAULT_T, ctx[tf])
    except ValueError as exc:
        raise ValueError(f"{exc} (T = {DEFAULT_T} s is the library's sample time, "
                         "wmrcore.simulate.DEFAULT_T: this notebook has no T parameter)"
                         ) from None


def _steady_window(ctx: Mapping[str, Any]) -> None:
    from .. import experiments

    experiments.check_duration(ctx["tf"], ctx["T"])


def _laps(ctx: Mapping[str, Any]) -> None:
    from .. import experiments, references

    for R in ctx["radii"]:
        lap = references.circle(R, start=tuple(ctx["start"]), speed=ctx["speed"]).duration
        experiments.check_duration(lap, ctx["T"], f"the lap of the circle of radius {R} m")


def _turn_window(ctx: Mapping[str, Any]) -> None:
    from ..plants import mujoco_validation

    mujoco_validation.check_window(ctx["tf"], ctx["window"])


#: ``(notebooks or None for every notebook, names, check(ctx))``: parameters checked
#: together.  A check runs for a notebook that declares every one of ``names`` (or, with
#: ``DEFAULT_T``, only the ``tf``) when the file sets at least one of them.
CROSS: tuple[tuple[tuple[str, ...] | None, tuple[str, ...], Callable[[Mapping[str, Any]],
                                                                      None]], ...] = (
    (None, ("T", "tf"), _horizon),
    # notebooks that simulate at the library's sample time (no T parameter)
    (("map_limit_cycle", "study_fold", "study_order_n", "study_psi_dot",
      "study_sensitivity", "robot_model"), ("tf",), _horizon),
    (("robot_model",), ("nees_tf",), lambda ctx: _horizon(ctx, tf="nees_tf")),
    (("claims",), ("convergence_T", "convergence_tf"),
     lambda ctx: _horizon(ctx, "convergence_T", "convergence_tf")),
    # the experiments' steady-state tables need a run past the window's start
    (("fig07-10_sinusoid",), ("T", "tf"), _steady_window),
    (("fig11-14_curvature",), ("T", "radii", "speed", "start"), _laps),
    (("robot_physics",), ("tf", "window"), _turn_window),
)


def _defaults(sources: Mapping[str, str] | Sequence[str]) -> dict[str, Any]:
    """The literal defaults of a parameters cell (``{name: source text}``); expressions
    that are not literals are left out."""
    if not isinstance(sources, Mapping):
        return {}
    out = {}
    for name, text in sources.items():
        try:
            out[name] = ast.literal_eval(text)
        except (ValueError, SyntaxError, TypeError):
            continue
    return out


def check_nested(params: Mapping[str, Any], notebook: str,
                 sources: Mapping[str, str] | Sequence[str]) -> None:
    """Check the nested values a notebook would receive, by the library's rules.

    Parameters
    ----------
    params : mapping
        The parameter file's values (already checked by :data:`RULES`).
    notebook : str
        A notebook receiving some of them.
    sources : mapping
        Its parameters cell, ``{name: default source text}``
        (:func:`wmrcore.pipeline.registry.declared_parameters`).

    Raises
    ------
    UsageError
        One line naming the parameter, the notebook and the library's reason.
    """
    ctx = {**_defaults(sources), **{k: v for k, v in params.items() if k in sources}}
    # the file's own values first: the line names what the user wrote, where it is wrong
    for name in sorted(ctx, key=lambda n: (n not in params, n)):
        check = NESTED.get((notebook, name)) or NESTED.get(name)
        if check is None or name not in sources:
            continue
        try:
            check(ctx[name], ctx)
        except (ValueError, TypeError, ImportError) as exc:
            given = "" if name in params else " (its default, with the file's other values)"
            raise UsageError(f"parameter {name} (notebook {notebook}){given}: got "
                             f"{_show(ctx[name])}; {one_line(exc)}") from None


def check_cross(params: Mapping[str, Any], notebook: str,
                sources: Mapping[str, str] | Sequence[str]) -> None:
    """Check the parameters of :data:`CROSS` that a notebook would receive together.

    A value the file sets is judged with the notebook's default of the other (``tf: 0.05``
    in the file against the notebook's ``T = 0.1``).

    Parameters
    ----------
    params : mapping
        The parameter file's values (already checked one by one).
    notebook : str
        A notebook receiving some of them.
    sources : mapping
        Its parameters cell, ``{name: default source text}``.

    Raises
    ------
    UsageError
        One line naming the parameters, which came from the file and which are the
        notebook's defaults, and the library's reason.
    """
    ctx = {**_defaults(sources), **{k: v for k, v in params.items() if k in sources}}
    for notebooks, names, check in CROSS:
        if notebooks is not None and notebook not in notebooks:
            continue
        if not all(n in sources and n in ctx for n in names):
            continue
        if not any(n in params for n in names):
            continue       # the file sets none of them: the notebook's own defaults hold
        if names == ("tf",) and "T" in sources:
            continue       # the notebook's T is a parameter: the (T, tf) entry checks it
        try:
            check(ctx)
        except (ValueError, TypeError) as exc:
            shown = ", ".join(f"{n} = {_show(ctx[n])} ("
                              + ("the file's" if n in params else "the notebook's default")
                              + ")" for n in names)
            raise UsageError(f"parameters {', '.join(names)} (notebook {notebook}): "
                             f"{shown}; {one_line(exc)}") from None


def canonical_specs(params: Mapping[str, Any]) -> dict[str, Any]:
    """``params`` with every controller spec of ``controllers`` made loadable from another
    process: a relative file path (``mine.py:PPose``) becomes absolute, taken from the
    working directory (:func:`wmrcore.usercode.canonical`)."""
    from .. import usercode

    out = dict(params)
    value = out.get("controllers")
    if isinstance(value, list):
        out["controllers"] = [usercode.canonical(v) if isinstance(v, str) else v
                              for v in value]
    elif isinstance(value, dict):
        out["controllers"] = {k: usercode.canonical(v) if isinstance(v, str) else v
                              for k, v in value.items()}
    return out


def load_params(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a papermill YAML parameter file: a mapping ``name: value``.

    Raises
    ------
    UsageError
        If the file is missing, not valid YAML, or not a mapping with identifier keys.
    """
    p = Path(path)
    if not p.is_file():
        raise UsageError(f"parameter file {p} does not exist")
    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        first = " ".join(str(exc).split())
        raise UsageError(f"malformed YAML in parameter file {p}: {first}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise UsageError(f"parameter file {p} must hold a mapping 'name: value' (papermill "
                         f"parameters), got a {type(data).__name__}")
    bad = [k for k in data if not isinstance(k, str) or not k.isidentifier()]
    if bad:
        raise UsageError(f"parameter file {p}: names must be Python identifiers, got {bad}")
    return data


def validate(params: Mapping[str, Any], declared: Mapping[str, Sequence[str]],
             source: str = "the parameter file") -> None:
    """Check every parameter before any notebook runs.

    Parameters
    ----------
    params : mapping
        ``{name: value}`` from :func:`load_params`.
    declared : mapping
        ``{notebook: names its parameters cell declares}`` of the notebooks that may
        receive parameters (the selection, or every registered notebook).
    source : str
        How to name the file in messages.

    Raises
    ------
    UsageError
        One line: an unknown name (declared by no notebook, or without a rule), a value
        outside its accepted range, a nested value its library validator refuses
        (:func:`check_nested`), or ``output_dir`` (set by the pipeline).
    """
    for name, value in params.items():
        if name == "output_dir":
            raise UsageError(f"parameter output_dir in {source}: set by reproduce "
                             "(use --out DIR)")
        users = [nb for nb, names in declared.items() if name in names]
        if not users:
            near = difflib.get_close_matches(name, sorted(RULES), n=3)
            hint = f" (did you mean {', '.join(near)}?)" if near else ""
            raise UsageError(f"parameter {name} of {source} is declared by none of the "
                             f"selected notebooks{hint}")
        for nb in users:
            rule = rule_for(name, nb)
            if rule is None:
                raise UsageError(f"parameter {name} (notebook {nb}) has no rule in "
                                 "wmrcore/pipeline/rules.py; add one")
            if not rule.check(value):
                where = f" (notebook {nb})" if any(k[1] == name for k in OVERRIDES) else ""
                raise UsageError(f"parameter {name}{where}: got {_show(value)}; "
                                 f"accepted: {rule.accepted}")
    for nb, names in declared.items():
        if any(name in names for name in params):
            check_nested(params, nb, names)
            check_cross(params, nb, names)
    _check_own_gains(params, declared)


def _check_own_gains(params: Mapping[str, Any], declared: Mapping[str, Sequence[str]]
                     ) -> None:
    """A controller of your own in an experiment needs gains: given in ``gains``, or tuned
    by ``fig02-05_monte_carlo`` in the same rerun."""
    from .. import usercode
    from ..controllers import NAMES

    value = params.get("controllers")
    if value is None or "fig02-05_monte_carlo" in declared:
        return
    own = [c.name for c in usercode.selection(value, default=NAMES) if not isinstance(c, str)]
    given = params.get("gains") or {}
    for nb in ("fig07-10_sinusoid", "fig11-14_curvature"):
        lacking = [c for c in own if c not in given]
        if nb in declared and "controllers" in declared[nb] and lacking:
            raise UsageError(f"parameter controllers (notebook {nb}): {', '.join(lacking)} "
                             f"has no gains; give them (gains: {{{lacking[0]}: [...]}}) or let "
                             "the MCE tune them in the same rerun (--only "
                             f"fig02-05_monte_carlo --only {nb})")


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."

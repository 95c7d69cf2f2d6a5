"""The bodies of the ``simulate`` and ``mce`` commands (:mod:`wmrcore.cli` parses and
dispatches).

Both run in a light install (``pip install wmrcore``: numpy, scipy, filterpy, tqdm): they
import neither the pipeline nor the book's toolchain.  Controllers, gains and references
of your own are given as text (:mod:`wmrcore.usercode`):

* ``--controller C3`` or ``--controller mymod:PPose`` / ``path/to/file.py:PPose``;
* ``--gains 1.06 1.12 1.95`` (the declared order) or ``--gains kx=1.06 ky=1.12
  kpsi=1.95`` (by name) — for a paper controller and one of your own alike;
* ``mce --controllers C1 C3 C7=mymod:PPose`` (``LABEL=SPEC`` names it ``C7``);
* ``--reference sinusoid`` or ``--reference mymod:spiral`` with ``--reference-param``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from . import paths, usercode
from .controllers import Controller

__all__ = ["parse_reference_params", "parse_gains", "parse_controllers", "run_simulate",
           "format_text", "run_mce"]


def _value(text: str) -> Any:
    """Parse a ``--reference-param`` value: a float, a comma-separated tuple, or a string."""
    parts = [p.strip() for p in text.split(",")]
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        return text
    return nums[0] if len(nums) == 1 else tuple(nums)


def parse_reference_params(items: Sequence[str] | None) -> dict[str, Any]:
    """Turn repeated ``KEY=VALUE`` strings into keyword arguments of a reference.

    Parameters
    ----------
    items : sequence of str or None
        E.g. ``["radius=2.5", "start=1.0,0.5"]``; values are floats, or tuples of floats
        when comma-separated.

    Returns
    -------
    dict
        ``{"radius": 2.5, "start": (1.0, 0.5)}``.

    Raises
    ------
    ValueError
        On an item without ``=``, an empty key or a repeated key.
    """
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, val = item.partition("=")
        key = key.strip()
        if not sep or not key or not val.strip():
            raise ValueError(f"--reference-param must be KEY=VALUE, got {item!r}")
        if key in out:
            raise ValueError(f"--reference-param {key} given twice")
        out[key] = _value(val)
    return out


def parse_gains(items: Sequence[str]) -> list[float] | dict[str, float]:
    """``--gains``: numbers in the controller's declared order, or ``NAME=VALUE`` pairs.

    Parameters
    ----------
    items : sequence of str
        ``["1.06", "1.12", "1.95"]`` or ``["kx=1.06", "ky=1.12", "kpsi=1.95"]``.

    Returns
    -------
    list of float or dict
        What :func:`wmrcore.controllers.parse_gains` takes (it checks names, count and
        signs against the controller).

    Raises
    ------
    ValueError
        On a value that is not a number, pairs mixed with plain numbers, a name given
        twice.
    """
    named = ["=" in it for it in items]
    if any(named) and not all(named):
        raise ValueError("--gains takes numbers in the declared order or NAME=VALUE pairs, "
                         f"not both: {' '.join(items)}")
    try:
        if not any(named):
            return [float(v) for v in items]
        out: dict[str, float] = {}
        for it in items:
            key, _, val = it.partition("=")
            if key.strip() in out:
                raise ValueError(f"--gains {key.strip()} given twice")
            out[key.strip()] = float(val)
        return out
    except ValueError as exc:
        if "twice" in str(exc):
            raise
        raise ValueError(f"--gains must be numbers or NAME=VALUE pairs, got "
                         f"{' '.join(items)}") from None


def parse_controllers(items: Sequence[str]) -> list[str | Controller]:
    """``mce --controllers``: paper names, specs and ``LABEL=SPEC`` (a labelled spec).

    Returns
    -------
    list of str or Controller
        Paper controllers as names, the others loaded (:func:`wmrcore.usercode.controller`).
    """
    out: list[str | Controller] = []
    for item in items:
        label, sep, spec = item.partition("=")
        if sep and label.strip() and not any(c in label for c in ":/\\."):
            out.append(usercode.controller(spec.strip(), label=label.strip()))
        elif usercode.is_spec(item):
            out.append(usercode.controller(item))
        else:
            out.append(item)
    return out


def run_simulate(args: argparse.Namespace, csv: Path | None = None) -> dict[str, Any]:
    """Run the ``simulate`` command.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``simulate`` subcommand.
    csv : pathlib.Path, optional
        Where to write the run's histories (:meth:`wmrcore.SimulationResult.to_csv`),
        already checked by :func:`wmrcore.cli.before_writing`.

    Returns
    -------
    dict
        :meth:`wmrcore.SimulationResult.summary` of the run (``sensing`` included) plus
        the parameters that produced it (``reference``, ``plant``, ``T``, ``tf``,
        ``steps``, ``x0``, ``seed``, ``controller_options``), JSON-ready.

    Raises
    ------
    ValueError
        On bad input (the library's checks, before simulating).
    """
    from . import paper
    from .simulate import simulate

    ref_params = parse_reference_params(args.reference_param)
    options: dict[str, Any] = {}
    if args.psi_dot is not None:
        if args.controller not in paper.INTERPOLATION:
            raise ValueError(f"--psi-dot applies only to C1, C2, C3, not to "
                             f"{args.controller!r}")
        options["psi_dot"] = args.psi_dot
    reference = usercode.reference(args.reference, **ref_params)
    res = simulate(args.controller, parse_gains(args.gains), reference, plant=args.plant,
                   T=args.T, tf=args.tf, x0=args.x0, seed=args.seed,
                   controller_options=options)
    out = res.summary()
    p = res.params
    out.update({"reference": p["reference"], "plant": p["plant"], "T": p["T"],
                "tf": p["tf"], "steps": p["steps"], "x0": p["x0"], "seed": p["seed"],
                "controller_options": p["controller_options"]})
    if csv is not None:
        csv.parent.mkdir(parents=True, exist_ok=True)
        out["csv"] = str(res.to_csv(csv))
    return out


def format_text(summary: dict[str, Any]) -> str:
    """The text output of ``simulate``: every line names what it is about; the plant and
    what the controller sensed are stated on their own line."""
    gains = ", ".join(f"{k}={v:g}" for k, v in summary["gains"].items())
    lines = [f"controller  {summary['controller']} ({gains})",
             f"reference   {summary['reference']['name']}, T = {summary['T']:g} s, "
             f"tf = {summary['tf']:g} s ({summary['steps']} steps)",
             f"plant       {summary['plant']}; the controller sees: {summary['sensing']}",
             f"cost        {summary['cost']:.6g} m²·s  (CΦ, eq. 23, true axle centre)"]
    if "cost_control_point" in summary:
        lines.append(f"cost (a)    {summary['cost_control_point']:.6g} m²·s  "
                     "(the point ahead that the law steers)")
    if "cost_estimate" in summary:
        lines.append(f"cost (est.) {summary['cost_estimate']:.6g} m²·s  (CΦ of the pose the "
                     "controller believed)")
    lines.append(f"final ex    {summary['final_ex']:+.6g} m")
    lines.append(f"final ey    {summary['final_ey']:+.6g} m")
    if "csv" in summary:
        lines.append(f"histories   {summary['csv']}")
    return "\n".join(lines)


def run_mce(args: argparse.Namespace, out: paths.Outputs) -> int:
    """Run the ``mce`` command (:func:`wmrcore.mce.run`, :func:`wmrcore.mce.write_best`)
    into ``out`` (resolved and checked by :func:`wmrcore.cli.before_writing`).

    Returns
    -------
    int
        0 on success.

    Raises
    ------
    ValueError
        On bad input (the library's checks, before any trial runs).
    """
    from . import mce

    if args.workers < 0:
        raise ValueError(f"--workers must be >= 0, got {args.workers}")
    controllers = parse_controllers(args.controllers)
    executor = None
    try:
        if args.workers > 0:
            from concurrent.futures import ProcessPoolExecutor
            executor = ProcessPoolExecutor(args.workers)
        res = mce.run(controllers, n_trials=args.trials, seed=args.seed,
                      plant=args.plant, T=args.T, tf=args.tf, chunk_size=args.chunk_size,
                      executor=executor)
    finally:
        if executor is not None:
            executor.shutdown()
    written = [res.write(out, args.name)]
    if args.best:
        written.append(mce.write_best(res, out))
    for c in res.controllers:
        g = ", ".join(f"{k}={v:.4f}" for k, v in res.best_gains(c).items())
        print(f"{c}: min cost {res.min_cost(c):.4f} at trial {res.best_trial(c)} ({g})")
    print(f"plant {args.plant}; written: {', '.join(str(p) for p in written)}")
    return 0

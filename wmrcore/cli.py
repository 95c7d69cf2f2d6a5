"""Command-line interface: ``python -m wmrcore <command> ...`` (or the ``wmr`` script).

One argparse parser tree (:func:`build_parser`); each command's ``--help`` ends with an
example.

Commands
--------
``simulate``
    One closed-loop run; prints the cost CΦ (eq. 23) and the final errors, as JSON with
    ``--json``::

        python -m wmrcore simulate --controller C3 --gains 1.06 1.12 1.95 \\
            --reference sinusoid --tf 60 --json

``mce``
    The Monte Carlo Experiment of Section 4.2 (:func:`wmrcore.mce.run`): writes
    ``mce_<name>.csv`` (and ``mce_best.json`` with ``--best``), prints the minima::

        python -m wmrcore mce --controllers C1 C2 C3 --trials 1000 --seed 1 --out runs/mce

``reproduce``
    The pipeline (:func:`wmrcore.pipeline.reproduce`): the notebooks as doit tasks, a
    rerun with new parameters, the book::

        python -m wmrcore reproduce -f p.yaml            # → runs/p/, runs/p/verdict_diff.md

Exit codes: 0 success; 1 a run failed (a notebook, the book build); 2 bad input, with one
line ``error: ...`` on stderr (no traceback).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from . import controllers as _controllers
from . import paper as _paper
from . import plants as _plants
from . import references as _references

__all__ = ["main", "build_parser", "parse_reference_params", "run_simulate", "run_mce",
           "run_reproduce"]

EXIT_BAD_INPUT = 2


class _BadInput(Exception):
    """A usage or input error, reported by :func:`main` as one line on stderr."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors become :class:`_BadInput` (one line, exit 2)."""

    def error(self, message: str) -> NoReturn:
        """Raise :class:`_BadInput` instead of printing the usage and exiting.

        Parameters
        ----------
        message : str
            The argparse error message.
        """
        raise _BadInput(f"{message} (see '{self.prog} --help')")


def _report(message: str) -> int:
    """Write a one-line ``error: ...`` to stderr; return :data:`EXIT_BAD_INPUT`."""
    line = " ".join(str(message).split())  # one line, whatever the message held
    print(f"error: {line}", file=sys.stderr)
    return EXIT_BAD_INPUT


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


def build_parser() -> argparse.ArgumentParser:
    """The one argument parser: ``simulate``, ``mce`` and ``reproduce`` subcommands.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = _Parser(prog="python -m wmrcore",
                     description="Interpolation-based trajectory tracking of a unicycle "
                                 "robot (reproduction of J Intell Robot Syst 86:569-581).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    sim = sub.add_parser("simulate", help="simulate one closed-loop run and print its cost",
                         description="Simulate one run; print the cost CΦ (eq. 23, "
                                     "trapezoid rule) and the final tracking errors.",
                         formatter_class=argparse.RawDescriptionHelpFormatter,
                         epilog="example:\n  python -m wmrcore simulate --controller C3 "
                                "--gains 1.06 1.12 1.95 --reference sinusoid --tf 60 --json")
    sim.add_argument("--controller", required=True, metavar="NAME",
                     help=f"one of {', '.join(_controllers.NAMES)}")
    sim.add_argument("--gains", required=True, nargs="+", type=float, metavar="K",
                     help="gains in the controller's declared order (C1-C3, C6: kx ky kpsi; "
                          "C4: kx ky; C5: kp ka); every gain > 0")
    sim.add_argument("--reference", default="sinusoid", metavar="NAME",
                     help=f"one of {', '.join(_references.NAMES)} (default: sinusoid)")
    sim.add_argument("--reference-param", action="append", default=[], metavar="KEY=VALUE",
                     help="reference parameter, repeatable (e.g. radius=2.5, start=1.0,0.5)")
    sim.add_argument("--plant", default="kinematic", metavar="NAME",
                     help=f"one of {', '.join(_plants.NAMES)} (default: kinematic)")
    sim.add_argument("--T", type=float, default=0.1, metavar="SECONDS",
                     help="sample time [s], > 0 (default 0.1)")
    sim.add_argument("--tf", type=float, default=60.0, metavar="SECONDS",
                     help="final time [s], >= T (default 60)")
    sim.add_argument("--x0", type=float, nargs=3, default=(0.0, 0.0, 0.0),
                     metavar=("X", "Y", "PSI"), help="initial pose [m, m, rad] (default 0 0 0)")
    sim.add_argument("--seed", type=int, default=None,
                     help="seed of the plant's random draws (default 0)")
    sim.add_argument("--psi-dot", default=None, choices=_controllers.PSI_DOT_MODES,
                     help="how C1-C3 evaluate the rate of psi_ez (default closed_form)")
    sim.add_argument("--json", action="store_true", help="print JSON instead of text")

    _add_mce(sub)
    _add_reproduce(sub)
    return parser


def _add_mce(sub: Any) -> None:
    from .mce import DEFAULT_CHUNK, N_PAPER

    p = sub.add_parser(
        "mce", help="run the Monte Carlo Experiment (Section 4.2)",
        description="Run the Monte Carlo Experiment of Section 4.2 (randomised gain search, "
                    "Theorem 1): write mce_<name>.csv with provenance and print the minimum "
                    "cost of each controller.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="example:\n  python -m wmrcore mce --controllers C1 C2 C3 --trials 1000 "
               "--seed 1 --out runs/mce --best")
    p.add_argument("--controllers", nargs="+", default=list(_paper.INTERPOLATION), metavar="NAME",
                   help=f"among {', '.join(_controllers.NAMES)} (default: C1 C2 C3)")
    p.add_argument("--trials", type=int, default=N_PAPER,
                   help=f"trials per controller, >= 1 (default {N_PAPER})")
    p.add_argument("--seed", type=int, default=1, help="seed of the gain draws (default 1)")
    p.add_argument("--plant", default="mobilesim", metavar="NAME",
                   help=f"one of {', '.join(_plants.NAMES)} (default: mobilesim)")
    p.add_argument("--tf", type=float, default=60.0, metavar="SECONDS",
                   help="final time [s] (default 60)")
    p.add_argument("--T", type=float, default=0.1, metavar="SECONDS",
                   help="sample time [s] (default 0.1)")
    p.add_argument("--chunk-size", type=int, default=DEFAULT_CHUNK,
                   help=f"trials simulated per batch (default {DEFAULT_CHUNK})")
    p.add_argument("--workers", type=int, default=0,
                   help="worker processes (0: in-process, the default)")
    p.add_argument("--name", default="cli", help="table name: mce_<name>.csv (default cli)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder: DIR/data (default: WMR_OUTPUT_DIR, else the "
                        "reference data/results)")
    p.add_argument("--best", action="store_true",
                   help="also write mce_best.json in the output folder")


def _add_reproduce(sub: Any) -> None:
    p = sub.add_parser(
        "reproduce", help="run the notebooks (doit + papermill) and build the book",
        description="Run the notebooks as doit tasks (only those whose inputs, parameters "
                    "or code changed) and build the book; with -f, rerun with new "
                    "parameters into runs/<name>/ and write runs/<name>/verdict_diff.md.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="examples:\n"
               "  python -m wmrcore reproduce                  # every notebook, the book\n"
               "  python -m wmrcore reproduce --list           # the registry\n"
               "  python -m wmrcore reproduce -f p.yaml        # p's notebooks and their "
               "downstream -> runs/p/\n"
               "  python -m wmrcore reproduce -f notebooks/params/experiments.kinematic.yaml"
               " \\\n      --only fig07-10_sinusoid --only claims\n"
               "  python -m wmrcore reproduce --check          # does data/results reproduce "
               "here?")
    p.add_argument("--only", action="append", metavar="NAME", default=None,
                   help="run only this notebook (repeatable); no book unless --book")
    p.add_argument("--book", action="store_true", help="build the book also with --only")
    p.add_argument("--no-book", action="store_true", help="do not build the book")
    p.add_argument("-f", "--parameters", metavar="PARAMS.yaml",
                   help="papermill YAML parameters: rerun into a separate folder")
    p.add_argument("--out", metavar="DIR",
                   help="folder of a -f rerun (default runs/<yaml stem>/)")
    p.add_argument("--force", action="store_true",
                   help="execute the selected notebooks even if doit finds them up to date")
    p.add_argument("--in-place", action="store_true",
                   help="execute into notebooks/NAME.ipynb (to commit outputs); needs --only")
    p.add_argument("-j", "--jobs", type=int, default=2,
                   help="notebooks run side by side (doit workers, default 2)")
    p.add_argument("--list", action="store_true", help="print the notebooks and exit")
    p.add_argument("--check", action="store_true",
                   help="re-execute every notebook in a scratch copy (--out DIR, default a "
                        "temporary folder) and compare its results with data/results number "
                        "by number; prints a table, exit 1 on any disagreement (with --book "
                        "the copy's book is built too)")
    p.add_argument("--full", action="store_true",
                   help="with --check: also recompute the committed full-size studies in the "
                        "copy and compare them with data/results/full (about half an hour)")


def run_simulate(args: argparse.Namespace) -> dict[str, Any]:
    """Run the ``simulate`` command.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of the ``simulate`` subcommand.

    Returns
    -------
    dict
        :meth:`wmrcore.SimulationResult.summary` of the run plus the parameters that
        produced it (``reference``, ``plant``, ``T``, ``tf``, ``steps``, ``x0``, ``seed``,
        ``controller_options``), JSON-ready.

    Raises
    ------
    ValueError
        On bad input (the library's checks, before simulating).
    """
    from .simulate import simulate

    ref_params = parse_reference_params(args.reference_param)
    options: dict[str, Any] = {}
    if args.psi_dot is not None:
        if args.controller not in _paper.INTERPOLATION:
            raise ValueError(f"--psi-dot applies only to C1, C2, C3, not to "
                             f"{args.controller!r}")
        options["psi_dot"] = args.psi_dot
    try:
        res = simulate(args.controller, args.gains, {"name": args.reference, **ref_params},
                       plant=args.plant, T=args.T, tf=args.tf, x0=args.x0, seed=args.seed,
                       controller_options=options)
    except TypeError as exc:  # e.g. an unknown --reference-param keyword
        raise ValueError(f"invalid --reference-param for {args.reference!r}: {exc}") from None
    out = res.summary()
    p = res.params
    out.update({"reference": p["reference"], "plant": p["plant"], "T": p["T"],
                "tf": p["tf"], "steps": p["steps"], "x0": p["x0"], "seed": p["seed"],
                "controller_options": p["controller_options"]})
    return out


def _format_text(summary: dict[str, Any]) -> str:
    gains = ", ".join(f"{k}={v:g}" for k, v in summary["gains"].items())
    lines = [f"controller  {summary['controller']} ({gains})",
             f"reference   {summary['reference']['name']}, plant {summary['plant']}, "
             f"T = {summary['T']:g} s, tf = {summary['tf']:g} s ({summary['steps']} steps)",
             f"cost        {summary['cost']:.6g} m²·s  (CΦ, eq. 23, axle centre)"]
    if "cost_control_point" in summary:
        lines.append(f"cost (a)    {summary['cost_control_point']:.6g} m²·s  "
                     "(the point ahead that the law steers)")
    if summary.get("cost_estimate") != summary.get("cost"):
        lines.append(f"cost (est.) {summary['cost_estimate']:.6g} m²·s  (believed pose)")
    lines.append(f"final ex    {summary['final_ex']:+.6g} m")
    lines.append(f"final ey    {summary['final_ey']:+.6g} m")
    return "\n".join(lines)


def run_mce(args: argparse.Namespace) -> int:
    """Run the ``mce`` command (:func:`wmrcore.mce.run`, :func:`wmrcore.mce.write_best`).

    Returns
    -------
    int
        0 on success.

    Raises
    ------
    ValueError
        On bad input (the library's checks, before any trial runs).
    """
    from . import mce, paths

    if args.workers < 0:
        raise ValueError(f"--workers must be >= 0, got {args.workers}")
    out = paths.outputs(args.out)
    executor = None
    try:
        if args.workers > 0:
            from concurrent.futures import ProcessPoolExecutor
            executor = ProcessPoolExecutor(args.workers)
        res = mce.run(args.controllers, n_trials=args.trials, seed=args.seed,
                      plant=args.plant, T=args.T, tf=args.tf, chunk_size=args.chunk_size,
                      executor=executor)
    finally:
        if executor is not None:
            executor.shutdown()
    res.write(out, args.name)
    if args.best:
        mce.write_best(res, out)
    for c in res.controllers:
        g = ", ".join(f"{k}={v:.4f}" for k, v in res.best_gains(c).items())
        print(f"{c}: min cost {res.min_cost(c):.4f} at trial {res.best_trial(c)} ({g})")
    return 0


def run_reproduce(args: argparse.Namespace) -> int:
    """Run the ``reproduce`` command (:func:`wmrcore.pipeline.reproduce`).

    Raises
    ------
    wmrcore.pipeline.UsageError
        On a bad option, notebook name or parameter (before anything is written).
    """
    from .pipeline import reproduce
    from .pipeline.params import UsageError

    if args.full and not args.check:
        raise UsageError("--full works with --check only")
    if args.check:
        from .pipeline.check import run_check

        clash = [o for o, v in (("-f", args.parameters), ("--only", args.only),
                                ("--in-place", args.in_place), ("--list", args.list),
                                ("--no-book", args.no_book and args.book)) if v]
        if clash:
            raise UsageError(f"--check re-executes every notebook with its defaults: it "
                             f"takes no {', '.join(clash)}")
        if args.jobs < 1:
            raise UsageError(f"-j/--jobs must be >= 1, got {args.jobs}")
        return run_check(args.out, build=args.book, jobs=args.jobs, full=args.full)
    build = True if args.book else (False if args.no_book else None)
    return reproduce(only=args.only, params_file=args.parameters, out_dir=args.out,
                     force=args.force, in_place=args.in_place, jobs=args.jobs, build=build,
                     list_only=args.list)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m wmrcore`` and of the ``wmr`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit code: 0 on success, 1 when a run failed, 2 on bad input (with one line
        ``error: ...`` on stderr).
    """
    from .pipeline.params import UsageError

    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:          # --help
        return int(exc.code or 0)
    except _BadInput as exc:
        return _report(str(exc))
    if args.command == "reproduce":
        try:
            return run_reproduce(args)
        except UsageError as exc:
            return _report(str(exc))
    if args.command == "mce":
        try:
            return run_mce(args)
        except ValueError as exc:
            return _report(str(exc))
        except ImportError as exc:
            return _report(f"cannot load a component: {exc}")
    try:
        summary = run_simulate(args)
    except ValueError as exc:
        return _report(str(exc))
    except ImportError as exc:  # a plant whose optional dependency is missing
        return _report(f"cannot load a component: {exc}")
    try:
        print(json.dumps(summary, indent=2) if args.json else _format_text(summary))
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. piped into `head`: not an error of the run
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115  (silence the exit-time flush)
    return 0

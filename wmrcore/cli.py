"""Command-line interface: ``python -m wmrcore <command> ...`` (or the ``wmr`` script).

One argparse parser tree (:func:`build_parser`); each command's ``--help`` ends with an
example.

Commands
--------
``simulate``
    One closed-loop run; prints the cost CΦ (eq. 23), the plant, what the controller
    sensed and the final errors (JSON with ``--json``; the histories as CSV with
    ``--csv``)::

        python -m wmrcore simulate --controller C3 --gains 1.06 1.12 1.95 \\
            --reference sinusoid --tf 60 --json
        python -m wmrcore simulate --controller mymod:PPose --gains kp=1.2 kd=0.4

``mce``
    The Monte Carlo Experiment of Section 4.2 (:func:`wmrcore.mce.run`): writes
    ``mce_<name>.csv`` (and ``mce_best.json`` with ``--best``) into ``runs/mce_<name>/``
    by default, prints the minima::

        python -m wmrcore mce --controllers C1 C3 C7=mymod:PPose --trials 200 --best

``reproduce``
    The pipeline (:func:`wmrcore.pipeline.reproduce`): the notebooks as doit tasks, a
    rerun with new parameters, the book::

        python -m wmrcore reproduce -f p.yaml            # → runs/p/, runs/p/verdict_diff.md
        python -m wmrcore reproduce -f p.yaml --dry-run  # what would run, with what

**Nothing but** ``reproduce`` **writes the reference results.**  ``simulate`` writes only
what ``--csv`` asks for, ``mce`` into ``runs/mce_<name>/`` (or ``--out DIR``, or
``WMR_OUTPUT_DIR``); a target inside ``data/``, ``book/``, ``notebooks/`` or the sources
is refused, and ``mce`` writes ``data/results`` only with ``--write-reference``.  Every
command that writes result files passes :func:`before_writing` before it computes.

Exit codes: 0 success; 1 a run failed (a notebook, the book build), with one line
``error: ...`` on stderr naming the log file; 2 bad input, with one line ``error: ...`` on
stderr (no traceback), nothing computed or written.

``simulate`` and ``mce`` run in a light install (``pip install wmrcore``); ``reproduce``
needs the extra ``[book]``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any, NoReturn

from . import controllers as _controllers
from . import paper as _paper
from . import paths
from . import plants as _plants
from . import references as _references
from .commands import (
    format_text,
    parse_reference_params,  # noqa: F401  (cli.parse_reference_params)
    run_mce,
    run_simulate,
)
from .errors import EXIT_BAD_INPUT, UsageError, missing_extra, one_line

# parse_reference_params, run_simulate and run_mce (wmrcore.commands) are imported here
# for the callers that have always found them in this module.
__all__ = ["main", "build_parser", "before_writing", "run_reproduce"]

_OWN = "module:Class or path/to/file.py:Class"


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors become :class:`UsageError` (one line, exit 2)."""

    def error(self, message: str) -> NoReturn:
        """Raise :class:`UsageError` instead of printing the usage and exiting.

        Parameters
        ----------
        message : str
            The argparse error message.
        """
        raise UsageError(f"{message} (see '{self.prog} --help')")


def _report(message: object) -> int:
    """Write a one-line ``error: ...`` to stderr; return :data:`EXIT_BAD_INPUT`."""
    print(f"error: {one_line(message)}", file=sys.stderr)
    return EXIT_BAD_INPUT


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
    _add_simulate(sub)
    _add_mce(sub)
    _add_reproduce(sub)
    for name in ("simulate", "mce", "reproduce"):
        sub.choices[name].add_argument(
            "--native-simd", action="store_true",
            help="compute with this CPU's own SIMD loops instead of the numeric pin (numpy "
                 "X86_V3, OpenBLAS Haswell; wmrcore.numerics): faster on AVX-512, but the "
                 "last bits may differ from the reference; same as WMR_NATIVE_SIMD=1")
    return parser


def _add_simulate(sub: Any) -> None:
    sim = sub.add_parser(
        "simulate", help="simulate one closed-loop run and print its cost",
        description="Simulate one run; print the cost CΦ (eq. 23, trapezoid rule), the "
                    "plant, what the controller sensed and the final tracking errors. "
                    "Writes nothing unless --csv is given.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="example:\n  python -m wmrcore simulate --controller C3 --gains 1.06 1.12 "
               "1.95 --reference sinusoid --tf 60 --json\n"
               "  python -m wmrcore simulate --controller path/to/mine.py:PPose "
               "--gains kp=1.2 kd=0.4 --csv")
    sim.add_argument("--controller", required=True, metavar="NAME",
                     help=f"one of {', '.join(_controllers.NAMES)}, or your own: {_OWN}")
    sim.add_argument("--gains", required=True, nargs="+", metavar="K",
                     help="gains in the controller's declared order (C1-C3, C6: kx ky kpsi; "
                          "C4: kx ky; C5: kp ka) or as NAME=VALUE pairs; every gain > 0")
    sim.add_argument("--reference", default="sinusoid", metavar="NAME",
                     help=f"one of {', '.join(_references.NAMES)}, or your own: "
                          "module:attr or file.py:attr (default: sinusoid)")
    sim.add_argument("--reference-param", action="append", default=[], metavar="KEY=VALUE",
                     help="reference parameter, repeatable (e.g. radius=2.5, start=1.0,0.5)")
    sim.add_argument("--plant", default="mobilesim", metavar="NAME",
                     help=f"one of {', '.join(_plants.NAMES)} (default: mobilesim, the "
                          "MCE's plant: eq. 1 with the P3-AT firmware's limits; the "
                          "controller sees the true pose)")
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
    sim.add_argument("--csv", nargs="?", const="", default=None, metavar="FILE",
                     help="also write the histories as CSV (SimulationResult.to_csv); "
                          "without FILE: runs/simulate/<controller>_<reference>.csv")


def _add_mce(sub: Any) -> None:
    from .mce import DEFAULT_CHUNK, N_PAPER

    p = sub.add_parser(
        "mce", help="run the Monte Carlo Experiment (Section 4.2)",
        description="Run the Monte Carlo Experiment of Section 4.2 (randomised gain search, "
                    "Theorem 1): write mce_<name>.csv with provenance (and mce_best.json "
                    "with --best) into runs/mce_<name>/data/ and print the minimum cost of "
                    "each controller. The reference results are written only with "
                    "--write-reference.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="example:\n  python -m wmrcore mce --controllers C1 C2 C3 --trials 1000 "
               "--seed 1 --best\n"
               "  python -m wmrcore mce --controllers C3 C7=mymod:PPose --trials 200")
    p.add_argument("--controllers", nargs="+", default=list(_paper.INTERPOLATION), metavar="NAME",
                   help=f"among {', '.join(_controllers.NAMES)}, or your own: {_OWN}, "
                        "optionally LABEL=SPEC (default: C1 C2 C3)")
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
                   help="output folder: DIR/data (default: WMR_OUTPUT_DIR if set, else "
                        "runs/mce_<name>/; relative to the repository root in a clone)")
    p.add_argument("--best", action="store_true",
                   help="also write mce_best.json in the output folder")
    p.add_argument("--write-reference", action="store_true",
                   help="write into the reference results data/results instead (replaces "
                        "the committed files of the same name; no --out)")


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
               "  python -m wmrcore reproduce -f p.yaml --dry-run   # what would run, with "
               "which parameters\n"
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
    p.add_argument("--dry-run", action="store_true",
                   help="check everything, print the notebooks that would run with the "
                        "parameters each would receive, and exit (nothing written)")
    p.add_argument("--nbval", action="store_true",
                   help="execute the reference run's notebooks under nbval (the test "
                        "suite's route: one execution compares the checked cells and "
                        "makes the executed copies; verdicts in .cache/nbval/)")
    p.add_argument("--check", action="store_true",
                   help="re-execute every notebook in a scratch copy (--out DIR, default a "
                        "temporary folder) and compare its results with data/results number "
                        "by number; prints a table, exit 1 on any disagreement (with --book "
                        "the copy's book is built too)")
    p.add_argument("--full", action="store_true",
                   help="with --check: also recompute the committed full-size studies in the "
                        "copy and compare them with data/results/full (about half an hour)")


def _target(text: str, what: str, sub: str | None = None) -> Path:
    """A command-line path, absolute (relative to :func:`wmrcore.paths.workspace`), refused
    when it (or its subfolder ``sub``, where the files go) lies in a reference or source
    folder."""
    p = Path(text).expanduser()
    p = (p if p.is_absolute() else paths.workspace() / p).resolve()
    ref = paths.reference_folder(p) or (paths.reference_folder(p / sub) if sub else None)
    if ref is not None:
        where = ("in the repository outside runs/" if ref == paths.REPO_ROOT else
                 f"in the reference or source folder {ref}")
        raise UsageError(f"{what} {text} lies {where}: nothing but `reproduce` writes there; "
                         f"choose a folder under {paths.runs_dir()} (the default) or outside "
                         "the repository"
                         + (", or pass --write-reference" if what == "--out" else ""))
    return p


def _pin(args: argparse.Namespace) -> None:
    """The numeric pin (:mod:`wmrcore.numerics`) for a command that computes: with
    ``--native-simd`` the opt-out is set for this process and its subprocesses; else, when
    the command line is this process's own (:func:`main` without ``argv``), the process
    re-executes itself under the pin unless it already runs at it."""
    from . import numerics

    if getattr(args, "native_simd", False):
        os.environ[numerics.OPT_OUT] = "1"
    elif getattr(args, "program", False):
        numerics.ensure()


def before_writing(args: argparse.Namespace) -> paths.Outputs | Path | None:
    """The one gate of every command that writes result files, passed before it computes.

    ``mce``: the output folder — ``--write-reference``: the reference results
    (``data/results``; refused together with ``--out``); else ``--out DIR``, else
    ``WMR_OUTPUT_DIR``, else ``runs/mce_<name>/`` — refused (:class:`UsageError`) when it
    lies in a reference or source folder, the line naming ``--write-reference``.
    ``simulate --csv [FILE]``: the file (default
    ``runs/simulate/<controller>_<reference>.csv``), refused in those folders.
    ``reproduce`` (every form that executes notebooks): the pipeline checks its own
    targets; nothing to resolve here.  Every command then computes at the numeric pin
    (``_pin``: the process re-executes itself under it, ``--native-simd`` opts out).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.

    Returns
    -------
    wmrcore.paths.Outputs, pathlib.Path or None
        ``mce``: where it writes; ``simulate``: the CSV file or None; ``reproduce``: None.

    Raises
    ------
    UsageError
        Before anything is computed or written.
    """
    _pin(args)
    if args.command == "mce":
        if args.write_reference:
            if args.out is not None:
                raise UsageError("--write-reference writes data/results: it takes no --out")
            return paths.outputs("reference")
        env = os.environ.get(paths.ENV_VAR) or None
        if args.out is None and env == "reference":
            raise UsageError(f"{paths.ENV_VAR}=reference names the reference results; "
                             "nothing is written there without --write-reference")
        text = args.out or env or str(paths.runs_dir() / f"mce_{args.name}")
        return paths.outputs(_target(text, "--out" if args.out else paths.ENV_VAR, "data"))
    if args.command == "simulate":
        if args.csv is None:
            return None
        name = (f"{args.controller.rpartition(':')[2]}_"
                f"{args.reference.rpartition(':')[2]}.csv")
        return _target(args.csv or str(paths.runs_dir() / "simulate" / name), "--csv")
    return None


def run_reproduce(args: argparse.Namespace) -> int:
    """Run the ``reproduce`` command (:func:`wmrcore.pipeline.reproduce`).

    Raises
    ------
    UsageError
        On a bad option, notebook name or parameter (before anything is written).
    """
    try:
        from .pipeline import reproduce
    except ImportError as exc:   # a light install: the pipeline needs the extra [book]
        raise missing_extra(exc.name or "papermill", "book", "reproduce") from exc

    if args.full and not args.check:
        raise UsageError("--full works with --check only")
    if args.check:
        from .pipeline.check import run_check

        clash = [o for o, v in (("-f", args.parameters), ("--only", args.only),
                                ("--in-place", args.in_place), ("--list", args.list),
                                ("--dry-run", args.dry_run),
                                ("--no-book", args.no_book and args.book)) if v]
        if clash:
            raise UsageError(f"--check re-executes every notebook with its defaults: it "
                             f"takes no {', '.join(clash)}")
        if args.jobs < 1:
            raise UsageError(f"-j/--jobs must be >= 1, got {args.jobs}")
        before_writing(args)
        return run_check(args.out, build=args.book, jobs=args.jobs, full=args.full,
                         nbval=args.nbval)
    if not (args.list or args.dry_run):
        before_writing(args)
    build = True if args.book else (False if args.no_book else None)
    return reproduce(only=args.only, params_file=args.parameters, out_dir=args.out,
                     force=args.force, in_place=args.in_place, jobs=args.jobs, build=build,
                     list_only=args.list, dry_run=args.dry_run, nbval=args.nbval)


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``python -m wmrcore`` and of the ``wmr`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit code: 0 on success, 1 when a run failed, 2 on bad input (each failure with
        one line ``error: ...`` on stderr).
    """
    program = argv is None              # this process's own command line (may re-execute)
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:          # --help
        return int(exc.code or 0)
    except UsageError as exc:
        return _report(exc)
    args.program = program
    try:
        if args.command == "reproduce":
            return run_reproduce(args)
        target = before_writing(args)
        if args.command == "mce":
            return run_mce(args, target)
        summary = run_simulate(args, csv=target)
    except (UsageError, ValueError) as exc:
        return _report(exc)
    except ImportError as exc:  # an optional dependency (an extra) is missing
        return _report(exc)
    try:
        print(json.dumps(summary, indent=2) if args.json else format_text(summary))
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. piped into `head`: not an error of the run
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115  (silence the exit-time flush)
    return 0

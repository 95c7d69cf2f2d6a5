"""The gain sets of the experiments: the MCE's tuned gains and Table 1's as printed.

All six controllers run with the gains tuned by the Monte Carlo experiment
(``data/results/mce_best.json``, gain set ``"mce"``); C1–C3 also with Table 1's gains as
printed (``data/paper/table1.json``, gain set ``"table1"``).  Until the MCE result exists,
:data:`PLACEHOLDER_GAINS` stand in and :func:`mce_gains` says so.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .. import paper, paths, store
from ..controllers import NAMES, Controller, get, parse_gains

__all__ = ["CONTROLLERS", "PLACEHOLDER_GAINS", "mce_gains", "table1_gains", "gainsets",
           "mce_origin", "named_gains", "parse_gain_set"]

CONTROLLERS: tuple[str, ...] = NAMES

#: Stand-in gains used only while ``data/results/mce_best.json`` does not exist
#: (C1–C3: Table 1's C3 row rounded; C4–C6: values inside each law's usual range).
PLACEHOLDER_GAINS: dict[str, dict[str, float]] = {
    "C1": {"kx": 1.0, "ky": 1.0, "kpsi": 2.0},
    "C2": {"kx": 1.0, "ky": 1.0, "kpsi": 2.0},
    "C3": {"kx": 1.0, "ky": 1.0, "kpsi": 2.0},
    "C4": {"kx": 1.0, "ky": 1.0},
    "C5": {"kp": 1.0, "ka": 2.0},
    "C6": {"kx": 1.0, "ky": 10.0, "kpsi": 3.0},
}


_GAIN_ALIASES = {"kψ": "kpsi", "k_psi": "kpsi", "k_x": "kx", "k_y": "ky",
                 "k_p": "kp", "k_a": "ka"}


def named_gains(names: Sequence[str], g: Any, who: str = "the controller"
                ) -> dict[str, float]:
    """One gain set as ``{name: value}`` in the order of ``names``.

    ``g`` is a mapping (keys may be spelled ``kψ``, ``k_psi``, ``k_x`` … as in the
    paper's tables) or a sequence in the order of ``names``.

    Raises
    ------
    ValueError
        If a gain of ``names`` is missing or a sequence has the wrong length (naming
        ``who``).
    """
    if isinstance(g, Mapping):
        out = {_GAIN_ALIASES.get(str(k), str(k)): float(v) for k, v in g.items()}
        missing = [n for n in names if n not in out]
        if missing:
            raise ValueError(f"gains of {who} lack {', '.join(missing)}: {dict(g)}")
        return {n: out[n] for n in names}
    vals = [float(v) for v in g]
    if len(vals) != len(names):
        raise ValueError(f"gains of {who} need {len(names)} values, got {vals}")
    return dict(zip(names, vals, strict=True))


def parse_gain_set(controller: Controller, g: Any) -> dict[str, float]:
    """One gain set of ``controller`` checked: :func:`named_gains`, then every gain finite
    and ``> 0`` (:func:`wmrcore.controllers.parse_gains`).

    Raises
    ------
    ValueError
        Naming the controller and the gain.
    """
    named = named_gains(controller.gain_names, g, controller.name)
    parse_gains(controller, named)
    return named


def _controller_entries(obj: Any) -> Mapping[str, Any]:
    if isinstance(obj, Mapping) and isinstance(obj.get("controllers"), Mapping):
        return obj["controllers"]
    if isinstance(obj, Mapping):
        return obj
    raise ValueError("expected a mapping of controllers")


def _entry_gains(entry: Any) -> Any:
    if isinstance(entry, Mapping) and "gains" in entry:
        return entry["gains"]
    return entry


def mce_gains(path=None, *, out: paths.Outputs | None = None, verbose: bool = True
              ) -> tuple[dict[str, dict[str, float]], str]:
    """Gains of C1–C6 tuned by the Monte Carlo experiment.

    Parameters
    ----------
    path : path-like, optional
        The ``mce_best.json`` to read (layout ``{controller: {"gains": {name: value},
        "cost": ..}}``, written with provenance by the MCE notebook).
    out : wmrcore.paths.Outputs, optional
        Resolve ``mce_best.json`` as an input of this run (:meth:`Outputs.input`): the
        run's own MCE result when the run produced one, else the reference result — and
        record which.  Default (neither ``path`` nor ``out``): the outputs of this process,
        :func:`wmrcore.paths.outputs` (a rerun kernel's ``WMR_OUTPUT_DIR``, else the
        reference result).
    verbose : bool
        Print a notice when the placeholder gains are used.

    Returns
    -------
    (dict, str)
        ``{controller: {gain: value}}`` for all six controllers and the source: the file's
        repository-relative path with ``(this run)`` or ``(reference)``, or
        ``"placeholder"`` (:data:`PLACEHOLDER_GAINS`) for the controllers the file does
        not hold (or all, if it does not exist).
    """
    origin = ""
    if path is not None:
        p = paths.Path(path)
    else:
        # default: the process's own outputs (WMR_OUTPUT_DIR in a rerun kernel)
        p, rec = (out or paths.outputs()).resolve_input("mce_best.json")
        origin = {"run": " (this run)", "reference": " (reference)"}.get(rec.source, "")
    gains = {c: dict(v) for c, v in PLACEHOLDER_GAINS.items()}
    if not p.exists():
        if verbose:
            print(f"NOTICE: {p.name} not found; using the placeholder gains "
                  "wmrcore.experiments.PLACEHOLDER_GAINS (rerun after the MCE).")
        return gains, "placeholder"
    entries = _controller_entries(store.read_result_json(p))
    missing = []
    for c in CONTROLLERS:
        if c in entries:
            gains[c] = named_gains(get(c).gain_names, _entry_gains(entries[c]), c)
        else:
            missing.append(c)
    try:
        src = str(p.resolve().relative_to(paths.REPO_ROOT))
    except ValueError:
        src = "<output_dir>/data/" + p.name if origin == " (this run)" else p.name
    src += origin
    if missing:
        if verbose:
            print(f"NOTICE: {p.name} lacks {', '.join(missing)}; placeholder gains for those.")
        src += f" (placeholder for {', '.join(missing)})"
    return gains, src


def table1_gains(path=None) -> dict[str, dict[str, float]]:
    """Table 1's gains of C1–C3 as printed (:func:`wmrcore.paper.table1`)."""
    t1 = paper.table1(path)
    return {c: dict(g) for c, g in t1.gains.items()}


def gainsets(*, out: paths.Outputs | None = None, verbose: bool = True,
             given: Mapping[str, Any] | None = None,
             controllers: Sequence[Any] | None = None
             ) -> tuple[dict[str, dict[str, dict[str, float]]], dict[str, str]]:
    """Both gain sets: ``{"mce": {C1..C6: gains}, "table1": {C1..C3: gains}}`` and sources.

    Parameters
    ----------
    out : wmrcore.paths.Outputs, optional
        Resolve the MCE result as an input of this run (see :func:`mce_gains`).
    verbose : bool
        Print a notice when placeholder gains stand in.
    given : mapping, optional
        The experiment notebooks' parameter ``gains``: ``{controller: gains}`` (a list in
        the controller's declared order, or ``{name: value}``).  These controllers run
        with the given gains **instead of** their MCE-tuned ones in the gain set
        ``"mce"`` (the one the figures and claims read); ``sources["mce"]`` says so.
        Default: none (the MCE's gains for all).
    controllers : sequence of str or Controller, optional
        The controllers of the run (:func:`wmrcore.usercode.selection`).  A controller of
        your own takes its gains from ``given``, else from the MCE result under its label
        (a rerun that also ran ``fig02-05_monte_carlo`` with it).

    Raises
    ------
    ValueError
        A ``given`` controller not in the run, gains that do not fit their controller, or
        a controller of your own without gains.
    """
    mce, src = mce_gains(out=out, verbose=verbose)
    sources = {"mce": src, "table1": "data/paper/table1.json"}
    ctrls = list(controllers) if controllers is not None else list(CONTROLLERS)
    by_name = {c if isinstance(c, str) else c.name: c for c in ctrls}
    given = dict(given or {})
    unknown = sorted(set(given) - set(by_name))
    if unknown:
        raise ValueError(f"gains given for {', '.join(unknown)}, which the run does not have "
                         f"(its controllers: {', '.join(by_name)})")
    own = [n for n, c in by_name.items() if not isinstance(c, str)]
    if own:
        entries = _own_entries(out)
        for n in own:
            if n not in given and n not in entries:
                raise ValueError(f"no gains for {n}: give them (gains: {{{n}: [...]}}, in the "
                                 f"order {', '.join(by_name[n].gain_names)}) or run "
                                 "fig02-05_monte_carlo with it in the same rerun")
            if n not in given:
                mce[n] = named_gains(by_name[n].gain_names, _entry_gains(entries[n]), n)
    for n, g in given.items():
        c = by_name[n]
        names = get(c).gain_names if isinstance(c, str) else c.gain_names
        mce[n] = named_gains(names, g, n)
    if given:
        sources["mce"] = f"{src}; given in the parameters: {', '.join(sorted(given))}"
    return {"mce": mce, "table1": table1_gains()}, sources


def _own_entries(out: paths.Outputs | None) -> Mapping[str, Any]:
    """The MCE result's entries (every controller it holds, those of one's own too)."""
    p, _ = (out or paths.outputs()).resolve_input("mce_best.json")
    return _controller_entries(store.read_result_json(p)) if p.exists() else {}



def mce_origin(sources: dict[str, str]) -> str:
    """Where the MCE gain set came from, in words (for a notebook's summary).

    ``sources`` as returned by :func:`gainsets`: ``"MCE result"`` when every controller's
    gains come from the MCE's result file, else what stood in for them.
    """
    src, _, given = sources["mce"].partition("; given in the parameters: ")
    note = f"; given in the parameters: {given}" if given else ""
    if src == "placeholder":
        return "placeholder gains (no MCE result found)" + note
    if "(placeholder for" in src:
        return "MCE result" + src[src.index(" (placeholder for"):] + note
    return "MCE result" + note

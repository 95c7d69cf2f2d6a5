"""Chaotic MCE trials: those whose cost a 1e-12 m nudge of the start pose moves.

Some gain sets put the closed loop in a limit cycle against the plant's rate and
acceleration limits (Section 4.2's MobileSim-like plant).  There the trajectory amplifies
any difference in the last bit of a floating-point number: the start pose moved by
1e-12 m, or numpy's ``sin``/``cos`` computed by another SIMD kernel on another CPU
(:mod:`wmrcore.machine`).  The cost of such a trial is a property of the machine as much
as of the gains — while the MCE's minimum (attained by a well-behaved trial) and every
verdict built on it are not.

A trial is **chaotic** when moving the start position by ``±PERTURBATION`` in x and y
(two extra batched runs of all trials) changes its cost CΦ (eq. 23) by more than
``THRESHOLD`` relative.  :func:`chaotic_trials` flags one controller's trials,
:func:`flag_result` every controller of an :class:`~wmrcore.mce.experiment.MCEResult`,
:func:`write_flags` writes the flags beside the MCE table (``mce_<name>_chaos.csv``:
controller, trial, chaotic) and :func:`read_flags` reads them back;
:func:`chaos_markdown` is the sentence the book prints.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import store
from ..controllers import Controller
from .experiment import MCEResult, evaluate

__all__ = ["PERTURBATION", "THRESHOLD", "chaotic_trials", "flag_result", "write_flags",
           "read_flags", "chaos_markdown", "flags_name"]

#: Start-position nudge [m] (added to and subtracted from x and y).
PERTURBATION = 1e-12
#: Relative cost change above which a trial is chaotic.
THRESHOLD = 1e-6


def chaotic_trials(controller: str | Controller, gains: NDArray[np.float64],
                   costs: NDArray[np.float64], *, x0: Sequence[float] = (0.0, 0.0, 0.0),
                   perturbation: float = PERTURBATION, threshold: float = THRESHOLD,
                   **sim: Any) -> NDArray[np.bool_]:
    """Flag the trials whose cost a start nudge of ``perturbation`` moves.

    Parameters
    ----------
    controller : str or Controller
        Controller name, or a controller of your own.
    gains : numpy.ndarray, shape (N, k)
        The trials' gains.
    costs : numpy.ndarray, shape (N,)
        Their costs at ``x0`` (the MCE's).
    x0 : (x, y, ψ)
        The MCE's start pose [m, m, rad].
    perturbation : float
        Nudge [m] of x and y, > 0.
    threshold : float
        Relative change of CΦ that makes a trial chaotic, > 0.
    **sim
        The rest of the MCE's settings (``plant``, ``T``, ``tf``, ``reference``,
        ``chunk_size``, plant options), passed to :func:`~wmrcore.mce.evaluate`.

    Returns
    -------
    numpy.ndarray of bool, shape (N,)
        True where ``max(|C(x0 ± δ) − C(x0)|) > threshold · |C(x0)|`` (or a cost is not
        finite).
    """
    if not (np.isfinite(perturbation) and perturbation > 0):
        raise ValueError(f"perturbation must be a finite number > 0 [m], got {perturbation!r}")
    if not (np.isfinite(threshold) and threshold > 0):
        raise ValueError(f"threshold must be a finite number > 0, got {threshold!r}")
    base = np.asarray(costs, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    change = np.zeros_like(base)
    for sign in (1.0, -1.0):
        moved = x0 + sign * perturbation * np.array([1.0, 1.0, 0.0])
        other = evaluate(controller, gains, x0=moved.tolist(), progress=False, **sim)
        with np.errstate(invalid="ignore"):
            # np.maximum, not np.fmax: a NaN nudged cost must stay NaN (and flag the trial)
            change = np.maximum(change, np.abs(other - base))
    bad = ~np.isfinite(base) | ~np.isfinite(change)
    return bad | (change > threshold * np.abs(base))


def flag_result(result: MCEResult, *, perturbation: float = PERTURBATION,
                threshold: float = THRESHOLD, chunk_size: int | None = None,
                instances: Mapping[str, Controller] | None = None
                ) -> dict[str, NDArray[np.bool_]]:
    """:func:`chaotic_trials` for every controller of an MCE, with the MCE's own settings
    (``result.params``: reference, plant and its options, T, tf, x0, seed, each
    controller's options).  A paper controller is rebuilt by name; one of your own is
    taken from ``instances`` (``{name: Controller}``, e.g. the non-string entries of
    :func:`wmrcore.usercode.selection`)."""
    p = result.params
    sim = {"reference": p["reference"], "plant": p["plant"], "T": p["T"], "tf": p["tf"],
           "seed": p["seed"], **dict(p.get("plant_options", {}))}
    if chunk_size is not None:
        sim["chunk_size"] = chunk_size
    given = p.get("controller_options_given", {})
    own = dict(instances or {})
    return {c: chaotic_trials(own.get(c, c), result.gains[c], result.costs[c], x0=p["x0"],
                              perturbation=perturbation, threshold=threshold,
                              controller_options=(given.get(c) or None) if c not in own
                              else None, **sim)
            for c in result.controllers}


def flags_name(name: str) -> str:
    """File name of the flags of ``mce_<name>.csv``."""
    return f"mce_{name}_chaos.csv"


def write_flags(flags: Mapping[str, NDArray[np.bool_]], path: str | Path,
                params: Mapping[str, Any], seed: Any = None) -> Path:
    """Write the flags (``mce_<name>_chaos.csv``: controller, trial, chaotic 0/1) with
    provenance."""
    rows = [[c, i, int(bool(f))] for c, fl in flags.items() for i, f in enumerate(fl)]
    full = {**params, "perturbation_m": PERTURBATION, "threshold": THRESHOLD}
    return store.write_table(path, ["controller", "trial", "chaotic"], rows, full, seed)


def read_flags(path: str | Path) -> dict[str, NDArray[np.bool_]]:
    """``{controller: flags}`` from a file of :func:`write_flags` (refused without its
    provenance)."""
    _, rows = store.read_table(path)
    out: dict[str, list[bool]] = {}
    for c, _, f in rows:
        out.setdefault(c, []).append(f == "1")
    return {c: np.array(v, dtype=bool) for c, v in out.items()}


def chaos_markdown(flags: Mapping[str, NDArray[np.bool_]], n_trials: int | None = None) -> str:
    """The book's paragraph: how many trials of each controller are chaotic, and what it
    means for the numbers."""
    counts = {c: int(np.count_nonzero(f)) for c, f in flags.items()}
    n = n_trials if n_trials is not None else max((f.size for f in flags.values()), default=0)
    listed = ", ".join(f"{c} {k}" for c, k in counts.items())
    total = sum(counts.values())
    return (
        f"**Chaotic trials.** A trial is chaotic when moving the start position by "
        f"{PERTURBATION:g} m changes its cost by more than {THRESHOLD:g} relative. Of the "
        f"{n:,} trials per controller, {total} are chaotic ({listed}). Their costs depend "
        "on the last bits of the floating-point arithmetic and so on the machine (the "
        "CPU's SIMD kernels): another computer gives other values for them. The minima, "
        "the gains that attain them and every verdict built on them are not chaotic and "
        "repeat on any machine (chapter Reproducibility).\n")

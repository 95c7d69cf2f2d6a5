"""Reading the long cost tables into paired readings (criteria v3).

The experiments' results reach the claims only through the long cost tables
``experiment_costs_<experiment>.csv`` (:mod:`wmrcore.experiments.costs`).  A *reading* is
one pose of the robot experiments: ``believed`` (odometry, primary), ``true``, and the
``noise_free`` run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import paper
from ..experiments.costs import CostTable, read_cost_tables
from .inputs import Inputs

__all__ = ["READINGS", "cost_table", "quantity", "reading_values", "paired_kwargs",
           "other_cases"]

READINGS = ("believed", "true", "noise_free")

_TABLES: dict[tuple, CostTable] = {}

def cost_table(inp: Inputs, claim: Mapping[str, Any]) -> CostTable:
    """The claim's cost tables, each parsed once per file version (the claims read the
    same two tables for a dozen claims and again for each sensitivity setting)."""
    parts = []
    for f in (inp.require(n) for n in claim["inputs"] if n.startswith("experiment_costs_")):
        st = f.stat()
        key = (str(f.resolve()), st.st_mtime_ns, st.st_size, inp.check)
        if key not in _TABLES:
            _TABLES[key] = read_cost_tables([f], check=inp.check)
        parts.append(_TABLES[key])
    if len(parts) == 1:
        return parts[0]
    return CostTable([r for t in parts for r in t.rows], " + ".join(t.source for t in parts))


def quantity(base: str, reading: str) -> str:
    """The cost table's quantity of ``base`` ("cost", "rms_ss", …) in ``reading``."""
    if base == "cost_control_point":
        return "cost_control_point" if reading != "believed" else "cost_control_point_believed"
    return f"{base}_{'believed' if reading == 'believed' else 'true'}"


def reading_values(t: CostTable, exp: str, case: str, reading: str, base: str = "cost",
                   controllers: Sequence[str] | None = None, gainset: str = "mce"
                   ) -> tuple[dict[str, np.ndarray], str]:
    """``({controller: values}, note)`` of one reading; without an ensemble (a plant with
    no odometry) every reading is the noise-free run, and the note says so."""
    ctrls = list(controllers or [c for c in t.controllers(exp, case, gainset)
                                 if c in paper.CONTROLLERS])
    if reading != "noise_free" and t.members(exp, case, gainset):
        return t.ensemble(exp, case, gainset, quantity(base, reading), ctrls), ""
    note = "" if reading == "noise_free" else "no odometry ensemble: the noise-free run"
    return t.single(exp, case, gainset, "noise_free", quantity(base, "true"), ctrls), note


def paired_kwargs(t: CostTable, exp: str, case: str, base: str) -> dict[str, Any]:
    """The keywords of :meth:`wmrcore.outcome.IntervalRule.compare` for ``base`` (a cost
    or an RMS error)."""
    if base.startswith("rms"):
        return {"scale": "rms"}
    return {"scale": "cost", "duration": t.duration(exp, case, "mce")}


def other_cases(t: CostTable, exp: str, case: str) -> list[str]:
    """The cases a summed case (``"sum"``) adds up: the experiment's other cases, in
    numeric order where they are numbers (none for any other case)."""
    if case != "sum":
        return []
    cases = {r.case for r in t.select(experiment=exp)} - {case}

    def key(c: str) -> tuple[int, float, str]:
        try:
            return (0, float(c), c)
        except ValueError:
            return (1, 0.0, c)

    return sorted(cases, key=key)

"""The paper's own data, in one place (bottom layer above :mod:`wmrcore.paths`).

This module is the only library code that reads ``data/paper/`` or knows what the paper
states: Table 1 (:func:`table1`), the claims registry (:func:`claims_registry`), the
declaration of the explanation study "Why C3 does not win" (:func:`why_c3_declaration`), the
controller groups (:data:`INTERPOLATION`, :data:`COMPARISON`, :data:`CONTROLLERS`), the
settings the paper states (:data:`SETTINGS`) and Theorem 1 (:func:`sample_size`, eq. 20).
Everything else imports from here; tests keep their own independent copy of the few
printed numbers they check.

The paper: "Interpolation based controller for trajectory tracking in mobile robots",
J Intell Robot Syst 86:569–581 (2017).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

from .paths import PAPER_DATA
from .validation import check_int_at_least, check_open_unit

__all__ = ["INTERPOLATION", "COMPARISON", "CONTROLLERS", "TABLE1_FILE", "CLAIMS_FILE",
           "WHY_C3_FILE", "Table1", "table1", "table1_raw", "claims_registry",
           "why_c3_declaration", "Settings", "SETTINGS", "sample_size", "failure_probability",
           "group_of"]

#: The paper's interpolation-based controllers (Section 2): orders 0, 1, 2.
INTERPOLATION: tuple[str, ...] = ("C1", "C2", "C3")
#: The controllers the paper compares against (Section 5, Table 2): Resende et al.,
#: Michałek & Kozłowski, Kanayama et al.
COMPARISON: tuple[str, ...] = ("C4", "C5", "C6")
#: All six, in the paper's order.
CONTROLLERS: tuple[str, ...] = INTERPOLATION + COMPARISON

TABLE1_FILE = PAPER_DATA / "table1.json"
CLAIMS_FILE = PAPER_DATA / "claims.json"
WHY_C3_FILE = PAPER_DATA / "why_c3.json"


def group_of(controller: str) -> str:
    """``"interpolation"`` (C1–C3), ``"comparison"`` (C4–C6) or ``"other"``."""
    if controller in INTERPOLATION:
        return "interpolation"
    if controller in COMPARISON:
        return "comparison"
    return "other"


def _read(path: Path) -> Any:
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"paper data file {path} does not exist") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"malformed JSON in paper data file {path}: {exc}") from None


# ---------------------------------------------------------------- Table 1

@dataclass(frozen=True)
class Table1:
    """Table 1 of the paper (Section 4.2): the MCE's minimum costs and gains of C1–C3.

    Attributes
    ----------
    cost : mapping controller → float
        Minimum cost CΦ (eq. 23) found by the MCE.
    gains : mapping controller → mapping gain → float
        ``{"kx", "ky", "kpsi"}`` of the best trial.
    delta, eps : float
        Confidence and accuracy of Section 4.2 (0.01, 0.007).
    n_trials : int
        Trials per controller the paper ran (1,000).
    gain_bounds : (float, float)
        The open interval of every gain (0, 5).
    source : mapping
        Where in the paper the values stand.
    """

    cost: Mapping[str, float]
    gains: Mapping[str, Mapping[str, float]]
    delta: float
    eps: float
    n_trials: int
    gain_bounds: tuple[float, float]
    source: Mapping[str, Any]

    def gain_vector(self, controller: str) -> tuple[float, float, float]:
        """``(kx, ky, kψ)`` of one controller."""
        if controller not in self.gains:
            raise ValueError(f"Table 1 has no row for controller {controller!r} "
                             f"(rows: {', '.join(self.gains)})")
        g = self.gains[controller]
        return (g["kx"], g["ky"], g["kpsi"])


def table1(path: str | os.PathLike[str] | None = None) -> Table1:
    """Read Table 1 (default ``data/paper/table1.json``), checking its shape.

    Raises
    ------
    ValueError
        If the file is missing, malformed, or lacks a field (naming it).
    """
    p = Path(path) if path is not None else TABLE1_FILE
    return _table1_from(_read(p), p)


def _table1_from(raw: Mapping[str, Any], p: Path) -> Table1:
    for key in ("controllers", "delta", "eps", "n_trials", "gain_bounds"):
        if key not in raw:
            raise ValueError(f"{p}: Table 1 lacks the field {key!r}")
    cost: dict[str, float] = {}
    gains: dict[str, Mapping[str, float]] = {}
    for c, row in raw["controllers"].items():
        if c not in INTERPOLATION:
            raise ValueError(f"{p}: Table 1 row {c!r} is not one of {INTERPOLATION}")
        g = row.get("gains", {})
        if set(g) != {"kx", "ky", "kpsi"}:
            raise ValueError(f"{p}: Table 1 row {c} needs gains kx, ky, kpsi, got {sorted(g)}")
        cost[c] = float(row["cost"])
        gains[c] = MappingProxyType({k: float(v) for k, v in g.items()})
    lo, hi = raw["gain_bounds"]
    return Table1(MappingProxyType(cost), MappingProxyType(gains), float(raw["delta"]),
                  float(raw["eps"]), int(raw["n_trials"]), (float(lo), float(hi)),
                  MappingProxyType(dict(raw.get("source", {}))))


def table1_raw(path: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """Table 1's file as written (the dict of :func:`table1`'s source, with its notes)."""
    p = Path(path) if path is not None else TABLE1_FILE
    raw = _read(p)
    _table1_from(raw, p)                           # checked
    return raw


def claims_registry(path: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """The raw claims registry (default ``data/paper/claims.json``); see :mod:`wmrcore.claims`."""
    return _read(Path(path) if path is not None else CLAIMS_FILE)


#: The sections every declaration of the explanation study must hold.
_WHY_C3_KEYS = ("written", "revisions", "quantity", "rule", "baseline", "factors",
                "counterfactuals", "settings", "accrual", "limits", "steady_state")
_COUNTERFACTUAL_KEYS = ("id", "factor", "label", "against", "plant", "odometry", "gains",
                        "start", "text")


def why_c3_declaration(path: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """The declaration of the explanation study "Why C3 does not win" (default
    ``data/paper/why_c3.json``): the quantity explained, the counterfactuals (one factor
    removed each, with the run each is set against), the rule that says when a factor
    explains the penalty, and the settings of the time split and the limit intervals.
    Committed before the study computed anything (:mod:`wmrcore.studies.why_c3`).

    Raises
    ------
    ValueError
        If the file is missing or malformed, lacks a section (naming it), a
        counterfactual lacks a field, two share an id, or one is set against an unknown
        run.
    """
    p = Path(path) if path is not None else WHY_C3_FILE
    raw = _read(p)
    if not isinstance(raw, Mapping):
        raise ValueError(f"{p}: the declaration must be a JSON object")
    for key in _WHY_C3_KEYS:
        if key not in raw:
            raise ValueError(f"{p}: the declaration lacks the section {key!r}")
    ids = [raw["baseline"].get("id")]
    for cf in raw["counterfactuals"]:
        for key in _COUNTERFACTUAL_KEYS:
            if key not in cf:
                raise ValueError(f"{p}: counterfactual {cf.get('id', '?')!r} lacks {key!r}")
        if cf["factor"] not in raw["factors"]:
            raise ValueError(f"{p}: counterfactual {cf['id']!r} names the unknown factor "
                             f"{cf['factor']!r} (factors: {', '.join(raw['factors'])})")
        if cf["id"] in ids:
            raise ValueError(f"{p}: the id {cf['id']!r} is declared twice")
        ids.append(cf["id"])
    for cf in raw["counterfactuals"]:
        if cf["against"] not in ids:
            raise ValueError(f"{p}: counterfactual {cf['id']!r} is set against the unknown "
                             f"run {cf['against']!r}")
    return dict(raw)


# ---------------------------------------------------------------- stated settings

@dataclass(frozen=True)
class Settings:
    """What the paper states about its experiments (and nothing it does not).

    Attributes
    ----------
    robot_start : (x, y)
        Robot start position of both experiments, the origin (Sections 5.1, 5.2); the
        heading is not stated.
    sinusoid_start : (x, y)
        Where the sinusoidal reference begins, (1 m, 1 m) (Section 5.1).
    circle_start : (x, y)
        Where the circles begin, (1 m, 0.5 m) (Section 5.2).
    radii : tuple of float
        Circle radii 1.5, 2.5, 3.5 m (Section 5.2).
    sample_time : float or None
        Not stated (None).
    """

    robot_start: tuple[float, float] = (0.0, 0.0)
    sinusoid_start: tuple[float, float] = (1.0, 1.0)
    circle_start: tuple[float, float] = (1.0, 0.5)
    radii: tuple[float, ...] = (1.5, 2.5, 3.5)
    sample_time: float | None = None


SETTINGS = Settings()


# ---------------------------------------------------------------- Theorem 1

def sample_size(delta: float, eps: float) -> int:
    """Smallest ``N`` satisfying eq. 20, ``N ≥ ln(1/δ) / ln(1/(1−ε))``.

    Equivalently the smallest ``N`` with ``(1 − ε)^N ≤ δ`` — the form decided here, so
    the boundary case ``δ = (1 − ε)^N`` gives exactly ``N`` (eq. 20 holds with equality)
    whatever the rounding of the logarithms.  At the paper's δ = 0.01, ε = 0.007 this is
    **656**, not the 1,000 of Section 4.2.

    Parameters
    ----------
    delta : float
        Confidence parameter δ ∈ (0, 1): the probability that the guarantee fails.
    eps : float
        Accuracy ε ∈ (0, 1).

    Raises
    ------
    ValueError
        If δ or ε lies outside the open interval (0, 1).
    """
    delta = check_open_unit("delta", delta)
    eps = check_open_unit("eps", eps)
    n = max(1, math.ceil(math.log(delta) / math.log1p(-eps)))
    while n > 1 and (1.0 - eps) ** (n - 1) <= delta:
        n -= 1
    while (1.0 - eps) ** n > delta:
        n += 1
    return n


def failure_probability(n: int, eps: float) -> float:
    """``(1 − ε)^N``: the smallest δ that ``N`` trials guarantee (eq. 20 solved for δ).

    The probability that all ``N`` i.i.d. draws miss the best ε-fraction (≈ 0.00089 for
    N = 1,000, ε = 0.007), computed as ``exp(N·log1p(−ε))``.

    Raises
    ------
    ValueError
        If ``n`` is not an integer ``≥ 1`` or ε lies outside (0, 1).
    """
    n = check_int_at_least("n", n, 1)
    eps = check_open_unit("eps", eps)
    return float(math.exp(n * math.log1p(-eps)))

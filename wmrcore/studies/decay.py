"""The exponential decay of the position error (Section 3's claim
``exponential_convergence`` of :mod:`wmrcore.claims`, written by the ``claims`` notebook).

Moved here from :mod:`wmrcore.convergence` (unchanged), so that the Section 3 checks
import nothing of the studies and the studies' import of them closes no cycle.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import references
from ..convergence import INTERPOLATION
from ..experiments.gains import table1_gains
from ..simulate import simulate
from .fold import RootChoice

__all__ = ["convergence_study"]


def convergence_study(controllers: Sequence[str] = INTERPOLATION, *,
                      variants: Sequence[str] = (),
                      gains: Mapping[str, Mapping[str, float]] | None = None,
                      poses: Sequence[Sequence[float]] = ((0.0, 0.0, 0.0),),
                      reference: Any = None, T: float = 0.01, tf: float = 40.0,
                      floor: float = 1e-7) -> dict[str, Any]:
    """Exponential decay of the position error (Section 3), at a small sample time.

    Each run is fitted by least squares, ``log‖e_p(t)‖ ≈ a − λt``, over its convergence
    phase: from the first time ``‖e_p‖ ≤ ½‖e_p(0)‖`` until it first falls below
    ``floor`` (or the end).

    ``variants`` adds C3 under other root rules (names of :data:`ROOT_CHOICES`), marked
    ``"variant": True`` (information, not part of the paper's claim).

    Returns
    -------
    dict
        ``runs``: one per controller × pose, with ``rate`` λ [1/s], ``r2`` of the fit,
        ``final_ratio`` ``‖e_p(tf)‖/‖e_p(0)‖`` and the fit window.
    """
    gains = gains or table1_gains()
    ref = reference if reference is not None else references.line(start=(1.0, 1.0),
                                                                   heading=0.0, speed=0.2)
    X = np.asarray(poses, dtype=float).reshape(-1, 3)
    runs = []
    todo = [(c, c, gains[c], False) for c in controllers]
    todo += [(RootChoice(2, v), f"C3/{v}", gains["C3"], True) for v in variants]
    for ctrl, c, g, variant in todo:
        tiled = {k: np.full(len(X), float(v)) for k, v in g.items()}
        res = simulate(ctrl, tiled, ref, plant="kinematic", T=T, tf=tf, x0=X)
        err = np.hypot(res.ex, res.ey)
        for i in range(len(X)):
            e = err[:, i]
            e0 = e[0]
            start = int(np.argmax(e <= 0.5 * e0)) if np.any(e <= 0.5 * e0) else 0
            below = np.nonzero(e < floor)[0]
            stop = int(below[0]) if below.size else len(e)
            tt, le = res.t[start:stop], np.log(np.maximum(e[start:stop], 1e-300))
            if len(tt) >= 3:
                A = np.column_stack([np.ones_like(tt), tt])
                coef, *_ = np.linalg.lstsq(A, le, rcond=None)
                fit = A @ coef
                ss = float(np.sum((le - le.mean()) ** 2))
                r2 = 1.0 - float(np.sum((le - fit) ** 2)) / ss if ss > 0 else 1.0
                rate = float(-coef[1])
            else:
                r2, rate = 1.0, math.inf
            runs.append({"controller": c, "variant": variant, "x0": X[i].tolist(),
                         "rate": rate, "r2": r2,
                         "final_ratio": float(e[-1] / e0), "window": [float(res.t[start]),
                                                                     float(res.t[stop - 1])]})
    return {"runs": runs, "T": T, "tf": tf, "reference": {"name": ref.name, **ref.params()},
            "floor": floor}


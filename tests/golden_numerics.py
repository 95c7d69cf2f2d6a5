"""The golden bits of the numeric pin: a small MCE whose costs are committed exactly.

``python tests/golden_numerics.py`` prints, as JSON, the costs (``float.hex``, every bit) of
a 200-trial MCE of C3 and of C4 on the MobileSim-like plant (seed 1, the paper's sinusoid
and start pose) — C3 because its trials near the limit cycle amplify a last-bit difference
of ``sin``/``cos``, C4 because its saturation ``tanh`` differs between numpy's baseline and
AVX2 loops.  ``tests/data/golden_numerics.json`` holds the output made at the numeric pin
(``python -m wmrcore.numerics exec -- python tests/golden_numerics.py --write``);
``tests/test_numerics.py`` runs this script in subprocesses at the pin and without it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

GOLDEN = Path(__file__).resolve().parent / "data" / "golden_numerics.json"
CONTROLLERS = ("C3", "C4")
N_TRIALS = 200
SEED = 1


def compute() -> dict:
    """The costs of the golden MCE and the numeric environment they were computed in."""
    from wmrcore import mce, numerics

    res = mce.run(list(CONTROLLERS), n_trials=N_TRIALS, seed=SEED, progress=False)
    costs = {c: [float(v).hex() for v in res.costs[c]] for c in CONTROLLERS}
    return {"controllers": list(CONTROLLERS), "n_trials": N_TRIALS, "seed": SEED,
            "plant": "mobilesim", "costs": costs, "numerics": numerics.state()}


if __name__ == "__main__":
    data = compute()
    text = json.dumps(data, indent=1, sort_keys=True) + "\n"
    if sys.argv[1:] == ["--write"]:
        if not data["numerics"]["pinned"]:
            raise SystemExit("refusing to write golden bits outside the numeric pin")
        GOLDEN.parent.mkdir(parents=True, exist_ok=True)
        GOLDEN.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)

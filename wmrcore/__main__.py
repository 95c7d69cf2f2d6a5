"""``python -m wmrcore``: see :mod:`wmrcore.cli`.

The command runs at the numeric pin (:func:`wmrcore.numerics.ensure` re-executes it under
the pin when it was started without; ``WMR_NATIVE_SIMD=1`` keeps the CPU's own loops).
"""

from __future__ import annotations

from . import numerics
from .cli import main

if __name__ == "__main__":
    numerics.ensure()
    raise SystemExit(main())

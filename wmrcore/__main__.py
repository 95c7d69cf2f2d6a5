"""``python -m wmrcore``: see :mod:`wmrcore.cli`.

A command that computes runs at the numeric pin: :func:`wmrcore.cli.main` re-executes the
process under it after checking the command line (``--native-simd`` or
``WMR_NATIVE_SIMD=1`` keeps the CPU's own loops).
"""

from __future__ import annotations

from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())

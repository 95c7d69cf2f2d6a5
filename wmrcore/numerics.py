"""The numeric environment of every number that goes into ``data/results`` (bottom layer).

**Why a pin.** numpy chooses its SIMD loops when it is imported, from the CPU's features
(its *CPU dispatch*), and OpenBLAS chooses its matrix kernel the same way
(:mod:`wmrcore.machine` records both).  The AVX-512 loops of ``sin``, ``cos``, ``tanh`` and
``exp`` differ from the AVX2 loops in the last bit, and an MCE trial near a limit cycle
(:mod:`wmrcore.mce.chaos`) amplifies that to a percent-level cost difference: on an AVX-512
machine, 435 of 1,000 C3 trials of the paper's MCE came out bit-identical with an AVX2
machine's under numpy's native dispatch, 1,000 of 1,000 with the AVX2 loops.  numpy's
*baseline* loops (every optional target off) are no common ground either: C4's saturation
``tanh`` then differs from the AVX2 loops in the last bit (156 of 1,000 C4 trials), and
through a chaotic trial the tutorial's printed C4 curvature cost moved from 19.8717 to
19.7426.

**The pin.** So every process that computes a result runs with

* numpy's dispatch pinned at :data:`LEVEL` (``X86_V3``: AVX2, FMA3 — the x86-64-v3 level):
  every optional target above it is turned off with ``NPY_DISABLE_CPU_FEATURES``
  (:func:`disabled_targets`, read from the installed numpy's own list);
* OpenBLAS's kernel pinned to :data:`BLAS_KERNEL` (``Haswell``, its AVX2 kernel) with
  ``OPENBLAS_CORETYPE``: ``numpy.polyfit``'s least squares and scipy's optimisers moved by a
  few units of 1e-15 between OpenBLAS's ``SkylakeX`` and ``Haswell`` kernels.

Any x86-64 CPU with AVX2 or better then runs the same loops and gives the same bits
(:func:`pinned_in` reads that off a provenance record).  A CPU without AVX2, or another
architecture (aarch64), cannot be pinned to these loops: :func:`environ` leaves its
environment alone and ``reproduce --check`` falls back to its tolerances there.

**Where it is set.** The variables act only before numpy is imported, and ``import
wmrcore`` imports numpy, so a process cannot pin itself: the subprocesses that compute —
the papermill kernels, nbval, the check's scratch run — receive :func:`environ`; ``make``
runs its commands through ``python -m wmrcore.numerics exec`` (:func:`main`); and a
command that writes results re-executes itself under the pin (:func:`ensure`).  What is
recorded (:func:`state`, in every provenance record) is what numpy and OpenBLAS report in
effect, not the variables.

**Opting out.** ``WMR_NATIVE_SIMD=1`` (:data:`OPT_OUT`; the CLI's ``--native-simd``) keeps
the CPU's own loops — faster on an AVX-512 machine; the provenance then says
``"pinned": false`` and ``reproduce --check`` explains that the differences it finds are
those of the loops.
"""

from __future__ import annotations

import functools
import importlib
import os
import sys
from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["LEVEL", "BLAS_KERNEL", "OPT_OUT", "VARIABLES", "disabled_targets", "available",
           "opted_out", "environ", "state", "pinned_in", "summary", "ensure", "main"]

#: numpy's dispatch level every result is computed at (x86-64-v3: AVX2, FMA3).
LEVEL = "X86_V3"
#: OpenBLAS's kernel every result is computed with (its AVX2 kernel).
BLAS_KERNEL = "Haswell"
#: Set to ``1`` to keep the CPU's native loops (faster; results may differ in last bits).
OPT_OUT = "WMR_NATIVE_SIMD"
#: The environment variables the pin sets.
VARIABLES = ("NPY_DISABLE_CPU_FEATURES", "OPENBLAS_CORETYPE")
#: Set in a process re-executed by :func:`ensure` (guards against a loop).
_REEXEC = "WMR_NUMERICS_REEXEC"


def _umath() -> Any:
    try:
        return importlib.import_module("numpy._core._multiarray_umath")
    except ImportError:  # numpy < 2
        return importlib.import_module("numpy.core._multiarray_umath")


def disabled_targets() -> list[str] | None:
    """numpy's optional dispatch targets above :data:`LEVEL` (the value of
    ``NPY_DISABLE_CPU_FEATURES`` under the pin); None when the installed numpy has no
    ``X86_V3`` target (numpy < 2.4 names single features, not levels)."""
    dispatch = list(getattr(_umath(), "__cpu_dispatch__", []))
    if LEVEL not in dispatch:
        return None
    return [t for t in dispatch if t != LEVEL]


def _cpu_has_level() -> bool:
    # __cpu_features__ reflects NPY_DISABLE_CPU_FEATURES; LEVEL itself is never disabled
    return bool(dict(getattr(_umath(), "__cpu_features__", {})).get(LEVEL))


def available() -> bool:
    """True when this machine can run at the pin (numpy with levels, a CPU with AVX2)."""
    return disabled_targets() is not None and _cpu_has_level()


def opted_out(env: Mapping[str, str] | None = None) -> bool:
    """True when :data:`OPT_OUT` is set to a true value in ``env`` (default the process's)."""
    value = (os.environ if env is None else env).get(OPT_OUT, "")
    return value.strip().lower() not in ("", "0", "false", "no")


def environ(base: Mapping[str, str] | None = None) -> dict[str, str]:
    """A copy of ``base`` (default ``os.environ``) with the pin's variables set.

    Unchanged when the user opted out (:func:`opted_out`) or the machine cannot run at the
    pin (:func:`available`): then the subprocess uses the CPU's native loops, which its
    provenance records.
    """
    env = dict(os.environ if base is None else base)
    if opted_out(env):
        for name in VARIABLES:
            env.pop(name, None)
        return env
    targets = disabled_targets()
    if targets is None or not _cpu_has_level():
        return env
    env["NPY_DISABLE_CPU_FEATURES"] = " ".join(targets)
    env["OPENBLAS_CORETYPE"] = BLAS_KERNEL
    return env


def _blas_kernels() -> list[str]:
    from .machine import blas

    return sorted({str(b.get("architecture")) for b in blas()
                   if "openblas" in str(b.get("internal_api"))})


def pinned_in(machine: Mapping[str, Any] | None) -> bool:
    """True when a machine record (:func:`wmrcore.machine.describe`, as stored in a
    provenance record) shows, on x86-64, numpy at exactly :data:`LEVEL` and OpenBLAS
    reporting :data:`BLAS_KERNEL` for every library it loaded — the loops of the pin,
    whether a variable put them there or the CPU offers nothing above them (an AVX2
    machine's native dispatch).  A record that does not name OpenBLAS's kernel is not
    pinned: what it ran is unknown."""
    if not machine or machine.get("arch") not in ("x86_64", "AMD64"):
        return False
    simd = machine.get("numpy_simd") or {}
    kernels = {b.get("architecture") for b in machine.get("blas") or []
               if "openblas" in str(b.get("internal_api"))}
    return list(simd.get("dispatched", [])) == [LEVEL] and kernels == {BLAS_KERNEL}


@functools.lru_cache(maxsize=1)
def state() -> dict[str, Any]:
    """The numeric environment in effect in this process (every provenance record).

    Returns
    -------
    dict
        ``pinned`` (:func:`pinned_in` of this machine), ``level`` and ``blas_kernel`` (the
        pin's), ``simd_in_use`` (numpy's dispatched targets now), ``blas_in_use``
        (OpenBLAS's kernels now), ``opted_out`` (:data:`OPT_OUT` set).
    """
    from .machine import describe

    record = describe()
    return {"pinned": pinned_in(record), "level": LEVEL, "blas_kernel": BLAS_KERNEL,
            "simd_in_use": list(record["numpy_simd"]["dispatched"]),
            "blas_in_use": _blas_kernels(), "opted_out": opted_out()}


def summary(machine: Mapping[str, Any] | None) -> str:
    """One phrase for a machine record: CPU, architecture, numpy loops, OpenBLAS kernel and
    whether that is the pin (``"AMD EPYC (x86_64): numpy X86_V3 loops, OpenBLAS Haswell —
    pinned"``)."""
    if not machine:
        return "an unrecorded machine"
    simd = (machine.get("numpy_simd") or {}).get("dispatched") or ["baseline"]
    kernels = sorted({str(b.get("architecture") or "(kernel not reported)")
                      for b in machine.get("blas") or []
                      if "openblas" in str(b.get("internal_api"))}) or ["?"]
    word = "pinned" if pinned_in(machine) else "not pinned"
    return (f"{machine.get('cpu', '?')} ({machine.get('arch', '?')}): numpy "
            f"{'+'.join(simd)} loops, OpenBLAS {'/'.join(kernels)} — {word}")


def ensure(argv: Sequence[str] | None = None) -> None:
    """Re-execute this process under the pin unless it already runs at it.

    Nothing happens when the process is pinned, the user opted out, or the machine cannot
    run at the pin (:func:`available`).  Otherwise the process is replaced
    (:func:`os.execve`) by the same command line (``argv``, default
    :data:`sys.orig_argv`) with :func:`environ`.

    Raises
    ------
    RuntimeError
        If a re-executed process still is not pinned (the variables had no effect).
    """
    if state()["pinned"] or opted_out() or not available():
        return
    if os.environ.get(_REEXEC):
        raise RuntimeError("the numeric pin had no effect: numpy or OpenBLAS ignored "
                           f"{', '.join(VARIABLES)} (set {OPT_OUT}=1 to run unpinned)")
    args = list(sys.orig_argv if argv is None else argv)
    env = environ()
    env[_REEXEC] = "1"
    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(sys.executable, [sys.executable, *args[1:]], env)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m wmrcore.numerics exec -- CMD ...``: run CMD under the pin (how ``make``
    runs its commands); ``python -m wmrcore.numerics`` prints the state and the variables."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args[:1] == ["exec"]:
        cmd = args[1:]
        if cmd[:1] == ["--"]:
            cmd = cmd[1:]
        if not cmd:
            print("usage: python -m wmrcore.numerics exec -- CMD [ARGS...]", file=sys.stderr)
            return 2
        sys.stdout.flush()
        os.execvpe(cmd[0], cmd, environ())
    if args:
        print("usage: python -m wmrcore.numerics [exec -- CMD [ARGS...]]", file=sys.stderr)
        return 2
    env = environ()
    print(f"this process: {summary(__import__('wmrcore.machine').machine.describe())}")
    for name in VARIABLES:
        print(f"{name}={env.get(name, '')}")
    print(f"available: {available()}; opted out ({OPT_OUT}): {opted_out()}")
    return 0


if __name__ == "__main__":  # pragma: no cover - exercised through make
    raise SystemExit(main())

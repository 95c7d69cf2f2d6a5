"""The errors the command line reports as one line (bottom layer: imports nothing).

Every command of :mod:`wmrcore.cli` ends in one of three ways:

* success — exit status 0;
* :class:`UsageError` (and the library's ``ValueError``) — a bad command line, option
  combination, parameter file or value, found **before** anything is computed or written:
  exit status 2 and one line ``error: ...`` on stderr naming what is wrong and what is
  accepted;
* a run that started and failed (a notebook of a rerun, the book build) — exit status
  1 and one line ``error: ...`` on stderr that names the log file holding the traceback
  (:mod:`wmrcore.pipeline.failures`).

They live here, not in :mod:`wmrcore.pipeline`, so that ``simulate`` and ``mce`` run in
a light install (``pip install wmrcore``, without the book's toolchain);
:mod:`wmrcore.pipeline` re-exports :class:`UsageError`.
"""

from __future__ import annotations

__all__ = ["UsageError", "EXIT_FAILED", "EXIT_BAD_INPUT", "one_line", "missing_extra"]

#: Exit status of a run that started and failed.
EXIT_FAILED = 1
#: Exit status of bad input (nothing computed, nothing written).
EXIT_BAD_INPUT = 2


class UsageError(Exception):
    """A bad command line or parameter file (exit status 2, one line)."""


def one_line(message: object) -> str:
    """``message`` as one line: every run of whitespace (newlines included) becomes one
    space.

    Parameters
    ----------
    message : object
        Anything with a ``str()``.

    Returns
    -------
    str
    """
    return " ".join(str(message).split())


def missing_extra(module: str, extra: str, what: str) -> ImportError:
    """The ``ImportError`` of an optional dependency: one line naming the extra.

    Parameters
    ----------
    module : str
        The module that could not be imported (``"mujoco"``).
    extra : str
        The extra of ``pyproject.toml`` that installs it (``"physics"``).
    what : str
        What needs it (``"plant='mujoco'"``).

    Returns
    -------
    ImportError
        ``"<what> needs the <module> package: pip install 'wmrcore[<extra>]' (make setup
        installs the whole pinned toolchain)"``; raise it ``from`` the original error.
    """
    return ImportError(f"{what} needs the {module} package: pip install 'wmrcore[{extra}]' "
                       "(make setup installs the whole pinned toolchain)")

"""A failed notebook reported in one line, its traceback kept in a named log file.

:class:`FailureLog` wraps the executor of the pipeline (:data:`~.tasks.Executor`).  When
a notebook fails it reads the error from the executed copy papermill saved (the cell's
exception name, message and traceback; ANSI colours removed), appends it with the tail of
papermill's output to the log file, and hands the task a two-line note instead of the
raw output (which starts wherever the last 3000 characters begin).  :meth:`FailureLog.line`
is the one line the command prints on stderr.
"""

from __future__ import annotations

import json
import re
import threading
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import one_line
from .tasks import Executor, Run, RunOutcome

__all__ = ["FailureLog", "notebook_error"]

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def notebook_error(path: Path) -> tuple[str, str] | None:
    """``(one-line reason, traceback)`` of the first error output in an executed notebook,
    or None (no such file, no error output, not a notebook)."""
    try:
        nb = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    for cell in nb.get("cells", []):
        for o in cell.get("outputs", []) or []:
            if o.get("output_type") == "error":
                reason = f"{o.get('ename', 'Error')}: {one_line(o.get('evalue', ''))}"
                trace = _ANSI.sub("", "\n".join(o.get("traceback", [])))
                return reason, trace
    return None


class FailureLog:
    """The log of one pipeline invocation's failures (written only when one fails).

    Parameters
    ----------
    path : pathlib.Path
        The log file; a stale one from an earlier invocation is removed now.

    Attributes
    ----------
    reasons : dict
        ``{notebook: one-line reason}`` of the notebooks that failed.
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.reasons: dict[str, str] = {}
        self._lock = threading.Lock()
        self.path.unlink(missing_ok=True)

    def _append(self, text: str) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("a", encoding="utf-8") as fh:
            fh.write(text)

    def wrap(self, executor: Executor) -> Executor:
        """``executor`` with its failures logged (successes pass unchanged)."""

        def run(name: str, run: Run, params: Mapping[str, Any]) -> tuple[bool, float, str]:
            ok, dt, tail = executor(name, run, params)
            if ok:
                return ok, dt, tail
            found = notebook_error(run.executed(name))
            reason, trace = found if found else ("failed before a cell raised (papermill's "
                                                 "output in the log)", "")
            with self._lock:
                self.reasons[name] = reason
                self._append(f"==== notebook {name} failed after {dt:.1f} s: {reason}\n\n"
                             f"{trace}\n\n---- papermill's output (its last part)\n"
                             f"{tail}\n\n")
            return ok, dt, f"    {reason}\n    traceback: {self.path}"

        return run

    def line(self, outcome: RunOutcome, removed: Path | None = None) -> str:
        """The one line of a failed invocation: which notebook failed and why, where the
        traceback is, what was not run, and whether the run folder was removed."""
        parts = [f"notebook {n} failed: {self.reasons.get(n, 'see the output above')}"
                 for n in outcome.failed]
        if not parts:
            parts = ["the pipeline failed (see the output above)"]
        text = "; ".join(parts)
        if self.reasons:
            text += f"; traceback in {self.path}"
        if outcome.skipped:
            text += f"; not run (upstream failed): {', '.join(outcome.skipped)}"
        if removed is not None:
            text += f"; {removed} held no result and was removed"
        return text

"""A pytest plugin beside nbval: the outputs nbval received, saved as the executed notebook.

``pytest --nbval-lax -p wmrcore.pipeline.nbval_record --nbval-record=OUT.ipynb NB.ipynb``
(:func:`wmrcore.pipeline.execute.nbval_executor`) writes, when the session ends,

* ``OUT.ipynb`` — ``NB.ipynb`` with every code cell's outputs replaced by those the
  kernel produced in this run (cells nbval did not reach keep no output; the timing
  metadata an earlier papermill run left is dropped; the value of a cell ending with
  ``;`` is dropped, as IPython would, :func:`_quiet`);
* ``OUT.cells.json`` — ``{"errors": [...], "mismatches": [...]}``: the code cells (counted
  from 0, nbval's numbering) that raised, and those whose checked outputs differ from the
  committed ones.

nbval itself is unchanged: it executes and compares; this plugin only records.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:        # pytest is the test suite's (the extra [dev]), not the book's
    import pytest

_CELLS: dict[int, dict[str, Any]] = {}


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--nbval-record", default=None, metavar="OUT.ipynb",
                     help="write the executed notebook here (wmrcore.pipeline.nbval_record)")


def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo) -> None:
    """Record the outputs of a notebook cell nbval ran and whether it raised, or its
    checked outputs differed (the report itself is left to pytest)."""
    if call.when != "call" or not hasattr(item, "cell_num"):
        return
    status = "passed"
    exc = call.excinfo.value if call.excinfo is not None else None
    if exc is not None and type(exc).__name__ != "Skipped":
        status = "mismatch" if str(exc).startswith("Cell outputs differ") else "error"
    _CELLS[item.cell_num] = {"outputs": list(getattr(item, "test_outputs", None) or []),
                             "status": status}


def _quiet(source: str) -> bool:
    """True when IPython would not display the cell's value (its last expression ends
    with ``;``).  nbval executes with ``store_history=False``, so the kernel cannot tell
    (IPython reads the cell back from its history) and sends the value anyway; a
    notebook run elsewhere (papermill, Jupyter) shows none, so the record drops it."""
    from IPython.core.displayhook import DisplayHook
    from IPython.core.inputtransformer2 import TransformerManager

    try:
        code = TransformerManager().transform_cell(source)
        return DisplayHook.semicolon_at_end_of_expression(code)
    except (SyntaxError, ValueError, IndexError):
        return False


def pytest_sessionfinish(session: pytest.Session) -> None:
    target = session.config.getoption("--nbval-record")
    if not target:
        return
    import nbformat

    files = [a for a in session.config.args if a.endswith(".ipynb")]
    if len(files) != 1:
        return
    nb = nbformat.read(files[0], as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    count = 0
    nb.metadata.pop("papermill", None)         # a record of an earlier run, not of this one
    for k, cell in enumerate(code):
        for key in ("execution", "papermill"):
            cell.metadata.pop(key, None)
        got = _CELLS.get(k)
        if got is None:
            cell.outputs, cell.execution_count = [], None
            continue
        count += 1
        outputs = got["outputs"]
        if _quiet(cell.source):
            outputs = [o for o in outputs if o.get("output_type") != "execute_result"]
        cell.outputs = [nbformat.from_dict(dict(o)) for o in outputs]
        cell.execution_count = count
    out = Path(target)
    nbformat.write(nb, str(out))
    cells = {"errors": sorted(k for k, v in _CELLS.items() if v["status"] == "error"),
             "mismatches": sorted(k for k, v in _CELLS.items() if v["status"] == "mismatch")}
    out.with_suffix(".cells.json").write_text(json.dumps(cells), encoding="utf-8")

"""The nbval recorder: one nbval run yields nbval's verdict and the executed notebook.

A tiny notebook runs under ``pytest --nbval-lax -p wmrcore.pipeline.nbval_record``: a
checked cell whose committed output is right, one whose committed output is wrong, a
cell that raises and a cell after it.  The recorded notebook holds the outputs the kernel
produced (the wrong committed output replaced; no value of a cell ending with ``;``, as
IPython shows none), and the cell report names the mismatch and the error.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import nbformat


def _cell(src: str, out: str | None = None):
    cell = nbformat.v4.new_code_cell(src)
    if out is not None:
        cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=out)]
        cell.execution_count = 1
    return cell


def test_nbval_run_records_outputs_and_names_mismatch_and_error(tmp_path: Path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("# t"),
                _cell("# NBVAL_CHECK_OUTPUT\nprint(1 + 1)", "2\n"),
                _cell("# NBVAL_CHECK_OUTPUT\nprint(2 + 2)", "5\n"),
                _cell("raise ValueError('boom')"),
                _cell("print('after')"),
                _cell("x = 3\nx;"),            # IPython shows no value after ';'
                _cell("x  # shown")]
    src = tmp_path / "t.ipynb"
    nbformat.write(nb, str(src))
    out = tmp_path / "out.ipynb"
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "--nbval-lax", "--nbval-current-env", "-q",
         "-p", "no:cacheprovider", "-p", "wmrcore.pipeline.nbval_record",
         f"--nbval-record={out}", "--rootdir", str(tmp_path), "-c", "/dev/null", str(src)],
        cwd=tmp_path, capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 1, proc.stdout + proc.stderr       # nbval failed ...
    cells = json.loads(out.with_suffix(".cells.json").read_text())
    assert cells == {"errors": [2], "mismatches": [1]}           # ... and says where
    got = nbformat.read(str(out), as_version=4)
    code = [c for c in got.cells if c.cell_type == "code"]
    assert [c.outputs[0]["text"] for c in (code[0], code[1], code[3])] == [
        "2\n", "4\n", "after\n"]
    assert code[2].outputs[0]["output_type"] == "error"
    assert code[2].outputs[0]["ename"] == "ValueError"
    assert [c.execution_count for c in code] == [1, 2, 3, 4, 5, 6]
    assert code[4].outputs == []
    assert code[5].outputs[0]["data"]["text/plain"] == "3"

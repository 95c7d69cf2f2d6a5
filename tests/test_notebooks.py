"""nbval: every notebook runs top to bottom and reproduces its committed numbers.

Each notebook executes **once** per test session, under nbval, in the session's scratch
copy of the repository (``scratch_check`` in ``tests/conftest.py``: ``python -m wmrcore
reproduce --check --book --nbval``).  The pipeline's nbval executor
(:func:`wmrcore.pipeline.execute.nbval_executor`) runs, for each notebook in the
registry's order::

    pytest --nbval-lax --nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg \
           -p wmrcore.pipeline.nbval_record notebooks/NAME.ipynb

``--nbval-lax`` runs every cell (an error fails) and compares the outputs of the cells
marked ``# NBVAL_CHECK_OUTPUT``; the recorder plugin saves the outputs it received as the
executed copy, from which the check compares ``data/results`` and the book is built, so
no notebook executes a second time.  nbval's verdict on each notebook is
``<scratch>/.cache/nbval/NAME.json``; the test below reads it.

**Where the reference values live:** in the committed outputs of those
``# NBVAL_CHECK_OUTPUT`` cells in ``notebooks/*.ipynb`` (produced by a default run,
``python -m wmrcore reproduce --only NAME --in-place``).  A silent change of a
reproduced number therefore fails this test; after an intended change, re-execute the
notebook in place and commit it.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb"))


def test_there_are_notebooks():
    assert NOTEBOOKS, "no notebook in notebooks/"


@pytest.mark.slow
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_nbval(name: str, scratch_check):
    if scratch_check.status is None:
        pytest.skip("WMR_TEST_SKIP_BUILD: no scratch build, so no nbval run")
    report = scratch_check.root / ".cache" / "nbval" / f"{name}.json"
    assert report.is_file(), (
        f"nbval did not run notebooks/{name}.ipynb in the scratch build (not in the "
        f"registry, or a notebook upstream failed):\n{scratch_check.log[-4000:]}")
    verdict = json.loads(report.read_text(encoding="utf-8"))
    assert verdict["passed"] and not verdict["errors"] and not verdict["mismatches"], (
        f"nbval failed for notebooks/{name}.ipynb (code cells that raised: "
        f"{verdict['errors']}, whose checked outputs differ: {verdict['mismatches']}):\n"
        f"{verdict['log']}")


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_conventions(name: str):
    """A parameters cell with output_dir, and a checked summary cell with outputs."""
    nb = json.loads((ROOT / "notebooks" / f"{name}.ipynb").read_text(encoding="utf-8"))
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    params = [c for c in code if "parameters" in c.get("metadata", {}).get("tags", [])]
    assert params, f"{name}: no cell tagged 'parameters'"
    assert "output_dir" in "".join(params[0]["source"]), f"{name}: no output_dir parameter"
    checked = [c for c in code if "".join(c["source"]).lstrip().startswith("# NBVAL_CHECK_OUTPUT")]
    assert checked, f"{name}: no '# NBVAL_CHECK_OUTPUT' summary cell"
    assert all(c.get("outputs") for c in checked), (
        f"{name}: a checked cell has no committed output (execute the notebook in place)")
    first = nb["cells"][0]
    assert first["cell_type"] == "markdown" and "".join(first["source"]).startswith("# "), (
        f"{name}: the first cell must be a Markdown title (the book's appendix needs one)")

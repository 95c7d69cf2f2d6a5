"""nbval: every notebook runs top to bottom and reproduces its committed numbers.

Each notebook in ``notebooks/`` is run by nbval in a subprocess::

    pytest --nbval-lax --nbval-sanitize-with tests/nbval_sanitize.cfg --nbval-current-env \\
           -p no:cacheprovider notebooks/NAME.ipynb

with ``WMR_OUTPUT_DIR`` set to a temporary folder, so the run never writes the reference
results (``book/figures``, ``data/results``, ``book/generated``).  ``--nbval-lax`` runs
every cell (an error fails) and compares the outputs of the cells marked
``# NBVAL_CHECK_OUTPUT``.

**Where the reference values live:** in the committed outputs of those
``# NBVAL_CHECK_OUTPUT`` cells in ``notebooks/*.ipynb`` (produced by a default run,
``python -m wmrcore reproduce --only NAME --in-place``).  A silent change of a
reproduced number therefore fails this test; after an intended change, re-execute the
notebook in place and commit it.

The notebooks run two at a time (the machine has two cores; pytest-xdist is not used).
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from wmrcore import numerics

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted(p.stem for p in (ROOT / "notebooks").glob("*.ipynb"))
JOBS = 2


def _nbval(name: str, tmp: Path) -> tuple[int, str]:
    out = tmp / name
    out.mkdir(parents=True, exist_ok=True)
    env = numerics.environ()        # the kernels compute at the numeric pin
    env["WMR_OUTPUT_DIR"] = str(out)
    env["MPLBACKEND"] = "Agg"
    env["WMR_NO_PROGRESS"] = "1"
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    cmd = [sys.executable, "-m", "pytest", "--nbval-lax", "--nbval-sanitize-with",
           str(ROOT / "tests" / "nbval_sanitize.cfg"), "--nbval-current-env",
           "-p", "no:cacheprovider", "-q", str(ROOT / "notebooks" / f"{name}.ipynb")]
    try:
        proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True,
                              timeout=900, check=False)
    except subprocess.TimeoutExpired:
        return 1, f"nbval of {name} timed out after 900 s"
    return proc.returncode, (proc.stdout + proc.stderr)[-6000:]


@pytest.fixture(scope="module")
def nbval_results(request, tmp_path_factory) -> dict[str, tuple[int, str]]:
    """Run nbval on the selected notebooks, two at a time."""
    wanted = []
    for item in request.session.items:
        cs = getattr(item, "callspec", None)
        if cs is not None and item.module is request.module and "name" in cs.params:
            wanted.append(cs.params["name"])
    tmp = tmp_path_factory.mktemp("nbval")
    with cf.ThreadPoolExecutor(max_workers=JOBS) as pool:
        futs = {n: pool.submit(_nbval, n, tmp) for n in dict.fromkeys(wanted)}
        return {n: f.result() for n, f in futs.items()}


def test_there_are_notebooks():
    assert NOTEBOOKS, "no notebook in notebooks/"


@pytest.mark.slow
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_nbval(name: str, nbval_results):
    rc, log = nbval_results[name]
    assert rc == 0, f"nbval failed for notebooks/{name}.ipynb:\n{log}"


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

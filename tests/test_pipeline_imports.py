"""A notebook's task depends on the modules it imports (transitively) and the package data
files they read — not on the whole package (:mod:`wmrcore.pipeline.imports`).

The graph is checked on a tiny package written here; the re-execution rule on a scratch
copy of the real package and notebooks: after a first run, editing a leaf module makes
doit report exactly the notebooks that import it as not up to date.  The notebooks are
never executed by a kernel: a fake executor writes each one's declared outputs.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from wmrcore import paths
from wmrcore.pipeline import imports, tasks
from wmrcore.pipeline.registry import default_registry


def _nb(*sources: str) -> dict:
    return {"cells": [{"cell_type": "code", "source": s, "metadata": {}, "outputs": [],
                       "execution_count": None} for s in sources],
            "metadata": {}, "nbformat": 4, "nbformat_minor": 5}


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    pkg = tmp_path / "wmrcore"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "data").mkdir()
    files = {
        "__init__.py": "",
        "a.py": "def f():\n    from . import b   # a function-level import\n    return b\n",
        "b.py": "from .sub import leaf\n",
        "c.py": "REGISTRY = {'d': 'wmrcore.d'}   # imported by name\n",
        "d.py": "DATA_FILE = 'data/x.json'\n",
        "e.py": "import wmrcore.a\n",
        "sub/__init__.py": "",
        "sub/leaf.py": "X = 1\n",
    }
    for name, text in files.items():
        (pkg / name).write_text(text)
    (pkg / "data" / "x.json").write_text("{}")
    (pkg / "data" / "y.json").write_text("{}")
    return tmp_path


def test_the_graph_sees_function_level_imports_names_and_parents(tiny):
    g = imports.graph(tiny)
    assert g["wmrcore.a"] == {"wmrcore", "wmrcore.b"}
    assert g["wmrcore.b"] == {"wmrcore", "wmrcore.sub", "wmrcore.sub.leaf"}
    assert g["wmrcore.c"] == {"wmrcore", "wmrcore.d"}
    assert imports.closure(["wmrcore.e"], tiny) == {
        "wmrcore", "wmrcore.e", "wmrcore.a", "wmrcore.b", "wmrcore.sub", "wmrcore.sub.leaf"}


def test_a_notebook_depends_on_what_it_reaches_and_the_data_read_there(tiny):
    nb = tiny / "n.ipynb"
    nb.write_text(json.dumps(_nb("%matplotlib inline\nimport numpy as np",
                                 "from wmrcore.sub import leaf")))
    deps = imports.notebook_dependencies(nb, tiny)
    pkg = tiny / "wmrcore"
    assert deps == sorted([pkg / "__init__.py", pkg / "sub" / "__init__.py",
                           pkg / "sub" / "leaf.py"])
    nb.write_text(json.dumps(_nb("from wmrcore import c")))
    deps = imports.notebook_dependencies(nb, tiny)
    assert pkg / "d.py" in deps and pkg / "data" / "x.json" in deps
    assert pkg / "data" / "y.json" not in deps and pkg / "a.py" not in deps
    nb.write_text(json.dumps(_nb("from wmrcore import (")))
    with pytest.raises(ValueError, match="code cell 0 is not valid Python"):
        imports.notebook_dependencies(nb, tiny)


def test_every_package_data_file_has_a_reader():
    mods = imports.module_files()
    read = set(imports.data_files(mods))
    data = {p for p in (paths.REPO_ROOT / "wmrcore" / "data").glob("*") if p.is_file()}
    assert data and data == read, sorted(p.name for p in data - read)


class _Fake:
    """Writes each notebook's declared outputs (their content fixed by the name)."""

    def __init__(self, registry) -> None:
        self.registry, self.calls = registry, []

    def __call__(self, name, run, params):
        self.calls.append(name)
        spec = self.registry[name]
        for folder, names in ((run.data, spec.writes), (run.figures, spec.figures),
                              (run.snippets, spec.snippets)):
            for w in names:
                (folder / w).parent.mkdir(parents=True, exist_ok=True)
                (folder / w).write_text(f"{name}:{w}\n")
        run.executed(name).parent.mkdir(parents=True, exist_ok=True)
        run.executed(name).write_text("{}")
        return True, 0.0, ""


def _not_up_to_date(reg, run, fake) -> list[str]:
    fake.calls.clear()
    outcome = tasks.run_pipeline(reg, reg.present(run.notebooks_dir), run, jobs=1,
                                 executor=fake, out=lambda s: None)
    assert outcome.ok, outcome
    return sorted(outcome.executed)


def test_editing_a_module_reexecutes_exactly_the_notebooks_that_import_it(tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(paths.REPO_ROOT / "wmrcore", copy / "wmrcore",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(paths.NOTEBOOKS, copy / "notebooks")
    shutil.copy2(paths.REPO_ROOT / "environment.txt", copy / "environment.txt")
    reg = default_registry()
    run = tasks.Run(output_dir=tmp_path / "run", notebooks_dir=copy / "notebooks",
                    package_root=copy)
    fake = _Fake(reg)
    assert _not_up_to_date(reg, run, fake) == sorted(reg.present(run.notebooks_dir))
    assert _not_up_to_date(reg, run, fake) == []
    # a leaf module, imported by one notebook only (and by nothing in the package)
    with (copy / "wmrcore" / "maps" / "c4.py").open("a") as f:
        f.write("\n# an edit\n")
    assert _not_up_to_date(reg, run, fake) == ["map_c4"]
    # the checked transcription of Table 2, imported by one notebook
    with (copy / "wmrcore" / "table2.py").open("a") as f:
        f.write("\n# an edit\n")
    assert _not_up_to_date(reg, run, fake) == ["tab2_controllers"]
    # the plots of the maps: their three notebooks
    with (copy / "wmrcore" / "plotting" / "maps.py").open("a") as f:
        f.write("\n# an edit\n")
    assert _not_up_to_date(reg, run, fake) == ["map_c4", "map_limit_cycle", "map_mce_grid"]
    # a package data file: every notebook whose modules read it
    with (copy / "wmrcore" / "data" / "pioneer.json").open("a") as f:
        f.write("\n")
    readers = [n for n in reg.present(run.notebooks_dir) if copy / "wmrcore" / "data" /
               "pioneer.json" in imports.notebook_dependencies(
                   copy / "notebooks" / f"{n}.ipynb", copy)]
    assert readers and _not_up_to_date(reg, run, fake) == sorted(readers)
    # environment.txt: all of them
    with (copy / "environment.txt").open("a") as f:
        f.write("\n")
    assert _not_up_to_date(reg, run, fake) == sorted(reg.present(run.notebooks_dir))

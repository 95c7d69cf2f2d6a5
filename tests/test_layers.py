"""The package's layers, held by a test: no module imports a layer above its own.

    core  →  studies  →  verdicts  →  book (and the entry points)

Every top-level module or package of ``wmrcore`` belongs to one layer (:data:`LAYERS`);
a module may import its own layer and those below, never one above.  The imports are read
with :mod:`ast` (:func:`wmrcore.pipeline.imports.graph`'s rules): module level and inside
functions, relative imports resolved, modules named by string (the plants' registry).
The exceptions are the edges of :data:`EXEMPT`, each with its reason; an exemption no
longer used fails too, so the list only shrinks.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from wmrcore.pipeline import imports

CORE, STUDIES, VERDICTS, BOOK = 0, 1, 2, 3
NAMES = {CORE: "core", STUDIES: "studies", VERDICTS: "verdicts", BOOK: "book"}

#: Top-level module or package → layer.
LAYERS: dict[str, int] = {
    **dict.fromkeys(("wmrcore", "angles", "kinematics", "controllers", "plants", "simulate",
                     "cost", "results", "references", "metrics", "seeds", "validation",
                     "errors", "paths", "store", "numerics", "machine", "progress", "paper",
                     "usercode", "reporting"), CORE),
    **dict.fromkeys(("mce", "experiments", "maps", "studies", "convergence", "analysis",
                     "table2"), STUDIES),
    **dict.fromkeys(("claims", "outcome", "paired"), VERDICTS),
    **dict.fromkeys(("plotting", "front_page", "pipeline", "cli", "commands", "__main__"),
                    BOOK),
}

_PROSE = ("a chapter-prose builder still inside a science package; it moves to the book "
          "layer (issue 33's open item)")
_ENGINE = ("a study judged with the verdict engine's rule (the interval rule of "
           "outcome/paired, the live criteria of claims): to go when the engine's "
           "statistics move below the studies")

#: ``(importing module, imported module or package)`` → why the upward edge stays.
EXEMPT: dict[tuple[str, str], str] = {
    ("wmrcore.results", "wmrcore.plotting"):
        "SimulationResult.plot(), the convenience method of CONVENTIONS.md",
    ("wmrcore.maps.report", "wmrcore.plotting.robot"): _PROSE,
    ("wmrcore.maps.report", "wmrcore.outcome"): _PROSE,
    ("wmrcore.maps.report", "wmrcore.claims.versions"): _PROSE,
    ("wmrcore.maps.physics_report", "wmrcore.claims.inputs"): _PROSE,
    ("wmrcore.maps.physics_report", "wmrcore.claims.versions"): _PROSE,
    ("wmrcore.studies.why_c3_report", "wmrcore.outcome"): _PROSE,
    ("wmrcore.experiments.report", "wmrcore.outcome"): _PROSE,
    ("wmrcore.experiments.report", "wmrcore.paired"): _PROSE,
    ("wmrcore.maps.mce_grid", "wmrcore.claims.versions"): _ENGINE,
    ("wmrcore.maps.mce_grid", "wmrcore.outcome"): _ENGINE,
    ("wmrcore.maps.physics", "wmrcore.claims.versions"): _ENGINE,
    ("wmrcore.mce.table1", "wmrcore.outcome"): _ENGINE,
    ("wmrcore.studies.why_c3_accrual", "wmrcore.paired"): _ENGINE,
    ("wmrcore.studies.why_c3_rule", "wmrcore.outcome"): _ENGINE,
    ("wmrcore.studies.why_c3_rule", "wmrcore.claims"): _ENGINE,
}


def layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS[parts[1] if len(parts) > 1 else parts[0]]


def _upward(root: Path = imports.paths.REPO_ROOT) -> dict[tuple[str, str], list[str]]:
    """Every upward edge of the package under ``root``: ``(importer, imported)`` → where."""
    files = imports.module_files(root)
    found: dict[tuple[str, str], list[str]] = {}
    for mod, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for line, dep in imports.import_sites(tree, mod, path.name == "__init__.py"):
            if dep in files and layer(dep) > layer(mod):
                rel = path.relative_to(root)
                found.setdefault((mod, dep), []).append(f"{rel}:{line}")
    return found


def test_every_module_has_a_layer():
    tops = {m.split(".")[1] if "." in m else m for m in imports.module_files()}
    assert sorted(tops - set(LAYERS)) == []


def test_no_module_imports_a_layer_above_its_own():
    bad = [f"{where[0]}: {a} ({NAMES[layer(a)]}) imports {b} ({NAMES[layer(b)]})"
           for (a, b), where in sorted(_upward().items()) if (a, b) not in EXEMPT]
    assert bad == []


def test_an_upward_import_inside_a_function_is_found(tmp_path: Path):
    pkg = tmp_path / "wmrcore"
    (pkg / "plotting").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "plotting" / "__init__.py").write_text("from .. import kinematics\n")
    (pkg / "kinematics.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from . import claims\n"
        "def f():\n    from .plotting import g\n    return g\n")
    (pkg / "claims.py").write_text("")
    assert _upward(tmp_path) == {("wmrcore.kinematics", "wmrcore.plotting"):
                                 ["wmrcore/kinematics.py:5"]}


def test_every_exemption_is_still_needed():
    assert sorted(set(EXEMPT) - set(_upward())) == []


def test_the_named_cycles_are_gone():
    """The issue's cycles: convergence ↔ studies; results → plotting → maps → claims →
    experiments → simulate → results (closed through the exempt plot() only by way of the
    engine edges of maps; held here at module level: no module reaches itself)."""
    g = {m: {d for d in ds if not m.startswith(d + ".")}       # parent packages dropped
         for m, ds in imports.graph().items()}
    assert "wmrcore.studies" not in imports.closure(["wmrcore.convergence"])
    seen: dict[str, int] = {}

    def visit(m: str, stack: list[str]) -> None:
        seen[m] = 1
        for d in sorted(g[m]):
            if seen.get(d) == 1:
                pytest.fail("import cycle: " + " -> ".join(stack[stack.index(d):] + [d]))
            if d not in seen:
                visit(d, stack + [d])
        seen[m] = 2

    for m in sorted(g):
        if m not in seen:
            visit(m, [m])

"""Each registry entry against its notebook: statically (the file names in its source)
and, for cheap notebooks, against the files a real run writes."""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest

from wmrcore import paths
from wmrcore.pipeline import tasks
from wmrcore.pipeline.book import CHAPTERS
from wmrcore.pipeline.registry import REGISTRY, default_registry

REG = default_registry()
ROOT = paths.REPO_ROOT


def _code(name: str) -> str:
    nb = json.loads((paths.NOTEBOOKS / f"{name}.ipynb").read_text(encoding="utf-8"))
    return "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")


def _calls(src: str):
    """(callee text, positional argument nodes) of every call in ``src``."""
    tree = ast.parse(src)
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            yield ast.unparse(node.func), node.args


def _constants(name: str, ext: tuple[str, ...]) -> set[str]:
    """String constants of the notebook's code ending in one of ``ext``."""
    return {n.value for n in ast.walk(ast.parse(_code(name)))
            if isinstance(n, ast.Constant) and isinstance(n.value, str)
            and n.value.endswith(ext) and "/" not in n.value}


def _literal(node) -> str | None:
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) \
        else None


def _pattern(node) -> re.Pattern | None:
    """An f-string argument as a regex (each ``{…}`` matches anything)."""
    if not isinstance(node, ast.JoinedStr):
        return None
    parts = [re.escape(v.value) if isinstance(v, ast.Constant) else ".+" for v in node.values]
    return re.compile("".join(parts))


def _found(name: str) -> dict[str, tuple[set[str], list[re.Pattern]]]:
    """What the notebook's source names as outputs: literals and f-string patterns."""
    kinds = {"writes": (set(), []), "figures": (set(), []), "snippets": (set(), [])}
    for func, args in _calls(_code(name)):
        short = func.rsplit(".", 1)[-1]
        kind, arg, suffix = None, None, ""
        if func.endswith("out.table") and args:
            kind, arg = "writes", args[0]
        elif func.endswith("out.snippet") and args:
            kind, arg = "snippets", args[0]
        elif func.endswith("out.figure") and args:
            kind, arg = "figures", args[0]
        elif short in ("save_figure", "show") and len(args) >= 2:
            kind, arg, suffix = "figures", args[1], ".png"
        elif short == "write_experiment_costs" and args and _literal(args[0]):
            kind, arg = "writes", ast.Constant(f"experiment_costs_{_literal(args[0])}.csv")
        if kind is None:
            continue
        if isinstance(arg, ast.Name):
            # a name (e.g. a loop over a dict of snippets): every string constant of the
            # notebook with this kind's extension counts as written
            ext = {"writes": (".json", ".csv"), "snippets": (".md",),
                   "figures": (".png", ".html")}[kind]
            kinds[kind][0].update(_constants(name, ext))
            continue
        lit = _literal(arg)
        if lit is not None:
            kinds[kind][0].add(lit if lit.endswith((".png", ".html")) or not suffix
                               else lit + suffix)
        elif (pat := _pattern(arg)) is not None:
            kinds[kind][1].append(re.compile(pat.pattern + (re.escape(suffix) if suffix
                                                            else "")))
    return kinds


#: Outputs written by a library call rather than named in the notebook's source.
LIBRARY_WRITES = {
    "fig02-05_monte_carlo": {"mce_paper.csv", "mce_best.json"},   # res.write, write_best
}
#: Written only in a fallback no pipeline run takes (claims computes its own repeated MCE
#: minima only when mce_repeatability.csv, which mce_repeatability writes, is absent);
#: not a target, so it cannot keep the notebook from being up to date.
CONDITIONAL_WRITES = {"claims": {"mce_seeds.json"}}

#: Library calls that read another notebook's result, and the files they read.
def _claims_inputs() -> set[str]:
    """Every ``inputs`` list of the evaluated criteria version (v3; v1 and v2 are frozen
    records and read nothing)."""
    found: set[str] = set()

    def walk(o):
        if isinstance(o, dict):
            for k, v in o.items():
                if k == "inputs" and isinstance(v, list):
                    found.update(v)
                walk(v)
        elif isinstance(o, list):
            for v in o:
                walk(v)

    reg = json.loads((paths.PAPER_DATA / "claims.json").read_text(encoding="utf-8"))
    walk(reg["criteria_v3"])
    return found


READERS = {
    "gainsets": {"mce_best.json"},            # experiments: MCE-tuned gains
    "mce_gains": {"mce_best.json"},
    "comparison_gains": {"mce_best.json"},    # studies
    "evaluate": _claims_inputs,               # CriteriaVersion.evaluate: every claim's inputs
}


@pytest.mark.parametrize("spec", [s for s in REGISTRY
                                  if (paths.NOTEBOOKS / f"{s.name}.ipynb").is_file()],
                         ids=lambda s: s.name)
def test_declared_outputs_match_the_notebook_source(spec):
    found = _found(spec.name)
    for kind in ("writes", "figures", "snippets"):
        declared = set(getattr(spec, kind))
        literals, patterns = found[kind]
        if kind == "writes":
            literals = literals | LIBRARY_WRITES.get(spec.name, set())
        undeclared = literals - declared - (CONDITIONAL_WRITES.get(spec.name, set())
                                            if kind == "writes" else set())
        assert not undeclared, f"{spec.name} writes {sorted(undeclared)} ({kind}) undeclared"
        unmatched = [d for d in declared
                     if d not in literals and not any(p.fullmatch(d) for p in patterns)]
        assert not unmatched, f"{spec.name} declares {unmatched} ({kind}) it never writes"


@pytest.mark.parametrize("spec", [s for s in REGISTRY
                                  if (paths.NOTEBOOKS / f"{s.name}.ipynb").is_file()],
                         ids=lambda s: s.name)
def test_declared_reads_cover_the_library_readers_it_calls(spec):
    needed: set[str] = set()
    for func, _ in _calls(_code(spec.name)):
        short = func.rsplit(".", 1)[-1]
        if short in READERS and (short != "evaluate" or spec.name == "claims"):
            r = READERS[short]
            needed |= r() if callable(r) else r
    needed -= set(spec.writes)          # claims reads back what it wrote itself
    assert needed <= set(spec.reads), (spec.name, sorted(needed - set(spec.reads)))
    # and nothing declared that no notebook produces
    assert set(spec.reads) <= set(REG.producer), spec.name


def test_every_notebook_is_registered_and_every_entry_exists():
    assert REG.unregistered() == [], "add an entry to wmrcore/pipeline/registry.py"
    missing = [s.name for s in REGISTRY if not (paths.NOTEBOOKS / f"{s.name}.ipynb").is_file()]
    assert missing == []


def test_graph_of_the_real_registry():
    order = REG.names
    assert order.index("fig02-05_monte_carlo") < order.index("fig07-10_sinusoid")
    assert order.index("fig07-10_sinusoid") < order.index("claims")
    assert REG.upstream("fig07-10_sinusoid") == ["fig02-05_monte_carlo"]
    assert set(REG.upstream("claims")) == {"fig02-05_monte_carlo", "mce_repeatability",
                                           "convergence", "fig07-10_sinusoid",
                                           "fig11-14_curvature", "map_physics"}
    # the physics column of the claims chapter: map_physics first, and it reads no verdict
    assert order.index("map_physics") < order.index("claims")
    assert "claims" not in REG.upstream("map_physics")
    down = REG.downstream(["fig02-05_monte_carlo"])
    assert {"fig07-10_sinusoid", "fig11-14_curvature", "claims",
            "study_sensitivity"} <= set(down)
    assert "robot_model" not in down and "mce_repeatability" not in down
    assert REG.downstream(["tab2_controllers"]) == ["tab2_controllers"]
    for s in REGISTRY:
        assert s.chapter in CHAPTERS, s.name      # a chapter of the book's toc
        if s.params_file:
            assert (ROOT / s.params_file).is_file(), s.params_file


def _written(out: Path) -> dict[str, set[str]]:
    def names(folder: Path, pattern: str = "*") -> set[str]:
        return {p.name for p in folder.glob(pattern) if not p.name.startswith(".")} \
            if folder.is_dir() else set()
    return {"writes": {n for n in names(out / "data") if not n.endswith(".provenance.json")},
            "figures": names(out / "figures"), "snippets": names(out / "generated")}


@pytest.mark.slow
@pytest.mark.parametrize("name", ["tab2_controllers", "study_psi_dot"])
def test_a_real_run_writes_exactly_the_declaration(tmp_path, name, monkeypatch):
    """Execute the notebook (papermill, as the pipeline does) into a temporary folder;
    the files it writes are its declared outputs, no more, no less."""
    # the package files left out: a concurrent edit of wmrcore must not rerun the notebook
    monkeypatch.setattr(tasks, "package_dependencies", lambda nb, root=None: [])
    run = tasks.Run(output_dir=tmp_path / "run", params={})
    outcome = tasks.run_pipeline(REG, [name], run, jobs=1, out=lambda s: None)
    assert outcome.ok and outcome.executed == [name], outcome
    spec = REG[name]
    got = _written(tmp_path / "run")
    # a phone variant (plotting.phone) belongs to its declared figure, never alone
    phones = {f for f in got["figures"] if f.endswith(".phone.png")}
    assert {f.replace(".phone.png", ".png") for f in phones} <= set(spec.figures)
    got["figures"] -= phones
    assert got == {"writes": set(spec.writes), "figures": set(spec.figures),
                   "snippets": set(spec.snippets)}
    for w in spec.writes:      # every result with its provenance record
        assert (tmp_path / "run" / "data" / f"{w}.provenance.json").is_file()
    # nothing changed: doit finds it up to date
    again = tasks.run_pipeline(REG, [name], run, jobs=1, out=lambda s: None)
    assert again.executed == [] and again.up_to_date == [name]

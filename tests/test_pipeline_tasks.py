"""The pipeline on doit: which notebooks run, on a tiny registry of dummy notebooks.

The dummy notebooks are never executed by a kernel: a fake executor writes each
notebook's declared outputs from its inputs (so a changed input changes the outputs, as a
real notebook would) and records the call.  Graph::

    a (writes a.json) ──> b (reads a.json, writes b.json) ──> d (reads b.json)
    c (writes c.json, reads nothing)
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from wmrcore.pipeline import tasks
from wmrcore.pipeline.registry import NotebookSpec, Registry

SPECS = (
    NotebookSpec("a", writes=("a.json",), figures=("ext_a.png",)),
    NotebookSpec("b", reads=("a.json",), writes=("b.json",), snippets=("b.md",)),
    NotebookSpec("c", writes=("c.json",)),
    NotebookSpec("d", reads=("b.json",), writes=("d.json",)),
)


def _notebook(src: str) -> dict:
    return {"cells": [{"cell_type": "code", "source": "# parameters\noutput_dir = None\n"
                       "seed = 0\n", "metadata": {"tags": ["parameters"]}, "outputs": [],
                       "execution_count": None},
                      {"cell_type": "code", "source": src, "metadata": {}, "outputs": [],
                       "execution_count": None}],
            "metadata": {}, "nbformat": 4, "nbformat_minor": 5}


class FakeExecutor:
    """Writes the declared outputs of a notebook: each result holds a hash of its inputs."""

    def __init__(self, registry: Registry) -> None:
        self.registry = registry
        self.calls: list[str] = []

    def __call__(self, name, run, params):
        self.calls.append(name)
        spec = self.registry[name]
        h = hashlib.sha256(json.dumps(dict(params), sort_keys=True).encode())
        for r in spec.reads:
            own = run.data / r
            h.update((own if own.is_file() else run.reference_data / r).read_bytes())
        for w in spec.writes:
            (run.data / w).parent.mkdir(parents=True, exist_ok=True)
            (run.data / w).write_text(json.dumps({"from": name, "h": h.hexdigest()}))
        for f in spec.figures:
            run.figures.mkdir(parents=True, exist_ok=True)
            (run.figures / f).write_bytes(b"png")
        for s in spec.snippets:
            run.snippets.mkdir(parents=True, exist_ok=True)
            (run.snippets / s).write_text("snippet\n")
        run.executed(name).parent.mkdir(parents=True, exist_ok=True)
        run.executed(name).write_text("{}")
        return True, 0.0, ""


@pytest.fixture
def world(tmp_path):
    nbdir = tmp_path / "notebooks"
    nbdir.mkdir()
    for s in SPECS:
        (nbdir / f"{s.name}.ipynb").write_text(json.dumps(_notebook(f"print('{s.name}')")))
    ref = tmp_path / "reference"
    ref.mkdir()
    reg = Registry(SPECS)
    run = tasks.Run(output_dir=tmp_path / "run", params={"seed": 1}, notebooks_dir=nbdir,
                    reference_data=ref)
    return reg, run, FakeExecutor(reg)


def _go(reg, run, ex, selected=("a", "b", "c", "d"), jobs=2):
    ex.calls.clear()
    outcome = tasks.run_pipeline(reg, list(selected), run, jobs=jobs, executor=ex,
                                 out=lambda s: None)
    assert outcome.ok, outcome
    return sorted(ex.calls), outcome


def test_first_run_executes_all_then_nothing(world):
    reg, run, ex = world
    calls, out = _go(reg, run, ex)
    assert calls == ["a", "b", "c", "d"]
    assert (run.state_dir / "doit.db").is_file()
    calls, out = _go(reg, run, ex)
    assert calls == []
    assert sorted(out.up_to_date) == ["a", "b", "c", "d"]


def test_touching_one_result_reruns_exactly_its_downstream(world):
    reg, run, ex = world
    _go(reg, run, ex)
    # change the content of b's result: d reads it, nobody else does
    (run.data / "b.json").write_text('{"edited": true}')
    calls, _ = _go(reg, run, ex)
    assert calls == ["d"]
    # a's result: b reads it; b rewrites b.json from it, so d follows — c never
    (run.data / "a.json").write_text('{"edited": true}')
    calls, _ = _go(reg, run, ex)
    assert calls == ["b", "d"]
    # the same bytes again (a new modification time only): MD5 unchanged, nothing runs
    text = (run.data / "c.json").read_text()
    (run.data / "c.json").write_text(text)
    calls, _ = _go(reg, run, ex)
    assert calls == []


def test_notebook_source_parameters_and_missing_target_rerun(world):
    reg, run, ex = world
    _go(reg, run, ex)
    # stored outputs of a notebook do not count, its source does
    p = run.notebooks_dir / "c.ipynb"
    nb = json.loads(p.read_text())
    nb["cells"][1]["outputs"] = [{"output_type": "stream", "name": "stdout", "text": "c\n"}]
    p.write_text(json.dumps(nb))
    assert _go(reg, run, ex)[0] == []
    nb["cells"][1]["source"] = "print('c, edited')"
    p.write_text(json.dumps(nb))
    assert _go(reg, run, ex)[0] == ["c"]
    # a parameter change reruns the notebooks that declare it (all four declare seed)
    run.params = {"seed": 2}
    assert _go(reg, run, ex)[0] == ["a", "b", "c", "d"]
    # a deleted target (figure) reruns its notebook only: a.json is rewritten with the
    # same bytes, so b and d stay up to date
    (run.figures / "ext_a.png").unlink()
    assert _go(reg, run, ex)[0] == ["a"]


def test_force_and_subset(world):
    reg, run, ex = world
    _go(reg, run, ex)
    run.force = True
    assert _go(reg, run, ex, selected=("b",))[0] == ["b"]
    run.force = False
    assert _go(reg, run, ex, selected=("b", "d"))[0] == []


def test_inputs_from_the_reference_unless_the_run_made_them(world, tmp_path):
    reg, run, ex = world
    (run.reference_data / "a.json").write_text('{"reference": 1}')
    # b alone: a.json comes from the reference; editing the reference reruns b
    assert _go(reg, run, ex, selected=("b",))[0] == ["b"]
    dep = tasks.resolve_input("a.json", run, produced_here=False)
    assert dep == run.reference_data / "a.json"
    (run.reference_data / "a.json").write_text('{"reference": 2}')
    assert _go(reg, run, ex, selected=("b",))[0] == ["b"]
    # once the run made a.json itself, the reference no longer matters
    assert _go(reg, run, ex, selected=("a", "b"))[0] == ["a", "b"]
    assert tasks.resolve_input("a.json", run, produced_here=False) == run.data / "a.json"
    (run.reference_data / "a.json").write_text('{"reference": 3}')
    assert _go(reg, run, ex, selected=("b",))[0] == []


def test_failure_is_reported_and_stops_the_downstream(world):
    reg, run, ex = world

    def failing(name, run_, params):
        if name == "b":
            ex.calls.append(name)
            return False, 0.0, "boom"
        return ex(name, run_, params)

    ex.calls.clear()
    outcome = tasks.run_pipeline(reg, ["a", "b", "c", "d"], run, executor=failing,
                                 out=lambda s: None)
    assert not outcome.ok and outcome.failed == ["b"] and outcome.skipped == ["d"]
    assert "d" not in ex.calls and {"a", "c"} <= set(ex.calls)


def test_registry_graph_queries():
    reg = Registry(SPECS)
    assert reg.names.index("a") < reg.names.index("b") < reg.names.index("d")
    assert reg.upstream("d") == ["b"]
    assert reg.downstream(["a"]) == ["a", "b", "d"]
    assert reg.downstream(["c"]) == ["c"]
    assert [reg.stage(n) for n in ("a", "b", "c", "d")] == [0, 1, 0, 2]
    with pytest.raises(ValueError, match="written by both"):
        Registry((*SPECS, NotebookSpec("e", writes=("a.json",))))
    with pytest.raises(ValueError, match="cycle"):
        Registry((NotebookSpec("x", reads=("y.json",), writes=("x.json",)),
                  NotebookSpec("y", reads=("x.json",), writes=("y.json",))))


def test_stamp_holds_source_and_parameters(world):
    reg, run, ex = world
    _go(reg, run, ex, selected=("c",))
    stamp = json.loads((run.state_dir / "stamps" / "c.json").read_text())
    assert stamp["parameters"] == {"seed": 1, "output_dir": str(run.output_dir)}
    assert stamp["notebook"] == tasks.notebook_source_hash(run.notebooks_dir / "c.ipynb")
    assert "package" not in stamp    # the package enters by file, module by module


def test_reference_run_paths():
    r = tasks.Run()
    assert r.reference and r.data == tasks.paths.RESULTS
    assert r.state_dir == Path(tasks.ROOT) / ".cache"
    assert r.notebook_params("x", ["seed", "output_dir"]) == {}
    # an in-place run keeps its own doit state: it writes notebooks/, not the book's
    # executed copies, and must not mark those up to date
    ip = tasks.Run(in_place=True)
    assert ip.state_dir != r.state_dir and ip.executed("x") != r.executed("x")

"""Nothing writes the reference by default: every command, run with its defaults in a
scratch copy of the repository, leaves the copy's tracked files as they were and writes
only under ``runs/``; writing the reference takes ``--write-reference``, and a target in a
reference folder is refused in one line that names the flag.

Sizes are reduced (``--trials 3 --tf 2``) where a default would only cost time; every
option that decides *where* a command writes is at its default.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _digest(root: Path) -> dict[str, str]:
    """SHA-256 of every file of the copy outside ``runs/`` (and caches)."""
    out = {}
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root)
        if p.is_file() and rel.parts[0] != "runs" and "__pycache__" not in rel.parts:
            out[rel.as_posix()] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


@pytest.fixture(scope="module")
def copy(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("repo")
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("wmrcore", "data", "notebooks"):
        shutil.copytree(ROOT / name, root / name, ignore=ignore)
    shutil.copy2(ROOT / "pyproject.toml", root / "pyproject.toml")
    return root


def _run(copy: Path, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    e = {k: v for k, v in os.environ.items() if k != "WMR_OUTPUT_DIR"}
    e.update(PYTHONPATH=str(copy), WMR_NO_PROGRESS="1", **(env or {}))
    return subprocess.run([sys.executable, "-m", "wmrcore", *args], cwd=copy.parent,
                          capture_output=True, text=True, timeout=300, env=e)


def test_the_copy_runs_its_own_package(copy):
    e = {**os.environ, "PYTHONPATH": str(copy)}
    p = subprocess.run([sys.executable, "-c", "import wmrcore; print(wmrcore.__file__)"],
                       capture_output=True, text=True, env=e, cwd=copy.parent, check=True)
    assert Path(p.stdout.strip()).is_relative_to(copy)


def test_every_command_with_its_defaults_leaves_the_tracked_tree_unchanged(copy, tmp_path):
    before = _digest(copy)
    params = tmp_path / "p.yaml"
    params.write_text("plant: kinematic\nplant_options: {}\n")
    commands = [
        ["simulate", "--controller", "C3", "--gains", "1.06", "1.12", "1.95"],
        ["simulate", "--controller", "C3", "--gains", "1", "1", "2", "--json"],
        ["simulate", "--controller", "C3", "--gains", "1", "1", "2", "--csv"],
        ["mce", "--trials", "3", "--tf", "2"],
        ["mce", "--trials", "3", "--tf", "2", "--best"],
        ["reproduce", "--list"],
        ["reproduce", "-f", str(params), "--dry-run"],
        ["reproduce", "--dry-run"],
    ]
    for args in commands:
        p = _run(copy, *args)
        assert p.returncode == 0, (args, p.stderr)
        assert _digest(copy) == before, f"{args} changed a file of the repository"
    written = sorted(p.relative_to(copy).as_posix() for p in (copy / "runs").rglob("*")
                     if p.is_file())
    assert written == ["runs/mce_cli/data/mce_best.json",
                       "runs/mce_cli/data/mce_best.json.provenance.json",
                       "runs/mce_cli/data/mce_cli.csv",
                       "runs/mce_cli/data/mce_cli.csv.provenance.json",
                       "runs/simulate/C3_sinusoid.csv"]
    assert not (copy / "runs" / "p").exists()          # a dry run writes nothing


@pytest.mark.parametrize("args, env, needle", [
    (["mce", "--trials", "3", "--tf", "2", "--best", "--out", "{root}/data/results"], {},
     "lies in the reference or source folder {root}/data/results"),
    (["mce", "--trials", "3", "--tf", "2", "--out", "data"], {},
     "lies in the reference or source folder {root}/data"),
    (["mce", "--trials", "3", "--tf", "2", "--out", "somewhere"], {},
     "lies in the repository outside runs/"),
    (["mce", "--trials", "3", "--tf", "2"], {"WMR_OUTPUT_DIR": "reference"},
     "nothing is written there without --write-reference"),
    (["mce", "--trials", "3", "--write-reference", "--out", "x"], {}, "it takes no --out"),
    (["simulate", "--controller", "C3", "--gains", "1", "1", "2", "--csv",
      "{root}/book/x.csv"], {}, "--csv {root}/book/x.csv lies in the reference"),
])
def test_a_reference_target_is_refused_in_one_line(args, env, needle, capsys, monkeypatch):
    """In this repository itself (nothing is computed: the refusal comes first)."""
    from wmrcore import cli, paths

    def no_run(*a, **k):  # pragma: no cover - reached only when the gate is missing
        raise AssertionError("the command computed before refusing its target")

    monkeypatch.setattr(cli, "run_mce", no_run)
    monkeypatch.setattr(cli, "run_simulate", no_run)
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    root = paths.REPO_ROOT
    assert cli.main([a.format(root=root) for a in args]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and needle.format(root=root) in lines[0], err
    if "--out" in args and "data" in args[args.index("--out") + 1]:
        assert "--write-reference" in lines[0]          # the refusal names the flag


def test_write_reference_is_the_one_way_into_the_reference(copy):
    before = _digest(copy)
    p = _run(copy, "mce", "--controllers", "C1", "--trials", "3", "--tf", "2",
             "--name", "explicit", "--write-reference")
    assert p.returncode == 0, p.stderr
    changed = {k for k in set(before) | set(_digest(copy)) if before.get(k) !=
               _digest(copy).get(k)}
    assert changed == {"data/results/mce_explicit.csv",
                       "data/results/mce_explicit.csv.provenance.json"}

"""A light install: the controllers, the simulator and the MCE need only the core
dependencies (``pip install wmrcore``: numpy, scipy, filterpy, tqdm).

A subprocess installs an import hook that lets through the standard library, the core
dependencies and ``wmrcore`` only — every module of the extras (``[plot]``, ``[book]``,
``[physics]``, ``[dev]``: matplotlib, papermill, doit, nbformat, pyyaml, tabulate, mujoco,
pytest …) and pandas fail to import there, as in a fresh venv with only the core.  In it
the library and the ``simulate`` and ``mce`` commands run; ``plant="mujoco"`` and
``reproduce`` are refused with one line naming the extra that installs what they need.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The core's import names (pyproject.toml [project] dependencies) and wmrcore itself.
CORE = {"numpy", "scipy", "filterpy", "tqdm", "wmrcore"}

HOOK = textwrap.dedent('''
    import importlib.abc, sys
    ALLOWED = set(sys.stdlib_module_names) | %(core)r
    BLOCKED = []

    class Light(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            top = name.partition(".")[0]
            if top not in ALLOWED and not top.startswith("_"):
                BLOCKED.append(top)
                raise ModuleNotFoundError(f"No module named {top!r} (light install)",
                                          name=top)
            return None

    sys.meta_path.insert(0, Light())
''')


def _light(code: str, tmp_path: Path) -> subprocess.CompletedProcess:
    script = HOOK % {"core": CORE} + textwrap.dedent(code)
    env = {k: v for k, v in os.environ.items() if k != "WMR_OUTPUT_DIR"}
    env.update(WMR_NO_PROGRESS="1", PYTHONPATH=str(ROOT))   # the same numerics as here
    return subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300, env=env)


def test_the_core_dependencies_are_exactly_the_light_set():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    names = {d.split(">")[0].split("=")[0].split("<")[0].strip().lower()
             for d in project["dependencies"]}
    assert names == CORE - {"wmrcore"}
    extras = project["optional-dependencies"]
    assert {"book", "physics", "dev", "plot"} <= set(extras)
    assert "mujoco==3.3.7" in extras["physics"]
    pins = (ROOT / "environment.txt").read_text().splitlines()
    assert "mujoco==3.3.7" in pins          # the extra pins what make setup pins
    for module in ("papermill", "doit", "nbformat", "tabulate"):
        assert any(r.lower().startswith(module) for r in extras["book"]), module


def test_controllers_simulate_and_a_small_mce_run_without_the_extras(tmp_path):
    p = _light('''
        import json
        import numpy as np
        from wmrcore import controllers, mce, plants, references, simulate
        res = simulate("C3", (1.06, 1.12, 1.95), "sinusoid", plant="mobilesim", tf=10.0)
        m = mce.run(["C1", "C3"], n_trials=4, seed=2, plant="mobilesim", tf=5.0)
        m.write(str(__import__("pathlib").Path.cwd()), "light")
        mujoco_error = pandas_error = ""
        try:
            simulate("C1", (1.0, 1.0, 1.0), plant="mujoco", tf=1.0)
        except ImportError as exc:
            mujoco_error = str(exc)
        try:
            res.to_pandas()
        except ImportError as exc:
            pandas_error = str(exc)
        print(json.dumps({"cost": float(res.cost[0]), "names": list(controllers.NAMES),
                          "mce": {c: m.min_cost(c) for c in m.controllers},
                          "mujoco": mujoco_error, "pandas": pandas_error,
                          "blocked": sorted(set(BLOCKED)),
                          "loaded": sorted({k.partition(".")[0] for k in sys.modules})}))
    ''', tmp_path)
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    from wmrcore import mce, simulate

    assert got["cost"] == float(simulate("C3", (1.06, 1.12, 1.95), "sinusoid",
                                         plant="mobilesim", tf=10.0).cost[0])
    direct = mce.run(["C1", "C3"], n_trials=4, seed=2, plant="mobilesim", tf=5.0)
    assert got["mce"] == {c: direct.min_cost(c) for c in direct.controllers}
    assert (tmp_path / "mce_light.csv").is_file()
    assert got["names"] == ["C1", "C2", "C3", "C4", "C5", "C6"]
    for extra in ("matplotlib", "yaml", "tabulate", "papermill", "doit", "mujoco", "pandas"):
        assert extra not in got["loaded"], extra
    assert "mujoco" in got["blocked"]           # the hook did meet them
    assert "\n" not in got["mujoco"]
    assert got["mujoco"].startswith("plant='mujoco' needs the mujoco package: pip install "
                                    "'wmrcore[physics]'")
    assert "pip install pandas" in got["pandas"]


def test_the_commands_run_without_the_extras_and_name_the_extra_they_lack(tmp_path):
    p = _light('''
        import json, contextlib, io
        from wmrcore import cli
        out = {}
        for name, argv in {
            "simulate": ["simulate", "--controller", "C3", "--gains", "1.06", "1.12", "1.95",
                         "--tf", "5", "--json"],
            "mce": ["mce", "--controllers", "C1", "--trials", "3", "--tf", "3", "--best",
                    "--out", str(__import__("pathlib").Path.cwd() / "mce_out")],
            "mujoco": ["simulate", "--controller", "C1", "--gains", "1", "1", "1",
                       "--plant", "mujoco", "--tf", "1"],
            "reproduce": ["reproduce", "--list"],
        }.items():
            o, e = io.StringIO(), io.StringIO()
            with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
                rc = cli.main(argv)
            out[name] = [rc, o.getvalue(), e.getvalue()]
        print(json.dumps(out))
    ''', tmp_path)
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    rc, stdout, _ = got["simulate"]
    assert rc == 0 and json.loads(stdout)["plant"] == "mobilesim"
    rc, stdout, _ = got["mce"]
    assert rc == 0 and stdout.startswith("C1: min cost")
    assert (tmp_path / "mce_out" / "data" / "mce_best.json").is_file()
    for name, extra in (("mujoco", "wmrcore[physics]"), ("reproduce", "wmrcore[book]")):
        rc, stdout, stderr = got[name]
        lines = stderr.strip().splitlines()
        assert rc == 2 and stdout == "" and len(lines) == 1, got[name]
        assert lines[0].startswith("error: ") and extra in lines[0], lines[0]

"""Shared fixtures: the book, built and checked once per session in a scratch copy.

The test suite never writes the tracked tree.  ``scratch_check`` copies the repository's
files into a temporary folder and runs the check there
(:func:`wmrcore.pipeline.check.run_check`, the same as ``python -m wmrcore reproduce
--check --book``): every notebook executed by papermill in the copy, its results compared
number by number with the committed ``data/results``, then the copy's book built with
``jupyter-book build -W`` — one pipeline run serves both the book tests and the check.
``built_book`` is that copy's HTML.  Each notebook executes once: under nbval, whose
verdicts ``tests/test_notebooks.py`` reads, and the check and the book use the executed
copies.  Set ``WMR_TEST_SKIP_BUILD=1`` to use an existing ``_build/html`` instead (it
must exist; the check is then skipped), or ``WMR_TEST_SCRATCH=DIR`` to reuse a scratch
build an earlier session (or ``benchmarks/bench_test_phases.py``) left in ``DIR`` (its
``.cache/scratch_check.json`` holds the check's status and output).

``tracked_tree_at_start`` is ``git status --porcelain`` (and a digest of ``git diff``) when
the session started; the last test (``tests/test_zz_tracked_tree.py``, moved to the end of
the run) asserts the session left them unchanged.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import settings

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"

# Property tests: in CI (CI=true) hypothesis runs derandomized — the same examples every
# run, so a green CI run can be reproduced exactly; locally it explores new examples.
# Select a profile by hand with HYPOTHESIS_PROFILE=ci|dev.
settings.register_profile("ci", derandomize=True, print_blob=True, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE")
                      or ("ci" if os.environ.get("CI") else "dev"))


def _git(*args: str) -> bytes | None:
    try:
        proc = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, timeout=60,
                              check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return proc.stdout if proc.returncode == 0 else None


def _tracked_state() -> tuple[str, str] | None:
    """``git status --porcelain`` and a digest of ``git diff HEAD`` (None without git)."""
    status, diff = _git("status", "--porcelain"), _git("diff", "HEAD", "--binary")
    if status is None or diff is None:
        return None
    return status.decode("utf-8", "replace"), hashlib.sha256(diff).hexdigest()


_TREE_AT_START: list[tuple[str, str] | None] = []


def pytest_sessionstart(session):
    _TREE_AT_START.append(_tracked_state())


def pytest_report_header(config):
    """Say whether this process computes at the numeric pin (``make test`` runs it so; the
    notebooks, nbval and the check's scratch run are pinned either way)."""
    from wmrcore import machine, numerics

    return f"wmr numerics: {numerics.summary(machine.describe())}"


#: Time allowed to the first test that needs the scratch build (it executes every notebook
#: and builds the book; pytest-timeout counts fixture set-up in the test's time).
SCRATCH_TIMEOUT = 3600


#: Fixtures that start the scratch build: a test that uses one is marked ``slow``, so that
#: ``pytest -m "not slow"`` (the unit loop) never starts the build.
SCRATCH_FIXTURES = frozenset({"built_book", "scratch_check", "built_html"})


@pytest.hookimpl(tryfirst=True)      # before the ``-m`` selection reads the markers
def pytest_collection_modifyitems(session, config, items):
    """The tracked-tree test runs last, whatever the order of collection; tests that need
    the scratch build are ``slow`` and get :data:`SCRATCH_TIMEOUT`."""
    last = [i for i in items if i.nodeid.startswith("tests/test_zz_tracked_tree.py")]
    items[:] = [i for i in items if i not in last] + last
    for item in items:
        if SCRATCH_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
            item.add_marker(pytest.mark.timeout(SCRATCH_TIMEOUT))


@pytest.fixture(scope="session")
def tracked_tree_at_start() -> tuple[str, str] | None:
    """The tracked tree's state when the session started (see the module docstring)."""
    return _TREE_AT_START[0] if _TREE_AT_START else None


@pytest.fixture(scope="session")
def tracked_tree_now():
    """A function returning the tracked tree's state now."""
    return _tracked_state


@dataclass(frozen=True)
class ScratchCheck:
    """The session's scratch build: its root, the check's exit status and output."""

    root: Path
    status: int | None
    log: str

    @property
    def html(self) -> Path:
        return self.root / "_build" / "html"


@pytest.fixture(scope="session")
def scratch_check(tmp_path_factory) -> ScratchCheck:
    """Every notebook executed once, under nbval, in a scratch copy, checked against
    ``data/results``, and the copy's book built from those executed copies (``python -m
    wmrcore reproduce --check --book --nbval``)."""
    if os.environ.get("WMR_TEST_SKIP_BUILD"):
        if not (HTML / "intro.html").is_file():
            pytest.fail("WMR_TEST_SKIP_BUILD is set but _build/html/intro.html does not exist")
        return ScratchCheck(ROOT, None, "WMR_TEST_SKIP_BUILD: no check")
    if os.environ.get("WMR_TEST_SCRATCH"):
        root = Path(os.environ["WMR_TEST_SCRATCH"])
        saved = root / ".cache" / "scratch_check.json"
        if not saved.is_file():
            pytest.fail(f"WMR_TEST_SCRATCH is set but {saved} does not exist")
        rec = json.loads(saved.read_text(encoding="utf-8"))
        return ScratchCheck(root, rec["status"], rec["log"])
    from wmrcore.pipeline.check import run_check

    root = tmp_path_factory.mktemp("scratch-repo")
    lines: list[str] = []
    status = run_check(root, build=True, jobs=2, nbval=True, out=lines.append)
    (root / ".cache").mkdir(parents=True, exist_ok=True)
    (root / ".cache" / "scratch_check.json").write_text(
        json.dumps({"status": status, "log": "\n".join(lines)}), encoding="utf-8")
    return ScratchCheck(root, status, "\n".join(lines))


@pytest.fixture(scope="session")
def built_book(scratch_check: ScratchCheck) -> Path:
    """The book's HTML folder, built from the scratch copy (``scratch_check``)."""
    assert (scratch_check.html / "intro.html").is_file(), (
        "the scratch build made no book:\n" + scratch_check.log[-8000:])
    return scratch_check.html


@pytest.fixture(autouse=True)
def _fresh_input_records():
    """Each test starts with no recorded input resolutions (wmrcore.paths keeps them per
    process, for the provenance of what the process writes next)."""
    from wmrcore import paths

    paths.clear_resolved_inputs()
    yield
    paths.clear_resolved_inputs()

"""Shared fixtures: the book, built and checked once per session in a scratch copy.

The test suite never writes the tracked tree.  The scratch build copies the repository's
files into a temporary folder and runs the check there (``python -m wmrcore reproduce
--check --book --nbval --out DIR``, :func:`wmrcore.pipeline.check.run_check`): every
notebook executed once, under nbval, in the copy, its results compared number by number
with the committed ``data/results``, then the copy's book built with ``jupyter-book build
-W`` from those executed copies — one pipeline run serves nbval, the check and the book
tests.  It starts in the background as soon as the collected tests are known to need it
(:func:`pytest_collection_finish`) and runs while the other tests do; the tests on it
(``slow``, whatever their marks) run last, ``scratch_check`` waiting for it.  A green
session removes it (``WMR_TEST_KEEP_SCRATCH=1`` keeps it), a red one keeps it.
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
import shutil
import signal
import subprocess
import sys
import tempfile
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
    scratch = [i for i in items if i not in last and _needs_scratch(i)]
    # the tests on the scratch build run after all others: the build runs in the
    # background meanwhile (pytest_collection_finish), on the core the tests leave free
    items[:] = [i for i in items if i not in last and i not in scratch] + scratch + last
    for item in scratch:
        item.add_marker(pytest.mark.slow)
        item.add_marker(pytest.mark.timeout(SCRATCH_TIMEOUT))


def _needs_scratch(item) -> bool:
    return bool(SCRATCH_FIXTURES & set(getattr(item, "fixturenames", ())))


#: The scratch build running in the background: its folder, process and log file.
_BACKGROUND: dict[str, object] = {}


def pytest_collection_finish(session):
    """Start the scratch build (``python -m wmrcore reproduce --check --book --nbval --out
    DIR``, one subprocess at the numeric pin) as soon as the selected tests are known to
    need it, so that it runs while the other tests do."""
    if (os.environ.get("WMR_TEST_SKIP_BUILD") or os.environ.get("WMR_TEST_SCRATCH")
            or not any(_needs_scratch(i) for i in session.items)):
        return
    from wmrcore import numerics

    root = Path(tempfile.mkdtemp(prefix="wmr-test-scratch-"))
    log = open(root.with_name(root.name + ".log"), "w+", encoding="utf-8")  # noqa: SIM115
    cmd = [sys.executable, "-m", "wmrcore", "reproduce", "--check", "--book", "--nbval",
           "-j", "2", "--out", str(root)]
    proc = subprocess.Popen(cmd, cwd=ROOT, env=numerics.environ(), stdout=log,
                            stderr=subprocess.STDOUT, start_new_session=True)
    _BACKGROUND.update(root=root, proc=proc, log=log)


def pytest_sessionfinish(session, exitstatus):
    """End the background build if the session ends before it did (interrupted, or no
    test waited for it)."""
    proc = _BACKGROUND.get("proc")
    if not isinstance(proc, subprocess.Popen):
        return
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        proc.wait()
    if exitstatus == 0 and not os.environ.get("WMR_TEST_KEEP_SCRATCH"):
        # a green session leaves nothing behind; a red one keeps the build to look at
        root = Path(_BACKGROUND["root"])
        shutil.rmtree(root, ignore_errors=True)
        root.with_name(root.name + ".log").unlink(missing_ok=True)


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
def scratch_check(request) -> ScratchCheck:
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
    if "proc" not in _BACKGROUND:        # not started (a test run by hand): start it now
        pytest_collection_finish(request.session)
    root, proc, log = _BACKGROUND["root"], _BACKGROUND["proc"], _BACKGROUND["log"]
    status = proc.wait(timeout=SCRATCH_TIMEOUT)
    log.seek(0)
    text = log.read()
    (root / ".cache").mkdir(parents=True, exist_ok=True)
    (root / ".cache" / "scratch_check.json").write_text(
        json.dumps({"status": status, "log": text}), encoding="utf-8")
    return ScratchCheck(root, status, text)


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

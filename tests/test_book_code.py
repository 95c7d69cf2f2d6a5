"""Docs that run: every Python code block of the book's chapters (``book/*.md``) executes.

The blocks are collected when the tests run, so a block added to any chapter is tested
from then on.  A chapter's blocks run in order in one namespace (a later block uses what
an earlier one defined, as a reader would type them), in a scratch working directory,
with ``WMR_OUTPUT_DIR`` pointing there (nothing can reach the reference results) and
matplotlib on Agg.  A block runs if its fence says ``python`` (```` ```python ````,
```` ```{code-block} python ````, ```` ```{code-cell} python ````); ```` ```text ```` and
bare fences are not code.

**Opting out** — sparingly, for a fragment that cannot run (an excerpt with ``...``): put
the MyST comment line ``% docs-test: skip`` directly above the fence.  MyST does not
render comments, so the reader sees nothing of it.
"""

from __future__ import annotations

import re
import sys
import time
import types
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"

#: The comment line that keeps the next code block out of the test.
SKIP_MARKER = "% docs-test: skip"
#: A block slower than this [s] fails: the chapters must use small sizes.
BLOCK_LIMIT = 30.0

_FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})\s*(?P<info>.*?)\s*$")


@dataclass(frozen=True)
class Block:
    """One code block of a chapter."""

    path: Path
    line: int          # 1-based line of the opening fence
    code: str
    skipped: bool

    @property
    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def _is_python(info: str) -> bool:
    words = info.replace("{", " ").replace("}", " ").split()
    if not words:
        return False
    if words[0] in ("python", "py", "python3"):
        return True
    return words[0] in ("code-block", "code-cell", "code") and len(words) > 1 and \
        words[1] in ("python", "py", "python3", "ipython3")


def code_blocks(path: Path) -> list[Block]:
    """The Python code blocks of one Markdown file, in order (MyST options lines such as
    ``:caption:`` at the top of a directive are dropped)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, info, start = m["fence"], m["info"], i
        body: list[str] = []
        i += 1
        while i < len(lines):
            close = _FENCE.match(lines[i])
            if close and close["fence"][0] == fence[0] and len(close["fence"]) >= len(fence) \
                    and not close["info"]:
                break
            body.append(lines[i])
            i += 1
        i += 1
        if not _is_python(info):
            continue
        if info.startswith("{"):
            while body and body[0].startswith(":"):
                body.pop(0)
        prev = next((ln.strip() for ln in reversed(lines[:start]) if ln.strip()), "")
        out.append(Block(path, start + 1, "\n".join(body) + "\n", prev == SKIP_MARKER))
    return out


def _chapters() -> list[Path]:
    return sorted(p for p in BOOK.glob("*.md") if any(not b.skipped for b in code_blocks(p)))


def test_the_collector_reads_fences_options_and_the_marker(tmp_path):
    md = tmp_path / "ch.md"
    md.write_text("text\n\n```python\nx = 1\n```\n\n```text\nnot code\n```\n\n"
                  "% docs-test: skip\n\n```python\ny = ...\n```\n\n"
                  "````{code-block} python\n:caption: c\nz = x + 1\n````\n\n"
                  "```{figure} a.png\ncaption\n```\n")
    blocks = code_blocks(md)
    assert [(b.line, b.code, b.skipped) for b in blocks] == [
        (3, "x = 1\n", False), (13, "y = ...\n", True), (17, "z = x + 1\n", False)]


def test_some_chapter_has_code_to_run():
    # the chapter "Test your own controller" is the book's worked example in code
    assert BOOK / "own_controller.md" in _chapters()


@pytest.mark.parametrize("chapter", _chapters(), ids=lambda p: p.name)
def test_every_python_block_of_the_chapter_runs(chapter, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("WMR_OUTPUT_DIR", str(tmp_path / "out"))
    monkeypatch.setenv("WMR_NO_PROGRESS", "1")
    # a real module, as a reader's session is (dataclasses look their module up)
    module = types.ModuleType(f"book_{chapter.stem}")
    monkeypatch.setitem(sys.modules, module.__name__, module)
    namespace = module.__dict__
    times = []
    try:
        for block in code_blocks(chapter):
            if block.skipped:
                continue
            t0 = time.perf_counter()
            try:
                exec(compile(block.code, block.where, "exec"), namespace)  # noqa: S102
            except Exception as exc:
                pytest.fail(f"{block.where}: the code block raised "
                            f"{type(exc).__name__}: {exc}")
            dt = time.perf_counter() - t0
            times.append(f"{block.where} {dt:.1f} s")
            assert dt < BLOCK_LIMIT, (f"{block.where} took {dt:.1f} s (limit {BLOCK_LIMIT} "
                                      "s): give the chapter smaller sizes")
    finally:
        plt.close("all")
        print("\n".join(times))
    assert not (tmp_path / "out").exists() or not any(
        (tmp_path / "out").rglob("*.provenance.json")), "a chapter's code wrote results"

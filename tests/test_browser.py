"""The built book as a reader sees it, in headless Chromium (issue 13).

Checks, on the book built once per session (fixture ``built_book``, conftest.py):

* no table and no code block is wider than its column at a 1400 px window (measured in
  the page: a copy of each page with a small script appended, loaded with its resources
  from ``_build/html`` through a ``<base>`` element; the script writes its measurements
  into the DOM, which ``--dump-dom`` returns);
* no text matching an internal-note marker or an absolute local path in the HTML;
* no executed notebook (``book/notebooks/*.ipynb``) has a stderr output;
* every paper figure's caption names its notebook (a link to the appendix copy);
* screenshots of the intro, the MCE chapter and the experiments chapter are written to
  ``_build/screenshots/`` for a reviewer.

The checks at a phone's 390 px and at 1400 px over every chapter (page width, figures
against the page Contents box, phone figures, claim links, internal links; issue 31) are
in ``tests/test_browser_widths.py``, which uses this module's helpers.

The Chromium tests are marked ``browser`` and skip, saying why, where /usr/bin/chromium
is absent; the text checks need no browser.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WIDTH, HEIGHT = 1400, 1000

#: pages whose tables and code blocks are measured (chapters and the appendix notebooks)
MEASURED = ("intro", "model_controllers", "convergence", "robot_model", "monte_carlo",
            "experiments", "reproduction", "errata", "studies", "own_controller")

#: screenshot name → page
SCREENSHOTS = {"intro": "intro.html", "monte_carlo": "monte_carlo.html",
               "experiments": "experiments.html"}

#: internal notes and local paths that must never reach a reader
LEAK_PATTERNS = {
    "internal-note marker": re.compile(r"\bDESIGN\b|shared/(?:paper|DESIGN)|DESIGN\.md"),
    "absolute local path": re.compile(r"(?<![\w.:/])/(?:work|home|tmp|root|Users)/[\w.\-]+"),
}

#: paper figure file stem → notebook that draws it
PAPER_FIGURES = {
    "fig02_mce_costs_c1": "fig02-05_monte_carlo", "fig03_mce_costs_c2": "fig02-05_monte_carlo",
    "fig04_mce_costs_c3": "fig02-05_monte_carlo", "fig05_mce_min_cost": "fig02-05_monte_carlo",
    "fig06_robot_model": "robot_model",
    "fig07_sinusoid_paths": "fig07-10_sinusoid", "fig08_sinusoid_cost": "fig07-10_sinusoid",
    "fig09_sinusoid_ex": "fig07-10_sinusoid", "fig10_sinusoid_ey": "fig07-10_sinusoid",
    "fig11_curvature_paths": "fig11-14_curvature", "fig12_curvature_ex": "fig11-14_curvature",
    "fig13_curvature_ey": "fig11-14_curvature", "fig14_curvature_cost": "fig11-14_curvature",
}

_MEASURE_JS = r"""
<script>
(function () {
  function px(x) { return Math.round(x * 10) / 10; }
  function measure() {
    var col = document.querySelector("article.bd-article") || document.body;
    var colw = col.getBoundingClientRect().width;
    var out = {column: px(colw), viewport: window.innerWidth, wide: []};
    // the theme's table containers too: a table wider than its container is clipped
    // there (the container scrolls), even where it fits the article's outer width
    var els = col.querySelectorAll("table, div.highlight pre, pre, " +
                                   "div.pst-scrollable-table-container");
    for (var i = 0; i < els.length; i++) {
      var el = els[i];
      var r = el.getBoundingClientRect();
      if (r.width === 0) { continue; }
      var own = el.scrollWidth - el.clientWidth;       // content scrolled off inside it
      var over = Math.max(el.scrollWidth, r.width) - colw;  // wider than the column
      if (own > 1 || over > 1) {
        var txt = (el.innerText || "").replace(/\s+/g, " ").slice(0, 80);
        out.wide.push({tag: el.tagName.toLowerCase(), width: px(Math.max(el.scrollWidth, r.width)),
                       overflow: px(Math.max(own, over)), text: txt});
      }
    }
    var node = document.createElement("pre");
    node.id = "wmr-measure";
    node.textContent = JSON.stringify(out);
    document.body.appendChild(node);
  }
  function later() { setTimeout(measure, 300); }
  window.addEventListener("load", function () {
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
      MathJax.startup.promise.then(later, later);
    } else { later(); }
  });
})();
</script>
"""


def chromium() -> str | None:
    """Path of a headless-capable Chromium, or None."""
    for exe in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if exe and Path(exe).exists():
            return exe
    return None


def _flags(profile: Path) -> list[str]:
    return ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--hide-scrollbars", f"--user-data-dir={profile}",
            f"--window-size={WIDTH},{HEIGHT}"]


def measure_page(exe: str, html: Path, page: str, tmp: Path) -> dict:
    """Column width and the tables/code blocks wider than the column on ``page``."""
    src = (html / page).read_text(encoding="utf-8")
    base = f'<base href="{(html / page).parent.as_uri()}/">'
    src = src.replace("<head>", "<head>" + base, 1).replace("</body>", _MEASURE_JS + "</body>", 1)
    probe = tmp / ("probe_" + page.replace("/", "_"))
    probe.write_text(src, encoding="utf-8")
    cmd = [exe, *_flags(tmp / "profile_measure"), "--virtual-time-budget=8000",
           "--run-all-compositor-stages-before-draw", "--dump-dom", probe.as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180, check=False)
    assert proc.returncode == 0, f"{page}: chromium failed: {proc.stderr[-1500:]}"
    m = re.search(r'<pre id="wmr-measure"[^>]*>(.*?)</pre>', proc.stdout, re.S)
    assert m, f"{page}: the measuring script left no result (page did not load?)"
    import html as _html
    return json.loads(_html.unescape(m.group(1)))


def screenshot(exe: str, page: Path, out: Path, profile: Path) -> Path:
    """A PNG of ``page`` at the check's window size."""
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = [exe, *_flags(profile), "--virtual-time-budget=8000",
           "--run-all-compositor-stages-before-draw", f"--screenshot={out}", page.as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180, check=False)
    assert proc.returncode == 0 and out.is_file(), (
        f"screenshot of {page} failed: {proc.stderr[-1500:]}")
    return out


def _need_chromium() -> str:
    exe = chromium()
    if exe is None:
        pytest.skip("headless Chromium not installed at /usr/bin/chromium "
                    "(apt-get install -y --no-install-recommends chromium)")
    return exe


def _pages(html: Path) -> dict[str, str]:
    return {p.relative_to(html).as_posix(): p.read_text(encoding="utf-8")
            for p in sorted(html.rglob("*.html")) if "_static" not in p.parts
            and "_modules" not in p.parts}


def _html_unescape(text: str) -> str:
    import html as _html
    return _html.unescape(text)


def _visible_text(page_text: str) -> str:
    """The page's text (tags, scripts and styles removed), as a reader sees it."""
    t = re.sub(r"<(script|style)\b.*?</\1>", " ", page_text, flags=re.S | re.I)
    t = re.sub(r"<[^>]+>", " ", t)
    import html as _html
    return _html.unescape(t)


# ------------------------------------------------------------------ browser checks

@pytest.mark.browser
@pytest.mark.parametrize("name", MEASURED)
def test_no_table_or_code_wider_than_column(name: str, built_book: Path, tmp_path: Path):
    exe = _need_chromium()
    page = f"{name}.html"
    if not (built_book / page).is_file():
        pytest.skip(f"{page} is not part of this build")
    res = measure_page(exe, built_book, page, tmp_path)
    assert res["viewport"] == WIDTH, f"window is {res['viewport']} px, not {WIDTH}"
    wide = [f"<{w['tag']}> {w['width']} px (over by {w['overflow']} px): {w['text']!r}"
            for w in res["wide"]]
    assert not wide, (f"{page}: column {res['column']} px at a {WIDTH} px window; too wide:\n"
                      + "\n".join(wide))


@pytest.mark.browser
def test_appendix_notebook_tables_fit(built_book: Path, tmp_path: Path):
    exe = _need_chromium()
    problems = []
    for page in sorted((built_book / "notebooks").glob("*.html")):
        res = measure_page(exe, built_book, f"notebooks/{page.name}", tmp_path)
        problems += [f"notebooks/{page.name}: <{w['tag']}> over by {w['overflow']} px: "
                     f"{w['text']!r}" for w in res["wide"] if w["tag"] == "table"]
    assert not problems, "\n".join(problems)


@pytest.mark.browser
def test_screenshots_for_review(built_book: Path, tmp_path: Path):
    exe = _need_chromium()
    outdir = built_book.parent / "screenshots"
    written = []
    for i, (name, page) in enumerate(SCREENSHOTS.items()):
        p = screenshot(exe, built_book / page, outdir / f"{name}.png", tmp_path / f"shot{i}")
        assert p.stat().st_size > 10_000, f"{p} is suspiciously small (blank page?)"
        written.append(p)
    assert len(written) == len(SCREENSHOTS)


# ------------------------------------------------------------------ text checks

def test_no_internal_note_or_local_path_in_html(built_book: Path):
    """Every page a reader can open, the highlighted source pages (``_modules``) included;
    the text is read twice, with tags as spaces and with tags removed, since syntax
    highlighting splits a path such as ``/tmp/x`` into several spans."""
    hits = []
    pages = {p.relative_to(built_book).as_posix(): p.read_text(encoding="utf-8")
             for p in sorted(built_book.rglob("*.html")) if "_static" not in p.parts}
    for page, text in pages.items():
        spaced = _visible_text(text)
        joined = _html_unescape(re.sub(r"<[^>]+>", "", re.sub(
            r"<(script|style)\b.*?</\1>", " ", text, flags=re.S | re.I)))
        for what, pat in LEAK_PATTERNS.items():
            found = {m.group(0): m for vis in (spaced, joined) for m in pat.finditer(vis)}
            for m in found.values():
                vis = m.string
                ctx = vis[max(0, m.start() - 60):m.end() + 40].replace("\n", " ")
                hits.append(f"{page}: {what} {m.group(0)!r} in …{ctx}…")
    assert not hits, "\n".join(hits[:40]) + (f"\n… and {len(hits) - 40} more" if len(hits) > 40
                                              else "")


def test_no_stderr_in_executed_notebooks(built_book: Path):
    nbdir = built_book.parents[1] / "book" / "notebooks"     # the scratch copy's (conftest)
    nbs = sorted(nbdir.glob("*.ipynb"))
    assert nbs, "no executed notebooks in book/notebooks"
    bad = []
    for nb in nbs:
        data = json.loads(nb.read_text(encoding="utf-8"))
        for i, cell in enumerate(data["cells"]):
            for out in cell.get("outputs", []):
                if out.get("output_type") == "stream" and out.get("name") == "stderr":
                    text = "".join(out.get("text", ""))
                    bad.append(f"{nb.name} cell {i}: {text.strip()[:160]!r}")
    assert not bad, "stderr output in executed notebooks:\n" + "\n".join(bad)


def _caption(text: str, stem: str) -> str | None:
    i = text.find(stem)
    if i < 0:
        return None
    j = text.find("</figcaption>", i)
    k = text.find("<figcaption", i)
    return text[k:j] if 0 <= k < j else None


@pytest.mark.parametrize("stem", list(PAPER_FIGURES))
def test_paper_figure_caption_names_notebook(stem: str, built_book: Path):
    notebook = PAPER_FIGURES[stem]
    for page, text in _pages(built_book).items():
        if page.startswith("notebooks/"):
            continue
        cap = _caption(text, stem)
        if cap is None:
            continue
        assert f'notebooks/{notebook}.html' in cap, (
            f"{page}: the caption of {stem} does not link the notebook {notebook}: "
            f"{re.sub(r'<[^>]+>', '', cap)[:200]!r}")
        return
    pytest.fail(f"{stem} is not shown with a caption on any chapter page")

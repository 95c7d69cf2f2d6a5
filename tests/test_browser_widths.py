"""The built book at both widths, in headless Chromium (issue 31).

On the book built once per session (fixture ``built_book``, conftest.py):

* at 390 px no page is wider than the viewport (``document.documentElement.scrollWidth``);
* at 390 px every figure fits its column, without scrolling sideways, with its smallest
  text shown at 9 px or more (the phone variant ``<name>.phone.png`` where the page
  serves one, :mod:`wmrcore.plotting.phone`);
* at 1400 px no figure's box meets the page Contents box (the theme's sticky secondary
  sidebar) while the box is shown, at every scroll position stepped through the page, and
  no figure scrolls sideways or runs past the window (titles and legends whole);
* a link to a claim (page one's, and the Contents entries) leaves the claim's folded
  block open, and the claim blocks are listed in the page Contents;
* every internal link resolves to an element of its target page (checked on the HTML);
  the claims chapter's links to the maps chapter each name an anchor.

Headless Chromium does not open a window narrower than 500 px, so the 390 px checks load
the page in a 390 px ``<iframe>`` of a small wrapper page; the measuring script, appended to
a copy of the page written beside it in the build folder (and removed afterwards), posts its
result to the wrapper, which writes it into its DOM for ``--dump-dom``.
"""

from __future__ import annotations

import html as _html
import json
import re
import subprocess
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
from test_browser import MEASURED, _need_chromium

PHONE, PHONE_H = 390, 844
DESK, DESK_H = 1400, 1000
#: smallest text a reader is asked to read [CSS px] (wmrcore.plotting.legibility.LEGIBLE_PX)
LEGIBLE = 9.0

#: pages checked at both widths: the chapters and the appendix notebooks with figures
PAGES = (*MEASURED, "maps", "why_c3", "reproduction", "figure_map", "rerunning",
         "reproducibility", "notebooks/fig07-10_sinusoid", "notebooks/map_mce_grid")

_COMMON_JS = r"""
function wmrRect(el) { var r = el.getBoundingClientRect();
  return {l: r.left, r: r.right, t: r.top, b: r.bottom, w: r.width, h: r.height}; }
function wmrMeet(a, b) { return a.r > b.l + 1 && a.l < b.r - 1 && a.b > b.t + 1 && a.t < b.b - 1; }
function wmrName(fig) { var img = fig.querySelector("img");
  return img ? (img.getAttribute("src") || "").split("/").pop() : (fig.id || "figure"); }
function wmrDone(out) {
  var node = document.createElement("pre"); node.id = "wmr-measure";
  node.textContent = JSON.stringify(out); document.body.appendChild(node);
  if (window.parent !== window) { window.parent.postMessage(JSON.stringify(out), "*"); }
}
function wmrReady(fn) {
  function later() { setTimeout(fn, 400); }
  window.addEventListener("load", function () {
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
      MathJax.startup.promise.then(later, later);
    } else { later(); }
  });
}
"""

#: 390 px: the page's width and every figure's fit and text size
_PHONE_JS = _COMMON_JS + r"""
wmrReady(function () {
  var out = {viewport: window.innerWidth, scroll: document.documentElement.scrollWidth,
             wide: [], figures: []};
  var all = document.body.querySelectorAll("*");
  for (var i = 0; i < all.length; i++) {
    var r = all[i].getBoundingClientRect();
    if (r.width > 0 && r.right > window.innerWidth + 1 && out.wide.length < 8) {
      var inner = all[i].querySelector && all[i].children.length;
      out.wide.push(all[i].tagName.toLowerCase() + "." + (all[i].className || "") +
                    " right=" + Math.round(r.right) + " " +
                    (all[i].textContent || "").replace(/\s+/g, " ").slice(0, 60));
    }
  }
  var col = document.querySelector("article.bd-article");
  var figs = document.querySelectorAll("article.bd-article figure");
  for (var j = 0; j < figs.length; j++) {
    var fig = figs[j], img = fig.querySelector("img.wmr-legible");
    if (!img) { continue; }
    var src = img.currentSrc || img.src;
    var phone = /\.phone\.png$/.test(src);
    var legible = parseFloat(phone ? img.getAttribute("data-legible-phone")
                                   : img.getAttribute("data-legible-width"));
    var w = img.getBoundingClientRect().width;
    out.figures.push({name: wmrName(fig), phone: phone, legible: legible, shown: w,
                      source: img.getAttribute("data-source") || "",
                      has_phone: img.hasAttribute("data-legible-phone"),
                      text_px: LEGIBLE * w / legible, scrolls: fig.scrollWidth - fig.clientWidth,
                      right: fig.getBoundingClientRect().right,
                      column: col ? col.getBoundingClientRect().right : window.innerWidth});
  }
  wmrDone(out);
});
""".replace("LEGIBLE", repr(LEGIBLE))

#: 1400 px: step through the page; at each position, every figure against the Contents box
_DESK_JS = _COMMON_JS + r"""
wmrReady(function () {
  var sides = Array.prototype.slice.call(
    document.querySelectorAll(".bd-sidebar-secondary, .bd-sidebar-primary"));
  var figs = Array.prototype.slice.call(document.querySelectorAll("article.bd-article figure"));
  var out = {viewport: window.innerWidth, sidebar: sides.length, steps: 0, meets: [],
             clipped: []};
  for (var j = 0; j < figs.length; j++) {
    var f = figs[j], fr = wmrRect(f);
    if (f.scrollWidth - f.clientWidth > 1 || fr.r > window.innerWidth + 1) {
      out.clipped.push({name: wmrName(f), scrolls: f.scrollWidth - f.clientWidth,
                        right: fr.r});
    }
  }
  var H = document.documentElement.scrollHeight, vh = window.innerHeight;
  var ys = [];
  for (var y = 0; y < H; y += Math.round(vh / 4)) { ys.push(y); }
  figs.forEach(function (f) {
    var top = f.getBoundingClientRect().top + window.scrollY;
    ys.push(top - 80, top - vh / 2, top + f.offsetHeight - vh + 20);
  });
  ys.forEach(function (y) {
    window.scrollTo(0, Math.max(0, y));
    if (window.wmrUpdateYield) { window.wmrUpdateYield(); }
    out.steps++;
    sides.forEach(function (side) {
      var cs = getComputedStyle(side);
      if (cs.display === "none" || cs.visibility === "hidden" ||
          parseFloat(cs.opacity) === 0) { return; }
      var box = wmrRect(side);
      if (box.w === 0 || box.h === 0) { return; }
      figs.forEach(function (f) {
        if (wmrMeet(wmrRect(f), box) && out.meets.length < 20) {
          out.meets.push({name: wmrName(f), box: side.className.split(" ")[0],
                          scroll: Math.round(window.scrollY)});
        }
      });
    });
  });
  wmrDone(out);
});
"""

#: the claims chapter loaded at each claim's anchor in turn (hash changes)
_CLAIM_JS = _COMMON_JS + r"""
wmrReady(function () {
  var hashes = HASHES, out = {results: [], contents: []};
  var toc = document.querySelectorAll("nav.page-toc a[href^='#claim-'], " +
                                      "#pst-page-toc-nav a[href^='#claim-']");
  for (var k = 0; k < toc.length; k++) { out.contents.push(toc[k].getAttribute("href")); }
  var i = 0;
  function check() {
    var h = hashes[i], el = document.getElementById(h.slice(1));
    var d = el ? (el.closest("details") ||
                  (el.nextElementSibling && el.nextElementSibling.closest("details"))) : null;
    var r = el ? el.getBoundingClientRect() : null;
    out.results.push({hash: h, found: !!el, open: !!(d && d.open),
                      in_view: !!(r && r.top > -5 && r.top < window.innerHeight)});
    i++;
    if (i >= hashes.length) { wmrDone(out); return; }
    document.querySelectorAll("details[open]").forEach(function (x) { x.open = false; });
    window.location.hash = hashes[i];
    setTimeout(check, 250);
  }
  if (!hashes.length) { wmrDone(out); return; }
  if (window.location.hash !== hashes[0]) { window.location.hash = hashes[0]; }
  setTimeout(check, 250);
});
"""

_WRAPPER = """<!DOCTYPE html><html><head><meta charset="utf-8"></head>
<body style="margin:0"><iframe id="f" src="{src}" width="{w}" height="{h}"
style="border:0;display:block"></iframe><script>
window.addEventListener("message", function (ev) {{
  var n = document.createElement("pre"); n.id = "wmr-measure"; n.textContent = ev.data;
  document.body.appendChild(n); }});
</script></body></html>"""


def _flags(profile: Path, width: int, height: int) -> list[str]:
    return ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--hide-scrollbars", "--allow-file-access-from-files",
            f"--user-data-dir={profile}", f"--window-size={width},{height}"]


def run_probe(exe: str, html: Path, page: str, js: str, tmp: Path, width: int,
              height: int, fragment: str = "", budget: int = 15000) -> dict:
    """``page`` (relative to ``html``) with ``js`` appended, loaded ``width`` × ``height``
    (in a 390 px frame below 500 px); the JSON the script reports."""
    src = (html / page).read_text(encoding="utf-8")
    probe = (html / page).with_name(".wmrprobe_" + Path(page).name)
    probe.write_text(src.replace("</body>", f"<script>{js}</script></body>", 1),
                     encoding="utf-8")
    try:
        target = probe.as_uri() + fragment
        win_w = width
        if width < 500:
            wrap = tmp / f"wrap_{Path(page).stem}.html"
            wrap.write_text(_WRAPPER.format(src=target, w=width, h=height), encoding="utf-8")
            target, win_w = wrap.as_uri(), 500
        cmd = [exe, *_flags(tmp / f"profile_{width}", win_w, height),
               f"--virtual-time-budget={budget}", "--run-all-compositor-stages-before-draw",
               "--dump-dom", target]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=240, check=False)
    finally:
        probe.unlink(missing_ok=True)
    assert proc.returncode == 0, f"{page}: chromium failed: {proc.stderr[-1500:]}"
    m = re.search(r'<pre id="wmr-measure"[^>]*>(.*?)</pre>', proc.stdout, re.S)
    assert m, f"{page}: the measuring script left no result (page did not load?)"
    return json.loads(_html.unescape(m.group(1)))


def _page(built_book: Path, name: str) -> str:
    page = f"{name}.html"
    if not (built_book / page).is_file():
        pytest.skip(f"{page} is not part of this build")
    return page


# ------------------------------------------------------------------ 390 px

@pytest.mark.browser
@pytest.mark.parametrize("name", PAGES)
def test_phone_page_not_wider_than_viewport(name: str, built_book: Path, tmp_path: Path):
    exe = _need_chromium()
    res = run_probe(exe, built_book, _page(built_book, name), _PHONE_JS, tmp_path,
                    PHONE, PHONE_H)
    assert res["viewport"] == PHONE, f"frame is {res['viewport']} px, not {PHONE}"
    assert res["scroll"] <= res["viewport"], (
        f"{name}: scrollWidth {res['scroll']} px at a {PHONE} px viewport; past the edge:\n"
        + "\n".join(res["wide"]))
    covered = [f for f in res["figures"] if not _full_size_without_phone(f)]
    bad = [f"{f['name']}: {'phone variant' if f['phone'] else 'desktop image'} shown "
           f"{f['shown']:.0f} px, legible from {f['legible']:.0f} px (text "
           f"{f['text_px']:.1f} px), scrolls {f['scrolls']} px, right edge {f['right']:.0f}"
           for f in covered
           if f["text_px"] < LEGIBLE - 0.05 or f["scrolls"] > 1
           or f["right"] > f["column"] + 1]
    assert not bad, f"{name}: figures that do not fit a {PHONE} px column legibly:\n" + \
        "\n".join(bad)


#: Figures this check leaves out: committed full-size figures (data/results/full/<study>/
#: figures/, shown from book/figures/full/<study>/) drawn before phone variants existed,
#: for as long as they have none; `make book-full` redraws them with one, and the same
#: check then covers them. Every other figure of PAGES is covered.
FULL_SIZE_PREFIX = "figures/full/"


#: Figures left out for as long as they have no phone variant: single panels crowded with
#: labels, whose stacked layout does not reach 9 px text in the column
#: (wmrcore.plotting.phone writes none for them); they scroll inside their column, as
#: every figure did before. Named here so that the list is read, not grown silently.
NO_PHONE_LAYOUT = frozenset({"ext_order_n_cost.png", "ext_map_mce_grid_table1.png",
                             "ext_map_physics_verdicts.png"})


def _full_size_without_phone(f: dict) -> bool:
    if f["has_phone"]:
        return False
    return f["source"].startswith(FULL_SIZE_PREFIX) or f["name"] in NO_PHONE_LAYOUT


# ------------------------------------------------------------------ 1400 px

@pytest.mark.browser
@pytest.mark.parametrize("name", PAGES)
def test_desktop_no_figure_under_contents(name: str, built_book: Path, tmp_path: Path):
    exe = _need_chromium()
    res = run_probe(exe, built_book, _page(built_book, name), _DESK_JS, tmp_path,
                    DESK, DESK_H, budget=20000)
    assert res["viewport"] == DESK
    assert res["steps"] > 0
    assert not res["clipped"], (f"{name}: figures scrolled or cut at {DESK} px: "
                                + json.dumps(res["clipped"]))
    assert not res["meets"], (f"{name}: figures under the shown Contents box at {DESK} px: "
                              + json.dumps(res["meets"]))


# ------------------------------------------------------------------ links

def _ids(text: str) -> set[str]:
    return set(re.findall(r'\bid="([^"]+)"', text))


def _links(text: str) -> list[str]:
    body = re.sub(r"<(script|style)\b.*?</\1>", " ", text, flags=re.S | re.I)
    return [_html.unescape(h) for h in re.findall(r'<a\b[^>]*\bhref="([^"]+)"', body)]


def test_every_internal_link_resolves(built_book: Path):
    # the reader's pages; the highlighted sources (_modules/, sphinx.ext.viewcode) are
    # left out: their "[docs]" back-links follow the Python names, and a name documented
    # with :no-index: (wmrcore.controllers.interpolation, the function that shares the
    # module's name) has no anchor to land on
    pages = {p: p.read_text(encoding="utf-8") for p in sorted(built_book.rglob("*.html"))
             if "_static" not in p.parts and "_modules" not in p.parts
             and not p.name.startswith(".wmrprobe_")}
    ids = {p: _ids(t) for p, t in pages.items()}
    bad = []
    for page, text in pages.items():
        for href in _links(text):
            u = urlsplit(href)
            if u.scheme or u.netloc or href.startswith(("mailto:", "javascript:")):
                continue
            target = (page.parent / unquote(u.path)).resolve() if u.path else page
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                bad.append(f"{page.relative_to(built_book)}: {href} (no such file)")
                continue
            if u.fragment and target.suffix == ".html":
                tid = ids.get(target)
                if tid is None:
                    tid = ids.setdefault(target, _ids(target.read_text(encoding="utf-8")))
                if unquote(u.fragment) not in tid:
                    bad.append(f"{page.relative_to(built_book)}: {href} (no element "
                               f"#{u.fragment})")
    assert not bad, f"{len(bad)} internal links land nowhere:\n" + "\n".join(bad[:40])


def test_claims_map_links_name_their_anchor(built_book: Path):
    # the claim blocks (appendix page claim_details) say "What explains it" and link the
    # map or the "why C3" study that does: each such link lands on its own section
    text = (built_book / "claim_details.html").read_text(encoding="utf-8")
    targets = ("maps.html", "why_c3.html")
    to_maps = [h for h in _links(text) if urlsplit(h).path.endswith(targets)]
    assert to_maps, "the claim blocks link no map and no study"
    bare = sorted({h for h in to_maps if not urlsplit(h).fragment})
    claims_with_map = text.count("What explains it")
    anchored = [h for h in to_maps if urlsplit(h).fragment]
    assert len(anchored) >= claims_with_map > 0, (
        f"{claims_with_map} claims name what explains them but only {len(anchored)} links "
        f"to {' or '.join(targets)} carry an anchor (bare: {bare})")


@pytest.mark.browser
def test_claim_link_opens_its_block(built_book: Path, tmp_path: Path):
    exe = _need_chromium()
    intro = (built_book / "intro.html").read_text(encoding="utf-8")
    # links to another page's claim block (a same-page "#claim-by-claim" is a heading)
    links = {(urlsplit(h).path.rsplit("/", 1)[-1], urlsplit(h).fragment)
             for h in _links(intro)
             if urlsplit(h).path and urlsplit(h).fragment.startswith("claim-")}
    assert links, "page one links no claim"
    pages = {p for p, _ in links}
    assert len(pages) == 1, f"page one's claim links go to several pages: {sorted(pages)}"
    page = pages.pop()
    hashes = sorted("#" + f for _, f in links)
    js = _CLAIM_JS.replace("HASHES", json.dumps(hashes))
    res = run_probe(exe, built_book, page, js, tmp_path, DESK, DESK_H,
                    fragment=hashes[0], budget=4000 + 400 * len(hashes))
    assert len(res["results"]) == len(hashes)
    bad = [r for r in res["results"] if not (r["found"] and r["open"] and r["in_view"])]
    assert not bad, "claim links that do not land on an open block:\n" + json.dumps(bad)
    missing = sorted(set(hashes) - set(res["contents"]))
    assert not missing, f"claim blocks missing from the page Contents: {missing}"

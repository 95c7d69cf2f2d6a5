/* wmr-interp book (issue 31): links land on what they name, and the page Contents box
   yields to wide figures.  Jupyter Book includes every .js file of book/_static.

   1. A link to an anchor inside a folded block (a claim's sphinx-design dropdown,
      <details>) opens that block, on load and on every hash change or same-page click,
      then scrolls to it.
   2. The claim blocks (anchors claim-*) are listed in the page Contents, under the
      section that holds them.
   3. At widths where the Contents box is shown beside the text (the theme's secondary
      sidebar, >= 1200 px), the box is hidden (class wmr-yield, book/_static/wmr.css)
      while a figure that takes the right margin (figure.wmr-wide) overlaps it; so is
      the navigation sidebar on the left while a figure too wide even for the margin
      has moved into its place. */
(function () {
  "use strict";

  function detailsFor(el) {
    if (!el) { return null; }
    var d = el.closest ? el.closest("details") : null;
    if (d) { return d; }
    // a label written before a directive becomes an empty target just before it
    var n = el.nextElementSibling;
    while (n && n.tagName === "SPAN" && !n.textContent.trim()) { n = n.nextElementSibling; }
    if (n && n.tagName === "DETAILS") { return n; }
    if (n && n.querySelector && n.firstElementChild && n.firstElementChild.tagName === "DETAILS") {
      return n.firstElementChild;
    }
    return null;
  }

  function targetOf(hash) {
    if (!hash || hash.length < 2) { return null; }
    var id = decodeURIComponent(hash.slice(1));
    return document.getElementById(id);
  }

  function openTarget(hash, scroll) {
    var el = targetOf(hash);
    var d = detailsFor(el);
    var opened = false;
    while (d) {
      if (!d.open) { d.open = true; opened = true; }
      d = d.parentElement ? d.parentElement.closest("details") : null;
    }
    if (el && (opened || scroll)) { el.scrollIntoView({block: "start"}); }
    return el;
  }

  function claimBlocks() {
    var out = [];
    var els = document.querySelectorAll("article.bd-article [id^='claim-']");
    for (var i = 0; i < els.length; i++) {
      var d = detailsFor(els[i]);
      if (!d) { continue; }
      var s = d.querySelector("summary");
      var text = s ? s.textContent.replace(/\s+/g, " ").trim() : els[i].id;
      out.push({id: els[i].id, text: text, el: els[i]});
    }
    return out;
  }

  function addClaimsToContents() {
    var nav = document.querySelector("nav.page-toc, #pst-page-toc-nav");
    if (!nav) { return; }
    var blocks = claimBlocks();
    for (var i = 0; i < blocks.length; i++) {
      var b = blocks[i];
      if (nav.querySelector("a[href='#" + b.id + "']")) { continue; }
      var sec = b.el.closest("section[id]");
      var parentLink = null;
      while (sec && !parentLink) {
        parentLink = nav.querySelector("a[href='#" + sec.id + "']");
        sec = sec.parentElement ? sec.parentElement.closest("section[id]") : null;
      }
      var li = parentLink ? parentLink.closest("li") : null;
      var ul = li ? li.querySelector(":scope > ul.wmr-claims") : nav.querySelector("ul.wmr-claims");
      if (!ul) {
        ul = document.createElement("ul");
        ul.className = "nav section-nav flex-column wmr-claims";
        (li || nav.querySelector("ul") || nav).appendChild(ul);
      }
      var item = document.createElement("li");
      item.className = "toc-h4 nav-item toc-entry";
      var a = document.createElement("a");
      a.className = "reference internal nav-link";
      a.href = "#" + b.id;
      a.textContent = b.text;
      item.appendChild(a);
      ul.appendChild(item);
    }
  }

  var sidebars = [];
  var wide = [];
  var pending = false;

  function boxesMeet(a, b) {
    return a.right > b.left + 1 && a.left < b.right - 1 &&
           a.bottom > b.top + 1 && a.top < b.bottom - 1;
  }

  function updateYield() {
    pending = false;
    var rects = wide.map(function (f) { return f.getBoundingClientRect(); });
    sidebars.forEach(function (side) {
      var box = side.getBoundingClientRect();
      var meet = false;
      if (box.width > 0 && box.height > 0 && getComputedStyle(side).display !== "none" &&
          window.matchMedia("(min-width: 1200px)").matches) {
        for (var i = 0; i < rects.length && !meet; i++) { meet = boxesMeet(rects[i], box); }
      }
      side.classList.toggle("wmr-yield", meet);
    });
  }

  function schedule() {
    if (!pending) { pending = true; window.requestAnimationFrame(updateYield); }
  }

  /* exposed for the browser test (tests/test_browser.py), which scrolls the page and asks
     for the decision synchronously */
  window.wmrUpdateYield = updateYield;

  function init() {
    sidebars = Array.prototype.slice.call(
      document.querySelectorAll(".bd-sidebar-secondary, .bd-sidebar-primary"));
    wide = Array.prototype.slice.call(document.querySelectorAll("article.bd-article figure.wmr-wide"));
    addClaimsToContents();
    openTarget(window.location.hash, false);
    window.addEventListener("hashchange", function () { openTarget(window.location.hash, true); });
    document.addEventListener("click", function (ev) {
      var a = ev.target && ev.target.closest ? ev.target.closest("a[href*='#']") : null;
      if (!a || a.origin !== window.location.origin || a.pathname !== window.location.pathname) {
        return;
      }
      if (a.hash === window.location.hash) { openTarget(a.hash, true); }
      else { setTimeout(function () { openTarget(a.hash, true); }, 0); }
    });
    window.addEventListener("scroll", schedule, {passive: true});
    window.addEventListener("resize", schedule);
    updateYield();
  }

  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", init);
  } else { init(); }
  // images load after DOMContentLoaded and move the figures: decide again
  window.addEventListener("load", function () {
    openTarget(window.location.hash, !!window.location.hash);
    updateYield();
  });
})();

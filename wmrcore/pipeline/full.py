"""Full-size reference results: the studies whose claims need the paper's sizes.

The notebooks run at reduced default sizes (≤ 20 s each) so that ``make book`` and the
tests stay quick. Where the paper's sizes or the book's own text need more — the MCE's
repeatability, the maps, the order study, the Theorem 1 check — the full-size parameter
files ``notebooks/params/<name>.full.yaml`` are run once, as reruns of that one notebook,
into ``data/results/full/<name>/`` (``data/`` result files with their provenance,
``figures/``, ``generated/`` snippets, the executed ``notebooks/`` copy), and committed.

``make book`` reuses what is committed: before the build, :func:`write_book_snippets`
writes for each of their figures ``book/generated/full_<figure stem>.md`` — the
full-size figure (copied to ``book/figures/full/``) with its provenance where the full
run exists, otherwise a sentence saying the figure above is of a reduced run and naming
the file and command for the full one. ``make book-full`` (``python -m
wmrcore.pipeline.full``) recomputes them one at a time (the caller runs it niced),
leaving out those marked over the time budget.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .. import paths, store

__all__ = ["FullStudy", "FULL_STUDIES", "FULL_DIR", "full_dir", "has_full",
           "write_book_snippets", "run_full", "main"]

FULL_DIR = paths.RESULTS / "full"


@dataclass(frozen=True)
class FullStudy:
    """One study with a full-size parameter file: the notebook, its figures in the book,
    what the reduced default run and the full run are (for the label), the generated
    snippets of the full run shown below its last figure, and why the full run is not
    committed where it is not (``skipped``: over the time budget on the reference
    machine; ``make book-full`` leaves such a study out unless it is named)."""

    name: str
    figures: tuple[str, ...]
    reduced: str
    full: str
    skipped: str = ""
    tables: tuple[str, ...] = ()

    @property
    def params(self) -> Path:
        return paths.REPO_ROOT / "notebooks" / "params" / f"{self.name}.full.yaml"


#: the studies whose figures the book shows at full size where the full run exists
FULL_STUDIES: tuple[FullStudy, ...] = (
    FullStudy("mce_repeatability", ("ext_mce_repeatability.png",),
              "10 repetitions of the MCE, C1–C3", "100 repetitions, C1–C6",
              tables=("mce_repeatability.md",)),
    FullStudy("mce_theorem1", ("ext_mce_theorem1.png",),
              "60 repetitions of N = 656 and a 10,000-trial reference sample",
              "1,000 repetitions and a 200,000-trial reference sample",
              tables=("mce_theorem1.md",)),
    FullStudy("study_order_n", ("ext_order_n_cost.png",),
              "20 common gain draws, two start headings", "500 draws, six start headings",
              tables=("study_order_n.md",)),
    FullStudy("map_limit_cycle", ("ext_map_limit_cycle_labels.png",
                                  "ext_map_limit_cycle_onset.png",
                                  "ext_map_limit_cycle_mce.png"),
              "a 7 × 6 grid and 200 MCE trials per limit",
              "a 14 × 11 grid and 1,000 MCE trials per limit",
              tables=("map_limit_cycle.md",)),
    FullStudy("map_mce_grid", ("ext_map_mce_grid_minima.png", "ext_map_mce_grid_table1.png"),
              "100 trials per controller and cell, two plants",
              "1,000 trials per controller and cell, four plants",
              tables=("map_mce_grid.md",)),
    FullStudy("map_c4", ("ext_map_c4_costs.png",),
              "200 re-tuning MCE trials per variant, 2 RK4 substeps",
              "1,000 trials per variant, 4 substeps", tables=("map_c4.md",)),
    FullStudy("robot_model", ("ext_ekf_nees_consistency.png",),
              "5 groups of 100 runs per setting", "20 groups of 100 runs per setting",
              tables=("ekf_consistency.md",)),
    FullStudy("study_fold", ("ext_fold_root_choice.png",),
              "13 start headings", "49 start headings", tables=("study_fold.md",)),
    FullStudy("study_sensitivity", ("ext_sensitivity_orderings.png",),
              "one axis at a time around the base case", "the full factorial design",
              tables=("study_sensitivity.md",)),
    FullStudy("mce_optimum_gap", ("ext_mce_optimum_gap.png",),
              "C1–C3, 12 local iterations, a population of 200",
              "C1–C6, 60 local iterations, a population of 100",
              tables=("mce_optimum_gap.md",)),
    FullStudy("study_why_c3", ("ext_why_c3_approach.png",),
              "4 odometry-noise members, C1 and C3, the 1.5 m circle, no physics robot",
              "20 members, C1, C2, C3 and C6, the three circles, the physics robot"),
)


def full_dir(name: str) -> Path:
    """The committed full-size run of ``name``."""
    return FULL_DIR / name


def has_full(study: FullStudy, figure: str | None = None) -> bool:
    """True when the full run of ``study`` is committed (its figure, or its first, exists)."""
    return (full_dir(study.name) / "figures" / (figure or study.figures[0])).is_file()


def _provenance_line(study: FullStudy) -> str:
    recs = sorted((full_dir(study.name) / "data").glob("*.provenance.json"))
    if not recs:
        return ""
    rec = json.loads(recs[0].read_text(encoding="utf-8"))
    rev = str(rec.get("git_revision") or rec.get("git", "") or "")[:7]
    date = str(rec.get("date") or rec.get("created") or "")[:10]
    bits = [b for b in (f"git revision {rev}" if rev else "", date) if b]
    return f" ({', '.join(bits)})" if bits else ""


def snippet(study: FullStudy, figure: str) -> str:
    """The Markdown the chapter includes below the reduced ``figure`` of ``study``."""
    cmd = (f"`python -m wmrcore reproduce -f notebooks/params/{study.name}.full.yaml "
           f"--only {study.name} --out data/results/full/{study.name}`")
    if not has_full(study, figure):
        how = (f"computed by {cmd}. {study.skipped}" if study.skipped
               else f"computed by `make book-full` or {cmd}.")
        return (f"*Reduced size.* The figure above is of the default run ({study.reduced}); "
                f"the full-size run ({study.full}) is `notebooks/params/{study.name}"
                f".full.yaml`, {how}\n")
    rel = f"figures/full/{study.name}/{figure}"
    text = (f"*Reduced size above:* the figure above is of the default run "
            f"({study.reduced}); the same study at full size follows.\n\n"
            f"```{{figure}} {rel}\n\n**Full size** — "
            f"`notebooks/params/{study.name}.full.yaml` ({study.full}), the committed "
            f"reference result in `data/results/full/{study.name}/`"
            f"{_provenance_line(study)}; recomputed by `make book-full` or {cmd}.\n```\n")
    if figure == study.figures[-1]:
        for t in study.tables:
            src = full_dir(study.name) / "generated" / t
            if src.is_file():
                text += ("\nThe full-size run's generated text "
                         f"(`data/results/full/{study.name}/generated/{t}`):\n\n"
                         + src.read_text(encoding="utf-8"))
    return text


def write_book_snippets(book: Path = paths.BOOK) -> list[Path]:
    """Copy the committed full-size figures into ``book/figures/full/`` and write
    ``book/generated/full_<figure stem>.md`` for every figure of every study; returns the
    snippets."""
    written = []
    for st in FULL_STUDIES:
        for fig in st.figures:
            if has_full(st, fig):
                dst = book / "figures" / "full" / st.name / fig
                dst.parent.mkdir(parents=True, exist_ok=True)
                src = full_dir(st.name) / "figures" / fig
                if not (dst.is_file() and dst.read_bytes() == src.read_bytes()):
                    shutil.copyfile(src, dst)
            target = book / "generated" / f"full_{Path(fig).stem}.md"
            text = snippet(st, fig)
            if not (target.is_file() and target.read_text(encoding="utf-8") == text):
                store.atomic_write_text(target, text)
            written.append(target)
    return written


def run_full(names: list[str] | None = None, budget_min: float = 15.0,
             out: Callable[[str], None] = print) -> int:
    """Recompute the full-size runs one at a time: ``names``, or every study not marked
    ``skipped`` (over the budget on the reference machine); no further run is started
    once one has exceeded ``budget_min``. Returns 0 when every started run succeeded."""
    from . import reproduce

    chosen = [s for s in FULL_STUDIES
              if (names is None and not s.skipped) or (names is not None and s.name in names)]
    status = 0
    for st in chosen:
        t0 = time.perf_counter()
        out(f"full size: {st.name} ({st.full})")
        rc = reproduce(only=[st.name], params_file=str(st.params),
                       out_dir=str(full_dir(st.name)), jobs=1, out=out)
        dt = (time.perf_counter() - t0) / 60
        out(f"full size: {st.name} {'done' if rc == 0 else 'FAILED'} ({dt:.1f} min)")
        status = status or rc
        if dt > budget_min:
            out(f"full size: over the {budget_min:g} min budget; stopping here")
            break
    return status


def main(argv: list[str] | None = None) -> int:
    """``python -m wmrcore.pipeline.full [--only NAME ...] [--budget-min M]``."""
    p = argparse.ArgumentParser(prog="python -m wmrcore.pipeline.full",
                                description="Recompute the full-size reference results "
                                "into data/results/full/ (example: --only mce_theorem1).")
    p.add_argument("--only", action="append", metavar="NAME",
                   choices=[s.name for s in FULL_STUDIES])
    p.add_argument("--budget-min", type=float, default=15.0, metavar="M")
    a = p.parse_args(argv)
    if not a.budget_min > 0:
        p.error("--budget-min must be > 0 (minutes)")
    return run_full(a.only, a.budget_min)


if __name__ == "__main__":
    from .. import numerics

    numerics.ensure()       # the full runs' numbers at the numeric pin, however started
    sys.exit(main())

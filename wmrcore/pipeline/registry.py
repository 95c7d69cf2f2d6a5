"""What every notebook reads and writes: the task graph of the pipeline.

One :class:`NotebookSpec` per notebook in :data:`REGISTRY`.  ``reads`` and ``writes`` are
result-file names in a run's data folder (``data/results`` for the reference run,
``runs/<name>/data`` for a rerun); ``figures`` are file names in the figure folder,
``snippets`` Markdown files in the snippet folder (``book/generated``).  A notebook's
**upstream** are the producers of its reads; its **downstream** every notebook that
reads (directly or through others) what it writes.

Adding a notebook is one entry here (and, for a new parameter name, one rule in
:mod:`wmrcore.pipeline.rules`); ``tests/test_pipeline_registry.py`` checks every entry
against the notebook's source and, for a cheap notebook, against what a run writes.
"""

from __future__ import annotations

import ast
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from .. import paths

__all__ = ["NotebookSpec", "REGISTRY", "Registry", "default_registry",
           "declared_parameters"]


@dataclass(frozen=True)
class NotebookSpec:
    """The declared inputs and outputs of one notebook.

    Attributes
    ----------
    name : str
        Notebook stem (``notebooks/NAME.ipynb``).
    reads : tuple of str
        Result files it reads from the data folder (resolved by
        :meth:`wmrcore.paths.Outputs.input`: the run's own file, else the reference).
    writes : tuple of str
        Result files it writes to the data folder (each with its provenance record).
    figures : tuple of str
        Figure files it writes (``figNN_…`` for the paper's figures, ``ext_…`` beyond).
    snippets : tuple of str
        Generated Markdown snippets the book includes.
    paper : tuple of str
        The paper's figures and tables it regenerates, e.g. ``("Fig. 7", "Fig. 8")``.
    chapter : str
        The book chapter (``book/CHAPTER.md``) that shows its results.
    params_file : str or None
        Full-size parameter set, repository-relative (``notebooks/params/….yaml``).
    """

    name: str
    reads: tuple[str, ...] = ()
    writes: tuple[str, ...] = ()
    figures: tuple[str, ...] = ()
    snippets: tuple[str, ...] = ()
    paper: tuple[str, ...] = ()
    chapter: str = ""
    params_file: str | None = None

    def outputs(self) -> tuple[str, ...]:
        """Every declared output as ``data/X``, ``figures/X``, ``generated/X``."""
        return (tuple(f"data/{w}" for w in self.writes)
                + tuple(f"figures/{f}" for f in self.figures)
                + tuple(f"generated/{s}" for s in self.snippets))


def _full(name: str) -> str:
    return f"notebooks/params/{name}.full.yaml"


#: Every notebook of the pipeline, in the order the book's appendix lists them.
REGISTRY: tuple[NotebookSpec, ...] = (
    NotebookSpec(
        "robot_model", writes=("ekf_consistency.json",),
        figures=("fig06_robot_model.png", "ext_ekf_nees_consistency.png"),
        snippets=("robot_model_run.md", "ekf_consistency.md"),
        paper=("Fig. 6",), chapter="robot_model", params_file=_full("robot_model")),
    NotebookSpec(
        "robot_physics",
        writes=("robot_physics_chi.csv", "robot_physics_steps.csv",
                "robot_physics_summary.json"),
        figures=("ext_robot_physics_chi.png",),
        snippets=("robot_physics_chi.md", "robot_physics_steps.md",
                  "robot_physics_summary.md"),
        chapter="robot_model", params_file=_full("robot_physics")),
    NotebookSpec(
        "fig02-05_monte_carlo",
        writes=("mce_paper.csv", "mce_best.json", "mce_paper_summary.json",
                "mce_paper_chaos.csv"),
        figures=("fig02_mce_costs_c1.png", "fig03_mce_costs_c2.png",
                 "fig04_mce_costs_c3.png", "fig05_mce_min_cost.png"),
        snippets=("table1.md", "mce_findings.md", "mce_chaos.md"),
        paper=("Fig. 2", "Fig. 3", "Fig. 4", "Fig. 5", "Table 1"), chapter="monte_carlo",
        params_file=_full("fig02-05_monte_carlo")),
    NotebookSpec(
        "mce_repeatability",
        writes=("mce_repeatability.csv", "mce_repeatability_summary.json"),
        figures=("ext_mce_repeatability.png",), snippets=("mce_repeatability.md",),
        chapter="monte_carlo", params_file=_full("mce_repeatability")),
    NotebookSpec(
        "mce_optimum_gap", writes=("mce_optimum_gap.csv",),
        figures=("ext_mce_optimum_gap.png",), snippets=("mce_optimum_gap.md",),
        chapter="monte_carlo", params_file=_full("mce_optimum_gap")),
    NotebookSpec(
        "mce_theorem1", writes=("mce_theorem1.csv", "mce_theorem1_summary.json"),
        figures=("ext_mce_theorem1.png",),
        snippets=("mce_sample_sizes.md", "mce_theorem1.md"),
        chapter="monte_carlo", params_file=_full("mce_theorem1")),
    NotebookSpec(
        "tab2_controllers", snippets=("table2.md",), paper=("Table 2",),
        chapter="model_controllers"),
    NotebookSpec(
        "convergence", writes=("convergence.json",),
        figures=("ext_convergence_heading.png", "ext_perturbation_order.png",
                 "ext_convergence_bounds.png"),
        snippets=("convergence.md",), chapter="convergence"),
    NotebookSpec(
        "fig07-10_sinusoid", reads=("mce_best.json",),
        writes=("experiment_costs_sinusoid.csv",),
        figures=("fig07_sinusoid_paths.png", "fig08_sinusoid_cost.png",
                 "fig09_sinusoid_ex.png", "fig10_sinusoid_ey.png"),
        snippets=("sinusoid_costs.md", "sinusoid_steady_state.md", "sinusoid_effort.md",
                  "sinusoid_headline.md", "sinusoid_figures.md"),
        paper=("Fig. 7", "Fig. 8", "Fig. 9", "Fig. 10"), chapter="experiments",
        params_file="notebooks/params/experiments.kinematic.yaml"),
    NotebookSpec(
        "fig11-14_curvature", reads=("mce_best.json",),
        writes=("experiment_costs_curvature.csv",),
        figures=("fig11_curvature_paths.png", "fig12_curvature_ex.png",
                 "fig13_curvature_ey.png", "fig14_curvature_cost.png"),
        snippets=("curvature_costs.md", "curvature_steady_state.md", "curvature_effort.md",
                  "curvature_headline.md", "curvature_figures.md"),
        paper=("Fig. 11", "Fig. 12", "Fig. 13", "Fig. 14"), chapter="experiments",
        params_file="notebooks/params/experiments.kinematic.yaml"),
    NotebookSpec(
        "map_limit_cycle", writes=("map_limit_cycle.json",),
        figures=("ext_map_limit_cycle_labels.png", "ext_map_limit_cycle_onset.png",
                 "ext_map_limit_cycle_mce.png"),
        snippets=("map_limit_cycle.md",), chapter="maps",
        params_file=_full("map_limit_cycle")),
    NotebookSpec(
        "map_c4", reads=("mce_best.json",), writes=("map_c4.json",),
        figures=("ext_map_c4_costs.png",),
        snippets=("map_c4.md",), chapter="maps", params_file=_full("map_c4")),
    NotebookSpec(
        "map_mce_grid", reads=("mce_paper_summary.json",), writes=("map_mce_grid.json",),
        figures=("ext_map_mce_grid_minima.png", "ext_map_mce_grid_table1.png"),
        snippets=("map_mce_grid.md", "map_mce_grid_vs_mce.md"), chapter="maps",
        params_file=_full("map_mce_grid")),
    NotebookSpec(
        "study_fold", writes=("study_fold.json",), figures=("ext_fold_root_choice.png",),
        snippets=("study_fold.md",), chapter="studies", params_file=_full("study_fold")),
    NotebookSpec(
        "study_order_n", writes=("study_order_n.json",), figures=("ext_order_n_cost.png",),
        snippets=("study_order_n.md",), chapter="studies",
        params_file=_full("study_order_n")),
    NotebookSpec(
        "study_psi_dot", writes=("study_psi_dot.json",),
        figures=("ext_psi_dot_rate_command.png",), snippets=("study_psi_dot.md",),
        chapter="studies"),
    NotebookSpec(
        "study_sensitivity", reads=("mce_best.json",), writes=("study_sensitivity.json",),
        figures=("ext_sensitivity_orderings.png",), snippets=("study_sensitivity.md",),
        chapter="studies", params_file=_full("study_sensitivity")),
    NotebookSpec(
        "claims",
        reads=("mce_best.json", "mce_paper.csv", "mce_paper_summary.json",
               "mce_repeatability.csv", "mce_repeatability_summary.json", "convergence.json",
               "experiment_costs_sinusoid.csv", "experiment_costs_curvature.csv",
               "map_physics.json"),
        writes=("convergence_exponential.json", "claims.json", "claims_sensitivity.json"),
        snippets=("verdict_counts.md", "verdict_summary.md", "claims_compact.md",
                  "claims_moves.md", "claims_erratum.md", "claims_details.md",
                  "claims_criteria_v3.md",
                  "claims_criteria_v2.md", "claims_sensitivity.md", "claims_sensitivity_v2.md",
                  "claims_criteria.md",
                  "claims_table.md", "open_quantities.md"),
        chapter="reproduction", params_file=_full("claims")),
    NotebookSpec(
        "page_one",
        reads=("claims.json", "experiment_costs_sinusoid.csv", "experiment_costs_curvature.csv"),
        figures=("ext_forest_sinusoid.png", "ext_forest_curvature.png", "ext_forest_mce.png"),
        snippets=("page_one_finding.md", "page_one_claims.md"), chapter="reproduction"),
    NotebookSpec(
        "map_physics", reads=("mce_best.json", "experiment_costs_sinusoid.csv",
                              "experiment_costs_curvature.csv"), writes=("map_physics.json",),
        figures=("ext_map_physics_verdicts.png",),
        snippets=("map_physics.md", "claims_physics.md"), chapter="maps",
        params_file=_full("map_physics")),
    NotebookSpec(
        "study_why_c3",
        reads=("mce_best.json", "map_mce_grid.json", "map_c4.json",
               "experiment_costs_sinusoid.csv"),
        writes=("study_why_c3.json",), figures=("ext_why_c3_approach.png",),
        snippets=("why_c3_answer.md", "why_c3_sinusoid.md", "why_c3_curvature.md",
                  "why_c3_accrual.md", "why_c3_pairs.md", "why_c3_c2.md", "why_c3_c4.md"),
        chapter="why_c3", params_file=_full("study_why_c3")),
    NotebookSpec(
        "tutorial_own_controller",
        figures=("ext_own_sinusoid_paths.png", "ext_own_sinusoid_cost.png",
                 "ext_own_curvature_paths.png", "ext_own_curvature_cost.png"),
        snippets=("own_controller_comparison.md",), chapter="own_controller"),
    NotebookSpec(
        "animation_sinusoid", reads=("mce_best.json",),
        figures=("ext_sinusoid_animation.html",), chapter="experiments"),
)


class Registry:
    """A set of :class:`NotebookSpec` with the graph queries of the pipeline.

    Parameters
    ----------
    specs : iterable of NotebookSpec
        Distinct names; a result file has at most one producer.

    Raises
    ------
    ValueError
        On a repeated name, a file written by two notebooks, or a cycle.
    """

    def __init__(self, specs: Iterable[NotebookSpec]) -> None:
        self.specs: dict[str, NotebookSpec] = {}
        self.producer: dict[str, str] = {}
        for s in specs:
            if s.name in self.specs:
                raise ValueError(f"notebook {s.name!r} is registered twice")
            self.specs[s.name] = s
            for w in s.writes:
                if w in self.producer:
                    raise ValueError(f"result file {w!r} is written by both "
                                     f"{self.producer[w]!r} and {s.name!r}")
                self.producer[w] = s.name
        self._order = self._topological()

    # ------------------------------------------------------------ queries
    def __getitem__(self, name: str) -> NotebookSpec:
        return self.specs[name]

    def __contains__(self, name: object) -> bool:
        return name in self.specs

    def __iter__(self):
        return iter(self.specs.values())

    def __len__(self) -> int:
        return len(self.specs)

    @property
    def names(self) -> list[str]:
        """Notebook names in dependency order (producers first, ties in registry order)."""
        return list(self._order)

    def upstream(self, name: str) -> list[str]:
        """The producers of ``name``'s reads (direct upstream), in dependency order."""
        ups = {self.producer[r] for r in self.specs[name].reads if r in self.producer}
        return [n for n in self._order if n in ups]

    def downstream(self, names: Iterable[str]) -> list[str]:
        """``names`` and every notebook that reads, directly or through others, what they
        write — in dependency order."""
        todo = set(names)
        unknown = todo - set(self.specs)
        if unknown:
            raise KeyError(f"unknown notebook(s) {', '.join(sorted(unknown))}")
        out = set(todo)
        changed = True
        while changed:
            changed = False
            for s in self.specs.values():
                if s.name not in out and any(u in out for u in self.upstream(s.name)):
                    out.add(s.name)
                    changed = True
        return [n for n in self._order if n in out]

    def stage(self, name: str) -> int:
        """Depth in the graph: 0 without upstream, else 1 + the deepest upstream's."""
        ups = self.upstream(name)
        return 0 if not ups else 1 + max(self.stage(u) for u in ups)

    def declaring(self, parameter: str, notebooks_dir: Path = paths.NOTEBOOKS) -> list[str]:
        """Registered notebooks (present in ``notebooks_dir``) whose ``parameters`` cell
        declares ``parameter``, in dependency order."""
        return [n for n in self.present(notebooks_dir)
                if parameter in declared_parameters(notebooks_dir / f"{n}.ipynb")]

    def present(self, notebooks_dir: Path = paths.NOTEBOOKS) -> list[str]:
        """Registered notebooks that exist in ``notebooks_dir``, in dependency order."""
        return [n for n in self._order if (notebooks_dir / f"{n}.ipynb").is_file()]

    def unregistered(self, notebooks_dir: Path = paths.NOTEBOOKS) -> list[str]:
        """Notebooks in ``notebooks_dir`` the registry does not know (they are not run)."""
        return sorted(p.stem for p in notebooks_dir.glob("*.ipynb") if p.stem not in self)

    # ------------------------------------------------------------ internals
    def _topological(self) -> list[str]:
        order: list[str] = []
        state: dict[str, int] = {}

        def visit(n: str, chain: tuple[str, ...]) -> None:
            if state.get(n) == 2:
                return
            if state.get(n) == 1:
                raise ValueError("cycle in the notebook graph: " + " -> ".join((*chain, n)))
            state[n] = 1
            for r in self.specs[n].reads:
                p = self.producer.get(r)
                if p is not None and p != n:
                    visit(p, (*chain, n))
            state[n] = 2
            order.append(n)

        for n in self.specs:
            visit(n, ())
        return order


def default_registry() -> Registry:
    """The :class:`Registry` of :data:`REGISTRY`."""
    return Registry(REGISTRY)


def declared_parameters(path: Path) -> dict[str, str]:
    """Names assigned in a notebook's ``parameters``-tagged cell, with their source text.

    Parameters
    ----------
    path : pathlib.Path
        A ``.ipynb`` file.

    Returns
    -------
    dict
        ``{name: default expression as written}`` (papermill's convention: top-level
        assignments of the first cell tagged ``parameters``); empty without such a cell.
    """
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    for cell in nb.get("cells", []):
        if cell.get("cell_type") == "code" and "parameters" in cell.get(
                "metadata", {}).get("tags", []):
            src = "".join(cell.get("source", ""))
            out: dict[str, str] = {}
            for node in ast.parse(src).body:
                targets: Sequence[ast.expr] = ()
                if isinstance(node, ast.Assign):
                    targets = node.targets
                elif isinstance(node, ast.AnnAssign) and node.value is not None:
                    targets = (node.target,)
                for t in targets:
                    if isinstance(t, ast.Name):
                        out[t.id] = ast.get_source_segment(src, node.value) or ""
            return out
    return {}

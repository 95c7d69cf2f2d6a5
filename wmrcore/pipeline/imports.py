"""The package's import graph, read with :mod:`ast`: what a notebook's code depends on.

A notebook's doit task depends on the modules of ``wmrcore`` its code cells import,
**transitively** (:func:`closure`), and on the package data files those modules read
(:func:`data_files`) — not on the whole package: editing a module re-executes exactly
the notebooks that reach it.  An edge ``A → B`` of the graph (:func:`graph`) is any of

* an ``import`` / ``from … import`` of ``B`` in ``A``, at module level or inside a
  function (``ast.walk`` sees them all; not under ``if TYPE_CHECKING:``, never executed),
  relative imports resolved; ``from P import n`` is an edge to the submodule ``P.n``
  where ``n`` is one;
* a string constant in ``A`` that names ``B`` (``"wmrcore.plants.kinematic"``: the
  plants' registry imports by name, :func:`importlib.import_module`);
* ``B`` a parent package of ``A`` (importing ``wmrcore.x.y`` runs ``wmrcore/x/__init__.py``).

A package data file ``wmrcore/data/F`` belongs to every module with a string constant
containing ``F`` (``DATA_FILE = "data/pioneer.json"``); ``tests/test_pipeline_imports.py``
checks that every data file has a reader.
"""

from __future__ import annotations

import ast
import json
from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

from .. import paths

__all__ = ["module_files", "import_sites", "graph", "closure", "notebook_imports", "data_files",
           "notebook_dependencies"]

PACKAGE = "wmrcore"


def module_files(root: Path = paths.REPO_ROOT) -> dict[str, Path]:
    """Dotted module name → source file, for every module of the package under ``root``."""
    pkg = Path(root) / PACKAGE
    out = {}
    for p in sorted(pkg.rglob("*.py")):
        if "__pycache__" in p.parts:
            continue
        parts = list(p.relative_to(pkg.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = p
    return out


def _resolve(mod: str, is_pkg: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = mod.split(".") if is_pkg else mod.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _type_checking(node: ast.AST) -> bool:
    """``if TYPE_CHECKING:`` (or ``typing.TYPE_CHECKING``): imports for type hints only."""
    t = node.test if isinstance(node, ast.If) else None
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def _walk(tree: ast.AST):
    """:func:`ast.walk` without the bodies of ``if TYPE_CHECKING:`` blocks."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        if _type_checking(node):
            todo.extend(node.orelse)
        else:
            todo.extend(ast.iter_child_nodes(node))


def import_sites(tree: ast.AST, mod: str, is_pkg: bool) -> list[tuple[int, str]]:
    """``(line, dotted name)`` of everything ``tree`` (the code of module ``mod``) may
    import — the edges of the module docstring, before they are filtered by the modules
    that exist; imports under ``if TYPE_CHECKING:`` (never executed) are left out."""
    found: list[tuple[int, str]] = []
    for node in _walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            src = _resolve(mod, is_pkg, node)
            found += [(node.lineno, src)]
            found += [(node.lineno, f"{src}.{a.name}") for a in node.names]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            if node.value.startswith(PACKAGE + "."):
                found.append((node.lineno, node.value.split(":")[0]))
    return [(line, m) for line, m in found if m != mod]


def _imports(tree: ast.AST, mod: str, is_pkg: bool) -> frozenset[str]:
    return frozenset(m for _, m in import_sites(tree, mod, is_pkg))


@lru_cache(maxsize=4096)
def _scan(path: str, mod: str, mtime_ns: int, size: int) -> tuple[frozenset[str],
                                                                  frozenset[str]]:
    """``(names it may import, its string constants)`` of one module file (cached while
    the file is unchanged)."""
    tree = ast.parse(Path(path).read_text(encoding="utf-8"), filename=path)
    consts = frozenset(n.value for n in ast.walk(tree)
                       if isinstance(n, ast.Constant) and isinstance(n.value, str))
    return _imports(tree, mod, Path(path).name == "__init__.py"), consts


def _scanned(mod: str, path: Path) -> tuple[frozenset[str], frozenset[str]]:
    st = path.stat()
    return _scan(str(path), mod, st.st_mtime_ns, st.st_size)


def _parents(mod: str) -> set[str]:
    parts = mod.split(".")
    return {".".join(parts[:k]) for k in range(1, len(parts))}


def graph(root: Path = paths.REPO_ROOT) -> dict[str, frozenset[str]]:
    """Module → the modules it depends on directly (the edges of the module docstring)."""
    files = module_files(root)
    return {mod: frozenset(d for d in (_scanned(mod, path)[0] | _parents(mod)) if d in files)
            for mod, path in files.items()}


def closure(start: Iterable[str], root: Path = paths.REPO_ROOT) -> set[str]:
    """``start`` and every module reachable from it in :func:`graph`."""
    g = graph(root)
    seen: set[str] = set()
    todo = [m for m in start if m in g]
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(g[m] - seen)
    return seen


def notebook_imports(notebook: Path, root: Path = paths.REPO_ROOT) -> set[str]:
    """The package modules a notebook's code cells import (IPython magics and shell lines
    skipped), and their parent packages.

    Raises
    ------
    ValueError
        If a code cell is not valid Python (naming the notebook and the cell).
    """
    nb = json.loads(Path(notebook).read_text(encoding="utf-8"))
    files = module_files(root)
    found: set[str] = set()
    for k, cell in enumerate(c for c in nb.get("cells", []) if c.get("cell_type") == "code"):
        src = cell.get("source", "")
        lines = ("".join(src) if isinstance(src, list) else src).splitlines()
        code = "\n".join("" if ln.lstrip().startswith(("%", "!")) else ln for ln in lines)
        try:
            tree = ast.parse(code)
        except SyntaxError as exc:
            raise ValueError(f"notebook {notebook}: code cell {k} is not valid Python "
                             f"({exc.msg}, line {exc.lineno})") from None
        found |= {m for m in _imports(tree, "__notebook__", False) if m in files}
    return found | {p for m in found for p in _parents(m)}


def data_files(modules: Iterable[str], root: Path = paths.REPO_ROOT) -> list[Path]:
    """The package data files (``wmrcore/data/*``) that ``modules`` read: each whose name
    one of their string constants contains."""
    files = module_files(root)
    data = sorted(p for p in (Path(root) / PACKAGE / "data").glob("*") if p.is_file())
    consts: set[str] = set()
    for m in modules:
        consts |= _scanned(m, files[m])[1]
    return [d for d in data if any(d.name in c for c in consts)]


def notebook_dependencies(notebook: Path, root: Path = paths.REPO_ROOT) -> list[Path]:
    """The package files a notebook's task depends on: the source of every module its
    imports reach (:func:`closure`) and the package data files those read."""
    files = module_files(root)
    mods = closure(notebook_imports(notebook, root), root)
    return sorted({files[m] for m in mods} | set(data_files(mods, root)))

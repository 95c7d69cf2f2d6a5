"""Code of your own, named in text: ``module:Class`` or ``path/to/file.py:Class``.

The command line (``simulate --controller``, ``mce --controllers``, ``simulate
--reference``) and the parameter file of a rerun (``controllers: {C7: mymod:PPose}``)
cannot hold Python objects, so they name a controller (or a reference trajectory) by a
*spec*:

* ``C1`` … ``C6`` — the paper's controllers (:func:`wmrcore.controllers.get`);
* ``module:attr`` — ``attr`` of an importable module (installed, or found from the
  directory the command runs in: that directory is searched first, as ``python -m`` does);
  ``attr`` may be dotted (``pkg.laws:Factory.make``);
* ``path/to/file.py:attr`` — ``attr`` of a Python file, loaded as a module (a relative path
  is taken from the working directory).

``attr`` is a :class:`~wmrcore.controllers.base.Controller` subclass (built with the
options given), a controller instance (used as it is; the simulator deep-copies it), or a
function returning one.  A *label* (``C7`` in ``{C7: mymod:PPose}``) renames the
controller: results, tables and seeds key it by that name.

:func:`reference` does the same for a trajectory (a
:class:`~wmrcore.references.Reference` subclass, instance or factory).

Every failure is a ``ValueError`` of one line naming the spec and what was wrong (module
not found, file missing, attribute missing, an exception inside the user's module, an
object that is not a controller), raised before anything is simulated.
"""

from __future__ import annotations

import copy
import hashlib
import importlib
import importlib.util
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from . import paper as _paper
from . import references as _references
from .controllers.base import Controller
from .errors import one_line

__all__ = ["FORMS", "is_spec", "load_object", "controller", "reference", "canonical",
           "selection", "own_controllers"]

#: How a controller of one's own is written (for error lines and ``--help``).
FORMS = "module:Class or path/to/file.py:Class"

_NAMES: tuple[str, ...] = _paper.CONTROLLERS


def is_spec(text: object) -> bool:
    """True when ``text`` names user code (``module:attr`` or ``file.py:attr``).

    Parameters
    ----------
    text : object
        Anything; only a string holding ``:`` with text on both sides is a spec.

    Returns
    -------
    bool
    """
    if not isinstance(text, str):
        return False
    left, sep, right = text.rpartition(":")
    return bool(sep and left.strip() and right.strip())


def _split(spec: str) -> tuple[str, str]:
    if not is_spec(spec):
        raise ValueError(f"{spec!r} is not {FORMS}")
    left, _, attr = spec.rpartition(":")
    return left.strip(), attr.strip()


def _is_file(left: str) -> bool:
    return left.endswith(".py") or os.sep in left or "/" in left


def _import_file(path: Path, spec: str) -> Any:
    """Load ``path`` as a module (once per absolute path: a second load reuses it)."""
    if not path.is_file():
        raise ValueError(f"{spec!r}: no such file {path}")
    digest = hashlib.sha256(str(path).encode()).hexdigest()[:12]
    name = f"wmrcore_user_{path.stem}_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    ispec = importlib.util.spec_from_file_location(name, path)
    if ispec is None or ispec.loader is None:
        raise ValueError(f"{spec!r}: {path} cannot be loaded as a Python module")
    module = importlib.util.module_from_spec(ispec)
    sys.modules[name] = module
    try:
        ispec.loader.exec_module(module)
    except Exception as exc:
        del sys.modules[name]
        raise ValueError(f"{spec!r}: importing {path} raised {type(exc).__name__}: "
                         f"{one_line(exc)}") from None
    return module


def _import_module(name: str, spec: str) -> Any:
    cwd = os.getcwd()
    if cwd not in sys.path and "" not in sys.path:
        sys.path.insert(0, cwd)   # the working directory first, as `python -m` does
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name and name.startswith(exc.name):
            raise ValueError(f"{spec!r}: no module named {exc.name!r} (not installed, and "
                             f"not found from {cwd}; a controller of your own is "
                             f"{FORMS})") from None
        raise ValueError(f"{spec!r}: importing {name} raised ModuleNotFoundError: "
                         f"{one_line(exc)}") from None
    except Exception as exc:
        raise ValueError(f"{spec!r}: importing {name} raised {type(exc).__name__}: "
                         f"{one_line(exc)}") from None


def load_object(spec: str) -> Any:
    """The object a spec names (``module:attr`` or ``path/to/file.py:attr``).

    Parameters
    ----------
    spec : str
        See the module docstring.

    Returns
    -------
    object

    Raises
    ------
    ValueError
        One line naming the spec: not a spec, module or file not found, an exception
        raised while importing it, no such attribute.
    """
    left, attr = _split(spec)
    if _is_file(left):
        module = _import_file(Path(left).expanduser().resolve(), spec)
    else:
        module = _import_module(left, spec)
    obj: Any = module
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise ValueError(f"{spec!r}: {left} has no attribute {attr!r}") from None
    return obj


def _check_label(label: str) -> str:
    if not isinstance(label, str) or not label.strip() or ":" in label:
        raise ValueError(f"a controller label must be a non-empty name without ':', got "
                         f"{label!r}")
    return label.strip()


def controller(spec: str | Controller, *, label: str | None = None, **options: Any
               ) -> Controller:
    """Build a controller from a paper name, a spec or an instance.

    Parameters
    ----------
    spec : str or Controller
        ``"C1"`` … ``"C6"``, ``"module:attr"``, ``"path/to/file.py:attr"`` (see the module
        docstring) or a :class:`~wmrcore.controllers.base.Controller` instance.
    label : str, optional
        The name the controller goes by (results, tables and seeds key it by this name);
        default its own ``name``.  A paper controller keeps its name.
    **options
        Passed to the class (or the factory); none for an instance.

    Returns
    -------
    Controller
        A new object (an instance given is deep-copied), never shared with the caller.

    Raises
    ------
    ValueError
        On an unknown name, a spec that does not load, an object that is not a
        controller, a bad option or label.
    """
    from .controllers import get

    if isinstance(spec, Controller):
        obj: Any = spec
        where = f"{type(spec).__name__} instance"
    elif isinstance(spec, str) and spec.strip() in _NAMES:
        if label is not None and _check_label(label) != spec.strip():
            raise ValueError(f"the paper's controller {spec.strip()} keeps its name; got "
                             f"the label {label!r}")
        return get(spec.strip(), **options)
    elif is_spec(spec):
        obj = load_object(spec)   # type: ignore[arg-type]
        where = repr(spec)
    else:
        raise ValueError(f"unknown controller {spec!r}; accepted: {', '.join(_NAMES)} or "
                         f"{FORMS}")
    if isinstance(obj, type) and issubclass(obj, Controller):
        try:
            ctrl = obj(**options)
        except TypeError as exc:
            raise ValueError(f"invalid option for controller {where}: {one_line(exc)}"
                             ) from None
    elif isinstance(obj, Controller):
        if options:
            raise ValueError(f"controller {where} is an instance: it takes no options, got "
                             f"{sorted(options)}")
        ctrl = copy.deepcopy(obj)
    elif callable(obj):
        try:
            ctrl = obj(**options)
        except TypeError as exc:
            raise ValueError(f"invalid option for controller {where}: {one_line(exc)}"
                             ) from None
        if not isinstance(ctrl, Controller):
            raise ValueError(f"{where} returned a {type(ctrl).__name__}, not a "
                             "wmrcore.Controller")
    else:
        raise ValueError(f"{where} is a {type(obj).__name__}: expected a wmrcore.Controller "
                         "subclass, instance or factory")
    if label is not None:
        ctrl.name = _check_label(label)   # instance attribute: the class keeps its own
    if not isinstance(ctrl.name, str) or not ctrl.name:
        raise ValueError(f"controller {where} has no name (set the class attribute 'name')")
    return ctrl


def reference(spec: str | _references.Reference, **params: Any) -> _references.Reference:
    """A reference trajectory by name, or of your own by spec.

    Parameters
    ----------
    spec : str or Reference
        A name of :data:`wmrcore.references.NAMES`, a :class:`~wmrcore.references.Reference`
        or a spec naming a Reference subclass, a Reference instance (then no ``params``) or
        a function returning a Reference.
    **params
        Its parameters, checked against its signature (an unknown one is refused with the
        valid ones listed: :func:`wmrcore.references.build`).

    Returns
    -------
    Reference

    Raises
    ------
    ValueError
        One line: unknown name, a spec that does not load, not a reference, a bad
        parameter.
    """
    if isinstance(spec, _references.Reference) or (isinstance(spec, str) and is_spec(spec)):
        obj = spec if isinstance(spec, _references.Reference) else load_object(spec)
        if isinstance(obj, _references.Reference):
            if params:
                raise ValueError(f"reference {spec!r} is an instance: it takes no parameters, "
                                 f"got {sorted(params)}")
            return obj
        if not callable(obj):
            raise ValueError(f"reference {spec!r} is a {type(obj).__name__}: expected a "
                             "Reference subclass, instance or factory")
        ref = _references.build(obj, repr(spec), params)
        if not isinstance(ref, _references.Reference):
            raise ValueError(f"reference {spec!r} returned a {type(ref).__name__}, not a "
                             "wmrcore.references.Reference")
        return ref
    return _references.get(spec, **params)


def canonical(spec: str) -> str:
    """``spec`` with a relative file path made absolute (from the working directory), so
    that another process (a notebook's kernel, elsewhere) loads the same file; paper
    names and module specs are returned unchanged."""
    if not is_spec(spec):
        return spec
    left, attr = _split(spec)
    if not _is_file(left):
        return spec
    return f"{Path(left).expanduser().resolve()}:{attr}"


def selection(value: Sequence[str] | Mapping[str, str] | None,
              default: Sequence[str] = _NAMES) -> list[str | Controller]:
    """The controllers a notebook parameter ``controllers`` names, loaded.

    Parameters
    ----------
    value : list, mapping or None
        ``None``: ``default``.  A list: exactly these — paper names (kept as names, so a
        paper controller runs exactly as before) and specs.  A mapping ``{label: spec}``:
        ``default`` **and** these controllers of one's own, each under its label
        (``{C7: mymod:PPose}``); an entry ``{C3: C3}`` is allowed and adds nothing.
    default : sequence of str
        The notebook's own controllers.

    Returns
    -------
    list of str or Controller
        Paper controllers as names, the others as (labelled) instances; no name twice.

    Raises
    ------
    ValueError
        On a spec that does not load, a label of a paper controller given another spec, or
        a name that appears twice.
    """
    if value is None:
        out: list[str | Controller] = list(default)
    elif isinstance(value, Mapping):
        out = list(default)
        for label, spec in value.items():
            lab = _check_label(label)
            if lab in _NAMES:
                if str(spec).strip() != lab:
                    raise ValueError(f"controllers: {lab} is the paper's controller; give "
                                     f"your own another label (e.g. C7), got {lab}: {spec}")
                if lab not in out:
                    out.append(lab)
                continue
            out.append(controller(spec, label=lab))
    elif isinstance(value, (str, bytes)):
        raise ValueError(f"controllers must be a list or a mapping {{label: spec}}, got "
                         f"{value!r}")
    else:
        out = [s.strip() if isinstance(s, str) and s.strip() in _NAMES else controller(s)
               for s in value]
    names = [c if isinstance(c, str) else c.name for c in out]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"controllers: the name(s) {', '.join(twice)} appear twice (give "
                         "each controller of your own its own label)")
    return out


def own_controllers(chosen: Sequence[str | Controller]) -> dict[str, dict[str, Any]]:
    """The controllers of one's own in a :func:`selection`, for a provenance record.

    Returns
    -------
    dict
        ``{label: {"class": "module.QualName", "options": {...}}}``; empty when every
        controller is the paper's (so a default run's record does not change).
    """
    return {c.name: {"class": f"{type(c).__module__}.{type(c).__qualname__}",
                     "options": c.options()}
            for c in chosen if not isinstance(c, str)}

"""The layers stay layers: no import circles, no private names across modules, and a
public API whose every type is exported (docs/develop.md, "Import rules").

The import graph is read from the source with ``ast``, so it sees the imports inside
functions and methods too (``vibiso.solve_modes(System)`` importing the engine), which a graph of
``sys.modules`` after ``import vibiso`` would miss.  Imports under ``if TYPE_CHECKING:``
are left out: they never run.
"""

from __future__ import annotations

import ast
import dataclasses
import functools
import importlib
import inspect
import itertools
import re
import sys
import types
import typing
from collections.abc import Iterator, Mapping
from pathlib import Path

import pytest

import vibiso

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "vibiso"


# --------------------------------------------------------------------------------------
# The import graph
# --------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Import:
    """One import statement's view of one vibiso module."""

    target: str             # the module whose code the statement runs (a package: its __init__)
    names: tuple[str, ...]  # the names taken from it (``from target import names``); () for import
    line: int


def module_names(root: Path, package: str) -> dict[str, Path]:
    """Every module of the package under ``root``: dotted name -> file."""
    modules = {}
    for path in sorted(root.rglob("*.py")):
        parts = [package, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


@functools.lru_cache(maxsize=256)
def parse(path: Path) -> ast.Module:
    """A module's syntax tree, parsed once per test session (the trees are not modified)."""
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _run_time_nodes(tree: ast.AST) -> Iterator[ast.AST]:
    """Every node that can run: all of them but the bodies of ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)  # the else branch does run
            continue
        stack.extend(ast.iter_child_nodes(node))


def imports_of(source: str | ast.AST, module: str, is_package: bool, known: set[str],
               package: str = "vibiso") -> list[Import]:
    """The run-time imports of ``package`` modules in one module's source (or in one
    node of its tree).

    Relative imports are resolved against ``module``.  ``from a import b`` where ``a.b``
    is a module imports ``a.b`` (and runs ``a``'s ``__init__``); ``import a.b.c`` runs
    ``a.b.c``; ``from a import b`` takes the edge to ``a`` too only for names that are
    not submodules (those come from ``a/__init__``).  Parent packages that Python runs
    on the way are not edges: a package's ``__init__`` importing its own submodules is
    the ordinary re-export, and counting the way back up would make every re-exporting
    package a circle.
    """
    found = []
    here = module if is_package else module.rpartition(".")[0]
    tree = ast.parse(source) if isinstance(source, str) else source
    for node in _run_time_nodes(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == package or alias.name.startswith(package + "."):
                    found.append(Import(alias.name, (), node.lineno))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = here.split(".")
                if node.level > 1:
                    base_parts = base_parts[: len(base_parts) - (node.level - 1)]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            if base != package and not base.startswith(package + "."):
                continue
            names = tuple(alias.name for alias in node.names)
            submodules = [n for n in names if f"{base}.{n}" in known]
            attributes = tuple(n for n in names if n not in submodules)
            if attributes:  # names defined by the module (a package: by its __init__)
                found.append(Import(base, attributes, node.lineno))
            found.extend(Import(f"{base}.{n}", (), node.lineno) for n in submodules)
    return [imp for imp in found if imp.target != module]


def module_graph(root: Path, package: str) -> dict[str, dict[str, list[str]]]:
    """module -> {imported module -> ["file:line", ...]} over the package's run-time imports."""
    modules = module_names(root, package)
    known = set(modules)
    graph: dict[str, dict[str, list[str]]] = {name: {} for name in modules}
    for name, path in modules.items():
        where = path.relative_to(root.parent)
        for imp in imports_of(parse(path), name,
                              path.name == "__init__.py", known, package):
            graph[name].setdefault(imp.target, []).append(f"{where}:{imp.line}")
    return graph


def find_cycle(graph: Mapping[str, typing.Iterable[str]]) -> list[str] | None:
    """One cycle of the directed graph as [a, b, ..., a], or None if there is none."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return [*path[path.index(nxt):], nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for start in sorted(graph):
        if start not in state and (cycle := visit(start)):
            return cycle
    return None


def reachable(graph: Mapping[str, typing.Iterable[str]], start: str) -> set[str]:
    """Every node a path from ``start`` reaches."""
    seen: set[str] = set()
    todo = [start]
    while todo:
        for nxt in graph.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def _describe(cycle: list[str], graph: Mapping[str, Mapping[str, list[str]]]) -> str:
    return "\n".join(f"  {a} -> {b}   ({', '.join(graph[a][b])})"
                     for a, b in itertools.pairwise(cycle))


# The import circles allowed, each by its closing edge, so that any new circle fails.
KNOWN_CYCLE_EDGES: frozenset[tuple[str, str]] = frozenset({
    # empty: the foundation models became one module each and no longer import back
})


@pytest.fixture(scope="module")
def graph() -> dict[str, dict[str, list[str]]]:
    return module_graph(SRC, "vibiso")


def test_no_import_cycles(graph):
    """No module imports, at run time and however indirectly, a module that imports it."""
    pruned = {a: {b for b in targets if (a, b) not in KNOWN_CYCLE_EDGES}
              for a, targets in graph.items()}
    cycle = find_cycle(pruned)
    assert cycle is None, (
        "an import cycle (move what both need into the lower module, or import "
        "inside the function only what does not import back):\n" + _describe(cycle, graph))


def test_known_cycle_edges_still_exist(graph):
    """The allow-list only shrinks: an edge that is gone must leave the list too."""
    gone = sorted(edge for edge in KNOWN_CYCLE_EDGES if edge[1] not in graph.get(edge[0], {}))
    assert not gone, f"no longer imported, delete from KNOWN_CYCLE_EDGES: {gone}"


def test_every_known_cycle_edge_is_on_a_cycle(graph):
    """Each allowed edge is allowed because it closes a circle; one that does not is not
    an exception, it is an ordinary import and should not be in the list."""
    for a, b in sorted(KNOWN_CYCLE_EDGES):
        if b not in graph.get(a, {}):
            continue  # reported by test_known_cycle_edges_still_exist
        assert a in reachable(graph, b), f"{a} -> {b} is on no cycle: not an exception"


# The layers, lowest first (docs/develop.md, "Layers").  Every run-time import, at module
# level or inside a function, goes to the same layer or a lower one: model/ and engine/
# import nothing above them, and the notebook's display is registered from notebook.py.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("vibiso.errors", "vibiso.version"),
    ("vibiso.model",),
    ("vibiso.engine",),
    ("vibiso.analysis",),
    ("vibiso.io",),
    ("vibiso.study",),  # design studies: evaluate models read by io/, below the public API
    ("vibiso",),  # __init__: the public API, re-exported
    ("vibiso.report", "vibiso.plot", "vibiso.notebook"),
    ("vibiso.cli", "vibiso.__main__"),
)

# Imports allowed to go up the layers, each (module, imported module), so that the list
# can only shrink.
KNOWN_UPWARD_IMPORTS: frozenset[tuple[str, str]] = frozenset({
    # empty: no module imports above its layer, not even inside a function
})

# The presentation and the command line reach the engine only through the public
# analyses (``from .. import solve_modes``, ``import vibiso``), never vibiso.engine.
PUBLIC_API_ONLY = ("vibiso.report", "vibiso.cli")
KNOWN_ENGINE_IMPORTS: frozenset[tuple[str, str]] = frozenset({
    # empty: report/ and cli/ call the public API
})


def layer_of(module: str, layers: tuple[tuple[str, ...], ...] = LAYERS) -> int:
    """The layer of a module: that of the longest layer prefix of its name."""
    best, rank = "", -1
    for n, prefixes in enumerate(layers):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > len(best):
                best, rank = prefix, n
    return rank


def module_level_imports(root: Path, package: str) -> Iterator[tuple[str, Import, str]]:
    """(module, import, "file:line") for each run-time import outside any function."""
    modules = module_names(root, package)
    known = set(modules)
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        todo: list[ast.AST] = [parse(path)]
        while todo:
            for node in ast.iter_child_nodes(todo.pop()):
                if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
                    continue
                if isinstance(node, ast.If) and _is_type_checking(node.test):
                    todo.extend(node.orelse)
                    continue
                if isinstance(node, ast.Import | ast.ImportFrom):
                    for imp in imports_of(node, name, is_package, known, package):
                        yield name, imp, f"{path.relative_to(root.parent)}:{node.lineno}"
                todo.append(node)


def run_time_imports(root: Path, package: str) -> Iterator[tuple[str, Import, str]]:
    """(module, import, "file:line") for each run-time import, at module level or inside
    a function or method (all but those under ``if TYPE_CHECKING:``)."""
    modules = module_names(root, package)
    known = set(modules)
    for name, path in modules.items():
        where = path.relative_to(root.parent)
        for imp in imports_of(parse(path), name, path.name == "__init__.py", known, package):
            yield name, imp, f"{where}:{imp.line}"


def upward_imports(root: Path, package: str,
                   layers: tuple[tuple[str, ...], ...] = LAYERS) -> dict[tuple[str, str], str]:
    """(module, imported module) -> "file:line" for every run-time import of a higher layer."""
    found: dict[tuple[str, str], str] = {}
    for name, imp, where in run_time_imports(root, package):
        if layer_of(imp.target, layers) > layer_of(name, layers):
            found.setdefault((name, imp.target), where)
    return found


def imports_from(root: Path, package: str, importers: tuple[str, ...],
                 imported: str) -> dict[tuple[str, str], str]:
    """(module, imported module) -> "file:line" for every run-time import of ``imported``
    (or a module under it) by a module under one of ``importers``."""
    def under(module: str, prefix: str) -> bool:
        return module == prefix or module.startswith(prefix + ".")

    found: dict[tuple[str, str], str] = {}
    for name, imp, where in run_time_imports(root, package):
        if any(under(name, p) for p in importers) and under(imp.target, imported):
            found.setdefault((name, imp.target), where)
    return found


def _listed(found: Mapping[tuple[str, str], str]) -> str:
    return "\n  ".join(f"{where}: {a} imports {b}" for (a, b), where in sorted(found.items()))


def test_every_module_is_in_a_layer():
    unplaced = [name for name in module_names(SRC, "vibiso") if layer_of(name) < 0]
    assert not unplaced, f"add to LAYERS here and to docs/develop.md: {unplaced}"


def test_imports_go_down_the_layers():
    """No run-time import goes up the layers, at module level or inside a function."""
    found = upward_imports(SRC, "vibiso")
    new = {edge: where for edge, where in found.items() if edge not in KNOWN_UPWARD_IMPORTS}
    assert not new, "imports up the layers (move the shared code down, or register it " \
        "from above as notebook.py does):\n  " + _listed(new)
    gone = sorted(KNOWN_UPWARD_IMPORTS - set(found))
    assert not gone, f"no longer imported, delete from KNOWN_UPWARD_IMPORTS: {gone}"


def test_model_and_engine_import_nothing_above_them():
    """The rule the layers give model/ and engine/, stated on its own: no exceptions."""
    found = {edge: where for edge, where in upward_imports(SRC, "vibiso").items()
             if layer_of(edge[0]) <= layer_of("vibiso.engine")}
    assert not found, "model/ or engine/ imports a higher layer:\n  " + _listed(found)


def test_report_and_cli_reach_the_engine_through_the_public_api():
    found = imports_from(SRC, "vibiso", PUBLIC_API_ONLY, "vibiso.engine")
    new = {edge: where for edge, where in found.items() if edge not in KNOWN_ENGINE_IMPORTS}
    assert not new, "report/ and cli/ import vibiso.engine (call the public analyses: " \
        "from .. import solve_modes):\n  " + _listed(new)
    gone = sorted(KNOWN_ENGINE_IMPORTS - set(found))
    assert not gone, f"no longer imported, delete from KNOWN_ENGINE_IMPORTS: {gone}"


def test_layer_check_on_a_synthetic_package(tmp_path):
    root = _package(tmp_path, {
        "model/__init__.py": "",
        "model/system.py": "def modes():\n    from ..engine import solve\n",
        "engine/__init__.py": "from ..model.system import modes\n",
        "errors.py": "from .model import system\n",
    })
    found = sorted((name, imp.target) for name, imp, _ in module_level_imports(root, "pkg"))
    assert found == [("pkg.engine", "pkg.model.system"), ("pkg.errors", "pkg.model.system")]
    every = sorted((name, imp.target) for name, imp, _ in run_time_imports(root, "pkg"))
    assert every == [("pkg.engine", "pkg.model.system"), ("pkg.errors", "pkg.model.system"),
                     ("pkg.model.system", "pkg.engine")]  # the import inside modes() too
    layers = (("pkg.errors",), ("pkg.model",), ("pkg.engine",))
    assert upward_imports(root, "pkg", layers) == {
        ("pkg.errors", "pkg.model.system"): "pkg/errors.py:1",
        ("pkg.model.system", "pkg.engine"): "pkg/model/system.py:2"}


def test_public_api_check_on_a_synthetic_package(tmp_path):
    root = _package(tmp_path, {
        "engine/__init__.py": "",
        "engine/modes.py": "def solve(): ...\n",
        "report/__init__.py": "from .. import solve\n",
        "report/data.py": "import typing\nif typing.TYPE_CHECKING:\n"
                          "    from ..engine import modes\n"
                          "def section():\n    from ..engine.modes import solve\n",
        "cli/__init__.py": "from pkg.engine import modes\n",
        "study.py": "from .engine import modes\n",
    })
    assert imports_from(root, "pkg", ("pkg.report", "pkg.cli"), "pkg.engine") == {
        ("pkg.report.data", "pkg.engine.modes"): "pkg/report/data.py:5",
        ("pkg.cli", "pkg.engine.modes"): "pkg/cli/__init__.py:1"}


# --- the detector itself, on graphs and packages made to fail ---------------------------

def test_find_cycle_on_synthetic_graphs():
    assert find_cycle({"a": ["b"], "b": ["c"], "c": []}) is None
    assert find_cycle({"a": ["b"], "b": ["c"], "c": ["a"]}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": ["a"]}) == ["a", "a"]
    assert find_cycle({"a": ["b", "c"], "b": ["d"], "c": ["d"], "d": []}) is None  # a diamond
    cycle = find_cycle({"x": ["a"], "a": ["b"], "b": ["c"], "c": ["b"]})
    assert cycle == ["b", "c", "b"]


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "pkg"
    for name, text in {"__init__.py": "", **files}.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text)
    return root


def test_cycle_through_an_import_inside_a_method_is_caught(tmp_path):
    root = _package(tmp_path, {
        "low.py": "class System:\n    def modes(self):\n        from .high import solve\n"
                  "        return solve(self)\n",
        "high.py": "from .low import System\n\ndef solve(system): ...\n",
    })
    graph = module_graph(root, "pkg")
    assert find_cycle(graph) == ["pkg.high", "pkg.low", "pkg.high"]
    assert graph["pkg.low"] == {"pkg.high": ["pkg/low.py:3"]}


def test_type_checking_imports_are_not_edges(tmp_path):
    root = _package(tmp_path, {
        "low.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                  "    from .high import solve\nelse:\n    from . import util\n",
        "high.py": "from .low import System\n",
        "util.py": "import typing\nif typing.TYPE_CHECKING:\n    from pkg import high\n",
    })
    graph = module_graph(root, "pkg")
    assert find_cycle(graph) is None
    assert graph["pkg.low"] == {"pkg.util": ["pkg/low.py:5"]}  # the else branch runs
    assert graph["pkg.util"] == {}


def test_relative_and_absolute_imports_resolve(tmp_path):
    root = _package(tmp_path, {
        "sub/__init__.py": "from .leaf import f\n",
        "sub/leaf.py": "from .. import top, VERSION\nfrom ..top import g\nimport pkg.sub\n",
        "top.py": "def g(): ...\n",
        "other.py": "from pkg.sub import leaf\nfrom .sub import f\n",
    })
    graph = module_graph(root, "pkg")
    assert set(graph["pkg.sub"]) == {"pkg.sub.leaf"}
    assert set(graph["pkg.sub.leaf"]) == {"pkg", "pkg.top", "pkg.sub"}
    assert set(graph["pkg.other"]) == {"pkg.sub.leaf", "pkg.sub"}  # f: from sub/__init__
    # sub/__init__ -> leaf -> sub: a package importing itself back through a submodule
    assert find_cycle(graph) == ["pkg.sub", "pkg.sub.leaf", "pkg.sub"]


# --------------------------------------------------------------------------------------
# Private names
# --------------------------------------------------------------------------------------

def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_uses(root: Path, package: str) -> dict[tuple[str, str], str]:
    """(module, "target._name") -> "file:line" for every private name one module takes
    from another: ``from target import _name``, or ``target._name`` on an imported module."""
    modules = module_names(root, package)
    known = set(modules)
    found: dict[tuple[str, str], str] = {}
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        where = path.relative_to(root.parent)
        module_aliases: dict[str, str] = {}
        tree = parse(path)
        for imp in imports_of(tree, name, is_package, known, package):
            for taken in imp.names:
                if _private(taken):
                    found.setdefault((name, f"{imp.target}.{taken}"), f"{where}:{imp.line}")
        for node in _run_time_nodes(tree):
            if isinstance(node, ast.ImportFrom | ast.Import):
                for imp in imports_of(node, name, is_package, known, package):
                    if imp.names or imp.target not in known:
                        continue
                    for a in node.names:  # the name the module is bound to here
                        if isinstance(node, ast.ImportFrom) and \
                                imp.target.rpartition(".")[2] == a.name:
                            module_aliases[a.asname or a.name] = imp.target
                        elif isinstance(node, ast.Import) and a.asname and a.name == imp.target:
                            module_aliases[a.asname] = imp.target
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in module_aliases and _private(node.attr)):
                target = module_aliases[node.value.id]
                found.setdefault((name, f"{target}.{node.attr}"), f"{where}:{node.lineno}")
    return found


# Today's private names taken across modules, each named, so the list can only shrink:
# what two modules share belongs, public, in the lower one.  The engine and foundation
# rewrites (issue 8, item 4) are to remove them.
KNOWN_PRIVATE_USES: frozenset[tuple[str, str]] = frozenset({
    # empty: what two modules share is public in the lower one
})


def test_no_private_names_across_modules():
    uses = private_uses(SRC, "vibiso")
    new = {use: where for use, where in uses.items() if use not in KNOWN_PRIVATE_USES}
    assert not new, "private names taken from another module (make them public in the " \
        "lower module): " + "; ".join(f"{m} takes {t} at {w}" for (m, t), w in sorted(new.items()))
    gone = sorted(KNOWN_PRIVATE_USES - set(uses))
    assert not gone, f"no longer used, delete from KNOWN_PRIVATE_USES: {gone}"


def test_private_use_detector_on_a_synthetic_package(tmp_path):
    root = _package(tmp_path, {
        "a.py": "_hidden = 1\n__version__ = '1'\ndef public(): ...\n",
        "b.py": "from .a import _hidden, public, __version__\n",
        "c.py": "from . import a\nx = a._hidden\ny = a.public\n",
        "d.py": "_mine = 1\nz = _mine\n",
        "data.py": "_table = 1\n",
        "e.py": "from . import a as first, data\nimport pkg.data as d\nx = data._table + d._table\n"
                "y = first.public\n",
    })
    assert private_uses(root, "pkg") == {("pkg.b", "pkg.a._hidden"): "pkg/b.py:1",
                                         ("pkg.c", "pkg.a._hidden"): "pkg/c.py:2",
                                         ("pkg.e", "pkg.data._table"): "pkg/e.py:3"}


# --------------------------------------------------------------------------------------
# The public API
# --------------------------------------------------------------------------------------

def test_every_name_in_all_resolves():
    """vibiso.__all__, and every module's __all__, names only what the module has."""
    for name in module_names(SRC, "vibiso"):
        if name.endswith(".__main__"):  # running it is the command, not an import
            continue
        try:
            module = importlib.import_module(name)
        except ImportError as err:
            if (err.name or "vibiso").startswith("vibiso"):
                raise
            continue  # an optional extra that is not installed
        exported = getattr(module, "__all__", None)
        if name == "vibiso":
            assert exported is not None
        for entry in exported or ():
            assert hasattr(module, entry), f"{name}.__all__ names {entry!r}, which it lacks"
        if exported is not None:
            assert len(set(exported)) == len(exported), f"{name}.__all__ has duplicates"


def _namespace() -> dict[str, object]:
    """Every vibiso module's globals, to resolve annotations that name a type imported
    only under TYPE_CHECKING; the annotated object's own module comes on top."""
    space: dict[str, object] = {}
    for name in module_names(SRC, "vibiso"):
        module = sys.modules.get(name)
        if module is not None:
            space.update({k: v for k, v in vars(module).items() if isinstance(v, type)})
    return space


def _hints(obj: object, space: Mapping[str, object]) -> dict[str, object]:
    target = obj.fget if isinstance(obj, property) else obj
    module = sys.modules.get(getattr(target, "__module__", ""), None)
    globalns = {**space, **(vars(module) if module else {})}
    try:
        return typing.get_type_hints(target, globalns=globalns)
    except (NameError, TypeError):
        # an annotation this Python cannot evaluate: read the names in it instead
        raw = getattr(target, "__annotations__", {})
        return {k: [globalns[w] for w in re.findall(r"[A-Za-z_]\w*", v)
                    if isinstance(globalns.get(w), type)] if isinstance(v, str) else v
                for k, v in raw.items()}


def _classes_in(hint: object) -> Iterator[type]:
    if isinstance(hint, list):  # from the fallback in _hints
        yield from hint
        return
    if isinstance(hint, type) and not isinstance(hint, types.GenericAlias):
        yield hint
    for arg in typing.get_args(hint):
        yield from _classes_in(arg)
    origin = typing.get_origin(hint)
    if isinstance(origin, type):
        yield origin


def _public_callables(obj: object) -> Iterator[tuple[str, object]]:
    """The functions a user calls on an exported object: the object itself, and for a
    class its constructor, public methods and properties."""
    if not isinstance(obj, type):
        if callable(obj):
            yield obj.__name__, obj
        return
    init = obj.__init__
    if inspect.isfunction(init) and init.__module__.startswith("vibiso"):
        yield f"{obj.__name__}()", init
    for name, member in vars(obj).items():
        if name.startswith("_"):
            continue
        if isinstance(member, staticmethod | classmethod):
            member = member.__func__
        if isinstance(member, property) or inspect.isfunction(member):
            yield f"{obj.__name__}.{name}", member


def api_types() -> dict[type, set[str]]:
    """Every vibiso class that the exported API takes or returns -> where it appears,
    following the classes it finds (a result's methods are API too)."""
    space = _namespace()
    seen: dict[type, set[str]] = {}
    todo = [getattr(vibiso, name) for name in vibiso.__all__]
    done: set[int] = set()
    while todo:
        obj = todo.pop()
        if id(obj) in done:
            continue
        done.add(id(obj))
        for where, func in _public_callables(obj):
            for hint in _hints(func, space).values():
                for cls in _classes_in(hint):
                    if cls.__module__.startswith("vibiso"):
                        seen.setdefault(cls, set()).add(where)
                        todo.append(cls)
    return seen


def test_every_type_the_api_takes_or_returns_is_exported():
    missing = {cls: where for cls, where in api_types().items()
               if getattr(vibiso, cls.__name__, None) is not cls
               or cls.__name__ not in vibiso.__all__}
    assert not missing, "not exported from vibiso: " + "; ".join(
        f"{cls.__module__}.{cls.__name__} (in {', '.join(sorted(w)[:3])})"
        for cls, w in sorted(missing.items(), key=lambda kv: kv[0].__name__))


def test_api_type_walk_finds_what_it_should():
    """The walk is not vacuous: it reaches results through System's methods and the
    classes inside results."""
    found = api_types()
    assert vibiso.Modes in found and "solve_modes" in found[vibiso.Modes]
    assert vibiso.System in found and vibiso.Isolator in found


def test_every_warning_and_error_class_is_exported():
    from vibiso import errors

    for name, value in vars(errors).items():
        if isinstance(value, type) and issubclass(value, Exception | Warning) \
                and value.__module__ == errors.__name__:
            assert getattr(vibiso, name, None) is value and name in vibiso.__all__, name


def test_public_functions_take_no_var_kwargs():
    """A misspelt option must fail, not vanish into **kwargs (python-control's
    kwargs_test)."""
    offenders = []
    for name in vibiso.__all__:
        for where, func in _public_callables(getattr(vibiso, name)):
            func = func.fget if isinstance(func, property) else func
            try:
                parameters = inspect.signature(func).parameters.values()
            except (TypeError, ValueError):
                continue
            if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters):
                offenders.append(where)
    assert not offenders, f"public functions with **kwargs: {offenders}"

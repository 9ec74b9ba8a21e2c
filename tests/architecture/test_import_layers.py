"""Every import inside the package points down the layer order, no private name crosses modules, and no modules
import each other in a circle.

The order, low to high (a module may import its own folder and any folder below it):

    types < beliefs < models < io < domains < planners < runs < learn < envs < experiments

``hybridsa/__init__.py`` (the public API) sits on top. The test reads every module's import
statements with ``ast`` (function-level imports included: a lazy import is still a dependency).
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "hybridsa"
ORDER = ["types", "beliefs", "models", "io", "domains", "planners", "runs", "learn", "envs", "experiments"]
RANK = {name: i for i, name in enumerate(ORDER)}


def layer(module: str) -> str | None:
    """The layer of a dotted module name inside hybridsa (None for the package root itself)."""
    parts = module.split(".")
    if parts[0] != "hybridsa":
        raise ValueError(module)
    return parts[1] if len(parts) > 1 else None


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(path: Path) -> list[tuple[int, str, list[str]]]:
    """``(line, imported module, imported names)`` for every hybridsa import in ``path``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    me = module_name(path)
    package = me if path.name == "__init__.py" else me.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name, []) for a in node.names if a.name.startswith("hybridsa")]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.startswith("hybridsa"):
                found.append((node.lineno, mod, [a.name for a in node.names]))
    return found


def violations() -> list[str]:
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        me = module_name(path)
        mine = layer(me)
        for line, mod, names in imports(path):
            theirs = layer(mod)
            where = f"{path.relative_to(PACKAGE.parent)}:{line}"
            if theirs is None:
                if mine is not None:
                    bad.append(f"{where}: {me} imports the package root")
                continue
            if theirs not in RANK:
                bad.append(f"{where}: {mod} is in no layer (add it to ORDER)")
            elif mine is not None and mine not in RANK:
                bad.append(f"{where}: {me} is in no layer (add it to ORDER)")
            elif mine is not None and RANK[theirs] > RANK[mine]:
                bad.append(f"{where}: {mine} imports {mod} (layer {theirs} is above {mine})")
            for n in names:
                if n.startswith("_") and mod != me and not n.startswith("__"):
                    bad.append(f"{where}: private name {n} imported from {mod}")
    return bad


def import_graph() -> dict[str, set[str]]:
    """``{module: the package modules it imports}``: ``from P import name`` counts as an import of ``P.name`` when
    that is a module (``from hybridsa.learn import guide``), else of ``P``."""
    modules = {module_name(p) for p in PACKAGE.rglob("*.py")}
    graph = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        me = module_name(path)
        targets = set()
        for _, mod, names in imports(path):
            subs = {f"{mod}.{n}" for n in names} & modules
            targets |= subs if subs else ({mod} & modules)
        graph[me] = targets - {me}
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm), each sorted."""
    index, low, on_stack, stack, found = {}, {}, set(), [], []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_circles():
    """Two modules that import each other (even lazily, inside a function) are one concept split in two, or a
    dependency pointing the wrong way: each circle is named."""
    found = circles(import_graph())
    assert not found, "modules importing each other in a circle:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_circle_checker_can_fail():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert circles(graph) == [["a", "b", "c"]] and circles({"a": {"b"}, "b": set()}) == []


def test_no_upward_imports():
    bad = violations()
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def test_checker_catches_an_upward_import(tmp_path, monkeypatch):
    """The checker itself can fail: a fake package with models importing planners is flagged."""
    pkg = tmp_path / "hybridsa"
    (pkg / "models").mkdir(parents=True)
    (pkg / "planners").mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "models" / "__init__.py").write_text("")
    (pkg / "planners" / "__init__.py").write_text("")
    (pkg / "planners" / "vi.py").write_text("def solve(): pass\n")
    (pkg / "models" / "m.py").write_text("def f():\n    from hybridsa.planners.vi import solve, _helper\n")
    monkeypatch.setattr(__import__(__name__), "PACKAGE", pkg, raising=False)
    globals()["PACKAGE"], old = pkg, PACKAGE
    try:
        bad = violations()
    finally:
        globals()["PACKAGE"] = old
    assert any("models imports hybridsa.planners.vi" in b for b in bad)
    assert any("private name _helper" in b for b in bad)

"""The package layout: no import cycles, no function shadowing its module."""
import ast
import importlib
import pkgutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("basestates", "stability", "postbuckling")


def _modules():
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            out[name] = path
    return out


def _imports(name, path, modules):
    """Project modules imported anywhere in ``path`` (module or function level);
    ``from pkg import sub`` counts as an import of the submodule pkg.sub only."""
    is_pkg = path.name == "__init__.py"
    here = name if is_pkg else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = here.split(".")[: len(here.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            subs = [f"{base}.{a.name}" for a in node.names]
            targets = [t for t in subs if t in modules]
            if len(targets) < len(subs):
                targets.append(base)             # names defined in the module base itself
        else:
            continue
        for t in targets:
            while t and t not in modules:
                t = t.rpartition(".")[0]
            if t and t != name:
                found.add(t)
    return found


def test_no_import_cycles():
    modules = _modules()
    graph = {n: _imports(n, p, modules) for n, p in modules.items()}
    state, stack = {}, []

    def visit(n):
        state[n] = "open"
        stack.append(n)
        for m in sorted(graph[n]):
            if state.get(m) == "open":
                cycle = stack[stack.index(m):] + [m]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if m not in state:
                visit(m)
        stack.pop()
        state[n] = "done"

    for n in sorted(graph):
        if n not in state:
            visit(n)


@pytest.mark.parametrize("pkg", ["basestates", "stability", "stability.scans", "stability.cli",
                                 "postbuckling"])
def test_no_attribute_shadows_a_submodule(pkg):
    package = importlib.import_module(pkg)
    for info in pkgutil.iter_modules(package.__path__):
        if info.name == "__main__":
            continue
        importlib.import_module(f"{pkg}.{info.name}")
        value = getattr(package, info.name)
        assert type(value).__name__ == "module", \
            f"{pkg}.{info.name} is a {type(value).__name__}, shadowing the module {info.name}"

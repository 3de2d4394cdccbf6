"""The package layout: no import cycles, imports that run one way (the
harness below the physics, basestates <- stability <- postbuckling, each
package's core below its orchestration and presentation), an import of
``stability`` that stays cheap, and no function shadowing its module."""
import ast
import importlib
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("harness", "pathfollow", "basestates", "stability", "postbuckling")
#: each package may import only the packages before it
LAYERS = {p: PACKAGES[:i] for i, p in enumerate(PACKAGES)}
#: orchestration (scans, drivers, result files) and presentation (command
#: lines, argument layers, figures, the README tables): the rest is core
ORCHESTRATION = ("stability.scans", "postbuckling.store")
PRESENTATION = ("basestates.cli", "basestates.arguments", "basestates.__main__",
                "stability.cli", "stability.plot", "stability.validate", "stability.__main__",
                "postbuckling.cli", "postbuckling.plot", "postbuckling.validate",
                "postbuckling.__main__")
#: what one package may never import of another
PRIVATE = (".cli", ".validate", ".plot", ".__main__")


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


def _graph():
    modules = _modules()
    return {n: _imports(n, p, modules) for n, p in modules.items()}


def _within(name, prefixes):
    return any(name == p or name.startswith(p + ".") for p in prefixes)


def _kind(name):
    if _within(name, PRESENTATION):
        return "presentation"
    if _within(name, ORCHESTRATION):
        return "orchestration"
    return "core"


def test_packages_import_only_the_layers_below():
    bad = [f"{n} imports {m}" for n, deps in _graph().items() for m in sorted(deps)
           if m.split(".")[0] != n.split(".")[0]
           and m.split(".")[0] not in LAYERS[n.split(".")[0]]]
    assert not bad, "imports against the layering " + " <- ".join(PACKAGES) + ": " + "; ".join(bad)


def test_core_never_imports_orchestration_or_presentation():
    rank = {"core": 0, "orchestration": 1, "presentation": 2}
    bad = [f"{n} ({_kind(n)}) imports {m} ({_kind(m)})" for n, deps in _graph().items()
           for m in sorted(deps) if rank[_kind(m)] > rank[_kind(n)]]
    assert not bad, "; ".join(bad)


def test_no_package_imports_another_packages_cli_validate_or_plot():
    bad = [f"{n} imports {m}" for n, deps in _graph().items() for m in sorted(deps)
           if m.split(".")[0] != n.split(".")[0]
           and any(m == m.split(".")[0] + s or m.startswith(m.split(".")[0] + s + ".")
                   for s in PRIVATE)]
    assert not bad, "; ".join(bad)


def test_import_stability_stays_cheap():
    """No figures, no scan drivers, no statistics at ``import stability``."""
    code = ("import sys, stability; print(' '.join(m for m in ('matplotlib', 'stability.plot', "
            "'stability.scans', 'stability.fit', 'scipy.stats', 'tqdm', 'h5py') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, check=True).stdout.strip()
    assert out == "", f"import stability also imports {out}"
    import stability
    assert stability.plot.__name__ == "stability.plot"       # on first use


def test_no_import_cycles():
    graph = _graph()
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


@pytest.mark.parametrize("pkg", ["harness", "pathfollow", "basestates", "stability", "stability.scans",
                                 "stability.cli", "postbuckling"])
def test_no_attribute_shadows_a_submodule(pkg):
    package = importlib.import_module(pkg)
    for info in pkgutil.iter_modules(package.__path__):
        if info.name == "__main__":
            continue
        importlib.import_module(f"{pkg}.{info.name}")
        value = getattr(package, info.name)
        assert type(value).__name__ == "module", \
            f"{pkg}.{info.name} is a {type(value).__name__}, shadowing the module {info.name}"

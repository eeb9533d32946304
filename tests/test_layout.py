"""The house: each package imports only those below it (frames < vlm < aerodb < flightsim <
pipelines; inside pipelines: results, regen, progress, paths < studies < validation < reports <
cli), no module imports itself back through others, flightsim imports no solver module, and every
module's docstring lists its public names (its contents)."""

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("frames", "vlm", "aerodb", "flightsim", "pipelines")
#: the layers, bottom first; a module may import its own layer and those below
LAYERS = ("frames", "vlm", "aerodb", "flightsim", "pipelines.base", "pipelines.studies", "pipelines.validation",
          "pipelines.reports", "pipelines.cli")


def _modules():
    for pkg in PACKAGES:
        for f in sorted((ROOT / pkg).rglob("*.py")):
            parts = f.relative_to(ROOT).with_suffix("").parts
            yield ".".join(parts[:-1] if parts[-1] == "__init__" else parts), f


def _layer(module: str) -> int:
    parts = module.split(".")
    if parts[0] != "pipelines":
        return LAYERS.index(parts[0])
    key = f"pipelines.{parts[1]}" if len(parts) > 1 and f"pipelines.{parts[1]}" in LAYERS else "pipelines.base"
    return LAYERS.index(key)


def _imports_from_tree(module, path, nodes):
    """The project's modules the import statements `nodes` of a module bring in."""
    is_pkg = path.name == "__init__.py"
    known = {m for m, _ in _modules()}
    out = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            if node.level:
                base = module.split(".")
                base = base if is_pkg else base[:-1]
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            # a package's submodule imported by name is that module; a plain name is the package's
            names = [f"{target}.{a.name}" for a in node.names if f"{target}.{a.name}" in known] or [target]
        for n in names:
            while n not in known and "." in n:
                n = n.rsplit(".", 1)[0]
            if n in known and n != module:
                out.add(n)
    return out


def _imports(module: str, path: Path):
    """The project's modules a module imports, at any depth of its code (function-level included)."""
    nodes = [n for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, (ast.Import, ast.ImportFrom))]
    return _imports_from_tree(module, path, nodes)


GRAPH = {m: _imports(m, f) for m, f in _modules()}


def test_no_import_goes_up_a_layer():
    up = [(m, n) for m, deps in GRAPH.items() for n in deps if _layer(n) > _layer(m)]
    assert not up, up


def test_flightsim_imports_no_solver_module():
    """flightsim sees the database's model and clearance only: no `vlm` module, at any depth of its
    code, and importing it loads none."""
    bad = [(m, n) for m, deps in GRAPH.items() if m.startswith("flightsim") for n in deps if n.startswith("vlm")]
    assert not bad, bad
    import subprocess
    import sys

    code = ("import sys, flightsim.vehicle, flightsim.dynamics, flightsim.trim, flightsim.stability, "
            "flightsim.simulate, flightsim.jsbsim_export; print(sorted(m for m in sys.modules if m.startswith('vlm')))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr


def test_no_circle_between_modules():
    """The module-level imports form no cycle (a function-level import is a lazy one, allowed below)."""
    graph = {}
    for m, f in _modules():
        tree = ast.parse(f.read_text())
        graph[m] = _imports_from_tree(m, f, [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))])
    seen, stack = {}, []

    def visit(m):
        seen[m] = 1
        stack.append(m)
        for n in graph.get(m, ()):
            if seen.get(n) == 1:
                raise AssertionError(" -> ".join(stack[stack.index(n):] + [n]))
            if n not in seen:
                visit(n)
        stack.pop()
        seen[m] = 2

    for m in graph:
        if m not in seen:
            visit(m)


def _public_names(mod):
    names = getattr(mod, "__all__", None)
    if names is not None:
        return list(names)
    out = []
    for name, value in vars(mod).items():
        if name.startswith("_") or getattr(value, "__module__", None) != mod.__name__:
            continue
        if callable(value):
            out.append(name)
    return out


@pytest.mark.parametrize("module", [m for m, f in _modules() if f.name not in ("__init__.py", "__main__.py")])
def test_every_public_name_is_in_the_module_contents(module):
    """A module's docstring is its table of contents: every public function and class (or every
    name of its `__all__`) appears in it."""
    mod = importlib.import_module(module)
    doc = mod.__doc__ or ""
    missing = [n for n in _public_names(mod) if n not in doc]
    assert not missing, f"{module}: {missing} not in its docstring"

"""The layer rule, checked from the imports (docs/architecture.md).

Each layer may import the layers below it and never one above:

    mcwcm (core) < mcwcm.controllers.solvers < mcwcm.robots < controllers.planning < controllers.control
        < controllers.peers < controllers.simulation < controllers.pipeline < mcwcm.cli

Every import counts, at module level and inside functions, in every module: the CLI
(`mcwcm/cli.py` and `mcwcm/__main__.py`) is the top layer, and `mcwcm.controllers` itself, which
imports its public names from its subpackages only when they are read (PEP 562), imports no
module of the project at module level. The core (and the CLI) also import nothing heavy at
module level, so that `import mcwcm` stays light. The import graph has no cycle, and quadprog is
called from one module.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LAYERS = ["mcwcm", "mcwcm.controllers.solvers", "mcwcm.robots", "mcwcm.controllers.planning", "mcwcm.controllers.control",
          "mcwcm.controllers.peers", "mcwcm.controllers.simulation", "mcwcm.controllers.pipeline", "mcwcm.cli"]
#: Modules whose layer is not the one their name's prefix gives.
OWN_LAYER = {"mcwcm.__main__": "mcwcm.cli", "mcwcm.controllers": "mcwcm.controllers.pipeline"}
FOLDERS = {"mcwcm": ROOT / "mcwcm", "mcwcm.robots": ROOT / "robots", "mcwcm.controllers": ROOT / "controllers"}
HEAVY = {"pinocchio", "casadi", "proxsuite", "mujoco", "dask", "distributed", "meshcat", "matplotlib", "quadprog", "numba"}
#: The compiled modules in the core's layer (the controllers' `compiled` has no layer of its own):
#: they import numba at module level, and every other core module imports them inside the
#: function that needs them (`mcwcm.compiled`).
CORE_KERNEL_MODULES = {"mcwcm.compiled", "mcwcm.min_norm", "mcwcm.shift_rows", "mcwcm.controllers.compiled"}
#: The one module that calls quadprog (docs/solvers.md).
QUADPROG_MODULE = "mcwcm.controllers.solvers.active_set"


def _modules() -> dict[str, Path]:
    out = {}
    for package, folder in FOLDERS.items():
        for path in folder.rglob("*.py"):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join([package, *parts])] = path
    return out


MODULES = _modules()


def _layer(module: str) -> int:
    """The index of the layer the module belongs to: its own (`OWN_LAYER`), else its deepest prefix's."""
    if module in OWN_LAYER:
        return LAYERS.index(OWN_LAYER[module])
    return max(i for i, prefix in enumerate(LAYERS) if module == prefix or module.startswith(prefix + "."))


def _imports(module: str, top_level_only: bool):
    """(imported module or package, line) for every import of the project's modules and others'.

    `from package import name` gives `package.name` when that is a module, else `package`.
    """
    path = MODULES[module]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    nodes = tree.body if top_level_only else ast.walk(tree)
    for node in nodes:
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                yield (sub if sub in MODULES else target), node.lineno


def _project_imports(module: str, top_level_only: bool = False):
    """(module of the project, line) for each import of one (the longest known prefix of the name)."""
    for target, line in _imports(module, top_level_only):
        if target.split(".")[0] != "mcwcm":
            continue
        while target not in MODULES:
            target = target.rsplit(".", 1)[0]
        yield target, line


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_imports_a_layer_above_its_own(module):
    own = _layer(module)
    for target, line in _project_imports(module):
        assert _layer(target) <= own, f"{module} (line {line}) imports {target}, a layer above it"


def test_the_controllers_package_imports_no_module_of_the_project_at_module_level():
    """Its names are imported when read (PEP 562), so importing one subpackage loads no other."""
    found = list(_project_imports("mcwcm.controllers", top_level_only=True))
    assert not found, f"mcwcm.controllers imports {found} at module level"


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _layer(m) in (0, len(LAYERS) - 1) and m not in CORE_KERNEL_MODULES))
def test_the_core_and_the_cli_import_nothing_heavy_at_module_level(module):
    for target, line in _imports(module, top_level_only=True):
        assert target.split(".")[0] not in HEAVY, f"{module} (line {line}) imports {target} at module level"
        assert target not in CORE_KERNEL_MODULES, f"{module} (line {line}) imports {target} (numba) at module level"


def test_importing_mcwcm_and_its_cli_loads_no_numba():
    """numba costs about a second to import: the core loads it at its first kernel, not at `import mcwcm`."""
    code = "import sys, mcwcm, mcwcm.cli; print(sorted(m for m in ('numba', 'pinocchio', 'casadi') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip() == "[]", out.stdout


@pytest.mark.parametrize("package", ["mcwcm.robots", "mcwcm.controllers", *LAYERS[1:]])
def test_every_subpackage_says_what_it_holds_in_its_first_line(package):
    path = MODULES[package]
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    assert doc and len(doc.splitlines()[0]) > 20, f"{package} has no one-line summary"


def test_the_layers_exist():
    assert all(layer in MODULES for layer in LAYERS)
    assert all(module in MODULES for module in OWN_LAYER)


def test_the_import_graph_has_no_cycle():
    """Module-level and function-level imports alike (a registry that imports inside a function still loops)."""
    graph = {m: sorted({t for t, _ in _project_imports(m)} - {m}) for m in MODULES}
    state: dict[str, int] = {}  # 1 on the current path, 2 done

    def visit(module: str, path: list[str]) -> None:
        state[module] = 1
        for target in graph[module]:
            if state.get(target) == 1:
                cycle = [*path[path.index(target):], target] if target in path else [module, target]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if target not in state:
                visit(target, [*path, target])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


def test_quadprog_is_called_from_one_module():
    importers = sorted(m for m in MODULES if any(t.split(".")[0] == "quadprog" for t, _ in _imports(m, False)))
    assert importers == [QUADPROG_MODULE]


def test_the_solvers_load_no_layer_above_them():
    """`import mcwcm.controllers.solvers` loads the core and the solvers, nothing of robots or the controllers above."""
    above = ["mcwcm.robots", *(f"mcwcm.controllers.{p}" for p in ("planning", "control", "peers", "simulation", "pipeline"))]
    code = ("import sys, mcwcm.controllers.solvers; "
            f"print(sorted(m for m in sys.modules if any(m == p or m.startswith(p + '.') for p in {above!r})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip() == "[]", out.stdout


def test_the_controllers_package_gives_every_name_it_lists():
    import mcwcm.controllers as controllers
    from mcwcm.controllers import planning

    assert controllers.CoMPlanner is planning.CoMPlanner
    with pytest.raises(AttributeError, match="no_such_name"):
        _ = controllers.no_such_name
    code = "import mcwcm.controllers as c; print([n for n in c.__all__ if getattr(c, n, None) is None])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=300)
    assert out.stdout.strip() == "[]", out.stdout

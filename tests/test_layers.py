"""The layer rule, checked from the imports (docs/architecture.md).

Each layer may import the layers below it and never one above:

    mcwcm (core) < mcwcm.robots < controllers.solvers < controllers.planning < controllers.control
        < controllers.peers < controllers.simulation < controllers.pipeline

The one exception is `mcwcm/cli.py`, which reaches up into robots and controllers inside the
subcommands that need them (imports inside functions), so that `import mcwcm` stays light. The
core also imports nothing heavy at module level.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LAYERS = ["mcwcm", "mcwcm.robots", "mcwcm.controllers.solvers", "mcwcm.controllers.planning", "mcwcm.controllers.control",
          "mcwcm.controllers.peers", "mcwcm.controllers.simulation", "mcwcm.controllers.pipeline"]
FOLDERS = {"mcwcm": ROOT / "mcwcm", "mcwcm.robots": ROOT / "robots", "mcwcm.controllers": ROOT / "controllers"}
HEAVY = {"pinocchio", "casadi", "proxsuite", "mujoco", "dask", "distributed", "meshcat", "matplotlib", "quadprog"}


def _modules() -> dict[str, Path]:
    out = {}
    for package, folder in FOLDERS.items():
        for path in folder.rglob("*.py"):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join([package, *parts])] = path
    return out


def _layer(module: str) -> int | None:
    """The index of the deepest layer the module belongs to (None for mcwcm.controllers itself)."""
    best = None
    for i, prefix in enumerate(LAYERS):
        if module == prefix or module.startswith(prefix + "."):
            best = i
    if module == "mcwcm.controllers":
        return None
    return best


def _imports(module: str, path: Path, top_level_only: bool):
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
            yield target, node.lineno
            for alias in node.names:  # `from . import x` and `from .pkg import module`
                yield f"{target}.{alias.name}", node.lineno


MODULES = _modules()


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_imports_a_layer_above_its_own(module):
    own = _layer(module)
    if own is None:
        return
    cli = module == "mcwcm.cli"
    for target, line in _imports(module, MODULES[module], top_level_only=cli):
        if not target.startswith("mcwcm"):
            continue
        other = _layer(target)
        if target in MODULES or other is not None:
            assert other is None or other <= own, f"{module} (line {line}) imports {target}, a layer above it"


@pytest.mark.parametrize("module", sorted(m for m in MODULES if _layer(m) == 0))
def test_the_core_imports_nothing_heavy_at_module_level(module):
    for target, line in _imports(module, MODULES[module], top_level_only=True):
        assert target.split(".")[0] not in HEAVY, f"{module} (line {line}) imports {target} at module level"


@pytest.mark.parametrize("package", ["mcwcm.robots", "mcwcm.controllers", *LAYERS[2:]])
def test_every_subpackage_says_what_it_holds_in_its_first_line(package):
    path = MODULES[package]
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    assert doc and len(doc.splitlines()[0]) > 20, f"{package} has no one-line summary"


def test_the_layers_exist():
    assert all(layer in MODULES for layer in LAYERS)

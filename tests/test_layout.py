"""The package's layout: no import cycle, no module much over 500 lines, a light config schema.

The import graph is read statically (:mod:`ast`, nothing imported): an edge for every
module-level import of a package module (imports inside functions are deferred on purpose
and do not count; nor do ``if TYPE_CHECKING:`` blocks, which never run). Importing
``afsmc_pin.a.b`` also runs ``afsmc_pin/a/__init__.py``, so it is an edge to that package
too, unless the importing module is inside it.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "afsmc_pin"
#: Hard limit on a module's length [lines] ("no module much over 500 lines").
MAX_LINES = 600
#: Not yet split: the kernels branch splits ``controllers/`` into sub-packages (the lead
#: removes this exemption at the merge).
EXEMPT = ("controllers/",)
#: What the config schema must not load (the runtime: kernels, dynamics, controllers).
RUNTIME = ("numba", "pinocchio", "mujoco", "matplotlib", "yourdfpy", "afsmc_pin.controllers")


def package_modules() -> dict[str, Path]:
    """Dotted module name → file, for every module of the package."""
    modules = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


def _module_level_imports(body: list[ast.stmt]) -> list[ast.Import | ast.ImportFrom]:
    """Import statements that run when the module is imported (TYPE_CHECKING blocks excluded)."""
    found: list[ast.Import | ast.ImportFrom] = []
    for node in body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            found.append(node)
        elif isinstance(node, ast.If):
            if ast.unparse(node.test) not in ("TYPE_CHECKING", "typing.TYPE_CHECKING"):
                found += _module_level_imports(node.body)
            found += _module_level_imports(node.orelse)
        elif isinstance(node, ast.Try):
            found += _module_level_imports(node.body + node.orelse + node.finalbody)
            for handler in node.handlers:
                found += _module_level_imports(handler.body)
    return found


def import_graph() -> dict[str, set[str]]:
    """Module → the package modules its import runs (see the module docstring)."""
    modules = package_modules()
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        targets: set[str] = set()
        for node in _module_level_imports(ast.parse(path.read_text(encoding="utf-8")).body):
            if isinstance(node, ast.Import):
                targets.update(alias.name for alias in node.names)
                continue
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            submodules = [f"{base}.{alias.name}" for alias in node.names]
            targets.update(submodules)
            if not all(module in modules for module in submodules):
                targets.add(base)  # a name defined in the package's __init__
        parts = name.split(".")
        enclosing = {".".join(parts[:i]) for i in range(1, len(parts) + 1)}
        edges = set()
        for target in targets & set(modules):
            edges.add(target)
            pieces = target.split(".")
            edges.update(
                ".".join(pieces[:i])
                for i in range(1, len(pieces))
                if ".".join(pieces[:i]) not in enclosing
            )
        edges.discard(name)
        graph[name] = edges
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found = []
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def test_the_cycle_finder_finds_a_cycle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert cycles(graph) == [["a", "b", "c"]]


def test_the_graph_follows_package_inits() -> None:
    graph = import_graph()
    # experiments.runs.build imports afsmc_pin.simulation.plant: simulation/__init__ runs too
    assert "afsmc_pin.simulation.plant" in graph["afsmc_pin.experiments.runs.build"]
    assert "afsmc_pin.simulation" in graph["afsmc_pin.experiments.runs.build"]
    # ... but not its own package's __init__ (already running when a sibling is imported)
    assert "afsmc_pin.contacts" not in graph["afsmc_pin.contacts.linear_spring"]


def test_the_import_graph_has_no_cycle() -> None:
    found = cycles(import_graph())
    assert not found, "import cycles (module-level imports): " + "; ".join(
        " <-> ".join(component) for component in found
    )


def test_no_module_is_much_over_500_lines() -> None:
    long = {}
    for path in PACKAGE.rglob("*.py"):
        relative = path.relative_to(PACKAGE).as_posix()
        lines = len(path.read_text(encoding="utf-8").splitlines())
        if lines > MAX_LINES and not relative.startswith(EXEMPT):
            long[relative] = lines
    assert not long, f"modules over {MAX_LINES} lines (split them): {long}"


def test_the_config_schema_imports_no_runtime() -> None:
    code = (
        "import json, sys; import afsmc_pin.experiments.config; "
        "print(json.dumps(sorted(sys.modules)))"
    )
    loaded = json.loads(subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout)  # fmt: skip
    heavy = sorted(
        name for name in loaded if any(name == r or name.startswith(r + ".") for r in RUNTIME)
    )
    assert not heavy, heavy


def test_the_light_schema_still_validates_a_config() -> None:
    code = (
        "import sys; from afsmc_pin.experiments.config import load_config; "
        "from afsmc_pin.exceptions import ConfigError\n"
        "config, _ = load_config(None, ['controller.period=0.001'])\n"
        "assert config.controller['period'] == 0.001\n"
        "try:\n"
        "    load_config(None, ['simulation.integrator=leapfrog'])\n"
        "except ConfigError as error:\n"
        "    print(error)\n"
        "assert 'numba' not in sys.modules and 'pinocchio' not in sys.modules\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    message = result.stdout.strip()
    assert len(message.splitlines()) == 1, message
    assert "simulation.integrator" in message and "leapfrog" in message, message
    assert "rk4" in message, message


def test_the_lazy_packages_export_what_they_declare() -> None:
    import afsmc_pin.experiments as experiments
    import afsmc_pin.simulation as simulation

    for package in (experiments, simulation):
        for name in package.__all__:
            assert getattr(package, name) is not None, (package.__name__, name)
        assert set(package.__all__) <= set(dir(package))


def package_of(module: str) -> str:
    """The layer a module belongs to: its sub-package (``experiments.runs``) or top module."""
    parts = module.split(".")
    if len(parts) == 1:
        return "afsmc_pin"
    if (
        parts[1] == "experiments"
        and len(parts) > 2
        and (PACKAGE / "experiments" / parts[2]).is_dir()
    ):
        return f"experiments.{parts[2]}"
    return parts[1]


def package_dependencies() -> dict[str, set[str]]:
    """Package → the packages its modules import at module level (the architecture table)."""
    dependencies: dict[str, set[str]] = {}
    for module, targets in import_graph().items():
        dependencies.setdefault(package_of(module), set()).update(
            package_of(target) for target in targets if package_of(target) != package_of(module)
        )
    return dependencies


def test_the_packages_form_layers() -> None:
    dependencies = package_dependencies()
    found = cycles(dependencies)
    assert not found, f"packages that import each other: {found}"
    # the controller is built without an experiment, and runs on a robot without a simulator
    assert not dependencies["controllers"] & {"simulation", "experiments", "contacts", "viz"}
    assert not dependencies["geometry"] & {"contacts", "controllers", "references"}
    assert not dependencies["experiments.executors"] & {"experiments.runs", "controllers"}
    assert not dependencies["experiments.reports"] & {"experiments.runs", "experiments.studies"}


if __name__ == "__main__":
    # python tests/test_layout.py: the package table of docs/developer/architecture.md
    for name, uses in sorted(package_dependencies().items()):
        print(f"| `{name}` | {', '.join(f'`{use}`' for use in sorted(uses)) or '—'} |")

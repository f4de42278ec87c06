"""Lazy re-exports for a package ``__init__``: a name's module is imported on first use.

A package whose ``__init__`` imported all its modules would load them (numba, Pinocchio,
the controllers) for anyone who imports one light module in it: importing
``afsmc_pin.experiments.config`` runs ``afsmc_pin/experiments/__init__.py`` first. Such a
package declares its public names once, as the imports of an ``if TYPE_CHECKING:`` block
(what type checkers and IDEs read), and ends with::

    __all__ = [...]  # the same names
    __getattr__, __dir__ = lazy_exports(__name__, __file__, __all__)

:func:`lazy_exports` reads that block from the ``__init__``'s source (with :mod:`ast`: the
block is never executed) and imports a name's module when the name is first asked for
(PEP 562). Only ``from afsmc_pin... import name [as alias]`` lines are allowed in the block,
and ``__all__`` must list exactly its names (checked on import: a name added to one and not
the other fails at once).
"""

from __future__ import annotations

import ast
import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any


def declared_exports(init_file: str | Path) -> dict[str, tuple[str, str]]:
    """Public name → (module, name in it), from the ``if TYPE_CHECKING:`` block of a file."""
    tree = ast.parse(Path(init_file).read_text(encoding="utf-8"))
    exports: dict[str, tuple[str, str]] = {}
    for node in tree.body:
        if not (isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING"):
            continue
        for statement in node.body:
            if not isinstance(statement, ast.ImportFrom) or not statement.module or statement.level:
                raise TypeError(
                    f"{init_file}: line {statement.lineno}: the TYPE_CHECKING block of a lazy "
                    "package holds only 'from afsmc_pin.x import name' lines"
                )
            for alias in statement.names:
                exports[alias.asname or alias.name] = (statement.module, alias.name)
    return exports


def lazy_exports(
    package: str, init_file: str, public: list[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` of a lazy package whose ``__all__`` is ``public``."""
    exports = declared_exports(init_file)
    if sorted(public) != sorted(exports):
        raise ImportError(
            f"{package}: __all__ and the TYPE_CHECKING imports differ by "
            f"{sorted(set(public) ^ set(exports))}"
        )
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str) -> Any:  # noqa: N807 (PEP 562's name)
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module, attribute = exports[name]
        value = getattr(importlib.import_module(module), attribute)
        namespace[name] = value  # the next access is a plain attribute
        return value

    def __dir__() -> list[str]:  # noqa: N807
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__

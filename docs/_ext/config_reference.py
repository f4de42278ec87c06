"""The configuration reference, generated from the pydantic schema at build time.

``.. config-reference::`` (a reST directive; in a MyST page, inside ``{eval-rst}``) walks
:class:`afsmc_pin.experiments.config.ExperimentConfig` field by field, nested sections
included, and then every plugin registry of the package (controllers, contact models,
surfaces, references, online estimators, events, plants), found by scanning the
sub-packages for :class:`afsmc_pin.registry.Registry` instances: a new registry or plugin
joins the page without an edit here. Each field gives its key, type, default (or
*required*), constraints and description; each section its docstring, through napoleon as
autodoc would.
"""

from __future__ import annotations

import importlib
import pkgutil
import re
import types
import typing
from typing import Any

import pydantic
from docutils import nodes
from docutils.statemachine import StringList
from house_docstrings import escape_bars, split_entries
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined
from sphinx.application import Sphinx
from sphinx.ext.napoleon import Config as NapoleonConfig
from sphinx.ext.napoleon.docstring import NumpyDocstring
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

#: Where in a config each registry's sections go, by the registry's ``kind``.
PLUGIN_KEYS = {
    "controller": "``controller`` (and each entry of ``controllers``)",
    "contact model": "``environment.contact``",
    "surface": "``environment.surface``, ``estimates.surface``",
    "reference": "``references.force``, ``references.position``, ``references.posture``, "
    "an event's reference",
    "online estimator": "``estimates.online``",
    "event": "each entry of ``events``",
    "plant": "``simulation.plant``",
}

_NAPOLEON = NapoleonConfig(napoleon_use_rtype=False)


def type_name(annotation: Any) -> str:
    """A field's type as a reader wants it: ``float | None``, ``list[float]``, one of …."""
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if annotation is type(None):
        return "None"
    if origin is typing.Annotated:
        return type_name(args[0])
    if origin is typing.Literal:
        return " | ".join(repr(arg) for arg in args)
    if origin in (typing.Union, types.UnionType):
        return " | ".join(type_name(arg) for arg in args)
    if origin is not None:
        name = getattr(origin, "__name__", str(origin))
        if args and args[-1] is Ellipsis:
            return f"{name}[{type_name(args[0])}, ...]"
        return f"{name}[{', '.join(type_name(arg) for arg in args)}]"
    if annotation is Any:
        return "any"
    return getattr(annotation, "__name__", str(annotation))


def model_of(annotation: Any) -> type[pydantic.BaseModel] | None:
    """The config section class a field holds (``Section`` or ``Section | None``), if any."""
    candidates = typing.get_args(annotation) or (annotation,)
    for candidate in candidates:
        if isinstance(candidate, type) and issubclass(candidate, pydantic.BaseModel):
            return candidate
    return None


def default_text(field: FieldInfo) -> str:
    """The default as YAML would write it, or *required*."""
    if field.is_required():
        return "*required*"
    if field.default_factory is not None:
        value = field.default_factory()  # type: ignore[call-arg]
    else:
        value = field.default
    if value is PydanticUndefined:
        return "*required*"
    if isinstance(value, pydantic.BaseModel):
        return "(section)"
    if value is None:
        return "none"
    text = repr(value) if not isinstance(value, str) else value or '""'
    return f"``{text}``"


def constraints_text(field: FieldInfo) -> str:
    """``> 0``, ``≥ 0, ≤ 1`` from the field's annotated constraints."""
    symbols = {"gt": ">", "ge": "≥", "lt": "<", "le": "≤"}
    parts = []
    for item in field.metadata:
        for name, symbol in symbols.items():
            value = getattr(item, name, None)
            if value is not None:
                parts.append(
                    f"{symbol} {value:g}" if isinstance(value, float) else f"{symbol} {value}"
                )
    return ", ".join(parts)


def cell(text: str) -> str:
    """One list-table cell: never empty, one line."""
    return escape_bars(" ".join(text.split())) or "\\-"


def docstring_lines(obj: Any) -> list[str]:
    """The object's docstring as reST (numpy sections through napoleon)."""
    doc = typing.cast(str, getattr(obj, "__doc__", None) or "")
    if not doc.strip():
        return []
    import inspect

    module = importlib.import_module(obj.__module__)
    entries = split_entries(inspect.cleandoc(doc).splitlines())
    lines = NumpyDocstring(entries, _NAPOLEON, what="class").lines()
    return [_ROLE.sub(lambda match: _absolute(match, module), escape_bars(line)) for line in lines]


#: A Python role with a plain target: ``:class:`~Name``` or ``:func:`name```.
_ROLE = re.compile(r":(py:)?(class|func|data|meth|attr|mod|exc|obj):`(~?)([A-Za-z_][\w.]*)`")


def _absolute(match: re.Match[str], module: Any) -> str:
    """A role whose target is a name of ``module``, made absolute (the page has no module)."""
    role, tilde, target = match.group(2), match.group(3), match.group(4)
    if target.startswith("afsmc_pin"):
        return match.group(0)
    value = module
    for part in target.split("."):
        value = getattr(value, part, None)
        if value is None:
            return match.group(0)
    home, qualname = getattr(value, "__module__", None), getattr(value, "__qualname__", None)
    if isinstance(home, str) and home.startswith("afsmc_pin") and isinstance(qualname, str):
        full = f"{home}.{qualname}"
    else:
        full = f"{module.__name__}.{target}"
    return f":{role}:`{tilde or '~'}{full}`"


def field_table(
    model: type[pydantic.BaseModel], prefix: str
) -> tuple[list[str], list[tuple[str, type]]]:
    """A list-table of ``model``'s fields, and the nested sections to describe after it."""
    lines = [
        ".. list-table::",
        "   :header-rows: 1",
        "   :widths: 25 25 15 35",
        "",
        "   * - key",
        "     - type",
        "     - default",
        "     - description, constraints",
    ]
    nested: list[tuple[str, type]] = []
    for name, field in model.model_fields.items():
        key = f"{prefix}{field.alias or name}"
        section = model_of(field.annotation)
        description = ", ".join(
            part for part in (field.description or "", constraints_text(field)) if part
        )
        if section is not None and section is not model:
            nested.append((key, section))
            description = f"section: see ``{key}`` below" + (
                f"; {description}" if description else ""
            )
        lines += [
            f"   * - ``{key}``",
            f"     - {cell(type_name(field.annotation))}",
            f"     - {cell(default_text(field))}",
            f"     - {cell(description)}",
        ]
    return lines, nested


def section_lines(key: str, model: type[pydantic.BaseModel], level: str) -> list[str]:
    """A titled section for ``model`` at ``key``, then its nested sections, one level down."""
    title = f"``{key}``" if key else model.__name__
    path = f"{model.__module__}.{model.__qualname__}"
    lines = [title, level * len(title), "", f"Schema: :class:`~{path}`", ""]
    lines += docstring_lines(model) + [""]
    table, nested = field_table(model, f"{key}." if key else "")
    lines += table + [""]
    seen = set()
    for child_key, child in nested:
        if child_key in seen:
            continue
        seen.add(child_key)
        lines += section_lines(child_key, child, level)
    return lines


def registries() -> list[Any]:
    """Every plugin registry of the package, found in its sub-packages' namespaces."""
    import afsmc_pin
    from afsmc_pin.registry import Registry

    found: dict[int, Any] = {}
    for info in pkgutil.walk_packages(afsmc_pin.__path__, "afsmc_pin."):
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if isinstance(value, Registry):
                found.setdefault(id(value), value)
    return sorted(found.values(), key=lambda registry: registry.kind)


def plugin_lines(registry: Any) -> list[str]:
    """A section per registry: where its sections go, then each plugin's parameters."""
    title = f"Plugins: {registry.kind}"
    where = PLUGIN_KEYS.get(registry.kind, f"sections of kind '{registry.kind}'")
    lines = [title, "-" * len(title), ""]
    lines += [
        f"Used in {where}: ``{{type: NAME, ...}}`` with NAME one of the registered names below "
        "or ``package.module:Class`` for your own (a subclass of "
        f":class:`~{registry.base.__module__}.{registry.base.__qualname__}`).",
        "",
    ]
    for name in registry.names():
        cls = registry.get(name)
        heading = f"``{name}``"
        lines += [heading, "~" * len(heading), ""]
        lines += [f"Class: :class:`~{cls.__module__}.{cls.__qualname__}`.", ""]
        summary = (cls.__doc__ or "").strip().split("\n\n")[0]
        if summary:
            lines += [escape_bars(" ".join(summary.split())), ""]
        params = getattr(cls, "Params", None)
        if isinstance(params, type) and issubclass(params, pydantic.BaseModel):
            if params.model_fields:
                path = f"{params.__module__}.{params.__qualname__}"
                lines += [f"Parameters (:class:`~{path}`):", ""]
                table, _ = field_table(params, "")
                lines += table + [""]
            else:
                lines += ["No parameters.", ""]
    return lines


class ConfigReference(SphinxDirective):
    """``.. config-reference::``: the experiment schema, then every plugin registry."""

    has_content = False

    def run(self) -> list[nodes.Node]:
        """Build the reference as reST and parse it in place (titles allowed)."""
        from afsmc_pin.experiments.config import ExperimentConfig

        lines = section_lines("", ExperimentConfig, "-")
        for registry in registries():
            lines += plugin_lines(registry)
        self.env.note_dependency(__file__)
        container = nodes.section()
        container.document = self.state.document
        saved = dict(self.env.ref_context)
        try:
            self.env.ref_context.pop("py:module", None)
            nested_parse_with_titles(
                self.state, StringList(lines, source="config-reference"), container
            )
        finally:
            self.env.ref_context.clear()
            self.env.ref_context.update(saved)
        return list(container.children)


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the directive."""
    app.add_directive("config-reference", ConfigReference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

"""The house's docstrings as Sphinx reads them; cross-references that must resolve.

- Parameters and attributes are written ``name : what it is [unit].`` on one line (the
  description where numpy's style puts a type). Before napoleon reads a docstring, such a
  line becomes ``name`` with its description indented below it, so the description is not
  taken for a type (which Sphinx would try to cross-reference word by word).
- ``|x|`` is an absolute value, never a reST substitution: escaped outside literals.

- A Python reference (``{py:func}`` …) written in a hand-written page (anything outside
  ``api/``) that does not resolve is a warning, so ``sphinx-build -W`` fails: a theory page
  that names the function implementing an equation breaks loudly when the function moves.
  References inside the generated API pages keep Sphinx's default (type annotations name
  NumPy and Pinocchio types that have no page here).
- ``ERRATA n`` in a docstring links to item n of ``theory/errata``; a bare ``ERRATA`` to
  the page.
"""

from __future__ import annotations

import re
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

#: Section headers of numpy docstrings whose entries are ``name : description``.
_ENTRY_SECTIONS = {"parameters", "attributes", "other parameters", "keys"}
_UNDERLINE = re.compile(r"\s*-{3,}\s*$")
_ENTRY = re.compile(r"^(\s*)(\*{0,2}[A-Za-z_][\w, *]*?)\s+:\s+(.+)$")
_BAR = re.compile(r"(?<!\\)\|")


def split_entries(lines: list[str]) -> list[str]:
    """``name : description`` entries of numpy sections as ``name`` + indented description."""
    out: list[str] = []
    section_indent: str | None = None
    for index, line in enumerate(lines):
        following = lines[index + 1] if index + 1 < len(lines) else ""
        if _UNDERLINE.match(following) and line.strip():
            named = line.strip().lower() in _ENTRY_SECTIONS
            section_indent = line[: len(line) - len(line.lstrip())] if named else None
            out.append(line)
            continue
        at_section_indent = (
            section_indent is not None
            and line.strip()
            and (line[: len(line) - len(line.lstrip())] == section_indent)
        )
        if at_section_indent and out and not out[-1].strip() and not _ENTRY.match(line):
            # Prose after the last entry: two blank lines end napoleon's section.
            out.append("")
            section_indent = None
        match = _ENTRY.match(line) if section_indent is not None else None
        if match and match.group(1) == section_indent and not _UNDERLINE.match(line):
            indent, name, description = match.groups()
            out += [f"{indent}{name}", f"{indent}    {description}"]
        else:
            out.append(line)
    return out


def returns_as_field(lines: list[str]) -> list[str]:
    """A ``Returns``/``Yields`` section of prose as one ``:returns:`` field.

    The house writes what a function returns as a sentence (``Joint torques τ [N·m], (n,):
    the controller's own buffer ...``); napoleon would take the text before its colon for a
    type.
    """
    out: list[str] = []
    index = 0
    while index < len(lines):
        line = lines[index]
        following = lines[index + 1] if index + 1 < len(lines) else ""
        header = line.strip().lower()
        if header in ("returns", "yields") and _UNDERLINE.match(following):
            indent = line[: len(line) - len(line.lstrip())]
            body: list[str] = []
            index += 2
            while index < len(lines):
                after = lines[index + 1] if index + 1 < len(lines) else ""
                if lines[index].strip() and _UNDERLINE.match(after):
                    break
                body.append(lines[index])
                index += 1
            while body and not body[-1].strip():
                body.pop()
            text = [part.strip() for part in body if part.strip()]
            if text:
                out += ["", ""]  # two blank lines end the section before it
                out.append(f"{indent}:{header}: {text[0]}")
                out += [f"{indent}    {part}" for part in text[1:]]
                out.append("")
            continue
        out.append(line)
        index += 1
    return out


def escape_bars(line: str) -> str:
    """``|`` outside literals escaped, except a line block or a grid table's own bars."""
    stripped = line.lstrip()
    if stripped == "|" or stripped.startswith(("| ", "+-", "+=")):
        return line
    pieces, last = [], 0
    for literal in _LITERAL.finditer(line):
        pieces.append(_BAR.sub(r"\\|", line[last : literal.start()]))
        pieces.append(literal.group(0))
        last = literal.end()
    pieces.append(_BAR.sub(r"\\|", line[last:]))
    return "".join(pieces)


#: ``ERRATA 4``, ``ERRATA``, not ``ERRATA_CHOICES``; not inside a literal.
_ERRATA = re.compile(r"(?<![\w`])ERRATA(?:\s+(\d+))?(?![\w`])")
_LITERAL = re.compile(r"``.*?``|`[^`]*`")


def link_errata(line: str) -> str:
    """``line`` with each ``ERRATA n`` outside literals made a reference to the errata page."""

    def replace(match: re.Match[str]) -> str:
        number = match.group(1)
        if number:
            return f":ref:`ERRATA {number} <errata-{number}>`"
        return ":doc:`ERRATA </theory/errata>`"

    pieces, last = [], 0
    for literal in _LITERAL.finditer(line):
        pieces.append(_ERRATA.sub(replace, line[last : literal.start()]))
        pieces.append(literal.group(0))
        last = literal.end()
    pieces.append(_ERRATA.sub(replace, line[last:]))
    return "".join(pieces)


def process_docstring(
    app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]
) -> None:
    """Autodoc hook, before napoleon: entries split, bars escaped, ERRATA linked.

    An attribute's first line is never ``type: description`` here (napoleon would read the
    text before a colon as a type): a blank line in front keeps it a description.
    """
    lines[:] = [link_errata(escape_bars(line)) for line in returns_as_field(split_entries(lines))]
    if what in ("attribute", "property", "data") and lines and lines[0].strip():
        lines.insert(0, "")


def skip_member(
    app: Sphinx, what: str, name: str, obj: Any, skip: bool, options: Any
) -> bool | None:
    """Skip a named tuple's field accessors: its ``Attributes`` section documents them."""
    if what == "class" and (getattr(obj, "__doc__", "") or "").startswith("Alias for field number"):
        return True
    return None


def canonical_name(target: str) -> str | None:
    """Where the object a dotted public name gives is defined, or None if it gives nothing.

    ``afsmc_pin.controllers.AFSMC`` → ``afsmc_pin.controllers.afsmc.AFSMC``.
    """
    import importlib

    parts = target.split(".")
    for split in range(len(parts), 0, -1):
        try:
            value: Any = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        try:
            for name in parts[split:]:
                value = getattr(value, name)
        except AttributeError:
            return None
        module, qualname = getattr(value, "__module__", None), getattr(value, "__qualname__", None)
        if isinstance(module, str) and isinstance(qualname, str):
            return f"{module}.{qualname}"
        return None
    return None


def missing_reference(
    app: Sphinx, env: Any, node: nodes.Element, contnode: nodes.Node
) -> nodes.Node | None:
    """A public name resolves to its definition; else warn, from a hand-written page.

    The API reference documents each object where it is defined; a page may name it by the
    path users import (``afsmc_pin.controllers.Feedback``): that resolves to the definition.
    A name that gives no object, or one that is not documented, is a warning.
    """
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    canonical = canonical_name(target) if target.startswith("afsmc_pin") else None
    if canonical is not None and canonical != target:
        domain = env.get_domain("py")
        found = domain.resolve_xref(
            env, node.get("refdoc", ""), app.builder, node.get("reftype"), canonical, node,
            contnode,
        )  # fmt: skip
        if found is not None:
            return found
    document = node.get("refdoc", "")
    if document.startswith("api/"):
        return None
    logger.warning(
        "unresolved Python reference %s:%s (moved or renamed?)",
        node.get("reftype"), node.get("reftarget"), location=node, type="ref", subtype="py",
    )  # fmt: skip
    return None


def modules_first() -> None:
    """autosummary: a dotted name that is a module means the module.

    ``afsmc_pin.controllers`` re-exports the function ``reference_motion`` of the module
    ``afsmc_pin.controllers.reference_motion``; autosummary's lookup tries the attribute
    first and documented the module as that function. A name importable as a module is the
    module here, as Python's import system says.
    """
    import importlib
    import importlib.util
    import sys

    from sphinx.ext import autosummary

    original = autosummary._import_by_name

    def import_by_name(name: str, grouped_exception: bool = True) -> tuple[Any, Any, str]:
        try:
            if importlib.util.find_spec(name) is not None:
                importlib.import_module(name)
                return sys.modules[name], None, name
        except (ImportError, ValueError):
            pass
        return original(name, grouped_exception)

    autosummary._import_by_name = import_by_name


def setup(app: Sphinx) -> dict[str, Any]:
    """Connect the hooks (autodoc's events need autodoc)."""
    app.setup_extension("sphinx.ext.autodoc")
    modules_first()
    app.connect("autodoc-process-docstring", process_docstring, priority=100)
    app.connect("autodoc-skip-member", skip_member)
    app.connect("missing-reference", missing_reference, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

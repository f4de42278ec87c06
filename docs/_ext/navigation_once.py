"""furo's sidebar navigation computed once per build, then fitted to each page.

furo builds the sidebar of every page from Sphinx's global toctree of that page (resolved,
copied and rendered: the whole tree of ~220 pages) and re-parses it with BeautifulSoup to add
its checkboxes: about a third of the build's CPU, for trees that differ only in two ways.
Between pages, Sphinx changes each link's target relative to the page, and marks the page's
own entry (``current`` on its ``li``, ``a`` and every enclosing ``ul`` and ``li``, ``href="#"``
on its link) where furo then ticks the checkboxes of the marked ``li`` and adds
``current-page`` to the last one.

Here furo's tree is computed once, for the root page (where no entry is the current page and
links are relative to the top folder), cut into tags, and each page gets a copy with its links
made relative by Sphinx's own ``relative_uri`` and its entry and ancestors marked. The first
page of each folder (and of each folder's pages with and without children) is also computed
by furo itself and compared: a difference is a warning (an error under ``-W``), and the page
keeps furo's tree. Without furo's ``_compute_navigation_tree`` (another furo) or for another
builder than ``html``, furo runs as it is.
"""

from __future__ import annotations

import posixpath
import re
from dataclasses import dataclass, field
from typing import Any

from sphinx.application import Sphinx
from sphinx.util import logging
from sphinx.util.osutil import relative_uri

logger = logging.getLogger(__name__)

_TAG = re.compile(r"<(/?)(ul|li|a|input)\b([^>]*)>")
_HREF = re.compile(r'href="([^"]*)"')


@dataclass
class _Entry:
    """A link of the tree: where its tag is, and the ``li``/``ul``/``input`` tags around it."""

    token: int
    href: str
    enclosing: list[int] = field(default_factory=list)  # li and ul tags, innermost last
    checkboxes: list[int] = field(default_factory=list)  # of the enclosing li, if any
    has_children: bool = False


class _Tree:
    """furo's tree of the root page, as tokens (tags and the text between them)."""

    def __init__(self, html: str) -> None:
        self.tokens: list[str] = []
        self.entries: list[_Entry] = []
        stack: list[int] = []  # open li and ul tags
        checkbox_of: dict[int, int] = {}  # li token → its checkbox token
        position = 0
        for match in _TAG.finditer(html):
            self.tokens.append(html[position : match.start()])
            position = match.end()
            index = len(self.tokens)
            self.tokens.append(match.group(0))
            closing, tag, attributes = match.groups()
            if tag in ("ul", "li"):
                if closing:
                    stack.pop()
                else:
                    stack.append(index)
            elif tag == "input" and "toctree-checkbox" in attributes and stack:
                checkbox_of[stack[-1]] = index
            elif tag == "a" and not closing:
                href = _HREF.search(attributes)
                self.entries.append(_Entry(index, href.group(1) if href else "", list(stack)))
        self.tokens.append(html[position:])
        for entry in self.entries:
            entry.checkboxes = [checkbox_of[i] for i in entry.enclosing if i in checkbox_of]
            entry.has_children = bool(entry.enclosing) and entry.enclosing[-1] in checkbox_of

    def for_page(self, page_uri: str) -> str:
        """The tree as Sphinx and furo make it for the page at ``page_uri`` (``user/x.html``)."""
        tokens = list(self.tokens)
        current = [entry for entry in self.entries if entry.href == page_uri]
        for entry in self.entries:
            if "://" in entry.href or entry.href.startswith(("#", "/")) or not entry.href:
                continue
            target = relative_uri(page_uri, entry.href) or "#"
            tokens[entry.token] = tokens[entry.token].replace(
                f'href="{entry.href}"', f'href="{target}"', 1
            )
        marked: list[int] = []
        for entry in current:
            tokens[entry.token] = tokens[entry.token].replace('class="', 'class="current ', 1)
            for index in entry.enclosing:
                if index not in marked:
                    marked.append(index)
            for index in entry.checkboxes:
                tokens[index] = tokens[index].replace(' class="', ' checked="" class="', 1)
        for index in marked:
            tag = tokens[index]
            if tag.startswith("<ul"):
                tokens[index] = '<ul class="current"' + tag[3:] if tag == "<ul>" else tag
            else:  # <li class="toctree-lN ..."> → "toctree-lN current ..."
                tokens[index] = re.sub(r'class="(toctree-l\d+)', r'class="\1 current', tag, count=1)
        last_li = max((i for i in marked if tokens[i].startswith("<li")), default=None)
        if last_li is not None:
            tokens[last_li] = tokens[last_li].replace('">', ' current-page">', 1)
        return "".join(tokens)


def _install(app: Sphinx) -> None:
    try:
        import furo
    except ImportError:
        return
    # furo's own function (a second build in this process finds it patched).
    original = getattr(furo, "_furo_navigation_tree", None) or getattr(
        furo, "_compute_navigation_tree", None
    )
    if original is None or app.builder.name != "html" or app.config.html_theme != "furo":
        return
    builder = app.builder
    state: dict[str, Any] = {"tree": None, "checked": set()}

    def root_tree() -> _Tree:
        if state["tree"] is None:
            root = app.config.root_doc
            context = {"toctree": lambda **kwargs: builder._get_local_toctree(root, **kwargs)}
            state["tree"] = _Tree(original(context))
        return state["tree"]

    def navigation_tree(context: dict[str, Any]) -> str:
        if "toctree" not in context or "pagename" not in context:
            return original(context)
        page_uri = builder.get_target_uri(context["pagename"])
        tree = root_tree()
        fitted = tree.for_page(page_uri)
        own = [entry.has_children for entry in tree.entries if entry.href == page_uri]
        kind = (posixpath.dirname(page_uri), tuple(own))
        if kind not in state["checked"]:
            state["checked"].add(kind)
            expected = original(context)
            if fitted != expected:
                logger.warning(
                    "navigation_once: the sidebar fitted to %s differs from furo's; "
                    "docs/_ext/navigation_once.py needs updating for this Sphinx/furo",
                    context["pagename"],
                )
                return expected
        return fitted

    furo._furo_navigation_tree = original
    furo._compute_navigation_tree = navigation_tree


def setup(app: Sphinx) -> dict[str, Any]:
    """Patch furo once the builder is known."""
    app.connect("builder-inited", _install)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

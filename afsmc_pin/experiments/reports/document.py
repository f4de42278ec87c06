"""A small document model written both as Markdown and as self-contained HTML.

The report is a list of blocks; :func:`to_markdown` links the figures as files next to
``report.md``, :func:`to_html` embeds them as base64 PNGs so ``report.html`` stands alone.
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from afsmc_pin.experiments.reports.markdown import markdown_table


class Heading(NamedTuple):
    """A section title (level 1 is the document's title)."""

    text: str
    level: int = 2


class Paragraph(NamedTuple):
    """A paragraph: `code` in backquotes, **bold** and *italic* as in Markdown."""

    text: str


class Table(NamedTuple):
    """A table: header cells and rows of cells (already formatted)."""

    header: Sequence[str]
    rows: Sequence[Sequence[str]]


class Image(NamedTuple):
    """A PNG figure and its caption."""

    path: Path
    caption: str


class Code(NamedTuple):
    """A block of commands or output, shown verbatim."""

    text: str


Block = Heading | Paragraph | Table | Image | Code


def to_markdown(blocks: Sequence[Block], base_dir: Path) -> str:
    """Markdown; images are linked relative to ``base_dir`` (where report.md goes)."""
    lines: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            lines += ["#" * block.level + " " + block.text, ""]
        elif isinstance(block, Paragraph):
            lines += [block.text, ""]
        elif isinstance(block, Table):
            lines += [*markdown_table(block.header, block.rows), ""]
        elif isinstance(block, Image):
            relative = Path(block.path).resolve().relative_to(Path(base_dir).resolve())
            lines += [f"![{block.caption}]({relative.as_posix()})", "", f"*{block.caption}*", ""]
        else:
            lines += ["```", block.text.rstrip("\n"), "```", ""]
    return "\n".join(lines)


def to_html(blocks: Sequence[Block], title: str) -> str:
    """One self-contained HTML page (figures embedded as base64 PNG)."""
    body: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            body.append(f"<h{block.level}>{html.escape(block.text)}</h{block.level}>")
        elif isinstance(block, Paragraph):
            body.append(f"<p>{_inline_code(block.text)}</p>")
        elif isinstance(block, Table):
            head = "".join(f"<th>{html.escape(c)}</th>" for c in block.header)
            rows = "".join(
                "<tr>" + "".join(f"<td>{_inline_code(c)}</td>" for c in row) + "</tr>"
                for row in block.rows
            )
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif isinstance(block, Image):
            data = base64.b64encode(Path(block.path).read_bytes()).decode("ascii")
            caption = html.escape(block.caption)
            body.append(
                f'<figure><img alt="{caption}" src="data:image/png;base64,{data}">'
                f"<figcaption>{caption}</figcaption></figure>"
            )
        else:
            body.append(f"<pre>{html.escape(block.text)}</pre>")
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head>\n<body>\n"
        + "\n".join(body)
        + "\n</body></html>\n"
    )


_STYLE = (
    "body{font-family:system-ui,sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;"
    "line-height:1.45}table{border-collapse:collapse;margin:1em 0;font-size:0.9em}"
    "td,th{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}"
    "th{background:#f2f2f2}img{max-width:100%}figcaption{font-style:italic;color:#444}"
    "pre{background:#f6f6f6;padding:0.7em;overflow-x:auto}code{background:#f2f2f2}"
)


def _inline_code(text: str) -> str:
    """Escape text for HTML; `code` becomes <code>, **bold** <strong>, *italic* <em>."""
    parts = str(text).split("`")
    return "".join(
        f"<code>{html.escape(part)}</code>" if i % 2 else _emphasis(html.escape(part))
        for i, part in enumerate(parts)
    )


def _emphasis(text: str) -> str:
    text = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", text)
    return re.sub(r"(?<![\w*])\*(\S.*?)\*(?![\w*])", r"<em>\1</em>", text)

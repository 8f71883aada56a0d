"""A small document model rendered twice: to Markdown (here) and to HTML (:mod:`.html`).

Building the report once as blocks and rendering it twice keeps
``report.md`` and ``report.html`` saying the same thing. Inline text uses a
tiny Markdown subset that both renderers understand: ```code```,
``**bold**`` and ``[text](href)``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

__all__ = [
    "Block",
    "BulletList",
    "Document",
    "Figure",
    "Gallery",
    "Paragraph",
    "Section",
    "Table",
    "to_markdown",
]


@dataclass
class Paragraph:
    """One paragraph of inline text."""

    text: str


@dataclass
class BulletList:
    """A bulleted list of inline texts."""

    items: list[str]


@dataclass
class Table:
    """A table of already-formatted cells; the first column is left-aligned, the rest right."""

    headers: list[str]
    rows: list[list[str]]
    caption: str = ""


@dataclass
class Figure:
    """A PNG written next to ``report.md`` as ``filename`` and embedded in the HTML."""

    filename: str
    png: bytes
    caption: str


@dataclass
class Gallery:
    """Episode pictures: ``(caption, relative path, PNG bytes)``; the first ``embed`` are shown."""

    items: list[tuple[str, str, bytes]]
    embed: int = 12


Block = Paragraph | BulletList | Table | Figure | Gallery


@dataclass
class Section:
    """A titled list of blocks."""

    title: str
    blocks: list[Block] = field(default_factory=list)

    @property
    def anchor(self) -> str:
        """The fragment GitHub gives the heading (lower case, dashes), also the HTML ``id``."""
        return re.sub(r"[^a-z0-9 _-]", "", self.title.lower()).replace(" ", "-")


@dataclass
class Document:
    """The whole report."""

    title: str
    intro: list[Block] = field(default_factory=list)
    sections: list[Section] = field(default_factory=list)


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _md_table(table: Table) -> list[str]:
    out = []
    if table.caption:
        out += [f"*{table.caption}*", ""]
    out.append("| " + " | ".join(_md_cell(h) for h in table.headers) + " |")
    out.append("|" + "|".join([":---"] + ["---:"] * (len(table.headers) - 1)) + "|")
    out += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in table.rows]
    return out


def _md_block(block: Block) -> list[str]:
    if isinstance(block, Paragraph):
        return [block.text]
    if isinstance(block, BulletList):
        return [f"- {item}" for item in block.items]
    if isinstance(block, Table):
        return _md_table(block)
    if isinstance(block, Figure):
        return [f"![{block.caption}]({block.filename})", "", f"*{block.caption}*"]
    out = []
    for k, (caption, path, _) in enumerate(block.items):
        out.append(f"- [{caption}]({path})")
        if k < block.embed:
            out.append(f"\n  ![{caption}]({path})\n")
    return out


def to_markdown(doc: Document) -> str:
    """The document as GitHub-flavoured Markdown (figures referenced by file name)."""
    lines = [f"# {doc.title}", ""]
    for block in doc.intro:
        lines += [*_md_block(block), ""]
    if len(doc.sections) > 2:
        lines += [f"- [{s.title}](#{s.anchor})" for s in doc.sections] + [""]
    for section in doc.sections:
        lines += [f"## {section.title}", ""]
        for block in section.blocks:
            lines += [*_md_block(block), ""]
    return "\n".join(lines).rstrip() + "\n"

"""The report as one self-contained HTML file: inline CSS, images as base64 data URIs.

Nothing is fetched when the file is opened (no scripts, fonts or style
sheets from elsewhere), so it can be mailed or attached as it is. Episode
pictures beyond a gallery's ``embed`` count are linked by relative path
instead of embedded, to keep the file small on large runs.
"""

from __future__ import annotations

import base64
import html
import re

from skillnav_core.report.document import (
    Block,
    BulletList,
    Document,
    Figure,
    Paragraph,
    Table,
)

__all__ = ["data_uri", "inline", "to_html"]

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 1150px; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #333; padding-bottom: .2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: .15em; margin-top: 1.8em; }
table { border-collapse: collapse; margin: .6em 0 1.2em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: .25em .6em; }
th { background: #f0f0f0; }
td { text-align: right; font-variant-numeric: tabular-nums; }
td:first-child, th:first-child { text-align: left; }
tr:nth-child(even) td { background: #fafafa; }
caption { caption-side: top; text-align: left; font-style: italic; padding-bottom: .3em; }
code { background: #f3f3f3; padding: 0 .25em; border-radius: 3px; font-size: 0.95em; }
figure { margin: 1em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-style: italic; color: #555; }
nav ul { columns: 2; }
.gallery figure { display: inline-block; vertical-align: top; width: 48%; margin-right: 1%; }
"""

_INLINE = re.compile(r"`([^`]+)`|\*\*([^*]+)\*\*|\[([^\]]+)\]\(([^)\s]+)\)")


def data_uri(png: bytes) -> str:
    """A PNG as a ``data:`` URI."""
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def inline(text: str) -> str:
    """Escape ``text`` and turn the inline Markdown subset into HTML."""
    out, pos = [], 0
    for m in _INLINE.finditer(text):
        out.append(html.escape(text[pos : m.start()]))
        code, bold, label, href = m.groups()
        if code is not None:
            out.append(f"<code>{html.escape(code)}</code>")
        elif bold is not None:
            out.append(f"<strong>{html.escape(bold)}</strong>")
        else:
            out.append(f'<a href="{html.escape(href, quote=True)}">{html.escape(label)}</a>')
        pos = m.end()
    out.append(html.escape(text[pos:]))
    return "".join(out)


def _table(table: Table) -> str:
    head = "".join(f"<th>{inline(h)}</th>" for h in table.headers)
    body = "".join(
        "<tr>" + "".join(f"<td>{inline(c)}</td>" for c in row) + "</tr>" for row in table.rows
    )
    caption = f"<caption>{inline(table.caption)}</caption>" if table.caption else ""
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _figure(png: bytes, caption: str, alt: str | None = None) -> str:
    alt = html.escape(caption if alt is None else alt, quote=True)
    return (
        f'<figure><img alt="{alt}" src="{data_uri(png)}">'
        f"<figcaption>{inline(caption)}</figcaption></figure>"
    )


def _block(block: Block) -> str:
    if isinstance(block, Paragraph):
        return f"<p>{inline(block.text)}</p>"
    if isinstance(block, BulletList):
        return "<ul>" + "".join(f"<li>{inline(i)}</li>" for i in block.items) + "</ul>"
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Figure):
        return _figure(block.png, block.caption)
    shown = [
        _figure(png, f"[{cap}]({path})", alt=cap) for cap, path, png in block.items[: block.embed]
    ]
    rest = block.items[block.embed :]
    out = f'<div class="gallery">{"".join(shown)}</div>'
    if rest:
        links = "".join(
            f'<li><a href="{html.escape(p, quote=True)}">{html.escape(c)}</a></li>'
            for c, p, _ in rest
        )
        out += f"<p>{len(rest)} more pictures (files next to this report):</p><ul>{links}</ul>"
    return out


def to_html(doc: Document) -> str:
    """The document as one HTML page."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(doc.title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{html.escape(doc.title)}</h1>",
    ]
    parts += [_block(b) for b in doc.intro]
    if len(doc.sections) > 2:
        toc = "".join(
            f'<li><a href="#{s.anchor}">{html.escape(s.title)}</a></li>' for s in doc.sections
        )
        parts.append(f"<nav><ul>{toc}</ul></nav>")
    for section in doc.sections:
        parts.append(f'<h2 id="{section.anchor}">{html.escape(section.title)}</h2>')
        parts += [_block(b) for b in section.blocks]
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"

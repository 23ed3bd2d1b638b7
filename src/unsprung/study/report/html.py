"""``report.html``: the comparison's ``summary.md`` as one self-contained HTML page.

The summary is markdown of a small, known form — headings, pipe tables, bullet lists,
paragraphs, ``![alt](file.png)`` lines, ``[text](#anchor)`` links, ``**bold**``, ``*italic*``
and ``code`` — so it is
converted here rather than with a markdown library. Every image the summary names is
embedded as a base64 ``data:`` URI, so the page reads offline and can be mailed alone; an
image that is not there is left out with its caption.
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f2f2f2; }
tr.thesis td { color: #555; font-style: italic; background: #fafafa; }
img { max-width: 100%; border: 1px solid #eee; margin: 0.5em 0; }
code { background: #f4f4f4; padding: 0 0.2em; }
"""

_IMAGE = re.compile(r"^!\[(?P<alt>[^\]]*)\]\((?P<src>[^)]+)\)$")
_LINK = re.compile(r"\[([^\]]+)\]\((#[^)\s]+)\)")


def anchor(heading: str) -> str:
    """The anchor of a heading as GitHub makes it (so one link serves ``summary.md`` and
    ``report.html``): lower case, punctuation dropped, spaces as hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _inline(text: str) -> str:
    text = html.escape(text, quote=False)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    text = _LINK.sub(r'<a href="\2">\1</a>', text)
    text = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", text)
    return re.sub(r"(?<![\w*])\*([^*]+)\*(?![\w*])", r"<em>\1</em>", text)


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _table(lines: list[str]) -> str:
    head, body = _cells(lines[0]), [_cells(ln) for ln in lines[2:]]
    out = ["<table>", "<tr>" + "".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr>"]
    for row in body:
        thesis = ' class="thesis"' if row and row[0].startswith("*") else ""
        out.append(f"<tr{thesis}>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>")
    return "\n".join(out + ["</table>"])


def _image(alt: str, src: str, base: Path) -> str:
    path = base / src
    if not path.is_file():
        return ""
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<p><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}"></p>'


def to_html(markdown: str, base: Path, title: str = "unsprung comparison") -> str:
    """The page for ``markdown``; images are read from ``base``."""
    lines = markdown.splitlines()
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            heading = line[level:].strip()
            out.append(f'<h{level} id="{anchor(heading)}">{_inline(heading)}</h{level}>')
        elif line.startswith("|"):
            j = i
            while j < len(lines) and lines[j].startswith("|"):
                j += 1
            out.append(_table(lines[i:j]))
            i = j
            continue
        elif line.startswith("- "):
            items = []
            while i < len(lines) and lines[i].startswith("- "):
                text = lines[i][2:]
                i += 1
                while i < len(lines) and lines[i].startswith("  ") and lines[i].strip():
                    text += " " + lines[i].strip()
                    i += 1
                items.append(f"<li>{_inline(text)}</li>")
            out.append("<ul>\n" + "\n".join(items) + "\n</ul>")
            continue
        elif (m := _IMAGE.match(line.strip())) is not None:
            out.append(_image(m["alt"], m["src"], base))
        elif line.strip():
            para = [line.strip()]
            while (
                i + 1 < len(lines)
                and lines[i + 1].strip()
                and not lines[i + 1].startswith(("#", "|", "- ", "!["))
            ):
                i += 1
                para.append(lines[i].strip())
            out.append(f"<p>{_inline(' '.join(para))}</p>")
        i += 1
    body = "\n".join(o for o in out if o)
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
        f"{body}\n</body>\n</html>\n"
    )

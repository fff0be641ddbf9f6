"""Report pages: Markdown and HTML tables, standalone HTML pages, text made safe for RST.

Pure functions on already-loaded tables and texts (the workflow's report pages: Table 3, the
errata, the verdict table; the replication's validation tables build on
:func:`markdown_table`). Data written into reStructuredText (the Snakemake report's captions
and landing page) go through :func:`rst_escape`, so that a ``|x|`` or a ``*`` in a claim
is text, not markup.
"""

from __future__ import annotations

import html
import re
from collections.abc import Iterable, Sequence

__all__ = [
    "html_page",
    "html_table",
    "markdown_page",
    "markdown_table",
    "rst_escape",
    "tally",
]

# Every ASCII punctuation character: a backslash before any of them makes it literal text in
# reStructuredText (inline markup, substitutions, references, roles, list and section markers).
_RST_SPECIAL = re.compile(r"([!-/:-@\[-`{-~])")


_STYLE = (
    "body{font-family:'DejaVu Sans',Arial,sans-serif;font-size:14px;line-height:1.45;"
    "max-width:62em;margin:1em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:0.6em 0}"
    "th,td{border:1px solid #bbb;padding:0.2em 0.55em;vertical-align:top}"
    "th{background:#f0f0f0}"
    "code{background:#f4f4f4;padding:0 0.2em}"
    "h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.4em}"
)


def markdown_table(
    header: Sequence[str], rows: Iterable[Sequence[object]], align: str | None = None
) -> list[str]:
    """The lines of a Markdown (pipe) table, cells as given; ``|`` inside a cell escaped.

    Written here rather than with ``pandas.DataFrame.to_markdown``: that needs the
    ``tabulate`` package, pads every cell to its column's widest (the claims' statements run
    to ~140 characters), does not escape ``|`` in a cell, and the tables' cells are composed
    by hand anyway (bold flags, joined frequencies).

    Parameters
    ----------
    header : sequence of str
        Column titles.
    rows : iterable of sequences
        The cells of each row (``str()`` of each is written).
    align : str, optional
        One letter per column, ``l`` (left, the default) or ``r`` (right).

    Returns
    -------
    list of str
        Header line, rule line, one line per row (no trailing newline).

    Raises
    ------
    ValueError
        If ``align`` does not give one ``l``/``r`` per column.
    """
    align = align or "l" * len(header)
    if len(align) != len(header) or set(align) - {"l", "r"}:
        raise ValueError(f"align = {align!r}: expected one of l, r per column ({len(header)})")

    def line(cells: Sequence[object]) -> str:
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    rule = "|" + "".join("---:|" if a == "r" else "---|" for a in align)
    return [line(header), rule, *(line(r) for r in rows)]


def rst_escape(text: object) -> str:
    """``text`` as reStructuredText that renders to exactly that text, on one line.

    Every ASCII punctuation character is escaped with a backslash (``|x|`` would otherwise be
    a substitution reference, ``*`` emphasis, ``name_`` a hyperlink reference, a leading
    ``-`` a list item); runs of whitespace, line breaks included, become one space (a line
    break could start a block).

    Parameters
    ----------
    text : object
        The data (``str()`` of it is escaped).

    Returns
    -------
    str
        The escaped text, for an RST paragraph, list item or table cell (not for a literal
        block, where a backslash is a backslash).
    """
    return _RST_SPECIAL.sub(r"\\\1", " ".join(str(text).split()))


def tally(values: Iterable[object]) -> str:
    """How often each value occurs, most frequent first: ``"44 reproduced, 19 not reproduced"``.

    Parameters
    ----------
    values : iterable
        The values (``str()`` of each, stripped, is counted); ties keep the order of first
        appearance.

    Returns
    -------
    str
        ``"<count> <value>"`` joined by ``", "``; ``"none"`` for no values.
    """
    counts: dict[str, int] = {}
    for v in values:
        key = str(v).strip()
        counts[key] = counts.get(key, 0) + 1
    ranked = sorted(counts.items(), key=lambda kv: -kv[1])  # stable: ties in first-seen order
    return ", ".join(f"{n} {v}" for v, n in ranked) or "none"


def html_table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """An HTML ``<table>`` of the cells as text (``str()`` of each, HTML-escaped).

    Parameters
    ----------
    header : sequence of str
        Column titles.
    rows : iterable of sequences
        The cells of each row, as many as ``header``.

    Returns
    -------
    str
        The table element.

    Raises
    ------
    ValueError
        If a row has another number of cells than ``header`` (the row's position is named).
    """
    out = ["<table>", "<thead><tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header)]
    out.append("</tr></thead>\n<tbody>")
    for i, row in enumerate(rows):
        cells = list(row)
        if len(cells) != len(header):
            raise ValueError(
                f"row {i}: {len(cells)} cells, expected {len(header)} (one per column of "
                f"{list(header)})"
            )
        out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def html_page(body: str, title: str) -> str:
    """A standalone HTML page (the report pages' style) around an HTML ``body``.

    Parameters
    ----------
    body : str
        HTML (not escaped: build it with :func:`html_table` or escape the text yourself).
    title : str
        The page's title (escaped).

    Returns
    -------
    str
        The HTML page.
    """
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n"
        f"<body>\n{body}\n</body>\n</html>\n"
    )


def markdown_page(text: str, title: str) -> str:
    """A standalone HTML page of a Markdown text (tables and fenced code included).

    Uses the ``markdown`` package (Python-Markdown); the output is deterministic, so reruns
    are byte-identical.

    Parameters
    ----------
    text : str
        Markdown.
    title : str
        The page's title.

    Returns
    -------
    str
        The HTML page.

    Raises
    ------
    ImportError
        If the ``markdown`` package is not installed.
    """
    try:
        import markdown
    except ImportError as exc:  # pragma: no cover - a dependency of environment.txt
        raise ImportError(
            "railride.report.markdown_page needs the 'markdown' package (environment.txt)"
        ) from exc
    body = markdown.markdown(text, extensions=["tables", "fenced_code"], output_format="html")
    return html_page(body, title)

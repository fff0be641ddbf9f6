"""Markdown tables and Markdown documents rendered as standalone HTML pages.

Pure functions on already-loaded tables and texts (the workflow's report pages: Table 3, the
errata; the replication's validation tables build on :func:`markdown_table`).
"""

from __future__ import annotations

import html
from collections.abc import Iterable, Sequence

__all__ = [
    "markdown_page",
    "markdown_table",
]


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
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n"
        f"<body>\n{body}\n</body>\n</html>\n"
    )

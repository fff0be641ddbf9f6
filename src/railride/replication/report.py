"""The replication's pages: the validation table (Markdown, HTML) and the report's verdict table.

Pure functions on already-loaded tables; the workflow (``workflow/scripts/``) reads and writes
the files. The landing page itself is ``workflow/report/workflow.rst``; it includes the
headline counts of :func:`verdict_summary_rst`, and the verdict table that :func:`verdict_table`
makes from the validation result is a report item of its own (:func:`verdict_page`).
"""

from __future__ import annotations

import html

import pandas as pd

from ..report import html_page, html_table, markdown_table, rst_escape, tally

__all__ = [
    "VERDICT_COLUMNS",
    "render_html",
    "render_markdown",
    "verdict_page",
    "verdict_summary_rst",
    "verdict_table",
]


_TABLE_COLUMNS = (
    ("id", "id"),
    ("section", "section"),
    ("statement", "claim"),
    ("quantity", "quantity"),
    ("paper_value", "paper"),
    ("test", "test"),
    ("role", "role"),
    ("default_value", "ours (default reading)"),
    ("default_status", "status (default)"),
    ("our_value", "ours (pipeline inputs)"),
    ("status", "status (pipeline)"),
    ("verdict", "verdict class"),
)


def _columns(frame: pd.DataFrame):
    return [(k, h) for k, h in _TABLE_COLUMNS if k == "test" or k in frame.columns]


def _cells(r, columns) -> list[str]:
    test = f"{r['op']} {r['tolerance']}"
    return [test if key == "test" else str(r[key]) for key, _ in columns]


def _count(frame: pd.DataFrame, role: str, status: str) -> tuple[int, int]:
    part = frame[frame.role == role]
    return int((part[status] == "pass").sum()), len(part)


def _headline(frame: pd.DataFrame, default_label: str | None) -> list[str]:
    lines = []
    for status, where in (
        ("default_status", f"At the default reading ({default_label})"),
        ("status", "At the pipeline's inputs (config/config.yaml, data/vehicles/)"),
    ):
        if status not in frame.columns:
            continue
        n_ind, t_ind = _count(frame, "check", status)
        n_id, t_id = _count(frame, "identification", status)
        n_c, t_c = _count(frame, "consistency", status)
        lines.append(
            f"{where}: independent claims reproduced **{n_ind} of {t_ind}**, identification "
            f"claims {n_id} of {t_id}, consistency checks {n_c} of {t_c}."
        )
    return lines


def render_markdown(
    frame: pd.DataFrame, extra: str = "", default_label: str | None = None, headline: str = ""
) -> str:
    """A readable validation report from :func:`evaluate_claims`' table.

    Parameters
    ----------
    frame : DataFrame
        :func:`evaluate_claims`' table (with ``default_status`` and ``verdict`` where the
        readings scan added them).
    extra : str
        Markdown appended, e.g. :func:`railride.replication.scan_report.render_scan_markdown`.
    default_label : str, optional
        The default reading's label, for the headline.
    headline : str
        Markdown put first, before the scores and the table (e.g.
        :func:`railride.replication.scan_report.render_headline`: the identified set, the
        default and its scores with their selection noise).

    Returns
    -------
    str
        The Markdown page, ending in a newline.
    """
    columns = _columns(frame)
    lines = ["# Validation against the paper's statements", ""]
    if headline:
        lines += [headline.rstrip("\n"), "", "## The claims", ""]
    for h in _headline(frame, default_label):
        lines += [h, ""]
    lines += [
        (
            "Identification claims (role `identification`) were used to identify the index and "
            "the spectrum (docs/errata.md E8) and choose the default reading; consistency checks "
            "(role `consistency`: arithmetic or true by construction) and declared metric "
            "variants (role `variant`) are scored apart. `test`: rel/abs = relative/absolute "
            "tolerance on the paper's value, le/ge = our value at most / at least the paper's "
            "value plus/minus the tolerance. `verdict class` over the declared ranges "
            "(docs/errata.md R): robust, reading-dependent, irreconcilable or impossible."
        ),
        "",
    ]
    rows = []
    for _, r in frame.iterrows():
        cells = _cells(r, columns)
        for k, (key, _) in enumerate(columns):
            if key in ("status", "default_status"):
                cells[k] = f"**{cells[k]}**"
        rows.append(cells)
    lines += markdown_table([h for _, h in columns], rows)
    key = "default_status" if "default_status" in frame.columns else "status"
    fails = frame[frame[key] == "fail"]
    if len(fails):
        lines += ["", "## Not reproduced (at the default reading), and why", ""]
        for _, r in fails.iterrows():
            lines.append(f"- **{r['id']}** ({r['verdict']}): {r['explanation']}")
    text = "\n".join(lines) + "\n"
    return text + ("\n" + extra if extra else "")


def render_html(frame: pd.DataFrame, default_label: str | None = None) -> str:
    """The claims table of :func:`render_markdown` as a standalone HTML page.

    Parameters
    ----------
    frame : DataFrame
        :func:`evaluate_claims`' table (with ``default_status`` and ``verdict`` where the
        readings scan added them).
    default_label : str, optional
        The default reading's label, for the headline.

    Returns
    -------
    str
        The HTML page.
    """
    esc = html.escape
    columns = _columns(frame)
    status_cols = [k for k, (key, _) in enumerate(columns) if key in ("status", "default_status")]
    head = "".join(f"<th>{esc(h)}</th>" for _, h in columns)
    body = []
    for _, r in frame.iterrows():
        cells = []
        for k, c in enumerate(_cells(r, columns)):
            cls = f' class="{c}"' if k in status_cols and c in ("pass", "fail") else ""
            cells.append(f"<td{cls}>{esc(c)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    heads = "".join(f"<p>{esc(h).replace('**', '')}</p>\n" for h in _headline(frame, default_label))
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<title>railride: validation against the paper's statements</title>"
        "<style>body{font-family:sans-serif;font-size:13px}table{border-collapse:collapse}"
        "td,th{border:1px solid #bbb;padding:3px 5px;vertical-align:top}"
        "td.fail{color:#b00;font-weight:bold}td.pass{color:#070;font-weight:bold}</style>"
        "</head><body>\n<h1>Validation against the paper's statements</h1>\n"
        + heads
        + f"<table><thead><tr>{head}</tr></thead><tbody>\n"
        + "\n".join(body)
        + "\n</tbody></table>\n</body></html>\n"
    )


#: Columns of :func:`verdict_table`.
VERDICT_COLUMNS = ("section", "claim", "paper", "ours", "verdict")


# Where a column of the validation table may be found (first match wins): the table is written
# by railride.replication.claims, whose column names may still change.
_SOURCES = {
    "section": ("section",),
    "claim": ("statement", "claim"),
    "paper": ("paper_value", "paper"),
    "ours": ("our_value", "ours", "value"),
    "verdict": ("status", "verdict"),
}


_VERDICT_WORDS = {"pass": "reproduced", "fail": "not reproduced"}


def verdict_table(validation: pd.DataFrame, claims: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per claim of the paper: its section, text, the paper's and our value, the verdict.

    Statuses ``pass``/``fail`` read "reproduced" / "not reproduced"; a claim whose ``role`` is
    ``identification`` (used to choose an interpretation, not an independent check) says so.
    The quantity compared follows the claim in brackets.

    Parameters
    ----------
    validation : DataFrame
        The table of :func:`railride.replication.claims.evaluate_claims` (as written to
        ``results/validation.csv``).
    claims : DataFrame, optional
        The claims table (``data/targets/claims.csv``), for the ``quantity`` of each claim (by
        ``id``) where ``validation`` has no ``quantity`` column.

    Returns
    -------
    DataFrame
        Columns :data:`VERDICT_COLUMNS`.

    Raises
    ------
    ValueError
        If a column the verdict needs is missing (the message lists the columns found).
    """
    cols = {}
    for out, candidates in _SOURCES.items():
        found = [c for c in candidates if c in validation.columns]
        if not found:
            raise ValueError(
                f"validation table: no column for {out!r} (looked for {list(candidates)}, "
                f"found {list(validation.columns)})"
            )
        cols[out] = validation[found[0]].astype(str)
    claim = cols["claim"]
    quantity = None
    if "quantity" in validation.columns:
        quantity = validation["quantity"].astype(str)
    elif claims is not None and {"id", "quantity"} <= set(claims.columns) and "id" in validation:
        by_id = dict(zip(claims["id"].astype(str), claims["quantity"].astype(str)))
        quantity = validation["id"].astype(str).map(lambda i: by_id.get(i, ""))
    if quantity is not None:
        claim = claim.where(quantity.str.strip() == "", claim + " [" + quantity + "]")
    verdict = cols["verdict"].map(lambda s: _VERDICT_WORDS.get(s.strip().lower(), s))
    if "role" in validation.columns:
        role = validation["role"].astype(str).str.strip().str.lower()
        for name, note in (
            ("identification", " (identification)"),
            ("consistency", " (consistency check)"),
            ("variant", " (declared metric variant)"),
        ):
            verdict = verdict.where(role != name, verdict + note)
    return pd.DataFrame(
        {
            "section": cols["section"],
            "claim": claim,
            "paper": cols["paper"].str.replace(";", "; "),
            "ours": cols["ours"].str.replace(";", "; "),
            "verdict": verdict,
        },
        columns=list(VERDICT_COLUMNS),
    )


def verdict_page(table: pd.DataFrame) -> str:
    """The verdict table as a standalone HTML page (every cell escaped).

    Parameters
    ----------
    table : DataFrame
        The table of :func:`verdict_table`.

    Returns
    -------
    str
        The HTML page: a title, one sentence with the counts, the table.
    """
    title = "The paper's claims against this replication"
    intro = (
        f"<h1>{html.escape(title)}</h1>\n<p>One row per statement of the paper that a number "
        "can confirm or refute (data/targets/claims.csv), with the quantity compared in "
        "brackets; &ldquo;identification&rdquo; marks a claim used to choose an "
        "interpretation, &ldquo;consistency check&rdquo; an arithmetic or by-construction row "
        "and &ldquo;declared metric variant&rdquo; another reading of a claim's metric: none of "
        "them is an independent check. "
        f"{html.escape(tally(table['verdict']))}.</p>\n"
    )
    return html_page(intro + html_table(list(table.columns), table.to_numpy().tolist()), title)


def verdict_summary_rst(table: pd.DataFrame) -> str:
    """The landing page's headline: how many claims, how many reproduced (reStructuredText).

    Parameters
    ----------
    table : DataFrame
        The table of :func:`verdict_table`.

    Returns
    -------
    str
        One paragraph; the counted words are escaped (:func:`railride.report.rst_escape`).
        It links ``verdict.html_`` and ``Validation_``, the targets the Snakemake report
        defines for that file and category.
    """
    return (
        f"**Verdict of the last run.** {len(table)} statements of the paper checked: "
        f"{rst_escape(tally(table['verdict']))}; the `verdict table <verdict.html_>`_, one row "
        "per claim, is in Validation_ with the tolerances and the reasons.\n"
    )

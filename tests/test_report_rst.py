"""railride.report. Oracles: docutils itself (the escaped text renders back to the data, with no
system message) and Python's HTML parser (the table's cells read back as given)."""

from html.parser import HTMLParser

import pytest

from railride.report import html_page, html_table, rst_escape

TRICKY = [
    "|x| and |correlated / partial - 1|",  # substitution references (the report's bug)
    "*emphasis* **strong** `interpreted` ``literal``",
    "name_ and `link <http://example.org>`_ and [1]_ and [#]_",
    "- a leading dash",
    "1. a leading number",
    "#. auto-number",
    ".. comment-like",
    ":role:`x` and :field: value",
    "back\\slash\\ and trailing backslash\\",
    "a\nline break\n\nand a blank line",
    "=====",
    "<angle> & ampersand \"quotes\" 'single'",
    "2.38; 7.14 (Hz) ~ 1e-12 + 3 % {brace} $ @ ^",
    "",
]


def _rendered_text(rst: str) -> str:
    """The text of the document docutils makes of ``rst``; any system message raises."""
    from docutils.core import publish_doctree

    doctree = publish_doctree(
        rst,
        settings_overrides={"halt_level": 1, "report_level": 5, "warning_stream": False},
    )
    assert not list(doctree.findall(lambda n: n.tagname == "system_message"))
    return doctree.astext()


@pytest.mark.parametrize("text", TRICKY)
def test_rst_escape_renders_back_to_the_data(text):
    pytest.importorskip("docutils")
    assert _rendered_text(rst_escape(text)) == " ".join(text.split())


def test_rst_escape_in_a_sentence_and_a_list_item():
    pytest.importorskip("docutils")
    value = "|a| * b_"
    rst = f"The claim {rst_escape(value)} holds.\n\n* item {rst_escape('- x |y|')}\n"
    assert _rendered_text(rst) == "The claim |a| * b_ holds.\n\nitem - x |y|"


class _Cells(HTMLParser):
    def __init__(self):
        super().__init__()
        self.cells, self._in = [], False

    def handle_starttag(self, tag, attrs):
        self._in = tag in ("td", "th")
        if self._in:
            self.cells.append("")

    def handle_endtag(self, tag):
        self._in = False

    def handle_data(self, data):
        if self._in:
            self.cells[-1] += data


def test_html_table_cells_read_back_as_given():
    rows = [["<b>bold?</b>", "a & b", "|x|"], [1, 2.5, ""]]
    parser = _Cells()
    parser.feed(html_page(html_table(["h<1>", "h2", "h3"], rows), "t <title>"))
    assert parser.cells == ["h<1>", "h2", "h3", "<b>bold?</b>", "a & b", "|x|", "1", "2.5", ""]


def test_html_table_refuses_a_ragged_row():
    with pytest.raises(ValueError, match=r"row 1: 2 cells, expected 3"):
        html_table(["a", "b", "c"], [[1, 2, 3], [1, 2]])

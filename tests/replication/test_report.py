"""The HTML report: its verdict table, its Markdown pages, its landing page, and which jobs the
workflow runs for the default target and for one figure.

Oracles: the claims table (data/targets/claims.csv) and a hand-made validation table (the
verdict rows), Python-Markdown's documented table output, docutils rendering the landing page
the way Snakemake does (Jinja, then reStructuredText), and Snakemake's own dry run (the jobs).
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from railride.replication.figures import table3, table3_markdown
from railride.replication.report import (
    VERDICT_COLUMNS,
    verdict_page,
    verdict_summary_rst,
    verdict_table,
)
from railride.report import markdown_page

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = pd.read_csv(ROOT / "data" / "targets" / "claims.csv", keep_default_na=False)


def _validation(**extra):
    rows = {
        "id": ["avg_wheel_300", "F_rigid_298", "E_ratio_298"],
        "section": ["4.1", "4.3", "4.3"],
        "statement": ["wheel-base frequencies", "index at F, rigid", "E ratio"],
        "paper_value": ["16.67;50", "0.681", "2.2"],
        "our_value": ["16.67;50", "0.6644", "1.69"],
        "role": ["check", "identification", "check"],
        "status": ["pass", "pass", "fail"],
    }
    return pd.DataFrame({**rows, **extra})


def test_verdict_table_reads_the_statuses_and_takes_the_quantity_from_the_claims():
    v = verdict_table(_validation(), CLAIMS)
    assert list(v.columns) == list(VERDICT_COLUMNS)
    assert list(v["verdict"]) == ["reproduced", "reproduced (identification)", "not reproduced"]
    quantity = CLAIMS.set_index("id").loc["F_rigid_298", "quantity"]
    assert v.loc[1, "claim"] == f"index at F, rigid [{quantity}]"
    assert v.loc[0, "paper"] == "16.67; 50"
    # a quantity column of the validation table itself wins over the claims table
    own = verdict_table(_validation(quantity=["q1", "", "q3"]), CLAIMS)
    assert list(own["claim"]) == [
        "wheel-base frequencies [q1]",
        "index at F, rigid",
        "E ratio [q3]",
    ]


def test_verdict_table_names_a_missing_column():
    with pytest.raises(ValueError, match="'verdict'.*status"):
        verdict_table(_validation().drop(columns="status"))


def test_table3_page_is_an_html_table_with_the_flagged_frequencies_in_bold(vehicle):
    t = table3(vehicle, [270.0, 300.0], 25.0, 15.12, 1.6)
    page = markdown_page(table3_markdown(t, 15.12, 1.6), "Table 3")
    assert page.startswith("<!DOCTYPE html>") and "<title>Table 3</title>" in page
    assert page.count("<table>") == 1 and page.count("<tr>") == 3  # header + two speeds
    assert "<strong>15.00</strong>" in page  # 270 km/h: first wheel-base frequency
    assert page == markdown_page(table3_markdown(t, 15.12, 1.6), "Table 3")


def test_landing_page_renders_the_headline_with_rst_special_characters(tmp_path, monkeypatch):
    jinja2 = pytest.importorskip("jinja2")
    from docutils.core import publish_parts

    # a statement with |x| (read as a substitution before 0.2.0) and other RST markup
    validation = _validation(statement=["|f| at *A*", "index at F, rigid", "ratio_ `E`"])
    table = verdict_table(validation, CLAIMS)
    table.loc[0, "verdict"] = "not |reproduced|_"
    summary = tmp_path / "results" / "report" / "summary.rst"
    summary.parent.mkdir(parents=True)
    summary.write_text(verdict_summary_rst(table))
    monkeypatch.chdir(tmp_path)  # the page includes results/report/summary.rst

    class Category:
        def __init__(self, name):
            self.name = name

    config = {k: k for k in ("vehicle", "modes", "points", "spectrum", "ride_index", "coherence")}
    snakemake = SimpleNamespace(config=config)

    names = ["Errata", "Figures", "Tables", "Validation"]
    text = (ROOT / "workflow" / "report" / "workflow.rst").read_text()
    # the links Snakemake appends: one per category and one per file
    links = "\n" + "\n".join(f".. _{n}: javascript:app.showCategory('{n}')" for n in names)
    links += "\n.. _verdict.html: javascript:app.showResultInfo('verdict')"
    env = jinja2.Environment(trim_blocks=True, lstrip_blocks=True)
    rst = env.from_string(text + links).render(
        snakemake=snakemake, categories={Category(n): {} for n in names}, files=[]
    )
    html = publish_parts(rst, writer="html", settings_overrides={"report_level": 2})
    html = html["html_body"]
    assert "system-message" not in html  # no rst warning or error
    assert "3 statements of the paper checked" in html and "not |reproduced|_" in html
    assert "showCategory('Validation')" in html and "showResultInfo('verdict')" in html


def test_verdict_page_shows_every_cell_as_text():
    table = verdict_table(_validation(statement=["<b>|x|</b>", "b", "c"]), CLAIMS)
    page = verdict_page(table)
    assert page.count("<tr>") == 1 + len(table) and "&lt;b&gt;|x|&lt;/b&gt;" in page
    # the hand-made statuses: one check passed, one failed, one identification passed
    assert "1 reproduced, 1 reproduced (identification), 1 not reproduced." in page


def _dry_run(tree: Path, *targets: str) -> set[str]:
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--forceall", "--cores", "2", *targets],
        cwd=tree,
        capture_output=True,
        text=True,
        check=False,
        env={k: v for k, v in os.environ.items() if k != "SNAKEMAKE_PROFILE"},
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    # the "Job stats" table: one "rule count" line per rule
    stats = re.findall(r"^(\w+)\s+\d+$", proc.stdout + proc.stderr, flags=re.MULTILINE)
    return set(stats) - {"all", "total"}


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    dst = tmp_path_factory.mktemp("report_wf")
    shutil.copy2(ROOT / "Snakefile", dst / "Snakefile")
    for sub in ("config", "workflow", "data", "src", "docs"):
        shutil.copytree(ROOT / sub, dst / sub, ignore=shutil.ignore_patterns("__pycache__"))
    return dst


def test_one_figure_target_runs_only_what_the_figure_needs(tree):
    # a figure's rule computes what it draws (Fig. 13 its own ride sweeps): one job
    assert _dry_run(tree, "fig13") == {"fig13"}
    assert _dry_run(tree, "fig03") == {"fig03"}


def test_the_default_target_draws_the_items_in_their_batches(tree):
    # the batches (one process each) make every item's files; no item's own rule runs
    jobs = _dry_run(tree)
    items = {"ride_sweeps", "table3", "errata"} | {f"fig{n:02d}" for n in range(3, 17)}
    assert {"figures", "validation"} <= jobs, jobs
    assert not jobs & items, jobs

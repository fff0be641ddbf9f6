"""The verdict of the last run (railride.replication.report) from results/validation.csv and the
claims table (for the quantity each claim compares).

Writes the table as CSV and as an HTML page (a report item of its own, category Validation),
and results/report/summary.rst, the headline counts that the report's landing page
(workflow/report/workflow.rst) includes.
"""

from _common import start_log, write_csv, write_text  # noqa: I001  (sets BLAS threads first)

import pandas as pd

from railride.replication.report import verdict_page, verdict_summary_rst, verdict_table

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)


def read(path):
    return pd.read_csv(path, keep_default_na=False, dtype=str)


table = verdict_table(read(sm.input.validation), read(sm.input.claims))
write_csv(table, sm.output.csv)
write_text(verdict_page(table), sm.output.html)
write_text(verdict_summary_rst(table), sm.output.summary)
log.info("verdict: %d claims -> %s, %s", len(table), sm.output.csv, sm.output.html)

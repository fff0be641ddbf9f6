"""The landing page's verdict table (railride.replication.report.verdict_table) from results/validation.csv
(and the claims table, for the quantity each claim compares).

Written to ``results/report/verdict.csv``; workflow/report/workflow.rst renders it.
"""

from _common import start_log, write_csv  # noqa: I001  (sets BLAS threads first)

import pandas as pd

from railride.replication.report import verdict_table

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)


def read(path):
    return pd.read_csv(path, keep_default_na=False, dtype=str)


table = verdict_table(read(sm.input.validation), read(sm.input.claims))
write_csv(table, sm.output.csv)
log.info("verdict: %d claims -> %s", len(table), sm.output.csv)

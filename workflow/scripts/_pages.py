"""The validation pages: the paper's claims against our results at the pipeline's inputs
(railride.replication.claims.evaluate_claims) with each claim's outcome at the default reading
of the readings scan, and the verdict of the run (railride.replication.report).

Called by the ``validation`` rule's script (workflow/scripts/validation.py) after the readings
scan, in the same process: the scan's frame and default reading are passed in, not read back.
"""

from __future__ import annotations

import pandas as pd
from _common import write_csv, write_text

from railride.replication import readings as R
from railride.replication.claims import evaluate_claims
from railride.replication.report import (
    render_html,
    render_markdown,
    verdict_page,
    verdict_summary_rst,
    verdict_table,
)
from railride.ride import speed_grid


def write_validation(sm, log, scan: pd.DataFrame, default, summary: str, headline: str):
    """Evaluate every claim at the pipeline's inputs (the workflow's config translated to the
    keys ``evaluate_claims`` knows), add each claim's outcome at the ``default`` reading of
    ``scan`` (None when the identified set is empty: the headline says so) and write
    ``validation_csv``, ``validation_md`` (with the scan's ``summary`` section and
    ``headline``) and ``validation_html``. Returns the claims' frame."""
    s = sm.params.speeds
    claims_config = {
        "vehicle": sm.input.vehicle,
        "modes": sm.input.modes,  # the configured modes file, never one found beside the vehicle
        "points": sm.input.points,
        "spectrum": sm.params.spectrum,
        "ride_definition": sm.params.ride_index,
        "speeds_m_s": speed_grid(
            s["min_m_s"], s["max_m_s"], s["step_m_s"], s["include_m_s"]
        ).tolist(),
    }
    frame = evaluate_claims(claims_config, sm.input.claims)
    label = None
    if default is not None:
        at = scan[scan["reading"] == R.all_readings().index(default)].set_index("id")
        frame["default_value"] = frame["id"].map(at["value"])
        frame["default_status"] = frame["id"].map(at["pass"]).map({True: "pass", False: "fail"})
        label = default.label()
    write_csv(frame, sm.output.validation_csv)
    write_text(render_markdown(frame, summary, label, headline), sm.output.validation_md)
    write_text(render_html(frame, label), sm.output.validation_html)
    log.info(
        "validation: %d claims -> %s, %s, %s",
        len(frame),
        sm.output.validation_csv,
        sm.output.validation_md,
        sm.output.validation_html,
    )
    return frame


def write_verdict(sm, log):
    """The verdict table of the run from the validation CSV just written and the claims table
    (for the quantity each claim compares): ``verdict_csv``, ``verdict_html`` (a report item,
    category Validation) and ``verdict_summary`` (the headline counts that the report's
    landing page, workflow/report/workflow.rst, includes). Both tables are read back as text,
    as the page shows them."""

    def read(path):
        return pd.read_csv(path, keep_default_na=False, dtype=str)

    table = verdict_table(read(sm.output.validation_csv), read(sm.input.claims))
    write_csv(table, sm.output.verdict_csv)
    write_text(verdict_page(table), sm.output.verdict_html)
    write_text(verdict_summary_rst(table), sm.output.verdict_summary)
    log.info(
        "verdict: %d claims -> %s, %s", len(table), sm.output.verdict_csv, sm.output.verdict_html
    )

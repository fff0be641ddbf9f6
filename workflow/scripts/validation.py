"""The paper's claims against our results: railride.replication.claims.evaluate_claims.

Evaluates every claim at the pipeline's inputs (the workflow's config translated to the keys
``evaluate_claims`` knows), adds each claim's outcome at the default reading of the readings
scan (results/readings/scan.csv) and writes results/validation.csv, results/validation.md
(with the scan's section) and results/validation.html, atomically.
"""

from _common import start_log, write_csv, write_text

from railride.replication import readings as R
from railride.replication import scan as S
from railride.replication.claims import evaluate_claims
from railride.replication.report import render_html, render_markdown
from railride.ride import speed_grid

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)

s = sm.params.speeds
claims_config = {
    "vehicle": sm.input.vehicle,
    "modes": sm.input.modes,  # the configured modes file, never a file found beside the vehicle
    "points": sm.input.points,
    "spectrum": sm.params.spectrum,
    "ride_definition": sm.params.ride_index,
    "speeds_m_s": speed_grid(s["min_m_s"], s["max_m_s"], s["step_m_s"], s["include_m_s"]).tolist(),
}
frame = evaluate_claims(claims_config, sm.input.claims)
scan = S.read_scan(sm.input.scan)
default, _ = S.choose_default(scan)
label = None
if default is not None:  # no default when the identified set is empty (the headline says so)
    at = scan[scan["reading"] == R.all_readings().index(default)].set_index("id")
    frame["default_value"] = frame["id"].map(at["value"])
    frame["default_status"] = frame["id"].map(at["pass"]).map({True: "pass", False: "fail"})
    label = default.label()
with open(sm.input.summary, encoding="utf-8") as fh:
    section = fh.read()
with open(sm.input.headline, encoding="utf-8") as fh:
    headline = fh.read()
write_csv(frame, sm.output.csv)
write_text(render_markdown(frame, section, label, headline), sm.output.md)
write_text(render_html(frame, label), sm.output.html)
log.info(
    "validation: %d claims -> %s, %s, %s", len(frame), sm.output.csv, sm.output.md, sm.output.html
)

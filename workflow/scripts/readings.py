"""The readings scan: every claim in every declared reading (railride.replication.scan.scan).

Writes results/readings/{scan,scores,verdicts,y_scan}.csv, the Markdown section of
results/validation.md (results/readings/summary.md), the scan figure (PNG, PDF) and its data
(results/data/readings.csv), each atomically. Stops with a message if the scan disagrees with
what the repository states (railride.replication.readings.DEFAULT_READING, the claims' ``verdict`` and
``expected`` columns), so that a changed claim or model cannot leave a stale verdict behind.
"""

from _common import save_figure, start_log, write_csv, write_text  # noqa: I001

import time

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")

from railride.parameters import load_points, load_vehicle
from railride.replication import bank as B
from railride.replication import plots as P
from railride.replication import scan as S
from railride.replication import scan_report as SR
from railride.replication.claims import load_claims

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
t0 = time.process_time()
vehicle = load_vehicle(sm.input.vehicle, sm.input.modes)
bank = B.Bank(vehicle, load_points(sm.input.points, vehicle))
claims = load_claims(sm.input.claims)
memo = S._Memo()
scan = S.scan(bank, claims, memo=memo)
scores = S.scores(scan)
verdicts = S.verdict_classes(scan)
default, info = S.choose_default(scan)
ys = sm.params.y_scan
y_values = np.round(np.arange(ys["min_m"], ys["max_m"] + 0.5 * ys["step_m"], ys["step_m"]), 6)
y_frame = S.y_scan(bank, default, claims, y_values)
cpu = time.process_time() - t0
log.info(
    "readings: %d readings x %d claims; %d models, %d frequency responses; %d claim "
    "evaluations (%d reused); default %s; %.1f s CPU",
    scores.shape[0],
    len(claims),
    bank.counts["models"],
    bank.counts["frequency_responses"],
    memo.evaluations,
    memo.hits,
    default.label(),
    cpu,
)
problems = S.check_against_table(scan, claims)
if problems:
    raise RuntimeError(
        "the readings scan disagrees with the repository (update railride.replication.readings.DEFAULT_READING "
        "or the 'expected' / 'verdict' columns of data/targets/claims.csv):\n  "
        + "\n  ".join(problems)
    )
write_csv(scan, sm.output.scan)
write_csv(scores, sm.output.scores)
write_csv(verdicts, sm.output.verdicts)
write_csv(y_frame, sm.output.y_scan)
write_text(SR.render_scan_markdown(scan, claims, y_frame), sm.output.summary)
matrix = S.scan_matrix(scan)
write_csv(matrix, sm.output.data)
with matplotlib.rc_context(fname=sm.input.style):
    labels = pd.read_csv(sm.input.claim_labels, keep_default_na=False)
    short = dict(zip(labels["id"], labels["label"]))
    save_figure(P.readings_scan(matrix, short), [sm.output.png, sm.output.pdf])
log.info("readings: wrote %s and the figure", sm.output.scan)

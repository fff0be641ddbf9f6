"""The verdict chain in one process: the readings scan, every claim in every declared reading
(railride.replication.scan.scan), identification first (railride.replication.selection), the
selection noise (railride.replication.noise) and each claim's class over the declared ranges
with the side-wall y continuous (railride.replication.regions); then the claims at the
pipeline's inputs and the verdict pages (_pages.py).

Writes results/readings/{scan,scores,verdicts,y_scan,y_joint,noise}.csv, the headline and the
section of results/validation.md (results/readings/{headline,summary}.md), the scan figure
(PNG, PDF) and its data (results/data/readings.csv), results/validation.{csv,md,html} and
results/report/{verdict.csv,verdict.html,summary.rst}, each atomically. Stops with a message if
the scan disagrees with what the repository states (railride.replication.readings.DEFAULT_READING,
the claims' ``verdict`` and ``expected`` columns), so that a changed claim or model cannot leave
a stale verdict behind; an empty identified set stops it too, with that message.
"""

import gc

# No cyclic garbage collection while the libraries are imported (they make next to no cyclic
# garbage); their objects are then frozen out of the collected generations, so that the
# scan's collections do not walk them again (as workflow/scripts/figure.py does).
gc.disable()

from _common import save_figure, start_log, write_csv, write_text  # noqa: I001
from _draw import freeze_layout_at_png_dpi
from _pages import write_validation, write_verdict

import time

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")

from railride import progress
from railride.parameters import load_points, load_vehicle
from railride.replication import bank as B
from railride.replication import noise as NZ
from railride.replication import plots_speed as PS
from railride.replication import regions as G
from railride.replication import scan as S
from railride.replication import scan_report as SR
from railride.replication import selection as SE
from railride.replication.claims import load_claims
from railride.replication.readings import PIPELINE_READING, all_readings

gc.freeze()
gc.enable()
sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
t0 = time.process_time()
vehicle = load_vehicle(sm.input.vehicle, sm.input.modes)
bank = B.Bank(vehicle, load_points(sm.input.points, vehicle))
claims = load_claims(sm.input.claims)
weights = SE.sentence_weights(claims, sm.input.sentences)
memo = S._Memo()
scan = S.scan(bank, claims, memo=memo, progress=progress.printer("readings scan", "readings"))
phases = {"level scan": time.process_time() - t0}
t1 = time.process_time()
scores = SE.scores(scan, weights)
default, info = SE.choose_default(scan, scores)
k_default = all_readings().index(default) if default is not None else None
noise = NZ.noise_table(scan, scores, k_default, weights, seed=sm.params.seed)
phases["scores and noise"] = time.process_time() - t1
t1 = time.process_time()


def grid(spec):
    return np.round(
        np.arange(spec["min_m"], spec["max_m"] + 0.5 * spec["step_m"], spec["step_m"]), 6
    )


y_values = grid(sm.params.y_scan)
y_frame = S.y_scan(
    bank,
    default or PIPELINE_READING,
    claims,
    y_values,
    memo.deps,
    progress=progress.printer("readings y scan", "y values"),
)
phases["fine y scan"] = time.process_time() - t1
t1 = time.process_time()
yj = sm.params.y_joint
joint_y = np.union1d(
    np.round(np.arange(yj["min_m"], yj["max_m"] + 1e-9, yj["step_m"]), 6), [yj["max_m"]]
)
joint_readings = [r for r in all_readings() if r.speed_step_m_s == yj["speed_step_m_s"]]
joint = G.joint_y_scan(
    bank, claims, G.y_dependent(y_frame), joint_y, memo.deps, joint_readings, scan
)
phases["joint y scan"] = time.process_time() - t1
t1 = time.process_time()
identified = scores.loc[scores["identified"], "reading"].tolist()
classes = G.classify(scan, joint, claims, identified)
phases["classes"] = time.process_time() - t1
cpu = time.process_time() - t0
log.info(
    "readings: %d readings x %d claims; %d models, %d frequency responses; %d claim "
    "evaluations (%d reused); identified set %d; default %s; joint y scan %d points; "
    "%.1f s CPU (%s)",
    scores.shape[0],
    len(claims),
    bank.counts["models"],
    bank.counts["frequency_responses"],
    memo.evaluations,
    memo.hits,
    info["identified"],
    default.label() if default is not None else "none",
    len(joint),
    cpu,
    ", ".join(f"{k} {v:.1f} s" for k, v in phases.items()),
)
problems = S.check_against_table(scan, claims, classes, scores)
if problems:
    raise RuntimeError(
        "the readings scan disagrees with the repository (update "
        "railride.replication.readings.DEFAULT_READING or the 'expected' / 'verdict' columns of "
        "data/targets/claims.csv):\n  " + "\n  ".join(problems)
    )
summary = SR.ScanSummary(
    scan, claims, scores, default, noise, classes, y_frame, joint, float(weights.sum())
)
write_csv(scan, sm.output.scan)
write_csv(scores, sm.output.scores)
write_csv(classes, sm.output.verdicts)
write_csv(y_frame, sm.output.y_scan)
write_csv(joint, sm.output.y_joint)
write_csv(pd.DataFrame(noise), sm.output.noise)
headline = SR.render_headline(summary)
section = SR.render_scan_markdown(summary)
write_text(headline, sm.output.headline)
write_text(section, sm.output.summary)
matrix = S.scan_matrix(scan, scores)
write_csv(matrix, sm.output.data)
with matplotlib.rc_context(fname=sm.input.style):
    labels = pd.read_csv(sm.input.claim_labels, keep_default_na=False)
    short = dict(zip(labels["id"], labels["label"]))
    fig = PS.readings_scan(matrix, short)
    # one layout for both files, on the PNG's canvas and dpi (the 68 row labels measured once)
    freeze_layout_at_png_dpi(fig)
    save_figure(fig, [sm.output.png, sm.output.pdf])
t1 = time.process_time()
write_validation(sm, log, scan, default, section, headline)
write_verdict(sm, log)
log.info(
    "readings: wrote %s and the figure; validation and verdict pages (%.1f s); %.1f s CPU in all",
    sm.output.scan,
    time.process_time() - t1,
    time.process_time() - t0,
)

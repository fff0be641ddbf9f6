"""Design charts (railride.charts) over the free-free first-bending frequency and its damping.

Params: ``opts`` (config ``studies.charts``), ``spectrum``, ``grid``, ``ride_index``.
"""

from _common import load_vehicle_points, save_figure, start_log, write_outputs  # noqa: I001

import matplotlib
from railride.units import KMH_PER_M_S

matplotlib.use("Agg")

import numpy as np

from railride import plots
from railride.charts import design_chart, minimum_frequency
from railride.studies import Evaluator, parse_speeds_kmh
from railride.track import by_name

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
o = sm.params.opts
vehicle, points = load_vehicle_points(sm)
missing = [p for p in o["points"] if p not in points]
if missing:
    raise ValueError(f"studies.charts.points: {missing} not in {sm.input.points}")
base = Evaluator(
    vehicle,
    {p: points[p] for p in o["points"]},
    by_name(sm.params.spectrum),
    np.asarray(parse_speeds_kmh(o["speeds_kmh"])) / KMH_PER_M_S,
    (o["coherence"],),
    sm.params.ride_index,
    grid=tuple(sorted(sm.params.grid.items())),
)
f_values = parse_speeds_kmh(o["f_hz"], "studies.charts.f_hz")  # same first:last:step syntax
freq = design_chart(base, "bending1.f_hz", f_values)
damp = design_chart(base, "bending1.zeta", o["zeta"])
minimum = minimum_frequency(freq, o["bound"])
log.info("charts: %d frequencies, %d damping ratios", len(f_values), len(o["zeta"]))
write_outputs(sm, {"frequency": freq, "damping": damp, "minimum": minimum})
with matplotlib.rc_context(fname=sm.input.style):
    out = sm.output
    save_figure(plots.design_chart(freq, minimum), [out.frequency_png, out.frequency_pdf])
    save_figure(plots.design_chart(damp), [out.damping_png, out.damping_pdf])

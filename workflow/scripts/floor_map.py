"""Ride index over the floor (railride.floormap): the map, its worst point and the heat map.

Params: ``opts`` (config ``studies.floor_map``), ``spectrum``, ``grid``, ``ride_index``.
"""

from _common import load_vehicle_points, save_figure, start_log, write_outputs  # noqa: I001

import matplotlib
from railride.units import KMH_PER_M_S

matplotlib.use("Agg")

import numpy as np
import pandas as pd

from railride import plots
from railride.floormap import floor_map, floor_response, worst_point
from railride.model import build_model
from railride.ride import ride_grid
from railride.track import by_name

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
o = sm.params.opts
vehicle, points = load_vehicle_points(sm)
model = build_model(vehicle)
speeds = np.asarray(o["speeds_kmh"], dtype=float) / KMH_PER_M_S
grid = ride_grid(model, v_min_m_s=float(speeds.min()), **sm.params.grid)
fr = floor_response(
    model, grid, by_name(sm.params.spectrum), speeds, o["coherence"], sm.params.ride_index
)
frame = floor_map(fr, o["half_width_m"], o["dx_m"], o["dy_m"])
worst = worst_point(fr, o["half_width_m"], o["coarse_m"], o["tol_m"])
named = pd.DataFrame(
    [(k, p.x_m, p.y_m) for k, p in points.items()], columns=["point", "x_m", "y_m"]
)
log.info(
    "floor map: %d points x %d speeds; worst:\n%s", len(frame) // speeds.size, speeds.size, worst
)
write_outputs(sm, {"map": frame, "worst": worst, "points": named})
with matplotlib.rc_context(fname=sm.input.style):
    save_figure(plots.floor_map(frame, worst, named), [sm.output.png, sm.output.pdf])

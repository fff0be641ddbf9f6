"""Sobol sensitivity (railride.sensitivity), one step per rule.

``sensitivity_design``: the sheet -> the Saltelli design (``design`` CSV).
``sensitivity_shard``: shard ``{shard}`` of the design -> worst-point ride index per scenario.
``sensitivity_indices``: all shards -> ``values`` (wide), ``indices`` CSV and the figure.
"""

from _common import load_vehicle_points, save_figure, start_log, write_outputs  # noqa: I001

import numpy as np
import pandas as pd

from railride.sensitivity import design, indices, load_sheet, shard
from railride.studies import Evaluator
from railride.track import by_name
from railride.units import KMH_PER_M_S

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
sheet = load_sheet(sm.input.sheet)
if sm.rule == "sensitivity_design":
    table = design(sheet.parameters, sheet.n, sheet.seed)
    log.info("design: %d scenarios, %d parameters", len(table), len(sheet.parameters))
    write_outputs(sm, {"design": table})
elif sm.rule == "sensitivity_shard":
    vehicle, points = load_vehicle_points(sm)
    missing = [p for p in sheet.point_names if p not in points]
    if missing:
        raise ValueError(f"{sm.input.sheet}: point_names {missing} not in {sm.input.points}")
    evaluator = Evaluator(
        vehicle,
        {p: points[p] for p in sheet.point_names},
        by_name(sm.params.spectrum),
        np.asarray(sheet.speeds_kmh) / KMH_PER_M_S,
        (sheet.coherence,),
        sheet.definition,
        grid=sheet.grid,
    )
    rows = shard(pd.read_csv(sm.input.design), int(sm.wildcards.shard), sm.params.shards)
    log.info("shard %s: %d scenarios", sm.wildcards.shard, len(rows))
    table = evaluator.table(rows[["scenario", *sheet.names]])
    write_outputs(sm, {"values": table})
else:
    table = pd.read_csv(sm.input.design)
    values = pd.concat([pd.read_csv(p) for p in sm.input.shards], ignore_index=True)
    wide = values.pivot_table(index="scenario", columns="v_kmh", values="index")
    wide = wide.reindex(table["scenario"])
    if wide.isna().any().any():
        raise ValueError("sensitivity: some scenarios of the design have no value in the shards")
    result = indices(
        table, wide.to_numpy(), sheet.names, sheet.confidence, sheet.n_resamples, sheet.seed
    )
    result.insert(0, "v_kmh", wide.columns.to_numpy()[result.pop("output").to_numpy()])
    result.insert(1, "coherence", sheet.coherence)
    result["definition"] = sheet.definition
    out = wide.reset_index()
    out.columns = ["scenario", *[f"index_{v:g}_kmh" for v in wide.columns]]
    write_outputs(sm, {"indices": result, "values": out})
    import matplotlib  # only here: the shard jobs do not pay for it

    matplotlib.use("Agg")
    from railride import plots

    with matplotlib.rc_context(fname=sm.input.style):
        save_figure(plots.sobol_indices(result), [sm.output.png, sm.output.pdf])

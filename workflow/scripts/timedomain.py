"""Fig. 16 (not in the paper): the time-domain simulator against the frequency-domain chain.

Computes the tidy data with the library (railride.simcheck: records of railride.simulate
against railride.ride and railride.response), writes both CSVs atomically, then draws them
(railride.plots.time_domain_check) into PNG and PDF. Params: ``opts`` (config ``fig16``),
``coherence``, ``spectrum``.
"""

from _common import start_log, write_outputs  # noqa: I001  (sets BLAS threads first)

import logging

import matplotlib

matplotlib.use("Agg")

from _common import load_spectrum, load_vehicle_points, mark_reading, save_figure

from railride import plots, simcheck
from railride.model import build_model
from railride.units import kmh_to_m_s


def compute(sm) -> dict:
    """Both frames of Fig. 16 (railride.simcheck), with the inputs' names as columns."""
    o, coherence = sm.params.opts, sm.params.coherence
    vehicle, all_points = load_vehicle_points(sm)
    points = {name: all_points[name] for name in o["points"]}
    spectrum = load_spectrum(sm)
    model = build_model(vehicle)
    band = (o["f_min_hz"], o["f_max_hz"])
    p, q = o["psd"], o["index"]
    psd = simcheck.psd_check(
        model,
        spectrum,
        points,
        kmh_to_m_s(p["v_kmh"]),
        p["record_s"],
        p["segment_s"],
        band,
        p["f_max_hz"],
        o["seed"],
        coherence,
    )
    index = simcheck.index_check(
        model,
        spectrum,
        points,
        kmh_to_m_s(q["speeds_kmh"]),
        kmh_to_m_s(q["step_kmh"]),
        q["record_s"],
        band,
        o["seed"],
        coherence,
    )
    common = dict(body="flexible", coherence=coherence, spectrum=spectrum.name, seed=o["seed"])
    for frame in (psd, index):
        for key, value in reversed(list(common.items())):
            frame.insert(0, key, value)
    index["definition"], index["unit"] = "wb_rms", "m/s^2"
    td = index[index.source == "time_domain"]
    log = logging.getLogger("railride.workflow")
    log.info(
        "fig16: %d records; PSD record %g s (%d segments)",
        len(q["speeds_kmh"]) + 1,
        p["record_s"],
        int(psd["n_segments"].iloc[0]),
    )
    log.info(
        "fig16: relative standard error of the index %.3g-%.3g",
        (td.se / td["index"]).min(),
        (td.se / td["index"]).max(),
    )
    return {"psd": psd, "data": index}


sm = snakemake  # noqa: F821  (injected by Snakemake)
start_log(sm)
frames = compute(sm)
write_outputs(sm, frames)
with matplotlib.rc_context(fname=sm.input.style):
    fig = plots.time_domain_check(frames["data"], frames["psd"])
    mark_reading(fig, sm)
    save_figure(fig, [sm.output.png, sm.output.pdf])
logging.getLogger("railride.workflow").info("fig16: wrote %s, %s", sm.output.png, sm.output.pdf)

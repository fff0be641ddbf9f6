"""Compute the tidy data of one figure or table with railride.replication.figures (no plotting).

``compute(sm, name)`` reads the rule's inputs (vehicle, modes, points; ``sweeps`` for Figs.
12-15; ``claims`` where the paper's statements are marked; ``errata``, the Markdown of the
errata page) and params (``opts``: name -> that
figure's slice of the config; ``coherence``, ``spectrum``, ``grid``, ``psd``, ``ride_index``)
and returns kind -> DataFrame (or str); the rule's output ``{name}_{kind}`` receives it.
Inputs read by several figures of one job (setup, sweeps, claims, modes) are loaded once.
"""

import logging

import pandas as pd
from _common import load_setup, load_spectrum, load_vehicle_points

from railride.model import VARIANTS
from railride.replication import figures as F
from railride.ride import speed_grid

_CACHE: dict = {}


def _once(key, make):
    if key not in _CACHE:
        _CACHE[key] = make()
    return _CACHE[key]


def band(section):
    return (section["f_min_hz"], section["f_max_hz"])


def compute(sm, name):
    """The frames (and texts) of figure or table ``name``: kind -> DataFrame or str."""
    o, coh = sm.params.opts[name], sm.params.get("coherence", None)
    log = logging.getLogger("railride.workflow")

    def setup():
        return _once("setup", lambda: load_setup(sm))

    def sweeps():
        return _once("sweeps", lambda: pd.read_csv(sm.input.sweeps))

    def claims():
        return _once("claims", lambda: pd.read_csv(sm.input.claims, keep_default_na=False))

    def vehicle():
        return _once("vehicle", lambda: load_vehicle_points(sm)[0])

    def modes():
        return _once("modes", lambda: F.car_body_modes(vehicle()))

    out = {}
    if "claims" in o:
        out["paper"] = F.paper_statements(claims(), o["claims"])
    if "paper_values" in o:
        out["paper"] = F.paper_values(claims(), o["paper_values"])

    if name == "ride_sweeps":
        s = o["speeds"]
        speeds = speed_grid(s["min_m_s"], s["max_m_s"], s["step_m_s"], s["include_m_s"])
        log.info(
            "ride sweeps: %d speeds %.6g-%.6g m/s, definition %s",
            speeds.size,
            speeds[0],
            speeds[-1],
            sm.params.ride_index,
        )
        return {"data": F.ride_sweeps(setup(), speeds, sm.params.ride_index, f_band_hz=band(o))}
    if name in ("fig12", "fig13", "fig15"):
        coherences = list(F.COHERENCES) if name == "fig15" else [coh]
        data = F.select_sweeps(sweeps(), o["points"], ["flexible", "rigid"], coherences)
        return {"data": data, **out}
    if name == "fig14":
        return {"data": F.select_sweeps(sweeps(), [o["point"]], list(VARIANTS), [coh]), **out}
    if name == "fig09":
        data = F.coherence_curves(load_spectrum(sm), o["v_kmh"], band(o), o["n_points"])
        return {"data": data, **out}
    if name == "fig06":
        return {"data": F.layout(*load_vehicle_points(sm)), **out}
    if name == "table3":
        veh = vehicle()
        mode = [m for m in veh.modes_of(o["mode"]["kind"]) if m.order == o["mode"]["order"]]
        if not mode:
            raise ValueError(f"table3.mode = {o['mode']!r}: not in {sm.input.modes}")
        t = F.table3(veh, o["speeds_kmh"], o["f_max_hz"], mode[0].f_hz, o["tolerance_hz"])
        md = F.table3_markdown(t, mode[0].f_hz, o["tolerance_hz"])
        from railride.report import markdown_page

        return {"data": t, "markdown": md, "html": markdown_page(md, "Table 3")}
    if name == "errata":
        from pathlib import Path

        from railride.report import markdown_page

        text = Path(sm.input.errata).read_text(encoding="utf-8")
        return {"html": markdown_page(text, "Errata and interpretation choices")}

    psd = sm.params.psd
    v, fb = psd["v_kmh"], band(psd)
    out["modes"] = modes()
    if name in ("fig03", "fig04"):
        return {"data": F.psd_flexible_vs_rigid(setup(), o["point"], v, coh, fb), **out}
    if name == "fig05":
        return {
            "data": F.psd_speeds(setup(), o["point"], o["speeds_kmh"], coh, fb),
            "averaging": F.averaging_table(setup().vehicle, o["speeds_kmh"], fb[1]),
            **out,
        }
    if name in ("fig07", "fig08"):
        return {"data": F.psd_points(setup(), o["points"], v, coh, fb), **out}
    if name == "fig10":
        return {"data": F.roll_psd_coherence(setup(), o["point"], v, fb), **out}
    if name == "fig11":
        return {"data": F.psd_coherence(setup(), o["points"], v, fb), **out}
    raise ValueError(f"figure = {name!r}: no data function")

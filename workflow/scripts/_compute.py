"""Compute the tidy data of one item (figure, table, page or the ride sweeps), no plotting.

``compute(sm, name)`` reads the rule's inputs (vehicle, modes, points; ``claims`` where the
paper's statements are marked; ``errata``, the Markdown of the errata page) and params
(``opts``: name -> that item's slice of the config; ``coherence``, ``spectrum``, ``grid``,
``psd``, ``ride_index``) and returns kind -> DataFrame (or str); the rule's output
``{name}_{kind}`` receives it. The data come from railride.replication.figures (Fig. 16 from
railride.simcheck). Inputs read by several items of one job (setup, claims, modes) are loaded
once, and the ride sweeps of Figs. 12-15 are computed once."""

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


def _ride_sweeps(sm, setup):
    """The ride sweeps of Figs. 12-15 (params ``opts["ride_sweeps"]``, ``ride_index``)."""
    o = sm.params.opts["ride_sweeps"]
    s = o["speeds"]
    speeds = speed_grid(s["min_m_s"], s["max_m_s"], s["step_m_s"], s["include_m_s"])
    logging.getLogger("railride.workflow").info(
        "ride sweeps: %d speeds %.6g-%.6g m/s, definition %s",
        speeds.size,
        speeds[0],
        speeds[-1],
        sm.params.ride_index,
    )
    return F.ride_sweeps(setup, speeds, sm.params.ride_index, f_band_hz=band(o))


def import_scipy_signal() -> None:
    """Import scipy.signal (Fig. 16's simulator filters with it) without the notes it writes
    into ~650 docstrings while it is imported.

    scipy (1.15 and later) parses the docstring of every function it declares array-API
    capabilities for (``scipy._lib._array_api.xp_capabilities``, numpydoc parsing) to append
    a table of backends: ~0.26 of the import's ~0.62 s of CPU, a twentieth of this job. For the
    import the parser is replaced by one that keeps the docstring as it is; it is put back
    afterwards. The functions are the same objects, only their docstrings lack that table.
    Without the private name (another scipy) scipy.signal is imported as it is.
    """
    import sys

    if "scipy.signal" in sys.modules:
        return
    try:
        import scipy._lib._array_api as xa
    except ImportError:
        xa = None
    parser = getattr(xa, "FunctionDoc", None)
    if parser is None:
        import scipy.signal

        return

    class KeepDoc:  # what xp_capabilities uses of the parser: doc["Notes"], str(doc)
        def __init__(self, f):
            self.doc = f.__doc__ or ""

        def __getitem__(self, section):
            return []

        def __str__(self):
            return "\n" + self.doc  # the first line (a signature) is dropped by the caller

    xa.FunctionDoc = KeepDoc
    try:
        import scipy.signal  # noqa: F401
    finally:
        xa.FunctionDoc = parser


def _fig16(sm, o, coherence) -> dict:
    """Both frames of Fig. 16 (railride.simcheck), with the inputs' names as columns."""
    import_scipy_signal()
    from railride import simcheck
    from railride.model import build_model
    from railride.units import kmh_to_m_s

    vehicle, all_points = load_vehicle_points(sm)
    points = {name: all_points[name] for name in o["points"]}
    spectrum = load_spectrum(sm)
    model = build_model(vehicle)
    fb = band(o)
    p, q = o["psd"], o["index"]
    psd = simcheck.psd_check(
        model,
        spectrum,
        points,
        kmh_to_m_s(p["v_kmh"]),
        p["record_s"],
        p["segment_s"],
        fb,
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
        fb,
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


def compute(sm, name):
    """The frames (and texts) of figure or table ``name``: kind -> DataFrame or str."""
    o, coh = sm.params.opts[name], sm.params.get("coherence", None)

    def setup():
        return _once("setup", lambda: load_setup(sm))

    def sweeps():
        return _once("sweeps", lambda: _ride_sweeps(sm, setup()))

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
        return {"data": sweeps()}
    if name == "fig16":
        return _fig16(sm, o, coh)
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

"""The explorer's Bokeh server app: controls, plots and tables around :class:`Explorer`.

Every control that changes the design is a slider (recomputed on release, Bokeh's
``value_throttled``) paired with a text box for an exact value (recomputed on Enter). A value is
checked by the library exactly as the CLI's ``--set`` checks it
(:func:`railride.parameters.with_overrides`); a refused value shows the library's message and
changes nothing. The speed of the PSD view follows the slider while it is dragged (a PSD at
one speed costs about a millisecond).

Named Bokeh models (for scripts and browser tests, ``Bokeh.documents[0].get_model_by_name``):
``ride_<scenario>_<body>`` and ``psd_<scenario>_<body>`` (ColumnDataSources, scenario
``file`` or ``current``, body ``flexible`` or ``rigid``), ``slider_<key>`` / ``text_<key>``
for each control (key as in ``with_overrides``, or ``x_m``, ``y_m``, ``v_kmh``), ``point``,
``spectrum``, ``coherence`` (Selects), ``set`` (free ``NAME=VALUE`` box),
``comfort`` (the comfort table's source; the tables ``comfort_table``, ``modes_table``), ``error`` (a Div), ``state`` (a source whose
``json`` column holds the committed state: revision, overrides, point, error, timings),
``modes`` (the modes table's source), ``reset``, ``export_vehicle``, ``export_modes``,
``export_curves``, ``export_psd`` (Buttons), ``download`` (the source a download is sent
through), ``bundle`` (the source each change's plot and table data arrive through).

The page's copies of the plotted sources, the tables, the state, the plot titles and ranges
are written by the page itself from ``bundle`` (one message per change, see
:class:`_Bundle`); the server's copies of those models keep their initial values, and what
is shown is held by :class:`ExplorerApp`. Read them in the page, not on the server.
"""

from __future__ import annotations

import functools
import html
import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bokeh.application import Application
from bokeh.application.handlers.function import FunctionHandler
from bokeh.document import Document
from bokeh.layouts import column, row
from bokeh.models import (
    Button,
    ColumnDataSource,
    CustomJS,
    DataTable,
    Div,
    LabelSet,
    NumberFormatter,
    Select,
    Slider,
    Span,
    TableColumn,
    TextInput,
)
from bokeh.plotting import figure

from .. import track as trk
from ..parameters import PARAMETER_SPEC, FloorPoint, ParameterError, Vehicle
from ..ride import DEFINITIONS, PAPER_DEFINITION
from ..units import KMH_PER_M_S
from .engine import (
    BODIES,
    Explorer,
    curves_table,
    modes_table,
    parse_assignment,
    psd_table,
    to_csv_text,
    vehicle_table,
)

__all__ = ["ExplorerApp", "make_application", "serve"]

#: Vehicle parameters with a slider (more with the free ``NAME=VALUE`` box).
SLIDER_PARAMETERS = ("ks", "cs", "kp", "cp")

#: Default speed of the PSD view, km/h (the paper's 298.8 km/h = 83 m/s, on the speed grid).
DEFAULT_V_KMH = 298.8

#: Highest frequency sent to the PSD view, Hz (the ride index integrates to 100 Hz; the PSD
#: export has every node): fewer points, a faster repaint.
PSD_VIEW_MAX_HZ = 50.0

_COLOURS = {"flexible": "#1f77b4", "rigid": "#d62728"}
_DOWNLOAD_JS = """
const d = src.data;
if (!d.text || d.text.length == 0) { return; }
const blob = new Blob([d.text[0]], {type: 'text/csv'});
const a = document.createElement('a');
a.href = URL.createObjectURL(blob);
a.download = d.filename[0];
document.body.appendChild(a);
a.click();
setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
"""


_BUNDLE_JS = """
const d = bundle.data;
if (!d.meta || d.meta.length == 0) { return; }
const meta = JSON.parse(d.meta[0]);
const buf = d.values[0];
const take = (c) => (c.s !== undefined) ? c.s
    : new Float64Array(buf.buffer, buf.byteOffset + 8 * c.o, c.n);
for (const [name, cols] of Object.entries(meta.sources)) {
  const src = sources[name];
  const old = src.data;
  const data = Object.assign({}, old);
  for (const [col, c] of Object.entries(cols)) { data[col] = take(c); }
  const table = tables[name];
  const view = (table === undefined) ? null : Bokeh.index.find_one(table);
  // a table's cells that changed (bokeh 3.9's table view does not redraw on new values of
  // the same length; redrawing every row re-styles the whole table: ~20 ms a table)
  let cells = (view == null || view.grid == null) ? null : [];
  for (const col of Object.keys(cols)) {
    if (cells === null) { break; }
    const j = view.grid.getColumns().findIndex((c) => c.field == col);
    const a = old[col], b = data[col];
    if (a == null || a.length != b.length || b.length != view.data.getLength()) { cells = null; }
    else if (j >= 0) {
      for (let i = 0; i < b.length; i++) { if (a[i] !== b[i]) { cells.push([i, j]); } }
    }
  }
  src.setv({data: data}, {sync: false});
  if (view != null && view.grid != null) {
    if (cells === null) { table.view.change.emit(); }
    else { for (const [i, j] of cells) { view.grid.updateCell(view.data.index.indexOf(i), j); } }
  }
}
const p = meta.props;
const set = (obj, attrs) => obj.setv(attrs, {sync: false});
if (p.ride_title !== undefined) { set(ride.title, {text: p.ride_title}); }
if (p.psd_title !== undefined) { set(psd.title, {text: p.psd_title}); }
if (p.ride_y !== undefined) { set(ride.y_range, {start: p.ride_y[0], end: p.ride_y[1]}); }
if (p.psd_y !== undefined) { set(psd.y_range, {start: p.psd_y[0], end: p.psd_y[1]}); }
if (p.span !== undefined) { set(span, {location: p.span}); }
if (p.state !== undefined) { set(state, {data: {json: [p.state]}}); }
"""


class _Bundle:
    """What one callback changes in the plots and tables, sent to the page as one message.

    Bokeh's server sends every changed property as a message of its own (a header, metadata,
    content and a frame per array); the page then handles each message as a task of its own,
    and may repaint between them. A design change touched 11 models: 45 WebSocket frames,
    about 50 ms of the page's main thread before its repaint (benchmarks/README.md). The
    bundle carries every changed column packed in one float64 array (strings in its JSON
    metadata) and the changed plot properties; the page's JavaScript (``_BUNDLE_JS``) writes
    them into the named models without echoing them to the server (``sync: false``). The
    server's own copies of those models keep their initial (empty) values: what is shown
    lives in :class:`ExplorerApp` and in the ``bundle`` source.
    """

    def __init__(self) -> None:
        self.parts: list[np.ndarray] = []
        self.n = 0
        self.sources: dict[str, dict] = {}
        self.props: dict = {}

    def column(self, source: str, col: str, values) -> None:
        cols = self.sources.setdefault(source, {})
        if isinstance(values, np.ndarray):
            a = np.ascontiguousarray(values, dtype=np.float64).ravel()
            cols[col] = {"o": self.n, "n": int(a.size)}
            self.parts.append(a)
            self.n += a.size
        else:
            cols[col] = {"s": list(values)}

    def __bool__(self) -> bool:
        return bool(self.sources or self.props)

    def data(self) -> dict:
        values = np.concatenate(self.parts) if self.parts else np.zeros(0)
        meta = json.dumps({"sources": self.sources, "props": self.props})
        return {"values": [values], "meta": [meta]}


def _combined(method):
    """Run a callback with the document held and the page's plot updates bundled: its changes
    reach the page in as few messages as possible (one repaint)."""

    @functools.wraps(method)
    def wrapper(self, *args):
        self.doc.hold("combine")
        try:
            return method(self, *args)
        finally:
            try:
                self._flush()
            finally:
                self.doc.unhold()

    return wrapper


def _nice_range(lo: float, hi: float, shown: tuple | None) -> tuple[float, float]:
    """A linear axis range for data in ``[lo, hi]``: ``shown`` while the data fill more than
    half of it (the axis does not move on every small design change), else ends rounded
    outwards to a tenth of a 1-2-5 step."""
    inside = shown is not None and shown[0] <= lo and hi <= shown[1]
    if inside and hi - lo > 0.5 * (shown[1] - shown[0]):
        return shown
    span = max(hi - lo, 1e-12 * max(abs(hi), 1.0))
    raw = span / 5.0
    mag = 10.0 ** np.floor(np.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 5.0, 10.0) if m * mag >= raw) / 2.0
    start = np.floor((lo - 0.05 * span) / step) * step
    end = np.ceil((hi + 0.05 * span) / step) * step
    return float(max(start, 0.0) if lo >= 0 else start), float(end)


def _log_range(top: float, shown: tuple | None) -> tuple[float, float]:
    """The PSD axis: from six decades below the peak to 3x above it, the end on a
    half-decade; kept while the peak stays between 1/10 and 1/1.5 of the shown end."""
    if shown is not None and shown[1] / 10.0 <= top <= shown[1] / 1.5:
        return shown
    end = 10.0 ** (np.ceil(2.0 * np.log10(3.0 * top)) / 2.0)
    return float(end * 10.0**-6.5), float(end)


def _fmt(value: float) -> str:
    return f"{value:.6g}"


class _Control:
    """A slider and a text box for one value; ``apply(raw)`` is the app's check-and-commit."""

    def __init__(self, key, title, unit, file_value, start, end, step, apply, live=False):
        self.key = key
        self.file_value = float(file_value)
        self.apply = apply
        self._shown_value, self._shown_text = self.file_value, _fmt(file_value)
        self.slider = Slider(
            title=f"{title}, {unit} (file {_fmt(file_value)})",
            start=start,
            end=end,
            step=step,
            value=float(file_value),
            name=f"slider_{key}",
            width=255,
            show_value=False,
        )
        self.text = TextInput(value=_fmt(file_value), name=f"text_{key}", width=100)
        self.layout = row(self.slider, self.text)
        self.slider.on_change("value" if live else "value_throttled", self._on_slider)
        self.text.on_change("value", self._on_text)

    def show(self, value: float) -> None:
        """Display ``value`` without triggering a recomputation.

        The document is usually held while a callback runs, so the widgets' change callbacks
        fire later: they recognise the displayed value and do nothing.
        """
        value = float(value)
        self._shown_value, self._shown_text = value, _fmt(value)
        self.slider.start = min(self.slider.start, value)
        self.slider.end = max(self.slider.end, value)
        self.slider.value = value
        self.text.value = self._shown_text

    def _on_slider(self, attr, old, new) -> None:
        if new is None or float(new) == self._shown_value:
            return
        self.apply(self.key, float(new), self)

    def _on_text(self, attr, old, new) -> None:
        if new.strip() == self._shown_text:
            return
        self.apply(self.key, new.strip(), self)


class ExplorerApp:
    """One browser session: the controls, the current design and what is shown.

    Parameters
    ----------
    doc : bokeh.document.Document
        The session's document.
    explorer : Explorer
        Shared by the server's sessions (its grids and kernels are reused).
    spectrum : str
        Initial track spectrum name.
    """

    def __init__(self, doc: Document, explorer: Explorer, spectrum: str = "fra6") -> None:
        self.doc = doc
        self.ex = explorer
        vehicle = explorer.vehicle
        self.overrides: dict[str, float] = {}
        self.point_name = next(iter(explorer.points), "custom")
        self.point = explorer.points.get(self.point_name) or explorer.custom_point(
            vehicle.L / 2, 0.0
        )
        self.spectrum = spectrum
        self.coherence = "partial"
        self.v_kmh = DEFAULT_V_KMH
        self.revision = 0
        self._file_results: dict = {}
        self._shown: dict = {}
        self._psd_top: dict = {}
        self._file_rows: list = []
        self._ride_span: dict = {}
        self._sent: dict = {}  # (source, column) -> what the page has
        self._sent_props: dict = {}
        self._out = _Bundle()
        self.result = explorer.evaluate({}, self.point, spectrum)
        self._last = {"server_ms": 0.0, "cpu_ms": 0.0, "rebuilt": self.result.rebuilt}
        self._build_controls()
        self._build_views()
        self._push_all()
        self._push_state()
        self._flush()
        doc.add_root(self.layout)
        doc.add_root(self.download)  # not drawn; roots so that the page has them
        doc.add_root(self.state)
        doc.add_root(self.bundle)
        doc.js_on_event("document_ready", self._bundle_js)  # the first design
        doc.title = "railride explore"

    # ------------------------------------------------------------------ controls
    def _build_controls(self) -> None:
        v = self.ex.vehicle
        self.controls: dict[str, _Control] = {}
        for key in SLIDER_PARAMETERS:
            value = getattr(v, key)
            unit, desc = PARAMETER_SPEC[key][:2]
            self.controls[key] = _Control(
                key,
                f"{key} {desc.split(' per ')[0]}",
                unit,
                value,
                0.0,
                4 * value,
                value / 100,
                self._apply,
            )
        for m in sorted(v.modes, key=lambda m: (m.kind, m.order)):
            key = f"{m.kind}{m.order}"
            self.controls[f"{key}.f_hz"] = _Control(
                f"{key}.f_hz",
                f"{key} frequency",
                "Hz",
                m.f_hz,
                round(0.5 * m.f_hz, 2),
                round(1.5 * m.f_hz, 2),
                0.01,
                self._apply,
            )
            self.controls[f"{key}.zeta"] = _Control(
                f"{key}.zeta",
                f"{key} damping ratio",
                "-",
                m.zeta,
                0.0,
                max(0.05, 4 * m.zeta),
                0.0005,
                self._apply,
            )
        self.set_box = TextInput(
            title="any parameter, NAME=VALUE in SI units (as --set)",
            placeholder="e.g. mc=18000 or torsion1.zeta=0.02",
            name="set",
            width=350,
        )
        self.set_box.on_change("value", self._on_set)
        names = list(self.ex.points) + ["custom"]
        self.point_select = Select(
            title="floor point", value=self.point_name, options=names, name="point", width=110
        )
        self.point_select.on_change("value", self._on_point_name)
        self.x_control = _Control(
            "x_m", "x from the rear end", "m", self.point.x_m, 0.0, v.L, 0.05, self._apply_point
        )
        half = max(2.0, abs(self.point.y_m) * 1.5)
        self.y_control = _Control(
            "y_m", "y to the right", "m", self.point.y_m, -half, half, 0.01, self._apply_point
        )
        self.spectrum_select = Select(
            title="track spectrum",
            value=self.spectrum,
            options=list(trk.SPECTRUM_NAMES),
            name="spectrum",
            width=120,
        )
        self.spectrum_select.on_change("value", self._on_spectrum)
        self.coherence_select = Select(
            title="rail coherence",
            value=self.coherence,
            options=list(trk.COHERENCE_MODELS),
            name="coherence",
            width=120,
        )
        self.coherence_select.on_change("value", self._on_coherence)
        speeds = self.ex.speeds_m_s * KMH_PER_M_S
        step = float(np.round(np.min(np.diff(speeds)), 9)) if speeds.size > 1 else 1.0
        self.speed_control = _Control(
            "v_kmh",
            "speed of the PSD view",
            "km/h",
            self.v_kmh,
            float(speeds.min()),
            float(speeds.max()),
            step,
            self._apply_speed,
            live=True,
        )
        self.reset_button = Button(label="reset to the file", name="reset", width=130)
        self.reset_button.on_click(self._on_reset)
        self.export_buttons = {}
        for name, label in (
            ("export_vehicle", "vehicle CSV"),
            ("export_modes", "modes CSV"),
            ("export_curves", "ride index CSV"),
            ("export_psd", "PSD CSV"),
        ):
            b = Button(label=label, name=name, width=110)
            b.on_click(self._exporter(name))
            self.export_buttons[name] = b
        self.download = ColumnDataSource({"filename": [], "text": [], "n": []}, name="download")
        self.download.js_on_change("data", CustomJS(args={"src": self.download}, code=_DOWNLOAD_JS))
        self.error = Div(text="", name="error", width=370, height=90, styles={"color": "#b00020"})
        self.state = ColumnDataSource({"json": []}, name="state")  # a root, not drawn

    # ------------------------------------------------------------------ views
    def _build_views(self) -> None:
        unit = DEFINITIONS[PAPER_DEFINITION].unit
        self.ride = figure(
            width=760,
            height=330,
            title="ride index (EN 12299 Wb r.m.s.) against speed",
            x_axis_label="speed, km/h",
            y_axis_label=f"ride index, {unit}",
            tools="pan,box_zoom,wheel_zoom,reset,save,hover",
            # ranges set by the server (from the data, moved only when they must): no
            # automatic range recomputed, and sent back to the server, on every change
            x_range=(
                float(self.ex.speeds_m_s.min() * KMH_PER_M_S),
                float(self.ex.speeds_m_s.max() * KMH_PER_M_S),
            ),
            y_range=(0.0, 1.0),
        )
        self.psd = figure(
            width=760,
            height=330,
            title="vertical acceleration PSD at the chosen speed",
            x_axis_label="frequency, Hz",
            y_axis_label="PSD, (m/s^2)^2/Hz",
            y_axis_type="log",
            x_range=(0.0, 30.0),
            y_range=(1e-8, 1.0),
            tools="pan,box_zoom,wheel_zoom,reset,save,hover",
        )
        self.sources = {}
        legend = []
        for scenario, dash, alpha in (("file", "dashed", 0.8), ("current", "solid", 1.0)):
            for body in BODIES:
                label = (
                    f"{'file (the paper’s reading)' if scenario == 'file' else 'current'} {body}"
                )
                legend.append(
                    f'<span style="display:inline-block;width:30px;vertical-align:middle;'
                    f'border-top:2px {dash} {_COLOURS[body]};opacity:{alpha}"></span> '
                    f"{html.escape(label)}"
                )
                src = ColumnDataSource({"v_kmh": [], "index": []}, name=f"ride_{scenario}_{body}")
                self.ride.line(
                    "v_kmh",
                    "index",
                    source=src,
                    color=_COLOURS[body],
                    line_dash=dash,
                    line_alpha=alpha,
                    line_width=2 if scenario == "current" else 1.5,
                )
                self.sources[f"ride_{scenario}_{body}"] = src
                psrc = ColumnDataSource({"f_hz": [], "psd": []}, name=f"psd_{scenario}_{body}")
                self.psd.line(
                    "f_hz",
                    "psd",
                    source=psrc,
                    color=_COLOURS[body],
                    line_dash=dash,
                    line_alpha=alpha,
                    line_width=1.5 if scenario == "current" else 1.0,
                )
                self.sources[f"psd_{scenario}_{body}"] = psrc
        # one legend for both plots, in a Div drawn once: bokeh 3.9's Legend is an HTML
        # element that each repaint re-positions (a stylesheet replaced, a forced layout):
        # ~10 ms of the page per plot and change
        self.legend = Div(
            text=" &nbsp; ".join(legend)
            + " &nbsp; grey: the PSD view’s speed (top), the modes (bottom)",
            width=760,
        )
        self.speed_span = Span(location=self.v_kmh, dimension="height", line_color="gray")
        self.ride.add_layout(self.speed_span)
        # mode lines: not part of the PSD's automatic y range
        self.mode_lines = ColumnDataSource(
            {"f_hz": [], "y0": [], "y1": [], "label": []}, name="mode_lines"
        )
        self.psd.segment(
            "f_hz", "y0", "f_hz", "y1", source=self.mode_lines, color="gray", line_alpha=0.5
        )
        self.psd.add_layout(
            LabelSet(
                x="f_hz",
                y=5,
                y_units="screen",
                text="label",
                source=self.mode_lines,
                angle=np.pi / 2,
                text_font_size="8pt",
                text_color="gray",
                x_offset=-2,
            )
        )
        self.modes_source = ColumnDataSource(
            {"mode": [], "name": [], "f_undamped_hz": [], "f_damped_hz": [], "zeta": []},
            name="modes",
        )
        num = NumberFormatter(format="0.000")
        self.modes_view = DataTable(
            source=self.modes_source,
            columns=[
                TableColumn(field="mode", title="mode", width=45),
                TableColumn(field="name", title="name", width=270),
                TableColumn(
                    field="f_undamped_hz", title="f undamped, Hz", formatter=num, width=150
                ),
                TableColumn(field="f_damped_hz", title="f damped, Hz", formatter=num, width=150),
                TableColumn(
                    field="zeta",
                    title="zeta",
                    formatter=NumberFormatter(format="0.0000"),
                    width=125,
                ),
            ],
            width=760,
            height=300,
            index_position=None,
            autosize_mode="none",  # fixed widths: no column measuring on every change
            name="modes_table",
        )
        self.comfort_source = ColumnDataSource(
            {"design": [], "v_kmh": [], "a_wb": [], "en12299": [], "iso2631": []},
            name="comfort",
        )
        self.comfort = DataTable(
            source=self.comfort_source,
            columns=[
                TableColumn(field="design", title="comfort at", width=120),
                TableColumn(field="v_kmh", title="km/h", width=55),
                TableColumn(
                    field="a_wb",
                    title="a Wb, m/s^2",
                    formatter=NumberFormatter(format="0.000"),
                    width=100,
                ),
                TableColumn(field="en12299", title="EN 12299 N_MVZ = 6 a Wb", width=210),
                TableColumn(field="iso2631", title="ISO 2631-1 a Wk, m/s^2", width=260),
            ],
            width=760,
            height=130,
            index_position=None,
            autosize_mode="none",
            name="comfort_table",
        )
        self.bundle = ColumnDataSource({"values": [], "meta": []}, name="bundle")
        self._bundle_js = CustomJS(
            args={
                "bundle": self.bundle,
                "sources": {
                    **self.sources,
                    "modes": self.modes_source,
                    "mode_lines": self.mode_lines,
                    "comfort": self.comfort_source,
                },
                "ride": self.ride,
                "psd": self.psd,
                "span": self.speed_span,
                "state": self.state,
                "tables": {"modes": self.modes_view, "comfort": self.comfort},
            },
            code=_BUNDLE_JS,
        )
        self.bundle.js_on_change("data", self._bundle_js)
        v = self.ex.vehicle
        header = Div(
            text=f"<b>railride explore</b> &middot; {html.escape(Path(v.source).name)} "
            f"&middot; {self.ex.speeds_m_s.size} speeds, ride index "
            f"{PAPER_DEFINITION} ({DEFINITIONS[PAPER_DEFINITION].description})",
            width=1150,
        )
        controls = column(
            Div(text="<b>suspension</b>"),
            *[self.controls[k].layout for k in SLIDER_PARAMETERS],
            Div(text="<b>car-body modes</b>"),
            *[c.layout for k, c in self.controls.items() if k not in SLIDER_PARAMETERS],
            self.set_box,
            Div(text="<b>floor point, track, speed</b>"),
            row(self.point_select, self.spectrum_select, self.coherence_select),
            self.x_control.layout,
            self.y_control.layout,
            self.speed_control.layout,
            row(self.reset_button),
            Div(text="export:"),
            row(*list(self.export_buttons.values())[:2]),
            row(*list(self.export_buttons.values())[2:]),
            self.error,
            width=380,
        )
        views = column(self.legend, self.ride, self.comfort, self.psd, self.modes_view)
        self.layout = column(header, row(controls, views))

    # ------------------------------------------------------------------ computing
    def _file_result(self, point: FloorPoint, spectrum: str):
        key = (point.x_m, point.y_m, point.name, spectrum)
        if key not in self._file_results:
            if len(self._file_results) > 16:
                self._file_results.clear()
            self._file_results[key] = self.ex.evaluate({}, point, spectrum)
        return self._file_results[key]

    def _recompute(self, overrides=None, point=None, spectrum=None) -> bool:
        """Evaluate a candidate state; commit and show it, or show the error and keep all."""
        t0, c0 = time.perf_counter(), time.process_time()
        overrides = self.overrides if overrides is None else overrides
        point = self.point if point is None else point
        spectrum = self.spectrum if spectrum is None else spectrum
        try:
            result = self.ex.evaluate(overrides, point, spectrum)
            self._file_result(point, spectrum)
        except (ParameterError, ValueError) as exc:
            self._refuse(str(exc))
            return False
        self.result, self.overrides = result, dict(result.overrides)
        self.point, self.spectrum = point, spectrum
        self.error.text = ""
        self._push_all()
        self._last = {
            "server_ms": 1e3 * (time.perf_counter() - t0),
            "cpu_ms": 1e3 * (time.process_time() - c0),
            "rebuilt": result.rebuilt,
        }
        self._push_state()
        return True

    def _refuse(self, message: str) -> None:
        self.error.text = html.escape(message)
        self._sync_controls()
        self._push_state(error=message)

    # ------------------------------------------------------------------ callbacks
    @_combined
    def _apply(self, key, raw, control) -> None:
        if self._recompute(overrides={**self.overrides, key: raw}):
            control.show(self.overrides[key])  # the other controls are as they were

    @_combined
    def _apply_point(self, key, raw, control) -> None:
        x = raw if key == "x_m" else self.point.x_m
        y = raw if key == "y_m" else self.point.y_m
        try:
            point = self.ex.custom_point(x, y, self.result.vehicle)
        except (ParameterError, ValueError) as exc:
            self._refuse(str(exc))
            return
        if self._recompute(point=point):
            self.point_name = "custom"
        self._sync_controls()

    @_combined
    def _apply_speed(self, key, raw, control) -> None:
        try:
            v = float(raw)
        except ValueError:
            v = float("nan")
        speeds = self.ex.speeds_m_s * KMH_PER_M_S
        if not speeds.min() * (1 - 1e-12) <= v <= speeds.max() * (1 + 1e-12):
            self._refuse(
                f"speed = {raw!r}: expected {speeds.min():g} <= v <= {speeds.max():g} km/h "
                "(the speeds of the ride-index curves)"
            )
            return
        self.v_kmh = v
        self.error.text = ""
        self._push_speed()
        self._push_state()

    @_combined
    def _on_set(self, attr, old, new) -> None:
        if not new.strip():
            return
        try:
            key, raw = parse_assignment(new)
        except ValueError as exc:
            self._refuse(str(exc))
            return
        if self._recompute(overrides={**self.overrides, key: raw}):
            self.set_box.value = ""
        self._sync_controls()

    @_combined
    def _on_point_name(self, attr, old, new) -> None:
        if new == "custom" or new not in self.ex.points:
            self.point_name = "custom"
            return
        if self._recompute(point=self.ex.points[new]):
            self.point_name = new
        self._sync_controls()

    @_combined
    def _on_spectrum(self, attr, old, new) -> None:
        self._recompute(spectrum=new)
        self._sync_controls()

    @_combined
    def _on_coherence(self, attr, old, new) -> None:
        t0, c0 = time.perf_counter(), time.process_time()
        if new not in trk.COHERENCE_MODELS:
            self._refuse(f"coherence = {new!r}: expected one of {trk.COHERENCE_MODELS}")
            return
        self.coherence = new
        self._push_all()
        self._last = {
            "server_ms": 1e3 * (time.perf_counter() - t0),
            "cpu_ms": 1e3 * (time.process_time() - c0),
            "rebuilt": 0,
        }
        self._push_state()

    @_combined
    def _on_reset(self) -> None:
        self._recompute(overrides={})
        self._sync_controls()

    def _exporter(self, what: str):
        def callback() -> None:
            self._on_export(what)

        return callback

    @_combined
    def _on_export(self, what: str) -> None:
        stem = Path(self.ex.vehicle.source).stem
        res, ref = self.result, self.ex.vehicle
        shown = {"file": self._file_result(self.point, self.spectrum), "current": res}
        if what == "export_vehicle":
            name, text = f"{stem}_explored.csv", to_csv_text(vehicle_table(res.vehicle, ref), None)
        elif what == "export_modes":
            name = f"{stem}_explored_modes.csv"
            text = to_csv_text(modes_table(res.vehicle, ref), None)
        elif what == "export_curves":
            name, text = f"{stem}_ride_index.csv", to_csv_text(curves_table(shown, self.coherence))
        else:
            name = f"{stem}_psd_{self.v_kmh:g}kmh.csv"
            text = to_csv_text(psd_table(shown, self.v_kmh / KMH_PER_M_S, self.coherence))
        n = (self.download.data.get("n") or [0])[0] + 1
        self.download.data = {"filename": [name], "text": [text], "n": [n]}

    # ------------------------------------------------------------------ showing
    def _sync_controls(self) -> None:
        """Show the committed state in every control (a refused value is taken back)."""
        v = self.result.vehicle
        modes = {f"{m.kind}{m.order}": m for m in v.modes}
        for key, control in self.controls.items():
            if "." in key:
                name, field = key.split(".")
                control.show(getattr(modes[name], field))
            else:
                control.show(getattr(v, key))
        self.x_control.show(self.point.x_m)
        self.y_control.show(self.point.y_m)
        self.speed_control.show(self.v_kmh)
        for select, value in (
            (self.point_select, self.point_name),
            (self.spectrum_select, self.spectrum),
            (self.coherence_select, self.coherence),
        ):
            if select.value != value:
                select.value = value

    def _shown_changed(self, what: str, key) -> bool:
        """Whether the file's curves ``what`` must be computed again (they change with the
        point, spectrum, coherence and speed, never with the design)."""
        if self._shown.get(what) == key:
            return False
        self._shown[what] = key
        return True

    def _send(self, source: str, col: str, values) -> None:
        """Put a column into the pending bundle unless the page has it already."""
        old = self._sent.get((source, col))
        if old is not None and len(old) == len(values):
            if isinstance(values, np.ndarray) and np.array_equal(old, values):
                return
            if not isinstance(values, np.ndarray) and list(old) == list(values):
                return
        self._sent[source, col] = values
        self._out.column(source, col, values)

    def _send_prop(self, name: str, value) -> None:
        if self._sent_props.get(name) != value:
            self._sent_props[name] = value
            self._out.props[name] = value

    def _flush(self) -> None:
        """Send the pending bundle (one message), if anything changed."""
        out, self._out = self._out, _Bundle()
        if out:
            self.bundle.data = out.data()

    def _push_all(self) -> None:
        file = self._file_result(self.point, self.spectrum)
        v_kmh = self.ex.speeds_m_s * KMH_PER_M_S
        scenarios = [("current", self.result)]
        if self._shown_changed("ride", (self.point, self.spectrum, self.coherence)):
            scenarios.append(("file", file))
        for scenario, res in scenarios:
            for body in BODIES:
                name = f"ride_{scenario}_{body}"
                index = res.index(body, self.coherence)
                self._send(name, "v_kmh", v_kmh)
                self._send(name, "index", index)
                self._ride_span[scenario, body] = (float(np.min(index)), float(np.max(index)))
        lo = min(s[0] for s in self._ride_span.values())
        hi = max(s[1] for s in self._ride_span.values())
        self._send_prop("ride_y", _nice_range(lo, hi, self._sent_props.get("ride_y")))
        table = self.result.modes
        if not table.equals(self._shown.get("modes")):
            self._shown["modes"] = table
            for c in self.modes_source.data:
                values = table[c].to_numpy()
                self._send("modes", c, values if values.dtype.kind in "fiu" else values.tolist())
            f = table["f_undamped_hz"].to_numpy()
            keep = f < 100.0
            self._send("mode_lines", "f_hz", f[keep])
            self._send("mode_lines", "y0", np.full(keep.sum(), 1e-30))
            self._send("mode_lines", "y1", np.full(keep.sum(), 1e30))
            self._send("mode_lines", "label", [str(m) for m in table["mode"].to_numpy()[keep]])
        self._send_prop("ride_title", self._ride_title())
        self._push_speed()

    def _ride_title(self) -> str:
        return (
            f"ride index against speed at {self.point.name} "
            f"(x = {self.point.x_m:g} m, y = {self.point.y_m:g} m), {self.spectrum}, {self.coherence}"
        )

    def _psd_title(self) -> str:
        return f"vertical acceleration PSD at {self.point.name}, {self.v_kmh:g} km/h"

    def _comfort_rows(self, scenario: str, res, v: float) -> list[tuple]:
        rows = []
        for body in BODIES:
            f, psd = res.psd(body, v, self.coherence)
            shown = f <= PSD_VIEW_MAX_HZ
            name = f"psd_{scenario}_{body}"
            self._send(name, "f_hz", f[shown])
            self._send(name, "psd", psd[shown])
            self._psd_top[scenario, body] = float(np.max(psd[shown]))
            c = res.comfort(body, v, self.coherence, psd)
            rows.append(
                (
                    f"{scenario} {body}",
                    self.v_kmh,
                    c["a_wb"],
                    f"{c['n_mvz']:.2f}: {c['en12299']}",
                    f"{c['a_wk']:.3f}: {c['iso2631']}",
                )
            )
        return rows

    def _push_speed(self) -> None:
        v = self.v_kmh / KMH_PER_M_S
        rows = self._comfort_rows("current", self.result, v)
        key = (self.point, self.spectrum, self.coherence, self.v_kmh)
        if self._shown_changed("psd", key):
            self._file_rows = self._comfort_rows(
                "file", self._file_result(self.point, self.spectrum), v
            )
        self._send_prop("span", self.v_kmh)
        # y range: six decades below the highest peak (the wheelset filter's anti-peaks reach
        # 1e-17 and would flatten the view), on half-decades so that it rarely moves
        top = max(self._psd_top.values())
        self._send_prop("psd_y", _log_range(top, self._sent_props.get("psd_y")))
        self._send_prop("psd_title", self._psd_title())
        # a table, not a Div: new text in a Div re-lays out the whole page (~40 ms in Chromium)
        columns = dict(zip(self.comfort_source.data, zip(*(rows + self._file_rows))))
        for c, values in columns.items():
            numeric = all(isinstance(x, float) for x in values)
            self._send("comfort", c, np.array(values) if numeric else list(values))

    def _push_state(self, error: str | None = None) -> None:
        self.revision += 1
        text = json.dumps(
            {
                "revision": self.revision,
                "overrides": self.overrides,
                "point": [self.point.name, self.point.x_m, self.point.y_m],
                "spectrum": self.spectrum,
                "coherence": self.coherence,
                "v_kmh": self.v_kmh,
                "error": error,
                "slots": [s.grid.size for s in self.ex.slots],
                **self._last,
            }
        )
        self._send_prop("state", text)


def make_application(explorer: Explorer, spectrum: str = "fra6") -> Application:
    """A Bokeh application whose sessions share ``explorer``.

    Parameters
    ----------
    explorer : Explorer
        The shared engine (grids and kernels reused by every session).
    spectrum : str
        Initial track spectrum.

    Returns
    -------
    bokeh.application.Application
    """

    def start(doc) -> None:
        ExplorerApp(doc, explorer, spectrum)

    return Application(FunctionHandler(start))


def serve(
    vehicle: Vehicle,
    points: dict,
    *,
    host: str = "127.0.0.1",
    port: int = 5006,
    spectrum: str = "fra6",
    show: bool = False,
    on_ready: Callable[[str], None] | None = None,
    blas_threads: int | None = 1,
) -> None:
    """Serve the explorer at ``http://host:port/`` until interrupted.

    Parameters
    ----------
    vehicle : Vehicle
        The file's design.
    points : dict of str to FloorPoint
        Named floor points (may be empty: the point is then given by x and y).
    host : str
        Address to listen on (default the loopback interface only).
    port : int
        TCP port, 1-65535.
    spectrum : str
        Initial track spectrum.
    show : bool
        Open the page in the default browser.
    on_ready : callable, optional
        Called with the URL once the server listens.
    blas_threads : int or None
        Threads of the BLAS pool (``None``: as numpy starts it). One by default: the explorer's
        products are small, and on a loaded 2-core machine a second BLAS thread made a
        design change 5x slower (benchmarks/README.md).

    Raises
    ------
    ValueError
        For a bad port or thread count, or an address the server cannot listen on.
    """
    from bokeh.server.server import Server

    if isinstance(port, bool) or not isinstance(port, int) or not 0 < port < 65536:
        raise ValueError(f"--port = {port!r}: expected a TCP port 1-65535")
    if blas_threads is not None:
        from threadpoolctl import threadpool_limits

        if isinstance(blas_threads, bool) or not isinstance(blas_threads, int) or blas_threads < 1:
            raise ValueError(
                f"--blas-threads = {blas_threads!r}: expected a number of threads >= 1 "
                "(0 on the command line: numpy's default)"
            )
        threadpool_limits(limits=blas_threads, user_api="blas")
    explorer = Explorer(vehicle, points)
    first = next(iter(points.values()), None) or explorer.custom_point(vehicle.L / 2, 0.0)
    explorer.evaluate({}, first, spectrum)  # grid and kernel ready before the first page
    try:
        server = Server(
            {"/": make_application(explorer, spectrum)},
            address=host,
            port=port,
            allow_websocket_origin=[f"{host}:{port}", f"localhost:{port}", f"127.0.0.1:{port}"],
            num_procs=1,
        )
        server.start()
    except OSError as exc:  # e.g. the port is taken
        raise ValueError(f"--host/--port = {host}:{port}: cannot listen there ({exc})") from None
    url = f"http://{host}:{port}/"
    if on_ready is not None:
        on_ready(url)
    if show:
        server.io_loop.add_callback(server.show, "/")
    server.io_loop.start()

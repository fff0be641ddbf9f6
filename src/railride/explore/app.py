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
``spectrum``, ``coherence``, ``ride_view`` (Selects; ``ride_view`` "index" or "ratio", the
flexible/rigid view), ``pin``/``unpin`` (Buttons; the pinned design's curves
``ride_pinned_<body>``, the comparison's source ``compare`` and table ``compare_table``), ``set`` (free ``NAME=VALUE`` box),
``comfort`` (the comfort table's source; the tables ``comfort_table``, ``modes_table``), ``error`` (a Div
under the ``set`` box; a slider's refused value shows under it, in ``error_<key>``), ``state`` (a source whose
``json`` column holds the committed state: revision, overrides, point, error, timings),
``modes`` (the modes table's source), ``reset``, ``export_vehicle``, ``export_modes``,
``export_curves``, ``export_psd`` (Buttons), ``download`` (the source a download is sent
through), ``bundle`` (the source each change's plot and table data arrive through).

The page's copies of the plotted sources, the tables, the state, the plot titles and ranges
are written by the page itself from ``bundle`` (one message per change, see
:class:`Bundle`; on a served page a design change is two: the ride curves, then the other
views and the state, ``views_later``); the server's copies of those models keep their initial values, and what
is shown is held by :class:`ExplorerApp`. Read them in the page, not on the server.

The page keeps its committed state in its address (``?ks=1300000&point=F&coherence=...``):
the link reopens the same design (:func:`railride.explore.engine.state_from_query`).
"""

from __future__ import annotations

import html
import json
import time
from pathlib import Path
from typing import Any

import numpy as np
from bokeh.document import Document
from bokeh.events import Tap
from bokeh.layouts import column, row

# from the defining modules: bokeh.models re-exports them lazily, which type checkers do not see
from bokeh.models.callbacks import CustomJS
from bokeh.models.sources import ColumnDataSource
from bokeh.models.widgets import (
    Button,
    Div,
    RangeSlider,
    Select,
    TextInput,
)

from .. import track as trk
from ..parameters import FloorPoint, ParameterError
from ..ride import DEFINITIONS, PAPER_DEFINITION
from ..units import KMH_PER_M_S
from . import _views as V
from ._bundle import Bundle, combined
from ._controls import (
    Control,
    error_div,
    log_range,
    make_controls,
    nice_range,
    options,
    slider_sheet,
)
from .engine import (
    BODIES,
    SLIDER_PARAMETERS,
    Explorer,
    checked_speed_range,
    curves_table,
    design_value,
    mode_line_labels,
    modes_table,
    parameter_value,
    parse_assignment,
    psd_table,
    short_message,
    to_csv_text,
    vehicle_table,
)
from .floor import floor_cells, floor_map

__all__ = ["ExplorerApp"]

#: Default speed of the PSD view, km/h (the paper's 298.8 km/h = 83 m/s, on the speed grid).
DEFAULT_V_KMH = 298.8

#: Highest frequency sent to the PSD view, Hz (the ride index integrates to 100 Hz; the PSD
#: export has every node): fewer points, a faster repaint.
PSD_VIEW_MAX_HZ = 50.0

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
    query : dict, optional
        A shared address's state (:func:`railride.explore.engine.state_from_query`): taken
        where valid, the rest refused with a message.
    views_later : bool
        A design change sends the ride curves first and the other views (mode table, PSD
        view, comfort and compare tables, floor map) and the state in a second bundle, from
        the document's next tick (the server's sessions): the page repaints the ride plot
        while the server computes the rest. False: one bundle.
    """

    def __init__(
        self,
        doc: Document,
        explorer: Explorer,
        spectrum: str = "fra6",
        query: dict | None = None,
        views_later: bool = False,
    ) -> None:
        self.doc = doc
        self.views_later = views_later
        self._views_due = False  # the second bundle of a design change is scheduled
        self._state_error: str | None = None  # the error of the last state pushed
        self.ex = explorer
        vehicle = explorer.vehicle
        self.overrides: dict[str, float] = {}
        self.point_name = next(iter(explorer.points), "custom")
        self.point = explorer.points.get(self.point_name) or explorer.custom_point(
            vehicle.L / 2, 0.0
        )
        self.spectrum = spectrum
        self.coherence = "partial"
        self.ride_view = "index"  # or "ratio": flexible / rigid
        self.pinned: dict | None = None  # the overrides of a pinned design
        self.v_kmh = DEFAULT_V_KMH
        self.definition = PAPER_DEFINITION
        speeds = explorer.speeds_m_s * KMH_PER_M_S
        self.v_limits = (float(speeds.min()), float(speeds.max()))
        self.v_range = self.v_limits  # the ride plot's speeds, km/h
        self.revision = 0
        self._file_results: dict = {}
        self._shown: dict = {}
        self._psd_top: dict = {}
        self._file_rows: list = []
        self._ride_span: dict = {}
        self._sent: dict = {}  # (source, column) -> what the page has
        self._sent_props: dict = {}
        self._out = Bundle()
        self._error_at: Control | None = None  # where the message is (None: the box)
        self._error_shown = False
        self.result = explorer.evaluate({}, self.point, spectrum)
        refused = self._start_from(query or {})
        self._last = {"server_ms": 0.0, "cpu_ms": 0.0, "rebuilt": self.result.rebuilt}
        self._build_controls()
        self._build_views()
        if refused:
            self.error.text = html.escape(short_message(refused, vehicle.source))
            self._error_shown = True
        self._sync_controls()
        self._push_all()
        self._push_state(error=refused)
        self._flush()
        doc.add_root(self.layout)
        doc.add_root(self.download)  # not drawn; roots so that the page has them
        doc.add_root(self.state)
        doc.add_root(self.bundle)
        doc.js_on_event("document_ready", self._bundle_js)  # the first design
        doc.title = "railride explore"

    def _start_from(self, query: dict) -> str | None:
        """Take the state of a shared address (:func:`state_from_query`) where it is valid;
        the message of what was refused (the rest is taken), or None."""
        ex = self.ex
        try:
            if query.get("spectrum") is not None:
                trk.by_name(query["spectrum"])  # an unknown name: its message
                self.spectrum = query["spectrum"]
            if query.get("coherence") is not None:
                if query["coherence"] not in trk.COHERENCE_MODELS:
                    raise ValueError(
                        f"coherence = {query['coherence']!r}: expected one of "
                        f"{trk.COHERENCE_MODELS}"
                    )
                self.coherence = query["coherence"]
            if query.get("ride_view") is not None:
                if query["ride_view"] not in ("index", "ratio"):
                    raise ValueError(
                        f"ride_view = {query['ride_view']!r}: expected 'index' or 'ratio'"
                    )
                self.ride_view = query["ride_view"]
            if query.get("point") in ex.points:
                self.point_name, self.point = query["point"], ex.points[query["point"]]
            elif query.get("x_m") is not None or query.get("y_m") is not None:
                x = query.get("x_m", self.point.x_m)
                y = query.get("y_m", self.point.y_m)
                self.point_name, self.point = "custom", ex.custom_point(x, y, ex.vehicle)
            if query.get("v_kmh") is not None:
                v, speeds = float(query["v_kmh"]), ex.speeds_m_s * KMH_PER_M_S
                if not speeds.min() * (1 - 1e-12) <= v <= speeds.max() * (1 + 1e-12):
                    raise ValueError(
                        f"v_kmh = {query['v_kmh']!r}: expected {speeds.min():g} <= v <= "
                        f"{speeds.max():g} km/h"
                    )
                self.v_kmh = v
            if query.get("definition") is not None:
                if query["definition"] not in DEFINITIONS:
                    raise ValueError(
                        f"definition = {query['definition']!r}: expected one of "
                        f"{sorted(DEFINITIONS)}"
                    )
                self.definition = query["definition"]
            self.v_range = checked_speed_range(
                self.v_limits, query.get("v_min_kmh"), query.get("v_max_kmh")
            )
            self.result = ex.evaluate(
                query.get("overrides", {}), self.point, self.spectrum, self.definition
            )
            self.overrides = dict(self.result.overrides)
        except (ParameterError, ValueError) as exc:
            self.result = ex.evaluate({}, self.point, self.spectrum, self.definition)
            return f"the address's state was refused: {exc}"
        return None

    # ------------------------------------------------------------------ controls
    def _build_controls(self) -> None:
        self.slider_sheet = slider_sheet()  # one for every slider of the page
        self.controls = make_controls(self.ex.vehicle, self._apply, self.slider_sheet)
        self.set_box = TextInput(
            title="any parameter, NAME=VALUE in SI units (as --set)",
            placeholder="e.g. mc=18000 or torsion1.zeta=0.02",
            name="set",
            width=350,
        )
        self.set_box.on_change("value", self._on_set)
        self.error = error_div("error")  # under the NAME=VALUE box; the sliders have their own
        self._point_controls()
        self._buttons()
        self.state = ColumnDataSource({"json": []}, name="state")  # a root, not drawn

    def _point_controls(self) -> None:
        """The floor point (by name, or x and y), the track and coherence, the PSD's speed."""
        v = self.ex.vehicle
        names: list[str | tuple[Any, str]] = [*self.ex.points, "custom"]
        self.point_select = Select(
            title="floor point", value=self.point_name, options=names, name="point", width=110
        )
        self.point_select.on_change("value", self._on_point_name)
        self.x_control = Control(
            "x_m",
            "x from the rear end",
            "m",
            self.point.x_m,
            0.0,
            v.L,
            0.05,
            self._apply_point,
            sheet=self.slider_sheet,
        )
        half = max(2.0, abs(self.point.y_m) * 1.5)
        self.y_control = Control(
            "y_m",
            "y to the right",
            "m",
            self.point.y_m,
            -half,
            half,
            0.01,
            self._apply_point,
            sheet=self.slider_sheet,
        )
        if self.point_name in self.ex.points:
            self.x_control.set_reference(self.point.x_m, f"point {self.point_name}")
            self.y_control.set_reference(self.point.y_m, f"point {self.point_name}")
        self.spectrum_select = Select(
            title="track spectrum",
            value=self.spectrum,
            options=options(trk.SPECTRUM_NAMES),
            name="spectrum",
            width=120,
        )
        self.spectrum_select.on_change("value", self._on_spectrum)
        self.coherence_select = Select(
            title="rail coherence",
            value=self.coherence,
            options=options(trk.COHERENCE_MODELS),
            name="coherence",
            width=120,
        )
        self.coherence_select.on_change("value", self._on_coherence)
        self.view_select = Select(
            title="ride plot",
            value=self.ride_view,
            options=options([("index", "ride index"), ("ratio", "flexible / rigid")]),
            name="ride_view",
            width=130,
        )
        self.view_select.on_change("value", self._on_ride_view)
        self.definition_select = Select(
            title="ride index",
            value=self.definition,
            options=options([(k, f"{k}: {d.description}") for k, d in sorted(DEFINITIONS.items())]),
            name="definition",
            width=370,
        )
        self.definition_select.on_change("value", self._on_definition)
        a, b = self.v_limits
        self.range_slider = RangeSlider(
            title="speeds of the ride plot, km/h",
            start=a,
            end=b,
            value=self.v_range,
            step=1.0,
            name="speed_range",
            width=350,
            stylesheets=[self.slider_sheet],
        )
        self.range_slider.on_change("value", self._on_speed_range)
        speeds = self.ex.speeds_m_s * KMH_PER_M_S
        step = float(np.round(np.min(np.diff(speeds)), 9)) if speeds.size > 1 else 1.0
        self.speed_control = Control(
            "v_kmh",
            "speed of the PSD view",
            "km/h",
            self.v_kmh,
            float(speeds.min()),
            float(speeds.max()),
            step,
            self._apply_speed,
            live=True,
            sheet=self.slider_sheet,
        )

    def _buttons(self) -> None:
        """Reset, the exports and the source a download is sent through."""
        self.reset_button = Button(label="reset to the file", name="reset", width=130)
        self.reset_button.on_click(self._on_reset)
        self.pin_button = Button(label="pin this design", name="pin", width=120)
        self.pin_button.on_click(self._on_pin)
        self.unpin_button = Button(label="unpin", name="unpin", width=70)
        self.unpin_button.on_click(self._on_unpin)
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

    # ------------------------------------------------------------------ views
    def _build_views(self) -> None:
        speeds = self.ex.speeds_m_s * KMH_PER_M_S
        unit = DEFINITIONS[PAPER_DEFINITION].unit
        self.ride = V.ride_figure(float(speeds.min()), float(speeds.max()), unit)
        self.psd = V.psd_figure()
        self.sources, self.legend = V.curves(self.ride, self.psd)
        self.speed_span = V.speed_span(self.ride, self.v_kmh)
        self.mode_lines = V.mode_lines(self.psd)
        self.modes_source, self.modes_view = V.modes_table()
        self.comfort_source, self.comfort = V.comfort_table()
        self.compare_source, self.compare = V.compare_table()
        self.cells = floor_cells(self.ex.vehicle)
        self.floor, self.floor_source, self.floor_point, self.mappers = V.floor_figure(
            self.ex.vehicle.L, self.ex.vehicle.width, self.cells, self.ex.points
        )
        self.floor.on_event(Tap, self._on_floor_tap)
        self.bundle = ColumnDataSource({"values": [], "meta": []}, name="bundle")
        self._bundle_js = V.bundle_callback(
            self.bundle,
            {
                **self.sources,
                "modes": self.modes_source,
                "mode_lines": self.mode_lines,
                "comfort": self.comfort_source,
                "compare": self.compare_source,
                "floor_map": self.floor_source,
                "floor_point": self.floor_point,
            },
            self.ride,
            self.ride.yaxis[0],
            self.psd,
            self.speed_span,
            self.state,
            {"modes": self.modes_view, "comfort": self.comfort, "compare": self.compare},
            self.floor,
            self.mappers,
        )
        self.bundle.js_on_change("data", self._bundle_js)
        self.layout = self._page()

    def _page(self):
        """The page: a header, the controls (left) and the views (right)."""
        v = self.ex.vehicle
        header = Div(
            text=f"<b>railride explore</b> &middot; {html.escape(Path(v.source).name)} "
            f"&middot; {self.ex.speeds_m_s.size} speeds, {self.v_limits[0]:g}-"
            f"{self.v_limits[1]:g} km/h &middot; the paper's ride index is {PAPER_DEFINITION}",
            width=1150,
        )
        controls = column(
            Div(text="<b>suspension</b>"),
            *[self.controls[k].layout for k in SLIDER_PARAMETERS],
            Div(text="<b>car-body modes</b>"),
            *[c.layout for k, c in self.controls.items() if k not in SLIDER_PARAMETERS],
            self.set_box,
            self.error,
            Div(text="<b>floor point, track, speed</b>"),
            row(self.point_select, self.spectrum_select, self.coherence_select),
            self.view_select,
            self.definition_select,
            self.range_slider,
            self.x_control.layout,
            self.y_control.layout,
            self.speed_control.layout,
            row(self.reset_button, self.pin_button, self.unpin_button),
            Div(text="export:"),
            row(*list(self.export_buttons.values())[:2]),
            row(*list(self.export_buttons.values())[2:]),
            width=380,
        )
        note = Div(text=html.escape(V.COMFORT_NOTE), width=760, styles={"font-size": "85%"})
        views = column(
            self.legend,
            self.ride,
            self.floor,
            self.comfort,
            note,
            self.compare,
            self.psd,
            self.modes_view,
        )
        return column(header, row(controls, views))

    # ------------------------------------------------------------------ computing
    def _file_result(self, point: FloorPoint, spectrum: str):
        key = (point.x_m, point.y_m, point.name, spectrum, self.definition)
        if key not in self._file_results:
            if len(self._file_results) > 16:
                self._file_results.clear()
            self._file_results[key] = self.ex.evaluate({}, point, spectrum, self.definition)
        return self._file_results[key]

    def _recompute(
        self, overrides=None, point=None, spectrum=None, control=None, point_name=None
    ) -> bool:
        """Evaluate a candidate state; commit and show it, or show the error (under
        ``control``, if given) and keep all. ``point_name`` is committed with ``point``."""
        t0, c0 = time.perf_counter(), time.process_time()
        overrides = self.overrides if overrides is None else overrides
        point = self.point if point is None else point
        spectrum = self.spectrum if spectrum is None else spectrum
        try:
            result = self.ex.evaluate(overrides, point, spectrum, self.definition)
            self._file_result(point, spectrum)
        except (ParameterError, ValueError) as exc:
            self._refuse(str(exc), control)
            return False
        self.result, self.overrides = result, dict(result.overrides)
        self.point, self.spectrum = point, spectrum
        if point_name is not None:
            self.point_name = point_name
        self._clear_error()
        if self.views_later:
            self._push_ride()
        else:
            self._push_all()
        self._last = {
            "server_ms": 1e3 * (time.perf_counter() - t0),
            "cpu_ms": 1e3 * (time.process_time() - c0),
            "rebuilt": result.rebuilt,
        }
        if not self.views_later:
            self._push_state()
            return True
        self._state_error = None  # committed: the state the second bundle brings has none
        if not self._views_due:  # one for a burst of changes: it shows the latest
            self._views_due = True
            self.doc.add_next_tick_callback(self._push_views)
        return True

    @combined
    def _push_views(self) -> None:
        """The second bundle of a design change (``views_later``): the views but the ride
        plot, and the state (which the page's held slider releases wait for)."""
        t0 = time.perf_counter()
        self._views_due = False
        self._push_modes()
        self._push_speed()
        self._last["views_ms"] = 1e3 * (time.perf_counter() - t0)
        self._push_state(error=self._state_error)  # a value refused meanwhile keeps its message

    def _refuse(self, message: str, control: Control | None = None) -> None:
        """Show a refused value's message next to its input (the state keeps it in full)."""
        self._clear_error()
        text = html.escape(short_message(message, self.ex.vehicle.source))
        if control is None:
            self.error.text = text
        else:
            control.show_error(text)
        self._error_at, self._error_shown = control, True
        self._sync_controls()
        self._push_state(error=message)

    def _clear_error(self) -> None:
        if not self._error_shown:
            return
        if self._error_at is None:
            self.error.text = ""
        else:
            self._error_at.show_error("")
        self._error_shown = False

    # ------------------------------------------------------------------ callbacks
    @combined
    def _apply(self, key, raw, control) -> None:
        if self._recompute(overrides={**self.overrides, key: raw}, control=control):
            control.show(self.overrides[key])  # the other controls are as they were

    @combined
    def _apply_point(self, key, raw, control) -> None:
        x = raw if key == "x_m" else self.point.x_m
        y = raw if key == "y_m" else self.point.y_m
        try:
            point = self.ex.custom_point(x, y, self.result.vehicle)
        except (ParameterError, ValueError) as exc:
            self._refuse(str(exc), control)
            return
        self._recompute(point=point, control=control, point_name="custom")
        self._sync_controls()

    @combined
    def _apply_speed(self, key, raw, control) -> None:
        try:
            v = float(raw)
        except ValueError:
            v = float("nan")
        speeds = self.ex.speeds_m_s * KMH_PER_M_S
        if not speeds.min() * (1 - 1e-12) <= v <= speeds.max() * (1 + 1e-12):
            self._refuse(
                f"speed = {raw!r}: expected {speeds.min():g} <= v <= {speeds.max():g} km/h "
                "(the speeds of the ride-index curves)",
                control,
            )
            return
        self.v_kmh = v
        self._clear_error()
        self._push_speed()
        self._push_state()

    @combined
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

    @combined
    def _on_point_name(self, attr, old, new) -> None:
        if new == "custom" or new not in self.ex.points:
            self.point_name = "custom"
            return
        self._recompute(point=self.ex.points[new], point_name=new)
        self._sync_controls()

    @combined
    def _on_spectrum(self, attr, old, new) -> None:
        self._recompute(spectrum=new)
        self._sync_controls()

    @combined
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

    @combined
    def _on_ride_view(self, attr, old, new) -> None:
        if new not in ("index", "ratio"):
            self._refuse(f"ride plot = {new!r}: expected 'index' or 'ratio'")
            return
        self.ride_view = new
        self._push_all()
        self._push_state()

    @combined
    def _on_definition(self, attr, old, new) -> None:
        if new not in DEFINITIONS:
            self._refuse(f"ride index = {new!r}: expected one of {sorted(DEFINITIONS)}")
            return
        previous, self.definition = self.definition, new
        if not self._recompute():
            self.definition = previous
        self._sync_controls()

    @combined
    def _on_speed_range(self, attr, old, new) -> None:
        try:
            self.v_range = checked_speed_range(self.v_limits, *new)
        except (TypeError, ValueError) as exc:
            self._refuse(str(exc))
            return
        self._clear_error()
        self._push_all()
        self._push_state()

    @combined
    def _on_floor_tap(self, event) -> None:
        """A click on the floor map picks the point there (to the millimetre)."""
        if event.x is None or event.y is None:
            return
        x, y = round(float(event.x), 3), round(float(event.y), 3)
        try:
            point = self.ex.custom_point(x, y, self.result.vehicle)
        except (ParameterError, ValueError) as exc:
            self._refuse(str(exc))
            return
        self._recompute(point=point, point_name="custom")
        self._sync_controls()

    @combined
    def _on_pin(self) -> None:
        self.pinned = dict(self.overrides)
        self._push_all()
        self._push_state()

    @combined
    def _on_unpin(self) -> None:
        self.pinned = None
        self._push_all()
        self._push_state()

    def _pinned_result(self):
        """The pinned design at the current point and spectrum (None: nothing pinned)."""
        if self.pinned is None:
            return None
        key = (tuple(sorted(self.pinned.items())), self.point, self.spectrum, self.definition)
        if self._shown.get("pinned_key") != key:
            self._shown["pinned_key"] = key
            self._shown["pinned"] = self.ex.evaluate(
                self.pinned, self.point, self.spectrum, self.definition
            )
        return self._shown["pinned"]

    def _push_pinned(self, v_kmh: np.ndarray, seen: np.ndarray) -> None:
        pinned = self._pinned_result()
        curves = self._ride_curves(pinned) if pinned is not None else {}
        for body in BODIES:
            name = f"ride_pinned_{body}"
            curve = curves.get(body, np.zeros(0))
            self._send(name, "v_kmh", v_kmh if curve.size else np.zeros(0))
            self._send(name, "index", curve)
            if curve.size:
                c = curve[seen]
                self._ride_span["pinned", body] = (float(np.min(c)), float(np.max(c)))
            else:
                self._ride_span.pop(("pinned", body), None)

    def _compare_rows(self, v: float) -> list[tuple]:
        """(what, pinned, current, change %) of the parameters that differ and of the ride
        index at the PSD view's speed, per body."""
        pinned = self._pinned_result()
        if pinned is None:
            return []
        rows = []
        for key in sorted(set(self.pinned or {}) | set(self.overrides)):
            a, b = parameter_value(pinned.vehicle, key), parameter_value(self.result.vehicle, key)
            if a != b:
                rows.append((key, a, b))
        for body in BODIES:
            a = pinned.comfort(body, v, self.coherence)["a_wb"]
            b = self.result.comfort(body, v, self.coherence)["a_wb"]
            rows.append((f"ride index {body} at {self.v_kmh:g} km/h", a, b))
        return [(w, a, b, 100.0 * (b / a - 1.0) if a else float("nan")) for w, a, b in rows]

    @combined
    def _on_reset(self) -> None:
        self._recompute(overrides={})
        self._sync_controls()

    def _exporter(self, what: str):
        def callback() -> None:
            self._on_export(what)

        return callback

    @combined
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
        for key, control in self.controls.items():
            control.show(design_value(v, key))
        named = self.ex.points.get(self.point_name)
        if named is not None:  # the titles name the chosen point's own position
            self.x_control.set_reference(named.x_m, f"point {named.name}")
            self.y_control.set_reference(named.y_m, f"point {named.name}")
        self.x_control.show(self.point.x_m)
        self.y_control.show(self.point.y_m)
        self.speed_control.show(self.v_kmh)
        for select, value in (
            (self.point_select, self.point_name),
            (self.spectrum_select, self.spectrum),
            (self.coherence_select, self.coherence),
            (self.view_select, self.ride_view),
            (self.definition_select, self.definition),
        ):
            if select.value != value:
                select.value = value
        if tuple(self.range_slider.value) != self.v_range:
            self.range_slider.value = self.v_range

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
        out, self._out = self._out, Bundle()
        if out:
            self.bundle.data = out.data()

    def _push_all(self) -> None:
        # the mode table, PSD view, comfort table and floor map first: they need no mean
        # square, which the explorer's worker may still be contracting (engine)
        self._push_modes()
        self._push_speed()
        self._push_ride()

    def _push_ride(self) -> None:
        file = self._file_result(self.point, self.spectrum)
        v_kmh = self.ex.speeds_m_s * KMH_PER_M_S
        scenarios = [("current", self.result)]
        key = (self.point, self.spectrum, self.coherence, self.ride_view, self.definition)
        new_curves = self._shown_changed("ride", key)
        if self._shown_changed("ride_range", self.v_range) or new_curves:
            scenarios.append(("file", file))
        seen = (v_kmh >= self.v_range[0] * (1 - 1e-12)) & (v_kmh <= self.v_range[1] * (1 + 1e-12))
        for scenario, res in scenarios:
            for body, curve in self._ride_curves(res).items():
                name = f"ride_{scenario}_{body}"
                self._send(name, "v_kmh", v_kmh)
                self._send(name, "index", curve)
                part = curve[seen]  # the y range follows the speeds shown
                self._ride_span[scenario, body] = (float(np.min(part)), float(np.max(part)))
        self._push_pinned(v_kmh, seen)
        self._send_prop("ride_x", list(self.v_range))
        lo = min(s[0] for s in self._ride_span.values())
        hi = max(s[1] for s in self._ride_span.values())
        self._send_prop("ride_y", nice_range(lo, hi, self._sent_props.get("ride_y")))
        self._send_prop("ride_title", self._ride_title())
        unit = DEFINITIONS[self.definition].unit
        label = (
            f"{self.definition}, {unit}"
            if self.ride_view == "index"
            else f"{self.definition} / the rigid body's"
        )
        self._send_prop("ride_ylabel", label)

    def _push_modes(self) -> None:
        table = self.result.modes
        shown = self._shown.get("modes")
        if shown is None or not table.equals(shown):
            self._shown["modes"] = table
            for c in self.modes_source.data:
                values = table[c].to_numpy()
                self._send(
                    "modes", str(c), values if values.dtype.kind in "fiu" else values.tolist()
                )
            f = table["f_undamped_hz"].to_numpy()
            keep = f < 100.0
            self._send("mode_lines", "f_hz", f[keep])
            self._send("mode_lines", "y0", np.full(keep.sum(), 1e-30))
            self._send("mode_lines", "y1", np.full(keep.sum(), 1e30))
            labels = mode_line_labels(f[keep], table["mode"].to_numpy()[keep], table["name"][keep])
            self._send("mode_lines", "label", labels)

    def _ride_curves(self, res) -> dict[str, np.ndarray]:
        """The ride plot's curves per body: the index, or each body's index over the rigid
        body's (the flexible/rigid ratio; the rigid body's line is then 1)."""
        index = {body: res.index(body, self.coherence) for body in BODIES}
        if self.ride_view == "index":
            return index
        rigid = index["rigid"]
        return {body: curve / rigid for body, curve in index.items()}

    def _ride_title(self) -> str:
        d = DEFINITIONS[self.definition].description
        what = d if self.ride_view == "index" else f"flexible / rigid: {d}"
        return (
            f"{what} against speed at {self.point.name} "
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
        self._push_floor(v)
        # y range: six decades below the highest peak (the wheelset filter's anti-peaks reach
        # 1e-17 and would flatten the view), on half-decades so that it rarely moves
        top = max(self._psd_top.values())
        self._send_prop("psd_y", log_range(top, self._sent_props.get("psd_y")))
        self._send_prop("psd_title", self._psd_title())
        # a table, not a Div: new text in a Div re-lays out the whole page (~40 ms in Chromium)
        columns = dict(zip(self.comfort_source.data, zip(*(rows + self._file_rows))))
        for c, values in columns.items():
            numeric = all(isinstance(x, float) for x in values)
            self._send("comfort", str(c), np.array(values) if numeric else list(values))
        compare = self._compare_rows(v)
        for j, c in enumerate(self.compare_source.data):
            col = [r[j] for r in compare]
            self._send("compare", str(c), col if j == 0 else np.array(col, dtype=float))

    def _push_floor(self, v_m_s: float) -> None:
        """The floor map of the current design (flexible body) at the PSD view's speed and the
        chosen point on it."""
        xs, ys = self.cells[0], self.cells[1]
        values = floor_map(self.result, "flexible", v_m_s, self.coherence, xs, ys).ravel()
        self._send("floor_map", "value", values)
        self._send("floor_point", "x", np.array([self.point.x_m]))
        self._send("floor_point", "y", np.array([self.point.y_m]))
        # the colour scale and the title move only when they must (a new range or title costs
        # the page a re-layout of the plot and its colour bar)
        lo, hi = float(values.min()), float(values.max())
        shown = self._sent_props.get("map_range")
        self._send_prop(
            "map_range", list(nice_range(lo, hi, None if shown is None else tuple(shown)))
        )
        unit = DEFINITIONS[self.definition].unit
        self._send_prop(
            "map_title",
            f"{self.definition} ({unit}) over the floor, flexible body, {self.v_kmh:g} km/h: "
            "click to pick a point",
        )

    def _push_state(self, error: str | None = None) -> None:
        self._state_error = error  # the last action's (a second bundle still due repeats it)
        self.revision += 1
        text = json.dumps(
            {
                "revision": self.revision,
                "overrides": self.overrides,
                "point": [self.point.name, self.point.x_m, self.point.y_m],
                "point_name": self.point_name,
                "spectrum": self.spectrum,
                "coherence": self.coherence,
                "ride_view": self.ride_view,
                "pinned": self.pinned,
                "v_kmh": self.v_kmh,
                "definition": self.definition,
                "paper_definition": PAPER_DEFINITION,
                "v_range": list(self.v_range),
                "v_limits": list(self.v_limits),
                "error": error,
                "slots": [s.grid.size for s in self.ex.slots],
                **self._last,
            }
        )
        self._send_prop("state", text)

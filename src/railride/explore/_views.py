"""The explorer's plots and tables (Bokeh models), empty: the page fills them from the bundle.

Named models: ``ride_<scenario>_<body>`` and ``psd_<scenario>_<body>`` (the curves' sources),
``ride_plot`` and ``psd_plot`` (the figures), ``mode_lines``, ``modes`` and ``modes_table``, ``comfort``
and ``comfort_table``, ``floor`` (the floor map's figure), ``floor_map`` (its cells) and ``floor_point`` (the chosen point).
"""

from __future__ import annotations

import html

import numpy as np
from bokeh.models.annotations import ColorBar, LabelSet, Span
from bokeh.models.callbacks import CustomJS
from bokeh.models.mappers import LinearColorMapper
from bokeh.models.ranges import Range1d
from bokeh.models.sources import ColumnDataSource
from bokeh.models.widgets import DataTable, Div, NumberFormatter, TableColumn
from bokeh.palettes import Viridis256
from bokeh.plotting import figure
from bokeh.transform import transform

from ._bundle import BUNDLE_JS
from .engine import BODIES

COLOURS = {"flexible": "#1f77b4", "rigid": "#d62728"}
TOOLS = "pan,box_zoom,wheel_zoom,reset,save,hover"
#: (scenario, line dash, alpha, width on the ride plot, width on the PSD plot)
SCENARIOS = (("file", "dashed", 0.8, 1.5, 1.0), ("current", "solid", 1.0, 2.0, 1.5))


def ride_figure(v_min_kmh: float, v_max_kmh: float, unit: str):
    """The ride index against speed (ranges set by the server, from the data: no automatic
    range recomputed, and sent back to the server, on every change)."""
    return figure(
        width=760,
        height=330,
        title="ride index (EN 12299 Wb r.m.s.) against speed",
        x_axis_label="speed, km/h",
        y_axis_label=f"ride index, {unit}",
        tools=TOOLS,
        x_range=Range1d(start=v_min_kmh, end=v_max_kmh),
        y_range=Range1d(start=0.0, end=1.0),
        name="ride_plot",
    )


def psd_figure():
    """The vertical acceleration PSD at the chosen speed, log scale."""
    return figure(
        width=760,
        height=330,
        title="vertical acceleration PSD at the chosen speed",
        x_axis_label="frequency, Hz",
        y_axis_label="PSD, (m/s^2)^2/Hz",
        y_axis_type="log",
        x_range=Range1d(start=0.0, end=30.0),
        y_range=Range1d(start=1e-8, end=1.0),
        tools=TOOLS,
        name="psd_plot",
    )


def curves(ride, psd) -> tuple[dict[str, ColumnDataSource], Div]:
    """The file's and the current design's curves on both plots, and their legend.

    The legend is one Div for both plots, drawn once: bokeh 3.9's Legend is an HTML element
    that each repaint re-positions (a stylesheet replaced, a forced layout), ~10 ms of the
    page per plot and change.
    """
    sources: dict[str, ColumnDataSource] = {}
    legend = []
    for scenario, dash, alpha, ride_width, psd_width in SCENARIOS:
        for body in BODIES:
            label = f"{'file (the paper’s reading)' if scenario == 'file' else 'current'} {body}"
            legend.append(
                f'<span style="display:inline-block;width:30px;vertical-align:middle;'
                f'border-top:2px {dash} {COLOURS[body]};opacity:{alpha}"></span> '
                f"{html.escape(label)}"
            )
            style = dict(color=COLOURS[body], line_dash=dash, line_alpha=alpha)
            name = f"ride_{scenario}_{body}"
            sources[name] = ColumnDataSource({"v_kmh": [], "index": []}, name=name)
            ride.line("v_kmh", "index", source=sources[name], line_width=ride_width, **style)
            name = f"psd_{scenario}_{body}"
            sources[name] = ColumnDataSource({"f_hz": [], "psd": []}, name=name)
            psd.line("f_hz", "psd", source=sources[name], line_width=psd_width, **style)
    for body in BODIES:  # a pinned design, for comparison: the ride plot only
        name = f"ride_pinned_{body}"
        sources[name] = ColumnDataSource({"v_kmh": [], "index": []}, name=name)
        ride.line(
            "v_kmh",
            "index",
            source=sources[name],
            color=COLOURS[body],
            line_dash="dotted",
            line_width=2.0,
        )
    legend.append(
        '<span style="display:inline-block;width:30px;vertical-align:middle;'
        'border-top:2px dotted #555"></span> pinned'
    )
    div = Div(
        text=" &nbsp; ".join(legend)
        + " &nbsp; grey: the PSD view’s speed (top), the modes (bottom)",
        width=760,
    )
    return sources, div


def speed_span(ride, v_kmh: float) -> Span:
    """The PSD view's speed, a vertical line on the ride plot."""
    span = Span(location=v_kmh, dimension="height", line_color="gray")
    ride.add_layout(span)
    return span


def mode_lines(psd) -> ColumnDataSource:
    """Vertical lines at the modes' frequencies with their labels (not part of the PSD's
    automatic y range)."""
    source = ColumnDataSource({"f_hz": [], "y0": [], "y1": [], "label": []}, name="mode_lines")
    psd.segment("f_hz", "y0", "f_hz", "y1", source=source, color="gray", line_alpha=0.5)
    psd.add_layout(
        LabelSet(
            x="f_hz",
            y=5,
            y_units="screen",
            text="label",
            source=source,
            angle=np.pi / 2,
            text_font_size="8pt",
            text_color="gray",
            x_offset=-2,
        )
    )
    return source


def modes_table() -> tuple[ColumnDataSource, DataTable]:
    """The coupled model's modes (fixed column widths: no column measuring on every change)."""
    source = ColumnDataSource(
        {"mode": [], "name": [], "f_undamped_hz": [], "f_damped_hz": [], "zeta": []},
        name="modes",
    )
    num = NumberFormatter(format="0.000")
    table = DataTable(
        source=source,
        columns=[
            TableColumn(field="mode", title="mode", width=45),
            TableColumn(field="name", title="name", width=270),
            TableColumn(field="f_undamped_hz", title="f undamped, Hz", formatter=num, width=150),
            TableColumn(field="f_damped_hz", title="f damped, Hz", formatter=num, width=150),
            TableColumn(
                field="zeta", title="zeta", formatter=NumberFormatter(format="0.0000"), width=125
            ),
        ],
        width=760,
        height=300,
        index_position=None,
        autosize_mode="none",
        name="modes_table",
    )
    return source, table


def comfort_table() -> tuple[ColumnDataSource, DataTable]:
    """Comfort at the PSD view's speed: a table, not a Div (new text in a Div re-lays out the
    whole page, ~40 ms in Chromium)."""
    source = ColumnDataSource(
        {"design": [], "v_kmh": [], "a_wb": [], "en12299": [], "iso2631": []}, name="comfort"
    )
    table = DataTable(
        source=source,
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
    return source, table


def compare_table() -> tuple[ColumnDataSource, DataTable]:
    """The pinned design against the current one: the parameters that differ and the ride
    index at the PSD view's speed."""
    source = ColumnDataSource(
        {"what": [], "pinned": [], "current": [], "change": []}, name="compare"
    )
    num = NumberFormatter(format="0.0000a")
    table = DataTable(
        source=source,
        columns=[
            TableColumn(field="what", title="pinned against current", width=330),
            TableColumn(field="pinned", title="pinned", formatter=num, width=140),
            TableColumn(field="current", title="current", formatter=num, width=140),
            TableColumn(
                field="change",
                title="change, %",
                formatter=NumberFormatter(format="+0.00"),
                width=130,
            ),
        ],
        width=760,
        height=150,
        index_position=None,
        autosize_mode="none",
        name="compare_table",
    )
    return source, table


#: Under the comfort table: what its words rate.
COMFORT_NOTE = (
    "The comfort words rate the car on the chosen track spectrum. The default, fra6, is the "
    "paper's track: FRA class 6, whose spectrum describes track for up to 110 mph (177 km/h); "
    "at 300 km/h it gives a high-speed car far more vibration than a high-speed line would, "
    "so “very uncomfortable” there describes that track assumption, not the car."
)


def bundle_callback(
    bundle, sources: dict, ride, ride_yaxis, psd, span, state, tables: dict, floor, mappers
) -> CustomJS:
    """The page's side of the bundle (:data:`railride.explore._bundle.BUNDLE_JS`)."""
    return CustomJS(
        args={
            "bundle": bundle,
            "sources": sources,
            "ride": ride,
            "ride_yaxis": ride_yaxis,
            "psd": psd,
            "span": span,
            "state": state,
            "tables": tables,
            "floor": floor,
            "mappers": list(mappers),
        },
        code=BUNDLE_JS,
    )


def floor_figure(length_m: float, width_m: float, cells: tuple, points: dict):
    """The floor seen from above (x along the car from its rear end, y to the right), coloured
    by the ride index at the PSD view's speed; the named points and the chosen one marked. A
    click on it picks the point (the server's ``Tap`` handler).

    Returns
    -------
    (figure, ColumnDataSource, ColumnDataSource, (LinearColorMapper, LinearColorMapper))
        The figure, the map's cells (``x``, ``y`` fixed; ``value`` from the bundle), the
        chosen point (``x``, ``y`` from the bundle) and the colour scales of the cells and of
        the colour bar (their range from the bundle).
    """
    xs, ys, dx, dy = cells
    gx, gy = np.meshgrid(xs, ys)
    cells_source = ColumnDataSource(
        {"x": gx.ravel(), "y": gy.ravel(), "value": np.zeros(gx.size)}, name="floor_map"
    )
    mapper = LinearColorMapper(palette=Viridis256, low=0.0, high=1.0, name="floor_mapper")
    pad = 0.04 * length_m
    fig = figure(
        width=760,
        height=200,
        title="ride index over the floor (flexible body, the PSD view's speed): click to pick",
        x_axis_label="x from the rear end, m",
        y_axis_label="y, m",
        x_range=Range1d(start=-pad, end=length_m + pad),
        y_range=Range1d(start=-0.5 * width_m - 0.3, end=0.5 * width_m + 0.6),  # room for labels
        tools="tap,hover",
        tooltips=[("x, m", "@x{0.00}"), ("y, m", "@y{0.00}"), ("index", "@value{0.0000}")],
        name="floor",
    )
    fig.rect(
        "x",
        "y",
        dx,
        dy,
        source=cells_source,
        line_color=None,
        fill_color=transform("value", mapper),
    )
    # the colour bar has a mapper of its own, set to the same range: bokeh's colour bar
    # re-draws its image and re-lays out the whole plot whenever its mapper colours data,
    # i.e. on every new map, though only a new range changes it (~5 ms of the page per change)
    bar = LinearColorMapper(palette=Viridis256, low=0.0, high=1.0, name="floor_bar_mapper")
    fig.add_layout(ColorBar(color_mapper=bar, width=10), "right")
    named = ColumnDataSource(
        {
            "x": [p.x_m for p in points.values()],
            "y": [p.y_m for p in points.values()],
            "name": list(points),
        }
    )
    fig.scatter("x", "y", source=named, size=6, color="white", line_color="black")
    fig.add_layout(
        LabelSet(
            x="x", y="y", text="name", source=named, x_offset=4, y_offset=2, text_font_size="8pt"
        )
    )
    chosen = ColumnDataSource({"x": [], "y": []}, name="floor_point")
    fig.scatter("x", "y", source=chosen, size=12, marker="x", line_width=3, color="#d62728")
    return fig, cells_source, chosen, (mapper, bar)

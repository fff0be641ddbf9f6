"""Draw one figure from its tidy frames (railride.replication.plots) and save it as PNG and PDF.

The style is the rule's ``style`` input (workflow/matplotlibrc); both files come from the same
Figure. Params: ``marks_kmh`` (speeds marked on Figs. 12-15). Frames: ``data`` (the curves),
``modes`` (car-body modes), ``paper`` (the paper's statements or values), ``averaging``
(Fig. 5). Outputs ``{name}_png`` and ``{name}_pdf``.
"""

import logging
import time

import matplotlib
import numpy as np
from _common import mark_reading, save_figure
from matplotlib.backends.backend_agg import FigureCanvasAgg

from railride.replication import plots as P
from railride.replication import plots_speed as PS

FIG08_NOTE = (
    "The torsion hump at D and F peaks below T1: each wheelset's input alone would peak at the "
    "mode, but the four wheelsets' inputs, delayed by the wheel and bogie spacing, add with a "
    "phase that moves the maximum down (the averaging of Sec. 4.1), and the track spectrum "
    "falls with frequency."
)


def _figure(name, frames, marks):
    data, modes, paper = frames["data"], frames.get("modes"), frames.get("paper")
    if name in ("fig03", "fig04"):
        return P.psd_comparison(data, modes, paper)
    if name == "fig05":
        return P.psd_speeds(data, frames["averaging"], modes)
    if name == "fig06":
        return P.layout(data)
    if name == "fig07":
        return P.psd_points(data, modes)
    if name == "fig08":
        return P.psd_points(data, modes, [FIG08_NOTE])
    if name == "fig09":
        return P.coherence(data)
    if name == "fig10":
        return P.roll_coherence(data, modes)
    if name == "fig11":
        return P.psd_coherence(data, modes)
    if name in ("fig12", "fig13"):
        return PS.ride_vs_speed(data, marks, paper)
    if name == "fig14":
        return PS.ride_variants(data, marks)
    if name == "fig15":
        return PS.ride_coherence(data, marks)
    if name == "fig16":
        from railride.plots import time_domain_check

        return time_domain_check(data, frames["psd"])
    raise ValueError(f"figure = {name!r}: no plot function")


def share_mathtext_parses() -> None:
    """Parse each mathtext string (log-axis tick labels, units) once per process and output
    type, not once per figure and file.

    matplotlib caches a parse per parser object, and every renderer has its own parser, so each
    figure parsed its tick labels again for the layout, the PNG and the PDF (pyparsing: ~1 s of
    CPU over the figures of one job). A parse is a pure function of its arguments (string, dpi,
    font properties, antialiasing, hinting flags) and the renderers only read the result, so
    sharing it changes no pixel. Without the private method (another matplotlib) nothing changes.
    """
    from matplotlib.mathtext import MathTextParser

    parse = getattr(MathTextParser._parse_cached, "__wrapped__", None)
    if parse is None or getattr(MathTextParser, "_railride_shared", False):
        return
    memo: dict = {}

    def parse_shared(self, s, dpi, prop, antialiased, load_glyph_flags):
        key = (self._output_type, s, dpi, prop, antialiased, load_glyph_flags)
        if key not in memo:
            memo[key] = parse(self, s, dpi, prop, antialiased, load_glyph_flags)
        return memo[key]

    MathTextParser._parse_cached = parse_shared
    MathTextParser._railride_shared = True


def share_text_metrics() -> None:
    """Measure each text (string, font, renderer kind, dpi) once per process, not once per
    figure: matplotlib caches the measures per renderer, and every figure has its own (~600
    measures per job, most of them tick labels and axis labels that recur from figure to
    figure). The measure is a pure function of the key (the hinting settings are in it too)."""
    import matplotlib.text as mtext

    measure = getattr(mtext, "_get_text_metrics_with_cache", None)
    if measure is None or getattr(mtext, "_railride_shared", False):
        return
    memo: dict = {}
    rc = matplotlib.rcParams

    def measure_shared(renderer, text, fontprop, ismath, dpi):
        key = (type(renderer), getattr(renderer, "dpi", None), text, fontprop.copy(), ismath)
        key += (dpi, rc["text.hinting"], rc["text.hinting_factor"], rc["text.antialiased"])
        if key not in memo:
            memo[key] = measure(renderer, text, fontprop, ismath, dpi)
        return memo[key]

    mtext._get_text_metrics_with_cache = measure_shared
    mtext._railride_shared = True


def share_text_layouts() -> None:
    """Lay out each text (string, font, alignment, rotation, renderer kind, dpi) once per
    process, not once per measure and draw.

    ``Text._get_layout`` returns the text's box and line offsets relative to its anchor (no
    position in it), and matplotlib calls it afresh every time a text is measured or drawn:
    each tick label of a figure ~6 times (the layout's two passes, the spines' and the shared
    axes' extents, the PNG and the PDF draws), and the same labels recur from figure to figure.
    The key holds everything the layout reads (the text, its font, line spacing, alignments,
    rotation and its mode, math parsing, the renderer's kind and dpi, the figure's dpi, the
    hinting settings); wrapped texts (whose lines depend on their position) are laid out as
    before. Callers only read the result, so sharing it changes no pixel.
    """
    import matplotlib.text as mtext

    layout = getattr(mtext.Text, "_get_layout", None)
    if (
        layout is None
        or not hasattr(mtext.Text, "_get_multialignment")  # what the key reads (3.11)
        or getattr(mtext.Text, "_railride_layouts_shared", False)
    ):
        return
    memo: dict = {}
    rc = matplotlib.rcParams

    def layout_shared(self, renderer):
        if self.get_wrap():
            return layout(self, renderer)
        key = (
            type(renderer),
            type(getattr(renderer, "_renderer", None)),  # a mixed-mode renderer's vector one
            getattr(renderer, "dpi", None),
            self.figure.dpi,  # a subfigure's is its root figure's
            self.get_text(),
            tuple(self._fontproperties.__dict__.values()),
            self.get_usetex(),
            self.get_parse_math(),
            self._linespacing,
            self._get_multialignment(),
            self.get_rotation(),
            self.get_rotation_mode(),
            self._horizontalalignment,
            self._verticalalignment,
            rc["text.hinting"],
            rc["text.hinting_factor"],
        )
        if key not in memo:
            memo[key] = layout(self, renderer)
        return memo[key]

    mtext.Text._get_layout = layout_shared
    mtext.Text._railride_layouts_shared = True


def share_glyph_layouts() -> None:
    """Shape each string (FreeType/raqm layout of its glyphs) once per process for the Agg
    renderer, per font, size and dpi, not once per draw.

    ``RendererAgg.draw_text`` prepares the font (its size at the renderer's dpi) and asks it
    for the glyphs' positions relative to the text's origin (``FT2Font._layout``, ~0.5 ms a
    string); the same strings (tick labels, axis labels, legend entries) recur from figure to
    figure. The prepared font is handed out wrapped, with its ``_layout`` results kept by
    (font, size, dpi, string, flags and options); everything else is the font's own. The
    glyphs are rendered at the text's position afterwards as before, so no pixel changes.
    """
    from matplotlib.backends.backend_agg import RendererAgg

    prepare = getattr(RendererAgg, "_prepare_font", None)
    if prepare is None or getattr(RendererAgg, "_railride_shared", False):
        return
    memo: dict = {}

    class SharedLayout:
        __slots__ = ("_font", "_key")

        def __init__(self, font, key):
            self._font, self._key = font, key

        def _layout(self, text, *args, **kwargs):
            try:
                key = (self._key, text, args, tuple(kwargs.items()))
                hit = memo.get(key)
            except TypeError:  # an option that cannot be a key (a list of language ranges)
                return self._font._layout(text, *args, **kwargs)
            if hit is None:
                hit = memo[key] = self._font._layout(text, *args, **kwargs)
            return hit

        def __getattr__(self, name):
            return getattr(self._font, name)

    def prepare_shared(self, font_prop):
        font = prepare(self, font_prop)
        return SharedLayout(font, (font, font_prop.get_size_in_points(), self.dpi))

    RendererAgg._prepare_font = prepare_shared
    RendererAgg._railride_shared = True


def share_tick_updates(fig) -> None:
    """Compute each axis's ticks (locations, labels, the ticks in view) once while what they
    depend on is unchanged, not at every measure and draw.

    ``Axis._update_ticks`` runs the locators and formatters and sets every tick's position and
    label; matplotlib calls it for each measure of the axis, of its spines and of the axes that
    share it (in the layout ~4 times per axis and pass) and again in each save: ~100 calls per
    figure. Here an axis keeps the ticks of its last update and returns them again while its
    view interval, the axes' position, the figure's size in inches, its scale, locators and
    formatters are the same (the ticks are laid out in inches: the PDF's 72 dpi gets the PNG's
    ticks, as matplotlib would compute them). For a figure that is only laid out and saved
    after it is built (nothing else sets a tick's position or label); the pixels are the same.
    """
    for ax in fig.axes:
        for axis in getattr(ax, "_axis_map", {}).values():
            update = getattr(axis, "_update_ticks", None)
            if update is None or "_update_ticks" in vars(axis):
                continue
            last: list = [None, None]  # key, ticks in view

            def update_shared(axis=axis, ax=ax, update=update, last=last):
                key = (
                    tuple(axis.get_view_interval()),
                    ax._position.bounds,
                    fig.bbox_inches.bounds,
                    axis._scale,
                    axis.get_major_locator(),
                    axis.get_minor_locator(),
                    axis.get_major_formatter(),
                    axis.get_minor_formatter(),
                )
                if last[0] != key:
                    last[1] = update()
                    last[0] = key
                return last[1]

            axis._update_ticks = update_shared


def freeze_layout(fig) -> None:
    """Run the figure's layout engine once and remove it (the axes keep their positions).

    Text measures and layouts, mathtext parses (process-wide) and the axes' ticks (for this
    figure, which is then only saved) are shared from here on: see the ``share_*`` functions.
    """
    share_mathtext_parses()
    share_text_metrics()
    share_text_layouts()
    share_glyph_layouts()
    share_tick_updates(fig)
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)
        fig.set_layout_engine(None)


def freeze_layout_at_png_dpi(fig) -> None:
    """:func:`freeze_layout` on the Agg canvas at the PNG's dpi (rcParams ``savefig.dpi``), so
    that the PNG save reuses that renderer's text measures and mathtext (the axes move by a
    fraction of a pixel at most against a layout at the figure's dpi)."""
    FigureCanvasAgg(fig)
    fig.set_dpi(matplotlib.rcParams["savefig.dpi"])
    freeze_layout(fig)


def draw(sm, name, frames):
    """Plot the frames of figure ``name`` and save ``{name}_png`` and ``{name}_pdf``.

    The layout (constrained) is computed once, before saving, and then frozen: both files get
    the same layout, and neither save lays the figure out again (savefig runs an extra
    complete draw for a figure with a layout engine; freezing saved ~25 % of the drawing).
    The layout is made on the Agg canvas at the PNG's dpi (:func:`freeze_layout_at_png_dpi`:
    a third of the text layouts fewer).
    """
    marks = sm.params.get("marks_kmh", None)
    png, pdf = getattr(sm.output, f"{name}_png"), getattr(sm.output, f"{name}_pdf")
    cpu = [time.process_time()]
    with matplotlib.rc_context(fname=sm.input.style):
        fig = _figure(name, frames, marks)
        cpu.append(time.process_time())
        freeze_layout_at_png_dpi(fig)
        mark_reading(fig, sm)
        cpu.append(time.process_time())
        save_figure(fig, [png])
        cpu.append(time.process_time())
        save_figure(fig, [pdf])
        cpu.append(time.process_time())
    d = np.diff(cpu)
    logging.getLogger("railride.workflow").info(
        "%s: wrote %s, %s (CPU s: figure %.2f, layout %.2f, PNG %.2f, PDF %.2f)",
        name,
        png,
        pdf,
        *d,
    )

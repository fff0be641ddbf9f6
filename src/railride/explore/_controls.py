"""The explorer's input controls (a slider with a text box) and its axis ranges."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import InlineStyleSheet
from bokeh.models.widgets import Div, Slider, TextInput

from ..parameters import Vehicle
from .engine import design_controls

#: CSS of every slider: noUiSlider gives each slider's handle and bar ``will-change:
#: transform`` (and the handle ``backface-visibility: hidden``), i.e. a compositor layer each:
#: 29 of the page's 46 layers, and Chromium re-layerized them all in every frame (~4 ms a
#: frame, ~3 frames a change). Without them a moved handle repaints its slider only.
SLIDER_CSS = (
    ".noUi-connect, .noUi-origin { will-change: auto; } "
    ".noUi-handle { -webkit-backface-visibility: visible; backface-visibility: visible; }"
)


def slider_sheet() -> InlineStyleSheet:
    """The style sheet of :data:`SLIDER_CSS` (one model: pass it to every slider of a page)."""
    return InlineStyleSheet(css=SLIDER_CSS)


#: Style of a refused value's message.
ERROR_STYLE: dict[str, str | None] = {"color": "#b00020"}


def nice_range(lo: float, hi: float, shown: tuple | None) -> tuple[float, float]:
    """A linear axis range for data in ``[lo, hi]``: ``shown`` while the data fill more than
    half of it (the axis does not move on every small design change), else ends rounded
    outwards to a tenth of a 1-2-5 step."""
    if (
        shown is not None
        and shown[0] <= lo <= hi <= shown[1]
        and hi - lo > 0.5 * (shown[1] - shown[0])
    ):
        return float(shown[0]), float(shown[1])
    span = max(hi - lo, 1e-12 * max(abs(hi), 1.0))
    raw = span / 5.0
    mag = 10.0 ** np.floor(np.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 5.0, 10.0) if m * mag >= raw) / 2.0
    start = np.floor((lo - 0.05 * span) / step) * step
    end = np.ceil((hi + 0.05 * span) / step) * step
    return float(max(start, 0.0) if lo >= 0 else start), float(end)


def log_range(top: float, shown: tuple | None) -> tuple[float, float]:
    """The PSD axis: from six decades below the peak to 3x above it, the end on a
    half-decade; kept while the peak stays between 1/10 and 1/1.5 of the shown end."""
    if shown is not None and shown[1] / 10.0 <= top <= shown[1] / 1.5:
        return shown
    end = 10.0 ** (np.ceil(2.0 * np.log10(3.0 * top)) / 2.0)
    return float(end * 10.0**-6.5), float(end)


def options(names) -> list[str | tuple[Any, str]]:
    """A Select's options from names."""
    return list(names)


def fmt(value: float) -> str:
    """A value as the controls show it (6 significant digits)."""
    return f"{value:.6g}"


def error_div(name: str, width: int = 370) -> Div:
    """An empty message box for refused values."""
    return Div(text="", name=name, width=width, styles=ERROR_STYLE)


class Control:
    """A slider and a text box for one value; ``apply(raw)`` is the app's check-and-commit."""

    def __init__(
        self, key, title, unit, file_value, start, end, step, apply, live=False, sheet=None
    ):
        self.key = key
        self.file_value = float(file_value)
        self.apply = apply
        self._title = f"{title}, {unit}"
        self._shown_value, self._shown_text = self.file_value, fmt(file_value)
        self.slider = Slider(
            title=f"{self._title} (file {fmt(file_value)})",
            start=start,
            end=end,
            step=step,
            value=float(file_value),
            name=f"slider_{key}",
            width=255,
            show_value=False,
            stylesheets=[slider_sheet() if sheet is None else sheet],
        )
        self.text = TextInput(value=fmt(file_value), name=f"text_{key}", width=100)
        # the message of a refused value goes under the control: added when there is one
        self.error = error_div(f"error_{key}")
        self.layout = column(row(self.slider, self.text))
        self.slider.on_change("value" if live else "value_throttled", self._on_slider)
        self.text.on_change("value", self._on_text)

    def show(self, value: float) -> None:
        """Display ``value`` without triggering a recomputation.

        The document is usually held while a callback runs, so the widgets' change callbacks
        fire later: they recognise the displayed value and do nothing.
        """
        value = float(value)
        self._shown_value, self._shown_text = value, fmt(value)
        self.slider.start = min(self.slider.start, value)
        self.slider.end = max(self.slider.end, value)
        self.slider.value = value
        self.text.value = self._shown_text

    def set_reference(self, value: float, label: str = "file") -> None:
        """The reference value named in the title (e.g. the chosen floor point's position)."""
        self.file_value = float(value)
        title = f"{self._title} ({label} {fmt(value)})"
        if self.slider.title != title:
            self.slider.title = title

    def show_error(self, message: str) -> None:
        """Show a refused value's message under the control ("" removes it)."""
        shown = self.error in self.layout.children
        if message and not shown:
            self.layout.children.append(self.error)
        elif not message and shown:
            self.layout.children.remove(self.error)
        self.error.text = message

    def _on_slider(self, attr, old, new) -> None:
        if new is None or float(new) == self._shown_value:
            return
        self.apply(self.key, float(new), self)

    def _on_text(self, attr, old, new) -> None:
        if new.strip() == self._shown_text:
            return
        self.apply(self.key, new.strip(), self)


def make_controls(
    vehicle: Vehicle, apply: Callable, sheet: InlineStyleSheet | None = None
) -> dict[str, Control]:
    """A control per slider of :func:`railride.explore.engine.design_controls` (suspension,
    each flexible mode of the analytic model or of a tabulated set, each equipment body's
    mounts); keys as in :func:`railride.parameters.with_overrides`.

    Parameters
    ----------
    vehicle : Vehicle
        The file's design (the sliders' ranges follow its values).
    apply : callable
        ``apply(key, value, control)``, called on a change.
    sheet : InlineStyleSheet, optional
        The sliders' style sheet (:func:`slider_sheet`, one shared by all by default).

    Returns
    -------
    dict of str to Control
        In the order of ``design_controls``.
    """
    sheet = slider_sheet() if sheet is None else sheet
    return {
        key: Control(key, title, unit, value, start, end, step, apply, sheet=sheet)
        for key, title, unit, value, start, end, step in design_controls(vehicle)
    }

"""Plotting: each function takes the tidy DataFrame(s) of :mod:`railride.replication.figures` and returns a
matplotlib :class:`~matplotlib.figure.Figure`.

Nothing here calls the solver or touches files: style comes from the active rcParams (the
workflow wraps every call in ``matplotlib.rc_context(fname="workflow/matplotlibrc")``), and
saving is the caller's job, so the PNG and the PDF come from the same Figure.

Conventions: flexible car body solid lines, rigid dashed; one colour per floor point (or per
speed / coherence model) from the rcParams colour cycle; the vehicle's car-body modes
(:func:`railride.replication.figures.car_body_modes`) as thin purple lines named on a top axis; the
paper's statements and quoted values (from the claims table) as text and black markers,
always labelled "paper". pyplot is not used (Figures are built directly), so importing this
module costs only :mod:`matplotlib.figure`.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.lines import Line2D

from ..plots import (
    COHERENCE_LABELS,
    LABEL_F,
    LABEL_PSD_R,
    LABEL_PSD_V,
    MODEL_LABELS,
    PSD_R,
    PSD_V,
    _colours,
    _figure,
    _log_limits,
    _log_scale,
)

__all__ = [
    "coherence",
    "layout",
    "psd_coherence",
    "psd_comparison",
    "psd_points",
    "psd_speeds",
    "roll_coherence",
]


#: Car-body modes to mark: a :func:`railride.replication.figures.car_body_modes` frame, mappings with
#: ``f_hz`` and ``name``, or None.
Modes = pd.DataFrame | Sequence[Mapping] | None


#: Colour of the car-body mode lines and their names (Okabe-Ito reddish purple).
MODE_COLOUR = "#CC79A7"


#: Readings scan: pass and fail (Okabe-Ito blue and orange).
PASS_COLOUR, FAIL_COLOUR = "#0072B2", "#E69F00"


#: Colour of the paper's marks.
PAPER_COLOUR = "0.1"


MODEL_STYLES = {"flexible": "-", "rigid": "--", "rigid_no_roll": ":", "bending_only": "-."}


def _speed_text(frame: pd.DataFrame) -> str:
    speeds = sorted(set(frame["v_kmh"]))
    return ", ".join(f"{v:g}" for v in speeds) + " km/h"


def _coherence_text(frame: pd.DataFrame) -> str:
    names = [COHERENCE_LABELS.get(c, c).lower() for c in dict.fromkeys(frame["coherence"])]
    return ", ".join(names) + " rails"


def _points_text(frame: pd.DataFrame) -> str:
    return ", ".join(dict.fromkeys(frame["point"]))


# ---------------------------------------------------------------------------- marks
def _mode_marks(modes) -> list[tuple[float, str, str]]:
    """(f_hz, short name, long name) of the modes to mark, by frequency.

    ``modes``: a :func:`railride.replication.figures.car_body_modes` frame, or a sequence of mappings with
    ``f_hz`` and ``name`` (or ``label``); None for none. The short name is B1, T1, ... (kind and
    order) where they are known, else the name itself.
    """
    if modes is None:
        return []
    records = modes.to_dict("records") if isinstance(modes, pd.DataFrame) else list(modes)
    marks = []
    for r in records:
        if not isinstance(r, Mapping) or "f_hz" not in r:
            raise ValueError(f"modes: expected mappings with 'f_hz' and 'name', got {r!r}")
        name = str(r.get("name", r.get("label", "")))
        short = f"{str(r['kind'])[0].upper()}{int(r['order'])}" if "kind" in r else name
        marks.append((float(r["f_hz"]), short, name))
    return sorted(marks)


def _mode_key(modes) -> list[str]:
    """Lines explaining the mode marks: short name, name, coupled and free-free frequency."""
    marks = _mode_marks(modes)
    if not marks:
        return []
    free = {}
    if isinstance(modes, pd.DataFrame) and "f_free_hz" in modes:
        free = {float(f): float(g) for f, g in zip(modes["f_hz"], modes["f_free_hz"])}
    parts = []
    for f, short, name in marks:
        text = f"{short} = {name} {f:.2f} Hz" if short != name else f"{name} {f:.2f} Hz"
        if f in free:
            text += f" (free-free {free[f]:g})"
        parts.append(text)
    return ["Purple lines: the car-body modes in the coupled model: " + "; ".join(parts) + "."]


def _mode_lines(ax, modes, names: bool = True) -> None:
    """The car-body modes as thin vertical lines; with ``names``, named on a top axis."""
    lo, hi = ax.get_xlim()
    marks = [m for m in _mode_marks(modes) if lo <= m[0] <= hi]
    for f, _, _ in marks:
        ax.axvline(f, color=MODE_COLOUR, linewidth=0.9, zorder=1.6)
    if names:  # names over the top edge (texts: a secondary axis doubled the layout time)
        top = ax.get_xaxis_transform()
        for f, short, _ in marks:
            ax.text(
                f,
                1.01,
                short,
                transform=top,
                ha="center",
                va="bottom",
                fontsize=8,
                color=MODE_COLOUR,
            )


def _mode_handle() -> Line2D:
    return Line2D([], [], color=MODE_COLOUR, linewidth=0.9, label="car-body modes (coupled)")


def _statement_lines(statements: pd.DataFrame | None) -> list[str]:
    """The paper's statements about the figure (claims table rows), one line each."""
    if statements is None or not len(statements):
        return []
    sections = ", ".join(dict.fromkeys(str(s) for s in statements["section"]))
    return [f"The paper (Sec. {sections}) states:"] + [
        f"\u2013 {s}" for s in statements["statement"]
    ]


def _notes(fig: Figure, lines: Sequence[str], width: int = 110) -> None:
    """Notes under the figure (wrapped); the constrained layout keeps the space free."""
    wrapped = [w for line in lines for w in textwrap.wrap(line, width, subsequent_indent="  ")]
    if not wrapped:
        return
    size = 8.0
    height_in = (len(wrapped) * 1.3 * size + 6.0) / 72.0
    frac = min(0.45, height_in / fig.get_figheight())
    engine = fig.get_layout_engine()
    assert isinstance(engine, ConstrainedLayoutEngine)  # _figure's layout
    engine.set(rect=(0.0, frac, 1.0, 1.0 - frac))
    fig.text(
        0.012,
        3.0 / 72.0 / fig.get_figheight(),
        "\n".join(wrapped),
        fontsize=size,
        ha="left",
        va="bottom",
        linespacing=1.3,
    )


# ---------------------------------------------------------------------------- PSD panels
def _inset_band(marks: Sequence[tuple[float, ...] | tuple]) -> tuple[float, float] | None:
    """The band of the linear-scale zoom: from between the first two modes to past the last."""
    if len(marks) < 2:
        return None
    f = [m[0] for m in marks]
    return (0.5 * (f[0] + f[1]), 1.1 * f[-1])


def _curves(ax, groups, y_col: str, log: bool, band=None) -> None:
    for g, style, colour, label in groups:
        x = g["f_hz"].to_numpy()
        y = g[y_col].to_numpy()
        if band is not None:
            keep = (x >= band[0]) & (x <= band[1])
            x, y = x[keep], y[keep]
        if log:
            y = np.where(y > 0, y, np.nan)
        ax.plot(x, y, style, color=colour, label=label)


def _linear_and_log(
    frame: pd.DataFrame,
    groups: list,
    y_col: str,
    y_labels: tuple[str, str],
    decades: float,
    modes=None,
    inset: bool = True,
    figsize=(7.4, 3.9),
) -> tuple[Figure, np.ndarray, Axes | None]:
    """Two panels of ``y_col`` against frequency: linear (left) and logarithmic (right).

    ``groups``: (frame rows, line style, colour, label) per curve. The car-body modes are
    drawn on both panels; with ``inset``, the linear panel gets a zoom on the band of the
    higher modes (torsion, 2nd bending), which the first modes' peaks dwarf.
    Returns the figure, its main axes and the zoom's axes (None without one).
    """
    fig, axes = _figure(1, 2, figsize=figsize)
    f_lo, f_hi = frame["f_hz"].min(), frame["f_hz"].max()
    for j, log in enumerate((False, True)):
        ax = axes[0, j]
        _curves(ax, groups, y_col, log)
        ax.set_xlabel(LABEL_F)
        ax.set_ylabel(y_labels[j])
        ax.set_xlim(f_lo, f_hi)
        if log:
            _log_scale(ax, "y")
            _log_limits(ax, frame[y_col].to_numpy(), decades)
        else:
            ax.set_ylim(bottom=0)
        _mode_lines(ax, modes)
    band = _inset_band(_mode_marks(modes)) if inset else None
    zoom: Axes | None = None
    if band is not None:
        ax = axes[0, 0]
        zoom = ax.inset_axes([0.53, 0.36, 0.45, 0.52])
        _curves(zoom, groups, y_col, False, band)
        zoom.set_xlim(*band)
        zoom.set_ylim(0, 1.15 * zoom.get_ylim()[1])
        zoom.tick_params(labelsize=7, length=2, pad=1)
        zoom.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
        zoom.yaxis.get_offset_text().set_fontsize(7)
        zoom.yaxis.set_major_locator(mpl.ticker.MaxNLocator(3))
        zoom.set_xlabel(f"zoom, {band[0]:.1f}-{band[1]:.1f} Hz", fontsize=7, labelpad=1)
        _mode_lines(zoom, modes, names=False)
    return fig, axes, zoom


def _finish(fig, handles, title, notes=(), modes=None, ncols=4) -> None:
    """One legend above the panels (curves, then the mode lines), the title, notes under it."""
    handles = list(handles)
    if _mode_marks(modes):
        handles.append(_mode_handle())
    # the title is the legend's: an "outside" figure legend and a suptitle would overlap
    fig.legend(
        handles=handles,
        loc="outside upper center",
        ncols=min(ncols, len(handles)),
        title=title,
        title_fontsize=9,
        frameon=False,
        borderaxespad=0.1,
    )
    _notes(fig, [*notes, *_mode_key(modes)])


def _peaks_near_modes(flex: pd.DataFrame, rigid: pd.DataFrame | None, marks, ratio=2.0):
    """(f, psd) of the flexible PSD's local maximum within 5 % of each mode, where it exceeds
    the rigid body's PSD ``ratio``-fold (a visible resonance peak)."""
    f = flex["f_hz"].to_numpy()
    y = flex[PSD_V].to_numpy()
    peaks = []
    for f_mode, *_ in marks:
        idx = np.flatnonzero((f >= 0.95 * f_mode) & (f <= 1.05 * f_mode))
        if idx.size < 3:
            continue
        k = idx[np.argmax(y[idx])]
        if k in (idx[0], idx[-1]):  # a slope, not a peak
            continue
        if rigid is not None:
            y_rigid = np.interp(f[k], rigid["f_hz"], rigid[PSD_V])
            if y[k] < ratio * y_rigid:
                continue
        peaks.append((float(f[k]), float(y[k])))
    return peaks


def _zoom_peak_label(zoom, f: float, y: float, colour) -> None:
    """A peak's label in the zoom's upper corner away from the peak, with an arrow to it:
    written beside the peak it sat on the curve, which fills the zoom's height there."""
    lo, hi = zoom.get_xlim()
    right = f < 0.5 * (lo + hi)  # the corner on the far side of the peak
    zoom.set_ylim(top=1.45 * zoom.get_ylim()[1])  # headroom: the label above the curve
    zoom.annotate(
        f"computed peak\n{f:.2f} Hz",
        (f, y),
        xytext=(0.97 if right else 0.03, 0.96),
        textcoords="axes fraction",
        ha="right" if right else "left",
        va="top",
        fontsize=7,
        color=colour,
        arrowprops={"arrowstyle": "-", "color": colour, "linewidth": 0.6, "shrinkB": 3},
    )


# ---------------------------------------------------------------------------- Figs. 3, 4
def psd_comparison(
    frame: pd.DataFrame,
    modes: Modes = None,
    statements: pd.DataFrame | None = None,
    title: str | None = None,
) -> Figure:
    """Figs. 3, 4: PSD at one point, flexible (solid) vs rigid (dashed); linear and log panels.

    The computed resonance peaks near the car-body modes are marked with their frequency; the
    paper's statements (``statements``, :func:`railride.replication.figures.paper_statements`) are quoted
    under the figure, apart from the computed marks.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.psd_flexible_vs_rigid` (PSD in (m/s^2)^2/Hz).
    modes : DataFrame or sequence of mapping, optional
        Car-body modes to mark (:func:`railride.replication.figures.car_body_modes`: ``f_hz`` in Hz and
        ``name``, or mappings with those keys); None: no marks.
    statements : DataFrame, optional
        The paper's statements to quote (:func:`railride.replication.figures.paper_statements`).
    title : str, optional
        Figure title.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    bodies = list(dict.fromkeys(frame["body"]))
    colour = _colours(len(bodies))
    groups = [
        (
            frame[frame["body"] == b],
            MODEL_STYLES.get(b, "-"),
            colour[k],
            MODEL_LABELS.get(b, b),
        )
        for k, b in enumerate(bodies)
    ]
    fig, axes, zoom = _linear_and_log(
        frame, groups, PSD_V, (LABEL_PSD_V, r"PSD ((m/s$^2$)$^2$/Hz), log scale"), 5.0, modes
    )
    flex = frame[frame["body"] == "flexible"]
    rigid = frame[frame["body"] == "rigid"] if "rigid" in bodies else None
    main = axes[0, 0]
    top = flex[PSD_V].max()
    for f, y in _peaks_near_modes(flex, rigid, _mode_marks(modes)):
        # on the full linear scale where it can be seen, else in the zoom
        ax = main
        if y < 0.05 * top and zoom is not None and zoom.get_xlim()[0] <= f <= zoom.get_xlim()[1]:
            ax = zoom
        ax.plot([f], [y], "o", color=colour[0], markersize=4, zorder=3)
        if ax is zoom:
            _zoom_peak_label(zoom, f, y, colour[0])
            continue
        high = y > 0.6 * ax.get_ylim()[1]  # a label under a tall peak, over a low one
        ax.annotate(
            f"computed peak\n{f:.2f} Hz",
            (f, y),
            xytext=(-6, (-1 if high else 2)),
            textcoords="offset points",
            ha="right",
            va="top" if high else "bottom",
            fontsize=8,
            color=colour[0],
        )
    _finish(
        fig,
        axes[0, 1].get_legend_handles_labels()[0],
        title or f"Point {_points_text(frame)}, {_speed_text(frame)}, {_coherence_text(frame)}",
        _statement_lines(statements),
        modes,
    )
    return fig


# ---------------------------------------------------------------------------- Fig. 5
def psd_speeds(frame: pd.DataFrame, averaging: pd.DataFrame, modes: Modes = None) -> Figure:
    """Fig. 5: one panel per speed (log scale); bogie-base (dotted) and wheel-base (dashed)
    averaging frequencies in grey, car-body modes in purple on top of them; one legend.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.psd_speeds` (PSD in (m/s^2)^2/Hz).
    averaging : DataFrame
        :func:`railride.replication.figures.averaging_table` at the same speeds (frequencies in Hz).
    modes : DataFrame or sequence of mapping, optional
        Car-body modes to mark (:func:`railride.replication.figures.car_body_modes`: ``f_hz`` in Hz and
        ``name``, or mappings with those keys); None: no marks.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    speeds = sorted(set(frame["v_kmh"]))
    fig, axes = _figure(len(speeds), 1, figsize=(6.4, 2.2 + 1.75 * len(speeds)), sharex=True)
    colour = _colours(1)[0]
    f_lo, f_hi = frame["f_hz"].min(), frame["f_hz"].max()
    avg_styles: dict[str, tuple[Any, str]] = {
        "bogie": (":", "bogie-base averaging $f_b$ (Eq. 32)"),
        "wheel": ("--", "wheel-base averaging $f_w$ (Eq. 33)"),
    }
    for k, v in enumerate(speeds):
        ax = axes[k, 0]
        g = frame[frame["v_kmh"] == v]
        ax.plot(g["f_hz"], g[PSD_V], color=colour)
        a = averaging[(averaging["v_kmh"] == v) & averaging["f_hz"].between(f_lo, f_hi)]
        for base, (style, _) in avg_styles.items():
            for f in a.loc[a["base"] == base, "f_hz"]:
                ax.axvline(f, color="0.3", linestyle=style, linewidth=1.0, zorder=1.2)
        ax.set_xlim(f_lo, f_hi)
        _mode_lines(ax, modes, names=(k == 0))
        _log_scale(ax, "y")
        _log_limits(ax, frame[PSD_V].to_numpy(), 5.0)
        ax.set_ylabel(r"PSD ((m/s$^2$)$^2$/Hz)")
        ax.set_title(f"{v:g} km/h", loc="left", fontsize=9, pad=3)
    axes[-1, 0].set_xlabel(LABEL_F)
    handles = [Line2D([], [], color=colour, label=f"PSD at point {_points_text(frame)}")]
    handles += [
        Line2D([], [], color="0.3", linestyle=style, linewidth=1.0, label=label)
        for style, label in avg_styles.values()
    ]
    body = ", ".join(MODEL_LABELS.get(b, b) for b in dict.fromkeys(frame["body"]))
    title = f"{body}, point {_points_text(frame)}, {_coherence_text(frame)}"
    _finish(fig, handles, title, (), modes, 2)
    return fig


# ---------------------------------------------------------------------------- Fig. 6
def layout(frame: pd.DataFrame) -> Figure:
    """Fig. 6: top view of the car body: outline, centre line, bogies, wheelsets, points A-F.

    The evaluation points are open rings drawn last, so the bogie centre under C and the centre
    of mass under A stay visible inside them.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.layout` (positions in m).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    fig, axes = _figure(1, 1, figsize=(7.0, 2.6))
    ax = axes[0, 0]
    el = frame.groupby("element")
    corners = el.get_group("body_corner")
    xs = list(corners["x_m"]) + [corners["x_m"].iloc[0]]
    ys = list(corners["y_m"]) + [corners["y_m"].iloc[0]]
    ax.plot(xs, ys, color="0.2", linewidth=1.4, label="car body outline")
    cl = el.get_group("centre_line")
    ax.plot(cl["x_m"], cl["y_m"], color="0.5", linestyle="-.", linewidth=0.8, label="centre line")
    colour = _colours(4)
    wheels = el.get_group("wheel")
    for name, g in wheels.assign(ws=wheels["name"].str.split("_").str[0]).groupby("ws"):
        ax.plot(
            g["x_m"],
            g["y_m"],
            color=colour[1],
            linewidth=2.0,
            solid_capstyle="butt",
            label="wheelset (axle, wheels at $\\pm b_w$)" if name == "w1" else None,
        )
    ax.plot(wheels["x_m"], wheels["y_m"], "s", color=colour[1], markersize=4)
    springs = el.get_group("secondary_spring")
    ax.plot(
        springs["x_m"],
        springs["y_m"],
        "^",
        color=colour[2],
        markersize=6,
        label="secondary suspension ($\\pm b_s$)",
    )
    bogies = el.get_group("bogie_centre")
    ax.plot(bogies["x_m"], bogies["y_m"], "P", color=colour[2], markersize=6, label="bogie centre")
    com = el.get_group("centre_of_mass")
    ax.plot(com["x_m"], com["y_m"], "x", color="0.2", markersize=5, label="centre of mass $L_c$")
    pts = el.get_group("point")
    ax.plot(
        pts["x_m"],
        pts["y_m"],
        "o",
        markerfacecolor="none",
        markeredgecolor=colour[0],
        markeredgewidth=1.6,
        markersize=12,
        zorder=4,
        label="evaluation points",
    )
    half = corners["y_m"].abs().max()
    for _, p in pts.iterrows():
        above = p["y_m"] >= 0
        ax.annotate(
            p["name"],
            (p["x_m"], p["y_m"]),
            xytext=(-9, 7 if above else -15),
            textcoords="offset points",
            fontweight="bold",
            color=colour[0],
            zorder=5,
        )
    ax.set_xlabel("Longitudinal position x from the rear end (m); running direction \u2192")
    ax.set_ylabel("Lateral y (m), right +")
    ax.set_aspect("equal")
    ax.set_ylim(-1.9 * half, 1.9 * half)
    ax.set_xlim(-0.5, corners["x_m"].max() + 0.9)
    ax.legend(
        loc="lower center", ncols=4, fontsize="x-small", bbox_to_anchor=(0.5, 1.0), frameon=False
    )
    ax.grid(False)
    return fig


# ---------------------------------------------------------------------------- Figs. 7, 8
def psd_points(frame: pd.DataFrame, modes: Modes = None, notes: Sequence[str] = ()) -> Figure:
    """Figs. 7, 8: PSD at several points; linear (left, with a zoom on the higher modes) and
    logarithmic (right) scale.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.psd_points` (PSD in (m/s^2)^2/Hz).
    modes : DataFrame or sequence of mapping, optional
        Car-body modes to mark (:func:`railride.replication.figures.car_body_modes`: ``f_hz`` in Hz and
        ``name``, or mappings with those keys); None: no marks.
    notes : sequence of str, optional
        Lines printed under the figure, before the key to the mode lines.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    points = list(dict.fromkeys(frame["point"]))
    colour = _colours(len(points))
    groups = [
        (frame[frame["point"] == p], "-", colour[k], f"Point {p}") for k, p in enumerate(points)
    ]
    fig, axes, _zoom = _linear_and_log(
        frame, groups, PSD_V, (LABEL_PSD_V, r"PSD ((m/s$^2$)$^2$/Hz), log scale"), 5.0, modes
    )
    body = ", ".join(MODEL_LABELS.get(b, b) for b in dict.fromkeys(frame["body"]))
    handles = axes[0, 1].get_legend_handles_labels()[0]
    _finish(fig, handles, f"{body}, {_speed_text(frame)}, {_coherence_text(frame)}", notes, modes)
    return fig


# ---------------------------------------------------------------------------- Fig. 9
def coherence(frame: pd.DataFrame) -> Figure:
    """Fig. 9: coherence of the rails against wavelength (left) and frequency (right).

    Solid: the signed ratio ``S_rl/S_rr`` of the cross- to the auto-spectral density (the
    input matrix's coherence, the quantity the three models are defined by); dashed: its
    square, the magnitude-squared coherence ``|S_rl|^2/(S_rr S_ll)``, where it differs (the
    partial model). The axis starts at 0 unless a ratio is negative.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.coherence_curves`.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    fig, axes = _figure(1, 2, figsize=(7.4, 3.6), sharey=True)
    models = list(dict.fromkeys(frame["coherence"]))
    colour = dict(zip(models, _colours(len(models))))
    msc = "magnitude_squared_coherence"
    lo = min(0.0, float(frame["real_coherence"].min()))
    for j, (col, label) in enumerate(
        (("wavelength_m", "Wavelength (m)"), ("f_hz", f"Frequency at {_speed_text(frame)} (Hz)"))
    ):
        ax = axes[0, j]
        for m in models:
            g = frame[frame["coherence"] == m].sort_values(col)
            ax.plot(
                g[col],
                g["real_coherence"],
                "-",
                color=colour[m],
                label=f"{COHERENCE_LABELS.get(m, m)}: $S_{{rl}}/S_{{rr}}$",
            )
            if msc in g and not np.allclose(g[msc], g["real_coherence"]):
                ax.plot(
                    g[col],
                    g[msc],
                    "--",
                    color=colour[m],
                    label=f"{COHERENCE_LABELS.get(m, m)}: $|S_{{rl}}|^2/(S_{{rr}}S_{{ll}})$",
                )
        _log_scale(ax, "x")
        ax.set_xlabel(label)
        ax.set_xlim(frame[col].min(), frame[col].max())
    axes[0, 0].set_ylim(lo - 0.03, 1.05)  # a little below the lowest value: zero stays visible
    axes[0, 0].set_ylabel("Coherence of the right and left rails (-)")
    _finish(fig, axes[0, 0].get_legend_handles_labels()[0], None, (), None, 2)
    return fig


# ---------------------------------------------------------------------------- Figs. 10, 11
def roll_coherence(frame: pd.DataFrame, modes: Modes = None) -> Figure:
    """Fig. 10: roll acceleration PSD for the three coherence models; linear and log panels.

    Completely correlated rails give no roll input: that curve is zero (the log panel leaves
    it out).

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.roll_psd_coherence` (PSD in (rad/s^2)^2/Hz).
    modes : DataFrame or sequence of mapping, optional
        Car-body modes to mark (:func:`railride.replication.figures.car_body_modes`: ``f_hz`` in Hz and
        ``name``, or mappings with those keys); None: no marks.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    models = list(dict.fromkeys(frame["coherence"]))
    colour = _colours(len(models))

    def label(m):
        # a zero curve lies on the axis (and is absent from the log panel): its legend entry
        # would be a line seen nowhere, so it says why
        peak = frame.loc[frame["coherence"] == m, PSD_R].abs().max()
        zero = peak <= 1e-12 * frame[PSD_R].abs().max()
        return COHERENCE_LABELS.get(m, m) + (": zero (no roll input)" if zero else "")

    groups = [
        (frame[frame["coherence"] == m], "-", colour[k], label(m)) for k, m in enumerate(models)
    ]
    fig, axes, _zoom = _linear_and_log(
        frame,
        groups,
        PSD_R,
        (LABEL_PSD_R, r"PSD ((rad/s$^2$)$^2$/Hz), log scale"),
        6.0,
        modes,
        inset=False,
    )
    body = ", ".join(MODEL_LABELS.get(b, b) for b in dict.fromkeys(frame["body"]))
    _finish(
        fig,
        axes[0, 0].get_legend_handles_labels()[0],
        f"Roll acceleration at point {_points_text(frame)}, {body.lower()}, {_speed_text(frame)}",
        (),
        modes,
    )
    return fig


def psd_coherence(frame: pd.DataFrame, modes: Modes = None) -> Figure:
    """Fig. 11: vertical acceleration PSD per coherence model; one row per point (D upper,
    F lower), linear (left) and logarithmic (right) scale.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.psd_coherence` (PSD in (m/s^2)^2/Hz).
    modes : DataFrame or sequence of mapping, optional
        Car-body modes to mark (:func:`railride.replication.figures.car_body_modes`: ``f_hz`` in Hz and
        ``name``, or mappings with those keys); None: no marks.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    points = list(dict.fromkeys(frame["point"]))
    models = list(dict.fromkeys(frame["coherence"]))
    colour = _colours(len(models))
    fig, axes = _figure(len(points), 2, figsize=(7.4, 1.4 + 2.5 * len(points)), sharex=True)
    f_lo, f_hi = frame["f_hz"].min(), frame["f_hz"].max()
    for i, p in enumerate(points):
        rows = frame[frame["point"] == p]
        groups = [
            (rows[rows["coherence"] == m], "-", colour[k], COHERENCE_LABELS.get(m, m))
            for k, m in enumerate(models)
        ]
        for j, log in enumerate((False, True)):
            ax = axes[i, j]
            _curves(ax, groups, PSD_V, log)
            ax.set_xlim(f_lo, f_hi)
            if log:
                _log_scale(ax, "y")
                _log_limits(ax, rows[PSD_V].to_numpy(), 5.0)
            else:
                ax.set_ylim(bottom=0)
            _mode_lines(ax, modes, names=(i == 0))
            ax.set_title(f"Point {p}" + (", log scale" if log else ""), loc="left", pad=3)
        axes[i, 0].set_ylabel(r"PSD ((m/s$^2$)$^2$/Hz)")
    for j in range(2):
        axes[-1, j].set_xlabel(LABEL_F)
    body = ", ".join(MODEL_LABELS.get(b, b) for b in dict.fromkeys(frame["body"]))
    _finish(
        fig,
        axes[0, 0].get_legend_handles_labels()[0],
        f"Vertical acceleration, {body.lower()}, {_speed_text(frame)}",
        (),
        modes,
    )
    return fig

"""Plotting the ride index against speed (Figs. 12-15) and the readings scan: each function
takes the tidy DataFrame(s) of :mod:`railride.replication.figures` (or the scan's matrix) and
returns a matplotlib :class:`~matplotlib.figure.Figure`, as :mod:`railride.replication.plots`
does for the PSD figures (Figs. 3-11), whose conventions and colours these share.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..plots import (
    COHERENCE_LABELS,
    LABEL_V,
    _colours,
    _figure,
    _ride_label,
)
from .plots import (
    FAIL_COLOUR,
    MODEL_STYLES,
    PAPER_COLOUR,
    PASS_COLOUR,
    _coherence_text,
    _finish,
    _points_text,
)

__all__ = ["readings_scan", "ride_coherence", "ride_variants", "ride_vs_speed"]


def _speed_marks(ax, marks_kmh: Sequence[float] | None) -> None:
    for v in marks_kmh or ():
        ax.axvline(float(v), color="0.6", linestyle=":", linewidth=0.9, zorder=0)
        ax.text(
            float(v),
            0.02,
            f"{float(v):g} km/h ",
            transform=ax.get_xaxis_transform(),
            fontsize=8,
            color="0.35",
            rotation=90,
            va="bottom",
            ha="right",
        )


def _paper_marks(ax, paper: pd.DataFrame | None, colours: Mapping[str, object]) -> list:
    """The paper's quoted values (black-edged diamonds) with their numbers; legend handles.

    The numbers stand in the axes' upper-left corner, joined to their diamonds by thin lines:
    beside the diamonds, in a white box, they hid the curves that pass there (Fig. 13's rigid
    D and F over ~300-345 km/h); the upper left is empty in every index-vs-speed figure, the
    index growing with speed.
    """
    if paper is None or not len(paper):
        return []
    rows = paper.sort_values("index", ascending=False)
    for k, (_, r) in enumerate(rows.iterrows()):
        ax.plot(
            [r["v_kmh"]],
            [r["index"]],
            "D",
            markersize=6,
            markerfacecolor=colours.get(r["point"], "white"),
            markeredgecolor=PAPER_COLOUR,
            markeredgewidth=1.2,
            zorder=5,
        )
        ax.annotate(
            f"paper: {r['index']:g} ({r['body']}, {r['point']}, {r['v_kmh']:g} km/h)",
            (r["v_kmh"], r["index"]),
            xytext=(0.02, 0.96 - 0.065 * k),
            textcoords="axes fraction",
            ha="left",
            va="top",
            fontsize=8,
            color=PAPER_COLOUR,
            arrowprops={
                "arrowstyle": "-",
                "color": "0.45",
                "linewidth": 0.5,
                "shrinkB": 4,
                "relpos": (1.0, 0.5),
            },
            zorder=5,
        )
    return [
        Line2D(
            [],
            [],
            marker="D",
            linestyle="none",
            markerfacecolor="white",
            markeredgecolor=PAPER_COLOUR,
            markeredgewidth=1.2,
            label="paper's value (Sec. 4.3)",
        )
    ]


def ride_vs_speed(
    frame: pd.DataFrame, marks_kmh: Sequence[float] | None = None, paper: pd.DataFrame | None = None
) -> Figure:
    """Figs. 12, 13: ride index against speed, one colour per point, flexible solid, rigid
    dashed; ``paper`` (:func:`railride.replication.figures.paper_values`) marks the paper's quoted values.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.ride_sweeps` (index in the definition's unit).
    marks_kmh : sequence of float, optional
        Speeds to mark with vertical lines, km/h.
    paper : DataFrame, optional
        The paper's quoted values to mark (:func:`railride.replication.figures.paper_values`).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    fig, axes = _figure(1, 1, figsize=(6.4, 4.2))
    ax = axes[0, 0]
    points = list(dict.fromkeys(frame["point"]))
    colour = dict(zip(points, _colours(len(points))))
    for p in points:
        for model in ("flexible", "rigid"):
            g = frame[(frame["point"] == p) & (frame["body"] == model)]
            if len(g):
                ax.plot(
                    g["v_kmh"],
                    g["index"],
                    MODEL_STYLES[model],
                    color=colour[p],
                    label=f"{model.capitalize()}, point {p}",
                )
    _speed_marks(ax, marks_kmh)
    extra = _paper_marks(ax, paper, colour)
    ax.set_xlabel(LABEL_V)
    ax.set_ylabel(_ride_label(frame))
    ax.set_xlim(frame["v_kmh"].min(), frame["v_kmh"].max())
    ax.set_ylim(bottom=0)
    handles = ax.get_legend_handles_labels()[0] + extra
    title = f"{_coherence_text(frame).capitalize()}; solid: flexible, dashed: rigid car body"
    _finish(fig, handles, title, (), None, len(points) + bool(extra))
    return fig


def ride_variants(frame: pd.DataFrame, marks_kmh: Sequence[float] | None = None) -> Figure:
    """Fig. 14: ride index at one point for the model variants (rigid without/with roll, bending, all).

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.ride_sweeps` (index in the definition's unit).
    marks_kmh : sequence of float, optional
        Speeds to mark with vertical lines, km/h.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    fig, axes = _figure(1, 1, figsize=(6.4, 4.2))
    ax = axes[0, 0]
    models = [
        m for m in ("rigid_no_roll", "rigid", "bending_only", "flexible") if m in set(frame["body"])
    ]
    colour = _colours(len(models))
    labels = {
        "rigid_no_roll": "Rigid car body without roll",
        "rigid": "Rigid car body with roll",
        "bending_only": "Flexible: bending modes only",
        "flexible": "Flexible: bending + torsion",
    }
    for k, m in enumerate(models):
        g = frame[frame["body"] == m]
        ax.plot(g["v_kmh"], g["index"], MODEL_STYLES[m], color=colour[k], label=labels[m])
    _speed_marks(ax, marks_kmh)
    ax.set_xlabel(LABEL_V)
    ax.set_ylabel(_ride_label(frame))
    ax.set_xlim(frame["v_kmh"].min(), frame["v_kmh"].max())
    ax.set_ylim(bottom=0)
    title = f"Point {_points_text(frame)}, {_coherence_text(frame)}"
    _finish(fig, ax.get_legend_handles_labels()[0], title, (), None, 2)
    return fig


def ride_coherence(frame: pd.DataFrame, marks_kmh: Sequence[float] | None = None) -> Figure:
    """Fig. 15: ride index per coherence model, one panel per point; flexible solid, rigid dashed.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.replication.figures.ride_sweeps` (index in the definition's unit).
    marks_kmh : sequence of float, optional
        Speeds to mark with vertical lines, km/h.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    points = list(dict.fromkeys(frame["point"]))
    fig, axes = _figure(1, len(points), figsize=(3.7 * len(points), 4.3), sharey=True)
    models = [m for m in ("correlated", "uncorrelated", "partial") if m in set(frame["coherence"])]
    colour = _colours(len(models))
    for i, p in enumerate(points):
        ax = axes[0, i]
        for k, m in enumerate(models):
            for model in ("flexible", "rigid"):
                g = frame[
                    (frame["point"] == p) & (frame["coherence"] == m) & (frame["body"] == model)
                ]
                if len(g):
                    ax.plot(
                        g["v_kmh"],
                        g["index"],
                        MODEL_STYLES[model],
                        color=colour[k],
                        label=f"{COHERENCE_LABELS[m]}, {model}",
                    )
        _speed_marks(ax, marks_kmh)
        ax.set_xlabel(LABEL_V)
        ax.set_title(f"Point {p}", loc="left")
        ax.set_xlim(frame["v_kmh"].min(), frame["v_kmh"].max())
    axes[0, 0].set_ylim(bottom=0)  # after all panels: the y axis is shared
    axes[0, 0].set_ylabel(_ride_label(frame))
    _finish(fig, axes[0, 0].get_legend_handles_labels()[0], None, (), None, 3)
    return fig


def readings_scan(frame: pd.DataFrame, labels: Mapping[str, str] | None = None) -> Figure:
    """The readings scan: claims (rows, in the table's order) x readings (columns: the
    identified set first, the default in column 1, then the others ranked by independent
    claims passed); pass / fail in Okabe-Ito blue / orange (colour-blind safe, and apart in
    lightness: they stay apart in grey print); identification claims starred, consistency
    checks and declared metric variants marked.

    Parameters
    ----------
    frame : DataFrame
        The scan of :func:`railride.replication.scan.scan` (one row per claim and reading).
    labels : mapping of str to str, optional
        A short statement per claim id (``data/targets/claim_labels.csv``) for the row labels,
        printed with the id; claims without one are labelled by their id.

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    claims = frame.drop_duplicates("id").sort_values("claim_order")
    col = "column" if "column" in frame.columns else "rank"
    n_c, n_r = len(claims), int(frame[col].max())
    grid = np.full((n_c, n_r), np.nan)
    row = {cid: k for k, cid in enumerate(claims["id"])}
    grid[frame["id"].map(row).to_numpy(), frame[col].to_numpy() - 1] = frame["pass"].astype(float)
    fig, axes = _figure(1, 1, figsize=(10.0, 0.15 * n_c + 1.6))
    ax = axes[0, 0]
    cmap = mpl.colors.ListedColormap([FAIL_COLOUR, PASS_COLOUR])
    # "none": the PDF embeds the 68 x 960 cells as they are, not resampled to the page
    ax.imshow(grid, aspect="auto", cmap=cmap, vmin=0, vmax=1, interpolation="none")
    ax.set_yticks(range(n_c))
    mark = {"identification": " *", "consistency": " (c)", "variant": " (v)"}
    roles = dict(zip(claims["id"], claims["role"]))
    labels = labels or {}

    def label(cid: str) -> str:
        text = f"{labels[cid]} ({cid})" if labels.get(cid) else cid
        return text + mark.get(roles[cid], "")

    ax.set_yticklabels([label(c) for c in claims["id"]], fontsize=5.5)
    if col == "column":
        n_id = int(frame.drop_duplicates("reading")["identified"].sum())
        if n_id:
            ax.axvline(n_id - 0.5, color="black", lw=0.8)
        ax.set_xlabel(
            f"Reading: the identified set ({n_id}, left of the line; 1 = default), then the "
            "others ranked by independent claims passed"
        )
    else:
        ax.set_xlabel("Reading, ranked by independent claims passed")
    ax.set_title(
        "Claims x declared readings: blue pass, orange fail "
        "(* identification, (c) consistency, (v) metric variant)",
        loc="left",
    )
    ax.grid(False)
    return fig

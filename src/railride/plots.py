"""Plotting for the engine's own products: each function takes tidy DataFrame(s) (a time-domain
check, a study, a floor map, a design chart, Sobol indices) and returns a matplotlib
:class:`~matplotlib.figure.Figure`.

Nothing here calls the solver or touches files: style comes from the active rcParams (the
workflow wraps every call in ``matplotlib.rc_context(fname="workflow/matplotlibrc")``), and
saving is the caller's job, so the PNG and the PDF come from the same Figure.

Conventions, shared with the paper's figures (:mod:`railride.replication.plots`, which uses
the helpers and labels defined here): flexible car body solid lines, rigid dashed; one colour
per floor point (or per speed / coherence model) from the rcParams colour cycle. pyplot is not
used (Figures are built directly), so importing this module costs only
:mod:`matplotlib.figure`.
"""

from __future__ import annotations

import textwrap

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

__all__ = [
    "design_chart",
    "floor_map",
    "sobol_indices",
    "study_summary",
    "time_domain_check",
]


PSD_V = "psd_m2_s4_per_hz"


PSD_R = "psd_rad2_s4_per_hz"


LABEL_F = "Frequency (Hz)"


LABEL_PSD_V = r"PSD of vertical acceleration ((m/s$^2$)$^2$/Hz)"


LABEL_PSD_R = r"PSD of roll acceleration ((rad/s$^2$)$^2$/Hz)"


LABEL_V = "Speed (km/h)"


MODEL_LABELS = {
    "flexible": "Flexible car body",
    "rigid": "Rigid car body",
    "rigid_no_roll": "Rigid, without roll",
    "bending_only": "Flexible, bending only",
}


COHERENCE_LABELS = {
    "correlated": "Completely correlated",
    "uncorrelated": "Completely uncorrelated",
    "partial": "Partially correlated",
}


def _colours(n: int) -> list:
    cycle = mpl.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"])
    return [cycle[i % len(cycle)] for i in range(n)]


def _figure(
    nrows: int = 1, ncols: int = 1, figsize=None, sharex: bool = False, sharey: bool = False
) -> tuple[Figure, np.ndarray]:
    """A new Figure (not registered with pyplot, so nothing leaks between calls)."""
    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=sharex, sharey=sharey)
    return fig, axes


def _log_scale(ax, which: str) -> None:
    """A logarithmic ``which`` ("x" or "y") axis with minor ticks at 2 and 5 per decade (the
    default 2-9 cost a fifth of the drawing time of the log-scale figures)."""
    getattr(ax, f"set_{which}scale")("log")
    getattr(ax, f"{which}axis").set_minor_locator(mpl.ticker.LogLocator(subs=(2.0, 5.0)))


def _psd_axes(ax, log: bool, ylabel: str) -> None:
    """Frequency axis and PSD axis, log or linear from zero."""
    ax.set_xlabel(LABEL_F)
    ax.set_ylabel(ylabel)
    if log:
        ax.set_yscale("log")
    else:
        ax.set_ylim(bottom=0)


def _log_limits(ax, values: np.ndarray, decades: float = 6.0) -> None:
    """Keep a log axis within ``decades`` below the peak (zeros and round-off hidden)."""
    v = np.asarray(values, dtype=float)
    v = v[v > 0]
    if v.size:
        top = v.max()
        ax.set_ylim(top * 10.0 ** (-decades), top * 3.0)


# ---------------------------------------------------------------------------- Figs. 12-15
def _ride_label(frame: pd.DataFrame) -> str:
    """The axis label of a ride index: its definition's description and unit.

    From ``railride.ride.DEFINITIONS[frame.definition]``; the bare unit if the definition is
    unknown.
    """
    from .ride import DEFINITIONS  # lazy: plotting needs only this table of the solver side

    unit = str(frame["unit"].iloc[0])
    unit_tex = {"m/s^2": r"m/s$^2$", "(m/s^2)^2": r"(m/s$^2$)$^2$"}.get(unit, unit)
    definition = str(frame["definition"].iloc[0]) if "definition" in frame else ""
    if definition in DEFINITIONS:
        text = f"Ride index: {DEFINITIONS[definition].description} ({unit_tex})"
        return textwrap.fill(text, 42)
    return f"Ride index ({unit_tex})"


# ---------------------------------------------------------------------------- Fig. 16
def time_domain_check(index: pd.DataFrame, psd: pd.DataFrame) -> Figure:
    """Fig. 16 (not in the paper): the time-domain simulator against the frequency domain.

    One panel per point of ``psd`` (Welch PSD of a record, the analytic PSD and its 95 %
    chi-square band, log scale) and one of ``index`` (time-domain Wb r.m.s. with error bars of
    1.96 standard errors, and the frequency-domain curve, against speed).

    Parameters
    ----------
    index : DataFrame
        Time-domain and frequency-domain Wb r.m.s. against speed (m/s^2; :func:`railride.simulate.comfort_table`).
    psd : DataFrame
        Welch and analytic PSDs of a record per point ((m/s^2)^2/Hz).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    points = list(dict.fromkeys(psd["point"]))
    fig, axes = _figure(1, len(points) + 1, figsize=(3.3 * (len(points) + 1), 3.4))
    colour = _colours(max(2, len(points)))
    for j, p in enumerate(points):
        ax = axes[0, j]
        g = psd[psd["point"] == p]
        part = {s: g[g["source"] == s] for s in g["source"].unique()}
        ax.fill_between(
            part["analytic_lo95"]["f_hz"],
            part["analytic_lo95"][PSD_V],
            part["analytic_hi95"][PSD_V],
            color="0.85",
            linewidth=0,
            label="95 % band (chi-square)",
        )
        ax.plot(
            part["welch"]["f_hz"],
            part["welch"][PSD_V],
            color=colour[j],
            linewidth=0.8,
            label="Welch, simulated record",
        )
        ax.plot(
            part["analytic"]["f_hz"],
            part["analytic"][PSD_V],
            color="k",
            linewidth=0.9,
            label="analytic (frequency domain)",
        )
        _psd_axes(ax, True, LABEL_PSD_V if j == 0 else "")
        _log_limits(ax, part["analytic"][PSD_V].to_numpy(), 4.0)
        ax.set_xlim(g["f_hz"].min(), g["f_hz"].max())
        k = int(g["n_segments"].iloc[0])
        ax.set_title(f"Point {p}, {g['v_kmh'].iloc[0]:g} km/h, {k} segments", loc="left")
    axes[0, 0].legend(loc="lower left", fontsize="x-small")
    ax = axes[0, -1]
    for j, p in enumerate(points):
        fd = index[(index["point"] == p) & (index["source"] == "frequency_domain")]
        td = index[(index["point"] == p) & (index["source"] == "time_domain")]
        ax.plot(fd["v_kmh"], fd["index"], color=colour[j], label=f"{p}, frequency domain")
        ax.errorbar(
            td["v_kmh"],
            td["index"],
            yerr=1.96 * td["se"],
            fmt="o",
            color=colour[j],
            markersize=3.5,
            capsize=2.5,
            label=f"{p}, record {td['record_s'].iloc[0]:g} s",
        )
    ax.set_xlabel(LABEL_V)
    ax.set_ylabel(_ride_label(index))
    ax.set_ylim(bottom=0)
    ax.set_title("Wb r.m.s. (95 % error bars)", loc="left")
    ax.legend(loc="upper left", fontsize="x-small")
    fig.suptitle(
        "Not in the paper: time-domain simulation against the frequency domain "
        f"({index['coherence'].iloc[0]} rails, flexible car body)"
    )
    return fig


# ---------------------------------------------------------------------------- design studies
def study_summary(
    worst: pd.DataFrame, summary: pd.DataFrame, points: pd.DataFrame | None = None
) -> Figure:
    """A study: the index at the worst point against speed per scenario (left) and each
    scenario's worst point on the floor (right, with the evaluated ``points``: ``point, x_m,
    y_m``); data of :func:`railride.studies.worst_by_speed` and :func:`railride.studies.summarise`.

    Parameters
    ----------
    worst : DataFrame
        :func:`railride.studies.worst_by_speed` (index in the definition's unit).
    summary : DataFrame
        :func:`railride.studies.summarise` (worst points' ``x_m``, ``y_m`` in m).
    points : DataFrame, optional
        The evaluated points: ``point, x_m, y_m`` (m).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    fig, axes = _figure(1, 2, figsize=(10.0, 3.9), sharex=False)
    ax, floor = axes[0]
    groups = list(dict.fromkeys(zip(worst["scenario"], worst["coherence"])))
    colour = _colours(len(groups))
    several = worst["coherence"].nunique() > 1
    for k, (scen, coh) in enumerate(groups):
        g = worst[(worst["scenario"] == scen) & (worst["coherence"] == coh)]
        label = f"{scen}, {coh}" if several else scen
        ax.plot(g["v_kmh"], g["index"], color=colour[k], label=label)
    ax.set_xlabel(LABEL_V)
    ax.set_ylabel(_ride_label(worst).replace("Ride index", "Ride index at the worst point"))
    ax.set_xlim(worst["v_kmh"].min(), worst["v_kmh"].max())
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left", fontsize="x-small")
    if points is not None and len(points):
        floor.plot(points["x_m"], points["y_m"], "o", color="0.75", ms=5, zorder=1)
        for _, p in points.iterrows():
            floor.annotate(
                p["point"], (p["x_m"], p["y_m"]), xytext=(-10, 4), textcoords="offset points"
            )
        floor.set_xlim(-0.5, points["x_m"].max() + 6.0)
        half = max(points["y_m"].abs().max(), 0.5)
        floor.set_ylim(-1.6 * half, 1.6 * half)
    for k, (scen, coh) in enumerate(groups):
        s = summary[(summary["scenario"] == scen) & (summary["coherence"] == coh)]
        floor.plot(s["x_m"], s["y_m"], "*", color=colour[k], markersize=11, alpha=0.8, zorder=2)
        for _, row in s.iterrows():
            floor.annotate(
                f"{scen}: {row['point']} {row['index']:.3g} at {row['v_kmh']:.0f} km/h",
                (row["x_m"], row["y_m"]),
                xytext=(6, -10 - 9 * k),
                textcoords="offset points",
                fontsize="x-small",
                color=colour[k],
            )
    floor.set_xlabel("x from the rear end (m)")
    floor.set_ylabel("y (m)")
    floor.set_title("Worst point of each scenario, its highest index and speed", loc="left")
    return fig


def floor_map(frame: pd.DataFrame, worst: pd.DataFrame, points: pd.DataFrame) -> Figure:
    """Heat maps of the ride index over the floor, one panel per (coherence, speed), with the
    worst point (star) and the named points marked; data of :func:`railride.floormap.floor_map`,
    :func:`railride.floormap.worst_point` and a ``point, x_m, y_m`` table.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.floormap.floor_map` (ride index per floor position ``x_m``, ``y_m``).
    worst : DataFrame
        :func:`railride.floormap.worst_point` of the map.
    points : DataFrame
        Named points to mark: ``point, x_m, y_m`` (m).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    panels = list(dict.fromkeys(zip(frame["coherence"], frame["v_kmh"])))
    fig, axes = _figure(len(panels), 1, figsize=(8.0, 1.25 * len(panels) + 0.7), sharex=True)
    vmin, vmax = frame["index"].min(), frame["index"].max()
    mesh = None
    for ax, (coh, v) in zip(axes[:, 0], panels):
        g = frame[(frame["coherence"] == coh) & (frame["v_kmh"] == v)]
        table = g.pivot_table(index="y_m", columns="x_m", values="index")
        mesh = ax.pcolormesh(
            table.columns, table.index, table.to_numpy(), shading="nearest", vmin=vmin, vmax=vmax
        )
        ax.plot(points["x_m"], points["y_m"], "o", color="white", markeredgecolor="k", ms=4)
        for _, p in points.iterrows():
            ax.annotate(p["point"], (p["x_m"], p["y_m"]), xytext=(3, 2), textcoords="offset points")
        w = worst[(worst["coherence"] == coh) & (worst["v_kmh"] == v)]
        ax.plot(w["x_m"], w["y_m"], "*", color="#D55E00", markeredgecolor="k", ms=12)
        for _, row in w.iterrows():
            ax.set_title(
                f"{COHERENCE_LABELS.get(coh, coh)}, {v:.1f} km/h: worst {row['index']:.3g} at "
                f"x = {row['x_m']:.2f} m, y = {row['y_m']:.2f} m",
                loc="left",
            )
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
        ax.set_xlim(g["x_m"].min() - 0.4, g["x_m"].max() + 0.4)
        ax.set_ylim(g["y_m"].min() - 0.4, g["y_m"].max() + 0.4)
        ax.grid(False)
    axes[-1, 0].set_xlabel("x from the rear end (m); running direction \u2192")
    assert mesh is not None  # one panel per point, at least one point
    fig.colorbar(mesh, ax=axes[:, 0].tolist(), label=_ride_label(frame.assign(unit="m/s^2")))
    return fig


def design_chart(chart: pd.DataFrame, minimum: pd.DataFrame | None = None) -> Figure:
    """Contours of the ride index and of the flexible/rigid ratio at the worst point over
    (chart parameter x speed); with ``minimum`` (:func:`railride.charts.minimum_frequency`)
    the lowest free-free and in-situ first-bending frequencies that keep the ratio at the
    bound. The right-hand axis labels each chart node with its coupled in-situ frequency.

    Parameters
    ----------
    chart : DataFrame
        Data of :func:`railride.charts.design_chart`.
    minimum : DataFrame, optional
        :func:`railride.charts.minimum_frequency` of the chart (frequencies in Hz).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    parameter = chart["parameter"].iloc[0]
    coh = chart["coherence"].iloc[0]
    g = chart[chart["coherence"] == coh]
    fig, axes = _figure(1, 2, figsize=(10.0, 4.2), sharey=True)
    is_f = parameter == "bending1.f_hz"
    for ax, column, title in (
        (axes[0, 0], "index", "Ride index at the worst point (m/s$^2$)"),
        (axes[0, 1], "ratio", "Flexible / rigid at the worst point"),
    ):
        table = g.pivot_table(index="value", columns="v_kmh", values=column)
        filled = ax.contourf(table.columns, table.index, table.to_numpy(), levels=14)
        lines = ax.contour(
            table.columns, table.index, table.to_numpy(), levels=filled.levels[::2], colors="k"
        )
        ax.clabel(lines, fontsize="x-small", fmt="%.2f")
        fig.colorbar(filled, ax=ax)
        ax.set_title(f"{title}, {COHERENCE_LABELS.get(coh, coh).lower()}", loc="left")
        ax.set_xlabel(LABEL_V)
        if not is_f:
            ax.set_yscale("log")
        ax.grid(False)
    if minimum is not None and is_f:
        m = minimum[(minimum["coherence"] == coh) & (minimum["status"] == "ok")]
        bound = minimum["bound"].iloc[0]
        ax = axes[0, 1]
        ax.plot(
            m["v_kmh"],
            m["f_free_min_hz"],
            "w-",
            lw=2.2,
            label=f"lowest frequency keeping the ratio <= {bound:g} (right axis: in situ)",
        )
        ax.legend(loc="lower right", fontsize="x-small")
    if is_f:
        axes[0, 0].set_ylabel("Free-free first bending frequency (Hz, modes-file input)")
        nodes = g.drop_duplicates("value").sort_values("value")
        step = max(1, len(nodes) // 8)
        right = axes[0, 1].secondary_yaxis("right")
        right.set_yticks(nodes["value"].to_numpy()[::step])
        right.set_yticklabels([f"{f:.2f}" for f in nodes["f_insitu_hz"].to_numpy()[::step]])
        right.set_ylabel("Coupled in-situ frequency (Hz, undamped)")
    else:
        f0 = g["f_free_hz"].iloc[0]
        axes[0, 0].set_ylabel(f"First bending damping ratio (free-free {f0:g} Hz)")
    return fig


def sobol_indices(frame: pd.DataFrame) -> Figure:
    """First-order and total Sobol indices with their confidence intervals, one panel per
    output (speed); data of :func:`railride.sensitivity.indices` with a ``v_kmh`` column.

    Parameters
    ----------
    frame : DataFrame
        Data of :func:`railride.sensitivity.indices` with a ``v_kmh`` column (indices dimensionless).

    Returns
    -------
    Figure
        The figure (matplotlib), not saved.
    """
    outputs = list(dict.fromkeys(frame["v_kmh"]))
    fig, axes = _figure(1, len(outputs), figsize=(3.6 * len(outputs) + 1.0, 4.0), sharey=True)
    colour = _colours(2)
    for ax, v in zip(axes[0], outputs):
        g = frame[frame["v_kmh"] == v].reset_index(drop=True)
        y = np.arange(len(g))
        for off, key, label, c in (
            (-0.18, "first", "first order $S_i$", colour[0]),
            (0.18, "total", "total $S_{Ti}$", colour[1]),
        ):
            val = g[f"{key}_order"].to_numpy()
            err = np.array([val - g[f"{key}_low"].to_numpy(), g[f"{key}_high"].to_numpy() - val])
            ax.barh(y + off, val, height=0.34, color=c, label=label)
            ax.errorbar(val, y + off, xerr=np.clip(err, 0, None), fmt="none", ecolor="k", lw=0.8)
        ax.set_yticks(y)
        ax.set_yticklabels(g["parameter"])
        ax.invert_yaxis()
        ax.axvline(0.0, color="0.4", lw=0.8)
        ax.set_xlabel("Sobol index")
        ax.set_title(f"{v:g} km/h, sum $S_i$ = {g['first_order'].sum():.2f}", loc="left")
    axes[0, 0].legend(loc="lower right", fontsize="x-small")
    return fig

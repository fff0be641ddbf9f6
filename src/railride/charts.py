"""Design charts: the ride index and the flexible/rigid ratio over (car-body mode parameter x speed).

A chart varies one ``--set`` parameter of the first bending mode, by default the free-free
frequency ``bending1.f_hz`` (the input of the modes file: the frequency of the body alone,
without suspension) or its damping ratio ``bending1.zeta``, over a list of values. At each
value and speed it records, at the worst of the chosen floor points (highest flexible index):
the flexible index, the rigid car body's index at the same point and their ratio. Every value
also records the coupled in-situ first-bending frequency of the whole vehicle
(:func:`railride.frf.modes`, undamped and damped): the secondary suspension stiffens the mode,
e.g. 9.84 Hz free-free is 10.18 Hz coupled (undamped). Charts are drawn against the free-free
input, with the in-situ frequency on a second axis.

:func:`minimum_frequency` reads the chart: at each speed, the lowest free-free frequency
above which the ratio stays below a bound (default 1.1) over the rest of the chart's range.

Each value costs one model, one grid and one frequency response for all speeds
(:class:`railride.studies.Evaluator`); the rigid reference is computed once.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import numpy as np
import pandas as pd

from . import budget
from .frf import modes
from .model import Model, build_variant
from .parameters import with_overrides
from .studies import Evaluator
from .units import KMH_PER_M_S

__all__ = [
    "CHART_PARAMETERS",
    "chart_estimate",
    "design_chart",
    "in_situ_frequency",
    "minimum_frequency",
]

#: Parameters a chart can vary (``--set`` names) and what they are.
CHART_PARAMETERS = {
    "bending1.f_hz": "free-free first bending frequency, Hz",
    "bending1.zeta": "first bending damping ratio, -",
}
_BENDING1 = "car-body 1st bending"


def in_situ_frequency(model: Model) -> tuple[float, float]:
    """Coupled first-bending frequency of ``model``: (undamped, damped).

    The mode is the one :func:`railride.frf.modes` names the first bending (most of its
    kinetic energy in the first bending coordinate). Where the bending mode mixes with another
    (e.g. bogie bounce near 8 Hz) no mode or several may carry the name: then NaN, NaN.

    Parameters
    ----------
    model : Model
        A flexible model.

    Returns
    -------
    (float, float)
        Undamped and damped frequency, Hz.
    """
    table = modes(model)
    row = table[table["name"] == _BENDING1]
    if len(row) != 1:
        return float("nan"), float("nan")
    return float(row["f_undamped_hz"].iloc[0]), float(row["f_damped_hz"].iloc[0])


#: Bytes per row of a chart (16 columns) and per speed, point and coherence model of one
#: design's index array, upper bounds.
CHART_BYTES_PER_ROW = 400
#: Seconds per design (model and frequency response) and per speed and coherence model of its
#: sweep (one core, quiet machine: the default chart, 42 designs x 103 speeds, takes ~6 s;
#: 12 designs x 30601 speeds took 595 s on a loaded machine).
DESIGN_S = 0.1
SWEEP_S_PER_SPEED = 1e-3


def chart_estimate(
    n_values: int, n_speeds: int, n_coherences: int, n_points: int
) -> tuple[float, float]:
    """Memory (bytes) and time (s) of :func:`design_chart`.

    Parameters
    ----------
    n_values, n_speeds, n_coherences, n_points : int
        Values of the parameter, speeds, coherence models and candidate points.

    Returns
    -------
    (float, float)
        Bytes and seconds (one core, quiet machine).
    """
    designs = n_values + 1  # and the rigid reference
    rows = n_values * n_speeds * n_coherences
    nbytes = CHART_BYTES_PER_ROW * rows + 8.0 * 2 * n_coherences * n_speeds * n_points
    seconds = designs * (DESIGN_S + SWEEP_S_PER_SPEED * n_speeds * n_coherences)
    return float(nbytes), seconds


def design_chart(
    base: Evaluator,
    parameter: str,
    values: Sequence[float] | np.ndarray,
    fixed: Mapping[str, float] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """The chart's data: every value of ``parameter`` x every speed x coherence model.

    Parameters
    ----------
    base : Evaluator
        Vehicle (with its modes), points, spectrum, speeds (m/s), coherence models, definition
        and grid options; ``base.body`` must be a flexible variant.
    parameter : str
        A key of :data:`CHART_PARAMETERS`.
    values : sequence of float
        Values of the parameter (Hz or -), validated like ``--set``.
    fixed : mapping, optional
        Other ``--set`` changes applied at every value.
    progress : callable(done, total), optional
        Called after every value (:mod:`railride.progress`).

    Returns
    -------
    DataFrame
        ``parameter, value, f_free_hz, zeta, f_insitu_hz, f_insitu_damped_hz, coherence,
        v_m_s, v_kmh, point, x_m, y_m, index, index_rigid, ratio, definition``; ``point`` is
        the worst of the points (highest flexible index) at that value and speed.

    Raises
    ------
    ValueError
        For an unknown parameter, or fewer than two increasing values.
    railride.budget.ResourceError
        For more designs x speeds than the time limit allows (:func:`chart_estimate`).
    """
    if parameter not in CHART_PARAMETERS:
        raise ValueError(f"parameter = {parameter!r}: expected one of {tuple(CHART_PARAMETERS)}")
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size < 2 or np.any(np.diff(vals) <= 0):
        raise ValueError(f"values = {list(values)!r}: expected at least two increasing values")
    n_speeds = np.asarray(base.speeds_m_s).size
    nbytes, seconds = chart_estimate(vals.size, n_speeds, len(base.coherences), len(base.points))
    budget.check(
        f"values ({vals.size} values)",
        nbytes,
        seconds,
        f"{vals.size + 1} designs x {n_speeds} speeds x {len(base.coherences)} coherence models",
    )
    fixed = dict(fixed or {})
    rigid = replace(base, body="rigid")
    rigid_index = rigid.indices(fixed)  # (n_coh, Nv, P): the rigid body has no bending mode
    names = list(base.points)
    speeds = np.asarray(base.speeds_m_s, dtype=float)
    frames: list[pd.DataFrame] = []
    for value in vals:
        overrides = {**fixed, parameter: float(value)}
        flex = base.indices(overrides)
        vehicle = with_overrides(base.vehicle, overrides)
        mode = vehicle.modes_of("bending")[0]
        f_und, f_dmp = in_situ_frequency(build_variant(vehicle, base.body)[0])
        if progress is not None:
            progress(len(frames) // len(base.coherences) + 1, vals.size)
        for ic, coh in enumerate(base.coherences):
            worst = flex[ic].argmax(axis=-1)
            sel = np.arange(speeds.size)
            index = flex[ic, sel, worst]
            index_rigid = rigid_index[ic, sel, worst]
            frames.append(
                pd.DataFrame(
                    {
                        "parameter": parameter,
                        "value": float(value),
                        "f_free_hz": mode.f_hz,
                        "zeta": mode.zeta,
                        "f_insitu_hz": f_und,
                        "f_insitu_damped_hz": f_dmp,
                        "coherence": coh,
                        "v_m_s": speeds,
                        "v_kmh": speeds * KMH_PER_M_S,
                        "point": [names[k] for k in worst],
                        "x_m": [base.points[names[k]].x_m for k in worst],
                        "y_m": [base.points[names[k]].y_m for k in worst],
                        "index": index,
                        "index_rigid": index_rigid,
                        "ratio": index / index_rigid,
                    }
                )
            )
    out = pd.concat(frames, ignore_index=True)
    out["definition"] = base.definition
    return out


def minimum_frequency(chart: pd.DataFrame, bound: float = 1.1) -> pd.DataFrame:
    """At each speed, the lowest free-free first-bending frequency that keeps the ratio <= bound.

    The chart must vary ``bending1.f_hz``. Reading: the ratio at the worst point stays at or
    below ``bound`` for every chart frequency from the returned one up to the top of the
    range. Between chart nodes the ratio is interpolated linearly (so the answer is as fine as
    the chart's frequency step); the in-situ frequency is interpolated the same way.

    Parameters
    ----------
    chart : DataFrame
        A :func:`design_chart` of ``bending1.f_hz``.
    bound : float
        Largest flexible/rigid ratio of the index (dimensionless, > 0).

    Returns
    -------
    DataFrame
        ``coherence, v_kmh, f_free_min_hz, f_insitu_min_hz, status, bound``; ``status`` is
        ``"ok"``, ``"whole range"`` (met from the lowest chart frequency: the minimum is at or
        below it) or ``"not met"`` (exceeded at the highest chart frequency; NaN frequencies).

    Raises
    ------
    ValueError
        For a bound that is not a number > 0, or a chart of another parameter.
    """
    if not (isinstance(bound, (int, float)) and np.isfinite(bound) and bound > 0):
        raise ValueError(f"bound = {bound!r}: expected a ratio > 0")
    if set(chart["parameter"]) != {"bending1.f_hz"}:
        raise ValueError(
            f"chart parameter = {sorted(set(chart['parameter']))}: expected ['bending1.f_hz']"
        )
    rows = []
    for (coh, v), part in chart.groupby(["coherence", "v_kmh"], sort=True):
        part = part.sort_values("f_free_hz")
        f = part["f_free_hz"].to_numpy()
        fi = part["f_insitu_hz"].to_numpy()
        r = part["ratio"].to_numpy()
        bad = np.flatnonzero(r > bound)
        if bad.size == 0:
            rows.append((coh, v, f[0], fi[0], "whole range"))
            continue
        k = int(bad[-1])
        if k == f.size - 1:
            rows.append((coh, v, np.nan, np.nan, "not met"))
            continue
        t = (r[k] - bound) / (r[k] - r[k + 1])  # r[k] > bound >= r[k + 1]
        rows.append((coh, v, f[k] + t * (f[k + 1] - f[k]), fi[k] + t * (fi[k + 1] - fi[k]), "ok"))
    out = pd.DataFrame(
        rows, columns=["coherence", "v_kmh", "f_free_min_hz", "f_insitu_min_hz", "status"]
    )
    out["bound"] = float(bound)
    return out

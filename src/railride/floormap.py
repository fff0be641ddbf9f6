"""Ride index over the whole car-body floor, and its worst point.

The vertical displacement of a floor point is a fixed row of the car-body coordinates,
``z(x, y) = c(x, y) . q`` (:meth:`railride.model.Model.body_vector`: bounce, pitch lever arm,
roll lever arm ``y``, bending shapes, ``y`` times torsion shapes). Any weighted mean square is
then a quadratic form in ``c``::

    int |W(f)|^2 S_z(f) df = c^T M c,   M = int |W(f)|^2 Re S_qq(f) df   (r x r, r <= 6)

so the whole floor costs ONE frequency response of the ``r`` body coordinates and one speed
contraction (:func:`railride.response.band_integrals_by_coherence`), after which a floor point
costs ``r^2`` multiplications. The public engine returns auto-integrals only, so ``M`` is
recovered by polarisation: the ``r`` coordinates and their ``r (r - 1) / 2`` pairwise sums are
the outputs, ``M_ij = (ms(e_i + e_j) - ms(e_i) - ms(e_j)) / 2`` (21 outputs for the flexible
series-100 car). This is exact up to rounding: the quadrature is linear in the PSD.

Since ``c`` is affine in ``y`` and ``M`` is positive semi-definite, the index is convex in ``y``
at every ``x``: the worst point of a floor of half-width ``w`` always lies on a side wall
``y = +-w``. :func:`worst_point` does not rely on this; it refines around the coarse maxima.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from . import budget
from . import track as trk
from ._checks import ParameterError
from .grid import FrequencyGrid
from .model import BODY_PARTS, Model
from .response import band_integrals_by_coherence, wheel_transfer
from .ride import DEFINITIONS, PAPER_DEFINITION, ride_index_weight
from .units import KMH_PER_M_S

if TYPE_CHECKING:
    import pandas as pd


__all__ = [
    "COARSE_M",
    "FloorResponse",
    "check_half_width",
    "floor_grid",
    "floor_map",
    "floor_response",
    "map_estimate",
    "worst_point",
]

#: Default step of :func:`worst_point`'s coarse grid, m (a location tolerance above it widens
#: the coarse grid to the tolerance).
COARSE_M = 0.5
#: Bytes per row of :func:`floor_map`'s table (coordinates, the quadratic form's intermediate
#: (speed, point, coordinate) array, the DataFrame and its concatenation), an upper bound:
#: ~110 B measured at 1e6 rows.
MAP_BYTES_PER_ROW = 200
#: Seconds per speed and frequency node of :func:`floor_response` (one core, quiet machine;
#: 3.3 ms per speed measured on the 2264-node ride grid).
RESPONSE_S_PER_SPEED_NODE = 2e-6
#: Seconds per speed and coherence model of :func:`worst_point` (coarse grid and refinement).
WORST_S_PER_SPEED = 0.01


def check_half_width(model: Model, name: str, value: float) -> float:
    """A floor half-width within the car's (vehicle row ``width``), for the library and the CLI.

    Parameters
    ----------
    model : Model
    name : str
        The parameter or option named in the error.
    value : float
        Half-width, m.

    Returns
    -------
    float
        ``value``, m.

    Raises
    ------
    ParameterError
        Above half the car's width (or not a finite number).
    """
    half = 0.5 * model.vehicle.width
    if not (isinstance(value, (int, float, np.floating)) and np.isfinite(value)) or (
        value > half * (1 + 1e-12)
    ):
        raise ParameterError(
            f"{name} = {value!r}: expected at most the car's half-width, {half:g} m "
            "(vehicle row 'width')"
        )
    return float(value)


@dataclass(frozen=True, eq=False)
class FloorResponse:
    """Weighted second moments of the car-body coordinates that move the floor, per speed.

    Attributes
    ----------
    model : Model
        The model.
    columns : ndarray of int (r,)
        Model DOFs (indices) that a floor point's row can involve.
    scale : ndarray (r,)
        Scale of each coordinate's output row (m per unit coordinate, a typical lever arm).
    speeds_m_s : ndarray (Nv,)
        Speeds, m/s.
    moments : dict of str to ndarray (Nv, r, r)
        ``M`` per coherence model, of the scaled coordinates, in (index unit before the
        definition's transform)^2, e.g. (m/s^2)^2.
    definition : str
        Key of :data:`railride.ride.DEFINITIONS`.
    parts : tuple of str
        Contributions to the floor motion (:data:`railride.model.BODY_PARTS`).
    """

    model: Model
    columns: np.ndarray
    scale: np.ndarray
    speeds_m_s: np.ndarray
    moments: dict
    definition: str
    parts: tuple

    @property
    def coherences(self) -> tuple[str, ...]:
        """The coherence models of :attr:`moments`."""
        return tuple(self.moments)

    def rows(self, x_m: ArrayLike, y_m: ArrayLike) -> np.ndarray:
        """Scaled coordinate rows of floor points.

        Parameters
        ----------
        x_m, y_m : array_like
            Floor positions, m (broadcast against each other; 0 <= x <= L).

        Returns
        -------
        ndarray (P, r)
            One row per point (P = the broadcast size), in units of :attr:`scale` (dimensionless).

        Raises
        ------
        ParameterError
            For a position that is not finite or off the floor (its length or half-width).
        """
        x, y = np.broadcast_arrays(np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float))
        x, y = x.ravel(), y.ravel()
        length = self.model.vehicle.L
        half = 0.5 * self.model.vehicle.width * (1 + 1e-12)
        bad = ~np.isfinite(x) | (x < 0) | (x > length) | ~np.isfinite(y) | (np.abs(y) > half)
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise ParameterError(
                f"x_m, y_m = ({float(x[i])!r}, {float(y[i])!r}): expected finite positions on the floor, "
                f"0 <= x <= L = {length:g} m, |y| <= width/2 = {0.5 * self.model.vehicle.width:g} m"
            )
        # a row is affine in y (roll and torsion lever arms): c(x, y) = a(x) + y b(x), so the
        # beam shapes are evaluated once per distinct x
        ux, inv = np.unique(x, return_inverse=True)
        # (a small probe y: bodies may refuse points beyond their half-width)
        a = np.array([self.model.body_vector(u, 0.0, parts=self.parts) for u in ux])
        b = (np.array([self.model.body_vector(u, 0.1, parts=self.parts) for u in ux]) - a) / 0.1
        out = a[inv][:, self.columns] + y[:, None] * b[inv][:, self.columns]
        return out / self.scale

    def mean_square_at(
        self, coherence: str, i_speed: int, x_m: ArrayLike, y_m: ArrayLike
    ) -> np.ndarray:
        """``c^T M c`` at floor points for one coherence model and one speed.

        Parameters
        ----------
        coherence : str
            A key of :attr:`moments`.
        i_speed : int
            Index into :attr:`speeds_m_s`.
        x_m, y_m : array_like
            Floor positions, m (broadcast against each other).

        Returns
        -------
        ndarray (P,)
            Weighted mean square, (m/s^2)^2.
        """
        c = self.rows(x_m, y_m)
        m = self.moments[coherence][i_speed]
        return np.maximum(np.einsum("pi,ij,pj->p", c, m, c, optimize=True), 0.0)

    def mean_square(self, x_m: ArrayLike, y_m: ArrayLike) -> dict[str, np.ndarray]:
        """``c^T M c`` at floor points for every speed.

        Parameters
        ----------
        x_m, y_m : array_like
            Floor positions, m (broadcast against each other; 0 <= x <= L).

        Returns
        -------
        dict of str to ndarray (Nv, P)
            Coherence model -> weighted mean square, (m/s^2)^2.
        """
        c = self.rows(x_m, y_m)
        return {
            coh: np.maximum(np.einsum("pi,vij,pj->vp", c, m, c, optimize=True), 0.0)
            for coh, m in self.moments.items()
        }

    def index(self, x_m: ArrayLike, y_m: ArrayLike) -> dict[str, np.ndarray]:
        """Ride index at floor points.

        Parameters
        ----------
        x_m, y_m : array_like
            Floor positions, m (broadcast against each other; 0 <= x <= L).

        Returns
        -------
        dict of str to ndarray (Nv, P)
            Coherence model -> ride index, in the definition's unit.
        """
        d = DEFINITIONS[self.definition]
        return {coh: d.from_mean_square(ms) for coh, ms in self.mean_square(x_m, y_m).items()}


def _floor_columns(model: Model, parts) -> tuple[np.ndarray, np.ndarray]:
    """DOFs a floor row can involve and a scale per DOF (its largest lever arm, m or m per m).

    A row is ``a(x) + y b(x)``; both parts are probed at generic x (the y probe is small: a
    body may refuse points beyond its half-width).
    """
    length = model.vehicle.L
    a, b = [], []
    for x in (0.0, 0.137 * length, 0.389 * length, 0.731 * length, length):
        a0 = model.body_vector(x, 0.0, parts=parts)
        a.append(np.abs(a0))
        b.append(np.abs(model.body_vector(x, 0.1, parts=parts) - a0) / 0.1)
    arms = np.maximum(np.max(a, axis=0), np.max(b, axis=0))
    columns = np.flatnonzero(arms > 0)
    if columns.size == 0:
        raise ValueError(f"parts = {parts!r}: no car-body motion reaches the floor")
    return columns, arms[columns]


def floor_response(
    model: Model,
    grid: FrequencyGrid,
    spectrum: trk.TrackSpectrum,
    speeds_m_s: ArrayLike,
    coherence: str | Sequence[str] = trk.COHERENCE_MODELS,
    definition: str = PAPER_DEFINITION,
    parts: Iterable[str] = BODY_PARTS,
) -> FloorResponse:
    """The floor's quadratic form per speed and coherence model, from one frequency response.

    Parameters
    ----------
    model : Model
    grid : FrequencyGrid
        As for :func:`railride.ride.ride_sweep` (``ride_grid(model, v_min_m_s=min(speeds))``).
    spectrum : TrackSpectrum
        Track irregularity, m^2/(cycle/m).
    speeds_m_s : array_like (Nv,)
        Speeds, m/s (> 0).
    coherence : str or sequence of str
        Rail coherence model(s).
    definition : str
        Key of :data:`railride.ride.DEFINITIONS`.
    parts : iterable of str
        Contributions to the floor motion (default all).

    Returns
    -------
    FloorResponse

    Raises
    ------
    ValueError
        For an unknown definition, or a grid that does not cover its band with its limits as
        panel edges.
    railride.budget.ResourceError
        For more speeds x frequencies than the time limit allows.
    """
    if definition not in DEFINITIONS:
        raise ValueError(f"definition = {definition!r}: expected one of {sorted(DEFINITIONS)}")
    parts = tuple(parts)
    d = DEFINITIONS[definition]
    for limit in d.band_hz:
        if not grid.covers(*d.band_hz) or not grid.has_edge(limit):
            raise ValueError(
                f"grid: must cover {d.band_hz} Hz of {definition!r} with its limits as panel "
                "edges (use railride.ride.ride_grid)"
            )
    speeds = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
    budget.check(
        f"speeds_m_s ({speeds.size} speeds)",
        0.0,
        RESPONSE_S_PER_SPEED_NODE * speeds.size * grid.size,
        f"{speeds.size} speeds x {grid.size} frequencies",
    )
    columns, scale = _floor_columns(model, parts)
    r = columns.size
    unit = np.zeros((r, model.n_dof))
    unit[np.arange(r), columns] = scale
    outputs = {f"e{i}": unit[i] for i in range(r)}
    pairs = [(i, j) for i in range(r) for j in range(i + 1, r)]
    outputs.update({f"e{i}+e{j}": unit[i] + unit[j] for i, j in pairs})
    wt = wheel_transfer(model, grid.f_hz, outputs)
    ms = band_integrals_by_coherence(
        wt, grid, spectrum, speeds, coherence, weight=ride_index_weight(definition, grid.f_hz)
    )
    moments = {}
    for coh, values in ms.items():
        m = np.zeros((speeds.size, r, r))
        diag = values[:, :r]
        m[:, np.arange(r), np.arange(r)] = diag
        for k, (i, j) in enumerate(pairs):
            cross = 0.5 * (values[:, r + k] - diag[:, i] - diag[:, j])
            m[:, i, j] = m[:, j, i] = cross
        moments[coh] = m
    return FloorResponse(model, columns, scale, speeds, moments, definition, parts)


def floor_grid(
    length_m: float, half_width_m: float, dx_m: float, dy_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Nodes ``x = 0 .. L`` and ``y = -w .. w``, both ends included, steps at most dx, dy.

    Parameters
    ----------
    length_m : float
        Car-body length L, m (> 0).
    half_width_m : float
        Floor half-width w, m (> 0).
    dx_m, dy_m : float
        Largest steps, m (> 0).

    Returns
    -------
    (ndarray, ndarray)
        The x and y nodes, m.

    Raises
    ------
    ValueError
        For a length, half-width or step that is not a finite number > 0.
    """
    for name, value in (
        ("length_m", length_m),
        ("half_width_m", half_width_m),
        ("dx_m", dx_m),
        ("dy_m", dy_m),
    ):
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r}: expected a length > 0 m")
    nx, ny = _grid_sizes(length_m, half_width_m, dx_m, dy_m)
    return np.linspace(0.0, length_m, nx), np.linspace(-half_width_m, half_width_m, ny)


def _grid_sizes(length_m: float, half_width_m: float, dx_m: float, dy_m: float):
    """Nodes of :func:`floor_grid` along x and y (checked lengths > 0)."""
    nx = int(np.ceil(length_m / dx_m - 1e-9)) + 1
    ny = int(np.ceil(2 * half_width_m / dy_m - 1e-9)) + 1
    return nx, ny


def map_estimate(
    length_m: float,
    half_width_m: float,
    dx_m: float,
    dy_m: float,
    n_speeds: int,
    n_coherences: int,
    n_nodes: int = 0,
    worst: bool = False,
) -> tuple[int, float, float]:
    """Rows, memory (bytes) and time (s) of a floor map (and its worst point).

    Parameters
    ----------
    length_m, half_width_m, dx_m, dy_m : float
        As for :func:`floor_grid`, m.
    n_speeds, n_coherences : int
        Speeds and coherence models.
    n_nodes : int
        Frequency nodes of :func:`floor_response` (0: the response is already computed).
    worst : bool
        Include :func:`worst_point`.

    Returns
    -------
    (int, float, float)
        Rows of the table, bytes (:data:`MAP_BYTES_PER_ROW`) and seconds (one core, quiet
        machine: :data:`railride.budget.MAP_S_PER_ROW`, :data:`RESPONSE_S_PER_SPEED_NODE`,
        :data:`WORST_S_PER_SPEED`).
    """
    nx, ny = _grid_sizes(length_m, half_width_m, dx_m, dy_m)
    rows = nx * ny * n_speeds * n_coherences
    seconds = budget.MAP_S_PER_ROW * rows + RESPONSE_S_PER_SPEED_NODE * n_speeds * n_nodes
    if worst:
        seconds += WORST_S_PER_SPEED * n_speeds * n_coherences
    return rows, float(MAP_BYTES_PER_ROW * rows), seconds


def _refine(fr: FloorResponse, coh: str, iv: int, box, tol_m: float, n: int = 9):
    """Maximise the mean square in ``box = (x0, x1, y0, y1)`` by shrinking n x n grids."""
    x0, x1, y0, y1 = box
    best = (-np.inf, x0, y0)
    while True:
        xs, ys = np.linspace(x0, x1, n), np.linspace(y0, y1, n)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        ms = fr.mean_square_at(coh, iv, gx, gy)  # this speed only (all speeds: O(Nv^2) overall)
        k = int(np.argmax(ms))
        best = max(best, (float(ms[k]), float(gx.ravel()[k]), float(gy.ravel()[k])))
        hx, hy = (x1 - x0) / (n - 1), (y1 - y0) / (n - 1)
        if max(hx, hy) <= tol_m:
            return best
        _, bx, by = best
        x0, x1 = max(bx - hx, box[0]), min(bx + hx, box[1])
        y0, y1 = max(by - hy, box[2]), min(by + hy, box[3])


def worst_point(
    fr: FloorResponse,
    half_width_m: float,
    coarse_m: float = COARSE_M,
    tol_m: float = 0.01,
    candidates: int = 4,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """The highest ride index on the floor for every speed and coherence model.

    A coarse grid (``coarse_m`` steps) over ``0 <= x <= L``, ``|y| <= half_width_m`` gives the
    local maxima; the best ``candidates`` of them are each refined by shrinking 9 x 9 grids
    inside their neighbouring coarse cells until the step is at most ``tol_m``, so the point is
    located to ``tol_m`` and its index is the maximum to the index's flatness there.

    Parameters
    ----------
    fr : FloorResponse
        The floor's quadratic form (:func:`floor_response`).
    half_width_m : float
        Floor half-width, m.
    coarse_m : float
        Step of the coarse grid, m (widened to ``tol_m`` when that is larger).
    tol_m : float
        Location tolerance, m (> 0).
    candidates : int
        Local maxima refined.
    progress : callable(done, total), optional
        Called after every speed and coherence model (:mod:`railride.progress`).

    Returns
    -------
    DataFrame
        ``coherence, v_m_s, v_kmh, x_m, y_m, index, definition``.

    Raises
    ------
    ParameterError
        For ``tol_m`` out of range, a half-width beyond the car's (or a bad grid,
        :func:`floor_grid`).
    railride.budget.ResourceError
        For more speeds x coherence models than the time limit allows.
    """
    length = fr.model.vehicle.L
    half_width_m = check_half_width(fr.model, "half_width_m", half_width_m)
    if not (isinstance(tol_m, (int, float)) and np.isfinite(tol_m) and tol_m > 0):
        raise ParameterError(f"tol_m = {tol_m!r}: expected a location tolerance > 0 m")
    coarse_m = max(coarse_m, tol_m)
    xs, ys = floor_grid(length, half_width_m, coarse_m, coarse_m)
    n_cases = fr.speeds_m_s.size * len(fr.moments)
    budget.check(
        f"worst_point: {fr.speeds_m_s.size} speeds x {len(fr.moments)} coherence models",
        0.0,
        WORST_S_PER_SPEED * n_cases,
    )
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    coarse = fr.mean_square(gx, gy)
    d = DEFINITIONS[fr.definition]
    hx, hy = xs[1] - xs[0], ys[1] - ys[0]
    rows = []
    for coh, ms_all in coarse.items():
        for iv, v in enumerate(fr.speeds_m_s):
            ms = ms_all[iv].reshape(gx.shape)
            pad = np.pad(ms, 1, constant_values=-np.inf)
            neigh = np.max(
                [
                    pad[1 + a : pad.shape[0] - 1 + a, 1 + b : pad.shape[1] - 1 + b]
                    for a in (-1, 0, 1)
                    for b in (-1, 0, 1)
                    if (a, b) != (0, 0)
                ],
                axis=0,
            )
            peaks = np.flatnonzero((ms >= neigh).ravel())
            peaks = peaks[np.argsort(ms.ravel()[peaks])[::-1][:candidates]]
            best = (-np.inf, 0.0, 0.0)
            for k in peaks:
                cx, cy = gx.ravel()[k], gy.ravel()[k]
                box = (
                    max(cx - hx, 0.0),
                    min(cx + hx, length),
                    max(cy - hy, -half_width_m),
                    min(cy + hy, half_width_m),
                )
                best = max(best, _refine(fr, coh, iv, box, tol_m))
            ms_best, x, y = best
            rows.append((coh, v, v * KMH_PER_M_S, x, y, float(d.from_mean_square(ms_best))))
            if progress is not None:
                progress(len(rows), n_cases)
    import pandas as pd  # here: a map refused for its size never needs pandas

    out = pd.DataFrame(rows, columns=["coherence", "v_m_s", "v_kmh", "x_m", "y_m", "index"])
    out["definition"] = fr.definition
    return out


def floor_map(
    fr: FloorResponse, half_width_m: float, dx_m: float = 0.25, dy_m: float = 0.25
) -> pd.DataFrame:
    """The ride index on a floor grid.

    Parameters
    ----------
    fr : FloorResponse
        The floor's quadratic form (:func:`floor_response`).
    half_width_m : float
        Floor half-width, m (``|y| <= half_width_m``).
    dx_m, dy_m : float
        Largest grid steps, m (both ends of each axis are nodes).

    Returns
    -------
    DataFrame
        ``coherence, v_m_s, v_kmh, x_m, y_m, index, definition``.

    Raises
    ------
    ParameterError
        For a half-width beyond the car's or a bad step (:func:`floor_grid`).
    railride.budget.ResourceError
        For a table above the memory or time limit (:func:`map_estimate`), before it is built.
    """
    half_width_m = check_half_width(fr.model, "half_width_m", half_width_m)
    floor_grid(1.0, 1.0, dx_m, dy_m)  # the steps' checks, before they size anything
    rows, nbytes, seconds = map_estimate(
        fr.model.vehicle.L, half_width_m, dx_m, dy_m, fr.speeds_m_s.size, len(fr.moments)
    )
    budget.check(
        f"dx_m = {dx_m:g}, dy_m = {dy_m:g}", nbytes, seconds, f"{rows:.4g} rows of the table"
    )
    xs, ys = floor_grid(fr.model.vehicle.L, half_width_m, dx_m, dy_m)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    values = fr.index(gx, gy)
    import pandas as pd

    frames = []
    for coh, idx in values.items():
        for iv, v in enumerate(fr.speeds_m_s):
            frames.append(
                pd.DataFrame(
                    {
                        "coherence": coh,
                        "v_m_s": v,
                        "v_kmh": v * KMH_PER_M_S,
                        "x_m": gx.ravel(),
                        "y_m": gy.ravel(),
                        "index": idx[iv],
                    }
                )
            )
    out = pd.concat(frames, ignore_index=True)
    out["definition"] = fr.definition
    return out

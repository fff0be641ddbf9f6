"""The explorer's floor map: a design's ride index over the whole floor at one speed.

The map is drawn on every design change, so it must cost a few milliseconds. The vertical
acceleration at (x, y) is linear in the model's coordinates, ``c(x, y) . q``
(:meth:`railride.model.Model.body_vector`); the transfer functions from each wheelset to every
coordinate (one :func:`railride.response.wheel_transfer` with identity rows of the car body's
coordinates, the only ones a floor point sees) combined with the
wheelset delays at the speed give ``G(f)``, one column per coordinate; a point's mean square
is the quadratic form of its row with the coordinates' weighted cross-spectral matrix
(:func:`floor_map`), the same integral as :func:`railride.response.output_psd` integrated
by the grid's quadrature, as :meth:`DesignResult.index` does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .. import track as trk
from ..model import Model
from ..parameters import Vehicle
from ..response import wheel_transfer
from ..ride import DEFINITIONS
from .engine import DesignResult, _spectrum

__all__ = ["MAP_NX", "MAP_NY", "floor_cells", "floor_map"]

#: Map cells along the car (x) and across it (y).
MAP_NX, MAP_NY = 41, 9


def floor_cells(vehicle: Vehicle, nx: int = MAP_NX, ny: int = MAP_NY) -> tuple:
    """The map's cell centres: ``nx`` values of x from 0 to L, ``ny`` of y across the floor.

    Parameters
    ----------
    vehicle : Vehicle
        The car (its length ``L`` and floor ``width``, m).
    nx, ny : int
        Cells along and across the car (>= 2).

    Returns
    -------
    (ndarray, ndarray, float, float)
        ``x_m`` (nx,), ``y_m`` (ny,) in m, and the cell width and height, m.

    Raises
    ------
    ValueError
        For fewer than 2 cells either way.
    """
    if nx < 2 or ny < 2:
        raise ValueError(f"nx, ny = {nx!r}, {ny!r}: expected at least 2 cells each way")
    x = np.linspace(0.0, vehicle.L, nx)
    y = np.linspace(-0.5 * vehicle.width, 0.5 * vehicle.width, ny)
    return x, y, float(x[1] - x[0]), float(y[1] - y[0])


def floor_map(
    result: DesignResult,
    body: str,
    v_m_s: float,
    coherence: str,
    x_m: ArrayLike,
    y_m: ArrayLike,
) -> np.ndarray:
    """The ride index (the result's definition) at every (x, y) of a grid, at one speed.

    The mean square at a point with output row ``c`` is ``c^T Re(A) c`` with the
    coordinates' weighted cross-spectral matrix ``A = sum_i w_i (S_c,i G_c,i^H G_c,i +
    S_d,i G_d,i^H G_d,i)`` (quadrature weights times the index's weighting w_i, rail
    components S, delayed wheelset sums G at node i): ``A`` costs one product over the
    frequencies, each point two small ones.

    Parameters
    ----------
    result : DesignResult
        An evaluated design (:meth:`Explorer.evaluate`).
    body : {"flexible", "rigid"}
        Car-body variant.
    v_m_s : float
        Speed, m/s.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.
    x_m, y_m : array_like
        Positions along the car (from its rear end) and across it (to the right), m.

    Returns
    -------
    ndarray (len(y_m), len(x_m))
        The index in the definition's unit; equal, at a floor point, to the point's
        :meth:`DesignResult.index` at that speed (the same quadrature, to round-off).
    """
    b = result.bodies[body]
    model, f = b.model, b.grid.f_hz
    xs, ys = np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float)
    rows = _rows(model, xs, ys)  # (n_points, n_dof)
    used = np.flatnonzero(np.any(rows != 0.0, axis=0))  # the car body's coordinates only
    wt = _coordinate_transfer(result, body, used)
    tau = trk.delays(wt.wheel_x_m, v_m_s)
    phase = np.exp(-1j * (2.0 * np.pi * f)[:, None] * tau[None, :])  # (Nf, Nw)
    n = trk.spatial_frequency(f, v_m_s)
    s_common, s_diff = trk.rail_components(_spectrum(result.spectrum), n, coherence)
    w = b.grid.weights * b.index_weight
    a = np.zeros((used.size, used.size))
    for transfer, s in ((wt.common, s_common), (wt.diff, s_diff)):
        g = np.einsum("fdw,fw->fd", transfer, phase)  # (Nf, n_used)
        a += (g.conj().T @ (g * (w * trk.temporal_psd(s, v_m_s))[:, None])).real
    c = rows[:, used]
    ms = np.einsum("pi,ij,pj->p", c, a, c)
    index = DEFINITIONS[result.definition].from_mean_square(np.maximum(ms, 0.0))
    return index.reshape(ys.size, xs.size)


_TRANSFER: dict = {}


def _coordinate_transfer(result: DesignResult, body: str, used: np.ndarray):
    """The wheel transfer of the car-body coordinates ``used`` (identity rows), kept for the
    last designs: a change of speed or coherence model only re-weights it (the result is
    frozen; it is the key, by identity)."""
    key = (id(result), body, used.tobytes())
    hit = _TRANSFER.get(key)
    if hit is None or hit[0] is not result:
        if len(_TRANSFER) >= 4:
            _TRANSFER.clear()
        b = result.bodies[body]
        eye = np.eye(b.model.n_dof)
        hit = (result, wheel_transfer(b.model, b.grid.f_hz, {str(k): eye[k] for k in used}))
        _TRANSFER[key] = hit
    return hit[1]


_ROWS: dict = {}


def _rows(model: Model, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """The output rows of the grid's points, kept per geometry: they depend on the car's
    length, centre, width and mode shapes only, which the explorer's sliders leave alone."""
    v = model.vehicle
    ms = v.mode_set
    key = (
        v.L,
        v.Lc,
        v.width,
        model.n_bending,
        model.n_torsion,
        model.n_tabulated,
        model.n_dof,
        None if ms is None else (ms.shapes.tobytes(), ms.node_xy_m.tobytes()),
        xs.tobytes(),
        ys.tobytes(),
    )
    if key not in _ROWS:
        if len(_ROWS) >= 8:
            _ROWS.clear()
        _ROWS[key] = np.array([model.body_vector(x, y) for y in ys for x in xs])
    return _ROWS[key]

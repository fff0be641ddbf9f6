"""Whether a cached grid still serves a design: :func:`resolution_ratio`, how much coarser than
a fresh grid it is around the design's lightly damped poles, against :data:`RESOLUTION_LIMIT`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..grid import FrequencyGrid

__all__ = ["RESOLUTION_LIMIT", "ZETA_LIMIT", "resolution_ratio"]

#: Largest :func:`resolution_ratio` of a cached grid for a design still to be served by it.
#: Measured (benchmarks/README.md, explorer section): designs at ratio <= 3 agree with their own
#: ``ride_grid`` to <= 1.2e-11 relative; a first bending moved 0.46 Hz (ratio 5.5) costs 1e-10,
#: a second bending moved 0.18 Hz (ratio 7.9) 5e-8.
RESOLUTION_LIMIT = 3.0

#: Poles more damped than this are not refined by :func:`railride.grid.peak_grid` (its default).
ZETA_LIMIT = 0.3


def resolution_ratio(
    grid: FrequencyGrid, poles: ArrayLike, zeta_limit: float = ZETA_LIMIT
) -> float:
    """How much coarser than a fresh grid ``grid`` is around the given poles (dimensionless).

    :func:`railride.grid.peak_grid` places panel edges at ``f_k`` and ``f_k +- gamma_k 2^j``
    around every lightly damped pole (``gamma_k = zeta_k f_k``, Hz), so a panel at distance
    ``d`` from the pole is about ``max(gamma_k / 4, d)`` wide. The ratio is the largest
    ``width / max(gamma_k / 4, d)`` over the panels within ``64 gamma_k`` of each pole with
    ``zeta < zeta_limit`` inside the grid's band: about 1-1.4 on the grid built for these
    poles, growing as a pole moves away from its refined zone.

    Parameters
    ----------
    grid : FrequencyGrid
        A Gauss-Legendre panel grid with ``edges_hz``.
    poles : array_like of complex
        Continuous-time poles, 1/s (``PoleResidue.from_model(model).poles``).
    zeta_limit : float
        Poles at or above this damping ratio (dimensionless) need no refinement.

    Returns
    -------
    float
        ``inf`` when the grid has no panel edges (its resolution is unknown).
    """
    if grid.edges_hz is None or len(grid.edges_hz) < 2:
        return math.inf
    e = np.asarray(grid.edges_hz, dtype=float)
    lo, hi = e[:-1], e[1:]
    width = hi - lo
    worst = 0.0
    for lam in np.asarray(poles, dtype=complex).ravel():
        if not np.isfinite(lam) or lam.imag <= 0:
            continue
        f_k = abs(lam) / (2.0 * np.pi)
        zeta = -lam.real / abs(lam)
        if zeta >= zeta_limit or not e[0] < f_k < e[-1]:
            continue
        gamma = max(zeta, 1e-12) * f_k
        d = np.maximum(0.0, np.maximum(lo - f_k, f_k - hi))
        near = d < 64.0 * gamma
        worst = max(worst, float(np.max(width[near] / np.maximum(gamma / 4.0, d[near]))))
    return worst

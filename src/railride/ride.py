"""Ride quality against speed: the paper's index and the standard indices, for many speeds.

The paper (Sec. 4.2-4.3) calls its index "the integral of the PSD of the vertical acceleration
... for the frequency range of 4 Hz and 20 Hz [EN 12299]" and quotes it in m/s^2. Every
candidate reading is a named definition here; ``docs/errata.md`` (E8) records which one the
paper's numbers support. Each definition is a frequency weight ``|W(f)|^2`` (with band limits)
applied to the acceleration PSD, and a map from the mean square to the index:

* ``"band_rms_4_20"``: sqrt(int_4^20 S df), m/s^2 (the text, read as an r.m.s.).
* ``"band_ms_4_20"``: int_4^20 S df, (m/s^2)^2 (the text read literally; unit as printed is wrong).
* ``"wb_rms"``: sqrt(int |Wb|^2 S df) over 0.4-100 Hz, m/s^2 (EN 12299 Wb): the paper's
  index (:data:`PAPER_DEFINITION`; the candidates' numbers are in ``docs/errata.md`` E8).
* ``"wb_rms_4_20"``: the same restricted to 4-20 Hz.
* ``"nmvz"``: EN 12299 vertical mean comfort ``6 a_zp95^Wb`` with ``a_zp95 = a_rms`` (the
  simulation-paper shortcut; dimensionless). The PSD-based Gaussian p95 factor is available in
  :func:`railride.comfort.n_mvz_from_psd`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from . import comfort
from ._checks import check_number
from .frf import PoleResidue, check_model
from .grid import MAX_NODES, FrequencyGrid, oscillation_limit, peak_grid
from .model import Model
from .parameters import FloorPoint
from .response import (
    DELAY_RTOL,
    MAX_SPEED_M_S,
    SpeedKernel,
    band_integrals_by_coherence,
    check_speeds,
    wheel_transfer,
)
from .track import TrackSpectrum
from .units import KMH_PER_M_S

if TYPE_CHECKING:
    import pandas as pd


__all__ = [
    "DEFINITIONS",
    "MAX_SPEED_M_S",
    "PAPER_DEFINITION",
    "RideIndex",
    "band_limits_hz",
    "check_speeds",
    "frequency_grid",
    "ride_grid",
    "ride_index_weight",
    "ride_sweep",
    "speed_grid",
]


@dataclass(frozen=True)
class RideIndex:
    """A ride-index definition: band, weighting, and how the mean square maps to the index.

    Attributes
    ----------
    name : str
        Key in :data:`DEFINITIONS`, e.g. ``"wb_rms"``.
    band_hz : (float, float)
        Integration band, Hz.
    weighting : str or None
        Frequency weighting of :func:`railride.comfort.weighting` (``"Wb"``), or None.
    variant : str or None
        Wb constants (``"iso8041"``, ``"en12299"``), or None.
    transform : {"sqrt", "identity", "nmv"}
        Index from the mean square ms: ``sqrt(ms)`` (an r.m.s.), ``ms`` itself, or
        ``6 sqrt(ms)`` (N_MV-like).
    unit : str
        The index's unit (``"m/s^2"``, ``"(m/s^2)^2"``, ``"-"``).
    description : str
        One line for tables and legends.
    """

    name: str
    band_hz: tuple[float, float]
    weighting: str | None
    variant: str | None
    transform: str  # "sqrt", "identity", "nmv"
    unit: str
    description: str

    def from_mean_square(self, ms: ArrayLike) -> np.ndarray:
        """The index from the weighted, band-limited mean square.

        Parameters
        ----------
        ms : array_like
            Mean square of the vertical acceleration, (m/s^2)^2.

        Returns
        -------
        ndarray
            The index, in :attr:`unit`.
        """
        ms = np.asarray(ms, dtype=float)
        if self.transform == "sqrt":
            return np.sqrt(ms)
        if self.transform == "identity":
            return ms
        return 6.0 * np.sqrt(ms)


DEFINITIONS: dict[str, RideIndex] = {
    d.name: d
    for d in (
        RideIndex(
            "band_rms_4_20",
            (4.0, 20.0),
            None,
            None,
            "sqrt",
            "m/s^2",
            "r.m.s. vertical acceleration, 4-20 Hz, unweighted",
        ),
        RideIndex(
            "band_ms_4_20",
            (4.0, 20.0),
            None,
            None,
            "identity",
            "(m/s^2)^2",
            "integral of the acceleration PSD, 4-20 Hz",
        ),
        RideIndex(
            "wb_rms",
            (0.4, 100.0),
            "Wb",
            "en12299",
            "sqrt",
            "m/s^2",
            "Wb-weighted r.m.s. (EN 12299 constants), 0.4-100 Hz",
        ),
        RideIndex(
            "wb_rms_iso",
            (0.4, 100.0),
            "Wb",
            "iso8041",
            "sqrt",
            "m/s^2",
            "Wb-weighted r.m.s. (ISO 8041 constants), 0.4-100 Hz",
        ),
        RideIndex(
            "wb_rms_full",
            (0.1, 100.0),
            "Wb",
            "en12299",
            "sqrt",
            "m/s^2",
            "Wb-weighted r.m.s. (EN 12299 constants), 0.1-100 Hz (the workflow's whole ride band)",
        ),
        RideIndex(
            "wb_rms_4_20",
            (4.0, 20.0),
            "Wb",
            "en12299",
            "sqrt",
            "m/s^2",
            "Wb-weighted r.m.s. (EN 12299 constants), 4-20 Hz",
        ),
        RideIndex(
            "nmvz",
            (0.4, 100.0),
            "Wb",
            "en12299",
            "nmv",
            "-",
            "EN 12299 vertical mean comfort 6 a_zp95 with a_zp95 = a_rms",
        ),
    )
}


#: The definition that reproduces the paper's quoted indices (docs/errata.md E8): the
#: EN 12299 Wb-weighted r.m.s. vertical acceleration in m/s^2.
PAPER_DEFINITION = "wb_rms"


def _definition(name: str) -> RideIndex:
    try:
        return DEFINITIONS[name]
    except KeyError:
        raise ValueError(
            f"ride index definition = {name!r}: expected one of {sorted(DEFINITIONS)}"
        ) from None


def ride_index_weight(name: str, f_hz: ArrayLike) -> np.ndarray:
    """``|W(f)|^2`` times the band indicator of a definition.

    Parameters
    ----------
    name : str
        Key of :data:`DEFINITIONS`.
    f_hz : array_like
        Frequencies, Hz.

    Returns
    -------
    ndarray
        The weight (dimensionless, >= 0), shape of ``f_hz``.
    """
    d = _definition(name)
    f = np.asarray(f_hz, dtype=float)
    w = ((f >= d.band_hz[0]) & (f <= d.band_hz[1])).astype(float)
    if d.weighting is not None:
        w = w * np.abs(comfort.weighting(d.weighting, f, variant=d.variant)) ** 2
    return w


def band_limits_hz() -> list[float]:
    """Every definition's band limits, sorted: the panel edges a ride grid needs.

    Returns
    -------
    list of float
        The limits, Hz.
    """
    return sorted({b for d in DEFINITIONS.values() for b in d.band_hz})


def ride_grid(
    model: Model,
    f_min: float = 0.1,
    f_max: float = 100.0,
    v_min_m_s: float | None = None,
    delay_rtol: float = DELAY_RTOL,
    **kw: Any,
) -> FrequencyGrid:
    """Peak-resolving grid for ride indices.

    Refined at the model's poles, with every definition's band limits as panel edges, and
    panels narrow enough for the wheelset-delay oscillations at the slowest speed.

    Parameters
    ----------
    model : Model
        The vehicle model whose poles refine the grid and whose wheelset span sets the delays.
    f_min, f_max : float
        Band, Hz (must cover the ride-index definitions' bands: 0.1-100 Hz does).
    v_min_m_s : float, optional
        Slowest speed the grid will serve, m/s (> 0). The widest panel is then at most
        ``oscillation_limit(delay_rtol, order) * v_min / dx_max`` Hz
        (:func:`railride.grid.oscillation_limit`, dx_max the largest wheelset distance, m);
        without it, ``max_panel_hz`` (default 0.5 Hz) decides, which with order 8 serves
        speeds down to 5.6 m/s for the 20 m of the series-100 car.
    delay_rtol : float
        Relative error bound for the delay oscillations (:data:`railride.response.DELAY_RTOL`).
    **kw
        Options of :func:`railride.grid.peak_grid` (``order``, ``max_panel_hz``, ...).

    Returns
    -------
    FrequencyGrid
        Gauss-Legendre panels refined at the model's poles (:func:`railride.grid.peak_grid`).

    Raises
    ------
    TypeError
        If a band limit is not a number.
    ValueError
        For ``delay_rtol`` outside (0, 1) or a slowest speed that needs more than
        :data:`railride.grid.MAX_NODES` frequencies.
    """
    check_model(model)
    for name, value in (("f_min", f_min), ("f_max", f_max)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise TypeError(f"{name} = {value!r}: expected a frequency in Hz (a number)")
    edges = band_limits_hz()
    if not (isinstance(delay_rtol, (int, float)) and 0 < delay_rtol < 1):
        raise ValueError(f"delay_rtol = {delay_rtol!r}: expected 0 < delay_rtol < 1")
    if v_min_m_s is not None:
        v_min = check_number("v_min_m_s", v_min_m_s, 0.0, MAX_SPEED_M_S, "m/s", open_lo=True)
        x = np.asarray(model.vehicle.wheelset_x, dtype=float)
        periods = oscillation_limit(delay_rtol, "gauss-legendre", kw.get("order", 8))
        limit = periods * v_min / float(x.max() - x.min())
        kw["max_panel_hz"] = min(kw.get("max_panel_hz", 0.5), limit)
        n_estimate = kw.get("order", 8) * (f_max - f_min) / kw["max_panel_hz"]
        if n_estimate > MAX_NODES:
            raise ValueError(
                f"v_min_m_s = {v_min_m_s!r}: the wheelset delays at this speed need panels of {limit:.3g} Hz, "
                f"about {n_estimate:.3g} frequencies on ({f_min:g}, {f_max:g}) Hz, more than {MAX_NODES:,}; "
                f"a frequency-domain sweep this slow wants a narrower band"
            )
    return peak_grid(f_min, f_max, PoleResidue.from_model(model).poles, breakpoints=edges, **kw)


def ride_sweep(
    model: Model,
    grid: FrequencyGrid,
    points: dict,
    spectrum: TrackSpectrum,
    speeds_m_s: ArrayLike,
    coherence: str | Sequence[str] = "partial",
    definition: str = PAPER_DEFINITION,
    parts: Iterable[str] | None = None,
    *,
    kernel: SpeedKernel | None = None,
) -> pd.DataFrame:
    """Ride index at floor points for many speeds, one frequency response for all of them.

    Parameters
    ----------
    model : Model
        The vehicle model (rigid or flexible car body).
    grid : FrequencyGrid
        Must cover the definition's band and resolve the slowest speed: use
        ``ride_grid(model, v_min_m_s=min(speeds_m_s))``.
    points : dict of str to FloorPoint
        Named floor points (x, y in m, :func:`railride.parameters.load_points`).
    spectrum : TrackSpectrum
        Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
    speeds_m_s : array_like
        Speeds, m/s (0 < v <= :data:`MAX_SPEED_M_S`); with ``kernel``, the kernel's speeds.
    coherence : str or sequence of str
        Rail coherence model(s), "correlated", "uncorrelated", "partial"; several are computed
        together at little more than the cost of one.
    definition : str
        Key of :data:`DEFINITIONS`.
    parts : iterable of str, optional
        Contributions to the vertical motion (see :meth:`Model.body_vector`); default all.
    kernel : SpeedKernel, optional
        The speed-dependent factor of the contraction for this grid, spectrum and speeds
        (:meth:`railride.response.SpeedKernel.build` with ``cache_mib``): designs evaluated on
        one grid then share it (a design study).

    Returns
    -------
    DataFrame
        Tidy: ``coherence, point, v_m_s, v_kmh, index, definition, unit``.

    Raises
    ------
    TypeError
        For a spectrum, points or model of the wrong type.
    ValueError
        For bad speeds, a kernel built for other speeds, or a grid that does not cover the
        definition's band or lacks its band limits as panel edges (use :func:`ride_grid`).
    """
    d = _definition(definition)
    check_model(model)
    _check_grid(grid)
    if not isinstance(spectrum, TrackSpectrum):
        raise TypeError(f"spectrum = {spectrum!r}: expected a railride.track.TrackSpectrum")
    if not isinstance(points, dict) or not points:
        raise TypeError(
            f"points = {points!r}: expected a non-empty dict of name -> FloorPoint "
            "(railride.parameters.load_points)"
        )
    for name, p in points.items():
        if not isinstance(p, FloorPoint):
            raise TypeError(f"points[{name!r}] = {p!r}: expected a railride.parameters.FloorPoint")
    speeds = check_speeds(speeds_m_s)
    if kernel is not None and not np.array_equal(kernel.speeds_m_s, speeds):
        raise ValueError(
            f"speeds_m_s: {speeds.size} speeds differ from the kernel's {kernel.speeds_m_s.size}; "
            "build the kernel with these speeds"
        )
    if not grid.covers(*d.band_hz):
        raise ValueError(
            f"grid band = {grid.band_hz} Hz: must cover the band {d.band_hz} Hz of {definition!r} (use ride_grid)"
        )
    for (
        limit
    ) in d.band_hz:  # a jump of the weight inside a panel costs ~1e-3 (benchmarks/README.md)
        if not grid.has_edge(limit):
            raise ValueError(
                f"grid: the band limit {limit:g} Hz of {definition!r} is not a panel edge of this "
                f"{grid.rule} grid, so the quadrature integrates a jump; build the grid with ride_grid, "
                f"peak_grid(..., breakpoints=[{limit:g}]), or a uniform grid on exactly {d.band_hz} Hz"
            )
    kw = {} if parts is None else {"parts": parts}
    outputs = {name: model.body_vector(p.x_m, p.y_m, **kw) for name, p in points.items()}
    wt = wheel_transfer(model, grid.f_hz, outputs)
    ms = band_integrals_by_coherence(
        wt,
        grid,
        spectrum,
        speeds,
        coherence,
        weight=ride_index_weight(definition, grid.f_hz),
        kernel=kernel,
    )
    # tidy frame, rows ordered (coherence, point, speed)
    names = list(outputs)
    nv, npt, nc = speeds.size, len(names), len(ms)
    values = np.stack([d.from_mean_square(m) for m in ms.values()])  # (nc, nv, npt)
    v_col = np.tile(speeds, nc * npt)
    import pandas as pd  # here: a command refusing a size before the sweep never needs it

    return pd.DataFrame(
        {
            "coherence": np.repeat(np.array(list(ms), dtype=object), npt * nv),
            "point": np.tile(np.repeat(np.array(names, dtype=object), nv), nc),
            "v_m_s": v_col,
            "v_kmh": v_col * KMH_PER_M_S,
            "index": values.transpose(0, 2, 1).ravel(),
            "definition": definition,
            "unit": d.unit,
        }
    )


def _check_grid(grid) -> None:
    if not isinstance(grid, FrequencyGrid):
        raise TypeError(
            f"grid = {grid!r}: expected a railride.grid.FrequencyGrid (ride_grid, peak_grid)"
        )


def frequency_grid(
    models: Iterable[Model], f_min_hz: float, f_max_hz: float, **options: Any
) -> FrequencyGrid:
    """A :func:`~railride.grid.peak_grid` refined around the poles of all ``models``.

    Every ride-index band limit is a panel edge.

    Parameters
    ----------
    models : iterable of Model
        The models whose poles refine the grid.
    f_min_hz, f_max_hz : float
        Band, Hz.
    **options : object
        Further options of :func:`railride.grid.peak_grid` (``max_panel_hz``, ``order``, ...).

    Returns
    -------
    FrequencyGrid
    """
    poles = np.concatenate([PoleResidue.from_model(m).poles for m in models])
    # every ride-index band limit is a panel edge (a jump inside a Gauss panel costs ~1e-3)
    return peak_grid(f_min_hz, f_max_hz, poles, breakpoints=band_limits_hz(), **options)


def speed_grid(
    min_m_s: float, max_m_s: float, step_m_s: float, include_m_s: Sequence[float] = ()
) -> np.ndarray:
    """Speeds ``min, min + step, ..., max`` plus ``include_m_s``, sorted and unique.

    The grid points are ``min + k * step`` (no accumulated round-off), so with a step that
    divides ``x - min`` a speed ``x`` such as 83 m/s (298.8 km/h) is hit exactly.

    Parameters
    ----------
    min_m_s, max_m_s : float
        First and last speed, m/s (0 < min < max).
    step_m_s : float
        Step, m/s (> 0).
    include_m_s : sequence of float
        Further speeds, m/s (> 0), e.g. a speed the paper quotes.

    Returns
    -------
    ndarray
        The speeds, m/s, increasing.

    Raises
    ------
    ValueError
        For a bad range or step, or included speeds that are not finite and > 0.
    """
    if not (0 < min_m_s < max_m_s and step_m_s > 0):
        raise ValueError(
            f"speeds = ({min_m_s!r}, {max_m_s!r}, step {step_m_s!r}) m/s: expected 0 < min < max, step > 0"
        )
    n = int(np.floor((max_m_s - min_m_s) / step_m_s + 1e-9)) + 1
    v = min_m_s + step_m_s * np.arange(n)
    extra = np.asarray(list(include_m_s), dtype=float)
    if extra.size and (np.any(extra <= 0) or not np.all(np.isfinite(extra))):
        raise ValueError(f"include_m_s = {list(include_m_s)!r}: expected finite speeds > 0")
    return np.unique(np.concatenate([v, extra]))

"""The time-domain simulator checked against the frequency-domain chain (Fig. 16).

Two comparisons, each a tidy DataFrame:

* :func:`psd_check`: the Welch PSD of one simulated Gaussian record against the analytic
  output PSD (:func:`railride.response.output_psd`) with its 95 % chi-square band (a Welch
  estimate of K non-overlapping segments is distributed as S chi^2_{2K} / 2K);
* :func:`index_check`: the Wb-weighted r.m.s. of records at some speeds, with the standard
  error that the record length implies (:func:`railride.simulate.ms_variance_gaussian`),
  against the frequency-domain ride index (:func:`railride.ride.ride_sweep`) on a speed grid.

SI inside (speeds in m/s, frequencies in Hz); the frames carry speeds in km/h as well, for
plots (:func:`railride.plots.time_domain_check`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from . import comfort, simulate
from . import track as trk
from .model import Model
from .parameters import FloorPoint
from .response import output_psd, wheel_transfer
from .ride import ride_grid, ride_sweep
from .units import m_s_to_kmh

__all__ = ["PSD_COLUMN", "index_check", "psd_check"]

#: Column of the PSD values, (m/s^2)^2/Hz.
PSD_COLUMN = "psd_m2_s4_per_hz"

#: Step of the fine frequency grid of the records' standard errors, Hz.
SE_STEP_HZ = 0.002


def _rows(model: Model, points: Mapping[str, FloorPoint]) -> dict[str, np.ndarray]:
    return {k: model.body_vector(p.x_m, p.y_m) for k, p in points.items()}


def psd_check(
    model: Model,
    spectrum: trk.TrackSpectrum,
    points: Mapping[str, FloorPoint],
    v_m_s: float,
    record_s: float,
    segment_s: float,
    band_hz: tuple[float, float],
    f_max_hz: float,
    seed: int = 0,
    coherence: str = "partial",
) -> pd.DataFrame:
    """Welch PSD of one Gaussian record against the analytic PSD and its 95 % band.

    Parameters
    ----------
    model : Model
        The vehicle model.
    spectrum : TrackSpectrum
        Track irregularity spectra.
    points : mapping of str to FloorPoint
        Floor points (positions in m).
    v_m_s : float
        Speed, m/s.
    record_s : float
        Record length, s.
    segment_s : float
        Welch segment length, s (non-overlapping Hann segments).
    band_hz : (float, float)
        Frequency band of the synthesised track, Hz.
    f_max_hz : float
        Highest frequency kept in the frame, Hz.
    seed : int
        Seed of the track record.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.

    Returns
    -------
    DataFrame
        Columns ``v_kmh, point, source, f_hz, psd_m2_s4_per_hz, n_segments``; ``source`` is
        ``welch``, ``analytic``, ``analytic_lo95`` or ``analytic_hi95`` (PSD in
        (m/s^2)^2/Hz).
    """
    # the chi-square quantiles through scipy.special (scipy.stats.chi2.ppf is 2 gammaincinv(df/2,
    # p), the same numbers): importing scipy.stats took ~0.5 s, a tenth of Fig. 16's job
    from scipy.special import gammaincinv

    run = simulate.run_track(
        model,
        spectrum,
        v_m_s,
        points,
        record_s=record_s,
        seed=seed,
        coherence=coherence,
        band_hz=band_hz,
        method="gaussian",
    )
    f, welch, k = simulate.welch_psd(run, segment_s)
    keep = (f >= band_hz[0]) & (f <= f_max_hz)
    f = f[keep]
    analytic = output_psd(
        wheel_transfer(model, f, _rows(model, points)), spectrum, v_m_s, coherence
    )
    lo, hi = 2 * gammaincinv(2 * k / 2, np.array([0.025, 0.975])) / (2 * k)
    frames = []
    for j, name in enumerate(points):
        for source, values in (
            ("welch", welch[keep, j]),
            ("analytic", analytic[:, j]),
            ("analytic_lo95", lo * analytic[:, j]),
            ("analytic_hi95", hi * analytic[:, j]),
        ):
            frames.append(
                pd.DataFrame({"point": name, "source": source, "f_hz": f, PSD_COLUMN: values})
            )
    psd = pd.concat(frames, ignore_index=True)
    psd.insert(0, "v_kmh", m_s_to_kmh(v_m_s))
    psd["n_segments"] = k
    return psd


def _record_rows(
    model: Model,
    spectrum: trk.TrackSpectrum,
    points: Mapping[str, FloorPoint],
    speeds_m_s: np.ndarray,
    record_s: float,
    band_hz: tuple[float, float],
    seed: int,
    coherence: str,
) -> list[dict]:
    """Wb r.m.s. of one record per speed and its standard error, one row per point."""
    n = round((band_hz[1] - band_hz[0]) / SE_STEP_HZ) + 1
    fine = np.linspace(band_hz[0], band_hz[1], n)
    wt = wheel_transfer(model, fine, _rows(model, points))
    w2 = np.abs(comfort.weighting("Wb", fine, "en12299")) ** 2
    rows = []
    for v in speeds_m_s:
        r = simulate.run_track(
            model,
            spectrum,
            float(v),
            points,
            record_s=record_s,
            seed=seed,
            coherence=coherence,
            band_hz=band_hz,
            method="gaussian",
        )
        td = simulate.comfort_time(r)
        g = w2[:, None] * output_psd(wt, spectrum, float(v), coherence)
        ms = np.trapezoid(g, fine, axis=0)
        rel = 0.5 * np.sqrt(simulate.ms_variance_gaussian(fine, g, r.record_s)) / ms
        for j, name in enumerate(points):
            rows.append(
                {
                    "point": name,
                    "v_kmh": m_s_to_kmh(float(v)),
                    "source": "time_domain",
                    "index": td.wb_rms[j],
                    "se": rel[j] * np.sqrt(ms[j]),
                    "record_s": r.record_s,
                }
            )
    return rows


def _curve_speeds(speeds: np.ndarray, step: float) -> np.ndarray:
    """The curve's speed grid from the slowest to the fastest record, each record's speed on
    it exactly (a grid node within round-off of one is replaced by it)."""
    n = int(np.floor((speeds.max() - speeds.min()) / step + 1e-9))
    grid = speeds.min() + step * np.arange(n + 1)
    near = np.isclose(grid[:, None], speeds[None, :], rtol=1e-9, atol=0.0).any(axis=1)
    return np.union1d(grid[~near], speeds)


def index_check(
    model: Model,
    spectrum: trk.TrackSpectrum,
    points: Mapping[str, FloorPoint],
    speeds_m_s: Sequence[float],
    curve_step_m_s: float,
    record_s: float,
    band_hz: tuple[float, float],
    seed: int = 0,
    coherence: str = "partial",
) -> pd.DataFrame:
    """Wb r.m.s. of records against speed, with standard errors, and the frequency-domain curve.

    Parameters
    ----------
    model : Model
        The vehicle model.
    spectrum : TrackSpectrum
        Track irregularity spectra.
    points : mapping of str to FloorPoint
        Floor points (positions in m).
    speeds_m_s : sequence of float
        Speeds of the records, m/s.
    curve_step_m_s : float
        Step of the frequency-domain curve's speed grid, m/s (from the slowest to the fastest
        record, the records' speeds included).
    record_s : float
        Record length, s.
    band_hz : (float, float)
        Frequency band of the synthesised track, Hz.
    seed : int
        Seed of every record.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.

    Returns
    -------
    DataFrame
        Columns ``point, v_kmh, source, index, se, record_s`` (index and its standard error
        ``se`` in m/s^2; ``source`` ``time_domain`` or ``frequency_domain``, whose ``se`` is 0
        and ``record_s`` NaN).
    """
    speeds = np.asarray(speeds_m_s, dtype=float)
    curve = _curve_speeds(speeds, curve_step_m_s)
    grid = ride_grid(model, v_min_m_s=float(curve.min()))
    fd = ride_sweep(model, grid, dict(points), spectrum, curve, coherence, "wb_rms")
    td = _record_rows(model, spectrum, points, speeds, record_s, band_hz, seed, coherence)
    return pd.concat(
        [
            pd.DataFrame(td),
            fd.assign(source="frequency_domain", se=0.0, record_s=np.nan)[
                ["point", "v_kmh", "source", "index", "se", "record_s"]
            ],
        ],
        ignore_index=True,
    )

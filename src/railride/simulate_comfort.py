"""EN 12299 from the records of :mod:`railride.simulate`, and the random error of a record.

EN 12299 from the records
-------------------------
The weighting filters are the causal digital filters of :func:`railride.comfort.weight_signal`
(as the standard evaluates measurements). On a periodic record they are run over the record
preceded by its own last ``settle`` seconds (the periodic history), and those are dropped, so
the weighted record is in steady state from its first sample: ``settle`` is the time in which
the slowest pole of the digital weighting decays by 1e-9 (11.7 s for Wb: the 0.4 Hz high-pass).
From the weighted record: r.m.s., the 5 s block r.m.s. values and their 95th percentile, the
vertical part of N_MV (``6 a_zp95``), the continuous comfort Cc(t) (running 5 s r.m.s.) and
Sperling's Wz (:func:`comfort_time`); :func:`comfort_psd` gives the same numbers from a PSD and
:func:`comfort_table` puts both side by side.

Random error of a record
------------------------
For a stationary Gaussian record of length T, the mean square of a (weighted) output with
one-sided PSD G has variance ``(1/T) int G^2 df`` (Bendat & Piersol, Random Data, ch. 8);
:func:`ms_variance_gaussian`. A random-phase synthesis (``method="random_phase"``) over exactly
one period has deterministic line amplitudes: an output driven by one random-phase process
has a mean square equal to the sum over its lines for every seed, and an output
``y = y_a + y_b`` of two independent random-phase processes (the two rails, or Zv and Zc) has
only the cross terms ``|Y_a||Y_b| cos(theta_k)`` random, hence variance ``(2/T) int G_a G_b df``
(:func:`ms_variance_random_phase`), at most half the Gaussian value.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from . import comfort
from ._checks import check_number

if TYPE_CHECKING:
    import pandas as pd

    from .simulate import TrackRun

__all__ = [
    "DEFAULT_BAND_HZ",
    "SETTLE_TOL",
    "comfort_psd",
    "comfort_table",
    "comfort_time",
    "continuous_comfort",
    "ms_variance_gaussian",
    "ms_variance_random_phase",
    "weighted_steady",
    "welch_psd",
]

#: Default band of the synthesised track (Hz at the train speed): the EN 12299 Wb band, the
#: band of the paper's ride index.
DEFAULT_BAND_HZ: tuple[float, float] = (0.4, 100.0)

#: Relative decay after which the weighting filter's own transient counts as gone.
SETTLE_TOL = 1e-9


def _positive(value: object, name: str, unit: str) -> float:
    return check_number(name, value, 0.0, unit=unit, open_lo=True)


# --------------------------------------------------------------------------- state space


def _check_band(band_hz) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band_hz)
    except (TypeError, ValueError):
        raise ValueError(f"band_hz = {band_hz!r}: expected (f_min, f_max) in Hz") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"band_hz = {band_hz!r}: expected 0 < f_min < f_max < inf (Hz)")
    return lo, hi


# --------------------------------------------------------------------------- EN 12299
def _settle_samples(name: str, fs_hz: float, variant: str | None, tol: float = SETTLE_TOL) -> int:
    """Samples in which the slowest pole of the digital weighting decays by ``tol``."""
    sos = comfort._digital_sos(name, fs_hz, variant)
    radius = max(float(np.max(np.abs(np.roots(s[3:])))) for s in sos)
    if radius <= 0:
        return 0
    return math.ceil(math.log(tol) / math.log(radius))


def weighted_steady(
    a: ArrayLike,
    fs_hz: float,
    name: str = "Wb",
    variant: str | None = "en12299",
    extra_s: float = 0.0,
) -> np.ndarray:
    """Causal weighting (:func:`railride.comfort.weight_signal`) of a periodic record in steady
    state: the filter runs over the record's own last ``settle + extra_s`` seconds first.

    Parameters
    ----------
    a : array_like (N,)
        One period of a periodic record (m/s^2), sampled at ``fs_hz``.
    fs_hz : float
        Sample rate, Hz.
    name, variant : str
        Weighting and Wb variant (:func:`railride.comfort.weighting`).
    extra_s : float
        Further history (s) to return in front of the record (e.g. 5 s for a running r.m.s.).

    Returns
    -------
    ndarray (N + round(extra_s fs),)
        The weighted signal: the history of ``extra_s`` seconds, then the record.
    """
    x = np.asarray(a, dtype=float)
    n = x.size
    lead = _settle_samples(name, fs_hz, variant) + round(extra_s * fs_hz)
    reps = -(-lead // n)  # the history may span several periods
    history = np.tile(x, reps)[reps * n - lead :] if lead else x[:0]
    w = comfort.weight_signal(name, np.concatenate([history, x]), fs_hz, variant)
    return w[lead - round(extra_s * fs_hz) :]


def continuous_comfort(
    a: ArrayLike, fs_hz: float, variant: str | None = "en12299", window_s: float = comfort.BLOCK_S
) -> np.ndarray:
    """EN 12299 continuous comfort Cc(t) of a periodic vertical record.

    The running r.m.s. over the last ``window_s`` seconds of the Wb-weighted acceleration,
    defined from the first sample (the window reaches into the periodic history).

    Parameters
    ----------
    a : array_like (N,)
        One period of a vertical acceleration record, m/s^2.
    fs_hz : float
        Sample rate, Hz.
    variant : str or None
        Wb constants.
    window_s : float
        Running window, s.

    Returns
    -------
    ndarray (N,)
        Cc(t), m/s^2.
    """
    fs = _positive(fs_hz, "fs_hz", "Hz")
    win = round(_positive(window_s, "window_s", "s") * fs)
    w = weighted_steady(a, fs, "Wb", variant, extra_s=win / fs)
    c = np.concatenate(([0.0], np.cumsum(w * w)))
    return np.sqrt(np.maximum(c[win:] - c[:-win], 0.0) / win)[1:]


def comfort_time(
    run: TrackRun, variant: str | None = "en12299", block_s: float = comfort.BLOCK_S
) -> pd.DataFrame:
    """EN 12299 and Sperling indices of a vertical record, per point.

    Parameters
    ----------
    run : TrackRun
        A vertical record (:func:`run_track`).
    variant : str or None
        Wb constants (:func:`railride.comfort.weighting`).
    block_s : float
        Block length of the percentile, s.

    Returns
    -------
    DataFrame
        Columns ``point``, ``wb_rms`` (Wb-weighted r.m.s., m/s^2), ``a_zp95`` (95th percentile
        of the ``block_s`` r.m.s. values, ``numpy.percentile`` linear, m/s^2), ``k95`` (their
        ratio), ``n_mvz`` (vertical part of N_MV, ``6 a_zp95``), ``cc_mean``, ``cc_max`` (Cc(t),
        m/s^2), ``sperling_wz`` (:func:`railride.comfort.sperling_wz_time`), ``n_blocks``,
        ``record_s``.

    Raises
    ------
    ValueError
        For a roll record.
    """
    if run.quantity != "vertical":
        raise ValueError(f"run.quantity = {run.quantity!r}: EN 12299 needs vertical records")
    rows = []
    for j, name in enumerate(run.names):
        a = run.values[:, j]
        w = weighted_steady(a, run.fs_hz, "Wb", variant)
        blocks = comfort.block_rms(w, run.fs_hz, block_s)
        p95 = float(np.percentile(blocks, 95))
        rms = float(np.sqrt(np.mean(w * w)))
        cc = continuous_comfort(a, run.fs_hz, variant, block_s)
        rows.append(
            {
                "point": name,
                "wb_rms": rms,
                "a_zp95": p95,
                "k95": p95 / rms if rms > 0 else float("nan"),
                "n_mvz": comfort.n_mv(0.0, 0.0, p95),
                "cc_mean": float(np.mean(cc)),
                "cc_max": float(np.max(cc)),
                "sperling_wz": comfort.sperling_wz_time(a, run.fs_hz),
                "n_blocks": int(blocks.size),
                "record_s": run.record_s,
            }
        )
    import pandas as pd  # here: a run refused for its size never needs pandas

    return pd.DataFrame(rows)


def comfort_psd(
    f_hz: ArrayLike,
    psd: ArrayLike,
    names: Sequence[str],
    band_hz: tuple[float, float] = DEFAULT_BAND_HZ,
    variant: str | None = "en12299",
    block_s: float = comfort.BLOCK_S,
) -> pd.DataFrame:
    """The numbers of :func:`comfort_time` estimated from one-sided PSDs (the frequency domain).

    ``a_zp95 = k95 * wb_rms`` with the Gaussian factor of :func:`railride.comfort.p95_from_psd`;
    Cc has no time history here: ``cc_mean`` and ``cc_max`` are both the r.m.s. The PSDs are
    integrated by the trapezoid rule on ``f_hz`` (use a fine uniform grid).

    Parameters
    ----------
    f_hz : array_like (Nf,)
        Frequencies, Hz, covering ``band_hz``.
    psd : array_like (Nf, k)
        Vertical acceleration PSDs, (m/s^2)^2/Hz, one column per point.
    names : sequence of str
        Point names (k).
    band_hz : (float, float)
        Band of the indices, Hz (the band of the simulated track).
    variant : str
        Wb variant.
    block_s : float
        Block length of the percentile, s.

    Returns
    -------
    DataFrame
        One row per point, the columns of :func:`comfort_time` (``n_blocks`` and ``record_s``
        omitted).

    Raises
    ------
    ValueError
        If ``psd`` is not (Nf, k).
    """
    f = np.asarray(f_hz, dtype=float)
    g = np.asarray(psd, dtype=float)
    if g.ndim != 2 or g.shape != (f.size, len(names)):
        raise ValueError(f"psd has shape {g.shape}: expected ({f.size}, {len(names)})")
    band = _check_band(band_hz)
    rows = []
    for j, name in enumerate(names):
        rms = comfort.weighted_rms(f, g[:, j], "Wb", band=band, variant=variant)
        p95 = comfort.p95_from_psd(f, g[:, j], "Wb", "gaussian", band, variant, block_s)
        rows.append(
            {
                "point": name,
                "wb_rms": rms,
                "a_zp95": p95,
                "k95": p95 / rms if rms > 0 else float("nan"),
                "n_mvz": comfort.n_mv(0.0, 0.0, p95),
                "cc_mean": rms,
                "cc_max": rms,
                "sperling_wz": comfort.sperling_wz(f, g[:, j], band=band),
            }
        )
    import pandas as pd

    return pd.DataFrame(rows)


_TABLE_METRICS = ("wb_rms", "a_zp95", "k95", "n_mvz", "cc_mean", "sperling_wz")


def comfort_table(time_domain: pd.DataFrame, frequency_domain: pd.DataFrame) -> pd.DataFrame:
    """Time-domain and frequency-domain indices side by side.

    Parameters
    ----------
    time_domain : DataFrame
        :func:`comfort_time` of a record.
    frequency_domain : DataFrame
        :func:`comfort_psd` at the same points.

    Returns
    -------
    DataFrame
        Long table with columns ``point``, ``metric``, ``time_domain``, ``frequency_domain``
        and ``ratio`` (time / frequency, dimensionless) for the metrics wb_rms, a_zp95, k95,
        n_mvz, cc_mean and sperling_wz (m/s^2 or dimensionless, as the metric).
    """
    td = time_domain.melt(id_vars="point", value_vars=list(_TABLE_METRICS), var_name="metric")
    fd = frequency_domain.melt(id_vars="point", value_vars=list(_TABLE_METRICS), var_name="metric")
    out = td.merge(fd, on=["point", "metric"], suffixes=("_td", "_fd"))
    out = out.rename(columns={"value_td": "time_domain", "value_fd": "frequency_domain"})
    out["ratio"] = out["time_domain"] / out["frequency_domain"]
    return out


# --------------------------------------------------------------------------- statistics
def ms_variance_gaussian(f_hz: ArrayLike, psd: ArrayLike, record_s: float) -> np.ndarray:
    """Variance of the mean square of a Gaussian record, ``(1/T) int G^2 df`` (units^4).

    Parameters
    ----------
    f_hz : array_like (Nf,)
        Frequencies, Hz (trapezoid rule).
    psd : array_like (Nf, ...)
        One-sided PSD G of the (weighted) output, unit^2/Hz.
    record_s : float
        Record length T, s (much longer than the correlation time).

    Returns
    -------
    ndarray
        The variance, unit^4 (shape of ``psd`` without its first axis).
    """
    f = np.asarray(f_hz, dtype=float)
    g = np.asarray(psd, dtype=float)
    t = _positive(record_s, "record_s", "s")
    return np.trapezoid(g * g, f, axis=0) / t


def ms_variance_random_phase(
    f_hz: ArrayLike, psd_a: ArrayLike, psd_b: ArrayLike, record_s: float
) -> np.ndarray:
    """Variance of the mean square over one period of ``y = y_a + y_b``, ``y_a`` and ``y_b``
    driven by two independent random-phase processes: ``(2/T) int G_a G_b df`` (units^4).

    Over a whole period the mean square is ``sum_k (|Y_a,k|^2 + |Y_b,k|^2 + 2 |Y_a,k| |Y_b,k|
    cos theta_k) / 2`` with ``theta_k`` uniform and independent: only the cross terms vary,
    each with variance ``2 (G_a df)(G_b df)`` (df = 1/T). Zero for an output of one process
    (correlated rails, or the centre line with partially correlated rails).

    Parameters
    ----------
    f_hz : array_like (Nf,)
        Frequencies, Hz.
    psd_a, psd_b : array_like (Nf, ...)
        One-sided PSDs of the two parts of the (weighted) output, unit^2/Hz.
    record_s : float
        Record length = the period T, s.

    Returns
    -------
    ndarray
        The variance, unit^4 (shape of the PSDs without their first axis).
    """
    f = np.asarray(f_hz, dtype=float)
    ga, gb = np.asarray(psd_a, dtype=float), np.asarray(psd_b, dtype=float)
    t = _positive(record_s, "record_s", "s")
    return 2.0 * np.trapezoid(ga * gb, f, axis=0) / t


def welch_psd(run: TrackRun, segment_s: float) -> tuple[np.ndarray, np.ndarray, int]:
    """Welch PSD of every column of a record: Hann window, non-overlapping segments.

    Without overlap the K segments of a Gaussian record give 2K degrees of freedom per bin
    (estimate / true ~ chi2(2K) / 2K where the PSD is smooth over the window's resolution).

    Parameters
    ----------
    run : TrackRun
    segment_s : float
        Segment length, s (the record holds ``K = floor(T / segment_s)`` segments; the rest
        of the record is not used).

    Returns
    -------
    f_hz : ndarray (Nf,)
    psd : ndarray (Nf, k)
        One-sided PSD, unit^2/Hz.
    n_segments : int
        K.

    Raises
    ------
    ValueError
        If a segment is longer than the record.
    """
    from scipy import signal

    nper = round(_positive(segment_s, "segment_s", "s") * run.fs_hz)
    k = run.n_samples // nper
    if k < 1:
        raise ValueError(f"segment_s = {segment_s!r}: longer than the record ({run.record_s:g} s)")
    f, p = signal.welch(
        run.values[: k * nper],
        fs=run.fs_hz,
        window="hann",
        nperseg=nper,
        noverlap=0,
        detrend=False,
        axis=0,
    )
    return f, p, k

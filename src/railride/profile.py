"""Measured track geometry: read rail-level profiles, estimate their spectra, fit the FRA form.

A profile is a CSV file (gzip when the name ends in ``.gz``) with ``x_m`` (distance along
the track, m, uniformly spaced) and the vertical level of each rail, ``z_right_m`` and
``z_left_m`` (m), as a track-recording car gives them every 0.25-0.5 m. Other columns are
ignored. Components as everywhere in railride (:mod:`railride.track`): the vertical level
``Zv = (Zr + Zl)/2`` and the cross-level ``Zc = (Zr - Zl)/2`` (half the rail height
difference).

Spectrum estimate (:func:`estimate`)
-----------------------------------
Welch's method over distance, one-sided PSDs in m^2/(cycle/m) on ``n_cyc_per_m``: the profile
is first prewhitened by its first difference ``z[k+1] - z[k]`` (the FRA vertical form falls as
n^-4 below Phi1, steeper than a Hann window's sidelobes, and would leak into the low bins),
then ``scipy.signal.welch`` with ``fs = 1/dx`` samples per m: segments of ``segment_m``
(default 1024 m, rounded to a whole number of samples), a Hann window, half overlap, each
segment's mean removed; the difference's exact gain ``|2 sin(pi n dx)|^2`` is divided out.
On synthetic FRA class-6 profiles (100 km, 24 seeds) this cut the fit's bias in Phi1 from
2.2 to 0.6 standard errors (0.13 with the default band below). The 95 % confidence band of each bin is
``[nu S_hat / chi2_{nu, 0.975}, nu S_hat / chi2_{nu, 0.025}]`` with the equivalent degrees of
freedom of Welch's overlapped segments, ``nu = 2 K / (1 + 2 sum_{m=1}^{K-1} (1 - m/K) rho_m)``
(K segments; ``rho_m = (sum_j w_j w_{j+mS})^2 / (sum_j w_j^2)^2`` the overlap correlation of
the window w at a lag of m segment shifts S, computed from the window: 0.167 for Hann at half
overlap, where only m = 1 counts, so nu = 1.89 K for large K). The band assumes a Gaussian
profile and a spectrum smooth over a few bins; the lowest bins (below ``8 / segment_m``) are
the most affected by leakage and are left out of the fit.

FRA fit (:func:`fit_fra`)
-------------------------
The FRA six-parameter form (:func:`railride.track.six_parameter`) fitted by least squares in
log S over the bins in ``n_band_cyc_per_m`` (default 8/segment_m to 0.8 x the Nyquist
wavenumber), every second bin (adjacent Hann bins are correlated; bins two apart nearly not):
``log S_hat - log S(theta)`` with the known bias of a chi2 log,
``E log S_hat = log S + psi(nu/2) - log(nu/2)``, removed, and the residual standard deviation
``sqrt(psi'(nu/2))`` (``psi`` the digamma function). Parameters ``log A, log Phi1, log Phi2``
per component; standard errors from the Jacobian, ``cov = (J^T J)^-1`` (residuals already in
units of their standard deviation). The cross-level amplitude is reported in the FRA
convention (full rail height difference, 4 x the amplitude of Zc's PSD), so a class-k profile
gives the class-k values of :func:`railride.track.fra_class`. The class "closest" to the
estimate is the FRA class whose spectrum has the smallest mean squared log residual over the
fitted bins (both components).

A band-limited profile (one that ``railride simulate --out-profile`` wrote: no content above
``f_max / v``) has bins that hold only round-off; a bin counts as **empty** when either
component's estimate is below ``EMPTY_FRACTION`` = 1e-6 of FRA class 6 (the smoothest class)
there, far below the noise floor of any recording car (the band edge of such a profile is a
drop by ~1e10). The default band ends ``EDGE_BINS`` = 16 bins below the first empty bin above
``8 / segment_m`` (and starts 16 above the last one below it): the window's leakage fills up to
~10 bins beyond a band edge, and the bins just inside it lose power to the empty side. A band
given explicitly that holds an empty bin is refused, naming it.
"""

from __future__ import annotations

import gzip
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from . import track as trk
from ._checks import ParameterError, check_number, check_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "PROFILE_COLUMNS",
    "FraFit",
    "Profile",
    "SpectrumEstimate",
    "estimate",
    "fit_fra",
    "profile_figure",
    "read_profile",
    "spectrum_table",
    "write_profile",
]

PROFILE_COLUMNS = ("x_m", "z_right_m", "z_left_m")
#: Memory a profile holds per row while it is read and its spectrum estimated, bytes: this
#: plus :data:`READ_BYTES_PER_COLUMN` per header column (measured: 88 B per row for the three
#: columns at 3 million rows, read and Welch estimate; the estimate, 128 B, is 45 % above).
#: The rows come from the file's size (:mod:`railride.tablefile`); above the memory limit
#: (:mod:`railride.budget`, 2 GB: about 15 million rows, 3,900 km at 0.25 m) the file is
#: refused before it is read.
READ_BYTES_PER_ROW = 80.0
READ_BYTES_PER_COLUMN = 16.0
#: Time per row to read, s (measured ~1 us on a loaded 2-core machine).
READ_S_PER_ROW = 1.5e-6
#: Relative tolerance of the spacing.
STEP_RTOL = 1e-6
#: Fewest samples a profile may have.
MIN_SAMPLES = 64
#: Largest spacing accepted, m (a recording car samples every 0.25-1 m).
MAX_DX_M = 5.0
#: A bin whose estimate is below this fraction of FRA class 6 holds no content (fit_fra).
EMPTY_FRACTION = 1e-6
#: Bins left out next to an empty region: the Hann window's leakage across a band edge (power
#: falling as k^-6 with the distance k in bins) stays above EMPTY_FRACTION for up to ~10 bins.
EDGE_BINS = 16


@dataclass(frozen=True, eq=False)
class Profile:
    """Rail levels along the track.

    Attributes
    ----------
    x_m : ndarray
        Positions, m (uniform).
    z_right_m, z_left_m : ndarray
        Vertical level of the right and left rail, m.
    dx_m : float
        Spacing, m.
    source : str
        The file it was read from.
    """

    x_m: np.ndarray
    z_right_m: np.ndarray
    z_left_m: np.ndarray
    dx_m: float
    source: str = ""

    @property
    def vertical_m(self) -> np.ndarray:
        """``Zv = (Zr + Zl)/2``, m."""
        return 0.5 * (self.z_right_m + self.z_left_m)

    @property
    def cross_level_m(self) -> np.ndarray:
        """``Zc = (Zr - Zl)/2``, m."""
        return 0.5 * (self.z_right_m - self.z_left_m)

    @property
    def length_m(self) -> float:
        """``n_samples * dx_m``, m (the period when the profile is read as periodic)."""
        return self.x_m.size * self.dx_m


def _fail(path: Path, where: str, what: str) -> ParameterError:
    return ParameterError(f"profile {str(path)!r}{where}: {what}")


def read_profile(path: str | Path) -> Profile:
    """Read a profile CSV (module docstring).

    Parameters
    ----------
    path : str or Path
        CSV (``.gz``: gzip) with ``x_m``, ``z_right_m``, ``z_left_m`` in m.

    Returns
    -------
    Profile

    Raises
    ------
    railride._checks.ParameterError
        Naming the file, and the column and row where there is one: missing or unreadable
        file, a missing or repeated column, no rows, an empty, non-numeric or infinite cell, x
        not increasing or not uniform (a gap), a spacing above 5 m, fewer than 64 samples.
    """
    path = check_path("path", path)
    if not path.is_file():
        what = (
            "is a directory, not a file"
            if path.is_dir()
            else ("is not a regular file" if path.exists() else "no such file")
        )
        raise _fail(path, "", what)
    from . import tablefile

    try:
        with tablefile.open_table(
            path,
            f"profile {str(path)!r}",
            READ_BYTES_PER_ROW,
            READ_S_PER_ROW,
            bytes_per_column=READ_BYTES_PER_COLUMN,
        ) as handle:
            frame = pd.read_csv(handle, engine="c", low_memory=False)
    except pd.errors.EmptyDataError:
        raise _fail(
            path, "", "the file is empty (expected a header x_m,z_right_m,z_left_m)"
        ) from None
    except (OSError, EOFError, gzip.BadGzipFile) as exc:
        raise _fail(path, "", f"cannot be read ({type(exc).__name__}: {exc})") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise _fail(path, "", f"is not a CSV table ({' '.join(str(exc).split())})") from None
    header = [str(c) for c in frame.columns]
    for c in PROFILE_COLUMNS:
        if f"{c}.1" in header:
            raise _fail(path, f", column {c!r}", "appears more than once in the header")
    missing = [c for c in PROFILE_COLUMNS if c not in header]
    if missing:
        raise _fail(
            path,
            "",
            f"no column(s) {missing}; required: {list(PROFILE_COLUMNS)} (m); header: {header[:12]}",
        )
    if frame.empty:
        raise _fail(path, "", "has a header but no rows")
    cols = {}
    for c in PROFILE_COLUMNS:
        col = frame[c]
        values = pd.to_numeric(col, errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if np.any(bad):
            i = int(np.argmax(bad))
            cell = col.iloc[i]
            if isinstance(cell, float) and np.isnan(cell):
                what = "is empty or NaN (a gap in the profile)"
            elif np.isinf(values[i]):
                what = f"{cell!r} is not finite"
            else:
                what = f"{cell!r} is not a number"
            raise _fail(
                path, f", column {c!r}, row {i + 1}", f"{what}; expected a finite value in m"
            )
        cols[c] = values
    x = cols["x_m"]
    if x.size < MIN_SAMPLES:
        raise _fail(
            path, ", column 'x_m'", f"{x.size} rows; a spectrum needs at least {MIN_SAMPLES}"
        )
    dx = np.diff(x)
    if np.any(dx <= 0):
        i = int(np.argmax(dx <= 0))
        raise _fail(
            path,
            f", column 'x_m', row {i + 2}",
            f"x_m = {x[i + 1]!r} does not follow x_m = {x[i]!r}: positions must be strictly "
            "increasing",
        )
    step = float(np.median(dx))
    off = np.abs(dx - step) > STEP_RTOL * step + 1e-12 * max(abs(x[0]), abs(x[-1]))
    if np.any(off):
        i = int(np.argmax(off))
        kind = f"a gap of {dx[i]:.6g} m" if dx[i] > 1.5 * step else f"a step of {dx[i]:.6g} m"
        raise _fail(
            path,
            f", column 'x_m', row {i + 2}",
            f"{kind} after x_m = {x[i]!r}, where the spacing is {step:.6g} m: the spacing must "
            f"be uniform (to {STEP_RTOL:g} relative); resample the profile or split it at the gap",
        )
    spacing = (x[-1] - x[0]) / (x.size - 1)
    if spacing > MAX_DX_M:
        raise _fail(
            path,
            ", column 'x_m'",
            f"spacing {spacing:.6g} m is above {MAX_DX_M:g} m: a recording car samples every "
            "0.25-1 m (is x_m in m?)",
        )
    return Profile(x, cols["z_right_m"], cols["z_left_m"], float(spacing), str(path))


def write_profile(profile: Profile, path: str | Path, float_format: str = "%.12g") -> None:
    """Write a profile as CSV (``x_m, z_right_m, z_left_m``), atomically.

    Parameters
    ----------
    profile : Profile
        The profile.
    path : str or Path
        Output file (``.gz``: gzip; byte-identical for the same profile).
    float_format : str
        ``printf`` format of the values.
    """
    from .io import write_atomic

    frame = pd.DataFrame(
        {"x_m": profile.x_m, "z_right_m": profile.z_right_m, "z_left_m": profile.z_left_m}
    )
    text = frame.to_csv(index=False, float_format=float_format, lineterminator="\n").encode()
    target = Path(path)

    def fill(tmp: str) -> None:
        with open(tmp, "wb") as raw:
            if target.suffix.lower() == ".gz":
                with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as gz:
                    gz.write(text)
            else:
                raw.write(text)

    write_atomic(target, fill)


# ------------------------------------------------------------------------------- estimate
@dataclass(frozen=True, eq=False)
class SpectrumEstimate:
    """Welch estimates of the vertical and cross-level spectra with their 95 % bands.

    Attributes
    ----------
    n_cyc_per_m : ndarray
        Bin centres, cycle/m (> 0).
    vertical, cross_level : ndarray
        Estimates, m^2/(cycle/m).
    dof : float
        Equivalent degrees of freedom of every bin.
    n_segments : int
        Segments averaged.
    segment_m : float
        Segment length, m.
    dx_m : float
        Profile spacing, m.
    """

    n_cyc_per_m: np.ndarray
    vertical: np.ndarray
    cross_level: np.ndarray
    dof: float
    n_segments: int
    segment_m: float
    dx_m: float

    def band(self, which: str, level: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
        """Confidence band of one component.

        Parameters
        ----------
        which : {"vertical", "cross_level"}
            The component.
        level : float
            Coverage probability, 0 < level < 1.

        Returns
        -------
        (ndarray, ndarray)
            Lower and upper limits, m^2/(cycle/m).
        """
        from scipy.stats import chi2

        s = {"vertical": self.vertical, "cross_level": self.cross_level}[which]
        lo_q, hi_q = chi2.ppf([(1 + level) / 2, (1 - level) / 2], self.dof)
        return self.dof * s / lo_q, self.dof * s / hi_q


def _welch_dof(window: np.ndarray, shift: int, k: int) -> float:
    n = window.size
    w2 = float(np.sum(window**2))
    total = 0.0
    m = 1
    while m < k and m * shift < n:
        rho = float(np.sum(window[: n - m * shift] * window[m * shift :])) ** 2 / w2**2
        total += (1 - m / k) * rho
        m += 1
    return 2.0 * k / (1.0 + 2.0 * total)


def estimate(profile: Profile, segment_m: float = 1024.0) -> SpectrumEstimate:
    """Welch estimates of the spectra of Zv and Zc (module docstring).

    Parameters
    ----------
    profile : Profile
        The profile.
    segment_m : float
        Segment length, m (rounded to whole samples; at least 16 samples, at most the profile).

    Returns
    -------
    SpectrumEstimate

    Raises
    ------
    ValueError
        For a segment shorter than 16 samples or longer than the profile.
    """
    from scipy import signal

    seg = check_number("segment_m", segment_m, 0.0, unit="m", open_lo=True)
    nper = round(seg / profile.dx_m)
    if nper < 16 or nper > profile.x_m.size:
        raise ValueError(
            f"segment_m = {segment_m!r}: expected 16 to {profile.x_m.size} samples of "
            f"{profile.dx_m:g} m, i.e. {16 * profile.dx_m:g} to {profile.length_m:g} m"
        )
    shift = nper - nper // 2
    k = (profile.x_m.size - 1 - nper) // shift + 1
    window = signal.get_window("hann", nper)
    out = []
    for z in (profile.vertical_m, profile.cross_level_m):
        # prewhitened by the first difference (flattens the n^-4 slope that would leak
        # through the window's sidelobes), whose exact gain |2 sin(pi n dx)|^2 is divided out
        n, p = signal.welch(
            np.diff(z),
            fs=1.0 / profile.dx_m,
            window=window,
            nperseg=nper,
            noverlap=nper // 2,
            detrend="constant",
        )
        out.append(p[1:] / (2.0 * np.sin(np.pi * n[1:] * profile.dx_m)) ** 2)
    return SpectrumEstimate(
        n[1:], out[0], out[1], _welch_dof(window, shift, k), k, nper * profile.dx_m, profile.dx_m
    )


# ------------------------------------------------------------------------------------- fit
@dataclass(frozen=True)
class FraFit:
    """Least-squares FRA fit (module docstring).

    Attributes
    ----------
    params : dict of str to float
        ``Av_m2_cyc_per_m``, ``phi1_v_cyc_per_m``, ``phi2_v_cyc_per_m``, ``Ac_m2_cyc_per_m``
        (FRA convention: full rail height difference), ``phi1_c_cyc_per_m``,
        ``phi2_c_cyc_per_m``.
    stderr : dict of str to float
        Their standard errors (same units, from the log-parameter errors).
    closest_class : int
        FRA class (1-6) closest to the estimate.
    n_bins : int
        Bins used per component.
    band_cyc_per_m : (float, float)
        Band fitted.
    """

    params: dict
    stderr: dict
    closest_class: int
    n_bins: int
    band_cyc_per_m: tuple[float, float]

    def spectrum(self, name: str = "fra_fit") -> trk.TrackSpectrum:
        """The fitted spectrum.

        Parameters
        ----------
        name : str
            Its name.

        Returns
        -------
        TrackSpectrum
            :func:`railride.track.six_parameter` with the cross-level factor 1/4.
        """
        p = self.params
        return trk.six_parameter(
            name,
            p["Av_m2_cyc_per_m"],
            p["Ac_m2_cyc_per_m"],
            p["phi1_v_cyc_per_m"],
            p["phi2_v_cyc_per_m"],
            p["phi1_c_cyc_per_m"],
            p["phi2_c_cyc_per_m"],
            cross_level_factor=0.25,
            source="FRA form fitted to a measured profile",
        )


def _log_form(kind: str, theta: np.ndarray, n: np.ndarray) -> np.ndarray:
    a, p1, p2 = np.exp(theta)
    n2 = n * n
    if kind == "vertical":
        return np.log(a * p2**2 * (n2 + p1**2) / (n2 * n2 * (n2 + p2**2)))
    return np.log(a * p2**2 / ((n2 + p1**2) * (n2 + p2**2)))


def fit_fra(est: SpectrumEstimate, n_band_cyc_per_m: tuple[float, float] | None = None) -> FraFit:
    """Fit the FRA six-parameter form to a Welch estimate (module docstring).

    Parameters
    ----------
    est : SpectrumEstimate
        From :func:`estimate`.
    n_band_cyc_per_m : (float, float), optional
        Band fitted, cycle/m; default ``8 / segment_m`` to 0.8 x the Nyquist wavenumber.

    Returns
    -------
    FraFit

    Raises
    ------
    ValueError
        For a band with fewer than 12 bins, a band given that holds an empty bin (module
        docstring), or a fit that does not converge to finite parameters.
    """
    from scipy.optimize import least_squares
    from scipy.special import digamma, polygamma

    nyq = 0.5 / est.dx_m
    six = trk.fra_class(6)
    floor = EMPTY_FRACTION * np.minimum(
        six.vertical(est.n_cyc_per_m), six.cross_level(est.n_cyc_per_m)
    )
    empty = ~((est.vertical >= floor) & (est.cross_level >= floor))
    if n_band_cyc_per_m is None:
        lo, hi = 8.0 / est.segment_m, 0.8 * nyq
        inside = (est.n_cyc_per_m >= lo) & (est.n_cyc_per_m <= hi)
        start_bin = int(np.argmax(inside))
        above = np.flatnonzero(empty & (np.arange(empty.size) >= start_bin))
        if above.size:  # content up to EDGE_BINS below the first empty bin
            hi = min(hi, float(est.n_cyc_per_m[max(above[0] - EDGE_BINS, 0)]))
        below = np.flatnonzero(empty & (est.n_cyc_per_m <= hi))
        if below.size:  # and from EDGE_BINS above the last empty bin under it
            lo = max(lo, float(est.n_cyc_per_m[min(below[-1] + EDGE_BINS, empty.size - 1)]))
    else:
        lo, hi = n_band_cyc_per_m
    lo = check_number("n_band_cyc_per_m[0]", lo, 0.0, unit="cycle/m", open_lo=True)
    hi = check_number("n_band_cyc_per_m[1]", hi, lo, unit="cycle/m", open_lo=True)
    band = (est.n_cyc_per_m >= lo) & (est.n_cyc_per_m <= hi)
    if np.any(band & empty):
        i = int(np.argmax(band & empty))
        raise ValueError(
            f"n_band_cyc_per_m = ({lo:g}, {hi:g}): the estimate holds no content at "
            f"n = {est.n_cyc_per_m[i]:.6g} cycle/m (below {EMPTY_FRACTION:g} x FRA class 6: a "
            "band-limited profile, e.g. one railride simulate wrote); fit a band below it"
        )
    use = np.flatnonzero(band)[::2]
    if use.size < 12:
        raise ValueError(
            f"n_band_cyc_per_m = ({lo:g}, {hi:g}): {use.size} bins to fit, at least 12 needed "
            "(widen the band or lengthen the profile)"
        )
    n = est.n_cyc_per_m[use]
    half = est.dof / 2
    bias = float(digamma(half) - math.log(half))
    sd = float(math.sqrt(polygamma(1, half)))
    params, stderr = {}, {}
    start = {
        "vertical": np.log(
            [dict(six.params)["Av_m2_cyc_per_m"], *trk.FRA_BREAKS_CYC_PER_M["profile"]]
        ),
        "cross_level": np.log(
            [dict(six.params)["Ac_m2_cyc_per_m"] / 4, *trk.FRA_BREAKS_CYC_PER_M["crosslevel"]]
        ),
    }
    for kind, s_hat, tag in (
        ("vertical", est.vertical, "v"),
        ("cross_level", est.cross_level, "c"),
    ):
        y = np.log(s_hat[use]) - bias

        def resid(theta, kind=kind, y=y):
            return (y - _log_form(kind, theta, n)) / sd

        sol = least_squares(resid, start[kind], method="lm")
        jac = sol.jac
        try:
            cov = np.linalg.inv(jac.T @ jac)
        except np.linalg.LinAlgError:
            cov = np.full((3, 3), np.nan)
        se_log = np.sqrt(np.diag(cov))
        if not (np.all(np.isfinite(sol.x)) and np.all(np.isfinite(se_log))):
            raise ValueError(
                f"{kind} spectrum over n = {lo:g}-{hi:g} cycle/m: the FRA form could not be "
                "fitted (no finite parameters or standard errors); give n_band_cyc_per_m "
                "where the estimate follows a track spectrum"
            )
        a, p1, p2 = np.exp(sol.x)
        scale = 1.0 if kind == "vertical" else 4.0
        amp = f"A{tag}_m2_cyc_per_m"
        params[amp], stderr[amp] = scale * a, scale * a * se_log[0]
        params[f"phi1_{tag}_cyc_per_m"], stderr[f"phi1_{tag}_cyc_per_m"] = p1, p1 * se_log[1]
        params[f"phi2_{tag}_cyc_per_m"], stderr[f"phi2_{tag}_cyc_per_m"] = p2, p2 * se_log[2]
    scores = []
    for k in range(1, 7):
        spec = trk.fra_class(k)
        r = np.concatenate(
            (
                np.log(est.vertical[use]) - bias - np.log(spec.vertical(n)),
                np.log(est.cross_level[use]) - bias - np.log(spec.cross_level(n)),
            )
        )
        scores.append(float(np.mean(r**2)))
    return FraFit(params, stderr, int(np.argmin(scores)) + 1, int(use.size), (float(lo), float(hi)))


def spectrum_table(est: SpectrumEstimate, fit: FraFit | None = None) -> pd.DataFrame:
    """The estimate as a spectrum table usable by ``--spectrum`` (:func:`railride.track.from_csv`).

    Parameters
    ----------
    est : SpectrumEstimate
        From :func:`estimate`.
    fit : FraFit, optional
        Adds the fitted spectra as columns.

    Returns
    -------
    DataFrame
        ``n_cyc_per_m``, ``vertical_m2_per_cyc_per_m``, ``cross_level_m2_per_cyc_per_m`` (the
        estimate, read by ``from_csv``), the 95 % band ``vertical_lo``, ``vertical_hi``,
        ``cross_level_lo``, ``cross_level_hi`` (m^2/(cycle/m)), ``dof``, and with a fit
        ``vertical_fit``, ``cross_level_fit``.
    """
    vlo, vhi = est.band("vertical")
    clo, chi = est.band("cross_level")
    table = pd.DataFrame(
        {
            trk.CSV_COLUMNS[0]: est.n_cyc_per_m,
            trk.CSV_COLUMNS[1]: est.vertical,
            trk.CSV_COLUMNS[2]: est.cross_level,
            "vertical_lo": vlo,
            "vertical_hi": vhi,
            "cross_level_lo": clo,
            "cross_level_hi": chi,
            "dof": est.dof,
        }
    )
    if fit is not None:
        spec = fit.spectrum()
        table["vertical_fit"] = spec.vertical(est.n_cyc_per_m)
        table["cross_level_fit"] = spec.cross_level(est.n_cyc_per_m)
    return table


def profile_figure(table: pd.DataFrame, fit: FraFit | None = None) -> Figure:
    """The estimate, its 95 % band, the fit and the FRA classes, per component.

    Parameters
    ----------
    table : DataFrame
        :func:`spectrum_table` (its data).
    fit : FraFit, optional
        For the legend (class and band).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4), layout="constrained")
    n = table[trk.CSV_COLUMNS[0]].to_numpy()
    for ax, kind, col in zip(fig.subplots(1, 2), ("vertical", "cross_level"), trk.CSV_COLUMNS[1:]):
        ax.fill_between(n, table[f"{kind}_lo"], table[f"{kind}_hi"], color="#c6dbef", lw=0)
        ax.loglog(n, table[col], lw=0.7, color="#08519c", label="Welch estimate (95 % band)")
        if f"{kind}_fit" in table:
            ax.loglog(n, table[f"{kind}_fit"], lw=1.5, color="k", label="FRA form, fitted")
        for k in range(1, 7):
            ax.loglog(
                n,
                trk.fra_class(k).component(kind, n),
                lw=0.6,
                ls="--",
                color=f"C{k}",
                label=f"FRA {k}",
            )
        ax.set(
            xlabel="n (cycle/m)",
            ylabel="PSD (m$^2$/(cycle/m))",
            title="vertical Zv = (Zr + Zl)/2"
            if kind == "vertical"
            else "cross-level Zc = (Zr - Zl)/2",
        )
        ax.legend(fontsize=7)
    if fit is not None:
        fig.suptitle(f"closest FRA class: {fit.closest_class}", fontsize=10)
    return fig

"""From track spectra to wheel inputs: speed conversion, rail coherence, wheelbase delays, the
input cross-spectral matrix and the synthesis of random profiles.

Part of :mod:`railride.track` (every name here is importable from there, and its module
docstring states the conventions: one-sided PSDs, ``Zv = (Zr + Zl)/2``, ``Zc = (Zr - Zl)/2``,
``f = v n``); kept apart so that each module stays small. It needs nothing from
:mod:`railride.track` at import time (a spectrum is any object with ``vertical``,
``cross_level``, ``n_min_cyc_per_m`` and ``n_max_cyc_per_m``, as
:class:`railride.track.TrackSpectrum` has).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import check_array, check_array_1d, check_number

if TYPE_CHECKING:
    from .track import TrackSpectrum

__all__ = [
    "COHERENCE_MODELS",
    "COMPONENT_MIX",
    "coherence",
    "coherence_squared",
    "delays",
    "input_csd_matrix",
    "rail_components",
    "rail_psds",
    "spatial_frequencies",
    "spatial_frequency",
    "synthesise_profile",
    "temporal_psd",
    "temporal_psds",
    "to_temporal",
]

FloatArray = NDArray[np.float64]

#: Coherence models of Section 4.2 of the paper.
COHERENCE_MODELS: tuple[str, ...] = ("correlated", "uncorrelated", "partial")

#: The coherence models themselves, as linear maps of the two base spectra:
#: ``S_common = a Sv + b Sc`` and ``S_diff = c Sv + d Sc`` with ``((a, b), (c, d))`` below.
#: The single definition behind :func:`rail_components` and :func:`rail_psds`
#: (S_rr = S_common + S_diff = Sv + Sc; S_rl = S_common - S_diff = Sv + Sc, 0, Sv - Sc);
#: speed sweeps use it to evaluate Sv and Sc once for all models.
COMPONENT_MIX: dict[str, tuple[tuple[float, float], tuple[float, float]]] = {
    "correlated": ((1.0, 1.0), (0.0, 0.0)),
    "uncorrelated": ((0.5, 0.5), (0.5, 0.5)),
    "partial": ((1.0, 0.0), (0.0, 1.0)),
}


# --------------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------------
def _check_model(model: str) -> str:
    if model not in COHERENCE_MODELS:
        raise ValueError(
            f"model = {model!r} is not a known coherence model; "
            f"valid: {', '.join(COHERENCE_MODELS)}"
        )
    return model


# --------------------------------------------------------------------------------------------
# spatial -> temporal
# --------------------------------------------------------------------------------------------
def spatial_frequency(f_hz: ArrayLike, v_m_s: float) -> FloatArray:
    """Spatial frequency n = f/v in cycle/m seen at speed v.

    With :func:`spatial_frequencies` (many speeds), the only place in the package where
    n = f/v is computed.

    Parameters
    ----------
    f_hz : array_like
        Temporal frequency in Hz (finite, >= 0).
    v_m_s : float
        Vehicle speed in m/s (> 0).

    Returns
    -------
    ndarray
        n = f/v, cycle/m, shape of ``f_hz``.
    """
    v = check_number("v_m_s", v_m_s, 0.0, unit="m/s", open_lo=True)
    return _frequencies(f_hz) / v


def spatial_frequencies(f_hz: ArrayLike, speeds_m_s: ArrayLike) -> FloatArray:
    """Spatial frequencies n = f/v (cycle/m) for many speeds, shape ``(Nv,) + f_hz.shape``.

    Parameters
    ----------
    f_hz : array_like
        Temporal frequencies in Hz (finite, >= 0).
    speeds_m_s : array_like (Nv,)
        Vehicle speeds in m/s (> 0).

    Returns
    -------
    ndarray
        n, cycle/m, shape ``(Nv,) + f_hz.shape``.
    """
    v = check_array_1d("speeds_m_s", speeds_m_s, 0.0, unit="m/s", open_lo=True)
    f = _frequencies(f_hz)
    return f[None, ...] / v.reshape((-1,) + (1,) * f.ndim)


def _frequencies(f_hz: ArrayLike) -> FloatArray:
    return check_array("f_hz", f_hz, 0.0, unit="Hz", min_size=0)


def temporal_psd(spatial_psd_values: ArrayLike, v_m_s: float) -> FloatArray:
    """Convert one-sided spatial PSD values S(n) (m^2/(cycle/m)) to S_t = S/v (m^2/Hz).

    The values must have been evaluated at n = :func:`spatial_frequency` (f, v); variance is
    preserved: ``integral S_t df = integral S dn`` over corresponding bands (df = v dn).

    Parameters
    ----------
    spatial_psd_values : array_like
        S(n) in m^2/(cycle/m).
    v_m_s : float
        Speed in m/s (> 0).

    Returns
    -------
    ndarray
        S_t, m^2/Hz, shape of ``spatial_psd_values``.
    """
    v = check_number("v_m_s", v_m_s, 0.0, unit="m/s", open_lo=True)
    return np.asarray(spatial_psd_values, dtype=float) / v


def temporal_psds(spatial_psd_values: ArrayLike, speeds_m_s: ArrayLike) -> FloatArray:
    """:func:`temporal_psd` for many speeds: row k of ``spatial_psd_values`` (evaluated at
    :func:`spatial_frequencies`) divided by ``speeds_m_s[k]``; m^2/Hz.

    Parameters
    ----------
    spatial_psd_values : array_like (Nv, ...)
        S(n) in m^2/(cycle/m), one row per speed.
    speeds_m_s : array_like (Nv,)
        Speeds in m/s (> 0).

    Returns
    -------
    ndarray
        S_t, m^2/Hz, shape of ``spatial_psd_values``.

    Raises
    ------
    ValueError
        If the first axis of ``spatial_psd_values`` is not one row per speed.
    """
    v = check_array_1d("speeds_m_s", speeds_m_s, 0.0, unit="m/s", open_lo=True)
    s = np.asarray(spatial_psd_values, dtype=float)
    if s.ndim == 0 or s.shape[0] != v.size:
        raise ValueError(
            f"spatial_psd_values has shape {s.shape}: expected ({v.size}, ...) for {v.size} speeds"
        )
    return s / v.reshape((-1,) + (1,) * (s.ndim - 1))


def to_temporal(
    spectrum_fn: Callable[[FloatArray], ArrayLike], f_hz: ArrayLike, v_m_s: float
) -> FloatArray:
    """One-sided temporal PSD ``S_t(f) = S(f/v)/v`` in m^2/Hz.

    Parameters
    ----------
    spectrum_fn : callable
        Spatial PSD n (cycle/m) -> m^2/(cycle/m), e.g. ``spectrum.vertical``.
    f_hz : array_like
        Frequencies in Hz (> 0 for the analytical spectra, which diverge at n = 0).
    v_m_s : float
        Speed in m/s (> 0).

    Returns
    -------
    ndarray
        S_t(f), m^2/Hz, shape of ``f_hz``.
    """
    n = spatial_frequency(f_hz, v_m_s)
    return temporal_psd(spectrum_fn(n), v_m_s)


# --------------------------------------------------------------------------------------------
# rail coherence
# --------------------------------------------------------------------------------------------
def rail_psds(
    spectrum: TrackSpectrum, n_cyc_per_m: ArrayLike, model: str = "partial"
) -> tuple[FloatArray, FloatArray]:
    """Single-rail auto PSD and left-right cross PSD (m^2/(cycle/m)) for a coherence model.

    Returns ``(S_rr, S_rl)`` with ``S_ll = S_rr`` and ``S_lr = S_rl`` (real, since Zv and Zc
    are uncorrelated and both rails are at the same longitudinal position):

    * "correlated":   S_rr = Sv + Sc, S_rl = Sv + Sc (identical rails);
    * "uncorrelated": S_rr = Sv + Sc, S_rl = 0;
    * "partial":      S_rr = Sv + Sc, S_rl = Sv - Sc (the paper's Eqs. 25 and 27).

    Parameters
    ----------
    spectrum : TrackSpectrum
    n_cyc_per_m : array_like
        Spatial frequency, cycle/m (> 0).
    model : {"correlated", "uncorrelated", "partial"}

    Returns
    -------
    (ndarray, ndarray)
        ``S_rr``, ``S_rl`` in m^2/(cycle/m), each of the shape of ``n_cyc_per_m``.
    """
    s_common, s_diff = rail_components(spectrum, n_cyc_per_m, model)
    return s_common + s_diff, s_common - s_diff


def coherence(
    spectrum: TrackSpectrum, n_cyc_per_m: ArrayLike, model: str = "partial"
) -> FloatArray:
    """Real (signed) coherence ``gamma = S_rl/S_rr`` between right and left rails.

    "partial": ``(Sv - Sc)/(Sv + Sc)``; "correlated": 1; "uncorrelated": 0. This is *not*
    the magnitude-squared coherence, which is ``gamma**2`` (:func:`coherence_squared`).

    Parameters
    ----------
    spectrum : TrackSpectrum
    n_cyc_per_m : array_like
        Spatial frequency, cycle/m (> 0).
    model : {"correlated", "uncorrelated", "partial"}

    Returns
    -------
    ndarray
        gamma (dimensionless, -1 to 1), shape of ``n_cyc_per_m``.
    """
    s_rr, s_rl = rail_psds(spectrum, n_cyc_per_m, model)
    return s_rl / s_rr


def coherence_squared(
    spectrum: TrackSpectrum, n_cyc_per_m: ArrayLike, model: str = "partial"
) -> FloatArray:
    """Magnitude-squared coherence ``|S_rl|^2/(S_rr*S_ll) = gamma**2`` between the rails.

    Parameters
    ----------
    spectrum : TrackSpectrum
        The spectrum.
    n_cyc_per_m : array_like
        Spatial frequency, cycle/m (> 0).
    model : {"correlated", "uncorrelated", "partial"}
        Rail coherence model (:func:`coherence`).

    Returns
    -------
    ndarray
        gamma^2 (dimensionless, 0 to 1), shape of ``n_cyc_per_m``.
    """
    return coherence(spectrum, n_cyc_per_m, model) ** 2


def rail_components(
    spectrum: TrackSpectrum, n_cyc_per_m: ArrayLike, model: str = "partial"
) -> tuple[FloatArray, FloatArray]:
    """PSDs multiplying ``|G_r + G_l|^2`` and ``|G_r - G_l|^2`` in an output PSD.

    For an output ``y = G_r Z_r + G_l Z_l`` of one wheelset,
    ``S_y = |G_r + G_l|^2 S_common + |G_r - G_l|^2 S_diff`` with
    ``S_common = (S_rr + S_rl)/2`` and ``S_diff = (S_rr - S_rl)/2`` (m^2/(cycle/m)).
    "correlated": (Sv + Sc, 0); "uncorrelated": ((Sv + Sc)/2, (Sv + Sc)/2); "partial": (Sv, Sc).

    Parameters
    ----------
    spectrum : TrackSpectrum
    n_cyc_per_m : array_like
        Spatial frequency, cycle/m (> 0).
    model : {"correlated", "uncorrelated", "partial"}

    Returns
    -------
    (ndarray, ndarray)
        ``S_common``, ``S_diff`` in m^2/(cycle/m), each of the shape of ``n_cyc_per_m``.
    """
    (a, b), (c, d) = COMPONENT_MIX[_check_model(model)]
    sv = spectrum.vertical(n_cyc_per_m)
    sc = spectrum.cross_level(n_cyc_per_m)
    return a * sv + b * sc, c * sv + d * sc


# --------------------------------------------------------------------------------------------
# multi-wheel input matrix
# --------------------------------------------------------------------------------------------
def delays(wheel_x_m: ArrayLike, v_m_s: float) -> FloatArray:
    """Time delays ``tau_i = (x_max - x_i)/v`` (s) of the wheelsets.

    Parameters
    ----------
    wheel_x_m : array_like
        Longitudinal wheelset positions in m; larger x is further forward (the train runs
        towards +x), so the wheelset with the largest x meets an irregularity first (tau = 0).
    v_m_s : float
        Speed in m/s (> 0).

    Returns
    -------
    ndarray
        tau_i, s (0 for the leading wheelset).

    Raises
    ------
    ValueError
        For positions that are not a non-empty 1-D array of finite numbers, or v not > 0.
    """
    v = check_number("v_m_s", v_m_s, 0.0, unit="m/s", open_lo=True)
    x = np.asarray(wheel_x_m, dtype=float)
    if x.ndim != 1 or x.size == 0 or not np.all(np.isfinite(x)):
        raise ValueError(f"wheel_x_m = {wheel_x_m!r} must be a non-empty 1-D array of finite m")
    return (x.max() - x) / v


def input_csd_matrix(
    spectrum: TrackSpectrum,
    f_hz: ArrayLike,
    v_m_s: float,
    wheel_x_m: Sequence[float] | ArrayLike,
    model: str = "partial",
) -> NDArray[np.complex128]:
    """Cross-spectral matrix of the wheel inputs, the paper's Eqs. 28-29 (m^2/Hz, one-sided).

    Inputs are ordered ``[wheelset 1 right, wheelset 1 left, wheelset 2 right, ...]`` following
    the order of ``wheel_x_m``. With ``z_i(t) = z_rail(i)(t - tau_i)`` and
    ``tau_i = (x_max - x_i)/v`` (:func:`delays`), the Fourier amplitudes are
    ``Z_i = exp(-j w tau_i) Z_rail(i)`` (w = 2 pi f) and

        ``S_ij(f) = E[Z_i Z_j^*] = S_t,pair(i,j)(f) * exp(-j w (tau_i - tau_j))``,

    where ``S_t,pair = S_rr/v`` for two inputs on the same rail and ``S_rl/v`` for inputs on
    opposite rails (:func:`rail_psds` at n = f/v). With this convention an output with transfer
    functions ``H_i`` (from input i to output y) has ``S_y = sum_ij H_i S_ij conj(H_j)``, i.e.
    ``H S H^H``. (The paper's Eq. 21 is written ``H^* S H^T``, which corresponds to the
    transpose ``S^T = conj(S)`` of this matrix.) Since tau_i - tau_j = (x_j - x_i)/v this is the
    paper's ``exp(-j w (x_j - x_i)/v)``.

    Parameters
    ----------
    spectrum : TrackSpectrum
    f_hz : array_like
        Frequencies in Hz (> 0), shape (Nf,).
    v_m_s : float
        Speed in m/s (> 0).
    wheel_x_m : array_like
        Wheelset longitudinal positions in m (the paper's car: 4 wheelsets, 8 inputs).
    model : {"correlated", "uncorrelated", "partial"}

    Returns
    -------
    ndarray of complex, shape (Nf, 2*Nw, 2*Nw)
        Hermitian positive semi-definite at every frequency.
    """
    _check_model(model)
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    tau = delays(wheel_x_m, v_m_s)
    n = spatial_frequency(f, v_m_s)
    s_rr, s_rl = rail_psds(spectrum, n, model)
    s_rr_t, s_rl_t = temporal_psd(s_rr, v_m_s), temporal_psd(s_rl, v_m_s)
    pair = np.empty((f.size, 2, 2))
    pair[:, 0, 0] = pair[:, 1, 1] = s_rr_t
    pair[:, 0, 1] = pair[:, 1, 0] = s_rl_t
    nw = tau.size
    tau_in = np.repeat(tau, 2)  # input order R1, L1, R2, L2, ...
    dtau = tau_in[:, None] - tau_in[None, :]  # tau_i - tau_j (exactly 0 on the diagonal)
    phase = np.exp(-2j * np.pi * f[:, None, None] * dtau[None, :, :])
    full = np.tile(pair, (1, nw, nw))  # pair pattern repeated over wheelset blocks
    matrix: np.ndarray = full * phase  # complex: the phases make it so
    return matrix


# --------------------------------------------------------------------------------------------
# synthesis
# --------------------------------------------------------------------------------------------
def synthesise_profile(
    spectrum: TrackSpectrum,
    length_m: float,
    dx_m: float,
    seed: int,
    component: Literal["vertical", "cross_level", "right", "left"] = "vertical",
    model: str = "partial",
    *,
    n_band_cyc_per_m: tuple[float, float] | None = None,
    method: Literal["random_phase", "gaussian"] = "random_phase",
) -> tuple[FloatArray, FloatArray]:
    """Random track profile with a given one-sided PSD, by inverse FFT.

    The profile is ``z(x) = sum_k a_k cos(2 pi n_k x + phi_k)`` on the grid
    ``x_m = m dx`` (m = 0..N-1, N = round(length/dx)), with ``n_k = k/(N dx)`` (cycle/m) for the
    bins ``0 < k < N/2`` inside the band and ``a_k = sqrt(2 S(n_k) dn)``, dn = 1/(N dx):

    * "random_phase": phi_k uniform on [0, 2 pi). On this full-period grid the sample variance
      is then exactly ``sum_k S(n_k) dn`` (the midpoint sum of the band integral) for every seed.
    * "gaussian": a_k e^{j phi_k} replaced by a complex Gaussian with the same mean square, a
      Gaussian process; the sample variance is ``sum_k S(n_k) dn E_k``, E_k ~ Exp(1) iid.

    Rails: "right"/"left" use ``model``: "partial" builds Zv and Zc independently and returns
    ``Zv + Zc`` or ``Zv - Zc``; "correlated" returns one rail profile with PSD Sv + Sc for both;
    "uncorrelated" two independent rail profiles with PSD Sv + Sc. One seed is one track: with
    "partial", the "vertical", "cross_level", "right" and "left" profiles of the same seed
    satisfy Zr = Zv + Zc and Zl = Zv - Zc exactly (Zv is always drawn first, then Zc).

    Parameters
    ----------
    spectrum : TrackSpectrum
    length_m : float
        Profile length in m (> 0).
    dx_m : float
        Sample spacing in m (> 0); at least 4 samples.
    seed : int
        Seed for ``numpy.random.default_rng``.
    component : {"vertical", "cross_level", "right", "left"}
    model : {"correlated", "uncorrelated", "partial"}
        Only used for "right"/"left".
    n_band_cyc_per_m : (float, float), optional
        Band [n_lo, n_hi] in cycle/m to synthesise; default every bin 0 < k < N/2, clipped to
        the spectrum's defined range.
    method : {"random_phase", "gaussian"}

    Returns
    -------
    x_m, z_m : ndarray
        Positions (m) and profile (m), each of length N.

    Raises
    ------
    ValueError
        For fewer than 4 samples, an unknown component, coherence model or method, or a band
        without a frequency bin.
    """
    length = check_number("length_m", length_m, 0.0, unit="m", open_lo=True)
    dx = check_number("dx_m", dx_m, 0.0, unit="m", open_lo=True)
    n_samples = round(length / dx)
    if n_samples < 4:
        raise ValueError(f"length_m/dx_m = {length / dx!r} is invalid: valid range is >= 4 samples")
    components = ("vertical", "cross_level", "right", "left")
    if component not in components:
        raise ValueError(f"component = {component!r} is not known; valid: {', '.join(components)}")
    _check_model(model)
    if method not in ("random_phase", "gaussian"):
        raise ValueError(f"method = {method!r} is not known; valid: random_phase, gaussian")

    dn = 1.0 / (n_samples * dx)
    k = np.arange(1, (n_samples + 1) // 2)  # 0 < k < N/2 (Nyquist bin excluded)
    n_k = k * dn
    lo, hi = spectrum.n_min_cyc_per_m, spectrum.n_max_cyc_per_m
    if n_band_cyc_per_m is not None:
        b_lo = check_number(
            "n_band_cyc_per_m[0]", n_band_cyc_per_m[0], 0.0, unit="cycle/m", open_lo=True
        )
        b_hi = check_number(
            "n_band_cyc_per_m[1]", n_band_cyc_per_m[1], 0.0, unit="cycle/m", open_lo=True
        )
        if b_hi <= b_lo:
            raise ValueError(
                f"n_band_cyc_per_m = {n_band_cyc_per_m!r} is invalid: need n_lo < n_hi (cycle/m)"
            )
        lo, hi = max(lo, b_lo), min(hi, b_hi)
    keep = (n_k >= lo) & (n_k <= hi)
    if not np.any(keep):
        raise ValueError(
            f"no frequency bin k/(N dx) (dn = {dn!r} cycle/m, up to {n_k[-1] if n_k.size else 0!r})"
            f" falls in the band [{lo!r}, {hi!r}] cycle/m; lengthen the profile or refine dx_m"
        )
    k, n_k = k[keep], n_k[keep]
    rng = np.random.default_rng(seed)

    def one(psd: FloatArray) -> FloatArray:
        amp = np.sqrt(2.0 * psd * dn)
        if method == "random_phase":
            coef = amp * np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, size=amp.size))
        else:
            g = rng.standard_normal((2, amp.size))
            coef = amp * (g[0] + 1j * g[1]) / math.sqrt(2.0)
        spec = np.zeros(n_samples // 2 + 1, dtype=complex)
        spec[k] = 0.5 * n_samples * coef
        return np.fft.irfft(spec, n=n_samples)

    sv, sc = spectrum.vertical(n_k), spectrum.cross_level(n_k)
    # fixed draw order: first process, then second, so right/left from one seed are a pair
    if component == "vertical":
        z = one(sv)
    elif component == "cross_level":
        z = (one(sv), one(sc))[1]  # Zv drawn first, as for the rails: the same track's Zc
    elif model == "partial":
        zv, zc = one(sv), one(sc)
        z = zv + zc if component == "right" else zv - zc
    elif model == "correlated":
        z = one(sv + sc)
    else:
        zr, zl = one(sv + sc), one(sv + sc)
        z = zr if component == "right" else zl
    x: np.ndarray = np.arange(n_samples) * dx
    return x, z

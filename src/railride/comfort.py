"""Ride-comfort frequency weightings and indices (EN 12299, ISO 2631-1, Sperling).

SI units inside, Hz at the interfaces: accelerations in m/s^2, one-sided PSDs in
(m/s^2)^2/Hz, frequencies in Hz, times in s.

Frequency weightings
--------------------
All weightings are built from the common stage structure of ISO 8041-1:2017
(Formulae 1-5; identical to ISO 2631-1:1997 Annex A and ISO 2631-4:2001 Annex A),
with ``s = j*2*pi*f`` and ``w_i = 2*pi*f_i``::

    H_h = s^2 / (s^2 + w1 s / Q1 + w1^2)                    high-pass, Q1 = 1/sqrt(2)
    H_l = w2^2 / (s^2 + w2 s / Q2 + w2^2)                   low-pass,  Q2 = 1/sqrt(2)
    H_t = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)           a-v transition
    H_s = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2)   upward step (-> 1 at high f)
    W   = K * H_h * H_l * H_t * H_s

Parameters (``_PARAMS``):

* ``Wb`` ``variant="iso8041"``: f1=0.4, f2=100, f3=f4=16 Hz, Q4=0.55, f5=2.5 Hz,
  Q5=0.9, f6=4 Hz, Q6=0.95, K=1.024 -- ISO 8041 parameter table as reproduced in the
  Larson Davis HVM200 Reference Manual, Table 3.1 ("source: ISO 8041"); identical to
  ISO 2631-4:2001 Table A.1 / BS 6841.  Checked against the ISO 8041 reference value
  |Wb(100 rad/s)| = 0.8126 (``data/standards/iso8041_reference_values.csv``).
* ``Wb`` ``variant="en12299"``: same frequencies, Q4=0.63, Q5=Q6=0.8, written in the EN
  form with K=0.4 on a step that tends to K at DC; 0.4*(4/2.5)^2 = 1.024 converts it to
  the ISO normalisation used here.  Source: two public EN 12299 implementations that
  agree (the EN 12299:2009 text itself was not available); **not checked against the EN
  12299 text**.  It differs from the ISO variant by up to +13 % near 16 Hz.
* ``Wc``: 0.4, 100, 8, 8 Hz, Q4=0.63; ``Wd``: 0.4, 100, 2, 2 Hz, Q4=0.63;
  ``Wk``: 0.4, 100, 12.5, 12.5 Hz, Q4=0.63, f5=2.37, Q5=0.91, f6=3.35, Q6=0.91 --
  ISO 8041 table (HVM200 manual Table 3.1); Wd and Wk also checked against a public
  transcription of ISO 2631-1:1997 Table 3 and Wc/Wd against ISO 8041 reference values.
* ``Wp`` (EN 12299 roll-velocity weighting, input in rad/s): **UNVERIFIED**.  The EN
  12299 definition could not be read in any available source.  Implemented as Wd
  without the 0.4 Hz band-limiting high-pass (f2=100, f3=f4=2 Hz, Q4=0.63, K=1), the
  only definition found (one public implementation, uncited).  Rationale for keeping
  it: roll velocity in curve transitions is quasi-static, so a 0.4 Hz high-pass would
  remove the quantity of interest.  Do not use Wp results for conclusions until it is
  checked against EN 12299:2009 Annex A.

Default Wb variant: ``weighting``/``weight_signal``/``weighted_rms`` use ``"iso8041"``
(ISO 8041-1 is the normative definition of the weighting filters and the only variant
checked against a tabulated value).  The EN 12299 indices (``n_mv*``, ``cc_time``,
``p95_*``) default to ``"en12299"`` because EN 12299's comfort scale is defined with
its own Wb.  Weightings other than Wb are the same in both variants.

Percentile assumption for PSD-based N_MV
----------------------------------------
EN 12299 N_MV uses the 95th percentile of consecutive 5 s rms values; a PSD has no
time information, so ``a_p95 = k95 * a_rms`` with ``a_rms = sqrt(int |W|^2 G df)``.
``p95="gaussian"`` (default) derives ``k95`` for a stationary Gaussian process: the
mean square over a block of T seconds is approximately ``a_rms^2 * chi2_nu / nu`` with
``nu = 2 * B_e * T`` and effective bandwidth ``B_e = (int S_w df)^2 / int S_w^2 df``
(``S_w`` the weighted one-sided PSD; from var(ms_T) = (1/T) int S_w^2 df), so
``k95 = sqrt(chi2.ppf(0.95, nu) / nu) ~= 1 + 1.645 / sqrt(4 B_e T)``.  A float ``p95``
is used as ``k95`` directly (``p95=1.0`` reproduces the common "rms as p95" shortcut).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_float_array, check_number

# scipy.signal / scipy.stats are imported where used: together they cost ~0.4 s at import,
# paid by every workflow job that only needs the frequency-domain weightings.

__all__ = [
    "WB_VARIANTS",
    "WEIGHTING_NAMES",
    "band_rms",
    "block_rms",
    "cc_time",
    "combine_wz",
    "effective_bandwidth",
    "iso2631_comfort_label",
    "iso2631_total_aw",
    "n_mv",
    "n_mv_from_psd",
    "n_mv_label",
    "n_mv_time",
    "n_mvz_from_psd",
    "p95_factor_gaussian",
    "p95_from_psd",
    "sperling_b",
    "sperling_wz",
    "sperling_wz_time",
    "weight_signal",
    "weighted_rms",
    "weighting",
]

WEIGHTING_NAMES = ("Wb", "Wc", "Wd", "Wk", "Wp")
WB_VARIANTS = ("iso8041", "en12299")
_SQRT_HALF = 1.0 / np.sqrt(2.0)

# f in Hz; None = stage absent.  K in the ISO normalisation (upward step -> 1 at high f).
_PARAMS: dict[tuple[str, str | None], dict[str, float | None]] = {
    ("Wb", "iso8041"): dict(
        f1=0.4, f2=100.0, f3=16.0, f4=16.0, Q4=0.55, f5=2.5, Q5=0.9, f6=4.0, Q6=0.95, K=1.024
    ),
    ("Wb", "en12299"): dict(
        f1=0.4,
        f2=100.0,
        f3=16.0,
        f4=16.0,
        Q4=0.63,
        f5=2.5,
        Q5=0.8,
        f6=4.0,
        Q6=0.8,
        K=0.4 * (4.0 / 2.5) ** 2,
    ),
    ("Wc", None): dict(f1=0.4, f2=100.0, f3=8.0, f4=8.0, Q4=0.63),
    ("Wd", None): dict(f1=0.4, f2=100.0, f3=2.0, f4=2.0, Q4=0.63),
    ("Wk", None): dict(
        f1=0.4, f2=100.0, f3=12.5, f4=12.5, Q4=0.63, f5=2.37, Q5=0.91, f6=3.35, Q6=0.91
    ),
    # UNVERIFIED (see module docstring).
    ("Wp", None): dict(f1=None, f2=100.0, f3=2.0, f4=2.0, Q4=0.63),
}

BLOCK_S = 5.0  # EN 12299 rms block / running-rms window, s


# ----------------------------------------------------------------------------- checks
def _canon_name(name) -> str:
    if isinstance(name, str):
        for n in WEIGHTING_NAMES:
            if name.lower() == n.lower():
                return n
    raise ValueError(
        f"name={name!r} is not a known weighting; valid names: "
        f"{', '.join(WEIGHTING_NAMES)} (case-insensitive)"
    )


def _canon_variant(variant, default: str = "iso8041") -> str:
    if variant is None:
        return default
    if isinstance(variant, str) and variant.lower() in WB_VARIANTS:
        return variant.lower()
    raise ValueError(
        f"variant={variant!r} is not a known Wb variant; valid: None, "
        f"{', '.join(repr(v) for v in WB_VARIANTS)}"
    )


def _params(name, variant, default_variant="iso8041") -> dict:
    n = _canon_name(name)
    v = _canon_variant(variant, default_variant)
    return dict(_PARAMS[(n, v) if n == "Wb" else (n, None)])


def _check_grid(f_hz, psd, pname="psd"):
    f = as_float_array("f_hz", f_hz, "Hz")
    g = as_float_array(pname, psd, "(m/s^2)^2/Hz")
    if f.ndim != 1 or f.size < 2:
        raise ValueError(
            f"f_hz must be a 1-D array of at least 2 frequencies (Hz); got shape {f.shape}"
        )
    if not np.all(np.isfinite(f)) or f[0] < 0:
        raise ValueError(f"f_hz must be finite and >= 0 Hz; got min {float(np.nanmin(f))!r}")
    d = np.diff(f)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0))
        raise ValueError(
            f"f_hz must be strictly increasing; f_hz[{i}]={float(f[i])!r} >= "
            f"f_hz[{i + 1}]={float(f[i + 1])!r}"
        )
    if g.shape != f.shape:
        raise ValueError(f"{pname} must have the same shape as f_hz {f.shape}; got {g.shape}")
    if not np.all(np.isfinite(g)):
        raise ValueError(f"{pname} must be finite ((m/s^2)^2/Hz)")
    if np.any(g < 0):
        i = int(np.argmin(g))
        raise ValueError(f"{pname} must be >= 0 ((m/s^2)^2/Hz); {pname}[{i}]={float(g[i])!r}")
    return f, g


def _restrict(f, g, band):
    """Grid and PSD restricted to ``band`` (lo, hi) Hz, edges linearly interpolated."""
    if band is None:
        return f, g
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError):
        raise ValueError(f"band={band!r} must be a pair (f_lo, f_hi) in Hz") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError(f"band={band!r} must satisfy f_lo < f_hi (Hz)")
    if lo < f[0] or hi > f[-1]:
        raise ValueError(
            f"band={band!r} lies outside the frequency grid [{float(f[0])!r}, {float(f[-1])!r}] Hz"
        )
    inner = (f > lo) & (f < hi)
    fb = np.concatenate(([lo], f[inner], [hi]))
    gb = np.concatenate(([np.interp(lo, f, g)], g[inner], [np.interp(hi, f, g)]))
    return fb, gb


def _check_signal(x, pname):
    a = as_float_array(pname, x, "m/s^2")
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{pname} must be a non-empty 1-D array; got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{pname} must be finite")
    return a


# ------------------------------------------------------------------ analogue stages
def _stages(p: dict):
    """Analogue stages as (b, a) polynomials in s (descending powers), overall gain K
    folded into the last stage.  Each entry: (b, a, corner frequencies in Hz)."""
    # (numerator, denominator, corner frequencies) per stage
    out: list[tuple[list[float], list[float], tuple[float, ...]]] = []
    if p.get("f1"):
        w1 = 2 * np.pi * p["f1"]
        out.append(([1.0, 0.0, 0.0], [1.0, w1 / _SQRT_HALF, w1**2], (p["f1"],)))
    if p.get("f2"):
        w2 = 2 * np.pi * p["f2"]
        out.append(([w2**2], [1.0, w2 / _SQRT_HALF, w2**2], (p["f2"],)))
    if p.get("f4"):
        w4 = 2 * np.pi * p["f4"]
        if p.get("f3"):
            w3 = 2 * np.pi * p["f3"]
            b = [w4**2 / w3, w4**2]
            corners: tuple[float, ...] = (p["f3"], p["f4"])
        else:
            b = [w4**2]
            corners = (p["f4"],)
        out.append((b, [1.0, w4 / p["Q4"], w4**2], corners))
    if p.get("f5"):
        w5, w6 = 2 * np.pi * p["f5"], 2 * np.pi * p["f6"]
        out.append(([1.0, w5 / p["Q5"], w5**2], [1.0, w6 / p["Q6"], w6**2], (p["f5"], p["f6"])))
    b, a, c = out[-1]
    out[-1] = (list(np.asarray(b, float) * p.get("K", 1.0)), a, c)
    return out


def weighting(name: str, f_hz: ArrayLike, variant: str | None = None) -> np.ndarray:
    """Complex gain of a frequency weighting at arbitrary frequencies.

    Parameters
    ----------
    name : {"Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting (case-insensitive).  Wb vertical (EN 12299 / ISO 2631-4), Wd
        horizontal, Wc seat back x, Wk ISO 2631-1 vertical, Wp roll velocity
        (UNVERIFIED definition, see module docstring).
    f_hz : array_like
        Frequencies, Hz, >= 0 (any shape).
    variant : {None, "iso8041", "en12299"}
        Wb constants; None means "iso8041".  No effect on the other weightings.

    Returns
    -------
    numpy.ndarray of complex
        Dimensionless complex gain W(j 2 pi f), same shape as ``f_hz``.

    Notes
    -----
    Formula and constants: ISO 8041-1:2017 Formulae 1-5 (module docstring).

    Raises
    ------
    ValueError
        For an unknown weighting or variant, or a negative or non-finite frequency.
    """
    p = _params(name, variant)
    f = as_float_array("f_hz", f_hz, "Hz")
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("f_hz must be finite and >= 0 Hz")
    s = 2j * np.pi * f
    h = np.ones_like(s)
    for b, a, _ in _stages(p):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


def _digital_sos(name, fs_hz, variant, default_variant="iso8041"):
    """Second-order sections of the causal digital weighting: the matched design of
    :func:`railride.weighting_filters.design_sos` (poles mapped exactly, numerator fitted to
    the analogue response up to fs/4)."""
    from .weighting_filters import design_sos

    return design_sos(name, fs_hz, _canon_variant(variant, default_variant))


def weight_signal(name: str, x: ArrayLike, fs_hz: float, variant: str | None = None) -> np.ndarray:
    """Apply a frequency weighting to a sampled signal with a causal digital filter.

    Parameters
    ----------
    name : {"Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting, see :func:`weighting`.
    x : array_like, 1-D
        Signal (acceleration in m/s^2; roll velocity in rad/s for Wp), uniformly
        sampled, zero initial state assumed.
    fs_hz : float
        Sampling frequency, Hz.  Corners f1, f3..f6 must lie at or below fs_hz/4
        (:func:`railride.weighting_filters.min_sample_rate`; Wb: 64 Hz).
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "iso8041").

    Returns
    -------
    numpy.ndarray
        Weighted signal, same unit and length as ``x``.

    Notes
    -----
    The filter is :func:`railride.weighting_filters.design_sos`: the analogue poles mapped
    exactly, the numerator fitted to the analogue response, within 0.6 % in magnitude and
    0.11 deg in phase up to fs/4 for fs >= 200 Hz (1.4 % for 64-100 Hz); run causally
    (``scipy.signal.sosfilt``). Zero-phase (forward-backward) filtering is never used, as it
    would apply |W|^2.
    """
    a = _check_signal(x, "x")
    sos = _digital_sos(name, fs_hz, variant)
    from scipy import signal

    return signal.sosfilt(sos, a)


# --------------------------------------------------------------------- PSD indices
def weighted_rms(
    f_hz: ArrayLike,
    psd: ArrayLike,
    name: str | None = None,
    band: tuple[float, float] | None = None,
    variant: str | None = None,
) -> float:
    """Rms of a (weighted) acceleration from its one-sided PSD.

    ``a = sqrt( int |W(f)|^2 G(f) df )`` by the trapezoid rule on the given grid.

    Parameters
    ----------
    f_hz : array_like, 1-D
        Strictly increasing frequencies, Hz, >= 0 (non-uniform allowed).
    psd : array_like, 1-D
        One-sided PSD on ``f_hz``, (m/s^2)^2/Hz, >= 0.
    name : {None, "Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting; None = unweighted.
    band : (float, float) or None
        (f_lo, f_hi) in Hz restricting the integral; must lie within the grid.  The
        PSD is linearly interpolated at the band edges.
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "iso8041").

    Returns
    -------
    float
        Rms value, m/s^2.
    """
    f, g = _check_grid(f_hz, psd)
    f, g = _restrict(f, g, band)
    w2 = 1.0 if name is None else np.abs(weighting(name, f, variant)) ** 2
    return float(np.sqrt(np.trapezoid(w2 * g, f)))


def band_rms(f_hz: ArrayLike, psd: ArrayLike, f_lo: float, f_hi: float) -> float:
    """Unweighted rms of an acceleration PSD over a band.

    Parameters
    ----------
    f_hz : array_like, 1-D
        Strictly increasing frequencies, Hz, >= 0 (non-uniform allowed).
    psd : array_like, 1-D
        One-sided PSD on ``f_hz``, (m/s^2)^2/Hz, >= 0.
    f_lo, f_hi : float
        Band, Hz (within the grid).

    Returns
    -------
    float
        Rms, m/s^2.
    """
    return weighted_rms(f_hz, psd, None, band=(f_lo, f_hi))


def effective_bandwidth(
    f_hz: ArrayLike,
    psd: ArrayLike,
    name: str | None = None,
    band: tuple[float, float] | None = None,
    variant: str | None = None,
) -> float:
    """Effective (statistical) bandwidth ``B_e = (int S_w df)^2 / int S_w^2 df``.

    Of the weighted one-sided PSD ``S_w = |W|^2 G``, by the trapezoid rule on the grid.

    Parameters
    ----------
    f_hz : array_like, 1-D
        Strictly increasing frequencies, Hz, >= 0 (non-uniform allowed).
    psd : array_like, 1-D
        One-sided PSD G on ``f_hz``, (m/s^2)^2/Hz, >= 0.
    name : {None, "Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting W; None = unweighted.
    band : (float, float) or None
        (f_lo, f_hi) in Hz restricting the integral (within the grid); None: the whole grid.
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "iso8041").

    Returns
    -------
    float
        B_e, Hz.

    Raises
    ------
    ValueError
        If the PSD is zero everywhere in the band.
    """
    f, g = _check_grid(f_hz, psd)
    f, g = _restrict(f, g, band)
    w2 = 1.0 if name is None else np.abs(weighting(name, f, variant)) ** 2
    sw = w2 * g
    m1 = np.trapezoid(sw, f)
    m2 = np.trapezoid(sw**2, f)
    if m2 <= 0:
        raise ValueError("psd is zero everywhere in the band; effective bandwidth undefined")
    return float(m1**2 / m2)


def p95_factor_gaussian(b_e_hz: float, block_s: float = BLOCK_S, q: float = 0.95) -> float:
    """Ratio of the q-quantile of T-second block rms values to the overall rms for a
    stationary Gaussian process of effective bandwidth ``b_e_hz`` (Hz).

    Block mean square ~ sigma^2 chi2_nu / nu with nu = 2 B_e T, hence
    ``k = sqrt(chi2.ppf(q, nu) / nu)`` (~ 1 + 1.645/sqrt(4 B_e T) for large B_e T).

    Parameters
    ----------
    b_e_hz : float
        Effective bandwidth, Hz (see :func:`effective_bandwidth`).
    block_s : float
        Block length T, s (EN 12299: 5 s).
    q : float
        Quantile, a probability in (0, 1) (EN 12299: 0.95).

    Returns
    -------
    float
        Dimensionless factor k.

    Raises
    ------
    ValueError
        For ``q`` outside (0, 1).
    """
    be = check_number("b_e_hz", b_e_hz, 0.0, unit="Hz", open_lo=True)
    t = check_number("block_s", block_s, 0.0, unit="s", open_lo=True)
    if not 0 < q < 1:
        raise ValueError(f"q={q!r} must be in (0, 1)")
    nu = 2.0 * be * t
    from scipy import stats

    return float(np.sqrt(stats.chi2.ppf(q, nu) / nu))


def p95_from_psd(
    f_hz: ArrayLike,
    psd: ArrayLike,
    name: str,
    p95: str | float = "gaussian",
    band: tuple[float, float] | None = None,
    variant: str | None = None,
    block_s: float = BLOCK_S,
) -> float:
    """Estimate of the 95th percentile of 5 s rms values of a weighted acceleration.

    Parameters
    ----------
    f_hz, psd : array_like
        Grid (Hz) and one-sided PSD ((m/s^2)^2/Hz), see :func:`weighted_rms`.
    name : str
        Weighting (EN 12299: "Wd" for x, y; "Wb" for z).
    p95 : "gaussian" or float
        "gaussian": k95 from :func:`p95_factor_gaussian` with the weighted PSD's
        effective bandwidth; a float >= 1 is used as k95 directly.
    band : (float, float) or None
        Integration band, Hz.
    variant : {None, "iso8041", "en12299"}
        Wb constants; None means "en12299" here.
    block_s : float
        Block length, s.

    Returns
    -------
    float
        a_p95 estimate, m/s^2.

    Raises
    ------
    ValueError
        For ``p95`` neither "gaussian" nor a number >= 1.
    """
    v = _canon_variant(variant, "en12299")
    a = weighted_rms(f_hz, psd, name, band=band, variant=v)
    if isinstance(p95, str):
        if p95 != "gaussian":
            raise ValueError(f"p95={p95!r} must be 'gaussian' or a number >= 1")
        if a == 0:
            return 0.0
        k = p95_factor_gaussian(effective_bandwidth(f_hz, psd, name, band, v), block_s)
    else:
        k = float(p95)
        if not np.isfinite(k) or k < 1:
            raise ValueError(f"p95={p95!r} must be 'gaussian' or a number >= 1")
    return k * a


def n_mv(a_xp95: float, a_yp95: float, a_zp95: float) -> float:
    """EN 12299 mean comfort, standard method.

    ``N_MV = 6 sqrt(a_XP95^2 + a_YP95^2 + a_ZP95^2)`` with the 95th percentiles of
    5 s rms values of floor accelerations weighted Wd (x, y) and Wb (z).

    Parameters
    ----------
    a_xp95, a_yp95, a_zp95 : float
        The 95th percentiles along x, y, z, m/s^2 (>= 0).

    Returns
    -------
    float
        N_MV, dimensionless.

    Raises
    ------
    ValueError
        For a negative or non-finite value.
    """
    vals = []
    for nm, v in (("a_xp95", a_xp95), ("a_yp95", a_yp95), ("a_zp95", a_zp95)):
        x = float(v)
        if not np.isfinite(x) or x < 0:
            raise ValueError(f"{nm}={v!r} must be a finite acceleration >= 0 m/s^2")
        vals.append(x)
    return float(6.0 * np.sqrt(sum(x * x for x in vals)))


def n_mv_from_psd(
    f_hz: ArrayLike,
    psd_x: ArrayLike,
    psd_y: ArrayLike,
    psd_z: ArrayLike,
    p95: str | float = "gaussian",
    band: tuple[float, float] | None = None,
    variant: str | None = "en12299",
) -> float:
    """PSD-based estimate of EN 12299 N_MV.

    Each a_p95 is :func:`p95_from_psd` (Wd for x and y, Wb for z) with the stated ``p95``
    assumption; then :func:`n_mv`.

    Parameters
    ----------
    f_hz : array_like, 1-D
        Strictly increasing frequencies, Hz, >= 0 (non-uniform allowed).
    psd_x, psd_y, psd_z : array_like, 1-D
        One-sided floor acceleration PSDs along x, y, z on ``f_hz``, (m/s^2)^2/Hz.
    p95 : "gaussian" or float
        How a_p95 follows from the rms (:func:`p95_from_psd`).
    band : (float, float) or None
        (f_lo, f_hi) in Hz restricting the integral (within the grid); None: the whole grid.
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "en12299" here).

    Returns
    -------
    float
        N_MV, dimensionless.
    """
    ax = p95_from_psd(f_hz, psd_x, "Wd", p95, band, variant)
    ay = p95_from_psd(f_hz, psd_y, "Wd", p95, band, variant)
    az = p95_from_psd(f_hz, psd_z, "Wb", p95, band, variant)
    return n_mv(ax, ay, az)


def n_mvz_from_psd(
    f_hz: ArrayLike,
    psd_z: ArrayLike,
    p95: str | float = "gaussian",
    band: tuple[float, float] | None = None,
    variant: str | None = "en12299",
) -> float:
    """Vertical part of N_MV from a PSD: ``N_MVZ = 6 a_ZP95^Wb``.

    Parameters
    ----------
    f_hz : array_like, 1-D
        Strictly increasing frequencies, Hz, >= 0 (non-uniform allowed).
    psd_z : array_like, 1-D
        One-sided vertical floor acceleration PSD on ``f_hz``, (m/s^2)^2/Hz.
    p95 : "gaussian" or float
        How a_p95 follows from the rms (:func:`p95_from_psd`).
    band : (float, float) or None
        (f_lo, f_hi) in Hz restricting the integral (within the grid); None: the whole grid.
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "en12299" here).

    Returns
    -------
    float
        N_MVZ, dimensionless.
    """
    return 6.0 * p95_from_psd(f_hz, psd_z, "Wb", p95, band, variant)


def n_mv_label(n: float) -> str:
    """EN 12299:2009 N_MV scale.

    <1.5 very comfortable, [1.5, 2.5) comfortable, [2.5, 3.5) medium, [3.5, 4.5)
    uncomfortable, >=4.5 very uncomfortable.

    Parameters
    ----------
    n : float
        N_MV (dimensionless, >= 0).

    Returns
    -------
    str
        The label.

    Raises
    ------
    ValueError
        For a negative or non-finite value.
    """
    x = float(n)
    if not np.isfinite(x) or x < 0:
        raise ValueError(f"n={n!r} must be a finite N_MV value >= 0")
    for lim, lab in (
        (1.5, "very comfortable"),
        (2.5, "comfortable"),
        (3.5, "medium"),
        (4.5, "uncomfortable"),
    ):
        if x < lim:
            return lab
    return "very uncomfortable"


# ---------------------------------------------------------------- time-series indices
def block_rms(x: ArrayLike, fs_hz: float, block_s: float = BLOCK_S) -> np.ndarray:
    """Rms of consecutive non-overlapping blocks of ``block_s`` seconds.

    An incomplete final block is discarded.

    Parameters
    ----------
    x : array_like, 1-D
        Signal (any unit, e.g. m/s^2), finite.
    fs_hz : float
        Sample rate, Hz (> 0).
    block_s : float
        Block length, s (> 0; EN 12299: 5 s).

    Returns
    -------
    ndarray
        One rms per whole block, unit of ``x``.

    Raises
    ------
    ValueError
        If ``x`` is shorter than one block.
    """
    a = _check_signal(x, "x")
    fs = check_number("fs_hz", fs_hz, 0.0, unit="Hz", open_lo=True)
    n = round(check_number("block_s", block_s, 0.0, unit="s", open_lo=True) * fs)
    nb = a.size // n
    if nb < 1:
        raise ValueError(
            f"x has {a.size} samples, fewer than one block of {n} samples ({block_s} s at {fs} Hz)"
        )
    return np.sqrt(np.mean(a[: nb * n].reshape(nb, n) ** 2, axis=1))


def n_mv_time(
    ax: ArrayLike,
    ay: ArrayLike,
    az: ArrayLike,
    fs_hz: float,
    variant: str | None = "en12299",
    block_s: float = BLOCK_S,
) -> float:
    """EN 12299 N_MV from floor acceleration time series.

    Each signal is weighted causally (Wd for x and y, Wb for z, :func:`weight_signal`), cut
    into consecutive 5 s blocks (:func:`block_rms`), and the 95th percentile of the block rms
    values is taken with ``numpy.percentile`` (linear interpolation). EN 12299 uses 60 blocks
    (5 min).

    Parameters
    ----------
    ax, ay, az : array_like, 1-D
        Floor accelerations along x, y, z, m/s^2, sampled at ``fs_hz``.
    fs_hz : float
        Sample rate, Hz.
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "en12299" here).
    block_s : float
        Block length, s.

    Returns
    -------
    float
        N_MV, dimensionless.
    """
    v = _canon_variant(variant, "en12299")
    p = []
    for nm, sig, w in (("ax", ax, "Wd"), ("ay", ay, "Wd"), ("az", az, "Wb")):
        a = _check_signal(sig, nm)
        p.append(float(np.percentile(block_rms(weight_signal(w, a, fs_hz, v), fs_hz, block_s), 95)))
    return n_mv(*p)


def cc_time(
    a: ArrayLike,
    fs_hz: float,
    axis: str,
    variant: str | None = "en12299",
    window_s: float = BLOCK_S,
) -> np.ndarray:
    """EN 12299 continuous comfort Cc(t): running rms over the last 5 s of the weighted
    floor acceleration (Wd for ``axis`` "x"/"y", Wb for "z").

    Parameters
    ----------
    a : array_like, 1-D
        Floor acceleration, m/s^2.
    fs_hz : float
        Sampling frequency, Hz.
    axis : {"x", "y", "z"}
        Direction.
    variant : {None, "iso8041", "en12299"}
        Wb constants (default "en12299").
    window_s : float
        Running window, s.

    Returns
    -------
    numpy.ndarray
        Cc(t_i) in m/s^2 for each sample; NaN until a full window is available.

    Raises
    ------
    ValueError
        For an axis other than x, y, z.
    """
    if not isinstance(axis, str) or axis.lower() not in ("x", "y", "z"):
        raise ValueError(f"axis={axis!r} must be one of 'x', 'y', 'z'")
    w = "Wb" if axis.lower() == "z" else "Wd"
    aw = weight_signal(w, a, fs_hz, _canon_variant(variant, "en12299"))
    n = round(check_number("window_s", window_s, 0.0, unit="s", open_lo=True) * float(fs_hz))
    c = np.concatenate(([0.0], np.cumsum(aw**2)))
    out = np.full(aw.size, np.nan)
    if aw.size >= n:
        out[n - 1 :] = np.sqrt(np.maximum(c[n:] - c[:-n], 0.0) / n)
    return out


# ------------------------------------------------------------------------- Sperling
def sperling_b(f_hz: ArrayLike, direction: str = "vertical") -> np.ndarray:
    """Sperling weighting B(f).

    B_s(f) = 0.588 sqrt((1.911 f^2 + (0.25 f^2)^2) / ((1 - 0.2777 f^2)^2
    + (1.563 f - 0.0368 f^3)^2)) vertical; B_w = 1.25 B_s lateral
    (the Sperling/ORE form as given by two public ride-comfort references that agree; hand
    check: a 4 Hz vertical sine of 0.5 m/s^2 amplitude gives Wz ~ 3.0).

    Parameters
    ----------
    f_hz : array_like
        Frequencies, Hz (finite, >= 0).
    direction : {"vertical", "lateral"}
        Which weighting.

    Returns
    -------
    ndarray
        B(f), dimensionless, shape of ``f_hz``.

    Raises
    ------
    ValueError
        For an unknown direction or a negative or non-finite frequency.
    """
    if direction not in ("vertical", "lateral"):
        raise ValueError(f"direction={direction!r} must be 'vertical' or 'lateral'")
    f = as_float_array("f_hz", f_hz, "Hz")
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ValueError("f_hz must be finite and >= 0 Hz")
    b = 0.588 * np.sqrt(
        (1.911 * f**2 + (0.25 * f**2) ** 2)
        / ((1 - 0.2777 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2)
    )
    return b * (1.25 if direction == "lateral" else 1.0)


def sperling_wz(
    f_hz: ArrayLike,
    psd: ArrayLike,
    direction: str = "vertical",
    band: tuple[float, float] | None = None,
) -> float:
    """Sperling ride index from a one-sided acceleration PSD.

    ``Wz = (2e4 * int B(f)^2 G(f) df)^0.15`` with G in (m/s^2)^2/Hz: the factor
    2e4 = 2 (amplitude^2 / mean square) x 1e4 ((cm/s^2)^2 per (m/s^2)^2), so a
    sinusoid of amplitude A (cm/s^2) gives Wz = (A B(f))^0.3, Sperling's
    Wz = (A^3 B^3)^0.1. Trapezoid rule on the grid.

    Parameters
    ----------
    f_hz : array_like, 1-D
        Strictly increasing frequencies, Hz, >= 0 (non-uniform allowed).
    psd : array_like, 1-D
        One-sided acceleration PSD G on ``f_hz``, (m/s^2)^2/Hz, >= 0.
    direction : {"vertical", "lateral"}
        Which Sperling weighting (:func:`sperling_b`).
    band : (float, float) or None
        (f_lo, f_hi) in Hz restricting the integral (within the grid); None: the whole grid.

    Returns
    -------
    float
        Wz, dimensionless.
    """
    f, g = _check_grid(f_hz, psd)
    f, g = _restrict(f, g, band)
    return float((2e4 * np.trapezoid(sperling_b(f, direction) ** 2 * g, f)) ** 0.15)


def sperling_wz_time(a: ArrayLike, fs_hz: float, direction: str = "vertical") -> float:
    """Sperling Wz of an acceleration record: :func:`sperling_wz`'s PSD form applied to the
    record's one-sided power spectrum.

    The spectrum is ``scipy.signal.periodogram`` with a rectangular window, the mean removed
    and ``scaling="spectrum"`` (power per bin, m^2/s^4), so that by Parseval
    ``Wz = (2e4 sum_k B(f_k)^2 P_k)^0.15``.

    Parameters
    ----------
    a : array_like
        Acceleration record, m/s^2 (1-D, finite).
    fs_hz : float
        Sample rate, Hz (> 0).
    direction : {"vertical", "lateral"}
        Which Sperling weighting B(f) (:func:`sperling_b`).

    Returns
    -------
    float
        Wz (dimensionless).

    Raises
    ------
    ValueError
        For an empty, multi-dimensional or non-finite record, or ``fs_hz`` not > 0.
    """
    from scipy.signal import periodogram  # ~0.3 s to import: only where needed

    x = _check_signal(a, "a")
    fs = check_number("fs_hz", fs_hz, 0.0, unit="Hz", open_lo=True)
    f, power = periodogram(x, fs, window="boxcar", detrend="constant", scaling="spectrum")
    ms_w = np.sum(sperling_b(f, direction) ** 2 * power)
    return float((2e4 * ms_w) ** 0.15)


def combine_wz(values: Sequence[float]) -> float:
    """Combine Sperling Wz values of components: ``(sum Wz_i^10)^(1/10)``.

    Parameters
    ----------
    values : sequence of float
        Wz of each component (dimensionless, >= 0).

    Returns
    -------
    float
        The combined Wz (dimensionless).

    Raises
    ------
    ValueError
        For an empty, multi-dimensional, negative or non-finite sequence.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)) or np.any(v < 0):
        raise ValueError(
            f"values={values!r} must be a non-empty 1-D sequence of finite Wz values >= 0"
        )
    return float(np.sum(v**10) ** 0.1)


# ------------------------------------------------------------------------ ISO 2631-1
def iso2631_total_aw(
    a_wx: float, a_wy: float, a_wz: float, kx: float = 1.0, ky: float = 1.0, kz: float = 1.0
) -> float:
    """ISO 2631-1 vibration total value ``sqrt(kx^2 a_wx^2 + ky^2 a_wy^2 + kz^2 a_wz^2)``.

    Parameters
    ----------
    a_wx, a_wy, a_wz : float
        Weighted rms accelerations along x, y, z, m/s^2 (>= 0).
    kx, ky, kz : float
        Multiplying factors (dimensionless; 1 for comfort on the seat/floor).

    Returns
    -------
    float
        The vibration total value, m/s^2.

    Raises
    ------
    ValueError
        For a negative or non-finite acceleration.
    """
    vals = [float(a_wx), float(a_wy), float(a_wz)]
    if any((not np.isfinite(v)) or v < 0 for v in vals):
        raise ValueError(f"a_w values {vals!r} must be finite and >= 0 m/s^2")
    return float(np.sqrt((kx * vals[0]) ** 2 + (ky * vals[1]) ** 2 + (kz * vals[2]) ** 2))


_ISO2631_ZONES = (  # ISO 2631-1:1997 Annex C.2.3 (public transport); overlapping zones
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, np.inf, "extremely uncomfortable"),
)


def iso2631_comfort_label(a_w: float) -> str:
    """ISO 2631-1:1997 Annex C comfort reaction for a weighted rms ``a_w`` (m/s^2).

    Zones overlap (e.g. 0.5-0.63 m/s^2 is "a little uncomfortable or fairly
    uncomfortable"); all applicable labels are joined with " or ".  Zone limits:
    <0.315, 0.315-0.63, 0.5-1, 0.8-1.6, 1.25-2.5, >2 m/s^2 (0.315 and 0.63 from [2],
    the rest from memory of the standard; not re-read).

    Parameters
    ----------
    a_w : float
        Weighted rms acceleration, m/s^2 (>= 0).

    Returns
    -------
    str
        The applicable labels joined with " or ".

    Raises
    ------
    ValueError
        For a negative or non-finite value.
    """
    x = float(a_w)
    if not np.isfinite(x) or x < 0:
        raise ValueError(f"a_w={a_w!r} must be a finite acceleration >= 0 m/s^2")
    labs = [lab for lo, hi, lab in _ISO2631_ZONES if (lo <= x < hi) or (lo == 0 and x < hi)]
    return " or ".join(labs)

"""Causal digital frequency-weighting filters that follow the analogue weighting up to fs/4.

The weightings of :mod:`railride.comfort` are analogue transfer functions (ISO 8041-1:2017
Formulae 1-5). A measured record is sampled at ``fs`` (often 200-500 Hz), and the band-limiting
100 Hz low-pass then sits at or near the Nyquist frequency, where the bilinear transform
compresses the frequency axis: with prewarped corners it gave -9.9 % (Wb) and -12 % (Wd) at
40 Hz for fs = 200 Hz. This module designs the digital filter instead as a *matched* IIR:

* **poles** mapped exactly, ``p_d = exp(p_a / fs)`` for every analogue pole ``p_a`` of every
  stage (the impulse response decays as the analogue one does);
* **zeros**: the double zero of the 0.4 Hz high-pass at s = 0 kept exactly (z = 1, so the
  filter blocks DC); the remaining numerator, a polynomial of degree ``n_poles - 2 + 2`` in
  ``u = 1 - z^-1`` (well conditioned at low frequency), is the linear least-squares fit of the
  *relative complex* error ``(H_d(f) - W(f)) / W(f)`` on a grid of frequencies: 800
  logarithmically and 800 linearly spaced points from ``min(0.01, f1/40)`` Hz to ``fs/4``
  (weight 1), and 200 points from fs/4 to 0.45 fs (weight ``0.03``, which keeps the response
  above fs/4 bounded without spoiling the fit below). With the poles fixed the relative error is
  linear in the numerator coefficients, so the fit is one ``numpy.linalg.lstsq`` call.
  The numerator has two zeros more than the poles: the filter carries one extra section with
  both poles at z = 0 (a delay of two samples, which the phase fit absorbs).

Measured error against the analogue response (``tests/test_weighting_filters.py`` computes it
on 3000 logarithmically spaced points from 0.05 Hz to fs/4 and 500 from fs/4 to 0.45 fs; the
largest over Wb (both variants), Wd, Wk, Wc, Wp at the rates min, 100, 200, 256, 400, 1000,
5000 and 20000 Hz):

==========  ======================  ==================  ======================
fs (Hz)     max |magnitude error|   max |phase error|   max |magnitude error|
            to fs/4                 to fs/4             fs/4 .. 0.45 fs
==========  ======================  ==================  ======================
min - 100   1.42 %                  0.480 deg           74.1 %
200         0.577 %                 0.109 deg           43.5 %
256         0.359 %                 0.0700 deg          17.7 %
400-20000   0.133 %                 0.0606 deg          45.1 %
==========  ======================  ==================  ======================

(at fs = 200 Hz: Wb +0.04 % at 10 Hz, -0.05 % at 20 Hz, -0.18 % at 40 Hz; Wd +0.05 %,
-0.03 %, -0.14 %).

ISO 8041-1's tolerances on a weighting are of the order of +-0.5 dB (6 %) in the middle of the
band and wider at its edges, so the filters are well inside them up to fs/4. Above fs/4 the
response is not controlled: a record is evaluated to the stated accuracy only when its
weighted content above fs/4 is small (true of car-body floor accelerations, whose spectra
fall steeply above 20 Hz, and of any record whose anti-aliasing filter cuts at fs/4). The
old bilinear design (corners prewarped) is not kept: at fs = 1000 Hz it was already 48 % off
at fs/4.

Sample rate: every corner of a weighting other than the band-limiting low-pass f2 must lie at
or below fs/4 (Wb: fs >= 64 Hz, Wk: 50 Hz, Wc: 32 Hz, Wd and Wp: 8 Hz).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from ._checks import check_number

__all__ = ["FIT_TOP", "design_sos", "min_sample_rate", "response_error"]

#: Upper end of the accurately fitted band, as a fraction of the sample rate.
FIT_TOP = 0.25
#: Upper end of the loosely weighted band above it, and its weight.
_GUARD_TOP, _GUARD_WEIGHT = 0.45, 0.03
_N_GRID = 800


def _analogue(name: str, variant: str | None):
    from .comfort import _params, _stages

    p = _params(name, variant)
    return p, _stages(p)


def min_sample_rate(name: str, variant: str | None = None) -> float:
    """Lowest sample rate for which :func:`design_sos` accepts a weighting.

    Parameters
    ----------
    name : {"Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting (:func:`railride.comfort.weighting`).
    variant : {None, "iso8041", "en12299"}
        Wb constants.

    Returns
    -------
    float
        ``4 * max(f1, f3, f4, f5, f6)``, Hz: every corner but the band limit f2 at or below fs/4.
    """
    p, _ = _analogue(name, variant)
    return 4.0 * max(p[k] for k in ("f1", "f3", "f4", "f5", "f6") if p.get(k))


@lru_cache(maxsize=64)
def _design(name: str, fs: float, variant: str | None) -> np.ndarray:
    from scipy import signal

    p, stages = _analogue(name, variant)
    f_lo = min(0.01, (p.get("f1") or 0.4) / 40.0)
    f_in = np.unique(
        np.concatenate(
            (np.geomspace(f_lo, FIT_TOP * fs, _N_GRID), np.linspace(f_lo, FIT_TOP * fs, _N_GRID))
        )
    )
    f_up = np.linspace(FIT_TOP * fs, _GUARD_TOP * fs, 201)[1:]
    f = np.concatenate((f_in, f_up))
    weight = np.concatenate((np.ones(f_in.size), np.full(f_up.size, _GUARD_WEIGHT)))
    s = 2j * np.pi * f
    z_inv = np.exp(-s / fs)
    u = 1.0 - z_inv
    target = np.ones_like(s)
    poles_s: list[complex] = []
    for b, a, _ in stages:
        target = target * np.polyval(b, s) / np.polyval(a, s)
        poles_s.extend(np.roots(a))
    poles_z = np.exp(np.array(poles_s) / fs)
    den = np.prod(1.0 - poles_z[None, :] * z_inv[:, None], axis=1)
    high_pass = bool(p.get("f1"))
    fixed = u**2 if high_pass else np.ones_like(u)
    degree = poles_z.size - (2 if high_pass else 0) + 2  # free numerator degree in u
    # relative error (fixed * sum c_k u^k / den - W) / W, linear in c
    scale = weight * np.abs(fixed) / np.abs(target * den)
    basis = np.stack([u**k for k in range(degree + 1)], axis=1) * scale[:, None]
    rhs = target * den / fixed * scale
    mat = np.concatenate((basis.real, basis.imag))
    vec = np.concatenate((rhs.real, rhs.imag))
    norm = np.linalg.norm(mat, axis=0)
    c = np.linalg.lstsq(mat / norm, vec, rcond=None)[0] / norm
    roots_u = np.roots(
        c[::-1]
    )  # numerator = c_n prod(u - r) = c_n prod(1 - r) prod(1 - z^-1/(1-r))
    zeros = np.concatenate((1.0 / (1.0 - roots_u), np.ones(2) if high_pass else np.zeros(0)))
    gain = float(np.real(c[-1] * np.prod(1.0 - roots_u)))
    n_extra = zeros.size - poles_z.size
    poles_all = np.concatenate((poles_z, np.zeros(max(n_extra, 0))))
    zeros_all = np.concatenate((zeros, np.zeros(max(-n_extra, 0))))
    sos = signal.zpk2sos(zeros_all, poles_all, gain)
    sos.setflags(write=False)
    return sos


def design_sos(name: str, fs_hz: float, variant: str | None = None) -> np.ndarray:
    """Second-order sections of the matched digital weighting (module docstring).

    Parameters
    ----------
    name : {"Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting (:func:`railride.comfort.weighting`, case-insensitive).
    fs_hz : float
        Sample rate, Hz (>= :func:`min_sample_rate`).
    variant : {None, "iso8041", "en12299"}
        Wb constants (None: "iso8041").

    Returns
    -------
    numpy.ndarray, shape (n_sections, 6)
        ``scipy.signal.sosfilt`` sections (a fresh copy of the design cached per name, rate
        and variant).

    Raises
    ------
    ValueError
        For an unknown weighting or variant, or ``fs_hz`` below :func:`min_sample_rate`.
    """
    from .comfort import _canon_name, _canon_variant

    n = _canon_name(name)
    v = _canon_variant(variant) if n == "Wb" else None
    fs = check_number("fs_hz", fs_hz, 0.0, unit="Hz", open_lo=True)
    need = min_sample_rate(n, v)
    if fs < need:
        raise ValueError(
            f"fs_hz={fs_hz!r} too low for {n}: every corner but the 100 Hz band limit must lie "
            f"at or below fs_hz/4; use fs_hz >= {need:g} Hz"
        )
    return _design(n, fs, v).copy()


def response_error(
    name: str, fs_hz: float, f_hz: ArrayLike, variant: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Error of the digital weighting against the analogue one.

    Parameters
    ----------
    name : {"Wb", "Wc", "Wd", "Wk", "Wp"}
        Weighting.
    fs_hz : float
        Sample rate, Hz.
    f_hz : array_like
        Frequencies, Hz (0 < f < fs/2).
    variant : {None, "iso8041", "en12299"}
        Wb constants.

    Returns
    -------
    magnitude : ndarray
        ``|H_d| / |W| - 1`` (dimensionless), shape of ``f_hz``.
    phase_deg : ndarray
        ``angle(H_d / W)`` in degrees.
    """
    from scipy import signal

    from .comfort import weighting

    f = np.asarray(f_hz, dtype=float)
    _, h = signal.sosfreqz(design_sos(name, fs_hz, variant), worN=f.ravel(), fs=float(fs_hz))
    w = weighting(name, f.ravel(), variant)
    ratio = (h / w).reshape(f.shape)
    return np.abs(ratio) - 1.0, np.degrees(np.angle(ratio))

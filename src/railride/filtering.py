"""Geometric filtering: the frequencies at which the wheelbase and bogie spacing cancel the
track input (paper Eqs. 32-33), and the anti-peaks of a PSD that they explain.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["averaging_frequencies", "find_anti_peaks"]


def averaging_frequencies(
    spacing_m: float, v_m_s: float, f_max_hz: float, kind: str = "bounce"
) -> np.ndarray:
    """Frequencies at which two equal inputs ``spacing_m`` apart cancel (Eqs. 32-33).

    ``kind="bounce"``: in-phase (bounce, symmetric) excitation vanishes at
    ``(2m + 1) v / (2 spacing)``; with spacing = 2 Lb this is Eq. 32 ``(2m+1) v / (4 Lb)``, with
    spacing = 2 Lw Eq. 33. ``kind="pitch"``: antisymmetric excitation vanishes at ``m v / spacing``
    (m >= 1).

    Parameters
    ----------
    spacing_m : float
        Distance between the two inputs (bogie centres or wheelsets), m (> 0).
    v_m_s : float
        Speed, m/s (> 0).
    f_max_hz : float
        Highest frequency returned, Hz (> 0).
    kind : {"bounce", "pitch"}
        Symmetric or antisymmetric excitation.

    Returns
    -------
    ndarray
        The frequencies up to ``f_max_hz``, Hz, increasing.

    Raises
    ------
    ValueError
        For a non-positive spacing, speed or frequency, or an unknown kind.
    """
    if not spacing_m > 0 or not v_m_s > 0 or not f_max_hz > 0:
        raise ValueError(
            f"spacing_m = {spacing_m!r}, v_m_s = {v_m_s!r}, f_max_hz = {f_max_hz!r}: expected > 0"
        )
    base = v_m_s / (2.0 * spacing_m)
    if kind == "bounce":
        m = np.arange(0, int(f_max_hz / base) + 2)
        f = (2 * m + 1) * base
    elif kind == "pitch":
        m = np.arange(1, int(f_max_hz / (2 * base)) + 2)
        f = 2 * m * base
    else:
        raise ValueError(f"kind = {kind!r}: expected 'bounce' or 'pitch'")
    return f[f <= f_max_hz]


def find_anti_peaks(f_hz: ArrayLike, psd: ArrayLike, depth: float = 10.0) -> np.ndarray:
    """Frequencies (Hz) of the anti-peaks of a PSD: local minima at least ``depth`` times below
    the lower of the maxima that bound them.

    The minima of the PSD are the peaks of ``-log(psd)``, and ``depth`` is their prominence
    on that scale (``scipy.signal.find_peaks(..., prominence=log(depth))``).

    Parameters
    ----------
    f_hz : array_like (N,)
        Frequencies, Hz, increasing.
    psd : array_like (N,)
        PSD values (any unit), >= 0; zeros count as infinitely deep minima.
    depth : float
        Ratio of the bounding maxima to the minimum (dimensionless), > 1.

    Returns
    -------
    ndarray
        The anti-peaks' frequencies, Hz, increasing.

    Raises
    ------
    ValueError
        For arrays of different shapes, negative or non-finite PSD values, or ``depth`` <= 1.
    """
    from scipy.signal import find_peaks  # ~0.3 s to import: only where needed

    f = np.asarray(f_hz, dtype=float)
    s = np.asarray(psd, dtype=float)
    if f.shape != s.shape or f.ndim != 1:
        raise ValueError(
            f"f_hz, psd have shapes {f.shape}, {s.shape}: expected 1-D arrays of equal length"
        )
    if not np.all(np.isfinite(s)) or np.any(s < 0):
        raise ValueError("psd: expected finite values >= 0")
    if not (isinstance(depth, (int, float, np.integer, np.floating)) and depth > 1):
        raise ValueError(f"depth = {depth!r}: expected a ratio > 1")
    tiny = np.finfo(float).tiny
    peaks, _ = find_peaks(-np.log(np.maximum(s, tiny)), prominence=np.log(float(depth)))
    return f[peaks]

"""Units at the interfaces: km/h for speeds on the command line and on plot axes.

SI inside (speeds in m/s); this module is the one place where km/h and m/s are converted.
"""

from __future__ import annotations

from typing import overload

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["KMH_PER_M_S", "kmh_to_m_s", "m_s_to_kmh"]

#: km/h per m/s (exactly 3.6: 1 m/s = 3600 m / 1000 m per hour).
KMH_PER_M_S = 3.6


@overload
def kmh_to_m_s(v_kmh: float) -> float: ...
@overload
def kmh_to_m_s(v_kmh: ArrayLike) -> np.ndarray: ...
def kmh_to_m_s(v_kmh: ArrayLike) -> np.ndarray | float:
    """Speed in m/s from km/h.

    Parameters
    ----------
    v_kmh : float or array_like
        Speed(s), km/h.

    Returns
    -------
    float or ndarray
        Speed(s), m/s (a float for a scalar input).
    """
    v = np.asarray(v_kmh, dtype=float) / KMH_PER_M_S
    return float(v) if v.ndim == 0 else v


@overload
def m_s_to_kmh(v_m_s: float) -> float: ...
@overload
def m_s_to_kmh(v_m_s: ArrayLike) -> np.ndarray: ...
def m_s_to_kmh(v_m_s: ArrayLike) -> np.ndarray | float:
    """Speed in km/h from m/s.

    Parameters
    ----------
    v_m_s : float or array_like
        Speed(s), m/s.

    Returns
    -------
    float or ndarray
        Speed(s), km/h (a float for a scalar input).
    """
    v = np.asarray(v_m_s, dtype=float) * KMH_PER_M_S
    return float(v) if v.ndim == 0 else v

"""Free-free Euler-Bernoulli beam modes (paper Eqs. 2, 3, 5).

Bending: X_n(x) = cos(b x) + cosh(b x) - s_n (sin(b x) + sinh(b x)),
s_n = (cosh(bL) - cos(bL)) / (sinh(bL) - sin(bL)), with b L the n-th positive root of
cos(bL) cosh(bL) = 1. With this normalisation X_n(0) = 2, |X_n(L)| = 2 and the integral of
X_n^2 over [0, L] is exactly L, so the modal mass of a uniform body is its mass (rho A L).

Torsion: X_n(x) = cos(n pi x / L), whose square integrates to L / 2, so the modal inertia of
a uniform body is half its roll inertia (rho J L / 2).

Positions ``x_m`` run from 0 to ``length_m`` (m). Everything is vectorised over ``x_m``.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "bending_roots",
    "bending_shape",
    "bending_shape_norm",
    "torsion_shape",
    "torsion_shape_norm",
]


def _char(z: float) -> float:
    # cos z cosh z - 1, scaled by 1/cosh z so it stays O(1) for large roots.
    return np.cos(z) - 1.0 / np.cosh(z)


def bending_roots(n_modes: int) -> np.ndarray:
    """First ``n_modes`` positive roots (beta L, dimensionless) of cos(bL) cosh(bL) = 1.

    The rigid-body root 0 is excluded. Each root is bracketed in ((n + 1/2) pi - 1/2,
    (n + 1/2) pi + 1/2), which contains exactly one root since the roots approach
    (n + 1/2) pi exponentially fast.

    Parameters
    ----------
    n_modes : int
        Number of roots, >= 0.

    Returns
    -------
    ndarray of float, shape (n_modes,)
        beta_n L, increasing (4.730, 7.853, ...).

    Raises
    ------
    ValueError
        If ``n_modes`` is not an integer >= 0.
    """
    if isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 0:
        raise ValueError(f"n_modes = {n_modes!r}: expected an integer >= 0")
    return np.array([_root(k) for k in range(int(n_modes))])


#: The first twelve roots of cos z cosh z = 1 to double precision, as :func:`_solve_root`
#: finds them (Blevins, *Formulas for natural frequency and mode shape*, Table 8-1, gives
#: 4.73004074, 7.85320462, 10.9956078, ...). Tabulated so that building a model, which
#: evaluates the shapes, does not import scipy.optimize (about 0.3 s): a command refusing a
#: size it computes from the model answers within a second. ``tests/test_beam.py`` checks
#: each against the root finder.
ROOTS_TABULATED = (
    4.730040744862704,
    7.853204624095838,
    10.995607838001671,
    14.137165491257464,
    17.27875965739948,
    20.42035224562606,
    23.561944902040455,
    26.703537555508188,
    29.845130209103253,
    32.986722862692815,
    36.12831551628262,
    39.269908169872416,
)


def _root(k: int) -> float:
    """The (k+1)-th root: tabulated for the first twelve, else found by :func:`_solve_root`."""
    return ROOTS_TABULATED[k] if k < len(ROOTS_TABULATED) else _solve_root(k)


@functools.cache
def _solve_root(k: int) -> float:
    """The (k+1)-th root by Brent's method in its bracket, once per process."""
    # imported here, not at module level: scipy.optimize costs 0.1-0.3 s to import and most
    # processes that import railride (drawing, rigid bodies, the CLI's help) never need it
    from scipy.optimize import brentq

    centre = (k + 1.5) * np.pi
    return float(brentq(_char, centre - 0.5, centre + 0.5, xtol=1e-15, rtol=1e-15))


def bending_shape(order: int, x_m: ArrayLike, length_m: float) -> np.ndarray:
    """Free-free bending mode shape X_n (dimensionless) at positions ``x_m``, Eq. 2.

    Evaluated in a form that avoids the cancellation of cosh and sinh at large beta x.

    Parameters
    ----------
    order : int
        Mode order n, >= 1 (1: first bending).
    x_m : array_like
        Positions along the body, m (0 to ``length_m``).
    length_m : float
        Body length L, m.

    Returns
    -------
    ndarray
        X_n(x), shape of ``x_m`` (X_n(0) = 2).

    Raises
    ------
    ValueError
        If ``order`` < 1.
    """
    if order < 1:
        raise ValueError(f"order = {order!r}: expected an integer >= 1")
    x = np.asarray(x_m, dtype=float)
    bl = bending_roots(order)[-1]
    b = bl / length_m
    s = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    u = b * x
    # cosh u - s sinh u = ((1 - s) e^u + (1 + s) e^-u) / 2; 1 - s is tiny for high orders.
    one_minus_s = (np.cos(bl) - np.sin(bl) - np.exp(-bl)) / (np.sinh(bl) - np.sin(bl))
    hyper = 0.5 * (one_minus_s * np.exp(u) + (1.0 + s) * np.exp(-u))
    return np.cos(u) - s * np.sin(u) + hyper


def bending_shape_norm(order: int, length_m: float) -> float:
    """Integral of X_n^2 over [0, L]: exactly ``length_m`` for Eq. 2 shapes.

    Parameters
    ----------
    order : int
        Mode order n, >= 1 (the integral does not depend on it).
    length_m : float
        Body length L, m.

    Returns
    -------
    float
        The integral, m.
    """
    return float(length_m)


def torsion_shape(order: int, x_m: ArrayLike, length_m: float) -> np.ndarray:
    """Free-free torsion mode shape cos(n pi x / L) (dimensionless), Eq. 5.

    Parameters
    ----------
    order : int
        Mode order n, >= 1.
    x_m : array_like
        Positions along the body, m (0 to ``length_m``).
    length_m : float
        Body length L, m.

    Returns
    -------
    ndarray
        The shape at ``x_m``.

    Raises
    ------
    ValueError
        If ``order`` < 1.
    """
    if order < 1:
        raise ValueError(f"order = {order!r}: expected an integer >= 1")
    return np.cos(order * np.pi * np.asarray(x_m, dtype=float) / length_m)


def torsion_shape_norm(order: int, length_m: float) -> float:
    """Integral of cos^2(n pi x / L) over [0, L]: ``length_m / 2``.

    Parameters
    ----------
    order : int
        Mode order n, >= 1 (the integral does not depend on it).
    length_m : float
        Body length L, m.

    Returns
    -------
    float
        The integral, m.
    """
    return 0.5 * float(length_m)

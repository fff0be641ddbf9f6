"""The wheelset delays of a sweep: distances, phases ``e^{j w dx / v}`` and their resolution.

The wheelsets see the same rail delayed by ``tau_w = (x_1 - x_w) / v``; in the squared sum
over wheelsets only the distances ``dx = x_u - x_w`` between them appear
(:func:`wheelset_distances`), through ``e^{j 2 pi f dx / v}``. This module evaluates those
phases for many speeds at once (as powers of one phase when the distances are integer
multiples of a base, from panel factors on a Gauss-Legendre grid) and checks that a frequency
grid resolves their oscillation at the slowest speed (:func:`check_delay_resolution`).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike

from ._checks import MAX_SPEED_M_S, check_array_1d, check_number
from .frf import omega
from .grid import FrequencyGrid

__all__ = [
    "DELAY_RTOL",
    "MAX_SPEED_M_S",
    "check_delay_resolution",
    "check_speeds",
    "wheelset_distances",
]

#: Relative error allowed by the quadrature rule's *bound* for the fastest wheelset-delay
#: oscillation ``exp(j 2 pi f dx_max / v)`` (:meth:`railride.grid.FrequencyGrid.oscillation_limit`).
#: The bound is conservative: order-8 panels at 1.25 periods (bound 4e-9) give 7e-11 on the
#: ride index; at 1e-6 the default 0.5 Hz order-8 panels serve down to 5.6 m/s over 20 m.
DELAY_RTOL = 1e-6


def wheelset_distances(wheel_x_m: ArrayLike) -> np.ndarray:
    """Distinct distances ``x_u - x_w`` between the wheelsets, sorted.

    The only geometry the speed-dependent part of a sweep needs.

    Parameters
    ----------
    wheel_x_m : array_like (Nw,)
        Wheelset positions, m.

    Returns
    -------
    ndarray
        Distances, m (u < w, rounded to 1e-9 m), increasing.
    """
    x = np.asarray(wheel_x_m, dtype=float)
    return np.array(
        sorted({round(float(x[u] - x[w]), 9) for u in range(x.size) for w in range(u + 1, x.size)})
    )


def _integer_multiples(dist: np.ndarray, atol_m: float = 1e-12, max_multiple: int = 64):
    """``(base, k)`` with ``dist = k * base`` to ``atol_m`` metres (k nonzero integers) if such a
    base exists among ``min|dist| / m`` for m = 1..8, else ``None``. The phases
    ``e^{j w dx / v}`` are then powers of the single ``e^{j w base / v}`` (products instead of
    sines and cosines). The tolerance is absolute and tiny so that a nearly commensurate
    geometry keeps its exact phases (an error of 1e-9 dx costs 1e-9 at 8 m/s)."""
    d = np.abs(dist)
    if d.size == 0 or np.any(d == 0):
        return None
    for m in range(1, 9):
        base = d.min() / m
        k = np.round(d / base)
        if np.all(np.abs(d - k * base) <= atol_m * np.maximum(1.0, d)) and k.max() <= max_multiple:
            return base, (k * np.sign(dist)).astype(int)
    return None


@functools.cache
def _power_chain_cached(ks: tuple[int, ...]) -> tuple[tuple[int, int, int], ...]:
    return tuple(_power_chain(ks))


def _power_chain(ks) -> list[tuple[int, int, int]]:
    """Steps ``(k, i, j)``: ``p_k = p_i * p_j``, computing every power in ``ks`` from ``p_1``
    by repeated squaring (``p_k = p_{k//2}^2``, times ``p_1`` when k is odd)."""
    have = {1}
    steps: list[tuple[int, int, int]] = []

    def need(k: int) -> None:
        if k in have:
            return
        half = k // 2
        need(half)
        if k % 2:
            need(2 * half)
            steps.append((k, 2 * half, 1))
        else:
            steps.append((k, half, half))
        have.add(k)

    for k in sorted({abs(int(k)) for k in ks}):
        need(k)
    return steps


def _phases(w: np.ndarray, v: np.ndarray, dist: np.ndarray, plan) -> np.ndarray:
    """``e^{+j w dx / v}`` for every distance, complex (nv, n_dist, Nf).

    Without a ``plan`` each distance costs one cosine and one sine per (speed, frequency);
    with ``plan = (base, k)`` (:func:`_integer_multiples`) only ``e^{j w base / v}`` is
    evaluated and the others are its powers, by repeated squaring (relative error
    <= 2 log2|k| eps).
    """
    out = np.empty((v.size, dist.size, w.size), dtype=complex)
    _phases_into(out, w, v, dist, plan, {})
    return out


def _buffer(work: dict, key, shape, dtype=float) -> np.ndarray:
    """A reusable work array: fresh large arrays cost page faults (~8 % of a sweep)."""
    size = math.prod(shape)
    buf = work.get((key, dtype))
    if buf is None or buf.size < size:
        buf = np.empty(size, dtype=dtype)
        work[key, dtype] = buf
    return buf[:size].reshape(shape)


def _exp_into(target: np.ndarray, w: np.ndarray, v: np.ndarray, dx: float, work: dict) -> None:
    theta = np.multiply.outer(dx / v, w, out=_buffer(work, "theta", (v.size, w.size)))
    np.cos(theta, out=target.real)
    np.sin(theta, out=target.imag)


def _phases_into(
    out: np.ndarray, w: np.ndarray, v: np.ndarray, dist: np.ndarray, plan, work: dict
) -> None:
    if plan is None:
        for i, dx in enumerate(dist):
            _exp_into(out[:, i], w, v, dx, work)
        return
    base, ks = plan
    shape = (v.size, w.size)
    powers = {1: _buffer(work, ("power", 1), shape, complex)}
    _exp_into(powers[1], w, v, base, work)
    for k, i, j in _power_chain(ks):
        powers[k] = np.multiply(
            powers[i], powers[j], out=_buffer(work, ("power", k), shape, complex)
        )
    for i, k in enumerate(ks):
        if k > 0:
            out[:, i] = powers[int(k)]
        else:  # a distance of the other sign: the conjugate phase
            np.conjugate(powers[-int(k)], out=out[:, i])


def _panel_factors(grid: FrequencyGrid):
    """``(w_mid, w_off, which)`` such that the nodes' angular frequencies are
    ``w_mid[p] + w_off[which[p], k]`` (panel p, node k), or ``None``.

    Gauss-Legendre nodes are ``mid_p + half_p xi_k``; panels share few distinct widths
    (refinement doubles them), so ``e^{j w dx / v}`` factors into one exponential per panel
    and one per (distinct width, node): about half the cosines and sines of the nodes.
    ``None`` unless the factors reproduce the nodes to 1e-13 relative (grids of other rules),
    or when they would save less than half of the exponentials (low orders: the gather and the
    extra product then cost about what they save).
    """
    if grid.rule != "gauss-legendre" or grid.order is None or grid.edges_hz is None:
        return None
    e = np.asarray(grid.edges_hz, dtype=float)
    mid, half = 0.5 * (e[1:] + e[:-1]), 0.5 * np.diff(e)
    xi = np.polynomial.legendre.leggauss(int(grid.order))[0]
    widths, which = np.unique(half, return_inverse=True)
    if mid.size + widths.size * xi.size > 0.5 * grid.size:
        return None
    nodes = mid[:, None] + widths[which][:, None] * xi[None, :]
    if nodes.size != grid.size or not np.allclose(
        nodes.ravel(), grid.f_hz, rtol=1e-13, atol=1e-13 * float(e[-1])
    ):
        return None
    return omega(mid), omega(widths[:, None] * xi[None, :]), which


def _exp_panels_into(target: np.ndarray, panels, v: np.ndarray, dx: float, work: dict) -> None:
    """``e^{j w dx / v}`` on a Gauss-Legendre grid from its panel factors (:func:`_panel_factors`)."""
    w_mid, w_off, which = panels
    n_panel, order = which.size, w_off.shape[1]
    a = _buffer(work, "panel_phase", (v.size, n_panel), complex)
    _exp_into(a, w_mid, v, dx, work)
    b = _buffer(work, "offset_phase", (v.size, w_off.size), complex)
    _exp_into(b, w_off.ravel(), v, dx, work)
    out = target.reshape(v.size, n_panel, order)
    np.take(b.reshape(v.size, -1, order), which, axis=1, out=out)
    np.multiply(out, a[:, :, None], out=out)


def check_speeds(speeds_m_s: ArrayLike, name: str = "speeds_m_s") -> np.ndarray:
    """Speeds as a 1-D float array.

    Parameters
    ----------
    speeds_m_s : array_like
        Speeds, m/s (0 < v <= :data:`MAX_SPEED_M_S`).
    name : str
        The argument's name, for the message.

    Returns
    -------
    ndarray
        The speeds as floats, m/s.

    Raises
    ------
    TypeError
        For a value that is not numbers.
    ValueError
        Naming ``name``, the first bad value and the range.
    """
    return check_array_1d(name, speeds_m_s, 0.0, MAX_SPEED_M_S, "m/s", open_lo=True)


def _check_speed_scalar(value, name: str) -> float:
    return check_number(name, value, 0.0, MAX_SPEED_M_S, "m/s", open_lo=True)


def check_delay_resolution(
    grid: FrequencyGrid, span_m: float, v_min_m_s: float, delay_rtol: float = DELAY_RTOL
) -> None:
    """Raise ``ValueError`` if ``grid`` cannot integrate the wheelset-delay oscillation
    ``exp(j 2 pi f span / v)`` at speeds down to ``v_min_m_s`` to ``delay_rtol``.

    Parameters
    ----------
    grid : FrequencyGrid
        With its widest panel and rule (grids of unknown rule are not checked).
    span_m : float
        Largest wheelset distance, m.
    v_min_m_s : float
        Slowest speed, m/s.
    delay_rtol : float
        Relative error allowed by the rule's bound (:data:`DELAY_RTOL`).

    Raises
    ------
    ValueError
        If the grid's widest panel cannot resolve the oscillation at ``v_min_m_s`` (the message
        names the slowest speed it resolves and how to build a finer grid).
    """
    if grid.panel_hz is None or span_m <= 0:
        return
    limit = grid.oscillation_limit(delay_rtol)
    v_ok = grid.panel_hz * span_m / limit
    rule = (
        f"{grid.rule} order {grid.order}" if grid.rule == "gauss-legendre" else f"{grid.rule} step"
    )
    if v_min_m_s < v_ok * (1 - 1e-9):
        raise ValueError(
            f"speeds_m_s = {v_min_m_s!r}: below {v_ok:.4g} m/s, the slowest speed this grid resolves: its "
            f"widest panel, {grid.panel_hz:.4g} Hz ({rule}), integrates at most "
            f"{limit:.3g} periods of exp(j 2 pi f dx / v) to {delay_rtol:g} for the {span_m:g} m wheelset span; "
            f"build the grid with railride.ride.ride_grid(..., v_min_m_s={v_min_m_s!r})"
        )

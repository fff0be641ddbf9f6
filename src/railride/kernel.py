"""The speed kernel of a sweep: the speed-dependent factor of the ride-index contraction.

Expanding the squared sum over wheelsets,

    |sum_w G_w e^{-j w tau_w}|^2 = sum_w |G_w|^2 + 2 sum_{w<u} Re(G_w conj(G_u) e^{-j w (tau_w - tau_u)}),

the products ``G_w conj(G_u)`` do not depend on speed (:func:`contraction_rhs`, per design)
and the phases and the track spectrum do not depend on the design (:class:`SpeedKernel`, per
grid and speeds): a sweep is one matrix product of the two.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from . import track as trk
from ._checks import check_number
from .delays import (
    DELAY_RTOL,
    _buffer,
    _exp_into,
    _exp_panels_into,
    _integer_multiples,
    _panel_factors,
    _power_chain_cached,
    check_delay_resolution,
    check_speeds,
    wheelset_distances,
)
from .frf import omega
from .grid import FrequencyGrid
from .transfer import WheelTransfer

__all__ = ["SPEEDS_PER_BLOCK", "SpeedKernel", "contraction_rhs"]

#: Speeds per block of a contraction (at most; fewer when ``max_block_mib`` says so): about 12
#: was fastest for grids of 1,100-2,300 frequencies (benchmarks/README.md, "Engine").
SPEEDS_PER_BLOCK = 12


def _grouped_pair_products(g: np.ndarray, x_m: np.ndarray):
    """Speed-independent parts of ``|sum_w g_w e^{-j w tau_w}|^2``.

    Returns ``diag = sum_w |g_w|^2`` (Nf, n_out) and ``{dx: sum of g_u conj(g_w)}`` over the
    wheelset pairs u < w grouped by their distance ``dx = x_u - x_w`` (m, rounded to 1e-9 m):
    the pair's phase depends on the distance only.
    """
    nw = g.shape[-1]
    diag = np.sum(g.real**2 + g.imag**2, axis=-1)
    groups: dict[float, np.ndarray] = {}
    for u in range(nw):
        for w in range(u + 1, nw):
            key = round(float(x_m[u] - x_m[w]), 9)
            prod = g[..., u] * np.conj(g[..., w])
            groups[key] = groups[key] + prod if key in groups else prod
    return diag, groups


def _checked_run(
    speeds_m_s: ArrayLike, wheel_x_m: ArrayLike, cache_mib: float, max_block_mib: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """The arguments every kernel constructor shares, checked: speeds (m/s), wheelset
    positions (m), the cache and block sizes (MiB); each refused with a message naming it."""
    speeds = check_speeds(speeds_m_s)
    block = check_number(
        "max_block_mib", max_block_mib, 0.0, unit="MiB", open_lo=True, kind_error=ValueError
    )
    if not (isinstance(cache_mib, (int, float, np.integer, np.floating)) and cache_mib >= 0):
        raise ValueError(f"cache_mib = {cache_mib!r}: expected a number >= 0 (MiB)")
    x = np.asarray(wheel_x_m, dtype=float)
    if x.ndim != 1 or x.size < 1 or not np.all(np.isfinite(x)):
        raise ValueError(f"wheel_x_m = {wheel_x_m!r}: expected a 1-D array of finite positions (m)")
    return speeds, x, block


@dataclass(frozen=True, eq=False)
class SpeedKernel:
    """The speed-dependent factor of the ride-index contraction, on one grid, for many speeds.

    For speed v, spectrum component s (``Sv``, ``Sc``) and frequency node f_i the kernel row
    holds ``S_s(f_i/v)/v`` and ``S_s(f_i/v)/v * e^{j 2 pi f_i dx/v}`` (real and imaginary
    parts) for every distinct wheelset distance dx. Everything a design (model, outputs,
    weighting) contributes is the matching right-hand side (:func:`contraction_rhs`), so that
    ``kernel.contract(rhs)`` is one matrix product for all speeds. The kernel depends on the
    grid, the spectrum, the speeds and the wheelset distances only: a design study on one
    grid builds it once (``cache_mib`` large enough) and pays only the product per design.

    Build with :meth:`build`.

    Attributes
    ----------
    f_hz : ndarray (Nf,)
        Grid nodes, Hz.
    speeds_m_s : ndarray (Nv,)
        Speeds, m/s.
    distances_m : ndarray (D,)
        Distinct wheelset distances, m.
    spectrum : TrackSpectrum
        The track spectrum (m^2/(cycle/m)).
    blocks : tuple of (int, int, ndarray or None)
        Speed blocks ``(start, stop, rows)``; ``rows`` is the stored kernel of the block,
        shape ``(2 (stop - start), (1 + 2 D) Nf)``, or ``None`` when it is recomputed per
        contraction (memory beyond ``cache_mib``).
    """

    f_hz: np.ndarray
    speeds_m_s: np.ndarray
    distances_m: np.ndarray
    spectrum: trk.TrackSpectrum
    blocks: tuple
    _plan: tuple[float, np.ndarray] | None = field(repr=False, default=None)
    _panels: object = field(repr=False, default=None)
    _stored_rows: np.ndarray | None = field(repr=False, default=None)

    @classmethod
    def build(
        cls,
        grid: FrequencyGrid,
        spectrum: trk.TrackSpectrum,
        speeds_m_s: ArrayLike,
        wheel_x_m: ArrayLike,
        *,
        cache_mib: float = 0.0,
        max_block_mib: float = 8.0,
        delay_rtol: float = DELAY_RTOL,
    ) -> SpeedKernel:
        """The kernel of ``grid`` for ``speeds_m_s`` (m/s) and wheelsets at ``wheel_x_m`` (m).

        Parameters
        ----------
        grid : FrequencyGrid
            Frequencies and quadrature weights, Hz; its rule and widest panel are checked
            against the slowest speed (:func:`check_delay_resolution`).
        spectrum : TrackSpectrum
            Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
        speeds_m_s : array_like (Nv,)
            Speeds, m/s (> 0), in any order.
        wheel_x_m : array_like (Nw,)
            Wheelset positions, m (only their distances matter).
        cache_mib : float
            Store the kernel if it takes at most this many MiB (it then serves every later
            :meth:`contract` without recomputation); 0 (default): compute it block by block in
            each contraction, in bounded memory.
        max_block_mib : float
            Working memory per block of speeds, MiB (> 0). Blocks of 4-16 MiB were fastest
            here (benchmarks/README.md).
        delay_rtol : float
            Relative error bound allowed for the wheelset-delay oscillations
            (:data:`DELAY_RTOL`).

        Returns
        -------
        SpeedKernel
            The kernel (stored if it fits in ``cache_mib``).

        Raises
        ------
        TypeError
            If ``grid`` or ``spectrum`` is of the wrong type.
        ValueError
            For bad speeds, positions or sizes, a spectrum that does not cover ``f/v``, or a grid
            too coarse for the wheelset delays at the slowest speed (:func:`check_delay_resolution`).
        """
        if not isinstance(grid, FrequencyGrid):
            raise TypeError(f"grid = {grid!r}: expected a railride.grid.FrequencyGrid")
        if not isinstance(spectrum, trk.TrackSpectrum):
            raise TypeError(f"spectrum = {spectrum!r}: expected a railride.track.TrackSpectrum")
        speeds, x, max_block_mib = _checked_run(speeds_m_s, wheel_x_m, cache_mib, max_block_mib)
        delay_rtol = check_number(
            "delay_rtol", delay_rtol, 0.0, unit="-", open_lo=True, kind_error=ValueError
        )
        check_delay_resolution(grid, float(x.max() - x.min()), float(speeds.min()), delay_rtol)
        f = np.asarray(grid.f_hz, dtype=float)
        return cls._stored(f, spectrum, speeds, x, cache_mib, max_block_mib, _panel_factors(grid))

    @classmethod
    def on_nodes(
        cls,
        f_hz: ArrayLike,
        spectrum: trk.TrackSpectrum,
        speeds_m_s: ArrayLike,
        wheel_x_m: ArrayLike,
        *,
        cache_mib: float = 0.0,
        max_block_mib: float = 8.0,
    ) -> SpeedKernel:
        """The kernel's columns at some nodes of a grid only (the rest taken from elsewhere).

        A kernel column depends on its node's frequency, the speeds, the spectrum and the
        wheelset distances only: a grid's kernel may be assembled from columns of kernels
        built for other grids with the same nodes (:mod:`railride.explore.kernels`). The
        grid's resolution of the wheelset delays is the caller's to check
        (:func:`check_delay_resolution`), as :meth:`build` does.

        Parameters
        ----------
        f_hz : array_like (Nf,)
            Nodes, Hz (> 0, finite).
        spectrum, speeds_m_s, wheel_x_m, cache_mib, max_block_mib
            As for :meth:`build` (m^2/(cycle/m), m/s, m, MiB, MiB).

        Returns
        -------
        SpeedKernel

        Raises
        ------
        TypeError, ValueError
            As :meth:`build`, and for nodes that are not finite and positive.
        """
        if not isinstance(spectrum, trk.TrackSpectrum):
            raise TypeError(f"spectrum = {spectrum!r}: expected a railride.track.TrackSpectrum")
        f = np.asarray(f_hz, dtype=float)
        if f.ndim != 1 or f.size < 1 or not np.all(np.isfinite(f) & (f > 0)):
            raise ValueError(
                f"f_hz = {f_hz!r}: expected a 1-D array of finite frequencies > 0 (Hz)"
            )
        speeds, x, max_block_mib = _checked_run(speeds_m_s, wheel_x_m, cache_mib, max_block_mib)
        return cls._stored(f, spectrum, speeds, x, cache_mib, max_block_mib, None)

    @classmethod
    def _stored(cls, f, spectrum, speeds, x, cache_mib, max_block_mib, panels) -> SpeedKernel:
        """The kernel of checked nodes ``f`` (Hz), speeds (m/s) and wheelsets ``x`` (m)."""
        # the spectrum's range, checked once on the extremes instead of on every block
        spectrum.vertical(np.array([f.min() / speeds.max(), f.max() / speeds.min()]))
        dist = wheelset_distances(x)
        plan = _integer_multiples(dist)
        nf, nd = f.size, dist.size
        # floats per speed: the kernel rows 2 (1 + 2D) Nf, phases 2 D Nf, the powers of the
        # base phase ~2 log2(8) Nf, n and the spectra 4 Nf
        per_speed = (2 * (1 + 2 * nd) + 2 * nd + 10) * nf * 8
        chunk = max(1, min(SPEEDS_PER_BLOCK, int(max_block_mib * 2**20 // per_speed)))
        store = 2 * (1 + 2 * nd) * nf * 8 * speeds.size <= cache_mib * 2**20
        # a stored kernel is one array, its blocks views of it: a contraction is then one
        # matrix product, which holds no lock between blocks (another thread, e.g. the
        # explorer's worker, runs meanwhile); the work buffers serve every block
        rows = np.empty((2 * speeds.size, (1 + 2 * nd) * nf)) if store else None
        kernel = cls(f, speeds, dist, spectrum, (), plan, panels, rows)
        blocks, work = [], {}
        for start in range(0, speeds.size, chunk):
            stop = min(start + chunk, speeds.size)
            if rows is not None:
                work["rows", float] = rows[2 * start : 2 * stop].reshape(-1)
            blocks.append((start, stop, kernel._rows(start, stop, work) if store else None))
        object.__setattr__(kernel, "blocks", tuple(blocks))
        return kernel

    @property
    def n_columns(self) -> int:
        """Length of a kernel row, ``(1 + 2 D) Nf``: the rows of a right-hand side."""
        return (1 + 2 * self.distances_m.size) * self.f_hz.size

    @property
    def stored_mib(self) -> float:
        """Memory of the stored kernel rows, MiB (0 when recomputed per contraction)."""
        return sum(b[2].nbytes for b in self.blocks if b[2] is not None) / 2**20

    def _rows(self, start: int, stop: int, work: dict | None = None) -> np.ndarray:
        """Kernel rows of speeds ``start:stop``: shape (2 nv, (1 + 2D) Nf), rows (speed, Sv|Sc).

        With ``work`` (a dict of reusable buffers) the rows are written into a buffer that
        the next call overwrites; without, a new array is returned.
        """
        work = {} if work is None else work
        v = self.speeds_m_s[start:stop]
        f, nd, nf = self.f_hz, self.distances_m.size, self.f_hz.size
        # cycle/m: trk.spatial_frequencies, without re-checking every block
        n = np.multiply.outer(1.0 / v, f, out=_buffer(work, "n", (v.size, nf)))
        lo, hi = self.spectrum.n_min_cyc_per_m, self.spectrum.n_max_cyc_per_m
        if lo > 0 or np.isfinite(hi):
            np.clip(n, lo, hi, out=n)
        rows = _buffer(work, "rows", (v.size, 2, 1 + 2 * nd, nf))
        for s, fn in enumerate((self.spectrum.vertical_fn, self.spectrum.cross_level_fn)):
            np.divide(fn(n), v[:, None], out=rows[:, s, 0])  # trk.temporal_psds: S / v
        if nd:
            s_ = rows[:, :, 0]
            for i, (k, sign) in enumerate(self._phase_powers(v, work)):
                np.multiply(s_, k.real[:, None], out=rows[:, :, 1 + i])
                np.multiply(s_, k.imag[:, None], out=rows[:, :, 1 + nd + i])
                if sign < 0:  # a distance of the other sign: the conjugate phase
                    np.negative(rows[:, :, 1 + nd + i], out=rows[:, :, 1 + nd + i])
        return rows.reshape(2 * v.size, -1)

    def _phase_powers(self, v: np.ndarray, work: dict):
        """``(e^{j w |dx| / v}, sign(dx))`` per distance, complex (nv, Nf) work buffers."""
        w = omega(self.f_hz)
        shape = (v.size, w.size)
        if self._plan is None:
            out = []
            for i, dx in enumerate(self.distances_m):
                target = _buffer(work, ("phase", i), shape, complex)
                _exp_into(target, w, v, abs(float(dx)), work)
                out.append((target, 1 if dx >= 0 else -1))
            return out
        base, ks = self._plan
        powers = {1: _buffer(work, ("power", 1), shape, complex)}
        if self._panels is None:
            _exp_into(powers[1], w, v, base, work)
        else:
            _exp_panels_into(powers[1], self._panels, v, base, work)
        for k, i, j in _power_chain_cached(tuple(int(k) for k in ks)):
            powers[k] = np.multiply(
                powers[i], powers[j], out=_buffer(work, ("power", k), shape, complex)
            )
        return [(powers[abs(int(k))], 1 if k > 0 else -1) for k in ks]

    def contract(self, rhs: np.ndarray) -> np.ndarray:
        """``kernel @ rhs`` for every speed.

        Parameters
        ----------
        rhs : ndarray ((1 + 2D) Nf, n_cols)
            From :func:`contraction_rhs` (unit U: (output unit)^2 per (m^2/Hz) of rail spectrum,
            quadrature weights folded in).

        Returns
        -------
        ndarray (Nv, 2, n_cols)
            Axis 1 the spectrum (Sv, Sc); mean squares in (output unit)^2.

        Raises
        ------
        ValueError
            If ``rhs`` does not have this kernel's number of rows.
        """
        rhs = np.asarray(rhs, dtype=float)
        if rhs.ndim != 2 or rhs.shape[0] != self.n_columns:
            raise ValueError(
                f"rhs has shape {rhs.shape}: expected ({self.n_columns}, n) for this kernel "
                f"({self.f_hz.size} frequencies, {self.distances_m.size} wheelset distances)"
            )
        out = np.empty((self.speeds_m_s.size, 2, rhs.shape[1]))
        work: dict = {}
        few = rhs.shape[1] <= 8  # then rhs^T block^T is faster (~25 % for 2-4 columns)
        rhs_t = np.ascontiguousarray(rhs.T) if few else rhs
        blocks = self.blocks
        if self._stored_rows is not None:  # one product for all speeds
            blocks = ((0, self.speeds_m_s.size, self._stored_rows),)
        for start, stop, rows in blocks:
            block = rows if rows is not None else self._rows(start, stop, work)
            target = out[start:stop].reshape(2 * (stop - start), -1)
            if few:
                target[...] = (rhs_t @ block.T).T
            else:
                np.matmul(block, rhs, out=target)
        return out


def contraction_rhs(
    wt: WheelTransfer, grid: FrequencyGrid, distances_m: np.ndarray, weights: np.ndarray
) -> np.ndarray:
    """Right-hand side of :meth:`SpeedKernel.contract` for some outputs and weightings.

    Parameters
    ----------
    wt : WheelTransfer
        On ``grid.f_hz``.
    grid : FrequencyGrid
        Quadrature weights (Hz) are folded in.
    distances_m : ndarray (D,)
        The kernel's wheelset distances (:func:`wheelset_distances` of ``wt.wheel_x_m``).
    weights : ndarray (n_weights, Nf)
        Squared weighting magnitudes (and band indicators) on the grid, dimensionless, >= 0.

    Returns
    -------
    ndarray ((1 + 2D) Nf, n_weights * 2 * n_out)
        Columns ordered (weight, part (common, difference), output).

    Raises
    ------
    ValueError
        If ``wt``'s wheelset distances are not among ``distances_m``.
    """
    nf, n_out = wt.common.shape[:2]
    q = np.asarray(grid.weights, dtype=float)[None, :] * weights  # (nW, Nf)
    nw, nd = q.shape[0], distances_m.size
    keys = [round(float(d), 9) for d in distances_m]
    rhs = np.zeros((1 + 2 * nd, nf, nw, 2, n_out))
    for p, g in enumerate((wt.common, wt.diff)):
        diag, groups = _grouped_pair_products(g, np.asarray(wt.wheel_x_m, dtype=float))
        unknown = set(groups) - set(keys)
        if unknown:
            raise ValueError(
                f"wheelset distances {sorted(unknown)} m of the WheelTransfer are not in the "
                f"kernel's {keys}: build the kernel with this vehicle's wheelset positions"
            )
        rhs[0, :, :, p] = q.T[:, :, None] * diag[:, None, :]
        for k, key in enumerate(keys):
            prod = groups.get(key)
            if prod is not None:
                # Re(P e^{j theta}) = Re P cos theta - Im P sin theta
                rhs[1 + k, :, :, p] = 2.0 * q.T[:, :, None] * prod.real[:, None, :]
                rhs[1 + nd + k, :, :, p] = -2.0 * q.T[:, :, None] * prod.imag[:, None, :]
    return rhs.reshape((1 + 2 * nd) * nf, nw * 2 * n_out)

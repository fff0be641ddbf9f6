"""Random-vibration response to track irregularity (paper Eqs. 21-29).

The speed-independent part of the response is :class:`WheelTransfer`: for every output and
wheelset, the response to a unit *common* input (both rails up, ``Zv``) and to a unit
*difference* input (right up, left down, ``Zc``) at that wheelset,
``Hs_w = H_wR + H_wL`` and ``Ha_w = H_wR - H_wL``.

For a train at speed v the wheelsets see the same rail delayed by ``tau_w = (x_1 - x_w)/v``;
with ``Zv`` and ``Zc`` uncorrelated (Eq. 22) the output PSD is

    S_y(f) = |sum_w Hs_w e^{-j w tau_w}|^2 S_common(f) + |sum_w Ha_w e^{-j w tau_w}|^2 S_diff(f)

(:func:`railride.track.rail_components` gives S_common, S_diff for each coherence model). This
equals Eq. 21's double sum over the 8x8 input matrix (:func:`output_psd_double_sum`) at a
fraction of the cost. Expanding the squares,

    |sum_w G_w e^{-j w tau_w}|^2 = sum_w |G_w|^2 + 2 sum_{w<u} Re(G_w conj(G_u) e^{-j w (tau_w - tau_u)}),

whose products ``G_w conj(G_u)`` do not depend on speed: a sweep over speeds only evaluates
cosines and sines of ``2 pi f dx / v`` for the distinct wheelset distances dx and contracts them
with precomputed arrays (:func:`band_integrals_by_coherence`, all coherence models at once).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from . import track as trk
from ._checks import MAX_SPEED_M_S, check_array_1d, check_number
from .frf import PoleResidue, _check_freq, check_model, check_output_rows, omega, receptance
from .grid import FrequencyGrid
from .model import Model

__all__ = [
    "DELAY_RTOL",
    "MAX_SPEED_M_S",
    "SpeedKernel",
    "WheelTransfer",
    "averaging_frequencies",
    "band_integral_components",
    "band_integrals",
    "band_integrals_by_coherence",
    "check_delay_resolution",
    "check_speeds",
    "contraction_rhs",
    "find_anti_peaks",
    "mix_components",
    "output_psd",
    "output_psd_double_sum",
    "wheel_transfer",
    "wheelset_distances",
]

_QUANTITY_DERIVATIVE = {"displacement": 0, "velocity": 1, "acceleration": 2}

#: Relative error allowed by the quadrature rule's *bound* for the fastest wheelset-delay
#: oscillation ``exp(j 2 pi f dx_max / v)`` (:meth:`railride.grid.FrequencyGrid.oscillation_limit`).
#: The bound is conservative: order-8 panels at 1.25 periods (bound 4e-9) give 7e-11 on the
#: ride index; at 1e-6 the default 0.5 Hz order-8 panels serve down to 5.6 m/s over 20 m.
DELAY_RTOL = 1e-6

#: Speeds per block of a contraction (at most; fewer when ``max_block_mib`` says so): about 12
#: was fastest for grids of 1,100-2,300 frequencies (benchmarks/README.md, "Engine").
SPEEDS_PER_BLOCK = 12


@dataclass(frozen=True, eq=False)
class WheelTransfer:
    """Speed-independent transfer functions of some outputs from each wheelset.

    Attributes
    ----------
    f_hz : ndarray (Nf,)
        Frequencies, Hz.
    names : tuple of str
        Output names (e.g. floor points).
    common : ndarray complex (Nf, n_out, Nw)
        Response per metre of common rail input (both rails) at each wheelset.
    diff : ndarray complex (Nf, n_out, Nw)
        Response per metre of difference input (right +1, left -1) at each wheelset.
    wheel_x_m : ndarray (Nw,)
        Wheelset positions (m), in the model's order (leading first).
    quantity : str
        "displacement", "velocity" or "acceleration" (of the output rows' unit).
    """

    f_hz: np.ndarray
    names: tuple[str, ...]
    common: np.ndarray
    diff: np.ndarray
    wheel_x_m: np.ndarray
    quantity: str

    def select(self, names: Iterable[str]) -> WheelTransfer:
        """The transfer functions of some of the outputs.

        Parameters
        ----------
        names : iterable of str
            Output names, a subset of :attr:`names` (in the order wanted).

        Returns
        -------
        WheelTransfer
            Same frequencies and wheelsets, only these outputs.
        """
        idx = [self.names.index(n) for n in names]
        return WheelTransfer(
            self.f_hz,
            tuple(names),
            self.common[:, idx],
            self.diff[:, idx],
            self.wheel_x_m,
            self.quantity,
        )


def wheel_transfer(
    model: Model,
    f_hz: ArrayLike,
    outputs: dict[str, np.ndarray],
    quantity: str = "acceleration",
    method: str = "pole-residue",
) -> WheelTransfer:
    """Speed-independent wheelset transfer functions of output rows.

    Parameters
    ----------
    model : Model
    f_hz : array_like (Nf,)
        Frequencies, Hz.
    outputs : dict of str to ndarray (n_dof,)
        Output rows, e.g. ``{"A": model.body_vector(12.25, 0)}``.
    quantity : {"displacement", "velocity", "acceleration"}
        Time derivative of the output returned.
    method : {"pole-residue", "direct"}
        Pole-residue evaluation (fast) or a direct solve at every frequency (reference).

    Returns
    -------
    WheelTransfer
        Common and difference transfer functions of each output from each wheelset.

    Raises
    ------
    ValueError
        For an unknown quantity or method.
    TypeError
        If ``outputs`` is not a non-empty dict.
    """
    check_model(model)
    if quantity not in _QUANTITY_DERIVATIVE:
        raise ValueError(f"quantity = {quantity!r}: expected one of {tuple(_QUANTITY_DERIVATIVE)}")
    if not isinstance(outputs, dict) or not outputs:
        raise TypeError(
            f"outputs = {outputs!r}: expected a non-empty dict of name -> output row "
            "(e.g. {'A': model.body_vector(12.25, 0.0)})"
        )
    f = _check_freq(f_hz)
    rows = np.empty((len(outputs), model.n_dof))
    for i, (name, row) in enumerate(outputs.items()):
        rows[i] = check_output_rows(model, row, f"outputs[{name!r}]")[0]
    if method == "pole-residue":
        pr = PoleResidue.from_model(model)
        # an ill-conditioned eigenvector basis (a nearly rigid element) loses digits: then the
        # direct solve, which does not (frf.POLE_RESIDUE_RTOL)
        h = pr.evaluate(f, rows) if pr.accurate else receptance(model, f, rows)
    elif method == "direct":
        h = receptance(model, f, rows)
    else:
        raise ValueError(f"method = {method!r}: expected 'pole-residue' or 'direct'")
    h = h * ((1j * omega(f)) ** _QUANTITY_DERIVATIVE[quantity])[:, None, None]
    right, left = h[:, :, 0::2], h[:, :, 1::2]  # inputs are w1_right, w1_left, w2_right, ...
    x = np.asarray(model.vehicle.wheelset_x, dtype=float)
    return WheelTransfer(f, tuple(outputs), right + left, right - left, x, quantity)


def _spectra(spectrum: trk.TrackSpectrum, f_hz: np.ndarray, v_m_s: float, coherence: str):
    n = trk.spatial_frequency(f_hz, v_m_s)
    s_common, s_diff = trk.rail_components(spectrum, n, coherence)
    return trk.temporal_psd(s_common, v_m_s), trk.temporal_psd(s_diff, v_m_s)


def output_psd(
    wt: WheelTransfer, spectrum: trk.TrackSpectrum, v_m_s: float, coherence: str = "partial"
) -> np.ndarray:
    """One-sided PSD of every output at one speed.

    Parameters
    ----------
    wt : WheelTransfer
        Speed-independent transfer functions of the outputs (:func:`wheel_transfer`).
    spectrum : TrackSpectrum
        Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
    v_m_s : float
        Speed, m/s (0 < v <= :data:`MAX_SPEED_M_S`).
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.

    Returns
    -------
    ndarray (Nf, n_out)
        PSD in (output unit)^2/Hz, e.g. (m/s^2)^2/Hz for accelerations of floor points.

    Raises
    ------
    TypeError
        If ``wt`` or ``spectrum`` is of the wrong type.
    """
    if not isinstance(wt, WheelTransfer):
        raise TypeError(f"wt = {wt!r}: expected a railride.response.WheelTransfer (wheel_transfer)")
    if not isinstance(spectrum, trk.TrackSpectrum):
        raise TypeError(f"spectrum = {spectrum!r}: expected a railride.track.TrackSpectrum")
    v_m_s = float(_check_speed_scalar(v_m_s, "v_m_s"))
    coherence = _check_coherences(coherence, "coherence")[0]
    tau = trk.delays(wt.wheel_x_m, v_m_s)
    phase = np.exp(-1j * omega(wt.f_hz)[:, None] * tau[None, :])  # (Nf, Nw)
    g_common = np.einsum("fow,fw->fo", wt.common, phase)
    g_diff = np.einsum("fow,fw->fo", wt.diff, phase)
    s_c, s_d = _spectra(spectrum, wt.f_hz, v_m_s, coherence)
    return np.abs(g_common) ** 2 * s_c[:, None] + np.abs(g_diff) ** 2 * s_d[:, None]


def output_psd_double_sum(h_inputs: np.ndarray, s_inputs: np.ndarray) -> np.ndarray:
    """The textbook Eq. 21: ``S_y = sum_r sum_s H_r S_rs conj(H_s)`` (reference, slow).

    Parameters
    ----------
    h_inputs : ndarray complex (Nf, n_out, n_in)
        Transfer functions from each input to each output (output unit per m of rail input).
    s_inputs : ndarray complex (Nf, n_in, n_in)
        Input cross-spectral matrix, ``S_rs = E[Z_r conj(Z_s)]``, m^2/Hz
        (:func:`railride.track.input_csd_matrix`).

    Returns
    -------
    ndarray (Nf, n_out), real
        PSD of each output, (output unit)^2/Hz.
    """
    return np.einsum("for,frs,fos->fo", h_inputs, s_inputs, np.conj(h_inputs)).real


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
        speeds = check_speeds(speeds_m_s)
        max_block_mib = check_number(
            "max_block_mib", max_block_mib, 0.0, unit="MiB", open_lo=True, kind_error=ValueError
        )
        delay_rtol = check_number(
            "delay_rtol", delay_rtol, 0.0, unit="-", open_lo=True, kind_error=ValueError
        )
        if not (isinstance(cache_mib, (int, float, np.integer, np.floating)) and cache_mib >= 0):
            raise ValueError(f"cache_mib = {cache_mib!r}: expected a number >= 0 (MiB)")
        x = np.asarray(wheel_x_m, dtype=float)
        if x.ndim != 1 or x.size < 1 or not np.all(np.isfinite(x)):
            raise ValueError(
                f"wheel_x_m = {wheel_x_m!r}: expected a 1-D array of finite positions (m)"
            )
        check_delay_resolution(grid, float(x.max() - x.min()), float(speeds.min()), delay_rtol)
        f = np.asarray(grid.f_hz, dtype=float)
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
        kernel = cls(f, speeds, dist, spectrum, (), plan, _panel_factors(grid))
        blocks = []
        for start in range(0, speeds.size, chunk):
            stop = min(start + chunk, speeds.size)
            blocks.append((start, stop, kernel._rows(start, stop) if store else None))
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
        for start, stop, rows in self.blocks:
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


def _check_weights(weight, nf: int, f_hz: np.ndarray) -> np.ndarray:
    if weight is None:
        return np.ones((1, nf))
    wgt = np.asarray(weight, dtype=float)
    squeeze = wgt.ndim == 1
    wgt = np.atleast_2d(wgt)
    if wgt.ndim != 2 or wgt.shape[1] != nf:
        shape = f"({nf},)" if squeeze else f"(n, {nf})"
        raise ValueError(
            f"weight has shape {np.shape(weight)}: expected {shape}, one value per grid frequency"
        )
    bad = ~np.isfinite(wgt) | (wgt < 0)
    if np.any(bad):
        r, i = (int(a[0]) for a in np.nonzero(bad))
        where = f"[{i}]" if squeeze else f"[{r}, {i}]"
        raise ValueError(
            f"weight{where} = {wgt[r, i]!r} at {f_hz[i]:g} Hz: expected a finite value >= 0"
        )
    return wgt


def band_integral_components(
    wt: WheelTransfer,
    grid: FrequencyGrid,
    spectrum: trk.TrackSpectrum,
    speeds_m_s: ArrayLike,
    weights: np.ndarray | None = None,
    *,
    kernel: SpeedKernel | None = None,
    max_block_mib: float = 8.0,
    delay_rtol: float = DELAY_RTOL,
) -> np.ndarray:
    """The four spectral components of ``int |W(f)|^2 S_y(f; v) df`` for many speeds.

    Every ride index is linear in the two track spectra and in the two input parts:
    ``I = a I[Sv, common] + b I[Sc, common] + c I[Sv, diff] + d I[Sc, diff]`` with the
    coherence model's mix ``((a, b), (c, d))`` (:data:`railride.track.COMPONENT_MIX`). Scaling a
    spectrum's amplitudes, or any other coherence mix, needs no new contraction
    (:func:`mix_components`).

    Parameters
    ----------
    wt : WheelTransfer
        Speed-independent transfer functions of the outputs, on ``grid.f_hz``.
    grid : FrequencyGrid
        Frequencies and quadrature weights, Hz.
    spectrum : TrackSpectrum
        Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
    speeds_m_s : array_like (Nv,)
        Speeds, m/s (> 0); ignored when ``kernel`` is given (its speeds are used).
    weights : ndarray (Nf,) or (n_weights, Nf), optional
        Squared weighting magnitudes and/or band indicators on the grid, dimensionless,
        >= 0; several at the cost of little more than one.
    kernel : SpeedKernel, optional
        A kernel built for this grid, spectrum and wheelset geometry (reused across designs).
    max_block_mib, delay_rtol : float
        As for :meth:`SpeedKernel.build` (MiB; relative error, dimensionless).

    Returns
    -------
    ndarray (n_weights, Nv, 2, 2, n_out)
        Axes: weight, speed, spectrum (Sv, Sc), part (common, difference), output; in
        (output unit)^2 (the unit of the outputs' mean square).

    Raises
    ------
    TypeError
        If ``wt``, ``grid`` or ``kernel`` is of the wrong type.
    ValueError
        If ``wt`` or ``kernel`` was built on another grid, or for bad weights or speeds.
    """
    if not isinstance(wt, WheelTransfer):
        raise TypeError(f"wt = {wt!r}: expected a railride.response.WheelTransfer")
    if not isinstance(grid, FrequencyGrid):
        raise TypeError(f"grid = {grid!r}: expected a railride.grid.FrequencyGrid")
    if wt.f_hz.shape != grid.f_hz.shape or not np.array_equal(wt.f_hz, grid.f_hz):
        raise ValueError(
            f"grid: {grid.size} frequencies ({grid.f_hz[0]:g}-{grid.f_hz[-1]:g} Hz) differ from the "
            f"WheelTransfer's {wt.f_hz.size}; evaluate it on grid.f_hz"
        )
    wgt = _check_weights(weights, grid.size, grid.f_hz)
    if kernel is None:
        kernel = SpeedKernel.build(
            grid,
            spectrum,
            speeds_m_s,
            wt.wheel_x_m,
            max_block_mib=max_block_mib,
            delay_rtol=delay_rtol,
        )
    else:
        if not isinstance(kernel, SpeedKernel):
            raise TypeError(f"kernel = {kernel!r}: expected a railride.response.SpeedKernel")
        if kernel.f_hz.shape != grid.f_hz.shape or not np.array_equal(kernel.f_hz, grid.f_hz):
            raise ValueError("kernel: built on another frequency grid; build it with this grid")
        if kernel.spectrum is not spectrum:
            raise ValueError(
                f"kernel: built for spectrum {kernel.spectrum.name!r}, not {spectrum.name!r}"
            )
    rhs = contraction_rhs(wt, grid, kernel.distances_m, wgt)
    t = kernel.contract(rhs)  # (nv, spectrum, (weight, part, output))
    n_out = wt.common.shape[1]
    t = t.reshape(t.shape[0], 2, wgt.shape[0], 2, n_out)
    return np.moveaxis(t, 2, 0)


def mix_components(components: np.ndarray, coherence: str) -> np.ndarray:
    """Mean squares of one coherence model from :func:`band_integral_components`' result.

    Parameters
    ----------
    components : ndarray (..., 2, 2, n_out)
        Components in (output unit)^2, axes -3 the spectrum (Sv, Sc) and -2 the part (common,
        difference).
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model, whose :data:`railride.track.COMPONENT_MIX` weights the components.

    Returns
    -------
    ndarray
        Mean squares in (output unit)^2, shape ``components.shape[:-3] + (n_out,)``.
    """
    (a, b), (c, d) = trk.COMPONENT_MIX[_check_coherences(coherence, "coherence")[0]]
    x = np.asarray(components)
    return a * x[..., 0, 0, :] + b * x[..., 1, 0, :] + c * x[..., 0, 1, :] + d * x[..., 1, 1, :]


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


def _check_coherences(coherences, label: str = "coherences") -> tuple[str, ...]:
    if isinstance(coherences, str):
        names: tuple = (coherences,)
    else:
        try:
            names = tuple(coherences)
        except TypeError:
            raise ValueError(
                f"{label} = {coherences!r}: expected a name or a sequence of names "
                f"from {trk.COHERENCE_MODELS}"
            ) from None
    if not names:
        raise ValueError(
            f"{label} = {coherences!r}: expected at least one of {trk.COHERENCE_MODELS}"
        )
    for name in names:
        if name not in trk.COMPONENT_MIX:
            raise ValueError(
                f"{label}: {name!r} is not a coherence model; expected one of {trk.COHERENCE_MODELS}"
            )
    return tuple(dict.fromkeys(names))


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


def band_integrals_by_coherence(
    wt: WheelTransfer,
    grid: FrequencyGrid,
    spectrum: trk.TrackSpectrum,
    speeds_m_s: ArrayLike,
    coherences: str | Sequence[str] = trk.COHERENCE_MODELS,
    weight: np.ndarray | None = None,
    max_block_mib: float = 8.0,
    delay_rtol: float = DELAY_RTOL,
    *,
    kernel: SpeedKernel | None = None,
) -> dict[str, np.ndarray]:
    """Integrals ``int |W(f)|^2 S_y(f; v) df`` for many speeds and coherence models at once.

    The frequency response ``wt`` does not depend on speed; per speed only the phases
    ``e^{j w dx / v}`` of the distinct wheelset distances dx and the two track spectra change.
    Both are computed once per speed (the :class:`SpeedKernel`) and shared by the common and
    difference parts and by every coherence model (:data:`railride.track.COMPONENT_MIX`,
    :func:`band_integral_components`); the contraction over frequency is one matrix product
    per block of speeds.

    Parameters
    ----------
    wt : WheelTransfer
        Speed-independent transfer functions of the outputs from each wheelset (output unit
        per metre of rail input), evaluated on ``grid.f_hz``.
    grid : FrequencyGrid
        Frequencies and quadrature weights (Hz); its rule and widest panel are checked against
        the slowest speed (:func:`check_delay_resolution`).
    spectrum : TrackSpectrum
        Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
    speeds_m_s : array_like (Nv,)
        Speeds, m/s (> 0), in any order (ignored when ``kernel`` is given).
    coherences : str or sequence of str
        Rail coherence models ("correlated", "uncorrelated", "partial").
    weight : ndarray (Nf,), optional
        Squared magnitude of a frequency weighting (and/or a band indicator) on the grid,
        dimensionless, >= 0.
    max_block_mib : float
        Working memory per block of speeds, MiB (> 0): speeds are processed in blocks so that
        memory stays bounded for any number of speeds (at least one speed per block). Blocks
        of 4-16 MiB were fastest here; 64 MiB is ~30 % slower (benchmarks/README.md).
    delay_rtol : float
        Relative error bound allowed for the wheelset-delay oscillations (:data:`DELAY_RTOL`).
    kernel : SpeedKernel, optional
        The speed-dependent factor, built once for this grid and spectrum and reused across
        designs (:meth:`SpeedKernel.build` with ``cache_mib``).

    Returns
    -------
    dict of str to ndarray (Nv, n_out)
        Mean-square values per coherence model in (output unit)^2; ``sqrt`` gives r.m.s.

    Raises
    ------
    ValueError
        For bad inputs, and when the grid's rule cannot integrate the wheelset-delay
        oscillation at the slowest speed to ``delay_rtol`` (:func:`check_delay_resolution`):
        build the grid with ``ride_grid(..., v_min_m_s=...)``.
    """
    names = _check_coherences(coherences)
    if weight is not None and np.ndim(weight) != 1:
        raise ValueError(
            f"weight has shape {np.shape(weight)}: expected ({grid.size},), one value per grid "
            "frequency (band_integral_components takes several)"
        )
    comp = band_integral_components(
        wt,
        grid,
        spectrum,
        speeds_m_s,
        weight,
        kernel=kernel,
        max_block_mib=max_block_mib,
        delay_rtol=delay_rtol,
    )[0]
    return {name: mix_components(comp, name) for name in names}


def band_integrals(
    wt: WheelTransfer,
    grid: FrequencyGrid,
    spectrum: trk.TrackSpectrum,
    speeds_m_s: ArrayLike,
    coherence: str = "partial",
    weight: np.ndarray | None = None,
    max_block_mib: float = 8.0,
) -> np.ndarray:
    """Integrals ``int |W(f)|^2 S_y(f; v) df`` for many speeds at once, shape (Nv, n_out).

    One coherence model of :func:`band_integrals_by_coherence`.

    Parameters
    ----------
    wt : WheelTransfer
        Transfer functions of the outputs from each wheelset, evaluated on ``grid.f_hz``.
    grid : FrequencyGrid
        Frequencies and quadrature weights, Hz.
    spectrum : TrackSpectrum
        Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
    speeds_m_s : array_like (Nv,)
        Speeds, m/s (> 0).
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.
    weight : ndarray (Nf,), optional
        Squared weighting magnitude and/or band indicator on the grid, dimensionless, >= 0.
    max_block_mib : float
        Working memory per block of speeds, MiB.

    Returns
    -------
    ndarray (Nv, n_out)
        Mean-square values in (output unit)^2.

    Raises
    ------
    TypeError
        If ``coherence`` is not one name.
    """
    if not isinstance(coherence, str):
        raise TypeError(
            f"coherence = {coherence!r}: expected one name (band_integrals_by_coherence takes several)"
        )
    _check_coherences(coherence, "coherence")
    return band_integrals_by_coherence(
        wt, grid, spectrum, speeds_m_s, coherence, weight, max_block_mib
    )[coherence]


# ---------------------------------------------------------------------------- geometric filtering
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

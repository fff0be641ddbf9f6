"""Band integrals of output PSDs over a frequency grid, for many speeds and coherence models.

The mean square of an output over a band, ``int W(f)^2 S_y(f) df``, for every speed of a
sweep: the design's right-hand side (:func:`railride.kernel.contraction_rhs`) contracted with
the speed kernel (:class:`railride.kernel.SpeedKernel`) gives four spectral components per
output (:func:`band_integral_components`), which each coherence model of the rails mixes
(:func:`mix_components`, :data:`railride.track.COMPONENT_MIX`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from . import track as trk
from .delays import DELAY_RTOL
from .grid import FrequencyGrid
from .kernel import SpeedKernel, contraction_rhs
from .transfer import WheelTransfer

__all__ = [
    "band_integral_components",
    "band_integrals",
    "band_integrals_by_coherence",
    "mix_components",
]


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

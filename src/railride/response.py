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

This module is the one import for the response's public API; the concepts live in their own
modules: the transfer functions (:mod:`railride.transfer`), the wheelset delays and their
phases (:mod:`railride.delays`), the speed kernel (:mod:`railride.kernel`), the band integrals
(:mod:`railride.integrals`) and geometric filtering (:mod:`railride.filtering`). Here: the
output PSD at one speed (:func:`output_psd`) and its textbook reference
(:func:`output_psd_double_sum`).
"""

from __future__ import annotations

import numpy as np

from . import track as trk
from .delays import (
    DELAY_RTOL,
    MAX_SPEED_M_S,
    _check_speed_scalar,
    check_delay_resolution,
    check_speeds,
    wheelset_distances,
)
from .filtering import averaging_frequencies, find_anti_peaks
from .frf import omega
from .integrals import (
    _check_coherences,
    band_integral_components,
    band_integrals,
    band_integrals_by_coherence,
    mix_components,
)
from .kernel import SpeedKernel, contraction_rhs
from .transfer import WheelTransfer, wheel_transfer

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

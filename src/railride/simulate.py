"""Time-domain simulation of the vehicle model on a random track, and EN 12299 from the records.

An independent check of the frequency-domain chain (``frf`` -> ``response`` -> ``ride``): this
module uses only the assembled matrices of :mod:`railride.model` and the track description of
:mod:`railride.track`; it never calls the frequency-response code.

Model
-----
The second-order system ``M X'' + C X' + K X = D u`` (``model.py``: DOF and input order, the
floor displacement field) is written in first-order form ``x = [X, X']``,

    x' = A x + B u,   A = [[0, I], [-M^-1 K, -M^-1 C]],   B = [[0], [M^-1 D]],

and diagonalised once, ``A = V diag(lambda) V^-1`` (right eigenvectors ``V``; the rows of
``V^-1`` are the left ones). Each mode ``eta = (V^-1 x)_m`` obeys ``eta' = lambda eta + q(t)``
with the modal forcing ``q = (V^-1 B)_m u``. Of a complex-conjugate pair only the member with
``Im lambda > 0`` is simulated and counted twice (``x`` is real); real (overdamped) poles once.

Exact discretisation (first-order hold)
---------------------------------------
For an input linear between the samples ``u_k = u(k h)`` the recursion

    eta_{k+1} = mu eta_k + h (phi1 - phi2) q_k + h phi2 q_{k+1},   mu = e^{lambda h},

with ``phi1(z) = (e^z - 1)/z`` and ``phi2(z) = (e^z - 1 - z)/z^2`` at ``z = lambda h``, is exact
(no approximation beyond round-off); ``phi1, phi2`` are read off the matrix exponential of
``[[z, 1, 0], [0, 0, 1], [0, 0, 0]]`` (:func:`foh_coefficients`), which stays accurate for
small ``|z|``. Per mode this is a first-order IIR filter, run by ``scipy.signal.lfilter`` in
blocks of samples (memory stays bounded for any record length).

Outputs: a floor point's vertical acceleration is ``c X''`` with ``c = model.body_vector``;
``X'' = M^-1 (D u - C X' - K X)``. The feed-through ``c M^-1 D`` is zero because the rail
inputs act through the Hertz springs on the wheelsets only and ``M`` is diagonal: checked
for every output (:func:`acceleration_rows` raises otherwise), so ``y = C_a x`` exactly.

Track input and exact wheelbase delays
--------------------------------------
The two rail profiles come from :func:`railride.track.synthesise_profile` (spectrum, coherence
model, seed, ``method``), band-limited to wavelengths ``v/f_max .. v/f_min``. Each wheel-rail
contact reads the same profile at its own position ``x_w + v t``; with the sample spacing
``dx = v h`` chosen so that every wheelset offset ``x_w - x_min`` is a whole number of samples
(:func:`sample_rate`: for the series-100 car the offsets 0, 2.5, 17.5 and 20 m are multiples of
2.5 m, so ``fs = j v / 2.5 m`` with the smallest integer ``j`` giving ``fs >= fs_min``), every
contact sees the profile shifted by an integer number of samples: the delays are exact and the
input of every contact is the same piecewise-linear function of time, for which the recursion
above is exact. (For offsets without a usable common divisor each wheelset reads a copy of the
periodic, band-limited profile advanced by its fractional offset in the frequency domain,
which keeps the delays exact at every synthesised wavenumber; ``TrackRun.integer_offsets`` is
then False.)

A profile linear between its samples has the spectrum of the samples times ``sinc^2(n dx)``
plus images at ``n + m/dx``. The samples are therefore pre-emphasised by ``1/sinc^2(n dx)``
(an exact operation on the periodic profile): the piecewise-linear track then has the target
PSD at every synthesised wavenumber, and the images start at ``fs - f_max`` (300 Hz for the
default ``fs_min = 4 f_max = 400 Hz``), far above every pole that moves the car body (the
wheelset modes are at 131-159 Hz). Default band 0.4-100 Hz: the band of the EN 12299 Wb
weighting and of the paper's ride index (``railride.ride.DEFINITIONS["wb_rms"]``); at 300 km/h
it spans wavelengths of 0.83-208 m, sampled every ``dx = 0.208 m`` (4 samples per shortest
wavelength, ``fs = 400 Hz``).

Start-up transient
------------------
``synthesise_profile`` returns a periodic profile (period = its length). The simulation of a
record of exactly one period starts, by default (``start="periodic"``), in the periodic steady
state: the zero-state response over one period gives each mode's end value ``r``, and
``eta_0 = r / (1 - mu^N)`` is the initial value that the period reproduces; adding
``mu^k eta_0`` to the zero-state response gives the steady-state response exactly (no record is
discarded, so the mean square of a random-phase record is exactly the sum over its lines).
``start="rest"`` instead starts from rest and discards ``transient_s(model)`` seconds, the time
in which the slowest mode's initial condition decays by ``1e-6``: ``ln(1e6) / min(-Re lambda)``
= 40.2 s for the flexible car (the 2nd bending mode, 15.12 Hz with zeta 0.003, decays at
0.344 1/s), 9.3 s for the rigid car (slowest decay 1.49 1/s). The two agree to that tolerance
(``tests/test_simulate.py``).

EN 12299 from the records, statistics, files
--------------------------------------------
The evaluation of a record (:func:`comfort_time`, :func:`comfort_psd`, :func:`comfort_table`),
the random error of a record (:func:`ms_variance_gaussian`, :func:`ms_variance_random_phase`,
:func:`welch_psd`) and the record writer (:func:`write_run`) live in
:mod:`railride.simulate_comfort` and :mod:`railride.simulate_files`; their names are
importable from here. A run over a given (measured) profile instead of a synthesised one is
:func:`railride.simulate_profile.run_profile`.

Measured (``docs/time_domain.md``, ``tests/test_simulate.py``, ``benchmarks/bench_simulate.py``):

* record length: the Wb-weighted floor accelerations of the series-100 car have effective
  bandwidths ``B_e`` of 2-10 Hz, so 3 standard errors of the r.m.s. <= 1 % need 2-4 hours of a
  Gaussian record; random-phase records need nothing for correlated rails (and the centre line
  with partially correlated rails), 0.4-2.3 ks for partially correlated and 3.4-4.7 ks for
  uncorrelated rails at 200-360 km/h. Agreement with the frequency domain: within 3 SE
  everywhere, and to 0.04 % (the digital Wb filter's deviation) where the record has no
  random error.
* the Gaussian 95th-percentile factor of :func:`railride.comfort.n_mv_from_psd` (1.15-1.24
  here), measured on the 5 s blocks of 1-hour Gaussian records: measured / Gaussian = 1.0055 on
  average (0.990-1.012 over 18 cases, order-statistic error 0.6-1.0 %).
* speed: 10 minutes at 300 km/h, 6 points, 400 Hz in 0.24 s CPU; 1 hour in 1.4 s, 295 MiB peak.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike

from . import budget
from . import track as trk
from ._checks import MAX_SPEED_M_S, check_instance, check_number
from .budget import check as check_budget
from .model import Model
from .parameters import FloorPoint
from .simulate_comfort import (  # noqa: F401 (re-exported: the names of railride.simulate)
    DEFAULT_BAND_HZ,
    SETTLE_TOL,
    _check_band,
    _positive,
    comfort_psd,
    comfort_table,
    comfort_time,
    continuous_comfort,
    ms_variance_gaussian,
    ms_variance_random_phase,
    weighted_steady,
    welch_psd,
)
from .simulate_files import (  # noqa: F401 (re-exported)
    _FIXED_COLUMNS,
    _QUANTITIES,
    _csv_chunks,
    write_run,
)
from .simulate_modal import (  # noqa: F401 (re-exported: the names of railride.simulate)
    TRANSIENT_TOL,
    ModalForm,
    acceleration_rows,
    foh_coefficients,
    modal_form,
    state_space,
    transient_s,
)
from .units import KMH_PER_M_S

if TYPE_CHECKING:
    import pandas as pd


__all__ = [
    "DEFAULT_BAND_HZ",
    "ModalForm",
    "TrackRun",
    "acceleration_rows",
    "comfort_psd",
    "comfort_table",
    "comfort_time",
    "continuous_comfort",
    "foh_coefficients",
    "modal_form",
    "ms_variance_gaussian",
    "ms_variance_random_phase",
    "run_track",
    "sample_rate",
    "simulate_inputs",
    "state_space",
    "transient_s",
    "weighted_steady",
    "welch_psd",
    "write_run",
]

#: Default lower bound of the sample rate, as a multiple of the band's upper frequency.
FS_PER_F_MAX = 4.0

#: Samples per block of the recursion (bounded memory: about 12 MB of modal states per block).
BLOCK_SAMPLES = 1 << 15


# --------------------------------------------------------------------------- checks
# --------------------------------------------------------------------------- recursion
def _run_modal(
    modal: ModalForm,
    g: np.ndarray,
    fs_hz: float,
    n_samples: int,
    block_inputs: Callable[[int, int], np.ndarray],
    out: np.ndarray,
    start: str,
    progress: Callable[[int, int], None] | None = None,
    block: int = BLOCK_SAMPLES,
    eta0: np.ndarray | None = None,
) -> None:
    """Run the modal recursion over ``n_samples`` samples, writing ``Re(G eta)`` into ``out``.

    ``block_inputs(k0, k1)`` returns the inputs (k1 - k0, 8) of samples k0..k1-1 and must be
    periodic with period ``n_samples`` for ``start="periodic"``; ``g`` (k, m) is
    :meth:`ModalForm.output_matrix` and ``out`` (n_samples, k) receives the outputs;
    ``eta0`` (m,) is the initial modal state for ``start="rest"`` (default zero).
    """
    from scipy import signal

    h = 1.0 / fs_hz
    mu, b0, b1 = foh_coefficients(modal.poles, h)
    beta = modal.inputs
    m = beta.shape[0]
    z = None  # lfilter states (m,)
    q0 = None
    eta = np.empty((m, min(block, n_samples)), dtype=complex)
    for k0 in range(0, n_samples, block):
        k1 = min(n_samples, k0 + block)
        q = beta @ block_inputs(k0, k1).T  # modal forcing (m, L)
        if z is None:
            q0 = q[:, 0].copy()
            z = -b0 * q0  # eta_0 = 0 (rest): lfilter's first output is b0 q_0 + z
            if eta0 is not None:
                z = z + eta0
        e = eta[:, : k1 - k0]
        for j in range(m):
            e[j], zf = signal.lfilter([b0[j], b1[j]], [1.0, -mu[j]], q[j], zi=z[j : j + 1])
            z[j] = zf[0]
        out[k0:k1] = (g @ e).real.T
        if progress is not None:
            progress(k1, n_samples)
    if start == "periodic":
        # zero-state end value eta_N (q_N = q_0 by periodicity), then the periodic initial value
        eta_n = b0 * q0 + z
        mu_n = np.exp(modal.poles * (n_samples * h))
        eta0 = eta_n / (1.0 - mu_n)
        if not np.any(eta0):
            return
        # add mu^k eta0 = e^{lambda h k} eta0 until every term has decayed by 1e-18
        decay = -np.real(modal.poles) * h  # per sample
        k_end = min(n_samples, math.ceil(math.log(1e18) / float(decay.min())) + 1)
        for k0 in range(0, k_end, block):
            k1 = min(k_end, k0 + block)
            hom = eta0[:, None] * np.exp(np.outer(modal.poles * h, np.arange(k0, k1)))
            out[k0:k1] += (g @ hom).real.T


def simulate_inputs(
    model: Model | ModalForm,
    inputs: ArrayLike,
    fs_hz: float,
    state_rows: ArrayLike,
    start: str = "rest",
    x0: ArrayLike | None = None,
) -> np.ndarray:
    """Outputs of the model for sampled rail inputs, exact for inputs linear between samples.

    Parameters
    ----------
    model : Model or ModalForm
    inputs : array_like (N, 8)
        Rail displacement at each contact (m), in ``model.input_names`` order, sampled at
        ``fs_hz``; linear between samples.
    fs_hz : float
        Sample rate, Hz (> 0).
    state_rows : array_like (k, 2n)
        State-output rows, e.g. :func:`acceleration_rows` (floor accelerations, m/s^2 per m).
    start : {"rest", "periodic"}
        "rest": zero initial state (``x(0) = 0``, the input starts at ``inputs[0]``);
        "periodic": the periodic steady state for inputs periodic with period N samples.
    x0 : array_like (2n,), optional
        Initial state ``[X, X']`` (m, rad; m/s, rad/s) for ``start="rest"``; default zero.

    Returns
    -------
    ndarray (N, k)
        Output samples.

    Raises
    ------
    ValueError
        For an unknown start, inputs of the wrong shape or not finite, or a bad ``x0``.
    """
    modal = model if isinstance(model, ModalForm) else modal_form(model)
    fs = _positive(fs_hz, "fs_hz", "Hz")
    if start not in ("rest", "periodic"):
        raise ValueError(f"start = {start!r}: expected 'rest' or 'periodic'")
    u = np.asarray(inputs, dtype=float)
    n_in = modal.inputs.shape[1]
    if u.ndim != 2 or u.shape[1] != n_in or u.shape[0] < 2:
        raise ValueError(f"inputs has shape {u.shape}: expected (N >= 2, {n_in})")
    if not np.all(np.isfinite(u)):
        raise ValueError("inputs: expected finite rail displacements (m)")
    eta0 = None
    if x0 is not None:
        if start != "rest":
            raise ValueError("x0: an initial state is only used with start='rest'")
        x = np.asarray(x0, dtype=float)
        if x.shape != (modal.right.shape[0],) or not np.all(np.isfinite(x)):
            raise ValueError(f"x0 has shape {x.shape}: expected ({modal.right.shape[0]},) finite")
        eta0 = modal.modal_state(x)
    g = modal.output_matrix(state_rows)
    out = np.empty((u.shape[0], g.shape[0]))
    _run_modal(modal, g, fs, u.shape[0], lambda k0, k1: u[k0:k1], out, start, eta0=eta0)
    return out


# --------------------------------------------------------------------------- track runs
def _commensurate_base(offsets_m: np.ndarray, atol_m: float = 1e-9, max_divisor: int = 64):
    """Largest ``D`` (m) with every offset a whole multiple of it (to ``atol_m``), or None."""
    d = np.abs(offsets_m[offsets_m > atol_m])
    if d.size == 0:
        return None
    for p in range(1, max_divisor + 1):
        base = d.min() / p
        k = np.round(d / base)
        if np.all(np.abs(d - k * base) <= atol_m):
            return float(base)
    return None


def sample_rate(
    model: Model, v_m_s: float, fs_min_hz: float
) -> tuple[float, float, np.ndarray, bool]:
    """Sample rate making every wheelset offset a whole number of samples at speed ``v_m_s``.

    With ``D`` the largest length dividing every offset ``x_w - x_min`` (2.5 m for the
    series-100 car: offsets 0, 2.5, 17.5, 20 m), ``dx = D / j`` and ``fs = v / dx`` with the
    smallest integer ``j`` giving ``fs >= fs_min_hz`` (at most ``fs_min + v / D``). If there is
    no such ``D`` (none among min offset / p, p <= 64, to 1e-9 m) or it would need
    ``fs > 2 fs_min``, ``fs = fs_min`` and the offsets are fractional (:func:`run_track` then
    shifts the periodic profile by the fractional part exactly, in the frequency domain).

    Parameters
    ----------
    model : Model
    v_m_s : float
        Train speed, m/s (> 0).
    fs_min_hz : float
        Lowest acceptable sample rate, Hz (> 0).

    Returns
    -------
    fs_hz : float
        Sample rate, Hz.
    dx_m : float
        Track sample spacing ``v / fs``, m.
    offsets : ndarray (Nw,)
        Offsets ``(x_w - x_min) / dx`` of the wheelsets in samples (model order, leading first).
    integer : bool
        True if every offset is a whole number of samples.
    """
    v = _positive(v_m_s, "v_m_s", "m/s")
    fs_min = _positive(fs_min_hz, "fs_min_hz", "Hz")
    x = np.asarray(model.vehicle.wheelset_x, dtype=float)
    off_m = x - x.min()
    base = _commensurate_base(off_m)
    if base is not None:
        j = max(1, math.ceil(base * fs_min / v - 1e-9))
        if v * j / base <= 2.0 * fs_min:
            return v * j / base, base / j, np.round(off_m / base) * j, True
    dx = v / fs_min
    off = off_m / dx
    return fs_min, dx, off, bool(np.all(off == np.round(off)))


@dataclass(frozen=True, eq=False)
class TrackRun:
    """A simulated record: outputs at floor points over one period of a synthesised track.

    Attributes
    ----------
    values : ndarray (N, k)
        Vertical acceleration (m/s^2) or roll acceleration (rad/s^2) at each point.
    names : tuple of str
        Point names (columns of ``values``).
    x_m, y_m : ndarray (k,)
        Point positions, m.
    quantity : {"vertical", "roll"}
    fs_hz : float
        Sample rate, Hz.
    v_m_s : float
        Train speed, m/s.
    dx_m : float
        Track sample spacing ``v / fs``, m.
    offsets : ndarray (Nw,)
        Wheelset offsets ``(x_w - x_min) / dx`` in samples (leading wheelset first).
    integer_offsets : bool
        Whether every offset is a whole number of samples (else the profile was shifted by the
        fractional part in the frequency domain, see :func:`sample_rate`).
    body, spectrum, coherence, method, start : str
        Car-body variant (``flexible`` or ``rigid``), track spectrum name, rail coherence
        model, synthesis method, start of the simulation (``periodic`` or ``rest``).
    seed : int
    band_hz : (float, float)
        Band of the synthesised track at this speed, Hz.
    discarded_s : float
        Start-up time simulated and discarded before the record (0 for ``start="periodic"``).

    profiles : (ndarray, ndarray) or None
        The two (pre-emphasised) rail profiles, m, if ``keep_profiles`` was asked for.
    """

    values: np.ndarray
    names: tuple[str, ...]
    x_m: np.ndarray
    y_m: np.ndarray
    quantity: str
    fs_hz: float
    v_m_s: float
    dx_m: float
    offsets: np.ndarray
    integer_offsets: bool
    body: str
    spectrum: str
    coherence: str
    method: str
    start: str
    seed: int
    band_hz: tuple[float, float]
    discarded_s: float = 0.0
    profiles: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return self.values.shape[0]

    @property
    def record_s(self) -> float:
        """Record length, s (one period of the track)."""
        return self.n_samples / self.fs_hz

    @property
    def t_s(self) -> np.ndarray:
        """Sample times, s (``arange(N) / fs_hz``)."""
        return np.arange(self.n_samples) / self.fs_hz

    def column(self, name: str) -> np.ndarray:
        """The record of one point.

        Parameters
        ----------
        name : str
            Point name, one of :attr:`names`.

        Returns
        -------
        ndarray (N,)
            Acceleration, m/s^2 (rad/s^2 for roll).

        Raises
        ------
        ValueError
            If there is no such point.
        """
        try:
            return self.values[:, self.names.index(name)]
        except ValueError:
            raise ValueError(f"point = {name!r}: expected one of {self.names}") from None

    def frame(self) -> pd.DataFrame:
        """Tidy table: one row per (point, sample); columns of ``docs/conventions.md``.

        Returns
        -------
        DataFrame
            ``body, spectrum, coherence, v_kmh, seed, point, x_m, y_m, t_s`` and
            ``accel_m_s2`` (or ``roll_accel_rad_s2``).
        """
        n, k = self.values.shape
        t = np.tile(self.t_s, k)
        fixed = (
            self.body,
            self.spectrum,
            self.coherence,
            self.v_m_s * KMH_PER_M_S,
            self.seed,
            np.repeat(np.array(self.names, dtype=object), n),
            np.repeat(self.x_m, n),
            np.repeat(self.y_m, n),
        )
        import pandas as pd  # here: a run refused for its size never needs pandas

        return pd.DataFrame(
            {
                **dict(zip(_FIXED_COLUMNS, fixed)),
                "t_s": t,
                _QUANTITIES[self.quantity]: self.values.T.reshape(-1),
            }
        )


def _points(points) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    if not isinstance(points, Mapping) or not points:
        raise ValueError(
            f"points = {points!r}: expected a non-empty mapping of name to FloorPoint or (x_m, y_m)"
        )
    names, xs, ys = [], [], []
    for name, p in points.items():
        if hasattr(p, "x_m"):
            x, y = float(p.x_m), float(p.y_m)
        else:
            try:
                x, y = (float(c) for c in p)
            except (TypeError, ValueError):
                raise ValueError(
                    f"points[{name!r}] = {p!r}: expected a FloorPoint or (x_m, y_m) in m"
                ) from None
        names.append(str(name))
        xs.append(x)
        ys.append(y)
    return tuple(names), np.array(xs), np.array(ys)


def foh_preemphasis(z_m: np.ndarray) -> np.ndarray:
    """Samples of a periodic profile whose piecewise-linear interpolant has their spectrum.

    Divides every DFT coefficient ``k`` by ``sinc^2(k / N)`` (the spectrum of the linear
    interpolation kernel at wavenumber ``k / (N dx)``), so that the profile linear between the
    returned samples has the Fourier coefficients of ``z_m`` at every wavenumber below the
    Nyquist wavenumber (plus images above it, see the module docstring).
    """
    z = np.asarray(z_m, dtype=float)
    n = z.size
    spec = np.fft.rfft(z)
    spec /= np.sinc(np.arange(spec.size) / n) ** 2
    return np.fft.irfft(spec, n=n)


def _advance(z: np.ndarray, samples: float) -> np.ndarray:
    """A periodic band-limited sequence advanced by a fraction of a sample: ``z(k + samples)``."""
    n = z.size
    spec = np.fft.rfft(z)
    spec *= np.exp(2j * np.pi * samples * np.arange(spec.size) / n)
    if n % 2 == 0:  # the Nyquist bin holds no synthesised line (synthesise_profile): keep it real
        spec[-1] = spec[-1].real
    return np.fft.irfft(spec, n=n)


#: Bytes per sample of the rail profiles' synthesis (spectra and transforms, transient) and of
#: the analysis that follows a run (weighted records, block r.m.s.), upper bounds.
_SYNTH_BYTES_PER_SAMPLE = 32
_ANALYSIS_BYTES_PER_SAMPLE = 16


def run_estimate(
    n_samples: int, n_discard: int, n_points: int, n_wheelsets: int, integer_offsets: bool
) -> tuple[float, float]:
    """Memory (bytes) and time (s) of :func:`run_track` and the analysis of its record.

    Parameters
    ----------
    n_samples, n_discard : int
        Samples of the record and of the discarded transient.
    n_points : int
        Output points.
    n_wheelsets : int
        Wheelsets (contacts per rail).
    integer_offsets : bool
        Whether every wheelset reads the rail at a whole sample (else each reads its own
        shifted copy of both rails).

    Returns
    -------
    (float, float)
        Bytes (every large array at once) and seconds (one core, quiet machine:
        :data:`railride.budget.SIMULATE_S_PER_SAMPLE_POINT`).
    """
    total = n_samples + n_discard
    per_sample = 16 + _SYNTH_BYTES_PER_SAMPLE + _ANALYSIS_BYTES_PER_SAMPLE
    if not integer_offsets:
        per_sample += 16 * n_wheelsets
    nbytes = 8.0 * total * n_points + float(per_sample) * n_samples
    seconds = budget.SIMULATE_S_PER_SAMPLE_POINT * total * n_points
    return nbytes, seconds


def _run_arguments(
    v_m_s: float,
    record_s: float | None,
    track_m: float | None,
    seed: int,
    coherence: str,
    quantity: str,
    band_hz: tuple[float, float],
    fs_min_hz: float | None,
    method: str,
    start: str,
) -> tuple[float, tuple[float, float], float, float]:
    """:func:`run_track`'s scalar arguments checked: speed (m/s), band (Hz), lowest sample
    rate (Hz) and record length (s), each refused with a message naming it."""
    v = check_number("v_m_s", v_m_s, 0.0, MAX_SPEED_M_S, "m/s", open_lo=True)
    if quantity not in _QUANTITIES:
        raise ValueError(f"quantity = {quantity!r}: expected one of {tuple(_QUANTITIES)}")
    if start not in ("periodic", "rest"):
        raise ValueError(f"start = {start!r}: expected 'periodic' or 'rest'")
    if coherence not in trk.COHERENCE_MODELS:
        raise ValueError(f"coherence = {coherence!r}: expected one of {trk.COHERENCE_MODELS}")
    if method not in ("random_phase", "gaussian"):
        raise ValueError(f"method = {method!r}: expected 'random_phase' or 'gaussian'")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed = {seed!r}: expected an integer >= 0")
    f_lo, f_hi = _check_band(band_hz)
    fs_min = FS_PER_F_MAX * f_hi if fs_min_hz is None else _positive(fs_min_hz, "fs_min_hz", "Hz")
    if fs_min < 2.0 * f_hi:
        raise ValueError(
            f"fs_min_hz = {fs_min!r}: below twice the band's f_max = {f_hi!r} Hz (Nyquist); "
            f"use at least {FS_PER_F_MAX * f_hi:g} Hz"
        )
    if (record_s is None) == (track_m is None):
        raise ValueError(
            f"record_s = {record_s!r}, track_m = {track_m!r}: give exactly one of them"
        )
    if record_s is None:
        record_s = _positive(track_m, "track_m", "m") / v
    record_s = _positive(record_s, "record_s", "s")
    if record_s * f_lo < 10.0:
        raise ValueError(
            f"record_s = {record_s!r}: a record of the band {f_lo:g}-{f_hi:g} Hz needs at least "
            f"10 / f_min = {10.0 / f_lo:g} s (10 periods of the longest wavelength)"
        )
    return v, (f_lo, f_hi), fs_min, record_s


def _rails(
    spectrum: trk.TrackSpectrum,
    n: int,
    dx: float,
    seed: int,
    coherence: str,
    band_hz: tuple[float, float],
    v: float,
    method: Literal["random_phase", "gaussian"],
) -> tuple[np.ndarray, np.ndarray]:
    """The right and left rail profiles (m) of one track period, ``n`` samples ``dx`` m apart,
    band-limited to ``band_hz`` (Hz) at ``v`` (m/s), first-order-hold pre-emphasised."""
    n_lo, n_hi = (float(x) for x in trk.spatial_frequency(list(band_hz), v))  # cycle/m
    n_band = (n_lo, n_hi)
    right, left = (
        foh_preemphasis(
            trk.synthesise_profile(
                spectrum,
                n * dx,
                dx,
                seed,
                side,
                coherence,
                n_band_cyc_per_m=n_band,
                method=method,
            )[1]
        )
        for side in ("right", "left")
    )
    if right.size != n:
        raise AssertionError("profile length differs from the record length")
    return right, left


def run_track(
    model: Model,
    spectrum: trk.TrackSpectrum,
    v_m_s: float,
    points: Mapping[str, FloorPoint | tuple[float, float]],
    *,
    record_s: float | None = None,
    track_m: float | None = None,
    seed: int = 0,
    coherence: str = "partial",
    quantity: str = "vertical",
    band_hz: tuple[float, float] = DEFAULT_BAND_HZ,
    fs_min_hz: float | None = None,
    method: Literal["random_phase", "gaussian"] = "random_phase",
    start: str = "periodic",
    keep_profiles: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> TrackRun:
    """Simulate a run over one period of a synthesised random track.

    Parameters
    ----------
    model : Model
    spectrum : TrackSpectrum
        Vertical and cross-level irregularity PSDs (m^2/(cycle/m)).
    v_m_s : float
        Train speed, m/s (> 0).
    points : mapping of str to FloorPoint or (x_m, y_m)
        Floor points (m); for ``quantity="roll"`` the roll of the cross-section at ``x_m``.
    record_s, track_m : float
        Record length in s, or the track length in m (give one): the record is one period of
        the track, ``N = round(record_s * fs)`` samples. At least ``10 / f_min`` seconds.
    seed : int
        Seed of :func:`railride.track.synthesise_profile` (both rails from one seed).
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.
    quantity : {"vertical", "roll"}
        Vertical acceleration of the points (m/s^2) or roll acceleration (rad/s^2).
    band_hz : (float, float)
        Temporal band of the track at this speed, Hz: wavelengths ``v/f_max .. v/f_min``.
    fs_min_hz : float, optional
        Lowest sample rate, Hz (default ``4 f_max``); raised by :func:`sample_rate` until the
        wheelset offsets are whole numbers of samples.
    method : {"random_phase", "gaussian"}
        Synthesis of :func:`railride.track.synthesise_profile`.
    start : {"periodic", "rest"}
        Periodic steady state (default), or start from rest and discard :func:`transient_s`.
    keep_profiles : bool
        Keep the two (pre-emphasised) rail profiles in ``TrackRun.profiles`` (m).
    progress : callable(done, total), optional
        Called after every block of samples.

    Returns
    -------
    TrackRun

    Raises
    ------
    ValueError
        For an unknown quantity, start, coherence model or method, a bad seed, record length
        or band, or both or neither of ``record_s`` and ``track_m``; a
        :class:`railride._checks.ParameterTypeError` for a model or spectrum of the wrong
        type; a :class:`railride._checks.ParameterError` for a speed above
        :data:`railride._checks.MAX_SPEED_M_S`.
    railride.budget.ResourceError
        For a record whose estimate (:func:`run_estimate`) exceeds the memory or time limit
        (:mod:`railride.budget`), before anything is allocated.
    """
    check_instance("model", model, Model, "a railride.model.Model (railride.model.build_model)")
    check_instance(
        "spectrum",
        spectrum,
        trk.TrackSpectrum,
        "a railride.track.TrackSpectrum (e.g. railride.track.by_name('fra6'))",
    )
    v, (f_lo, f_hi), fs_min, record_s = _run_arguments(
        v_m_s, record_s, track_m, seed, coherence, quantity, band_hz, fs_min_hz, method, start
    )
    names, xs, ys = _points(points)
    if quantity == "vertical":
        rows = np.array([model.body_vector(x, y) for x, y in zip(xs, ys)])
    else:
        rows = np.array([model.roll_vector(x) for x in xs])

    fs, dx, offsets, integer = sample_rate(model, v, fs_min)
    n = round(record_s * fs)
    what = "record_s" if track_m is None else "track_m"

    def check_size(n_discard: int) -> None:
        nbytes, seconds = run_estimate(n, n_discard, len(names), offsets.size, integer)
        check_budget(
            f"{what} = {record_s if track_m is None else track_m:g}",
            nbytes,
            seconds,
            f"{n + n_discard:.4g} samples at {fs:g} Hz x {len(names)} point(s)",
        )

    check_size(0)  # the record alone, before the eigen-analysis (a start from rest adds more)
    modal = modal_form(model)
    n_discard = 0 if start == "periodic" else math.ceil(transient_s(modal) * fs)
    if n_discard:
        check_size(n_discard)
    rails = _rails(spectrum, n, dx, int(seed), coherence, (f_lo, f_hi), v, method)

    g = modal.output_matrix(acceleration_rows(model, rows))
    whole = np.floor(offsets).astype(np.int64)
    frac = offsets - whole
    if integer:
        reads = list(rails)  # every contact reads the rail at sample k + its offset
    else:  # each wheelset reads its own copy, advanced by its fractional offset exactly
        reads = [np.stack([_advance(z, float(phi)) for phi in frac], axis=1) for z in rails]

    def block_inputs(k0: int, k1: int) -> np.ndarray:
        k = np.arange(k0 - n_discard, k1 - n_discard, dtype=np.int64)[:, None] + whole[None, :]
        k %= n
        u = np.empty((k1 - k0, 2 * whole.size))
        for side, z in enumerate(reads):
            u[:, side::2] = z[k] if z.ndim == 1 else np.take_along_axis(z, k, axis=0)
        return u

    total = n + n_discard
    out = np.empty((total, len(names)))
    _run_modal(
        modal, g, fs, total, block_inputs, out, "periodic" if n_discard == 0 else "rest", progress
    )
    return TrackRun(
        values=out[n_discard:] if n_discard else out,
        names=names,
        x_m=xs,
        y_m=ys,
        quantity=quantity,
        fs_hz=fs,
        v_m_s=v,
        dx_m=dx,
        offsets=offsets,
        integer_offsets=integer,
        body="rigid" if model.is_rigid else "flexible",
        spectrum=spectrum.name,
        coherence=coherence,
        method=method,
        start=start,
        seed=int(seed),
        band_hz=(f_lo, f_hi),
        discarded_s=n_discard / fs,
        profiles=rails if keep_profiles else None,
    )

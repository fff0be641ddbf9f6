"""A time-domain run of the car over a given (measured) rail-level profile.

:func:`run_profile` is :func:`railride.simulate.run_track` with the synthesised track replaced
by a :class:`railride.profile.Profile` (``x_m``, ``z_right_m``, ``z_left_m``, uniform spacing
``dx_p``): the same modal recursion (exact for inputs linear between the samples), the same
floor outputs, the same :class:`railride.simulate.TrackRun`.

Contact positions and interpolation
-----------------------------------
At time ``t`` wheelset ``w`` is at track position ``s(t) + (x_w - x_min)``, ``s(t) = v t`` the
position of the rearmost wheelset (``x_min``) from the profile's first sample, and each of its
two contacts reads its own rail there. The profile is read as the function **linear between
its samples** (``np.interp``'s interpolant): the sample rate is ``fs = j v / dx_p`` with the
smallest integer ``j`` giving ``fs >= fs_min`` (so the simulation step ``dx = dx_p / j`` divides
the spacing), and where every wheelset offset ``x_w - x_min`` is a whole number of steps (the
series-100 car: 0, 2.5, 17.5, 20 m, multiples of any spacing that divides 2.5 m, e.g. 0.25 or
0.5 m) every contact's input is linear between the time samples: the recursion is then exact
for that interpolant (no error but round-off). For other offsets the contacts fall between
the steps, the input has kinks between samples and the recursion is exact only to the
``dx``-sampling of the interpolant (``TrackRun.integer_offsets`` is then False).

Linear interpolation of samples has the samples' spectrum times ``sinc^2(n dx_p)``: the
interpolated rails are 19 % lower in amplitude than the samples' content at ``n = 1/(4 dx_p)``
(1 cycle/m for ``dx_p = 0.25 m``: 83 Hz at 300 km/h, where Wb is small) and lose their content
above ``1/(2 dx_p)``. (A profile written by ``railride simulate --out-profile`` is already
pre-emphasised by ``1/sinc^2`` (:func:`railride.simulate.foh_preemphasis`), so its
interpolant has exactly the target spectrum, and running over it reproduces the run.)

Start
-----
``start="rest"`` (a measured profile): the car starts from rest with its rearmost wheelset at
the profile's first sample and runs until the leading wheelset reaches its last sample; the
first :func:`railride.simulate.transient_s` seconds (the slowest mode decayed by 1e-6) are
simulated and discarded. ``start="periodic"``: the profile is read as one period of a
periodic track (positions modulo ``N dx_p``; the step from its last sample back to its first
is part of the track), the record is one period in its periodic steady state, as
``run_track``'s default.

Size
----
The record is held in memory, ``n_samples x n_points`` floats, with the work arrays of
:func:`railride.simulate.run_estimate` and the profile; a run whose estimate exceeds the
memory or time limit (:mod:`railride.budget`: 2 GB, 60 min, ``--max-memory-gb``,
``--max-minutes``) is refused up front with the estimate (the recursion itself runs in blocks
of :data:`railride.simulate.BLOCK_SAMPLES`, with progress).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

from . import budget
from . import simulate as sim
from .model import Model
from .parameters import FloorPoint
from .profile import Profile

__all__ = [
    "PROFILE_BYTES_PER_SAMPLE",
    "check_profile_file_run",
    "profile_of_run",
    "profile_sample_rate",
    "run_profile",
]

#: Memory of the profile itself during a run, bytes per profile sample (x, two rails).
PROFILE_BYTES_PER_SAMPLE = 24

#: Tolerance (m) within which a wheelset offset counts as a whole number of steps.
OFFSET_ATOL_M = 1e-9


def profile_sample_rate(
    model: Model, v_m_s: float, dx_m: float, fs_min_hz: float
) -> tuple[float, int, np.ndarray, bool]:
    """Sample rate of a run over a profile sampled every ``dx_m``: ``fs = j v / dx_m``.

    Parameters
    ----------
    model : Model
        The vehicle model (its wheelset positions).
    v_m_s : float
        Train speed, m/s (> 0).
    dx_m : float
        Spacing of the profile, m (> 0).
    fs_min_hz : float
        Lowest acceptable sample rate, Hz (> 0).

    Returns
    -------
    fs_hz : float
        Sample rate, Hz (the smallest ``j v / dx_m >= fs_min_hz``, integer ``j``).
    j : int
        Time steps per profile sample.
    offsets : ndarray (Nw,)
        Wheelset offsets ``(x_w - x_min) / (dx_m / j)`` in time steps (model order).
    integer : bool
        True if every offset is a whole number of steps (to 1e-9 m); the offsets are then
        rounded to whole numbers.
    """
    v = sim._positive(v_m_s, "v_m_s", "m/s")
    dx = sim._positive(dx_m, "dx_m", "m")
    fs_min = sim._positive(fs_min_hz, "fs_min_hz", "Hz")
    j = max(1, math.ceil(fs_min * dx / v - 1e-9))
    step = dx / j
    x = np.asarray(model.vehicle.wheelset_x, dtype=float)
    off = (x - x.min()) / step
    integer = bool(np.all(np.abs(off - np.round(off)) * step <= OFFSET_ATOL_M))
    return j * v / dx, j, np.round(off) if integer else off, integer


def check_profile_file_run(
    model: Model,
    path: str | Path,
    v_m_s: float,
    n_points: int,
    fs_min_hz: float | None = None,
) -> None:
    """Refuse a run over a profile file that the memory or time limit cannot hold, before
    the file is read.

    The rows come from the file's size and first lines (:func:`railride.tablefile.table_size`),
    the spacing from its first two rows; the run is then estimated as :func:`run_profile` does,
    as an upper bound (``n_rows x j`` samples, no transient discarded). A file whose first rows
    cannot be read this way is left to :func:`railride.profile.read_profile` (its errors).

    Parameters
    ----------
    model : Model
        The vehicle model.
    path : str or Path
        The profile CSV (``.gz``: gzip).
    v_m_s : float
        Train speed, m/s (> 0).
    n_points : int
        Output points (a count).
    fs_min_hz : float, optional
        Lowest sample rate, Hz (default as :func:`run_profile`).

    Raises
    ------
    railride.budget.ResourceError
        For an estimate above the memory or time limit (naming the file and the speed).
    """
    import gzip

    from . import tablefile
    from ._checks import ParameterError

    path = Path(path)
    if not path.is_file():
        return
    try:
        size = tablefile.table_size(path, f"profile {str(path)!r}")
        opener = gzip.open if path.suffix.lower() == ".gz" else open
        with opener(path, "rt", encoding="utf-8", errors="replace") as fh:
            lines = [fh.readline() for _ in range(3)]
        header = [c.strip() for c in lines[0].split(",")]
        k = header.index("x_m")
        dx = float(lines[2].split(",")[k]) - float(lines[1].split(",")[k])
    except (OSError, EOFError, ValueError, IndexError, ParameterError):
        return
    if not (math.isfinite(dx) and dx > 0):
        return
    v = sim._positive(v_m_s, "v_m_s", "m/s")
    fs_min = (
        sim.FS_PER_F_MAX * sim.DEFAULT_BAND_HZ[1]
        if fs_min_hz is None
        else sim._positive(fs_min_hz, "fs_min_hz", "Hz")
    )
    fs, j, offsets, integer = profile_sample_rate(model, v, dx, fs_min)
    total = math.ceil(size.rows) * j
    nbytes, seconds = sim.run_estimate(total, 0, n_points, offsets.size, integer)
    budget.check(
        f"profile {str(path)!r} at v_m_s = {v:.6g}",
        nbytes + PROFILE_BYTES_PER_SAMPLE * size.rows,
        seconds,
        f"about {total:.3g} samples x {n_points} point(s) at fs = {fs:.6g} Hz, from "
        f"{size.describe()}",
        "fewer points, a higher speed, a lower fs_min_hz (--fs-min) or a shorter profile",
    )


def run_profile(
    model: Model,
    profile: Profile,
    v_m_s: float,
    points: Mapping[str, FloorPoint | tuple[float, float]],
    *,
    quantity: str = "vertical",
    fs_min_hz: float | None = None,
    start: str = "rest",
    progress: Callable[[int, int], None] | None = None,
) -> sim.TrackRun:
    """Simulate a run over a given profile (module docstring).

    Parameters
    ----------
    model : Model
        The vehicle model.
    profile : Profile
        Rail levels (m) at uniform spacing (:func:`railride.profile.read_profile`).
    v_m_s : float
        Train speed, m/s (> 0).
    points : mapping of str to FloorPoint or (x_m, y_m)
        Floor points (m); for ``quantity="roll"`` the roll of the cross-section at ``x_m``.
    quantity : {"vertical", "roll"}
        Vertical acceleration of the points (m/s^2) or roll acceleration (rad/s^2).
    fs_min_hz : float, optional
        Lowest sample rate, Hz (default 400 Hz, as :func:`railride.simulate.run_track`'s
        default band); raised to the next whole number of steps per profile sample.
    start : {"rest", "periodic"}
        From rest at the profile's start, transient discarded (a measured profile), or the
        periodic steady state of the profile read as one period.
    progress : callable(done, total), optional
        Called after every block of samples.

    Returns
    -------
    TrackRun
        ``spectrum`` is ``"profile <file name>"``, ``coherence`` ``"measured"``, ``method``
        ``"profile"``, ``seed`` 0, ``band_hz`` ``(v / length, v / (2 dx_p))``.

    Raises
    ------
    TypeError
        For a profile that is not a Profile.
    ValueError
        For an unknown quantity or start, or a profile shorter than the car plus its
        start-up transient and one 5 s block.
    railride.budget.ResourceError
        For a run whose estimate exceeds the memory or time limit, before it is allocated.
    """
    if not isinstance(profile, Profile):
        raise TypeError(
            f"profile = {type(profile).__name__}: expected a railride.profile.Profile "
            "(railride.profile.read_profile)"
        )
    v = sim._positive(v_m_s, "v_m_s", "m/s")
    if quantity not in sim._QUANTITIES:
        raise ValueError(f"quantity = {quantity!r}: expected one of {tuple(sim._QUANTITIES)}")
    if start not in ("rest", "periodic"):
        raise ValueError(f"start = {start!r}: expected 'rest' or 'periodic'")
    fs_min = (
        sim.FS_PER_F_MAX * sim.DEFAULT_BAND_HZ[1]
        if fs_min_hz is None
        else sim._positive(fs_min_hz, "fs_min_hz", "Hz")
    )
    names, xs, ys = sim._points(points)
    if quantity == "vertical":
        rows = np.array([model.body_vector(x, y) for x, y in zip(xs, ys)])
    else:
        rows = np.array([model.roll_vector(x) for x in xs])
    fs, j, offsets, integer = profile_sample_rate(model, v, profile.dx_m, fs_min)
    n_p = profile.x_m.size
    modal = sim.modal_form(model)
    where = f"profile {profile.source or '(in memory)'}"
    if start == "periodic":
        n_discard, total = 0, n_p * j
    else:
        n_discard = math.ceil(sim.transient_s(modal) * fs)
        total = math.floor((n_p - 1) * j - float(offsets.max()) + 1e-9) + 1
        need = n_discard + math.ceil(5.0 * fs)
        if total < need:
            span = float(offsets.max()) * profile.dx_m / j
            raise ValueError(
                f"{where}: {profile.length_m:.6g} m is too short for a run from rest at "
                f"{v:.6g} m/s: the car ({span:g} m), its start-up transient "
                f"({n_discard / fs:.3g} s) and one 5 s block need "
                f"{span + (need - 1) * profile.dx_m / j:.6g} m"
            )
    n_w = offsets.size
    nbytes, seconds = sim.run_estimate(total - n_discard, n_discard, len(names), n_w, integer)
    budget.check(
        f"{where} at v_m_s = {v:.6g}",
        nbytes + PROFILE_BYTES_PER_SAMPLE * n_p,
        seconds,
        f"{total} samples x {len(names)} point(s) at fs = {fs:.6g} Hz",
        "fewer points, a higher speed, a lower fs_min_hz (--fs-min) or a shorter profile",
    )

    g = modal.output_matrix(sim.acceleration_rows(model, rows))
    rails = (profile.z_right_m, profile.z_left_m)

    def block_inputs(k0: int, k1: int) -> np.ndarray:
        m = np.arange(k0, k1)[:, None] + offsets[None, :]  # contact positions in time steps
        if integer:
            m = m.astype(np.int64)
            i, frac = m // j, (m % j) / j  # whole profile samples: frac exactly 0
        else:
            p = m / j
            i = np.floor(p).astype(np.int64)
            frac = p - i
        if start == "periodic":
            i %= n_p
            i1 = (i + 1) % n_p
        else:
            i1 = np.minimum(i + 1, n_p - 1)
        u = np.empty((k1 - k0, 2 * n_w))
        for side, z in enumerate(rails):
            u[:, side::2] = z[i] * (1.0 - frac) + z[i1] * frac
        return u

    out = np.empty((total, len(names)))
    sim._run_modal(modal, g, fs, total, block_inputs, out, start, progress)
    label = Path(profile.source).name if profile.source else "(in memory)"
    return sim.TrackRun(
        values=out[n_discard:] if n_discard else out,
        names=names,
        x_m=xs,
        y_m=ys,
        quantity=quantity,
        fs_hz=fs,
        v_m_s=v,
        dx_m=profile.dx_m / j,
        offsets=offsets,
        integer_offsets=integer,
        body="rigid" if model.is_rigid else "flexible",
        spectrum=f"profile {label}",
        coherence="measured",
        method="profile",
        start=start,
        seed=0,
        band_hz=(v / profile.length_m, v / (2.0 * profile.dx_m)),
        discarded_s=n_discard / fs,
    )


def profile_of_run(run: sim.TrackRun) -> Profile:
    """The two rails a synthesised run drove over, as a profile (``keep_profiles=True``).

    The samples are the pre-emphasised ones (:func:`railride.simulate.foh_preemphasis`) whose
    linear interpolant was the run's input, at the run's spacing ``dx_m``, from ``x_m = 0``:
    :func:`run_profile` with ``start="periodic"`` over it reproduces the run when the
    wheelset offsets were whole numbers of samples.

    Parameters
    ----------
    run : TrackRun
        From :func:`railride.simulate.run_track` with ``keep_profiles=True``.

    Returns
    -------
    Profile

    Raises
    ------
    ValueError
        If the run kept no profiles.
    """
    if run.profiles is None:
        raise ValueError("run.profiles is None: run_track(..., keep_profiles=True) keeps them")
    right, left = run.profiles
    return Profile(np.arange(right.size) * run.dx_m, right, left, run.dx_m)

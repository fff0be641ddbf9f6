"""Tuning under-floor equipment as a vibration absorber: the design chart.

:func:`tuning_chart` evaluates an objective on a grid of mount frequency x mount damping
ratio and marks the best cell; :func:`ride_tuning_chart` makes the objective the ride index
at chosen floor points (the worst of them, at the worst of the chosen speeds) with one body of
the vehicle's equipment re-mounted in each cell. :func:`harmonic_peak` is the classical
objective of Den Hartog's problem (one undamped mode plus one absorber under a harmonic
force), against which the chart is tested (:func:`railride.equipment.den_hartog`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ._checks import check_array_1d

if TYPE_CHECKING:
    from .parameters import Vehicle
    from .track import TrackSpectrum

__all__ = ["MAX_RIDE_CELLS", "harmonic_peak", "ride_tuning_chart", "tuning_chart"]

#: Cells of a ride tuning chart at most: each builds a model, a grid and a sweep (about
#: 0.06 s on one core for the example car, two speeds, one point; more with more speeds).
MAX_RIDE_CELLS = 2000


def tuning_chart(
    f_mount_hz: ArrayLike,
    zeta_mount: ArrayLike,
    objective: Callable[[float, float], float],
) -> pd.DataFrame:
    """An objective on the grid mount frequency x damping ratio, its minimum marked.

    Parameters
    ----------
    f_mount_hz : array_like
        Mount frequencies sqrt(k/m) / 2 pi, Hz (> 0).
    zeta_mount : array_like
        Mount damping ratios, dimensionless (>= 0).
    objective : callable (f_mount_hz, zeta_mount) -> float
        The quantity to minimise (e.g. a ride index in m/s^2).

    Returns
    -------
    DataFrame
        Columns ``f_mount_hz, zeta_mount, value, optimum`` (True in the cell of the smallest
        value), one row per cell, frequency-major.
    """
    f = check_array_1d("f_mount_hz", f_mount_hz, 0.0, 1e4, "Hz", open_lo=True)
    z = check_array_1d("zeta_mount", zeta_mount, 0.0, 10.0, "")
    rows = [(fi, zi, float(objective(float(fi), float(zi)))) for fi in f for zi in z]
    table = pd.DataFrame(rows, columns=["f_mount_hz", "zeta_mount", "value"])
    table["optimum"] = False
    table.loc[int(np.argmin(table["value"].to_numpy())), "optimum"] = True
    return table


def harmonic_peak(
    modal_mass_kg: float,
    f_mode_hz: float,
    absorber_mass_kg: float,
    f_mount_hz: float,
    zeta_mount: float,
    f_hz: ArrayLike,
) -> float:
    """Largest dynamic amplification of an undamped mode carrying an absorber, harmonic force.

    The primary (modal mass M, stiffness ``K = M (2 pi f_mode)^2``) carries a mass m on a
    spring and damper of ``f_mount`` and ``zeta_mount``; the force acts on the primary. The
    value is ``max_f |X(f)| K / F`` over ``f_hz`` (1 for a static load).

    Parameters
    ----------
    modal_mass_kg, f_mode_hz : float
        The mode's modal mass (kg) and frequency (Hz).
    absorber_mass_kg, f_mount_hz, zeta_mount : float
        The absorber's mass (kg), mount frequency (Hz) and damping ratio (-).
    f_hz : array_like
        Frequencies where the response is evaluated, Hz.

    Returns
    -------
    float
        The peak amplification, dimensionless.
    """
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)
    big_k = modal_mass_kg * (2 * np.pi * f_mode_hz) ** 2
    wa = 2 * np.pi * f_mount_hz
    k = absorber_mass_kg * wa**2
    c = 2 * zeta_mount * absorber_mass_kg * wa
    za = k + 1j * w * c  # mount impedance
    absorber = -(w**2) * absorber_mass_kg * za / (za - w**2 * absorber_mass_kg)
    x = 1.0 / (big_k - w**2 * modal_mass_kg + absorber)
    return float(np.max(np.abs(x)) * big_k)


def ride_tuning_chart(
    vehicle: Vehicle,
    name: str,
    points: dict,
    spectrum: TrackSpectrum,
    speeds_m_s: ArrayLike,
    f_mount_hz: ArrayLike,
    zeta_mount: ArrayLike,
    coherence: str = "partial",
    definition: str | None = None,
) -> pd.DataFrame:
    """Design chart: worst ride index at ``points`` per mount frequency and damping ratio.

    Parameters
    ----------
    vehicle : Vehicle
        With the equipment body ``name`` among ``vehicle.equipment`` (its mass and position
        are kept; its mounts are replaced in each cell).
    name : str
        The equipment body to tune.
    points : dict of str to FloorPoint
        Floor points (m) where the ride index is evaluated.
    spectrum : TrackSpectrum
        Track irregularity, m^2/(cycle/m).
    speeds_m_s : array_like
        Speeds, m/s; the value of a cell is the worst over speeds and points.
    f_mount_hz, zeta_mount : array_like
        The grid: mount frequencies (Hz) and damping ratios (-).
    coherence : str
        Rail coherence model.
    definition : str, optional
        Ride-index definition (:data:`railride.ride.DEFINITIONS`; default the paper's).

    Returns
    -------
    DataFrame
        :func:`tuning_chart`'s columns (``value`` the worst index, in the definition's unit)
        plus ``equipment``, ``mass_kg``, ``k_n_m``, ``c_ns_m``.

    Raises
    ------
    ValueError
        If the vehicle has no equipment of that name, or the grid has more than
        :data:`MAX_RIDE_CELLS` cells (refused before any work, with the time it would take).
    """
    from .model import build_model
    from .ride import PAPER_DEFINITION, ride_grid, ride_sweep

    bodies = {e.name: e for e in vehicle.equipment}
    if name not in bodies:
        raise ValueError(
            f"equipment = {name!r}: expected one of the vehicle's bodies {sorted(bodies)}"
        )
    speeds = check_array_1d("speeds_m_s", speeds_m_s, 0.0, 1e3, "m/s", open_lo=True)
    nf, nz = np.size(f_mount_hz), np.size(zeta_mount)
    if nf * nz > MAX_RIDE_CELLS:
        raise ValueError(
            f"f_mount_hz x zeta_mount = {nf} x {nz} = {nf * nz} cells: expected at most "
            f"{MAX_RIDE_CELLS} (each builds a model, a grid and a sweep: at ~0.06 s a cell, "
            f"{nf * nz * 0.06 / 60:.0f} min or more); chart a coarse grid, then refine "
            "around its optimum"
        )
    definition = PAPER_DEFINITION if definition is None else definition

    def others(e):
        return tuple(e if b.name == name else b for b in vehicle.equipment)

    def worst(f: float, z: float) -> float:
        veh = replace(vehicle, equipment=others(bodies[name].tuned(f, z)))
        model = build_model(veh)
        grid = ride_grid(model, v_min_m_s=float(speeds.min()))
        table = ride_sweep(model, grid, points, spectrum, speeds, coherence, definition)
        return float(table["index"].max())

    chart = tuning_chart(f_mount_hz, zeta_mount, worst)
    body = bodies[name]
    chart.insert(0, "equipment", name)
    chart["mass_kg"] = body.mass_kg
    k, c = zip(*(_mount(body.mass_kg, f, z) for f, z in _cells(chart)))
    chart["k_n_m"], chart["c_ns_m"] = k, c
    return chart


def _cells(chart: pd.DataFrame) -> Iterable[tuple[float, float]]:
    return zip(chart["f_mount_hz"], chart["zeta_mount"])


def _mount(mass: float, f: float, z: float) -> tuple[float, float]:
    from .equipment import mount_for

    return mount_for(mass, f, z)

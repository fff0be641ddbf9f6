"""The claims context: what a claim of the paper may ask of the model.

A claims context (:class:`ClaimContext`) gives the claims' measures
(:mod:`railride.replication.measures`) the vehicle, floor points, spectrum and speeds of one
reading, the ride index against speed of a car-body variant (:data:`BODIES`) for a rail
coherence model, and PSDs at 300 km/h or any speed. :class:`Context` is the direct
implementation (one ``ride_sweep`` and ``output_psd`` per request);
:class:`railride.replication.scan.ReadingContext` implements the same protocol from shared
frequency responses for every declared reading of the paper
(:mod:`railride.replication.readings`).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from .. import track
from ..datafiles import data_path
from ..frf import modes
from ..grid import FrequencyGrid
from ..model import BODY_PARTS, Model, build_model
from ..parameters import (
    FloorPoint,
    Vehicle,
    load_points,
    load_vehicle,
    moved_points,
    with_overrides,
)
from ..response import output_psd, wheel_transfer
from ..ride import PAPER_DEFINITION, ride_grid, ride_sweep, speed_grid
from ..units import KMH_PER_M_S

__all__ = [
    "BODIES",
    "COHERENCES",
    "POINTS_CSV",
    "VEHICLE_CSV",
    "V_PSD",
    "V_WORST",
    "ClaimContext",
    "Context",
]


#: The vehicle and floor points the claims are evaluated on by default (the series-100 car).
VEHICLE_CSV = data_path("vehicles/shinkansen100.csv")


POINTS_CSV = data_path("vehicles/shinkansen100_points.csv")


COHERENCES = ("correlated", "uncorrelated", "partial")


V_WORST = 83.0  # m/s: the paper's 298.8 km/h


V_PSD = 300 / KMH_PER_M_S  # m/s: "a train speed of 300 km/h" (Sec. 4.1)


KMH = KMH_PER_M_S


#: Car-body variants the claims compare: (bending modes, torsion modes, parts of the floor
#: motion); ``None`` = all the vehicle lists. "without_second_bending" keeps the first bending
#: and the torsion (the vehicle's two bending modes minus the second).
BODIES: dict[str, tuple[int | None, int | None, tuple[str, ...]]] = {
    "flexible": (None, None, BODY_PARTS),
    "rigid": (0, 0, BODY_PARTS),
    "rigid_no_roll": (0, 0, ("bounce", "pitch")),
    "bending_only": (None, 0, BODY_PARTS),
    "first_bending_only": (1, 0, BODY_PARTS),
    "without_second_bending": (1, None, BODY_PARTS),
}


def modal_rows(model) -> dict[str, np.ndarray]:
    """Output rows of the modal coordinates the claims look at (those the model has)."""
    return {n: model.dof_vector(n) for n in ("zc", "q_b1", "q_b2", "q_t1") if n in model.dof_names}


class ClaimContext(abc.ABC):
    """What a claim's measure (:data:`METHODS`) may ask of its context: the protocol.

    Two implementations: :class:`Context` computes everything directly from the inputs (the
    reference path, one set of inputs), :class:`railride.replication.scan.ReadingContext` serves one
    declared reading from a shared bank of models and component integrals. Besides the methods
    below, a context has the attributes ``vehicle`` (Vehicle), ``points`` (dict of str to
    FloorPoint), ``spectrum_object`` (TrackSpectrum) and ``speeds_m_s`` (ndarray, m/s: the
    speeds of :meth:`sweep`).
    """

    @abc.abstractmethod
    def sweep(self, body: str, coherence: str = "partial") -> dict[str, np.ndarray]:
        """Ride index at every point over :attr:`speeds_m_s` for one body and coherence model.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.

        Returns
        -------
        dict of str to ndarray
            Point name -> ride index at each speed (the definition's unit).
        """

    @abc.abstractmethod
    def psd(
        self,
        body: str,
        coherence: str = "partial",
        v_m_s: float = V_PSD,
        quantity: str = "vertical",
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Acceleration PSDs at one speed, on one frequency grid shared by every body.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.
        v_m_s : float
            Speed, m/s.
        quantity : {"vertical", "roll", "modal"}
            Vertical acceleration at the points, roll acceleration of the cross-section at each
            point's x, or the modal coordinates (``zc``, ``q_b1``, ...).

        Returns
        -------
        (ndarray, dict of str to ndarray)
            The frequencies (Hz) and, by name, the PSDs ((m/s^2)^2/Hz, (rad/s^2)^2/Hz, or the
            modal coordinate's unit squared per Hz).
        """

    @abc.abstractmethod
    def psd_weights(self) -> np.ndarray:
        """Quadrature weights of the frequencies :meth:`psd` returns.

        Returns
        -------
        ndarray
            Weights, Hz.
        """

    @abc.abstractmethod
    def psd_at(
        self, body: str, coherence: str, v_m_s: float, f_hz: ArrayLike, point: str
    ) -> np.ndarray:
        """Vertical acceleration PSD at one point at given frequencies.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.
        v_m_s : float
            Speed, m/s.
        f_hz : array_like
            Frequencies, Hz.
        point : str
            Floor point name.

        Returns
        -------
        ndarray
            PSD, (m/s^2)^2/Hz, at ``f_hz``.
        """

    @abc.abstractmethod
    def mode_hz(self, name: str) -> float:
        """Damped natural frequency of a named mode of the flexible car body.

        Parameters
        ----------
        name : str
            The mode's name without ``"car-body "`` (e.g. ``"1st bending"``).

        Returns
        -------
        float
            Frequency, Hz.
        """


@dataclass
class Context(ClaimContext):
    """Everything the claims need, computed directly and lazily once (the reference path).

    Parameters
    ----------
    vehicle_csv, points_csv : path
        Input files (ignored where ``vehicle_obj`` / ``points_obj`` are given).
    modes_csv : path, optional
        The flexible-mode table (default ``<vehicle stem>_modes.csv`` beside the vehicle file,
        which must then exist: :func:`railride.parameters.load_vehicle`).
    spectrum : str or TrackSpectrum
        Track spectrum, a name for :func:`railride.track.by_name` or an object.
    definition : str
        Ride-index definition (:data:`railride.ride.DEFINITIONS`).
    speeds_m_s : ndarray
        Speed grid of the ride-index claims, m/s (must contain 83.0); default the workflow's
        (config/config.yaml ``ride.speeds``: 25-110 m/s in 0.25 m/s steps, 341 speeds).
    f_range_hz : (float, float)
        Band of the frequency grids, Hz.
    overrides : dict
        Vehicle parameter changes (:func:`railride.parameters.with_overrides`), e.g.
        ``{"bending1.f_hz": 9.22}``: the claims under a variant, for sensitivity studies.
    point_overrides : dict
        Floor-point moves (:func:`railride.parameters.moved_points`), e.g. ``{"E.x_m": 24.0}``.
    vehicle_obj : Vehicle, optional
        The vehicle itself (then ``vehicle_csv`` is not read; overrides still apply).
    points_obj : dict of str to FloorPoint, optional
        The floor points themselves.
    """

    vehicle_csv: Path = VEHICLE_CSV
    points_csv: Path = POINTS_CSV
    modes_csv: Path | None = None
    spectrum: object = "fra6"
    definition: str = PAPER_DEFINITION
    speeds_m_s: np.ndarray = field(default_factory=lambda: speed_grid(25.0, 110.0, 0.25, [V_WORST]))
    f_range_hz: tuple[float, float] = (0.1, 100.0)
    overrides: dict = field(default_factory=dict)
    point_overrides: dict = field(default_factory=dict)
    vehicle_obj: Vehicle | None = None
    points_obj: dict | None = None

    def __post_init__(self):
        self.speeds_m_s = np.unique(np.asarray(self.speeds_m_s, dtype=float))
        self._cache: dict = {}

    @cached_property
    def vehicle(self) -> Vehicle:
        """The vehicle (read from ``vehicle_csv`` or ``vehicle_obj``, overrides applied)."""
        base = (
            self.vehicle_obj
            if self.vehicle_obj is not None
            else load_vehicle(self.vehicle_csv, self.modes_csv)
        )
        return with_overrides(base, self.overrides) if self.overrides else base

    @cached_property
    def points(self) -> dict[str, FloorPoint]:
        """The floor points by name (read from ``points_csv`` or ``points_obj``, moves applied)."""
        base = (
            dict(self.points_obj)
            if self.points_obj is not None
            else load_points(self.points_csv, self.vehicle)
        )
        return moved_points(base, self.point_overrides, self.vehicle)

    @cached_property
    def spectrum_object(self) -> track.TrackSpectrum:
        """The track spectrum (:func:`railride.track.by_name` of ``spectrum``, or the object)."""
        if isinstance(self.spectrum, track.TrackSpectrum):
            return self.spectrum
        return track.by_name(str(self.spectrum))

    def model(self, body: str) -> Model:
        """The model of one car-body variant (built once).

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).

        Returns
        -------
        Model
        """
        key = ("model", body)
        if key not in self._cache:
            nb, nt, _ = _body(body)
            self._cache[key] = build_model(self.vehicle, nb, nt)
        return self._cache[key]

    def grid(self, body: str) -> FrequencyGrid:
        """The ride grid of one car-body variant's model, resolving the slowest speed (built once).

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).

        Returns
        -------
        FrequencyGrid
        """
        key = ("grid", body)
        if key not in self._cache:
            self._cache[key] = ride_grid(
                self.model(body), *self.f_range_hz, v_min_m_s=float(self.speeds_m_s.min())
            )
        return self._cache[key]

    def sweep(self, body: str, coherence: str = "partial") -> dict[str, np.ndarray]:
        _coherence(coherence)
        key = ("sweep", body, coherence)
        if key not in self._cache:
            parts = _body(body)[2]
            frame = ride_sweep(
                self.model(body),
                self.grid(body),
                self.points,
                self.spectrum_object,
                self.speeds_m_s,
                track.COHERENCE_MODELS,
                self.definition,
                parts=parts,
            )
            for coh, part in frame.groupby("coherence"):
                wide = part.pivot(index="v_m_s", columns="point", values="index")
                wide = wide.reindex(self.speeds_m_s)
                self._cache["sweep", body, coh] = {p: wide[p].to_numpy() for p in self.points}
        return self._cache[key]

    def _rows(self, model, body: str, quantity: str) -> dict[str, np.ndarray]:
        if quantity == "vertical":
            parts = _body(body)[2]
            return {k: model.body_vector(p.x_m, p.y_m, parts) for k, p in self.points.items()}
        if quantity == "roll":
            return {k: model.roll_vector(p.x_m) for k, p in self.points.items()}
        if quantity == "modal":
            return modal_rows(model)
        raise ValueError(f"quantity = {quantity!r}: expected 'vertical', 'roll' or 'modal'")

    def psd(
        self,
        body: str,
        coherence: str = "partial",
        v_m_s: float = V_PSD,
        quantity: str = "vertical",
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        _coherence(coherence)
        key = ("psd", body, coherence, float(v_m_s), quantity)
        if key not in self._cache:
            model = self.model(body)
            f = self.grid("flexible").f_hz
            rows = self._rows(model, body, quantity)
            wt = wheel_transfer(model, f, rows)
            out = output_psd(wt, self.spectrum_object, float(v_m_s), coherence)
            self._cache[key] = (f, {k: out[:, i] for i, k in enumerate(rows)})
        return self._cache[key]

    def psd_weights(self) -> np.ndarray:
        return self.grid("flexible").weights

    def psd_at(
        self, body: str, coherence: str, v_m_s: float, f_hz: ArrayLike, point: str
    ) -> np.ndarray:
        model = self.model(body)
        p = self.points[point]
        wt = wheel_transfer(
            model, np.asarray(f_hz, float), {point: model.body_vector(p.x_m, p.y_m)}
        )
        return output_psd(wt, self.spectrum_object, float(v_m_s), coherence)[:, 0]

    def mode_hz(self, name: str) -> float:
        key = ("modes",)
        if key not in self._cache:
            self._cache[key] = modes(self.model("flexible"))
        return mode_frequency(self._cache[key], name)


def mode_frequency(table: pd.DataFrame, name: str) -> float:
    """Damped frequency (Hz) of the mode named ``"car-body <name>"`` in a :func:`frf.modes` table."""
    hit = table[table["name"] == f"car-body {name}"]
    if len(hit) != 1:
        raise ValueError(f"mode {name!r}: expected one 'car-body {name}' in {list(table['name'])}")
    return float(hit["f_damped_hz"].iloc[0])


def _body(body: str):
    try:
        return BODIES[body]
    except KeyError:
        raise ValueError(f"body = {body!r}: expected one of {sorted(BODIES)}") from None


def _coherence(coherence: str) -> None:
    if coherence not in track.COHERENCE_MODELS:
        raise ValueError(f"coherence = {coherence!r}: expected one of {track.COHERENCE_MODELS}")

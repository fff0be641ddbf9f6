"""The explorer's computations, without any web stack: one design in, curves and tables out.

A design is the vehicle file's values with some overrides (:func:`railride.parameters.with_overrides`
keys, SI units). For a design, a floor point, a track spectrum and a coherence model the
explorer shows the ride index against speed (rigid and flexible car body), the PSD at one
speed, the modes and the comfort labels at that speed.

The fast path
-------------
The speed-dependent factor of a sweep (:class:`railride.response.SpeedKernel`) depends on the
frequency grid, the spectrum, the speeds and the wheelset distances only. The explorer keeps a
few ``(grid, kernel)`` slots; a design whose lightly damped poles are still resolved by a slot's
grid (:func:`resolution_ratio` at most :data:`RESOLUTION_LIMIT`) costs one frequency response
and one matrix product for both car-body variants together. A design whose poles moved out of
the refined zones gets a new grid (:func:`railride.ride.ride_grid`) and kernel; the kernel
takes the stored columns of the nodes the new grid shares with the cached ones (~78 %) and
computes only the others (:mod:`railride.explore.kernels`), ~20 ms more than the fast path.

Everything is validated before anything is kept: a design that fails
(:class:`railride.parameters.ParameterError` or ``ValueError``, with the library's message)
leaves the explorer's state as it was.
"""

from __future__ import annotations

import io
import os
import time
from collections.abc import Iterable, Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from .. import comfort
from .. import track as trk
from ..frf import PoleResidue, modes
from ..grid import FrequencyGrid
from ..kernel import contraction_rhs
from ..model import Model, build_model
from ..parameters import (
    PARAMETER_SPEC,
    FloorPoint,
    ParameterError,
    Vehicle,
    moved_points,
    parameter_table,
    with_overrides,
)
from ..response import (
    WheelTransfer,
    output_psd,
    wheel_transfer,
    wheelset_distances,
)
from ..ride import DEFINITIONS, PAPER_DEFINITION, ride_grid, ride_index_weight
from ..units import KMH_PER_M_S
from .grids import RESOLUTION_LIMIT, resolution_ratio
from .kernels import GridKernel, MeanSquares, done, mean_squares

__all__ = [
    "BODIES",
    "RESOLUTION_LIMIT",
    "SPEEDS_M_S",
    "STATE_KEYS",
    "DesignResult",
    "Explorer",
    "checked_speed_range",
    "curves_table",
    "design_controls",
    "design_value",
    "mode_line_labels",
    "modes_table",
    "parameter_value",
    "parse_assignment",
    "psd_table",
    "resolution_ratio",
    "short_message",
    "state_from_query",
    "to_csv_text",
    "vehicle_table",
]

#: The workflow's speeds (config ``sweep.speeds``): 25-110 m/s in 0.25 m/s steps, 341 speeds
#: (90-396 km/h).
SPEEDS_M_S = 25.0 + 0.25 * np.arange(341)

#: Car-body variants shown (``body`` column, docs/conventions.md).
BODIES = ("flexible", "rigid")


def parse_assignment(text: str) -> tuple[str, str]:
    """``"NAME=VALUE"`` (the CLI's ``--set`` syntax) as ``(name, value)``.

    Parameters
    ----------
    text : str
        The assignment.

    Returns
    -------
    (str, str)
        Name and value text, stripped.

    Raises
    ------
    ValueError
        Without ``=`` or a name.
    """
    name, sep, value = str(text).partition("=")
    if not sep or not name.strip():
        raise ValueError(
            f"--set {text!r}: expected NAME=VALUE, e.g. ks=1.5e6 or bending1.f_hz=9.22"
        )
    return name.strip(), value.strip()


@dataclass(frozen=True, eq=False)
class _Slot:
    """A grid and the speed kernel on it, for one spectrum and one wheelset geometry."""

    grid: FrequencyGrid
    kernel: GridKernel
    spectrum: str
    distances: tuple[float, ...]
    weight: np.ndarray = field(repr=False)
    wk: np.ndarray = field(repr=False)
    built_s: float = 0.0
    _index_weights: dict = field(default_factory=dict, repr=False)

    def index_weight(self, definition: str) -> np.ndarray:
        """``|W|^2`` and band of a ride-index definition on the grid (kept per definition;
        the grid has every definition's band limits as panel edges, :func:`ride_grid`)."""
        if definition not in self._index_weights:
            self._index_weights[definition] = ride_index_weight(definition, self.grid.f_hz)
        return self._index_weights[definition]


@dataclass(frozen=True, eq=False)
class _BodyState:
    model: Model
    grid: FrequencyGrid
    wt: WheelTransfer
    weight: np.ndarray  # |Wb|^2 and band of the paper's index on the grid (the comfort table)
    wk: np.ndarray  # |Wk|^2 on the grid (ISO 2631-1 vertical)
    ms: Mapping  # coherence -> (Nv,) mean squares of the chosen definition (MeanSquares)
    index_weight: np.ndarray  # |W|^2 and band of the chosen definition on the grid


@dataclass(frozen=True, eq=False)
class DesignResult:
    """One evaluated design at one floor point on one spectrum (all coherence models).

    Attributes
    ----------
    vehicle : Vehicle
    overrides : dict of str to float
        The design's changes to the file (SI units).
    point : FloorPoint
    spectrum : str
    speeds_m_s : ndarray (Nv,)
    bodies : dict of str to _BodyState
        ``"flexible"``, ``"rigid"``: model, grid, wheelset transfer, ride-index weight and the
        mean squares per coherence model.
    modes : DataFrame
        :func:`railride.frf.modes` of the flexible model.
    rebuilt : int
        Grids (and kernels) built for this design (0 on the fast path).
    definition : str
        The ride index's definition (:data:`railride.ride.DEFINITIONS`).
    """

    vehicle: Vehicle
    overrides: dict
    point: FloorPoint
    spectrum: str
    speeds_m_s: np.ndarray
    bodies: dict
    modes: pd.DataFrame
    rebuilt: int
    definition: str = PAPER_DEFINITION

    def index(self, body: str, coherence: str) -> np.ndarray:
        """Ride index (of :attr:`definition`) against speed.

        Parameters
        ----------
        body : {"flexible", "rigid"}
            Car-body variant.
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.

        Returns
        -------
        ndarray (Nv,)
            The index, in the definition's unit (m/s^2 for the paper's).
        """
        return DEFINITIONS[self.definition].from_mean_square(self.bodies[body].ms[coherence])

    def psd(self, body: str, v_m_s: float, coherence: str) -> tuple[np.ndarray, np.ndarray]:
        """Vertical acceleration PSD at one speed.

        Parameters
        ----------
        body : {"flexible", "rigid"}
            Car-body variant.
        v_m_s : float
            Speed, m/s.
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.

        Returns
        -------
        (ndarray, ndarray)
            ``f_hz`` (Hz) and ``psd_m2_s4_per_hz`` ((m/s^2)^2/Hz).
        """
        b = self.bodies[body]
        return b.grid.f_hz, output_psd(b.wt, _SPECTRA[self.spectrum], v_m_s, coherence)[:, 0]

    def comfort(
        self, body: str, v_m_s: float, coherence: str, psd: np.ndarray | None = None
    ) -> dict:
        """Comfort at ``v_m_s``: EN 12299 and ISO 2631-1 readings of the floor PSD.

        Integrals use the grid's quadrature.

        Parameters
        ----------
        body : {"flexible", "rigid"}
            Car-body variant.
        v_m_s : float
            Speed, m/s.
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.
        psd : ndarray, optional
            The PSD of :meth:`psd` for these arguments ((m/s^2)^2/Hz), if already computed.

        Returns
        -------
        dict
            ``a_wb`` (Wb-weighted r.m.s., m/s^2: the ride index), ``n_mvz`` (EN 12299 vertical
            mean comfort ``6 a_wb``, the ``"nmvz"`` definition's shortcut a_p95 = a_rms) with its
            EN 12299 label ``en12299``, and ``a_wk`` (Wk-weighted r.m.s., m/s^2, ISO 2631-1's
            vertical weighting) with the ISO 2631-1 Annex C label ``iso2631``.
        """
        b = self.bodies[body]
        if psd is None:
            psd = self.psd(body, v_m_s, coherence)[1]
        a_wb = float(np.sqrt(b.grid.integrate(b.weight * psd)))
        a_wk = float(np.sqrt(b.grid.integrate(b.wk * psd)))
        n_mvz = 6.0 * a_wb
        return {
            "a_wb": a_wb,
            "n_mvz": n_mvz,
            "en12299": comfort.n_mv_label(n_mvz),
            "a_wk": a_wk,
            "iso2631": comfort.iso2631_comfort_label(a_wk),
        }


_SPECTRA: dict[str, trk.TrackSpectrum] = {}


def _spectrum(name: str) -> trk.TrackSpectrum:
    """One object per spectrum name (a kernel is tied to its spectrum object)."""
    if name not in _SPECTRA:
        _SPECTRA[name] = trk.by_name(name)
    return _SPECTRA[name]


class Explorer:
    """Evaluates designs around a vehicle file on cached grids and speed kernels.

    Parameters
    ----------
    vehicle : Vehicle
        The file's design (every override is relative to it).
    points : dict of str to FloorPoint
        Named floor points.
    speeds_m_s : array_like
        Speeds of the ride-index curves, m/s (default :data:`SPEEDS_M_S`).
    cache_mib : float
        Memory for one stored speed kernel, MiB (106 MiB for the series-100 car's order-8 grid
        and 341 speeds; beyond it kernels are recomputed per contraction, ~10x slower).
    max_slots : int
        Grids and kernels kept (least recently used dropped). A kept grid may hold on to the
        stored kernel it borrows columns from (:mod:`railride.explore.kernels`, at least half of
        that kernel's columns): memory stays within about one more stored kernel.
    workers : int
        0 or 1 worker thread: it computes a new grid's own kernel columns while the caller
        contracts the stored kernels, or contracts them while the caller goes on (two cores;
        the same arithmetic).
    """

    def __init__(
        self,
        vehicle: Vehicle,
        points: dict[str, FloorPoint],
        speeds_m_s: ArrayLike = SPEEDS_M_S,
        *,
        cache_mib: float = 512.0,
        max_slots: int = 2,
        workers: int = 1,
    ) -> None:
        if not isinstance(vehicle, Vehicle):
            raise TypeError(f"vehicle = {vehicle!r}: expected a railride.parameters.Vehicle")
        self.vehicle = vehicle
        self.points = dict(points)
        self.speeds_m_s = np.asarray(speeds_m_s, dtype=float)
        self.cache_mib = float(cache_mib)
        self.max_slots = int(max_slots)
        if workers not in (0, 1):
            raise ValueError(f"workers = {workers!r}: expected 0 or 1 (threads)")
        self._pool = ThreadPoolExecutor(1, "railride-explore") if workers else None
        self._slots: list[_Slot] = []

    # ------------------------------------------------------------------ validation
    def design(self, overrides: dict) -> Vehicle:
        """The file's vehicle with ``overrides`` (``with_overrides``: the CLI's ``--set`` check).

        Parameters
        ----------
        overrides : dict of str to float
            ``--set`` changes, SI units (Hz for mode frequencies).

        Returns
        -------
        Vehicle
        """
        return with_overrides(self.vehicle, overrides) if overrides else self.vehicle

    def custom_point(self, x_m: float, y_m: float, vehicle: Vehicle | None = None) -> FloorPoint:
        """A floor point at (x_m, y_m), checked like the points file (:func:`moved_points`).

        Parameters
        ----------
        x_m, y_m : float
            Position, m (on the vehicle's floor).
        vehicle : Vehicle, optional
            The vehicle whose floor is checked (default: the file's).

        Returns
        -------
        FloorPoint
            Named ``(x,y)``.
        """
        vehicle = self.vehicle if vehicle is None else vehicle
        name = "custom"
        moved = moved_points(
            {name: FloorPoint(name, 0.0, 0.0)},
            {f"{name}.x_m": x_m, f"{name}.y_m": y_m},
            vehicle,
        )[name]
        return FloorPoint(f"({moved.x_m:g},{moved.y_m:g})", moved.x_m, moved.y_m)

    # ------------------------------------------------------------------ slots
    def _find_slot(self, poles: list, spectrum: str, dist: tuple) -> _Slot | None:
        """The most recently used slot whose grid resolves every pole set, or ``None``."""
        for i in range(len(self._slots) - 1, -1, -1):
            slot = self._slots[i]
            if (
                slot.spectrum == spectrum
                and slot.distances == dist
                and all(resolution_ratio(slot.grid, p) <= RESOLUTION_LIMIT for p in poles)
            ):
                self._slots.append(self._slots.pop(i))  # most recently used last
                return slot
        return None

    def _build_slot(self, model: Model, spectrum: str, dist: tuple) -> _Slot:
        """A new grid and its kernel, kept (its own columns may still be computing)."""
        t0 = time.perf_counter()
        grid = ride_grid(model, v_min_m_s=float(self.speeds_m_s.min()))
        # the stored columns of the nodes this grid shares with the slots' grids (most recently
        # used first): only its new nodes' columns are computed (explore.kernels)
        donors = [k for s in reversed(self._slots) for k in s.kernel.kernels]
        kernel = GridKernel.build(
            grid,
            _spectrum(spectrum),
            self.speeds_m_s,
            model.vehicle.wheelset_x,
            tuple(donors),
            cache_mib=self.cache_mib,
            pool=self._pool,
        )
        slot = _Slot(
            grid,
            kernel,
            spectrum,
            dist,
            ride_index_weight(PAPER_DEFINITION, grid.f_hz),
            np.abs(comfort.weighting("Wk", grid.f_hz)) ** 2,
            time.perf_counter() - t0,
        )
        self._slots.append(slot)
        del self._slots[: max(0, len(self._slots) - self.max_slots)]
        return slot

    def _slots_for(self, models: dict, spectrum: str, dist: tuple) -> tuple[dict, int]:
        """A slot per body, shared when one grid resolves both; and how many were built."""
        poles = {b: PoleResidue.from_model(m).poles for b, m in models.items()}
        shared = self._find_slot(list(poles.values()), spectrum, dist)
        if shared is not None:
            return dict.fromkeys(models, shared), 0
        out, built = {}, 0
        for body, model in models.items():  # flexible first: its grid usually serves both
            slot = self._find_slot([poles[body]], spectrum, dist)
            if slot is None:
                slot = self._build_slot(model, spectrum, dist)
                built += 1
            out[body] = slot
        return out, built

    @property
    def slots(self) -> tuple:
        """The cached ``(grid, kernel)`` slots, least recently used first (read-only view)."""
        return tuple(self._slots)

    # ------------------------------------------------------------------ evaluation
    def evaluate(
        self,
        overrides: dict,
        point: FloorPoint,
        spectrum: str = "fra6",
        definition: str = PAPER_DEFINITION,
    ) -> DesignResult:
        """Ride index, PSD inputs and modes of one design at one point on one spectrum.

        Parameters
        ----------
        overrides : dict of str to float or str
            Changes to the file's values (``with_overrides`` keys; SI units, Hz for modes).
        point : FloorPoint
            Floor point (x, y in m).
        spectrum : str
            Track spectrum name (:data:`railride.track.SPECTRUM_NAMES`) or CSV path.
        definition : str
            Ride-index definition (:data:`railride.ride.DEFINITIONS`; the same grid and kernel
            serve every one: only the contraction's weight changes).

        Raises
        ------
        ParameterError, ValueError
            With the library's message; nothing is kept.

        Returns
        -------
        DesignResult
        """
        vehicle = self.design(overrides)
        if not isinstance(point, FloorPoint):
            raise TypeError(f"point = {point!r}: expected a railride.parameters.FloorPoint")
        _spectrum(spectrum)  # an unknown name raises before any work
        if definition not in DEFINITIONS:
            raise ValueError(
                f"ride index definition = {definition!r}: expected one of {sorted(DEFINITIONS)}"
            )
        models = {"flexible": build_model(vehicle), "rigid": build_model(vehicle, 0, 0)}
        kept = list(self._slots)
        try:
            return self._evaluate(vehicle, models, point, spectrum, definition, overrides)
        except BaseException:
            self._slots[:] = kept  # nothing kept of a design that fails
            modes(models["flexible"])  # its error first (non-physical eigenvalues or damping)
            raise

    def _evaluate(self, vehicle, models, point, spectrum, definition, overrides):
        row = {body: model.body_vector(point.x_m, point.y_m) for body, model in models.items()}
        dist = tuple(wheelset_distances(vehicle.wheelset_x).tolist())
        slots, rebuilt = self._slots_for(models, spectrum, dist)
        jobs, shares = [], []
        for slot in dict.fromkeys(slots.values()):  # one right-hand side per distinct slot
            names = [b for b in BODIES if slots[b] is slot]
            wts = [wheel_transfer(models[b], slot.grid.f_hz, {b: row[b]}) for b in names]
            both = WheelTransfer(
                slot.grid.f_hz,
                tuple(names),
                np.concatenate([w.common for w in wts], axis=1),
                np.concatenate([w.diff for w in wts], axis=1),
                wts[0].wheel_x_m,
                wts[0].quantity,
            )
            weight = slot.index_weight(definition)
            rhs = contraction_rhs(both, slot.grid, slot.kernel.distances_m, weight[None, :])
            jobs.append((slot.kernel, rhs))
            shares.append((slot, names, wts))
        # one pass over each stored kernel for every slot it serves (explore.kernels). On the
        # fast path the worker contracts (one matrix product, without the GIL) while this
        # thread goes on with the mode table and the app with its PSD, comfort table and floor
        # map (they need no mean square); after a new grid this thread contracts the stored
        # kernels while the worker computes the new columns, then contracts those
        names = [n for _, n, _ in shares]
        if self._pool is None:
            mix = done(mean_squares, jobs, names)
            mix.result()  # an error raises here
        elif not rebuilt:
            mix = self._pool.submit(mean_squares, jobs, names)
        else:  # the stored kernels now; the worker's new columns there, once computed
            got = mean_squares(jobs, names, self._pool)
            mix = got if isinstance(got, Future) else done(dict, got)
        table = modes(models["flexible"])  # refuses non-physical eigenvalues and damping
        bodies = {}
        for slot, names, wts in shares:
            for body, wt in zip(names, wts):
                bodies[body] = _BodyState(
                    models[body],
                    slot.grid,
                    wt,
                    slot.weight,
                    slot.wk,
                    MeanSquares(mix, body),
                    slot.index_weight(definition),
                )
        overrides = {k: float(v) for k, v in overrides.items()}
        return DesignResult(
            vehicle,
            overrides,
            point,
            spectrum,
            self.speeds_m_s,
            {b: bodies[b] for b in BODIES},
            table,
            rebuilt,
            definition,
        )


# ---------------------------------------------------------------------------- tables
#: Vehicle parameters with a slider (more with the free ``NAME=VALUE`` box).
SLIDER_PARAMETERS = ("ks", "cs", "kp", "cp")


def design_controls(vehicle: Vehicle) -> list[tuple]:
    """The explorer's sliders for a vehicle: the suspension, each flexible mode (analytic or
    of a tabulated set: frequency, damping ratio) and each equipment body's mounts.

    Parameters
    ----------
    vehicle : Vehicle
        The file's design.

    Returns
    -------
    list of (key, title, unit, value, start, end, step)
        ``key`` a :func:`railride.parameters.with_overrides` name, its value in the file,
        the slider's range and step (in ``unit``).
    """
    from ..parameters import PARAMETER_SPEC

    out = []
    for key in SLIDER_PARAMETERS:
        value = getattr(vehicle, key)
        unit, desc = PARAMETER_SPEC[key][:2]
        out.append(
            (key, f"{key} {desc.split(' per ')[0]}", unit, value, 0.0, 4 * value, value / 100)
        )
    modes = [(f"{m.kind}{m.order}", m.f_hz, m.zeta) for m in sorted(vehicle.modes, key=_order)]
    ms = vehicle.mode_set
    if ms is not None:
        modes += [(n, float(f), float(z)) for n, f, z in zip(ms.names, ms.f_hz, ms.zeta)]
    for key, f, z in modes:
        out.append(
            (f"{key}.f_hz", f"{key} frequency", "Hz", f, round(0.5 * f, 2), round(1.5 * f, 2), 0.01)
        )
        out.append((f"{key}.zeta", f"{key} damping ratio", "-", z, 0.0, max(0.05, 4 * z), 0.0005))
    for e in vehicle.equipment:
        for fld, label, unit in (
            ("k_n_m", "mount stiffness", "N/m"),
            ("c_ns_m", "mount damping", "N s/m"),
        ):
            value = getattr(e, fld)
            top = 4 * value if value > 0 else 1e5
            out.append((f"{e.name}.{fld}", f"{e.name} {label}", unit, value, 0.0, top, top / 400))
    return out


def _order(m) -> tuple:
    return (m.kind, m.order)


def design_value(vehicle: Vehicle, key: str) -> float:
    """The value of a :func:`design_controls` key in a vehicle.

    Parameters
    ----------
    vehicle : Vehicle
        A design.
    key : str
        A slider's key (a vehicle parameter, ``<mode>.f_hz|zeta`` or ``<body>.<field>``).

    Returns
    -------
    float
        In the key's unit.
    """
    if "." not in key:
        return float(getattr(vehicle, key))
    name, fld = key.split(".")
    for m in vehicle.modes:
        if f"{m.kind}{m.order}" == name:
            return float(getattr(m, fld))
    ms = vehicle.mode_set
    if ms is not None and name in ms.names:
        return float(getattr(ms, fld)[ms.names.index(name)])
    (body,) = (e for e in vehicle.equipment if e.name == name)
    return float(getattr(body, fld))


def vehicle_table(vehicle: Vehicle, reference: Vehicle | None = None) -> pd.DataFrame:
    """The vehicle file (``symbol, value, unit, description, source``) of a design.

    Rows follow :data:`railride.parameters.PARAMETER_SPEC` (via ``parameter_table``), so a row
    added there is exported too.

    Parameters
    ----------
    vehicle : Vehicle
        The design.
    reference : Vehicle, optional
        The file's vehicle: ``source`` says whether a value is the reference's or changed.

    Returns
    -------
    DataFrame
        Values as ``repr`` text (round-trip exact).

    Raises
    ------
    ParameterError
        If a parameter would be missing from the file (never a partial file).
    """
    table = parameter_table(vehicle)
    ref = parameter_table(reference) if reference is not None else None
    sources = []
    for i, row in zip(table.index, table.to_dict("records")):
        old = None if ref is None else ref.at[i, "value"]
        if old is None or old == row["value"]:
            sources.append(_unchanged(vehicle))
        else:
            sources.append(f"railride explore: changed from {old!r}")
    table["value"] = [repr(float(v)) for v in table["value"]]
    table["source"] = sources
    missing = [s for s in PARAMETER_SPEC if s not in set(table["symbol"])]
    if missing:  # parameter_table and PARAMETER_SPEC disagree: never write a partial file
        raise ParameterError(f"vehicle table: parameters {missing} not exported")
    return table[["symbol", "value", "unit", "description", "source"]]


def _unchanged(vehicle: Vehicle) -> str:
    """``source`` text of an unchanged value: the file it came from (its name only)."""
    src = str(vehicle.source).split(" with overrides")[0]
    return f"as in {src.replace(chr(92), '/').rsplit('/', 1)[-1]}"


def modes_table(vehicle: Vehicle, reference: Vehicle | None = None) -> pd.DataFrame:
    """The flexible-mode file (``kind, order, f_hz, zeta, source``) of a design.

    Parameters
    ----------
    vehicle : Vehicle
        The design.
    reference : Vehicle, optional
        The file's vehicle; a mode that differs from it is marked changed in ``source``.

    Returns
    -------
    DataFrame
        The table, values as ``repr`` text (round-trip exact).
    """
    ref = {} if reference is None else {(m.kind, m.order): m for m in reference.modes}
    rows = []
    for m in sorted(vehicle.modes, key=lambda m: (m.kind, m.order)):
        old = ref.get((m.kind, m.order))
        same = old is not None and (old.f_hz, old.zeta) == (m.f_hz, m.zeta)
        src = _unchanged(vehicle) if same or old is None else "railride explore: changed"
        rows.append((m.kind, m.order, repr(float(m.f_hz)), repr(float(m.zeta)), src))
    return pd.DataFrame(rows, columns=["kind", "order", "f_hz", "zeta", "source"])


def curves_table(results: dict, coherence: str) -> pd.DataFrame:
    """Ride-index curves of several designs for one coherence.

    Parameters
    ----------
    results : dict of str to DesignResult
        Scenario name -> evaluated design.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.

    Returns
    -------
    DataFrame
        Columns (docs/conventions.md): ``scenario, body, spectrum, coherence, point, x_m, y_m,
        v_m_s, v_kmh, index, definition, unit``.
    """
    frames = []
    for scenario, res in results.items():
        d = DEFINITIONS[res.definition]
        for body in BODIES:
            frames.append(
                pd.DataFrame(
                    {
                        "scenario": scenario,
                        "body": body,
                        "spectrum": res.spectrum,
                        "coherence": coherence,
                        "point": res.point.name,
                        "x_m": res.point.x_m,
                        "y_m": res.point.y_m,
                        "v_m_s": res.speeds_m_s,
                        "v_kmh": res.speeds_m_s * KMH_PER_M_S,
                        "index": res.index(body, coherence),
                        "definition": d.name,
                        "unit": d.unit,
                    }
                )
            )
    return pd.concat(frames, ignore_index=True)


def psd_table(results: dict, v_m_s: float, coherence: str) -> pd.DataFrame:
    """PSDs at one speed of several designs.

    Parameters
    ----------
    results : dict of str to DesignResult
        Scenario name -> evaluated design.
    v_m_s : float
        Speed, m/s.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.

    Returns
    -------
    DataFrame
        Columns ``scenario, body, spectrum, coherence, point, x_m, y_m, v_kmh, f_hz,
        psd_m2_s4_per_hz``.
    """
    frames = []
    for scenario, res in results.items():
        for body in BODIES:
            f, psd = res.psd(body, v_m_s, coherence)
            frames.append(
                pd.DataFrame(
                    {
                        "scenario": scenario,
                        "body": body,
                        "spectrum": res.spectrum,
                        "coherence": coherence,
                        "point": res.point.name,
                        "x_m": res.point.x_m,
                        "y_m": res.point.y_m,
                        "v_kmh": v_m_s * KMH_PER_M_S,
                        "f_hz": f,
                        "psd_m2_s4_per_hz": psd,
                    }
                )
            )
    return pd.concat(frames, ignore_index=True)


def to_csv_text(frame: pd.DataFrame, float_format: str | None = "%.10g") -> str:
    """CSV text of a table (``%.10g`` floats, the workflow's format; strings as they are).

    Parameters
    ----------
    frame : DataFrame
        The table.
    float_format : str or None
        ``printf`` format of the floats (None: pandas' default).

    Returns
    -------
    str
    """
    buf = io.StringIO()
    frame.to_csv(buf, index=False, float_format=float_format, lineterminator="\n")
    return buf.getvalue()


def short_message(message: str, source: str | os.PathLike[str]) -> str:
    """An error message as the page shows it: the vehicle file's folder left out.

    The library's messages name the vehicle's source, an absolute path; on the page, next
    to the input, the file's name says enough.

    Parameters
    ----------
    message : str
        The library's message.
    source : str or path-like
        The vehicle's source (:attr:`railride.parameters.Vehicle.source`), a path possibly
        followed by words such as "with overrides".

    Returns
    -------
    str
        ``message`` with every occurrence of the source's folder (and its separator) removed.
    """
    text = str(source)
    cut = max(text.rfind("/"), text.rfind(os.sep))
    if cut <= 0:
        return message
    folder = text[: cut + 1]
    # the folder ends where the file's name begins: "/a/b/car.csv with overrides" -> "/a/b/"
    return message.replace(folder, "")


def mode_line_labels(
    f_hz: ArrayLike, numbers: Iterable[object], names: Iterable[str], min_gap_hz: float = 0.5
) -> list[str]:
    """Labels of the PSD view's mode lines: one per cluster of close modes.

    Modes closer than ``min_gap_hz`` to the previous one (sorted by frequency) share the
    first one's label, e.g. "4-7: bogie bounce, bogie pitch"; the others get "". Labelled by
    number only, the four bogie modes near 8 Hz were drawn over each other, unreadable.

    Parameters
    ----------
    f_hz : array_like
        The modes' frequencies, Hz, ascending.
    numbers : iterable
        The modes' numbers (the modes table's ``mode``).
    names : iterable of str
        The modes' names, e.g. "car-body 1st bending" or "bogie pitch [++]".
    min_gap_hz : float
        Modes closer than this, Hz, share a label.

    Returns
    -------
    list of str
        One label per mode.
    """
    f = np.asarray(f_hz, dtype=float)
    numbers, names = list(numbers), [str(n).split(" [")[0] for n in names]
    labels = [""] * f.size
    start = 0
    for i in range(1, f.size + 1):
        if i < f.size and f[i] - f[i - 1] < min_gap_hz:
            continue
        words = list(dict.fromkeys(names[start:i]))
        first, last = numbers[start], numbers[i - 1]
        span = f"{first}" if i - start == 1 else f"{first}-{last}"
        labels[start] = f"{span}: {', '.join(words)}"
        start = i
    return labels


def checked_speed_range(
    limits: tuple[float, float], lo: str | float | None, hi: str | float | None
) -> tuple[float, float]:
    """The ride plot's speed range from texts or numbers, inside the explorer's speeds.

    Parameters
    ----------
    limits : (float, float)
        The explorer's slowest and fastest speed, km/h.
    lo, hi : str, float or None
        The range's ends, km/h (None: the limit's end).

    Returns
    -------
    (float, float)
        ``lo < hi``, km/h.

    Raises
    ------
    ValueError
        For a range outside ``limits`` or not increasing (the message names the valid one).
    """
    a, b = limits
    lo_v = a if lo is None else float(lo)
    hi_v = b if hi is None else float(hi)
    if not a * (1 - 1e-12) <= lo_v < hi_v <= b * (1 + 1e-12):
        raise ValueError(
            f"speed range = {lo!r}-{hi!r} km/h: expected {a:g} <= v_min < v_max <= {b:g} "
            "km/h (the explorer's speeds; railride explore --speeds-kmh sets them)"
        )
    return lo_v, hi_v


#: Query keys of a shared state that are not design parameters.
STATE_KEYS = (
    "point",
    "x_m",
    "y_m",
    "spectrum",
    "coherence",
    "ride_view",
    "v_kmh",
    "definition",
    "v_min_kmh",
    "v_max_kmh",
)


def state_from_query(arguments: Mapping[str, Iterable[bytes | str]]) -> dict:
    """The explorer's state in a page address's query (a shareable link), not yet checked.

    The page writes its committed state into its address (``?ks=1300000&point=F&...``); a
    new session opened at that address starts from it. Every key but :data:`STATE_KEYS` is a
    design parameter, as in :func:`railride.parameters.with_overrides` (checked there, with
    its messages).

    Parameters
    ----------
    arguments : mapping of str to iterable of bytes or str
        The query's arguments, each key's values in order (Tornado's
        ``request.arguments``); the last value of a key counts.

    Returns
    -------
    dict
        ``overrides`` (dict of parameter key to its text) and, where given, ``point``,
        ``x_m``, ``y_m``, ``spectrum``, ``coherence``, ``ride_view``, ``v_kmh``, ``definition``
        and the ride plot's speed range ``v_min_kmh``, ``v_max_kmh`` (texts).
    """
    out: dict = {"overrides": {}}
    for key, values in arguments.items():
        texts = [v.decode("utf-8", "replace") if isinstance(v, bytes) else str(v) for v in values]
        if not texts:
            continue
        if key in STATE_KEYS:
            out[key] = texts[-1]
        else:
            out["overrides"][key] = texts[-1]
    return out


def parameter_value(vehicle: Vehicle, key: str) -> float:
    """A design's value of a parameter key, as :func:`railride.parameters.with_overrides` names it.

    Parameters
    ----------
    vehicle : Vehicle
        The design.
    key : str
        A symbol of :data:`railride.parameters.PARAMETER_SPEC` (value in its SI unit),
        ``"<mode>.f_hz|zeta"`` for a flexible mode, analytic or of a tabulated set (Hz, or the
        damping ratio), or ``"<body>.<field>"`` for an equipment body (its unit).

    Returns
    -------
    float
        The value (:func:`design_value`).

    Raises
    ------
    KeyError
        For a key the design does not have.
    """
    try:
        return design_value(vehicle, key)
    except (AttributeError, ValueError):
        raise KeyError(f"parameter {key!r}: the design has no such parameter") from None

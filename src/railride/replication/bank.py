"""Models, grids and frequency responses shared by every declared reading, each computed once.

A :class:`Bank` builds each distinct model (vehicle variant x car-body variant) once, grids it
and evaluates its frequency response once; readings that change only the points, the direction
of travel, the spectrum, the coherence, the index or the speed grid reuse it. Ride indices are
linear in the two input spectra (Sv, Sc) and in the coherence mix
(:data:`railride.track.COMPONENT_MIX`), so the four component integrals
(:func:`component_integrals`) are computed once per unit-amplitude spectrum shape and
weighting; amplitude, cross-level convention and coherence model are scalings afterwards. A
floor point's vertical mean square is a quadratic in y, so any side-wall y costs nothing more.
:func:`component_integrals` is tested against the engine's
:func:`railride.response.band_integrals_by_coherence`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from .. import track as trk
from ..frf import modes, omega
from ..grid import FrequencyGrid, oscillation_limit
from ..model import Model, build_model
from ..parameters import FloorPoint, Vehicle, load_points, load_vehicle
from ..response import DELAY_RTOL, WheelTransfer, wheel_transfer
from ..ride import frequency_grid, ride_grid
from .context import BODIES, POINTS_CSV, VEHICLE_CSV, modal_rows, mode_frequency
from .readings import (
    _BY_KEY,
    FACTORS,
    Reading,
    _shapes,
    _speeds,
    _weight_array,
    all_readings,
    reading_vehicle,
)

__all__ = [
    "SWEEP_BODIES",
    "Bank",
    "component_integrals",
]


def _unit_spectra() -> list[trk.TrackSpectrum]:
    out = []
    for br in _shapes():
        out.append(trk.six_parameter(f"unit_{br[1]:g}", 1.0, 1.0, *br))
    return out


def _weights() -> list[tuple]:
    """Distinct (weighting, variant, band) among the index levels."""
    out: list[tuple] = []
    for name in FACTORS["ride_index"]:
        w = _BY_KEY["ride_index", name].value[:3]
        if w not in out:
            out.append(w)
    return out


def component_integrals(
    wts: Sequence[WheelTransfer],
    grid: FrequencyGrid,
    spectra: Sequence[trk.TrackSpectrum],
    speeds_m_s: ArrayLike,
    weights: np.ndarray,
    pairs: Sequence[tuple[int, int]],
    block: int = 8,
) -> list[np.ndarray]:
    """Weighted band integrals of every input component, for several models and weightings.

    For output pairs (i, j) and each wheel-input channel (common, difference) this returns
    ``int q(f) w_k(f) Re(G_i conj(G_j))(f; v) S_s(f; v) df`` with ``G = sum_w H_w
    exp(-j 2 pi f tau_w)`` (``tau_w`` the wheelset delays at speed v), ``S_s`` the temporal
    PSDs of the spectra's vertical and cross-level components (m^2/Hz) and ``q`` the grid's
    quadrature weights. With pairs (i, i) and one spectrum this is
    :func:`railride.response.band_integrals_by_coherence` split by channel and component.
    The phases and spectra of a block of speeds are shared by all models.

    Rows whose response to a channel is zero to round-off (1e-9 of the largest; e.g. the
    roll part of a symmetric car under common input) are skipped: their products are 0.

    Parameters
    ----------
    wts : sequence of WheelTransfer
        On ``grid.f_hz``, all with the same wheelset distances and the same outputs.
    grid : FrequencyGrid
        Frequencies and quadrature weights, Hz.
    spectra : sequence of TrackSpectrum
        Each contributes its vertical then its cross-level PSD (m^2/(cycle/m)).
    speeds_m_s : array_like (Nv,)
        Speeds, m/s.
    weights : ndarray (Nf, Nk)
        Squared weightings with band indicators, dimensionless.
    pairs : sequence of (int, int)
        Output index pairs.
    block : int
        Speeds per block (memory ~ block * Nf * (rows + 2 * wheelsets + 4 * spectra) * 8 bytes).

    Returns
    -------
    list of ndarray (Nv, 2, n_pairs, 2 * n_spectra, Nk)
        One per model: [speed, channel (common, difference), pair, spectrum component,
        weighting].

    Raises
    ------
    ValueError
        If the transfer functions are not on the grid's frequencies or differ in their delays.
    """
    f = np.asarray(grid.f_hz, float)
    speeds = np.asarray(speeds_m_s, float)
    w = omega(f)
    x = np.asarray(wts[0].wheel_x_m, float)
    tau0 = x.max() - x  # delay times v, m
    for wt in wts:
        xw = np.asarray(wt.wheel_x_m, float)
        if not np.allclose(xw.max() - xw, tau0, rtol=0, atol=1e-12) or wt.f_hz.shape != f.shape:
            raise ValueError(
                "wts: every WheelTransfer needs the grid's frequencies and the same delays"
            )
    q = np.asarray(weights, float) * np.asarray(grid.weights, float)[:, None]  # (Nf, Nk)
    n_sc = 2 * len(spectra)
    # One set of rows for every model and channel: G = sum_w (a + jb)(cos - j sin), so
    # Re G = [a, b].[cos, sin] and Im G = [b, -a].[cos, sin]; rows of zero response are left
    # out, and a row equal to another to the bit (the roll of a car body without torsion is
    # the same at every x; shared parts of two models) is computed once.
    unique: dict[bytes, int] = {}
    row_list: list[np.ndarray] = []
    slots: list[tuple[int, int, int]] = []
    rows_i: list[int] = []
    rows_j: list[int] = []
    for m, wt in enumerate(wts):
        for c, h in enumerate((wt.common, wt.diff)):
            scale = np.abs(h).max()
            active = [o for o in range(h.shape[1]) if np.abs(h[:, o]).max() > 1e-9 * scale]
            at = {}
            for o in active:
                ho = np.ascontiguousarray(h[:, o])  # (Nf, Nw)
                at[o] = unique.setdefault(ho.tobytes(), len(unique))
                if at[o] == len(row_list):
                    row_list.append(ho)
            for k, (i, j) in enumerate(pairs):
                if i in at and j in at:
                    slots.append((m, c, k))
                    rows_i.append(at[i])
                    rows_j.append(at[j])
    n_rows = len(row_list)
    if n_rows == 0:  # no response at all
        return [np.zeros((speeds.size, 2, len(pairs), n_sc, q.shape[1])) for _ in wts]
    hh = np.stack(row_list, axis=1)  # (Nf, n_rows, Nw)
    re_rows = np.concatenate([hh.real, hh.imag], axis=2)
    im_rows = np.concatenate([hh.imag, -hh.real], axis=2)
    # (Nf, 2 Nw, 2 n_rows): the real-part rows, then the imaginary-part rows
    rows = np.ascontiguousarray(np.concatenate([re_rows, im_rows], axis=1).transpose(0, 2, 1))
    ii, jj = np.array(rows_i, dtype=int), np.array(rows_j, dtype=int)
    res = np.empty((speeds.size, len(slots), n_sc, q.shape[1]))
    cross = np.flatnonzero(ii != jj)  # pairs of two rows (none for a left-right symmetric car)
    ci, cj = ii[cross], jj[cross]
    # one set of work arrays for every full block (the last, shorter one allocates its own):
    # the squares of a block are ~20 MB; the responses G are made a slab of frequencies at a
    # time (a few MB, in cache) and squared at once, instead of written out whole and read back
    slab = 128
    g_buf = np.empty((slab, block, 2 * n_rows))
    t_buf = np.empty((slab, block, n_rows))
    sq_full = np.empty((f.size, block, n_rows))
    for start in range(0, speeds.size, block):
        v = speeds[start : start + block]
        theta = w[:, None, None] * (tau0[None, None, :] / v[None, :, None])  # (Nf, nv, Nw)
        cs = np.concatenate([np.cos(theta), np.sin(theta)], axis=2)  # (Nf, nv, 2 Nw)
        n = trk.spatial_frequencies(f, v)  # (nv, Nf)
        s = np.stack(
            [fn(n) / v[:, None] for sp in spectra for fn in (sp.vertical, sp.cross_level)], axis=-1
        )  # (nv, Nf, n_sc) m^2/Hz
        rhs = (s[..., :, None] * q[None, :, None, :]).reshape(
            v.size, f.size, -1
        )  # (nv, Nf, n_sc Nk)
        sq = sq_full[:, : v.size]  # |G|^2 of every row, (Nf, nv, n_rows)
        two = np.empty((f.size, v.size, cross.size))
        for f0 in range(0, f.size, slab):
            f1 = min(f0 + slab, f.size)
            g = np.matmul(cs[f0:f1], rows[f0:f1], out=g_buf[: f1 - f0, : v.size])
            gr, gi = g[..., :n_rows], g[..., n_rows:]
            np.multiply(gr, gr, out=sq[f0:f1])
            sq[f0:f1] += np.multiply(gi, gi, out=t_buf[: f1 - f0, : v.size])
            if cross.size:
                two[f0:f1] = gr[..., ci] * gr[..., cj] + gi[..., ci] * gi[..., cj]
        for k in range(v.size):
            diag = (sq[:, k, :].T @ rhs[k]).reshape(n_rows, n_sc, -1)
            res[start + k] = diag[ii]
            if cross.size:
                res[start + k, cross] = (two[:, k, :].T @ rhs[k]).reshape(cross.size, n_sc, -1)
    outs = [np.zeros((speeds.size, 2, len(pairs), n_sc, q.shape[1])) for _ in wts]
    for idx, (m, c, p) in enumerate(slots):
        outs[m][:, c, p] = res[:, idx]
    return outs


# ---------------------------------------------------------------------------- the bank
#: Car-body variants with ride-index sweeps (the others of validation.BODIES need PSDs only;
#: "rigid_no_roll" is the rigid body at y = 0).
SWEEP_BODIES = ("flexible", "rigid", "bending_only", "first_bending_only")


def _vehicle_key(v: Vehicle) -> tuple:
    vals = tuple(getattr(v, f.name) for f in fields(v) if f.name not in ("modes", "source"))
    return vals + tuple((m.kind, m.order, m.f_hz, m.zeta) for m in v.modes)


def _model_key(m) -> bytes:
    """Identity of a model by its matrices (the rigid body is the same for every modal mass)."""
    arrays = (m.M, m.C, m.K, m.D, np.asarray(m.vehicle.wheelset_x))
    return (
        b"".join(np.ascontiguousarray(a, float).tobytes() for a in arrays)
        + repr(m.dof_names).encode()
    )


class Bank:
    """Models, grids and frequency responses shared by all readings, each computed once.

    Parameters
    ----------
    vehicle : Vehicle
        The base vehicle (readings change its arms and bending modal mass, and mirror it).
    points : dict of str to FloorPoint
        The base floor points (readings change the side-wall y and mirror them).
    f_range_hz : (float, float)
        Band of the ride grids, Hz (as :class:`railride.replication.context.Context`).
    readings : sequence of Reading, optional
        The readings the bank will serve (default: all); their vehicle variants and
        :data:`SWEEP_BODIES` make the models whose ride indices are computed together.

    The ride indices of every sweep model are integrated on one grid refined at the poles of
    all of them (:func:`railride.ride.frequency_grid`, panels as narrow as
    :func:`railride.ride.ride_grid` needs for the slowest speed), so that the wheelset phases
    and the spectra of a speed are computed once. PSDs use each vehicle variant's flexible
    ride grid, as :class:`railride.replication.context.Context` does.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        points: dict[str, FloorPoint],
        f_range_hz: tuple[float, float] = (0.1, 100.0),
        readings: Sequence[Reading] | None = None,
    ):
        self.vehicle = vehicle
        self.points = dict(points)
        self.f_range_hz = tuple(f_range_hz)
        self.speeds_m_s = np.unique(
            np.concatenate(
                [
                    _speeds(float(_BY_KEY["speed_step_m_s", s].value))
                    for s in FACTORS["speed_step_m_s"]
                ]
            )
        )
        self.spectra = _unit_spectra()
        self.weight_specs = _weights()
        L = vehicle.L
        self.xs = tuple(
            sorted({p.x_m for p in points.values()} | {L - p.x_m for p in points.values()})
        )
        self._readings = list(readings) if readings is not None else None
        self._cache: dict = {}
        self._x_index: dict[float, int] = {}
        self._models: dict[bytes, object] = {}
        self.counts = {"models": 0, "frequency_responses": 0, "sweep_evaluations": 0}

    @classmethod
    def from_files(
        cls,
        vehicle_csv: str | Path = VEHICLE_CSV,
        points_csv: str | Path = POINTS_CSV,
        modes_csv: str | Path | None = None,
        readings: Sequence[Reading] | None = None,
    ) -> Bank:
        """A bank of the vehicle and floor points read from files.

        Parameters
        ----------
        vehicle_csv : str or Path
            Vehicle parameter table (default: the shipped series-100 car).
        points_csv : str or Path
            Floor points table (default: the shipped points A-F).
        modes_csv : str or Path, optional
            Flexible-mode table (default ``<vehicle stem>_modes.csv`` beside the vehicle).
        readings : sequence of Reading, optional
            The readings the bank will serve (default: all).

        Returns
        -------
        Bank
        """
        v = load_vehicle(vehicle_csv, modes_csv)
        return cls(v, load_points(points_csv, v), readings=readings)

    def _memo(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def reading_vehicle(self, reading: Reading) -> Vehicle:
        """:func:`reading_vehicle`, one object per distinct vehicle variant.

        Parameters
        ----------
        reading : Reading
            The reading.

        Returns
        -------
        Vehicle
        """
        key = ("vehicle", reading.direction, reading.arm_b_m, reading.bending_mass_ratio)
        return self._memo(key, lambda: reading_vehicle(self.vehicle, reading))

    def model(self, vehicle: Vehicle, body: str) -> Model:
        """The model of a body of a vehicle variant; equal models are one object.

        Parameters
        ----------
        vehicle : Vehicle
            A vehicle variant of the bank (:meth:`reading_vehicle`).
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).

        Returns
        -------
        Model
        """
        nb, nt, _ = BODIES[body]

        def make():
            m = build_model(vehicle, nb, nt)
            key = _model_key(m)
            if key not in self._models:
                self._models[key] = m
                self.counts["models"] += 1
            return self._models[key]

        return self._memo(("model", id(vehicle), body), make)

    def grid(self, vehicle: Vehicle, body: str) -> FrequencyGrid:
        """The model's own ride grid (as :meth:`railride.replication.context.Context.grid`).

        Parameters
        ----------
        vehicle : Vehicle
            A vehicle variant of the bank (:meth:`reading_vehicle`).
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).

        Returns
        -------
        FrequencyGrid
        """
        m = self.model(vehicle, body)
        return self._memo(
            ("grid", id(m)),
            lambda: ride_grid(
                m, self.f_range_hz[0], self.f_range_hz[1], v_min_m_s=float(self.speeds_m_s.min())
            ),
        )

    def psd_grid(self, vehicle: Vehicle) -> FrequencyGrid:
        """The frequency grid of every PSD of a vehicle variant: its flexible body's ride grid.

        Parameters
        ----------
        vehicle : Vehicle
            A vehicle variant of the bank (:meth:`reading_vehicle`).

        Returns
        -------
        FrequencyGrid
        """
        return self.grid(vehicle, "flexible")

    # ------------------------------------------------------------ ride-index sweeps
    def _sweep_models(self) -> list:
        readings = self._readings if self._readings is not None else all_readings()
        variants = {}
        for r in readings:
            v = self.reading_vehicle(r)
            variants[id(v)] = v
        models = {}
        for v in variants.values():
            for body in SWEEP_BODIES:
                m = self.model(v, body)
                models[id(m)] = m
        return list(models.values())

    def sweep_grid(self) -> FrequencyGrid:
        """One grid for every sweep model: refined at all their poles, the panels of ride_grid.

        Returns
        -------
        FrequencyGrid
        """

        def make():
            models = self._sweep_models()
            x = np.asarray(self.vehicle.wheelset_x, float)
            periods = oscillation_limit(DELAY_RTOL, "gauss-legendre", 8)
            panel = min(0.5, periods * float(self.speeds_m_s.min()) / float(x.max() - x.min()))
            return frequency_grid(models, *self.f_range_hz, max_panel_hz=panel)

        return self._memo(("sweep_grid",), make)

    def _all_sweeps(self) -> dict:
        def make():
            models = self._sweep_models()
            g = self.sweep_grid()
            wts = []
            for m in models:  # every sweep body moves with all its parts (BODY_PARTS)
                rows = {}
                for x in self.xs:
                    r0 = m.body_vector(x, 0.0)
                    rows[f"{x}:0"] = r0
                    rows[f"{x}:1"] = m.body_vector(x, 1.0) - r0
                wts.append(wheel_transfer(m, g.f_hz, rows))
                self.counts["frequency_responses"] += 1
            pairs = [
                (2 * i + a, 2 * i + b)
                for i in range(len(self.xs))
                for a, b in ((0, 0), (0, 1), (1, 1))
            ]
            w = np.stack([_weight_array(spec, g) for spec in self.weight_specs], axis=1)
            comps = component_integrals(wts, g, self.spectra, self.speeds_m_s, w, pairs)
            self.counts["sweep_evaluations"] += len(models)
            nv = self.speeds_m_s.size
            return {
                id(m): c.reshape(nv, 2, len(self.xs), 3, *c.shape[3:])
                for m, c in zip(models, comps)
            }

        return self._memo(("all_sweeps",), make)

    def sweeps(self, vehicle: Vehicle, body: str) -> np.ndarray:
        """Component integrals of a sweep body at the bank's x positions.

        Parameters
        ----------
        vehicle : Vehicle
            A vehicle variant of the bank (:meth:`reading_vehicle`).
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).

        Returns
        -------
        ndarray
            Axes (speed, channel, x, (00, 01, 11), spectrum component, weighting): the integrals of
            the quadratic in y of each point's vertical acceleration, (m/s^2)^2 per unit spectrum.

        Raises
        ------
        ValueError
            If the body of this vehicle is not among the bank's sweep models.
        """
        m = self.model(vehicle, body)
        table = self._all_sweeps()
        if id(m) not in table:
            raise ValueError(f"body {body!r} of this vehicle is not among the bank's sweep models")
        return table[id(m)]

    def x_index(self, x_m: float) -> int:
        """Position of ``x_m`` among the bank's longitudinal positions :attr:`xs`.

        Parameters
        ----------
        x_m : float
            Longitudinal position, m.

        Returns
        -------
        int

        Raises
        ------
        ValueError
            If ``x_m`` is not one of the bank's positions (to 1e-9 m).
        """
        got = self._x_index.get(x_m)
        if got is not None:
            return got
        d = np.abs(np.asarray(self.xs) - x_m)
        i = int(np.argmin(d))
        if d[i] > 1e-9:
            raise ValueError(f"x_m = {x_m!r}: not among the bank's positions {self.xs}")
        self._x_index[x_m] = i
        return i

    # ------------------------------------------------------------ spectra
    def _rows(self, m, body: str) -> dict:
        """Every PSD output row of a body: vertical r0/r1 at each x, roll at each x, modal."""
        parts = BODIES[body][2]
        rows: dict[tuple[str, object], np.ndarray] = {}
        for x in self.xs:
            r0 = m.body_vector(x, 0.0, parts)
            rows[("v0", x)] = r0
            rows[("v1", x)] = m.body_vector(x, 1.0, parts) - r0
        for x in self.xs:
            rows[("roll", x)] = m.roll_vector(x)
        for name, r in modal_rows(m).items():
            rows[("modal", name)] = r
        return rows

    def channels(
        self, vehicle: Vehicle, body: str, v_m_s: float, f_hz: ArrayLike | None = None
    ) -> dict:
        """Squared responses to the common and difference channels at one speed.

        On the vehicle's PSD grid, or at ``f_hz``.

        Parameters
        ----------
        vehicle : Vehicle
            A vehicle variant of the bank (:meth:`reading_vehicle`).
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES` (``flexible``, ``rigid``,
            ...).
        v_m_s : float
            Speed, m/s.
        f_hz : array_like, optional
            Frequencies, Hz (default: the vehicle's PSD grid).

        Returns
        -------
        dict
            ``"vertical"`` (channel, Nf, x, (00, 01, 11)) for the quadratic in y, ``"roll"``
            (channel, Nf, x) and ``"modal"`` (channel, Nf, name) with the names in
            ``"modal_names"``; squared response per m of rail input.
        """
        m = self.model(vehicle, body)
        # an equal model may serve two vehicle variants whose PSD grids differ
        fkey = (
            id(self.psd_grid(vehicle)) if f_hz is None else tuple(np.asarray(f_hz, float).tolist())
        )

        def make_wt():
            f = self.psd_grid(vehicle).f_hz if f_hz is None else np.asarray(f_hz, float)
            rows = self._rows(m, body)
            self.counts["frequency_responses"] += 1
            return list(rows), wheel_transfer(m, f, {str(k): r for k, r in rows.items()})

        keys, wt = self._memo(("wt", id(m), body, fkey), make_wt)

        def make():
            tau = trk.delays(wt.wheel_x_m, v_m_s)
            ph = np.exp(-1j * omega(wt.f_hz)[:, None] * tau[None, :])
            g = np.stack([np.einsum("fow,fw->fo", h, ph) for h in (wt.common, wt.diff)])
            idx = {k: i for i, k in enumerate(keys)}
            g0 = g[:, :, [idx["v0", x] for x in self.xs]]
            g1 = g[:, :, [idx["v1", x] for x in self.xs]]
            vert = np.stack([np.abs(g0) ** 2, (g0 * np.conj(g1)).real, np.abs(g1) ** 2], axis=-1)
            roll = np.abs(g[:, :, [idx["roll", x] for x in self.xs]]) ** 2
            names = [k[1] for k in keys if k[0] == "modal"]
            modal = np.abs(g[:, :, [idx["modal", n] for n in names]]) ** 2
            return {"vertical": vert, "roll": roll, "modal": modal, "modal_names": names}

        return self._memo(("ch", id(m), body, fkey, float(v_m_s)), make)

    def unit_psds(self, f_hz: ArrayLike, v_m_s: float) -> np.ndarray:
        """Temporal PSDs of the unit spectra's components at n = f/v.

        Parameters
        ----------
        f_hz : array_like
            Frequencies, Hz.
        v_m_s : float
            Speed, m/s.

        Returns
        -------
        ndarray (Nf, 2 n_shapes)
            PSDs, m^2/Hz (vertical then cross-level of each unit spectrum).
        """
        f = np.asarray(f_hz, float)
        key = ("unit", f.size, float(f[0]), float(f[-1]), float(f.sum()), float(v_m_s))

        def make():
            n = trk.spatial_frequency(f, v_m_s)
            return np.stack(
                [
                    trk.temporal_psd(fn(n), v_m_s)
                    for sp in self.spectra
                    for fn in (sp.vertical, sp.cross_level)
                ],
                axis=1,
            )

        return self._memo(key, make)

    def mode_hz(self, vehicle: Vehicle, name: str) -> float:
        """Damped frequency of a named mode of the vehicle's flexible body.

        Parameters
        ----------
        vehicle : Vehicle
            A vehicle variant of the bank (:meth:`reading_vehicle`).
        name : str
            The mode's name without ``"car-body "`` (e.g. ``"1st bending"``).

        Returns
        -------
        float
            Frequency, Hz.
        """
        m = self.model(vehicle, "flexible")
        table = self._memo(("modes", id(m)), lambda: modes(m))
        return self._memo(("mode", id(m), name), lambda: mode_frequency(table, name))

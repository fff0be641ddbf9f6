"""The joint scan of the declared readings: every claim in every reading, scores and verdicts.

:func:`scan` evaluates every claim of ``data/targets/claims.csv`` in every reading of
:func:`railride.replication.readings.all_readings` through a :class:`ReadingContext` per
reading on one shared :class:`railride.replication.bank.Bank`. :func:`scores` counts the
claims each reading passes and :func:`choose_default` picks the default reading inside the
identified set (both from :mod:`railride.replication.selection`), :func:`verdict_classes`
classes each claim over all readings, :func:`y_scan` scans the side-wall y continuously.
The claims that read only sweeps are evaluated for all readings at once
(:mod:`railride.replication.lanes`).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from .. import budget
from .. import track as trk
from .._checks import (
    ParameterError,
    ParameterTypeError,
    check_array_1d,
    check_instance,
    check_number,
    check_path,
)
from ..parameters import FloorPoint, Vehicle
from .bank import Bank
from .claims import judge, load_claims, paper_values
from .context import V_PSD, ClaimContext
from .lanes import (  # noqa: F401
    LaneContext,
    _fmt,
    evaluate_lanes,
    evaluate_psd_lanes,
    lane_claims,
    prefetch_sweep_parts,
    psd_lane_claims,
    psd_lanes_at_levels,
)
from .measures import METHODS
from .readings import (
    DEFAULT_READING,
    FACTORS,
    Reading,
    _amplitudes,
    _speeds,
    all_readings,
    reading_points,
    reading_spectrum,
)
from .selection import SCAN_COLUMNS, _check_scan, choose_default, identified_set, scores  # noqa: F401

__all__ = [
    "ReadingContext",
    "choose_default",
    "identified_set",
    "read_scan",
    "scan",
    "scores",
    "verdict_classes",
    "y_scan",
]


# ---------------------------------------------------------------------------- one reading
#: The factors each part of a claims context depends on: a claim that used only these parts
#: has the same value in every reading that agrees on them (:func:`scan` memoises on it).
_DEPENDS = {
    "sweep": tuple(FACTORS),
    "psd": ("direction", "y_side_m", "cross_level", "amplitude", "bending_mass_ratio", "arm_b_m"),
    "vehicle": ("direction", "bending_mass_ratio", "arm_b_m"),
    "points": ("direction", "y_side_m"),
    "spectrum": ("amplitude", "cross_level"),
    "speeds": ("speed_step_m_s",),
}


class _Lazy(Mapping):
    """Name -> array, each computed by ``make(position)`` when first read, then kept."""

    def __init__(self, names, make):
        self._names = list(names)
        self._index = {n: j for j, n in enumerate(self._names)}
        self._make = make
        self._got: dict[str, np.ndarray] = {}

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._got:
            self._got[name] = self._make(self._index[name])
        return self._got[name]

    def __iter__(self):
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)


class ReadingContext(ClaimContext):
    """The claims context (:mod:`railride.replication.claims`) of one reading, from a :class:`Bank`.

    ``touched`` records which parts (keys of ``_DEPENDS``) the claims asked for.

    Parameters
    ----------
    bank : Bank
        The shared models, grids and responses.
    reading : Reading
        The reading.
    speeds_m_s : ndarray, optional
        Speeds of the sweeps, m/s, each one of the bank's (default: the reading's speed step).

    Raises
    ------
    ValueError
        If a speed is not one of the bank's.
    """

    def __init__(self, bank: Bank, reading: Reading, speeds_m_s: np.ndarray | None = None):
        _check_bank_reading(bank, reading)
        self.bank = bank
        self.reading = reading
        self._vehicle = bank.reading_vehicle(reading)
        key = ("reading_points", reading.direction, reading.y_side_m)
        if key not in bank._cache:  # one object per distinct set of points
            bank._cache[key] = reading_points(bank.points, bank.vehicle.L, reading)
        self._points = bank._cache[key]
        skey = ("reading_spectrum", reading.amplitude, reading.cross_level)
        if skey not in bank._cache:
            bank._cache[skey] = reading_spectrum(reading)
        self._spectrum = bank._cache[skey]
        vkey = ("reading_speeds", reading.speed_step_m_s)
        if speeds_m_s is not None or vkey not in bank._cache:
            step = float(reading.value("speed_step_m_s"))
            wanted = _speeds(step) if speeds_m_s is None else np.asarray(speeds_m_s, float)
            iv = np.clip(np.searchsorted(bank.speeds_m_s, wanted), 0, bank.speeds_m_s.size - 1)
            if not np.allclose(bank.speeds_m_s[iv], wanted, rtol=0, atol=1e-9):
                raise ValueError("speeds_m_s: every speed must be one of the bank's speeds")
            if speeds_m_s is not None:
                self._iv, self._speeds = iv, bank.speeds_m_s[iv]
            else:  # one pair of arrays per speed step (never written to)
                bank._cache[vkey] = (iv, bank.speeds_m_s[iv])
        if speeds_m_s is None:
            self._iv, self._speeds = bank._cache[vkey]
        self._shape, self._av, self._ac = _amplitudes(reading)
        name, variant, band, transform = reading.value("ride_index")
        self._weight = bank.weight_specs.index((name, variant, band))
        self._sqrt = transform == "sqrt"
        self._cache: dict = {}
        self._y_override: float | None = None
        self.touched: set[str] = set()

    @property
    def vehicle(self) -> Vehicle:
        """The reading's vehicle variant."""
        self.touched.add("vehicle")
        return self._vehicle

    @property
    def points(self) -> dict[str, FloorPoint]:
        """The reading's floor points (side-wall y, mirrored if trailing)."""
        self.touched.add("points")
        return dict(self._points)  # the dict is shared with other contexts: a copy

    def set_side_wall_y(self, y_m: float) -> None:
        """Put the side-wall points at ``|y| = y_m`` instead of the reading's level.

        Parameters
        ----------
        y_m : float
            Lateral position of the side-wall points, m (the sign of each point kept).
        """
        y_m = check_number("y_m", y_m, 0.0, self._vehicle.width / 2, "m")
        # one object for every context of the bank whose points and y are these
        r = self.reading
        key = ("points_at_y", r.direction, r.y_side_m, self._y_override, float(y_m))
        if key not in self.bank._cache:
            self.bank._cache[key] = {
                k: replace(p, y_m=math.copysign(float(y_m), p.y_m)) if p.y_m != 0 else p
                for k, p in self._points.items()
            }
        self._points = self.bank._cache[key]
        self._y_override = y_m
        self._cache.clear()

    @property
    def spectrum_object(self) -> trk.TrackSpectrum:
        """The reading's track spectrum (amplitude and cross-level convention)."""
        self.touched.add("spectrum")
        return self._spectrum

    @property
    def speeds_m_s(self) -> np.ndarray:
        """The speeds of the sweeps, m/s."""
        self.touched.add("speeds")
        return self._speeds

    def _mix(self, coherence: str) -> np.ndarray:
        """(channel, spectrum component) factors on the unit spectra for a coherence model."""
        (a, b), (c, d) = trk.COMPONENT_MIX[coherence]
        k = np.zeros((2, 2 * len(self.bank.spectra)))
        s = 2 * self._shape
        k[0, s], k[0, s + 1] = a * self._av, b * self._ac
        k[1, s], k[1, s + 1] = c * self._av, d * self._ac
        return k

    def _point_arrays(self, body: str):
        # names, x indices and y of the points, once per points (set_side_wall_y resets them)
        key = ("points", body == "rigid_no_roll")
        if key not in self._cache:
            xi = [self.bank.x_index(p.x_m) for p in self._points.values()]
            y = np.array([0.0 if body == "rigid_no_roll" else p.y_m for p in self._points.values()])
            self._cache[key] = (list(self._points), xi, y)
        return self._cache[key]

    def sweep(self, body: str, coherence: str = "partial") -> dict[str, np.ndarray]:
        self.touched.add("sweep")
        key = ("sweep", body)
        if key not in self._cache:  # every coherence model at once
            names, ms = self.sweep_array(body)
            self._cache[key] = {
                m: {n: ms[:, j, i] for j, n in enumerate(names)}
                for i, m in enumerate(trk.COHERENCE_MODELS)
            }
        return self._cache[key][coherence]

    def sweep_array(self, body: str) -> tuple[list[str], np.ndarray]:
        """The ride index of a body at every point and coherence model, not cached here.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES`.

        Returns
        -------
        (list of str, ndarray (speed, point, coherence model))
            The point names and the index (the definition's unit), coherence models in the
            order of :data:`railride.track.COHERENCE_MODELS`.
        """
        names, q, y, sqrt = self.sweep_parts(body)
        ms = q[:, :, 0] + 2.0 * y[:, None] * q[:, :, 1] + (y * y)[:, None] * q[:, :, 2]
        return names, (np.sqrt(ms) if sqrt else ms)

    def sweep_parts(self, body: str) -> tuple[list[str], np.ndarray, np.ndarray, bool]:
        """The parts of :meth:`sweep_array`: the index's square is quadratic in the points' y.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES`.

        Returns
        -------
        (list of str, ndarray (speed, point, 3, coherence model), ndarray (point,), bool)
            The point names; the coefficients of 1, 2y and y^2 ((m/s^2)^2, or the
            definition's squared unit), shared by the readings and side-wall y with the same
            model, speeds, points' x, weighting and spectrum scaling (one object); the points'
            y, m; whether the index is the square root of the quadratic.
        """
        src = "rigid" if body == "rigid_no_roll" else body
        names, xi, y = self._point_arrays(body)
        qkey = self._qkey(src, xi)
        q = self.bank._cache.get(qkey)
        if q is None:
            comps = self.bank.sweeps(self._vehicle, src)
            c = comps[..., self._weight][self._iv][:, :, xi]  # (nv, ch, point, 3, sc)
            mix = np.stack([self._mix(m) for m in trk.COHERENCE_MODELS])  # (m, ch, sc)
            q = np.tensordot(c, mix, axes=([1, 4], [1, 2]))  # (nv, point, 3, m)
            self.bank._cache[qkey] = q
        return names, q, y, self._sqrt

    def _qkey(self, src: str, xi: list[int]) -> tuple:
        # the y-free part of sweep_parts, shared by every reading and side-wall y with the
        # same model, speeds, points' x, weighting and spectrum scaling
        iv = self._cache.get("iv") or self._cache.setdefault("iv", self._iv.tobytes())
        return ("q", id(self._vehicle), src, self._weight, iv, tuple(xi), *self._spectrum_key)

    @property
    def _spectrum_key(self) -> tuple:
        return (self._shape, self._av, self._ac)

    def at_side_wall_y(self, y_m: float) -> ReadingContext:
        """A copy of this context with the side-wall points at ``|y| = y_m`` (its own caches).

        Parameters
        ----------
        y_m : float
            Lateral position of the side-wall points, m (the sign of each point kept).

        Returns
        -------
        ReadingContext
        """
        other = copy.copy(self)
        other._cache = {}
        other.touched = set()
        other.set_side_wall_y(y_m)
        return other

    def psd(
        self,
        body: str,
        coherence: str = "partial",
        v_m_s: float = V_PSD,
        quantity: str = "vertical",
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        self.touched.add("psd")
        r = self.reading
        key: tuple = (
            "psd",
            body,
            coherence,
            float(v_m_s),
            quantity,
            id(self._vehicle),
            r.amplitude,
            r.cross_level,
        )
        if self._y_override is None:  # the reading's own points: shared with other readings
            key += (r.direction, r.y_side_m)
            cache = self.bank._cache
        else:
            cache = self._cache
        if key not in cache:
            f = self.bank.psd_grid(self._vehicle).f_hz
            cache[key] = (f, self._spectra(body, coherence, v_m_s, quantity, None))
        return cache[key]

    def _spectra(self, body, coherence, v_m_s, quantity, f_hz) -> Mapping[str, np.ndarray]:
        ch = self.bank.channels(self._vehicle, body, v_m_s, f_hz)
        f = self.bank.psd_grid(self._vehicle).f_hz if f_hz is None else np.asarray(f_hz, float)
        k = self._mix(coherence)
        s = self.bank.unit_psds(f, v_m_s) @ k.T  # (Nf, channel)
        s0, s1 = s[:, 0], s[:, 1]
        # each point's PSD when a claim first reads it (most read one or two of six)
        if quantity == "vertical":
            names, xi, y = self._point_arrays(body)
            p = ch["vertical"]  # (ch, Nf, x, 3)

            def one(j):
                pj, yj = p[:, :, xi[j]], y[j]
                quad = pj[..., 0] + 2.0 * yj * pj[..., 1] + yj * yj * pj[..., 2]  # (ch, Nf)
                return quad[0] * s0 + quad[1] * s1

        elif quantity == "roll":
            names, xi, _ = self._point_arrays(body)

            def one(j):
                quad = ch["roll"][:, :, xi[j]]
                return quad[0] * s0 + quad[1] * s1

        elif quantity == "modal":
            names = ch["modal_names"]

            def one(j):
                quad = ch["modal"][:, :, j]
                return quad[0] * s0 + quad[1] * s1

        else:
            raise ValueError(f"quantity = {quantity!r}: expected 'vertical', 'roll' or 'modal'")
        return _Lazy(names, one)

    def psd_weights(self) -> np.ndarray:
        self.touched.add("psd")
        return self.bank.psd_grid(self._vehicle).weights

    def psd_at(
        self, body: str, coherence: str, v_m_s: float, f_hz: ArrayLike, point: str
    ) -> np.ndarray:
        self.touched.add("psd")
        return self._spectra(body, coherence, v_m_s, "vertical", f_hz)[point]

    def mode_hz(self, name: str) -> float:
        self.touched.add("psd")
        return self.bank.mode_hz(self._vehicle, name)


# ---------------------------------------------------------------------------- the scan
def _check_bank_reading(bank: object, reading: object) -> None:
    """Typed errors for a bank or reading of the wrong kind (not AttributeError later)."""
    check_instance("bank", bank, Bank, "a railride.replication.bank.Bank (Bank.from_files())")
    check_instance(
        "reading",
        reading,
        Reading,
        "a railride.replication.readings.Reading (e.g. parse_reading({...}) or Reading())",
    )


#: Time of :func:`y_scan` per side-wall position, s, an upper bound: the sweep and PSD claims
#: are evaluated for every y at once (lanes), measured 4.2-7.4 ms per value on a quiet
#: 2-core machine (10-1000 values, the default reading, every claim moving); 0.02 s leaves a
#: factor ~3 for a loaded one. (It was 4 s, from before the lanes: 1000 values, ~5 s of work,
#: were refused as "about 1.1 h".)
Y_SCAN_S_PER_VALUE = 0.02
#: Memory of :func:`y_scan` per side-wall position, bytes, an upper bound: the lanes hold every
#: y's contexts and arrays at once, measured 1.6-1.75 MB per value (peak resident set over the
#: bank's, 170-1000 values).
Y_SCAN_BYTES_PER_VALUE = 2.5e6
#: Memory of a scan table read by :func:`read_scan`, bytes per row and column (text cells).
SCAN_BYTES_PER_CELL = 80.0


def _claim_list(claims: pd.DataFrame) -> list[tuple]:
    return [
        (cid, METHODS[m], paper_values(pv), op, float(tol))
        for cid, m, pv, op, tol in claims[
            ["id", "method", "paper_value", "op", "tolerance"]
        ].itertuples(index=False)
    ]


class _Memo:
    """Claim values keyed by the levels of the factors the claim depends on."""

    def __init__(self):
        self.deps: dict[str, tuple[str, ...]] = {}
        self.values: dict[tuple, tuple] = {}
        self.hits = 0
        self.evaluations = 0


def evaluate_reading(
    bank: Bank, reading: Reading, claims, memo: _Memo | None = None, ctx=None
) -> list[dict]:
    """Every claim in one reading: rows ``id, value, pass, error``. ``claims`` is the claims
    table (or its parsed list); with ``memo``, a claim is computed once per distinct
    combination of the factor levels it depends on (``_DEPENDS``)."""
    ctx = ctx or ReadingContext(bank, reading)
    if not isinstance(claims, (pd.DataFrame, list)):
        raise ParameterTypeError(
            f"claims = {claims!r}: expected the claims table (load_claims()), not "
            f"{type(claims).__name__}"
        )
    items = _claim_list(claims) if isinstance(claims, pd.DataFrame) else claims
    levels = reading.as_dict()
    rows = []
    for cid, fn, ref, op, tol in items:
        result = None
        if memo is not None and cid in memo.deps:
            key = (cid,) + tuple(levels[f] for f in memo.deps[cid])
            result = memo.values.get(key)
            if result is not None:
                memo.hits += 1
        if result is None:
            ctx.touched = set()
            value = fn(ctx)
            ok, err = judge(value, ref, op, tol)
            result = (_fmt(value), ok, err)
            if memo is not None:
                memo.evaluations += 1
                deps = tuple(f for f in FACTORS if any(f in _DEPENDS[t] for t in ctx.touched))
                if cid in memo.deps and memo.deps[cid] != deps:
                    raise RuntimeError(
                        f"claim {cid}: depends on {deps}, before on {memo.deps[cid]}"
                    )
                memo.deps[cid] = deps
                memo.values[(cid,) + tuple(levels[f] for f in deps)] = result
        rows.append({"id": cid, "value": result[0], "pass": result[1], "error": result[2]})
    return rows


def scan(
    bank: Bank | None = None,
    claims: pd.DataFrame | None = None,
    readings: Sequence[Reading] | None = None,
    memo: _Memo | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Every claim in every reading.

    Parameters
    ----------
    bank : Bank, optional
        The shared models and responses (default: :meth:`Bank.from_files`).
    claims : DataFrame, optional
        The claims table (default: :func:`railride.replication.claims.load_claims`).
    readings : sequence of Reading, optional
        The readings (default: :func:`all_readings`).
    memo : _Memo, optional
        Claim values shared between readings that agree on the factors a claim depends on.
    progress : callable(done, total), optional
        Called after every reading (:mod:`railride.progress`).

    Returns
    -------
    DataFrame
        Tidy: one column per factor, then ``reading`` (its position in ``readings``), ``id``,
        ``role``, ``value``, ``pass`` and ``error`` (:func:`railride.replication.claims.judge`).

    Raises
    ------
    RuntimeError
        If a claim reads other factors of the reading in one evaluation than in another (the
        memo that reuses its value across readings would then be wrong: an internal check,
        not a user error).
    """
    bank = Bank.from_files() if bank is None else bank
    claims = load_claims() if claims is None else claims
    check_instance("claims", claims, pd.DataFrame, "the claims table (load_claims())")
    readings = all_readings() if readings is None else list(readings)
    for k, r in enumerate(readings):
        _check_bank_reading(bank, r) if k == 0 else check_instance(
            f"readings[{k}]", r, Reading, "a railride.replication.readings.Reading"
        )
    memo = _Memo() if memo is None else memo
    items = _claim_list(claims)
    role = dict(zip(claims["id"], claims["role"]))
    order = [it[0] for it in items]
    contexts = [ReadingContext(bank, r) for r in readings]
    # the claims that read only sweeps: every reading at once, per speed grid
    lane_items = lane_claims(items)
    lanes: dict[str, dict[int, tuple[str, bool, float]]] = {}
    by_speeds: dict[bytes, list[int]] = {}
    for k, c in enumerate(contexts):
        by_speeds.setdefault(c._speeds.tobytes(), []).append(k)
    for ks in by_speeds.values():
        for cid, res in evaluate_lanes([contexts[k] for k in ks], lane_items).items():
            lane_fmt, lane_ok, lane_err, touched = res
            deps = tuple(f for f in FACTORS if any(f in _DEPENDS[t] for t in touched))
            if memo.deps.setdefault(cid, deps) != deps:
                raise RuntimeError(f"claim {cid}: depends on {deps}, before on {memo.deps[cid]}")
            got = lanes.setdefault(cid, {})
            for j, k in enumerate(ks):
                got[k] = (lane_fmt[j], bool(lane_ok[j]), float(lane_err[j]))
            memo.evaluations += len(ks)
    psd_lanes_at_levels(readings, contexts, items, memo, lanes, _DEPENDS)
    rest = [it for it in items if it[0] not in lanes]
    cols: dict[str, list] = {
        k: [] for k in [*FACTORS, "reading", "id", "role", "value", "pass", "error"]
    }
    roles = [role[cid] for cid in order]
    n = len(order)
    for k, (r, ctx) in enumerate(zip(readings, contexts)):
        rows = {
            row["id"]: (row["value"], row["pass"], row["error"])
            for row in evaluate_reading(bank, r, rest, memo, ctx)
        }
        values = [lanes[cid][k] if cid in lanes else rows[cid] for cid in order]
        for f, lv in zip(FACTORS, r):
            cols[f].extend([lv] * n)
        cols["reading"].extend([k] * n)
        cols["id"].extend(order)
        cols["role"].extend(roles)
        for j, name in enumerate(("value", "pass", "error")):
            cols[name].extend([v[j] for v in values])
        if progress is not None:
            progress(k + 1, len(readings))
    return pd.DataFrame(cols)


def read_scan(path: str | Path) -> pd.DataFrame:
    """A scan written as CSV (results/readings/scan.csv), with the level names as text.

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    DataFrame

    Raises
    ------
    railride._checks.ParameterError
        For a CSV that is not a scan (a vehicle file, say): the missing columns named.
    """
    from .. import tablefile

    path = check_path("path", path)
    where = f"read_scan({str(path)!r})"
    if not path.is_file():
        what = "is a directory, not a file" if path.is_dir() else "no such file"
        raise ParameterError(f"{where}: {what}")
    try:
        with tablefile.open_table(path, where, 0.0, bytes_per_column=SCAN_BYTES_PER_CELL) as fh:
            frame = pd.read_csv(fh, dtype={f: str for f in FACTORS}, keep_default_na=False)
    except pd.errors.EmptyDataError:
        raise ParameterError(f"{where}: the file is empty (expected a scan table)") from None
    except (OSError, EOFError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise ParameterError(
            f"{where}: not a readable CSV table ({type(exc).__name__}: {' '.join(str(exc).split())})"
        ) from None
    _check_scan(frame, where)
    return frame


def verdict_classes(scan_frame: pd.DataFrame) -> pd.DataFrame:
    """Per claim: ``robust``, ``reading-dependent`` or ``irreconcilable`` over the readings.

    ``robust``: passes in every reading; ``reading-dependent``: in some; ``irreconcilable``: in
    none. For reading-dependent claims the factor levels shared by every reading where it
    passes (``necessary``) and, if the pass set is exactly such a set of levels, ``exactly``.

    Parameters
    ----------
    scan_frame : DataFrame
        A :func:`scan`.

    Returns
    -------
    DataFrame
        Columns ``id, role, verdict, passes, readings, necessary, exactly``.
    """
    _check_scan(scan_frame, "scan_frame")
    rows = []
    for cid, part in scan_frame.groupby("id", sort=False):
        ok = part["pass"].to_numpy(bool)
        n = int(ok.sum())
        cls = "robust" if n == len(ok) else ("irreconcilable" if n == 0 else "reading-dependent")
        necessary, exactly = "", ""
        if cls == "reading-dependent":
            passing = part[ok]
            need = {}
            for f, names in FACTORS.items():
                levels = sorted(set(passing[f].unique()), key=names.index)
                if len(levels) < part[f].nunique():  # levels the scan has, not all declared
                    need[f] = levels
            necessary = "; ".join(f"{f} in {{{', '.join(v)}}}" for f, v in need.items())
            implied = np.ones(len(part), bool)
            for f, v in need.items():
                implied &= part[f].isin(v).to_numpy()
            exactly = "yes" if np.array_equal(implied, ok) else "no"
        rows.append(
            {
                "id": cid,
                "role": part["role"].iloc[0],
                "verdict": cls,
                "passes": n,
                "readings": len(ok),
                "necessary": necessary,
                "exactly": exactly,
            }
        )
    return pd.DataFrame(rows)


def y_scan(
    bank: Bank,
    reading: Reading,
    claims: pd.DataFrame,
    y_values_m: Sequence[float],
    deps: dict[str, tuple[str, ...]] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Every claim at one reading with the side-wall points at each of ``y_values_m``.

    Parameters
    ----------
    bank : Bank
        The shared models and responses.
    reading : Reading
        The reading.
    claims : DataFrame
        The claims table.
    y_values_m : sequence of float
        Side-wall |y| values, m (instead of the reading's y level).
    deps : dict of str to tuple of str, optional
        Per claim, the factors its value depends on (the level scan's memo): a claim that
        does not depend on ``y_side_m`` (it reads no side-wall point) is computed once and its
        row repeated at every y.
    progress : callable(done, total), optional
        Called after every y (:mod:`railride.progress`).

    Returns
    -------
    DataFrame
        Columns ``y_m, id, role, value, pass, error``.

    Raises
    ------
    railride._checks.ParameterError
        A bank, reading or claims table of the wrong type (:class:`ParameterTypeError`), a y
        outside ``0 <= y <= width/2`` of the reading's car, or more values than the time limit
        allows (:class:`railride.budget.ResourceError`, :data:`Y_SCAN_S_PER_VALUE` and
        :data:`Y_SCAN_BYTES_PER_VALUE` each).
    """
    _check_bank_reading(bank, reading)
    check_instance("claims", claims, pd.DataFrame, "the claims table (load_claims())")
    half = bank.reading_vehicle(reading).width / 2
    ys = check_array_1d("y_values_m", y_values_m, 0.0, half, "m")
    budget.check(
        f"y_values_m ({ys.size} values)",
        Y_SCAN_BYTES_PER_VALUE * ys.size,
        Y_SCAN_S_PER_VALUE * ys.size,
        f"{ys.size} side-wall positions x the claims that read them",
    )
    role = dict(zip(claims["id"], claims["role"]))
    items = _claim_list(claims)
    free = {cid for cid, *_ in items if deps is not None and "y_side_m" not in deps.get(cid, ())}
    once: dict[str, dict] = {}
    if free:
        ctx = ReadingContext(bank, reading)
        for row in evaluate_reading(
            bank, reading, [it for it in items if it[0] in free], None, ctx
        ):
            once[row["id"]] = row
    moving = [it for it in items if it[0] not in free]
    base = ReadingContext(bank, reading)
    ctxs = [base.at_side_wall_y(float(y)) for y in ys]
    lanes = evaluate_lanes(ctxs, lane_claims(moving))  # sweep claims: every y at once
    lanes.update(evaluate_psd_lanes(ctxs, psd_lane_claims(moving)))  # PSD claims too
    recs = []
    rest = [it for it in moving if it[0] not in lanes]
    for k, (y, ctx) in enumerate(zip(ys, ctxs)):
        rows = {r["id"]: r for r in evaluate_reading(bank, reading, rest, None, ctx)}
        for cid, *_ in items:
            if cid in free:
                row = once[cid]
            elif cid in lanes:
                fmt, ok, err, _ = lanes[cid]
                row = {"id": cid, "value": fmt[k], "pass": bool(ok[k]), "error": float(err[k])}
            else:
                row = rows[cid]
            recs.append({"y_m": float(y), "role": role[cid], **row})
        if progress is not None:
            progress(len(recs) // max(len(items), 1), ys.size)
    return pd.DataFrame(recs)[["y_m", "id", "role", "value", "pass", "error"]]


def scan_matrix(scan_frame: pd.DataFrame, scores_frame: pd.DataFrame | None = None) -> pd.DataFrame:
    """The data of the scan figure: one row per (claim, reading) with the reading's rank by
    independent claims passed (:func:`scores`), whether it is in the identified set, its
    column in the figure (the identified set first in the rule's order, so column 1 is the
    default, then the other readings by rank) and the claim's position in the table:
    ``id, role, claim_order, reading, rank, identified, column, pass``; ``scores_frame``:
    :func:`scores` of ``scan_frame`` if already computed."""
    sc = scores(scan_frame) if scores_frame is None else scores_frame
    first = identified_set(sc)["reading"].tolist()
    rest = sc.loc[~sc["identified"], "reading"].tolist()  # already in rank order
    column = {r: k + 1 for k, r in enumerate(first + rest)}
    sc = sc[["reading", "rank", "identified"]].assign(column=sc["reading"].map(column))
    order = {cid: k for k, cid in enumerate(dict.fromkeys(scan_frame["id"]))}
    out = scan_frame[["id", "role", "reading", "pass"]].merge(sc, on="reading")
    out.insert(2, "claim_order", out["id"].map(order))
    out = out[["id", "role", "claim_order", "reading", "rank", "identified", "column", "pass"]]
    return out.sort_values(["claim_order", "column"]).reset_index(drop=True)


def check_against_table(
    scan_frame: pd.DataFrame,
    claims: pd.DataFrame,
    classes: pd.DataFrame | None = None,
    scores_frame: pd.DataFrame | None = None,
) -> list[str]:
    """Disagreements between the scan and what the repository states: the default reading
    (:data:`DEFAULT_READING`), the claims' ``verdict`` class (over the declared ranges when
    ``classes``, :func:`railride.replication.regions.classify`, is given; else over the levels)
    and their ``expected`` outcome at the default reading (``scores_frame``: :func:`scores`
    of ``scan_frame`` if already computed). Empty when everything agrees."""
    problems = []
    chosen, info = choose_default(scan_frame, scores_frame)
    if chosen is None:
        problems.append(
            f"the identified set is empty: no reading of {info['readings']} reproduces every "
            "identification claim, so there is no default reading"
        )
    elif chosen != DEFAULT_READING:
        problems.append(
            f"the rule chooses {chosen.label()}, railride.replication.readings.DEFAULT_READING is "
            f"{DEFAULT_READING.label()}"
        )
    vc = (verdict_classes(scan_frame) if classes is None else classes).set_index("id")
    k = all_readings().index(DEFAULT_READING) if DEFAULT_READING in all_readings() else None
    at = scan_frame[scan_frame["reading"] == k].set_index("id") if k is not None else None
    for _, row in claims.iterrows():
        cid = row["id"]
        if cid not in vc.index:
            problems.append(f"{cid}: not in the scan")
            continue
        if row["verdict"] != vc.at[cid, "verdict"]:
            problems.append(
                f"{cid}: verdict {row['verdict']!r} in the table, {vc.at[cid, 'verdict']!r} in the scan"
            )
        if at is not None and cid in at.index:
            expected = "reproduced" if bool(at.at[cid, "pass"]) else "not reproduced"
            if row["expected"] != expected:
                problems.append(
                    f"{cid}: expected {row['expected']!r}, the default reading gives {expected!r}"
                )
    return problems

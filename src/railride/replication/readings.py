"""The declared readings of the paper: every open choice a factor with levels, scanned jointly.

The paper leaves several things open (docs/errata.md, "Readings"). Each is a *factor* here,
with its *levels* in order of prior preference and the evidence for each; :data:`LEVELS` is
the one table, everything else (:data:`FACTORS`, :func:`all_readings`, the vehicle, points,
spectrum, index and speeds of a reading) is derived from it.

A *reading* is one level per factor. :func:`scan` evaluates every claim of
``data/targets/claims.csv`` (:data:`railride.replication.measures.METHODS`) in every reading of the full
factorial. The cost is kept low by the structure of the model:

* Each distinct model (vehicle variant x car-body variant) is built, gridded and its
  frequency response evaluated once (:class:`Bank`); readings that change only the points,
  the direction of travel, the spectrum, the coherence, the index or the speed grid reuse it.
* The direction of travel needs no engine change: travelling towards -x is the mirrored
  vehicle and points (x -> L - x, and Lf, Lr, Lc mirrored) travelling towards +x. For the
  paper's fore-aft symmetric car the mirrored vehicle is the vehicle itself.
* A floor point's vertical motion is ``r0 + y r1`` (``r1``: roll and torsion), so its mean
  square is a quadratic in y; the three coefficients are outputs of one contraction and any
  y (a level, or the continuous y scan) costs nothing more.
* Ride indices are linear in the two input spectra (Sv, Sc) and in the coherence mix
  (:data:`railride.track.COMPONENT_MIX`): ``ms = a I(Sv, common) + b I(Sc, common) +
  c I(Sv, diff) + d I(Sc, diff)``. The four component integrals are computed once per
  unit-amplitude spectrum shape and weighting; amplitude, cross-level convention and
  coherence model are scalings afterwards.

The shared models and responses are :class:`railride.replication.bank.Bank`; the scan, the
scores and the verdict classes are :mod:`railride.replication.scan`.

The default reading is chosen by :func:`railride.replication.selection.choose_default`
with the rule of docs/errata.md R: identification first (the readings that reproduce the
identification claims), then the fewest factors away from their preferred (first) level, then
the smallest identification error, then the order of :data:`LEVELS`. The independent claims do
not enter it.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .. import comfort
from .. import track as trk
from .._checks import ParameterError, ParameterTypeError, check_instance, check_number
from ..grid import FrequencyGrid
from ..parameters import FloorPoint, Vehicle, with_overrides
from .context import V_WORST

__all__ = [
    "DEFAULT_READING",
    "FACTORS",
    "LEVELS",
    "PIPELINE_READING",
    "RIDE_DEFINITION_OF",
    "Level",
    "Reading",
    "ReadingInputs",
    "all_readings",
    "index_weight",
    "mirrored_points",
    "mirrored_vehicle",
    "parse_reading",
    "reading_inputs",
    "reading_points",
    "reading_spectrum",
    "reading_vehicle",
]


@dataclass(frozen=True)
class Level:
    """One level of a factor: its name, the value it stands for and the evidence for it.

    Attributes
    ----------
    factor : str
        The factor (a key of :data:`FACTORS`).
    name : str
        The level's name.
    value : object
        What it stands for (a number in the factor's unit, e.g. ``y_side_m`` in m, or a tuple).
    evidence : str
        Why this level is a reading of the paper.
    """

    factor: str
    name: str
    value: Any  # a number, or a tuple of numbers (the factor says which)
    evidence: str


_FRA6 = (
    trk.fra_amplitude_si(6, "profile"),
    trk.fra_amplitude_si(6, "crosslevel"),
    *trk.FRA_BREAKS_CYC_PER_M["profile"],
    *trk.FRA_BREAKS_CYC_PER_M["crosslevel"],
)


_TABLE1 = (0.98e-8, 0.59e-8, 23.3e-3, 13.1e-2, 23.3e-3, 13.1e-2)


#: The declared readings: factor, level, value, evidence (docs/errata.md, section Readings).
#: Within a factor the first level is the preferred one (the prior of the choice rule).
LEVELS: tuple[Level, ...] = (
    Level(
        "direction",
        "leading",
        1,
        "C and E over the leading bogie and end: Sec. 4.1 says 'at the top of the front bogie' (E5)",
    ),
    Level(
        "direction",
        "trailing",
        -1,
        "C and E over the trailing bogie and end (= the literal Eq. 21 with Eq. 28's phases, E11)",
    ),
    Level(
        "y_side_m",
        "1.69",
        1.69,
        "half the series-100 body width (3.38 m): 'on the car body side wall' (Sec. 4.2, E5)",
    ),
    Level(
        "y_side_m",
        "1.1",
        1.1,
        "the secondary-spring line bs: 'closer to the placements of the passenger seats' (E5)",
    ),
    Level(
        "cross_level",
        "quartered",
        0.25,
        "Eq. 22's Zc = (Zr - Zl)/2 while FRA's cross-level is Zr - Zl: Sc = 1/4 of it (E9)",
    ),
    Level(
        "cross_level",
        "as_printed",
        1.0,
        "Eq. 31 with Ac used directly as the PSD of Zc, no factor (E9)",
    ),
    Level(
        "amplitude",
        "fra6",
        _FRA6,
        "published FRA class 6 (Av 9.525e-8, Ac 7.197e-8 m^2 cycle/m): 'The track "
        "classification 6 of the FRA is used' (Sec. 4.2, Sec. 5, Table 1's caption; E9)",
    ),
    Level(
        "amplitude",
        "table1",
        _TABLE1,
        "Table 1 as printed (Av 0.98e-8, Ac 0.59e-8): 'Using equation (21) and the parameters "
        "in Table 1' (Sec. 4.1; E9)",
    ),
    Level(
        "amplitude",
        "table1_x10",
        (10 * _TABLE1[0], 10 * _TABLE1[1], *_TABLE1[2:]),
        "Table 1 with exponent -7 (a misprint by one decade; 0.103 x FRA 6 as printed; E9)",
    ),
    Level(
        "bending_mass_ratio",
        "1",
        1.0,
        "modal mass mc: Eq. 2's shapes have int X^2 = L (E2)",
    ),
    Level(
        "bending_mass_ratio",
        "0.5",
        0.5,
        "Eq. 10's factor 2/(rho A L) taken literally (E2)",
    ),
    Level(
        "arm_b_m",
        "1.1",
        1.1,
        "Table 2's b = 2.2 m is the full spacing (like Lb, E1): arm 1.1 m (E4)",
    ),
    Level(
        "arm_b_m",
        "2.2",
        2.2,
        "Table 2's b = 2.2 m as the arm of Eqs. 8-9 and 14-17 (E4)",
    ),
    Level(
        "ride_index",
        "wb_en",
        ("Wb", "en12299", (0.4, 100.0), "sqrt"),
        "EN 12299 Wb-weighted r.m.s., 0.4-100 Hz, m/s^2: 'calculated based on the EN "
        "12299:2009 standard' (Sec. 4.3), quoted in m/s^2 (E8, E10)",
    ),
    Level(
        "ride_index",
        "wb_iso",
        ("Wb", "iso8041", (0.4, 100.0), "sqrt"),
        "the same with ISO 8041's Wb constants (E10: up to 13 % apart near 16 Hz)",
    ),
    Level(
        "ride_index",
        "wb_en_full",
        ("Wb", "en12299", None, "sqrt"),
        "EN 12299 Wb r.m.s. over the whole computed band (0.1-100 Hz), no hard band limits",
    ),
    Level(
        "ride_index",
        "rms_4_20",
        (None, None, (4.0, 20.0), "sqrt"),
        "r.m.s. of the unweighted acceleration, 4-20 Hz: 'the integral of the PSD ... for the "
        "frequency range of 4 Hz and 20 Hz' read as an r.m.s. (Sec. 4.2; E8)",
    ),
    Level(
        "ride_index",
        "ms_4_20",
        (None, None, (4.0, 20.0), "identity"),
        "the integral of the PSD over 4-20 Hz, literally ((m/s^2)^2; Sec. 4.2; E8)",
    ),
    Level(
        "speed_step_m_s",
        "1",
        1.0,
        "25-110 m/s in 1 m/s: Fig. 13's axis runs 90-396 km/h and 298.8 km/h is 83.0 m/s",
    ),
    Level(
        "speed_step_m_s",
        "0.25",
        0.25,
        "25-110 m/s in 0.25 m/s (the workflow's grid, config ride.speeds)",
    ),
)


#: Factor -> its level names, preferred first (derived from :data:`LEVELS`).
FACTORS: dict[str, tuple[str, ...]] = {}


for _lv in LEVELS:
    FACTORS.setdefault(_lv.factor, ())
    FACTORS[_lv.factor] += (_lv.name,)


_BY_KEY = {(lv.factor, lv.name): lv for lv in LEVELS}


#: The speed range of every speed-grid level (m/s); 83.0 m/s lies on both grids.
SPEED_RANGE_M_S = (25.0, 110.0)


class Reading(tuple):
    """One level name per factor, in the order of :data:`FACTORS` (a tuple with names).

    Parameters
    ----------
    values : iterable of str
        The level names in factor order; empty: the keyword levels, the rest preferred.
    **levels : str
        Factor = level name, for the factors not at their preferred (first) level.

    Raises
    ------
    railride._checks.ParameterError
        For an unknown factor or level, or the wrong number of levels (a ``ValueError``).
    """

    def __new__(cls, values: Iterable[str] = (), **levels: str):
        vals = list(values) if values else [levels.pop(f, FACTORS[f][0]) for f in FACTORS]
        if levels:
            raise ParameterError(
                f"reading: unknown factor(s) {sorted(levels)}; factors {list(FACTORS)}"
            )
        if len(vals) != len(FACTORS):
            raise ParameterError(f"reading: {len(vals)} levels given, expected {len(FACTORS)}")
        for f, v in zip(FACTORS, vals):
            if v not in FACTORS[f]:
                raise ParameterError(f"reading: {f} = {v!r}: expected one of {FACTORS[f]}")
        return super().__new__(cls, vals)

    def __getattr__(self, name):
        try:
            return self[list(FACTORS).index(name)]
        except ValueError:
            raise AttributeError(name) from None

    def value(self, factor: str) -> Any:
        """The value the reading's level of ``factor`` stands for.

        Parameters
        ----------
        factor : str
            A key of :data:`FACTORS`.

        Returns
        -------
        object
            The level's :attr:`Level.value` (in the factor's unit).
        """
        return _BY_KEY[factor, getattr(self, factor)].value

    def replace(self, **levels: str) -> Reading:
        """A copy with some factors at other levels.

        Parameters
        ----------
        **levels : str
            Factor = level name.

        Returns
        -------
        Reading
        """
        d = dict(zip(FACTORS, self))
        d.update(levels)
        return Reading(**d)

    def as_dict(self) -> dict[str, str]:
        """The reading as ``{factor: level name}``.

        Returns
        -------
        dict of str to str
        """
        return dict(zip(FACTORS, self))

    def label(self) -> str:
        """``factor=level, ...``: the reading as one line of text.

        Returns
        -------
        str
        """
        return ", ".join(f"{f}={v}" for f, v in zip(FACTORS, self))

    def departures(self) -> int:
        """Number of factors not at their preferred (first) level.

        Returns
        -------
        int
        """
        return sum(v != FACTORS[f][0] for f, v in zip(FACTORS, self))


def all_readings() -> list[Reading]:
    """The full factorial of :data:`FACTORS`, in the order of the levels.

    Returns
    -------
    list of Reading
    """
    return list(_all_readings())


@functools.cache
def _all_readings() -> tuple[Reading, ...]:
    return tuple(Reading(vals) for vals in itertools.product(*FACTORS.values()))


# ---------------------------------------------------------------------------- what a reading means
def mirrored_vehicle(vehicle: Vehicle) -> Vehicle:
    """The vehicle mirrored fore and aft (x -> L - x): the same car seen travelling towards -x.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.

    Returns
    -------
    Vehicle
    """
    L = vehicle.L
    return replace(vehicle, Lf=L - vehicle.Lr, Lr=L - vehicle.Lf, Lc=L - vehicle.Lc)


def mirrored_points(points: dict[str, FloorPoint], length_m: float) -> dict[str, FloorPoint]:
    """Floor points mirrored fore and aft (x -> L - x, y kept).

    Parameters
    ----------
    points : dict of str to FloorPoint
        The points.
    length_m : float
        Car-body length L, m.

    Returns
    -------
    dict of str to FloorPoint
    """
    return {k: replace(p, x_m=length_m - p.x_m) for k, p in points.items()}


def reading_vehicle(base: Vehicle, reading: Reading) -> Vehicle:
    """The vehicle of a reading: arms bs = bp = b, the bending modal mass, mirrored if trailing.

    Table 2's b read as a lever arm (2.2 m) puts the springs 4.4 m apart, outside the 3.38 m
    wide body (errata E4): that reading is the paper's geometry taken literally, so its vehicle
    is built outside the plausibility ranges and with a body as wide as its springs need.

    Parameters
    ----------
    base : Vehicle
        The base vehicle.
    reading : Reading
        The reading.

    Returns
    -------
    Vehicle

    Raises
    ------
    railride._checks.ParameterTypeError
        For a ``base`` or ``reading`` of the wrong type.
    """
    check_instance("base", base, Vehicle, "a railride.parameters.Vehicle (load_vehicle)")
    check_instance(
        "reading", reading, Reading, "a Reading (e.g. DEFAULT_READING, or parse_reading('default'))"
    )
    b = float(reading.value("arm_b_m"))
    changes = {"bs": b, "bp": b, "bending_mass_ratio": float(reading.value("bending_mass_ratio"))}
    if b > 0.5 * base.width:
        base = base.with_(plausibility=False)
        changes["width"] = 2.0 * b
    v = with_overrides(base, changes)
    return mirrored_vehicle(v) if reading.direction == "trailing" else v


def reading_points(
    base: dict[str, FloorPoint], vehicle_length_m: float, reading: Reading
) -> dict[str, FloorPoint]:
    """The points of a reading.

    Side-wall points (y != 0) at the reading's |y|, mirrored if trailing (then C and E lie
    over the bogie and the end that trail).

    Parameters
    ----------
    base : dict of str to FloorPoint
        The base points.
    vehicle_length_m : float
        Car-body length, m.
    reading : Reading
        The reading.

    Returns
    -------
    dict of str to FloorPoint

    Raises
    ------
    railride._checks.ParameterError
        For arguments of the wrong type (a ``ParameterTypeError``) or a length <= 0.
    """
    check_instance("base", base, dict, "a dict of str to FloorPoint (load_points)")
    for name, p in base.items():
        check_instance(f"base[{name!r}]", p, FloorPoint, "a railride.parameters.FloorPoint")
    check_number("vehicle_length_m", vehicle_length_m, 0.0, unit="m", open_lo=True)
    check_instance(
        "reading", reading, Reading, "a Reading (e.g. DEFAULT_READING, or parse_reading('default'))"
    )
    y = float(reading.value("y_side_m"))
    pts = {k: replace(p, y_m=math.copysign(y, p.y_m)) if p.y_m != 0 else p for k, p in base.items()}
    return mirrored_points(pts, vehicle_length_m) if reading.direction == "trailing" else pts


def reading_spectrum(reading: Reading) -> trk.TrackSpectrum:
    """The track spectrum of a reading (amplitude and cross-level convention).

    Parameters
    ----------
    reading : Reading
        The reading.

    Returns
    -------
    TrackSpectrum
    """
    return _spectrum(reading.amplitude, reading.cross_level)


def _spectrum(amplitude: str, cross_level: str, unit: bool = False) -> trk.TrackSpectrum:
    av, ac, p1v, p2v, p1c, p2c = _BY_KEY["amplitude", amplitude].value
    fac = _BY_KEY["cross_level", cross_level].value
    if unit:
        av, ac, fac = 1.0, 1.0, 1.0
    return trk.six_parameter(
        f"{amplitude}_{cross_level}" if not unit else f"unit_{p2v:g}",
        av,
        ac,
        p1v,
        p2v,
        p1c,
        p2c,
        cross_level_factor=fac,
        source=f"declared reading: amplitude {amplitude}, cross-level {cross_level}",
    )


def _shapes() -> list[tuple]:
    """Distinct spectrum shapes (break frequencies) among the amplitude levels."""
    out: list[tuple] = []
    for name in FACTORS["amplitude"]:
        br = tuple(_BY_KEY["amplitude", name].value[2:])
        if br not in out:
            out.append(br)
    return out


def _weight_array(spec, grid) -> np.ndarray:
    name, variant, band = spec
    f = grid.f_hz
    lo, hi = band if band is not None else grid.band_hz
    w = ((f >= lo) & (f <= hi)).astype(float)
    if name is not None:
        w = w * np.abs(comfort.weighting(name, f, variant=variant)) ** 2
    return w


# ---------------------------------------------------------------------------- the local contraction
def _amplitudes(reading: Reading) -> tuple[int, float, float]:
    """(shape index, factor on the unit Sv, factor on the unit Sc) of a reading's spectrum."""
    av, ac, *breaks = reading.value("amplitude")
    shapes = _shapes()
    return shapes.index(tuple(breaks)), av, ac * reading.value("cross_level")


def index_weight(index: str, grid: FrequencyGrid) -> np.ndarray:
    """``|W(f)|^2`` times the band indicator of an index level on a grid's nodes.

    Parameters
    ----------
    index : str
        A level of the ``ride_index`` factor.
    grid : FrequencyGrid
        The grid.

    Returns
    -------
    ndarray
        The weight at the grid's nodes (dimensionless; the quadrature weights not included).
    """
    return _weight_array(_BY_KEY["ride_index", index].value[:3], grid)


def _speeds(step: float) -> np.ndarray:
    lo, hi = SPEED_RANGE_M_S
    n = round((hi - lo) / step) + 1
    return np.union1d(lo + step * np.arange(n), [V_WORST])


# ---------------------------------------------------------------------------- the chosen reading
#: The default reading: :func:`railride.replication.selection.choose_default` on the full scan
#: of every claim of data/targets/claims.csv (identification first: inside the readings that
#: reproduce the identification claims, the fewest departures from the preferred levels, then
#: the smallest identification error). The workflow's ``validation`` rule recomputes it and stops
#: if it differs, so that this constant, the claims' ``expected`` and ``verdict`` columns and the
#: tests cannot drift from the scan. It is every preferred level on the paper's 1 m/s grid.
DEFAULT_READING = Reading()


#: The reading of the pipeline's inputs (config/config.yaml, data/vehicles/): every factor at
#: its preferred level except the speed grid, 0.25 m/s.
PIPELINE_READING = Reading(speed_step_m_s="0.25")


#: The definition of :data:`railride.ride.DEFINITIONS` that computes each ``ride_index`` level
#: (same band, weighting, constants and transform; a test checks it): the index the figures use
#: when the workflow runs at a reading (config ``reading``).
RIDE_DEFINITION_OF: dict[str, str] = {
    "wb_en": "wb_rms",
    "wb_iso": "wb_rms_iso",
    "wb_en_full": "wb_rms_full",
    "rms_4_20": "band_rms_4_20",
    "ms_4_20": "band_ms_4_20",
}


def parse_reading(spec: object, key: str = "reading") -> Reading | None:
    """A reading from its configuration: None, ``"default"``, ``"pipeline"`` or levels by factor.

    Parameters
    ----------
    spec : None, str or mapping of str to str
        None: no reading (the configured files as they are). ``"default"``:
        :data:`DEFAULT_READING`; ``"pipeline"``: :data:`PIPELINE_READING`. A mapping
        ``{factor: level name}`` (levels as in :data:`FACTORS`; a number such as ``1.1`` is
        taken as its text): those factors at those levels, every other factor at its level in
        :data:`PIPELINE_READING`.
    key : str
        The name of the setting, for the messages (e.g. ``"reading"``).

    Returns
    -------
    Reading or None

    Raises
    ------
    railride._checks.ParameterError
        (a ``ValueError``) For an unknown word, factor or level (the message names ``key``, the factor, the value
        and the valid choices).
    railride._checks.ParameterTypeError
        (a ``TypeError``) If ``spec`` is neither None, a string nor a mapping, or a level is not a string or number.
    """
    if spec is None:
        return None
    if isinstance(spec, str):
        named = {"default": DEFAULT_READING, "pipeline": PIPELINE_READING}
        if spec not in named:
            raise ParameterError(
                f"{key} = {spec!r}: expected 'default', 'pipeline' or a mapping of factors "
                f"({', '.join(FACTORS)}) to levels"
            )
        return named[spec]
    if not isinstance(spec, dict):
        raise ParameterTypeError(
            f"{key} = {spec!r}: expected null, 'default', 'pipeline' or a mapping of factors to "
            f"levels, not {type(spec).__name__}"
        )
    levels = PIPELINE_READING.as_dict()
    for factor, level in spec.items():
        if factor not in FACTORS:
            raise ParameterError(
                f"{key}.{factor}: unknown factor; expected one of {', '.join(FACTORS)}"
            )
        if isinstance(level, bool) or not isinstance(level, (str, int, float)):
            raise ParameterTypeError(
                f"{key}.{factor} = {level!r}: expected a level name, one of {FACTORS[factor]}"
            )
        text = level if isinstance(level, str) else f"{level:g}"
        if text not in FACTORS[factor]:
            raise ParameterError(
                f"{key}.{factor} = {level!r}: expected one of {', '.join(FACTORS[factor])}"
            )
        levels[factor] = text
    return Reading(**levels)


@dataclass(frozen=True)
class ReadingInputs:
    """What a computation at a reading takes in place of the configured inputs.

    Attributes
    ----------
    vehicle : Vehicle
        The reading's vehicle (:func:`reading_vehicle`).
    points : dict of str to FloorPoint
        The reading's floor points (:func:`reading_points`).
    spectrum : TrackSpectrum
        The reading's track spectrum (:func:`reading_spectrum`).
    ride_index : str
        The key of :data:`railride.ride.DEFINITIONS` of the reading's index
        (:data:`RIDE_DEFINITION_OF`).
    speed_step_m_s : float
        The reading's speed step, m/s.
    """

    vehicle: Vehicle
    points: dict
    spectrum: trk.TrackSpectrum
    ride_index: str
    speed_step_m_s: float


def reading_inputs(
    reading: Reading, vehicle: Vehicle, points: dict[str, FloorPoint]
) -> ReadingInputs:
    """The vehicle, points, spectrum, ride index and speed step of a reading.

    The readings are readings of the paper's Table 2, Table 1 and Fig. 6: applied to another
    car, the arm and modal-mass levels replace that car's own values.

    Parameters
    ----------
    reading : Reading
        The reading.
    vehicle : Vehicle
        The base vehicle (e.g. the shipped series-100 car).
    points : dict of str to FloorPoint
        The base floor points.

    Returns
    -------
    ReadingInputs
    """
    name = reading.ride_index
    return ReadingInputs(
        reading_vehicle(vehicle, reading),
        reading_points(points, vehicle.L, reading),
        reading_spectrum(reading),
        RIDE_DEFINITION_OF[name],
        float(reading.value("speed_step_m_s")),
    )

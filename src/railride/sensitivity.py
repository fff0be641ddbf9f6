"""Global sensitivity: first-order and total Sobol indices of the ride index at the worst point.

The design follows Saltelli et al. (2010), as :func:`scipy.stats.sobol_indices` does: a
scrambled Sobol sequence (:class:`scipy.stats.qmc.Sobol`) of ``2 d`` dimensions gives two
independent ``n x d`` matrices A and B; ``AB_i`` is A with column i taken from B. The
``n (d + 2)`` scenarios (rows of :func:`design`) are independent, so a large study is split
into shards (:func:`shard`) that run as separate jobs (``workflow/rules/studies.smk``); the
aggregate step hands the evaluations to :func:`scipy.stats.sobol_indices` as its ``func``
dictionary and bootstraps confidence intervals (:func:`indices`).

Each parameter is uniform on a declared range (``config/studies/sensitivity.yaml``: name as
for ``--set``, low, high, and the source of the range).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import budget
from ._checks import ParameterError
from ._checks import parse_speeds_kmh as _parse_speeds

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "ISHIGAMI",
    "ParameterRange",
    "SensitivitySheet",
    "design",
    "indices",
    "ishigami",
    "load_sheet",
    "parse_ranges",
    "shard",
    "study_estimate",
]

#: CPU seconds per scenario of a sensitivity shard at 3 speeds (the worst of 6 points): 11 ms
#: measured (benchmarks/README.md, 14,336 scenarios in 154-160 s), with a margin.
S_PER_SCENARIO = 0.015


def study_estimate(n: int, d: int, n_resamples: int, n_speeds: int = 3) -> tuple[float, float]:
    """Memory (bytes) and CPU time (s) of a Saltelli study of ``n (d + 2)`` scenarios.

    Parameters
    ----------
    n : int
        Base sample size.
    d : int
        Parameters.
    n_resamples : int
        Bootstrap resamples of :func:`indices`.
    n_speeds : int
        Speeds per scenario.

    Returns
    -------
    (float, float)
        Bytes (the design table, its results and the bootstrap's resampled indices) and
        seconds of CPU (:data:`S_PER_SCENARIO`; the shards share it between cores).
    """
    scenarios = n * (d + 2)
    nbytes = scenarios * (8.0 * (d + 3) + 80.0) + 16.0 * n * n_resamples
    return nbytes, S_PER_SCENARIO * scenarios * n_speeds / 3.0


#: Closed-form Sobol indices of the Ishigami function, a = 7, b = 0.1 (Ishigami & Homma 1990;
#: Saltelli et al., Global Sensitivity Analysis: The Primer, 2008): (S1, ST) per input.
ISHIGAMI = {
    "S1": (0.3139, 0.4424, 0.0),
    "ST": (0.5576, 0.4424, 0.2437),
}


def ishigami(x: np.ndarray, a: float = 7.0, b: float = 0.1) -> np.ndarray:
    """Ishigami test function (a closed-form oracle of the Sobol indices).

    Parameters
    ----------
    x : ndarray (3, n)
        Inputs, dimensionless, uniform on (-pi, pi).
    a, b : float
        The function's constants (dimensionless).

    Returns
    -------
    ndarray (n,)
        ``sin x1 + a sin^2 x2 + b x3^4 sin x1``.
    """
    x = np.asarray(x, dtype=float)
    return np.sin(x[0]) + a * np.sin(x[1]) ** 2 + b * x[2] ** 4 * np.sin(x[0])


@dataclass(frozen=True)
class ParameterRange:
    """A parameter varied uniformly on ``[low, high]``, with its source.

    Parameters
    ----------
    name : str
        A ``--set`` name (:func:`railride.parameters.with_overrides`), e.g. ``"ks"``.
    low, high : float
        The range, in the parameter's SI unit (:data:`railride.parameters.PARAMETER_SPEC`).
    source : str
        Where the range comes from.

    Raises
    ------
    ValueError
        Unless low and high are finite numbers with low < high.
    """

    name: str
    low: float
    high: float
    source: str = ""

    def __post_init__(self) -> None:
        ok = all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in (self.low, self.high)
        )
        if not ok or not self.low < self.high:
            raise ValueError(
                f"parameter {self.name!r}: low, high = {self.low!r}, {self.high!r}: expected "
                "finite numbers with low < high"
            )


def parse_ranges(items: Sequence[Mapping]) -> tuple[ParameterRange, ...]:
    """Ranges from a list of mappings ``{name, low, high, source}`` (the sheet's ``parameters``).

    Parameters
    ----------
    items : sequence of mapping
        One mapping per parameter (low and high in SI units).

    Returns
    -------
    tuple of ParameterRange

    Raises
    ------
    ValueError
        For an empty list, a mapping with missing or unknown keys, or a name given twice.
    """
    if not isinstance(items, (list, tuple)) or not items:
        raise ValueError(f"parameters = {items!r}: expected a non-empty list of ranges")
    out, seen = [], set()
    for i, item in enumerate(items):
        if not isinstance(item, Mapping) or not {"name", "low", "high"} <= set(item):
            raise ValueError(f"parameters[{i}] = {item!r}: expected keys name, low, high, source")
        extra = set(item) - {"name", "low", "high", "source"}
        if extra:
            raise ValueError(
                f"parameters[{i}]: key {min(extra)!r}: expected name, low, high, source"
            )
        name = str(item["name"])
        if name in seen:
            raise ValueError(f"parameters[{i}]: name = {name!r}: each parameter once")
        seen.add(name)
        out.append(ParameterRange(name, item["low"], item["high"], str(item.get("source", ""))))
    return tuple(out)


@dataclass(frozen=True)
class SensitivitySheet:
    """A sensitivity study's settings (``config/studies/sensitivity.yaml``).

    Attributes
    ----------
    n, seed, shards : int
        Base sample (power of 2), scrambling seed, number of shard jobs.
    speeds_kmh : tuple of float
        Speeds whose worst-point index is analysed, km/h.
    coherence : str
        Rail coherence model.
    point_names : tuple of str
        Candidate worst points.
    definition : str
        Ride index (:data:`railride.ride.DEFINITIONS`).
    confidence : float
        Level of the bootstrap intervals, a probability in (0, 1).
    n_resamples : int
        Bootstrap resamples.
    grid : tuple of (str, float)
        :func:`railride.grid.peak_grid` options.
    parameters : tuple of ParameterRange
        The varied parameters.
    description : str
        Free text.
    files : tuple of (str, str)
        The sheet's own input files, ``(key, path)`` for ``vehicle``, ``modes``, ``points``,
        ``equipment`` (paths relative to the repository root); empty: the pipeline's vehicle.
    """

    n: int
    seed: int
    shards: int
    speeds_kmh: tuple[float, ...]
    coherence: str
    point_names: tuple[str, ...]
    definition: str
    confidence: float
    n_resamples: int
    grid: tuple[tuple[str, float], ...]
    parameters: tuple[ParameterRange, ...]
    description: str = ""
    files: tuple[tuple[str, str], ...] = ()

    @property
    def names(self) -> list[str]:
        """The parameters' names, in design order."""
        return [p.name for p in self.parameters]

    @property
    def size(self) -> int:
        """Number of scenarios, n (d + 2)."""
        return self.n * (len(self.parameters) + 2)


_SHEET_KEYS = {
    "description": str,
    "n": int,
    "seed": int,
    "shards": int,
    "speeds_kmh": list,
    "coherence": str,
    "point_names": list,
    "definition": str,
    "confidence": float,
    "n_resamples": int,
    "grid": dict,
    "parameters": list,
    "vehicle": str,
    "modes": str,
    "points": str,
    "equipment": str,
}
#: Optional keys of the sheet: its own car (any car body: a mode set, equipment).
_FILE_KEYS = ("vehicle", "modes", "points", "equipment")


def load_sheet(path: str | os.PathLike[str]) -> SensitivitySheet:
    """Read and validate a sensitivity sheet (YAML); errors name the file and the key.

    Parameters
    ----------
    path : str or Path
        The YAML file.

    Returns
    -------
    SensitivitySheet

    Raises
    ------
    ValueError
        For a missing file, unknown or missing keys, or a value of the wrong type or range.
    """
    from pathlib import Path

    import yaml

    from .ride import DEFINITIONS
    from .track import COHERENCE_MODELS

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"sensitivity sheet {str(path)!r}: file not found")
    data = yaml.safe_load(path.read_text())
    where = f"sensitivity sheet {str(path)!r}"
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: expected a mapping of {sorted(_SHEET_KEYS)}")  # noqa: TRY004
    unknown = sorted(set(data) - set(_SHEET_KEYS))
    missing = sorted(set(_SHEET_KEYS) - set(data) - {"description", "grid", *_FILE_KEYS})
    if unknown or missing:
        raise ValueError(f"{where}: unknown keys {unknown}, missing keys {missing}")
    for key, kind in _SHEET_KEYS.items():
        value = data.get(key)
        if value is None:
            continue
        ok = isinstance(value, kind) and not isinstance(value, bool)
        if kind is float:
            ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not ok:
            raise ValueError(f"{where}: {key} = {value!r}: expected a {kind.__name__}")
    _check_n(data["n"])
    if data["shards"] < 1 or data["shards"] > data["n"]:
        raise ValueError(f"{where}: shards = {data['shards']!r}: expected 1 <= shards <= n")
    if data["coherence"] not in COHERENCE_MODELS:
        raise ValueError(
            f"{where}: coherence = {data['coherence']!r}: expected one of {COHERENCE_MODELS}"
        )
    if data["definition"] not in DEFINITIONS:
        raise ValueError(
            f"{where}: definition = {data['definition']!r}: expected one of {sorted(DEFINITIONS)}"
        )
    speeds = data["speeds_kmh"]
    try:
        speeds = _parse_speeds(speeds, "speeds_kmh") if isinstance(speeds, list) else None
    except ParameterError as exc:
        raise ParameterError(f"{where}: {exc}") from None
    if speeds is None:
        raise ParameterError(f"{where}: speeds_kmh = {data['speeds_kmh']!r}: expected a list")
    if not 0 < data["confidence"] < 1 or data["n_resamples"] < 10:
        raise ValueError(
            f"{where}: confidence = {data['confidence']!r}, n_resamples = {data['n_resamples']!r}: "
            "expected 0 < confidence < 1 and n_resamples >= 10"
        )
    try:
        ranges = parse_ranges(data["parameters"])
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    nbytes, seconds = study_estimate(data["n"], len(ranges), data["n_resamples"], len(speeds))
    budget.check(
        f"{where}: n = {data['n']}",
        nbytes,
        seconds,
        f"{data['n'] * (len(ranges) + 2)} scenarios, {data['n_resamples']} resamples",
    )
    return SensitivitySheet(
        n=data["n"],
        seed=data["seed"],
        shards=data["shards"],
        speeds_kmh=tuple(float(v) for v in speeds),
        coherence=data["coherence"],
        point_names=tuple(str(p) for p in data["point_names"]),
        definition=data["definition"],
        confidence=float(data["confidence"]),
        n_resamples=data["n_resamples"],
        grid=tuple(sorted((data.get("grid") or {}).items())),
        parameters=ranges,
        description=str(data.get("description", "")),
        files=_sheet_files(data, where),
    )


def _sheet_files(data: Mapping, where: str) -> tuple[tuple[str, str], ...]:
    """The sheet's own vehicle files; modes and points default to the files beside the
    vehicle (``<stem>_modes.csv``, ``<stem>_points.csv``), as everywhere else."""
    given = {k: data[k] for k in _FILE_KEYS if data.get(k) is not None}
    if not given:
        return ()
    if "vehicle" not in given:
        raise ValueError(f"{where}: {sorted(given)} given without vehicle: give the vehicle too")
    stem = given["vehicle"].rsplit(".", 1)[0]
    given.setdefault("modes", f"{stem}_modes.csv")
    given.setdefault("points", f"{stem}_points.csv")
    return tuple((k, given[k]) for k in _FILE_KEYS if k in given)


def _check_n(n: int) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2 or n & (n - 1):
        raise ValueError(f"n = {n!r}: expected a power of 2 >= 2 (balance of Sobol points)")
    return int(n)


def design(ranges: Sequence[ParameterRange], n: int, seed: int = 0) -> pd.DataFrame:
    """The ``n (d + 2)`` scenarios of a Saltelli design.

    Parameters
    ----------
    ranges : sequence of ParameterRange
        The d parameters.
    n : int
        Base sample size, a power of 2.
    seed : int
        Seed of the scrambling (the design is reproducible).

    Returns
    -------
    DataFrame
        ``scenario`` (``A.0``, ``B.0``, ``AB<i>.0``, ...), ``block`` (``A``, ``B``,
        ``AB<i>``: column i from B), ``sample`` (0..n-1) and one column per parameter (SI).

    Raises
    ------
    ValueError
        For ``n`` not a power of 2 or no parameter.
    """
    from scipy.stats import qmc

    n = _check_n(n)
    d = len(ranges)
    if d < 1:
        raise ValueError("ranges: expected at least one parameter")
    budget.check(f"n = {n}", study_estimate(n, d, 0)[0], 0.0, f"{n * (d + 2)} scenarios")
    u = qmc.Sobol(d=2 * d, scramble=True, seed=seed, bits=64).random(n)
    low = np.array([r.low for r in ranges])
    high = np.array([r.high for r in ranges])
    a = low + u[:, :d] * (high - low)
    b = low + u[:, d:] * (high - low)
    blocks = [("A", a), ("B", b)]
    for i in range(d):
        ab = a.copy()
        ab[:, i] = b[:, i]
        blocks.append((f"AB{i}", ab))
    frames = []
    for label, values in blocks:
        import pandas as pd  # here: loading and checking a sheet needs no pandas

        f = pd.DataFrame(values, columns=[r.name for r in ranges])
        f.insert(0, "sample", np.arange(n))
        f.insert(0, "block", label)
        f.insert(0, "scenario", [f"{label}.{k}" for k in range(n)])
        frames.append(f)
    return pd.concat(frames, ignore_index=True)


def shard(table: pd.DataFrame, k: int, shards: int) -> pd.DataFrame:
    """Rows of shard ``k`` of ``shards`` (contiguous, sizes differing by at most one).

    Parameters
    ----------
    table : DataFrame
        The design (:func:`design`).
    k : int
        The shard, 0 <= k < shards.
    shards : int
        Number of shards, >= 1.

    Returns
    -------
    DataFrame
        The shard's rows.

    Raises
    ------
    ValueError
        For a bad ``k`` or ``shards``.
    """
    if not (isinstance(shards, int) and shards >= 1 and isinstance(k, int) and 0 <= k < shards):
        raise ValueError(f"shard k = {k!r} of {shards!r}: expected 0 <= k < shards, shards >= 1")
    edges = np.linspace(0, len(table), shards + 1).round().astype(int)
    return table.iloc[edges[k] : edges[k + 1]]


def _saltelli_2010(f_a, f_b, f_ab) -> tuple[np.ndarray, np.ndarray]:
    """First-order and total indices (s, d) from the A, B (s, n) and AB_i (d, s, n) values.

    The estimators of Saltelli et al. (2010), Table 2 (b) and (f), of the values less the mean
    of A and B (Sobol' & Levitan 1999: it reduces the first-order estimator's variance),
    normalised by the variance of A and B together: scipy.stats.sobol_indices' default.
    """
    mean = np.mean(np.stack([f_a, f_b]), axis=(0, -1))[:, None]
    f_a, f_b, f_ab = f_a - mean, f_b - mean, f_ab - mean
    var = np.var(np.stack([f_a, f_b]), axis=(0, -1))
    first = np.mean(f_b * (f_ab - f_a), axis=-1) / var
    total = 0.5 * np.mean((f_a - f_ab) ** 2, axis=-1) / var
    return first.T, total.T


def indices(
    table: pd.DataFrame,
    values: np.ndarray,
    parameters: Sequence[str],
    confidence: float = 0.95,
    n_resamples: int = 999,
    seed: int = 0,
) -> pd.DataFrame:
    """First-order and total Sobol indices with bootstrap confidence intervals.

    Parameters
    ----------
    table : DataFrame
        The design (:func:`design`), in any row order.
    values : ndarray (n_rows, s)
        The s outputs of each row of ``table`` (e.g. the ride index at the worst point at s
        speeds).
    parameters : sequence of str
        The design's parameters, in design order.
    confidence : float
        Level of the BCa bootstrap intervals, a probability in (0, 1)
        (:meth:`scipy.stats.SobolResult.bootstrap`).
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the bootstrap's resampling (the same seed, the same intervals: reruns are
        byte-identical).

    Returns
    -------
    DataFrame
        ``output, parameter, first_order, first_low, first_high, total_order, total_low,
        total_high, n`` (``output``: the column of ``values``).

    Raises
    ------
    ValueError
        If ``values`` does not have one finite row per design row, or the table is not a whole
        design (each block and sample once).
    """
    from scipy.stats import bootstrap, sobol_indices

    values = np.asarray(values, dtype=float)
    if values.ndim == 1:
        values = values[:, None]
    if values.shape[0] != len(table):
        raise ValueError(f"values: {values.shape[0]} rows for a design of {len(table)} rows")
    if not np.all(np.isfinite(values)):
        raise ValueError("values: expected finite evaluations for every design row")
    d = len(parameters)
    n = int((table["block"] == "A").sum())
    order = {"A": 0, "B": 1, **{f"AB{i}": 2 + i for i in range(d)}}
    if set(table["block"]) != set(order) or len(table) != n * (d + 2):
        raise ValueError(
            f"table: blocks {sorted(set(table['block']))} with {len(table)} rows; expected "
            f"{sorted(order)} with n (d + 2) = {n * (d + 2)} rows"
        )
    pos = table["block"].map(order).to_numpy() * n + table["sample"].to_numpy()
    if sorted(pos) != list(range(len(table))):
        raise ValueError("table: expected each (block, sample) exactly once")
    full = np.empty_like(values)
    full[pos] = values
    s = values.shape[1]
    f = full.reshape(d + 2, n, s).transpose(0, 2, 1)  # (block, output, sample)
    res = sobol_indices(func={"f_A": f[0], "f_B": f[1], "f_AB": f[2:]}, n=n)
    # scipy's SobolResult.bootstrap draws from an unseeded generator (its intervals change
    # from run to run); the same BCa bootstrap over the samples, with a seeded generator:
    ci = bootstrap(
        [np.arange(n)],
        lambda idx: np.stack(_saltelli_2010(f[0][:, idx], f[1][:, idx], f[2:][..., idx])),
        n_resamples=n_resamples,
        confidence_level=confidence,
        method="BCa",
        vectorized=False,
        rng=np.random.default_rng(seed),
    ).confidence_interval
    first = np.atleast_2d(res.first_order).reshape(s, d)
    total = np.atleast_2d(res.total_order).reshape(s, d)
    fl, tl = np.reshape(ci.low, (2, s, d))
    fh, th = np.reshape(ci.high, (2, s, d))
    rows = []
    for o in range(s):
        for i, name in enumerate(parameters):
            rows.append(
                (o, name, first[o, i], fl[o, i], fh[o, i], total[o, i], tl[o, i], th[o, i], n)
            )
    import pandas as pd  # here: loading and checking a sheet needs no pandas

    return pd.DataFrame(
        rows,
        columns=[
            "output",
            "parameter",
            "first_order",
            "first_low",
            "first_high",
            "total_order",
            "total_low",
            "total_high",
            "n",
        ],
    )

"""Design studies: scenario sheets (parse, validate), and their evaluation.

A study is a tracked YAML sheet (``config/studies/<name>.yaml``)::

    description: secondary damping variants
    defaults:                      # every key optional; each scenario may change any of them
      vehicle: data/vehicles/shinkansen100.csv
      modes: data/vehicles/shinkansen100_modes.csv     # default <vehicle>_modes.csv; or a
                                                       # mode set (UFF .unv, mode-set CSV)
      equipment: data/vehicles/fe_car_equipment.csv    # optional: bodies under the floor
      points: data/vehicles/shinkansen100_points.csv   # default <vehicle>_points.csv
      point_names: [A, B, C, D, E, F]                  # default every point of the file
      spectrum: fra6               # railride.track.SPECTRUM_NAMES or a CSV path
      coherence: [partial]         # or "all"
      speeds_kmh: "90:396:2"       # first:last:step, or a list, km/h
      definition: wb_rms           # railride.ride.DEFINITIONS
      body: flexible               # railride.model.VARIANTS
    grid: {}                       # railride.grid.peak_grid options for every scenario
                                   # (default: the replication's; a coarser grid must be shown
                                   # to stay within 1e-6, benchmarks/README.md)
    scenarios:                     # one row per scenario
      - {scenario: nominal}
      - {scenario: cs_half, set: {cs: 11275.0}}      # the names of `railride ... --set`, SI
      - {scenario: wide, move: {F.y_m: 1.5}}          # floor-point coordinates, m

Overrides use exactly the names and validation of ``--set``
(:func:`railride.parameters.with_overrides`), point moves those of
:func:`railride.parameters.moved_points`. :func:`load_study` checks every scenario, loading
its files, and names the study, the scenario and the key of the first problem.

Evaluation: :func:`evaluate_scenario` gives the tidy ride index against speed at the points
(:func:`railride.ride.ride_sweep`); :func:`worst_by_speed` and :func:`summarise` compare the
scenarios. :class:`Evaluator` is the lean path for thousands of designs (sensitivity studies):
the ride index at the worst of the points, straight from the engine's arrays.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from . import track as trk
from ._checks import parse_speeds_kmh as _parse_speeds
from .model import VARIANTS, Model, build_variant
from .parameters import (
    FloorPoint,
    ParameterError,
    Vehicle,
    load_points,
    load_vehicle,
    moved_points,
    with_overrides,
)
from .response import band_integrals_by_coherence, wheel_transfer
from .ride import DEFINITIONS, PAPER_DEFINITION, ride_grid, ride_index_weight, ride_sweep
from .units import KMH_PER_M_S

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "DEFAULTS",
    "Evaluator",
    "Scenario",
    "Study",
    "StudyError",
    "evaluate_scenario",
    "load_study",
    "parse_speeds_kmh",
    "parse_study",
    "summarise",
    "worst_by_speed",
]


class StudyError(ParameterError):
    """A study sheet is malformed or one of its scenarios is invalid (a
    :class:`railride._checks.ParameterError`)."""


#: Values of a scenario's keys when neither the sheet's defaults nor the scenario give them.
DEFAULTS: dict[str, object] = {
    "vehicle": "data/vehicles/shinkansen100.csv",
    "modes": None,
    "equipment": None,
    "points": None,
    "point_names": None,
    "spectrum": "fra6",
    "coherence": ["partial"],
    "speeds_kmh": "90:396:2",
    "definition": PAPER_DEFINITION,
    "body": "flexible",
    "set": {},
    "move": {},
}
_SCENARIO_KEYS = ("scenario", *DEFAULTS)
_STUDY_KEYS = ("description", "defaults", "grid", "scenarios")
_GRID_KEYS = ("max_panel_hz", "relative_panel", "order", "refine", "zeta_limit")
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


def _fail(where: str, key: str, value: object, expected: str) -> StudyError:
    return StudyError(f"{where}: {key} = {value!r}: expected {expected}")


def parse_speeds_kmh(
    value: str | float | Sequence[float], where: str = "speeds_kmh"
) -> tuple[float, ...]:
    """Speeds from ``"first:last:step"`` (last included when on the step) or a list.

    The one parser of :func:`railride._checks.parse_speeds_kmh` (the CLI's and the
    workflow's), with the sheet's place in the message.

    Parameters
    ----------
    value : str, float or sequence of float
        ``"first:last:step"`` in km/h, one speed or a list of speeds, km/h
        (0 < v <= :data:`railride._checks.MAX_SPEED_KMH`).
    where : str
        What is being parsed, for the message.

    Returns
    -------
    tuple of float
        The speeds, km/h.

    Raises
    ------
    StudyError
        For anything else (the message says what is expected).
    """
    try:
        speeds = _parse_speeds(value, "speeds_kmh")
    except ParameterError as exc:
        raise StudyError(f"{where}: {exc}") from None
    return tuple(float(v) for v in speeds)


def _coherences(value, where: str) -> tuple[str, ...]:
    if value == "all":
        return trk.COHERENCE_MODELS
    items = [value] if isinstance(value, str) else value
    if (
        not isinstance(items, (list, tuple))
        or not items
        or any(c not in trk.COHERENCE_MODELS for c in items)
    ):
        raise _fail(where, "coherence", value, f"'all' or a list from {trk.COHERENCE_MODELS}")
    return tuple(dict.fromkeys(items))


@dataclass(frozen=True)
class Scenario:
    """One row of a study sheet, with every key resolved (paths relative to the repository).

    Attributes
    ----------
    study, name : str
        File-safe names (``results/studies/<study>/<name>/``).
    vehicle, modes, points : str
        Vehicle, mode and floor-point CSV files.
    point_names : tuple of str
        Floor points evaluated.
    spectrum : str
        Track spectrum name or CSV path.
    coherence : tuple of str
        Rail coherence models.
    speeds_kmh : tuple of float
        Speeds, km/h.
    definition, body : str
        Ride index (:data:`railride.ride.DEFINITIONS`), car-body variant
        (:data:`railride.model.VARIANTS`).
    overrides : tuple of (str, float)
        ``--set`` changes, SI units.
    moves : tuple of (str, float)
        Floor-point coordinate changes ``<point>.x_m`` / ``<point>.y_m``, m.
    grid : tuple of (str, float)
        :func:`railride.grid.peak_grid` options of the study.
    equipment : str
        Under-floor equipment CSV, or ``""`` for none.
    """

    study: str
    name: str
    vehicle: str
    modes: str
    points: str
    point_names: tuple[str, ...]
    spectrum: str
    coherence: tuple[str, ...]
    speeds_kmh: tuple[float, ...]
    definition: str
    body: str
    overrides: tuple[tuple[str, float], ...] = ()
    moves: tuple[tuple[str, float], ...] = ()
    grid: tuple[tuple[str, float], ...] = ()
    equipment: str = ""

    @property
    def files(self) -> list[str]:
        """The tracked input files this scenario reads (a change reruns it)."""
        out = [self.vehicle, self.modes, self.points]
        if self.equipment:
            out.append(self.equipment)
        if self.spectrum.lower().endswith(".csv"):
            out.append(self.spectrum)
        return out

    @property
    def speeds_m_s(self) -> np.ndarray:
        """The speeds, m/s (from :attr:`speeds_kmh`, km/h)."""
        return np.asarray(self.speeds_kmh) / KMH_PER_M_S

    def load(self, root: str | Path = ".") -> tuple[Model, tuple, dict, trk.TrackSpectrum]:
        """The model, its floor-motion parts, the chosen points and the spectrum.

        Parameters
        ----------
        root : str or Path
            Folder the scenario's file paths are relative to.

        Returns
        -------
        (Model, tuple of str, dict of str to FloorPoint, TrackSpectrum)

        Raises
        ------
        StudyError
            Naming the study, scenario and the problem (a bad file, override or point).
        """
        root = Path(root)
        where = f"study {self.study!r}, scenario {self.name!r}"
        try:
            vehicle = load_vehicle(
                root / self.vehicle,
                root / self.modes,
                equipment=root / self.equipment if self.equipment else None,
            )
            vehicle = with_overrides(vehicle, dict(self.overrides))
            model, parts = build_variant(vehicle, self.body)
            _check_modes_used(model, self.overrides)
            named = load_points(root / self.points, vehicle)
            chosen = self.point_names or tuple(named)
            missing = [p for p in chosen if p not in named]
            if missing:
                raise ValueError(f"point_names {missing}: not in {self.points} ({sorted(named)})")
            named = moved_points(named, dict(self.moves), vehicle)
            points = {p: named[p] for p in chosen}
            spectrum_name = self.spectrum
            if spectrum_name.lower().endswith(".csv"):
                spectrum_name = str(root / spectrum_name)
            spectrum = trk.by_name(spectrum_name)
        except (ParameterError, ValueError) as exc:
            raise StudyError(f"{where}: {exc}") from None
        return model, parts, points, spectrum


def _check_modes_used(model: Model, overrides) -> None:
    for key, _ in overrides:
        name = key.partition(".")[0]
        for kind, used in (("bending", model.n_bending), ("torsion", model.n_torsion)):
            order = name[len(kind) :]
            if name.startswith(kind) and order.isdigit() and int(order) > used:
                raise ValueError(
                    f"set {key!r}: the car body {model.n_bending} bending / {model.n_torsion} "
                    "torsion modes do not include it, so the change would have no effect"
                )


@dataclass(frozen=True)
class Study:
    """A parsed study sheet: its name, description and scenarios (in sheet order).

    Attributes
    ----------
    name : str
        The study's file-safe name (the sheet's stem).
    description : str
        Free text.
    scenarios : tuple of Scenario
        In sheet order.
    source : str
        Where the sheet came from (a path, ``"<dict>"``).
    grid : dict
        :func:`railride.grid.peak_grid` options of the study.
    """

    name: str
    description: str
    scenarios: tuple[Scenario, ...]
    source: str = "<dict>"
    grid: dict = field(default_factory=dict)

    def scenario(self, name: str) -> Scenario:
        """One scenario by name.

        Parameters
        ----------
        name : str
            The scenario's name.

        Returns
        -------
        Scenario

        Raises
        ------
        StudyError
            If there is no such scenario (the message lists the names).
        """
        for s in self.scenarios:
            if s.name == name:
                return s
        raise StudyError(
            f"study {self.name!r}: scenario = {name!r}: expected one of {[s.name for s in self.scenarios]}"
        )

    @property
    def names(self) -> list[str]:
        """The scenarios' names, in sheet order."""
        return [s.name for s in self.scenarios]


def _sibling(vehicle: str, suffix: str) -> str:
    p = Path(vehicle)
    return str(p.with_name(f"{p.stem}_{suffix}.csv"))


def _number_map(value, where: str, key: str) -> tuple[tuple[str, float], ...]:
    if not isinstance(value, Mapping):
        raise _fail(where, key, value, "a mapping NAME: VALUE")
    out = []
    for k, v in value.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise _fail(where, f"{key}.{k}", v, "a finite number (SI units)")
        out.append((str(k), float(v)))
    return tuple(out)


def parse_study(data: Mapping, name: str, source: str = "<dict>") -> Study:
    """A :class:`Study` from the sheet's content (no file is read; see :func:`load_study`).

    Parameters
    ----------
    data : mapping
        The sheet's content (``description``, ``defaults``, ``grid``, ``scenarios``).
    name : str
        The study's file-safe name.
    source : str
        Where the content came from, for the messages.

    Returns
    -------
    Study

    Raises
    ------
    StudyError
        Naming the study, the scenario and the key.
    """
    where = f"study {name!r} ({source})"
    if not _NAME.match(name):
        raise _fail(where, "name", name, "letters, digits, '_', '.', '-' (a file-safe name)")
    if not isinstance(data, Mapping):
        raise _fail(where, "sheet", type(data).__name__, "a mapping with 'scenarios'")
    unknown = sorted(set(data) - set(_STUDY_KEYS))
    if unknown:
        raise _fail(where, "key", unknown[0], f"one of {_STUDY_KEYS}")
    defaults = dict(DEFAULTS)
    given = data.get("defaults") or {}
    if not isinstance(given, Mapping):
        raise _fail(where, "defaults", given, "a mapping")
    bad = sorted(set(given) - set(DEFAULTS))
    if bad:
        raise _fail(where, "defaults key", bad[0], f"one of {tuple(DEFAULTS)}")
    defaults.update(given)
    grid = data.get("grid") or {}
    if not isinstance(grid, Mapping) or set(grid) - set(_GRID_KEYS):
        raise _fail(where, "grid", grid, f"a mapping with keys from {_GRID_KEYS}")
    rows = data.get("scenarios")
    if not isinstance(rows, list) or not rows:
        raise _fail(where, "scenarios", rows, "a non-empty list of scenarios")
    scenarios: list[Scenario] = []
    seen: set[str] = set()
    for i, row in enumerate(rows):
        here = f"{where}, scenario #{i + 1}"
        if not isinstance(row, Mapping) or "scenario" not in row:
            raise _fail(here, "row", row, "a mapping with a 'scenario' name")
        sname = str(row["scenario"])
        here = f"study {name!r}, scenario {sname!r}"
        if not _NAME.match(sname):
            raise _fail(
                here, "scenario", sname, "letters, digits, '_', '.', '-' (a file-safe name)"
            )
        if sname in seen:
            raise _fail(here, "scenario", sname, "each scenario name once")
        seen.add(sname)
        bad = sorted(set(row) - set(_SCENARIO_KEYS))
        if bad:
            raise _fail(here, "key", bad[0], f"one of {_SCENARIO_KEYS}")
        r = {**defaults, **{k: v for k, v in row.items() if k != "scenario"}}
        vehicle = str(r["vehicle"])
        if r["body"] not in VARIANTS:
            raise _fail(here, "body", r["body"], f"one of {tuple(VARIANTS)}")
        if r["definition"] not in DEFINITIONS:
            raise _fail(here, "definition", r["definition"], f"one of {tuple(DEFINITIONS)}")
        names = r["point_names"]
        if names is not None and (
            not isinstance(names, list) or not names or not all(isinstance(p, str) for p in names)
        ):
            raise _fail(here, "point_names", names, "a non-empty list of point names")
        spectrum = str(r["spectrum"])
        if not spectrum.lower().endswith(".csv") and spectrum not in trk.SPECTRUM_NAMES:
            raise _fail(here, "spectrum", spectrum, f"one of {trk.SPECTRUM_NAMES} or a CSV path")
        scenarios.append(
            Scenario(
                study=name,
                name=sname,
                vehicle=vehicle,
                modes=str(r["modes"] or _sibling(vehicle, "modes")),
                points=str(r["points"] or _sibling(vehicle, "points")),
                point_names=tuple(names) if names else (),
                spectrum=spectrum,
                coherence=_coherences(r["coherence"], here),
                speeds_kmh=parse_speeds_kmh(r["speeds_kmh"], here),
                definition=str(r["definition"]),
                body=str(r["body"]),
                overrides=_number_map(r["set"] or {}, here, "set"),
                moves=_number_map(r["move"] or {}, here, "move"),
                grid=tuple(sorted(grid.items())),
                equipment=str(r["equipment"] or ""),
            )
        )
    description = str(data.get("description", ""))
    return Study(name, description, tuple(scenarios), source, dict(grid))


def load_study(path: str | Path, root: str | Path = ".", check: bool = True) -> Study:
    """Read a study sheet (YAML; the study's name is the file's stem) and validate it.

    Parameters
    ----------
    path : str or Path
        The sheet, e.g. ``config/studies/damping.yaml``.
    root : str or Path
        Folder the sheet's file paths are relative to (the repository).
    check : bool
        Also load every scenario's files and apply its overrides (catches a bad value before
        any job runs; ~10 ms a scenario).

    Returns
    -------
    Study
        With every scenario's ``point_names`` resolved.

    Raises
    ------
    StudyError
        For a missing or invalid file, or a scenario whose files or values are bad (naming the
        study, scenario and key).
    """
    import yaml

    path = Path(path)
    if not path.is_file():
        raise StudyError(f"study sheet {str(path)!r}: file not found")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise StudyError(f"study sheet {str(path)!r}: not valid YAML ({exc})") from None
    study = parse_study(data, path.stem, str(path))
    root = Path(root)
    resolved = []
    for s in study.scenarios:
        if check:
            s.load(root)
        if not s.point_names:  # "every point of the file", resolved to its names
            try:
                names = tuple(load_points(root / s.points))
            except ParameterError as exc:
                raise StudyError(f"study {s.study!r}, scenario {s.name!r}: {exc}") from None
            s = replace(s, point_names=names)
        resolved.append(s)
    return replace(study, scenarios=tuple(resolved))


# ---------------------------------------------------------------------------- evaluation
def evaluate_scenario(scenario: Scenario, root: str | Path = ".") -> pd.DataFrame:
    """Ride index against speed at the scenario's points, every coherence model.

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    root : str or Path
        Folder its file paths are relative to.

    Returns
    -------
    DataFrame
        ``study, scenario, body, spectrum, coherence, point, x_m, y_m, v_m_s, v_kmh, index,
        definition, unit``.
    """
    model, parts, points, spectrum = scenario.load(root)
    speeds = scenario.speeds_m_s
    grid = ride_grid(model, v_min_m_s=float(speeds.min()), **dict(scenario.grid))
    sweep = ride_sweep(
        model, grid, points, spectrum, speeds, scenario.coherence, scenario.definition, parts
    )
    sweep.insert(0, "study", scenario.study)
    sweep.insert(1, "scenario", scenario.name)
    sweep.insert(2, "body", scenario.body)
    sweep.insert(3, "spectrum", scenario.spectrum)
    sweep.insert(6, "x_m", sweep["point"].map({k: p.x_m for k, p in points.items()}))
    sweep.insert(7, "y_m", sweep["point"].map({k: p.y_m for k, p in points.items()}))
    return sweep


def worst_by_speed(sweeps: pd.DataFrame) -> pd.DataFrame:
    """At each speed, the point with the highest index, per study, scenario and coherence.

    Parameters
    ----------
    sweeps : DataFrame
        :func:`evaluate_scenario` frames, concatenated.

    Returns
    -------
    DataFrame
        Columns ``study, scenario, coherence, v_m_s, v_kmh, point, x_m, y_m, index,
        definition, unit``.
    """
    keys = ["study", "scenario", "coherence", "v_kmh"]
    idx = sweeps.groupby(keys, sort=False)["index"].idxmax()
    cols = [*keys[:3], "v_m_s", "v_kmh", "point", "x_m", "y_m", "index", "definition", "unit"]
    return sweeps.loc[idx.to_numpy(), cols].reset_index(drop=True)


def summarise(sweeps: pd.DataFrame, study: Study | None = None) -> pd.DataFrame:
    """One row per scenario and coherence: the worst point and speed and its index.

    Parameters
    ----------
    sweeps : DataFrame
        :func:`evaluate_scenario` frames of a study, concatenated.
    study : Study, optional
        The study, for the ``set`` column.

    Returns
    -------
    DataFrame
        Columns ``study, scenario, coherence, point, x_m, y_m, v_kmh, index, mean_worst_index,
        definition, unit, set`` (``mean_worst_index``: the index at the worst point averaged
        over the speeds; ``set``: the scenario's changes as ``name=value`` text).
    """
    worst = worst_by_speed(sweeps)
    keys = ["study", "scenario", "coherence"]
    top = worst.loc[worst.groupby(keys, sort=False)["index"].idxmax().to_numpy()]
    top = top.drop(columns="v_m_s").reset_index(drop=True)
    mean = worst.groupby(keys, sort=False)["index"].mean().rename("mean_worst_index")
    top = top.merge(mean.reset_index(), on=keys)
    changes = {}
    if study is not None:
        for s in study.scenarios:
            items = [f"{k}={v:g}" for k, v in s.overrides] + [f"{k}={v:g}" for k, v in s.moves]
            changes[s.name] = " ".join(items) or "(none)"
    top["set"] = top["scenario"].map(changes).fillna("")
    return top[
        [
            *keys,
            "point",
            "x_m",
            "y_m",
            "v_kmh",
            "index",
            "mean_worst_index",
            "definition",
            "unit",
            "set",
        ]
    ]


@dataclass(frozen=True, eq=False)
class Evaluator:
    """The ride index at the worst of some floor points, for many designs (lean path).

    Each design is a mapping of ``--set`` overrides applied to ``vehicle``; per design one
    model, one peak-resolving grid (:func:`railride.ride.ride_grid` at the slowest speed) and
    one frequency response of the points serve every speed and coherence model
    (:func:`railride.response.band_integrals_by_coherence`). No DataFrame per design.

    Attributes
    ----------
    vehicle : Vehicle
    points : dict of str to FloorPoint
    spectrum : TrackSpectrum
    speeds_m_s : ndarray (Nv,)
        m/s.
    coherences : tuple of str
    definition : str
    body : str
        Car-body variant (:data:`railride.model.VARIANTS`).
    grid : tuple of (str, float)
        :func:`railride.grid.peak_grid` options.
    """

    vehicle: Vehicle
    points: dict[str, FloorPoint]
    spectrum: trk.TrackSpectrum
    speeds_m_s: np.ndarray
    coherences: tuple[str, ...] = ("partial",)
    definition: str = PAPER_DEFINITION
    body: str = "flexible"
    grid: tuple[tuple[str, float], ...] = ()
    _rows: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def _output_rows(self, model: Model, parts) -> dict[str, np.ndarray]:
        """Floor rows of the points; they depend only on L, Lc, the mode counts and a tabulated
        set's shapes (which overrides leave alone), so designs that change masses, springs or
        mode frequencies reuse them (the beam shapes cost)."""
        v = model.vehicle
        key: tuple = (v.L, v.Lc, model.n_bending, model.n_torsion, model.n_tabulated, model.n_dof)
        ms = v.mode_set  # a tabulated set's rows: its shapes and nodes (overrides keep them)
        key += (None if ms is None else (ms.shapes.tobytes(), ms.node_xy_m.tobytes()),)
        key += (tuple(parts),)
        if key not in self._rows:
            self._rows[key] = {
                k: model.body_vector(p.x_m, p.y_m, parts=parts) for k, p in self.points.items()
            }
        return self._rows[key]

    def indices(self, overrides: Mapping[str, float] | None = None) -> np.ndarray:
        """Ride index at every point for one design.

        Parameters
        ----------
        overrides : mapping of str to float, optional
            ``--set`` changes of the design (SI units, :func:`railride.parameters.with_overrides`);
            None: the vehicle as it is.

        Returns
        -------
        ndarray (n_coherence, Nv, n_points)
            The index, in the definition's unit.
        """
        vehicle = with_overrides(self.vehicle, dict(overrides)) if overrides else self.vehicle
        model, parts = build_variant(vehicle, self.body)
        speeds = np.asarray(self.speeds_m_s, dtype=float)
        grid = ride_grid(model, v_min_m_s=float(speeds.min()), **dict(self.grid))
        wt = wheel_transfer(model, grid.f_hz, self._output_rows(model, parts))
        weight = ride_index_weight(self.definition, grid.f_hz)
        ms = band_integrals_by_coherence(
            wt, grid, self.spectrum, speeds, self.coherences, weight=weight
        )
        d = DEFINITIONS[self.definition]
        return np.stack([d.from_mean_square(ms[c]) for c in self.coherences])

    def worst(self, overrides: Mapping[str, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Index at the worst point and that point, for one design.

        Parameters
        ----------
        overrides : mapping of str to float, optional
            ``--set`` changes of the design (SI units, :func:`railride.parameters.with_overrides`);
            None: the vehicle as it is.

        Returns
        -------
        (ndarray, ndarray)
            The index at the worst point (n_coherence, Nv), in the definition's unit, and that
            point's position in ``points`` (same shape, int).
        """
        values = self.indices(overrides)
        return values.max(axis=-1), values.argmax(axis=-1)

    def table(self, designs: pd.DataFrame) -> pd.DataFrame:
        """Worst-point index for every row of ``designs``.

        Parameters
        ----------
        designs : DataFrame
            Columns ``scenario`` and ``--set`` names, values in SI units.

        Returns
        -------
        DataFrame
            Tidy: ``scenario, coherence, v_kmh, point, index``.
        """
        names = list(self.points)
        params = [c for c in designs.columns if c != "scenario"]
        v_kmh = np.asarray(self.speeds_m_s) * KMH_PER_M_S
        out = []
        for row in designs.itertuples(index=False):
            values = dict(zip(designs.columns, row))
            scen = values.pop("scenario")
            best, where = self.worst({k: values[k] for k in params})
            for ic, coh in enumerate(self.coherences):
                for iv, v in enumerate(v_kmh):
                    out.append((scen, coh, v, names[where[ic, iv]], best[ic, iv]))
        import pandas as pd  # here: loading and checking a sheet needs no pandas

        return pd.DataFrame(out, columns=["scenario", "coherence", "v_kmh", "point", "index"])

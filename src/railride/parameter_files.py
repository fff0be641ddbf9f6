"""Reading the vehicle's files: the parameter table, the analytic modes table and the floor
points (CSV), each checked as it is read, with errors naming the file, row and value.

The data model they fill (:class:`~railride.parameters.Vehicle`,
:class:`~railride.parameters.FlexibleMode`, :class:`~railride.parameters.FloorPoint`) and its
validation are in :mod:`railride.parameters`; the names here are importable from there too.
"""

from __future__ import annotations

import csv
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from ._checks import ParameterError, check_instance, check_path
from .parameters import (
    PARAMETER_SPEC,
    FlexibleMode,
    FloorPoint,
    Vehicle,
    _check_mode,
    _check_mode_set,
    _fail,
)

__all__ = ["MAX_TABLE_BYTES", "default_modes_path", "load_modes", "load_points", "load_vehicle"]

#: Size of a vehicle, analytic modes or floor-points table at most, bytes (the shipped ones
#: are 0.4-2 kB): a large file given by mistake (a record, a profile) is refused before it is
#: read instead of being parsed for seconds to say a column is missing.
MAX_TABLE_BYTES = 1 << 20


def _read_csv(path: Path, required: tuple[str, ...]) -> list[dict[str, str]]:
    """The rows of a small CSV table as text, keyed by its (stripped) header names.

    Read with the standard library's csv module, not pandas: the vehicle's three tables are
    read by every command, and pandas costs 0.3-0.5 s to import, which would keep a command
    that refuses a size it computes from the vehicle from answering within a second. Blank
    lines are skipped, spaces after a comma ignored, a UTF-8 byte-order mark dropped; a row
    with more fields than the header is refused, one with fewer has the rest empty.
    """
    if not path.is_file():
        what = "is a directory, not a file" if path.is_dir() else "file not found"
        raise ParameterError(f"{path}: {what}")
    size = path.stat().st_size
    if size > MAX_TABLE_BYTES:
        raise ParameterError(
            f"{path}: {size:,} bytes: expected a table of columns {list(required)} of at "
            f"most {MAX_TABLE_BYTES:,} bytes (is it the right file? a mode set of "
            "nodes and shapes is a CSV with columns node and w, or UFF)"
        )
    try:
        with open(path, newline="", encoding="utf-8-sig") as handle:
            lines = [r for r in csv.reader(handle, skipinitialspace=True) if r]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ParameterError(f"{path}: not a readable CSV table ({exc})") from None
    if not lines:
        raise ParameterError(f"{path}: empty file (no header); expected columns {list(required)}")
    header = [c.strip() for c in lines[0]]
    twice = sorted({c for c in header if header.count(c) > 1})
    if twice:  # a second column of the same name would be read, or ignored, silently
        raise ParameterError(
            f"{path}: column(s) {twice} appear more than once in the header; expected each "
            "column once"
        )
    missing = [c for c in required if c not in header]
    if missing:
        raise ParameterError(
            f"{path}: missing column(s) {missing}; expected columns {list(required)}"
        )
    rows = []
    for i, fields in enumerate(lines[1:]):
        if len(fields) > len(header):
            raise ParameterError(
                f"{path}: not a readable CSV table (row {i + 2} has {len(fields)} fields, the "
                f"header {len(header)})"
            )
        rows.append(dict(zip(header, fields + [""] * (len(header) - len(fields)))))
    return rows


def _number(path: Path, what: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _fail(str(path), what, text, "a number") from None
    if not math.isfinite(value):
        raise _fail(str(path), what, text, "a finite number")
    return value


def default_modes_path(vehicle_path: str | Path) -> Path:
    """``<stem>_modes.csv`` beside a vehicle file: where :func:`load_vehicle` looks by default.

    Parameters
    ----------
    vehicle_path : str or Path
        The vehicle parameter file.

    Returns
    -------
    Path
        The modes file's path (whether it exists is not checked).
    """
    path = check_path("vehicle_path", vehicle_path)
    return path.with_name(f"{path.stem}_modes.csv")


def load_modes(path: str | Path, plausibility: bool = True) -> tuple[FlexibleMode, ...]:
    """Read and validate a flexible-mode table (``kind, order, f_hz, zeta``).

    Parameters
    ----------
    path : str or Path
        CSV with columns ``kind`` (bending, torsion), ``order`` (>= 1), ``f_hz`` (free-free
        natural frequency, Hz) and ``zeta`` (damping ratio, dimensionless).
    plausibility : bool
        False: skip the plausible ranges of :data:`MODE_SPEC` (the hard limits still apply).

    Returns
    -------
    tuple of FlexibleMode
        In file order.

    Raises
    ------
    ParameterError
        Every error names this file and the row (the file's line number): a missing file or
        column, a non-numeric or out-of-range value, a duplicate mode.
    """
    path = check_path("modes", path)
    table = _read_csv(path, ("kind", "order", "f_hz", "zeta"))
    modes = []
    for i, row in enumerate(table):
        what = f"row {i + 2}"
        order = _number(path, f"{what}: 'order'", row["order"])
        if order != int(order):
            raise _fail(str(path), f"{what}: 'order'", row["order"], "an integer >= 1")
        mode = FlexibleMode(
            kind=row["kind"].strip(),
            order=int(order),
            f_hz=_number(path, f"{what}: 'f_hz'", row["f_hz"]),
            zeta=_number(path, f"{what}: 'zeta'", row["zeta"]),
        )
        modes.append(
            _check_mode(mode, str(path), f"{what} (mode {mode.kind} {mode.order})", plausibility)
        )
    _check_mode_set(tuple(modes), str(path))
    return tuple(modes)


def load_vehicle(
    path: str | Path,
    modes: str | Path | None = None,
    *,
    rigid: bool = False,
    plausibility: bool = True,
    equipment: str | Path | None = None,
) -> Vehicle:
    """Read and validate a vehicle parameter table.

    Parameters
    ----------
    path : str or Path
        CSV with columns ``symbol, value, unit`` (``description``, ``source`` optional), one
        row per symbol of :data:`PARAMETER_SPEC`; ``unit`` must be the SI unit listed there.
    modes : str or Path, optional
        Flexible-mode table (:func:`load_modes`), or a tabulated mode set (UFF ``.unv``/
        ``.uff``, or the mode-set CSV: :func:`railride.modeset.load_mode_set`), told apart by
        extension and content. Default: ``<stem>_modes.csv`` beside ``path``
        (:func:`default_modes_path`), which must then exist: a missing modes file is an
        error, never silently a rigid car body.
    rigid : bool
        True: a vehicle without flexible modes (a rigid car body), no modes file read.
    plausibility : bool
        False: skip the plausibility ranges (:data:`PARAMETER_SPEC`, :data:`MODE_SPEC`) for
        an unusual study; the hard limits are always checked.
    equipment : str or Path, optional
        Under-floor equipment CSV (:func:`railride.equipment.load_equipment`).

    Returns
    -------
    Vehicle

    Raises
    ------
    ParameterError
        Missing file, column or row; duplicate or unknown symbol; non-numeric value; wrong
        unit; value out of range; inconsistent geometry; bad or missing mode table (naming
        the modes file).
    TypeError
        ``path`` or ``modes`` not a path, ``rigid``/``plausibility`` not a bool.
    """
    path = check_path("path", path)
    for name, flag in (("rigid", rigid), ("plausibility", plausibility)):
        if not isinstance(flag, bool):
            raise TypeError(f"{name} = {flag!r}: expected True or False")
    if rigid and modes is not None:
        raise ValueError(f"modes = {str(modes)!r} and rigid=True: give one or the other")
    table = _read_csv(path, ("symbol", "value", "unit"))
    values: dict[str, Any] = {}  # floats, keyword arguments of Vehicle
    for i, row in enumerate(table):
        symbol = row["symbol"].strip()
        what = f"row {i + 2}, parameter {symbol!r}"
        if symbol not in PARAMETER_SPEC:
            raise _fail(
                str(path), f"row {i + 2}: 'symbol'", symbol, f"one of {sorted(PARAMETER_SPEC)}"
            )
        if symbol in values:
            raise _fail(str(path), what, row["value"], "each symbol once (duplicate row)")
        unit = PARAMETER_SPEC[symbol].unit
        if row["unit"].strip() != unit:
            raise _fail(str(path), f"{what}: unit", row["unit"], f"{unit!r} (SI)")
        values[symbol] = _number(path, what, row["value"])
    missing = [s for s in PARAMETER_SPEC if s not in values]
    if missing:
        hint = (
            " (width: the overall car-body width in m, against which floor points are "
            "checked; add a row 'width,<value>,m,car-body width,<source>')"
            if "width" in missing
            else ""
        )
        raise ParameterError(f"{path}: missing parameter row(s) {missing}{hint}")
    if rigid:
        mode_list: tuple[FlexibleMode, ...] = ()
    else:
        modes_path = default_modes_path(path) if modes is None else check_path("modes", modes)
        if modes is None and not modes_path.exists():
            raise ParameterError(
                f"{path}: no flexible-mode file {modes_path} (the default beside the vehicle "
                "file); give the modes file (modes=PATH, CLI --modes PATH), or ask for a rigid "
                "car body (rigid=True, CLI --rigid)"
            )
        from .modeset import is_mode_set_file, load_mode_set

        if is_mode_set_file(modes_path):
            vehicle = Vehicle(**values, source=str(path), plausibility=plausibility)
            return _with_equipment(replace(vehicle, mode_set=load_mode_set(modes_path)), equipment)
        mode_list = load_modes(modes_path, plausibility)
    vehicle = Vehicle(**values, modes=mode_list, source=str(path), plausibility=plausibility)
    return _with_equipment(vehicle, equipment)


def _with_equipment(vehicle: Vehicle, equipment: str | Path | None) -> Vehicle:
    if equipment is None:
        return vehicle
    from .equipment import load_equipment

    return replace(vehicle, equipment=load_equipment(equipment, vehicle))


def load_points(path: str | Path, vehicle: Vehicle | None = None) -> dict[str, FloorPoint]:
    """Read named floor points (``name, x_m, y_m``); with ``vehicle``, check they lie on its floor.

    Parameters
    ----------
    path : str or Path
        CSV with columns ``name``, ``x_m`` (from the rear end, m) and ``y_m`` (to the right, m).
    vehicle : Vehicle, optional
        With a vehicle every point must satisfy 0 <= x <= L and |y| <= width/2 of that car: a
        points file made for another car whose points fall off this one is refused.

    Returns
    -------
    dict of str to FloorPoint
        In file order.

    Raises
    ------
    ParameterError
        A missing file or column, an empty or duplicate name, a non-numeric coordinate, or a
        point off the vehicle's floor (naming file, row and value).
    TypeError
        If ``path`` is not a path or ``vehicle`` not a Vehicle.
    """
    path = check_path("path", path)
    if vehicle is not None:
        check_instance("vehicle", vehicle, Vehicle, "a railride.parameters.Vehicle or None")
    table = _read_csv(path, ("name", "x_m", "y_m"))
    points: dict[str, FloorPoint] = {}
    for i, row in enumerate(table):
        name = row["name"].strip()
        if not name:
            raise _fail(str(path), f"row {i + 2}: 'name'", name, "a non-empty name")
        if name in points:
            raise _fail(str(path), f"row {i + 2}: point", name, "each name once (duplicate)")
        what = f"row {i + 2}, point {name!r}"
        x = _number(path, f"{what}: 'x_m'", row["x_m"])
        y = _number(path, f"{what}: 'y_m'", row["y_m"])
        if vehicle is not None:
            try:
                vehicle.check_floor(x, y, f"{path}: {what}", ("'x_m'", "'y_m'"))
            except ParameterError as exc:
                raise ParameterError(f"{exc} (is this points file made for another car?)") from None
        points[name] = FloorPoint(name, x, y)
    return points

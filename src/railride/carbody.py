"""A vehicle's car-body extras: a tabulated mode set and equipment under the floor.

:class:`railride.parameters.Vehicle` holds them (``mode_set``, ``equipment``); this module
checks them on a vehicle (:func:`check_extras`) and applies design overrides to them by name
(:class:`ExtraOverrides`, the part of :func:`railride.parameters.with_overrides` that reaches
a mode of the set, ``<mode>.f_hz|zeta``, or an equipment body, ``<body>.<field>``).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ._checks import ParameterError

if TYPE_CHECKING:
    from .parameters import Vehicle

__all__ = ["ExtraOverrides", "check_extras"]


def _fail(source: str, what: str, value: object, expected: str) -> ParameterError:
    return ParameterError(f"{source}: {what} = {value!r}: expected {expected}")


def check_extras(vehicle: Vehicle) -> tuple:
    """Check a vehicle's tabulated mode set and equipment (``Vehicle.__post_init__``).

    Parameters
    ----------
    vehicle : Vehicle
        Being constructed.

    Returns
    -------
    tuple of Equipment
        ``vehicle.equipment`` as a tuple.

    Raises
    ------
    ParameterError
        A mode set that is not a ModeSet or comes with analytic modes; equipment that is not a
        sequence of Equipment (at most ``railride.equipment.MAX_BODIES``), has a duplicate
        name or hangs off the floor.
    """
    from .equipment import MAX_BODIES, Equipment
    from .modeset import ModeSet

    src = vehicle.source
    if vehicle.mode_set is not None:
        if not isinstance(vehicle.mode_set, ModeSet):
            raise _fail(src, "mode_set", vehicle.mode_set, "a railride.modeset.ModeSet")
        if vehicle.modes:
            raise _fail(
                src,
                "modes",
                f"{len(vehicle.modes)} analytic modes",
                "none with a tabulated mode set (its modes are the car body's)",
            )
    equipment = vehicle.equipment
    if isinstance(equipment, (str, bytes)) or not isinstance(equipment, (tuple, list)):
        raise _fail(src, "equipment", equipment, "a tuple of Equipment")
    if len(equipment) > MAX_BODIES:
        raise _fail(
            src, "equipment", f"{len(equipment)} bodies", f"at most {MAX_BODIES} (each a DOF)"
        )
    seen = set()
    for e in equipment:
        if not isinstance(e, Equipment):
            raise _fail(src, "equipment", e, "a railride.equipment.Equipment")
        if e.name in seen:
            raise _fail(src, f"equipment {e.name!r}", "duplicate", "unique names")
        seen.add(e.name)
        vehicle.check_floor(e.x_m, e.y_m, f"{e.source}: equipment {e.name!r}")
    return tuple(equipment)


class ExtraOverrides:
    """Overrides of a tabulated mode set's modes (``f_hz``, ``zeta``) and of equipment bodies
    (``mass_kg``, ``k_n_m``, ``c_ns_m``, ``x_m``, ``y_m``), by name: with_overrides' part.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle the overrides change (not changed itself).
    """

    MODE_FIELDS = ("f_hz", "zeta")
    BODY_FIELDS = ("mass_kg", "k_n_m", "c_ns_m", "x_m", "y_m")

    def __init__(self, vehicle: Vehicle) -> None:
        self.vehicle = vehicle
        ms = vehicle.mode_set
        self.modes = list(ms.names) if ms is not None else []
        self.bodies = [e.name for e in vehicle.equipment]
        self.changes: dict[tuple[str, str], float] = {}

    def takes(self, name: str, fld: str) -> bool:
        """Whether ``name.fld`` is a change of a tabulated mode or an equipment body.

        Parameters
        ----------
        name : str
            A mode or equipment name.
        fld : str
            The field.

        Returns
        -------
        bool

        Raises
        ------
        ParameterError
            If ``name`` names both a mode and an equipment body.
        """
        if name in self.modes and name in self.bodies:
            raise ParameterError(
                f"{self.vehicle.source}: override '{name}.{fld}': {name!r} names both a mode "
                "and an equipment body; rename one"
            )
        return (name in self.modes and fld in self.MODE_FIELDS) or (
            name in self.bodies and fld in self.BODY_FIELDS
        )

    def set(self, name: str, fld: str, value: float) -> None:
        """Record one change.

        Parameters
        ----------
        name : str
            A mode or equipment name (:meth:`takes` said yes).
        fld : str
            The field.
        value : float
            The new value, in the field's SI unit (Hz, -, kg, N/m, N s/m, m).
        """
        self.changes[name, fld] = value

    def fields(self) -> dict:
        """The changed ``mode_set`` and ``equipment`` (only those changed), for ``replace``.

        Returns
        -------
        dict
            ``{"mode_set": ModeSet, "equipment": tuple}``, either or neither; each new value
            checked on construction like a file.
        """
        out: dict = {}
        ms = self.vehicle.mode_set
        mode_changes = {k: v for k, v in self.changes.items() if k[0] in self.modes}
        if mode_changes:
            assert ms is not None  # self.modes are the set's names
            arrays: dict[str, Any] = {
                f: np.array(getattr(ms, f), dtype=float) for f in self.MODE_FIELDS
            }
            for (name, fld), value in mode_changes.items():
                arrays[fld][self.modes.index(name)] = value
            out["mode_set"] = replace(ms, **arrays, source=f"{ms.source} with overrides")
        body_changes = {k: v for k, v in self.changes.items() if k[0] in self.bodies}
        if body_changes:
            out["equipment"] = tuple(
                replace(
                    e,
                    **{f: v for (n, f), v in body_changes.items() if n == e.name},
                    source=f"{e.source} with overrides",
                )
                if any(n == e.name for n, _ in body_changes)
                else e
                for e in self.vehicle.equipment
            )
        return out

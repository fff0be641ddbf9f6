"""Equipment hung under the car-body floor: mass-spring-damper bodies on elastic mounts.

Each body (a transformer, converter, tank) is a mass ``mass_kg`` moving vertically, joined to
the car body at floor position (x, y) by a spring ``k_n_m`` and a viscous damper ``c_ns_m``
(all its mounts together). The model (:func:`railride.model.build_model`) gives it one DOF,
``ze_<name>`` (m, up), and the element ``k (z_e - w(x, y))^2 / 2``; ``w`` is the car body's
displacement there, rigid-body motion and every flexible mode. Tuned to the first bending
mode the body is a dynamic vibration absorber; Den Hartog's optimum for an undamped mode of
modal mass ``m_mode`` and shape value X at the mount, mass ratio ``mu = m X^2 / m_mode``:
``f_mount / f_mode = 1 / (1 + mu)``, ``zeta = sqrt(3 mu / (8 (1 + mu)^3))``
(:func:`den_hartog`).

The file layout (:func:`load_equipment`): CSV columns ``name,x_m,y_m,mass_kg,k_n_m,c_ns_m``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ._checks import ParameterError, check_path

if TYPE_CHECKING:
    from .parameters import Vehicle

__all__ = [
    "COLUMNS",
    "MAX_BODIES",
    "MAX_FILE_BYTES",
    "Equipment",
    "den_hartog",
    "load_equipment",
    "mount_for",
]

#: Columns of an equipment file.
COLUMNS = ("name", "x_m", "y_m", "mass_kg", "k_n_m", "c_ns_m")
#: Bodies of an equipment file at most: each is a DOF of the model, as a flexible mode is
#: (:data:`railride.modeset.MAX_MODES`, 500: the eigen-solve grows as the cube of the DOFs).
MAX_BODIES = 500
#: Size of an equipment file at most, bytes (500 rows of ~60 bytes are 30 kB), checked before
#: reading: a large file given by mistake (a record, a mode set) is refused at once.
MAX_FILE_BYTES = 1 << 20

_NAME = re.compile(r"^[A-Za-z0-9_]+$")


@dataclass(frozen=True)
class Equipment:
    """One body under the floor (checked on construction).

    Parameters
    ----------
    name : str
        Letters, digits, ``_`` (its DOF is ``ze_<name>``).
    x_m, y_m : float
        Mount position in the body frame, m (on the floor: checked against the vehicle).
    mass_kg : float
        Mass, kg (> 0).
    k_n_m : float
        Vertical stiffness of its mounts together, N/m (> 0).
    c_ns_m : float
        Vertical viscous damping of its mounts together, N s/m (>= 0).
    source : str
        Where it comes from, for messages.
    """

    name: str
    x_m: float
    y_m: float
    mass_kg: float
    k_n_m: float
    c_ns_m: float
    source: str = "<code>"

    def __post_init__(self) -> None:
        what = f"{self.source}: equipment {self.name!r}"
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise ParameterError(f"{what}: name: expected letters, digits and '_' only")
        limits = {
            "x_m": (-math.inf, "m"),
            "y_m": (-math.inf, "m"),
            "mass_kg": (0.0, "kg"),
            "k_n_m": (0.0, "N/m"),
            "c_ns_m": (None, "N s/m"),
        }
        for fld, (lo, unit) in limits.items():
            value = getattr(self, fld)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                try:
                    value = float(value)
                except (TypeError, ValueError):
                    raise ParameterError(f"{what}: {fld} = {value!r}: expected a number") from None
            value = float(value)
            if not math.isfinite(value):
                raise ParameterError(f"{what}: {fld} = {value!r}: expected a finite {unit}")
            if lo is None and value < 0:
                raise ParameterError(f"{what}: {fld} = {value!r}: expected >= 0 {unit}")
            if lo == 0.0 and not value > 0:
                raise ParameterError(f"{what}: {fld} = {value!r}: expected > 0 {unit}")
            object.__setattr__(self, fld, value)

    @property
    def dof(self) -> str:
        """Its DOF name in the model, ``ze_<name>``."""
        return f"ze_{self.name}"

    @property
    def f_mount_hz(self) -> float:
        """Natural frequency on its mounts with the car body held, Hz: sqrt(k/m) / 2 pi."""
        return math.sqrt(self.k_n_m / self.mass_kg) / (2.0 * math.pi)

    @property
    def zeta_mount(self) -> float:
        """Damping ratio on its mounts, c / (2 sqrt(k m)), dimensionless."""
        return self.c_ns_m / (2.0 * math.sqrt(self.k_n_m * self.mass_kg))

    def tuned(self, f_mount_hz: float, zeta_mount: float) -> Equipment:
        """The same body on mounts of another frequency and damping ratio.

        Parameters
        ----------
        f_mount_hz : float
            Mount frequency sqrt(k/m) / 2 pi, Hz (> 0).
        zeta_mount : float
            Mount damping ratio, dimensionless (>= 0).

        Returns
        -------
        Equipment
        """
        k, c = mount_for(self.mass_kg, f_mount_hz, zeta_mount)
        return Equipment(self.name, self.x_m, self.y_m, self.mass_kg, k, c, self.source)


def mount_for(mass_kg: float, f_mount_hz: float, zeta_mount: float) -> tuple[float, float]:
    """Stiffness and damping of mounts giving a mass a frequency and damping ratio.

    Parameters
    ----------
    mass_kg : float
        Mass, kg.
    f_mount_hz : float
        Frequency, Hz.
    zeta_mount : float
        Damping ratio, dimensionless.

    Returns
    -------
    (float, float)
        ``k`` in N/m and ``c`` in N s/m.
    """
    w = 2.0 * math.pi * float(f_mount_hz)
    return mass_kg * w * w, 2.0 * float(zeta_mount) * mass_kg * w


def den_hartog(mu: float) -> tuple[float, float]:
    """Den Hartog's optimum absorber for mass ratio ``mu`` (undamped primary, harmonic force).

    Parameters
    ----------
    mu : float
        Mass ratio, dimensionless: absorber mass / modal mass of the primary (times the
        shape value squared), > 0.

    Returns
    -------
    (float, float)
        Frequency ratio ``f_absorber / f_primary = 1 / (1 + mu)`` and damping ratio
        ``sqrt(3 mu / (8 (1 + mu)^3))``, dimensionless.
    """
    mu = float(mu)
    return 1.0 / (1.0 + mu), math.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3))


def load_equipment(path: str | Path, vehicle: Vehicle | None = None) -> tuple[Equipment, ...]:
    """Read an equipment file: columns ``name,x_m,y_m,mass_kg,k_n_m,c_ns_m``.

    Parameters
    ----------
    path : str or Path
        The CSV; one row per body (m, kg, N/m, N s/m).
    vehicle : Vehicle, optional
        With a vehicle every mount must lie on its floor (0 <= x <= L, |y| <= width/2).

    Returns
    -------
    tuple of Equipment
        In file order.

    Raises
    ------
    ParameterError
        Naming the file, the row and the column of the first problem (missing file or
        column, no rows, non-numeric or out-of-range value, duplicate name, off the floor), or
        a file above :data:`MAX_FILE_BYTES` or with more than :data:`MAX_BODIES` rows.
    """
    import pandas as pd

    path = check_path("equipment", path)
    if not path.is_file():
        raise ParameterError(
            f"{path}: file not found (an equipment CSV with columns {list(COLUMNS)})"
        )
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise ParameterError(
            f"{path}: {size:,} bytes: expected an equipment file of at most "
            f"{MAX_FILE_BYTES:,} bytes ({MAX_BODIES} bodies, one row each)"
        )
    try:
        t = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
    except (ValueError, OSError, UnicodeDecodeError, pd.errors.EmptyDataError) as exc:
        raise ParameterError(f"{path}: not a readable CSV table ({exc})") from None
    t.columns = [str(c).strip() for c in t.columns]
    missing = [c for c in COLUMNS if c not in t.columns]
    if missing:
        raise ParameterError(
            f"{path}: missing column(s) {missing}; expected columns {list(COLUMNS)}"
        )
    if t.empty:
        raise ParameterError(f"{path}: no rows (one row per body, columns {list(COLUMNS)})")
    if len(t) > MAX_BODIES:
        raise ParameterError(
            f"{path}: {len(t)} bodies: expected at most {MAX_BODIES} (each is a DOF of the "
            "model, like a flexible mode; a car carries tens of under-floor bodies)"
        )
    out: list[Equipment] = []
    for i, (_, row) in enumerate(t.iterrows()):
        where = f"{path}: row {i + 2}"
        name = row["name"].strip()
        if any(e.name == name for e in out):
            raise ParameterError(f"{where}: equipment {name!r} appears more than once")
        values = {}
        for col in COLUMNS[1:]:
            try:
                values[col] = float(row[col])
            except ValueError:
                raise ParameterError(
                    f"{where}, equipment {name!r}: '{col}' = {row[col]!r}: expected a number"
                ) from None
        body = Equipment(name, **values, source=where)
        if vehicle is not None:
            vehicle.check_floor(body.x_m, body.y_m, f"{where}, equipment {name!r}")
        out.append(body)
    return tuple(out)

"""Vehicle parameters: the data model and its validation (the CSV readers are in
:mod:`railride.parameter_files`, their names importable from here).

A vehicle is a car body on two two-axle bogies (the layout of the paper's Fig. 1).
All values are SI: kg, kg m^2, m, N/m, N s/m. Longitudinal positions ``x`` are measured
along the car body from its rear end (``x = 0``) towards the front (``x = L``); the train
runs towards ``+x``. Lateral positions ``y`` are positive on the right-hand side, the side
on which a positive roll angle moves the body up (paper Eq. 9).

Files
-----
A vehicle is described by up to three CSV tables (see ``data/vehicles/``):

* ``<name>.csv``: columns ``symbol, value, unit, description, source``; one row per
  parameter of :data:`PARAMETER_SPEC`.
* ``<name>_modes.csv``: columns ``kind, order, f_hz, zeta, source``; one row per flexible
  car-body mode (``kind`` is ``bending`` or ``torsion``, ``order`` counts from 1).
* ``<name>_points.csv``: columns ``name, x_m, y_m, description, assumption``; named floor
  points.

Checks
------
Every value is checked twice. A *hard* limit is physics (a mass > 0, a damping >= 0, a
bogie inside the car body, a floor point on the floor); a *plausibility* range
(:data:`PARAMETER_SPEC`, :data:`MODE_SPEC`: the one table of ranges, each with its unit and
physical reason) catches a mistyped exponent or unit, e.g. ``mc = 1.69e7`` or ``khz = 752``
(kN/mm left unconverted), which would otherwise give a model with 0 Hz or 1e9 Hz modes. A
study that needs magnitudes outside the ranges (a scaled roller-rig model, a limit study
with a near-rigid spring) opts out with ``plausibility=False`` (CLI ``--allow-implausible``);
the hard limits stay.

Every problem is reported as one :class:`ParameterError` naming the file (or ``source``),
row, parameter, the value found and what was expected.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ._checks import ParameterError, check_instance

if TYPE_CHECKING:
    import pandas as pd

    from .modeset import ModeSet

__all__ = [
    "MODE_SPEC",
    "PARAMETER_SPEC",
    "FlexibleMode",
    "FloorPoint",
    "ParameterError",
    "ParameterSpec",
    "Vehicle",
    "moved_points",
    "parameter_table",
    "with_overrides",
]


class ParameterSpec(NamedTuple):
    """One row of the parameter table: unit, meaning, hard limit and plausible range.

    Attributes
    ----------
    unit : str
        The SI unit the vehicle file must state (``kg``, ``kg m2``, ``m``, ``N/m``, ``N s/m``,
        ``-``).
    description : str
        What the parameter is.
    hard_lo : float
        Physical lower limit, in ``unit`` (excluded when ``hard_open``).
    hard_open : bool
        Whether ``hard_lo`` itself is refused.
    lo, hi : float
        Plausible range, in ``unit`` (both included; checked unless ``plausibility=False``).
    reason : str
        Where the plausible range comes from.
    """

    unit: str
    description: str
    hard_lo: float
    hard_open: bool
    lo: float
    hi: float
    reason: str


_P = ParameterSpec
# fmt: off
# The plausible ranges span rail vehicles from a light-rail car to a heavy-haul wagon or a
# locomotive, with a margin of about 2x at both ends; they are wide on purpose: their job is
# to catch a wrong exponent or unit (a factor 1e3 or more), not to judge a design.
PARAMETER_SPEC: dict[str, ParameterSpec] = {
    "mc": _P("kg", "car-body mass", 0, True, 1e3, 2e5,
             "a light-rail car body of a few t to a loaded heavy-haul wagon or locomotive body, < 200 t"),
    "mb": _P("kg", "bogie-frame mass", 0, True, 100, 3e4,
             "a light trailer bogie frame (~0.5 t) to a locomotive bogie with its motors (~25 t)"),
    "mw": _P("kg", "wheelset mass", 0, True, 100, 1e4,
             "a light-rail wheelset (~0.5 t) to a powered locomotive wheelset with its gear (~5 t)"),
    "Jcy": _P("kg m2", "car-body pitch inertia", 0, True, 1e3, 1e8,
              "m L^2/12 for 1 t over 3 m (~1e3) to 200 t over 50 m (~4e7)"),
    "Jcx": _P("kg m2", "car-body roll inertia", 0, True, 1e2, 1e7,
              "m r^2 for 1 t at r = 0.3 m to 200 t at r = 2 m (r: radius of gyration)"),
    "Jby": _P("kg m2", "bogie pitch inertia", 0, True, 10, 1e5,
              "m r^2 for 100 kg at r = 0.3 m to 30 t at r = 1.5 m"),
    "Jbx": _P("kg m2", "bogie roll inertia", 0, True, 10, 1e5,
              "m r^2 for 100 kg at r = 0.3 m to 30 t at r = 1.5 m"),
    "Jwx": _P("kg m2", "wheelset roll inertia", 0, True, 10, 2e4,
              "m r^2 for 100 kg at r = 0.3 m to 10 t at r = 1 m"),
    "L": _P("m", "car-body length", 0, True, 3, 50,
            "a short articulated module (~3 m) to the longest car bodies (~30 m)"),
    "Lc": _P("m", "position of the car-body centre of mass", 0, True, 0, 50,
             "inside the car body (checked against L)"),
    "Lf": _P("m", "position of the front secondary suspension", 0, True, 0, 50,
             "inside the car body (checked against L)"),
    "Lr": _P("m", "position of the rear secondary suspension", 0, True, 0, 50,
             "inside the car body (checked against L)"),
    "Lw": _P("m", "half wheelbase", 0, True, 0.3, 3,
             "bogie wheelbases of 0.6 m (small light-rail running gear) to 6 m"),
    "bs": _P("m", "secondary suspension lateral half-spacing", 0, True, 0.3, 2,
             "springs between the wheels and the body side (checked against width/2)"),
    "bp": _P("m", "primary suspension lateral half-spacing", 0, True, 0.3, 1.5,
             "axle boxes near the wheels: 600 mm gauge inside frames to 1676 mm gauge outside frames"),
    "bw": _P("m", "half track gauge", 0, True, 0.25, 1,
             "half the contact-point spacing: ~0.33 m (600 mm gauge) to ~0.87 m (1676 mm gauge)"),
    "kp": _P("N/m", "primary stiffness per axle box", 0, True, 1e4, 1e9,
             "0.1-2 MN/m for coil or rubber springs, up to ~100 MN/m for freight bogies without them"),
    "cp": _P("N s/m", "primary damping per axle box", 0, False, 0, 1e6,
             "0 (none) to ~50 kN s/m; 1e6 locks the suspension (zeta >> 1)"),
    "ks": _P("N/m", "secondary stiffness per bogie side", 0, True, 1e4, 1e8,
             "air springs 0.1-1 MN/m to freight coil-spring nests of ~10 MN/m"),
    "cs": _P("N s/m", "secondary damping per bogie side", 0, False, 0, 1e6,
             "0 (none) to ~100 kN s/m; 1e6 locks the suspension (zeta >> 1)"),
    "khz": _P("N/m", "linear Hertz contact stiffness per wheel", 0, True, 1e7, 1e10,
              "steel wheel on steel rail, 0.5-2 GN/m (the paper: 0.752 GN/m); 752 would be kN/mm unconverted"),
    "width": _P("m", "car-body width (floor points lie within |y| <= width/2)", 0, True, 1.5, 4,
                "narrow-gauge and light-rail bodies of ~2 m to the widest loading gauges, ~3.5 m"),
    "bending_mass_ratio": _P("-", "bending modal mass / mc", 0, True, 0.1, 10,
                             "1 for a uniform body with the Eq. 2 shapes (docs/errata.md E2); a real mass distribution moves it by a factor of a few"),
    "torsion_inertia_ratio": _P("-", "torsion modal inertia / Jcx", 0, True, 0.05, 5,
                                "0.5 for a uniform body with the Eq. 5 shapes (docs/errata.md E2); a real distribution moves it by a factor of a few"),
}

#: Plausible ranges of a flexible mode's fields (same form as :data:`PARAMETER_SPEC`).
MODE_SPEC: dict[str, ParameterSpec] = {
    "f_hz": _P("Hz", "natural frequency of the free car body", 0, True, 1, 200,
               "car-body bending and torsion modes lie at 5-50 Hz; beyond 200 Hz a mode is outside any ride band and the beam model"),
    "zeta": _P("-", "modal damping ratio", 0, False, 0, 0.2,
               "structural damping of car bodies is 0.5-5 %, with seats and passengers up to ~10 %"),
}
# fmt: on

_MODE_KINDS = ("bending", "torsion")
_OPT_OUT = "for an unusual study opt out with plausibility=False (CLI --allow-implausible)"


def _fail(source: str, what: str, value: object, expected: str) -> ParameterError:
    return ParameterError(f"{source}: {what} = {value!r}: expected {expected}")


def _checked(
    source: str, what: str, name: str, spec: ParameterSpec, value: object, plausibility: bool
) -> float:
    """A value checked against one row of a spec table: type, finite, hard limit, range."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise _fail(source, what, value, f"a number in {spec.unit}")
    x = float(value)
    if not math.isfinite(x):
        raise _fail(source, what, value, "a finite number")
    if (x <= spec.hard_lo) if spec.hard_open else (x < spec.hard_lo):
        op = ">" if spec.hard_open else ">="
        raise _fail(source, what, value, f"{op} {spec.hard_lo:g} {spec.unit}")
    if plausibility and not spec.lo <= x <= spec.hi:
        raise _fail(
            source,
            what,
            value,
            f"{spec.lo:g} <= {name} <= {spec.hi:g} {spec.unit}, the plausible range "
            f"({spec.reason}); {_OPT_OUT}",
        )
    return x


@dataclass(frozen=True)
class FlexibleMode:
    """One free-free car-body mode.

    Parameters
    ----------
    kind : {"bending", "torsion"}
        Vertical bending (Eq. 2 shape) or torsion (Eq. 5 shape).
    order : int
        Mode number n >= 1 within its kind.
    f_hz : float
        Natural frequency of the free body, Hz (> 0; plausible range :data:`MODE_SPEC`).
    zeta : float
        Modal (structural) damping ratio, 0 <= zeta < 1.

    The fields are checked when the mode joins a :class:`Vehicle` (or is read from a file).
    """

    kind: str
    order: int
    f_hz: float
    zeta: float

    @property
    def name(self) -> str:
        """The mode's DOF name in the model: ``q_b1``, ``q_b2``, ``q_t1``, ..."""
        return f"q_{self.kind[0]}{self.order}"


def _check_mode(m: object, source: str, what: str, plausibility: bool) -> FlexibleMode:
    if not isinstance(m, FlexibleMode):
        raise _fail(source, what, m, "a railride.parameters.FlexibleMode")
    if m.kind not in _MODE_KINDS:
        raise _fail(source, f"{what}: 'kind'", m.kind, f"one of {_MODE_KINDS}")
    if isinstance(m.order, bool) or not isinstance(m.order, numbers.Integral) or m.order < 1:
        raise _fail(source, f"{what}: 'order'", m.order, "an integer >= 1")
    f_hz = _checked(source, f"{what}: 'f_hz'", "f_hz", MODE_SPEC["f_hz"], m.f_hz, plausibility)
    zeta = _checked(source, f"{what}: 'zeta'", "zeta", MODE_SPEC["zeta"], m.zeta, False)
    if not zeta < 1.0:  # hard: a structural mode is underdamped
        raise _fail(source, f"{what}: 'zeta'", m.zeta, "a damping ratio 0 <= zeta < 1")
    zeta = _checked(source, f"{what}: 'zeta'", "zeta", MODE_SPEC["zeta"], zeta, plausibility)
    return FlexibleMode(m.kind, int(m.order), f_hz, zeta)


def _mode_label(m: object) -> str:
    return f"mode {getattr(m, 'kind', '?')} {getattr(m, 'order', '?')}"


def _check_mode_set(modes: tuple[FlexibleMode, ...], source: str) -> None:
    seen = set()
    for m in modes:
        if (m.kind, m.order) in seen:
            raise _fail(source, f"mode {m.kind} {m.order}", "duplicate", "each (kind, order) once")
        seen.add((m.kind, m.order))
    for kind in _MODE_KINDS:
        orders = sorted(m.order for m in modes if m.kind == kind)
        if orders != list(range(1, len(orders) + 1)):
            raise _fail(source, f"{kind} mode orders", orders, "consecutive orders 1, 2, ...")


@dataclass(frozen=True)
class FloorPoint:
    """A named point on the car-body floor.

    The coordinates must be finite numbers; whether the point lies on a given car's floor is
    checked against that vehicle (:meth:`Vehicle.check_floor`, :func:`load_points`).

    Parameters
    ----------
    name : str
        The point's name (non-empty), e.g. ``"F"``.
    x_m : float
        Longitudinal position from the rear end of the car body, m.
    y_m : float
        Lateral position, m, positive to the right.

    Raises
    ------
    TypeError
        For an empty name or a coordinate that is not a number.
    ValueError
        For a coordinate that is not finite.
    """

    name: str
    x_m: float
    y_m: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise TypeError(f"FloorPoint name = {self.name!r}: expected a non-empty string")
        for fld in ("x_m", "y_m"):
            value = getattr(self, fld)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise TypeError(
                    f"point {self.name!r}: {fld} = {value!r}: expected a number in m, "
                    f"not {type(value).__name__}"
                )
            if not math.isfinite(value):
                raise ValueError(f"point {self.name!r}: {fld} = {value!r}: expected a finite m")
            object.__setattr__(self, fld, float(value))


@dataclass(frozen=True)
class Vehicle:
    """Parameters of the car-body/bogie/wheelset model, SI units (see :data:`PARAMETER_SPEC`).

    Construct directly in code or with :func:`load_vehicle`; every value is validated on
    construction (hard limits, geometry, plausibility ranges unless ``plausibility=False``)
    and a :class:`ParameterError` names the first problem found. Numbers of any real type
    (``int``, ``numpy.int64``, ``numpy.float64``) are accepted and stored as ``float``.
    ``modes`` lists the available flexible car-body modes; the model chooses how many of each
    kind to use. Positions along the body (``Lc``, ``Lf``, ``Lr``) are measured from its rear end.

    Attributes
    ----------
    mc : float
        Car-body mass, kg.
    mb : float
        Bogie-frame mass, kg.
    mw : float
        Wheelset mass, kg.
    Jcy : float
        Car-body pitch inertia, kg m^2.
    Jcx : float
        Car-body roll inertia, kg m^2.
    Jby : float
        Bogie pitch inertia, kg m^2.
    Jbx : float
        Bogie roll inertia, kg m^2.
    Jwx : float
        Wheelset roll inertia, kg m^2.
    L : float
        Car-body length, m.
    Lc : float
        Position of the car-body centre of mass, m.
    Lf : float
        Position of the front secondary suspension, m.
    Lr : float
        Position of the rear secondary suspension, m.
    Lw : float
        Half wheelbase, m.
    bs : float
        Secondary suspension lateral half-spacing, m.
    bp : float
        Primary suspension lateral half-spacing, m.
    bw : float
        Half track gauge, m.
    kp : float
        Primary stiffness per axle box, N/m.
    cp : float
        Primary damping per axle box, N s/m.
    ks : float
        Secondary stiffness per bogie side, N/m.
    cs : float
        Secondary damping per bogie side, N s/m.
    khz : float
        Linear Hertz contact stiffness per wheel, N/m.
    width : float
        Car-body width (floor points lie within |y| <= width/2), m.
    bending_mass_ratio : float
        Bending modal mass / mc, dimensionless.
    torsion_inertia_ratio : float
        Torsion modal inertia / Jcx, dimensionless.
    modes : tuple of FlexibleMode
        The flexible car-body modes available (any order; at most one per kind and order).
    mode_set : railride.modeset.ModeSet, optional
        A tabulated mode set (FE or measured shapes at nodes) in place of ``modes`` (which
        must then be empty): the car body's flexible modes are the set's.
    equipment : tuple of railride.equipment.Equipment
        Bodies hung under the floor on mounts (each on the floor, names unique).
    source : str
        Where the values come from (a file path, ``"<code>"``), named in every error message.
    plausibility : bool
        Whether the plausible ranges of :data:`PARAMETER_SPEC` are checked (the hard limits and
        physical relations always are).
    """

    mc: float
    mb: float
    mw: float
    Jcy: float
    Jcx: float
    Jby: float
    Jbx: float
    Jwx: float
    L: float
    Lc: float
    Lf: float
    Lr: float
    Lw: float
    bs: float
    bp: float
    bw: float
    kp: float
    cp: float
    ks: float
    cs: float
    khz: float
    width: float
    bending_mass_ratio: float = 1.0
    torsion_inertia_ratio: float = 0.5
    modes: tuple[FlexibleMode, ...] = field(default=())
    source: str = "<code>"
    plausibility: bool = True
    mode_set: ModeSet | None = None
    equipment: tuple = ()

    def __post_init__(self) -> None:
        if not isinstance(self.source, str):
            raise TypeError(f"source = {self.source!r}: expected a string")
        if not isinstance(self.plausibility, bool):
            raise TypeError(f"plausibility = {self.plausibility!r}: expected True or False")
        # hard limits first (type, sign, positions along the body), then the plausible
        # ranges, then the physical relations between magnitudes (always checked)
        for plausibility in (False, self.plausibility):
            for name, spec in PARAMETER_SPEC.items():
                what = f"parameter {name!r} ({spec.description})"
                value = _checked(self.source, what, name, spec, getattr(self, name), plausibility)
                object.__setattr__(self, name, value)
            if not plausibility:
                self._check_geometry()
        self._check_relations()
        if isinstance(self.modes, (str, bytes)) or not isinstance(self.modes, (tuple, list)):
            raise _fail(self.source, "modes", self.modes, "a tuple of FlexibleMode")
        modes = tuple(
            _check_mode(m, self.source, _mode_label(m), self.plausibility) for m in self.modes
        )
        _check_mode_set(modes, self.source)
        object.__setattr__(self, "modes", modes)
        self._check_body_extras()

    def _check_body_extras(self) -> None:
        """A tabulated mode set (instead of analytic modes) and the under-floor equipment."""
        from .carbody import check_extras

        object.__setattr__(self, "equipment", check_extras(self))

    def _check_geometry(self) -> None:
        """Hard geometric limits: what lies on or under the car body must be inside it."""
        src = self.source
        for name in ("Lc", "Lf", "Lr"):
            value = getattr(self, name)
            if not 0.0 < value < self.L:
                raise _fail(
                    src,
                    f"parameter {name!r}",
                    value,
                    f"inside the car body, 0 < {name} < L = {self.L:g} m",
                )
        if not self.Lr < self.Lc < self.Lf:
            raise _fail(
                src, "parameter 'Lc'", self.Lc, f"between Lr = {self.Lr:g} m and Lf = {self.Lf:g} m"
            )
        if self.Lf - self.Lr <= 2.0 * self.Lw:
            raise _fail(
                src,
                "parameter 'Lw'",
                self.Lw,
                f"< (Lf - Lr)/2 = {(self.Lf - self.Lr) / 2:g} m (the bogies' wheelsets must not overlap)",
            )
        if self.Lf + self.Lw > self.L:
            raise _fail(
                src,
                "parameter 'Lw'",
                self.Lw,
                f"<= L - Lf = {self.L - self.Lf:g} m: the leading wheelset at Lf + Lw = "
                f"{self.Lf + self.Lw:g} m lies beyond the front end of the body (L = {self.L:g} m)",
            )
        if self.Lr - self.Lw < 0.0:
            raise _fail(
                src,
                "parameter 'Lw'",
                self.Lw,
                f"<= Lr = {self.Lr:g} m: the trailing wheelset at Lr - Lw = "
                f"{self.Lr - self.Lw:g} m lies beyond the rear end of the body (x = 0)",
            )

    def _check_relations(self) -> None:
        """Hard physical relations: lever arms within the body width, pitch inertia bounded."""
        src = self.source
        for name in ("bs", "bp", "bw"):
            value = getattr(self, name)
            if value > self.width / 2:
                raise _fail(
                    src,
                    f"parameter {name!r} ({PARAMETER_SPEC[name].description})",
                    value,
                    f"<= width/2 = {self.width / 2:g} m (the car body is {self.width:g} m wide)",
                )
        arm = max(self.Lc, self.L - self.Lc)
        if self.Jcy > self.mc * arm**2:
            raise _fail(
                src,
                "parameter 'Jcy' (car-body pitch inertia)",
                self.Jcy,
                f"<= mc * max(Lc, L - Lc)^2 = {self.mc * arm**2:.4g} kg m2 (all of the mass at "
                "the body end farthest from the centre of mass is the most there can be)",
            )

    def check_floor(
        self, x_m: object, y_m: object, what: str = "point", names: tuple[str, str] = ("x_m", "y_m")
    ) -> tuple[float, float]:
        """``(x, y)`` if the point lies on this car's floor: 0 <= x <= L, |y| <= width/2.

        Parameters
        ----------
        x_m, y_m : object
            The point's coordinates, m (a real number each).
        what : str
            What the point is, for the message (e.g. ``"floor point"``).
        names : (str, str)
            How the message spells the two coordinates.

        Returns
        -------
        (float, float)
            ``x`` and ``y``, m.

        Raises
        ------
        TypeError
            For a coordinate that is not a number.
        ParameterError
            For a point off the floor (naming ``what``, the coordinate and the valid range).
        """
        out = []
        for fld, value in zip(names, (x_m, y_m)):
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise TypeError(
                    f"{what}: {fld} = {value!r}: expected a number in m, not {type(value).__name__}"
                )
            out.append(float(value))
        x, y = out
        if not (math.isfinite(x) and 0.0 <= x <= self.L):
            raise ParameterError(
                f"{what}: {names[0]} = {x_m!r}: expected a position on the car body, "
                f"0 <= x <= {self.L:g} m (the body length L of {self.source})"
            )
        if not (math.isfinite(y) and abs(y) <= self.width / 2):
            raise ParameterError(
                f"{what}: {names[1]} = {y_m!r}: expected a position on the floor, "
                f"|y| <= {self.width / 2:g} m (half the body width {self.width:g} m of {self.source})"
            )
        return x, y

    # ------------------------------------------------------------------ derived geometry
    def modes_of(self, kind: str) -> tuple[FlexibleMode, ...]:
        """The flexible modes of one kind, in increasing order.

        Parameters
        ----------
        kind : {"bending", "torsion"}
            The kind of mode.

        Returns
        -------
        tuple of FlexibleMode
            Sorted by ``order`` (empty if the vehicle has none of that kind).
        """
        return tuple(sorted((m for m in self.modes if m.kind == kind), key=lambda m: m.order))

    @property
    def bogie_x(self) -> tuple[float, float]:
        """Longitudinal positions (m) of the front and rear bogie centres (Lf, Lr)."""
        return (self.Lf, self.Lr)

    @property
    def wheelset_x(self) -> tuple[float, float, float, float]:
        """Longitudinal positions (m) of the four wheelsets, front (leading) to rear."""
        return (self.Lf + self.Lw, self.Lf - self.Lw, self.Lr + self.Lw, self.Lr - self.Lw)

    @property
    def bogie_spacing(self) -> float:
        """Distance between the bogie centres, Lf - Lr (m); the paper's 2*Lb."""
        return self.Lf - self.Lr

    @property
    def wheelbase(self) -> float:
        """Bogie wheelbase 2*Lw (m)."""
        return 2.0 * self.Lw

    def with_(self, **changes: Any) -> Vehicle:
        """A copy with some fields changed, validated again.

        Parameters
        ----------
        **changes : object
            Field names and their new values (SI units, as the fields above).

        Returns
        -------
        Vehicle
            The changed copy (a :class:`ParameterError` if a value is invalid).
        """
        return replace(self, **changes)


def _field(name: str, value: float) -> dict[str, Any]:
    """``{name: value}`` as keyword arguments of :func:`dataclasses.replace` (a float field)."""
    return {name: value}


def with_overrides(vehicle: Vehicle, overrides: Mapping[str, Any]) -> Vehicle:
    """A copy of ``vehicle`` with parameters changed, validated like a file (design studies).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle to change (not changed itself).
    overrides : mapping of str to float
        Keys are symbols of :data:`PARAMETER_SPEC` (value in its SI unit, e.g. ``"ks": 1.5e6``
        in N/m) or ``"<kind><order>.<field>"`` for a flexible mode, field ``f_hz`` (Hz) or
        ``zeta`` (-), e.g. ``"bending1.f_hz": 9.22``; ``"<mode>.f_hz|zeta"`` for a mode of a
        tabulated mode set (``"fe4.f_hz": 9.5``) and ``"<equipment>.<field>"`` for an
        equipment body, field ``mass_kg`` (kg), ``k_n_m`` (N/m), ``c_ns_m`` (N s/m), ``x_m``
        or ``y_m`` (m), e.g. ``"transformer.k_n_m": 8e6``.

    Returns
    -------
    Vehicle
        The changed copy; its ``source`` says "with overrides".

    Raises
    ------
    ParameterError
        Naming the key, its value and what is valid.
    """
    check_instance("vehicle", vehicle, Vehicle, "a railride.parameters.Vehicle (load_vehicle)")
    check_instance("overrides", overrides, Mapping, "a mapping of parameter name to value")
    source = f"{vehicle.source} with overrides"
    scalars: dict[str, Any] = {}  # field name -> value (float fields)
    modes = {(m.kind, m.order): m for m in vehicle.modes}
    valid = f"a key among {', '.join(PARAMETER_SPEC)} or '<kind><order>.f_hz|zeta' with kind in {_MODE_KINDS}"
    from .carbody import ExtraOverrides

    extras = ExtraOverrides(vehicle)
    if extras.modes:
        valid += f"; '<mode>.f_hz|zeta' for the tabulated modes {extras.modes}"
    if extras.bodies:
        valid += f"; '<body>.{'|'.join(extras.BODY_FIELDS)}' for the equipment {extras.bodies}"
    for key, raw in overrides.items():
        name, _, fld = str(key).partition(".")
        kind = name.rstrip("0123456789")
        order = name[len(kind) :]
        is_mode = (
            kind in _MODE_KINDS
            and order.isdigit()
            and not order.startswith("0")
            and fld in ("f_hz", "zeta")
        )
        is_extra = key not in PARAMETER_SPEC and not is_mode and extras.takes(name, fld)
        if key not in PARAMETER_SPEC and not is_mode and not is_extra:
            raise _fail(source, f"override {key!r}", raw, valid)
        try:
            if isinstance(raw, bool):
                raise TypeError
            value = float(raw)
        except (TypeError, ValueError):
            raise _fail(source, f"override {key!r}", raw, "a number") from None
        if key in PARAMETER_SPEC:
            scalars[key] = value
            continue
        if is_extra:
            extras.set(name, fld, value)
            continue
        mode = modes.get((kind, int(order)))
        if mode is None:
            raise _fail(
                source,
                f"override {key!r}",
                raw,
                f"a mode of the vehicle: {sorted(f'{k}{o}' for k, o in modes)}",
            )
        modes[kind, int(order)] = replace(mode, **_field(fld, value))
    return replace(
        vehicle, **scalars, modes=tuple(modes.values()), **extras.fields(), source=source
    )


def moved_points(
    points: Mapping[str, FloorPoint],
    overrides: Mapping[str, Any],
    vehicle: Vehicle | None = None,
) -> dict[str, FloorPoint]:
    """A copy of ``points`` with coordinates changed.

    Parameters
    ----------
    points : mapping of str to FloorPoint
        The points to move (not changed).
    overrides : mapping of str to float
        Keys ``"<name>.x_m"`` or ``"<name>.y_m"``, values the new coordinate, m.
    vehicle : Vehicle, optional
        With a vehicle, the moved points must stay on its floor (0 <= x <= L,
        |y| <= width/2).

    Returns
    -------
    dict of str to FloorPoint
        All points, the moved ones replaced.

    Raises
    ------
    ParameterError
        Naming the key, its value and what is valid (an unknown point or field, a value that
        is not a finite number, a point off the floor).
    TypeError
        If ``points`` or ``overrides`` is not a mapping.
    """
    check_instance("points", points, Mapping, "a mapping of name to FloorPoint")
    check_instance("overrides", overrides, Mapping, "a mapping of '<name>.x_m|y_m' to a number")
    if vehicle is not None:
        check_instance("vehicle", vehicle, Vehicle, "a railride.parameters.Vehicle or None")
    out = dict(points)
    for key, raw in overrides.items():
        name, _, fld = str(key).rpartition(".")
        if name not in out or fld not in ("x_m", "y_m"):
            raise _fail(
                "points",
                f"override {key!r}",
                raw,
                f"'<name>.x_m' or '<name>.y_m' with name in {sorted(out)}",
            )
        try:
            if isinstance(raw, bool):
                raise TypeError
            value = float(raw)
        except (TypeError, ValueError):
            raise _fail("points", f"override {key!r}", raw, "a number in m") from None
        if not math.isfinite(value):
            raise _fail("points", f"override {key!r}", raw, "a finite position in m")
        moved = replace(out[name], **_field(fld, value))
        if vehicle is not None:
            vehicle.check_floor(moved.x_m, moved.y_m, f"points: override {key!r}")
        out[name] = moved
    return out


#: The file readers (:mod:`railride.parameter_files`), importable from here as before.
_FILE_NAMES = ("MAX_TABLE_BYTES", "default_modes_path", "load_modes", "load_points", "load_vehicle")


def __getattr__(name: str) -> Any:
    # PEP 562: the readers import this module, so they are looked up when first asked for
    if name in _FILE_NAMES:
        from . import parameter_files

        return getattr(parameter_files, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def parameter_table(vehicle: Vehicle) -> pd.DataFrame:
    """The vehicle's scalar parameters as a table.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.

    Returns
    -------
    DataFrame
        Columns ``symbol, value, unit, description``, one row per :data:`PARAMETER_SPEC` entry
        (values in SI units).
    """
    check_instance("vehicle", vehicle, Vehicle, "a railride.parameters.Vehicle")
    rows = [
        (f.name, getattr(vehicle, f.name), *PARAMETER_SPEC[f.name][:2])
        for f in fields(vehicle)
        if f.name in PARAMETER_SPEC
    ]
    import pandas as pd  # here: reading and checking a vehicle needs no pandas

    return pd.DataFrame(rows, columns=["symbol", "value", "unit", "description"])

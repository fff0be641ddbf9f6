"""Assembly of the linear vehicle model M X'' + C X' + K X = D Z0 (paper Eqs. 6-18).

Degrees of freedom, in this order (``Model.dof_names``):

* car body: ``zc`` (m, up), ``thc`` (rad, pitch, positive lowers the front), ``phic`` (rad,
  roll, positive lifts the right side), then the modal amplitudes ``q_b1 .. q_bN`` of the
  bending modes (m) and ``q_t1 .. q_tM`` of the torsion modes (rad);
* bogies, front then rear: ``zbf, thbf, phibf, zbr, thbr, phibr``;
* wheelsets, front (leading) to rear: ``zw1, phiw1, ..., zw4, phiw4``.

Inputs ``Z0`` (``Model.input_names``): vertical rail irregularity (m) under each wheel,
``w1_right, w1_left, ..., w4_right, w4_left``.

The matrices are assembled from spring-damper elements, each with a kinematic vector
``a`` such that the element's elongation is ``a . X - (rail input)``; ``K = sum k a a^T``,
``C = sum c a a^T`` and ``D = sum k a e_input^T``. This is the energy form of Eqs. 6-18 and
makes K and C symmetric by construction. The car body displacement field is

    w(x, y) = zc - (x - Lc) thc + sum_n X_n(x) q_bn + y (phic + sum_m T_m(x) q_tm)

with X_n the free-free bending shapes (Eq. 2) and T_m = cos(m pi x / L) (Eq. 5).

A vehicle with a tabulated mode set (:mod:`railride.modeset`: FE or measured shapes at nodes)
has, in place of the bending and torsion DOFs, one DOF ``qm_<name>`` per mode of the set, and
``w(x, y) = zc - (x - Lc) thc + y phic + sum_k Phi_k(x, y) q_k`` with ``Phi_k`` interpolated
over the node cloud at the spring seats and floor points (a point outside it is refused).
Equipment under the floor (:mod:`railride.equipment`) adds one DOF ``ze_<name>`` per body,
after the wheelsets, joined to ``w`` at its mount by a spring and a damper.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ._checks import check_instance
from .beam import bending_shape, torsion_shape
from .parameters import Vehicle

__all__ = ["BODY_PARTS", "VARIANTS", "Model", "build_model", "build_variant"]

#: Contributions to a floor point's vertical motion that an output may include.
BODY_PARTS = ("bounce", "pitch", "roll", "bending", "torsion")


@dataclass(frozen=True, eq=False)
class Model:
    """Assembled linear model (SI units). Build with :func:`build_model`.

    Attributes
    ----------
    vehicle : Vehicle
    n_bending, n_torsion : int
        Number of flexible car-body modes of each kind included (0, 0 is the rigid body).
    n_tabulated : int
        Number of modes of the vehicle's tabulated mode set included (0 or all of them).
    dof_names : tuple of str
    input_names : tuple of str
    M, C, K : ndarray, shape (n, n)
        Mass (kg, kg m^2), damping (N s/m, ...) and stiffness (N/m, ...) matrices.
    D : ndarray, shape (n, 8)
        Input matrix: generalised force per unit rail displacement (N/m, N m/m).
    """

    vehicle: Vehicle
    n_bending: int
    n_torsion: int
    dof_names: tuple[str, ...]
    input_names: tuple[str, ...]
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    D: np.ndarray
    n_tabulated: int = 0

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom (20 for the flexible series-100 body)."""
        return len(self.dof_names)

    @property
    def is_rigid(self) -> bool:
        """Whether the car body has no flexible modes (analytic or tabulated)."""
        return self.n_bending == 0 and self.n_torsion == 0 and self.n_tabulated == 0

    def index(self, name: str) -> int:
        """Position of a DOF by name.

        Parameters
        ----------
        name : str
            A DOF name of :attr:`dof_names`, e.g. ``"zc"`` or ``"q_b1"``.

        Returns
        -------
        int
            Its index in the state vector.

        Raises
        ------
        ValueError
            If the model has no such DOF (the message lists the names).
        """
        try:
            return self.dof_names.index(name)
        except ValueError:
            raise ValueError(f"dof = {name!r}: expected one of {self.dof_names}") from None

    def body_vector(self, x_m: float, y_m: float, parts: Iterable[str] = BODY_PARTS) -> np.ndarray:
        """Row vector c with c . X = vertical car-body displacement (m) at floor point (x, y).

        Parameters
        ----------
        x_m : float
            Longitudinal position from the rear end, m (0 <= x <= L).
        y_m : float
            Lateral position, m, positive to the right (|y| <= width/2).
        parts : iterable of str
            Which contributions to include, a subset of :data:`BODY_PARTS`; e.g. leaving out
            ``"roll"`` gives the rigid response without the roll motion (paper Fig. 14).
            A tabulated mode set's modes count as flexible: they are included when
            ``"bending"`` or ``"torsion"`` is.

        Returns
        -------
        ndarray, shape (n_dof,)
            The output row (m per unit of each DOF).

        Raises
        ------
        TypeError
            A coordinate that is not a number.
        ValueError
            (:class:`~railride.parameters.ParameterError`) a point off the car's floor.
        """
        parts = _check_parts(parts)
        v = self.vehicle
        x_m, y_m = v.check_floor(x_m, y_m, "floor point")
        c = np.zeros(self.n_dof)
        if "bounce" in parts:
            c[0] = 1.0
        if "pitch" in parts:
            c[1] = -(x_m - v.Lc)
        if "roll" in parts:
            c[2] = y_m
        if "bending" in parts:
            for n in range(1, self.n_bending + 1):
                c[2 + n] = float(bending_shape(n, x_m, v.L))
        if "torsion" in parts:
            for m in range(1, self.n_torsion + 1):
                c[2 + self.n_bending + m] = y_m * float(torsion_shape(m, x_m, v.L))
        if v.mode_set is not None and self.n_tabulated and parts & {"bending", "torsion"}:
            c[3 : 3 + self.n_tabulated] = v.mode_set.shape_at(x_m, y_m, "floor point")
        return c

    def roll_vector(self, x_m: float, parts: Iterable[str] = ("roll", "torsion")) -> np.ndarray:
        """Row vector c with c . X = car-body roll angle (rad) of the cross-section at x.

        Parameters
        ----------
        x_m : float
            Longitudinal position from the rear end, m (0 <= x <= L).
        parts : iterable of str
            Which contributions to include: ``"roll"`` (rigid roll) and/or ``"torsion"``.

        Returns
        -------
        ndarray, shape (n_dof,)
            The output row (rad per unit of each DOF).
        """
        parts = _check_parts(parts)
        x_m, _ = self.vehicle.check_floor(x_m, 0.0, "cross-section")
        c = np.zeros(self.n_dof)
        if "roll" in parts:
            c[2] = 1.0
        if "torsion" in parts:
            for m in range(1, self.n_torsion + 1):
                c[2 + self.n_bending + m] = float(torsion_shape(m, x_m, self.vehicle.L))
        ms = self.vehicle.mode_set
        if ms is not None and self.n_tabulated and "torsion" in parts:  # the set's roll chord
            c[3 : 3 + self.n_tabulated] = ms.roll_at(x_m)
        return c

    def dof_vector(self, name: str) -> np.ndarray:
        """Row vector selecting one DOF.

        Parameters
        ----------
        name : str
            A DOF name of :attr:`dof_names`.

        Returns
        -------
        ndarray, shape (n_dof,)
            1 at the DOF, 0 elsewhere (dimensionless).
        """
        c = np.zeros(self.n_dof)
        c[self.index(name)] = 1.0
        return c


def _check_parts(parts) -> frozenset[str]:
    if isinstance(parts, str) or not hasattr(parts, "__iter__"):
        raise TypeError(f"parts = {parts!r}: expected an iterable of names from {BODY_PARTS}")
    parts = frozenset(parts)
    bad = parts - set(BODY_PARTS)
    if bad:
        raise ValueError(f"parts = {sorted(bad)}: expected a subset of {BODY_PARTS}")
    return parts


def _count(vehicle: Vehicle, kind: str, requested: int | None) -> int:
    available = len(vehicle.modes_of(kind))
    if requested is None:
        return available
    if isinstance(requested, bool) or not isinstance(requested, (int, np.integer)):
        raise TypeError(
            f"n_{kind} = {requested!r}: expected an integer from 0 to {available} or None, "
            f"not {type(requested).__name__}"
        )
    if not 0 <= requested <= available:
        raise ValueError(
            f"n_{kind} = {requested!r}: expected an integer from 0 to {available} "
            f"(the {kind} modes listed for {vehicle.source})"
        )
    return int(requested)


def _tabulated(vehicle: Vehicle, n_bending, n_torsion) -> int:
    if vehicle.mode_set is None:
        return 0
    if n_bending is None and n_torsion is None:
        return vehicle.mode_set.n_modes
    if n_bending == 0 and n_torsion == 0 and not isinstance(n_bending, bool):
        return 0
    raise ValueError(
        f"n_bending = {n_bending!r}, n_torsion = {n_torsion!r}: the car body's modes are the "
        f"tabulated set of {vehicle.mode_set.source}, not bending and torsion modes: use all "
        "of them (None, None) or none (0, 0, the rigid body)"
    )


def build_model(
    vehicle: Vehicle, n_bending: int | None = None, n_torsion: int | None = None
) -> Model:
    """Assemble M, C, K and D for a vehicle.

    Parameters
    ----------
    vehicle : Vehicle
    n_bending, n_torsion : int, optional
        Number of bending and torsion modes to include (default: all the vehicle lists).
        ``n_bending=0, n_torsion=0`` is the rigid car body. With a tabulated mode set
        (``vehicle.mode_set``) both are None (all its modes) or both 0.

    Returns
    -------
    Model

    Raises
    ------
    TypeError
        ``vehicle`` not a :class:`~railride.parameters.Vehicle`, a count not an integer.
    ValueError
        A count outside 0 .. the number of modes of that kind the vehicle lists; a spring
        seat outside a tabulated mode set's node cloud.
    """
    v = check_instance(
        "vehicle",
        vehicle,
        Vehicle,
        "a railride.parameters.Vehicle (railride.parameters.load_vehicle)",
    )
    ntab = _tabulated(v, n_bending, n_torsion)
    nb = _count(v, "bending", None if ntab else n_bending)
    nt = _count(v, "torsion", None if ntab else n_torsion)
    bend = v.modes_of("bending")[:nb]
    tors = v.modes_of("torsion")[:nt]
    tab = v.mode_set
    tab_names = [f"qm_{name}" for name in tab.names[:ntab]] if ntab else []

    names = ["zc", "thc", "phic"] + [m.name for m in bend] + [m.name for m in tors] + tab_names
    names += ["zbf", "thbf", "phibf", "zbr", "thbr", "phibr"]
    for w in range(1, 5):
        names += [f"zw{w}", f"phiw{w}"]
    names += [e.dof for e in v.equipment]
    inputs = tuple(f"w{w}_{side}" for w in range(1, 5) for side in ("right", "left"))
    n = len(names)
    idx = {name: i for i, name in enumerate(names)}

    M = np.zeros((n, n))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    D = np.zeros((n, len(inputs)))

    # Inertia, and the free body's own modal stiffness and damping (Eqs. 10-11). A uniform
    # body has modal mass rho*A*int(X_n^2) = mc (bending_mass_ratio 1) and modal inertia
    # rho*J*int(T_m^2) = Jcx/2 (torsion_inertia_ratio 0.5): see beam.*_shape_norm.
    diag = {"zc": v.mc, "thc": v.Jcy, "phic": v.Jcx}
    for m in bend:
        diag[m.name] = v.bending_mass_ratio * v.mc
    for m in tors:
        diag[m.name] = v.torsion_inertia_ratio * v.Jcx
    for b in ("f", "r"):
        diag.update({f"zb{b}": v.mb, f"thb{b}": v.Jby, f"phib{b}": v.Jbx})
    for w in range(1, 5):
        diag.update({f"zw{w}": v.mw, f"phiw{w}": v.Jwx})
    for e in v.equipment:
        diag[e.dof] = e.mass_kg
    for name, value in diag.items():
        M[idx[name], idx[name]] = value
    for m in bend + tors:
        i = idx[m.name]
        omega = 2.0 * np.pi * m.f_hz
        K[i, i] += M[i, i] * omega**2
        C[i, i] += 2.0 * m.zeta * omega * M[i, i]
    for k, name in enumerate(tab_names):  # a tabulated mode: its modal mass, w^2 and zeta
        i = idx[name]
        omega = 2.0 * np.pi * float(tab.f_hz[k])
        M[i, i] = float(tab.modal_mass[k])
        K[i, i] += M[i, i] * omega**2
        C[i, i] += 2.0 * float(tab.zeta[k]) * omega * M[i, i]

    def element(k: float, c: float, a: np.ndarray, input_index: int | None = None) -> None:
        K[:, :] += k * np.outer(a, a)
        C[:, :] += c * np.outer(a, a)
        if input_index is not None:
            D[:, input_index] += k * a

    def body_point(x: float, y: float, what: str = "") -> np.ndarray:
        a = np.zeros(n)
        a[0] = 1.0
        a[1] = -(x - v.Lc)
        a[2] = y
        for m in bend:
            a[idx[m.name]] = float(bending_shape(m.order, x, v.L))
        for m in tors:
            a[idx[m.name]] = y * float(torsion_shape(m.order, x, v.L))
        if ntab:
            a[3 + nb + nt : 3 + nb + nt + ntab] = tab.shape_at(x, y, what)
        return a

    def rigid_point(prefix: str, dx: float, y: float, pitch: bool = True) -> np.ndarray:
        # zb - dx*thb + y*phib for a bogie (dx forward of its centre); zw + y*phiw for a wheelset.
        a = np.zeros(n)
        z, th, ph = (f"z{prefix}", f"th{prefix}", f"phi{prefix}")
        a[idx[z]] = 1.0
        if pitch:
            a[idx[th]] = -dx
        a[idx[ph]] = y
        return a

    sides = (("right", 1.0), ("left", -1.0))
    wheel = 0
    for b, x_b in zip(("f", "r"), v.bogie_x):
        for side, s in sides:  # secondary suspension (Eq. 9)
            seat = body_point(x_b, s * v.bs, f"{v.source}: secondary spring seat {b}/{side}")
            element(v.ks, v.cs, seat - rigid_point(f"b{b}", 0.0, s * v.bs))
        for dx in (v.Lw, -v.Lw):  # leading then trailing wheelset of this bogie
            wheel += 1
            for _, s in sides:  # primary suspension (Eq. 15)
                a = rigid_point(f"b{b}", dx, s * v.bp) - rigid_point(
                    f"w{wheel}", 0.0, s * v.bp, pitch=False
                )
                element(v.kp, v.cp, a)
            for side, s in sides:  # wheel-rail contact (Eq. 18)
                a = rigid_point(f"w{wheel}", 0.0, s * v.bw, pitch=False)
                element(v.khz, 0.0, a, inputs.index(f"w{wheel}_{side}"))

    for e in v.equipment:  # a body on its mounts: z_e - w(x, y)
        a = -body_point(e.x_m, e.y_m, f"{e.source}: equipment {e.name!r}")
        a[idx[e.dof]] = 1.0
        element(e.k_n_m, e.c_ns_m, a)

    for arr in (M, C, K, D):
        arr.setflags(write=False)
    return Model(v, nb, nt, tuple(names), inputs, M, C, K, D, ntab)


#: Car-body model variants: (n_bending, n_torsion, parts of the floor-point motion).
#: ``None`` means all the modes the vehicle lists. The paper's Fig. 14 uses all four.
VARIANTS: dict[str, tuple[int | None, int | None, tuple[str, ...]]] = {
    "flexible": (None, None, BODY_PARTS),
    "rigid": (0, 0, BODY_PARTS),
    "rigid_no_roll": (0, 0, tuple(p for p in BODY_PARTS if p != "roll")),
    "bending_only": (None, 0, BODY_PARTS),
}


# ---------------------------------------------------------------------------- building blocks
def build_variant(vehicle: Vehicle, variant: str) -> tuple[Model, tuple[str, ...]]:
    """The model and the floor-motion parts of a variant of :data:`VARIANTS`.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    variant : str
        A key of :data:`VARIANTS` (``flexible``, ``rigid``, ``rigid_no_roll``, ``bending_only``).

    Returns
    -------
    (Model, tuple of str)
        The model and the parts of :data:`railride.model.BODY_PARTS` its floor motion includes.

    Raises
    ------
    ValueError
        For an unknown variant.
    """
    try:
        nb, nt, parts = VARIANTS[variant]
    except KeyError:
        raise ValueError(f"variant = {variant!r}: expected one of {sorted(VARIANTS)}") from None
    return build_model(vehicle, nb, nt), parts

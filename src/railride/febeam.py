"""A finite-element model of the car body as a free-free beam: bending and torsion.

Bending: Euler-Bernoulli elements with cubic Hermite shape functions (DOFs: deflection w and
slope w' at each node) and their *consistent* mass matrix; per element of length h, bending
stiffness EI and mass per length rho A,

    K_e = EI / h^3 [[12, 6h, -12, 6h], [6h, 4h^2, -6h, 2h^2], [-12, -6h, 12, -6h],
                    [6h, 2h^2, -6h, 4h^2]]
    M_e = rho A h / 420 [[156, 22h, 54, -13h], [22h, 4h^2, 13h, -3h^2], [54, 13h, 156, -22h],
                         [-13h, -3h^2, -22h, 4h^2]].

Torsion: linear elements (DOF: the twist angle at each node) with torsional stiffness GJ and
roll inertia per length rho J, ``K_e = GJ / h [[1, -1], [-1, 1]]``,
``M_e = rho J h / 6 [[2, 1], [1, 2]]``. Nothing is constrained (free-free), so each part has
rigid-body modes at 0 Hz (bounce and pitch; roll). The eigenvalues of the consistent
formulation converge from above as h^4 (bending) and h^2 (torsion).

:func:`fe_mode_set` turns the modes into a :class:`railride.modeset.ModeSet` at nodes on
lines across the floor: a rigid cross-section moves ``w(x) + y theta(x)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .beam import bending_roots

if TYPE_CHECKING:
    from .modeset import ModeTable
    from .parameters import Vehicle

__all__ = ["FEModes", "beam_matrices", "fe_mode_set", "free_free_modes", "torsion_matrices"]


def _lengths(x_nodes_m: ArrayLike) -> np.ndarray:
    x = np.asarray(x_nodes_m, dtype=float)
    h = np.diff(x)
    if x.ndim != 1 or x.size < 2 or not np.all(h > 0):
        raise ValueError("x_nodes_m: expected at least 2 increasing node positions in m")
    return h


def beam_matrices(
    x_nodes_m: ArrayLike, ei_n_m2: ArrayLike, rho_a_kg_m: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass matrices of a free-free Euler-Bernoulli beam.

    Parameters
    ----------
    x_nodes_m : array_like (n + 1,)
        Node positions, m, increasing.
    ei_n_m2 : float or array_like (n,)
        Bending stiffness per element, N m^2.
    rho_a_kg_m : float or array_like (n,)
        Mass per length per element, kg/m.

    Returns
    -------
    (ndarray, ndarray), each (2 (n + 1), 2 (n + 1))
        K (N/m, N, N m) and M (kg, kg m, kg m^2); DOFs ``w_0, w'_0, w_1, w'_1, ...``.
    """
    h = _lengths(x_nodes_m)
    ei = np.broadcast_to(np.asarray(ei_n_m2, dtype=float), h.shape)
    ra = np.broadcast_to(np.asarray(rho_a_kg_m, dtype=float), h.shape)
    n = 2 * (h.size + 1)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for e, (he, eie, rae) in enumerate(zip(h, ei, ra)):
        k = (eie / he**3) * np.array(
            [
                [12, 6 * he, -12, 6 * he],
                [6 * he, 4 * he**2, -6 * he, 2 * he**2],
                [-12, -6 * he, 12, -6 * he],
                [6 * he, 2 * he**2, -6 * he, 4 * he**2],
            ]
        )
        m = (rae * he / 420.0) * np.array(
            [
                [156, 22 * he, 54, -13 * he],
                [22 * he, 4 * he**2, 13 * he, -3 * he**2],
                [54, 13 * he, 156, -22 * he],
                [-13 * he, -3 * he**2, -22 * he, 4 * he**2],
            ]
        )
        s = slice(2 * e, 2 * e + 4)
        K[s, s] += k
        M[s, s] += m
    return K, M


def torsion_matrices(
    x_nodes_m: ArrayLike, gj_n_m2: ArrayLike, rho_j_kg_m: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass matrices of a free-free torsion bar (linear elements).

    Parameters
    ----------
    x_nodes_m : array_like (n + 1,)
        Node positions, m, increasing.
    gj_n_m2 : float or array_like (n,)
        Torsional stiffness per element, N m^2.
    rho_j_kg_m : float or array_like (n,)
        Roll inertia per length per element, kg m.

    Returns
    -------
    (ndarray, ndarray), each (n + 1, n + 1)
        K (N m/rad) and M (kg m^2) for the twist angles at the nodes.
    """
    h = _lengths(x_nodes_m)
    gj = np.broadcast_to(np.asarray(gj_n_m2, dtype=float), h.shape)
    rj = np.broadcast_to(np.asarray(rho_j_kg_m, dtype=float), h.shape)
    n = h.size + 1
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for e, (he, g, r) in enumerate(zip(h, gj, rj)):
        K[e : e + 2, e : e + 2] += (g / he) * np.array([[1.0, -1.0], [-1.0, 1.0]])
        M[e : e + 2, e : e + 2] += (r * he / 6.0) * np.array([[2.0, 1.0], [1.0, 2.0]])
    return K, M


def free_free_modes(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Modes of ``K - w^2 M``: frequencies (Hz, increasing) and mass-normalised vectors.

    Parameters
    ----------
    K, M : ndarray (n, n)
        Symmetric stiffness (positive semi-definite; N/m, N/rad, N m/rad by DOF) and mass
        (positive definite; kg, kg m, kg m^2) matrices.

    Returns
    -------
    (ndarray (n,), ndarray (n, n))
        ``f_hz`` (rigid-body modes come out near 0, the sign of a round-off negative
        eigenvalue kept) and the vectors as columns, ``phi^T M phi = 1``.
    """
    from scipy.linalg import eigh

    lam, phi = eigh(K, M)
    return np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * np.pi), phi


@dataclass(frozen=True)
class FEModes:
    """The beam's section properties chosen to match a vehicle (all SI).

    Attributes
    ----------
    ei_n_m2, gj_n_m2 : float
        Bending and torsional stiffness, N m^2.
    rho_a_kg_m, rho_j_kg_m : ndarray (n,)
        Mass and roll inertia per length per element, kg/m and kg m.
    """

    ei_n_m2: float
    gj_n_m2: float
    rho_a_kg_m: np.ndarray
    rho_j_kg_m: np.ndarray


def fe_mode_set(
    vehicle: Vehicle,
    n_elements: int,
    n_bending: int,
    n_torsion: int,
    y_lines_m: ArrayLike | None = None,
    mass_profile: ArrayLike | None = None,
    zeta: float | None = None,
    rigid: bool = True,
) -> tuple[ModeTable, FEModes]:
    """The free-free FE modes of a beam like the vehicle's car body, as a mode set.

    EI is chosen so that a *uniform* beam of the body's mass and length has the vehicle's
    first bending frequency (``EI = w_1^2 rho A L^4 / (beta_1 L)^4``), GJ so that a uniform
    bar of roll inertia ``Jcx / L`` per length has its first torsion frequency
    (``GJ = (w_t1 L / pi)^2 Jcx / L``). ``mass_profile`` redistributes mass and roll inertia
    along the body (same totals).

    Parameters
    ----------
    vehicle : Vehicle
        Length ``L``, ``mc``, ``Jcx`` and the first bending and torsion modes (frequency, and
        the damping ratios given to the FE modes of each kind and order where it lists them).
    n_elements : int
        Elements along the body (equal lengths), >= 2.
    n_bending, n_torsion : int
        Flexible modes of each kind kept, >= 0.
    y_lines_m : array_like, optional
        Lateral positions of the node lines, m (default: 5 lines across the width).
    mass_profile : array_like (n_elements,), optional
        Relative mass per length of each element, dimensionless (scaled to the total
        ``mc``); default uniform.
    zeta : float, optional
        Damping ratio (dimensionless) of modes the vehicle does not list (default: its last one of the kind).
    rigid : bool
        Include the three rigid-body modes (bounce, pitch, roll; near 0 Hz), as an FE
        export would.

    Returns
    -------
    (ModeTable, FEModes)
        Modes named ``fe<k>`` by increasing frequency (rigid ones first, |f| ~ 1e-6 Hz),
        mass-normalised (``modal_mass`` 1), unchecked as an FE export is
        (:meth:`railride.modeset.ModeTable.to_mode_set` checks and drops the rigid ones), and
        the section properties used.

    Raises
    ------
    ValueError
        If ``n_elements`` < 2.
    """
    from .modeset import ModeTable

    n_elements = int(n_elements)
    if n_elements < 2:
        raise ValueError(f"n_elements = {n_elements!r}: expected >= 2")
    L = vehicle.L
    x = np.linspace(0.0, L, n_elements + 1)
    prof = np.ones(n_elements) if mass_profile is None else np.asarray(mass_profile, float)
    prof = prof / prof.mean()
    rho_a = vehicle.mc / L * prof
    rho_j = vehicle.Jcx / L * prof
    b1 = vehicle.modes_of("bending")[0]
    t1 = vehicle.modes_of("torsion")[0]
    ei = (2 * np.pi * b1.f_hz) ** 2 * (vehicle.mc / L) * L**4 / bending_roots(1)[0] ** 4
    gj = (2 * np.pi * t1.f_hz * L / np.pi) ** 2 * vehicle.Jcx / L
    fb, pb = free_free_modes(*beam_matrices(x, ei, rho_a))
    ft, pt = free_free_modes(*torsion_matrices(x, gj, rho_j))
    y = (
        np.linspace(-vehicle.width / 2, vehicle.width / 2, 5)
        if y_lines_m is None
        else np.asarray(y_lines_m, dtype=float)
    )
    xx, yy = (a.ravel() for a in np.meshgrid(x, y, indexing="ij"))

    def damping(kind: str, order: int) -> float:
        listed = vehicle.modes_of(kind)
        if order >= 1 and order <= len(listed):
            return listed[order - 1].zeta
        return float(zeta) if zeta is not None else listed[-1].zeta

    rows = []  # (f_hz, zeta, shape at the nodes); bending 0, 1 and torsion 0 are rigid
    for k in range(0 if rigid else 2, 2 + n_bending):
        zeta_k = damping("bending", k - 1) if k >= 2 else 0.0
        rows.append((fb[k], zeta_k, np.repeat(pb[0::2, k], y.size)))
    for k in range(0 if rigid else 1, 1 + n_torsion):
        zeta_k = damping("torsion", k) if k >= 1 else 0.0
        rows.append((ft[k], zeta_k, yy * np.repeat(pt[:, k], y.size)))
    rows.sort(key=lambda r: r[0])
    table = ModeTable(
        tuple(f"fe{k + 1}" for k in range(len(rows))),
        np.array([r[0] for r in rows]),
        np.array([r[1] for r in rows]),
        np.ones(len(rows)),
        np.arange(1, xx.size + 1),
        np.column_stack([xx, yy]),
        np.array([r[2] for r in rows]),
    )
    return table, FEModes(float(ei), float(gj), rho_a, rho_j)

"""The model's first-order form in modal coordinates and its first-order-hold
discretisation: the pieces of :mod:`railride.simulate`'s recursion that depend on the model
only (not on the track, the speed or the record).

:func:`state_space` gives ``x' = A x + B u``, :func:`modal_form` its eigen-decomposition
(the modes kept, their poles, input and output projections), :func:`foh_coefficients` the
exact first-order-hold recursion coefficients per pole and :func:`transient_s` how long a
start-up transient lasts. Everything here is importable from :mod:`railride.simulate` too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .model import Model
from .simulate_comfort import _positive

__all__ = [
    "TRANSIENT_TOL",
    "ModalForm",
    "acceleration_rows",
    "foh_coefficients",
    "modal_form",
    "state_space",
    "transient_s",
]

#: Relative decay after which a start-up transient counts as gone.
TRANSIENT_TOL = 1e-6


def state_space(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """First-order form ``x' = A x + B u`` of the model, ``x = [X, X']``.

    Parameters
    ----------
    model : Model
        The assembled model.

    Returns
    -------
    A : ndarray (2n, 2n)
        1/s and 1/s^2 blocks: ``[[0, I], [-M^-1 K, -M^-1 C]]``.
    B : ndarray (2n, 8)
        ``[[0], [M^-1 D]]``, generalised acceleration per metre of rail input (1/s^2).
    """
    n = model.n_dof
    minv_k = np.linalg.solve(model.M, model.K)
    minv_c = np.linalg.solve(model.M, model.C)
    minv_d = np.linalg.solve(model.M, model.D)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -minv_k
    a[n:, n:] = -minv_c
    b = np.zeros((2 * n, model.D.shape[1]))
    b[n:] = minv_d
    return a, b


def acceleration_rows(model: Model, rows: ArrayLike) -> np.ndarray:
    """State-output rows ``C_a`` with ``c X'' = C_a x`` for displacement rows ``c``.

    Parameters
    ----------
    model : Model
    rows : array_like (k, n_dof)
        Displacement output rows (``model.body_vector``, ``model.roll_vector``), m/m or rad/m
        per generalised coordinate.

    Returns
    -------
    ndarray (k, 2n)
        ``c [-M^-1 K, -M^-1 C]``.

    Raises
    ------
    ValueError
        If an output has a direct feed-through ``c M^-1 D`` from the rail inputs (a row that
        involves a wheelset coordinate): the simulator relies on there being none.
    """
    c = np.atleast_2d(np.asarray(rows, dtype=float))
    if c.shape[1] != model.n_dof:
        raise ValueError(f"rows have {c.shape[1]} columns: expected n_dof = {model.n_dof}")
    minv_d = np.linalg.solve(model.M, model.D)
    if np.any(np.abs(c @ minv_d) > 1e-12 * (np.abs(c) @ np.abs(minv_d))):
        raise ValueError(
            "rows: an output has a direct feed-through from the rail inputs (c M^-1 D != 0); "
            "only car-body and bogie coordinates can be simulated as accelerations"
        )
    a, _ = state_space(model)
    n = model.n_dof
    return c @ a[n:]


@dataclass(frozen=True, eq=False)
class ModalForm:
    """The first-order system in modal coordinates, one entry per simulated mode.

    Attributes
    ----------
    model : Model
    poles : ndarray complex (m,)
        ``lambda`` (1/s): the member with ``Im > 0`` of each conjugate pair, and the real poles.
    weight : ndarray (m,)
        2 for a conjugate pair (its partner is the complex conjugate), 1 for a real pole.
    inputs : ndarray complex (m, 8)
        Modal input matrix ``(V^-1 B)`` rows of the simulated modes (1/s^2 per m).
    right : ndarray complex (2n, m)
        Right eigenvectors of the simulated modes (columns of ``V``).
    left : ndarray complex (m, 2n)
        The matching rows of ``V^-1`` (left eigenvectors, normalised by ``left @ right = I``).
    """

    model: Model
    poles: np.ndarray
    weight: np.ndarray
    inputs: np.ndarray
    right: np.ndarray
    left: np.ndarray

    def output_matrix(self, state_rows: ArrayLike) -> np.ndarray:
        """Complex matrix ``G`` with ``y = Re(G eta)`` for state-output rows.

        Parameters
        ----------
        state_rows : array_like (k, 2n)
            State-output rows (output unit per unit of state, e.g. :func:`acceleration_rows`).

        Returns
        -------
        ndarray complex (k, m)
            ``G``, weighted 2 for conjugate pairs (output unit per unit of modal coordinate).
        """
        rows = np.atleast_2d(np.asarray(state_rows, dtype=float))
        return (rows @ self.right) * self.weight[None, :]

    def modal_state(self, x: ArrayLike) -> np.ndarray:
        """Modal coordinates ``(V^-1 x)`` of the simulated modes for a real state.

        Parameters
        ----------
        x : array_like (2n,)
            State ``[X, X']`` (m, rad; m/s, rad/s).

        Returns
        -------
        ndarray complex (m,)
            The modal coordinates eta.
        """
        return self.left @ np.asarray(x, dtype=float)

    @property
    def slowest_decay(self) -> float:
        """Smallest ``-Re lambda`` (1/s): the decay rate of the slowest mode."""
        return float(np.min(-self.poles.real))


def modal_form(model: Model) -> ModalForm:
    """Diagonalise ``A`` once.

    ``scipy.linalg.eig``; ``V^-1`` inverted once, its rows being the left eigenvectors, so
    ``V^-1 B`` and initial states need no further solve.

    Parameters
    ----------
    model : Model
        The assembled model.

    Returns
    -------
    ModalForm

    Raises
    ------
    ValueError
        If a pole is not strictly stable (a free rigid-body motion), the conjugate pairs cannot
        be matched, or the eigenvector matrix is too ill-conditioned for a modal simulation.
    """
    a, b = state_space(model)
    from scipy import linalg  # here: a run refused for its size never needs scipy.linalg

    lam, v = linalg.eig(a)
    if np.any(lam.real >= 0):
        raise ValueError(
            f"model has a pole with Re >= 0 ({lam[np.argmax(lam.real)]!r} 1/s): the time-domain "
            "simulation needs every mode damped (no free rigid-body motion)"
        )
    cond = np.linalg.cond(v)
    if not np.isfinite(cond) or cond > 1e10:
        raise ValueError(f"eigenvector matrix condition {cond:.3g}: modal simulation not reliable")
    v_inv = np.linalg.inv(v)
    beta = v_inv @ b
    scale = np.abs(lam)
    is_real = np.abs(lam.imag) <= 1e-12 * scale
    keep = ((lam.imag > 0) & ~is_real) | is_real
    order = np.argsort(np.abs(lam[keep]))
    lam_k = lam[keep][order]
    real_k = is_real[keep][order]
    lam_k = np.where(real_k, lam_k.real + 0j, lam_k)
    weight = np.where(real_k, 1.0, 2.0)
    if int(weight.sum()) != lam.size:
        raise ValueError("poles: conjugate pairs could not be matched")
    return ModalForm(
        model=model,
        poles=lam_k,
        weight=weight,
        inputs=beta[keep][order],
        right=v[:, keep][:, order],
        left=v_inv[keep][order],
    )


def foh_coefficients(poles: ArrayLike, h_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact first-order-hold recursion coefficients of ``eta' = lambda eta + q(t)``.

    ``eta_{k+1} = mu eta_k + b1 q_k + b0 q_{k+1}`` for ``q`` linear between samples h apart.

    Parameters
    ----------
    poles : array_like complex (m,)
        ``lambda``, 1/s.
    h_s : float
        Sample interval, s (> 0).

    Returns
    -------
    mu, b0, b1 : ndarray complex (m,)
        ``mu = e^{lambda h}``, ``b0 = h phi2(lambda h)``, ``b1 = h (phi1 - phi2)(lambda h)`` (s).
    """
    h = _positive(h_s, "h_s", "s")
    lam = np.atleast_1d(np.asarray(poles, dtype=complex))
    mu, b0, b1 = (np.empty(lam.size, dtype=complex) for _ in range(3))
    block = np.zeros((3, 3), dtype=complex)
    block[0, 1] = block[1, 2] = 1.0
    from scipy import linalg

    for i, z in enumerate(lam * h):
        block[0, 0] = z
        e = linalg.expm(block)
        mu[i], phi1, phi2 = e[0, 0], e[0, 1], e[0, 2]
        b0[i] = h * phi2
        b1[i] = h * (phi1 - phi2)
    return mu, b0, b1


def transient_s(model: Model | ModalForm, tol: float = TRANSIENT_TOL) -> float:
    """Time in which the slowest mode's free response decays by ``tol``: ``ln(1/tol)/sigma``.

    Parameters
    ----------
    model : Model or ModalForm
        The model (or its modal form).
    tol : float
        Relative decay (dimensionless, 0 < tol < 1).

    Returns
    -------
    float
        The time, s.

    Raises
    ------
    ValueError
        For ``tol`` outside (0, 1).
    """
    modal = model if isinstance(model, ModalForm) else modal_form(model)
    if not 0 < tol < 1:
        raise ValueError(f"tol = {tol!r}: expected 0 < tol < 1")
    return math.log(1.0 / tol) / modal.slowest_decay

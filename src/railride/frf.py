"""Frequency response of the vehicle model (paper Eqs. 19-20) and its modes.

``H(f) = (-M w^2 + j w C + K)^-1`` with ``w = 2 pi f``; the receptance from the eight rail
inputs is ``Hd = H D`` (m per m of rail irregularity, rad per m for rotations). Everything is
vectorised over the frequency array; nothing here depends on the train speed.

Two formulations are provided:

* :func:`receptance`: a batched direct solve of the second-order system (exact);
* :class:`PoleResidue`: the first-order state-space model diagonalised once,
  ``H(w) = sum_k R_k / (j w - lambda_k)``; after one eigendecomposition any output is
  evaluated at any number of frequencies for ``O(2n)`` operations per frequency and output.
  It also gives the damped poles used to build peak-resolving frequency grids.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .model import Model

if TYPE_CHECKING:
    import pandas as pd


__all__ = ["POLE_RESIDUE_RTOL", "PoleResidue", "modes", "omega", "output_frf", "receptance"]

#: PoleResidue of each live Model (models are immutable; keys vanish with their model).
_POLE_RESIDUES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

_CHUNK = 4096  # frequencies per batched solve: bounds memory to ~ CHUNK * n^2 complex values


def omega(f_hz: ArrayLike) -> np.ndarray:
    """Angular frequency from frequency; the one place 2*pi*f is formed.

    Parameters
    ----------
    f_hz : array_like
        Frequency, Hz.

    Returns
    -------
    ndarray
        Angular frequency, rad/s.
    """
    return 2.0 * np.pi * np.asarray(f_hz, dtype=float)


def _check_freq(f_hz) -> np.ndarray:
    if f_hz is None or isinstance(f_hz, (str, bytes, bool)):
        raise TypeError(f"f_hz = {f_hz!r}: expected frequencies in Hz (a 1-D array of numbers)")
    try:
        f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(f"f_hz = {f_hz!r}: expected frequencies in Hz (numbers)") from None
    if f.ndim != 1 or f.size == 0:
        raise ValueError(f"f_hz has shape {np.shape(f_hz)}: expected a non-empty 1-D array (Hz)")
    bad = ~np.isfinite(f) | (f < 0)
    if np.any(bad):
        raise ValueError(f"f_hz = {float(f[bad][0])!r}: expected finite frequencies >= 0 Hz")
    return f


def check_model(model, name: str = "model") -> Model:
    """``model`` if it is a :class:`railride.model.Model`, else ``TypeError`` naming ``name``."""
    if not isinstance(model, Model):
        raise TypeError(f"{name} = {model!r}: expected a railride.model.Model (build_model)")
    return model


def check_output_rows(model: Model, outputs, name: str = "outputs") -> np.ndarray:
    """Output rows as a (n_out, n_dof) float array; ``ValueError``/``TypeError`` naming ``name``
    (and the row) for a wrong shape or non-finite values."""
    try:
        rows = np.atleast_2d(np.asarray(outputs, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(
            f"{name} = {outputs!r}: expected output rows, numbers of shape (n_out, {model.n_dof})"
        ) from None
    if rows.ndim != 2 or rows.shape[1] != model.n_dof or rows.shape[0] == 0:
        raise ValueError(
            f"{name} has shape {np.shape(outputs)}: expected (n_out, {model.n_dof}), one value per "
            f"degree of freedom of the model ({model.n_dof} DOFs; Model.body_vector makes rows)"
        )
    if not np.all(np.isfinite(rows)):
        i = int(np.flatnonzero(~np.all(np.isfinite(rows), axis=1))[0])
        raise ValueError(f"{name}[{i}]: not finite; expected finite output-row coefficients")
    return rows


def receptance(model: Model, f_hz: ArrayLike, outputs: np.ndarray | None = None) -> np.ndarray:
    """Receptance from the 8 rail inputs, by direct solve at every frequency.

    Parameters
    ----------
    model : Model
        The assembled model (:func:`railride.model.build_model`).
    f_hz : array_like, shape (Nf,)
        Frequencies, Hz (>= 0).
    outputs : ndarray, shape (n_out, n_dof), optional
        Output rows, dimensionless weights of the DOFs (e.g. from :meth:`Model.body_vector`);
        default: all DOFs.

    Returns
    -------
    ndarray, complex, shape (Nf, n_out, 8)
        Displacement per unit rail displacement (m/m, rad/m). Multiply by ``-(2 pi f)^2``
        for acceleration.
    """
    check_model(model)
    f = _check_freq(f_hz)
    w = omega(f)
    out_rows = np.eye(model.n_dof) if outputs is None else check_output_rows(model, outputs)
    result = np.empty((f.size, out_rows.shape[0], model.D.shape[1]), dtype=complex)
    for start in range(0, f.size, _CHUNK):
        ws = w[start : start + _CHUNK, None, None]
        dyn = model.K - ws**2 * model.M + 1j * ws * model.C
        x = np.linalg.solve(dyn, np.broadcast_to(model.D, (ws.shape[0],) + model.D.shape))
        result[start : start + _CHUNK] = out_rows @ x
    return result


@dataclass(frozen=True, eq=False)
class PoleResidue:
    """The model's first-order state-space form, diagonalised once.

    ``x' = A x + B u`` with ``x = [X, X']``, ``A = [[0, I], [-M^-1 K, -M^-1 C]]``,
    ``B = [[0], [M^-1 D]]``; ``A = V diag(lambda) V^-1``. Build with :meth:`from_model`.

    Attributes
    ----------
    poles : ndarray, complex, shape (2n,)
        Eigenvalues lambda_k (1/s).
    left : ndarray, complex, shape (n, 2n)
        Displacement part of the right eigenvectors, V[:n] (dimensionless: the eigenvectors'
        scale cancels against ``right``).
    right : ndarray, complex, shape (2n, 8)
        V^-1 B (the rail inputs' projection on the modes, 1/s^2 per m of rail displacement).
    max_error : float
        Largest relative difference of the pole-residue receptance from the direct solve at a
        few test frequencies (dimensionless); see :attr:`accurate`.
    """

    poles: np.ndarray
    left: np.ndarray
    right: np.ndarray
    max_error: float = 0.0

    @classmethod
    def from_model(cls, model: Model) -> PoleResidue:
        """The diagonalised state-space form of ``model``.

        Computed once per model object: models are immutable, and a sweep needs it for its grid
        and for its response.

        Parameters
        ----------
        model : Model
            The assembled model (:func:`railride.model.build_model`).

        Returns
        -------
        PoleResidue
            The cached form of this model.
        """
        check_model(model)
        cached = _POLE_RESIDUES.get(model)
        if cached is None:
            cached = _POLE_RESIDUES[model] = cls._diagonalise(model)
        return cached

    @classmethod
    def _diagonalise(cls, model: Model) -> PoleResidue:
        n = model.n_dof
        minv_k = np.linalg.solve(model.M, model.K)
        minv_c = np.linalg.solve(model.M, model.C)
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv_k, -minv_c]])
        b = np.vstack([np.zeros_like(model.D), np.linalg.solve(model.M, model.D)])
        from scipy import linalg  # here: scipy.linalg costs 0.1-0.3 s to import

        lam, vec = linalg.eig(a)
        right = np.linalg.solve(vec, b)
        pr = cls(lam, vec[:n], right)
        object.__setattr__(pr, "max_error", _pole_residue_error(model, pr))
        return pr

    @property
    def accurate(self) -> bool:
        """Whether the diagonalisation reproduces the direct solve to :data:`POLE_RESIDUE_RTOL`
        (an ill-conditioned eigenvector basis, e.g. a nearly rigid element, loses digits)."""
        return self.max_error <= POLE_RESIDUE_RTOL

    def residues(self, outputs: np.ndarray) -> np.ndarray:
        """Residues R_k of the given output rows.

        Parameters
        ----------
        outputs : ndarray, shape (n_out, n_dof)
            Output rows (dimensionless weights of the DOFs, e.g. :meth:`Model.body_vector`).

        Returns
        -------
        ndarray, complex, shape (2n, n_out, 8)
            R_k such that the receptance is ``sum_k R_k / (j w - lambda_k)`` (m/m, rad/m).
        """
        c = np.atleast_2d(outputs) @ self.left  # (n_out, 2n)
        return np.einsum("ok,ki->koi", c, self.right)

    def evaluate(self, f_hz: ArrayLike, outputs: np.ndarray) -> np.ndarray:
        """Receptance of the output rows; equals :func:`receptance`.

        Parameters
        ----------
        f_hz : array_like, shape (Nf,)
            Frequencies, Hz (>= 0).
        outputs : ndarray, shape (n_out, n_dof)
            Output rows (dimensionless weights of the DOFs).

        Returns
        -------
        ndarray, complex, shape (Nf, n_out, 8)
            Displacement per unit rail displacement (m/m, rad/m).
        """
        f = _check_freq(f_hz)
        r = self.residues(outputs)
        inv = 1.0 / (1j * omega(f)[:, None] - self.poles[None, :])  # (Nf, 2n)
        return np.tensordot(inv, r, axes=(1, 0))


#: Largest relative difference between the pole-residue form and the direct solve that
#: :func:`railride.response.wheel_transfer` accepts before it falls back to the direct solve.
POLE_RESIDUE_RTOL = 1e-9


def _pole_residue_error(model: Model, pr: PoleResidue) -> float:
    """Largest relative difference of ``pr`` from the direct solve at a few frequencies: the
    undamped pole frequencies, between them and beyond (a cheap check of the eigenvectors'
    conditioning; a stiff, nearly rigid element makes the basis ill-conditioned)."""
    fk = np.abs(pr.poles) / (2 * np.pi)
    fk = np.unique(np.round(fk[np.isfinite(fk) & (fk > 0)], 9))
    if fk.size == 0:
        return 0.0
    f = np.unique(np.concatenate([np.geomspace(fk.min() / 3, fk.max() * 3, 7), fk[::3]]))
    with np.errstate(all="ignore"):  # a failed diagonalisation shows as nan: not accurate
        direct = receptance(model, f)
        fast = pr.evaluate(f, np.eye(model.n_dof))
        scale = np.max(np.abs(direct), axis=1, keepdims=True)  # per frequency and input
        err = np.max(np.abs(fast - direct) / np.where(scale > 0, scale, 1.0))
    return float(err) if np.isfinite(err) else float("inf")


def output_frf(
    model: Model, f_hz: ArrayLike, outputs: np.ndarray, derivative: int = 2
) -> np.ndarray:
    """Receptance (``derivative=0``), mobility (1) or accelerance (2) of output rows.

    Parameters
    ----------
    model : Model
        The assembled model.
    f_hz : array_like, shape (Nf,)
        Frequencies, Hz (>= 0).
    outputs : ndarray, shape (n_out, n_dof)
        Output rows (dimensionless weights of the DOFs).
    derivative : {0, 1, 2}
        Time derivatives of the response: 0 displacement, 1 velocity, 2 acceleration.

    Returns
    -------
    ndarray, complex, shape (Nf, n_out, 8)
        Response per unit rail displacement times ``(j w)^d`` (m/m, 1/s, 1/s^2 for a
        translation; rad/m ... for a rotation).

    Raises
    ------
    ValueError
        If ``derivative`` is not 0, 1 or 2.
    """
    if isinstance(derivative, bool) or derivative not in (0, 1, 2):
        raise ValueError(f"derivative = {derivative!r}: expected 0, 1 or 2")
    f = _check_freq(f_hz)
    h = receptance(model, f, outputs)
    return h * ((1j * omega(f)) ** derivative)[:, None, None]


# ---------------------------------------------------------------------------- modes
_GROUP_NAMES = {
    "zc": "car-body bounce",
    "thc": "car-body pitch",
    "phic": "car-body roll",
}


def _ordinal(k: int) -> str:
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(k, f"{k}th")


def _mode_name(model: Model, shape: np.ndarray) -> str:
    """A readable name from the DOF group that holds most of the mode's kinetic energy."""
    energy = shape**2 * np.diag(model.M)
    names = model.dof_names
    groups: dict[str, list[int]] = {}
    for i, dof in enumerate(names):
        if dof in _GROUP_NAMES:
            key = _GROUP_NAMES[dof]
        elif dof.startswith("q_b"):
            key = f"car-body {_ordinal(int(dof[3:]))} bending"
        elif dof.startswith("q_t"):
            key = f"car-body {_ordinal(int(dof[3:]))} torsion"
        elif dof.startswith("qm_"):
            key = f"car-body mode {dof[3:]}"
        elif dof.startswith("ze_"):
            key = f"equipment {dof[3:]}"
        elif dof.startswith(("zb", "thb", "phib")):
            key = "bogie " + {"z": "bounce", "t": "pitch", "p": "roll"}[dof[0]]
        else:
            key = "wheelset " + ("bounce" if dof.startswith("z") else "roll")
        groups.setdefault(key, []).append(i)
    best = max(groups, key=lambda g: energy[groups[g]].sum())
    members = groups[best]
    if len(members) > 1:  # say how the bogies / wheelsets move relative to each other
        amp = shape[members]
        ref = amp[np.argmax(np.abs(amp))]
        signs = "".join(
            "0" if abs(a) < 1e-2 * abs(ref) else ("+" if a * ref > 0 else "-") for a in amp
        )
        return f"{best} [{signs}]"
    return best


def min_cost_assignment(cost: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of a minimum-cost assignment (each row to a different column).

    The shortest augmenting path method with row and column potentials (the Hungarian method
    in its O(n^2 m) form): one row added at a time, the columns' reduced costs updated as
    arrays. It pairs the undamped modes with the damped poles in :func:`modes`, where the
    matrices are 2n x 2n for n degrees of freedom, and saves importing ``scipy.optimize``
    (0.1-0.3 s) in every process that names modes; the same problem as
    ``scipy.optimize.linear_sum_assignment``, checked against it in the tests.

    Parameters
    ----------
    cost : array_like (n, m), n <= m
        Finite costs, any unit.

    Returns
    -------
    rows, cols : ndarray of int (n,)
        ``rows`` is ``0, ..., n - 1``; row ``rows[k]`` is assigned column ``cols[k]``, and the
        sum of ``cost[rows, cols]`` is the least over all assignments.

    Raises
    ------
    ValueError
        If ``cost`` is not a 2-D array with no more rows than columns, or not finite.
    """
    a = np.asarray(cost, dtype=float)
    if a.ndim != 2 or a.shape[0] > a.shape[1] or not np.all(np.isfinite(a)):
        raise ValueError(
            f"cost: expected a finite 2-D array with rows <= columns, got shape {a.shape}"
        )
    n, m = a.shape
    u = np.zeros(n)  # row potentials
    v = np.zeros(m + 1)  # column potentials; column m is the virtual start column
    owner = np.full(m + 1, -1)  # row assigned to each column (-1: free)
    for i in range(n):
        owner[m] = i
        j0 = m
        min_red = np.full(m, np.inf)  # least reduced cost to reach each column
        way = np.full(m, -1)  # the column before it on that path
        used = np.zeros(m + 1, dtype=bool)
        while True:
            used[j0] = True
            i0 = owner[j0]
            free = ~used[:m]
            red = a[i0] - u[i0] - v[:m]
            better = free & (red < min_red)
            min_red[better] = red[better]
            way[better] = j0
            j1 = int(np.flatnonzero(free)[np.argmin(min_red[free])])
            delta = min_red[j1]
            done = np.flatnonzero(used)
            u[owner[done]] += delta
            v[done] -= delta
            min_red[free] -= delta
            j0 = j1
            if owner[j0] < 0:
                break
        while j0 != m:  # augment along the path back to the start column
            j1 = int(way[j0])
            owner[j0] = owner[j1]
            j0 = j1
    cols = np.empty(n, dtype=int)
    taken = np.flatnonzero(owner[:m] >= 0)
    cols[owner[taken]] = taken
    return np.arange(n), cols


def modes(model: Model) -> pd.DataFrame:
    """Natural frequencies, damping ratios and names of all modes of the model.

    The undamped modes come from ``K phi = w^2 M phi``; each is matched (by the modal
    assurance criterion on the displacement part) to a damped pole pair of the state-space
    model, from which ``zeta = -Re(lambda)/|lambda|`` (underdamped), or to two real poles
    (overdamped: ``w = sqrt(l1 l2)``, ``zeta = -(l1 + l2)/(2 w)``).

    Parameters
    ----------
    model : Model
        The assembled model (:func:`railride.model.build_model`).

    Returns
    -------
    DataFrame
        One row per mode, by increasing undamped frequency: ``mode``, ``name``,
        ``f_undamped_hz``, ``f_damped_hz`` (NaN when overdamped), ``zeta``.

    Raises
    ------
    ValueError
        When the eigen-analysis gives a non-finite or negative natural frequency or damping
        ratio (a model with a mechanism, negative stiffness, or parameters so far apart in
        magnitude that the eigenvalues are lost in round-off): such a table is never returned.
    """
    check_model(model)
    from scipy import linalg

    w2, phi = linalg.eigh(model.K, model.M)
    _check_eigenvalues(model, w2)
    f_und = np.sqrt(np.clip(w2, 0.0, None)) / (2.0 * np.pi)
    pr = PoleResidue.from_model(model)
    lam = pr.poles
    vec = pr.left
    scale = np.max(np.abs(lam))
    complex_idx = np.where(lam.imag > 1e-9 * scale)[0]
    real_idx = np.where(np.abs(lam.imag) <= 1e-9 * scale)[0]
    cols = list(complex_idx) + list(complex_idx) + list(real_idx)
    n = model.n_dof
    mass = model.M
    mac = np.empty((n, len(cols)))
    for j, k in enumerate(cols):
        v = vec[:, k]
        num = np.abs(phi.T @ mass @ v) ** 2
        mac[:, j] = num / (np.einsum("ij,ij->j", phi, mass @ phi) * np.real(np.conj(v) @ mass @ v))
    rows_dup = np.concatenate([np.arange(n), np.arange(n)])
    ri, ci = min_cost_assignment(1.0 - mac[rows_dup])
    assigned: dict[int, list[int]] = {}
    for r, c in zip(rows_dup[ri], ci):
        assigned.setdefault(int(r), []).append(cols[c])
    records = []
    for i in range(n):
        ks = assigned.get(i, [])
        if len(ks) == 2 and ks[0] == ks[1] and ks[0] in complex_idx:
            lk = lam[ks[0]]
            zeta = -lk.real / abs(lk)
            f_d = lk.imag / (2 * np.pi)
        elif len(ks) == 2 and all(k in real_idx for k in ks):
            l1, l2 = lam[ks[0]].real, lam[ks[1]].real
            wn = np.sqrt(l1 * l2)
            zeta = -(l1 + l2) / (2 * wn)
            f_d = np.nan
        else:  # pairing failed: Rayleigh estimate from the undamped shape
            p = phi[:, i]
            zeta = (p @ model.C @ p) / (2 * np.sqrt(w2[i]) * (p @ mass @ p))
            f_d = np.nan
        if not (np.isfinite(zeta) and zeta >= -1e-8):  # below zero beyond round-off
            raise ValueError(
                f"{model.vehicle.source}: mode {i + 1} ({_mode_name(model, phi[:, i])}, "
                f"{f_und[i]:.4g} Hz) has damping ratio zeta = {float(zeta):.4g}: expected a finite "
                "zeta >= 0; check the damping parameters and the magnitudes of the vehicle file"
            )
        records.append((i + 1, _mode_name(model, phi[:, i]), f_und[i], f_d, zeta))
    import pandas as pd

    return pd.DataFrame(records, columns=["mode", "name", "f_undamped_hz", "f_damped_hz", "zeta"])


def _check_eigenvalues(model: Model, w2: np.ndarray) -> None:
    """Refuse undamped eigenvalues that are not finite or not positive: every degree of freedom
    of this model is held by springs (no rigid-body mode), so w^2 <= 0 means a negative
    stiffness or magnitudes lost in round-off."""
    scale = float(np.max(np.abs(w2))) if np.all(np.isfinite(w2)) else np.inf
    bad = ~np.isfinite(w2) | (w2 <= 0)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"{model.vehicle.source}: undamped eigenvalue {i + 1} is w^2 = {float(w2[i]):.4g} 1/s^2: "
            "expected a finite value > 0; the model has a mechanism, a negative stiffness or "
            "parameters so far apart in magnitude that its modes are lost in round-off "
            f"(largest w^2 = {scale:.3g} 1/s^2)"
        )

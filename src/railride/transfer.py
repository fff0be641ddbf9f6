"""Speed-independent transfer functions of outputs from each wheelset (paper Eqs. 21-22).

For every output and wheelset, :class:`WheelTransfer` holds the response to a unit *common*
input (both rails up, ``Zv``) and to a unit *difference* input (right up, left down, ``Zc``) at
that wheelset, ``Hs_w = H_wR + H_wL`` and ``Ha_w = H_wR - H_wL``. They do not depend on the
speed: a sweep evaluates them once (:func:`wheel_transfer`) and applies the wheelset delays
per speed (:mod:`railride.response`, :mod:`railride.integrals`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .frf import PoleResidue, _check_freq, check_model, check_output_rows, omega, receptance
from .model import Model

__all__ = ["WheelTransfer", "wheel_transfer"]

_QUANTITY_DERIVATIVE = {"displacement": 0, "velocity": 1, "acceleration": 2}


@dataclass(frozen=True, eq=False)
class WheelTransfer:
    """Speed-independent transfer functions of some outputs from each wheelset.

    Attributes
    ----------
    f_hz : ndarray (Nf,)
        Frequencies, Hz.
    names : tuple of str
        Output names (e.g. floor points).
    common : ndarray complex (Nf, n_out, Nw)
        Response per metre of common rail input (both rails) at each wheelset.
    diff : ndarray complex (Nf, n_out, Nw)
        Response per metre of difference input (right +1, left -1) at each wheelset.
    wheel_x_m : ndarray (Nw,)
        Wheelset positions (m), in the model's order (leading first).
    quantity : str
        "displacement", "velocity" or "acceleration" (of the output rows' unit).
    """

    f_hz: np.ndarray
    names: tuple[str, ...]
    common: np.ndarray
    diff: np.ndarray
    wheel_x_m: np.ndarray
    quantity: str

    def select(self, names: Iterable[str]) -> WheelTransfer:
        """The transfer functions of some of the outputs.

        Parameters
        ----------
        names : iterable of str
            Output names, a subset of :attr:`names` (in the order wanted).

        Returns
        -------
        WheelTransfer
            Same frequencies and wheelsets, only these outputs.
        """
        idx = [self.names.index(n) for n in names]
        return WheelTransfer(
            self.f_hz,
            tuple(names),
            self.common[:, idx],
            self.diff[:, idx],
            self.wheel_x_m,
            self.quantity,
        )


def wheel_transfer(
    model: Model,
    f_hz: ArrayLike,
    outputs: dict[str, np.ndarray],
    quantity: str = "acceleration",
    method: str = "pole-residue",
) -> WheelTransfer:
    """Speed-independent wheelset transfer functions of output rows.

    Parameters
    ----------
    model : Model
    f_hz : array_like (Nf,)
        Frequencies, Hz.
    outputs : dict of str to ndarray (n_dof,)
        Output rows, e.g. ``{"A": model.body_vector(12.25, 0)}``.
    quantity : {"displacement", "velocity", "acceleration"}
        Time derivative of the output returned.
    method : {"pole-residue", "direct"}
        Pole-residue evaluation (fast) or a direct solve at every frequency (reference).

    Returns
    -------
    WheelTransfer
        Common and difference transfer functions of each output from each wheelset.

    Raises
    ------
    ValueError
        For an unknown quantity or method.
    TypeError
        If ``outputs`` is not a non-empty dict.
    """
    check_model(model)
    if quantity not in _QUANTITY_DERIVATIVE:
        raise ValueError(f"quantity = {quantity!r}: expected one of {tuple(_QUANTITY_DERIVATIVE)}")
    if not isinstance(outputs, dict) or not outputs:
        raise TypeError(
            f"outputs = {outputs!r}: expected a non-empty dict of name -> output row "
            "(e.g. {'A': model.body_vector(12.25, 0.0)})"
        )
    f = _check_freq(f_hz)
    rows = np.empty((len(outputs), model.n_dof))
    for i, (name, row) in enumerate(outputs.items()):
        rows[i] = check_output_rows(model, row, f"outputs[{name!r}]")[0]
    if method == "pole-residue":
        pr = PoleResidue.from_model(model)
        # an ill-conditioned eigenvector basis (a nearly rigid element) loses digits: then the
        # direct solve, which does not (frf.POLE_RESIDUE_RTOL)
        h = pr.evaluate(f, rows) if pr.accurate else receptance(model, f, rows)
    elif method == "direct":
        h = receptance(model, f, rows)
    else:
        raise ValueError(f"method = {method!r}: expected 'pole-residue' or 'direct'")
    h = h * ((1j * omega(f)) ** _QUANTITY_DERIVATIVE[quantity])[:, None, None]
    right, left = h[:, :, 0::2], h[:, :, 1::2]  # inputs are w1_right, w1_left, w2_right, ...
    x = np.asarray(model.vehicle.wheelset_x, dtype=float)
    return WheelTransfer(f, tuple(outputs), right + left, right - left, x, quantity)

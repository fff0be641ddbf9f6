"""Free-free beam modes. Oracles: the published roots of cos(bL)cosh(bL) = 1, the
asymptote (n + 1/2) pi, and orthogonality/normalisation integrals by adaptive quadrature."""

import numpy as np
import pytest
from scipy.integrate import quad

from railride.beam import (
    bending_roots,
    bending_shape,
    bending_shape_norm,
    torsion_shape,
    torsion_shape_norm,
)

L = 24.5


def test_roots_match_tabulated_values():
    # Oracle: tabulated free-free roots (Blevins, Formulas for natural frequency, Table 8-1),
    # printed to 9 decimals, so 1e-9 absolute.
    np.testing.assert_allclose(
        bending_roots(3), [4.730040745, 7.853204624, 10.995607838], atol=1e-9
    )


def test_tabulated_roots_equal_the_root_finder():
    # Oracle: Brent's method on the scaled characteristic function (beam._solve_root), the
    # path every root beyond the table takes. Both stop within xtol + rtol |z| (1e-15 +
    # 1e-15 * 40) of the same simple root (slope |sin z| ~ 1), so they agree to ~1e-13.
    from railride.beam import ROOTS_TABULATED, _solve_root

    n = len(ROOTS_TABULATED)
    solved = np.array([_solve_root(k) for k in range(n + 2)])
    np.testing.assert_allclose(ROOTS_TABULATED, solved[:n], rtol=0, atol=1e-13)
    np.testing.assert_array_equal(bending_roots(n + 2)[n:], solved[n:])  # beyond: solved


def test_roots_solve_the_characteristic_equation_and_approach_asymptote():
    roots = bending_roots(12)
    assert np.all(np.abs(np.cos(roots) - 1 / np.cosh(roots)) < 1e-14)
    # Oracle: bL_n -> (n + 1/2) pi with error ~ 2 e^{-bL}: below 1e-6 from the 5th root on.
    asym = (np.arange(1, 13) + 0.5) * np.pi
    assert np.all(np.abs(roots[4:] - asym[4:]) < 1e-6)
    assert np.all(np.diff(roots) > 3.0)


@pytest.mark.parametrize("order", [1, 2, 3, 6])
def test_bending_shape_normalisation_and_orthogonality(order):
    shape = lambda x: bending_shape(order, x, L)
    norm = quad(lambda x: shape(x) ** 2, 0, L, limit=400, epsabs=1e-12)[0]
    assert norm == pytest.approx(bending_shape_norm(order, L), rel=1e-9)
    # orthogonal to the rigid-body motions (translation and rotation) and to other modes
    assert abs(quad(shape, 0, L, limit=400)[0]) < 1e-9 * L
    assert abs(quad(lambda x: shape(x) * (x - L / 2), 0, L, limit=400)[0]) < 1e-9 * L**2
    other = 1 if order != 1 else 2
    cross = quad(lambda x: shape(x) * bending_shape(other, x, L), 0, L, limit=400)[0]
    assert abs(cross) < 1e-9 * L
    # free ends: |X| = 2 at both ends, symmetric/antisymmetric about the centre
    assert shape(0.0) == pytest.approx(2.0, abs=1e-12)
    assert shape(L) == pytest.approx(2.0 * (-1) ** (order + 1), abs=1e-9)
    x = np.linspace(0, L, 11)
    np.testing.assert_allclose(shape(L - x), (-1) ** (order + 1) * shape(x), atol=1e-9)


def test_bending_shape_satisfies_beam_equation():
    # Oracle: X'''' = b^4 X and the free-end conditions X'' = X''' = 0, by finite differences.
    b = bending_roots(2)[1] / L
    h = 1e-2
    x = np.linspace(3.0, 20.0, 7)
    x4 = (
        bending_shape(2, x + 2 * h, L)
        - 4 * bending_shape(2, x + h, L)
        + 6 * bending_shape(2, x, L)
        - 4 * bending_shape(2, x - h, L)
        + bending_shape(2, x - 2 * h, L)
    ) / h**4
    np.testing.assert_allclose(x4, b**4 * bending_shape(2, x, L), atol=2e-4 * b**4 * 2)
    end = np.array([0.0, h, 2 * h, 3 * h])
    y = bending_shape(2, end, L)
    second = (2 * y[0] - 5 * y[1] + 4 * y[2] - y[3]) / h**2
    assert abs(second) < 1e-3 * b**2


def test_torsion_shapes():
    for order in (1, 2, 3):
        norm = quad(lambda x, k=order: torsion_shape(k, x, L) ** 2, 0, L)[0]
        assert norm == pytest.approx(torsion_shape_norm(order, L), rel=1e-12)
        assert abs(quad(lambda x, k=order: torsion_shape(k, x, L), 0, L)[0]) < 1e-10
    assert torsion_shape(1, L / 2, L) == pytest.approx(0.0, abs=1e-15)


def test_bad_orders():
    # n_modes = 0 is valid (a rigid body has no flexible root); anything but an integer >= 0 is
    # refused with the parameter named (a bool is not a mode count)
    assert bending_roots(0).shape == (0,)
    for bad in (-1, 2.5, True, "3"):
        with pytest.raises(ValueError, match="n_modes"):
            bending_roots(bad)
    with pytest.raises(ValueError, match="order"):
        bending_shape(0, 1.0, L)
    with pytest.raises(ValueError, match="order"):
        torsion_shape(0, 1.0, L)

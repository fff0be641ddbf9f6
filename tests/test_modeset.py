"""Tabulated mode sets (railride.modeset) and the FE beam (railride.febeam).

Oracles:
* the free-free Euler-Bernoulli beam's closed form (Eq. 2: beta_n L roots of
  cos cosh = 1, frequencies in the ratio (beta_n / beta_1)^2) and the bar's cos(m pi x / L)
  modes (frequencies m f_t1): the FE eigenvalues converge to them at the consistent
  elements' known rates, h^4 (cubic Hermite) and h^2 (linear);
* the analytic model (railride.model with Eq. 2 / Eq. 5 shapes): an imported FE set's ride
  index converges to it, and the analytic shapes sampled on a grid give it within the
  linear interpolation's error bound R^2/2 M2 (Waldron 1998);
* invariance: shapes scaled by s with modal mass scaled by s^2 describe the same body.
"""

from dataclasses import replace

import numpy as np
import pytest

from railride import track
from railride.beam import bending_roots, bending_shape
from railride.febeam import beam_matrices, fe_mode_set, free_free_modes, torsion_matrices
from railride.model import build_model
from railride.modeset import (
    ModeSet,
    is_mode_set_file,
    load_mode_set,
    read_mode_csv,
    sample_beam_modes,
    write_mode_csv,
    write_mode_uff,
)
from railride.parameters import ParameterError, with_overrides
from railride.ride import ride_grid, ride_sweep

SPEEDS = np.array([200.0, 300.0]) / 3.6
SPEC = track.by_name("paper_table1")


def _index(vehicle, points):
    model = build_model(vehicle)
    grid = ride_grid(model, v_min_m_s=SPEEDS.min())
    return ride_sweep(model, grid, points, SPEC, SPEEDS, "partial")["index"].to_numpy()


def _uniform_reference(vehicle):
    """The analytic vehicle whose 2nd bending mode is the uniform beam's (the FE beam's EI is
    fitted to the 1st; the paper's 15.12 Hz is a measured value no uniform beam has)."""
    r = bending_roots(2)
    f1 = vehicle.modes_of("bending")[0].f_hz
    return with_overrides(vehicle, {"bending2.f_hz": f1 * (r[1] / r[0]) ** 2})


def _as_tabulated(vehicle, mode_set):
    return replace(vehicle, modes=(), mode_set=mode_set)


# ---------------------------------------------------------------------------- the FE beam
def test_fe_beam_frequencies_converge_to_the_closed_form_at_h4_and_h2(vehicle):
    r = bending_roots(3)
    f1 = vehicle.modes_of("bending")[0].f_hz
    exact_b = f1 * (r / r[0]) ** 2
    exact_t = vehicle.modes_of("torsion")[0].f_hz * np.arange(1, 3)
    err_b, err_t = [], []
    for n in (14, 28, 56):
        _, props = fe_mode_set(vehicle, n, 0, 0)  # the section properties fitted to f_b1, f_t1
        x = np.linspace(0, vehicle.L, n + 1)
        fb = free_free_modes(*beam_matrices(x, props.ei_n_m2, props.rho_a_kg_m))[0][2:5]
        ft = free_free_modes(*torsion_matrices(x, props.gj_n_m2, props.rho_j_kg_m))[0][1:3]
        assert np.all(fb >= exact_b) and np.all(ft >= exact_t)  # consistent mass: from above
        err_b.append(fb / exact_b - 1)
        err_t.append(ft / exact_t - 1)
    # halving h divides the error by 2^4 = 16 (bending), 2^2 = 4 (torsion); asymptotic to 5 %
    rate_b = np.log2(np.array(err_b[1]) / np.array(err_b[2]))
    rate_t = np.log2(np.array(err_t[0]) / np.array(err_t[1]))
    np.testing.assert_allclose(rate_b, 4.0, atol=0.2)
    np.testing.assert_allclose(rate_t, 2.0, atol=0.1)


def test_fe_beam_shapes_converge_to_eq2(vehicle):
    L = vehicle.L
    for n, tol in ((14, 2e-3), (56, 2e-5)):
        x = np.linspace(0, L, n + 1)
        _, phi = free_free_modes(*beam_matrices(x, 1e9, vehicle.mc / L))
        for order in (1, 2):
            w = phi[0::2, order + 1]  # after bounce and pitch
            w = w * np.sqrt(vehicle.mc) * np.sign(w[0])  # mass mc, X(0) > 0: Eq. 2's scaling
            # nodal errors of cubic Hermite modes are O(h^4): 2e-3 at 14 and 16^-1 of it at 56
            np.testing.assert_allclose(w, bending_shape(order, x, L), atol=tol * 2)


def test_torsion_bar_matches_the_closed_form():
    x = np.linspace(0, 10.0, 201)
    f, _ = free_free_modes(*torsion_matrices(x, 4.0, 1.0))
    # cos(m pi x / L), f = m / (2 L) sqrt(GJ / rho J): h^2 convergence, 1.6e-5 rel at 200
    np.testing.assert_allclose(f[1:3], np.arange(1, 3) / 20.0 * 2.0, rtol=1e-4)
    assert abs(f[0]) < 1e-6


def test_fe_ride_index_converges_to_the_analytic_model(vehicle, points, tmp_path):
    """Imported through CSV: the index error falls as h^2 (the torsion elements' rate); node
    positions at multiples of L/14 hold every floor point and seat, so no interpolation
    error enters."""
    ref = _index(_uniform_reference(vehicle), points)
    errors = []
    for n in (28, 56, 112):
        table, _ = fe_mode_set(vehicle, n, 2, 1)
        write_mode_csv(table, tmp_path / f"fe{n}.csv")
        ms = load_mode_set(tmp_path / f"fe{n}.csv")
        assert len(ms.dropped) == 3 and ms.n_modes == 3
        errors.append(np.max(np.abs(_index(_as_tabulated(vehicle, ms), points) / ref - 1)))
    assert errors[-1] < 2e-4
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.15)


def test_uff_and_csv_of_one_fe_set_agree(vehicle, points, tmp_path):
    table, _ = fe_mode_set(vehicle, 56, 2, 1)
    write_mode_csv(table, tmp_path / "fe.csv")
    write_mode_uff(table, tmp_path / "fe.unv")
    a = load_mode_set(tmp_path / "fe.csv")
    b = load_mode_set(tmp_path / "fe.unv")
    assert b.names == ("mode4", "mode5", "mode6") and len(b.dropped) == 3  # UFF: by number
    # dataset 55 carries 6 significant digits (E13.5): 5e-6 relative per value
    np.testing.assert_allclose(b.f_hz, a.f_hz, rtol=5e-6)
    np.testing.assert_allclose(b.shapes, a.shapes, rtol=0, atol=5e-6 * np.abs(a.shapes).max())
    ia = _index(_as_tabulated(vehicle, a), points)
    ib = _index(_as_tabulated(vehicle, b), points)
    # the index follows the values to first order: a few times their rounding
    np.testing.assert_allclose(ib, ia, rtol=5e-5)


def test_uff_nodes_from_dataset_15_read_as_from_2411(vehicle, tmp_path):
    """Older exports give the nodes as dataset 15: the same set as with 2411 (both written by
    pyuff, the modes' datasets 55 identical)."""
    import pyuff

    table, _ = fe_mode_set(vehicle, 14, 2, 1, rigid=False)
    write_mode_uff(table, tmp_path / "a.unv")
    uff = pyuff.UFF(str(tmp_path / "a.unv"))
    sets = uff.read_sets()
    n = table.node_ids.size
    nodes15 = pyuff.prepare_15(
        node_nums=table.node_ids.astype(int),
        def_cs=np.zeros(n, dtype=int),
        disp_cs=np.zeros(n, dtype=int),
        color=np.ones(n, dtype=int),
        x=table.node_xy_m[:, 0],
        y=table.node_xy_m[:, 1],
        z=np.zeros(n),
        return_full_dict=True,
    )
    out = pyuff.UFF(str(tmp_path / "b.unv"))
    out.write_sets(nodes15, mode="overwrite")
    for ds in sets:
        if ds["type"] == 55:
            out.write_sets(ds, mode="add")
    a, b = load_mode_set(tmp_path / "a.unv"), load_mode_set(tmp_path / "b.unv")
    assert "    15\n" in (tmp_path / "b.unv").read_text() and b.names == a.names
    np.testing.assert_array_equal(b.node_ids, a.node_ids)
    np.testing.assert_allclose(b.node_xy_m, a.node_xy_m, rtol=0, atol=5e-6 * vehicle.L)
    np.testing.assert_array_equal(b.shapes, a.shapes)


# ---------------------------------------------------------------------------- sampled shapes
def _second_derivative_bound(vehicle, mode_set, k, x0, y0, radius):
    """max over directions of |d^2 w / ds^2| near (x0, y0), from the analytic shapes:
    bending X_n'' (y-independent), torsion y T'' and T' (finite differences of the closed
    form on a fine grid; w_yy = 0 for both)."""
    name = mode_set.names[k]
    L = vehicle.L
    xs = np.linspace(max(0, x0 - radius), min(L, x0 + radius), 401)
    h = 1e-3
    if name.startswith("b"):
        n = int(name[1:])
        d2 = (
            bending_shape(n, xs + h, L) - 2 * bending_shape(n, xs, L) + bending_shape(n, xs - h, L)
        ) / h**2
        return float(np.max(np.abs(d2)))
    m = int(name[1:])
    t1 = m * np.pi / L
    ymax = abs(y0) + radius
    # Hessian [[y T'', T'], [T', 0]]: its norm is at most |y T''| + |T'|
    return float(ymax * t1**2 + t1)


def test_sampled_analytic_shapes_are_interpolated_within_the_bound(vehicle, points):
    """Shapes at the points and seats within R^2/2 M2 of the closed form."""
    x = np.linspace(0, vehicle.L, 41)  # 0.6125 m: the seats at 3.5 and 21 m fall between nodes
    y = np.linspace(-vehicle.width / 2, vehicle.width / 2, 5)
    ms = sample_beam_modes(vehicle, x, y)
    targets = [(p.x_m, p.y_m) for p in points.values()]
    targets += [(xb, s * vehicle.bs) for xb in vehicle.bogie_x for s in (1, -1)]
    targets += [(11.9, 0.4), (5.0, -1.3)]
    worst = 0.0
    for xp, yp in targets:
        got = ms.shape_at(xp, yp)
        r = ms.cell_radius(xp, yp)
        for k, name in enumerate(ms.names):
            n = int(name[1:])
            exact = (
                bending_shape(n, xp, vehicle.L)
                if name.startswith("b")
                else yp * np.cos(n * np.pi * xp / vehicle.L)
            )
            bound = r**2 / 2 * _second_derivative_bound(vehicle, ms, k, xp, yp, 2 * r)
            assert abs(got[k] - exact) <= bound * (1 + 1e-9) + 1e-12, (name, xp, yp)
            worst = max(worst, bound / np.abs(ms.shapes[k]).max())
    assert worst < 0.02  # the grid is fine enough for the index test below to mean something


def test_sampled_analytic_shapes_give_the_analytic_index(vehicle, points):
    """The index within the interpolation error: the output row and the seat forces each carry
    at most eps (the largest bound relative to the mode's amplitude), so to first order a
    flexible contribution, and the r.m.s. of the sum, changes by at most 2 eps."""
    x = np.linspace(0, vehicle.L, 41)
    y = np.linspace(-vehicle.width / 2, vehicle.width / 2, 5)
    ms = sample_beam_modes(vehicle, x, y)
    eps = 0.0
    pts = [(p.x_m, p.y_m) for p in points.values()]
    pts += [(xb, s * vehicle.bs) for xb in vehicle.bogie_x for s in (1, -1)]
    for xp, yp in pts:
        r = ms.cell_radius(xp, yp)
        for k in range(ms.n_modes):
            m2 = _second_derivative_bound(vehicle, ms, k, xp, yp, 2 * r)
            eps = max(eps, r**2 / 2 * m2 / np.abs(ms.shapes[k]).max())
    ref = _index(vehicle, points)
    got = _index(_as_tabulated(vehicle, ms), points)
    assert np.max(np.abs(got / ref - 1)) <= 2 * eps
    assert np.max(np.abs(got / ref - 1)) > 0  # the seats are not nodes: a real approximation


def test_mass_normalised_equals_unnormalised(vehicle, points):
    x = np.linspace(0, vehicle.L, 50)
    y = np.linspace(-vehicle.width / 2, vehicle.width / 2, 5)
    ms = sample_beam_modes(vehicle, x, y)
    normed = ms.scaled(1 / np.sqrt(ms.modal_mass))
    np.testing.assert_allclose(normed.modal_mass, 1.0, rtol=1e-14)
    a = _index(_as_tabulated(vehicle, ms), points)
    b = _index(_as_tabulated(vehicle, normed), points)
    # the same physical model in other coordinates: equal to round-off (eigen-solve, 1e-9)
    np.testing.assert_allclose(b, a, rtol=1e-9)


def test_a_nodal_grid_reproduces_the_model_rows_exactly_at_nodes(vehicle):
    x = np.linspace(0, vehicle.L, 15)  # nodes at multiples of L/14: A, C, E and the seats
    y = np.array([-vehicle.width / 2, -vehicle.bs, 0.0, vehicle.bs, vehicle.width / 2])
    ms = sample_beam_modes(vehicle, x, y)
    a = build_model(vehicle)
    b = build_model(_as_tabulated(vehicle, ms))
    np.testing.assert_allclose(b.K, a.K, rtol=1e-12, atol=1e-9 * np.abs(a.K).max())
    np.testing.assert_allclose(b.M, a.M, rtol=1e-14)
    np.testing.assert_allclose(b.body_vector(21.0, 1.1), a.body_vector(21.0, 1.1), atol=1e-12)
    np.testing.assert_allclose(b.roll_vector(21.0), a.roll_vector(21.0), atol=1e-12)


# ---------------------------------------------------------------------------- the model
def test_points_and_seats_outside_the_cloud_are_refused(vehicle):
    x = np.linspace(2.0, 22.0, 21)
    y = np.linspace(-1.0, 1.0, 3)
    ms = sample_beam_modes(vehicle, x, y)
    with pytest.raises(ParameterError, match=r"secondary spring seat .*outside the node cloud"):
        build_model(_as_tabulated(vehicle, ms))
    ms = sample_beam_modes(vehicle, np.linspace(0, vehicle.L, 30), np.linspace(-1.2, 1.2, 3))
    model = build_model(_as_tabulated(vehicle, ms))
    with pytest.raises(ParameterError, match=r"floor point \(x = 24.5, y = 1.69 m\) lies outside"):
        model.body_vector(24.5, 1.69)


def test_counts_of_a_tabulated_body(vehicle):
    ms = sample_beam_modes(vehicle, np.linspace(0, vehicle.L, 30), np.linspace(-1.69, 1.69, 3))
    v = _as_tabulated(vehicle, ms)
    model = build_model(v)
    assert model.n_tabulated == 3 and not model.is_rigid
    assert model.dof_names[3:6] == ("qm_b1", "qm_b2", "qm_t1")
    assert build_model(v, 0, 0).is_rigid
    with pytest.raises(ValueError, match="tabulated set"):
        build_model(v, 1, None)
    with pytest.raises(ParameterError, match="none with a tabulated mode set"):
        replace(vehicle, mode_set=ms)


def test_file_kind_is_told_by_extension_and_content(tmp_path, vehicle):
    ms = sample_beam_modes(vehicle, np.linspace(0, vehicle.L, 10), [-1.0, 1.0])
    write_mode_csv(ms, tmp_path / "a.csv")
    write_mode_uff(ms, tmp_path / "b.unv")
    (tmp_path / "b.txt").write_bytes((tmp_path / "b.unv").read_bytes())
    assert is_mode_set_file(tmp_path / "a.csv") and is_mode_set_file(tmp_path / "b.txt")
    assert not is_mode_set_file("data/vehicles/shinkansen100_modes.csv")
    assert load_mode_set(tmp_path / "b.txt").names == ("mode1", "mode2", "mode3")
    assert read_mode_csv(tmp_path / "a.csv").names == ms.names


def test_modeset_checks_its_own_arrays():
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    ok = dict(
        names=("a",),
        f_hz=[5.0],
        zeta=[0.01],
        modal_mass=[1.0],
        node_ids=np.array([1, 2, 3]),
        node_xy_m=xy,
        shapes=[[1.0, 0.0, 0.0]],
    )
    assert ModeSet(**ok).n_modes == 1
    with pytest.raises(ParameterError, match="f_hz has 2 values for 1 modes"):
        ModeSet(**{**ok, "f_hz": [5.0, 6.0]})

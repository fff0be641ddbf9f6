"""Equipment under the floor (railride.equipment) and the absorber chart (railride.absorber).

Oracles: continuity in the mass (a vanishing body changes nothing), the rigid-mount limit
(the body's mass added to the car body's mass matrix at its mount, M + m b b^T, an
independent formulation; for a body at the centre of mass of a rigid car body, the closed
form mc + m), and Den Hartog's optimum absorber of an undamped mode under a harmonic force
(the classical two-DOF formula, and the same system as build_model assembles it from a
tabulated mode and an equipment body).
"""

from dataclasses import replace

import numpy as np
import pytest

from railride import track
from railride.absorber import harmonic_peak, ride_tuning_chart, tuning_chart
from railride.equipment import Equipment, den_hartog, load_equipment, mount_for
from railride.frf import modes
from railride.model import build_model
from railride.modeset import ModeSet
from railride.parameters import ParameterError
from railride.ride import ride_grid, ride_sweep

SPEEDS = np.array([200.0, 300.0]) / 3.6
SPEC = track.by_name("paper_table1")


def _index(model, points):
    grid = ride_grid(model, v_min_m_s=SPEEDS.min())
    return ride_sweep(model, grid, points, SPEC, SPEEDS, "partial")["index"].to_numpy()


def test_vanishing_mass_leaves_every_index_unchanged(vehicle, points):
    # m = 1e-9 kg on a 5 Hz mount: its force on the body is O(m / mc) = 6e-14 of the motion
    tiny = Equipment("speck", 12.25, 0.5, 1e-9, *mount_for(1e-9, 5.0, 0.1))
    a = _index(build_model(vehicle), points)
    b = _index(build_model(replace(vehicle, equipment=(tiny,))), points)
    np.testing.assert_allclose(b, a, rtol=1e-9)


def test_rigid_mount_equals_the_mass_added_at_the_mount(vehicle, points):
    m, x, y = 3000.0, 9.0, 0.6
    f_mount = 3000.0  # Hz: the mount's compliance changes the response by (f / f_mount)^2
    stiff = Equipment("box", x, y, m, *mount_for(m, f_mount, 0.0))
    with_box = build_model(replace(vehicle, equipment=(stiff,)))
    bare = build_model(vehicle)
    b = bare.body_vector(x, y)
    added = replace(bare, M=bare.M + m * np.outer(b, b))  # independent: the mass on the body
    # below 30 Hz (where Wb and the track put the index) (30/3000)^2 = 1e-4; the lightly damped
    # 2nd bending (Q ~ 170) amplifies the shift of its peak in the integral by ~ its half-width
    np.testing.assert_allclose(_index(with_box, points), _index(added, points), rtol=1e-3)


def test_rigid_mount_at_the_centre_of_mass_is_a_heavier_rigid_body(vehicle):
    m = 3000.0
    stiff = Equipment("box", vehicle.Lc, 0.0, m, *mount_for(m, 3000.0, 0.0))
    a = modes(build_model(replace(vehicle, equipment=(stiff,)), 0, 0))
    b = modes(build_model(vehicle.with_(mc=vehicle.mc + m), 0, 0))
    fa = a[a["name"] == "car-body bounce"]["f_undamped_hz"].iloc[0]
    fb = b[b["name"] == "car-body bounce"]["f_undamped_hz"].iloc[0]
    # closed form: bounce on the suspension with the mass mc + m; the mount's (f/f_mount)^2
    assert fa == pytest.approx(fb, rel=1e-5)


@pytest.mark.parametrize("mu", [0.05, 0.1])
def test_den_hartog_optimum_within_the_chart_grid_step(mu):
    """Den Hartog's fixed-point formulas against the equal-peak optimum the chart finds: they
    differ by less than one grid step for mu <= 0.1 (the peak is flat in zeta near it)."""
    big_m, f0 = 16900.0, 9.84
    f_ratio, zeta = den_hartog(mu)
    step_f, step_z = 0.01 * f0, 0.02
    f = np.linspace(0.6 * f0, 1.4 * f0, 8001)  # 0.001 f0: the peaks resolved
    chart = tuning_chart(
        np.arange(0.80, 1.0001, 0.01) * f0,
        np.arange(step_z, 0.3001, step_z),
        lambda fm, z: harmonic_peak(big_m, f0, mu * big_m, fm, z, f),
    )
    best = chart[chart["optimum"]].iloc[0]
    assert chart["optimum"].sum() == 1
    assert abs(best["f_mount_hz"] - f_ratio * f0) <= step_f
    assert abs(best["zeta_mount"] - zeta) <= step_z
    # Den Hartog's fixed points: no tuning peaks below sqrt(1 + 2 / mu); the grid's best comes
    # within the cost of a step off the optimum (a few per cent)
    floor = np.sqrt(1 + 2 / mu)
    assert floor * (1 - 1e-9) <= best["value"] <= 1.05 * floor


def _floor_mode(vehicle, f_hz, modal_mass):
    """One undamped local floor mode between the bogies, sin(pi (x - x_r) / (x_f - x_r)),
    zero outside: on a node grid with lines at the bogie centres and y = +-bs the secondary
    seats are on zero-valued edges, so the suspension adds nothing to the mode's row."""
    x_r, x_f = sorted(vehicle.bogie_x)
    x = np.linspace(0.0, vehicle.L, 29)  # 0.875 m: 3.5, 9.625, 12.25 and 21 m are grid lines
    y = np.array([-vehicle.width / 2, -vehicle.bs, 0.0, vehicle.bs, vehicle.width / 2])
    xx, yy = np.meshgrid(x, y, indexing="ij")
    inside = (xx > x_r) & (xx < x_f)
    w = np.where(inside, np.sin(np.pi * (xx - x_r) / (x_f - x_r)), 0.0)
    return ModeSet(
        ("floor1",),
        [f_hz],
        [0.0],
        [modal_mass],
        np.arange(1, xx.size + 1),
        np.column_stack([xx.ravel(), yy.ravel()]),
        w.reshape(1, -1),
    )


@pytest.mark.parametrize("mu", [0.05, 0.1])
def test_den_hartog_optimum_from_the_assembled_model(vehicle, mu):
    """The same test through build_model: a tabulated floor mode (undamped) carrying an
    equipment body at a node where the shape is X = sin(3.5 pi / 10) = 0.891, so that the mass
    ratio is m X^2 / m_mode. The primary is the mode alone (the rigid body and bogies held:
    their rows and columns removed), forced harmonically on its modal coordinate.

    Oracles: the mode-and-body block of M, K, C equals Den Hartog's system written out
    (diag(m_mode, m); k and c on the relative motion z_e - X q), to round-off; its peak equals
    harmonic_peak's with the absorber mass m X^2 (1e-9: two formulations of one 2x2 solve);
    and the chart's optimum over the model lies within one grid step of den_hartog(mu)."""
    f0, big_m = 12.0, 5000.0
    ms = _floor_mode(vehicle, f0, big_m)
    x_e = 9.625
    shape = float(ms.shape_at(x_e, 0.0)[0])
    assert shape == pytest.approx(np.sin(np.pi * (x_e - 3.5) / 17.5), rel=1e-12)
    m = mu * big_m / shape**2
    body = Equipment("box", x_e, 0.0, m, *mount_for(m, 0.9 * f0, 0.1))
    base = replace(vehicle, modes=(), mode_set=ms, equipment=(body,))
    f = np.linspace(0.6 * f0, 1.4 * f0, 8001)
    w = 2 * np.pi * f[:, None, None]

    def block(fm, z):
        model = build_model(replace(base, equipment=(body.tuned(fm, z),)))
        i = [model.index("qm_floor1"), model.index("ze_box")]
        return tuple(a[np.ix_(i, i)] for a in (model.M, model.K, model.C))

    def peak(fm, z):
        mm, kk, cc = block(fm, z)
        x = np.linalg.solve(kk - w**2 * mm + 1j * w * cc, np.array([1.0, 0.0]))[..., 0]
        return float(np.max(np.abs(x)) * k0)  # per static deflection F / K of the mode

    k0 = big_m * (2 * np.pi * f0) ** 2
    mm, kk, cc = block(0.9 * f0, 0.1)
    k, c = mount_for(m, 0.9 * f0, 0.1)
    rel = np.array([[shape**2, -shape], [-shape, 1.0]])
    np.testing.assert_allclose(mm, np.diag([big_m, m]), rtol=1e-14, atol=0)
    np.testing.assert_allclose(kk, np.diag([k0, 0.0]) + k * rel, rtol=1e-12, atol=1e-9 * k0)
    np.testing.assert_allclose(cc, c * rel, rtol=1e-12, atol=1e-9 * c)
    assert peak(0.9 * f0, 0.1) == pytest.approx(
        harmonic_peak(big_m, f0, m * shape**2, 0.9 * f0, 0.1, f), rel=1e-9
    )

    f_ratio, zeta = den_hartog(mu)
    step_f, step_z = 0.01 * f0, 0.02
    chart = tuning_chart(
        np.arange(0.80, 1.0001, 0.01) * f0, np.arange(step_z, 0.3001, step_z), peak
    )
    best = chart[chart["optimum"]].iloc[0]
    assert abs(best["f_mount_hz"] - f_ratio * f0) <= step_f
    assert abs(best["zeta_mount"] - zeta) <= step_z
    floor = np.sqrt(1 + 2 / mu)  # Den Hartog's fixed points: no tuning peaks below it
    assert floor * (1 - 1e-9) <= best["value"] <= 1.05 * floor


def test_ride_tuning_chart_marks_the_best_cell(vehicle, points):
    box = Equipment("transformer", 12.25, 0.0, 3000.0, *mount_for(3000.0, 9.0, 0.1))
    v = replace(vehicle, equipment=(box,))
    pts = {k: points[k] for k in ("A",)}
    chart = ride_tuning_chart(v, "transformer", pts, SPEC, [300 / 3.6], [7.0, 9.0], [0.05, 0.2])
    assert len(chart) == 4 and chart["optimum"].sum() == 1
    best = chart[chart["optimum"]].iloc[0]
    assert best["value"] == chart["value"].min()
    k, c = mount_for(3000.0, best["f_mount_hz"], best["zeta_mount"])
    assert best["k_n_m"] == pytest.approx(k) and best["c_ns_m"] == pytest.approx(c)
    with pytest.raises(ValueError, match="equipment = 'tank'"):
        ride_tuning_chart(v, "tank", pts, SPEC, [300 / 3.6], [7.0], [0.1])


def test_equipment_file_and_properties(tmp_path, vehicle):
    p = tmp_path / "eq.csv"
    p.write_text("name,x_m,y_m,mass_kg,k_n_m,c_ns_m\ntransformer,12.25,0,3000,8.55e6,3.2e4\n")
    (body,) = load_equipment(p, vehicle)
    assert body.dof == "ze_transformer"
    assert body.f_mount_hz == pytest.approx(np.sqrt(8.55e6 / 3000) / (2 * np.pi))
    assert body.zeta_mount == pytest.approx(3.2e4 / (2 * np.sqrt(8.55e6 * 3000)))
    t = body.tuned(8.0, 0.1)
    assert t.f_mount_hz == pytest.approx(8.0) and t.zeta_mount == pytest.approx(0.1)
    model = build_model(replace(vehicle, equipment=(body,)))
    assert model.dof_names[-1] == "ze_transformer" and model.n_dof == 21
    with pytest.raises(ParameterError, match="equipment 'transformer'.*0 <= x <= 24.5"):
        replace(vehicle, equipment=(replace(body, x_m=30.0),))

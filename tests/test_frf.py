"""Frequency response. Oracles: an independent first-order state-space solve, the pole-residue
form, and a single-degree-of-freedom closed form."""

import numpy as np
import pytest

from railride.frf import PoleResidue, min_cost_assignment, modes, output_frf, receptance
from railride.model import build_model


def _state_space_direct(m, f_hz):
    n = m.n_dof
    a = np.block(
        [[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m.M, m.K), -np.linalg.solve(m.M, m.C)]]
    )
    b = np.vstack([np.zeros_like(m.D), np.linalg.solve(m.M, m.D)])
    out = []
    for f in f_hz:  # deliberately a plain loop: independent of the batched code
        x = np.linalg.solve(2j * np.pi * f * np.eye(2 * n) - a, b)
        out.append(x[:n])
    return np.array(out)


@pytest.mark.parametrize("which", ["flexible", "rigid"])
def test_receptance_equals_state_space(which, request):
    m = request.getfixturevalue(which)
    f = np.concatenate([[0.0, 0.05], np.geomspace(0.3, 300, 60), [9.84, 13.42, 15.12]])
    direct = receptance(m, f)
    ss = _state_space_direct(m, f)
    scale = np.abs(direct).max(axis=(0, 2))[None, :, None]  # per DOF
    # Both are backward-stable solves of a system with condition ~1e5: 1e-9 relative.
    assert np.max(np.abs(direct - ss) / scale) < 1e-9


def test_pole_residue_equals_direct_solve(flexible, points):
    f = np.linspace(0.0, 40.0, 4001)
    pr = PoleResidue.from_model(flexible)
    rows = np.array([flexible.body_vector(p.x_m, p.y_m) for p in points.values()])
    a = receptance(flexible, f, rows)
    b = pr.evaluate(f, rows)
    assert np.max(np.abs(a - b)) / np.max(np.abs(a)) < 1e-10


def test_sdof_transmissibility_oracle(vehicle):
    # Oracle: a rigid body on springs k and dampers c over a rigid base has the closed-form
    # transmissibility (k + j w c) / (k - w^2 m + j w c). Stiffen primary and contact springs
    # 1e6 times and make bogies and wheelsets 1e6 times lighter: the car body then sits on
    # 4 secondary springs over a base moving with the rail; the neglected terms are O(1e-6).
    v = vehicle.with_(
        kp=vehicle.kp * 1e6,
        khz=vehicle.khz * 1e6,
        cp=0.0,
        mb=vehicle.mb * 1e-6,
        mw=vehicle.mw * 1e-6,
        Jby=vehicle.Jby * 1e-6,
        Jbx=vehicle.Jbx * 1e-6,
        Jwx=vehicle.Jwx * 1e-6,
        plausibility=False,  # a limit study, outside the plausible ranges on purpose
    )
    m = build_model(v, 0, 0)
    f = np.geomspace(0.1, 30.0, 50)
    w = 2 * np.pi * f
    h = output_frf(m, f, m.dof_vector("zc"), derivative=0)[:, 0, :].sum(
        axis=1
    )  # all rails in phase
    k, c = 4 * v.ks, 4 * v.cs
    expected = (k + 1j * w * c) / (k - w**2 * v.mc + 1j * w * c)
    np.testing.assert_allclose(h, expected, rtol=1e-5)
    h2 = output_frf(m, f, m.dof_vector("zc"), derivative=2)[:, 0, :].sum(axis=1)
    np.testing.assert_allclose(h2, -(w**2) * h, rtol=1e-12)


def _on_a_rigid_base(vehicle):
    # The car body on its secondary suspension over a base that moves with the rails: primary
    # and contact springs 1e6 times stiffer, bogies and wheelsets 1e6 times lighter (neglected
    # terms O(1e-6) relative, as in test_sdof_transmissibility_oracle).
    return vehicle.with_(
        kp=vehicle.kp * 1e6,
        khz=vehicle.khz * 1e6,
        cp=0.0,
        mb=vehicle.mb * 1e-6,
        mw=vehicle.mw * 1e-6,
        Jby=vehicle.Jby * 1e-6,
        Jbx=vehicle.Jbx * 1e-6,
        Jwx=vehicle.Jwx * 1e-6,
        plausibility=False,  # a limit study, outside the plausible ranges on purpose
    )


def _free_free_shape(x, length):
    # Eq. 2 written out with the tabulated first root 4.730040745 (Blevins, Table 8-1, 9
    # decimals: the shape is then exact to ~1e-9, far below the 1e-5 of the tests using it).
    b = 4.730040745 / length
    s = (np.cosh(b * length) - np.cos(b * length)) / (np.sinh(b * length) - np.sin(b * length))
    return np.cos(b * x) + np.cosh(b * x) - s * (np.sin(b * x) + np.sinh(b * x))


def test_flexible_body_on_a_rigid_base_closed_form(vehicle):
    # Oracle: the free-free body's own modes written out by hand (no model assembly). With all
    # rails in phase the symmetric vehicle excites only bounce zc and the symmetric first
    # bending q1 (X1(Lf) = X1(Lr) = Xs; pitch and the 2nd bending are antisymmetric, roll and
    # torsion antisymmetric in y), a 2-DOF system:
    #   [4k - w^2 mc,   4k Xs                              ] [zc]        [1 ]
    #   [4k Xs,         4k Xs^2 + m1 (w1^2 - w^2 + 2j z1 w1 w)] [q1] = 4k [Xs] u,  k = ks + j w cs,
    # with m1 = (mc / L) int X1^2 dx the modal mass of the uniform body (quadrature here). A
    # cross-level at the front bogie only (right +1, left -1 at wheelsets 1, 2: bogie roll
    # 1/bw) excites roll and the first torsion, which are uncoupled because
    # T1(Lr) = -T1(Lf) (T1 = cos(pi x / L)): two 1-DOF closed forms with the torsion inertia
    # Jt = (Jcx / L) int T1^2 dx. Both see a wrong modal mass, which the free-body frequency
    # test cannot (its stiffness is built as mass * omega^2). Neglected terms O(1e-6): rtol 1e-5.
    from scipy.integrate import quad

    v = _on_a_rigid_base(vehicle)
    m = build_model(v)
    f = np.concatenate([np.geomspace(0.1, 30.0, 40), np.linspace(9.0, 16.0, 71)])
    w = 2 * np.pi * f
    k = v.ks + 1j * w * v.cs
    b1, t1 = v.modes_of("bending")[0], v.modes_of("torsion")[0]
    w1, wt = 2 * np.pi * b1.f_hz, 2 * np.pi * t1.f_hz
    m1 = v.mc / v.L * quad(lambda x: _free_free_shape(x, v.L) ** 2, 0, v.L, epsabs=0)[0]
    jt = v.Jcx / v.L * quad(lambda x: np.cos(np.pi * x / v.L) ** 2, 0, v.L, epsabs=0)[0]
    xs = _free_free_shape(v.Lf, v.L)
    a = np.empty((f.size, 2, 2), dtype=complex)
    a[:, 0, 0] = 4 * k - w**2 * v.mc
    a[:, 0, 1] = a[:, 1, 0] = 4 * k * xs
    a[:, 1, 1] = 4 * k * xs**2 + m1 * (w1**2 - w**2 + 2j * b1.zeta * w1 * w)
    zc, q1 = np.linalg.solve(a, (4 * k)[:, None, None] * np.array([[1.0], [xs]]))[:, :, 0].T
    for x_out in (v.L, v.Lc, 18.0):
        got = output_frf(m, f, m.body_vector(x_out, 0.0), derivative=0)[:, 0, :].sum(axis=1)
        np.testing.assert_allclose(got, zc + _free_free_shape(x_out, v.L) * q1, rtol=1e-5)
    front_roll = np.array([1.0, -1.0, 1.0, -1.0, 0, 0, 0, 0])
    kr, tf = k * v.bs**2, np.cos(np.pi * v.Lf / v.L)
    roll = 2 * kr / v.bw / (4 * kr - w**2 * v.Jcx)
    q_t = 2 * kr * tf / v.bw / (4 * kr * tf**2 + jt * (wt**2 - w**2 + 2j * t1.zeta * wt * w))
    for x_out in (v.L, v.Lf, 15.0):
        got = output_frf(m, f, m.roll_vector(x_out), derivative=0)[:, 0, :] @ front_roll
        np.testing.assert_allclose(got, roll + np.cos(np.pi * x_out / v.L) * q_t, rtol=1e-5)


def test_modes_table(flexible):
    table = modes(flexible)
    assert len(table) == 20
    assert (np.diff(table.f_undamped_hz) >= 0).all()
    names = set(table.name)
    for expected in (
        "car-body bounce",
        "car-body pitch",
        "car-body roll",
        "car-body 1st bending",
        "car-body 2nd bending",
        "car-body 1st torsion",
    ):
        assert expected in names
    assert (table.zeta > 0).all()


def test_bogie_pitch_and_wheelset_bounce_modes_closed_form(flexible):
    # Oracle: an exactly decoupled part of the real vehicle. The air springs act at the bogie
    # centre, so a bogie's pitch thb couples only to the antisymmetric bounce u = (zw1 - zw2)/2
    # of its own wheelsets (primary springs at +-Lw, +-bp; Eqs. 13, 16). Kinetic energy
    # Jby thb'^2/2 + 2 mw u'^2/2; each axle box is stretched by +-(Lw thb + u), each wheel by u:
    #   M = diag(Jby, 2 mw),  K = 4 kp [[Lw^2, Lw], [Lw, 1]] + diag(0, 4 khz),
    #   C = 4 cp [[Lw^2, Lw], [Lw, 1]].
    # Both bogies give the same pair: the 20-DOF modes table must list each of its two modes
    # twice, at the closed-form frequency and damping (round-off only: rtol 1e-9). The
    # bogie-pitch pair is overdamped (two real poles), zeta = -(l1 + l2) / (2 sqrt(l1 l2)).
    from scipy import linalg

    v = flexible.vehicle
    mass = np.diag([v.Jby, 2 * v.mw])
    shape = np.array([[v.Lw**2, v.Lw], [v.Lw, 1.0]])
    stiff = 4 * v.kp * shape + np.diag([0.0, 4 * v.khz])
    damp = 4 * v.cp * shape
    f_und = np.sqrt(linalg.eigh(stiff, mass, eigvals_only=True)) / (2 * np.pi)
    a = np.block(
        [
            [np.zeros((2, 2)), np.eye(2)],
            [-np.linalg.solve(mass, stiff), -np.linalg.solve(mass, damp)],
        ]
    )
    lam = np.linalg.eigvals(a)
    real = np.sort(lam[np.abs(lam.imag) < 1e-9 * np.abs(lam).max()].real)
    osc = lam[lam.imag > 1e-9 * np.abs(lam).max()][0]
    zeta_pitch = -(real[0] + real[1]) / (2 * np.sqrt(real[0] * real[1]))
    zeta_bounce = -osc.real / abs(osc)
    table = modes(flexible)
    pitch = table[table.name.str.startswith("bogie pitch")]
    assert len(pitch) == 2
    np.testing.assert_allclose(pitch.f_undamped_hz, f_und[0], rtol=1e-9)
    np.testing.assert_allclose(pitch.zeta, zeta_pitch, rtol=1e-9)
    assert pitch.f_damped_hz.isna().all()  # overdamped
    bounce = table[np.isclose(table.f_undamped_hz, f_und[1], rtol=1e-9)]
    assert len(bounce) == 2 and bounce.name.str.startswith("wheelset bounce").all()
    np.testing.assert_allclose(bounce.zeta, zeta_bounce, rtol=1e-9)
    np.testing.assert_allclose(bounce.f_damped_hz, osc.imag / (2 * np.pi), rtol=1e-9)


def test_bad_frequencies(flexible):
    with pytest.raises(ValueError, match="f_hz"):
        receptance(flexible, [-1.0])
    with pytest.raises(ValueError, match="derivative"):
        output_frf(flexible, [1.0], flexible.dof_vector("zc"), derivative=3)


# --------------------------------------------------------------- mutation-testing gaps (#15)
def test_receptance_over_several_batches_equals_the_pole_residue_form(
    flexible, points, monkeypatch
):
    # Oracle: the pole-residue form (an independent formulation, test_pole_residue_equals_
    # direct_solve: 1e-10). With batches of 7 frequencies (frf._CHUNK, 4096 in use, patched so
    # that the test is cheap) 3 * 7 + 2 frequencies take four batches: a slip in the batch
    # bounds leaves part of the result unset or solves the wrong frequencies.
    from railride import frf

    monkeypatch.setattr(frf, "_CHUNK", 7)
    f = np.linspace(0.0, 40.0, 3 * 7 + 2)
    rows = np.array([flexible.body_vector(p.x_m, p.y_m) for p in points.values()])
    a = receptance(flexible, f, rows)
    b = PoleResidue.from_model(flexible).evaluate(f, rows)
    assert np.max(np.abs(a - b)) / np.max(np.abs(a)) < 1e-10


def test_output_frf_is_the_receptance_times_j_omega_to_the_derivative(flexible):
    # Oracle: the definition, H (j 2 pi f)^d for d = 0, 1, 2; the default is the accelerance.
    f = np.array([0.5, 3.0, 12.0])
    row = flexible.body_vector(12.25, 1.0)
    h = receptance(flexible, f, row)
    jw = (2j * np.pi * f)[:, None, None]
    for d in (0, 1, 2):
        np.testing.assert_allclose(output_frf(flexible, f, row, d), h * jw**d, rtol=1e-14)
    np.testing.assert_allclose(output_frf(flexible, f, row), h * jw**2, rtol=1e-14)
    for bad in (3, -1, True, 1.5):
        with pytest.raises(ValueError, match=f"derivative = {bad!r}: expected 0, 1 or 2"):
            output_frf(flexible, f, row, bad)


@pytest.mark.parametrize(
    "f_hz, error, match",
    [
        (["a"], TypeError, r"f_hz = \['a'\]: expected frequencies in Hz \(numbers\)"),
        ([object()], TypeError, "expected frequencies in Hz"),
        ([[1.0, 2.0]], ValueError, r"f_hz has shape \(1, 2\): expected a non-empty 1-D"),
        ([], ValueError, r"f_hz has shape \(0,\)"),
        ([1.0, 2.0, np.nan, -3.0], ValueError, "f_hz = nan: expected finite frequencies >= 0"),
        ([1.0, -2.0, np.inf], ValueError, "f_hz = -2.0: expected finite"),
        ([1.0, -np.inf], ValueError, "f_hz = -inf: expected finite"),
    ],
)
def test_bad_frequencies_are_named(flexible, f_hz, error, match):
    # Oracle: the documented contract (_checks): the parameter, its first bad value, the range.
    with pytest.raises(error, match=match):
        receptance(flexible, f_hz)


@pytest.mark.parametrize(
    "rows, error, match",
    [
        ([["a"] * 20], TypeError, r"outputs = .*: expected output rows, numbers of shape"),
        ([[object()] * 20], TypeError, "expected output rows"),
        (np.ones(19), ValueError, r"outputs has shape \(19,\): expected \(n_out, 20\)"),
        (np.ones(21), ValueError, r"outputs has shape \(21,\)"),
        (np.ones((2, 21)), ValueError, r"outputs has shape \(2, 21\)"),
        (np.ones((1, 2, 20)), ValueError, r"outputs has shape \(1, 2, 20\)"),
        (np.ones((1, 20, 20)), ValueError, r"outputs has shape \(1, 20, 20\)"),
        (np.ones((0, 20)), ValueError, r"outputs has shape \(0, 20\)"),
        (np.array([[1.0] * 20, [1.0] * 19 + [np.nan], [1.0] * 20]), ValueError, r"outputs\[1\]"),
        (np.array([[1.0] * 20] * 3 + [[np.inf] + [1.0] * 19]), ValueError, r"outputs\[3\]"),
        (
            np.array([[1.0] * 20, [np.nan] * 20, [1.0] * 20, [np.nan] * 20]),
            ValueError,
            r"outputs\[1\]",
        ),
    ],
)
def test_bad_output_rows_are_named(flexible, rows, error, match):
    with pytest.raises(error, match=match):
        receptance(flexible, [1.0], rows)


def test_pole_residue_form_is_immutable(flexible):
    # Oracle: the contract of the cache (one diagonalisation per immutable model).
    import dataclasses

    pr = PoleResidue.from_model(flexible)
    assert PoleResidue.from_model(flexible) is pr
    with pytest.raises(dataclasses.FrozenInstanceError):
        pr.poles = pr.poles


def test_modes_table_numbering_and_symmetric_names(flexible, vehicle):
    # Oracles: the table's definition (modes numbered 1..n by increasing frequency, ordinals
    # 1st, 2nd, 3rd) and fore-aft symmetry: the series-100 car is symmetric about its centre,
    # so every mode whose frequency is not repeated is symmetric or antisymmetric between the
    # front and rear bogie: its bogie pattern is "[++]" or "[+-]"/"[-+]", one of each per group.
    # (Modes at repeated frequencies, e.g. the two decoupled bogie pitch modes, have no unique
    # shape, hence no unique pattern: not checked.)
    from railride.parameters import FlexibleMode

    table = modes(flexible)
    assert list(table["mode"]) == list(range(1, 21))
    for group in ("bogie bounce", "bogie roll"):
        names = sorted(table.name[table.name.str.startswith(group)])
        assert len(names) == 2, group
        assert names[0] == f"{group} [++]" and names[1] in (f"{group} [+-]", f"{group} [-+]")
    for single in ("car-body bounce", "car-body 1st bending", "car-body 1st torsion"):
        assert (table.name == single).sum() == 1
    extra = vehicle.with_(modes=vehicle.modes + (FlexibleMode("bending", 3, 30.0, 0.01),))
    names = set(modes(build_model(extra)).name)
    assert {"car-body 1st bending", "car-body 2nd bending", "car-body 3rd bending"} <= names


def test_an_undamped_vehicle_has_zero_damping_ratios(vehicle):
    # Oracle: with every damper and every modal damping ratio zero the poles lie on the
    # imaginary axis: zeta = 0 (to round-off, 1e-9) and damped = undamped frequencies; such a
    # vehicle is valid (zeta >= 0), not an error.
    from railride.parameters import FlexibleMode

    bare = vehicle.with_(
        cs=0.0,
        cp=0.0,
        modes=tuple(FlexibleMode(m.kind, m.order, m.f_hz, 0.0) for m in vehicle.modes),
    )
    table = modes(build_model(bare))
    assert np.all(np.abs(table.zeta) < 1e-9)
    np.testing.assert_allclose(table.f_damped_hz, table.f_undamped_hz, rtol=1e-9)


def test_modes_far_below_1_hz_keep_their_frequency(vehicle):
    # Oracle: a rigid body on four soft springs, f = sqrt(4 ks / mc) / (2 pi). With the air
    # springs 1e-6 as stiff (a limit study) the car-body bounce is decoupled from pitch (fore-
    # aft symmetry) and sits on the much stiffer primary and contact springs in series: the
    # neglected order is ks/kp (1.3e-6; measured 3.3e-7). 2.8e-3 Hz: a frequency the table must
    # neither round nor clip.
    soft = vehicle.with_(ks=vehicle.ks * 1e-6, cs=0.0, plausibility=False)
    table = modes(build_model(soft, 0, 0))
    bounce = table[table.name == "car-body bounce"]
    expected = np.sqrt(4 * soft.ks / soft.mc) / (2 * np.pi)
    assert len(bounce) == 1 and expected < 1e-2
    assert bounce.f_undamped_hz.iloc[0] == pytest.approx(expected, rel=soft.ks / soft.kp)


def test_min_cost_assignment_equals_scipy_on_random_matrices():
    """Oracle: scipy.optimize.linear_sum_assignment (an independent implementation of the same
    problem). The least total cost must agree to round-off of the sums (costs <= 1, at most 14
    terms: 1e-12); integer costs make many optimal assignments tie, where only the total and
    the one-column-per-row property are defined."""
    from scipy.optimize import linear_sum_assignment

    rng = np.random.default_rng(7)
    for trial in range(400):
        n = int(rng.integers(1, 12))
        m = n + int(rng.integers(0, 4))
        cost = rng.random((n, m)) if trial % 2 else rng.integers(0, 3, (n, m)).astype(float)
        r_ref, c_ref = linear_sum_assignment(cost)
        rows, cols = min_cost_assignment(cost)
        assert list(rows) == list(range(n))
        assert len(set(cols.tolist())) == n and cols.min() >= 0 and cols.max() < m
        assert abs(cost[rows, cols].sum() - cost[r_ref, c_ref].sum()) < 1e-12
        if trial % 2:  # continuous costs: the optimum is unique (almost surely)
            assert cols.tolist() == c_ref.tolist()


@pytest.mark.parametrize("cost", [np.zeros((3, 2)), np.zeros(3), np.full((2, 2), np.nan)])
def test_min_cost_assignment_refuses_bad_shapes(cost):
    with pytest.raises(ValueError, match="cost"):
        min_cost_assignment(cost)


def test_modes_do_not_import_scipy_optimize():
    """Naming the modes is done without scipy.optimize (0.1-0.3 s to import in every
    workflow job)."""
    import subprocess
    import sys

    from conftest import VEHICLE_CSV

    code = (
        "import sys; from railride.parameters import load_vehicle; from railride.model import "
        f"build_model; from railride.frf import modes; v = load_vehicle({str(VEHICLE_CSV)!r}); "
        "print(len(modes(build_model(v))), 'scipy.optimize' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    n_modes, imported = out.stdout.split()
    assert int(n_modes) > 0 and imported == "False", out.stderr

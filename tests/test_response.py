"""Output spectra. Oracles: the textbook double sum of Eq. 21 over the 8x8 input matrix, a
hand-computed single-wheelset case |H|^2 S, direct quadrature of the PSD, the physics of
fully correlated rails (no roll input), and the closed-form averaging frequencies."""

import numpy as np
import pytest

from railride import track as trk
from railride.frf import PoleResidue, receptance
from railride.grid import peak_grid
from railride.model import build_model
from railride.response import (
    averaging_frequencies,
    band_integrals,
    band_integrals_by_coherence,
    find_anti_peaks,
    output_psd,
    output_psd_double_sum,
    wheel_transfer,
)

SPEC = trk.paper_table1()
V300 = 300 / 3.6


@pytest.fixture(scope="module")
def outputs(flexible, points):
    return {k: flexible.body_vector(p.x_m, p.y_m) for k, p in points.items()}


@pytest.mark.parametrize("coherence", ["correlated", "uncorrelated", "partial"])
def test_fast_contraction_equals_double_sum(flexible, outputs, coherence):
    f = np.linspace(0.2, 30.0, 600)
    wt = wheel_transfer(flexible, f, outputs, method="direct")
    fast = output_psd(wt, SPEC, V300, coherence)
    h = (
        receptance(flexible, f, np.array(list(outputs.values())))
        * (-((2 * np.pi * f) ** 2))[:, None, None]
    )
    s = trk.input_csd_matrix(SPEC, f, V300, flexible.vehicle.wheelset_x, coherence)
    slow = output_psd_double_sum(h, s)
    np.testing.assert_allclose(fast, slow, rtol=1e-10, atol=1e-14 * slow.max())


def test_single_wheelset_reduced_case(vehicle):
    # One rail input alone (w1 right), by hand: S_y = |H_1R|^2 S_rail, for uncorrelated rails
    # and only that input loaded.
    m = build_model(vehicle, 0, 0)
    f = np.geomspace(0.5, 50, 200)
    c = m.dof_vector("zc")
    h = receptance(m, f, c)[:, 0, 0]
    s_rail = trk.to_temporal(SPEC.rail, f, V300)
    s = np.zeros((f.size, 8, 8), complex)
    s[:, 0, 0] = s_rail
    np.testing.assert_allclose(
        output_psd_double_sum(h[:, None, None] * np.eye(8)[None, :1, :], s)[:, 0],
        np.abs(h) ** 2 * s_rail,
        rtol=1e-12,
    )


def test_correlated_rails_do_not_excite_roll_or_torsion(flexible):
    f = np.linspace(0.5, 30, 300)
    outs = {
        "roll": flexible.roll_vector(21.0),
        "q_t1": flexible.dof_vector("q_t1"),
        "zc": flexible.dof_vector("zc"),
    }
    wt = wheel_transfer(flexible, f, outs)
    psd = output_psd(wt, SPEC, V300, "correlated")
    assert psd[:, 0].max() < 1e-20 * psd[:, 2].max() + 1e-30
    assert psd[:, 1].max() < 1e-20 * psd[:, 2].max() + 1e-30
    partial = output_psd(wt, SPEC, V300, "partial")
    assert partial[:, 0].max() > 1e-6 * partial[:, 2].max()


def test_band_integrals_equal_quadrature_of_output_psd(flexible, outputs):
    # Oracle: the quadrature of output_psd (itself equal to Eq. 21's double sum) speed by speed.
    # A tiny block budget forces one speed per block: blocking must not change anything.
    pr = PoleResidue.from_model(flexible)
    g = peak_grid(0.1, 80.0, pr.poles)
    wt = wheel_transfer(flexible, g.f_hz, outputs)
    speeds = np.array([25.0, 60.0, 83.0, 110.0])
    band = ((g.f_hz >= 4) & (g.f_hz <= 20)).astype(float)
    for coherence in ("correlated", "uncorrelated", "partial"):
        fast = band_integrals(wt, g, SPEC, speeds, coherence, weight=band, max_block_mib=1e-3)
        for i, v in enumerate(speeds):
            ref = g.integrate(output_psd(wt, SPEC, v, coherence) * band[:, None], axis=0)
            np.testing.assert_allclose(fast[i], ref, rtol=1e-10)


def test_all_coherences_at_once_equal_one_at_a_time(flexible, outputs):
    # Oracle: the linear map COMPONENT_MIX must reproduce rail_components for each model.
    g = peak_grid(0.1, 100.0, PoleResidue.from_model(flexible).poles)
    wt = wheel_transfer(flexible, g.f_hz, outputs)
    speeds = np.linspace(25.0, 110.0, 37)
    both = band_integrals_by_coherence(wt, g, SPEC, speeds)
    assert tuple(both) == trk.COHERENCE_MODELS
    for coherence in trk.COHERENCE_MODELS:
        one = band_integrals_by_coherence(wt, g, SPEC, speeds, [coherence])[coherence]
        np.testing.assert_allclose(both[coherence], one, rtol=1e-13)
        for i, v in enumerate(speeds):  # several speeds per block (default block size)
            ref = g.integrate(output_psd(wt, SPEC, v, coherence), axis=0)
            np.testing.assert_allclose(both[coherence][i], ref, rtol=1e-10)


def test_incommensurate_wheelset_spacing_uses_direct_phases(vehicle):
    # Distances 2.5, 15.00623, 17.50623, 20.00623 m share no base up to 1/8: the phases are then exact
    # exponentials per distance; the result still equals the quadrature of output_psd.
    from railride.delays import _integer_multiples

    odd = vehicle.with_(Lf=vehicle.Lf + 0.00623)
    m = build_model(odd, 0, 0)
    dist = np.unique(
        np.round(np.subtract.outer(odd.wheelset_x, odd.wheelset_x)[np.triu_indices(4, 1)], 9)
    )
    assert _integer_multiples(dist) is None
    assert _integer_multiples(np.array([2.5, 15.0, 17.5, 20.0])) == (
        2.5,
        pytest.approx([1, 6, 7, 8]),
    )
    g = peak_grid(0.1, 60.0, PoleResidue.from_model(m).poles)
    wt = wheel_transfer(m, g.f_hz, {"c": m.body_vector(5.0, 1.0)})
    speeds = np.array([30.0, 83.0])
    got = band_integrals_by_coherence(wt, g, SPEC, speeds)
    for coherence, ms in got.items():
        for i, v in enumerate(speeds):
            np.testing.assert_allclose(
                ms[i], g.integrate(output_psd(wt, SPEC, v, coherence), axis=0), rtol=1e-10
            )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (
            {"coherences": ["partial", "imperfect"]},
            "coherences: 'imperfect' is not a coherence model",
        ),
        ({"coherences": []}, "coherences = \\[\\]"),
        ({"coherences": None}, "coherences = None: expected a name or a sequence"),
        ({"speeds_m_s": [50.0, -1.0]}, "speeds_m_s\\[1\\] = -1.0"),
        ({"speeds_m_s": []}, "speeds_m_s"),
        ({"weight": np.ones(3)}, "weight has shape \\(3,\\)"),
        ({"weight": "nan"}, "weight\\[0\\] = "),
        ({"max_block_mib": 0.0}, "max_block_mib = 0.0"),
        ({"max_block_mib": "four"}, "max_block_mib = 'four'"),
        ({"delay_rtol": -1.0}, "delay_rtol = -1.0"),
    ],
)
def test_band_integrals_bad_input(flexible, outputs, kwargs, match):
    g = peak_grid(1.0, 20.0)
    wt = wheel_transfer(flexible, g.f_hz, outputs)
    if isinstance(kwargs.get("weight"), str):  # a NaN at one frequency
        kwargs = {"weight": np.where(np.arange(g.size) == 0, np.nan, 1.0)}
    args = {"speeds_m_s": [50.0], **kwargs}
    with pytest.raises(ValueError, match=match):
        band_integrals_by_coherence(wt, g, SPEC, **args)


def test_averaging_frequencies_quoted_in_section_4_1(vehicle):
    # Paper Sec. 4.1 at 300 km/h: bogie base 2.38, 7.14, 11.9, 16.67 Hz; wheel base 16.67, 50, 83.33 Hz
    fb = averaging_frequencies(vehicle.bogie_spacing, V300, 17.0)
    np.testing.assert_allclose(fb, [2.38, 7.14, 11.90, 16.67], atol=0.005)
    fw = averaging_frequencies(vehicle.wheelbase, V300, 90.0)
    np.testing.assert_allclose(fw, [16.67, 50.0, 83.33], atol=0.005)


def test_bounce_excitation_vanishes_at_bogie_base_frequencies(flexible):
    # A symmetric vehicle on correlated rails: the car-body bounce PSD has anti-peaks at Eq. 32.
    f = np.linspace(0.5, 14.0, 27001)
    wt = wheel_transfer(flexible, f, {"zc": flexible.dof_vector("zc")})
    psd = output_psd(wt, SPEC, V300, "correlated")[:, 0]
    expected = averaging_frequencies(flexible.vehicle.bogie_spacing, V300, 14.0)
    found = find_anti_peaks(f, psd, depth=100.0)
    for fe in expected:
        assert np.min(np.abs(found - fe)) < 2 * (f[1] - f[0]), fe
        k = np.argmin(np.abs(f - fe))
        assert psd[k] < 1e-6 * psd[max(k - 500, 0) : k + 500].max()


def test_grid_breakpoints_make_band_integrals_converge(flexible):
    # Oracle: a uniform 2^18-point trapezoid reference of the 4-20 Hz band (converged to ~1e-9,
    # benchmarks/README.md); a Gauss grid with the band limits as panel edges matches it to 1e-7.
    from railride.grid import uniform_grid
    from railride.ride import ride_grid, ride_index_weight

    rows = {"E": flexible.body_vector(24.5, 0.0)}
    g = ride_grid(flexible)
    wt = wheel_transfer(flexible, g.f_hz, rows)
    fine = uniform_grid(4.0, 20.0, 2**18 + 1)
    wt_ref = wheel_transfer(flexible, fine.f_hz, rows)
    ours = band_integrals(
        wt, g, SPEC, [V300], "partial", weight=ride_index_weight("band_ms_4_20", g.f_hz)
    )
    ref = band_integrals(wt_ref, fine, SPEC, [V300], "partial")
    np.testing.assert_allclose(ours, ref, rtol=1e-7)
    assert g.covers(0.4, 100.0) and not g.covers(0.05, 100.0)


def test_phase_powers_equal_direct_exponentials():
    # Oracle: exp(j w dx / v) evaluated directly; successive powers lose <= |k| eps (k <= 8 here).
    from railride.delays import _integer_multiples, _phases

    w = 2 * np.pi * np.linspace(0.1, 100.0, 301)
    v = np.array([20.0, 83.0, 110.0])
    dist = np.array([-5.0, 2.5, 15.0, 17.5, 20.0])
    plan = _integer_multiples(dist)
    assert plan[0] == 2.5 and list(plan[1]) == [-2, 1, 6, 7, 8]
    got = _phases(w, v, dist, plan)
    ref = np.exp(1j * w[None, None, :] * (dist[None, :, None] / v[:, None, None]))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)
    np.testing.assert_allclose(_phases(w, v, dist, None), ref, rtol=0, atol=1e-15)


# --------------------------------------------------------------- mutation-testing gaps (#15)
def test_wheelset_distances_of_the_series_100():
    # Oracle: the distinct distances x_u - x_w (u < w) of wheelsets at Lf +- Lw, Lr +- Lw
    # written out: the wheelbase 2 Lw, the bogie spacing Lf - Lr and that spacing +- 2 Lw.
    from railride.response import wheelset_distances

    lf, lr, lw = 20.25, 2.75, 1.25
    x = [lf + lw, lf - lw, lr + lw, lr - lw]
    d = lf - lr
    np.testing.assert_array_equal(wheelset_distances(x), [2 * lw, d - 2 * lw, d, d + 2 * lw])
    np.testing.assert_array_equal(
        wheelset_distances(x[::-1]), [-d - 2 * lw, -d, -d + 2 * lw, -2 * lw]
    )


@pytest.mark.parametrize("offset", [0.0, 0.00623], ids=["commensurate", "incommensurate"])
def test_wheelset_order_does_not_change_the_sweep(vehicle, offset):
    # Oracle: a permutation of the wheelsets is the same vehicle. Listed rear first, the
    # wheelset distances x_u - x_w (u < w) are negative and the kernel uses conjugate phases;
    # the mean squares must equal those of the usual order (round-off: rtol 1e-12) and the
    # quadrature of output_psd (whose delays come from track.delays, rtol 1e-10). Commensurate
    # distances take the power-chain phases, incommensurate ones the direct exponentials.
    from railride.response import WheelTransfer

    m = build_model(vehicle.with_(Lf=vehicle.Lf + offset), 0, 0)
    g = peak_grid(0.1, 40.0, PoleResidue.from_model(m).poles)
    wt = wheel_transfer(m, g.f_hz, {"c": m.body_vector(5.0, 1.0), "r": m.roll_vector(20.0)})
    rev = WheelTransfer(
        wt.f_hz, wt.names, wt.common[..., ::-1], wt.diff[..., ::-1], wt.wheel_x_m[::-1], wt.quantity
    )
    speeds = np.array([30.0, 83.0])
    ours = band_integrals_by_coherence(wt, g, SPEC, speeds)
    got = band_integrals_by_coherence(rev, g, SPEC, speeds)
    for coherence, ms in got.items():
        np.testing.assert_allclose(ms, ours[coherence], rtol=1e-12)
        for i, v in enumerate(speeds):
            ref = g.integrate(output_psd(rev, SPEC, v, coherence), axis=0)
            np.testing.assert_allclose(ms[i], ref, rtol=1e-10)


def test_averaging_frequencies_closed_form():
    # Oracle: Eqs. 32-33 written out. Two equal inputs a distance s apart at speed v cancel in
    # phase ("bounce") at (2m + 1) v / (2 s), m >= 0, and in antiphase ("pitch") at m v / s,
    # m >= 1; up to and including f_max. Exact products of the same floats (rtol 1e-15).
    for s, v, f_max in [(17.5, 300 / 3.6, 40.0), (2.5, 0.9, 3.0), (0.8, 50.0, 400.0)]:
        base = v / (2 * s)
        bounce = [(2 * m + 1) * base for m in range(10_000) if (2 * m + 1) * base <= f_max]
        pitch = [m * v / s for m in range(1, 10_000) if m * v / s <= f_max]
        np.testing.assert_allclose(averaging_frequencies(s, v, f_max), bounce, rtol=1e-15)
        np.testing.assert_allclose(averaging_frequencies(s, v, f_max, "pitch"), pitch, rtol=1e-15)
    # f_max exactly on a cancellation frequency is included (v = 20, s = 5: 2, 6, 10 and 4, 8 Hz)
    np.testing.assert_allclose(averaging_frequencies(5.0, 20.0, 10.0), [2.0, 6.0, 10.0])
    np.testing.assert_allclose(averaging_frequencies(5.0, 20.0, 8.0, "pitch"), [4.0, 8.0])
    for args in [(0.0, 50.0, 10.0), (0.5, 0.0, 10.0), (2.5, 0.5, 0.0), (2.5, 50.0, -1.0)]:
        with pytest.raises(ValueError, match="expected > 0"):
            averaging_frequencies(*args)
    np.testing.assert_allclose(averaging_frequencies(0.5, 0.5, 1.0), [0.5])  # spacing, v < 1
    with pytest.raises(ValueError, match="kind = 'roll'"):
        averaging_frequencies(2.5, 50.0, 10.0, "roll")


def test_power_chain_phases_for_distances_2_5_7():
    # Oracle: exp(j w dx / v) evaluated directly. Distances 2, 5 and 7 m are the powers 2, 5, 7
    # of a 1 m base: the chain squares and multiplies its way to 7 without computing 6 for any
    # other distance (a chain that skips a step fails here, not for the series-100's 1, 6, 7, 8).
    from railride.delays import _integer_multiples, _phases, _power_chain

    dist = np.array([2.0, 7.0, 5.0])
    plan = _integer_multiples(dist)
    assert plan[0] == 1.0 and list(plan[1]) == [2, 7, 5]
    have = {1}
    for k, i, j in _power_chain(plan[1]):
        assert i in have and j in have and k == i + j
        have.add(k)
    assert {2, 5, 7} <= have
    w = 2 * np.pi * np.linspace(0.1, 50.0, 101)
    v = np.array([10.0, 83.0])
    ref = np.exp(1j * w[None, None, :] * (dist[None, :, None] / v[:, None, None]))
    np.testing.assert_allclose(_phases(w, v, dist, plan), ref, rtol=0, atol=1e-12)


def test_find_anti_peaks_by_depth():
    # Oracle: the definition: local minima at least `depth` (default 10) times below the lower
    # bounding maximum; zeros are infinitely deep. A flat PSD of 1 with single-point dips to
    # 1/9.5 (2 Hz), 1/100 (5 Hz) and 0 (8 Hz).
    f = np.linspace(0.0, 10.0, 1001)
    s = np.ones_like(f)
    s[200], s[500], s[800] = 1 / 9.5, 1e-2, 0.0
    np.testing.assert_allclose(find_anti_peaks(f, s), [5.0, 8.0])
    np.testing.assert_allclose(find_anti_peaks(f, s, depth=9), [2.0, 5.0, 8.0])
    np.testing.assert_allclose(find_anti_peaks(f, s, depth=1.5), [2.0, 5.0, 8.0])
    for ff, ss in ((f[:-1], s), (f, s[:-1]), (f[None, :], s[None, :])):
        with pytest.raises(ValueError, match="f_hz, psd have shapes"):
            find_anti_peaks(ff, ss)
    for bad in (np.where(f == 3.0, np.nan, s), np.where(f == 3.0, -0.5, s)):
        with pytest.raises(ValueError, match="psd: expected finite values >= 0"):
            find_anti_peaks(f, bad)
    for depth in (1, 0.5, "deep"):
        with pytest.raises(ValueError, match=f"depth = {depth!r}: expected a ratio > 1"):
            find_anti_peaks(f, s, depth)


def test_a_sub_nanometre_geometry_keeps_its_distances(vehicle):
    # Oracle: the quadrature of output_psd. Distances are matched between the kernel and the
    # transfer functions after rounding to 1e-9 m: a bogie position 3e-10 m off a round number
    # must give the same (exact) sweep as any other geometry.
    m = build_model(vehicle.with_(Lf=vehicle.Lf + 3e-10), 0, 0)
    g = peak_grid(0.1, 30.0, PoleResidue.from_model(m).poles)
    wt = wheel_transfer(m, g.f_hz, {"c": m.body_vector(5.0, 1.0)})
    got = band_integrals(wt, g, SPEC, [40.0], "partial")
    ref = g.integrate(output_psd(wt, SPEC, 40.0, "partial"), axis=0)
    np.testing.assert_allclose(got[0], ref, rtol=1e-10)

"""Tests of railride.simulate, the time-domain simulator (issue #11).

The simulator never calls the frequency-response code; these tests use it (and closed forms)
as oracles:

* closed forms of the linear system x' = A x + B u: zero input, the free decay C_a e^{At} x0
  and the step response C_a A^-1 (e^{At} - I) B (matrix exponential of the whole first-order
  system, independent of the modal recursion);
* the frequency response (frf.receptance, response.wheel_transfer) for a sine at one contact
  and for every line of a periodic track record, including the known images of the linear
  interpolation between samples;
* the frequency-domain chain (response.output_psd, ride.ride_sweep) for random track, with
  the statistics of the estimators: the chi-square band of a Welch PSD, the standard error of
  the mean square of a record (Bendat & Piersol, Random Data, ch. 8; the random-phase form in
  railride.simulate.ms_variance_random_phase), the order-statistic error of a 95th percentile.

Budget: about 30 s on one core (all points in one run, the same seed for every coherence model).
"""

from __future__ import annotations

import gzip
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import linalg, signal, stats

from railride import comfort, simulate, track
from railride.frf import omega, receptance
from railride.model import build_model
from railride.parameters import with_overrides
from railride.response import output_psd, wheel_transfer
from railride.ride import ride_grid, ride_sweep

ROOT = Path(__file__).resolve().parents[1]
SPECTRUM = track.by_name("fra6")
COHERENCES = track.COHERENCE_MODELS
WB = ("Wb", "en12299")  # the weighting of the paper's ride index (ride.DEFINITIONS["wb_rms"])


@pytest.fixture(scope="module")
def models(flexible, rigid):
    return {"flexible": flexible, "rigid": rigid}


def _rows(model, points):
    return np.array([model.body_vector(p.x_m, p.y_m) for p in points.values()])


# ----------------------------------------------------------------------------- structure
def test_floor_accelerations_have_no_feedthrough(models, points):
    # Oracle: the assembly (model.py): D acts on wheelset coordinates only and M is diagonal,
    # so c M^-1 D = 0 exactly for car-body rows; a wheelset row has a feed-through and is refused.
    for model in models.values():
        rows = np.vstack([_rows(model, points), model.roll_vector(12.0)])
        assert np.all(rows @ np.linalg.solve(model.M, model.D) == 0.0)
        simulate.acceleration_rows(model, rows)
        with pytest.raises(ValueError, match="feed-through"):
            simulate.acceleration_rows(model, model.dof_vector("zw1"))


def test_modal_form_reproduces_the_state_matrix(models):
    # Oracle: A = V diag(lambda) V^-1 over the simulated modes and their conjugates.
    for model in models.values():
        a, _ = simulate.state_space(model)
        mf = simulate.modal_form(model)
        rebuilt = np.zeros_like(a)
        for lam, w, r, left in zip(mf.poles, mf.weight, mf.right.T, mf.left):
            part = lam * np.outer(r, left)
            rebuilt += (2.0 * part.real) if w == 2 else part.real
        assert np.max(np.abs(rebuilt - a)) <= 1e-9 * np.max(np.abs(a))
        assert mf.weight.sum() == a.shape[0]


def test_foh_coefficients_match_the_block_exponential(flexible):
    # Oracle: the discretisation of x' = A x + B u with a first-order hold from one matrix
    # exponential of [[A, B, 0], [0, 0, I/h], [0, 0, 0]] h (Franklin, Powell & Workman), here for
    # a scalar mode: x_{k+1} = Phi x_k + G0 u_k + G1 (u_{k+1} - u_k).
    mf = simulate.modal_form(flexible)
    h = 1.0 / 400.0
    mu, b0, b1 = simulate.foh_coefficients(mf.poles, h)
    for lam, m, c0, c1 in zip(mf.poles, mu, b0, b1):
        big = np.zeros((3, 3), dtype=complex)
        big[0, 0], big[0, 1], big[1, 2] = lam * h, h, 1.0
        e = linalg.expm(big)
        phi, g0, g1 = e[0, 0], e[0, 1], e[0, 2]
        assert abs(m - phi) <= 1e-14
        assert abs(c1 + c0 - g0) <= 1e-14 * h and abs(c0 - g1) <= 1e-14 * h


# ----------------------------------------------------------------------------- closed forms
@pytest.mark.parametrize("body", ["flexible", "rigid"])
def test_zero_input_free_decay_and_step_match_closed_forms(models, points, body):
    # Oracle: x(t) = e^{At} x0 (free decay) and x(t) = A^-1 (e^{At} - I) B e_j (unit step at
    # contact j from rest), evaluated with scipy.linalg.expm of the whole 2n x 2n system.
    model = models[body]
    mf = simulate.modal_form(model)
    ca = simulate.acceleration_rows(model, _rows(model, points))
    a, b = simulate.state_space(model)
    fs, n = 400.0, 4000
    t = np.arange(n) / fs
    zero = np.zeros((n, 8))
    assert np.all(simulate.simulate_inputs(mf, zero, fs, ca) == 0.0)
    assert np.all(simulate.simulate_inputs(mf, zero, fs, ca, start="periodic") == 0.0)
    sample = [1, 7, 100, 1001, n - 1]
    x0 = np.random.default_rng(0).standard_normal(a.shape[0]) * 1e-3
    y = simulate.simulate_inputs(mf, zero, fs, ca, x0=x0)
    ref = np.array([ca @ linalg.expm(a * t[k]) @ x0 for k in sample])
    assert np.max(np.abs(y[sample] - ref)) <= 1e-10 * np.max(np.abs(y))
    for j in (0, 5):
        u = zero.copy()
        u[:, j] = 1.0
        y = simulate.simulate_inputs(mf, u, fs, ca)
        ref = np.array(
            [
                ca @ np.linalg.solve(a, (linalg.expm(a * t[k]) - np.eye(a.shape[0])) @ b[:, j])
                for k in sample
            ]
        )
        assert np.max(np.abs(y[sample] - ref)) <= 1e-10 * np.max(np.abs(y))


def _acc_frf(model, rows, f_hz, contact):
    """Acceleration FRF (m/s^2 per m) from one contact at signed frequencies (H(-f) = conj H(f))."""
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    h = receptance(model, np.abs(f), rows)[:, :, contact] * (-(omega(f) ** 2))[:, None]
    return np.where(f[:, None] < 0, np.conj(h), h)


@pytest.mark.parametrize("body", ["flexible", "rigid"])
def test_sine_at_one_contact_gives_the_frequency_response(models, points, body):
    # Oracle: frf.receptance. The input linear between the samples of sin(w t) is the sum of
    # lines at f + m fs with amplitudes sinc^2(f/fs + m) (the linear-interpolation kernel), which
    # the sampled output sees at f: H_eff = sum_m H(f + m fs) sinc^2(f/fs + m). With the samples
    # pre-emphasised by 1/sinc^2 the m = 0 term is H(f) itself. Checked in the periodic steady
    # state and, from rest, after the transient of simulate.transient_s (1e-6 decay).
    model = models[body]
    rows = _rows(model, points)
    mf = simulate.modal_form(model)
    ca = simulate.acceleration_rows(model, rows)
    fs, n, cycles, contact = 400.0, 8000, 197, 3  # 9.85 Hz, an integer number of periods
    f0 = cycles * fs / n
    t = np.arange(n) / fs
    u = np.zeros((n, 8))
    u[:, contact] = np.sin(2 * np.pi * f0 * t) / np.sinc(f0 / fs) ** 2
    m = np.arange(-200, 201)
    h_eff = _acc_frf(model, rows, f0 + m * fs, contact) * (np.sinc(f0 / fs + m) ** 2)[:, None]
    h_eff = h_eff.sum(axis=0) / np.sinc(f0 / fs) ** 2
    ref = np.imag(h_eff[None, :] * np.exp(2j * np.pi * f0 * t)[:, None])
    y = simulate.simulate_inputs(mf, u, fs, ca, start="periodic")
    assert np.max(np.abs(y - ref)) <= 1e-10 * np.max(np.abs(ref))  # images beyond 200: < 1e-11
    # the images are small: |H_eff / H(f0) - 1| < 1e-3, so amplitude and phase are |H| and arg H
    h0 = _acc_frf(model, rows, [f0], contact)[0]
    assert np.max(np.abs(h_eff / h0 - 1)) < 1e-3
    # from rest: the same after the start-up transient
    n_tr = math.ceil(simulate.transient_s(mf) * fs / n) * n  # whole periods
    y_rest = simulate.simulate_inputs(mf, np.tile(u, (n_tr // n + 1, 1)), fs, ca)[n_tr:]
    assert np.max(np.abs(y_rest - ref)) <= 1e-6 * np.max(np.abs(ref))


# ----------------------------------------------------------------------------- track records
def test_sample_rate_makes_the_wheelbase_whole_samples(flexible):
    # Oracle: the geometry of data/vehicles/shinkansen100.csv: offsets 0, 2.5, 17.5, 20 m.
    for v_kmh in (90.0, 200.0, 300.0, 396.0):
        v = v_kmh / 3.6
        fs, dx, off, integer = simulate.sample_rate(flexible, v, 400.0)
        assert integer and 400.0 <= fs <= 400.0 + v / 2.5 + 1e-9
        np.testing.assert_allclose(dx, v / fs, rtol=1e-15)
        np.testing.assert_allclose(off * dx, [20.0, 17.5, 2.5, 0.0], atol=1e-12)
        assert np.all(off == np.round(off))
    fs, _, off, _ = simulate.sample_rate(flexible, 300 / 3.6, 400.0)
    assert fs == pytest.approx(400.0, rel=1e-15)


def _line_prediction(model, points, run, rows=None):
    """Predicted DFT of a periodic record from the DFT of its (pre-emphasised) rail profiles:
    Y_l = sum_w (H_wR,eff ZR_l + H_wL,eff ZL_l) e^{j 2 pi l o_w / N} with the FOH images."""
    n, fs = run.n_samples, run.fs_hz
    l = np.arange(n // 2 + 1)
    f = l * fs / n
    zr, zl = (np.fft.rfft(z) for z in run.profiles)
    line = (zr != 0) | (zl != 0)
    if rows is None:
        rows = {k: model.body_vector(p.x_m, p.y_m) for k, p in points.items()}
    common = np.zeros((line.sum(), len(rows), 4), dtype=complex)
    diff = np.zeros_like(common)
    for m in range(-20, 21):
        fm = f[line] + m * fs
        wt = wheel_transfer(model, np.abs(fm), rows)
        c, d = wt.common, wt.diff
        neg = fm < 0
        c[neg], d[neg] = np.conj(c[neg]), np.conj(d[neg])
        weight = (np.sinc(fm / fs) ** 2)[:, None, None]
        common += weight * c
        diff += weight * d
    shift = np.exp(2j * np.pi * np.outer(l[line], run.offsets) / n)[:, None, :]
    h_r, h_l = (common + diff) / 2, (common - diff) / 2
    y = np.zeros((l.size, len(rows)), dtype=complex)
    y[line] = np.sum(shift * (h_r * zr[line, None, None] + h_l * zl[line, None, None]), axis=-1)
    return y


@pytest.mark.parametrize("body", ["flexible", "rigid"])
def test_every_line_of_a_track_record_is_the_frequency_response(models, points, body):
    # Oracle: response.wheel_transfer. A periodic record in steady state is a sum of lines; each
    # line of the output is the wheelset transfer functions times the lines of the two rail
    # profiles, delayed by the wheelset offsets, with the FOH images folded back (as in the sine
    # test). Checked on the complex DFT, all points, all coherence models, at 300 km/h: this is
    # the whole chain (exact delays, pre-emphasis, periodic steady state) to round-off.
    model = models[body]
    for coherence in COHERENCES:
        run = simulate.run_track(
            model,
            SPECTRUM,
            300 / 3.6,
            points,
            record_s=30.0,
            seed=4,
            coherence=coherence,
            keep_profiles=True,
        )
        got = np.fft.rfft(run.values, axis=0)
        want = _line_prediction(model, points, run)
        assert np.max(np.abs(got - want)) <= 1e-8 * np.max(np.abs(want)), coherence


def test_roll_records_follow_the_roll_frequency_response(flexible, points):
    # Oracle: as the line test, with the roll rows (model.roll_vector) of the cross-sections.
    run = simulate.run_track(
        flexible,
        SPECTRUM,
        300 / 3.6,
        points,
        record_s=30.0,
        seed=4,
        quantity="roll",
        keep_profiles=True,
    )
    rows = {k: flexible.roll_vector(p.x_m) for k, p in points.items()}
    want = _line_prediction(flexible, points, run, rows)
    got = np.fft.rfft(run.values, axis=0)
    assert np.max(np.abs(got - want)) <= 1e-8 * np.max(np.abs(want))
    assert run.frame().columns[-1] == "roll_accel_rad_s2"
    with pytest.raises(ValueError, match="vertical"):
        simulate.comfort_time(run)


def test_start_from_rest_agrees_after_the_transient(flexible, points):
    # Oracle: the periodic steady state is the limit of a start from rest; after
    # simulate.transient_s the slowest mode has decayed by 1e-6 (2nd bending, 0.344 1/s: 40 s).
    kw = dict(record_s=30.0, seed=2, coherence="partial")
    periodic = simulate.run_track(flexible, SPECTRUM, 250 / 3.6, points, **kw)
    rest = simulate.run_track(flexible, SPECTRUM, 250 / 3.6, points, start="rest", **kw)
    assert rest.discarded_s == pytest.approx(40.2, abs=0.1)
    scale = np.max(np.abs(periodic.values))
    assert np.max(np.abs(rest.values - periodic.values)) <= 1e-6 * scale


def test_incommensurate_wheelbase_is_shifted_exactly(vehicle, points):
    # Oracle: as the line test, for a wheelbase (2 Lw = 2.4567 m) that shares no divisor with
    # the bogie distance: the profile is advanced by the fractional offsets in the frequency
    # domain, so every line still follows the frequency response.
    model = build_model(with_overrides(vehicle, {"Lw": 1.22835}), 0, 0)
    run = simulate.run_track(
        model, SPECTRUM, 300 / 3.6, points, record_s=30.0, seed=4, keep_profiles=True
    )
    assert not run.integer_offsets and run.fs_hz == pytest.approx(400.0)
    got = np.fft.rfft(run.values, axis=0)
    want = _line_prediction(model, points, run)
    assert np.max(np.abs(got - want)) <= 1e-8 * np.max(np.abs(want))


# ----------------------------------------------------------------------------- statistics
WELCH_SEGMENT_S, WELCH_SEGMENTS = 30.0, 30
WELCH_LEVEL = 0.95
#: Fraction of bins inside the band required at every point. False failure for a random seed:
#: the fraction outside has a standard deviation of 0.0076 over the 886 bins (a Monte Carlo of
#: this estimator on Gaussian white noise, 600 records: the bins are nearly independent); the
#: fractions inside seen here are >= 0.932, so 0.89 lies >= 4.6 sd below any expectation within
#: 1 sd of them: < 2e-6 per point, < 1.5e-5 per test (6 points).
WELCH_INSIDE = 0.89
#: False-failure budget of each statistical test below for a random seed (Bonferroni over the
#: test's m random quantities, each within z standard errors, two-sided normal).
P_FALSE = 5e-5


def _z(m: int) -> float:
    """Standard errors allowed to each of m quantities: P(any outside) <= P_FALSE."""
    return float(stats.norm.isf(P_FALSE / (2 * m)))


_welch_cache: dict = {}


def _welch_run(models, points, body, v_kmh, coherence):
    key = (body, v_kmh, coherence)
    if key not in _welch_cache:
        _welch_cache[key] = simulate.run_track(
            models[body],
            SPECTRUM,
            v_kmh / 3.6,
            points,
            record_s=WELCH_SEGMENT_S * WELCH_SEGMENTS,
            seed=11,
            coherence=coherence,
            method="gaussian",
            band_hz=(0.2, 100.0),
        )
    return _welch_cache[key]


@pytest.mark.parametrize("coherence", COHERENCES)
@pytest.mark.parametrize("v_kmh", [200.0, 300.0])
@pytest.mark.parametrize("body", ["flexible", "rigid"])
def test_welch_psd_lies_in_the_chi_square_band(models, points, body, v_kmh, coherence):
    # Oracle: response.output_psd. A Gaussian record (synthesise_profile method="gaussian"), K =
    # 30 non-overlapping Hann segments of 30 s: estimate/true ~ chi2(2K)/2K where the PSD is
    # smooth over the 0.05 Hz resolution. Level 95 % (two-sided); every bin of 0.5-30 Hz counts
    # (no selection): at least 89 % of them inside the band at each of A-F. The excess over the
    # nominal 5 % outside (about 1-2 %) is the window's leakage into the geometric-filter notches
    # (exact zeros at e.g. 16.67 Hz at 300 km/h) and the 0.11 Hz wide 2nd bending peak.
    run = _welch_run(models, points, body, v_kmh, coherence)
    f, p, k = simulate.welch_psd(run, WELCH_SEGMENT_S)
    assert k == WELCH_SEGMENTS
    band = (f >= 0.5) & (f <= 30.0)
    rows = {n: models[body].body_vector(q.x_m, q.y_m) for n, q in points.items()}
    g = output_psd(wheel_transfer(models[body], f[band], rows), SPECTRUM, v_kmh / 3.6, coherence)
    lo, hi = stats.chi2.ppf([(1 - WELCH_LEVEL) / 2, (1 + WELCH_LEVEL) / 2], 2 * k) / (2 * k)
    ratio = p[band] / g
    inside = np.mean((ratio >= lo) & (ratio <= hi), axis=0)
    assert np.all(inside >= WELCH_INSIDE), dict(zip(points, inside.round(3)))


def _weighted_parts(wt, f_hz, v_m_s, coherence):
    """Wb-weighted PSDs of the two independently synthesised parts of each output of ``wt``
    (response.WheelTransfer on f_hz), (Nf, k) each: partial: Zv through the common input and
    Zc through the difference input; uncorrelated: the right and the left rail; correlated: one
    process (second part zero)."""
    tau = track.delays(wt.wheel_x_m, v_m_s)
    phase = np.exp(-1j * omega(f_hz)[:, None] * tau[None, :])
    gc = np.einsum("fow,fw->fo", wt.common, phase)
    gd = np.einsum("fow,fw->fo", wt.diff, phase)
    n = track.spatial_frequency(f_hz, v_m_s)
    sv = track.temporal_psd(SPECTRUM.vertical(n), v_m_s)[:, None]
    sc = track.temporal_psd(SPECTRUM.cross_level(n), v_m_s)[:, None]
    w2 = (np.abs(comfort.weighting(WB[0], f_hz, WB[1])) ** 2)[:, None]
    if coherence == "partial":
        return w2 * np.abs(gc) ** 2 * sv, w2 * np.abs(gd) ** 2 * sc
    if coherence == "uncorrelated":
        return w2 * np.abs((gc + gd) / 2) ** 2 * (sv + sc), w2 * np.abs((gc - gd) / 2) ** 2 * (
            sv + sc
        )
    return w2 * np.abs(gc) ** 2 * (sv + sc), np.zeros_like(gc.real)


RMS_SPEEDS_KMH = (200.0, 300.0, 360.0)
RMS_TARGET = 0.01  # 3 standard errors of the r.m.s. at most 1 %


@pytest.fixture(scope="module")
def rms_oracle(flexible, points):
    """Frequency-domain ride index (the paper's wb_rms, ride_sweep) at the test speeds, and for
    every (speed, coherence) the record length making 3 standard errors <= 1 %."""
    speeds = np.array(RMS_SPEEDS_KMH) / 3.6
    grid = ride_grid(flexible, v_min_m_s=speeds.min())
    fd = ride_sweep(flexible, grid, points, SPECTRUM, speeds, COHERENCES, "wb_rms")
    f = np.linspace(0.4, 100.0, 99601)  # 0.001 Hz: resolves the 0.11 Hz wide 2nd bending peak
    rows = {k: flexible.body_vector(p.x_m, p.y_m) for k, p in points.items()}
    wt = wheel_transfer(flexible, f, rows)
    analog = np.abs(comfort.weighting(WB[0], f, WB[1]))
    out = {}
    for v_kmh, v in zip(RMS_SPEEDS_KMH, speeds):
        fs = simulate.sample_rate(flexible, v, 400.0)[0]  # the runs' sample rate
        _, hd = signal.sosfreqz(comfort._digital_sos(WB[0], fs, WB[1]), worN=f, fs=fs)
        digital = (np.abs(hd) / analog)[:, None] ** 2
        for coh in COHERENCES:
            ga, gb = _weighted_parts(wt, f, v, coh)
            ms = np.trapezoid(ga + gb, f, axis=0)
            var_t1 = simulate.ms_variance_random_phase(f, ga, gb, 1.0)  # times T: var * T
            # relative SE of the r.m.s. is half that of the mean square
            t_need = float(np.max(var_t1 / ms**2) * (3 * 0.5 / RMS_TARGET) ** 2)
            record = max(60.0, math.ceil(t_need / 60.0) * 60.0)
            se = 0.5 * np.sqrt(var_t1 / record) / ms
            # the digital Wb of comfort.weight_signal vs the analogue (fs >= 400 Hz: < 1e-3)
            bias = np.sqrt(np.trapezoid(digital * (ga + gb), f, axis=0) / ms) - 1
            index = fd[(fd.coherence == coh) & np.isclose(fd.v_m_s, v)]
            index = index.set_index("point")["index"].reindex(list(points)).to_numpy()
            out[(v_kmh, coh)] = dict(record_s=record, se=se, bias=bias, index=index)
    return out


@pytest.mark.parametrize("coherence", COHERENCES)
@pytest.mark.parametrize("v_kmh", RMS_SPEEDS_KMH)
def test_weighted_rms_matches_the_frequency_domain(flexible, points, rms_oracle, v_kmh, coherence):
    # Oracle: ride.ride_sweep, the paper's index (Wb-weighted r.m.s., EN 12299 constants,
    # 0.4-100 Hz), on a random-phase record of the same band over one period of the track.
    # Standard error from the PSD: only the cross terms of the two independently synthesised
    # parts vary (simulate.ms_variance_random_phase, (2/T) int G_a G_b df; zero for correlated
    # rails and for the centre line with partial coherence). Record length: 3 SE <= 1 % at
    # every point. Allowed on top of _z(6) SE: the digital Wb's known deviation from the analogue
    # (computed from its own response: below 5e-4 of the r.m.s. here) and 1e-4 for the alias of
    # the interpolation images and lines vs quadrature (at most 2e-5 and 5e-6: line test and the
    # correlated records). False failure for a random seed: each of the 6 points within
    # _z(6) = 4.46 SE, P_FALSE = 5e-5 per test (the mean square is a sum of many independent
    # line products: normal).
    o = rms_oracle[(v_kmh, coherence)]
    z = _z(len(points))
    assert np.all(3 * o["se"] <= RMS_TARGET) and np.all(z * o["se"] <= 1.5 * RMS_TARGET)
    assert np.all(np.abs(o["bias"]) < 1e-3)
    run = simulate.run_track(
        flexible,
        SPECTRUM,
        v_kmh / 3.6,
        points,
        record_s=o["record_s"],
        seed=7,
        coherence=coherence,
    )
    td = np.array(
        [
            np.sqrt(np.mean(simulate.weighted_steady(run.values[:, j], run.fs_hz) ** 2))
            for j in range(len(points))
        ]
    )
    err = td / o["index"] - 1
    tol = z * o["se"] + np.abs(o["bias"]) + 1e-4
    assert np.all(np.abs(err) <= tol), dict(zip(points, np.round(err / (o["se"] + 1e-12), 2)))


def test_gaussian_p95_factor_on_simulated_blocks(models, points):
    # Oracle: comfort.p95_factor_gaussian (block mean square ~ chi2_nu / nu, nu = 2 B_e T) with
    # the effective bandwidth of the weighted PSD (response.output_psd), against the measured
    # 95th percentile of the 5 s block r.m.s. over the record's r.m.s. (comfort_time). Tolerance:
    # _z(18) = 4.69 order-statistic standard errors of a 95th percentile of n blocks,
    # sqrt(0.05 * 0.95 / n) / density, with the chi-square density (180 blocks here: ~2 %):
    # false failure for a random seed P_FALSE = 5e-5 over the 3 x 6 percentiles.
    body, v_kmh = "flexible", 300.0
    f = np.linspace(0.2, 100.0, 49901)
    rows = {n: models[body].body_vector(q.x_m, q.y_m) for n, q in points.items()}
    wt = wheel_transfer(models[body], f, rows)
    for coherence in COHERENCES:
        run = _welch_run(models, points, body, v_kmh, coherence)
        td = simulate.comfort_time(run)
        psd = output_psd(wt, SPECTRUM, v_kmh / 3.6, coherence)
        for j, name in enumerate(points):
            b_e = comfort.effective_bandwidth(f, psd[:, j], WB[0], (0.2, 100.0), WB[1])
            nu = 2 * b_e * comfort.BLOCK_S
            k95 = comfort.p95_factor_gaussian(b_e)
            density = stats.chi2.pdf(k95**2 * nu, nu) * nu * 2 * k95  # of the block rms / rms
            se = math.sqrt(0.05 * 0.95 / td.n_blocks[j]) / density
            assert abs(td.k95[j] - k95) <= _z(3 * len(points)) * se, (coherence, name, se)


# ----------------------------------------------------------------------------- EN 12299, files
def test_comfort_table_puts_time_and_frequency_domain_side_by_side(flexible, points):
    # Oracle: for correlated rails a random-phase record's mean square is the sum over its lines
    # (no scatter), so the time-domain Wb r.m.s. equals the frequency-domain value to the
    # digital filter's deviation (< 3e-4); Cc(t) is the running 5 s r.m.s. of the same weighted
    # signal, so its mean square over the record equals the record's mean square exactly.
    v = 300 / 3.6
    run = simulate.run_track(
        flexible, SPECTRUM, v, points, record_s=120.0, seed=3, coherence="correlated"
    )
    td = simulate.comfort_time(run)
    f = np.linspace(0.4, 100.0, 99601)
    rows = {n: flexible.body_vector(q.x_m, q.y_m) for n, q in points.items()}
    psd = output_psd(wheel_transfer(flexible, f, rows), SPECTRUM, v, "correlated")
    fd = simulate.comfort_psd(f, psd, list(points))
    table = simulate.comfort_table(td, fd)
    assert set(table.metric) == {"wb_rms", "a_zp95", "k95", "n_mvz", "cc_mean", "sperling_wz"}
    rms = table[table.metric == "wb_rms"]
    assert np.all(np.abs(rms.ratio - 1) < 5e-4)
    sperling = table[table.metric == "sperling_wz"]  # periodogram of the full period: exact lines
    assert np.all(np.abs(sperling.ratio - 1) < 1e-3)
    for j in range(len(points)):
        cc = simulate.continuous_comfort(run.values[:, j], run.fs_hz)
        assert np.mean(cc**2) == pytest.approx(td.wb_rms[j] ** 2, rel=1e-9)
    assert np.all(td.n_mvz == 6 * td.a_zp95) and np.all(td.n_blocks == 24)


def test_same_seed_same_file_byte_for_byte(flexible, points, tmp_path):
    # Oracle: determinism (the same inputs give the same bytes; gzip without name or time stamp).
    kw = dict(record_s=30.0, coherence="uncorrelated")
    paths = []
    for i, seed in enumerate((5, 5, 6)):
        run = simulate.run_track(flexible, SPECTRUM, 300 / 3.6, points, seed=seed, **kw)
        paths.append(tmp_path / f"run{i}.csv.gz")
        simulate.write_run(run, paths[-1])
    data = [p.read_bytes() for p in paths]
    assert data[0] == data[1] and data[0] != data[2]
    frame = pd.read_csv(paths[0])
    assert list(frame.columns[-4:]) == ["x_m", "y_m", "t_s", "accel_m_s2"]
    assert len(frame) == 6 * 12000 and set(frame.point) == set(points)
    assert gzip.decompress(data[0]).startswith(b"body,spectrum,coherence,v_kmh,seed,point")


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(record_s=5.0), "record_s"),
        (dict(record_s=60.0, track_m=1000.0), "exactly one"),
        (dict(record_s=60.0, coherence="half"), "coherence"),
        (dict(record_s=60.0, seed=-1), "seed"),
        (dict(record_s=60.0, band_hz=(10.0, 1.0)), "band_hz"),
        (dict(record_s=60.0, fs_min_hz=150.0), "fs_min_hz"),
        (dict(record_s=60.0, quantity="lateral"), "quantity"),
        (dict(record_s=60.0, method="white"), "method"),
    ],
)
def test_bad_arguments_name_the_parameter(flexible, points, kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate.run_track(flexible, SPECTRUM, 80.0, points, **kwargs)


def test_cli_simulate_writes_a_reproducible_file_and_the_side_by_side_table(tmp_path, capsys):
    # Oracles: determinism (two runs, same bytes) and, for correlated rails, the time-domain Wb
    # r.m.s. equal to the frequency-domain one to the digital filter's deviation (< 5e-4).
    from railride import cli

    args = [
        "simulate",
        "--vehicle",
        str(ROOT / "data" / "vehicles" / "shinkansen100.csv"),
        "--speed-kmh",
        "300",
        "--track-km",
        "3",
        "--seed",
        "1",
        "--points",
        "A;F;20.0,1.2",
        "--coherence",
        "correlated",
    ]
    outs = [tmp_path / "a.csv.gz", tmp_path / "b.csv.gz"]
    for out in outs:
        assert cli.main([*args, "--out", str(out), "--summary", str(tmp_path / "s.csv")]) == 0
    assert outs[0].read_bytes() == outs[1].read_bytes()
    err = capsys.readouterr().err
    assert "fs = 400 Hz" in err and "# (20,1.2): Wb r.m.s." in err
    frame = pd.read_csv(outs[0])
    assert set(frame.point) == {"A", "F", "(20,1.2)"}
    assert frame.t_s.max() == pytest.approx(36.0 - 1 / 400)  # 3 km at 300 km/h, 400 Hz
    table = pd.read_csv(tmp_path / "s.csv")
    rms = table[table.metric == "wb_rms"]
    assert len(rms) == 3 and np.all(np.abs(rms.ratio - 1) < 5e-4)
    assert cli.main([*args, "--duration-s", "60"]) == 2
    assert "exactly one" in capsys.readouterr().err


def test_cli_simulate_by_duration_alone(tmp_path):
    # Oracle: a record of --duration-s 25 at the default fs = 5 f_max (f_max 20 Hz: 100 Hz) is
    # 2500 samples, t from 0 to 25 - 1/100 s. A mutant that refused a run given by its
    # duration alone ((track_km is None) >= (duration_s is None)) survived: every test gave
    # --track-km.
    from railride import cli

    out = tmp_path / "run.csv.gz"
    args = ["simulate", "--vehicle", str(ROOT / "data" / "vehicles" / "shinkansen100.csv")]
    args += ["--speed-kmh", "300", "--duration-s", "25", "--seed", "1", "--points", "A"]
    args += ["--rigid", "--f-min", "0.4", "--f-max", "20", "--out", str(out)]
    assert cli.main(args) == 0
    frame = pd.read_csv(out)
    assert len(frame) == 2500
    assert frame.t_s.max() == pytest.approx(25.0 - 1 / 100, rel=1e-12)


def test_ms_variance_random_phase_against_its_derivation_and_a_seeded_simulation():
    # This helper sets the record lengths and standard errors of the statistical tests above,
    # so it is checked itself (a helper setting a test's tolerance was never checked).
    # Oracle 1, closed form: two sums of harmonics f_k = k/T with amplitudes A_k, B_k and
    # independent uniform phases have, over one period, ms = sum (A^2 + B^2)/2 +
    # sum A B cos(theta_k), so var(ms) = sum A^2 B^2 / 2; with G df = amplitude^2 / 2 on the
    # grid df = 1/T (zero at both ends: the trapezoid is the plain sum) the helper must give
    # it to round-off (1e-12). Oracle 2, the same in the time domain: 20,000 seeded draws of
    # both phase sets, ms from 64 samples per period (exact below Nyquist). The sample
    # variance's relative standard error is sqrt((kurtosis - 1) / M) <= 0.01 (kurtosis of
    # the near-Gaussian sum about 3); the band 0.06 is 6 sigma: false-failure probability
    # for a random seed < 1e-8.
    t_rec, k = 2.0, np.arange(1, 13)
    amp_a, amp_b = 1.0 / k, np.sqrt(k) / 5.0
    f = np.arange(0, k.size + 2) / t_rec
    ga = np.zeros(f.size)
    gb = np.zeros(f.size)
    ga[1:-1], gb[1:-1] = amp_a**2 / 2 * t_rec, amp_b**2 / 2 * t_rec
    var = float(simulate.ms_variance_random_phase(f, ga, gb, t_rec))
    assert var == pytest.approx(np.sum(amp_a**2 * amp_b**2) / 2, rel=1e-12)
    rng = np.random.default_rng(20261219)
    draws, n = 20_000, 64
    t = np.arange(n) * t_rec / n
    wt = 2 * np.pi * np.outer(k / t_rec, t)  # (K, N)
    pa, pb = rng.uniform(0, 2 * np.pi, (2, draws, k.size, 1))
    y = np.einsum("k,mkn->mn", amp_a, np.cos(wt + pa)) + np.einsum(
        "k,mkn->mn", amp_b, np.cos(wt + pb)
    )
    ms = np.mean(y**2, axis=1)
    assert abs(np.var(ms, ddof=1) / var - 1) < 0.06


# ------------------------------------------------------- an imported mode set with equipment
def test_imported_modes_and_equipment_welch_in_the_chi_square_band(imported, points):
    # Oracle and level as test_welch_psd_lies_in_the_chi_square_band, for the FE beam's mode set
    # with two bodies under the floor (conftest.imported_vehicle): the time-domain simulator
    # and the frequency-domain chain agree for any model the assembly builds. False failure for
    # a random seed as there (WELCH_INSIDE; the fractions inside are 0.941-0.962 at seed 11).
    run = simulate.run_track(
        imported,
        SPECTRUM,
        300 / 3.6,
        points,
        record_s=WELCH_SEGMENT_S * WELCH_SEGMENTS,
        seed=11,
        coherence="partial",
        method="gaussian",
        band_hz=(0.2, 100.0),
    )
    f, p, k = simulate.welch_psd(run, WELCH_SEGMENT_S)
    band = (f >= 0.5) & (f <= 30.0)
    rows = {n: imported.body_vector(q.x_m, q.y_m) for n, q in points.items()}
    g = output_psd(wheel_transfer(imported, f[band], rows), SPECTRUM, 300 / 3.6, "partial")
    lo, hi = stats.chi2.ppf([(1 - WELCH_LEVEL) / 2, (1 + WELCH_LEVEL) / 2], 2 * k) / (2 * k)
    ratio = p[band] / g
    inside = np.mean((ratio >= lo) & (ratio <= hi), axis=0)
    assert np.all(inside >= WELCH_INSIDE), dict(zip(points, inside.round(3)))


def test_imported_modes_and_equipment_rms_matches_the_frequency_domain(imported, points):
    # Oracle and tolerance as test_weighted_rms_matches_the_frequency_domain (_z(points) SE + the
    # digital Wb's bias + 1e-4: false failure for a random seed P_FALSE = 5e-5), at 300 km/h,
    # partial coherence, for the imported model.
    v = 300 / 3.6
    grid = ride_grid(imported, v_min_m_s=v)
    fd = ride_sweep(imported, grid, points, SPECTRUM, [v], ["partial"], "wb_rms")
    index = fd.set_index("point")["index"].reindex(list(points)).to_numpy()
    f = np.linspace(0.4, 100.0, 99601)
    rows = {k: imported.body_vector(p.x_m, p.y_m) for k, p in points.items()}
    wt = wheel_transfer(imported, f, rows)
    fs = simulate.sample_rate(imported, v, 400.0)[0]
    _, hd = signal.sosfreqz(comfort._digital_sos(WB[0], fs, WB[1]), worN=f, fs=fs)
    digital = (np.abs(hd) / np.abs(comfort.weighting(WB[0], f, WB[1])))[:, None] ** 2
    ga, gb = _weighted_parts(wt, f, v, "partial")
    ms = np.trapezoid(ga + gb, f, axis=0)
    var_t1 = simulate.ms_variance_random_phase(f, ga, gb, 1.0)
    record = max(60.0, math.ceil(float(np.max(var_t1 / ms**2) * 150.0**2) / 60.0) * 60.0)
    se = 0.5 * np.sqrt(var_t1 / record) / ms
    bias = np.sqrt(np.trapezoid(digital * (ga + gb), f, axis=0) / ms) - 1
    run = simulate.run_track(
        imported, SPECTRUM, v, points, record_s=record, seed=7, coherence="partial"
    )
    td = np.array(
        [
            np.sqrt(np.mean(simulate.weighted_steady(run.values[:, j], run.fs_hz) ** 2))
            for j in range(len(points))
        ]
    )
    tol = _z(len(points)) * se + np.abs(bias) + 1e-4
    assert np.all(np.abs(td / index - 1) <= tol)

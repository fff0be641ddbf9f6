"""Tests for railride.comfort.  Each test names its oracle and why its tolerance is what
it is.  Oracle files live in data/standards/ (provenance in data/standards/README.md)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from conftest import wb_by_hand
from railride import comfort as c

DATA = Path(__file__).resolve().parents[1] / "data" / "standards"


def _rows(name):
    with open(DATA / name, newline="") as fh:
        return list(csv.DictReader(fh))


def _half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of a tabulated number."""
    s = printed.strip()
    dec = len(s.split(".")[1]) if "." in s else 0
    return 0.5 * 10.0 ** (-dec)


# ------------------------------------------------------------- tabulated weightings
@pytest.mark.parametrize(
    "row",
    [r for r in _rows("iso8041_reference_values.csv") if r["weighting"] in c.WEIGHTING_NAMES],
    ids=lambda r: r["weighting"],
)
def test_iso8041_reference_frequency_values(row):
    """Oracle: ISO 8041 values at the reference frequency 100 rad/s (ZETLAB table,
    iso8041_reference_values.csv), printed to 4 digits -> tolerance half a unit in the
    last printed digit."""
    f = float(row["omega_ref_rad_s"]) / (2 * np.pi)
    got = abs(c.weighting(row["weighting"], f, row["variant"] or None))
    assert abs(got - float(row["value"])) <= _half_unit(row["value"])


def test_wb_variants_are_distinct_and_named_correctly():
    """Oracle: the same ISO 8041 value |Wb(100 rad/s)| = 0.8126 (ISO 2631-4 Wb).  The EN
    12299 constants give 0.9207 there, so the 'iso8041' name must match the table and
    'en12299' must not (guards against swapped constants); default is 'iso8041'."""
    f = 100 / (2 * np.pi)
    assert abs(abs(c.weighting("Wb", f)) - 0.8126) <= 5e-5
    assert abs(abs(c.weighting("wb", f, "iso8041")) - 0.8126) <= 5e-5
    assert abs(abs(c.weighting("Wb", f, "en12299")) - 0.8126) > 0.05


_T3 = _rows("iso2631_1_table3_transcription.csv")


@pytest.mark.parametrize(
    "row",
    [r for r in _T3 if r["status"] == "ok"],
    ids=lambda r: f"{r['weighting']}@{r['f_nominal_hz']}",
)
def test_iso2631_table3_transcription(row):
    """Oracle: ISO 2631-1 Table 3 (Wk, Wd) x1000 at nominal band frequencies, from a
    public transcription (low-medium confidence, see README).  Tolerance: half a unit
    in the last printed digit (the table's precision)."""
    got = 1000 * abs(c.weighting(row["weighting"], float(row["f_nominal_hz"])))
    assert abs(got - float(row["factor_x1000"])) <= _half_unit(row["factor_x1000"])


def test_iso2631_table3_disputed_rows():
    """Oracle: the three 'disputed' transcription rows.  Wk(1.25 Hz) and Wk(16 Hz) are
    asserted within ONE unit of the last printed digit (they are rounded the other way
    by 0.05 and 0.2 units; recorded as disputed, not silently widened).  Wd(10 Hz) =
    212 disagrees with the formula (201.7); ISO 8041-1 Annex B has Wd(10 Hz) = 0.2017
    (iso8041_1_annexB_design_goals.csv), which is tested instead, to 4 digits."""
    d = {
        (r["weighting"], float(r["f_nominal_hz"])): float(r["factor_x1000"])
        for r in _T3
        if r["status"] == "disputed"
    }
    assert set(d) == {("Wk", 1.25), ("Wk", 16.0), ("Wd", 10.0)}
    for f in (1.25, 16.0):
        assert abs(1000 * abs(c.weighting("Wk", f)) - d[("Wk", f)]) <= 1.0
    assert abs(1000 * abs(c.weighting("Wd", 10.0)) - d[("Wd", 10.0)]) > 5
    assert abs(abs(c.weighting("Wd", 10.0)) - 0.2017) <= 5e-5


_ANNEX_B = _rows("iso8041_1_annexB_design_goals.csv")


@pytest.mark.parametrize("name", ["Wb", "Wc", "Wd", "Wk"])
def test_iso8041_annexB_design_goals(name):
    """Oracle: ISO 8041-1:2017 Annex B design-goal factors at every one-third-octave centre
    10^(n/10) Hz, n = -10..26 (iso8041_1_annexB_design_goals.csv, 4 significant digits;
    provenance in data/standards/README.md).  Tolerance: half a unit in the 4th significant
    digit of each printed factor.  Wb is the ISO 8041 / ISO 2631-4 variant."""
    rows = [r for r in _ANNEX_B if r["weighting"] == name]
    assert len(rows) == 37
    for r in rows:
        value = float(r["factor"])
        half = 0.5 * 10.0 ** (np.floor(np.log10(value)) - (int(r["significant_digits"]) - 1))
        got = abs(c.weighting(name, float(r["f_centre_hz"]), "iso8041"))
        assert abs(got - value) <= half, (name, r["band_number"], got, value)


@pytest.mark.parametrize("variant", ["en12299", "iso8041"])
def test_wb_against_an_independent_formulation(variant):
    """Oracle for the EN 12299 Wb, for which no tabulated values were found: the analogue
    transfer function rebuilt from the constants of en12299_wb_parameters.csv (provenance in
    data/standards/README.md) in the EN normalisation (step -> K = 0.4 at DC, not the module's
    K = 1.024 at high frequency), multiplied out into one degree-8 rational function and
    evaluated by scipy.signal.freqs (conftest.wb_by_hand): independent of the module's
    constants, normalisation and stage-by-stage evaluation.  Complex values at the 37 Annex B
    band centres; both are double-precision evaluations of the same function (measured
    agreement 1e-15): rtol 1e-12.  The ISO row is checked the same way; its constants are those
    of iso8041_weighting_parameters.csv, which Annex B above pins."""
    p = next(r for r in _rows("en12299_wb_parameters.csv") if r["variant"] == variant)
    iso = next(r for r in _rows("iso8041_weighting_parameters.csv") if r["weighting"] == "Wb")
    if variant == "iso8041":
        for key in ("f1_hz", "f2_hz", "f3_hz", "f4_hz", "Q4", "f5_hz", "Q5", "f6_hz", "Q6", "K"):
            assert float(p[key]) == float(iso[key]), key
    f = np.array([float(r["f_centre_hz"]) for r in _ANNEX_B if r["weighting"] == "Wb"])
    np.testing.assert_allclose(
        c.weighting("Wb", f, variant), wb_by_hand(f, variant), rtol=1e-12, atol=0
    )


# ------------------------------------------------------------- closed-form checks
@pytest.mark.parametrize(
    "name,variant,dc",
    [
        ("Wb", "iso8041", 0.4),
        ("Wb", "en12299", 0.4),  # 1.024*(2.5/4)^2 = 0.4
        ("Wk", None, (2.37 / 3.35) ** 2),
        ("Wd", None, 1.0),
        ("Wc", None, 1.0),
    ],
)
def test_low_frequency_asymptote_and_K_normalisation(name, variant, dc):
    """Closed form: for f << f1 the 2nd-order high-pass gives |W| -> G0 (f/f1)^2 with
    G0 = K (f5/f6)^2 the DC gain of the other stages.  For Wb this is the
    K-normalisation relation 0.4*(4/2.5)^2 = 1.024 (EN K=0.4 at DC == ISO K=1.024).
    At f = 1e-4 Hz the neglected terms are O(f/f1) ~ 3e-4 -> rtol 1e-3."""
    assert 0.4 * (4 / 2.5) ** 2 == pytest.approx(1.024, abs=1e-12)
    f = 1e-4
    got = abs(c.weighting(name, f, variant)) / (f / 0.4) ** 2
    assert got == pytest.approx(dc, rel=1e-3)


def test_wp_structure_unverified():
    """Closed form for the UNVERIFIED Wp (Wd without high-pass): |Wp(0)| = 1, and
    Wp/Wd = 1/Hh exactly, so |Wp(0.4 Hz)/Wd(0.4 Hz)| = sqrt(2) (Butterworth -3 dB at
    f1).  Only structure is testable; no table exists."""
    assert abs(c.weighting("Wp", 0.0)) == pytest.approx(1.0, rel=1e-12)
    r = c.weighting("Wp", 0.4) / c.weighting("Wd", 0.4)
    assert abs(r) == pytest.approx(np.sqrt(2), rel=1e-9)
    assert np.angle(r, deg=True) == pytest.approx(-90.0, abs=1e-6)


def test_phase_closed_form_at_corners():
    """Closed form (no tabulated phase found): at f1 the high-pass contributes +90 deg,
    so angle(Wd(f1)) = 90 deg + angle(Ht(f1)) + angle(Hl(f1)); with Ht, Hl from the
    ISO 8041 stage formulae evaluated by hand in the test (rtol machine precision)."""
    f = 0.4
    s = 2j * np.pi * f
    w2, w3, w4 = 2 * np.pi * 100, 2 * np.pi * 2, 2 * np.pi * 2
    ht = (1 + s / w3) / (1 + s / (0.63 * w4) + (s / w4) ** 2)
    hl = 1 / (1 + np.sqrt(2) * s / w2 + (s / w2) ** 2)
    expected = np.pi / 2 + np.angle(ht) + np.angle(hl)
    assert np.angle(c.weighting("Wd", f)) == pytest.approx(expected, abs=1e-12)
    assert abs(c.weighting("Wd", f)) == pytest.approx(abs(ht * hl) / np.sqrt(2), rel=1e-12)


# ----------------------------------------------------------------- digital filters
@pytest.mark.parametrize("name", ["Wb", "Wd", "Wk", "Wc"])
def test_digital_filter_gain_and_phase_against_analogue(name):
    """Oracle: the analogue W(j w).  A 5 Hz sine through the causal digital filter at
    fs = 1000 Hz; steady state demodulated over the last 20 s (integer cycles).
    Bilinear error at 5 Hz is < n (pi f/fs)^2/3 = 2*8e-5 in gain -> rtol 5e-4.  Phase:
    prewarping moves each stage's prototype corner by (pi f_c/fs)^2/3; the dominant
    term is the 100 Hz low-pass, whose phase at f is -sqrt(2) f/f2, giving an error of
    sqrt(2)(f/f2)(pi f2/fs)^2/3 = 2.3e-3 rad = 0.13 deg -> tolerance 0.2 deg.
    Zero-phase filtering would give |W|^2 and 0 deg and fail both."""
    fs, f = 1000.0, 5.0
    t = np.arange(0, 40, 1 / fs)
    y = c.weight_signal(name, np.sin(2 * np.pi * f * t), fs)
    tt, yy = t[-20000:], y[-20000:]
    z = 2 * np.mean(yy * np.exp(-2j * np.pi * f * tt))  # = |H| e^{j(phi - pi/2)}
    w = c.weighting(name, f)
    assert abs(z) == pytest.approx(abs(w), rel=5e-4)
    assert np.degrees(np.angle(z * 1j)) == pytest.approx(np.degrees(np.angle(w)), abs=0.2)


def _digital_gain(name, f_hz, fs_hz, variant=None):
    """|H(e^{j 2 pi f / fs})| of the causal digital weighting, by scipy.signal.sosfreqz."""
    from scipy import signal

    _, h = signal.sosfreqz(c._digital_sos(name, fs_hz, variant), worN=f_hz, fs=fs_hz)
    return np.abs(h)


def test_parseval_weighted_rms_psd_vs_time():
    """Oracle: Parseval.  A periodic random-phase multisine (period T = 200 s, fs =
    1000 Hz, seed 1) synthesised from a PSD on the lines k/T; filtered causally over two
    periods, the second period is the steady state (the slowest pole, the 0.4 Hz high-pass,
    decays as exp(-1.8 t)).  Over a whole period the cross terms of distinct lines vanish
    exactly, so the time mean square is sum_k |Hd(f_k)|^2 P_k with Hd the digital filter's own
    response (scipy.signal.sosfreqz) -- equal to round-off (rtol 1e-9) -- while the PSD rms is
    sum_k |W(f_k)|^2 P_k with the analogue W (the trapezoid rule on the line grid is the plain
    sum, the PSD being 0 at both ends).  Their ratio therefore lies between the smallest and
    the largest |Hd/W| over the lines that carry power (computed here, the bilinear error of
    the prewarped stages): no further tolerance."""
    fs, T = 1000.0, 200.0
    n = int(fs * T)
    f = np.fft.rfftfreq(n, 1 / fs)
    psd = np.where(
        (f >= 0.2) & (f <= 30),
        0.01 / (1 + ((f - 1.2) / 0.5) ** 2) + 0.002 / (1 + ((f - 9.0) / 1.0) ** 2),
        0.0,
    )
    df = 1 / T
    amp = np.sqrt(2 * psd * df)
    rng = np.random.default_rng(1)
    spec = amp * np.exp(2j * np.pi * rng.random(f.size)) * n / 2
    x = np.fft.irfft(spec, n)
    x2 = np.tile(x, 2)
    lines = psd > 0
    for name in ("Wb", "Wd", "Wk"):
        y = c.weight_signal(name, x2, fs)[n:]
        a_time = np.sqrt(np.mean(y**2))
        hd = _digital_gain(name, f[lines], fs)
        assert a_time == pytest.approx(np.sqrt(np.sum(hd**2 * psd[lines] * df)), rel=1e-9)
        a_psd = c.weighted_rms(f, psd, name)
        ratio = hd / np.abs(c.weighting(name, f[lines]))
        assert ratio.min() * (1 - 1e-9) <= a_time / a_psd <= ratio.max() * (1 + 1e-9), name
        assert ratio.max() - ratio.min() < 6e-3  # the bilinear error stays below 0.6 %
    # unweighted: exact Parseval up to rounding
    assert np.sqrt(np.mean(x**2)) == pytest.approx(c.weighted_rms(f, psd), rel=1e-9)


# ------------------------------------------------------------------ PSD integration
def test_band_rms_nonuniform_grid_exact():
    """Closed form: for a linear PSD G(f) = a + b f the trapezoid rule is exact on any
    grid, and linear edge interpolation is exact too, so band_rms over [lo, hi] must
    equal sqrt(a (hi-lo) + b (hi^2-lo^2)/2) to rounding (rtol 1e-12)."""
    f = np.array([0.0, 0.3, 0.35, 1.1, 2.0, 2.05, 7.3, 10.0])
    g = 0.2 + 0.05 * f
    lo, hi = 0.5, 7.0
    exact = np.sqrt(0.2 * (hi - lo) + 0.05 * (hi**2 - lo**2) / 2)
    assert c.band_rms(f, g, lo, hi) == pytest.approx(exact, rel=1e-12)
    assert c.weighted_rms(f, g) == pytest.approx(np.sqrt(0.2 * 10 + 0.05 * 50), rel=1e-12)


# ------------------------------------------------------------------- hand checks
def test_nmv_pure_sinusoid_by_hand():
    """Hand check: a vertical sine of amplitude 1 m/s^2 at 100 rad/s has 5 s rms
    |Wb|/sqrt(2) in every block, so N_MV = 6 * 0.8126 / sqrt(2) = 3.4475 (ISO Wb
    reference value).  Tolerances: table rounding 6e-5 rel, bilinear at 16 Hz/1000 Hz
    2e-4, non-integer cycles per 5 s block <= 1/(w T) = 2e-3 in mean square -> 1e-3 in
    rms -> rtol 1.5e-3.  Also N_MVZ from a line spectrum with p95 = 1 (a sine has no
    block-to-block spread)."""
    fs = 1000.0
    t = np.arange(0, 300, 1 / fs)
    az = np.sin(100 * t)
    zero = np.zeros_like(t)
    expected = 6 * 0.8126 / np.sqrt(2)
    assert c.n_mv_time(zero, zero, az, fs, variant="iso8041") == pytest.approx(expected, rel=1.5e-3)
    f0 = 100 / (2 * np.pi)
    fg = np.array([f0 - 0.01, f0, f0 + 0.01])
    g = np.array([0.0, 0.5 / 0.01, 0.0])  # trapezoid integral = 0.5 = A^2/2
    assert c.n_mvz_from_psd(fg, g, p95=1.0, variant="iso8041") == pytest.approx(expected, rel=1e-3)
    assert c.n_mv(0, 0, 0.8126 / np.sqrt(2)) == pytest.approx(expected, rel=1e-12)
    assert c.n_mv_label(expected) == "medium"
    assert c.n_mv(0.3, 0.4, 0.0) == pytest.approx(3.0, rel=1e-12)  # 6*0.5


def test_sperling_sinusoid_by_hand():
    """Hand check: 4 Hz vertical sine, amplitude 50 cm/s^2.
    B(4) = 0.588 sqrt((1.911*16 + 4^2)/((1-0.2777*16)^2 + (6.252-0.0368*64)^2))
         = 0.588 sqrt(46.576/(11.856+15.186)) = 0.7717, so Wz = (50*0.7717)^0.3 = 2.992
    (hand rounding of B to 4 digits -> rtol 1e-4).  Independent oracle: Sperling's
    original Wz = 0.896 (A^3 F(f)/f)^0.1 with F = 0.325 f^2 gives 2.97; the fitted B
    differs from F by ~2 % -> agreement within 1 %."""
    fs = 200.0
    t = np.arange(0, 10, 1 / fs)  # 40 whole cycles
    a = 0.5 * np.sin(2 * np.pi * 4 * t)
    wz_hand = (50 * 0.7717) ** 0.3
    assert c.sperling_wz_time(a, fs) == pytest.approx(wz_hand, rel=1e-4)
    fg = np.array([3.99, 4.0, 4.01])
    g = np.array([0.0, 0.125 / 0.01, 0.0])  # mean square 0.125 (m/s^2)^2
    assert c.sperling_wz(fg, g) == pytest.approx(wz_hand, rel=2e-4)
    classic = 0.896 * (50**3 * 0.325 * 16 / 4) ** 0.1
    assert c.sperling_wz_time(a, fs) == pytest.approx(classic, rel=0.01)
    assert c.sperling_wz_time(a, fs, "lateral") == pytest.approx(wz_hand * 1.25**0.3, rel=1e-4)


def test_combine_wz_rule():
    """Composition rule (sum Wz^10)^(1/10): two equal components 3 -> 3*2^0.1 = 3.2154;
    a single one is unchanged; a zero component adds nothing (exact arithmetic)."""
    assert c.combine_wz([3.0, 3.0]) == pytest.approx(3 * 2**0.1, rel=1e-12)
    assert c.combine_wz([2.5]) == pytest.approx(2.5, rel=1e-12)
    assert c.combine_wz([2.0, 0.0]) == pytest.approx(2.0, rel=1e-12)


def test_cc_time_sinusoid():
    """Hand check: Cc of a steady 2 Hz lateral sine (amplitude 1) is |Wd(2)|/sqrt(2)
    once a full 5 s window has passed (10 whole cycles; bilinear at 2 Hz/500 Hz < 1e-4),
    NaN before; sampled at t >= 10 s so the filter transient has decayed (rtol 1e-3)."""
    fs = 500.0
    t = np.arange(0, 20, 1 / fs)
    cc = c.cc_time(np.sin(2 * np.pi * 2 * t), fs, "y")
    assert np.all(np.isnan(cc[: int(5 * fs) - 1]))
    assert cc[int(12 * fs)] == pytest.approx(abs(c.weighting("Wd", 2.0)) / np.sqrt(2), rel=1e-3)


def test_iso2631_and_en12299_labels():
    """Scales from the comfort fact sheet: ISO 2631-1 Annex C zones (overlapping) and the
    EN 12299:2009 N_MV scale, checked at and around zone limits."""
    assert c.iso2631_comfort_label(0.2) == "not uncomfortable"
    assert c.iso2631_comfort_label(0.315) == "a little uncomfortable"
    assert c.iso2631_comfort_label(0.55) == "a little uncomfortable or fairly uncomfortable"
    assert c.iso2631_comfort_label(3.0) == "extremely uncomfortable"
    assert c.n_mv_label(1.49) == "very comfortable"
    assert c.n_mv_label(1.5) == "comfortable"
    assert c.n_mv_label(4.5) == "very uncomfortable"
    assert c.iso2631_total_aw(0.3, 0.4, 0.0) == pytest.approx(0.5, rel=1e-12)


# --------------------------------------------------- p95: time series vs PSD estimate
def _block_ms_distribution(weighted_psd, period_s, fs_hz, block_s=5.0, step=4):
    """Cumulant-matched (Pearson) distribution of the mean square over one block of a
    stationary Gaussian process given by its one-sided PSD on the lines k/period_s of a
    record sampled at ``fs_hz`` (numpy.fft.rfftfreq grid).

    The autocovariance at the sample lags is R_m = sum_k P_k cos(2 pi k m / N), P_k = S_k/T
    (one inverse real FFT). The block mean square (1/N_b) y^T y of the N_b samples taken every
    ``step``-th sample (100 Hz: above twice the 40 Hz top of y^2) is sum_i l_i chi2_1
    with l_i the eigenvalues of the block covariance R(t_i - t_j) / N_b, so its cumulants are
    k_r = 2^(r-1) (r-1)! sum l_i^r exactly. The shifted, scaled chi-square matching k1, k2, k3
    is returned as a frozen scipy distribution.
    """
    from scipy import linalg

    n = 2 * (weighted_psd.size - 1)
    r = np.fft.irfft(weighted_psd / period_s * n / 2, n)[: round(block_s * fs_hz) : step]
    lam = linalg.eigvalsh(linalg.toeplitz(r)) / r.size
    k1, k2, k3 = lam.sum(), 2 * np.sum(lam**2), 8 * np.sum(lam**3)
    nu = 8 * k2**3 / k3**2
    scale = k3 / (4 * k2)
    return stats.chi2(nu, loc=k1 - scale * nu, scale=scale)


def test_nmv_time_vs_psd_gaussian():
    """Oracle: 95th percentile of 5 s rms of a stationary Gaussian process.  A 30 min
    periodic Gaussian signal (complex Gaussian spectral lines, seed 7, fs = 400 Hz) with
    a car-body-like PSD; the library's PSD estimate uses k95 = sqrt(chi2_0.95(nu)/nu),
    nu = 2 B_e T.  Tolerance, term by term, each computed here:
    * sampling: se = sqrt(0.05*0.95/n)/p(r95) of an empirical 95th percentile of n = 359
      block values, p the density of the block rms; z se with z = 4.22: P(|normal| > z)
      = 2.5e-5 per weighting, a false failure for a random seed below 5e-5 for the two;
    * the estimator's own approximation: its k95 against the 95th percentile of the block
      mean square from its exact first three cumulants (_block_ms_distribution; what remains,
      from the 4th cumulant on, is orders below the sampling term);
    * the digital filter: the largest |Hd/W - 1| over the lines carrying power.
    The 'rms as p95' shortcut (p95=1) must fall outside it."""
    fs, T = 400.0, 1800.0
    n = int(fs * T)
    f = np.fft.rfftfreq(n, 1 / fs)
    band = (f > 0.1) & (f < 20)
    psd = {
        "z": np.where(
            band, 0.02 / (1 + ((f - 1.1) / 0.25) ** 2) + 0.004 / (1 + ((f - 9.0) / 0.4) ** 2), 0.0
        ),
        "y": np.where(band, 0.01 / (1 + ((f - 0.9) / 0.3) ** 2), 0.0),
    }
    rng = np.random.default_rng(7)
    sig = {}
    for k, g in psd.items():
        coef = rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)
        coef *= np.sqrt(g * (1 / T) / 2) * n / 2 * np.sqrt(2)
        sig[k] = np.fft.irfft(coef, n)
    rel = 0.0
    for k, name in (("z", "Wb"), ("y", "Wd")):
        br = c.block_rms(c.weight_signal(name, sig[k], fs, "en12299"), fs)[1:]  # 1st: transient
        p95_time = np.percentile(br, 95)
        a = c.weighted_rms(f, psd[k], name, variant="en12299")
        est = c.p95_from_psd(f, psd[k], name)  # default: gaussian, en12299
        w2 = np.abs(c.weighting(name, f, "en12299")) ** 2
        ms = _block_ms_distribution(w2 * psd[k], T, fs)
        assert ms.mean() == pytest.approx(a**2, rel=1e-12)  # the same process
        r95 = np.sqrt(ms.ppf(0.95))
        density = 2 * r95 * ms.pdf(r95**2)  # of the block rms at its 95th percentile
        se = np.sqrt(0.05 * 0.95 / br.size) / density / a
        model = abs(est / r95 - 1.0) * est / a
        hd = _digital_gain(name, f[band], fs, "en12299")
        digital = np.max(np.abs(hd / np.sqrt(w2[band]) - 1))
        tol = stats.norm.isf(5e-5 / 4) * se + model + digital * est / a  # z = 4.22
        assert p95_time / a == pytest.approx(est / a, abs=tol)
        assert abs(p95_time / a - 1.0) > tol  # the k95 = 1 shortcut is rejected
        rel = max(rel, tol / (est / a))
    nm_t = c.n_mv_time(np.zeros(n), sig["y"], sig["z"], fs)
    nm_p = c.n_mv_from_psd(f, np.zeros_like(f), psd["y"], psd["z"])
    assert nm_t == pytest.approx(nm_p, rel=rel)  # worst per-axis relative tolerance


def test_p95_factor_gaussian_limits():
    """Closed form: chi-square quantile vs its normal approximation 1 + 1.645/sqrt(4 B T)
    for large B T (B = 50 Hz, T = 5 s: difference O(1/(B T)) ~ 1e-3)."""
    k = c.p95_factor_gaussian(50.0)
    assert k == pytest.approx(1 + 1.645 / np.sqrt(4 * 50 * 5), abs=2e-3)
    assert c.p95_factor_gaussian(0.5) > c.p95_factor_gaussian(5.0) > 1.0


# ------------------------------------------------------------------------ bad input
def test_bad_inputs_raise_documented_errors():
    """Documented ValueErrors naming the parameter, its value and the valid range."""
    f = np.array([0.5, 1.0, 2.0])
    g = np.array([1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"name='Wx'.*Wb, Wc, Wd, Wk, Wp"):
        c.weighting("Wx", 1.0)
    with pytest.raises(ValueError, match=r"variant='bs6841'.*iso8041.*en12299"):
        c.weighting("Wb", 1.0, "bs6841")
    with pytest.raises(ValueError, match=r"strictly increasing; f_hz\[1\]=1\.0"):
        c.weighted_rms(np.array([0.5, 1.0, 1.0]), g)
    with pytest.raises(ValueError, match=r"psd must be >= 0.*psd\[1\]=-1\.0"):
        c.weighted_rms(f, np.array([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match=r"band=\(0\.1, 1\.5\) lies outside .*\[0\.5, 2\.0\]"):
        c.weighted_rms(f, g, band=(0.1, 1.5))
    with pytest.raises(ValueError, match=r"band=\(1\.5, 1\.0\) must satisfy f_lo < f_hi"):
        c.band_rms(f, g, 1.5, 1.0)
    with pytest.raises(ValueError, match=r"same shape"):
        c.weighted_rms(f, g[:2])
    with pytest.raises(ValueError, match=r"fs_hz=20\.0 too low for Wb"):
        c.weight_signal("Wb", np.zeros(100), 20.0)
    with pytest.raises(ValueError, match=r"fs_hz = -1: expected a finite number, 0 < fs_hz Hz"):
        c.weight_signal("Wd", np.zeros(100), -1)
    with pytest.raises(ValueError, match=r"axis='w' must be one of"):
        c.cc_time(np.zeros(1000), 100.0, "w")
    with pytest.raises(ValueError, match=r"fewer than one block"):
        c.n_mv_time(np.zeros(10), np.zeros(10), np.zeros(10), 100.0)
    with pytest.raises(ValueError, match=r"a_zp95=-0\.1 must be"):
        c.n_mv(0.1, 0.1, -0.1)
    with pytest.raises(ValueError, match=r"p95=0\.5 must be 'gaussian' or a number >= 1"):
        c.p95_from_psd(f, g, "Wb", p95=0.5)
    with pytest.raises(ValueError, match=r"direction='up'"):
        c.sperling_wz(f, g, direction="up")
    with pytest.raises(ValueError, match=r"values="):
        c.combine_wz([])


# ------------------------------------------------------------------------------------------
# gaps the comfort mutation run found (tests/README.md, "Mutation testing")
# ------------------------------------------------------------------------------------------
def test_effective_bandwidth_of_a_psd_flat_after_weighting():
    # Oracle: B_e = (int S_w df)^2 / int S_w^2 df (the module docstring) of a weighted PSD
    # S_w = |W|^2 G that is constant on [f_lo, f_hi] is f_hi - f_lo, exactly (the trapezoid
    # rule integrates a constant exactly; rel 1e-12 for round-off). G = 1/|Wb|^2 makes S_w = 1.
    # A mutant weighting by |W| instead of |W|^2 survived every test.
    f = np.linspace(1.0, 20.0, 401)
    assert c.effective_bandwidth(f, np.full(f.size, 3.0e-3)) == pytest.approx(19.0, rel=1e-12)
    for variant in c.WB_VARIANTS:
        g = 1.0 / np.abs(c.weighting("Wb", f, variant)) ** 2
        assert c.effective_bandwidth(f, g, "Wb", variant=variant) == pytest.approx(19.0, rel=1e-12)


def test_sperling_sinusoid_to_round_off():
    # Oracle: the hand check of test_sperling_sinusoid_by_hand without its 4-digit rounding:
    # B(4 Hz) from the fitted Sperling weighting written out here, a whole-cycle sine's
    # periodogram is exact (Parseval), so Wz = (A_cm B)^0.3 = (2e4 B^2 a_rms^2)^0.15 to
    # round-off (rel 1e-12). A mutant of the 2e4 (-> 20001, Wz +7.5e-6) passed the 1e-4 test.
    fs, f0 = 200.0, 4.0
    t = np.arange(0, 10, 1 / fs)
    a = 0.5 * np.sin(2 * np.pi * f0 * t)
    b4 = 0.588 * np.sqrt(
        (1.911 * f0**2 + (0.25 * f0**2) ** 2)
        / ((1 - 0.2777 * f0**2) ** 2 + (1.563 * f0 - 0.0368 * f0**3) ** 2)
    )
    assert c.sperling_wz_time(a, fs) == pytest.approx((50.0 * b4) ** 0.3, rel=1e-12)
    assert c.sperling_wz_time(a, fs, "lateral") == pytest.approx(
        (50.0 * 1.25 * b4) ** 0.3, rel=1e-12
    )


def test_comfort_refuses_what_the_mutants_let_through():
    # Check-only survivors: each input below was accepted by one surviving mutant.
    f = np.array([1.0, 2.0, 4.0])
    with pytest.raises(ValueError, match=r"name='Wa' is not a known weighting"):
        c.weighting("Wa", f)  # "wa" <= "wb": a name compared by <= was taken for Wb
    with pytest.raises(ValueError, match=r"f_hz must be finite and >= 0"):
        c.weighting("Wb", [-0.5, 1.0])  # a negative frequency above -1 Hz
    with pytest.raises(ValueError, match=r"f_hz must be finite and >= 0 Hz; got min -0\.5"):
        c.weighted_rms([-0.5, 1.0, 2.0], [1.0, 1.0, 1.0])  # only the first below 0
    with pytest.raises(ValueError, match=r"q=1\.5 must be in \(0, 1\)"):
        c.p95_factor_gaussian(10.0, q=1.5)
    with pytest.raises(ValueError, match=r"p95='rms' must be 'gaussian' or a number"):
        c.p95_from_psd(f, np.ones(3), "Wb", p95="rms")


def test_band_restriction_is_the_trapezoid_of_the_sub_grid():
    # Oracle: the trapezoid rule written out. With the band's ends on grid nodes, the band r.m.s.
    # is the trapezoid of exactly the nodes inside it (np.trapezoid of the slice); with ends
    # between nodes and a PSD linear in f, the linear interpolation at the ends and the trapezoid
    # rule are both exact, so the mean square is the integral in closed form. Round-off only.
    # (A full mutation run found every change of _restrict's inner mask surviving: no test
    # evaluated a band-limited r.m.s. against an independent value.)
    f = np.linspace(0.0, 50.0, 501)  # 0.1 Hz steps
    g = 1e-3 * (1.0 + np.sin(f)) ** 2 + 1e-4 * f
    i, j = 40, 123
    expected = np.sqrt(np.trapezoid(g[i : j + 1], f[i : j + 1]))
    assert c.weighted_rms(f, g, None, band=(f[i], f[j])) == pytest.approx(expected, rel=1e-13)
    lo, hi = 3.37, 17.81
    linear = 2.0 + 0.3 * f
    exact = 2.0 * (hi - lo) + 0.15 * (hi**2 - lo**2)
    assert c.weighted_rms(f, linear, None, band=(lo, hi)) ** 2 == pytest.approx(exact, rel=1e-13)
    assert c.band_rms(f, linear, lo, hi) ** 2 == pytest.approx(exact, rel=1e-13)

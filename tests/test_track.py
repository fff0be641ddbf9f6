"""Tests of railride.track. Every test names its oracle and the tolerance that follows from it."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import quad

from railride import track as tr

DATA = Path(__file__).resolve().parents[1] / "data" / "track"

# Shinkansen-like 4-wheelset test geometry: bogie centres +-8.75 m, wheelbase 2.5 m.
WHEEL_X = np.array([8.75 + 1.25, 8.75 - 1.25, -8.75 + 1.25, -8.75 - 1.25])
TABLE1 = {"av": 0.98e-8, "ac": 0.59e-8, "o1": 23.3e-3, "o2": 13.1e-2}  # Table 1 as printed


def table1_by_hand(n: float) -> tuple[float, float]:
    """Paper Eqs. 30-31 with Table 1, written out independently of the module."""
    av, ac, o1, o2 = TABLE1["av"], TABLE1["ac"], TABLE1["o1"], TABLE1["o2"]
    sv = av * o2**2 * (n**2 + o1**2) / (n**4 * (n**2 + o2**2))
    sc = ac * o2**2 / ((n**2 + o1**2) * (n**2 + o2**2))
    return sv, sc


def quad_log(fun, lo: float, hi: float) -> float:
    """integral_lo^hi fun(x) dx in log(x); quad relative tolerance 1e-12."""
    val, _ = quad(
        lambda u: float(fun(math.exp(u))) * math.exp(u),
        math.log(lo),
        math.log(hi),
        epsabs=0.0,
        epsrel=1e-12,
        limit=200,
    )
    return val


# ------------------------------------------------------------------------------------------
# spectra definitions
# ------------------------------------------------------------------------------------------
def test_paper_table1_is_eqs_30_31_as_printed():
    # Oracle: Eqs. 30-31 with the printed Table 1 values, coded by hand above; same arithmetic,
    # so agreement to round-off (rtol 1e-13).
    s = tr.paper_table1()
    for n in (0.005, 1 / 30, 0.1, 1 / 3, 2.0):
        sv, sc = table1_by_hand(n)
        assert s.vertical(n) == pytest.approx(sv, rel=1e-13)
        assert s.cross_level(n) == pytest.approx(sc, rel=1e-13)
    # and the data file transcribes the same numbers (exact decimal strings)
    t = pd.read_csv(DATA / "paper_table1.csv", comment="#").set_index("parameter")["value"]
    p = dict(s.params)
    assert (t["Av"], t["Ac"]) == (p["Av_m2_cyc_per_m"], p["Ac_m2_cyc_per_m"])
    assert (t["Omega1"], t["Omega2"]) == (p["phi1_v_cyc_per_m"], p["phi2_v_cyc_per_m"])
    assert (t["Omega1"], t["Omega2"]) == (p["phi1_c_cyc_per_m"], p["phi2_c_cyc_per_m"])


def test_fra_si_amplitudes_are_us_values_converted():
    # Oracle: exact unit conversion 1 in^2*cycle/ft = 0.0254^2/0.3048 m^2*cycle/m and the SI
    # table as published to 4 decimals of 1e-7: |published - converted| <= 0.5e-4 * 1e-7.
    assert tr.IN2_CYC_PER_FT_TO_M2_CYC_PER_M == pytest.approx(2.1166666666666667e-3, rel=1e-15)
    # class 6 profile: 4.5e-5 in^2*cycle/ft -> 9.525e-8 m^2*cycle/m exactly (rel 1e-12)
    assert tr.fra_amplitude_si(6, "profile") == pytest.approx(9.525e-8, rel=1e-12)
    table = pd.read_csv(DATA / "fra_classes.csv", comment="#")
    assert len(table) == 24
    for row in table.to_dict("records"):
        k, par = int(row["class"]), row["parameter"]
        published = float(row["A_m2_cyc_per_m_as_published"])
        assert abs(tr.fra_amplitude_si(k, par) - published) <= 0.5e-4 * 1e-7
        assert row["A_in2_cyc_per_ft"] == tr.FRA_US_AMPLITUDES_IN2_CYC_PER_FT[par][k - 1]
        assert (row["phi1_cyc_per_m"], row["phi2_cyc_per_m"]) == tr.FRA_BREAKS_CYC_PER_M[par]


@pytest.mark.parametrize("k", range(1, 7))
def test_fra_class_form_and_quarter_cross_level(k):
    # Oracle: Eqs. 30-31 with FRA profile / cross-level constants written out here; the PSD of
    # Zc=(Zr-Zl)/2 is 1/4 of the PSD of Zr-Zl (Var(X/2) = Var(X)/4). Same arithmetic: rtol 1e-13.
    s = tr.fra_class(k)
    half = tr.fra_class(k, crosslevel_definition="half_difference")
    a_v = tr.FRA_US_AMPLITUDES_IN2_CYC_PER_FT["profile"][k - 1] * 0.0254**2 / 0.3048
    a_c = tr.FRA_US_AMPLITUDES_IN2_CYC_PER_FT["crosslevel"][k - 1] * 0.0254**2 / 0.3048
    p1, p2 = 0.0233, 0.1312
    n = np.array([0.01, 0.05, 0.2, 1.0])
    fra_cross = a_c * p2**2 / ((n**2 + p1**2) * (n**2 + p2**2))
    np.testing.assert_allclose(
        s.vertical(n), a_v * p2**2 * (n**2 + p1**2) / (n**4 * (n**2 + p2**2)), rtol=1e-13
    )
    np.testing.assert_allclose(s.cross_level(n), fra_cross / 4.0, rtol=1e-13)
    np.testing.assert_allclose(half.cross_level(n), fra_cross, rtol=1e-13)
    np.testing.assert_array_equal(tr.by_name(f"fra{k}").vertical(n), s.vertical(n))
    np.testing.assert_array_equal(tr.by_name(f"fra{k}").cross_level(n), s.cross_level(n))


def test_table1_vs_fra_class6_ratios():
    # Records the numbers quoted in the errata (oracle: the two tables; the quoted values are
    # rounded to 3-4 digits, rel 1e-3).
    assert 0.98e-8 / tr.fra_amplitude_si(6, "profile") == pytest.approx(0.1029, rel=1e-3)
    assert 0.59e-8 / tr.fra_amplitude_si(6, "crosslevel") == pytest.approx(0.0820, rel=1e-3)
    assert 0.59e-8 / tr.fra_amplitude_si(6, "alignment") == pytest.approx(0.0996, rel=1e-3)
    assert 0.59e-8 / (tr.fra_amplitude_si(6, "crosslevel") / 4) == pytest.approx(0.328, rel=1e-3)


def test_german_conversion_from_rad_per_m():
    # Oracle 1: ORE B176 formulas in rad/m coded here, S_n(n) = 2 pi S_Omega(2 pi n) (rtol 1e-13).
    # Oracle 2: GENSYS TRC_IPSD manual tabulates ORE B176 high level vertical 1.0863e-5 and
    # lateral 6.1608e-6 m^2/(1/m) at 10 m wavelength (5 printed digits: rtol 5e-5).
    oc, orr, os_, b = 0.8246, 0.0206, 0.438, 0.75
    for level, av in (("low", 4.032e-7), ("high", 1.08e-6)):
        s = tr.german(level)
        for n in (0.01, 0.1, 0.5):
            om = 2 * math.pi * n
            sv_om = av * oc**2 / ((om**2 + orr**2) * (om**2 + oc**2))
            th_om = (
                (av / b**2)
                * oc**2
                * om**2
                / ((om**2 + orr**2) * (om**2 + oc**2) * (om**2 + os_**2))
            )
            assert s.vertical(n) == pytest.approx(2 * math.pi * sv_om, rel=1e-13)
            assert s.cross_level(n) == pytest.approx(2 * math.pi * b**2 * th_om, rel=1e-13)
        # variance over corresponding bands is the same in both variables (quad rtol 1e-12)
        var_om = quad_log(
            lambda om, av=av: av * oc**2 / ((om**2 + orr**2) * (om**2 + oc**2)),
            2 * math.pi / 30,
            2 * math.pi / 3,
        )
        assert tr.band_variance(s, 1 / 30, 1 / 3, "vertical") == pytest.approx(var_om, rel=1e-9)
    assert tr.german("high").vertical(0.1) == pytest.approx(1.0863e-5, rel=5e-5)
    aa = tr.ORE_B176["Aa_high"]
    om = 2 * math.pi * 0.1
    lateral = 2 * math.pi * aa * oc**2 / ((om**2 + orr**2) * (om**2 + oc**2))
    assert lateral == pytest.approx(6.1608e-6, rel=5e-5)
    t = pd.read_csv(DATA / "ore_b176.csv", comment="#").set_index("level")
    for level in ("low", "high"):
        assert t.loc[level, "Av_m_rad"] == tr.ORE_B176[f"Av_{level}"]
        assert (
            dict(tr.german(level).params)["omega_c_rad_per_m"] == t.loc[level, "omega_c_rad_per_m"]
        )


def test_ore_b176_constants_are_the_tabulated_ones():
    # Oracle: data/track/ore_b176.csv, the ORE B176 amplitudes and constants transcribed from
    # the public source named in its header (VTCM_simulation German.py) -- not written by the
    # library. Every entry, exactly: the alignment and gauge amplitudes are used by no spectrum
    # here, so a wrong one (mutant "Ag_high": 1.032e-7 -> 1.0000001032) changed no number a
    # test looked at.
    t = pd.read_csv(DATA / "ore_b176.csv", comment="#").set_index("level")
    for level in ("low", "high"):
        for amp in ("Av", "Aa", "Ag"):
            assert tr.ORE_B176[f"{amp}_{level}"] == t.loc[level, f"{amp}_m_rad"]
        for col in ("omega_c_rad_per_m", "omega_r_rad_per_m", "omega_s_rad_per_m", "b_m"):
            assert tr.ORE_B176[col] == t.loc[level, col]
    assert len(tr.ORE_B176) == 10  # nothing else in the table


def test_temporal_psd_below_one_metre_per_second():
    # Oracle: S_t = S / v (closed form) holds at any speed > 0, also below 1 m/s (a mutant of
    # the lower bound, 0 -> 1 m/s, survived: every test used road speeds); v = 0 is refused.
    assert tr.temporal_psd([2.0e-6, 4.0e-6], 0.5).tolist() == [4.0e-6, 8.0e-6]
    with pytest.raises(ValueError, match=r"v_m_s = 0\.0"):
        tr.temporal_psd([1.0], 0.0)


def test_from_csv_reproduces_power_law_exactly(tmp_path):
    # Oracle: a power law S = c n^-p is a straight line in log-log, so linear interpolation in
    # (log n, log S) reproduces it to round-off (rtol 1e-12) between any two rows.
    n = np.array([0.01, 0.03, 0.2, 1.5])
    path = tmp_path / "law.csv"
    pd.DataFrame(
        {
            "n_cyc_per_m": n,
            "vertical_m2_per_cyc_per_m": 2e-7 * n**-3.0,
            "cross_level_m2_per_cyc_per_m": 5e-8 * n**-2.5,
        }
    ).to_csv(path, index=False)
    s = tr.from_csv(path)
    q = np.geomspace(0.01, 1.5, 37)
    np.testing.assert_allclose(s.vertical(q), 2e-7 * q**-3.0, rtol=1e-12)
    np.testing.assert_allclose(s.cross_level(q), 5e-8 * q**-2.5, rtol=1e-12)
    assert tr.by_name(str(path)).name == "law"
    with pytest.raises(ValueError, match=r"outside the range.*0\.01 <= n_cyc_per_m <= 1\.5"):
        s.vertical(2.0)
    with pytest.raises(ValueError, match="outside the range"):
        s.cross_level([0.005, 0.1])


def test_example_csv_is_fra6_at_nodes():
    # Oracle: Eqs. 30-31 written out here with the class-6 rows of data/track/fra_classes.csv
    # (profile as Zv; cross-level quartered, Zc = (Zr - Zl)/2), not railride's fra_class: the
    # example file is FRA class 6 as its header says. The file holds n and S rounded to 10
    # significant digits: rel. error <= 5e-10 (S) + |dlnS/dlnn| * 5e-10 (n) <= 2.5e-9.
    table = pd.read_csv(DATA / "example_user_spectrum.csv", comment="#")
    fra = pd.read_csv(DATA / "fra_classes.csv", comment="#")
    six = fra[fra["class"] == 6].set_index("parameter")
    si = 0.0254**2 / 0.3048  # in^2 cycle/ft -> m^2 cycle/m
    n = table["n_cyc_per_m"].to_numpy()
    a, p1, p2 = (
        six.loc["profile", c] for c in ("A_in2_cyc_per_ft", "phi1_cyc_per_m", "phi2_cyc_per_m")
    )
    sv = a * si * p2**2 * (n**2 + p1**2) / (n**4 * (n**2 + p2**2))
    a, p1, p2 = (
        six.loc["crosslevel", c] for c in ("A_in2_cyc_per_ft", "phi1_cyc_per_m", "phi2_cyc_per_m")
    )
    sc = a * si * p2**2 / ((n**2 + p1**2) * (n**2 + p2**2)) / 4
    np.testing.assert_allclose(table["vertical_m2_per_cyc_per_m"], sv, rtol=2.5e-9)
    np.testing.assert_allclose(table["cross_level_m2_per_cyc_per_m"], sc, rtol=2.5e-9)
    s = tr.from_csv(DATA / "example_user_spectrum.csv")  # and read back unchanged at the nodes
    np.testing.assert_allclose(s.vertical(n), table["vertical_m2_per_cyc_per_m"], rtol=1e-12)
    np.testing.assert_allclose(s.cross_level(n), table["cross_level_m2_per_cyc_per_m"], rtol=1e-12)


@pytest.mark.parametrize(
    "frame, message",
    [
        (
            {
                "n_cyc_per_m": [0.1, 0.2],
                "vertical_m2_per_cyc_per_m": [1e-6, 0.0],
                "cross_level_m2_per_cyc_per_m": [1e-7, 1e-7],
            },
            "vertical_m2_per_cyc_per_m = 0.0",
        ),
        (
            {
                "n_cyc_per_m": [0.1, -0.2],
                "vertical_m2_per_cyc_per_m": [1e-6, 1e-7],
                "cross_level_m2_per_cyc_per_m": [1e-7, 1e-7],
            },
            "n_cyc_per_m = -0.2",
        ),
        (
            {
                "n_cyc_per_m": [0.2, 0.1],
                "vertical_m2_per_cyc_per_m": [1e-6, 1e-7],
                "cross_level_m2_per_cyc_per_m": [1e-7, 1e-7],
            },
            "strictly increasing",
        ),
        (
            {
                "n_cyc_per_m": [0.1, 0.2],
                "vertical": [1e-6, 1e-7],
                "cross_level_m2_per_cyc_per_m": [1e-7, 1e-7],
            },
            "lacks column",
        ),
    ],
)
def test_from_csv_rejects_bad_tables(tmp_path, frame, message):
    path = tmp_path / "bad.csv"
    pd.DataFrame(frame).to_csv(path, index=False)
    with pytest.raises(ValueError, match=message):
        tr.from_csv(path)


# ------------------------------------------------------------------------------------------
# coherence
# ------------------------------------------------------------------------------------------
def test_partial_coherence_table1_by_hand():
    # Oracle: gamma = (Sv - Sc)/(Sv + Sc) from Eqs. 30-31 coded by hand (rtol 1e-13), and the
    # rounded values 0.97, 0.57, 0.30, 0.25 at 100, 30, 10, 3 m (two decimals: abs 0.005).
    s = tr.paper_table1()
    for lam, rounded in ((100, 0.97), (30, 0.57), (10, 0.30), (3, 0.25)):
        sv, sc = table1_by_hand(1 / lam)
        gamma = tr.coherence(s, 1 / lam, "partial")
        assert gamma == pytest.approx((sv - sc) / (sv + sc), rel=1e-13)
        assert abs(gamma - rounded) <= 0.005
        assert tr.coherence_squared(s, 1 / lam, "partial") == pytest.approx(gamma**2, rel=1e-13)
    # high-frequency limit (Av - Ac)/(Av + Ac) = 0.2484 (n^-4 terms: Sv -> Av O2^2/n^4 etc.)
    assert tr.coherence(s, 100.0) == pytest.approx(0.39 / 1.57, rel=1e-6)


@pytest.mark.parametrize("spec", [tr.paper_table1(), tr.fra_class(6), tr.german("low")])
def test_coherence_models_and_rail_components(spec):
    # Oracle: definitions (Sections 3 and 4.2), identities exact to round-off (rtol 1e-13).
    n = np.geomspace(0.01, 2.0, 40)
    sv, sc = spec.vertical(n), spec.cross_level(n)
    np.testing.assert_allclose(tr.coherence(spec, n, "correlated"), 1.0, rtol=1e-15)
    np.testing.assert_array_equal(tr.coherence(spec, n, "uncorrelated"), 0.0)
    np.testing.assert_allclose(tr.coherence(spec, n, "partial"), (sv - sc) / (sv + sc), rtol=1e-13)
    c, d = tr.rail_components(spec, n, "correlated")
    np.testing.assert_allclose(c, sv + sc, rtol=1e-13)
    np.testing.assert_array_equal(d, 0.0)
    c, d = tr.rail_components(spec, n, "uncorrelated")
    np.testing.assert_allclose(c, (sv + sc) / 2, rtol=1e-13)
    np.testing.assert_allclose(d, (sv + sc) / 2, rtol=1e-13)
    c, d = tr.rail_components(spec, n, "partial")
    np.testing.assert_allclose(c, sv, rtol=1e-13)
    np.testing.assert_allclose(d, sc, rtol=1e-13)
    # |Gr|^2 Srr + |Gl|^2 Sll + 2 Re(Gr Srl conj(Gl)) == |Gr+Gl|^2 S_common + |Gr-Gl|^2 S_diff
    rng = np.random.default_rng(3)
    gr, gl = rng.normal(size=(2, n.size)) + 1j * rng.normal(size=(2, n.size))
    for model in tr.COHERENCE_MODELS:
        s_rr, s_rl = tr.rail_psds(spec, n, model)
        c, d = tr.rail_components(spec, n, model)
        lhs = (abs(gr) ** 2 + abs(gl) ** 2) * s_rr + 2 * np.real(gr * np.conj(gl)) * s_rl
        np.testing.assert_allclose(lhs, abs(gr + gl) ** 2 * c + abs(gr - gl) ** 2 * d, rtol=1e-12)
    # the linear map used by the speed sweeps, derived here from the rail PSDs of Sec. 4.2 as
    # coefficients of (Sv, Sc): S_rr = Sv + Sc; S_rl = Sv + Sc (correlated), 0 (uncorrelated),
    # Sv - Sc (partial, Eq. 27); S_common = (S_rr + S_rl)/2, S_diff = (S_rr - S_rl)/2 (exact)
    s_rr = np.array([1.0, 1.0])
    for model, s_rl in (
        ("correlated", [1.0, 1.0]),
        ("uncorrelated", [0.0, 0.0]),
        ("partial", [1.0, -1.0]),
    ):
        common, diff = (s_rr + np.array(s_rl)) / 2, (s_rr - np.array(s_rl)) / 2
        assert tr.COMPONENT_MIX[model] == (tuple(common), tuple(diff)), model
    assert set(tr.COMPONENT_MIX) == set(tr.COHERENCE_MODELS)


# ------------------------------------------------------------------------------------------
# spatial -> temporal
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("v", [30.0, 300 / 3.6])
def test_temporal_conversion_preserves_variance(v):
    # Oracle: change of variables f = v n, df = v dn: int_{f1}^{f2} S(f/v)/v df =
    # int_{f1/v}^{f2/v} S(n) dn. Both sides by quad (rtol 1e-12) -> test rtol 1e-9.
    s = tr.paper_table1()
    f1, f2 = 0.5, 30.0
    lhs = quad_log(lambda f: tr.to_temporal(s.vertical, f, v)[()], f1, f2)
    rhs = tr.band_variance(s, f1 / v, f2 / v, "vertical")
    assert lhs == pytest.approx(rhs, rel=1e-9)
    f = np.array([1.0, 5.0])
    np.testing.assert_allclose(tr.to_temporal(s.rail, f, v), s.rail(f / v) / v, rtol=1e-15)
    np.testing.assert_allclose(tr.temporal_psd(s.rail(f / v), v), s.rail(f / v) / v, rtol=1e-15)
    np.testing.assert_allclose(tr.spatial_frequency(f, v), f / v, rtol=1e-15)


def test_many_speed_conversions_equal_the_single_speed_ones():
    # Oracle: spatial_frequency / temporal_psd applied speed by speed (exact: same operations).
    f = np.array([0.5, 2.0, 30.0])
    speeds = np.array([25.0, 83.0, 110.0])
    n = tr.spatial_frequencies(f, speeds)
    s = tr.fra_class(6).vertical(n)
    st = tr.temporal_psds(s, speeds)
    for i, v in enumerate(speeds):
        np.testing.assert_array_equal(n[i], tr.spatial_frequency(f, v))
        np.testing.assert_array_equal(st[i], tr.temporal_psd(s[i], v))
    with pytest.raises(ValueError, match=r"speeds_m_s\[1\] = 0\.0"):
        tr.spatial_frequencies(f, [10.0, 0.0])
    with pytest.raises(ValueError, match="speeds_m_s has shape"):
        tr.spatial_frequencies(f, np.ones((2, 2)))
    with pytest.raises(ValueError, match="expected \\(2, ...\\)"):
        tr.temporal_psds(s, [10.0, 20.0])


# ------------------------------------------------------------------------------------------
# input cross-spectral matrix
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", tr.COHERENCE_MODELS)
@pytest.mark.parametrize("spec", [tr.paper_table1(), tr.fra_class(4), tr.german("high")])
def test_input_matrix_hermitian_psd(model, spec):
    # Oracle: S = E[Z Z^H] is Hermitian positive semi-definite; eigenvalues >= -1e-12*max
    # (double-precision eigen-solver round-off on a rank-2 matrix).
    f = np.geomspace(0.1, 40.0, 60)
    for v in (40.0, 300 / 3.6):
        m = tr.input_csd_matrix(spec, f, v, WHEEL_X, model)
        assert m.shape == (f.size, 8, 8)
        np.testing.assert_allclose(
            m, np.conj(np.swapaxes(m, 1, 2)), rtol=0, atol=1e-15 * abs(m).max()
        )
        eig = np.linalg.eigvalsh(m)
        assert np.all(eig >= -1e-12 * eig.max(axis=1, keepdims=True))


@pytest.mark.parametrize("v", [50.0, 300 / 3.6])
def test_input_matrix_diagonal_integrates_to_rail_variance(v):
    # Oracle: the diagonal is S_rail(f/v)/v; by the change of variables its integral over
    # [f1, f2] equals int_{f1/v}^{f2/v} (Sv + Sc) dn. quad on both sides (rtol 1e-12) -> 1e-9.
    s = tr.paper_table1()
    f1, f2 = 0.2, 25.0
    for i in (0, 5):
        lhs = quad_log(lambda f, i=i: tr.input_csd_matrix(s, [f], v, WHEEL_X)[0, i, i].real, f1, f2)
        assert lhs == pytest.approx(tr.band_variance(s, f1 / v, f2 / v, "rail"), rel=1e-9)
    m = tr.input_csd_matrix(s, np.geomspace(f1, f2, 30), v, WHEEL_X, "partial")
    diag = np.diagonal(m, axis1=1, axis2=2)
    np.testing.assert_allclose(diag, np.broadcast_to(diag[:, :1], diag.shape), rtol=1e-14)
    assert np.all(np.abs(diag.imag) == 0)


def test_input_matrix_delay_convention():
    # Oracle: y(t) = sum_i z_R,i(t + tau_i) over the right-rail inputs = N_w z_R(t), so with
    # H_i = exp(+j w tau_i) the output PSD sum_ij H_i S_ij conj(H_j) is N_w^2 S_rr/v; and the
    # same-wheelset right/left entry is S_rl/v (Eq. 27). Round-off only: rtol 1e-12.
    s, v = tr.fra_class(6), 70.0
    f = np.geomspace(0.3, 30.0, 25)
    m = tr.input_csd_matrix(s, f, v, WHEEL_X, "partial")
    tau = tr.delays(WHEEL_X, v)
    np.testing.assert_allclose(tau, (WHEEL_X.max() - WHEEL_X) / v, rtol=1e-15)
    assert tau[0] == 0.0 and np.all(np.diff(tau) > 0)
    h = np.zeros((f.size, 8), dtype=complex)
    h[:, 0::2] = np.exp(2j * np.pi * f[:, None] * tau[None, :])
    s_y = np.einsum("fi,fij,fj->f", h, m, np.conj(h)).real
    s_rr, s_rl = tr.rail_psds(s, f / v, "partial")
    np.testing.assert_allclose(s_y, 16 * s_rr / v, rtol=1e-12)
    np.testing.assert_allclose(m[:, 2, 3].real, s_rl / v, rtol=1e-12)
    # Eq. 28: S_ij = S_i exp(-j w (x_j - x_i)/v) for wheelsets 1 and 3 on the right rail
    expected = s_rr / v * np.exp(-2j * np.pi * f * (WHEEL_X[2] - WHEEL_X[0]) / v)
    np.testing.assert_allclose(m[:, 0, 4], expected, rtol=1e-12)


# ------------------------------------------------------------------------------------------
# synthesis
# ------------------------------------------------------------------------------------------
def _bins(length, dx, band):
    n_samples = round(length / dx)
    dn = 1 / (n_samples * dx)
    k = np.arange(1, (n_samples + 1) // 2)
    nk = k * dn
    return nk[(nk >= band[0]) & (nk <= band[1])], dn


def test_random_phase_profile_variance_equals_psd_integral():
    # Oracle: on the full-period grid the discrete cosines are orthogonal, so the random-phase
    # profile's sample variance is exactly M = sum S(n_k) dn for every seed (rtol 1e-10,
    # FFT round-off). M is the midpoint rule of I = int S dn over [n_1 - dn/2, n_K + dn/2]; for a
    # convex S (checked) M <= I <= T (trapezoid on the same panels), which bounds |I - M|.
    s, length, dx, band = tr.paper_table1(), 3000.0, 0.25, (1 / 30, 1 / 3)
    nk, dn = _bins(length, dx, band)
    midpoint = float(np.sum(s.vertical(nk)) * dn)
    edges = np.append(nk - dn / 2, nk[-1] + dn / 2)
    se = s.vertical(edges)
    assert np.all(np.diff(se, 2) > 0)  # convex on the band
    trapezoid = float(np.sum((se[1:] + se[:-1]) / 2) * dn)
    exact = tr.band_variance(s, edges[0], edges[-1], "vertical")
    assert midpoint <= exact <= trapezoid
    for seed in (0, 1, 2):
        x, z = tr.synthesise_profile(s, length, dx, seed, "vertical", n_band_cyc_per_m=band)
        assert x.shape == z.shape == (12000,) and x[1] - x[0] == dx
        assert abs(z.mean()) < 1e-12 * z.std()
        assert np.mean(z**2) == pytest.approx(midpoint, rel=1e-10)
    # cross-level: same exact identity; |I - M| <= |T - M| (Simpson: I - M ~ (T - M)/3)
    x, z = tr.synthesise_profile(s, length, dx, 5, "cross_level", n_band_cyc_per_m=band)
    mid_c = float(np.sum(s.cross_level(nk)) * dn)
    sce = s.cross_level(edges)
    trap_c = float(np.sum((sce[1:] + sce[:-1]) / 2) * dn)
    assert np.mean(z**2) == pytest.approx(mid_c, rel=1e-10)
    exact_c = tr.band_variance(s, edges[0], edges[-1], "cross_level")
    assert abs(exact_c - mid_c) <= abs(trap_c - mid_c)


def test_gaussian_profile_variance_within_chi_square_tolerance():
    # Oracle: with complex-Gaussian coefficients the sample variance of one realisation is
    # V = sum_k w_k E_k, w_k = S(n_k) dn, E_k ~ Exp(1) (chi-square with 2 dof / 2): E[V] = sum w_k,
    # Var[V] = sum w_k^2. The mean of R independent seeds is within 5 sigma = 5 sqrt(sum w_k^2 / R)
    # of sum w_k (seeds are fixed, so the test is deterministic). False failure for a random set
    # of seeds: P(|normal| > 5) = 5.7e-7 (a sum of 32 x hundreds of exponentials: normal).
    s, length, dx, band, reps = tr.fra_class(6), 2000.0, 0.25, (1 / 30, 1 / 3), 32
    nk, dn = _bins(length, dx, band)
    w = s.vertical(nk) * dn
    v = [
        np.mean(
            tr.synthesise_profile(
                s, length, dx, seed, "vertical", n_band_cyc_per_m=band, method="gaussian"
            )[1]
            ** 2
        )
        for seed in range(reps)
    ]
    sigma = math.sqrt(np.sum(w**2) / reps)
    assert abs(np.mean(v) - np.sum(w)) <= 5 * sigma
    assert sigma / np.sum(w) < 0.05  # the check is not vacuous


def test_rail_profiles_follow_the_coherence_model():
    # Oracle: Zr = Zv + Zc, Zl = Zv - Zc with the draw order documented (Zv first, then Zc), so
    # (Zr + Zl)/2 and (Zr - Zl)/2 equal the vertical and cross-level profiles of the same seed
    # to round-off (atol 1e-12 * rms);
    # correlated rails are identical; the same seed reproduces the profile.
    s, args = tr.paper_table1(), (500.0, 0.5, 11)
    _, zr = tr.synthesise_profile(s, *args, "right", "partial")
    _, zl = tr.synthesise_profile(s, *args, "left", "partial")
    _, zv = tr.synthesise_profile(s, *args, "vertical")
    _, zc = tr.synthesise_profile(s, *args, "cross_level")
    np.testing.assert_allclose((zr + zl) / 2, zv, rtol=0, atol=1e-12 * zv.std())
    # the documented Zr = Zv + Zc, Zl = Zv - Zc: the cross-level of the pair is the same seed's
    # cross-level profile, with its sign (rails swapped would give -Zc)
    np.testing.assert_allclose((zr - zl) / 2, zc, rtol=0, atol=1e-12 * zc.std())
    np.testing.assert_allclose(zr, zv + zc, rtol=0, atol=1e-12 * zv.std())
    nk, dn = _bins(500.0, 0.5, (0, np.inf))
    assert np.mean(((zr - zl) / 2) ** 2) == pytest.approx(np.sum(s.cross_level(nk)) * dn, rel=1e-10)
    _, cr = tr.synthesise_profile(s, *args, "right", "correlated")
    _, cl = tr.synthesise_profile(s, *args, "left", "correlated")
    np.testing.assert_array_equal(cr, cl)
    assert np.mean(cr**2) == pytest.approx(np.sum(s.rail(nk)) * dn, rel=1e-10)
    _, ur = tr.synthesise_profile(s, *args, "right", "uncorrelated")
    _, ul = tr.synthesise_profile(s, *args, "left", "uncorrelated")
    assert not np.allclose(ur, ul)
    # each uncorrelated rail has the rail PSD Sv + Sc: its mean square is the midpoint sum
    # exactly (random phases on the full-period grid, Parseval; rel 1e-10 for round-off).
    # A right rail drawn from Sv - Sc (a mutant that survived) has a smaller one.
    for z in (ur, ul):
        assert np.mean(z**2) == pytest.approx(np.sum(s.rail(nk)) * dn, rel=1e-10)
    np.testing.assert_array_equal(tr.synthesise_profile(s, *args, "right", "partial")[1], zr)


# ------------------------------------------------------------------------------------------
# bad input
# ------------------------------------------------------------------------------------------
def test_bad_inputs_raise_with_useful_messages():
    s = tr.paper_table1()
    with pytest.raises(ValueError, match=r"'nope'.*paper_table1, fra1.*german_high"):
        tr.by_name("nope")
    with pytest.raises(ValueError, match=r"v_m_s = -1\.0.*0 < v_m_s m/s"):
        tr.spatial_frequency(1.0, -1.0)
    with pytest.raises(ValueError, match=r"v_m_s = 0"):
        tr.input_csd_matrix(s, [1.0], 0.0, WHEEL_X)
    with pytest.raises(ValueError, match=r"n_cyc_per_m\[1\] = 0\.0.*0 < n_cyc_per_m"):
        s.vertical([0.1, 0.0])
    with pytest.raises(ValueError, match=r"n_cyc_per_m = -0\.1"):
        tr.coherence(s, -0.1)
    with pytest.raises(ValueError, match=r"n_cyc_per_m = nan"):
        s.cross_level(np.nan)
    with pytest.raises(ValueError, match=r"'perfect'.*correlated, uncorrelated, partial"):
        tr.rail_components(s, 0.1, "perfect")
    with pytest.raises(ValueError, match=r"model = 'x'"):
        tr.input_csd_matrix(s, [1.0], 10.0, WHEEL_X, "x")
    for k in (0, 7, 2.5, True):
        with pytest.raises(ValueError, match=r"1 <= k <= 6"):
            tr.fra_class(k)
    with pytest.raises(ValueError, match="level = 'medium'"):
        tr.german("medium")
    with pytest.raises(ValueError, match="crosslevel_definition"):
        tr.fra_class(6, crosslevel_definition="quarter")
    with pytest.raises(ValueError, match=r"f_hz\[0\] = -1\.0"):
        tr.to_temporal(s.vertical, [-1.0], 10.0)
    with pytest.raises(ValueError, match="component = 'up'"):
        tr.synthesise_profile(s, 100.0, 0.5, 0, "up")
    with pytest.raises(ValueError, match="length_m = -5"):
        tr.synthesise_profile(s, -5, 0.5, 0)
    with pytest.raises(ValueError, match="no frequency bin"):
        tr.synthesise_profile(s, 10.0, 0.5, 0, n_band_cyc_per_m=(0.01, 0.05))
    with pytest.raises(ValueError, match="path = "):
        tr.from_csv("/nonexistent/track.csv")


def test_coverage_refuses_a_spectrum_short_at_the_low_end_only(tmp_path):
    # Oracle: n = f/v. 0.2 Hz at 50 m/s needs n = 0.004 cycle/m, below the table's 0.01; 20 Hz
    # at 25 m/s needs 0.8 <= 2 (covered): only the low end misses (a mutant that dropped the
    # low-end test survived, every other test missed both ends). The speeds are named in km/h
    # too (90-180: a mutant printing v ** 3.6 survived).
    path, head = tmp_path / "band.csv", ",".join(tr.CSV_COLUMNS) + "\n"
    path.write_text(head + "0.01,1e-6,1e-7\n2.0,1e-9,1e-10\n")
    spec = tr.from_csv(path)
    tr.check_coverage(spec, (0.5, 20.0), [25.0, 50.0])  # n from 0.01 to 0.8: covered
    with pytest.raises(ValueError, match=r"25-50 m/s \(90-180 km/h\) needs n = f/v from 0\.004 "):
        tr.check_coverage(spec, (0.2, 20.0), [25.0, 50.0])
    # a decreasing row is named by its line (line 4: the third data row, after the header)
    path.write_text(head + "0.01,1e-6,1e-7\n0.1,1e-7,1e-8\n0.05,1e-8,1e-9\n")
    with pytest.raises(ValueError, match=r"strictly increasing: line 4 has 0\.05 after 0\.1"):
        tr.from_csv(path)


def test_profile_band_upper_end_zero_is_named():
    # Check-only survivor: n_band_cyc_per_m[1] = 0 must be refused by its own range check
    # (open at 0), not only later as an empty band.
    with pytest.raises(ValueError, match=r"n_band_cyc_per_m\[1\] = 0\.0"):
        tr.synthesise_profile(tr.paper_table1(), 100.0, 0.5, 1, n_band_cyc_per_m=(0.01, 0.0))

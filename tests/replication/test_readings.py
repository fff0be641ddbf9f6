"""The declared readings and their joint scan (railride.replication.readings).

Oracles: the library's direct path (railride.replication.context.Context: ride_sweep and output_psd per
request) for the bank's shared frequency responses; the engine's contraction
(railride.response.band_integrals_by_coherence) for the local component integrals; the
paper's Eq. 21 taken literally (H* S H^T with Eq. 28's phases, evaluated by the textbook
double sum on a direct solve) for the direction of travel; hand-made scan tables for the
choice rule; and the structural statements of docs/errata.md (D1-D5), each an identity or
inequality of the linear model checked on readings of a reduced scan.
"""

from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from railride import track
from railride.frf import omega, receptance
from railride.model import build_model
from railride.parameters import load_vehicle
from railride.replication import bank as B
from railride.replication import context as C
from railride.replication import readings as R
from railride.replication import scan as S
from railride.replication.claims import check_claim, load_claims
from railride.replication.context import V_WORST, Context
from railride.response import (
    averaging_frequencies,
    band_integrals_by_coherence,
    output_psd,
    output_psd_double_sum,
    wheel_transfer,
)
from railride.ride import ride_grid, ride_index_weight

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

CLAIMS = load_claims()

#: A reduced scan: the factors that shape the structure, at two levels each (the index: the
#: default's EN Wb and the 4-20 Hz mean square); the others at the default reading's level
#: (16 readings, 8 distinct sweep models).
REDUCED = [
    R.DEFAULT_READING.replace(direction=d, y_side_m=y, bending_mass_ratio=m, ride_index=i)
    for d in R.FACTORS["direction"]
    for y in R.FACTORS["y_side_m"]
    for m in R.FACTORS["bending_mass_ratio"]
    for i in ("wb_en", "ms_4_20")
]


@pytest.fixture(scope="module")
def bank():
    return B.Bank.from_files(readings=REDUCED + [R.PIPELINE_READING])


@pytest.fixture(scope="module")
def reduced_scan(bank):
    return S.scan(bank, CLAIMS, REDUCED)


# ---------------------------------------------------------------------------- the levels table
def test_factors_and_readings_come_from_the_levels_table():
    # Oracle: the table itself; the factorial's size is the product of the level counts.
    assert list(R.FACTORS) == list(dict.fromkeys(lv.factor for lv in R.LEVELS))
    for f, names in R.FACTORS.items():
        assert names == tuple(lv.name for lv in R.LEVELS if lv.factor == f)
    readings = R.all_readings()
    assert len(readings) == int(np.prod([len(v) for v in R.FACTORS.values()])) == 960
    assert len(set(readings)) == len(readings) and readings[0] == R.Reading()
    assert R.Reading().departures() == 0 and R.DEFAULT_READING.departures() == 0
    assert R.Reading(direction="trailing", ride_index="rms_4_20").departures() == 2
    with pytest.raises(ValueError, match="y_side_m"):
        R.Reading(y_side_m="2.0")
    with pytest.raises(ValueError, match="unknown factor"):
        R.Reading(colour="red")


def test_reading_spectra_are_the_library_spectra():
    # Oracle: railride.track's own constructors of the same spectra.
    n = np.geomspace(1e-3, 1.0, 50)
    pairs = [
        (R.Reading(amplitude="fra6", cross_level="quartered"), track.fra_class(6)),
        (
            R.Reading(amplitude="fra6", cross_level="as_printed"),
            track.fra_class(6, crosslevel_definition="half_difference"),
        ),
        (R.Reading(amplitude="table1", cross_level="as_printed"), track.paper_table1()),
    ]
    for reading, ref in pairs:
        spec = R.reading_spectrum(reading)
        np.testing.assert_allclose(spec.vertical(n), ref.vertical(n), rtol=1e-14)
        np.testing.assert_allclose(spec.cross_level(n), ref.cross_level(n), rtol=1e-14)
    x10 = R.reading_spectrum(R.Reading(amplitude="table1_x10", cross_level="as_printed"))
    np.testing.assert_allclose(x10.vertical(n), 10 * track.paper_table1().vertical(n), rtol=1e-14)


# ---------------------------------------------------------------------------- the shared responses
def test_component_integrals_are_the_engines_band_integrals():
    # Oracle: band_integrals_by_coherence (grouped wheelset distances, one spectrum and weight
    # per call); here every coherence model is rebuilt from the four component integrals.
    v = load_vehicle(C.VEHICLE_CSV)
    m = build_model(v)
    g = ride_grid(m, 0.1, 100.0, v_min_m_s=40.0)
    rows = {"C0": m.body_vector(21.0, 0.0), "C1": m.body_vector(21.0, 1.0)}
    wt = wheel_transfer(m, g.f_hz, rows)
    speeds = np.array([40.0, 61.5, 83.0])
    spectra = [track.fra_class(6), track.paper_table1()]
    weights = np.stack([ride_index_weight(d, g.f_hz) for d in ("wb_rms", "band_rms_4_20")], 1)
    comps = B.component_integrals([wt], g, spectra, speeds, weights, [(0, 0), (1, 1)])[0]
    for s, spec in enumerate(spectra):
        for k, d in enumerate(("wb_rms", "band_rms_4_20")):
            ref = band_integrals_by_coherence(
                wt, g, spec, speeds, weight=ride_index_weight(d, g.f_hz)
            )
            for coh, ((a, b), (c, dd)) in track.COMPONENT_MIX.items():
                ours = (
                    a * comps[:, 0, :, 2 * s, k]
                    + b * comps[:, 0, :, 2 * s + 1, k]
                    + c * comps[:, 1, :, 2 * s, k]
                    + dd * comps[:, 1, :, 2 * s + 1, k]
                )
                np.testing.assert_allclose(ours, ref[coh], rtol=1e-11)


def test_a_reading_equals_the_direct_evaluation_of_its_inputs(bank):
    # Oracle: validation.Context on the same vehicle, points, spectrum and index, every claim
    # computed directly (ride_sweep per body, output_psd per request, each body on its own
    # grid); the bank integrates every sweep body on one grid refined at all their poles.
    reading = R.PIPELINE_READING.replace(speed_step_m_s="1")
    view = S.ReadingContext(bank, reading)
    ctx = Context(speeds_m_s=view.speeds_m_s)
    for _, row in CLAIMS.iterrows():
        ours, ok_ours = check_claim(row, view)
        ref, ok_ref = check_claim(row, ctx)
        ours, ref = np.atleast_1d(np.asarray(ours, float)), np.atleast_1d(np.asarray(ref, float))
        scale = np.maximum(np.abs(ref), 1e-6 if row["op"] == "le" else 1e-300)
        assert np.all(np.abs(ours - ref) <= 1e-7 * scale + 1e-12), row["id"]
        assert ok_ours == ok_ref, row["id"]


def test_side_wall_y_is_a_quadratic_of_one_contraction(bank):
    # Oracle: the direct path with the side-wall points moved to y = 1.3 m (not a level).
    reading = R.PIPELINE_READING.replace(speed_step_m_s="1")
    view = S.ReadingContext(bank, reading)
    view.set_side_wall_y(1.3)
    ctx = Context(
        speeds_m_s=view.speeds_m_s,
        point_overrides={"B.y_m": 1.3, "D.y_m": 1.3, "F.y_m": 1.3},
    )
    for body in ("flexible", "rigid"):
        for p in "BDF":
            np.testing.assert_allclose(view.sweep(body)[p], ctx.sweep(body)[p], rtol=1e-8)
    _, a = view.psd("flexible", "partial")
    _, b = ctx.psd("flexible", "partial")
    np.testing.assert_allclose(a["F"], b["F"], rtol=1e-9)


# ---------------------------------------------------------------------------- direction of travel
def _asymmetric_vehicle():
    v = load_vehicle(C.VEHICLE_CSV)
    return replace(v, Lc=11.6, Lf=20.4, Lr=3.1)  # not fore-aft symmetric


def test_travel_towards_minus_x_is_the_mirrored_car_and_the_literal_eq21():
    # Oracle: Eq. 21 as printed, S_O = sum_rs H*_r S_rs H_s with Eq. 28's phases, evaluated by
    # the textbook double sum on a direct solve of (K - w^2 M + j w C) for the *unmirrored*
    # car; railride travels towards +x, so travelling the other way must equal the mirrored
    # car (Lf, Lr, Lc and the point mirrored, x -> L - x) in railride's form.
    v = _asymmetric_vehicle()
    m = build_model(v)
    mm = build_model(R.mirrored_vehicle(v))
    f = np.linspace(0.5, 25.0, 700)
    spec, speed = track.fra_class(6), 61.0
    for x, y in ((v.Lf, 0.0), (v.L, 1.3), (2.0, -0.9)):
        h = receptance(m, f, m.body_vector(x, y)[None, :]) * (-(omega(f) ** 2))[:, None, None]
        s_in = track.input_csd_matrix(spec, f, speed, v.wheelset_x, "partial")
        literal = np.einsum("for,frs,fos->fo", np.conj(h), s_in, h).real[:, 0]
        ours_fwd = output_psd_double_sum(h, s_in)[:, 0]
        wt = wheel_transfer(mm, f, {"p": mm.body_vector(v.L - x, y)})
        mirrored = output_psd(wt, spec, speed, "partial")[:, 0]
        np.testing.assert_allclose(
            literal, output_psd_double_sum(h, np.conj(s_in))[:, 0], rtol=1e-12
        )
        np.testing.assert_allclose(mirrored, literal, rtol=1e-8, atol=1e-12 * literal.max())
        assert np.max(np.abs(ours_fwd / literal - 1)) > 1e-2  # the direction matters


def test_a_trailing_reading_is_the_leading_one_with_mirrored_points(bank):
    # Oracle: the direct path (Context) with every point moved to L - x: for the paper's
    # fore-aft symmetric car the mirrored vehicle is the vehicle itself.
    reading = R.PIPELINE_READING.replace(speed_step_m_s="1", direction="trailing")
    view = S.ReadingContext(bank, reading)
    base = bank.points
    L = bank.vehicle.L
    moved = {f"{k}.x_m": L - p.x_m for k, p in base.items()}
    ctx = Context(speeds_m_s=view.speeds_m_s, point_overrides=moved)
    assert R.mirrored_vehicle(bank.vehicle) == replace(bank.vehicle, source=bank.vehicle.source)
    for p in "CDEF":
        np.testing.assert_allclose(view.sweep("flexible")[p], ctx.sweep("flexible")[p], rtol=1e-8)
    _, a = view.psd("flexible")
    _, b = ctx.psd("flexible")
    np.testing.assert_allclose(a["C"], b["C"], rtol=1e-9)
    lead = S.ReadingContext(bank, R.PIPELINE_READING.replace(speed_step_m_s="1"))
    r = view.sweep("flexible")["E"] / lead.sweep("flexible")["E"]
    assert r[np.argmin(np.abs(view.speeds_m_s - V_WORST))] < 0.95  # errata E5: not symmetric


# ---------------------------------------------------------------------------- the choice
def _synthetic(levels_and_counts, ident_errors):
    """A scan table with given independent passes per reading and identification errors
    (an identification claim passes below 5 %)."""
    rows = []
    for k, (reading, n_pass) in enumerate(levels_and_counts):
        for j in range(3):
            rows.append(
                {
                    **reading.as_dict(),
                    "reading": k,
                    "id": f"c{j}",
                    "role": "check",
                    "value": "",
                    "pass": j < n_pass,
                    "error": 0.0,
                }
            )
        rows.append(
            {
                **reading.as_dict(),
                "reading": k,
                "id": "ident",
                "role": "identification",
                "value": "",
                "pass": ident_errors[k] < 0.05,
                "error": ident_errors[k],
            }
        )
    return pd.DataFrame(rows)


def test_choice_rule_identified_set_then_fewest_departures_then_error_then_table_order():
    # Oracle: the rule of docs/errata.md R applied by hand to five readings.
    a = R.Reading(y_side_m="1.1", direction="trailing")  # 2 departures
    b = R.Reading(y_side_m="1.1")  # 1 departure
    c = R.Reading(direction="trailing")  # 1 departure, later in the table than b
    d = R.Reading()  # 0 departures
    e = R.Reading(ride_index="wb_iso")  # 1 departure
    # d is outside the identified set (error 9 %): among b, c, e (one departure each) the
    # smallest identification error wins, whatever the independent scores
    frame = _synthetic([(a, 3), (b, 0), (c, 1), (d, 3), (e, 0)], [0.0, 0.04, 0.01, 0.09, 0.02])
    chosen, info = S.choose_default(frame)
    assert chosen == c and info["identified"] == 4 and info["tied_after_departures"] == 3
    assert info["independent"] == 1
    # equal errors: the table's order (b before c)
    frame = _synthetic([(a, 3), (b, 0), (c, 1), (d, 3)], [0.0, 0.01, 0.01, 0.09])
    assert S.choose_default(frame)[0] == b
    # inside the set, fewer departures beat a smaller error
    frame = _synthetic([(a, 3), (b, 0), (d, 3)], [0.0, 0.01, 0.04])
    assert S.choose_default(frame)[0] == d
    # the independent scores never enter: any pass counts give the same choice
    for counts in ((3, 0, 0, 0, 0), (0, 3, 3, 3, 3), (1, 2, 0, 3, 1)):
        rows = list(zip((a, b, c, d, e), counts))
        assert S.choose_default(_synthetic(rows, [0.0, 0.04, 0.01, 0.09, 0.02]))[0] == c


def test_an_empty_identified_set_gives_no_default_and_says_so():
    # Oracle: the rule: no reading reproduces the identification claims -> no default (not a
    # silent fall-back to the best independent score), and the check names the empty set.
    a, b = R.Reading(), R.Reading(y_side_m="1.1")
    frame = _synthetic([(a, 3), (b, 2)], [0.2, 0.3])
    chosen, info = S.choose_default(frame)
    assert chosen is None and info["identified"] == 0 and info["independent"] is None
    claims = pd.DataFrame(
        {"id": ["c0", "c1", "c2", "ident"], "verdict": ["robust"] * 3 + ["irreconcilable"]}
    )
    claims["expected"] = "reproduced"
    problems = S.check_against_table(frame, claims)
    assert any("identified set is empty" in p for p in problems)


def test_independent_claims_do_not_move_the_default(bank, reduced_scan):
    # Oracle: the same reduced scan with the independent claims' paper values halved and
    # doubled: their pass/fail changes, the default does not; the identification values do move
    # the identified set.
    chosen, info = S.choose_default(reduced_scan)
    assert chosen == R.DEFAULT_READING and info["identified"] >= 1
    chk = (CLAIMS["role"] == "check") & CLAIMS["op"].isin(("rel", "abs"))
    for factor in (0.5, 2.0):
        changed = CLAIMS.copy()
        changed.loc[chk, "paper_value"] = [
            ";".join(str(float(x) * factor) for x in str(v).split(";"))
            for v in changed.loc[chk, "paper_value"]
        ]
        scan2 = S.scan(bank, changed, REDUCED)
        rows = scan2["role"] == "check"
        assert not scan2.loc[rows, "pass"].equals(reduced_scan.loc[rows, "pass"])
        assert S.choose_default(scan2)[0] == chosen
    without = S.scan(bank, CLAIMS[CLAIMS["role"] != "check"], REDUCED)
    assert S.choose_default(without)[0] == chosen
    ident = CLAIMS["role"] == "identification"
    doubled = CLAIMS.copy()
    doubled.loc[ident, "paper_value"] = [
        ";".join(str(2 * float(x)) for x in str(v).split(";"))
        for v in doubled.loc[ident, "paper_value"]
    ]
    assert S.choose_default(S.scan(bank, doubled, REDUCED))[1]["identified"] != info["identified"]


def test_verdict_classes_of_a_reduced_scan_agree_with_the_table(reduced_scan):
    # Oracle: the table's classes from the full scan. A robust claim passes in every reading of
    # any sub-scan, an irreconcilable one in none; a reading-dependent one may do either here.
    vc = S.verdict_classes(reduced_scan).set_index("id")
    table = CLAIMS.set_index("id")["verdict"]
    for cid, cls in table.items():
        if cls == "robust":
            assert vc.at[cid, "verdict"] == "robust", cid
        elif cls == "irreconcilable":
            assert vc.at[cid, "verdict"] == "irreconcilable", cid
    k = REDUCED.index(R.DEFAULT_READING)
    at = reduced_scan[reduced_scan["reading"] == k].set_index("id")["pass"]
    expected = CLAIMS.set_index("id")["expected"] == "reproduced"
    assert (at.reindex(expected.index) == expected).all()


def test_verdict_classes_describe_the_passing_readings():
    a, b = R.Reading(), R.Reading(y_side_m="1.1")
    rows = []
    for k, r in enumerate((a, b)):
        for cid, ok in (("always", True), ("never", False), ("only_b", k == 1)):
            rows.append(
                {
                    **r.as_dict(),
                    "reading": k,
                    "id": cid,
                    "role": "check",
                    "value": "",
                    "pass": ok,
                    "error": 0.0,
                }
            )
    vc = S.verdict_classes(pd.DataFrame(rows)).set_index("id")
    assert vc.at["always", "verdict"] == "robust" and vc.at["never", "verdict"] == "irreconcilable"
    assert vc.at["only_b", "verdict"] == "reading-dependent"
    assert (
        vc.at["only_b", "necessary"] == "y_side_m in {1.1}" and vc.at["only_b", "exactly"] == "yes"
    )


# ---------------------------------------------------------------------------- derivations (errata D)
def test_D1_common_and_difference_channels_decouple(bank):
    # Oracle: the left-right symmetry of the model: the centre-line rows see no difference
    # input, the roll/torsion rows no common input; so ms(y) = ms(0) + y^2 ms_roll, which makes
    # the side wall >= centre line and the torsion's effect on the centre line nil, exactly.
    v = bank.vehicle
    m = bank.model(v, "flexible")
    f = bank.psd_grid(v).f_hz
    wt = wheel_transfer(
        m,
        f,
        {"r0": m.body_vector(21.0, 0.0), "r1": m.body_vector(21.0, 1.0) - m.body_vector(21.0, 0.0)},
    )
    scale = np.abs(wt.common).max()
    assert np.abs(wt.diff[:, 0]).max() < 1e-10 * scale
    assert np.abs(wt.common[:, 1]).max() < 1e-10 * scale
    comps = bank.sweeps(v, "flexible")
    assert np.abs(comps[:, :, :, 1]).max() < 1e-12 * np.abs(comps).max()  # no cross term


def test_D2_a_common_channel_mode_is_most_visible_with_correlated_rails(bank):
    # Oracle: PSD = A s_common + B s_diff with B the same with and without a bending mode, so
    # the with/without ratio under any coherence model lies between 1 and its correlated value
    # (a mediant): 'not relevant with correlated rails' and 'significant with the others'
    # (fig11_b2_*) exclude each other.
    for reading in (R.DEFAULT_READING, R.PIPELINE_READING):
        ctx = S.ReadingContext(bank, reading)
        _, corr = ctx.psd("flexible", "correlated")
        corr0 = ctx.psd("without_second_bending", "correlated")[1]
        rc = {p: corr[p] / corr0[p] for p in "DF"}
        for coh in ("partial", "uncorrelated"):
            a = ctx.psd("flexible", coh)[1]
            b = ctx.psd("without_second_bending", coh)[1]
            for p in "DF":
                r = a[p] / b[p]
                lo, hi = np.minimum(1.0, rc[p]), np.maximum(1.0, rc[p])
                assert np.all(r >= lo * (1 - 1e-9)) and np.all(r <= hi * (1 + 1e-9)), (coh, p)


def test_D3_E_ratio_is_bounded_by_F_ratio_times_the_roll_at_F(bank):
    # Oracle: the side-wall inequality I(F, flexible) >= I(E, flexible) (D1) and rigid F
    # without roll = rigid E (the same output row): E ratio = I_Ef/I_Er <= (I_Ff/I_Fr)(I_Fr/I_Er).
    for reading in REDUCED:
        ctx = S.ReadingContext(bank, reading)
        i = np.argmin(np.abs(ctx.speeds_m_s - V_WORST))
        ef, er = ctx.sweep("flexible")["E"][i], ctx.sweep("rigid")["E"][i]
        ff, fr = ctx.sweep("flexible")["F"][i], ctx.sweep("rigid")["F"][i]
        np.testing.assert_allclose(ctx.sweep("rigid_no_roll")["F"], ctx.sweep("rigid")["E"])
        assert ef / er <= (ff / fr) * (fr / er) * (1 + 1e-12)
    # the paper's three quoted values violate it (2.2 > 1.706 x 1.10 = 1.88)
    paper = CLAIMS.set_index("id")["paper_value"].astype(str)
    e, f, roll = (
        float(paper[k].split(";")[0]) for k in ("E_ratio_298", "F_ratio_298", "fig14_roll_10pct")
    )
    assert e > f * roll


def test_D4_averaging_frequencies_cancel_the_input_exactly(bank):
    # Oracle: at x = Lc only motions symmetric about the centre act, and at Eq. 32's and
    # Eq. 33's frequencies the symmetric input of the two bogies vanishes; Eq. 33's cancel the
    # input of each bogie, hence at every point.
    v = bank.vehicle
    m = bank.model(v, "flexible")
    for speed in (37.0, 69.5):
        fb = averaging_frequencies(v.bogie_spacing, speed, 30.0)
        fw = averaging_frequencies(v.wheelbase, speed, 30.0)
        rows = {"A": m.body_vector(v.Lc, 0.0), "F": m.body_vector(v.L, 1.2)}
        wt = wheel_transfer(m, np.concatenate([fb, fw, [3.3, 9.0]]), rows)
        p = output_psd(wt, track.fra_class(6), speed, "partial")
        ref = p[-2:].max(axis=0)
        assert np.all(p[: fb.size + fw.size, 0] < 1e-20 * ref[0])
        assert np.all(p[fb.size : fb.size + fw.size, 1] < 1e-20 * ref[1])
        assert np.any(p[: fb.size, 1] > 1e-6 * ref[1])  # Eq. 32 does not cancel at F


def test_D5_fig15_orderings_are_signs_of_component_integrals(bank):
    # Oracle: ms(coherence) = a Cv + b Cc + c Dv + d Dc (track.COMPONENT_MIX) with the common
    # (C) and difference (D) channel integrals of the vertical (v) and cross-level (c) spectra:
    # correlated - partial = Cc - Dc, uncorrelated - partial = (Cc + Dv - Cv - Dc)/2.
    reading = R.DEFAULT_READING.replace(ride_index="ms_4_20")  # the index is the mean square
    ctx = S.ReadingContext(bank, reading)
    comps = bank.sweeps(ctx.vehicle, "flexible")[ctx._iv][..., ctx._weight]
    for p in "DF":
        pt = ctx.points[p]
        q = comps[:, :, bank.x_index(pt.x_m)]
        quad = q[:, :, 0] + pt.y_m**2 * q[:, :, 2]  # (nv, channel, component)
        s = 2 * ctx._shape
        cv, cc = ctx._av * quad[:, 0, s], ctx._ac * quad[:, 0, s + 1]
        dv, dc = ctx._av * quad[:, 1, s], ctx._ac * quad[:, 1, s + 1]
        corr, unc, part = (
            ctx.sweep("flexible", c)[p] for c in ("correlated", "uncorrelated", "partial")
        )
        np.testing.assert_allclose(corr - part, cc - dc, rtol=1e-9, atol=1e-12 * part.max())
        np.testing.assert_allclose(
            unc - part, (cc + dv - cv - dc) / 2, rtol=1e-9, atol=1e-12 * part.max()
        )
        worst = (corr >= part) & (corr >= unc)
        assert np.array_equal(worst, (cc >= dc) & (cv + cc >= dv + dc))


def test_scan_memo_reuses_only_what_a_claim_depends_on(bank):
    # Oracle: the scan without memo (every claim recomputed in every reading).
    readings = REDUCED[:4]
    memo = S._Memo()
    with_memo = S.scan(bank, CLAIMS, readings, memo=memo)
    plain = pd.DataFrame([row for r in readings for row in S.evaluate_reading(bank, r, CLAIMS)])
    assert memo.hits > 0
    assert list(with_memo["value"]) == list(plain["value"])
    assert list(with_memo["pass"]) == list(plain["pass"])


def test_errata_documents_every_declared_level():
    # Oracle: docs/errata.md's table of readings, one row per level of LEVELS.
    text = (Path(__file__).resolve().parents[2] / "docs/errata.md").read_text(encoding="utf-8")
    for lv in R.LEVELS:
        assert f"| `{lv.factor}` | `{lv.name}` |" in text, (lv.factor, lv.name)


# ---------------------------------------------------------------------------- the figures at a reading
def test_each_index_level_has_the_ride_definition_of_the_same_meaning(bank):
    # Oracle: the levels table (LEVELS' ride_index values: weighting, Wb constants, band, transform)
    # against railride.ride.DEFINITIONS; a band of None is the bank's whole computed band.
    from railride.ride import DEFINITIONS

    assert set(R.RIDE_DEFINITION_OF) == set(R.FACTORS["ride_index"])
    for level, key in R.RIDE_DEFINITION_OF.items():
        name, variant, band, transform = R._BY_KEY["ride_index", level].value
        d = DEFINITIONS[key]
        assert (d.weighting, d.variant, d.transform) == (name, variant, transform), level
        assert d.band_hz == (band if band is not None else bank.f_range_hz), level


def test_the_pipeline_reading_is_the_shipped_files_exactly():
    # Oracle: the files themselves. PIPELINE_READING is documented as "the pipeline's inputs";
    # applied to the shipped files it must change nothing: the same vehicle parameters and modes,
    # points, spectrum values (FRA 6, quartered cross-level), ride index and speed step as
    # config/config.yaml. Exact: the levels restate the files' own values.
    import yaml

    from railride.parameters import load_points

    config = yaml.safe_load(
        (Path(__file__).resolve().parents[2] / "config/config.yaml").read_text()
    )
    v = load_vehicle(C.VEHICLE_CSV)
    pts = load_points(C.POINTS_CSV, v)
    at = R.reading_inputs(R.PIPELINE_READING, v, pts)
    for f in fields(v):
        if f.name != "source":  # the text saying where the values came from
            assert getattr(at.vehicle, f.name) == getattr(v, f.name), f.name
    assert at.points == pts
    n = np.geomspace(1e-3, 5.0, 50)
    fra = track.by_name(config["spectrum"])
    assert np.array_equal(at.spectrum.vertical(n), fra.vertical(n))
    assert np.array_equal(at.spectrum.cross_level(n), fra.cross_level(n))
    assert at.ride_index == config["ride_index"]
    assert at.speed_step_m_s == config["ride"]["speeds"]["step_m_s"]


def test_parse_reading_levels_names_and_defaults():
    # Oracle: the documented contract of parse_reading.
    assert R.parse_reading(None) is None
    assert R.parse_reading("default") == R.DEFAULT_READING
    assert R.parse_reading("pipeline") == R.PIPELINE_READING
    r = R.parse_reading({"y_side_m": 1.1, "direction": "trailing"})
    assert r == R.PIPELINE_READING.replace(y_side_m="1.1", direction="trailing")
    assert R.parse_reading({"speed_step_m_s": 1}).speed_step_m_s == "1"


def test_the_workflow_at_the_default_reading_reproduces_the_scan(bank, tmp_path):
    # Oracle: an independent path. With readings.figures_at = default the workflow's ride sweeps
    # (railride.ride.ride_sweep on the pipeline's ride grid, inputs from reading_inputs) must equal
    # the scan's own values at that reading (the bank's component integrals on its own grid,
    # quadratic in y, spectra and coherence mixed afterwards) for every body, coherence, point
    # and speed. Tolerance 1e-8: the CSV's 10 significant digits (5e-10) and the two grids'
    # quadrature errors (each ~1e-12 against adaptive quadrature, benchmarks/README.md).
    import shutil
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[2]
    tree = tmp_path / "wf"
    tree.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake", "results")
    shutil.copy2(root / "Snakefile", tree / "Snakefile")
    for sub in ("config", "workflow", "data", "src"):
        shutil.copytree(root / sub, tree / sub, ignore=ignore)
    (tree / "at.yaml").write_text("readings:\n  figures_at: default\n")
    out = "results/intermediate/ride_sweeps.csv"
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "-q"]
    cmd += ["--configfile", "config/config.yaml", "at.yaml", "--", out]
    proc = subprocess.run(
        cmd, cwd=tree, capture_output=True, text=True, timeout=HANG_GUARD_S, check=False
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = pd.read_csv(tree / out)
    assert set(got["definition"]) == {R.RIDE_DEFINITION_OF[R.DEFAULT_READING.ride_index]}
    ctx = S.ReadingContext(bank, R.DEFAULT_READING)
    assert sorted(set(got["v_m_s"])) == list(ctx.speeds_m_s)  # the reading's 1 m/s grid
    compared = 0
    for body in ("flexible", "rigid", "bending_only", "rigid_no_roll"):
        for coh in track.COHERENCE_MODELS:
            for p, expected in ctx.sweep(body, coh).items():
                g = got[(got["body"] == body) & (got["coherence"] == coh) & (got["point"] == p)]
                values = g.set_index("v_m_s")["index"].reindex(ctx.speeds_m_s).to_numpy()
                np.testing.assert_allclose(values, expected, rtol=1e-8, err_msg=(body, coh, p))
                compared += values.size
    assert compared == 4 * 3 * 6 * ctx.speeds_m_s.size


def test_scan_reports_progress_per_reading(bank):
    # the one progress library (railride.progress) takes this callback; the rows are the same
    seen = []
    part = S.scan(
        bank, CLAIMS, REDUCED[:2], progress=lambda done, total: seen.append((done, total))
    )
    assert seen == [(1, 2), (2, 2)]
    assert set(part["reading"]) == {0, 1}

"""The claims evaluated for many readings at once (railride.replication.lanes).

Oracle throughout: the same claim evaluated one reading at a time (ReadingContext, the scan's
path before the lanes), which must agree to the bit: the scan's CSV, the scores and the classes
are built from these values, and the lanes are a faster route to the same numbers, not a new
formulation. Equality is exact (the lanes run the same operations per element in the same
order), so there is no tolerance to choose.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from railride.replication import bank as B
from railride.replication import lanes as L
from railride.replication import readings as R
from railride.replication import scan as S
from railride.replication.claims import judge, judge_lanes, load_claims
from railride.replication.measures import LANES, METHODS, PSD_LANES

CLAIMS = load_claims()
ITEMS = S._claim_list(CLAIMS)

#: Readings that differ in every factor a sweep depends on, over both kinds of index (a mean
#: square and an r.m.s., i.e. with and without the square root) and two speed grids.
LANE_READINGS = [
    R.DEFAULT_READING.replace(direction=d, y_side_m=y, ride_index=i, speed_step_m_s=s)
    for d in R.FACTORS["direction"]
    for y in R.FACTORS["y_side_m"]
    for i in ("wb_en", "ms_4_20")
    for s in R.FACTORS["speed_step_m_s"]
]


#: Readings that differ in every factor a PSD depends on within a vehicle variant (the points'
#: end and side-wall y, the spectrum's amplitude and cross-level), and two other vehicle
#: variants (arm, modal mass), so that the lanes are grouped by vehicle.
PSD_READINGS = [
    R.DEFAULT_READING.replace(direction=d, y_side_m=y, cross_level=c, amplitude=a)
    for d in R.FACTORS["direction"]
    for y in R.FACTORS["y_side_m"]
    for c in R.FACTORS["cross_level"]
    for a in ("fra6", "table1")
] + [
    R.DEFAULT_READING.replace(arm_b_m="2.2"),
    R.DEFAULT_READING.replace(bending_mass_ratio="0.5", amplitude="table1_x10"),
]


def _assert_same(lanes, plain):
    for cid, (fmt, ok, err, _) in lanes.items():
        for k, rows in enumerate(plain):
            assert fmt[k] == rows[cid]["value"], (cid, k)
            assert bool(ok[k]) == rows[cid]["pass"], (cid, k)
            assert float(err[k]) == rows[cid]["error"] or (
                math.isinf(err[k]) and math.isinf(rows[cid]["error"])
            ), (cid, k)


@pytest.fixture(scope="module")
def bank():
    return B.Bank.from_files(readings=LANE_READINGS)


def _one_by_one(bank, contexts, items):
    return [
        {row["id"]: row for row in S.evaluate_reading(bank, ctx.reading, items, None, ctx)}
        for ctx in contexts
    ]


def test_the_lane_claims_are_the_claims_whose_measure_reads_only_sweeps():
    lane = L.lane_claims(ITEMS)
    assert lane, "no claim is evaluated in lanes"
    assert {it[1].__name__[2:] for it in lane} <= set(LANES)
    assert all(m in METHODS for m in LANES)


def test_lanes_equal_one_reading_at_a_time_to_the_bit(bank):
    items = L.lane_claims(ITEMS)
    by_grid: dict[str, list] = {}
    for r in LANE_READINGS:
        by_grid.setdefault(r.speed_step_m_s, []).append(S.ReadingContext(bank, r))
    assert len(by_grid) >= 2
    for contexts in by_grid.values():
        # a block smaller than the lanes, so that a block boundary is crossed
        lanes = L.evaluate_lanes(contexts, items, block=3)
        fresh = [S.ReadingContext(bank, c.reading) for c in contexts]
        plain = _one_by_one(bank, fresh, items)
        for cid, (fmt, ok, err, _) in lanes.items():
            for k, rows in enumerate(plain):
                assert fmt[k] == rows[cid]["value"], (cid, k)
                assert bool(ok[k]) == rows[cid]["pass"], (cid, k)
                assert float(err[k]) == rows[cid]["error"] or (
                    math.isinf(err[k]) and math.isinf(rows[cid]["error"])
                ), (cid, k)


def test_side_wall_y_lanes_equal_a_fresh_context_at_that_y(bank):
    # Oracle: a new ReadingContext moved to y with set_side_wall_y (the y scan before lanes).
    items = L.lane_claims(ITEMS)
    reading = LANE_READINGS[0]
    ys = [0.0, 0.37, 1.1, 1.69]
    base = S.ReadingContext(bank, reading)
    lanes = L.evaluate_lanes([base.at_side_wall_y(y) for y in ys], items)
    for k, y in enumerate(ys):
        ctx = S.ReadingContext(bank, reading)
        ctx.set_side_wall_y(y)
        rows = _one_by_one(bank, [ctx], items)[0]
        for cid, (fmt, ok, err, _) in lanes.items():
            assert (fmt[k], bool(ok[k])) == (rows[cid]["value"], rows[cid]["pass"]), (cid, y)
            assert float(err[k]) == rows[cid]["error"] or math.isinf(err[k]), (cid, y)
    # the copy did not move the context it was made from
    assert base.points["B"].y_m == S.ReadingContext(bank, reading).points["B"].y_m


def test_the_scan_with_lanes_equals_the_scan_one_reading_at_a_time(bank):
    readings = LANE_READINGS[:6]
    got = S.scan(bank, CLAIMS, readings)
    plain = [row for r in readings for row in S.evaluate_reading(bank, r, CLAIMS)]
    assert list(got["id"]) == [row["id"] for row in plain]
    assert list(got["value"]) == [row["value"] for row in plain]
    assert list(got["pass"]) == [row["pass"] for row in plain]
    errs = np.array([row["error"] for row in plain])
    assert np.array_equal(got["error"].to_numpy(), errs)


@pytest.mark.parametrize(
    "values, ref, op, tol",
    [
        ([0.70, 0.60, 0.681], (0.681,), "rel", 0.05),
        ([1.0, -2.0, 3.5], (1.5,), "abs", 0.5),
        ([0.1, 0.5, 0.9], (0.5,), "le", 0.0),
        ([0.1, 0.5, 0.9], (0.5,), "ge", 0.0),
        ([[1.0, 2.0], [3.0, 0.5], [np.nan, 1.0]], (0.9,), "ge", 0.0),  # one threshold, k values
        ([[200.0, 290.0], [210.0, np.inf]], (200.0, 290.0), "abs", 10.0),
        ([[1.0, 2.0, 3.0]], (1.0, 2.0), "rel", 0.1),  # a value count the paper does not give
    ],
)
def test_judge_lanes_is_judge_per_lane(values, ref, op, tol):
    # Oracle: judge (the scalar rule of the claims table) on each lane's value(s).
    ok, err = judge_lanes(np.array(values, float), ref, op, tol)
    for k, v in enumerate(values):
        want = judge(v, ref, op, tol)
        assert (bool(ok[k]), float(err[k])) == want, (k, v)


def test_judge_lanes_refuses_an_unknown_comparison():
    with pytest.raises(ValueError, match="op = 'eq'"):
        judge_lanes(np.ones(2), (1.0,), "eq", 0.1)


def test_a_lane_context_serves_only_sweeps_and_one_speed_grid(bank):
    a, b = (S.ReadingContext(bank, r) for r in LANE_READINGS[:2])
    assert a.reading.speed_step_m_s != b.reading.speed_step_m_s
    with pytest.raises(ValueError, match="same speeds"):
        L.LaneContext([a, b])
    with pytest.raises(ValueError, match="at least one"):
        L.LaneContext([])
    with pytest.raises(AttributeError, match="psd"):
        getattr(L.LaneContext([a]), "psd")  # noqa: B009


def test_the_psd_lane_claims_read_only_psds_and_the_vehicle(bank):
    items = L.psd_lane_claims(ITEMS)
    assert items, "no claim is evaluated in PSD lanes"
    assert not PSD_LANES & LANES
    assert all(m in METHODS for m in PSD_LANES)
    res = L.evaluate_psd_lanes([S.ReadingContext(bank, PSD_READINGS[0])], items)
    for cid, (*_, touched) in res.items():
        assert set(touched) <= {"psd", "vehicle"}, (cid, touched)


def test_psd_lanes_equal_one_reading_at_a_time_to_the_bit(bank):
    # Oracle: each claim evaluated in its own fresh ReadingContext (the scan's path before the
    # PSD lanes), which must agree to the bit; a block smaller than a vehicle's lanes.
    items = L.psd_lane_claims(ITEMS)
    contexts = [S.ReadingContext(bank, r) for r in PSD_READINGS]
    assert len({id(c._vehicle) for c in contexts}) >= 3
    lanes = L.evaluate_psd_lanes(contexts, items, block=5)
    fresh = [S.ReadingContext(bank, r) for r in PSD_READINGS]
    _assert_same(lanes, _one_by_one(bank, fresh, items))


def test_side_wall_y_psd_lanes_equal_a_fresh_context_at_that_y(bank):
    # Oracle: a new ReadingContext moved to y with set_side_wall_y (the y scan before lanes).
    items = L.psd_lane_claims(ITEMS)
    ys = [0.0, 0.37, 1.1, 1.69]
    base = S.ReadingContext(bank, PSD_READINGS[-1])
    lanes = L.evaluate_psd_lanes([base.at_side_wall_y(y) for y in ys], items)
    plain = []
    for y in ys:
        ctx = S.ReadingContext(bank, PSD_READINGS[-1])
        ctx.set_side_wall_y(y)
        plain.append(_one_by_one(bank, [ctx], items)[0])
    _assert_same(lanes, plain)


def test_a_psd_lane_context_serves_one_vehicle_and_only_psds(bank):
    a, b = (S.ReadingContext(bank, r) for r in PSD_READINGS[-2:])
    with pytest.raises(ValueError, match="same vehicle"):
        L.PsdLanes([a, b])
    with pytest.raises(ValueError, match="at least one"):
        L.PsdLanes([])
    with pytest.raises(AttributeError, match="sweep"):
        getattr(L.PsdLanes([a]), "sweep")  # noqa: B009
    with pytest.raises(ValueError, match="quantity"):
        L.PsdLanes([a]).psd("flexible", quantity="lateral")


@pytest.mark.parametrize("n", [2, 3, 96, 341])
def test_rank_correlation_of_many_rows_is_corrcoef_of_each_to_the_bit(n):
    # Oracle: numpy's corrcoef of the two rank vectors, one row at a time (the measure before
    # it took lanes). Exact: ranks are permutations of 0..n-1, so every sum is exact.
    from railride.replication.measures import _rank_correlation

    rng = np.random.default_rng(20)
    x = rng.random(n)  # not sorted: the speeds need not be
    y = rng.random((12, n))
    y[1] = np.round(y[1], 1)  # ties
    y[2, ::3] = np.nan
    y[3], y[4] = x, -x  # +1 and -1, clipped
    got = _rank_correlation(x, y)

    def rank(v):
        r = np.empty(v.size)
        r[np.argsort(v, kind="stable")] = np.arange(v.size)
        return r

    for k in range(y.shape[0]):
        want = float(np.corrcoef(rank(x), rank(y[k]))[0, 1])
        assert got[k] == want, (n, k)
        assert _rank_correlation(x, y[k]) == want


def test_prefetched_sweep_coefficients_equal_each_context_s_own_to_the_bit():
    # Oracle: ReadingContext.sweep_parts computing its coefficients alone, on a fresh bank.
    readings = LANE_READINGS + [r.replace(amplitude="table1") for r in LANE_READINGS[:4]]
    one = B.Bank.from_files(readings=readings)
    many = B.Bank.from_files(readings=readings)
    for body in ("flexible", "rigid_no_roll"):
        L.prefetch_sweep_parts([S.ReadingContext(many, r) for r in readings], body)
        for r in readings:
            a = S.ReadingContext(one, r).sweep_parts(body)
            b = S.ReadingContext(many, r).sweep_parts(body)
            assert a[0] == b[0] and a[3] == b[3]
            assert np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2]), (body, r)

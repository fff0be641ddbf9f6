"""Continuous readings: the side-wall y pass regions and the verdict classes
(railride.replication.regions).

Oracles: for each class boundary, the library's direct path (railride.replication.context.Context:
ride_sweep and output_psd per request, the side-wall points moved by point_overrides) a y just
inside and just outside the region the bank's y scan reports; hand-made tables for the classes.
"""

import numpy as np
import pandas as pd
import pytest

from railride.replication import bank as B
from railride.replication import readings as R
from railride.replication import regions as G
from railride.replication import scan as S
from railride.replication.claims import check_claim, load_claims
from railride.replication.context import Context

CLAIMS = load_claims().set_index("id", drop=False)
STEP = 0.01  # the workflow's y_scan step, m


@pytest.fixture(scope="module")
def bank():
    return B.Bank.from_files(readings=[R.DEFAULT_READING])


def _direct(cid, y_m, speeds_m_s):
    """The claim at the default reading with B, D, F at |y| = y_m, by the direct path."""
    ctx = Context(speeds_m_s=speeds_m_s, point_overrides={f"{p}.y_m": y_m for p in ("B", "D", "F")})
    return check_claim(CLAIMS.loc[cid], ctx)


def _boundary(bank, cid):
    """The bank's y scan of one claim at the default reading: the pass intervals on the grid."""
    ys = np.round(np.arange(0.0, 1.69 + 0.5 * STEP, STEP), 6)
    frame = S.y_scan(bank, R.DEFAULT_READING, CLAIMS.loc[[cid]].reset_index(drop=True), ys)
    return G.y_intervals(frame["y_m"].to_numpy(), frame["pass"].to_numpy(bool))


@pytest.mark.parametrize(
    "cid, side",
    [
        # reading-dependent, passes above a y: the torsion moves the side wall, not the centre
        # line (D1); a PSD ratio, continuous in y, so the edge is no round-off decision
        ("fig8_torsion_D", "above"),
        # reading-dependent, passes below a y: the Fig. 15 ordering (a fraction of speeds)
        ("fig15_correlated_worst", "below"),
    ],
)
def test_a_y_just_inside_and_just_outside_the_pass_region(bank, cid, side):
    iv = _boundary(bank, cid)
    assert len(iv) == 1, iv
    lo, hi = iv[0]
    if side == "above":
        assert hi == pytest.approx(1.69) and lo > 0.0
        inside, outside = lo, round(lo - STEP, 6)
    else:
        assert lo == 0.0 and hi < 1.69
        inside, outside = hi, round(hi + STEP, 6)
    speeds = S.ReadingContext(bank, R.DEFAULT_READING).speeds_m_s
    assert _direct(cid, inside, speeds)[1] is True
    assert _direct(cid, outside, speeds)[1] is False


def test_robust_and_irreconcilable_hold_at_the_ends_of_the_declared_y_range(bank):
    # robust (sidewall_above_centre, D1) passes at both ends of the joint grid; irreconcilable
    # (faster_more_affected, fig14_torsion_peaks) fails at both, by the direct path
    speeds = S.ReadingContext(bank, R.DEFAULT_READING).speeds_m_s
    for y in (0.1, 1.69):
        assert _direct("sidewall_above_centre", y, speeds)[1] is True
        assert _direct("faster_more_affected", y, speeds)[1] is False
        assert _direct("fig14_torsion_peaks", y, speeds)[1] is False


def _frame(points):
    """A level scan (two readings) and a joint y scan from (claim, reading k, y or None, pass)."""
    readings = [R.Reading(), R.Reading(y_side_m="1.1")]
    scan_rows, joint_rows = [], []
    for cid, k, y, ok in points:
        r = readings[k]
        row = {**r.as_dict(), "id": cid, "pass": ok, "value": "", "error": 0.0}
        if y is None:
            scan_rows.append({**row, "reading": k, "role": "check"})
        else:
            row.pop("y_side_m")
            joint_rows.append({**row, "y_m": y})
    return pd.DataFrame(scan_rows), pd.DataFrame(joint_rows)


def test_classes_over_levels_and_continuous_y():
    # Oracle: the class definitions applied by hand
    pts = []
    for k in (0, 1):
        pts += [("always", k, None, True), ("never", k, None, False), ("near", k, None, False)]
        pts += [("dep", k, None, k == 1)]
        for y, ok in ((0.1, True), (0.3, True), (0.5, False), (1.69, False)):
            pts += [("near", k, y, ok), ("always", k, y, True), ("never", k, y, False)]
    scan, joint = _frame(pts)
    claims = pd.DataFrame({"id": ["always", "never", "near", "dep"], "role": "check"})
    claims["impossible_by"] = ["", "", "", ""]
    vc = G.classify(scan, joint, claims, identified=[0]).set_index("id")
    assert vc.at["always", "verdict"] == "robust" and vc.at["always", "y_region"] == "any y"
    assert (
        vc.at["never", "verdict"] == "irreconcilable"
        and "y in 0.1-1.69 m" in vc.at["never", "searched"]
    )
    assert vc.at["near", "verdict"] == "reading-dependent"
    assert vc.at["near", "verdict_levels"] == "irreconcilable"
    assert vc.at["near", "y_region"] == "y <= 0.30 m"
    assert vc.at["dep", "verdict"] == "reading-dependent" and vc.at["dep", "y_region"] == ""
    assert vc.at["dep", "identified_verdict"] == "irreconcilable"  # reading 0 fails it
    claims["impossible_by"] = ["", "D2", "", ""]
    assert G.classify(scan, joint, claims).set_index("id").at["never", "verdict"] == "impossible"
    claims["impossible_by"] = ["D2", "", "", ""]
    with pytest.raises(ValueError, match="always: impossible by D2"):
        G.classify(scan, joint, claims)


def test_y_intervals_and_their_text():
    ys = np.array([0.1, 0.3, 0.5, 0.7, 0.9])
    assert G.y_intervals(ys, np.array([1, 1, 0, 1, 0], bool)) == [(0.1, 0.3), (0.7, 0.7)]
    assert G.describe_intervals([(0.1, 0.3)], 0.1, 0.9) == "y <= 0.30 m"
    assert G.describe_intervals([(0.5, 0.9)], 0.1, 0.9) == "y >= 0.50 m"
    assert G.describe_intervals([(0.3, 0.5)], 0.1, 0.9) == "0.30 <= y <= 0.50 m"
    assert G.describe_intervals([(0.1, 0.9)], 0.1, 0.9) == "any y"
    assert G.describe_intervals([], 0.1, 0.9) == "no y"


def test_the_joint_scan_takes_the_level_scan_values_at_a_level_unchanged(bank):
    # Oracle: the same claims computed afresh at every y: at y = 1.1 and 1.69 m (levels of
    # y_side_m) the joint scan reuses the level scan's rows; the two must agree exactly.
    ids = ["fig8_torsion_D", "fig15_correlated_worst", "sidewall_above_centre"]
    claims = CLAIMS.loc[ids].reset_index(drop=True)
    readings = [R.DEFAULT_READING, R.DEFAULT_READING.replace(y_side_m="1.1")]
    memo = S._Memo()
    level = S.scan(bank, claims, readings, memo=memo)
    ys = [0.5, 1.1, 1.69]
    fresh = G.joint_y_scan(bank, claims, ids, ys, memo.deps, readings[:1])
    reused = G.joint_y_scan(bank, claims, ids, ys, memo.deps, readings[:1], level)
    pd.testing.assert_frame_equal(fresh, reused, check_exact=True)
    assert len(fresh) == len(ids) * len(ys)

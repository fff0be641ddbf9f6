"""railride.simcheck, the data of Fig. 16: the simulator's records against the frequency domain.

Oracles: the frequency-domain chain (railride.ride.ride_sweep, railride.response.output_psd,
computed here independently of the frames) and the statistics of the estimators: a Welch
estimate of K non-overlapping segments is S chi^2_2K / 2K, so its 95 % band is the
chi-square quantiles (closed form); a record's Wb r.m.s. has the standard error of its
frame (Bendat & Piersol, Random Data, ch. 8). Seeded records: each statistical assertion
is deterministic, and its false-failure rate for a fresh seed is stated beside it.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from railride import simcheck, track
from railride.response import output_psd, wheel_transfer
from railride.ride import ride_grid, ride_sweep

SPECTRUM = track.by_name("fra6")
BAND = (0.4, 100.0)


@pytest.fixture(scope="module")
def two_points(points):
    return {k: points[k] for k in ("A", "F")}


def test_psd_check_band_and_welch(flexible, two_points):
    v = 80.0
    psd = simcheck.psd_check(flexible, SPECTRUM, two_points, v, 100.0, 10.0, BAND, 30.0, seed=3)
    k = int(psd["n_segments"].iloc[0])
    assert k == 10
    lo, hi = stats.chi2.ppf([0.025, 0.975], 2 * k) / (2 * k)
    for j, name in enumerate(two_points):
        part = psd[psd.point == name]
        f = part.loc[part.source == "analytic", "f_hz"].to_numpy()
        s = output_psd(
            wheel_transfer(
                flexible,
                f,
                {name: flexible.body_vector(two_points[name].x_m, two_points[name].y_m)},
            ),
            SPECTRUM,
            v,
            "partial",
        )[:, 0]
        col = simcheck.PSD_COLUMN
        # one point alone here, two there: the same sums in another order; near the averaging's
        # anti-peaks (1e-25 against a peak of 1) the cancellation leaves only absolute digits
        tol = dict(rtol=1e-12, atol=1e-12 * s.max())
        np.testing.assert_allclose(part.loc[part.source == "analytic", col], s, **tol)
        np.testing.assert_allclose(part.loc[part.source == "analytic_lo95", col], lo * s, **tol)
        np.testing.assert_allclose(part.loc[part.source == "analytic_hi95", col], hi * s, **tol)
        welch = part.loc[part.source == "welch", col].to_numpy()
        outside = np.mean((welch < lo * s) | (welch > hi * s))
        # 5 % of ~290 bins expected outside; more than 12 % has a probability below 1e-4 for
        # independent bins (binomial; Hann-window neighbours are correlated, which widens it
        # a little)
        assert outside < 0.12, (name, outside)
    np.testing.assert_allclose(psd["v_kmh"], 288.0, rtol=1e-15)  # 80 m/s


def test_index_check_records_agree_with_the_frequency_domain(flexible, two_points):
    speeds = [50.0, 80.0]
    frame = simcheck.index_check(flexible, SPECTRUM, two_points, speeds, 5.0, 60.0, BAND, seed=5)
    fd = frame[frame.source == "frequency_domain"]
    td = frame[frame.source == "time_domain"]
    assert len(td) == 4 and (td.se > 0).all() and (td.record_s >= 60.0).all()
    grid = ride_grid(flexible, v_min_m_s=50.0)
    curve = np.array([50.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0])
    ref = ride_sweep(flexible, grid, two_points, SPECTRUM, curve, "partial", "wb_rms")
    np.testing.assert_allclose(fd["index"].to_numpy(), ref["index"].to_numpy(), rtol=1e-12)
    for _, row in td.iterrows():
        exact = ref.loc[
            (ref.point == row.point) & np.isclose(ref.v_kmh, row.v_kmh, rtol=1e-12), "index"
        ]
        assert len(exact) == 1
        # within 4 standard errors: a false failure 6e-5 per record for a fresh seed (normal)
        assert abs(row["index"] - exact.iloc[0]) < 4.0 * row.se, row.to_dict()

"""The selection-noise figures of the readings' scores (railride.replication.noise).

Oracles: closed forms for small pass matrices (two readings, disjoint readings, a dominating
reading); the Monte Carlo figures are seeded, with the false-failure rate stated per test.
"""

import numpy as np
import pytest

from railride.replication import noise as N


def test_noise_of_two_readings_has_one_effective_reading_and_the_half_normal_maximum():
    # Oracle: with two readings the deviations from the mean are d and -d, so M_eff = 1 and
    # E[max] = E|d| = sqrt(2/pi) sd(d), sd(d)^2 = sum of the centred deviations squared.
    # Monte Carlo with 4000 draws: relative sd sqrt(pi/2 - 1)/sqrt(4000) = 1.2 %; 6 sd = 7.2 %
    # (false-failure probability below 1e-8; seeded).
    rng = np.random.default_rng(1)
    P = (rng.random((40, 2)) < 0.6).astype(float)
    sn = N.selection_noise(P, [0, 1], seed=3)
    Q = P - P.mean(axis=1, keepdims=True)
    Qc = Q - Q.mean(axis=0, keepdims=True)
    expected = np.sqrt(2 / np.pi) * np.sqrt(np.sum(Qc[:, 0] ** 2))
    assert sn.m_eff == pytest.approx(1.0, rel=1e-12)
    assert sn.expected_max_gain == pytest.approx(expected, rel=0.072)


def test_noise_of_disjoint_readings_counts_them_apart():
    # Oracle: reading i passes claim i only (P = I, m readings): the deviations' correlation
    # matrix has m - 1 equal eigenvalues and one zero, so M_eff = m - 1 exactly; every reading
    # scores 1, so the best is the mean.
    sn = N.selection_noise(np.eye(5), range(5))
    assert sn.m_eff == pytest.approx(4.0, rel=1e-12)
    assert sn.best_gain == 0.0 and sn.sd == 0.0 and sn.varying == 5


def test_bootstrap_and_split_half_of_a_dominating_reading():
    # Oracle: reading 0 passes every claim reading 1 passes, plus claim 0: it is best (ties
    # included) in every resample and alone exactly when claim 0 is drawn, with probability
    # 1 - (1 - 1/n)^n; 2000 resamples: sd 0.011, 5 sd = 0.054 (false failure < 1e-6; seeded).
    # On a split it is best on half A whatever the split; its score on B exceeds the mean by
    # half its lead on the claims of B, so the split-half gain is the mean of that.
    n = 30
    P = np.zeros((n, 3))
    P[:, 0] = 1.0
    P[1:, 1] = 1.0
    P[5:, 2] = 1.0
    sn = N.selection_noise(P, [10, 11, 12], focus=10, seed=5)
    assert sn.focus_best_share == 1.0
    assert sn.focus_strict_share == pytest.approx(1 - (1 - 1 / n) ** n, abs=0.054)
    assert sn.focus_score == n and sn.best_gain == pytest.approx(n - P.sum(0).mean())
    one = np.zeros((n, 4))
    one[:, 0] = 1.0
    sn = N.selection_noise(one, range(4), splits=50)
    assert sn.split_half_gain == pytest.approx((n - n // 2) * (1 - 1 / 4), rel=1e-12)
    assert sn.split_half_sd == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="focus = 7"):
        N.selection_noise(P, [10, 11, 12], focus=7)

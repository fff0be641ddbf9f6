"""Ride index sweeps (railride.ride). Oracles: the one-speed quadrature of output_psd (itself
equal to Eq. 21's double sum, tests/test_response.py), a uniform 2^18-point trapezoid
reference of the band integral (converged to ~1e-9, benchmarks/README.md), and the definition
of the grid's panel-width limit."""

import numpy as np
import pytest

from railride import track as trk
from railride.grid import uniform_grid
from railride.response import MAX_PANEL_PERIODS, band_integrals, output_psd, wheel_transfer
from railride.ride import DEFINITIONS, ride_grid, ride_index_weight, ride_sweep

SPEC = trk.fra_class(6)


def test_sweep_of_all_coherences_equals_one_at_a_time(flexible, points):
    g = ride_grid(flexible, v_min_m_s=25.0)
    speeds = np.array([25.0, 50.0, 83.0, 110.0])
    both = ride_sweep(flexible, g, points, SPEC, speeds, trk.COHERENCE_MODELS, "wb_rms")
    assert list(both.columns) == ["coherence", "point", "v_m_s", "v_kmh", "index", "definition", "unit"]
    assert len(both) == 3 * len(points) * speeds.size
    for coh in trk.COHERENCE_MODELS:
        one = ride_sweep(flexible, g, points, SPEC, speeds, coh, "wb_rms")
        mine = both[both.coherence == coh].reset_index(drop=True)
        np.testing.assert_allclose(mine["index"], one["index"], rtol=1e-13)
    # one row by the one-speed route: sqrt(sum_k w_k |Wb|^2 S_y(f_k; v))
    row = both[(both.coherence == "partial") & (both.point == "F") & (both.v_m_s == 83.0)]["index"].item()
    p = points["F"]
    wt = wheel_transfer(flexible, g.f_hz, {"F": flexible.body_vector(p.x_m, p.y_m)})
    ref = np.sqrt(g.integrate(output_psd(wt, SPEC, 83.0, "partial")[:, 0] * ride_index_weight("wb_rms", g.f_hz)))
    assert row == pytest.approx(ref, rel=1e-12)


def test_ride_grid_panels_follow_the_slowest_speed(flexible):
    x = np.asarray(flexible.vehicle.wheelset_x)
    span = x.max() - x.min()
    default = ride_grid(flexible)
    assert default.panel_hz == pytest.approx(0.5)
    slow = ride_grid(flexible, v_min_m_s=8.0)
    assert slow.panel_hz <= MAX_PANEL_PERIODS * 8.0 / span * (1 + 1e-12)
    assert slow.size > default.size
    # faster speeds than the default's limit keep the default grid
    assert ride_grid(flexible, v_min_m_s=60.0).size == default.size
    with pytest.raises(ValueError, match="v_min_m_s = -1.0"):
        ride_grid(flexible, v_min_m_s=-1.0)


def test_slow_speed_needs_and_gets_a_finer_grid(flexible):
    # At 8 m/s the 20 m wheelset span oscillates with a period of 0.4 Hz in frequency; the
    # default 0.5 Hz panels cannot integrate it and the sweep refuses them. The speed-aware
    # grid agrees with a uniform 2^18 + 1 point trapezoid reference (step 6e-5 Hz) to 1e-7.
    rows = {"E": flexible.body_vector(24.5, 0.0)}
    v = 8.0
    default = ride_grid(flexible)
    wt = wheel_transfer(flexible, default.f_hz, rows)
    with pytest.raises(ValueError, match="speeds_m_s = 8.0: below 20 m/s"):
        band_integrals(wt, default, SPEC, [v, 30.0])
    g = ride_grid(flexible, v_min_m_s=v)
    wt = wheel_transfer(flexible, g.f_hz, rows)
    ours = band_integrals(wt, g, SPEC, [v], "partial", weight=ride_index_weight("band_ms_4_20", g.f_hz))
    fine = uniform_grid(4.0, 20.0, 2**18 + 1)
    ref = band_integrals(wheel_transfer(flexible, fine.f_hz, rows), fine, SPEC, [v], "partial")
    np.testing.assert_allclose(ours, ref, rtol=1e-7)


def test_ride_sweep_rejects_a_grid_that_misses_the_band(flexible, points):
    from railride.grid import peak_grid

    g = peak_grid(1.0, 80.0)
    with pytest.raises(ValueError, match="must cover the band"):
        ride_sweep(flexible, g, points, SPEC, [50.0], "partial", "wb_rms")
    with pytest.raises(ValueError, match="ride index definition = 'rms'"):
        ride_sweep(flexible, g, points, SPEC, [50.0], "partial", "rms")
    assert DEFINITIONS["wb_rms"].band_hz == (0.4, 100.0)

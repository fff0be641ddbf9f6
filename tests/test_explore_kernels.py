"""A grid's speed kernel assembled from stored kernels (railride.explore.kernels).

Oracle: the grid's own kernel (:meth:`SpeedKernel.build`), an independent computation of every
column; the assembled contraction sums the same products in another order, so they agree to
round-off (1e-12 relative is ~5,000 ulp of the ~2,000-term sums, far above round-off and far
below any wrong column: a column of another node or speed changes the result by > 1e-6).
"""

import numpy as np
import pytest

from railride import track as trk
from railride.explore.kernels import GridKernel, contract
from railride.kernel import SpeedKernel, contraction_rhs
from railride.model import build_model
from railride.parameters import with_overrides
from railride.response import wheel_transfer
from railride.ride import ride_grid, ride_index_weight

SPEC = trk.fra_class(6)
SPEEDS = np.array([25.0, 41.5, 83.0, 110.0])


def _rhs(vehicle, grid, kernel_distances, point):
    model = build_model(vehicle)
    wt = wheel_transfer(model, grid.f_hz, {"p": model.body_vector(point.x_m, point.y_m)})
    weight = ride_index_weight("wb_rms", grid.f_hz)[None, :]
    return contraction_rhs(wt, grid, kernel_distances, weight)


def test_a_new_grid_reuses_the_shared_columns_and_contracts_as_its_own_kernel(vehicle, points):
    old_v = vehicle
    new_v = with_overrides(vehicle, {"bending2.f_hz": 15.92})
    old_g = ride_grid(build_model(old_v), v_min_m_s=SPEEDS.min())
    new_g = ride_grid(build_model(new_v), v_min_m_s=SPEEDS.min())
    old = GridKernel.build(old_g, SPEC, SPEEDS, vehicle.wheelset_x, cache_mib=64)
    new = GridKernel.build(new_g, SPEC, SPEEDS, vehicle.wheelset_x, old.kernels, cache_mib=64)
    assert len(old.parts) == 1 and len(new.parts) == 2
    lent, own = new.parts
    assert lent[0] is old.kernels[0]
    assert np.array_equal(lent[0].f_hz[lent[1]], new_g.f_hz[lent[2]])  # the same nodes
    assert own[0].f_hz.size < 0.5 * new_g.size  # only the new nodes computed
    assert np.array_equal(np.sort(np.concatenate([lent[2], own[2]])), np.arange(new_g.size))
    ref_k = SpeedKernel.build(new_g, SPEC, SPEEDS, vehicle.wheelset_x, cache_mib=64)
    a = points["A"]
    rhs_new = _rhs(new_v, new_g, ref_k.distances_m, a)
    rhs_old = _rhs(old_v, old_g, ref_k.distances_m, a)
    got_new, got_old = contract([(new, rhs_new), (old, rhs_old)])  # one pass over the old
    np.testing.assert_allclose(got_new, ref_k.contract(rhs_new), rtol=1e-12, atol=0)
    ref_old = SpeedKernel.build(old_g, SPEC, SPEEDS, vehicle.wheelset_x).contract(rhs_old)
    np.testing.assert_allclose(got_old, ref_old, rtol=1e-12, atol=0)


def test_a_kernel_lends_nothing_when_unstored_or_of_another_spectrum(vehicle):
    g = ride_grid(build_model(vehicle), v_min_m_s=SPEEDS.min())
    unstored = GridKernel.build(g, SPEC, SPEEDS, vehicle.wheelset_x, cache_mib=0)
    assert unstored.kernels[0].stored_mib == 0
    again = GridKernel.build(g, SPEC, SPEEDS, vehicle.wheelset_x, unstored.kernels)
    assert again.kernels[0] is not unstored.kernels[0]
    stored = GridKernel.build(g, SPEC, SPEEDS, vehicle.wheelset_x, cache_mib=64)
    other = GridKernel.build(
        g, trk.fra_class(5), SPEEDS, vehicle.wheelset_x, stored.kernels, cache_mib=64
    )
    assert other.kernels[0] is not stored.kernels[0]
    same = GridKernel.build(g, SPEC, SPEEDS, vehicle.wheelset_x, stored.kernels, cache_mib=64)
    assert same.kernels == stored.kernels  # every node lent: nothing computed


@pytest.mark.parametrize("f", [[], [0.0, 1.0], [1.0, np.nan], [[1.0]]])
def test_kernel_on_nodes_refuses_bad_nodes(f):
    with pytest.raises(ValueError, match="f_hz"):
        SpeedKernel.on_nodes(f, SPEC, SPEEDS, [0.0, 2.5])


def test_the_worker_thread_gives_the_serial_bits(vehicle, points):
    """Oracle: the same explorer without its worker thread (``workers=0``): the worker computes
    a new grid's own columns, or the contraction of a design on a cached grid, the same
    operations in the same order, so every value is equal bit for bit; designs that stay on a
    grid and that build new ones."""
    from railride.explore.engine import Explorer

    speeds = np.linspace(25.0, 110.0, 12)
    serial = Explorer(vehicle, points, speeds, workers=0, cache_mib=64)
    threaded = Explorer(vehicle, points, speeds, workers=1, cache_mib=64)
    designs = ({}, {"ks": 1.5e6}, {"bending2.f_hz": 15.92}, {"bending2.f_hz": 16.3, "ks": 1e6})
    built = 0
    for overrides in designs:
        a = serial.evaluate(overrides, points["A"])
        b = threaded.evaluate(overrides, points["A"])
        assert a.rebuilt == b.rebuilt
        built += b.rebuilt
        assert a.modes.equals(b.modes)
        for body in ("flexible", "rigid"):
            for coherence in trk.COHERENCE_MODELS:
                assert np.array_equal(a.index(body, coherence), b.index(body, coherence))
    assert built >= 2  # new grids, whose own columns the worker computed
    assert [s.grid.size for s in serial.slots] == [s.grid.size for s in threaded.slots]
    with pytest.raises(ValueError, match="workers = 2"):
        Explorer(vehicle, points, workers=2)

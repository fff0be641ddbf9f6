"""Floor comfort map (railride.floormap).

Oracles: railride.ride.ride_sweep evaluated point by point (one output per floor point, no
quadratic form) on the same frequency grid: the map's values at any point, the worst point
against a brute-force search on a finer grid, and the 0.1 m location claim against a local
brute force at 0.02 m. The quadrature is linear in the PSD, so the quadratic form equals the
direct sweep up to rounding (rtol 1e-9 leaves room for the polarisation's cancellation).
"""

import numpy as np
import pandas as pd
import pytest

from railride import budget, cli, track
from railride._checks import ParameterError
from railride.budget import ResourceError
from railride.floormap import (
    MAP_BYTES_PER_ROW,
    floor_grid,
    floor_map,
    floor_response,
    map_estimate,
    worst_point,
)
from railride.parameters import FloorPoint
from railride.ride import ride_grid, ride_sweep

SPEEDS = np.array([240.0, 360.0]) / 3.6
HALF = 1.69


@pytest.fixture(scope="module")
def grid(flexible):
    # a coarse grid keeps the brute force cheap; both paths use it, so the comparison is exact
    return ride_grid(flexible, v_min_m_s=SPEEDS.min(), max_panel_hz=2.0, order=4, refine=3)


@pytest.fixture(scope="module")
def fr(flexible, grid):
    return floor_response(flexible, grid, track.fra_class(6), SPEEDS, ("partial", "correlated"))


def _direct(model, grid, xy, coherence="partial"):
    """Ride index (Nv, P) at points from ride_sweep, in chunks of points."""
    out = []
    for start in range(0, len(xy), 400):
        chunk = {
            f"p{start + k}": FloorPoint("p", x, y)
            for k, (x, y) in enumerate(xy[start : start + 400])
        }
        s = ride_sweep(model, grid, chunk, track.fra_class(6), SPEEDS, coherence)
        out.append(
            s.pivot_table(index="v_m_s", columns="point", values="index")[list(chunk)].to_numpy()
        )
    return np.hstack(out)


def test_map_values_equal_direct_sweep(flexible, grid, fr, points):
    xy = [(p.x_m, p.y_m) for p in points.values()] + [(3.3, -0.7), (17.01, 1.2), (0.0, -1.69)]
    direct = _direct(flexible, grid, xy)
    got = fr.index([x for x, _ in xy], [y for _, y in xy])["partial"]
    np.testing.assert_allclose(got, direct, rtol=1e-9)


def test_worst_point_equals_brute_force_on_a_finer_grid(flexible, grid, fr):
    worst = worst_point(fr, HALF, coarse_m=1.0, tol_m=0.01)
    xs, ys = floor_grid(flexible.vehicle.L, HALF, 0.25, 0.25)  # 4x finer than the coarse grid
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    brute = _direct(flexible, grid, list(zip(gx.ravel(), gy.ravel())))
    for iv, v in enumerate(SPEEDS):
        w = worst[(worst["coherence"] == "partial") & np.isclose(worst["v_m_s"], v)].iloc[0]
        k = int(np.argmax(brute[iv]))
        # no brute-force node is higher than the refined maximum
        assert w["index"] >= brute[iv, k] * (1 - 1e-12)
        # and the refined point is the brute force's (or its mirror across the centre line,
        # the model being symmetric in y), to the brute-force spacing
        assert abs(w["x_m"] - gx.ravel()[k]) <= 0.25 + 1e-9
        assert abs(abs(w["y_m"]) - abs(gy.ravel()[k])) <= 0.25 + 1e-9
        # the value reported is the direct index at the reported point
        at = _direct(flexible, grid, [(w["x_m"], w["y_m"])])[iv, 0]
        assert w["index"] == pytest.approx(at, rel=1e-9)


@pytest.mark.parametrize("coherence", ["partial", "correlated"])
def test_worst_point_located_to_0p1_m(flexible, grid, fr, coherence):
    """Located to 0.1 m where the location is defined, and no claim where it is not.

    x: against a local brute force at 0.02 m (the index's slope along x near the worst point,
    ~1e-3 relative per 0.01 m, is twelve orders above round-off, so the argmax is decided by
    physics). y: with partially coherent rails the index is convex in y and the worst point
    lies on a side wall (module docstring); with correlated rails no roll or torsion is
    excited, the index is flat in y (to ~5e-13 relative, round-off), so WHERE its maximum lies
    across the floor is decided by round-off and differs between CPUs and BLAS builds. That
    case asserts the physical property instead: every y at the worst x has the worst index
    (rtol 1e-9: a roll coupling would spread it by >1e-3).
    """
    worst = worst_point(fr, HALF, coarse_m=0.5, tol_m=0.01)
    for iv, v in enumerate(SPEEDS):
        w = worst[(worst["coherence"] == coherence) & np.isclose(worst["v_m_s"], v)].iloc[0]
        xs = np.unique(
            np.clip(np.linspace(w["x_m"] - 0.3, w["x_m"] + 0.3, 31), 0, flexible.vehicle.L)
        )
        ys = np.linspace(-HALF, HALF, 5)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        local = _direct(flexible, grid, list(zip(gx.ravel(), gy.ravel())), coherence)[iv]
        local = local.reshape(gx.shape)
        k = int(np.argmax(local.max(axis=1)))
        assert abs(w["x_m"] - xs[k]) <= 0.1
        assert w["index"] >= local.max() * (1 - 1e-12)
        if coherence == "partial":
            assert abs(abs(w["y_m"]) - HALF) <= 0.1  # on a side wall
        else:
            across = fr.index(np.full(ys.size, w["x_m"]), ys)[coherence][iv]
            np.testing.assert_allclose(across, w["index"], rtol=1e-9)


def test_floor_map_frame(fr):
    frame = floor_map(fr, HALF, dx_m=0.5, dy_m=0.5)
    assert list(frame.columns) == [
        "coherence",
        "v_m_s",
        "v_kmh",
        "x_m",
        "y_m",
        "index",
        "definition",
    ]
    assert len(frame) == 2 * 2 * 50 * 8  # 2 coherences x 2 speeds x nodes
    assert frame["x_m"].min() == 0.0 and frame["x_m"].max() == 24.5
    assert frame["y_m"].min() == -HALF and frame["y_m"].max() == HALF


def test_bad_positions_are_refused(fr):
    with pytest.raises(ValueError, match="x_m, y_m"):
        fr.index([25.0], [0.0])
    with pytest.raises(ValueError, match="dx_m"):
        floor_grid(24.5, 1.69, 0.0, 0.1)
    with pytest.raises(ParameterError, match="tol_m = 0"):
        worst_point(fr, HALF, tol_m=0)
    # the library refuses what the CLI refuses: off the 3.38 m floor, with the CLI's message
    with pytest.raises(ParameterError, match=r"x_m, y_m = \(10.0, 5.0\): .* width/2 = 1.69 m"):
        fr.index([10.0], [5.0])
    for call in (lambda: floor_map(fr, 5.0), lambda: worst_point(fr, 5.0)):
        with pytest.raises(ParameterError, match="half_width_m = 5.0: expected at most the car"):
            call()


def test_a_tolerance_above_the_coarse_step_widens_the_coarse_grid(fr):
    # Oracle: the convexity in y (module docstring): the worst point of every case lies on a
    # side wall, and x is within the tolerance of the fine search's x. Before, tol_m = 1 passed
    # the CLI's range and then failed on the undocumented coarse_m = 0.5.
    fine, rough = worst_point(fr, HALF, tol_m=0.01), worst_point(fr, HALF, tol_m=1.0)
    assert np.all(np.abs(rough["y_m"]) == HALF)
    assert np.all(np.abs(rough["x_m"] - fine["x_m"]) <= 1.0 + 0.01)


def test_map_and_worst_point_sizes_are_refused_before_allocating(fr):
    # a 1e-4 m grid: ~2.5e5 x 3.4e4 nodes x 4 cases, ~1e10 rows; refused by the estimate
    # (railride.budget), not by numpy's "Unable to allocate 61.7 GiB"
    with pytest.raises(ResourceError, match=r"dx_m = 0.0001, dy_m = 0.0001: needs about .* TB"):
        floor_map(fr, HALF, 1e-4, 1e-4)
    rows, nbytes, _ = map_estimate(24.5, HALF, 0.5, 0.5, 2, 2)
    assert rows == 50 * 8 * 2 * 2 and nbytes == MAP_BYTES_PER_ROW * rows  # floor_grid's nodes
    with budget.limits(max_minutes=1e-6), pytest.raises(ResourceError, match="worst_point: 2 sp"):
        worst_point(fr, HALF)


def test_worst_point_reports_progress_per_case(fr):
    seen = []
    worst_point(fr, HALF, tol_m=0.1, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(k, 4) for k in range(1, 5)]  # 2 coherences x 2 speeds


def test_cli_map(tmp_path, capsys):
    out, worst = tmp_path / "map.csv", tmp_path / "worst.csv"
    rc = cli.main(
        [
            "map",
            "--vehicle",
            "data/vehicles/shinkansen100.csv",
            "--speeds-kmh",
            "300",
            "--dx-m",
            "0.5",
            "--out",
            str(out),
            "--worst-out",
            str(worst),
        ]
    )
    assert rc == 0
    table, w = pd.read_csv(out), pd.read_csv(worst)
    assert table["y_m"].abs().max() == pytest.approx(1.69)  # half the vehicle's width row
    assert w["index"].iloc[0] >= table["index"].max() * (1 - 1e-12)
    assert "worst wb_rms" in capsys.readouterr().err
    bad = ["map", "--vehicle", "data/vehicles/shinkansen100.csv", "--dx-m", "-1", "--out", str(out)]
    assert cli.main(bad) == 2
    assert "--dx-m = -1: expected a finite number, 0 < value <= 25 m" in capsys.readouterr().err


def test_cli_map_numbers_are_ride_sweeps_at_the_requested_speed(tmp_path):
    # Oracle: railride.ride.ride_sweep (the engine's per-point path, not the floor map's
    # polarised contraction) at the speed asked for on the command line, 300 km/h = 83.33 m/s,
    # at three floor positions of the written map. Tolerance 1e-7: the CSV's 10 significant
    # digits and the two contractions' round-off. (A full mutation run found the km/h -> m/s
    # conversion of `railride map` untested: the map's own v_m_s column follows any mistake.)
    from railride.model import build_model
    from railride.parameters import load_vehicle

    out = tmp_path / "map.csv"
    argv = ["map", "--vehicle", "data/vehicles/shinkansen100.csv", "--speeds-kmh", "300"]
    assert cli.main([*argv, "--dx-m", "0.5", "--out", str(out)]) == 0
    table = pd.read_csv(out)
    v = 300.0 / 3.6
    assert table["v_m_s"].to_numpy() == pytest.approx(v, rel=1e-9)
    model = build_model(load_vehicle("data/vehicles/shinkansen100.csv"))
    grid = ride_grid(model, v_min_m_s=v)
    rows = table.iloc[[0, len(table) // 2, table["index"].idxmax()]]
    pts = {f"p{k}": FloorPoint(f"p{k}", r.x_m, r.y_m) for k, r in enumerate(rows.itertuples())}
    ref = ride_sweep(model, grid, pts, track.fra_class(6), [v], "partial", "wb_rms")
    np.testing.assert_allclose(rows["index"].to_numpy(), ref["index"].to_numpy(), rtol=1e-7)

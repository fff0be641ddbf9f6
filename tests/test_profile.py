"""Measured track geometry (railride.profile, railride track --profile): oracles and bad input.

Oracle: profiles synthesised from FRA class 6 (railride.track.synthesise_profile, Gaussian
lines), whose spectrum is known exactly.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from railride import profile as pr
from railride import track as trk
from railride.cli import main


def _fra6_profile(seed, length_m=100_000.0, dx_m=0.25):
    spec = trk.fra_class(6)
    x, zr = trk.synthesise_profile(spec, length_m, dx_m, seed, "right", method="gaussian")
    _, zl = trk.synthesise_profile(spec, length_m, dx_m, seed, "left", method="gaussian")
    return pr.Profile(x, zr, zl, dx_m)


@pytest.fixture(scope="module")
def fra6():
    prof = _fra6_profile(11)
    est = pr.estimate(prof)
    return prof, est, pr.fit_fra(est)


def test_welch_estimate_inside_its_band(fra6):
    """Oracle: the FRA class-6 spectrum the profile was drawn from. The true PSD lies inside
    the 95 % band of the estimate at >= 93 % of the bins (both components pooled, bins from
    4 / segment up to Nyquist, 2 x 4094). Over 60 seeds the pooled coverage was 0.9495 with a
    standard deviation of 0.0037 between seeds, so 93 % is 5.3 standard deviations below:
    false-failure probability < 1e-6 (normal approximation)."""
    _, est, _ = fra6
    spec = trk.fra_class(6)
    keep = est.n_cyc_per_m >= 4 / est.segment_m
    inside = []
    for kind in ("vertical", "cross_level"):
        lo, hi = est.band(kind)
        true = spec.component(kind, est.n_cyc_per_m)
        inside.append(((true >= lo) & (true <= hi))[keep])
    assert np.concatenate(inside).mean() >= 0.93
    assert est.n_segments == 194 and est.dof == pytest.approx(1.8947 * 194, rel=2e-3)


def test_fra_fit_recovers_the_class_parameters(fra6):
    """Oracle: the class-6 parameters. Each of the six fitted parameters lies within 4.3 of
    its standard errors of the true value: false-failure probability 6 x 1.7e-5 = 1e-4 for
    unit-variance normal errors (over 24 seeds the errors had standard deviations 0.72-0.98
    SE and means within 0.26 SE of zero). The closest class is 6."""
    _, _, fit = fra6
    true = dict(trk.fra_class(6).params)
    for key, value in fit.params.items():
        assert abs(value - true[key]) < 4.3 * fit.stderr[key], key
    assert fit.closest_class == 6


def test_spectrum_file_used_by_sweep_matches_fra6(fra6, tmp_path):
    """Oracle: the sweep with fra6 itself. The estimated spectrum file, read by
    track.from_csv, gives the Wb r.m.s. at 300 km/h within 3 % of the sweep with fra6 at the
    car's centre: the estimate's random error per bin is sqrt(2/nu) = 7 %, averaged over the
    ~1000 bins that carry the weighted response (~1 % on the r.m.s. at 2 SE), plus the
    leakage bias of the lowest bins (measured here: -0.6 %; 200 km/h: within 0.2 %)."""
    from railride.datafiles import data_path
    from railride.model import build_model
    from railride.parameters import load_points, load_vehicle
    from railride.ride import ride_grid, ride_sweep

    _, est, fit = fra6
    path = tmp_path / "spectrum.csv"
    pr.spectrum_table(est, fit).to_csv(path, index=False, float_format="%.10g")
    estimated = trk.from_csv(path)
    vehicle = load_vehicle(data_path("vehicles/shinkansen100.csv"))
    model = build_model(vehicle)
    points = {"C": load_points(data_path("vehicles/shinkansen100_points.csv"), vehicle)["C"]}
    v = np.array([300 / 3.6])
    grid = ride_grid(model, v_min_m_s=v[0])
    a = ride_sweep(model, grid, points, trk.fra_class(6), v, ("partial",), "wb_rms")
    b = ride_sweep(model, grid, points, estimated, v, ("partial",), "wb_rms")
    assert b["index"].iloc[0] == pytest.approx(a["index"].iloc[0], rel=0.03)


def test_band_limited_profile_is_fitted_below_its_band_edge():
    """Oracle: the class-6 parameters, for a 50 km profile at 0.25 m synthesised only up to
    n = 1 cycle/m (Nyquist 2 cycle/m: the bins above hold round-off, as in a profile that
    railride simulate wrote). The default band stops below the band edge (16 bins below the first empty
    one, profile.EDGE_BINS), and every parameter
    lies within 4.3 standard errors (false-failure probability 1e-4, as above); a band given
    across the edge is refused naming the first empty bin."""
    spec = trk.fra_class(6)
    rails = [
        trk.synthesise_profile(spec, 50_000.0, 0.25, 4, side, n_band_cyc_per_m=(1e-3, 1.0))
        for side in ("right", "left")
    ]
    prof = pr.Profile(rails[0][0], rails[0][1], rails[1][1], 0.25)
    est = pr.estimate(prof)
    fit = pr.fit_fra(est)
    assert 1.0 - 16 / est.segment_m <= fit.band_cyc_per_m[1] <= 1.0  # EDGE_BINS below the edge
    true = dict(spec.params)
    for key, value in fit.params.items():
        assert abs(value - true[key]) < 4.3 * fit.stderr[key], key
    with pytest.raises(ValueError, match=r"no content at n = 1.00\d+ cycle/m .*band-limited"):
        pr.fit_fra(est, (0.01, 1.5))


def test_cli_track_writes_spectrum_fit_and_figure(tmp_path, capsys):
    """The command reads a profile, writes the spectrum (a --spectrum file), the fit and the
    figure with its data; the spectrum is the library's."""
    prof = _fra6_profile(2, 20_000.0, 0.5)
    src = tmp_path / "rails.csv.gz"
    pr.write_profile(prof, src)
    out, fit, fig = tmp_path / "s.csv", tmp_path / "fit.csv", tmp_path / "s.png"
    argv = ["track", "--profile", str(src), "--out", str(out), "--out-fit", str(fit)]
    assert main([*argv, "--out-figure", str(fig)]) == 0
    table = pd.read_csv(out)
    est = pr.estimate(pr.read_profile(src))
    np.testing.assert_allclose(table["vertical_m2_per_cyc_per_m"], est.vertical, rtol=1e-9)
    assert trk.from_csv(out).n_min_cyc_per_m == pytest.approx(est.n_cyc_per_m[0])
    assert set(pd.read_csv(fit)["parameter"]) >= {"Av_m2_cyc_per_m", "Ac_m2_cyc_per_m"}
    assert fig.is_file() and (tmp_path / "s.csv").is_file()
    assert "closest FRA class" in capsys.readouterr().err


def _lines(n=200, dx=0.5):
    return ["x_m,z_right_m,z_left_m"] + [f"{k * dx:.10g},0.001,0.002" for k in range(n)]


def _edit(lines, row, col, value):
    cells = lines[row].split(",")
    cells[col] = value
    return lines[:row] + [",".join(cells)] + lines[row + 1 :]


BAD = {
    "missing_file": (None, r"'nofile.csv'.*no such file"),
    "empty": ("", r"'bad.csv'.*empty"),
    "no_left": ("x_m,z_right_m\n0,1\n", r"'bad.csv'.*no column\(s\) \['z_left_m'\]"),
    "header_only": ("x_m,z_right_m,z_left_m\n", r"'bad.csv'.*header but no rows"),
    "duplicate": (
        "x_m,z_right_m,z_left_m,z_left_m\n0,1,1,1\n",
        r"column 'z_left_m'.*more than once",
    ),
    "text": (
        "\n".join(_edit(_lines(), 8, 1, "a")),
        r"column 'z_right_m', row 8.*'a' is not a number",
    ),
    "empty_cell": ("\n".join(_edit(_lines(), 9, 2, "")), r"column 'z_left_m', row 9.*empty or NaN"),
    "inf": ("\n".join(_edit(_lines(), 10, 2, "-inf")), r"column 'z_left_m', row 10.*not finite"),
    "backwards": (
        "\n".join(_edit(_lines(), 20, 0, "1")),
        r"column 'x_m', row 20.*strictly increasing",
    ),
    "gap": ("\n".join(_lines()[:50] + _lines()[60:]), r"column 'x_m', row 50.*a gap of 5.5 m"),
    "jitter": ("\n".join(_edit(_lines(), 30, 0, "14.52")), r"column 'x_m', row 30.*a step of"),
    "short": ("\n".join(_lines(40)), r"column 'x_m'.*40 rows.*at least 64"),
    "coarse": ("\n".join(_lines(100, 10.0)), r"column 'x_m'.*spacing 10 m is above 5 m"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_profiles_name_file_column_row(tmp_path, monkeypatch, case):
    """Every bad profile is refused naming the file (and column and row where there is one)."""
    monkeypatch.chdir(tmp_path)
    text, pattern = BAD[case]
    name = "nofile.csv" if text is None else "bad.csv"
    if text is not None:
        (tmp_path / name).write_text(text + ("\n" if text else ""))
    with pytest.raises(ValueError, match=pattern):
        pr.read_profile(name)


def test_bad_segment_and_band():
    """Arguments: a segment outside 16 samples .. the profile; a fit band without 12 bins."""
    prof = _fra6_profile(1, 2000.0, 0.5)
    with pytest.raises(ValueError, match=r"segment_m = 4.0: expected 16 to 4000 samples"):
        pr.estimate(prof, 4.0)
    with pytest.raises(ValueError, match=r"bins to fit, at least 12"):
        pr.fit_fra(pr.estimate(prof, 256.0), (0.5, 0.52))

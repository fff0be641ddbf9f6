"""Runs over a given profile (railride.simulate_profile, railride simulate --profile).

Oracles: the run over the profile that run_track synthesised (it must reproduce run_track to
round-off: the same recursion over the same piecewise-linear inputs), an independent
assembly of the inputs (np.interp at every contact position, then simulate.simulate_inputs),
and the periodic steady state as the limit of a start from rest.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from conftest import VEHICLE_CSV
from railride import budget, simulate
from railride import track as trk
from railride.cli import main
from railride.profile import Profile, read_profile, write_profile
from railride.simulate_profile import (
    profile_of_run,
    profile_sample_rate,
    run_profile,
)

SPECTRUM = trk.fra_class(6)
#: Round-off bound, relative to the record's largest value: the two computations run the same
#: recursion; their only difference is fs computed as v / dx (one ulp), ~1e-15 measured.
ROUNDOFF = 1e-12


def _pick(points, names=("A", "C", "F")):
    return {k: points[k] for k in names}


def _random_profile(length_m, dx_m, seed):
    x, zr = trk.synthesise_profile(SPECTRUM, length_m, dx_m, seed, "right", method="gaussian")
    _, zl = trk.synthesise_profile(SPECTRUM, length_m, dx_m, seed, "left", method="gaussian")
    return Profile(x, zr, zl, dx_m, "rails.csv")


def _by_interp(model, prof, v, pts, fs, start):
    """Independent formulation: np.interp of each rail at every contact position x_w - x_min +
    v t, then simulate.simulate_inputs; from rest the transient is dropped by the caller."""
    xw = np.asarray(model.vehicle.wheelset_x, float)
    off = xw - xw.min()
    n_total = int(np.floor(((prof.x_m.size - 1) * prof.dx_m - off.max()) * fs / v + 1e-9)) + 1
    s = np.arange(n_total) * v / fs
    u = np.empty((n_total, 2 * off.size))
    for side, z in enumerate((prof.z_right_m, prof.z_left_m)):
        for w, o in enumerate(off):
            u[:, 2 * w + side] = np.interp(s + o, prof.x_m - prof.x_m[0], z)
    rows = simulate.acceleration_rows(
        model, np.array([model.body_vector(p.x_m, p.y_m) for p in pts.values()])
    )
    return simulate.simulate_inputs(model, u, fs, rows, start=start)


def test_run_over_the_synthesised_profile_reproduces_run_track(flexible, points):
    """Oracle: run_track itself (seed 3, 300 km/h, 60 s): the profile it kept, run
    periodically, gives the same record to round-off; the sample rate, spacing and offsets
    are the same."""
    pts = _pick(points)
    v = 300 / 3.6
    run = simulate.run_track(flexible, SPECTRUM, v, pts, record_s=60.0, seed=3, keep_profiles=True)
    again = run_profile(flexible, profile_of_run(run), v, pts, start="periodic")
    assert again.fs_hz == pytest.approx(run.fs_hz, rel=1e-14)
    np.testing.assert_array_equal(again.offsets, run.offsets)
    assert again.n_samples == run.n_samples and again.integer_offsets
    scale = np.max(np.abs(run.values))
    assert np.max(np.abs(again.values - run.values)) <= ROUNDOFF * scale


def test_roll_over_the_synthesised_profile_reproduces_run_track(flexible, points):
    """Oracle: run_track's roll record (seed 4, 250 km/h, 30 s, cross-sections at C and F)."""
    pts = _pick(points, ("C", "F"))
    v = 250 / 3.6
    kw = dict(record_s=30.0, seed=4, quantity="roll", keep_profiles=True)
    run = simulate.run_track(flexible, SPECTRUM, v, pts, **kw)
    again = run_profile(flexible, profile_of_run(run), v, pts, quantity="roll", start="periodic")
    assert again.quantity == "roll" and again.frame().columns[-1] == "roll_accel_rad_s2"
    scale = np.max(np.abs(run.values))
    assert np.max(np.abs(again.values - run.values)) <= ROUNDOFF * scale


def test_from_rest_agrees_with_the_periodic_run_after_the_transient(flexible, points):
    """Oracle: the periodic steady state. The rest run's sample k is the periodic run's
    sample k + n_discard; after transient_s (40.2 s) the slowest mode's initial condition has
    decayed by 1e-6. That initial condition (the periodic state at t = 0, and the rails'
    level under the wheels switched on at once) is at most a few times the record's largest
    value: 1e-5 of it bounds the difference (measured: 8e-8)."""
    pts = _pick(points)
    v = 300 / 3.6
    run = simulate.run_track(flexible, SPECTRUM, v, pts, record_s=60.0, seed=3, keep_profiles=True)
    rest = run_profile(flexible, profile_of_run(run), v, pts, start="rest")
    n_discard = round(rest.discarded_s * rest.fs_hz)
    assert rest.discarded_s == pytest.approx(simulate.transient_s(flexible), abs=1 / rest.fs_hz)
    # the leading wheelset reaches the last sample: N - 1 - 96 steps (20 m at 0.2083 m) + 1
    assert rest.n_samples + n_discard == run.n_samples - 96
    part = run.values[n_discard : n_discard + rest.n_samples]
    assert np.max(np.abs(rest.values - part)) <= 1e-5 * np.max(np.abs(run.values))


@pytest.mark.parametrize(
    "dx_m,v_kmh,j,integer",
    [(0.5, 100.0, 8, True), (0.25, 300.0, 2, True), (0.3, 300.0, 2, False)],
)
def test_inputs_are_the_linear_interpolant_at_every_contact(
    flexible, points, dx_m, v_kmh, j, integer
):
    """Oracle: np.interp at every contact position + simulate_inputs from rest (independent of
    run_profile's index arithmetic), for j = 8 and 2 time steps per profile sample and for
    offsets that are not whole steps (0.3 m: 2.5 m is 16.67 steps of 0.15 m)."""
    pts = _pick(points, ("A", "F"))
    prof = _random_profile(5000.0, dx_m, 5)
    v = v_kmh / 3.6
    fs, jj, _, whole = profile_sample_rate(flexible, v, dx_m, 400.0)
    assert (jj, whole) == (j, integer) and fs == pytest.approx(j * v / dx_m)
    run = run_profile(flexible, prof, v, pts)
    assert run.integer_offsets is integer and run.spectrum == "profile rails.csv"
    want = _by_interp(flexible, prof, v, pts, fs, "rest")
    n_discard = round(run.discarded_s * fs)
    assert want.shape[0] == run.n_samples + n_discard
    scale = np.max(np.abs(want))
    assert np.max(np.abs(run.values - want[n_discard:])) <= ROUNDOFF * scale


def test_cli_simulate_profile_reproduces_the_synthesised_run(tmp_path, capsys):
    """Oracle: railride simulate's own run. --out-profile writes the rails it drove over
    (17 digits); simulate --profile --start periodic over that file gives the same record
    (both written with 10 significant digits: equal to 1e-9 of the largest value, the
    printing precision) and the same N_MVZ as simulate's summary (to its 10 printed digits)."""
    common = ["--vehicle", str(VEHICLE_CSV), "--speed-kmh", "300", "--points", "A;C"]
    a, rails, s1 = tmp_path / "a.csv.gz", tmp_path / "rails.csv.gz", tmp_path / "s1.csv"
    argv = ["simulate", *common, "--duration-s", "30", "--seed", "2", "--out", str(a)]
    assert main([*argv, "--out-profile", str(rails), "--summary", str(s1)]) == 0
    b, s2 = tmp_path / "b.csv.gz", tmp_path / "s2.csv"
    argv = ["simulate", *common, "--profile", str(rails), "--start", "periodic", "--out", str(b)]
    assert main([*argv, "--summary", str(s2)]) == 0
    assert "start periodic" in capsys.readouterr().err
    ra, rb = pd.read_csv(a), pd.read_csv(b)
    assert len(ra) == len(rb) == 2 * 12000
    scale = ra["accel_m_s2"].abs().max()
    assert (ra["accel_m_s2"] - rb["accel_m_s2"]).abs().max() <= 1e-9 * scale
    assert set(rb["spectrum"]) == {"profile rails.csv.gz"} and set(rb["coherence"]) == {"measured"}
    t1, t2 = pd.read_csv(s1), pd.read_csv(s2)
    want = t1[t1.metric == "n_mvz"].set_index("point")["time_domain"]
    got = t2[t2.quantity == "N_MVZ"].set_index("point")["value"]
    np.testing.assert_allclose(got[want.index], want, rtol=1e-9)
    prof = read_profile(rails)
    assert prof.dx_m == pytest.approx(300 / 3.6 / 400, rel=1e-14)


# ----------------------------------------------------------------------------- bad input
def test_bad_profile_runs_are_refused_with_their_sizes(flexible, points, tmp_path, capsys):
    """A profile too short for the car + transient + one block (the length it needs), a record
    above the memory limit (its estimate), not a Profile, a bad start and quantity; --profile with
    --duration-s; a bad profile file is named by file, column and row through the command."""
    pts = _pick(points, ("C",))
    short = _random_profile(2000.0, 0.25, 1)
    with pytest.raises(
        ValueError, match=r"profile rails.csv: 2000 m is too short .* need 3785.12 m"
    ):
        run_profile(flexible, short, 300 / 3.6, pts)
    slow = _random_profile(20_000.0, 0.5, 1)  # 1 km/h: 72,000 s at 400 Hz, 2 points
    # run_estimate: 8 B x 2 points + 64 B per sample of 2.88e7 samples = 2.3 GB > 2 GB
    assert simulate.run_estimate(72_000 * 400, 0, 2, 4, True)[0] > budget.max_memory_bytes()
    with pytest.raises(
        budget.ResourceError,
        match=r"at v_m_s = 0.277778: needs about 2.\d GB .*samples x 2 point\(s\) at fs = 400 Hz",
    ):
        run_profile(flexible, slow, 1 / 3.6, _pick(points, ("A", "C")))
    with pytest.raises(TypeError, match=r"profile = ndarray: expected a railride.profile.Profile"):
        run_profile(flexible, np.zeros(10), 80.0, pts)
    with pytest.raises(ValueError, match=r"start = 'cold'"):
        run_profile(flexible, short, 80.0, pts, start="cold")
    with pytest.raises(ValueError, match=r"quantity = 'lateral'"):
        run_profile(flexible, short, 80.0, pts, quantity="lateral")
    with pytest.raises(ValueError, match=r"v_m_s"):
        run_profile(flexible, short, -1.0, pts)

    path = tmp_path / "rails.csv"
    write_profile(short, path)
    common = ["simulate", "--vehicle", str(VEHICLE_CSV), "--speed-kmh", "300", "--points", "C"]
    assert main([*common, "--profile", str(path), "--duration-s", "10"]) == 2
    assert "--profile with --track-km / --duration-s" in capsys.readouterr().err
    assert main([*common, "--profile", str(path), "--out-profile", str(tmp_path / "o.csv")]) == 2
    assert "--profile with --out-profile" in capsys.readouterr().err
    assert not (tmp_path / "o.csv").exists()
    lines = path.read_text().splitlines()
    lines[7] = lines[7].split(",")[0] + ",x,0"
    path.write_text("\n".join(lines) + "\n")
    assert main([*common, "--profile", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"'{path}', column 'z_right_m', row 7" in err and "'x' is not a number" in err

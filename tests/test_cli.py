"""Command line. Oracles: the library called directly (same numbers), and the documented errors."""

import numpy as np
import pandas as pd
import pytest

from conftest import VEHICLE_CSV
from railride.cli import main
from railride.frf import modes
from railride.model import build_model


def test_modes_prints_all_twenty_named(capsys, flexible, tmp_path):
    out_csv = tmp_path / "modes.csv"
    assert main(["modes", "--vehicle", str(VEHICLE_CSV), "--out", str(out_csv)]) == 0
    text = capsys.readouterr().out
    assert "20 modes" in text
    for name in (
        "car-body 1st bending",
        "car-body 2nd bending",
        "car-body 1st torsion",
        "bogie pitch",
        "wheelset roll",
    ):
        assert name in text
    table = pd.read_csv(out_csv)
    np.testing.assert_allclose(table.f_undamped_hz, modes(flexible).f_undamped_hz, rtol=1e-9)


def test_modes_rigid(capsys):
    assert main(["modes", "--vehicle", str(VEHICLE_CSV), "--rigid"]) == 0
    assert "17 modes, rigid" in capsys.readouterr().out


def _fra6_by_hand(n):
    # FRA class 6 written out (Eqs. 30-31): profile 4.5e-5 and cross-level 3.4e-5 in^2 cycle/ft
    # (0.0254^2/0.3048 m^2 cycle/m each), breaks 0.0233 and 0.1312 cycle/m; the cross-level is
    # the full rail difference, so the PSD of Zc = (Zr - Zl)/2 is a quarter of it.
    si, p1, p2 = 0.0254**2 / 0.3048, 0.0233, 0.1312
    sv = 4.5e-5 * si * p2**2 * (n**2 + p1**2) / (n**4 * (n**2 + p2**2))
    sc = 3.4e-5 * si * p2**2 / ((n**2 + p1**2) * (n**2 + p2**2)) / 4
    return sv, sc


def test_psd_writes_the_quasi_static_psd(tmp_path, capsys, vehicle):
    # Oracle: at low frequency the vehicle follows the track. The static response to any rail
    # profile is stress-free: wheelsets on the rails, each bogie on the line through its two
    # wheelsets, the car body on the line through the two bogie centres (no spring, hence no
    # damper, is stretched), so on the centre line (y = 0, no roll or torsion)
    #   w(x) = a (Z1 + Z2)/2 + (1 - a) (Z3 + Z4)/2,  a = (x - Lr)/(Lf - Lr),
    # with Z_i = e^{-j w tau_i} Z the rail seen with the delays tau_i = (x_1 - x_i)/v, and the
    # acceleration PSD is w^4 |H|^2 S_common(f/v)/v, S_common = (Sv + Sc)/2 for uncorrelated
    # rails, FRA class 6 written out above. Being stress-free, the first correction is of
    # second order, ~2 (f/f_1)^2 per mode (f_1 = 1.67 Hz, the lowest mode): 20 (f/f_1)^2 bounds
    # it over the 20 modes; measured 1e-5 at 5 mHz. A factor 2 anywhere (PSD, spectrum, speed,
    # units) fails.
    out = tmp_path / "psd.csv"
    f_lo, f_hi, v_kmh = 0.004, 0.005, 300.0
    assert (
        main(
            [
                "psd",
                "--vehicle",
                str(VEHICLE_CSV),
                "--points",
                "A;E;20,1.2",
                "--speed-kmh",
                str(v_kmh),
                "--coherence",
                "uncorrelated",
                "--f-min",
                str(f_lo),
                "--f-max",
                str(f_hi),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    table = pd.read_csv(out)
    assert list(table.columns) == [
        "v_kmh",
        "coherence",
        "body",
        "point",
        "x_m",
        "y_m",
        "f_hz",
        "psd_m2_s4_per_hz",
    ]
    assert set(table.point) == {"A", "E", "(20,1.2)"}
    assert set(table.coherence) == {"uncorrelated"} and set(table.body) == {"flexible"}
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write leaves no temporary file
    v = v_kmh / 3.6
    xw = np.array(vehicle.wheelset_x)
    f_1 = modes(build_model(vehicle)).f_undamped_hz.min()
    assert f_1 == pytest.approx(1.667, abs=1e-3)
    for name, x in (("A", vehicle.Lc), ("E", vehicle.L)):
        rows = table[table.point == name]
        assert (rows.x_m == x).all() and (rows.y_m == 0.0).all()
        f = rows.f_hz.to_numpy()
        assert f.min() >= f_lo and f.max() <= f_hi and f.size >= 8
        w = 2 * np.pi * f
        z = np.exp(-1j * w[:, None] * (xw.max() - xw)[None, :] / v)
        a = (x - vehicle.Lr) / (vehicle.Lf - vehicle.Lr)
        h = a * (z[:, 0] + z[:, 1]) / 2 + (1 - a) * (z[:, 2] + z[:, 3]) / 2
        sv, sc = _fra6_by_hand(f / v)
        expected = w**4 * np.abs(h) ** 2 * (sv + sc) / 2 / v
        np.testing.assert_allclose(rows.psd_m2_s4_per_hz, expected, rtol=20 * (f_hi / f_1) ** 2)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--points", "Z"], "--points item 'Z'"),
        (["--points", "30,0"], "x = 30 m"),
        (["--speed-kmh", "-5"], "--speed-kmh = -5"),
        (["--spectrum", "fra9"], "fra9"),
    ],
)
def test_psd_bad_arguments(args, message, capsys):
    assert main(["psd", "--vehicle", str(VEHICLE_CSV), *args]) == 2
    assert message in capsys.readouterr().err


def test_bad_vehicle_file(tmp_path, capsys):
    bad = tmp_path / "v.csv"
    bad.write_text("symbol,value,unit\nmc,-1,kg\n")
    assert main(["modes", "--vehicle", str(bad)]) == 2
    assert str(bad) in capsys.readouterr().err


def test_sweep_equals_the_library(tmp_path, capsys, flexible, points):
    # Oracle: ride_sweep called directly on the same grid (same numbers to CSV precision 1e-10).
    from railride import track
    from railride.ride import ride_grid, ride_sweep

    out = tmp_path / "sweep.csv"
    assert (
        main(
            [
                "sweep",
                "--vehicle",
                str(VEHICLE_CSV),
                "--points",
                "E;F;20,1.2",
                "--speeds-kmh",
                "180:300:60",
                "--coherence",
                "partial, correlated",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    err = capsys.readouterr().err
    assert "# partial F: highest wb_rms" in err
    table = pd.read_csv(out)
    assert list(table.columns) == [
        "body",
        "spectrum",
        "coherence",
        "point",
        "x_m",
        "y_m",
        "v_m_s",
        "v_kmh",
        "index",
        "definition",
        "unit",
    ]
    np.testing.assert_allclose(sorted(set(table.v_kmh)), [180.0, 240.0, 300.0])
    # the labels say what was computed (a mutant writing "rigid" for the flexible car survived)
    assert (table.body == "flexible").all() and (table.spectrum == "fra6").all()
    speeds = np.array([180.0, 240.0, 300.0]) / 3.6
    ref = ride_sweep(
        flexible,
        ride_grid(flexible, v_min_m_s=speeds.min()),
        {k: points[k] for k in "EF"},
        track.fra_class(6),
        speeds,
        ("partial", "correlated"),
        "wb_rms",
    )
    mine = table[table.point.isin(["E", "F"])].reset_index(drop=True)
    np.testing.assert_allclose(mine["index"], ref["index"], rtol=1e-9)
    # the x,y point is the floor point at x = 20 m, y = 1.2 m
    from railride.parameters import FloorPoint

    xy = ride_sweep(
        flexible,
        ride_grid(flexible, v_min_m_s=speeds.min()),
        {"p": FloorPoint("p", 20.0, 1.2)},
        track.fra_class(6),
        speeds,
        ("partial", "correlated"),
        "wb_rms",
    )
    mine = table[table.point == "(20,1.2)"].reset_index(drop=True)
    assert (mine.x_m == 20.0).all() and (mine.y_m == 1.2).all()
    np.testing.assert_allclose(mine["index"], xy["index"], rtol=1e-9)
    assert not list(tmp_path.glob(".*.tmp"))


@pytest.mark.parametrize(
    "args, message",
    [
        (["--speeds-kmh", "300:90:1"], "--speeds-kmh = '300:90:1'"),
        (["--speeds-kmh", "0,100"], "0 < v <= 600 km/h"),
        (["--speeds-kmh", "20:400:0.001"], "at most 100000 speeds"),
        (["--coherence", "perfect"], "--coherence = 'perfect'"),
        (["--speeds-kmh", "0.01,100"], "v_min_m_s = 0.0027"),
        (["--definition", "rms"], "--definition = 'rms'"),
    ],
)
def test_sweep_bad_arguments(args, message, capsys):
    assert main(["sweep", "--vehicle", str(VEHICLE_CSV), *args]) == 2
    assert message in capsys.readouterr().err


def test_psd_rms_at_low_speed_matches_a_uniform_reference(capsys, flexible, tmp_path):
    # Oracle: trapezoid rule on 2^18 + 1 uniform points over 4-20 Hz (step 6.1e-5 Hz; ~1e-8 at
    # this speed, tests/test_ride.py). At 10.8 km/h (3 m/s) the wheelset delays oscillate with a
    # period of 0.15 Hz: the default 0.5 Hz panels are 1.3e-4 off in r.m.s., the speed-aware grid
    # agrees; 6 printed digits -> rtol 1e-5.
    from railride import track
    from railride.grid import uniform_grid
    from railride.response import output_psd, wheel_transfer

    assert (
        main(
            [
                "psd",
                "--vehicle",
                str(VEHICLE_CSV),
                "--points",
                "24.5,0",
                "--speed-kmh",
                "10.8",
                "--f-min",
                "4",
                "--f-max",
                "20",
                "--out",
                str(tmp_path / "psd.csv"),
            ]
        )
        == 0
    )
    err = capsys.readouterr().err
    printed = float(err.split("r.m.s. ")[1].split()[0])
    g = uniform_grid(4.0, 20.0, 2**18 + 1)
    wt = wheel_transfer(flexible, g.f_hz, {"E": flexible.body_vector(24.5, 0.0)})
    ref = np.sqrt(g.integrate(output_psd(wt, track.fra_class(6), 3.0, "partial")[:, 0]))
    assert printed == pytest.approx(ref, rel=1e-5)


def test_set_overrides_a_parameter(capsys, vehicle, tmp_path):
    # Oracle: the modes of a model built from the changed vehicle directly.
    from railride.model import build_model
    from railride.parameters import with_overrides

    assert (
        main(
            [
                "modes",
                "--vehicle",
                str(VEHICLE_CSV),
                "--set",
                "bending1.f_hz=9.22",
                "--set",
                "ks = 1.5e6",
                "--out",
                str(tmp_path / "modes.csv"),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    expected = modes(build_model(with_overrides(vehicle, {"bending1.f_hz": 9.22, "ks": 1.5e6})))
    row = expected[expected.name == "car-body 1st bending"].iloc[0]
    assert f"{row.f_undamped_hz:9.3f}" in text
    assert main(["modes", "--vehicle", str(VEHICLE_CSV), "--set", "ks"]) == 2
    assert "--set 'ks': expected NAME=VALUE" in capsys.readouterr().err
    for extra in (
        ["--rigid", "--set", "bending1.f_hz=9.22"],
        ["--n-bending", "1", "--set", "bending2.zeta=0.01"],
    ):
        assert main(["modes", "--vehicle", str(VEHICLE_CSV), *extra]) == 2
        assert "would have no effect" in capsys.readouterr().err


def test_atomic_write_leaves_special_files_alone(tmp_path):
    # Oracle: the file type after writing; a FIFO (like /dev/null) must stay a FIFO.
    import os
    import stat
    import threading

    from railride.cli import write_csv_atomic

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()))
    reader.start()
    write_csv_atomic(pd.DataFrame({"a": [1.5]}), fifo)
    reader.join(timeout=600)  # a hang guard only (the write takes ms)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert got == ["a\n1.5\n"]


def test_roll_psd_vanishes_on_correlated_rails(tmp_path, capsys):
    # Oracle: symmetry. With identical rails (coherence "correlated") the input has no
    # cross-level, and the car is symmetric about its centre line, so its roll is zero: the
    # roll PSD is round-off (< 1e-12 of the roll PSD with the partial model). A mutant that
    # sent --quantity roll down the vertical branch ("roll" <= "vertical") survived.
    out = tmp_path / "roll.csv"
    psd = {}
    for coherence in ("correlated", "partial"):
        args = ["psd", "--vehicle", str(VEHICLE_CSV), "--rigid", "--quantity", "roll"]
        args += ["--points", "E", "--coherence", coherence, "--f-max", "20", "--out", str(out)]
        assert main(args) == 0
        table = pd.read_csv(out)
        assert "psd_m2_s4_per_hz" not in table.columns
        psd[coherence] = table["psd_rad2_s4_per_hz"].to_numpy()
    assert "rad/s^2" in capsys.readouterr().err
    assert psd["partial"].max() > 0
    assert np.max(np.abs(psd["correlated"])) <= 1e-12 * psd["partial"].max()


def test_tables_on_stdout_have_no_index_column(capsys):
    # Oracle: the documented columns (docs/conventions.md) start the header; pandas' index
    # would add an unnamed first column (two mutants writing it survived).
    main(["psd", "--vehicle", str(VEHICLE_CSV), "--rigid", "--points", "E", "--f-max", "5"])
    captured = capsys.readouterr()
    assert captured.out.startswith("v_kmh,coherence,body,point,x_m,y_m,f_hz,")
    assert "# E: r.m.s. " in captured.err and " (m/s^2) over " in captured.err  # vertical units
    main(
        ["sweep", "--vehicle", str(VEHICLE_CSV), "--rigid", "--points", "E"]
        + ["--speeds-kmh", "300"]
    )
    assert capsys.readouterr().out.startswith("body,spectrum,coherence,point,x_m,y_m,")


def test_vehicle_defaults_to_the_packaged_car(capsys, tmp_path):
    # Oracle: the same command with --vehicle naming the packaged file (railride data) gives the
    # same table, to the last digit written.
    from railride.datafiles import DEFAULT_VEHICLE, data_path

    args = ["sweep", "--points", "F", "--speeds-kmh", "300"]
    assert main(args + ["--out", str(tmp_path / "default.csv")]) == 0
    named = ["--vehicle", str(data_path(DEFAULT_VEHICLE)), "--out", str(tmp_path / "named.csv")]
    assert main(args + named) == 0
    capsys.readouterr()
    assert (tmp_path / "default.csv").read_text() == (tmp_path / "named.csv").read_text()


def test_coherence_takes_a_list_in_psd_as_in_sweep(capsys, tmp_path):
    # Oracle: psd with two models is the two one-model runs stacked (same grid, same rows).
    base = ["psd", "--vehicle", str(VEHICLE_CSV), "--rigid", "--points", "E", "--f-max", "5"]
    tables = {}
    for coherence in ("partial", "correlated", "partial,correlated"):
        out = tmp_path / f"{coherence}.csv"
        assert main(base + ["--coherence", coherence, "--out", str(out)]) == 0
        tables[coherence] = pd.read_csv(out)
    both = pd.concat([tables["partial"], tables["correlated"]], ignore_index=True)
    pd.testing.assert_frame_equal(tables["partial,correlated"], both)
    assert "# partial E: r.m.s." in capsys.readouterr().err


def test_simulate_refuses_two_coherence_models(capsys):
    args = ["simulate", "--coherence", "partial,correlated", "--duration-s", "1"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "--coherence = partial,correlated" in err and "one coherence model" in err


def test_modes_csv_is_still_read_as_out(capsys, tmp_path):
    # --csv was modes' name for --out before 0.2.0 (hidden from the help, kept for scripts)
    assert main(["modes", "--rigid", "--csv", str(tmp_path / "m.csv")]) == 0
    assert len(pd.read_csv(tmp_path / "m.csv")) == 17
    capsys.readouterr()
    assert main(["modes", "--help"]) == 0
    assert "--csv" not in capsys.readouterr().out


def test_top_level_help_is_plain_text(capsys):
    # the module docstring is reStructuredText; the help shows none of its markup
    assert main(["--help"]) == 0
    text = capsys.readouterr().out
    assert "``" not in text and ":mod:" not in text and "railride <command> --help" in text


def test_the_parsers_definition_names_are_the_libraries():
    """Oracle: railride.ride.DEFINITIONS itself (the parser lists its keys without importing
    railride.ride, to start fast)."""
    from railride import _cli_options
    from railride.ride import DEFINITIONS

    assert _cli_options.DEFINITION_NAMES == tuple(sorted(DEFINITIONS))

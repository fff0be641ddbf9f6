"""Bad input files (vehicle, modes, points, spectrum): refused, and the message names the source.

Oracle: the documented contract of railride.parameters and railride.track.from_csv: each bad
file raises ParameterError (vehicle, modes, points) or ValueError (spectrum) whose message
names the offending file, the row (or line) and column or parameter, and the value found; the
ranges are PARAMETER_SPEC / MODE_SPEC. Each case changes one thing in a copy of the shipped
files, so the shipped data are the control (they load).
"""

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from conftest import DATA, POINTS_CSV, VEHICLE_CSV
from railride import track
from railride.parameters import (
    MODE_SPEC,
    PARAMETER_SPEC,
    ParameterError,
    load_modes,
    load_points,
    load_vehicle,
)

MODES_CSV = DATA / "vehicles" / "shinkansen100_modes.csv"
EXAMPLE_SPECTRUM = DATA / "track" / "example_user_spectrum.csv"


def _vehicle(tmp_path, changes=None, drop=(), name="car.csv", modes=True):
    """A copy of the shipped vehicle with some values changed; its modes file beside it."""
    table = pd.read_csv(VEHICLE_CSV, dtype=str, keep_default_na=False)
    for symbol, value in (changes or {}).items():
        table.loc[table.symbol == symbol, "value"] = value
    table = table[~table.symbol.isin(drop)]
    path = tmp_path / name
    table.to_csv(path, index=False)
    if modes:
        (tmp_path / f"{path.stem}_modes.csv").write_text(MODES_CSV.read_text())
    return path


def _modes(tmp_path, text):
    path = tmp_path / "m.csv"
    path.write_text(text)
    return path


MODES = "kind,order,f_hz,zeta\nbending,1,9.84,0.012\nbending,2,15.12,0.003\ntorsion,1,13.42,0.011\n"


# ------------------------------------------------------------------ vehicle file: magnitudes
# (changes, words the message must contain besides the file name)
VEHICLE_CASES = {
    "mc 1e30": ({"mc": "1e30"}, ["'mc'", "1e+30", "1000 <= mc <= 200000 kg", "plausibility=False"]),
    "mc 1e-30": ({"mc": "1e-30"}, ["'mc'", "1e-30", "1000 <= mc"]),
    "ks 1e30": ({"ks": "1e30"}, ["'ks'", "1e+30", "<= 1e+08 N/m"]),
    "khz 1e-3": ({"khz": "1e-3"}, ["'khz'", "0.001", "1e+07 <= khz"]),
    "khz in kN/mm": ({"khz": "752"}, ["'khz'", "752", "kN/mm unconverted"]),
    "lateral arm 1e6 m": ({"bs": "1e6"}, ["'bs'", "1000000.0", "0.3 <= bs <= 2 m"]),
    "spring arm wider than the body": ({"bs": "1.8"}, ["'bs'", "1.8", "<= width/2 = 1.69 m"]),
    "arm within the range, body too narrow": ({"width": "2.0"}, ["'bs'", "1.1", "width/2 = 1 m"]),
    "front wheelset beyond the body end": (
        {"Lf": "23.5"},
        ["'Lw'", "1.25", "Lf + Lw = 24.75 m", "front end"],
    ),
    "rear wheelset beyond the body end": (
        {"Lr": "1.0"},
        ["'Lw'", "1.25", "Lr - Lw = -0.25 m", "rear end"],
    ),
    "pitch inertia above what the mass allows": ({"Jcy": "5e6"}, ["'Jcy'", "5000000.0", "max(Lc, L - Lc)^2"]),
    "body width 50 m": ({"width": "50"}, ["'width'", "50.0", "1.5 <= width <= 4 m"]),
    "body width nan": ({"width": "nan"}, ["'width'", "'nan'", "finite"]),
    "length 1e3 m": ({"L": "1e3"}, ["'L'", "1000.0", "3 <= L <= 50 m"]),
    "modal mass ratio 1e-9": ({"bending_mass_ratio": "1e-9"}, ["'bending_mass_ratio'", "1e-09"]),
    "damping 1e9": ({"cs": "1e9"}, ["'cs'", "1000000000.0", "cs <= 1e+06 N s/m"]),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(VEHICLE_CASES))
def test_implausible_or_impossible_vehicle_is_refused(tmp_path, case):
    changes, words = VEHICLE_CASES[case]
    path = _vehicle(tmp_path, changes)
    with pytest.raises(ParameterError) as err:
        load_vehicle(path)
    message = str(err.value)
    for word in [str(path), *words]:
        assert word in message, (word, message)


def test_every_range_has_unit_reason_and_contains_the_paper_car(vehicle):
    # Oracle: the shipped car (Table 2) is a plausible vehicle, so it lies inside every range.
    for name, spec in PARAMETER_SPEC.items():
        assert spec.unit and spec.reason and spec.lo <= spec.hi, name
        assert spec.lo <= getattr(vehicle, name) <= spec.hi, name
    for m in vehicle.modes:
        assert MODE_SPEC["f_hz"].lo <= m.f_hz <= MODE_SPEC["f_hz"].hi
        assert MODE_SPEC["zeta"].lo <= m.zeta <= MODE_SPEC["zeta"].hi


def test_opt_out_accepts_a_scaled_model_but_not_the_impossible(tmp_path):
    # A 1:4 roller-rig model: masses 1/64, lengths 1/4 (implausible for a rail vehicle).
    scale = {"mc": "264", "mb": "40", "mw": "23.6", "width": "0.845"}
    scale.update({"bs": "0.275", "bp": "0.275", "bw": "0.179", "Lw": "0.3125"})
    scale.update({"L": "6.125", "Lc": "3.0625", "Lf": "5.25", "Lr": "0.875", "Jcy": "5e2"})
    path = _vehicle(tmp_path, scale)
    with pytest.raises(ParameterError, match="plausible range"):
        load_vehicle(path)
    v = load_vehicle(path, plausibility=False)
    assert v.mc == 264.0 and not v.plausibility
    impossible = _vehicle(tmp_path, {"mc": "-1"}, name="neg.csv")
    with pytest.raises(ParameterError, match=r"'mc'.*-1.*> 0 kg"):
        load_vehicle(impossible, plausibility=False)


def test_vehicle_file_without_a_width_row_names_the_row(tmp_path):
    path = _vehicle(tmp_path, drop=("width",))
    with pytest.raises(
        ParameterError, match=r"missing parameter row\(s\) \['width'\].*width,<value>,m"
    ):
        load_vehicle(path)


@pytest.mark.parametrize(
    "content, words",
    [("", ["empty file", "symbol"]), ("symbol;value;unit\nmc;1;kg\n", ["missing column"])],
)
def test_unreadable_vehicle_file(tmp_path, content, words):
    path = tmp_path / "v.csv"
    path.write_text(content)
    with pytest.raises(ParameterError) as err:
        load_vehicle(path)
    assert str(path) in str(err.value) and all(w in str(err.value) for w in words)


def test_vehicle_table_rows_read_as_a_csv_reader_reads_them(tmp_path):
    # Oracle: the shipped table, rewritten with a byte-order mark, blank lines and spaces after
    # the commas, reads to the same vehicle; a row with a field too many is refused naming
    # its row, one with a field too few has an empty unit (refused as a wrong unit).
    lines = VEHICLE_CSV.read_text().splitlines()
    path = tmp_path / "v.csv"
    path.write_text("\ufeff" + "\n\n".join(x.replace(",", ", ") for x in lines) + "\n", "utf-8")
    read = dataclasses.replace(load_vehicle(path, rigid=True), source=str(VEHICLE_CSV))
    assert read == load_vehicle(VEHICLE_CSV, rigid=True)
    mc = next(i for i, x in enumerate(lines) if x.startswith("mc,"))
    for change, pattern in (
        (lambda x: x + ",extra", rf"row {mc + 1} has \d+ fields, the header \d+"),
        (lambda x: "mc,16900", r"'mc'.*unit.*'kg' \(SI\)"),
    ):
        path.write_text("\n".join(change(x) if i == mc else x for i, x in enumerate(lines)))
        with pytest.raises(ParameterError, match=pattern):
            load_vehicle(path, rigid=True)


def test_a_duplicated_column_is_refused(tmp_path):
    # Before, pandas renamed the second 'value' to 'value.1' and the first was read silently,
    # even where the two disagreed (here mc = 16900 vs 99999).
    lines = VEHICLE_CSV.read_text().splitlines()
    rows = [lines[0].replace("value,", "value,value,", 1)]
    rows += [
        x.replace(",", ",99999,", 1) if x.startswith("mc,") else _second_value(x) for x in lines[1:]
    ]
    path = tmp_path / "v.csv"
    path.write_text("\n".join(rows) + "\n")
    with pytest.raises(ParameterError, match=r"column\(s\) \['value'\] appear more than once"):
        load_vehicle(path)


def _second_value(line: str) -> str:
    symbol, value, rest = line.split(",", 2)
    return f"{symbol},{value},{value},{rest}"


def test_vehicle_path_is_a_directory(tmp_path):
    with pytest.raises(ParameterError, match="is a directory"):
        load_vehicle(tmp_path)


# ------------------------------------------------------------------ modes file
MODE_CASES = {
    "mode at 1e12 Hz": (MODES.replace("13.42", "1e12"), ["row 4", "'f_hz'", "1000000000000.0", "1 <= f_hz <= 200 Hz"]),
    "damping ratio 0.5": (MODES.replace("0.003", "0.5"), ["row 3", "'zeta'", "0.5", "zeta <= 0.2"]),
    "text frequency": (MODES.replace("9.84", "nine"), ["row 2", "'f_hz'", "'nine'", "a number"]),
    "fractional order": (MODES.replace("bending,2", "bending,1.5"), ["row 3", "'order'", "'1.5'"]),
    "gap in orders": (MODES.replace("bending,2", "bending,3"), ["bending mode orders", "[1, 3]"]),
    "duplicate mode": (MODES + "torsion,1,14.0,0.01\n", ["torsion 1", "duplicate"]),
    "empty file": ("", ["empty file", "kind"]),
    "no zeta column": ("kind,order,f_hz\nbending,1,9.84\n", ["missing column", "zeta"]),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(MODE_CASES))
def test_bad_modes_file_names_the_modes_file(tmp_path, case):
    text, words = MODE_CASES[case]
    modes = _modes(tmp_path, text)
    with pytest.raises(ParameterError) as err:
        load_vehicle(VEHICLE_CSV, modes)
    message = str(err.value)
    assert message.startswith(str(modes)), message  # the modes file, not the vehicle file
    assert str(VEHICLE_CSV) not in message
    for word in words:
        assert word in message, (word, message)


def test_missing_default_modes_file_is_not_a_rigid_body(tmp_path):
    path = _vehicle(tmp_path, modes=False)
    with pytest.raises(ParameterError) as err:
        load_vehicle(path)
    message = str(err.value)
    assert str(tmp_path / "car_modes.csv") in message and "rigid=True" in message
    assert load_vehicle(path, rigid=True).modes == ()  # asked for explicitly
    assert len(load_vehicle(path, MODES_CSV).modes) == 3


def test_misnamed_modes_file_is_named(tmp_path):
    missing = tmp_path / "car-modes.csv"
    with pytest.raises(ParameterError, match=f"{missing}: file not found"):
        load_vehicle(VEHICLE_CSV, missing)
    with pytest.raises(ParameterError, match=r"m\.csv: row 2.*'f_hz'"):
        load_modes(_modes(tmp_path, MODES.replace("9.84", "0")))


# ------------------------------------------------------------------ points file
def _points(tmp_path, y="1.69", x="24.5"):
    path = tmp_path / "p.csv"
    path.write_text(f"name,x_m,y_m\nA,12.25,0\nF,{x},{y}\n")
    return path


POINT_CASES = {
    "y = 50 m": (dict(y="50"), ["row 3", "point 'F'", "'y_m' = 50.0", "|y| <= 1.69 m"]),
    "y = 1e300 m": (dict(y="1e300"), ["row 3", "'y_m' = 1e+300"]),
    "y = inf": (dict(y="inf"), ["point 'F'", "'y_m'", "'inf'", "finite"]),
    "y = nan": (dict(y="nan"), ["point 'F'", "'y_m'", "'nan'", "finite"]),
    "x beyond the end": (dict(x="30"), ["row 3", "'x_m' = 30.0", "0 <= x <= 24.5 m"]),
    "x text": (dict(x="front"), ["point 'F'", "'x_m'", "'front'", "a number"]),
}


@pytest.mark.parametrize("case", sorted(POINT_CASES))
def test_points_off_the_floor_are_refused(tmp_path, vehicle, case):
    kw, words = POINT_CASES[case]
    path = _points(tmp_path, **kw)
    with pytest.raises(ParameterError) as err:
        load_points(path, vehicle)
    message = str(err.value)
    for word in [str(path), *words]:
        assert word in message, (word, message)


@pytest.mark.parametrize(
    "changes, words",
    [
        ({"L": "23", "Lf": "20", "Lc": "11.75"}, ["'x_m' = 24.5", "0 <= x <= 23 m"]),  # shorter
        ({"width": "3.0"}, ["'y_m' = 1.69", "|y| <= 1.5 m"]),  # narrower
    ],
)
def test_points_file_reused_on_another_car_is_refused(tmp_path, changes, words):
    other = load_vehicle(_vehicle(tmp_path, changes))
    with pytest.raises(ParameterError) as err:
        load_points(POINTS_CSV, other)
    message = str(err.value)
    assert str(POINTS_CSV) in message and "another car" in message
    for word in words:
        assert word in message, (word, message)


# ------------------------------------------------------------------ spectrum file
HEADER = "n_cyc_per_m,vertical_m2_per_cyc_per_m,cross_level_m2_per_cyc_per_m\n"
SPECTRUM_CASES = {
    "text in a cell": ("# c\n" + HEADER + "0.1,1e-6,1e-7\n0.2,high,1e-8\n", ["line 4", "'vertical_m2_per_cyc_per_m'", "'high'", "not a number"]),
    "empty file": ("", ["no columns"]),
    "only comments": ("# nothing here\n", ["no columns"]),
    "header only": (HEADER, ["0 row(s)"]),
    "one row": (HEADER + "0.1,1e-6,1e-7\n", ["1 row(s)"]),
    "missing column": ("n_cyc_per_m,vertical_m2_per_cyc_per_m\n0.1,1e-6\n0.2,1e-7\n", ["lacks column", "cross_level_m2_per_cyc_per_m"]),
    "short row": (HEADER + "0.1,1e-6,1e-7\n0.2,1e-7\n", ["line 3", "'cross_level_m2_per_cyc_per_m'", "''"]),
    "zero psd": (HEADER + "0.1,1e-6,1e-7\n0.2,0,1e-8\n", ["line 3", "vertical_m2_per_cyc_per_m = 0.0"]),
    "nan frequency": (HEADER + "nan,1e-6,1e-7\n0.2,1e-7,1e-8\n", ["line 2", "n_cyc_per_m = nan"]),
    "not increasing": (HEADER + "0.2,1e-6,1e-7\n0.1,1e-7,1e-8\n", ["strictly increasing", "line 3"]),
    "semicolons": ("n_cyc_per_m;vertical\n0.1;1\n", ["lacks column", "line 1"]),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(SPECTRUM_CASES))
def test_bad_spectrum_file_names_file_line_and_column(tmp_path, case):
    text, words = SPECTRUM_CASES[case]
    path = tmp_path / "track.csv"
    path.write_text(text)
    with pytest.raises(ValueError) as err:
        track.by_name(str(path))
    message = str(err.value)
    for word in [str(path), *words]:
        assert word in message, (word, message)


def test_narrow_spectrum_says_what_range_the_speeds_need(tmp_path):
    # Oracle: n = f/v: 0.1 Hz at 110 m/s is 9.09e-4 cycle/m, 100 Hz at 25 m/s is 4 cycle/m.
    table = pd.read_csv(EXAMPLE_SPECTRUM, comment="#")
    narrow = table[(table.n_cyc_per_m >= 0.01) & (table.n_cyc_per_m <= 1.0)]
    path = tmp_path / "narrow.csv"
    narrow.to_csv(path, index=False)
    spectrum = track.from_csv(path)
    with pytest.raises(ValueError) as err:
        track.check_coverage(spectrum, (0.1, 100.0), [25.0, 110.0], "--spectrum")
    message = str(err.value)
    for word in ["--spectrum", str(path), "0.01 <= n_cyc_per_m <= 1", "0.000909", "to 4 cycle/m"]:
        assert word in message, (word, message)


def test_shipped_example_spectrum_serves_the_ride_band(flexible, points):
    # Oracle: the table is fra_class(6) at 1/3-octave nodes (ratio 10^0.1, h = ln 10^0.1), so
    # log-log interpolation errs by at most |d2 lnS/d(ln n)^2| h^2/8 <= 2 * 0.0066 in the PSD
    # (curvature <= 1 per break term, two terms) and half of that in an r.m.s. index.
    from railride.ride import ride_grid, ride_sweep

    example = track.from_csv(EXAMPLE_SPECTRUM)
    speeds = np.array([25.0, 83.0, 110.0])  # 90, 298.8, 396 km/h
    track.check_coverage(example, (0.1, 100.0), speeds)
    grid = ride_grid(flexible, v_min_m_s=25.0)
    subset = {k: points[k] for k in "EF"}
    ours = ride_sweep(flexible, grid, subset, example, speeds, "partial")["index"]
    ref = ride_sweep(flexible, grid, subset, track.fra_class(6), speeds, "partial")["index"]
    h = math.log(10**0.1)
    np.testing.assert_allclose(ours, ref, rtol=2 * h**2 / 8 / 2)

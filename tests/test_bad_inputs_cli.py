"""Bad command lines: exit status 2, one line on stderr naming the option/file and the value.

Oracle: the CLI contract (railride.cli module text): no traceback for bad input, one line
``railride <command>: error: ...`` (or argparse's usage error on one line), status 2, and no
output file left behind. All cases run in-process through railride.cli.main.
"""

import errno
import os
import shutil

import pandas as pd
import pytest

from conftest import DATA, VEHICLE_CSV
from railride import io
from railride.cli import main

V = str(VEHICLE_CSV)


def _one_line_error(capsys, argv, words, status=2):
    rc = main(argv)
    captured = capsys.readouterr()
    lines = [line for line in captured.err.splitlines() if line.strip()]
    assert rc == status, (rc, captured.err)
    assert "Traceback" not in captured.err + captured.out
    assert len(lines) == 1, captured.err
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


@pytest.fixture
def narrow_spectrum(tmp_path):
    table = pd.read_csv(DATA / "track" / "example_user_spectrum.csv", comment="#")
    path = tmp_path / "narrow.csv"
    table[(table.n_cyc_per_m >= 0.01) & (table.n_cyc_per_m <= 1.0)].to_csv(path, index=False)
    return path


@pytest.fixture
def lone_vehicle(tmp_path):
    """The shipped vehicle file alone in a folder (no modes file beside it)."""
    path = tmp_path / "lone.csv"
    shutil.copy(VEHICLE_CSV, path)
    return path


BAD_ARGS = {
    # floor points
    "point y 50": (["psd", "--points", "20,50"], ["--points item '20,50'", "y_m = 50.0", "|y| <= 1.69 m"]),
    "point y 1e300": (["psd", "--points", "20,1e300"], ["'20,1e300'", "y_m = 1e+300"]),
    "point y inf": (["psd", "--points", "20,inf"], ["'20,inf'", "y_m = inf"]),
    "point y nan": (["sweep", "--points", "20,nan"], ["'20,nan'", "y_m = nan"]),
    "point x -1": (["sweep", "--points=-1,0"], ["'-1,0'", "x = -1 m"]),
    # with a space: a value, not an option (argparse said "expected one argument")
    "point x -1 spaced": (["psd", "--points", "-1,0"], ["--points item '-1,0'", "x = -1 m"]),
    "point x,y,z": (["psd", "--points", "1,2,3"], ["'1,2,3'", "'x,y' in m"]),
    "no points": (["psd", "--points", ";"], ["--points = ';'", "at least one point"]),
    "points file on a shorter car": (
        ["psd", "--set", "L=23", "--set", "Lf=20", "--set", "Lc=11.75", "--points", "A"],
        ["shinkansen100_points.csv", "'x_m' = 24.5", "0 <= x <= 23 m", "another car"],
    ),
    # magnitudes through --set
    "--set mc=1e30": (["modes", "--set", "mc=1e30"], ["'mc'", "1e+30", "--allow-implausible"]),
    "--set ks=1e30": (["sweep", "--set", "ks=1e30"], ["'ks'", "1e+30", "plausible range"]),
    "--set khz=1e-3": (["modes", "--set", "khz=1e-3"], ["'khz'", "0.001"]),
    "--set bs=1e6": (["modes", "--set", "bs=1e6"], ["'bs'", "1000000.0"]),
    "--set mode 1e12 Hz": (["modes", "--set", "bending1.f_hz=1e12"], ["bending 1", "'f_hz'", "1000000000000.0"]),
    "--set ks=inf": (["modes", "--set", "ks=inf"], ["'ks'", "inf", "finite"]),
    "--set Lf beyond the end": (["modes", "--set", "Lf=23.5"], ["'Lw'", "front end"]),
    "--set width=0.5": (["modes", "--set", "width=0.5"], ["'width'", "0.5"]),
    "--set unknown": (["modes", "--set", "kz=1"], ["override 'kz'"]),
    "eigen-analysis not a vehicle": (
        ["modes", "--allow-implausible", "--set", "khz=1e-300"],
        ["undamped eigenvalue 1", "w^2 =", "expected a finite value > 0"],
    ),
    # numbers and lists
    "--speed-kmh nan": (["psd", "--speed-kmh", "nan"], ["--speed-kmh = nan", "0 < value <= 600 km/h"]),
    "--speed-kmh inf": (["psd", "--speed-kmh", "inf"], ["--speed-kmh = inf"]),
    "--speed-kmh 0": (["psd", "--speed-kmh", "0"], ["--speed-kmh = 0"]),
    "--speed-kmh 1e6": (["psd", "--speed-kmh", "1e6"], ["--speed-kmh = 1e6"]),
    "--speed-kmh fast": (["psd", "--speed-kmh", "fast"], ["--speed-kmh = fast"]),
    "--f-min above --f-max": (["psd", "--f-min", "30", "--f-max", "20"], ["--f-min/--f-max = 30.0/20.0"]),
    "--f-max 1e9": (["psd", "--f-max", "1e9"], ["--f-max = 1e9", "<= 1000 Hz"]),
    "--speeds-kmh 1e6": (["sweep", "--speeds-kmh", "1e6"], ["--speeds-kmh = '1e6'", "0 < v <= 600 km/h"]),
    "--speeds-kmh step 1e-6": (["sweep", "--speeds-kmh", "90:396:1e-6"], ["'90:396:1e-6'", "at most 100000 speeds"]),
    "--speeds-kmh a:b:c": (["sweep", "--speeds-kmh", "a:b:c"], ["--speeds-kmh = 'a:b:c'"]),
    "--speeds-kmh empty": (["sweep", "--speeds-kmh", ","], ["--speeds-kmh = ','"]),
    "--n-bending -1": (["modes", "--n-bending", "-1"], ["--n-bending = -1", ">= 0"]),
    "--n-bending 1.5": (["modes", "--n-bending", "1.5"], ["--n-bending = 1.5"]),
    "--n-bending 5": (["modes", "--n-bending", "5"], ["n_bending = 5", "0 to 2"]),
    "--rigid with --n-torsion": (["modes", "--rigid", "--n-torsion", "1"], ["--rigid with --n-bending/--n-torsion"]),
    "--coherence all,partial": (["sweep", "--coherence", "all,partial"], ["--coherence = 'all,partial'"]),
    "--coherence psd": (["psd", "--coherence", "full"], ["--coherence", "'full'", "correlated"]),
    "--quantity": (["psd", "--quantity", "pitch"], ["--quantity", "'pitch'", "vertical"]),
    "--definition": (["sweep", "--definition", "rms"], ["--definition = 'rms'", "wb_rms"]),
    # files
    "--modes missing": (["modes", "--modes", "nowhere_modes.csv"], ["nowhere_modes.csv: file not found"]),
    "--points-file missing": (["psd", "--points-file", "nowhere.csv"], ["nowhere.csv: file not found"]),
    "--spectrum unknown": (["psd", "--spectrum", "fra7"], ["'fra7'", "fra6"]),
    "--spectrum missing csv": (["psd", "--spectrum", "none.csv"], ["'none.csv'", "not an existing CSV file"]),
    # usage
    "unknown option": (["modes", "--colour"], ["railride: error: unrecognized arguments: --colour"]),
    "no command": ([], ["railride: error:", "command"]),
    "unknown command": (["simulatee"], ["invalid choice: 'simulatee'"]),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(BAD_ARGS))
def test_bad_argument(capsys, tmp_path, monkeypatch, case):
    monkeypatch.chdir(tmp_path)
    argv, words = BAD_ARGS[case]
    if argv and argv[0] in ("modes", "psd", "sweep"):
        argv = [argv[0], "--vehicle", V, *argv[1:]]
    _one_line_error(capsys, argv, words)
    assert not list(tmp_path.iterdir())


def test_vehicle_file_missing_or_a_folder(capsys, tmp_path):
    _one_line_error(
        capsys, ["modes", "--vehicle", str(tmp_path / "v.csv")], ["v.csv: file not found"]
    )
    _one_line_error(
        capsys, ["modes", "--vehicle", str(tmp_path)], [str(tmp_path), "is a directory"]
    )


def test_missing_modes_file_needs_rigid(capsys, lone_vehicle, tmp_path):
    _one_line_error(
        capsys,
        ["modes", "--vehicle", str(lone_vehicle)],
        [str(tmp_path / "lone_modes.csv"), "--modes PATH", "--rigid"],
    )
    assert main(["modes", "--vehicle", str(lone_vehicle), "--rigid"]) == 0
    assert "17 modes, rigid" in capsys.readouterr().out


@pytest.mark.parametrize("command", ["psd", "sweep"])
def test_spectrum_table_too_narrow_names_the_needed_range(capsys, narrow_spectrum, command):
    # Oracle: n = f/v. psd: 0.1-40 Hz at 300 km/h (83.3 m/s) needs 0.0012-0.48 cycle/m;
    # sweep: the ride grid (0.1-100 Hz) at 90 km/h needs up to 100/25 = 4 cycle/m.
    extra = ["--f-min", "0.1"] if command == "psd" else ["--speeds-kmh", "90,300"]
    needed = "from 0.0012 to 0.48 cycle/m" if command == "psd" else "to 4 cycle/m"
    _one_line_error(
        capsys,
        [command, "--vehicle", V, "--spectrum", str(narrow_spectrum), "--points", "F", *extra],
        [str(narrow_spectrum), "0.01 <= n_cyc_per_m <= 1 cycle/m", needed],
    )


def test_spectrum_table_with_text_names_line_and_column(capsys, tmp_path):
    path = tmp_path / "t.csv"
    path.write_text(
        "n_cyc_per_m,vertical_m2_per_cyc_per_m,cross_level_m2_per_cyc_per_m\n1e-4,1,1\nx,1,1\n"
    )
    _one_line_error(
        capsys, ["psd", "--vehicle", V, "--spectrum", str(path)], [str(path), "line 3", "'x'"]
    )


# ------------------------------------------------------------------ output paths
def test_output_to_an_existing_directory(capsys, tmp_path):
    _one_line_error(
        capsys, ["modes", "--vehicle", V, "--out", str(tmp_path)], [str(tmp_path), "directory"]
    )


def test_output_under_a_regular_file(capsys, tmp_path):
    (tmp_path / "file").write_text("x")
    target = tmp_path / "file" / "out.csv"
    _one_line_error(
        capsys,
        ["psd", "--vehicle", V, "--points", "A", "--out", str(target)],
        [str(target), "is a regular file"],
    )
    assert (tmp_path / "file").read_text() == "x"


def test_output_to_an_empty_name(capsys):
    _one_line_error(
        capsys, ["modes", "--vehicle", V, "--out", ""], ["--out", "expected a file name"]
    )


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_output_to_a_read_only_folder(capsys, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        _one_line_error(
            capsys,
            ["modes", "--vehicle", V, "--out", str(folder / "m.csv")],
            [str(folder / "m.csv"), "not writable"],
        )
        assert not list(folder.iterdir())
    finally:
        folder.chmod(0o755)


@pytest.mark.parametrize(
    "code, reason",
    [(errno.EROFS, "read-only file system"), (errno.EACCES, "permission denied")],
)
def test_output_refused_by_the_file_system(capsys, tmp_path, monkeypatch, code, reason):
    # As root a chmod'ed folder is writable; the file system's refusal is injected where the
    # temporary file is created. The message names the target, not the temporary file.
    real_open = os.open

    def refuse(path, *args, **kw):
        if str(path).startswith(str(tmp_path)):
            raise OSError(code, os.strerror(code), str(path))
        return real_open(path, *args, **kw)

    monkeypatch.setattr(io.os, "open", refuse)
    target = tmp_path / "new" / "m.csv"
    line = _one_line_error(capsys, ["modes", "--vehicle", V, "--out", str(target)], [reason])
    assert f"error: {target}: cannot write" in line and ".tmp" not in line
    assert not list(tmp_path.iterdir())  # the folder made for it is removed again


def test_output_on_a_full_disk(capsys, tmp_path, monkeypatch):
    # /dev/full is a real full device (written directly); a full disk under a temporary file
    # is injected after part of the table was written.
    if os.path.exists("/dev/full"):
        _one_line_error(
            capsys, ["modes", "--vehicle", V, "--out", "/dev/full"], ["/dev/full", "disk full"]
        )
    target = tmp_path / "m.csv"
    target.write_text("previous result\n")

    class FullDisk:  # the temporary file's handle: a few bytes land, then the disk is full
        def __init__(self, handle):
            self.handle = handle

        def write(self, text):
            self.handle.write(text[:7])
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

    real_open = open
    # at the file, not at the formatter: write_csv formats some tables itself, others by to_csv
    monkeypatch.setattr(io, "open", lambda *a, **k: FullDisk(real_open(*a, **k)), raising=False)
    _one_line_error(
        capsys, ["modes", "--vehicle", V, "--out", str(target)], [str(target), "disk full"]
    )
    assert target.read_text() == "previous result\n"  # the old file is kept whole
    assert [p.name for p in tmp_path.iterdir()] == ["m.csv"]  # no temporary file


def test_output_into_a_new_folder_works(capsys, tmp_path):
    target = tmp_path / "a" / "b" / "modes.csv"
    assert main(["modes", "--vehicle", V, "--out", str(target)]) == 0
    assert len(pd.read_csv(target)) == 20
    assert [p.name for p in target.parent.iterdir()] == ["modes.csv"]
    capsys.readouterr()


# ------------------------------------------------------------------ help and display
@pytest.mark.parametrize("command", ["modes", "psd", "sweep"])
def test_help_shows_defaults_choices_and_examples(capsys, command):
    assert main([command, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "examples:" in text and f"railride {command} --" in text
    if command != "modes":
        assert "(default: fra6)" in text and "german_high" in text
        assert "correlated, uncorrelated, partial" in text
    if command == "sweep":
        assert "band_rms_4_20" in text and "(default: wb_rms)" in text
    if command == "psd":
        assert "(default: 300.0)" in text and "vertical, roll" in text


def test_overdamped_modes_print_as_overdamped(capsys):
    # Oracle: with 20x the secondary damping the car-body rigid modes have zeta > 1 (no damped
    # frequency): the table says so instead of NaN.
    assert main(["modes", "--vehicle", V, "--set", "cs=5e5"]) == 0
    out = capsys.readouterr().out
    assert "overdamped" in out and "NaN" not in out

"""Bad and huge inputs of the measured-data commands: ``comfort --record``, ``track --profile``,
``simulate --profile`` (issue 22, the commands added since it was written).

Oracle: the documented contract: each bad input gives rc 2 and one line on stderr naming the
option (``--record``, ``--profile``, ``--segment-m``, ``--speed-kmh``), the value (the file)
and what was expected or the limit (railride.budget's memory limit, lowered here with
``--max-memory-gb`` so that the files stay small), and nothing is written. The memory
estimate's arithmetic (rows from the file's size and first lines, bytes per row from
railride.records / railride.profile) is checked written out. Each file differs from a good one
(written by the test, which loads) in one thing.
"""

from __future__ import annotations

import gzip

import numpy as np
import pytest

from conftest import VEHICLE_CSV
from railride import budget, profile, records, tablefile
from railride._checks import ParameterError
from railride.cli import main

GOOD_RECORD_ROWS = 6000  # 60 s at 100 Hz: twelve 5 s blocks


def _record_text(n: int = GOOD_RECORD_ROWS) -> str:
    rng = np.random.default_rng(22)
    t = np.arange(n) / 100.0
    a = 0.1 * rng.standard_normal(n)
    return "t_s,accel_z_m_s2\n" + "".join(f"{ti:.10g},{ai:.6g}\n" for ti, ai in zip(t, a))


def _profile_text(n: int = 8192, dx: float = 0.25) -> str:
    rng = np.random.default_rng(22)
    z = 1e-3 * np.cumsum(rng.standard_normal((n, 2)), axis=0) * np.sqrt(dx)
    return "x_m,z_right_m,z_left_m\n" + "".join(
        f"{k * dx:.10g},{a:.6g},{b:.6g}\n" for k, (a, b) in enumerate(z)
    )


def _bomb(path, rows: int, trailer_lies: bool = False) -> None:
    """A gzip of ``rows`` rows of ``0,0`` (compresses ~1000x); with ``trailer_lies`` a second,
    tiny member makes the trailer's size (ISIZE, the last member's) say 4 bytes."""
    with gzip.open(path, "wb") as fh:
        fh.write(b"t_s,accel_z_m_s2\n" + b"0,0\n" * rows)
    if trailer_lies:
        with open(path, "ab") as fh:
            fh.write(gzip.compress(b"0,0\n"))


def _refused(capsys, argv, *words, tmp_path=None):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err  # one line
    for w in words:
        assert w in lines[0], (w, lines[0])
    if tmp_path is not None:
        assert not list(tmp_path.glob("out*")), "nothing written"
    return lines[0]


# ---------------------------------------------------------------------- the files themselves
def _file_cases(tmp_path, kind):
    good = _record_text() if kind == "record" else _profile_text()
    col = "'t_s'" if kind == "record" else "['x_m', 'z_right_m', 'z_left_m']"
    cases = {}
    cases["missing"] = (tmp_path / "nope.csv", ["no such file"])
    (tmp_path / "folder").mkdir()
    cases["a folder"] = (tmp_path / "folder", ["is a directory, not a file"])
    (tmp_path / "empty.csv").write_text("")
    cases["empty"] = (tmp_path / "empty.csv", ["the file is empty"])
    (tmp_path / "long.bin").write_bytes(b"\x89PNG" + b"\x00" * 70_000)
    cases["binary, no line end"] = (
        tmp_path / "long.bin",
        ["first line is longer than 65536 bytes", "binary"],
    )
    (tmp_path / "latin.csv").write_bytes(good.encode()[:200] + b"\xe9\xff\xfe\n")
    cases["not UTF-8"] = (tmp_path / "latin.csv", ["is not a CSV table"])
    (tmp_path / "plain.csv.gz").write_text(good)
    cases["named .gz, not gzip"] = (tmp_path / "plain.csv.gz", ["cannot be read", "BadGzipFile"])
    cut = gzip.compress(good.encode())
    (tmp_path / "cut.csv.gz").write_bytes(cut[: len(cut) // 2])
    cases["truncated gzip"] = (tmp_path / "cut.csv.gz", ["cannot be read", "EOFError"])
    other = _profile_text() if kind == "record" else _record_text()
    (tmp_path / "other.csv").write_text(other)
    cases["the other command's file"] = (tmp_path / "other.csv", ["no column", col])
    cases["a vehicle file"] = (VEHICLE_CSV, ["no column", col])
    return cases


@pytest.mark.parametrize(
    "case",
    [
        "missing",
        "a folder",
        "empty",
        "binary, no line end",
        "not UTF-8",
        "named .gz, not gzip",
        "truncated gzip",
        "the other command's file",
        "a vehicle file",
    ],
)
@pytest.mark.parametrize("kind", ["record", "profile"])
def test_bad_files_are_refused_in_one_line_naming_the_option(tmp_path, capsys, kind, case):
    path, words = _file_cases(tmp_path, kind)[case]
    if kind == "record":
        argv = ["comfort", "--record", str(path), "--out", str(tmp_path / "out.csv")]
    else:
        argv = ["track", "--profile", str(path), "--out", str(tmp_path / "out.csv")]
    _refused(capsys, argv, f"--{kind} '{path}'", *words, tmp_path=tmp_path)


def test_good_files_are_read(tmp_path):
    """The control: the files the cases change load."""
    (tmp_path / "r.csv").write_text(_record_text())
    (tmp_path / "p.csv").write_text(_profile_text())
    assert records.read_records(tmp_path / "r.csv")[0].n_samples == GOOD_RECORD_ROWS
    assert profile.read_profile(tmp_path / "p.csv").x_m.size == 8192


# ----------------------------------------------------------------------------------- sizes
def test_the_estimate_is_rows_times_the_measured_bytes_per_row(tmp_path):
    """Rows = text bytes / mean line length of the first 64 kB; bytes = rows x (per row + per
    column x header columns)."""
    text = _record_text()
    path = tmp_path / "r.csv"
    path.write_text(text)
    size = tablefile.table_size(path, "x")
    head = text.encode()[: tablefile.HEAD_BYTES]
    assert size.text_bytes == len(text.encode())
    assert size.row_bytes == pytest.approx(len(head) / head.count(b"\n"), rel=1e-12)
    assert size.columns == 2
    nbytes = size.rows * (records.READ_BYTES_PER_ROW + 2 * records.READ_BYTES_PER_COLUMN)
    limit_gb = 0.999 * nbytes / 1e9  # just under the estimate: refused, naming it
    with (
        budget.limits(max_memory_gb=limit_gb),
        pytest.raises(
            budget.ResourceError, match=rf"record '{path}': needs about {nbytes / 1e6:.3g} MB"
        ),
    ):
        records.read_records(path)
    with budget.limits(max_memory_gb=1.001 * nbytes / 1e9):  # just over: read
        assert records.read_records(path)[0].n_samples == GOOD_RECORD_ROWS


@pytest.mark.parametrize("kind", ["record", "profile"])
def test_files_above_the_memory_limit_are_refused_before_reading(tmp_path, capsys, kind):
    path = tmp_path / "big.csv"
    path.write_text(_record_text(60_000) if kind == "record" else _profile_text(60_000))
    command = ["comfort", "--record"] if kind == "record" else ["track", "--profile"]
    line = _refused(
        capsys,
        ["--max-memory-gb", "0.001", *command, str(path), "--out", str(tmp_path / "out.csv")],
        f"--{kind} '{path}': needs about",
        "above the limit of 1 MB",
        "split the file",
        "--max-memory-gb",
        tmp_path=tmp_path,
    )
    assert "rows of" in line


@pytest.mark.parametrize("kind", ["record", "profile"])
def test_a_gzip_bomb_is_refused_from_its_trailer(tmp_path, capsys, kind):
    """2 million rows of '0,0' (8 MB of text) in a ~10 kB gzip: 4x the file would say 40 kB;
    the trailer says 8 MB, and the estimate follows it."""
    path = tmp_path / "bomb.csv.gz"
    _bomb(path, 2_000_000)
    assert path.stat().st_size < 100_000
    command = ["comfort", "--record"] if kind == "record" else ["track", "--profile"]
    _refused(
        capsys,
        ["--max-memory-gb", "0.01", *command, str(path), "--out", str(tmp_path / "out.csv")],
        f"--{kind} '{path}': needs about",
        "8 MB of text or more (gzip)",
        "above the limit of 10 MB",
        tmp_path=tmp_path,
    )


@pytest.mark.parametrize("kind", ["record", "profile"])
def test_a_gzip_whose_trailer_lies_is_stopped_while_reading(tmp_path, capsys, kind):
    """A second 4-byte member makes the trailer say 4 bytes: the estimate passes, the counter
    stops the read at the text the limit holds (bounded memory whatever the file claims)."""
    path = tmp_path / "liar.csv.gz"
    _bomb(path, 2_000_000, trailer_lies=True)
    size = tablefile.table_size(path, "x")
    assert size.text_bytes == 4 * path.stat().st_size  # fooled: the floor of 4x the file
    command = ["comfort", "--record"] if kind == "record" else ["track", "--profile"]
    _refused(
        capsys,
        ["--max-memory-gb", "0.01", *command, str(path), "--out", str(tmp_path / "out.csv")],
        f"--{kind} '{path}': decompresses to more than",
        "more than the memory limit of 10 MB",
        tmp_path=tmp_path,
    )


def test_library_readers_raise_typed_errors(tmp_path):
    with pytest.raises(ParameterError, match="no such file"):
        records.read_records(tmp_path / "nope.csv")
    with pytest.raises(ParameterError, match="no such file"):
        profile.read_profile(tmp_path / "nope.csv")
    path = tmp_path / "bomb.csv.gz"
    _bomb(path, 2_000_000)
    with budget.limits(max_memory_gb=0.01), pytest.raises(budget.ResourceError):
        profile.read_profile(path)


# ------------------------------------------------------------------------- option values
@pytest.mark.parametrize(
    ("value", "words"),
    [
        ("0", ["--segment-m = 0", "0 < value <= 100000 m"]),
        ("-5", ["--segment-m", "-5"]),
        ("nan", ["--segment-m", "nan"]),
        ("99999", ["--segment-m = 99999.0", "16 to 8192 samples", "4 to 2048 m"]),
        ("1", ["--segment-m = 1.0", "16 to 8192 samples"]),
    ],
)
def test_track_segment_out_of_range(tmp_path, capsys, value, words):
    path = tmp_path / "p.csv"
    path.write_text(_profile_text())
    argv = [
        "track",
        "--profile",
        str(path),
        "--segment-m",
        value,
        "--out",
        str(tmp_path / "out.csv"),
    ]
    _refused(capsys, argv, *words, tmp_path=tmp_path)


@pytest.mark.parametrize(
    ("options", "words"),
    [
        # 1 km/h over 2 km: 7,373 s at 400 Hz, 2.9e6 samples x 6 points: 0.33 GB > 0.1 GB
        (["--speed-kmh", "1"], ["at --speed-kmh 1: needs about 3", "--fs-min"]),
        # 1e5 Hz at 300 km/h: 300 steps per 0.25 m sample, 2.5e6 samples x 6 points: 0.2 GB
        (["--speed-kmh", "300", "--fs-min", "1e5", "--start", "periodic"], ["needs about 2"]),
    ],
)
def test_simulate_profile_runs_above_the_limit_are_refused_before_running(
    tmp_path, capsys, options, words
):
    path = tmp_path / "p.csv"
    path.write_text(_profile_text(8192))
    argv = ["--max-memory-gb", "0.1", "simulate", "--vehicle", str(VEHICLE_CSV)]
    argv += ["--profile", str(path), *options, "--out", str(tmp_path / "out.csv")]
    _refused(capsys, argv, f"--profile '{path}'", *words, "above the limit of 100 MB")
    assert not (tmp_path / "out.csv").exists()


def test_simulate_profile_run_is_estimated_from_the_file_before_reading(tmp_path, monkeypatch):
    """check_profile_file_run: rows from the file's size x j steps per sample (1 km/h at
    400 Hz over 0.25 m: j = 360) x run_estimate, refused without calling read_profile."""
    from railride import simulate
    from railride.model import build_model
    from railride.parameters import load_vehicle
    from railride.simulate_profile import check_profile_file_run

    path = tmp_path / "p.csv"
    path.write_text(_profile_text(8192))
    model = build_model(load_vehicle(VEHICLE_CSV))
    rows = tablefile.table_size(path, "x").rows
    nbytes = simulate.run_estimate(round(rows) * 360, 0, 6, 4, True)[0]
    monkeypatch.setattr(profile, "read_profile", lambda *a: pytest.fail("read"))
    with (
        budget.limits(max_memory_gb=0.99 * nbytes / 1e9),
        pytest.raises(
            budget.ResourceError, match=r"at v_m_s = 0.277778: needs about .* samples x 6 point"
        ),
    ):
        check_profile_file_run(model, path, 1 / 3.6, 6)
    with budget.limits(max_memory_gb=1.01 * (nbytes + 24 * rows) / 1e9):
        check_profile_file_run(model, path, 1 / 3.6, 6)  # just under: nothing happens


def test_simulate_profile_too_short_names_the_option(tmp_path, capsys):
    path = tmp_path / "p.csv"
    path.write_text(_profile_text(8192))  # 2 km; from rest at 300 km/h needs 3.8 km
    argv = ["simulate", "--vehicle", str(VEHICLE_CSV), "--speed-kmh", "300"]
    argv += ["--profile", str(path), "--out", str(tmp_path / "out.csv")]
    _refused(
        capsys, argv, f"--profile '{path}': 2048 m is too short", "need 3785", tmp_path=tmp_path
    )


def test_simulate_profile_names_the_option_for_a_bad_file(tmp_path, capsys):
    path = tmp_path / "bomb.csv.gz"
    _bomb(path, 2_000_000)
    argv = ["--max-memory-gb", "0.01", "simulate", "--vehicle", str(VEHICLE_CSV)]
    argv += ["--speed-kmh", "300", "--profile", str(path), "--out", str(tmp_path / "out.csv")]
    # refused before reading: the run over ~2e6 rows estimated from the file's size
    _refused(capsys, argv, f"--profile '{path}' at --speed-kmh 300: needs about", tmp_path=tmp_path)


# ------------------------------------------------------------------------------- outputs
@pytest.mark.parametrize(
    ("command", "words"),
    [
        (
            ["comfort", "--record", "{r}", "--out", "{r}"],
            ["--out '{r}': the same file as --record"],
        ),
        (
            ["track", "--profile", "{p}", "--out", "{p}"],
            ["--out '{p}': the same file as --profile"],
        ),
        (
            [
                "simulate",
                "--vehicle",
                "{v}",
                "--speed-kmh",
                "300",
                "--profile",
                "{p}",
                "--out",
                "{p}",
            ],
            ["--out '{p}': the same file as --profile", "replace that input"],
        ),
        (
            ["comfort", "--record", "{r}", "--out", "{o}", "--out-blocks", "{o}"],
            ["--out-blocks '{o}': the same file as --out: both would write it"],
        ),
        (
            ["comfort", "--record", "{r}", "--out-figure", "{d}/out.txt"],
            ["--out-figure '{d}/out.txt': unknown figure format '.txt'", ".png"],
        ),
        (
            ["track", "--profile", "{p}", "--out", "{o}", "--out-figure", "{d}/out"],
            ["--out-figure '{d}/out': unknown figure format '(no suffix)'"],
        ),
    ],
    ids=["record", "profile", "simulate profile", "two outputs", "figure .txt", "figure no suffix"],
)
def test_outputs_that_would_overwrite_an_input_or_each_other_are_refused_first(
    tmp_path, capsys, command, words
):
    """Before: `comfort --record r.csv --out r.csv` replaced the record with its indices (rc 0),
    `simulate --profile p.csv --out p.csv` the profile; a figure's format was refused after
    the computation. Now refused before anything is read, the inputs unchanged."""
    r, p = tmp_path / "rec.csv", tmp_path / "prof.csv"
    r.write_text(_record_text())
    p.write_text(_profile_text())
    before = (r.read_bytes(), p.read_bytes())
    names = {"r": r, "p": p, "v": VEHICLE_CSV, "o": tmp_path / "out.csv", "d": tmp_path}
    argv = [a.format(**names) for a in command]
    _refused(capsys, argv, *(w.format(**names) for w in words), tmp_path=tmp_path)
    assert (r.read_bytes(), p.read_bytes()) == before


def test_a_record_of_more_points_than_the_time_limit_holds_is_refused_before_evaluating(
    tmp_path, capsys
):
    """Three points of 60 s: 3 x EVALUATE_S_PER_POINT; a limit just below refuses, naming the
    count; just above, each point is reported to the progress callback."""
    one = _record_text().splitlines()
    rows = [f"{p},{line}" for p in "ABC" for line in one[1:]]
    path = tmp_path / "pts.csv"
    path.write_text("point," + one[0] + "\n" + "\n".join(rows) + "\n")
    seconds = 3 * records.EVALUATE_S_PER_POINT
    minutes = f"{0.999 * seconds / 60:.9g}"
    _refused(
        capsys,
        [
            "--max-minutes",
            minutes,
            "comfort",
            "--record",
            str(path),
            "--out",
            str(tmp_path / "out.csv"),
        ],
        f"--record '{path}' (3 points): would take about",
        "split the record",
        tmp_path=tmp_path,
    )
    calls = []
    with budget.limits(max_minutes=1.001 * seconds / 60):
        done = records.evaluate_file(path, progress=lambda d, t: calls.append((d, t)))
    assert [e.point for e in done] == ["A", "B", "C"]
    assert calls == [(1, 3), (2, 3), (3, 3)]


def test_a_read_above_the_time_limit_is_refused_and_a_long_one_announced(
    tmp_path, capsys, monkeypatch
):
    """Time: rows x READ_S_PER_ROW against the time limit (refused just below it); a read
    estimated above ANNOUNCE_S prints one line first (lowered to 0 here: every read)."""
    path = tmp_path / "r.csv"
    path.write_text(_record_text())
    size = tablefile.table_size(path, "x")
    seconds = size.rows * records.READ_S_PER_ROW
    with (
        budget.limits(max_minutes=0.999 * seconds / 60),
        pytest.raises(budget.ResourceError, match=rf"record '{path}': would take about"),
    ):
        records.read_records(path)
    monkeypatch.setattr(tablefile, "ANNOUNCE_S", 0.0)
    records.read_records(path)
    err = capsys.readouterr().err
    assert err.startswith(f"record '{path}': reading about {size.rows:.3g} rows of")
    monkeypatch.setattr(tablefile, "ANNOUNCE_S", 2 * seconds)  # estimated below: silent
    records.read_records(path)
    assert capsys.readouterr().err == ""


def test_a_blank_first_line_is_not_taken_for_a_binary_file(tmp_path):
    """pandas skips blank lines: a record starting with one (and longer than the 64 kB head)
    is legal and read; only a first line without any line end in 64 kB is refused."""
    path = tmp_path / "r.csv"
    path.write_text("\n" + _record_text())
    assert path.stat().st_size > tablefile.HEAD_BYTES
    assert records.read_records(path)[0].n_samples == GOOD_RECORD_ROWS

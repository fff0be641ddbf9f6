"""Resource limits (railride.budget) and the progress line (railride.progress).

Oracles: the estimate's arithmetic written out (bytes = 8 per output value plus the per-sample
work arrays), the limits as documented, and refusals that happen before any allocation (the
refused sizes would need terabytes, so reaching the allocation would fail differently).
"""

from __future__ import annotations

import io as stdio
from pathlib import Path

import pytest

from railride import budget, cli, progress, simulate, track
from railride._checks import ParameterError, ParameterTypeError

ROOT = Path(__file__).resolve().parents[1]
VEHICLE = str(ROOT / "data" / "vehicles" / "shinkansen100.csv")
SPECTRUM = track.by_name("fra6")


def test_check_refuses_above_the_limits_and_names_the_way_out():
    budget.check("n = 1", 1.9e9, 59 * 60.0)  # under both defaults: nothing happens
    with pytest.raises(budget.ResourceError, match=r"n = 7: needs about 3 GB .*--max-memory-gb"):
        budget.check("n = 7", 3e9, 1.0)
    with pytest.raises(budget.ResourceError, match=r"n = 7: would take about 2 h, .*--max-minutes"):
        budget.check("n = 7", 1.0, 7200.0)
    assert issubclass(budget.ResourceError, ParameterError)


def test_limits_context_and_environment(monkeypatch):
    with budget.limits(max_memory_gb=4):
        budget.check("n", 3e9)
        assert budget.max_memory_bytes() == 4e9
    assert budget.max_memory_bytes() == 2e9
    monkeypatch.setenv("RAILRIDE_MAX_MINUTES", "1")
    assert budget.max_seconds() == 60.0
    monkeypatch.setenv("RAILRIDE_MAX_MINUTES", "soon")
    with pytest.raises(ParameterError, match="RAILRIDE_MAX_MINUTES = 'soon'"):
        budget.max_seconds()
    with pytest.raises(ParameterError, match="max_memory_gb = -1"), budget.limits(max_memory_gb=-1):
        pass


def test_run_estimate_counts_the_output_and_the_work_arrays():
    # 8 B per output value, 16 + 32 + 16 B per record sample; a fractional wheelbase adds a
    # shifted copy of both rails per wheelset (16 B per sample each)
    nbytes, seconds = simulate.run_estimate(1000, 200, 3, 4, True)
    assert nbytes == 8 * 1200 * 3 + 64 * 1000
    assert seconds == pytest.approx(budget.SIMULATE_S_PER_SAMPLE_POINT * 1200 * 3, rel=1e-12)
    assert simulate.run_estimate(1000, 200, 3, 4, False)[0] == nbytes + 16 * 4 * 1000


def test_run_track_refuses_a_huge_record_before_allocating(flexible, points):
    # 1e9 s at ~400 Hz: ~4e11 samples, tens of TB; refused by the estimate, not by numpy
    with pytest.raises(budget.ResourceError, match=r"record_s = 1e\+09: needs about .* TB"):
        simulate.run_track(flexible, SPECTRUM, 80.0, points, record_s=1e9)
    slow = pytest.raises(budget.ResourceError, match="track_m = 5000: would take")
    with budget.limits(max_minutes=1e-4), slow:
        simulate.run_track(flexible, SPECTRUM, 80.0, points, track_m=5000.0)


@pytest.mark.parametrize(
    "which, value, error, match",
    [
        ("model", None, ParameterTypeError, "model = None: expected a railride.model.Model"),
        ("spectrum", "fra6", ParameterTypeError, "spectrum = 'fra6': expected a railride.track"),
        ("v_m_s", 1e6, ParameterError, r"v_m_s = 1000000.0: .* <= 166.667 m/s"),
    ],
)
def test_run_track_types_and_speed_limit(flexible, points, which, value, error, match):
    # the CLI's limit (600 km/h) in the library; wrong types are typed errors, not AttributeError
    kwargs = {"model": flexible, "spectrum": SPECTRUM, "v_m_s": 80.0} | {which: value}
    with pytest.raises(error, match=match):
        simulate.run_track(
            kwargs["model"], kwargs["spectrum"], kwargs["v_m_s"], points, record_s=60.0
        )


def test_cli_simulate_refuses_the_track_km_maximum_naming_the_option(capsys, tmp_path):
    out = tmp_path / "run.csv"
    args = ["simulate", "--vehicle", VEHICLE, "--speed-kmh", "300", "--track-km", "1e5"]
    assert cli.main([*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith("railride simulate: error: --track-km = 100000: needs about ")
    assert "railride --max-memory-gb N" in err and not out.exists()
    # the limit lifted on the command line: the same run is then refused by the time limit
    assert cli.main(["--max-memory-gb", "1e5", *args, "--out", str(out)]) == 2
    assert "--track-km = 100000: would take about" in capsys.readouterr().err


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_progress_is_silent_at_first_then_reports_every_tenth_off_a_terminal():
    clock, out = _Clock(), stdio.StringIO()
    bar = progress.Progress("railride map", 20, "speeds", out, min_seconds=2.0, clock=clock)
    bar(1)
    assert out.getvalue() == ""  # under min_seconds: a short run says nothing
    clock.t = 3.0
    for k in range(2, 21):
        bar(k)
    lines = out.getvalue().splitlines()
    assert lines[0] == "railride map:  10 % (2 of 20 speeds), 3 s, about 27 s left"
    assert lines[-1] == "railride map: 100 % (20 of 20 speeds), 3 s"
    assert len(lines) == 10  # one per 10 % (a log stays short)


def test_progress_can_be_silenced(monkeypatch):
    monkeypatch.setenv("RAILRIDE_PROGRESS", "0")
    out = stdio.StringIO()
    bar = progress.Progress("x", 2, stream=out, min_seconds=0.0)
    bar(1)
    bar(2)
    assert out.getvalue() == ""


@pytest.mark.parametrize(
    "args, words",
    [
        (["map", "--dx-m", "1e-4", "--dy-m", "1e-4"], ["--dx-m = 0.0001, --dy-m = 0.0001", "TB"]),
        (["map", "--speeds-kmh", "90:396:0.01"], ["30601 speeds: needs about", "GB of memory"]),
        (["map", "--half-width-m", "5"], ["--half-width-m = 5.0: expected at most", "1.69 m"]),
        (["chart", "--values", "6:16:0.0001"], ["--values = '6:16:0.0001': 100001 values"]),
        (["chart", "--values", "6:16:0.001", "--speeds-kmh", "90:396:1"], ["would take about"]),
        (["chart", "--rigid"], ["first bending mode (drop --rigid)"]),
        (["chart", "--n-bending", "0"], ["first bending mode (drop --n-bending 0)"]),
        (["map", "--points-file", "p.csv"], ["--points-file = 'p.csv': map uses no named points"]),
        (["sweep", "--speeds-kmh", "90:650:10"], ["--speeds-kmh = '90:650:10'", "<= 600 km/h"]),
    ],
)
def test_cli_sizes_are_refused_up_front_in_one_line(capsys, tmp_path, args, words):
    # the examples: rc 2, one line naming the option, its value and the limit, and
    # nothing written (each would have run for minutes or failed allocating tens of GB)
    out = tmp_path / "out.csv"
    assert cli.main([args[0], "--vehicle", VEHICLE, *args[1:], "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    for word in words:
        assert word in err, (word, err)
    assert not out.exists()


#: The issue's size refusals (#22), each answered before anything is computed.
_REFUSALS = [
    ["simulate", "--speed-kmh", "300", "--track-km", "1e5"],
    ["map", "--dx-m", "1e-4", "--dy-m", "1e-4"],
    ["map", "--speeds-kmh", "90:396:0.01"],
    ["sweep", "--points=-1,0"],
    ["chart", "--values", "6:16:0.0001"],
]


@pytest.mark.parametrize("argv", _REFUSALS, ids=lambda a: " ".join(a[:3]))
def test_size_refusals_import_none_of_the_heavy_packages(argv, tmp_path):
    # Oracle: the modules loaded, not a clock. A refusal within a second on a quiet machine
    # (benchmarks/README.md) needs the interpreter, numpy and the vehicle only: pandas,
    # scipy.linalg and scipy.optimize cost 0.2-0.5 s each to import, so a refusal that
    # reaches any of them is one that computes (a model's eigen-analysis, a table) first.
    import subprocess
    import sys

    code = (
        "import sys\nfrom railride.cli import main\n"
        f"rc = main({[*argv, '--out', str(tmp_path / 'x.csv')]!r})\n"
        "heavy = [m for m in ('pandas', 'scipy.linalg', 'scipy.optimize', 'matplotlib')"
        " if m in sys.modules]\n"
        "print(rc, heavy)\n"
    )
    run = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True)
    assert run.stdout.strip() == "2 []", (run.stdout, run.stderr)
    assert len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert not (tmp_path / "x.csv").exists()

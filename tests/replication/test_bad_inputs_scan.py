"""Bad arguments of the readings/scan API (issue 22): typed errors, never AttributeError,
KeyError, FileNotFoundError or pandas' EmptyDataError.

Oracle: the documented contract of railride.replication.scan and .readings: a value of the
wrong kind raises ParameterTypeError naming the argument; a value out of range (a y beyond
the car's half-width, 1.69 m for the series-100 car's 3.38 m) or a file that is no scan raises
ParameterError naming it; a y scan above the time or memory limit raises ResourceError before
any claim is evaluated (Y_SCAN_S_PER_VALUE and Y_SCAN_BYTES_PER_VALUE each).
"""

from __future__ import annotations

import gzip

import pandas as pd
import pytest

from railride import budget
from railride._checks import ParameterError, ParameterTypeError
from railride.replication import readings as RD
from railride.replication import scan as S
from railride.replication.bank import Bank
from railride.replication.claims import load_claims


@pytest.fixture(scope="module")
def bank():
    return Bank.from_files()


@pytest.fixture(scope="module")
def claims():
    return load_claims()


def _files(tmp_path):
    (tmp_path / "folder").mkdir()
    (tmp_path / "empty.csv").write_text("")
    (tmp_path / "bin.csv").write_bytes(b"a,b\n\xea\xff\xfe\n")
    (tmp_path / "car.csv").write_text("symbol,value,unit\nmc,1,kg\n")
    with gzip.open(tmp_path / "bomb.csv.gz", "wb") as fh:
        fh.write(b"reading,id\n" + b"0,0\n" * 2_000_000)
    return {
        "missing": (tmp_path / "nope.csv", ParameterError, "no such file"),
        "folder": (tmp_path / "folder", ParameterError, "is a directory, not a file"),
        "empty": (tmp_path / "empty.csv", ParameterError, "the file is empty"),
        "binary": (tmp_path / "bin.csv", ParameterError, "not a readable CSV table"),
        "a vehicle file": (tmp_path / "car.csv", ParameterError, "not a scan table: columns"),
        "None": (None, ParameterTypeError, "path = None: expected a path"),
        "gzip bomb": (tmp_path / "bomb.csv.gz", budget.ResourceError, "needs about"),
    }


@pytest.mark.parametrize(
    "case", ["missing", "folder", "empty", "binary", "a vehicle file", "None", "gzip bomb"]
)
def test_read_scan_refuses_what_is_not_a_scan(tmp_path, case):
    path, error, words = _files(tmp_path)[case]
    with budget.limits(max_memory_gb=0.01), pytest.raises(error, match=words):
        S.read_scan(path)


def test_wrong_kinds_are_typed_errors(bank, claims):
    good = RD.Reading()
    cases = [
        (lambda: S.scan(bank="b", claims=claims, readings=[good]), "bank = 'b'"),
        (lambda: S.scan(bank, claims, readings=["a"]), "reading = 'a'"),
        (lambda: S.scan(bank, claims, readings=[good, "a"]), r"readings\[1\] = 'a'"),
        (lambda: S.scan(bank, claims="c", readings=[good]), "claims = 'c'"),
        (lambda: S.evaluate_reading("b", good, claims), "bank = 'b'"),
        (lambda: S.evaluate_reading(bank, "r", claims), "reading = 'r'"),
        (lambda: S.evaluate_reading(bank, good, "x"), "claims = 'x'"),
        (lambda: S.ReadingContext(bank, None), "reading = None"),
        (lambda: S.y_scan(bank, good, claims, "abc"), "y_values_m = 'abc'"),
        (lambda: S.y_scan(bank, good, "c", [1.0]), "claims = 'c'"),
        (lambda: RD.parse_reading(5), "reading = 5"),
    ]
    for call, words in cases:
        with pytest.raises(ParameterTypeError, match=words):
            call()


def test_values_out_of_range_are_refused_naming_the_limit(bank, claims):
    good = RD.Reading()
    for ys, words in (
        ([5.0], r"y_values_m\[0\] = 5.0: expected finite values, 0 <= y_values_m <= 1.69 m"),
        ([1.0, float("nan")], r"y_values_m\[1\] = nan"),
        ([-0.1], r"y_values_m\[0\] = -0.1"),
        ([], "y_values_m has 0 value"),
    ):
        with pytest.raises(ParameterError, match=words):
            S.y_scan(bank, good, claims, ys)
    with pytest.raises(
        ParameterError, match=r"y_m = -1: expected a finite number, 0 <= y_m <= 1.69"
    ):
        S.ReadingContext(bank, good).set_side_wall_y(-1)
    with pytest.raises(ParameterError, match="reading = 'x': expected 'default', 'pipeline'"):
        RD.parse_reading("x")
    with pytest.raises(ParameterError, match="scan_frame: not a scan table"):
        S.verdict_classes(pd.DataFrame())


def test_a_y_scan_above_the_time_or_memory_limit_is_refused_before_it_runs(
    bank, claims, monkeypatch
):
    def ran(*args, **kwargs):  # a refusal evaluates nothing; a bug fails here, not in hours
        raise AssertionError("y_scan evaluated claims instead of refusing")

    monkeypatch.setattr(S, "evaluate_reading", ran)
    monkeypatch.setattr(S, "evaluate_lanes", ran)
    n = 10_000  # 2.5 MB each: 25 GB
    with pytest.raises(budget.ResourceError, match=r"y_values_m \(10000 values\): needs about 25"):
        S.y_scan(bank, RD.Reading(), claims, [1.0] * n)
    three = [1.0, 1.2, 1.4]
    limit_min = S.Y_SCAN_S_PER_VALUE * 3 / 60  # three values: just above the limit, refused
    limit_gb = S.Y_SCAN_BYTES_PER_VALUE * 3 / 1e9
    for over, under in (
        ({"max_minutes": limit_min * 0.999}, {"max_minutes": limit_min * 1.001}),
        ({"max_memory_gb": limit_gb * 0.999}, {"max_memory_gb": limit_gb * 1.001}),
    ):
        with budget.limits(**over), pytest.raises(budget.ResourceError):
            S.y_scan(bank, RD.Reading(), claims, three)
        with budget.limits(**under), pytest.raises(AssertionError, match="evaluated claims"):
            S.y_scan(bank, RD.Reading(), claims, three)  # just under: it runs


def test_y_scan_reports_progress_per_value(bank, claims, monkeypatch):
    """Oracle: the documented callback, (values done, values), once per y (the claims'
    evaluation is replaced: only the loop is under test)."""

    def rows(bank_, reading, items, memo, ctx):
        return [{"id": it[0], "value": "0", "pass": True, "error": 0.0} for it in items]

    monkeypatch.setattr(S, "evaluate_reading", rows)
    calls = []
    frame = S.y_scan(
        bank, RD.Reading(), claims, [1.0, 1.2, 1.4], progress=lambda d, t: calls.append((d, t))
    )
    assert calls == [(1, 3), (2, 3), (3, 3)]
    assert sorted(set(frame["y_m"])) == [1.0, 1.2, 1.4]

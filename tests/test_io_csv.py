"""railride.io.write_csv writes the bytes of pandas' to_csv (its fast path and its fallback).

Oracle: ``DataFrame.to_csv(index=False, float_format=..., lineterminator="\\n")``, the writer
every CSV of the workflow used before the fast path; equality is of the files' bytes.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from railride import io


def _pandas_bytes(frame, path, float_format=io.FLOAT_FORMAT):
    frame.to_csv(path, index=False, float_format=float_format, lineterminator="\n")
    return path.read_bytes()


FRAMES = {
    "every kind": pd.DataFrame(
        {
            "name": ["a", "b c", "", "d"],
            "n": np.array([1, -2, 3, 2**40], dtype=np.int64),
            "x": [0.1, -0.0, math.inf, math.nan],
            "tiny": [1e-300, 123456789012.5, -1e10, 2.5],
            "ok": [True, False, True, False],
            "obj": pd.Series(["x", None, "z", math.nan], dtype=object),
            "text": pd.Series(["p", pd.NA, "r", "s"], dtype="string"),
        }
    ),
    "a comma in a field": pd.DataFrame({"a": ["x, y", "z"], "b": [1.0, 2.0]}),
    "a quote and a line break": pd.DataFrame({"a": ['say "hi"', "two\nlines"], "b": [1, 2]}),
    "one column with an empty field": pd.DataFrame({"a": ["", "x"]}),
    "no rows": pd.DataFrame({"a": pd.Series([], dtype=float), "b": pd.Series([], dtype=str)}),
    "objects that are not text": pd.DataFrame(
        {"a": pd.Series([1.5, "x"], dtype=object), "b": [1, 2]}
    ),
    "float32": pd.DataFrame({"a": np.array([0.1, 2.5], dtype=np.float32), "b": ["x", "y"]}),
}


@pytest.mark.parametrize("case", list(FRAMES))
def test_write_csv_writes_the_bytes_of_to_csv(tmp_path, case):
    frame = FRAMES[case]
    got = io.write_csv(frame, tmp_path / "got.csv").read_bytes()
    assert got == _pandas_bytes(frame, tmp_path / "want.csv"), case


def test_the_fast_path_is_taken_only_where_it_is_certain():
    assert io._csv_columns(FRAMES["every kind"], io.FLOAT_FORMAT) is not None
    for case in ("a comma in a field", "a quote and a line break", "no rows", "float32"):
        assert io._csv_columns(FRAMES[case], io.FLOAT_FORMAT) is None, case
    assert io._csv_columns(FRAMES["objects that are not text"], io.FLOAT_FORMAT) is None


def test_write_csv_in_blocks_reports_progress_and_writes_the_same_bytes(tmp_path, monkeypatch):
    monkeypatch.setattr(io, "CSV_BLOCK_ROWS", 3)
    frame = pd.DataFrame({"i": np.arange(10, dtype=np.int64), "x": np.linspace(0, 1, 10)})
    seen = []
    got = io.write_csv(frame, tmp_path / "got.csv", progress=lambda d, n: seen.append((d, n)))
    assert got.read_bytes() == _pandas_bytes(frame, tmp_path / "want.csv")
    assert seen == [(3, 10), (6, 10), (9, 10), (10, 10)]

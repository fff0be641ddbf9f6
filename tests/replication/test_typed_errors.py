"""The readings and scan APIs refuse wrong arguments with typed errors naming them.

Oracle: the contract of railride._checks: a ParameterError (a ValueError), and for an object
of the wrong kind a ParameterTypeError (also a TypeError), whose message names the argument
and its value; never AttributeError or KeyError from deep inside (as before).
"""

import pandas as pd
import pytest

from railride._checks import ParameterError, ParameterTypeError
from railride.replication import readings as R
from railride.replication import scan as S

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    "call, error, match",
    [
        (lambda v, p: R.reading_vehicle("veh", R.DEFAULT_READING), ParameterTypeError, "base = 'veh'"),
        (lambda v, p: R.reading_vehicle(v, "default"), ParameterTypeError, "reading = 'default'"),
        (lambda v, p: R.reading_points(p, 24.5, "default"), ParameterTypeError, "reading = 'default'"),
        (lambda v, p: R.reading_points(p, -1.0, R.DEFAULT_READING), ParameterError, "vehicle_length_m = -1.0"),
        (lambda v, p: R.Reading(speed="1"), ParameterError, r"unknown factor\(s\) \['speed'\]"),
        (lambda v, p: S.scores(pd.DataFrame()), ParameterError, "scan_frame: not a scan table"),
        (lambda v, p: S.scores(None), ParameterTypeError, "scan_frame = None"),
        (lambda v, p: S.read_scan(ROOT / "data" / "vehicles" / "shinkansen100.csv"), ParameterError, "not a scan table"),
    ],
)  # fmt: skip
def test_typed_errors(vehicle, points, call, error, match):
    with pytest.raises(error, match=match):
        call(vehicle, points)

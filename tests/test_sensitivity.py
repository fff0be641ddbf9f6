"""Sobol sensitivity (railride.sensitivity).

Oracles: the Ishigami function's closed-form indices (a = 7, b = 0.1; Ishigami & Homma 1990,
Saltelli et al. 2008), each inside the estimator's bootstrap interval at 99.9 % (six intervals:
a family level of about 99.4 %), with intervals narrow enough to fail on a wrong estimator;
the definition of the Saltelli design (AB_i is A with column i from B); on the model, the
first-order indices of any function sum to at most 1, checked against the bootstrap
distribution of their sum; the tracked sheet's ranges apply as valid ``--set`` overrides.
"""

from pathlib import Path

import jsonschema
import numpy as np
import pytest
import yaml
from scipy import stats

from railride import track
from railride.parameters import with_overrides
from railride.sensitivity import (
    ISHIGAMI,
    ParameterRange,
    _saltelli_2010,
    design,
    indices,
    ishigami,
    load_sheet,
    parse_ranges,
    shard,
)
from railride.studies import Evaluator

ROOT = Path(__file__).resolve().parents[1]
SHEET = ROOT / "config" / "studies" / "sensitivity.yaml"
PI = np.pi


def test_ishigami_matches_closed_form():
    # Each of the six estimates within z = 4.46 bootstrap standard errors (se from the seeded
    # 95 % BCa interval, half-width / 1.96) of its closed form: a false failure for a random
    # design and bootstrap seed of at most 6 x P(|normal| > 4.46) = 5e-5. Conservative: the
    # scrambled Sobol design's errors are ~5x smaller than the i.i.d. bootstrap's se (60 seeds:
    # sd of (estimate - true) / se = 0.25, max 1.3).
    ranges = [ParameterRange(f"x{i}", -PI, PI) for i in range(3)]
    table = design(ranges, 2048, seed=11)
    values = ishigami(table[["x0", "x1", "x2"]].to_numpy().T)
    out = indices(table, values, ["x0", "x1", "x2"], confidence=0.95, n_resamples=400, seed=3)
    z = stats.norm.isf(5e-5 / 12)
    for i, row in out.iterrows():
        for key, name in (("S1", "first"), ("ST", "total")):
            true, est = ISHIGAMI[key][i], row[f"{name}_order"]
            low, high = row[f"{name}_low"], row[f"{name}_high"]
            se = (high - low) / (2 * 1.96)
            assert low <= est <= high
            assert abs(est - true) <= z * se, (row["parameter"], key, low, true, high)
            assert high - low < 0.16  # informative (the total index of x1 is the widest)
    assert abs(out["first_order"].sum() - sum(ISHIGAMI["S1"])) < 0.05


def test_bootstrap_intervals_are_seeded():
    # scipy's SobolResult.bootstrap is unseeded; railride's intervals follow the seed only
    ranges = [ParameterRange(f"x{i}", -PI, PI) for i in range(3)]
    table = design(ranges, 64, seed=1)
    values = ishigami(table[["x0", "x1", "x2"]].to_numpy().T)
    runs = [indices(table, values, ["x0", "x1", "x2"], n_resamples=99, seed=k) for k in (4, 4, 5)]
    assert runs[0].equals(runs[1])
    assert not runs[0]["first_low"].equals(runs[2]["first_low"])
    assert runs[0]["first_order"].equals(runs[2]["first_order"])  # the estimate has no draw


def test_design_structure():
    ranges = parse_ranges(
        [
            {"name": "ks", "low": 1.0e6, "high": 1.5e6, "source": "s"},
            {"name": "cs", "low": 1.0e4, "high": 3.0e4, "source": "s"},
            {"name": "mc", "low": 1.6e4, "high": 2.0e4, "source": "s"},
        ]
    )
    t = design(ranges, 8, seed=1)
    assert len(t) == 8 * 5 and t["scenario"].is_unique
    a = t[t["block"] == "A"].set_index("sample")[["ks", "cs", "mc"]]
    b = t[t["block"] == "B"].set_index("sample")[["ks", "cs", "mc"]]
    for i, name in enumerate(["ks", "cs", "mc"]):
        ab = t[t["block"] == f"AB{i}"].set_index("sample")[["ks", "cs", "mc"]]
        expected = a.copy()
        expected[name] = b[name]
        np.testing.assert_array_equal(ab.to_numpy(), expected.to_numpy())
    for r in ranges:
        assert t[r.name].between(r.low, r.high).all()
    parts = [shard(t, k, 3) for k in range(3)]
    assert sum(len(p) for p in parts) == len(t) and max(map(len, parts)) - min(map(len, parts)) <= 1
    assert list(np.concatenate([p["scenario"] for p in parts])) == list(t["scenario"])
    np.testing.assert_array_equal(design(ranges, 8, seed=1)[["ks"]], t[["ks"]])  # reproducible


def test_model_first_order_sum_at_most_one(vehicle, points):
    from scipy.stats import sobol_indices

    ranges = parse_ranges(
        [
            {"name": "ks", "low": 1.024e6, "high": 1.536e6, "source": "test"},
            {"name": "cs", "low": 1.5785e4, "high": 2.9315e4, "source": "test"},
            {"name": "bending1.f_hz", "low": 9.0, "high": 10.2, "source": "test"},
        ]
    )
    names = [r.name for r in ranges]
    n = 16
    table = design(ranges, n, seed=5)
    ev = Evaluator(
        vehicle,
        {p: points[p] for p in ("E", "F")},
        track.fra_class(6),
        np.array([83.0]),
        grid=(("max_panel_hz", 4.0), ("order", 4), ("relative_panel", 0.2)),
    )
    values = ev.table(table[["scenario", *names]])["index"].to_numpy()
    out = indices(table, values, names, n_resamples=200)
    f = values.reshape(len(names) + 2, n)
    res = sobol_indices(func={"f_A": f[0][None], "f_B": f[1][None], "f_AB": f[2:, None]}, n=n)
    np.testing.assert_allclose(out["first_order"], np.ravel(res.first_order), rtol=1e-12)
    # the bootstrap's estimator is scipy's (Saltelli et al. 2010), first and total order
    mine = _saltelli_2010(f[0][None], f[1][None], f[2:, None])
    np.testing.assert_allclose(np.ravel(mine[0]), np.ravel(res.first_order), rtol=1e-12)
    np.testing.assert_allclose(np.ravel(mine[1]), np.ravel(res.total_order), rtol=1e-12)
    # the sum of the first-order indices is at most 1; its estimate may exceed 1 by sampling
    # error only: estimate - z se <= 1 with z = 3.89 (a seeded bootstrap of the samples, 400
    # resamples): a false failure for a random seed P(normal > 3.89) = 5e-5 even where the
    # true sum is exactly 1 (an additive model)
    rng = np.random.default_rng(17)
    sums = [
        np.sum(_saltelli_2010(f[0][None, k], f[1][None, k], f[2:, None][..., k])[0])
        for k in rng.integers(0, n, size=(400, n))
    ]
    assert np.sum(res.first_order) - stats.norm.isf(5e-5) * np.std(sums) <= 1.0


def test_tracked_sheet():
    data = yaml.safe_load(SHEET.read_text())
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "sensitivity.schema.yaml").read_text())
    jsonschema.validate(data, schema)
    sheet = load_sheet(SHEET)
    assert sheet.size >= 10_000  # the scale-out example
    from railride.parameters import load_vehicle

    vehicle = load_vehicle(ROOT / "data" / "vehicles" / "shinkansen100.csv")
    for r in sheet.parameters:
        assert r.source
        for value in (r.low, r.high):
            with_overrides(vehicle, {r.name: value})  # a valid --set name and value


@pytest.mark.parametrize(
    "items, message",
    [
        ([{"name": "ks", "low": 2.0, "high": 1.0}], "low < high"),
        ([{"name": "ks", "low": 1.0}], "keys"),
        ([{"name": "ks", "low": 1.0, "high": 2.0, "unit": "N/m"}], "'unit'"),
        ([{"name": "ks", "low": 1, "high": 2}, {"name": "ks", "low": 1, "high": 2}], "once"),
        ([], "non-empty"),
    ],
)
def test_bad_ranges(items, message):
    with pytest.raises(ValueError, match=message):
        parse_ranges(items)


def test_bad_design_and_values():
    r = [ParameterRange("ks", 1.0, 2.0)]
    with pytest.raises(ValueError, match="power of 2"):
        design(r, 12)
    t = design(r, 4)
    with pytest.raises(ValueError, match="rows"):
        indices(t, np.ones(3), ["ks"])
    with pytest.raises(ValueError, match="finite"):
        indices(t, np.full(len(t), np.nan), ["ks"])


@pytest.mark.parametrize(
    "key, value, error, match",
    [
        # 2^24 x 14 = 2.3e8 scenarios (~300 GB, ~1e3 CPU-h): refused when the sheet loads (Snakefile)
        ("n", 2**24, "ResourceError", r"n = 16777216: needs about .*234881024 scenarios"),
        ("speeds_kmh", [300.0, 650.0], "ParameterError", r"speeds_kmh = \[300.0, 650.0\].*600 km/h"),
    ],
)  # fmt: skip
def test_sheet_sizes_and_speeds_are_refused_at_load(tmp_path, key, value, error, match):
    from railride import budget
    from railride._checks import ParameterError

    data = yaml.safe_load(SHEET.read_text()) | {key: value}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(
        {"ResourceError": budget.ResourceError, "ParameterError": ParameterError}[error],
        match=match,
    ):
        load_sheet(path)

"""Study sheets and their evaluation (railride.studies).

Oracles: the CLI's ``railride sweep --set`` (an independent path from the command line to the
engine) for a scenario's sweep; ride_sweep for the lean Evaluator (same grid, so equal to
rounding); the definition of the worst point (maximum over the points); the sheets' JSON
schema for the example sheets; errors name the study, the scenario and the key.
"""

from pathlib import Path

import jsonschema
import numpy as np
import pandas as pd
import pytest
import yaml

from railride import cli, track
from railride.parameters import with_overrides
from railride.ride import ride_grid, ride_sweep
from railride.studies import (
    Evaluator,
    StudyError,
    evaluate_scenario,
    load_study,
    parse_speeds_kmh,
    parse_study,
    summarise,
    worst_by_speed,
)

ROOT = Path(__file__).resolve().parents[1]
SHEETS = sorted((ROOT / "config" / "studies").glob("*.yaml"))
SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "study.schema.yaml").read_text())


def _sheet(**row):
    return {
        "defaults": {"point_names": ["E", "F"], "speeds_kmh": "200:300:50"},
        "grid": {"max_panel_hz": 2.0, "order": 4},
        "scenarios": [{"scenario": "nominal"}, {"scenario": "x", **row}],
    }


@pytest.mark.parametrize(
    "path", [p for p in SHEETS if p.stem != "sensitivity"], ids=lambda p: p.stem
)
def test_example_sheets_are_valid(path):
    data = yaml.safe_load(path.read_text())
    jsonschema.validate(data, SCHEMA)
    study = load_study(path, root=ROOT, check=True)
    assert len(study.scenarios) >= 2 and study.description
    assert all(s.point_names for s in study.scenarios)


def test_scenario_sweep_equals_cli_sweep(tmp_path):
    sheet = _sheet(set={"cs": 11275.0, "bending1.f_hz": 9.2})
    del sheet["grid"]  # the replication's grid, as the CLI uses
    scen = parse_study(sheet, "t").scenario("x")
    got = evaluate_scenario(scen, ROOT)
    out = tmp_path / "cli.csv"
    rc = cli.main(
        [
            "sweep",
            "--vehicle",
            str(ROOT / "data/vehicles/shinkansen100.csv"),
            "--set",
            "cs=11275",
            "--set",
            "bending1.f_hz=9.2",
            "--points",
            "E;F",
            "--coherence",
            "partial",
            "--speeds-kmh",
            "200:300:50",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    ref = pd.read_csv(out)
    # same grid and engine: equal to the CLI's %.10g
    np.testing.assert_allclose(got["index"].to_numpy(), ref["index"].to_numpy(), rtol=1e-9)
    assert list(got["point"]) == list(ref["point"]) and set(got["scenario"]) == {"x"}
    assert {"study", "scenario", "body", "x_m", "y_m", "v_kmh", "index"} <= set(got.columns)


def test_evaluator_equals_ride_sweep(vehicle, points):
    speeds = np.array([60.0, 83.0, 100.0])
    ev = Evaluator(vehicle, points, track.fra_class(6), speeds, ("partial", "correlated"))
    values = ev.indices({"ks": 1.4e6})
    from railride.model import build_model

    model = build_model(with_overrides(vehicle, {"ks": 1.4e6}))
    ref = ride_sweep(
        model,
        ride_grid(model, v_min_m_s=60.0),
        points,
        track.fra_class(6),
        speeds,
        ["partial", "correlated"],
    )
    for ic, coh in enumerate(("partial", "correlated")):
        table = ref[ref["coherence"] == coh].pivot_table(
            index="v_m_s", columns="point", values="index"
        )
        np.testing.assert_allclose(values[ic], table[list(points)].to_numpy(), rtol=1e-12)
    best, where = ev.worst({"ks": 1.4e6})
    np.testing.assert_array_equal(best, values.max(axis=-1))
    np.testing.assert_array_equal(where, values.argmax(axis=-1))
    frame = ev.table(pd.DataFrame({"scenario": ["a", "b"], "ks": [1.4e6, 1.2e6]}))
    assert len(frame) == 2 * 2 * 3 and set(frame["point"]) <= set(points)


def test_worst_by_speed_and_summary():
    study = parse_study(_sheet(set={"ks": 1.0e6}), "t")
    sweeps = pd.concat([evaluate_scenario(s, ROOT) for s in study.scenarios], ignore_index=True)
    worst = worst_by_speed(sweeps)
    top = sweeps.groupby(["scenario", "v_kmh"], sort=False)["index"].max().to_numpy()
    np.testing.assert_array_equal(worst["index"].to_numpy(), top)
    summary = summarise(sweeps, study)
    assert list(summary["scenario"]) == ["nominal", "x"]
    assert list(summary["set"]) == ["(none)", "ks=1e+06"]
    for _, row in summary.iterrows():
        assert row["index"] == sweeps[sweeps["scenario"] == row["scenario"]]["index"].max()


@pytest.mark.parametrize(
    "row, message",
    [
        ({"set": {"kss": 1.0}}, "scenario 'x'.*'kss'"),
        ({"set": {"ks": -1.0}}, "scenario 'x'.*'ks'"),
        ({"set": {"bending3.f_hz": 9.0}}, "scenario 'x'.*bending3"),
        ({"move": {"G.y_m": 1.0}}, "scenario 'x'.*'G.y_m'"),
        ({"point_names": ["Z"]}, "scenario 'x'.*'Z'"),
        ({"speeds_kmh": "300:200:10"}, "scenario 'x'.*speeds_kmh"),
        # the engine's (and the CLI's) limit, not the sheet schema's old 1000 km/h
        ({"speeds_kmh": "600:650:10"}, "scenario 'x'.*speeds_kmh = '600:650:10'.*<= 600 km/h"),
        ({"coherence": ["partly"]}, "scenario 'x'.*coherence"),
        ({"body": "soft"}, "scenario 'x'.*body"),
        ({"colour": "red"}, "scenario 'x'.*colour"),
    ],
)
def test_bad_scenarios_name_the_scenario_and_key(tmp_path, row, message):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(_sheet(**row)))
    with pytest.raises(StudyError, match=message):
        load_study(path, root=ROOT, check=True)


def test_bad_sheets():
    with pytest.raises(StudyError, match="each scenario name once"):
        parse_study({"scenarios": [{"scenario": "a"}, {"scenario": "a"}]}, "t")
    with pytest.raises(StudyError, match="file-safe"):
        parse_study({"scenarios": [{"scenario": "a/b"}]}, "t")
    with pytest.raises(StudyError, match="scenarios"):
        parse_study({"scenarios": []}, "t")
    with pytest.raises(StudyError, match="file not found"):
        load_study("config/studies/none.yaml")


def test_speeds():
    assert parse_speeds_kmh("90:96:2") == (90.0, 92.0, 94.0, 96.0)
    assert parse_speeds_kmh([300, 250.5]) == (300.0, 250.5)
    for bad in ("0:10:1", "1:2:0", [True], [], "x"):
        with pytest.raises(StudyError, match="speeds_kmh"):
            parse_speeds_kmh(bad)


def test_schemas_and_library_agree():
    # Oracle: the library's own name tables; the schemas' enums are written by hand.
    from railride.model import VARIANTS
    from railride.ride import DEFINITIONS

    row = SCHEMA["$defs"]["row"]["properties"]
    assert set(row["definition"]["enum"]) == set(DEFINITIONS)
    assert set(row["body"]["enum"]) == set(VARIANTS)
    assert set(row["coherence"]["anyOf"][1]["enum"]) == set(track.COHERENCE_MODELS)
    sens = yaml.safe_load((ROOT / "workflow" / "schemas" / "sensitivity.schema.yaml").read_text())
    assert set(sens["properties"]["definition"]["enum"]) == set(DEFINITIONS)
    assert set(sens["properties"]["coherence"]["enum"]) == set(track.COHERENCE_MODELS)


def test_moved_point_is_evaluated_where_moved(vehicle):
    # Oracle: ride_sweep at the moved coordinates, same grid options.
    from railride.model import build_model
    from railride.parameters import FloorPoint

    scen = parse_study(_sheet(move={"F.y_m": 1.2}), "t").scenario("x")
    got = evaluate_scenario(scen, ROOT)
    f = got[got["point"] == "F"]
    assert set(f["y_m"]) == {1.2}
    model = build_model(vehicle)
    grid = ride_grid(model, v_min_m_s=200 / 3.6, max_panel_hz=2.0, order=4)
    ref = ride_sweep(
        model,
        grid,
        {"F": FloorPoint("F", 24.5, 1.2)},
        track.fra_class(6),
        np.array([200.0, 250.0, 300.0]) / 3.6,
    )
    np.testing.assert_allclose(f["index"].to_numpy(), ref["index"].to_numpy(), rtol=1e-12)


@pytest.mark.parametrize(
    "change", [{"Lc": 12.75}, {"L": 25.0, "Lc": 12.5, "Lf": 21.5}, {"bending1.f_hz": 11.0}]
)
def test_a_reused_evaluator_equals_a_fresh_one_for_every_design(vehicle, points, change):
    # The class of bug: a cache keyed on fewer parameters than it depends on (a mutant whose
    # floor-row cache ignored Lc survived every test). Oracle: an Evaluator that has already
    # evaluated the nominal design must give, for a design changing a geometry or a mode
    # parameter, exactly what a fresh Evaluator (empty cache) gives, and that value must
    # differ from the nominal one (so the test can see a stale row).
    speeds = np.array([70.0, 90.0])
    args = (vehicle, points, track.fra_class(6), speeds, ("partial",))
    shared = Evaluator(*args)
    nominal = shared.indices()
    reused = shared.indices(change)
    fresh = Evaluator(*args).indices(change)
    np.testing.assert_array_equal(reused, fresh)
    assert np.max(np.abs(fresh / nominal - 1)) > 1e-3

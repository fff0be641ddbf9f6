"""Every path takes a tabulated mode set and equipment: psd, sweep, simulate, map, chart,
studies (the CLI's --modes/--equipment and the library's loaders).

Oracle: ride.ride_sweep on the model built from the same files through the library
(load_vehicle(..., modes=, equipment=) -> build_model), an independent route to the same
numbers; the CLI must give them to its print precision.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import DATA
from railride import cli, track
from railride.model import build_model
from railride.parameters import load_points, load_vehicle, with_overrides
from railride.ride import ride_grid, ride_sweep
from railride.studies import evaluate_scenario, load_study

CAR = DATA / "vehicles" / "fe_car.csv"
UNV = DATA / "vehicles" / "fe_car_modes.unv"
EQUIP = DATA / "vehicles" / "fe_car_equipment.csv"
POINTS = DATA / "vehicles" / "fe_car_points.csv"


@pytest.fixture(scope="module")
def example():
    v = load_vehicle(CAR, UNV, equipment=EQUIP)
    return build_model(v), load_points(POINTS, v)


def test_example_car_loads_from_csv_and_uff_alike():
    a = load_vehicle(CAR)  # the default fe_car_modes.csv: a mode-set CSV, told by content
    b = load_vehicle(CAR, UNV)
    assert a.mode_set.n_modes == b.mode_set.n_modes == 6
    assert len(a.mode_set.dropped) == 3
    np.testing.assert_allclose(b.mode_set.f_hz, a.mode_set.f_hz, rtol=5e-6)  # E13.5 in UFF


@pytest.mark.parametrize("modes", [UNV, DATA / "vehicles" / "fe_car_modes.csv"])
def test_cli_sweep_matches_the_library(tmp_path, example, modes):
    model, points = example
    out = tmp_path / "sweep.csv"
    args = ["sweep", "--vehicle", str(CAR), "--modes", str(modes), "--equipment", str(EQUIP)]
    args += ["--points", "A;E", "--speeds-kmh", "250,300", "--coherence", "partial"]
    assert cli.main([*args, "--out", str(out)]) == 0
    got = pd.read_csv(out).set_index(["point", "v_kmh"])["index"]
    speeds = np.array([250.0, 300.0]) / 3.6
    grid = ride_grid(model, v_min_m_s=speeds.min())
    pts = {k: points[k] for k in ("A", "E")}
    ref = ride_sweep(model, grid, pts, track.by_name("fra6"), speeds, "partial")
    ref = ref.set_index(["point", "v_kmh"])["index"]
    # UFF's 6 digits: 5e-5 of the index (test_modeset); the CSV to print precision
    np.testing.assert_allclose(got.loc[ref.index].to_numpy(), ref.to_numpy(), rtol=5e-5)


@pytest.mark.parametrize(
    "command",
    [
        ["psd", "--points", "A", "--speed-kmh", "300"],
        ["psd", "--points", "C", "--speed-kmh", "300", "--quantity", "roll"],
        ["map", "--speeds-kmh", "300", "--dx-m", "6.125", "--dy-m", "0.845"],
        ["simulate", "--speed-kmh", "300", "--duration-s", "25", "--seed", "1", "--points", "A"],
        [
            "chart",
            "--tune",
            "transformer",
            "--values",
            "7,8",
            "--zetas",
            "0.1,0.2",
            "--points",
            "A",
            "--speeds-kmh",
            "300",
        ],
        ["modes"],
    ],
    ids=["psd", "psd-roll", "map", "simulate", "chart-tune", "modes"],
)
def test_every_cli_path_takes_modes_and_equipment(tmp_path, command, capsys):
    args = [command[0], "--vehicle", str(CAR), "--modes", str(UNV), "--equipment", str(EQUIP)]
    args += command[1:]
    if command[0] in ("psd", "map", "chart", "simulate"):
        args += ["--out", str(tmp_path / ("out.csv.gz" if command[0] == "simulate" else "o.csv"))]
    assert cli.main(args) == 0
    err = capsys.readouterr().err
    assert "6 flexible modes at 145 nodes; dropped 3 rigid-body mode(s)" in err


@pytest.mark.parametrize(
    "command,column",
    [
        (["psd", "--points", "A", "--speed-kmh", "300"], "psd_m2_s4_per_hz"),
        (["map", "--speeds-kmh", "300", "--dx-m", "6.125", "--dy-m", "0.845"], "index"),
        (["simulate", "--speed-kmh", "300", "--duration-s", "25", "--seed", "1"], "accel_m_s2"),
        (["sweep", "--points", "A", "--speeds-kmh", "300"], "index"),
        (["modes"], "f_undamped_hz"),
    ],
    ids=["psd", "map", "simulate", "sweep", "modes"],
)
def test_every_cli_path_includes_the_equipment(tmp_path, command, column):
    """The transformer (3 t tuned to the first bending mode) must change each path's numbers:
    run with and without --equipment, the same modes, seed and grid. A path that dropped the
    option would give equal files (the sweep's values are checked against the library in
    test_cli_sweep_matches_the_library)."""
    frames = []
    for label, extra in (("bare", []), ("equipped", ["--equipment", str(EQUIP)])):
        name = "out.csv.gz" if command[0] == "simulate" else "out.csv"
        out = tmp_path / f"{label}-{name}"
        args = [command[0], "--vehicle", str(CAR), "--modes", str(UNV), *extra, *command[1:]]
        if command[0] == "simulate":
            args += ["--points", "A"]
        args += ["--csv" if command[0] == "modes" else "--out", str(out)]
        assert cli.main(args) == 0
        frames.append(pd.read_csv(out))
    bare, equipped = frames
    if command[0] == "modes":  # one more DOF: the body on its mounts is a mode of the car
        assert len(equipped) == len(bare) + 1
        return
    if command[0] == "psd":  # each on its own grid (the poles move): compare the r.m.s.
        a, b = (np.sqrt(np.trapezoid(t[column], t["f_hz"])) for t in frames)
    else:
        a, b = bare[column].to_numpy(), equipped[column].to_numpy()
    assert np.shape(a) == np.shape(b)
    assert np.max(np.abs(b - a)) > 1e-3 * np.max(np.abs(a))  # the transformer moves them


def test_a_study_takes_a_mode_set_and_equipment(tmp_path, example):
    model, points = example
    sheet = tmp_path / "anybody.yaml"
    root = Path(DATA).parent
    sheet.write_text(
        "defaults:\n"
        f"  vehicle: {CAR.relative_to(root)}\n"
        f"  modes: {UNV.relative_to(root)}\n"
        f"  equipment: {EQUIP.relative_to(root)}\n"
        "  point_names: [A]\n  speeds_kmh: [300]\n"
        "scenarios:\n  - {scenario: nominal}\n"
    )
    study = load_study(sheet, root)
    (scenario,) = study.scenarios
    assert str(EQUIP.relative_to(root)) in scenario.files
    got = evaluate_scenario(scenario, root)
    speeds = np.array([300.0]) / 3.6
    ref = ride_sweep(
        model,
        ride_grid(model, v_min_m_s=speeds.min()),
        {"A": points["A"]},
        track.by_name("fra6"),
        speeds,
        "partial",
    )
    np.testing.assert_allclose(got["index"].to_numpy(), ref["index"].to_numpy(), rtol=1e-6)


@pytest.mark.parametrize(
    "design",
    [{"ks": 1.1e6}, {"transformer.k_n_m": 8.0e6, "transformer.c_ns_m": 4.0e4, "mode4.f_hz": 9.5}],
    ids=["suspension", "mounts-and-mode"],
)
def test_the_explorer_takes_a_mode_set_and_equipment(example, design):
    """The explorer's engine on its cached grids against ride_sweep on the design's own grid
    (the explorer's oracle, tests/test_explore.py: 1e-9; here speeds 25-110 m/s), for a
    suspension change and for a change of the mounts and of a tabulated mode."""
    from railride.explore.engine import SPEEDS_M_S, Explorer

    model, points = example
    result = Explorer(model.vehicle, points).evaluate(design, points["A"])
    changed = build_model(with_overrides(model.vehicle, design))
    assert changed.n_tabulated == 6 and "ze_transformer" in changed.dof_names
    grid = ride_grid(changed, v_min_m_s=float(SPEEDS_M_S.min()))
    ref = ride_sweep(changed, grid, {"A": points["A"]}, track.by_name("fra6"), SPEEDS_M_S)
    got = result.index("flexible", "partial")
    np.testing.assert_allclose(got, ref["index"].to_numpy(), rtol=1e-9)


def test_sensitivity_evaluator_takes_a_mode_set_and_equipment(example):
    """The sensitivity shards' evaluator (studies.Evaluator): its worst-point index of a
    design equals ride_sweep's on the same model and grid rules (print precision, 1e-9)."""
    from railride.studies import Evaluator

    model, points = example
    speeds = np.array([250.0, 300.0]) / 3.6
    pts = {k: points[k] for k in ("A", "E")}
    ev = Evaluator(model.vehicle, pts, track.by_name("fra6"), speeds)
    got = ev.indices({"cs": 3.0e4})
    changed = build_model(with_overrides(model.vehicle, {"cs": 3.0e4}))
    grid = ride_grid(changed, v_min_m_s=speeds.min())
    ref = ride_sweep(changed, grid, pts, track.by_name("fra6"), speeds, "partial")
    want = ref.pivot(index="v_m_s", columns="point", values="index")[list(pts)].to_numpy()
    np.testing.assert_allclose(got[0], want, rtol=1e-9)


def test_overrides_reach_equipment_and_tabulated_modes(example):
    """``<body>.<field>`` and ``<mode>.f_hz|zeta`` (--set, studies, sensitivity, explorer)
    against the vehicle built with the changed body and mode set directly."""
    from dataclasses import replace

    model = example[0]
    v = model.vehicle
    changed = with_overrides(v, {"transformer.k_n_m": 8.0e6, "mode4.f_hz": 9.5, "mode5.zeta": 0.02})
    (body,) = v.equipment
    ms = v.mode_set
    f, z = np.array(ms.f_hz), np.array(ms.zeta)
    f[ms.names.index("mode4")], z[ms.names.index("mode5")] = 9.5, 0.02
    direct = replace(
        v, equipment=(replace(body, k_n_m=8.0e6),), mode_set=replace(ms, f_hz=f, zeta=z)
    )
    a, b = build_model(changed), build_model(direct)
    for m in "MCKD":  # the same matrices, so the same every output
        np.testing.assert_array_equal(getattr(a, m), getattr(b, m))
    assert not np.array_equal(a.K, model.K)


@pytest.mark.parametrize(
    "key,value,match",
    [
        ("transformer.k_n_m", -1.0, r"k_n_m = -1.0: expected > 0 N/m"),
        ("transformer.x_m", 30.0, r"equipment 'transformer'.*30"),
        ("mode4.f_hz", 0.0, r"mode 'mode4': f_hz = 0.0: expected a finite frequency > 0 Hz"),
        ("mode4.zeta", 1.5, r"mode 'mode4': zeta = 1.5"),
        ("mode4.modal_mass", 2.0, r"override .mode4.modal_mass.*tabulated modes \[.mode4."),
        ("tank.k_n_m", 1e6, r"override .tank.k_n_m.*the equipment \[.transformer.\]"),
    ],
)
def test_bad_overrides_of_equipment_and_tabulated_modes(example, key, value, match):
    from railride.parameters import ParameterError

    with pytest.raises(ParameterError, match=match):
        with_overrides(example[0].vehicle, {key: value})


def test_cli_set_changes_the_equipment(tmp_path, example):
    model, points = example
    out = tmp_path / "sweep.csv"
    args = ["sweep", "--vehicle", str(CAR), "--modes", str(UNV), "--equipment", str(EQUIP)]
    args += ["--set", "transformer.k_n_m=8e6", "--points", "A", "--speeds-kmh", "300"]
    assert cli.main([*args, "--coherence", "partial", "--out", str(out)]) == 0
    changed = build_model(with_overrides(model.vehicle, {"transformer.k_n_m": 8e6}))
    speeds = np.array([300.0]) / 3.6
    grid = ride_grid(changed, v_min_m_s=speeds.min())
    ref = ride_sweep(changed, grid, {"A": points["A"]}, track.by_name("fra6"), speeds)
    # UFF's 6 digits against the library's read of the same file: the same model
    np.testing.assert_allclose(pd.read_csv(out)["index"], ref["index"], rtol=1e-6)


def test_the_bending_chart_of_a_tabulated_car_says_what_to_do(capsys):
    args = ["chart", "--vehicle", str(CAR), "--modes", str(UNV), "--points", "A"]
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert "has no analytic bending1" in err and "--tune NAME" in err


def test_a_mode_change_on_the_rigid_body_is_refused(capsys):
    args = ["sweep", "--vehicle", str(CAR), "--modes", str(UNV), "--rigid"]
    assert cli.main([*args, "--set", "mode4.f_hz=9.5", "--points", "A"]) == 2
    assert "leaves out the tabulated modes" in capsys.readouterr().err


def test_the_explorer_page_has_sliders_for_the_set_and_the_mounts(example):
    """The page's controls: every tabulated mode and the equipment mounts; a slider release
    gives the engine's result for that override (the engine is tested against ride_sweep)."""
    pytest.importorskip("bokeh")
    from bokeh.document import Document

    from railride.explore.app import ExplorerApp
    from railride.explore.engine import Explorer

    model, points = example
    app = ExplorerApp(Document(), Explorer(model.vehicle, points))
    assert {"mode4.f_hz", "mode9.zeta", "transformer.k_n_m", "transformer.c_ns_m"} <= set(
        app.controls
    )
    app.controls["transformer.k_n_m"]._on_slider("value_throttled", None, 8.0e6)
    (body,) = app.result.vehicle.equipment
    assert body.k_n_m == 8.0e6
    ref = Explorer(model.vehicle, points).evaluate({"transformer.k_n_m": 8.0e6}, app.point)
    # the page's engine reuses the file design's grid, the fresh one builds its own: the
    # explorer's grid tolerance (tests/test_explore.py, 1e-9)
    np.testing.assert_allclose(
        app.result.index("flexible", app.coherence),
        ref.index("flexible", app.coherence),
        rtol=1e-9,
    )


def test_the_bending_chart_of_the_paper_car_carries_its_equipment(tmp_path):
    """``chart --parameter bending1.f_hz`` of the analytic car body with --equipment: each
    row's index (flexible) and index_rigid against ride_sweep on the model built with that
    frequency and the transformer (print precision, 8 digits); the transformer must matter."""
    paper = DATA / "vehicles" / "shinkansen100.csv"
    out = tmp_path / "chart.csv"
    args = ["chart", "--vehicle", str(paper), "--equipment", str(EQUIP), "--points", "A"]
    args += ["--speeds-kmh", "300", "--values", "9,10", "--coherence", "partial"]
    assert cli.main([*args, "--out", str(out)]) == 0
    chart = pd.read_csv(out)
    v = load_vehicle(paper, equipment=EQUIP)
    point = {"A": load_points(DATA / "vehicles" / "shinkansen100_points.csv", v)["A"]}
    speeds = np.array([300.0]) / 3.6

    def index(model):
        grid = ride_grid(model, v_min_m_s=speeds.min())
        return ride_sweep(model, grid, point, track.by_name("fra6"), speeds, "partial")["index"]

    rigid = float(index(build_model(v, 0, 0)).iloc[0])
    for _, row in chart.iterrows():
        flex = float(index(build_model(with_overrides(v, {"bending1.f_hz": row["value"]}))).iloc[0])
        assert row["index"] == pytest.approx(flex, rel=1e-7)
        assert row["index_rigid"] == pytest.approx(rigid, rel=1e-7)
    bare = float(index(build_model(load_vehicle(paper), 0, 0)).iloc[0])
    assert abs(rigid / bare - 1) > 0.01

"""A sensitivity sheet with its own car: an FE mode set (UFF) and equipment under the floor,
through the workflow's shard rule.

Oracle: the same design evaluated in-process by railride.studies.Evaluator on the vehicle
loaded from the same files (the shard writes %.10g: rtol 1e-9).
"""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]

SHEET = """
description: FE car, mounts and first FE frequency
vehicle: data/vehicles/fe_car.csv
modes: data/vehicles/fe_car_modes.unv
equipment: data/vehicles/fe_car_equipment.csv
n: 4
seed: 3
shards: 1
speeds_kmh: [300.0]
coherence: partial
point_names: [A, E]
definition: wb_rms
confidence: 0.9
n_resamples: 20
grid: {max_panel_hz: 4.0, relative_panel: 0.2, order: 4}
parameters:
  - {name: transformer.k_n_m, low: 5000000.0, high: 9000000.0, source: test}
  - {name: mode4.f_hz, low: 9.0, high: 10.5, source: test}
"""


def test_sensitivity_shard_of_a_sheet_with_its_own_car(tmp_path):
    from railride.parameters import load_points, load_vehicle
    from railride.sensitivity import load_sheet
    from railride.studies import Evaluator
    from railride.track import by_name

    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", tmp_path / "Snakefile")
    for sub in ("config", "workflow", "data", "src"):
        shutil.copytree(ROOT / sub, tmp_path / sub, ignore=ignore, symlinks=True)
    sheet_path = tmp_path / "config" / "studies" / "fe_sensitivity.yaml"
    sheet_path.write_text(SHEET)
    studies = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["studies"]
    studies.update(sensitivity="config/studies/fe_sensitivity.yaml")
    (tmp_path / "test.yaml").write_text(yaml.safe_dump({"studies": studies}))
    target = "results/studies/sensitivity/shards/0.csv"
    cmd = [sys.executable, "-m", "snakemake", target, "--cores", "1"]
    cmd += ["--directory", str(tmp_path), "--configfile", "test.yaml"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]

    sheet = load_sheet(sheet_path)
    files = dict(sheet.files)
    assert files["points"] == "data/vehicles/fe_car_points.csv"  # beside the vehicle
    vehicle = load_vehicle(
        ROOT / files["vehicle"], ROOT / files["modes"], equipment=ROOT / files["equipment"]
    )
    points = load_points(ROOT / files["points"], vehicle)
    ev = Evaluator(
        vehicle,
        {p: points[p] for p in sheet.point_names},
        by_name("fra6"),
        np.asarray(sheet.speeds_kmh) / 3.6,
        (sheet.coherence,),
        sheet.definition,
        grid=sheet.grid,
    )
    design = pd.read_csv(tmp_path / "results" / "studies" / "sensitivity" / "design.csv")
    expected = ev.table(design[["scenario", *sheet.names]])
    got = pd.read_csv(tmp_path / target).set_index("scenario").loc[expected["scenario"]]
    np.testing.assert_allclose(got["index"].to_numpy(), expected["index"].to_numpy(), rtol=1e-9)
    assert expected["index"].nunique() == len(expected)  # the parameters do change the index


def test_a_sheet_names_its_car_whole(tmp_path):
    """The sheet's files: modes/points default beside the vehicle; modes or equipment
    without a vehicle is refused, naming the keys; no file keys: the pipeline's car."""
    import pytest

    from railride.sensitivity import load_sheet

    head = SHEET.split("n: 4\n")[1]
    p = tmp_path / "s.yaml"
    p.write_text("equipment: data/vehicles/fe_car_equipment.csv\nn: 4\n" + head)
    with pytest.raises(ValueError, match=r"\['equipment'\] given without vehicle"):
        load_sheet(p)
    p.write_text("vehicle: cars/x.csv\nn: 4\n" + head)
    assert load_sheet(p).files == (
        ("vehicle", "cars/x.csv"),
        ("modes", "cars/x_modes.csv"),
        ("points", "cars/x_points.csv"),
    )
    p.write_text("n: 4\n" + head)
    assert load_sheet(p).files == ()


STUDY = """
description: the FE car with and without its transformer
defaults:
  vehicle: data/vehicles/fe_car.csv
  modes: data/vehicles/fe_car_modes.unv
  point_names: [A]
  speeds_kmh: [300.0]
  coherence: partial
grid: {max_panel_hz: 4.0, relative_panel: 0.2, order: 4}
scenarios:
  - {scenario: bare}
  - {scenario: transformer, equipment: data/vehicles/fe_car_equipment.csv}
"""


def test_a_study_sheet_with_a_uff_mode_set_and_equipment_runs_in_the_workflow(tmp_path):
    """The study schema takes modes: *.unv and equipment:; oracle: evaluate_scenario of the
    same sheet in-process (the workflow's rule calls it: equal to the CSV's %.10g)."""
    from railride.studies import evaluate_scenario, load_study

    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", tmp_path / "Snakefile")
    for sub in ("config", "workflow", "data", "src"):
        shutil.copytree(ROOT / sub, tmp_path / sub, ignore=ignore, symlinks=True)
    (tmp_path / "config" / "studies" / "fecar.yaml").write_text(STUDY)
    studies = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["studies"]
    studies.update(sheets=["fecar"])
    (tmp_path / "test.yaml").write_text(yaml.safe_dump({"studies": studies}))
    targets = [f"results/studies/fecar/{s}/sweep.csv" for s in ("bare", "transformer")]
    cmd = [sys.executable, "-m", "snakemake", *targets, "--cores", "1"]
    cmd += ["--directory", str(tmp_path), "--configfile", "test.yaml"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    study = load_study(tmp_path / "config" / "studies" / "fecar.yaml", tmp_path)
    values = {}
    for scenario, target in zip(study.scenarios, targets):
        got = pd.read_csv(tmp_path / target)["index"].to_numpy()
        ref = evaluate_scenario(scenario, tmp_path)["index"].to_numpy()
        np.testing.assert_allclose(got, ref, rtol=1e-9)
        values[scenario.name] = got[0]
    assert values["transformer"] < 0.6 * values["bare"]  # the absorber's effect (tutorial: 0.49)

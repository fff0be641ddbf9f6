"""Design studies through the workflow: a small study locally, a small sensitivity study's shards
through a real executor plugin, and the replication's files untouched.

Oracles: the executor's own record (each shard job was submitted by the cluster-generic plugin
to the profile's submit script, whose copies of the job scripts name the shard rule); the
sharded result equals the same evaluation done in-process; the replication's files are
byte-identical (SHA-256) before and after the study targets; the default target plans no study
job.
"""

import hashlib
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

ROOT = Path(__file__).resolve().parents[1]

TINY_SENSITIVITY = """
description: tiny design for the executor test
n: 4
seed: 7
shards: 2
speeds_kmh: [300.0]
coherence: partial
point_names: [E, F]
definition: wb_rms
confidence: 0.9
n_resamples: 20
grid: {max_panel_hz: 4.0, relative_panel: 0.2, order: 4}
parameters:
  - {name: ks, low: 1024000.0, high: 1536000.0, source: test}
  - {name: bending1.f_hz, low: 9.0, high: 10.2, source: test}
"""

TINY_STUDY = """
description: tiny study for the workflow test
defaults:
  point_names: [E, F]
  speeds_kmh: "250:300:25"
  grid: {}
grid: {max_panel_hz: 2.0, order: 4}
scenarios:
  - {scenario: nominal}
  - {scenario: soft, set: {ks: 1000000.0}}
"""


def _snakemake(
    tree: Path, *args: str, timeout: float = HANG_GUARD_S
) -> subprocess.CompletedProcess:
    # targets first: --configfile takes every following word
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        *args,
        "--directory",
        str(tree),
        "--configfile",
        "test.yaml",
    ]
    return subprocess.run(
        cmd, cwd=tree, capture_output=True, text=True, timeout=timeout, check=False
    )


def _hashes(res: Path) -> dict[str, str]:
    return {
        str(p.relative_to(res)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(res.rglob("*"))
        if p.is_file() and "studies" not in p.relative_to(res).parts
    }


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    dst = tmp_path_factory.mktemp("studies_wf")
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", dst / "Snakefile")
    for sub in ("config", "workflow", "data", "src"):
        shutil.copytree(ROOT / sub, dst / sub, ignore=ignore)
    (dst / "config" / "studies" / "tiny.yaml").write_text(TINY_STUDY.replace("  grid: {}\n", ""))
    (dst / "config" / "studies" / "tiny_sensitivity.yaml").write_text(TINY_SENSITIVITY)
    studies = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["studies"]
    studies.update(sheets=["tiny"], sensitivity="config/studies/tiny_sensitivity.yaml")
    (dst / "test.yaml").write_text(
        yaml.safe_dump(
            {
                "studies": studies,
                "grid": {"max_panel_hz": 1.0, "relative_panel": 0.2, "order": 4, "refine": 3},
            }
        )
    )
    return dst


@pytest.fixture(scope="module")
def replication(tree) -> dict[str, str]:
    """Cheap replication targets built first; their hashes."""
    proc = _snakemake(tree, "table3", "--cores", "2")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return _hashes(tree / "results")


@pytest.fixture(scope="module")
def executed(tree, replication):
    """The sensitivity study through the cluster-generic executor, then a study locally."""
    proc = _snakemake(
        tree,
        "sensitivity",
        "--profile",
        "workflow/profiles/cluster-generic-local",
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    local = _snakemake(tree, "study_tiny", "--cores", "2")
    assert local.returncode == 0, local.stderr[-3000:]
    return proc


def test_shards_went_through_the_executor(tree, executed):
    log = tree / ".snakemake" / "cluster-local"
    submitted = (log / "submitted.txt").read_text().splitlines()
    assert len(submitted) == 2  # the two shards; design and aggregate are localrules
    scripts = sorted(log.glob("local-*.sh"))
    assert len(scripts) == 2
    assert all("sensitivity_shard" in s.read_text() for s in scripts)
    assert "cluster-generic" in executed.stdout + executed.stderr
    for k in range(2):
        assert (tree / "results" / "studies" / "sensitivity" / "shards" / f"{k}.csv").is_file()


def test_sharded_values_equal_in_process_evaluation(tree, executed):
    from railride.parameters import load_points, load_vehicle
    from railride.sensitivity import design, load_sheet
    from railride.studies import Evaluator
    from railride.track import fra_class

    sheet = load_sheet(tree / "config" / "studies" / "tiny_sensitivity.yaml")
    out = tree / "results" / "studies" / "sensitivity"
    table = pd.read_csv(out / "design.csv")  # the design as the shards read it (%.10g)
    fresh = design(sheet.parameters, sheet.n, sheet.seed)
    np.testing.assert_allclose(table[sheet.names], fresh[sheet.names], rtol=1e-9)
    vehicle = load_vehicle(ROOT / "data" / "vehicles" / "shinkansen100.csv")
    points = load_points(ROOT / "data" / "vehicles" / "shinkansen100_points.csv", vehicle)
    ev = Evaluator(
        vehicle,
        {p: points[p] for p in sheet.point_names},
        fra_class(6),
        np.asarray(sheet.speeds_kmh) / 3.6,
        (sheet.coherence,),
        grid=sheet.grid,
    )
    expected = ev.table(table[["scenario", *sheet.names]])
    values = pd.read_csv(out / "values.csv").set_index("scenario")
    got = values.loc[expected["scenario"], "index_300_kmh"].to_numpy()
    np.testing.assert_allclose(got, expected["index"].to_numpy(), rtol=1e-9)  # %.10g CSV
    idx = pd.read_csv(out / "indices.csv")
    assert set(idx["parameter"]) == {"ks", "bending1.f_hz"} and len(idx) == 2
    assert (out / "indices.png").read_bytes().startswith(b"\x89PNG")


def test_study_outputs(tree, executed):
    out = tree / "results" / "studies" / "tiny"
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["scenario"]) == ["nominal", "soft"]
    assert set(summary["point"]) <= {"E", "F"}
    worst = pd.read_csv(out / "worst_by_speed.csv")
    sweep = pd.read_csv(out / "soft" / "sweep.csv")
    # the worst point at each speed is the maximum over the points of that scenario's sweep
    top = sweep.groupby("v_kmh")["index"].max().to_numpy()
    np.testing.assert_array_equal(worst[worst["scenario"] == "soft"]["index"].to_numpy(), top)
    assert (out / "summary.png").read_bytes().startswith(b"\x89PNG")
    assert not list((tree / "results").rglob("*.tmp*"))


def test_replication_untouched_and_default_target_plans_no_study(tree, replication, executed):
    assert _hashes(tree / "results") == replication
    proc = _snakemake(tree, "--cores", "2", "-n")  # rule all
    assert proc.returncode == 0, proc.stderr[-2000:]
    text = proc.stdout + proc.stderr
    for rule in ("study_", "sensitivity", "floor_map", "charts"):
        assert f"rule {rule}" not in text, rule
    assert "rule table3" not in text  # built before the studies and still up to date
    # (the dry run does plan the rest: the figure batches of the default target)
    assert "rule figures:" in text

"""Bad workflow configurations: refused when the Snakefile loads, naming the config key.

Oracle: the contract of workflow/scripts/_config_check.py (the checks the JSON schema cannot
express): each bad value raises ConfigError whose message names the key, the value and what
is expected, and the shipped config/config.yaml passes. One case runs ``snakemake -n`` on a
copy of the workflow to show the check stops the run before any job, without a traceback.
"""

import copy
import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "workflow" / "scripts"))
from _config_check import ConfigError, check_config, check_schema

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
VEHICLES = ROOT / "data" / "vehicles"


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    monkeypatch.chdir(ROOT)  # the config's paths are relative to the workflow's directory


def _set(config, key, value):
    node = config
    *path, last = key.split(".")
    for part in path:
        node = node[part]
    node[last] = value
    return config


def _file(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def _vehicle_without_width(tmp_path):
    lines = (VEHICLES / "shinkansen100.csv").read_text().splitlines(keepends=True)
    return _file(tmp_path, "v.csv", "".join(x for x in lines if not x.startswith("width,")))


def _narrow_spectrum(tmp_path):
    lines = (ROOT / "data" / "track" / "example_user_spectrum.csv").read_text().splitlines()
    rows = [x for x in lines if x and x[0].isdigit() and 0.01 <= float(x.split(",")[0]) <= 1.0]
    return _file(tmp_path, "narrow.csv", "\n".join([lines[5], *rows]) + "\n")


HEADER = "n_cyc_per_m,vertical_m2_per_cyc_per_m,cross_level_m2_per_cyc_per_m\n"
MODES = "kind,order,f_hz,zeta\nbending,1,9.84,0.012\nbending,2,15.12,0.003\ntorsion,1,13.42,0.011\n"

# key -> value (or a function of tmp_path giving it), words the message must contain
CASES = {
    "psd.v_kmh nan": ("psd.v_kmh", math.nan, ["'psd.v_kmh' = nan", "finite"]),
    "fig05 speed nan": ("fig05.speeds_kmh", [180.0, math.nan], ["'fig05.speeds_kmh[1]' = nan"]),
    "mode mark inf": ("mode_marks", [{"f_hz": math.inf, "label": "x"}], ["'mode_marks[0].f_hz' = inf"]),
    "step 1e-6": ("ride.speeds.step_m_s", 1e-6, ["'ride.speeds.step_m_s' = 1e-06", "85000002 speeds", "at most 100000"]),
    "speed above 600 km/h": ("ride.speeds.max_m_s", 169.0, ["'ride.speeds.max_m_s' = 169.0", "<= 166.667 m/s (600 km/h"]),
    "speeds min > max": ("ride.speeds.min_m_s", 120.0, ["'ride.speeds.min_m_s' = 120.0", "< ride.speeds.max_m_s = 110.0"]),
    "psd band reversed": ("psd.f_min_hz", 30.0, ["'psd.f_min_hz' = 30.0", "< psd.f_max_hz = 25.0"]),
    "fig09 band empty": ("fig09.f_min_hz", 100.0, ["'fig09.f_min_hz' = 100.0", "< fig09.f_max_hz"]),
    "point not in file": ("fig07.points", ["A", "Z"], ["'fig07.points'", "['Z']", "shinkansen100_points.csv", "A, B, C"]),
    "single point not in file": ("fig10.point", "G", ["'fig10.point' = 'G'", "['G']"]),
    "mode order not in file": ("table3.mode", {"kind": "bending", "order": 3}, ["'table3.mode'", "'order': 3", "shinkansen100_modes.csv", "bending 1, 2"]),
    "torsion 2 not in file": ("table3.mode", {"kind": "torsion", "order": 2}, ["'table3.mode'", "torsion 1"]),
    "vehicle file missing": ("vehicle", "data/vehicles/nothing.csv", ["'vehicle'", "nothing.csv: file not found"]),
    "vehicle without width": ("vehicle", _vehicle_without_width, ["'vehicle'", "['width']"]),
    "modes file mode at 1e12 Hz": ("modes", lambda t: _file(t, "m.csv", MODES.replace("13.42", "1e12")), ["'modes'", "m.csv: row 4", "'f_hz'"]),
    "modes file text": ("modes", lambda t: _file(t, "m.csv", MODES.replace("0.012", "low")), ["'modes'", "m.csv: row 2", "'zeta' = 'low'"]),
    "points file off the floor": ("points", lambda t: _file(t, "p.csv", "name,x_m,y_m\nA,12.25,50\n"), ["'points'", "p.csv: row 2", "'y_m' = 50.0"]),
    "spectrum too narrow": ("spectrum", _narrow_spectrum, ["'spectrum'", "ride.f_min_hz-ride.f_max_hz at ride.speeds", "needs n = f/v from 0.000909"]),
    "spectrum with text": ("spectrum", lambda t: _file(t, "s.csv", HEADER + "1e-4,1,1\n1e2,one,1\n"), ["'spectrum'", "s.csv", "line 3", "'one'"]),
    "reading unknown word": ("readings.figures_at", "best", ["readings.figures_at = 'best'", "'default', 'pipeline'"]),
    "reading unknown factor": ("readings.figures_at", {"speed": "1"}, ["readings.figures_at.speed", "unknown factor", "direction, y_side_m"]),
    "reading unknown level": ("readings.figures_at", {"arm_b_m": 3.3}, ["readings.figures_at.arm_b_m = 3.3", "expected one of 1.1, 2.2"]),
    "reading level a list": ("readings.figures_at", {"direction": ["leading"]}, ["readings.figures_at.direction = ['leading']", "leading"]),
    "reading a list": ("readings.figures_at", ["default"], ["readings.figures_at = ['default']", "not list"]),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_config_is_refused_naming_the_key(tmp_path, case):
    key, value, words = CASES[case]
    value = value(tmp_path) if callable(value) else value
    config = _set(copy.deepcopy(CONFIG), key, value)
    with pytest.raises(ConfigError) as err:
        check_config(config)
    message = str(err.value)
    for word in words:
        assert word in message, (word, message)


def test_shipped_config_and_example_spectrum_pass():
    check_config(copy.deepcopy(CONFIG))
    check_config(_set(copy.deepcopy(CONFIG), "spectrum", "data/track/example_user_spectrum.csv"))
    for ok in ("default", "pipeline", {"y_side_m": 1.1, "direction": "trailing"}):
        check_config(_set(copy.deepcopy(CONFIG), "readings.figures_at", ok))


def _tree(tmp_path):
    tree = tmp_path / "wf"
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake", "results")
    tree.mkdir()
    shutil.copy2(ROOT / "Snakefile", tree / "Snakefile")
    for sub in ("config", "workflow", "data", "src"):
        shutil.copytree(ROOT / sub, tree / sub, ignore=ignore)
    return tree


def test_snakemake_stops_before_any_job(tmp_path):
    tree = _tree(tmp_path)
    ride = copy.deepcopy(CONFIG["ride"])
    ride["speeds"]["step_m_s"] = 1e-6
    (tree / "bad.yaml").write_text(yaml.safe_dump({"ride": ride}))
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", "bad.yaml"],
        cwd=tree,
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        check=False,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-2000:]
    assert "config key 'ride.speeds.step_m_s' = 1e-06" in out, out[-2000:]
    assert "Traceback" not in out and "_config_check.py" not in out, out[-2000:]
    assert not (tree / "results").exists()


def test_a_bad_study_sheet_stops_snakemake_before_any_job(tmp_path):
    # Before, the sheets were parsed but their scenarios not loaded when the Snakefile loaded
    # (an unknown `set` key, cs = -1, F.y_m = 5 and point_names [Z] all passed `snakemake -n`,
    # and the job then failed). Now load_study checks every scenario at load.
    tree = _tree(tmp_path)
    sheet = yaml.safe_load((tree / "config" / "studies" / "damping.yaml").read_text())
    sheet["scenarios"].append({"scenario": "bad", "set": {"cs": -1.0}})
    (tree / "config" / "studies" / "damping.yaml").write_text(yaml.safe_dump(sheet))
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "study_damping"],
        cwd=tree,
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        check=False,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0, out[-2000:]
    assert "study 'damping', scenario 'bad'" in out and "'cs'" in out, out[-2000:]
    assert "-1.0: expected >= 0 N s/m" in out, out[-2000:]
    assert not (tree / "results").exists()


SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


@pytest.mark.parametrize(
    "key, value, match",
    [
        ("ride_index", "bogus", r"key 'ride_index': 'bogus' is not one of"),
        ("ride.speeds.step_m_s", "fast", r"key 'ride.speeds.step_m_s': 'fast' is not of type"),
        ("fig07.points", [], r"key 'fig07.points'"),
    ],
)
def test_the_schema_check_names_the_key(key, value, match):
    # Oracle: the schema's own types and enums (workflow/schemas/config.schema.yaml); the
    # shipped config passes
    check_schema(CONFIG, SCHEMA)
    bad = copy.deepcopy(CONFIG)
    _set(bad, key, value)
    with pytest.raises(ConfigError, match=match):
        check_schema(bad, SCHEMA)


def test_parsing_the_workflow_imports_no_pandas():
    """The Snakefile's checks run in every invocation before any job: snakemake.utils.validate
    imported pandas (~0.3 s) to ask whether the config is a data frame."""
    code = (
        "import runpy, sys; sys.argv = ['snakemake', '-n', '--quiet', 'all']; rc = 0\n"
        "try:\n    runpy.run_path({!r}, run_name='__main__')\n"
        "except SystemExit as e:\n    rc = e.code\n"
        "print(rc, 'pandas' in sys.modules)"
    ).format(str(Path(sys.executable).with_name("snakemake")))
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        check=False,
    )
    assert out.stdout.strip().splitlines()[-1] in ("0 False", "None False"), out.stderr[-2000:]

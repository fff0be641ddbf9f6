"""The built wheel works on its own: installed into a fresh venv, run outside the checkout.

Oracle: the package's own behaviour in the checkout. The installed copy must import from the
new venv (its ``__file__`` there, not in the checkout), find its data files (the claims table
has the checkout's rows, the modes command names the same 20 modes) and run ``modes``, ``psd``
and ``sweep`` from a folder that is not the checkout. A data file left out of the wheel, or a
path computed from the source tree, fails here and nowhere else.

Fast set-up: the fresh venv has no pip and no packages; a ``.pth`` file in its site-packages
lists the project venv's site-packages, so numpy & co. import from there. A path line in a
``.pth`` file is only added to ``sys.path``; the ``.pth`` files in that folder are not
processed, so the checkout's editable install (``__editable__.railride-*.pth``) does not
reach the new venv. The wheel is built from a copy of the sources (no stale ``build/`` of the
checkout can leak into it) and installed with the project's pip (``--python``, no index).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

ROOT = Path(__file__).resolve().parents[1]
#: What the wheel is built from (all that pyproject.toml reads).
SOURCES = ("pyproject.toml", "README.md", "LICENSE", "src")


def _run(cmd: list[str], cwd: Path, env: dict | None = None) -> str:
    done = subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=HANG_GUARD_S, check=False
    )
    assert done.returncode == 0, f"{cmd}\nstdout:\n{done.stdout}\nstderr:\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict:
    """A fresh venv with the wheel installed: its python, its railride script, a work folder."""
    base = tmp_path_factory.mktemp("wheel")
    src = base / "src"
    src.mkdir()
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(
                ROOT / name,
                src / name,
                ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "*.pyc"),
            )
        else:
            shutil.copy2(ROOT / name, src / name)
    pip = [sys.executable, "-m", "pip"]
    _run([*pip, "wheel", str(src), "--no-deps", "-q", "-w", str(base / "dist")], cwd=base)
    (wheel,) = (base / "dist").glob("railride-*.whl")

    venv = base / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)], cwd=base)
    python = venv / "bin" / "python"
    purelib = Path(
        _run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"], base
        ).strip()
    )
    (purelib / "project_deps.pth").write_text(sysconfig.get_path("purelib") + "\n")
    _run(
        [*pip, "--python", str(python), "install", "--no-deps", "--no-index", "-q", str(wheel)],
        base,
    )

    work = base / "work"  # outside the checkout; nothing of it on the path
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["MPLBACKEND"] = "Agg"
    return {
        "python": python,
        "railride": venv / "bin" / "railride",
        "work": work,
        "env": env,
        "venv": venv,
    }


def _railride(inst: dict, *args: str) -> str:
    return _run([str(inst["railride"]), *args], cwd=inst["work"], env=inst["env"])


def test_wheel_imports_from_the_new_venv_and_finds_its_data(installed):
    code = (
        "import railride, railride.replication.claims as v, railride.datafiles as d;"
        "print(railride.__file__); print(len(v.load_claims())); print(d.data_dir())"
    )
    out = _run([str(installed["python"]), "-c", code], installed["work"], installed["env"])
    module_file, n_claims, data_dir = out.split("\n")[:3]
    venv = installed["venv"].resolve()
    assert Path(module_file).resolve().is_relative_to(venv)
    assert Path(data_dir).resolve().is_relative_to(venv)
    assert int(n_claims) == len(pd.read_csv(ROOT / "data/targets/claims.csv"))


def test_wheel_cli_modes_psd_sweep_outside_the_checkout(installed):
    vehicle = _railride(installed, "data", "vehicles/shinkansen100.csv").strip()
    assert Path(vehicle).resolve().is_relative_to(installed["venv"].resolve())

    _railride(installed, "modes", "--vehicle", vehicle, "--out", "modes.csv")
    modes = pd.read_csv(installed["work"] / "modes.csv")
    assert len(modes) == 20
    assert modes["name"].str.contains("bending").sum() == 2
    assert modes["name"].str.contains("torsion").sum() == 1

    _railride(installed, "psd", "--vehicle", vehicle, "--points", "A;F", "--out", "psd.csv")
    psd = pd.read_csv(installed["work"] / "psd.csv")
    assert set(psd["point"]) == {"A", "F"} and (psd["psd_m2_s4_per_hz"] > 0).all()

    _railride(
        installed,
        "sweep",
        "--vehicle",
        vehicle,
        "--speeds-kmh",
        "270,300",
        "--points",
        "F",
        "--coherence",
        "partial",
        "--out",
        "sweep.csv",
    )
    sweep = pd.read_csv(installed["work"] / "sweep.csv")
    assert sorted(sweep["v_kmh"]) == [270, 300] and (sweep["index"] > 0).all()


def test_wheel_sweep_without_vehicle_uses_the_packaged_car(installed):
    # Oracle: the same sweep with --vehicle naming the installed data file (the same bytes).
    args = ("--points", "F", "--speeds-kmh", "300", "--out")
    _railride(installed, "sweep", *args, "default.csv")
    vehicle = _railride(installed, "data", "vehicles/shinkansen100.csv").strip()
    _railride(installed, "sweep", "--vehicle", vehicle, *args, "named.csv")
    default = (installed["work"] / "default.csv").read_text()
    assert default.startswith("body,spectrum,coherence,point,") and default.count("\n") == 4
    assert default == (installed["work"] / "named.csv").read_text()


@pytest.mark.parametrize("modes", ["_modes.unv", "_modes.csv"], ids=["uff", "csv"])
def test_wheel_sweeps_the_shipped_fe_car_from_uff_and_equipment(installed, modes):
    """The example FE car body ships (its UFF and mode-set CSV files included) and sweeps from
    the fresh install; oracle: the same command in the checkout (print precision)."""
    from railride import cli

    files = {
        key: _railride(installed, "data", f"vehicles/fe_car{suffix}").strip()
        for key, suffix in (
            ("vehicle", ".csv"),
            ("modes", modes),
            ("equipment", "_equipment.csv"),
        )
    }
    tail = ["--points", "A;E", "--speeds-kmh", "300", "--out"]
    _railride(
        installed,
        "sweep",
        *(a for k, v in files.items() for a in (f"--{k}", v)),
        *tail,
        "sweep.csv",
    )
    got = pd.read_csv(installed["work"] / "sweep.csv")
    ref_args = [f"--{k}={ROOT / 'data/vehicles' / Path(v).name}" for k, v in files.items()]
    ref_out = installed["work"] / "ref.csv"
    assert cli.main(["sweep", *ref_args, *tail, str(ref_out)]) == 0
    ref = pd.read_csv(ref_out)
    np.testing.assert_allclose(got["index"], ref["index"], rtol=1e-9)


def test_wheel_cli_measured_data_commands_outside_the_checkout(installed):
    """simulate --out-profile, track --profile, simulate --profile and comfort --record from the
    installed copy. Oracle: the checkout's library on the files the installed copy wrote (the
    same code: equal to the printing precision of the CSV, 10 digits)."""
    from railride import profile, records

    vehicle = _railride(installed, "data", "vehicles/shinkansen100.csv").strip()
    common = ["--vehicle", vehicle, "--speed-kmh", "300", "--points", "C"]
    _railride(installed, "simulate", *common, "--duration-s", "60", "--out-profile", "rails.csv")
    _railride(installed, "track", "--profile", "rails.csv", "--out", "spectrum.csv")
    _railride(installed, "simulate", *common, "--profile", "rails.csv", "--out", "ride.csv.gz")
    _railride(installed, "comfort", "--record", "ride.csv.gz", "--out", "comfort.csv")
    work = installed["work"]
    spectrum = pd.read_csv(work / "spectrum.csv")
    est = profile.estimate(profile.read_profile(work / "rails.csv"))
    assert len(spectrum) == est.n_cyc_per_m.size
    assert spectrum["vertical_m2_per_cyc_per_m"].to_numpy() == pytest.approx(est.vertical, rel=1e-9)
    table = pd.read_csv(work / "comfort.csv").set_index("quantity")["value"]
    (ev,) = records.evaluate_file(work / "ride.csv.gz")
    assert table["N_MVZ"] == pytest.approx(ev.values["N_MVZ"][0], rel=1e-9)
    assert table["n_blocks"] == ev.values["n_blocks"][0] > 0

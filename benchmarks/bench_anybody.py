"""Imported mode sets and equipment (issue 21): FE-beam convergence and the cost of a sweep.

1. FE beam of the paper's car (railride.febeam, 2 bending + 1 torsion modes, consistent mass,
   free-free) written as the mode-set CSV and imported: frequency errors against Eq. 2's closed
   form and the bar's m f_t1, and the ride index at A-F against the analytic model with the
   uniform beam's 2nd bending frequency, as the mesh is refined.
2. Sweep cost: the paper car (3 flexible modes) against an FE set of 20 imported modes (14
   bending + 6 torsion) with two equipment bodies; same grid rule (ride_grid: refined at the
   model's poles, panels for the slowest speed), 307 speeds (90:396:1 km/h) x 6 points x 3
   coherence models; model build + grid + sweep, median of 7.

    .venv/bin/python benchmarks/bench_anybody.py
"""

from __future__ import annotations

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from _setup import git_state, inputs

from railride import track
from railride.beam import bending_roots
from railride.equipment import Equipment, mount_for
from railride.febeam import beam_matrices, fe_mode_set, free_free_modes, torsion_matrices
from railride.model import build_model
from railride.modeset import load_mode_set, write_mode_csv
from railride.parameters import with_overrides
from railride.ride import ride_grid, ride_sweep

if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


def sweep(vehicle, points, spectrum, speeds):
    model = build_model(vehicle)
    grid = ride_grid(model, v_min_m_s=speeds.min())
    return ride_sweep(model, grid, points, spectrum, speeds, track.COHERENCE_MODELS), grid.size


def main() -> None:
    vehicle, points, spectrum, _ = inputs()
    print(f"# repository state: {git_state()}")
    r = bending_roots(2)
    f1 = vehicle.modes_of("bending")[0].f_hz
    ref_vehicle = with_overrides(vehicle, {"bending2.f_hz": f1 * (r[1] / r[0]) ** 2})
    speeds = np.array([200.0, 300.0]) / 3.6
    ref = sweep(ref_vehicle, points, track.by_name("paper_table1"), speeds)[0]["index"].to_numpy()
    exact_b = f1 * (r / r[0]) ** 2
    exact_t = vehicle.modes_of("torsion")[0].f_hz
    print(
        "\n| elements | h (m) | f_b1 rel. error | f_b2 rel. error | f_t1 rel. error | "
        "index A-F max rel. error (200, 300 km/h) | ratio to the previous |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|")
    prev = None
    with tempfile.TemporaryDirectory() as tmp:
        for n in (7, 14, 28, 56, 112, 224):
            table, props = fe_mode_set(vehicle, n, 2, 1)
            x = np.linspace(0, vehicle.L, n + 1)
            fb = free_free_modes(*beam_matrices(x, props.ei_n_m2, props.rho_a_kg_m))[0][2:4]
            ft = free_free_modes(*torsion_matrices(x, props.gj_n_m2, props.rho_j_kg_m))[0][1]
            path = Path(tmp) / f"fe{n}.csv"
            write_mode_csv(table, path)
            ms = load_mode_set(path)
            v = replace(vehicle, modes=(), mode_set=ms)
            try:
                got = sweep(v, points, track.by_name("paper_table1"), speeds)[0]["index"]
                err = float(np.max(np.abs(got.to_numpy() / ref - 1)))
                ratio = "" if prev is None else f"{prev / err:.2f}"
                prev = err
                text = f"{err:.3e}"
            except ValueError as exc:  # 7 elements: nodes every 3.5 m miss point A at 12.25 m
                text, ratio = f"({str(exc)[:40]}...)", ""
            eb = fb / exact_b - 1
            print(
                f"| {n} | {vehicle.L / n:.4g} | {eb[0]:.3e} | {eb[1]:.3e} | "
                f"{ft / exact_t - 1:.3e} | {text} | {ratio} |"
            )

    # ---- sweep cost
    speeds = np.arange(90.0, 396.5, 1.0) / 3.6
    table, _ = fe_mode_set(vehicle, 56, 14, 6, rigid=False)
    ms = table.to_mode_set("FE 20 modes")
    bodies = (
        Equipment("transformer", 12.25, 0.0, 3000.0, *mount_for(3000.0, 8.5, 0.1)),
        Equipment("tank", 6.0, -0.8, 800.0, *mount_for(800.0, 12.0, 0.05)),
    )
    imported = replace(vehicle, modes=(), mode_set=ms, equipment=bodies)
    rows = []
    for label, veh in (("paper car (3 modes)", vehicle), ("20 FE modes + 2 bodies", imported)):
        times = []
        for _ in range(7):
            t0 = time.perf_counter()
            _, size = sweep(veh, points, spectrum, speeds)
            times.append(time.perf_counter() - t0)
        rows.append((label, build_model(veh).n_dof, size, statistics.median(times)))
    print("\n| car body | DOFs | grid frequencies | sweep (s, median of 7) | ratio |")
    print("|---|---:|---:|---:|---:|")
    for label, dofs, size, t in rows:
        print(f"| {label} | {dofs} | {size} | {t:.3f} | {t / rows[0][3]:.2f} |")


if __name__ == "__main__":
    main()

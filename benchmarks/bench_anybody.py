"""Imported mode sets and equipment (issue 21): FE-beam convergence and the cost of a sweep.

1. FE beam of the paper's car (railride.febeam, 2 bending + 1 torsion modes, consistent mass,
   free-free) written as the mode-set CSV and imported: frequency errors against Eq. 2's closed
   form and the bar's m f_t1, and the ride index at A-F against the analytic model with the
   uniform beam's 2nd bending frequency, as the mesh is refined.
2. Sweep cost: the paper car (3 flexible modes) against an FE set of 20 imported modes (14
   bending + 6 torsion) with two equipment bodies; same grid rule (ride_grid: refined at the
   model's poles, panels for the slowest speed), 307 speeds (90:396:1 km/h) x 6 points x 3
   coherence models; model build + grid + sweep, median of 15 runs interleaved between the
   two cars after a warm-up run of each, wall and CPU time (CPU time is the figure to trust
   on a shared machine). The 20-mode set is imported: written as UFF and read back
   (load_mode_set), as a user's file would be; its reading is timed apart.
3. Interpolation error: the paper car's analytic shapes (Eq. 2 bending, y cos(m pi x / L)
   torsion) sampled on a node grid (the issue's 0.5 m x five lines, then both spacings
   halved together), imported: the largest shape error at the floor points A-F and the
   spring seats (relative to each mode's largest nodal value) against the stated bound
   R^2 / 2 M2, and the ride index at A-F against the analytic model's (200, 300 km/h,
   Table 1 spectrum, partial coherence).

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
from railride.beam import bending_roots, bending_shape, torsion_shape
from railride.equipment import Equipment, mount_for
from railride.febeam import beam_matrices, fe_mode_set, free_free_modes, torsion_matrices
from railride.model import build_model
from railride.modeset import (
    load_mode_set,
    sample_beam_modes,
    write_mode_csv,
    write_mode_uff,
)
from railride.parameters import with_overrides
from railride.ride import ride_grid, ride_sweep

if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


#: Timed runs of each sweep (after one warm-up run each).
REPEATS = 15


def sweep(vehicle, points, spectrum, speeds):
    model = build_model(vehicle)
    grid = ride_grid(model, v_min_m_s=speeds.min())
    return ride_sweep(model, grid, points, spectrum, speeds, track.COHERENCE_MODELS), grid.size


def _exact_and_m2(vehicle, name, x, y, radius):
    """The analytic shape of mode ``name`` (b<n> or t<m>) at (x, y) and a bound on its second
    directional derivative within ``radius`` of it (bending X_n'' by central differences on a
    fine grid; torsion y T'' and T', the Hessian [[y T'', T'], [T', 0]])."""
    order, L = int(name[1:]), vehicle.L
    if name.startswith("b"):
        xs = np.linspace(max(0.0, x - radius), min(L, x + radius), 401)
        h = 1e-3
        d2 = (
            bending_shape(order, xs + h, L)
            - 2 * bending_shape(order, xs, L)
            + bending_shape(order, xs - h, L)
        ) / h**2
        return float(bending_shape(order, x, L)), float(np.max(np.abs(d2)))
    k = order * np.pi / L
    return float(y * torsion_shape(order, x, L)), float((abs(y) + radius) * k**2 + k)


def interpolation_table(vehicle, points) -> None:
    """Section 3: shape and index errors of the sampled analytic set against h."""
    speeds = np.array([200.0, 300.0]) / 3.6
    spectrum = track.by_name("paper_table1")
    ref = sweep_one(vehicle, points, spectrum, speeds)
    targets = [(p.x_m, p.y_m) for p in points.values()]
    targets += [(xb, s * vehicle.bs) for xb in vehicle.bogie_x for s in (1, -1)]
    print(
        "\n| nodes x lines | hx (m) | hy (m) | shape error max (rel.) | bound R^2/2 M2 max "
        "(rel.) | index A-F max rel. error | 2 x bound |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|")
    # the grid (0.5 m, five lines), then both spacings halved together from ~1 m
    for n, lines in ((49, 5), (25, 5), (51, 9), (101, 17), (201, 33)):
        y = np.linspace(-vehicle.width / 2, vehicle.width / 2, lines)
        ms = sample_beam_modes(vehicle, np.linspace(0, vehicle.L, n + 1), y)
        amp = np.abs(ms.shapes).max(axis=1)
        err = bound = 0.0
        for xp, yp in targets:
            got, r = ms.shape_at(xp, yp), ms.cell_radius(xp, yp)
            for k, name in enumerate(ms.names):
                exact, m2 = _exact_and_m2(vehicle, name, xp, yp, 2 * r)
                err = max(err, abs(got[k] - exact) / amp[k])
                bound = max(bound, r**2 / 2 * m2 / amp[k])
        got = sweep_one(replace(vehicle, modes=(), mode_set=ms), points, spectrum, speeds)
        e_index = float(np.max(np.abs(got / ref - 1)))
        print(
            f"| {n + 1} x {lines} | {vehicle.L / n:.4g} | {y[1] - y[0]:.4g} | {err:.2e} "
            f"| {bound:.2e} | {e_index:.2e} "
            f"| {2 * bound:.2e} |"
        )


def sweep_one(vehicle, points, spectrum, speeds) -> np.ndarray:
    """The partial-coherence index at ``points`` (m/s^2), speed-major."""
    model = build_model(vehicle)
    grid = ride_grid(model, v_min_m_s=speeds.min())
    return ride_sweep(model, grid, points, spectrum, speeds, "partial")["index"].to_numpy()


def main() -> None:
    vehicle, points, spectrum, _ = inputs()
    load0 = os.getloadavg()
    print(f"# repository state: {git_state()}; load average before: {load0[0]:.2f} (1 min)")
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
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fe20.unv"
        write_mode_uff(table, path)
        t0 = time.process_time()
        ms = load_mode_set(path)
        read_s = time.process_time() - t0
    assert ms.n_modes == 20
    bodies = (
        Equipment("transformer", 12.25, 0.0, 3000.0, *mount_for(3000.0, 8.5, 0.1)),
        Equipment("tank", 6.0, -0.8, 800.0, *mount_for(800.0, 12.0, 0.05)),
    )
    imported = replace(vehicle, modes=(), mode_set=ms, equipment=bodies)
    cars = (("paper car (3 modes)", vehicle), ("20 FE modes + 2 bodies", imported))
    wall = {label: [] for label, _ in cars}
    cpu = {label: [] for label, _ in cars}
    sizes = {}
    for rep in range(REPEATS + 1):  # interleaved, so a change of load hits both; first: warm-up
        for label, veh in cars:
            t0, c0 = time.perf_counter(), time.process_time()
            _, sizes[label] = sweep(veh, points, spectrum, speeds)
            if rep:
                wall[label].append(time.perf_counter() - t0)
                cpu[label].append(time.process_time() - c0)
    print(
        f"\n| car body | DOFs | grid frequencies | wall s (median of {REPEATS}) | CPU s (median "
        f"of {REPEATS}) | ratio (wall) | ratio (CPU) | CPU ratio of the minima |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    base = cars[0][0]
    for label, veh in cars:
        t, c = statistics.median(wall[label]), statistics.median(cpu[label])
        print(
            f"| {label} | {build_model(veh).n_dof} | {sizes[label]} | {t:.3f} | {c:.3f} "
            f"| {t / statistics.median(wall[base]):.2f} | {c / statistics.median(cpu[base]):.2f} "
            f"| {min(cpu[label]) / min(cpu[base]):.2f} |"
        )
    interpolation_table(vehicle, points)
    print(f"\nreading the 20-mode UFF file ({ms.node_ids.size} nodes): {read_s:.3f} s CPU")
    print(f"load average after: {os.getloadavg()[0]:.2f} (1 min)")


if __name__ == "__main__":
    main()

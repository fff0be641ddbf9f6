"""Timing of the ride-index speed sweep behind Figs 12-15 (issue #6, parts 2-4).

One process, one core, the same inputs for every method:

* 307 speeds, np.linspace(25, 110, 307) m/s (90-396 km/h) with the value nearest 83 m/s
  replaced by 83.0 exactly; 6 floor points A-F; rigid and flexible car body; the three
  coherence models; the paper's ride index ``wb_rms`` (EN 12299 Wb, 0.4-100 Hz); the config's
  track; the pipeline's grid ``ride_grid(model, 0.1, 100, v_min_m_s=25)`` with the config
  defaults (one per model; benchmarks/convergence.py: converged to ~1e-11).

(a) this project: ``ride_grid`` (poles, peak grid) -> ``ride_sweep`` with the three coherence
    models at once (pole-residue FRF once, then ``band_integrals_by_coherence``), i.e. what
    ``railride.replication.figures.ride_sweeps`` runs per model; the tidy DataFrame included;
(b) straightforward baseline: for every speed and frequency, a dense np.linalg.solve of the
    20x20 dynamic stiffness (8 right-hand sides), then for each coherence model the 8x8 input
    matrix (track.input_csd_matrix) and Eq. 21 H S H^H (response.output_psd_double_sum), in
    plain Python loops. Timed on 4 speeds and extrapolated linearly in the number of speeds
    (its cost is exactly proportional to it). The solve is shared by the three coherence
    models, which favours the baseline;
(c) the state-space model in python-control, control.ss(A, B, C, D) with acceleration outputs,
    ``frequency_response`` once per model on the same grid, then, per speed and coherence
    model, the 8x8 input matrix and Eq. 21 vectorised over frequency (numpy einsum) and the
    same quadrature: the equivalent computation with python-control's frequency response;
(c*) python-control's frequency response + this project's contraction: shows what the FRF
    alone is worth.

Also: peak memory (tracemalloc, ru_maxrss), the memory of a 10,000-speed sweep (blocking keeps
it bounded), where the time of (a) goes, and the wall time of ``snakemake --cores 2`` from a
clean results/ (a temporary copy of the tracked files; skip with --no-pipeline).

Run:  .venv/bin/python benchmarks/bench_sweep.py        (about 1.5 minutes)

Not a test: prints Markdown tables (copied into benchmarks/README.md).
"""

from __future__ import annotations

import os

_ALL_CPUS = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
_THREAD_VARS = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "NUMEXPR_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
)
_ENV_BEFORE = dict(os.environ)
for _var in _THREAD_VARS:
    os.environ[_var] = "1"
if _ALL_CPUS:  # pin to one core as well
    os.sched_setaffinity(0, {_ALL_CPUS[0]})

import argparse
import cProfile
import io
import pstats
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
import warnings
from pathlib import Path

import control
import numpy as np
from _setup import ROOT, git_state, inputs, outputs

from railride import track as trk
from railride.frf import omega
from railride.response import (
    WheelTransfer,
    band_integrals_by_coherence,
    output_psd_double_sum,
    wheel_transfer,
)
from railride.ride import DEFINITIONS, ride_grid, ride_index_weight, ride_sweep

DEFINITION = "wb_rms"
F_BAND = (0.1, 100.0)  # the pipeline's (config ride.f_min_hz, f_max_hz)
COHERENCES = trk.COHERENCE_MODELS  # ("correlated", "uncorrelated", "partial")
SPEEDS = np.linspace(25.0, 110.0, 307)
SPEEDS[np.argmin(np.abs(SPEEDS - 83.0))] = 83.0
I83 = int(np.flatnonzero(SPEEDS == 83.0)[0])
SUBSET = np.array(sorted({0, 102, I83, 306}))  # speeds timed with the baseline (b)
REPEATS = 7

VEHICLE, POINTS, SPEC, MODELS = inputs()
NAMES = tuple(POINTS)
TRANSFORM = DEFINITIONS[DEFINITION].from_mean_square


def grid_of(model):
    return ride_grid(model, *F_BAND, v_min_m_s=float(SPEEDS.min()))


# ------------------------------------------------------------------------------------ (a)
def project_sweep(speeds=SPEEDS):
    """This project's sweep; returns ({(model, coherence): (Nv, 6) index}, {model: grid})."""
    out, grids = {}, {}
    for mname, model in MODELS.items():
        grids[mname] = grid = grid_of(model)
        frame = ride_sweep(model, grid, POINTS, SPEC, speeds, COHERENCES, DEFINITION)
        for coh, part in frame.groupby("coherence"):
            out[mname, coh] = (
                part.pivot(index="v_m_s", columns="point", values="index")
                .loc[:, list(NAMES)]
                .to_numpy()
            )
    return out, grids


# ------------------------------------------------------------------------------------ (b)
def baseline(model, grid, speeds) -> dict:
    """Per speed, per frequency: dense solve, 8x8 input matrix, Eq. 21. Plain loops."""
    rows = np.array([model.body_vector(p.x_m, p.y_m) for p in POINTS.values()])
    q = grid.weights * ride_index_weight(DEFINITION, grid.f_hz)
    x = model.vehicle.wheelset_x
    K, M, C, D = model.K, model.M, model.C, model.D
    ms = {coh: np.zeros((len(speeds), len(rows))) for coh in COHERENCES}
    for iv, v in enumerate(speeds):
        for k, f in enumerate(grid.f_hz):
            w = 2.0 * np.pi * f
            x_d = np.linalg.solve(K - w * w * M + 1j * w * C, D)  # (n_dof, 8) receptance
            h = (-w * w) * (rows @ x_d)  # (n_out, 8) accelerance
            for coh in COHERENCES:
                s_in = trk.input_csd_matrix(SPEC, f, v, x, coh)  # (1, 8, 8)
                ms[coh][iv] += q[k] * output_psd_double_sum(h[None], s_in)[0]
    return {coh: TRANSFORM(m) for coh, m in ms.items()}


# ------------------------------------------------------------------------------------ (c)
def state_space(model, rows):
    """control.ss with x = [X, X'] and outputs the accelerations rows @ X''."""
    n = model.n_dof
    minv = np.linalg.inv(model.M)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ model.K, -minv @ model.C]])
    b = np.vstack([np.zeros_like(model.D), minv @ model.D])
    return control.ss(a, b, rows @ a[n:], rows @ b[n:])


def control_frf(model, grid) -> np.ndarray:
    """(Nf, n_out, 8) accelerances from python-control."""
    rows = np.array([model.body_vector(p.x_m, p.y_m) for p in POINTS.values()])
    resp = state_space(model, rows).frequency_response(
        omega(grid.f_hz)
    )  # sorts omega: grid is increasing
    return np.moveaxis(np.asarray(resp.complex), -1, 0)


def control_sweep(grids, speeds=SPEEDS) -> dict:
    """(c): python-control FRF, then Eq. 21 over the 8x8 input matrix per speed and coherence."""
    out = {}
    for mname, model in MODELS.items():
        grid = grids[mname]
        h = control_frf(model, grid)
        q = grid.weights * ride_index_weight(DEFINITION, grid.f_hz)
        x = model.vehicle.wheelset_x
        for coh in COHERENCES:
            ms = np.empty((len(speeds), len(NAMES)))
            for iv, v in enumerate(speeds):
                s_in = trk.input_csd_matrix(SPEC, grid.f_hz, v, x, coh)  # (Nf, 8, 8)
                ms[iv] = q @ output_psd_double_sum(h, s_in)
            out[mname, coh] = TRANSFORM(ms)
    return out


def control_fast_sweep(grids) -> dict:
    """(c*): python-control FRF + this project's contraction."""
    out = {}
    for mname, model in MODELS.items():
        grid = grids[mname]
        h = control_frf(model, grid)
        wt = WheelTransfer(
            grid.f_hz,
            NAMES,
            h[:, :, 0::2] + h[:, :, 1::2],
            h[:, :, 0::2] - h[:, :, 1::2],
            np.asarray(model.vehicle.wheelset_x, float),
            "acceleration",
        )
        ms = band_integrals_by_coherence(
            wt, grid, SPEC, SPEEDS, COHERENCES, weight=ride_index_weight(DEFINITION, grid.f_hz)
        )
        for coh in COHERENCES:
            out[mname, coh] = TRANSFORM(ms[coh])
    return out


# ------------------------------------------------------------------------------------ helpers
def timed(fn, *args, repeats=1):
    times, result = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        result = fn(*args)
        times.append(time.perf_counter() - t)
    return result, times


def rel(a, b) -> float:
    return float(np.max(np.abs(a / b - 1.0)))


def traced_peak(fn, *args) -> float:
    """Peak of Python/numpy allocations during fn(*args), MiB."""
    tracemalloc.start()
    fn(*args)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak / 2**20


def breakdown(grids) -> list[tuple[str, float]]:
    """Wall time of the pieces of (a), measured separately (best of 5)."""

    def best(fn):
        return min(timed(fn, repeats=5)[1])

    wts, weights = {}, {}

    def frf():
        for mname, m in MODELS.items():
            wts[mname] = wheel_transfer(m, grids[mname].f_hz, outputs(m, POINTS))

    def contraction():
        for mname in MODELS:
            g = grids[mname]
            band_integrals_by_coherence(
                wts[mname], g, SPEC, SPEEDS, COHERENCES, weight=weights[mname]
            )

    parts = [
        (
            "ride_grid: poles (eig of the 40x40 / 34x34 state matrix) + peak grid, 2 models",
            best(lambda: [grid_of(m) for m in MODELS.values()]),
        ),
        ("wheel_transfer (pole-residue FRF), 2 models", best(frf)),
        (
            "ride_index_weight (Wb on the grid), 2 models",
            best(
                lambda: weights.update(
                    {k: ride_index_weight(DEFINITION, grids[k].f_hz) for k in MODELS}
                )
            ),
        ),
    ]
    t_con = best(contraction)
    parts.append(("band_integrals_by_coherence (3 coherences x 307 speeds), 2 models", t_con))
    # inside the contraction: cProfile's own times of its helpers, scaled to the measured total
    prof = cProfile.Profile()
    prof.enable()
    contraction()
    prof.disable()
    stats = pstats.Stats(prof).stats
    own = {}
    groups = {"exp_into": "_phases"}  # the cos/sin helper belongs to the phases
    for (file, _line, func), (_cc, _nc, tt, _ct, _callers) in stats.items():
        key = groups.get(func, func) if "railride" in file else "numpy/builtins"
        own[key] = own.get(key, 0.0) + tt
    total = sum(own.values())
    labels = {
        "band_integrals_by_coherence": "spectra times phases, and the matrix product (own time)",
        "_phases": "phases: cos/sin of w base / v, then powers",
        "psd": "track spectra Sv, Sc (FRA form)",
        "_grouped_pair_products": "speed-independent pair products (once per model)",
    }
    for key, label in labels.items():
        if key in own:
            parts.append((f"  of which: {label}", own[key] / total * t_con))
    rest = total - sum(own.get(k, 0.0) for k in labels)
    parts.append(("  of which: the rest (checks, n = f/v, S/v, stacking)", rest / total * t_con))
    return parts


def profile_text(n_lines: int = 14) -> str:
    prof = cProfile.Profile()
    prof.enable()
    project_sweep()
    prof.disable()
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).strip_dirs().sort_stats("tottime").print_stats(n_lines)
    text = buf.getvalue()
    return text[text.find("   ncalls") :].rstrip()


def pipeline_wall_time() -> float:
    """``snakemake --cores 2`` in a temporary copy of the tracked files (clean results/), s."""
    files = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    snakemake = Path(sys.executable).with_name("snakemake")
    env = {k: v for k, v in _ENV_BEFORE.items() if k not in _THREAD_VARS}
    with tempfile.TemporaryDirectory() as tmp:
        for f in files:
            dst = Path(tmp) / f
            dst.parent.mkdir(parents=True, exist_ok=True)
            if (ROOT / f).is_file():
                shutil.copy2(ROOT / f, dst)
        t = time.perf_counter()
        subprocess.run(
            [str(snakemake), "--cores", "2", "-q"],
            cwd=tmp,
            env=env,
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            preexec_fn=(lambda: os.sched_setaffinity(0, set(_ALL_CPUS))) if _ALL_CPUS else None,
        )
        return time.perf_counter() - t


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--no-pipeline", action="store_true", help="skip the snakemake wall-time run"
    )
    args = parser.parse_args()
    t_start = time.perf_counter()
    warnings.simplefilter("error", RuntimeWarning)
    print(
        f"# Speed sweep: {SPEEDS.size} speeds ({SPEEDS[0] * 3.6:.0f}-{SPEEDS[-1] * 3.6:.0f} km/h, incl. "
        f"83.0 m/s at index {I83}) x {len(NAMES)} points x {len(MODELS)} models x {len(COHERENCES)} "
        f"coherence models, definition {DEFINITION!r} {DEFINITIONS[DEFINITION].band_hz} Hz"
    )
    print(
        f"# threads: OMP/OPENBLAS=1, affinity {sorted(os.sched_getaffinity(0))}; numpy {np.__version__}, "
        f"control {control.__version__}"
    )
    print(f"# repository state: {git_state()}")

    # (a) warm-up, then REPEATS timed runs
    (res_a, grids), _ = timed(project_sweep)
    (res_a, grids), t_a = timed(project_sweep, repeats=REPEATS)
    print(
        "# grids: "
        + ", ".join(
            f"{m} {g.size} points (widest panel {g.panel_hz:g} Hz)" for m, g in grids.items()
        )
    )

    # (b) on the subset, extrapolated
    res_b, t_b_sub = {}, 0.0
    for mname, model in MODELS.items():
        r, t = timed(baseline, model, grids[mname], SPEEDS[SUBSET])
        t_b_sub += t[0]
        for coh in COHERENCES:
            res_b[mname, coh] = r[coh]
    t_b = t_b_sub * SPEEDS.size / SUBSET.size

    # (c) all speeds, once; (c*) warm-up then REPEATS
    res_c, t_c = timed(control_sweep, grids)
    control_fast_sweep(grids)
    res_cs, t_cs = timed(control_fast_sweep, grids, repeats=REPEATS)

    d_ab = max(rel(res_a[k][SUBSET], res_b[k]) for k in res_a)
    d_ac = max(rel(res_a[k], res_c[k]) for k in res_a)
    d_acs = max(rel(res_a[k], res_cs[k]) for k in res_a)
    d_bc = max(rel(res_b[k], res_c[k][SUBSET]) for k in res_a)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB -> MiB on Linux

    mem_a = traced_peak(project_sweep)
    mem_c = traced_peak(control_sweep, grids, SPEEDS[:20])
    mem_b = traced_peak(baseline, MODELS["flexible"], grids["flexible"], SPEEDS[:1])
    many = np.linspace(20.0, 120.0, 10_000)
    t0 = time.perf_counter()
    mem_many = traced_peak(project_sweep, many)
    t_many = time.perf_counter() - t0  # includes tracemalloc's overhead

    ta, tc, tcs = statistics.median(t_a), t_c[0], statistics.median(t_cs)
    print()
    print(
        "| method | wall time, 1 core | ratio to (a) | max rel. diff. vs (a) | peak traced memory |"
    )
    print("|---|---|---|---|---|")
    print(
        f"| (a) railride: ride_grid + ride_sweep, 3 coherences at once (FRF and DataFrame incl.) | {ta:.3f} s "
        f"(median of {REPEATS}; min {min(t_a):.3f}, max {max(t_a):.3f}) | 1 | - | {mem_a:.1f} MiB |"
    )
    print(
        f"| (b) loops: np.linalg.solve 20x20 + 8x8 input matrix + Eq. 21 per speed and frequency | "
        f"{t_b:.0f} s (extrapolated from {t_b_sub:.1f} s for {SUBSET.size} speeds) | "
        f"{t_b / ta:.0f}x slower | {d_ab:.1e} ({SUBSET.size} speeds) | {mem_b:.1f} MiB (1 speed) |"
    )
    print(
        f"| (c) python-control frequency_response + Eq. 21 per speed, vectorised over frequency | "
        f"{tc:.2f} s (all speeds, once) | {tc / ta:.0f}x slower | {d_ac:.1e} (all speeds) | "
        f"{mem_c:.1f} MiB (20 speeds) |"
    )
    print(
        f"| (c*) python-control frequency_response + railride's contraction | {tcs:.3f} s (median of {REPEATS}) | "
        f"{tcs / ta:.1f}x slower | {d_acs:.1e} (all speeds) | - |"
    )
    print(
        f"| (a) with 10,000 speeds (20-120 m/s) | {t_many:.2f} s (under tracemalloc) | - | - | {mem_many:.1f} MiB |"
    )
    print()
    print(f"# max rel. diff. (b) vs (c) on the subset: {d_bc:.1e}")
    print(f"# process peak RSS (getrusage ru_maxrss) after the timed runs: {rss:.0f} MiB")
    targets = [
        ("(a) under 1 s on one core", ta < 1.0),
        (">= 100x faster than (b)", t_b / ta >= 100),
        (">= 10x faster than (c)", tc / ta >= 10),
        ("max rel. diff. < 1e-9", max(d_ab, d_ac, d_acs, d_bc) < 1e-9),
        ("peak memory < 1 GB", rss < 1024),
    ]
    for name, ok in targets:
        print(f"# target {name}: {'met' if ok else 'NOT met'}")

    print()
    print("## Where the time of (a) goes")
    print()
    print("| part | wall time |")
    print("|---|---|")
    for name, t in breakdown(grids):
        print(f"| {name} | {t * 1e3:.1f} ms |")
    t_ctl = min(timed(lambda: [control_frf(m, grids[k]) for k, m in MODELS.items()], repeats=3)[1])
    print(f"| (for (c), (c*)) python-control frequency_response, 2 models | {t_ctl * 1e3:.1f} ms |")
    print()
    print("cProfile of one run of (a), sorted by own time:")
    print()
    print("```")
    print(profile_text())
    print("```")
    if not args.no_pipeline:
        t_pipe = pipeline_wall_time()
        print(
            f"# snakemake --cores 2 from a clean results/ (temporary copy of the tracked files): {t_pipe:.1f} s; "
            f"target < 60 s: {'met' if t_pipe < 60 else 'NOT met'}"
        )
    print(f"# total benchmark time {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    main()

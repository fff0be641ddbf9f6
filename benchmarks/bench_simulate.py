"""Time-domain simulator (issue #11): speed and memory, and two statistical studies.

One process pinned to one core (thread variables set before numpy is imported). Inputs: the
paper's vehicle (flexible car body), floor points A-F, the config's track spectrum (FRA class 6),
partially correlated rails, 300 km/h, the default band 0.4-100 Hz and sample rate (4 f_max =
400 Hz, which at 300 km/h makes the 2.5 m wheelset offsets whole samples).

1. Timing (CPU time, ``time.process_time``; minimum of repeats) of ``simulate.run_track``
   (synthesis of both rails, pre-emphasis, modal recursion, 6 points) for 10 minutes and 1 hour
   of running; of the EN 12299 evaluation (``comfort_time``) and of writing the tidy file
   (CSV and CSV.gz) for the 10-minute record.
2. Memory of the 1-hour run: traced peak (tracemalloc) in this process, and the peak RSS
   (VmHWM) of a fresh child process that only imports railride and runs it.
3. The random error of a record against its formula: the mean square of the Wb-weighted
   acceleration over many seeds, random-phase (``ms_variance_random_phase``) and Gaussian
   (``ms_variance_gaussian``) synthesis, 300 km/h, 120 s records.
4. The Gaussian 95th-percentile factor of ``comfort.n_mv_from_psd`` (``p95_factor_gaussian``
   with the weighted PSD's effective bandwidth) against the measured 95th percentile of the
   5 s block r.m.s. values over the record's r.m.s., 1-hour Gaussian records, 3 speeds,
   A-F, partially correlated rails; with the order-statistic standard error of a percentile.

Run:  .venv/bin/python benchmarks/bench_simulate.py          (about 2 minutes; --quick: 1-2 only)

Not a test: prints Markdown tables (copied into benchmarks/README.md and docs/time_domain.md).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

import argparse
import math
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
from _setup import ROOT, git_state, inputs
from scipy import stats

from railride import comfort, simulate
from railride import track as trk
from railride.frf import omega
from railride.response import output_psd, wheel_transfer

VEHICLE, POINTS, SPEC, MODELS = inputs()
MODEL = MODELS["flexible"]
V = 300 / 3.6
COHERENCE = "partial"
REPEATS = 3


def cpu(fn, repeats=REPEATS):
    """Minimum CPU time (s) of ``fn()`` over ``repeats`` calls, and its last result."""
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return best, out


def run(record_s, seed=1, **kw):
    kw.setdefault("coherence", COHERENCE)
    return simulate.run_track(MODEL, SPEC, V, POINTS, record_s=record_s, seed=seed, **kw)


def timing():
    run(30.0)  # warm-up: imports, first modal form
    rows = []
    t10, r10 = cpu(lambda: run(600.0))
    rows.append(("run_track, 10 min, 6 points", t10, r10.n_samples))
    t60, r60 = cpu(lambda: run(3600.0), repeats=2)
    rows.append(("run_track, 1 h, 6 points", t60, r60.n_samples))
    tm, _ = cpu(lambda: simulate.modal_form(MODEL))
    rows.append(("modal_form (included in run_track)", tm, 0))
    tc, _ = cpu(lambda: simulate.comfort_time(r10))
    rows.append(("comfort_time (EN 12299), 10 min, 6 points", tc, r10.n_samples))
    with tempfile.TemporaryDirectory() as tmp:
        tw, _ = cpu(lambda: simulate.write_run(r10, Path(tmp) / "r.csv"), repeats=2)
        size = (Path(tmp) / "r.csv").stat().st_size
        tg, _ = cpu(lambda: simulate.write_run(r10, Path(tmp) / "r.csv.gz"), repeats=2)
        size_gz = (Path(tmp) / "r.csv.gz").stat().st_size
    rows.append((f"write_run CSV, 10 min ({size / 2**20:.0f} MiB)", tw, r10.n_samples))
    rows.append((f"write_run CSV.gz, 10 min ({size_gz / 2**20:.0f} MiB)", tg, r10.n_samples))
    print(f"\n## Timing (CPU s, minimum of repeats; fs = {r10.fs_hz:g} Hz)\n")
    print("| step | CPU time (s) | samples per point |")
    print("|---|---|---|")
    for name, t, n in rows:
        print(f"| {name} | {t:.3f} | {n or ''} |")
    ok = "met" if t10 < 2 and t60 < 10 else "NOT met"
    print(f"\nTargets 10 min < 2 s and 1 h < 10 s: {ok} ({t10:.2f} s, {t60:.2f} s).")
    return t10, t60


_CHILD = """
import os
for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[v] = "1"
import sys; sys.path.insert(0, {bench!r})
from _setup import inputs
from railride import simulate
_, points, spec, models = inputs()
def hwm():  # peak RSS of this process image in KiB (ru_maxrss would include the parent's)
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1])
simulate.run_track(models["flexible"], spec, 300 / 3.6, points, record_s=30.0, seed=1)
base = hwm()
simulate.run_track(models["flexible"], spec, 300 / 3.6, points, record_s=3600.0, seed=1)
print(base, hwm())
"""


def memory():
    tracemalloc.start()
    r = run(3600.0)
    traced = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    out = subprocess.run(
        [sys.executable, "-c", _CHILD.format(bench=str(ROOT / "benchmarks"))],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    base, peak = (int(x) / 1024 for x in out)
    result = r.values.nbytes / 2**20
    print("\n## Memory of the 1-hour run (6 points)\n")
    print("| measure | MiB |")
    print("|---|---|")
    print(f"| result array (N x 6 float64) | {result:.0f} |")
    print(f"| traced peak (tracemalloc, this process) | {traced:.0f} |")
    print(f"| child process peak RSS | {peak:.0f} |")
    print(f"| child process RSS after imports and a 30 s warm-up | {base:.0f} |")
    ok = "met" if peak * 2**20 < 500e6 else "NOT met"
    print(f"\nTarget < 500 MB: {ok} (peak RSS {peak:.0f} MiB).")


def _weighted_parts(f, coherence):
    rows = {k: MODEL.body_vector(p.x_m, p.y_m) for k, p in POINTS.items()}
    wt = wheel_transfer(MODEL, f, rows)
    phase = np.exp(-1j * omega(f)[:, None] * trk.delays(wt.wheel_x_m, V)[None, :])
    gc = np.einsum("fow,fw->fo", wt.common, phase)
    gd = np.einsum("fow,fw->fo", wt.diff, phase)
    n = trk.spatial_frequency(f, V)
    sv = trk.temporal_psd(SPEC.vertical(n), V)[:, None]
    sc = trk.temporal_psd(SPEC.cross_level(n), V)[:, None]
    w2 = (np.abs(comfort.weighting("Wb", f, "en12299")) ** 2)[:, None]
    if coherence == "partial":
        return w2 * np.abs(gc) ** 2 * sv, w2 * np.abs(gd) ** 2 * sc
    return w2 * np.abs((gc + gd) / 2) ** 2 * (sv + sc), w2 * np.abs((gc - gd) / 2) ** 2 * (sv + sc)


def scatter(n_seeds=40, record_s=120.0):
    f = np.linspace(0.4, 100.0, 99601)
    print(
        f"\n## Random error of the Wb r.m.s. over {n_seeds} seeds ({record_s:g} s records, 300 km/h)\n"
    )
    print(
        "Relative standard deviation of the mean square, measured over the seeds vs the formula.\n"
    )
    print("| rails | synthesis | formula | " + " | ".join(POINTS) + " |")
    print("|---|---|---|" + "---|" * len(POINTS))
    for coherence in ("uncorrelated", "partial"):
        ga, gb = _weighted_parts(f, coherence)
        ms = np.trapezoid(ga + gb, f, axis=0)
        for method in ("random_phase", "gaussian"):
            values = np.array(
                [
                    [
                        np.mean(simulate.weighted_steady(r.values[:, j], r.fs_hz) ** 2)
                        for j in range(len(POINTS))
                    ]
                    for r in (
                        run(record_s, seed=s, coherence=coherence, method=method)
                        for s in range(100, 100 + n_seeds)
                    )
                ]
            )
            measured = values.std(axis=0, ddof=1) / values.mean(axis=0)
            if method == "random_phase":
                var = simulate.ms_variance_random_phase(f, ga, gb, record_s)
                name = "(2/T) int Ga Gb"
            else:
                var = simulate.ms_variance_gaussian(f, ga + gb, record_s)
                name = "(1/T) int G^2"
            formula = np.sqrt(var) / ms
            # the standard deviation of n_seeds samples is itself uncertain by about 1/sqrt(2(n-1))
            cells = [f"{m:.4f} / {e:.4f}" for m, e in zip(measured, formula)]
            print(f"| {coherence} | {method} | {name} | " + " | ".join(cells) + " |")
    print(
        f"\n# cells: measured / formula; a sample standard deviation of {n_seeds} values is "
        f"uncertain by about {100 / math.sqrt(2 * (n_seeds - 1)):.0f} %"
    )


def p95_factor(speeds_kmh=(200.0, 300.0, 360.0), record_s=3600.0):
    f = np.linspace(0.4, 100.0, 99601)
    rows = {k: MODEL.body_vector(p.x_m, p.y_m) for k, p in POINTS.items()}
    wt = wheel_transfer(MODEL, f, rows)
    print(
        f"\n## Gaussian 95th-percentile factor vs simulated 5 s blocks ({record_s:g} s Gaussian "
        f"records, {COHERENCE} rails)\n"
    )
    print(
        "| v (km/h) | point | B_e (Hz) | k95 measured | k95 Gaussian | ratio | 1 SE (order statistic) |"
    )
    print("|---|---|---|---|---|---|---|")
    ratios, z = [], []
    for v_kmh in speeds_kmh:
        v = v_kmh / 3.6
        r = simulate.run_track(
            MODEL,
            SPEC,
            v,
            POINTS,
            record_s=record_s,
            seed=21,
            coherence=COHERENCE,
            method="gaussian",
        )
        td = simulate.comfort_time(r)
        psd = output_psd(wt, SPEC, v, COHERENCE)
        for j, name in enumerate(POINTS):
            b_e = comfort.effective_bandwidth(f, psd[:, j], "Wb", (0.4, 100.0), "en12299")
            nu = 2 * b_e * comfort.BLOCK_S
            k95 = comfort.p95_factor_gaussian(b_e)
            density = stats.chi2.pdf(k95**2 * nu, nu) * nu * 2 * k95
            se = math.sqrt(0.05 * 0.95 / td.n_blocks[j]) / density
            ratios.append(td.k95[j] / k95)
            z.append((td.k95[j] - k95) / se)
            print(
                f"| {v_kmh:g} | {name} | {b_e:.2f} | {td.k95[j]:.4f} | {k95:.4f} | "
                f"{td.k95[j] / k95:.4f} | {se:.4f} |"
            )
    ratios, z = np.array(ratios), np.array(z)
    print(
        f"\n# measured / Gaussian k95 over {ratios.size} cases: mean {ratios.mean():.4f}, "
        f"range {ratios.min():.4f}-{ratios.max():.4f}; (measured - Gaussian)/SE: mean {z.mean():.2f}, "
        f"rms {np.sqrt(np.mean(z**2)):.2f} (1 if the Gaussian factor were exact)"
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="timing and memory only")
    args = parser.parse_args()
    print(f"# railride {git_state()}; numpy {np.__version__}; one core; load {os.getloadavg()}")
    memory()
    timing()
    if not args.quick:
        scatter()
        p95_factor()
    print(f"\n# load average at the end: {os.getloadavg()}")


if __name__ == "__main__":
    main()

"""Measured data (issue #24): evaluating a ride record and estimating a track profile.

One process pinned to one core (thread variables set before numpy is imported). CPU time
(``time.process_time``), minimum of 3 repeats, the file written once beforehand:

1. ``railride.records.evaluate_file`` on a 1-hour, 3-axis, 500 Hz record (1.8 million rows,
   CSV with 10 significant digits, and the same gzip-compressed): reading, the checks, the
   Wd/Wb/Wk filters, blocks, Cc, Sperling's spectrum, ISO 2631-1. Target: < 5 s.
2. ``railride.profile.read_profile`` + ``estimate`` + ``fit_fra`` on a 100 km profile at
   0.25 m (400,000 rows), and the estimate and fit alone. Target: < 5 s.
3. ``railride.simulate_profile.run_profile`` over 10 km of that profile at 300 km/h (from
   rest, 3 points, fs = 666.7 Hz: 2 steps per 0.25 m sample), against ``run_track`` over a
   synthesised 10 km (400 Hz). No target (issue #24 sets none); for scale.

Run:  .venv/bin/python benchmarks/bench_measured.py     (about 1 minute)

Not a test: prints a Markdown table (copied into benchmarks/README.md).
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

import gzip
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
from _setup import git_state

from railride import profile, records, simulate, simulate_profile
from railride import track as trk
from railride.datafiles import data_path
from railride.model import build_model
from railride.parameters import load_points, load_vehicle

REPEATS = 3


def cpu(fn) -> float:
    best = float("inf")
    for _ in range(REPEATS):
        t0 = time.process_time()
        fn()
        best = min(best, time.process_time() - t0)
    return best


def main() -> None:
    print(f"# repository state: {git_state()}")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        fs, seconds = 500.0, 3600.0
        t = np.arange(round(fs * seconds)) / fs
        rng = np.random.default_rng(1)
        frame = pd.DataFrame({"t_s": t})
        for axis, scale in (("x", 0.05), ("y", 0.1), ("z", 0.2)):
            frame[records.AXIS_COLUMNS[axis]] = scale * rng.standard_normal(t.size)
        path = Path(tmp) / "record.csv"
        frame.to_csv(path, index=False, float_format="%.10g")
        with open(path, "rb") as src, gzip.open(str(path) + ".gz", "wb", compresslevel=6) as dst:
            shutil.copyfileobj(src, dst)
        mib = path.stat().st_size / 2**20
        sec = cpu(lambda: records.evaluate_file(path))
        rows.append(("record 1 h x 3 axes x 500 Hz, CSV", f"{mib:.0f} MiB", sec, "< 5 s"))
        gz = Path(str(path) + ".gz")
        sec = cpu(lambda: records.evaluate_file(gz))
        rows.append(("the same, CSV.gz", f"{gz.stat().st_size / 2**20:.0f} MiB", sec, "< 5 s"))
        rec = records.read_records(path)[0]
        sec = cpu(lambda: records.evaluate(rec))
        rows.append(("evaluation alone (read once)", "-", sec, "-"))

        spec = trk.fra_class(6)
        x, zr = trk.synthesise_profile(spec, 100_000.0, 0.25, 1, "right", method="gaussian")
        _, zl = trk.synthesise_profile(spec, 100_000.0, 0.25, 1, "left", method="gaussian")
        prof = profile.Profile(x, zr, zl, 0.25)
        ppath = Path(tmp) / "profile.csv"
        profile.write_profile(prof, ppath)

        def full():
            est = profile.estimate(profile.read_profile(ppath))
            profile.fit_fra(est)

        sec = cpu(full)
        mib = ppath.stat().st_size / 2**20
        rows.append(
            ("profile 100 km at 0.25 m: read + estimate + fit", f"{mib:.0f} MiB", sec, "< 5 s")
        )
        sec = cpu(lambda: profile.fit_fra(profile.estimate(prof)))
        rows.append(("estimate + fit alone", "-", sec, "-"))

        vehicle = load_vehicle(data_path("vehicles/shinkansen100.csv"))
        model = build_model(vehicle)
        named = load_points(data_path("vehicles/shinkansen100_points.csv"), vehicle)
        pts = {k: named[k] for k in ("A", "C", "F")}
        n10 = 40_000
        part = profile.Profile(x[:n10], zr[:n10], zl[:n10], 0.25)
        v = 300 / 3.6
        sec = cpu(lambda: simulate_profile.run_profile(model, part, v, pts))
        rows.append(("simulate --profile: 10 km at 300 km/h, 3 points (from rest)", "-", sec, "-"))
        sec = cpu(lambda: simulate.run_track(model, spec, v, pts, track_m=10_000.0, seed=1))
        rows.append(("simulate (synthesised): 10 km at 300 km/h, 3 points", "-", sec, "-"))
    print("| task | file | CPU s (min of 3) | target |")
    print("|---|---|---|---|")
    for task, size, sec, target in rows:
        print(f"| {task} | {size} | {sec:.2f} | {target} |")


if __name__ == "__main__":
    main()

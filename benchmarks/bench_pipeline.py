"""Wall and CPU time of a clean ``snakemake --cores 2`` run, and where the time goes (issue #14).

In a temporary copy of the tree (the working tree's tracked and untracked, not ignored files,
or ``git archive REV`` with ``--rev``), each run deletes ``results/`` (but its README) and
``.snakemake/`` and runs ``snakemake --cores 2`` (the README's command). Reported: the median
and the range of the wall time and of the CPU time of snakemake and all its children
(``getrusage(RUSAGE_CHILDREN)``), and the load average before the runs.

Where the time goes, from one more run that keeps its job scripts (``--skip-script-cleanup``):
every job script is run again on its own (the same pickled inputs, so the same work), once
plainly for its CPU time and once under cProfile to split that time into imports (with the
interpreter start), computing, building the Figure, laying it out, PNG and PDF saving, CSV
writing and the rest (the split is proportional to the profiled times, applied to the
unprofiled CPU time; an import made lazily inside the computing counts in both). Snakemake's own
share is the run's CPU time minus the jobs' (it includes the shells that start the jobs).
Per job, its wall time inside the runs (snakemake's timestamps, 1 s resolution). Also:
``snakemake -n`` (parsing and the DAG: the fixed cost of any invocation) and the per-
figure target ``snakemake --cores 2 fig13`` (the jobs it runs: only what Fig. 13 needs).

Run:  .venv/bin/python benchmarks/bench_pipeline.py [--runs 5] [--rev REV]  (~2 min)

Not a test: prints Markdown tables (copied into benchmarks/README.md, section "Pipeline time").
The machine is shared: CPU times are less sensitive to other load than wall times; the load
average is printed with the results.
"""

from __future__ import annotations

import argparse
import io
import os
import pstats
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def _ct(stats, pred) -> float:
    """Largest cumulative time of the profiled functions matching ``pred(file, name)``."""
    return max(
        (ct for (f, _, n), (_, _, _, ct, _) in stats.stats.items() if pred(f, n)), default=0.0
    )


def _split(stats) -> dict[str, float]:
    """The profiled time of one job by kind of work (seconds, under the profiler)."""
    # a PNG is saved by matplotlib (print_png) or, on an Agg canvas, drawn to raw RGBA
    # (print_raw) and encoded by railride.io._agg_png
    png_draw = _ct(stats, lambda f, n: n in ("print_png", "print_raw"))
    png = max(png_draw, _ct(stats, lambda f, n: n == "_agg_png" and f.endswith("io.py")))
    pdf = _ct(stats, lambda f, n: n == "print_pdf")
    savefig = _ct(stats, lambda f, n: n == "savefig" and f.endswith("matplotlib/figure.py"))
    freeze = _ct(stats, lambda f, n: n == "freeze_layout")
    plots = ("railride/plots.py", "replication/plots.py", "replication/plots_speed.py")
    build = sum(
        ct
        for (f, _, n), (_, _, _, ct, callers) in stats.stats.items()
        if f.endswith(plots) and any(c[0].endswith("_draw.py") for c in callers)
    )
    imports = sum(
        ct
        for (f, _, n), (_, _, _, ct, callers) in stats.stats.items()
        if n == "_find_and_load"
        and not any(c[2] in ("_find_and_load", "_call_with_frames_removed") for c in callers)
    )
    return {
        "imports": imports,
        "compute (railride)": _ct(stats, lambda f, n: n == "compute" and f.endswith("_compute.py")),
        "build the Figure": build,
        # savefig lays a figure with a layout engine out in an extra complete draw
        "layout": max(0.0, savefig - png_draw - pdf) + freeze,
        "save PNG": png,
        "save PDF": pdf,
        "write CSV": _ct(stats, lambda f, n: n == "write_csv" and f.endswith("_common.py")),
    }


COLUMNS = [
    "imports",
    "compute (railride)",
    "build the Figure",
    "layout",
    "save PNG",
    "save PDF",
    "write CSV",
    "other",
]


def _cpu_children() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _copy_tree(dst: Path, rev: str | None) -> str:
    """The tree to run in; returns a description of what was copied."""
    if rev:
        data = subprocess.run(
            ["git", "archive", "--format=tar", rev], cwd=ROOT, capture_output=True, check=True
        ).stdout
        with tarfile.open(fileobj=io.BytesIO(data)) as tar:
            tar.extractall(dst, filter="data")
        (dst / "results").mkdir(exist_ok=True)  # generated, so not in git's archive
        sha = subprocess.run(
            ["git", "rev-parse", "--short", rev],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        return f"git archive {rev} ({sha})"
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    for f in files:
        src = ROOT / f
        if f.startswith("results/"):
            continue
        if src.is_symlink():  # e.g. the top-level data -> src/railride/data: kept a link
            (dst / f).parent.mkdir(parents=True, exist_ok=True)
            (dst / f).symlink_to(os.readlink(src))
        elif src.is_file():
            (dst / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / f)
    (dst / "results").mkdir(exist_ok=True)
    head = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    dirty = subprocess.run(
        ["git", "status", "--short"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.strip()
    return f"working tree at {head}" + (" + uncommitted changes" if dirty else "")


def _clean(tree: Path) -> None:
    for p in (tree / "results").iterdir():
        if p.name != "README.md":
            shutil.rmtree(p) if p.is_dir() else p.unlink()
    shutil.rmtree(tree / ".snakemake", ignore_errors=True)


def _run(tree: Path, *args: str) -> tuple[float, float, str]:
    """(wall s, CPU s, stderr) of one snakemake invocation in ``tree``."""
    env = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    c0, t0 = _cpu_children(), time.perf_counter()
    proc = subprocess.run(
        [str(SNAKEMAKE), *args], cwd=tree, env=env, capture_output=True, text=True, check=False
    )
    wall, cpu = time.perf_counter() - t0, _cpu_children() - c0
    if proc.returncode:
        sys.exit(f"snakemake {' '.join(args)} failed:\n{proc.stderr[-3000:]}")
    return wall, cpu, proc.stderr


def _jobs(stderr: str) -> list[str]:
    """Rules of the jobs a (non-quiet) snakemake run executed."""
    return re.findall(r"^(?:local)?rule (\w+):$", stderr, flags=re.MULTILINE)


_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")


def _rule_walls(stderr: str) -> dict[str, float]:
    """Wall time of each job of a run, s, from snakemake's timestamps (1 s resolution): the
    stamp before ``rule X:`` to the stamp before ``Finished jobid: N (Rule: X)``."""
    start: dict[str, float] = {}
    out: dict[str, float] = {}
    stamp = None
    for line in stderr.splitlines():
        m = _STAMP.match(line.strip())
        if m:
            stamp = time.mktime(time.strptime(m.group(1), "%a %b %d %H:%M:%S %Y"))
            continue
        m = re.match(r"^(?:local)?rule (\w+):$", line.strip())
        if m and stamp is not None:
            start[m.group(1)] = stamp
        m = re.search(r"Finished jobid: \d+ \(Rule: (\w+)\)", line)
        if m and stamp is not None and m.group(1) in start:
            out[m.group(1)] = stamp - start[m.group(1)]
    return out


def _script_rule(path: Path) -> str:
    """The rule of a retained job script, from the log path in its pickled inputs."""
    m = re.search(rb"results/logs/(\w+)\.log", path.read_bytes())
    return m.group(1).decode() if m else path.name


def _profile_script(path: Path, tree: Path) -> dict[str, float]:
    """CPU time of one retained job script (unprofiled, best of 2) and its split (profiled)."""
    cpu = []
    for _ in range(2):
        c0 = _cpu_children()
        subprocess.run([sys.executable, str(path)], cwd=tree, capture_output=True, check=True)
        cpu.append(_cpu_children() - c0)
    prof = Path(tempfile.mkstemp(suffix=".prof")[1])
    try:
        subprocess.run(
            [sys.executable, "-m", "cProfile", "-o", str(prof), str(path)],
            cwd=tree,
            capture_output=True,
            check=True,
        )
        stats = pstats.Stats(str(prof))
    finally:
        prof.unlink(missing_ok=True)
    total = max(ct for (_, _, _), (_, _, _, ct, _) in stats.stats.items())
    parts = _split(stats)
    parts["other"] = max(0.0, total - sum(parts.values()))
    scale = min(cpu) / total if total else 0.0
    return {k: v * scale for k, v in parts.items()} | {"cpu": min(cpu)}


def _fmt_range(values: list[float]) -> str:
    return f"{statistics.median(values):.1f} s ({min(values):.1f}-{max(values):.1f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="clean runs to time (default 5)")
    parser.add_argument("--rev", help="time `git archive REV` instead of the working tree")
    parser.add_argument("--no-profile", action="store_true", help="skip the per-job split")
    args = parser.parse_args()
    load = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="bench_pipeline_") as tmp:
        tree = Path(tmp)
        what = _copy_tree(tree, args.rev)
        print(f"# tree: {what}; snakemake {SNAKEMAKE}; {os.cpu_count()} CPUs")
        print(f"# load average before the runs: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
        _clean(tree)
        t_dry = [_run(tree, "-n", "-q")[0] for _ in range(3)]
        walls, cpus = [], []
        jobs: list[str] = []
        rule_walls: dict[str, list[float]] = {}
        for _ in range(args.runs):
            _clean(tree)
            wall, cpu, err = _run(tree, "--cores", "2")
            walls.append(wall)
            cpus.append(cpu)
            jobs = _jobs(err)
            for rule, w in _rule_walls(err).items():
                rule_walls.setdefault(rule, []).append(w)
        load_after = os.getloadavg()
        print(f"# load average after the runs: {load_after[0]:.2f} {load_after[1]:.2f}")
        print()
        print("| measure | median (min-max) |")
        print("|---|---|")
        print(f"| `snakemake --cores 2`, clean, wall ({args.runs} runs) | {_fmt_range(walls)} |")
        print(f"| the same, CPU (snakemake and all jobs) | {_fmt_range(cpus)} |")
        print(f"| `snakemake -n` (parse + DAG), wall (3 runs) | {_fmt_range(t_dry)} |")
        print(f"| jobs run | {len(jobs) - jobs.count('all')}: {', '.join(sorted(set(jobs)))} |")
        _clean(tree)
        _, _, err = _run(tree, "--cores", "2", "fig13")
        print(f"| `snakemake --cores 2 fig13`, clean: jobs | {', '.join(_jobs(err))} |")
        print()
        print("| job | wall in the run, s (median, min-max; 1 s resolution) |")
        print("|---|---|")
        for rule, ws in sorted(rule_walls.items(), key=lambda kv: -statistics.median(kv[1])):
            print(f"| {rule} | {_fmt_range(ws)} |")
        if args.no_profile:
            return
        _clean(tree)
        _, cpu_run, _ = _run(tree, "--cores", "2", "--skip-script-cleanup")
        scripts = sorted((tree / ".snakemake" / "scripts").glob("*.py"))
        rows = [(_script_rule(s), _profile_script(s, tree)) for s in scripts]
        rows.sort(key=lambda r: -r[1]["cpu"])
        cols = COLUMNS
        print()
        print("| job | CPU s | " + " | ".join(cols) + " |")
        print("|---" * (len(cols) + 2) + "|")
        total = {c: 0.0 for c in ["cpu", *cols]}
        for rule, parts in rows:
            for c in total:
                total[c] += parts.get(c, 0.0)
            print(
                f"| {rule} | {parts['cpu']:.2f} | "
                + " | ".join(f"{parts.get(c, 0.0):.2f}" for c in cols)
                + " |"
            )
        print(
            f"| **all jobs** | **{total['cpu']:.2f}** | "
            + " | ".join(f"{total[c]:.2f}" for c in cols)
            + " |"
        )
        print(
            f"\n# that run: {cpu_run:.1f} CPU s in all; jobs {total['cpu']:.1f} s; snakemake "
            f"itself (and the shells starting the jobs) {cpu_run - total['cpu']:.1f} s "
            f"({(cpu_run - total['cpu']) / cpu_run:.0%})"
        )


if __name__ == "__main__":
    main()

# Shared definitions: input files, library sources, target lists; the config checks.

import os
from pathlib import Path

# What the schema cannot check (NaN, min < max, sweep size, point names and modes present in
# their files, spectrum coverage), before any job runs; the error names the config key. (The
# Snakefile put workflow/scripts/ on the path and checked the schema.)
from _config_check import ConfigError, check_config, figures_settings
from snakemake.exceptions import WorkflowError

try:
    check_config(config)
    # The reading the figures are computed at (config readings.figures_at; null: the files as
    # they are) and the ride index and sweep settings of the figures under it.
    FIGURES_AT, FIGURES_RIDE_INDEX, FIGURES_RIDE = figures_settings(config)
except ConfigError as exc:
    raise WorkflowError(f"invalid configuration: {exc}") from None

FIGURES = [
    "fig03",
    "fig04",
    "fig05",
    "fig06",
    "fig07",
    "fig08",
    "fig09",
    "fig10",
    "fig11",
    "fig12",
    "fig13",
    "fig14",
    "fig15",
]

STYLE = "workflow/matplotlibrc"
# The software of every rule (the same pins as environment.txt; the README uses the venv).
CONDA_ENV = "../envs/railride.yaml"

# Library modules whose code shapes the computed data (edits rerun the computing rules).
LIB_COMPUTE = [
    f"src/railride/{m}.py"
    for m in (
        "beam",
        "carbody",
        "cli",
        "comfort",
        "delays",
        "equipment",
        "filtering",
        "frf",
        "grid",
        "integrals",
        "kernel",
        "model",
        "modeset",
        "parameters",
        "response",
        "transfer",
        "ride",
        "track",
        "units",
        "replication/figures",
    )
]
SIMULATE_LIB = [
    f"src/railride/{m}.py" for m in ("simulate", "simulate_modal", "simcheck")
]
LIB_PLOT = [
    "src/railride/plots.py",
    "src/railride/replication/plots.py",
    "src/railride/replication/plots_speed.py",
]
LIB_REPORT = ["src/railride/report.py", "src/railride/replication/report.py"]
CLAIMS = "data/targets/claims.csv"
# The claims machinery (railride.replication: context, measures, claims) and the readings scan.
VALIDATION_LIB = [
    f"src/railride/replication/{m}.py" for m in ("context", "measures", "claims")
]
READINGS_LIB = [
    f"src/railride/replication/{m}.py"
    for m in ("readings", "bank", "scan", "lanes", "scan_report")
]
VALIDATION_PY = VALIDATION_LIB[-1]


def spectrum_files(wildcards=None):
    """The spectrum CSV when the config names a file instead of a built-in spectrum."""
    s = str(config["spectrum"])
    return [s] if s.endswith(".csv") else []


# Inputs of every rule that builds the model.
VEHICLE_INPUTS = dict(
    vehicle=config["vehicle"],
    modes=config["modes"],
    points=config["points"],
    spectrum_csv=spectrum_files,
    lib=LIB_COMPUTE,
)


def figure_outputs(name):
    return [
        f"results/figures/{name}.png",
        f"results/figures/{name}.pdf",
        f"results/data/{name}.csv",
    ]


ALL_TARGETS = (
    [p for name in FIGURES for p in figure_outputs(name)]
    + [
        "results/data/fig05_averaging.csv",
        "results/tables/table3.csv",
        "results/tables/table3.md",
    ]
    # The claims table is written in railride.replication.claims; until that module exists the
    # default target leaves it out (the rule `validation` fails with a clear message).
    + (
        ["results/validation.csv", "results/validation.md"]
        if Path(VALIDATION_PY).exists()
        else []
    )
)


def cancel_scheduler_timer():
    """Cancel the re-evaluation timer Snakemake's job scheduler leaves pending at the end.

    Snakemake 9's job-rate limiter (--max-jobs-per-timespan, default 100/1s) starts a
    threading.Timer of 1 s after every scheduling round; the last one outlives the run, and
    the interpreter waits for it before exiting: every run ended ~1 s after its last job
    (measured with a one-job workflow: 2.1 -> 1.1 s; benchmarks/README.md, "The pipeline under
    10 s"). Cancelling it only drops a re-evaluation that can no longer schedule anything.
    Timers of other modules are left alone.
    """
    import threading

    for t in threading.enumerate():
        if isinstance(t, threading.Timer) and getattr(t.function, "__module__", "") == (
            "snakemake.scheduling.job_scheduler"
        ):
            t.cancel()


onsuccess:
    cancel_scheduler_timer()


onerror:
    cancel_scheduler_timer()

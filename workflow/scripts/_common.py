"""Helpers shared by the workflow scripts: loading the inputs, logging, atomic writes.

Imported by the scripts (Snakemake puts this folder on ``sys.path``). The computations live in
:mod:`railride.replication.figures`, the drawing in :mod:`railride.replication.plots`; this module only does file IO.
Every output goes through :mod:`railride.io` (the CLI's writer too): atomic, and a rerun
deletes the temporary files a killed job left behind.
"""

from __future__ import annotations

import os

# One BLAS thread: Snakemake runs rules in parallel, and single-threaded reductions are
# bit-for-bit reproducible. Must happen before numpy is imported.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import logging
import sys
from pathlib import Path

# The rules run the library of this checkout (src/railride), whose sources they track as
# inputs (LIB_COMPUTE, workflow/rules/common.smk): first on the path, so that the conda env of
# workflow/envs/railride.yaml needs only the dependencies, and an installed railride of
# another version is not used by mistake. (The venv route installs this checkout, editable.)
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "src"))

import pandas as pd

from railride import io

#: Fixed float formatting of every CSV (byte-identical reruns).
FLOAT_FORMAT = io.FLOAT_FORMAT


def start_log(snakemake) -> logging.Logger:
    """Log to the rule's log file (and stderr); uncaught exceptions are logged before exiting."""
    log = logging.getLogger("railride.workflow")
    log.setLevel(logging.INFO)
    log.handlers.clear()
    fmt = logging.Formatter("%(levelname)s %(message)s")
    for handler in (
        logging.FileHandler(snakemake.log[0], mode="w"),
        logging.StreamHandler(sys.stderr),
    ):
        handler.setFormatter(fmt)
        log.addHandler(handler)

    def hook(kind, value, tb):
        log.error("rule %s failed", snakemake.rule, exc_info=(kind, value, tb))

    sys.excepthook = hook
    io.raise_on_sigterm()  # a cancelled job removes the temporary file it was writing
    return log


def _reading_inputs(snakemake):
    """The :class:`railride.replication.readings.ReadingInputs` of the rule's ``reading`` param (config
    ``readings.figures_at``), or None when the rule has none or it is null."""
    levels = getattr(snakemake.params, "reading", None)
    if levels is None:
        return None
    from railride.parameters import load_points, load_vehicle
    from railride.replication import readings as R

    vehicle = load_vehicle(snakemake.input.vehicle, snakemake.input.modes)
    points = load_points(snakemake.input.points, vehicle)
    return R.reading_inputs(R.Reading(**levels), vehicle, points)


def load_vehicle_points(snakemake):
    """The vehicle (with its modes) and floor points from the rule's inputs, at the rule's
    reading if it has one."""
    from railride.parameters import load_points, load_vehicle

    at = _reading_inputs(snakemake)
    if at is not None:
        return at.vehicle, at.points
    equipment = getattr(snakemake.input, "equipment", None)  # a sensitivity sheet's own car
    vehicle = load_vehicle(snakemake.input.vehicle, snakemake.input.modes, equipment=equipment)
    return vehicle, load_points(snakemake.input.points, vehicle)


def load_spectrum(snakemake):
    """The track spectrum of the rule's ``spectrum`` param, or of its reading if it has one."""
    from railride.track import by_name

    at = _reading_inputs(snakemake)
    return at.spectrum if at is not None else by_name(snakemake.params.spectrum)


def mark_reading(fig, snakemake) -> None:
    """Say below the figure which reading it was computed at (config ``readings.figures_at``),
    naming the factors away from the pipeline's inputs; nothing when the rule has no reading.
    The figure's layout is frozen first (a layout engine would not leave room for the note)."""
    levels = getattr(snakemake.params, "reading", None)
    if levels is None:
        return
    from railride.replication import readings as R

    base = R.PIPELINE_READING.as_dict()
    away = [f"{k}={v}" for k, v in levels.items() if base[k] != v]
    text = "at reading: " + (", ".join(away) if away else "the pipeline's inputs")
    engine = fig.get_layout_engine()
    if engine is not None:  # freeze the layout first (as _draw.freeze_layout does)
        engine.execute(fig)
        fig.set_layout_engine(None)
    # a strip below the frozen layout: the axes and figure texts keep their size in inches
    w, h = fig.get_size_inches()
    strip = 0.16  # inches
    total = h + strip
    for ax in fig.axes:
        p = ax.get_position()
        ax.set_position([p.x0, (p.y0 * h + strip) / total, p.width, p.height * h / total])
    for t in fig.texts:
        x, y = t.get_position()
        t.set_position((x, (y * h + strip) / total))
    fig.set_size_inches(w, total)
    fig.text(0.995, 0.03 / total, text, ha="right", va="bottom", fontsize=6, color="0.35")


def load_setup(snakemake):
    """The :class:`railride.replication.figures.Setup` from the rule's inputs and params."""
    from railride.replication.figures import Setup

    vehicle, points = load_vehicle_points(snakemake)
    grid = snakemake.params.grid
    return Setup(vehicle, points, load_spectrum(snakemake), tuple(sorted(grid.items())))


def write_csv(frame: pd.DataFrame, path) -> None:
    """Atomic CSV with the workflow's fixed float format."""
    io.write_csv(frame, path, float_format=FLOAT_FORMAT)


def write_text(text: str, path) -> None:
    """Atomic text file."""
    io.write_text(text, path)


def save_figure(fig, paths) -> None:
    """Save one Figure to every path (format from the suffix), each atomically; metadata that
    changes between runs (creation date, software version) is left out."""
    io.save_figure(fig, paths)


def write_outputs(snakemake, results: dict) -> None:
    """Write each result (DataFrame -> CSV, str -> text) to the rule output of the same name."""
    log = logging.getLogger("railride.workflow")
    for key, value in results.items():
        target = getattr(snakemake.output, key)
        if isinstance(value, str):
            write_text(value, target)
        else:
            write_csv(value, target)
        log.info("%s: wrote %s", snakemake.rule, target)

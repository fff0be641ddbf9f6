"""Files of :mod:`railride.simulate`: the tidy record writer and a progress printer."""

from __future__ import annotations

import gzip
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from .io import write_atomic
from .units import KMH_PER_M_S

if TYPE_CHECKING:
    from .simulate import TrackRun

__all__ = ["progress_printer", "write_run"]

_QUANTITIES = {"vertical": "accel_m_s2", "roll": "roll_accel_rad_s2"}
_FIXED_COLUMNS = ("body", "spectrum", "coherence", "v_kmh", "seed", "point", "x_m", "y_m")


# --------------------------------------------------------------------------- files
def write_run(
    run: TrackRun, path: str | Path, float_format: str = "%.10g", compresslevel: int = 6
) -> None:
    """Write :meth:`TrackRun.frame` as CSV, gzip-compressed when ``path`` ends in ``.gz``.

    The text is that of ``run.frame().to_csv(index=False, float_format=float_format)``, formatted
    point by point (about 10x faster than pandas for long records). Atomic (temporary file in the
    same folder, then renamed) and byte-identical for the same run: the gzip header carries no
    file name and no time stamp.

    Parameters
    ----------
    run : TrackRun
        The record.
    path : str or Path
        Output file (``.gz``: gzip).
    float_format : str
        ``printf`` format of the floats.
    compresslevel : int
        gzip level, 1-9.
    """
    path = Path(path)

    def fill(tmp: str) -> None:
        with open(tmp, "wb") as raw:
            if path.suffix == ".gz":
                with gzip.GzipFile(
                    filename="", mode="wb", fileobj=raw, mtime=0, compresslevel=compresslevel
                ) as gz:
                    for chunk in _csv_chunks(run, float_format):
                        gz.write(chunk)
            else:
                for chunk in _csv_chunks(run, float_format):
                    raw.write(chunk)

    write_atomic(path, fill)  # railride.io: temporary file, rename; errors name the target


def _csv_chunks(run: TrackRun, float_format: str):
    """The CSV of :meth:`TrackRun.frame` as encoded chunks, one per point."""
    columns = (*_FIXED_COLUMNS, "t_s", _QUANTITIES[run.quantity])
    yield (",".join(columns) + "\n").encode()

    def fmt(x: float) -> str:
        return float_format % x

    times = [fmt(t) for t in run.t_s.tolist()]
    for j, name in enumerate(run.names):
        fixed = (
            run.body,
            run.spectrum,
            run.coherence,
            fmt(run.v_m_s * KMH_PER_M_S),
            str(run.seed),
            _csv_field(name),
            fmt(run.x_m[j]),
            fmt(run.y_m[j]),
        )
        prefix = ",".join(fixed) + ","
        lines = [
            f"{prefix}{t},{float_format % a}" for t, a in zip(times, run.values[:, j].tolist())
        ]
        yield ("\n".join(lines) + "\n").encode()


def _csv_field(text: str) -> str:
    """A CSV field, quoted as pandas quotes it (minimal quoting)."""
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""') + '"'
    return text


def progress_printer(
    label: str = "simulate", stream: TextIO | None = None, min_samples: int = 1 << 20
) -> Callable[[int, int], None]:
    """A ``progress(done, total)`` callback printing a percentage to ``stream`` for runs of at
    least ``min_samples`` samples.

    Parameters
    ----------
    label : str
        Printed before the percentage.
    stream : text stream, optional
        Where to print (default: standard error).
    min_samples : int
        Runs shorter than this number of samples print nothing.

    Returns
    -------
    callable
        ``report(done, total)``, ``done`` and ``total`` in samples.
    """
    out = sys.stderr if stream is None else stream
    last = [-1]

    def report(done: int, total: int) -> None:
        if total < min_samples:
            return
        pct = int(100 * done / total)
        if pct != last[0]:
            last[0] = pct
            out.write(f"\r{label}: {pct:3d} %")
            if done >= total:
                out.write("\n")
            out.flush()

    return report

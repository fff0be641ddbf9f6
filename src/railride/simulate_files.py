"""Files of :mod:`railride.simulate`: the tidy record writer (progress: :mod:`railride.progress`)."""

from __future__ import annotations

import gzip
from pathlib import Path
from typing import TYPE_CHECKING

from .io import write_atomic
from .units import KMH_PER_M_S

if TYPE_CHECKING:
    from .simulate import TrackRun

__all__ = ["write_run"]

_QUANTITIES = {"vertical": "accel_m_s2", "roll": "roll_accel_rad_s2"}
_FIXED_COLUMNS = ("body", "spectrum", "coherence", "v_kmh", "seed", "point", "x_m", "y_m")
#: Samples per chunk of the CSV text (~80 bytes a row: a few MiB a chunk for any record).
_CSV_BLOCK_SAMPLES = 1 << 15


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

    t_s = run.t_s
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
        # in blocks of samples: the text of a whole point would take ~80 bytes per sample
        for k0 in range(0, t_s.size, _CSV_BLOCK_SAMPLES):
            k1 = k0 + _CSV_BLOCK_SAMPLES
            lines = [
                f"{prefix}{fmt(t)},{float_format % a}"
                for t, a in zip(t_s[k0:k1].tolist(), run.values[k0:k1, j].tolist())
            ]
            yield ("\n".join(lines) + "\n").encode()


def _csv_field(text: str) -> str:
    """A CSV field, quoted as pandas quotes it (minimal quoting)."""
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""') + '"'
    return text

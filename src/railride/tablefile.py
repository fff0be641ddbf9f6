"""Text tables read within the memory limit: an estimate before reading, a bound while reading.

The readers of user files (ride records, rail profiles, mode sets, equipment, scans) hold the
whole table in memory, a fixed number of bytes per row that each reader measured
(``bytes_per_row``). Before reading, :func:`open_table` estimates the rows from the file's size
and the mean length of its first lines and refuses, through :func:`railride.budget.check`, a
table whose memory would exceed the limit (:data:`railride.budget.MAX_MEMORY_GB`, lifted with
``--max-memory-gb``), naming the option or parameter, the file, the estimate and the limit.

A gzip file's text size is known only once it is decompressed (the trailer holds it modulo
4 GiB, and a small file can expand a thousandfold): the file is read through a counter that
stops at the text the limit allows, so a run never holds more than the limit whatever the
file claims. A first line longer than :data:`MAX_HEADER_BYTES` is refused (a table starts
with a header of column names).
"""

from __future__ import annotations

import contextlib
import gzip
import io
import struct
import sys
from collections.abc import Iterator
from pathlib import Path

from . import budget, progress

__all__ = ["HEAD_BYTES", "MAX_HEADER_BYTES", "TableSize", "open_table", "table_size"]

#: Bytes of text read from the start of a file to measure its mean line length.
HEAD_BYTES = 1 << 16
#: Longest first line (header) accepted, bytes.
MAX_HEADER_BYTES = HEAD_BYTES
#: Largest expansion deflate can reach (about 1032:1): a trailer claiming more is not one.
MAX_DEFLATE_RATIO = 1032
#: Estimated reads longer than this (s) print one line saying what is read and how long it takes.
ANNOUNCE_S = 2.0


class TableSize:
    """The size of a text table before it is read.

    Parameters
    ----------
    text_bytes : float
        Text size, a count of bytes (the file's size; for gzip the trailer's size, or 4x the
        file if larger; a trailer above :data:`MAX_DEFLATE_RATIO` times the file is ignored).
    row_bytes : float
        Mean line length of the first :data:`HEAD_BYTES`, a count of bytes.
    gz : bool
        Whether the file is gzip-compressed (the text size is then a lower bound).
    columns : int
        Columns of the header (its first line's commas + 1), a count.

    Attributes
    ----------
    rows : float
        Estimated rows, ``text_bytes / row_bytes`` (a count).
    gzip : bool
        ``gz``.
    """

    def __init__(self, text_bytes: float, row_bytes: float, gz: bool, columns: int = 1) -> None:
        self.columns = int(columns)
        self.text_bytes = float(text_bytes)
        self.row_bytes = max(float(row_bytes), 1.0)
        self.rows = self.text_bytes / self.row_bytes
        self.gzip = gz

    def describe(self) -> str:
        """The size as text.

        Returns
        -------
        str
            ``about N rows of B bytes, T of text`` (`` or more (gzip)``).
        """
        extra = " or more (gzip)" if self.gzip else ""
        return (
            f"about {self.rows:.3g} rows of {self.row_bytes:.0f} bytes, "
            f"{budget.format_bytes(self.text_bytes)} of text{extra}"
        )


def table_size(path: Path, what: str) -> TableSize:
    """Estimate a table's text size and rows from its size and first lines.

    Parameters
    ----------
    path : Path
        An existing file (``.gz``: gzip).
    what : str
        The option or parameter and file, for messages (e.g. ``"--record 'ride.csv'"``).

    Returns
    -------
    TableSize

    Raises
    ------
    railride._checks.ParameterError
        For a first line longer than :data:`MAX_HEADER_BYTES` (not a table with a header).
    """
    from ._checks import ParameterError

    size = path.stat().st_size
    gz = path.suffix.lower() == ".gz"
    text = float(size)
    try:
        if gz:
            with path.open("rb") as fh:  # ISIZE: the text size modulo 2^32 (last member)
                fh.seek(max(size - 4, 0))
                tail = fh.read(4)
            isize = struct.unpack("<I", tail)[0] if len(tail) == 4 else 0
            if isize > MAX_DEFLATE_RATIO * size:  # not a trailer (a truncated file)
                isize = 0
            text = max(float(isize), 4.0 * size)
            with gzip.open(path, "rb") as fh:
                head = fh.read(HEAD_BYTES)
        else:
            with path.open("rb") as fh:
                head = fh.read(HEAD_BYTES)
    except (OSError, EOFError) as exc:
        raise ParameterError(f"{what}: cannot be read ({type(exc).__name__}: {exc})") from None
    first = head.find(b"\n")
    if len(head) >= MAX_HEADER_BYTES and first < 0:  # no line end in the first 64 kB
        raise ParameterError(
            f"{what}: its first line is longer than {MAX_HEADER_BYTES} bytes: expected a CSV "
            "table starting with a header of column names (is it a binary file?)"
        )
    lines = head.count(b"\n")
    row = len(head) / lines if lines else max(len(head), 1)
    header = head[: first if first >= 0 else len(head)]
    return TableSize(text, row, gz, header.count(b",") + 1)


class _Counting(io.RawIOBase):
    """A binary stream that refuses to deliver more than ``limit`` bytes."""

    def __init__(self, raw, limit: float, refuse) -> None:
        self._raw = raw
        self._limit = limit
        self._refuse = refuse
        self.count = 0

    def readable(self) -> bool:
        return True

    def readinto(self, buffer) -> int:
        data = self._raw.read(len(buffer))
        self.count += len(data)
        if self.count > self._limit:
            raise self._refuse(self.count)
        buffer[: len(data)] = data
        return len(data)


@contextlib.contextmanager
def open_table(
    path: Path,
    what: str,
    bytes_per_row: float,
    seconds_per_row: float = 0.0,
    bytes_per_column: float = 0.0,
    remedy: str = "split the file",
) -> Iterator[io.BufferedReader]:
    """Open a text table (plain or gzip) for reading within the memory limit.

    Parameters
    ----------
    path : Path
        An existing file (``.gz``: gzip).
    what : str
        The option or parameter and the file, for messages.
    bytes_per_row : float
        Memory the reader holds per row, a count of bytes (measured by the reader).
    seconds_per_row : float
        Time the reader takes per row, s (one quiet core).
    bytes_per_column : float
        Memory per row and column of the header (its first line), a count of bytes: added
        to ``bytes_per_row``.
    remedy : str
        What makes the file smaller, in the message.

    Yields
    ------
    io.BufferedReader
        The text, decompressed; reading past what the limit allows raises.

    Raises
    ------
    railride.budget.ResourceError
        Before reading, for an estimate above the memory or time limit; while reading, for a
        gzip file whose text turns out larger than the memory limit allows.
    """
    size = table_size(path, what)
    bytes_per_row = bytes_per_row + bytes_per_column * size.columns
    nbytes = size.rows * bytes_per_row
    seconds = size.rows * seconds_per_row
    budget.check(what, nbytes, seconds, size.describe(), remedy)
    allowed = budget.max_memory_bytes() / bytes_per_row * size.row_bytes

    def refuse(count: int) -> budget.ResourceError:
        return budget.ResourceError(
            f"{what}: decompresses to more than {budget.format_bytes(count)} of text (about "
            f"{count / size.row_bytes:.3g} rows), more than the memory limit of "
            f"{budget.format_bytes(budget.max_memory_bytes())} holds at {bytes_per_row:.0f} "
            "bytes per row; split the file, or raise the limit (railride --max-memory-gb N, "
            "RAILRIDE_MAX_MEMORY_GB or railride.budget.limits(max_memory_gb=...))"
        )

    if seconds > ANNOUNCE_S and progress.enabled():
        print(
            f"{what}: reading {size.describe()} (about {budget.format_seconds(seconds)})",
            file=sys.stderr,
        )
    with gzip.open(path, "rb") if size.gzip else path.open("rb") as raw:
        yield io.BufferedReader(_Counting(raw, allowed, refuse))

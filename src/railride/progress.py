"""Progress of long computations, one line on standard error.

Every command that can run longer than a few seconds (``simulate``, ``map``, ``chart``,
``sweep``, the studies, the sensitivity analysis, the replication's scan) reports through a
:class:`Progress`: a percentage, the count done, the time elapsed and an estimate of the time
left, rewritten in place (``\\r``) on a terminal and one line per step of 10 % elsewhere (a
log file stays short). Nothing is shown before ``min_seconds`` have passed, so short runs stay
silent. ``RAILRIDE_PROGRESS=0`` silences it everywhere.

The library functions take a ``progress`` callback ``progress(done, total)``; a
:class:`Progress` is one (``Progress.__call__``), and :func:`printer` makes one for a label.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from typing import IO, TypeVar

__all__ = ["Progress", "enabled", "iterate", "printer"]

T = TypeVar("T")


def enabled() -> bool:
    """Whether progress is shown (``RAILRIDE_PROGRESS`` not set to ``0``).

    Returns
    -------
    bool
    """
    return os.environ.get("RAILRIDE_PROGRESS", "1").strip() != "0"


class Progress:
    """A progress line for ``total`` items of one computation.

    Parameters
    ----------
    label : str
        What runs, e.g. ``"railride map"``.
    total : int
        Items to do (> 0); a call may give its own.
    unit : str
        The items' name, e.g. ``"speeds"``.
    stream : file, optional
        Where to write (default: standard error).
    min_seconds : float
        Show nothing until this much time (s) has passed.
    clock : callable, optional
        A monotonic clock in s (default :func:`time.monotonic`; tests give their own).
    """

    def __init__(
        self,
        label: str,
        total: int = 0,
        unit: str = "",
        stream: IO[str] | None = None,
        min_seconds: float = 2.0,
        clock: Callable[[], float] | None = None,
    ) -> None:
        self.label = label
        self.total = int(total)
        self.unit = unit
        self.stream = sys.stderr if stream is None else stream
        self.min_seconds = float(min_seconds)
        self.clock = time.monotonic if clock is None else clock
        self.start = self.clock()
        self.done = 0
        self.shown = False
        self._last_step = -1
        try:
            self._tty = bool(self.stream.isatty())
        except (AttributeError, ValueError):
            self._tty = False

    def text(self) -> str:
        """The progress line (no line end).

        Returns
        -------
        str
        """
        elapsed = self.clock() - self.start
        total = max(self.total, 1)
        frac = min(self.done / total, 1.0)
        line = f"{self.label}: {100 * frac:3.0f} % ({self.done} of {self.total}"
        line += f" {self.unit})" if self.unit else ")"
        line += f", {elapsed:.0f} s"
        if 0 < frac < 1:
            line += f", about {elapsed * (1 - frac) / frac:.0f} s left"
        return line

    def __call__(self, done: int, total: int | None = None) -> None:
        """Record that ``done`` of ``total`` items are done, and show it if it is time.

        Parameters
        ----------
        done : int
            Items done so far.
        total : int, optional
            Items in all (default: the one given before).
        """
        self.done = int(done)
        if total is not None:
            self.total = int(total)
        if not enabled():
            return
        finished = self.done >= self.total
        if not self.shown and (self.clock() - self.start < self.min_seconds):
            return
        step = int(100 * min(self.done / max(self.total, 1), 1.0)) // (1 if self._tty else 10)
        if step == self._last_step and not finished:
            return
        self._last_step = step
        self.shown = True
        if self._tty:
            self.stream.write("\r" + self.text() + ("\n" if finished else ""))
        else:
            self.stream.write(self.text() + "\n")
        self.stream.flush()

    def update(self, n: int = 1) -> None:
        """``n`` more items done.

        Parameters
        ----------
        n : int
            Items just finished.
        """
        self(self.done + n)


def printer(
    label: str, unit: str = "", stream: IO[str] | None = None, min_seconds: float = 2.0
) -> Progress:
    """A ``progress(done, total)`` callback for the library's long functions.

    Parameters
    ----------
    label : str
        What runs.
    unit : str
        The items' name (samples, speeds, designs).
    stream : file, optional
        Default standard error.
    min_seconds : float
        Silent for runs shorter than this, s.

    Returns
    -------
    Progress
    """
    return Progress(label, 0, unit, stream, min_seconds)


def iterate(
    items: Iterable[T],
    label: str,
    total: int,
    unit: str = "",
    stream: IO[str] | None = None,
    min_seconds: float = 2.0,
) -> Iterator[T]:
    """Yield ``items``, reporting progress after each.

    Parameters
    ----------
    items : iterable
    label : str
        What runs.
    total : int
        Number of items.
    unit : str
        The items' name.
    stream : file, optional
        Default standard error.
    min_seconds : float
        Silent for runs shorter than this, s.

    Yields
    ------
    object
        Each item of ``items``.
    """
    bar = Progress(label, total, unit, stream, min_seconds)
    for item in items:
        yield item
        bar.update()

"""Resource limits: a computation's memory and time, estimated from its sizes before it starts.

Every size a user can type (a record length, a map step, a number of speeds or chart values)
goes through :func:`check` before the large arrays are allocated: above a limit the call is
refused with a :class:`ResourceError` (a :class:`railride._checks.ParameterError`) naming the
parameter, its value, the estimate and the way to lift the limit, instead of running out of
memory or running for hours without a word.

Limits (defaults; per call with :func:`limits`, per process with the environment variables,
on the command line with ``--max-memory-gb`` / ``--max-minutes``):

* memory :data:`MAX_MEMORY_GB` = 2 GB (``RAILRIDE_MAX_MEMORY_GB``): the estimate counts the
  arrays and tables that grow with the sizes (a time record, a floor map's rows), not the
  ~0.2 GB of the interpreter and libraries; a run under the limit stays under it.
* time :data:`MAX_MINUTES` = 60 min (``RAILRIDE_MAX_MINUTES``): estimated from the per-item
  costs below, measured on one core of a quiet 2-core machine (a loaded machine takes 2-4x
  longer). Runs longer than a few seconds show progress (:mod:`railride.progress`).

The estimates are upper bounds in memory (every large array counted at once) and rough in
time (x2 either way).
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import os
from collections.abc import Iterator

from ._checks import ParameterError

__all__ = [
    "MAX_MEMORY_GB",
    "MAX_MINUTES",
    "ResourceError",
    "check",
    "format_bytes",
    "format_seconds",
    "limits",
    "max_memory_bytes",
    "max_seconds",
]

#: Default memory limit, GB (10^9 bytes) of the arrays a computation allocates.
MAX_MEMORY_GB: float = 2.0
#: Default time limit, minutes (estimated, quiet machine).
MAX_MINUTES: float = 60.0

#: Per-item costs behind the estimates (s), one core of a quiet machine:
#: simulate: modal recursion, weighting and CSV text of one sample of one point.
SIMULATE_S_PER_SAMPLE_POINT: float = 3.5e-6
#: map: one row of the floor map table (quadratic form, frame, CSV text).
MAP_S_PER_ROW: float = 1e-5
#: chart / studies: one design evaluated (model, frequency response, speed sweep).
DESIGN_S_PER_EVALUATION: float = 0.15

_LIMITS: contextvars.ContextVar[tuple[float | None, float | None]] = contextvars.ContextVar(
    "railride_budget_limits", default=(None, None)
)


class ResourceError(ParameterError):
    """A computation would exceed the memory or time limit (:mod:`railride.budget`)."""


def _env(name: str, default: float) -> float:
    text = os.environ.get(name)
    if text is None or not text.strip():
        return default
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise ParameterError(f"environment variable {name} = {text!r}: expected a number > 0")
    return value


def max_memory_bytes() -> float:
    """The memory limit in force, bytes (:func:`limits`, else ``RAILRIDE_MAX_MEMORY_GB``).

    Returns
    -------
    float
        Bytes.
    """
    gb = _LIMITS.get()[0]
    return 1e9 * (_env("RAILRIDE_MAX_MEMORY_GB", MAX_MEMORY_GB) if gb is None else gb)


def max_seconds() -> float:
    """The time limit in force, s (:func:`limits`, else ``RAILRIDE_MAX_MINUTES``).

    Returns
    -------
    float
        Seconds.
    """
    minutes = _LIMITS.get()[1]
    return 60.0 * (_env("RAILRIDE_MAX_MINUTES", MAX_MINUTES) if minutes is None else minutes)


@contextlib.contextmanager
def limits(max_memory_gb: float | None = None, max_minutes: float | None = None) -> Iterator[None]:
    """Set the limits for the calls inside the ``with`` block.

    Parameters
    ----------
    max_memory_gb : float, optional
        Memory limit (> 0), unit GB = 1e9 bytes; None: keep the one in force.
    max_minutes : float, optional
        Time limit (> 0), unit minute = 60 s; None: keep the one in force.

    Returns
    -------
    context manager
        The limits hold inside its ``with`` block.

    Raises
    ------
    ParameterError
        For a limit that is not a finite number > 0.
    """
    for name, value in (("max_memory_gb", max_memory_gb), ("max_minutes", max_minutes)):
        if value is not None and not (
            isinstance(value, (int, float))
            and not isinstance(value, bool)
            and math.isfinite(value)
            and value > 0
        ):
            raise ParameterError(f"{name} = {value!r}: expected a finite number > 0")
    old = _LIMITS.get()
    gb = old[0] if max_memory_gb is None else float(max_memory_gb)
    minutes = old[1] if max_minutes is None else float(max_minutes)
    token = _LIMITS.set((gb, minutes))
    try:
        yield
    finally:
        _LIMITS.reset(token)


def format_bytes(n: float) -> str:
    """``n`` bytes as text (kB, MB, GB, TB: powers of 1000).

    Parameters
    ----------
    n : float
        A count of bytes.

    Returns
    -------
    str
    """
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def format_seconds(s: float) -> str:
    """A duration as text (s, min, h, days).

    Parameters
    ----------
    s : float
        Duration, s.

    Returns
    -------
    str
    """
    for unit, scale in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if s >= scale:
            return f"{s / scale:.3g} {unit}"
    return f"{s:.2g} s"


def check(
    what: str, nbytes: float, seconds: float = 0.0, sizes: str = "", remedy: str = "reduce it"
) -> None:
    """Refuse a computation whose estimate exceeds a limit.

    Parameters
    ----------
    what : str
        The parameter(s) and value(s) that set the size, e.g. ``"record_s = 1e+09"``.
    nbytes : float
        Estimated memory, a count of bytes.
    seconds : float
        Estimated time, s (one core, quiet machine).
    sizes : str
        The sizes behind the estimate, e.g. ``"4e+11 samples x 6 points"``.
    remedy : str
        What lowers the estimate, in the message (default ``"reduce it"``).

    Raises
    ------
    ResourceError
        Naming ``what``, the estimate, the limit and how to raise it.
    """
    how = f" ({sizes})" if sizes else ""
    cap = max_memory_bytes()
    if nbytes > cap:
        raise ResourceError(
            f"{what}: needs about {format_bytes(nbytes)} of memory{how}, above the limit of "
            f"{format_bytes(cap)}; {remedy}, or raise the limit (railride --max-memory-gb N, "
            "RAILRIDE_MAX_MEMORY_GB or railride.budget.limits(max_memory_gb=...))"
        )
    cap = max_seconds()
    if seconds > cap:
        raise ResourceError(
            f"{what}: would take about {format_seconds(seconds)}{how}, above the limit of "
            f"{format_seconds(cap)}; {remedy}, or raise the limit (railride --max-minutes N, "
            "RAILRIDE_MAX_MINUTES or railride.budget.limits(max_minutes=...))"
        )

"""Argument checks at the boundary of the public API, shared by every module.

Each function checks one argument and returns it normalised (a Python ``float``, ``int``,
``Path`` or a float ndarray), or raises with a message that names the argument, repeats the
value and says what is expected::

    speeds_m_s = None: expected a non-empty 1-D array of speeds in m/s, not NoneType

The exception type follows the problem, and is always a :class:`ParameterError`:
:class:`ParameterTypeError` (also a :class:`TypeError`) for a value of the wrong kind
(``None``, a string where a number belongs, a bool), :class:`ParameterError` itself (a
:class:`ValueError`) for a value of the right kind outside its range (``nan``, ``-1``,
``1e30``), or whatever the caller passes as ``error``.

This module imports nothing from railride, so every layer may use it. The functions are small
and their signatures stable: ``check_number``, ``check_integer``, ``check_instance``,
``check_choice``, ``check_path``, ``check_array_1d``, ``check_modes_table``.
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from .units import KMH_PER_M_S

__all__ = [
    "MAX_SPEEDS",
    "MAX_SPEED_KMH",
    "MAX_SPEED_M_S",
    "ParameterError",
    "ParameterTypeError",
    "as_float_array",
    "check_array",
    "check_array_1d",
    "check_choice",
    "check_instance",
    "check_integer",
    "check_number",
    "check_path",
    "parse_range",
    "parse_speeds_kmh",
    "range_text",
]


class ParameterError(ValueError):
    """A parameter, mode or floor-point table or an argument is missing, malformed or out of
    range (a ``ValueError``)."""


class ParameterTypeError(ParameterError, TypeError):
    """An argument of the wrong kind (``None``, a name where an object belongs): a
    :class:`ParameterError` and a ``TypeError`` both."""


#: Most speeds one sweep may hold (the CLI's ``--speeds-kmh`` and the workflow's
#: ``ride.speeds``): 100,000 speeds of 6 points x 3 coherence models take about a minute.
MAX_SPEEDS: int = 100_000

#: Highest train speed accepted, km/h: above the wheel-rail world record, 574.8 km/h
#: (TGV "V150", 3 April 2007); the linear model says nothing sensible beyond.
MAX_SPEED_KMH: float = 600.0

#: :data:`MAX_SPEED_KMH` in m/s.
MAX_SPEED_M_S: float = MAX_SPEED_KMH / KMH_PER_M_S


def _show(value: object, limit: int = 80) -> str:
    """``repr`` of a value, shortened for long arrays and strings."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def range_text(
    name: str,
    lo: float = -math.inf,
    hi: float = math.inf,
    unit: str = "",
    *,
    open_lo: bool = False,
    open_hi: bool = False,
) -> str:
    """``"0 < v_m_s <= 166.7 m/s"``: a range as the error messages print it."""
    parts = []
    if lo > -math.inf:
        parts.append(f"{lo:g} {'<' if open_lo else '<='} ")
    parts.append(name)
    if hi < math.inf:
        parts.append(f" {'<' if open_hi else '<='} {hi:g}")
    if lo == -math.inf and hi == math.inf:
        parts.append(" finite")
    return "".join(parts) + (f" {unit}" if unit else "")


def check_number(
    name: str,
    value: object,
    lo: float = -math.inf,
    hi: float = math.inf,
    unit: str = "",
    *,
    open_lo: bool = False,
    open_hi: bool = False,
    error: type[Exception] = ParameterError,
    kind_error: type[Exception] = ParameterTypeError,
) -> float:
    """A finite real number in ``[lo, hi]`` (``open_lo``/``open_hi``: bound excluded).

    Any real number is accepted (``int``, ``float``, ``numpy.int64``, ``numpy.float32``, a
    0-d array); ``bool``, ``None``, strings and complex numbers are not.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        The value to check.
    lo, hi : float
        Bounds of the valid range, in ``unit``.
    unit : str
        The argument's unit, for the message (e.g. ``"m/s"``).
    open_lo, open_hi : bool
        Whether ``lo`` / ``hi`` themselves are excluded.
    error : type of Exception
        Raised for a number out of range or not finite (default :class:`ValueError`).
    kind_error : type of Exception
        Raised for a value that is not a real number (default :class:`TypeError`; an API
        whose contract says ``ValueError`` for every bad value passes that).

    Returns
    -------
    float
        ``value`` as a Python float.

    Raises
    ------
    TypeError
        (or ``kind_error``) For a value that is not a real number.
    ValueError
        (or ``error``) For a number out of range or not finite.
    """
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise kind_error(
            f"{name} = {_show(value)}: expected a number"
            f"{f' in {unit}' if unit else ''}, not {type(value).__name__}"
        )
    x = float(value)
    bad = (
        not math.isfinite(x) or (x <= lo if open_lo else x < lo) or (x >= hi if open_hi else x > hi)
    )
    if bad:
        rng = range_text(name, lo, hi, unit, open_lo=open_lo, open_hi=open_hi)
        raise error(f"{name} = {_show(value)}: expected a finite number, {rng}")
    return x


def check_integer(
    name: str,
    value: object,
    lo: int | None = None,
    hi: int | None = None,
    *,
    error: type[Exception] = ParameterError,
) -> int:
    """An integer (``int`` or numpy integer, not ``bool``, not ``2.0``) in ``[lo, hi]``."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise ParameterTypeError(
            f"{name} = {_show(value)}: expected an integer, not {type(value).__name__}"
        )
    k = int(value)
    if (lo is not None and k < lo) or (hi is not None and k > hi):
        lo_t = -math.inf if lo is None else lo
        hi_t = math.inf if hi is None else hi
        raise error(f"{name} = {k!r}: expected an integer, {range_text(name, lo_t, hi_t)}")
    return k


def check_instance(name: str, value: object, cls: type | tuple[type, ...], expected: str):
    """``value`` itself if it is an instance of ``cls``; else :class:`TypeError` naming ``expected``.

    ``expected`` is the reader's wording, e.g. ``"a railride.model.Model (build_model)"``.
    """
    if not isinstance(value, cls):
        raise ParameterTypeError(
            f"{name} = {_show(value)}: expected {expected}, not {type(value).__name__}"
        )
    return value


def check_choice(name: str, value: object, choices: Iterable[str]) -> str:
    """One of ``choices`` (strings; compared exactly)."""
    options = tuple(choices)
    if not isinstance(value, str):
        raise ParameterTypeError(
            f"{name} = {_show(value)}: expected one of {', '.join(options)}, "
            f"not {type(value).__name__}"
        )
    if value not in options:
        raise ParameterError(f"{name} = {value!r}: expected one of {', '.join(options)}")
    return value


def check_path(name: str, value: object) -> Path:
    """A file-system path given as ``str`` or ``os.PathLike`` (not empty), as a :class:`Path`."""
    if isinstance(value, (bytes, bytearray)) or not isinstance(value, (str, os.PathLike)):
        raise ParameterTypeError(
            f"{name} = {_show(value)}: expected a path (str or os.PathLike), "
            f"not {type(value).__name__}"
        )
    path = Path(value)
    if str(value).strip() == "":
        raise ParameterError(f"{name} = {value!r}: expected a path, not an empty string")
    return path


def _in(unit: str) -> str:
    return f" in {unit}" if unit else ""


def _float_values(name: str, value: object, what: str) -> np.ndarray:
    """``value`` as floats, or :class:`TypeError` saying it is not ``what``."""
    if value is None or isinstance(value, (str, bytes, dict, set, frozenset)):
        raise ParameterTypeError(
            f"{name} = {_show(value)}: expected {what}, not {type(value).__name__}"
        )
    raw = np.asarray(value)
    if raw.dtype == bool or not (
        np.issubdtype(raw.dtype, np.integer) or np.issubdtype(raw.dtype, np.floating)
    ):
        raise ParameterTypeError(f"{name} = {_show(value)}: expected {what}, not dtype {raw.dtype}")
    return raw.astype(float)


def _index_text(arr: np.ndarray, flat: int) -> str:
    """``[3]`` or ``[1, 2]``: the index of element ``flat`` of ``arr``, as printed."""
    return "[" + ", ".join(str(int(k)) for k in np.unravel_index(flat, arr.shape)) + "]"


def as_float_array(name: str, value: object, unit: str = "") -> np.ndarray:
    """``value`` as a float ndarray of any shape (a number: a 0-d array); not range-checked.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        A number or an array-like of real numbers (ints, floats, numpy numbers).
    unit : str
        The argument's unit, for the message (e.g. ``"Hz"``).

    Returns
    -------
    ndarray
        ``value`` converted to float (a new array).

    Raises
    ------
    TypeError
        For ``None``, strings, mappings, sets, booleans and arrays of non-numbers.
    """
    return _float_values(name, value, f"a number or an array of numbers{_in(unit)}")


def _out_of_range(
    arr: np.ndarray, lo: float, hi: float, open_lo: bool, open_hi: bool
) -> np.ndarray:
    bad = ~np.isfinite(arr)
    bad |= (arr <= lo) if open_lo else (arr < lo)
    bad |= (arr >= hi) if open_hi else (arr > hi)
    return bad


def check_array(
    name: str,
    value: object,
    lo: float = -math.inf,
    hi: float = math.inf,
    unit: str = "",
    *,
    open_lo: bool = False,
    open_hi: bool = False,
    min_size: int = 1,
    error: type[Exception] = ParameterError,
) -> np.ndarray:
    """A float array of any shape (a number: 0-d) of finite values in ``[lo, hi]``.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    value : object
        A number or an array-like of real numbers.
    lo, hi : float
        Bounds of the valid range, in ``unit``.
    unit : str
        The argument's unit, for the message.
    open_lo, open_hi : bool
        Whether ``lo`` / ``hi`` themselves are excluded.
    min_size : int
        Fewest elements accepted (0: an empty array is valid).
    error : type of Exception
        Raised for an empty array or an element out of range (default :class:`ValueError`).

    Returns
    -------
    ndarray
        The values as floats, in ``value``'s shape.

    Raises
    ------
    TypeError
        For a value that is not numbers (:func:`as_float_array`).
    ValueError
        (or ``error``) For too few elements, or an element not finite or out of range: the
        message names the first bad element, ``name = v`` for a number and ``name[i] = v``
        for an array.
    """
    arr = as_float_array(name, value, unit)
    if arr.size < min_size:
        raise error(f"{name} has {arr.size} value(s): expected at least {min_size}")
    bad = _out_of_range(arr, lo, hi, open_lo, open_hi)
    if np.any(bad):
        flat = int(np.argmax(bad.ravel()))
        where = _index_text(arr, flat) if arr.ndim else ""
        rng = range_text(name, lo, hi, unit, open_lo=open_lo, open_hi=open_hi)
        x = float(arr.ravel()[flat])
        raise error(f"{name}{where} = {x!r}: expected finite values, {rng}")
    return arr


def check_array_1d(
    name: str,
    value: object,
    lo: float = -math.inf,
    hi: float = math.inf,
    unit: str = "",
    *,
    open_lo: bool = False,
    open_hi: bool = False,
    min_size: int = 1,
    max_size: int | None = None,
    error: type[Exception] = ParameterError,
) -> np.ndarray:
    """A 1-D float array of finite values in ``[lo, hi]``; a scalar counts as one value.

    ``None``, strings, mappings, sets and arrays of non-numbers are :class:`TypeError`; a
    wrong shape or size, a non-finite or out-of-range element is ``error`` naming the first
    bad element and its index.
    """
    what = f"a 1-D array of numbers{_in(unit)}"
    arr = np.atleast_1d(_float_values(name, value, what))
    if arr.ndim != 1:
        raise error(f"{name} has shape {arr.shape}: expected {what}")
    if arr.size < min_size or (max_size is not None and arr.size > max_size):
        size = f"at least {min_size}" if max_size is None else f"{min_size} to {max_size}"
        raise error(f"{name} has {arr.size} value(s): expected {size} ({what})")
    # the range check and its message (``name[i] = v``) are check_array's
    return check_array(
        name, arr, lo, hi, unit, open_lo=open_lo, open_hi=open_hi, min_size=0, error=error
    )


def parse_range(
    name: str,
    value: object,
    lo: float = 0.0,
    hi: float = math.inf,
    unit: str = "",
    max_count: int = MAX_SPEEDS,
    what: str = "values",
) -> np.ndarray:
    """Values from ``"first:last:step"`` (last included when on the step), ``"a,b,c"``, one
    number or a list of numbers; every value in ``lo < v <= hi``, at most ``max_count``.

    The one parser of ranges typed by a user: the CLI's ``--speeds-kmh`` and ``--values``,
    the study sheets' ``speeds_kmh``, the workflow configuration (:func:`parse_speeds_kmh`).

    Parameters
    ----------
    name : str
        Option or key named in the error, e.g. ``"--speeds-kmh"``.
    value : str, number or sequence of numbers
        The text or values, in ``unit``.
    lo, hi : float
        Range of every value, ``lo < v <= hi``, in ``unit``.
    unit : str
        Unit in the message.
    max_count : int
        Most values.
    what : str
        The values' name in the message (``"speeds"``).

    Returns
    -------
    ndarray
        The values, in ``unit``.

    Raises
    ------
    ParameterError
        Naming ``name``, ``value``, the syntax, the range and the count limit.
    """
    bound = range_text("v", lo, hi, unit, open_lo=True)
    expected = (
        f"'first:last:step' with first <= last and step > 0, or a comma-separated list; "
        f"{bound}, at most {max_count} {what}"
    )
    fail = ParameterError(f"{name} = {_show(value)}: expected {expected}")
    try:
        if isinstance(value, str) and ":" in value:
            first, last, step = (float(t) for t in value.split(":"))
            if not (first <= last and step > 0 and math.isfinite(last - first)):
                raise ValueError
            count = math.floor((last - first) / step + 1e-9) + 1
            if count > max_count:
                raise ParameterError(
                    f"{name} = {value!r}: {count} {what}; expected at most {max_count} {what} "
                    "(use a larger step)"
                )
            values = first + step * np.arange(count)
        else:
            items: list
            if isinstance(value, str):
                items = [t for t in value.split(",") if t.strip()]
            elif isinstance(value, (list, tuple, np.ndarray)):
                items = list(np.ravel(value)) if isinstance(value, np.ndarray) else list(value)
            else:
                items = [value]
            if any(isinstance(v, (bool, np.bool_)) or v is None for v in items):
                raise ValueError
            values = np.array([float(v) for v in items], dtype=float)
    except ParameterError:
        raise
    except (TypeError, ValueError):
        raise fail from None
    if values.size > max_count:
        raise ParameterError(f"{name}: {values.size} values, more than the {max_count} allowed")
    if (
        values.size == 0
        or not np.all(np.isfinite(values))
        or np.any((values <= lo) | (values > hi))
    ):
        raise fail
    return values


def parse_speeds_kmh(value: object, name: str = "speeds_kmh") -> np.ndarray:
    """Train speeds, km/h: :func:`parse_range` with ``0 < v <=`` :data:`MAX_SPEED_KMH` and at
    most :data:`MAX_SPEEDS` speeds (the one speed limit of the CLI, sheets, config, library).

    Parameters
    ----------
    value : str, number or sequence of numbers
        ``"90:396:2"``, ``"180,270"``, ``300`` or ``[180, 270]``, km/h.
    name : str
        Option or key named in the error.

    Returns
    -------
    ndarray
        Speeds, km/h.

    Raises
    ------
    ParameterError
        For anything else.
    """
    return parse_range(name, value, 0.0, MAX_SPEED_KMH, "km/h", MAX_SPEEDS, "speeds")

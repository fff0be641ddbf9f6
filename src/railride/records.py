"""Measured ride records: read accelerometer records and evaluate them to EN 12299 and ISO 2631-1.

A record is a CSV file (gzip-compressed when its name ends in ``.gz``) with a column ``t_s``
(time, s, uniformly spaced) and one or more floor accelerations in m/s^2: ``accel_x_m_s2``
(longitudinal), ``accel_y_m_s2`` (lateral), ``accel_z_m_s2`` (vertical). ``accel_m_s2``, the
vertical acceleration column of ``railride simulate``, is read as ``accel_z_m_s2``. An
optional ``point`` column holds several measuring points in one tidy file (as ``simulate``
writes it): each point's rows are a record of their own, in file order. Other columns are
ignored.

Evaluation (:func:`evaluate`), per point, SI units:

* **weighting**: causal digital filters (:mod:`railride.weighting_filters`: poles matched,
  within 0.6 % of the analogue response up to fs/4 for fs >= 200 Hz), Wd for x and y, Wb for
  z (EN 12299 constants by default), Wk for z in ISO 2631-1. Each axis's mean is removed
  first (a DC offset of the transducer would otherwise start the 0.4 Hz high-pass ringing);
  the filters start from rest, so the first 5 s block carries their start-up (the 0.4 Hz
  high-pass decays by 1e-3 in about 4 s). ``periodic=True`` instead runs each filter over the
  record's own last 12 s first, the steady state of a periodic record (what ``simulate``
  writes: one period of a periodic track).
* **EN 12299**: the r.m.s. of consecutive whole 5 s blocks of each weighted axis (an
  incomplete last block is dropped), their 95th percentiles ``a_XP95``, ``a_YP95``, ``a_ZP95``
  (``numpy.percentile``, linear interpolation), the mean comfort
  ``N_MV = 6 sqrt(a_XP95^2 + a_YP95^2 + a_ZP95^2)`` when all three axes are present, and the
  one-axis parts ``N_MVX``, ``N_MVY``, ``N_MVZ`` (6 a_P95) of those present; the continuous
  comfort Cc(t), the running r.m.s. over the last 5 s (defined from t = 5 s), and its maximum
  ``Cc_x_max``, ``Cc_y_max``, ``Cc_z_max``.
* **Sperling**: ``Wz_y`` (lateral B_w) and ``Wz_z`` (vertical B_s) from the record's power
  spectrum (:func:`railride.comfort.sperling_wz_time`).
* **ISO 2631-1**: the weighted r.m.s. ``a_w_x``, ``a_w_y`` (Wd) and ``a_w_z`` (Wk), the
  vibration total value ``a_w = sqrt((kx a_wx)^2 + (ky a_wy)^2 + (kz a_wz)^2)`` with the
  multipliers for comfort, kx = ky = kz = 1 (ISO 2631-1:1997 8.2.3; 1.4 for x and y applies to
  health, not evaluated here), the vibration dose value ``VDV_z = (int a_wz^4 dt)^(1/4)``
  (m/s^1.75) and the crest factor ``crest_factor_z = max|a_wz| / a_w_z``.

A sample rate too low for the weightings is refused: Wb needs fs >= 64 Hz (its 16 Hz corners
at or below fs/4, :func:`railride.weighting_filters.min_sample_rate`). A record shorter than one
5 s block is refused. Every problem with a file is a ``ValueError`` naming the file, the
column and the row (data rows counted from 1, blank lines not counted).
"""

from __future__ import annotations

import gzip
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from . import comfort
from ._checks import ParameterError, check_number, check_path
from .weighting_filters import min_sample_rate

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "AXES",
    "AXIS_COLUMNS",
    "READ_BYTES_PER_ROW",
    "Evaluation",
    "Record",
    "blocks_table",
    "evaluate",
    "evaluate_file",
    "read_records",
    "record_figure",
    "summary_table",
    "weighted_axes",
]

#: The axes of a record and their acceleration columns (m/s^2).
AXES = ("x", "y", "z")
AXIS_COLUMNS = {"x": "accel_x_m_s2", "y": "accel_y_m_s2", "z": "accel_z_m_s2"}
#: The vertical acceleration column of ``railride simulate``, read as z.
SIMULATE_COLUMN = "accel_m_s2"
#: Memory a record holds per row while it is read and evaluated, bytes: this plus
#: :data:`READ_BYTES_PER_COLUMN` per column of its header (measured: 139 B per row for
#: t_s + one axis at 4 million rows, 176 B for three axes, 82 B with a point column of two
#: points; the estimate is ~20-130 % above). The row count comes from the file's size
#: (:mod:`railride.tablefile`); above the memory limit (:mod:`railride.budget`, 2 GB: about
#: 12 million rows of one axis, 55 min at 4 kHz) the file is refused before it is read.
READ_BYTES_PER_ROW = 120.0
READ_BYTES_PER_COLUMN = 24.0
#: Time per row to read and evaluate, s (measured ~1 us on a loaded 2-core machine).
READ_S_PER_ROW = 1.5e-6
#: Time per point of a record beyond its rows, s (measured 6.5 ms a point, 2,000 points of
#: 7 s each, on a loaded 2-core machine).
EVALUATE_S_PER_POINT = 0.01
#: Relative tolerance on the time step (the times are printed with 10 significant digits).
STEP_RTOL = 1e-6
#: History run through the filters first for ``periodic=True``, s (Wb's 0.4 Hz high-pass
#: decays by 1e-9 in 11.7 s).
PERIODIC_HISTORY_S = 12.0
#: EN 12299 weightings per axis and ISO 2631-1 weightings per axis.
EN_WEIGHTING = {"x": "Wd", "y": "Wd", "z": "Wb"}
ISO_WEIGHTING = {"x": "Wd", "y": "Wd", "z": "Wk"}
#: ISO 2631-1 multipliers for comfort (8.2.3).
ISO_K = {"x": 1.0, "y": 1.0, "z": 1.0}


@dataclass(frozen=True, eq=False)
class Record:
    """One measuring point's record.

    Attributes
    ----------
    point : str
        Point name ("" when the file has no ``point`` column).
    t0_s : float
        Time of the first sample, s.
    fs_hz : float
        Sample rate, Hz (1 / the time step).
    accel : mapping of str to ndarray
        Acceleration per axis present ("x", "y", "z"), m/s^2, one value per sample.
    source : str
        The file it was read from.
    """

    point: str
    t0_s: float
    fs_hz: float
    accel: Mapping[str, np.ndarray]
    source: str = ""

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return next(iter(self.accel.values())).size

    @property
    def duration_s(self) -> float:
        """Record length ``n_samples / fs_hz``, s."""
        return self.n_samples / self.fs_hz


@dataclass(frozen=True, eq=False)
class Evaluation:
    """EN 12299 / ISO 2631-1 evaluation of one record.

    Attributes
    ----------
    point : str
        Point name.
    values : dict of str to (float, str)
        Quantity -> (value, unit); the rows of :func:`summary_table`.
    blocks : DataFrame
        One row per whole 5 s block: ``block`` (from 0), ``t_start_s``, ``t_end_s`` and the
        block r.m.s. ``a_x_wd_m_s2``, ``a_y_wd_m_s2``, ``a_z_wb_m_s2`` of the axes present
        (equal to Cc at the block's end).
    cc : DataFrame
        Cc(t) every 0.1 s from t0 + 5 s: ``t_s`` and ``cc_x_m_s2`` ... of the axes present.
    psd : DataFrame
        Welch PSD of each (unweighted) axis: ``f_hz``, ``psd_x_m2_s4_per_hz`` ... (Hann
        window, 20 s segments or the record if shorter, half overlap).
    """

    point: str
    values: dict
    blocks: pd.DataFrame
    cc: pd.DataFrame
    psd: pd.DataFrame


# ------------------------------------------------------------------------------ reading
def _fail(path: Path, where: str, what: str) -> ParameterError:
    return ParameterError(f"record {str(path)!r}{where}: {what}")


def _read_frame(path: Path) -> pd.DataFrame:
    from . import tablefile

    try:
        with tablefile.open_table(
            path,
            f"record {str(path)!r}",
            READ_BYTES_PER_ROW,
            READ_S_PER_ROW,
            bytes_per_column=READ_BYTES_PER_COLUMN,
        ) as handle:
            return pd.read_csv(handle, dtype={"point": str}, engine="c", low_memory=False)
    except pd.errors.EmptyDataError:
        raise _fail(path, "", "the file is empty (expected a header with t_s)") from None
    except (OSError, EOFError, gzip.BadGzipFile) as exc:
        raise _fail(path, "", f"cannot be read ({type(exc).__name__}: {exc})") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise _fail(path, "", f"is not a CSV table ({' '.join(str(exc).split())})") from None


def _numbers(path: Path, frame: pd.DataFrame, column: str, unit: str) -> np.ndarray:
    """A column as floats; the first empty, non-numeric or infinite cell names its row."""
    col = frame[column]
    if not pd.api.types.is_numeric_dtype(col):
        values = pd.to_numeric(col, errors="coerce").to_numpy(dtype=float)
        text = col
    else:
        values = col.to_numpy(dtype=float)
        text = None
    bad = ~np.isfinite(values)
    if np.any(bad):
        i = int(np.argmax(bad))
        cell = None if text is None else text.iloc[i]
        if cell is None or (isinstance(cell, float) and np.isnan(cell)):
            shown, why = "the cell", "is empty or NaN (a gap in the record)"
        elif np.isnan(values[i]):
            shown, why = repr(cell), "is not a number"
        else:
            shown, why = repr(cell), "is not finite"
        if cell is None and np.isinf(values[i]):
            shown, why = repr(float(values[i])), "is not finite"
        raise _fail(
            path,
            f", column {column!r}, row {i + 1}",
            f"{shown} {why}; expected a finite value in {unit} ({int(bad.sum())} such "
            "cell(s) in the column)",
        )
    return values


def _check_times(path: Path, t: np.ndarray, rows: np.ndarray, label: str) -> float:
    """Uniform, strictly increasing times: the sample rate, Hz."""
    where = f", column 't_s'{label}"
    if t.size < 2:
        raise _fail(path, where, f"{t.size} sample(s); a record needs at least one 5 s block")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        raise _fail(
            path,
            f"{where}, row {rows[i + 1] + 1}",
            f"t_s = {t[i + 1]!r} does not follow t_s = {t[i]!r} (row {rows[i] + 1}): times "
            "must be strictly increasing",
        )
    step = float(np.median(dt))
    off = np.abs(dt - step) > STEP_RTOL * step + 1e-12 * max(abs(t[0]), abs(t[-1]))
    if np.any(off):
        i = int(np.argmax(off))
        kind = (
            f"a gap of {dt[i]:.6g} s ({dt[i] / step - 1:.3g} missing samples)"
            if dt[i] > 1.5 * step
            else f"a step of {dt[i]:.6g} s"
        )
        raise _fail(
            path,
            f"{where}, row {rows[i + 1] + 1}",
            f"{kind} after t_s = {t[i]!r}, where the record's step is {step:.6g} s "
            f"({1 / step:.6g} Hz): the time steps must be uniform (to {STEP_RTOL:g} relative); "
            "resample the record or split it at the gap",
        )
    # the rate from the whole span (more digits than one printed step)
    return (t.size - 1) / (t[-1] - t[0])


def read_records(path: str | Path) -> list[Record]:
    """Read a ride record file (module docstring): one :class:`Record` per point.

    Parameters
    ----------
    path : str or Path
        CSV file (``.gz``: gzip) with ``t_s`` (s), one or more of ``accel_x_m_s2``,
        ``accel_y_m_s2``, ``accel_z_m_s2`` (or ``accel_m_s2`` for z), m/s^2, and optionally
        ``point``.

    Returns
    -------
    list of Record
        In the order the points first appear.

    Raises
    ------
    railride._checks.ParameterError
        Naming the file, and the column and row where there is one: a missing or unreadable
        file, no ``t_s`` or no acceleration column, a repeated column, no rows, an empty, non-
        numeric or infinite cell, times not increasing or not uniform (a gap), an empty point
        name, fewer samples than one 5 s block, a sample rate too low for the weightings.
    """
    path = check_path("path", path)
    if not path.is_file():
        what = (
            "is a directory, not a file"
            if path.is_dir()
            else ("is not a regular file" if path.exists() else "no such file")
        )
        raise _fail(path, "", what)
    frame = _read_frame(path)
    header = [str(c) for c in frame.columns]
    clean = [c.split(".")[0] if c.rsplit(".", 1)[-1].isdigit() else c for c in header]
    seen = {c for c in clean if clean.count(c) > 1 and c in header}
    if seen:
        raise _fail(path, f", column {min(seen)!r}", "appears more than once in the header")
    if "t_s" not in header:
        raise _fail(path, "", f"no column 't_s' (time, s); header: {header[:12]}")
    columns = {a: c for a, c in AXIS_COLUMNS.items() if c in header}
    if "z" not in columns and SIMULATE_COLUMN in header:
        columns["z"] = SIMULATE_COLUMN
    if not columns:
        extra = (
            " (a roll record of simulate --quantity roll is not a floor acceleration)"
            if "roll_accel_rad_s2" in header
            else ""
        )
        raise _fail(
            path,
            "",
            f"no acceleration column: expected one or more of {list(AXIS_COLUMNS.values())} "
            f"(or {SIMULATE_COLUMN!r}), m/s^2{extra}; header: {header[:12]}",
        )
    if frame.empty:
        raise _fail(path, "", "has a header but no rows")
    t = _numbers(path, frame, "t_s", "s")
    acc = {a: _numbers(path, frame, c, "m/s^2") for a, c in columns.items()}
    if "point" in header:
        names = frame["point"].to_numpy(dtype=object)
        empty = np.array([pd.isna(n) or not str(n).strip() for n in names])
        if np.any(empty):
            i = int(np.argmax(empty))
            raise _fail(path, f", column 'point', row {i + 1}", "is empty; expected a point name")
        codes, uniques = pd.factorize(names.astype(str))
        groups = [(str(u), np.flatnonzero(codes == k)) for k, u in enumerate(uniques)]
    else:
        groups = [("", np.arange(t.size))]
    out = []
    for name, rows in groups:
        label = f" (point {name!r})" if name else ""
        fs = _check_times(path, t[rows], rows, label)
        record = Record(
            name, float(t[rows[0]]), fs, {a: v[rows] for a, v in acc.items()}, str(path)
        )
        _check_record(record, f"record {str(path)!r}{label}")
        out.append(record)
    return out


def _check_record(record: Record, what: str) -> None:
    need = max(min_sample_rate(EN_WEIGHTING[a], "en12299") for a in record.accel)
    if "z" in record.accel:
        need = max(need, min_sample_rate("Wk"))
    if record.fs_hz < need * (1 - 1e-9):
        raise ValueError(
            f"{what}, column 't_s': sample rate {record.fs_hz:.6g} Hz is too low for the "
            f"weightings of axes {', '.join(record.accel)}: every corner frequency but the "
            f"100 Hz band limit must lie at or below fs/4, so fs >= {need:g} Hz"
        )
    block = round(comfort.BLOCK_S * record.fs_hz)
    if record.n_samples < block:
        raise ValueError(
            f"{what}, column 't_s': {record.n_samples} samples ({record.duration_s:.6g} s) are "
            f"shorter than one {comfort.BLOCK_S:g} s block of EN 12299 ({block} samples at "
            f"{record.fs_hz:.6g} Hz)"
        )


# ---------------------------------------------------------------------------- evaluation
def _weighted(x: np.ndarray, name: str, fs: float, variant: str | None, periodic: bool):
    a = x - x.mean()
    if not periodic:
        return comfort.weight_signal(name, a, fs, variant)
    lead = min(round(PERIODIC_HISTORY_S * fs), a.size * 50)
    reps = -(-lead // a.size)
    history = np.tile(a, reps)[reps * a.size - lead :]
    return comfort.weight_signal(name, np.concatenate((history, a)), fs, variant)[lead:]


def weighted_axes(
    record: Record, variant: str | None = "en12299", periodic: bool = False
) -> dict[str, np.ndarray]:
    """The EN 12299-weighted accelerations of a record: Wd for x and y, Wb for z.

    Parameters
    ----------
    record : Record
        The record.
    variant : {None, "iso8041", "en12299"}
        Wb constants (:func:`railride.comfort.weighting`).
    periodic : bool
        Treat the record as one period of a periodic signal (filters in steady state).

    Returns
    -------
    dict of str to ndarray
        Weighted acceleration per axis, m/s^2.
    """
    return {
        a: _weighted(x, EN_WEIGHTING[a], record.fs_hz, variant, periodic)
        for a, x in record.accel.items()
    }


def evaluate(
    record: Record,
    variant: str | None = "en12299",
    periodic: bool = False,
    block_s: float = comfort.BLOCK_S,
) -> Evaluation:
    """EN 12299, Sperling and ISO 2631-1 indices of one record (module docstring).

    Parameters
    ----------
    record : Record
        From :func:`read_records` (or built by hand: ``accel`` per axis in m/s^2).
    variant : {None, "iso8041", "en12299"}
        Wb constants of the EN 12299 indices (default EN 12299's own).
    periodic : bool
        The record is one period of a periodic signal (as ``railride simulate`` writes it):
        the filters run in their steady state from the first sample.
    block_s : float
        Block length of the percentiles and the running window of Cc, s (EN 12299: 5).

    Returns
    -------
    Evaluation

    Raises
    ------
    ValueError
        For a sample rate too low for the weightings or a record shorter than one block.
    """
    block_s = check_number("block_s", block_s, 0.0, unit="s", open_lo=True)
    _check_record(record, f"record {record.source or record.point!r}")
    fs = record.fs_hz
    n_block = round(block_s * fs)
    nb = record.n_samples // n_block
    values: dict[str, tuple[float, str]] = {}
    weighted = weighted_axes(record, variant, periodic)
    blocks = pd.DataFrame(
        {
            "block": np.arange(nb),
            "t_start_s": record.t0_s + np.arange(nb) * n_block / fs,
            "t_end_s": record.t0_s + (np.arange(nb) + 1) * n_block / fs,
        }
    )
    step = max(1, round(0.1 * fs))
    cc_index = np.arange(n_block - 1, record.n_samples, step)
    cc = pd.DataFrame({"t_s": record.t0_s + (cc_index + 1) / fs})
    p95 = {}
    for a, w in weighted.items():
        sq = w * w
        br = np.sqrt(sq[: nb * n_block].reshape(nb, n_block).mean(axis=1))
        blocks[f"a_{a}_{EN_WEIGHTING[a].lower()}_m_s2"] = br
        p95[a] = float(np.percentile(br, 95))
        values[f"a_{a.upper()}P95"] = (p95[a], "m/s^2")
        values[f"N_MV{a.upper()}"] = (6.0 * p95[a], "-")
        c = np.concatenate(([0.0], np.cumsum(sq)))
        running = np.sqrt(np.maximum(c[n_block:] - c[:-n_block], 0.0) / n_block)
        cc[f"cc_{a}_m_s2"] = running[cc_index - (n_block - 1)]
        values[f"Cc_{a}_max"] = (float(running.max()), "m/s^2")
    if len(p95) == 3:
        values["N_MV"] = (comfort.n_mv(p95["x"], p95["y"], p95["z"]), "-")
    for a, direction in (("y", "lateral"), ("z", "vertical")):
        if a in record.accel:
            values[f"Wz_{a}"] = (comfort.sperling_wz_time(record.accel[a], fs, direction), "-")
    iso = {}
    for a, x in record.accel.items():
        w = (
            weighted[a]
            if ISO_WEIGHTING[a] == EN_WEIGHTING[a]
            else _weighted(x, ISO_WEIGHTING[a], fs, None, periodic)
        )
        iso[a] = float(np.sqrt(np.mean(w * w)))
        values[f"a_w_{a}"] = (iso[a], "m/s^2")
        if a == "z":
            values["VDV_z"] = (float(np.sum(w**4) / fs) ** 0.25, "m/s^1.75")
            values["crest_factor_z"] = (
                float(np.max(np.abs(w)) / iso[a]) if iso[a] > 0 else math.nan,
                "-",
            )
    values["a_w"] = (float(math.sqrt(sum((ISO_K[a] * v) ** 2 for a, v in iso.items()))), "m/s^2")
    values["duration_s"] = (record.duration_s, "s")
    values["fs_hz"] = (fs, "Hz")
    values["n_blocks"] = (float(nb), "-")
    return Evaluation(record.point, values, blocks, cc, _psd(record))


def _psd(record: Record) -> pd.DataFrame:
    from scipy import signal

    nper = min(record.n_samples, round(20.0 * record.fs_hz))
    columns: dict[str, np.ndarray] = {}
    for a, x in record.accel.items():
        f, p = signal.welch(x, fs=record.fs_hz, window="hann", nperseg=nper, detrend="constant")
        columns.setdefault("f_hz", f)
        columns[f"psd_{a}_m2_s4_per_hz"] = p
    return pd.DataFrame(columns)


def summary_table(evaluations: list[Evaluation]) -> pd.DataFrame:
    """The tidy summary of several evaluations: ``point, quantity, value, unit``.

    Parameters
    ----------
    evaluations : list of Evaluation
        From :func:`evaluate`.

    Returns
    -------
    DataFrame
        One row per (point, quantity), N_MV first.
    """
    order = ["N_MV", "N_MVX", "N_MVY", "N_MVZ", "a_XP95", "a_YP95", "a_ZP95"]
    rows = []
    for e in evaluations:
        keys = [k for k in order if k in e.values] + [k for k in e.values if k not in order]
        rows += [(e.point, k, e.values[k][0], e.values[k][1]) for k in keys]
    return pd.DataFrame(rows, columns=["point", "quantity", "value", "unit"])


def blocks_table(evaluations: list[Evaluation]) -> pd.DataFrame:
    """Per-block values of several evaluations, a ``point`` column first.

    Parameters
    ----------
    evaluations : list of Evaluation
        From :func:`evaluate`.

    Returns
    -------
    DataFrame
        :attr:`Evaluation.blocks` of each, stacked.
    """
    return pd.concat(
        [e.blocks.assign(point=e.point)[["point", *e.blocks.columns]] for e in evaluations],
        ignore_index=True,
    )


def evaluate_file(
    path: str | Path,
    variant: str | None = "en12299",
    periodic: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> list[Evaluation]:
    """:func:`read_records` then :func:`evaluate` for every point of the file.

    Parameters
    ----------
    path : str or Path
        The record file.
    variant : {None, "iso8041", "en12299"}
        Wb constants.
    periodic : bool
        See :func:`evaluate`.
    progress : callable(done, total), optional
        Called after every point (:mod:`railride.progress`).

    Returns
    -------
    list of Evaluation
        One per point.

    Raises
    ------
    railride.budget.ResourceError
        For more points than the time limit holds at :data:`EVALUATE_S_PER_POINT` each
        (checked after reading, before evaluating).
    """
    from . import budget

    recs = read_records(path)
    budget.check(
        f"record {str(path)!r} ({len(recs)} points)",
        0.0,
        EVALUATE_S_PER_POINT * len(recs),
        f"{len(recs)} points evaluated one by one",
        "split the record",
    )
    out = []
    for r in recs:
        out.append(evaluate(r, variant, periodic))
        if progress is not None:
            progress(len(out), len(recs))
    return out


# ------------------------------------------------------------------------------- figure
#: EN 12299 N_MV class limits divided by 6: the weighted r.m.s. one axis alone would need to
#: reach each class (the standard's own Cc classes were not available; docs/measured.md).
CC_CLASSES = (
    (0.0, 1.5 / 6, "very comfortable"),
    (1.5 / 6, 2.5 / 6, "comfortable"),
    (2.5 / 6, 3.5 / 6, "medium"),
    (3.5 / 6, 4.5 / 6, "uncomfortable"),
    (4.5 / 6, math.inf, "very uncomfortable"),
)


def record_figure(evaluation: Evaluation) -> Figure:
    """Cc(t) with the comfort classes shaded (left) and the acceleration PSDs (right).

    Parameters
    ----------
    evaluation : Evaluation
        From :func:`evaluate`.

    Returns
    -------
    matplotlib.figure.Figure
        Its data are ``evaluation.cc`` and ``evaluation.psd``.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4), layout="constrained")
    ax_cc, ax_psd = fig.subplots(1, 2)
    cols = [c for c in evaluation.cc.columns if c.startswith("cc_")]
    top = max(float(evaluation.cc[c].max()) for c in cols) * 1.15
    shades = ("#e8f5e9", "#f1f8e9", "#fffde7", "#fff3e0", "#ffebee")
    for (lo, hi, label), colour in zip(CC_CLASSES, shades):
        if lo < top:
            ax_cc.axhspan(lo, min(hi, top), color=colour, zorder=0)
            ax_cc.text(
                evaluation.cc["t_s"].iloc[0], min(hi, top), f" {label}", va="top", fontsize=7
            )
    for c in cols:
        ax_cc.plot(evaluation.cc["t_s"], evaluation.cc[c], lw=0.8, label=f"Cc {c[3]}")
    ax_cc.set(xlabel="t (s)", ylabel="Cc, weighted 5 s r.m.s. (m/s$^2$)", ylim=(0, top))
    ax_cc.legend(loc="lower right", fontsize=8)
    psd = evaluation.psd
    for c in [c for c in psd.columns if c.startswith("psd_")]:
        keep = psd["f_hz"] > 0
        ax_psd.loglog(psd["f_hz"][keep], psd[c][keep], lw=0.8, label=c[4])
    ax_psd.set(xlabel="f (Hz)", ylabel="acceleration PSD ((m/s$^2$)$^2$/Hz)")
    ax_psd.legend(fontsize=8)
    fig.suptitle(f"ride record {evaluation.point or ''}".strip(), fontsize=10)
    return fig

"""Writing result files: one atomic writer for CSV, text and figures, with clear errors.

Every file goes through :func:`write_atomic`: the content is written to a temporary file in
the target's folder and renamed onto the target, so a reader (or a rerun) never sees a
half-written result; a failure or an interruption leaves the previous target untouched.

* **Errors name the target.** Any OS error (read-only folder, the target is a folder, a
  parent is a regular file, disk full) becomes one :class:`OutputError` naming the target
  path and the reason; the temporary file and any folder created for the target are
  removed. :func:`check_target` finds most of these before any computation starts.
* **Temporary files do not outlive their writer.** They are named
  ``.<target name>.<host>-<pid>.<random>.tmp`` and every write first deletes the temporary
  files of the same target left by a writer that no longer runs (killed by SIGKILL or a power
  cut), so a rerun leaves none behind. Temporary files of a live process are left alone.
* **Durable.** The temporary file is fsynced before the rename and the folder after it, so
  after a power cut the target holds either the previous content or the whole new one.
* **SIGTERM and SIGINT clean up.** SIGINT raises ``KeyboardInterrupt``; after
  :func:`raise_on_sigterm` SIGTERM raises :class:`Terminated`: either way the temporary file
  is removed on the way out (the CLI and the workflow scripts install it).
* A target that exists and is not a regular file (``/dev/null``, ``/dev/full``, a FIFO) is
  written directly: renaming onto it would replace the device with a file.

The CLI (``railride.cli``) and the workflow scripts (``workflow/scripts/_common.py``) both
write through this module.
"""

from __future__ import annotations

import errno
import math
import os
import re
import secrets
import signal
import socket
import threading
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only: this module imports neither pandas nor matplotlib
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = [
    "OutputError",
    "Terminated",
    "check_target",
    "raise_on_sigterm",
    "remove_stale_temporaries",
    "save_figure",
    "write_atomic",
    "write_csv",
    "write_text",
]

#: Float format of every CSV written by railride (byte-identical reruns).
FLOAT_FORMAT = "%.10g"
#: A temporary file whose writer cannot be identified (another naming scheme) is removed once
#: it is this old (s).
LEGACY_TEMP_AGE_S = 3600.0


class OutputError(OSError):
    """A result file could not be written; the message names the target and the reason."""


class Terminated(BaseException):
    """SIGTERM arrived (after :func:`raise_on_sigterm`); like ``KeyboardInterrupt``, not an
    ``Exception``, so only clean-up code (``finally``) runs on the way out."""


def _terminated(signum: int, frame: object) -> None:
    raise Terminated(f"signal {signum}")


def raise_on_sigterm() -> bool:
    """Make SIGTERM raise :class:`Terminated` in the main thread, so that ``finally`` blocks
    (the removal of :func:`write_atomic`'s temporary file) run instead of the process ending
    on the spot.

    Returns
    -------
    bool
        Whether the handler was installed (only the main thread can install one).
    """
    if threading.current_thread() is not threading.main_thread():
        return False
    signal.signal(signal.SIGTERM, _terminated)
    return True


def _host() -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", socket.gethostname())[:32] or "host"


def _reason(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.errno is not None:
        text = {
            errno.EACCES: "permission denied (the folder is not writable)",
            errno.EPERM: "operation not permitted",
            errno.EROFS: "read-only file system",
            errno.ENOSPC: "no space left on the device (disk full)",
            errno.EDQUOT: "disk quota exceeded",
            errno.EISDIR: "it is a directory",
            errno.ENOTDIR: "a parent path is a regular file, not a folder",
            errno.ENAMETOOLONG: "the file name is too long",
        }.get(exc.errno)
        if text:
            return text
        return exc.strerror or str(exc)
    return str(exc) or type(exc).__name__


def _path(path: object) -> Path:
    if isinstance(path, (bytes, bytearray)) or not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"output path = {path!r}: expected a str or os.PathLike")
    if str(path).strip() == "":
        raise OutputError("output path = '': expected a file name")
    return Path(path)


def check_target(path: str | os.PathLike) -> Path:
    """Check, before computing, that a result can be written to ``path``.

    Refuses an existing directory, a path under a regular file, a folder that exists and is
    not writable by this user (as root every folder is writable), and a name ending in a
    separator. Does not create anything.

    Parameters
    ----------
    path : str or path-like
        The file to write.

    Returns
    -------
    Path
        The path.

    Raises
    ------
    OutputError
        Naming ``path`` and the reason.
    """
    target = _path(path)
    text = os.fspath(path)
    if text.endswith(("/", os.sep)):
        raise OutputError(f"{target}: cannot write: expected a file name, not a folder")
    if target.is_dir():
        raise OutputError(f"{target}: cannot write: it is a directory")
    if target.exists() and not target.is_file():
        return target  # a device or FIFO, written directly
    parent = target.parent
    while not parent.exists():
        if parent == parent.parent:
            break
        parent = parent.parent
    if parent.exists() and not parent.is_dir():
        raise OutputError(
            f"{target}: cannot write: its parent {parent} is a regular file, not a folder"
        )
    if parent.is_dir() and not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{target}: cannot write: folder {parent} is not writable")
    if target.exists() and not os.access(target.parent, os.W_OK | os.X_OK):
        raise OutputError(f"{target}: cannot write: folder {target.parent} is not writable")
    return target


_TEMP = re.compile(r"^\.(?P<name>.+)\.(?P<host>[A-Za-z0-9_]+)-(?P<pid>\d+)\.[0-9a-f]{8}\.tmp$")


def _zombie(pid: int) -> bool:
    """Whether ``pid`` has ended but not been reaped (state Z or X in ``/proc/<pid>/stat``).

    A writer killed by SIGKILL whose parent died with it (``killpg``) stays a zombie until its
    new parent reaps it, and in a container whose init does not reap, that is never: its pid
    still answers ``kill(pid, 0)``. Where ``/proc`` is missing (not Linux) it is never a zombie.
    """
    try:
        with open(f"/proc/{pid}/stat", "rb") as handle:
            stat = handle.read()
    except OSError:
        return False
    # "pid (comm) state ...": comm may hold spaces and parentheses, so split at the last ')'
    fields = stat[stat.rfind(b")") + 1 :].split()
    return bool(fields) and fields[0] in (b"Z", b"X")


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else
        return not _zombie(pid)
    return not _zombie(pid)


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Delete temporary files of ``path`` whose writer no longer runs.

    Ours (``.<name>.<host>-<pid>.<hex>.tmp``): removed when written on this host by a process
    that has ended. Others starting with ``.<name>.`` and containing ``.tmp`` (an older naming
    scheme, e.g. ``.fig04.pdf.k2j3.tmp.pdf``): removed once older than
    :data:`LEGACY_TEMP_AGE_S`. Errors while deleting are ignored (the next run retries).

    Parameters
    ----------
    path : str or path-like
        The result file whose temporaries are looked for (in its folder).

    Returns
    -------
    list of Path
        The files removed.
    """
    target = _path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        return []
    removed = []
    prefix = f".{target.name}."
    host = _host()
    now = time.time()
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return []
    for entry in entries:
        if not entry.name.startswith(prefix) or ".tmp" not in entry.name[len(prefix) - 1 :]:
            continue
        m = _TEMP.match(entry.name)
        try:
            if m and m.group("name") == target.name:
                if m.group("host") != host or _alive(int(m.group("pid"))):
                    continue
            elif m or now - entry.stat(follow_symlinks=False).st_mtime < LEGACY_TEMP_AGE_S:
                continue
            if not entry.is_file(follow_symlinks=False):
                continue
            os.unlink(entry.path)
            removed.append(Path(entry.path))
        except OSError:
            continue
    return removed


def _fsync(path: Path) -> None:
    """Flush a file's (or a folder's entries') data to the device.

    A file system that cannot sync a folder (EINVAL, some network or FUSE mounts) is let be:
    the rename is then as durable as that file system makes it.
    """
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    except OSError as exc:
        if exc.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path: str | os.PathLike, fill: Callable[[str], None]) -> Path:
    """Write one result file atomically: ``fill(temporary_path)`` writes it, then a rename.

    Parameters
    ----------
    path : str or PathLike
        The target. Missing parent folders are created (and removed again on failure).
    fill : callable
        Called with the temporary file's path (in the target's folder), which it must write
        completely (e.g. ``frame.to_csv``, ``figure.savefig``). For a target that exists and
        is not a regular file (a device, a FIFO) it is called with the target itself.

    Returns
    -------
    Path
        The target.

    Raises
    ------
    OutputError
        The file could not be written (naming the target and the reason); nothing is left
        behind. Exceptions raised by ``fill`` for other reasons propagate unchanged, after the
        temporary file is removed.
    """
    target = _path(path)
    if target.exists() and not target.is_file() and not target.is_dir():
        try:
            fill(os.fspath(target))  # device or FIFO: no rename
        except OSError as exc:
            raise OutputError(f"{target}: cannot write: {_reason(exc)}") from None
        return target
    check_target(target)
    created = []
    parent = target.parent
    missing = []
    while not parent.exists() and parent != parent.parent:
        missing.append(parent)
        parent = parent.parent
    tmp = None
    try:
        for folder in reversed(missing):
            folder.mkdir()
            created.append(folder)
        remove_stale_temporaries(target)
        tmp = target.parent / f".{target.name}.{_host()}-{os.getpid()}.{secrets.token_hex(4)}.tmp"
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666 & ~_umask())
        os.close(fd)
        fill(os.fspath(tmp))
        _fsync(tmp)  # the content on disk before the rename makes it visible
        os.replace(tmp, target)
        tmp = None
        _fsync(target.parent)  # ... and the rename itself
    except OSError as exc:
        raise OutputError(f"{target}: cannot write: {_reason(exc)}") from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        if tmp is not None or not target.exists():
            for folder in reversed(created):
                try:
                    folder.rmdir()
                except OSError:
                    break
    return target


#: Rows of a CSV written at a time by :func:`write_csv` (progress between blocks).
CSV_BLOCK_ROWS = 100_000


#: Characters that make the csv module quote a field (QUOTE_MINIMAL, ``\n`` line ends).
_CSV_SPECIAL = re.compile(r'[,"\r\n]')


def _csv_columns(frame: pd.DataFrame, float_format) -> list[list[str]] | None:
    """The fields of ``frame`` as ``to_csv(index=False, float_format=...)`` writes them, one
    list of str per column, or None where that is not certain (then :func:`write_csv` calls
    ``to_csv``): only bool, int64, float64 (``float_format % x``, NaN empty) and text columns
    (missing values empty), at least two columns and one row, and no field or column name
    that the csv module would quote (a comma, a double quote or a line break)."""
    import numpy as np  # imported already: the frame is a pandas one
    import pandas as pd

    if not isinstance(float_format, str) or frame.shape[1] < 2 or frame.shape[0] == 0:
        return None
    names = [str(c) for c in frame.columns]
    if not all(isinstance(c, str) for c in frame.columns) or _CSV_SPECIAL.search("".join(names)):
        return None
    fmt, isnan = float_format.__mod__, math.isnan
    out = []
    for k in range(frame.shape[1]):
        col = frame.iloc[:, k]
        dt = col.dtype
        if dt == np.float64:
            out.append(["" if isnan(x) else fmt(x) for x in col.tolist()])
        elif dt == np.bool_:
            out.append(["True" if x else "False" for x in col.tolist()])
        elif dt == np.int64:
            out.append([str(x) for x in col.tolist()])
        elif dt == object or isinstance(dt, pd.StringDtype):
            strs, miss = col.tolist(), col.isna().to_numpy()
            if miss.any():
                strs = ["" if m else v for v, m in zip(strs, miss.tolist())]
            if dt == object and not all(isinstance(v, str) for v in strs):
                return None
            if _CSV_SPECIAL.search("".join(strs)):
                return None
            out.append(strs)
        else:
            return None
    return out


def write_csv(
    frame: pd.DataFrame,
    path: str | os.PathLike,
    float_format: str = FLOAT_FORMAT,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    r"""``frame`` as CSV, atomically: no index, ``\n`` line ends.

    Parameters
    ----------
    frame : pandas.DataFrame
        The table.
    path : str or path-like
        The file to write.
    float_format : str
        ``printf`` format of the floats (``%.10g``: byte-identical reruns).
    progress : callable(done, total), optional
        Called after every :data:`CSV_BLOCK_ROWS` rows (:mod:`railride.progress`); the file
        is the same bytes as one ``to_csv`` call.

    Returns
    -------
    Path
        The file written.
    """

    text = _csv_columns(frame, float_format)

    def fill(tmp: str) -> None:
        with open(tmp, "w", newline="") as handle:
            n = len(frame)
            if text is not None:  # the same bytes as to_csv, ~3 times faster
                handle.write(",".join(str(c) for c in frame.columns) + "\n")
                for k0 in range(0, n, CSV_BLOCK_ROWS):
                    rows = zip(*(col[k0 : k0 + CSV_BLOCK_ROWS] for col in text))
                    handle.write("".join([",".join(r) + "\n" for r in rows]))
                    if progress is not None:
                        progress(min(k0 + CSV_BLOCK_ROWS, n), n)
                return
            for k0 in range(0, max(n, 1), CSV_BLOCK_ROWS):
                frame.iloc[k0 : k0 + CSV_BLOCK_ROWS].to_csv(
                    handle,
                    index=False,
                    header=k0 == 0,
                    float_format=float_format,
                    lineterminator="\n",
                )
                if progress is not None:
                    progress(min(k0 + CSV_BLOCK_ROWS, n), n)

    return write_atomic(path, fill)


def write_text(text: str, path: str | os.PathLike) -> Path:
    r"""A text file (UTF-8, ``\n`` line ends), atomically.

    Parameters
    ----------
    text : str
        The content.
    path : str or path-like
        The file to write.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    TypeError
        If ``text`` is not a str.
    """
    if not isinstance(text, str):
        raise TypeError(f"text = {type(text).__name__}: expected a str")

    def fill(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8", newline="\n") as handle:
            handle.write(text)

    return write_atomic(path, fill)


def save_figure(fig: Figure, paths: Iterable[str | os.PathLike]) -> list[Path]:
    """Save one matplotlib Figure to every path (format from the suffix), each atomically.

    Metadata that changes between runs (creation date, software version) is left out, so
    reruns are byte-identical.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    paths : iterable of str or path-like
        Files to write, e.g. ``fig03.png`` and ``fig03.pdf``.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    OutputError
        For a path without a suffix (or one that cannot be written, :func:`write_atomic`).
    """
    out = []
    for path in paths:
        fmt = Path(path).suffix.lstrip(".").lower()
        if not fmt:
            raise OutputError(f"{path}: cannot write a figure: no suffix to give its format")
        metadata = {
            "pdf": {"CreationDate": None, "Creator": None, "Producer": None},
            "png": {"Software": None},
        }.get(fmt, {})
        # zlib level 1 for PNG: the same pixels, files ~10 % larger, the compression ~40 %
        # faster (at the default level 6 it was a tenth of a figure's drawing time)
        extra = {"pil_kwargs": {"compress_level": 1}} if fmt == "png" else {}
        png = _agg_png(fig) if fmt == "png" else None

        def fill(tmp: str, fmt=fmt, metadata=metadata, extra=extra, png=png) -> None:
            if png is not None:
                Path(tmp).write_bytes(png)
            else:
                fig.savefig(tmp, format=fmt, metadata=metadata, **extra)

        out.append(write_atomic(path, fill))
    return out


def _agg_png(fig: Figure) -> bytes | None:
    """The PNG of a figure on an Agg canvas, encoded here; None for another canvas.

    The pixels are those ``savefig(format="png")`` writes (the same save, to raw RGBA), but
    encoded in ~0.02 s instead of Pillow's ~0.05 s (Pillow filters every row with each of the
    five PNG filters to pick one; here every row has filter 2, "up", and zlib level 1): RGB
    when the image is opaque (always, for a figure with a face colour), else RGBA, the dpi in
    the pHYs chunk, no text chunks. Files ~10 % smaller than Pillow's at level 1.
    """
    import io as _io

    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not isinstance(fig.canvas, FigureCanvasAgg):
        return None
    buf = _io.BytesIO()
    fig.savefig(buf, format="rgba")
    renderer = getattr(fig.canvas, "renderer", None)  # the one the save drew with
    if renderer is None:
        return None
    w, h = int(renderer.width), int(renderer.height)
    raw = buf.getbuffer()
    if w < 1 or h < 1 or raw.nbytes != w * h * 4:
        return None
    rgba = np.frombuffer(raw, np.uint8).reshape(h, w * 4)
    channels = 3 if (rgba[:, 3::4] == 255).all() else 4
    up = np.empty_like(rgba)  # filter "up": each byte minus the byte above it (modulo 256)
    up[0] = rgba[0]
    np.subtract(rgba[1:], rgba[:-1], out=up[1:])
    rows = np.empty((h, 1 + w * channels), np.uint8)
    rows[:, 0] = 2  # the filter's number, first byte of each row
    rows[:, 1:].reshape(h, w, channels)[...] = up.reshape(h, w, 4)[..., :channels]
    return _png_file(w, h, channels, float(renderer.dpi), rows.tobytes())


def _png_file(w: int, h: int, channels: int, dpi: float, filtered: bytes) -> bytes:
    """A PNG file (8 bits per channel, RGB or RGBA) from its filtered rows, dpi in pHYs."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    per_metre = int(dpi / 0.0254 + 0.5)
    colour = {3: 2, 4: 6}[channels]  # PNG colour types: truecolour, truecolour with alpha
    return b"".join(
        (
            b"\x89PNG\r\n\x1a\n",
            chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour, 0, 0, 0)),
            chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)),
            chunk(b"IDAT", zlib.compress(filtered, 1)),
            chunk(b"IEND", b""),
        )
    )

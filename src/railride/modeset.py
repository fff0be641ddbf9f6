"""Tabulated car-body mode sets: finite-element or measured mode shapes at nodes.

A :class:`ModeSet` holds, per mode, its name, natural frequency (Hz), viscous damping ratio
and modal (generalised) mass, and its vertical displacement at a cloud of nodes in the car
body's frame (x from the rear end, y to the right, m; the frame of the points files). The
model's car body then moves as

    w(x, y) = zc - (x - Lc) thc + y phic + sum_k Phi_k(x, y) q_k

with the rigid-body motion from the vehicle file and the flexible modes from the set:
bending, torsion and local floor modes are all just modes. The beam shapes of Eqs. 2 and 5
become one way of making a set (:func:`sample_beam_modes`).

**Interpolation.** Shapes are needed at the secondary-spring seats and at every floor point,
which need not be nodes. They are interpolated linearly over the Delaunay triangulation of
the nodes (``scipy.spatial.Delaunay``): exact for any field linear in x and y, continuous,
and never overshooting the nodal values. The error at a point in a triangle whose smallest
enclosing circle has radius R is at most ``R^2 / 2 * M2``, where ``M2`` bounds the second
derivative of the shape in any direction over the triangle (Waldron, SIAM J. Numer. Anal. 35,
1998); for a rectangular grid of spacings ``hx, hy`` this is ``(hx^2 + hy^2) / 8 * M2``, and
``hx^2 / 8 * max|w_xx|`` on an edge along x. :meth:`ModeSet.cell_radius` gives R at a point.
A point outside the node cloud (the triangulation's convex hull) is refused, never
extrapolated.

**Rigid-body modes.** Free-free FE sets hold six rigid-body modes near 0 Hz; modes whose
|frequency| is below :data:`RIGID_BODY_HZ` are dropped on reading (:attr:`ModeSet.dropped`
lists them) because the vehicle file's mass and inertias already carry the rigid body.

**Mass normalisation.** A mode's generalised mass is ``m_k = int rho Phi_k^2 dV`` in the
shapes' units; mass-normalised shapes have ``m_k = 1``. The model's modal stiffness and
damping are ``m_k w_k^2`` and ``2 zeta_k w_k m_k``, so a shape scaled by s with its mass
scaled by s^2 gives the same physical model.

Readers (:func:`load_mode_set`): the tidy CSV layout (:func:`read_mode_csv`) and UFF
(universal file format) datasets 2411 or 15 (nodes) and 55 (normal modes), read with pyuff
(:func:`read_mode_uff`).
"""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from . import progress
from ._checks import ParameterError, check_path

if TYPE_CHECKING:
    from .parameters import Vehicle

__all__ = [
    "CSV_COLUMNS",
    "MAX_FILE_BYTES",
    "MAX_MODES",
    "RIGID_BODY_HZ",
    "ModeSet",
    "ModeTable",
    "is_mode_set_file",
    "load_mode_set",
    "read_mode_csv",
    "read_mode_uff",
    "sample_beam_modes",
    "write_mode_csv",
    "write_mode_uff",
]

#: Modes with |f| below this (Hz) are rigid-body modes of a free-free set and are dropped.
#: A car body's first flexible mode lies above 5 Hz; its suspension modes (about 1 Hz) are
#: not modes of the free body.
RIGID_BODY_HZ = 0.5

#: Flexible modes of a set at most: each is a DOF of the model, whose eigen-solve grows as
#: the cube of the DOFs (500 modes: about 1 s; ride comfort needs the modes below ~100 Hz).
MAX_MODES = 500

#: Size of a mode-set file at most, bytes, refused before reading by both readers. Within it
#: the memory estimate decides (:mod:`railride.budget`, 2 GB): the CSV reader holds
#: :data:`CSV_BYTES_PER_ROW` per row (text cells), so a CSV of more than about 3.3 million rows
#: (~200 MB) is refused with its estimate; a UFF file costs :data:`UFF_BYTES_PER_BYTE`.
MAX_FILE_BYTES = 256 * 2**20
#: Memory of the CSV reader per row, bytes (measured: 520 B per row of 59 bytes at 1 million
#: rows, 10 modes x 100,000 nodes; the estimate is 15 % above).
CSV_BYTES_PER_ROW = 600.0
#: Time of the CSV reader per row, s (measured 9.4 us per row on a loaded 2-core machine).
CSV_S_PER_ROW = 1e-5
#: Memory of the UFF reader (pyuff) per byte of file (measured 3.1 at 12.5 MB) and its time,
#: s per byte (measured 0.25 us).
UFF_BYTES_PER_BYTE = 4.0
UFF_S_PER_BYTE = 3e-7

#: Columns of the tidy CSV layout, one row per (mode, node).
CSV_COLUMNS = ("mode", "f_hz", "zeta", "modal_mass", "node", "x_m", "y_m", "w")

_NAME = re.compile(r"^[A-Za-z0-9_]+$")
_UFF_SUFFIXES = (".unv", ".uff")


@dataclass(frozen=True, eq=False)
class ModeSet:
    """Free-free car-body modes tabulated at nodes (checked on construction).

    Attributes
    ----------
    names : tuple of str
        Mode names (letters, digits, ``_``; unique); the model's DOFs are ``qm_<name>``.
    f_hz : ndarray (n_modes,)
        Natural frequencies of the free body, Hz (> 0).
    zeta : ndarray (n_modes,)
        Viscous damping ratios, dimensionless (0 <= zeta < 1).
    modal_mass : ndarray (n_modes,)
        Generalised masses in the shapes' units (kg for shapes in m per unit modal
        coordinate; 1 for mass-normalised shapes), > 0.
    node_ids : ndarray of int (n_nodes,)
        Node labels (integers, dimensionless), unique.
    node_xy_m : ndarray (n_nodes, 2)
        Node positions x (from the rear end), y (to the right), m; unique, spanning an area.
    shapes : ndarray (n_modes, n_nodes)
        Vertical displacement at each node per unit modal coordinate (m per unit, or
        m/sqrt(kg) for mass-normalised shapes); no mode all zero.
    source : str
        The file (or ``"<code>"``), named in every message.
    dropped : tuple of str
        Rigid-body modes dropped on reading (name and frequency).
    """

    names: tuple[str, ...]
    f_hz: np.ndarray
    zeta: np.ndarray
    modal_mass: np.ndarray
    node_ids: np.ndarray
    node_xy_m: np.ndarray
    shapes: np.ndarray
    source: str = "<code>"
    dropped: tuple[str, ...] = ()
    _tri: Any = field(default=None, repr=False)  # scipy.spatial.Delaunay (untyped)

    def __post_init__(self) -> None:
        src = self.source
        names = tuple(self.names)
        n = len(names)
        if n == 0:
            raise ParameterError(f"{src}: no flexible modes (after dropping rigid-body modes)")
        if n > MAX_MODES:
            raise ParameterError(
                f"{src}: {n} flexible modes: expected at most {MAX_MODES} (each is a DOF of the "
                f"model; its eigen-solve grows as the cube of the DOFs: ~{(n / MAX_MODES) ** 3:.0f} "
                "s or more); keep the modes below about 100 Hz, the ride band's top"
            )
        for name in names:
            if not isinstance(name, str) or not _NAME.match(name):
                raise ParameterError(
                    f"{src}: mode name {name!r}: expected letters, digits and '_' only"
                )
        dup = sorted({m for m in names if names.count(m) > 1})
        if dup:
            raise ParameterError(f"{src}: mode {dup[0]!r} appears more than once")
        arrays = {}
        for label in ("f_hz", "zeta", "modal_mass"):
            a = np.asarray(getattr(self, label), dtype=float).reshape(-1)
            if a.size != n:
                raise ParameterError(f"{src}: {label} has {a.size} values for {n} modes")
            arrays[label] = a
        ids = np.asarray(self.node_ids).reshape(-1)
        xy = np.asarray(self.node_xy_m, dtype=float)
        shapes = np.asarray(self.shapes, dtype=float)
        if xy.shape != (ids.size, 2) or shapes.shape != (n, ids.size):
            raise ParameterError(
                f"{src}: node_xy_m {xy.shape} and shapes {shapes.shape}: expected "
                f"({ids.size}, 2) and ({n}, {ids.size})"
            )
        for k, name in enumerate(names):
            what = f"{src}: mode {name!r}"
            f, z, m = (float(arrays[a][k]) for a in ("f_hz", "zeta", "modal_mass"))
            if not (math.isfinite(f) and f > 0):
                raise ParameterError(f"{what}: f_hz = {f!r}: expected a finite frequency > 0 Hz")
            if not (math.isfinite(z) and 0 <= z < 1):
                raise ParameterError(f"{what}: zeta = {z!r}: expected 0 <= zeta < 1")
            if not (math.isfinite(m) and m > 0):
                raise ParameterError(
                    f"{what}: modal mass = {m!r}: expected a finite mass > 0 "
                    "(1 for mass-normalised shapes)"
                )
            bad = np.flatnonzero(~np.isfinite(shapes[k]))
            if bad.size:
                raise ParameterError(
                    f"{what}, node {ids[bad[0]]}: displacement {shapes[k, bad[0]]!r}: "
                    "expected a finite number"
                )
            if not np.any(shapes[k] != 0):
                raise ParameterError(f"{what}: the shape is zero at every node")
        if not np.issubdtype(ids.dtype, np.integer):
            raise ParameterError(f"{src}: node ids must be integers")
        order = np.argsort(ids, kind="stable")
        same = np.flatnonzero(np.diff(ids[order]) == 0)
        if same.size:
            raise ParameterError(f"{src}: node {ids[order[same[0]]]} appears more than once")
        bad = np.flatnonzero(~np.all(np.isfinite(xy), axis=1))
        if bad.size:
            raise ParameterError(
                f"{src}: node {ids[bad[0]]}: position {tuple(xy[bad[0]])!r}: expected finite m"
            )
        keys = np.round(xy, 9)
        _, first, counts = np.unique(keys, axis=0, return_index=True, return_counts=True)
        if np.any(counts > 1):
            at = keys[first[np.argmax(counts > 1)]]
            both = ids[np.all(keys == at, axis=1)]
            raise ParameterError(
                f"{src}: nodes {both[0]} and {both[1]} share the position x = {at[0]:g}, "
                f"y = {at[1]:g} m: expected one node per floor position (export the floor "
                "nodes only, or average the nodes of one position)"
            )
        if ids.size < 3 or np.linalg.matrix_rank(xy[1:] - xy[0], tol=1e-9) < 2:
            raise ParameterError(
                f"{src}: the {ids.size} nodes span no area (all on one line): floor points and "
                "spring seats need a 2-D cloud; give the shapes on at least two lines in y"
            )
        for label, a in arrays.items():
            a.setflags(write=False)
            object.__setattr__(self, label, a)
        for label, a in (("node_ids", ids), ("node_xy_m", xy), ("shapes", shapes)):
            a = np.array(a)
            a.setflags(write=False)
            object.__setattr__(self, label, a)
        object.__setattr__(self, "names", names)
        from scipy.spatial import Delaunay

        object.__setattr__(self, "_tri", Delaunay(xy))

    @property
    def n_modes(self) -> int:
        """Number of flexible modes."""
        return len(self.names)

    @property
    def extent(self) -> str:
        """The node cloud's bounding box as text (for messages)."""
        lo, hi = self.node_xy_m.min(axis=0), self.node_xy_m.max(axis=0)
        return f"x {lo[0]:g} to {hi[0]:g} m, y {lo[1]:g} to {hi[1]:g} m"

    def _simplex(self, x_m: float, y_m: float, what: str) -> tuple[np.ndarray, np.ndarray]:
        p = np.array([float(x_m), float(y_m)])
        lo, hi = self.node_xy_m.min(axis=0), self.node_xy_m.max(axis=0)
        pad = 1e-9 * (1.0 + np.abs(lo) + np.abs(hi))
        tri = self._tri
        # outside the bounding box: outside the hull, without find_simplex's search over every
        # simplex (seconds for 10^5 nodes)
        outside = bool(np.any(p < lo - pad) or np.any(p > hi + pad))
        s = -1 if outside else int(tri.find_simplex(p, tol=1e-9))
        if s < 0:
            raise ParameterError(
                f"{what} (x = {p[0]:g}, y = {p[1]:g} m) lies outside the node cloud of "
                f"{self.source} ({self.extent}, its convex hull): mode shapes are interpolated, "
                "never extrapolated; give nodes around it"
            )
        t = tri.transform[s]
        b = t[:2] @ (p - t[2])
        return tri.simplices[s], np.append(b, 1.0 - b.sum())

    def shape_at(self, x_m: float, y_m: float, what: str = "point") -> np.ndarray:
        """Every mode's vertical displacement at (x, y), linearly interpolated.

        Parameters
        ----------
        x_m, y_m : float
            Position in the body frame, m.
        what : str
            What the point is, for the message (e.g. ``"floor point 'A'"``).

        Returns
        -------
        ndarray (n_modes,)
            The shapes' values at the point (their unit).

        Raises
        ------
        ParameterError
            For a point outside the node cloud (naming it, the file and the cloud's extent).
        """
        nodes, bary = self._simplex(x_m, y_m, what)
        return self.shapes[:, nodes] @ bary

    def roll_at(self, x_m: float, what: str = "cross-section") -> np.ndarray:
        """Every mode's roll (lateral slope) of the cross-section at x.

        The chord ``(w(x, d) - w(x, -d)) / (2 d)``, d half the node cloud's smaller lateral
        reach: exact for shapes linear in y (a rigid cross-section, as torsion), the mean
        slope between +-d otherwise.

        Parameters
        ----------
        x_m : float
            Position along the body, m.
        what : str
            What the section is, for the message.

        Returns
        -------
        ndarray (n_modes,)
            Roll per unit modal coordinate (rad for shapes in m).

        Raises
        ------
        ParameterError
            If the node cloud does not straddle y = 0, or x lies outside it.
        """
        lo, hi = self.node_xy_m[:, 1].min(), self.node_xy_m[:, 1].max()
        d = 0.5 * min(-lo, hi)
        if not d > 0:
            raise ParameterError(
                f"{what}: the node cloud of {self.source} ({self.extent}) does not straddle "
                "y = 0, so the roll of a cross-section is not defined"
            )
        up = self.shape_at(x_m, d, what)
        return (up - self.shape_at(x_m, -d, what)) / (2.0 * d)

    def cell_radius(self, x_m: float, y_m: float) -> float:
        """Radius R (m) of the smallest circle enclosing the triangle that holds (x, y).

        The linear interpolation error there is at most ``R^2 / 2`` times the largest second
        directional derivative of the shape over the triangle (the module's docstring).

        Parameters
        ----------
        x_m, y_m : float
            Position in the body frame, m (inside the node cloud).

        Returns
        -------
        float
            R, m.
        """
        nodes, _ = self._simplex(x_m, y_m, "point")
        a, b, c = self.node_xy_m[nodes]
        la, lb, lc = sorted(
            (
                float(np.linalg.norm(b - c)),
                float(np.linalg.norm(c - a)),
                float(np.linalg.norm(a - b)),
            )
        )
        if la**2 + lb**2 <= lc**2 * (1 + 1e-12):  # right or obtuse: the longest side's circle
            return 0.5 * lc
        u, v = b - a, c - a
        area = 0.5 * abs(u[0] * v[1] - u[1] * v[0])
        return la * lb * lc / (4.0 * area)  # acute: the circumcircle

    def scaled(self, factors: ArrayLike) -> ModeSet:
        """The same modes with shape k scaled by ``factors[k]`` and its mass by the square.

        Parameters
        ----------
        factors : array_like (n_modes,)
            Scale factors, dimensionless, nonzero.

        Returns
        -------
        ModeSet
            The physically identical set (e.g. mass-normalised: ``1 / sqrt(modal_mass)``).
        """
        s = np.asarray(factors, dtype=float).reshape(-1)
        return ModeSet(
            self.names,
            self.f_hz,
            self.zeta,
            self.modal_mass * s**2,
            self.node_ids,
            self.node_xy_m,
            self.shapes * s[:, None],
            self.source,
            self.dropped,
        )

    def message(self) -> str:
        """One line on the set (and the rigid-body modes dropped), for the CLI.

        Returns
        -------
        str
            The source, the number of modes and nodes and the rigid-body modes dropped.
        """
        text = f"{self.source}: {self.n_modes} flexible modes at {self.node_ids.size} nodes"
        if self.dropped:
            text += (
                f"; dropped {len(self.dropped)} rigid-body mode(s) below {RIGID_BODY_HZ:g} Hz "
                f"({', '.join(self.dropped)})"
            )
        return text


class ModeTable(NamedTuple):
    """A mode table as a file holds it, unchecked, rigid-body modes included; the writers
    take it or a ModeSet.

    Attributes
    ----------
    names : tuple of str
        Mode names.
    f_hz : ndarray (n_modes,)
        Natural frequencies, Hz (rigid-body modes near 0).
    zeta : ndarray (n_modes,)
        Viscous damping ratios, dimensionless.
    modal_mass : ndarray (n_modes,)
        Generalised masses, kg (1 for mass-normalised shapes).
    node_ids : ndarray (n_nodes,)
        Node labels (integers, dimensionless).
    node_xy_m : ndarray (n_nodes, 2)
        Node positions, m.
    shapes : ndarray (n_modes, n_nodes)
        Vertical displacement per unit modal coordinate, m (m/sqrt(kg) mass-normalised).
    """

    names: tuple
    f_hz: np.ndarray
    zeta: np.ndarray
    modal_mass: np.ndarray
    node_ids: np.ndarray
    node_xy_m: np.ndarray
    shapes: np.ndarray

    def to_mode_set(self, source: str = "<code>", rigid_hz: float = RIGID_BODY_HZ) -> ModeSet:
        """The checked :class:`ModeSet`, rigid-body modes (|f| < ``rigid_hz``, Hz) dropped.

        Parameters
        ----------
        source : str
            The set's name in messages.
        rigid_hz : float
            Rigid-body threshold, Hz.

        Returns
        -------
        ModeSet
        """
        return _from_table(source, list(self.names), *self[1:], rigid_hz)


def _split_rigid(names, f_hz, rigid_hz: float):
    f = np.asarray(f_hz, dtype=float)
    rigid = np.isfinite(f) & (np.abs(f) < rigid_hz)
    dropped = tuple(f"{n} ({v:.3g} Hz)" for n, v, r in zip(names, f, rigid) if r)
    return ~rigid, dropped


def _from_table(source, names, f, zeta, mass, ids, xy, shapes, rigid_hz) -> ModeSet:
    keep, dropped = _split_rigid(names, f, rigid_hz)
    k = np.flatnonzero(keep)
    return ModeSet(
        tuple(names[i] for i in k),
        np.asarray(f, dtype=float)[k],
        np.asarray(zeta, dtype=float)[k],
        np.asarray(mass, dtype=float)[k],
        np.asarray(ids),
        np.asarray(xy, dtype=float),
        np.asarray(shapes, dtype=float)[k],
        source,
        dropped,
    )


def _check_file_size(path: Path) -> int:
    """The file's size, bytes; above :data:`MAX_FILE_BYTES` refused before reading."""
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise ParameterError(
            f"{path}: {size:,} bytes: expected a mode set of at most {MAX_FILE_BYTES:,} bytes "
            f"({MAX_FILE_BYTES / 2**20:.0f} MiB; the readers hold the whole table in memory); "
            "export the floor nodes only and the modes below about 100 Hz"
        )
    return size


# ---------------------------------------------------------------------------- CSV
def read_mode_csv(path: str | Path, rigid_hz: float = RIGID_BODY_HZ) -> ModeSet:
    """Read the tidy CSV layout: one row per (mode, node), columns :data:`CSV_COLUMNS`.

    ``mode`` (name), ``f_hz`` (Hz), ``zeta`` (-), ``modal_mass`` (generalised mass in the
    shapes' units, or the word ``normalised`` for mass-normalised shapes, = 1), ``node``
    (integer label), ``x_m``, ``y_m`` (m, body frame), ``w`` (vertical displacement). A mode's
    ``f_hz``, ``zeta`` and ``modal_mass`` repeat on each of its rows, a node's ``x_m``, ``y_m``
    in each mode; every mode lists the same nodes.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    rigid_hz : float
        Modes below this |frequency| (Hz) are dropped as rigid-body modes.

    Returns
    -------
    ModeSet

    Raises
    ------
    ParameterError
        Naming the file, the row (line number), mode and node of the first problem.
    """
    import pandas as pd

    from . import budget, tablefile

    path = check_path("modes", path)
    if not path.is_file():
        raise ParameterError(f"{path}: file not found")
    _check_file_size(path)
    try:
        with tablefile.open_table(
            path,
            f"modes {str(path)!r}",
            CSV_BYTES_PER_ROW,
            CSV_S_PER_ROW,
            remedy="export the floor nodes only and the modes below about 100 Hz",
        ) as handle:
            t = pd.read_csv(handle, dtype=str, keep_default_na=False, skipinitialspace=True)
    except budget.ResourceError:
        raise
    except (ValueError, OSError, UnicodeDecodeError, pd.errors.EmptyDataError) as exc:
        raise ParameterError(f"{path}: not a readable CSV table ({exc})") from None
    t.columns = [str(c).strip() for c in t.columns]
    missing = [c for c in CSV_COLUMNS if c not in t.columns]
    if missing:
        raise ParameterError(
            f"{path}: missing column(s) {missing}; a mode-set CSV has columns {list(CSV_COLUMNS)}"
        )
    if t.empty:
        raise ParameterError(f"{path}: no rows")
    num = {}
    for col in ("f_hz", "zeta", "modal_mass", "node", "x_m", "y_m", "w"):
        text = t[col].str.strip()
        if col == "modal_mass":
            text = text.where(~text.str.lower().isin(("normalised", "normalized")), "1")
        values = pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = bad[0]
            raise ParameterError(
                f"{path}: row {i + 2} (mode {t['mode'].iloc[i]!r}, node {t['node'].iloc[i]!r}): "
                f"'{col}' = {t[col].iloc[i]!r}: expected a finite number"
            )
        num[col] = values
    node = num["node"]
    if np.any(node != np.round(node)):
        i = int(np.flatnonzero(node != np.round(node))[0])
        raise ParameterError(
            f"{path}: row {i + 2}: 'node' = {t['node'].iloc[i]!r}: expected an integer"
        )
    modes = list(dict.fromkeys(t["mode"].str.strip()))
    mode_col = t["mode"].str.strip().to_numpy()
    ref_nodes = None
    f: list[float] = []
    zeta: list[float] = []
    mass: list[float] = []
    shapes: list[np.ndarray] = []
    for name in modes:
        rows = np.flatnonzero(mode_col == name)
        for col, out in (("f_hz", f), ("zeta", zeta), ("modal_mass", mass)):
            vals = num[col][rows]
            if np.any(vals != vals[0]):
                i = rows[np.flatnonzero(vals != vals[0])[0]]
                raise ParameterError(
                    f"{path}: row {i + 2}, mode {name!r}: '{col}' = {t[col].iloc[i]!r} differs "
                    f"from the mode's first row ({vals[0]:g}): expected one value per mode"
                )
            out.append(vals[0])
        ids = node[rows].astype(np.int64)
        order = np.argsort(ids, kind="stable")
        dup = np.flatnonzero(np.diff(ids[order]) == 0)
        if dup.size:
            i = rows[order[dup[0] + 1]]
            raise ParameterError(
                f"{path}: row {i + 2}, mode {name!r}: node {ids[order[dup[0]]]} appears twice"
            )
        xy = np.column_stack([num["x_m"][rows], num["y_m"][rows]])[order]
        if ref_nodes is None:
            ref_nodes, ref_xy = ids[order], xy
        else:
            if not np.array_equal(ids[order], ref_nodes):
                extra = sorted(set(ids) ^ set(ref_nodes))
                raise ParameterError(
                    f"{path}: mode {name!r}, node {extra[0]}: expected the same nodes in every "
                    f"mode (mode {modes[0]!r} has {ref_nodes.size})"
                )
            off = np.flatnonzero(np.any(np.abs(xy - ref_xy) > 1e-9 * (1 + np.abs(ref_xy)), axis=1))
            if off.size:
                raise ParameterError(
                    f"{path}: mode {name!r}, node {ref_nodes[off[0]]}: position "
                    f"{tuple(xy[off[0]])} differs from mode {modes[0]!r}'s {tuple(ref_xy[off[0]])}"
                )
        shapes.append(num["w"][rows][order])
    return _from_table(
        str(path), modes, f, zeta, mass, ref_nodes, ref_xy, np.array(shapes), rigid_hz
    )


def write_mode_csv(modes: ModeSet, path: str | Path) -> None:
    """Write a mode set in the tidy CSV layout (atomically).

    Parameters
    ----------
    modes : ModeSet or ModeTable
        The set.
    path : str or Path
        The file.
    """
    import pandas as pd

    from .io import write_csv

    frames = [
        pd.DataFrame(
            {
                "mode": name,
                "f_hz": modes.f_hz[k],
                "zeta": modes.zeta[k],
                "modal_mass": modes.modal_mass[k],
                "node": modes.node_ids,
                "x_m": modes.node_xy_m[:, 0],
                "y_m": modes.node_xy_m[:, 1],
                "w": modes.shapes[k],
            }
        )
        for k, name in enumerate(modes.names)
    ]
    write_csv(pd.concat(frames, ignore_index=True), path, float_format="%.15g")


# ---------------------------------------------------------------------------- UFF
def read_mode_uff(path: str | Path, rigid_hz: float = RIGID_BODY_HZ) -> ModeSet:
    """Read nodes (UFF dataset 2411 or 15) and normal modes (dataset 55) with pyuff.

    Of dataset 55 the reader takes the mode number, frequency (Hz), modal mass and viscous
    damping ratio, and the z translation (vertical displacement) at each node; x, y of the
    nodes are the body frame's. Modes are named ``mode<n>``.

    Parameters
    ----------
    path : str or Path
        The ``.unv`` / ``.uff`` file.
    rigid_hz : float
        Modes below this |frequency| (Hz) are dropped as rigid-body modes.

    Returns
    -------
    ModeSet

    Raises
    ------
    ParameterError
        Naming the file, the mode and the node of the first problem (unreadable file, no
        nodes or modes, a dataset 55 that is not a real normal mode, a node without position).
    """
    from . import budget

    path = check_path("modes", path)
    if not path.is_file():
        raise ParameterError(f"{path}: file not found")
    size = _check_file_size(path)
    seconds = UFF_S_PER_BYTE * size
    budget.check(
        f"modes {str(path)!r}",
        UFF_BYTES_PER_BYTE * size,
        seconds,
        f"{budget.format_bytes(size)} of UFF",
        "export the floor nodes only and the modes below about 100 Hz",
    )
    if seconds > 2.0 and progress.enabled():
        print(
            f"modes {str(path)!r}: reading {budget.format_bytes(size)} of UFF (about "
            f"{budget.format_seconds(seconds)})",
            file=sys.stderr,
        )
    import pyuff

    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as exc:  # noqa: BLE001 (pyuff raises bare Exceptions for bad files)
        raise ParameterError(f"{path}: not a readable UFF file ({exc})") from None
    if isinstance(sets, dict):
        sets = [sets]
    pos: dict[int, tuple[float, float]] = {}
    for s in sets:
        if s.get("type") in (15, 2411):
            for n, x, y in zip(s["node_nums"], s["x"], s["y"]):
                pos[int(n)] = (float(x), float(y))
    modes = [s for s in sets if s.get("type") == 55]
    if not pos:
        raise ParameterError(f"{path}: no node positions (UFF dataset 2411 or 15)")
    if not modes:
        raise ParameterError(f"{path}: no mode shapes (UFF dataset 55)")
    names: list[str] = []
    f: list[float] = []
    zeta: list[float] = []
    mass: list[float] = []
    shapes: list[np.ndarray] = []
    ref: np.ndarray | None = None
    for s in modes:
        name = f"mode{s.get('mode_n', len(names) + 1)}"
        what = f"{path}: dataset 55 {name!r}"
        if s.get("analysis_type") != 2:
            raise ParameterError(
                f"{what}: analysis type {s.get('analysis_type')!r}: expected 2 (normal mode)"
            )
        if "r3" not in s or np.iscomplexobj(s["r3"]):
            raise ParameterError(f"{what}: expected real translations (data type 2)")
        ids = np.asarray(s["node_nums"]).astype(np.int64)
        missing = [int(n) for n in ids if int(n) not in pos]
        if missing:
            raise ParameterError(f"{what}, node {missing[0]}: no position in dataset 2411/15")
        order = np.argsort(ids, kind="stable")
        if ref is None:
            ref = ids[order]
        elif not np.array_equal(ids[order], ref):
            extra = sorted(set(ids.tolist()) ^ set(ref.tolist()))
            raise ParameterError(f"{what}, node {extra[0]}: expected the same nodes in every mode")
        names.append(name)
        f.append(float(s.get("freq", np.nan)))
        zeta.append(float(s.get("modal_damp_vis", np.nan)))
        mass.append(float(s.get("modal_m", np.nan)))
        shapes.append(np.asarray(s["r3"], dtype=float)[order])
    assert ref is not None  # modes is not empty
    xy = np.array([pos[int(n)] for n in ref])
    return _from_table(str(path), names, f, zeta, mass, ref, xy, np.array(shapes), rigid_hz)


def write_mode_uff(modes: ModeSet, path: str | Path, z_m: float = 0.0) -> None:
    """Write a mode set as UFF: dataset 2411 (nodes) and one dataset 55 per mode (pyuff).

    Parameters
    ----------
    modes : ModeSet or ModeTable
        The set; mode k is written as mode number k + 1.
    path : str or Path
        The ``.unv`` file (replaced).
    z_m : float
        Height given to every node, m (not read back).
    """
    import pyuff

    n = modes.node_ids.size
    uff = pyuff.UFF(str(path))
    nodes = pyuff.prepare_2411(
        node_nums=modes.node_ids.astype(int),
        def_cs=np.zeros(n, dtype=int),
        disp_cs=np.zeros(n, dtype=int),
        color=np.ones(n, dtype=int),
        x=modes.node_xy_m[:, 0],
        y=modes.node_xy_m[:, 1],
        z=np.full(n, float(z_m)),
        return_full_dict=True,
    )
    uff.write_sets(nodes, mode="overwrite")
    for k, name in enumerate(modes.names):
        ds = pyuff.prepare_55(
            id1=f"railride mode {name}",
            id2="normal mode",
            id3="vertical displacement",
            id4="NONE",
            id5="NONE",
            model_type=1,
            analysis_type=2,
            data_ch=2,
            spec_data_type=8,
            data_type=2,
            n_data_per_node=3,
            r1=np.zeros(n),
            r2=np.zeros(n),
            r3=modes.shapes[k],
            load_case=1,
            mode_n=k + 1,
            freq=float(modes.f_hz[k]),
            modal_m=float(modes.modal_mass[k]),
            modal_damp_vis=float(modes.zeta[k]),
            modal_damp_his=0.0,
            node_nums=modes.node_ids.astype(int),
        )
        uff.write_sets(ds, mode="add")


# ---------------------------------------------------------------------------- dispatch
def is_mode_set_file(path: str | Path) -> bool:
    """Whether ``path`` holds a tabulated mode set (UFF, or the tidy CSV) rather than the
    analytic modes table (``kind, order, f_hz, zeta``).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    bool
        True for ``.unv``/``.uff``, a file whose first non-blank line is ``-1`` (UFF), or a CSV
        whose header has the columns ``node`` and ``w``.
    """
    path = Path(path)
    if path.suffix.lower() in _UFF_SUFFIXES:
        return True
    if not path.is_file():
        return False
    try:
        with path.open(encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if line.strip():
                    head = line.strip()
                    break
            else:
                return False
    except OSError:
        return False
    if head == "-1":
        return True
    cols = {c.strip() for c in head.split(",")}
    return {"node", "w"} <= cols


def load_mode_set(path: str | Path, rigid_hz: float = RIGID_BODY_HZ) -> ModeSet:
    """Read a mode set from UFF or the tidy CSV, by extension or content.

    Parameters
    ----------
    path : str or Path
        ``.unv``/``.uff`` (or a file starting with the UFF delimiter ``-1``): :func:`read_mode_uff`;
        otherwise :func:`read_mode_csv`.
    rigid_hz : float
        Modes below this |frequency| (Hz) are dropped as rigid-body modes.

    Returns
    -------
    ModeSet

    Raises
    ------
    ParameterError
        A file above :data:`MAX_FILE_BYTES` (before reading it), or the reader's errors.
    """
    path = check_path("modes", path)
    if path.is_file():
        _check_file_size(path)
    uff = path.suffix.lower() in _UFF_SUFFIXES
    if not uff and path.is_file():
        with path.open(encoding="utf-8", errors="replace") as fh:
            uff = next((ln.strip() for ln in fh if ln.strip()), "") == "-1"
    return read_mode_uff(path, rigid_hz) if uff else read_mode_csv(path, rigid_hz)


# ---------------------------------------------------------------------------- beam shapes
def sample_beam_modes(vehicle: Vehicle, x_m: ArrayLike, y_m: ArrayLike) -> ModeSet:
    """The analytic modes of a vehicle (Eq. 2 bending, Eq. 5 torsion) sampled on a grid.

    Node (i, j) sits at ``(x_m[i], y_m[j])``; bending mode n has ``w = X_n(x)`` and modal mass
    ``bending_mass_ratio * mc``, torsion mode m has ``w = y cos(m pi x / L)`` and modal mass
    ``torsion_inertia_ratio * Jcx``: the model :func:`railride.model.build_model` makes of
    the analytic modes, up to the interpolation between the nodes.

    Parameters
    ----------
    vehicle : Vehicle
        With its analytic ``modes``.
    x_m, y_m : array_like
        Node positions along and across the body, m.

    Returns
    -------
    ModeSet
        Modes named ``b1, b2, ..., t1, ...``.
    """
    from .beam import bending_shape, torsion_shape

    x = np.asarray(x_m, dtype=float)
    y = np.asarray(y_m, dtype=float)
    xx, yy = (a.ravel() for a in np.meshgrid(x, y, indexing="ij"))
    names, f, zeta, mass, shapes = [], [], [], [], []
    for kind in ("bending", "torsion"):
        for m in vehicle.modes_of(kind):
            names.append(f"{kind[0]}{m.order}")
            f.append(m.f_hz)
            zeta.append(m.zeta)
            if kind == "bending":
                mass.append(vehicle.bending_mass_ratio * vehicle.mc)
                shapes.append(bending_shape(m.order, xx, vehicle.L))
            else:
                mass.append(vehicle.torsion_inertia_ratio * vehicle.Jcx)
                shapes.append(yy * torsion_shape(m.order, xx, vehicle.L))
    ids = np.arange(1, xx.size + 1)
    return ModeSet(
        tuple(names),
        np.array(f),
        np.array(zeta),
        np.array(mass),
        ids,
        np.column_stack([xx, yy]),
        np.array(shapes),
        f"{vehicle.source} sampled",
    )

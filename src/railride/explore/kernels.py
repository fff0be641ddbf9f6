"""Speed kernels shared between the explorer's grids: a new grid reuses the stored columns of
the nodes it has in common with the grids built before it.

A column of a speed kernel (:class:`railride.kernel.SpeedKernel`: one frequency node, every
speed) depends on the node's frequency, the speeds, the track spectrum and the wheelset
distances only; the grid's quadrature weights and the design are in the right-hand side
(:func:`railride.kernel.contraction_rhs`). The grids of neighbouring designs have ~78 % of
their nodes in common, bit for bit (the panels away from the poles that moved). A new grid's
kernel (:class:`GridKernel`) is therefore made of those columns of the stored kernels plus a
kernel of its new nodes only: ~16 ms instead of 50-120 ms for all 2,264 nodes and 341 speeds,
most of which was writing 106 MiB of fresh memory (benchmarks/README.md, explorer section).

A contraction (:func:`contract`) runs once over each stored kernel, with the right-hand sides
of every grid it serves scattered onto its nodes: the flexible body's new grid and the rigid
body's old one then cost one pass over the kernel they share, and one over the new columns.
The result equals the contraction of the grid's own kernel to round-off (the same products,
summed in another order).

Given an executor (``pool``), a new grid's own columns are computed in its worker thread while
the caller contracts the stored kernels (numpy's loops and BLAS release the GIL, the two use the
machine's two cores); :func:`contract` takes the stored kernels first and waits for the new
columns last. The arithmetic is the same as without a pool, bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import track as trk
from ..delays import DELAY_RTOL, check_delay_resolution, wheelset_distances
from ..grid import FrequencyGrid
from ..kernel import SpeedKernel
from ..response import mix_components

__all__ = ["MIN_DONOR_USE", "GridKernel", "MeanSquares", "contract", "done", "mean_squares"]

#: A stored kernel lends its columns to a new grid only if the grid uses at least this share
#: of them: each contraction passes over the whole kernel.
MIN_DONOR_USE = 0.5


@dataclass(frozen=True, eq=False)
class GridKernel:
    """A grid's speed kernel as columns of stored kernels.

    Attributes
    ----------
    f_hz : ndarray (Nf,)
        The grid's nodes, Hz.
    parts : tuple of (SpeedKernel or Future, ndarray, ndarray)
        ``(kernel, idx, pos)``: the grid's nodes ``pos`` are the kernel's nodes ``idx``; every
        node of the grid is in exactly one part. The new columns are a ``Future`` while a
        worker computes them (``build`` with a pool); :meth:`resolve` waits for them.
    spectrum : TrackSpectrum
        The track spectrum of every part (m^2/(cycle/m)).
    distances_m : ndarray (D,)
        The wheelset distances of every part, m.
    """

    f_hz: np.ndarray
    parts: tuple
    spectrum: trk.TrackSpectrum
    distances_m: np.ndarray

    @property
    def kernels(self) -> tuple:
        """The stored kernels this grid's columns come from (waits for pending columns)."""
        return tuple(p[0] for p in self.resolve().parts)

    def resolve(self) -> GridKernel:
        """Wait for the columns a worker is computing (:meth:`build` with a pool), if any.

        Returns
        -------
        GridKernel
            This kernel, every part a :class:`SpeedKernel`.

        Raises
        ------
        Exception
            What the worker raised (``ValueError`` for a spectrum that does not cover f/v).
        """
        if any(isinstance(p[0], Future) for p in self.parts):
            parts = tuple((_done(k), idx, pos) for k, idx, pos in self.parts)
            object.__setattr__(self, "parts", parts)
        return self

    @classmethod
    def build(
        cls,
        grid: FrequencyGrid,
        spectrum: trk.TrackSpectrum,
        speeds_m_s: ArrayLike,
        wheel_x_m: ArrayLike,
        donors: tuple = (),
        *,
        cache_mib: float = 0.0,
        pool: Executor | None = None,
    ) -> GridKernel:
        """The kernel of ``grid``, from the stored columns of ``donors`` where they have its
        nodes, and a new kernel of the other nodes.

        Parameters
        ----------
        grid : FrequencyGrid
            Frequencies and quadrature weights, Hz.
        spectrum : TrackSpectrum
            Vertical and cross-level irregularity PSDs, m^2/(cycle/m).
        speeds_m_s : array_like (Nv,)
            Speeds, m/s.
        wheel_x_m : array_like (Nw,)
            Wheelset positions, m.
        donors : tuple of SpeedKernel
            Kernels to take columns from, preferred in this order; used only when stored, of
            the same spectrum object, speeds and wheelset distances, and when the grid uses at
            least :data:`MIN_DONOR_USE` of their nodes.
        cache_mib : float
            As for :meth:`SpeedKernel.build` (MiB): a kernel that does not fit is not stored,
            and then lends no columns.
        pool : Executor, optional
            Computes the new nodes' columns (when donors lend some) while the caller goes on:
            the result's last part is then a ``Future`` until :meth:`resolve` or
            :func:`contract`.

        Returns
        -------
        GridKernel
        """
        x = np.asarray(wheel_x_m, dtype=float)
        speeds = np.asarray(speeds_m_s, dtype=float)
        f = np.asarray(grid.f_hz, dtype=float)
        dist = wheelset_distances(x)
        free = np.ones(f.size, dtype=bool)
        parts: list = []
        for k in dict.fromkeys(donors):
            if not _lends_to(k, spectrum, speeds, dist):
                continue
            j = np.minimum(np.searchsorted(k.f_hz, f), k.f_hz.size - 1)
            hit = free & (k.f_hz[j] == f)
            if np.count_nonzero(hit) < MIN_DONOR_USE * k.f_hz.size:
                continue
            parts.append((k, j[hit], np.flatnonzero(hit)))
            free &= ~hit
        if not parts:
            k = SpeedKernel.build(grid, spectrum, speeds, x, cache_mib=cache_mib)
            whole = np.arange(f.size)
            return cls(f, ((k, whole, whole),), spectrum, k.distances_m)
        check_delay_resolution(grid, float(x.max() - x.min()), float(speeds.min()), DELAY_RTOL)
        if np.any(free):
            # the spectrum's range, checked here (on_nodes checks it too): an error in the
            # worker would reach the caller only when it looks at the result
            spectrum.vertical(
                np.array([f[free].min() / speeds.max(), f[free].max() / speeds.min()])
            )
            args = (f[free], spectrum, speeds, x)
            new = (
                SpeedKernel.on_nodes(*args, cache_mib=cache_mib)
                if pool is None
                else pool.submit(SpeedKernel.on_nodes, *args, cache_mib=cache_mib)
            )
            parts.append((new, np.arange(np.count_nonzero(free)), np.flatnonzero(free)))
        return cls(f, tuple(parts), spectrum, parts[0][0].distances_m)


def _done(k):
    return k.result() if isinstance(k, Future) else k


def _lends_to(k: SpeedKernel, spectrum, speeds: np.ndarray, dist: np.ndarray) -> bool:
    return (
        all(b[2] is not None for b in k.blocks)
        and k.spectrum is spectrum
        and k.speeds_m_s.shape == speeds.shape
        and np.array_equal(k.speeds_m_s, speeds)
        and np.array_equal(k.distances_m, dist)
    )


def contract(jobs: list, pool: Executor | None = None, then: Callable | None = None) -> Any:
    """Contractions of several grids' right-hand sides, one pass over each stored kernel.

    Parameters
    ----------
    jobs : list of (GridKernel, ndarray)
        A grid's kernel and a right-hand side on its nodes, ``((1 + 2D) Nf, n_cols)``
        (:func:`railride.kernel.contraction_rhs`).
    pool : Executor, optional
        With columns still being computed by its worker (:meth:`GridKernel.build` with the
        pool), the stored kernels are contracted now and those columns in the worker, after
        it has computed them: the result is then a ``Future``.
    then : callable, optional
        Applied to the list before it is returned (in the worker, with a pool).

    Returns
    -------
    list of ndarray (Nv, 2, n_cols), or what ``then`` makes of it, or a Future of that
        Per job, as :meth:`SpeedKernel.contract` of the grid's own kernel (to round-off).
        Stored kernels are contracted first, columns still being computed by a worker last.
    """
    uses: dict = {}
    for n, (gk, _) in enumerate(jobs):
        for k, idx, pos in gk.parts:
            uses.setdefault(id(k), (k, []))[1].append((n, idx, pos))
    out: list = [None] * len(jobs)
    pending = [u for u in uses.values() if isinstance(u[0], Future)]
    for k, used in uses.values():
        if not isinstance(k, Future):
            _contract_into(out, jobs, k, used)

    def rest():
        for k, used in pending:
            _contract_into(out, jobs, _done(k), used)
        for gk, _ in jobs:
            gk.resolve()
        return out if then is None else then(out)

    return pool.submit(rest) if pool is not None and pending else rest()


def _contract_into(out: list, jobs: list, k: SpeedKernel, used: list) -> None:
    """Add the contraction of kernel ``k`` over the nodes its users ``used`` take from it."""
    m = 1 + 2 * k.distances_m.size
    widths = [jobs[n][1].shape[1] for n, _, _ in used]
    if len(used) == 1 and used[0][1].size == k.f_hz.size == jobs[used[0][0]][0].f_hz.size:
        n = used[0][0]
        t = k.contract(jobs[n][1])  # a grid of this kernel's own nodes
        out[n] = t if out[n] is None else out[n] + t
        return
    rhs = np.zeros((m, k.f_hz.size, sum(widths)))
    c0 = 0
    for (n, idx, pos), w in zip(used, widths):
        gk, r = jobs[n]
        rhs[:, idx, c0 : c0 + w] = r.reshape(m, gk.f_hz.size, w)[:, pos]
        c0 += w
    t = k.contract(rhs.reshape(m * k.f_hz.size, -1))
    c0 = 0
    for (n, _, _), w in zip(used, widths):
        part = t[:, :, c0 : c0 + w]
        out[n] = part if out[n] is None else out[n] + part
        c0 += w


def mean_squares(jobs: list, names: list, pool: Executor | None = None) -> dict | Future:
    """Mean squares per body and coherence model from the contractions of ``jobs``.

    Parameters
    ----------
    jobs : list of (GridKernel, ndarray)
        As for :func:`contract`: per job the right-hand side of its bodies' outputs
        (:func:`railride.kernel.contraction_rhs` of one weighting, both parts, one output per
        body).
    names : list of list of str
        The bodies of each job, in the order of their outputs.
    pool : Executor, optional
        As for :func:`contract`: the columns a worker still computes are contracted there.

    Returns
    -------
    dict, or Future of it
        ``body -> coherence model -> (Nv,)`` mean squares, in the weighting's unit squared.
    """

    def mix(parts: list) -> dict:
        out = {}
        for t, bodies in zip(parts, names):
            comp = t.reshape(t.shape[0], 2, 2, len(bodies))  # (speed, spectrum, part, output)
            for j, body in enumerate(bodies):
                out[body] = {c: mix_components(comp, c)[:, j] for c in trk.COHERENCE_MODELS}
        return out

    return contract(jobs, pool, mix)


class MeanSquares(Mapping):
    """A body's mean squares per coherence model, (Nv,) each, from a :func:`mean_squares`
    that may still run in a worker thread: the first look waits for it (and raises what it
    raised).

    Parameters
    ----------
    mix : Future
        Of :func:`mean_squares`.
    body : str
        The body's name.
    """

    def __init__(self, mix: Future, body: str) -> None:
        self._mix, self._body = mix, body

    def __getitem__(self, coherence: str) -> np.ndarray:
        return self._mix.result()[self._body][coherence]

    def __iter__(self):
        return iter(trk.COHERENCE_MODELS)

    def __len__(self) -> int:
        return len(trk.COHERENCE_MODELS)


def done(fn: Callable, *args: Any) -> Future:
    """``fn(*args)`` run now, as a finished ``Future``.

    Parameters
    ----------
    fn : callable
        What to run.
    *args : object
        Its arguments.

    Returns
    -------
    Future
        Done: its result, or the error ``fn`` raised (raised again by ``result()``, as a
        worker's is).
    """
    out: Future = Future()
    try:
        out.set_result(fn(*args))
    except Exception as exc:  # noqa: BLE001 (raised by result(), as a worker's is)
        out.set_exception(exc)
    return out

"""Claims evaluated for many readings at once: the lanes of the readings scan.

The measures of :data:`railride.replication.measures.LANES` read only the ride-index sweeps
and the speeds; a :class:`LaneContext` serves them the sweeps of several readings (or of one
reading at several side-wall y) as arrays (lane, speed), so that :func:`evaluate_lanes`
evaluates such a claim for all of them in one pass. A lane's value is the one reading's to the
bit (the same operations per element, in the same order; ``tests/replication/test_lanes.py``).
:mod:`railride.replication.scan` and :mod:`railride.replication.regions` use it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .. import track as trk
from ..parameters import FloorPoint
from .claims import judge_lanes
from .measures import LANES

if TYPE_CHECKING:
    from .scan import ReadingContext

__all__ = ["LaneContext", "evaluate_lanes", "lane_claims"]


def _fmt(value) -> str:
    if isinstance(value, (list, tuple, np.ndarray)):
        return ";".join(f"{x:.6g}" for x in value)
    return f"{float(value):.6g}"


class LaneContext:
    """Several readings' claims contexts at once, for the measures of :data:`LANES`.

    The lanes are :class:`ReadingContext` objects on the same speeds (readings, or one reading
    at several side-wall y). :meth:`sweep` gives each point's ride index as an array (lane,
    speed): row k is lane k's own :meth:`ReadingContext.sweep`, to the bit. Only what those
    measures read is served (``sweep``, ``speeds_m_s``, ``points``); anything else raises.

    Parameters
    ----------
    lanes : sequence of ReadingContext
        The readings' contexts, all on the same speeds.

    Raises
    ------
    ValueError
        If ``lanes`` is empty or the lanes' speeds differ.
    """

    def __init__(self, lanes: Sequence[ReadingContext]):
        self.lanes = list(lanes)
        if not self.lanes:
            raise ValueError("lanes: at least one context is needed")
        v = self.lanes[0]._speeds
        if any(c._speeds.shape != v.shape or np.any(c._speeds != v) for c in self.lanes):
            raise ValueError("lanes: every context needs the same speeds")
        self._speeds = v
        self._cache: dict = {}
        self.touched: set[str] = set()

    @property
    def speeds_m_s(self) -> np.ndarray:
        """The lanes' speeds, m/s."""
        self.touched.add("speeds")
        return self._speeds

    @property
    def points(self) -> dict[str, tuple[FloorPoint, ...]]:
        """Point name -> that point in each lane (the names are every lane's)."""
        self.touched.add("points")
        return {n: tuple(c._points[n] for c in self.lanes) for n in self.lanes[0]._points}

    def sweep(self, body: str, coherence: str = "partial") -> dict[str, np.ndarray]:
        """Ride index at every point, (lane, speed), for one body and coherence model.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES`.
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.

        Returns
        -------
        dict of str to ndarray (lane, speed)
            Point name -> ride index (the definition's unit).

        Raises
        ------
        ValueError
            If the lanes' contexts do not all name the same floor points.
        """
        self.touched.add("sweep")
        key = ("sweep", body)
        if key not in self._cache:
            # lanes that share the coefficients (they differ in y only): one broadcast each,
            # the same operations per element as ReadingContext.sweep_array
            groups: dict[tuple, list[int]] = {}
            parts = [c.sweep_parts(body) for c in self.lanes]
            names = parts[0][0]
            for k, (nm, q, _, sqrt) in enumerate(parts):
                if nm != names:
                    raise ValueError("lanes: every context needs the same point names")
                groups.setdefault((id(q), sqrt), []).append(k)
            q0 = parts[0][1]
            stack = np.empty((len(parts), q0.shape[0], q0.shape[1], q0.shape[3]))
            for (_, sqrt), ks in groups.items():
                q = parts[ks[0]][1]
                y = np.stack([parts[k][2] for k in ks])[:, None, :, None]  # (lane, 1, point, 1)
                ms = q[None, :, :, 0] + 2.0 * y * q[None, :, :, 1] + (y * y) * q[None, :, :, 2]
                stack[ks] = np.sqrt(ms) if sqrt else ms
            self._cache[key] = {
                m: {n: np.ascontiguousarray(stack[:, :, j, i]) for j, n in enumerate(names)}
                for i, m in enumerate(trk.COHERENCE_MODELS)
            }
        return self._cache[key][coherence]

    def __getattr__(self, name: str):
        raise AttributeError(
            f"LaneContext has no {name!r}: only the measures of LANES (sweeps and speeds) "
            "take several readings at once"
        )


def lane_claims(items: Sequence[tuple]) -> list[tuple]:
    """The parsed claims (:func:`_claim_list`) whose measure takes lanes (:data:`LANES`).

    Parameters
    ----------
    items : sequence of tuple
        Parsed claims ``(id, measure, paper values, op, tolerance)``.

    Returns
    -------
    list of tuple
    """
    return [it for it in items if it[1].__name__[2:] in LANES]


def evaluate_lanes(
    lanes: Sequence[ReadingContext], items: Sequence[tuple], block: int = 512
) -> dict[str, tuple[list[str], np.ndarray, np.ndarray, tuple[str, ...]]]:
    """Claims of :data:`LANES` in many contexts at once (:class:`LaneContext`).

    Parameters
    ----------
    lanes : sequence of ReadingContext
        The contexts (each on the same speeds as the others of its block).
    items : sequence of tuple
        Parsed claims (:func:`lane_claims`).
    block : int
        Lanes per :class:`LaneContext` (memory ~ block x speeds x 6 points x 12 x 8 bytes).

    Returns
    -------
    dict
        Claim id -> (formatted value per lane, pass per lane (bool array), error per lane
        (float array), the touched parts of the context).
    """
    out: dict[str, tuple[list[str], list, list, set]] = {
        cid: ([], [], [], set()) for cid, *_ in items
    }
    for start in range(0, len(lanes), block):
        ctx = LaneContext(lanes[start : start + block])
        for cid, fn, ref, op, tol in items:
            ctx.touched = set()
            values = np.asarray(fn(ctx))
            ok, err = judge_lanes(values, ref, op, tol)
            fmt, oks, errs, touched = out[cid]
            fmt.extend(_fmt(v) for v in (values.tolist() if values.ndim == 2 else values))
            oks.append(ok)
            errs.append(err)
            touched |= ctx.touched
    return {
        cid: (fmt, np.concatenate(oks), np.concatenate(errs), tuple(sorted(t)))
        for cid, (fmt, oks, errs, t) in out.items()
    }

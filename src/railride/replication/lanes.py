"""Claims evaluated for many readings at once: the lanes of the readings scan.

The measures of :data:`railride.replication.measures.LANES` read only the ride-index sweeps
and the speeds; a :class:`LaneContext` serves them the sweeps of several readings (or of one
reading at several side-wall y) as arrays (lane, speed), so that :func:`evaluate_lanes`
evaluates such a claim for all of them in one pass. The measures of
:data:`railride.replication.measures.PSD_LANES` read only PSDs and the vehicle; a
:class:`PsdLanes` serves them the PSDs of several readings of one vehicle variant as arrays
(lane, frequency) (:func:`evaluate_psd_lanes`). A lane's value is the one reading's to the
bit (the same operations per element, in the same order; ``tests/replication/test_lanes.py``).
:mod:`railride.replication.scan` and :mod:`railride.replication.regions` use it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .. import track as trk
from ..parameters import FloorPoint
from .claims import judge_lanes
from .context import V_PSD
from .measures import LANES, PSD_LANES
from .readings import FACTORS

if TYPE_CHECKING:
    from .readings import Reading
    from .scan import ReadingContext, _Memo

__all__ = [
    "LaneContext",
    "PsdLanes",
    "evaluate_lanes",
    "evaluate_psd_lanes",
    "lane_claims",
    "prefetch_sweep_parts",
    "psd_lane_claims",
    "psd_lanes_at_levels",
]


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
            prefetch_sweep_parts(self.lanes, body)
            parts = [c.sweep_parts(body) for c in self.lanes]
            names = parts[0][0]
            for k, (nm, q, _, sqrt) in enumerate(parts):
                if nm != names:
                    raise ValueError("lanes: every context needs the same point names")
                groups.setdefault((id(q), sqrt), []).append(k)
            q0 = parts[0][1]
            # (point, coherence model, lane, speed): each (point, model) a C-ordered block
            stack = np.empty((q0.shape[1], q0.shape[3], len(parts), q0.shape[0]))
            for (_, sqrt), ks in groups.items():
                q = parts[ks[0]][1]
                y = np.stack([parts[k][2] for k in ks])[:, None, :, None]  # (lane, 1, point, 1)
                # (q0 + 2y q1) + y^2 q2, in ReadingContext.sweep_array's order, in place
                ms = np.multiply(2.0 * y, q[None, :, :, 1])
                ms += q[None, :, :, 0]
                ms += np.multiply(y * y, q[None, :, :, 2])
                if sqrt:
                    np.sqrt(ms, out=ms)
                stack[:, :, ks] = ms.transpose(2, 3, 0, 1)
            self._cache[key] = {
                m: {n: stack[j, i] for j, n in enumerate(names)}
                for i, m in enumerate(trk.COHERENCE_MODELS)
            }
        return self._cache[key][coherence]

    def __getattr__(self, name: str):
        raise AttributeError(
            f"LaneContext has no {name!r}: only the measures of LANES (sweeps and speeds) "
            "take several readings at once"
        )


class PsdLanes:
    """Several readings' claims contexts of one vehicle variant at once, for :data:`PSD_LANES`.

    The lanes are :class:`ReadingContext` objects with the same vehicle variant (one object of
    the bank's): readings that differ in the points (direction of the points' mirror, side-wall
    y), the spectrum's amplitude and cross-level, or one reading at several side-wall y.
    :meth:`psd` gives each PSD as an array (lane, frequency): row k is lane k's own
    :meth:`ReadingContext.psd`, to the bit. Only what those measures read is served
    (``psd``, ``psd_at``, ``psd_weights``, ``mode_hz``, ``vehicle``); anything else raises.

    Parameters
    ----------
    lanes : sequence of ReadingContext
        The readings' contexts, all of one vehicle variant.

    Raises
    ------
    ValueError
        If ``lanes`` is empty or the lanes' vehicle variants differ.
    """

    def __init__(self, lanes: Sequence[ReadingContext]):
        self.lanes = list(lanes)
        if not self.lanes:
            raise ValueError("lanes: at least one context is needed")
        self._vehicle = self.lanes[0]._vehicle
        if any(c._vehicle is not self._vehicle for c in self.lanes):
            raise ValueError("lanes: every context needs the same vehicle variant")
        if any(c.bank is not self.lanes[0].bank for c in self.lanes):
            raise ValueError("lanes: every context needs the same bank")
        self.bank = self.lanes[0].bank
        self._cache: dict = {}
        self.touched: set[str] = set()

    @property
    def vehicle(self):
        """The lanes' vehicle variant."""
        self.touched.add("vehicle")
        return self._vehicle

    def mode_hz(self, name: str) -> float:
        """:meth:`ReadingContext.mode_hz` (the same for every lane).

        Parameters
        ----------
        name : str
            The mode's name without ``"car-body "`` (e.g. ``"1st bending"``).

        Returns
        -------
        float
            Damped frequency of the mode in the lanes' flexible body, Hz.
        """
        self.touched.add("psd")
        return self.bank.mode_hz(self._vehicle, name)

    def psd_weights(self) -> np.ndarray:
        """:meth:`ReadingContext.psd_weights` (the same for every lane).

        Returns
        -------
        ndarray
            Quadrature weights of the PSD frequencies, Hz.
        """
        self.touched.add("psd")
        return self.bank.psd_grid(self._vehicle).weights

    def psd(
        self,
        body: str,
        coherence: str = "partial",
        v_m_s: float = V_PSD,
        quantity: str = "vertical",
    ) -> tuple[np.ndarray, Mapping[str, np.ndarray]]:
        """:meth:`ReadingContext.psd` of every lane.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES`.
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.
        v_m_s : float
            Speed, m/s.
        quantity : {"vertical", "roll", "modal"}
            As :meth:`ReadingContext.psd`.

        Returns
        -------
        (ndarray, mapping of str to ndarray (lane, frequency))
            The frequencies (Hz) and, by name, each lane's PSD ((m/s^2)^2/Hz, (rad/s^2)^2/Hz
            or the modal coordinate's unit squared per Hz).
        """
        self.touched.add("psd")
        key = ("psd", body, coherence, float(v_m_s), quantity)
        if key not in self._cache:
            f = self.bank.psd_grid(self._vehicle).f_hz
            self._cache[key] = (f, self._spectra(body, coherence, v_m_s, quantity, None))
        return self._cache[key]

    def psd_at(
        self, body: str, coherence: str, v_m_s: float, f_hz: ArrayLike, point: str
    ) -> np.ndarray:
        """:meth:`ReadingContext.psd_at` of every lane.

        Parameters
        ----------
        body : str
            Car-body variant, a key of :data:`railride.replication.context.BODIES`.
        coherence : {"correlated", "uncorrelated", "partial"}
            Rail coherence model.
        v_m_s : float
            Speed, m/s.
        f_hz : array_like
            Frequencies, Hz.
        point : str
            Floor point name.

        Returns
        -------
        ndarray (lane, frequency)
            Vertical acceleration PSD, (m/s^2)^2/Hz.
        """
        self.touched.add("psd")
        return self._spectra(body, coherence, v_m_s, "vertical", f_hz)[point]

    def _spectra(self, body, coherence, v_m_s, quantity, f_hz):
        # ReadingContext._spectra per element: the same products and sums, on arrays
        # (lane, frequency); lanes at the same x share the response's slice
        from .scan import _Lazy

        bank = self.bank
        ch = bank.channels(self._vehicle, body, v_m_s, f_hz)
        f = bank.psd_grid(self._vehicle).f_hz if f_hz is None else np.asarray(f_hz, float)
        unit = bank.unit_psds(f, v_m_s)
        mixes: dict[bytes, np.ndarray] = {}
        s0 = np.empty((len(self.lanes), f.size))
        s1 = np.empty_like(s0)
        for k, c in enumerate(self.lanes):
            mix = c._mix(coherence)
            mk = mix.tobytes()
            if mk not in mixes:
                mixes[mk] = unit @ mix.T  # (Nf, channel), as each lane computes it
            s0[k], s1[k] = mixes[mk][:, 0], mixes[mk][:, 1]

        def mixed(quad):  # quad (channel, lane, Nf) or (channel, 1, Nf)
            out = quad[0] * s0
            out += quad[1] * s1  # a + b, as the one reading's sum
            return out

        if quantity in ("vertical", "roll"):
            arrays = [c._point_arrays(body) for c in self.lanes]
            names = arrays[0][0]
            if any(a[0] != names for a in arrays):
                raise ValueError("lanes: every context needs the same point names")
            xi = np.array([a[1] for a in arrays], dtype=int)  # (lane, point)
            y = np.array([a[2] for a in arrays])  # (lane, point)
            p = ch[quantity]  # (ch, Nf, x, 3) or (ch, Nf, x)

            def quadratic(u, yu):
                # (p0 + 2y p1) + y^2 p2 in the one reading's order, with fewer temporaries
                pu = p[:, None, :, u]  # (ch, 1, Nf, 3); yu (1, lane, 1)
                q = np.multiply(2.0 * yu, pu[..., 1])
                q += pu[..., 0]
                q += np.multiply(yu * yu, pu[..., 2])
                return q

            def one(j):
                xs = np.unique(xi[:, j])
                if xs.size == 1:  # every lane at one x (the y scans, one vehicle's readings)
                    u = xs[0]
                    if quantity == "roll":
                        return mixed(p[:, None, :, u])
                    # lanes at the same y (to the bit) share the quadratic; only the mix differs
                    bits, first, inv = np.unique(
                        y[:, j].view(np.int64), return_index=True, return_inverse=True
                    )
                    if bits.size == len(self.lanes):
                        return mixed(quadratic(u, y[None, :, j, None]))
                    return mixed(quadratic(u, y[first, j][None, :, None])[:, inv.ravel()])
                quad = np.empty((2, len(self.lanes), f.size))
                for u in xs:
                    ks = np.flatnonzero(xi[:, j] == u)
                    if quantity == "roll":
                        quad[:, ks] = p[:, None, :, u]
                    else:
                        quad[:, ks] = quadratic(u, y[ks, j][None, :, None])
                return mixed(quad)

        elif quantity == "modal":
            names = ch["modal_names"]

            def one(j):
                return mixed(ch["modal"][:, None, :, j])

        else:
            raise ValueError(f"quantity = {quantity!r}: expected 'vertical', 'roll' or 'modal'")
        return _Lazy(names, one)

    def __getattr__(self, name: str):
        raise AttributeError(
            f"PsdLanes has no {name!r}: only the measures of PSD_LANES (PSDs, the vehicle and "
            "its modes) take several readings at once"
        )


def psd_lane_claims(items: Sequence[tuple]) -> list[tuple]:
    """The parsed claims (:func:`_claim_list`) whose measure takes PSD lanes (:data:`PSD_LANES`).

    Parameters
    ----------
    items : sequence of tuple
        Parsed claims ``(id, measure, paper values, op, tolerance)``.

    Returns
    -------
    list of tuple
    """
    return [it for it in items if it[1].__name__[2:] in PSD_LANES]


def evaluate_psd_lanes(
    lanes: Sequence[ReadingContext], items: Sequence[tuple], block: int = 256
) -> dict[str, tuple[list[str], np.ndarray, np.ndarray, tuple[str, ...]]]:
    """Claims of :data:`PSD_LANES` in many contexts at once (:class:`PsdLanes`).

    The contexts are grouped by vehicle variant (one :class:`PsdLanes` per group and block);
    the results are in the order of ``lanes``.

    Parameters
    ----------
    lanes : sequence of ReadingContext
        The contexts.
    items : sequence of tuple
        Parsed claims (:func:`psd_lane_claims`).
    block : int
        Lanes per :class:`PsdLanes` (memory ~ block x PSD frequencies x 8 bytes per PSD read).

    Returns
    -------
    dict
        As :func:`evaluate_lanes`: claim id -> (formatted value per lane, pass per lane,
        error per lane, the touched parts of the context).
    """
    groups: dict[int, list[int]] = {}
    for k, c in enumerate(lanes):
        groups.setdefault(id(c._vehicle), []).append(k)
    blocks = [ks[i : i + block] for ks in groups.values() for i in range(0, len(ks), block)]
    return _evaluate_blocks(lanes, items, blocks, PsdLanes)


def _evaluate_blocks(
    lanes: Sequence[ReadingContext],
    items: Sequence[tuple],
    blocks: Sequence[Sequence[int]],
    make: Callable[[list[ReadingContext]], Any],
) -> dict[str, tuple[list[str], np.ndarray, np.ndarray, tuple[str, ...]]]:
    """Each claim's measure on one lane context per block of ``lanes`` (``make``, e.g.
    :class:`LaneContext`), judged lane by lane; the results in the order of ``lanes``.

    Parameters
    ----------
    lanes : sequence of ReadingContext
        The contexts.
    items : sequence of tuple
        Parsed claims ``(id, measure, paper values, op, tolerance)``.
    blocks : sequence of sequence of int
        Indices into ``lanes``, each lane in one block.
    make : callable
        A lane context from the block's contexts.

    Returns
    -------
    dict
        As :func:`evaluate_lanes`.
    """
    n = len(lanes)
    fmt: dict[str, list] = {cid: [None] * n for cid, *_ in items}
    oks = {cid: np.zeros(n, bool) for cid, *_ in items}
    errs = {cid: np.zeros(n) for cid, *_ in items}
    touched: dict[str, set] = {cid: set() for cid, *_ in items}
    for block in blocks:
        ks = list(block)
        ctx = make([lanes[k] for k in ks])
        for cid, fn, ref, op, tol in items:
            ctx.touched = set()
            values = np.asarray(fn(ctx))
            ok, err = judge_lanes(values, ref, op, tol)
            rows = values.tolist() if values.ndim == 2 else values
            for j, k in enumerate(ks):
                fmt[cid][k] = _fmt(rows[j])
            oks[cid][ks] = ok
            errs[cid][ks] = err
            touched[cid] |= ctx.touched
    return {cid: (fmt[cid], oks[cid], errs[cid], tuple(sorted(touched[cid]))) for cid in fmt}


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
    blocks = [range(i, min(i + block, len(lanes))) for i in range(0, len(lanes), block)]
    return _evaluate_blocks(lanes, items, blocks, LaneContext)


def prefetch_sweep_parts(contexts: Sequence[ReadingContext], body: str) -> None:
    """Put :meth:`ReadingContext.sweep_parts`'s y-free coefficients of many contexts into their bank,
    one product per model, speeds and points' x for all their weightings and spectrum
    scalings (instead of one per context); each the same numbers as the context's own.

    Parameters
    ----------
    contexts : sequence of ReadingContext
        Contexts of one bank.
    body : str
        Car-body variant, a key of :data:`railride.replication.context.BODIES`.
    """
    src = "rigid" if body == "rigid_no_roll" else body
    groups: dict[tuple, dict[tuple, ReadingContext]] = {}
    for c in contexts:
        xi = c._point_arrays(body)[1]
        qkey = c._qkey(src, xi)
        if qkey not in c.bank._cache:
            gkey = (id(c.bank), id(c._vehicle), qkey[4], qkey[5])
            groups.setdefault(gkey, {}).setdefault(qkey, c)
    for members in groups.values():
        first = next(iter(members.values()))
        bank, xi = first.bank, list(next(iter(members))[5])
        weights = list(dict.fromkeys(c._weight for c in members.values()))
        spectra = list(dict.fromkeys(c._spectrum_key for c in members.values()))
        mixes: dict[tuple, ReadingContext] = {}
        for c in members.values():
            mixes.setdefault(c._spectrum_key, c)
        comps = bank.sweeps(first._vehicle, src)
        c_all = comps[..., weights][first._iv][:, :, xi]  # (nv, ch, point, 3, sc, weight)
        mix = np.stack(
            [np.stack([mixes[sk]._mix(m) for m in trk.COHERENCE_MODELS]) for sk in spectra]
        )  # (spectrum scaling, m, ch, sc)
        q_all = np.tensordot(c_all, mix, axes=([1, 4], [2, 3]))  # (nv, point, 3, w, s, m)
        for qkey, c in members.items():
            w, sk = weights.index(c._weight), spectra.index(c._spectrum_key)
            bank._cache[qkey] = np.ascontiguousarray(q_all[:, :, :, w, sk])


def psd_lanes_at_levels(
    readings: Sequence[Reading],
    contexts: Sequence[ReadingContext],
    items: Sequence[tuple],
    memo: _Memo,
    lanes: dict[str, dict[int, tuple[str, bool, float]]],
    depends: Mapping[str, tuple[str, ...]],
) -> None:
    """The claims of PSD_LANES in every reading of the level scan.

    Once per combination of the levels of the factors a PSD, the vehicle or the points depend
    on, in lanes (:func:`evaluate_psd_lanes`).

    Parameters
    ----------
    readings : sequence of Reading
        The scan's readings.
    contexts : sequence of ReadingContext
        Their contexts, in the same order.
    items : sequence of tuple
        Parsed claims (the PSD-lane ones are taken).
    memo : railride.replication.scan._Memo
        Gets each claim's factors (``deps``) and the counts of evaluations and reuses.
    lanes : dict
        Gets claim id -> reading position -> (value, pass, error).
    depends : mapping of str to tuple of str
        Part of a context -> the factors it depends on (the scan's ``_DEPENDS``).

    Raises
    ------
    RuntimeError
        If a claim reads more than those parts, or other factors than before (the memo that
        shares its value between readings would then be wrong: an internal check).
    """
    psd_items = psd_lane_claims(items)
    if not psd_items:
        return
    psd_factors = tuple(
        f for f in FACTORS if any(f in depends[t] for t in ("psd", "vehicle", "points"))
    )
    pos = [list(FACTORS).index(f) for f in psd_factors]
    first: dict[tuple, int] = {}
    rep = []  # per reading: its representative's position among the evaluated contexts
    for r in readings:
        rep.append(first.setdefault(tuple(r[i] for i in pos), len(first)))
    reps = [contexts[k] for k in _firsts(rep)]  # the j-th is the first reading of key j
    res = evaluate_psd_lanes(reps, psd_items)
    for cid, (fmt, ok, err, touched) in res.items():
        deps = tuple(f for f in FACTORS if any(f in depends[t] for t in touched))
        if not set(deps) <= set(psd_factors):
            raise RuntimeError(f"claim {cid}: depends on {deps}, more than {psd_factors}")
        if memo.deps.setdefault(cid, deps) != deps:
            raise RuntimeError(f"claim {cid}: depends on {deps}, before on {memo.deps[cid]}")
        lanes[cid] = {k: (fmt[j], bool(ok[j]), float(err[j])) for k, j in enumerate(rep)}
        memo.evaluations += len(reps)
        memo.hits += len(readings) - len(reps)


def _firsts(rep: list[int]) -> list[int]:
    """The position of the first reading of each representative, in order."""
    seen: dict[int, int] = {}
    for k, j in enumerate(rep):
        seen.setdefault(j, k)
    return list(seen.values())

"""Continuous readings: each claim's pass region in the side-wall y, and its verdict class.

The side-wall y of points B, D and F is a number with a declared range, the centre line to
half the body width (:data:`Y_RANGE_M`), not just the two levels of the readings table. A
claim that reads B, D or F is evaluated on a y grid at every combination of the other factors'
levels (:func:`joint_y_scan`; a claim is computed once per combination of the levels it depends
on, as in the level scan), and its class is taken over the level scan and that grid together
(:func:`classify`):

* ``robust``: passes everywhere in the declared ranges;
* ``reading-dependent``: somewhere; the region is given as the levels every passing point
  shares and the y intervals where it passes (:func:`y_intervals`);
* ``irreconcilable``: nowhere in the declared ranges (the ranges searched are stated);
* ``impossible``: a derivation of docs/errata.md (column ``impossible_by``) proves it fails
  in every reading of the model; the scan must agree (it never passes).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from .bank import Bank
from .claims import judge
from .readings import FACTORS, Reading, all_readings

__all__ = [
    "Y_RANGE_M",
    "classify",
    "joint_y_scan",
    "y_dependent",
    "y_intervals",
]

#: The declared range of the side-wall y, m: the centre line to half the series-100 body
#: width (3.38 m, errata E5). On the centre line itself (y = 0) B, D, F coincide with A, C, E
#: and the torsion's effect there is zero to round-off, so the joint grid starts above it.
Y_RANGE_M = (0.0, 1.69)


def y_dependent(y_frame: pd.DataFrame) -> list[str]:
    """The claims whose value changes with the side-wall y in a y scan of one reading.

    Parameters
    ----------
    y_frame : DataFrame
        :func:`railride.replication.scan.y_scan` (``y_m, id, value``).

    Returns
    -------
    list of str
        Claim ids, in the scan's order.
    """
    out: list[str] = []
    for cid, part in y_frame.groupby("id", sort=False):
        if part["value"].nunique() > 1:
            out.append(str(cid))
    return out


def joint_y_scan(
    bank: Bank,
    claims: pd.DataFrame,
    ids: Sequence[str],
    y_values_m: Sequence[float],
    deps: dict[str, tuple[str, ...]],
    readings: Sequence[Reading] | None = None,
    scan_frame: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """The claims ``ids`` on a y grid at every combination of the other factors' levels.

    Parameters
    ----------
    bank : Bank
        The shared models and responses.
    claims : DataFrame
        The claims table.
    ids : sequence of str
        The claims to scan (those that read B, D or F: :func:`y_dependent`).
    y_values_m : sequence of float
        Side-wall |y| values, m.
    deps : dict of str to tuple of str
        Per claim, the factors its value depends on (the level scan's memo): a claim is
        computed once per combination of those levels (other than y) and y.
    readings : sequence of Reading, optional
        The readings whose non-y levels are scanned (default: all; y levels are ignored).
    scan_frame : DataFrame, optional
        The level scan (:func:`railride.replication.scan.scan`): at a grid y equal to a level
        of ``y_side_m`` its values are taken instead of computed again (the same computation:
        the side-wall y enters only through the points' y).

    Returns
    -------
    DataFrame
        Tidy: the factor levels (``y_side_m`` empty), ``y_m``, ``id``, ``value``, ``pass``,
        ``error``.
    """
    from .lanes import _fmt, evaluate_lanes, evaluate_psd_lanes, lane_claims, psd_lane_claims
    from .scan import ReadingContext, _claim_list  # the scan's own context and claim list

    readings = all_readings() if readings is None else list(readings)
    items = [it for it in _claim_list(claims) if it[0] in set(ids)]
    others = [f for f in FACTORS if f != "y_side_m"]
    combos = list(dict.fromkeys(r.replace(y_side_m=FACTORS["y_side_m"][0]) for r in readings))
    cache: dict[tuple, tuple] = {}
    if scan_frame is not None:
        ys = {float(y) for y in y_values_m}
        steps = {r.speed_step_m_s for r in readings}
        part = scan_frame[
            scan_frame["id"].isin(set(ids))
            & scan_frame["speed_step_m_s"].isin(steps)
            & scan_frame["y_side_m"].astype(float).isin(ys)
        ]
        at_level = {f: part[f].tolist() for f in FACTORS}
        # per claim, the factors of its key besides y
        at = {cid: [f for f in deps[cid] if f != "y_side_m"] for cid in set(part["id"])}
        for k, (cid, y, value, ok, err) in enumerate(
            zip(
                part["id"].tolist(),
                at_level["y_side_m"],
                part["value"].tolist(),
                part["pass"].tolist(),
                part["error"].tolist(),
            )
        ):
            key = (cid, float(y)) + tuple(at_level[f][k] for f in at[cid])
            cache[key] = (value, bool(ok), float(err))
    # the claims that read only sweeps: every (combination, y) not taken from the level scan
    # at once, per speed grid (evaluate_lanes); those that read only PSDs once per distinct
    # key, at once (evaluate_psd_lanes); the others one combination and y at a time
    lane_items, psd_items = lane_claims(items), psd_lane_claims(items)
    lane_ids, psd_ids = [it[0] for it in lane_items], [it[0] for it in psd_items]
    bases: dict[Reading, ReadingContext] = {}
    todo: dict[bytes, list[tuple[ReadingContext, list[tuple]]]] = {}
    psd_todo: list[tuple[ReadingContext, list[tuple]]] = []
    pending: set[tuple] = set()  # PSD keys shared by combinations: each computed once

    for r in combos:
        levels = r.as_dict()
        suffix = {
            cid: tuple(levels[f] for f in deps[cid] if f != "y_side_m")
            for cid in lane_ids + psd_ids
        }
        for y in y_values_m:
            fy = float(y)
            keys = [k for k in ((c, fy) + suffix[c] for c in lane_ids) if k not in cache]
            psd_keys = [
                k
                for k in ((c, fy) + suffix[c] for c in psd_ids)
                if k not in cache and k not in pending
            ]
            pending.update(psd_keys)
            if keys or psd_keys:
                if r not in bases:
                    bases[r] = ReadingContext(bank, r)
                at_y = bases[r].at_side_wall_y(float(y))
                if keys:
                    todo.setdefault(at_y._speeds.tobytes(), []).append((at_y, keys))
                if psd_keys:
                    psd_todo.append((at_y, psd_keys))
    groups = [(evaluate_lanes, lane_items, group) for group in todo.values()]
    if psd_todo:
        groups.append((evaluate_psd_lanes, psd_items, psd_todo))
    for evaluate, group_items, group in groups:
        need = {k[0] for _, keys in group for k in keys}
        res = evaluate([c for c, _ in group], [it for it in group_items if it[0] in need])
        for j, (_, keys) in enumerate(group):
            for key in keys:
                lane_fmt, lane_ok, lane_err, _ = res[key[0]]
                cache[key] = (lane_fmt[j], bool(lane_ok[j]), float(lane_err[j]))
    cols: dict[str, list] = {k: [] for k in [*others, "y_m", "id", "value", "pass", "error"]}
    item_ids = [it[0] for it in items]
    for r in combos:
        levels = r.as_dict()
        suffix = {it[0]: tuple(levels[f] for f in deps[it[0]] if f != "y_side_m") for it in items}
        other_levels = [(cols[f], levels[f]) for f in others]
        for y in y_values_m:
            ctx: ReadingContext | None = None  # one context per combination and y
            got = []
            for cid, fn, ref, op, tol in items:
                key = (cid, float(y)) + suffix[cid]
                if key not in cache:
                    if ctx is None:
                        base = bases.get(r) or bases.setdefault(r, ReadingContext(bank, r))
                        ctx = base.at_side_wall_y(float(y))
                    value = fn(ctx)
                    ok, err = judge(value, ref, op, tol)
                    cache[key] = (_fmt(value), ok, err)
                got.append(cache[key])
            for col, level in other_levels:
                col.extend([level] * len(items))
            cols["y_m"].extend([float(y)] * len(items))
            cols["id"].extend(item_ids)
            for j, c in enumerate(("value", "pass", "error")):
                cols[c].extend([g[j] for g in got])
    return pd.DataFrame(cols)


def y_intervals(ys: np.ndarray, ok: np.ndarray) -> list[tuple[float, float]]:
    """The runs of consecutive passing grid values, as (first, last) y pairs.

    Parameters
    ----------
    ys : ndarray
        Increasing y values, m.
    ok : ndarray of bool
        Whether the claim passes at each (dimensionless flags).

    Returns
    -------
    list of (float, float)
        Closed intervals of grid values, m.
    """
    out, start = [], None
    for k, (y, good) in enumerate(zip(ys, ok)):
        if good and start is None:
            start = float(y)
        if start is not None and (not good or k == len(ys) - 1):
            out.append((start, float(y if good else ys[k - 1])))
            start = None
    return out


def describe_intervals(iv: list[tuple[float, float]], lo: float, hi: float) -> str:
    """Intervals of y as text: ``y <= 0.51 m``, ``y >= 1.2 m``, ``0.3 <= y <= 0.9 m``, ``any y``.

    Parameters
    ----------
    iv : list of (float, float)
        Intervals, m (:func:`y_intervals`).
    lo, hi : float
        The scanned range, m.

    Returns
    -------
    str
    """
    if not iv:
        return "no y"
    parts = []
    for a, b in iv:
        if a <= lo + 1e-9 and b >= hi - 1e-9:
            return "any y"
        if a <= lo + 1e-9:
            parts.append(f"y <= {b:.2f} m")
        elif b >= hi - 1e-9:
            parts.append(f"y >= {a:.2f} m")
        elif a == b:
            parts.append(f"y = {a:.2f} m")
        else:
            parts.append(f"{a:.2f} <= y <= {b:.2f} m")
    return " or ".join(parts)


def classify(
    scan_frame: pd.DataFrame,
    joint: pd.DataFrame | None,
    claims: pd.DataFrame,
    identified: Sequence[int] = (),
) -> pd.DataFrame:
    """Each claim's verdict class over the declared ranges, its region, and its class inside
    the identified set.

    Parameters
    ----------
    scan_frame : DataFrame
        The level scan (:func:`railride.replication.scan.scan`).
    joint : DataFrame or None
        :func:`joint_y_scan` (None: the levels only).
    claims : DataFrame
        The claims table (``id``, ``role``, optional ``impossible_by``).
    identified : sequence of int
        The ``reading`` positions of the identified set.

    Returns
    -------
    DataFrame
        Columns ``id, role, verdict, verdict_levels, passes, readings, necessary, exactly,
        y_region, searched, identified_verdict, identified_passes, impossible_by``.

    Raises
    ------
    ValueError
        If a claim marked ``impossible_by`` passes somewhere in the scan (the derivation and
        the model disagree).
    """
    from .scan import verdict_classes

    levels = verdict_classes(scan_frame).set_index("id")
    imp = (
        dict(zip(claims["id"], claims["impossible_by"]))
        if "impossible_by" in claims.columns
        else {}
    )
    # each claim's rows, found once (not by comparing the id column per claim)
    at = scan_frame.groupby("id", sort=False).indices
    jat = joint.groupby("id", sort=False).indices if joint is not None else {}
    in_set = scan_frame["reading"].isin(list(identified)).to_numpy()
    scan_pass = scan_frame["pass"].to_numpy(bool)
    empty = np.zeros(0, dtype=np.intp)
    rows = []
    for cid, lv in levels.iterrows():
        mine = at.get(cid, empty)
        ok_lv = scan_pass[mine]
        jpart = joint.iloc[jat.get(cid, empty)] if joint is not None else pd.DataFrame()
        has_y = len(jpart) > 0
        ok_all = np.concatenate([ok_lv, jpart["pass"].to_numpy(bool)]) if has_y else ok_lv
        n, N = int(ok_all.sum()), ok_all.size
        cls = "robust" if n == N else ("irreconcilable" if n == 0 else "reading-dependent")
        by = str(imp.get(cid, "") or "")
        if by:
            if n:
                raise ValueError(f"{cid}: impossible by {by}, yet it passes in {n} of {N} points")
            cls = "impossible"
        y_region, necessary = "", lv["necessary"]
        if has_y:
            ys = np.unique(jpart["y_m"].to_numpy(float))
            ok_y = jpart.groupby("y_m")["pass"].any().reindex(ys).to_numpy(bool)
            y_region = describe_intervals(y_intervals(ys, ok_y), ys[0], ys[-1])
            if cls == "reading-dependent":
                passing = jpart[jpart["pass"].to_numpy(bool)]
                lv_pass = scan_frame.iloc[mine[ok_lv]]
                need = []
                for f, names in FACTORS.items():
                    # a factor the y grid did not cover at every level says nothing
                    if f == "y_side_m" or (len(passing) and jpart[f].nunique() < len(names)):
                        continue
                    got = set(passing[f].unique()) | set(lv_pass[f].unique())
                    if len(got) < len(names):
                        need.append(f"{f} in {{{', '.join(x for x in names if x in got)}}}")
                necessary = "; ".join(need)
        searched = f"{lv['readings']} readings" + (
            f" and y in {jpart['y_m'].min():g}-{jpart['y_m'].max():g} m on "
            f"{jpart['y_m'].nunique()} values at each of "
            f"{len(jpart) // max(jpart['y_m'].nunique(), 1)} combinations of the other levels"
            if has_y
            else ""
        )
        ip = ok_lv[in_set[mine]]
        icls = (
            "empty set"
            if ip.size == 0
            else (
                "robust"
                if ip.all()
                else ("irreconcilable" if not ip.any() else "reading-dependent")
            )
        )
        rows.append(
            {
                "id": cid,
                "role": lv["role"],
                "verdict": cls,
                "verdict_levels": lv["verdict"],
                "passes": int(lv["passes"]),
                "readings": int(lv["readings"]),
                "necessary": necessary,
                "exactly": lv["exactly"] if not has_y else "",
                "y_region": y_region,
                "searched": searched,
                "identified_verdict": icls,
                "identified_passes": f"{int(ip.sum())} of {ip.size}",
                "impossible_by": by,
            }
        )
    return pd.DataFrame(rows)

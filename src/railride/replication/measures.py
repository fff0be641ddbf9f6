"""The measures of the paper's claims: one function per ``method`` of ``data/targets/claims.csv``.

Each ``m_<method>(ctx)`` computes our value of a claimed quantity from a claims context
(:class:`railride.replication.context.ClaimContext`); :data:`METHODS` maps the method names of
the claims table to them. The helpers locate modal peaks in frequency windows around the
coupled modes (:func:`mode_frequency`) and form the ratios, fractions and rank correlations
the claims compare.

The measures of :data:`LANES` read only the ride-index sweeps and the speeds; they are written
for a context whose sweeps have a leading axis of readings (lanes) as well as for one reading
(:class:`railride.replication.lanes.LaneContext`): every reduction is over the last (speed)
axis, a value is a float for one reading and an array over the lanes for several (``(lanes,)``,
or ``(lanes, k)`` for a claim of k values), and computed by the same operations in the same
order either way, so a lane's value is the one reading's to the bit. The measures of
:data:`PSD_LANES` read the PSDs (and the vehicle's modes) and are written the same way for a
context whose PSDs have a leading axis of lanes (:class:`railride.replication.lanes.PsdLanes`);
the minimum or maximum of a few values is :func:`_pmin` / :func:`_pmax`, Python's ``min`` /
``max`` element by element.
"""

from __future__ import annotations

import numpy as np

from .. import track
from ..beam import bending_shape
from ..response import averaging_frequencies
from .context import COHERENCES, KMH, V_PSD, V_WORST

__all__ = [
    "LANES",
    "METHODS",
    "PSD_LANES",
]

#: The methods that take a context of several readings at once (module docstring).
LANES: set[str] = set()


def _lanes(fn):
    LANES.add(fn.__name__[2:])
    return fn


#: The methods that read only PSDs, the vehicle and its modes, and take a context of several
#: readings (or side-wall y) of one vehicle variant at once (module docstring).
PSD_LANES: set[str] = set()


def _psd_lanes(fn):
    PSD_LANES.add(fn.__name__[2:])
    return fn


def _pmin(*xs):
    """Python's ``min(xs)`` element by element (the first of equal values; a later value
    replaces the current one only if it is smaller), a float for one reading."""
    out = xs[0]
    for x in xs[1:]:
        out = np.where(x < out, x, out)
    return _out(out)


def _pmax(*xs):
    """Python's ``max(xs)`` element by element (a later value replaces the current one only
    if it is larger), a float for one reading."""
    out = xs[0]
    for x in xs[1:]:
        out = np.where(x > out, x, out)
    return _out(out)


def _out(x):
    """One value: a float for one reading, an array over the lanes for several."""
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else x


def _outs(*xs):
    """Several values: a list of floats for one reading, an array (lanes, k) for several."""
    if np.ndim(xs[0]) == 0:
        return [float(x) for x in xs]
    return np.stack(xs, axis=-1)


def _speeds_in(x, mask):
    """``x`` at the speeds of ``mask`` (the last axis), C-ordered.

    Boolean indexing of the last axis of a 2-D array gives a Fortran-ordered copy, whose rows
    numpy sums in order instead of pairwise: a lane's mean would then differ in the last bit
    from the one reading's.
    """
    return np.ascontiguousarray(x[..., mask])


def _per_lane(fn, *arrays):
    """``fn`` of one reading's speed arrays, once per lane when they have a lanes axis."""
    if np.ndim(arrays[0]) == 1:
        return fn(*arrays)
    return np.array([fn(*rows) for rows in zip(*arrays)])


# ---------------------------------------------------------------------------- helpers
def _iv(ctx, v_m_s: float) -> int:
    """Index of the claims' speed nearest ``v_m_s``."""
    return int(np.argmin(np.abs(ctx.speeds_m_s - v_m_s)))


def _kmh(ctx) -> np.ndarray:
    return ctx.speeds_m_s * KMH


def _window(f, lo, hi):
    return (f >= lo) & (f <= hi)


def _max_in(f, p, lo, hi):
    return _out(np.max(p[..., _window(f, lo, hi)], axis=-1))


def _max_ratio(f, num, den, lo, hi):
    """Largest pointwise ratio num/den in [lo, hi] Hz (both on the same grid)."""
    sel = _window(f, lo, hi)
    return _out(np.max(num[..., sel] / den[..., sel], axis=-1))


def _second_bending_hz(ctx) -> float:
    return ctx.vehicle.modes_of("bending")[1].f_hz


def _b2_window(ctx):
    f2 = _second_bending_hz(ctx)  # the 2nd bending is barely shifted by the suspension
    return f2 - 0.2, f2 + 0.2


def _torsion_window(ctx):
    f = ctx.mode_hz("1st torsion")  # coupled and damped: 13.6 Hz for the paper's car
    return f - 0.8, f + 0.8


def _b1_window(ctx):
    f = ctx.mode_hz("1st bending")  # coupled and damped: 9.9 Hz
    return f - 1.5, f + 1.5


def _with_without(ctx, point, body_without, window, coherence="partial", quantity="vertical"):
    f, a = ctx.psd("flexible", coherence, quantity=quantity)
    _, b = ctx.psd(body_without, coherence, quantity=quantity)
    return _max_ratio(f, a[point], b[point], *window)


def _ratio(ctx, num, den, point, coherence="partial") -> np.ndarray:
    return ctx.sweep(num, coherence)[point] / ctx.sweep(den, coherence)[point]


def _local_maxima(y: np.ndarray) -> np.ndarray:
    return np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:])) + 1


def _spread(ctx, body, point) -> np.ndarray:
    vals = np.stack([ctx.sweep(body, c)[point] for c in COHERENCES])
    return vals.max(axis=0) / vals.min(axis=0)


# ---------------------------------------------------------------------------- methods: Sec. 4.1
def m_bogie_base_300(ctx):
    return averaging_frequencies(ctx.vehicle.bogie_spacing, V_PSD, 17.0).tolist()


def m_wheel_base_300(ctx):
    return averaging_frequencies(ctx.vehicle.wheelbase, V_PSD, 90.0).tolist()


def m_wheel_base_gap_b2_300(ctx):
    return float(averaging_frequencies(ctx.vehicle.wheelbase, V_PSD, 90.0)[0]) - (
        _second_bending_hz(ctx)
    )


@_psd_lanes
def m_first_bending_peak_A(ctx):
    f, p = ctx.psd("flexible")
    sel = _window(f, 7.0, 12.0)
    return _out(f[sel][np.argmax(p["A"][..., sel], axis=-1)])


@_psd_lanes
def m_second_bending_at_A(ctx):
    return _with_without(ctx, "A", "without_second_bending", _b2_window(ctx))


def m_second_bending_shape_at_centre(ctx):
    L = ctx.vehicle.L
    return float(abs(bending_shape(2, 0.5 * L, L)) / abs(bending_shape(2, 0.0, L)))


@_psd_lanes
def m_second_bending_at_C(ctx):
    return _with_without(ctx, "C", "without_second_bending", _b2_window(ctx))


@_psd_lanes
def m_first_over_second_bending_peak_C(ctx):
    f, p = ctx.psd("flexible")
    return _max_in(f, p["C"], *_b1_window(ctx)) / _max_in(f, p["C"], *_b2_window(ctx))


def _averaging_hz(ctx, v_m_s, f_max):
    fb = averaging_frequencies(ctx.vehicle.bogie_spacing, v_m_s, f_max)
    fw = averaging_frequencies(ctx.vehicle.wheelbase, v_m_s, f_max)
    return fb, fw


@_psd_lanes
def m_averaging_zeros_A(ctx):
    fb, fw = _averaging_hz(ctx, V_PSD, 20.0)
    at = ctx.psd_at("flexible", "partial", V_PSD, np.concatenate([fb, fw]), "A")
    f, p = ctx.psd("flexible")
    return _out(at.max(-1) / p["A"][..., _window(f, 0.5, 25.0)].max(-1))


@_psd_lanes
def m_wheel_over_bogie_base_C(ctx):
    worst = 0.0
    for v_kmh in (180.0, 270.0, 300.0):
        fb, fw = _averaging_hz(ctx, v_kmh / KMH, 25.0)
        fb = fb[np.min(np.abs(fb[:, None] - fw[None, :]), axis=1) > 1e-9]  # not also fw
        pw = ctx.psd_at("flexible", "partial", v_kmh / KMH, fw, "C")
        pb = ctx.psd_at("flexible", "partial", v_kmh / KMH, fb, "C")
        worst = _pmax(worst, pw.max(-1) / pb.min(-1))
    return worst


def _peak_C(ctx, v_kmh, window, body="flexible"):
    f, p = ctx.psd(body, "partial", v_kmh / KMH)
    return _max_in(f, p["C"], *window)


@_psd_lanes
def m_second_bending_180_over_270_300_C(ctx):
    w = _b2_window(ctx)
    return _peak_C(ctx, 180.0, w) / _pmax(_peak_C(ctx, 270.0, w), _peak_C(ctx, 300.0, w))


@_psd_lanes
def m_second_bending_270_over_300_C(ctx):
    w = _b2_window(ctx)
    return _peak_C(ctx, 270.0, w) / _peak_C(ctx, 300.0, w)


@_psd_lanes
def m_first_bending_180_relevance_C(ctx):
    w = _b1_window(ctx)
    r = {v: _peak_C(ctx, v, w) / _peak_C(ctx, v, w, "rigid") for v in (180.0, 270.0, 300.0)}
    return r[180.0] / _pmin(r[270.0], r[300.0])


def m_wheel_base_distance_b1_270_300(ctx):
    f1 = ctx.vehicle.modes_of("bending")[0].f_hz
    return float(
        min(
            np.min(np.abs(averaging_frequencies(ctx.vehicle.wheelbase, v / KMH, 40.0) - f1))
            for v in (270.0, 300.0)
        )
    )


@_psd_lanes
def m_first_bending_peak_270_over_300_C(ctx):
    w = _b1_window(ctx)
    return _peak_C(ctx, 270.0, w) / _peak_C(ctx, 300.0, w)


# ---------------------------------------------------------------------------- methods: Sec. 4.2
@_psd_lanes
def m_second_bending_at_E(ctx):
    return _with_without(ctx, "E", "without_second_bending", _b2_window(ctx))


@_psd_lanes
def m_first_bending_dominant_ACE(ctx):
    f, p = ctx.psd("flexible")
    lo, hi = _b1_window(ctx)
    band = _window(f, 4.0, 20.0)
    peaks = [f[band][np.argmax(p[k][..., band], axis=-1)] for k in "ACE"]
    return _out(np.mean(np.stack([(lo <= x) & (x <= hi) for x in peaks]), axis=0))


@_psd_lanes
def m_torsion_at_D(ctx):
    return _with_without(ctx, "D", "bending_only", _torsion_window(ctx))


@_psd_lanes
def m_torsion_at_F(ctx):
    return _with_without(ctx, "F", "bending_only", _torsion_window(ctx))


def _partial_coherence(ctx, wavelengths_m):
    spec = ctx.spectrum_object
    return track.coherence(spec, 1.0 / np.asarray(wavelengths_m, float), "partial")


def m_partial_coherence_min_3_100m(ctx):
    return float(np.min(_partial_coherence(ctx, np.geomspace(3.0, 100.0, 200))))


def m_correlated_band_300(ctx):
    return V_PSD / 3.0


@_psd_lanes
def m_roll_C_correlated_over_partial(ctx):
    _, corr = ctx.psd("flexible", "correlated", quantity="roll")
    _, part = ctx.psd("flexible", "partial", quantity="roll")
    return _out(corr["C"].max(-1) / part["C"].max(-1))


@_psd_lanes
def m_torsion_roll_C_partial_uncorrelated(ctx):
    w = _torsion_window(ctx)
    return _outs(
        *(
            _with_without(ctx, "C", "bending_only", w, coh, quantity="roll")
            for coh in ("partial", "uncorrelated")
        )
    )


@_psd_lanes
def m_torsion_DF_correlated(ctx):
    w = _torsion_window(ctx)
    return _outs(*(_with_without(ctx, p, "bending_only", w, "correlated") for p in "DF"))


@_psd_lanes
def m_second_bending_DF_correlated(ctx):
    w = _b2_window(ctx)
    return _outs(*(_with_without(ctx, p, "without_second_bending", w, "correlated") for p in "DF"))


@_psd_lanes
def m_second_bending_DF_partial_uncorrelated(ctx):
    w = _b2_window(ctx)
    return _outs(
        *(
            _with_without(ctx, p, "without_second_bending", w, coh)
            for coh in ("partial", "uncorrelated")
            for p in "DF"
        )
    )


@_psd_lanes
def m_torsion_DF_uncorrelated(ctx):
    w = _torsion_window(ctx)
    return _outs(*(_with_without(ctx, p, "bending_only", w, "uncorrelated") for p in "DF"))


def _b1_peak_A(ctx, coherence):
    f, p = ctx.psd("flexible", coherence)
    return _max_in(f, p["A"], *_b1_window(ctx))


@_psd_lanes
def m_b1_correlated_over_partial_A(ctx):
    return _b1_peak_A(ctx, "correlated") / _b1_peak_A(ctx, "partial")


@_psd_lanes
def m_b1_uncorrelated_over_partial_A(ctx):
    return _b1_peak_A(ctx, "uncorrelated") / _b1_peak_A(ctx, "partial")


@_psd_lanes
def m_bending_modal_correlated_over_others(ctx):
    _, c = ctx.psd("flexible", "correlated", quantity="modal")
    _, p = ctx.psd("flexible", "partial", quantity="modal")
    _, u = ctx.psd("flexible", "uncorrelated", quantity="modal")
    return _pmin(*(np.min(c[q] / np.maximum(p[q], u[q]), axis=-1) for q in ("q_b1", "q_b2")))


def _sum_input_over_rail(ctx, coherence):
    n = np.geomspace(1.0 / 100.0, 1.0 / 3.0, 200)  # cycle/m, 3-100 m wavelengths
    s_rr, s_rl = track.rail_psds(ctx.spectrum_object, n, coherence)
    return (2.0 * s_rr + 2.0 * s_rl) / s_rr  # PSD of Zr + Zl over the single-rail PSD


def m_common_input_correlated(ctx):
    return float(np.max(_sum_input_over_rail(ctx, "correlated")))


def m_common_input_partial_uncorrelated_max(ctx):
    return [float(np.max(_sum_input_over_rail(ctx, c))) for c in ("partial", "uncorrelated")]


@_psd_lanes
def m_torsion_modal_uncorrelated_over_partial(ctx):
    f, u = ctx.psd("flexible", "uncorrelated", quantity="modal")
    _, p = ctx.psd("flexible", "partial", quantity="modal")
    sel = _window(f, *_torsion_window(ctx))
    return _out(np.min(u["q_t1"][..., sel] / p["q_t1"][..., sel], axis=-1))


# ---------------------------------------------------------------------------- methods: Sec. 4.3
@_lanes
def m_low_speed_max_ratio_ACE(ctx):
    kmh = _kmh(ctx)
    sel = (kmh >= 140) & (kmh <= 230)
    return _out(
        np.max([_speeds_in(_ratio(ctx, "flexible", "rigid", p), sel).max(-1) for p in "ACE"], 0)
    )


@_lanes
def m_high_speed_mean_ratio_ACE(ctx):
    sel = _kmh(ctx) > 230
    return _out(
        np.min([_speeds_in(_ratio(ctx, "flexible", "rigid", p), sel).mean(-1) for p in "ACE"], 0)
    )


@_lanes
def m_worst_speed_E_kmh(ctx):
    r = _ratio(ctx, "flexible", "rigid", "E")
    return _out(ctx.speeds_m_s[np.argmax(r, axis=-1)] * KMH)


@_lanes
def m_E_ratio_worst(ctx):
    return _out(_ratio(ctx, "flexible", "rigid", "E")[..., _iv(ctx, V_WORST)])


@_lanes
def m_torsion_effect_centre_line(ctx):
    return _out(
        np.max([np.abs(_ratio(ctx, "flexible", "bending_only", p) - 1).max(-1) for p in "ACE"], 0)
    )


@_lanes
def m_torsion_at_B_index(ctx):
    return _out(np.max(np.abs(_ratio(ctx, "flexible", "bending_only", "B") - 1.0), axis=-1))


@_lanes
def m_torsion_index_DF_max(ctx):
    return _outs(*(_ratio(ctx, "flexible", "bending_only", p).max(-1) for p in "DF"))


@_lanes
def m_F_rigid_worst(ctx):
    return _out(ctx.sweep("rigid")["F"][..., _iv(ctx, V_WORST)])


@_lanes
def m_F_flexible_worst(ctx):
    return _out(ctx.sweep("flexible")["F"][..., _iv(ctx, V_WORST)])


@_lanes
def m_F_ratio_worst(ctx):
    return m_F_flexible_worst(ctx) / m_F_rigid_worst(ctx)


def _roll_ratio_F(ctx):
    return _ratio(ctx, "rigid", "rigid_no_roll", "F")


@_lanes
def m_roll_contribution_F_mean(ctx):
    return _out(_roll_ratio_F(ctx).mean(-1))


@_lanes
def m_roll_contribution_F_range(ctx):
    r = _roll_ratio_F(ctx)
    return _outs(r.min(-1), r.max(-1))


@_lanes
def m_torsion_index_F_200_290(ctx):
    r = _ratio(ctx, "flexible", "bending_only", "F")
    return _outs(*(r[..., _iv(ctx, v / KMH)] for v in (200.0, 290.0)))


def _peaks_near(kmh, r):
    peaks = kmh[_local_maxima(r)]
    if peaks.size == 0:
        return [float("nan"), float("nan")]
    return [float(peaks[np.argmin(np.abs(peaks - v))]) for v in (200.0, 290.0)]


@_lanes
def m_torsion_peak_speeds_F(ctx):
    r = _ratio(ctx, "flexible", "bending_only", "F")
    kmh = _kmh(ctx)
    return _per_lane(lambda row: _peaks_near(kmh, row), r)


@_lanes
def m_torsion_fraction_F(ctx):
    return _out(np.mean(_ratio(ctx, "flexible", "bending_only", "F") >= 1.05, axis=-1))


def _fraction(ctx, body, points, better):
    hits = total = 0
    for p in points:
        c, u, q = (ctx.sweep(body, coh)[p] for coh in COHERENCES)
        ok = better(c, u, q)
        hits = hits + ok.sum(axis=-1)
        total += ok.shape[-1]
    return _out(hits / total)


@_lanes
def m_correlated_worst_DF(ctx):
    return _fraction(ctx, "flexible", "DF", lambda c, u, q: (c >= q) & (c >= u))


@_lanes
def m_uncorrelated_lowest_DF(ctx):
    return _fraction(ctx, "flexible", "DF", lambda c, u, q: (u <= q) & (u <= c))


@_lanes
def m_rigid_uncorrelated_lowest_DF(ctx):
    return _fraction(ctx, "rigid", "DF", lambda c, u, q: (u <= q) & (u <= c))


@_lanes
def m_rigid_correlated_over_partial_DF(ctx):
    return _out(
        np.max(
            [
                np.abs(ctx.sweep("rigid", "correlated")[p] / ctx.sweep("rigid")[p] - 1).max(-1)
                for p in "DF"
            ],
            0,
        )
    )


@_lanes
def m_rigid_coherence_spread_DF(ctx):
    return _out(np.max([_spread(ctx, "rigid", p).max(-1) for p in "DF"], 0) - 1.0)


@_lanes
def m_second_vs_first_bending_index(ctx):
    hits = total = 0
    for p in ctx.points:
        r = ctx.sweep("rigid")[p]
        b1 = ctx.sweep("first_bending_only")[p]
        b12 = ctx.sweep("bending_only")[p]
        ok = (b1 - r) > (b12 - b1)
        hits = hits + ok.sum(axis=-1)
        total += ok.shape[-1]
    return _out(hits / total)


# ---------------------------------------------------------------------------- methods: Sec. 5, abstract
@_psd_lanes
def m_first_bending_peak_ratio_ACE(ctx):
    f, flex = ctx.psd("flexible")
    _, rig = ctx.psd("rigid")
    w = _b1_window(ctx)
    return _pmin(*(_max_in(f, flex[p], *w) / _max_in(f, rig[p], *w) for p in "ACE"))


def _band_ms(f, p, lo, hi, weights):
    sel = _window(f, lo, hi)  # C-ordered rows: each lane's sum is the one reading's
    return _out(np.sum(weights[sel] * _speeds_in(p, sel), axis=-1))


@_psd_lanes
def m_torsion_ms_4_20_DF(ctx):
    # 4 and 20 Hz are panel edges of the PSD grid: the quadrature of the band is exact.
    f, flex = ctx.psd("flexible")
    _, bend = ctx.psd("bending_only")
    w = ctx.psd_weights()
    return _outs(*(_band_ms(f, flex[p], 4, 20, w) / _band_ms(f, bend[p], 4, 20, w) for p in "DF"))


@_lanes
def m_sidewall_minus_centre_min(ctx):
    worst = []
    for body in ("rigid", "flexible"):
        s = ctx.sweep(body)
        for a, b in (("B", "A"), ("D", "C"), ("F", "E")):
            worst.append((s[a] - s[b]).min(-1))
    return _out(np.min(worst, 0))


@_lanes
def m_max_ratio_all(ctx):
    return _out(np.max([_ratio(ctx, "flexible", "rigid", p).max(-1) for p in ctx.points], 0))


@_lanes
def m_coherence_spread_flexible(ctx):
    return _out(np.max([_spread(ctx, "flexible", p).max(-1) for p in ctx.points], 0) - 1.0)


@_psd_lanes
def m_torsion_modal_correlated(ctx):
    _, c = ctx.psd("flexible", "correlated", quantity="modal")
    _, p = ctx.psd("flexible", "partial", quantity="modal")
    return _out(c["q_t1"].max(-1) / p["q_t1"].max(-1))


@_psd_lanes
def m_modal_correlated_over_uncorrelated(ctx):
    _, cr = ctx.psd("rigid", "correlated", quantity="modal")
    _, ur = ctx.psd("rigid", "uncorrelated", quantity="modal")
    _, cf = ctx.psd("flexible", "correlated", quantity="modal")
    _, uf = ctx.psd("flexible", "uncorrelated", quantity="modal")
    return _pmin(np.min(cr["zc"] / ur["zc"], axis=-1), np.min(cf["q_b1"] / uf["q_b1"], axis=-1))


@_lanes
def m_coherence_spread_wall_minus_centre(ctx):
    shares = []  # each >= 0: the largest is the old running max from 0.0
    for wall, centre in (("B", "A"), ("D", "C"), ("F", "E")):
        more = _spread(ctx, "flexible", wall) > _spread(ctx, "flexible", centre)
        shares.append(np.mean(more, axis=-1))
    return _out(np.max(shares, 0))


@_psd_lanes
def m_flexible_over_rigid_9_15(ctx):
    f, flex = ctx.psd("flexible")
    _, rig = ctx.psd("rigid")
    w = ctx.psd_weights()  # 9 and 15 Hz are not panel edges: a ~1e-3 error, ample here
    return _pmin(*(_band_ms(f, flex[p], 9, 15, w) / _band_ms(f, rig[p], 9, 15, w) for p in flex))


def _rank(x):
    """Ranks 0..n-1 along the last axis (ties in order of appearance), as floats."""
    order = np.argsort(x, axis=-1, kind="stable")
    r = np.empty(np.shape(x))
    np.put_along_axis(r, order, np.broadcast_to(np.arange(r.shape[-1], dtype=float), r.shape), -1)
    return r


def _rank_correlation(x, y):
    """Spearman's rank correlation of ``x`` (n,) with ``y`` (n,) or each row of ``y`` (lanes, n).

    ``np.corrcoef(_rank(x), _rank(y))[0, 1]`` to the bit, for every row at once: both rank
    vectors are permutations of 0..n-1, so their mean (n-1)/2 and the sums of products of
    their deviations (multiples of 1/4 below 2^53) are exact in any order of summation, and
    the rest is corrcoef's own sequence of operations (scale by 1/(n-1), divide by the two
    standard deviations in turn, clip to [-1, 1]).
    """
    rx, ry = _rank(x), _rank(y)
    n = rx.shape[-1]
    if n < 2:  # corrcoef's degenerate cases (nan, with its warning)
        return _per_lane(lambda row: float(np.corrcoef(rx, row)[0, 1]), ry)
    mean = (n - 1) / 2.0
    dx, dy = rx - mean, ry - mean
    inv = np.true_divide(1, n - 1)
    sd_x = np.sqrt(np.sum(dx * dx) * inv)
    sd_y = np.sqrt(np.sum(dy * dy, axis=-1) * inv)
    return _out(np.clip(np.sum(dx * dy, axis=-1) * inv / sd_x / sd_y, -1.0, 1.0))


@_lanes
def m_ratio_speed_rank_correlation(ctx):
    mean = np.mean([_ratio(ctx, "flexible", "rigid", p) for p in ctx.points], axis=0)
    v = ctx.speeds_m_s
    return _rank_correlation(v, mean)


@_lanes
def m_ratio_speed_rank_correlation_above_140(ctx):
    # the same association over the speeds above 140 km/h (Sec. 4.3's "between 140 and 230
    # km/h" starts there): a declared metric of faster_more_affected (errata R, metrics)
    keep = ctx.speeds_m_s * KMH > 140.0
    mean = np.mean([_ratio(ctx, "flexible", "rigid", p) for p in ctx.points], axis=0)
    mean = _speeds_in(mean, keep)
    v = ctx.speeds_m_s[keep]
    return _rank_correlation(v, mean)


@_lanes
def m_increase_speed_rank_correlation(ctx):
    # "more affected" as the absolute increase flexible - rigid of the index (mean over A-F),
    # the third declared metric of faster_more_affected
    inc = np.mean([ctx.sweep("flexible")[p] - ctx.sweep("rigid")[p] for p in ctx.points], axis=0)
    v = ctx.speeds_m_s
    return _rank_correlation(v, inc)


@_lanes
def m_correlated_worst_all(ctx):
    return _fraction(ctx, "flexible", tuple(ctx.points), lambda c, u, q: (c >= q) & (c >= u))


@_lanes
def m_centre_first_bending_only(ctx):
    return _out(np.max(np.abs(_ratio(ctx, "flexible", "first_bending_only", "A") - 1.0), axis=-1))


METHODS = {name[2:]: fn for name, fn in globals().items() if name.startswith("m_") and callable(fn)}

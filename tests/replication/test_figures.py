"""Figure data (railride.replication.figures) and plots (railride.replication.plots). Oracles: the paper's statements
on each figure (Sec. 4), mode-shape nodes, the closed forms of the coherence models (Eqs. 25,
27, 30-31) and of the averaging frequencies (Eqs. 32-33, the paper's quoted numbers)."""

import numpy as np
import pytest
from matplotlib.figure import Figure

from railride import track as trk
from railride.model import VARIANTS
from railride.replication import figures as F
from railride.replication import plots as P
from railride.replication import plots_speed as PS
from railride.ride import speed_grid

SPEC = trk.paper_table1()


@pytest.fixture(scope="module")
def setup(vehicle, points):
    return F.Setup(vehicle, points, SPEC)


@pytest.fixture(scope="module")
def sweeps(setup):
    speeds = speed_grid(25.0, 110.0, 5.0, [83.0])
    return F.ride_sweeps(setup, speeds)


def _near(frame, point, f0, col="psd_m2_s4_per_hz", **eq):
    g = frame[frame["point"] == point]
    for k, v in eq.items():
        g = g[g[k] == v]
    return float(np.interp(f0, g["f_hz"], g[col]))


def test_speed_grid_contains_worst_speed_and_paper_range():
    v = speed_grid(25.0, 110.0, 0.25, [83.0])
    assert v.size >= 307 and v[0] == 25.0 and v[-1] == 110.0
    assert 83.0 in v and np.all(np.diff(v) > 0)
    assert 83.0 * 3.6 == pytest.approx(298.8)


def test_fig07_second_bending_absent_at_A_present_at_E(setup):
    d = F.psd_points(setup, ["A", "C", "E"], 300.0)
    assert set(d.columns) == {"body", "coherence", "point", "v_kmh", "f_hz", "psd_m2_s4_per_hz"}
    peak_e = _near(d, "E", 15.12)
    # a resonance peak at E, clearly above its flanks
    assert peak_e > 5 * _near(d, "E", 14.6) and peak_e > 5 * _near(d, "E", 15.6)
    # A is a node of the 2nd bending shape: nothing there
    assert _near(d, "A", 15.12) < 1e-2 * peak_e
    # the 1st bending mode is seen at A (Fig. 3)
    assert _near(d, "A", 9.9) > 10 * _near(d, "A", 8.0)


def test_fig03_flexible_shows_first_bending_rigid_does_not(setup):
    d = F.psd_flexible_vs_rigid(setup, "A", 300.0)
    assert set(d["body"]) == {"flexible", "rigid"}
    flex = _near(d, "A", 9.9, body="flexible")
    rigid = _near(d, "A", 9.9, body="rigid")
    assert flex > 20 * rigid
    # both on one grid
    f = d.groupby("body")["f_hz"].apply(np.asarray)
    np.testing.assert_array_equal(f["flexible"], f["rigid"])


def test_fig10_correlated_rails_give_no_roll(setup):
    d = F.roll_psd_coherence(setup, "C", 300.0)
    col = "psd_rad2_s4_per_hz"
    by = d.groupby("coherence")[col].max()
    assert by["correlated"] < 1e-12 * by["partial"]
    assert by["uncorrelated"] > 0.1 * by["partial"]


def test_fig09_partial_coherence_is_closed_form():
    d = F.coherence_curves(SPEC, 300.0, (0.3, 100.0), 200)
    p = d[d["coherence"] == "partial"]
    sv = SPEC.vertical(p["n_cyc_per_m"].to_numpy())
    sc = SPEC.cross_level(p["n_cyc_per_m"].to_numpy())
    np.testing.assert_allclose(p["real_coherence"], (sv - sc) / (sv + sc), rtol=1e-12)
    np.testing.assert_allclose(p["wavelength_m"] * p["n_cyc_per_m"], 1.0, rtol=1e-12)
    assert np.all(d.loc[d["coherence"] == "correlated", "real_coherence"] == 1.0)
    assert np.all(d.loc[d["coherence"] == "uncorrelated", "real_coherence"] == 0.0)
    # n = f / v at 300 km/h
    np.testing.assert_allclose(p["f_hz"] / p["n_cyc_per_m"], 300 / 3.6, rtol=1e-12)


def test_fig13_side_wall_at_least_centre_line_for_rigid_body(sweeps):
    r = sweeps[(sweeps["body"] == "rigid") & (sweeps["coherence"] == "partial")]
    wide = r.pivot(index="v_m_s", columns="point", values="index")
    for wall, centre in (("B", "A"), ("D", "C"), ("F", "E")):
        assert np.all(wide[wall] >= wide[centre] * (1 - 1e-12)), wall


def test_fig14_roll_raises_rigid_index_at_F(sweeps):
    d = F.select_sweeps(sweeps, ["F"], list(VARIANTS), ["partial"])
    wide = d.pivot(index="v_m_s", columns="body", values="index")
    assert set(wide.columns) == set(VARIANTS)
    assert np.all(wide["rigid"] >= wide["rigid_no_roll"])


def test_select_sweeps_names_what_is_missing(sweeps):
    with pytest.raises(ValueError, match="point"):
        F.select_sweeps(sweeps, ["Z"], ["rigid"], ["partial"])


def test_table3_reproduces_the_papers_averaging_frequencies(vehicle):
    t = F.table3(vehicle, [180.0, 270.0, 300.0], 25.0, 15.12, 1.6)
    at300 = t[t["v_kmh"] == 300.0]
    np.testing.assert_allclose(at300.loc[at300.base == "wheel", "f_hz"], [16.67], atol=0.005)
    np.testing.assert_allclose(
        at300.loc[at300.base == "bogie", "f_hz"].iloc[:4], [2.38, 7.14, 11.9, 16.67], atol=0.005
    )
    # 270 km/h: the first wheel-base frequency (15 Hz) is near the 2nd bending mode
    w270 = t[(t.v_kmh == 270.0) & (t.base == "wheel")].iloc[0]
    assert w270["f_hz"] == pytest.approx(15.0) and bool(w270["near_mode"])
    md = F.table3_markdown(t, 15.12, 1.6)
    assert "**15.00**" in md and "| 300 |" in md


def test_layout_is_drawn_from_the_parameter_files(vehicle, points):
    d = F.layout(vehicle, points)
    ws = d[d["element"] == "wheelset"]["x_m"].to_numpy()
    np.testing.assert_allclose(ws, vehicle.wheelset_x)
    p = d[d["element"] == "point"].set_index("name")
    assert list(p.index) == list(points)
    assert p.loc["F", "x_m"] == points["F"].x_m


def _drawn(fig):
    """Every (x, y) data pair drawn as a line in the figure, as float arrays."""
    return [
        (np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float))
        for ax in fig.axes
        for line in ax.get_lines()
    ]


def _same_curve(lx, ly, gx, gy) -> bool:
    """Whether the drawn (lx, ly) is the frame's (gx, gy) exactly, in any order of x; a NaN
    drawn on a log axis must stand for a frame value <= 0."""
    if lx.shape != gx.shape:
        return False
    lo, go = np.argsort(lx, kind="stable"), np.argsort(gx, kind="stable")
    lx, ly, gx, gy = lx[lo], ly[lo], gx[go], gy[go]
    hidden = np.isnan(ly)
    return (
        np.array_equal(lx, gx)
        and np.array_equal(ly[~hidden], gy[~hidden])
        and bool(np.all(gy[hidden] <= 0))
    )


def _shows(fig, frame, x, y, by):
    """Each group of ``frame`` (columns ``by``) is drawn as a line with exactly its numbers:
    the plot neither rescales nor drops nor invents data."""
    lines = _drawn(fig)
    for key, g in frame.groupby(list(by), sort=False):
        gx, gy = g[x].to_numpy(float), g[y].to_numpy(float)
        assert any(_same_curve(lx, ly, gx, gy) for lx, ly in lines), (key, y)


def test_plots_draw_the_frames_numbers(setup, sweeps):
    # Oracle: the frames themselves. Every curve of each figure is the frame's data, unchanged
    # (exact equality), and every figure is labelled (axes and legend).
    feats = [{"f_hz": 9.84, "label": "1st bending"}]
    avg = F.averaging_table(setup.vehicle, [300.0], 20.0)
    psd = "psd_m2_s4_per_hz"
    cmp = F.psd_flexible_vs_rigid(setup, "A", 300.0, f_band_hz=(1.0, 20.0))
    spd = F.psd_speeds(setup, "C", [270.0, 300.0], f_band_hz=(1.0, 20.0))
    pts = F.psd_points(setup, ["A", "E"], 300.0, f_band_hz=(1.0, 20.0))
    coh = F.coherence_curves(SPEC, 300.0, (0.5, 50.0), 50)
    roll = F.roll_psd_coherence(setup, "C", 300.0, (1.0, 20.0))
    pcoh = F.psd_coherence(setup, ["D", "F"], 300.0, (1.0, 20.0))
    r12 = F.select_sweeps(sweeps, ["A", "C"], ["flexible", "rigid"], ["partial"])
    r14 = F.select_sweeps(sweeps, ["F"], list(VARIANTS), ["partial"])
    r15 = F.select_sweeps(sweeps, ["D", "F"], ["flexible", "rigid"], list(F.COHERENCES))
    lay = F.layout(setup.vehicle, setup.points)
    cases = [
        (P.psd_comparison(cmp, feats), cmp, "f_hz", psd, ["body"]),
        (P.psd_speeds(spd, avg, feats), spd, "f_hz", psd, ["v_kmh"]),
        (P.psd_points(pts, feats), pts, "f_hz", psd, ["point"]),
        (P.coherence(coh), coh, "wavelength_m", "real_coherence", ["coherence"]),
        (P.roll_coherence(roll), roll, "f_hz", "psd_rad2_s4_per_hz", ["coherence"]),
        (P.psd_coherence(pcoh), pcoh, "f_hz", psd, ["point", "coherence"]),
        (PS.ride_vs_speed(r12, [298.8]), r12, "v_kmh", "index", ["body", "point"]),
        (PS.ride_variants(r14), r14, "v_kmh", "index", ["body"]),
        (PS.ride_coherence(r15), r15, "v_kmh", "index", ["body", "point", "coherence"]),
        (P.layout(lay), lay[lay.element == "point"], "x_m", "y_m", ["element"]),
    ]
    for fig, frame, x, y, by in cases:
        assert isinstance(fig, Figure)
        _shows(fig, frame, x, y, by)
        assert any(ax.get_xlabel() for ax in fig.axes), fig  # shared x axes label the bottom one
        assert any(ax.get_ylabel() for ax in fig.axes), fig
        # a legend on an axes or on the figure (one legend for all panels)
        assert fig.legends or any(ax.get_legend() is not None for ax in fig.axes), fig


def _table1_by_hand(n):
    # Eqs. 30-31 with Table 1 as printed (Av = 0.98e-8, Ac = 0.59e-8, 23.3e-3, 13.1e-2 cycle/m).
    o1, o2 = 23.3e-3, 13.1e-2
    sv = 0.98e-8 * o2**2 * (n**2 + o1**2) / (n**4 * (n**2 + o2**2))
    sc = 0.59e-8 * o2**2 / ((n**2 + o1**2) * (n**2 + o2**2))
    return sv, sc


_MIX = {  # (S_common, S_diff) from (Sv, Sc), Sec. 4.2 (Eqs. 25, 27)
    "correlated": lambda sv, sc: (sv + sc, 0.0 * sv),
    "uncorrelated": lambda sv, sc: ((sv + sc) / 2, (sv + sc) / 2),
    "partial": lambda sv, sc: (sv, sc),
}


def _rigid_body_on_a_rigid_base(v, f, v_m_s):
    """Closed form of a rigid car body on its four air springs over bogies that follow the rails
    (the stiff-primary, light-bogie vehicle of _rigid_base): per unit common input (both rails,
    with the wheelset delays) bounce and pitch, per unit difference input (right +1, left -1)
    roll. Bogie f/r = mean of its two wheelsets (stress-free), wheelset roll = input / bw;
    with k = ks + j w cs and the pitch arm lb = Lf - Lc = Lc - Lr:
      (4k - w^2 mc) zc = 2k (zbf + zbr),  (4k lb^2 - w^2 Jcy) th = 2k lb (zbr - zbf),
      (4k bs^2 - w^2 Jcx) phi = 2k bs^2 (phibf + phibr)."""
    w = 2 * np.pi * f
    x = np.asarray(v.wheelset_x)
    e = np.exp(-1j * w[:, None] * (x.max() - x)[None, :] / v_m_s)
    front, rear = (e[:, 0] + e[:, 1]) / 2, (e[:, 2] + e[:, 3]) / 2
    k = v.ks + 1j * w * v.cs
    lb = v.Lf - v.Lc
    zc = 2 * k * (front + rear) / (4 * k - w**2 * v.mc)
    th = 2 * k * lb * (rear - front) / (4 * k * lb**2 - w**2 * v.Jcy)
    phi = 2 * k * v.bs**2 * (front + rear) / v.bw / (4 * k * v.bs**2 - w**2 * v.Jcx)
    return zc, th, phi


#: Primary and contact springs this much stiffer, bogies and wheelsets this much lighter. The
#: closed form neglects terms of relative size about 3/STIFF (measured 3.2e-2, 3.2e-3, 3.1e-4 at
#: 1e2, 1e3, 1e4); stiffer still, the pole-residue evaluation used by the figures loses accuracy
#: (8e-5 at 1e4, a factor 26 at 1e6: the eigenvector matrix becomes ill-conditioned). rtol 1e-3,
#: and atol 1e-9 of the largest value: at the averaging anti-peaks (Eqs. 32-33) the PSD cancels
#: to ~1e-9 of its peak, where the errors of the cancelling wheelset terms exceed rtol.
STIFF = 1e4


def _close(got, expected):
    expected = np.asarray(expected)
    np.testing.assert_allclose(got, expected, rtol=1e-3, atol=1e-9 * expected.max())


@pytest.fixture(scope="module")
def rigid_base(vehicle, points):
    v = vehicle.with_(
        kp=vehicle.kp * STIFF,
        khz=vehicle.khz * STIFF,
        cp=0.0,
        mb=vehicle.mb / STIFF,
        mw=vehicle.mw / STIFF,
        Jby=vehicle.Jby / STIFF,
        Jbx=vehicle.Jbx / STIFF,
        Jwx=vehicle.Jwx / STIFF,
        plausibility=False,  # a limit study, outside the plausible ranges on purpose
    )
    return F.Setup(v, points, SPEC)


def _expected_psd(v, f, v_kmh, coherence, x=None, y=None):
    zc, th, phi = _rigid_body_on_a_rigid_base(v, f, v_kmh / 3.6)
    sv, sc = _table1_by_hand(f / (v_kmh / 3.6))
    s_common, s_diff = _MIX[coherence](sv, sc)
    w4 = (2 * np.pi * f) ** 4
    if x is None:  # roll of the cross-section (rad/s^2)^2/Hz
        return w4 * np.abs(phi) ** 2 * s_diff / (v_kmh / 3.6)
    vertical = zc - (x - v.Lc) * th
    return w4 * (np.abs(vertical) ** 2 * s_common + np.abs(y * phi) ** 2 * s_diff) / (v_kmh / 3.6)


def test_figure_psd_data_is_the_closed_form(rigid_base):
    # Oracle: the closed form above, independent of the model, the response and the track
    # modules; absolute values, so a factor anywhere (PSD, spectrum, units, speed) fails. The
    # vehicle with stiff primary springs and light bogies makes it exact up to O(1/STIFF): rtol
    # 1e-3 (see STIFF).
    v = rigid_base.vehicle
    d = F.psd_points(rigid_base, ["A", "F"], 300.0, f_band_hz=(0.5, 25.0), variant="rigid")
    assert set(d.columns) == {"body", "coherence", "point", "v_kmh", "f_hz", "psd_m2_s4_per_hz"}
    for name in ("A", "F"):
        g = d[d.point == name]
        p = rigid_base.points[name]
        _close(
            g.psd_m2_s4_per_hz, _expected_psd(v, g.f_hz.to_numpy(), 300.0, "partial", p.x_m, p.y_m)
        )
    roll = F.roll_psd_coherence(rigid_base, "C", 300.0, (0.5, 25.0), variant="rigid")
    expected = np.concatenate(
        [
            _expected_psd(v, g.f_hz.to_numpy(), 300.0, coh)
            for coh, g in roll.groupby("coherence", sort=False)
        ]
    )
    assert set(roll.coherence) == set(F.COHERENCES)
    assert np.all(expected[: roll.coherence.eq("correlated").sum()] == 0)  # no cross-level input
    _close(roll.psd_rad2_s4_per_hz, expected)


def test_psd_speeds_data_is_the_closed_form_at_each_speed(rigid_base):
    # Oracle: the same closed form at each speed (one frequency response serves both speeds;
    # the rows of one speed are in increasing frequency). rtol 1e-3 as above.
    v = rigid_base.vehicle
    d = F.psd_speeds(rigid_base, "D", [180.0, 300.0], f_band_hz=(1.0, 20.0), variant="rigid")
    assert sorted(set(d["v_kmh"])) == [180.0, 300.0] and not d.isna().any().any()
    p = rigid_base.points["D"]
    for v_kmh, g in d.groupby("v_kmh"):
        assert g["f_hz"].is_monotonic_increasing
        _close(
            g.psd_m2_s4_per_hz, _expected_psd(v, g.f_hz.to_numpy(), v_kmh, "partial", p.x_m, p.y_m)
        )

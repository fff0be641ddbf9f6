"""What the figures show (railride.replication.plots) and the marks drawn on them (railride.replication.figures).

Oracles: the vehicle's modes file and an independent call of railride.frf.modes (mode lines),
the plotted data themselves (computed peaks), the closed form of the rail coherence (Eqs. 25,
27, 30-31) and its square, railride.ride.DEFINITIONS (axis labels), and the claims table
data/targets/claims.csv (the paper's statements and values).
"""

from dataclasses import replace
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from railride import track as trk
from railride.frf import modes as frf_modes
from railride.model import build_model
from railride.replication import figures as F
from railride.replication import plots as P
from railride.replication import plots_speed as PS
from railride.ride import DEFINITIONS, speed_grid

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = pd.read_csv(ROOT / "data" / "targets" / "claims.csv", keep_default_na=False)
BAND = (1.0, 20.0)


@pytest.fixture(scope="module")
def setup(vehicle, points):
    return F.Setup(vehicle, points, trk.fra_class(6))


@pytest.fixture(scope="module")
def car_modes(vehicle):
    return F.car_body_modes(vehicle)


def _mode_lines_hz(fig: Figure) -> list[float]:
    """x of the vertical lines drawn in the mode colour on the figure's first axes."""
    ax = fig.axes[0]
    return sorted(
        float(line.get_xdata()[0])
        for line in ax.get_lines()
        if to_hex(line.get_color()) == to_hex(P.MODE_COLOUR)
    )


def test_car_body_modes_are_the_vehicles_modes_in_the_coupled_model(vehicle, car_modes):
    coupled = frf_modes(build_model(vehicle)).set_index("name")
    assert len(car_modes) == len(vehicle.modes)
    for _, m in car_modes.iterrows():
        given = [x for x in vehicle.modes if x.kind == m["kind"] and x.order == m["order"]]
        assert m["f_free_hz"] == given[0].f_hz  # the modes file, as given
        row = coupled.loc[f"car-body {m['name']}"]
        assert m["f_hz"] == row["f_damped_hz"] and m["zeta"] == row["zeta"]


def test_mode_lines_follow_another_vehicles_modes(vehicle, points):
    # another car: a softer first bending mode; its lines must move, none may stay at 9.84 Hz
    soft = replace(
        vehicle,
        modes=tuple(
            replace(m, f_hz=7.5) if m.kind == "bending" and m.order == 1 else m
            for m in vehicle.modes
        ),
    )
    other = F.Setup(soft, points, trk.fra_class(6))
    modes = F.car_body_modes(soft)
    b1 = modes.loc[(modes.kind == "bending") & (modes.order == 1)].iloc[0]
    assert b1["f_free_hz"] == 7.5 and abs(b1["f_hz"] - 7.5) < 0.5
    data = F.psd_points(other, ["A", "E"], 300.0, f_band_hz=BAND)
    with matplotlib.rc_context({"figure.dpi": 50}):
        fig = P.psd_points(data, modes)
    np.testing.assert_allclose(_mode_lines_hz(fig), sorted(modes["f_hz"]), rtol=0, atol=0)
    assert not any(abs(f - 9.84) < 0.2 for f in _mode_lines_hz(fig))


def test_fig03_marks_the_computed_peak_and_quotes_the_paper_apart(setup, car_modes):
    data = F.psd_flexible_vs_rigid(setup, "A", 300.0, f_band_hz=BAND)
    statements = F.paper_statements(CLAIMS, ["fig3_b1_peak_A", "fig3_no_b2_A"])
    fig = P.psd_comparison(data, car_modes, statements)
    flex = data[data.body == "flexible"]
    b1 = float(car_modes.loc[car_modes.name == "1st bending", "f_hz"].iloc[0])
    near = flex[(flex.f_hz >= 0.95 * b1) & (flex.f_hz <= 1.05 * b1)]
    f_peak = float(near.loc[near.psd_m2_s4_per_hz.idxmax(), "f_hz"])  # oracle: the data
    marks = [t for t in fig.axes[0].texts if t.get_text().startswith("computed peak")]
    assert len(marks) == 1  # 1st bending only: A is a node of the 2nd, off the torsion axis
    assert marks[0].xy[0] == f_peak and f"{f_peak:.2f} Hz" in marks[0].get_text()
    notes = " ".join(t.get_text() for t in fig.texts)
    for s in statements["statement"]:
        assert s in notes.replace("\n  ", " ")  # the paper's words, quoted as they are
    assert "9 Hz" not in " ".join(t.get_text() for t in fig.axes[0].texts)


def test_fig05_has_one_legend_and_the_modes_over_the_averaging_lines(setup, car_modes):
    data = F.psd_speeds(setup, "C", [270.0, 300.0], f_band_hz=BAND)
    avg = F.averaging_table(setup.vehicle, [270.0, 300.0], BAND[1])
    fig = P.psd_speeds(data, avg, car_modes)
    assert len(fig.legends) == 1 and all(ax.get_legend() is None for ax in fig.axes)
    for ax in fig.axes:
        lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 2]  # vertical marks
        mode_z = [
            ln.get_zorder() for ln in lines if to_hex(ln.get_color()) == to_hex(P.MODE_COLOUR)
        ]
        other_z = [
            ln.get_zorder() for ln in lines if to_hex(ln.get_color()) != to_hex(P.MODE_COLOUR)
        ]
        assert mode_z and other_z and min(mode_z) > max(other_z)


def test_fig06_points_are_open_rings_drawn_over_the_bogie_and_centre_of_mass(vehicle, points):
    fig = P.layout(F.layout(vehicle, points))
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    rings = lines["evaluation points"]
    assert rings.get_markerfacecolor() == "none"
    assert rings.get_zorder() > max(
        lines["bogie centre"].get_zorder(), lines["centre of mass $L_c$"].get_zorder()
    )


def test_fig09_plots_the_ratio_and_its_square_on_their_range():
    spec = trk.paper_table1()
    data = F.coherence_curves(spec, 300.0, (0.3, 100.0), 60)
    p = data[data.coherence == "partial"]
    sv, sc = spec.vertical(p.n_cyc_per_m.to_numpy()), spec.cross_level(p.n_cyc_per_m.to_numpy())
    np.testing.assert_allclose(
        p.magnitude_squared_coherence, ((sv - sc) / (sv + sc)) ** 2, rtol=1e-12
    )
    fig = P.coherence(data)
    lo, hi = fig.axes[0].get_ylim()
    assert -0.05 <= lo < 0 and 1.0 < hi <= 1.05  # data in 0..1, zero line visible
    by_wavelength = p.sort_values("wavelength_m")  # the left panel's abscissa
    ys = [ln.get_ydata() for ln in fig.axes[0].get_lines()]
    for col in ("real_coherence", "magnitude_squared_coherence"):
        assert any(np.array_equal(y, by_wavelength[col]) for y in ys), col
    assert "S_{rl}/S_{rr}" in " ".join(t.get_text() for t in fig.legends[0].get_texts())


def test_fig11_has_linear_and_log_panels(setup, car_modes):
    data = F.psd_coherence(setup, ["D", "F"], 300.0, BAND)
    fig = P.psd_coherence(data, car_modes)
    grid = [ax for ax in fig.axes if ax.get_subplotspec() is not None]
    assert [ax.get_yscale() for ax in grid] == ["linear", "log", "linear", "log"]


@pytest.fixture(scope="module")
def sweep(setup):
    speeds = speed_grid(80.0, 86.0, 3.0, [83.0])
    return F.ride_sweeps(
        setup, speeds, "wb_rms", variants=("flexible", "rigid"), coherences=("partial",)
    )


def test_ride_index_axis_names_its_definition(sweep):
    fig = PS.ride_vs_speed(F.select_sweeps(sweep, ["F"], ["flexible", "rigid"], ["partial"]))
    label = fig.axes[0].get_ylabel().replace("\n", " ")
    assert DEFINITIONS["wb_rms"].description in label


def test_fig13_marks_the_papers_values_from_the_claims_table(sweep):
    marks = [
        {"claim": "F_rigid_298", "point": "F", "body": "rigid", "v_kmh": 298.8},
        {"claim": "F_flexible_298", "point": "F", "body": "flexible", "v_kmh": 298.8},
    ]
    paper = F.paper_values(CLAIMS, marks)
    quoted = CLAIMS.set_index("id").loc[["F_rigid_298", "F_flexible_298"], "paper_value"]
    np.testing.assert_array_equal(paper["index"], quoted.astype(float))
    frame = F.select_sweeps(sweep, ["F"], ["flexible", "rigid"], ["partial"])
    fig = PS.ride_vs_speed(frame, [298.8], paper)
    diamonds = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "D"]
    assert sorted((ln.get_xdata()[0], ln.get_ydata()[0]) for ln in diamonds) == sorted(
        zip(paper["v_kmh"], paper["index"])
    )
    with pytest.raises(ValueError, match="F_nowhere"):
        F.paper_values(CLAIMS, [{**marks[0], "claim": "F_nowhere"}])

"""The figures' labels do not hide what they label (railride.replication.plots).

Oracles: geometry (a label's drawn extent against the display coordinates of every curve
vertex on its axes), the data themselves (an identically zero curve), the Okabe-Ito palette's
published hex values, and the claims table (every claim has a short statement).
"""

from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_hex
from matplotlib.text import Text

from railride import track as trk
from railride.replication import figures as F
from railride.replication import plots as P
from railride.replication import plots_speed as PS
from railride.ride import speed_grid
from railride.units import KMH_PER_M_S

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = pd.read_csv(ROOT / "data" / "targets" / "claims.csv", keep_default_na=False)
LABELS = pd.read_csv(ROOT / "data" / "targets" / "claim_labels.csv", keep_default_na=False)


@pytest.fixture(scope="module")
def setup(vehicle, points):
    return F.Setup(vehicle, points, trk.fra_class(6))


def _drawn(fig):
    """Draw ``fig`` on an Agg canvas (Figures built without pyplot have none)."""
    FigureCanvasAgg(fig).draw()
    return fig


def _covered_vertices(fig, ax, text) -> int:
    """How many curve vertices of ``ax`` lie inside the drawn extent of ``text``."""
    renderer = fig.canvas.get_renderer()  # an Agg canvas (_drawn)
    box = Text.get_window_extent(text, renderer)  # the words, not an annotation's arrow
    n = 0
    for line in ax.get_lines():
        xy = line.get_transform().transform(line.get_xydata())
        if len(xy) < 3:  # markers and mode lines: not curves
            continue
        inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0)
        n += int(np.count_nonzero(inside & (xy[:, 1] < box.y1)))
    return n


def test_fig04_zoom_peak_label_lies_off_the_curves(setup, vehicle):
    data = F.psd_flexible_vs_rigid(setup, "C", 300.0)
    modes = F.car_body_modes(vehicle)
    with matplotlib.rc_context({"figure.dpi": 60}):
        fig = P.psd_comparison(data, modes)
        _drawn(fig)
        zoom = [ax for ax in fig.axes[0].child_axes if "zoom" in ax.get_xlabel()]
        assert len(zoom) == 1
        marks = [t for t in zoom[0].texts if t.get_text().startswith("computed peak")]
        assert marks, "the torsion peak over the front bogie is marked in the zoom"
        for t in marks:
            assert _covered_vertices(fig, zoom[0], t) == 0


def test_fig13_paper_values_hide_no_curve(setup):
    # the pipeline's speed range (config ride.speeds: 25-110 m/s), on a coarser grid
    speeds = speed_grid(25.0, 110.0, 2.5, [298.8 / KMH_PER_M_S])
    sweep = F.ride_sweeps(setup, speeds, "wb_rms", variants=("flexible", "rigid"))
    frame = F.select_sweeps(sweep, ["B", "D", "F"], ["flexible", "rigid"], ["partial"])
    marks = [
        {"claim": "F_rigid_298", "point": "F", "body": "rigid", "v_kmh": 298.8},
        {"claim": "F_flexible_298", "point": "F", "body": "flexible", "v_kmh": 298.8},
    ]
    with matplotlib.rc_context({"figure.dpi": 60}):
        fig = PS.ride_vs_speed(frame, [298.8], F.paper_values(CLAIMS, marks))
        _drawn(fig)
        ax = fig.axes[0]
        quoted = [t for t in ax.texts if t.get_text().startswith("paper:")]
        assert len(quoted) == 2
        for t in quoted:
            assert t.get_bbox_patch() is None  # no opaque box over the curves
            assert _covered_vertices(fig, ax, t) == 0


def test_fig10_names_the_zero_curve(setup):
    data = F.roll_psd_coherence(setup, "C", 300.0)
    fig = P.roll_coherence(data)
    labels = fig.legends[0].get_texts()
    text = {t.get_text() for t in labels}
    assert "Completely correlated: zero (no roll input)" in text
    assert "Partially correlated" in text  # a non-zero curve keeps its plain name


def test_readings_scan_uses_okabe_ito_and_short_statements():
    assert (P.PASS_COLOUR, P.FAIL_COLOUR) == ("#0072B2", "#E69F00")  # Okabe-Ito blue, orange
    ids = ["fig4_b2_C", "F_rigid_298"]
    frame = pd.DataFrame(
        {
            "id": ids * 2,
            "claim_order": [0, 1] * 2,
            "role": ["check", "identification"] * 2,
            "rank": [1, 1, 2, 2],
            "pass": [True, False, False, True],
        }
    )
    short = dict(zip(LABELS["id"], LABELS["label"]))
    fig = PS.readings_scan(frame, short)
    ax = fig.axes[0]
    cmap = ax.get_images()[0].get_cmap()
    assert [to_hex(cmap(0.0)), to_hex(cmap(1.0))] == ["#e69f00", "#0072b2"]
    ticks = [t.get_text() for t in ax.get_yticklabels()]
    assert ticks == [f"{short['fig4_b2_C']} (fig4_b2_C)", f"{short['F_rigid_298']} (F_rigid_298) *"]


def test_every_claim_has_one_short_statement():
    assert list(LABELS["id"]) == list(CLAIMS["id"])  # same claims, same order
    assert all(0 < len(s) <= 50 for s in LABELS["label"])

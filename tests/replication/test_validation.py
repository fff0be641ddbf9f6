"""The claims machinery of railride.replication.claims: comparisons, the reports, the context protocol.

Oracles: hand-worked comparisons for judge; an HTML parser (html.parser) for the HTML table;
the claims table itself for the report's rows; and the speed and point each claim's statement
names (data/targets/claims.csv), evaluated directly with railride.ride, so that a claim
computed at the wrong speed or point fails here and not only against the paper's number."""

import math
import re
from html.parser import HTMLParser

import numpy as np
import pandas as pd
import pytest

from railride import track
from railride.model import build_model
from railride.replication.claims import judge, load_claims
from railride.replication.context import BODIES, Context
from railride.replication.measures import METHODS
from railride.replication.report import render_html, render_markdown
from railride.ride import PAPER_DEFINITION, ride_grid, ride_sweep


@pytest.mark.parametrize(
    "value, ref, op, tol, ok, err",
    [
        (1.04, (1.0,), "rel", 0.05, True, 0.04),
        (1.06, (1.0,), "rel", 0.05, False, 0.06),
        ([2.381, 7.143], (2.38, 7.14), "abs", 0.005, True, 0.003),
        ([2.381], (2.38, 7.14), "abs", 0.005, False, math.inf),  # a value missing
        ([1.2, 1.1], (1.1,), "ge", 0.0, True, 0.0),  # one threshold for every value
        ([1.2, 1.0], (1.1,), "ge", 0.0, False, 0.1),
        (0.9, (1.0,), "le", 0.0, True, -0.1),
        (float("nan"), (1.0,), "le", 0.0, False, math.inf),  # NaN never passes
    ],
)
def test_judge(value, ref, op, tol, ok, err):
    got_ok, got_err = judge(value, ref, op, tol)
    assert got_ok is ok
    assert got_err == pytest.approx(err, abs=1e-12) or (math.isinf(err) and math.isinf(got_err))


def test_judge_refuses_an_unknown_op():
    with pytest.raises(ValueError, match="op = 'lt'"):
        judge(1.0, (1.0,), "lt", 0.0)


def _frame():
    claims = load_claims().head(4)
    rows = []
    for k, (_, r) in enumerate(claims.iterrows()):
        rows.append(
            {
                **{c: r[c] for c in ("id", "section", "statement", "quantity", "paper_value")},
                **{c: r[c] for c in ("op", "tolerance", "role", "verdict", "explanation")},
                "our_value": "1|2",
                "status": "pass" if k % 2 else "fail",
                "default_value": "3",
                "default_status": "pass",
            }
        )
    return pd.DataFrame(rows)


class _Cells(HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows, self._row, self._cell = [], None, None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self._row.append(self._cell)
            self._cell = None
        elif tag == "tr":
            self.rows.append(self._row)

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def test_reports_show_the_quantity_and_both_scores():
    frame = _frame()
    md = render_markdown(frame, "## extra\n", "a label")
    assert "| quantity |" in md and "1\\|2" in md and md.rstrip().endswith("## extra")
    assert "a label" in md and "identification" in md
    parser = _Cells()
    parser.feed(render_html(frame, "a label"))
    header, *body = parser.rows
    assert "quantity" in header and "status (default)" in header
    assert len(body) == len(frame)
    q = header.index("quantity")
    assert [r[q] for r in body] == list(frame["quantity"])
    assert body[0][header.index("ours (pipeline inputs)")] == "1|2"


def test_context_refuses_unknown_bodies_and_quantities():
    ctx = Context()
    with pytest.raises(ValueError, match="body = 'stiff'"):
        ctx.sweep("stiff")
    with pytest.raises(ValueError, match="quantity = 'yaw'"):
        ctx.psd("rigid", quantity="yaw")
    with pytest.raises(ValueError, match="coherence = 'some'"):
        ctx.psd("rigid", "some")
    assert set(BODIES) >= {"flexible", "rigid", "rigid_no_roll", "bending_only"}


def _stated_speed_m_s(claim_id: str) -> float:
    statement = load_claims().set_index("id").loc[claim_id, "statement"]
    return float(re.search(r"(\d+(?:\.\d+)?) km/h", statement).group(1)) / 3.6


def test_worst_speed_claims_are_evaluated_at_the_stated_speed(vehicle, points):
    # The F and E claims at "298.8 km/h" against ride_sweep at 298.8/3.6 m/s, on a Context
    # whose speed grid brackets it (80, 83, 86 m/s): the method must pick the stated speed, not
    # a neighbour (3 m/s away the indices differ by ~3 %). Same grid and quadrature: rtol 1e-12.
    v_stated = _stated_speed_m_s("F_rigid_298")
    assert v_stated == pytest.approx(83.0, rel=1e-12)
    assert _stated_speed_m_s("E_ratio_298") == v_stated
    ctx = Context(speeds_m_s=np.array([80.0, v_stated, 86.0]))
    ref = {}
    for body, model in (("rigid", build_model(vehicle, 0, 0)), ("flexible", build_model(vehicle))):
        grid = ride_grid(model, 0.1, 100.0, v_min_m_s=80.0)
        sweep = ride_sweep(
            model,
            grid,
            {k: points[k] for k in "EF"},
            track.fra_class(6),
            [v_stated],
            "partial",
            PAPER_DEFINITION,
        )
        ref[body] = sweep.set_index("point")["index"]
    assert METHODS["F_rigid_worst"](ctx) == pytest.approx(ref["rigid"]["F"], rel=1e-12)
    assert METHODS["F_flexible_worst"](ctx) == pytest.approx(ref["flexible"]["F"], rel=1e-12)
    e_ratio = ref["flexible"]["E"] / ref["rigid"]["E"]
    assert METHODS["E_ratio_worst"](ctx) == pytest.approx(e_ratio, rel=1e-12)


def test_the_configured_modes_file_is_used(tmp_path, monkeypatch):
    # Oracle: the mode table itself. A modes file with another name and another first bending
    # frequency must reach the claims' vehicle (it was silently replaced by <stem>_modes.csv).
    from railride.datafiles import data_path
    from railride.replication import claims as CL

    table = pd.read_csv(data_path("vehicles/shinkansen100_modes.csv"))
    table.loc[(table["kind"] == "bending") & (table["order"] == 1), "f_hz"] = 9.22
    other = tmp_path / "my_modes.csv"
    table.to_csv(other, index=False)
    assert Context(modes_csv=other).vehicle.modes_of("bending")[0].f_hz == 9.22
    built = []
    monkeypatch.setattr(CL, "Context", lambda **kw: built.append(Context(**kw)) or built[-1])
    claims = load_claims()
    one = tmp_path / "claims.csv"
    claims[claims["id"] == "avg_bogie_300"].to_csv(one, index=False)
    CL.evaluate_claims({"modes": str(other)}, claims_csv=one)
    assert built[0].vehicle.modes_of("bending")[0].f_hz == 9.22

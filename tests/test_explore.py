"""The interactive explorer (railride.explore): its engine, and the app in a real browser.

Oracles: the library's own sweep, ``ride_sweep`` on the design's own ``ride_grid`` (an
independent path: new grid, new kernel, one design at a time) to 1e-9 relative, the order-8
grids' convergence level being ~1e-11 (benchmarks/README.md); ``load_vehicle`` for exported
files (exact round trip); ``with_overrides`` for the messages of refused values (the CLI's
``--set`` check); docs/conventions.md for column names.

The browser tests drive Debian's ``chromium`` with Playwright (requirements-dev.txt); on a
machine without a Chromium they are skipped with that reason. One server and one browser serve
the whole module.
"""

from __future__ import annotations

import functools
import html
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from railride import track as trk
from railride.explore.engine import (
    RESOLUTION_LIMIT,
    SPEEDS_M_S,
    Explorer,
    curves_table,
    mode_line_labels,
    modes_table,
    psd_table,
    resolution_ratio,
    short_message,
    vehicle_table,
)
from railride.explore.testing import JS_MODEL, JS_READY, ExplorerServer, find_chromium
from railride.frf import PoleResidue
from railride.model import build_model
from railride.parameters import FloorPoint, ParameterError, load_vehicle, with_overrides
from railride.ride import DEFINITIONS, PAPER_DEFINITION, ride_grid, ride_sweep
from railride.units import KMH_PER_M_S

ROOT = Path(__file__).resolve().parents[1]
VEHICLE_CSV = ROOT / "data" / "vehicles" / "shinkansen100.csv"
RTOL = 1e-9


def reference(vehicle, point, coherence, spectrum="fra6", rigid=False, definition=PAPER_DEFINITION):
    """Ride index of one design by the library's sweep on the design's own grid."""
    model = build_model(vehicle, 0, 0) if rigid else build_model(vehicle)
    grid = ride_grid(model, v_min_m_s=float(SPEEDS_M_S.min()))
    sweep = ride_sweep(
        model,
        grid,
        {point.name: point},
        trk.by_name(spectrum),
        SPEEDS_M_S,
        coherence,
        definition,
    )
    return sweep["index"].to_numpy()


def rel_err(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) / np.asarray(b) - 1.0)))


@pytest.fixture(scope="module")
def explorer(vehicle, points):
    return Explorer(vehicle, points)


# ---------------------------------------------------------------------------- engine
def test_import_stays_light():
    code = (
        "import sys, railride, railride.explore, railride.cli; "
        "print(sorted(m for m in ('bokeh', 'playwright', 'tornado') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_resolution_ratio_fresh_and_moved(flexible, vehicle):
    grid = ride_grid(flexible, v_min_m_s=25.0)
    own = resolution_ratio(grid, PoleResidue.from_model(flexible).poles)
    assert own <= 1.5  # the grid built for these poles: panels ~ max(gamma/4, distance)
    moved = build_model(with_overrides(vehicle, {"bending2.f_hz": 15.3}))
    assert resolution_ratio(grid, PoleResidue.from_model(moved).poles) > RESOLUTION_LIMIT


def test_fast_path_and_rebuild_match_ride_sweep(explorer, vehicle, points):
    explorer.evaluate({}, points["F"])
    fast = explorer.evaluate({"ks": 1.5e6, "cp": 5e4}, points["F"])
    assert fast.rebuilt == 0  # a suspension change keeps the flexible modes in their zones
    moved = explorer.evaluate({"bending2.f_hz": 15.5}, points["F"])
    assert moved.rebuilt >= 1  # the second bending left its refined zone: a new grid
    for res in (fast, moved):
        for body in ("flexible", "rigid"):
            for coh in trk.COHERENCE_MODELS:
                ref = reference(res.vehicle, points["F"], coh, rigid=body == "rigid")
                assert rel_err(res.index(body, coh), ref) < RTOL, (res.overrides, body, coh)


def test_refused_design_keeps_the_cache(explorer, vehicle, points):
    before = explorer.slots
    with pytest.raises(ParameterError) as err:
        explorer.evaluate({"ks": "-1"}, points["A"])
    with pytest.raises(ParameterError) as cli:
        with_overrides(vehicle, {"ks": "-1"})  # what `--set ks=-1` reports
    assert str(err.value) == str(cli.value)
    assert explorer.slots == before
    with pytest.raises(ParameterError, match="0 <= x <= 24.5 m"):
        explorer.custom_point("30", "0")


def test_exported_design_loads_back(tmp_path, vehicle):
    design = with_overrides(vehicle, {"ks": 1.234567891e6, "bending1.zeta": 0.0137})
    path = tmp_path / "design.csv"
    vehicle_table(design, vehicle).to_csv(path, index=False)
    modes_table(design, vehicle).to_csv(tmp_path / "design_modes.csv", index=False)
    loaded = load_vehicle(path)
    for name in vehicle_table(design).symbol:
        assert getattr(loaded, name) == getattr(design, name), name
    assert sorted(loaded.modes, key=lambda m: m.name) == sorted(design.modes, key=lambda m: m.name)


def test_tables_use_the_conventions(explorer, points):
    text = (ROOT / "docs" / "conventions.md").read_text()
    known = set(re.findall(r"^\| `([^|]*)` \|", text, flags=re.MULTILINE))
    known = {c.strip() for k in known for c in k.replace("`", "").split(",")}
    res = explorer.evaluate({}, points["A"])
    for table in (
        curves_table({"file": res}, "partial"),
        psd_table({"file": res}, 83.0, "partial"),
    ):
        assert set(table.columns) <= known, set(table.columns) - known


def test_psd_export_follows_the_chosen_coherence_model(explorer, vehicle, points):
    # The class of bug: an export that ignores one of the page's choices (a mutant whose PSD
    # export always used one coherence model survived). Oracle: railride.response.output_psd
    # of the flexible car's frequency response at point A, computed here without the
    # explorer, for each coherence model; the three models differ by O(1) at the low
    # frequencies, far above the 1e-9 allowed for the two evaluation orders' round-off.
    from railride.response import output_psd, wheel_transfer

    res = explorer.evaluate({}, points["A"])
    model = build_model(vehicle)
    a = points["A"]
    exported = {}
    for coh in trk.COHERENCE_MODELS:
        table = psd_table({"file": res}, 83.0, coh)
        part = table[table["body"] == "flexible"]
        f = part["f_hz"].to_numpy()
        wt = wheel_transfer(model, f, {"A": model.body_vector(a.x_m, a.y_m)})
        ref = output_psd(wt, trk.by_name(res.spectrum), 83.0, coh)[:, 0]
        np.testing.assert_allclose(part["psd_m2_s4_per_hz"].to_numpy(), ref, rtol=1e-9)
        assert set(part["coherence"]) == {coh}
        exported[coh] = part["psd_m2_s4_per_hz"].to_numpy()
    assert np.max(np.abs(exported["correlated"] / exported["uncorrelated"] - 1)) > 0.1


def test_a_design_change_reaches_the_page_in_one_bundle(explorer):
    """Bokeh sends every changed property as a message of its own, and the page repaints
    between them (benchmarks/README.md): a ks change must change the bundle (all plot and
    table data) and the ks text box only, and the bundle must carry only what changed."""
    from bokeh.document import Document

    from railride.explore.app import ExplorerApp

    doc = Document()
    app = ExplorerApp(doc, explorer)
    events = []
    app.controls["ks"].slider.value = 1.3e6  # as the page has set it (no callback on value)
    doc.on_change(lambda event: events.append(event))
    app.controls["ks"]._on_slider("value_throttled", None, 1.3e6)  # the release
    changed = sorted({(e.model.name, getattr(e, "attr", "")) for e in events})
    assert changed == [("bundle", "data"), ("text_ks", "value")], changed
    meta = json.loads(app.bundle.data["meta"][0])
    sent = {(name, col) for name, cols in meta["sources"].items() for col in cols}
    # the file design's curves and the speeds do not change with ks
    assert not {n for n, _ in sent if "file" in n}, sent
    assert ("ride_current_flexible", "index") in sent
    assert ("ride_current_flexible", "v_kmh") not in sent
    index = app.result.index("flexible", app.coherence)
    c = meta["sources"]["ride_current_flexible"]["index"]
    np.testing.assert_array_equal(app.bundle.data["values"][0][c["o"] : c["o"] + c["n"]], index)


def test_a_served_design_change_sends_the_ride_curves_first(explorer):
    """A served page (``views_later``) gets a design change in two bundles: the ride curves at
    once, the other views and the state from the document's next tick (the page repaints the
    ride plot meanwhile); the two together carry what the single bundle carries."""
    from bokeh.document import Document

    from railride.explore.app import ExplorerApp

    bundles = {}
    for later in (False, True):
        doc = Document()
        app = ExplorerApp(doc, explorer, views_later=later)
        sent: list = []

        def record(attr, old, new, sent=sent):
            sent.append(json.loads(new["meta"][0]))

        app.bundle.on_change("data", record)
        app.controls["ks"].slider.value = 1.31e6
        app.controls["ks"]._on_slider("value_throttled", None, 1.31e6)
        ticks = list(doc.session_callbacks)
        assert later or (len(sent) == 1 and not ticks)
        if later:
            assert len(sent) == 1 and len(ticks) == 1
            assert "state" not in sent[0]["props"] and "floor_map" not in sent[0]["sources"]
            assert "ride_current_flexible" in sent[0]["sources"]
            ticks[0].callback()
        assert "state" in sent[-1]["props"] and "floor_map" in sent[-1]["sources"]
        bundles[later] = (
            {(s, c) for m in sent for s, cols in m["sources"].items() for c in cols},
            {k for m in sent for k in m["props"]},
            app.result.index("flexible", app.coherence),
        )
    assert bundles[True][:2] == bundles[False][:2]
    np.testing.assert_array_equal(bundles[True][2], bundles[False][2])
    # a value refused before the second bundle left: the state it brings keeps the message
    app.controls["ks"]._on_slider("value_throttled", None, 1.32e6)
    app.controls["ks"]._on_text("value", None, "-5")
    refused = json.loads(app._sent_props["state"])["error"]
    assert refused and "ks" in refused
    for cb in list(doc.session_callbacks):
        doc.remove_next_tick_callback(cb)
        cb.callback()
    assert json.loads(app._sent_props["state"])["error"] == refused
    assert app.overrides["ks"] == 1.32e6


def test_websocket_frames_leave_without_nagles_delay(monkeypatch):
    """Tornado leaves Nagle's algorithm on for WebSockets: a Bokeh message's later frames then
    wait for the browser's delayed acknowledgement (40 ms). The server turns it off on every
    connection before Bokeh's ``open`` runs, and patches Bokeh once however often asked."""
    from bokeh.server.views.ws import WSHandler

    from railride.explore import server

    calls = []

    class Handler:
        def set_nodelay(self, value):
            calls.append(("nodelay", value))

    def bokeh_open(self, *args):
        calls.append(("open", args))

    # bokeh's own open stood in for by a recorder, decorated as bokeh's is (web.authenticated)
    monkeypatch.setattr(WSHandler, "open", functools.wraps(bokeh_open)(bokeh_open))
    server.no_nagle()
    server.no_nagle()
    WSHandler.open(Handler(), "token")
    assert calls == [("nodelay", True), ("open", ("token",))]


def test_startup_objects_are_left_out_of_later_collections():
    """A full collection walks every tracked object: the server's ~160,000 from start-up made
    it a 60-100 ms pause. Frozen, they are not walked (the permanent generation counts them),
    and what is made afterwards still is."""
    import gc

    from railride.explore import server

    try:
        frozen = server.freeze_startup_objects()
        assert frozen == gc.get_freeze_count() > 10_000  # this process imported bokeh, pandas
        later = [[] for _ in range(100)]
        tracked = gc.get_objects()
        assert len(tracked) < frozen  # the frozen ones are not among those walked
        assert any(x is later[0] for x in tracked)
    finally:
        gc.unfreeze()


def test_mode_line_labels_share_one_label_per_cluster():
    # four bogie modes within 0.2 Hz near 8 Hz, the 1st bending alone at 10.2 Hz
    f = np.array([8.0, 8.1, 8.16, 8.16, 10.18])
    names = ["bogie bounce [++]", "bogie bounce [+-]", "bogie pitch [++]", "bogie pitch [-+]"]
    labels = mode_line_labels(f, [4, 5, 6, 7, 8], [*names, "car-body 1st bending"])
    assert labels == ["4-7: bogie bounce, bogie pitch", "", "", "", "8: car-body 1st bending"]


def test_short_message_leaves_out_the_folder_only():
    source = "/some/where/data/car.csv with overrides"
    message = "/some/where/data/car.csv with overrides: override 'ks' = -1: expected > 0"
    assert (
        short_message(message, source) == "car.csv with overrides: override 'ks' = -1: expected > 0"
    )
    assert short_message("no path here", "car.csv") == "no path here"


# ---------------------------------------------------------------------------- browser
@pytest.fixture(scope="module")
def page(tmp_path_factory):
    pytest.importorskip("playwright.sync_api", reason="Playwright not installed")
    executable = find_chromium()
    if executable is None:
        pytest.skip(
            "no Chromium browser on this machine (apt-get install chromium, or set "
            "RAILRIDE_CHROMIUM); the explorer's browser tests need one"
        )
    from playwright.sync_api import sync_playwright

    from railride.explore.testing import launch_chromium

    with ExplorerServer(VEHICLE_CSV) as server, sync_playwright() as pw:
        browser = launch_chromium(pw, executable)
        pg = browser.new_page(viewport={"width": 1180, "height": 1000}, accept_downloads=True)
        pg.set_default_timeout(600_000)  # a hang guard only: actions take ~1 s quiet
        pg.goto(server.url)
        pg.wait_for_function(JS_READY)
        yield pg
        browser.close()


def js(page, body: str, arg=None):
    return page.evaluate("(arg) => { " + JS_MODEL + body + " }", arg)


def state(page) -> dict:
    return json.loads(js(page, "return model('state').data.json[0];"))


def wait_state(page, condition: str) -> dict:
    """Wait until the page's state JSON ``s`` satisfies a JavaScript condition."""
    page.wait_for_function(
        "() => { "
        + JS_MODEL
        + "const s = JSON.parse(model('state').data.json[0]); return "
        + condition
        + "; }"
    )
    return state(page)


def column(page, name: str, col: str) -> np.ndarray:
    return np.array(js(page, "return Array.from(model(arg[0]).data[arg[1]]);", [name, col]))


def element(page, name: str, attr: str):
    """A DOM element of a named widget's view (Bokeh widgets keep theirs in a shadow root)."""
    return page.evaluate_handle(
        "(arg) => { " + JS_MODEL + "return view(arg[0])[arg[1]]; }", [name, attr]
    ).as_element()


def test_slider_and_dropdown_give_ride_sweep(page, vehicle, points):
    ks0 = js(page, "return model('slider_ks').value;")
    step = js(page, "return model('slider_ks').step;")
    rev = state(page)["revision"]
    handle = page.evaluate_handle(
        "() => { "
        + JS_MODEL
        + "return view('slider_ks').slider_el.querySelector('.noUi-handle'); }"
    ).as_element()
    handle.focus()
    page.keyboard.press("ArrowRight")  # one step of the slider, as a user would
    s = wait_state(page, f"s.revision > {rev} && s.overrides.ks !== undefined")
    ks = s["overrides"]["ks"]
    assert ks == pytest.approx(ks0 + step, rel=1e-12)
    element(page, "point", "input_el").select_option("F")
    wait_state(page, "s.point[0] == 'F'")
    # the x and y controls name F's own position, not the first point's
    for key, value in (("x_m", points["F"].x_m), ("y_m", points["F"].y_m)):
        title = js(page, f"return model('slider_{key}').title;")
        assert title.endswith(f"(point F {value:.6g})"), title
    element(page, "coherence", "input_el").select_option("uncorrelated")
    s = wait_state(page, "s.coherence == 'uncorrelated'")
    assert s["error"] is None and s["overrides"] == {"ks": ks}
    design = with_overrides(vehicle, {"ks": ks})
    v_kmh = column(page, "ride_current_flexible", "v_kmh")
    np.testing.assert_allclose(v_kmh, SPEEDS_M_S * 3.6, rtol=1e-15)
    for scenario, vehicle_ in (("current", design), ("file", vehicle)):
        for body in ("flexible", "rigid"):
            shown = column(page, f"ride_{scenario}_{body}", "index")
            ref = reference(vehicle_, points["F"], "uncorrelated", rigid=body == "rigid")
            assert rel_err(shown, ref) < RTOL, (scenario, body)
    assert js(page, "return view('text_ks').input_el.value;") == f"{ks:.6g}"
    # the comfort table at 298.8 km/h (on the speed grid): its a_Wb is the plotted index there,
    # and the table shows it (bokeh's table view does not redraw by itself on new values)
    a_wb = js(page, "return model('comfort').data.a_wb[0];")  # current flexible
    i = int(np.argmin(np.abs(v_kmh - 298.8)))
    assert a_wb == pytest.approx(column(page, "ride_current_flexible", "index")[i], rel=1e-9)
    assert f"{a_wb:.3f}" in js(page, "return view('comfort_table').shadow_el.textContent;")


def test_the_page_changes_to_bokehs_repaint_are_in_place(page):
    """The page's two changes to bokeh's repaint (``BUNDLE_JS``): both in place (a bokeh that
    moved the code fails here, not silently); a style sheet rewritten with new text changes,
    with the same text stays the same element content; and bokeh's lookup of ``--bk-*`` CSS
    variables, replaced by '' (what it returns when none is set), has nothing to find: no style
    sheet of the page or of a shadow root (Bokeh's views keep theirs there) sets one."""
    assert js(page, "return window.__railride_patches;") == {
        "style_sheets": True,
        "css_variables": True,
        "held_keys": True,
    }
    sheet = js(
        page,
        """
const s = new (Bokeh.require(['core', 'dom'].join('/')).InlineStyleSheet)(':host { top: 1px; }');
const node = s.el.firstChild;
s.replace(':host { top: 1px; }');
const same = s.el.firstChild === node;
s.replace(':host { top: 2px; }');
return [same, s.el.textContent];
""",
    )
    assert sheet == [True, ":host { top: 2px; }"]
    found = js(
        page,
        r"""
const out = [];
const sheets = (root) => [...(root.styleSheets || []), ...(root.adoptedStyleSheets || [])];
const roots = [document, ...[...document.querySelectorAll('*')].filter((e) => e.shadowRoot)
  .map((e) => e.shadowRoot)];
for (let i = 0; i < roots.length; i++) {
  for (const e of roots[i].querySelectorAll('*')) {
    if (e.shadowRoot && !roots.includes(e.shadowRoot)) { roots.push(e.shadowRoot); }
    const inline = e.getAttribute('style') || '';
    if (inline.includes('--bk-')) { out.push(inline); }
  }
  for (const sheet of sheets(roots[i])) {
    for (const rule of sheet.cssRules) {
      if (/--bk-[a-z-]+\s*:/.test(rule.cssText)) { out.push(rule.cssText); }
    }
  }
}
return [roots.length, out];
""",
    )
    assert found[0] > 10 and found[1] == []  # Bokeh's views were searched; none sets one


def test_sliders_are_not_compositor_layers(page):
    """noUiSlider makes each slider's bar and handle a compositor layer (``will-change:
    transform``, ``backface-visibility: hidden``): 29 of the page's 46, all re-layerized in
    every frame. The sliders' style sheet turns both off, on every slider of the page."""
    styles = js(
        page,
        r"""
const out = [];
const roots = [document, ...[...document.querySelectorAll('*')].filter((e) => e.shadowRoot)
  .map((e) => e.shadowRoot)];
for (let i = 0; i < roots.length; i++) {
  for (const e of roots[i].querySelectorAll('*')) {
    if (e.shadowRoot && !roots.includes(e.shadowRoot)) { roots.push(e.shadowRoot); }
  }
  for (const e of roots[i].querySelectorAll('.noUi-origin, .noUi-connect, .noUi-handle')) {
    const c = getComputedStyle(e);
    out.push([c.willChange, c.backfaceVisibility]);
  }
}
return [roots.filter((r) => r.querySelector && r.querySelector('.noUi-target')).length, out];
""",
    )
    sliders, found = styles
    assert sliders >= 10  # ks, cs, kp, cp, the modes, x, y, the PSD's speed, the speed range
    assert len(found) >= 3 * sliders
    assert {tuple(x) for x in found} == {("auto", "visible")}


def test_a_held_key_is_sent_as_its_latest_value(page, vehicle, points):
    """A held key repeats faster than the server evaluates designs: while one release is being
    evaluated the page keeps only each slider's latest. Ten key presses in one task of the page
    (none can be answered in between) are two evaluations, the first press and the last value,
    and the page then shows that design (ride_sweep's)."""
    ks0 = js(page, "return model('slider_ks').value;")
    step = js(page, "return model('slider_ks').step;")
    rev = state(page)["revision"]
    waited = js(
        page,
        """
const handle = view('slider_ks').slider_el.querySelector('.noUi-handle');
const w0 = window.__railride_gate.waited;
for (let i = 0; i < 10; i++) {
  handle.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
}
return window.__railride_gate.waited - w0;
""",
    )
    assert waited == 9  # the first press went to the server, the other nine waited
    s = wait_state(page, f"s.revision >= {rev + 2} && s.overrides.ks !== undefined")
    page.wait_for_timeout(300)  # nothing else follows
    s = state(page)
    assert s["revision"] == rev + 2 and s["error"] is None
    assert s["overrides"]["ks"] == pytest.approx(ks0 + 10 * step, rel=1e-12)
    assert js(page, "return model('slider_ks').value;") == pytest.approx(s["overrides"]["ks"])
    assert s["ride_view"] == "index"
    design = with_overrides(vehicle, s["overrides"])
    point = FloorPoint(*s["point"])
    ref = reference(design, point, s["coherence"], s["spectrum"], definition=s["definition"])
    assert rel_err(column(page, "ride_current_flexible", "index"), ref) < RTOL


def test_bad_value_is_refused_and_changes_nothing(page, vehicle):
    before = state(page)
    names = [
        f"{k}_{s}_{b}"
        for k in ("ride", "psd")
        for s in ("file", "current")
        for b in ("flexible", "rigid")
    ]
    data = {n: column(page, n, "index" if n.startswith("ride") else "psd") for n in names}
    text_before = js(page, "return view('text_ks').input_el.value;")
    box = element(page, "text_ks", "input_el")
    box.fill("-1")
    box.press("Enter")
    s = wait_state(page, f"s.revision > {before['revision']} && s.error !== null")
    with pytest.raises(ParameterError) as cli:
        with_overrides(vehicle, {**before["overrides"], "ks": "-1"})
    assert s["error"] == str(cli.value)
    # the message stands under the refused input, without the vehicle file's folder
    shown = page.evaluate(
        "() => { " + JS_MODEL + "return view('error_ks').el.shadowRoot.textContent; }"
    )
    assert short_message(str(cli.value), vehicle.source) in html.unescape(shown)
    assert str(Path(vehicle.source).parent) not in html.unescape(shown)
    assert s["overrides"] == before["overrides"]
    for n in names:
        after = column(page, n, "index" if n.startswith("ride") else "psd")
        np.testing.assert_array_equal(after, data[n], err_msg=n)
    assert js(page, "return model('slider_ks').value;") == before["overrides"]["ks"]
    page.wait_for_function(
        "(t) => { " + JS_MODEL + "return view('text_ks').input_el.value == t; }", arg=text_before
    )


def test_the_address_reopens_the_same_design(page, vehicle, points):
    base = page.url.split("?")[0]
    other = page.context.browser.new_page(viewport={"width": 1180, "height": 1000})
    try:
        other.goto(base + "?ks=1300000&point=F&coherence=uncorrelated&v_kmh=250")
        other.wait_for_function(JS_READY)
        s = state(other)
        assert s["error"] is None, s["error"]
        assert s["overrides"] == {"ks": 1.3e6} and s["point"][0] == "F"
        assert (s["coherence"], s["v_kmh"]) == ("uncorrelated", 250.0)
        ref = reference(with_overrides(vehicle, {"ks": 1.3e6}), points["F"], "uncorrelated")
        assert rel_err(column(other, "ride_current_flexible", "index"), ref) < RTOL
        assert js(other, "return model('slider_ks').value;") == 1.3e6
        # the page keeps its committed state in its address
        other.wait_for_function("() => location.search.includes('ks=1300000')")
        query = dict(pair.split("=") for pair in other.evaluate("location.search")[1:].split("&"))
        assert query["point"] == "F" and query["coherence"] == "uncorrelated"
        # the flexible/rigid view: each body's index over the rigid body's, on the same page
        element(other, "ride_view", "input_el").select_option(label="flexible / rigid")
        wait_state(other, "s.ride_view == 'ratio'")
        rigid = reference(
            with_overrides(vehicle, {"ks": 1.3e6}), points["F"], "uncorrelated", rigid=True
        )
        ratio = column(other, "ride_current_flexible", "index")
        assert rel_err(ratio, ref / rigid) < 2 * RTOL  # two indices, each to RTOL
        np.testing.assert_array_equal(column(other, "ride_current_rigid", "index"), 1.0)
        other.wait_for_function("() => location.search.includes('ride_view=ratio')")
        # a refused parameter in the address: the file's design, and the message says why
        other.goto(base + "?ks=-1")
        other.wait_for_function(JS_READY)
        s = state(other)
        assert s["overrides"] == {} and "ks" in s["error"]
    finally:
        other.close()


def test_views_out_of_sight_get_the_change_when_they_come_into_sight(page):
    """The PSD plot and the modes table below a 1000 px window's fold are updated when
    scrolled into view (the page's repaint is then ~30 ms shorter); oracle: a page of the same
    server tall enough to show them, given the same design (the same cached grid: equal)."""
    tall = page.context.browser.new_page(viewport={"width": 1180, "height": 2200})
    try:
        page.wait_for_timeout(400)  # the address written (250 ms after the last change)
        tall.goto(page.url)  # the same state as the page's
        tall.wait_for_function(JS_READY)
        page.evaluate("window.scrollTo(0, 0)")
        page.wait_for_timeout(100)  # the visibility of the views observed
        psd0 = column(page, "psd_current_flexible", "psd")
        modes0 = column(page, "modes", "f_undamped_hz")
        for pg in (page, tall):
            rev = state(pg)["revision"]
            js(pg, "model('slider_ks').setv({value: 1.21e6, value_throttled: 1.21e6});")
            wait_state(pg, f"s.revision > {rev} && s.overrides.ks == 1.21e6")
        mine, theirs = state(page), state(tall)
        for key in ("overrides", "point", "spectrum", "coherence", "v_kmh", "definition"):
            assert mine[key] == theirs[key], key
        expected = {
            (name, col): column(tall, name, col)
            for name, col in (("psd_current_flexible", "psd"), ("modes", "f_undamped_hz"))
        }
        assert not np.array_equal(expected["modes", "f_undamped_hz"], modes0)
        np.testing.assert_array_equal(column(page, "psd_current_flexible", "psd"), psd0)
        np.testing.assert_array_equal(column(page, "modes", "f_undamped_hz"), modes0)
        js(page, "view('psd_plot').el.scrollIntoView();")
        new = expected["psd_current_flexible", "psd"]
        k = int(np.argmax(np.abs(new - psd0)))
        page.wait_for_function(
            "(a) => { "
            + JS_MODEL
            + "return model('psd_current_flexible').data.psd[a[0]] == a[1]; }",
            arg=[k, float(new[k])],
            timeout=60_000,
        )
        for (name, col), values in expected.items():
            np.testing.assert_array_equal(column(page, name, col), values)
    finally:
        page.evaluate("window.scrollTo(0, 0)")
        tall.close()


def test_a_pinned_design_is_compared_with_the_current_one(page, vehicle, points):
    base = page.url.split("?")[0]
    other = page.context.browser.new_page(viewport={"width": 1180, "height": 1000})
    try:
        other.goto(base + "?point=F&coherence=uncorrelated")
        other.wait_for_function(JS_READY)
        rev = state(other)["revision"]
        element(other, "pin", "button_el").click()  # the file's design
        wait_state(other, f"s.revision > {rev} && s.pinned !== null")
        box = element(other, "text_ks", "input_el")
        box.fill("1300000")
        box.press("Enter")
        s = wait_state(other, "s.overrides.ks == 1300000")
        assert s["pinned"] == {}
        pinned = reference(vehicle, points["F"], "uncorrelated")
        current = reference(with_overrides(vehicle, {"ks": 1.3e6}), points["F"], "uncorrelated")
        assert rel_err(column(other, "ride_pinned_flexible", "index"), pinned) < RTOL
        assert rel_err(column(other, "ride_current_flexible", "index"), current) < RTOL
        data = js(
            other,
            "const d = model('compare').data; return [Array.from(d.what), "
            "Array.from(d.pinned), Array.from(d.current), Array.from(d.change)];",
        )
        rows = {w: (a, b, c) for w, a, b, c in zip(*data)}
        a, b, change = rows["ks"]
        assert (a, b) == (vehicle.ks, 1.3e6)
        assert change == pytest.approx(100.0 * (1.3e6 / vehicle.ks - 1.0), rel=1e-12)
        assert {w for w in rows if w.startswith("ride index")} == {
            "ride index flexible at 298.8 km/h",
            "ride index rigid at 298.8 km/h",
        }
        rev = state(other)["revision"]
        element(other, "unpin", "button_el").click()
        wait_state(other, f"s.revision > {rev} && s.pinned === null")
        assert column(other, "ride_pinned_flexible", "index").size == 0
        assert js(other, "return model('compare').data.what.length;") == 0
    finally:
        other.close()


def test_index_definition_and_speed_range_from_the_address(page, vehicle, points):
    base = page.url.split("?")[0]
    other = page.context.browser.new_page(viewport={"width": 1180, "height": 1000})
    try:
        other.goto(base + "?point=F&definition=nmvz&v_min_kmh=150&v_max_kmh=320")
        other.wait_for_function(JS_READY)
        s = state(other)
        assert s["error"] is None, s["error"]
        assert (s["definition"], s["v_range"]) == ("nmvz", [150.0, 320.0])
        ref = reference(vehicle, points["F"], "partial", definition="nmvz")
        assert rel_err(column(other, "ride_current_flexible", "index"), ref) < RTOL
        rng = js(other, "const r = model('ride_plot').x_range; return [r.start, r.end];")
        assert rng == [150.0, 320.0]
        assert js(other, "return model('speed_range').value;") == [150.0, 320.0]
        # back to the paper's index in the page: the address drops the definition
        label = f"{PAPER_DEFINITION}: {DEFINITIONS[PAPER_DEFINITION].description}"
        element(other, "definition", "input_el").select_option(label=label)
        wait_state(other, f"s.definition == '{PAPER_DEFINITION}'")
        ref = reference(vehicle, points["F"], "partial")
        assert rel_err(column(other, "ride_current_flexible", "index"), ref) < RTOL
        other.wait_for_function("() => !location.search.includes('definition=')")
        assert "v_min_kmh=150" in other.evaluate("location.search")
        # a range outside the explorer's speeds is refused with the valid one
        other.goto(base + "?v_min_kmh=10")
        other.wait_for_function(JS_READY)
        s = state(other)
        assert "v_min" in s["error"] and s["v_range"] == s["v_limits"]
    finally:
        other.close()


def click_floor(page, x_m: float, y_m: float) -> tuple[float, float]:
    """Click the floor map at the pixel of (x_m, y_m); the size of one pixel in m, (x, y)."""
    box = js(
        page,
        "const v = view('floor'); const r = v.canvas_view.el.getBoundingClientRect(); "
        "const sx = v.frame.x_scale, sy = v.frame.y_scale; "
        "return [r.x + sx.compute(arg[0]), r.y + sy.compute(arg[1]), "
        "Math.abs(sx.invert(1) - sx.invert(0)), Math.abs(sy.invert(1) - sy.invert(0))];",
        [x_m, y_m],
    )
    page.mouse.click(box[0], box[1])
    return box[2], box[3]


def test_a_click_on_the_floor_map_picks_the_point(page, vehicle, points):
    """The map's values against the library's floor map (railride.floormap, an independent
    path: polarised auto-integrals on its own grid) and the picked point's curves against
    ride_sweep, both to RTOL; the click lands within a pixel of its target."""
    from railride.floormap import floor_response

    base = page.url.split("?")[0]
    other = page.context.browser.new_page(viewport={"width": 1180, "height": 1000})
    try:
        other.goto(base + "?point=F&coherence=uncorrelated&ks=1300000")
        other.wait_for_function(JS_READY)
        other.locator(".bk-Figure").nth(1).scroll_into_view_if_needed()
        rev = state(other)["revision"]
        px, py = click_floor(other, 10.0, 0.5)
        s = wait_state(other, f"s.revision > {rev} && s.point_name == 'custom'")
        assert s["error"] is None, s["error"]
        _, x, y = s["point"]
        assert abs(x - 10.0) <= px and abs(y - 0.5) <= py, (x, y, px, py)
        # the x/y controls follow the pick, and the map marks it
        for key, value in (("x_m", x), ("y_m", y)):
            assert js(other, f"return model('slider_{key}').value;") == pytest.approx(value)
            assert js(other, f"return view('text_{key}').input_el.value;") == f"{value:.6g}"
        assert column(other, "floor_point", "x").tolist() == [x]
        assert column(other, "floor_point", "y").tolist() == [y]
        design = with_overrides(vehicle, {"ks": 1.3e6})
        point = FloorPoint("picked", x, y)
        ref = reference(design, point, "uncorrelated")
        assert rel_err(column(other, "ride_current_flexible", "index"), ref) < RTOL
        # the map: the flexible body at the PSD view's speed, every cell
        v_m_s = s["v_kmh"] / KMH_PER_M_S
        model = build_model(design)
        grid = ride_grid(model, v_min_m_s=float(SPEEDS_M_S.min()))
        fr = floor_response(model, grid, trk.by_name("fra6"), [v_m_s], "uncorrelated")
        cells = js(
            other,
            "const d = model('floor_map').data; return [d.x, d.y, d.value]"
            ".map((c) => Array.from(c));",
        )
        xs, ys, shown = (np.array(c) for c in cells)
        assert shown.size == xs.size > 100
        assert xs.min() == 0.0 and xs.max() == pytest.approx(vehicle.L, rel=1e-15)
        expected = fr.index(xs, ys)["uncorrelated"][0]
        assert rel_err(shown, expected) < RTOL
        # the colour bar (a mapper of its own) shows the cells' colour scale, which holds them
        scale = js(
            other,
            "return ['floor_mapper', 'floor_bar_mapper'].map((n) => [model(n).low, model(n).high]);",
        )
        assert scale[0] == scale[1] and scale[0][0] <= shown.min() < shown.max() <= scale[0][1]
        # the map at the picked point is the ride plot's value at that speed
        at = fr.index(np.array([x]), np.array([y]))["uncorrelated"][0, 0]
        i = int(np.argmin(np.abs(SPEEDS_M_S - v_m_s)))
        assert SPEEDS_M_S[i] == pytest.approx(v_m_s, rel=1e-12)  # the view's speed is a node
        assert at == pytest.approx(ref[i], rel=RTOL)
        # a click outside the floor is refused with the valid range, the point stays
        rev = state(other)["revision"]
        click_floor(other, -0.8, 0.0)
        s2 = wait_state(other, f"s.revision > {rev} && s.error !== null")
        assert "x" in s2["error"] and s2["point"] == s["point"]
    finally:
        other.close()


def test_typed_value_then_export_and_screenshot(page, tmp_path, vehicle, points):
    rev = state(page)["revision"]
    box = element(page, "text_bending1.f_hz", "input_el")
    box.fill("9.22")  # the free-free first bending of docs/errata.md E12: a new grid
    box.press("Enter")
    s = wait_state(page, f"s.revision > {rev} && s.overrides['bending1.f_hz'] == 9.22")
    assert s["error"] is None and s["rebuilt"] >= 1
    assert js(page, "return model('slider_bending1.f_hz').value;") == 9.22
    shown = column(page, "ride_current_flexible", "index")
    # the page's own point and coherence (this test does not rely on the ones before it)
    point = FloorPoint(*s["point"])
    ref = reference(with_overrides(vehicle, s["overrides"]), point, s["coherence"])
    assert rel_err(shown, ref) < RTOL
    paths = {}
    for name in ("export_vehicle", "export_modes", "export_curves"):
        with page.expect_download() as info:
            element(page, name, "button_el").click()
        paths[name] = tmp_path / info.value.suggested_filename
        info.value.save_as(paths[name])
    loaded = load_vehicle(paths["export_vehicle"], paths["export_modes"])
    design = with_overrides(vehicle, s["overrides"])
    for name in vehicle_table(design).symbol:
        assert getattr(loaded, name) == getattr(design, name), name
    assert sorted(loaded.modes, key=lambda m: m.name) == sorted(design.modes, key=lambda m: m.name)
    curves = pd.read_csv(paths["export_curves"])
    current = curves[(curves.scenario == "current") & (curves.body == "flexible")]
    np.testing.assert_allclose(current["index"], shown, rtol=1e-9)  # written with %.10g
    # the README's screenshot: RAILRIDE_EXPLORER_SCREENSHOT=docs/explorer.png
    out = Path(os.environ.get("RAILRIDE_EXPLORER_SCREENSHOT") or tmp_path / "explorer.png")
    page.evaluate("window.scrollTo(0, 0)")  # the export buttons' clicks scrolled the page
    page.screenshot(path=str(out))
    assert out.stat().st_size > 10_000  # a rendered page, not a blank one
    if os.environ.get("RAILRIDE_EXPLORER_SCREENSHOT"):
        from PIL import Image  # installed with bokeh; a 64-colour palette keeps it small

        Image.open(out).convert("RGB").quantize(colors=64).save(out, optimize=True)

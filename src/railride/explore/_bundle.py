"""How a callback's changes reach the page: one message, one repaint (:class:`Bundle`).

The page's JavaScript (:data:`BUNDLE_JS`) writes the bundled columns and plot properties into
the named models without echoing them back to the server.
"""

from __future__ import annotations

import functools
import json

import numpy as np

BUNDLE_JS = """
// Two changes to bokeh 3.9's repaint, neither changing a pixel, and one to its sliders
// (window.__railride_patches says which took; browser tests check them). (1) Every renderer's paint rewrites its element's
// position style sheet, with the same text nearly always: each rewrite invalidates the page's
// styles, and the next read of a computed style (bokeh reads the plot's font size for every
// tick label) forces a style recalculation; a sheet is now rewritten only when its text
// changes. (2) Bokeh reads a CSS variable (--bk-line-color and the like) for every visual
// property of every glyph, axis and title on every repaint (getComputedStyle); neither the
// explorer nor Bokeh's own style sheets set one, so the lookup always gives '' and is skipped.
// Together about 15-30 ms of the page's main thread per design change (benchmarks/README.md).
if (window.__railride_patches === undefined) {
  const patches = window.__railride_patches = {style_sheets: false, css_variables: false,
                                                held_keys: false};
  // a module of bokeh's bundle by its id, e.g. ('core', 'dom'): bokeh's names, not files here
  const bokeh_module = (parts) => Bokeh.require(parts.join('/'));
  try {
    const sheet = bokeh_module(['core', 'dom']).InlineStyleSheet.prototype;
    const update = sheet._update;
    if (typeof update === 'function') {
      sheet._update = function (css) { if (this.el.textContent !== css) { update.call(this, css); } };
      patches.style_sheets = true;
    }
  } catch (e) { /* another bokeh: its own code stays */ }
  try {
    const visual = bokeh_module(['core', 'visuals', 'visual']).VisualProperties.prototype;
    if (typeof visual._get_css_value === 'function') {
      visual._get_css_value = (name) => '';
      patches.css_variables = true;
    }
  } catch (e) { /* as above */ }
  // (3) Not a repaint change: a held key. The keyboard repeats a key about 30 times a second,
  // each a slider release sent to the server, which takes 30-60 ms a design: the releases
  // queued up and the page showed the final value long after the key was let go. A design
  // slider's release now goes to the server once the server has answered the one before (a
  // new state arrived); meanwhile the latest release of each slider waits, and the handle moves
  // as before. A release the server does not answer (a value it already shows) frees the way
  // after a second.
  try {
    const proto = bokeh_module(['models', 'widgets', 'sliders', 'abstract_slider'])
        .AbstractSliderView.prototype;
    const change = proto._change;
    if (typeof change === 'function') {
      const gate = window.__railride_gate = {busy: 0, sent: 0, waited: 0, pending: new Map()};
      const released = (model) => { try { return model.value_throttled; } catch (e) { return null; } };
      const send = (view, values) => {
        const before = released(view.model);
        change.call(view, values);
        if (released(view.model) !== before) {  // a message to the server
          const token = gate.busy = ++gate.sent;
          setTimeout(() => { if (gate.busy === token) { gate.answered(); } }, 1000);
        }
      };
      gate.answered = () => {
        gate.busy = 0;
        const next = gate.pending.entries().next();
        if (!next.done) {
          const [view, values] = next.value;
          gate.pending.delete(view);
          send(view, values);
        }
      };
      // the design sliders only (the PSD view's speed follows every move, on the server too)
      const gated = (name) => (name || '').startsWith('slider_') && name != 'slider_v_kmh';
      proto._change = function (values) {
        if (!gated(this.model.name)) { change.call(this, values); }
        else if (gate.busy) {
          this.model.value = this._calc_from(values);
          gate.pending.delete(this);  // the latest last
          gate.pending.set(this, values);
          gate.waited += 1;
        } else { send(this, values); }
      };
      patches.held_keys = true;
    }
  } catch (e) { /* as above */ }
}
const d = bundle.data;
if (!d.meta || d.meta.length == 0) { return; }
const meta = JSON.parse(d.meta[0]);
const buf = d.values[0];
const take = (c) => (c.s !== undefined) ? c.s
    : new Float64Array(buf.buffer, buf.byteOffset + 8 * c.o, c.n);
const write = (name, cols) => {
  const src = sources[name];
  const old = src.data;
  const data = Object.assign({}, old);
  Object.assign(data, cols);
  const table = tables[name];
  const view = (table === undefined) ? null : Bokeh.index.find_one(table);
  // a table's cells that changed (bokeh 3.9's table view does not redraw on new values of
  // the same length; redrawing every row re-styles the whole table: about 20 ms a table)
  let cells = (view == null || view.grid == null) ? null : [];
  for (const col of Object.keys(cols)) {
    if (cells === null) { break; }
    const j = view.grid.getColumns().findIndex((c) => c.field == col);
    const a = old[col], b = data[col];
    if (a == null || a.length != b.length || b.length != view.data.getLength()) { cells = null; }
    else if (j >= 0) {
      for (let i = 0; i < b.length; i++) { if (a[i] !== b[i]) { cells.push([i, j]); } }
    }
  }
  src.setv({data: data}, {sync: false});
  if (view != null && view.grid != null) {
    if (cells === null) { table.view.change.emit(); }
    else { for (const [i, j] of cells) { view.grid.updateCell(view.data.index.indexOf(i), j); } }
  }
};
const show = (p) => {
  const set = (obj, attrs) => obj.setv(attrs, {sync: false});
  if (p.ride_title !== undefined) { set(ride.title, {text: p.ride_title}); }
  if (p.psd_title !== undefined) { set(psd.title, {text: p.psd_title}); }
  if (p.ride_ylabel !== undefined) { set(ride_yaxis, {axis_label: p.ride_ylabel}); }
  if (p.ride_y !== undefined) { set(ride.y_range, {start: p.ride_y[0], end: p.ride_y[1]}); }
  if (p.ride_x !== undefined) { set(ride.x_range, {start: p.ride_x[0], end: p.ride_x[1]}); }
  if (p.map_range !== undefined) {
    for (const m of mappers) { set(m, {low: p.map_range[0], high: p.map_range[1]}); }
  }
  if (p.map_title !== undefined) { set(floor.title, {text: p.map_title}); }
  if (p.psd_y !== undefined) { set(psd.y_range, {start: p.psd_y[0], end: p.psd_y[1]}); }
  if (p.span !== undefined) { set(span, {location: p.span}); }
  if (p.state !== undefined) {
    set(state, {data: {json: [p.state]}});
    if (window.__railride_gate !== undefined) { window.__railride_gate.answered(); }
    // the committed state in the page's address: a link that reopens the same design. Written
    // once the changes pause (history.replaceState costs the page about 8 ms, a same-document
    // navigation, before its repaint)
    const s = JSON.parse(p.state);
    if (s.error === null) {
      clearTimeout(window.__railride_url);
      window.__railride_url = setTimeout(() => {
      const q = new URLSearchParams();
      for (const [k, v] of Object.entries(s.overrides)) { q.set(k, String(v)); }
      if (s.point_name == 'custom') { q.set('x_m', s.point[1]); q.set('y_m', s.point[2]); }
      else { q.set('point', s.point[0]); }
      q.set('spectrum', s.spectrum);
      q.set('coherence', s.coherence);
      if (s.ride_view != 'index') { q.set('ride_view', s.ride_view); }
      if (s.definition != s.paper_definition) { q.set('definition', s.definition); }
      if (s.v_range[0] != s.v_limits[0]) { q.set('v_min_kmh', s.v_range[0]); }
      if (s.v_range[1] != s.v_limits[1]) { q.set('v_max_kmh', s.v_range[1]); }
      q.set('v_kmh', s.v_kmh);
      history.replaceState(null, '', '?' + q.toString());
      }, 250);
    }
  }
};
// Views mostly out of the window (less than a fifth in sight: the PSD plot and the modes
// table below the fold of a 1000 px window) get their changes when they come into sight: each
// costs the page's repaint 10-30 ms (benchmarks/README.md, explorer section).
const defer = window.__railride_defer || (window.__railride_defer = {shown: {}, pending: {}});
const group_of = (name) => (name.startsWith('psd_') || name == 'mode_lines') ? 'psd'
    : ((name == 'modes') ? 'modes' : null);
const PSD_PROPS = ['psd_title', 'psd_y'];
if (defer.observer === undefined) {
  const els = {};
  for (const [g, m] of [['psd', psd], ['modes', tables.modes]]) {
    const v = Bokeh.index.find_one(m);
    if (v != null) { els[g] = v.el; }
  }
  if (Object.keys(els).length == 2) {
    defer.observer = new IntersectionObserver((entries) => {
      for (const e of entries) {
        const g = e.target.dataset.railrideGroup;
        defer.shown[g] = e.isIntersecting && e.intersectionRatio >= 0.2;
        const h = defer.pending[g];
        if (defer.shown[g] && h !== undefined) {
          delete defer.pending[g];
          for (const [name, cols] of Object.entries(h.sources)) { write(name, cols); }
          show(h.props);
        }
      }
    }, {threshold: [0, 0.2]});
    for (const [g, el] of Object.entries(els)) {
      el.dataset.railrideGroup = g;
      defer.observer.observe(el);
    }
  }
}
const later = (g) => g !== null && defer.shown[g] === false;
const held = (g) => defer.pending[g] || (defer.pending[g] = {sources: {}, props: {}});
for (const [name, c] of Object.entries(meta.sources)) {
  const cols = {};
  for (const [col, x] of Object.entries(c)) { cols[col] = take(x); }
  const g = group_of(name);
  if (later(g)) { const h = held(g).sources; h[name] = Object.assign(h[name] || {}, cols); }
  else { write(name, cols); }
}
const p = Object.assign({}, meta.props);
if (later('psd')) {
  for (const k of PSD_PROPS) { if (k in p) { held('psd').props[k] = p[k]; delete p[k]; } }
}
show(p);
"""


class Bundle:
    """What one callback changes in the plots and tables, sent to the page as one message.

    Bokeh's server sends every changed property as a message of its own (a header, metadata,
    content and a frame per array); the page then handles each message as a task of its own,
    and may repaint between them. A design change touched 11 models: 45 WebSocket frames,
    about 50 ms of the page's main thread before its repaint (benchmarks/README.md). The
    bundle carries every changed column packed in one float64 array (strings in its JSON
    metadata) and the changed plot properties; the page's JavaScript (``BUNDLE_JS``) writes
    them into the named models without echoing them to the server (``sync: false``). The
    server's own copies of those models keep their initial (empty) values: what is shown
    lives in :class:`ExplorerApp` and in the ``bundle`` source.
    """

    def __init__(self) -> None:
        self.parts: list[np.ndarray] = []
        self.n = 0
        self.sources: dict[str, dict] = {}
        self.props: dict = {}

    def column(self, source: str, col: str, values) -> None:
        cols = self.sources.setdefault(source, {})
        if isinstance(values, np.ndarray):
            a = np.ascontiguousarray(values, dtype=np.float64).ravel()
            cols[col] = {"o": self.n, "n": int(a.size)}
            self.parts.append(a)
            self.n += a.size
        else:
            cols[col] = {"s": list(values)}

    def __bool__(self) -> bool:
        return bool(self.sources or self.props)

    def data(self) -> dict:
        values = np.concatenate(self.parts) if self.parts else np.zeros(0)
        meta = json.dumps({"sources": self.sources, "props": self.props})
        return {"values": [values], "meta": [meta]}


def combined(method):
    """Run a callback with the document held and the page's plot updates bundled: its changes
    reach the page in as few messages as possible (one repaint)."""

    @functools.wraps(method)
    def wrapper(self, *args):
        self.doc.hold("combine")
        try:
            return method(self, *args)
        finally:
            try:
                self._flush()
            finally:
                self.doc.unhold()

    return wrapper

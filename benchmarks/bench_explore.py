"""Latency of the interactive explorer (issue #16), in headless Chromium and on the server.

The explorer (``railride explore``) runs in a child process; Playwright drives the system's
Chromium. For each measurement the page's JavaScript sets a slider exactly as the slider does on
release (``setv({value, value_throttled})``) and waits for the new ride-index data plus two
animation frames (the frame that paints it has then been produced): that interval is the
**change-to-repaint** latency. The served page gets a design change in two bundles, the ride
curves first and the other views (floor map, tables, PSD view) with the state from the
server's next tick: **every view repainted** is the same interval to the new state plus two
frames (equal to the first when one bundle carries all). The server reports, for the same
change, the wall and CPU time of its callback to the ride curves (compute and model updates,
before Bokeh serialises the patch) and the wall time of the second bundle's views.

Cases (point A, 341 speeds, the paper's index, the vehicle file's spectrum fra6):

1. ``ks`` changes by 1 % steps: the fast path (the design's poles stay inside the refined zones
   of the cached grid, one kernel product for the flexible and the rigid body).
2. ``bending2.f_hz`` moved by 0.4 Hz steps: each design leaves the refined zones, so the
   explorer builds a new grid and speed kernel (the slow path).
3. The coherence dropdown: no recomputation, only the curves re-mixed and sent.
4. Key presses on a slider's focused handle, as a user makes them (ks: ArrowRight, one step;
   bending2.f_hz: PageUp, five steps, a new grid each time): the clock starts at the page's
   ``keydown``, i.e. **key-press-to-repaint**.
5. A held key: 30 (ks) or 12 (bending2.f_hz) key repeats 33 ms apart, as a keyboard repeats a
   held key; from the last repeat to the repaint of the slider's final value.

Each case: 10 changes after 2 warm-ups, median and min; the page's main-thread busy time
(Chrome's ``TaskDuration``: wall time of its tasks, inflated on a loaded machine), the CPU time
of all Chromium processes (``/proc``, 10 ms ticks) and the server process's CPU time per change. Also the server-side
part without a browser (``ExplorerApp`` on a bare Document, CPU and wall time of 20 changes)
with 2 BLAS threads (numpy's default here) and with 1 (the explorer's default).

Run:  .venv/bin/python benchmarks/bench_explore.py [--screenshot docs/explorer.png]
Not a test: prints Markdown tables (copied into benchmarks/README.md). Needs a Chromium
(Debian's ``chromium`` package) and Playwright (requirements-dev.txt).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

from _setup import POINTS_CSV, VEHICLE_CSV, git_state

from railride.explore.testing import (
    JS_MODEL,
    JS_READY,
    ExplorerServer,
    find_chromium,
    launch_chromium,
)

REPEATS = 10
WARMUP = 2

#: Waits for a change's repaints: ``t0()`` gives its start; resolves with ``total_ms`` (the
#: ride plot's new data, then two animation frames: the frame that paints it has then been
#: produced), ``all_ms`` (the same after the new state, which comes with the last of the views:
#: every view repainted), ``data_ms`` and the new state.
_WATCH_JS = """
const watch = (src, state, t0) => new Promise((resolve) => {
  const rev0 = JSON.parse(state.data.json[0]).revision;
  const out = {};
  const frames = (key) => requestAnimationFrame(() => requestAnimationFrame(() => {
    out[key] = performance.now() - t0();
    if (out.total_ms !== undefined && out.all_ms !== undefined) { resolve(out); }
  }));
  const data = src.properties.data.change;
  const on_data = () => { data.disconnect(on_data); out.data_ms = performance.now() - t0();
                          frames('total_ms'); };
  data.connect(on_data);
  const st = state.properties.data.change;
  const on_state = () => {
    const s = JSON.parse(state.data.json[0]);
    if (s.revision <= rev0) { return; }
    st.disconnect(on_state); out.state = s; frames('all_ms');
  };
  st.connect(on_state);
});
"""

_CHANGE_JS = (
    "async ([name, value, watch_name]) => { "
    + JS_MODEL
    + _WATCH_JS
    + """
  const w = model(name);
  const t0 = performance.now();
  const done = watch(model(watch_name), model('state'), () => t0);
  if ('value_throttled' in w.properties) { w.setv({value, value_throttled: value}); }
  else { w.value = value; }
  return await done;
}"""
)


def _cpu_s(pid: int) -> float:
    """User + system CPU time of a process, s (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _descendants(pid: int) -> list[int]:
    """Process ids below ``pid`` (Linux /proc)."""
    children: dict[int, list[int]] = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(d.name))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def _browser_cpu_s() -> float:
    """CPU time of this process's Chromium processes (renderer, GPU, browser), s."""
    total = 0.0
    for pid in _descendants(os.getpid()):
        try:
            if "chrom" in Path(f"/proc/{pid}/comm").read_text():
                total += _cpu_s(pid)
        except OSError:
            continue
    return total


def _task_s(cdp) -> float:
    """Busy time of the page's main thread so far, s (Chrome's TaskDuration metric)."""
    metrics = cdp.send("Performance.getMetrics")["metrics"]
    return next(m["value"] for m in metrics if m["name"] == "TaskDuration")


#: Arms a key-press measurement: the next key press on the page starts the clock (then as
#: ``_CHANGE_JS``).
_KEY_ARM_JS = (
    "([watch_name]) => { "
    + JS_MODEL
    + _WATCH_JS
    + """
  let t0 = null;
  document.addEventListener('keydown', () => { t0 = performance.now(); },
                            {capture: true, once: true});
  window.__latency = watch(model(watch_name), model('state'), () => t0);
}"""
)


def key_case(page, cdp, server, name, key, n, frames, watch="ride_current_flexible"):
    """``n`` key presses (``key``, e.g. ArrowRight) on a slider's handle, as a user would."""
    handle = page.evaluate_handle(
        "(name) => { " + JS_MODEL + "return view(name).slider_el.querySelector('.noUi-handle'); }",
        name,
    ).as_element()
    handle.focus()

    def press(_value):
        page.evaluate(_KEY_ARM_JS, [watch])
        page.keyboard.press(key)
        return page.evaluate("() => window.__latency")

    return _measure(cdp, server, press, range(n), frames)


#: A held key: ``n`` keydown events ``every`` ms apart on a slider's handle (a keyboard's
#: auto-repeat, ~30 a second), dispatched by a timer of the page; then waits for the state to
#: show the slider's final value and two animation frames. Returns the time from the last
#: press to that repaint, and the designs the server evaluated (state revisions) meanwhile.
_HELD_JS = (
    "async ([name, key, key_name, n, every]) => { "
    + JS_MODEL
    + """
  const handle = view(name).slider_el.querySelector('.noUi-handle');
  const st = model('state');
  const revision = () => JSON.parse(st.data.json[0]).revision;
  const rev0 = revision();
  let last = null;
  await new Promise((resolve) => {
    let i = 0;
    const t = setInterval(() => {
      handle.dispatchEvent(new KeyboardEvent('keydown', {key: key_name, bubbles: true}));
      last = performance.now();
      if (++i >= n) { clearInterval(t); resolve(); }
    }, every);
  });
  const target = model(name).value;
  const shown = () => {
    const v = JSON.parse(st.data.json[0]).overrides[key];
    return v !== undefined && Math.abs(v - target) <= 1e-9 * Math.abs(target);
  };
  await new Promise((resolve) => {
    if (shown()) { resolve(); return; }
    const slot = () => { if (shown()) { st.properties.data.change.disconnect(slot); resolve(); } };
    st.properties.data.change.connect(slot);
  });
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  const total_ms = performance.now() - last;
  await new Promise((r) => setTimeout(r, 400));  // nothing still on its way to the next round
  return {total_ms, evaluated: revision() - rev0};
}"""
)


def held_case(page, name, key, key_name, presses, rounds=4, every_ms=33):
    """A held key (``presses`` repeats ``every_ms`` apart), ``rounds`` times, alternately up
    and down: last press to the repaint of the final value, median and min, and the designs
    the server evaluated per round."""
    back = key_name.replace("Right", "Left").replace("Up", "Down")
    out = [
        page.evaluate(_HELD_JS, [name, key, back if i % 2 else key_name, presses, every_ms])
        for i in range(rounds)
    ]
    total = [r["total_ms"] for r in out]
    return {
        "total": (statistics.median(total), min(total)),
        "presses": presses,
        "evaluated": statistics.median(r["evaluated"] for r in out),
        "n": len(out),
    }


def browser_case(page, cdp, server, name, values, frames, watch="ride_current_flexible"):
    return _measure(
        cdp, server, lambda v: page.evaluate(_CHANGE_JS, [name, v, watch]), values, frames
    )


def _measure(cdp, server, change, values, frames):
    rows = []
    cpu0 = _cpu_s(server.proc.pid)
    for i, value in enumerate(values):
        task0, chrome0 = _task_s(cdp), _browser_cpu_s()
        frames.clear()
        r = change(value)
        r["browser_task_ms"] = 1e3 * (_task_s(cdp) - task0)
        r["browser_cpu_ms"] = 1e3 * (_browser_cpu_s() - chrome0)
        r["frames"] = len(frames)
        if r["state"].get("error"):
            raise RuntimeError(r["state"]["error"])
        if i >= WARMUP:
            rows.append(r)
    cpu = (_cpu_s(server.proc.pid) - cpu0) / len(values)
    total = [r["total_ms"] for r in rows]
    every = [r["all_ms"] for r in rows]
    srv = [r["state"]["server_ms"] for r in rows]
    views = [r["state"].get("views_ms", 0.0) for r in rows]
    srv_cpu = [r["state"]["cpu_ms"] for r in rows]
    rebuilt = sum(r["state"]["rebuilt"] for r in rows)
    return {
        "browser_task": statistics.median(r["browser_task_ms"] for r in rows),
        "browser_cpu": statistics.median(r["browser_cpu_ms"] for r in rows),
        "total": (statistics.median(total), min(total)),
        "all": (statistics.median(every), min(every)),
        "server": (statistics.median(srv), min(srv)),
        "views": statistics.median(views),
        "server_cpu": (statistics.median(srv_cpu), min(srv_cpu)),
        "process_cpu_ms": 1e3 * cpu,
        "frames": statistics.median(r["frames"] for r in rows),
        "rebuilt": rebuilt,
        "n": len(rows),
    }


#: Page-side updates without the server (what one repaint costs): JavaScript run in the page,
#: ``f`` a factor alternating around 1. Tables are redrawn as the explorer's bundle does.
_PARTS = {
    "an idle frame (nothing changed)": "",
    "ride plot: 2 curves": "for (const b of ['flexible', 'rigid']) { const s = "
    "model('ride_current_' + b); s.data = {...s.data, index: s.data.index.map((x) => x * f)}; }",
    "PSD plot: 2 curves": "for (const b of ['flexible', 'rigid']) { const s = "
    "model('psd_current_' + b); s.data = {...s.data, psd: s.data.psd.map((x) => x * f)}; }",
    "both plots: 4 curves": "for (const k of ['ride', 'psd']) { for (const b of ['flexible', "
    "'rigid']) { const s = model(k + '_current_' + b); const c = (k == 'ride') ? 'index' : 'psd'; "
    "s.data = {...s.data, [c]: s.data[c].map((x) => x * f)}; } }",
    "comfort table: 1 cell": "const s = model('comfort'); s.setv({data: {...s.data, a_wb: "
    "s.data.a_wb.map((x) => x * f)}}, {sync: false}); "
    "Bokeh.index.find_one(model('comfort_table')).grid.updateCell(0, 2);",
    "comfort table: all rows redrawn": "const s = model('comfort'); s.setv({data: {...s.data, "
    "a_wb: s.data.a_wb.map((x) => x * f)}}, {sync: false}); "
    "model('comfort_table').view.change.emit();",
}


def _renderer_pids() -> list[int]:
    out = []
    for pid in _descendants(os.getpid()):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_text().replace("\0", " ")
        except OSError:
            continue
        if "--type=renderer" in cmd:
            out.append(pid)
    return out


def page_parts(page, cdp, n: int = 20) -> list:
    """Main-thread busy time and renderer CPU per page-side update, mean of ``n``."""
    pids = _renderer_pids()
    out = []
    for title, code in _PARTS.items():
        js = (
            "async (f) => { "
            + JS_MODEL
            + code
            + " await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))); }"
        )
        cpu0, task0 = sum(_cpu_s(p) for p in pids), _task_s(cdp)
        for i in range(n):
            page.evaluate(js, 1.0 + (1e-3 if i % 2 else -1e-3))
            time.sleep(0.03)
        cpu = (sum(_cpu_s(p) for p in pids) - cpu0) / n
        out.append((title, 1e3 * (_task_s(cdp) - task0) / n, 1e3 * cpu))
    return out


def run_browser(screenshot: str | None, parts: bool = False):
    from playwright.sync_api import sync_playwright

    exe = find_chromium()
    if exe is None:
        print("no Chromium found (apt-get install chromium); browser part skipped")
        return [], []
    out, out_parts, held = [], [], []
    with ExplorerServer(VEHICLE_CSV) as server, sync_playwright() as p:
        browser = launch_chromium(p, exe)
        page = browser.new_page(viewport={"width": 1180, "height": 1000})
        cdp = page.context.new_cdp_session(page)
        cdp.send("Performance.enable")
        frames: list = []  # WebSocket frames the page received (server to page)
        cdp.send("Network.enable")
        cdp.on("Network.webSocketFrameReceived", frames.append)
        t0 = time.perf_counter()
        page.goto(server.url)
        page.wait_for_function(JS_READY, timeout=60_000)
        load_s = time.perf_counter() - t0
        n = REPEATS + WARMUP
        ks = [1.28e6 * (1 + 0.01 * (i + 1)) for i in range(n)]
        f2 = [15.12 + 0.4 * (i + 1) for i in range(n)]
        coh = [("uncorrelated", "correlated", "partial")[i % 3] for i in range(n)]
        cases = (
            ("ks +1 % steps (fast path)", "slider_ks", ks),
            ("bending2.f_hz +0.4 Hz steps (new grid + kernel)", "slider_bending2.f_hz", f2),
            ("coherence dropdown (no recomputation)", "coherence", coh),
        )
        for title, name, values in cases:
            out.append((title, browser_case(page, cdp, server, name, values, frames)))
        for title, name, key in (
            ("ks: key press (ArrowRight, one slider step)", "slider_ks", "ArrowRight"),
            (
                "bending2.f_hz: key press (PageUp, five slider steps: new grid + kernel)",
                "slider_bending2.f_hz",
                "PageUp",
            ),
        ):
            out.append((title, key_case(page, cdp, server, name, key, n, frames)))
        for title, name, key, key_name, presses in (
            ("ks held: ArrowRight", "slider_ks", "ks", "ArrowRight", 30),
            (
                "bending2.f_hz held: PageUp (new grids)",
                "slider_bending2.f_hz",
                "bending2.f_hz",
                "PageUp",
                12,
            ),
        ):
            held.append((title, held_case(page, name, key, key_name, presses)))
        if parts:
            out_parts = page_parts(page, cdp)
        if screenshot:
            page.evaluate(_CHANGE_JS, ["slider_bending2.f_hz", 15.12, "ride_current_flexible"])
            page.evaluate(_CHANGE_JS, ["slider_ks", 1.6e6, "ride_current_flexible"])
            page.screenshot(path=screenshot)
        browser.close()
    print(f"page load to first design: {load_s:.2f} s wall")
    return out, out_parts, held


def server_only(blas_threads):
    """The callback of a ks change without a browser: CPU time, min and median of 20."""
    from bokeh.document import Document
    from threadpoolctl import threadpool_limits

    from railride.explore.app import ExplorerApp
    from railride.explore.engine import Explorer
    from railride.parameters import load_points, load_vehicle

    threadpool_limits(limits=blas_threads, user_api="blas")
    vehicle = load_vehicle(VEHICLE_CSV)
    explorer = Explorer(vehicle, load_points(POINTS_CSV, vehicle))
    app = ExplorerApp(Document(), explorer)
    control = app.controls["ks"]
    out = {}
    for what, fn in (
        ("callback", lambda i: control._on_slider("value_throttled", None, 1.3e6 + 1e3 * i)),
        (  # to the mean squares (the explorer's worker may still contract when it returns)
            "evaluate",
            lambda i: explorer.evaluate({"ks": 1.4e6 + 1e3 * i}, app.point, "fra6").index(
                "flexible", "partial"
            ),
        ),
    ):
        cpu, wall = [], []
        for i in range(22):
            t, w = time.process_time(), time.perf_counter()
            fn(i)
            if i >= 2:
                cpu.append(time.process_time() - t)
                wall.append(time.perf_counter() - w)
        out[what] = (1e3 * min(cpu), 1e3 * statistics.median(cpu), 1e3 * statistics.median(wall))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--screenshot", help="also save a screenshot of the page (PNG)")
    parser.add_argument(
        "--parts", action="store_true", help="also time page-side updates (one plot, a table)"
    )
    args = parser.parse_args()
    load0 = os.getloadavg()
    print(f"# {git_state()}; load average before: {load0[0]:.1f} (1 min), {os.cpu_count()} CPUs")
    print()
    print(
        "| server side, ks change, no browser | BLAS threads | CPU time min | median | wall median |"
    )
    print("|---|---|---|---|---|")
    for threads in (2, 1):  # the app's default, 1, last: the browser part's server uses it
        s = server_only(threads)
        for what, label in (
            ("evaluate", "Explorer.evaluate (2 bodies, 1 point, 341 speeds, 3 coherences)"),
            ("callback", "the app's callback (evaluate + models updated)"),
        ):
            t = s[what]
            print(f"| {label} | {threads} | {t[0]:.1f} ms | {t[1]:.1f} ms | {t[2]:.1f} ms |")
    print()
    rows, parts, held = run_browser(args.screenshot, args.parts)
    print()
    print(
        "| change (10 after 2 warm-ups) | change to repaint, median (min) "
        "| every view repainted, median (min) | page main thread busy, median "
        "| Chromium CPU, median | server callback wall (to the ride curves), median (min) "
        "| callback CPU, median "
        "| server: the other views' second bundle | server process CPU per change "
        "| WebSocket frames to the page | grids built |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for title, r in rows:
        print(
            f"| {title} | {r['total'][0]:.0f} ms ({r['total'][1]:.0f}) "
            f"| {r['all'][0]:.0f} ms ({r['all'][1]:.0f}) | {r['browser_task']:.0f} ms "
            f"| {r['browser_cpu']:.0f} ms "
            f"| {r['server'][0]:.0f} ms ({r['server'][1]:.0f}) | {r['server_cpu'][0]:.0f} ms "
            f"| {r['views']:.0f} ms "
            f"| {r['process_cpu_ms']:.0f} ms | {r['frames']:.0f} | {r['rebuilt']}/{r['n']} |"
        )
    if held:
        print()
        print(
            "| held key (repeats 33 ms apart, 4 rounds) | last press to repaint of the final value, "
            "median (min) | presses | designs evaluated |"
        )
        print("|---|---|---|---|")
        for title, r in held:
            print(
                f"| {title} | {r['total'][0]:.0f} ms ({r['total'][1]:.0f}) | {r['presses']:.0f} "
                f"| {r['evaluated']:.0f} |"
            )
    if parts:
        print()
        print("| page-side update (no server), mean of 20 | main thread busy | renderer CPU |")
        print("|---|---|---|")
        for title, task, cpu in parts:
            print(f"| {title} | {task:.1f} ms | {cpu:.1f} ms |")
    load1 = os.getloadavg()
    print()
    print(f"load average after: {load1[0]:.1f} (1 min)")
    print(json.dumps({"load_before": load0, "load_after": load1}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

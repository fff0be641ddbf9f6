"""End-to-end: the Snakemake workflow on a copy of the repository with a reduced config.

Oracles: every expected output exists and parses (CSV readable with the documented columns,
PNG/PDF signatures), a rerun has nothing to do, and a bad config value stops the run with a
message naming the key.
"""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

#: Subprocess timeout: a guard against a hang only, never a time limit (the slowest run here
#: takes about a minute on a quiet machine and several under load; an hour is >= 10x that).
HANG_GUARD_S = 3600

ROOT = Path(__file__).resolve().parents[1]
FIGURES = [f"fig{n:02d}" for n in range(3, 16)]

REDUCED = """
grid: {max_panel_hz: 1.0, relative_panel: 0.2, order: 4, refine: 3}
fig09: {v_kmh: 300.0, f_min_hz: 0.3, f_max_hz: 100.0, n_points: 40}
ride:
  f_min_hz: 0.1
  f_max_hz: 100.0
  speeds: {min_m_s: 25.0, max_m_s: 110.0, step_m_s: 5.0, include_m_s: [83.0]}
  marks_kmh: [298.8]
"""


def _snakemake(
    tree: Path, *args: str, timeout: float = HANG_GUARD_S
) -> subprocess.CompletedProcess:
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--cores",
        "2",
        "--directory",
        str(tree),
        "--snakefile",
        str(tree / "Snakefile"),
        *args,
    ]
    return subprocess.run(
        cmd, cwd=tree, capture_output=True, text=True, timeout=timeout, check=False
    )


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    """A copy of the workflow, its inputs and the library sources (tracked as inputs)."""
    dst = tmp_path_factory.mktemp("wf")
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", ".snakemake")
    shutil.copy2(ROOT / "Snakefile", dst / "Snakefile")
    for sub in ("config", "workflow", "data", "src"):
        shutil.copytree(ROOT / sub, dst / sub, ignore=ignore)
    (dst / "reduced.yaml").write_text(REDUCED)
    return dst


def _jobs(proc: subprocess.CompletedProcess) -> set[str]:
    """The rules of the jobs a run (or dry run) lists in its job table."""
    out = proc.stdout + proc.stderr
    return set(re.findall(r"^(\w+)\s+\d+$", out, flags=re.MULTILINE)) - {"all", "total"}


@pytest.fixture(scope="module")
def run(tree):
    proc = _snakemake(tree, "--configfile", "reduced.yaml")
    assert proc.returncode == 0, proc.stderr[-4000:]
    (tree / "first_run_jobs.txt").write_text("\n".join(sorted(_jobs(proc))))
    return tree


def test_default_target_draws_the_items_in_batches(run):
    # the figure items in the batch jobs (one process for several items), none by its own rule
    jobs = set((run / "first_run_jobs.txt").read_text().split())
    assert "figures" in jobs, jobs
    assert not jobs & set(FIGURES + ["fig16", "table3", "errata", "ride_sweeps"]), jobs


def test_every_output_exists_and_parses(run):
    res = run / "results"
    for fig in FIGURES:
        png = (res / "figures" / f"{fig}.png").read_bytes()
        pdf = (res / "figures" / f"{fig}.pdf").read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 5000, fig
        assert pdf.startswith(b"%PDF") and len(pdf) > 2000, fig
        data = pd.read_csv(res / "data" / f"{fig}.csv")
        assert len(data) > 0 and not data.isna().any().any(), fig
    assert "psd_rad2_s4_per_hz" in pd.read_csv(res / "data" / "fig10.csv").columns
    assert {"wavelength_m", "coherence"} <= set(pd.read_csv(res / "data" / "fig09.csv").columns)
    assert "Table 3" in (res / "tables" / "table3.md").read_text()
    assert (res / "validation.md").read_text().startswith("# Validation")
    # nothing half-written left behind
    assert not list(res.rglob("*.tmp*"))


def _reduced_setup():
    import yaml

    from railride.parameters import load_points, load_vehicle
    from railride.replication import figures as F
    from railride.track import by_name

    vehicle = load_vehicle(ROOT / "data/vehicles/shinkansen100.csv")
    points = load_points(ROOT / "data/vehicles/shinkansen100_points.csv", vehicle)
    grid = yaml.safe_load(REDUCED)["grid"]
    return F.Setup(vehicle, points, by_name("fra6"), tuple(sorted(grid.items())))


def test_outputs_hold_the_numbers_the_config_asks_for(run):
    # Oracle: the library called directly with the reduced config's settings (the library's
    # numbers are checked against closed forms in tests/replication/test_figures.py, test_cli.py, ...), and
    # Eqs. 32-33 written out: the pipeline passes spectrum, speed, band, points, grid and
    # coherence through unchanged and writes the values without rescaling. CSVs are written with
    # 10 significant digits: rtol 1e-9.
    import numpy as np

    from railride.replication import figures as F
    from railride.replication.claims import load_claims
    from railride.ride import speed_grid

    res = run / "results"
    setup = _reduced_setup()
    f07 = pd.read_csv(res / "data" / "fig07.csv")
    ref = F.psd_points(setup, ["A", "C", "E"], 300.0, "partial", (0.5, 25.0))
    assert list(f07.columns) == list(ref.columns)
    np.testing.assert_allclose(f07["f_hz"], ref["f_hz"], rtol=1e-9)
    np.testing.assert_allclose(f07["psd_m2_s4_per_hz"], ref["psd_m2_s4_per_hz"], rtol=1e-9)
    assert (f07["point"] == ref["point"]).all() and set(f07["v_kmh"]) == {300.0}

    f13 = pd.read_csv(res / "data" / "fig13.csv")
    assert set(f13["point"]) == {"B", "D", "F"} and set(f13["body"]) == {"flexible", "rigid"}
    speeds = speed_grid(25.0, 110.0, 5.0, [83.0])
    np.testing.assert_array_equal(np.unique(f13["v_m_s"]), speeds)
    sweeps = F.ride_sweeps(setup, speeds, "wb_rms", ("flexible", "rigid"), ("partial",))
    ref13 = F.select_sweeps(sweeps, ["B", "D", "F"], ["flexible", "rigid"], ["partial"])
    key = ["body", "point", "v_m_s"]
    mine = f13.sort_values(key).reset_index(drop=True)
    ref13 = ref13.sort_values(key).reset_index(drop=True)
    assert (mine["body"] == ref13["body"]).all() and (mine["point"] == ref13["point"]).all()
    np.testing.assert_allclose(mine["index"], ref13["index"], rtol=1e-9)

    t3 = pd.read_csv(res / "tables" / "table3.csv")
    for (v_kmh, base), g in t3.groupby(["v_kmh", "base"]):
        spacing = 17.5 if base == "bogie" else 2.5  # Lf - Lr and 2 Lw (Table 2, errata E1)
        m = np.arange(len(g))
        np.testing.assert_allclose(g["f_hz"], (2 * m + 1) * v_kmh / 3.6 / (2 * spacing), rtol=1e-9)
        assert g["f_hz"].max() <= 25.0 < (2 * len(g) + 1) * v_kmh / 3.6 / (2 * spacing)
        assert (g["near_mode"] == ((g["f_hz"] - 15.12).abs() <= 1.6)).all()
    assert sorted(set(t3["v_kmh"])) == [180.0, 270.0, 300.0]

    # the claims report: every claim, the verdicts the claims table expects, and the F values
    # (validation's own grids) equal to Fig. 13's (the figure's grids) to the 4 digits printed
    claims = load_claims()
    val = pd.read_csv(res / "validation.csv")
    assert list(val["id"]) == list(claims["id"])
    # claims.csv's expected outcome is at the default reading of the readings scan (errata R),
    # which the report carries beside the pipeline's own evaluation
    expected = claims["expected"].map({"reproduced": "pass", "not reproduced": "fail"})
    assert list(val["default_status"]) == list(expected)
    assert set(val["status"]) <= {"pass", "fail"}
    for claim, body in (("F_rigid_298", "rigid"), ("F_flexible_298", "flexible")):
        ours = float(val.set_index("id").loc[claim, "our_value"])
        fig = f13[(f13["body"] == body) & (f13["point"] == "F") & (f13["v_m_s"] == 83.0)]["index"]
        half_unit = 0.5 * 10.0 ** (np.floor(np.log10(abs(ours))) - 3)
        assert abs(ours - fig.item()) <= half_unit * (1 + 1e-6), claim


def test_rerun_with_nothing_changed_does_nothing(run):
    proc = _snakemake(run, "--configfile", "reduced.yaml", "-n")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_forcerun_one_figure_redraws_that_figure_only(run):
    # --forcerun fig09 with the default target reruns fig09's own rule (not its batch, not the
    # other items: the batch's files are up to date for the items' rules), nothing else; the
    # data it writes are the same bytes
    before = (run / "results" / "data" / "fig09.csv").read_bytes()
    proc = _snakemake(run, "--configfile", "reduced.yaml", "--forcerun", "fig09")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert _jobs(proc) == {"fig09"}, _jobs(proc)
    assert (run / "results" / "data" / "fig09.csv").read_bytes() == before
    # and after it, the default target (the batches again) has nothing to do
    proc = _snakemake(run, "--configfile", "reduced.yaml", "-n")
    assert proc.returncode == 0 and _jobs(proc) == set(), _jobs(proc)


@pytest.mark.parametrize(
    "args, expected",
    [
        # an item's rule or file named as the target or in --forcerun / --until: its own rule
        (("fig13", "--forcerun", "fig13"), {"fig13"}),
        (("--forcerun", "fig13"), {"fig13"}),
        (("--forcerun", "results/figures/fig03.png"), {"fig03"}),
        (("results/figures/fig06.png", "--forcerun", "fig06"), {"fig06"}),
        (("--forcerun", "fig04", "fig14"), {"fig04", "fig14"}),
        (("--forcerun", "fig16"), {"fig16"}),
        (("--forcerun", "ride_sweeps"), {"ride_sweeps"}),
        (("results/intermediate/ride_sweeps.csv", "--forcerun", "ride_sweeps"), {"ride_sweeps"}),
        (("--until", "fig12", "--forcerun", "fig12", "fig13"), {"fig12"}),
        # the batches themselves
        (("--forcerun", "figures"), {"figures"}),
    ],
)
def test_the_rule_named_is_the_rule_that_runs(run, args, expected):
    # Oracle: the job table of a dry run after the full run (nothing else is out of date)
    proc = _snakemake(run, "--configfile", "reduced.yaml", "-n", *args)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert _jobs(proc) == expected, (args, _jobs(proc))


def test_item_targets_are_up_to_date_after_the_batches(run):
    # the items' rules share their batch's inputs and params: nothing to do for them
    for target in ("fig09", "fig13", "table3", "results/figures/fig05.png"):
        proc = _snakemake(run, "--configfile", "reduced.yaml", "-n", target)
        assert proc.returncode == 0, proc.stderr[-3000:]
        assert _jobs(proc) == set(), (target, _jobs(proc))


def test_list_rules_names_every_item_and_batch():
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--list-rules"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=HANG_GUARD_S,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    listed = set(re.findall(r"^(\w+)", proc.stdout, flags=re.MULTILINE))
    items = FIGURES + ["fig16", "table3", "errata", "ride_sweeps"]
    assert set(items + ["figures"]) <= listed


@pytest.mark.parametrize(
    "bad, key",
    [
        ("coherence: partly\n", "coherence"),
        ("grid: {max_panel_hz: 0.5, relative_panel: 0.1, order: 0, refine: 5}\n", "order"),
        ("psd: {v_kmh: 300.0, f_min_hz: 0.5, f_max_hz: 25.0, f_hz: 3}\n", "f_hz"),
    ],
)
def test_bad_config_value_fails_naming_the_key(tree, bad, key):
    (tree / "bad.yaml").write_text(bad)
    proc = _snakemake(tree, "--configfile", "bad.yaml", "-n")
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "validat" in out.lower() and key in out, out[-2000:]


def test_config_schema_and_library_agree():
    # Oracle: the library's own name tables; the schema's enums are written by hand.
    import numpy as np
    import yaml

    from railride import track
    from railride.replication.context import Context
    from railride.ride import DEFINITIONS, speed_grid

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    props = schema["properties"]
    assert set(props["ride_index"]["enum"]) == set(DEFINITIONS)
    assert set(props["coherence"]["enum"]) == set(track.COHERENCE_MODELS)
    assert set(props["spectrum"]["anyOf"][0]["enum"]) == set(track.SPECTRUM_NAMES)
    # the claims tests (Context defaults) and the workflow's validation use the same speeds
    s = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["ride"]["speeds"]
    np.testing.assert_array_equal(
        Context().speeds_m_s,
        speed_grid(s["min_m_s"], s["max_m_s"], s["step_m_s"], s["include_m_s"]),
    )


@pytest.fixture(scope="module")
def report_page(run):
    """results/report.html of the reduced run, open in headless Chromium (1280 x 900 px)."""
    pytest.importorskip("playwright.sync_api", reason="Playwright not installed")
    from railride.explore.testing import find_chromium, launch_chromium

    executable = find_chromium()
    if executable is None:
        pytest.skip("no Chromium browser on this machine (apt-get install chromium)")
    report = run / "results" / "report.html"
    proc = _snakemake(run, "--configfile", "reduced.yaml", "--report", str(report))
    assert proc.returncode == 0, proc.stderr[-3000:]
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = launch_chromium(pw, executable)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.goto(report.as_uri())
        page.wait_for_selector(".prose h1", timeout=120_000)
        page.root = run  # the tree the report was made in
        yield page
        browser.close()


def test_report_opens_with_its_title_in_view(report_page):
    # The report template centres the landing page in a window-high box: a page taller than
    # the window cannot be scrolled to its top (the title sat at y = -4,631 px).
    box = report_page.locator(".prose h1").first.bounding_box()
    assert box is not None and 0 <= box["y"] and box["y"] + box["height"] <= 900
    assert "replication of a Shinkansen series-100" in report_page.locator(".prose h1").inner_text()
    landing = report_page.locator(".prose").first
    last = landing.locator("pre").last.bounding_box()  # the rerun commands close the page
    assert last is not None and last["y"] + last["height"] <= 900
    text = landing.inner_text()
    assert "statements of the paper checked" in text and "verdict table" in text


def test_report_has_no_rst_system_message(report_page):
    # docutils renders an RST error (e.g. |x| read as a substitution) as a "System Message"
    assert "System Message" not in report_page.content()
    captions = report_page.evaluate("Object.values(results).map(r => r.caption || '')")
    assert captions and not [c for c in captions if "system-message" in c or "System Message" in c]


def _menu_home(nav) -> None:
    home = nav.locator("nav ol li a").first  # the breadcrumb's home icon, once off the top
    if home.count():
        home.click()


def test_report_reaches_every_section_and_item(report_page):
    # Oracle: the report's own index (its `categories` and `results` objects): every category
    # and subcategory is reached from the menu and shows every one of its items (their labels).
    page = report_page
    categories = page.evaluate("categories")
    labels = page.evaluate(
        "Object.fromEntries(Object.entries(results).map(([k, r]) => [k, r.labels]))"
    )
    assert {"Figures", "Tables", "Validation"} <= set(categories)
    nav = page.locator("nav").first
    for category, subcategories in categories.items():
        for sub, items in subcategories.items():
            _menu_home(nav)
            nav.get_by_text(category, exact=True).click()
            if len(subcategories) > 1:  # a single subcategory opens directly
                nav.get_by_text(sub, exact=True).click()
            nav.locator("a[iconname=eye]").first.wait_for()
            shown = nav.inner_text()
            for item in items:
                missing = [v for v in (labels[item] or {}).values() if str(v) not in shown]
                assert not missing, (category, sub, item, missing)
    # the verdict table is an item of its own, one row a claim
    _menu_home(nav)
    nav.get_by_text("Validation", exact=True).click()
    nav.locator("tr", has_text="verdict").locator("a[iconname=eye]").click()
    frame = page.frame_locator("iframe").first
    frame.locator("table").wait_for()
    n_claims = len(pd.read_csv(page.root / "results" / "report" / "verdict.csv"))
    assert n_claims > 0 and frame.locator("tbody tr").count() == n_claims

"""Measured ride records (railride.records, railride comfort --record): oracles and bad input.

Oracles: pure sines against the standard's weighting formula and ISO 8041-1 Annex B's
tabulated factors; a Gaussian record against its PSD-based values with the standard errors
computed from the PSD; a record written by ``simulate`` against what ``simulate`` computed.
"""

from __future__ import annotations

import gzip
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from railride import comfort, records, simulate
from railride import weighting_filters as wf
from railride.cli import main
from railride.datafiles import data_path


def _write(path, frame):
    frame.to_csv(path, index=False, float_format="%.12g")
    return path


def _sines(fs, seconds, parts):
    t = np.arange(round(fs * seconds)) / fs
    frame = pd.DataFrame({"t_s": t})
    for axis, (amp, f) in parts.items():
        frame[records.AXIS_COLUMNS[axis]] = amp * np.sin(2 * np.pi * f * t)
    return frame


def _table(name):
    table = pd.read_csv(data_path("standards/iso8041_1_annexB_design_goals.csv"))
    return table[table.weighting == name].set_index("band_number")["factor"]


# ------------------------------------------------------------------------------ sines
def test_sines_every_block_against_the_formula_and_iso8041_table(tmp_path):
    """Oracle: a sine of amplitude A at f has 5 s r.m.s. A |W(f)| / sqrt(2) in every block
    (whole periods per block) once the filters have settled: blocks 2 on (t >= 10 s; the
    slowest pole, the 0.4 Hz high-pass, has decayed by exp(-1.78 * 10) = 2e-8 by then).
    Tolerances: the digital filter's documented deviation from the analogue response at
    fs = 500 Hz, below fs/4 (<= 0.14 %, weighting_filters) -> rel 1.5e-3 against the formula;
    against ISO 8041-1 Annex B (4 significant digits: +-5e-4 relative at worst for 1.011) the
    same plus the rounding -> rel 2e-3. N_MV from the three percentiles by its definition
    (rel 1e-12)."""
    fs = 500.0
    parts = {"x": (0.1, 1.0), "y": (0.3, 10.0), "z": (0.5, 10.0)}
    path = _write(tmp_path / "sines.csv", _sines(fs, 60.0, parts))
    (ev,) = records.evaluate_file(path, variant="iso8041")
    blocks = ev.blocks.iloc[2:]
    names = {"x": "Wd", "y": "Wd", "z": "Wb"}
    table_band = {1.0: 0, 10.0: 10}
    for axis, (amp, f) in parts.items():
        col = f"a_{axis}_{names[axis].lower()}_m_s2"
        formula = amp / math.sqrt(2) * abs(comfort.weighting(names[axis], f, "iso8041"))
        np.testing.assert_allclose(blocks[col], formula, rtol=1.5e-3)
        tabulated = amp / math.sqrt(2) * _table(names[axis])[table_band[f]]
        np.testing.assert_allclose(blocks[col], tabulated, rtol=2e-3)
        # the digital filter's own response: exact steady state (rel 1e-6)
        digital = formula * (1 + wf.response_error(names[axis], fs, [f], "iso8041")[0][0])
        np.testing.assert_allclose(blocks[col], digital, rtol=1e-6)
    v = ev.values
    expected = 6 * math.sqrt(v["a_XP95"][0] ** 2 + v["a_YP95"][0] ** 2 + v["a_ZP95"][0] ** 2)
    assert v["N_MV"][0] == pytest.approx(expected, rel=1e-12)
    assert v["N_MVZ"][0] == pytest.approx(6 * v["a_ZP95"][0], rel=1e-12)


def test_sines_en12299_wb_and_iso2631_quantities(tmp_path):
    """Oracle: the standard's formulas for a 1 Hz lateral and a 6.4 Hz vertical sine (whole
    periods in 5 s), EN 12299 Wb constants: a_YP95 = A|Wd(1)|/sqrt(2), a_ZP95 = A|Wb(6.4)|/
    sqrt(2) (the 95th percentile of equal blocks, the first block's start-up excluded by
    periodic=True; rel 1.5e-3 as above), Cc_max the same value; ISO 2631-1: a_w_z = A|Wk|/sqrt(2),
    the crest factor of a sine sqrt(2) (the peak of the sampled sine within cos(pi f/fs) of the
    true one: rel 1e-3), VDV = (3/8 A_w^4 T)^(1/4) for a weighted sine of amplitude A_w over T
    (rel 4e-3, four times the amplitude tolerance), a_w = a_w_z with only z and y... (k = 1)."""
    fs, seconds = 400.0, 120.0
    parts = {"y": (0.3, 1.0), "z": (0.5, 6.4)}
    path = _write(tmp_path / "sines.csv.gz", _sines(fs, seconds, parts))
    (ev,) = records.evaluate_file(path, periodic=True)
    v = ev.values
    wd = abs(comfort.weighting("Wd", 1.0))
    wb = abs(comfort.weighting("Wb", 6.4, "en12299"))
    wk = abs(comfort.weighting("Wk", 6.4))
    assert v["a_YP95"][0] == pytest.approx(0.3 * wd / math.sqrt(2), rel=1.5e-3)
    assert v["a_ZP95"][0] == pytest.approx(0.5 * wb / math.sqrt(2), rel=1.5e-3)
    assert v["Cc_z_max"][0] == pytest.approx(0.5 * wb / math.sqrt(2), rel=1.5e-3)
    assert v["a_w_z"][0] == pytest.approx(0.5 * wk / math.sqrt(2), rel=1.5e-3)
    assert v["a_w_y"][0] == pytest.approx(0.3 * wd / math.sqrt(2), rel=1.5e-3)
    assert v["a_w"][0] == pytest.approx(math.hypot(v["a_w_y"][0], v["a_w_z"][0]), rel=1e-12)
    assert v["crest_factor_z"][0] == pytest.approx(math.sqrt(2), rel=1e-3)
    aw = 0.5 * wk
    assert v["VDV_z"][0] == pytest.approx((3 / 8 * aw**4 * seconds) ** 0.25, rel=4e-3)
    assert "N_MV" not in v and "a_XP95" not in v
    assert v["N_MVY"][0] == pytest.approx(6 * v["a_YP95"][0], rel=1e-12)
    # Sperling: the record's spectrum, comfort.sperling_wz_time's hand-checked form
    assert v["Wz_z"][0] == pytest.approx((50 * comfort.sperling_b(6.4)) ** 0.3, rel=1e-4)


# --------------------------------------------------------------------------- Gaussian
def _gaussian_record(fs, seconds, psd_fn, seed):
    """A periodic Gaussian record with one-sided PSD psd_fn(f): complex Gaussian lines."""
    n = round(fs * seconds)
    f = np.fft.rfftfreq(n, 1 / fs)
    g = psd_fn(f)
    g[0] = 0.0
    rng = np.random.default_rng(seed)
    coef = np.sqrt(g * fs * n / 4) * (
        rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)
    )
    return np.fft.irfft(coef, n), f, g


def test_gaussian_record_against_psd_with_standard_errors():
    """Oracle: the PSD. A 1-hour periodic Gaussian record at 200 Hz (seed 3) with a smooth
    car-body-like PSD. (1) The mean of the 720 block mean squares estimates int |W|^2 G df
    with standard error sqrt(var/720), var = (1/T_b) int (|W|^2 G)^2 df (T_b = 5 s; Bendat &
    Piersol). (2) The 95th percentile of the block r.m.s. values estimates the PSD-based
    a_p95 of comfort.p95_from_psd (chi2 with nu = 2 B_e T_b) with the order-statistic standard
    error sqrt(p (1-p) / n) / f(q) (f the chi2 density of the r.m.s. at q). Each agrees within
    4.4 standard errors: false-failure probability 4 x 1.1e-5 < 1e-4 for the four
    comparisons (normal approximation). Filter deviation at 200 Hz below 50 Hz < 0.6 %,
    content above 50 Hz nil here; and the chi2 approximation's own error (0.5 %, docs) are
    both below one standard error (~1 %), added to the tolerance."""
    fs, seconds = 200.0, 3600.0

    def psd(f):
        return 0.02 / (1 + ((f - 1.2) / 0.6) ** 2) + 0.004 / (1 + ((f - 9.0) / 2.0) ** 2)

    rec = {}
    for axis, seed in (("y", 3), ("z", 4)):
        x, f, g = _gaussian_record(fs, seconds, psd, seed)
        rec[axis] = x
    r = records.Record("g", 0.0, fs, rec)
    ev = records.evaluate(r, periodic=True)
    nb = len(ev.blocks)
    assert nb == 720
    for axis, name in (("y", "Wd"), ("z", "Wb")):
        gw = np.abs(comfort.weighting(name, f, "en12299")) ** 2 * g
        ms_psd = np.trapezoid(gw, f)
        var = np.trapezoid(gw**2, f) / comfort.BLOCK_S
        blocks = ev.blocks[f"a_{axis}_{name.lower()}_m_s2"].to_numpy()
        se_mean = math.sqrt(var / nb)
        assert abs(np.mean(blocks**2) - ms_psd) < 4.4 * se_mean + 6e-3 * 2 * ms_psd
        p95 = comfort.p95_from_psd(f, g, name, "gaussian", variant="en12299")
        be = comfort.effective_bandwidth(f, g, name, variant="en12299")
        nu = 2 * be * comfort.BLOCK_S
        q = p95 / math.sqrt(ms_psd)  # in units of the r.m.s.
        dens = stats.chi2.pdf(nu * q * q, nu) * 2 * nu * q / math.sqrt(ms_psd)
        se_p95 = math.sqrt(0.05 * 0.95 / nb) / dens
        measured = ev.values[f"a_{axis.upper()}P95"][0]
        assert abs(measured - p95) < 4.4 * se_p95 + (6e-3 + 5e-3) * p95, (axis, measured, p95)


# ----------------------------------------------------------------------- simulate's record
def test_comfort_of_a_simulate_record_gives_what_simulate_computed(tmp_path):
    """Oracle: simulate's own evaluation (simulate.comfort_time) of the run it wrote. The
    record file holds 10 significant digits (rel 5e-10 per sample), and both evaluations run
    the same filters in periodic steady state (the mean removed here is filtered out exactly
    by the double zero at DC), so they agree to rel 1e-7."""
    from railride.model import build_model
    from railride.parameters import load_points, load_vehicle
    from railride.track import fra_class

    vehicle = load_vehicle(data_path("vehicles/shinkansen100.csv"))
    model = build_model(vehicle)
    points = load_points(data_path("vehicles/shinkansen100_points.csv"), vehicle)
    run = simulate.run_track(
        model, fra_class(6), 250 / 3.6, {k: points[k] for k in ("A", "F")}, record_s=60.0, seed=5
    )
    path = tmp_path / "run.csv.gz"
    simulate.write_run(run, path)
    evs = records.evaluate_file(path, periodic=True)
    expected = simulate.comfort_time(run).set_index("point")
    assert [e.point for e in evs] == ["A", "F"]
    for e in evs:
        assert e.values["a_ZP95"][0] == pytest.approx(expected.loc[e.point, "a_zp95"], rel=1e-7)
        assert e.values["N_MVZ"][0] == pytest.approx(expected.loc[e.point, "n_mvz"], rel=1e-7)
        assert e.values["Cc_z_max"][0] == pytest.approx(expected.loc[e.point, "cc_max"], rel=1e-7)
        assert e.values["Wz_z"][0] == pytest.approx(expected.loc[e.point, "sperling_wz"], rel=1e-7)
        assert e.values["fs_hz"][0] == pytest.approx(run.fs_hz, rel=1e-9)


# --------------------------------------------------------------------------------- CLI
def test_cli_comfort_writes_tables_and_figure(tmp_path, capsys):
    """The command writes the tidy summary (point,quantity,value,unit), the block table and
    the figure with its data; the values are those of the library call."""
    path = _write(
        tmp_path / "r.csv", _sines(200.0, 30.0, {"x": (0.2, 1.0), "y": (0.2, 2.0), "z": (0.4, 5.0)})
    )
    out, blocks, fig = tmp_path / "c.csv", tmp_path / "b.csv", tmp_path / "f.png"
    rc = main(
        [
            "comfort",
            "--record",
            str(path),
            "--out",
            str(out),
            "--out-blocks",
            str(blocks),
            "--out-figure",
            str(fig),
        ]
    )
    assert rc == 0
    table = pd.read_csv(out)
    assert list(table.columns) == ["point", "quantity", "value", "unit"]
    (ev,) = records.evaluate_file(path)
    got = table.set_index("quantity")["value"]
    for key in (
        "N_MV",
        "a_XP95",
        "a_YP95",
        "a_ZP95",
        "Cc_x_max",
        "Cc_y_max",
        "Cc_z_max",
        "Wz_y",
        "Wz_z",
        "a_w",
        "VDV_z",
        "crest_factor_z",
    ):
        assert got[key] == pytest.approx(ev.values[key][0], rel=1e-9)
    assert len(pd.read_csv(blocks)) == 6
    assert (
        fig.is_file() and (tmp_path / "f_cc.csv").is_file() and (tmp_path / "f_psd.csv").is_file()
    )
    assert "N_MV" in capsys.readouterr().err


# --------------------------------------------------------------------------- bad input
def _text(tmp_path, name, text, gz=False):
    p = tmp_path / name
    if gz:
        with gzip.open(p, "wt") as h:
            h.write(text)
    else:
        p.write_text(text)
    return p


def _uniform(n=2000, fs=100.0, cols=("accel_z_m_s2",), point=None):
    lines = [",".join((["point"] if point else []) + ["t_s", *cols])]
    for k in range(n):
        lines.append(
            ",".join(([point] if point else []) + [f"{k / fs:.10g}"] + ["0.01"] * len(cols))
        )
    return lines


def _edit(lines, row, col, value):
    """Replace data row ``row`` (1-based), column index ``col``."""
    cells = lines[row].split(",")
    cells[col] = value
    out = list(lines)
    out[row] = ",".join(cells)
    return out


BAD = {
    "missing_file": (None, r"'nofile.csv'.*no such file"),
    "empty_file": ("", r"'bad.csv'.*empty"),
    "header_only": ("t_s,accel_z_m_s2\n", r"'bad.csv'.*header but no rows"),
    "no_time": ("time,accel_z_m_s2\n0,1\n", r"'bad.csv'.*no column 't_s'"),
    "no_accel": ("t_s,speed\n0,1\n", r"'bad.csv'.*no acceleration column"),
    "roll_only": ("t_s,roll_accel_rad_s2\n0,1\n", r"'bad.csv'.*no acceleration column.*roll"),
    "duplicate": (
        "t_s,accel_z_m_s2,accel_z_m_s2\n0,1,1\n",
        r"'bad.csv', column 'accel_z_m_s2'.*more than once",
    ),
    "text_cell": (
        "\n".join(_edit(_uniform(), 7, 1, "abc")),
        r"'bad.csv', column 'accel_z_m_s2', row 7.*'abc' is not a number",
    ),
    "empty_cell": (
        "\n".join(_edit(_uniform(), 12, 1, "")),
        r"'bad.csv', column 'accel_z_m_s2', row 12.*empty or NaN",
    ),
    "nan_cell": (
        "\n".join(_edit(_uniform(), 30, 1, "nan")),
        r"'bad.csv', column 'accel_z_m_s2', row 30.*empty or NaN",
    ),
    "inf_cell": (
        "\n".join(_edit(_uniform(), 40, 1, "inf")),
        r"'bad.csv', column 'accel_z_m_s2', row 40.*not finite",
    ),
    "bad_time": (
        "\n".join(_edit(_uniform(), 9, 0, "x")),
        r"'bad.csv', column 't_s', row 9.*'x' is not a number",
    ),
    "time_backwards": (
        "\n".join(_edit(_uniform(), 50, 0, "0.2")),
        r"'bad.csv', column 't_s', row 50.*strictly increasing",
    ),
    "gap": (
        "\n".join(_uniform()[:100] + _uniform()[120:]),
        r"'bad.csv', column 't_s', row 100.*a gap of 0.21 s",
    ),
    "jitter": (
        "\n".join(_edit(_uniform(), 200, 0, "1.9905")),
        r"'bad.csv', column 't_s', row 200.*a step of",
    ),
    "too_short": (
        "\n".join(_uniform(400)),
        r"'bad.csv', column 't_s'.*400 samples.*shorter than one 5 s block",
    ),
    "rate_too_low": (
        "\n".join(_uniform(400, 40.0)),
        r"'bad.csv', column 't_s'.*40 Hz is too low.*fs >= 64 Hz",
    ),
    "one_sample": ("t_s,accel_z_m_s2\n0,1\n", r"'bad.csv', column 't_s'.*1 sample"),
    "empty_point": (
        "\n".join(_edit(_uniform(point="A"), 5, 0, "")),
        r"'bad.csv', column 'point', row 5.*empty",
    ),
    "point_gap": (
        "\n".join(
            _uniform(point="A")[:1]
            + _uniform(point="A")[1:700]
            + _uniform(point="B")[1:]
            + _uniform(point="A")[720:]
        ),
        r"'bad.csv', column 't_s' \(point 'A'\), row 2700.*gap",
    ),
    "not_gzip": ("gz-not", r"'bad.csv.gz'.*cannot be read"),
    "lateral_text": (
        "\n".join(_edit(_uniform(cols=("accel_y_m_s2", "accel_z_m_s2")), 3, 1, "1,5")),
        r"'bad.csv'.*not a CSV table.*line 4",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_records_name_file_column_row(tmp_path, monkeypatch, case):
    """Every bad record is refused with a message naming the file (and the column and row
    where there is one); the CLI turns it into one line on stderr and exit status 2."""
    monkeypatch.chdir(tmp_path)
    text, pattern = BAD[case]
    if text is None:
        name = "nofile.csv"
    elif case == "not_gzip":
        name = "bad.csv.gz"
        (tmp_path / name).write_text(text)
    else:
        name = "bad.csv"
        (tmp_path / name).write_text(text + ("\n" if text else ""))
    with pytest.raises(ValueError, match=pattern):
        records.read_records(name)


def test_bad_record_cli_one_line_rc2(tmp_path, capsys):
    """CLI: rc 2 and one line naming the file, column and row."""
    p = _text(tmp_path, "r.csv", "\n".join(_edit(_uniform(), 7, 1, "abc")) + "\n")
    assert main(["comfort", "--record", str(p)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "column 'accel_z_m_s2', row 7" in err[0]


def test_gzip_record_reads_like_plain(tmp_path):
    """The same table gzip-compressed gives the same evaluation (exact)."""
    lines = "\n".join(_uniform(1000, 200.0, ("accel_y_m_s2",))) + "\n"
    a = records.evaluate_file(_text(tmp_path, "a.csv", lines))[0].values
    b = records.evaluate_file(_text(tmp_path, "a.csv.gz", lines, gz=True))[0].values
    assert a == b

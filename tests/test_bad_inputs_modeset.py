"""Bad mode-set and equipment files: refused with a message naming the file, mode and node.

Oracle: the documented contract of railride.modeset (read_mode_csv, read_mode_uff, ModeSet's
checks) and railride.equipment.load_equipment. Each case changes one thing in a good file
written by the test, so the good file is the control (it loads).
"""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import VEHICLE_CSV
from railride.equipment import load_equipment
from railride.modeset import load_mode_set, sample_beam_modes, write_mode_csv, write_mode_uff
from railride.parameters import ParameterError


@pytest.fixture(scope="module")
def good(vehicle):
    return sample_beam_modes(vehicle, np.linspace(0, vehicle.L, 8), [-1.69, 0.0, 1.69])


def _csv(tmp_path, good, change=None):
    p = tmp_path / "modes.csv"
    write_mode_csv(good, p)
    if change is not None:
        t = pd.read_csv(p, dtype=str, keep_default_na=False)
        t = change(t)
        t.to_csv(p, index=False)
    return p


def _set(t, row, col, value):
    t.loc[row, col] = value
    return t


CSV_CASES = {
    "missing column": (lambda t: t.drop(columns="w"), r"missing column\(s\) \['w'\]"),
    "text frequency": (lambda t: _set(t, 0, "f_hz", "fast"), r"row 2 .*'f_hz' = 'fast'"),
    "nan shape": (lambda t: _set(t, 3, "w", "nan"), r"row 5 \(mode 'b1', node '4'\): 'w'"),
    "frequency differs in a mode": (
        lambda t: _set(t, 2, "f_hz", "9.0"),
        r"row 4, mode 'b1': 'f_hz' = '9.0' differs",
    ),
    "negative frequency": (
        lambda t: t.assign(f_hz=np.where(t["mode"] == "t1", "-13.4", t["f_hz"])),
        r"mode 't1': f_hz = -13.4: expected a finite frequency > 0",
    ),
    "zeta of 1": (
        lambda t: t.assign(zeta=np.where(t["mode"] == "b2", "1.0", t["zeta"])),
        r"mode 'b2': zeta = 1.0: expected 0 <= zeta < 1",
    ),
    "zero modal mass": (
        lambda t: t.assign(modal_mass=np.where(t["mode"] == "b1", "0", t["modal_mass"])),
        r"mode 'b1': modal mass = 0.0: expected a finite mass > 0",
    ),
    "all-zero shape": (
        lambda t: t.assign(w=np.where(t["mode"] == "b2", "0", t["w"])),
        r"mode 'b2': the shape is zero at every node",
    ),
    "node missing from one mode": (
        lambda t: t.drop(index=t.index[(t["mode"] == "t1") & (t["node"] == "5")]),
        r"mode 't1', node 5: expected the same nodes in every mode",
    ),
    "node twice in a mode": (
        lambda t: _set(t, 1, "node", "1"),
        r"mode 'b1': node 1 appears twice",
    ),
    "node moved in one mode": (
        lambda t: _set(t, t.index[(t["mode"] == "b2") & (t["node"] == "7")][0], "x_m", "99"),
        r"mode 'b2', node 7: position .* differs",
    ),
    "two nodes at one position": (
        lambda t: t.assign(
            x_m=np.where(t["node"] == "2", t["x_m"].iloc[0], t["x_m"]),
            y_m=np.where(t["node"] == "2", t["y_m"].iloc[0], t["y_m"]),
        ),
        r"nodes 1 and 2 share the position x = 0, y = -1.69 m",
    ),
    "nodes on one line": (
        lambda t: t.assign(x_m=t["node"], y_m="0.0"),
        r"nodes span no area \(all on one line\)",
    ),
    "non-integer node": (lambda t: _set(t, 0, "node", "1.5"), r"row 2: 'node' = '1.5'"),
    "bad mode name": (
        lambda t: t.assign(mode=np.where(t["mode"] == "b1", "first bending", t["mode"])),
        r"mode name 'first bending': expected letters, digits",
    ),
    "only rigid-body modes": (
        lambda t: t.assign(f_hz="0.0001"),
        r"no flexible modes \(after dropping rigid-body modes\)",
    ),
    "no rows": (lambda t: t.iloc[0:0], r"no rows"),
}


@pytest.mark.parametrize("case", sorted(CSV_CASES))
def test_bad_mode_csv(tmp_path, good, case):
    assert load_mode_set(_csv(tmp_path, good)).n_modes == 3  # the control
    change, match = CSV_CASES[case]
    p = _csv(tmp_path, good, change)
    with pytest.raises(ParameterError, match=match) as err:
        load_mode_set(p)
    assert str(p) in str(err.value)


def _uff_text(tmp_path, good):
    p = tmp_path / "modes.unv"
    write_mode_uff(good, p)
    return p, p.read_text()


def test_bad_uff_files(tmp_path, good):
    p, text = _uff_text(tmp_path, good)
    assert load_mode_set(p).n_modes == 3  # the control
    blocks = text.split("    -1\n    -1\n")  # dataset 2411, then each 55
    cases = {
        "garbage": ("this is not a universal file\n", r"not a readable UFF file|no node"),
        "no modes": (blocks[0] + "    -1\n", r"no mode shapes \(UFF dataset 55\)"),
        "no nodes": ("    -1\n" + blocks[1], r"no node positions \(UFF dataset 2411 or 15\)"),
        "complex eigenvalue": (
            text.replace(
                "         1         2         2         8",
                "         1         3         2         8",
                1,
            ),
            r"dataset 55 'mode1': analysis type 3: expected 2 \(normal mode\)",
        ),
        "node without position": (
            text.replace(
                "\n         1         0         0         1\n",
                "\n       901         0         0         1\n",
                1,
            ),
            r"dataset 55 'mode1', node 1: no position in dataset 2411/15",
        ),
    }
    for name, (content, match) in cases.items():
        bad = tmp_path / f"{name.replace(' ', '_')}.unv"
        bad.write_text(content)
        with pytest.raises(ParameterError, match=match) as err:
            load_mode_set(bad)
        assert str(bad) in str(err.value), name
    with pytest.raises(ParameterError, match="file not found"):
        load_mode_set(tmp_path / "absent.unv")


EQ_GOOD = "name,x_m,y_m,mass_kg,k_n_m,c_ns_m\ntransformer,12.25,0,3000,8.5e6,3e4\n"
EQ_CASES = {
    "missing column": (EQ_GOOD.replace(",c_ns_m", ""), r"missing column\(s\) \['c_ns_m'\]"),
    "zero mass": (EQ_GOOD.replace(",3000,", ",0,"), r"mass_kg = 0.0: expected > 0 kg"),
    "negative stiffness": (EQ_GOOD.replace("8.5e6", "-1"), r"k_n_m = -1.0: expected > 0 N/m"),
    "negative damping": (EQ_GOOD.replace("3e4", "-3e4"), r"c_ns_m = -30000.0: expected >= 0"),
    "text mass": (
        EQ_GOOD.replace(",3000,", ",heavy,"),
        r"row 2, equipment 'transformer': 'mass_kg' = 'heavy'",
    ),
    "off the floor": (
        EQ_GOOD.replace(",0,3000", ",2.5,3000"),
        r"row 2, equipment 'transformer': y_m = 2.5",
    ),
    "beyond the body": (
        EQ_GOOD.replace("12.25", "30"),
        r"x_m = 30.0: expected a position on the car body",
    ),
    "duplicate name": (
        EQ_GOOD + EQ_GOOD.splitlines()[1] + "\n",
        r"row 3: equipment 'transformer' appears more than once",
    ),
    "bad name": (EQ_GOOD.replace("transformer", "main transformer"), r"name: expected letters"),
    "no rows": (EQ_GOOD.splitlines()[0] + "\n", r"no rows"),
    "infinite position": (EQ_GOOD.replace("12.25", "inf"), r"x_m = inf: expected a finite m"),
}


@pytest.mark.parametrize("case", sorted(EQ_CASES))
def test_bad_equipment_file(tmp_path, vehicle, case):
    p = tmp_path / "eq.csv"
    p.write_text(EQ_GOOD)
    assert len(load_equipment(p, vehicle)) == 1  # the control
    content, match = EQ_CASES[case]
    p.write_text(content)
    with pytest.raises(ParameterError, match=match) as err:
        load_equipment(p, vehicle)
    assert str(p) in str(err.value)


def test_cli_refuses_a_bad_mode_set_with_one_line(tmp_path, good):
    p = _csv(tmp_path, good, lambda t: _set(t, 3, "w", "nan"))
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "railride",
            "sweep",
            "--vehicle",
            str(VEHICLE_CSV),
            "--modes",
            str(p),
            "--points",
            "12.25,0",
            "--speeds-kmh",
            "300",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "node '4'" in out.stderr, out.stderr


def test_cli_refuses_a_point_outside_the_node_cloud(tmp_path, vehicle):
    ms = sample_beam_modes(vehicle, np.linspace(0, vehicle.L, 8), [-1.2, 0.0, 1.2])
    p = tmp_path / "m.csv"
    write_mode_csv(ms, p)
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "railride",
            "sweep",
            "--vehicle",
            str(VEHICLE_CSV),
            "--modes",
            str(p),
            "--points",
            "24.5,1.69",
            "--speeds-kmh",
            "300",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 2 and "outside the node cloud" in out.stderr, out.stderr


def test_sizes_are_refused_up_front(tmp_path, good, vehicle):
    """Sizes a user controls (the file, the number of modes, the tuning grid) are refused
    before the work, with what it would cost."""
    from railride import track
    from railride.absorber import MAX_RIDE_CELLS, ride_tuning_chart
    from railride.equipment import Equipment, mount_for
    from railride.modeset import MAX_FILE_BYTES, MAX_MODES, ModeSet

    big = tmp_path / "huge.csv"
    with big.open("wb") as fh:  # a sparse file: no disk used, nothing read
        fh.truncate(MAX_FILE_BYTES + 1)
    with pytest.raises(
        ParameterError, match=r"huge.csv: 268,435,457 bytes: expected a mode set of at most"
    ):
        load_mode_set(big)

    n = MAX_MODES + 1
    with pytest.raises(ParameterError, match=rf"{n} flexible modes: expected at most {MAX_MODES}"):
        ModeSet(
            tuple(f"m{k}" for k in range(n)),
            np.full(n, 10.0),
            np.full(n, 0.01),
            np.ones(n),
            good.node_ids,
            good.node_xy_m,
            np.ones((n, good.node_ids.size)),
        )

    from dataclasses import replace

    box = Equipment("box", 12.25, 0.0, 1000.0, *mount_for(1000.0, 8.0, 0.1))
    v = replace(vehicle, equipment=(box,))
    f = np.linspace(5, 10, 101)
    z = np.linspace(0.01, 0.3, MAX_RIDE_CELLS // 101 + 1)
    with pytest.raises(ValueError, match=r"101 x 20 = 2020 cells: expected at most 2000"):
        ride_tuning_chart(v, "box", {}, track.by_name("fra6"), [80.0], f, z)


def test_equipment_outside_the_node_cloud_is_refused(tmp_path, vehicle):
    """A mount on the floor (|y| <= width / 2) but beyond the nodes (|y| <= 1.2 m): refused by
    the model assembly with the equipment file and body named, not extrapolated."""
    from dataclasses import replace

    from railride.model import build_model

    ms = sample_beam_modes(vehicle, np.linspace(0, vehicle.L, 30), [-1.2, 0.0, 1.2])
    p = tmp_path / "eq.csv"
    p.write_text(EQ_GOOD.replace("12.25,0,", "12.25,1.5,"))
    bodies = load_equipment(p, vehicle)  # on the floor: the file itself is valid
    v = replace(vehicle, modes=(), mode_set=ms, equipment=bodies)
    with pytest.raises(
        ParameterError,
        match=r"eq.csv: row 2: equipment 'transformer' \(x = 12.25, y = 1.5 m\) lies outside",
    ):
        build_model(v)

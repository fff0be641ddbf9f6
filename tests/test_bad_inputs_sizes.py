"""Huge and wrong-kind files given as --modes, --equipment, --vehicle, --points-file (issue 22).

Oracle: the documented caps, each checked before the file is read: a mode set at most
railride.modeset.MAX_FILE_BYTES in both readers (called directly too) and within the memory
limit at CSV_BYTES_PER_ROW / UFF_BYTES_PER_BYTE; equipment at most railride.equipment.MAX_BODIES
bodies and MAX_FILE_BYTES; vehicle, analytic-modes and points tables at most
railride.parameters.MAX_TABLE_BYTES. Through the CLI each is rc 2 and one line naming the file,
its size or count and the limit. Large files are sparse (``truncate``), so they cost no disk.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from conftest import POINTS_CSV, VEHICLE_CSV
from railride import budget, equipment, modeset
from railride._checks import ParameterError
from railride.cli import main
from railride.parameters import MAX_TABLE_BYTES, load_vehicle


def _sparse(path, size):
    with open(path, "wb") as fh:
        fh.truncate(size)
    return path


def _sweep(capsys, *options, limit=()):
    argv = [*limit, "sweep", "--vehicle", str(VEHICLE_CSV), "--speeds-kmh", "200", *options]
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = [ln for ln in err.strip().splitlines() if not ln.startswith("railride: ")]
    assert len(lines) == 1, err
    return lines[0]


@pytest.fixture(scope="module")
def cloud(vehicle):
    return modeset.sample_beam_modes(
        vehicle, np.linspace(0, vehicle.L, 26), np.linspace(-1.69, 1.69, 5)
    )


# ------------------------------------------------------------------------------ mode sets
@pytest.mark.parametrize("suffix", [".csv", ".unv"])
def test_the_mode_set_cap_holds_in_both_readers_called_directly(tmp_path, suffix):
    path = _sparse(tmp_path / f"big{suffix}", modeset.MAX_FILE_BYTES + 1)
    read = modeset.read_mode_csv if suffix == ".csv" else modeset.read_mode_uff
    with pytest.raises(
        ParameterError,
        match=r"268,435,457 bytes: expected a mode set of at most 268,435,456 bytes \(256 MiB",
    ):
        read(path)


def test_a_mode_set_csv_above_the_memory_limit_is_refused_with_its_estimate(
    tmp_path, capsys, cloud
):
    path = tmp_path / "m.csv"
    modeset.write_mode_csv(cloud, path)
    rows = cloud.n_modes * cloud.node_ids.size
    size = path.stat().st_size
    nbytes = rows * modeset.CSV_BYTES_PER_ROW  # the estimate, rows from the mean line length
    with (
        budget.limits(max_memory_gb=nbytes / 2e9),
        pytest.raises(
            budget.ResourceError,
            match=rf"modes '{path}': needs about .* kB of memory \(about .* rows",
        ),
    ):
        modeset.read_mode_csv(path)
    with budget.limits(max_memory_gb=2 * nbytes / 1e9):  # twice the estimate: read
        assert modeset.read_mode_csv(path).n_modes == cloud.n_modes
    line = _sweep(capsys, "--modes", str(path), limit=("--max-memory-gb", "0.0001"))
    assert f"modes '{path}': needs about" in line and "above the limit of 100 kB" in line
    assert "export the floor nodes only" in line
    assert size > 0


def test_a_uff_mode_set_above_the_memory_limit_is_refused(tmp_path, cloud):
    path = tmp_path / "m.unv"
    modeset.write_mode_uff(cloud, path)
    est = modeset.UFF_BYTES_PER_BYTE * path.stat().st_size
    with (
        budget.limits(max_memory_gb=est / 2e9),
        pytest.raises(budget.ResourceError, match=rf"modes '{path}': needs about .* of UFF\)"),
    ):
        modeset.read_mode_uff(path)


def test_a_point_outside_the_node_box_is_refused_as_outside_the_cloud(cloud):
    for x, y in ((12.0, 1.8), (-0.5, 0.0), (30.0, 0.0), (12.0, -1.75)):
        with pytest.raises(ParameterError, match="lies outside the node cloud"):
            cloud.shape_at(x, y, "floor point")
    inside = cloud.shape_at(12.0, 1.69)  # on the box's edge, inside: interpolated
    assert np.all(np.isfinite(inside))


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (
            lambda p: _sparse(p, MAX_TABLE_BYTES + 1),
            ["1,048,577 bytes: expected a table", "at most 1,048,576 bytes"],
        ),
        (
            lambda p: p.write_text("t_s,accel_z_m_s2\n0,0.1\n0.01,0.2\n") and p,
            ["missing column(s) ['kind', 'order', 'f_hz', 'zeta']"],
        ),
        (lambda p: p.write_bytes(b"\x89PNG\xea\xff" * 100) and p, ["not a readable CSV table"]),
    ],
    ids=["2 MiB analytic table", "a record", "binary"],
)
def test_wrong_files_as_modes(tmp_path, capsys, make, words):
    path = make(tmp_path / "m.csv")
    line = _sweep(capsys, "--modes", str(path))
    for w in words:
        assert w in line, line


# ------------------------------------------------------------------------------ equipment
def _equipment(path, n):
    rows = "".join(f"e{k},{5 + k % 15},0,100,1e5,100\n" for k in range(n))
    path.write_text("name,x_m,y_m,mass_kg,k_n_m,c_ns_m\n" + rows)
    return path


def test_equipment_count_and_size_caps(tmp_path, capsys, vehicle):
    ok = _equipment(tmp_path / "ok.csv", equipment.MAX_BODIES)
    assert len(equipment.load_equipment(ok)) == equipment.MAX_BODIES  # the cap itself: read
    many = _equipment(tmp_path / "many.csv", equipment.MAX_BODIES + 1)
    line = _sweep(capsys, "--equipment", str(many))
    assert "501 bodies: expected at most 500" in line and "many.csv" in line
    big = _sparse(tmp_path / "big.csv", equipment.MAX_FILE_BYTES + 1)
    line = _sweep(capsys, "--equipment", str(big))
    assert "big.csv: 1,048,577 bytes: expected an equipment file of at most 1,048,576" in line
    bodies = equipment.load_equipment(ok)
    extra = equipment.Equipment("extra", 10.0, 0.0, 100.0, 1e5, 100.0)
    with pytest.raises(ParameterError, match=r"equipment = '501 bodies': expected at most 500"):
        replace(load_vehicle(VEHICLE_CSV), equipment=(*bodies, extra))


@pytest.mark.parametrize(
    ("content", "words"),
    [
        (b"\x89PNG\xea\xff" * 100, ["not a readable CSV table"]),
        (b"t_s,accel_z_m_s2\n0,0.1\n", ["missing column(s) ['name', 'x_m'"]),
    ],
    ids=["binary", "a record"],
)
def test_wrong_files_as_equipment(tmp_path, capsys, content, words):
    path = tmp_path / "e.csv"
    path.write_bytes(content)
    line = _sweep(capsys, "--equipment", str(path))
    for w in words:
        assert w in line, line


# ---------------------------------------------------------------- vehicle and points tables
def test_huge_vehicle_and_points_tables_are_refused_before_reading(tmp_path, capsys):
    big = _sparse(tmp_path / "car.csv", MAX_TABLE_BYTES * 5)
    rc = main(["sweep", "--vehicle", str(big), "--speeds-kmh", "200"])
    err = capsys.readouterr().err
    assert (
        rc == 2
        and "car.csv: 5,242,880 bytes: expected a table of columns ['symbol', 'value'" in err
    )
    pts = _sparse(tmp_path / "pts.csv", MAX_TABLE_BYTES + 1)
    rc = main(
        ["sweep", "--vehicle", str(VEHICLE_CSV), "--speeds-kmh", "200", "--points-file", str(pts)]
    )
    err = capsys.readouterr().err
    assert (
        rc == 2
        and "pts.csv: 1,048,577 bytes: expected a table of columns ['name', 'x_m', 'y_m']" in err
    )
    assert POINTS_CSV.stat().st_size < MAX_TABLE_BYTES

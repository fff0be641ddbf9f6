"""Shared fixtures: the paper's vehicle, flexible and rigid."""

from pathlib import Path

import pytest

from railride.model import build_model
from railride.parameters import load_points, load_vehicle

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
VEHICLE_CSV = DATA / "vehicles" / "shinkansen100.csv"
POINTS_CSV = DATA / "vehicles" / "shinkansen100_points.csv"


@pytest.fixture(scope="session")
def vehicle():
    return load_vehicle(VEHICLE_CSV)


@pytest.fixture(scope="session")
def points(vehicle):
    return load_points(POINTS_CSV, vehicle)


@pytest.fixture(scope="session")
def flexible(vehicle):
    return build_model(vehicle)


@pytest.fixture(scope="session")
def rigid(vehicle):
    return build_model(vehicle, 0, 0)


def wb_by_hand(f_hz, variant: str = "en12299"):
    """Wb from data/standards/en12299_wb_parameters.csv, written out independently of
    railride.comfort: the four stages in the row's own normalisation (EN 12299: the upward step
    -> K = 0.4 at DC; ISO 8041: -> 1 at high frequency, K = 1.024), multiplied out into one
    rational function of s (numpy.polymul) and evaluated by scipy.signal.freqs. Complex, at
    ``f_hz`` (Hz)."""
    import numpy as np
    import pandas as pd
    from scipy import signal

    p = (
        pd.read_csv(DATA / "standards" / "en12299_wb_parameters.csv")
        .set_index("variant")
        .loc[variant]
    )
    w = {k: 2 * np.pi * float(p[f"f{k}_hz"]) for k in range(1, 7)}
    q = {k: float(p[f"Q{k}"]) for k in (1, 2, 4, 5, 6)}
    stages = [
        ([1.0, 0.0, 0.0], [1.0, w[1] / q[1], w[1] ** 2]),  # band-limiting high-pass
        ([w[2] ** 2], [1.0, w[2] / q[2], w[2] ** 2]),  # band-limiting low-pass
        ([w[4] ** 2 / w[3], w[4] ** 2], [1.0, w[4] / q[4], w[4] ** 2]),  # a-v transition
    ]
    if p["step_form"] == "dc":  # K (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2)
        step = ([1 / w[5] ** 2, 1 / (q[5] * w[5]), 1.0], [1 / w[6] ** 2, 1 / (q[6] * w[6]), 1.0])
    else:  # K (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2)
        step = ([1.0, w[5] / q[5], w[5] ** 2], [1.0, w[6] / q[6], w[6] ** 2])
    stages.append((float(p["K"]) * np.asarray(step[0]), step[1]))
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in stages:
        num, den = np.polymul(num, b), np.polymul(den, a)
    return signal.freqs(num, den, worN=2 * np.pi * np.asarray(f_hz, dtype=float))[1]


def imported_vehicle(vehicle, n_elements: int = 56, n_bending: int = 4, n_torsion: int = 2):
    """The paper's car with an FE beam's mode set (railride.febeam, rigid-body modes dropped)
    and two bodies under the floor: a 3 t transformer at the centre on mounts of 8.5 Hz,
    zeta 0.1, and a 0.8 t tank off-centre on 12 Hz, zeta 0.05."""
    from dataclasses import replace

    from railride.equipment import Equipment, mount_for
    from railride.febeam import fe_mode_set

    table, _ = fe_mode_set(vehicle, n_elements, n_bending, n_torsion)
    bodies = (
        Equipment("transformer", 12.25, 0.0, 3000.0, *mount_for(3000.0, 8.5, 0.1)),
        Equipment("tank", 6.0, -0.8, 800.0, *mount_for(800.0, 12.0, 0.05)),
    )
    return replace(vehicle, modes=(), mode_set=table.to_mode_set("FE beam"), equipment=bodies)


@pytest.fixture(scope="session")
def imported(vehicle):
    """:func:`imported_vehicle`'s model (6 FE modes, 2 equipment bodies: 25 DOFs)."""
    return build_model(imported_vehicle(vehicle))

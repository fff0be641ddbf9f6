"""Write the example FE car body of data/vehicles/ (fe_car*): run from the repository root,

    .venv/bin/python workflow/scripts/make_fe_car.py

Not a workflow rule: it makes input data, once, deterministically on one machine (rerunning
it there rewrites the same bytes). Another CPU can change the bytes, not the car: the BLAS
kernels it picks move the flexible modes' last digits (~1e-10 relative), and bounce and pitch
share the eigenvalue 0, so the solver may return another basis of that pair (rigid-body
modes, dropped on reading). What it writes, and why:

* ``fe_car.csv``, ``fe_car_points.csv``: the series-100 car's parameters and floor points
  (copies; the rigid-body mass and inertias stay the vehicle file's).
* ``fe_car_modes.csv`` (the mode-set CSV) and ``fe_car_modes.unv`` (UFF 2411 + 55): the
  free-free modes of railride.febeam's beam of the car body, 28 elements (every floor point
  and spring seat of the paper lies on a node), 4 bending and 2 torsion modes plus the three
  rigid-body modes an FE export holds (dropped on reading), on 5 lines across the floor.
  EI and GJ are fitted so that a uniform beam would have the paper's 9.84 Hz first bending
  and 13.42 Hz first torsion; the mass is *not* uniform: per length 1 + 0.3 cos(2 pi x / L)
  times the mean (ends heavier: cabs, gangways, bogie frames' mountings), same total mass.
  Damping ratios: the paper's for the modes it lists, its last of each kind for the others.
* ``fe_car_equipment.csv``: a 3 t transformer at the floor centre, mounted by Den Hartog's
  rule (railride.equipment.den_hartog) against the first bending mode it meets there.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd

from railride.equipment import den_hartog, mount_for
from railride.febeam import fe_mode_set
from railride.io import write_csv
from railride.modeset import write_mode_csv, write_mode_uff
from railride.parameters import load_vehicle

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "src" / "railride" / "data" / "vehicles"
N_ELEMENTS = 28
TRANSFORMER = ("transformer", 12.25, 0.0, 3000.0)


def main() -> None:
    paper = load_vehicle(OUT / "shinkansen100.csv")
    x_mid = (np.arange(N_ELEMENTS) + 0.5) * paper.L / N_ELEMENTS
    profile = 1.0 + 0.3 * np.cos(2 * np.pi * x_mid / paper.L)
    table, _ = fe_mode_set(paper, N_ELEMENTS, 4, 2, mass_profile=profile)
    write_mode_csv(table, OUT / "fe_car_modes.csv")
    write_mode_uff(table, OUT / "fe_car_modes.unv")
    shutil.copyfile(OUT / "shinkansen100.csv", OUT / "fe_car.csv")
    shutil.copyfile(OUT / "shinkansen100_points.csv", OUT / "fe_car_points.csv")

    modes = table.to_mode_set("fe_car_modes.csv")
    name, x, y, mass = TRANSFORMER
    first = int(np.argmin(modes.f_hz))  # the first bending mode (below the first torsion)
    shape = modes.shape_at(x, y)[first]
    mu = mass * shape**2 / modes.modal_mass[first]
    ratio, zeta = den_hartog(mu)
    k, c = mount_for(mass, ratio * modes.f_hz[first], zeta)
    frame = pd.DataFrame(
        [{"name": name, "x_m": x, "y_m": y, "mass_kg": mass, "k_n_m": k, "c_ns_m": c}]
    )
    write_csv(frame, OUT / "fe_car_equipment.csv", float_format="%.6g")
    print(f"mu = {mu:.4f}: mounts {ratio * modes.f_hz[first]:.3f} Hz, zeta {zeta:.4f}")


if __name__ == "__main__":
    main()

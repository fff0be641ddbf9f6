"""Which uncertain inputs move the claims we do not reproduce? (docs/errata.md E13)

One-at-a-time changes of the model's uncertain inputs (and a few combinations), each evaluated
with the full claims table (``railride.replication.claims.evaluate_claims``, the workflow's speed grid)
and printed as a Markdown table: claims passing, and the values of the claims that matter.

Run:  .venv/bin/python docs/studies/claims_sensitivity.py [--processes 2]   (~20 s on 2 cores)

Some claims look at fixed frequency windows (the 15.12 Hz second bending, 7-12 Hz for the first
bending peak): under a mode-frequency change they still measure those windows.

A study, not a test and not part of the pipeline.
"""

from __future__ import annotations

import argparse
from multiprocessing import Pool

from railride.replication.claims import evaluate_claims
from railride.ride import speed_grid

SPEEDS = speed_grid(25.0, 110.0, 0.25, [83.0]).tolist()  # config/config.yaml ride.speeds
SHOWN = [
    "E_ratio_298",
    "worst_speed_298",
    "low_speed_no_effect",
    "F_rigid_298",
    "F_flexible_298",
    "F_ratio_298",
    "fig14_roll_10pct",
]
FIG15 = ["fig15_correlated_worst", "fig15_uncorrelated_lowest", "fig15_rigid_uncorrelated"]


def variants() -> list[tuple[str, dict]]:
    """(label, evaluate_claims config) pairs; the baseline first."""
    v: list[tuple[str, dict]] = [("baseline", {})]
    v += [
        (f"1st bending f = {f} Hz", {"overrides": {"bending1.f_hz": f}})
        for f in (9.0, 9.22, 9.5, 10.2)
    ]
    v += [
        (f"1st bending zeta = {z}", {"overrides": {"bending1.zeta": z}})
        for z in (0.006, 0.024, 0.05)
    ]
    v += [
        (f"bending_mass_ratio = {r}", {"overrides": {"bending_mass_ratio": r}}) for r in (0.5, 0.75)
    ]
    v += [
        (f"torsion_inertia_ratio = {r}", {"overrides": {"torsion_inertia_ratio": r}})
        for r in (0.25, 1.0)
    ]
    base = {
        "ks": 1.28e6,
        "cs": 2.255e4,
        "kp": 9.85e5,
        "cp": 3.92e4,
    }  # data/vehicles/shinkansen100.csv
    v += [
        (f"{k} x {fac}", {"overrides": {k: val * fac}})
        for k, val in base.items()
        for fac in (0.7, 1.4)
    ]
    v += [(f"y(D, F) = {y} m", {"point_overrides": {"D.y_m": y, "F.y_m": y}}) for y in (1.2, 1.5)]
    v += [
        (f"x(E, F) = {x} m", {"point_overrides": {"E.x_m": x, "F.x_m": x}})
        for x in (24.0, 23.0, 22.0)
    ]
    v += [(f"spectrum {s}", {"spectrum": s}) for s in ("fra5", "paper_table1")]
    v += [(f"index {d}", {"ride_definition": d}) for d in ("band_rms_4_20", "wb_rms_4_20")]
    v += [
        (
            "f = 9.22 Hz + bending_mass_ratio 0.75",
            {"overrides": {"bending1.f_hz": 9.22, "bending_mass_ratio": 0.75}},
        ),
        (
            "bending_mass_ratio 0.5 + zeta 0.024",
            {"overrides": {"bending_mass_ratio": 0.5, "bending1.zeta": 0.024}},
        ),
        (
            "bending_mass_ratio 0.5 + x(E, F) = 24 m",
            {
                "overrides": {"bending_mass_ratio": 0.5},
                "point_overrides": {"E.x_m": 24.0, "F.x_m": 24.0},
            },
        ),
        (
            "cp x 0.7 + torsion_inertia_ratio 1.0",
            {"overrides": {"cp": 0.7 * base["cp"], "torsion_inertia_ratio": 1.0}},
        ),
    ]
    return v


def run(item: tuple[str, dict]) -> list[str]:
    label, config = item
    t = evaluate_claims({"speeds_m_s": SPEEDS, **config}).set_index("id")
    cells = [label, str(int((t.status == "pass").sum()))]
    cells += [t.at[k, "our_value"] + ("" if t.at[k, "status"] == "pass" else " x") for k in SHOWN]
    cells.append("/".join("P" if t.at[k, "status"] == "pass" else "F" for k in FIG15))
    return cells


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--processes", type=int, default=2)
    args = parser.parse_args()
    with Pool(args.processes) as pool:
        rows = pool.map(run, variants())
    head = ["variant", "claims passing"] + SHOWN + ["fig15 (corr./uncorr./rigid)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for cells in rows:
        print("| " + " | ".join(cells) + " |")
    print()
    print("x: the claim fails. fig15: P pass, F fail.")


if __name__ == "__main__":
    main()

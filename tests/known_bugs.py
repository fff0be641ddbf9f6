"""Apply each bug of issue 15's audit to the sources, one at a time, and check that the named
tests fail (and that they pass again once it is reverted).

Not a test module (pytest does not collect it): a developer's check that the suite still
kills the plausible wrong models it was written against. Run from the repository root:

    .venv/bin/python tests/known_bugs.py            # prints the table of tests/README.md

Each bug is a one-line source edit; the file is restored in a ``finally`` block whatever
happens, and the script refuses to start on a working tree with uncommitted changes in src/.
About 1 minute on 2 cores.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "railride"

#: (bug, file, text, replacement, killing tests)
BUGS = [
    (
        "bending modal mass x0.9 (model assembly)",
        "model.py",
        "diag[m.name] = v.bending_mass_ratio * v.mc",
        "diag[m.name] = 0.9 * v.bending_mass_ratio * v.mc",
        [
            "tests/test_model.py::test_body_mass_matrix_is_the_kinetic_energy_of_a_uniform_body",
            "tests/test_frf.py::test_flexible_body_on_a_rigid_base_closed_form",
        ],
    ),
    (
        "torsion modal inertia x0.9 (model assembly)",
        "model.py",
        "diag[m.name] = v.torsion_inertia_ratio * v.Jcx",
        "diag[m.name] = 0.9 * v.torsion_inertia_ratio * v.Jcx",
        [
            "tests/test_model.py::test_body_mass_matrix_is_the_kinetic_energy_of_a_uniform_body",
            "tests/test_frf.py::test_flexible_body_on_a_rigid_base_closed_form",
        ],
    ),
    (
        "EN 12299 Wb constant Q4 +5 %",
        "comfort.py",
        "        Q4=0.63,\n        f5=2.5,",
        "        Q4=0.63 * 1.05,\n        f5=2.5,",
        [
            "tests/test_comfort.py::test_wb_against_an_independent_formulation",
            "tests/test_ride.py::test_every_definition_against_a_hand_computation",
        ],
    ),
    (
        "right and left rails swapped in profile synthesis",
        "track.py",
        'z = zv + zc if component == "right" else zv - zc',
        'z = zv - zc if component == "right" else zv + zc',
        ["tests/test_track.py::test_rail_profiles_follow_the_coherence_model"],
    ),
    (
        "CLI writes the PSD x2",
        "cli.py",
        '"f_hz": grid.f_hz, column: psd[:, j]}',
        '"f_hz": grid.f_hz, column: 2 * psd[:, j]}',
        ["tests/test_cli.py::test_psd_writes_the_quasi_static_psd"],
    ),
    (
        "figure PSD data x2",
        "replication/figures.py",
        "PSD_ROLL if roll else PSD_VERTICAL: psd[:, j],",
        "PSD_ROLL if roll else PSD_VERTICAL: 2 * psd[:, j],",
        [
            "tests/replication/test_figures.py::test_figure_psd_data_is_the_closed_form",
            "tests/replication/test_figures.py::test_psd_speeds_data_is_the_closed_form_at_each_speed",
        ],
    ),
    (
        "nmvz index factor 6 -> 5",
        "ride.py",
        "return 6.0 * np.sqrt(ms)",
        "return 5.0 * np.sqrt(ms)",
        ["tests/test_ride.py::test_every_definition_against_a_hand_computation"],
    ),
    (
        "2 pi slip in the grid refinement (half-width in rad/s)",
        "grid.py",
        "gamma = zeta * fk",
        "gamma = zeta * abs(lam)",
        ["tests/test_ride.py::test_grid_refinement_sits_on_the_poles"],
    ),
    (
        "primary damping doubled (model assembly)",
        "model.py",
        "element(v.kp, v.cp, a)",
        "element(v.kp, 2 * v.cp, a)",
        [
            "tests/test_model.py::test_primary_and_contact_rows_reproduce_the_papers_equations",
            "tests/test_frf.py::test_bogie_pitch_and_wheelset_bounce_modes_closed_form",
        ],
    ),
    (
        "worst speed moved from 83 to 80 m/s",
        "replication/context.py",
        "V_WORST = 83.0",
        "V_WORST = 80.0",
        [
            "tests/replication/test_validation.py::test_worst_speed_claims_are_evaluated_at_the_stated_speed"
        ],
    ),
]


def _pytest(node: str) -> tuple[bool, str]:
    """Run one test (node id); (passed, its failure in a line: the assertion and, for array
    comparisons, the largest relative difference)."""
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--tb=short", node],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    errors = [ln[1:].strip() for ln in proc.stdout.splitlines() if ln.startswith("E ")]
    errors = [e for e in errors if e and e != "AssertionError:"]
    keep = [e for e in errors if e.startswith(("Not equal", "Max relative", "assert", "Assertion"))]
    return proc.returncode == 0, "; ".join(keep[:2] or errors[:1])


def main() -> int:
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "src"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    if dirty.strip():
        print(f"refusing to run: uncommitted changes in src/:\n{dirty}", file=sys.stderr)
        return 2
    ok = True
    print("| bug | killing test | failure message |")
    print("|---|---|---|")
    for bug, name, old, new, tests in BUGS:
        path = SRC / name
        original = path.read_text()
        if original.count(old) != 1:
            print(f"{bug}: {old!r} is not exactly once in {name}", file=sys.stderr)
            return 2
        try:
            path.write_text(original.replace(old, new))
            results = [(node, *_pytest(node)) for node in tests]
        finally:
            path.write_text(original)
        for node, passed, failure in results:
            ok &= not passed
            verdict = "**not killed**" if passed else failure.replace("|", "\\|")[:160]
            print(f"| {bug} | `{node.split('::')[1]}` | {verdict} |")
    for node in dict.fromkeys(n for *_, tests in BUGS for n in tests):  # green without bugs
        passed, failure = _pytest(node)
        if not passed:
            ok = False
            print(f"{node} fails without the bug: {failure}", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

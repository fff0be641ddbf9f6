"""The headline of results/validation.md (railride.replication.scan_report.render_headline).

Oracle: hand-made scans of two readings whose identified set is known by construction (one
reading reproduces the identification claim, or none does); the headline must state the set,
the default's identification values against the paper's, and say so when the set is empty
instead of falling back to the best independent score.
"""

import pandas as pd

from railride.replication import noise as NZ
from railride.replication import readings as R
from railride.replication import scan_report as SR
from railride.replication import selection as SE

READINGS = [R.Reading(), R.Reading(y_side_m="1.1")]


def _summary(ident_values, check_passes):
    rows = []
    for k, (reading, f_rigid, passes) in enumerate(zip(READINGS, ident_values, check_passes)):
        levels = reading.as_dict()
        err = abs(f_rigid / 0.681 - 1)
        rows.append(
            {
                **levels,
                "reading": k,
                "id": "F_rigid_298",
                "role": "identification",
                "value": f"{f_rigid:g}",
                "pass": err <= 0.05,
                "error": err,
            }
        )
        for j, ok in enumerate(passes):
            rows.append(
                {**levels, "reading": k, "id": f"c{j}", "role": "check", "value": "1"}
                | {"pass": ok, "error": 0.0}
            )
    scan = pd.DataFrame(rows)
    claims = pd.DataFrame(
        {
            "id": ["F_rigid_298", "c0", "c1"],
            "role": ["identification", "check", "check"],
            "paper_value": ["0.681", "1", "1"],
        }
    )
    weights = pd.Series({"c0": 1.0, "c1": 1.0})
    scores = SE.scores(scan, weights)
    default, _ = SE.choose_default(scan)
    k = READINGS.index(default) if default is not None else None
    noise = NZ.noise_table(scan, scores, k, weights, seed=1)
    return SR.ScanSummary(scan, claims, scores, default, noise, pd.DataFrame(), n_sentences=2.0)


def test_the_headline_opens_with_the_identified_set_and_the_default_inside_it():
    # reading 1 scores higher on the independent claims but misses the identification claim:
    # the default is reading 0, and its F value is stated against the paper's
    s = _summary([0.670, 0.300], [(True, False), (True, True)])
    text = SR.render_headline(s)
    assert text.startswith("## Identification first")
    assert "**Identified set: 1 of 2 readings**" in text
    assert s.default == READINGS[0]
    assert "F rigid 0.670 (paper 0.681, -1.6 %)" in text
    assert "**Independent claims at the default: 1 of 2**" in text
    assert "Over all readings, for comparison: best **2 of 2**" in text


def test_an_empty_identified_set_is_said_not_filled_in():
    s = _summary([0.300, 0.900], [(True, False), (True, True)])
    text = SR.render_headline(s)
    assert s.default is None
    assert "**Identified set: 0 of 2 readings**" in text
    assert "The identified set is empty: there is no default reading." in text
    assert "Independent claims at the default" not in text

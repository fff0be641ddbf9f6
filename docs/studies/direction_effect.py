"""Is the rear end equivalent to the front end? (docs/errata.md E5)

The ride index at every floor point with C, D, E, F over the trailing bogie and end against the
same points over the leading ones (railride.replication.readings, reading ``direction``; all other factors
at the pipeline's inputs), at 298.8 km/h and over 90-396 km/h. Prints a Markdown table.

Run:  .venv/bin/python docs/studies/direction_effect.py   (~5 s)

A study, not a test and not part of the pipeline.
"""

from __future__ import annotations

import numpy as np

from railride.replication import bank as B
from railride.replication import readings as R
from railride.replication import scan as S
from railride.replication.context import V_WORST


def main() -> None:
    lead_r = R.PIPELINE_READING
    trail_r = lead_r.replace(direction="trailing")
    bank = B.Bank.from_files(readings=[lead_r, trail_r])
    lead, trail = S.ReadingContext(bank, lead_r), S.ReadingContext(bank, trail_r)
    i = int(np.argmin(np.abs(lead.speeds_m_s - V_WORST)))
    print("| point | body | trailing / leading - 1 at 298.8 km/h | over 90-396 km/h |")
    print("|---|---|---|---|")
    for p in "ABCDEF":
        for body in ("flexible", "rigid"):
            r = trail.sweep(body)[p] / lead.sweep(body)[p] - 1.0
            print(
                f"| {p} | {body} | {100 * r[i]:+.1f} % | {100 * r.min():+.1f} % .. {100 * r.max():+.1f} % |"
            )


if __name__ == "__main__":
    main()

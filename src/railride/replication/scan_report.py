"""The readings scan as a Markdown page (``results/readings/summary.md``)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..report import markdown_table
from .readings import FACTORS, Reading, all_readings
from .scan import choose_default, scores, verdict_classes

__all__: list[str] = []


def render_scan_markdown(
    scan_frame: pd.DataFrame, claims: pd.DataFrame, y_frame: pd.DataFrame | None = None
) -> str:
    """The "Readings scan" section of results/validation.md."""
    sc = scores(scan_frame)
    chosen, info = choose_default(scan_frame)
    vc = verdict_classes(scan_frame)
    n_ind = int((claims["role"] == "check").sum())
    n_id = int((claims["role"] == "identification").sum())
    k = all_readings().index(chosen)
    row = sc[sc["reading"] == k].iloc[0]
    best = int(sc["independent"].max())
    counts = sc["independent"].value_counts().sort_index(ascending=False)
    top = sc[sc["independent"] == best]
    lines = [
        "## Readings scan",
        "",
        (
            f"{len(sc)} readings (the full factorial of {len(FACTORS)} factors, "
            f"docs/errata.md R) x {len(claims)} claims. Default reading by the rule written "
            "before the scan (most independent claims, then the fewest factors off their "
            f"preferred level, then the table's order): **{chosen.label()}**."
        ),
        "",
        (
            f"* Independent claims at the default reading: **{int(row['independent'])} of "
            f"{n_ind}**; identification claims: {int(row['identification'])} of {n_id} "
            f"(largest error {row['identification_error']:.3g})."
        ),
        (
            f"* Best independent score over all readings: {best} of {n_ind}, reached by "
            f"{len(top)} reading(s); {info['tied_after_departures']} left after the "
            "departures rule."
        ),
        "* Independent scores over all readings: "
        + ", ".join(f"{int(s)}: {int(c)}" for s, c in zip(counts.index, counts))
        + " readings.",
    ]
    best_id = sc.sort_values(["identification_error", "rank"]).iloc[0]
    lines.append(
        "* Smallest identification error over all readings: "
        f"{best_id['identification_error']:.3g} at "
        f"{Reading([best_id[f] for f in FACTORS]).label()} "
        f"({int(best_id['independent'])} independent claims)."
    )
    lines += ["", "Readings reaching the best independent score:", ""]
    lines += markdown_table(
        ("rank", *FACTORS, "independent", "identification", "id. error"),
        (
            (
                int(r["rank"]),
                *(r[f] for f in FACTORS),
                int(r["independent"]),
                int(r["identification"]),
                f"{r['identification_error']:.3g}",
            )
            for _, r in top.iterrows()
        ),
    )
    lines += ["", "### Verdict of each claim over all readings", ""]
    counts = vc["verdict"].value_counts()
    lines.append(
        ", ".join(
            f"{c}: {int(counts.get(c, 0))}"
            for c in ("robust", "reading-dependent", "irreconcilable")
        )
        + f" (of {len(vc)} claims)."
    )
    lines.append("")
    lines += markdown_table(
        ("id", "role", "verdict", "passes in", "levels shared by every passing reading"),
        (
            (
                r["id"],
                r["role"],
                r["verdict"],
                f"{r['passes']} of {r['readings']}",
                r["necessary"] + (" (exactly these)" if r["exactly"] == "yes" else ""),
            )
            for _, r in vc.iterrows()
        ),
    )
    if y_frame is not None and len(y_frame):
        lines += ["", "### Side-wall y at the default reading", ""]
        lines.append(
            "Claims whose verdict changes with the side-wall y (B, D, F), the rest of the default reading kept:"
        )
        lines.append("")
        for cid, part in y_frame.groupby("id", sort=False):
            ok = part["pass"].to_numpy(bool)
            if ok.all() or not ok.any():
                continue
            ys = part["y_m"].to_numpy()
            lines.append(f"* {cid}: passes for y in " + _intervals(ys, ok))
    return "\n".join(lines) + "\n"


def _intervals(ys: np.ndarray, ok: np.ndarray) -> str:
    out, start = [], None
    for k, (y, good) in enumerate(zip(ys, ok)):
        if good and start is None:
            start = y
        if start is not None and (not good or k == len(ys) - 1):
            end = y if good else ys[k - 1]
            out.append(f"{start:.2f}-{end:.2f} m")
            start = None
    return ", ".join(out)

"""The readings scan as Markdown: the headline of ``results/validation.md`` (identification
first, the default's scores with their selection noise) and the scan's section
(``results/readings/summary.md``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..report import markdown_table
from .claims import paper_values
from .readings import FACTORS, Reading, all_readings

__all__ = ["ScanSummary", "render_headline", "render_scan_markdown"]

#: The identification claims' paper values are compared with the default's values here.
_IDENT_NAMES = {"F_rigid_298": "F rigid", "F_flexible_298": "F flexible", "F_ratio_298": "F ratio"}


@dataclass
class ScanSummary:
    """Everything the scan's pages show, computed by the workflow's ``validation`` rule (the readings scan).

    Attributes
    ----------
    scan : DataFrame
        The level scan (:func:`railride.replication.scan.scan`).
    claims : DataFrame
        The claims table.
    scores : DataFrame
        :func:`railride.replication.selection.scores` (with ``sentence_score``).
    default : Reading or None
        The rule's default (None: the identified set is empty).
    noise : list of dict
        :func:`railride.replication.noise.noise_table`.
    classes : DataFrame
        :func:`railride.replication.regions.classify`.
    y_frame : DataFrame, optional
        The fine y scan at the default reading (:func:`railride.replication.scan.y_scan`).
    joint : DataFrame, optional
        :func:`railride.replication.regions.joint_y_scan`.
    n_sentences : float
        The number of sentences the sentence score shares out (count).
    notes : list of str
        Extra lines (unused by the renderers so far).
    """

    scan: pd.DataFrame
    claims: pd.DataFrame
    scores: pd.DataFrame
    default: Reading | None
    noise: list
    classes: pd.DataFrame
    y_frame: pd.DataFrame | None = None
    joint: pd.DataFrame | None = None
    n_sentences: float = 0.0
    notes: list = field(default_factory=list)

    def n_role(self, role: str) -> int:
        """Number of claims of a role.

        Parameters
        ----------
        role : str
            ``check``, ``identification``, ``consistency`` or ``variant``.

        Returns
        -------
        int
        """
        return int((self.claims["role"] == role).sum())

    def default_row(self) -> pd.Series | None:
        """The default's row of :attr:`scores`.

        Returns
        -------
        Series or None
            None without a default.
        """
        if self.default is None:
            return None
        k = all_readings().index(self.default)
        return self.scores[self.scores["reading"] == k].iloc[0]

    def at_default(self) -> pd.DataFrame:
        """The default's scan rows, by claim id.

        Returns
        -------
        DataFrame
            Indexed by claim id; empty without a default.
        """
        if self.default is None:
            return self.scan.iloc[0:0].set_index("id")
        k = all_readings().index(self.default)
        return self.scan[self.scan["reading"] == k].set_index("id")

    def noise_row(self, which: str, score: str = "rows") -> dict | None:
        """The :attr:`noise` row of a set and score.

        Parameters
        ----------
        which : str
            ``all readings`` or ``identified set``.
        score : str
            ``rows`` or ``sentences``.

        Returns
        -------
        dict or None
            None if there is no such row.
        """
        for r in self.noise:
            if r["set"] == which and r["score"] == score:
                return r
        return None


def _n(x: float) -> str:
    """A score: a whole number as such, a fraction of votes to 2 decimals."""
    return f"{x:.0f}" if abs(x - round(x)) < 1e-9 else f"{x:.2f}"


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def _noise_sentence(nr: dict | None, unit: str) -> str:
    if nr is None or not nr.get("readings"):
        return "no readings"
    return (
        f"{nr['readings']} readings, {nr['varying']} of {nr['claims']} claims vary; scores "
        f"{_n(nr['low'])}-{_n(nr['high'])} {unit}, mean {nr['mean']:.2f}, sd {nr['sd']:.2f}; the best "
        f"is {nr['best_gain']:.2f} above the mean where chance alone gives "
        f"{nr['expected_max_gain']:.2f} (effective number of readings {nr['m_eff']:.1f}); "
        f"split-half: the readings best on one half score {nr['split_half_gain']:+.2f} +- "
        f"{nr['split_half_sd']:.2f} against the mean on the other half"
    )


def render_headline(s: ScanSummary) -> str:
    """The opening of results/validation.md: the identified set, the default inside it, its
    scores with their selection noise, and the scores over all readings beside them.

    Parameters
    ----------
    s : ScanSummary
        The scan's results.

    Returns
    -------
    str
        Markdown, ending in a newline.
    """
    n_chk = s.n_role("check")
    n_cons = s.n_role("consistency")
    ident = s.scores[s.scores["identified"]]
    id_ids = list(s.claims.loc[s.claims["role"] == "identification", "id"])
    lines = ["## Identification first", ""]
    lines.append(
        f"**Identified set: {len(ident)} of {len(s.scores)} readings** reproduce every "
        f"identification claim ({', '.join(id_ids)}: the paper's absolute ride indices at F, "
        "errata E8) within its tolerance."
    )
    lines.append("")
    if s.default is None:
        lines += [
            (
                "**The identified set is empty: there is no default reading.** No reading of the "
                "declared levels reproduces the paper's absolute indices; the scores below are over "
                "all readings only, and no per-claim outcome is attributed to a default."
            ),
            "",
        ]
    else:
        row = s.default_row()
        at = s.at_default()
        vals = []
        for cid in id_ids:
            ref = paper_values(str(s.claims.set_index("id").at[cid, "paper_value"]))[0]
            ours = float(str(at.at[cid, "value"]).split(";")[0])
            vals.append(
                f"{_IDENT_NAMES.get(cid, cid)} {ours:.3f} (paper {ref:g}, {100 * (ours / ref - 1):+.1f} %)"
            )
        nr = s.noise_row("identified set")
        na = s.noise_row("all readings")
        assert row is not None and na is not None  # a default, and the all-readings row
        lines += [
            (
                "Default reading, chosen inside the set without looking at the independent claims "
                "(fewest departures from the preferred levels, then the smallest identification "
                "error, then the levels table's order; docs/errata.md R): "
                f"**{s.default.label()}**."
            ),
            "",
            f"* Identification at the default: {'; '.join(vals)}.",
            (
                f"* **Independent claims at the default: {int(row['independent'])} of {n_chk}** "
                f"(per sentence: {_n(row['sentence_score'])} of {s.n_sentences:g} sentences); "
                f"consistency checks {int(row['consistency'])} of {n_cons}, scored apart."
            ),
        ]
        if nr is not None and nr.get("readings"):
            lines.append(
                f"* Its selection noise: inside the identified set it is "
                f"{nr['focus_gain']:+.2f} from the set's mean ({nr['mean']:.2f}); a bootstrap over "
                f"the claims ({nr['boot']} resamples, seed {nr['seed']}) makes it the best (ties "
                f"included) of the set in {_pct(nr['focus_best_share'])} of resamples and of all "
                f"readings in {_pct(na['focus_best_share'])}."
            )
            lines.append(
                f"* Best independent score inside the set: **{_n(nr['high'])} of {n_chk}** "
                f"({nr['counts'].split(';')[0].split(':')[1].strip()} readings). Noise: "
                + _noise_sentence(nr, "claims")
                + "."
            )
        lines.append(
            f"* Over all readings, for comparison: best **{_n(na['high'])} of {n_chk}**. Noise: "
            + _noise_sentence(na, "claims")
            + "."
        )
        lines.append(
            "* The default's score is not selected on the independent claims, so it carries "
            "no selection gain; a best score (inside the set or over all) exceeds its set's "
            "mean by chance alone by about the 'chance' figure above."
        )
        lines.append("")
    lines += _noise_table(s)
    return "\n".join(lines) + "\n"


def _noise_table(s: ScanSummary) -> list[str]:
    rows = []
    for r in s.noise:
        if not r.get("readings"):
            rows.append((r["set"], r["score"], 0, "", "", "", "", "", "", "", "", ""))
            continue
        rows.append(
            (
                r["set"],
                r["score"],
                r["readings"],
                r["varying"],
                f"{r['mean']:.2f} +- {r['sd']:.2f}",
                f"{_n(r['low'])}-{_n(r['high'])}",
                f"{r['best_gain']:.2f}",
                f"{r['expected_max_gain']:.2f}",
                f"{r['m_eff']:.1f}",
                f"{r['focus_score']:.2f}",
                f"{_pct(r['focus_best_share'])} ({_pct(r['focus_strict_share'])})",
                f"{r['split_half_gain']:+.2f} +- {r['split_half_sd']:.2f}",
            )
        )
    return [
        (
            "Selection noise of the independent score (`results/readings/noise.csv`; scores per row "
            "of the claims table and per paper sentence, one vote each shared by its rows):"
        ),
        "",
        *markdown_table(
            (
                "set",
                "score",
                "readings",
                "varying claims",
                "mean +- sd",
                "range",
                "best - mean",
                "chance: E[max] - mean",
                "M_eff",
                "default",
                "default best in (alone)",
                "split half",
            ),
            rows,
        ),
        "",
    ]


def render_scan_markdown(s: ScanSummary) -> str:
    """The "Readings scan" section of results/validation.md (results/readings/summary.md).

    Parameters
    ----------
    s : ScanSummary
        The scan's results.

    Returns
    -------
    str
        Markdown, ending in a newline.
    """
    lines = ["## Readings scan", ""]
    lines.append(
        f"{len(s.scores)} readings (the full factorial of {len(FACTORS)} factors, docs/errata.md "
        f"R) x {len(s.claims)} claims ({s.n_role('check')} independent, "
        f"{s.n_role('identification')} identification, {s.n_role('consistency')} consistency "
        f"checks, {s.n_role('variant')} declared metric variants)."
    )
    lines.append("")
    lines += render_headline(s).splitlines()[2:]  # the same figures, without the heading
    lines += _verdicts(s)
    lines += _y_section(s)
    lines += _metrics(s)
    lines += _thresholds(s)
    return "\n".join(lines) + "\n"


def _verdicts(s: ScanSummary) -> list[str]:
    vc = s.classes
    counts = vc["verdict"].value_counts()
    classes = ("robust", "reading-dependent", "irreconcilable", "impossible")
    lines = ["", "### Verdict of each claim", ""]
    lines.append(
        ", ".join(f"{c}: {int(counts.get(c, 0))}" for c in classes)
        + f" (of {len(vc)} claims) over the declared ranges: the levels table and the side-wall "
        "y from the centre line to half the body width. Beside it the class over the levels "
        "alone and inside the identified set."
    )
    if s.joint is not None and len(s.joint):
        ys = np.unique(s.joint["y_m"].to_numpy(float))
        lines.append("")
        lines.append(
            f"The side-wall y is scanned jointly with every combination of the other levels on "
            f"{len(ys)} values, {ys[0]:g}-{ys[-1]:g} m in steps of {np.diff(ys).max():.2g} m "
            "(`results/readings/y_joint.csv`): a region's edge is known to one step; the fine "
            "scan at the default reading below gives it to 0.01 m there."
        )
    lines.append("")
    changed = vc[vc["verdict"] != vc["verdict_levels"]]
    if len(changed):
        lines.append(
            "Classes that the continuous y changes: "
            + "; ".join(
                f"{r['id']} ({r['verdict_levels']} -> {r['verdict']}, passes for {r['y_region']})"
                for _, r in changed.iterrows()
            )
            + "."
        )
        lines.append("")
    lines += markdown_table(
        (
            "id",
            "role",
            "class",
            "over the levels",
            "in the identified set",
            "levels shared by every passing point",
            "y where it passes",
            "searched",
        ),
        (
            (
                r["id"],
                r["role"],
                r["verdict"],
                f"{r['verdict_levels']} ({r['passes']} of {r['readings']})",
                f"{r['identified_verdict']} ({r['identified_passes']})",
                r["necessary"] + (" (exactly these)" if r["exactly"] == "yes" else ""),
                r["y_region"] or "(does not read B, D, F)",
                r["searched"] if r["verdict"] in ("irreconcilable", "impossible") else "",
            )
            for _, r in vc.iterrows()
        ),
    )
    return lines


def _y_section(s: ScanSummary) -> list[str]:
    from .regions import Y_RANGE_M, describe_intervals, y_intervals

    if s.y_frame is None or not len(s.y_frame):
        return []
    lines = ["", "### Side-wall y at the default reading", ""]
    # on the centre line itself B, D, F are A, C, E: a torsion or roll ratio there is round-off
    frame = s.y_frame[s.y_frame["y_m"] > 0.0]
    ys_all = np.unique(frame["y_m"])
    lines.append(
        "Claims whose verdict changes with the side-wall y of B, D, F "
        f"({ys_all[0]:g}-{ys_all[-1]:g} m, step {np.diff(ys_all).min():.2g} m; y = 0, where B, "
        "D, F are A, C, E and a torsion ratio is round-off, left out), the rest of the default "
        "reading kept:"
    )
    lines.append("")
    for cid, part in frame.groupby("id", sort=False):
        ok = part["pass"].to_numpy(bool)
        if ok.all() or not ok.any():
            continue
        ys = part["y_m"].to_numpy()
        lines.append(
            f"* {cid}: passes for {describe_intervals(y_intervals(ys, ok), ys[0], Y_RANGE_M[1])}"
        )
    return lines


def _metrics(s: ScanSummary) -> list[str]:
    var = s.claims[s.claims["role"] == "variant"]
    if var.empty:
        return []
    at = s.at_default()
    lines = ["", "### Declared metrics of one sentence", ""]
    lines.append(
        "Where a sentence admits several quantities, each is a declared metric, all reported "
        "(declared before they were computed; the first is the row that is scored):"
    )
    lines.append("")
    rows = []
    for base in dict.fromkeys(var["variant_of"]):
        group = [base, *var.loc[var["variant_of"] == base, "id"]]
        for cid in group:
            part = s.scan[s.scan["id"] == cid]
            v = part["value"].astype(float)
            row = s.claims.set_index("id").loc[cid]
            rows.append(
                (
                    cid,
                    row["quantity"],
                    f"{row['op']} {row['paper_value']} - {row['tolerance']}",
                    at.at[cid, "value"] if cid in at.index else "",
                    f"{v.min():.3g} .. {v.max():.3g}",
                    f"{int(part['pass'].sum())} of {len(part)}",
                )
            )
    lines += markdown_table(
        ("id", "metric", "test", "default", "range over readings", "passes in"), rows
    )
    return lines


def _flip(values: list[float], op: str) -> float:
    """The effective threshold at which the verdict flips: the smallest value for ``ge``, the
    largest for ``le`` (every value is compared with the threshold)."""
    return min(values) if op == "ge" else max(values)


def _thresholds(s: ScanSummary) -> list[str]:
    """Claims whose sentence has no number: the threshold, its source, and where it flips."""
    at = s.at_default()
    reason = s.claims["tolerance_reason"]
    conv = s.claims[
        s.claims["op"].isin(("ge", "le"))
        & ~reason.str.contains("exact|round-off", regex=True)
        & s.claims["role"].isin(("check", "variant"))
    ]
    if conv.empty or at.empty:
        return []
    ident = set(s.scores.loc[s.scores["identified"], "reading"])
    in_set = s.scan[s.scan["reading"].isin(ident) & s.scan["id"].isin(set(conv["id"]))]
    values = in_set.groupby("id", sort=False)["value"].agg(list).to_dict()  # the scan's order
    rows = []
    for _, r in conv.iterrows():
        cid = r["id"]
        vals = [float(x) for x in str(at.at[cid, "value"]).split(";")]
        ref = paper_values(r["paper_value"])
        flips = [_flip([float(x) for x in str(v).split(";")], r["op"]) for v in values.get(cid, [])]
        tol = float(r["tolerance"])
        eff = [x - tol if r["op"] == "ge" else x + tol for x in ref]
        rows.append(
            (
                cid,
                f"{'>=' if r['op'] == 'ge' else '<='} {';'.join(f'{x:g}' for x in eff)}",
                r["tolerance_reason"],
                str(at.at[cid, "value"]),
                "pass" if bool(at.at[cid, "pass"]) else "fail",
                f"{_flip(vals, r['op']):.3g}",
                f"{min(flips):.3g} .. {max(flips):.3g}" if flips else "",
            )
        )
    return [
        "",
        "### Thresholds the paper does not give",
        "",
        (
            "Claims whose sentence has no number ('significant', 'not affected', 'worst', a "
            "comparison; the exact identities of D1-D5 left out): the threshold used (the paper's "
            "value with the tolerance applied), its source (the conventions of "
            "data/targets/README.md), and the threshold at which the verdict would flip (the "
            "smallest value for `>=`, the largest for `<=`) at the default reading and over the "
            "identified set:"
        ),
        "",
        *markdown_table(
            (
                "id",
                "threshold",
                "source",
                "default value",
                "status",
                "flips at (default)",
                "flips at (identified set)",
            ),
            rows,
        ),
    ]

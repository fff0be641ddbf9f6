"""Scoring the readings and choosing the default one: identification first.

The rule (docs/errata.md R, "The rule that chooses the default reading"), fixed before the
scan is run and tested in ``tests/replication/test_readings.py``:

1. the **identified set**: the readings that reproduce every identification claim
   (``role = identification``: the paper's only precise numbers, the absolute indices at F,
   errata E8) within its tolerance;
2. inside it, the fewest factors away from their preferred (first) level;
3. then the smallest identification error (the largest relative error of the identification
   claims);
4. then the order of :data:`railride.replication.readings.LEVELS` (the full factorial's order).

The independent claims (``role = check``) never enter the choice, so the default's
independent score is an honest estimate, not the maximum of many noisy ones; the best
independent score inside the set and over all readings are reported beside it with their
selection noise (:mod:`railride.replication.noise`). If the identified set is empty there is
no default: :func:`choose_default` returns ``None`` and the report says so.

Roles of the claims table: ``check`` (a claim about the physics: the independent score),
``identification``, ``consistency`` (arithmetic or true by construction: scored apart) and
``variant`` (another declared metric of a sentence, ``variant_of`` names the row it varies:
reported, not scored).
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from .._checks import ParameterError, check_instance
from .readings import FACTORS, Reading

__all__ = [
    "ROLES",
    "choose_default",
    "identified_set",
    "scores",
    "sentence_weights",
]


#: The roles of the claims table and how each is scored.
ROLES = ("check", "identification", "consistency", "variant")


def sentence_weights(claims: pd.DataFrame, sentences: str | Path | pd.DataFrame) -> pd.Series:
    """Weights of the independent claims that count each paper sentence once.

    Every sentence of ``data/targets/sentences.csv`` that gave independent claims
    (``role = check``) has one vote, shared equally by those rows; a row's weight is the sum
    of the shares of the sentences it comes from. The weights sum to the number of such
    sentences.

    Parameters
    ----------
    claims : DataFrame
        The claims table (``id``, ``role``).
    sentences : str, Path or DataFrame
        The sentence inventory (columns ``claims``, ``;``-separated ids) or its path.

    Returns
    -------
    Series
        Weight (dimensionless) per independent claim id.
    """
    if isinstance(sentences, pd.DataFrame):
        lists = list(sentences["claims"].fillna(""))
    else:
        with open(sentences, newline="", encoding="utf-8") as fh:
            lists = [r["claims"] for r in csv.DictReader(fh)]
    checks = set(claims.loc[claims["role"] == "check", "id"])
    w = dict.fromkeys(claims.loc[claims["role"] == "check", "id"], 0.0)
    for text in lists:
        ids = [c for c in str(text).split(";") if c in checks]
        for c in ids:
            w[c] += 1.0 / len(ids)
    return pd.Series(w, name="weight")


#: Columns every scan table has (besides the factors), read by :func:`scores`.
SCAN_COLUMNS = ("reading", "id", "role", "pass", "error")


def _check_scan(frame: object, where: str) -> None:
    check_instance(where, frame, pd.DataFrame, "a scan table (pandas DataFrame)")
    assert isinstance(frame, pd.DataFrame)  # check_instance raised otherwise (for mypy)
    missing = [c for c in (*SCAN_COLUMNS, *FACTORS) if c not in frame.columns]
    if missing:
        raise ParameterError(
            f"{where}: not a scan table: columns {missing} missing (a scan has "
            f"{', '.join((*SCAN_COLUMNS, *FACTORS))})"
        )


def scores(
    scan_frame: pd.DataFrame, weights: Mapping[str, float] | pd.Series | None = None
) -> pd.DataFrame:
    """Per reading: the claims passed by role, the identification error, the departures.

    Parameters
    ----------
    scan_frame : DataFrame
        A :func:`railride.replication.scan.scan`.
    weights : mapping of str to float, optional
        Per independent claim, its weight for ``sentence_score`` (:func:`sentence_weights`);
        without it that column is left out.

    Returns
    -------
    DataFrame
        One row per reading, ranked by the independent score (then the departures, then the
        reading's position): ``reading, rank``, the factor levels, ``independent`` (check rows
        passed), ``consistency``, ``identification`` (rows passed), ``identification_error``
        (largest relative error, dimensionless), ``identified`` (every identification claim
        passed), ``departures`` and, with ``weights``, ``sentence_score``.

    Raises
    ------
    railride._checks.ParameterError
        For a table without the scan's columns (not ``KeyError``).
    """
    _check_scan(scan_frame, "scan_frame")
    g = scan_frame.groupby("reading")
    out = g[list(FACTORS)].first()

    def count(role):
        part = scan_frame[scan_frame.role == role]
        return part.groupby("reading")["pass"].sum().reindex(out.index).fillna(0).astype(int)

    out["independent"] = count("check")
    out["consistency"] = count("consistency")
    out["identification"] = count("identification")
    ide = scan_frame[scan_frame.role == "identification"]
    n_ide = ide["id"].nunique()
    out["identification_error"] = ide.groupby("reading")["error"].max().reindex(out.index)
    out["identified"] = (out["identification"] == n_ide) & (n_ide > 0)
    if weights is not None:
        chk = scan_frame[scan_frame.role == "check"]
        wv = chk["id"].map(dict(weights)).fillna(0.0).to_numpy(float)
        s = pd.Series(wv * chk["pass"].to_numpy(float), index=chk["reading"].to_numpy())
        out["sentence_score"] = s.groupby(level=0).sum().reindex(out.index).fillna(0.0)
    out["departures"] = [
        Reading([row[f] for f in FACTORS]).departures() for _, row in out.iterrows()
    ]
    out = out.sort_values(
        ["independent", "departures", "reading"], ascending=[False, True, True], kind="stable"
    )
    out.insert(0, "rank", np.arange(1, len(out) + 1))
    return out.reset_index()


def identified_set(scores_frame: pd.DataFrame) -> pd.DataFrame:
    """The readings that reproduce every identification claim, in the order of the rule.

    Parameters
    ----------
    scores_frame : DataFrame
        :func:`scores`.

    Returns
    -------
    DataFrame
        The identified rows of ``scores_frame``, sorted by departures, identification error
        and reading position (the default first); empty if none.
    """
    ids = scores_frame[scores_frame["identified"]]
    return ids.sort_values(
        ["departures", "identification_error", "reading"], kind="stable"
    ).reset_index(drop=True)


def choose_default(
    scan_frame: pd.DataFrame, scores_frame: pd.DataFrame | None = None
) -> tuple[Reading | None, dict]:
    """The default reading by the identification-first rule (module docstring).

    Parameters
    ----------
    scan_frame : DataFrame
        A :func:`railride.replication.scan.scan`.
    scores_frame : DataFrame, optional
        :func:`scores` of ``scan_frame`` if already computed (with or without weights).

    Returns
    -------
    (Reading or None, dict)
        The reading (None if the identified set is empty) and counts: ``identified`` (the
        set's size), ``tied_after_departures`` (readings of the set with the default's
        departures), ``readings`` (all), ``independent`` (the default's score, or None).
    """
    sc = scores(scan_frame) if scores_frame is None else scores_frame
    ids = identified_set(sc)
    info: dict[str, int | None] = {
        "identified": len(ids),
        "readings": len(sc),
        "tied_after_departures": 0,
    }
    if ids.empty:
        info["independent"] = None
        return None, info
    row = ids.iloc[0]
    info["tied_after_departures"] = int((ids["departures"] == row["departures"]).sum())
    info["independent"] = int(row["independent"])
    return Reading([row[f] for f in FACTORS]), info

"""Numeric checkpoints: one test per statement of the paper (data/targets/claims.csv), at the
default reading of the readings scan (railride.replication.readings.DEFAULT_READING).

Oracle: the number or statement in the paper, with the tolerance and its reason from the
claims table. A claim the model does not reproduce at the default reading is
xfail(strict=True) with the reason from the table (and docs/errata.md), so it turns red the day
it starts to pass unnoticed. Whether the default reading is the rule's choice and whether each
claim's verdict class holds over all readings is checked by the workflow's full scan
(railride.replication.scan.check_against_table); tests/replication/test_readings.py checks the rule and the
derivations on reduced scans."""

import csv
from pathlib import Path

import pandas as pd
import pytest

from railride.replication import bank as B
from railride.replication import readings as R
from railride.replication import scan as S
from railride.replication.claims import check_claim, load_claims
from railride.replication.context import Context

ROOT = Path(__file__).resolve().parents[2]
CLAIMS = load_claims()


@pytest.fixture(scope="module")
def context():
    bank = B.Bank.from_files(readings=[R.DEFAULT_READING])
    return S.ReadingContext(bank, R.DEFAULT_READING)


def _params():
    for _, row in CLAIMS.iterrows():
        marks = []
        if row["expected"] != "reproduced":
            marks.append(pytest.mark.xfail(strict=True, reason=row["explanation"]))
        yield pytest.param(row, id=row["id"], marks=marks)


@pytest.mark.parametrize("row", list(_params()))
def test_claim(row, context):
    value, ok = check_claim(row, context)
    assert ok, (
        f"{row['id']}: paper {row['paper_value']} ({row['op']} {row['tolerance']}), ours {value}"
    )


def test_claims_table_is_complete():
    assert CLAIMS["id"].is_unique
    assert set(CLAIMS["expected"]) <= {"reproduced", "not reproduced"}
    assert set(CLAIMS["role"]) <= {"check", "identification", "consistency", "variant"}
    assert set(CLAIMS["verdict"]) <= {"robust", "reading-dependent", "irreconcilable", "impossible"}
    checks = set(CLAIMS.loc[CLAIMS["role"] == "check", "id"])
    for _, row in CLAIMS.iterrows():
        assert row["quantity"] and row["tolerance_reason"], row["id"]
        if row["expected"] != "reproduced" or row["verdict"] != "robust":
            assert row["explanation"], row["id"]
        if row["verdict"] in ("irreconcilable", "impossible"):
            assert row["expected"] == "not reproduced", row["id"]
        if row["verdict"] == "robust":
            assert row["expected"] == "reproduced", row["id"]
        # a declared metric variant names the scored row of the same sentence, nothing else does
        assert (row["role"] == "variant") == bool(row["variant_of"]), row["id"]
        if row["variant_of"]:
            assert row["variant_of"] in checks, row["id"]


def test_sentence_weights_give_each_sentence_one_vote():
    # Oracle: the inventory (data/targets/sentences.csv) counted by hand: every sentence that
    # gave independent claims has one vote, shared by its independent rows.
    from railride.replication.selection import sentence_weights

    with open(ROOT / "data/targets/sentences.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    checks = set(CLAIMS.loc[CLAIMS["role"] == "check", "id"])
    voting = [r for r in rows if any(c in checks for c in r["claims"].split(";"))]
    w = sentence_weights(CLAIMS, ROOT / "data/targets/sentences.csv")
    assert set(w.index) == checks and (w > 0).all()
    assert abs(w.sum() - len(voting)) < 1e-9
    synthetic = pd.DataFrame({"id": ["a", "b", "c", "d"], "role": ["check"] * 3 + ["consistency"]})
    sentences = pd.DataFrame({"claims": ["a;b", "a", "c;d", ""]})
    w = sentence_weights(synthetic, sentences)
    assert dict(w) == {"a": 1.5, "b": 0.5, "c": 1.0}


def test_every_claim_has_its_sentence_and_every_sentence_a_decision():
    # Oracle: the inventory's map (data/targets/sentences.csv): each result sentence of the
    # paper lists its claim rows or says why it has none.
    with open(ROOT / "data/targets/sentences.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    mapped = set()
    for r in rows:
        ids = [c for c in r["claims"].split(";") if c]
        assert ids or r["note"], r["sentence"]
        mapped.update(ids)
    assert mapped <= set(CLAIMS["id"]), sorted(mapped - set(CLAIMS["id"]))
    assert set(CLAIMS["id"]) <= mapped, sorted(set(CLAIMS["id"]) - mapped)


def test_context_applies_overrides():
    # Oracle: the values asked for reach the vehicle and the points the claims are computed on.
    ctx = Context(overrides={"bending1.f_hz": 9.22, "ks": 1.5e6}, point_overrides={"E.x_m": 24.0})
    assert ctx.vehicle.ks == 1.5e6
    assert ctx.vehicle.modes_of("bending")[0].f_hz == 9.22
    assert ctx.points["E"].x_m == 24.0 and Context().points["E"].x_m == 24.5

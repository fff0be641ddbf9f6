"""The paper's statements (``data/targets/claims.csv``) judged against this model.

Each claim row names a ``method`` (:data:`railride.replication.measures.METHODS`) that computes
our value of the claimed quantity from a claims context, and a comparison (``op``: ``rel`` =
relative tolerance on ``paper_value``, ``abs`` = absolute, ``le``/``ge`` = inequality against
``paper_value``). :func:`evaluate_claims` returns one row per claim with the verdict; claims
used to identify a reading (the absolute indices at F, docs/errata.md E8) have ``role =
identification`` and are scored apart from the independent ones (``role = check``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..datafiles import data_path
from .context import V_WORST, Context
from .measures import METHODS

__all__ = [
    "CLAIMS_CSV",
    "check_claim",
    "claim_error",
    "evaluate_claims",
    "judge",
    "judge_lanes",
    "load_claims",
    "paper_values",
]


#: The claims table shipped with railride (``data/targets/claims.csv``).
CLAIMS_CSV = data_path("targets/claims.csv")


# ---------------------------------------------------------------------------- evaluation
def load_claims(path: str | Path = CLAIMS_CSV) -> pd.DataFrame:
    """The claims table: one row per statement of the paper and how it is checked.

    Parameters
    ----------
    path : str or Path
        The table (default: the one shipped with railride, ``targets/claims.csv`` of
        :func:`railride.datafiles.data_dir`).

    Returns
    -------
    DataFrame
        The rows as text (``keep_default_na=False``), columns as in ``data/targets/README.md``.

    Raises
    ------
    ValueError
        If a row names a ``method`` not in :data:`METHODS`.
    """
    table = pd.read_csv(path, keep_default_na=False)
    unknown = set(table["method"]) - set(METHODS)
    if unknown:
        raise ValueError(
            f"{path}: method(s) {sorted(unknown)} not in railride.replication.measures.METHODS"
        )
    return table


def paper_values(paper: str | float) -> tuple[float, ...]:
    """The paper's value(s) of a claim row.

    Parameters
    ----------
    paper : str or float
        The row's ``paper_value``, ``;``-separated for several.

    Returns
    -------
    tuple of float
        The values, in the claim's quantity.
    """
    return tuple(float(x) for x in str(paper).split(";"))


def _ours(value) -> tuple[float, ...]:
    if isinstance(value, (list, tuple, np.ndarray)):
        return tuple(float(x) for x in value)
    return (float(value),)


def judge(
    value: float | Sequence[float], ref: tuple[float, ...], op: str, tol: float
) -> tuple[bool, float]:
    """Whether our value meets the claim, and its error.

    The error is the largest relative deviation for ``rel``, the largest absolute one for
    ``abs`` and the largest violation of the inequality for ``le``/``ge`` (<= 0: met; the
    tolerance not included). ``rel``/``abs`` need as many values as the paper gives;
    ``le``/``ge`` compare every value with a single threshold or value by value.

    Parameters
    ----------
    value : float or sequence of float
        Our value(s), in the claim's quantity.
    ref : tuple of float
        The paper's value(s), in the same unit (:func:`paper_values`).
    op : {"rel", "abs", "le", "ge"}
        The comparison.
    tol : float
        Tolerance: relative (dimensionless) for ``rel``, else in the quantity's unit.

    Returns
    -------
    (bool, float)
        Whether the claim is met, and the error (inf for a missing or non-finite value).

    Raises
    ------
    ValueError
        For an unknown ``op``.
    """
    ours = _ours(value)
    if len(ref) == 1 and op in ("le", "ge"):
        ref = ref * len(ours)
    if len(ours) != len(ref) or not all(math.isfinite(x) for x in ours):
        return False, math.inf
    if op == "rel":
        err = max(abs(a / b - 1.0) for a, b in zip(ours, ref))
    elif op == "abs":
        err = max(abs(a - b) for a, b in zip(ours, ref))
    elif op == "le":
        err = max(a - b for a, b in zip(ours, ref))
    elif op == "ge":
        err = max(b - a for a, b in zip(ours, ref))
    else:
        raise ValueError(f"op = {op!r}: expected rel, abs, le or ge")
    return bool(err <= tol), float(err)


def judge_lanes(
    values: np.ndarray, ref: tuple[float, ...], op: str, tol: float
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`judge` of many values of one claim at once (one per lane), to the bit.

    Parameters
    ----------
    values : ndarray (lanes,) or (lanes, k)
        Our value(s) in each lane, in the claim's quantity.
    ref : tuple of float
        The paper's value(s), in the same unit (:func:`paper_values`).
    op : {"rel", "abs", "le", "ge"}
        The comparison.
    tol : float
        Tolerance: relative (dimensionless) for ``rel``, else in the quantity's unit.

    Returns
    -------
    (ndarray of bool, ndarray of float)
        Per lane: whether the claim is met, and the error (inf for a missing or non-finite
        value), as :func:`judge` gives them.

    Raises
    ------
    ValueError
        For an unknown ``op``.
    """
    v = np.asarray(values, float)
    v = v[:, None] if v.ndim == 1 else v
    b = np.asarray(ref, float)
    if b.size == 1 and op in ("le", "ge"):
        b = np.repeat(b, v.shape[1])
    if op not in ("rel", "abs", "le", "ge"):
        raise ValueError(f"op = {op!r}: expected rel, abs, le or ge")
    if v.shape[1] != b.size:
        return np.zeros(v.shape[0], bool), np.full(v.shape[0], math.inf)
    finite = np.isfinite(v).all(axis=1)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        if op == "rel":
            dev = np.abs(v / b - 1.0)
        elif op == "abs":
            dev = np.abs(v - b)
        elif op == "le":
            dev = v - b
        else:
            dev = b - v
    err = np.where(finite, dev.max(axis=1), math.inf)
    return finite & (err <= tol), err


def _compare(value, paper, op: str, tol: float) -> bool:
    return judge(value, paper_values(paper), op, tol)[0]


def claim_error(value: float | Sequence[float], paper: str | float, op: str) -> float:
    """:func:`judge`'s error of our value against a claim row's paper value.

    Parameters
    ----------
    value : float or sequence of float
        Our value(s), in the claim's quantity.
    paper : str or float
        The claim row's ``paper_value`` (``;``-separated for several).
    op : {"rel", "abs", "le", "ge"}
        The comparison.

    Returns
    -------
    float
        The error (relative, or in the quantity's unit; see :func:`judge`).
    """
    return judge(value, paper_values(paper), op, math.inf)[1]


def check_claim(row: Mapping, ctx: object) -> tuple[object, bool]:
    """Our value of one claim and whether it meets the tolerance.

    Parameters
    ----------
    row : mapping
        A row of the claims table (``method``, ``paper_value``, ``op``, ``tolerance``).
    ctx : claims context
        :class:`Context` or any object with its protocol (module docstring).

    Returns
    -------
    (object, bool)
        Our value (a number or a tuple of numbers, in the claim's quantity) and the verdict.
    """
    value = METHODS[row["method"]](ctx)
    return value, _compare(value, row["paper_value"], row["op"], float(row["tolerance"]))


def _fmt(value) -> str:
    if isinstance(value, (list, tuple, np.ndarray)):
        return ";".join(f"{x:.4g}" for x in value)
    return f"{float(value):.4g}"


def evaluate_claims(
    config: dict | None = None, claims_csv: str | Path | None = None, ctx: object = None
) -> pd.DataFrame:
    """Evaluate every claim on a context built from ``config``, or on ``ctx``.

    Parameters
    ----------
    config : dict, optional
        Recognised keys (all optional): ``vehicle``, ``modes``, ``points`` (CSV paths),
        ``spectrum`` (name), ``ride_definition`` or ``ride_index``, ``speeds_m_s`` (list of
        speeds, m/s), ``overrides`` and ``point_overrides`` (dicts, see :class:`Context`).
    claims_csv : str or Path, optional
        The claims table (default: the shipped ``targets/claims.csv``).
    ctx : claims context, optional
        Evaluate on this context instead (e.g. a :class:`railride.replication.scan.ReadingContext`).

    Returns
    -------
    DataFrame
        One row per claim: ``id, section, statement, quantity, paper_value, our_value, op,
        tolerance, role, status`` (``pass``/``fail``), ``verdict, explanation``.
    """
    if ctx is None:
        config = config or {}
        kw: dict[str, Any] = {}  # Context's keyword arguments
        if "vehicle" in config:
            kw["vehicle_csv"] = Path(config["vehicle"])
        if "points" in config:
            kw["points_csv"] = Path(config["points"])
        if "modes" in config:
            kw["modes_csv"] = Path(config["modes"])
        if "spectrum" in config:
            kw["spectrum"] = config["spectrum"]
        for key in ("ride_definition", "ride_index"):
            if key in config:
                kw["definition"] = config[key]
        if "speeds_m_s" in config:
            kw["speeds_m_s"] = np.union1d(np.asarray(config["speeds_m_s"], dtype=float), [V_WORST])
        for key in ("overrides", "point_overrides"):
            if key in config:
                kw[key] = dict(config[key])
        ctx = Context(**kw)
    claims = load_claims(claims_csv or CLAIMS_CSV)
    rows = []
    for _, row in claims.iterrows():
        value, ok = check_claim(row.to_dict(), ctx)
        rows.append(
            {
                "id": row["id"],
                "section": row["section"],
                "statement": row["statement"],
                "quantity": row["quantity"],
                "paper_value": row["paper_value"],
                "our_value": _fmt(value),
                "op": row["op"],
                "tolerance": row["tolerance"],
                "role": row["role"],
                "status": "pass" if ok else "fail",
                "verdict": row.get("verdict", ""),
                "explanation": row.get("explanation", ""),
            }
        )
    return pd.DataFrame(rows)


def _scores(frame: pd.DataFrame, status: str = "status") -> tuple[int, int, int, int]:
    ind = frame[frame.role == "check"]
    ide = frame[frame.role == "identification"]
    return (
        int((ind[status] == "pass").sum()),
        len(ind),
        int((ide[status] == "pass").sum()),
        len(ide),
    )

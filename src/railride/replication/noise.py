"""Selection noise of the readings' scores: how much of a best score is chance.

A reading's independent score is a sum over the claims that pass in it. Picking the best of
many readings picks up noise: the claims are a finite sample of what the paper says, and the
readings are strongly correlated (most differ only in a few claims). The figures here, every
one from the readings x claims pass matrix ``P`` (1 where the claim passes, optionally
weighted per claim), state that noise next to a score:

* the distribution of the scores over the readings (mean, sd, range, counts);
* the **effective number of readings** ``M_eff`` and the **expected maximum under chance**:
  if the readings differed only by the noise of which claims were stated, their deviations
  from the mean score would be normal with the covariance a bootstrap over claims gives,
  ``Qc^T Qc`` (``Qc``: ``P`` centred over readings, then over claims). The expected largest
  deviation is estimated by sampling that normal (seeded); ``M_eff`` is the participation
  ratio ``(tr R)^2 / tr R^2`` of its correlation matrix ``R``;
* a **bootstrap over claims** (seeded): the share of resamples in which a given reading is
  (jointly) the best;
* a **split-half check** (seeded): the readings best on a random half of the claims, scored
  on the other half, against the mean reading there (a positive difference is signal that
  carries over, zero is noise).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

__all__ = ["SelectionNoise", "noise_table", "pass_matrix", "selection_noise"]


def pass_matrix(
    scan_frame: pd.DataFrame, role: str = "check", readings: Sequence[int] | None = None
) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The pass matrix of one role of claims.

    Parameters
    ----------
    scan_frame : DataFrame
        A :func:`railride.replication.scan.scan`.
    role : str
        The claims' role (``check``: the independent claims).
    readings : sequence of int, optional
        The readings (``reading`` positions) to keep, in this order (default: all, sorted).

    Returns
    -------
    (list of str, ndarray of int, ndarray of float)
        Claim ids, reading positions, and ``P`` (claims x readings, 1.0 where it passes).
    """
    part = scan_frame[scan_frame["role"] == role]
    wide = part.pivot(index="id", columns="reading", values="pass")
    wide = wide.reindex(list(dict.fromkeys(part["id"])))
    if readings is not None:
        wide = wide[list(readings)]
    return list(wide.index), wide.columns.to_numpy(int), wide.to_numpy(float)


@dataclass(frozen=True)
class SelectionNoise:
    """The selection-noise figures of one set of readings (module docstring).

    Attributes
    ----------
    readings, claims, varying : int
        Readings, claims, and claims that pass in some readings but not all.
    mean, sd, low, high : float
        Scores over the readings: mean, standard deviation, smallest, largest (score units:
        claims passed, or sentence votes with weights).
    counts : dict of float to int
        Readings per score.
    m_eff : float
        Effective number of independent readings (participation ratio).
    expected_max_gain : float
        Expected largest deviation from the mean score under chance (score units).
    best_gain : float
        The largest score minus the mean (score units).
    focus : int
        The reading (``reading`` position) the bootstrap follows; -1 if none.
    focus_score, focus_gain : float
        Its score, and its score minus the mean (score units).
    focus_best_share : float
        The fraction of bootstrap resamples in which it is the best (ties included).
    focus_strict_share : float
        The fraction in which it is the only best.
    split_half_gain, split_half_sd : float
        Mean and sd over random halves of (score on the other half of the readings best on
        one half) minus (mean score on the other half), score units of a half.
    boot, splits, draws, seed : int
        Resamples, splits, normal draws and the seed.
    """

    readings: int
    claims: int
    varying: int
    mean: float
    sd: float
    low: float
    high: float
    counts: dict
    m_eff: float
    expected_max_gain: float
    best_gain: float
    focus: int
    focus_score: float
    focus_gain: float
    focus_best_share: float
    focus_strict_share: float
    split_half_gain: float
    split_half_sd: float
    boot: int
    splits: int
    draws: int
    seed: int

    def as_dict(self) -> dict:
        """The figures as a dict (``counts`` as text).

        Returns
        -------
        dict
        """
        d = asdict(self)
        d["counts"] = "; ".join(f"{k:g}: {v}" for k, v in self.counts.items())
        return d


def selection_noise(
    P: np.ndarray,
    reading_ids: Sequence[int] | np.ndarray,
    focus: int | None = None,
    weights: np.ndarray | None = None,
    seed: int = 20,
    boot: int = 2000,
    splits: int = 500,
    draws: int = 4000,
) -> SelectionNoise:
    """Selection noise of the scores ``w @ P`` over a set of readings.

    Parameters
    ----------
    P : ndarray
        Pass matrix, claims x readings (1.0 / 0.0, dimensionless), :func:`pass_matrix`.
    reading_ids : sequence of int
        The ``reading`` position of each column.
    focus : int, optional
        The reading the bootstrap follows (e.g. the default); default: the first best one.
    weights : ndarray, optional
        Per claim weight (default 1: the row count).
    seed : int
        Seed of the bootstrap, the splits and the normal draws.
    boot, splits, draws : int
        Bootstrap resamples, random halves, normal draws.

    Returns
    -------
    SelectionNoise

    Raises
    ------
    ValueError
        If ``P`` has no readings or ``focus`` is not one of ``reading_ids``.
    """
    P = np.asarray(P, float)
    n, m = P.shape
    ids = np.asarray(reading_ids, int)
    if m == 0 or ids.size != m:
        raise ValueError(f"P: {m} readings with {ids.size} reading ids; at least one needed")
    w = np.ones(n) if weights is None else np.asarray(weights, float)
    WP = w[:, None] * P
    s = WP.sum(axis=0)
    if focus is None:
        j = int(np.argmax(s))
    else:
        hit = np.flatnonzero(ids == int(focus))
        if hit.size == 0:
            raise ValueError(f"focus = {focus}: not one of the readings")
        j = int(hit[0])
    rng = np.random.default_rng(seed)
    varying = int(np.sum(P.min(axis=1) != P.max(axis=1)))
    # chance model: deviations from the mean reading, the bootstrap's covariance
    Q = WP - WP.mean(axis=1, keepdims=True)
    Qc = Q - Q.mean(axis=0, keepdims=True)
    var = np.einsum("ij,ij->j", Qc, Qc)
    live = var > 1e-12
    if live.sum() > 0:
        A = Qc[:, live] / np.sqrt(var[live])
        G = A @ A.T  # same non-zero spectrum as the readings' correlation matrix
        m_eff = float(live.sum() ** 2 / np.sum(G * G))
        z = rng.standard_normal((draws, n))
        exp_max = float(np.mean(np.max(z @ Qc, axis=1)))
    else:
        m_eff, exp_max = 1.0, 0.0
    # bootstrap over claims
    k = rng.multinomial(n, np.full(n, 1.0 / n), size=boot).astype(float)
    sb = k @ WP  # (boot, m)
    top = sb.max(axis=1)
    is_best = sb[:, j] >= top - 1e-9
    n_best = np.sum(sb >= top[:, None] - 1e-9, axis=1)
    # split halves
    gains = []
    for _ in range(splits):
        perm = rng.permutation(n)
        a, b = perm[: n // 2], perm[n // 2 :]
        sa, sb_ = WP[a].sum(axis=0), WP[b].sum(axis=0)
        best = sa >= sa.max() - 1e-9
        gains.append(float(sb_[best].mean() - sb_.mean()))
    values, counts = np.unique(np.round(s, 6), return_counts=True)
    return SelectionNoise(
        readings=m,
        claims=n,
        varying=varying,
        mean=float(s.mean()),
        sd=float(s.std(ddof=1)) if m > 1 else 0.0,
        low=float(s.min()),
        high=float(s.max()),
        counts={float(v): int(c) for v, c in zip(values[::-1], counts[::-1])},
        m_eff=m_eff,
        expected_max_gain=exp_max,
        best_gain=float(s.max() - s.mean()),
        focus=int(ids[j]),
        focus_score=float(s[j]),
        focus_gain=float(s[j] - s.mean()),
        focus_best_share=float(is_best.mean()),
        focus_strict_share=float(np.mean(is_best & (n_best == 1))),
        split_half_gain=float(np.mean(gains)),
        split_half_sd=float(np.std(gains, ddof=1)) if splits > 1 else 0.0,
        boot=boot,
        splits=splits,
        draws=draws,
        seed=seed,
    )


def noise_table(
    scan_frame: pd.DataFrame,
    scores_frame: pd.DataFrame,
    default_reading: int | None,
    weights: pd.Series | None = None,
    seed: int = 20,
) -> list[dict]:
    """Selection noise of the independent score over all readings and inside the identified
    set, counted per row and (with ``weights``) per paper sentence.

    Parameters
    ----------
    scan_frame : DataFrame
        A :func:`railride.replication.scan.scan`.
    scores_frame : DataFrame
        :func:`railride.replication.selection.scores` of it (``identified``).
    default_reading : int or None
        The default's ``reading`` position (None: no default; the best reading is followed).
    weights : Series, optional
        Per independent claim id, its sentence weight
        (:func:`railride.replication.selection.sentence_weights`).
    seed : int
        The seed of every resampling.

    Returns
    -------
    list of dict
        One per (set, score) with ``set`` (``all readings`` / ``identified set``), ``score``
        (``rows`` / ``sentences``) and :meth:`SelectionNoise.as_dict`; a set without readings
        gives a row with ``readings = 0`` only.
    """
    ids_all, rd_all, P_all = pass_matrix(scan_frame)
    ident = sorted(scores_frame.loc[scores_frame["identified"], "reading"].astype(int))
    kinds: list[tuple[str, np.ndarray | None]] = [("rows", None)]
    if weights is not None:
        kinds.append(("sentences", np.array([float(weights.get(c, 0.0)) for c in ids_all])))
    out = []
    for name, cols in (("all readings", None), ("identified set", ident)):
        if cols is not None and not cols:
            for kind, _ in kinds:
                out.append({"set": name, "score": kind, "readings": 0})
            continue
        keep = np.arange(rd_all.size) if cols is None else np.searchsorted(rd_all, cols)
        for kind, w in kinds:
            focus = default_reading if default_reading in set(rd_all[keep]) else None
            sn = selection_noise(P_all[:, keep], rd_all[keep], focus, w, seed=seed)
            out.append({"set": name, "score": kind, **sn.as_dict()})
    return out

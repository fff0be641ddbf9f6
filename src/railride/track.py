"""Track irregularity spectra, rail coherence models and the wheel-input cross-spectral matrix.

Conventions used throughout this module (and tested in ``tests/test_track.py``):

* Spatial frequency ``n_cyc_per_m`` is in cycle/m (wavelength = 1/n). Angular spatial
  frequencies (rad/m) are only used inside the ORE B176 formulas and converted at once.
* Every power spectral density (PSD) is **one-sided**: the variance of the process is
  ``integral_0^inf S(n) dn``. Spatial PSDs are in m^2/(cycle/m), temporal PSDs in m^2/Hz.
* Track components follow the paper's Eq. 22: ``Zv = (Zr + Zl)/2`` (vertical, mean level of
  the two rails) and ``Zc = (Zr - Zl)/2`` (cross-level, *half* the rail height difference),
  with ``Zv`` and ``Zc`` uncorrelated. Hence ``Zr = Zv + Zc`` and ``Zl = Zv - Zc``.
* Spatial to temporal at speed ``v``: ``f = v n`` and ``S_t(f) = S(f/v)/v`` (m^2/Hz). The only
  place where ``n = f/v`` is computed is :func:`spatial_frequency`.
* Wheel inputs are delayed copies of the rail profile, ``z_i(t) = z_rail(t - tau_i)`` with
  ``tau_i = (x_max - x_i)/v``; see :func:`input_csd_matrix` for the resulting matrix.

Sources
-------
[Paper] Section 3, Eqs. 22-31 and Table 1 of the replicated paper (Shinkansen series-100 car
    body flexibility and ride comfort).
[FRA] A. Hamid, K. Rasmussen, M. Baluja, T-L. Yang, "Analytical descriptions of track geometry
    variations", Vol. I, DOT/FRA/ORD-83/03.1, ENSCO Inc. for the U.S. FRA, December 1983 (the
    six-parameter PSD form). The numerical class values used here were taken from a public
    implementation (repository 2099193635/VTCM_simulation, ``power_spectrum/American.py``) and
    checked by us to be exact SI conversions of round US-unit values (in^2*cycle/ft, e.g. class 6
    profile 4.5e-5); the report's own table was not available to us. See ``data/track/README.md``.
[ORE] ORE B176 (ERRI B 176) "low/high interference" spectra, in the form used by public
    vehicle-track codes (repository 2099193635/VTCM_simulation, ``power_spectrum/German.py``);
    the high-level vertical and lateral values were cross-checked against the tabulated ORE B176
    high-level PSD in the GENSYS TRC_IPSD manual (gensys.se/doc_html/trc_ipsd.html), which
    gives 1.0863e-5 m^2/(cycle/m) at 10 m wavelength, reproduced by :func:`german`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import check_array, check_array_1d, check_number, check_path
from .track_inputs import (  # noqa: F401 (part of railride.track's API)
    COHERENCE_MODELS,
    COMPONENT_MIX,
    _check_model,
    coherence,
    coherence_squared,
    delays,
    input_csd_matrix,
    rail_components,
    rail_psds,
    spatial_frequencies,
    spatial_frequency,
    synthesise_profile,
    temporal_psd,
    temporal_psds,
    to_temporal,
)
from .units import KMH_PER_M_S

__all__ = [
    "COHERENCE_MODELS",
    "COMPONENT_MIX",
    "CSV_COLUMNS",
    "FRA_BREAKS_CYC_PER_M",
    "FRA_US_AMPLITUDES_IN2_CYC_PER_FT",
    "IN2_CYC_PER_FT_TO_M2_CYC_PER_M",
    "ORE_B176",
    "SPECTRUM_NAMES",
    "TrackSpectrum",
    "band_variance",
    "by_name",
    "check_coverage",
    "coherence",
    "coherence_squared",
    "delays",
    "fra_amplitude_si",
    "fra_class",
    "from_csv",
    "german",
    "input_csd_matrix",
    "paper_table1",
    "rail_components",
    "rail_psds",
    "six_parameter",
    "spatial_frequencies",
    "spatial_frequency",
    "synthesise_profile",
    "temporal_psd",
    "temporal_psds",
    "to_temporal",
]

FloatArray = NDArray[np.float64]

#: Column names required by :func:`from_csv`.
CSV_COLUMNS: tuple[str, str, str] = (
    "n_cyc_per_m",
    "vertical_m2_per_cyc_per_m",
    "cross_level_m2_per_cyc_per_m",
)

#: Exact factor from in^2*cycle/ft to m^2*cycle/m: 0.0254^2 m^2/in^2 divided by 0.3048 m/ft.
IN2_CYC_PER_FT_TO_M2_CYC_PER_M: float = 0.0254**2 / 0.3048

#: FRA roughness amplitudes A (in^2*cycle/ft) for classes 1..6 [FRA]. These round values are
#: obtained by back-converting the published SI table (see data/track/fra_classes.csv); every SI
#: entry equals the exact conversion to the 5 printed digits.
FRA_US_AMPLITUDES_IN2_CYC_PER_FT: dict[str, tuple[float, ...]] = {
    "profile": (7.9e-4, 4.5e-4, 2.5e-4, 1.4e-4, 7.9e-5, 4.5e-5),
    "alignment": (5.0e-4, 2.8e-4, 1.6e-4, 8.9e-5, 5.0e-5, 2.8e-5),
    "crosslevel": (2.3e-4, 1.6e-4, 1.1e-4, 7.4e-5, 5.0e-5, 3.4e-5),
    "gage": (5.0e-4, 2.8e-4, 1.6e-4, 8.9e-5, 5.0e-5, 2.8e-5),
}

#: FRA break frequencies (Phi1, Phi2) in cycle/m, the same for all classes [FRA], as printed in
#: SI in the public implementation (they are 0.0071/0.0400, 0.0100/0.0560, 0.0071/0.0400 and
#: 0.0089/0.0710 cycle/ft to the printed precision).
FRA_BREAKS_CYC_PER_M: dict[str, tuple[float, float]] = {
    "profile": (0.0233, 0.1312),
    "alignment": (0.0328, 0.1837),
    "crosslevel": (0.0233, 0.1312),
    "gage": (0.0292, 0.2329),
}

#: ORE B176 parameters [ORE]: cut-off frequencies in rad/m, amplitudes in m*rad
#: (m^2/(rad/m) * (rad/m)^2), b = half the rail-centre distance (m).
ORE_B176: dict[str, float] = {
    "omega_c_rad_per_m": 0.8246,
    "omega_r_rad_per_m": 0.0206,
    "omega_s_rad_per_m": 0.438,
    "b_m": 0.75,
    "Av_low": 4.032e-7,
    "Aa_low": 2.119e-7,
    "Ag_low": 5.32e-8,
    "Av_high": 1.08e-6,
    "Aa_high": 6.125e-7,
    "Ag_high": 1.032e-7,
}

#: Names accepted by :func:`by_name` (a path to a CSV file is accepted as well).
SPECTRUM_NAMES: tuple[str, ...] = (
    "paper_table1",
    "fra1",
    "fra2",
    "fra3",
    "fra4",
    "fra5",
    "fra6",
    "german_low",
    "german_high",
)


# --------------------------------------------------------------------------------------------
# the spectrum object
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrackSpectrum:
    """Spatial PSDs of the vertical (Zv) and cross-level (Zc) track irregularities.

    Both PSDs are one-sided, in m^2/(cycle/m), functions of the spatial frequency n in cycle/m;
    ``Zv = (Zr + Zl)/2`` and ``Zc = (Zr - Zl)/2`` as in the paper's Eq. 22.

    Parameters
    ----------
    name : str
        Identifier, e.g. ``"paper_table1"`` or ``"fra6"``.
    vertical_fn, cross_level_fn : callable
        Vectorised functions of n (cycle/m, > 0) returning the PSDs (m^2/(cycle/m)). Use the
        constructors (:func:`paper_table1`, :func:`fra_class`, :func:`german`, :func:`from_csv`,
        :func:`six_parameter`) rather than building these by hand.
    n_min_cyc_per_m, n_max_cyc_per_m : float
        Range of n (cycle/m) over which the spectrum is defined; evaluating outside raises
        ``ValueError``. Analytical spectra use (0, inf), tables their first/last row.
    params : tuple of (str, float)
        The defining parameters with units in the key, for reporting.
    source : str
        Where the numbers come from.
    """

    name: str
    vertical_fn: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)
    cross_level_fn: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)
    n_min_cyc_per_m: float = 0.0
    n_max_cyc_per_m: float = math.inf
    params: tuple[tuple[str, float], ...] = ()
    source: str = ""

    def _n(self, n_cyc_per_m: ArrayLike) -> FloatArray:
        n = check_array("n_cyc_per_m", n_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
        lo, hi = self.n_min_cyc_per_m, self.n_max_cyc_per_m
        # a relative slack of 1e-12 lets table end points survive round-off (e.g. f/v*v)
        out = (n < lo * (1 - 1e-12)) | (n > hi * (1 + 1e-12))
        if np.any(out):
            first = float(n[out].flat[0])
            raise ValueError(
                f"n_cyc_per_m = {first!r} is outside the range of spectrum {self.name!r}: "
                f"valid range is {lo!r} <= n_cyc_per_m <= {hi!r} (cycle/m); a frequency f at "
                "speed v needs n = f/v (check_coverage gives the range a computation needs)"
            )
        return np.clip(n, lo if lo > 0 else n.min(), hi)

    def vertical(self, n_cyc_per_m: ArrayLike) -> FloatArray:
        """One-sided PSD of ``Zv = (Zr + Zl)/2``.

        Parameters
        ----------
        n_cyc_per_m : array_like
            Spatial frequency, cycle/m (> 0, inside the spectrum's defined range).

        Returns
        -------
        ndarray
            The PSD, m^2/(cycle/m), shape of ``n_cyc_per_m``.
        """
        return np.asarray(self.vertical_fn(self._n(n_cyc_per_m)), dtype=float)

    def cross_level(self, n_cyc_per_m: ArrayLike) -> FloatArray:
        """One-sided PSD of ``Zc = (Zr - Zl)/2``.

        Parameters
        ----------
        n_cyc_per_m : array_like
            Spatial frequency, cycle/m (> 0, inside the spectrum's defined range).

        Returns
        -------
        ndarray
            The PSD, m^2/(cycle/m), shape of ``n_cyc_per_m``.
        """
        return np.asarray(self.cross_level_fn(self._n(n_cyc_per_m)), dtype=float)

    def rail(self, n_cyc_per_m: ArrayLike) -> FloatArray:
        """One-sided PSD of a single rail, ``Sv + Sc``; the paper's Eq. 25.

        Parameters
        ----------
        n_cyc_per_m : array_like
            Spatial frequency, cycle/m (> 0, inside the spectrum's defined range).

        Returns
        -------
        ndarray
            The PSD, m^2/(cycle/m), shape of ``n_cyc_per_m``.
        """
        return self.vertical(n_cyc_per_m) + self.cross_level(n_cyc_per_m)

    def component(self, which: str, n_cyc_per_m: ArrayLike) -> FloatArray:
        """PSD of one component by name.

        Parameters
        ----------
        which : {"vertical", "cross_level", "rail"}
            The component (:meth:`vertical`, :meth:`cross_level`, :meth:`rail`).
        n_cyc_per_m : array_like
            Spatial frequency, cycle/m (> 0).

        Returns
        -------
        ndarray
            The PSD, m^2/(cycle/m), shape of ``n_cyc_per_m``.

        Raises
        ------
        ValueError
            For an unknown component.
        """
        funcs = {"vertical": self.vertical, "cross_level": self.cross_level, "rail": self.rail}
        if which not in funcs:
            raise ValueError(f"component = {which!r} is not known; valid: {', '.join(funcs)}")
        return funcs[which](n_cyc_per_m)


# --------------------------------------------------------------------------------------------
# analytical forms
# --------------------------------------------------------------------------------------------
def _fra_profile_form(a: float, phi1: float, phi2: float) -> Callable[[FloatArray], FloatArray]:
    """FRA profile/alignment form, the paper's Eq. 30: A*P2^2*(n^2+P1^2)/(n^4*(n^2+P2^2))."""

    def psd(n: FloatArray) -> FloatArray:
        n2 = n * n
        return a * phi2**2 * (n2 + phi1**2) / (n2 * n2 * (n2 + phi2**2))

    return psd


def _fra_crosslevel_form(a: float, phi1: float, phi2: float) -> Callable[[FloatArray], FloatArray]:
    """FRA cross-level/gage form, the paper's Eq. 31: A*P2^2/((n^2+P1^2)*(n^2+P2^2))."""

    def psd(n: FloatArray) -> FloatArray:
        n2 = n * n
        return a * phi2**2 / ((n2 + phi1**2) * (n2 + phi2**2))

    return psd


def six_parameter(
    name: str,
    av_m2_cyc_per_m: float,
    ac_m2_cyc_per_m: float,
    phi1_v_cyc_per_m: float,
    phi2_v_cyc_per_m: float,
    phi1_c_cyc_per_m: float | None = None,
    phi2_c_cyc_per_m: float | None = None,
    *,
    cross_level_factor: float = 1.0,
    source: str = "",
) -> TrackSpectrum:
    """Spectrum in the FRA six-parameter form (the paper's Eqs. 30 and 31).

    ``Sv(n) = Av*P2v^2*(n^2 + P1v^2) / (n^4*(n^2 + P2v^2))`` and
    ``Sc(n) = f*Ac*P2c^2 / ((n^2 + P1c^2)*(n^2 + P2c^2))`` with f = ``cross_level_factor``.

    Parameters
    ----------
    name : str
        Spectrum name.
    av_m2_cyc_per_m, ac_m2_cyc_per_m : float
        Roughness amplitudes in m^2*cycle/m (> 0). (The paper prints the unit as m^3.)
    phi1_v_cyc_per_m, phi2_v_cyc_per_m : float
        Break frequencies of the vertical form, cycle/m (> 0).
    phi1_c_cyc_per_m, phi2_c_cyc_per_m : float, optional
        Break frequencies of the cross-level form, cycle/m (> 0); default: the vertical ones.
    cross_level_factor : float
        Dimensionless factor on the cross-level PSD (> 0); 0.25 converts a PSD of the full rail
        height difference into the PSD of ``Zc = (Zr - Zl)/2``.
    source : str
        Provenance text.

    Returns
    -------
    TrackSpectrum
        Defined for all n > 0.
    """
    av = check_number("av_m2_cyc_per_m", av_m2_cyc_per_m, 0.0, unit="m^2*cycle/m", open_lo=True)
    ac = check_number("ac_m2_cyc_per_m", ac_m2_cyc_per_m, 0.0, unit="m^2*cycle/m", open_lo=True)
    p1v = check_number("phi1_v_cyc_per_m", phi1_v_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
    p2v = check_number("phi2_v_cyc_per_m", phi2_v_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
    p1c = (
        p1v
        if phi1_c_cyc_per_m is None
        else check_number("phi1_c_cyc_per_m", phi1_c_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
    )
    p2c = (
        p2v
        if phi2_c_cyc_per_m is None
        else check_number("phi2_c_cyc_per_m", phi2_c_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
    )
    fac = check_number("cross_level_factor", cross_level_factor, 0.0, unit="", open_lo=True)
    return TrackSpectrum(
        name=name,
        vertical_fn=_fra_profile_form(av, p1v, p2v),
        cross_level_fn=_fra_crosslevel_form(fac * ac, p1c, p2c),
        params=(
            ("Av_m2_cyc_per_m", av),
            ("Ac_m2_cyc_per_m", ac),
            ("phi1_v_cyc_per_m", p1v),
            ("phi2_v_cyc_per_m", p2v),
            ("phi1_c_cyc_per_m", p1c),
            ("phi2_c_cyc_per_m", p2c),
            ("cross_level_factor", fac),
        ),
        source=source,
    )


def paper_table1() -> TrackSpectrum:
    """The paper's Table 1 exactly as printed, used directly as the PSDs of Zv and Zc.

    Av = 0.98e-8 and Ac = 0.59e-8 (printed unit "m^3"; in Eqs. 30-31 the unit of A is
    m^2*cycle/m), Omega1 = 23.3e-3 and Omega2 = 13.1e-2 cycle/m for both Eq. 30 (Sv) and
    Eq. 31 (Sc); no factor is applied to Sc. Source: [Paper] Table 1, Eqs. 30-31.

    Note that these amplitudes are about 10x below the FRA class-6 values although Table 1 is
    captioned "class 6 ... based on FRA standard" (see ``data/track/README.md``).

    Returns
    -------
    TrackSpectrum
        Named ``paper_table1``.
    """
    return six_parameter(
        "paper_table1",
        0.98e-8,
        0.59e-8,
        23.3e-3,
        13.1e-2,
        source="paper Table 1 as printed (Eqs. 30-31), Sc used as PSD of Zc=(Zr-Zl)/2",
    )


def fra_amplitude_si(k: int, parameter: str) -> float:
    """FRA roughness amplitude A of class ``k`` in m^2*cycle/m (exact SI conversion).

    Parameters
    ----------
    k : int
        FRA track class, 1..6.
    parameter : str
        "profile", "alignment", "crosslevel" or "gage".

    Returns
    -------
    float
        A, m^2*cycle/m.

    Raises
    ------
    ValueError
        For a class outside 1..6 or an unknown parameter.
    """
    k = _check_fra_class(k)
    if parameter not in FRA_US_AMPLITUDES_IN2_CYC_PER_FT:
        raise ValueError(
            f"parameter = {parameter!r} is not known; valid: "
            f"{', '.join(FRA_US_AMPLITUDES_IN2_CYC_PER_FT)}"
        )
    return FRA_US_AMPLITUDES_IN2_CYC_PER_FT[parameter][k - 1] * IN2_CYC_PER_FT_TO_M2_CYC_PER_M


def _check_fra_class(k: int) -> int:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= int(k) <= 6:
        raise ValueError(f"k = {k!r} is not an FRA track class: valid range is 1 <= k <= 6 (int)")
    return int(k)


def fra_class(
    k: int,
    *,
    crosslevel_definition: Literal["full_difference", "half_difference"] = "full_difference",
) -> TrackSpectrum:
    """FRA track class ``k`` (1..6) in the six-parameter form [FRA].

    The vertical PSD is the FRA *profile* spectrum (a single-rail surface spectrum, used here as
    the PSD of Zv as the paper does); the cross-level PSD is the FRA *cross-level* spectrum.

    FRA cross-level is the full rail height difference ``Zr - Zl``, so by default the PSD of
    ``Zc = (Zr - Zl)/2`` is **1/4** of the FRA cross-level PSD.

    Parameters
    ----------
    k : int
        FRA class, 1 (worst) to 6 (best).
    crosslevel_definition : {"full_difference", "half_difference"}
        "full_difference" (default, physically consistent): Sc = FRA_crosslevel/4.
        "half_difference": use the FRA cross-level PSD unscaled as the PSD of Zc (what codes
        that ignore the factor do; for sensitivity studies only).

    Returns
    -------
    TrackSpectrum
        Named ``fra<k>``.

    Raises
    ------
    ValueError
        For a class outside 1..6 or an unknown cross-level definition.
    """
    k = _check_fra_class(k)
    factors = {"full_difference": 0.25, "half_difference": 1.0}
    if crosslevel_definition not in factors:
        raise ValueError(
            f"crosslevel_definition = {crosslevel_definition!r} is not known; valid: "
            f"{', '.join(factors)}"
        )
    p1v, p2v = FRA_BREAKS_CYC_PER_M["profile"]
    p1c, p2c = FRA_BREAKS_CYC_PER_M["crosslevel"]
    return six_parameter(
        f"fra{k}",
        fra_amplitude_si(k, "profile"),
        fra_amplitude_si(k, "crosslevel"),
        p1v,
        p2v,
        p1c,
        p2c,
        cross_level_factor=factors[crosslevel_definition],
        source=f"FRA class {k} (Hamid et al. 1983, DOT/FRA/ORD-83/03.1), profile and "
        f"cross-level; cross-level definition {crosslevel_definition}",
    )


def german(level: Literal["low", "high"] = "low") -> TrackSpectrum:
    """ORE B176 ("German") spectrum, low or high interference level [ORE].

    In rad/m (Omega) the one-sided PSDs are
    ``Sv(O) = Av*Oc^2 / ((O^2 + Or^2)(O^2 + Oc^2))`` (m^2/(rad/m)) and the cross-level *angle*
    ``S_theta(O) = (Av/b^2)*Oc^2*O^2 / ((O^2 + Or^2)(O^2 + Oc^2)(O^2 + Os^2))`` (rad^2/(rad/m)),
    with ``theta = (Zr - Zl)/(2b)`` and b = 0.75 m half the rail-centre distance. We convert
    the angle to ``Zc = (Zr - Zl)/2 = b*theta`` (so ``S_Zc = b^2 S_theta``) and from rad/m to
    cycle/m with ``S_n(n) = 2*pi*S_Omega(2*pi*n)`` (equal variance over corresponding bands).

    Parameters
    ----------
    level : {"low", "high"}
        Interference level: Av = 4.032e-7 m*rad (low) or 1.08e-6 m*rad (high).

    Returns
    -------
    TrackSpectrum
        Named ``german_low`` or ``german_high``.

    Raises
    ------
    ValueError
        For an unknown level.
    """
    if level not in ("low", "high"):
        raise ValueError(f"level = {level!r} is not known; valid: low, high")
    p = ORE_B176
    av = p[f"Av_{level}"]
    oc, orr, os_, b = (
        p["omega_c_rad_per_m"],
        p["omega_r_rad_per_m"],
        p["omega_s_rad_per_m"],
        p["b_m"],
    )
    two_pi = 2.0 * math.pi

    def sv(n: FloatArray) -> FloatArray:
        om2 = (two_pi * n) ** 2
        s_omega = av * oc**2 / ((om2 + orr**2) * (om2 + oc**2))
        return two_pi * s_omega

    def sc(n: FloatArray) -> FloatArray:
        om2 = (two_pi * n) ** 2
        s_theta = (av / b**2) * oc**2 * om2 / ((om2 + orr**2) * (om2 + oc**2) * (om2 + os_**2))
        return two_pi * b**2 * s_theta

    return TrackSpectrum(
        name=f"german_{level}",
        vertical_fn=sv,
        cross_level_fn=sc,
        params=(
            ("Av_m_rad", av),
            ("omega_c_rad_per_m", oc),
            ("omega_r_rad_per_m", orr),
            ("omega_s_rad_per_m", os_),
            ("b_m", b),
        ),
        source=f"ORE B176 {level} interference (vertical level and cross-level angle)",
    )


def _read_spectrum_table(path: Path) -> tuple[list[int], dict[str, FloatArray]]:
    """The three columns of a spectrum CSV and each data row's line number in the file.

    Every problem is a ValueError naming the file, the line and the column.
    """
    import csv

    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(
            f"CSV {str(path)!r}: cannot be read as a UTF-8 text table ({exc})"
        ) from None
    lines = [
        (i + 1, line)
        for i, line in enumerate(text.splitlines())
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise ValueError(
            f"CSV {str(path)!r} has no columns (empty or only comments); required header: "
            f"{','.join(CSV_COLUMNS)}"
        )
    header_line, header_text = lines[0]
    header = [c.strip() for c in next(csv.reader([header_text]))]
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        raise ValueError(
            f"CSV {str(path)!r} lacks column(s) {missing}; required columns: {list(CSV_COLUMNS)} "
            f"(header, line {header_line}: {header_text.strip()[:120]!r})"
        )
    where = {c: header.index(c) for c in CSV_COLUMNS}
    numbers: dict[str, list[float]] = {c: [] for c in CSV_COLUMNS}
    line_numbers = []
    for lineno, line in lines[1:]:
        cells = next(csv.reader([line]))
        for col, j in where.items():
            cell = cells[j].strip() if j < len(cells) else ""
            try:
                value = float(cell)
            except ValueError:
                raise ValueError(
                    f"CSV {str(path)!r}, line {lineno}, column {col!r}: {cell!r} is not a number"
                ) from None
            numbers[col].append(value)
        line_numbers.append(lineno)
    return line_numbers, {c: np.array(v, dtype=float) for c, v in numbers.items()}


def from_csv(path: str | Path, name: str | None = None) -> TrackSpectrum:
    """User-supplied spectrum table, interpolated linearly in log(n)-log(S).

    Parameters
    ----------
    path : str or Path
        CSV file with columns ``n_cyc_per_m`` (cycle/m, strictly increasing, > 0),
        ``vertical_m2_per_cyc_per_m`` and ``cross_level_m2_per_cyc_per_m`` (one-sided PSDs of
        Zv = (Zr+Zl)/2 and Zc = (Zr-Zl)/2 in m^2/(cycle/m), > 0). Lines starting with ``#`` are
        comments. At least two rows.
    name : str, optional
        Spectrum name; default the file stem.

    Returns
    -------
    TrackSpectrum
        Defined only on [first n, last n]; evaluating outside raises ``ValueError``. A power
        law between two rows is reproduced exactly. A computation at speeds v over a band of
        frequencies f needs the table to span n = f/v (:func:`check_coverage`): the 0.1-100 Hz
        ride band at 90-396 km/h needs about 9e-4 to 4 cycle/m
        (``data/track/example_user_spectrum.csv`` covers 1e-4 to 20 cycle/m).

    Raises
    ------
    TypeError
        ``path`` not a path.
    ValueError
        Missing file; no columns; a missing column; a cell that is not a number (naming the
        file, line and column); fewer than two rows; a value <= 0; n not increasing.
    """
    path = check_path("path", path)
    if not path.is_file():
        raise ValueError(f"path = {str(path)!r} is not an existing CSV file")
    line_numbers, cols = _read_spectrum_table(path)
    if len(line_numbers) < 2:
        raise ValueError(
            f"CSV {str(path)!r} has {len(line_numbers)} row(s); at least 2 are required"
        )
    units = ("cycle/m", "m^2/(cycle/m)", "m^2/(cycle/m)")
    for col, unit in zip(CSV_COLUMNS, units):
        bad = ~np.isfinite(cols[col]) | (cols[col] <= 0.0)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise ValueError(
                f"CSV {str(path)!r}, line {line_numbers[i]}, column {col!r}: "
                f"{col} = {float(cols[col][i])!r} is invalid: valid range is 0 < {col} < inf ({unit})"
            )
    n, sv, sc = (cols[c] for c in CSV_COLUMNS)
    step = np.diff(n)
    if np.any(step <= 0):
        i = int(np.argmax(step <= 0)) + 1
        raise ValueError(
            f"{CSV_COLUMNS[0]} in {str(path)!r} must be strictly increasing: line "
            f"{line_numbers[i]} has {float(n[i])!r} after {float(n[i - 1])!r}"
        )
    log_n, log_sv, log_sc = np.log(n), np.log(sv), np.log(sc)

    def interp(log_s: FloatArray) -> Callable[[FloatArray], FloatArray]:
        return lambda q: np.exp(np.interp(np.log(q), log_n, log_s))

    return TrackSpectrum(
        name=path.stem if name is None else name,
        vertical_fn=interp(log_sv),
        cross_level_fn=interp(log_sc),
        n_min_cyc_per_m=float(n[0]),
        n_max_cyc_per_m=float(n[-1]),
        params=(("n_rows", float(len(n))),),
        source=f"table {path}",
    )


def check_coverage(
    spectrum: TrackSpectrum,
    f_band_hz: tuple[float, float],
    speeds_m_s: ArrayLike,
    what: str = "",
) -> None:
    """Refuse a spectrum that is not defined on every n = f/v a computation will ask for.

    Parameters
    ----------
    spectrum : TrackSpectrum
    f_band_hz : (float, float)
        Lowest and highest frequency of the computation, Hz (0 < f_lo < f_hi).
    speeds_m_s : array_like
        Its speeds, m/s (> 0).
    what : str
        Where the spectrum comes from, for the message (e.g. ``"--spectrum"``).

    Raises
    ------
    ValueError
        Naming the spectrum, the range it covers and the range n = f_lo/v_max .. f_hi/v_min
        (cycle/m) that the band needs at those speeds.
    """
    if not isinstance(spectrum, TrackSpectrum):
        raise TypeError(
            f"spectrum = {spectrum!r}: expected a railride.track.TrackSpectrum (by_name, "
            f"fra_class, from_csv), not {type(spectrum).__name__}"
        )
    try:
        f_lo, f_hi = (float(f) for f in f_band_hz)
    except (TypeError, ValueError):
        raise ValueError(f"f_band_hz = {f_band_hz!r}: expected a pair (f_lo, f_hi) in Hz") from None
    if not (math.isfinite(f_lo) and math.isfinite(f_hi) and 0.0 < f_lo < f_hi):
        raise ValueError(f"f_band_hz = {f_band_hz!r}: expected 0 < f_lo < f_hi (Hz)")
    v = check_array_1d("speeds_m_s", speeds_m_s, 0.0, unit="m/s", open_lo=True)
    v_lo, v_hi = float(v.min()), float(v.max())
    need_lo, need_hi = f_lo / v_hi, f_hi / v_lo
    lo, hi = spectrum.n_min_cyc_per_m, spectrum.n_max_cyc_per_m
    if need_lo < lo * (1 - 1e-12) or need_hi > hi * (1 + 1e-12):
        label = f"{what}: " if what else ""
        raise ValueError(
            f"{label}spectrum {spectrum.name!r} ({spectrum.source}) is defined for "
            f"{lo:g} <= n_cyc_per_m <= {hi:g} cycle/m, but {f_lo:.3g}-{f_hi:.3g} Hz at "
            f"{v_lo:.4g}-{v_hi:.4g} m/s ({v_lo * KMH_PER_M_S:.4g}-{v_hi * KMH_PER_M_S:.4g} km/h) needs n = f/v from "
            f"{need_lo:.4g} to {need_hi:.4g} cycle/m: extend the table to that range"
        )


def by_name(name: str | Path) -> TrackSpectrum:
    """Look up a spectrum: one of :data:`SPECTRUM_NAMES` or a path to a CSV file.

    Parameters
    ----------
    name : str or Path
        "paper_table1", "fra1".."fra6", "german_low", "german_high", or a CSV path
        (see :func:`from_csv`).

    Returns
    -------
    TrackSpectrum
        The named spectrum, or the table read from the file.

    Raises
    ------
    TypeError
        If ``name`` is not a string or path.
    ValueError
        For an unknown name that is not a CSV file.
    """
    if not isinstance(name, (str, Path)):
        raise TypeError(
            f"name = {name!r}: expected a spectrum name ({', '.join(SPECTRUM_NAMES)}) or a CSV "
            f"path, not {type(name).__name__}"
        )
    key = str(name)
    if key == "paper_table1":
        return paper_table1()
    if key in {f"fra{k}" for k in range(1, 7)}:
        return fra_class(int(key[3:]))
    if key in ("german_low", "german_high"):
        return german(key.split("_")[1])  # type: ignore[arg-type]
    if key.lower().endswith(".csv") or Path(key).is_file():
        return from_csv(key)
    raise ValueError(
        f"name = {key!r} is not a known track spectrum; valid: {', '.join(SPECTRUM_NAMES)}, "
        "or a path to a CSV file"
    )


def band_variance(
    spectrum: TrackSpectrum,
    n_lo_cyc_per_m: float,
    n_hi_cyc_per_m: float,
    component: str = "vertical",
) -> float:
    """Variance of a component in the band [n_lo, n_hi]: the integral of S dn.

    Integrated with ``scipy.integrate.quad`` in log(n) (relative tolerance 1e-12).

    Parameters
    ----------
    spectrum : TrackSpectrum
        The spectrum.
    n_lo_cyc_per_m, n_hi_cyc_per_m : float
        Band limits, cycle/m (0 < n_lo < n_hi, inside the spectrum's range).
    component : {"vertical", "cross_level", "rail"}
        Which PSD (``rail``: Sv + Sc).

    Returns
    -------
    float
        The variance, m^2.

    Raises
    ------
    ValueError
        For an empty band, an unknown component or a band outside the spectrum's range.
    """
    from scipy.integrate import quad

    lo = check_number("n_lo_cyc_per_m", n_lo_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
    hi = check_number("n_hi_cyc_per_m", n_hi_cyc_per_m, 0.0, unit="cycle/m", open_lo=True)
    if hi <= lo:
        raise ValueError(f"n_hi_cyc_per_m = {hi!r} must exceed n_lo_cyc_per_m = {lo!r} (cycle/m)")
    spectrum.component(component, lo)  # validates the name and the range

    def integrand(u: float) -> float:
        n = math.exp(u)
        return float(spectrum.component(component, n)[()]) * n

    val, _ = quad(integrand, math.log(lo), math.log(hi), epsabs=0.0, epsrel=1e-12, limit=200)
    return float(val)
